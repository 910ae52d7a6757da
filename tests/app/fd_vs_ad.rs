//! `stride paper --fd-vs-ad --quick` end to end: the study's numbers are computed, not typed.
//! The FD errors follow the theory (O(h) and O(h²) truncation, the forward error's minimum
//! predicted from the AD Hessian and the measured noise), AD's own error falls with the
//! integration tolerance, and the AD solve's optimum is `stride solve`'s.

use serde_json::Value;
use std::path::Path;
use std::process::Command;

fn stride(args: &[&str], out: Option<&Path>) -> std::process::Output {
    let mut command = Command::new(env!("CARGO_BIN_EXE_stride"));
    command.args(args);
    if let Some(out) = out {
        command.arg("--out").arg(out);
    }
    let output = command.output().expect("stride runs");
    assert!(
        output.status.success(),
        "stride {args:?} failed: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    output
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or(f64::NAN)
}

/// The error of `scheme`/`quantity` at relative step h in a sweep.
fn at(run: &Value, h: f64, scheme: &str, quantity: &str) -> f64 {
    run["sweep"]
        .as_array()
        .expect("a sweep")
        .iter()
        .find(|s| (num(&s["h"]) / h - 1.0).abs() < 1e-9)
        .map(|s| num(&s[scheme][quantity]))
        .unwrap_or_else(|| panic!("no step {h}"))
}

fn run_named<'a>(runs: &'a [Value], point: &str, label: &str) -> &'a Value {
    runs.iter()
        .find(|r| r["point"] == point && r["label"] == label)
        .unwrap_or_else(|| panic!("no accuracy run {point} {label}"))
}

#[test]
fn the_quick_fd_vs_ad_study_is_computed_and_agrees_with_stride_solve() {
    let out = std::env::temp_dir().join(format!("stride-fd-vs-ad-{}", std::process::id()));
    stride(
        &["paper", "--fd-vs-ad", "--quick", "--threads", "2"],
        Some(&out),
    );
    for file in [
        "fd-vs-ad.md",
        "results/fd_vs_ad.json",
        "figures/fd_vs_ad_accuracy_tcot-serial-single-N20.svg",
        "figures/fd_vs_ad_accuracy_tcot-serial-single-N20.png",
        "figures/fd_vs_ad_cost.svg",
        "figures/fd_vs_ad_profiles.png",
    ] {
        let path = out.join(file);
        let size = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
        assert!(size > 500, "{} missing or empty", path.display());
    }
    let json = std::fs::read_to_string(out.join("results/fd_vs_ad.json")).expect("the JSON");
    let study: Value = serde_json::from_str(&json).expect("valid JSON");
    let runs = study["accuracy"].as_array().expect("accuracy runs");
    assert_eq!(runs.len(), 6, "2 points × 3 integrations");

    for r in runs {
        let what = format!("{} {}", r["point"], r["label"]);
        // Truncation: the Jacobian's forward error falls as h, the central one as h², while
        // the steps are large (1e-2 to 1e-4, well above the noise).
        let forward = at(r, 1e-3, "forward", "jacobian") / at(r, 1e-4, "forward", "jacobian");
        let central = at(r, 1e-3, "central", "jacobian") / at(r, 1e-4, "central", "jacobian");
        assert!(
            (5.0..20.0).contains(&forward),
            "{what}: forward ratio {forward}"
        );
        assert!(
            (50.0..200.0).contains(&central),
            "{what}: central ratio {central}"
        );
        // The best forward gradient error against the theory's (AD curvature + measured noise)
        // where f is smooth (RK4) or the point is the optimum.
        let smooth = r["label"].as_str().is_some_and(|l| l.starts_with("RK4"));
        if smooth || r["point"] == "optimum" {
            let ratio = num(&r["best_forward_gradient"]["error"])
                / num(&r["predicted_best_forward_gradient"]["error"]);
            assert!(
                (0.2..=3.0).contains(&ratio),
                "{what}: observed/predicted {ratio}"
            );
            assert_eq!(r["explained"], true, "{what}");
        }
    }
    // AD inherits the integration error, and it falls with the tolerance.
    let loose = num(&run_named(runs, "optimum", "DOP853 1e-6")["ad_error"]["gradient"]);
    let tight = num(&run_named(runs, "optimum", "DOP853 1e-12")["ad_error"]["gradient"]);
    assert!(
        tight < 1e-6 && loose > 1e3 * tight,
        "AD errors {loose} / {tight}"
    );

    // The AD solve of the study is `stride solve`'s.
    let ipm = study["solves"]
        .as_array()
        .expect("solves")
        .iter()
        .find(|s| s["variant"] == "ipm")
        .expect("the ipm run");
    assert_eq!(ipm["solved"], true);
    let solve = stride(
        &[
            "solve",
            "--cost",
            "tcot",
            "--nodes",
            "20",
            "--transcription",
            "single",
            "--starts",
            "1",
            "--json",
        ],
        None,
    );
    let solved: Value = serde_json::from_slice(&solve.stdout).expect("solve --json");
    let (a, b) = (num(&ipm["objective"]), num(&solved["cost"]));
    assert!(
        (a - b).abs() <= 1e-12 * b.abs(),
        "study {a} vs stride solve {b}"
    );
    let _ = std::fs::remove_dir_all(&out);
}
