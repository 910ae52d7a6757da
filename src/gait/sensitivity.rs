//! The derivatives of a gait's optimal cost of transport J* in the step's speed V and length
//! D, by the parametric sensitivity of the optimum ([`crate::solve::sensitivity`]): the step
//! is solved again as [`StepParameters`] (T = D/V and D fixed parameters, warm-started at
//! the solved trajectory, a few iterations) and ∂L/∂p read at its optimum, exact through
//! DOP853's derivatives. With J̃(T, D) the optimum at the transcription's constant factor 1/D,
//!
//! dJ*/dV = ∂J̃/∂T · (−D/V²),   dJ*/dD = ∂J̃/∂D − J*/D + ∂J̃/∂T · (1/V)
//!
//! (V held: T = D/V moves with D; −J*/D from the factor 1/D of J = (1/D)∫…).
//!
//! The leg ratio r is not a parameter yet: the leg's kinematics take r as a constant of the
//! geometry, so its derivatives are not in the model's AD.

use super::problem::{GaitError, GaitProblem};
use super::solve::{GaitOptions, GaitResult};
use crate::algorithms::solve_with_output;
use crate::gait::parametric::{DURATION, STEP, StepParameters};
use crate::ocp::{OcpModel, OcpNlp};
use crate::solve::sensitivity::{Parameter, sensitivity};
use serde::Serialize;

/// A parameter of the step a sensitivity can be asked for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepParameter {
    /// The speed V.
    Speed,
    /// The step length D.
    Step,
}

impl StepParameter {
    /// The name on the command line and in results: `speed`, `step`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Speed => "speed",
            Self::Step => "step",
        }
    }

    /// The parameters of a comma-separated list (`speed,step`), in order, each once.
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
            "ratio" => Err(
                "the sensitivity to the leg ratio is not available yet: the leg's \
                            kinematics take r as a constant of the geometry, outside the \
                            model's AD (speed and step are)"
                    .into(),
            ),
            other => Err(format!(
                "unknown sensitivity parameter '{other}' (expected speed or step)"
            )),
        }
    }
}

/// dJ*/dV and dJ*/dD of a gait's optimum.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CostSensitivity {
    /// dJ*/dV at fixed D.
    pub speed: f64,
    /// dJ*/dD at fixed V.
    pub step: f64,
    /// J* of the parametric re-solve (the solved optimum's, up to the solver's tolerance).
    #[serde(skip)]
    pub cost: f64,
}

impl CostSensitivity {
    /// The derivative in `parameter`.
    pub fn of(&self, parameter: StepParameter) -> f64 {
        match parameter {
            StepParameter::Speed => self.speed,
            StepParameter::Step => self.step,
        }
    }

    /// The derivatives in `parameters` as a JSON object keyed by their names.
    pub fn to_json(&self, parameters: &[StepParameter]) -> serde_json::Value {
        let entries = parameters
            .iter()
            .map(|&p| (p.name().to_string(), serde_json::Value::from(self.of(p))));
        serde_json::Value::Object(entries.collect())
    }
}

/// The sensitivity of the optimum `result` of `problem` (solved with `options`) to V and D.
pub fn cost_sensitivity(
    problem: &GaitProblem,
    options: &GaitOptions,
    result: &GaitResult,
) -> Result<CostSensitivity, GaitError> {
    let transcription = problem.transcription(options.transcription);
    let model = OcpModel::new(StepParameters(problem.clone()), transcription)?;
    let parameters = model.layout().parameters();
    let mut start = result.trajectory.pack(&model)?;
    start[parameters.clone()].copy_from_slice(&[problem.duration(), problem.step]);
    let nlp = OcpNlp::new(model.with_start(start)?)?;
    let settings = crate::solve::Settings {
        print_level: 0,
        ..options.settings.clone()
    };
    let (solution, report) = solve_with_output(&nlp, &settings, &mut std::io::sink())?;
    if !report.status.is_success() {
        return Err(GaitError::Invalid(format!(
            "the parametric re-solve of the optimum ended {:?}",
            report.status
        )));
    }
    let p = |k: usize| Parameter::Variable(parameters.start + k);
    let s = sensitivity(&nlp, &solution, &[p(DURATION), p(STEP)])
        .map_err(|e| GaitError::Solve(Box::new(e)))?;
    let (v, d, cost) = (problem.speed, problem.step, solution.objective);
    let (by_duration, by_step) = (s.objective[0], s.objective[1] - cost / d);
    Ok(CostSensitivity {
        speed: by_duration * (-d / (v * v)),
        step: by_step + by_duration / v,
        cost,
    })
}
