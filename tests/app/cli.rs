//! The `stride` command: bad input gives a clear message and exit status 2, never a panic;
//! `gradcheck` prints tables or JSON and writes the sweep chart.

use std::process::{Command, Output};

fn stride(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_stride"))
        .args(args)
        .output()
        .expect("run stride")
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn assert_usage_error(args: &[&str], needle: &str) {
    let out = stride(args);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert!(
        err.contains(needle),
        "{args:?}: expected '{needle}' in: {err}"
    );
    assert!(!err.contains("panicked"), "{args:?}: {err}");
}

#[test]
fn bad_usage_exits_2_with_a_clear_message() {
    assert_usage_error(&["frobnicate"], "unrecognized subcommand 'frobnicate'");
    assert_usage_error(&[], "Usage");
    assert_usage_error(&["gradcheck", "--bogus"], "unexpected argument '--bogus'");
    assert_usage_error(
        &["gradcheck", "--step", "abc"],
        "invalid value 'abc' for '--step <STEP>'",
    );
    assert_usage_error(&["gradcheck", "--step", "-1"], "--step");
    assert_usage_error(
        &["gradcheck", "--step", "0"],
        "invalid value for --step: 0 must be in (0, 1)",
    );
    assert_usage_error(&["gradcheck", "--tol", "NaN"], "invalid value for --tol");
    assert_usage_error(&["gradcheck", "--radius", "-3"], "--radius");
    assert_usage_error(
        &["gradcheck", "--n", "1"],
        "invalid value for --n: 1 is outside 3..=2000",
    );
    assert_usage_error(
        &["gradcheck", "--scheme", "backward"],
        "invalid value 'backward'",
    );
    assert_usage_error(
        &["gradcheck", "--model", "nope"],
        "unknown model 'nope' (known: rosenbrock, hs071, ode-chain, hanging-chain, brachistochrone, minimal-surface, elliptic-control, torsion-3d, gait, gait-single, all)",
    );
}

#[test]
fn bad_solver_options_name_the_option() {
    assert_usage_error(
        &["solve", "--option", "nonsense=1"],
        "unknown option 'nonsense'",
    );
    assert_usage_error(&["solve", "--option", "tol"], "'tol' is not NAME=VALUE");
    assert_usage_error(
        &["solve", "--option", "mu_strategy=probing"],
        "must be one of: monotone, adaptive",
    );
    assert_usage_error(
        &["solve", "--option", "sigma_min=1e3"],
        "option 'sigma_max'",
    );
}

/// Inputs outside the model's range name the parameter instead of failing deep inside the
/// integrator; a step of nearly two leg lengths is solved (or fails) with a status.
#[test]
fn out_of_range_gait_parameters_are_named() {
    assert_usage_error(&["solve", "--speed", "1e300"], "speed V = 1e300");
    assert_usage_error(&["solve", "--speed", "1e-300"], "speed V = 1e-300");
    assert_usage_error(&["solve", "--ratio", "1e300"], "leg ratio r = 1e300");
    assert_usage_error(
        &["solve", "--ratio", "1e-300"],
        "r must lie in (0.1111, 9.0000)",
    );
    let out = stride(&["solve", "--step", "1.99", "--nodes", "8", "--starts", "1"]);
    let err = stderr(&out);
    assert!(matches!(out.status.code(), Some(0 | 1)), "{err}");
    assert!(!err.contains("start value"), "{err}");
}

#[test]
fn help_and_version_exit_0() {
    assert_eq!(stride(&["--help"]).status.code(), Some(0));
    assert_eq!(stride(&["--version"]).status.code(), Some(0));
    assert_eq!(stride(&["gradcheck", "--help"]).status.code(), Some(0));
}

#[test]
fn gradcheck_json_has_entries_and_sweep() {
    let out = stride(&["gradcheck", "--model", "hs071", "--json"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let reports: serde_json::Value = serde_json::from_slice(&out.stdout).expect("valid JSON");
    let report = &reports[0];
    assert_eq!(report["problem"], "hs071");
    let entries = report["entries"].as_array().unwrap();
    assert_eq!(entries.len(), 4 + 8);
    for e in entries {
        for key in [
            "name",
            "ad",
            "fd",
            "abs_error",
            "rel_error",
            "in_pattern",
            "flagged",
        ] {
            assert!(e.get(key).is_some(), "entry lacks {key}");
        }
    }
    assert_eq!(report["sweep"].as_array().unwrap().len(), 14);
    assert_eq!(report["flagged"], 0);
}

#[test]
fn gradcheck_reads_ampl_files_and_names_a_bad_one() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/ampl/hs071.nl");
    let out = stride(&["gradcheck", "--model", path, "--json"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let reports: serde_json::Value = serde_json::from_slice(&out.stdout).expect("valid JSON");
    // the AMPL model of HS071: 4 gradient and 8 Jacobian entries, all agreeing with FD
    assert_eq!(reports[0]["entries"].as_array().unwrap().len(), 4 + 8);
    assert_eq!(reports[0]["flagged"], 0);
    assert!(reports[0]["failures"].as_array().unwrap().is_empty());
    let out = stride(&["gradcheck", "--model", "no/such/model.nl"]);
    let err = stderr(&out);
    assert_ne!(out.status.code(), Some(0));
    assert!(
        err.contains("no/such/model.nl") && !err.contains("panicked"),
        "{err}"
    );
}

/// The second-order check of the elliptic control problem on a 29 × 29 grid (n = 1 682
/// states and controls, m = 841 PDE rows): a dense (m + 1) × n × n array of differenced first
/// derivatives, as the checker kept before, would take 19 GB; column by column it takes
/// megabytes. The objective's Hessian is diagonal (tracking and control cost), the PDE rows are
/// linear: n Hessian entries, no constraint Hessian entry.
#[test]
fn gradcheck_second_order_streams_over_a_large_problem() {
    let args = ["gradcheck", "--model", "elliptic-control", "--n", "30"];
    let out = stride(&[&args[..], &["--second-order", "--no-sweep", "--json"]].concat());
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let reports: serde_json::Value = serde_json::from_slice(&out.stdout).expect("valid JSON");
    let report = &reports[0];
    let n = report["x"].as_array().unwrap().len();
    assert_eq!(n, 1682);
    let entries = report["entries"].as_array().unwrap();
    let count = |kind: &str| entries.iter().filter(|e| e["kind"] == kind).count();
    assert_eq!(count("gradient"), n);
    assert_eq!(count("objective_hessian"), n);
    assert!(
        entries
            .iter()
            .all(|e| e["kind"].get("constraint_hessian").is_none())
    );
    assert_eq!(report["flagged"], 0);
}

#[test]
fn gradcheck_tables_for_all_models() {
    let out = stride(&["gradcheck"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = String::from_utf8_lossy(&out.stdout);
    let names = [
        "rosenbrock-8",
        "hs071",
        "ode-chain-8",
        "hanging-chain-8",
        "brachistochrone-8",
        "minimal-surface-8",
        "elliptic-control-8",
        "torsion-3d-8",
    ];
    for name in names {
        assert!(
            text.contains(&format!("Derivative check of '{name}'")),
            "{text}"
        );
    }
    assert_eq!(text.matches("PASSED").count(), names.len());
}

#[test]
fn gradcheck_plot_writes_svg() {
    let dir = std::env::temp_dir().join(format!("stride-cli-plot-{}", std::process::id()));
    let out = stride(&[
        "gradcheck",
        "--model",
        "rosenbrock",
        "--plot",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let svg = std::fs::read_to_string(dir.join("gradcheck-rosenbrock-8.svg")).expect("svg written");
    assert!(svg.starts_with("<svg"));
    assert!(svg.contains("central") && svg.contains("relative step h"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn gradcheck_plot_into_a_file_path_fails_cleanly() {
    let file = std::env::temp_dir().join(format!("stride-cli-file-{}", std::process::id()));
    std::fs::write(&file, "not a directory").unwrap();
    let out = stride(&[
        "gradcheck",
        "--model",
        "hs071",
        "--plot",
        file.to_str().unwrap(),
    ]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("cannot create"), "{err}");
    assert!(!err.contains("panicked"));
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "not a directory");
    std::fs::remove_file(&file).ok();
}

/// `stride … | head -1`: the reader goes away; the command ends quietly (exit 0, no panic).
/// Output to a full disk is a clear error (exit 2).
#[test]
fn a_closed_pipe_ends_quietly_and_a_full_disk_is_an_error() {
    use std::process::Stdio;
    for args in [
        &["gradcheck", "--model", "hs071"][..],
        &["solve", "--nodes", "8", "--starts", "1"][..],
    ] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_stride"))
            .args(args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("run stride");
        drop(child.stdout.take());
        let out = child.wait_with_output().expect("wait");
        let err = stderr(&out);
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert!(out.status.success(), "{args:?}: {:?} {err}", out.status);
    }
    if let Ok(full) = std::fs::File::create("/dev/full") {
        let out = Command::new(env!("CARGO_BIN_EXE_stride"))
            .args(["gradcheck", "--model", "hs071"])
            .stdout(full)
            .output()
            .expect("run stride");
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(err.contains("cannot write to standard output"), "{err}");
        assert!(!err.contains("panicked"), "{err}");
    }
}

/// The paper's own NLP at the checker's defaults: each transcription has one gradient entry on
/// which central differences settle away from the exact value (2e-4 and 6e-4 relative); the
/// checker finds the exact value approaching the FD value as the DOP853 tolerance tightens
/// and says so, and the check passes.
#[test]
fn gradcheck_explains_the_gait_models_integrator_effect() {
    for model in ["gait", "gait-single"] {
        let out = stride(&["gradcheck", "--model", model, "--no-sweep"]);
        let text = String::from_utf8_lossy(&out.stdout);
        assert_eq!(out.status.code(), Some(0), "{model}: {text}");
        assert!(text.contains("FD settles on"), "{model}: {text}");
        assert!(
            text.contains("an integrator effect, not an AD defect"),
            "{model}: {text}"
        );
        assert!(
            text.contains("PASSED (1 of the flagged entries explained above)"),
            "{model}: {text}"
        );
    }
}

/// `stride solve --sensitivity ratio,speed,step --json` adds dJ*/dr, dJ*/dV and dJ*/dD, the
/// numbers of the Rust API (`tests/app/gait_sensitivity.rs` checks those against re-solved
/// central differences); unknown names are usage errors.
#[test]
fn solve_reports_the_sensitivity_of_the_optimal_cost() {
    let out = stride(&[
        "solve",
        "--cost",
        "mcot",
        "--nodes",
        "20",
        "--starts",
        "1",
        "--sensitivity",
        "ratio,speed,step",
        "--json",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let result: serde_json::Value = serde_json::from_slice(&out.stdout).expect("valid JSON");
    let s = &result["sensitivity"];
    let (speed, step) = (s["speed"].as_f64().unwrap(), s["step"].as_f64().unwrap());
    let ratio = s["ratio"].as_f64().unwrap();
    // MCOT serial r = 2, V = 0.7, D = 0.5, N = 20: 0.16334892, 0.20532579 and 6.6600e-5
    // (central differences 0.16334891, 0.20532579 and 6.6600e-5).
    assert!((speed - 0.16334892).abs() < 1e-6, "{speed}");
    assert!((step - 0.20532579).abs() < 1e-6, "{step}");
    assert!((ratio - 6.6600e-5).abs() < 1e-8, "{ratio}");
    let out = stride(&["solve", "--nodes", "20", "--starts", "1", "--json"]);
    let result: serde_json::Value = serde_json::from_slice(&out.stdout).expect("valid JSON");
    assert!(result.get("sensitivity").is_none());
    assert_usage_error(
        &["solve", "--sensitivity", "speed,mass"],
        "unknown sensitivity parameter 'mass'",
    );
}

/// `stride design --json` prints r*, J*, dJ*/dr, where it lies and every evaluation; TCOT's
/// serial optimum lies on the interval's upper end with dJ*/dr < 0 there (the library's test,
/// `tests/app/gait_design.rs`, checks its designs against re-solves). A reversed interval is a
/// usage error naming the argument.
#[test]
fn design_reports_the_optimal_ratio_as_json() {
    let out = stride(&[
        "design", "--cost", "tcot", "--nodes", "10", "--starts", "1", "--json",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let d: serde_json::Value = serde_json::from_slice(&out.stdout).expect("valid JSON");
    assert_eq!(d["boundary"], "upper", "{d}");
    assert_eq!(d["ratio"].as_f64(), d["interval"][1].as_f64());
    assert!(d["dcost_dratio"].as_f64().unwrap() < 0.0);
    let history = d["history"].as_array().unwrap();
    // One solve per evaluation and the multi-start check at r* (no lower branch here).
    assert_eq!(history.len() as u64 + 1, d["solves"].as_u64().unwrap());
    assert_eq!(history[0]["ratio"].as_f64(), Some(2.0));
    assert_eq!(
        (d["leg"].as_str(), d["cost_kind"].as_str()),
        (Some("serial"), Some("tcot"))
    );
    assert_usage_error(
        &["design", "--ratio-min", "3", "--ratio-max", "2"],
        "--ratio-min",
    );
}
