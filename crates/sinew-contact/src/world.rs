//! The contact world: body shapes against static environment objects.

use nalgebra::{Isometry3, Vector3};
use nalgebra::Point3;
use rapier3d_f64::glamx::{DQuat, DVec3};
use rapier3d_f64::parry::math::Pose;
use rapier3d_f64::parry::query;
use rapier3d_f64::parry::shape::{Ball, SharedShape};

use crate::error::ContactError;
use crate::law::ContactParams;
use crate::points::{self, MaterialPoints};
use crate::shape::{to_na, to_pose, validate_pose, Shape};

/// A static environment object: a shape at a fixed world pose with a contact
/// material.
#[derive(Debug, Clone, PartialEq)]
pub struct EnvObject {
    /// Name used in messages and outputs.
    pub name: String,
    /// World pose of the shape's local frame.
    pub pose: Isometry3<f64>,
    /// Shape (any kind, including `Plane`).
    pub shape: Shape,
    /// Contact material.
    pub params: ContactParams,
}

/// A contact shape attached to a body.
#[derive(Debug, Clone, PartialEq)]
pub struct BodyShape {
    /// Index of the body it is attached to (opaque to this crate).
    pub body: usize,
    /// Name used in messages.
    pub name: String,
    /// Shape (not `Plane`).
    pub shape: Shape,
}

/// One material point in penetration of a body-shape / environment-object
/// pair (a pair can have many, see [`ContactWorld::detect`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactPoint {
    /// Index into the body shapes given to [`ContactWorld::new`].
    pub shape: usize,
    /// Index into the environment objects given to [`ContactWorld::new`].
    pub object: usize,
    /// Point of the body surface inside the object, world frame [m], on the
    /// force's line of action: a body material point moved by its radius
    /// against the normal, or an object material point projected onto the
    /// body.
    pub point: Vector3<f64>,
    /// Unit normal, world frame: the direction the environment pushes the body.
    pub normal: Vector3<f64>,
    /// Penetration depth δ > 0 [m] of the material point.
    pub depth: f64,
    /// Weight `w` of the material point: its stiffness is `w k`
    /// (see [`crate::points`]).
    pub weight: f64,
}

impl ContactPoint {
    /// Stored energy of this point, `w k δ^{n+1}/(n+1)` [J].
    pub fn energy(&self, p: &ContactParams) -> f64 {
        self.weight * p.stiffness * self.depth.powf(p.exponent + 1.0) / (p.exponent + 1.0)
    }
}

/// Which shape's material points measure a pair's penetration.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Side {
    /// The body's points against the object (closed form for a plane).
    Body,
    /// The object's points (a sphere's centre, a capsule's axis, a mesh's
    /// vertices) against the body.
    Object,
}

/// A body shape compiled for detection.
#[derive(Debug, Clone)]
struct BodyGeom {
    kind: &'static str,
    /// Material points in the shape's local frame.
    points: MaterialPoints,
    /// The body as core ⊕ ball(`core_radius`) for the object's points: the
    /// parry core and its pose in the shape's local frame.
    core: SharedShape,
    core_offset: Pose,
    core_radius: f64,
    /// Radius of a ball about the local origin holding the whole shape [m].
    bound: f64,
}

/// An environment object compiled for detection.
#[derive(Debug, Clone)]
struct EnvGeom {
    kind: &'static str,
    shape: SharedShape,
    /// World pose of the parry shape.
    pose: Pose,
    /// Material points in the world frame, for the pairs measured from the
    /// object's side (sphere, capsule, mesh vertices).
    points: Option<MaterialPoints>,
}

/// Body shapes and environment objects, compiled once into parry geometry
/// and material points.
///
/// Holds no state between calls of [`ContactWorld::detect`] (every call
/// answers from the poses it is given), so results are deterministic and
/// independent of call history.
#[derive(Debug, Clone)]
pub struct ContactWorld {
    body_shapes: Vec<BodyShape>,
    env: Vec<EnvObject>,
    body_geom: Vec<BodyGeom>,
    env_geom: Vec<EnvGeom>,
}

impl ContactWorld {
    /// Validates and compiles the geometry.
    ///
    /// Errors name the body shape or object: a `Plane` body shape, invalid
    /// dimensions or mesh, invalid contact parameters, non-finite object pose.
    pub fn new(body_shapes: Vec<BodyShape>, env: Vec<EnvObject>) -> Result<Self, ContactError> {
        let mut body_geom = Vec::with_capacity(body_shapes.len());
        for (i, b) in body_shapes.iter().enumerate() {
            let ctx = format!("body shape {i} \"{}\"", b.name);
            if matches!(b.shape, Shape::Plane) {
                return Err(ContactError::invalid(
                    ctx,
                    "shape",
                    "box, sphere, capsule, cylinder or mesh (a plane is environment only)",
                    "plane",
                ));
            }
            b.shape.validate(&ctx)?;
            body_geom.push(BodyGeom::of(&b.shape).map_err(|e| recontext(e, &ctx))?);
        }
        let mut env_geom = Vec::with_capacity(env.len());
        for (j, o) in env.iter().enumerate() {
            let ctx = format!("environment object {j} \"{}\"", o.name);
            validate_pose(&ctx, "pose", &o.pose)?;
            o.shape.validate(&ctx)?;
            o.params.validate(&ctx)?;
            let (shape, offset) = o.shape.to_parry(false).map_err(|e| recontext(e, &ctx))?;
            let local = match &o.shape {
                Shape::Sphere { radius } => Some(points::sphere(*radius)),
                Shape::Capsule { radius, length } => Some(points::capsule(*radius, *length)),
                Shape::Mesh { vertices, .. } => Some(MaterialPoints { radius: 0.0, points: vertices.iter().map(|v| (*v, 1.0)).collect() }),
                _ => None,
            };
            let points = local.map(|m| MaterialPoints {
                radius: m.radius,
                points: m.points.iter().map(|(p, w)| ((o.pose * Point3::from(*p)).coords, *w)).collect(),
            });
            env_geom.push(EnvGeom { kind: o.shape.kind(), shape, pose: to_pose(&o.pose) * offset, points });
        }
        Ok(ContactWorld { body_shapes, env, body_geom, env_geom })
    }

    /// The body shapes, in the order given to [`ContactWorld::new`].
    pub fn body_shapes(&self) -> &[BodyShape] {
        &self.body_shapes
    }

    /// The environment objects, in the order given to [`ContactWorld::new`].
    pub fn environment(&self) -> &[EnvObject] {
        &self.env
    }

    /// Contact material of environment object `object`.
    pub fn params(&self, object: usize) -> Option<&ContactParams> {
        self.env.get(object).map(|o| &o.params)
    }

    /// The material points of body shape `shape` in its local frame
    /// (see [`crate::points`]).
    pub fn material_points(&self, shape: usize) -> Option<&MaterialPoints> {
        self.body_geom.get(shape).map(|g| &g.points)
    }

    /// Stored contact energy of the points `detect` returned,
    /// `Σ w k δ^{n+1}/(n+1)` [J]: the potential whose gradient the points'
    /// normal forces are.
    pub fn energy(&self, points: &[ContactPoint]) -> f64 {
        points.iter().filter_map(|c| self.params(c.object).map(|p| c.energy(p))).sum()
    }

    /// `poses[i]` is the world pose of body shape `i`'s local frame. Clears
    /// `out`, then appends the contact points of every body-shape /
    /// environment-object pair, ordered by body shape, object, then
    /// material point.
    ///
    /// **The potential.** Each pair's penetration is measured at a fixed set
    /// of material points ([`crate::points`]), of one of the two shapes:
    /// a point `p` of weight `w` on a core ⊕ ball(r) at signed distance
    /// `sd(p)` from the other shape (negative inside) has depth
    /// `δ = r − sd(p)`, stored energy `w k δ^{n+1}/(n+1)` and normal force
    /// `w k δⁿ` along `∇sd` (the outward normal of the other shape at the
    /// projection of `p`), which is minus the gradient of that energy. The
    /// force of a pair is therefore the exact gradient of one potential,
    /// a function of the poses alone: an elastic contact conserves energy
    /// whatever the shapes' features do. Points enter at `δ = 0` with zero
    /// force, and outside the other shape `sd` is continuously
    /// differentiable (parry's projection onto a convex solid, or the
    /// distance to a triangle surface), so the force is continuous while every
    /// depth is below its point's radius `r`.
    ///
    /// **Which side.** A plane, box, cylinder or mesh object is met by the
    /// body's points (a plane in closed form `sd = n̂·(p − o)`, the others by
    /// parry's projection of a ball of radius r at `p`); a sphere object, and
    /// a capsule object against a box, cylinder or mesh body, by the object's
    /// points against the body (core ⊕ ball); a body mesh (its convex hull,
    /// r = 0) against a mesh object by the mesh's vertices.
    ///
    /// A body-side point's `point` is `p − r n̂` on the body surface; an
    /// object-side point's is the projection of the object's point onto the
    /// body surface. Either lies on the force's line of action.
    ///
    /// Errors: `poses.len()` differs from the number of body shapes, a pose is
    /// not finite, or parry has no query for a pair (then `out` is left
    /// holding the contacts found before it).
    pub fn detect(&mut self, poses: &[Isometry3<f64>], out: &mut Vec<ContactPoint>) -> Result<(), ContactError> {
        out.clear();
        if poses.len() != self.body_geom.len() {
            return Err(ContactError::invalid(
                "ContactWorld::detect",
                "poses",
                format!("{} poses (one per body shape)", self.body_geom.len()),
                poses.len(),
            ));
        }
        for (i, (g, iso)) in self.body_geom.iter().zip(poses).enumerate() {
            validate_pose("ContactWorld::detect", &format!("poses[{i}]"), iso)?;
            for (j, eg) in self.env_geom.iter().enumerate() {
                let unsupported = || ContactError::Unsupported { shape: i, shape_kind: g.kind, object: j, object_kind: eg.kind };
                let env = &self.env[j];
                let centre = iso.translation.vector;
                if let Shape::Plane = env.shape {
                    let n = env.pose.rotation * Vector3::z();
                    if n.dot(&(centre - env.pose.translation.vector)) >= g.bound {
                        continue;
                    }
                    plane_points(i, j, g, iso, &env.pose, out);
                    continue;
                }
                // Cull: the body's bounding ball clear of the object.
                let near = query::contact(&eg.pose, eg.shape.as_ref(), &ball_pose(&centre), &Ball::new(g.bound), 0.0).map_err(|_| unsupported())?;
                if near.is_none() {
                    continue;
                }
                match side(&self.body_shapes[i].shape, &env.shape) {
                    Side::Body => body_points(i, j, g, iso, eg, out).map_err(|_| unsupported())?,
                    Side::Object => object_points(i, j, g, iso, eg, out).map_err(|_| unsupported())?,
                }
            }
        }
        Ok(())
    }
}

/// Which shape's material points measure the pair (see [`ContactWorld::detect`]).
fn side(body: &Shape, object: &Shape) -> Side {
    match (body, object) {
        (_, Shape::Sphere { .. }) => Side::Object,
        (Shape::Sphere { .. } | Shape::Capsule { .. }, Shape::Capsule { .. }) => Side::Body,
        (_, Shape::Capsule { .. }) => Side::Object,
        (Shape::Mesh { .. }, Shape::Mesh { .. }) => Side::Object,
        _ => Side::Body,
    }
}

fn ball_pose(p: &Vector3<f64>) -> Pose {
    Pose::from_translation(DVec3::new(p.x, p.y, p.z))
}

/// Body points against a plane: `sd = n̂·(p − o)`, closed form.
fn plane_points(i: usize, j: usize, g: &BodyGeom, iso: &Isometry3<f64>, plane: &Isometry3<f64>, out: &mut Vec<ContactPoint>) {
    let n = plane.rotation * Vector3::z();
    let o = plane.translation.vector;
    let r = g.points.radius;
    for (p, w) in &g.points.points {
        let v = (iso * Point3::from(*p)).coords;
        let depth = r - n.dot(&(v - o));
        if depth > 0.0 {
            out.push(ContactPoint { shape: i, object: j, point: v - r * n, normal: n, depth, weight: *w });
        }
    }
}

/// Body points against a box, cylinder, capsule or mesh object: parry's
/// contact of a ball of radius r at each point with the object.
fn body_points(i: usize, j: usize, g: &BodyGeom, iso: &Isometry3<f64>, eg: &EnvGeom, out: &mut Vec<ContactPoint>) -> Result<(), query::Unsupported> {
    let r = g.points.radius;
    let ball = Ball::new(r);
    for (p, w) in &g.points.points {
        let v = (iso * Point3::from(*p)).coords;
        if let Some(h) = query::contact(&eg.pose, eg.shape.as_ref(), &ball_pose(&v), &ball, 0.0)? {
            let depth = -h.dist;
            if depth > 0.0 {
                let n = to_na(h.normal1).normalize();
                out.push(ContactPoint { shape: i, object: j, point: v - r * n, normal: n, depth, weight: *w });
            }
        }
    }
    Ok(())
}

/// The object's points against the body's core ⊕ ball: a ball of radius
/// `r_object + r_core` at each object point against the core.
fn object_points(i: usize, j: usize, g: &BodyGeom, iso: &Isometry3<f64>, eg: &EnvGeom, out: &mut Vec<ContactPoint>) -> Result<(), query::Unsupported> {
    let Some(m) = &eg.points else { return Ok(()) };
    let core_pose = to_pose(iso) * g.core_offset;
    let ball = Ball::new(m.radius + g.core_radius);
    for (p, w) in &m.points {
        if let Some(h) = query::contact(&core_pose, g.core.as_ref(), &ball_pose(p), &ball, 0.0)? {
            let depth = -h.dist;
            if depth > 0.0 {
                let n = to_na(h.normal1).normalize();
                let point = to_na(h.point1) + g.core_radius * n;
                out.push(ContactPoint { shape: i, object: j, point, normal: -n, depth, weight: *w });
            }
        }
    }
    Ok(())
}

impl BodyGeom {
    fn of(shape: &Shape) -> Result<BodyGeom, ContactError> {
        let id = Pose::IDENTITY;
        let kind = shape.kind();
        Ok(match shape {
            Shape::Sphere { radius } => {
                BodyGeom { kind, points: points::sphere(*radius), core: SharedShape::ball(*radius), core_offset: id, core_radius: 0.0, bound: *radius }
            }
            Shape::Capsule { radius, length } => BodyGeom {
                kind,
                points: points::capsule(*radius, *length),
                core: SharedShape::capsule_z(0.5 * length, *radius),
                core_offset: id,
                core_radius: 0.0,
                bound: 0.5 * length + radius,
            },
            Shape::Box { half_extents: h } => {
                let m = points::rounded_box(h);
                let c = h.add_scalar(-m.radius);
                BodyGeom { kind, core: SharedShape::cuboid(c.x, c.y, c.z), core_offset: id, core_radius: m.radius, bound: h.norm(), points: m }
            }
            Shape::Cylinder { radius, length } => {
                let m = points::rounded_cylinder(*radius, *length);
                let r = m.radius;
                BodyGeom {
                    kind,
                    core: SharedShape::cylinder(0.5 * length - r, radius - r),
                    // Rotation about x by +90° maps parry's y axis onto our z axis.
                    core_offset: Pose::from_rotation(DQuat::from_rotation_x(std::f64::consts::FRAC_PI_2)),
                    core_radius: r,
                    bound: radius.hypot(0.5 * length),
                    points: m,
                }
            }
            Shape::Mesh { .. } => {
                let (hull, _) = shape.to_parry(true)?;
                let verts: Vec<Vector3<f64>> = hull.as_convex_polyhedron().map(|c| c.points().iter().map(|p| to_na(*p)).collect()).unwrap_or_default();
                let bound = verts.iter().map(|v| v.norm()).fold(0.0, f64::max);
                BodyGeom {
                    kind,
                    points: MaterialPoints { radius: 0.0, points: verts.into_iter().map(|v| (v, 1.0)).collect() },
                    core: hull,
                    core_offset: id,
                    core_radius: 0.0,
                    bound,
                }
            }
            Shape::Plane => return Err(ContactError::invalid("", "shape", "a body shape", "plane")),
        })
    }
}

fn recontext(e: ContactError, ctx: &str) -> ContactError {
    match e {
        ContactError::Invalid { field, expected, found, .. } => {
            ContactError::Invalid { context: ctx.to_string(), field, expected, found }
        }
        other => other,
    }
}
