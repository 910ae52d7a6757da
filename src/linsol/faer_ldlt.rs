//! Sparse LDLᵀ without pivoting (faer; AMD or METIS ordering, [`super::ordering`]) with the
//! inertia read off the signs of D.

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::cholesky::ldlt::factor::LdltRegularization;
use faer::sparse::SparseColMatRef;
use faer::sparse::SymbolicSparseColMatRef;
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::linalg::cholesky::{
    LdltRef, SymbolicCholesky, SymbolicCholeskyRaw, supernodal::SupernodalLdltRef,
};
use faer::{Conj, MatMut, Par, Side};

use super::csc::LowerCsc;
use super::ordering::{self, Ordering};
use super::pattern::{check_rhs, check_values};
use super::{Inertia, LinsolError, SymmetricPattern, SymmetricSolver};

/// Which factorisation layout faer uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FactorKind {
    /// faer decides from the flop ratio (supernodal for every grid KKT of n ≥ 1e4 measured).
    #[default]
    Auto,
    /// Always supernodal (dense blocks, BLAS-3 kernels).
    Supernodal,
    /// Always simplicial (column by column).
    Simplicial,
}

/// Whether faer's numeric factorisation runs on rayon's threads. Measured on this project's
/// 2-core machine the parallel factor has the serial one's bits (inertia, factor, solves) and
/// wins only where the elimination fronts are large: 3-D grid KKT matrices 1.3× (n = 4·10⁴)
/// and 1.7× (10⁵, AMD) faster, 2-D ones up to 1.4× slower (10⁵) or level (10⁶), where most of
/// the work is in fronts too small to split (benches/README.md, "Orderings and a parallel
/// factor").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FactorThreads {
    /// Parallel where the factorisation's operations per column reach
    /// [`PARALLEL_MIN_WORK`] (3-D grids measured: 1.3·10⁵ and 3.3·10⁵; 2-D grids: 6·10³
    /// and 3·10⁴), on rayon's threads; serial otherwise or with one thread.
    #[default]
    Auto,
    /// Always serial.
    Serial,
    /// Parallel whenever rayon has more than one thread.
    Parallel,
}

/// The operations per column from which [`FactorThreads::Auto`] factorises in parallel.
pub const PARALLEL_MIN_WORK: f64 = 1e5;

/// Tuning of [`FaerLdlt`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FaerLdltOptions {
    /// Supernodal or simplicial layout.
    pub kind: FactorKind,
    /// A pivot with |d| ≤ `zero_pivot_tol` is replaced by ±`regularization` (faer's dynamic
    /// regularisation). Absolute, not relative to ‖K‖: the genuine pivots −δc of a regularised
    /// constraint block must never be replaced, whatever the scale of the Hessian (IPOPT's
    /// δc = 1e-8·μ^¼ stays above ~5e-11).
    pub zero_pivot_tol: f64,
    /// The replacement of a (near-)zero pivot. The default 2⁻²⁷ ≈ 7.45e-9 is deliberately
    /// not a round number: replaced pivots are recognised by being exactly ±it.
    pub regularization: f64,
    /// The fill-reducing ordering.
    pub ordering: Ordering,
    /// Serial or parallel numeric factorisation.
    pub threads: FactorThreads,
}

impl Default for FaerLdltOptions {
    fn default() -> Self {
        Self {
            kind: FactorKind::Auto,
            zero_pivot_tol: 1e-13,
            regularization: 2f64.powi(-27),
            ordering: Ordering::Auto,
            threads: FactorThreads::Auto,
        }
    }
}

/// Sparse LDLᵀ (faer, AMD or METIS ordering, no pivoting, serial or parallel by
/// [`FactorThreads`]) meant for the regularised quasi-definite KKT matrix
/// `[[H + δw I, Aᵀ], [A, −δc I]]`.
///
/// The inertia comes from the signs of D. Pivots that are zero up to
/// [`FaerLdltOptions::zero_pivot_tol`] are replaced by a tiny ±δ and counted with that sign
/// (see [`SymmetricSolver::regularized_pivots`]): without pivoting, a variable with a zero
/// diagonal (linear and unbounded, as a collocation model's derivative variables) that AMD
/// eliminates before its constraints gives an exact zero pivot whatever the true inertia, and
/// counting it as a zero eigenvalue would make the IPM perturb a Hessian that needs no
/// perturbation. The factor is then one of K + E (|E| = δ on those pivots), with K's inertia
/// unless K is nearly singular, which the refined solve's residual reveals. On a
/// quasi-definite matrix (δc > 0 and H + δw I positive definite) every pivot is away from zero
/// and the inertia is exact by Sylvester's law: LDLᵀ without pivoting is a congruence.
pub struct FaerLdlt {
    options: FaerLdltOptions,
    state: Option<Analysis>,
}

/// Everything that depends on the pattern, plus the last numeric factor.
struct Analysis {
    pattern_nnz: usize,
    csc: LowerCsc,
    symbolic: SymbolicCholesky<usize>,
    l_values: Vec<f64>,
    mem: MemBuffer,
    /// The parallelism of the numeric factorisation.
    par: Par,
    factored: bool,
    /// Pivots of the last factor replaced by ±`regularization`.
    regularized: usize,
}

impl FaerLdlt {
    /// A solver with the default options.
    pub fn new() -> Self {
        Self::with_options(FaerLdltOptions::default())
    }

    /// A solver with the default options but the fill-reducing `ordering`.
    pub fn with_ordering(ordering: Ordering) -> Self {
        Self::with_options(FaerLdltOptions {
            ordering,
            ..Default::default()
        })
    }

    /// A solver with the given options.
    pub fn with_options(options: FaerLdltOptions) -> Self {
        Self {
            options,
            state: None,
        }
    }

    /// The options in use.
    pub fn options(&self) -> FaerLdltOptions {
        self.options
    }

    /// Whether the current symbolic factor is supernodal (`None` before `analyze`).
    pub fn is_supernodal(&self) -> Option<bool> {
        let state = self.state.as_ref()?;
        Some(matches!(
            state.symbolic.raw(),
            SymbolicCholeskyRaw::Supernodal(_)
        ))
    }
}

impl Default for FaerLdlt {
    fn default() -> Self {
        Self::new()
    }
}

impl SymmetricSolver for FaerLdlt {
    fn name(&self) -> &'static str {
        "faer-ldlt"
    }

    fn analyze(&mut self, pattern: &SymmetricPattern) -> Result<(), LinsolError> {
        self.state = None;
        pattern.validate()?;
        let csc = LowerCsc::new(pattern);
        let symbolic = symbolic_factor(&csc, self.options.kind, self.options.ordering)?;
        let l_values = vec![0.0; symbolic.len_val()];
        let par = parallelism(self.options.threads, &symbolic);
        let mem = MemBuffer::new(scratch(&symbolic, par));
        let pattern_nnz = pattern.nnz();
        let factored = false;
        self.state = Some(Analysis {
            pattern_nnz,
            csc,
            symbolic,
            l_values,
            mem,
            par,
            factored,
            regularized: 0,
        });
        Ok(())
    }

    fn factor(&mut self, values: &[f64]) -> Result<Inertia, LinsolError> {
        let state = self.state.as_mut().ok_or(LinsolError::NotAnalyzed)?;
        state.factored = false;
        check_values(state.pattern_nnz, values)?;
        state.csc.assemble(values);
        let eps = self.options.zero_pivot_tol;
        let delta = self.options.regularization;
        numeric_factor(state, eps, delta)?;
        let (inertia, regularized) = pivot_inertia(&state.symbolic, &state.l_values, delta);
        state.regularized = regularized;
        state.factored = true;
        Ok(inertia)
    }

    fn solve(&mut self, rhs: &mut [f64]) -> Result<(), LinsolError> {
        let state = self.state.as_mut().ok_or(LinsolError::NotAnalyzed)?;
        if !state.factored {
            return Err(LinsolError::NotFactored);
        }
        check_rhs(state.csc.n, rhs)?;
        let n = rhs.len();
        let ldlt = LdltRef::new(&state.symbolic, &state.l_values);
        let x = MatMut::from_column_major_slice_mut(rhs, n, 1);
        ldlt.solve_in_place_with_conj(Conj::No, x, Par::Seq, MemStack::new(&mut state.mem));
        finite_solution(rhs)
    }

    fn needs_quasi_definite(&self) -> bool {
        true
    }

    fn factor_nnz(&self) -> Option<usize> {
        self.state.as_ref().map(|s| s.symbolic.len_val())
    }

    fn regularized_pivots(&self) -> usize {
        self.state.as_ref().map_or(0, |s| s.regularized)
    }

    fn zero_pivot_tol(&self) -> f64 {
        self.options.zero_pivot_tol
    }

    fn set_zero_pivot_tol(&mut self, tol: f64) {
        self.options.zero_pivot_tol = tol;
    }
}

pub(crate) fn finite_solution(x: &[f64]) -> Result<(), LinsolError> {
    if x.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(LinsolError::NonFiniteSolution)
    }
}

fn symbolic_factor(
    csc: &LowerCsc,
    kind: FactorKind,
    ordering: Ordering,
) -> Result<SymbolicCholesky<usize>, LinsolError> {
    let threshold = match kind {
        FactorKind::Auto => SupernodalThreshold::AUTO,
        FactorKind::Supernodal => SupernodalThreshold::FORCE_SUPERNODAL,
        FactorKind::Simplicial => SupernodalThreshold::FORCE_SIMPLICIAL,
    };
    ordering::analyze(csc, ordering, threshold)
}

/// The parallelism `threads` asks for on `symbolic` (see [`FactorThreads`]).
fn parallelism(threads: FactorThreads, symbolic: &SymbolicCholesky<usize>) -> Par {
    let available = rayon::current_num_threads();
    let parallel = match threads {
        FactorThreads::Serial => false,
        FactorThreads::Parallel => true,
        FactorThreads::Auto => {
            ordering::operations(symbolic) >= PARALLEL_MIN_WORK * symbolic.nrows() as f64
        }
    };
    if parallel && available > 1 {
        Par::rayon(available)
    } else {
        Par::Seq
    }
}

fn scratch(symbolic: &SymbolicCholesky<usize>, par: Par) -> StackReq {
    StackReq::any_of(&[
        symbolic.factorize_numeric_ldlt_scratch::<f64>(par, Default::default()),
        symbolic.solve_in_place_scratch::<f64>(1, Par::Seq),
    ])
}

fn numeric_factor(state: &mut Analysis, eps: f64, delta: f64) -> Result<(), LinsolError> {
    let csc = &state.csc;
    let structure =
        SymbolicSparseColMatRef::new_checked(csc.n, csc.n, &csc.col_ptr, None, &csc.row_idx);
    let matrix = SparseColMatRef::new(structure, &csc.values);
    let regularization = LdltRegularization {
        dynamic_regularization_signs: None,
        dynamic_regularization_delta: delta,
        dynamic_regularization_epsilon: eps,
    };
    let stack = MemStack::new(&mut state.mem);
    let result = state.symbolic.factorize_numeric_ldlt(
        &mut state.l_values,
        matrix,
        Side::Lower,
        regularization,
        state.par,
        stack,
        Default::default(),
    );
    result.map_err(|e| LinsolError::Factorization(format!("{e:?}")))?;
    if state.l_values.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(LinsolError::Factorization(
            "factor has non-finite entries (overflow)".into(),
        ))
    }
}

/// Inertia from the signs of D, and how many pivots are regularised (exactly ±`delta`).
///
/// A regularised pivot counts with its sign: the factor is then one of K + E, E diagonal with
/// |E| = δ at those pivots, whose inertia is K's when K has no eigenvalue in (−δ, δ) — and
/// such pivots are what an LDLᵀ without pivoting meets structurally (a variable with a zero
/// diagonal eliminated before its constraints), not only on singular matrices. A singular or
/// nearly singular K shows instead in the refined solve's residual.
fn pivot_inertia(
    symbolic: &SymbolicCholesky<usize>,
    l_values: &[f64],
    delta: f64,
) -> (Inertia, usize) {
    let mut inertia = Inertia::default();
    let mut regularized = 0;
    for d in pivots(symbolic, l_values) {
        regularized += usize::from(d.abs() == delta);
        inertia.count(d, 0.0);
    }
    (inertia, regularized)
}

/// The diagonal D of the factor, in the permuted order (irrelevant for counting signs).
fn pivots(symbolic: &SymbolicCholesky<usize>, l_values: &[f64]) -> Vec<f64> {
    match symbolic.raw() {
        SymbolicCholeskyRaw::Simplicial(s) => s.col_ptr()[..symbolic.nrows()]
            .iter()
            .map(|&p| l_values[p])
            .collect(),
        SymbolicCholeskyRaw::Supernodal(s) => {
            let factor = SupernodalLdltRef::new(s, l_values);
            let mut d = Vec::with_capacity(symbolic.nrows());
            for k in 0..s.n_supernodes() {
                let block = factor.supernode(k).val();
                d.extend((0..block.ncols()).map(|j| block[(j, j)]));
            }
            d
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linsol::ordering::tests::grid;

    /// The pattern and values of a grid Laplacian plus I (positive definite).
    fn laplacian(sides: &[usize]) -> (SymmetricPattern, Vec<f64>) {
        let csc = grid(sides);
        let (mut rows, mut cols, mut values) = (vec![], vec![], vec![]);
        for j in 0..csc.n {
            for &i in &csc.row_idx[csc.col_ptr[j]..csc.col_ptr[j + 1]] {
                rows.push(i);
                cols.push(j);
                values.push(if i == j {
                    1.0 + 2.0 * sides.len() as f64
                } else {
                    -1.0
                });
            }
        }
        (SymmetricPattern::new(csc.n, rows, cols), values)
    }

    fn factor_and_solve(
        threads: FactorThreads,
        pattern: &SymmetricPattern,
        values: &[f64],
    ) -> (Inertia, Vec<f64>, Par) {
        let mut solver = FaerLdlt::with_options(FaerLdltOptions {
            threads,
            ..Default::default()
        });
        solver.analyze(pattern).unwrap();
        let inertia = solver.factor(values).unwrap();
        let mut x: Vec<f64> = (0..pattern.n).map(|i| (i % 7) as f64 - 3.0).collect();
        solver.solve(&mut x).unwrap();
        let par = solver.state.as_ref().unwrap().par;
        (inertia, x, par)
    }

    /// On a 3-D grid (34³: 1.4·10⁵ operations per column) the automatic choice factorises in parallel on two threads, and
    /// the factor solves to the serial one's bits; on a 2-D grid it stays serial.
    #[test]
    fn a_parallel_factorisation_has_the_serial_bits_and_is_chosen_for_3d_grids_only() {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap();
        pool.install(|| {
            let (pattern, values) = laplacian(&[34, 34, 34]);
            let (inertia, serial, par) = factor_and_solve(FactorThreads::Serial, &pattern, &values);
            assert!(matches!(par, Par::Seq));
            assert_eq!(inertia.positive, pattern.n);
            let (auto_inertia, parallel, par) =
                factor_and_solve(FactorThreads::Auto, &pattern, &values);
            assert!(matches!(par, Par::Rayon(_)));
            assert_eq!(auto_inertia, inertia);
            assert!(
                serial
                    .iter()
                    .zip(&parallel)
                    .all(|(a, b)| a.to_bits() == b.to_bits())
            );
            let (pattern, values) = laplacian(&[200, 200]);
            let (_, _, par) = factor_and_solve(FactorThreads::Auto, &pattern, &values);
            assert!(matches!(par, Par::Seq));
        });
    }
}
