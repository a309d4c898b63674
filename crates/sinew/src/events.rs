//! Contact events (start, end, peak force, where) from the output samples,
//! written to `contacts.csv` and `summary.json`.
//!
//! Events are resolved at the output interval: a contact shorter than one
//! output interval can be missed, and start/end times are the first/last
//! sample with the pair in contact. See `docs/outputs.md`.

use std::path::Path;

use anyhow::Context;
use serde::{Deserialize, Serialize};
use nalgebra::Vector3;
use sinew_dynamics::contact::ContactRecord;
use sinew_model::Model;

/// One contact episode between a link's collision shape and an environment object.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ContactEvent {
    /// Collision shape `<link>.<k>` (k-th `<collision>` of the link).
    pub shape: String,
    /// Environment object name.
    pub object: String,
    /// First sample in contact [s].
    pub start: f64,
    /// Last sample in contact [s] (the run's end if still in contact).
    pub end: f64,
    /// Whether the contact was still active at the end of the run.
    pub ongoing: bool,
    /// Peak normal force [N], summed over the pair's contact points at a sample.
    pub peak_normal_force: f64,
    /// When the peak occurred [s].
    pub peak_time: f64,
    /// Contact point at the peak, world frame [m]: the normal-force-weighted
    /// centroid of the pair's contact points at that sample.
    pub peak_point: [f64; 3],
    /// Largest penetration depth [m] (deepest point of the pair).
    pub max_depth: f64,
    /// Normal impulse ∫ F_n dt of the summed normal force over the samples (trapezoid) [N s].
    pub impulse: f64,
}

/// One sample of one (shape, object) pair, summed over its contact points.
#[derive(Debug, Clone, Copy)]
struct PairSample {
    force: f64,
    moment: Vector3<f64>,
    sum: Vector3<f64>,
    count: usize,
    depth: f64,
}

/// Tracks open contact episodes sample by sample.
pub struct ContactEvents {
    shapes: Vec<String>,
    objects: Vec<String>,
    open: Vec<Option<(ContactEvent, f64, f64)>>, // (event, last t, last F_n) per (shape, object)
    done: Vec<ContactEvent>,
    last_t: f64,
}

impl ContactEvents {
    /// No episodes yet.
    pub fn new(shapes: Vec<String>, objects: Vec<String>, _model: &Model) -> Self {
        let n = shapes.len() * objects.len();
        ContactEvents { shapes, objects, open: vec![None; n], done: Vec::new(), last_t: 0.0 }
    }

    /// The contacts active at sample time `t`.
    ///
    /// A pair can have several contact points (its material points in
    /// penetration, see `docs/contact.md`); they are aggregated per (shape, object) pair first:
    /// normal force = the **sum** over the pair's points, point = the
    /// normal-force-weighted centroid of the points (their plain mean if every
    /// force is zero), depth = the deepest point's. The episode's peak,
    /// impulse and max depth are of these per-pair values.
    pub fn observe(&mut self, t: f64, contacts: &[ContactRecord]) {
        let no = self.objects.len();
        // Per pair: (Σ F_n, Σ F_n p, Σ p, count, max depth).
        let mut agg: Vec<Option<PairSample>> = vec![None; self.open.len()];
        for c in contacts {
            let k = c.shape * no + c.object;
            let Some(slot) = agg.get_mut(k) else { continue };
            let a = slot.get_or_insert(PairSample { force: 0.0, moment: Vector3::zeros(), sum: Vector3::zeros(), count: 0, depth: f64::NEG_INFINITY });
            a.force += c.normal_force;
            a.moment += c.normal_force * c.point;
            a.sum += c.point;
            a.count += 1;
            a.depth = a.depth.max(c.depth);
        }
        for (k, a) in agg.iter().enumerate() {
            let Some(a) = a else { continue };
            let point = if a.force > 0.0 { a.moment / a.force } else { a.sum / a.count as f64 };
            let (shape, object) = (k / no, k % no);
            let slot = &mut self.open[k];
            match slot {
                None => {
                    *slot = Some((
                        ContactEvent {
                            shape: self.shapes[shape].clone(),
                            object: self.objects[object].clone(),
                            start: t,
                            end: t,
                            ongoing: true,
                            peak_normal_force: a.force,
                            peak_time: t,
                            peak_point: [point.x, point.y, point.z],
                            max_depth: a.depth,
                            impulse: 0.0,
                        },
                        t,
                        a.force,
                    ))
                }
                Some((e, lt, lf)) => {
                    e.impulse += 0.5 * (*lf + a.force) * (t - *lt);
                    e.end = t;
                    if a.force > e.peak_normal_force {
                        e.peak_normal_force = a.force;
                        e.peak_time = t;
                        e.peak_point = [point.x, point.y, point.z];
                    }
                    e.max_depth = e.max_depth.max(a.depth);
                    *lt = t;
                    *lf = a.force;
                }
            }
        }
        for (k, s) in agg.iter().enumerate() {
            if s.is_none() && let Some((mut e, _, _)) = self.open[k].take() {
                e.ongoing = false;
                self.done.push(e);
            }
        }
        self.last_t = t;
    }

    /// All episodes, in order of their start (then shape name).
    pub fn finish(mut self) -> Vec<ContactEvent> {
        let mut out = std::mem::take(&mut self.done);
        for (e, _, _) in self.open.into_iter().flatten() {
            out.push(e);
        }
        out.sort_by(|a, b| a.start.total_cmp(&b.start).then(a.shape.cmp(&b.shape)));
        out
    }
}

/// Write `contacts.csv`: one row per episode.
pub fn write_csv(path: &Path, events: &[ContactEvent]) -> anyhow::Result<()> {
    let mut w = csv::Writer::from_path(path).with_context(|| format!("writing {}", path.display()))?;
    w.write_record([
        "shape", "object", "start", "end", "ongoing", "peak_normal_force", "peak_time", "peak_x", "peak_y", "peak_z", "max_depth", "impulse",
    ])?;
    for e in events {
        w.write_record([
            e.shape.clone(),
            e.object.clone(),
            e.start.to_string(),
            e.end.to_string(),
            e.ongoing.to_string(),
            e.peak_normal_force.to_string(),
            e.peak_time.to_string(),
            e.peak_point[0].to_string(),
            e.peak_point[1].to_string(),
            e.peak_point[2].to_string(),
            e.max_depth.to_string(),
            e.impulse.to_string(),
        ])?;
    }
    w.flush()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model() -> Model {
        let urdf = r#"<?xml version="1.0"?>
<robot name="r"><link name="ground"/><link name="b"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
<joint name="z" type="prismatic"><parent link="ground"/><child link="b"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"#;
        sinew_model::load_from_strs("name: r\nurdf: r.urdf\n", Path::new("r.yaml"), urdf, Path::new("r.urdf")).expect("model")
    }

    fn rec(shape: usize, object: usize, x: f64, depth: f64, f: f64) -> ContactRecord {
        ContactRecord { shape, object, point: Vector3::new(x, 0.0, -depth), normal: Vector3::z(), depth, weight: 1.0, normal_force: f, force: Vector3::new(0.0, 0.0, f) }
    }

    /// Several points of one pair make one episode: summed force (peak and
    /// trapezoid impulse), force-weighted centroid, deepest depth; another
    /// object is its own episode.
    #[test]
    fn manifold_points_aggregate_per_pair() {
        let m = model();
        let mut ev = ContactEvents::new(vec!["b.0".into()], vec!["floor".into(), "wall".into()], &m);
        ev.observe(0.0, &[rec(0, 0, -1.0, 0.001, 1.0), rec(0, 0, 1.0, 0.003, 3.0), rec(0, 1, 5.0, 0.002, 2.0)]);
        ev.observe(0.1, &[rec(0, 0, -1.0, 0.002, 2.0), rec(0, 0, 1.0, 0.002, 2.0)]);
        ev.observe(0.2, &[]);
        let out = ev.finish();
        assert_eq!(out.len(), 2, "{out:?}");
        let floor = out.iter().find(|e| e.object == "floor").expect("floor episode");
        assert_eq!((floor.start, floor.end, floor.ongoing), (0.0, 0.1, false));
        assert_eq!(floor.peak_normal_force, 4.0);
        assert_eq!(floor.peak_time, 0.0);
        // Centroid weighted 1 : 3 of x = −1 and x = 1: 0.5; z weighted: −(0.001 + 3 × 0.003)/4.
        assert!((floor.peak_point[0] - 0.5).abs() < 1e-15 && (floor.peak_point[2] + 0.0025).abs() < 1e-15, "{:?}", floor.peak_point);
        assert_eq!(floor.max_depth, 0.003);
        assert!((floor.impulse - 0.5 * (4.0 + 4.0) * 0.1).abs() < 1e-15, "impulse {}", floor.impulse);
        let wall = out.iter().find(|e| e.object == "wall").expect("wall episode");
        assert_eq!((wall.start, wall.end, wall.peak_normal_force, wall.impulse), (0.0, 0.0, 2.0, 0.0));
    }
}
