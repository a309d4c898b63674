//! The contact world: body shapes against static environment objects.

use nalgebra::{Isometry3, Vector3};
use rapier3d_f64::parry::math::Pose;
use rapier3d_f64::parry::query;
use rapier3d_f64::parry::shape::SharedShape;

use crate::error::ContactError;
use crate::law::ContactParams;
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

/// One body-shape / environment-object pair in penetration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactPoint {
    /// Index into the body shapes given to [`ContactWorld::new`].
    pub shape: usize,
    /// Index into the environment objects given to [`ContactWorld::new`].
    pub object: usize,
    /// Deepest point of the body surface inside the object, world frame [m].
    pub point: Vector3<f64>,
    /// Unit normal, world frame: the direction the environment pushes the body.
    pub normal: Vector3<f64>,
    /// Penetration depth δ > 0 [m].
    pub depth: f64,
}

#[derive(Debug, Clone)]
struct Compiled {
    shape: SharedShape,
    /// Pose of the parry shape in the user shape's local frame.
    offset: Pose,
    kind: &'static str,
}

/// Body shapes and environment objects, compiled once into parry geometry.
///
/// Holds no state between calls of [`ContactWorld::detect`] (every call
/// answers from the poses it is given), so results are deterministic and
/// independent of call history.
#[derive(Debug, Clone)]
pub struct ContactWorld {
    body_shapes: Vec<BodyShape>,
    env: Vec<EnvObject>,
    body_geom: Vec<Compiled>,
    /// World poses of the parry environment shapes (object pose ∘ offset).
    env_geom: Vec<(Compiled, Pose)>,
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
            let (shape, offset) = b.shape.to_parry(true).map_err(|e| recontext(e, &ctx))?;
            body_geom.push(Compiled { shape, offset, kind: b.shape.kind() });
        }
        let mut env_geom = Vec::with_capacity(env.len());
        for (j, o) in env.iter().enumerate() {
            let ctx = format!("environment object {j} \"{}\"", o.name);
            validate_pose(&ctx, "pose", &o.pose)?;
            o.shape.validate(&ctx)?;
            o.params.validate(&ctx)?;
            let (shape, offset) = o.shape.to_parry(false).map_err(|e| recontext(e, &ctx))?;
            let world = to_pose(&o.pose) * offset;
            env_geom.push((Compiled { shape, offset, kind: o.shape.kind() }, world));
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

    /// `poses[i]` is the world pose of body shape `i`'s local frame. Clears
    /// `out`, then appends one [`ContactPoint`] for every body-shape /
    /// environment-object pair in penetration (depth > 0), ordered by body
    /// shape index, then object index.
    ///
    /// One point per pair: parry's `query::contact` deepest point (GJK/EPA
    /// for convex pairs, closed form for sphere/plane and support map/plane,
    /// the deepest triangle for meshes). The point is on the body surface
    /// (`Contact::point2`), the normal is parry's `normal1` (outward from the
    /// environment object), the depth `−dist`.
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
            let pose = to_pose(iso) * g.offset;
            for (j, (eg, epose)) in self.env_geom.iter().enumerate() {
                let c = query::contact(epose, eg.shape.as_ref(), &pose, g.shape.as_ref(), 0.0).map_err(|_| {
                    ContactError::Unsupported { shape: i, shape_kind: g.kind, object: j, object_kind: eg.kind }
                })?;
                if let Some(c) = c {
                    let depth = -c.dist;
                    if depth > 0.0 {
                        out.push(ContactPoint {
                            shape: i,
                            object: j,
                            point: to_na(c.point2),
                            normal: to_na(c.normal1).normalize(),
                            depth,
                        });
                    }
                }
            }
        }
        Ok(())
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
