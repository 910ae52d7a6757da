//! `stride gradcheck`: the derivative checker on the built-in models.

use super::{CliError, say};
use crate::ad::EvalResult;
use crate::ad::fd::Scheme;
use crate::gait::{CostKind, GaitError, GaitProblem, Leg, LegKind, Transcription};
use crate::models::{
    self, Brachistochrone, ChainedRosenbrock, EllipticControl, HangingChain, Hs071, MinimalSurface,
    OdeChain, Torsion3d,
};
use crate::nlp::check::{
    CheckOptions, CheckPoint, CheckProgress, CheckReport, EntryCheck, SweepRow,
    check_derivatives_observed,
};
use crate::nlp::step_study::FdVerdict;
use crate::nlp::{DerivativeMode, ErasedModel, Model, Nlp};
use crate::ocp::OcpNlp;
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::{Duration, Instant};

/// Arguments of `stride gradcheck`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Model to check: one of the built-in names, `gait` or `gait-single` (the paper's NLP),
    /// `all` (the built-in example models), or an AMPL file `FILE.nl` (Pyomo, JuMP, AMPL).
    #[arg(long, default_value = "all")]
    model: String,
    /// Size of the scalable models: variables (rosenbrock), state dimension (ode-chain),
    /// segments (hanging-chain), intervals (brachistochrone), cells per side (minimal-surface,
    /// elliptic-control, torsion-3d), intervals N (gait, gait-single: the paper's TCOT problem, serial
    /// leg, r = 2).
    #[arg(long, default_value_t = 8)]
    n: usize,
    /// Finite-difference scheme.
    #[arg(long, value_enum, default_value_t = SchemeArg::Central)]
    scheme: SchemeArg,
    /// Relative FD step h (step for x_i is h·max(1, |x_i|)); default: the scheme's best step.
    #[arg(long, allow_negative_numbers = true)]
    step: Option<f64>,
    /// Relative-error threshold for flagging an entry (and floor of its denominator).
    #[arg(long, default_value_t = 1e-4, allow_negative_numbers = true)]
    tol: f64,
    /// Check at the start point itself instead of a perturbed start point.
    #[arg(long)]
    at_start: bool,
    /// Relative radius of the random perturbation of the start point.
    #[arg(long, default_value_t = 0.1, allow_negative_numbers = true)]
    radius: f64,
    /// Seed of the perturbation.
    #[arg(long, default_value_t = 42)]
    seed: u64,
    /// Also check the Hessians of the objective and of every constraint.
    #[arg(long)]
    second_order: bool,
    /// Skip the FD step sweep.
    #[arg(long)]
    no_sweep: bool,
    /// Print the reports as a JSON array instead of tables.
    #[arg(long)]
    json: bool,
    /// Write the step-sweep chart of each model as DIR/gradcheck-<model>.svg.
    #[arg(long, value_name = "DIR")]
    plot: Option<PathBuf>,
    /// Number of worst entries shown in the table.
    #[arg(long, default_value_t = 12)]
    top: usize,
}

#[derive(Debug, Clone, Copy, clap::ValueEnum)]
enum SchemeArg {
    Forward,
    Central,
}

/// Runs the checks; exit status 1 when any entry is flagged.
pub fn run(args: &Args) -> Result<ExitCode, CliError> {
    let options = options(args)?;
    let names: Vec<&str> = match args.model.as_str() {
        "all" => models::NAMES.to_vec(),
        name if models::NAMES.contains(&name) || GAIT_NAMES.contains(&name) => vec![name],
        path if path.ends_with(".nl") => vec![path],
        other => {
            let known = [&models::NAMES[..], &GAIT_NAMES[..]].concat().join(", ");
            let message = format!("unknown model '{other}' (known: {known}, all)");
            return Err(CliError::Invalid {
                arg: "--model",
                message,
            });
        }
    };
    if args.n < 3 || args.n > 2000 {
        let message = format!("{} is outside 3..=2000", args.n);
        return Err(CliError::Invalid {
            arg: "--n",
            message,
        });
    }
    let reports = names
        .iter()
        .map(|name| check_named(name, args.n, &model_options(name, args, &options)))
        .collect::<Result<Vec<_>, _>>()?;
    if let Some(dir) = &args.plot {
        write_plots(dir, &reports)?;
    }
    if args.json {
        let text =
            serde_json::to_string_pretty(&reports).map_err(|e| CliError::Failed(e.to_string()))?;
        say!("{text}")?;
    } else {
        let mut out = std::io::stdout().lock();
        for report in &reports {
            report
                .write_text(&mut out, args.top)
                .map_err(CliError::Output)?;
        }
    }
    let passed = reports.iter().all(CheckReport::passed);
    Ok(if passed {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

fn options(args: &Args) -> Result<CheckOptions, CliError> {
    let scheme = match args.scheme {
        SchemeArg::Forward => Scheme::Forward,
        SchemeArg::Central => Scheme::Central,
    };
    let step = args.step.unwrap_or(scheme.default_step());
    positive("--step", step, 1.0)?;
    positive("--tol", args.tol, 1.0)?;
    if !(args.radius >= 0.0 && args.radius <= 10.0) {
        let message = format!("{} is outside [0, 10]", args.radius);
        return Err(CliError::Invalid {
            arg: "--radius",
            message,
        });
    }
    let point = if args.at_start {
        CheckPoint::Start
    } else {
        CheckPoint::Perturbed {
            radius: args.radius,
            seed: args.seed,
        }
    };
    Ok(CheckOptions {
        point,
        scheme,
        step,
        tol: args.tol,
        second_order: args.second_order,
        sweep: !args.no_sweep,
    })
}

fn positive(arg: &'static str, value: f64, max: f64) -> Result<(), CliError> {
    if value > 0.0 && value < max {
        Ok(())
    } else {
        Err(CliError::Invalid {
            arg,
            message: format!("{value} must be in (0, {max})"),
        })
    }
}

fn check_named(name: &str, n: usize, options: &CheckOptions) -> Result<CheckReport, CliError> {
    match name {
        "rosenbrock" => check_model(ChainedRosenbrock { n }, options),
        "hs071" => check_model(Hs071, options),
        "brachistochrone" => check_model(Brachistochrone::new(n.max(1)), options),
        "minimal-surface" => check_model(MinimalSurface { cells: grid(n)? }, options),
        "elliptic-control" => check_model(EllipticControl::new(grid(n)?), options),
        "torsion-3d" => check_model(Torsion3d { cells: grid(n)? }, options),
        "gait" | "gait-single" => {
            let kind = if name == "gait" {
                Transcription::Multiple
            } else {
                Transcription::Single
            };
            let problem = gait_problem(n).map_err(failed)?;
            let mut report = check_gait(&problem, kind, options)?;
            tolerance_study(&mut report, &problem, kind, options)?;
            Ok(report)
        }
        path if path.ends_with(".nl") => {
            let nl = crate::ampl::read_nl(std::path::Path::new(path))
                .map_err(|e| CliError::Failed(e.to_string()))?;
            let nlp = crate::ampl::AmplNlp::new(&nl, None)
                .map_err(|e| CliError::Failed(format!("{path}: {e}")))?;
            check_with_progress(&nlp, options)
                .map_err(|e| CliError::Failed(format!("{path}: evaluation failed: {e}")))
        }
        "hanging-chain" => {
            let chain = HangingChain::new(n, 1.5).map_err(|e| CliError::Failed(e.to_string()))?;
            check_model(chain, options)
        }
        _ => check_model(OdeChain { n, steps: 500 }, options),
    }
}

/// The paper's NLP in both transcriptions. Not part of `all`: checked at the default
/// perturbation (radius 0.1, which over-extends the leg), one gradient entry of each differs
/// from the settled central differences by O(DOP853 tolerance) — the tangents are derivatives
/// on the frozen step sequence — which [`tolerance_study`] shows and explains.
const GAIT_NAMES: [&str; 2] = ["gait", "gait-single"];

/// The check `stride gradcheck --model NAME` runs on one model: a built-in model name, `gait`,
/// `gait-single` or the path of an `.nl` file, with `n` its size and `options` the check's
/// (for the gait models the FD step is the gait's unless `step_given`). For programs that run
/// the checker as the command does (the Python package's `stride.gradcheck`).
pub fn check(
    name: &str,
    n: usize,
    options: &CheckOptions,
    step_given: bool,
) -> Result<CheckReport, CliError> {
    let known = models::NAMES.contains(&name) || GAIT_NAMES.contains(&name);
    if !known && !name.ends_with(".nl") {
        let names = [&models::NAMES[..], &GAIT_NAMES[..]].concat().join(", ");
        return Err(CliError::Invalid {
            arg: "model",
            message: format!("unknown model '{name}' (known: {names}, or an .nl file)"),
        });
    }
    if !(3..=2000).contains(&n) {
        return Err(CliError::Invalid {
            arg: "n",
            message: format!("{n} is outside 3..=2000"),
        });
    }
    let mut options = options.clone();
    if name.starts_with("gait") && !step_given {
        options.step = GAIT_STEP;
    }
    check_named(name, n, &options)
}

/// Central-difference step for the gait models when `--step` is not given. Near full extension
/// the ε_acos = 1e-4 smoothing gives the gait functions curvature on a 1e-4 scale, so the
/// default step (6e-6) leaves an O(h²) error of ~1e-5; the step sweep of `--model gait` shows
/// the error falling to ~3e-8 at h = 1e-7 before rounding takes over.
const GAIT_STEP: f64 = 1e-7;

/// The options for one model: the gait models get [`GAIT_STEP`] unless `--step` was given.
fn model_options(name: &str, args: &Args, options: &CheckOptions) -> CheckOptions {
    let mut options = options.clone();
    if name.starts_with("gait") && args.step.is_none() {
        options.step = GAIT_STEP;
    }
    options
}

fn check_gait(
    problem: &GaitProblem,
    kind: Transcription,
    options: &CheckOptions,
) -> Result<CheckReport, CliError> {
    let nlp = problem
        .model(kind)
        .and_then(|model| Ok(OcpNlp::new(model)?))
        .map_err(failed)?;
    check_with_progress(&nlp, options)
        .map_err(|e| CliError::Failed(format!("evaluation failed: {e}")))
}

/// For a gait entry on which FD settles away from AD: its exact value again at the same point
/// with the DOP853 tolerance divided by 10 and by 100. DOP853's tangents are the derivatives of
/// the discrete solution on the frozen step sequence (internal differentiation), while FD also
/// follows the step sizes' dependence on x; the two agree to O(tol). When the exact value
/// approaches the settled FD value by at least a factor of 10 as the tolerance tightens a
/// hundredfold, the discrepancy is that effect, not an AD defect.
fn tolerance_study(
    report: &mut CheckReport,
    problem: &GaitProblem,
    kind: Transcription,
    options: &CheckOptions,
) -> Result<(), CliError> {
    let settled = |e: &EntryCheck| match e.study.as_ref()?.verdict {
        FdVerdict::Disagrees { fd } => Some(fd),
        _ => None,
    };
    let suspects: Vec<(usize, f64)> = (0..report.entries.len())
        .filter(|&i| report.entries[i].is_defect())
        .filter_map(|i| Some((i, settled(&report.entries[i])?)))
        .collect();
    if suspects.is_empty() {
        return Ok(());
    }
    let at_point = CheckOptions {
        point: CheckPoint::Given(report.x.clone()),
        sweep: false,
        ..options.clone()
    };
    let tol = problem.biped.tol;
    let mut tighter = Vec::new();
    for factor in [0.1, 0.01] {
        let mut p = problem.clone();
        p.biped.tol = tol * factor;
        tighter.push((p.biped.tol, check_gait(&p, kind, &at_point)?));
    }
    for (i, fd) in suspects {
        let entry = &report.entries[i];
        let exact: Vec<(f64, f64)> = std::iter::once((tol, entry.ad))
            .chain(tighter.iter().filter_map(|(t, r)| {
                Some((*t, r.entries.iter().find(|e| e.name == entry.name)?.ad))
            }))
            .collect();
        let gap = |ad: f64| (ad - fd).abs();
        if exact.len() == 3 && gap(exact[2].1) * 10.0 <= gap(exact[0].1) {
            let trend: Vec<String> = exact
                .iter()
                .map(|(t, ad)| format!("{ad:.9e} at tol {t:.0e}"))
                .collect();
            let reason = format!(
                "the exact value approaches it as the DOP853 tolerance tightens ({}): the tangents are the derivatives on the frozen step sequence, exact to O(tol) — an integrator effect, not an AD defect",
                trend.join(", ")
            );
            report.explain(i, reason);
        }
    }
    Ok(())
}

/// How often a long check reports on stderr.
const PROGRESS_EVERY: Duration = Duration::from_secs(2);

/// The derivative check with a progress line on stderr for a long one: at most one per
/// [`PROGRESS_EVERY`], the first after that long (a short check prints none). A progress
/// stream that cannot be written is ignored, it never stops the check.
fn check_with_progress(nlp: &dyn Nlp, options: &CheckOptions) -> EvalResult<CheckReport> {
    let start = Instant::now();
    let mut next = PROGRESS_EVERY;
    let name = nlp.info().name.clone();
    let mut observer = |p: CheckProgress| {
        let elapsed = start.elapsed();
        if elapsed >= next {
            next = elapsed + PROGRESS_EVERY;
            let _ = writeln!(
                std::io::stderr(),
                "gradcheck {name}: {}, {} of {} difference columns ({:.0} s)",
                p.stage,
                p.done,
                p.total,
                elapsed.as_secs_f64()
            );
        }
    };
    check_derivatives_observed(nlp, options, &mut observer)
}

fn failed(e: GaitError) -> CliError {
    CliError::Failed(e.to_string())
}

/// The paper's TCOT problem for the serial leg at r = 2 with `n` intervals (`gait` models).
fn gait_problem(n: usize) -> Result<GaitProblem, GaitError> {
    let leg = Leg::new(LegKind::Serial, 2.0)?;
    let mut problem = GaitProblem::paper(leg, CostKind::Tcot);
    problem.nodes = n;
    problem.validate()?;
    Ok(problem)
}

/// A grid size for the grid models: at least two cells per side.
fn grid(n: usize) -> Result<usize, CliError> {
    if n < 2 {
        return Err(CliError::Invalid {
            arg: "--n",
            message: format!("{n}: the grid models need at least 2 cells per side"),
        });
    }
    Ok(n)
}

/// Checks `model` through [`ErasedModel`], so the command line compiles no `ModelNlp` of its
/// own per model.
fn check_model<M: Model + Send + 'static>(
    model: M,
    options: &CheckOptions,
) -> Result<CheckReport, CliError> {
    let nlp = ErasedModel::new(model)
        .into_nlp(DerivativeMode::Exact)
        .map_err(|e| CliError::Failed(e.to_string()))?;
    check_with_progress(nlp.as_ref(), options)
        .map_err(|e| CliError::Failed(format!("evaluation failed: {e}")))
}

fn write_plots(dir: &PathBuf, reports: &[CheckReport]) -> Result<(), CliError> {
    std::fs::create_dir_all(dir)
        .map_err(|e| CliError::Failed(format!("cannot create '{}': {e}", dir.display())))?;
    for report in reports.iter().filter(|r| !r.sweep.is_empty()) {
        let path = dir.join(format!("gradcheck-{}.svg", report.problem));
        sweep_svg(report, &path).map_err(|e| CliError::Failed(e.to_string()))?;
        let _ = writeln!(std::io::stderr(), "wrote {}", path.display());
    }
    Ok(())
}

/// The FD step sweep as a log–log SVG chart (max |FD − AD| against h).
fn sweep_svg(report: &CheckReport, path: &std::path::Path) -> Result<(), crate::plot::PlotError> {
    let series = |label: &str, pick: fn(&SweepRow) -> f64| crate::plot::Series {
        label: label.to_string(),
        points: report.sweep.iter().map(|r| (r.h, pick(r))).collect(),
    };
    let title = format!("FD step sweep: {}", report.problem);
    let labels = crate::plot::Labels {
        title: &title,
        x: "relative step h",
        y: "max |FD - AD| over gradient and Jacobian",
    };
    let lines = [
        series("forward", |r| r.forward),
        series("central", |r| r.central),
    ];
    crate::plot::loglog_svg(path, &labels, &lines)
}
