//! Stage 3, contact: the links' collision shapes (URDF `<collision>`) against
//! the static environment of a scenario, in a Rapier/parry collision world
//! posed from the coupled kinematics of stage 1 ([`sinew_contact`]).
//!
//! A shape pair in contact has one or more material points in penetration
//! ([`sinew_contact::ContactWorld::detect`]: a box's corners and edges, a
//! capsule's ends and axis), their forces the gradient of one potential per
//! pair. Each point gets its own force (Hunt–Crossley normal force and
//! Hollars regularized Coulomb friction, both stateless, see
//! `docs/contact.md`) from its own depth and point velocity, and each acts at
//! its point of the body, so it enters Kane's equations as
//! `Q_r = V_p,r · F` for every speed —
//! on a flexible link through the section frame the shape is fixed in, so an
//! impact excites the bone's modes.
//!
//! A shape on a flexible link is posed rigidly by the section at the station
//! of its origin (its component along the beam axis); it does not bend along
//! its own length.
//!
//! The stage itself, posing the shapes and applying the contact forces, is
//! [`Dynamics::fwd_contact`].

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use sinew_contact::{BodyShape, ContactWorld, EnvObject, Shape as CShape};
use sinew_model::{Model, Shape};

use nalgebra::DVector;

use crate::anchor::apply_point_force;
use crate::{Anchor, Dynamics, DynamicsError, anchor_of};

/// Errors building the contact world.
#[derive(Debug, thiserror::Error)]
pub enum ContactSetupError {
    /// A collision shape kind is not supported for contact.
    #[error("link `{body}` collision {index}: {reason}")]
    Unsupported {
        /// Link name.
        body: String,
        /// Index of the `<collision>` in the link.
        index: usize,
        /// Why.
        reason: String,
    },
    /// The contact crate rejected the geometry.
    #[error(transparent)]
    Contact(#[from] sinew_contact::ContactError),
}

/// One active contact point at the last evaluation (a pair in contact has
/// one record per material point in penetration, in detection order).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactRecord {
    /// Body-shape index (see [`ContactSet::shape_names`]).
    pub shape: usize,
    /// Environment object index.
    pub object: usize,
    /// Contact point on the body, world [m].
    pub point: Vector3<f64>,
    /// Unit normal, world: the direction the environment pushes the body.
    pub normal: Vector3<f64>,
    /// Penetration depth of the material point [m].
    pub depth: f64,
    /// Weight of the material point: its stiffness is `weight ×` the
    /// object's stiffness ([`sinew_contact::points`]).
    pub weight: f64,
    /// Normal force magnitude [N].
    pub normal_force: f64,
    /// Total force on the body (normal + friction), world [N].
    pub force: Vector3<f64>,
}

/// Model-derived contact constants: the world and, per body shape, its anchor
/// (index into the dynamics' anchors) and its rotation in the anchor frame.
#[derive(Debug, Clone)]
pub struct ContactSet {
    pub(crate) world: ContactWorld,
    /// Per body shape: anchor index.
    pub(crate) anchor: Vec<usize>,
    /// Per body shape: orientation of the shape in the anchor frame.
    pub(crate) rot: Vec<UnitQuaternion<f64>>,
    /// Per body shape: a display name `<link>.<k>`.
    pub shape_names: Vec<String>,
    /// Environment object names.
    pub object_names: Vec<String>,
    pub(crate) poses: Vec<Isometry3<f64>>,
    pub(crate) points: Vec<sinew_contact::ContactPoint>,
}

/// Collect the moving links' collision shapes as anchors (appended to
/// `anchors`) and build the contact world against `env`.
pub(crate) fn build(model: &Model, deps: &[Vec<usize>], anchors: &mut Vec<Anchor>, env: Vec<EnvObject>) -> Result<ContactSet, ContactSetupError> {
    let mut shapes = Vec::new();
    let mut anchor = Vec::new();
    let mut rot = Vec::new();
    let mut names = Vec::new();
    for (b, body) in model.bodies.iter().enumerate() {
        if deps[b].is_empty() && body.flexible.is_none() {
            continue; // fixed to the world: the environment is static too
        }
        for (k, c) in body.collisions.iter().enumerate() {
            let shape = match &c.shape {
                Shape::Box { size } => CShape::Box { half_extents: size * 0.5 },
                Shape::Sphere { radius } => CShape::Sphere { radius: *radius },
                Shape::Capsule { radius, length } => CShape::Capsule { radius: *radius, length: *length },
                Shape::Cylinder { radius, length } => CShape::Cylinder { radius: *radius, length: *length },
                Shape::Mesh { filename } => {
                    return Err(ContactSetupError::Unsupported {
                        body: body.name.clone(),
                        index: k,
                        reason: format!("mesh `{filename}`: mesh collision geometry on links is not supported yet (use primitives)"),
                    });
                }
            };
            let name = format!("{}.{k}", body.name);
            anchors.push(anchor_of(model, b, &c.origin.translation.vector));
            anchor.push(anchors.len() - 1);
            rot.push(c.origin.rotation);
            shapes.push(BodyShape { body: b, name: name.clone(), shape });
            names.push(name);
        }
    }
    let object_names = env.iter().map(|o| o.name.clone()).collect();
    let n = shapes.len();
    let world = ContactWorld::new(shapes, env)?;
    Ok(ContactSet { world, anchor, rot, shape_names: names, object_names, poses: vec![Isometry3::identity(); n], points: Vec::new() })
}

impl ContactSet {
    /// Contact stiffness energy of one record (one material point),
    /// `w k δ^{n+1}/(n+1)` [J]; the contact energy is its sum over all
    /// records, the potential whose gradient the normal forces are.
    pub fn potential(&self, r: &ContactRecord) -> f64 {
        self.world.params(r.object).map_or(0.0, |p| r.weight * p.stiffness * r.depth.powf(p.exponent + 1.0) / (p.exponent + 1.0))
    }
}

/// World pose of a shape: its anchor frame, then the offset and rotation.
pub(crate) fn pose(origin: &Vector3<f64>, rot_frame: &nalgebra::Matrix3<f64>, offset: &Vector3<f64>, rot: &UnitQuaternion<f64>) -> Isometry3<f64> {
    let r = UnitQuaternion::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(*rot_frame));
    Isometry3::from_parts(Translation3::from(origin + rot_frame * offset), r * rot)
}

impl Dynamics<'_> {
    /// Stage 3, `frames ⇒ contact forces`: pose every collision shape, find
    /// the penetrating pairs and their material points in penetration (several
    /// per pair), and add each point's contact force `F` (normal and friction
    /// from that point's depth and velocity) at its point `p` to the
    /// generalized forces, `Q_r += V_p,r · F`.
    pub fn fwd_contact(&mut self) -> Result<(), DynamicsError> {
        let Some(mut set) = self.contact.take() else {
            self.ws.contacts.clear();
            return Ok(());
        };
        for (i, &a) in set.anchor.iter().enumerate() {
            let f = self.anchor_frame(a);
            set.poses[i] = pose(&f.pos, &f.rot, &self.anchors[a].offset, &set.rot[i]);
        }
        let mut points = std::mem::take(&mut set.points);
        let found = set.world.detect(&set.poses, &mut points).map_err(|e| DynamicsError::Contact(e.to_string()));
        let mut gf = std::mem::replace(&mut self.ws.gen_force, DVector::zeros(0));
        self.ws.contacts.clear();
        if found.is_ok() {
            for c in &points {
                let a = set.anchor[c.shape];
                let fr = self.anchor_frame(a);
                let v = fr.vel + fr.omega.cross(&(c.point - fr.pos));
                let Some(params) = set.world.params(c.object) else { continue };
                // The point's stiffness is its weight times the object's (friction scales with it).
                let params = sinew_contact::ContactParams { stiffness: c.weight * params.stiffness, ..*params };
                let cf = sinew_contact::contact_force(&params, c.depth, &v, &c.normal);
                apply_point_force(fr, &self.anchor_deps[a], &c.point, &cf.total, gf.as_mut_slice());
                self.ws.contacts.push(ContactRecord {
                    shape: c.shape,
                    object: c.object,
                    point: c.point,
                    normal: c.normal,
                    depth: c.depth,
                    weight: c.weight,
                    normal_force: cf.normal,
                    force: cf.total,
                });
            }
        }
        self.ws.gen_force = gf;
        set.points = points;
        self.contact = Some(set);
        found
    }

    /// Stage 3 at an unchanged `(q, u)`: the contacts found last time apply
    /// their forces again (same order, so bitwise the same generalized forces).
    pub(crate) fn reapply_contacts(&mut self) {
        let Some(set) = &self.contact else { return };
        let mut gf = std::mem::replace(&mut self.ws.gen_force, DVector::zeros(0));
        for c in &self.ws.contacts {
            let a = set.anchor[c.shape];
            apply_point_force(self.anchor_frame(a), &self.anchor_deps[a], &c.point, &c.force, gf.as_mut_slice());
        }
        self.ws.gen_force = gf;
    }
}
