//! `stride sweep`: JSON lines with the `stride solve --json` fields, resumable (also after a
//! cut-off last line) only with the settings the file was solved with, failed cases recorded
//! and retryable, one writer per file, shards that merge to the unsharded result (conflicts
//! listed), the same lines whatever the thread count, and clear errors for bad input.

use serde_json::Value;
use std::path::{Path, PathBuf};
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

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("stride-sweep-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Two legs × two speeds (0.6 listed twice, solved once), small and quick.
const STUDY: &[&str] = &[
    "sweep",
    "--legs",
    "serial,symmetric",
    "--speeds",
    "0.6:0.7:0.1,0.6",
    "--nodes",
    "10",
    "--starts",
    "1",
];

/// The study into `out`, which must succeed.
fn sweep(out: &Path, extra: &[&str]) -> Output {
    let run = run_in(out, extra);
    assert!(run.status.success(), "{extra:?} failed: {}", stderr(&run));
    run
}

/// The lines of a results file, without the timing field.
fn lines(path: &Path) -> Vec<Value> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|l| {
            let mut v: Value = serde_json::from_str(l).unwrap();
            v.as_object_mut().unwrap().remove("solve_seconds");
            v
        })
        .collect()
}

fn sorted(mut v: Vec<Value>) -> Vec<Value> {
    v.sort_by_key(|a| a.to_string());
    v
}

#[test]
fn sweep_writes_one_line_per_case_and_resumes() {
    let dir = scratch("resume");
    let out = dir.join("study.jsonl");
    sweep(&out, &[]);
    let first = lines(&out);
    assert_eq!(first.len(), 4);
    for v in &first {
        for field in [
            "leg",
            "ratio",
            "speed",
            "step",
            "cost_kind",
            "nodes",
            "lmin",
            "cost",
            "status",
            "iterations",
            "solve_seconds",
            "peak_torque",
            "max_violation",
            "x",
        ] {
            if field != "solve_seconds" {
                assert!(v.get(field).is_some(), "missing {field} in {v}");
            }
        }
        assert_eq!(v["status"], "optimal");
        assert!(v["cost"].as_f64().unwrap() > 0.0);
    }
    let speeds: Vec<f64> = first.iter().map(|v| v["speed"].as_f64().unwrap()).collect();
    assert_eq!(speeds, vec![0.6, 0.7, 0.6, 0.7]);

    // A second run finds every case and leaves the file as it was.
    let before = std::fs::read(&out).unwrap();
    let again = sweep(&out, &[]);
    assert!(
        stderr(&again).contains("0 solved now"),
        "{}",
        stderr(&again)
    );
    assert_eq!(std::fs::read(&out).unwrap(), before);

    // An interrupted run leaves half a line: it is cut off and that case solved again, to the
    // same bits.
    let text = String::from_utf8(before.clone()).unwrap();
    let keep = text.len() - text.lines().last().unwrap().len() / 2 - 1;
    std::fs::write(&out, &text[..keep]).unwrap();
    let resumed = sweep(&out, &[]);
    assert!(
        stderr(&resumed).contains("cut-off last line"),
        "{}",
        stderr(&resumed)
    );
    assert!(
        stderr(&resumed).contains("1 solved now"),
        "{}",
        stderr(&resumed)
    );
    assert_eq!(lines(&out), first);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn shards_merge_to_the_whole_sweep_whatever_the_threads() {
    let dir = scratch("shards");
    let whole = dir.join("whole.jsonl");
    sweep(&whole, &["--threads", "1"]);
    let (a, b) = (dir.join("a.jsonl"), dir.join("b.jsonl"));
    sweep(&a, &["--shard", "1/2", "--threads", "2"]);
    sweep(&b, &["--shard", "2/2", "--threads", "2"]);
    assert_eq!(lines(&a).len(), 2);
    assert_eq!(lines(&b).len(), 2);
    let merged = dir.join("merged.jsonl");
    let args = [
        "sweep",
        "--merge",
        "--out",
        merged.to_str().unwrap(),
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        a.to_str().unwrap(),
    ];
    let run = stride(&args);
    assert!(run.status.success(), "{}", stderr(&run));
    assert!(
        stderr(&run).contains("2 duplicate lines dropped"),
        "{}",
        stderr(&run)
    );
    assert_eq!(sorted(lines(&merged)), sorted(lines(&whole)));

    // Merging never overwrites a file.
    let run = stride(&args);
    assert_ne!(run.status.code(), Some(0));
    assert!(stderr(&run).contains("exists already"), "{}", stderr(&run));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_input_is_named_and_leaves_the_results_alone() {
    let dir = scratch("bad");
    let out = dir.join("r.jsonl");
    let out_s = out.to_str().unwrap();
    let expect = |args: &[&str], needle: &str| {
        let run = stride(args);
        assert_eq!(run.status.code(), Some(2), "{args:?}: {}", stderr(&run));
        assert!(stderr(&run).contains(needle), "{args:?}: {}", stderr(&run));
        assert!(!stderr(&run).contains("panicked"));
    };
    expect(&["sweep", "--out", out_s, "--shard", "3/2"], "--shard");
    expect(
        &["sweep", "--out", out_s, "--legs", "serial,wobbly"],
        "wobbly",
    );
    expect(
        &["sweep", "--out", out_s, "--speeds", "0.5:0.1:0.1"],
        "--speeds",
    );
    expect(&["sweep", "--out", out_s, "--ratios", "2,-1"], "r = -1");
    expect(&["sweep", "--out", out_s, "--costs", "speed"], "--costs");
    expect(&["sweep", "--out", out_s, "--merge"], "--merge");
    let garbage = "{\"leg\": \"serial\"}\nnot json\n";
    std::fs::write(&out, garbage).unwrap();
    expect(&["sweep", "--out", out_s, "--nodes", "10"], "r.jsonl:1");
    assert_eq!(std::fs::read_to_string(&out).unwrap(), garbage);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The study into `out`, whatever its outcome.
fn run_in(out: &Path, extra: &[&str]) -> Output {
    let mut args: Vec<&str> = STUDY.to_vec();
    args.extend(["--out", out.to_str().unwrap()]);
    args.extend(extra);
    stride(&args)
}

#[test]
fn resuming_with_other_settings_is_refused_unless_asked_to_solve_again() {
    let dir = scratch("settings");
    let out = dir.join("s.jsonl");
    sweep(&out, &[]);
    let before = std::fs::read(&out).unwrap();
    let starts_2: Vec<&str> = STUDY
        .iter()
        .map(|a| if *a == "1" { "2" } else { a })
        .chain(["--out", out.to_str().unwrap()])
        .collect();
    let run = stride(&starts_2);
    assert_eq!(run.status.code(), Some(2), "--starts 2: {}", stderr(&run));
    assert!(stderr(&run).contains("\"starts\":1"), "{}", stderr(&run));
    for changed in [
        &["--option", "mu_strategy=adaptive"][..],
        &["--option", "tol=1e-7"][..],
    ] {
        let run = run_in(&out, changed);
        assert_eq!(run.status.code(), Some(2), "{changed:?}: {}", stderr(&run));
        let text = stderr(&run);
        assert!(
            text.contains("4 of these cases solved with other settings")
                && text.contains("--resolve-changed"),
            "{changed:?}: {text}"
        );
        assert_eq!(std::fs::read(&out).unwrap(), before, "{changed:?}");
    }
    // Asked to, the run solves the four again; the new lines supersede the old ones.
    let adaptive = ["--option", "mu_strategy=adaptive"];
    let run = run_in(&out, &[&adaptive[..], &["--resolve-changed"]].concat());
    assert!(run.status.success(), "{}", stderr(&run));
    assert!(stderr(&run).contains("4 solved now"), "{}", stderr(&run));
    assert_eq!(lines(&out).len(), 8);
    let again = run_in(&out, &adaptive);
    assert!(again.status.success(), "{}", stderr(&again));
    assert!(
        stderr(&again).contains("0 solved now"),
        "{}",
        stderr(&again)
    );
    // and now the old settings are the changed ones.
    assert_eq!(run_in(&out, &[]).status.code(), Some(2));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn failed_cases_are_recorded_counted_and_retried() {
    let dir = scratch("failed");
    let out = dir.join("f.jsonl");
    let capped = ["--option", "max_iter=3"];
    let run = run_in(&out, &capped);
    assert_eq!(run.status.code(), Some(1), "{}", stderr(&run));
    assert!(
        stderr(&run).contains("4 solved now (4 failed)"),
        "{}",
        stderr(&run)
    );
    for v in lines(&out) {
        assert_eq!(v["status"], "max_iterations", "{v}");
    }
    // A rerun does not hide them: they are held as failures, and the exit code says so.
    let rerun = run_in(&out, &capped);
    assert_eq!(rerun.status.code(), Some(1), "{}", stderr(&rerun));
    let text = stderr(&rerun);
    assert!(
        text.contains("4 were already in") && text.contains("(4 of them failed)"),
        "{text}"
    );
    assert!(text.contains("--retry-failed"), "{text}");
    // --retry-failed solves them again (with the same cap they fail again).
    let retry = run_in(&out, &[&capped[..], &["--retry-failed"]].concat());
    assert_eq!(retry.status.code(), Some(1), "{}", stderr(&retry));
    assert!(
        stderr(&retry).contains("4 solved now (4 failed)"),
        "{}",
        stderr(&retry)
    );
    assert_eq!(lines(&out).len(), 8);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_second_writer_and_non_files_are_refused_before_any_work() {
    let dir = scratch("lock");
    let out = dir.join("l.jsonl");
    let held = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(&out)
        .unwrap();
    held.lock().unwrap();
    let run = run_in(&out, &[]);
    assert_eq!(run.status.code(), Some(2), "{}", stderr(&run));
    assert!(
        stderr(&run).contains("in use by another stride sweep"),
        "{}",
        stderr(&run)
    );
    assert_eq!(std::fs::read(&out).unwrap(), b"");
    held.unlock().unwrap();
    drop(held);
    assert!(run_in(&out, &[]).status.success());
    for device in ["/dev/null", "/dev/full"] {
        let run = run_in(Path::new(device), &[]);
        assert_eq!(run.status.code(), Some(2), "{device}: {}", stderr(&run));
        assert!(
            stderr(&run).contains("not a regular file"),
            "{device}: {}",
            stderr(&run)
        );
    }
    // A pipe as --out (here /dev/stdout, captured by the test) is refused too, at once.
    let run = run_in(Path::new("/dev/stdout"), &[]);
    assert_eq!(run.status.code(), Some(2), "{}", stderr(&run));
    assert!(run.stdout.is_empty());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn merging_shards_with_different_results_lists_the_conflicts() {
    let dir = scratch("conflicts");
    let (a, b) = (dir.join("a.jsonl"), dir.join("b.jsonl"));
    sweep(&a, &[]);
    let capped = run_in(&b, &["--option", "max_iter=3"]);
    assert_eq!(capped.status.code(), Some(1));
    let merged = dir.join("m.jsonl");
    let merge = |extra: &[&str]| {
        let mut args = vec!["sweep", "--merge", "--out", merged.to_str().unwrap()];
        args.extend(extra);
        args.extend([a.to_str().unwrap(), b.to_str().unwrap()]);
        stride(&args)
    };
    let run = merge(&[]);
    assert_eq!(run.status.code(), Some(2), "{}", stderr(&run));
    let text = stderr(&run);
    assert!(text.contains("different results for 4 cases"), "{text}");
    assert!(
        text.contains("(optimal) in") && text.contains("(max_iterations) in"),
        "{text}"
    );
    assert!(!merged.exists());
    for (prefer, status) in [("first", "optimal"), ("last", "max_iterations")] {
        let run = merge(&["--prefer", prefer]);
        assert!(run.status.success(), "{prefer}: {}", stderr(&run));
        assert!(
            stderr(&run).contains("4 conflicts resolved"),
            "{}",
            stderr(&run)
        );
        for v in lines(&merged) {
            assert_eq!(v["status"], status, "{prefer}: {v}");
        }
        std::fs::remove_file(&merged).unwrap();
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn only_complete_valid_results_count_as_solved() {
    let dir = scratch("valid");
    let out = dir.join("v.jsonl");
    sweep(&out, &[]);
    let good = std::fs::read_to_string(&out).unwrap();
    let first = good.lines().next().unwrap();
    let mut v: Value = serde_json::from_str(first).unwrap();
    v["cost"] = "abc".into();
    let key_only: Value = [
        "leg",
        "ratio",
        "speed",
        "step",
        "cost_kind",
        "nodes",
        "lmin",
        "transcription",
    ]
    .iter()
    .map(|k| (k.to_string(), v[*k].clone()))
    .collect::<serde_json::Map<_, _>>()
    .into();
    for (bad, needle) in [
        (v.to_string(), "'cost'"),
        (key_only.to_string(), "'status'"),
    ] {
        let text = format!("{good}{bad}\n");
        std::fs::write(&out, &text).unwrap();
        let run = run_in(&out, &[]);
        assert_eq!(run.status.code(), Some(2), "{bad}: {}", stderr(&run));
        assert!(
            stderr(&run).contains("v.jsonl:5") && stderr(&run).contains(needle),
            "{}",
            stderr(&run)
        );
        assert_eq!(std::fs::read_to_string(&out).unwrap(), text);
    }
    // A last line without its newline that is not the beginning of a result is not deleted.
    let text = format!("{good}not a result");
    std::fs::write(&out, &text).unwrap();
    let run = run_in(&out, &[]);
    assert_eq!(run.status.code(), Some(2), "{}", stderr(&run));
    assert!(stderr(&run).contains("v.jsonl:5"), "{}", stderr(&run));
    assert_eq!(std::fs::read_to_string(&out).unwrap(), text);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `--sensitivity speed,step` records dJ*/dV and dJ*/dD per case, the numbers of
/// `stride solve --sensitivity` (which `tests/app/gait_sensitivity.rs` checks against
/// re-solved central differences); the request is part of the recorded settings, so a file
/// without it is not resumed as one with it.
#[test]
fn a_sweep_records_the_sensitivity_of_each_optimum() {
    let dir = scratch("sensitivity");
    let out = dir.join("results.jsonl");
    let path = out.to_str().unwrap();
    let case = [
        "--speeds", "0.7", "--costs", "mcot", "--nodes", "20", "--starts", "1",
    ];
    let with = [
        &["sweep", "--out", path][..],
        &case,
        &["--sensitivity", "speed,step"],
    ]
    .concat();
    let run = stride(&with);
    assert!(run.status.success(), "{}", stderr(&run));
    let line = &lines(&out)[0];
    let solve = stride(&[
        "solve",
        "--json",
        "--sensitivity",
        "speed,step",
        "--speed",
        "0.7",
        "--cost",
        "mcot",
        "--nodes",
        "20",
        "--starts",
        "1",
    ]);
    let solved: Value = serde_json::from_slice(&solve.stdout).unwrap();
    assert_eq!(line["sensitivity"], solved["sensitivity"], "{line}");
    assert!(line["sensitivity"]["speed"].as_f64().unwrap() > 0.0);
    let without = stride(&[&["sweep", "--out", path][..], &case].concat());
    assert_eq!(without.status.code(), Some(2), "{}", stderr(&without));
    assert!(
        stderr(&without).contains("other settings"),
        "{}",
        stderr(&without)
    );
}
