//! The quadratic subproblem of an SQP step, solved by clarabel:
//!
//! minimise ½ dᵀB d + gᵀd  subject to  c_L ≤ c + J d ≤ c_U  and  x_L ≤ x + d ≤ x_U,
//!
//! with B positive semidefinite (the caller convexifies it). Clarabel's form is
//! min ½ dᵀP d + qᵀd subject to A d + s = b, s ∈ K: an equality row goes to the zero cone,
//! each finite side of a range or a bound to the non-negative cone, as a row of A (upper
//! side) or its negative (lower side). The multipliers come back in IPOPT's convention,
//! g + B d + Jᵀλ − z_L + z_U = 0 with z_L, z_U ≥ 0.
//!
//! Clarabel has no warm start: it is an interior-point method and every QP starts cold.
//! What is reused is the set-up: the structure of P and A is fixed by the NLP's patterns and
//! bounds, so one clarabel solver is built on the first QP and takes every later one through
//! its data-update calls, which keep its symbolic factorisation. Each solution is then
//! polished on its active set ([`Polisher`]) to the QP's exact optimum, which also rescues a
//! clarabel run that stopped short of its tolerances. All clarabel calls of the crate live in
//! this file.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};

use super::point::clip_to_bounds;
use super::polish::{Columns, ConicQp, Polisher};
use crate::linsol::Ordering;
use crate::nlp::Bounds;
use crate::solve::Settings;

/// The structure of the QPs of one NLP: its Hessian and Jacobian patterns and its bounds.
pub struct QpShape<'a> {
    /// Number of variables n.
    pub n: usize,
    /// Rows and columns of the Hessian's lower triangle (row ≥ column).
    pub hessian: (&'a [usize], &'a [usize]),
    /// Rows and columns of the constraint Jacobian's entries.
    pub jacobian: (&'a [usize], &'a [usize]),
    /// Bounds c_L, c_U of the constraints.
    pub constraint_bounds: &'a Bounds,
    /// Bounds x_L, x_U of the variables.
    pub variable_bounds: &'a Bounds,
}

/// The values of one QP, at the point x.
#[derive(Clone, Copy)]
pub struct QpData<'a> {
    /// The Hessian on the shape's pattern.
    pub hessian: &'a [f64],
    /// Values added to its diagonal (length n): B = hessian + diag(diagonal) must be
    /// positive semidefinite.
    pub diagonal: &'a [f64],
    /// The gradient g.
    pub gradient: &'a [f64],
    /// The Jacobian J on the shape's pattern.
    pub jacobian: &'a [f64],
    /// The constraint values c(x).
    pub constraints: &'a [f64],
    /// The point x.
    pub x: &'a [f64],
}

/// A solved QP: the step and its multipliers (IPOPT's signs).
#[derive(Debug, Clone, PartialEq)]
pub struct QpSolution {
    /// The step d.
    pub step: Vec<f64>,
    /// Multipliers λ of the linearised constraints.
    pub lambda: Vec<f64>,
    /// Multipliers of the lower bounds (≥ 0).
    pub z_lower: Vec<f64>,
    /// Multipliers of the upper bounds (≥ 0).
    pub z_upper: Vec<f64>,
    /// The QP's objective ½ dᵀB d + gᵀd.
    pub objective: f64,
    /// Clarabel's iterations.
    pub iterations: u32,
}

/// Why a QP has no solution to take.
#[derive(Debug, Clone, PartialEq)]
pub enum QpFailure {
    /// The linearised constraints and bounds are inconsistent (clarabel found a certificate).
    Infeasible,
    /// The QP is unbounded below (B not positive definite on the feasible directions).
    Unbounded,
    /// Clarabel stopped without a solution: its status, in its words.
    Stopped(String),
    /// The wall-time limit ([`QpSubproblem::set_time_limit`]) ran out during the QP.
    TimeLimit,
    /// The data do not fit the shape (lengths), or clarabel refused them.
    Data(String),
}

impl std::fmt::Display for QpFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Infeasible => write!(f, "the QP subproblem is infeasible"),
            Self::Unbounded => write!(f, "the QP subproblem is unbounded"),
            Self::Stopped(status) => write!(f, "the QP solver stopped: {status}"),
            Self::TimeLimit => write!(f, "the time limit ran out in the QP solver"),
            Self::Data(message) => write!(f, "the QP subproblem's data: {message}"),
        }
    }
}

/// Where each non-zero of a clarabel matrix gets its value: from entry `source` of a value
/// slice times `sign` (entries at the same position add up), a constant, or entry j of the
/// diagonal's additions.
struct Scatter {
    from_values: Vec<(usize, usize, f64)>,
    constants: Vec<(usize, f64)>,
    diagonal: Vec<(usize, usize)>,
}

impl Scatter {
    fn apply(&self, values: &[f64], diagonal: &[f64], out: &mut [f64]) {
        out.fill(0.0);
        for &(slot, value) in &self.constants {
            out[slot] += value;
        }
        for &(slot, j) in &self.diagonal {
            out[slot] += diagonal[j];
        }
        for &(slot, source, sign) in &self.from_values {
            out[slot] += sign * values[source];
        }
    }
}

/// A non-zero of a matrix being built: position and where its value comes from.
struct Entry {
    row: usize,
    col: usize,
    value: Value,
}

enum Value {
    Source(usize, f64),
    Constant(f64),
    Diagonal(usize),
}

/// The compressed-column matrix of `entries` (duplicates merged) and its scatter map.
fn compress(m: usize, n: usize, mut entries: Vec<Entry>) -> (CscMatrix<f64>, Scatter) {
    entries.sort_by_key(|e| (e.col, e.row));
    let mut colptr = vec![0; n + 1];
    let mut rowval = Vec::new();
    let mut scatter = Scatter {
        from_values: Vec::new(),
        constants: Vec::new(),
        diagonal: Vec::new(),
    };
    let mut last = None;
    for e in &entries {
        if last != Some((e.row, e.col)) {
            rowval.push(e.row);
            colptr[e.col + 1] += 1;
            last = Some((e.row, e.col));
        }
        let slot = rowval.len() - 1;
        match e.value {
            Value::Source(source, sign) => scatter.from_values.push((slot, source, sign)),
            Value::Constant(c) => scatter.constants.push((slot, c)),
            Value::Diagonal(j) => scatter.diagonal.push((slot, j)),
        }
    }
    for j in 0..n {
        colptr[j + 1] += colptr[j];
    }
    let nzval = vec![0.0; rowval.len()];
    (CscMatrix::new(m, n, colptr, rowval, nzval), scatter)
}

/// What a row of A stands for, to fill b and to read the multipliers back.
#[derive(Debug, Clone, Copy)]
enum Side {
    /// Constraint i, equality: J_i d = c_L − c_i.
    Equal(usize),
    /// Constraint i, upper side: J_i d ≤ c_U − c_i.
    Upper(usize),
    /// Constraint i, lower side: −J_i d ≤ c_i − c_L.
    Lower(usize),
    /// Variable j, upper bound: d_j ≤ x_U − x_j.
    VarUpper(usize),
    /// Variable j, lower bound: −d_j ≤ x_j − x_L.
    VarLower(usize),
}

/// The QPs of one NLP, built once and re-solved with new values.
pub struct QpSubproblem {
    n: usize,
    m: usize,
    hessian_nnz: usize,
    jacobian_nnz: usize,
    sides: Vec<Side>,
    equalities: usize,
    constraint_bounds: Bounds,
    variable_bounds: Bounds,
    p: CscMatrix<f64>,
    p_scatter: Scatter,
    a: CscMatrix<f64>,
    a_scatter: Scatter,
    solver: Option<DefaultSolver<f64>>,
    settings: DefaultSettings<f64>,
    polisher: Polisher,
}

impl QpSubproblem {
    /// The QP structure of `shape`; `tolerance` is clarabel's gap and feasibility tolerance,
    /// `ordering` the fill-reducing ordering of the polish's factorisations.
    pub fn new(shape: &QpShape<'_>, tolerance: f64, ordering: Ordering) -> Result<Self, QpFailure> {
        let n = shape.n;
        let m = shape.constraint_bounds.lower.len();
        check_shape(shape, m)?;
        let sides = sides(shape.constraint_bounds, shape.variable_bounds);
        let equalities = sides.iter().filter(|s| matches!(s, Side::Equal(_))).count();
        let (p, p_scatter) = hessian_matrix(shape);
        let (a, a_scatter) = constraint_matrix(shape, &sides);
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .presolve_enable(false)
            .input_sparse_dropzeros(false)
            .tol_gap_abs(tolerance)
            .tol_gap_rel(tolerance)
            .tol_feas(tolerance)
            .max_iter(200)
            .build()
            .map_err(|e| QpFailure::Data(format!("clarabel settings: {e}")))?;
        Ok(Self {
            n,
            m,
            hessian_nnz: shape.hessian.0.len(),
            jacobian_nnz: shape.jacobian.0.len(),
            sides,
            equalities,
            constraint_bounds: shape.constraint_bounds.clone(),
            variable_bounds: shape.variable_bounds.clone(),
            p,
            p_scatter,
            a,
            a_scatter,
            solver: None,
            settings,
            polisher: Polisher::new(ordering),
        })
    }

    /// Solves the QP of `data`.
    pub fn solve(&mut self, data: &QpData<'_>) -> Result<QpSolution, QpFailure> {
        self.check_data(data)?;
        self.p_scatter
            .apply(data.hessian, data.diagonal, &mut self.p.nzval);
        self.a_scatter.apply(data.jacobian, &[], &mut self.a.nzval);
        let b = self.right_hand_side(data);
        let mut status = self.run_clarabel(data.gradient, &b, false)?;
        if !is_conclusive(status) {
            status = self.run_clarabel(data.gradient, &b, true)?;
        }
        if !is_conclusive(status) && self.settings.tol_feas < RELAXED_TOLERANCE {
            status = self.with_relaxed_tolerance(|qp| qp.run_clarabel(data.gradient, &b, false))?;
        }
        match status {
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                return Err(QpFailure::Infeasible);
            }
            SolverStatus::DualInfeasible | SolverStatus::AlmostDualInfeasible => {
                return Err(QpFailure::Unbounded);
            }
            _ => {}
        }
        self.best_solution(data, &b, status)
    }

    /// The QP of `data` solved on the last solution's active face alone, with one
    /// factorisation and no clarabel run (more if B needs a shift): in an SQP's end game the
    /// active set has settled, and each QP is an equality-constrained one on it. B =
    /// `data`'s Hessian need not be positive semidefinite: the face's inertia tells whether
    /// B + δI is positive definite on the face, for a small δ ≥ 0, and then the solution,
    /// if it passes the polish's tests, is a strict local minimiser of the QP with B + δI
    /// ([`Polisher::solve_on_last_face`]). Returns it and δ; `None` when there is no last
    /// face or its solution is not one of this QP.
    pub fn solve_on_last_face(
        &mut self,
        data: &QpData<'_>,
        s: &Settings,
    ) -> Option<(QpSolution, f64)> {
        self.check_data(data).ok()?;
        self.p_scatter
            .apply(data.hessian, data.diagonal, &mut self.p.nzval);
        self.a_scatter.apply(data.jacobian, &[], &mut self.a.nzval);
        let b = self.right_hand_side(data);
        let conic = ConicQp {
            p: columns(&self.p),
            q: data.gradient,
            a: columns(&self.a),
            b: &b,
            equalities: self.equalities,
        };
        let (polished, shift) = self.polisher.solve_on_last_face(&conic, s)?;
        let objective = conic.objective(&polished.x);
        let mut step = polished.x;
        clip_to_bounds(data.x, &mut step, &self.variable_bounds);
        Some((self.multipliers(step, &polished.z, objective, 0), shift))
    }

    /// Runs `solve` with clarabel's tolerances relaxed to [`RELAXED_TOLERANCE`], then
    /// restores them.
    fn with_relaxed_tolerance<T>(
        &mut self,
        solve: impl FnOnce(&mut Self) -> Result<T, QpFailure>,
    ) -> Result<T, QpFailure> {
        let strict = self.settings.clone();
        self.settings.tol_feas = RELAXED_TOLERANCE;
        self.settings.tol_gap_abs = RELAXED_TOLERANCE;
        self.settings.tol_gap_rel = RELAXED_TOLERANCE;
        self.apply_settings()?;
        let result = solve(self);
        self.settings = strict;
        self.apply_settings()?;
        result
    }

    /// Hands the settings to the clarabel solver, if there is one.
    fn apply_settings(&mut self) -> Result<(), QpFailure> {
        match self.solver.as_mut() {
            Some(solver) => solver
                .update_settings(self.settings.clone())
                .map_err(|e| QpFailure::Data(format!("clarabel settings: {e}"))),
            None => Ok(()),
        }
    }

    /// Limits each later QP solve to `seconds` of wall time (clarabel's `time_limit`).
    pub fn set_time_limit(&mut self, seconds: f64) -> Result<(), QpFailure> {
        self.settings.time_limit = seconds;
        self.apply_settings()
    }

    /// Runs clarabel on the QP with P and A as scattered, q = `q` and b = `b`: the solver
    /// of the last QP with its data updated, or (`fresh`, or on the first QP) a new one.
    /// Running out of time is [`QpFailure::TimeLimit`].
    /// Clarabel's data update keeps the equilibration of the QP it was built on, which a QP
    /// of other scales can leave so badly scaled that clarabel stops with
    /// `InsufficientProgress`; a new solver equilibrates afresh (and pays a symbolic
    /// factorisation).
    fn run_clarabel(
        &mut self,
        q: &[f64],
        b: &[f64],
        fresh: bool,
    ) -> Result<SolverStatus, QpFailure> {
        if fresh {
            self.solver = None;
        }
        let solver = match self.solver.as_mut() {
            Some(solver) => {
                solver
                    .update_data(&self.p.nzval, &q.to_vec(), &self.a.nzval, &b.to_vec())
                    .map_err(|e| QpFailure::Data(format!("clarabel data update: {e}")))?;
                solver
            }
            None => {
                let cones = [
                    SupportedConeT::ZeroConeT(self.equalities),
                    SupportedConeT::NonnegativeConeT(self.sides.len() - self.equalities),
                ];
                let solver =
                    DefaultSolver::new(&self.p, q, &self.a, b, &cones, self.settings.clone())
                        .map_err(|e| QpFailure::Data(format!("clarabel set-up: {e}")))?;
                self.solver.insert(solver)
            }
        };
        solver.solve();
        match solver.solution.status {
            SolverStatus::MaxTime => Err(QpFailure::TimeLimit),
            status => Ok(status),
        }
    }

    /// The more accurate of clarabel's solution and its polish ([`Polisher`]); a clarabel
    /// run that stopped short of its tolerances counts only if its polish is exact.
    fn best_solution(
        &mut self,
        data: &QpData<'_>,
        b: &[f64],
        status: SolverStatus,
    ) -> Result<QpSolution, QpFailure> {
        let Some(solver) = self.solver.as_ref() else {
            return Err(QpFailure::Data("no QP was solved".into()));
        };
        let solution = &solver.solution;
        let conic = ConicQp {
            p: columns(&self.p),
            q: data.gradient,
            a: columns(&self.a),
            b,
            equalities: self.equalities,
        };
        let solved = matches!(status, SolverStatus::Solved | SolverStatus::AlmostSolved);
        let clarabel_error = conic.kkt_error(&solution.x, &solution.z);
        let polished = self
            .polisher
            .polish(&conic, &solution.s, &solution.z)
            .map(|p| (conic.kkt_error(&p.x, &p.z), p))
            .filter(|(error, _)| !solved || *error < clarabel_error);
        let iterations = solution.iterations;
        if let Some((_, polished)) = polished {
            let objective = conic.objective(&polished.x);
            let mut step = polished.x;
            // A polished step meets an active bound up to rounding, and an inactive one up
            // to the polish's tolerance.
            clip_to_bounds(data.x, &mut step, &self.variable_bounds);
            return Ok(self.multipliers(step, &polished.z, objective, iterations));
        }
        if !solved {
            return Err(QpFailure::Stopped(format!("{status:?}")));
        }
        let (step, z, objective) = (solution.x.clone(), solution.z.clone(), solution.obj_val);
        Ok(self.multipliers(step, &z, objective, iterations))
    }

    fn check_data(&self, data: &QpData<'_>) -> Result<(), QpFailure> {
        let lengths = [
            ("Hessian", data.hessian.len(), self.hessian_nnz),
            ("diagonal", data.diagonal.len(), self.n),
            ("Jacobian", data.jacobian.len(), self.jacobian_nnz),
            ("gradient", data.gradient.len(), self.n),
            ("point", data.x.len(), self.n),
            ("constraint values", data.constraints.len(), self.m),
        ];
        for (what, got, want) in lengths {
            if got != want {
                return Err(QpFailure::Data(format!(
                    "the {what} has {got} entries, the QP {want}"
                )));
            }
        }
        Ok(())
    }

    fn right_hand_side(&self, data: &QpData<'_>) -> Vec<f64> {
        let (c, x) = (data.constraints, data.x);
        let (cb, xb) = (&self.constraint_bounds, &self.variable_bounds);
        self.sides
            .iter()
            .map(|&side| match side {
                Side::Equal(i) => cb.lower[i] - c[i],
                Side::Upper(i) => cb.upper[i] - c[i],
                Side::Lower(i) => c[i] - cb.lower[i],
                Side::VarUpper(j) => xb.upper[j] - x[j],
                Side::VarLower(j) => x[j] - xb.lower[j],
            })
            .collect()
    }

    /// Clarabel's duals z (Px + q + Aᵀz = 0) as λ, z_L, z_U.
    fn multipliers(
        &self,
        step: Vec<f64>,
        z: &[f64],
        objective: f64,
        iterations: u32,
    ) -> QpSolution {
        let mut lambda = vec![0.0; self.m];
        let mut z_lower = vec![0.0; self.n];
        let mut z_upper = vec![0.0; self.n];
        for (side, &zk) in self.sides.iter().zip(z) {
            match *side {
                Side::Equal(i) | Side::Upper(i) => lambda[i] += zk,
                Side::Lower(i) => lambda[i] -= zk,
                Side::VarUpper(j) => z_upper[j] += zk,
                Side::VarLower(j) => z_lower[j] += zk,
            }
        }
        QpSolution {
            step,
            lambda,
            z_lower,
            z_upper,
            objective,
            iterations,
        }
    }
}

/// Clarabel's default tolerances, tried when the strict ones end without an answer: on
/// badly scaled QPs (the gait's MCOT cases) clarabel stops with `InsufficientProgress` short
/// of 10⁻¹⁰, and its solution at 10⁻⁸ still reveals the active set that the polish makes
/// exact.
const RELAXED_TOLERANCE: f64 = 1e-8;

/// Whether clarabel's `status` is an answer: a solution or a certificate of infeasibility
/// or unboundedness.
fn is_conclusive(status: SolverStatus) -> bool {
    matches!(
        status,
        SolverStatus::Solved
            | SolverStatus::AlmostSolved
            | SolverStatus::PrimalInfeasible
            | SolverStatus::AlmostPrimalInfeasible
            | SolverStatus::DualInfeasible
            | SolverStatus::AlmostDualInfeasible
    )
}

/// A clarabel matrix as [`Columns`].
fn columns(m: &CscMatrix<f64>) -> Columns<'_> {
    Columns {
        colptr: &m.colptr,
        rowval: &m.rowval,
        values: &m.nzval,
    }
}

fn check_shape(shape: &QpShape<'_>, m: usize) -> Result<(), QpFailure> {
    let (cb, xb) = (shape.constraint_bounds, shape.variable_bounds);
    if cb.upper.len() != m || xb.lower.len() != shape.n || xb.upper.len() != shape.n {
        return Err(QpFailure::Data(format!(
            "bounds of lengths {}/{} (constraints) and {}/{} (variables) for m = {m}, n = {}",
            cb.lower.len(),
            cb.upper.len(),
            xb.lower.len(),
            xb.upper.len(),
            shape.n
        )));
    }
    let (hr, hc) = shape.hessian;
    let (jr, jc) = shape.jacobian;
    let hessian_ok =
        hr.len() == hc.len() && hr.iter().zip(hc).all(|(&r, &c)| c <= r && r < shape.n);
    let jacobian_ok =
        jr.len() == jc.len() && jr.iter().zip(jc).all(|(&r, &c)| r < m && c < shape.n);
    if !hessian_ok || !jacobian_ok {
        return Err(QpFailure::Data(
            "a Hessian entry outside the lower triangle or a Jacobian entry outside m × n".into(),
        ));
    }
    Ok(())
}

/// The rows of A: the equalities first (the zero cone), then every finite inequality side
/// and bound (the non-negative cone).
fn sides(constraints: &Bounds, variables: &Bounds) -> Vec<Side> {
    let mut equal = Vec::new();
    let mut rest = Vec::new();
    for (i, (&lo, &up)) in constraints.lower.iter().zip(&constraints.upper).enumerate() {
        if lo == up {
            equal.push(Side::Equal(i));
            continue;
        }
        if up.is_finite() {
            rest.push(Side::Upper(i));
        }
        if lo.is_finite() {
            rest.push(Side::Lower(i));
        }
    }
    for (j, (&lo, &up)) in variables.lower.iter().zip(&variables.upper).enumerate() {
        if up.is_finite() {
            rest.push(Side::VarUpper(j));
        }
        if lo.is_finite() {
            rest.push(Side::VarLower(j));
        }
    }
    equal.extend(rest);
    equal
}

/// P: the upper triangle of B (the transpose of its lower-triangle pattern), with the whole
/// diagonal present so a convexifying diagonal keeps the structure.
fn hessian_matrix(shape: &QpShape<'_>) -> (CscMatrix<f64>, Scatter) {
    let (rows, cols) = shape.hessian;
    let mut entries: Vec<Entry> = rows
        .iter()
        .zip(cols)
        .enumerate()
        .map(|(k, (&r, &c))| Entry {
            row: c,
            col: r,
            value: Value::Source(k, 1.0),
        })
        .collect();
    entries.extend((0..shape.n).map(|j| Entry {
        row: j,
        col: j,
        value: Value::Diagonal(j),
    }));
    compress(shape.n, shape.n, entries)
}

/// A: the Jacobian's rows on every side they appear (negated on lower sides), and ±1 for the
/// bounds.
fn constraint_matrix(shape: &QpShape<'_>, sides: &[Side]) -> (CscMatrix<f64>, Scatter) {
    let m = shape.constraint_bounds.lower.len();
    let mut rows_of: Vec<Vec<(usize, f64)>> = vec![Vec::new(); m];
    let mut entries = Vec::new();
    for (row, side) in sides.iter().enumerate() {
        match *side {
            Side::Equal(i) | Side::Upper(i) => rows_of[i].push((row, 1.0)),
            Side::Lower(i) => rows_of[i].push((row, -1.0)),
            Side::VarUpper(j) => entries.push(Entry {
                row,
                col: j,
                value: Value::Constant(1.0),
            }),
            Side::VarLower(j) => entries.push(Entry {
                row,
                col: j,
                value: Value::Constant(-1.0),
            }),
        }
    }
    let (jr, jc) = shape.jacobian;
    for (k, (&i, &j)) in jr.iter().zip(jc).enumerate() {
        for &(row, sign) in &rows_of[i] {
            entries.push(Entry {
                row,
                col: j,
                value: Value::Source(k, sign),
            });
        }
    }
    compress(sides.len(), shape.n, entries)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A QP with the identity as Hessian on n variables.
    fn identity(n: usize) -> (Vec<usize>, Vec<usize>, Vec<f64>) {
        ((0..n).collect(), (0..n).collect(), vec![1.0; n])
    }

    fn solve(
        shape: &QpShape<'_>,
        hessian: &[f64],
        gradient: &[f64],
        jacobian: &[f64],
        constraints: &[f64],
        x: &[f64],
    ) -> Result<QpSolution, QpFailure> {
        let mut qp = QpSubproblem::new(shape, 1e-10, Ordering::Auto)?;
        qp.solve(&QpData {
            hessian,
            diagonal: &vec![0.0; shape.n],
            gradient,
            jacobian,
            constraints,
            x,
        })
    }

    #[test]
    fn an_equality_qp_gives_the_closed_form_step_and_multiplier() {
        // min ½‖d‖² s.t. d₀ + d₁ = 1: d = (½, ½), and d + λ(1, 1) = 0 gives λ = −½.
        let (hr, hc, h) = identity(2);
        let c_bounds = Bounds::equal(1, 1.0);
        let x_bounds = Bounds::free(2);
        let shape = QpShape {
            n: 2,
            hessian: (&hr, &hc),
            jacobian: (&[0, 0], &[0, 1]),
            constraint_bounds: &c_bounds,
            variable_bounds: &x_bounds,
        };
        let s = solve(&shape, &h, &[0.0, 0.0], &[1.0, 1.0], &[0.0], &[0.0, 0.0]).unwrap();
        for (got, want) in s.step.iter().zip([0.5, 0.5]) {
            assert!((got - want).abs() < 1e-8, "{:?}", s.step);
        }
        assert!((s.lambda[0] + 0.5).abs() < 1e-8, "{:?}", s.lambda);
        assert!((s.objective - 0.25).abs() < 1e-8);
    }

    /// `f` on the shape of two variables with the identity Hessian, x₀ ≤ 1, and one range row
    /// 0 ≤ c ≤ 10 on x₁.
    fn on_bound_and_range<T>(f: impl FnOnce(&QpShape<'_>) -> T) -> T {
        let (hr, hc, _) = identity(2);
        let c_bounds = Bounds {
            lower: vec![0.0],
            upper: vec![10.0],
        };
        let x_bounds = Bounds {
            lower: vec![f64::NEG_INFINITY, f64::NEG_INFINITY],
            upper: vec![1.0, f64::INFINITY],
        };
        f(&QpShape {
            n: 2,
            hessian: (&hr, &hc),
            jacobian: (&[0], &[1]),
            constraint_bounds: &c_bounds,
            variable_bounds: &x_bounds,
        })
    }

    #[test]
    fn active_bounds_and_ranges_have_multipliers_of_ipopts_signs() {
        // min ½d₀² − 2d₀ + ½d₁² + 3d₁ at x = (0, 0), x₀ ≤ 1, and 0 ≤ x₁ + c with c = 0.5:
        // d₀ = 1 with z_U = 1 (−2 + 1 + z_U = 0); d₁ = −0.5 on the constraint's lower side,
        // −0.5 + 3 + λ = 0 gives λ = −2.5 (a lower side pushes with λ < 0).
        let s = on_bound_and_range(|shape| {
            let (_, _, h) = identity(2);
            solve(shape, &h, &[-2.0, 3.0], &[1.0], &[0.5], &[0.0, 0.0]).unwrap()
        });
        assert!(
            (s.step[0] - 1.0).abs() < 1e-7 && (s.step[1] + 0.5).abs() < 1e-7,
            "{:?}",
            s.step
        );
        assert!((s.z_upper[0] - 1.0).abs() < 1e-6, "{:?}", s.z_upper);
        assert!((s.lambda[0] + 2.5).abs() < 1e-6, "{:?}", s.lambda);
        assert!(s.z_lower.iter().all(|z| z.abs() < 1e-6));
    }

    #[test]
    fn inconsistent_linearisations_and_unbounded_qps_are_failures_not_steps() {
        // d₀ = 5 against 0 ≤ x₀ + d₀ ≤ 1 at x₀ = 0.
        let (hr, hc, h) = identity(1);
        let c_bounds = Bounds::equal(1, 5.0);
        let x_bounds = Bounds::uniform(1, 0.0, 1.0);
        let shape = QpShape {
            n: 1,
            hessian: (&hr, &hc),
            jacobian: (&[0], &[0]),
            constraint_bounds: &c_bounds,
            variable_bounds: &x_bounds,
        };
        let r = solve(&shape, &h, &[0.0], &[1.0], &[0.0], &[0.0]);
        assert_eq!(r, Err(QpFailure::Infeasible));
        // B = 0, g = −1, no constraints or bounds: unbounded below.
        let none = Bounds::free(0);
        let free = Bounds::free(1);
        let shape = QpShape {
            n: 1,
            hessian: (&[0], &[0]),
            jacobian: (&[], &[]),
            constraint_bounds: &none,
            variable_bounds: &free,
        };
        let r = solve(&shape, &[0.0], &[-1.0], &[], &[], &[0.0]);
        assert_eq!(r, Err(QpFailure::Unbounded));
    }

    #[test]
    fn a_reused_solver_gives_what_a_new_one_gives() {
        let (hr, hc, _) = identity(2);
        let c_bounds = Bounds {
            lower: vec![f64::NEG_INFINITY],
            upper: vec![1.0],
        };
        let x_bounds = Bounds::uniform(2, -1.0, 2.0);
        let shape = QpShape {
            n: 2,
            hessian: (&hr, &hc),
            jacobian: (&[0, 0], &[0, 1]),
            constraint_bounds: &c_bounds,
            variable_bounds: &x_bounds,
        };
        let first = ([2.0, 1.0], [-3.0, -1.0], [1.0, 2.0], [0.2], [0.1, -0.3]);
        let second = ([1.0, 4.0], [-1.0, -5.0], [2.0, -1.0], [0.7], [0.5, 0.4]);
        let mut qp = QpSubproblem::new(&shape, 1e-10, Ordering::Auto).unwrap();
        for (h, g, j, c, x) in [&first, &second] {
            let reused = qp
                .solve(&QpData {
                    hessian: h,
                    diagonal: &[0.0, 0.0],
                    gradient: g,
                    jacobian: j,
                    constraints: c,
                    x,
                })
                .unwrap();
            let fresh = solve(&shape, h, g, j, c, x).unwrap();
            for (a, b) in reused.step.iter().zip(&fresh.step) {
                assert!(
                    (a - b).abs() < 1e-8,
                    "{:?} vs {:?}",
                    reused.step,
                    fresh.step
                );
            }
        }
    }

    #[test]
    fn a_qp_out_of_time_is_a_time_limit_not_a_step() {
        // The QP of `active_bounds_and_ranges_have_multipliers_of_ipopts_signs` with no time
        // left: clarabel stops at its first check.
        let (_, _, h) = identity(2);
        let mut qp =
            on_bound_and_range(|shape| QpSubproblem::new(shape, 1e-10, Ordering::Auto).unwrap());
        qp.set_time_limit(0.0).unwrap();
        let r = qp.solve(&QpData {
            hessian: &h,
            diagonal: &[0.0, 0.0],
            gradient: &[-2.0, 3.0],
            jacobian: &[1.0],
            constraints: &[0.5],
            x: &[0.0, 0.0],
        });
        assert_eq!(r, Err(QpFailure::TimeLimit));
    }

    #[test]
    fn data_of_the_wrong_length_is_an_error() {
        let (hr, hc, h) = identity(1);
        let none = Bounds::free(0);
        let free = Bounds::free(1);
        let shape = QpShape {
            n: 1,
            hessian: (&hr, &hc),
            jacobian: (&[], &[]),
            constraint_bounds: &none,
            variable_bounds: &free,
        };
        let r = solve(&shape, &h, &[1.0, 2.0], &[], &[], &[0.0]);
        assert!(matches!(r, Err(QpFailure::Data(m)) if m.contains("gradient")));
    }
}
