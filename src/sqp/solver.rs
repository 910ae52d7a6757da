//! The line-search SQP iteration (Nocedal & Wright, *Numerical Optimization*, 2nd ed.,
//! Algorithm 18.3, with the filter of Wächter & Biegler in place of the merit function by
//! default):
//!
//! 1. at x_k with multipliers (λ_k, z_k), stop when the optimality error is below `tol` (or
//!    acceptable for `acceptable_iter` iterations);
//! 2. B_k from the Hessian model ([`HessianModel`]): the exact ∇²L(x_k, λ_k) made positive
//!    definite on the active set A of the last QP, or damped BFGS;
//! 3. the QP min ½dᵀB_k d + ∇fᵀd s.t. c_L ≤ c + J d ≤ c_U, x_L ≤ x + d ≤ x_U gives the step d
//!    and the QP multipliers (λ̂, ẑ); when it is infeasible, the elastic QP does ([`Qps`]),
//!    and when even that cannot reduce the linearised violation the point is locally
//!    infeasible;
//! 4. the penalty ν of the ℓ1 merit function is raised to exceed ‖λ̂‖∞ (eq. 18.32);
//! 5. the line search ([`LineSearch`]) accepts x_k + αd, or a second-order correction;
//! 6. (λ, z)_{k+1} = (λ, z)_k + α((λ̂, ẑ) − (λ, z)_k), and the BFGS update if used.
//!
//! The iterates stay inside the variable bounds: the start is pushed inside them (as the
//! interior-point method's) and every QP step keeps x + d inside. The optimality error is the
//! interior-point method's at μ = 0 (Wächter & Biegler 2006, eq. (5)) on the unscaled problem,
//! with the tests both share ([`crate::solve`]'s convergence module).

use super::elastic::{ElasticQp, ElasticStep};
use super::hessian::{ActiveSet, HessianModel, NotMade, recover_multipliers};
use super::lbfgs::{Lift, Lifting};
use super::line_search::{Accepted, Direction, Globalization, LineSearch};
use super::point::{Duals, Point, errors, evaluate, max_abs, violation, with_derivatives};
use super::qp::{QpData, QpFailure, QpShape, QpSolution, QpSubproblem};
use crate::nlp::Nlp;
use crate::solve::convergence::{is_acceptable, is_optimal};
use crate::solve::filter::FilterRule;
use crate::solve::push_into;
use crate::solve::{
    Errors, Flow, IterationRecord, KktStats, Outcome, PhaseKind, Scaling, Session, Settings,
    Snapshot, Solution, SolveError, SqpGlobalization, Status,
};
use std::io::Write;

/// The penalty is raised to this multiple of ‖λ̂‖∞ when it falls below it.
const PENALTY_MARGIN: f64 = 1.5;
/// The first elastic weight, relative to max(1, ‖∇f‖∞).
const ELASTIC_WEIGHT: f64 = 100.0;
/// Elastic weights tried: the first one times 1, 10, 100 and 1000.
const ELASTIC_TRIES: usize = 4;
/// An elastic step is taken once it removes this fraction of the linearised violation.
const ELASTIC_REDUCTION: f64 = 0.1;

/// The start: the warm start's point projected onto the bounds, or the problem's pushed
/// inside them by `bound_push` and `bound_frac` as the interior-point method's is
/// ([`push_into`]).
fn start(nlp: &dyn Nlp, session: &Session<'_>, s: &Settings) -> (Vec<f64>, Duals) {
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
        .map(|(&v, (&lo, &up))| match session.warm_start() {
            Some(_) => v.clamp(lo, up),
            None => push_into(v, lo, up, s.bound_push, s.bound_frac),
        })
        .collect();
    (x, duals)
}

/// Solves a QP (`solve` given B's diagonal additions), raising a further shift of B's diagonal when clarabel finds the QP
/// unbounded or stops without a solution (a nearly singular B makes the step huge): the
/// shift grows by `perturb_inc_fact_first` from `first_hessian_perturbation`, up to
/// `max_hessian_perturbation`. Returns the solution and the shift added.
fn with_shift<T>(
    diagonal0: &[f64],
    s: &Settings,
    mut solve: impl FnMut(&[f64]) -> Result<T, QpFailure>,
) -> Result<(T, f64), QpFailure> {
    let mut extra = 0.0;
    let mut diagonal = diagonal0.to_vec();
    loop {
        match solve(&diagonal) {
            Ok(solution) => return Ok((solution, extra)),
            Err(QpFailure::Unbounded | QpFailure::Stopped(_))
                if extra < s.max_hessian_perturbation =>
            {
                let next = if extra == 0.0 {
                    s.first_hessian_perturbation
                } else {
                    extra * s.perturb_inc_fact_first
                };
                for (d, &d0) in diagonal.iter_mut().zip(diagonal0) {
                    *d = d0 + next;
                }
                extra = next;
            }
            Err(e) => return Err(e),
        }
    }
}

/// Why an iteration has no step.
enum NoStep {
    /// Even the elastic QP cannot reduce the linearised violation: x is stationary for it.
    LocallyInfeasible,
    /// A QP failed otherwise.
    Qp(QpFailure),
}

/// The QP step of one iteration.
struct QpStep {
    solution: QpSolution,
    /// The shift added to B's diagonal for the QP solver.
    shift: f64,
    /// ‖v(c + J d)‖₁ (elastic steps only; 0 otherwise).
    predicted_violation: f64,
    elastic: bool,
}

/// The QPs of one NLP: the regular one and the elastic one, on one Hessian pattern, or on
/// the variables of a limited-memory lifting ([`Lift`]).
struct Qps {
    regular: QpSubproblem,
    elastic: ElasticQp,
    lift: Option<Lift>,
}

impl Qps {
    fn new(
        nlp: &dyn Nlp,
        hessian: (&[usize], &[usize]),
        lifting_width: Option<usize>,
        s: &Settings,
    ) -> Result<Self, SolveError> {
        let info = nlp.info();
        let jac = nlp.jacobian_pattern();
        let shape = QpShape {
            n: info.n(),
            hessian,
            jacobian: (jac.rows(), jac.cols()),
            constraint_bounds: &info.constraint_bounds,
            variable_bounds: &info.variable_bounds,
        };
        let lift = lifting_width.map(|width| Lift::new(&shape, width));
        let shape = lift.as_ref().map_or(shape, Lift::shape);
        let tolerance = (s.tol * 1e-2).clamp(1e-12, 1e-8);
        let problem = |e: QpFailure| SolveError::Problem(e.to_string());
        Ok(Self {
            regular: QpSubproblem::new(&shape, tolerance).map_err(problem)?,
            elastic: ElasticQp::new(&shape, info.m(), tolerance).map_err(problem)?,
            lift,
        })
    }

    /// Limits each later QP solve to `seconds` of wall time.
    fn set_time_limit(&mut self, seconds: f64) -> Result<(), QpFailure> {
        self.regular.set_time_limit(seconds)?;
        self.elastic.set_time_limit(seconds)
    }

    /// The regular QP of `data` (lifted if B is).
    fn solve_regular(
        &mut self,
        data: &QpData<'_>,
        lifting: Option<&Lifting>,
    ) -> Result<QpSolution, QpFailure> {
        match (&mut self.lift, lifting) {
            (Some(lift), Some(l)) => {
                let mut solution = self.regular.solve(&lift.data(data, l))?;
                lift.truncate(&mut solution);
                Ok(solution)
            }
            _ => self.regular.solve(data),
        }
    }

    /// The elastic QP of `data` with weight `weight` (lifted if B is).
    fn solve_elastic(
        &mut self,
        data: &QpData<'_>,
        lifting: Option<&Lifting>,
        weight: f64,
    ) -> Result<ElasticStep, QpFailure> {
        match (&mut self.lift, lifting) {
            (Some(lift), Some(l)) => {
                let mut step = self.elastic.solve(&lift.data(data, l), weight)?;
                lift.truncate(&mut step.solution);
                Ok(step)
            }
            _ => self.elastic.solve(data, weight),
        }
    }

    /// The step: the regular QP's, or, when its linearisation is inconsistent, the elastic
    /// QP's with the smallest weight of [`ELASTIC_TRIES`] that removes
    /// [`ELASTIC_REDUCTION`] of the violation θ.
    fn step(
        &mut self,
        data: QpData<'_>,
        lifting: Option<&Lifting>,
        theta: f64,
        penalty: f64,
        s: &Settings,
    ) -> Result<QpStep, NoStep> {
        let regular = with_shift(data.diagonal, s, |diagonal| {
            self.solve_regular(&QpData { diagonal, ..data }, lifting)
        });
        match regular {
            Ok((solution, shift)) => {
                return Ok(QpStep {
                    solution,
                    shift,
                    predicted_violation: 0.0,
                    elastic: false,
                });
            }
            Err(QpFailure::Infeasible) => {}
            Err(e) => return Err(NoStep::Qp(e)),
        }
        let mut weight = (ELASTIC_WEIGHT * max_abs(data.gradient).max(1.0)).max(penalty);
        let mut attempt = 1;
        loop {
            let (step, shift) = with_shift(data.diagonal, s, |diagonal| {
                self.solve_elastic(&QpData { diagonal, ..data }, lifting, weight)
            })
            .map_err(NoStep::Qp)?;
            let reduction = theta - step.violation;
            if reduction < ELASTIC_REDUCTION * theta && attempt < ELASTIC_TRIES {
                weight *= 10.0;
                attempt += 1;
                continue;
            }
            if reduction <= s.tol * theta.max(1.0) {
                return Err(NoStep::LocallyInfeasible);
            }
            return Ok(QpStep {
                solution: step.solution,
                shift,
                predicted_violation: step.violation,
                elastic: true,
            });
        }
    }
}

fn log_header(out: &mut dyn Write, s: &Settings) {
    let acceptance = match s.sqp_globalization {
        SqpGlobalization::Filter => "a filter",
        SqpGlobalization::Merit => "an l1 merit function",
    };
    let _ = writeln!(
        out,
        "This is stride's SQP solver (line search on {acceptance}, {} Hessian, QPs by clarabel).\n",
        s.hessian_approximation
    );
    let _ = writeln!(
        out,
        "iter    objective    inf_pr   inf_du lg(rg)  alpha_pr ls  qp_it   penalty"
    );
}

fn log_line(out: &mut dyn Write, r: &IterationRecord, qp: (u32, bool), penalty: f64) {
    let rg = if r.regularization > 0.0 {
        format!("{:5.1}", r.regularization.log10())
    } else {
        "    -".into()
    };
    let qp_iterations = format!("{}{}", qp.0, if qp.1 { "e" } else { "" });
    let _ = writeln!(
        out,
        "{:4}  {:14.7e} {:8.2e} {:8.2e} {rg}  {:8.2e}{} {:2} {:>6} {:9.2e}",
        r.iter,
        r.objective,
        r.inf_pr,
        r.inf_du,
        r.alpha_pr,
        r.tag,
        r.line_search_trials,
        qp_iterations,
        penalty
    );
}

/// The iteration's record for the log and the report.
fn record(
    iteration: usize,
    p: &Point,
    e: &Errors,
    delta: f64,
    step: Option<&Accepted>,
) -> IterationRecord {
    IterationRecord {
        phase: PhaseKind::Regular,
        iter: iteration,
        objective: p.f,
        inf_pr: e.constraint_violation,
        inf_du: e.dual_infeasibility,
        mu: 0.0,
        step_norm: step.map_or(0.0, |a| a.norm),
        regularization: delta,
        alpha_du: step.map_or(0.0, |a| a.alpha),
        alpha_pr: step.map_or(0.0, |a| a.alpha),
        tag: step.map_or(' ', |a| a.tag),
        line_search_trials: step.map_or(0, |a| a.trials),
    }
}

fn snapshot<'a>(iteration: usize, p: &'a Point, d: &'a Duals, e: &Errors) -> Snapshot<'a> {
    Snapshot {
        phase: PhaseKind::Regular,
        iteration,
        x: &p.x,
        lambda: &d.lambda,
        z_lower: &d.z_lower,
        z_upper: &d.z_upper,
        objective: p.f,
        constraint_violation: e.constraint_violation,
        dual_infeasibility: e.dual_infeasibility,
        complementarity: e.complementarity,
        mu: 0.0,
    }
}

/// (λ, z) += α ((λ̂, ẑ) − (λ, z)).
fn blend(duals: &mut Duals, qp: &QpSolution, alpha: f64) {
    let mix = |old: &mut [f64], new: &[f64]| {
        for (o, n) in old.iter_mut().zip(new) {
            *o += alpha * (n - *o);
        }
    };
    mix(&mut duals.lambda, &qp.lambda);
    mix(&mut duals.z_lower, &qp.z_lower);
    mix(&mut duals.z_upper, &qp.z_upper);
}

/// Runs the SQP iteration on `nlp` (already validated) until convergence or a limit.
pub(super) fn run(
    nlp: &dyn Nlp,
    s: &Settings,
    session: &mut Session<'_>,
) -> Result<Outcome, SolveError> {
    let info = nlp.info();
    let m = info.m();
    let (x0, mut duals) = start(nlp, session, s);
    let mut point = evaluate(nlp, x0).map_err(|e| SolveError::StartPoint {
        what: "objective, constraints or their derivatives",
        reason: e.to_string(),
    })?;
    let mut hessian = HessianModel::new(nlp, s)?;
    let mut qps = Qps::new(nlp, hessian.pattern(), hessian.lifting_width(), s)?;
    let (theta0, _) = violation(&point.c, &info.constraint_bounds);
    let mut search = LineSearch {
        globalization: match s.sqp_globalization {
            SqpGlobalization::Filter => Globalization::Filter(FilterRule::new(theta0, s)),
            SqpGlobalization::Merit => Globalization::Merit,
        },
        penalty: 0.0,
    };
    if s.print_level >= 1 {
        log_header(session.out(), s);
    }
    let mut active = ActiveSet::initial(&point, &info.constraint_bounds, &info.variable_bounds);
    let mut history = Vec::new();
    let mut kkt = KktStats::default();
    let (mut last, mut delta, mut qp_log) = (None::<Accepted>, 0.0, (0u32, false));
    let (mut iteration, mut acceptable_iterations, mut tiny_steps) = (0, 0, 0);
    let mut linear_solver_seconds = 0.0;
    let mut last_errors;
    let status = loop {
        let e = errors(nlp, &point, &duals, s);
        last_errors = e;
        let r = record(iteration, &point, &e, delta, last.as_ref());
        if s.print_level >= 1 {
            log_line(session.out(), &r, qp_log, search.penalty);
        }
        history.push(r);
        if session.observe(&snapshot(iteration, &point, &duals, &e)) == Flow::Stop {
            break Status::UserStop;
        }
        if is_optimal(&e, s) {
            break Status::Optimal;
        }
        acceptable_iterations = if is_acceptable(&e, s) {
            acceptable_iterations + 1
        } else {
            0
        };
        if s.acceptable_iter > 0 && acceptable_iterations >= s.acceptable_iter {
            break Status::Acceptable;
        }
        let unbounded_objective =
            -point.f > s.diverging_objective_tol && e.constraint_violation <= s.constr_viol_tol;
        if unbounded_objective || max_abs(&point.x) > s.diverging_iterates_tol {
            break Status::Diverging;
        }
        if tiny_steps >= 2 {
            break Status::TinyStep;
        }
        if let Some(limit) = session.limit(iteration) {
            break limit;
        }
        let active_here = active
            .at(&point, &info.constraint_bounds, &info.variable_bounds)
            .restricted_to(hessian.penalised_rows());
        let lifting = hessian.lifting();
        let made = hessian.evaluate(nlp, &point, &duals);
        let clock = std::time::Instant::now();
        let b = match made.and_then(|()| hessian.make(&point, &active_here, s)) {
            Ok(b) => b,
            Err(NotMade::Evaluation) => break Status::EvaluationError,
            Err(NotMade::NotConvexifiable) => break Status::StepComputationFailed,
        };
        kkt.factorizations += 1;
        kkt.inertia_corrections += usize::from(b.delta > 0.0);
        let data = QpData {
            hessian: b.values,
            diagonal: b.diagonal,
            gradient: &point.grad,
            jacobian: &point.jac,
            constraints: &point.c,
            x: &point.x,
        };
        let (theta, _) = violation(&point.c, &info.constraint_bounds);
        if qps.set_time_limit(session.remaining_time()).is_err() {
            break Status::StepComputationFailed;
        }
        let step = qps.step(data, lifting.as_ref(), theta, search.penalty, s);
        linear_solver_seconds += clock.elapsed().as_secs_f64();
        let mut qp = match step {
            Ok(qp) => qp,
            Err(NoStep::LocallyInfeasible) => break Status::LocalInfeasibility,
            Err(NoStep::Qp(QpFailure::TimeLimit)) => break Status::TimeLimit,
            Err(NoStep::Qp(failure)) => {
                if s.print_level >= 1 {
                    let _ = writeln!(session.out(), "QP failed: {failure}");
                }
                break Status::StepComputationFailed;
            }
        };
        kkt.solves += 1;
        delta = b.delta + qp.shift;
        qp_log = (qp.solution.iterations, qp.elastic);
        recover_multipliers(nlp, &point, &active_here, b.rho, &mut qp.solution);
        let largest = max_abs(&qp.solution.lambda);
        if search.penalty < largest {
            search.penalty = PENALTY_MARGIN * largest;
        }
        let direction = Direction {
            d: &qp.solution.step,
            predicted_violation: qp.predicted_violation,
        };
        let shift = qp.shift;
        let mut soc_seconds = 0.0;
        let mut correct = |constraints: &[f64]| {
            let diagonal: Vec<f64> = data.diagonal.iter().map(|d| d + shift).collect();
            let corrected = QpData {
                diagonal: &diagonal,
                constraints,
                ..data
            };
            let clock = std::time::Instant::now();
            let step = qps
                .solve_regular(&corrected, lifting.as_ref())
                .ok()
                .map(|q| q.step);
            soc_seconds += clock.elapsed().as_secs_f64();
            step
        };
        let accepted = search.search(nlp, s, &point, &direction, &mut correct);
        linear_solver_seconds += soc_seconds;
        active = ActiveSet::of(&qp.solution, &info.constraint_bounds);
        let Some(accepted) = accepted else {
            break match s.sqp_globalization {
                SqpGlobalization::Filter => Status::RestorationFailed,
                SqpGlobalization::Merit => Status::TinyStep,
            };
        };
        let x = accepted.x.clone();
        let new = match with_derivatives(nlp, x, accepted.f, accepted.c.clone()) {
            Ok(new) => new,
            Err(_) => break Status::EvaluationError,
        };
        blend(&mut duals, &qp.solution, accepted.alpha);
        hessian.after_step(nlp, &point, &new, &duals.lambda);
        tiny_steps = if accepted.tag == 't' {
            tiny_steps + 1
        } else {
            0
        };
        point = new;
        last = Some(accepted);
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
        linear_solver_seconds,
        history,
    })
}
