//! Multifrontal sparse LDLᵀ with threshold pivoting and delayed pivots.
//!
//! The assembly tree is faer's supernodal elimination structure of the matrix, ordered by AMD
//! or METIS ([`super::ordering`]): one dense front per supernode, holding the supernode's
//! columns (fully summed) and the rows of its pattern. Fronts are factorised children first ([`front`]); a child's Schur complement
//! is added into its parent's front (extend-add), and the columns a child could not pivot
//! stably are delayed into the parent's fully-summed set (Duff & Reid 1983, the scheme of MA27
//! and MA57, which IPOPT uses). Unlike [`super::FaerLdlt`] this needs no quasi-definite form:
//! a KKT matrix with δ_c = 0 and zero diagonals on its linear variables is factorised with 2×2
//! pivots, and the inertia is exact up to the zero tolerance.

mod front;

use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::linalg::cholesky::SymbolicCholeskyRaw;

use super::csc::LowerCsc;
use super::faer_ldlt::finite_solution;
use super::ordering::{self, Ordering};
use super::pattern::{check_rhs, check_values};
use super::{Inertia, LinsolError, SymmetricPattern, SymmetricSolver};
use front::{Front, Pivot, pivot_width};

/// Tuning of [`MultifrontalLdlt`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MultifrontalOptions {
    /// The threshold u of the pivot test, in (0, 0.5]: larger is more stable and delays more
    /// pivots. Default 1e-8, IPOPT's `ma27_pivtol`/`ma57_pivtol`.
    pub pivot_tol: f64,
    /// The largest threshold [`SymmetricSolver::increase_quality`] raises `pivot_tol` to
    /// (each call takes u to u^¾). Default 1e-4, IPOPT's `ma27_pivtolmax`.
    pub pivot_tol_max: f64,
    /// A pivot with |d| ≤ `zero_pivot_tol` is never chosen by the test; one forced at a root
    /// front counts as a zero eigenvalue. Absolute, as [`super::FaerLdltOptions::zero_pivot_tol`].
    pub zero_pivot_tol: f64,
    /// Fully-summed columns of a front are pivoted in blocks of this many (≥ 1): pivots are
    /// searched and eliminated column by column inside a block, and each block updates the
    /// columns after it by one matrix product (a 2×2 partner beyond the block is brought
    /// into it). Default 32.
    pub block_size: usize,
    /// The fill-reducing ordering of the assembly tree.
    pub ordering: Ordering,
}

impl Default for MultifrontalOptions {
    fn default() -> Self {
        Self {
            pivot_tol: 1e-8,
            pivot_tol_max: 1e-4,
            zero_pivot_tol: 1e-13,
            block_size: 32,
            ordering: Ordering::Auto,
        }
    }
}

/// Sparse LDLᵀ with 1×1 and 2×2 threshold pivoting (see the module documentation),
/// `Par::Seq`: the same input gives the same bits.
pub struct MultifrontalLdlt {
    options: MultifrontalOptions,
    state: Option<Analysis>,
}

/// One node of the assembly tree.
struct Supernode {
    /// First and past-the-last (permuted) column.
    begin: usize,
    end: usize,
    /// Permuted rows below the supernode, sorted.
    pattern: Vec<usize>,
    parent: Option<usize>,
    children: Vec<usize>,
    /// Original entries summed into this front: (CSC slot, local row, local column) in the
    /// layout without delayed columns.
    entries: Vec<(usize, usize, usize)>,
}

/// Everything that depends on the pattern, plus the last numeric factor.
struct Analysis {
    pattern_nnz: usize,
    csc: LowerCsc,
    /// `fwd[p]` is the original index at permuted position p.
    fwd: Vec<usize>,
    supernodes: Vec<Supernode>,
    factor: Option<Factor>,
    work: Workspace,
}

/// The factors of all fronts, stored back to back.
#[derive(Default)]
struct Factor {
    fronts: Vec<FrontSpan>,
    /// Permuted global index of each front position, pivots first.
    idx: Vec<usize>,
    /// Each front's first `width` columns (all `size` rows): L below the diagonal.
    l: Vec<f64>,
    pivots: Vec<Pivot>,
}

/// Where one front's factor lies in [`Factor`].
struct FrontSpan {
    idx: usize,
    size: usize,
    width: usize,
    l: usize,
    pivots: std::ops::Range<usize>,
}

/// What a front passes to its parent: its trailing block, delayed columns first.
struct Contribution {
    idx: Vec<usize>,
    delayed: usize,
    /// Lower triangle, column-major, idx.len() squared.
    a: Vec<f64>,
}

/// Buffers reused from front to front and factorisation to factorisation.
#[derive(Default)]
struct Workspace {
    /// Position of a permuted index in the front being assembled.
    position: Vec<usize>,
    front: Vec<f64>,
    idx: Vec<usize>,
    update: front::UpdateScratch,
    /// One front's slice of the solution (solves).
    local: Vec<f64>,
}

impl MultifrontalLdlt {
    /// A solver with the default options.
    pub fn new() -> Self {
        Self::with_options(MultifrontalOptions::default())
    }

    /// A solver with the given options.
    pub fn with_options(options: MultifrontalOptions) -> Self {
        Self {
            options,
            state: None,
        }
    }
}

impl Default for MultifrontalLdlt {
    fn default() -> Self {
        Self::new()
    }
}

impl SymmetricSolver for MultifrontalLdlt {
    fn name(&self) -> &'static str {
        "multifrontal-ldlt"
    }

    fn analyze(&mut self, pattern: &SymmetricPattern) -> Result<(), LinsolError> {
        self.state = None;
        pattern.validate()?;
        let csc = LowerCsc::new(pattern);
        let (fwd, supernodes) = assembly_tree(&csc, self.options.ordering)?;
        self.state = Some(Analysis {
            pattern_nnz: pattern.nnz(),
            work: Workspace {
                position: vec![0; csc.n],
                ..Default::default()
            },
            csc,
            fwd,
            supernodes,
            factor: None,
        });
        Ok(())
    }

    fn factor(&mut self, values: &[f64]) -> Result<Inertia, LinsolError> {
        let state = self.state.as_mut().ok_or(LinsolError::NotAnalyzed)?;
        let mut factor = state.factor.take().unwrap_or_default();
        check_values(state.pattern_nnz, values)?;
        state.csc.assemble(values);
        factor_tree(state, self.options, &mut factor);
        if !factor.l.iter().all(|v| v.is_finite()) {
            return Err(LinsolError::Factorization(
                "factor has non-finite entries (overflow)".into(),
            ));
        }
        let zero_tol = self.options.zero_pivot_tol;
        let mut inertia = Inertia::default();
        for pivot in &factor.pivots {
            match *pivot {
                Pivot::One(d) => inertia.count(d, zero_tol),
                Pivot::Two(a, b, c) => inertia.count_block(a, b, c, zero_tol),
            }
        }
        state.factor = Some(factor);
        Ok(inertia)
    }

    fn solve(&mut self, rhs: &mut [f64]) -> Result<(), LinsolError> {
        let state = self.state.as_mut().ok_or(LinsolError::NotAnalyzed)?;
        let factor = state.factor.as_ref().ok_or(LinsolError::NotFactored)?;
        check_rhs(state.csc.n, rhs)?;
        let mut x: Vec<f64> = state.fwd.iter().map(|&o| rhs[o]).collect();
        let local = &mut state.work.local;
        for span in &factor.fronts {
            forward(factor, span, &mut x, local, self.options.zero_pivot_tol);
        }
        for span in factor.fronts.iter().rev() {
            backward(factor, span, &mut x, local);
        }
        for (&o, xi) in state.fwd.iter().zip(&x) {
            rhs[o] = *xi;
        }
        finite_solution(rhs)
    }

    fn factor_nnz(&self) -> Option<usize> {
        let factor = self.state.as_ref()?.factor.as_ref()?;
        Some(factor.l.len())
    }

    fn zero_pivot_tol(&self) -> f64 {
        self.options.zero_pivot_tol
    }

    fn set_zero_pivot_tol(&mut self, tol: f64) {
        self.options.zero_pivot_tol = tol;
    }

    fn increase_quality(&mut self) -> bool {
        let o = &mut self.options;
        if o.pivot_tol >= o.pivot_tol_max {
            return false;
        }
        o.pivot_tol = o.pivot_tol.powf(0.75).min(o.pivot_tol_max);
        true
    }
}

/// The AMD permutation and faer's supernodes as an assembly tree, with each original entry
/// filed under the front it is summed into.
fn assembly_tree(
    csc: &LowerCsc,
    ordering: Ordering,
) -> Result<(Vec<usize>, Vec<Supernode>), LinsolError> {
    let symbolic = ordering::analyze(csc, ordering, SupernodalThreshold::FORCE_SUPERNODAL)?;
    let (fwd, inv) = match symbolic.perm() {
        Some(perm) => {
            let (fwd, inv) = perm.arrays();
            (fwd.to_vec(), inv.to_vec())
        }
        None => ((0..csc.n).collect(), (0..csc.n).collect()),
    };
    let column = |begin: usize, end: usize, pattern: &[usize]| Supernode {
        begin,
        end,
        pattern: pattern.to_vec(),
        parent: None,
        children: Vec::new(),
        entries: Vec::new(),
    };
    // faer falls back to the simplicial layout when no column has fill (a diagonal matrix):
    // then every column is a supernode of its own (its first stored row is the diagonal).
    let mut supernodes: Vec<Supernode> = match symbolic.raw() {
        SymbolicCholeskyRaw::Supernodal(s) => (0..s.n_supernodes())
            .map(|k| {
                column(
                    s.supernode_begin()[k],
                    s.supernode_end()[k],
                    s.supernode(k).pattern(),
                )
            })
            .collect(),
        SymbolicCholeskyRaw::Simplicial(s) => (0..csc.n)
            .map(|j| {
                column(
                    j,
                    j + 1,
                    &s.row_idx()[s.col_ptr()[j] + 1..s.col_ptr()[j + 1]],
                )
            })
            .collect(),
    };
    let mut owner = vec![0; csc.n];
    for (k, sn) in supernodes.iter().enumerate() {
        owner[sn.begin..sn.end].fill(k);
    }
    for k in 0..supernodes.len() {
        if let Some(&first) = supernodes[k].pattern.first() {
            let parent = owner[first];
            if parent <= k {
                return Err(LinsolError::Analysis(
                    "a supernode's parent precedes it (the fronts need children first)".into(),
                ));
            }
            supernodes[k].parent = Some(parent);
            supernodes[parent].children.push(k);
        }
    }
    for col in 0..csc.n {
        for slot in csc.col_ptr[col]..csc.col_ptr[col + 1] {
            let (r, c) = (inv[csc.row_idx[slot]], inv[col]);
            let (hi, lo) = (r.max(c), r.min(c));
            let sn = &mut supernodes[owner[lo]];
            let local_hi = if hi < sn.end {
                hi - sn.begin
            } else {
                let p = sn.pattern.binary_search(&hi).map_err(|_| {
                    LinsolError::Analysis("an entry lies outside its supernode's pattern".into())
                })?;
                sn.end - sn.begin + p
            };
            sn.entries.push((slot, local_hi, lo - sn.begin));
        }
    }
    Ok((fwd, supernodes))
}

/// Factorises every front, children before parents (faer numbers a parent after its children),
/// into `factor` (its buffers reused).
fn factor_tree(state: &mut Analysis, options: MultifrontalOptions, factor: &mut Factor) {
    let (csc, work) = (&state.csc, &mut state.work);
    factor.fronts.clear();
    factor.idx.clear();
    factor.l.clear();
    factor.pivots.clear();
    let mut pending: Vec<Option<Contribution>> =
        (0..state.supernodes.len()).map(|_| None).collect();
    for (k, sn) in state.supernodes.iter().enumerate() {
        let own = sn.end - sn.begin;
        work.idx.clear();
        work.idx.extend(sn.begin..sn.end);
        for &c in &sn.children {
            if let Some(child) = &pending[c] {
                work.idx.extend_from_slice(&child.idx[..child.delayed]);
            }
        }
        let delayed = work.idx.len() - own;
        work.idx.extend_from_slice(&sn.pattern);
        let size = work.idx.len();
        work.front.clear();
        work.front.resize(size * size, 0.0);
        let shift = |p: usize| if p < own { p } else { p + delayed };
        for &(slot, r, c) in &sn.entries {
            work.front[shift(r) + shift(c) * size] += csc.values[slot];
        }
        for (p, &g) in work.idx.iter().enumerate() {
            work.position[g] = p;
        }
        for &c in &sn.children {
            if let Some(child) = pending[c].take() {
                extend_add(&mut work.front, size, &child, &work.position);
            }
        }
        let nfs = own + delayed;
        let mut front = Front {
            size,
            nfs,
            a: &mut work.front,
            idx: &mut work.idx,
        };
        let first_pivot = factor.pivots.len();
        front.factor(
            &options,
            sn.parent.is_none(),
            &mut factor.pivots,
            &mut work.update,
        );
        let width = pivot_width(&factor.pivots[first_pivot..]);
        if sn.parent.is_some() {
            pending[k] = Some(contribution(&work.front, &work.idx, width, nfs - width));
        }
        factor.fronts.push(FrontSpan {
            idx: factor.idx.len(),
            size,
            width,
            l: factor.l.len(),
            pivots: first_pivot..factor.pivots.len(),
        });
        factor.idx.extend_from_slice(&work.idx);
        factor.l.extend_from_slice(&work.front[..width * size]);
    }
}

/// Adds a child's contribution into the front `a` (lower triangle, dimension `size`).
fn extend_add(a: &mut [f64], size: usize, child: &Contribution, position: &[usize]) {
    let t = child.idx.len();
    for jj in 0..t {
        let pj = position[child.idx[jj]];
        let column = &child.a[jj * t..(jj + 1) * t];
        for (ii, &v) in column.iter().enumerate().skip(jj) {
            let pi = position[child.idx[ii]];
            let (r, c) = if pi >= pj { (pi, pj) } else { (pj, pi) };
            a[r + c * size] += v;
        }
    }
}

/// The trailing block of a factorised front from position `width` on.
fn contribution(a: &[f64], idx: &[usize], width: usize, delayed: usize) -> Contribution {
    let size = idx.len();
    let t = size - width;
    let mut block = vec![0.0; t * t];
    for jj in 0..t {
        let from = (width + jj) + (width + jj) * size;
        block[jj + jj * t..(jj + 1) * t].copy_from_slice(&a[from..from + t - jj]);
    }
    Contribution {
        idx: idx[width..].to_vec(),
        delayed,
        a: block,
    }
}

/// Forward substitution with one front's L, then D⁻¹ on its pivots (a zero pivot's inverse
/// taken as 0).
fn forward(factor: &Factor, span: &FrontSpan, x: &mut [f64], local: &mut Vec<f64>, zero_tol: f64) {
    let size = span.size;
    let idx = &factor.idx[span.idx..span.idx + size];
    let l = &factor.l[span.l..span.l + span.width * size];
    local.clear();
    local.extend(idx.iter().map(|&g| x[g]));
    let mut k = 0;
    for pivot in &factor.pivots[span.pivots.clone()] {
        let width = pivot.width();
        for c in k..k + width {
            let xc = local[c];
            let column = &l[c * size + k + width..(c + 1) * size];
            for (xi, lic) in local[k + width..].iter_mut().zip(column) {
                *xi -= lic * xc;
            }
        }
        match *pivot {
            Pivot::One(d) => {
                local[k] = if d.abs() > zero_tol {
                    local[k] / d
                } else {
                    0.0
                }
            }
            Pivot::Two(a, b, c) => {
                let det = a * c - b * b;
                let (x1, x2) = (local[k], local[k + 1]);
                local[k] = (c * x1 - b * x2) / det;
                local[k + 1] = (a * x2 - b * x1) / det;
            }
        }
        k += width;
    }
    for (&g, v) in idx.iter().zip(local.iter()) {
        x[g] = *v;
    }
}

/// Backward substitution with one front's Lᵀ on its pivot positions.
fn backward(factor: &Factor, span: &FrontSpan, x: &mut [f64], local: &mut Vec<f64>) {
    let size = span.size;
    let idx = &factor.idx[span.idx..span.idx + size];
    let l = &factor.l[span.l..span.l + span.width * size];
    local.clear();
    local.extend(idx.iter().map(|&g| x[g]));
    let mut end = span.width;
    for pivot in factor.pivots[span.pivots.clone()].iter().rev() {
        let k = end - pivot.width();
        for c in k..end {
            let column = &l[c * size + end..(c + 1) * size];
            let sum: f64 = column.iter().zip(&local[end..]).map(|(a, b)| a * b).sum();
            local[c] -= sum;
        }
        end = k;
    }
    for (&g, v) in idx[..span.width].iter().zip(local.iter()) {
        x[g] = *v;
    }
}
