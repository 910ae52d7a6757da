//! The interior-point algorithm as a small state machine (Wächter & Biegler 2006, Algorithm A):
//! each iteration of the regular phase checks convergence, updates μ, computes the primal-dual
//! direction with inertia correction and runs the filter line search. When the line search
//! fails, the feasibility restoration phase ([`super::restoration`]) runs the same machine on
//! the restoration problem and hands back a point the filter accepts.

use super::barrier::AdaptiveMu;
use super::callback::{Callback, Flow, PhaseKind, Snapshot};
use super::convergence::Errors;
use super::filter::Filter;
use super::init::{least_squares_multipliers, pushed_start, starting_point};
use super::iterate::{Evaluated, Iterate, theta};
use super::kkt::{Kkt, KktFailure, SolveQuality};
use super::lbfgs::Lbfgs;
use super::line_search::{Direction, StepOutcome};
use super::log;
use super::problem::{EvalFailure, Problem};
use super::report::{IterationRecord, Solution, SolveReport, Timings};
use super::scaling::Scaling;
use super::settings::{Settings, SettingsError};
use super::status::Status;
use super::warm_start::{WarmStart, warm_point};
use crate::linsol::{LinearSolverChoice, LinsolError};
use crate::nlp::Nlp;
use std::io::Write;
use std::time::Instant;
use thiserror::Error;

/// A solve could not start.
#[derive(Debug, Error)]
pub enum SolveError {
    /// The settings are invalid.
    #[error(transparent)]
    Settings(#[from] SettingsError),
    /// The KKT pattern could not be analysed.
    #[error("linear solver: {0}")]
    Linsol(#[from] LinsolError),
    /// The problem data are inconsistent.
    #[error("invalid problem: {0}")]
    Problem(String),
    /// The model cannot be evaluated at the start point.
    #[error("cannot evaluate the {what} at the start point: {reason}")]
    StartPoint {
        /// Which function.
        what: &'static str,
        /// Why.
        reason: String,
    },
}

impl From<EvalFailure> for SolveError {
    fn from(e: EvalFailure) -> Self {
        SolveError::StartPoint {
            what: e.what,
            reason: e.reason,
        }
    }
}

/// Phases of the state machine.
pub(crate) enum Phase {
    Regular,
    Restoration,
    Done(Status),
}

/// What a solve may be given beyond the problem and the settings.
#[derive(Default)]
pub struct SolveControl<'c> {
    /// Where the log goes (per `print_level`); `None`: standard output.
    pub out: Option<&'c mut dyn Write>,
    /// Called at every iterate, in every phase; returning [`Flow::Stop`] ends the solve.
    pub callback: Option<&'c mut Callback<'c>>,
    /// A primal-dual point to start from instead of the model's start.
    pub warm_start: Option<&'c WarmStart>,
}

/// Step facts shown in the log line of the next iteration.
#[derive(Clone, Copy)]
pub(crate) struct StepInfo {
    pub alpha_pr: f64,
    pub alpha_du: f64,
    pub tag: char,
    pub trials: usize,
    pub step_norm: f64,
    pub regularization: f64,
}

/// Everything the iterations share.
pub(crate) struct Solver<'a, N> {
    pub p: Problem<'a, N>,
    pub s: &'a Settings,
    pub kkt: Kkt,
    pub it: Iterate,
    pub ev: Evaluated,
    pub mu: f64,
    pub tau: f64,
    pub filter: Filter,
    pub theta_max: f64,
    pub theta_min: f64,
    pub iter: usize,
    pub force_mu_decrease: bool,
    acceptable_streak: usize,
    pub last: StepInfo,
    pub history: Vec<IterationRecord>,
    pub out: &'a mut dyn Write,
    pub started: Instant,
    pub callback: Option<&'a mut Callback<'a>>,
    /// The phase this machine runs (the restoration phase runs its own machine).
    pub kind: PhaseKind,
    /// Iterations done before this machine started (for numbering).
    pub iter_offset: usize,
    /// The adaptive barrier strategy's state (`None`: monotone).
    pub adaptive: Option<AdaptiveMu>,
    /// The limited-memory Hessian approximation (`None`: exact Hessians).
    pub lbfgs: Option<Lbfgs>,
}

/// Solves `nlp` with `settings`, writing IPOPT's log to `out` (per `print_level`).
pub fn solve_with_output<N: Nlp>(
    nlp: &N,
    settings: &Settings,
    out: &mut dyn Write,
) -> Result<(Solution, SolveReport), SolveError> {
    let control = SolveControl {
        out: Some(out),
        ..SolveControl::default()
    };
    solve_controlled(nlp, settings, control)
}

/// Solves `nlp` with `settings`, printing the log to standard output (per `print_level`).
pub fn solve<N: Nlp>(nlp: &N, settings: &Settings) -> Result<(Solution, SolveReport), SolveError> {
    solve_controlled(nlp, settings, SolveControl::default())
}

/// Solves `nlp` with `settings` and the log destination, callback and warm start of `control`.
pub fn solve_controlled<N: Nlp>(
    nlp: &N,
    settings: &Settings,
    control: SolveControl<'_>,
) -> Result<(Solution, SolveReport), SolveError> {
    settings.validate()?;
    let info = nlp.info();
    check_problem(info).map_err(SolveError::Problem)?;
    if let Some(warm) = control.warm_start {
        warm.check(&info.variable_names, info.m())
            .map_err(SolveError::Problem)?;
    }
    let mut stdout = std::io::stdout();
    let out: &mut dyn Write = match control.out {
        Some(out) => out,
        None => &mut stdout,
    };
    let mut solver = Solver::new(nlp, settings, out, control.warm_start)?;
    if settings.print_level >= 5 {
        log::header(solver.out, &solver.p, solver.kkt.solver_name());
    }
    if let Some(callback) = control.callback {
        solver.callback = Some(callback);
    }
    let status = solver.run();
    Ok(solver.finish(status))
}

/// Dimensions, crossed or NaN bounds, and a non-finite start point, before any iteration.
fn check_problem(info: &crate::nlp::ProblemInfo) -> Result<(), String> {
    let (n, m) = (info.n(), info.m());
    let vb = &info.variable_bounds;
    let cb = &info.constraint_bounds;
    if vb.lower.len() != n || vb.upper.len() != n || info.variable_names.len() != n {
        return Err(format!(
            "variable bounds or names do not have length n = {n}"
        ));
    }
    if cb.upper.len() != m || info.constraint_names.len() != m {
        return Err(format!(
            "constraint bounds or names do not have length m = {m}"
        ));
    }
    let crossed = |lo: &[f64], hi: &[f64], names: &[String], what: &str| {
        (0..lo.len())
            .find(|&i| lo[i].is_nan() || hi[i].is_nan() || lo[i] > hi[i])
            .map(|i| {
                format!(
                    "{what} '{}' has lower bound {} > upper bound {}",
                    names[i], lo[i], hi[i]
                )
            })
    };
    if let Some(e) = crossed(&vb.lower, &vb.upper, &info.variable_names, "variable") {
        return Err(e);
    }
    if let Some(e) = crossed(&cb.lower, &cb.upper, &info.constraint_names, "constraint") {
        return Err(e);
    }
    match info.start.iter().position(|v| !v.is_finite()) {
        Some(i) => Err(format!(
            "start value of '{}' is {}",
            info.variable_names[i], info.start[i]
        )),
        None => Ok(()),
    }
}

pub(crate) fn evaluate<N: Nlp>(p: &Problem<'_, N>, w: &[f64]) -> Result<Evaluated, EvalFailure> {
    let mut ev = Evaluated {
        f: p.objective(w)?,
        grad: vec![0.0; p.nw()],
        h: vec![0.0; p.m],
        jac: vec![0.0; p.jacobian_pattern().nnz()],
    };
    p.gradient(w, &mut ev.grad)?;
    p.residual(w, &mut ev.h)?;
    p.jacobian(w, &mut ev.jac)?;
    Ok(ev)
}

impl<'a, N: Nlp> Solver<'a, N> {
    /// The machine at the model's start point, or at `warm` (whose lengths are checked).
    pub(crate) fn new(
        nlp: &'a N,
        s: &'a Settings,
        out: &'a mut dyn Write,
        warm: Option<&WarmStart>,
    ) -> Result<Self, SolveError> {
        let started = Instant::now();
        let mut p = Problem::new(nlp, s.bound_relax_factor);
        let x0 = match warm {
            Some(warm) => pushed_start(
                &p,
                &warm.x,
                s.warm_start_bound_push,
                s.warm_start_bound_frac,
            ),
            None => pushed_start(&p, &nlp.info().start, s.bound_push, s.bound_frac),
        };
        p.set_scaling(Scaling::from_settings(&p, &x0, s)?);
        let choice = match s.linear_solver.as_str() {
            "dense" => LinearSolverChoice::Dense,
            _ => LinearSolverChoice::Faer,
        };
        let mut kkt = Kkt::new(&p, choice)?;
        let (mut it, mu) = match warm {
            Some(warm) => warm_point(&p, s, warm)?,
            None => (starting_point(&p, s)?, s.mu_init),
        };
        let ev = evaluate(&p, &it.w)?;
        if warm.is_none_or(|w| w.lambda.is_empty()) {
            it.y = least_squares_multipliers(&p, &mut kkt, &it, &ev.grad, &ev.jac, s);
        }
        let theta0 = theta(&ev.h);
        let adaptive = AdaptiveMu::from_settings(s, &p, &it);
        Ok(Self {
            p,
            s,
            kkt,
            it,
            ev,
            mu,
            tau: s.tau_min.max(1.0 - mu),
            filter: Filter::default(),
            theta_max: s.theta_max_fact * theta0.max(1.0),
            theta_min: s.theta_min_fact * theta0.max(1.0),
            iter: 0,
            force_mu_decrease: false,
            acceptable_streak: 0,
            last: StepInfo {
                alpha_pr: 0.0,
                alpha_du: 0.0,
                tag: ' ',
                trials: 0,
                step_norm: 0.0,
                regularization: 0.0,
            },
            history: Vec::new(),
            out,
            started,
            callback: None,
            kind: PhaseKind::Regular,
            iter_offset: 0,
            adaptive,
            lbfgs: (s.hessian_approximation == "limited-memory").then(|| {
                Lbfgs::new(
                    s.limited_memory_max_history,
                    s.limited_memory_init_val,
                    s.limited_memory_init_val_min,
                    s.limited_memory_init_val_max,
                )
            }),
        })
    }

    /// Runs the state machine to its end.
    fn run(&mut self) -> Status {
        let mut phase = Phase::Regular;
        loop {
            phase = match phase {
                Phase::Regular => self.regular_iteration(),
                Phase::Restoration => self.restoration_phase(),
                Phase::Done(status) => return status,
            };
        }
    }

    /// Runs the regular phase only: a line-search failure ends the solve (the machine of the
    /// restoration phase itself has no restoration).
    pub(crate) fn run_without_restoration(&mut self) -> Status {
        loop {
            match self.regular_iteration() {
                Phase::Regular => {}
                Phase::Restoration => return Status::RestorationFailed,
                Phase::Done(status) => return status,
            }
        }
    }

    pub(crate) fn errors(&self, mu: f64) -> Errors {
        self.p.errors(&self.it, &self.ev, mu, self.s.s_max)
    }

    /// One iteration of the regular phase (Algorithm A, steps ).
    fn regular_iteration(&mut self) -> Phase {
        let e0 = self.errors(0.0);
        self.record(&e0);
        if self.notify(&e0) == Flow::Stop {
            return Phase::Done(Status::UserStop);
        }
        if let Some(status) = self.termination(&e0) {
            return Phase::Done(status);
        }
        let direction = match self
            .update_barrier_and_factor(&e0)
            .and_then(|sigma| self.newton_step(&sigma, self.mu))
        {
            Ok(d) => d,
            Err(status) => return Phase::Done(status),
        };
        match self.line_search(&direction) {
            StepOutcome::Accepted => {
                self.iter += 1;
                self.adapt_perturbation_floor();
                Phase::Regular
            }
            StepOutcome::NeedsRestoration => Phase::Restoration,
            StepOutcome::EvaluationFailed => Phase::Done(Status::EvaluationError),
        }
    }

    /// Raises the floor of δ_w tenfold (from first_hessian_perturbation, at most a tenth of
    /// max_hessian_perturbation) after a step cut by `backtrack_perturbation_trigger`
    /// backtracks or more; lowers it tenfold after a step taken without backtracking, to 0
    /// below 1e-3 first_hessian_perturbation. Like a trust region, a larger δ_w shortens the
    /// Newton step along directions of little curvature, where the filter keeps cutting it.
    fn adapt_perturbation_floor(&mut self) {
        let s = self.s;
        let floor = &mut self.kkt.delta_w_floor;
        let backtracks = self.last.trials.saturating_sub(1);
        if s.backtrack_perturbation_trigger > 0 && backtracks >= s.backtrack_perturbation_trigger {
            *floor = (10.0 * *floor)
                .max(s.first_hessian_perturbation)
                .min(0.1 * s.max_hessian_perturbation);
        } else if backtracks == 0 {
            *floor = if *floor > 1e-3 * s.first_hessian_perturbation {
                0.1 * *floor
            } else {
                0.0
            };
        }
    }

    /// Convergence (tol and the unscaled tolerances), acceptable level, and limits.
    fn termination(&mut self, e0: &Errors) -> Option<Status> {
        let s = self.s;
        let error = e0.overall();
        if error <= s.tol
            && e0.dual_infeasibility <= s.dual_inf_tol
            && e0.constraint_violation <= s.constr_viol_tol
            && e0.complementarity <= s.compl_inf_tol
        {
            return Some(Status::Optimal);
        }
        let acceptable = error <= s.acceptable_tol
            && e0.dual_infeasibility <= s.acceptable_dual_inf_tol
            && e0.constraint_violation <= s.acceptable_constr_viol_tol
            && e0.complementarity <= s.acceptable_compl_inf_tol;
        self.acceptable_streak = if acceptable {
            self.acceptable_streak + 1
        } else {
            0
        };
        if s.acceptable_iter > 0 && self.acceptable_streak >= s.acceptable_iter {
            return Some(Status::Acceptable);
        }
        let n = self.p.n;
        if self.it.w[..n]
            .iter()
            .any(|x| x.abs() > s.diverging_iterates_tol)
        {
            return Some(Status::Diverging);
        }
        if self.iter >= s.max_iter {
            return Some(Status::MaxIterations);
        }
        if self.started.elapsed().as_secs_f64() > s.max_wall_time {
            return Some(Status::TimeLimit);
        }
        None
    }

    /// Solves the factorised KKT system for `rhs`; while the refined residual says the matrix
    /// is numerically singular, raises δ_w and solves again (IPOPT's residual_ratio_singular).
    fn solve_perturbing(&mut self, sigma: &[f64], rhs: Vec<f64>) -> Result<Vec<f64>, Status> {
        loop {
            let mut x = rhs.clone();
            match self.kkt.solve(&mut x, self.s) {
                Ok(SolveQuality::Accurate) => return Ok(x),
                Ok(SolveQuality::Singular) => {
                    if let Err(failure) = self.kkt.perturb_for_singularity(sigma, self.mu, self.s) {
                        self.log_kkt_failure(&failure);
                        return Err(Status::StepComputationFailed);
                    }
                }
                Err(failure) => {
                    self.log_kkt_failure(&failure);
                    return Err(Status::StepComputationFailed);
                }
            }
        }
    }

    fn log_kkt_failure(&mut self, failure: &KktFailure) {
        if self.s.print_level >= 5 {
            let _ = writeln!(self.out, "KKT system: {failure}");
        }
    }

    /// Hessian and KKT factorisation with inertia correction (Algorithm IC); returns Σ.
    /// With L-BFGS the Hessian block is ξ I minus the low-rank term, and Σ returned includes ξ.
    pub(crate) fn factor_kkt(&mut self) -> Result<Vec<f64>, Status> {
        let (nw, n, m) = (self.p.nw(), self.p.n, self.p.m);
        let mut hess = vec![0.0; self.p.hessian_pattern().nnz()];
        if self.lbfgs.is_none()
            && self
                .p
                .hessian(&self.it.w, 1.0, &self.it.y, &mut hess)
                .is_err()
        {
            return Err(Status::EvaluationError);
        }
        let mut sigma = vec![0.0; nw];
        self.p.sigma(&self.it, &mut sigma);
        if let Some(lbfgs) = &self.lbfgs {
            sigma[..n].iter_mut().for_each(|d| *d += lbfgs.xi());
        }
        self.kkt.set_blocks(&hess, &sigma, &self.ev.jac);
        if let Some(lbfgs) = &self.lbfgs {
            self.kkt.set_low_rank(lbfgs.low_rank(nw + m));
        }
        if let Err(failure) = self.kkt.factor(&sigma, self.mu, self.s) {
            self.log_kkt_failure(&failure);
            return Err(Status::StepComputationFailed);
        }
        self.settle_low_rank()?;
        Ok(sigma)
    }

    /// With L-BFGS: drops the oldest pairs until the Woodbury capacitance of the factorised
    /// system is nonsingular (ill-conditioned when the stored steps become linearly dependent),
    /// down to B = ξ I.
    fn settle_low_rank(&mut self) -> Result<(), Status> {
        let Some(lbfgs) = self.lbfgs.as_mut() else {
            return Ok(());
        };
        let dim = self.p.nw() + self.p.m;
        loop {
            match self.kkt.prepare_low_rank(self.s) {
                Ok(true) => return Ok(()),
                Ok(false) => {
                    lbfgs.drop_oldest();
                    self.kkt.set_low_rank(lbfgs.low_rank(dim));
                }
                Err(failure) => {
                    self.log_kkt_failure(&failure);
                    return Err(Status::StepComputationFailed);
                }
            }
        }
    }

    /// The Newton step of eq. (13) for barrier parameter `mu` on the factorised system.
    pub(crate) fn newton_step(&mut self, sigma: &[f64], mu: f64) -> Result<Direction, Status> {
        let (nw, m) = (self.p.nw(), self.p.m);
        let mut rhs = vec![0.0; nw + m];
        self.p.barrier_gradient(
            &self.it.w,
            &self.ev.grad,
            mu,
            self.s.kappa_d,
            &mut rhs[..nw],
        );
        let mut jty = vec![0.0; nw];
        self.p
            .jacobian_transpose_times(&self.ev.jac, &self.it.y, &mut jty);
        let barrier_rhs: Vec<f64> = (0..nw).map(|i| -(rhs[i] + jty[i])).collect();
        rhs[..nw].copy_from_slice(&barrier_rhs);
        for (r, h) in rhs[nw..].iter_mut().zip(&self.ev.h) {
            *r = -h;
        }
        let mut rhs = self.solve_perturbing(sigma, rhs)?;
        let dy = rhs.split_off(nw);
        Ok(Direction {
            dw: rhs,
            dy,
            barrier_rhs,
        })
    }

    /// Calls the callback, if any, with the current iterate.
    fn notify(&mut self, e0: &Errors) -> Flow {
        let Some(callback) = self.callback.as_deref_mut() else {
            return Flow::Continue;
        };
        let n = self.p.n;
        callback(&Snapshot {
            phase: self.kind,
            iteration: self.iter_offset + self.iter,
            x: &self.it.w[..n],
            lambda: &self.p.unscaled_multipliers(&self.it.y),
            z_lower: &self.p.unscaled_bound_multipliers(&self.it.zl),
            z_upper: &self.p.unscaled_bound_multipliers(&self.it.zu),
            objective: self.p.unscaled_objective(self.ev.f),
            constraint_violation: e0.constraint_violation,
            dual_infeasibility: e0.dual_infeasibility,
            complementarity: e0.complementarity,
            mu: self.mu,
        })
    }

    /// Appends the history record of the current iterate and prints its log line.
    fn record(&mut self, e0: &Errors) {
        let r = IterationRecord {
            phase: self.kind,
            iter: self.iter_offset + self.iter,
            objective: self.p.unscaled_objective(self.ev.f),
            inf_pr: e0.primal_infeasibility,
            inf_du: e0.scaled_dual_infeasibility / e0.dual_scaling,
            mu: self.mu,
            step_norm: self.last.step_norm,
            regularization: self.last.regularization,
            alpha_du: self.last.alpha_du,
            alpha_pr: self.last.alpha_pr,
            tag: self.last.tag,
            line_search_trials: self.last.trials,
        };
        if self.s.print_level >= 5 {
            log::iteration(self.out, &r);
        }
        self.history.push(r);
    }

    /// The solution and report for `status` at the current iterate.
    fn finish(self, status: Status) -> (Solution, SolveReport) {
        let e0 = self.errors(0.0);
        let n = self.p.n;
        let mut g = vec![0.0; self.p.m];
        if self.p.constraint_values(&self.it.w, &mut g).is_err() {
            g.fill(f64::NAN);
        }
        self.p.unscale_constraints(&mut g);
        let objective = self.p.unscaled_objective(self.ev.f);
        let solution = Solution {
            status,
            x: self.it.w[..n].to_vec(),
            objective,
            constraints: g,
            lambda: self.p.unscaled_multipliers(&self.it.y),
            z_lower: self.p.unscaled_bound_multipliers(&self.it.zl),
            z_upper: self.p.unscaled_bound_multipliers(&self.it.zu),
        };
        let restoration_iterations = self
            .history
            .iter()
            .filter(|r| r.phase == PhaseKind::Restoration)
            .count();
        let report = SolveReport {
            status,
            message: status.message().to_string(),
            iterations: self.iter,
            restoration_iterations,
            objective,
            scaled_objective: self.ev.f,
            overall_error: e0.overall(),
            errors: e0,
            mu: self.mu,
            evaluations: self.p.counts(),
            scaling: self.p.scaling.clone(),
            linear_algebra: self.kkt.stats,
            timings: Timings {
                total: self.started.elapsed().as_secs_f64(),
                evaluation: self.p.eval_seconds(),
                linear_solver: self.kkt.seconds(),
            },
            history: self.history,
        };
        if self.s.print_level >= 1 {
            log::summary(self.out, &report);
        }
        (solution, report)
    }
}
