//! Contact detection against closed-form geometry.
//!
//! Tolerances: sphere/plane and support-map/plane contacts are closed form in
//! parry (support point along the normal), so depth and point are checked to
//! 1e-12 m (round-off at 0.1 m scale). Material points against a box are
//! parry's point projection onto the cuboid (closed form), checked to
//! 1e-12 m too.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use sinew_contact::{pose_from_xyz_rpy, BodyShape, ContactParams, ContactPoint, ContactWorld, EnvObject, Shape, ROUNDING};

fn env(name: &str, pose: Isometry3<f64>, shape: Shape) -> EnvObject {
    EnvObject { name: name.into(), pose, shape, params: ContactParams::default() }
}

fn body(shape: Shape) -> BodyShape {
    BodyShape { body: 0, name: "b".into(), shape }
}

fn at(x: f64, y: f64, z: f64) -> Isometry3<f64> {
    Isometry3::translation(x, y, z)
}

fn detect1(world: &mut ContactWorld, pose: Isometry3<f64>) -> Vec<ContactPoint> {
    let mut out = Vec::new();
    world.detect(&[pose], &mut out).unwrap();
    out
}

fn close(a: &Vector3<f64>, b: &Vector3<f64>, tol: f64) -> bool {
    (a - b).amax() <= tol
}

#[test]
fn sphere_above_and_below_plane_depth_is_radius_minus_height() {
    let r = 0.05;
    let mut w = ContactWorld::new(
        vec![body(Shape::Sphere { radius: r })],
        vec![env("floor", Isometry3::identity(), Shape::Plane)],
    )
    .unwrap();
    for h in [0.049, 0.03, 0.0, -0.02] {
        let c = detect1(&mut w, at(0.2, -0.1, h));
        assert_eq!(c.len(), 1, "h = {h}");
        let c = c[0];
        assert!((c.depth - (r - h)).abs() < 1e-12, "h {h}: depth {}", c.depth);
        assert!(close(&c.normal, &Vector3::z(), 1e-12));
        assert!(close(&c.point, &Vector3::new(0.2, -0.1, h - r), 1e-12), "point {:?}", c.point);
        assert_eq!((c.shape, c.object), (0, 0));
    }
    assert!(detect1(&mut w, at(0.0, 0.0, r + 1e-3)).is_empty());
}

#[test]
fn box_edge_on_plane() {
    let (hx, hy, hz) = (0.1, 0.05, 0.02);
    let mut w = ContactWorld::new(
        vec![body(Shape::Box { half_extents: Vector3::new(hx, hy, hz) })],
        vec![env("floor", Isometry3::identity(), Shape::Plane)],
    )
    .unwrap();
    // The box is rounded by r = ROUNDING × hz; rotated 45° about x its lowest
    // core edge, local (·, −(hy − r), −(hz − r)), is at
    // z = h − (hy + hz − 2r)/√2. At depth 1e-4 m only that edge's points are
    // in: the nearest points of the edges rising from it at 45° are half a
    // cell (≥ 0.3 mm) along them, 0.2 mm higher.
    let s = std::f64::consts::FRAC_1_SQRT_2;
    let r = ROUNDING * hz;
    let depth = 1e-4;
    let h = r - depth + (hy + hz - 2.0 * r) * s;
    let pose = Isometry3::from_parts(
        Translation3::new(0.0, 0.0, h),
        UnitQuaternion::from_euler_angles(std::f64::consts::FRAC_PI_4, 0.0, 0.0),
    );
    let c = detect1(&mut w, pose);
    for c in &c {
        assert!((c.depth - depth).abs() < 1e-12, "depth {} vs {depth}", c.depth);
        assert!(close(&c.normal, &Vector3::z(), 1e-12));
        // The point: the core edge moved by r against the normal, on the rounded edge.
        assert!((c.point.z + depth).abs() < 1e-12 && (c.point.y - (hz - hy) * s).abs() < 1e-12, "{c:?}");
        assert!(c.point.x.abs() <= hx - r + 1e-12);
    }
    // Two corners (weight 1) and the edge's chain, 1/(2r) per metre of the
    // core edge 2 (hx − r): the whole weight is 2 + (hx − r)/r.
    let weight: f64 = c.iter().map(|c| c.weight).sum();
    assert!((weight - (2.0 + (hx - r) / r)).abs() < 1e-9, "weight {weight}");
    assert!(c.iter().filter(|c| c.weight == 1.0).count() == 2);
}

#[test]
fn sphere_on_rotated_plane() {
    let plane_pose = pose_from_xyz_rpy([0.3, -0.2, 0.1], [0.3, -0.4, 1.1]);
    let n = plane_pose.rotation * Vector3::z();
    let t = plane_pose.rotation * Vector3::x();
    let r = 0.04;
    let mut w = ContactWorld::new(
        vec![body(Shape::Sphere { radius: r })],
        vec![env("ramp", plane_pose, Shape::Plane)],
    )
    .unwrap();
    for d in [0.035, -0.01] {
        let centre = plane_pose.translation.vector + 0.7 * t + d * n;
        let c = detect1(&mut w, Isometry3::translation(centre.x, centre.y, centre.z));
        assert_eq!(c.len(), 1);
        assert!((c[0].depth - (r - d)).abs() < 1e-12);
        assert!(close(&c[0].normal, &n, 1e-12));
        assert!(close(&c[0].point, &(centre - r * n), 1e-12));
    }
    let centre = plane_pose.translation.vector + (r + 1e-4) * n;
    assert!(detect1(&mut w, Isometry3::translation(centre.x, centre.y, centre.z)).is_empty());
}

#[test]
fn sphere_on_two_triangle_square_mesh() {
    let square = Shape::Mesh {
        vertices: vec![
            Vector3::new(-1.0, -1.0, 0.0),
            Vector3::new(1.0, -1.0, 0.0),
            Vector3::new(1.0, 1.0, 0.0),
            Vector3::new(-1.0, 1.0, 0.0),
        ],
        triangles: vec![[0, 1, 2], [0, 2, 3]],
    };
    let r = 0.1;
    let mut w = ContactWorld::new(
        vec![body(Shape::Sphere { radius: r })],
        vec![env("mat", at(0.0, 0.0, 0.5), square)],
    )
    .unwrap();
    // Inside either triangle, and on the shared diagonal.
    for (x, y) in [(0.3, -0.2), (-0.5, 0.4), (0.0, 0.0), (0.25, 0.25)] {
        let c = detect1(&mut w, at(x, y, 0.5 + 0.08));
        assert_eq!(c.len(), 1, "({x}, {y})");
        assert!((c[0].depth - 0.02).abs() < 1e-12, "({x},{y}) depth {}", c[0].depth);
        assert!(close(&c[0].normal, &Vector3::z(), 1e-12));
        assert!(close(&c[0].point, &Vector3::new(x, y, 0.5 + 0.08 - r), 1e-12));
    }
    // Beside the edge x = 1: the edge pushes sideways.
    let c = detect1(&mut w, at(1.05, 0.0, 0.5));
    assert_eq!(c.len(), 1);
    assert!((c[0].depth - 0.05).abs() < 1e-12);
    assert!(close(&c[0].normal, &Vector3::x(), 1e-12));
    // Separated.
    assert!(detect1(&mut w, at(0.0, 0.0, 0.5 + r + 1e-3)).is_empty());
    assert!(detect1(&mut w, at(1.2, 0.0, 0.5)).is_empty());
}

#[test]
fn cylinder_axis_is_local_z() {
    let (r, len) = (0.02, 0.3);
    let mut w = ContactWorld::new(
        vec![body(Shape::Cylinder { radius: r, length: len })],
        vec![env("floor", Isometry3::identity(), Shape::Plane)],
    )
    .unwrap();
    // Rounded by rc = ROUNDING × min(r, len/2); the core rims have radius
    // r − rc at z = ±(len/2 − rc). Standing 1 mm deep: the whole bottom rim,
    // a chain of weight 2π (r − rc)/(2 rc).
    let rc = ROUNDING * r;
    let c = detect1(&mut w, at(0.0, 0.0, 0.5 * len - 0.001));
    assert!(c.iter().all(|c| (c.depth - 0.001).abs() < 1e-12 && close(&c.normal, &Vector3::z(), 1e-12)));
    let weight: f64 = c.iter().map(|c| c.weight).sum();
    assert!((weight - std::f64::consts::PI * (r - rc) / rc).abs() < 1e-9, "weight {weight}");
    // Lying along x, 3 mm deep: the rims' lowest points (angle 0, one per
    // rim) are the deepest, at r − h.
    let lying = Isometry3::from_parts(
        Translation3::new(0.0, 0.0, r - 0.003),
        UnitQuaternion::from_euler_angles(0.0, std::f64::consts::FRAC_PI_2, 0.0),
    );
    let c = detect1(&mut w, lying);
    let deepest: Vec<_> = c.iter().filter(|c| (c.depth - 0.003).abs() < 1e-12).collect();
    assert_eq!(deepest.len(), 2, "{c:?}");
    assert!(deepest.iter().all(|c| close(&c.normal, &Vector3::z(), 1e-12)));
    assert!(c.iter().all(|c| c.depth <= 0.003 + 1e-12));
}

/// Also a regression test: parry 0.31's half-space vs *triangle mesh* path
/// reported a tetrahedron 0.2 m above the floor as 0.2 m deep; body meshes
/// therefore go through their convex hull (shape 3 here).
#[test]
fn nothing_when_separated_and_order_is_deterministic() {
    let shapes = vec![
        body(Shape::Sphere { radius: 0.05 }),
        body(Shape::Box { half_extents: Vector3::new(0.05, 0.05, 0.05) }),
        body(Shape::Capsule { radius: 0.03, length: 0.1 }),
        body(Shape::Mesh {
            vertices: vec![Vector3::zeros(), Vector3::x() * 0.1, Vector3::y() * 0.1, Vector3::z() * 0.1],
            triangles: vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
        }),
    ];
    let envs = vec![
        env("floor", Isometry3::identity(), Shape::Plane),
        env("table", at(0.0, 0.0, 0.5), Shape::Box { half_extents: Vector3::new(0.5, 0.5, 0.02) }),
    ];
    let mut w = ContactWorld::new(shapes, envs).unwrap();
    let mut out = vec![];
    // All well above the floor and below/beside the table.
    let up = [at(-2.0, 0.0, 0.2), at(-1.0, 0.0, 0.2), at(2.0, 0.0, 0.2), at(3.0, 0.0, 0.2)];
    w.detect(&up, &mut out).unwrap();
    assert!(out.is_empty(), "{out:?}");
    // All sunk 1 cm into the floor, shape 1 also touching the table.
    let down = [at(-2.0, 0.0, 0.04), at(0.0, 0.0, 0.04 + 0.5 - 0.07), at(2.0, 0.0, 0.04), at(3.0, 0.0, -0.01)];
    w.detect(&down, &mut out).unwrap();
    let mut pairs: Vec<_> = out.iter().map(|c| (c.shape, c.object)).collect();
    assert!(pairs.windows(2).all(|p| p[0] <= p[1]), "ordered by (shape, object): {pairs:?}");
    pairs.dedup();
    assert_eq!(pairs, vec![(0, 0), (1, 1), (2, 0), (3, 0)]);
    let first = out.clone();
    w.detect(&up, &mut out).unwrap();
    w.detect(&down, &mut out).unwrap();
    assert_eq!(first, out, "reruns must be bitwise equal");
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    let e = ContactWorld::new(vec![body(Shape::Plane)], vec![]).unwrap_err().to_string();
    assert!(e.contains("body shape 0") && e.contains("field shape") && e.contains("plane"), "{e}");
    let e = ContactWorld::new(vec![body(Shape::Sphere { radius: -1.0 })], vec![]).unwrap_err().to_string();
    assert!(e.contains("shape.radius") && e.contains("> 0") && e.contains("-1"), "{e}");
    let mut bad_params = env("floor", Isometry3::identity(), Shape::Plane);
    bad_params.params.stiffness = f64::NAN;
    let e = ContactWorld::new(vec![], vec![bad_params]).unwrap_err().to_string();
    assert!(e.contains("\"floor\"") && e.contains("contact.stiffness") && e.contains("NaN"), "{e}");

    let mut w = ContactWorld::new(
        vec![body(Shape::Sphere { radius: 0.1 })],
        vec![env("floor", Isometry3::identity(), Shape::Plane)],
    )
    .unwrap();
    let mut out = vec![];
    let e = w.detect(&[], &mut out).unwrap_err().to_string();
    assert!(e.contains("poses") && e.contains("1 poses") && e.contains("found 0"), "{e}");
    let e = w.detect(&[at(f64::NAN, 0.0, 0.0)], &mut out).unwrap_err().to_string();
    assert!(e.contains("poses[0]") && e.contains("finite"), "{e}");
}
