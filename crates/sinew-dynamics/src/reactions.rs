//! Joint reaction loads after an evaluation ([`Dynamics::joint_reactions`]).

use nalgebra::{Matrix3xX, Vector3};

use crate::kinematics::col;
use crate::Dynamics;

impl Dynamics<'_> {
    /// Joint reaction loads, after [`Dynamics::derivatives`] at the same `y`:
    /// for every joint, the force `F` and the moment `M` about the joint origin
    /// that the parent exerts on the child's subtree, world frame [N, N m],
    /// by d'Alembert over the subtree: `F = Σ m (a − g)`,
    /// `M = Σ (r − p_j) × m (a − g) + Σ (I α + ω × I ω)` over every mass
    /// element (rigid bodies and beam Gauss points) below the joint, with
    /// `a = V u̇ + ã`, `α = Ω u̇ + α̃`, minus the path and contact forces
    /// acting on the subtree. The moment includes the actuation about
    /// the joint axis (polynomial-path muscles and passive moments act as
    /// joint torques here); the constraint moment proper is `M − τ_j a_j`.
    pub fn joint_reactions(&self, y: &[f64]) -> Vec<(Vector3<f64>, Vector3<f64>)> {
        let m = self.model;
        let udot = &self.ws.udot;
        let g = m.gravity;
        let mut out = vec![(Vector3::zeros(), Vector3::zeros()); m.joints.len()];
        // Ancestor joints of every body (each mass element loads all of them).
        let ancestors = |mut b: usize| {
            let mut v = Vec::new();
            while let Some(j) = m.bodies[b].parent_joint {
                v.push(j);
                b = m.joints[j].parent;
            }
            v
        };
        let times = |mat: &Matrix3xX<f64>| -> Vector3<f64> { (0..mat.ncols()).fold(Vector3::zeros(), |acc, c| acc + col(mat, c) * udot[c]) };
        let load = |out: &mut Vec<(Vector3<f64>, Vector3<f64>)>, joints: &[usize], r: Vector3<f64>, f: Vector3<f64>, spin: Vector3<f64>| {
            for &j in joints {
                let p = self.ws.frames[m.joints[j].child].pos;
                out[j].0 += f;
                out[j].1 += (r - p).cross(&f) + spin;
            }
        };
        for (k, body) in m.bodies.iter().enumerate() {
            let fr = &self.ws.frames[k];
            let joints = ancestors(k);
            if joints.is_empty() {
                continue;
            }
            let (v_udot, w_udot) = (times(&fr.vel_partial), times(&fr.omega_partial));
            let alpha = w_udot + fr.alpha_rem;
            if body.mass > 0.0 {
                let rho = fr.rot * body.com;
                let acc = v_udot + w_udot.cross(&rho) + fr.point_remainder(&rho, &Vector3::zeros());
                let f = body.mass * (acc - g);
                let inertia = fr.rot * body.inertia * fr.rot.transpose();
                let spin = inertia * alpha + fr.omega.cross(&(inertia * fr.omega));
                load(&mut out, &joints, fr.pos + rho, f, spin);
            }
            if let Some(fl) = body.flexible {
                for (sc, wq) in &self.beams[fl].points {
                    let (r, f, spin) = self.beam_point_load(fl, sc, *wq, y);
                    load(&mut out, &joints, r, f, spin);
                }
            }
        }
        // External point loads (muscle paths) on anchors: subtract, they are not the parent's.
        for i in 0..m.muscles.len() {
            if self.muscle_anchors[i].is_empty() {
                continue;
            }
            self.path_loads(i, self.ws.muscles[i].tendon_force, |a, p, f, mo| {
                load(&mut out, &ancestors(self.anchors[a].body), p, -f, -mo);
            });
        }
        if let Some(set) = &self.contact {
            for c in &self.ws.contacts {
                let body = self.anchors[set.anchor[c.shape]].body;
                load(&mut out, &ancestors(body), c.point, -c.force, Vector3::zeros());
            }
        }
        out
    }
}
