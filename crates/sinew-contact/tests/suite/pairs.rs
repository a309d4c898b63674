//! The shape pairs of the contact world and their worst configurations,
//! shared by the potential and energy tests: every body shape (sphere,
//! capsule, box, cylinder, mesh) against every object (plane, box, sphere,
//! capsule, cylinder, mesh), each object's sharpest feature through the
//! world origin:
//!
//! * plane: z = 0;
//! * table (box): top face z = 0, its edge along y at x = 0 (table at x < 0);
//! * sphere: radius 0.1 m, top at the origin;
//! * capsule: radius 0.05 m, along y, top line through the origin;
//! * cylinder: radius 0.1 m, axis z, top face z = 0, rim through the origin;
//! * mesh: a roof, ridge along y through the origin (a vertex there),
//!   slopes 1:3.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use sinew_contact::{pose_from_xyz_rpy, BodyShape, ContactParams, ContactPoint, ContactWorld, EnvObject, Shape};

pub fn params(k: f64, c: f64, mu: f64) -> ContactParams {
    ContactParams { stiffness: k, exponent: 1.5, dissipation: c, static_friction: mu, dynamic_friction: 0.75 * mu, transition_velocity: 0.01 }
}

pub fn bodies() -> Vec<(&'static str, Shape)> {
    // An irregular convex octahedron (its hull) for the body mesh.
    let v = [[0.05, 0.0, 0.0], [-0.04, 0.0, 0.0], [0.0, 0.035, 0.0], [0.0, -0.045, 0.0], [0.0, 0.0, 0.03], [0.0, 0.0, -0.035]];
    let vertices = v.iter().map(|p| Vector3::new(p[0], p[1], p[2])).collect();
    let triangles = vec![[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]];
    vec![
        ("sphere", Shape::Sphere { radius: 0.05 }),
        ("capsule", Shape::Capsule { radius: 0.03, length: 0.12 }),
        ("box", Shape::Box { half_extents: Vector3::new(0.06, 0.04, 0.03) }),
        ("cylinder", Shape::Cylinder { radius: 0.04, length: 0.1 }),
        ("mesh", Shape::Mesh { vertices, triangles }),
    ]
}

pub fn objects(p: ContactParams) -> Vec<EnvObject> {
    let o = |name: &str, pose: Isometry3<f64>, shape: Shape| EnvObject { name: name.into(), pose, shape, params: p };
    // Vertices 3i + j at x = (i − 1) 0.3, y = (j − 1) 0.3: the ridge (i = 1)
    // has a vertex at the origin.
    let vertices = (0..9).map(|k| Vector3::new((k / 3) as f64 * 0.3 - 0.3, (k % 3) as f64 * 0.3 - 0.3, if k / 3 == 1 { 0.0 } else { -0.1 })).collect();
    let mut triangles = Vec::new();
    for i in 0..2u32 {
        for j in 0..2u32 {
            let a = 3 * i + j;
            triangles.push([a, a + 3, a + 4]);
            triangles.push([a, a + 4, a + 1]);
        }
    }
    let roof = Shape::Mesh { vertices, triangles };
    vec![
        o("plane", Isometry3::identity(), Shape::Plane),
        o("table", pose_from_xyz_rpy([-0.3, 0.0, -0.02], [0.0; 3]), Shape::Box { half_extents: Vector3::new(0.3, 0.3, 0.02) }),
        o("ball", pose_from_xyz_rpy([0.0, 0.0, -0.1], [0.0; 3]), Shape::Sphere { radius: 0.1 }),
        o("rod", pose_from_xyz_rpy([0.0, 0.0, -0.05], [std::f64::consts::FRAC_PI_2, 0.0, 0.0]), Shape::Capsule { radius: 0.05, length: 0.4 }),
        o("drum", pose_from_xyz_rpy([-0.1, 0.0, -0.1], [0.0; 3]), Shape::Cylinder { radius: 0.1, length: 0.2 }),
        o("roof", Isometry3::identity(), roof),
    ]
}

/// One world per (body, object) pair.
pub fn world(body: &Shape, object: &EnvObject) -> ContactWorld {
    ContactWorld::new(vec![BodyShape { body: 0, name: "b".into(), shape: body.clone() }], vec![object.clone()]).unwrap()
}

pub fn detect(w: &mut ContactWorld, pose: &Isometry3<f64>) -> Vec<ContactPoint> {
    let mut out = Vec::new();
    w.detect(&[*pose], &mut out).unwrap();
    out
}

/// Worst orientations (roll, pitch, yaw) and x offsets of the body centre
/// for the sharp features: edge on edge, end plus side (a capsule pitched
/// off level across the edge), corner plus face, rim on edge.
pub fn orientations() -> Vec<([f64; 3], f64)> {
    vec![
        ([0.0, std::f64::consts::FRAC_PI_2 + 0.06, 0.0], 0.03), // axis along x, +x end dipping past the edge
        ([std::f64::consts::FRAC_PI_4, 0.0, 0.3], 0.0),          // edge down, crossing the feature at 73°
        ([0.5, 0.35, 0.2], -0.02),                                // corner down
        ([0.0, 0.02, 0.0], 0.01),                                 // nearly flat
    ]
}

/// The pose with orientation `rpy` and centre `(x, 0, z)` whose deepest
/// material point is `depth` deep (bisection on z, to 1e-12 m).
pub fn pose_at_depth(w: &mut ContactWorld, rpy: [f64; 3], x: f64, depth: f64) -> Isometry3<f64> {
    let pose = |z: f64| Isometry3::from_parts(Translation3::new(x, 0.0, z), UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]));
    let deepest = |w: &mut ContactWorld, z: f64| detect(w, &pose(z)).iter().map(|c| c.depth).fold(0.0, f64::max);
    let (mut lo, mut hi) = (0.0, 0.3);
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if deepest(w, mid) > depth {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    pose(0.5 * (lo + hi))
}

/// Net force and moment about the body origin of the normal forces
/// `w k δⁿ n̂` of the points (the elastic part of the law, at rest).
pub fn wrench(w: &ContactWorld, points: &[ContactPoint], origin: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let mut f = Vector3::zeros();
    let mut m = Vector3::zeros();
    for c in points {
        let p = w.params(c.object).unwrap();
        let fc = c.normal * (c.weight * p.stiffness * c.depth.powf(p.exponent));
        f += fc;
        m += (c.point - origin).cross(&fc);
    }
    (f, m)
}
