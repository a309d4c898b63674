//! The stiff part of `∂F/∂y`, for the implicit integrator's Newton iteration.
//!
//! An implicit step solves `y − hγ F(y) = r` by Newton's method with an iteration matrix
//! `I − hγ J`. The converged `y` depends on `F` alone; `J` only sets how fast Newton gets
//! there, with a contraction factor of about `‖(I − hγJ)⁻¹ hγ (∂F/∂y − J)‖`. So `J` must hold
//! the terms that are large against `1/(hγ)` — the stiff ones — and may drop the rest
//! (Hairer & Wanner, *Solving ODEs II*, §IV.8, "approximate Jacobians"; the same reasoning as
//! SUNDIALS' user-supplied approximate Jacobians).
//!
//! With the state `y = (q, u, x)` (coordinates, speeds, muscle states), `q̇ = u`,
//! `M(q) u̇ = f(q, u, x)` and `ẋ = g(x, l_mt(q))`, [`Dynamics::stiff_jacobian`] forms
//!
//! * the columns of the **joint** coordinates and speeds exactly, by one-sided differences of
//!   the whole rhs (a handful of columns: the ones where gravity, Coriolis, `∂M/∂q` and the
//!   muscles' moment-arm variation act on links of small inertia — forearm rotation has
//!   ~1e-3 kg m², so a path's `F_t ∂ρ/∂θ` of tens of N m/rad is stiff there);
//! * the columns of the **bones' flexible coordinates and speeds** from their stiff terms:
//!   `∂q̇/∂u = 1`; `∂u̇/∂(q, u) ≈ M⁻¹ ∂f/∂(q, u)` with `M` and its factor at the base state and
//!   in `∂f` the elastic and damping forces `−K`, `−C` (linear: exact) and every muscle's
//!   tension through its path, `ρ (∂F_t/∂l_mt)(∂l_mt/∂q) = −(∂F_t/∂l_mt) ρ ρᵀ` with
//!   `ρ = −∂l_mt/∂q` its generalized moment arm (rank one per muscle: the tendon stiffness);
//!   the muscle rows `∂ẋ/∂q = (∂g/∂l_mt)(−ρᵀ)` (exact; muscle rates do not depend on `u`);
//! * the columns of the **muscle states** exactly: `∂u̇/∂x = M⁻¹ ρ ∂F_t/∂x`, `∂ẋ/∂x`, from
//!   central differences of the muscle model alone.
//!
//! Dropped, in the flexible columns only: the inertial terms (`∂M/∂q u̇`, centrifugal,
//! Coriolis), gravity, geometric stiffening and the paths' curvature `F_t ∂ρ/∂q_f` — small
//! against a bone's stiffness. `tests/suite/stiff_jacobian.rs` checks the exact blocks against
//! finite differences and bounds the Newton contraction this leaves at the steps BDF takes.
//! Where a contact is active at the base state, whose penalty stiffness acts on every column
//! and is not modelled here, `stiff_jacobian` declines (`Ok(false)`) and the integrator forms
//! that Jacobian by finite differences; so it does for a model with an OpenSim muscle class
//! (massless fibers, rates depending on the path's lengthening speed). Driven coordinates
//! (prescribed motion) have zero rows and columns, as in the finite-difference Jacobian:
//! their state entries are overridden.
//!
//! Cost, against `dim` rhs evaluations for finite differences: one base evaluation (usually
//! cached), two rhs per joint coordinate (the speed's without a new mass matrix), eight
//! muscle-model evaluations per muscle and one multi-column Cholesky solve with `M`
//! (`n² · dim` flops). On the arm (144 states, 6 joint coordinates): about 15 rhs.

use nalgebra::DMatrix;
// One-sided differences of the rhs in the joint columns: step `FD_REL · max(|y|, FD_FLOOR)`,
// the integrator's own finite-difference increment (RADAU5's), defined once there.
use sinew_integrate::{FD_FLOOR, FD_REL};

use crate::{limit_force, Dynamics, DynamicsError, Inputs};

/// Relative increment of the central differences of the scalar muscle and joint laws,
/// `ε^(1/3)` (balances the `h²` truncation against the `ε/h` round-off).
const CBRT_EPS: f64 = 6.055_454_452_393_343e-6;

impl Dynamics<'_> {
    /// The stiff part of `∂(dy/dt)/∂y` at `y` (module docs), column-major into
    /// `jac` (`n_states²`); `Ok(false)` (and `jac` unspecified) where it declines: an active
    /// contact at `y`. Runs [`Dynamics::derivatives`] at `y` first (reused when it was the
    /// last evaluation).
    pub fn stiff_jacobian(&mut self, y: &[f64], inputs: Inputs<'_>, jac: &mut [f64]) -> Result<bool, DynamicsError> {
        let m = self.model;
        let ns = m.n_states();
        let n = m.n_coords;
        if jac.len() != ns * ns {
            return Err(DynamicsError::StateLength { expected: ns * ns, found: jac.len() });
        }
        // OpenSim's muscle classes are massless: their fiber or tendon-force rates depend on the
        // path's lengthening speed (rigid tendon, DeGroote) and on the fiber's force balance,
        // which the blocks below (sinew's fiber-mass muscle) do not model. Decline: the
        // integrator forms this Jacobian by finite differences.
        if m.muscles.iter().any(|mu| mu.mtu.opensim().is_some()) {
            return Ok(false);
        }
        let mut dydt = std::mem::take(&mut self.ws.jac_dydt);
        dydt.resize(ns, 0.0);
        let base = self.derivatives(y, inputs, &mut dydt);
        self.ws.jac_dydt = dydt;
        base?;
        if !self.ws.contacts.is_empty() {
            return Ok(false);
        }
        // The effective state (prescribed coordinates overridden), as derivatives saw it.
        let mut ye = std::mem::take(&mut self.ws.ybuf);
        ye.clear();
        ye.extend_from_slice(y);
        for p in inputs.prescribed {
            ye[p.coord] = p.q;
            ye[n + p.coord] = p.u;
        }
        let (q, u, ms) = (&ye[..n], &ye[n..2 * n], &ye[2 * n..]);
        jac.fill(0.0);
        // ∂f/∂y, n × ns, column-major.
        let mut b = std::mem::replace(&mut self.ws.jac_force, DMatrix::zeros(0, 0));
        b.resize_mut(n, ns, 0.0);
        b.fill(0.0);
        let at = |r: usize, c: usize| r + c * n;
        let bs = b.as_mut_slice();
        // Bones: f_flex = −K q_f − C u_f.
        for (link, bc) in m.flexible.iter().zip(&self.beams) {
            let o = link.coord_offset;
            for j in 0..link.n_dof() {
                for i in 0..link.n_dof() {
                    bs[at(o + i, o + j)] -= bc.stiffness[(i, j)];
                    bs[at(o + i, n + o + j)] -= bc.damping[(i, j)];
                }
            }
        }
        // Passive joint moments and joint stops: τ(θ, θ̇) on their own coordinate.
        let mut joint_law = |c: usize, tau: &dyn Fn(f64, f64) -> f64| {
            let (hq, hu) = (CBRT_EPS * q[c].abs().max(1.0), CBRT_EPS * u[c].abs().max(1.0));
            bs[at(c, c)] += (tau(q[c] + hq, u[c]) - tau(q[c] - hq, u[c])) / (2.0 * hq);
            bs[at(c, n + c)] += (tau(q[c], u[c] + hu) - tau(q[c], u[c] - hu)) / (2.0 * hu);
        };
        for p in &m.passive_moments {
            if let Some(c) = m.joints[p.joint].coord {
                joint_law(c, &|a, b| p.law.moment(a, b));
            }
        }
        if let Some(law) = &m.joint_limits {
            for j in &m.joints {
                if let (Some(c), Some((lo, hi))) = (j.coord, j.limits) {
                    joint_law(c, &|a, b| limit_force(law, a, b, lo, hi));
                }
            }
        }
        // Muscles.
        let mut rho = std::mem::take(&mut self.ws.jac_rho);
        for (i, mu) in m.muscles.iter().enumerate() {
            let (Some(mtu), Some(consts)) = (mu.mtu.sinew(), self.muscle_consts[i].as_ref()) else { continue };
            let l_mt = self.ws.muscle_length[i];
            let ft = self.ws.muscles[i].tendon_force;
            let rates = self.ws.muscle_rates[i];
            let exc = inputs.excitations.get(i).copied().unwrap_or(0.0);
            let state = [ms[3 * i], ms[3 * i + 1], ms[3 * i + 2]];
            // ρ = −∂l_mt/∂q: the generalized force per newton of tension.
            rho.clear();
            rho.resize(n, 0.0);
            if self.muscle_anchors[i].is_empty() {
                for (jt, arm) in &mu.moment_arms {
                    if let Some(c) = m.joints[*jt].coord {
                        rho[c] += arm.moment_arm(q[c]);
                        bs[at(c, c)] += ft * arm.derivative(q[c]);
                    }
                }
            } else {
                self.path_generalized_force(i, 1.0, &mut rho);
            }
            // Central differences of the muscle model in l_mt and in each state (one-sided
            // where a neighbour leaves the model's domain, zero where both do), step ε^(1/3)
            // of the scale.
            let diff = |which: usize| -> (f64, [f64; 3]) {
                let x0 = if which == 3 { l_mt } else { state[which] };
                // Scales: activation 1; fiber and path length the tendon's curvature length
                // 1/k_te where it is shorter than l_o (a 3 mm tendon bends its curve on ~20 µm).
                let lo = mtu.optimal_fiber_length;
                let scale = match which {
                    0 => 1.0,
                    2 => lo,
                    _ => lo.min(1.0 / mtu.tendon.k_te),
                };
                // (Not relative to |x|: the fiber length is ~l_o, and a step of l_o ε^(1/3)
                // would straddle the tendon's toe-to-linear kink from ~0.5 µm away.)
                let h = CBRT_EPS * if which == 2 { x0.abs().max(scale) } else { scale };
                let eval = |h: f64| {
                    let (mut s, mut l) = (state, l_mt);
                    if which == 3 {
                        l += h;
                    } else {
                        s[which] += h;
                    }
                    let hr = if which == 3 { l - l_mt } else { s[which] - state[which] };
                    mtu.derivatives_with(consts, exc, s, l).ok().map(|(r, out)| (hr, out.tendon_force, r))
                };
                let base = (0.0, ft, rates);
                let (lo, hi) = match (eval(-h), eval(h)) {
                    (Some(a), Some(b)) => (a, b),
                    (None, Some(b)) => (base, b),
                    (Some(a), None) => (a, base),
                    (None, None) => return (0.0, [0.0; 3]),
                };
                let dh = hi.0 - lo.0;
                ((hi.1 - lo.1) / dh, [(hi.2[0] - lo.2[0]) / dh, (hi.2[1] - lo.2[1]) / dh, (hi.2[2] - lo.2[2]) / dh])
            };
            let (dft_dl, drate_dl) = diff(3);
            let mut dft_dx = [0.0; 3];
            let mut drate_dx = [[0.0; 3]; 3];
            for k in 0..3 {
                let (a, r) = diff(k);
                dft_dx[k] = a;
                drate_dx[k] = r;
            }
            // ∂f/∂q += −ρ (∂F_t/∂l_mt) ρᵀ; ∂f/∂x_k = ρ ∂F_t/∂x_k.
            for (cj, &rj) in rho.iter().enumerate() {
                if rj == 0.0 {
                    continue;
                }
                for (r, &rr) in rho.iter().enumerate() {
                    bs[at(r, cj)] -= dft_dl * rr * rj;
                }
            }
            for (k, &d) in dft_dx.iter().enumerate() {
                let c = 2 * n + 3 * i + k;
                for (r, &rr) in rho.iter().enumerate() {
                    bs[at(r, c)] += rr * d;
                }
            }
            // Muscle rows: ∂ẋ/∂q = (∂g/∂l_mt)(−ρᵀ), ∂ẋ/∂x.
            for a in 0..3 {
                let row = 2 * n + 3 * i + a;
                for (cj, &rj) in rho.iter().enumerate() {
                    jac[row + cj * ns] = -drate_dl[a] * rj;
                }
                for k in 0..3 {
                    jac[row + (2 * n + 3 * i + k) * ns] = drate_dx[k][a];
                }
            }
        }
        self.ws.jac_rho = rho;
        // Driven coordinates: their state entries are overridden (zero columns), their rates
        // prescribed (zero rows, below).
        for p in inputs.prescribed {
            for c in [p.coord, n + p.coord] {
                bs[c * n..(c + 1) * n].fill(0.0);
                for r in 2 * n..ns {
                    jac[r + c * ns] = 0.0;
                }
            }
        }
        // q̇ = u.
        for c in 0..n {
            if !inputs.prescribed.iter().any(|p| p.coord == c) {
                jac[c + (n + c) * ns] = 1.0;
            }
        }
        // ∂u̇ = M⁻¹ ∂f (free rows only with drives, M_ff from the base factor).
        let chol = self.ws.chol.as_ref().expect("derivatives factored M");
        if inputs.prescribed.is_empty() {
            chol.solve_mut(&mut b);
            for c in 0..ns {
                jac[c * ns + n..c * ns + 2 * n].copy_from_slice(&b.as_slice()[c * n..(c + 1) * n]);
            }
        } else {
            let free = &self.ws.free;
            let mut bf = DMatrix::from_fn(free.len(), ns, |r, c| b[(free[r], c)]);
            chol.solve_mut(&mut bf);
            for c in 0..ns {
                for (k, &r) in free.iter().enumerate() {
                    jac[c * ns + n + r] = bf[(k, c)];
                }
            }
        }
        self.ws.jac_force = b;
        self.ws.ybuf = ye;
        // Joint coordinates and speeds: exact columns by one-sided differences of the whole
        // rhs (after the solves above, which used the base factor).
        let mut yp = std::mem::take(&mut self.ws.jac_y);
        let mut fp = std::mem::take(&mut self.ws.jac_f);
        fp.resize(ns, 0.0);
        let base = std::mem::take(&mut self.ws.jac_dydt);
        let mut result = Ok(());
        // Joint coordinates are 0..n_joint_coords (custom joints' included).
        'cols: for c in 0..m.n_joint_coords {
            if inputs.prescribed.iter().any(|p| p.coord == c) {
                continue;
            }
            for k in [c, n + c] {
                yp.clear();
                yp.extend_from_slice(y);
                yp[k] += FD_REL * y[k].abs().max(FD_FLOOR);
                let h = yp[k] - y[k];
                if let Err(e) = self.derivatives(&yp, inputs, &mut fp) {
                    result = Err(e);
                    break 'cols;
                }
                for (r, (a, b)) in fp.iter().zip(&base).enumerate() {
                    jac[r + k * ns] = (a - b) / h;
                }
            }
        }
        self.ws.jac_y = yp;
        self.ws.jac_f = fp;
        self.ws.jac_dydt = base;
        result.map(|()| true)
    }
}
