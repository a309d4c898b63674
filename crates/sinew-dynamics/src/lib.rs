//! Coupled equations of motion of rigid and flexible links driven by Hill
//! musculotendon actuators, by the projection method (Kane's equations on the
//! generalized speeds; paper §2, eq. 2.4 and its weak-form field equations
//! 2.6–2.9). One set of first-order ODEs in
//!
//! `y = [q (n), u = q̇ (n), muscle states (3 per muscle, activation first: sinew's own
//! `[a, x = l_m cos α, ẋ]`, an OpenSim class's `[a, s, 0]`, see [`sinew_model::MuscleModel`])]`.
//!
//! Every evaluation runs the same stages in a fixed order, each a function
//! with a stated contract (after MuJoCo's `mj_fwdPosition … mj_fwdAcceleration`):
//!
//! 1. [`kinematics::fwd_kinematics`] `(q, u) ⇒ frames` — poses, partial velocities, remainder accelerations;
//! 2. [`Dynamics::fwd_actuation`] `(q, u, muscle states, excitation) ⇒ joint torques, muscle state rates`;
//! 3. contact — compliant stops at the joint limits (in stage 2) and, with an
//!    environment, contact forces (see `fwd_contact`);
//! 4. [`Dynamics::fwd_assemble`] `frames ⇒ (M, f)`: `M u̇ = f`, Kane's `F_r + F_r* = 0`;
//! 5. [`Dynamics::fwd_acceleration`] `(M, f) ⇒ u̇` by Cholesky.
//!
//! The [`Model`] is immutable; [`Dynamics`] holds only model-derived constants
//! (beam stiffness and damping matrices) and a scratch [`Workspace`].
//!
//! [`Dynamics::derivatives`] skips the stages whose inputs are bitwise the same
//! as in its previous call: at the same `(q, u)` only stage 2 and two triangular
//! solves run (a finite-difference Jacobian column in a muscle state or in a
//! driven coordinate), at the same `q` the mass matrix's factor is reused (a
//! column in a speed). `tests/suite/evaluation_cache.rs` checks that the results are
//! bitwise those of a fresh evaluation.
//!
//! Where the parts live (this file holds the model-facing types, [`Dynamics`]
//! with its constructors and the stage sequence `derivatives` → `evaluate`):
//!
//! - stage 1: [`kinematics`] (the body frames; [`Dynamics::fwd_kinematics`] is here);
//! - stage 2: `actuation` — muscle paths, moment arms, musculotendon forces,
//!   passive moments and joint stops, musculotendon lengths, [`initial_state`];
//! - stage 3: [`contact`];
//! - stage 4: `assemble` — `M` and `f`, the beam constants, the pair updates;
//! - stage 5: `acceleration`, with the Cholesky factor in `cholesky`;
//! - `anchor`: points fixed in bodies ([`Anchor`]), their frames and the
//!   generalized force of a point force;
//! - [`path`]: geometric muscle paths in the current configuration (active
//!   conditional points, moving points, wrapped segments), their length,
//!   lengthening speed and loads (stage 2a, run by `fwd_actuation`);
//! - `workspace`: the [`Workspace`] the stages write, and the evaluation cache;
//! - after an evaluation: `energy` ([`Energy`]), `reactions`
//!   ([`Dynamics::joint_reactions`]), `section_loads` (a bone's internal loads by force
//!   summation, [`Dynamics::section_loads`]), the stiff Jacobian (`jacobian`) and
//!   [`linearize`];
//! - `modes`: [`locked_joint_modes`] and [`characteristic_scales`].

#![warn(missing_docs)]

mod acceleration;
mod actuation;
mod anchor;
mod assemble;
mod cholesky;
pub mod contact;
mod energy;
mod jacobian;
pub mod kinematics;
pub mod linearize;
mod modes;
pub mod path;
mod reactions;
mod section_loads;
mod shape_integrals;
mod workspace;

use nalgebra::{DMatrix, DVector};
use sinew_model::Model;
use sinew_muscle::MuscleOutputs;

pub use actuation::{initial_state, limit_force, muscle_lengths, musculotendon_length, try_muscle_lengths};
pub use anchor::{Anchor, anchor_of};
pub use energy::Energy;
pub use kinematics::{CustomFrame, FrameKin, KinConsts, StationConsts, section_pose};
pub use modes::{ModesError, characteristic_scales, locked_joint_modes};
pub use section_loads::{SectionLoads, SectionPlan};
pub use workspace::Workspace;

use actuation::ArmTerm;
use anchor::anchor_dependencies;
use assemble::BeamConsts;
use kinematics::copy_small;
use workspace::{EvalCache, same_bits_take};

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
    /// Contact detection failed (a non-finite pose).
    #[error("contact detection: {0}")]
    Contact(String),
    /// A muscle path cannot be wrapped over a surface (a non-finite point, or
    /// the ellipsoid's geodesic does not converge).
    #[error("muscle `{muscle}`, wrap surface `{surface}`: {source}")]
    Wrap {
        /// Muscle name.
        muscle: String,
        /// Wrap surface name.
        surface: String,
        /// What went wrong.
        source: sinew_wrap::WrapError,
    },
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
    /// Joint coordinates driven by a prescribed motion (kinematic driving):
    /// their `q`, `u` in the state are replaced by these and their
    /// acceleration is imposed; the other speeds follow from Kane's equations
    /// of the free speeds, `M_ff u̇_f = f_f − M_fd u̇_d`.
    pub prescribed: &'a [Prescribed],
}

/// A joint coordinate's prescribed motion at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Prescribed {
    /// Coordinate index in `q`.
    pub coord: usize,
    /// θ [rad or m].
    pub q: f64,
    /// θ̇.
    pub u: f64,
    /// θ̈.
    pub udot: f64,
}

/// The equations of motion of one model.
#[derive(Debug, Clone)]
pub struct Dynamics<'m> {
    model: &'m Model,
    /// Joint attachment stations.
    kc: KinConsts,
    /// Per flexible link: model-derived constants.
    beams: Vec<BeamConsts>,
    /// Per body: the coordinates its motion depends on.
    deps: Vec<Vec<usize>>,
    /// Anchors (muscle path points first, then others added by later stages).
    anchors: Vec<Anchor>,
    /// Per anchor: the coordinates its frame depends on.
    anchor_deps: Vec<Vec<usize>>,
    /// Per muscle: the anchors of its path points (empty for polynomial paths).
    muscle_anchors: Vec<Vec<usize>>,
    /// Per wrap surface: the anchor of its frame's origin.
    surface_anchors: Vec<usize>,
    /// Per muscle: its polynomial moment arms on joint coordinates.
    muscle_arms: Vec<Vec<ArmTerm>>,
    /// Per muscle: its derived constants ([`sinew_muscle::Musculotendon::constants`];
    /// the model is borrowed immutably, so they cannot go stale).
    muscle_consts: Vec<Option<sinew_muscle::MuscleConstants>>,
    /// Per body: `Some(i)` if its central inertia is isotropic, `I = i 1` (then
    /// `R I Rᵀ = I` and `ω × I ω = 0` in stage 4).
    isotropic_inertia: Vec<Option<f64>>,
    /// Contact shapes and environment, if any.
    contact: Option<contact::ContactSet>,
    /// Stage 4 sums every beam particle by particle, also on links with
    /// shape integrals ([`Dynamics::set_point_assembly`]).
    point_assembly: bool,
    /// Scratch and last results.
    pub ws: Workspace,
}

impl<'m> Dynamics<'m> {
    /// Prepare the equations of `model`.
    pub fn new(model: &'m Model) -> Self {
        let n = model.n_coords;
        let beams: Vec<BeamConsts> = (0..model.flexible.len()).map(|f| BeamConsts::new(model, f)).collect();
        let max_nf = model.flexible.iter().map(|l| l.n_dof()).max().unwrap_or(0);
        let deps = dependencies(model);
        let mut anchors = Vec::new();
        let mut muscle_anchors = Vec::with_capacity(model.muscles.len());
        for mu in &model.muscles {
            let ids = mu
                .path_points
                .iter()
                .map(|p| {
                    anchors.push(anchor_of(model, p.body, &p.position));
                    anchors.len() - 1
                })
                .collect();
            muscle_anchors.push(ids);
        }
        let surface_anchors = model
            .wrap_surfaces
            .iter()
            .map(|w| {
                anchors.push(anchor_of(model, w.body, &w.origin.translation.vector));
                anchors.len() - 1
            })
            .collect();
        let anchor_deps = anchors.iter().map(|a| anchor_dependencies(model, &deps, a)).collect();
        let nm = model.muscles.len();
        let ws = Workspace {
            frames: vec![FrameKin::world(n); model.bodies.len()],
            joint_torque: vec![0.0; model.n_joint_coords],
            muscles: vec![MuscleOutputs::default(); nm],
            muscle_length: vec![0.0; nm],
            muscle_rates: vec![[0.0; 3]; nm],
            anchor_frames: vec![FrameKin::world(n); anchors.len()],
            paths: vec![path::CurrentPath::default(); nm],
            wrap_states: model.muscles.iter().map(|mu| vec![sinew_wrap::WrapState::default(); mu.wraps.len() * mu.path_points.len()]).collect(),
            gen_force: DVector::zeros(n),
            drive_force: Vec::new(),
            contacts: Vec::new(),
            mass: DMatrix::zeros(n, n),
            forcing: DVector::zeros(n),
            udot: DVector::zeros(n),
            chol: None,
            forcing_body: DVector::zeros(n),
            ud: DVector::zeros(n),
            free: Vec::with_capacity(n),
            bf: DVector::zeros(0),
            cache: EvalCache::default(),
            parts: Vec::with_capacity(n),
            agg: Vec::with_capacity(max_nf),
            ybuf: vec![0.0; model.n_states()],
            shortening: kinematics::Shortening::new(model),
            six_b: Vec::with_capacity(n),
            six_c: Vec::with_capacity(n),
            point_v: Vec::with_capacity(n),
            point_w: Vec::with_capacity(n),
            point_idx: Vec::with_capacity(n),
            jac_dydt: Vec::new(),
            jac_force: DMatrix::zeros(0, 0),
            jac_rho: Vec::new(),
            jac_y: Vec::new(),
            jac_f: Vec::new(),
        };
        let muscle_consts = model.muscles.iter().map(|mu| mu.mtu.sinew().map(|m| m.constants())).collect();
        let isotropic_inertia = model
            .bodies
            .iter()
            .map(|b| {
                let i = &b.inertia;
                (i.m12 == 0.0 && i.m13 == 0.0 && i.m21 == 0.0 && i.m23 == 0.0 && i.m31 == 0.0 && i.m32 == 0.0 && i.m11 == i.m22 && i.m11 == i.m33).then_some(i.m11)
            })
            .collect();
        let muscle_arms = (0..nm).map(|i| ArmTerm::of_muscle(model, i)).collect();
        Dynamics { model, kc: KinConsts::new(model), beams, deps, anchors, anchor_deps, muscle_anchors, surface_anchors, muscle_arms, muscle_consts, isotropic_inertia, contact: None, point_assembly: false, ws }
    }

    /// Stage 4 by Gauss points on every flexible link (`true`), or, the
    /// default (`false`), by inertia shape integrals on the links whose
    /// kinematics are linear in `q` (no geometric stiffening). Both give the
    /// same `(M, f)` up to round-off; for tests and measurements.
    #[doc(hidden)]
    pub fn set_point_assembly(&mut self, on: bool) {
        self.point_assembly = on;
        self.ws.cache.invalidate();
    }

    /// [`Dynamics::new`] with a static environment the links' collision shapes
    /// touch (stage 3, [`contact`]).
    pub fn with_environment(model: &'m Model, env: Vec<sinew_contact::EnvObject>) -> Result<Self, contact::ContactSetupError> {
        let mut d = Dynamics::new(model);
        let set = contact::build(model, &d.deps, &mut d.anchors, env)?;
        d.anchor_deps = d.anchors.iter().map(|a| anchor_dependencies(model, &d.deps, a)).collect();
        d.ws.anchor_frames = vec![FrameKin::world(model.n_coords); d.anchors.len()];
        d.contact = Some(set);
        Ok(d)
    }

    /// The contact shapes and environment, if any.
    pub fn contact_set(&self) -> Option<&contact::ContactSet> {
        self.contact.as_ref()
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

    /// Full evaluation: `dy/dt = F(t, y)` (all stages in order). Stages whose
    /// inputs are bitwise unchanged since the last successful call are reused
    /// (see `EvalCache`): the result is exactly that of a fresh evaluation.
    pub fn derivatives(&mut self, y: &[f64], inputs: Inputs<'_>, dydt: &mut [f64]) -> Result<(), DynamicsError> {
        let m = self.model;
        if y.len() != m.n_states() || dydt.len() != m.n_states() {
            return Err(DynamicsError::StateLength { expected: m.n_states(), found: y.len().min(dydt.len()) });
        }
        let n = m.n_coords;
        let mut ybuf = std::mem::take(&mut self.ws.ybuf);
        let y = if inputs.prescribed.is_empty() {
            y
        } else {
            ybuf.clear();
            ybuf.extend_from_slice(y);
            for p in inputs.prescribed {
                ybuf[p.coord] = p.q;
                ybuf[n + p.coord] = p.u;
            }
            &ybuf[..]
        };
        let result = self.evaluate(y, inputs);
        if result.is_ok() {
            let (_, u, _) = self.split(y);
            copy_small(&mut dydt[..n], u);
            copy_small(&mut dydt[n..2 * n], self.ws.udot.as_slice());
            for (i, r) in self.ws.muscle_rates.iter().enumerate() {
                dydt[2 * n + 3 * i..2 * n + 3 * i + 3].copy_from_slice(r);
            }
        }
        self.ws.ybuf = ybuf;
        result
    }

    fn evaluate(&mut self, y: &[f64], inputs: Inputs<'_>) -> Result<(), DynamicsError> {
        let (q, u, ms) = self.split(y);
        let c = &mut self.ws.cache;
        // `c.q`, `c.u` take the new state now; they count only where the flags say so.
        let same_q = same_bits_take(&mut c.q, q) && c.q_valid;
        let same_qu = same_bits_take(&mut c.u, u) && same_q && c.qu_valid;
        // Whatever is recomputed below is invalid until the evaluation succeeds.
        c.qu_valid &= same_qu;
        c.q_valid &= same_q;
        if !same_qu {
            self.kinematics(q, u);
        }
        self.fwd_actuation(q, u, ms, inputs)?;
        if same_qu {
            self.reapply_contacts();
        } else {
            self.fwd_contact()?;
            self.assemble_body(q, u, !same_q);
        }
        self.add_applied(same_qu);
        self.acceleration(inputs.prescribed, same_q)?;
        let c = &mut self.ws.cache;
        c.q_valid = true;
        c.qu_valid = true;
        Ok(())
    }

    /// Stage 1, `(q, u) ⇒ frames`: every body frame, then every anchor's
    /// section frame on a flexible link ([`kinematics::fwd_kinematics`]).
    pub fn fwd_kinematics(&mut self, q: &[f64], u: &[f64]) {
        self.ws.cache.invalidate();
        self.kinematics(q, u);
    }

    fn kinematics(&mut self, q: &[f64], u: &[f64]) {
        let m = self.model;
        let ws = &mut self.ws;
        kinematics::fwd_kinematics(m, &self.kc, q, u, &mut ws.frames, &mut ws.parts, &mut ws.shortening);
        for (a, fr) in self.anchors.iter().zip(ws.anchor_frames.iter_mut()) {
            if let Some(sc) = &a.station {
                fr.copy_from(&ws.frames[a.body]);
                kinematics::apply_section(m, sc, q, u, &ws.shortening, fr, &self.deps[a.body], &mut ws.parts);
            }
        }
    }

    /// Assemble `M(q)` and `f(q, u)` at a state without solving (for tests and
    /// linearization).
    pub fn mass_and_forcing(&mut self, y: &[f64], inputs: Inputs<'_>) -> Result<(DMatrix<f64>, DVector<f64>), DynamicsError> {
        let m = self.model;
        if y.len() != m.n_states() {
            return Err(DynamicsError::StateLength { expected: m.n_states(), found: y.len() });
        }
        let (q, u, ms) = self.split(y);
        self.fwd_kinematics(q, u);
        self.fwd_actuation(q, u, ms, inputs)?;
        self.fwd_contact()?;
        self.fwd_assemble(q, u, true);
        Ok((self.ws.mass.clone(), self.ws.forcing.clone()))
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
            d.extend(link.coord_offset..link.coord_offset + link.n_dof());
        }
        d.extend(joint.coord);
        if let Some(cj) = &joint.custom {
            d.extend(cj.axes.iter().filter_map(|a| a.coordinate(&model.couplers)));
        }
        d.sort_unstable();
        d.dedup();
        deps[k] = d;
    }
    deps
}
