//! Coupled equations of motion of rigid and flexible links driven by Hill
//! musculotendon actuators, by the projection method (Kane's equations on the
//! generalized speeds; paper §2, eq. 2.4 and its weak-form field equations
//! 2.6–2.9). One set of first-order ODEs in
//!
//! `y = [q (n), u = q̇ (n), muscle states (3 per muscle: a, x = l_m cos α, ẋ)]`.
//!
//! Every evaluation runs the same stages in a fixed order, each a function
//! with a stated contract (after MuJoCo's `mj_fwdPosition … mj_fwdAcceleration`):
//!
//! 1. [`kinematics::fwd_kinematics`] `(q, u) ⇒ frames` — poses, partial velocities, remainder accelerations;
//! 2. [`Dynamics::fwd_actuation`] `(q, u, muscle states, excitation) ⇒ joint torques, muscle state rates`;
//! 3. contact — none in this model class yet (Rapier contact is issue 3);
//! 4. [`Dynamics::fwd_assemble`] `frames ⇒ (M, f)`: `M u̇ = f`, Kane's `F_r + F_r* = 0`;
//! 5. [`Dynamics::fwd_acceleration`] `(M, f) ⇒ u̇` by Cholesky.
//!
//! The [`Model`] is immutable; [`Dynamics`] holds only model-derived constants
//! (beam stiffness and damping matrices) and a scratch [`Workspace`].

#![warn(missing_docs)]

pub mod kinematics;

use nalgebra::{DMatrix, DVector, DVectorView, Matrix3xX, Vector3};
use sinew_model::Model;
use sinew_muscle::MuscleOutputs;

pub use kinematics::FrameKin;
use kinematics::{col, set_col};

/// Errors of one evaluation of the equations of motion.
#[derive(Debug, thiserror::Error)]
pub enum DynamicsError {
    /// The state vector has the wrong length.
    #[error("state vector has length {found}, expected {expected}")]
    StateLength {
        /// Expected length.
        expected: usize,
        /// Found length.
        found: usize,
    },
    /// The assembled mass matrix is not positive definite (a massless chain?).
    #[error("mass matrix is not positive definite")]
    SingularMassMatrix,
    /// A muscle's state left its domain.
    #[error("muscle `{name}`: {source}")]
    Muscle {
        /// Muscle name.
        name: String,
        /// What went wrong.
        source: sinew_muscle::MuscleError,
    },
}

/// External inputs at one instant (`Inputs::default()`: none).
#[derive(Debug, Clone, Copy, Default)]
pub struct Inputs<'a> {
    /// Neural excitation per muscle, in [0, 1] (model muscle order).
    pub excitations: &'a [f64],
    /// Extra generalized forces on the joint coordinates [N m or N]
    /// (empty = none), e.g. the paper's loading torque `T(t)`.
    pub joint_torques: &'a [f64],
}

/// Scratch and the results of the last evaluation, grouped by stage.
#[derive(Debug, Clone)]
pub struct Workspace {
    // ---- computed by fwd_kinematics
    /// Per-body kinematics.
    pub frames: Vec<FrameKin>,
    // ---- computed by fwd_actuation
    /// Generalized active force on each joint coordinate from muscles,
    /// passive moments and inputs [N m] (length `n_joint_coords`).
    pub joint_torque: Vec<f64>,
    /// Muscle outputs (forces, lengths).
    pub muscles: Vec<MuscleOutputs>,
    /// Musculotendon lengths [m].
    pub muscle_length: Vec<f64>,
    /// Muscle state rates `[ȧ, ẋ, ẍ]` per muscle.
    pub muscle_rates: Vec<[f64; 3]>,
    // ---- computed by fwd_assemble
    /// Mass matrix `M(q)`.
    pub mass: DMatrix<f64>,
    /// Forcing `f(q, u, t)` with `M u̇ = f`.
    pub forcing: DVector<f64>,
    // ---- computed by fwd_acceleration
    /// Generalized accelerations.
    pub udot: DVector<f64>,
    vtmp: Matrix3xX<f64>,
    idx: Vec<usize>,
    factor: DMatrix<f64>,
}

/// Constants of one flexible link derived from the model once.
#[derive(Debug, Clone)]
struct BeamConsts {
    /// `K = ∫ EI N'' N''ᵀ dx` (eq. 2.5).
    stiffness: DMatrix<f64>,
    /// `C = ∫ γ N Nᵀ dx` (distributed viscous damping).
    damping: DMatrix<f64>,
    /// Gauss points `(x, weight)`.
    quadrature: Vec<(f64, f64)>,
    /// Shape-function rows at the Gauss points (constant: evaluated once).
    quad_rows: Vec<sinew_beam::ShapeRow>,
}

/// The equations of motion of one model.
#[derive(Debug, Clone)]
pub struct Dynamics<'m> {
    model: &'m Model,
    /// Per flexible link: model-derived constants.
    beams: Vec<BeamConsts>,
    /// Per body: the coordinates its motion depends on.
    deps: Vec<Vec<usize>>,
    /// Scratch and last results.
    pub ws: Workspace,
}

/// Breakdown of the mechanical energy [J].
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Energy {
    /// Kinetic energy of the links, `½ uᵀ M u`.
    pub kinetic: f64,
    /// Gravitational potential, `−Σ m g·r`.
    pub gravity: f64,
    /// Bone strain energy, `½ q_fᵀ K q_f` (paper eq. 2.5 integrated).
    pub bone_strain: f64,
    /// Potential of the passive joint moments (their elastic part).
    pub passive_joint: f64,
    /// Tendon strain energy.
    pub tendon: f64,
    /// Passive fiber elastic energy.
    pub fiber: f64,
    /// Kinetic energy of the muscle masses, `½ M_m ẋ²`.
    pub muscle_kinetic: f64,
}

impl Energy {
    /// Sum of all terms.
    pub fn total(&self) -> f64 {
        self.kinetic
            + self.gravity
            + self.bone_strain
            + self.passive_joint
            + self.tendon
            + self.fiber
            + self.muscle_kinetic
    }
}

impl<'m> Dynamics<'m> {
    /// Prepare the equations of `model`.
    pub fn new(model: &'m Model) -> Self {
        let n = model.n_coords;
        let beams = model
            .flexible
            .iter()
            .map(|l| BeamConsts {
                stiffness: l.beam.unit_stiffness_matrix() * l.ei(),
                damping: l.beam.unit_mass_matrix() * l.damping,
                quadrature: l.beam.quadrature(),
                quad_rows: l.beam.quadrature().iter().map(|&(x, _)| l.beam.shape(x)).collect(),
            })
            .collect();
        let nm = model.muscles.len();
        let ws = Workspace {
            frames: vec![FrameKin::world(n); model.bodies.len()],
            joint_torque: vec![0.0; model.n_joint_coords],
            muscles: vec![MuscleOutputs::default(); nm],
            muscle_length: vec![0.0; nm],
            muscle_rates: vec![[0.0; 3]; nm],
            mass: DMatrix::zeros(n, n),
            forcing: DVector::zeros(n),
            udot: DVector::zeros(n),
            vtmp: Matrix3xX::zeros(n),
            idx: Vec::with_capacity(n),
            factor: DMatrix::zeros(n, n),
        };
        Dynamics { model, beams, deps: dependencies(model), ws }
    }

    /// The model.
    pub fn model(&self) -> &'m Model {
        self.model
    }

    /// Split `y` into `(q, u, muscle states)`.
    pub fn split<'y>(&self, y: &'y [f64]) -> (&'y [f64], &'y [f64], &'y [f64]) {
        let n = self.model.n_coords;
        (&y[..n], &y[n..2 * n], &y[2 * n..])
    }

    /// Full evaluation: `dy/dt = F(t, y)` (all stages in order).
    pub fn derivatives(&mut self, y: &[f64], inputs: Inputs<'_>, dydt: &mut [f64]) -> Result<(), DynamicsError> {
        let m = self.model;
        if y.len() != m.n_states() || dydt.len() != m.n_states() {
            return Err(DynamicsError::StateLength { expected: m.n_states(), found: y.len().min(dydt.len()) });
        }
        let n = m.n_coords;
        let (q, u, ms) = self.split(y);
        kinematics::fwd_kinematics(m, q, u, &mut self.ws.frames);
        self.fwd_actuation(q, u, ms, inputs)?;
        self.fwd_assemble(q, u);
        self.fwd_acceleration()?;
        dydt[..n].copy_from_slice(u);
        dydt[n..2 * n].copy_from_slice(self.ws.udot.as_slice());
        for (i, r) in self.ws.muscle_rates.iter().enumerate() {
            dydt[2 * n + 3 * i..2 * n + 3 * i + 3].copy_from_slice(r);
        }
        Ok(())
    }

    /// Stage 2, `(q, u, muscle states, excitation) ⇒ (joint_torque, muscle outputs, muscle rates)`.
    ///
    /// Musculotendon length from the moment-arm polynomials,
    /// `l_mt = l_mt(0) − Σ_j ∫_0^{q_j} r_j` (Pigeon et al. 1996 form), Hill
    /// dynamics eqs. 1.1–1.3, joint torque `T = Σ_i r_i F_t,i + M_p(θ, θ̇)`
    /// (eq. 2.14) plus any input torques.
    pub fn fwd_actuation(&mut self, q: &[f64], u: &[f64], ms: &[f64], inputs: Inputs<'_>) -> Result<(), DynamicsError> {
        let m = self.model;
        let tau = &mut self.ws.joint_torque;
        tau.iter_mut().for_each(|t| *t = 0.0);
        for (t, x) in tau.iter_mut().zip(inputs.joint_torques) {
            *t += x;
        }
        for (i, mu) in m.muscles.iter().enumerate() {
            let mut l_mt = mu.length_at_zero;
            for (j, arm) in &mu.moment_arms {
                if let Some(c) = m.joints[*j].coord {
                    l_mt -= arm.integral(q[c]);
                }
            }
            let exc = inputs.excitations.get(i).copied().unwrap_or(0.0);
            let state = [ms[3 * i], ms[3 * i + 1], ms[3 * i + 2]];
            let (rates, out) = mu
                .mtu
                .derivatives(exc, state, l_mt)
                .map_err(|source| DynamicsError::Muscle { name: mu.name.clone(), source })?;
            for (j, arm) in &mu.moment_arms {
                if let Some(c) = m.joints[*j].coord {
                    tau[c] += arm.moment_arm(q[c]) * out.tendon_force;
                }
            }
            self.ws.muscle_length[i] = l_mt;
            self.ws.muscle_rates[i] = rates;
            self.ws.muscles[i] = out;
        }
        for p in &m.passive_moments {
            if let Some(c) = m.joints[p.joint].coord {
                tau[c] += p.law.moment(q[c], u[c]);
            }
        }
        Ok(())
    }

    /// Stage 4, `frames ⇒ (M, f)`: Kane's equations `F_r + F_r* = 0` for every
    /// generalized speed, summed over the rigid bodies (mass, inertia) and over
    /// the Gauss points of each beam (exact for the Hermite mass terms), plus
    /// the beam's elastic and damping generalized forces `−K q_f − C u_f`
    /// (weak form of eqs. 2.6–2.9) and the joint torques of stage 2.
    pub fn fwd_assemble(&mut self, q: &[f64], u: &[f64]) {
        let m = self.model;
        let ws = &mut self.ws;
        ws.mass.fill(0.0);
        ws.forcing.fill(0.0);
        let g = m.gravity;
        for (k, body) in m.bodies.iter().enumerate() {
            let fr = &ws.frames[k];
            let deps = &self.deps[k];
            if deps.is_empty() {
                continue; // fixed to the world: no partial velocities
            }
            if body.mass > 0.0 {
                // Centre of mass: V_c = V + Ω × ρ, ã_c = ã + α̃ × ρ + ω × (ω × ρ).
                let rho = fr.rot * body.com;
                for &c in deps {
                    let v = col(&fr.vel_partial, c) + col(&fr.omega_partial, c).cross(&rho);
                    set_col(&mut ws.vtmp, c, &v);
                }
                let acc = fr.point_remainder(&rho, &Vector3::zeros());
                let force = body.mass * (g - acc);
                accumulate(&mut ws.mass, &mut ws.forcing, &ws.vtmp, deps, body.mass, &force);
                // Rotation: Ωᵀ I Ω and −Ωᵀ (I α̃ + ω × I ω).
                let inertia = fr.rot * body.inertia * fr.rot.transpose();
                let torque = -(inertia * fr.alpha_rem + fr.omega.cross(&(inertia * fr.omega)));
                for &c in deps {
                    let v = inertia * col(&fr.omega_partial, c);
                    set_col(&mut ws.vtmp, c, &v);
                }
                for (a, &r) in deps.iter().enumerate() {
                    let wr = col(&fr.omega_partial, r);
                    ws.forcing[r] += wr.dot(&torque);
                    let n = ws.mass.nrows();
                    let ms = ws.mass.as_mut_slice();
                    for &c in &deps[a..] {
                        ms[r + c * n] += wr.dot(&col(&ws.vtmp, c));
                    }
                }
            }
            if let Some(f) = body.flexible {
                let link = &m.flexible[f];
                let (ea, eb) = (link.axis.into_inner(), link.bending.into_inner());
                let eb_n = fr.rot * eb;
                let bc = &self.beams[f];
                for (&(x, wq), row) in bc.quadrature.iter().zip(&bc.quad_rows) {
                    let st = kinematics::station_at(row, link.coord_offset, q, u);
                    let mass = link.mass_per_length * wq;
                    // Beam particle at x: r = R (x e_a + w e_b), V_i = V + Ω × r + R e_b N_i.
                    let r = fr.rot * (x * ea + st.w * eb);
                    ws.idx.clear();
                    ws.idx.extend_from_slice(deps);
                    for &c in deps {
                        let v = col(&fr.vel_partial, c) + col(&fr.omega_partial, c).cross(&r);
                        set_col(&mut ws.vtmp, c, &v);
                    }
                    for &(gi, nn, _) in st.terms() {
                        set_col(&mut ws.vtmp, gi, &(eb_n * nn));
                        ws.idx.push(gi);
                    }
                    ws.idx.sort_unstable();
                    let acc = fr.point_remainder(&r, &(eb_n * st.w_dot));
                    let force: Vector3<f64> = mass * (g - acc);
                    accumulate(&mut ws.mass, &mut ws.forcing, &ws.vtmp, &ws.idx, mass, &force);
                }
                let (kmat, cmat) = (&self.beams[f].stiffness, &self.beams[f].damping);
                let o = link.coord_offset;
                let nf = link.beam.n_dof();
                let qf = DVectorView::from_slice(&q[o..o + nf], nf);
                let uf = DVectorView::from_slice(&u[o..o + nf], nf);
                let mut rows = ws.forcing.rows_mut(o, nf);
                rows.gemv(-1.0, kmat, &qf, 1.0);
                rows.gemv(-1.0, cmat, &uf, 1.0);
            }
        }
        // Only the upper triangle was accumulated: mirror it.
        let n = m.n_coords;
        for c in 0..n {
            for r in c + 1..n {
                ws.mass[(r, c)] = ws.mass[(c, r)];
            }
        }
        for (c, t) in ws.joint_torque.iter().enumerate() {
            ws.forcing[c] += t;
        }
    }

    /// Stage 5, `(M, f) ⇒ u̇ = M⁻¹ f` (Cholesky; `M` is symmetric positive definite).
    pub fn fwd_acceleration(&mut self) -> Result<(), DynamicsError> {
        // Factor a copy held in the workspace (reused, so no allocation per evaluation).
        let mut buf = std::mem::replace(&mut self.ws.factor, DMatrix::zeros(0, 0));
        buf.copy_from(&self.ws.mass);
        let chol = buf.cholesky().ok_or(DynamicsError::SingularMassMatrix);
        let chol = match chol {
            Ok(c) => c,
            Err(e) => {
                self.ws.factor = DMatrix::zeros(self.model.n_coords, self.model.n_coords);
                return Err(e);
            }
        };
        self.ws.udot.copy_from(&self.ws.forcing);
        chol.solve_mut(&mut self.ws.udot);
        self.ws.factor = chol.unpack();
        Ok(())
    }

    /// Assemble `M(q)` and `f(q, u)` at a state without solving (for tests and
    /// linearization).
    pub fn mass_and_forcing(&mut self, y: &[f64], inputs: Inputs<'_>) -> Result<(DMatrix<f64>, DVector<f64>), DynamicsError> {
        let m = self.model;
        if y.len() != m.n_states() {
            return Err(DynamicsError::StateLength { expected: m.n_states(), found: y.len() });
        }
        let (q, u, ms) = self.split(y);
        kinematics::fwd_kinematics(m, q, u, &mut self.ws.frames);
        self.fwd_actuation(q, u, ms, inputs)?;
        self.fwd_assemble(q, u);
        Ok((self.ws.mass.clone(), self.ws.forcing.clone()))
    }

    /// Mechanical energy breakdown at `y` (runs the kinematics, actuation and assembly first).
    pub fn energy(&mut self, y: &[f64]) -> Result<Energy, DynamicsError> {
        self.mass_and_forcing(y, Inputs { excitations: &[], joint_torques: &[] })?;
        self.energy_after_evaluation(y)
    }

    /// Joint reaction loads, after [`Dynamics::derivatives`] at the same `y`:
    /// for every joint, the force `F` and the moment `M` about the joint origin
    /// that the parent exerts on the child's subtree, world frame [N, N m],
    /// by d'Alembert over the subtree: `F = Σ m (a − g)`,
    /// `M = Σ (r − p_j) × m (a − g) + Σ (I α + ω × I ω)` over every mass
    /// element (rigid bodies and beam Gauss points) below the joint, with
    /// `a = V u̇ + ã`, `α = Ω u̇ + α̃`. The moment includes the actuation about
    /// the joint axis (muscles and passive moments act as joint torques here);
    /// the constraint moment proper is `M − τ_j a_j`.
    pub fn joint_reactions(&self, y: &[f64]) -> Vec<(Vector3<f64>, Vector3<f64>)> {
        let m = self.model;
        let (q, u, _) = self.split(y);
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
        let times = |mat: &Matrix3xX<f64>, deps: &[usize]| -> Vector3<f64> {
            deps.iter().fold(Vector3::zeros(), |acc, &c| acc + col(mat, c) * udot[c])
        };
        for (k, body) in m.bodies.iter().enumerate() {
            let fr = &self.ws.frames[k];
            let deps = &self.deps[k];
            if deps.is_empty() {
                continue;
            }
            let joints = ancestors(k);
            // a = V u̇ + (Ω u̇) × r + ã_point (+ relative acceleration for beam points).
            let (v_udot, w_udot) = (times(&fr.vel_partial, deps), times(&fr.omega_partial, deps));
            let alpha = w_udot + fr.alpha_rem;
            if body.mass > 0.0 {
                let rho = fr.rot * body.com;
                let acc = v_udot + w_udot.cross(&rho) + fr.point_remainder(&rho, &Vector3::zeros());
                let f = body.mass * (acc - g);
                let inertia = fr.rot * body.inertia * fr.rot.transpose();
                let spin = inertia * alpha + fr.omega.cross(&(inertia * fr.omega));
                let r = fr.pos + rho;
                for &j in &joints {
                    let p = self.ws.frames[m.joints[j].child].pos;
                    out[j].0 += f;
                    out[j].1 += (r - p).cross(&f) + spin;
                }
            }
            if let Some(fl) = body.flexible {
                let link = &m.flexible[fl];
                let (ea, eb) = (link.axis.into_inner(), link.bending.into_inner());
                let eb_n = fr.rot * eb;
                let bc = &self.beams[fl];
                for (&(x, wq), row) in bc.quadrature.iter().zip(&bc.quad_rows) {
                    let st = kinematics::station_at(row, link.coord_offset, q, u);
                    let rr = fr.rot * (x * ea + st.w * eb);
                    let w_ddot: f64 = st.terms().iter().map(|&(gi, nn, _)| nn * udot[gi]).sum();
                    let acc = v_udot + w_udot.cross(&rr) + fr.point_remainder(&rr, &(eb_n * st.w_dot)) + eb_n * w_ddot;
                    let f = link.mass_per_length * wq * (acc - g);
                    let r = fr.pos + rr;
                    for &j in &joints {
                        let p = self.ws.frames[m.joints[j].child].pos;
                        out[j].0 += f;
                        out[j].1 += (r - p).cross(&f);
                    }
                }
            }
        }
        out
    }

    /// Mechanical energy breakdown at `y`, reusing the workspace of the last
    /// evaluation at this same `y` ([`Dynamics::derivatives`] or
    /// [`Dynamics::mass_and_forcing`]): `½ uᵀ M u`, `−Σ m g·r`, `½ q_fᵀ K q_f`,
    /// the passive-moment potential and the muscles' elastic and kinetic energies.
    pub fn energy_after_evaluation(&self, y: &[f64]) -> Result<Energy, DynamicsError> {
        let m = self.model;
        if y.len() != m.n_states() {
            return Err(DynamicsError::StateLength { expected: m.n_states(), found: y.len() });
        }
        let (q, u, ms) = self.split(y);
        let ud = DVectorView::from_slice(u, u.len());
        let mut e = Energy { kinetic: 0.5 * ud.dot(&(&self.ws.mass * ud)), ..Energy::default() };
        let g = m.gravity;
        for (k, body) in m.bodies.iter().enumerate() {
            let fr = &self.ws.frames[k];
            if body.mass > 0.0 {
                e.gravity -= body.mass * g.dot(&(fr.pos + fr.rot * body.com));
            }
            if let Some(f) = body.flexible {
                let link = &m.flexible[f];
                let (ea, eb) = (link.axis.into_inner(), link.bending.into_inner());
                let o = link.coord_offset;
                let nf = link.beam.n_dof();
                let qf = &q[o..o + nf];
                for &(x, wq) in &self.beams[f].quadrature {
                    let w = link.beam.deflection(qf, x);
                    let r = fr.pos + fr.rot * (x * ea + w * eb);
                    e.gravity -= link.mass_per_length * wq * g.dot(&r);
                }
                let qv = DVectorView::from_slice(qf, nf);
                e.bone_strain += 0.5 * qv.dot(&(&self.beams[f].stiffness * qv));
            }
        }
        for p in &m.passive_moments {
            if let Some(c) = m.joints[p.joint].coord {
                e.passive_joint += p.law.potential(q[c]);
            }
        }
        for (i, mu) in m.muscles.iter().enumerate() {
            let state = [ms[3 * i], ms[3 * i + 1], ms[3 * i + 2]];
            let (t, f) = mu
                .mtu
                .elastic_energy(state, self.ws.muscle_length[i])
                .map_err(|source| DynamicsError::Muscle { name: mu.name.clone(), source })?;
            e.tendon += t;
            e.fiber += f;
            e.muscle_kinetic += mu.mtu.kinetic_energy(state);
        }
        Ok(e)
    }
}

/// `M[r][c] += w V_rᵀ V_c` (upper triangle, `idx` ascending) and `f[r] += V_rᵀ F`
/// over the columns `idx` of `v`: one mass point's share of Kane's equations.
fn accumulate(mass: &mut DMatrix<f64>, forcing: &mut DVector<f64>, v: &Matrix3xX<f64>, idx: &[usize], w: f64, force: &Vector3<f64>) {
    let n = mass.nrows();
    let ms = mass.as_mut_slice();
    for (a, &r) in idx.iter().enumerate() {
        let vr = col(v, r);
        forcing[r] += vr.dot(force);
        for &c in &idx[a..] {
            ms[r + c * n] += w * vr.dot(&col(v, c));
        }
    }
}

/// For every body, the coordinates its frame's motion depends on (ascending):
/// its ancestors' joint coordinates and the flex coordinates of every flexible
/// ancestor it is carried by. Partial velocities vanish outside this set.
fn dependencies(model: &Model) -> Vec<Vec<usize>> {
    let mut deps: Vec<Vec<usize>> = vec![Vec::new(); model.bodies.len()];
    for k in 0..model.bodies.len() {
        let Some(j) = model.bodies[k].parent_joint else { continue };
        let joint = &model.joints[j];
        let mut d = deps[joint.parent].clone();
        if let Some(f) = model.bodies[joint.parent].flexible {
            let link = &model.flexible[f];
            d.extend(link.coord_offset..link.coord_offset + link.beam.n_dof());
        }
        d.extend(joint.coord);
        d.sort_unstable();
        d.dedup();
        deps[k] = d;
    }
    deps
}

/// Musculotendon length of muscle `i` at coordinates `q` [m]:
/// `l_mt = l_mt(0) − Σ_j ∫_0^{q_j} r_j(φ) dφ`.
pub fn musculotendon_length(model: &Model, i: usize, q: &[f64]) -> f64 {
    let mu = &model.muscles[i];
    let mut l = mu.length_at_zero;
    for (j, arm) in &mu.moment_arms {
        if let Some(c) = model.joints[*j].coord {
            l -= arm.integral(q[c]);
        }
    }
    l
}

/// Build the ODE state `[q, u, muscle states]` from coordinates, speeds and
/// initial activations; each muscle fiber starts in static equilibrium
/// (`ẋ = 0`, tendon force = fiber force along the tendon) at its length.
pub fn initial_state(model: &Model, q: &[f64], u: &[f64], activations: &[f64]) -> Result<Vec<f64>, DynamicsError> {
    let n = model.n_coords;
    if q.len() != n || u.len() != n || activations.len() != model.muscles.len() {
        return Err(DynamicsError::StateLength { expected: n, found: q.len() });
    }
    let mut y = Vec::with_capacity(model.n_states());
    y.extend_from_slice(q);
    y.extend_from_slice(u);
    for (i, mu) in model.muscles.iter().enumerate() {
        let l_mt = musculotendon_length(model, i, q);
        let s = match mu.mtu.equilibrium_state(activations[i], l_mt) {
            Ok(s) => s,
            // A slack musculotendon has no unique equilibrium: start with the
            // tendon just at slack length and the fiber taking up the rest.
            Err(sinew_muscle::MuscleError::NoEquilibrium { .. }) if l_mt > mu.mtu.tendon.slack_length => {
                [activations[i], l_mt - mu.mtu.tendon.slack_length, 0.0]
            }
            Err(source) => return Err(DynamicsError::Muscle { name: mu.name.clone(), source }),
        };
        y.extend_from_slice(&s);
    }
    Ok(y)
}

/// Natural frequencies [rad/s] and mode shapes of the flexible links with
/// every joint locked at `q` (flex coordinates taken from `q` too): the flex
/// block of `M(q)` (tip bodies included) against the block-diagonal beam
/// stiffness.
pub fn locked_joint_modes(model: &Model, q: &[f64]) -> Result<sinew_beam::Modes, ModesError> {
    let nj = model.n_joint_coords;
    let n = model.n_coords;
    if n == nj {
        return Err(ModesError::NoFlexibleLinks);
    }
    let mut y = vec![0.0; model.n_states()];
    y[..n].copy_from_slice(q);
    let mut dynamics = Dynamics::new(model);
    let (q0, u0, _) = dynamics.split(&y);
    kinematics::fwd_kinematics(model, q0, u0, &mut dynamics.ws.frames);
    dynamics.fwd_assemble(q0, u0);
    let mass = dynamics.ws.mass.view((nj, nj), (n - nj, n - nj)).into_owned();
    let mut k = DMatrix::zeros(n - nj, n - nj);
    for (f, link) in model.flexible.iter().enumerate() {
        let o = link.coord_offset - nj;
        let nf = link.beam.n_dof();
        k.view_mut((o, o), (nf, nf)).copy_from(&dynamics.beams[f].stiffness);
    }
    sinew_beam::natural_frequencies(&mass, &k).map_err(ModesError::Eigen)
}

/// A characteristic magnitude of every state component, from the model alone,
/// for scaling absolute error tolerances (`atol_i = atol · scale_i`):
/// joint coordinates 1 (rad or m), joint speeds 10 (rad/s: fast limb motion);
/// a flexible link's nodal deflections `d = g (ρL⁴/8EI + M L³/3EI)` (its static
/// tip deflection under its own weight and everything it carries, M) and
/// slopes `1.5 d / L` (a tip-loaded cantilever's slope/deflection ratio), their
/// speeds times the first locked-joint frequency; activation 1, projected fiber
/// length `l_o`, its rate `l_o` per second (a tenth of `v_max` = 10 `l_o`/s).
pub fn characteristic_scales(model: &Model) -> Vec<f64> {
    let n = model.n_coords;
    let mut s = vec![1.0; model.n_states()];
    for j in &model.joints {
        if let Some(c) = j.coord {
            s[c] = 1.0;
            s[n + c] = 10.0;
        }
    }
    let g = model.gravity.norm().max(1.0);
    let omega = locked_joint_modes(model, &vec![0.0; n]).ok().and_then(|m| m.frequencies.first().copied()).unwrap_or(1.0);
    for link in &model.flexible {
        // Mass carried by the link: every body below it in the tree.
        let carried: f64 = (0..model.bodies.len())
            .filter(|&b| b != link.body && descends_from(model, b, link.body))
            .map(|b| model.bodies[b].mass)
            .sum();
        let (l, ei) = (link.beam.length(), link.ei());
        let d = (g * (link.mass_per_length * l.powi(4) / (8.0 * ei) + carried * l.powi(3) / (3.0 * ei))).max(1e-6 * l);
        for i in 0..link.beam.n_dof() {
            let v = if i % 2 == 0 { d } else { 1.5 * d / l };
            s[link.coord_offset + i] = v;
            s[n + link.coord_offset + i] = v * omega.max(1.0);
        }
    }
    for (i, m) in model.muscles.iter().enumerate() {
        let o = 2 * n + 3 * i;
        s[o] = 1.0;
        s[o + 1] = m.mtu.optimal_fiber_length;
        s[o + 2] = m.mtu.optimal_fiber_length;
    }
    s
}

fn descends_from(model: &Model, mut b: usize, ancestor: usize) -> bool {
    while let Some(j) = model.bodies[b].parent_joint {
        b = model.joints[j].parent;
        if b == ancestor {
            return true;
        }
    }
    false
}

/// Errors of [`locked_joint_modes`].
#[derive(Debug, thiserror::Error)]
pub enum ModesError {
    /// The model has no flexible links.
    #[error("the model has no flexible links: there are no elastic modes")]
    NoFlexibleLinks,
    /// The eigenproblem failed.
    #[error("eigenvalue problem: {0}")]
    Eigen(sinew_beam::BeamError),
}
