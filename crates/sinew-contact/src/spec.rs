//! Serde types of the scenario file's `environment:` list.
//!
//! ```yaml
//! environment:
//!   - name: table
//!     shape: { type: box, half_extents: [0.5, 0.4, 0.02] }
//!     position: [0.4, 0.0, -0.1]
//!     rpy: [0, 0, 0]
//!     contact: { stiffness: 2.0e5, restitution: 0.5, impact_speed: 1.0 }
//! ```
//!
//! Embed [`EnvironmentSpec`] as a field (`environment: EnvironmentSpec`,
//! with `#[serde(default)]` if it is optional) and call
//! [`EnvironmentSpec::compile`].

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{finite, positive, ContactError};
use crate::law::{
    dissipation_for_restitution, exponent_ok, ContactParams, DEFAULT_DYNAMIC_FRICTION, DEFAULT_EXPONENT,
    DEFAULT_IMPACT_SPEED, DEFAULT_RESTITUTION, DEFAULT_STATIC_FRICTION, DEFAULT_STIFFNESS,
    DEFAULT_TRANSITION_VELOCITY,
};
use crate::shape::Shape;
use crate::world::EnvObject;

/// The `environment:` list: static objects the bodies can touch.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct EnvironmentSpec(pub Vec<EnvObjectSpec>);

/// One environment object as written in the scenario file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnvObjectSpec {
    /// Unique name.
    pub name: String,
    /// Shape in the object's local frame.
    pub shape: ShapeSpec,
    /// Origin of the local frame in world coordinates [m]; default `[0, 0, 0]`.
    #[serde(default)]
    pub position: [f64; 3],
    /// Orientation, URDF roll–pitch–yaw about fixed world x, y, z [rad]
    /// (`R = Rz(yaw) Ry(pitch) Rx(roll)`); default `[0, 0, 0]`.
    #[serde(default)]
    pub rpy: [f64; 3],
    /// Contact material; every field optional.
    #[serde(default)]
    pub contact: ContactSpec,
}

/// Shape as written in the scenario file (`type:` tag, snake case).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum ShapeSpec {
    /// `{type: plane}`: the half-space below the local z = 0 plane.
    Plane,
    /// `{type: box, half_extents: [x, y, z]}` [m].
    Box {
        /// Half extents [m].
        half_extents: [f64; 3],
    },
    /// `{type: sphere, radius}` [m].
    Sphere {
        /// Radius [m].
        radius: f64,
    },
    /// `{type: capsule, radius, length}` [m], axis local z, `length` = cylindrical part.
    Capsule {
        /// Radius [m].
        radius: f64,
        /// Cylindrical length [m].
        length: f64,
    },
    /// `{type: cylinder, radius, length}` [m], axis local z.
    Cylinder {
        /// Radius [m].
        radius: f64,
        /// Length [m].
        length: f64,
    },
    /// `{type: mesh, vertices: [[x,y,z],…], triangles: [[i,j,k],…]}`.
    Mesh {
        /// Vertices [m].
        vertices: Vec<[f64; 3]>,
        /// Zero-based vertex index triples.
        triangles: Vec<[u32; 3]>,
    },
}

impl ShapeSpec {
    /// Converts to a validated [`Shape`]; `context` names the owner in errors.
    pub fn compile(&self, context: &str) -> Result<Shape, ContactError> {
        let v = |a: &[f64; 3]| Vector3::new(a[0], a[1], a[2]);
        let s = match self {
            ShapeSpec::Plane => Shape::Plane,
            ShapeSpec::Box { half_extents } => Shape::Box { half_extents: v(half_extents) },
            ShapeSpec::Sphere { radius } => Shape::Sphere { radius: *radius },
            ShapeSpec::Capsule { radius, length } => Shape::Capsule { radius: *radius, length: *length },
            ShapeSpec::Cylinder { radius, length } => Shape::Cylinder { radius: *radius, length: *length },
            ShapeSpec::Mesh { vertices, triangles } => Shape::Mesh {
                vertices: vertices.iter().map(v).collect(),
                triangles: triangles.clone(),
            },
        };
        s.validate(context)?;
        Ok(s)
    }
}

/// Contact material as written in the scenario file; every field optional.
///
/// | field | unit | default |
/// |---|---|---|
/// | `stiffness` | N/m^exponent | 2.0e5 |
/// | `exponent` | – | 1.5 |
/// | `restitution` | – | 0.5 (if `dissipation` is not given) |
/// | `impact_speed` | m/s | 1.0 |
/// | `dissipation` | s/m | from restitution (0.9552 with the defaults) |
/// | `static_friction` | – | 0.8 |
/// | `dynamic_friction` | – | 0.6 |
/// | `transition_velocity` | m/s | 0.01 |
///
/// Give `restitution` (with optional `impact_speed`) or `dissipation`, not
/// both.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactSpec {
    /// k [N/m^n].
    pub stiffness: Option<f64>,
    /// n.
    pub exponent: Option<f64>,
    /// Coefficient of restitution e at `impact_speed`, 0 < e ≤ 1.
    pub restitution: Option<f64>,
    /// Reference normal impact speed for `restitution` [m/s].
    pub impact_speed: Option<f64>,
    /// Hunt–Crossley c [s/m] directly.
    pub dissipation: Option<f64>,
    /// μ_s.
    pub static_friction: Option<f64>,
    /// μ_d ≤ μ_s.
    pub dynamic_friction: Option<f64>,
    /// v_t [m/s].
    pub transition_velocity: Option<f64>,
}

impl ContactSpec {
    /// Fills defaults, converts restitution to dissipation, validates.
    pub fn compile(&self, context: &str) -> Result<ContactParams, ContactError> {
        let stiffness = self.stiffness.unwrap_or(DEFAULT_STIFFNESS);
        let exponent = self.exponent.unwrap_or(DEFAULT_EXPONENT);
        positive(context, "contact.stiffness", stiffness)?;
        exponent_ok(context, "contact.exponent", exponent)?;
        let dissipation = match (self.dissipation, self.restitution) {
            (Some(_), Some(e)) => {
                return Err(ContactError::invalid(
                    context,
                    "contact.restitution",
                    "either restitution or dissipation, not both",
                    format!("restitution {e} and dissipation {}", self.dissipation.unwrap_or(f64::NAN)),
                ));
            }
            (Some(c), None) => {
                if self.impact_speed.is_some() {
                    return Err(ContactError::invalid(
                        context,
                        "contact.impact_speed",
                        "impact_speed only together with restitution",
                        format!("impact_speed with dissipation {c}"),
                    ));
                }
                c
            }
            (None, e) => {
                let e = e.unwrap_or(DEFAULT_RESTITUTION);
                let v = self.impact_speed.unwrap_or(DEFAULT_IMPACT_SPEED);
                if !(e > 0.0 && e <= 1.0) {
                    return Err(ContactError::invalid(context, "contact.restitution", "a number in (0, 1]", e));
                }
                positive(context, "contact.impact_speed", v)?;
                dissipation_for_restitution(e, v, exponent).map_err(|err| match err {
                    ContactError::Invalid { field, expected, found, .. } => ContactError::Invalid {
                        context: context.to_string(),
                        field: format!("contact.{field}"),
                        expected,
                        found,
                    },
                    other => other,
                })?
            }
        };
        let p = ContactParams {
            stiffness,
            exponent,
            dissipation,
            static_friction: self.static_friction.unwrap_or(DEFAULT_STATIC_FRICTION),
            dynamic_friction: self.dynamic_friction.unwrap_or(DEFAULT_DYNAMIC_FRICTION),
            transition_velocity: self.transition_velocity.unwrap_or(DEFAULT_TRANSITION_VELOCITY),
        };
        p.validate(context)?;
        Ok(p)
    }
}

impl EnvObjectSpec {
    /// Validates and converts one object.
    pub fn compile(&self) -> Result<EnvObject, ContactError> {
        let ctx = format!("environment object \"{}\"", self.name);
        if self.name.trim().is_empty() {
            return Err(ContactError::invalid(ctx, "name", "a non-empty name", "\"\""));
        }
        for (i, axis) in ["x", "y", "z"].iter().enumerate() {
            finite(&ctx, &format!("position.{axis}"), self.position[i])?;
        }
        for (i, axis) in ["roll", "pitch", "yaw"].iter().enumerate() {
            finite(&ctx, &format!("rpy.{axis}"), self.rpy[i])?;
        }
        let shape = self.shape.compile(&ctx)?;
        let params = self.contact.compile(&ctx)?;
        Ok(EnvObject { name: self.name.clone(), pose: pose_from_xyz_rpy(self.position, self.rpy), shape, params })
    }
}

impl EnvironmentSpec {
    /// Validates every object (and that names are unique) and converts them,
    /// in file order.
    pub fn compile(&self) -> Result<Vec<EnvObject>, ContactError> {
        let mut out: Vec<EnvObject> = Vec::with_capacity(self.0.len());
        for o in &self.0 {
            if out.iter().any(|p| p.name == o.name) {
                return Err(ContactError::invalid(
                    format!("environment object \"{}\"", o.name),
                    "name",
                    "a name unique within environment",
                    format!("\"{}\" (duplicate)", o.name),
                ));
            }
            out.push(o.compile()?);
        }
        Ok(out)
    }
}

/// URDF origin → isometry: `R = Rz(yaw) Ry(pitch) Rx(roll)`, then translate.
pub fn pose_from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(xyz[0], xyz[1], xyz[2]),
        UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
    )
}
