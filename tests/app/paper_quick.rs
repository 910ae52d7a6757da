//! `stride paper --quick` end to end: every output is written, the headline numbers sit where
//! the committed full run (`paper/results/results.json`, N = 40) put them, the closed-form
//! ratio holds, and the results do not depend on the number of threads.

use serde_json::Value;
use std::path::Path;
use std::process::Command;

fn run_quick(out: &Path, threads: usize) {
    let status = Command::new(env!("CARGO_BIN_EXE_stride"))
        .args([
            "paper",
            "--quick",
            "--threads",
            &threads.to_string(),
            "--out",
        ])
        .arg(out)
        .status()
        .expect("stride runs");
    assert!(status.success(), "stride paper --quick failed: {status}");
}

fn cases(path: &Path) -> Vec<Value> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str::<Vec<Value>>(&text).expect("results.json is a list")
}

fn cost(cases: &[Value], kind: &str, leg: &str, ratio: f64, speed: f64) -> f64 {
    cases
        .iter()
        .find(|c| {
            c["cost_kind"] == kind
                && c["leg"] == leg
                && c["ratio"].as_f64() == Some(ratio)
                && c["speed"].as_f64() == Some(speed)
        })
        .and_then(|c| c["cost"].as_f64())
        .unwrap_or_else(|| panic!("no {kind} {leg} r = {ratio} V = {speed}"))
}

/// Everything but the wall times, which are the only non-deterministic fields.
fn without_times(mut cases: Vec<Value>) -> Vec<Value> {
    for c in &mut cases {
        if let Some(o) = c.as_object_mut() {
            o.remove("solve_seconds");
        }
    }
    cases
}

#[test]
fn quick_paper_run_writes_everything_and_matches_the_full_run() {
    let root = std::env::temp_dir().join(format!("stride-paper-quick-{}", std::process::id()));
    let (one, two) = (root.join("one"), root.join("two"));
    run_quick(&one, 1);
    run_quick(&two, 2);

    for fig in [
        "fig3_mcot_gait",
        "fig4_mcot_torques",
        "fig5_mcot_vs_speed",
        "fig6_tcot_gait",
        "fig7_tcot_vs_speed",
        "fig8_tcot_torque_power",
    ] {
        for ext in ["svg", "png"] {
            let p = one.join("figures").join(format!("{fig}.{ext}"));
            let len = std::fs::metadata(&p).map(|m| m.len()).unwrap_or(0);
            assert!(len > 1000, "{} missing or empty", p.display());
        }
    }
    let report = std::fs::read_to_string(one.join("README.md")).expect("report");
    for heading in [
        "The paper's numbers and ours",
        "erratum",
        "Closed forms",
        "Conclusion",
    ] {
        assert!(report.contains(heading), "report lacks '{heading}'");
    }
    assert!(one.join("results/cases.csv").exists());

    let quick = cases(&one.join("results/results.json"));
    assert_eq!(
        quick.len(),
        48,
        "4 legs x 3 speeds MCOT + 4 legs x 3 ratios x 3 speeds TCOT"
    );
    assert!(
        quick
            .iter()
            .all(|c| c["status"] == "optimal" || c["status"] == "acceptable")
    );

    // Same bits whatever the thread count.
    assert_eq!(
        without_times(quick.clone()),
        without_times(cases(&two.join("results/results.json")))
    );

    // Closed form: a radial force gives the consistent parallel leg exactly twice the serial
    // ΓᵀΓ for the exact kinematics, so the optima differ by a factor 2 up to the ε_acos = 1e-4
    // smoothing, which acts at full extension at both ends of the step (measured 2.0009,
    // 2.0012, 2.0035 at r = 1, 2, 4) — far from the paper's 2.5–30.
    for r in [1.0, 2.0, 4.0] {
        let q = cost(&quick, "tcot", "parallel", r, 0.7) / cost(&quick, "tcot", "serial", r, 0.7);
        assert!(
            (q - 2.0).abs() < 1e-2,
            "parallel/serial TCOT at r = {r}: {q}"
        );
    }

    // The headline numbers: N = 20 against the committed N = 40 run. The discretisation moves
    // them by < 1.5% (MCOT 0.0832 vs 0.0827, TCOT 0.00521 vs 0.00517), so 2% can fail.
    let full = cases(&Path::new(env!("CARGO_MANIFEST_DIR")).join("paper/results/results.json"));
    for (kind, leg, r) in [
        ("mcot", "serial", 2.0),
        ("mcot", "symmetric", 2.0),
        ("tcot", "serial", 1.0),
        ("tcot", "serial", 2.0),
        ("tcot", "serial", 4.0),
        ("tcot", "symmetric", 2.0),
        ("tcot", "parallel-as-printed", 2.0),
    ] {
        let (q, f) = (
            cost(&quick, kind, leg, r, 0.7),
            cost(&full, kind, leg, r, 0.7),
        );
        assert!(
            (q - f).abs() <= 0.02 * f,
            "{kind} {leg} r = {r}: quick {q} vs full {f}"
        );
    }
    let mcot = cost(&quick, "mcot", "serial", 2.0, 0.7);
    assert!(
        (mcot - 0.0823).abs() <= 0.02 * 0.0823,
        "MCOT {mcot} vs the paper's 0.0823"
    );
    let _ = std::fs::remove_dir_all(&root);
}
