//! The YAML model format, as read (before validation and compilation).
//!
//! Every struct rejects unknown fields. Units are SI unless a field's name
//! says otherwise (`pigeon_mm_deg`). See `docs/model-format.md` for the full
//! reference with defaults and an example.

use std::fmt;
use std::path::PathBuf;

use serde::de::{self, MapAccess, Visitor};
use serde::{Deserialize, Deserializer};
use sinew_function::FunctionSpec;

/// Top level of a model YAML file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelSpec {
    /// Model name.
    pub name: String,
    /// Path of the URDF, relative to the YAML file's directory.
    pub urdf: PathBuf,
    /// Gravitational acceleration in the world frame [m/s²]. Default `[0, 0, -9.81]`.
    #[serde(default = "default_gravity")]
    pub gravity: [f64; 3],
    /// URDF links to model as Euler–Bernoulli beams. Default: none.
    #[serde(default)]
    pub flexible_links: Vec<FlexibleLinkSpec>,
    /// Passive joint moments, paper eq. 2.14. Default: none.
    #[serde(default)]
    pub passive_joint_moments: Vec<PassiveMomentSpec>,
    /// Musculotendon actuators. Default: none.
    #[serde(default)]
    pub muscles: Vec<MuscleSpec>,
    /// Compliant stops at the URDF `<limit>`s. Default: enforced, with the
    /// default law (see [`JointLimitsSpec`]).
    #[serde(default)]
    pub joint_limits: JointLimitsSpec,
    /// URDF `fixed` joints that move as OpenSim CustomJoints. Default: none.
    #[serde(default)]
    pub custom_joints: Vec<CustomJointSpec>,
    /// Coordinates of custom joints that follow another coordinate
    /// (OpenSim's CoordinateCouplerConstraint). Default: none.
    #[serde(default)]
    pub coupled_coordinates: Vec<CoupledCoordinateSpec>,
    /// Provenance of a model made by `sinew import`: the OpenSim file and what
    /// of it was left out or approximated. Informative (`sinew check` prints it). Optional.
    #[serde(default)]
    pub import: Option<ImportSpec>,
    /// Surfaces muscle paths wrap over (OpenSim's WrapCylinder, WrapSphere,
    /// WrapEllipsoid), named by `muscles[].path.wraps`. Default: none.
    #[serde(default)]
    pub wrap_surfaces: Vec<WrapSurfaceSpec>,
}

/// `import:` of an imported model: where it came from and what did not carry over.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ImportSpec {
    /// The `.osim` file it was imported from (beside the YAML).
    pub source: String,
    /// Elements of the `.osim` file not in the model. Default: none.
    #[serde(default)]
    pub left_out: Vec<ImportItemSpec>,
    /// Elements in the model, but not exactly as OpenSim computes them. Default: none.
    #[serde(default)]
    pub approximated: Vec<ImportItemSpec>,
}

/// One element of the `.osim` file in an [`ImportSpec`] list.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ImportItemSpec {
    /// OpenSim class or property, e.g. `HuntCrossleyForce`.
    pub element: String,
    /// Its name (may be empty).
    #[serde(default)]
    pub name: String,
    /// 1-based line in the `.osim` file.
    pub line: u32,
    /// Why it was left out, or how it was approximated.
    pub reason: String,
}

/// A wrap surface fixed in a link (OpenSim's WrapObject): a cylinder along
/// its frame's z axis, a sphere or an ellipsoid, centred at its frame's origin.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WrapSurfaceSpec {
    /// Name, unique among the wrap surfaces.
    pub name: String,
    /// URDF link it is fixed in (on a flexible link its frame moves and turns
    /// with the bent bone at the station of its origin along the axis).
    pub body: String,
    /// `cylinder`, `sphere` or `ellipsoid`.
    pub shape: WrapShapeName,
    /// Radius [m] (cylinder, sphere).
    #[serde(default)]
    pub radius: Option<f64>,
    /// Length along the frame's z axis [m] (cylinder).
    #[serde(default)]
    pub length: Option<f64>,
    /// Semi-axes along the frame's x, y, z [m] (ellipsoid).
    #[serde(default)]
    pub semi_axes: Option<[f64; 3]>,
    /// The surface frame's origin in the link frame [m]. Default 0.
    #[serde(default)]
    pub translation: [f64; 3],
    /// Body-fixed X-Y-Z Euler angles of the surface frame in the link frame [rad],
    /// `R = Rx Ry Rz` (OpenSim's `xyz_body_rotation`). Default 0.
    #[serde(default)]
    pub orientation: [f64; 3],
    /// OpenSim's `quadrant`: `all` (or `All`, `ALL`, `Unassigned`), `x`/`+x`, `-x`,
    /// `y`/`+y`, `-y`, `z`/`+z`, `-z` (upper case too). Default `all`.
    #[serde(default)]
    pub quadrant: Option<String>,
}

/// The shape of a wrap surface.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WrapShapeName {
    /// Circular cylinder along z: `radius`, `length`.
    Cylinder,
    /// Sphere: `radius`.
    Sphere,
    /// Ellipsoid: `semi_axes`.
    Ellipsoid,
}

/// A custom joint: a URDF joint of type `fixed` whose `<origin>` is the
/// parent frame F, moving as OpenSim's CustomJoint (see `docs/model-format.md`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CustomJointSpec {
    /// URDF joint name (type `fixed`).
    pub joint: String,
    /// `custom` (the six axes below) or a built-in OpenSim joint type that
    /// sets them: `pin`, `slider`, `universal`, `ball`, `gimbal`, `free`, `planar`. Default `custom`.
    #[serde(rename = "type", default)]
    pub kind: CustomJointType,
    /// The joint's coordinates, in order.
    pub coordinates: Vec<CoordinateSpec>,
    /// First rotation (body-fixed sequence). Default: about x, constant 0.
    #[serde(default)]
    pub rotation1: Option<TransformAxisSpec>,
    /// Second rotation. Default: about y, constant 0.
    #[serde(default)]
    pub rotation2: Option<TransformAxisSpec>,
    /// Third rotation. Default: about z, constant 0.
    #[serde(default)]
    pub rotation3: Option<TransformAxisSpec>,
    /// First translation (along an axis of F). Default: along x, constant 0.
    #[serde(default)]
    pub translation1: Option<TransformAxisSpec>,
    /// Second translation. Default: along y, constant 0.
    #[serde(default)]
    pub translation2: Option<TransformAxisSpec>,
    /// Third translation. Default: along z, constant 0.
    #[serde(default)]
    pub translation3: Option<TransformAxisSpec>,
    /// The child frame M in the child link's frame (OpenSim's child offset frame). Default: the link frame.
    #[serde(default)]
    pub child_frame: OffsetFrameSpec,
}

/// Custom joint types: `custom`, or OpenSim's built-in joints as the
/// SpatialTransform OpenSim gives them.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CustomJointType {
    /// The six axes as given.
    #[default]
    Custom,
    /// PinJoint: rotation about z of F (1 coordinate).
    Pin,
    /// SliderJoint: translation along x of F (1).
    Slider,
    /// UniversalJoint: rotations about x, then y (2).
    Universal,
    /// BallJoint: body-fixed rotations about x, y, z (3).
    Ball,
    /// GimbalJoint: body-fixed rotations about x, y, z (3).
    Gimbal,
    /// FreeJoint: rotations about x, y, z, then translations along x, y, z of F (6).
    Free,
    /// PlanarJoint: rotation about z, translations along x, y of F (3).
    Planar,
}

/// A coordinate of a custom joint.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CoordinateSpec {
    /// Name, unique among the model's coordinates and moving joints.
    pub name: String,
    /// Default value [rad or m by motion type]. Default 0.
    #[serde(default)]
    pub default: f64,
    /// Range `[lo, hi]` [rad or m]. Optional.
    #[serde(default)]
    pub range: Option<[f64; 2]>,
    /// The default must lie in `range` (OpenSim's `clamped`). Default false.
    #[serde(default)]
    pub clamped: bool,
    /// Fixed at `default`, not a generalized coordinate (OpenSim's `locked`). Default false.
    #[serde(default)]
    pub locked: bool,
}

/// One axis of a custom joint: `s = function(coordinate)`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TransformAxisSpec {
    /// Axis direction (normalized on load): a rotation's in the frame after
    /// the previous rotations, a translation's in F.
    pub axis: [f64; 3],
    /// The coordinate driving it. Optional: without one the function is evaluated at 0.
    #[serde(default)]
    pub coordinate: Option<String>,
    /// `s = f(q)` [rad or m]. Default: `{ linear: { slope: 1, intercept: 0 } }`
    /// with a coordinate, `{ constant: 0 }` without.
    #[serde(default)]
    pub function: Option<FunctionSpec>,
}

/// An offset frame in a link frame, as OpenSim writes it.
#[derive(Debug, Clone, Copy, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OffsetFrameSpec {
    /// Origin in the link frame [m]. Default 0.
    #[serde(default)]
    pub translation: [f64; 3],
    /// Body-fixed X-Y-Z Euler angles [rad], `R = Rx Ry Rz`. Default 0.
    #[serde(default)]
    pub orientation: [f64; 3],
}

/// A coupled coordinate: `dependent = scale · function(independent)`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CoupledCoordinateSpec {
    /// A custom joint's coordinate, eliminated from the generalized coordinates.
    pub dependent: String,
    /// The coordinate it follows (a custom joint's, or a single-coordinate URDF joint's name).
    pub independent: String,
    /// `f` [unit of dependent per unit of independent].
    pub function: FunctionSpec,
    /// Scale factor (dimensionless). Default 1.
    #[serde(default = "default_scale")]
    pub scale: f64,
}

fn default_scale() -> f64 {
    1.0
}

/// Joint limits: a compliant one-sided stop at each URDF `<limit lower upper>`
/// of a revolute or prismatic joint, `Q = −k δⁿ (1 + 3/2 c δ̇)` (Hunt–Crossley
/// form, never pulling), `δ` the penetration beyond the limit.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointLimitsSpec {
    /// Whether the limits act. Default `true`.
    #[serde(default = "default_true")]
    pub enforce: bool,
    /// k [N m/radⁿ for revolute, N/mⁿ for prismatic]. Default 5e4.
    #[serde(default = "default_limit_stiffness")]
    pub stiffness: f64,
    /// n (dimensionless). Default 1.
    #[serde(default = "default_limit_exponent")]
    pub exponent: f64,
    /// c [s/rad or s/m]. Default 0.5.
    #[serde(default = "default_limit_dissipation")]
    pub dissipation: f64,
}

impl Default for JointLimitsSpec {
    fn default() -> Self {
        JointLimitsSpec {
            enforce: true,
            stiffness: default_limit_stiffness(),
            exponent: default_limit_exponent(),
            dissipation: default_limit_dissipation(),
        }
    }
}

fn default_true() -> bool {
    true
}
fn default_limit_stiffness() -> f64 {
    5.0e4
}
fn default_limit_exponent() -> f64 {
    1.0
}
fn default_limit_dissipation() -> f64 {
    0.5
}
fn default_planes() -> i64 {
    1
}

fn default_gravity() -> [f64; 3] {
    [0.0, 0.0, -9.81]
}
fn default_axis() -> [f64; 3] {
    [1.0, 0.0, 0.0]
}
fn default_bending() -> [f64; 3] {
    [0.0, 1.0, 0.0]
}
fn default_elements() -> i64 {
    1
}

/// A flexible link: a URDF link whose body is an Euler–Bernoulli beam.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FlexibleLinkSpec {
    /// URDF link name.
    pub link: String,
    /// Beam length L [m], from the link frame origin along `axis`.
    pub length: f64,
    /// Undeformed neutral axis, link frame (normalized on load). Default `[1, 0, 0]`.
    #[serde(default = "default_axis")]
    pub axis: [f64; 3],
    /// Bending (deflection) direction, link frame, ⟂ `axis` (normalized on load). Default `[0, 1, 0]`.
    #[serde(default = "default_bending")]
    pub bending_direction: [f64; 3],
    /// Young's modulus E [Pa].
    pub youngs_modulus: f64,
    /// Second moment of area I [m⁴], uniform. Required unless `section`
    /// gives it along the link (then it must be absent).
    #[serde(default)]
    pub second_moment_of_area: Option<f64>,
    /// Mass per unit length ρ [kg/m]. Alternative: `density` and `area`.
    /// Default: URDF link mass / `length`.
    #[serde(default)]
    pub mass_per_length: Option<f64>,
    /// Density [kg/m³]; with `area`, gives ρ = density · area.
    #[serde(default)]
    pub density: Option<f64>,
    /// Cross-section area [m²]; with `density`.
    #[serde(default)]
    pub area: Option<f64>,
    /// Distance from the neutral axis to the surface c [m], for strain ε = −c w'';
    /// also the section's outer semi-axis along `bending_direction`.
    /// Required unless `section` gives it along the link (then it must be absent).
    #[serde(default)]
    pub surface_distance: Option<f64>,
    /// The section's outer semi-axis along `axis × bending_direction` [m]
    /// (elliptical section, `surface_distance` the other). Default: `surface_distance` (circle).
    #[serde(default)]
    pub surface_distance_2: Option<f64>,
    /// Poisson's ratio ν of the bone for the transverse contraction under axial
    /// stress (dimensionless), for the principal surface strains. Default 0.3.
    #[serde(default)]
    pub poissons_ratio: Option<f64>,
    /// Number of Hermite elements. Default 1.
    #[serde(default = "default_elements")]
    pub elements: i64,
    /// Distributed viscous damping γ [N s/m²] (mass-proportional: `C = γ ∫NNᵀ`). Default 0.
    #[serde(default)]
    pub damping: f64,
    /// Stiffness-proportional bending damping β [s] (`C += β K`, Rayleigh
    /// damping; the damping ratio of mode k is `β ω_k / 2`, so it damps the
    /// high element modes most). Default 0.
    #[serde(default)]
    pub stiffness_damping: f64,
    /// Yield strain (dimensionless). Optional.
    #[serde(default)]
    pub yield_strain: Option<f64>,
    /// A rigid body carried at the beam tip. Optional.
    #[serde(default)]
    pub tip_body: Option<TipBodySpec>,
    /// Number of bending planes, 1 (toward `bending_direction` only) or 2 (also
    /// toward `axis × bending_direction`). Default 1.
    #[serde(default = "default_planes")]
    pub bending_planes: i64,
    /// Second moment of area for bending toward `axis × bending_direction` [m⁴].
    /// Default: `second_moment_of_area`.
    #[serde(default)]
    pub second_moment_of_area_2: Option<f64>,
    /// Mass moment of inertia of the cross-section about the axis, per unit
    /// length, i_p [kg m] (the segment's, soft tissue included). Default 0
    /// (required > 0 with `torsion`).
    #[serde(default)]
    pub rotary_inertia_per_length: Option<f64>,
    /// Twist about the axis (linear elements). Optional: no twist if absent.
    #[serde(default)]
    pub torsion: Option<TorsionSpec>,
    /// Axial stretch (linear elements). Optional: inextensible if absent.
    #[serde(default)]
    pub axial: Option<AxialSpec>,
    /// Axial shortening of the bent neutral axis in the kinematics, which
    /// gives centrifugal and axial-load (geometric) stiffening. Default `true`.
    #[serde(default = "default_true")]
    pub geometric_stiffening: bool,
    /// A section that varies along the link: a table of stations, linearly
    /// interpolated. Optional: a uniform section if absent.
    #[serde(default)]
    pub section: Option<SectionSpec>,
}

/// A flexible link's section along its length: a table with a header of
/// column names, given as a CSV file or inline. Columns (SI):
/// `x` [m] station from the clamp along the axis (required, non-decreasing,
/// from ≤ 0 to ≥ the link length; a station twice is a step),
/// `second_moment_of_area` [m⁴] (required), `second_moment_of_area_2` [m⁴],
/// `torsion_constant` [m⁴], `area` [m²] (bone area, for the stretch stiffness
/// E A), `mass_per_length` [kg/m], `surface_distance` [m]. Each optional
/// column replaces the link's uniform value of the same name, which must then
/// be absent. The columns that `sinew section` writes for information
/// (`centroid_u`, `centroid_v`, `i_uu`, `i_vv`, `i_uv`, `i_1`, `i_2`,
/// `principal_angle`, `surface_distance_2`, `perimeter`) are read and ignored.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SectionSpec {
    /// CSV file, relative to the model YAML: a header line of column names,
    /// then one row per station; `#` starts a comment line.
    #[serde(default)]
    pub table: Option<std::path::PathBuf>,
    /// Inline alternative to `table`: the column names.
    #[serde(default)]
    pub columns: Option<Vec<String>>,
    /// Inline alternative to `table`: one row of numbers per station.
    #[serde(default)]
    pub rows: Option<Vec<Vec<f64>>>,
}

/// Torsion of a flexible link: strain energy `½ ∫ GJ φ'² dx`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TorsionSpec {
    /// Shear modulus G [Pa].
    pub shear_modulus: f64,
    /// Torsion constant J [m⁴] (polar moment of area for a circular tube).
    /// Required unless the link's `section` table gives it.
    #[serde(default)]
    pub torsion_constant: Option<f64>,
    /// Mass moment of inertia about the axis per length i_p [kg m]; an
    /// alternative place for the link's `rotary_inertia_per_length`.
    #[serde(default)]
    pub rotary_inertia_per_length: Option<f64>,
    /// Stiffness-proportional damping β [s]: `C = β K_torsion`. Default 0.
    #[serde(default)]
    pub damping: f64,
}

/// Axial stretch of a flexible link: strain energy `½ ∫ EA u_a'² dx`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxialSpec {
    /// Cross-section area A [m²] (bone only). Default: the link's `area`.
    #[serde(default)]
    pub area: Option<f64>,
    /// Stiffness-proportional damping β [s]: `C = β K_axial`. Default 0.
    #[serde(default)]
    pub damping: f64,
}

/// A rigid body fixed to a beam's tip (the paper's load M_w, J_w).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TipBodySpec {
    /// Mass [kg].
    pub mass: f64,
    /// Inertia about the tip point [kg m²]: a number (isotropic) or the six
    /// components in the link frame. Default 0 (a point mass).
    #[serde(default)]
    pub inertia: InertiaSpec,
    /// Centre of mass relative to the tip point, link frame [m]. Default `[0, 0, 0]`.
    #[serde(default)]
    pub com_offset: [f64; 3],
}

/// Inertia tensor components [kg m²].
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InertiaComponents {
    /// I_xx [kg m²].
    pub ixx: f64,
    /// I_yy [kg m²].
    pub iyy: f64,
    /// I_zz [kg m²].
    pub izz: f64,
    /// I_xy [kg m²]. Default 0.
    #[serde(default)]
    pub ixy: f64,
    /// I_xz [kg m²]. Default 0.
    #[serde(default)]
    pub ixz: f64,
    /// I_yz [kg m²]. Default 0.
    #[serde(default)]
    pub iyz: f64,
}

/// An inertia given as a scalar (isotropic) or as components.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum InertiaSpec {
    /// `J · 1` [kg m²].
    Isotropic(f64),
    /// Full tensor.
    Components(InertiaComponents),
}

impl Default for InertiaSpec {
    fn default() -> Self {
        InertiaSpec::Isotropic(0.0)
    }
}

impl<'de> Deserialize<'de> for InertiaSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = InertiaSpec;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a number [kg m²] or a map {ixx, iyy, izz, ixy, ixz, iyz}")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<InertiaSpec, E> {
                Ok(InertiaSpec::Isotropic(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<InertiaSpec, E> {
                Ok(InertiaSpec::Isotropic(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<InertiaSpec, E> {
                Ok(InertiaSpec::Isotropic(v as f64))
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<InertiaSpec, A::Error> {
                InertiaComponents::deserialize(de::value::MapAccessDeserializer::new(map))
                    .map(InertiaSpec::Components)
            }
        }
        d.deserialize_any(V)
    }
}

/// Passive joint moment, paper eq. 2.14:
/// `M = k1 exp(−k2 (θ − θmin)) − k3 exp(−k4 (θmax − θ)) − c θ̇`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PassiveMomentSpec {
    /// URDF joint name.
    pub joint: String,
    /// k1 [N m].
    pub k1: f64,
    /// k2 [1/rad].
    pub k2: f64,
    /// k3 [N m].
    pub k3: f64,
    /// k4 [1/rad].
    pub k4: f64,
    /// Joint damping c [N m s/rad]. Default 0.
    #[serde(default)]
    pub c: f64,
    /// θmin [rad].
    pub theta_min: f64,
    /// θmax [rad].
    pub theta_max: f64,
}

fn default_vmax() -> f64 {
    10.0
}

/// A musculotendon actuator: sinew's own muscle model (the default) or one of OpenSim's
/// muscle classes with OpenSim's equations and property names, selected by `model`. Which
/// fields a muscle may have depends on its model (`docs/model-format.md`); the loader
/// refuses a field of another model.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MuscleSpec {
    /// Name (unique).
    pub name: String,
    /// The muscle model. Default `sinew`.
    #[serde(default)]
    pub model: MuscleModelName,
    /// F_o [N].
    pub max_isometric_force: f64,
    /// l_o [m].
    pub optimal_fiber_length: f64,
    /// l_ts [m].
    pub tendon_slack_length: f64,
    /// α_o [rad] (sinew's name). Default 0.
    #[serde(default)]
    pub pennation_at_optimal: Option<f64>,
    /// v_max [optimal fiber lengths per second]. Default 10 (sinew and every OpenSim class).
    #[serde(default = "default_vmax")]
    pub max_contraction_velocity: f64,
    /// Muscle mass M_m [kg] (sinew). Default: `sinew-muscle`'s PCSA-based estimate.
    #[serde(default)]
    pub mass: Option<f64>,
    /// Fiber damping B_m [N s/m] (sinew). Default 0.1 F_o / (v_max l_o) (Millard 2012).
    #[serde(default)]
    pub damping: Option<f64>,
    /// Activation dynamics (eq. 1.1; sinew, required there).
    #[serde(default)]
    pub activation: Option<ActivationSpec>,
    /// Tendon model (sinew, required there).
    #[serde(default)]
    pub tendon: Option<TendonSpec>,
    /// Active force-length curve f_l (sinew, required there).
    #[serde(default)]
    pub active_force_length: Option<ActiveForceLengthSpec>,
    /// Passive force-length curve F_pe / F_o (sinew, required there).
    #[serde(default)]
    pub passive_force_length: Option<PassiveForceLengthSpec>,
    /// Force-velocity curve f_v (sinew, required there).
    #[serde(default)]
    pub force_velocity: Option<ForceVelocitySpec>,
    /// α_o [rad] (OpenSim's name, every `opensim_*` model). Default 0.
    #[serde(default)]
    pub pennation_angle_at_optimal: Option<f64>,
    /// τ_a [s].
    #[serde(default)]
    pub activation_time_constant: Option<f64>,
    /// τ_d [s].
    #[serde(default)]
    pub deactivation_time_constant: Option<f64>,
    /// a_min [-] (Thelen, Millard).
    #[serde(default)]
    pub minimum_activation: Option<f64>,
    /// α_max [rad] (Thelen, Millard).
    #[serde(default)]
    pub maximum_pennation_angle: Option<f64>,
    /// Thelen: tendon strain at F_o [-].
    #[serde(default, rename = "FmaxTendonStrain")]
    pub fmax_tendon_strain: Option<f64>,
    /// Thelen: passive fiber strain at F_o [-].
    #[serde(default, rename = "FmaxMuscleStrain")]
    pub fmax_muscle_strain: Option<f64>,
    /// Thelen: active force-length shape γ [-].
    #[serde(default, rename = "KshapeActive")]
    pub kshape_active: Option<f64>,
    /// Thelen: passive exponential shape k_PE [-].
    #[serde(default, rename = "KshapePassive")]
    pub kshape_passive: Option<f64>,
    /// Thelen: force-velocity shape A_f [-].
    #[serde(default, rename = "Af")]
    pub af: Option<f64>,
    /// Thelen: maximum eccentric force multiplier F_len [-].
    #[serde(default, rename = "Flen")]
    pub flen: Option<f64>,
    /// Thelen: force-velocity linear extrapolation threshold [-].
    #[serde(default)]
    pub fv_linear_extrap_threshold: Option<f64>,
    /// Millard, DeGroote: fiber damping β [-] (force F_o β ṽ).
    #[serde(default)]
    pub fiber_damping: Option<f64>,
    /// Millard, DeGroote: rigid tendon.
    #[serde(default)]
    pub ignore_tendon_compliance: Option<bool>,
    /// Millard: `ActiveForceLengthCurve`.
    #[serde(default)]
    pub active_force_length_curve: Option<ActiveForceLengthCurveSpec>,
    /// Millard: `ForceVelocityCurve`.
    #[serde(default)]
    pub force_velocity_curve: Option<ForceVelocityCurveSpec>,
    /// Millard: `FiberForceLengthCurve`.
    #[serde(default)]
    pub fiber_force_length_curve: Option<FiberForceLengthCurveSpec>,
    /// Millard: `TendonForceLengthCurve`.
    #[serde(default)]
    pub tendon_force_length_curve: Option<TendonForceLengthCurveSpec>,
    /// DeGroote: active force-length width scale [-].
    #[serde(default)]
    pub active_force_width_scale: Option<f64>,
    /// DeGroote: passive fiber strain at F_o [-].
    #[serde(default)]
    pub passive_fiber_strain_at_one_norm_force: Option<f64>,
    /// DeGroote: tendon strain at F_o [-].
    #[serde(default)]
    pub tendon_strain_at_one_norm_force: Option<f64>,
    /// DeGroote: zero passive fiber force.
    #[serde(default)]
    pub ignore_passive_fiber_force: Option<bool>,
    /// DeGroote: activation tanh smoothing b [-].
    #[serde(default)]
    pub activation_dynamics_smoothing: Option<f64>,
    /// Path: length and moment arms.
    pub path: PathSpec,
}

/// Which muscle model a muscle uses.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MuscleModelName {
    /// sinew's own model (paper §1): fiber mass (eq. 1.3), Zajac activation (eq. 1.1).
    #[default]
    Sinew,
    /// OpenSim's `Thelen2003Muscle`.
    OpensimThelen2003,
    /// OpenSim's `Millard2012EquilibriumMuscle`.
    OpensimMillard2012,
    /// OpenSim's `DeGrooteFregly2016Muscle` (explicit tendon compliance dynamics).
    OpensimDegroote2016,
}

impl MuscleModelName {
    /// The name as written in the YAML.
    pub fn as_str(self) -> &'static str {
        match self {
            MuscleModelName::Sinew => "sinew",
            MuscleModelName::OpensimThelen2003 => "opensim_thelen2003",
            MuscleModelName::OpensimMillard2012 => "opensim_millard2012",
            MuscleModelName::OpensimDegroote2016 => "opensim_degroote2016",
        }
    }
}

/// Millard's `ActiveForceLengthCurve` properties (OpenSim names; absent = OpenSim default).
#[derive(Debug, Clone, Copy, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActiveForceLengthCurveSpec {
    /// [-], default 0.4441.
    pub min_norm_active_fiber_length: Option<f64>,
    /// [-], default 0.73.
    pub transition_norm_fiber_length: Option<f64>,
    /// [-], default 1.8123.
    pub max_norm_active_fiber_length: Option<f64>,
    /// [-], default 0.8616.
    pub shallow_ascending_slope: Option<f64>,
    /// [-], default 0.1.
    pub minimum_value: Option<f64>,
}

/// Millard's `ForceVelocityCurve` properties (OpenSim names; absent = OpenSim default).
#[derive(Debug, Clone, Copy, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ForceVelocityCurveSpec {
    /// [-], default 0.1.
    pub concentric_slope_at_vmax: Option<f64>,
    /// [-], default 0.25.
    pub concentric_slope_near_vmax: Option<f64>,
    /// [-], default 5.
    pub isometric_slope: Option<f64>,
    /// [-], default 0.1.
    pub eccentric_slope_at_vmax: Option<f64>,
    /// [-], default 0.15.
    pub eccentric_slope_near_vmax: Option<f64>,
    /// [-], default 1.4.
    pub max_eccentric_velocity_force_multiplier: Option<f64>,
    /// [-], default 0.6.
    pub concentric_curviness: Option<f64>,
    /// [-], default 0.9.
    pub eccentric_curviness: Option<f64>,
}

/// Millard's `FiberForceLengthCurve` properties (OpenSim names; absent = OpenSim default).
#[derive(Debug, Clone, Copy, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FiberForceLengthCurveSpec {
    /// [-], default 0.
    pub strain_at_zero_force: Option<f64>,
    /// [-], default 0.7.
    pub strain_at_one_norm_force: Option<f64>,
    /// [-], default computed (`2/(e_iso − e_0)` with the other two).
    pub stiffness_at_low_force: Option<f64>,
    /// [-], default computed.
    pub stiffness_at_one_norm_force: Option<f64>,
    /// [-], default computed.
    pub curviness: Option<f64>,
}

/// Millard's `TendonForceLengthCurve` properties (OpenSim names; absent = OpenSim default).
#[derive(Debug, Clone, Copy, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TendonForceLengthCurveSpec {
    /// [-], default 0.049.
    pub strain_at_one_norm_force: Option<f64>,
    /// [-], default computed (`1.375/e_0` with the other two).
    pub stiffness_at_one_norm_force: Option<f64>,
    /// [-], default computed.
    pub norm_force_at_toe_end: Option<f64>,
    /// [-], default computed.
    pub curviness: Option<f64>,
}

/// Activation time constants (eq. 1.1).
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActivationSpec {
    /// τ_act [s].
    pub tau_act: f64,
    /// τ_deact [s].
    pub tau_deact: f64,
}

/// Tendon force-strain model, selected by `model:`.
#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "model", rename_all = "snake_case", deny_unknown_fields)]
pub enum TendonSpec {
    /// Thelen 2003 (OpenSim): exponential toe, linear above.
    Thelen2003 {
        /// Tendon strain at F_o (dimensionless).
        strain_at_max_force: f64,
    },
    /// The paper's eq. 1.2: `K_t = k_te F_t + k_tl` below `F_tc`, `k_s = k_te F_tc + k_tl` above.
    Eq12 {
        /// k_te [1/m].
        k_te: f64,
        /// k_tl [N/m].
        k_tl: f64,
        /// F_tc [N].
        f_tc: f64,
    },
}

/// Active force-length curve.
#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "model", rename_all = "snake_case", deny_unknown_fields)]
pub enum ActiveForceLengthSpec {
    /// `exp(−(l̃ − 1)² / gamma)`.
    Thelen2003 {
        /// Shape factor γ (dimensionless).
        gamma: f64,
    },
    /// Spline of f_l over l̃ = l_m / l_o.
    Spline {
        /// Normalized fiber lengths.
        x: Vec<f64>,
        /// Normalized forces.
        y: Vec<f64>,
    },
}

/// Passive force-length curve.
#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "model", rename_all = "snake_case", deny_unknown_fields)]
pub enum PassiveForceLengthSpec {
    /// `(exp(k_pe (l̃ − 1)/e0) − 1)/(exp(k_pe) − 1)` for l̃ > 1.
    Thelen2003 {
        /// Exponential shape k_pe (dimensionless).
        k_pe: f64,
        /// Fiber strain at F_o, e0 (dimensionless).
        e0: f64,
    },
    /// Spline of F_pe/F_o over l̃.
    Spline {
        /// Normalized fiber lengths.
        x: Vec<f64>,
        /// Normalized forces.
        y: Vec<f64>,
    },
}

/// Force-velocity curve.
#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "model", rename_all = "snake_case", deny_unknown_fields)]
pub enum ForceVelocitySpec {
    /// Thelen 2003 hyperbola.
    Thelen2003 {
        /// Shape factor A_f (dimensionless).
        af: f64,
        /// Maximum eccentric force multiplier f_len (dimensionless).
        flen: f64,
    },
    /// Spline of f_v over normalized velocity v / (v_max l_o).
    Spline {
        /// Normalized velocities.
        x: Vec<f64>,
        /// Force multipliers.
        y: Vec<f64>,
    },
}

/// Musculotendon path: either `length_at_zero` plus `moment_arms`
/// (polynomials per joint), or `points` (a geometric path through via points).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PathSpec {
    /// l_mt with every crossed joint at 0 [m].
    #[serde(default)]
    pub length_at_zero: Option<f64>,
    /// Moment arm per crossed joint.
    #[serde(default)]
    pub moment_arms: Option<Vec<MomentArmSpec>>,
    /// Origin, via points and insertion, in order: `l_mt = Σ |p_{k+1} − p_k|`.
    #[serde(default)]
    pub points: Option<Vec<PathPointSpec>>,
    /// Wrap surfaces the path may pass over, in order (OpenSim's PathWrapSet).
    /// Only with `points`. Default: none.
    #[serde(default)]
    pub wraps: Option<Vec<PathWrapSpec>>,
}

/// A point of a geometric muscle path in a link (on a flexible link it moves
/// with the bent bone at its station along the axis): fixed (`position`),
/// conditional (`position` and `active_when`, OpenSim's ConditionalPathPoint)
/// or moving (`moving`, OpenSim's MovingPathPoint).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PathPointSpec {
    /// URDF link name.
    pub body: String,
    /// Position in the link frame [m]. Required unless `moving` (then absent).
    #[serde(default)]
    pub position: Option<[f64; 3]>,
    /// The point is in the path only while a coordinate is in a range. Optional.
    #[serde(default)]
    pub active_when: Option<PointConditionSpec>,
    /// The position in the link frame as functions of coordinates. Optional.
    #[serde(default)]
    pub moving: Option<MovingPointSpec>,
}

/// When a conditional path point is active: `lo − 1e-5 ≤ q ≤ hi + 1e-5`
/// (OpenSim's `ConditionalPathPoint::isActive`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointConditionSpec {
    /// A joint coordinate's name (a URDF joint's, or a custom joint's coordinate).
    pub coordinate: String,
    /// `[lo, hi]`, `lo ≤ hi` [rad or m, the coordinate's unit].
    pub range: [f64; 2],
}

/// A moving path point's position in the link frame, one function per
/// component (OpenSim's MovingPathPoint `x_location`, `y_location`, `z_location`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MovingPointSpec {
    /// x [m]. Default `{ function: { constant: 0 } }`.
    #[serde(default)]
    pub x: Option<MovingComponentSpec>,
    /// y [m]. Default constant 0.
    #[serde(default)]
    pub y: Option<MovingComponentSpec>,
    /// z [m]. Default constant 0.
    #[serde(default)]
    pub z: Option<MovingComponentSpec>,
}

/// One component of a moving path point: `function(q)` [m] with `q` the
/// coordinate clamped to its range (OpenSim's `MovingPathPoint::getLocation`),
/// or `function(0)` without a coordinate.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MovingComponentSpec {
    /// A joint coordinate's name. Optional.
    #[serde(default)]
    pub coordinate: Option<String>,
    /// `x = f(q)` [m as a function of rad or m].
    pub function: FunctionSpec,
}

/// A wrap of a path over a surface (OpenSim's PathWrap).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PathWrapSpec {
    /// A `wrap_surfaces` name.
    pub surface: String,
    /// 1-based indices `[first, last]` of the path points between which it may
    /// wrap (OpenSim's `PathWrap::range`); `[-1, -1]` or absent: the whole path.
    #[serde(default)]
    pub range: Option<[i64; 2]>,
}

/// Moment arm about one joint, as a polynomial in the joint coordinate.
/// Exactly one of `polynomial` and `pigeon_mm_deg` must be given.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MomentArmSpec {
    /// URDF joint name.
    pub joint: String,
    /// Coefficients a_n of `r(q) = Σ a_n qⁿ`, r in m, q in rad (or m for prismatic).
    #[serde(default)]
    pub polynomial: Option<Vec<f64>>,
    /// Coefficients c_n of `r[mm] = Σ c_n θⁿ`, θ in degrees (Pigeon et al. 1996 form).
    #[serde(default)]
    pub pigeon_mm_deg: Option<Vec<f64>>,
}
