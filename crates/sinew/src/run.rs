//! `sinew run`: integrate a scenario and write its results.
//!
//! Output files (documented in `docs/outputs.md`):
//! - `timeseries.csv` — one row per output time;
//! - `strain_profiles.csv` — surface strain along each flexible link at the strain-profile times;
//! - `summary.json` — final state, peaks, integrator statistics, timing, how the run ended;
//! - PNG plots (paper Figures 3–7).
//!
//! Rows are written and flushed as the run goes, so a run that fails keeps
//! everything computed up to the failure.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::Context;
use serde::Serialize;
use sinew_dynamics::{Dynamics, Inputs, Prescribed};
use sinew_integrate::{IntegrateError, Method, OdeSystem, RhsError, SolverOptions, Stats, Tolerances};
use sinew_model::Model;
use sinew_scenario::{Excitation, Feedback, Scenario};

use crate::files::FileSink;
use crate::output;
pub use crate::sample::{LinkPeak, Peak, TendonPeak};
use crate::sample::{RunData, SampleBuilder};

/// Where a run's samples go besides its files: the live publication of
/// `sinew-live` implements this (see `crate::live`). Calls come in order:
/// `started` once, `sample` per output sample, `finished` once (also after a
/// failed integration). A sink must never block the run.
pub trait SampleSink {
    /// The run is about to produce samples with this layout.
    fn started(&mut self, layout: &crate::sample::Layout) -> anyhow::Result<()>;
    /// One output sample: `seq` counts from 0, `row[0]` is the simulated time,
    /// `profiles` (one strain vector per flexible link) on profile samples only.
    fn sample(&mut self, seq: u64, row: &[f64], profiles: Option<&[Vec<f64>]>) -> anyhow::Result<()>;
    /// The run ended; `summary` is what `summary.json` holds.
    fn finished(&mut self, summary: &Summary) -> anyhow::Result<()>;
}

/// How to run.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Directory to write into (created if missing).
    pub out_dir: PathBuf,
    /// Write PNG plots.
    pub plots: bool,
    /// Show a progress bar when stderr is a terminal.
    pub progress: bool,
}

/// `scenarios/x.yaml` → `out/x`.
pub fn default_out_dir(scenario: &Path) -> PathBuf {
    let stem = scenario.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "run".into());
    PathBuf::from("out").join(stem)
}

/// A failed integration: where and why. The files written so far are kept.
#[derive(Debug, thiserror::Error)]
#[error("integration failed at t = {t:.9} s{}: {message}{} (results up to the failure are in {})", component.as_ref().map(|c| format!(" in state component `{c}`")).unwrap_or_default(), if inputs.is_empty() { String::new() } else { format!("; inputs involved: {inputs}") }, out_dir.display())]
pub struct IntegrationFailure {
    /// Simulated time of the failure [s].
    pub t: f64,
    /// Name of the failing state component, if known.
    pub component: Option<String>,
    /// What happened.
    pub message: String,
    /// Where the partial results are.
    pub out_dir: PathBuf,
    /// The input files and fields the failure traces to (`FILE:LINE: FIELD`,
    /// `; `-separated), empty when none is known.
    pub inputs: String,
}




/// Integrator settings and work counters.
#[derive(Debug, Clone, Serialize)]
pub struct IntegratorReport {
    /// Method name.
    pub method: String,
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// Maximum step [s], if any.
    pub max_step: Option<f64>,
    /// Newton Jacobian: `model` or `finite_difference` (scenario `integrator.jacobian`).
    pub jacobian: String,
    /// Number of restarts at excitation discontinuities (segments − 1).
    pub restarts: usize,
    /// Work counters summed over segments.
    pub stats: Stats,
}

/// `summary.json`.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    /// `completed` or `failed`.
    pub status: String,
    /// The failure, if any.
    pub error: Option<String>,
    /// Scenario file.
    pub scenario: String,
    /// Model file.
    pub model: String,
    /// SHA-256 of the model's YAML and URDF.
    pub model_hash: String,
    /// Requested duration [s].
    pub duration: f64,
    /// Last simulated time reached [s].
    pub end_time: f64,
    /// Final state by component name (same units as `timeseries.csv`).
    pub final_state: std::collections::BTreeMap<String, f64>,
    /// Peak bone strain and stress per flexible link: recovered from the loads
    /// over the stations, rows and sub-samples; displacement-based over rows.
    pub peak_strain: Vec<LinkPeak>,
    /// Peak tendon strain per muscle (over output samples).
    pub peak_tendon_strain: Vec<TendonPeak>,
    /// How the elastic strain energy split between skeleton and musculotendon units over the
    /// output samples ([`crate::energy::EnergySplit`]).
    pub energy_split: crate::energy::EnergySplit,
    /// Contact episodes, the rows of `contacts.csv`: `Some` (possibly empty) exactly when the
    /// scenario has an environment, so a live recorder knows to write `contacts.csv` too.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub contacts: Option<Vec<crate::events::ContactEvent>>,
    /// Integrator settings and statistics.
    pub integrator: IntegratorReport,
    /// Wall-clock time of the integration (output writing included) [s].
    /// Not reproducible; every other field is.
    pub wall_time: f64,
    /// Simulated seconds per wall-clock second.
    pub real_time_factor: f64,
}

/// What a finished run reports.
#[derive(Debug, Clone)]
pub struct RunReport {
    /// The summary written to `summary.json`.
    pub summary: Summary,
    /// Output directory.
    pub out_dir: PathBuf,
    /// Files written.
    pub files: Vec<PathBuf>,
}

impl RunReport {
    /// A few lines for the terminal.
    pub fn describe(&self) -> String {
        let s = &self.summary;
        let mut t = format!(
            "{}: simulated {:.3} s in {:.3} s wall ({:.3}x real time), {} steps ({} rejected), {} rhs evaluations\n",
            s.status,
            s.end_time,
            s.wall_time,
            s.real_time_factor,
            s.integrator.stats.accepted_steps,
            s.integrator.stats.rejected_steps,
            s.integrator.stats.rhs_evaluations
        );
        for p in &s.peak_strain {
            let (e1, e2, vm) = (p.max_principal_strain, p.min_principal_strain, p.max_von_mises);
            let magnitude = e1.value.max(-e2.value);
            let yield_note = match (p.yield_strain, p.yield_exceeded) {
                (Some(y), Some(true)) => format!(", ABOVE the yield strain {y:.4e}"),
                (Some(y), _) => format!(", below the yield strain {y:.4e}"),
                _ => String::new(),
            };
            t += &format!(
                "peak strain {}: tensile {:.4e} at t = {:.4} s, x = {:.3} m; compressive {:.4e} at t = {:.4} s, x = {:.3} m; von Mises {:.1} MPa; |ε| {magnitude:.4e}{yield_note}\n",
                p.link, e1.value, e1.time, e1.x, e2.value, e2.time, e2.x, vm.value / 1e6
            );
        }
        for p in &s.peak_tendon_strain {
            t += &format!("peak tendon strain {}: {:.4e} at t = {:.3} s\n", p.muscle, p.strain.value, p.strain.time);
        }
        t += &format!("results in {}\n", self.out_dir.display());
        t
    }
}

/// One muscle's excitation bound to the model.
#[derive(Debug, Clone)]
enum BoundExcitation {
    /// A function of time.
    Open(Excitation),
    /// Joint-angle feedback on coordinate `coord`.
    Feedback { law: Feedback, coord: usize },
}

impl BoundExcitation {
    fn discontinuities(&self) -> Vec<f64> {
        match self {
            Self::Open(e) => e.discontinuities(),
            Self::Feedback { law, .. } => law.target.discontinuities(),
        }
    }
}

/// The scenario bound to its model: excitation per model muscle, extra
/// torques per joint coordinate, prescribed motions per driven coordinate.
#[derive(Debug, Clone)]
struct Drive {
    excitations: Vec<Option<BoundExcitation>>,
    joint_torques: Vec<f64>,
    motions: Vec<(usize, sinew_scenario::Motion)>,
}

impl Drive {
    /// Every muscle's excitation at `t` in the state `y = [q, q̇, …]` (`n` coordinates):
    /// a feedback excitation reads its joint's `q`, `q̇` from `y`.
    fn excitations_at(&self, t: f64, n: usize, y: &[f64], out: &mut [f64]) {
        for (o, e) in out.iter_mut().zip(&self.excitations) {
            *o = match e {
                None => 0.0,
                Some(BoundExcitation::Open(e)) => e.eval(t),
                Some(BoundExcitation::Feedback { law, coord }) => law.eval(t, y[*coord], y[n + *coord]),
            };
        }
    }
    /// Adds the feedback loops' own terms to the column-major Jacobian `jac` (`ns × ns`) at
    /// `(t, y)` with the excitations `exc` there: `∂ȧ_i/∂(q_c, q̇_c) = (∂ȧ_i/∂u_i) ∂u_i/∂(q_c, q̇_c)`
    /// on the activation row `2n + 3i` of each feedback muscle `i` on coordinate `c` (zero
    /// where the law's clamp is active). [`Dynamics::stiff_jacobian`] holds the excitations
    /// fixed, so these are the only terms it lacks.
    fn add_feedback_jacobian(&self, model: &Model, t: f64, y: &[f64], exc: &[f64], jac: &mut [f64]) {
        let n = model.n_coords;
        let ns = model.n_states();
        for (i, e) in self.excitations.iter().enumerate() {
            let Some(BoundExcitation::Feedback { law, coord }) = e else { continue };
            let (dq, dqd) = law.gradient(t, y[*coord], y[n + *coord]);
            if dq == 0.0 && dqd == 0.0 {
                continue;
            }
            let row = 2 * n + 3 * i;
            let dadu = model.muscles[i].mtu.activation_excitation_derivative(exc[i], y[row]);
            jac[row + *coord * ns] += dadu * dq;
            jac[row + (n + *coord) * ns] += dadu * dqd;
        }
    }
    fn prescribed_at(&self, t: f64, out: &mut Vec<Prescribed>) {
        out.clear();
        for (c, m) in &self.motions {
            let (q, u, udot) = m.eval(t);
            out.push(Prescribed { coord: *c, q, u, udot });
        }
    }
    /// `y` with the driven coordinates and speeds set to their prescribed values at `t`.
    fn apply_to(&self, t: f64, n: usize, y: &mut [f64]) {
        for (c, m) in &self.motions {
            let (q, u, _) = m.eval(t);
            y[*c] = q;
            y[n + *c] = u;
        }
    }
}

/// The coupled equations as an ODE for the integrator. `D` is the bound scenario, borrowed
/// by the runner (`&Drive`) or owned ([`ScenarioOde`]).
struct System<'m, D: std::borrow::Borrow<Drive>> {
    dynamics: Dynamics<'m>,
    drive: D,
    exc: Vec<f64>,
    prescribed: Vec<Prescribed>,
}

impl<D: std::borrow::Borrow<Drive>> System<'_, D> {
    /// The scenario's excitations (feedback ones from `y`) and prescribed motions at `t`,
    /// into the scratch buffers.
    fn set_inputs(&mut self, t: f64, y: &[f64]) {
        let n = self.dynamics.model().n_coords;
        self.drive.borrow().excitations_at(t, n, y, &mut self.exc);
        self.drive.borrow().prescribed_at(t, &mut self.prescribed);
    }
}

impl<D: std::borrow::Borrow<Drive>> OdeSystem for System<'_, D> {
    fn dim(&self) -> usize {
        self.dynamics.model().n_states()
    }
    fn rhs(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), RhsError> {
        self.set_inputs(t, y);
        let drive = self.drive.borrow();
        let inputs = Inputs { excitations: &self.exc, joint_torques: &drive.joint_torques, prescribed: &self.prescribed };
        self.dynamics.derivatives(y, inputs, dydt).map_err(|e| RhsError::new(rhs_failure(self.dynamics.model(), &e)))
    }
    /// [`Dynamics::stiff_jacobian`] plus the feedback loops' terms
    /// (`Drive::add_feedback_jacobian`); where it fails (a state outside a muscle's domain)
    /// the integrator's finite differences take over and report the failure through `rhs`.
    fn jacobian(&mut self, t: f64, y: &[f64], jac: &mut [f64]) -> Result<bool, RhsError> {
        self.set_inputs(t, y);
        let drive = self.drive.borrow();
        let inputs = Inputs { excitations: &self.exc, joint_torques: &drive.joint_torques, prescribed: &self.prescribed };
        let ok = self.dynamics.stiff_jacobian(y, inputs, jac).unwrap_or(false);
        if ok {
            drive.add_feedback_jacobian(self.dynamics.model(), t, y, &self.exc, jac);
        }
        Ok(ok)
    }
}

/// A scenario's equations bound to its model, as `sinew run` integrates them: the
/// right-hand side and the model Newton Jacobian (`integrator.jacobian: model`) with the
/// scenario's excitations (feedback ones read from the state), extra torques and drives.
/// For tests and tools that probe the ODE itself.
pub struct ScenarioOde<'m> {
    system: System<'m, Drive>,
    y0: Vec<f64>,
}

impl<'m> ScenarioOde<'m> {
    /// Binds `scenario` to `model` (name checks, initial state as [`initial_configuration`]).
    pub fn new(path: &Path, scenario: &Scenario, model: &'m Model) -> anyhow::Result<Self> {
        let (drive, y0) = bind(path, scenario, model)?;
        let dynamics = scenario_dynamics(path, scenario, model)?;
        let exc = vec![0.0; model.muscles.len()];
        Ok(Self { system: System { dynamics, drive, exc, prescribed: Vec::new() }, y0 })
    }
    /// The state at t = 0, as the run starts.
    pub fn initial_state(&self) -> &[f64] {
        &self.y0
    }
    /// The number of state components.
    pub fn dim(&self) -> usize {
        self.system.dim()
    }
    /// `dy/dt` at `(t, y)`.
    pub fn rhs(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) -> anyhow::Result<()> {
        self.system.rhs(t, y, dydt).map_err(|e| anyhow::anyhow!("rhs at t = {t}: {}", e.message))
    }
    /// The model Newton Jacobian at `(t, y)`, column-major (`dim²`); `false` where the
    /// model declines (an active contact) and the integrator would difference `rhs`.
    pub fn jacobian(&mut self, t: f64, y: &[f64], jac: &mut [f64]) -> anyhow::Result<bool> {
        self.system.jacobian(t, y, jac).map_err(|e| anyhow::anyhow!("jacobian at t = {t}: {}", e.message))
    }
    /// Every muscle's excitation at `(t, y)` (model muscle order), as the rhs uses it.
    pub fn excitations(&self, t: f64, y: &[f64]) -> Vec<f64> {
        let model = self.system.dynamics.model();
        let mut out = vec![0.0; model.muscles.len()];
        self.system.drive.excitations_at(t, model.n_coords, y, &mut out);
        out
    }
}

/// The message of a failed evaluation, naming the state component when one is
/// to blame (a muscle's fiber state leaving its domain).
fn rhs_failure(model: &Model, e: &sinew_dynamics::DynamicsError) -> String {
    match e {
        // OpenSim's classes name their own state slots; the error names the parameter.
        sinew_dynamics::DynamicsError::Muscle { name, .. } if model.muscle_id(name).is_some_and(|i| model.muscles[i].mtu.sinew().is_none()) => {
            e.to_string()
        }
        sinew_dynamics::DynamicsError::Muscle { name, source } => {
            let component = match source {
                sinew_muscle::MuscleError::FiberCollapsed { .. } => "fiber_length_along_tendon",
                sinew_muscle::MuscleError::NonFinite { parameter, .. } if parameter.contains("velocity") => {
                    "fiber_velocity_along_tendon"
                }
                sinew_muscle::MuscleError::NonFinite { parameter, .. } if parameter.contains("activation") => "activation",
                sinew_muscle::MuscleError::NonFinite { parameter, .. } if parameter.contains("fiber_length") => {
                    "fiber_length_along_tendon"
                }
                _ => return e.to_string(),
            };
            format!("state component `{name}.{component}`: {e}")
        }
        _ => e.to_string(),
    }
}

/// Load the scenario and its model, integrate, write the outputs.
pub fn run_scenario(path: &Path, options: &RunOptions) -> anyhow::Result<RunReport> {
    let (scenario, model) = load(path)?;
    run_loaded(path, &scenario, &model, options)
}

/// Load a scenario and the model it names, with the scenario's gravity override applied.
pub fn load(path: &Path) -> anyhow::Result<(Scenario, Model)> {
    let scenario = sinew_scenario::load(path)?;
    let mut model = sinew_model::load(&scenario.model_path).with_context(|| {
        let line = scenario.locate("model").map(|l| format!(":{l}")).unwrap_or_default();
        format!("{}{line}: model: the model this scenario names could not be loaded", path.display())
    })?;
    apply_scenario(path, &scenario, &mut model)?;
    Ok((scenario, model))
}

/// What a scenario changes in its model: the gravity override and the payloads.
pub fn apply_scenario(path: &Path, scenario: &Scenario, model: &mut Model) -> anyhow::Result<()> {
    if let Some(g) = scenario.gravity {
        model.gravity = nalgebra::Vector3::from(g);
    }
    for (i, p) in scenario.payloads.iter().enumerate() {
        let field = format!("payloads[{i}].body");
        let line = scenario.locate(&field).map(|l| format!(":{l}")).unwrap_or_default();
        let Some(b) = model.body_id(&p.body).filter(|&b| model.bodies[b].parent_joint.is_some() && model.bodies[b].flexible.is_none()) else {
            let rigid: Vec<_> = model.bodies.iter().filter(|b| b.parent_joint.is_some() && b.flexible.is_none()).map(|b| b.name.as_str()).collect();
            anyhow::bail!("{}{line}: {field}: expected the name of a moving rigid link (one of: {}), found `{}`", path.display(), rigid.join(", "), p.body);
        };
        add_payload(&mut model.bodies[b], p);
    }
    Ok(())
}

/// Combine a payload with a body's mass properties: total mass, mass-weighted
/// centre of mass, inertias moved to the new centre by the parallel-axis theorem.
fn add_payload(body: &mut sinew_model::Body, p: &sinew_scenario::Payload) {
    use nalgebra::{Matrix3, Vector3};
    let cp = Vector3::from(p.com);
    let m = body.mass + p.mass;
    let c = (body.com * body.mass + cp * p.mass) / m;
    let shift = |mass: f64, d: Vector3<f64>| mass * (Matrix3::identity() * d.norm_squared() - d * d.transpose());
    body.inertia = body.inertia + shift(body.mass, body.com - c) + Matrix3::identity() * p.inertia + shift(p.mass, cp - c);
    body.mass = m;
    body.com = c;
}

/// A scenario's state at t = 0 bound to its model, as `sinew run` starts it.
#[derive(Debug, Clone)]
pub struct InitialConfiguration {
    /// `[q, u, muscle states]` at t = 0 (drives applied, `flex: static` solved).
    pub y0: Vec<f64>,
    /// Constant extra generalized forces per joint coordinate.
    pub joint_torques: Vec<f64>,
    /// Coordinates driven by a prescribed motion.
    pub driven: Vec<usize>,
}

/// The initial configuration of `scenario` on `model` (name checks with file
/// and line, the drives at t = 0, activations, static deflection).
pub fn initial_configuration(path: &Path, scenario: &Scenario, model: &Model) -> anyhow::Result<InitialConfiguration> {
    let (drive, y0) = bind(path, scenario, model)?;
    Ok(InitialConfiguration { y0, driven: drive.motions.iter().map(|(c, _)| *c).collect(), joint_torques: drive.joint_torques })
}

fn bind(path: &Path, scenario: &Scenario, model: &Model) -> anyhow::Result<(Drive, Vec<f64>)> {
    let unknown = |kind: &str, field: String, name: &str, known: Vec<String>| {
        let line = scenario.locate(&field).map(|l| format!(":{l}")).unwrap_or_default();
        anyhow::anyhow!(
            "{}{line}: {field}: expected the name of a {kind} of model `{}` (one of: {}), found `{name}`",
            path.display(),
            model.name,
            known.join(", ")
        )
    };
    let muscle_names = || model.muscles.iter().map(|m| m.name.clone()).collect::<Vec<_>>();
    let joint_names = || model.coordinate_names().map(String::from).collect::<Vec<_>>();
    // A joint coordinate by name: its index in `q`, or why it has none.
    let coordinate = |kind: &str, field: String, name: &str| -> anyhow::Result<usize> {
        if let Some(c) = model.coord_index(name) {
            return Ok(c);
        }
        let line = scenario.locate(&field).map(|l| format!(":{l}")).unwrap_or_default();
        match model.coordinate(name).map(|c| c.role) {
            Some(sinew_model::CoordinateRole::Coupled(k)) => {
                let ind = model.coordinate_names().nth(model.couplers[k].independent).unwrap_or("?");
                anyhow::bail!(
                    "{}{line}: {field}: expected a {kind} (one of: {}), found `{name}`, a coordinate coupled to `{ind}` (set `{ind}` instead)",
                    path.display(),
                    joint_names().join(", ")
                )
            }
            Some(_) => anyhow::bail!(
                "{}{line}: {field}: expected a {kind} (one of: {}), found `{name}`, a locked coordinate",
                path.display(),
                joint_names().join(", ")
            ),
            None => Err(unknown(kind, field, name, joint_names())),
        }
    };
    let mut excitations = vec![None; model.muscles.len()];
    for (name, e) in &scenario.excitations {
        let i = model
            .muscle_id(name)
            .ok_or_else(|| unknown("muscle", format!("excitations.{name}"), name, muscle_names()))?;
        excitations[i] = Some(match e {
            Excitation::Feedback(law) => {
                let field = format!("excitations.{name}.feedback.joint");
                // A joint coordinate by name (a single-coordinate joint's is the joint's name).
                let coord = if model.coordinate(&law.joint).is_some() {
                    Some(coordinate("moving joint", field.clone(), &law.joint)?)
                } else {
                    let j = model.joint_id(&law.joint).ok_or_else(|| unknown("moving joint", field.clone(), &law.joint, joint_names()))?;
                    model.joints[j].coord
                };
                let Some(coord) = coord else {
                    let line = scenario.locate(&field).map(|l| format!(":{l}")).unwrap_or_default();
                    anyhow::bail!(
                        "{}{line}: {field}: expected a moving joint with a coordinate to feed back (one of: {}), found `{}`, a fixed joint",
                        path.display(),
                        joint_names().join(", "),
                        law.joint
                    );
                };
                BoundExcitation::Feedback { law: law.clone(), coord }
            }
            other => BoundExcitation::Open(other.clone()),
        });
    }
    let mut joint_torques = vec![0.0; model.n_joint_coords];
    for (name, t) in &scenario.extra_joint_torques {
        let c = coordinate("moving joint", format!("extra_joint_torques.{name}"), name)?;
        joint_torques[c] = *t;
    }
    let mut q = vec![0.0; model.n_coords];
    let mut u = vec![0.0; model.n_coords];
    // Coordinates start at their model defaults (0 for URDF joints).
    for co in &model.coordinates {
        if let sinew_model::CoordinateRole::Independent(c) = co.role {
            q[c] = co.default;
        }
    }
    for (name, init) in &scenario.initial_state.joints {
        let c = coordinate("moving joint", format!("initial_state.joints.{name}"), name)?;
        q[c] = init.q;
        u[c] = init.s;
    }
    let mut motions = Vec::new();
    for d in &scenario.drives {
        let c = coordinate("moving joint", format!("drives.{}", d.joint), &d.joint)?;
        // The drive wins over initial_state at t = 0.
        let (q0, u0, _) = d.motion.eval(0.0);
        q[c] = q0;
        u[c] = u0;
        motions.push((c, d.motion.clone()));
    }
    let drive = Drive { excitations, joint_torques, motions };
    // Default initial activation: the steady state (eq. 1.1) of the excitation
    // just before the run starts, so a step switched on at t = 0 starts from rest;
    // feedback excitations at the initial joint coordinates and speeds.
    let mut exc0 = vec![0.0; model.muscles.len()];
    let qu: Vec<f64> = q.iter().chain(&u).copied().collect();
    drive.excitations_at(-1e-9, model.n_coords, &qu, &mut exc0);
    let mut act = Vec::with_capacity(model.muscles.len());
    for (i, m) in model.muscles.iter().enumerate() {
        act.push(m.mtu.steady_state_activation(exc0[i]));
    }
    for (name, init) in &scenario.initial_state.muscles {
        let i = model
            .muscle_id(name)
            .ok_or_else(|| unknown("muscle", format!("initial_state.muscles.{name}"), name, muscle_names()))?;
        act[i] = init.activation;
    }
    let mut y0 = sinew_dynamics::initial_state(model, &q, &u, &act)
        .with_context(|| format!("{}: initial state", path.display()))?;
    if scenario.initial_state.flex == sinew_scenario::FlexInit::Static {
        let line = scenario.locate("initial_state.flex").map(|l| format!(":{l}")).unwrap_or_default();
        let inputs = Inputs { excitations: &exc0, joint_torques: &drive.joint_torques, prescribed: &[] };
        y0 = sinew_dynamics::linearize::static_flex(model, &y0, inputs)
            .with_context(|| format!("{}{line}: initial_state.flex: static", path.display()))?;
    }
    if scenario.initial_state.flex == sinew_scenario::FlexInit::QuasiStatic {
        let line = scenario.locate("initial_state.flex").map(|l| format!(":{l}")).unwrap_or_default();
        let mut prescribed = Vec::new();
        drive.prescribed_at(0.0, &mut prescribed);
        let inputs = Inputs { excitations: &exc0, joint_torques: &drive.joint_torques, prescribed: &prescribed };
        y0 = sinew_dynamics::linearize::quasi_static_flex(model, &y0, inputs)
            .with_context(|| format!("{}{line}: initial_state.flex: quasi_static", path.display()))?;
    }
    Ok((drive, y0))
}

/// The dynamics of `model` with the scenario's environment (contact world) when it has one.
fn scenario_dynamics<'m>(path: &Path, scenario: &Scenario, model: &'m Model) -> anyhow::Result<Dynamics<'m>> {
    if scenario.environment.is_empty() {
        Ok(Dynamics::new(model))
    } else {
        Dynamics::with_environment(model, scenario.environment.clone())
            .with_context(|| format!("{}: environment: the contact world could not be built", path.display()))
    }
}

/// Cost of one evaluation of the ODE right-hand side (all stages of
/// `Dynamics::derivatives`, with the scenario's excitations and drives) at the
/// scenario's initial state, on this thread: the minimum over `batches` batches
/// of `n` evaluations, per evaluation [s]. For `sinew bench --rhs-cost`.
pub fn rhs_cost(path: &Path, scenario: &Scenario, model: &Model, n: usize, batches: usize) -> anyhow::Result<f64> {
    let (drive, y0) = bind(path, scenario, model)?;
    let dynamics = scenario_dynamics(path, scenario, model)?;
    let mut system = System { dynamics, drive: &drive, exc: vec![0.0; model.muscles.len()], prescribed: Vec::new() };
    let mut dydt = vec![0.0; y0.len()];
    // Alternate with a copy whose coordinates are one ulp off, so that every call is a full
    // evaluation (the dynamics reuse stages at an unchanged q, u: see `Dynamics::derivatives`).
    let mut y1 = y0.clone();
    for v in &mut y1[..model.n_coords] {
        *v = v.next_up();
    }
    let states = [&y0, &y1];
    // Warm up (first-touch allocations, caches).
    for k in 0..n.clamp(1, 100) {
        system.rhs(0.0, states[k % 2], &mut dydt).map_err(|e| anyhow::anyhow!("rhs at the initial state: {}", e.message))?;
    }
    let mut best = f64::INFINITY;
    for _ in 0..batches.max(1) {
        let start = Instant::now();
        for k in 0..n.max(1) {
            system.rhs(0.0, std::hint::black_box(states[k % 2]), &mut dydt).map_err(|e| anyhow::anyhow!("rhs at the initial state: {}", e.message))?;
            std::hint::black_box(&dydt);
        }
        best = best.min(start.elapsed().as_secs_f64() / n.max(1) as f64);
    }
    Ok(best)
}

/// Run a loaded scenario (the model may have been adjusted, e.g. gravity).
pub fn run_loaded(path: &Path, scenario: &Scenario, model: &Model, options: &RunOptions) -> anyhow::Result<RunReport> {
    run_with_sink(path, scenario, model, options, None)
}

/// [`run_loaded`], also handing every sample to `sink`.
pub fn run_with_sink(
    path: &Path,
    scenario: &Scenario,
    model: &Model,
    options: &RunOptions,
    mut sink: Option<&mut dyn SampleSink>,
) -> anyhow::Result<RunReport> {
    let (drive, y0) = bind(path, scenario, model)?;
    let out = &options.out_dir;
    let new_dynamics = || scenario_dynamics(path, scenario, model);
    let probe = new_dynamics()?;
    let shape_names = probe.contact_set().map(|c| c.shape_names.clone()).unwrap_or_default();
    let object_names = probe.contact_set().map(|c| c.object_names.clone()).unwrap_or_default();
    let driven: Vec<String> = scenario.drives.iter().map(|d| d.joint.clone()).collect();
    let stations = crate::stress::all_stations(&probe, model, scenario.strain_stations);
    let layout = crate::sample::layout_of(model, &stations, &shape_names, &driven);
    let mut files = FileSink::create(out, &layout)?;
    let mut data = RunData::new(layout.clone());
    let mut builder = SampleBuilder::new(model, &layout, probe);
    let mut events = crate::events::ContactEvents::new(shape_names.clone(), object_names, model);

    let names = output::state_names(model);
    let settings = &scenario.integrator;
    let method: Method = settings.method.to_string().parse().map_err(|e: String| anyhow::anyhow!(e))?;
    // A small first step: a run that starts at rest (f ≈ 0) would otherwise get
    // a huge initial-step estimate and could step over an excitation's onset.
    let initial_step = Some(scenario.output_interval.min(1e-4));
    let tol = Tolerances { rtol: settings.rtol, atol: settings.atol, max_step: settings.max_step, initial_step };
    // Absolute tolerance per component, scaled to each one's natural magnitude
    // (radians, millimetres of deflection, fiber lengths, speeds mix in y);
    // BDF's step controller tuned for the lightly damped beam and muscle modes.
    let mut solver = if method == Method::Bdf { SolverOptions::tuned() } else { SolverOptions::default() };
    solver.atol = Some(sinew_dynamics::characteristic_scales(model).iter().map(|s| settings.atol * s).collect());
    solver.jacobian = match settings.jacobian {
        sinew_scenario::JacobianName::Model => sinew_integrate::JacobianSource::System,
        sinew_scenario::JacobianName::FiniteDifference => sinew_integrate::JacobianSource::FiniteDifference,
    };

    // Sample times: the rows of timeseries.csv and the strain-profile times
    // (grids k·Δt from the scenario, exact multiples, reproducible). A profile
    // time off the row grid gets a row too, so every profile has its row.
    let profile_times = scenario.strain_profile_times();
    let mut times: Vec<(f64, bool)> = scenario.output_times().into_iter().map(|t| (t, false)).collect();
    let slack = 1e-9 * scenario.output_interval;
    for p in profile_times {
        // A profile time within round-off of a row time (0.3 vs 30 × 0.01) is that row.
        let k = ((p / scenario.output_interval).round() as usize).min(times.len() - 1);
        match times.get_mut(k) {
            Some(row) if (row.0 - p).abs() <= slack => row.1 = true,
            _ => times.push((p, true)),
        }
    }
    times.sort_by(|a, b| a.0.total_cmp(&b.0));
    times.dedup_by(|a, b| (a.0 - b.0).abs() <= slack && {
        b.1 |= a.1;
        true
    });
    let (times, is_profile, is_sub) = with_peak_subsamples(&times);

    // Segments split at excitation discontinuities, so no step straddles a jump.
    let mut breaks: Vec<f64> = drive
        .excitations
        .iter()
        .flatten()
        .flat_map(BoundExcitation::discontinuities)
        .chain(drive.motions.iter().flat_map(|(_, m)| m.discontinuities()))
        .filter(|&t| t > 0.0 && t < scenario.duration)
        .collect();
    breaks.sort_by(f64::total_cmp);
    breaks.dedup();
    let mut seg_ends = breaks.clone();
    seg_ends.push(scenario.duration);

    let mut exc = vec![0.0; model.muscles.len()];
    let mut last_y = y0.clone();
    if let Some(s) = sink.as_deref_mut() {
        s.started(&layout)?;
    }
    let mut published = 0u64;
    let mut next_publish = 0.0f64;
    // The default (publish_interval = output_interval) publishes every sample,
    // extra profile rows included, so a recorder rebuilds the files exactly.
    let publish_all = scenario.publish_interval <= scenario.output_interval * (1.0 + 1e-9);
    // One output sample: build it once, hand it to every consumer.
    let mut yo = y0.clone();
    let mut prescribed = Vec::new();
    let mut emit = |k: usize, t: f64, y: &[f64]| -> anyhow::Result<()> {
        drive.prescribed_at(t, &mut prescribed);
        // Driven coordinates are reported at their prescribed values.
        yo.copy_from_slice(y);
        drive.apply_to(t, model.n_coords, &mut yo);
        let y = &yo[..];
        // Feedback excitations at the state reported.
        drive.excitations_at(t, model.n_coords, y, &mut exc);
        if is_sub[k] {
            // Between rows: only the bone-stress peaks of the next row see it.
            return builder.observe(t, y, &exc, &drive.joint_torques, &prescribed);
        }
        builder.build(t, y, &exc, &drive.joint_torques, &prescribed)?;
        events.observe(t, &builder.probe.ws.contacts);
        files.row(&builder.row)?;
        data.push_row(&builder.row);
        if is_profile[k] {
            for (f, p) in builder.profiles.iter().enumerate() {
                files.profile(t, f, p)?;
                data.push_profile(t, f, p);
            }
        }
        // Live publication every `publish_interval` (and always the last sample).
        if let Some(s) = sink.as_deref_mut() {
            let last = k + 1 == times.len();
            if publish_all || t >= next_publish - 1e-9 * scenario.publish_interval || last {
                s.sample(published, &builder.row, is_profile[k].then_some(builder.profiles.as_slice()))?;
                published += 1;
                next_publish = ((t / scenario.publish_interval + 1e-9).floor() + 1.0) * scenario.publish_interval;
            }
        }
        last_y.copy_from_slice(y);
        Ok(())
    };

    let progress = progress_bar(options.progress, scenario.duration);
    let start = Instant::now();
    emit(0, 0.0, &y0)?;
    let system = System { dynamics: new_dynamics()?, drive: &drive, exc: vec![0.0; model.muscles.len()], prescribed: Vec::new() };
    let at = |f: &str| format!("{}:{}", path.display(), scenario.locate(f).map_or("?".to_string(), |l| l.to_string()));
    let mut system = crate::budget::Budgeted::new(system, scenario.limits, at("limits.max_wall_time"), at("limits.max_rhs_evaluations"));
    let mut stats = Stats::default();
    let mut y = y0.clone();
    let mut t0 = 0.0;
    let mut next = 1usize; // index of the next output time
    let mut failure: Option<IntegrationFailure> = None;
    for &t1 in &seg_ends {
        // Output times in (t0, t1]; the segment end is always passed to the integrator.
        let n_seg = times[next..].iter().take_while(|&&t| t <= t1).count();
        let first = next;
        let mut seg_times: Vec<f64> = times[first..first + n_seg].to_vec();
        if seg_times.last().is_none_or(|&t| t < t1) {
            seg_times.push(t1);
        }
        let mut y_end = y.clone();
        let mut seen = 0usize;
        let result = sinew_integrate::integrate_with_options(&mut system, method, &tol, &solver, t0, &y, &seg_times, |t, yt| -> anyhow::Result<()> {
            if seen < n_seg {
                emit(first + seen, t, yt)?;
                progress.set_position((t * 1000.0) as u64);
            }
            seen += 1;
            if t == t1 {
                y_end.copy_from_slice(yt);
            }
            Ok(())
        });
        match result {
            Ok(s) => add_stats(&mut stats, &s),
            Err(e) => {
                let mut f = describe_failure(e, &names, out);
                f.inputs = trace_inputs(path, scenario, model, f.component.as_deref(), &f.message);
                failure = Some(f);
                break;
            }
        }
        next = first + n_seg;
        y = y_end;
        t0 = t1;
    }
    progress.finish_and_clear();
    files.flush()?;
    let wall = start.elapsed().as_secs_f64();

    let end_time = data.t.last().copied().unwrap_or(0.0);
    let contact_events = events.finish();
    let summary = Summary {
        status: if failure.is_some() { "failed".into() } else { "completed".into() },
        error: failure.as_ref().map(|f| f.to_string()),
        scenario: path.display().to_string(),
        model: model.source.yaml.display().to_string(),
        model_hash: model.source.content_hash.clone(),
        duration: scenario.duration,
        end_time,
        final_state: names.iter().cloned().zip(last_y.iter().copied()).collect(),
        peak_strain: data.link_peaks.clone(),
        peak_tendon_strain: data.tendon_peaks.clone(),
        energy_split: data.energy.clone(),
        contacts: (!scenario.environment.is_empty()).then(|| contact_events.clone()),
        integrator: IntegratorReport {
            jacobian: settings.jacobian.as_str().to_string(),
            method: method.name().to_string(),
            rtol: tol.rtol,
            atol: tol.atol,
            max_step: tol.max_step,
            restarts: breaks.len(),
            stats,
        },
        wall_time: wall,
        real_time_factor: if wall > 0.0 { end_time / wall } else { f64::INFINITY },
    };
    if let Some(s) = sink {
        s.finished(&summary)?;
    }
    let summary_path = out.join("summary.json");
    std::fs::write(&summary_path, serde_json::to_string_pretty(&summary)? + "\n")
        .with_context(|| format!("writing {}", summary_path.display()))?;
    let mut written = vec![out.join("timeseries.csv"), out.join("strain_profiles.csv"), summary_path];
    if !scenario.environment.is_empty() {
        let p = out.join("contacts.csv");
        crate::events::write_csv(&p, &contact_events)?;
        written.push(p);
    }
    if options.plots {
        written.extend(crate::figures::write_figures(out, &data)?);
    }
    if let Some(f) = failure {
        return Err(f.into());
    }
    Ok(RunReport { summary, out_dir: out.clone(), files: written })
}

/// Points per output interval at which the bone-stress peaks are taken:
/// every row and `PEAK_SUBDIVISIONS − 1` equally spaced states between
/// consecutive rows (the integrator's dense output, which does not shorten
/// its steps), so peaks are resolved on a grid of `output_interval / 4`.
pub const PEAK_SUBDIVISIONS: usize = 4;

/// The sample times `times` (time, is a profile time) with the peak
/// sub-samples between consecutive ones ([`PEAK_SUBDIVISIONS`]): all times,
/// whether each is a profile time, whether it is a sub-sample (no row).
fn with_peak_subsamples(times: &[(f64, bool)]) -> (Vec<f64>, Vec<bool>, Vec<bool>) {
    let mut out = (Vec::new(), Vec::new(), Vec::new());
    for (k, &(t, profile)) in times.iter().enumerate() {
        if k > 0 {
            let t0 = times[k - 1].0;
            for j in 1..PEAK_SUBDIVISIONS {
                out.0.push(t0 + (t - t0) * j as f64 / PEAK_SUBDIVISIONS as f64);
                out.1.push(false);
                out.2.push(true);
            }
        }
        out.0.push(t);
        out.1.push(profile);
        out.2.push(false);
    }
    out
}

fn add_stats(total: &mut Stats, s: &Stats) {
    total.accepted_steps += s.accepted_steps;
    total.rejected_steps += s.rejected_steps;
    total.rhs_evaluations += s.rhs_evaluations;
    total.jacobian_rhs_evaluations += s.jacobian_rhs_evaluations;
    total.jacobian_evaluations += s.jacobian_evaluations;
    total.jacobian_vector_products += s.jacobian_vector_products;
    total.system_jacobians += s.system_jacobians;
    total.linear_solver_setups += s.linear_solver_setups;
    total.nonlinear_solver_iterations += s.nonlinear_solver_iterations;
    total.nonlinear_solver_failures += s.nonlinear_solver_failures;
}

fn describe_failure(e: IntegrateError<anyhow::Error>, names: &[String], out: &Path) -> IntegrationFailure {
    let name = |c: usize| names.get(c).cloned().unwrap_or_else(|| format!("#{c}"));
    let (t, component, message) = match e {
        IntegrateError::StepSizeUnderflow { t, component } => (t, component.map(name), "step size underflow".to_string()),
        IntegrateError::NonFinite { t, component } => (t, Some(name(component)), "the state or its rate became NaN or infinite".into()),
        IntegrateError::Rhs { t, message } => (t, None, message),
        IntegrateError::Solver { t, message } => (t, None, message),
        IntegrateError::Output(e) => (f64::NAN, None, format!("writing output: {e:#}")),
        other => (f64::NAN, None, other.to_string()),
    };
    IntegrationFailure { t, component, message, out_dir: out.to_path_buf(), inputs: String::new() }
}

/// The scenario and model entries a failure in `component` (a state name such
/// as `elbow.q` or `biceps.activation`) or naming a muscle in `message`
/// (``muscle `biceps` ``) traces to, with their lines; the integrator settings
/// otherwise (a failure no single state explains).
fn trace_inputs(path: &Path, scenario: &Scenario, model: &Model, component: Option<&str>, message: &str) -> String {
    let owner = component.map(|c| c.split('.').next().unwrap_or(c).to_string()).or_else(|| {
        let rest = message.split("muscle `").nth(1)?;
        Some(rest.split('`').next()?.to_string())
    });
    let at = |present: bool, field: String| -> Option<String> {
        present.then(|| format!("{}:{}: {field}", path.display(), scenario.locate(&field).map_or("?".to_string(), |l| l.to_string())))
    };
    let mut found: Vec<String> = Vec::new();
    if let Some(name) = owner {
        let st = &scenario.initial_state;
        if let Some(i) = model.muscle_id(&name) {
            found.extend(at(scenario.excitations.contains_key(&name), format!("excitations.{name}")));
            found.extend(at(st.muscles.contains_key(&name), format!("initial_state.muscles.{name}")));
            found.push(format!("{}: muscles[{i}] (`{name}`)", model.source.yaml.display()));
        } else if model.joint_id(&name).is_some() {
            found.extend(at(st.joints.contains_key(&name), format!("initial_state.joints.{name}")));
            found.extend(at(scenario.drive(&name).is_some(), format!("drives.{name}")));
            found.extend(at(scenario.extra_joint_torques.contains_key(&name), format!("extra_joint_torques.{name}")));
            found.push(format!("{}: joint[{name}]", model.source.urdf.display()));
        } else if let Some(i) = model.flexible.iter().position(|l| model.bodies[l.body].name == name) {
            found.push(format!("{}: flexible_links[{i}] (`{name}`)", model.source.yaml.display()));
        }
    }
    if found.is_empty() {
        found.push(format!(
            "{}:{}: integrator (method {}, rtol {}, atol {})",
            path.display(),
            scenario.locate("integrator").map_or("?".to_string(), |l| l.to_string()),
            scenario.integrator.method,
            scenario.integrator.rtol,
            scenario.integrator.atol
        ));
    }
    found.join("; ")
}

/// Largest output `sinew run` writes without `--force` [bytes] (estimated): 1 GiB.
pub const MAX_OUTPUT_BYTES: u64 = 1 << 30;
/// Bytes per number in the CSV estimate (a shortest round-trip `f64` and its separator).
const BYTES_PER_NUMBER: u64 = 20;

/// What a run will write, estimated before it starts.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputEstimate {
    /// Rows of `timeseries.csv`.
    pub rows: u64,
    /// Columns of `timeseries.csv`.
    pub columns: u64,
    /// Strain-profile times.
    pub profile_times: u64,
    /// Rows of `strain_profiles.csv` (times × links × stations).
    pub profile_rows: u64,
    /// Estimated bytes of `timeseries.csv`.
    pub timeseries_bytes: u64,
    /// Estimated bytes of `strain_profiles.csv`.
    pub profile_bytes: u64,
}

impl OutputEstimate {
    /// Both files together [bytes].
    pub fn bytes(&self) -> u64 {
        self.timeseries_bytes.saturating_add(self.profile_bytes)
    }
}

/// Estimates the size of a run's CSV output from its settings (no integration).
pub fn estimate_output(path: &Path, scenario: &Scenario, model: &Model) -> anyhow::Result<OutputEstimate> {
    let probe = scenario_dynamics(path, scenario, model)?;
    let shape_names = probe.contact_set().map(|c| c.shape_names.clone()).unwrap_or_default();
    let driven: Vec<String> = scenario.drives.iter().map(|d| d.joint.clone()).collect();
    let columns = output::timeseries_header(model, &shape_names, &driven).len() as u64;
    let count = |dt: f64| ((scenario.duration / dt).floor() + 2.0) as u64;
    let rows = count(scenario.output_interval);
    let profile_times = count(scenario.strain_profile_interval);
    let profile_rows = profile_times.saturating_mul(model.flexible.len() as u64).saturating_mul(scenario.strain_stations as u64);
    let name_len = model.flexible.iter().map(|l| model.bodies[l.body].name.len() as u64).max().unwrap_or(0);
    Ok(OutputEstimate {
        rows,
        columns,
        profile_times,
        profile_rows,
        timeseries_bytes: rows.saturating_mul(columns).saturating_mul(BYTES_PER_NUMBER),
        profile_bytes: profile_rows.saturating_mul(5 * BYTES_PER_NUMBER + name_len + 1),
    })
}

/// Refuses a scenario whose estimated output is above [`MAX_OUTPUT_BYTES`],
/// naming the settings that make it so (`sinew run --force` skips this).
pub fn check_output_size(path: &Path) -> anyhow::Result<OutputEstimate> {
    let (scenario, model) = load(path)?;
    let e = estimate_output(path, &scenario, &model)?;
    if e.bytes() <= MAX_OUTPUT_BYTES {
        return Ok(e);
    }
    let (field, cause) = if e.timeseries_bytes >= e.profile_bytes {
        (
            "output_interval",
            format!(
                "{} rows × {} columns of timeseries.csv (duration {} s / output_interval {} s)",
                e.rows, e.columns, scenario.duration, scenario.output_interval
            ),
        )
    } else {
        (
            if scenario.locate("strain_profile_interval").is_some() { "strain_profile_interval" } else { "strain_stations" },
            format!(
                "{} rows of strain_profiles.csv ({} times × {} flexible links × {} strain_stations; duration {} s / strain_profile_interval {} s)",
                e.profile_rows,
                e.profile_times,
                model.flexible.len(),
                scenario.strain_stations,
                scenario.duration,
                scenario.strain_profile_interval
            ),
        )
    };
    let line = scenario.locate(field).map(|l| format!(":{l}")).unwrap_or_default();
    anyhow::bail!(
        "{}{line}: {field}: expected a run writing at most {} bytes (1 GiB, estimated; `sinew run --force` runs it anyway), found an estimated {} bytes: {cause}",
        path.display(),
        MAX_OUTPUT_BYTES,
        e.bytes()
    )
}

fn progress_bar(enabled: bool, duration: f64) -> indicatif::ProgressBar {
    use std::io::IsTerminal;
    if !enabled || !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new((duration * 1000.0) as u64);
    if let Ok(style) = indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} ms simulated  [{elapsed_precise} < {eta}]") {
        bar.set_style(style);
    }
    bar
}

