//! The leg's link ratio r that minimises the optimal cost of transport J*(r), found by
//! implicit differentiation instead of a grid: each evaluation solves the step at r (from the
//! last optimum's primal-dual point, [`super::solve::solve_continued`]) and takes dJ*/dr and
//! d²J*/dr² from the parametric sensitivity of that optimum ([`ratio_slope`]), exact through
//! DOP853's derivatives. The outer iteration is Newton's method on dJ*/dr = 0, safeguarded by
//! a bracket: a ratio with dJ*/dr < 0 bounds r* from below, one with dJ*/dr > 0 from above,
//! and a Newton step that leaves the bracket (or meets negative curvature) is replaced by
//! bisection, or by a trial at the interval's end while that end is not yet bracketed. A
//! minimiser at an end of the interval, with the derivative pointing out of it, is reported as
//! a boundary optimum.
//!
//! A ratio whose optimum cannot be solved or differentiated (an active bound with a zero
//! multiplier, say: [`crate::solve::sensitivity`] refuses it) becomes a barrier: the search
//! keeps to the ratios short of it, halving the distance while the derivative points that
//! way, and a minimiser against it is reported with the reason ([`Design::limit`]). So does a
//! ratio whose optimum is higher than the current one's although dJ*/dr pointed there and
//! still points the same way: the branch of optima the search follows ended on the way, and
//! the solve found another (the symmetric leg's MCOT at V = 0.3: J* falls to 0.0225 at
//! r = 0.12 and is 0.0352 at the interval's end, 0.1133, from every start); the search goes
//! back to the current optimum and on towards the barrier by halves.
//!
//! Warm starts follow one branch of local optima through r. Where the step has several (TCOT
//! at low speeds), the branch the first solve's best start lies on need not stay the best:
//! the IPM's TCOT parallel design at V = 0.3 ended at r = 8.82 with J* = 7.7·10⁻³, where a
//! multi-start solve at the same ratio finds 1.35·10⁻³. So the search ends with a multi-start
//! solve at r* (the guesses and the branch's optimum), and one at the interval's end first
//! where it stopped against a barrier; a lower optimum there starts the search again on its
//! branch ([`MAX_BRANCH_CHANGES`] times at most).

use super::problem::{GaitError, GaitProblem};
use super::sensitivity::ratio_slope;
use super::solve::{
    GaitOptions, GaitResult, best_of, solve_continued, solve_gait, solve_gait_with,
};
use crate::gait::Leg;
use serde::Serialize;
use std::time::Instant;

/// How [`design_ratio`] searches.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignOptions {
    /// The interval of r searched; `None`: [`ratio_interval`] of the problem.
    pub interval: Option<(f64, f64)>,
    /// The first ratio evaluated (clipped into the interval). Default 2, the paper's middle.
    pub start: f64,
    /// Stop when a Newton step or the bracket is below `tolerance · r`. Default 1e-6.
    pub tolerance: f64,
    /// The most evaluations (each one solve and one sensitivity). Default 30.
    pub max_evaluations: usize,
    /// Stop short of a barrier (a ratio that cannot be evaluated) once the last evaluated
    /// ratio is within `barrier_gap · r` of it. Default 1e-2.
    pub barrier_gap: f64,
}

impl Default for DesignOptions {
    fn default() -> Self {
        Self {
            interval: None,
            start: 2.0,
            tolerance: 1e-6,
            max_evaluations: 30,
            barrier_gap: 1e-2,
        }
    }
}

/// Which end of the interval a boundary optimum lies on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Boundary {
    /// The interval's lower end, with dJ*/dr > 0 there.
    Lower,
    /// The interval's upper end, with dJ*/dr < 0 there.
    Upper,
}

/// One evaluation of the outer iteration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DesignStep {
    /// The ratio r.
    pub ratio: f64,
    /// J*(r).
    pub cost: f64,
    /// dJ*/dr.
    pub dcost_dratio: f64,
    /// d²J*/dr²; `None` where the full sensitivity was refused (a weakly active bound,
    /// dependent active gradients).
    pub d2cost_dratio2: Option<f64>,
    /// Solver iterations of the step's solve.
    pub iterations: usize,
}

/// The ratio that minimises J* and how it was found.
#[derive(Debug, Clone, Serialize)]
pub struct Design {
    /// r*.
    pub ratio: f64,
    /// J*(r*).
    pub cost: f64,
    /// dJ*/dr at r*: zero to the tolerance inside the interval, pointing out at a boundary.
    pub dcost_dratio: f64,
    /// d²J*/dr² at r* (`None` as in [`DesignStep`]).
    pub d2cost_dratio2: Option<f64>,
    /// The end of the interval r* lies on, if it does.
    pub boundary: Option<Boundary>,
    /// Why the search could not go further, when r* lies against a ratio whose optimum
    /// could not be solved or differentiated (within `barrier_gap` of it).
    pub limit: Option<String>,
    /// The interval searched.
    pub interval: (f64, f64),
    /// Inner solves: one per evaluation, and the multi-start checks for a better branch at r*.
    pub solves: usize,
    /// Wall time of the whole search, in seconds.
    pub seconds: f64,
    /// Every evaluation, in order.
    pub history: Vec<DesignStep>,
    /// The step's optimum at r*.
    #[serde(skip)]
    pub result: GaitResult,
}

/// The ratios the problem admits, shrunk by 2 % at each end: r must let the leg fold to
/// `lmin` (|ℓ2 − ℓ1| < lmin, [`GaitProblem::validate`]), and at the open interval's ends the
/// leg reaches `lmin` only fully folded, where the `cos⁻¹` of its triangle angles is singular.
pub fn ratio_interval(problem: &GaitProblem) -> (f64, f64) {
    let lmin = problem.lmin;
    let (lo, hi) = ((1.0 - lmin) / (1.0 + lmin), (1.0 + lmin) / (1.0 - lmin));
    (lo * 1.02, hi / 1.02)
}

/// The ratio r* of `problem`'s leg kind and cost that minimises J*, by safeguarded Newton on
/// dJ*/dr (module documentation). `problem`'s own ratio is ignored; the first solve takes
/// `options.starts` guesses, the later ones start from the last optimum (and fall back to the
/// guesses if that start fails); at r* a multi-start solve checks for a better branch of
/// optima (module documentation), one more solve in [`Design::solves`].
pub fn design_ratio(
    problem: &GaitProblem,
    options: &GaitOptions,
    design: &DesignOptions,
) -> Result<Design, GaitError> {
    let started = Instant::now();
    let interval = design.interval.unwrap_or_else(|| ratio_interval(problem));
    validate(interval, design)?;
    let mut search = Search {
        problem,
        options,
        history: Vec::new(),
        failures: 0,
        branch_checks: 0,
        current: None,
        before: None,
        pending: None,
    };
    let mut r = design.start.clamp(interval.0, interval.1);
    let mut branch_changes = 0;
    let (boundary, limit) = loop {
        let end = newton(&mut search, interval, design, r)?;
        let at = search.current_step().expect("one evaluation at least");
        // Stopped against a barrier: the interval's end beyond it, then r* itself.
        let far_end = if at.dcost_dratio < 0.0 {
            interval.1
        } else {
            interval.0
        };
        let beyond = end.1.is_some().then_some(far_end);
        if branch_changes == MAX_BRANCH_CHANGES {
            break end;
        }
        let mut moved = None;
        for candidate in beyond.into_iter().chain([at.ratio]) {
            if search.moved_to_a_better_branch(candidate)? {
                moved = Some(candidate);
                break;
            }
        }
        let Some(candidate) = moved else {
            break end;
        };
        r = candidate;
        branch_changes += 1;
    };
    let (last, result) = search.current.take().expect("one evaluation at least");
    Ok(Design {
        ratio: last.ratio,
        cost: last.cost,
        dcost_dratio: last.dcost_dratio,
        d2cost_dratio2: last.d2cost_dratio2,
        boundary,
        limit,
        interval,
        solves: search.history.len() + search.branch_checks,
        seconds: started.elapsed().as_secs_f64(),
        history: search.history,
        result,
    })
}

/// How many times the search may move to a better branch of optima at its r*.
const MAX_BRANCH_CHANGES: usize = 2;

/// How much lower, relative, a multi-start optimum at r* must be to count as another branch
/// (the same optimum from another start agrees to the solver's tolerance).
const BRANCH_MARGIN: f64 = 1e-6;

/// The safeguarded Newton iteration on dJ*/dr = 0 from `r`, on the branch of optima the
/// search's warm starts follow: where it ends (an end of the interval, or against a barrier
/// with the reason), the evaluation it stands on ([`Search::current`]) r*.
fn newton(
    search: &mut Search<'_>,
    interval: (f64, f64),
    design: &DesignOptions,
    mut r: f64,
) -> Result<(Option<Boundary>, Option<String>), GaitError> {
    let (mut below, mut above) = (Side::end(interval.0), Side::end(interval.1));
    let mut barrier_error = None;
    loop {
        stop_if_interrupted()?;
        if search.failures > design.max_evaluations {
            return Err(GaitError::Invalid(format!(
                "the design of the ratio did not converge in {} evaluations",
                design.max_evaluations
            )));
        }
        let from = search.current_step();
        let step = match (search.evaluate(r), from) {
            (Ok(step), Some(good)) if rose(&good, &step) => {
                search.step_back();
                let risen = format!(
                    "J* = {:.6e} warm from r = {} (J* = {:.6e}, dJ*/dr pointing there)",
                    step.cost, good.ratio, good.cost
                );
                search
                    .evaluate_again(r, &good, risen)
                    .map_err(|why| (good, why))
            }
            (Err(e), Some(good)) => Err((good, e.to_string())),
            (Err(e), None) => return Err(e),
            (Ok(step), _) => Ok(step),
        };
        let step = match step {
            Ok(step) => step,
            Err((good, reason)) => {
                let barrier = Side {
                    at: r,
                    kind: SideKind::Barrier,
                };
                if r > good.ratio {
                    above = barrier;
                } else {
                    below = barrier;
                }
                barrier_error = Some(format!("at r = {r}: {reason}"));
                if (r - good.ratio).abs() <= design.barrier_gap * good.ratio {
                    return Ok((None, barrier_error));
                }
                r = 0.5 * (r + good.ratio);
                continue;
            }
        };
        if step.dcost_dratio > 0.0 {
            above = Side::bracket(r);
        } else {
            below = Side::bracket(r);
        }
        if r == interval.0 && step.dcost_dratio > 0.0 {
            return Ok((Some(Boundary::Lower), None));
        }
        if r == interval.1 && step.dcost_dratio < 0.0 {
            return Ok((Some(Boundary::Upper), None));
        }
        let towards = if step.dcost_dratio > 0.0 {
            below
        } else {
            above
        };
        if towards.kind == SideKind::Barrier && (towards.at - r).abs() <= design.barrier_gap * r {
            return Ok((None, barrier_error));
        }
        let next = next_ratio(&step, search.before_step().as_ref(), below, above);
        let converged =
            (next - r).abs() <= design.tolerance * r || above.at - below.at <= design.tolerance * r;
        if converged {
            return Ok((None, None));
        }
        if search.history.len() >= design.max_evaluations {
            return Err(GaitError::Invalid(format!(
                "the design of the ratio did not converge in {} evaluations (last r = {r}, \
                 dJ*/dr = {:e}, bracket [{}, {}])",
                design.max_evaluations, step.dcost_dratio, below.at, above.at
            )));
        }
        r = next;
    }
}

/// Whether `step`, taken from `from` the way dJ*/dr pointed, ended higher with dJ*/dr still
/// pointing the same way (by [`BRANCH_MARGIN`] relative): not the smooth J* of one branch past
/// its minimiser, whose derivative would have turned.
fn rose(from: &DesignStep, step: &DesignStep) -> bool {
    let downhill = (step.ratio - from.ratio) * from.dcost_dratio < 0.0;
    let same_way = step.dcost_dratio * from.dcost_dratio > 0.0;
    downhill && same_way && step.cost > from.cost * (1.0 + BRANCH_MARGIN)
}

/// An error once Ctrl-C has asked the search to stop.
fn stop_if_interrupted() -> Result<(), GaitError> {
    if crate::solve::interrupt::stop_requested() {
        return Err(GaitError::Invalid(
            "the design was interrupted before it converged".into(),
        ));
    }
    Ok(())
}

fn validate(interval: (f64, f64), design: &DesignOptions) -> Result<(), GaitError> {
    let (lo, hi) = interval;
    if !(lo.is_finite() && hi.is_finite() && 0.0 < lo && lo < hi) {
        return Err(GaitError::Invalid(format!(
            "the ratio interval must satisfy 0 < r_min < r_max, got [{lo}, {hi}]"
        )));
    }
    if !(design.tolerance.is_finite() && design.tolerance > 0.0) {
        return Err(GaitError::Invalid(format!(
            "the design tolerance must be positive, got {}",
            design.tolerance
        )));
    }
    if design.max_evaluations == 0 || !design.start.is_finite() {
        return Err(GaitError::Invalid(
            "the design needs a finite start ratio and at least one evaluation".into(),
        ));
    }
    Ok(())
}

/// One side of the bracket of r*.
#[derive(Debug, Clone, Copy)]
struct Side {
    at: f64,
    kind: SideKind,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum SideKind {
    /// An end of the interval, not yet evaluated.
    End,
    /// An evaluated ratio whose derivative points towards r*.
    Bracket,
    /// A ratio whose optimum could not be solved or differentiated.
    Barrier,
}

impl Side {
    fn end(at: f64) -> Self {
        Self {
            at,
            kind: SideKind::End,
        }
    }
    fn bracket(at: f64) -> Self {
        Self {
            at,
            kind: SideKind::Bracket,
        }
    }
}

/// The next ratio: the Newton step r − J′/J″ if the curvature is positive and it stays
/// strictly inside the bracket; else, on the side the derivative points to, the interval's
/// end while it is not evaluated, halfway to a barrier, or the bracket's midpoint. Without a
/// curvature ([`DesignStep::d2cost_dratio2`]) J″ is the secant of J′ through the previous
/// evaluation.
/// A Newton step of positive curvature that overshoots towards an unevaluated end moves r by
/// at most the factor [`MAX_FACTOR`]: the quadratic model is trusted that far, not to the end.
fn next_ratio(step: &DesignStep, previous: Option<&DesignStep>, below: Side, above: Side) -> f64 {
    let (r, g) = (step.ratio, step.dcost_dratio);
    let secant = |p: &DesignStep| (g - p.dcost_dratio) / (r - p.ratio);
    let h = step
        .d2cost_dratio2
        .or_else(|| previous.map(secant))
        .unwrap_or(f64::NAN);
    let newton = r - g / h;
    if h > 0.0 && below.at < newton && newton < above.at {
        return newton;
    }
    let towards = if g > 0.0 { below } else { above };
    match towards.kind {
        SideKind::End if h > 0.0 => {
            let limited = if g > 0.0 {
                r / MAX_FACTOR
            } else {
                r * MAX_FACTOR
            };
            if g > 0.0 {
                limited.max(towards.at)
            } else {
                limited.min(towards.at)
            }
        }
        SideKind::End => towards.at,
        SideKind::Barrier => 0.5 * (r + towards.at),
        SideKind::Bracket => 0.5 * (below.at + above.at),
    }
}

/// How far an overshooting Newton step may move r (a factor).
const MAX_FACTOR: f64 = 4.0;

/// The evaluations of one search.
struct Search<'a> {
    problem: &'a GaitProblem,
    options: &'a GaitOptions,
    history: Vec<DesignStep>,
    /// Evaluations that failed.
    failures: usize,
    /// Multi-start solves at an r* ([`Search::moved_to_a_better_branch`]).
    branch_checks: usize,
    /// The evaluation the search stands on, with its optimum (the warm start of the next
    /// solve): the last one, unless it rose ([`rose`]) and the search stepped back.
    current: Option<(DesignStep, GaitResult)>,
    /// The one it stood on before, for the secant of dJ*/dr.
    before: Option<(DesignStep, GaitResult)>,
    /// An optimum of the next ratio evaluated, already solved: the better branch's at r*,
    /// taken as it is (a warm start from it re-solved by the IPM can leave it again).
    pending: Option<GaitResult>,
}

impl Search<'_> {
    /// Solves the step at `ratio` and differentiates its optimum. Where the full sensitivity
    /// is refused (a weakly active bound, dependent active gradients: J* need not have a
    /// second derivative there) the curvature is `None` ([`ratio_slope`]).
    fn evaluate(&mut self, ratio: f64) -> Result<DesignStep, GaitError> {
        let outcome = self.solve_and_differentiate(ratio);
        match outcome {
            Ok((result, step)) => {
                self.history.push(step);
                self.before = self.current.replace((step, result));
                Ok(step)
            }
            Err(e) => {
                self.failures += 1;
                Err(e)
            }
        }
    }

    /// The evaluation the search stands on.
    fn current_step(&self) -> Option<DesignStep> {
        self.current.as_ref().map(|(step, _)| *step)
    }

    /// The evaluation it stood on before.
    fn before_step(&self) -> Option<DesignStep> {
        self.before.as_ref().map(|(step, _)| *step)
    }

    /// Back to the evaluation before the last, whose optimum the next solve starts from.
    fn step_back(&mut self) {
        self.current = self.before.take();
    }

    /// Where the evaluation at `ratio` from `good`'s optimum rose from it ([`rose`], `first`
    /// saying how): evaluates `ratio` again from the guesses and `good`'s optimum
    /// (a warm start can leave its branch where a cold one finds it again). The new
    /// evaluation if it succeeded and did not rise; else why not, the search standing on
    /// `good`.
    fn evaluate_again(
        &mut self,
        ratio: f64,
        good: &DesignStep,
        first: String,
    ) -> Result<DesignStep, String> {
        let why = |again: String| format!("{first}; from the guesses: {again}");
        let result = self
            .solve_from_the_guesses(ratio)
            .map_err(|e| why(e.to_string()))?;
        if !result.status.is_success() {
            return Err(why(format!("the solve ended {:?}", result.status)));
        }
        self.pending = Some(result);
        let again = self.evaluate(ratio).map_err(|e| why(e.to_string()))?;
        if rose(good, &again) {
            self.step_back();
            return Err(why(format!(
                "J* = {:.6e}, higher too (the branch of optima ends between them)",
                again.cost
            )));
        }
        Ok(again)
    }

    fn solve_and_differentiate(
        &mut self,
        ratio: f64,
    ) -> Result<(GaitResult, DesignStep), GaitError> {
        let problem = self.at_ratio(ratio)?;
        let result = self.solve(&problem)?;
        let (dcost_dratio, d2cost_dratio2) = ratio_slope(&problem, self.options, &result)?;
        let step = DesignStep {
            ratio,
            cost: result.cost,
            dcost_dratio,
            d2cost_dratio2,
            iterations: result.iterations,
        };
        Ok((result, step))
    }

    /// The problem with the leg's ratio set to `ratio` (its cos⁻¹ smoothing kept).
    fn at_ratio(&self, ratio: f64) -> Result<GaitProblem, GaitError> {
        let mut problem = self.problem.clone();
        let eps_acos = self.problem.biped.leg.eps_acos();
        problem.biped.leg = Leg::new(problem.leg_kind(), ratio)?.with_eps_acos(eps_acos)?;
        Ok(problem)
    }

    /// Solves the step at `ratio` (the current evaluation's, or the interval's end beyond a
    /// barrier) from the guesses and from the current optimum, and keeps the best if it is
    /// lower than that optimum by more than
    /// [`BRANCH_MARGIN`] relative: true if it is; the next evaluation (at `ratio`) then takes
    /// it as it is ([`Search::pending`]) and the later warm starts follow its branch.
    fn moved_to_a_better_branch(&mut self, ratio: f64) -> Result<bool, GaitError> {
        let best = self.solve_from_the_guesses(ratio)?;
        self.branch_checks += 1;
        stop_if_interrupted()?;
        let (_, current) = self.current.as_ref().expect("one solve at least");
        let better = best.status.is_success() && best.cost < current.cost * (1.0 - BRANCH_MARGIN);
        if better {
            self.pending = Some(best);
        }
        Ok(better)
    }

    /// The step at `ratio` solved from the guesses and from the current optimum (the best).
    fn solve_from_the_guesses(&self, ratio: f64) -> Result<GaitResult, GaitError> {
        let problem = self.at_ratio(ratio)?;
        let (_, current) = self.current.as_ref().expect("one solve at least");
        let warm = std::slice::from_ref(&current.trajectory);
        solve_gait_with(&problem, self.options, warm, &mut std::io::sink())
    }

    /// The step's optimum: the pending one if there is one, else continued from the current
    /// one's primal-dual point, or from the guesses on the first evaluation and whenever the
    /// continuation fails. (From the trajectory alone the IPM's barrier began anew and left
    /// the branch: the serial leg's TCOT at V = 0.4 went from 9.02·10⁻⁴ at r = 8.72 to
    /// 4.31·10⁻³ at r = 8.77, and the designs took 2003 IPM iterations over the study
    /// instead of 751.)
    fn solve(&mut self, problem: &GaitProblem) -> Result<GaitResult, GaitError> {
        if let Some(result) = self.pending.take() {
            return Ok(result);
        }
        let sink = &mut std::io::sink();
        if let Some((_, last)) = &self.current {
            let warm = GaitOptions {
                starts: 0,
                ..self.options.clone()
            };
            let start = solve_continued(problem, &warm, last, sink)?;
            let result = best_of(problem, &warm, vec![start])?;
            if result.status.is_success() {
                return Ok(result);
            }
        }
        let result = solve_gait(problem, self.options, sink)?;
        if !result.status.is_success() {
            return Err(GaitError::Invalid(format!(
                "the step at r = {} ended {:?}",
                problem.biped.leg.ratio(),
                result.status
            )));
        }
        Ok(result)
    }
}
