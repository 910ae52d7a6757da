//! Solving a gait: multi-start over the guesses of [`super::start`], keeping the best optimum,
//! and the summary a user (or `stride solve --json`) reads.

use super::problem::{GaitError, GaitProblem, Transcription};
use super::profile::GaitProfile;
use super::start::guess;
use super::trajectory::NodeTrajectory;
use crate::algorithms::solve_controlled;
use crate::nlp::Nlp;
use crate::ocp::OcpNlp;
use crate::solve::{MuStrategy, Settings, SolveControl, SolveReport, Status, WarmStart};
use serde::Serialize;
use std::io::Write;

/// How to solve a gait problem.
#[derive(Debug, Clone)]
pub struct GaitOptions {
    /// Transcription (default multiple shooting).
    pub transcription: Transcription,
    /// Number of initial guesses (default 4).
    pub starts: usize,
    /// Interior-point settings (default [`gait_settings`]).
    pub settings: Settings,
    /// Relative difference under which two starts count as agreeing on the optimum (1e-6).
    pub agreement: f64,
}

impl Default for GaitOptions {
    fn default() -> Self {
        Self {
            transcription: Transcription::Multiple,
            starts: 4,
            settings: gait_settings(),
            agreement: 1e-6,
        }
    }
}

/// The interior-point settings gait solves start from: IPOPT's defaults except two.
///
/// * The adaptive barrier update (`mu_strategy = adaptive`). On the paper's low-speed MCOT
///   cases the monotone update stalls for hundreds of iterations at one μ; with 4 starts at
///   N = 40, V = 0.3 the adaptive update needs 4.8 s instead of 17.6 s (serial), 4.5 s instead
///   of 39.6 s (parallel), 6.8 s instead of 58.0 s (symmetric), reaching the same optima, and
///   about the same time at the headline speed.
/// * `backtrack_perturbation_trigger = 4` (stride's own heuristic): a floor on δ_w rises
///   after steps cut by four or more halvings. In low-speed MCOT the Newton step swings the
///   mid-stance forces node to node, a direction of little curvature (ℓ̇ ≈ 0 there), and the
///   filter cut such steps to α ≈ 1e-3 for hundreds of iterations. Over `stride paper`'s 690
///   solves the longest start falls from 774 iterations to 275 and the total from 21190 to
///   20736; every optimum stays the same (to 3.4e-9 relative).
///
/// Both were measured with the earlier multiple shooting whose interval costs were variables
/// tied to the integration by equality rows. Without those rows the stalls they addressed are
/// mostly gone (the whole study takes 16608 iterations instead of 20736), and measured again
/// over the study: without the δ_w floor the MCOT solves take 8923 iterations instead of 8726
/// and the longest start 212 instead of 125; the monotone update takes 9239 and stops with a
/// larger final μ, so 80 of the 128 optima come out 1e-6 to 1e-3 relative higher.
pub fn gait_settings() -> Settings {
    Settings {
        mu_strategy: MuStrategy::Adaptive,
        backtrack_perturbation_trigger: 4,
        ..Settings::default()
    }
}

/// Variable names next to their values.
#[derive(Debug, Clone, Serialize)]
pub struct NamedVector {
    /// Variable names, in layout order.
    pub names: Vec<String>,
    /// Values.
    pub values: Vec<f64>,
}

/// The outcome of a gait solve: the best start's solution and how the starts went.
#[derive(Debug, Clone, Serialize)]
pub struct GaitResult {
    /// Leg geometry name.
    pub leg: String,
    /// Leg ratio r.
    pub ratio: f64,
    /// Speed V.
    pub speed: f64,
    /// Step length D.
    pub step: f64,
    /// `mcot`, `mcot-leg` or `tcot`.
    pub cost_kind: String,
    /// Number of intervals N.
    pub nodes: usize,
    /// L_min.
    pub lmin: f64,
    /// `single` or `multiple`.
    pub transcription: Transcription,
    /// The optimal cost of transport.
    pub cost: f64,
    /// Solver status of the best start.
    pub status: Status,
    /// Iterations of the best start.
    pub iterations: usize,
    /// Wall time of all starts, seconds.
    pub solve_seconds: f64,
    /// Peak |Γ_k| of each motor over the step (sampled 8 times per interval).
    pub peak_torque: [f64; 2],
    /// Largest constraint violation of the best point (unscaled).
    pub max_violation: f64,
    /// Starts tried.
    pub starts: usize,
    /// Starts that converged to the best cost (within `agreement`).
    pub starts_agreed: usize,
    /// The start the best solution came from: `guess k` or `warm k` (continuation).
    pub best_start: String,
    /// The decision vector of the best start.
    pub x: NamedVector,
    /// Node states and forces of the best start.
    #[serde(skip)]
    pub trajectory: NodeTrajectory<f64>,
    /// The solver report of the best start.
    #[serde(skip)]
    pub report: SolveReport,
    /// The best start's primal-dual solution, to warm-start a re-solve from.
    #[serde(skip)]
    pub point: WarmStart,
}

fn successful(status: Status) -> bool {
    matches!(status, Status::Optimal | Status::Acceptable)
}

/// Solves `problem` from `options.starts` guesses (the log of each start goes to `out`) and
/// returns the best successful solution, or the best failed one if none succeeded.
pub fn solve_gait(
    problem: &GaitProblem,
    options: &GaitOptions,
    out: &mut dyn Write,
) -> Result<GaitResult, GaitError> {
    solve_gait_with(problem, options, &[], out)
}

/// [`solve_gait`] with further starts after the guesses: warm starts from neighbouring
/// solutions (continuation), kept on the same terms as the guesses.
pub fn solve_gait_with(
    problem: &GaitProblem,
    options: &GaitOptions,
    warm: &[NodeTrajectory<f64>],
    out: &mut dyn Write,
) -> Result<GaitResult, GaitError> {
    problem.validate()?;
    let mut starts = Vec::new();
    for k in 0..options.starts {
        starts.push(solve_guess(problem, options, k, out)?);
    }
    for nodes in warm {
        starts.push(solve_start(problem, options, nodes, out)?);
    }
    best_of(problem, options, starts)
}

/// One start of a multi-start solve: where the solver ended, its report and its wall time.
#[derive(Debug, Clone)]
pub struct StartOutcome {
    run: Run,
    report: SolveReport,
    seconds: f64,
}

/// Solves `problem` from guess `k` of [`super::start`].
pub fn solve_guess(
    problem: &GaitProblem,
    options: &GaitOptions,
    k: usize,
    out: &mut dyn Write,
) -> Result<StartOutcome, GaitError> {
    solve_start(problem, options, &guess(problem, k), out)
}

/// Solves `problem` from the node trajectory `nodes`.
pub fn solve_start(
    problem: &GaitProblem,
    options: &GaitOptions,
    nodes: &NodeTrajectory<f64>,
    out: &mut dyn Write,
) -> Result<StartOutcome, GaitError> {
    timed(|| solve_from(problem, options, nodes, None, out))
}

/// The barrier parameter, and the distance from the bounds, a continuation start begins at
/// ([`solve_continued`]): IPOPT's warm-start practice (`warm_start_init_point` with `mu_init`
/// and the pushes near 10⁻⁶), so the barrier does not first drive the iterate off the
/// neighbour's branch of optima.
const CONTINUATION_MU: f64 = 1e-6;

/// Solves `problem` from the primal-dual optimum of a neighbouring problem (`from`: the same
/// transcription and N, another leg ratio, say), the continuation start of a search along a
/// parameter. A start from the trajectory alone begins the barrier anew (μ₀ = `mu_init`,
/// the bounds pushed 10⁻² away) and can leave the branch the neighbour lies on.
pub fn solve_continued(
    problem: &GaitProblem,
    options: &GaitOptions,
    from: &GaitResult,
    out: &mut dyn Write,
) -> Result<StartOutcome, GaitError> {
    let options = GaitOptions {
        settings: warm_start_pushed(&options.settings, CONTINUATION_MU),
        ..options.clone()
    };
    let point = WarmStart {
        mu: Some(CONTINUATION_MU),
        ..from.point.clone()
    };
    timed(|| solve_from(problem, &options, &from.trajectory, Some(&point), out))
}

/// `settings` with every warm-start push and fraction (`warm_start_bound_push`, `_frac`, the
/// slacks' and the multipliers') set to `push`: how far a primal-dual start is moved inside
/// its bounds.
pub(crate) fn warm_start_pushed(settings: &Settings, push: f64) -> Settings {
    Settings {
        warm_start_bound_push: push,
        warm_start_bound_frac: push,
        warm_start_slack_bound_push: push,
        warm_start_slack_bound_frac: push,
        warm_start_mult_bound_push: push,
        ..settings.clone()
    }
}

/// One start's outcome from `solve`, with its wall time.
fn timed(
    solve: impl FnOnce() -> Result<(Run, SolveReport), GaitError>,
) -> Result<StartOutcome, GaitError> {
    let started = std::time::Instant::now();
    let (run, report) = solve()?;
    Ok(StartOutcome {
        run,
        report,
        seconds: started.elapsed().as_secs_f64(),
    })
}

/// The result of a multi-start solve from its starts: the first `options.starts` from the
/// guesses, the rest warm starts. Keeps the best successful start (the best failed one if
/// none succeeded) and counts the successful starts within `options.agreement` of it;
/// `solve_seconds` is the starts' time summed.
pub fn best_of(
    problem: &GaitProblem,
    options: &GaitOptions,
    starts: Vec<StartOutcome>,
) -> Result<GaitResult, GaitError> {
    let index = best_start(&starts)
        .ok_or_else(|| GaitError::Invalid("starts must be at least 1".into()))?;
    let best_cost = starts[index].run.cost;
    let agreed = starts
        .iter()
        .filter(|s| successful(s.report.status))
        .filter(|s| (s.run.cost - best_cost).abs() <= options.agreement * best_cost.abs())
        .count();
    let best_start = if index < options.starts {
        format!("guess {index}")
    } else {
        format!("warm {}", index - options.starts)
    };
    let seconds = starts.iter().map(|s| s.seconds).sum();
    let count = starts.len();
    let best = starts
        .into_iter()
        .nth(index)
        .ok_or_else(|| GaitError::Invalid("no best start".into()))?;
    let mut result = summarise(problem, options, best.run, best.report, agreed, seconds)?;
    result.starts = count;
    result.best_start = best_start;
    Ok(result)
}

/// One start's best point: cost, decision vector, node trajectory.
#[derive(Debug, Clone)]
struct Run {
    cost: f64,
    x: Vec<f64>,
    names: Vec<String>,
    nodes: NodeTrajectory<f64>,
    point: WarmStart,
}

/// Index of the best start: successful before failed, then the lowest cost, the first of
/// equals (`None` without starts).
fn best_start(starts: &[StartOutcome]) -> Option<usize> {
    let key = |s: &StartOutcome| (!successful(s.report.status), s.run.cost);
    let mut best = 0;
    for (i, s) in starts.iter().enumerate().skip(1) {
        if key(s).partial_cmp(&key(&starts[best])) == Some(std::cmp::Ordering::Less) {
            best = i;
        }
    }
    (!starts.is_empty()).then_some(best)
}

/// Solves the transcription of `options` from `nodes` (and the primal-dual point `warm`, if
/// any) and maps the solution back to node form.
fn solve_from(
    problem: &GaitProblem,
    options: &GaitOptions,
    nodes: &NodeTrajectory<f64>,
    warm: Option<&WarmStart>,
    out: &mut dyn Write,
) -> Result<(Run, SolveReport), GaitError> {
    let nlp = gait_nlp(problem, options.transcription, nodes)?;
    let control = SolveControl {
        out: Some(out),
        warm_start: warm,
        ..SolveControl::default()
    };
    let (sol, report) = solve_controlled(&nlp, &options.settings, control)?;
    let nodes = NodeTrajectory::from_model(nlp.model(), &sol.x).map_err(|source| {
        GaitError::Evaluation {
            what: "the solution's trajectory",
            source,
        }
    })?;
    let point = WarmStart::from_solution(&sol);
    let run = Run {
        cost: sol.objective,
        nodes,
        x: sol.x,
        names: nlp.info().variable_names.clone(),
        point,
    };
    Ok((run, report))
}

/// The NLP of `problem` in `transcription`, starting at the node trajectory `nodes`.
pub fn gait_nlp(
    problem: &GaitProblem,
    transcription: Transcription,
    nodes: &NodeTrajectory<f64>,
) -> Result<OcpNlp, GaitError> {
    let model = problem.model(transcription)?;
    let start = nodes.pack(&model)?;
    Ok(OcpNlp::new(model.with_start(start)?)?)
}

/// Peak |Γ| of each motor, sampling every interval 8 times.
pub fn peak_torques(problem: &GaitProblem, t: &NodeTrajectory<f64>) -> Result<[f64; 2], GaitError> {
    Ok(GaitProfile::sample(problem, t, 8)?.peak_torques())
}

fn summarise(
    problem: &GaitProblem,
    options: &GaitOptions,
    run: Run,
    report: SolveReport,
    agreed: usize,
    seconds: f64,
) -> Result<GaitResult, GaitError> {
    let peak_torque = peak_torques(problem, &run.nodes)?;
    Ok(GaitResult {
        leg: problem.leg_kind().name().into(),
        ratio: problem.biped.leg.ratio(),
        speed: problem.speed,
        step: problem.step,
        cost_kind: problem.biped.cost.name().into(),
        nodes: problem.nodes,
        lmin: problem.lmin,
        transcription: options.transcription,
        cost: run.cost,
        status: report.status,
        iterations: report.iterations,
        solve_seconds: seconds,
        peak_torque,
        max_violation: report.errors.constraint_violation,
        starts: options.starts,
        starts_agreed: agreed,
        best_start: String::new(),
        x: NamedVector {
            names: run.names,
            values: run.x,
        },
        trajectory: run.nodes,
        report,
        point: run.point,
    })
}

impl From<crate::solve::SolveError> for GaitError {
    fn from(e: crate::solve::SolveError) -> Self {
        GaitError::Solve(Box::new(e))
    }
}
