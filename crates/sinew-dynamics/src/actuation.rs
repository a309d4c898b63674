//! Stage 2 of an evaluation: muscle paths, polynomial moment arms, musculotendon
//! forces, passive joint moments and joint-limit stops ([`Dynamics::fwd_actuation`]);
//! musculotendon lengths and the initial state with the fibers in equilibrium.

use nalgebra::DVector;
use sinew_model::{Model, MuscleModel};

use crate::kinematics::zero_small;
use crate::{Dynamics, DynamicsError, Inputs};

impl Dynamics<'_> {
    /// Stage 2, `(q, u, muscle states, excitation) ⇒ (joint_torque, gen_force, muscle outputs, muscle rates)`.
    ///
    /// Musculotendon length from the moment-arm polynomials,
    /// `l_mt = l_mt(0) − Σ_j ∫_0^{q_j} r_j` (Pigeon et al. 1996 form), with
    /// joint torque `Σ_i r_i F_t,i`; or from a geometric path,
    /// `l_mt = Σ_k |p_{k+1} − p_k|`, whose tension acts on every speed as
    /// `Q_r = −F_t ∂l_mt/∂q_r = Σ_k V_{k,r} · F_t (ê_k − ê_{k−1})` (each via
    /// point pulled toward its neighbours). Hill dynamics eqs. 1.1–1.3, the
    /// passive moments `M_p(θ, θ̇)` (eq. 2.14), the joint-limit stops and any
    /// input torques.
    pub fn fwd_actuation(&mut self, q: &[f64], u: &[f64], ms: &[f64], inputs: Inputs<'_>) -> Result<(), DynamicsError> {
        let m = self.model;
        self.update_paths(q, u)?;
        let mut tau = std::mem::take(&mut self.ws.joint_torque);
        let mut gf = std::mem::replace(&mut self.ws.gen_force, DVector::zeros(0));
        zero_small(&mut tau);
        zero_small(gf.as_mut_slice());
        for (t, x) in tau.iter_mut().zip(inputs.joint_torques) {
            *t += x;
        }
        let mut result = Ok(());
        // The per-muscle outputs, out of the workspace while the paths read the frames.
        let mut lengths = std::mem::take(&mut self.ws.muscle_length);
        let mut rates_out = std::mem::take(&mut self.ws.muscle_rates);
        let mut outputs = std::mem::take(&mut self.ws.muscles);
        let per_muscle = m.muscles.iter().zip(&self.muscle_anchors).zip(&self.muscle_consts).zip(ms.chunks_exact(3));
        let slots = lengths.iter_mut().zip(rates_out.iter_mut()).zip(outputs.iter_mut());
        for (i, ((((mu, anchors), consts), st), ((len_slot, rate_slot), out_slot))) in per_muscle.zip(slots).enumerate() {
            let geometric = !anchors.is_empty();
            let mut arms = [0.0; KEPT_ARMS];
            let terms = &self.muscle_arms[i][..];
            let l_mt = if geometric { self.ws.paths[i].length } else { polynomial_length_and_arms(mu.length_at_zero, terms, q, &mut arms) };
            let exc = inputs.excitations.get(i).copied().unwrap_or(0.0);
            let state = [st[0], st[1], st[2]];
            let evaluated = match (&mu.mtu, consts) {
                (MuscleModel::Sinew(mtu), Some(c)) => mtu.derivatives_with(c, exc, state, l_mt),
                (MuscleModel::Sinew(mtu), None) => mtu.derivatives_with(&mtu.constants(), exc, state, l_mt),
                (MuscleModel::OpenSim(os), _) => {
                    let v_mt = if geometric { self.ws.paths[i].speed } else { polynomial_speed(terms, &arms, q, u) };
                    os.evaluate(exc, state, l_mt, v_mt).map(|o| (os.rates(&o), o.outputs()))
                }
            };
            let ft = match evaluated {
                Ok((rates, out)) => {
                    *len_slot = l_mt;
                    *rate_slot = rates;
                    *out_slot = out;
                    out.tendon_force
                }
                Err(source) => {
                    result = Err(DynamicsError::Muscle { name: mu.name.clone(), source });
                    break;
                }
            };
            if !geometric {
                for (k, t) in terms.iter().enumerate() {
                    let r = arms.get(k).copied().unwrap_or_else(|| t.integral_and_arm(q).1);
                    tau[t.coord] += r * ft;
                }
            } else if ft != 0.0 {
                self.path_generalized_force(i, ft, gf.as_mut_slice());
            }
        }
        for p in &m.passive_moments {
            if let Some(c) = m.joints[p.joint].coord {
                tau[c] += p.law.moment(q[c], u[c]);
            }
        }
        if let Some(law) = &m.joint_limits {
            for j in &m.joints {
                if let (Some(c), Some((lo, hi))) = (j.coord, j.limits) {
                    tau[c] += limit_force(law, q[c], u[c], lo, hi);
                }
            }
        }
        self.ws.muscle_length = lengths;
        self.ws.muscle_rates = rates_out;
        self.ws.muscles = outputs;
        self.ws.joint_torque = tau;
        self.ws.gen_force = gf;
        result
    }

    /// Stage 2a: every geometric path at `(q, u)`, after stage 1 ([`Dynamics::update_path`]).
    pub(crate) fn update_paths(&mut self, q: &[f64], u: &[f64]) -> Result<(), DynamicsError> {
        for i in 0..self.model.muscles.len() {
            if !self.muscle_anchors[i].is_empty() {
                self.update_path(i, q, u)?;
            }
        }
        Ok(())
    }

    /// Musculotendon length of muscle `i` at `q` [m]: `l_mt(0) − Σ_j ∫_0^{q_j} r_j`,
    /// or a geometric path's after [`Dynamics::update_paths`].
    pub(crate) fn path_length(&self, i: usize, q: &[f64]) -> f64 {
        if self.muscle_anchors[i].is_empty() { polynomial_length(self.model, i, q) } else { self.ws.paths[i].length }
    }
}

/// Compliant joint stop (Hunt & Crossley 1975 form on the coordinate):
/// `Q = −k δⁿ (1 + 3/2 c δ̇)` past the upper limit, `+k δⁿ (1 + 3/2 c δ̇)` below
/// the lower one, `δ ≥ 0` the penetration, never pulling toward the stop.
pub fn limit_force(law: &sinew_model::LimitLaw, q: f64, qd: f64, lower: f64, upper: f64) -> f64 {
    let hc = |d: f64, dd: f64| (law.stiffness * d.powf(law.exponent) * (1.0 + 1.5 * law.dissipation * dd)).max(0.0);
    if q > upper {
        -hc(q - upper, qd)
    } else if q < lower {
        hc(lower - q, -qd)
    } else {
        0.0
    }
}

/// Musculotendon length of muscle `i` at coordinates `q` [m]:
/// `l_mt = l_mt(0) − Σ_j ∫_0^{q_j} r_j(φ) dφ`, or the length of its
/// geometric path `Σ_k |p_{k+1} − p_k|` (then this runs the kinematics; use
/// [`muscle_lengths`] for all muscles at once).
pub fn musculotendon_length(model: &Model, i: usize, q: &[f64]) -> f64 {
    if !model.muscles[i].path_points.is_empty() {
        return muscle_lengths(model, q)[i];
    }
    polynomial_length(model, i, q)
}

/// `l_mt(0) − Σ_j ∫_0^{q_j} r_j(φ) dφ` of a polynomial-path muscle [m].
fn polynomial_length(model: &Model, i: usize, q: &[f64]) -> f64 {
    let mu = &model.muscles[i];
    let mut l = mu.length_at_zero;
    for (j, arm) in &mu.moment_arms {
        if let Some(c) = model.joints[*j].coord {
            l -= arm.integral(q[c]);
        }
    }
    l
}

/// How many moment arms per muscle [`Dynamics::fwd_actuation`] keeps from the length
/// pass (the rest are evaluated again for the torque).
const KEPT_ARMS: usize = 4;

/// One polynomial moment arm `r(θ) = Σ c_n θⁿ` of a muscle on joint coordinate
/// `coord`, with the coefficients of its integral `∫_0^θ r = θ Σ c_n/(n + 1) θⁿ`
/// divided out once (bitwise the quotients that
/// `MomentArmPolynomial::integral_and_moment_arm` forms per call).
#[derive(Debug, Clone)]
pub(crate) struct ArmTerm {
    coord: usize,
    /// `(c_n, c_n/(n + 1))`, highest order first (Horner order).
    coefs: Vec<(f64, f64)>,
}

impl ArmTerm {
    /// The polynomial moment arms of muscle `i` on joints with a coordinate, in model order.
    pub(crate) fn of_muscle(model: &Model, i: usize) -> Vec<ArmTerm> {
        let mu = &model.muscles[i];
        mu.moment_arms
            .iter()
            .filter_map(|(j, arm)| {
                let coord = model.joints[*j].coord?;
                let coefs = arm.coefficients.iter().enumerate().rev().map(|(n, &c)| (c, c / (n as f64 + 1.0))).collect();
                Some(ArmTerm { coord, coefs })
            })
            .collect()
    }

    /// `(∫_0^θ r dφ, r(θ))` at `θ = q[coord]`, by the recurrences of
    /// `integral_and_moment_arm` (bitwise its values).
    #[inline]
    fn integral_and_arm(&self, q: &[f64]) -> (f64, f64) {
        let theta = q[self.coord];
        let (mut int, mut arm) = (0.0, 0.0);
        for &(c, ci) in &self.coefs {
            int = int * theta + ci;
            arm = arm * theta + c;
        }
        (theta * int, arm)
    }
}

/// Lengthening speed of a polynomial-path muscle with moment arms `terms` [m/s]:
/// `dl_mt/dt = −Σ_k r_k(q) u_k` (the arms of the first [`KEPT_ARMS`] from `arms`, the rest
/// evaluated again).
fn polynomial_speed(terms: &[ArmTerm], arms: &[f64], q: &[f64], u: &[f64]) -> f64 {
    let mut v = 0.0;
    for (k, t) in terms.iter().enumerate() {
        let r = arms.get(k).copied().unwrap_or_else(|| t.integral_and_arm(q).1);
        v -= r * u[t.coord];
    }
    v
}

/// [`polynomial_length`] (bitwise) of a muscle with moment arms `terms`, also
/// writing `r_k(q)` of its `k`-th to `arms[k]` where `arms` has room (the length
/// integral and the arm share the powers of `q_j`).
fn polynomial_length_and_arms(length_at_zero: f64, terms: &[ArmTerm], q: &[f64], arms: &mut [f64]) -> f64 {
    let mut l = length_at_zero;
    for (k, t) in terms.iter().enumerate() {
        let (int, r) = t.integral_and_arm(q);
        l -= int;
        if let Some(slot) = arms.get_mut(k) {
            *slot = r;
        }
    }
    l
}

/// Musculotendon lengths of every muscle at generalized coordinates `q` [m]
/// (NaN for every geometric path if one cannot be wrapped: see [`try_muscle_lengths`]).
pub fn muscle_lengths(model: &Model, q: &[f64]) -> Vec<f64> {
    try_muscle_lengths(model, q).unwrap_or_else(|_| {
        (0..model.muscles.len()).map(|i| if model.muscles[i].path_points.is_empty() { polynomial_length(model, i, q) } else { f64::NAN }).collect()
    })
}

/// Musculotendon lengths of every muscle at generalized coordinates `q` [m].
/// Errors: a path point inside a wrap surface ([`DynamicsError::Wrap`]).
pub fn try_muscle_lengths(model: &Model, q: &[f64]) -> Result<Vec<f64>, DynamicsError> {
    let mut d = Dynamics::new(model);
    let u = vec![0.0; model.n_coords];
    d.fwd_kinematics(q, &u);
    d.update_paths(q, &u)?;
    Ok((0..model.muscles.len()).map(|i| d.path_length(i, q)).collect())
}

/// Build the ODE state `[q, u, muscle states]` from coordinates, speeds and
/// initial activations. sinew's own muscles start with the fiber in static equilibrium
/// (`ẋ = 0`, tendon force = fiber force along the tendon) at its length; an OpenSim class
/// as OpenSim's `Model::equilibrateMuscles` leaves it
/// ([`sinew_muscle::opensim::OpenSimMuscle::equilibrium_state`]: Thelen and Millard the
/// static fiber equilibrium, DeGroote its tendon-force equilibrium at the path's
/// lengthening speed).
pub fn initial_state(model: &Model, q: &[f64], u: &[f64], activations: &[f64]) -> Result<Vec<f64>, DynamicsError> {
    FiberEquilibria::new(model).state(q, u, activations)
}

/// [`initial_state`] evaluated again and again at nearby configurations (the Newton
/// iterations and finite differences of the initial flex solvers in [`linearize`]): one
/// kinematics workspace for the path lengths, and from the second call on each fiber is
/// warm-started at its previous equilibrium
/// ([`sinew_muscle::Musculotendon::equilibrium_state_near`], ~10 evaluations of the force
/// balance instead of a scan of up to 512). The first call is [`initial_state`] bitwise; later
/// ones agree with it to round-off.
pub(crate) struct FiberEquilibria<'a> {
    model: &'a Model,
    dynamics: Dynamics<'a>,
    /// Each muscle's projected fiber length at the previous call [m].
    hints: Vec<Option<f64>>,
}

impl<'a> FiberEquilibria<'a> {
    pub(crate) fn new(model: &'a Model) -> Self {
        FiberEquilibria {
            model,
            dynamics: Dynamics::new(model),
            hints: vec![None; model.muscles.len()],
        }
    }

    /// The state `[q, u, muscle states]` (see [`initial_state`]).
    pub(crate) fn state(&mut self, q: &[f64], u: &[f64], activations: &[f64]) -> Result<Vec<f64>, DynamicsError> {
        let model = self.model;
        let n = model.n_coords;
        if q.len() != n || u.len() != n || activations.len() != model.muscles.len() {
            return Err(DynamicsError::StateLength { expected: n, found: q.len() });
        }
        let mut y = Vec::with_capacity(model.n_states());
        y.extend_from_slice(q);
        y.extend_from_slice(u);
        // All lengths (and speeds) in one kinematics pass (geometric paths need the frames).
        self.dynamics.fwd_kinematics(q, u);
        self.dynamics.update_paths(q, u)?;
        for (i, mu) in model.muscles.iter().enumerate() {
            let l_mt = self.dynamics.path_length(i, q);
            let s = match &mu.mtu {
                MuscleModel::Sinew(mtu) => self.sinew_fiber(i, mtu, activations[i], l_mt)?,
                MuscleModel::OpenSim(os) => {
                    let v_mt = if self.dynamics.muscle_anchors[i].is_empty() {
                        polynomial_speed(&self.dynamics.muscle_arms[i], &[], q, u)
                    } else {
                        self.dynamics.ws.paths[i].speed
                    };
                    os.equilibrium_state(activations[i], l_mt, v_mt).map_err(|source| DynamicsError::Muscle { name: mu.name.clone(), source })?
                }
            };
            y.extend_from_slice(&s);
        }
        Ok(y)
    }
}

impl FiberEquilibria<'_> {
    /// sinew's own fiber in static equilibrium at `l_mt` (warm-started from the previous
    /// call's fiber); a slack musculotendon, which has no unique equilibrium, starts with the
    /// tendon just at slack length and the fiber taking up the rest.
    fn sinew_fiber(&mut self, i: usize, mtu: &sinew_muscle::Musculotendon, activation: f64, l_mt: f64) -> Result<[f64; 3], DynamicsError> {
        let found = match self.hints[i] {
            Some(h) => mtu.equilibrium_state_near(activation, l_mt, h),
            None => mtu.equilibrium_state(activation, l_mt),
        };
        let s = match found {
            Ok(s) => s,
            Err(sinew_muscle::MuscleError::NoEquilibrium { .. }) if l_mt > mtu.tendon.slack_length => {
                [activation, l_mt - mtu.tendon.slack_length, 0.0]
            }
            Err(source) => return Err(DynamicsError::Muscle { name: self.model.muscles[i].name.clone(), source }),
        };
        self.hints[i] = Some(s[1]);
        Ok(s)
    }
}
