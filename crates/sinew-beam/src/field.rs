//! Fields beyond the Hermite bending deflection on the same mesh:
//!
//! - **Linear (C⁰) fields** for twist `φ(x)` and axial stretch `u_a(x)`, one
//!   coordinate per node `j = 1..n` (node 0 clamped), hat shape functions
//!   `L_j(x)`. Their weak forms are `∫ GJ φ'² dx`, `∫ EA u_a'² dx` (stiffness)
//!   and `∫ i_p φ² dx`, `∫ ρ u_a² dx` (mass), the textbook rod and shaft
//!   elements (e.g. Cook, Malkus & Plesha, *Concepts and Applications of FEA*, §2).
//! - **The slope Gram matrix** `G(x) = ∫₀ˣ N'(ξ) N'(ξ)ᵀ dξ` of the Hermite
//!   bending shapes, which gives the axial shortening of a bent, inextensible
//!   neutral axis, `s(x) = ½ ∫₀ˣ w'² dξ = ½ qᵀ G(x) q`. Keeping `s` in the
//!   kinematics is what produces geometric (centrifugal / axial-load)
//!   stiffening (Kane, Ryan & Banerjee 1987, J. Guidance 10:139).

use nalgebra::DMatrix;

use crate::beam::HermiteBeam;

/// One entry of a [`LinearRow`]: `(dof, L_j(x), L_j'(x))`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearEntry {
    /// Node coordinate index `j − 1` in `[φ_1, …, φ_n]`.
    pub dof: usize,
    /// `L_j(x)`.
    pub n: f64,
    /// `L_j'(x)` [1/m].
    pub dn: f64,
}

/// The non-zero hat functions at one position: one or two entries.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearRow {
    entries: [LinearEntry; 2],
    len: usize,
}

impl LinearRow {
    /// The entries (the clamped node omitted), ascending dof.
    #[inline]
    pub fn entries(&self) -> &[LinearEntry] {
        &self.entries[..self.len]
    }
}

impl HermiteBeam {
    /// Number of coordinates of a linear field on this mesh, `n`.
    pub fn n_linear_dof(&self) -> usize {
        self.n_elements()
    }

    /// Hat-function row at `x` (clamped to `[0, L]`; an interior node uses
    /// the element on its left, like [`HermiteBeam::shape`]).
    pub fn linear_shape(&self, x: f64) -> LinearRow {
        let row = self.shape(x);
        let (e, xi) = (row.element(), row.xi());
        let h = self.element_length();
        let empty = LinearEntry { dof: 0, n: 0.0, dn: 0.0 };
        let mut out = LinearRow { entries: [empty; 2], len: 0 };
        if e > 0 {
            out.entries[0] = LinearEntry { dof: e - 1, n: 1.0 - xi, dn: -1.0 / h };
            out.len = 1;
        }
        out.entries[out.len] = LinearEntry { dof: e, n: xi, dn: 1.0 / h };
        out.len += 1;
        out
    }

    /// `∫₀ᴸ L_i' L_j' dx` (stiffness per unit `GJ` or `EA`): tridiagonal
    /// `(1/h)[2, −1; −1, 2]`, last diagonal `1/h` (free tip).
    pub fn linear_unit_stiffness(&self) -> DMatrix<f64> {
        let n = self.n_elements();
        let h = self.element_length();
        let mut k = DMatrix::zeros(n, n);
        for e in 0..n {
            // Element e joins node e (dof e−1, clamped if e = 0) and node e+1 (dof e).
            k[(e, e)] += 1.0 / h;
            if e > 0 {
                k[(e - 1, e - 1)] += 1.0 / h;
                k[(e - 1, e)] -= 1.0 / h;
                k[(e, e - 1)] -= 1.0 / h;
            }
        }
        k
    }

    /// `∫₀ᴸ L_i L_j dx` (consistent mass per unit line density): element
    /// `(h/6)[2, 1; 1, 2]`.
    pub fn linear_unit_mass(&self) -> DMatrix<f64> {
        let n = self.n_elements();
        let h = self.element_length();
        let mut m = DMatrix::zeros(n, n);
        for e in 0..n {
            m[(e, e)] += h / 3.0;
            if e > 0 {
                m[(e - 1, e - 1)] += h / 3.0;
                m[(e - 1, e)] += h / 6.0;
                m[(e, e - 1)] += h / 6.0;
            }
        }
        m
    }

    /// The slope Gram matrix `G(x) = ∫₀ˣ N' N'ᵀ dξ` (`n_dof × n_dof`,
    /// symmetric positive semidefinite), by 4-point Gauss–Legendre on each
    /// element piece (exact: `N'N'` is of degree 4). `x` is clamped to `[0, L]`.
    /// `G(L)` is the geometric-stiffness matrix of a unit axial tension.
    pub fn slope_gram(&self, x: f64) -> DMatrix<f64> {
        let nd = self.n_dof();
        let mut g = DMatrix::zeros(nd, nd);
        let x = x.clamp(0.0, self.length());
        let h = self.element_length();
        let s = [
            -(3.0 / 7.0 + 2.0 / 7.0 * (6.0_f64 / 5.0).sqrt()).sqrt(),
            -(3.0 / 7.0 - 2.0 / 7.0 * (6.0_f64 / 5.0).sqrt()).sqrt(),
            (3.0 / 7.0 - 2.0 / 7.0 * (6.0_f64 / 5.0).sqrt()).sqrt(),
            (3.0 / 7.0 + 2.0 / 7.0 * (6.0_f64 / 5.0).sqrt()).sqrt(),
        ];
        let wa = (18.0 + 30.0_f64.sqrt()) / 36.0;
        let wb = (18.0 - 30.0_f64.sqrt()) / 36.0;
        let w = [wb, wa, wa, wb];
        for e in 0..self.n_elements() {
            let a = e as f64 * h;
            if a >= x {
                break;
            }
            let b = ((e + 1) as f64 * h).min(x);
            for k in 0..4 {
                let xk = a + 0.5 * (b - a) * (s[k] + 1.0);
                let wk = 0.5 * (b - a) * w[k];
                // Evaluate inside element e explicitly (xk is interior to it).
                let row = self.shape(xk);
                for ei in row.entries() {
                    for ej in row.entries() {
                        g[(ei.dof, ej.dof)] += wk * ei.dn * ej.dn;
                    }
                }
            }
        }
        g
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn beam(n: usize) -> HermiteBeam {
        HermiteBeam::new(0.3, n).unwrap()
    }

    /// A uniform shaft with a tip torque T: φ(x) = T x / GJ, exact for linear
    /// elements (nodal exactness of the rod element).
    #[test]
    fn tip_torque_twist_is_exact() {
        for n in [1, 3, 5] {
            let b = beam(n);
            let gj = 120.0;
            let t = 2.5;
            let k = b.linear_unit_stiffness() * gj;
            let mut f = nalgebra::DVector::zeros(n);
            f[n - 1] = t;
            let phi = k.lu().solve(&f).unwrap();
            for j in 0..n {
                let x = (j + 1) as f64 * b.element_length();
                assert!((phi[j] - t * x / gj).abs() < 1e-12, "n={n} node {j}");
            }
        }
    }

    /// Fixed–free rod: ω_k = (2k − 1) π/(2L) √(EA/ρ); the consistent linear
    /// element over-estimates with error O(h²) (≈ (ωh)²/24 relative).
    #[test]
    fn rod_frequencies_converge() {
        let (ea, rho, l): (f64, f64, f64) = (1.0e6, 2.0, 0.3);
        let exact = std::f64::consts::PI / (2.0 * l) * (ea / rho).sqrt();
        let mut prev = f64::INFINITY;
        for n in [2, 4, 8, 16, 32] {
            let b = HermiteBeam::new(l, n).unwrap();
            let m = crate::natural_frequencies(&(b.linear_unit_mass() * rho), &(b.linear_unit_stiffness() * ea)).unwrap();
            let err = m.frequencies[0] / exact - 1.0;
            assert!(err > 0.0, "consistent mass is an upper bound");
            let h = l / n as f64;
            let predicted = (exact * h).powi(2) / 24.0 * rho / ea;
            assert!(err < 1.5 * predicted, "n={n}: {err} vs O(h²) estimate {predicted}");
            assert!(err < prev / 3.5, "n={n}: second-order convergence");
            prev = err;
        }
    }

    /// Shortening of a bent cantilever: for the static tip-load shape
    /// w = P/(6EI)(3L x² − x³) (reproduced exactly by Hermite elements),
    /// s(L) = ½∫w'² = (P/(2EI))² · (2/15) L⁵, closed form.
    #[test]
    fn gram_matrix_gives_the_shortening_of_a_bent_beam() {
        for n in [1, 2, 5] {
            let b = HermiteBeam::new(0.3, n).unwrap();
            let l = b.length();
            let c = 0.01; // P/(2EI)
            // Nodal values of w = c/3 (3 L x² − x³), w' = c (2 L x − x²).
            let mut q = nalgebra::DVector::zeros(b.n_dof());
            for j in 0..n {
                let x = (j + 1) as f64 * b.element_length();
                q[2 * j] = c / 3.0 * (3.0 * l * x * x - x * x * x);
                q[2 * j + 1] = c * (2.0 * l * x - x * x);
            }
            let s = 0.5 * q.dot(&(b.slope_gram(l) * &q));
            let exact = 0.5 * c * c * (8.0 / 15.0) * l.powi(5);
            assert!((s / exact - 1.0).abs() < 1e-12, "n={n}: {s} vs {exact}");
            // G(x) at an interior point equals the integral to x (x³ part checked).
            let x = 0.37 * l;
            let sx = 0.5 * q.dot(&(b.slope_gram(x) * &q));
            let ex = 0.5 * c * c * (4.0 / 3.0 * l * l * x.powi(3) - l * x.powi(4) + x.powi(5) / 5.0);
            assert!((sx / ex - 1.0).abs() < 1e-12, "n={n}: interior {sx} vs {ex}");
        }
    }

    #[test]
    fn linear_shape_interpolates_nodes() {
        let b = beam(3);
        let h = b.element_length();
        let r = b.linear_shape(1.5 * h);
        assert_eq!(r.entries().len(), 2);
        assert_eq!(r.entries()[0].dof, 0);
        assert!((r.entries()[0].n - 0.5).abs() < 1e-12 && (r.entries()[1].n - 0.5).abs() < 1e-12);
        let r0 = b.linear_shape(0.25 * h);
        assert_eq!(r0.entries().len(), 1);
        assert!((r0.entries()[0].n - 0.25).abs() < 1e-12);
        let tip = b.linear_shape(b.length());
        assert!((tip.entries().last().unwrap().n - 1.0).abs() < 1e-12);
    }
}
