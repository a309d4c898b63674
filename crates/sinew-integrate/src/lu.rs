//! Dense LU with partial pivoting from faer, as a diffsol linear solver for both dense matrix
//! types ([`NalgebraMat`] and [`FaerMat`]).
//!
//! diffsol's own `FaerLU` uses faer's *full*-pivoting LU: an unblocked algorithm (a rank-one
//! update plus a search of the whole trailing matrix for the next pivot at every step) that
//! costs about as many instructions as diffsol's nalgebra LU (unblocked, partial pivoting) at
//! the arm's n = 144 (4.13 M against 3.69 M), and allocates the factors, permutations and
//! scratch on every factorisation. faer's *partial*-pivoting LU is recursive and blocked: the
//! trailing updates are matrix products on faer's SIMD kernels, 1.18 M instructions at that
//! size. [`PartialPivLu`] runs it in place on the solver's own matrix storage (no copy of the
//! matrix, no allocation after the first factorisation), with the same pivoting strategy as
//! the nalgebra LU (largest magnitude in the column), so its results are as accurate. On
//! nalgebra storage the triangular solves are nalgebra's (cheaper than faer's below n ≈ 150,
//! as fast at 150), on faer storage faer's.
//!
//! Everything is sequential ([`Par::Seq`]) and deterministic.

use std::cell::RefCell;

use diffsol::matrix::MatrixCommon;
use diffsol::{Context, FaerMat, FaerVec, Matrix, NalgebraMat, NalgebraVec, Vector};
use diffsol_la::error::{LaError, LinearSolverError};
use diffsol_la::{LinearOp, LinearSolver};
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::lu::partial_pivoting::{factor, solve};
use faer::perm::PermRef;
use faer::{Conj, MatMut, MatRef, Par};

/// The dense diffsol matrices [`PartialPivLu`] works on: faer views of the (unbatched,
/// column-major) storage, and the triangular solves with the packed factors.
pub(crate) trait DenseLuStorage: Matrix<T = f64> {
    fn view(&self) -> MatRef<'_, f64>;
    fn view_mut(&mut self) -> MatMut<'_, f64>;
    fn col_mut(v: &mut Self::V) -> MatMut<'_, f64>;

    /// Overwrite `b` with `A⁻¹ b`, `P A = L U` packed in `lu`, `P` given by its forward and
    /// inverse index arrays (`(P b)_i = b_fwd[i]`). `tmp` has room for one vector, `stack` for
    /// faer's solve. Returns `false` if `U` is singular.
    fn solve_factored(
        lu: &Self,
        fwd: &[usize],
        bwd: &[usize],
        b: &mut Self::V,
        tmp: &mut [f64],
        stack: &mut MemStack,
    ) -> bool;
}

impl DenseLuStorage for NalgebraMat<f64> {
    fn view(&self) -> MatRef<'_, f64> {
        let a = self.inner();
        MatRef::from_column_major_slice(a.as_slice(), a.nrows(), a.ncols())
    }
    fn view_mut(&mut self) -> MatMut<'_, f64> {
        let a = self.inner_mut();
        let (m, n) = (a.nrows(), a.ncols());
        MatMut::from_column_major_slice_mut(a.as_mut_slice(), m, n)
    }
    fn col_mut(v: &mut NalgebraVec<f64>) -> MatMut<'_, f64> {
        let x = v.inner_mut();
        let n = x.nrows();
        MatMut::from_column_major_slice_mut(x.as_mut_slice(), n, 1)
    }

    /// nalgebra's triangular solves (the same as diffsol's nalgebra LU uses): at n ≤ ~150 they
    /// take fewer instructions than faer's, whose per-call set-up dominates at these sizes.
    fn solve_factored(
        lu: &Self,
        fwd: &[usize],
        _bwd: &[usize],
        b: &mut NalgebraVec<f64>,
        tmp: &mut [f64],
        _stack: &mut MemStack,
    ) -> bool {
        let a = lu.inner();
        let x = b.inner_mut();
        tmp.copy_from_slice(x.as_slice());
        for (xi, &p) in x.as_mut_slice().iter_mut().zip(fwd) {
            *xi = tmp[p];
        }
        let mut x = x.column_mut(0);
        let _ = a.solve_lower_triangular_with_diag_mut(&mut x, 1.0);
        a.solve_upper_triangular_mut(&mut x)
    }
}

impl DenseLuStorage for FaerMat<f64> {
    fn view(&self) -> MatRef<'_, f64> {
        self.inner().as_ref()
    }
    fn view_mut(&mut self) -> MatMut<'_, f64> {
        self.inner_mut().as_mut()
    }
    fn col_mut(v: &mut FaerVec<f64>) -> MatMut<'_, f64> {
        v.inner_mut().as_mut()
    }

    /// faer's solve (singular `U` is caught at factorisation).
    fn solve_factored(
        lu: &Self,
        fwd: &[usize],
        bwd: &[usize],
        b: &mut FaerVec<f64>,
        _tmp: &mut [f64],
        stack: &mut MemStack,
    ) -> bool {
        let perm = PermRef::new_checked(fwd, bwd, fwd.len());
        let lu = lu.view();
        solve::solve_in_place_with_conj(lu, lu, perm, Conj::No, Self::col_mut(b), Par::Seq, stack);
        true
    }
}

/// The factors of the last [`LinearSolver::set_linearisation`].
struct Factors<M> {
    /// `L` (strict lower triangle, unit diagonal implied) and `U` (upper triangle), packed.
    lu: M,
    /// Row permutation `P` with `P A = L U`, forward and inverse.
    fwd: Vec<usize>,
    bwd: Vec<usize>,
    /// Whether `U` has a zero on its diagonal (then every solve fails, as nalgebra's does).
    singular: bool,
}

/// faer's blocked partial-pivoting LU on diffsol's dense matrix `M` (see the module doc).
pub struct PartialPivLu<M> {
    factors: Option<Factors<M>>,
    /// Scratch for factorisation and solves (solves take `&self`): faer's stack, one vector.
    scratch: RefCell<(MemBuffer, Vec<f64>)>,
}

impl<M> Default for PartialPivLu<M> {
    fn default() -> Self {
        Self {
            factors: None,
            scratch: RefCell::new((MemBuffer::new(StackReq::EMPTY), Vec::new())),
        }
    }
}

impl<M: DenseLuStorage> PartialPivLu<M> {
    fn solve_impl(&self, x: &mut M::V, transpose: bool) -> Result<(), LaError> {
        let Some(f) = self.factors.as_ref() else {
            return Err(LinearSolverError::LuNotInitialized.into());
        };
        if f.singular {
            return Err(LinearSolverError::LuSolveFailed.into());
        }
        assert_eq!(
            x.context().nbatch(),
            1,
            "PartialPivLu: batched vectors are not supported"
        );
        let mut scratch = self.scratch.borrow_mut();
        let (buf, tmp) = &mut *scratch;
        let stack = MemStack::new(buf);
        if transpose {
            let perm = PermRef::new_checked(&f.fwd, &f.bwd, f.fwd.len());
            let lu = f.lu.view();
            solve::solve_transpose_in_place_with_conj(
                lu,
                lu,
                perm,
                Conj::No,
                M::col_mut(x),
                Par::Seq,
                stack,
            );
        } else if !M::solve_factored(&f.lu, &f.fwd, &f.bwd, x, tmp, stack) {
            return Err(LinearSolverError::LuSolveFailed.into());
        }
        Ok(())
    }
}

impl<M: DenseLuStorage> LinearSolver<M> for PartialPivLu<M> {
    fn set_linearisation<C: LinearOp<V = M::V, T = f64, M = M, C = M::C>>(&mut self, op: &C) {
        let f = self.factors.as_mut().expect("PartialPivLu: matrix not set");
        op.matrix_inplace(&mut f.lu);
        let mut a = f.lu.view_mut();
        let n = a.nrows();
        let (buf, _) = self.scratch.get_mut();
        let (_, _) = factor::lu_in_place(
            a.as_mut(),
            &mut f.fwd,
            &mut f.bwd,
            Par::Seq,
            MemStack::new(buf),
            Default::default(),
        );
        f.singular = (0..n).any(|i| a[(i, i)] == 0.0);
    }

    fn solve_in_place(&self, x: &mut M::V) -> Result<(), LaError> {
        self.solve_impl(x, false)
    }

    fn solve_transpose_in_place(&self, x: &mut M::V) -> Result<(), LaError> {
        self.solve_impl(x, true)
    }

    fn set_sparsity<C: LinearOp<V = M::V, T = f64, M = M, C = M::C>>(&mut self, op: &C) {
        let (m, n) = (op.nrows(), op.ncols());
        assert_eq!(m, n, "PartialPivLu: the matrix must be square");
        assert_eq!(
            op.context().nbatch(),
            1,
            "PartialPivLu: batched matrices are not supported"
        );
        let lu = M::new_from_sparsity(m, n, op.sparsity(), op.context().clone());
        let req = factor::lu_in_place_scratch::<usize, f64>(n, n, Par::Seq, Default::default())
            .or(solve::solve_in_place_scratch::<usize, f64>(n, 1, Par::Seq))
            .or(solve::solve_transpose_in_place_scratch::<usize, f64>(
                n,
                1,
                Par::Seq,
            ));
        *self.scratch.get_mut() = (MemBuffer::new(req), vec![0.0; n]);
        self.factors = Some(Factors {
            lu,
            fwd: vec![0; n],
            bwd: vec![0; n],
            singular: false,
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use diffsol::{DefaultDenseMatrix, NalgebraLU};

    /// A dense `n × n` operator given by its row-major entries.
    struct DenseOp<M: Matrix> {
        n: usize,
        a: Vec<f64>,
        ctx: M::C,
    }

    impl<M: DenseLuStorage> LinearOp for DenseOp<M> {
        type T = f64;
        type V = M::V;
        type M = M;
        type C = M::C;
        fn nrows(&self) -> usize {
            self.n
        }
        fn ncols(&self) -> usize {
            self.n
        }
        fn context(&self) -> &M::C {
            &self.ctx
        }
        fn matrix_inplace(&self, y: &mut M) {
            let mut y = y.view_mut();
            for i in 0..self.n {
                for j in 0..self.n {
                    y[(i, j)] = self.a[i * self.n + j];
                }
            }
        }
    }

    /// A dense, non-symmetric matrix that needs row pivoting (small diagonal), its size `n`.
    fn matrix(n: usize, shift: f64) -> Vec<f64> {
        (0..n * n)
            .map(|k| {
                let (i, j) = (k / n, k % n);
                let v = ((i * 31 + j * 17) % 13) as f64 / 13.0 - 0.5;
                if i == j { 1e-3 * v + shift } else { v }
            })
            .collect()
    }

    fn matvec(a: &[f64], x: &[f64], transpose: bool) -> Vec<f64> {
        let n = x.len();
        (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| if transpose { a[j * n + i] } else { a[i * n + j] } * x[j])
                    .sum()
            })
            .collect()
    }

    /// `A x = b` and `Aᵀ x = b` solved to round-off, on both storages, across two
    /// factorisations of different matrices (the in-place refactorisation path), and
    /// agreeing with diffsol's nalgebra LU (same pivoting: to round-off, not bitwise).
    fn check<M: DenseLuStorage>()
    where
        M::V: DefaultDenseMatrix,
    {
        for n in [1, 2, 5, 17, 48, 150] {
            let ctx = M::C::default();
            let mut lu = PartialPivLu::<M>::default();
            let mut op = DenseOp::<M> {
                n,
                a: matrix(n, 0.0),
                ctx: ctx.clone(),
            };
            lu.set_sparsity(&op);
            for shift in [0.0, 2.0] {
                op.a = matrix(n, shift);
                lu.set_linearisation(&op);
                let x_true: Vec<f64> = (0..n).map(|i| 1.0 + i as f64 * 0.25).collect();
                for transpose in [false, true] {
                    let b = matvec(&op.a, &x_true, transpose);
                    let mut x = M::V::from_vec(b.clone(), ctx.clone());
                    if transpose {
                        lu.solve_transpose_in_place(&mut x).unwrap();
                    } else {
                        lu.solve_in_place(&mut x).unwrap();
                    }
                    let x = x.clone_as_vec();
                    let err = x
                        .iter()
                        .zip(&x_true)
                        .map(|(a, b)| (a - b).abs())
                        .fold(0.0, f64::max);
                    assert!(
                        err < 1e-9,
                        "n={n} shift={shift} transpose={transpose}: {err:e}"
                    );
                }
            }
        }
    }

    #[test]
    fn solves_on_nalgebra_storage() {
        check::<NalgebraMat<f64>>();
    }

    #[test]
    fn solves_on_faer_storage() {
        check::<FaerMat<f64>>();
    }

    #[test]
    fn matches_nalgebra_lu_to_round_off() {
        let n = 60;
        let op = DenseOp::<NalgebraMat<f64>> {
            n,
            a: matrix(n, 0.5),
            ctx: Default::default(),
        };
        let mut ours = PartialPivLu::<NalgebraMat<f64>>::default();
        let mut theirs = NalgebraLU::<f64>::default();
        ours.set_sparsity(&op);
        theirs.set_sparsity(&op);
        ours.set_linearisation(&op);
        theirs.set_linearisation(&op);
        let b: Vec<f64> = (0..n).map(|i| (i as f64).sin()).collect();
        let mut x1 = NalgebraVec::from_vec(b.clone(), Default::default());
        let mut x2 = x1.clone();
        ours.solve_in_place(&mut x1).unwrap();
        theirs.solve_in_place(&mut x2).unwrap();
        let scale = x2
            .clone_as_vec()
            .iter()
            .fold(0.0_f64, |m, v| m.max(v.abs()));
        for (a, b) in x1.clone_as_vec().iter().zip(&x2.clone_as_vec()) {
            assert!((a - b).abs() <= 1e-12 * scale, "{a} vs {b}");
        }
    }

    /// A singular matrix fails every solve with `LuSolveFailed` (as diffsol's nalgebra LU
    /// does); unfactorised, solves fail with `LuNotInitialized`.
    #[test]
    fn singular_and_uninitialised() {
        fn run<M: DenseLuStorage>() {
            let n = 4;
            let mut a = matrix(n, 1.0);
            for i in 0..n {
                a[i * n + 1] = 0.0; // column 1 is zero: an exactly zero pivot
            }
            let op = DenseOp::<M> {
                n,
                a,
                ctx: Default::default(),
            };
            let mut lu = PartialPivLu::<M>::default();
            let mut x = M::V::from_vec(vec![1.0; n], Default::default());
            assert!(matches!(
                lu.solve_in_place(&mut x),
                Err(LaError::LinearSolverError(
                    LinearSolverError::LuNotInitialized
                ))
            ));
            lu.set_sparsity(&op);
            lu.set_linearisation(&op);
            assert!(matches!(
                lu.solve_in_place(&mut x),
                Err(LaError::LinearSolverError(LinearSolverError::LuSolveFailed))
            ));
        }
        run::<NalgebraMat<f64>>();
        run::<FaerMat<f64>>();
    }
}
