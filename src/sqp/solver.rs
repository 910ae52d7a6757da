//! The line-search SQP iteration (Nocedal & Wright, *Numerical Optimization*, 2nd ed.,
//! Algorithm 18.3, with the filter of Wächter & Biegler in place of the merit function by
//! default):
//!
//! 1. at x_k with multipliers (λ_k, z_k) (λ₀ the least-squares estimate,
//!    [`least_squares_multipliers`]), stop when the optimality error is below `tol` (or
//!    acceptable for `acceptable_iter` iterations), or when the iterates have stopped making
//!    progress ([`Status::Stalled`]);
//! 2. B_k from the Hessian model ([`HessianModel`]): the exact ∇²L(x_k, λ_k) made positive
//!    definite on the active set A of the last QP, or damped BFGS;
//! 3. the QP min ½dᵀB_k d + ∇fᵀd s.t. c_L ≤ c + J d ≤ c_U, x_L ≤ x + d ≤ x_U (without the
//!    bounds of pinned variables, [`qp_variable_bounds`]) gives the step d, solved first on
//!    the last QP's active face with the exact Hessian ([`face_step`]) and by clarabel when
//!    that face is not the QP's,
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
use super::initial_multipliers::least_squares_multipliers;
use super::lbfgs::{Lift, Lifting};
use super::line_search::{Accepted, Direction, Globalization, LineSearch, below_rounding};
use super::pinned::qp_variable_bounds;
use super::point::{
    Duals, Point, clip_to_bounds, errors, evaluate, max_abs, violation, with_derivatives,
};
use super::qp::{QpData, QpFailure, QpShape, QpSolution, QpSubproblem};
use super::restoration::FeasibilityNlp;
use crate::nlp::{Bounds, Nlp};
use crate::solve::convergence::{is_acceptable, is_optimal};
use crate::solve::filter::{Filter, FilterRule};
use crate::solve::phase::failed_phase_status;
use crate::solve::push_into;
use crate::solve::{
    Errors, Flow, IterationRecord, KktStats, Outcome, PhaseKind, Scaling, Session, Settings,
    Snapshot, Solution, SolveError, SqpGlobalization, Status,
};
use std::io::Write;

/// The penalty is raised to this multiple of ‖λ̂‖∞ when it falls below it.
const PENALTY_MARGIN: f64 = 1.5;
/// The first elastic weight, relative to max(1, ‖∇f‖∞), or [`PENALTY_MARGIN`] times the
/// largest multiplier of the regular QPs so far where that is larger ([`Qps::weight_floor`]).
/// An elastic QP's own multipliers do not raise it: they are as large as the weight, and on
/// cam shape, whose first seven QPs are all inconsistent, a weight raised to them grew ×15 an
/// iteration to 7.6·10⁹ until the QP was unbounded.
const ELASTIC_WEIGHT: f64 = 100.0;
/// Elastic weights tried: the first one times 1, 10, 100 and 1000.
const ELASTIC_TRIES: usize = 4;
/// The most shifts of B's diagonal [`with_shift`] tries on one QP.
const SHIFT_TRIES: usize = 3;
/// An elastic step is taken once it removes this fraction of the linearised violation.
const ELASTIC_REDUCTION: f64 = 0.1;
/// Weak elastic steps (removing less than [`ELASTIC_REDUCTION`] at every weight) taken in a
/// row; the next one is not taken, and the restoration phase reduces the violation instead
/// (as filterSQP restores whenever the QP is inconsistent; Fletcher & Leyffer, Math.
/// Program. 91, 2002). Cam shape's elastic steps removed 1% of it an iteration, with B
/// shifted by 10⁵ beside the multipliers the weight put on the convexity rows; the glider's
/// one weak step is followed by consistent QPs, and restoring there cost it its solve.
const WEAK_ELASTIC_STEPS: usize = 2;
/// A phase whose best optimality error has not fallen below this fraction of itself for
/// [`STALL_ITERATIONS`] feasible iterations has stalled ([`Status::Stalled`], [`Progress`]).
const STALL_PROGRESS: f64 = 0.9;
/// See [`STALL_PROGRESS`]. At hs013's cusp, where no multipliers exist, the QP steps cycle
/// about (1, 0) with the dual infeasibility between 1 and 2 and the multipliers at 10⁷, and
/// the solve ran to max_iter; the interior-point method ends there Acceptable.
const STALL_ITERATIONS: usize = 100;
/// The relative decrease of the best feasible objective that counts as progress.
const STALL_OBJECTIVE: f64 = 1e-6;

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
    // A pinned variable's row fixes it (it may be on its bound), so it is not pushed.
    let free = qp_variable_bounds(nlp);
    let x = (x.iter().enumerate())
        .map(|(j, &v)| match session.warm_start() {
            Some(_) => v.clamp(b.lower[j], b.upper[j]),
            None => push_into(v, free.lower[j], free.upper[j], s.bound_push, s.bound_frac)
                .clamp(b.lower[j], b.upper[j]),
        })
        .collect();
    (x, duals)
}

/// Solves a QP (`solve` given B's diagonal additions), raising a further shift of B's
/// diagonal when clarabel finds the QP unbounded or stops without a solution (a nearly
/// singular B makes the step huge): first `first_hessian_perturbation`, then
/// `perturb_inc_fact_first` times the last, at most [`SHIFT_TRIES`] shifts; a QP that still
/// fails sends its iteration to the restoration phase. (Each try may be three clarabel
/// solves, [`super::qp`]; on methanol the twelve shifts up to `max_hessian_perturbation`
/// took 40 s.) Returns the solution and the shift added.
fn with_shift<T>(
    diagonal0: &[f64],
    s: &Settings,
    mut solve: impl FnMut(&[f64]) -> Result<T, QpFailure>,
) -> Result<(T, f64), QpFailure> {
    let mut extra = 0.0;
    let mut diagonal = diagonal0.to_vec();
    let mut tries = 0;
    loop {
        match solve(&diagonal) {
            Ok(solution) => return Ok((solution, extra)),
            Err(QpFailure::Unbounded | QpFailure::Stopped(_)) if tries < SHIFT_TRIES => {
                let next = if extra == 0.0 {
                    s.first_hessian_perturbation
                } else {
                    extra * s.perturb_inc_fact_first
                };
                for (d, &d0) in diagonal.iter_mut().zip(diagonal0) {
                    *d = d0 + next;
                }
                extra = next;
                tries += 1;
            }
            Err(e) => return Err(e),
        }
    }
}

/// The best optimality error and feasible objective a phase has reached, and how many
/// feasible iterates since then made no progress.
#[derive(Default)]
struct Progress {
    error: Option<f64>,
    objective: Option<f64>,
    idle: usize,
}

impl Progress {
    /// Records an iterate with errors `e` and objective `f`; true once [`STALL_ITERATIONS`]
    /// feasible iterates (to `constr_viol_tol`) in a row have made no progress. Progress is
    /// an optimality error below [`STALL_PROGRESS`] times the best, or a feasible objective
    /// below the best feasible one by more than [`STALL_OBJECTIVE`] relative (an unbounded
    /// objective's iterates keep a constant error while f falls). Infeasible iterates do not
    /// count: an excursion the filter allows may come back (COPS chain-3200 left feasibility
    /// for 150 iterations, its objective at −1.5·10³, and was solved after 413).
    fn stalled(&mut self, e: &Errors, f: f64, s: &Settings) -> bool {
        let error = self
            .error
            .is_none_or(|best| e.overall() < STALL_PROGRESS * best);
        let feasible = e.constraint_violation <= s.constr_viol_tol;
        let objective = feasible
            && self
                .objective
                .is_none_or(|best| f < best - STALL_OBJECTIVE * best.abs().max(1.0));
        if error {
            self.error = Some(e.overall());
        }
        if objective {
            self.objective = Some(f);
        }
        if error || objective {
            self.idle = 0;
        } else if feasible {
            self.idle += 1;
        }
        self.idle >= STALL_ITERATIONS
    }
}

/// Why an iteration has no step.
enum NoStep {
    /// Even the elastic QP cannot reduce the linearised violation, and there is no
    /// restoration phase (the merit globalisation): x is stationary for it.
    LocallyInfeasible,
    /// The elastic QP cannot reduce the linearised violation, or removes less than
    /// [`ELASTIC_REDUCTION`] of it at every weight after [`WEAK_ELASTIC_STEPS`] such steps:
    /// the restoration phase is to reduce it, and to tell whether x is locally infeasible
    /// (an inconsistent linearisation with the QP's B shifted is no proof of it: cam shape at
    /// n = 1000 ended so, feasible as it is).
    Restore,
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
    /// The regular QP's variable bounds, in the NLP's variables ([`qp_variable_bounds`]).
    bounds: Bounds,
    /// Weak elastic steps taken since the last step that was not one.
    weak_steps: usize,
    /// [`PENALTY_MARGIN`] times the largest ‖λ̂‖∞ of a regular QP so far: the least elastic
    /// weight ([`ELASTIC_WEIGHT`]).
    weight_floor: f64,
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
        let bounds = qp_variable_bounds(nlp);
        let mut regular_bounds = shape.variable_bounds.clone();
        regular_bounds.lower[..info.n()].copy_from_slice(&bounds.lower);
        regular_bounds.upper[..info.n()].copy_from_slice(&bounds.upper);
        let regular_shape = QpShape {
            variable_bounds: &regular_bounds,
            ..shape
        };
        let tolerance = (s.tol * 1e-2).clamp(1e-12, 1e-8);
        let problem = |e: QpFailure| SolveError::Problem(e.to_string());
        let ordering = s.linear_solver_order.into();
        Ok(Self {
            regular: QpSubproblem::new(&regular_shape, tolerance, ordering).map_err(problem)?,
            elastic: ElasticQp::new(&shape, info.m(), tolerance, ordering).map_err(problem)?,
            lift,
            bounds,
            weak_steps: 0,
            weight_floor: 0.0,
        })
    }

    /// Limits each later QP solve to `seconds` of wall time.
    fn set_time_limit(&mut self, seconds: f64) -> Result<(), QpFailure> {
        self.regular.set_time_limit(seconds)?;
        self.elastic.set_time_limit(seconds)
    }

    /// Raises the merit penalty ν above the QP's ‖λ̂‖∞ (eq. 18.32) and, for a regular QP,
    /// the least elastic weight ([`Self::weight_floor`]).
    fn note_multipliers(&mut self, search: &mut LineSearch, qp: &QpSolution, elastic: bool) {
        let largest = max_abs(&qp.lambda);
        if search.penalty < largest {
            search.penalty = PENALTY_MARGIN * largest;
        }
        if !elastic {
            self.weight_floor = self.weight_floor.max(PENALTY_MARGIN * largest);
        }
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
    /// [`ELASTIC_REDUCTION`] of the violation θ (a weak one if none does, or
    /// [`NoStep::Restore`] after [`WEAK_ELASTIC_STEPS`] of them where the point is
    /// `restorable`, infeasible beyond `constr_viol_tol`).
    fn step(
        &mut self,
        data: QpData<'_>,
        lifting: Option<&Lifting>,
        theta: f64,
        restorable: bool,
        s: &Settings,
    ) -> Result<QpStep, NoStep> {
        let regular = with_shift(data.diagonal, s, |diagonal| {
            self.solve_regular(&QpData { diagonal, ..data }, lifting)
        });
        match regular {
            Ok((solution, shift)) => {
                self.weak_steps = 0;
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
        let mut weight = (ELASTIC_WEIGHT * max_abs(data.gradient).max(1.0)).max(self.weight_floor);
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
                self.weak_steps = 0;
                return Err(match s.sqp_globalization {
                    SqpGlobalization::Filter => NoStep::Restore,
                    SqpGlobalization::Merit => NoStep::LocallyInfeasible,
                });
            }
            let weak = reduction < ELASTIC_REDUCTION * theta;
            self.weak_steps = if weak { self.weak_steps + 1 } else { 0 };
            if self.weak_steps > WEAK_ELASTIC_STEPS && restorable {
                self.weak_steps = 0;
                return Err(NoStep::Restore);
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

/// How an iteration's QP was solved, for the log's `qp_it` column.
#[derive(Clone, Copy)]
enum QpKind {
    /// By clarabel: its iterations.
    Regular(u32),
    /// The elastic QP, by clarabel: its iterations, marked `e`.
    Elastic(u32),
    /// On the last QP's active face ([`face_step`]), marked `a`.
    Face,
}

fn log_line(out: &mut dyn Write, r: &IterationRecord, qp: QpKind, penalty: f64) {
    let rg = if r.regularization > 0.0 {
        format!("{:5.1}", r.regularization.log10())
    } else {
        "    -".into()
    };
    let qp_iterations = match qp {
        QpKind::Regular(iterations) => iterations.to_string(),
        QpKind::Elastic(iterations) => format!("{iterations}e"),
        QpKind::Face => "a".into(),
    };
    let phase = match r.phase {
        PhaseKind::Regular => ' ',
        PhaseKind::Restoration => 'r',
    };
    let _ = writeln!(
        out,
        "{:4}{phase} {:14.7e} {:8.2e} {:8.2e} {rg}  {:8.2e}{} {:2} {:>6} {:9.2e}",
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
    phase: PhaseKind,
    iteration: usize,
    p: &Point,
    e: &Errors,
    delta: f64,
    step: Option<&Accepted>,
) -> IterationRecord {
    IterationRecord {
        phase,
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

/// The iterate for the callback, in the model's variables (the first `n` of a restoration
/// problem's).
fn snapshot<'a>(
    phase: PhaseKind,
    iteration: usize,
    n: usize,
    p: &'a Point,
    d: &'a Duals,
    e: &Errors,
) -> Snapshot<'a> {
    Snapshot {
        phase,
        iteration,
        x: &p.x[..n],
        lambda: &d.lambda,
        z_lower: &d.z_lower[..n],
        z_upper: &d.z_upper[..n],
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

/// One iteration's step: the QP's, accepted by the line search (`None` if no trial was),
/// with its multipliers and what it cost.
struct Step {
    accepted: Option<(Accepted, QpSolution)>,
    /// δ of B plus the QP's shift, for the log.
    delta: f64,
    /// δ of B alone.
    made_delta: f64,
    seconds: f64,
    qp_log: QpKind,
    /// The QP's active set, B's prediction for the next iteration.
    active: ActiveSet,
}

/// Builds B, solves the QP (or its elastic form) and searches along its step; the status
/// that ends the phase when there is no step. In the regular phase B is first made with the
/// large active-set weight on the equality rows beside its shift; if the QP solver fails on
/// that B, the iteration starts over with the moderate one
/// ([`HessianModel::moderate_shifted_penalty`]). The restoration phase keeps the moderate
/// one: its rows c(x) − p + n are all equalities, but the elastic p, n make them as free as
/// inequalities (with the large weight the 10-tray column's local infeasibility became a
/// failed restoration).
#[allow(clippy::too_many_arguments)]
fn step_at(
    nlp: &dyn Nlp,
    s: &Settings,
    session: &mut Session<'_>,
    point: &Point,
    duals: &Duals,
    hessian: &mut HessianModel,
    qps: &mut Qps,
    search: &mut LineSearch,
    active: ActiveSet,
    kind: PhaseKind,
) -> Result<Step, Status> {
    let info = nlp.info();
    let active = active
        .at(point, &info.constraint_bounds, &qps.bounds)
        .restricted_to(hessian.penalised_rows());
    if hessian.evaluate(nlp, point, duals).is_err() {
        return Err(Status::EvaluationError);
    }
    let at = At {
        nlp,
        s,
        point,
        active: &active,
    };
    let large = kind == PhaseKind::Regular;
    if large && let Some(step) = face_step(&at, hessian, qps, search) {
        return Ok(step);
    }
    let mut attempt = |hessian: &mut HessianModel, retry: bool| {
        attempt_step(&at, session, hessian, qps, search, retry)
    };
    hessian.moderate_shifted_penalty(!large);
    match attempt(hessian, large)? {
        Some(step) => Ok(step),
        None => {
            hessian.moderate_shifted_penalty(true);
            // Without a retry an attempt always ends in a step or a status.
            attempt(hessian, false)?.ok_or(Status::StepComputationFailed)
        }
    }
}

/// What one iteration's step is computed at.
struct At<'a> {
    nlp: &'a dyn Nlp,
    s: &'a Settings,
    point: &'a Point,
    /// The rows and bounds predicted active.
    active: &'a ActiveSet,
}

/// The step of an iteration whose QP is solved on the last QP's active face with the exact
/// Hessian ([`QpSubproblem::solve_on_last_face`]), its second-order corrections on the same
/// face, accepted by the line search. Once the active set has settled, as it has in an end
/// game, each QP is then one factorisation instead of a clarabel solve (15–30 interior-point
/// iterations), and B needs no convexification: positive definiteness on the face is what
/// the face's inertia checks, so the step is the Newton step of the KKT conditions on the
/// face (gasoil-100: 3.1 s → 0.4 s in the same 17 iterations; polygon-100: 80 → 60
/// iterations). `None` (the QP is solved in full) for a quasi-Newton B, when the face's
/// solution is not the QP's, and when the line search takes no trial.
fn face_step(
    at: &At<'_>,
    hessian: &mut HessianModel,
    qps: &mut Qps,
    search: &mut LineSearch,
) -> Option<Step> {
    let At { nlp, s, point, .. } = *at;
    let info = nlp.info();
    let clock = std::time::Instant::now();
    let zeros = vec![0.0; info.n()];
    let data = QpData {
        hessian: hessian.unmodified()?,
        diagonal: &zeros,
        gradient: &point.grad,
        jacobian: &point.jac,
        constraints: &point.c,
        x: &point.x,
    };
    let (mut solution, shift) = qps.regular.solve_on_last_face(&data, s)?;
    clip_to_bounds(&point.x, &mut solution.step, &info.variable_bounds);
    qps.note_multipliers(search, &solution, false);
    let regular = &mut qps.regular;
    let mut seconds = clock.elapsed().as_secs_f64();
    let mut correct = |constraints: &[f64]| {
        let clock = std::time::Instant::now();
        let corrected = QpData {
            constraints,
            ..data
        };
        let step = regular.solve_on_last_face(&corrected, s).map(|(mut q, _)| {
            clip_to_bounds(&point.x, &mut q.step, &info.variable_bounds);
            q.step
        });
        seconds += clock.elapsed().as_secs_f64();
        step
    };
    let direction = Direction {
        d: &solution.step,
        predicted_violation: 0.0,
    };
    let accepted = search.search(nlp, s, point, &direction, &mut correct)?;
    Some(Step {
        delta: shift,
        made_delta: shift,
        seconds,
        qp_log: QpKind::Face,
        active: ActiveSet::of(&solution, &info.constraint_bounds),
        accepted: Some((accepted, solution)),
    })
}

/// One try of [`step_at`] on the evaluated Hessian: `None` if `retry` and the QP solver
/// failed on a B shifted beside the large active-set weight.
fn attempt_step(
    at: &At<'_>,
    session: &mut Session<'_>,
    hessian: &mut HessianModel,
    qps: &mut Qps,
    search: &mut LineSearch,
    retry: bool,
) -> Result<Option<Step>, Status> {
    let At {
        nlp,
        s,
        point,
        active,
    } = *at;
    let info = nlp.info();
    let lifting = hessian.lifting();
    let clock = std::time::Instant::now();
    let b = match hessian.make(point, active, s) {
        Ok(b) => b,
        Err(NotMade::Evaluation) => return Err(Status::EvaluationError),
        Err(NotMade::NotConvexifiable) => return Err(Status::StepComputationFailed),
    };
    let data = QpData {
        hessian: b.values,
        diagonal: b.diagonal,
        gradient: &point.grad,
        jacobian: &point.jac,
        constraints: &point.c,
        x: &point.x,
    };
    let (theta, largest_violation) = violation(&point.c, &info.constraint_bounds);
    if qps.set_time_limit(session.remaining_time()).is_err() {
        return Err(Status::StepComputationFailed);
    }
    let restorable = largest_violation > s.constr_viol_tol;
    let step = qps.step(data, lifting.as_ref(), theta, restorable, s);
    let mut seconds = clock.elapsed().as_secs_f64();
    let conditioning_failed = b.shifted_beside_large_penalty
        && match &step {
            Ok(qp) => qp.shift > 0.0,
            Err(NoStep::Qp(failure)) => {
                matches!(failure, QpFailure::Unbounded | QpFailure::Stopped(_))
            }
            Err(NoStep::Restore | NoStep::LocallyInfeasible) => false,
        };
    if retry && conditioning_failed {
        return Ok(None);
    }
    let mut qp = match step {
        Ok(qp) => qp,
        Err(NoStep::Restore) => return Err(Status::RestorationFailed),
        Err(NoStep::LocallyInfeasible) => return Err(Status::LocalInfeasibility),
        Err(NoStep::Qp(QpFailure::TimeLimit)) => return Err(Status::TimeLimit),
        Err(NoStep::Qp(failure)) => {
            if s.print_level >= 1 {
                let _ = writeln!(session.out(), "QP failed: {failure}");
            }
            return Err(Status::StepComputationFailed);
        }
    };
    clip_to_bounds(&point.x, &mut qp.solution.step, &info.variable_bounds);
    recover_multipliers(nlp, point, active, b.rho, &mut qp.solution);
    qps.note_multipliers(search, &qp.solution, qp.elastic);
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
            .map(|mut q| {
                clip_to_bounds(&point.x, &mut q.step, &info.variable_bounds);
                q.step
            });
        soc_seconds += clock.elapsed().as_secs_f64();
        step
    };
    let accepted = search.search(nlp, s, point, &direction, &mut correct);
    seconds += soc_seconds;
    Ok(Some(Step {
        delta: b.delta + qp.shift,
        made_delta: b.delta,
        seconds,
        qp_log: if qp.elastic {
            QpKind::Elastic(qp.solution.iterations)
        } else {
            QpKind::Regular(qp.solution.iterations)
        },
        active: ActiveSet::of(&qp.solution, &info.constraint_bounds),
        accepted: accepted.map(|a| (a, qp.solution)),
    }))
}

/// The restoration phase's return test: true at the variables of an iterate that ends it.
type ReturnTest<'e> = dyn FnMut(&[f64]) -> bool + 'e;

/// Which phase runs, from where, and what else ends it.
struct Phase<'e> {
    kind: PhaseKind,
    /// The number of its first iteration (a restoration phase continues the regular count,
    /// and the session's limits count both).
    first_iteration: usize,
    /// The model's variable count (a restoration problem has more).
    model_n: usize,
    start: (Vec<f64>, Duals),
    /// The restoration phase's return test at its iterate's variables.
    exit: Option<&'e mut ReturnTest<'e>>,
}

/// Where a phase stopped.
struct PhaseEnd {
    /// `None`: the restoration phase's return test passed.
    status: Option<Status>,
    point: Point,
    duals: Duals,
    errors: Errors,
    /// The number the next iteration would have.
    next_iteration: usize,
    restoration_iterations: usize,
    history: Vec<IterationRecord>,
    kkt: KktStats,
    linear_solver_seconds: f64,
}

/// Runs the SQP iteration on `nlp` (already validated) until convergence or a limit.
pub(super) fn run(
    nlp: &dyn Nlp,
    s: &Settings,
    session: &mut Session<'_>,
) -> Result<Outcome, SolveError> {
    let m = nlp.info().m();
    let phase = Phase {
        kind: PhaseKind::Regular,
        first_iteration: 0,
        model_n: nlp.info().n(),
        start: start(nlp, session, s),
        exit: None,
    };
    if s.print_level >= 1 {
        log_header(session.out(), s);
    }
    let end = iterate(nlp, s, session, phase)?;
    let point = end.point;
    Ok(Outcome {
        solution: Solution {
            status: end
                .status
                .expect("only a restoration phase ends by its return test"),
            objective: point.f,
            constraints: point.c.clone(),
            x: point.x,
            lambda: end.duals.lambda,
            z_lower: end.duals.z_lower,
            z_upper: end.duals.z_upper,
        },
        iterations: end.next_iteration,
        restoration_iterations: end.restoration_iterations,
        scaled_objective: point.f,
        overall_error: end.errors.overall(),
        errors: end.errors,
        mu: 0.0,
        scaling: Scaling::identity(m),
        linear_algebra: end.kkt,
        linear_solver_seconds: end.linear_solver_seconds,
        history: end.history,
    })
}

/// How a restoration phase ended: the regular phase's next point (`None` if the phase failed,
/// with the status that ends the solve in `phase.status`) and what the phase cost.
struct Restored {
    point: Option<Point>,
    phase: PhaseEnd,
}

/// Runs the restoration phase from `point` ([`FeasibilityNlp`]) with the regular phase's
/// `filter` and returns the regular phase's next point, or the status that ends the solve:
/// a phase that converges without returning has found a minimiser of the violation
/// (local infeasibility) or failed.
fn restore(
    nlp: &dyn Nlp,
    point: &Point,
    filter: &Filter,
    iteration: usize,
    s: &Settings,
    session: &mut Session<'_>,
) -> Result<Restored, SolveError> {
    let info = nlp.info();
    let (theta_r, _) = violation(&point.c, &info.constraint_bounds);
    let feasibility = FeasibilityNlp::new(nlp, &point.x, &point.c);
    let mut filter = filter.clone();
    filter.add(theta_r, point.f);
    let required = s.required_infeasibility_reduction * theta_r;
    let (n, m) = (info.n(), info.m());
    let mut returned: Option<(Vec<f64>, f64, Vec<f64>)> = None;
    let mut exit = |v: &[f64]| {
        let x = &v[..n];
        let (Ok(c), Ok(f)) = (feasibility.model_constraints_at(x), nlp.objective(x)) else {
            return false;
        };
        let (theta, _) = violation(&c, &info.constraint_bounds);
        let back = theta <= required && filter.accepts(theta, f);
        if back {
            returned = Some((x.to_vec(), f, c));
        }
        back
    };
    let start = feasibility.info().start.clone();
    let nv = start.len();
    let phase = Phase {
        kind: PhaseKind::Restoration,
        first_iteration: iteration,
        model_n: n,
        start: (
            start,
            Duals {
                lambda: vec![0.0; m],
                z_lower: vec![0.0; nv],
                z_upper: vec![0.0; nv],
            },
        ),
        exit: Some(&mut exit),
    };
    let mut end = iterate(&feasibility, s, session, phase)?;
    let status = match (end.status, returned) {
        (None, Some((x, f, c))) => match with_derivatives(nlp, x, f, c) {
            Ok(point) => {
                return Ok(Restored {
                    point: Some(point),
                    phase: end,
                });
            }
            Err(_) => Status::EvaluationError,
        },
        (inner, _) => {
            let (_, max) = match feasibility.model_constraints_at(&end.point.x[..n]) {
                Ok(c) => violation(&c, &info.constraint_bounds),
                Err(_) => (f64::INFINITY, f64::INFINITY),
            };
            failed_phase_status(inner.unwrap_or(Status::RestorationFailed), max, s)
        }
    };
    end.status = Some(status);
    Ok(Restored {
        point: None,
        phase: end,
    })
}

/// Runs one phase of the SQP iteration on `nlp` from `phase.start`.
fn iterate(
    nlp: &dyn Nlp,
    s: &Settings,
    session: &mut Session<'_>,
    phase: Phase<'_>,
) -> Result<PhaseEnd, SolveError> {
    let mut exit = phase.exit;
    let info = nlp.info();
    let (x0, mut duals) = phase.start;
    let mut point = evaluate(nlp, x0).map_err(|e| SolveError::StartPoint {
        what: "objective, constraints or their derivatives",
        reason: e.to_string(),
    })?;
    if phase.kind == PhaseKind::Regular && session.warm_start().is_none() {
        duals.lambda = least_squares_multipliers(nlp, &point, s);
    }
    let mut hessian = HessianModel::new(nlp, s)?;
    let mut qps = Qps::new(nlp, hessian.pattern(), hessian.lifting_width(), s)?;
    let (theta0, _) = violation(&point.c, &info.constraint_bounds);
    let mut search = LineSearch {
        globalization: match s.sqp_globalization {
            SqpGlobalization::Filter => {
                Globalization::Filter(FilterRule::with_funnel(theta0, s, s.sqp_funnel_fact))
            }
            SqpGlobalization::Merit => Globalization::Merit,
        },
        penalty: 0.0,
    };
    let mut active = ActiveSet::initial(&point, &info.constraint_bounds, &qps.bounds);
    let mut history = Vec::new();
    let mut kkt = KktStats::default();
    let (mut last, mut delta, mut qp_log) = (None::<Accepted>, 0.0, QpKind::Regular(0));
    let mut iteration = phase.first_iteration;
    let (mut acceptable_iterations, mut tiny_steps, mut restoration_iterations) = (0, 0, 0);
    let mut progress = Progress::default();
    let mut multipliers_reset_at = None;
    let mut linear_solver_seconds = 0.0;
    let mut last_errors;
    let status = loop {
        let e = errors(nlp, &point, &duals, s);
        last_errors = e;
        let r = record(phase.kind, iteration, &point, &e, delta, last.as_ref());
        if s.print_level >= 1 {
            log_line(session.out(), &r, qp_log, search.penalty);
        }
        history.push(r);
        let seen = snapshot(phase.kind, iteration, phase.model_n, &point, &duals, &e);
        if session.observe(&seen) == Flow::Stop {
            break Some(Status::UserStop);
        }
        if iteration > phase.first_iteration
            && let Some(exit) = exit.as_mut()
            && exit(&point.x)
        {
            break None;
        }
        if is_optimal(&e, s) {
            break Some(Status::Optimal);
        }
        acceptable_iterations = if is_acceptable(&e, s) {
            acceptable_iterations + 1
        } else {
            0
        };
        if s.acceptable_iter > 0 && acceptable_iterations >= s.acceptable_iter {
            break Some(Status::Acceptable);
        }
        let unbounded_objective =
            -point.f > s.diverging_objective_tol && e.constraint_violation <= s.constr_viol_tol;
        if unbounded_objective || max_abs(&point.x) > s.diverging_iterates_tol {
            break Some(Status::Diverging);
        }
        if tiny_steps >= 2 {
            break Some(Status::TinyStep);
        }
        if progress.stalled(&e, point.f, s) {
            break Some(Status::Stalled);
        }
        if let Some(limit) = session.limit(iteration) {
            break Some(limit);
        }
        let step = step_at(
            nlp,
            s,
            session,
            &point,
            &duals,
            &mut hessian,
            &mut qps,
            &mut search,
            active,
            phase.kind,
        );
        let failed = match step {
            Ok(step) => {
                kkt.factorizations += 1;
                kkt.inertia_corrections += usize::from(step.made_delta > 0.0);
                kkt.solves += 1;
                linear_solver_seconds += step.seconds;
                delta = step.delta;
                qp_log = step.qp_log;
                active = step.active;
                match step.accepted {
                    Some((accepted, qp)) => {
                        let x = accepted.x.clone();
                        let new = match with_derivatives(nlp, x, accepted.f, accepted.c.clone()) {
                            Ok(new) => new,
                            Err(_) => break Some(Status::EvaluationError),
                        };
                        blend(&mut duals, &qp, accepted.alpha);
                        hessian.after_step(nlp, &point, &new, &duals.lambda);
                        // A step the merit fallback cut below rounding leaves x where it
                        // was, and the next iteration would repeat it (an MCOT gait start ran
                        // 2950 such iterations to max_iter): a tiny step too.
                        let stalled = below_rounding(&qp.step, accepted.alpha, &point.x);
                        tiny_steps = if accepted.tag == 't' || stalled {
                            tiny_steps + 1
                        } else {
                            0
                        };
                        point = new;
                        last = Some(accepted);
                        iteration += 1;
                        continue;
                    }
                    None => match s.sqp_globalization {
                        SqpGlobalization::Filter => Status::RestorationFailed,
                        SqpGlobalization::Merit => Status::TinyStep,
                    },
                }
            }
            Err(status) => status,
        };
        // A QP that fails at a feasible point, where there is nothing to restore, may have
        // failed on multipliers grown huge (the 30-tray column: 10¹⁶, and clarabel stopped
        // with InsufficientProgress): once per iterate the multipliers restart from their
        // least-squares estimate there, the restoration phase's reset without the phase.
        let feasible = e.constraint_violation <= s.constr_viol_tol;
        if failed == Status::StepComputationFailed
            && feasible
            && multipliers_reset_at != Some(iteration)
        {
            multipliers_reset_at = Some(iteration);
            duals = Duals {
                lambda: least_squares_multipliers(nlp, &point, s),
                z_lower: vec![0.0; info.n()],
                z_upper: vec![0.0; info.n()],
            };
            active = ActiveSet::initial(&point, &info.constraint_bounds, &qps.bounds);
            if s.print_level >= 1 {
                let _ = writeln!(
                    session.out(),
                    "The multipliers restart from their least-squares estimate."
                );
            }
            continue;
        }
        let Globalization::Filter(rule) = &mut search.globalization else {
            break Some(failed);
        };
        // Only infeasibility can be restored: at a feasible point the phase would return at
        // once, having only reset the multipliers.
        let restorable = matches!(
            failed,
            Status::RestorationFailed | Status::StepComputationFailed
        ) && e.constraint_violation > s.constr_viol_tol;
        if phase.kind == PhaseKind::Restoration || !restorable {
            break Some(failed);
        }
        if s.print_level >= 1 {
            let _ = writeln!(session.out(), "Entering the restoration phase.");
        }
        // A restoration problem the method cannot set up (dense BFGS on its n + 2m
        // variables) ends the solve as a failed phase, not as an error of the user's problem.
        let restored = match restore(nlp, &point, &rule.filter, iteration, s, session) {
            Ok(restored) => restored,
            Err(error) => {
                if s.print_level >= 1 {
                    let _ = writeln!(session.out(), "Restoration phase not run: {error}");
                }
                break Some(Status::RestorationFailed);
            }
        };
        let inner = restored.phase;
        restoration_iterations += inner.next_iteration - iteration;
        history.extend(inner.history);
        kkt.factorizations += inner.kkt.factorizations;
        kkt.inertia_corrections += inner.kkt.inertia_corrections;
        kkt.solves += inner.kkt.solves;
        linear_solver_seconds += inner.linear_solver_seconds;
        iteration = inner.next_iteration;
        let Some(restored_point) = restored.point else {
            break inner.status;
        };
        rule.filter
            .add(violation(&point.c, &info.constraint_bounds).0, point.f);
        point = restored_point;
        duals = Duals {
            lambda: vec![0.0; info.m()],
            z_lower: vec![0.0; info.n()],
            z_upper: vec![0.0; info.n()],
        };
        active = ActiveSet::initial(&point, &info.constraint_bounds, &qps.bounds);
        last = None;
    };
    // Every exit leaves `point` and `duals` as they were when `last_errors` was measured.
    Ok(PhaseEnd {
        status,
        point,
        duals,
        errors: last_errors,
        next_iteration: iteration,
        restoration_iterations,
        history,
        kkt,
        linear_solver_seconds,
    })
}
