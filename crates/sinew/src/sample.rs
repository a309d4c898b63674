//! Output samples: what one output instant of a run consists of, independent
//! of where it goes (files, plots, a live subscriber).
//!
//! A sample is one row of `timeseries.csv` (see [`Layout::header`]) plus, every
//! few rows, the strain profile along each flexible link. Everything a consumer
//! needs (peaks, plots) is computed from samples alone, so a process that
//! receives the samples can rebuild the runner's outputs exactly.

use sinew_dynamics::{Dynamics, Inputs};
use sinew_model::Model;

pub use sinew_live::{Layout, LinkInfo};

/// The [`Layout`] of `model`'s samples, with the profile stations `stations`
/// of each link ([`crate::stress::all_stations`]).
pub fn layout_of(model: &Model, stations: &[Vec<f64>], contact_shapes: &[String], driven: &[String]) -> Layout {
    let header = output::timeseries_header(model, contact_shapes, driven);
    let units = header.iter().map(|h| output::column_unit_in(model, h).to_string()).collect();
    Layout {
        header,
        units,
        links: model
            .flexible
            .iter()
            .zip(stations)
            .map(|(l, x)| LinkInfo {
                name: model.bodies[l.body].name.clone(),
                stations: x.clone(),
                youngs_modulus: l.youngs_modulus,
                surface_distance: l.surface_distance,
                yield_strain: l.yield_strain,
                profile_fields: stress::PROFILE_FIELDS.iter().map(|f| f.to_string()).collect(),
                stress_notes: stress::notes(l),
            })
            .collect(),
        muscles: model.muscles.iter().map(|m| m.name.clone()).collect(),
        joints: model.coordinate_names().map(String::from).collect(),
    }
}

use crate::output::{self, LinkStrain};
use crate::stress::{self, LinkExtremes};

/// Turns the integrator's state into samples (a second `Dynamics` with its own
/// workspace, so output never disturbs the integration). Each state is
/// evaluated on its own ([`SampleBuilder::evaluate`]), so states can be
/// evaluated on several threads; the peaks between rows are then taken in
/// order ([`IntervalPeaks`]).
pub(crate) struct SampleBuilder<'a> {
    model: &'a Model,
    probe: Dynamics<'a>,
    scratch: Vec<f64>,
    /// Section-load constants at the stations of each link.
    plans: Vec<sinew_dynamics::SectionPlan>,
    /// Per joint: whether some flexible link carries it (the reactions the
    /// section loads need between rows).
    carried: Vec<bool>,
    /// Joint reactions at the last state evaluated (scratch).
    reactions: Vec<stress::Reaction>,
    /// Section loads of one link (scratch).
    loads: Vec<sinew_dynamics::SectionLoads>,
    /// Placeholder extremes for the row (the merge writes the real ones).
    no_extremes: Vec<LinkExtremes>,
}

/// One output state evaluated: what the in-order merge needs.
pub(crate) struct Evaluated {
    /// Time [s].
    pub t: f64,
    /// The row (its recovered-stress columns still to be filled by
    /// [`IntervalPeaks::finish_row`]); `None` for a state between rows.
    pub row: Option<Vec<f64>>,
    /// Profile record ([`stress::PROFILE_FIELDS`] per station) of each link.
    pub profiles: Vec<Vec<f64>>,
    /// The contacts at this state (rows only).
    pub contacts: Vec<sinew_dynamics::contact::ContactRecord>,
}

impl<'a> SampleBuilder<'a> {
    pub(crate) fn new(model: &'a Model, layout: &Layout, probe: Dynamics<'a>) -> Self {
        let plans: Vec<sinew_dynamics::SectionPlan> = layout.links.iter().enumerate().map(|(f, l)| probe.section_plan(f, &l.stations)).collect();
        let carried = (0..model.joints.len()).map(|j| plans.iter().any(|p| p.carried()[j])).collect();
        SampleBuilder {
            model,
            probe,
            scratch: vec![0.0; model.n_states()],
            plans,
            carried,
            reactions: Vec::with_capacity(model.joints.len()),
            loads: Vec::new(),
            no_extremes: vec![LinkExtremes::empty(); layout.links.len()],
        }
    }

    /// Evaluate at `(t, y)` with excitations `exc` and extra joint torques: one
    /// evaluation of the derivatives, the joint reactions (every joint's for a
    /// row, which has them all; between rows only the carried joints', which
    /// the stations need), and each link's profile from them.
    pub(crate) fn evaluate(&mut self, t: f64, y: &[f64], exc: &[f64], joint_torques: &[f64], prescribed: &[sinew_dynamics::Prescribed], row: bool) -> anyhow::Result<Evaluated> {
        self.probe.derivatives(y, Inputs { excitations: exc, joint_torques, prescribed }, &mut self.scratch)?;
        self.probe.joint_reactions_into(y, if row { None } else { Some(&self.carried) }, &mut self.reactions);
        let mut profiles = Vec::with_capacity(self.plans.len());
        for (f, plan) in self.plans.iter().enumerate() {
            let mut p = Vec::new();
            stress::profile(&self.probe, y, f, plan, &self.reactions, &mut self.loads, &mut p);
            profiles.push(p);
        }
        if !row {
            return Ok(Evaluated { t, row: None, profiles, contacts: Vec::new() });
        }
        let strains: Vec<LinkStrain> = output::link_strains(self.model, y);
        let energy = self.probe.energy_after_evaluation(y)?;
        let mut r = Vec::new();
        output::timeseries_row(&self.probe, t, y, exc, &energy, &strains, &self.no_extremes, &self.reactions, &mut r);
        Ok(Evaluated { t, row: Some(r), profiles, contacts: self.probe.ws.contacts.clone() })
    }
}

/// The recovered bone-stress extremes since the last row, taken in sample
/// order: each row's stress columns hold the extremes over the states
/// between it and the previous row, its own included.
pub(crate) struct IntervalPeaks {
    stations: Vec<Vec<f64>>,
    interval: Vec<LinkExtremes>,
    /// Per link: the index in the row of its first [`stress::SERIES_COLUMNS`] value.
    offsets: Vec<usize>,
}

impl IntervalPeaks {
    pub(crate) fn new(layout: &Layout) -> Self {
        IntervalPeaks {
            stations: layout.links.iter().map(|l| l.stations.clone()).collect(),
            interval: vec![LinkExtremes::empty(); layout.links.len()],
            offsets: layout.links.iter().map(|l| layout.column(&format!("{}.{}", l.name, stress::SERIES_COLUMNS[0])).unwrap_or(usize::MAX)).collect(),
        }
    }

    /// Take the profiles of one state (time `t`) into the current interval.
    pub(crate) fn observe(&mut self, t: f64, profiles: &[Vec<f64>]) {
        for ((e, x), p) in self.interval.iter_mut().zip(&self.stations).zip(profiles) {
            e.observe_profile(t, x, p);
        }
    }

    /// Write the interval's extremes into `row` and start the next interval.
    pub(crate) fn finish_row(&mut self, row: &mut [f64]) {
        for (e, &o) in self.interval.iter().zip(&self.offsets) {
            if let Some(v) = row.get_mut(o..o + stress::SERIES_COLUMNS.len()) {
                v.copy_from_slice(&e.row_values());
            }
        }
        self.interval.fill(LinkExtremes::empty());
    }
}

/// Peak of a quantity over the output samples.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Peak {
    /// Peak value.
    pub value: f64,
    /// When [s].
    pub time: f64,
    /// Where along the link [m from the root] (strain peaks only).
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub x: Option<f64>,
}

/// Per flexible link peak strain and stress.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LinkPeak {
    /// Link name.
    pub link: String,
    /// Most tensile principal surface strain ε₁, recovered from the internal
    /// loads, over the stations, the output rows and the sub-samples between them.
    pub max_principal_strain: stress::Extreme,
    /// Most compressive principal surface strain ε₂, likewise.
    pub min_principal_strain: stress::Extreme,
    /// Largest von Mises stress [Pa], likewise.
    pub max_von_mises: stress::Extreme,
    /// Largest displacement-based surface strain magnitude `c |w''|` (the
    /// `<link>.max_strain` column) over the output rows, with time and position.
    pub curvature_strain: Peak,
    /// The bone's yield strain from the model, if given.
    pub yield_strain: Option<f64>,
    /// Whether `max(ε₁, −ε₂)` reached the yield strain (`None` without one).
    pub yield_exceeded: Option<bool>,
    /// What the recovered strain leaves out for this link (no axial stiffness, no torsion).
    pub notes: Vec<String>,
}

/// Per muscle peak tendon strain.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TendonPeak {
    /// Muscle name.
    pub muscle: String,
    /// Peak tendon strain `(l_t − l_ts)/l_ts`.
    pub strain: Peak,
    /// Peak tendon force [N].
    pub force: f64,
}

/// Everything received so far: the columns for plots and the running peaks.
#[derive(Debug, Clone)]
pub struct RunData {
    /// The layout.
    pub layout: Layout,
    /// Sample times [s].
    pub t: Vec<f64>,
    /// One vector per column after `time`.
    pub columns: Vec<Vec<f64>>,
    /// Profiles: (time, link index, the link's record: [`stress::PROFILE_FIELDS`] per station).
    pub profiles: Vec<(f64, usize, Vec<f64>)>,
    /// Peak strain and stress per link.
    pub link_peaks: Vec<LinkPeak>,
    /// Peak tendon strain per muscle.
    pub tendon_peaks: Vec<TendonPeak>,
    /// Split of the elastic energy between skeleton and musculotendon units over the rows.
    pub energy: crate::energy::EnergySplit,
    link_cols: Vec<(usize, usize, usize)>,
    tendon_cols: Vec<(usize, usize)>,
    /// Columns of `energy.bone_strain`, `energy.tendon`, `energy.fiber`.
    energy_cols: [usize; 3],
}

impl RunData {
    /// Empty run data for `layout`.
    pub fn new(layout: Layout) -> Self {
        let col = |n: String| layout.column(&n).unwrap_or(usize::MAX);
        let link_cols = layout
            .links
            .iter()
            .map(|l| (col(format!("{}.max_strain", l.name)), col(format!("{}.max_strain_x", l.name)), col(format!("{}.{}", l.name, stress::SERIES_COLUMNS[0]))))
            .collect();
        let tendon_cols = layout
            .muscles
            .iter()
            .map(|m| (col(format!("{m}.tendon_strain")), col(format!("{m}.tendon_force"))))
            .collect();
        RunData {
            t: Vec::new(),
            columns: vec![Vec::new(); layout.header.len().saturating_sub(1)],
            profiles: Vec::new(),
            link_peaks: layout
                .links
                .iter()
                .map(|l| {
                    let e = LinkExtremes::empty();
                    LinkPeak {
                        link: l.name.clone(),
                        max_principal_strain: e.max_principal_strain,
                        min_principal_strain: e.min_principal_strain,
                        max_von_mises: e.max_von_mises,
                        curvature_strain: Peak { value: 0.0, time: 0.0, x: Some(0.0) },
                        yield_strain: l.yield_strain,
                        yield_exceeded: l.yield_strain.map(|_| false),
                        notes: l.stress_notes.clone(),
                    }
                })
                .collect(),
            tendon_peaks: layout
                .muscles
                .iter()
                .map(|m| TendonPeak { muscle: m.clone(), strain: Peak { value: f64::NEG_INFINITY, time: 0.0, x: None }, force: 0.0 })
                .collect(),
            energy: crate::energy::EnergySplit::default(),
            link_cols,
            tendon_cols,
            energy_cols: ["energy.bone_strain", "energy.tendon", "energy.fiber"].map(|n| col(n.to_string())),
            layout,
        }
    }

    /// Take in one row (`row[0]` is the time).
    pub fn push_row(&mut self, row: &[f64]) {
        let t = row[0];
        self.t.push(t);
        for (c, v) in self.columns.iter_mut().zip(&row[1..]) {
            c.push(*v);
        }
        for (f, &(ci, xi, si)) in self.link_cols.iter().enumerate() {
            let p = &mut self.link_peaks[f];
            if let (Some(&e), Some(&x)) = (row.get(ci), row.get(xi))
                && e > p.curvature_strain.value
            {
                p.curvature_strain = Peak { value: e, time: t, x: Some(x) };
            }
            if let Some(v) = row.get(si..si + stress::SERIES_COLUMNS.len()) {
                let mut all = LinkExtremes { max_principal_strain: p.max_principal_strain, min_principal_strain: p.min_principal_strain, max_von_mises: p.max_von_mises };
                all.take(&LinkExtremes::from_row(v));
                (p.max_principal_strain, p.min_principal_strain, p.max_von_mises) = (all.max_principal_strain, all.min_principal_strain, all.max_von_mises);
                p.yield_exceeded = p.yield_strain.map(|y| all.strain_magnitude() >= y);
            }
        }
        for (i, &(si, fi)) in self.tendon_cols.iter().enumerate() {
            let (Some(&e), Some(&force)) = (row.get(si), row.get(fi)) else { continue };
            let p = &mut self.tendon_peaks[i];
            if e > p.strain.value {
                p.strain = Peak { value: e, time: t, x: None };
            }
            p.force = p.force.max(force);
        }
        let energy = |c: usize| row.get(c).copied().unwrap_or(0.0);
        let [b, tn, f] = self.energy_cols;
        self.energy.observe(t, energy(b), energy(tn), energy(f));
    }

    /// Take in the profile record of link `f` at time `t`.
    pub fn push_profile(&mut self, t: f64, f: usize, strain: &[f64]) {
        self.profiles.push((t, f, strain.to_vec()));
    }

    /// Column by name.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.layout.header[1..].iter().position(|h| h == name).map(|i| self.columns[i].as_slice())
    }
}
