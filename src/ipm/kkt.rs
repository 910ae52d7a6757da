//! The reduced primal-dual KKT system (Wächter & Biegler 2006, eq. (13)):
//!
//! ```text
//! [ W + Σ + δ_w I    Jᵀ   ] [Δw]     [ r_w ]
//! [ J              −δ_c I ] [Δy] = − [ r_y ]
//! ```
//!
//! assembled on a pattern fixed once (diagonal, Hessian lower triangle, Jacobian, slack −1
//! entries), factorised with the inertia correction of Algorithm IC (Sec. 3.1), and solved with
//! iterative refinement.

use super::lbfgs::{LowRank, Woodbury};
use super::problem::Problem;
use crate::linsol::{
    Inertia, LinearSolverChoice, LinsolError, Ordering, SymmetricPattern, SymmetricSolver,
    refine_from, solve_refined,
};
use crate::solve::{KktStats, Settings};

/// Why no search direction could be computed.
#[derive(Debug, Clone, thiserror::Error)]
pub(crate) enum KktFailure {
    /// δ_w exceeded `max_hessian_perturbation`.
    #[error("the Hessian perturbation exceeded max_hessian_perturbation")]
    PerturbationTooLarge,
    /// The linear solver failed.
    #[error("linear solver: {0}")]
    Linsol(#[from] LinsolError),
}

/// How accurately a KKT solve met its right-hand side after refinement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum SolveQuality {
    /// The residual is acceptable.
    Accurate,
    /// The relative residual exceeds `residual_ratio_singular`: the matrix is numerically
    /// singular and needs a larger perturbation.
    Singular,
}

/// The KKT matrix, its solver and the perturbation memory of Algorithm IC.
pub(crate) struct Kkt {
    pattern: SymmetricPattern,
    values: Vec<f64>,
    nw: usize,
    m: usize,
    hess_start: usize,
    jac_start: usize,
    slack_start: usize,
    solver: Box<dyn SymmetricSolver>,
    /// The backend's own zero-pivot tolerance (used unchanged while δ_w = 0).
    zero_pivot_tol: f64,
    delta_w_last: f64,
    /// Smallest δ_w of the next factorisations (raised after heavy backtracking).
    pub delta_w_floor: f64,
    /// δ_w and δ_c of the current factorisation.
    pub delta_w: f64,
    pub delta_c: f64,
    pub stats: KktStats,
    seconds: f64,
    /// Whether the backend was asked for more accurate factorisations since the matrix was
    /// last assembled (once per matrix, as IPOPT).
    quality_raised: bool,
    /// Whether δ_w alone once failed to correct the inertia (up to max_hessian_perturbation):
    /// the Jacobian is then taken as rank-deficient, and every later factorisation starts with
    /// δ_c > 0.
    jacobian_degenerate: bool,
    /// The right-hand side of the solve in progress, kept for a second solve after a
    /// quality increase (reused from solve to solve).
    rhs_copy: Vec<f64>,
    /// A rank-2k term subtracted from the Hessian block (L-BFGS), with its Woodbury factors
    /// for the factorisation numbered `.2`.
    low_rank: Option<(LowRank, Option<Woodbury>, usize)>,
}

impl Kkt {
    /// The pattern of the KKT matrix for `problem`, analysed once.
    pub fn new(
        problem: &Problem<'_>,
        choice: LinearSolverChoice,
        ordering: Ordering,
    ) -> Result<Self, LinsolError> {
        let (nw, m) = (problem.nw(), problem.m);
        let mut rows: Vec<usize> = (0..nw + m).collect();
        let mut cols = rows.clone();
        let hess = problem.hessian_pattern();
        let hess_start = rows.len();
        rows.extend(hess.rows());
        cols.extend(hess.cols());
        let jac = problem.jacobian_pattern();
        let jac_start = rows.len();
        rows.extend(jac.rows().iter().map(|r| nw + r));
        cols.extend(jac.cols());
        let slack_start = rows.len();
        for (k, &j) in problem.slack_rows.iter().enumerate() {
            rows.push(nw + j);
            cols.push(problem.n + k);
        }
        let pattern = SymmetricPattern {
            n: nw + m,
            rows,
            cols,
        };
        let mut solver = choice.build(ordering);
        solver.analyze(&pattern)?;
        let mut values = vec![0.0; pattern.nnz()];
        values[slack_start..].fill(-1.0);
        let zero_pivot_tol = solver.zero_pivot_tol();
        Ok(Self {
            pattern,
            values,
            nw,
            m,
            hess_start,
            jac_start,
            slack_start,
            solver,
            zero_pivot_tol,
            delta_w_last: 0.0,
            delta_w_floor: 0.0,
            delta_w: 0.0,
            delta_c: 0.0,
            stats: KktStats::default(),
            seconds: 0.0,
            quality_raised: false,
            jacobian_degenerate: false,
            rhs_copy: Vec::new(),
            low_rank: None,
        })
    }

    /// Name of the linear solver.
    pub fn solver_name(&self) -> &'static str {
        self.solver.name()
    }

    /// Makes the Hessian block W − U M⁻¹ Uᵀ (a limited-memory quasi-Newton matrix) until the
    /// next [`Kkt::set_blocks`].
    pub fn set_low_rank(&mut self, low_rank: Option<LowRank>) {
        self.low_rank = low_rank.map(|l| (l, None, 0));
    }

    /// Writes W (lower Hessian values), Σ and J into the matrix; drops any low-rank term.
    pub fn set_blocks(&mut self, hess: &[f64], sigma: &[f64], jac: &[f64]) {
        self.low_rank = None;
        self.values[self.hess_start..self.jac_start].copy_from_slice(hess);
        self.values[self.jac_start..self.slack_start].copy_from_slice(jac);
        self.values[..self.nw].copy_from_slice(sigma);
    }

    fn factor_with(
        &mut self,
        sigma: &[f64],
        delta_w: f64,
        delta_c: f64,
    ) -> Result<Inertia, KktFailure> {
        for (d, s) in self.values[..self.nw].iter_mut().zip(sigma) {
            *d = s + delta_w;
        }
        self.values[self.nw..self.nw + self.m].fill(-delta_c);
        self.solver
            .set_zero_pivot_tol(zero_pivot_tol(self.zero_pivot_tol, delta_w));
        (self.delta_w, self.delta_c) = (delta_w, delta_c);
        self.refactor()
    }

    /// Factorises the values as they stand.
    fn refactor(&mut self) -> Result<Inertia, KktFailure> {
        self.stats.factorizations += 1;
        let start = std::time::Instant::now();
        let inertia = self.solver.factor(&self.values);
        self.seconds += start.elapsed().as_secs_f64();
        Ok(inertia?)
    }

    /// Asks the backend for more accurate factorisations, once per matrix, and refactorises
    /// with them; `None` if it was asked already or cannot (IPOPT's IncreaseQuality).
    fn refactor_more_accurately(&mut self) -> Result<Option<Inertia>, KktFailure> {
        if self.quality_raised || !self.solver.increase_quality() {
            return Ok(None);
        }
        self.quality_raised = true;
        self.stats.quality_increases += 1;
        self.refactor().map(Some)
    }

    fn is_correct(&self, inertia: Inertia) -> bool {
        inertia.positive == self.nw && inertia.negative == self.m && inertia.zero == 0
    }

    /// Factorises with the smallest perturbation (δ_w, δ_c) that gives the inertia
    /// (n_w, m, 0) (Algorithm IC); `sigma` is the diagonal Σ of the barrier terms.
    pub fn factor(&mut self, sigma: &[f64], mu: f64, s: &Settings) -> Result<(), KktFailure> {
        let regularization =
            s.jacobian_regularization_value * mu.powf(s.jacobian_regularization_exponent);
        // An LDLᵀ without pivoting needs the quasi-definite form: δ_c > 0 from the start
        // (with δ_c = 0 it meets exact zero pivots whatever the true inertia); so does a
        // Jacobian found rank-deficient.
        let first_c =
            if self.m > 0 && (self.solver.needs_quasi_definite() || self.jacobian_degenerate) {
                regularization
            } else {
                0.0
            };
        self.quality_raised = false;
        let inertia = self.factor_with(sigma, self.delta_w_floor, first_c)?;
        if self.is_correct(inertia) {
            return Ok(());
        }
        // IC-2: zero eigenvalues mean a singular Jacobian: regularise the constraint block.
        let mut delta_c = if inertia.zero > 0 {
            regularization
        } else {
            first_c
        };
        let mut delta_w = self.first_trial_delta_w(s);
        loop {
            self.stats.inertia_corrections += 1;
            let inertia = self.factor_with(sigma, delta_w, delta_c)?;
            if self.is_correct(inertia) {
                self.delta_w_last = delta_w;
                return Ok(());
            }
            delta_w *= if self.delta_w_last == 0.0 {
                s.perturb_inc_fact_first
            } else {
                s.perturb_inc_fact
            };
            if delta_w > s.max_hessian_perturbation {
                // A dependent constraint row whose zero pivot the factorisation computed as
                // rounding noise shows no zero eigenvalue, and no δ_w corrects that inertia.
                // As IPOPT: once δ_w is exhausted with δ_c = 0, climb it again with δ_c > 0.
                if delta_c > 0.0 || self.m == 0 {
                    return Err(KktFailure::PerturbationTooLarge);
                }
                delta_c = regularization;
                self.jacobian_degenerate = true;
                delta_w = self.first_trial_delta_w(s);
            }
        }
    }

    /// The first δ_w > 0 Algorithm IC tries: δ_w⁰ after a factorisation that needed none,
    /// otherwise the last one decreased by κ_w⁻ (not below δ_w^min or the floor).
    fn first_trial_delta_w(&self, s: &Settings) -> f64 {
        if self.delta_w_last == 0.0 {
            s.first_hessian_perturbation
        } else {
            s.min_hessian_perturbation
                .max(s.perturb_dec_fact * self.delta_w_last)
        }
        .max(self.delta_w_floor)
    }

    /// Seconds spent factorising and solving.
    pub fn seconds(&self) -> f64 {
        self.seconds
    }

    /// Adds the counters and time of another KKT system (the restoration phase's).
    pub fn absorb(&mut self, other: &Kkt) {
        self.stats.factorizations += other.stats.factorizations;
        self.stats.inertia_corrections += other.stats.inertia_corrections;
        self.stats.solves += other.stats.solves;
        self.stats.refinement_steps += other.stats.refinement_steps;
        self.stats.quality_increases += other.stats.quality_increases;
        self.seconds += other.seconds;
    }

    /// The state of a system just analysed: no perturbation memory, δ_w floor, counts or time
    /// (the pattern's symbolic analysis is kept, for the restoration phase's next entry).
    pub fn reset(&mut self) {
        self.delta_w_last = 0.0;
        self.delta_w_floor = 0.0;
        self.delta_w = 0.0;
        self.delta_c = 0.0;
        self.stats = KktStats::default();
        self.seconds = 0.0;
        self.low_rank = None;
        self.jacobian_degenerate = false;
    }

    /// Forgets the last δ_w (after the initial least-squares solve).
    pub fn forget_perturbation(&mut self) {
        self.delta_w_last = 0.0;
    }

    /// After a solve judged [`SolveQuality::Singular`]: refactorises with δ_w raised as in
    /// Algorithm IC (and δ_c > 0 when there are constraints) until the inertia is right again.
    pub fn perturb_for_singularity(
        &mut self,
        sigma: &[f64],
        mu: f64,
        s: &Settings,
    ) -> Result<(), KktFailure> {
        let delta_c = if self.m > 0 {
            s.jacobian_regularization_value * mu.powf(s.jacobian_regularization_exponent)
        } else {
            0.0
        };
        let mut delta_w = if self.delta_w == 0.0 {
            self.first_trial_delta_w(s)
        } else {
            self.delta_w * s.perturb_inc_fact
        };
        loop {
            if delta_w > s.max_hessian_perturbation {
                return Err(KktFailure::PerturbationTooLarge);
            }
            self.stats.inertia_corrections += 1;
            let inertia = self.factor_with(sigma, delta_w, delta_c)?;
            if self.is_correct(inertia) {
                self.delta_w_last = delta_w;
                return Ok(());
            }
            delta_w *= s.perturb_inc_fact;
        }
    }

    /// Computes the Woodbury factors of the low-rank term for the current factorisation (one
    /// sparse solve per column of U) unless they are current; false if the capacitance
    /// M − UᵀK₀⁻¹U is singular.
    pub fn prepare_low_rank(&mut self, s: &Settings) -> Result<bool, KktFailure> {
        let Some((low, woodbury, factored)) = self.low_rank.take() else {
            return Ok(true);
        };
        if woodbury.is_some() && factored == self.stats.factorizations {
            self.low_rank = Some((low, woodbury, factored));
            return Ok(true);
        }
        let mut z = Vec::with_capacity(low.columns().len());
        for u in low.columns() {
            let mut column = u.clone();
            self.solve_sparse(&mut column, s)?;
            z.push(column);
        }
        let woodbury = low.woodbury(z);
        let ready = woodbury.is_some();
        self.low_rank = Some((low, woodbury, self.stats.factorizations));
        Ok(ready)
    }

    /// Solves the last factorised system, with its low-rank term if any, for `rhs` (in place).
    /// The quality is that of the sparse solve; a singular Woodbury capacitance counts as
    /// singular.
    pub fn solve(&mut self, rhs: &mut [f64], s: &Settings) -> Result<SolveQuality, KktFailure> {
        if !self.prepare_low_rank(s)? {
            return Ok(SolveQuality::Singular);
        }
        let quality = self.solve_sparse(rhs, s)?;
        if let Some((low, Some(woodbury), _)) = &self.low_rank {
            low.correct(woodbury, rhs);
        }
        Ok(quality)
    }

    /// Refines `x`, a solution of the regularised system for the right-hand side `b`, towards
    /// the solution of the matrix without its constraint regularisation δ_c: the residual is
    /// that of δ_c = 0 and the factorisation of the regularised matrix the preconditioner, so a
    /// step contracts the error δ_c causes by δ_c / (s + δ_c) for an eigenvalue s of the Schur
    /// complement J (W + Σ + δ_w I)⁻¹ Jᵀ. With a full-rank J this recovers the exact Newton
    /// step, the one a pivoting factorisation computes with δ_c = 0 (MUMPS in IPOPT,
    /// `multifrontal` here). False, with `x` untouched, when there is no δ_c to remove or a
    /// low-rank term (whose Woodbury correction is one of the regularised matrix).
    pub fn refine_unregularised(
        &mut self,
        b: &[f64],
        x: &mut [f64],
        s: &Settings,
    ) -> Result<bool, KktFailure> {
        if self.delta_c == 0.0 || self.low_rank.is_some() {
            return Ok(false);
        }
        let start = std::time::Instant::now();
        self.values[self.nw..self.nw + self.m].fill(0.0);
        let refinement = refine_from(
            self.solver.as_mut(),
            &self.pattern,
            &self.values,
            b,
            x,
            s.max_refinement_steps,
            s.residual_ratio_max,
        );
        self.values[self.nw..self.nw + self.m].fill(-self.delta_c);
        self.seconds += start.elapsed().as_secs_f64();
        self.stats.refinement_steps += refinement?.steps;
        Ok(true)
    }

    /// Refactorises with δ_c multiplied by `factor` < 1, keeping δ_w; false (and the old
    /// factorisation back) if that changes the inertia, or when there is no δ_c or a
    /// low-rank term.
    pub fn shrink_regularisation(&mut self, factor: f64) -> Result<bool, KktFailure> {
        if self.delta_c == 0.0 || self.low_rank.is_some() {
            return Ok(false);
        }
        let old = self.delta_c;
        self.values[self.nw..self.nw + self.m].fill(-old * factor);
        let inertia = self.refactor()?;
        if self.is_correct(inertia) {
            self.delta_c = old * factor;
            return Ok(true);
        }
        self.values[self.nw..self.nw + self.m].fill(-old);
        self.refactor()?;
        Ok(false)
    }

    /// Solves the last factorised sparse system for `rhs` (in place) with iterative refinement,
    /// and judges the result by its residual ratio ([`crate::linsol::residual_ratio`]).
    fn solve_sparse(&mut self, rhs: &mut [f64], s: &Settings) -> Result<SolveQuality, KktFailure> {
        // A factor with regularised pivots is one of a perturbed matrix K + E: refine until
        // the residual stops falling (at most max_refinement_steps), and unless that reaches
        // residual_ratio_max, K is taken as singular — the solution of K + E is then not one
        // of K, and the pivots were zero eigenvalues, not an artefact of the elimination order.
        let perturbed = self.solver.regularized_pivots() > 0;
        let tol = if perturbed { 0.0 } else { s.residual_ratio_max };
        self.rhs_copy.clear();
        self.rhs_copy.extend_from_slice(rhs);
        let mut ratio = self.refined_solve(rhs, tol, s)?;
        // Refinement that cannot reach residual_ratio_max: refactorise more accurately
        // and solve again (unless that changes the inertia: then the matrix needs δ_w).
        if !perturbed && ratio > s.residual_ratio_max {
            match self.refactor_more_accurately()? {
                Some(inertia) if !self.is_correct(inertia) => return Ok(SolveQuality::Singular),
                Some(_) => {
                    rhs.copy_from_slice(&self.rhs_copy);
                    ratio = self.refined_solve(rhs, tol, s)?;
                }
                None => {}
            }
        }
        let singular = if perturbed {
            s.residual_ratio_max
        } else {
            s.residual_ratio_singular
        };
        Ok(if ratio > singular || !ratio.is_finite() {
            SolveQuality::Singular
        } else {
            SolveQuality::Accurate
        })
    }

    /// One solve with iterative refinement to the residual ratio `tol`; the ratio reached.
    fn refined_solve(
        &mut self,
        rhs: &mut [f64],
        tol: f64,
        s: &Settings,
    ) -> Result<f64, KktFailure> {
        let start = std::time::Instant::now();
        let refinement = solve_refined(
            self.solver.as_mut(),
            &self.pattern,
            &self.values,
            rhs,
            s.max_refinement_steps,
            tol,
        );
        self.seconds += start.elapsed().as_secs_f64();
        let refinement = refinement?;
        self.stats.solves += 1;
        self.stats.refinement_steps += refinement.steps;
        Ok(refinement.ratio)
    }
}

/// The zero-pivot tolerance for a factorisation with Hessian perturbation `delta_w`: the
/// backend's own `base`, but below a hundredth of δ_w > 0. A pivot δ_w of a direction without
/// curvature (a linear objective along the null space of J) is then positive, as it is in exact
/// arithmetic, and δ_w can fall to min_hessian_perturbation (10⁻²⁰) as Algorithm IC lets it:
/// with an absolute tolerance of 10⁻¹³ it stalled there, the steps ∝ 1/δ_w stopped growing,
/// and an unbounded problem never reached `diverging_iterates_tol`.
fn zero_pivot_tol(base: f64, delta_w: f64) -> f64 {
    if delta_w > 0.0 {
        base.min(0.01 * delta_w)
    } else {
        base
    }
}
