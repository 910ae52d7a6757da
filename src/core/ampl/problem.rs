//! A `.nl` problem as an `f64` [`Nlp`]: every term of a top-level sum in a constraint body or
//! the objective is an element over its own variables, compiled to a tape and differentiated
//! with duals sized to the element (the drivers of [`crate::ad::drivers`]); the linear parts
//! (`J`/`G` segments) are added outside AD; the Jacobian and Lagrangian-Hessian patterns and
//! the scatter maps are computed once, and so are the Hessians of elements at most quadratic
//! (one per run of equal code), whose gradients then need only first-order duals.
//!
//! The problem is an [`Nlp`] directly rather than a [`Model`](crate::nlp::Model): a Model's
//! blocks would have to carry the linear parts through AD (an element as wide as a dense
//! linear row), while here a linear row costs one copy of its coefficients per Jacobian.

use super::error::{ErrorKind, Location, NlError};
use super::expr::{CompileBufs, Compiler, Ins, Node, NodeId, TapeRef};
use super::reader::NlFile;
use crate::ad::drivers::{jacobian_into, weighted_hessian_into};
use crate::ad::sym_dual2::{SymDual2Width, Width};
use crate::ad::{EvalResult, Scalar, SparsityPattern, VectorFn};
use crate::nlp::{Bounds, Nlp, ProblemInfo};
use num_dual::DualSVec64;

/// One element: a term of a constraint body or of the objective. Its variables, code and
/// scatter slots live in the flat arrays of [`AmplNlp`], so that evaluating all elements
/// walks memory in order.
#[derive(Debug, Clone, Copy)]
struct Element {
    /// Constraint row, or `u32::MAX` for the objective.
    row: u32,
    /// Offset of its variables in `vars` and of its first-derivative slots in `first`.
    var_start: u32,
    /// Number of variables.
    nvars: u32,
    /// Offset of its code in `code`.
    code_start: u32,
    /// Length of its code.
    code_len: u32,
    /// Stack depth and slots of its tape.
    depth: u32,
    slots: u32,
    /// Offset of its Hessian slots in `second`.
    second_start: u32,
}

impl Element {
    fn row(&self) -> Option<usize> {
        (self.row != u32::MAX).then_some(self.row as usize)
    }
    fn vars(self) -> std::ops::Range<usize> {
        self.var_start as usize..(self.var_start + self.nvars) as usize
    }
}

/// Elements evaluated together by one pass over their common code
/// ([`TapeRef::eval_lanes`]).
const LANES: usize = 8;

/// The most variables of an element evaluated in lanes (the [`SymDual2`](crate::ad::SymDual2)
/// widths compiled for lanes; larger elements are rare and go one by one).
const MAX_LANE_VARS: usize = 4;

/// A run of consecutive elements (`start..start + len` of [`AmplNlp::elements`]) of one kind
/// (objective or constraint) with the same code: Pyomo writes an indexed constraint or a
/// sum over an index set as such runs, so evaluating a run in lanes pays the interpreter's
/// dispatch once per [`LANES`] elements. A run of one is evaluated alone, by the drivers.
#[derive(Debug, Clone, Copy)]
struct Batch {
    start: u32,
    len: u32,
    /// Offset in [`AmplNlp::batch_hessians`] of the run's Hessian when its code is at most
    /// quadratic ([`TapeRef::is_at_most_quadratic`]), else [`NO_HESSIAN`]. Elements of one
    /// run share their code, constants included, so they share one constant Hessian.
    hessian: u32,
}

/// [`Batch::hessian`] of a run whose Hessian depends on the point.
const NO_HESSIAN: u32 = u32::MAX;

impl Batch {
    fn range(self) -> std::ops::Range<usize> {
        self.start as usize..(self.start + self.len) as usize
    }
}

/// The runs of `elements` (in order, covering all): an element joins the run before it when
/// both are of the same kind and have the same code, 1 to [`MAX_LANE_VARS`] variables and no
/// jumps.
fn batches(elements: &[Element], code: &[Ins]) -> Vec<Batch> {
    let code_of = |e: &Element| tape_of(code, e).code;
    let in_lanes = |e: &Element| {
        (1..=MAX_LANE_VARS as u32).contains(&e.nvars) && tape_of(code, e).is_branch_free()
    };
    let mut out: Vec<Batch> = Vec::new();
    for (i, e) in elements.iter().enumerate() {
        if let Some(b) = out.last_mut() {
            let first = &elements[b.start as usize];
            if in_lanes(e)
                && first.row().is_none() == e.row().is_none()
                && (first.nvars, first.depth, first.slots) == (e.nvars, e.depth, e.slots)
                && code_of(first) == code_of(e)
            {
                b.len += 1;
                continue;
            }
        }
        out.push(Batch {
            start: i as u32,
            len: 1,
            hessian: NO_HESSIAN,
        });
    }
    out
}

/// Computes once the Hessian of every run whose code is at most quadratic, sets the runs'
/// [`Batch::hessian`] offsets and returns the Hessians. A Hessian that is not finite is not
/// kept: the run is then differentiated at each point, where the evaluation reports it.
fn constant_hessians(
    batches: &mut [Batch],
    elements: &[Element],
    code: &[Ins],
    consts: &[f64],
) -> Vec<f64> {
    let mut out = Vec::new();
    let (mut zero, mut grad, mut hess) = (Vec::new(), Vec::new(), Vec::new());
    for b in batches {
        let e = &elements[b.start as usize];
        let tape = tape_of(code, e);
        let k = e.nvars as usize;
        if k == 0 || !tape.is_branch_free() || !tape.is_at_most_quadratic() {
            continue;
        }
        for (buf, len) in [(&mut zero, k), (&mut grad, k), (&mut hess, k * k)] {
            buf.clear();
            buf.resize(len, 0.0);
        }
        let view = View { tape, consts };
        if weighted_hessian_into(&view, &zero, &[1.0], &mut grad, &mut hess).is_err()
            || hess.iter().any(|h| !h.is_finite())
        {
            continue;
        }
        b.hessian = out.len() as u32;
        out.extend(
            (0..k)
                .flat_map(|a| (0..=a).map(move |c| (a, c)))
                .map(|(a, c)| hess[a * k + c]),
        );
    }
    out
}

/// The tape of element `e`, whose code is a slice of `code` (all elements' code).
fn tape_of<'a>(code: &'a [Ins], e: &Element) -> TapeRef<'a> {
    TapeRef {
        code: &code[e.code_start as usize..(e.code_start + e.code_len) as usize],
        depth: e.depth as usize,
        slots: e.slots as usize,
    }
}

/// An element seen as a one-output [`VectorFn`] for the derivative drivers.
struct View<'a> {
    tape: TapeRef<'a>,
    consts: &'a [f64],
}

impl VectorFn for View<'_> {
    fn len_out(&self) -> usize {
        1
    }
    fn eval<D: Scalar>(&self, x: &[D], out: &mut [D]) -> EvalResult<()> {
        out[0] = self.tape.eval(x, self.consts);
        Ok(())
    }
}

/// Statistics of the element decomposition.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
pub struct ElementStats {
    /// Number of elements (objective and constraint terms).
    pub elements: usize,
    /// Variables of the largest element.
    pub largest: usize,
    /// Total tape length.
    pub instructions: usize,
    /// Elements at most quadratic, whose Hessian is computed once
    /// ([`TapeRef::is_at_most_quadratic`]).
    pub quadratic: usize,
}

/// A `.nl` problem as an [`Nlp`] with exact derivatives.
#[derive(Debug, Clone)]
pub struct AmplNlp {
    info: ProblemInfo,
    consts: Vec<f64>,
    elements: Vec<Element>,
    /// Every element's variables (ascending within an element).
    vars: Vec<u32>,
    /// Every element's code.
    code: Vec<Ins>,
    /// Jacobian (constraint element) or gradient (objective element: the variable) slot of
    /// each element variable.
    first: Vec<u32>,
    /// Hessian slot of each element's local lower-triangle pair `(a, b)`, `b ≤ a`.
    second: Vec<u32>,
    /// Sign of the objective inside the solver: 1 to minimise, −1 to maximise.
    sign: f64,
    obj_const: f64,
    obj_linear: Vec<(usize, f64)>,
    /// Linear parts of the constraints, by row (CSR).
    lin_ptr: Vec<usize>,
    lin_terms: Vec<(usize, f64)>,
    /// Jacobian slots and values of the linear parts.
    jac_linear: Vec<(usize, f64)>,
    jac: SparsityPattern,
    hess: SparsityPattern,
    objective: Option<usize>,
    /// The runs of `elements`, the objective's first.
    batches: Vec<Batch>,
    /// How many of `batches` are the objective's.
    objective_batches: usize,
    /// The constant Hessians of the at most quadratic runs, each the lower triangle row by
    /// row in the order of an element's `second` slots.
    batch_hessians: Vec<f64>,
}

impl AmplNlp {
    /// The problem of `nl` with objective `objno` (0-based; `None`: the first objective if
    /// there is one, otherwise a feasibility problem with objective 0).
    pub fn new(nl: &NlFile, objno: Option<usize>) -> Result<Self, NlError> {
        let h = &nl.header;
        let (n, m) = (h.n_var, h.n_con);
        let fail = |message: String| NlError {
            file: nl.name.clone(),
            location: Location::File,
            segment: "problem".into(),
            kind: ErrorKind::Index,
            message,
        };
        let objective = match objno {
            Some(k) if k >= nl.objectives.len() => {
                return Err(fail(format!(
                    "objective {} requested, but the file has {} objectives",
                    k + 1,
                    nl.objectives.len()
                )));
            }
            Some(k) => Some(k),
            None => (!nl.objectives.is_empty()).then_some(0),
        };
        let obj = objective.map(|k| &nl.objectives[k]);
        let sign = if obj.is_some_and(|o| o.maximize) {
            -1.0
        } else {
            1.0
        };

        let mut b = Builder::new(nl);
        let mut obj_const = 0.0;
        if let Some(e) = obj.and_then(|o| o.expr) {
            obj_const = b.terms(e, sign, None);
        }
        for (i, c) in nl.constraints.iter().enumerate() {
            if let Some(e) = c.expr {
                // A constant in a body becomes a variable-free element of its row.
                let k = b.terms(e, 1.0, Some(i));
                if k != 0.0 {
                    b.constant(k, i);
                }
            }
        }
        let Builder {
            elements,
            vars,
            code,
            linear: split_linear,
            ..
        } = b;
        // The linear parts by row: the file's, then those of the defined variables split
        // into the row (duplicates are summed in the Jacobian's slots).
        let mut by_row: Vec<Vec<(usize, f64)>> =
            nl.constraints.iter().map(|c| c.linear.clone()).collect();
        let mut obj_linear: Vec<(usize, f64)> = obj
            .map(|o| o.linear.iter().map(|&(v, c)| (v, sign * c)).collect())
            .unwrap_or_default();
        for (row, v, a) in split_linear {
            match row {
                Some(i) => by_row[i].push((v, a)),
                None => obj_linear.push((v, a)),
            }
        }
        let mut lin_ptr = Vec::with_capacity(m + 1);
        let mut lin_terms = Vec::new();
        lin_ptr.push(0);
        for row in &by_row {
            lin_terms.extend(row.iter().copied().filter(|t| t.1 != 0.0));
            lin_ptr.push(lin_terms.len());
        }

        // Jacobian pattern: linear entries and element entries, sorted by column then row.
        let mut entries: Vec<(usize, usize)> = Vec::with_capacity(h.nzc + vars.len());
        for (i, row) in by_row.iter().enumerate() {
            entries.extend(row.iter().map(|&(v, _)| (v, i)));
        }
        for e in &elements {
            if let Some(r) = e.row() {
                entries.extend(vars[e.vars()].iter().map(|&v| (v as usize, r)));
            }
        }
        let jac = pattern(m, n, entries);
        let jac_at = jac.locator();
        let mut jac_linear = Vec::with_capacity(lin_terms.len());
        for i in 0..m {
            for &(v, c) in &lin_terms[lin_ptr[i]..lin_ptr[i + 1]] {
                jac_linear.push((jac_at.find(i, v).expect("in the pattern"), c));
            }
        }
        // Hessian pattern: each element's lower-triangle pairs.
        let pairs: usize = elements
            .iter()
            .map(|e| (e.nvars as usize * (e.nvars as usize + 1)) / 2)
            .sum();
        let mut entries = Vec::with_capacity(pairs);
        for e in &elements {
            let ev = &vars[e.vars()];
            for (a, &va) in ev.iter().enumerate() {
                entries.extend(ev[..=a].iter().map(|&vb| (vb as usize, va as usize)));
            }
        }
        let hess = pattern(n, n, entries);
        let hess_at = hess.locator();
        let mut first = Vec::with_capacity(vars.len());
        let mut second = Vec::with_capacity(pairs);
        let mut elements = elements;
        for e in &mut elements {
            let ev = &vars[e.vars()];
            match e.row() {
                Some(r) => first.extend(
                    ev.iter()
                        .map(|&v| jac_at.find(r, v as usize).expect("in the pattern") as u32),
                ),
                None => first.extend_from_slice(ev),
            }
            e.second_start = second.len() as u32;
            for (a, &va) in ev.iter().enumerate() {
                for &vb in &ev[..=a] {
                    let slot = hess_at.find(va as usize, vb as usize);
                    second.push(slot.expect("in the pattern") as u32);
                }
            }
        }

        let mut batches = batches(&elements, &code);
        let batch_hessians = constant_hessians(&mut batches, &elements, &code, &nl.arena.consts);
        let objective_batches = batches
            .iter()
            .take_while(|b| elements[b.start as usize].row().is_none())
            .count();
        let start = nl.start_point();
        let info = ProblemInfo {
            name: nl.name.clone(),
            variable_bounds: Bounds {
                lower: nl.var_lower.clone(),
                upper: nl.var_upper.clone(),
            },
            constraint_bounds: Bounds {
                lower: nl.con_lower.clone(),
                upper: nl.con_upper.clone(),
            },
            start,
            variable_names: (0..n).map(|i| format!("_svar[{}]", i + 1)).collect(),
            constraint_names: (0..m).map(|j| format!("_scon[{}]", j + 1)).collect(),
        };
        Ok(Self {
            info,
            consts: nl.arena.consts.clone(),
            elements,
            vars,
            code,
            first,
            second,
            sign,
            obj_const,
            obj_linear,
            lin_ptr,
            lin_terms,
            jac_linear,
            jac,
            hess,
            objective,
            batches,
            objective_batches,
            batch_hessians,
        })
    }

    /// Replaces the variable and constraint names (e.g. from AMPL's `.col` and `.row` files);
    /// ignored when the lengths do not match.
    pub fn set_names(&mut self, variables: Vec<String>, constraints: Vec<String>) {
        if variables.len() == self.info.n() {
            self.info.variable_names = variables;
        }
        if constraints.len() == self.info.m() {
            self.info.constraint_names = constraints;
        }
    }

    /// 1 when the objective is minimised, −1 when it is maximised (the solver minimises
    /// `sign · f`).
    pub fn sign(&self) -> f64 {
        self.sign
    }

    /// The objective used (0-based), if any.
    pub fn objective_index(&self) -> Option<usize> {
        self.objective
    }

    /// Statistics of the element decomposition.
    pub fn element_stats(&self) -> ElementStats {
        ElementStats {
            elements: self.elements.len(),
            largest: self
                .elements
                .iter()
                .map(|e| e.nvars as usize)
                .max()
                .unwrap_or(0),
            instructions: self.code.len(),
            quadratic: self
                .batches
                .iter()
                .filter(|b| b.hessian != NO_HESSIAN)
                .map(|b| b.len as usize)
                .sum(),
        }
    }

    /// The objective as the model states it (not negated for maximisation).
    pub fn model_objective(&self, x: &[f64]) -> EvalResult<f64> {
        Ok(self.sign * self.objective(x)?)
    }

    /// The element's variables gathered from `x` into `buf`.
    fn local(&self, e: &Element, x: &[f64], buf: &mut Vec<f64>) {
        buf.clear();
        buf.extend(self.vars[e.vars()].iter().map(|&v| x[v as usize]));
    }

    fn tape(&self, e: &Element) -> TapeRef<'_> {
        tape_of(&self.code, e)
    }

    fn view(&self, e: &Element) -> View<'_> {
        View {
            tape: self.tape(e),
            consts: &self.consts,
        }
    }

    /// The objective's runs and the constraints' runs.
    fn split_batches(&self) -> (&[Batch], &[Batch]) {
        self.batches.split_at(self.objective_batches)
    }

    /// The outputs of the elements of `chunk` (at most [`LANES`] of one run) in one pass,
    /// local variable `i` of value `v` seeded as `seed(v, i)`; lanes past the chunk repeat
    /// its last element.
    fn eval_chunk<D: Scalar>(
        &self,
        chunk: &[Element],
        x: &[f64],
        seed: impl Fn(f64, usize) -> D,
    ) -> [D; LANES] {
        let k = chunk[0].nvars as usize;
        let mut xs = [[D::from(0.0); LANES]; MAX_LANE_VARS];
        for l in 0..LANES {
            let e = &chunk[l.min(chunk.len() - 1)];
            for (i, &v) in self.vars[e.vars()].iter().enumerate() {
                xs[i][l] = seed(x[v as usize], i);
            }
        }
        self.tape(&chunk[0]).eval_lanes(&xs[..k], &self.consts)
    }

    /// Calls `add(e, value)` for every element `e` of `batches`, in order.
    fn for_each_value(&self, batches: &[Batch], x: &[f64], mut add: impl FnMut(&Element, f64)) {
        let mut buf = Vec::new();
        for b in batches {
            let elements = &self.elements[b.range()];
            if b.len == 1 {
                let e = &elements[0];
                self.local(e, x, &mut buf);
                add(e, self.tape(e).eval(&buf, &self.consts));
                continue;
            }
            for chunk in elements.chunks(LANES) {
                let y = self.eval_chunk(chunk, x, |v, _| v);
                for (e, y) in chunk.iter().zip(y) {
                    add(e, y);
                }
            }
        }
    }

    /// Adds the gradient of every element of `batches` into `out` at the element's `first`
    /// slots (gradient entries for objective elements, Jacobian slots for constraint ones).
    fn add_first_derivatives(
        &self,
        batches: &[Batch],
        x: &[f64],
        out: &mut [f64],
    ) -> EvalResult<()> {
        let (mut buf, mut jac) = (Vec::new(), Vec::new());
        for b in batches {
            let elements = &self.elements[b.range()];
            if b.len > 1 {
                match elements[0].nvars {
                    1 => self.first_in_lanes::<1>(b, x, out),
                    2 => self.first_in_lanes::<2>(b, x, out),
                    3 => self.first_in_lanes::<3>(b, x, out),
                    _ => self.first_in_lanes::<4>(b, x, out),
                }
                continue;
            }
            let e = &elements[0];
            if e.nvars == 0 {
                continue;
            }
            self.local(e, x, &mut buf);
            jac.clear();
            jac.resize(buf.len(), 0.0);
            jacobian_into(&self.view(e), &buf, &mut [0.0], &mut jac)?;
            for (&s, d) in self.first[e.vars()].iter().zip(&jac) {
                out[s as usize] += d;
            }
        }
        Ok(())
    }

    /// Adds the gradients of the elements of run `b` (of `K` variables each) in lanes.
    fn first_in_lanes<const K: usize>(&self, b: &Batch, x: &[f64], out: &mut [f64])
    where
        Width<K>: SymDual2Width,
    {
        let elements = &self.elements[b.range()];
        if b.hessian != NO_HESSIAN {
            return self.quadratic_first_in_lanes::<K>(elements, x, out);
        }
        for chunk in elements.chunks(LANES) {
            let y = self.eval_chunk(chunk, x, <Width<K>>::variable);
            for (e, y) in chunk.iter().zip(&y) {
                for (i, &s) in self.first[e.vars()].iter().enumerate() {
                    out[s as usize] += <Width<K>>::gradient(y, i);
                }
            }
        }
    }

    /// [`Self::first_in_lanes`] for a run at most quadratic, with first-order duals: its
    /// Hessian is known, so the pass needs no second-order part. (Only there: for other
    /// operators the first-order duals' derivative formulas round differently, and some
    /// problems' paths are that sensitive.)
    fn quadratic_first_in_lanes<const K: usize>(
        &self,
        elements: &[Element],
        x: &[f64],
        out: &mut [f64],
    ) {
        for chunk in elements.chunks(LANES) {
            let y = self.eval_chunk(chunk, x, |v, i| DualSVec64::<K>::from_re(v).derivative(i));
            for (e, y) in chunk.iter().zip(&y) {
                for (i, &s) in self.first[e.vars()].iter().enumerate() {
                    out[s as usize] += y.eps.0.as_ref().map_or(0.0, |d| d[i]);
                }
            }
        }
    }

    /// Adds `weight(e)` times the run's constant Hessian for each element `e` of run `b`.
    fn add_constant_hessian(
        &self,
        b: &Batch,
        weight: impl Fn(&Element) -> f64,
        values: &mut [f64],
    ) {
        let elements = &self.elements[b.range()];
        let k = elements[0].nvars as usize;
        let h = &self.batch_hessians[b.hessian as usize..][..k * (k + 1) / 2];
        for e in elements {
            let w = weight(e);
            if w == 0.0 {
                continue;
            }
            let slots = &self.second[e.second_start as usize..][..h.len()];
            for (&s, &h) in slots.iter().zip(h) {
                values[s as usize] += w * h;
            }
        }
    }

    /// Adds `weight(e)` times the Hessian of each element of a run in lanes to `values`.
    fn hessian_in_lanes<const K: usize>(
        &self,
        elements: &[Element],
        x: &[f64],
        weight: impl Fn(&Element) -> f64,
        values: &mut [f64],
    ) where
        Width<K>: SymDual2Width,
    {
        for chunk in elements.chunks(LANES) {
            if chunk.iter().all(|e| weight(e) == 0.0) {
                continue;
            }
            let y = self.eval_chunk(chunk, x, <Width<K>>::variable);
            for (e, y) in chunk.iter().zip(&y) {
                let w = weight(e);
                if w == 0.0 {
                    continue;
                }
                let slots = &self.second[e.second_start as usize..];
                let mut p = 0;
                for a in 0..K {
                    for b in 0..=a {
                        values[slots[p] as usize] += w * <Width<K>>::hessian(y, a, b);
                        p += 1;
                    }
                }
            }
        }
    }
}

/// The pattern of `(col, row)` entries, sorted by column then row, duplicates removed
/// (a counting sort by column, then a sort of each column's few rows).
fn pattern(nrows: usize, ncols: usize, entries: Vec<(usize, usize)>) -> SparsityPattern {
    let mut start = vec![0usize; ncols + 1];
    for &(c, _) in &entries {
        start[c + 1] += 1;
    }
    for c in 0..ncols {
        start[c + 1] += start[c];
    }
    let mut fill = start.clone();
    let mut by_col = vec![0usize; entries.len()];
    for &(c, r) in &entries {
        by_col[fill[c]] = r;
        fill[c] += 1;
    }
    drop(entries);
    let (mut rows, mut cols) = (
        Vec::with_capacity(by_col.len()),
        Vec::with_capacity(by_col.len()),
    );
    for c in 0..ncols {
        let col = &mut by_col[start[c]..start[c + 1]];
        col.sort_unstable();
        let mut last = usize::MAX;
        for &r in col.iter() {
            if r != last {
                rows.push(r);
                cols.push(c);
                last = r;
            }
        }
    }
    SparsityPattern::new(nrows, ncols, rows, cols)
        .expect("sorted by column, then row, deduplicated")
}

/// Compiles terms into elements, appending to flat arrays.
struct Builder<'a> {
    nl: &'a NlFile,
    elements: Vec<Element>,
    vars: Vec<u32>,
    code: Vec<Ins>,
    /// Global variable → local index, `u32::MAX` when unused (reset after each element).
    local: Vec<u32>,
    /// Defined variable → slot, `u32::MAX` when unused (reset after each element).
    slot: Vec<u32>,
    /// Position of each defined variable in the file (definitions precede their uses).
    rank: Vec<usize>,
    /// Linear terms of the defined variables split into rows: row (`None`: the objective),
    /// variable, coefficient.
    linear: Vec<(Option<usize>, usize, f64)>,
    /// Scratch space.
    stack: Vec<NodeId>,
    defs: Vec<usize>,
    needed: Vec<usize>,
    evars: Vec<usize>,
    bufs: CompileBufs,
}

impl<'a> Builder<'a> {
    fn new(nl: &'a NlFile) -> Self {
        let nc = nl.defined.len();
        let mut rank = vec![usize::MAX; nc];
        for (r, &k) in nl.def_order.iter().enumerate() {
            rank[k] = r;
        }
        Self {
            nl,
            elements: Vec::new(),
            vars: Vec::new(),
            code: Vec::new(),
            local: vec![u32::MAX; nl.header.n_var],
            slot: vec![u32::MAX; nc],
            rank,
            linear: Vec::new(),
            stack: Vec::new(),
            defs: Vec::new(),
            needed: Vec::new(),
            evars: Vec::new(),
            bufs: CompileBufs::default(),
        }
    }

    /// Splits `root` into terms, adds one element per term (weights times `w`) and returns
    /// the constant part times `w`. A term that is a defined variable (a Pyomo `Expression`
    /// or `Integral`, a common expression of AMPL) is itself split: its linear part joins the
    /// row's linear part (in `linear`) and each of its terms becomes an element, so that
    /// `min e` with `e = Σ_i t_i(x)` has the elements and the Hessian structure of
    /// `min Σ_i t_i(x)` instead of one dense element over every variable of `e`.
    fn terms(&mut self, root: NodeId, w: f64, row: Option<usize>) -> f64 {
        let arena = &self.nl.arena;
        let mut constant = 0.0;
        let mut terms = Vec::new();
        let mut roots = vec![(w, root)];
        while let Some((w, root)) = roots.pop() {
            let (split, k) = arena.split_terms(root);
            constant += w * k;
            for (c, t) in split {
                match (&arena.nodes[t as usize], c * w) {
                    (Node::Def(k), cw) if self.nl.defined[*k].is_some() => {
                        let d = self.nl.defined[*k].as_ref().expect("checked");
                        self.linear
                            .extend(d.linear.iter().map(|&(v, a)| (row, v, cw * a)));
                        roots.push((cw, d.expr));
                    }
                    (_, cw) => terms.push((cw, t)),
                }
            }
        }
        self.group(terms, row);
        constant
    }

    /// Compiles weighted terms into elements: consecutive terms whose leaves (variables and
    /// defined variables) are a subset or a superset of the group's are one element — the
    /// element size does not grow, and (1 − x)² next to 100 (y − x²)² costs one element,
    /// not two.
    fn group(&mut self, terms: Vec<(f64, NodeId)>, row: Option<usize>) {
        let n_var = self.nl.header.n_var;
        let mut group: Vec<(NodeId, f64)> = Vec::new();
        let mut group_set: Vec<usize> = Vec::new();
        let (mut set, mut defs) = (Vec::new(), Vec::new());
        for (c, t) in terms {
            set.clear();
            defs.clear();
            self.nl
                .arena
                .leaves(t, &mut set, &mut defs, &mut self.stack);
            set.extend(defs.iter().map(|k| n_var + k));
            set.sort_unstable();
            set.dedup();
            let sub = |a: &[usize], b: &[usize]| a.iter().all(|v| b.binary_search(v).is_ok());
            if !(group.is_empty() || sub(&set, &group_set) || sub(&group_set, &set)) {
                self.element(&group, row);
                group.clear();
            }
            if set.len() > group_set.len() || group.is_empty() {
                group_set.clone_from(&set);
            }
            group.push((t, c));
        }
        if !group.is_empty() {
            self.element(&group, row);
        }
    }

    /// A variable-free element of constraint `row` with value `value`.
    fn constant(&mut self, value: f64, row: usize) {
        self.elements.push(Element {
            row: row as u32,
            var_start: self.vars.len() as u32,
            nvars: 0,
            code_start: self.code.len() as u32,
            code_len: 1,
            depth: 1,
            slots: 0,
            second_start: 0,
        });
        self.code.push(Ins::Const(value));
    }

    /// One element computing `Σ w_k · term_k`.
    fn element(&mut self, terms: &[(NodeId, f64)], row: Option<usize>) {
        let arena = &self.nl.arena;
        let (vars, defs, needed, stack) = (
            &mut self.evars,
            &mut self.defs,
            &mut self.needed,
            &mut self.stack,
        );
        vars.clear();
        defs.clear();
        needed.clear();
        for &(t, _) in terms {
            // `leaves` appends to `defs` (it clears only its own stack).
            arena.leaves(t, vars, defs, stack);
        }
        // The defined variables reached, transitively, and their variables.
        while let Some(k) = defs.pop() {
            if self.slot[k] != u32::MAX {
                continue;
            }
            self.slot[k] = 0;
            needed.push(k);
            if let Some(d) = &self.nl.defined[k] {
                vars.extend(d.linear.iter().map(|t| t.0));
                arena.leaves(d.expr, vars, defs, stack);
            }
        }
        vars.sort_unstable();
        vars.dedup();
        for (l, &v) in vars.iter().enumerate() {
            self.local[v] = l as u32;
        }
        let rank = &self.rank;
        needed.sort_by_key(|&k| rank[k]);
        for (s, &k) in needed.iter().enumerate() {
            self.slot[k] = s as u32;
        }
        let slots = &self.slot;
        let slot_of = |k: usize| slots[k];
        let mut c = Compiler::new(arena, &self.local, &slot_of, &mut self.bufs);
        for (s, &k) in needed.iter().enumerate() {
            if let Some(d) = &self.nl.defined[k] {
                c.expr(d.expr);
                c.linear(&d.linear, true);
            } else {
                c.zero();
            }
            c.store(s as u32);
        }
        for &(t, w) in terms {
            c.expr(t);
            c.scale(w);
        }
        c.sum(terms.len());
        let (depth, nslots) = c.finish();
        self.elements.push(Element {
            row: row.map_or(u32::MAX, |r| r as u32),
            var_start: self.vars.len() as u32,
            nvars: vars.len() as u32,
            code_start: self.code.len() as u32,
            code_len: self.bufs.code.len() as u32,
            depth: depth as u32,
            slots: nslots as u32,
            second_start: 0,
        });
        self.code.extend_from_slice(&self.bufs.code);
        self.vars.extend(vars.iter().map(|&v| v as u32));
        for &v in vars.iter() {
            self.local[v] = u32::MAX;
        }
        for &k in needed.iter() {
            self.slot[k] = u32::MAX;
        }
    }
}

impl Nlp for AmplNlp {
    fn info(&self) -> &ProblemInfo {
        &self.info
    }

    fn objective(&self, x: &[f64]) -> EvalResult<f64> {
        let mut f = self.obj_const;
        for &(v, c) in &self.obj_linear {
            f += c * x[v];
        }
        self.for_each_value(self.split_batches().0, x, |_, v| f += v);
        Ok(f)
    }

    fn gradient(&self, x: &[f64], g: &mut [f64]) -> EvalResult<()> {
        g.fill(0.0);
        for &(v, c) in &self.obj_linear {
            g[v] += c;
        }
        self.add_first_derivatives(self.split_batches().0, x, g)
    }

    fn constraints(&self, x: &[f64], c: &mut [f64]) -> EvalResult<()> {
        for (i, ci) in c.iter_mut().enumerate() {
            *ci = self.lin_terms[self.lin_ptr[i]..self.lin_ptr[i + 1]]
                .iter()
                .map(|&(v, a)| a * x[v])
                .sum();
        }
        self.for_each_value(self.split_batches().1, x, |e, v| {
            c[e.row as usize] += v;
        });
        Ok(())
    }

    fn jacobian_pattern(&self) -> &SparsityPattern {
        &self.jac
    }

    fn jacobian(&self, x: &[f64], values: &mut [f64]) -> EvalResult<()> {
        values.fill(0.0);
        for &(s, a) in &self.jac_linear {
            values[s] += a;
        }
        self.add_first_derivatives(self.split_batches().1, x, values)
    }

    fn hessian_pattern(&self) -> &SparsityPattern {
        &self.hess
    }

    fn hessian(&self, x: &[f64], sigma: f64, lambda: &[f64], values: &mut [f64]) -> EvalResult<()> {
        values.fill(0.0);
        let weight = |e: &Element| match e.row() {
            None => sigma,
            Some(r) => lambda[r],
        };
        let (mut buf, mut grad, mut hess) = (Vec::new(), Vec::new(), Vec::new());
        for b in &self.batches {
            let elements = &self.elements[b.range()];
            if b.hessian != NO_HESSIAN {
                self.add_constant_hessian(b, weight, values);
                continue;
            }
            if b.len > 1 {
                match elements[0].nvars {
                    1 => self.hessian_in_lanes::<1>(elements, x, weight, values),
                    2 => self.hessian_in_lanes::<2>(elements, x, weight, values),
                    3 => self.hessian_in_lanes::<3>(elements, x, weight, values),
                    _ => self.hessian_in_lanes::<4>(elements, x, weight, values),
                }
                continue;
            }
            let e = &elements[0];
            let w = weight(e);
            if w == 0.0 || e.nvars == 0 {
                continue;
            }
            self.local(e, x, &mut buf);
            let k = buf.len();
            grad.clear();
            grad.resize(k, 0.0);
            hess.clear();
            hess.resize(k * k, 0.0);
            weighted_hessian_into(&self.view(e), &buf, &[w], &mut grad, &mut hess)?;
            let slots = &self.second[e.second_start as usize..];
            let mut p = 0;
            for a in 0..k {
                for b in 0..=a {
                    values[slots[p] as usize] += hess[a * k + b];
                    p += 1;
                }
            }
        }
        Ok(())
    }
}
