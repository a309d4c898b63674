//! The PNG figures of a run (after the paper's Figures 3–7), each captioned with
//! what it shows and its sign conventions (`docs/outputs.md`, "Figures"):
//! `joint_angles.png` (Figs. 3, 5; one panel per unit), `tip_deflection.png`
//! (Figs. 4, 6), `strain_profiles[_<link>].png` (Fig. 7, with the peak and the
//! impacts), `activation.png`, `tendon_force.png`, `energy.png` and, with an
//! environment, `contact_forces.png`.

use std::path::{Path, PathBuf};

use crate::plots::{self, Figure, Marker, Panel, Series, YScale};
use crate::sample::RunData;
use crate::stress;

/// x-axis label of the time plots.
const TIME: &str = "time t [s]";

/// Write every figure of `rec` into `out`; returns the files written.
pub fn write_figures(out: &Path, rec: &RunData) -> anyhow::Result<Vec<PathBuf>> {
    let mut files = Vec::new();
    let mut write = |name: String, fig: Figure<'_>| -> anyhow::Result<()> {
        let p = out.join(name);
        plots::draw_figure(&p, &fig)?;
        files.push(p);
        Ok(())
    };
    if let Some(f) = joint_angles(rec) {
        write("joint_angles.png".into(), f)?;
    }
    let tips: Vec<(String, Vec<f64>)> = rec.layout.links.iter().filter_map(|l| scaled(rec, &format!("{}.tip_deflection", l.name), 1e3).map(|c| (l.name.clone(), c))).collect();
    if !rec.layout.links.is_empty() {
        write("tip_deflection.png".into(), tip_deflection(rec, &tips))?;
        let impacts = impacts(rec);
        for f in 0..rec.layout.links.len() {
            let Some(p) = ProfileSet::of(rec, f, &impacts) else { continue };
            let name = &rec.layout.links[f].name;
            let file = if rec.layout.links.len() == 1 { "strain_profiles.png".to_string() } else { format!("strain_profiles_{name}.png") };
            write(file, p.figure(rec, f))?;
        }
    }
    if !rec.layout.muscles.is_empty() {
        let act = muscle_columns(rec, "activation");
        let mut caption = vec!["a: the activation the muscle force uses, in its range [a_min, 1] (a_min = 0 for sinew's own muscles, eq. 1.1).".to_string()];
        let still: Vec<String> = act.iter().filter(|(_, c)| min_max(c).is_some_and(|(lo, hi)| hi - lo <= 1e-9)).map(|(n, c)| format!("{n} = {}", short(c[0]))).collect();
        if !still.is_empty() {
            caption.push(format!("Constant over the run: {}.", still.join(", ")));
        }
        write("activation.png".into(), time_figure(
            "Muscle activation a(t) (eq. 1.1)",
            "activation a [-]",
            &rec.t,
            &act,
            // [0, 1] with 2 % margins, so lines at 0 or 1 are not hidden by the frame.
            YScale::Fixed(-0.02, 1.02),
            caption,
        ))?;
        let force = muscle_columns(rec, "tendon_force");
        write("tendon_force.png".into(), time_figure(
            "Tendon force F_t (eq. 1.2)",
            "tendon force F_t [N]",
            &rec.t,
            &force,
            // 0.01 N: far below any muscle force of interest, far above round-off.
            YScale::Auto { resolution: 1e-2 },
            vec!["F_t ≥ 0: the force each musculotendon unit applies to the bones (0 when the tendon is slack).".into()],
        ))?;
    }
    let energy: Vec<(String, Vec<f64>)> =
        ["bone_strain", "tendon", "fiber"].iter().filter_map(|e| scaled(rec, &format!("energy.{e}"), 1.0).map(|c| (e.to_string(), c))).collect();
    if !energy.is_empty() {
        write("energy.png".into(), time_figure(
            "Elastic strain energy: skeleton vs musculotendon",
            "energy [J]",
            &rec.t,
            &energy,
            // 1e-6 J: a micro-joule, below the bone strain energy of any loaded bone here.
            YScale::Auto { resolution: 1e-6 },
            vec!["bone_strain: ½ q_fᵀ K q_f of the flexible bones; tendon: ∫ F_t dl_t; fiber: the passive fiber elastic energy (sums over the muscles).".into()],
        ))?;
    }
    if let Some(f) = contact_forces(rec) {
        write("contact_forces.png".into(), f)?;
    }
    Ok(files)
}

/// Column `name` times `k`, if present.
fn scaled(rec: &RunData, name: &str, k: f64) -> Option<Vec<f64>> {
    rec.column(name).map(|c| c.iter().map(|v| v * k).collect())
}

/// Column `<muscle>.<field>` of every muscle.
fn muscle_columns(rec: &RunData, field: &str) -> Vec<(String, Vec<f64>)> {
    rec.layout.muscles.iter().filter_map(|m| scaled(rec, &format!("{m}.{field}"), 1.0).map(|c| (m.clone(), c))).collect()
}

/// One-panel figure of named columns against the times `t`.
fn time_figure<'a>(title: &str, y_label: &str, t: &'a [f64], cols: &'a [(String, Vec<f64>)], scale: YScale, caption: Vec<String>) -> Figure<'a> {
    let series = cols.iter().map(|(n, y)| Series { name: n.clone(), x: t, y, bold: false }).collect();
    Figure { title: title.into(), x_label: TIME.into(), panels: vec![Panel { y_label: y_label.into(), series, scale, markers: Vec::new() }], caption }
}

/// Smallest variation of a joint coordinate worth an axis span: 1 mrad (0.06°), 0.1 mm.
fn joint_resolution(unit: &str) -> f64 {
    if unit == "m" { 1e-4 } else { 1e-3 }
}

/// Joint coordinates, one panel per unit (rad, m); coordinates constant over the run
/// (held by a drive or at rest, within 1e-9 of their unit) are named in the caption
/// instead of drawn over the others, unless every one is constant.
fn joint_angles(rec: &RunData) -> Option<Figure<'_>> {
    let layout = &rec.layout;
    let mut by_unit: Vec<(String, Vec<Series<'_>>)> = Vec::new();
    let mut constant: Vec<String> = Vec::new();
    let all: Vec<(&String, &[f64], String)> = layout
        .joints
        .iter()
        .filter_map(|j| {
            let name = format!("{j}.q");
            let unit = layout.column(&name).and_then(|c| layout.units.get(c)).cloned().unwrap_or_else(|| "rad".into());
            rec.column(&name).map(|c| (j, c, unit))
        })
        .collect();
    if all.is_empty() {
        return None;
    }
    let is_constant = |c: &[f64]| min_max(c).is_some_and(|(lo, hi)| hi - lo <= 1e-9);
    let every_constant = all.iter().all(|(_, c, _)| is_constant(c));
    for (j, c, unit) in &all {
        let driven = rec.column(&format!("{j}.drive_force")).is_some();
        if is_constant(c) && !every_constant {
            constant.push(format!("{j} = {} {unit}{}", short(c[0]), if driven { " (driven)" } else { "" }));
            continue;
        }
        let s = Series { name: if driven { format!("{j} (driven)") } else { (*j).clone() }, x: &rec.t, y: c, bold: false };
        match by_unit.iter_mut().find(|(u, _)| u == unit) {
            Some((_, v)) => v.push(s),
            None => by_unit.push((unit.clone(), vec![s])),
        }
    }
    // Radians first: the rotations are what a reader looks for.
    by_unit.sort_by_key(|(u, _)| u != "rad");
    let panels = by_unit
        .into_iter()
        .map(|(unit, series)| {
            let what = if unit == "m" { "joint translation q" } else { "joint angle q" };
            Panel { y_label: format!("{what} [{unit}]"), scale: YScale::Auto { resolution: joint_resolution(&unit) }, series, markers: Vec::new() }
        })
        .collect();
    let any_driven = layout.joints.iter().any(|j| rec.column(&format!("{j}.drive_force")).is_some());
    let mut caption = vec![format!(
        "Positive q as each joint's URDF axis (right-hand rule){}.",
        if any_driven { "; a driven joint follows its prescribed q(t) (scenario drives)" } else { "" }
    )];
    if !constant.is_empty() {
        caption.push(format!("Constant over the run (not drawn): {}.", constant.join(", ")));
    }
    Some(Figure { title: "Joint coordinates".into(), x_label: TIME.into(), panels, caption })
}

fn tip_deflection<'a>(rec: &'a RunData, tips: &'a [(String, Vec<f64>)]) -> Figure<'a> {
    let series = tips.iter().map(|(n, y)| Series { name: n.clone(), x: &rec.t, y, bold: false }).collect();
    Figure {
        title: "Tip deflection w(L, t)".into(),
        x_label: TIME.into(),
        // 1 µm: below any bending of interest, above round-off of a straight bone.
        panels: vec![Panel { y_label: "tip deflection w(L) [mm]".into(), series, scale: YScale::Auto { resolution: 1e-3 }, markers: Vec::new() }],
        caption: vec![
            "w(L): the tip node's deflection along the link's bending direction b2 (model file), positive toward +b2,".into(),
            "from the undeformed axis in the link's rigidly rotating frame (first bending plane; the rigid rotation is in q).".into(),
        ],
    }
}

/// A printed number: 4 significant digits, `0` below 1e-12 in magnitude (round-off).
fn short(v: f64) -> String {
    if v.abs() < 1e-12 {
        "0".into()
    } else if v.abs() >= 1e-3 && v.abs() < 1e5 {
        let d = (3 - v.abs().log10().floor() as i32).clamp(0, 6) as usize;
        let s = format!("{v:.d$}");
        if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s }
    } else {
        format!("{v:.3e}")
    }
}

fn min_max(c: &[f64]) -> Option<(f64, f64)> {
    c.iter().filter(|v| v.is_finite()).fold(None, |acc, &v| match acc {
        None => Some((v, v)),
        Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
    })
}

/// A moment of the run worth a strain profile: a contact's force peak or a joint-stop
/// impact (a peak of the stop energy).
#[derive(Debug, Clone, PartialEq)]
pub struct Impact {
    /// When \[s\].
    pub t: f64,
    /// What, e.g. `"hand.0 contact"`, `"joint stop"`.
    pub what: String,
}

/// The impacts of a run, in time order, at most [`MAX_IMPACTS`]: every contact episode's
/// force peak (`contact.<shape>.normal_force` > 0 over consecutive rows), then the
/// joint-stop impacts, the local maxima of the stop energy (`energy.joint_limits`, the
/// URDF-limit stops; `energy.passive_joint`, eq. 2.14's exponential stops) reaching 5 %
/// of its largest value and 1 % of the run's largest kinetic energy (a stop that takes
/// up a noticeable part of the motion's energy, not the smooth passive moment).
pub fn impacts(rec: &RunData) -> Vec<Impact> {
    let mut out = Vec::new();
    for (name, c) in contact_columns(rec) {
        for (_, peak) in episodes(c) {
            out.push(Impact { t: rec.t[peak], what: format!("{name} contact") });
        }
    }
    let kinetic = rec.column("energy.kinetic").and_then(min_max).map_or(0.0, |m| m.1);
    let mut stops = Vec::new();
    for col in ["energy.joint_limits", "energy.passive_joint"] {
        let Some(e) = rec.column(col) else { continue };
        let top = min_max(e).map_or(0.0, |m| m.1);
        let floor = (0.05 * top).max(0.01 * kinetic);
        for i in 1..e.len().saturating_sub(1) {
            if e[i] >= e[i - 1] && e[i] > e[i + 1] && e[i] >= floor && e[i] > 0.0 {
                stops.push((e[i], rec.t[i]));
            }
        }
    }
    stops.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.total_cmp(&b.1)));
    for (_, t) in stops {
        // One impact per moment: both stop energies peak together at one stop.
        if out.iter().all(|i: &Impact| (i.t - t).abs() > 0.005) {
            out.push(Impact { t, what: "joint stop".into() });
        }
    }
    out.truncate(MAX_IMPACTS);
    out.sort_by(|a, b| a.t.total_cmp(&b.t));
    out
}

/// Most impacts given a strain profile of their own.
pub const MAX_IMPACTS: usize = 4;

/// The `contact.<shape>.normal_force` columns: (shape, values).
fn contact_columns(rec: &RunData) -> Vec<(&str, &[f64])> {
    rec.layout.header[1..]
        .iter()
        .zip(&rec.columns)
        .filter_map(|(h, c)| h.strip_prefix("contact.").and_then(|s| s.strip_suffix(".normal_force")).map(|s| (s, c.as_slice())))
        .collect()
}

/// Runs of consecutive rows with `c > 0`: (first row, row of the run's largest value).
fn episodes(c: &[f64]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut cur: Option<(usize, usize)> = None;
    for (i, &v) in c.iter().enumerate() {
        if v > 0.0 {
            cur = Some(match cur {
                None => (i, i),
                Some((s, p)) => (s, if v > c[p] { i } else { p }),
            });
        } else if let Some(e) = cur.take() {
            out.push(e);
        }
    }
    out.extend(cur);
    out
}

/// Normal contact force per collision shape, episode peaks marked; `None` without contact columns.
fn contact_forces(rec: &RunData) -> Option<Figure<'_>> {
    let cols = contact_columns(rec);
    if cols.is_empty() {
        return None;
    }
    let (touching, never): (Vec<_>, Vec<_>) = cols.iter().partition(|(_, c)| c.iter().any(|&v| v > 0.0));
    let shown = if touching.is_empty() { &cols } else { &touching };
    let mut markers = Vec::new();
    for (name, c) in shown.iter() {
        for (_, p) in episodes(c) {
            markers.push(Marker { x: rec.t[p], y: c[p], label: format!("{name}: {} N at {} s", short(c[p]), short(rec.t[p])) });
        }
    }
    // Label at most the 4 largest peaks, to keep the labels apart.
    markers.sort_by(|a, b| b.y.total_cmp(&a.y));
    markers.truncate(4);
    let series = shown.iter().map(|(n, c)| Series { name: (*n).to_string(), x: &rec.t, y: c, bold: false }).collect();
    let mut caption = vec![
        "Hunt–Crossley normal force magnitude on each collision shape <link>.<k>, summed over the environment objects it touches;".into(),
        "● the peak of each contact episode, at the output rows (contacts.csv: start, end, peak and impulse per shape and object).".into(),
    ];
    if !never.is_empty() && !touching.is_empty() {
        caption.push(format!("Never in contact (not drawn): {}.", never.iter().map(|(n, _)| *n).collect::<Vec<_>>().join(", ")));
    }
    Some(Figure {
        title: "Contact normal force".into(),
        x_label: TIME.into(),
        // 0.1 N: well below any impact force, above a grazing contact's round-off.
        panels: vec![Panel { y_label: "normal force F_n [N]".into(), series, scale: YScale::Auto { resolution: 0.1 }, markers }],
        caption,
    })
}

/// The strain profiles of one link chosen for its figure.
struct ProfileSet {
    /// (index into the link's profiles, legend label, bold).
    picks: Vec<(usize, String, bool)>,
    /// The link's profiles: (time, record).
    times: Vec<f64>,
    strains: Vec<Vec<f64>>,
    /// Peak |ε|: (profile, station).
    peak: (usize, usize),
    /// The picked profiles in display units ([`strain_scale`]) and the unit.
    shown: Vec<Vec<f64>>,
    factor: f64,
    unit: &'static str,
}

/// Evenly spaced profiles shown besides the peak and the impacts.
const EVEN_PROFILES: usize = 5;

impl ProfileSet {
    /// Profiles of link `f`: [`EVEN_PROFILES`] spread over the run, the one holding the
    /// largest |surface strain| (the peak) and the one nearest each impact.
    fn of(rec: &RunData, f: usize, impacts: &[Impact]) -> Option<Self> {
        let k = stress::PROFILE_FIELDS.len();
        let col = stress::field("surface_strain");
        let own: Vec<&(f64, usize, Vec<f64>)> = rec.profiles.iter().filter(|p| p.1 == f).collect();
        if own.is_empty() {
            return None;
        }
        let times: Vec<f64> = own.iter().map(|p| p.0).collect();
        let strains: Vec<Vec<f64>> = own.iter().map(|p| p.2.chunks_exact(k).map(|r| r[col]).collect()).collect();
        let mut peak = (0, 0);
        for (i, e) in strains.iter().enumerate() {
            for (s, v) in e.iter().enumerate() {
                if v.abs() > strains[peak.0][peak.1].abs() {
                    peak = (i, s);
                }
            }
        }
        let mut labels: Vec<(usize, Vec<String>)> = Vec::new();
        let mut add = |i: usize, why: Option<String>| match labels.iter_mut().find(|l| l.0 == i) {
            Some(l) => l.1.extend(why),
            None => labels.push((i, why.into_iter().collect())),
        };
        for j in 0..EVEN_PROFILES {
            add(j * (own.len() - 1) / (EVEN_PROFILES - 1), None);
        }
        add(peak.0, Some("peak".into()));
        for imp in impacts {
            let near = (0..times.len()).min_by(|&a, &b| (times[a] - imp.t).abs().total_cmp(&(times[b] - imp.t).abs())).unwrap_or(0);
            add(near, Some(format!("{} {} s", imp.what, short(imp.t))));
        }
        labels.sort_by_key(|l| l.0);
        let picks = labels
            .into_iter()
            .map(|(i, why)| {
                let t = format!("t = {:.3} s", times[i]);
                let label = if why.is_empty() { t } else { format!("{t}: {}", why.join(", ")) };
                (i, label, i == peak.0)
            })
            .collect();
        let picks: Vec<(usize, String, bool)> = picks;
        let (factor, unit) = strain_scale(strains[peak.0][peak.1].abs());
        let shown = picks.iter().map(|(i, _, _)| strains[*i].iter().map(|e| e * factor).collect()).collect();
        Some(ProfileSet { picks, times, strains, peak, shown, factor, unit })
    }

    fn figure<'a>(&'a self, rec: &'a RunData, f: usize) -> Figure<'a> {
        let link = &rec.layout.links[f];
        let (i, s) = self.peak;
        let peak = self.strains[i][s];
        let (factor, unit) = (self.factor, self.unit);
        let series = self.picks.iter().zip(&self.shown).map(|((_, label, bold), y)| Series { name: label.clone(), x: &link.stations, y, bold: *bold }).collect();
        let marker = Marker {
            x: link.stations[s],
            y: peak * factor,
            label: format!("peak {} {unit} at x = {} m, t = {} s", short(peak * factor), short(link.stations[s]), short(self.times[i])),
        };
        Figure {
            title: format!("Surface strain along {}, from the internal loads", link.name),
            x_label: "position along the link x [m] (from its root)".into(),
            // A strain resolution of 1 µε (1e-4 %): far below bone's ~1000 µε in daily activity.
            panels: vec![Panel {
                y_label: format!("surface strain ε [{unit}]"),
                series,
                scale: YScale::Auto { resolution: if unit == "%" { 1e-4 } else { 1.0 } },
                markers: vec![marker],
            }],
            caption: vec![
                "ε: axial strain of the +b2 surface fibre (θ = 0; b2 = the link's bending_direction), tension > 0, compression < 0;".into(),
                "in pure bending the opposite (−b2) fibre carries −ε. Bold: the profile holding the largest |ε| (● its peak);".into(),
                "the others evenly spaced in time and at the impacts (nearest profile time). Principal strains: strain_profiles.csv.".into(),
            ],
        }
    }
}

/// Display factor and unit for strains whose largest magnitude is `max_abs`: percent
/// from 0.1 % (1000 µε) up, microstrain (µε = 10⁻⁶) below.
fn strain_scale(max_abs: f64) -> (f64, &'static str) {
    if max_abs >= 1e-3 { (100.0, "%") } else { (1e6, "µε") }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strain_scale_switches_at_a_tenth_of_a_percent() {
        assert_eq!(strain_scale(4e-3).0, 100.0);
        assert_eq!(strain_scale(4e-4).0, 1e6);
    }

    #[test]
    fn episodes_find_each_run_and_its_peak() {
        let c = [0.0, 1.0, 3.0, 2.0, 0.0, 0.0, 5.0, 4.0];
        assert_eq!(episodes(&c), vec![(1, 2), (6, 6)]);
        assert_eq!(episodes(&[0.0; 4]), Vec::<(usize, usize)>::new());
    }

    #[test]
    fn short_numbers() {
        assert_eq!(short(0.0), "0");
        assert_eq!(short(2847.0677), "2847");
        assert_eq!(short(0.005), "0.005");
        assert_eq!(short(0.41), "0.41");
        assert_eq!(short(1.5707963), "1.571");
    }
}
