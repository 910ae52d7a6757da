//! The interior-point algorithm as a small state machine (Wächter & Biegler 2006, Algorithm A):
//! each iteration of the regular phase checks convergence, updates μ, computes the primal-dual
//! direction with inertia correction and runs the filter line search. When the line search
//! fails, the feasibility restoration phase runs the same machine on the restoration problem
//! ([`super::restoration`]) until its exit test accepts an iterate.
//!
//! The machine holds its components, each owning its state: the [`Barrier`], the
//! [`LineSearch`] with its filter, the [`Progress`], the KKT system and a [`Workspace`]. The
//! framework's [`Session`] owns the limits, the callback and the log.

use super::barrier::{AdaptiveMu, Barrier, average_complementarity, probing_mu};
use super::init::{least_squares_multipliers, pushed_start, starting_point};
use super::iterate::{Evaluated, Iterate, theta};
use super::kkt::{Kkt, KktFailure, SolveQuality};
use super::lbfgs::Lbfgs;
use super::line_search::{Accepted, At, Direction, LineSearch, Search};
use super::log;
use super::problem::{EvalFailure, Problem};
use super::progress::{Progress, StepInfo};
use super::restoration::{
    ExitTest, Original, RestorationNlp, reset_bound_multipliers, restoration_settings,
};
use super::scaling::scaling_at;
use super::warm_start::warm_point;
use crate::nlp::Nlp;
use crate::solve::phase::failed_phase_status;
use crate::solve::{
    Errors, Flow, HessianApproximation, IterationRecord, Outcome, PhaseKind, Session, Settings,
    Snapshot, Solution, SolveError, Status, WarmStart,
};

impl From<EvalFailure> for SolveError {
    fn from(e: EvalFailure) -> Self {
        SolveError::StartPoint {
            what: e.what,
            reason: e.reason,
        }
    }
}

/// Phases of the state machine.
enum Phase {
    Regular,
    Restoration,
    Done(Status),
    /// The restoration phase's exit test accepted the iterate (restoration machines only).
    Returned,
    /// The restoration phase could not be set up.
    Failed(SolveError),
}

/// Buffers of the iteration, allocated once per solve.
struct Workspace {
    /// Lower Hessian values.
    hess: Vec<f64>,
    /// Σ (+ ξ with L-BFGS) of the current factorisation.
    sigma: Vec<f64>,
    /// Jᵀy in w-space.
    jty: Vec<f64>,
}

/// The machine of one phase: the regular phase, or (with an exit test) a restoration phase.
struct Solver<'a, 'x, 'c> {
    p: Problem<'a>,
    s: &'a Settings,
    session: &'x mut Session<'c>,
    kkt: Kkt,
    /// The restoration phase's KKT system, analysed at its first entry and kept.
    restoration_kkt: Option<Kkt>,
    it: Iterate,
    ev: Evaluated,
    barrier: Barrier,
    search: LineSearch,
    progress: Progress,
    work: Workspace,
    /// The limited-memory Hessian approximation (`None`: exact Hessians).
    lbfgs: Option<Lbfgs>,
    kind: PhaseKind,
    /// Iterations done before this machine started (for numbering and the limits).
    iter_offset: usize,
    /// The restoration phase's exit test (restoration machines only).
    exit: Option<ExitTest<'a, 'a, 'a>>,
}

pub(crate) fn evaluate(p: &Problem<'_>, w: &[f64]) -> Result<Evaluated, EvalFailure> {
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

/// Runs the interior-point method on `nlp` (checked by the framework) in `session`.
pub(crate) fn run(
    nlp: &dyn Nlp,
    s: &Settings,
    session: &mut Session<'_>,
) -> Result<Outcome, SolveError> {
    let warm = session.warm_start();
    let mut solver = Solver::new(nlp, s, session, warm, None)?;
    if s.print_level >= 5 {
        let name = solver.kkt.solver_name();
        log::header(solver.session.out(), &solver.p, name);
    }
    let status = solver.run()?;
    Ok(solver.finish(status))
}

impl<'a, 'x, 'c> Solver<'a, 'x, 'c> {
    /// The machine at the problem's start point, or at `warm` (checked by the framework), with
    /// the KKT system `kkt` when one was analysed for this problem before.
    fn new(
        nlp: &'a dyn Nlp,
        s: &'a Settings,
        session: &'x mut Session<'c>,
        warm: Option<&WarmStart>,
        kkt: Option<Kkt>,
    ) -> Result<Self, SolveError> {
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
        p.set_scaling(scaling_at(&p, &x0, s)?);
        let mut kkt = match kkt {
            Some(mut kkt) => {
                kkt.reset();
                kkt
            }
            None => Kkt::new(&p, s.linear_solver.into(), s.linear_solver_order.into())?,
        };
        let (mut it, mu) = match warm {
            Some(warm) => warm_point(&p, s, warm)?,
            None => (starting_point(&p, s)?, s.mu_init),
        };
        let ev = evaluate(&p, &it.w)?;
        if warm.is_none_or(|w| w.lambda.is_empty()) {
            it.y = least_squares_multipliers(&p, &mut kkt, &it, &ev.grad, &ev.jac, s);
        }
        let adaptive = AdaptiveMu::from_settings(s, &p, &it);
        let work = Workspace {
            hess: vec![0.0; p.hessian_pattern().nnz()],
            sigma: vec![0.0; p.nw()],
            jty: vec![0.0; p.nw()],
        };
        let lbfgs = (s.hessian_approximation == HessianApproximation::LimitedMemory).then(|| {
            Lbfgs::new(
                s.limited_memory_max_history,
                s.limited_memory_init_val,
                s.limited_memory_init_val_min,
                s.limited_memory_init_val_max,
            )
        });
        Ok(Self {
            search: LineSearch::new(theta(&ev.h), s),
            barrier: Barrier::new(mu, adaptive, s),
            p,
            s,
            session,
            kkt,
            restoration_kkt: None,
            it,
            ev,
            progress: Progress::new(),
            work,
            lbfgs,
            kind: PhaseKind::Regular,
            iter_offset: 0,
            exit: None,
        })
    }

    /// Runs the state machine to its end.
    fn run(&mut self) -> Result<Status, SolveError> {
        let mut phase = Phase::Regular;
        loop {
            phase = match phase {
                Phase::Regular => self.regular_iteration(),
                Phase::Restoration => self.restoration_phase(),
                Phase::Done(status) => return Ok(status),
                Phase::Returned => unreachable!("only a restoration machine returns"),
                Phase::Failed(e) => return Err(e),
            };
        }
    }

    /// Runs a restoration machine: `None` when its exit test accepted an iterate, else the
    /// status it ended with (a failed line search ends it: it has no restoration of its own).
    fn run_restoration(&mut self) -> Option<Status> {
        loop {
            match self.regular_iteration() {
                Phase::Regular => {}
                Phase::Returned => return None,
                Phase::Restoration | Phase::Failed(_) => return Some(Status::RestorationFailed),
                Phase::Done(status) => return Some(status),
            }
        }
    }

    fn errors(&self, mu: f64) -> Errors {
        self.p.errors(&self.it, &self.ev, mu, self.s.s_max)
    }

    /// One iteration of the regular phase (Algorithm A, steps ).
    fn regular_iteration(&mut self) -> Phase {
        let e0 = self.errors(0.0);
        self.record(&e0);
        if let Some(phase) = self.observe(&e0) {
            return phase;
        }
        if let Some(status) = self.termination(&e0) {
            return Phase::Done(status);
        }
        let direction = match self
            .update_barrier_and_factor(&e0)
            .and_then(|()| self.newton_step(self.barrier.mu))
        {
            Ok(d) => d,
            Err(status) => return Phase::Done(status),
        };
        let at = At {
            p: &self.p,
            s: self.s,
            barrier: &self.barrier,
            it: &self.it,
            ev: &self.ev,
        };
        // The restoration phase's Jacobian [J −I I] has full rank: refinement is enough there,
        // and its factorisation keeps its δ_c.
        let regular = self.exit.is_none();
        let direction = at.without_regularisation(direction, &mut self.kkt, regular);
        match self.search.search(&at, &direction, &mut self.kkt) {
            Search::Accepted(step) => {
                if step.tiny {
                    self.barrier.force_decrease();
                }
                if let Err(status) = self.take_step(step, &direction) {
                    return Phase::Done(status);
                }
                self.progress.iter += 1;
                self.adapt_perturbation_floor();
                Phase::Regular
            }
            Search::NeedsRestoration { tiny } => {
                if tiny {
                    self.barrier.force_decrease();
                }
                Phase::Restoration
            }
        }
    }

    /// Hands the iterate to the user's callback and, in a restoration phase, to the exit test.
    fn observe(&mut self, e0: &Errors) -> Option<Phase> {
        let original = match &self.exit {
            None => None,
            Some(exit) => match exit.original(&self.it.w) {
                Some(original) => Some(original),
                None => return None,
            },
        };
        if self.session.has_callback() && self.notify(e0, original.as_ref()) == Flow::Stop {
            return Some(Phase::Done(Status::UserStop));
        }
        let iteration = self.iter_offset + self.progress.iter;
        match (&self.exit, original) {
            (Some(exit), Some(original)) if exit.accepts(iteration, &self.it.w, &original) => {
                Some(Phase::Returned)
            }
            _ => None,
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
        let backtracks = self.progress.last.trials.saturating_sub(1);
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

    /// Convergence (tol and the unscaled tolerances), acceptable level, divergence, and the
    /// session's limits.
    fn termination(&mut self, e0: &Errors) -> Option<Status> {
        if let Some(status) = self.progress.converged(e0, self.s) {
            return Some(status);
        }
        let n = self.p.n;
        let unbounded_objective = -self.p.unscaled_objective(self.ev.f)
            > self.s.diverging_objective_tol
            && e0.constraint_violation <= self.s.constr_viol_tol;
        if unbounded_objective
            || self.it.w[..n]
                .iter()
                .any(|x| x.abs() > self.s.diverging_iterates_tol)
        {
            return Some(Status::Diverging);
        }
        self.session.limit(self.iter_offset + self.progress.iter)
    }

    /// Sets μ for this iteration and factorises the KKT matrix; in the adaptive free mode
    /// μ then comes from probing on that factorisation. A changed μ resets the filter.
    fn update_barrier_and_factor(&mut self, e0: &Errors) -> Result<(), Status> {
        let (p, it, ev, s) = (&self.p, &self.it, &self.ev, self.s);
        let barrier_error = |mu: f64| p.errors(it, ev, mu, s.s_max).overall();
        let average = || average_complementarity(p, it);
        let update = self
            .barrier
            .update(e0.overall(), &barrier_error, &average, s);
        if update.changed {
            self.search.rule.filter.clear();
        }
        self.factor_kkt()?;
        if update.probe {
            let mu = match average_complementarity(&self.p, &self.it) {
                Some(_) => self.probe()?,
                None => s.mu_min,
            };
            self.barrier.set_probed(mu, s);
            self.search.rule.filter.clear();
        }
        Ok(())
    }

    /// μ from Mehrotra's probing: the affine-scaling step (μ = 0) on the factorised system.
    fn probe(&mut self) -> Result<f64, Status> {
        let affine = self.newton_step(0.0)?;
        let nw = self.p.nw();
        let (mut dzl, mut dzu) = (vec![0.0; nw], vec![0.0; nw]);
        self.p
            .bound_multiplier_steps(&self.it, &affine.dw, 0.0, &mut dzl, &mut dzu);
        Ok(probing_mu(
            &self.p, &self.it, &affine.dw, &dzl, &dzu, self.s,
        ))
    }

    /// Solves the factorised KKT system for `rhs`; while the refined residual says the matrix
    /// is numerically singular, raises δ_w and solves again (IPOPT's residual_ratio_singular).
    fn solve_perturbing(&mut self, rhs: Vec<f64>) -> Result<Vec<f64>, Status> {
        loop {
            let mut x = rhs.clone();
            let failure = match self.kkt.solve(&mut x, self.s) {
                Ok(SolveQuality::Accurate) => return Ok(x),
                Ok(SolveQuality::Singular) => {
                    let (sigma, mu) = (&self.work.sigma, self.barrier.mu);
                    match self.kkt.perturb_for_singularity(sigma, mu, self.s) {
                        Ok(()) => continue,
                        Err(failure) => failure,
                    }
                }
                Err(failure) => failure,
            };
            self.log_kkt_failure(&failure);
            return Err(Status::StepComputationFailed);
        }
    }

    fn log_kkt_failure(&mut self, failure: &KktFailure) {
        if self.s.print_level >= 5 {
            let _ = writeln!(self.session.out(), "KKT system: {failure}");
        }
    }

    /// Hessian and KKT factorisation with inertia correction (Algorithm IC), Σ into the
    /// workspace. With L-BFGS the Hessian block is ξ I minus the low-rank term, and Σ includes ξ.
    fn factor_kkt(&mut self) -> Result<(), Status> {
        let (nw, n, m) = (self.p.nw(), self.p.n, self.p.m);
        let hess = &mut self.work.hess;
        hess.fill(0.0);
        if self.lbfgs.is_none() && self.p.hessian(&self.it.w, 1.0, &self.it.y, hess).is_err() {
            return Err(Status::EvaluationError);
        }
        let sigma = &mut self.work.sigma;
        self.p.sigma(&self.it, sigma);
        if let Some(lbfgs) = &self.lbfgs {
            sigma[..n].iter_mut().for_each(|d| *d += lbfgs.xi());
        }
        self.kkt.set_blocks(hess, sigma, &self.ev.jac);
        if let Some(lbfgs) = &self.lbfgs {
            self.kkt.set_low_rank(lbfgs.low_rank(nw + m));
        }
        if let Err(failure) = self.kkt.factor(&self.work.sigma, self.barrier.mu, self.s) {
            self.log_kkt_failure(&failure);
            return Err(Status::StepComputationFailed);
        }
        self.settle_low_rank()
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
    fn newton_step(&mut self, mu: f64) -> Result<Direction, Status> {
        let (nw, m) = (self.p.nw(), self.p.m);
        let mut rhs = vec![0.0; nw + m];
        self.p.barrier_gradient(
            &self.it.w,
            &self.ev.grad,
            mu,
            self.s.kappa_d,
            &mut rhs[..nw],
        );
        let jty = &mut self.work.jty;
        self.p
            .jacobian_transpose_times(&self.ev.jac, &self.it.y, jty);
        let barrier_rhs: Vec<f64> = (0..nw).map(|i| -(rhs[i] + jty[i])).collect();
        rhs[..nw].copy_from_slice(&barrier_rhs);
        for (r, h) in rhs[nw..].iter_mut().zip(&self.ev.h) {
            *r = -h;
        }
        let mut rhs = self.solve_perturbing(rhs)?;
        let dy = rhs.split_off(nw);
        Ok(Direction {
            dw: rhs,
            dy,
            barrier_rhs,
        })
    }

    /// Takes the accepted step: w ← trial, y ← y + α Δy, z ← z + α_z Δz with the safeguard;
    /// evaluates the derivatives at the new point and updates L-BFGS.
    fn take_step(&mut self, step: Accepted, d: &Direction) -> Result<(), Status> {
        let (dw, dy) = match &step.correction {
            Some((dw, dy)) => (dw, dy),
            None => (&d.dw, &d.dy),
        };
        let nw = self.p.nw();
        let (mu, tau) = (self.barrier.mu, self.barrier.tau);
        let (mut dzl, mut dzu) = (vec![0.0; nw], vec![0.0; nw]);
        self.p
            .bound_multiplier_steps(&self.it, dw, mu, &mut dzl, &mut dzu);
        let alpha_z = self.p.max_dual_step(&self.it, &dzl, &dzu, tau);
        for i in 0..nw {
            self.it.zl[i] += alpha_z * dzl[i];
            self.it.zu[i] += alpha_z * dzu[i];
        }
        let alpha = step.alpha;
        for (y, d) in self.it.y.iter_mut().zip(dy) {
            *y += alpha * d;
        }
        // IPOPT's ||d||: the direction's norm, before the step size α.
        let step_norm = dw.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let old_w = std::mem::replace(&mut self.it.w, step.trial.w);
        self.p
            .safeguard_bound_multipliers(&mut self.it, mu, self.s.kappa_sigma);
        let mut ev = Evaluated {
            f: step.trial.f,
            grad: vec![0.0; nw],
            h: step.trial.h,
            jac: vec![0.0; self.ev.jac.len()],
        };
        if self.p.gradient(&self.it.w, &mut ev.grad).is_err()
            || self.p.jacobian(&self.it.w, &mut ev.jac).is_err()
        {
            return Err(Status::EvaluationError);
        }
        self.update_quasi_newton(&old_w, &ev);
        self.ev = ev;
        self.progress.last = StepInfo {
            alpha_pr: alpha,
            alpha_du: alpha_z,
            tag: step.tag,
            trials: step.backtracks + 1,
            step_norm,
            regularization: self.kkt.delta_w,
        };
        Ok(())
    }

    /// Stores the L-BFGS pair s = x₊ − x, y = ∇ₓL(x₊, λ₊) − ∇ₓL(x, λ₊), if L-BFGS is on.
    fn update_quasi_newton(&mut self, old_w: &[f64], new: &Evaluated) {
        let Some(lbfgs) = self.lbfgs.as_mut() else {
            return;
        };
        let (n, nw) = (self.p.n, self.p.nw());
        let (mut jty_old, mut jty_new) = (vec![0.0; nw], vec![0.0; nw]);
        self.p
            .jacobian_transpose_times(&self.ev.jac, &self.it.y, &mut jty_old);
        self.p
            .jacobian_transpose_times(&new.jac, &self.it.y, &mut jty_new);
        let s = (0..n).map(|i| self.it.w[i] - old_w[i]).collect();
        let y = (0..n)
            .map(|i| (new.grad[i] + jty_new[i]) - (self.ev.grad[i] + jty_old[i]))
            .collect();
        lbfgs.update(s, y);
    }

    /// Calls the user's callback with the current iterate; in a restoration phase x, the
    /// objective and the constraint violation are the original problem's at the iterate.
    fn notify(&mut self, e0: &Errors, original: Option<&Original>) -> Flow {
        let n = self.p.n;
        let lambda = self.p.unscaled_multipliers(&self.it.y);
        let z_lower = self.p.unscaled_bound_multipliers(&self.it.zl);
        let z_upper = self.p.unscaled_bound_multipliers(&self.it.zu);
        let mut snapshot = Snapshot {
            phase: self.kind,
            iteration: self.iter_offset + self.progress.iter,
            x: &self.it.w[..n],
            lambda: &lambda,
            z_lower: &z_lower,
            z_upper: &z_upper,
            objective: self.p.unscaled_objective(self.ev.f),
            constraint_violation: e0.constraint_violation,
            dual_infeasibility: e0.dual_infeasibility,
            complementarity: e0.complementarity,
            mu: self.barrier.mu,
        };
        if let (Some(exit), Some(original)) = (&self.exit, original) {
            let p = exit.problem();
            let n = p.n;
            let w = &self.it.w[..original.nw];
            snapshot.x = &w[..n];
            snapshot.z_lower = &z_lower[..n];
            snapshot.z_upper = &z_upper[..n];
            snapshot.objective = p.unscaled_objective(original.f);
            snapshot.constraint_violation = p.constraint_violation(w, &original.h);
        }
        self.session.observe(&snapshot)
    }

    /// Appends the history record of the current iterate and prints its log line.
    fn record(&mut self, e0: &Errors) {
        let last = self.progress.last;
        let r = IterationRecord {
            phase: self.kind,
            iter: self.iter_offset + self.progress.iter,
            objective: self.p.unscaled_objective(self.ev.f),
            inf_pr: e0.primal_infeasibility,
            inf_du: e0.scaled_dual_infeasibility / e0.dual_scaling,
            mu: self.barrier.mu,
            step_norm: last.step_norm,
            regularization: last.regularization,
            alpha_du: last.alpha_du,
            alpha_pr: last.alpha_pr,
            tag: last.tag,
            line_search_trials: last.trials,
        };
        if self.s.print_level >= 5 && r.iter.is_multiple_of(self.s.print_frequency_iter) {
            log::iteration(self.session.out(), &r);
        }
        self.progress.history.push(r);
    }

    /// Runs the restoration phase from the current iterate (Sec. 3.3) and returns the next
    /// phase: back to the regular phase at the accepted restoration iterate, or the end.
    fn restoration_phase(&mut self) -> Phase {
        let s = self.s;
        let theta_r = theta(&self.ev.h);
        let mu = self.barrier.mu;
        let phi_r = self
            .p
            .barrier_objective(&self.it.w, self.ev.f, mu, s.kappa_d);
        let mu_r = self.ev.h.iter().fold(mu, |a, v| a.max(v.abs()));
        let (resto, warm) = RestorationNlp::new(
            &self.p,
            &self.it,
            &self.ev.h,
            mu_r,
            s.resto_penalty_parameter,
        );
        let settings = restoration_settings(s, mu_r);
        let offset = self.iter_offset + self.progress.iter;
        let exit = ExitTest::new(
            &resto,
            &self.search.rule.filter,
            (theta_r, phi_r),
            mu,
            offset,
            s,
        );
        let kkt = self.restoration_kkt.take();
        let mut inner = match Solver::new(&resto, &settings, self.session, Some(&warm), kkt) {
            Ok(inner) => inner,
            Err(source) => {
                return Phase::Failed(SolveError::Restoration {
                    iteration: offset,
                    source: Box::new(source),
                });
            }
        };
        inner.kind = PhaseKind::Restoration;
        inner.iter_offset = offset;
        inner.exit = Some(exit);
        let inner_status = inner.run_restoration();
        let resto_it = inner.it.clone();
        let (iterations, last) = (inner.progress.iter, inner.progress.last);
        self.kkt.absorb(&inner.kkt);
        self.progress.history.append(&mut inner.progress.history);
        let kkt = inner.kkt;
        self.restoration_kkt = Some(kkt);
        self.progress.iter += iterations;
        self.progress.last = last;
        self.leave_restoration(inner_status, resto_it, theta_r, phi_r)
    }

    /// Takes the restoration iterate's w and bound multipliers back into the regular phase, or
    /// ends the solve with the status the restoration outcome implies (`inner`: `None` when the
    /// exit test accepted the iterate).
    fn leave_restoration(
        &mut self,
        inner: Option<Status>,
        resto: Iterate,
        theta_r: f64,
        phi_r: f64,
    ) -> Phase {
        let nw = self.p.nw();
        let candidate = Iterate {
            w: resto.w[..nw].to_vec(),
            y: vec![0.0; self.p.m],
            zl: reset_bound_multipliers(&resto.zl, nw, self.s),
            zu: reset_bound_multipliers(&resto.zu, nw, self.s),
        };
        let Ok(ev) = evaluate(&self.p, &candidate.w) else {
            return Phase::Done(Status::RestorationFailed);
        };
        let status = inner.map(|inner| {
            let violation = self.p.constraint_violation(&candidate.w, &ev.h);
            failed_phase_status(inner, violation, self.s)
        });
        // A failed phase keeps whichever point is less infeasible.
        if let Some(status) = status
            && theta(&ev.h) >= theta_r
        {
            return Phase::Done(status);
        }
        self.it = candidate;
        self.ev = ev;
        self.it.y = least_squares_multipliers(
            &self.p,
            &mut self.kkt,
            &self.it,
            &self.ev.grad,
            &self.ev.jac,
            self.s,
        );
        match status {
            Some(status) => Phase::Done(status),
            None => {
                self.search.rule.filter.add(theta_r, phi_r);
                Phase::Regular
            }
        }
    }

    /// What the framework needs for the solution and report of `status` at the current
    /// iterate.
    fn finish(self, status: Status) -> Outcome {
        let e0 = self.errors(0.0);
        let n = self.p.n;
        let mut g = vec![0.0; self.p.m];
        if self.p.constraint_values(&self.it.w, &mut g).is_err() {
            g.fill(f64::NAN);
        }
        self.p.unscale_constraints(&mut g);
        let solution = Solution {
            status,
            x: self.it.w[..n].to_vec(),
            objective: self.p.unscaled_objective(self.ev.f),
            constraints: g,
            lambda: self.p.unscaled_multipliers(&self.it.y),
            z_lower: self.p.unscaled_bound_multipliers(&self.it.zl),
            z_upper: self.p.unscaled_bound_multipliers(&self.it.zu),
        };
        let history = self.progress.history;
        let restoration_iterations = history
            .iter()
            .filter(|r| r.phase == PhaseKind::Restoration)
            .count();
        Outcome {
            solution,
            iterations: self.progress.iter,
            restoration_iterations,
            scaled_objective: self.ev.f,
            overall_error: e0.overall(),
            errors: e0,
            mu: self.barrier.mu,
            scaling: self.p.scaling.clone(),
            linear_algebra: self.kkt.stats,
            linear_solver_seconds: self.kkt.seconds(),
            history,
        }
    }
}
