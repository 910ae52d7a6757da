//! Sparse Jacobians and Hessians of element-structured functions.
//!
//! A function `y = Σ_e P_e f_e(x[vars_e])` is a sum of elements; element `e` reads only its
//! variables `vars_e` and adds into its output rows `rows_e` (any rows, in any order). Each
//! element is differentiated with duals sized to its own variables (see [`super::drivers`]),
//! so the cost of a Jacobian or Hessian follows the element sizes, not n. Patterns and the scatter maps from each element's
//! dense local block into the global sparse values are computed once.

use super::drivers::{
    MAX_FUSED_VARS, jacobian_and_hessians_into, jacobian_into, weighted_hessian_into,
};
use super::fd::{self, Scheme};
use super::function::VectorFn;
use super::{EvalResult, Scalar};
use rayon::prelude::*;
use serde::Serialize;
use std::collections::BTreeMap;
use thiserror::Error;

/// One element: the variables it reads (in its local order) and the output rows it adds into.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Element {
    /// Global indices of the variables, in the order the element function receives them.
    pub vars: Vec<usize>,
    /// Output rows the element's local outputs are added into, in local output order.
    pub rows: Vec<usize>,
}

/// An element-structured function, written once for every [`Scalar`]. Elements are evaluated
/// in parallel on the current rayon pool, so the function is shared between threads (`Sync`).
pub trait ElementFn: Sync {
    /// The most variables any element has (default: no bound); see
    /// [`VectorFn::MAX_INPUTS`](super::VectorFn::MAX_INPUTS).
    const MAX_ELEMENT_VARS: usize = usize::MAX;
    /// The fewest variables any element has (default 0); see
    /// [`VectorFn::MIN_INPUTS`](super::VectorFn::MIN_INPUTS).
    const MIN_ELEMENT_VARS: usize = 0;
    /// Evaluates element `e` at its local variables `x` into its local outputs `out`
    /// (`out.len() == rows_e.len()`).
    fn eval_element<D: Scalar>(&self, e: usize, x: &[D], out: &mut [D]) -> EvalResult<()>;
}

/// A fixed sparsity pattern in coordinate form: entries in range, sorted by column then row,
/// without duplicates. The invariant is kept by the constructors; [`find`](Self::find) and
/// the KKT assembly rely on it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct SparsityPattern {
    nrows: usize,
    ncols: usize,
    rows: Vec<usize>,
    cols: Vec<usize>,
}

/// The positions of a [`SparsityPattern`]'s entries by column, for look-ups by the
/// thousand (the AMPL reader's scatter maps: one per element entry).
#[derive(Debug, Clone)]
pub struct PatternLocator<'a> {
    rows: &'a [usize],
    column_start: Vec<usize>,
}

impl PatternLocator<'_> {
    /// Position of entry `(row, col)` in the value array, if it is in the pattern (as
    /// [`SparsityPattern::find`]).
    pub fn find(&self, row: usize, col: usize) -> Option<usize> {
        let (start, end) = (*self.column_start.get(col)?, self.column_start[col + 1]);
        self.rows[start..end]
            .binary_search(&row)
            .ok()
            .map(|k| start + k)
    }
}

/// Row and column indices that do not form a [`SparsityPattern`].
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum PatternError {
    /// The index lists differ in length.
    #[error("{rows} row indices but {cols} column indices")]
    Lengths {
        /// Number of row indices.
        rows: usize,
        /// Number of column indices.
        cols: usize,
    },
    /// An entry lies outside the pattern's dimensions.
    #[error("entry {entry}, ({row}, {col}), is out of range of a {nrows} x {ncols} pattern")]
    OutOfRange {
        /// Entry index.
        entry: usize,
        /// Its row.
        row: usize,
        /// Its column.
        col: usize,
        /// Rows of the pattern.
        nrows: usize,
        /// Columns of the pattern.
        ncols: usize,
    },
    /// An entry does not follow its predecessor in column-then-row order.
    #[error(
        "entry {entry}, ({row}, {col}), is out of order (entries are sorted by column, then row, without duplicates)"
    )]
    OutOfOrder {
        /// Entry index.
        entry: usize,
        /// Its row.
        row: usize,
        /// Its column.
        col: usize,
    },
}

impl SparsityPattern {
    /// The pattern with entries `(rows[k], cols[k])` of an `nrows` × `ncols` matrix; the
    /// entries must be in range and sorted by column, then row, without duplicates (the value
    /// arrays of an NLP follow this order).
    pub fn new(
        nrows: usize,
        ncols: usize,
        rows: Vec<usize>,
        cols: Vec<usize>,
    ) -> Result<Self, PatternError> {
        if rows.len() != cols.len() {
            return Err(PatternError::Lengths {
                rows: rows.len(),
                cols: cols.len(),
            });
        }
        let mut previous = None;
        for (entry, (&row, &col)) in rows.iter().zip(&cols).enumerate() {
            if row >= nrows || col >= ncols {
                let (nrows, ncols) = (nrows, ncols);
                return Err(PatternError::OutOfRange {
                    entry,
                    row,
                    col,
                    nrows,
                    ncols,
                });
            }
            if previous.is_some_and(|p| p >= (col, row)) {
                return Err(PatternError::OutOfOrder { entry, row, col });
            }
            previous = Some((col, row));
        }
        Ok(Self {
            nrows,
            ncols,
            rows,
            cols,
        })
    }

    /// The `nrows` × `ncols` pattern without entries.
    pub fn empty(nrows: usize, ncols: usize) -> Self {
        Self {
            nrows,
            ncols,
            rows: Vec::new(),
            cols: Vec::new(),
        }
    }

    /// The dense `nrows` × `ncols` pattern (every entry, column by column).
    pub fn dense(nrows: usize, ncols: usize) -> Self {
        Self {
            nrows,
            ncols,
            rows: (0..ncols).flat_map(|_| 0..nrows).collect(),
            cols: (0..ncols)
                .flat_map(|c| std::iter::repeat_n(c, nrows))
                .collect(),
        }
    }

    /// The lower triangle of the dense `n` × `n` pattern, column by column.
    pub fn dense_lower(n: usize) -> Self {
        Self {
            nrows: n,
            ncols: n,
            rows: (0..n).flat_map(|c| c..n).collect(),
            cols: (0..n).flat_map(|c| std::iter::repeat_n(c, n - c)).collect(),
        }
    }

    /// Number of rows.
    pub fn nrows(&self) -> usize {
        self.nrows
    }

    /// Number of columns.
    pub fn ncols(&self) -> usize {
        self.ncols
    }

    /// Row index of each entry.
    pub fn rows(&self) -> &[usize] {
        &self.rows
    }

    /// Column index of each entry.
    pub fn cols(&self) -> &[usize] {
        &self.cols
    }

    /// The entries `(row, col)` in order.
    pub fn entries(&self) -> impl ExactSizeIterator<Item = (usize, usize)> + '_ {
        self.rows.iter().copied().zip(self.cols.iter().copied())
    }

    /// out += A x for the matrix A with this pattern and `values`.
    pub fn add_times(&self, values: &[f64], x: &[f64], out: &mut [f64]) {
        for ((r, c), v) in self.entries().zip(values) {
            out[r] += v * x[c];
        }
    }

    /// out += Aᵀ y for the matrix A with this pattern and `values`.
    pub fn add_transpose_times(&self, values: &[f64], y: &[f64], out: &mut [f64]) {
        for ((r, c), v) in self.entries().zip(values) {
            out[c] += v * y[r];
        }
    }

    /// Number of structural non-zeros.
    pub fn nnz(&self) -> usize {
        self.rows.len()
    }

    /// Position of entry `(row, col)` in the value array, if it is in the pattern.
    pub fn find(&self, row: usize, col: usize) -> Option<usize> {
        let start = self.cols.partition_point(|&c| c < col);
        let end = self.cols.partition_point(|&c| c <= col);
        self.rows[start..end]
            .binary_search(&row)
            .ok()
            .map(|k| start + k)
    }

    /// A [`PatternLocator`] for many look-ups: [`find`](Self::find) searches the column
    /// indices for each, the locator finds the column in O(1).
    pub fn locator(&self) -> PatternLocator<'_> {
        let mut column_start = vec![0; self.ncols + 1];
        for &c in &self.cols {
            column_start[c + 1] += 1;
        }
        for c in 0..self.ncols {
            column_start[c + 1] += column_start[c];
        }
        PatternLocator {
            rows: &self.rows,
            column_start,
        }
    }

    /// The entries `keep` selects, in order, as a pattern with `nrows` rows.
    pub(crate) fn filtered(&self, nrows: usize, keep: impl Fn(usize, usize) -> bool) -> Self {
        let (rows, cols) = self.entries().filter(|&(r, c)| keep(r, c)).unzip();
        Self::new(nrows, self.ncols, rows, cols).expect("a subsequence keeps the order")
    }

    /// Builds the pattern of a set of entries and returns, for each input entry, its slot.
    fn from_entries(nrows: usize, ncols: usize, entries: &[(usize, usize)]) -> (Self, Vec<usize>) {
        let mut index: BTreeMap<(usize, usize), usize> =
            entries.iter().map(|&(r, c)| ((c, r), 0)).collect();
        let (mut rows, mut cols) = (
            Vec::with_capacity(index.len()),
            Vec::with_capacity(index.len()),
        );
        for (k, (&(c, r), slot)) in index.iter_mut().enumerate() {
            *slot = k;
            rows.push(r);
            cols.push(c);
        }
        let slots = entries.iter().map(|&(r, c)| index[&(c, r)]).collect();
        (
            Self {
                nrows,
                ncols,
                rows,
                cols,
            },
            slots,
        )
    }
}

/// An element structure is invalid.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum StructureError {
    /// An element names a variable index ≥ n.
    #[error("element {element}: variable index {var} out of range (n = {n})")]
    VariableOutOfRange {
        /// Element index.
        element: usize,
        /// Offending variable index.
        var: usize,
        /// Number of variables.
        n: usize,
    },
    /// An element names an output row ≥ m.
    #[error("element {element}: output row {row} out of range (m = {m})")]
    RowOutOfRange {
        /// Element index.
        element: usize,
        /// Offending row.
        row: usize,
        /// Number of outputs.
        m: usize,
    },
    /// An element lists an output row twice.
    #[error("element {element}: output row {row} listed twice")]
    DuplicateRow {
        /// Element index.
        element: usize,
        /// Repeated row.
        row: usize,
    },
    /// An element lists a variable twice.
    #[error("element {element}: variable {var} listed twice")]
    DuplicateVariable {
        /// Element index.
        element: usize,
        /// Repeated variable index.
        var: usize,
    },
}

/// How local derivatives of an element are obtained.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LocalDerivatives {
    /// Exact, by forward-mode AD.
    Exact,
    /// Finite differences with relative step `h`.
    FiniteDifference {
        /// Difference scheme.
        scheme: Scheme,
        /// Relative step.
        h: f64,
    },
}

/// The element list of a function with n inputs and m outputs, validated.
#[derive(Debug, Clone)]
pub struct ElementStructure {
    n: usize,
    m: usize,
    ids: Vec<usize>,
    elements: Vec<Element>,
}

impl ElementStructure {
    /// Validates `elements` (pairs of the id passed to [`ElementFn::eval_element`] and the
    /// element) for a function `Rⁿ → Rᵐ`.
    pub fn new(
        n: usize,
        m: usize,
        elements: Vec<(usize, Element)>,
    ) -> Result<Self, StructureError> {
        for (id, e) in &elements {
            let mut rows = e.rows.clone();
            rows.sort_unstable();
            if let Some(&row) = rows.iter().find(|&&r| r >= m) {
                return Err(StructureError::RowOutOfRange {
                    element: *id,
                    row,
                    m,
                });
            }
            if let Some(w) = rows.windows(2).find(|w| w[0] == w[1]) {
                return Err(StructureError::DuplicateRow {
                    element: *id,
                    row: w[0],
                });
            }
            let mut seen = e.vars.clone();
            seen.sort_unstable();
            if let Some(&var) = seen.iter().find(|&&v| v >= n) {
                return Err(StructureError::VariableOutOfRange {
                    element: *id,
                    var,
                    n,
                });
            }
            if let Some(w) = seen.windows(2).find(|w| w[0] == w[1]) {
                return Err(StructureError::DuplicateVariable {
                    element: *id,
                    var: w[0],
                });
            }
        }
        let (ids, elements) = elements.into_iter().unzip();
        Ok(Self {
            n,
            m,
            ids,
            elements,
        })
    }

    /// Number of variables.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Number of outputs.
    pub fn m(&self) -> usize {
        self.m
    }

    /// The elements with their ids.
    pub fn iter(&self) -> impl Iterator<Item = (usize, &Element)> {
        self.ids.iter().copied().zip(&self.elements)
    }

    /// Sums every element's outputs, evaluated in `f64`, into `out` (length m).
    pub fn values<F: ElementFn>(&self, f: &F, x: &[f64], out: &mut [f64]) -> EvalResult<()> {
        let local = self.per_element(&|e| e.rows.len(), &|id, e, y| {
            f.eval_element(id, &gather(x, &e.vars), y)
        })?;
        out.fill(0.0);
        for (e, y) in self.elements.iter().zip(local.windows()) {
            for (&r, v) in e.rows.iter().zip(y) {
                out[r] += v;
            }
        }
        Ok(())
    }

    /// `work(id, element, out)` for every element in parallel on the current rayon pool, each
    /// writing its own window of `size(element)` entries. The first error in element order is
    /// returned, so the outcome does not depend on the number of threads. Fewer than
    /// [`PARALLEL_MIN_ELEMENTS`] elements are evaluated in order on the calling thread: the
    /// same bits, without the hand-over to the pool that costs more than a small model's work.
    ///
    /// `work` is a trait object so that the parallel iteration is compiled once, here, and
    /// not once per element function (one virtual call per element, next to its AD pass).
    fn per_element(
        &self,
        size: &dyn Fn(&Element) -> usize,
        work: &ElementWork<'_>,
    ) -> EvalResult<Windows> {
        let mut local = Windows::new(self.elements.iter().map(size));
        let windows = local.windows_mut();
        if self.elements.len() < PARALLEL_MIN_ELEMENTS {
            for (out, (&id, e)) in windows.into_iter().zip(self.ids.iter().zip(&self.elements)) {
                work(id, e, out)?;
            }
            return Ok(local);
        }
        let outcomes: Vec<EvalResult<()>> = windows
            .into_par_iter()
            .zip(self.ids.par_iter().zip(&self.elements))
            .map(|(out, (&id, e))| work(id, e, out))
            .collect();
        outcomes.into_iter().collect::<EvalResult<()>>()?;
        Ok(local)
    }
}

/// The fewest elements evaluated in parallel ([`ElementStructure::per_element`]).
pub const PARALLEL_MIN_ELEMENTS: usize = 16;

/// What [`ElementStructure::per_element`] does for element `id` into its output window.
type ElementWork<'a> = dyn Fn(usize, &Element, &mut [f64]) -> EvalResult<()> + Sync + 'a;

/// One flat buffer cut into consecutive windows, one per element.
struct Windows {
    flat: Vec<f64>,
    ends: Vec<usize>,
}

impl Windows {
    fn new(sizes: impl Iterator<Item = usize>) -> Self {
        let ends: Vec<usize> = sizes
            .scan(0, |end, len| {
                *end += len;
                Some(*end)
            })
            .collect();
        let flat = vec![0.0; ends.last().copied().unwrap_or(0)];
        Self { flat, ends }
    }

    fn windows(&self) -> impl Iterator<Item = &[f64]> {
        let starts = std::iter::once(0).chain(self.ends.iter().copied());
        starts.zip(&self.ends).map(|(a, &b)| &self.flat[a..b])
    }

    fn windows_mut(&mut self) -> Vec<&mut [f64]> {
        let mut rest = self.flat.as_mut_slice();
        let mut start = 0;
        let mut out = Vec::with_capacity(self.ends.len());
        for &end in &self.ends {
            let (window, tail) = std::mem::take(&mut rest).split_at_mut(end - start);
            out.push(window);
            rest = tail;
            start = end;
        }
        out
    }
}

/// The entries of `x` at `vars`.
fn gather(x: &[f64], vars: &[usize]) -> Vec<f64> {
    vars.iter().map(|&v| x[v]).collect()
}

/// One element viewed as a dense [`VectorFn`] of its local variables.
struct ElementView<'a, F> {
    f: &'a F,
    id: usize,
    len_out: usize,
}

impl<F: ElementFn> VectorFn for ElementView<'_, F> {
    const MAX_INPUTS: usize = F::MAX_ELEMENT_VARS;
    const MIN_INPUTS: usize = F::MIN_ELEMENT_VARS;
    fn len_out(&self) -> usize {
        self.len_out
    }
    fn eval<D: Scalar>(&self, x: &[D], out: &mut [D]) -> EvalResult<()> {
        self.f.eval_element(self.id, x, out)
    }
}

/// Sparse Jacobian of an element-structured function: pattern and scatter map built once.
#[derive(Debug, Clone)]
pub struct SparseJacobian {
    structure: ElementStructure,
    pattern: SparsityPattern,
    /// Per element, the slot of each local entry (local row-major rows × vars).
    slots: Vec<Vec<usize>>,
}

impl SparseJacobian {
    /// Builds the Jacobian pattern (union of every element's rows × vars).
    pub fn new(structure: ElementStructure) -> Self {
        let mut entries = Vec::new();
        for (_, e) in structure.iter() {
            for &r in &e.rows {
                entries.extend(e.vars.iter().map(|&v| (r, v)));
            }
        }
        let (pattern, flat) = SparsityPattern::from_entries(structure.m, structure.n, &entries);
        let slots = split_slots(
            &flat,
            structure.iter().map(|(_, e)| e.rows.len() * e.vars.len()),
        );
        Self {
            structure,
            pattern,
            slots,
        }
    }

    /// The element structure.
    pub fn structure(&self) -> &ElementStructure {
        &self.structure
    }

    /// The Jacobian's sparsity pattern.
    pub fn pattern(&self) -> &SparsityPattern {
        &self.pattern
    }

    /// Jacobian values at `x` (in pattern order).
    pub fn eval<F: ElementFn>(
        &self,
        f: &F,
        x: &[f64],
        how: LocalDerivatives,
        vals: &mut [f64],
    ) -> EvalResult<()> {
        let local =
            self.structure
                .per_element(&|e| e.rows.len() * e.vars.len(), &|id, e, jac| {
                    let view = ElementView {
                        f,
                        id,
                        len_out: e.rows.len(),
                    };
                    local_jacobian(&view, &gather(x, &e.vars), how, jac)
                })?;
        self.scatter(&local, vals);
        Ok(())
    }

    /// Adds each element's local row-major block into the pattern-order values.
    fn scatter(&self, local: &Windows, vals: &mut [f64]) {
        vals.fill(0.0);
        for (slots, block) in self.slots.iter().zip(local.windows()) {
            for (slot, value) in slots.iter().zip(block) {
                vals[*slot] += value;
            }
        }
    }
}

impl SparseJacobian {
    /// Exact Jacobian values at `x` like [`eval`](Self::eval), and, for every element of at
    /// most six variables, each output's Hessian from the same second-order pass, kept in
    /// `kept` for a [`SparseHessian::eval_kept`] at the same point. A Hessian that follows a
    /// Jacobian at the same point — every iteration of an interior-point method — then costs
    /// no evaluation of those elements. Which elements are kept depends on the structure
    /// alone, so the values are the same whatever the order of calls.
    pub fn eval_keeping_hessians<F: ElementFn>(
        &self,
        f: &F,
        x: &[f64],
        vals: &mut [f64],
        kept: &mut ElementHessians,
    ) -> EvalResult<()> {
        // Each window: the row-major Jacobian block, then (if kept) each row's packed Hessian.
        let jacobian_len = |e: &Element| e.rows.len() * e.vars.len();
        let kept_len = |e: &Element| fused_size(e.vars.len()).map_or(0, |p| e.rows.len() * p);
        kept.x.clear();
        let local =
            self.structure
                .per_element(&|e| jacobian_len(e) + kept_len(e), &|id, e, out| {
                    let view = ElementView {
                        f,
                        id,
                        len_out: e.rows.len(),
                    };
                    let xl = gather(x, &e.vars);
                    let (jac, hessians) = out.split_at_mut(jacobian_len(e));
                    if hessians.is_empty() {
                        local_jacobian(&view, &xl, LocalDerivatives::Exact, jac)
                    } else {
                        let mut values = vec![0.0; e.rows.len()];
                        jacobian_and_hessians_into(&view, &xl, &mut values, jac, hessians)
                    }
                })?;
        vals.fill(0.0);
        kept.local.clear();
        for ((slots, window), e) in self
            .slots
            .iter()
            .zip(local.windows())
            .zip(self.structure.elements.iter())
        {
            let (jac, hessians) = window.split_at(jacobian_len(e));
            for (slot, value) in slots.iter().zip(jac) {
                vals[*slot] += value;
            }
            kept.local.push(hessians.to_vec());
        }
        kept.x.extend_from_slice(x);
        Ok(())
    }
}

/// The packed Hessian size of an element of `n` variables if its Hessians are kept.
fn fused_size(n: usize) -> Option<usize> {
    (n <= MAX_FUSED_VARS).then_some(n * (n + 1) / 2)
}

/// Per-output Hessians of small elements, kept by [`SparseJacobian::eval_keeping_hessians`].
#[derive(Debug, Clone, Default)]
pub struct ElementHessians {
    /// The point they belong to (empty: none kept).
    x: Vec<f64>,
    /// Per Jacobian element: rows × packed lower triangle, or empty when not kept.
    local: Vec<Vec<f64>>,
}

impl ElementHessians {
    /// These Hessians if they were taken at `x`: one comparison of the point per evaluation,
    /// not per element (per element it made a Hessian evaluation O(n²): minimal surface at
    /// n = 10⁵ spent 96% of its solve here).
    fn taken_at(&self, x: &[f64]) -> Option<&Self> {
        (self.x == x).then_some(self)
    }

    /// The kept Hessians of element `k`, if kept.
    fn element(&self, k: usize) -> Option<&[f64]> {
        let local = self.local.get(k).filter(|h| !h.is_empty())?;
        Some(local.as_slice())
    }
}

/// Row-major local Jacobian of one element, into `jac` (rows × vars entries).
fn local_jacobian<F: ElementFn>(
    view: &ElementView<'_, F>,
    x: &[f64],
    how: LocalDerivatives,
    jac: &mut [f64],
) -> EvalResult<()> {
    let (m, n) = (view.len_out, x.len());
    match how {
        LocalDerivatives::Exact => {
            let mut values = [0.0; 16];
            if m <= 16 {
                jacobian_into(view, x, &mut values[..m], jac)?;
            } else {
                jacobian_into(view, x, &mut vec![0.0; m], jac)?;
            }
        }
        LocalDerivatives::FiniteDifference { scheme, h } => {
            let j = fd::jacobian(|x, out| view.eval(x, out), m, x, h, scheme)?;
            for r in 0..m {
                for c in 0..n {
                    jac[r * n + c] = j[(r, c)];
                }
            }
        }
    }
    Ok(())
}

/// Sparse lower-triangular Hessian of `Σ_r w_r y_r(x)` for an element-structured `y`.
#[derive(Debug, Clone)]
pub struct SparseHessian {
    structure: ElementStructure,
    pattern: SparsityPattern,
    /// Per element, the slot of each local lower-triangle pair `(a, b)`, `b ≤ a`, row by row.
    slots: Vec<Vec<usize>>,
}

impl SparseHessian {
    /// Builds the lower-triangle pattern (union of every element's vars × vars).
    pub fn new(structure: ElementStructure) -> Self {
        let mut entries = Vec::new();
        for (_, e) in structure.iter() {
            for (a, &va) in e.vars.iter().enumerate() {
                for &vb in &e.vars[..=a] {
                    entries.push((va.max(vb), va.min(vb)));
                }
            }
        }
        let (pattern, flat) = SparsityPattern::from_entries(structure.n, structure.n, &entries);
        let sizes = structure
            .iter()
            .map(|(_, e)| e.vars.len() * (e.vars.len() + 1) / 2);
        let slots = split_slots(&flat, sizes);
        Self {
            structure,
            pattern,
            slots,
        }
    }

    /// The lower-triangle sparsity pattern.
    pub fn pattern(&self) -> &SparsityPattern {
        &self.pattern
    }

    /// Hessian values of `Σ_r w_r y_r` at `x` (pattern order); `w` has one weight per output.
    pub fn eval<F: ElementFn>(
        &self,
        f: &F,
        x: &[f64],
        w: &[f64],
        how: LocalDerivatives,
        vals: &mut [f64],
    ) -> EvalResult<()> {
        self.eval_kept(f, x, w, how, &ElementHessians::default(), vals)
    }

    /// [`eval`](Self::eval), taking the Hessians of the first elements (those shared, in the
    /// same order, with the Jacobian that kept them) from `kept` when they belong to `x`. The
    /// weighted sum is formed in the order the second-order pass forms it, so the values are
    /// the same bits as an evaluation.
    pub fn eval_kept<F: ElementFn>(
        &self,
        f: &F,
        x: &[f64],
        w: &[f64],
        how: LocalDerivatives,
        kept: &ElementHessians,
        vals: &mut [f64],
    ) -> EvalResult<()> {
        vals.fill(0.0);
        let kept = kept.taken_at(x);
        let (mut xl, mut local, mut grad) = (Vec::new(), Vec::new(), Vec::new());
        let mut we = Vec::new();
        for (k, ((id, e), slots)) in self.structure.iter().zip(&self.slots).enumerate() {
            we.clear();
            we.extend(e.rows.iter().map(|&r| w[r]));
            if we.iter().all(|&wr| wr == 0.0) {
                continue;
            }
            let n = e.vars.len();
            if let Some(hessians) = kept.and_then(|kept| kept.element(k)) {
                let packed = n * (n + 1) / 2;
                for (p, slot) in slots.iter().enumerate() {
                    let mut sum = 0.0;
                    for (r, wr) in we.iter().enumerate() {
                        sum += hessians[r * packed + p] * wr;
                    }
                    vals[*slot] += sum;
                }
                continue;
            }
            let view = ElementView {
                f,
                id,
                len_out: e.rows.len(),
            };
            xl.clear();
            xl.extend(e.vars.iter().map(|&v| x[v]));
            local_hessian(&view, &xl, &we, how, &mut local, &mut grad)?;
            let lower = (0..n).flat_map(|a| (0..=a).map(move |b| (a, b)));
            for ((a, b), slot) in lower.zip(slots) {
                vals[*slot] += local[a * n + b];
            }
        }
        Ok(())
    }
}

/// Full row-major local Hessian of `wᵀ y_e` for one element, into `hess` (resized).
fn local_hessian<F: ElementFn>(
    view: &ElementView<'_, F>,
    x: &[f64],
    w: &[f64],
    how: LocalDerivatives,
    hess: &mut Vec<f64>,
    grad: &mut Vec<f64>,
) -> EvalResult<()> {
    let n = x.len();
    hess.clear();
    hess.resize(n * n, 0.0);
    match how {
        LocalDerivatives::Exact => {
            grad.clear();
            grad.resize(n, 0.0);
            weighted_hessian_into(view, x, w, grad, hess)?;
        }
        LocalDerivatives::FiniteDifference { scheme, h } => {
            // Differenced finite-difference gradients: the inner gradient uses the scheme's
            // best step, the outer difference the (larger) step h.
            let inner = scheme.default_step();
            let weighted = |x: &[f64]| {
                let mut y = vec![0.0; w.len()];
                view.eval(x, &mut y)?;
                Ok(y.iter().zip(w).map(|(a, b)| a * b).sum())
            };
            let grad = |x: &[f64], g: &mut [f64]| {
                g.copy_from_slice(&fd::gradient(&weighted, x, inner, scheme)?);
                Ok(())
            };
            let h = fd::hessian_from_gradient(grad, x, h, Scheme::Central)?;
            for a in 0..n {
                for b in 0..n {
                    hess[a * n + b] = h[(a, b)];
                }
            }
        }
    }
    Ok(())
}

/// Splits a flat slot list into consecutive chunks of the given sizes.
fn split_slots(flat: &[usize], sizes: impl Iterator<Item = usize>) -> Vec<Vec<usize>> {
    let mut start = 0;
    sizes
        .map(|len| {
            let chunk = flat[start..start + len].to_vec();
            start += len;
            chunk
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ad::EvalError;

    /// Chained elements of uneven cost; elements listed in `fail` return an error naming them.
    struct Chain {
        fail: Vec<usize>,
    }

    impl ElementFn for Chain {
        fn eval_element<D: Scalar>(&self, e: usize, x: &[D], out: &mut [D]) -> EvalResult<()> {
            if self.fail.contains(&e) {
                return Err(EvalError::new(format!("element {e}")));
            }
            let mut acc = x[0] * x[1];
            for _ in 0..(e % 7) * 40 {
                acc = (acc * 0.9).sin() + x[2];
            }
            out[0] = acc;
            out[1] = x[0].exp() - x[2] * x[1];
            Ok(())
        }
    }

    fn structure(n_elements: usize) -> ElementStructure {
        let elements = (0..n_elements)
            .map(|e| {
                let vars = vec![e, e + 1, e + 2];
                (
                    e,
                    Element {
                        vars,
                        rows: vec![e, e + 1],
                    },
                )
            })
            .collect();
        ElementStructure::new(n_elements + 2, n_elements + 1, elements).unwrap()
    }

    fn in_pool<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads);
        pool.build().unwrap().install(f)
    }

    #[test]
    fn parallel_evaluation_gives_the_same_bits_and_the_first_error_whatever_the_threads() {
        let jac = SparseJacobian::new(structure(40));
        let x: Vec<f64> = (0..42).map(|i| 0.1 + 0.01 * i as f64).collect();
        let ok = Chain { fail: vec![] };
        let run = |threads| {
            in_pool(threads, || {
                let mut values = vec![0.0; jac.structure().m()];
                jac.structure().values(&ok, &x, &mut values).unwrap();
                let mut exact = vec![0.0; jac.pattern().nnz()];
                let mut kept = ElementHessians::default();
                jac.eval_keeping_hessians(&ok, &x, &mut exact, &mut kept)
                    .unwrap();
                let fd = LocalDerivatives::FiniteDifference {
                    scheme: Scheme::Central,
                    h: 1e-6,
                };
                let mut differenced = vec![0.0; jac.pattern().nnz()];
                jac.eval(&ok, &x, fd, &mut differenced).unwrap();
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                let kept_bits: Vec<_> = kept.local.iter().map(|h| bits(h)).collect();
                (bits(&values), bits(&exact), bits(&differenced), kept_bits)
            })
        };
        let serial = run(1);
        assert!(serial.1.iter().any(|&b| b != 0));
        for threads in [2, 3] {
            assert!(run(threads) == serial, "{threads} threads differ from 1");
        }
        let failing = Chain { fail: vec![31, 5] };
        for threads in [1, 2, 3] {
            let mut values = vec![0.0; jac.structure().m()];
            let err = in_pool(threads, || {
                jac.structure().values(&failing, &x, &mut values)
            });
            assert_eq!(
                err.unwrap_err().to_string(),
                EvalError::new("element 5").to_string()
            );
        }
    }
}
