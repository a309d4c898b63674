//! `sinew modes`: natural frequencies, damping ratios and mode shapes of the
//! equations linearized about a configuration ([`sinew_dynamics::linearize`]),
//! the model's default one or a scenario's initial state, with the joints
//! locked (elastic modes of the bones) or free (the whole limb).

use std::collections::BTreeMap;
use std::fmt::Write;
use std::path::Path;

use anyhow::Context;
use serde::Serialize;
use sinew_dynamics::Inputs;
use sinew_dynamics::linearize::{self, LinearModes, Linearization, Stability};
use sinew_model::Model;
use sinew_scenario::Scenario;

/// A state to linearize about, with what acts there.
#[derive(Debug, Clone)]
pub struct Configuration {
    /// The state `[q, u, muscle states]` (speeds are ignored by the linearization).
    pub y0: Vec<f64>,
    /// Constant extra torques per joint coordinate (they enter the residual only).
    pub joint_torques: Vec<f64>,
    /// Coordinates driven by a prescribed motion: held fixed, free or not.
    pub driven: Vec<usize>,
    /// What this configuration is, for the report.
    pub description: String,
    /// What the linearization leaves out of it (reported as warnings).
    pub omitted: Vec<String>,
}

/// The model's default configuration: every `q = 0` (flex undeformed), at
/// rest, each muscle in static equilibrium at zero activation.
pub fn default_configuration(model: &Model) -> anyhow::Result<Configuration> {
    let n = model.n_coords;
    let act = vec![0.0; model.muscles.len()];
    let y0 = sinew_dynamics::initial_state(model, &vec![0.0; n], &vec![0.0; n], &act)?;
    Ok(Configuration {
        y0,
        joint_torques: vec![0.0; model.n_joint_coords],
        driven: Vec::new(),
        description: "model default: all joint coordinates 0, undeformed, muscles in equilibrium at zero activation".into(),
        omitted: Vec::new(),
    })
}

/// The initial state (t = 0) of a scenario as `sinew run` builds it: joint
/// coordinates and speeds from `initial_state`, overridden by the drives at
/// t = 0, flex as `initial_state.flex` says (undeformed, `static` or `quasi_static`),
/// activations the steady state of the excitation just
/// before t = 0 unless `initial_state.muscles` gives them, every fiber in
/// static equilibrium; plus the scenario's extra joint torques and driven
/// coordinates (the runner's own binding, `run::initial_configuration`).
pub fn scenario_configuration(path: &Path, scenario: &Scenario, model: &Model) -> anyhow::Result<Configuration> {
    let crate::run::InitialConfiguration { y0, joint_torques, driven } = crate::run::initial_configuration(path, scenario, model)?;
    Ok(Configuration {
        y0,
        joint_torques,
        driven,
        description: format!("scenario `{}` at t = 0 ({})", scenario.name, path.display()),
        omitted: {
            let mut v: Vec<String> = Vec::new();
            if !scenario.environment.is_empty() {
                v.push("the scenario's environment (contact objects) is not part of the linearization: contact forces are left out".into());
            }
            let feedback: Vec<&str> = scenario.excitations.iter().filter(|(_, e)| e.feedback().is_some()).map(|(m, _)| m.as_str()).collect();
            if !feedback.is_empty() {
                v.push(format!(
                    "the feedback excitations ({}) are not part of the linearization: their activations are held at the initial state's values (the feedback evaluated there), the loops' gains kp, kd are left out",
                    feedback.join(", ")
                ));
            }
            v
        },
    })
}

/// A linearization, its modes and what the report says about them.
#[derive(Debug, Clone)]
pub struct Analysis {
    /// The linearized equations.
    pub linearization: Linearization,
    /// Their modes.
    pub modes: LinearModes,
    /// Names of every coordinate of the model (`q` order).
    pub coord_names: Vec<String>,
    /// Warnings: not an equilibrium, non-symmetric stiffness, speeds ignored.
    pub warnings: Vec<String>,
}

/// Linearize `model` about `config` with the joint coordinates locked (the
/// elastic modes of the bones) or free; driven coordinates are held either way.
pub fn analyze(model: &Model, config: &Configuration, free: bool) -> anyhow::Result<Analysis> {
    let mut locked = config.driven.clone();
    if !free {
        if model.n_coords == model.n_joint_coords {
            anyhow::bail!("model `{}` has no flexible links: with the joints locked there are no modes (use --free)", model.name);
        }
        locked.extend(0..model.n_joint_coords);
    }
    let inputs = Inputs { excitations: &[], joint_torques: &config.joint_torques, prescribed: &[] };
    let lin = linearize::linearize_with(model, &config.y0, &locked, inputs)?;
    let modes = linearize::modes(&lin)?;
    let coord_names = crate::output::state_names(model)[..model.n_coords].to_vec();
    let mut warnings = Vec::new();
    let off = lin.out_of_equilibrium();
    if !off.is_empty() {
        let list: Vec<String> = off.iter().map(|(c, r)| format!("{} {r:.4e}", coord_names[*c])).collect();
        warnings.push(format!(
            "the configuration is not an equilibrium: residual generalized force |f(q0, 0)| = {:.4e} in the free coordinates ({}; N m or N); the modes describe the tangent system there only",
            lin.residual_norm(),
            list.join(", ")
        ));
    }
    if modes.asymmetry > 1e-6 {
        warnings.push(format!(
            "the stiffness K = -df/dq is not symmetric (|K - K^T|/|K| = {:.3e}): non-conservative forces (follower loads, friction) act; the modes use its symmetric part",
            modes.asymmetry
        ));
    }
    warnings.extend(config.omitted.iter().cloned());
    if lin.speeds_ignored {
        warnings.push("the initial speeds are not zero: linearized at rest (u = 0) in the same configuration".into());
    }
    Ok(Analysis { linearization: lin, modes, coord_names, warnings })
}

#[derive(Serialize)]
struct Dominant {
    coordinate: String,
    /// Share of the mode's kinetic energy, diagonal of `M` only: `φ_i² M_ii / Σ φ_j² M_jj`.
    share: f64,
}

#[derive(Serialize)]
struct ModeJson {
    mode: usize,
    /// `oscillating`, `neutral` or `unstable`.
    stability: &'static str,
    omega_squared: f64,
    frequency_hz: Option<f64>,
    omega: Option<f64>,
    growth_rate: Option<f64>,
    damping_ratio: Option<f64>,
    dominant: Vec<Dominant>,
    shape: Vec<f64>,
}

#[derive(Serialize)]
struct ModesJson {
    model: String,
    configuration: String,
    scenario: Option<String>,
    /// Every coordinate's value in the configuration.
    configuration_q: BTreeMap<String, f64>,
    /// `locked` or `free`.
    joints: &'static str,
    locked_coordinates: Vec<String>,
    /// The free coordinates: rows of the shapes.
    coordinates: Vec<String>,
    /// Per mode, ascending in ω²: ω/2π of oscillating modes, null otherwise.
    frequencies_hz: Vec<Option<f64>>,
    /// Mode shapes (mass-normalized), one entry per mode, one value per coordinate.
    shapes: Vec<Vec<f64>>,
    modes: Vec<ModeJson>,
    stiffness_asymmetry: f64,
    zero_tolerance: f64,
    /// Residual generalized force per free coordinate.
    residual: BTreeMap<String, f64>,
    equilibrium: bool,
    warnings: Vec<String>,
}

fn stability_name(s: Stability) -> &'static str {
    match s {
        Stability::Oscillating => "oscillating",
        Stability::Neutral => "neutral",
        Stability::Unstable => "unstable",
    }
}

/// Coordinates carrying at least 5 % of mode `k`'s kinetic energy, largest
/// first (at least one, at most four).
fn dominant(a: &Analysis, k: usize) -> Vec<Dominant> {
    let shares = a.modes.energy_shares.column(k);
    let mut idx: Vec<usize> = (0..shares.len()).collect();
    idx.sort_by(|&i, &j| shares[j].abs().total_cmp(&shares[i].abs()));
    idx.iter()
        .enumerate()
        .take_while(|(r, i)| *r == 0 || shares[**i].abs() >= 0.05)
        .take(4)
        .map(|(_, &i)| Dominant { coordinate: a.coord_names[a.linearization.free[i]].clone(), share: shares[i] })
        .collect()
}

/// `sinew modes <model> [--json]` about the model's default configuration,
/// joints locked.
pub fn modes_report(path: &Path, json: bool) -> anyhow::Result<String> {
    modes_command(path, None, false, json)
}

/// `sinew modes <model> [--scenario S] [--free] [--json]`: the report as text or JSON.
pub fn modes_command(path: &Path, scenario: Option<&Path>, free: bool, json: bool) -> anyhow::Result<String> {
    let (model, config) = match scenario {
        None => {
            let model = sinew_model::load(path)?;
            let config = default_configuration(&model).with_context(|| format!("{}: default configuration", path.display()))?;
            (model, config)
        }
        Some(s) => {
            let (sc, model) = crate::run::load(s)?;
            let same = match (sc.model_path.canonicalize(), path.canonicalize()) {
                (Ok(a), Ok(b)) => a == b,
                _ => false,
            };
            if !same {
                let line = sc.locate("model").map(|l| format!(":{l}")).unwrap_or_default();
                anyhow::bail!(
                    "{}{line}: model: the scenario names model {}, not the model given ({})",
                    s.display(),
                    sc.model_path.display(),
                    path.display()
                );
            }
            let config = scenario_configuration(s, &sc, &model)?;
            (model, config)
        }
    };
    let a = analyze(&model, &config, free).map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
    let lin = &a.linearization;
    let m = &a.modes;
    let names_of = |cs: &[usize]| cs.iter().map(|&c| a.coord_names[c].clone()).collect::<Vec<_>>();
    let joints = if free { "free" } else { "locked" };
    if json {
        let nm = m.omega_squared.len();
        let shapes = (0..nm).map(|k| m.shapes.column(k).iter().copied().collect()).collect();
        let modes = (0..nm)
            .map(|k| {
                let osc = m.stability[k] == Stability::Oscillating;
                ModeJson {
                    mode: k + 1,
                    stability: stability_name(m.stability[k]),
                    omega_squared: m.omega_squared[k],
                    frequency_hz: m.frequency_hz(k),
                    omega: osc.then_some(m.frequencies[k]),
                    growth_rate: (m.stability[k] == Stability::Unstable).then_some(m.growth_rates[k]),
                    damping_ratio: m.damping_ratios[k],
                    dominant: dominant(&a, k),
                    shape: m.shapes.column(k).iter().copied().collect(),
                }
            })
            .collect();
        let out = ModesJson {
            model: model.name.clone(),
            configuration: config.description.clone(),
            scenario: scenario.map(|s| s.display().to_string()),
            configuration_q: a.coord_names.iter().cloned().zip(lin.q0.iter().copied()).collect(),
            joints,
            locked_coordinates: names_of(&lin.locked),
            coordinates: names_of(&lin.free),
            frequencies_hz: (0..nm).map(|k| m.frequency_hz(k)).collect(),
            shapes,
            modes,
            stiffness_asymmetry: m.asymmetry,
            zero_tolerance: m.zero_tolerance,
            residual: lin.free.iter().enumerate().map(|(i, &c)| (a.coord_names[c].clone(), lin.residual[i])).collect(),
            equilibrium: lin.out_of_equilibrium().is_empty(),
            warnings: a.warnings.clone(),
        };
        return Ok(serde_json::to_string_pretty(&out)? + "\n");
    }
    let mut s = String::new();
    let _ = writeln!(s, "model `{}`: natural frequencies of the linearized system, tip bodies included", model.name);
    let _ = writeln!(s, "configuration: {}", config.description);
    let q0: Vec<String> = (0..model.n_joint_coords).map(|c| format!("{} = {:.6}", a.coord_names[c], lin.q0[c])).collect();
    if !q0.is_empty() {
        let _ = writeln!(s, "joint coordinates: {}", q0.join(", "));
    }
    let held = if lin.locked.is_empty() { "none".to_string() } else { names_of(&lin.locked).join(", ") };
    let _ = writeln!(s, "joints {joints}; held fixed: {held}");
    let _ = writeln!(s, "{:>5}  {:>14}  {:>14}", "mode", "frequency [Hz]", "omega [rad/s]");
    for k in 0..m.omega_squared.len() {
        match m.stability[k] {
            Stability::Oscillating => {
                let _ = writeln!(s, "{:>5}  {:>14.4}  {:>14.3}", k + 1, m.frequencies[k] / (2.0 * std::f64::consts::PI), m.frequencies[k]);
            }
            Stability::Neutral => {
                let _ = writeln!(
                    s,
                    "{:>5}  {:>14}  {:>14}  neutral: no restoring force (|omega^2| = {:.2e} <= {:.2e} rad^2/s^2)",
                    k + 1,
                    0,
                    0,
                    m.omega_squared[k].abs(),
                    m.zero_tolerance
                );
            }
            Stability::Unstable => {
                let _ = writeln!(
                    s,
                    "{:>5}  {:>14}  {:>14}  UNSTABLE: grows as exp({:.4} t / s) (omega^2 = {:.4e} rad^2/s^2)",
                    k + 1,
                    "-",
                    "-",
                    m.growth_rates[k],
                    m.omega_squared[k]
                );
            }
        }
    }
    let _ = writeln!(s, "{:>5}  {:>13}  dominant coordinates (share of modal kinetic energy, diagonal of M)", "mode", "damping ratio");
    for k in 0..m.omega_squared.len() {
        let zeta = m.damping_ratios[k].map_or("-".to_string(), |z| format!("{z:.4}"));
        let dom: Vec<String> = dominant(&a, k).iter().map(|d| format!("{} {:.0}%", d.coordinate, 100.0 * d.share)).collect();
        let _ = writeln!(s, "{:>5}  {:>13}  {}", k + 1, zeta, dom.join(", "));
    }
    let _ = writeln!(s, "stiffness asymmetry |K - K^T|/|K| = {:.2e}", m.asymmetry);
    for w in &a.warnings {
        let _ = writeln!(s, "warning: {w}");
    }
    Ok(s)
}
