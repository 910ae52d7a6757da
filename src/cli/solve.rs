//! `stride solve`: one gait optimisation of the paper's problem.

use super::{CliError, say};
use crate::gait::{
    CostKind, GaitOptions, GaitProblem, GaitResult, Leg, LegKind, StepParameter, Transcription,
    cost_sensitivity, gait_settings, solve_gait,
};
use crate::solve::AlgorithmKind;
use crate::solve::Settings;
use std::process::ExitCode;

/// Arguments of `stride solve`. The defaults are the paper's headline case.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    step: StepArgs,
    /// Also the derivatives of the optimal cost J* in these parameters, comma-separated:
    /// ratio (dJ*/dr), speed (dJ*/dV), step (dJ*/dD); exact, by the parametric sensitivity
    /// of the optimum (JSON: "sensitivity": {"ratio": ..., "speed": ..., "step": ...}).
    #[arg(long, value_name = "PARAMETERS")]
    sensitivity: Option<String>,
}

/// The step, the solver and the output of `stride solve` and `stride design`.
#[derive(Debug, clap::Args)]
pub(super) struct StepArgs {
    /// Leg geometry: serial, parallel, parallel-as-printed or symmetric.
    #[arg(long, default_value = "serial")]
    leg: String,
    /// Leg ratio r = ℓ2/ℓ1 (`stride design`: the first ratio tried).
    #[arg(long, default_value_t = 2.0)]
    pub ratio: f64,
    /// Step speed V.
    #[arg(long, default_value_t = 0.7)]
    speed: f64,
    /// Step length D.
    #[arg(long, default_value_t = 0.5)]
    step: f64,
    /// Cost: mcot, mcot-leg (the F·ℓ̇ form) or tcot.
    #[arg(long, default_value = "tcot")]
    cost: String,
    /// Number of force intervals N.
    #[arg(long, default_value_t = 40)]
    nodes: usize,
    /// Minimum leg length L_min.
    #[arg(long, default_value_t = 0.8)]
    lmin: f64,
    /// Transcription: single (the paper's) or multiple shooting.
    #[arg(long, default_value = "multiple")]
    transcription: String,
    /// Number of initial guesses; the best optimum is kept.
    #[arg(long, default_value_t = 4)]
    starts: usize,
    /// NLP solver: ipm (the interior-point method, default) or sqp.
    #[arg(long, default_value = "ipm")]
    solver: String,
    /// Print one JSON object instead of the solver log and summary.
    #[arg(long)]
    pub json: bool,
    /// An interior-point option by IPOPT's name, e.g. `--option mu_strategy=adaptive`
    /// (repeatable; `stride -=` lists them).
    #[arg(long = "option", value_name = "NAME=VALUE")]
    options: Vec<String>,
}

/// The parameters `--sensitivity` names, in order, each once.
pub(super) fn sensitivity_parameters(list: Option<&str>) -> Result<Vec<StepParameter>, CliError> {
    list.map_or(Ok(Vec::new()), |list| {
        StepParameter::parse_list(list).map_err(|message| CliError::Invalid {
            arg: "--sensitivity",
            message,
        })
    })
}

/// The problem and options the arguments describe.
pub(super) fn setup(args: &StepArgs) -> Result<(GaitProblem, GaitOptions), CliError> {
    let invalid = |arg: &'static str| move |message: String| CliError::Invalid { arg, message };
    let kind: LegKind = args
        .leg
        .parse()
        .map_err(|e: crate::gait::LegError| invalid("--leg")(e.to_string()))?;
    let leg = Leg::new(kind, args.ratio).map_err(|e| invalid("--ratio")(e.to_string()))?;
    let cost: CostKind = args.cost.parse().map_err(invalid("--cost"))?;
    let transcription: Transcription = args
        .transcription
        .parse()
        .map_err(invalid("--transcription"))?;
    let mut problem = GaitProblem::paper(leg, cost);
    problem.speed = args.speed;
    problem.step = args.step;
    problem.nodes = args.nodes;
    problem.lmin = args.lmin;
    problem
        .validate()
        .map_err(|e| CliError::Failed(e.to_string()))?;
    if args.starts == 0 {
        return Err(invalid("--starts")("must be at least 1".into()));
    }
    let algorithm = args.solver.parse().map_err(invalid("--solver"))?;
    let settings = settings_from(&args.options, if args.json { 0 } else { 5 }, algorithm)?;
    let options = GaitOptions {
        transcription,
        starts: args.starts,
        settings,
        ..GaitOptions::default()
    };
    Ok((problem, options))
}

/// The gait's settings ([`gait_settings`]) at `print_level` with `algorithm`, changed by
/// `--option NAME=VALUE` arguments.
pub(super) fn settings_from(
    options: &[String],
    print_level: usize,
    algorithm: AlgorithmKind,
) -> Result<Settings, CliError> {
    let invalid = |message: String| CliError::Invalid {
        arg: "--option",
        message,
    };
    let mut settings = Settings {
        print_level,
        algorithm,
        ..gait_settings()
    };
    for option in options {
        let Some((name, value)) = option.split_once('=') else {
            return Err(invalid(format!("'{option}' is not NAME=VALUE")));
        };
        settings
            .set(name.trim(), value.trim())
            .map_err(|e| invalid(e.to_string()))?;
    }
    settings.validate().map_err(|e| invalid(e.to_string()))?;
    Ok(settings)
}

/// Runs `stride solve`: exit 0 when the best start is optimal (or acceptable), 1 otherwise.
pub fn run(args: &Args) -> Result<ExitCode, CliError> {
    let (problem, options) = setup(&args.step)?;
    let parameters = sensitivity_parameters(args.sensitivity.as_deref())?;
    let mut log: Box<dyn std::io::Write> = if args.step.json {
        Box::new(std::io::sink())
    } else {
        Box::new(std::io::stdout())
    };
    let result =
        solve_gait(&problem, &options, &mut log).map_err(|e| CliError::Failed(e.to_string()))?;
    drop(log);
    let sensitivity = if parameters.is_empty() {
        None
    } else {
        let s = cost_sensitivity(&problem, &options, &result, &parameters)
            .map_err(|e| CliError::Failed(format!("--sensitivity: {e}")))?;
        Some(s)
    };
    if args.step.json {
        let failed = |e: serde_json::Error| CliError::Failed(e.to_string());
        let mut value = serde_json::to_value(&result).map_err(failed)?;
        if let (Some(s), Some(object)) = (&sensitivity, value.as_object_mut()) {
            object.insert("sensitivity".into(), s.to_json(&parameters));
        }
        say!("{value}")?;
    } else {
        print_summary(&result)?;
        if let Some(s) = &sensitivity {
            for &p in &parameters {
                let symbol = match p {
                    StepParameter::Speed => "V",
                    StepParameter::Step => "D",
                    StepParameter::Ratio => "r",
                };
                if let Some(value) = s.of(p) {
                    say!("dJ*/d{symbol} = {value:.10e}   (sensitivity of the optimum)")?;
                }
            }
        }
    }
    if crate::solve::interrupt::stop_requested() {
        return Ok(super::interrupt::report(
            "the result above is the best point found so far",
        ));
    }
    Ok(
        if matches!(
            result.status,
            crate::solve::Status::Optimal | crate::solve::Status::Acceptable
        ) {
            ExitCode::SUCCESS
        } else {
            ExitCode::from(1)
        },
    )
}

fn print_summary(r: &GaitResult) -> Result<(), CliError> {
    say!()?;
    say!(
        "gait: {} leg, r = {}, V = {}, D = {}, {} with N = {}, L_min = {} ({:?} shooting)",
        r.leg,
        r.ratio,
        r.speed,
        r.step,
        r.cost_kind,
        r.nodes,
        r.lmin,
        r.transcription
    )?;
    say!(
        "  {} = {:.8}   status {:?} after {} iterations, {} of {} starts agree",
        r.cost_kind,
        r.cost,
        r.status,
        r.iterations,
        r.starts_agreed,
        r.starts
    )?;
    say!(
        "  peak torques |Γ1| = {:.4}, |Γ2| = {:.4}; max violation {:.1e}; {:.3} s",
        r.peak_torque[0],
        r.peak_torque[1],
        r.max_violation,
        r.solve_seconds
    )?;
    let t = &r.trajectory;
    say!("  node      X        Y       Ẋ        Ẏ       F")?;
    for i in 0..t.x.len() {
        say!(
            "  {i:>4} {:>8.4} {:>8.4} {:>8.4} {:>8.4} {:>7.4}",
            t.x[i],
            t.y[i],
            t.vx[i],
            t.vy[i],
            t.force[i]
        )?;
    }
    Ok(())
}
