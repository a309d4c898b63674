//! What a run writes: the columns of `timeseries.csv`, the rows of
//! `strain_profiles.csv`, and the state-component names used in diagnostics.
//! Column meanings and units are documented in `docs/outputs.md`.

use sinew_dynamics::{Dynamics, Energy};
use sinew_model::Model;

/// Name of every component of the ODE state `y = [q, u, muscle states]`.
pub fn state_names(model: &Model) -> Vec<String> {
    let mut coords = Vec::with_capacity(model.n_coords);
    for c in model.coordinate_names() {
        coords.push(format!("{c}.q"));
    }
    for l in &model.flexible {
        let name = &model.bodies[l.body].name;
        for i in 0..l.n_dof() {
            coords.push(format!("{name}.{}", l.coord_name(i)));
        }
    }
    let mut names = coords.clone();
    for c in &coords {
        names.push(speed_name(c));
    }
    for m in &model.muscles {
        for s in m.mtu.state_names() {
            names.push(format!("{}.{s}", m.name));
        }
    }
    names
}

/// `elbow.q` → `elbow.s`; `forearm.flex1` → `forearm.flex1.s`.
fn speed_name(coord: &str) -> String {
    match coord.strip_suffix(".q") {
        Some(j) => format!("{j}.s"),
        None => format!("{coord}.s"),
    }
}

/// The header of `timeseries.csv`.
///
/// `contact_shapes` names the collision shapes of a run with an environment
/// (empty otherwise): each gets a `contact.<shape>.normal_force` column.
/// `energy.joint_limits` is present when the model enforces joint limits,
/// `energy.contact` when there are contact shapes.
/// `driven` names the joints a scenario drives: each gets a
/// `<joint>.drive_force` column (the generalized force the prescribed motion needs).
pub fn timeseries_header(model: &Model, contact_shapes: &[String], driven: &[String]) -> Vec<String> {
    let mut h = vec!["time".to_string()];
    let states = state_names(model);
    h.extend_from_slice(&states[..2 * model.n_coords]);
    for m in &model.muscles {
        for q in ["excitation", "activation", "fiber_length", "fiber_velocity", "pennation", "tendon_force", "tendon_strain"] {
            h.push(format!("{}.{q}", m.name));
        }
    }
    for c in model.coordinate_names() {
        h.push(format!("{c}.torque"));
    }
    for j in &model.joints {
        if j.is_moving() {
            for c in REACTION_NAMES {
                h.push(format!("{}.{c}", j.name));
            }
        }
    }
    for l in &model.flexible {
        let name = &model.bodies[l.body].name;
        for q in ["tip_deflection", "tip_slope", "max_strain", "max_strain_x", "max_stress"].iter().chain(&crate::stress::SERIES_COLUMNS) {
            h.push(format!("{name}.{q}"));
        }
    }
    for e in energy_names(model, !contact_shapes.is_empty()) {
        h.push(format!("energy.{e}"));
    }
    for c in contact_shapes {
        h.push(format!("contact.{c}.normal_force"));
    }
    for j in driven {
        h.push(format!("{j}.drive_force"));
    }
    h
}

fn energy_names(model: &Model, contact: bool) -> Vec<&'static str> {
    let mut v = ENERGY_NAMES[..7].to_vec();
    if model.joint_limits.is_some() {
        v.push("joint_limits");
    }
    if contact {
        v.push("contact");
    }
    v.push("total");
    v
}

/// Joint reaction load components (world frame, parent on child, about the joint origin).
const REACTION_NAMES: [&str; 6] = ["reaction_fx", "reaction_fy", "reaction_fz", "reaction_mx", "reaction_my", "reaction_mz"];

const ENERGY_NAMES: [&str; 8] = ["kinetic", "gravity", "bone_strain", "passive_joint", "tendon", "fiber", "muscle_kinetic", "total"];

fn energy_values(model: &Model, contact: bool, e: &Energy) -> Vec<f64> {
    let mut v = vec![e.kinetic, e.gravity, e.bone_strain, e.passive_joint, e.tendon, e.fiber, e.muscle_kinetic];
    if model.joint_limits.is_some() {
        v.push(e.joint_limits);
    }
    if contact {
        v.push(e.contact);
    }
    v.push(e.total());
    v
}

/// Peak surface strain of a flexible link at one instant.
#[derive(Debug, Clone, Copy)]
pub struct LinkStrain {
    /// Largest surface strain magnitude over the link, `c max|w''|`.
    pub max_strain: f64,
    /// Where it occurs [m from the root].
    pub x: f64,
}

/// One row of `timeseries.csv` (same order as [`timeseries_header`]).
/// `dynamics` must have just evaluated the derivatives at `y` (its workspace
/// holds the muscle outputs and joint torques); `energy` is the breakdown at
/// `y`; `stress` the recovered extremes of each link since the previous row.
pub fn timeseries_row(
    dynamics: &Dynamics<'_>,
    t: f64,
    y: &[f64],
    excitations: &[f64],
    energy: &Energy,
    strains: &[LinkStrain],
    stress: &[crate::stress::LinkExtremes],
    row: &mut Vec<f64>,
) {
    let model = dynamics.model();
    row.clear();
    row.push(t);
    row.extend_from_slice(&y[..2 * model.n_coords]);
    let ws = &dynamics.ws;
    for (i, o) in ws.muscles.iter().enumerate() {
        row.extend_from_slice(&[
            excitations[i],
            // The activation the forces use, in its range (not the raw state).
            o.activation,
            o.fiber_length,
            o.fiber_velocity,
            o.pennation_angle,
            o.tendon_force,
            o.tendon_strain,
        ]);
    }
    row.extend_from_slice(&ws.joint_torque);
    let reactions = dynamics.joint_reactions(y);
    for (j, joint) in model.joints.iter().enumerate() {
        if joint.is_moving() {
            let (f, m) = reactions[j];
            row.extend_from_slice(&[f.x, f.y, f.z, m.x, m.y, m.z]);
        }
    }
    for (f, l) in model.flexible.iter().enumerate() {
        let qf = &y[l.coord_offset..l.coord_offset + l.n_dof()];
        let s = strains[f];
        row.extend_from_slice(&[
            qf[l.beam.tip_deflection_dof()],
            qf[l.beam.tip_slope_dof()],
            s.max_strain,
            s.x,
            s.max_strain * l.youngs_modulus,
        ]);
        row.extend_from_slice(&stress[f].row_values());
    }
    let shapes = dynamics.contact_set().map_or(0, |c| c.shape_names.len());
    row.extend_from_slice(&energy_values(model, shapes > 0, energy));
    if shapes > 0 {
        let start = row.len();
        row.resize(start + shapes, 0.0);
        for c in &ws.contacts {
            row[start + c.shape] += c.normal_force;
        }
    }
    row.extend_from_slice(&ws.drive_force);
}

/// Peak surface strain of each flexible link at `y`.
pub fn link_strains(model: &Model, y: &[f64]) -> Vec<LinkStrain> {
    model
        .flexible
        .iter()
        .map(|l| {
            let qf = &y[l.coord_offset..l.coord_offset + l.n_dof()];
            let (e, x) = l.max_abs_surface_strain(qf);
            LinkStrain { max_strain: e.abs(), x }
        })
        .collect()
}

/// Stations along link `l` for strain profiles: `n` equally spaced points from root to tip.
pub fn stations(length: f64, n: usize) -> Vec<f64> {
    let n = n.max(2);
    (0..n).map(|i| length * i as f64 / (n - 1) as f64).collect()
}

/// Unit of a `timeseries.csv` column of `model`: as [`column_unit`], with a
/// translational coordinate's value, speed and generalized forces (a prismatic
/// joint's, a custom joint's translation) in m, m/s, N.
pub fn column_unit_in(model: &Model, name: &str) -> &'static str {
    if let Some((coord, last)) = name.rsplit_once('.')
        && let Some(c) = model.coordinate(coord)
        && c.motion == sinew_model::Motion::Translational
    {
        match last {
            "q" => return "m",
            "s" => return "m/s",
            "torque" | "drive_force" => return "N",
            _ => {}
        }
    }
    column_unit(name)
}

/// Unit of a `timeseries.csv` column, from its name (see `docs/outputs.md`).
/// Joint coordinates are taken as revolute (`rad`); prismatic joints would be `m`.
pub fn column_unit(name: &str) -> &'static str {
    let last = name.rsplit('.').next().unwrap_or(name);
    if name == "time" {
        return "s";
    }
    if name.starts_with("energy.") {
        return "J";
    }
    // Flex coordinates alternate nodal deflection [m] and slope [rad] (both
    // bending planes); twist nodes are rad, stretch nodes m.
    let flex = |s: &str| s.strip_prefix("flexn").or_else(|| s.strip_prefix("flex")).and_then(|i| i.parse::<usize>().ok());
    let parts: Vec<&str> = name.split('.').collect();
    let speed = last == "s";
    let node = |pre: &str| parts.iter().rev().take(2).any(|p| p.strip_prefix(pre).is_some_and(|i| i.parse::<usize>().is_ok()));
    if node("twist") {
        return if speed { "rad/s" } else { "rad" };
    }
    if node("stretch") {
        return if speed { "m/s" } else { "m" };
    }
    if let Some(i) = parts.iter().rev().take(2).find_map(|p| flex(p)) {
        return match (i % 2 == 1, speed) {
            (true, false) => "m",
            (true, true) => "m/s",
            (false, false) => "rad",
            (false, true) => "rad/s",
        };
    }
    match last {
        "q" => "rad",
        "s" => "rad/s",
        "torque" | "drive_force" | "reaction_mx" | "reaction_my" | "reaction_mz" => "N m",
        "reaction_fx" | "reaction_fy" | "reaction_fz" => "N",
        "tendon_force" | "normal_force" => "N",
        "fiber_length" | "tip_deflection" | "max_strain_x" | "max_principal_strain_x" | "min_principal_strain_x" | "max_von_mises_x" => "m",
        "fiber_velocity" => "m/s",
        "pennation" | "tip_slope" => "rad",
        "max_stress" | "max_von_mises" => "Pa",
        _ if last.ends_with("_time") => "s",
        _ if last.ends_with("_angle") => "rad",
        _ => "-",
    }
}
