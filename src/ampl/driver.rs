//! The AMPL driver: `stride stub -AMPL` reads `stub.nl`, solves, and writes `stub.sol` next to
//! it — also when reading, the options or the solve fail, then with a failure code.

use super::options::AmplOptions;
use super::problem::AmplNlp;
use super::reader::read_nl;
use super::sol::{INVALID_OPTION, INVALID_PROBLEM, SolFile, SolSuffix, solve_result};
use crate::ipm::solve_with_output;
use crate::nlp::Nlp;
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
    // The message once, on stderr (and in the .sol for AMPL's caller).
    let fail = |code: i32, message: String, dims: (usize, usize, Vec<i64>)| {
        let _ = writeln!(std::io::stderr(), "stride: error: {message}");
        let mut sol = None;
        if mode == Mode::Ampl {
            let file = SolFile {
                message: format!("stride {version}: {message}"),
                options: dims.2,
                n_con: dims.0,
                n_var: dims.1,
                solve_result_num: code,
                ..SolFile::default()
            };
            match file.write(&sol_path) {
                Ok(()) => sol = Some(sol_path.clone()),
                Err(e) => {
                    let _ = writeln!(
                        std::io::stderr(),
                        "stride: error: cannot write {}: {e}",
                        sol_path.display()
                    );
                }
            }
        }
        Outcome {
            exit: 2,
            sol,
            solve_result_num: code,
        }
    };
    let dir = std::env::current_dir().unwrap_or_else(|_| PathBuf::from("."));
    let options = match AmplOptions::gather(&dir, env, args) {
        Ok(o) => o,
        Err(e) => return fail(INVALID_OPTION, e.to_string(), (0, 0, vec![])),
    };
    let t0 = Instant::now();
    let nl = match read_nl(&nl_path) {
        Ok(nl) => nl,
        Err(e) => return fail(INVALID_PROBLEM, e.to_string(), (0, 0, vec![])),
    };
    let t_read = t0.elapsed().as_secs_f64();
    let dims = (nl.header.n_con, nl.header.n_var, nl.header.options.clone());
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
        Err(e) => return fail(INVALID_PROBLEM, e.to_string(), dims),
    };
    let base = sol_path.with_extension("");
    nlp.set_names(
        read_names(&base.with_extension("col")),
        read_names(&base.with_extension("row")),
    );
    let t_setup = t0.elapsed().as_secs_f64() - t_read;
    let settings = &options.settings;
    if settings.print_level >= 5 {
        if let Some(e) = env.filter(|e| !e.trim().is_empty()) {
            let _ = writeln!(out, "{}: {e}", super::options::ENV_VAR);
        }
        let s = nlp.element_stats();
        let _ = writeln!(
            out,
            "stride {version} (AMPL interface): {} variables, {} constraints, {} elements (largest {} variables); read {:.3} s, setup {:.3} s",
            nlp.info().n(),
            nlp.info().m(),
            s.elements,
            s.largest,
            t_read,
            t_setup
        );
    }
    let (solution, report) = match solve_with_output(&nlp, settings, out) {
        Ok(r) => r,
        Err(e) => return fail(INVALID_PROBLEM, e.to_string(), dims),
    };
    let (code, text) = solve_result(report.status);
    let sign = nlp.sign();
    let objective = sign * solution.objective;
    let message = format!(
        "stride {version}: {text}\n{} iterations, objective {objective:.15e}",
        report.iterations
    );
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
            ],
        };
        match file.write(&sol_path) {
            Ok(()) => sol = Some(sol_path.clone()),
            Err(e) => {
                let _ = writeln!(
                    std::io::stderr(),
                    "stride: error: cannot write {}: {e}",
                    sol_path.display()
                );
                return Outcome {
                    exit: 2,
                    sol: None,
                    solve_result_num: code,
                };
            }
        }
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
