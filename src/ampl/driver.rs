//! The AMPL driver: `stride stub -AMPL` reads `stub.nl`, solves, and writes `stub.sol` next to
//! it — also when the options or the solve fail, then with a failure code. Only an unreadable
//! `.nl` file ends without a `.sol` (exit 2).

use super::constant::ConstantDerivatives;
use super::ipopt_options::{DerivativeTest, DriverOptions};
use super::options::AmplOptions;
use super::problem::AmplNlp;
use super::reader::{NlFile, read_nl};
use super::sens::sens_suffixes;
use super::sol::{
    INTERNAL_ERROR, INVALID_OPTION, INVALID_PROBLEM, SolFile, SolSuffix, solve_result,
};
use super::tee::Tee;
use crate::algorithms::solve_controlled;
use crate::nlp::Nlp;
use crate::nlp::{CheckOptions, CheckPoint, check_derivatives};
use crate::solve::{SolveControl, SolveError, SolveReport, Status, WarmStart};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// How the driver was called.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// `stride stub -AMPL`: the `.sol` file carries the outcome; exit 0 once a solve ran.
    Ampl,
    /// `stride ampl FILE.nl`: print the log and the solution; exit 0 optimal, 1 otherwise.
    Human,
}

/// The `.nl` and `.sol` paths of a stub (`stub` or `stub.nl`).
pub fn stub_paths(stub: &str) -> (PathBuf, PathBuf) {
    if let Some(base) = stub.strip_suffix(".nl") {
        return (PathBuf::from(stub), PathBuf::from(format!("{base}.sol")));
    }
    let with_ext = PathBuf::from(format!("{stub}.nl"));
    let nl = if with_ext.exists() || !Path::new(stub).is_file() {
        with_ext
    } else {
        PathBuf::from(stub)
    };
    (nl, PathBuf::from(format!("{stub}.sol")))
}

/// Writes `file` to `path`: exit 0 with the `.sol` written, 2 (and the reason on stderr)
/// when it cannot be.
fn write_sol(file: &SolFile, path: &Path, code: i32) -> Outcome {
    match file.write(path) {
        Ok(()) => Outcome {
            exit: 0,
            sol: Some(path.to_path_buf()),
            solve_result_num: code,
        },
        Err(e) => {
            let _ = writeln!(
                std::io::stderr(),
                "stride: error: cannot write {}: {e}",
                path.display()
            );
            Outcome {
                exit: 2,
                sol: None,
                solve_result_num: code,
            }
        }
    }
}

/// The `solve_result_num` of a solve that could not start: an invalid option, a function that
/// cannot be evaluated at the start point (IPOPT's "Invalid number in NLP function or
/// derivative detected"), an inconsistent problem, or a failure inside the solver.
fn setup_failure_code(e: &SolveError) -> i32 {
    match e {
        SolveError::Settings(_) => INVALID_OPTION,
        SolveError::StartPoint { .. } => solve_result(Status::EvaluationError).0,
        SolveError::Problem(_) => INVALID_PROBLEM,
        SolveError::Linsol(_) | SolveError::Restoration { .. } => INTERNAL_ERROR,
    }
}

/// IPOPT's `output_file`, created (or appended to, with `file_append`).
fn open_output_file(d: &DriverOptions) -> Result<Option<std::fs::File>, String> {
    let Some(path) = &d.output_file else {
        return Ok(None);
    };
    std::fs::OpenOptions::new()
        .create(true)
        .write(true)
        .append(d.file_append)
        .truncate(!d.file_append)
        .open(path)
        .map(Some)
        .map_err(|e| format!("output_file: cannot open {}: {e}", path.display()))
}

/// The notes on options accepted but not implemented and, with `print_user_options`, every
/// option given and where it came from.
fn preamble(out: &mut dyn Write, options: &AmplOptions, level: usize) {
    if level >= 1 {
        for note in &options.notes {
            let _ = writeln!(out, "stride: note: {note}");
        }
    }
    if options.driver.print_user_options {
        let _ = writeln!(out, "\nList of user-set options:\n");
        for (name, value, origin) in &options.given {
            let from = origin.trim_end_matches(": ");
            let _ = writeln!(out, "{name:>40} = {value:<20} ({from})");
        }
        let _ = writeln!(out);
    }
}

/// IPOPT's `derivative_test`: stride's checker at the start point, forward differences with
/// `derivative_test_perturbation`, entries off by more than `derivative_test_tol` listed.
fn derivative_test(out: &mut dyn Write, nlp: &dyn Nlp, d: &DriverOptions) {
    let options = CheckOptions {
        point: CheckPoint::Start,
        scheme: crate::ad::fd::Scheme::Forward,
        step: d.derivative_test_perturbation,
        tol: d.derivative_test_tol,
        second_order: d.derivative_test != DerivativeTest::FirstOrder,
        sweep: false,
    };
    let _ = writeln!(out, "Starting derivative checker.\n");
    match check_derivatives(nlp, &options) {
        Ok(report) => {
            let top = if d.derivative_test_print_all {
                report.entries.len()
            } else {
                report.flagged
            };
            let errors = report.flagged - report.explained();
            let _ = report.write_text(out, top);
            let _ = writeln!(out, "\nDerivative checker detected {errors} error(s).\n");
        }
        Err(e) => {
            let _ = writeln!(out, "Derivative checker could not run: {e}\n");
        }
    }
}

/// IPOPT's `warm_start_init_point`: the `.nl` primal start, its dual start (AMPL's sign
/// convention turned into stride's) and the `ipopt_zL_in` / `ipopt_zU_in` suffixes.
fn warm_start(nl: &NlFile, nlp: &AmplNlp) -> WarmStart {
    let sign = nlp.sign();
    let mut lambda = vec![0.0; nl.header.n_con];
    for &(j, v) in &nl.dual_start {
        lambda[j] = -sign * v;
    }
    let suffix = |name: &str, s: f64| -> Vec<f64> {
        let mut z = vec![0.0; nl.header.n_var];
        for suf in nl.suffixes.iter().filter(|x| x.name == name) {
            for &(i, v) in &suf.values {
                z[i] = s * v;
            }
        }
        z
    };
    WarmStart {
        x: nl.start_point(),
        lambda,
        z_lower: suffix("ipopt_zL_in", sign),
        z_upper: suffix("ipopt_zU_in", -sign),
        mu: None,
    }
}

/// IPOPT's `print_timing_statistics`: where the time of the solve went.
fn timing_statistics(out: &mut dyn Write, r: &SolveReport) {
    let t = &r.timings;
    let _ = writeln!(out, "\nTiming statistics (wall-clock seconds):");
    let _ = writeln!(
        out,
        "  total solve ........................: {:>10.3}",
        t.total
    );
    let _ = writeln!(
        out,
        "  function and derivative evaluations .: {:>10.3}",
        t.evaluation
    );
    let _ = writeln!(
        out,
        "  linear solver (factor and solve) ....: {:>10.3}",
        t.linear_solver
    );
    let _ = writeln!(
        out,
        "  remainder (the algorithm itself) ...: {:>10.3}",
        (t.total - t.evaluation - t.linear_solver).max(0.0)
    );
}

fn read_names(path: &Path) -> Vec<String> {
    std::fs::read_to_string(path)
        .map(|t| t.lines().map(str::to_string).collect())
        .unwrap_or_default()
}

/// What a driver run did.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// The process exit code.
    pub exit: u8,
    /// The `.sol` file written, if any.
    pub sol: Option<PathBuf>,
    /// `solve_result_num`.
    pub solve_result_num: i32,
}

/// Runs the driver on `stub` with the `stride_options` value `env` and the `key=value`
/// arguments `args`, printing to `out`.
pub fn run(
    stub: &str,
    args: &[String],
    env: Option<&str>,
    mode: Mode,
    out: &mut dyn Write,
) -> Outcome {
    let version = env!("CARGO_PKG_VERSION");
    let (nl_path, sol_path) = stub_paths(stub);
    let t0 = Instant::now();
    // Unreadable input: no problem to report on, so no .sol and a non-zero exit.
    let nl = match read_nl(&nl_path) {
        Ok(nl) => nl,
        Err(e) => {
            let _ = writeln!(std::io::stderr(), "stride: error: {e}");
            return Outcome {
                exit: 2,
                sol: None,
                solve_result_num: INVALID_PROBLEM,
            };
        }
    };
    let t_read = t0.elapsed().as_secs_f64();
    // Any later failure is a status: the message once on stderr and, for AMPL's caller, a
    // .sol with the start point and the failure's solve_result_num (exit 0 once it is
    // written, as IPOPT's driver, so that Pyomo reports a termination condition).
    let start = nl.start_point();
    let fail = |code: i32, message: String| {
        let _ = writeln!(std::io::stderr(), "stride: error: {message}");
        if mode == Mode::Human {
            return Outcome {
                exit: 2,
                sol: None,
                solve_result_num: code,
            };
        }
        let file = SolFile {
            message: format!("stride {version}: {message}"),
            options: nl.header.options.clone(),
            vbtol: nl.header.vbtol,
            n_con: nl.header.n_con,
            n_var: nl.header.n_var,
            primals: start.clone(),
            solve_result_num: code,
            ..SolFile::default()
        };
        write_sol(&file, &sol_path, code)
    };
    let dir = std::env::current_dir().unwrap_or_else(|_| PathBuf::from("."));
    let options = match AmplOptions::gather(&dir, env, args) {
        Ok(o) => o,
        Err(e) => return fail(INVALID_OPTION, e.to_string()),
    };
    let objno = match options.objno {
        Some(0) => {
            // objno=0: no objective (a feasibility problem).
            None
        }
        Some(k) => Some(k - 1),
        None => None,
    };
    let nlp = if options.objno == Some(0) {
        let mut stripped = nl.clone();
        stripped.objectives.clear();
        AmplNlp::new(&stripped, None)
    } else {
        AmplNlp::new(&nl, objno)
    };
    let mut nlp = match nlp {
        Ok(p) => p,
        Err(e) => return fail(INVALID_PROBLEM, e.to_string()),
    };
    let base = sol_path.with_extension("");
    nlp.set_names(
        read_names(&base.with_extension("col")),
        read_names(&base.with_extension("row")),
    );
    let t_setup = t0.elapsed().as_secs_f64() - t_read;
    let d = &options.driver;
    let mut file = match open_output_file(d) {
        Ok(f) => f,
        Err(e) => return fail(INVALID_OPTION, e),
    };
    let mut settings = options.settings.clone();
    let console_level = settings.print_level;
    if file.is_some() {
        settings.print_level = settings.print_level.max(d.file_print_level);
    }
    // The solve's log goes to the console and the output file; the driver's own report
    // after it to the console only.
    let (solution, report) = {
        let mut sinks: Vec<(&mut dyn Write, usize)> = vec![(&mut *out, console_level)];
        if let Some(f) = file.as_mut() {
            sinks.push((f, d.file_print_level));
        }
        let mut tee = Tee::new(settings.print_level, sinks);
        let log: &mut dyn Write = &mut tee;
        if settings.print_level >= 5 && !d.suppress_banner {
            if let Some(e) = env.filter(|e| !e.trim().is_empty()) {
                let _ = writeln!(log, "{}: {e}", super::options::ENV_VAR);
            }
            let s = nlp.element_stats();
            let _ = writeln!(
                log,
                "stride {version} (AMPL interface): {} variables, {} constraints, {} elements (largest {} variables); read {:.3} s, setup {:.3} s",
                nlp.info().n(),
                nlp.info().m(),
                s.elements,
                s.largest,
                t_read,
                t_setup
            );
        }
        preamble(log, &options, settings.print_level);
        if d.derivative_test != DerivativeTest::None {
            derivative_test(log, &nlp, d);
        }
        let constant =
            ConstantDerivatives::new(&nlp, d.jac_c_constant, d.jac_d_constant, d.hessian_constant);
        let problem: &dyn Nlp = if d.jac_c_constant || d.jac_d_constant || d.hessian_constant {
            &constant
        } else {
            &nlp
        };
        let warm = d.warm_start.then(|| warm_start(&nl, &nlp));
        let control = SolveControl {
            out: Some(&mut *log),
            warm_start: warm.as_ref(),
            ..SolveControl::default()
        };
        let solved = match solve_controlled(problem, &settings, control) {
            Ok(r) => r,
            Err(e) => return fail(setup_failure_code(&e), e.to_string()),
        };
        if d.print_timing_statistics {
            timing_statistics(log, &solved.1);
        }
        solved
    };
    let (code, text) = solve_result(report.status);
    let sign = nlp.sign();
    let objective = sign * solution.objective;
    let mut message = format!(
        "stride {version}: {text}\n{} iterations, objective {}",
        report.iterations,
        crate::solve::format::sci(objective, 15)
    );
    let sens = match d
        .run_sens
        .then(|| sens_suffixes(&nl, &nlp, &solution, d.n_sens_steps, sign))
    {
        Some(Ok(suffixes)) => suffixes,
        Some(Err(e)) => {
            let _ = writeln!(std::io::stderr(), "stride: run_sens: {e}");
            message.push_str(&format!("\nrun_sens: no estimate: {e}"));
            Vec::new()
        }
        None => Vec::new(),
    };
    let duals: Vec<f64> = solution.lambda.iter().map(|l| -sign * l).collect();
    let wantsol = options
        .wantsol
        .unwrap_or(if mode == Mode::Ampl { 1 } else { 0 });
    if wantsol & 8 == 0 || mode == Mode::Human {
        let _ = writeln!(out, "\n{message}");
    }
    let names = &nlp.info().variable_names;
    if wantsol & 2 != 0 || (mode == Mode::Human && wantsol == 0) {
        let show = if mode == Mode::Human && wantsol & 2 == 0 {
            20
        } else {
            usize::MAX
        };
        let _ = writeln!(out, "\nprimal values:");
        for (name, v) in names.iter().zip(&solution.x).take(show) {
            let _ = writeln!(out, "  {name:<24} {v:>24.16e}");
        }
        if solution.x.len() > show {
            let _ = writeln!(
                out,
                "  ... ({} more; wantsol=2 prints all)",
                solution.x.len() - show
            );
        }
    }
    if wantsol & 4 != 0 {
        let _ = writeln!(out, "\ndual values:");
        for (name, v) in nlp.info().constraint_names.iter().zip(&duals) {
            let _ = writeln!(out, "  {name:<24} {v:>24.16e}");
        }
    }
    let mut sol = None;
    if mode == Mode::Ampl || wantsol & 1 != 0 {
        let nz = |z: &[f64], s: f64| -> Vec<(usize, f64)> {
            z.iter().enumerate().map(|(i, &v)| (i, s * v)).collect()
        };
        let file = SolFile {
            message,
            options: nl.header.options.clone(),
            vbtol: nl.header.vbtol,
            n_con: nlp.info().m(),
            n_var: nlp.info().n(),
            duals,
            primals: solution.x.clone(),
            objno: 0,
            solve_result_num: code,
            suffixes: vec![
                SolSuffix {
                    name: "ipopt_zL_out".into(),
                    target: 0,
                    values: nz(&solution.z_lower, sign),
                },
                SolSuffix {
                    name: "ipopt_zU_out".into(),
                    target: 0,
                    values: nz(&solution.z_upper, -sign),
                },
            ]
            .into_iter()
            .chain(sens)
            .collect(),
        };
        let written = write_sol(&file, &sol_path, code);
        if written.sol.is_none() {
            return written;
        }
        sol = written.sol;
    }
    let exit = match mode {
        Mode::Ampl => 0,
        Mode::Human => u8::from(!report.status.is_success()),
    };
    Outcome {
        exit,
        sol,
        solve_result_num: code,
    }
}
