//! One OpenSim muscle of any of the three classes, as a state-space actuator with sinew's
//! three state slots per muscle ([`OpenSimMuscle`]).
//!
//! **State** `[a, s, 0]`: `a` the activation state (OpenSim's `activation`; the forces use
//! `clamp(a, a_min, 1)` for Thelen and Millard); `s` the class's second state — the fiber
//! length `l_m` \[m\] (`Thelen2003Muscle`, `Millard2012EquilibriumMuscle` with an elastic
//! tendon, OpenSim's `fiber_length`), the normalized tendon force `f_T` \[-\]
//! (`DeGrooteFregly2016Muscle` with an elastic tendon, OpenSim's `normalized_tendon_force`),
//! or unused (rigid tendon: 0, rate 0); the third slot is unused (0, rate 0). These classes
//! are massless: OpenSim has no counterpart of sinew's fiber mass (paper eq. 1.3).

use serde::{Deserialize, Serialize};

use super::degroote::DeGrooteFregly2016Muscle;
use super::millard::{Millard2012Muscle, MillardFormulation};
use super::thelen::Thelen2003Muscle;
use super::OpenSimMuscleState;
use crate::error::{MuscleError, finite};
use crate::musculotendon::MuscleOutputs;

/// An OpenSim muscle class with its parameters.
#[derive(Debug, Clone, PartialEq)]
pub enum OpenSimMuscle {
    /// `Thelen2003Muscle`.
    Thelen2003(Thelen2003Muscle),
    /// `Millard2012EquilibriumMuscle`.
    Millard2012(Box<Millard2012Muscle>),
    /// `DeGrooteFregly2016Muscle` (explicit tendon compliance dynamics).
    DeGroote2016(DeGrooteFregly2016Muscle),
}

/// What the second state slot of an [`OpenSimMuscle`] holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum SecondState {
    /// The fiber length `l_m` \[m\].
    FiberLength,
    /// The normalized tendon force `f_T = F_t/F_o` \[-\].
    NormalizedTendonForce,
    /// Nothing (rigid tendon): held at 0, rate 0.
    Unused,
}

impl OpenSimMuscle {
    /// OpenSim's class name.
    pub fn class_name(&self) -> &'static str {
        match self {
            OpenSimMuscle::Thelen2003(_) => "Thelen2003Muscle",
            OpenSimMuscle::Millard2012(_) => "Millard2012EquilibriumMuscle",
            OpenSimMuscle::DeGroote2016(_) => "DeGrooteFregly2016Muscle",
        }
    }

    /// `(F_o [N], l_o [m], l_ts [m])`.
    pub fn sizes(&self) -> (f64, f64, f64) {
        match self {
            OpenSimMuscle::Thelen2003(m) => (m.params.max_isometric_force, m.params.optimal_fiber_length, m.params.tendon_slack_length),
            OpenSimMuscle::Millard2012(m) => (m.params.max_isometric_force, m.params.optimal_fiber_length, m.params.tendon_slack_length),
            OpenSimMuscle::DeGroote2016(m) => (m.params.max_isometric_force, m.params.optimal_fiber_length, m.params.tendon_slack_length),
        }
    }

    /// What the second state slot holds.
    pub fn second_state(&self) -> SecondState {
        match self {
            OpenSimMuscle::Thelen2003(_) => SecondState::FiberLength,
            OpenSimMuscle::Millard2012(m) if m.formulation == MillardFormulation::RigidTendon => SecondState::Unused,
            OpenSimMuscle::Millard2012(_) => SecondState::FiberLength,
            OpenSimMuscle::DeGroote2016(m) if m.ignore_tendon_compliance => SecondState::Unused,
            OpenSimMuscle::DeGroote2016(_) => SecondState::NormalizedTendonForce,
        }
    }

    /// Everything the class computes at excitation `u`, state `[a, s, _]`, musculotendon
    /// length `l_mt` \[m\] and lengthening speed `v_mt` \[m/s\] (the class's `state`).
    pub fn evaluate(&self, excitation: f64, state: [f64; 3], l_mt: f64, v_mt: f64) -> Result<OpenSimMuscleState, MuscleError> {
        let [a, s, _] = state;
        match self {
            OpenSimMuscle::Thelen2003(m) => m.state(excitation, a, s, l_mt, v_mt),
            OpenSimMuscle::Millard2012(m) => m.state(excitation, a, s, l_mt, v_mt),
            OpenSimMuscle::DeGroote2016(m) => m.state(excitation, a, s, l_mt, v_mt),
        }
    }

    /// The state rates `[da/dt, ds/dt, 0]` of an evaluation `out` of this muscle.
    pub fn rates(&self, out: &OpenSimMuscleState) -> [f64; 3] {
        let ds = match self.second_state() {
            SecondState::FiberLength => out.fiber_length_derivative,
            SecondState::NormalizedTendonForce => out.normalized_tendon_force_derivative,
            SecondState::Unused => 0.0,
        };
        [out.activation_derivative, ds, 0.0]
    }

    /// The initial state at activation `a`, musculotendon length `l_mt` \[m\] and lengthening
    /// speed `v_mt` \[m/s\] as OpenSim's `Model::equilibrateMuscles` sets it: Thelen and
    /// Millard the static equilibrium fiber length (their `equilibrium`, which ignores
    /// `v_mt` as OpenSim does), DeGroote the normalized tendon force of its
    /// `computeInitialFiberEquilibrium` (with `v_mt`); a rigid tendon has no second state.
    pub fn equilibrium_state(&self, activation: f64, l_mt: f64, v_mt: f64) -> Result<[f64; 3], MuscleError> {
        finite("activation", activation)?;
        let s = match (self, self.second_state()) {
            (_, SecondState::Unused) => 0.0,
            (OpenSimMuscle::Thelen2003(m), _) => m.equilibrium(activation, l_mt)?.fiber_length,
            (OpenSimMuscle::Millard2012(m), _) => m.equilibrium(activation, l_mt)?.fiber_length,
            (OpenSimMuscle::DeGroote2016(m), _) => m.equilibrium_normalized_tendon_force(activation, l_mt, v_mt)?,
        };
        Ok([activation, s, 0.0])
    }

    /// The activation state at which `da/dt = 0` under a constant excitation `u`:
    /// `clamp(u, a_min, 1)` for the first-order dynamics (Thelen, Millard; below `a_min` the
    /// clamped activation the forces see is `a_min`), `u` for DeGroote's.
    pub fn steady_state_activation(&self, excitation: f64) -> f64 {
        match self {
            OpenSimMuscle::Thelen2003(m) => m.activation.clamp(excitation),
            OpenSimMuscle::Millard2012(m) => m.activation.clamp(excitation),
            OpenSimMuscle::DeGroote2016(_) => excitation,
        }
    }

    /// `∂(da/dt)/∂u` at excitation `u` and activation state `a` \[1/s\]: `1/τ` of the
    /// first-order dynamics (`τ` by the branch `u > â`); for DeGroote's,
    /// `[(f + ½)/(τ_a z) + (½ − f) z/τ_d] + f'(u) (1/(τ_a z) − z/τ_d)(u − a)` with
    /// `f' = ½ b (1 − tanh²(b (u − a)))`.
    pub fn activation_excitation_derivative(&self, excitation: f64, activation: f64) -> f64 {
        let first_order = |act: &super::activation::FirstOrderActivation| {
            let a = act.clamp(activation);
            let tau = if excitation > a {
                act.activation_time_constant * (0.5 + 1.5 * a)
            } else {
                act.deactivation_time_constant / (0.5 + 1.5 * a)
            };
            1.0 / tau
        };
        match self {
            OpenSimMuscle::Thelen2003(m) => first_order(&m.activation),
            OpenSimMuscle::Millard2012(m) => first_order(&m.activation),
            OpenSimMuscle::DeGroote2016(m) => {
                let act = m.params.activation();
                let z = 0.5 + 1.5 * activation;
                let (ta, td) = (1.0 / (act.activation_time_constant * z), z / act.deactivation_time_constant);
                let t = (act.activation_dynamics_smoothing * (excitation - activation)).tanh();
                let f = 0.5 * t;
                let df = 0.5 * act.activation_dynamics_smoothing * (1.0 - t * t);
                ta * (f + 0.5) + td * (0.5 - f) + df * (ta - td) * (excitation - activation)
            }
        }
    }

    /// `(tendon, fiber)` elastic energies \[J\] at state `[a, s, _]` and musculotendon length
    /// `l_mt` \[m\], both `∫ F dl` of the curves the forces use, so that `dU/dl` is the
    /// elastic force exactly: Thelen `F_o l_ts ∫_0^ε f_SE` and `F_o l_o ∫_1^{l̃} f_PE`
    /// (the intended normalized argument, not OpenSim's reported `getFiberPotentialEnergy`,
    /// which passes metres and is 0 for fibers under 1 m); Millard the exact integrals of its
    /// Bézier curves (OpenSim reports a spline fit to them, within ~5e-5 of the scale);
    /// DeGroote OpenSim's closed forms (tendon 0 with a rigid tendon).
    pub fn elastic_energy(&self, state: [f64; 3], l_mt: f64) -> Result<(f64, f64), MuscleError> {
        finite("musculotendon_length", l_mt)?;
        let s = state[1];
        match self {
            OpenSimMuscle::Thelen2003(m) => {
                let p = &m.params;
                let lce = m.pennation.clamp_fiber_length(finite("fiber_length", s)?);
                let tl = l_mt - lce * m.pennation.pennation_angle(lce).cos();
                Ok((p.tendon_potential_energy(tl / p.tendon_slack_length - 1.0), p.fiber_potential_energy(lce / p.optimal_fiber_length)))
            }
            OpenSimMuscle::Millard2012(m) => {
                let p = &m.params;
                let rigid = m.formulation == MillardFormulation::RigidTendon;
                let lce = if rigid {
                    m.clamp_fiber_length(m.pennation.fiber_length(l_mt, p.tendon_slack_length))
                } else {
                    m.clamp_fiber_length(finite("fiber_length", s)?)
                };
                let fiso = p.max_isometric_force;
                let fiber = m.fiber_force_length.integral_exact(lce / p.optimal_fiber_length) * p.optimal_fiber_length * fiso;
                let tendon = if rigid {
                    0.0
                } else {
                    let tl = l_mt - lce * m.pennation.pennation_angle(lce).cos();
                    m.tendon_force_length.integral_exact(tl / p.tendon_slack_length) * p.tendon_slack_length * fiso
                };
                Ok((tendon, fiber))
            }
            OpenSimMuscle::DeGroote2016(m) => {
                let out = m.state(0.0, 1.0, s, l_mt, 0.0)?;
                Ok((out.tendon_potential_energy, out.fiber_potential_energy))
            }
        }
    }
}

impl OpenSimMuscleState {
    /// The fields of sinew's [`MuscleOutputs`] from an OpenSim evaluation: activation
    /// (`getActivation`), tendon force,
    /// length and strain, fiber length and velocity, pennation, active force
    /// (`getActiveFiberForce`), passive force (`getPassiveFiberElasticForce`), damping force
    /// (`getPassiveFiberDampingForce`) and fiber force along the tendon.
    pub fn outputs(&self) -> MuscleOutputs {
        MuscleOutputs {
            activation: self.activation,
            tendon_force: self.tendon_force,
            tendon_length: self.tendon_length,
            tendon_strain: self.tendon_strain,
            fiber_length: self.fiber_length,
            fiber_velocity: self.fiber_velocity,
            pennation_angle: self.pennation_angle,
            active_force: self.active_fiber_force,
            passive_force: self.passive_fiber_elastic_force,
            damping_force: self.passive_fiber_damping_force,
            fiber_force_along_tendon: self.fiber_force_along_tendon,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::opensim::thelen::{Thelen2003Muscle, ThelenParams};

    /// A Thelen muscle (OpenSim's defaults, a_min = 0.01) whose activation state an
    /// integrator carried below a_min or above 1 reports, and computes its forces with,
    /// `clamp(a, a_min, 1)` exactly, as OpenSim's `getActivation` (the evaluation at the
    /// clamped value is bitwise the same); in range the state is used as given.
    #[test]
    fn reported_activation_is_the_clamped_one() {
        let m = OpenSimMuscle::Thelen2003(Thelen2003Muscle::new(ThelenParams::default()).unwrap());
        let (l_m, l_mt) = (0.1, 0.1 + 0.2 * 1.01);
        let at = |a: f64| m.evaluate(0.2, [a, l_m, 0.0], l_mt, 0.0).unwrap();
        for (a, clamped) in [(0.001, 0.01), (-1e-9, 0.01), (1.0 + 1e-9, 1.0), (0.3, 0.3)] {
            let (o, c) = (at(a).outputs(), at(clamped).outputs());
            assert_eq!(o.activation, clamped, "a = {a}");
            assert_eq!(o.active_force.to_bits(), c.active_force.to_bits(), "a = {a}");
            assert_eq!(o.fiber_force_along_tendon.to_bits(), c.fiber_force_along_tendon.to_bits(), "a = {a}");
        }
    }
}
