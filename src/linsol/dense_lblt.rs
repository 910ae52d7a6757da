//! Dense Bunch–Kaufman LBLᵀ (faer) with the inertia read off its 1×1 and 2×2 blocks.

use faer::diag::Diag;
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::cholesky::lblt::{factor, solve};
use faer::perm::PermRef;
use faer::{Conj, Mat, MatMut, Par};

use super::csc::LowerCsc;
use super::faer_ldlt::finite_solution;
use super::pattern::{check_rhs, check_values};
use super::{Inertia, LinsolError, SymmetricPattern, SymmetricSolver};

/// Dense LBLᵀ with Bunch–Kaufman pivoting (faer, `Par::Seq`): O(n³), for tiny problems, for
/// checking the sparse backend and for variant benchmarks.
///
/// Pivoting makes it robust on any symmetric matrix, including KKT matrices with an exact zero
/// block. An eigenvalue of a pivot block with |λ| ≤ `zero_pivot_tol` (absolute, as in
/// [`super::FaerLdltOptions::zero_pivot_tol`]) counts as zero; solving with such a singular
/// factorisation returns [`LinsolError::Singular`].
pub struct DenseLblt {
    zero_pivot_tol: f64,
    state: Option<DenseState>,
}

struct DenseState {
    pattern_nnz: usize,
    csc: LowerCsc,
    /// Unit lower factor L below the diagonal, B's diagonal on it.
    lb: Mat<f64>,
    subdiag: Diag<f64>,
    fwd: Vec<usize>,
    inv: Vec<usize>,
    mem: MemBuffer,
    /// Inertia of the last successful factorisation.
    inertia: Option<Inertia>,
}

impl DenseLblt {
    /// A solver with the default zero tolerance 1e-13 (absolute).
    pub fn new() -> Self {
        Self::with_zero_tol(1e-13)
    }

    /// A solver whose block eigenvalues with |λ| ≤ `zero_pivot_tol` count as zero.
    pub fn with_zero_tol(zero_pivot_tol: f64) -> Self {
        Self {
            zero_pivot_tol,
            state: None,
        }
    }
}

impl Default for DenseLblt {
    fn default() -> Self {
        Self::new()
    }
}

impl SymmetricSolver for DenseLblt {
    fn name(&self) -> &'static str {
        "dense-lblt"
    }

    fn analyze(&mut self, pattern: &SymmetricPattern) -> Result<(), LinsolError> {
        self.state = None;
        pattern.validate()?;
        let n = pattern.n;
        let req = StackReq::any_of(&[
            factor::cholesky_in_place_scratch::<usize, f64>(n, Par::Seq, Default::default()),
            solve::solve_in_place_scratch::<usize, f64>(n, 1, Par::Seq),
        ]);
        self.state = Some(DenseState {
            pattern_nnz: pattern.nnz(),
            csc: LowerCsc::new(pattern),
            lb: Mat::zeros(n, n),
            subdiag: Diag::zeros(n),
            fwd: vec![0; n],
            inv: vec![0; n],
            mem: MemBuffer::new(req),
            inertia: None,
        });
        Ok(())
    }

    fn factor(&mut self, values: &[f64]) -> Result<Inertia, LinsolError> {
        let state = self.state.as_mut().ok_or(LinsolError::NotAnalyzed)?;
        state.inertia = None;
        check_values(state.pattern_nnz, values)?;
        state.csc.assemble(values);
        state.scatter();
        state.factor_in_place()?;
        let inertia = state.block_inertia(self.zero_pivot_tol);
        state.inertia = Some(inertia);
        Ok(inertia)
    }

    fn solve(&mut self, rhs: &mut [f64]) -> Result<(), LinsolError> {
        let state = self.state.as_mut().ok_or(LinsolError::NotAnalyzed)?;
        let inertia = state.inertia.ok_or(LinsolError::NotFactored)?;
        check_rhs(state.csc.n, rhs)?;
        if inertia.zero > 0 {
            return Err(LinsolError::Singular { zero: inertia.zero });
        }
        state.solve_in_place(rhs);
        finite_solution(rhs)
    }

    fn factor_nnz(&self) -> Option<usize> {
        self.state.as_ref().map(|s| s.csc.n * (s.csc.n + 1) / 2)
    }

    fn zero_pivot_tol(&self) -> f64 {
        self.zero_pivot_tol
    }

    fn set_zero_pivot_tol(&mut self, tol: f64) {
        self.zero_pivot_tol = tol;
    }
}

impl DenseState {
    /// Copies the assembled lower triangle into the dense work matrix.
    fn scatter(&mut self) {
        let csc = &self.csc;
        self.lb.fill(0.0);
        for j in 0..csc.n {
            for p in csc.col_ptr[j]..csc.col_ptr[j + 1] {
                self.lb[(csc.row_idx[p], j)] = csc.values[p];
            }
        }
    }

    fn factor_in_place(&mut self) -> Result<(), LinsolError> {
        let stack = MemStack::new(&mut self.mem);
        factor::cholesky_in_place(
            self.lb.as_mut(),
            self.subdiag.as_mut(),
            &mut self.fwd,
            &mut self.inv,
            Par::Seq,
            stack,
            Default::default(),
        );
        let n = self.csc.n;
        let lower_finite = (0..n).all(|j| (j..n).all(|i| self.lb[(i, j)].is_finite()));
        if lower_finite && (0..n).all(|i| self.subdiag[i].is_finite()) {
            Ok(())
        } else {
            Err(LinsolError::Factorization(
                "LBLᵀ factor has non-finite entries".into(),
            ))
        }
    }

    /// Walks the 1×1 and 2×2 blocks of B (a nonzero subdiagonal entry i starts a 2×2 block).
    fn block_inertia(&self, zero_tol: f64) -> Inertia {
        let n = self.csc.n;
        let mut inertia = Inertia::default();
        let mut i = 0;
        while i < n {
            let s = self.subdiag[i];
            if s != 0.0 && i + 1 < n {
                inertia.count_block(self.lb[(i, i)], s, self.lb[(i + 1, i + 1)], zero_tol);
                i += 2;
            } else {
                inertia.count(self.lb[(i, i)], zero_tol);
                i += 1;
            }
        }
        inertia
    }

    fn solve_in_place(&mut self, rhs: &mut [f64]) {
        let n = rhs.len();
        let perm = PermRef::new_checked(&self.fwd, &self.inv, n);
        solve::solve_in_place_with_conj(
            self.lb.as_ref(),
            self.lb.diagonal(),
            self.subdiag.as_ref(),
            Conj::No,
            perm,
            MatMut::from_column_major_slice_mut(rhs, n, 1),
            Par::Seq,
            MemStack::new(&mut self.mem),
        );
    }
}
