//! `stride bench`: the runner survives a panicking and a slow problem, gives the same records
//! whatever the thread count, and the command runs a folder of Pyomo-written `.nl` files into
//! its files.

use std::process::Command;
use stride::ad::{EvalResult, SparsityPattern};
use stride::bench::{BenchOptions, BenchProblem, RunRecord, Suite, Variant, run_benchmark};
use stride::nlp::{Bounds, Nlp, ProblemInfo};

/// min (x − 1)² on x ∈ [−10, 10], whose objective panics (`panic`) or sleeps 5 ms (`slow`).
struct Hostile {
    info: ProblemInfo,
    panic: bool,
    pattern: SparsityPattern,
    hessian: SparsityPattern,
}

impl Hostile {
    fn new(name: &str, panic: bool) -> Self {
        Self {
            info: ProblemInfo {
                name: name.into(),
                variable_bounds: Bounds {
                    lower: vec![-10.0],
                    upper: vec![10.0],
                },
                constraint_bounds: Bounds {
                    lower: vec![],
                    upper: vec![],
                },
                start: vec![5.0],
                variable_names: vec!["x".into()],
                constraint_names: vec![],
            },
            panic,
            pattern: SparsityPattern::empty(0, 1),
            hessian: SparsityPattern::dense_lower(1),
        }
    }
}

impl Nlp for Hostile {
    fn info(&self) -> &ProblemInfo {
        &self.info
    }
    fn objective(&self, x: &[f64]) -> EvalResult<f64> {
        if self.panic && x[0] < 4.0 {
            panic!("planted panic");
        }
        if !self.panic {
            std::thread::sleep(std::time::Duration::from_millis(5));
        }
        Ok((x[0] - 1.0).powi(2))
    }
    fn gradient(&self, x: &[f64], g: &mut [f64]) -> EvalResult<()> {
        g[0] = 2.0 * (x[0] - 1.0);
        Ok(())
    }
    fn constraints(&self, _: &[f64], _: &mut [f64]) -> EvalResult<()> {
        Ok(())
    }
    fn jacobian_pattern(&self) -> &SparsityPattern {
        &self.pattern
    }
    fn jacobian(&self, _: &[f64], _: &mut [f64]) -> EvalResult<()> {
        Ok(())
    }
    fn hessian_pattern(&self) -> &SparsityPattern {
        &self.hessian
    }
    fn hessian(&self, _: &[f64], sigma: f64, _: &[f64], v: &mut [f64]) -> EvalResult<()> {
        // A deliberately wrong curvature keeps the solver iterating on the slow problem.
        v[0] = if self.panic { 2.0 * sigma } else { 2e6 * sigma };
        Ok(())
    }
}

struct HostileProblem {
    name: &'static str,
    panic: bool,
}

impl BenchProblem for HostileProblem {
    fn name(&self) -> String {
        self.name.into()
    }
    fn nlp(&self, _: &Variant) -> Result<Box<dyn Nlp>, String> {
        Ok(Box::new(Hostile::new(self.name, self.panic)))
    }
}

fn quiet(_: &RunRecord) {}

#[test]
fn a_panic_and_a_time_out_leave_the_rest_of_the_benchmark_intact() {
    let mut suite = Suite::named("hs").unwrap();
    suite.problems.retain(|p| p.name() == "hs071");
    suite.problems.insert(
        0,
        Box::new(HostileProblem {
            name: "panics",
            panic: true,
        }),
    );
    suite.problems.push(Box::new(HostileProblem {
        name: "slow",
        panic: false,
    }));
    let variants = [
        Variant::parse("ipm").unwrap(),
        Variant::parse("sqp").unwrap(),
    ];
    let options = BenchOptions {
        time_limit: 0.1,
        threads: 2,
        ..BenchOptions::default()
    };
    let records = run_benchmark(&suite, &variants, &options, &quiet).unwrap();
    assert_eq!(records.len(), 6);
    for r in &records {
        match r.problem.as_str() {
            "panics" => {
                assert_eq!(r.status, "panic", "{r:?}");
                assert!(r.note.contains("planted panic"), "{r:?}");
                assert!(!r.solved);
            }
            "slow" => {
                assert_eq!(r.status, "time_limit", "{r:?}");
                assert!(r.seconds < 1.0, "{r:?}");
            }
            _ => {
                assert!(r.solved, "{r:?}");
                assert!((r.objective - 17.0140173).abs() < 1e-6, "{r:?}");
            }
        }
    }
}

#[test]
fn the_records_do_not_depend_on_the_thread_count() {
    let mut suite = Suite::named("hs").unwrap();
    suite.problems.truncate(12);
    let variants: Vec<Variant> = ["ipm", "ipm-fd-central", "sqp-bfgs"]
        .iter()
        .map(|v| Variant::parse(v).unwrap())
        .collect();
    let run = |threads| {
        let options = BenchOptions {
            threads,
            ..BenchOptions::default()
        };
        let records = run_benchmark(&suite, &variants, &options, &quiet).unwrap();
        records
            .iter()
            .map(RunRecord::without_time)
            .collect::<Vec<_>>()
    };
    let (one, two) = (run(1), run(2));
    assert_eq!(one.len(), 36);
    for (a, b) in one.iter().zip(&two) {
        // Bit for bit: NaN fields compare by their bits.
        assert_eq!(format!("{a:?}"), format!("{b:?}"));
    }
}

#[test]
fn the_command_benchmarks_a_folder_of_nl_files() {
    let out = std::env::temp_dir().join(format!("stride-bench-nl-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/ampl");
    let run = |extra: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_stride"))
            .args([
                "bench",
                "--suite",
                &format!("nl:{dir}"),
                "--variants",
                "ipm,sqp",
            ])
            .args(["--out", out.to_str().unwrap()])
            .args(extra)
            .output()
            .unwrap()
    };
    let first = run(&[]);
    let stdout = String::from_utf8_lossy(&first.stdout);
    assert!(
        first.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&first.stderr)
    );
    let nl_files = std::fs::read_dir(dir)
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .path()
                .extension()
                .is_some_and(|x| x == "nl")
        })
        .count();
    let csv = std::fs::read_to_string(out.join("runs.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 2 * nl_files, "{csv}");
    let records: Vec<RunRecord> =
        serde_json::from_str(&std::fs::read_to_string(out.join("runs.json")).unwrap()).unwrap();
    // The folder's columns with too few trays or too little vapour have no feasible point.
    let infeasible = |r: &&RunRecord| r.problem.starts_with("column") && r.problem != "column30";
    let ipm = || records.iter().filter(|r| r.variant == "ipm");
    assert_eq!(ipm().filter(infeasible).count(), 4, "{stdout}");
    assert!(
        ipm()
            .filter(infeasible)
            .all(|r| r.status == "local_infeasibility"),
        "{stdout}"
    );
    let solved = ipm().filter(|r| r.solved).count();
    assert!(solved >= nl_files - 1 - 4, "{stdout}");
    assert!(
        records.iter().all(|r| !r.claimed || r.solved),
        "a false claim: {stdout}"
    );
    let summary = std::fs::read_to_string(out.join("summary.md")).unwrap();
    assert!(summary.contains("| ipm | sqp |"), "{summary}");
    for figure in ["profiles.svg", "profiles.png"] {
        assert!(std::fs::metadata(out.join(figure)).unwrap().len() > 1000);
    }
    // The results are not replaced without --overwrite.
    let again = run(&[]);
    assert_eq!(again.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&again.stderr).contains("--overwrite"));
    // Comparing the run with itself: no regressions.
    let compared = out.join("compare");
    let json = out.join("runs.json");
    let cmp = Command::new(env!("CARGO_BIN_EXE_stride"))
        .args([
            "bench",
            "--compare",
            json.to_str().unwrap(),
            json.to_str().unwrap(),
        ])
        .args(["--out", compared.to_str().unwrap()])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&cmp.stdout);
    assert!(
        cmp.status.success() && text.contains("0 regressions"),
        "{text}"
    );
    let _ = std::fs::remove_dir_all(&out);
}
