//! `stride sweep`: JSON lines with the `stride solve --json` fields, resumable (also after a
//! cut-off last line), shards that merge to the unsharded result, the same lines whatever the
//! thread count, and clear errors for bad input.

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

fn sweep(out: &Path, extra: &[&str]) -> Output {
    let mut args: Vec<&str> = STUDY.to_vec();
    args.extend(["--out", out.to_str().unwrap()]);
    args.extend(extra);
    let run = stride(&args);
    assert!(run.status.success(), "{args:?} failed: {}", stderr(&run));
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
