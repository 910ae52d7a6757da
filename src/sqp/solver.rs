//! The line-search SQP iteration (Nocedal & Wright, *Numerical Optimization*, 2nd ed.,
//! Algorithm 18.3 with the ℓ1 merit function of §18.4):
//!
//! 1. at x_k with multipliers (λ_k, z_k), stop when the optimality error is below `tol`;
//! 2. B_k = ∇²L(x_k, λ_k) + ρ (Σ_{i∈A} JᵢᵀJᵢ + Σ_{j∈V} e_j e_jᵀ) + δI from [`Convexifier`],
//!    positive definite (A, V: the equalities and the rows and bounds active in the last QP);
//! 3. the QP min ½dᵀB_k d + ∇fᵀd s.t. c_L ≤ c + J d ≤ c_U, x_L ≤ x + d ≤ x_U gives the step d
//!    and the QP multipliers (λ̂, ẑ);
//! 4. the penalty ν of φ_ν(x) = f(x) + ν‖v(c(x))‖₁ (v the violation of c_L ≤ c ≤ c_U) is
//!    raised to exceed ‖λ̂‖∞ (eq. 18.32), so d is a descent direction of φ_ν with directional
//!    derivative D = ∇fᵀd − ν‖v(c)‖₁ ≤ −dᵀB_k d (eq. 18.29);
//! 5. backtracking from α = 1 until φ_ν(x + αd) ≤ φ_ν(x) + η α D (η = 10⁻⁴);
//! 6. x_{k+1} = x_k + αd, (λ, z)_{k+1} = (λ, z)_k + α((λ̂, ẑ) − (λ, z)_k).
//!
//! The iterates stay inside the variable bounds: the start is projected onto them and every
//! QP step keeps x + d inside. The optimality error is the interior-point method's at μ = 0
//! (Wächter & Biegler 2006, eq. (5)) on the unscaled problem.

use super::convexify::{Active, Convexifier};
use super::qp::{QpData, QpFailure, QpShape, QpSolution, QpSubproblem};
use crate::ad::EvalResult;
use crate::nlp::{Bounds, Nlp};
use crate::solve::{
    Errors, Flow, IterationRecord, KktStats, Outcome, PhaseKind, Scaling, Session, Settings,
    Snapshot, Solution, SolveError, Status,
};
use std::io::Write;

/// Armijo's sufficient-decrease fraction η.
const ARMIJO: f64 = 1e-4;
/// The penalty is raised to this multiple of ‖λ̂‖∞ when it falls below it.
const PENALTY_MARGIN: f64 = 1.5;
/// The smallest step length of the line search.
const MIN_STEP: f64 = 1e-12;

/// The functions at one point.
struct Point {
    x: Vec<f64>,
    f: f64,
    grad: Vec<f64>,
    c: Vec<f64>,
    jac: Vec<f64>,
}

/// The multipliers (IPOPT's signs).
struct Duals {
    lambda: Vec<f64>,
    z_lower: Vec<f64>,
    z_upper: Vec<f64>,
}

/// f(x), with c(x) into `c`.
fn values(nlp: &dyn Nlp, x: &[f64], c: &mut [f64]) -> EvalResult<f64> {
    let f = nlp.objective(x)?;
    nlp.constraints(x, c)?;
    Ok(f)
}

/// The point x with its values f, c (from [`values`]) and its derivatives.
fn with_derivatives(nlp: &dyn Nlp, x: Vec<f64>, f: f64, c: Vec<f64>) -> EvalResult<Point> {
    let mut grad = vec![0.0; x.len()];
    nlp.gradient(&x, &mut grad)?;
    let mut jac = vec![0.0; nlp.jacobian_pattern().nnz()];
    nlp.jacobian(&x, &mut jac)?;
    Ok(Point { x, f, grad, c, jac })
}

fn evaluate(nlp: &dyn Nlp, x: Vec<f64>) -> EvalResult<Point> {
    let mut c = vec![0.0; nlp.info().m()];
    let f = values(nlp, &x, &mut c)?;
    with_derivatives(nlp, x, f, c)
}

/// J d, J on the NLP's Jacobian pattern.
fn jacobian_times(nlp: &dyn Nlp, jac: &[f64], d: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; nlp.info().m()];
    for ((r, c), v) in nlp.jacobian_pattern().entries().zip(jac) {
        out[r] += v * d[c];
    }
    out
}

/// out += Jᵀ y.
fn add_jacobian_transpose_times(nlp: &dyn Nlp, jac: &[f64], y: &[f64], out: &mut [f64]) {
    for ((r, c), v) in nlp.jacobian_pattern().entries().zip(jac) {
        out[c] += v * y[r];
    }
}

/// ‖v(c)‖₁ and ‖v(c)‖∞, v the violation of c_L ≤ c ≤ c_U.
fn violation(c: &[f64], b: &Bounds) -> (f64, f64) {
    let v = c
        .iter()
        .zip(b.lower.iter().zip(&b.upper))
        .map(|(&ci, (&lo, &up))| (lo - ci).max(ci - up).max(0.0));
    v.fold((0.0, 0.0), |(sum, max), vi| (sum + vi, f64::max(max, vi)))
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |a, b| a.max(b.abs()))
}

/// The optimality errors at μ = 0 with IPOPT's dual and complementarity scalings.
fn errors(nlp: &dyn Nlp, p: &Point, d: &Duals, s: &Settings) -> Errors {
    let info = nlp.info();
    let (xl, xu) = (&info.variable_bounds.lower, &info.variable_bounds.upper);
    let mut dual = p.grad.clone();
    add_jacobian_transpose_times(nlp, &p.jac, &d.lambda, &mut dual);
    for (j, r) in dual.iter_mut().enumerate() {
        *r += d.z_upper[j] - d.z_lower[j];
    }
    let mut complementarity: f64 = 0.0;
    let mut bounds = 0usize;
    for j in 0..info.n() {
        if xl[j].is_finite() {
            complementarity = complementarity.max(((p.x[j] - xl[j]) * d.z_lower[j]).abs());
            bounds += 1;
        }
        if xu[j].is_finite() {
            complementarity = complementarity.max(((xu[j] - p.x[j]) * d.z_upper[j]).abs());
            bounds += 1;
        }
    }
    let z1: f64 = d.z_lower.iter().chain(&d.z_upper).map(|v| v.abs()).sum();
    let y1: f64 = d.lambda.iter().map(|v| v.abs()).sum();
    let s_max = s.s_max;
    let dual_scaling = s_max.max((y1 + z1) / (info.m() + bounds).max(1) as f64) / s_max;
    let compl_scaling = s_max.max(z1 / bounds.max(1) as f64) / s_max;
    let (_, violation) = violation(&p.c, &info.constraint_bounds);
    // Dual feasibility includes the signs: z_L, z_U ≥ 0 (the QP's multipliers are, but a
    // blend or a recovered multiplier may not be).
    let wrong_sign = d
        .z_lower
        .iter()
        .chain(&d.z_upper)
        .fold(0.0f64, |a, &z| a.max(-z));
    let dual_inf = max_abs(&dual).max(wrong_sign);
    Errors {
        dual_infeasibility: dual_inf,
        constraint_violation: violation,
        bound_violation: 0.0,
        primal_infeasibility: violation,
        complementarity,
        scaled_dual_infeasibility: dual_inf,
        scaled_primal_infeasibility: violation,
        scaled_complementarity: complementarity,
        dual_scaling,
        compl_scaling,
    }
}

fn converged(e: &Errors, s: &Settings) -> bool {
    e.overall() <= s.tol
        && e.dual_infeasibility <= s.dual_inf_tol
        && e.constraint_violation <= s.constr_viol_tol
        && e.complementarity <= s.compl_inf_tol
}

/// The start: the warm start's or the problem's point, projected onto the bounds.
fn start(nlp: &dyn Nlp, session: &Session<'_>) -> (Vec<f64>, Duals) {
    let info = nlp.info();
    let b = &info.variable_bounds;
    let (x, duals) = match session.warm_start() {
        Some(w) => (
            w.x.clone(),
            Duals {
                lambda: w.lambda.clone(),
                z_lower: w.z_lower.clone(),
                z_upper: w.z_upper.clone(),
            },
        ),
        None => (
            info.start.clone(),
            Duals {
                lambda: vec![0.0; info.m()],
                z_lower: vec![0.0; info.n()],
                z_upper: vec![0.0; info.n()],
            },
        ),
    };
    let x = x
        .iter()
        .zip(b.lower.iter().zip(&b.upper))
        .map(|(&v, (&lo, &up))| v.max(lo).min(up))
        .collect();
    (x, duals)
}

/// What enters B's active-set term ([`Convexifier`]): rows and bounds.
struct ActiveSet {
    rows: Vec<bool>,
    bounds: Vec<bool>,
}

impl ActiveSet {
    /// At the start: the equalities, the inequalities at or beyond a bound and the
    /// variables at a bound.
    fn initial(p: &Point, cb: &Bounds, xb: &Bounds) -> Self {
        let at = |v: f64, lo: f64, up: f64| v <= lo || v >= up;
        Self {
            rows: p
                .c
                .iter()
                .zip(cb.lower.iter().zip(&cb.upper))
                .map(|(&c, (&lo, &up))| lo == up || at(c, lo, up))
                .collect(),
            bounds: p
                .x
                .iter()
                .zip(xb.lower.iter().zip(&xb.upper))
                .map(|(&x, (&lo, &up))| at(x, lo, up))
                .collect(),
        }
    }

    /// What the QP just solved has active: the equalities and every row or bound with a
    /// non-zero multiplier.
    fn of(solution: &QpSolution, cb: &Bounds) -> Self {
        let z = |j: usize| solution.z_lower[j].max(solution.z_upper[j]);
        let scale = max_abs(&solution.lambda)
            .max(max_abs(&solution.z_lower))
            .max(max_abs(&solution.z_upper))
            .max(1.0);
        Self {
            rows: solution
                .lambda
                .iter()
                .zip(cb.lower.iter().zip(&cb.upper))
                .map(|(&l, (&lo, &up))| lo == up || l.abs() > 1e-8 * scale)
                .collect(),
            bounds: (0..solution.step.len())
                .map(|j| z(j) > 1e-8 * scale)
                .collect(),
        }
    }

    fn view(&self) -> Active<'_> {
        Active {
            rows: &self.rows,
            bounds: &self.bounds,
        }
    }
}

/// The multipliers of the unmodified QP from those of the one with the active-set term ρ
/// ([`Convexifier`]): λ_i = λ̃_i + ρ (J d)_i, and z_U,j − z_L,j = z̃_U,j − z̃_L,j + ρ d_j
/// (added to the side with a finite bound that keeps both non-negative; a negative multiplier
/// left over counts in the dual infeasibility).
fn recover_multipliers(
    nlp: &dyn Nlp,
    jac: &[f64],
    active: &ActiveSet,
    rho: f64,
    solution: &mut QpSolution,
) {
    if rho == 0.0 {
        return;
    }
    let xb = &nlp.info().variable_bounds;
    let jd = jacobian_times(nlp, jac, &solution.step);
    for ((l, jd), &a) in solution.lambda.iter_mut().zip(&jd).zip(&active.rows) {
        if a {
            *l += rho * jd;
        }
    }
    for (j, &a) in active.bounds.iter().enumerate() {
        let push = rho * solution.step[j];
        let upper_side = push > 0.0 && xb.upper[j].is_finite() || !xb.lower[j].is_finite();
        if a && upper_side {
            solution.z_upper[j] += push;
        } else if a {
            solution.z_lower[j] -= push;
        }
    }
}

/// Solves the QP, raising a further shift of B's diagonal when clarabel finds the QP
/// unbounded or stops without a solution (a nearly singular B makes the step huge): the
/// shift grows by `perturb_inc_fact_first` from `first_hessian_perturbation`, up to
/// `max_hessian_perturbation`. Returns the solution and the shift added.
fn solve_qp(
    qp: &mut QpSubproblem,
    data: QpData<'_>,
    s: &Settings,
) -> Result<(QpSolution, f64), QpFailure> {
    let mut extra = 0.0;
    let mut diagonal = data.diagonal.to_vec();
    loop {
        let shifted = QpData {
            diagonal: &diagonal,
            ..data
        };
        match qp.solve(&shifted) {
            Ok(solution) => return Ok((solution, extra)),
            Err(QpFailure::Unbounded | QpFailure::Stopped(_))
                if extra < s.max_hessian_perturbation =>
            {
                let next = if extra == 0.0 {
                    s.first_hessian_perturbation
                } else {
                    extra * s.perturb_inc_fact_first
                };
                for (d, &d0) in diagonal.iter_mut().zip(data.diagonal) {
                    *d = d0 + next;
                }
                extra = next;
            }
            Err(e) => return Err(e),
        }
    }
}

/// One accepted step: its length, the trials it took and the penalty.
struct Step {
    alpha: f64,
    trials: usize,
    norm: f64,
}

/// Backtracks along `d` from `p` on φ_ν; `None` when the step falls below [`MIN_STEP`].
/// A point the line search accepted: x, f(x), c(x) and the step that led there.
struct Accepted {
    x: Vec<f64>,
    f: f64,
    c: Vec<f64>,
    step: Step,
}

fn line_search(nlp: &dyn Nlp, p: &Point, d: &[f64], penalty: f64) -> Option<Accepted> {
    let bounds = &nlp.info().constraint_bounds;
    let (v1, _) = violation(&p.c, bounds);
    let merit = p.f + penalty * v1;
    let slope = p.grad.iter().zip(d).map(|(g, d)| g * d).sum::<f64>() - penalty * v1;
    let mut c = vec![0.0; p.c.len()];
    let mut alpha = 1.0;
    let mut trials = 0;
    while alpha >= MIN_STEP {
        let x: Vec<f64> = p.x.iter().zip(d).map(|(x, d)| x + alpha * d).collect();
        if let Ok(f) = values(nlp, &x, &mut c) {
            let (v1, _) = violation(&c, bounds);
            if (f + penalty * v1).is_finite()
                && f + penalty * v1 <= merit + ARMIJO * alpha * slope.min(0.0)
            {
                let norm = alpha * max_abs(d);
                let step = Step {
                    alpha,
                    trials,
                    norm,
                };
                return Some(Accepted { x, f, c, step });
            }
        }
        alpha *= 0.5;
        trials += 1;
    }
    None
}

fn log_header(out: &mut dyn Write) {
    let _ = writeln!(
        out,
        "This is stride's SQP solver (line search on an l1 merit function, QPs by clarabel).\n"
    );
    let _ = writeln!(
        out,
        "iter    objective    inf_pr   inf_du lg(rg)  alpha_pr ls qp_it   penalty"
    );
}

fn log_line(out: &mut dyn Write, r: &IterationRecord, qp_iterations: u32, penalty: f64) {
    let rg = if r.regularization > 0.0 {
        format!("{:5.1}", r.regularization.log10())
    } else {
        "    -".into()
    };
    let _ = writeln!(
        out,
        "{:4}  {:14.7e} {:8.2e} {:8.2e} {rg}  {:8.2e} {:2} {:5} {:9.2e}",
        r.iter,
        r.objective,
        r.inf_pr,
        r.inf_du,
        r.alpha_pr,
        r.line_search_trials,
        qp_iterations,
        penalty
    );
}

/// Runs the SQP iteration on `nlp` (already validated) until convergence or a limit.
pub(super) fn run(
    nlp: &dyn Nlp,
    s: &Settings,
    session: &mut Session<'_>,
) -> Result<Outcome, SolveError> {
    let info = nlp.info();
    let (n, m) = (info.n(), info.m());
    let (jac, hess) = (nlp.jacobian_pattern(), nlp.hessian_pattern());
    let mut convexifier =
        Convexifier::new(n, (hess.rows(), hess.cols()), (jac.rows(), jac.cols()))?;
    let shape = QpShape {
        n,
        hessian: convexifier.pattern(),
        jacobian: (jac.rows(), jac.cols()),
        constraint_bounds: &info.constraint_bounds,
        variable_bounds: &info.variable_bounds,
    };
    let mut qp = QpSubproblem::new(&shape, (s.tol * 1e-2).clamp(1e-12, 1e-8))
        .map_err(|e| SolveError::Problem(e.to_string()))?;
    let (x0, mut duals) = start(nlp, session);
    let mut point = evaluate(nlp, x0).map_err(|e| SolveError::StartPoint {
        what: "objective, constraints or their derivatives",
        reason: e.to_string(),
    })?;
    if s.print_level >= 1 {
        log_header(session.out());
    }
    let mut hessian = vec![0.0; hess.nnz()];
    let mut history = Vec::new();
    let mut kkt = KktStats::default();
    let mut penalty: f64 = 0.0;
    let mut active = ActiveSet::initial(&point, &info.constraint_bounds, &info.variable_bounds);
    let (mut step, mut delta, mut qp_iterations) = (None::<Step>, 0.0, 0u32);
    let mut iteration = 0;
    let mut last_errors;
    let status = loop {
        let e = errors(nlp, &point, &duals, s);
        last_errors = e;
        let record = IterationRecord {
            phase: PhaseKind::Regular,
            iter: iteration,
            objective: point.f,
            inf_pr: e.constraint_violation,
            inf_du: e.dual_infeasibility,
            mu: 0.0,
            step_norm: step.as_ref().map_or(0.0, |st| st.norm),
            regularization: delta,
            alpha_du: step.as_ref().map_or(0.0, |st| st.alpha),
            alpha_pr: step.as_ref().map_or(0.0, |st| st.alpha),
            tag: ' ',
            line_search_trials: step.as_ref().map_or(0, |st| st.trials),
        };
        if s.print_level >= 1 {
            log_line(session.out(), &record, qp_iterations, penalty);
        }
        history.push(record);
        let snapshot = Snapshot {
            phase: PhaseKind::Regular,
            iteration,
            x: &point.x,
            lambda: &duals.lambda,
            z_lower: &duals.z_lower,
            z_upper: &duals.z_upper,
            objective: point.f,
            constraint_violation: e.constraint_violation,
            dual_infeasibility: e.dual_infeasibility,
            complementarity: e.complementarity,
            mu: 0.0,
        };
        if session.observe(&snapshot) == Flow::Stop {
            break Status::UserStop;
        }
        if converged(&e, s) {
            break Status::Optimal;
        }
        if let Some(limit) = session.limit(iteration) {
            break limit;
        }
        if nlp
            .hessian(&point.x, 1.0, &duals.lambda, &mut hessian)
            .is_err()
        {
            break Status::EvaluationError;
        }
        let Ok(b) = convexifier.convexify(&hessian, &point.jac, active.view(), s) else {
            break Status::StepComputationFailed;
        };
        delta = b.delta;
        let rho = b.rho;
        kkt.factorizations += 1;
        kkt.inertia_corrections += usize::from(delta > 0.0);
        let data = QpData {
            hessian: b.values,
            diagonal: b.diagonal,
            gradient: &point.grad,
            jacobian: &point.jac,
            constraints: &point.c,
            x: &point.x,
        };
        let mut solution = match solve_qp(&mut qp, data, s) {
            Ok((solution, extra)) => {
                delta += extra;
                solution
            }
            // An inconsistent linearisation needs the elastic mode, still to come.
            Err(e) => {
                if s.print_level >= 1 {
                    let _ = writeln!(session.out(), "QP failed: {e}");
                }
                break Status::StepComputationFailed;
            }
        };
        kkt.solves += 1;
        qp_iterations = solution.iterations;
        recover_multipliers(nlp, &point.jac, &active, rho, &mut solution);
        active = ActiveSet::of(&solution, &info.constraint_bounds);
        let largest = max_abs(&solution.lambda);
        if penalty < largest {
            penalty = PENALTY_MARGIN * largest;
        }
        let Some(accepted) = line_search(nlp, &point, &solution.step, penalty) else {
            break Status::TinyStep;
        };
        let a = accepted.step.alpha;
        point = match with_derivatives(nlp, accepted.x, accepted.f, accepted.c) {
            Ok(point) => point,
            Err(_) => break Status::EvaluationError,
        };
        let blend = |old: &mut [f64], new: &[f64]| {
            for (o, n) in old.iter_mut().zip(new) {
                *o += a * (n - *o);
            }
        };
        blend(&mut duals.lambda, &solution.lambda);
        blend(&mut duals.z_lower, &solution.z_lower);
        blend(&mut duals.z_upper, &solution.z_upper);
        step = Some(accepted.step);
        iteration += 1;
    };
    // Every exit leaves `point` and `duals` as they were when `last_errors` was measured.
    let errors = last_errors;
    Ok(Outcome {
        solution: Solution {
            status,
            objective: point.f,
            constraints: point.c.clone(),
            x: point.x,
            lambda: duals.lambda,
            z_lower: duals.z_lower,
            z_upper: duals.z_upper,
        },
        iterations: iteration,
        restoration_iterations: 0,
        scaled_objective: point.f,
        overall_error: errors.overall(),
        errors,
        mu: 0.0,
        scaling: Scaling::identity(m),
        linear_algebra: kkt,
        linear_solver_seconds: 0.0,
        history,
    })
}
