//! Linearized equations of motion about a configuration (modes).
//!
//! About a state `y0 = [q0, u = 0, muscle states s0]`, the equations
//! `M(q) u̇ = f(q, u, s)` linearize to
//!
//! `M(q0) δu̇ + C δu + K δq = f(q0, 0, s0)`,  `K = −∂f/∂q`, `C = −∂f/∂u`,
//!
//! with the muscle states held at `s0` (their tendons then act as springs
//! through `l_mt(q)`; the fibers do not move). `K` and `C` come from central
//! finite differences of [`Dynamics::mass_and_forcing`], one step per
//! coordinate scaled by [`crate::characteristic_scales`]; a second pass with
//! twice the step estimates their truncation error (Richardson), which sets
//! the tolerance below which an eigenvalue counts as zero.
//!
//! [`modes`] solves `K_s φ = ω² M φ` with the symmetric part `K_s` of `K`
//! (Cholesky `M = L Lᵀ`, then nalgebra's symmetric eigensolver on
//! `L⁻¹ K_s L⁻ᵀ`): `ω² > 0` oscillates at `ω`, `ω² < 0` is unstable with
//! growth rate `√(−ω²)`, `|ω²|` within the error is neutral (a free joint
//! without stiffness). Modal damping ratios `ζ_k = φ_kᵀ C φ_k / (2 ω_k)`
//! (mass-normalized `φ`) neglect the coupling of modes by `C`.
//!
//! A configuration that is not an equilibrium (`f(q0, 0, s0) ≠ 0` in the free
//! coordinates) still linearizes, but the result is only the local tangent of
//! a motion that has already begun: [`Linearization::out_of_equilibrium`]
//! lists the coordinates whose residual force is not negligible.

use nalgebra::{DMatrix, DVector, SymmetricEigen};
use sinew_model::Model;

use crate::{Dynamics, DynamicsError, Inputs};

/// Relative finite-difference step, times the coordinate's characteristic
/// scale (≈ ε^{1/3}, the optimum of a central difference).
const REL_STEP: f64 = 1e-5;
/// A residual force counts as zero below this fraction of the force a
/// characteristic displacement of every coordinate produces (`Σ_j |K_ij| s_j`).
const RESIDUAL_REL_TOL: f64 = 1e-6;

/// Errors of [`linearize`] and [`modes`].
#[derive(Debug, thiserror::Error)]
pub enum LinearizeError {
    /// The state vector has the wrong length.
    #[error("state vector has length {found}, expected {expected}")]
    StateLength {
        /// Expected length.
        expected: usize,
        /// Found length.
        found: usize,
    },
    /// A locked coordinate index is out of range.
    #[error("locked coordinate {index} is out of range (the model has {n} coordinates)")]
    CoordinateOutOfRange {
        /// The index given.
        index: usize,
        /// Number of coordinates.
        n: usize,
    },
    /// Every coordinate is locked.
    #[error("every coordinate is locked: nothing to linearize")]
    NoFreeCoordinates,
    /// The mass matrix of the free coordinates is not positive definite.
    #[error("the mass matrix of the free coordinates is not positive definite")]
    SingularMass,
    /// An evaluation of the equations failed.
    #[error("{0}")]
    Dynamics(#[from] DynamicsError),
    /// The Newton iteration of the initial flex deflection ([`static_flex`] for
    /// `flex: static`, [`quasi_static_flex`] for `flex: quasi_static`) did not
    /// converge: it ran out of iterations, diverged (an update above 10³ scales or
    /// not finite), or met a singular Jacobian.
    #[error(
        "initial flex deflection: Newton's method did not converge in {iterations} iterations \
         (largest update of a flex coordinate {residual:.3e} of its characteristic scale, \
         converged below {tolerance:.0e}); the loads may be past a buckling or limit point, \
         or too large for the bones' stiffness: check the loads (gravity, tip bodies, payloads, \
         excitations at t = 0) and the bones' stiffness, or start undeformed with `flex: zero`"
    )]
    NoStaticSolution {
        /// Iterations done, the failing one included.
        iterations: usize,
        /// The largest Newton update of the last iteration, each flex coordinate's
        /// |Δq| divided by its characteristic scale
        /// ([`crate::characteristic_scales`]); where the Jacobian was singular, the
        /// same measure of the diagonal estimate `|r_i / J_ii|` of the update.
        residual: f64,
        /// The convergence threshold of that ratio (`1e-10`).
        tolerance: f64,
    },
}

/// The static deflection of every flexible link with the joints held at
/// their coordinates in `y0`: the flex coordinates that solve
/// `f_flex(q, u = 0) = 0` (elastic forces balance gravity, muscle and
/// external loads; Kane's equations of the flex speeds at rest), by
/// [`flex_newton`] with each muscle's fiber re-equilibrated at the deflected
/// path length. Returns `y0` with the flex coordinates and muscle states
/// replaced; speeds are kept.
pub fn static_flex(model: &Model, y0: &[f64], inputs: Inputs<'_>) -> Result<Vec<f64>, LinearizeError> {
    let n = model.n_coords;
    if y0.len() != model.n_states() {
        return Err(LinearizeError::StateLength { expected: model.n_states(), found: y0.len() });
    }
    if n == model.n_joint_coords {
        return Ok(y0.to_vec());
    }
    let q = flex_newton(model, y0, inputs, &vec![0.0; n], FlexBalance::Forces)?;
    let activations: Vec<f64> = (0..model.muscles.len()).map(|i| y0[2 * n + 3 * i]).collect();
    let mut out = crate::initial_state(model, &q, &y0[n..2 * n], &activations)?;
    out[n..2 * n].copy_from_slice(&y0[n..2 * n]);
    Ok(out)
}

/// The quasi-static deflection of every flexible link with the joints free: the flex
/// coordinates at which the flex accelerations vanish, `u̇_flex(q, u) = 0`, at the joint
/// coordinates and speeds of `y0` (flex speeds set to 0) and the given inputs (drives
/// included: a driven joint moves with its prescribed acceleration).
///
/// Where the joints are not in equilibrium (a free elbow whose muscles do not balance the
/// load, a limb released from rest) the joints accelerate at t = 0, and the bones' inertial
/// (d'Alembert) loads from that acceleration bend them too. The held-joint deflection of
/// [`static_flex`] ignores those loads, so a run started from it begins with the bones out
/// of balance and rings in its high joint–bending modes; from this state those modes start
/// at rest, and the bones follow the motion from the first step. With the joints in
/// equilibrium (and `u = 0`) it is [`static_flex`]'s state.
///
/// Solved by [`flex_newton`], each muscle's fiber re-equilibrated at the deflected path
/// length. Returns `y0` with the flex coordinates and muscle states replaced, flex speeds 0.
pub fn quasi_static_flex(model: &Model, y0: &[f64], inputs: Inputs<'_>) -> Result<Vec<f64>, LinearizeError> {
    let n = model.n_coords;
    let nj = model.n_joint_coords;
    if y0.len() != model.n_states() {
        return Err(LinearizeError::StateLength { expected: model.n_states(), found: y0.len() });
    }
    if n == nj {
        return Ok(y0.to_vec());
    }
    let mut u = y0[n..2 * n].to_vec();
    u[nj..].iter_mut().for_each(|v| *v = 0.0);
    let q = flex_newton(model, y0, inputs, &u, FlexBalance::Accelerations)?;
    let activations: Vec<f64> = (0..model.muscles.len()).map(|i| y0[2 * n + 3 * i]).collect();
    let mut out = crate::initial_state(model, &q, &u, &activations)?;
    out[n..2 * n].copy_from_slice(&u);
    Ok(out)
}

/// What [`flex_newton`] drives to zero.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum FlexBalance {
    /// The flex rows of the generalized forces `f` of `M u̇ = f` (joints held).
    Forces,
    /// The flex accelerations `u̇_flex` (joints free).
    Accelerations,
}

/// Newton's method for the flex coordinates `q_flex` at which the flex rows of `balance`
/// vanish, at the joint coordinates of `y0`, speeds `u`, `y0`'s activations, each fiber
/// re-equilibrated at the deflected path length ([`crate::initial_state`], warm-started from
/// the previous evaluation's fibers by `crate::actuation::FiberEquilibria`). The Jacobian
/// `∂r/∂q_flex` is by forward differences through that re-equilibration (step `1e-7` of each
/// coordinate's [`crate::characteristic_scales`] value): the fibers' series compliance
/// softens the tendons' pull on the bones, and a Jacobian that holds the fibers is too stiff
/// for the iteration to converge. The factorisation is kept while each step contracts the
/// residual at least 2× (measured in displacement units, `r_i / J_ii` per scale); a step
/// that does not reduce it is halved (at most 10 times). Converged when every update is below
/// `1e-10` of its coordinate's scale (at most 100 iterations, else
/// [`LinearizeError::NoStaticSolution`]). Returns `q` (all coordinates).
fn flex_newton(model: &Model, y0: &[f64], inputs: Inputs<'_>, u: &[f64], balance: FlexBalance) -> Result<Vec<f64>, LinearizeError> {
    let n = model.n_coords;
    let nj = model.n_joint_coords;
    let nf = n - nj;
    let activations: Vec<f64> = (0..model.muscles.len()).map(|i| y0[2 * n + 3 * i]).collect();
    let scales = crate::characteristic_scales(model);
    let mut dynamics = Dynamics::new(model);
    let mut dydt = vec![0.0; model.n_states()];
    let mut fibers = crate::actuation::FiberEquilibria::new(model);
    let mut residual = |q: &[f64], dynamics: &mut Dynamics<'_>| -> Result<DVector<f64>, LinearizeError> {
        let y = fibers.state(q, u, &activations)?;
        Ok(match balance {
            FlexBalance::Forces => {
                let (_, f) = dynamics.mass_and_forcing(&y, inputs)?;
                DVector::from_column_slice(&f.as_slice()[nj..n])
            }
            FlexBalance::Accelerations => {
                dynamics.derivatives(&y, inputs, &mut dydt)?;
                DVector::from_column_slice(&dydt[n + nj..2 * n])
            }
        })
    };
    let mut q = y0[..n].to_vec();
    let mut r = residual(&q, &mut dynamics)?;
    // Residual in displacement units: r_i / J_ii, per characteristic scale.
    let mut weight: Vec<f64> = Vec::new();
    let norm = |r: &DVector<f64>, w: &[f64]| r.iter().zip(w).map(|(r, w)| (r * w).abs()).fold(0.0, f64::max);
    const MAX_ITER: usize = 100;
    let mut worst = f64::INFINITY;
    let mut lu: Option<nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>> = None;
    let fail = |it: usize, residual: f64| LinearizeError::NoStaticSolution { iterations: it, residual, tolerance: 1e-10 };
    for it in 0..MAX_ITER {
        let lu_now = match lu.take() {
            Some(lu) => lu,
            None => {
                let mut j = DMatrix::zeros(nf, nf);
                let mut qp = q.clone();
                for a in 0..nf {
                    let c = nj + a;
                    qp[c] = q[c] + 1e-7 * scales[c];
                    let h = qp[c] - q[c];
                    let rp = residual(&qp, &mut dynamics)?;
                    j.set_column(a, &((rp - &r) / h));
                    qp[c] = q[c];
                }
                if weight.is_empty() {
                    weight = (0..nf).map(|a| 1.0 / (j[(a, a)].abs().max(f64::MIN_POSITIVE) * scales[nj + a])).collect();
                }
                j.lu()
            }
        };
        let Some(dq) = lu_now.solve(&r) else { return Err(fail(it + 1, norm(&r, &weight))) };
        let r0 = norm(&r, &weight);
        let mut step = 1.0;
        let (qn, rn) = loop {
            let mut qn = q.clone();
            for a in 0..nf {
                qn[nj + a] -= step * dq[a];
            }
            let rn = residual(&qn, &mut dynamics)?;
            if norm(&rn, &weight) <= r0 || step < 1e-3 {
                break (qn, rn);
            }
            step *= 0.5;
        };
        worst = (0..nf).map(|a| (step * dq[a]).abs() / scales[nj + a]).fold(0.0, f64::max);
        if (0..nf).any(|a| !qn[nj + a].is_finite()) || worst > 1e3 {
            return Err(fail(it + 1, worst));
        }
        if step == 1.0 && norm(&rn, &weight) <= 0.5 * r0 {
            lu = Some(lu_now);
        }
        q = qn;
        r = rn;
        if worst <= 1e-10 {
            return Ok(q);
        }
    }
    Err(fail(MAX_ITER, worst))
}

/// The linearized equations `M δq̈ + C δq̇ + K δq = r` in the free coordinates.
#[derive(Debug, Clone)]
pub struct Linearization {
    /// Indices in `q` of the free coordinates, ascending: row/column `i` of
    /// every matrix here belongs to coordinate `free[i]`.
    pub free: Vec<usize>,
    /// Indices in `q` of the coordinates held fixed, ascending.
    pub locked: Vec<usize>,
    /// The configuration `q0` (every coordinate).
    pub q0: Vec<f64>,
    /// Mass matrix `M(q0)` of the free coordinates.
    pub mass: DMatrix<f64>,
    /// Stiffness `K = −∂f/∂q` (not necessarily symmetric).
    pub stiffness: DMatrix<f64>,
    /// Damping `C = −∂f/∂u` at `u = 0`.
    pub damping: DMatrix<f64>,
    /// Estimated absolute error of each entry of `K` (Richardson estimate of
    /// the truncation error plus a round-off bound).
    pub stiffness_error: DMatrix<f64>,
    /// Residual `f(q0, 0, s0)` in the free coordinates [N or N m]: zero at an equilibrium.
    pub residual: DVector<f64>,
    /// Per free coordinate, the residual below which it counts as zero.
    pub residual_tolerance: DVector<f64>,
    /// Finite-difference step per free coordinate (`q` units).
    pub steps: Vec<f64>,
    /// Whether `y0` had non-zero speeds (they were set to zero).
    pub speeds_ignored: bool,
}

impl Linearization {
    /// Free coordinates whose residual force exceeds its tolerance, as
    /// `(coordinate index in q, residual)`: empty at an equilibrium.
    pub fn out_of_equilibrium(&self) -> Vec<(usize, f64)> {
        (0..self.free.len())
            .filter(|&i| self.residual[i].abs() > self.residual_tolerance[i])
            .map(|i| (self.free[i], self.residual[i]))
            .collect()
    }

    /// Euclidean norm of the residual.
    pub fn residual_norm(&self) -> f64 {
        self.residual.norm()
    }

    /// `‖K − Kᵀ‖_F / ‖K‖_F` (0 for a zero `K`): round-off for conservative
    /// forces; non-conservative ones (follower loads, friction) make it large,
    /// and [`modes`] then uses only the symmetric part.
    pub fn asymmetry(&self) -> f64 {
        let k = &self.stiffness;
        let norm = k.norm();
        if norm == 0.0 { 0.0 } else { (k - k.transpose()).norm() / norm }
    }
}

/// Linearize about `y0` (its speeds are replaced by zero; its muscle states
/// are held) with the coordinates `locked` (indices in `q`) held fixed,
/// without inputs.
pub fn linearize(model: &Model, y0: &[f64], locked: &[usize]) -> Result<Linearization, LinearizeError> {
    linearize_with(model, y0, locked, Inputs::default())
}

/// [`linearize`] with inputs: constant joint torques enter the residual
/// only; excitations do not enter `f` (they drive the held activations);
/// prescribed motions should be given as locked coordinates instead.
pub fn linearize_with(model: &Model, y0: &[f64], locked: &[usize], inputs: Inputs<'_>) -> Result<Linearization, LinearizeError> {
    let n = model.n_coords;
    if y0.len() != model.n_states() {
        return Err(LinearizeError::StateLength { expected: model.n_states(), found: y0.len() });
    }
    if let Some(&index) = locked.iter().find(|&&c| c >= n) {
        return Err(LinearizeError::CoordinateOutOfRange { index, n });
    }
    let mut locked: Vec<usize> = locked.to_vec();
    locked.sort_unstable();
    locked.dedup();
    let free: Vec<usize> = (0..n).filter(|c| locked.binary_search(c).is_err()).collect();
    if free.is_empty() {
        return Err(LinearizeError::NoFreeCoordinates);
    }
    let nf = free.len();
    let scales = crate::characteristic_scales(model);
    let mut y = y0.to_vec();
    let speeds_ignored = y[n..2 * n].iter().any(|&v| v != 0.0);
    y[n..2 * n].iter_mut().for_each(|v| *v = 0.0);

    let mut dynamics = Dynamics::new(model);
    let (mass_full, f0) = dynamics.mass_and_forcing(&y, inputs)?;
    let pick = |v: &DVector<f64>| DVector::from_iterator(nf, free.iter().map(|&r| v[r]));
    let mass = DMatrix::from_fn(nf, nf, |a, b| mass_full[(free[a], free[b])]);

    // Column j of −∂f/∂y_k (k = offset + free[j]) by central differences with
    // step h and 2h; returns (derivative with h, Richardson error estimate + round-off bound).
    let mut column = |k: usize, h: f64| -> Result<(DVector<f64>, DVector<f64>), LinearizeError> {
        let mut eval = |d: f64| -> Result<DVector<f64>, LinearizeError> {
            let mut yp = y.clone();
            yp[k] += d;
            let (_, f) = dynamics.mass_and_forcing(&yp, inputs)?;
            Ok(pick(&f))
        };
        let (p1, m1, p2, m2) = (eval(h)?, eval(-h)?, eval(2.0 * h)?, eval(-2.0 * h)?);
        let d1 = (&p1 - &m1) / (-2.0 * h);
        let d2 = (&p2 - &m2) / (-4.0 * h);
        let roundoff = DVector::from_fn(nf, |i, _| {
            let mag = p1[i].abs().max(m1[i].abs()).max(p2[i].abs()).max(m2[i].abs());
            64.0 * f64::EPSILON * mag / h
        });
        let err = (&d2 - &d1).abs() / 3.0 + roundoff;
        Ok((d1, err))
    };

    let mut stiffness = DMatrix::zeros(nf, nf);
    let mut stiffness_error = DMatrix::zeros(nf, nf);
    let mut damping = DMatrix::zeros(nf, nf);
    let mut steps = Vec::with_capacity(nf);
    for (j, &c) in free.iter().enumerate() {
        let h = REL_STEP * scales[c];
        let (k, e) = column(c, h)?;
        stiffness.set_column(j, &k);
        stiffness_error.set_column(j, &e);
        steps.push(h);
        let (cd, _) = column(n + c, REL_STEP * scales[n + c])?;
        damping.set_column(j, &cd);
    }
    let residual = pick(&f0);
    let residual_tolerance = DVector::from_fn(nf, |i, _| {
        let force: f64 = (0..nf).map(|j| stiffness[(i, j)].abs() * scales[free[j]]).sum();
        (RESIDUAL_REL_TOL * force).max(1e-9)
    });
    Ok(Linearization {
        free,
        locked,
        q0: y[..n].to_vec(),
        mass,
        stiffness,
        damping,
        stiffness_error,
        residual,
        residual_tolerance,
        steps,
        speeds_ignored,
    })
}

/// What a mode does.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stability {
    /// `ω² > 0`: oscillates at `ω`.
    Oscillating,
    /// `ω² ≈ 0` within the finite-difference error: no restoring force
    /// (a free joint without stiffness, a rigid-body motion).
    Neutral,
    /// `ω² < 0`: grows like `e^{σ t}`, `σ = √(−ω²)` (an unstable equilibrium).
    Unstable,
}

/// Natural frequencies and mode shapes of a [`Linearization`], ascending in `ω²`
/// (unstable modes first).
#[derive(Debug, Clone)]
pub struct LinearModes {
    /// Eigenvalues `ω²` of `K_s φ = ω² M φ` [rad²/s²].
    pub omega_squared: Vec<f64>,
    /// What each mode does.
    pub stability: Vec<Stability>,
    /// Angular frequency `ω = √(ω²)` of oscillating modes, 0 otherwise [rad/s].
    pub frequencies: Vec<f64>,
    /// Growth rate `σ = √(−ω²)` of unstable modes, 0 otherwise [1/s].
    pub growth_rates: Vec<f64>,
    /// Modal damping ratio `φᵀ C φ / (2ω)` of oscillating modes.
    pub damping_ratios: Vec<Option<f64>>,
    /// Mode shapes as columns (free coordinates), mass-normalized
    /// (`φᵀ M φ = 1`); the sign makes the entry of largest `|φ_i| √M_ii` positive.
    pub shapes: DMatrix<f64>,
    /// Per mode (column) and free coordinate (row), its share of the mode's
    /// kinetic energy counting the diagonal of `M` only, `φ_i² M_ii / Σ_j φ_j² M_jj`
    /// (in [0, 1], each column sums to 1; the exact split `φ_i (M φ)_i` has
    /// signed cross terms that make it hard to read).
    pub energy_shares: DMatrix<f64>,
    /// `‖K − Kᵀ‖_F / ‖K‖_F` of the linearization (see [`Linearization::asymmetry`]).
    pub asymmetry: f64,
    /// `|ω²|` at or below this is neutral: the eigenvalue error bound from the
    /// estimated stiffness error, `‖L⁻¹ E L⁻ᵀ‖_F`, and 1e-12 of the largest `|ω²|`.
    pub zero_tolerance: f64,
}

impl LinearModes {
    /// Frequency `ω/2π` [Hz] of an oscillating mode, `None` otherwise or out of range.
    pub fn frequency_hz(&self, k: usize) -> Option<f64> {
        match self.stability.get(k)? {
            Stability::Oscillating => Some(self.frequencies[k] / (2.0 * std::f64::consts::PI)),
            _ => None,
        }
    }
}

/// Modes of the linearized system from the symmetric part of `K` against `M`.
///
/// # Errors
/// [`LinearizeError::SingularMass`] if `M` is not positive definite.
pub fn modes(lin: &Linearization) -> Result<LinearModes, LinearizeError> {
    let nf = lin.free.len();
    let m = (&lin.mass + lin.mass.transpose()) * 0.5;
    let ks = (&lin.stiffness + lin.stiffness.transpose()) * 0.5;
    let chol = m.clone().cholesky().ok_or(LinearizeError::SingularMass)?;
    let l = chol.l();
    // A = L⁻¹ X L⁻ᵀ for a symmetric X.
    let transform = |x: &DMatrix<f64>| -> Result<DMatrix<f64>, LinearizeError> {
        let y = l.solve_lower_triangular(x).ok_or(LinearizeError::SingularMass)?;
        let a = l.solve_lower_triangular(&y.transpose()).ok_or(LinearizeError::SingularMass)?;
        Ok((&a + a.transpose()) * 0.5)
    };
    let a = transform(&ks)?;
    let err = transform(&((&lin.stiffness_error + lin.stiffness_error.transpose()) * 0.5))?;
    let eig = SymmetricEigen::new(a);
    let mut order: Vec<usize> = (0..nf).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let zero_tolerance = err.norm().max(1e-12 * eig.eigenvalues.amax());
    let lt = l.transpose();
    let sqrt_m = DVector::from_fn(nf, |i, _| m[(i, i)].sqrt());
    let mut out = LinearModes {
        omega_squared: Vec::with_capacity(nf),
        stability: Vec::with_capacity(nf),
        frequencies: Vec::with_capacity(nf),
        growth_rates: Vec::with_capacity(nf),
        damping_ratios: Vec::with_capacity(nf),
        shapes: DMatrix::zeros(nf, nf),
        energy_shares: DMatrix::zeros(nf, nf),
        asymmetry: lin.asymmetry(),
        zero_tolerance,
    };
    for (k, &i) in order.iter().enumerate() {
        let lambda = eig.eigenvalues[i];
        let y = eig.eigenvectors.column(i).into_owned();
        let mut phi = lt.solve_upper_triangular(&y).ok_or(LinearizeError::SingularMass)?;
        if phi[phi.component_mul(&sqrt_m).iamax()] < 0.0 {
            phi = -phi;
        }
        let stability = if lambda > zero_tolerance {
            Stability::Oscillating
        } else if lambda < -zero_tolerance {
            Stability::Unstable
        } else {
            Stability::Neutral
        };
        let omega = if stability == Stability::Oscillating { lambda.sqrt() } else { 0.0 };
        out.omega_squared.push(lambda);
        out.stability.push(stability);
        out.frequencies.push(omega);
        out.growth_rates.push(if stability == Stability::Unstable { (-lambda).sqrt() } else { 0.0 });
        out.damping_ratios.push((stability == Stability::Oscillating).then(|| phi.dot(&(&lin.damping * &phi)) / (2.0 * omega)));
        let diag = phi.component_mul(&sqrt_m).map(|v| v * v);
        out.energy_shares.set_column(k, &(&diag / diag.sum()));
        out.shapes.set_column(k, &phi);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lin(mass: &[f64], stiffness: &[f64], damping: &[f64]) -> Linearization {
        let n = (mass.len() as f64).sqrt() as usize;
        Linearization {
            free: (0..n).collect(),
            locked: vec![],
            q0: vec![0.0; n],
            mass: DMatrix::from_row_slice(n, n, mass),
            stiffness: DMatrix::from_row_slice(n, n, stiffness),
            damping: DMatrix::from_row_slice(n, n, damping),
            stiffness_error: DMatrix::zeros(n, n),
            residual: DVector::zeros(n),
            residual_tolerance: DVector::from_element(n, 1e-9),
            steps: vec![1e-5; n],
            speeds_ignored: false,
        }
    }

    /// The non-convergence message says what its number is (an update per
    /// coordinate scale, against the 1e-10 threshold), the iterations, and what to try.
    #[test]
    fn no_static_solution_message() {
        let e = LinearizeError::NoStaticSolution { iterations: 100, residual: 3.25e-7, tolerance: 1e-10 };
        let msg = e.to_string();
        assert!(msg.starts_with("initial flex deflection: Newton's method did not converge in 100 iterations"), "{msg}");
        assert!(msg.contains("largest update of a flex coordinate 3.250e-7 of its characteristic scale, converged below 1e-10"), "{msg}");
        assert!(msg.contains("check the loads") && msg.contains("stiffness") && msg.ends_with("`flex: zero`"), "{msg}");
        assert!(!msg.contains("residual"), "{msg}");
    }

    /// Diagonal system: one oscillating (ω² = 4/2), one neutral, one unstable
    /// (ω² = −9/1); ζ = c/(2 m ω).
    #[test]
    fn classifies_and_normalizes() {
        let l = lin(&[2.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0], &[4.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -9.0], &[0.4, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        let m = modes(&l).unwrap();
        assert_eq!(m.stability, vec![Stability::Unstable, Stability::Neutral, Stability::Oscillating]);
        assert!((m.growth_rates[0] - 3.0).abs() < 1e-14);
        assert!((m.frequencies[2] - 2.0f64.sqrt()).abs() < 1e-14);
        let zeta = 0.4 / (2.0 * 2.0 * 2.0f64.sqrt());
        assert!((m.damping_ratios[2].unwrap() - zeta).abs() < 1e-14);
        assert!(m.damping_ratios[0].is_none() && m.damping_ratios[1].is_none());
        let g = m.shapes.transpose() * &l.mass * &m.shapes;
        assert!((g - DMatrix::<f64>::identity(3, 3)).amax() < 1e-14);
        for k in 0..3 {
            assert!((m.energy_shares.column(k).sum() - 1.0).abs() < 1e-14);
        }
    }

    /// A non-symmetric K is reported and only its symmetric part is used.
    #[test]
    fn asymmetry_is_reported() {
        let l = lin(&[1.0, 0.0, 0.0, 1.0], &[2.0, 1.0, 0.0, 2.0], &[0.0; 4]);
        let m = modes(&l).unwrap();
        assert!((m.asymmetry - (2.0f64).sqrt() / 3.0).abs() < 1e-14);
        assert!((m.omega_squared[0] - 1.5).abs() < 1e-14 && (m.omega_squared[1] - 2.5).abs() < 1e-14);
    }
}
