//! The derivatives of a gait's optimal cost of transport J* in the step's speed V, its length
//! D and the leg's link ratio r, by the parametric sensitivity of the optimum
//! ([`crate::solve::sensitivity`]): the step is solved again as [`StepParameters`] (T = D/V,
//! D and r fixed parameters, warm-started at the solved trajectory, a few iterations) and
//! ∂L/∂p read at its optimum, exact through DOP853's derivatives. With J̃(T, D, r) the optimum
//! at the transcription's constant factor 1/D,
//!
//! dJ*/dV = ∂J̃/∂T · (−D/V²),   dJ*/dD = ∂J̃/∂D − J*/D + ∂J̃/∂T · (1/V),   dJ*/dr = ∂J̃/∂r
//!
//! (V held: T = D/V moves with D; −J*/D from the factor 1/D of J = (1/D)∫…). The same
//! factorisation gives d²J*/dr², which the design of the leg ([`crate::gait::design`]) uses.

use super::problem::{GaitError, GaitProblem};
use super::solve::{GaitOptions, GaitResult, warm_start_pushed};
use crate::algorithms::solve_controlled;
use crate::gait::parametric::{DURATION, RATIO, STEP, StepParameters};
use crate::nlp::Nlp;
use crate::ocp::{OcpModel, OcpNlp};
use crate::solve::sensitivity::{Parameter, SensitivityError, objective_derivatives, sensitivity};
use crate::solve::{Settings, Solution, SolveControl, WarmStart};
use serde::Serialize;

/// A parameter of the step a sensitivity can be asked for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepParameter {
    /// The speed V.
    Speed,
    /// The step length D.
    Step,
    /// The leg's link ratio r = ℓ2/ℓ1.
    Ratio,
}

impl StepParameter {
    /// The name on the command line and in results: `speed`, `step`, `ratio`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Speed => "speed",
            Self::Step => "step",
            Self::Ratio => "ratio",
        }
    }

    /// The parameters of a comma-separated list (`ratio,speed,step`), in order, each once.
    pub fn parse_list(list: &str) -> Result<Vec<Self>, String> {
        let mut parameters = Vec::new();
        for name in list.split(',').map(str::trim) {
            let parameter: Self = name.parse()?;
            if !parameters.contains(&parameter) {
                parameters.push(parameter);
            }
        }
        Ok(parameters)
    }
}

impl std::str::FromStr for StepParameter {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "speed" => Ok(Self::Speed),
            "step" => Ok(Self::Step),
            "ratio" => Ok(Self::Ratio),
            other => Err(format!(
                "unknown sensitivity parameter '{other}' (expected ratio, speed or step)"
            )),
        }
    }
}

/// dJ*/dV, dJ*/dD and dJ*/dr of a gait's optimum.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CostSensitivity {
    /// dJ*/dV at fixed D and r.
    pub speed: f64,
    /// dJ*/dD at fixed V and r.
    pub step: f64,
    /// dJ*/dr at fixed V and D, if asked for.
    pub ratio: Option<f64>,
    /// d²J*/dr², with [`CostSensitivity::ratio`].
    #[serde(skip)]
    pub ratio_curvature: Option<f64>,
    /// J* of the parametric re-solve (the solved optimum's, up to the solver's tolerance).
    #[serde(skip)]
    pub cost: f64,
}

impl CostSensitivity {
    /// The derivative in `parameter` (`None` for the ratio if it was not asked for).
    pub fn of(&self, parameter: StepParameter) -> Option<f64> {
        match parameter {
            StepParameter::Speed => Some(self.speed),
            StepParameter::Step => Some(self.step),
            StepParameter::Ratio => self.ratio,
        }
    }

    /// The derivatives in `parameters` as a JSON object keyed by their names.
    #[cfg(feature = "app")]
    pub fn to_json(&self, parameters: &[StepParameter]) -> serde_json::Value {
        let entries = parameters
            .iter()
            .map(|&p| (p.name().to_string(), serde_json::Value::from(self.of(p))));
        serde_json::Value::Object(entries.collect())
    }
}

/// The sensitivity of the optimum `result` of `problem` (solved with `options`) to V and D,
/// and to r if `parameters` names it (r as a parameter makes the re-solve and the
/// sensitivity dearer, `StepParameters`).
pub fn cost_sensitivity(
    problem: &GaitProblem,
    options: &GaitOptions,
    result: &GaitResult,
    parameters: &[StepParameter],
) -> Result<CostSensitivity, GaitError> {
    let with_ratio = parameters.contains(&StepParameter::Ratio);
    let (nlp, solution, p) = parametric_optimum(problem, options, result, with_ratio)?;
    let mut asked = vec![p(DURATION), p(STEP)];
    asked.extend(with_ratio.then(|| p(RATIO)));
    let s = sensitivity(&nlp, &solution, &asked).map_err(solve_error)?;
    let (v, d, cost) = (problem.speed, problem.step, solution.objective);
    let (by_duration, by_step) = (s.objective[0], s.objective[1] - cost / d);
    Ok(CostSensitivity {
        speed: by_duration * (-d / (v * v)),
        step: by_step + by_duration / v,
        ratio: with_ratio.then(|| s.objective[RATIO]),
        ratio_curvature: with_ratio.then(|| s.objective_hessian[RATIO][RATIO]),
        cost,
    })
}

/// dJ*/dr at the optimum `result` and d²J*/dr² where it exists. Where [`cost_sensitivity`]
/// refuses the optimum for a weakly active bound or a KKT matrix of the wrong inertia
/// (dependent active gradients, a singular reduced Hessian), J* keeps its first derivative,
/// not necessarily its second: r enters the cost only, not the constraints, so
/// dJ*/dr = ∂L/∂r = ∂f/∂r whatever the multipliers ([`objective_derivatives`]), and the
/// curvature is `None`.
pub fn ratio_slope(
    problem: &GaitProblem,
    options: &GaitOptions,
    result: &GaitResult,
) -> Result<(f64, Option<f64>), GaitError> {
    match cost_sensitivity(problem, options, result, &[StepParameter::Ratio]) {
        Ok(s) => Ok((s.ratio.unwrap_or(f64::NAN), s.ratio_curvature)),
        Err(e) if first_order_suffices(&e) => {
            let (nlp, solution, p) = parametric_optimum(problem, options, result, true)?;
            let by_ratio = objective_derivatives(&nlp, &solution, &[p(RATIO)]);
            Ok((by_ratio.map_err(solve_error)?[0], None))
        }
        Err(e) => Err(e),
    }
}

/// Whether `error` is [`cost_sensitivity`]'s refusal of an optimum for an assumption that
/// dJ*/dr alone does not need ([`ratio_slope`]).
fn first_order_suffices(error: &GaitError) -> bool {
    matches!(error, GaitError::Solve(e) if matches!(
        e.downcast_ref(),
        Some(SensitivityError::WeaklyActive { .. } | SensitivityError::Inertia { .. })
    ))
}

fn solve_error(e: SensitivityError) -> GaitError {
    GaitError::Solve(Box::new(e))
}

/// How closely, relative, the parametric re-solve's J* must agree with the solved optimum's
/// to be taken for the same optimum. Both stop at the solver's tolerance on the scaled KKT
/// error, which leaves TCOT's small, flat optima at low speeds up to 2·10⁻⁴ apart (parallel
/// leg at V = 0.3, r = 7: 1.55424e-3 against 1.55451e-3); another local optimum is much
/// further away (the symmetric leg's MCOT at V = 0.3, r = 0.124: 0.02266 re-solved to
/// 0.03604; the parallel leg's TCOT at V = 0.3, r = 8.82: 1.349e-3 to 7.67e-3).
const RESOLVE_AGREEMENT: f64 = 1e-3;

/// The parametric NLP solved from the optimum `result` (packed into its start, J* = `cost`),
/// trying in turn: a warm start from the optimum's primal-dual point (the parameters' bound
/// multipliers zero, μ₀ = 10⁻⁹, nothing pushed further than 10⁻⁹), which keeps the optimum
/// where the parametric problem's rows are the solved one's; the primal point with the
/// barrier started near its end (μ₀ = 10⁻⁵, pushed 10⁻⁸); and the primal point as the
/// optimum was solved. From the primal point alone the re-solve has reached other optima (the
/// symmetric leg's MCOT at V = 0.3, r = 0.124: 0.02266 → 0.03604; the parallel leg's TCOT at
/// V = 0.3, r = 8.82: 1.349·10⁻³ → 7.67·10⁻³). Reaching another optimum is an error: its
/// sensitivity would not be this one's.
fn resolve_at_the_optimum(
    nlp: &OcpNlp,
    settings: &Settings,
    result: &GaitResult,
    start: &[f64],
) -> Result<Solution, GaitError> {
    let cost = result.cost;
    let quiet = Settings {
        print_level: 0,
        ..settings.clone()
    };
    let warm = warm_start(nlp, result, start);
    let pinned = warm_start_pushed(&quiet, 1e-9);
    let near = Settings {
        mu_init: 1e-5,
        bound_push: 1e-8,
        bound_frac: 1e-8,
        ..quiet.clone()
    };
    let attempts = [
        warm.as_ref().map(|w| (pinned, Some(w))),
        Some((near, None)),
        Some((quiet, None)),
    ];
    let mut failure = String::new();
    for (settings, warm_start) in attempts.into_iter().flatten() {
        let sink = &mut std::io::sink();
        let control = SolveControl {
            out: Some(sink),
            warm_start,
            ..SolveControl::default()
        };
        let (solution, report) = solve_controlled(nlp, &settings, control)?;
        let resolved = solution.objective;
        if !report.status.is_success() {
            failure = format!("ended {:?}", report.status);
        } else if (resolved - cost).abs() > RESOLVE_AGREEMENT * cost.abs() {
            failure = format!(
                "left the optimum: J* = {cost:e}, re-solved {resolved:e} (another local \
                 optimum; its sensitivity would not be this optimum's)"
            );
        } else {
            return Ok(solution);
        }
    }
    Err(GaitError::Invalid(format!(
        "the parametric re-solve of the optimum {failure}"
    )))
}

/// The optimum's primal-dual point in the parametric NLP's layout (its variables, then the
/// parameters at their values with zero bound multipliers), if the solved problem's rows and
/// variables are the parametric one's but for the parameters; `None` otherwise.
fn warm_start(nlp: &OcpNlp, result: &GaitResult, start: &[f64]) -> Option<WarmStart> {
    let info = nlp.info();
    let (n, m) = (info.n(), info.m());
    let solved = &result.point;
    let k = solved.x.len();
    let fits = solved.lambda.len() == m
        && solved.z_lower.len() == k
        && solved.z_upper.len() == k
        && k <= n;
    if !fits {
        return None;
    }
    let padded = |z: &[f64]| {
        z.iter()
            .copied()
            .chain(std::iter::repeat_n(0.0, n - k))
            .collect()
    };
    Some(WarmStart {
        x: start.to_vec(),
        lambda: solved.lambda.clone(),
        z_lower: padded(&solved.z_lower),
        z_upper: padded(&solved.z_upper),
        mu: Some(1e-9),
    })
}

/// The step re-solved as [`StepParameters`] (with r a parameter if `with_ratio`) from
/// `result`'s trajectory, its solution, and the parameter of index `k` (of
/// [`StepParameters`]) as a [`Parameter`].
fn parametric_optimum(
    problem: &GaitProblem,
    options: &GaitOptions,
    result: &GaitResult,
    with_ratio: bool,
) -> Result<(OcpNlp, Solution, impl Fn(usize) -> Parameter), GaitError> {
    let transcription = problem.transcription(options.transcription);
    let step = StepParameters {
        problem: problem.clone(),
        ratio: with_ratio,
    };
    let values = step.values();
    let model = OcpModel::new(step, transcription)?;
    let parameters = model.layout().parameters();
    let mut start = result.trajectory.pack(&model)?;
    start[parameters.clone()].copy_from_slice(&values);
    let nlp = OcpNlp::new(model.with_start(start.clone())?)?;
    let solution = resolve_at_the_optimum(&nlp, &options.settings, result, &start)?;
    let first = parameters.start;
    Ok((nlp, solution, move |k: usize| {
        Parameter::Variable(first + k)
    }))
}
