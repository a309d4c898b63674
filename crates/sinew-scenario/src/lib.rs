//! Scenario files of sinew: which model to run, for how long, from which
//! initial state, with which neural excitation per muscle, which joints
//! follow a prescribed motion ([`Drive`]), which static objects the links can
//! strike (`environment`), which payloads they carry, how often to write
//! output and with which integrator tolerances.
//!
//! The format is documented in `docs/scenario-format.md`. [`load`] reads a
//! file, checks everything that can be checked without the model, and
//! returns a typed [`Scenario`] in SI units, or a [`ScenarioError`] of the
//! form `FILE:LINE: FIELD: expected …, found …`. It never panics.
//!
//! Joint and muscle *names* are checked by the runner, which has the model:
//! [`Scenario::joint_references`] and [`Scenario::muscle_references`] list
//! them with their lines, and [`Scenario::name_error`] builds the error.

// ScenarioError is large (paths and strings for the message); it is only
// ever built once, on the way out.
#![allow(clippy::result_large_err)]

mod drive;
mod error;
mod excitation;
mod locate;
mod raw;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;

pub use drive::{Drive, Motion, SplineEnds, SplineTable};
pub use error::ScenarioError;
use excitation::fmt_num;
pub use excitation::{Excitation, Feedback, Table, TableError};
use locate::Locator;

/// Default number of strain-profile stations along each flexible link.
pub const DEFAULT_STRAIN_STATIONS: usize = 21;
/// Default `strain_profile_interval` as a multiple of `output_interval`.
pub const DEFAULT_STRAIN_PROFILE_FACTOR: f64 = 10.0;
/// Default relative tolerance.
pub const DEFAULT_RTOL: f64 = 1.0e-6;
/// Default absolute tolerance.
pub const DEFAULT_ATOL: f64 = 1.0e-8;

/// Longest `duration` [s]: one day of simulated time.
pub const MAX_DURATION: f64 = 86_400.0;
/// Most rows of `timeseries.csv` (`duration / output_interval + 1`) a scenario may ask for.
pub const MAX_OUTPUT_ROWS: usize = 2_000_000;
/// Most `strain_stations` along each flexible link.
pub const MAX_STRAIN_STATIONS: usize = 10_000;
/// Most strain-profile times (`duration / strain_profile_interval + 1`).
pub const MAX_PROFILE_TIMES: usize = 200_000;
/// Most strain-profile values per flexible link (stations × profile times).
pub const MAX_PROFILE_VALUES: usize = 10_000_000;
/// Range of `integrator.rtol`.
pub const RTOL_RANGE: (f64, f64) = (1.0e-13, 0.1);
/// Range of `integrator.atol` (per unit of each state component's scale).
pub const ATOL_RANGE: (f64, f64) = (1.0e-15, 1.0e-2);
/// Smallest `integrator.max_step` [s].
pub const MIN_MAX_STEP: f64 = 1.0e-6;
/// Largest magnitude of a joint coordinate (initial, prescribed, feedback target) [rad or m].
pub const MAX_COORDINATE: f64 = 1.0e3;
/// Largest magnitude of a joint speed (initial, or the peak of a prescribed motion) [rad/s or m/s].
pub const MAX_SPEED: f64 = 1.0e3;
/// Largest frequency of a sine excitation or drive [Hz].
pub const MAX_FREQUENCY: f64 = 1.0e3;
/// Largest feedback gain `kp` [1/rad] or `kd` [s/rad].
pub const MAX_GAIN: f64 = 1.0e6;
/// Largest component of a `gravity` override [m/s²].
pub const MAX_GRAVITY: f64 = 1.0e3;
/// Largest magnitude of an extra joint torque [N m] (or force [N]).
pub const MAX_TORQUE: f64 = 1.0e6;
/// Largest payload mass [kg] and inertia [kg m²]; the largest payload `com` component is 1e3 m.
pub const MAX_PAYLOAD: f64 = 1.0e6;
/// Largest magnitude of a time in an excitation or drive (`start`, `end`, table times) [s].
pub const MAX_TIME: f64 = 1.0e9;

/// A loaded, checked scenario. All quantities in SI units (s, rad, m, N·m).
#[derive(Debug, Clone)]
pub struct Scenario {
    /// The scenario file, as given to [`load`] (or the `name` given to
    /// [`load_from_str`]); used in messages.
    pub file: PathBuf,
    /// Short name: the file stem (`forearm_active` for `scenarios/forearm_active.yaml`).
    pub name: String,
    /// Optional free text (`description`).
    pub description: Option<String>,
    /// The model YAML, resolved relative to the scenario file's directory
    /// (not checked for existence here).
    pub model_path: PathBuf,
    /// Simulated time span \[s\], from t = 0.
    pub duration: f64,
    /// Spacing of the rows of `timeseries.csv` \[s\].
    pub output_interval: f64,
    /// Spacing of the samples of `strain_profiles.csv` \[s\].
    pub strain_profile_interval: f64,
    /// Spacing of the samples published live over shared memory \[s\]
    /// (default: every output sample). Samples are published at the output
    /// times on or past each multiple of this interval.
    pub publish_interval: f64,
    /// Number of equally spaced points along each flexible link (including
    /// both ends) at which strain profiles are sampled; ≥ 2.
    pub strain_stations: usize,
    /// The state at t = 0.
    pub initial_state: InitialState,
    /// Neural excitation by muscle name; unlisted muscles get u = 0.
    pub excitations: BTreeMap<String, Excitation>,
    /// Integrator choice and tolerances.
    pub integrator: IntegratorSettings,
    /// The run's budget (`limits`): where a run that would not end is stopped.
    pub limits: RunLimits,
    /// Override of the model's gravity vector \[m/s²\] in the world frame.
    pub gravity: Option<[f64; 3]>,
    /// Constant extra torques (forces for prismatic joints) by joint name \[N·m\].
    pub extra_joint_torques: BTreeMap<String, f64>,
    /// Joints that follow a prescribed motion θ(t) instead of moving freely,
    /// in file order (each joint at most once). A driven joint's entry in
    /// `initial_state.joints`, if any, is overridden: for t ≥ 0 the joint is
    /// at θ(t) with speed θ̇(t).
    pub drives: Vec<Drive>,
    /// Static environment objects the links' collision shapes touch
    /// (`environment`; see `docs/contact.md`). Empty: no contact.
    pub environment: Vec<sinew_contact::EnvObject>,
    /// Loads carried by rigid links (a held object), added to the link's mass
    /// properties before the run.
    pub payloads: Vec<Payload>,
    locator: Locator,
}

/// A rigid load fixed to a link (e.g. a dumbbell in the hand).
#[derive(Debug, Clone, PartialEq)]
pub struct Payload {
    /// URDF link name (a rigid link).
    pub body: String,
    /// Mass [kg], > 0.
    pub mass: f64,
    /// Centre of mass in the link frame [m].
    pub com: [f64; 3],
    /// Isotropic inertia about its own centre of mass [kg m²], ≥ 0.
    pub inertia: f64,
}

/// The state at t = 0.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct InitialState {
    /// Joint coordinates by URDF joint name; omitted joints start at q = 0, s = 0.
    pub joints: BTreeMap<String, JointInitial>,
    /// Initial flex coordinates.
    pub flex: FlexInit,
    /// Initial activations by muscle name; omitted muscles start at the
    /// steady-state activation of their excitation at t = 0. Fibers start in
    /// static equilibrium either way.
    pub muscles: BTreeMap<String, MuscleInitial>,
}

/// Initial state of one joint.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct JointInitial {
    /// Coordinate \[rad\] (revolute) or \[m\] (prismatic).
    pub q: f64,
    /// Speed \[rad/s\] or \[m/s\].
    pub s: f64,
}

/// Initial state of one muscle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MuscleInitial {
    /// Activation in [0, 1].
    pub activation: f64,
}

/// How the flex coordinates of the flexible links start.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FlexInit {
    /// Undeformed and at rest (all flex coordinates and speeds 0).
    #[default]
    Zero,
    /// At rest in the static deflection under the initial loads (gravity,
    /// muscles at their initial activation, payloads, extra joint torques),
    /// joints held at their initial coordinates
    /// (`sinew_dynamics::linearize::static_flex`).
    Static,
    /// At the quasi-static deflection with the joints free: the flex
    /// accelerations vanish at t = 0, so the bones carry the inertial loads
    /// of the joints' initial accelerations as well as the loads of `static`
    /// and no bone vibration is excited by the start
    /// (`sinew_dynamics::linearize::quasi_static_flex`). Flex speeds 0.
    #[serde(rename = "quasi_static")]
    QuasiStatic,
}

/// The integration method, by the name used in scenario files.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Deserialize)]
pub enum MethodName {
    /// `bdf`: variable-order BDF (stiff).
    #[default]
    #[serde(rename = "bdf")]
    Bdf,
    /// `esdirk34`: ESDIRK 3(4) (stiff, single step).
    #[serde(rename = "esdirk34")]
    Esdirk34,
    /// `trbdf2` (also `tr_bdf2`): TR-BDF2 (stiff, single step).
    #[serde(rename = "trbdf2", alias = "tr_bdf2")]
    TrBdf2,
    /// `tsit45`: Tsitouras 5(4) (explicit; non-stiff problems only).
    #[serde(rename = "tsit45")]
    Tsit45,
    /// `radau5` (also `radau`): Radau IIA of order 5 (stiff, L-stable, single
    /// step; Hairer & Wanner's RADAU5).
    #[serde(rename = "radau5", alias = "radau")]
    Radau5,
}

impl MethodName {
    /// All methods.
    pub const ALL: [MethodName; 5] = [Self::Bdf, Self::Esdirk34, Self::TrBdf2, Self::Tsit45, Self::Radau5];

    /// The name used in scenario files.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Bdf => "bdf",
            Self::Esdirk34 => "esdirk34",
            Self::TrBdf2 => "trbdf2",
            Self::Tsit45 => "tsit45",
            Self::Radau5 => "radau5",
        }
    }
}

impl std::fmt::Display for MethodName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl std::str::FromStr for MethodName {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Self::ALL
            .into_iter()
            .find(|m| m.as_str() == s || (s == "tr_bdf2" && *m == Self::TrBdf2) || (s == "radau" && *m == Self::Radau5))
            .ok_or_else(|| format!("unknown integrator method `{s}`, expected one of `bdf`, `esdirk34`, `trbdf2`, `tsit45`, `radau5`"))
    }
}

/// Integrator choice and tolerances (mapped onto the integrator crate by the runner).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IntegratorSettings {
    /// Method (default `bdf`).
    pub method: MethodName,
    /// Relative tolerance (> 0, default 1e-6).
    pub rtol: f64,
    /// Absolute tolerance (> 0, default 1e-8).
    pub atol: f64,
    /// Largest step \[s\] (> 0), if limited.
    pub max_step: Option<f64>,
    /// Where the implicit methods' Newton Jacobian comes from (default `model`).
    pub jacobian: JacobianName,
}

/// A run's budget (`limits` in the scenario): a run exceeding it stops there, as a
/// failed integration that keeps everything written up to that time. Both default to
/// no limit.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RunLimits {
    /// Wall-clock time the integration may take \[s\] (> 0; not reproducible: the same
    /// run may stop at another simulated time on another machine or under other load).
    pub max_wall_time: Option<f64>,
    /// Evaluations of the equations of motion the integrator may request (≥ 1; its
    /// finite-difference Jacobians included). Reproducible: the same run always stops at
    /// the same point.
    pub max_rhs_evaluations: Option<u64>,
}

/// Largest `limits.max_wall_time` \[s\]: a year.
const MAX_WALL_TIME: f64 = 3.2e7;

/// The Jacobian of the implicit methods, by the name used in scenario files.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Deserialize)]
pub enum JacobianName {
    /// `model`: the dynamics' own stiff linearization (`Dynamics::stiff_jacobian`: bone
    /// stiffness and damping, tendon stiffness through the paths, passive moments, joint stops,
    /// muscle dynamics), finite differences where a contact is active.
    #[default]
    #[serde(rename = "model")]
    Model,
    /// `finite_difference`: one rhs evaluation per state component.
    #[serde(rename = "finite_difference")]
    FiniteDifference,
}

impl std::str::FromStr for JacobianName {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "model" => Ok(Self::Model),
            "finite_difference" => Ok(Self::FiniteDifference),
            _ => Err(format!("expected `model` or `finite_difference`, found `{s}`")),
        }
    }
}

impl JacobianName {
    /// The name used in scenario files.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Model => "model",
            Self::FiniteDifference => "finite_difference",
        }
    }
}

impl Default for IntegratorSettings {
    fn default() -> Self {
        Self {
            method: MethodName::Bdf,
            rtol: DEFAULT_RTOL,
            atol: DEFAULT_ATOL,
            max_step: None,
            jacobian: JacobianName::Model,
        }
    }
}

/// Whether a referenced name should be a joint or a muscle of the model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NameKind {
    /// A URDF joint name.
    Joint,
    /// A muscle name of the model YAML.
    Muscle,
}

/// A joint or muscle name used in the scenario, with where it is.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct NameRef {
    /// Joint or muscle.
    pub kind: NameKind,
    /// The name.
    pub name: String,
    /// Field path of the name, e.g. `excitations.biceps`.
    pub field: String,
    /// 1-based line in the scenario file.
    pub line: Option<usize>,
}

impl Scenario {
    /// 1-based line of a dotted field path (e.g. `excitations.biceps.step.end`,
    /// `initial_state.joints.elbow`) in the scenario text; for a path not in
    /// the text, the line of its deepest part that is; `None` if none is.
    pub fn locate(&self, field_path: &str) -> Option<usize> {
        self.locator.locate(field_path)
    }

    /// The excitation of `muscle`, if the scenario lists it.
    pub fn excitation(&self, muscle: &str) -> Option<&Excitation> {
        self.excitations.get(muscle)
    }

    /// u(t) of `muscle`: its excitation's value, 0 for an unlisted muscle
    /// (`base` for a feedback excitation, whose value needs the joint state:
    /// [`Feedback::eval`]).
    pub fn excitation_at(&self, muscle: &str, t: f64) -> f64 {
        self.excitation(muscle).map_or(0.0, |e| e.eval(t))
    }

    /// The drive of `joint`, if the scenario prescribes its motion.
    pub fn drive(&self, joint: &str) -> Option<&Drive> {
        self.drives.iter().find(|d| d.joint == joint)
    }

    /// Times in (0, duration) at which some excitation jumps or some drive's
    /// θ̈ (or θ̇) jumps ([`Motion::discontinuities`]), sorted and without
    /// duplicates: the integrator should stop and restart there.
    pub fn excitation_discontinuities(&self) -> Vec<f64> {
        let mut v: Vec<f64> = self
            .excitations
            .values()
            .flat_map(Excitation::discontinuities)
            .chain(self.drives.iter().flat_map(|d| d.motion.discontinuities()))
            .filter(|&t| t > 0.0 && t < self.duration)
            .collect();
        v.sort_by(f64::total_cmp);
        v.dedup();
        v
    }

    /// Times of the `timeseries.csv` rows: `k · output_interval` for
    /// k = 0, 1, …, N with N = ⌊duration / output_interval⌋ (with a relative
    /// slack of 1e-9, so 3.0 / 0.001 gives 3001 rows, the last at 3.0), and
    /// `duration` itself when it is not on that grid.
    pub fn output_times(&self) -> Vec<f64> {
        grid(self.duration, self.output_interval)
    }

    /// Times of the `strain_profiles.csv` samples, like [`Scenario::output_times`]
    /// with `strain_profile_interval`.
    pub fn strain_profile_times(&self) -> Vec<f64> {
        grid(self.duration, self.strain_profile_interval)
    }

    /// Every joint name used (in `initial_state.joints`,
    /// `extra_joint_torques`, `drives` and, last, the `joint` of feedback
    /// excitations), with its field path and line. Each must be a moving
    /// (non-fixed) joint of the model.
    pub fn joint_references(&self) -> Vec<NameRef> {
        let mut v = Vec::new();
        for name in self.initial_state.joints.keys() {
            v.push(self.name_ref(NameKind::Joint, name, "initial_state.joints"));
        }
        for name in self.extra_joint_torques.keys() {
            v.push(self.name_ref(NameKind::Joint, name, "extra_joint_torques"));
        }
        for d in &self.drives {
            v.push(self.name_ref(NameKind::Joint, &d.joint, "drives"));
        }
        for (muscle, e) in &self.excitations {
            if let Excitation::Feedback(fb) = e {
                let field = format!("excitations.{muscle}.feedback.joint");
                v.push(NameRef {
                    kind: NameKind::Joint,
                    name: fb.joint.clone(),
                    line: self.locate(&field),
                    field,
                });
            }
        }
        v
    }

    /// Every muscle name used (in `excitations` and `initial_state.muscles`),
    /// with its field path and line.
    pub fn muscle_references(&self) -> Vec<NameRef> {
        let mut v = Vec::new();
        for name in self.excitations.keys() {
            v.push(self.name_ref(NameKind::Muscle, name, "excitations"));
        }
        for name in self.initial_state.muscles.keys() {
            v.push(self.name_ref(NameKind::Muscle, name, "initial_state.muscles"));
        }
        v
    }

    fn name_ref(&self, kind: NameKind, name: &str, parent: &str) -> NameRef {
        let field = format!("{parent}.{name}");
        NameRef {
            kind,
            name: name.to_string(),
            line: self.locate(&field),
            field,
        }
    }

    /// The error for a name the model lacks; `expected` describes what the
    /// model has, e.g. "a muscle of model `forearm` (biceps, triceps)".
    /// Displays as `FILE:LINE: excitations.bicep: expected …, found `bicep``.
    pub fn name_error(&self, reference: &NameRef, expected: impl Into<String>) -> ScenarioError {
        ScenarioError::UnknownName {
            file: self.file.clone(),
            line: reference.line,
            field: reference.field.clone(),
            expected: expected.into(),
            found: format!("`{}`", reference.name),
        }
    }

    /// An [`ScenarioError::Invalid`] at `field_path` of this scenario, for
    /// checks that need the model (e.g. a joint coordinate outside its limits).
    pub fn invalid(
        &self,
        field_path: &str,
        expected: impl Into<String>,
        found: impl Into<String>,
    ) -> ScenarioError {
        ScenarioError::Invalid {
            file: self.file.clone(),
            line: self.locate(field_path),
            field: field_path.to_string(),
            expected: expected.into(),
            found: found.into(),
        }
    }
}

fn grid(duration: f64, dt: f64) -> Vec<f64> {
    let n = (duration / dt * (1.0 + 1e-9)).floor();
    if !n.is_finite() || n < 0.0 {
        return vec![0.0];
    }
    let n = n as usize;
    let mut v: Vec<f64> = (0..=n).map(|k| (k as f64 * dt).min(duration)).collect();
    // The run's final state is always a sample, even off the grid.
    if v.last().is_some_and(|&t| t < duration) {
        v.push(duration);
    }
    v
}

/// Reads and checks a scenario file. Relative paths in it (model, CSV
/// excitations) are resolved against the file's directory.
pub fn load(path: &Path) -> Result<Scenario, ScenarioError> {
    let text = sinew_input::read_to_string(path).map_err(|e| match e {
        sinew_input::ReadError::Io(source) => ScenarioError::Io {
            file: path.to_path_buf(),
            source,
        },
        sinew_input::ReadError::TooLarge(x) => limit_error(path, x),
    })?;
    let base = path.parent().unwrap_or(Path::new(""));
    load_from_str(&text, path, base)
}

/// Parses and checks scenario text. `name` is the file name used in
/// messages (and whose stem becomes [`Scenario::name`]); relative paths are
/// resolved against `base_dir`.
pub fn load_from_str(
    text: &str,
    name: impl AsRef<Path>,
    base_dir: &Path,
) -> Result<Scenario, ScenarioError> {
    let file = name.as_ref().to_path_buf();
    // Limits first: the YAML parser recurses per nesting level.
    sinew_input::check_size(text.len() as u64)
        .and_then(|()| sinew_input::yaml_depth(text).map(|_| ()))
        .map_err(|x| limit_error(&file, x))?;
    let locator = Locator::new(text);
    let de = serde_yaml::Deserializer::from_str(text);
    let raw: raw::RawScenario = match serde_path_to_error::deserialize(de) {
        Ok(r) => r,
        Err(e) => return Err(map_serde_error(&file, &locator, e)),
    };
    Checker {
        file,
        locator,
        base_dir: base_dir.to_path_buf(),
    }
    .build(raw)
}

/// The error for a scenario file beyond a size or nesting limit.
fn limit_error(file: &Path, x: sinew_input::Excess) -> ScenarioError {
    ScenarioError::Invalid {
        file: file.to_path_buf(),
        line: x.line,
        field: String::new(),
        expected: x.expected,
        found: x.found,
    }
}

// ---------------------------------------------------------------------------
// serde errors → ScenarioError

fn map_serde_error(
    file: &Path,
    locator: &Locator,
    e: serde_path_to_error::Error<serde_yaml::Error>,
) -> ScenarioError {
    // Drop the `?` segments serde_path_to_error uses for unknown positions.
    let path = e
        .path()
        .to_string()
        .split('.')
        .filter(|s| !s.is_empty() && *s != "?")
        .collect::<Vec<_>>()
        .join(".");
    let inner = e.inner();
    let loc = inner.location();
    let msg = strip_locations(&inner.to_string());
    let msg = strip_path_prefix(&msg);
    let file = file.to_path_buf();
    let join = |p: &str, k: &str| {
        if p.is_empty() {
            k.to_string()
        } else {
            format!("{p}.{k}")
        }
    };
    let line_for = |field: &str| {
        loc.as_ref()
            .map(|l| l.line())
            .or_else(|| locator.locate(field))
    };

    if let Some(rest) = msg.strip_prefix("unknown field `")
        && let Some((name, tail)) = rest.split_once('`')
    {
        // serde_path_to_error may or may not already include the key.
        let field = if path.rsplit('.').next() == Some(name) {
            path.clone()
        } else {
            join(&path, name)
        };
        let expected = match tail.strip_prefix(", expected ") {
            Some(x) => x.to_string(),
            None => "no fields here".to_string(),
        };
        let line = locator.locate(&field).or(loc.as_ref().map(|l| l.line()));
        return ScenarioError::UnknownField {
            file,
            line,
            expected,
            found: format!("unknown field `{name}`"),
            field,
        };
    }
    if let Some(rest) = msg.strip_prefix("missing field `") {
        let name = rest.split('`').next().unwrap_or(rest);
        // The line of the mapping that lacks the key (serde_yaml points at its end).
        let line = (!path.is_empty())
            .then(|| locator.locate(&path))
            .flatten()
            .or(loc.as_ref().map(|l| l.line()));
        return ScenarioError::MissingField {
            file,
            line,
            field: join(&path, name),
        };
    }
    if let Some(rest) = msg
        .strip_prefix("duplicate key `")
        .or_else(|| msg.strip_prefix("duplicate field `"))
    {
        let name = rest.split('`').next().unwrap_or(rest).to_string();
        let line = locator
            .locate_nth(&join(&path, &name), 1)
            .or(loc.as_ref().map(|l| l.line()));
        return ScenarioError::DuplicateKey {
            file,
            line,
            field: path,
            found: name,
        };
    }
    if let Some(rest) = msg.strip_prefix("unknown variant ") {
        let (found, expected) = match rest.split_once(", expected ") {
            Some((f, x)) => (f.to_string(), x.to_string()),
            None => (rest.to_string(), "a known name".to_string()),
        };
        return ScenarioError::UnknownVariant {
            file,
            line: line_for(&path),
            field: path,
            expected,
            found,
        };
    }
    for p in ["invalid type: ", "invalid value: ", "invalid length "] {
        if let Some(rest) = msg.strip_prefix(p)
            && let Some((found, expected)) = rest.rsplit_once(", expected ")
        {
            let found = if p == "invalid length " {
                format!("length {found}")
            } else {
                found.to_string()
            };
            let expected = match expected {
                "f64" => "a number",
                "usize" => "a non-negative integer",
                x => x,
            };
            return ScenarioError::WrongType {
                file,
                line: line_for(&path),
                field: path,
                expected: expected.to_string(),
                found,
            };
        }
    }
    ScenarioError::Yaml {
        file,
        line: loc
            .as_ref()
            .map(|l| l.line())
            .or_else(|| locator.locate(&path)),
        column: loc.as_ref().map(|l| l.column()),
        field: path,
        found: msg.to_string(),
    }
}

/// Removes every ` at line N column M` from a serde_yaml message.
fn strip_locations(msg: &str) -> String {
    let mut out = String::new();
    let mut rest = msg;
    while let Some(i) = rest.find(" at line ") {
        let after = &rest[i + " at line ".len()..];
        let digits = after.chars().take_while(char::is_ascii_digit).count();
        let tail = &after[digits..];
        if digits > 0
            && let Some(t) = tail.strip_prefix(" column ")
        {
            let d2 = t.chars().take_while(char::is_ascii_digit).count();
            if d2 > 0 {
                out.push_str(&rest[..i]);
                rest = &t[d2..];
                continue;
            }
        }
        out.push_str(&rest[..i + 1]);
        rest = &rest[i + 1..];
    }
    out.push_str(rest);
    out
}

/// Removes the `path: ` prefix that serde_yaml puts before its messages.
fn strip_path_prefix(msg: &str) -> &str {
    match msg.split_once(": ") {
        Some((head, tail)) if !head.is_empty() && !head.contains(char::is_whitespace) => tail,
        _ => msg,
    }
}

// ---------------------------------------------------------------------------
// Checks after parsing

struct Checker {
    file: PathBuf,
    locator: Locator,
    base_dir: PathBuf,
}

impl Checker {
    fn invalid(
        &self,
        field: &str,
        expected: impl Into<String>,
        found: impl Into<String>,
    ) -> ScenarioError {
        ScenarioError::Invalid {
            file: self.file.clone(),
            line: self.locator.locate(field),
            field: field.to_string(),
            expected: expected.into(),
            found: found.into(),
        }
    }

    fn finite(&self, field: &str, x: f64) -> Result<f64, ScenarioError> {
        if x.is_finite() {
            Ok(x)
        } else {
            Err(self.invalid(field, "a finite number", fmt_num(x)))
        }
    }

    fn positive(&self, field: &str, x: f64, what: &str) -> Result<f64, ScenarioError> {
        if x.is_finite() && x > 0.0 {
            Ok(x)
        } else {
            Err(self.invalid(field, format!("{what} > 0 (finite)"), fmt_num(x)))
        }
    }

    /// A finite number of magnitude at most `max`.
    fn bounded(&self, field: &str, x: f64, max: f64, unit: &str) -> Result<f64, ScenarioError> {
        if x.is_finite() && x.abs() <= max {
            Ok(x)
        } else {
            Err(self.invalid(
                field,
                format!("a finite number [{unit}], at most {} in magnitude", fmt_num(max)),
                fmt_num(x),
            ))
        }
    }

    /// A number in `[lo, hi]`, `lo > 0`.
    fn positive_in(&self, field: &str, x: f64, what: &str, lo: f64, hi: f64) -> Result<f64, ScenarioError> {
        if x.is_finite() && x >= lo && x <= hi {
            Ok(x)
        } else {
            Err(self.invalid(
                field,
                format!("{what} > 0 (finite), in [{}, {}]", fmt_num(lo), fmt_num(hi)),
                fmt_num(x),
            ))
        }
    }

    /// `n` samples fit `max`; else an error at `field` naming the interval.
    fn sample_count(&self, field: &str, n: f64, max: usize, what: &str, found: String) -> Result<(), ScenarioError> {
        if n <= max as f64 {
            return Ok(());
        }
        Err(self.invalid(field, format!("at most {max} {what}"), format!("{found}, which asks for {n:.3e}")))
    }

    fn unit(&self, field: &str, x: f64, what: &str) -> Result<f64, ScenarioError> {
        if (0.0..=1.0).contains(&x) {
            Ok(x)
        } else {
            Err(self.invalid(field, format!("{what} in [0, 1]"), fmt_num(x)))
        }
    }

    fn build(self, raw: raw::RawScenario) -> Result<Scenario, ScenarioError> {
        let duration = self.positive("duration", raw.duration, "a duration [s]")?;
        if duration > MAX_DURATION {
            return Err(self.invalid(
                "duration",
                format!("a duration [s] > 0, at most {} (one day)", fmt_num(MAX_DURATION)),
                fmt_num(duration),
            ));
        }
        let output_interval =
            self.positive("output_interval", raw.output_interval, "an interval [s]")?;
        if output_interval > duration {
            return Err(self.invalid(
                "output_interval",
                format!("an interval ≤ duration ({})", fmt_num(duration)),
                fmt_num(output_interval),
            ));
        }
        let rows = (duration / output_interval).floor() + 2.0;
        self.sample_count(
            "output_interval",
            rows,
            MAX_OUTPUT_ROWS,
            "rows of timeseries.csv (duration / output_interval + 1)",
            format!("output_interval {} over duration {}", fmt_num(output_interval), fmt_num(duration)),
        )?;
        let strain_profile_interval = match raw.strain_profile_interval {
            Some(x) => self.positive("strain_profile_interval", x, "an interval [s]")?,
            None => DEFAULT_STRAIN_PROFILE_FACTOR * output_interval,
        };
        let profile_times = (duration / strain_profile_interval).floor() + 2.0;
        // A default interval is the output interval's doing: point there.
        let (field, default) = match raw.strain_profile_interval {
            Some(_) => ("strain_profile_interval", ""),
            None => ("output_interval", " (the default, 10 × output_interval)"),
        };
        self.sample_count(
            field,
            profile_times,
            MAX_PROFILE_TIMES,
            "strain-profile times (duration / strain_profile_interval + 1)",
            format!(
                "strain_profile_interval {}{default} over duration {}",
                fmt_num(strain_profile_interval),
                fmt_num(duration)
            ),
        )?;
        let publish_interval = match raw.publish_interval {
            Some(x) => self.positive("publish_interval", x, "an interval [s]")?,
            None => output_interval,
        };
        let strain_stations = raw.strain_stations.unwrap_or(DEFAULT_STRAIN_STATIONS);
        if strain_stations < 2 {
            return Err(self.invalid(
                "strain_stations",
                "at least 2 stations",
                strain_stations.to_string(),
            ));
        }
        if strain_stations > MAX_STRAIN_STATIONS {
            return Err(self.invalid(
                "strain_stations",
                format!("at least 2 stations, at most {MAX_STRAIN_STATIONS}"),
                strain_stations.to_string(),
            ));
        }
        self.sample_count(
            "strain_stations",
            strain_stations as f64 * profile_times,
            MAX_PROFILE_VALUES,
            "strain-profile values per flexible link (strain_stations × strain-profile times)",
            format!("{strain_stations} stations at {profile_times} times"),
        )?;
        if raw.model.trim().is_empty() {
            return Err(self.invalid("model", "a path to a model YAML file", "an empty string"));
        }
        let model_path = self.base_dir.join(&raw.model);

        let initial_state = self.initial_state(raw.initial_state.unwrap_or_default())?;

        let mut excitations = BTreeMap::new();
        for (name, e) in raw.excitations.unwrap_or_default().0 {
            let exc = self.excitation(&format!("excitations.{name}"), e)?;
            excitations.insert(name, exc);
        }

        let integrator = self.integrator(raw.integrator.unwrap_or_default())?;
        let limits = self.limits(raw.limits.unwrap_or_default())?;

        let gravity = match raw.gravity {
            Some(g) => {
                for (i, &x) in g.iter().enumerate() {
                    self.bounded(&format!("gravity[{i}]"), x, MAX_GRAVITY, "m/s²")?;
                }
                Some(g)
            }
            None => None,
        };

        let mut extra_joint_torques = BTreeMap::new();
        for (name, tau) in raw.extra_joint_torques.unwrap_or_default().0 {
            self.bounded(&format!("extra_joint_torques.{name}"), tau, MAX_TORQUE, "N m, or N for a prismatic joint")?;
            extra_joint_torques.insert(name, tau);
        }

        let mut drives = Vec::new();
        for (joint, d) in raw.drives.unwrap_or_default().0 {
            let motion = self.motion(&format!("drives.{joint}"), d)?;
            drives.push(Drive { joint, motion });
        }
        // Feedback on a prescribed joint would read a state the drive overrides.
        for (muscle, e) in &excitations {
            if let Excitation::Feedback(fb) = e
                && drives.iter().any(|d| d.joint == fb.joint)
            {
                return Err(self.invalid(
                    &format!("excitations.{muscle}.feedback.joint"),
                    "a joint that is not driven (feedback on a joint prescribed by `drives` has no effect)",
                    format!("`{}`, driven by drives.{}", fb.joint, fb.joint),
                ));
            }
        }

        let env_spec = raw.environment.unwrap_or_default();
        let environment = env_spec.compile().map_err(|e| match e {
            sinew_contact::ContactError::Invalid { context, field, expected, found } => {
                let i = env_spec.0.iter().position(|o| context.contains(&format!("{:?}", o.name)));
                let path = match i {
                    Some(i) => format!("environment[{i}].{field}"),
                    None => format!("environment.{field}"),
                };
                self.invalid(&path, expected, format!("{found} ({context})"))
            }
            other => self.invalid("environment", "a valid environment", other.to_string()),
        })?;

        let mut payloads = Vec::new();
        for (i, p) in raw.payloads.unwrap_or_default().into_iter().enumerate() {
            let base = format!("payloads[{i}]");
            if !(p.mass.is_finite() && p.mass > 0.0 && p.mass <= MAX_PAYLOAD) {
                return Err(self.invalid(&format!("{base}.mass"), format!("a finite mass > 0 [kg], at most {}", fmt_num(MAX_PAYLOAD)), p.mass.to_string()));
            }
            for (k, &c) in p.com.iter().enumerate() {
                self.bounded(&format!("{base}.com[{k}]"), c, 1.0e3, "m")?;
            }
            if !(p.inertia.is_finite() && p.inertia >= 0.0 && p.inertia <= MAX_PAYLOAD) {
                return Err(self.invalid(&format!("{base}.inertia"), format!("a finite inertia >= 0 [kg m²], at most {}", fmt_num(MAX_PAYLOAD)), p.inertia.to_string()));
            }
            payloads.push(Payload { body: p.body, mass: p.mass, com: p.com, inertia: p.inertia });
        }

        let name = self
            .file
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        Ok(Scenario {
            file: self.file,
            name,
            description: raw.description,
            model_path,
            duration,
            output_interval,
            strain_profile_interval,
            publish_interval,
            strain_stations,
            initial_state,
            excitations,
            integrator,
            limits,
            gravity,
            extra_joint_torques,
            drives,
            environment,
            payloads,
            locator: self.locator,
        })
    }

    fn initial_state(&self, raw: raw::RawInitialState) -> Result<InitialState, ScenarioError> {
        let mut joints = BTreeMap::new();
        for (name, j) in raw.joints.unwrap_or_default().0 {
            let base = format!("initial_state.joints.{name}");
            let q = self.bounded(&format!("{base}.q"), j.q, MAX_COORDINATE, "rad, or m for a prismatic joint")?;
            let s = self.bounded(&format!("{base}.s"), j.s, MAX_SPEED, "rad/s, or m/s for a prismatic joint")?;
            joints.insert(name, JointInitial { q, s });
        }
        let mut muscles = BTreeMap::new();
        for (name, m) in raw.muscles.unwrap_or_default().0 {
            let field = format!("initial_state.muscles.{name}.activation");
            let activation = self.unit(&field, m.activation, "an activation")?;
            muscles.insert(name, MuscleInitial { activation });
        }
        Ok(InitialState {
            joints,
            flex: raw.flex.unwrap_or_default(),
            muscles,
        })
    }

    fn integrator(&self, raw: raw::RawIntegrator) -> Result<IntegratorSettings, ScenarioError> {
        let rtol = self.positive_in(
            "integrator.rtol",
            raw.rtol.unwrap_or(DEFAULT_RTOL),
            "a tolerance",
            RTOL_RANGE.0,
            RTOL_RANGE.1,
        )?;
        let atol = self.positive_in(
            "integrator.atol",
            raw.atol.unwrap_or(DEFAULT_ATOL),
            "a tolerance",
            ATOL_RANGE.0,
            ATOL_RANGE.1,
        )?;
        let max_step = match raw.max_step {
            Some(h) if h.is_finite() && h >= MIN_MAX_STEP => Some(h),
            Some(h) => {
                return Err(self.invalid(
                    "integrator.max_step",
                    format!("a step [s] > 0 (finite), at least {}", fmt_num(MIN_MAX_STEP)),
                    fmt_num(h),
                ));
            }
            None => None,
        };
        Ok(IntegratorSettings {
            method: raw.method.unwrap_or_default(),
            rtol,
            atol,
            max_step,
            jacobian: raw.jacobian.unwrap_or_default(),
        })
    }

    fn limits(&self, raw: raw::RawLimits) -> Result<RunLimits, ScenarioError> {
        let max_wall_time = match raw.max_wall_time {
            Some(t) => Some(self.positive_in("limits.max_wall_time", t, "a wall-clock time [s]", 1e-6, MAX_WALL_TIME)?),
            None => None,
        };
        if raw.max_rhs_evaluations == Some(0) {
            return Err(self.invalid("limits.max_rhs_evaluations", "a whole number of evaluations >= 1", "0"));
        }
        Ok(RunLimits { max_wall_time, max_rhs_evaluations: raw.max_rhs_evaluations })
    }

    /// `end` of a movement over `[start, end]`: finite and > `start`.
    fn end_after(&self, field: &str, start: f64, end: f64) -> Result<f64, ScenarioError> {
        if end.is_finite() && end > start && end <= MAX_TIME {
            Ok(end)
        } else {
            Err(self.invalid(
                field,
                format!("a time > start ({}), at most {} [s]", fmt_num(start), fmt_num(MAX_TIME)),
                fmt_num(end),
            ))
        }
    }

    fn motion(&self, base: &str, raw: raw::RawDrive) -> Result<Motion, ScenarioError> {
        let f = |k: &str| format!("{base}.{k}");
        let coord = |k: &str, x: f64| self.bounded(&f(k), x, MAX_COORDINATE, "rad, or m for a prismatic joint");
        let time = |k: &str, x: f64| self.bounded(&f(k), x, MAX_TIME, "s");
        let speed = |k: &str, x: f64| self.bounded(&f(k), x, MAX_SPEED, "rad/s, or m/s for a prismatic joint");
        let motion = match raw {
            raw::RawDrive::MinJerk { from, to, start, end } => {
                let (from, to, start) = (coord("from", from)?, coord("to", to)?, time("start", start)?);
                let end = self.end_after(&f("end"), start, end)?;
                // Peak speed of a minimum-jerk movement: 15/8 of the mean.
                self.peak_speed(&f("end"), 1.875 * (to - from).abs() / (end - start), "1.875 |to − from| / (end − start)")?;
                Motion::MinJerk { from, to, start, end }
            }
            raw::RawDrive::ConstantVelocity { from, rate } => Motion::ConstantVelocity { from: coord("from", from)?, rate: speed("rate", rate)? },
            raw::RawDrive::Sine { offset, amplitude, frequency, phase } => {
                let (offset, amplitude) = (coord("offset", offset)?, coord("amplitude", amplitude)?);
                let frequency = self.frequency(&f("frequency"), frequency)?;
                let phase = self.finite(&f("phase"), phase)?;
                let peak = 2.0 * std::f64::consts::PI * frequency * amplitude.abs();
                self.peak_speed(&f("frequency"), peak, "2π frequency |amplitude|")?;
                Motion::Sine { offset, amplitude, frequency, phase }
            }
            raw::RawDrive::Table { time, position, ends } => Motion::Table(self.spline_table(base, time, position, ends)?),
            raw::RawDrive::RampVelocity { from, rate, start, end } => {
                let (from, rate, start) = (coord("from", from)?, speed("rate", rate)?, time("start", start)?);
                let end = self.end_after(&f("end"), start, end)?;
                Motion::RampVelocity { from, rate, start, end }
            }
        };
        Ok(motion)
    }

    /// A frequency [Hz] in [0, [`MAX_FREQUENCY`]].
    fn frequency(&self, field: &str, x: f64) -> Result<f64, ScenarioError> {
        if x.is_finite() && (0.0..=MAX_FREQUENCY).contains(&x) {
            Ok(x)
        } else {
            Err(self.invalid(field, format!("a frequency [Hz] ≥ 0 (finite), at most {}", fmt_num(MAX_FREQUENCY)), fmt_num(x)))
        }
    }

    /// A prescribed motion's peak speed `v` (from `formula`) is at most [`MAX_SPEED`].
    fn peak_speed(&self, field: &str, v: f64, formula: &str) -> Result<(), ScenarioError> {
        if v <= MAX_SPEED {
            return Ok(());
        }
        Err(self.invalid(
            field,
            format!("a motion whose peak speed ({formula}) is at most {} rad/s or m/s", fmt_num(MAX_SPEED)),
            format!("a peak speed of {}", fmt_num(v)),
        ))
    }

    /// A drive's spline table: times and positions in range, no knot-to-knot
    /// speed above [`MAX_SPEED`].
    fn spline_table(&self, base: &str, time: Vec<f64>, position: Vec<f64>, ends: SplineEnds) -> Result<SplineTable, ScenarioError> {
        let table = SplineTable::new(time, position, ends).map_err(|e| {
            let field = match e.index {
                Some(i) => format!("{base}.{}[{i}]", e.list),
                None => format!("{base}.{}", e.list),
            };
            self.invalid(&field, e.expected, e.found)
        })?;
        let (t, p) = (table.times(), table.positions());
        for i in 0..t.len() {
            self.bounded(&format!("{base}.time[{i}]"), t[i], MAX_TIME, "s")?;
            self.bounded(&format!("{base}.position[{i}]"), p[i], MAX_COORDINATE, "rad, or m for a prismatic joint")?;
            if i > 0 {
                let v = (p[i] - p[i - 1]).abs() / (t[i] - t[i - 1]);
                self.peak_speed(&format!("{base}.position[{i}]"), v, "|Δposition / Δtime| between table points")?;
            }
        }
        Ok(table)
    }

    /// A feedback excitation at `base` (`excitations.<muscle>.feedback`).
    fn feedback(&self, base: &str, raw: raw::RawFeedback) -> Result<Feedback, ScenarioError> {
        let f = |k: &str| format!("{base}.{k}");
        if raw.joint.trim().is_empty() {
            return Err(self.invalid(&f("joint"), "the name of a moving joint", "an empty string"));
        }
        let target = match raw.target {
            raw::RawTarget::Number(x) => Motion::ConstantVelocity {
                from: self.bounded(&f("target"), x, MAX_COORDINATE, "rad, or m for a prismatic joint")?,
                rate: 0.0,
            },
            raw::RawTarget::Motion(m) => self.motion(&f("target"), m)?,
        };
        let gain = |k: &str, x: f64, unit: &str| {
            if x.is_finite() && (0.0..=MAX_GAIN).contains(&x) {
                Ok(x)
            } else {
                Err(self.invalid(&f(k), format!("a gain ≥ 0 [{unit}] (finite), at most {}", fmt_num(MAX_GAIN)), fmt_num(x)))
            }
        };
        let kp = gain("kp", raw.kp, "1/rad, or 1/m for a prismatic joint")?;
        let kd = gain("kd", raw.kd, "s/rad, or s/m for a prismatic joint")?;
        let base_level = self.unit(&f("base"), raw.base, "an excitation")?;
        if !(raw.sign == 1.0 || raw.sign == -1.0) {
            return Err(self.invalid(
                &f("sign"),
                "1 (the muscle increases the joint coordinate) or -1 (it decreases it)",
                fmt_num(raw.sign),
            ));
        }
        Ok(Feedback {
            joint: raw.joint,
            target,
            kp,
            kd,
            base: base_level,
            sign: raw.sign,
        })
    }

    fn excitation(&self, base: &str, raw: raw::RawExcitation) -> Result<Excitation, ScenarioError> {
        let given: Vec<&str> = [
            ("constant", raw.constant.is_some()),
            ("step", raw.step.is_some()),
            ("table", raw.table.is_some()),
            ("sine", raw.sine.is_some()),
            ("csv", raw.csv.is_some()),
            ("feedback", raw.feedback.is_some()),
        ]
        .into_iter()
        .filter_map(|(k, present)| present.then_some(k))
        .collect();
        if given.len() != 1 {
            let found = if given.is_empty() {
                "none".to_string()
            } else {
                given.join(" and ")
            };
            return Err(self.invalid(
                base,
                "exactly one excitation kind (constant, step, table, sine, csv or feedback)",
                found,
            ));
        }
        if let Some(v) = raw.constant {
            return Ok(Excitation::Constant(self.unit(
                &format!("{base}.constant"),
                v,
                "an excitation",
            )?));
        }
        if let Some(s) = raw.step {
            let f = |k: &str| format!("{base}.step.{k}");
            let value = self.unit(&f("value"), s.value, "an excitation")?;
            let base_level = self.unit(&f("base"), s.base, "an excitation")?;
            let start = self.bounded(&f("start"), s.start, MAX_TIME, "s")?;
            let end = match s.end {
                Some(end) => {
                    if !(end.is_finite() && end > start && end <= MAX_TIME) {
                        return Err(self.invalid(
                            &f("end"),
                            format!("a time > start ({}), at most {} [s]", fmt_num(start), fmt_num(MAX_TIME)),
                            fmt_num(end),
                        ));
                    }
                    end
                }
                None => f64::INFINITY,
            };
            return Ok(Excitation::Step {
                value,
                start,
                end,
                base: base_level,
            });
        }
        if let Some(t) = raw.table {
            let table = Table::new(t.t, t.u).map_err(|e| {
                let field = match e.index {
                    Some(i) => format!("{base}.table.{}[{i}]", e.list),
                    None => format!("{base}.table.{}", e.list),
                };
                self.invalid(&field, e.expected, e.found)
            })?;
            for (i, &ti) in table.times().iter().enumerate() {
                self.bounded(&format!("{base}.table.t[{i}]"), ti, MAX_TIME, "s")?;
            }
            return Ok(Excitation::Table(table));
        }
        if let Some(s) = raw.sine {
            let f = |k: &str| format!("{base}.sine.{k}");
            let offset = self.finite(&f("offset"), s.offset)?;
            let phase = self.finite(&f("phase"), s.phase)?;
            let amplitude = s.amplitude;
            if !(amplitude.is_finite() && amplitude >= 0.0) {
                return Err(self.invalid(
                    &f("amplitude"),
                    "an amplitude ≥ 0 (finite)",
                    fmt_num(amplitude),
                ));
            }
            let frequency = self.frequency(&f("frequency"), s.frequency)?;
            return Ok(Excitation::Sine {
                offset,
                amplitude,
                frequency,
                phase,
            });
        }
        if let Some(fb) = raw.feedback {
            return Ok(Excitation::Feedback(self.feedback(&format!("{base}.feedback"), fb)?));
        }
        let Some(c) = raw.csv else {
            // Unreachable: exactly one kind is present.
            return Err(self.invalid(base, "an excitation kind", "none"));
        };
        let field = format!("{base}.csv");
        let path = self.base_dir.join(&c.file);
        let table = read_csv_table(&path, &c.time_column, &c.value_column).map_err(|p| {
            ScenarioError::ExcitationFile {
                file: self.file.clone(),
                line: self.locator.locate(&format!("{field}.file")),
                field: field.clone(),
                csv_file: path.clone(),
                row: p.row,
                column: p.column,
                expected: p.expected,
                found: p.found,
            }
        })?;
        Ok(Excitation::Csv {
            file: path,
            time_column: c.time_column,
            value_column: c.value_column,
            table,
        })
    }
}

// ---------------------------------------------------------------------------
// CSV excitation files

struct CsvProblem {
    row: Option<usize>,
    column: Option<String>,
    expected: String,
    found: String,
}

fn problem(
    row: Option<usize>,
    column: Option<&str>,
    expected: impl Into<String>,
    found: impl Into<String>,
) -> CsvProblem {
    CsvProblem {
        row,
        column: column.map(str::to_string),
        expected: expected.into(),
        found: found.into(),
    }
}

/// Reads two columns of a CSV file (header row, comma separated, `#`
/// comments, whitespace trimmed) into a checked [`Table`].
fn read_csv_table(path: &Path, time_col: &str, value_col: &str) -> Result<Table, CsvProblem> {
    let bytes = sinew_input::read_bytes(path).map_err(|e| match e {
        sinew_input::ReadError::Io(e) => problem(None, None, "a readable CSV file", e.to_string()),
        sinew_input::ReadError::TooLarge(x) => problem(None, None, x.expected, x.found),
    })?;
    let mut rdr = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(bytes.as_slice());
    let headers = rdr
        .headers()
        .map_err(|e| {
            problem(
                Some(1),
                None,
                "a header row naming the columns",
                e.to_string(),
            )
        })?
        .clone();
    let header_row = headers.position().map_or(1, |p| p.line() as usize);
    let column = |name: &str| {
        headers.iter().position(|h| h == name).ok_or_else(|| {
            let have: Vec<String> = headers.iter().map(|h| format!("`{h}`")).collect();
            problem(
                Some(header_row),
                Some(name),
                format!("a column named `{name}`"),
                format!("columns {}", have.join(", ")),
            )
        })
    };
    let it = column(time_col)?;
    let iu = column(value_col)?;
    let mut t = Vec::new();
    let mut u = Vec::new();
    let mut rows = Vec::new();
    for rec in rdr.records() {
        let rec = rec.map_err(|e| {
            let row = e.position().map(|p| p.line() as usize);
            problem(row, None, "a well-formed CSV record", e.to_string())
        })?;
        let row = rec.position().map(|p| p.line() as usize);
        let num = |i: usize, name: &str| -> Result<f64, CsvProblem> {
            let s = rec.get(i).unwrap_or("");
            match s.parse::<f64>() {
                Ok(x) if x.is_finite() => Ok(x),
                _ => Err(problem(
                    row,
                    Some(name),
                    "a finite number",
                    format!("`{s}`"),
                )),
            }
        };
        t.push(num(it, time_col)?);
        u.push(num(iu, value_col)?);
        rows.push(row);
    }
    Table::new(t, u).map_err(|e| {
        let row = e.index.and_then(|i| rows[i]);
        let col = match (e.index, e.list) {
            (None, _) => None,
            (Some(_), "t") => Some(time_col),
            (Some(_), _) => Some(value_col),
        };
        let expected = if e.index.is_none() && e.list == "t" {
            "at least 2 data rows".to_string()
        } else {
            e.expected
        };
        problem(row, col, expected, e.found)
    })
}
