//! Bone stress at the output: at each station of every flexible link, the
//! internal loads by force summation (`Dynamics::section_loads`) and the
//! extremes over the section's outer surface (`sinew_beam::Section`), beside
//! the displacement-based strain `−c w''`; the per-link extremes of one
//! instant, and the running peaks between output rows.
//!
//! Column meanings, units and sign conventions: `docs/outputs.md`.

use sinew_dynamics::{Dynamics, SectionLoads, SectionPlan};

/// A joint reaction: force [N] and moment [N m], world frame ([`Dynamics::joint_reactions`]).
pub type Reaction = (nalgebra::Vector3<f64>, nalgebra::Vector3<f64>);
use sinew_model::Model;

/// The values of a profile at one station, in this order (`strain_profiles.csv`
/// after `time, link, x, curvature`). `curvature_strain` is `−c w''` of the
/// elements (`FlexibleLink::surface_strain`); the rest are recovered from the loads.
pub const PROFILE_FIELDS: [&str; 14] = [
    "curvature_strain",
    "surface_strain",
    "axial_force",
    "shear_force_b",
    "shear_force_n",
    "torque",
    "bending_moment_b",
    "bending_moment_n",
    "max_principal_strain",
    "max_principal_angle",
    "min_principal_strain",
    "min_principal_angle",
    "von_mises_stress",
    "von_mises_angle",
];

/// Index of a field in a station's record ([`PROFILE_FIELDS`]).
pub fn field(name: &str) -> usize {
    PROFILE_FIELDS.iter().position(|f| *f == name).unwrap_or(usize::MAX)
}

/// [`field`] at compile time (the hot loops read fixed indices).
const fn field_index(name: &str) -> usize {
    let mut i = 0;
    while i < PROFILE_FIELDS.len() {
        let (a, b) = (PROFILE_FIELDS[i].as_bytes(), name.as_bytes());
        if a.len() == b.len() {
            let mut k = 0;
            while k < a.len() && a[k] == b[k] {
                k += 1;
            }
            if k == a.len() {
                return i;
            }
        }
        i += 1;
    }
    panic!("not a profile field")
}

const MAX_PRINCIPAL: usize = field_index("max_principal_strain");
const MAX_PRINCIPAL_ANGLE: usize = field_index("max_principal_angle");
const MIN_PRINCIPAL: usize = field_index("min_principal_strain");
const MIN_PRINCIPAL_ANGLE: usize = field_index("min_principal_angle");
const VON_MISES: usize = field_index("von_mises_stress");
const VON_MISES_ANGLE: usize = field_index("von_mises_angle");

/// Stations of link `f`: `n` equally spaced from root to tip, plus both sides
/// of every interior load point (`Dynamics::stress_stations`).
pub fn link_stations(dynamics: &Dynamics<'_>, f: usize, n: usize) -> Vec<f64> {
    let base = crate::output::stations(dynamics.model().flexible[f].beam.length(), n);
    dynamics.stress_stations(f, &base)
}

/// The profile record of link `f` at the stations of `plan` ([`PROFILE_FIELDS`]
/// per station, station after station), after `dynamics` evaluated the
/// derivatives at `y`; `reactions` are the joint reactions there (at least
/// those of the joints the link carries, [`SectionPlan::carried`]), `loads` scratch.
pub fn profile(dynamics: &Dynamics<'_>, y: &[f64], f: usize, plan: &SectionPlan, reactions: &[Reaction], loads: &mut Vec<SectionLoads>, out: &mut Vec<f64>) {
    let model = dynamics.model();
    let link = &model.flexible[f];
    let qf = &y[link.coord_offset..link.coord_offset + link.n_dof()];
    let c = link.section.semi_axes[0];
    out.clear();
    dynamics.section_loads_into(y, plan, reactions, loads);
    for s in loads.iter() {
        let ext = s.surface(&link.section);
        let surface = link.section.axial_strain(&s.loads(), c, 0.0);
        out.extend_from_slice(&[link.surface_strain(qf, s.x), surface]);
        out.extend(s.force.iter().chain(s.moment.iter()));
        out.extend_from_slice(&[ext.max_principal.0, ext.max_principal.1, ext.min_principal.0, ext.min_principal.1]);
        out.extend_from_slice(&[ext.von_mises.0, ext.von_mises.1]);
    }
}

/// An extreme over a link and over time: value, when [s], where [m], perimeter angle [rad].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Extreme {
    /// Value.
    pub value: f64,
    /// Time [s].
    pub time: f64,
    /// Station [m from the root].
    pub x: f64,
    /// Perimeter angle θ [rad]: the surface point `(c cos θ, c₂ sin θ)` in `(e_b, e_n)`.
    pub angle: f64,
}

impl Extreme {
    fn start(value: f64) -> Self {
        Extreme { value, time: f64::NAN, x: f64::NAN, angle: f64::NAN }
    }
}

/// The extremes of one link: most tensile and most compressive principal
/// strain, largest von Mises stress [Pa].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LinkExtremes {
    /// Largest principal strain ε₁ (tension positive).
    pub max_principal_strain: Extreme,
    /// Smallest principal strain ε₂ (compression negative).
    pub min_principal_strain: Extreme,
    /// Largest von Mises stress [Pa].
    pub max_von_mises: Extreme,
}

/// Names of the per-link columns of `timeseries.csv`, in row order.
pub const SERIES_COLUMNS: [&str; 12] = [
    "max_principal_strain",
    "max_principal_strain_time",
    "max_principal_strain_x",
    "max_principal_strain_angle",
    "min_principal_strain",
    "min_principal_strain_time",
    "min_principal_strain_x",
    "min_principal_strain_angle",
    "max_von_mises",
    "max_von_mises_time",
    "max_von_mises_x",
    "max_von_mises_angle",
];

impl LinkExtremes {
    /// Nothing seen yet.
    pub fn empty() -> Self {
        LinkExtremes {
            max_principal_strain: Extreme::start(f64::NEG_INFINITY),
            min_principal_strain: Extreme::start(f64::INFINITY),
            max_von_mises: Extreme::start(f64::NEG_INFINITY),
        }
    }

    /// Take in the profile record `rec` of a link at `stations`, time `t`
    /// (strictly larger or smaller values win: ties keep the earlier, then the
    /// smaller `x`).
    pub fn observe_profile(&mut self, t: f64, stations: &[f64], rec: &[f64]) {
        for (&x, r) in stations.iter().zip(rec.chunks_exact(PROFILE_FIELDS.len())) {
            let e = |v: f64, angle: f64| Extreme { value: v, time: t, x, angle };
            self.take(&LinkExtremes {
                max_principal_strain: e(r[MAX_PRINCIPAL], r[MAX_PRINCIPAL_ANGLE]),
                min_principal_strain: e(r[MIN_PRINCIPAL], r[MIN_PRINCIPAL_ANGLE]),
                max_von_mises: e(r[VON_MISES], r[VON_MISES_ANGLE]),
            });
        }
    }

    /// Keep the more extreme of each of `self` and `other`.
    pub fn take(&mut self, other: &LinkExtremes) {
        if other.max_principal_strain.value > self.max_principal_strain.value {
            self.max_principal_strain = other.max_principal_strain;
        }
        if other.min_principal_strain.value < self.min_principal_strain.value {
            self.min_principal_strain = other.min_principal_strain;
        }
        if other.max_von_mises.value > self.max_von_mises.value {
            self.max_von_mises = other.max_von_mises;
        }
    }

    /// The row values ([`SERIES_COLUMNS`]).
    pub fn row_values(&self) -> [f64; 12] {
        let [a, b, c] = [self.max_principal_strain, self.min_principal_strain, self.max_von_mises];
        [a.value, a.time, a.x, a.angle, b.value, b.time, b.x, b.angle, c.value, c.time, c.x, c.angle]
    }

    /// From row values ([`SERIES_COLUMNS`]).
    pub fn from_row(v: &[f64]) -> Self {
        let e = |i: usize| Extreme { value: v[i], time: v[i + 1], x: v[i + 2], angle: v[i + 3] };
        LinkExtremes { max_principal_strain: e(0), min_principal_strain: e(4), max_von_mises: e(8) }
    }

    /// The larger of the tensile and compressive principal strain magnitudes,
    /// `max(ε₁, −ε₂)`, what the yield check compares.
    pub fn strain_magnitude(&self) -> f64 {
        self.max_principal_strain.value.max(-self.min_principal_strain.value)
    }
}

/// The stations of every link of `model` for `dynamics` (`n` equally spaced
/// plus both sides of each load point).
pub fn all_stations(dynamics: &Dynamics<'_>, model: &Model, n: usize) -> Vec<Vec<f64>> {
    (0..model.flexible.len()).map(|f| link_stations(dynamics, f, n)).collect()
}

/// What the recovered stresses of `link` leave out, for `summary.json`.
pub fn notes(link: &sinew_model::FlexibleLink) -> Vec<String> {
    let mut n = Vec::new();
    if link.section.axial_stiffness.is_none() {
        n.push("no axial stiffness (neither `area` nor `axial` in the model): the axial force is reported but not in the strains (bending only)".to_string());
    }
    if link.section.torsion.is_none() {
        n.push("no `torsion` in the model: the torque is reported but its shear is not in the strains or the von Mises stress".to_string());
    }
    n
}
