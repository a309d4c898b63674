#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

pub mod error;
pub mod law;
pub mod points;
pub mod shape;
pub mod spec;
pub mod world;

pub use error::ContactError;
pub use law::{
    contact_force, dissipation_for_restitution, friction_coefficient, limit_force, normal_force,
    restitution_for_dissipation, ContactForce, ContactParams, LimitParams,
};
pub use shape::{from_pose, to_pose, Shape};
pub use spec::{pose_from_xyz_rpy, ContactSpec, EnvObjectSpec, EnvironmentSpec, ShapeSpec};
pub use points::{MaterialPoints, MAX_CELLS, ROUNDING, SAMPLE_SPACING};
pub use world::{BodyShape, ContactPoint, ContactWorld, EnvObject};

/// Re-export of the rapier (f64) crate whose parry does the geometry.
pub use rapier3d_f64;
