//! Internal loads of a bone's cross-sections by force summation, after an
//! evaluation ([`Dynamics::section_loads`]).
//!
//! The resultant at a section is that of everything acting on the part of
//! the bone beyond it (d'Alembert: the distal part's `Σ m (a − g)` and its
//! rates of angular momentum, less the external forces on it). It is exact
//! wherever the loads are, whatever the element count: a concentrated force
//! or moment makes the shear or bending moment jump exactly at its point,
//! where a strain from the curvature `−c w''` of cubic Hermite elements can
//! only jump at a node. Only the distributed inertia of the beam depends on
//! the discretization, through the accelerations of its material points.

use nalgebra::Vector3;
use sinew_beam::{Extremes, Loads, Section};

use crate::kinematics::{self, SectionRotation, StationConsts, col};
use crate::Dynamics;

/// The six internal loads of a cross-section at station `x` of a flexible
/// link: what the distal part (stations beyond `x`, and every body, muscle
/// attachment and contact anchored at a station `≥ x`) exerts on the proximal part, about the section's axis point (the
/// deformed neutral axis at `x`), in the section's own axes
/// `[e_a, e_b, e_n]` (axis, bending direction, `e_a × e_b`, each rotated
/// with the section by the slopes and the twist).
///
/// Sign conventions: `force[0]` is the axial force, positive in tension;
/// `force[1]`, `force[2]` the shear forces along `e_b`, `e_n`; `moment[0]`
/// the torque about `e_a`; `moment[1]`, `moment[2]` the bending moments about
/// `e_b`, `e_n`. A surface point `y e_b + z e_n` of a section with axial
/// stiffness `EA` and bending stiffnesses `E I_b` (bending toward `e_b`),
/// `E I_n` has the axial strain (Euler–Bernoulli, principal axes)
/// `ε = N / EA − M_n y / (E I_b) + M_b z / (E I_n)` ([`SectionLoads::axial_strain`]);
/// at `y = c` this is `−c w''` of the same bending plane in statics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionLoads {
    /// Station along the undeformed axis [m].
    pub x: f64,
    /// `[N, V_b, V_n]` [N], section axes.
    pub force: Vector3<f64>,
    /// `[T, M_b, M_n]` [N m], section axes, about the section's axis point.
    pub moment: Vector3<f64>,
}

impl SectionLoads {
    /// The loads as `sinew_beam` takes them.
    pub fn loads(&self) -> Loads {
        Loads { force: self.force.into(), moment: self.moment.into() }
    }

    /// The extreme principal strains and von Mises stress over the outer
    /// surface of `section` under these loads ([`Section::extremes`]).
    pub fn surface(&self, section: &Section) -> Extremes {
        section.extremes(&self.loads())
    }

    /// Axial (fibre) strain at the section point `y e_b + z e_n` [m] for an
    /// axial stiffness `ea` [N] (`None`: inextensible, no axial term) and
    /// bending stiffnesses `ei_b`, `ei_n` [N m²]:
    /// `ε = N/EA − M_n y/(E I_b) + M_b z/(E I_n)`.
    pub fn axial_strain(&self, ea: Option<f64>, ei_b: f64, ei_n: f64, y: f64, z: f64) -> f64 {
        let axial = ea.map_or(0.0, |ea| self.force[0] / ea);
        axial - self.moment[2] * y / ei_b + self.moment[1] * z / ei_n
    }
}

/// The station-dependent constants of [`Dynamics::section_loads`] for one
/// link and one list of stations ([`Dynamics::section_plan`]).
#[derive(Debug, Clone)]
pub struct SectionPlan {
    link: usize,
    n: usize,
    /// From the tip down: each station and the quadrature points of the beam
    /// between it and the previous (more distal) one.
    steps: Vec<PlanStep>,
}

#[derive(Debug, Clone)]
struct PlanStep {
    index: usize,
    station: StationConsts,
    points: Vec<(StationConsts, f64)>,
}

impl Dynamics<'_> {
    /// Internal loads at `stations` [m] of flexible link `link` by force
    /// summation, after [`Dynamics::derivatives`] at the same `y` (it reads
    /// that evaluation's frames, accelerations, muscle forces and contacts).
    ///
    /// The distal part's load on the proximal part, negated from the load
    /// `(F, M)` the proximal part exerts on the distal part:
    /// `F = ∫_x^L μ (a − g) ds + Σ_j F_j − Σ_k F_k`,
    /// `M = ∫_x^L [(r − p) × μ (a − g) + i_p (e eᵀ α + ω × e eᵀ ω)] ds
    ///      + Σ_j [(p_j − p) × F_j + M_j] − Σ_k (r_k − p) × F_k`,
    /// with `p` the section's axis point, `μ` the mass per length and `i_p`
    /// the rotary inertia per length of the beam (4-point Gauss on each piece
    /// of an element beyond `x`), `(F_j, M_j)` the reaction of every joint
    /// attached at a station `≥ x` ([`Dynamics::joint_reactions`]: its whole subtree,
    /// tip body included), and `F_k` the muscle-path and contact forces
    /// applied to the link at anchors at stations `≥ x`. Put stations on
    /// both sides of a load's point to see its jump.
    pub fn section_loads(&self, y: &[f64], link: usize, stations: &[f64]) -> Vec<SectionLoads> {
        self.section_loads_planned(y, &self.section_plan(link, stations))
    }

    /// The station-dependent constants of [`Dynamics::section_loads`] at
    /// `stations` of link `link`, to evaluate many states at the same stations
    /// ([`Dynamics::section_loads_planned`]).
    pub fn section_plan(&self, link: usize, stations: &[f64]) -> SectionPlan {
        let m = self.model;
        let beam = &m.flexible[link].beam;
        let mut order: Vec<usize> = (0..stations.len()).collect();
        order.sort_by(|&i, &j| stations[j].total_cmp(&stations[i]));
        let mut upper = beam.length();
        let steps = order
            .into_iter()
            .map(|i| {
                let x = stations[i].clamp(0.0, beam.length());
                // A piece shorter than 1e-5 of an element (between the two
                // stations around a load point) takes the midpoint rule: its
                // error, ~ℓ³ f''/24, is ~1e-15 of an element's integral.
                let pieces = if upper - x < 1e-5 * beam.element_length() { vec![(0.5 * (x + upper), (upper - x).max(0.0))] } else { beam.quadrature_between(x, upper) };
                let points = pieces.into_iter().filter(|p| p.1 > 0.0).map(|(xs, w)| (StationConsts::new(m, link, xs), w)).collect();
                upper = upper.min(x);
                PlanStep { index: i, station: StationConsts::new(m, link, x), points }
            })
            .collect();
        SectionPlan { link, n: stations.len(), steps }
    }

    /// [`Dynamics::section_loads`] at the stations of `plan` (same order).
    pub fn section_loads_planned(&self, y: &[f64], plan: &SectionPlan) -> Vec<SectionLoads> {
        let link = plan.link;
        let reactions = self.joint_reactions(y);
        let body_acc = self.body_acceleration(link);
        let mut points = self.point_loads(link, &reactions);
        // Stations from the tip down: each adds the beam between it and the
        // previous one, and the point loads at or beyond it, to running sums
        // `S_f = Σ F`, `S_m = Σ (r × F + M)`; about `p`, `M = S_m − p × S_f`.
        points.sort_by(|a, b| b.0.total_cmp(&a.0));
        let (mut sf, mut sm) = (Vector3::zeros(), Vector3::zeros());
        let mut next_point = 0;
        let mut out = vec![SectionLoads { x: 0.0, force: Vector3::zeros(), moment: Vector3::zeros() }; plan.n];
        for step in &plan.steps {
            for (sc, w) in &step.points {
                let (r, fm, spin) = self.beam_point_load_with(link, sc, *w, y, &body_acc);
                sf += fm;
                sm += r.cross(&fm) + spin;
            }
            let x = step.station.x;
            while next_point < points.len() && points[next_point].0 >= x {
                let (_, r, fp, mp) = points[next_point];
                sf += fp;
                sm += r.cross(&fp) + mp;
                next_point += 1;
            }
            out[step.index] = self.section_resultant(y, link, &step.station, sf, sm);
        }
        out
    }

    /// Stations along flexible link `link` where a load is applied: every
    /// anchor in it (muscle path points, contact shapes) and every joint it
    /// carries, at their stations along the axis, sorted, each once [m].
    pub fn load_points(&self, link: usize) -> Vec<f64> {
        let m = self.model;
        let body = m.flexible[link].body;
        let axis = m.flexible[link].axis;
        let anchors = self.anchors.iter().filter(|a| a.body == body).filter_map(|a| a.station.as_ref().map(|s| s.x));
        let joints = m.joints.iter().filter(|j| j.parent == body).map(|j| j.origin.translation.vector.dot(&axis));
        let mut x: Vec<f64> = anchors.chain(joints).collect();
        x.sort_by(f64::total_cmp);
        x.dedup();
        x
    }

    /// `base` stations of link `link` plus, around every interior load point
    /// `x_k` ([`Dynamics::load_points`]), the stations `x_k ± 10⁻⁶ L` (clamped
    /// to `[0, L]`), so that the jumps of the loads at their points show;
    /// sorted, each once [m].
    pub fn stress_stations(&self, link: usize, base: &[f64]) -> Vec<f64> {
        let l = self.model.flexible[link].beam.length();
        let d = 1e-6 * l;
        let mut x = base.to_vec();
        for p in self.load_points(link).into_iter().filter(|&p| p > 0.0 && p < l) {
            x.extend([(p - d).max(0.0), (p + d).min(l)]);
        }
        x.sort_by(f64::total_cmp);
        x.dedup();
        x
    }

    /// The loads applied to flexible link `link` at points, as `(station, world point,
    /// force, moment)`: the reaction of every joint it carries ([`Dynamics::joint_reactions`]),
    /// and, negated (what the link exerts), the muscle-path and contact forces at its anchors.
    fn point_loads(&self, link: usize, reactions: &[(Vector3<f64>, Vector3<f64>)]) -> Vec<(f64, Vector3<f64>, Vector3<f64>, Vector3<f64>)> {
        let m = self.model;
        let fl = &m.flexible[link];
        let body = fl.body;
        let mut out = Vec::new();
        for (j, joint) in m.joints.iter().enumerate() {
            if joint.parent == body {
                let (fj, mj) = reactions[j];
                out.push((joint.origin.translation.vector.dot(&fl.axis), self.ws.frames[joint.child].pos, fj, mj));
            }
        }
        let station = |a: usize| (self.anchors[a].body == body).then(|| self.anchors[a].station.as_ref().map(|s| s.x)).flatten();
        for i in 0..m.muscles.len() {
            if self.muscle_anchors[i].is_empty() {
                continue;
            }
            self.path_loads(i, self.ws.muscles[i].tendon_force, |a, p, fa, mo| {
                if let Some(x) = station(a) {
                    out.push((x, p, -fa, -mo));
                }
            });
        }
        if let Some(set) = &self.contact {
            for c in &self.ws.contacts {
                if let Some(x) = station(set.anchor[c.shape]) {
                    out.push((x, c.point, -c.force, Vector3::zeros()));
                }
            }
        }
        out
    }

    /// The section loads at station `sc` of link `f` from the proximal part's load on the
    /// distal part, `F = S_f`, `M = S_m − p × S_f` (`p` the section's axis point), negated
    /// and in the section's axes.
    fn section_resultant(&self, y: &[f64], f: usize, sc: &StationConsts, sf: Vector3<f64>, sm: Vector3<f64>) -> SectionLoads {
        let m = self.model;
        let link = &m.flexible[f];
        let (q, u, _) = self.split(y);
        let fr = &self.ws.frames[link.body];
        let mut parts = Vec::new();
        let sp = kinematics::section_point(m, sc, q, u, &self.ws.shortening, &mut parts);
        let p = fr.pos + fr.rot * sp.pos;
        let mut rot = SectionRotation { rot: fr.rot, omega: fr.omega, alpha_rem: fr.alpha_rem };
        kinematics::section_rotation(m, sc, q, u, &mut rot, &mut parts, true);
        let (force, moment) = (sf, sm - p.cross(&sf));
        let axes = [rot.rot * link.axis.into_inner(), rot.rot * link.bending.into_inner(), rot.rot * link.normal()];
        SectionLoads { x: sc.x, force: -Vector3::from_fn(|i, _| force.dot(&axes[i])), moment: -Vector3::from_fn(|i, _| moment.dot(&axes[i])) }
    }

    /// The carrier body's `(v̇, ω̇)` parts `Σ_c V_c u̇_c`, `Σ_c Ω_c u̇_c` of link `f` (after an evaluation).
    fn body_acceleration(&self, f: usize) -> (Vector3<f64>, Vector3<f64>) {
        let fr = &self.ws.frames[self.model.flexible[f].body];
        let udot = &self.ws.udot;
        let times = |mat: &nalgebra::Matrix3xX<f64>| -> Vector3<f64> { (0..mat.ncols()).fold(Vector3::zeros(), |acc, c| acc + col(mat, c) * udot[c]) };
        (times(&fr.vel_partial), times(&fr.omega_partial))
    }

    /// The d'Alembert load of the beam material of link `f` at station `sc`
    /// with quadrature weight `w` [m]: its world position, `μ w (a − g)` and
    /// the rate of angular momentum of its rotary inertia
    /// `i_p w (e eᵀ α + ω × e eᵀ ω)` (`e` the deformed axis), after an
    /// evaluation at `y`.
    pub(crate) fn beam_point_load(&self, f: usize, sc: &StationConsts, w: f64, y: &[f64]) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
        self.beam_point_load_with(f, sc, w, y, &self.body_acceleration(f))
    }

    /// [`Dynamics::beam_point_load`] given the carrier's [`Dynamics::body_acceleration`].
    fn beam_point_load_with(&self, f: usize, sc: &StationConsts, w: f64, y: &[f64], body_acc: &(Vector3<f64>, Vector3<f64>)) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
        let m = self.model;
        let link = &m.flexible[f];
        let (q, u, _) = self.split(y);
        let udot = &self.ws.udot;
        let fr = &self.ws.frames[link.body];
        let (v_udot, w_udot) = *body_acc;
        let mut parts = Vec::new();
        let sp = kinematics::section_point(m, sc, q, u, &self.ws.shortening, &mut parts);
        let rr = fr.rot * sp.pos;
        let rel: Vector3<f64> = parts.iter().fold(Vector3::zeros(), |acc, (gi, v)| acc + fr.rot * v * udot[*gi]);
        let acc = v_udot + w_udot.cross(&rr) + fr.point_remainder(&rr, &(fr.rot * sp.vel)) + fr.rot * sp.acc + rel;
        let load = link.mass_per_length_at(sc.x) * w * (acc - m.gravity);
        let mut spin = Vector3::zeros();
        if link.rotary_inertia_per_length > 0.0 {
            // The section's α = the carrier's Σ Ω_c u̇_c + Σ over the flex
            // coordinates of its own partials times u̇ + the remainder.
            let mut rot = SectionRotation { rot: fr.rot, omega: fr.omega, alpha_rem: fr.alpha_rem };
            kinematics::section_rotation(m, sc, q, u, &mut rot, &mut parts, true);
            let e = rot.rot * link.axis.into_inner();
            let inertia = link.rotary_inertia_per_length * w * e * e.transpose();
            let alpha_s = parts.iter().fold(w_udot + rot.alpha_rem, |acc, (g, wg)| acc + wg * udot[*g]);
            spin = inertia * alpha_s + rot.omega.cross(&(inertia * rot.omega));
        }
        (fr.pos + rr, load, spin)
    }
}
