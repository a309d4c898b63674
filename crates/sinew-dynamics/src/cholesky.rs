//! The Cholesky factor of the mass matrix (or of its free block) that stage 5
//! solves with (`CholFactor`).

use nalgebra::{Dim, Dyn, Matrix, VecStorage};

/// Cholesky factor `A = L Lᵀ` of a symmetric positive definite matrix (the
/// mass matrix or its free block), `L` column-major in `l` (upper part unused).
/// Left-looking, column by column (Golub & Van Loan, *Matrix Computations*,
/// alg. 4.2.1, gaxpy form), in place of nalgebra's generic factor: no
/// reallocation or resizing per factorization, and on the small mass matrices
/// of a few links plain scalar loops.
#[derive(Debug, Clone, Default)]
pub(crate) struct CholFactor {
    n: usize,
    l: Vec<f64>,
}

/// Size up to which [`CholFactor::factor`] updates entry by entry.
const SMALL_CHOLESKY: usize = 12;

impl CholFactor {
    /// Factor the lower triangle of the `n × n` column-major `a`, or of its
    /// submatrix on the rows and columns `sub` (ascending). `false` if it is
    /// not positive definite (then the factor is unusable).
    pub(crate) fn factor(&mut self, n: usize, a: &[f64], sub: Option<&[usize]>) -> bool {
        let m = sub.map_or(n, <[usize]>::len);
        self.n = m;
        self.l.resize(m * m, 0.0);
        // The smallest whole matrices with the size a constant: the same
        // operations, unrolled and without bounds checks.
        match (sub, m) {
            (None, 2) => factor_in(&mut self.l[..4], 2, 2, &a[..4], None),
            (None, 3) => factor_in(&mut self.l[..9], 3, 3, &a[..9], None),
            (None, 4) => factor_in(&mut self.l[..16], 4, 4, &a[..16], None),
            _ => factor_in(&mut self.l, m, n, a, sub),
        }
    }

    /// `x = A⁻¹ b` in place, for one right-hand side of length `n`:
    /// `L y = b` forward, then `Lᵀ x = y` backward.
    #[inline]
    fn solve_slice(&self, b: &mut [f64]) {
        let m = self.n;
        assert_eq!(b.len(), m);
        match m {
            2 => solve_in(&self.l[..4], 2, b),
            3 => solve_in(&self.l[..9], 3, b),
            4 => solve_in(&self.l[..16], 4, b),
            _ => solve_in(&self.l, m, b),
        }
    }

    /// `X = A⁻¹ B` in place, column by column (`B` with `n` rows).
    pub(crate) fn solve_mut<C: Dim>(&self, b: &mut Matrix<f64, Dyn, C, VecStorage<f64, Dyn, C>>) {
        if self.n == 0 {
            return;
        }
        for col in b.as_mut_slice().chunks_exact_mut(self.n) {
            self.solve_slice(col);
        }
    }
}

/// [`CholFactor::factor`] into `l` (`m × m`) of `a` (`n × n`, or its submatrix `sub`).
#[inline(always)]
fn factor_in(l: &mut [f64], m: usize, n: usize, a: &[f64], sub: Option<&[usize]>) -> bool {
    for j in 0..m {
        let (done, rest) = l.split_at_mut(j * m);
        let cj = &mut rest[j..m];
        let src = &a[sub.map_or(j, |s| s[j]) * n..][..n];
        // l_j = a_j − Σ_{k<j} L_jk l_k (rows j..m), each entry summed in
        // ascending k either way: by whole columns (vectorizable) or, on a
        // small matrix, where setting up vector loops (and copying the
        // column first) costs more than they save, entry by entry.
        if m > SMALL_CHOLESKY {
            match sub {
                None => cj.copy_from_slice(&src[j..]),
                Some(s) => cj.iter_mut().zip(&s[j..]).for_each(|(d, &r)| *d = src[r]),
            }
            for ck in done.chunks_exact(m) {
                let ljk = ck[j];
                if ljk != 0.0 {
                    cj.iter_mut().zip(&ck[j..]).for_each(|(d, &lk)| *d -= ljk * lk);
                }
            }
        } else {
            for (i, d) in (j..m).zip(cj.iter_mut()) {
                let mut x = src[sub.map_or(i, |s| s[i])];
                for k in 0..j {
                    let ljk = done[k * m + j];
                    if ljk != 0.0 {
                        x -= ljk * done[k * m + i];
                    }
                }
                *d = x;
            }
        }
        let d = cj[0];
        if d.is_nan() || d <= 0.0 {
            return false;
        }
        let s = d.sqrt();
        cj[0] = s;
        cj[1..].iter_mut().for_each(|v| *v /= s);
    }
    true
}

/// [`CholFactor::solve_slice`] with the factor `l` (`m × m`).
#[inline(always)]
fn solve_in(l: &[f64], m: usize, b: &mut [f64]) {
    for j in 0..m {
        let yj = b[j] / l[j * m + j];
        b[j] = yj;
        for i in j + 1..m {
            b[i] -= l[j * m + i] * yj;
        }
    }
    for j in (0..m).rev() {
        let mut x = b[j];
        for i in j + 1..m {
            x -= l[j * m + i] * b[i];
        }
        b[j] = x / l[j * m + j];
    }
}
