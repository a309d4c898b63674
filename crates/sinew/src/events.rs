//! Contact events (start, end, peak force, where) from the output samples,
//! written to `contacts.csv` and `summary.json`.
//!
//! Events are resolved at the output interval: a contact shorter than one
//! output interval can be missed, and start/end times are the first/last
//! sample with the pair in contact. See `docs/outputs.md`.

use std::path::Path;

use anyhow::Context;
use serde::{Deserialize, Serialize};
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
    /// Peak normal force [N].
    pub peak_normal_force: f64,
    /// When the peak occurred [s].
    pub peak_time: f64,
    /// Contact point at the peak, world frame [m].
    pub peak_point: [f64; 3],
    /// Largest penetration depth [m].
    pub max_depth: f64,
    /// Normal impulse ∫ F_n dt over the samples (trapezoid) [N s].
    pub impulse: f64,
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
    pub fn observe(&mut self, t: f64, contacts: &[ContactRecord]) {
        let no = self.objects.len();
        let mut seen = vec![false; self.open.len()];
        for c in contacts {
            let k = c.shape * no + c.object;
            seen[k] = true;
            let slot = &mut self.open[k];
            match slot {
                None => {
                    *slot = Some((
                        ContactEvent {
                            shape: self.shapes[c.shape].clone(),
                            object: self.objects[c.object].clone(),
                            start: t,
                            end: t,
                            ongoing: true,
                            peak_normal_force: c.normal_force,
                            peak_time: t,
                            peak_point: [c.point.x, c.point.y, c.point.z],
                            max_depth: c.depth,
                            impulse: 0.0,
                        },
                        t,
                        c.normal_force,
                    ))
                }
                Some((e, lt, lf)) => {
                    e.impulse += 0.5 * (*lf + c.normal_force) * (t - *lt);
                    e.end = t;
                    if c.normal_force > e.peak_normal_force {
                        e.peak_normal_force = c.normal_force;
                        e.peak_time = t;
                        e.peak_point = [c.point.x, c.point.y, c.point.z];
                    }
                    e.max_depth = e.max_depth.max(c.depth);
                    *lt = t;
                    *lf = c.normal_force;
                }
            }
        }
        for (k, s) in seen.iter().enumerate() {
            if !s && let Some((mut e, _, _)) = self.open[k].take() {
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
