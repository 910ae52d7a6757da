//! Ctrl-C (SIGINT) in `stride solve`, `sweep` and `paper`: the run stops at an iteration
//! boundary, says so, keeps what it has (the best point; the complete lines; no empty
//! folders) and exits with status 130.

use std::path::Path;
use std::process::{Child, Command, Output, Stdio};
use std::time::Duration;

fn spawn(args: &[&str]) -> Child {
    Command::new(env!("CARGO_BIN_EXE_stride"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run stride")
}

/// Sends SIGINT after `after` and collects the output.
fn interrupt(child: Child, after: Duration) -> Output {
    std::thread::sleep(after);
    let sent = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .expect("run kill");
    assert!(sent.success());
    child.wait_with_output().expect("wait for stride")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// A solve of a few seconds: MCOT by single shooting, N = 80, eight starts.
const LONG_SOLVE: &[&str] = &[
    "--cost",
    "mcot",
    "--nodes",
    "80",
    "--transcription",
    "single",
    "--starts",
    "8",
];

#[test]
fn ctrl_c_stops_a_solve_with_its_best_point_and_status_130() {
    let args: Vec<&str> = ["solve"].iter().chain(LONG_SOLVE).copied().collect();
    let out = interrupt(spawn(&args), Duration::from_millis(800));
    let (stdout, stderr) = (text(&out.stdout), text(&out.stderr));
    assert_eq!(out.status.code(), Some(130), "{stderr}");
    assert!(stderr.contains("interrupted (Ctrl-C)"), "{stderr}");
    assert!(stderr.contains("best point found so far"), "{stderr}");
    // The summary of the best point is printed, node table included.
    assert!(
        stdout.contains("mcot =") && stdout.contains("node"),
        "{stdout}"
    );
    assert!(!stderr.contains("panicked"));
}

#[test]
fn ctrl_c_stops_a_sweep_keeping_only_complete_lines() {
    let dir = std::env::temp_dir().join(format!("stride-interrupt-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let out_file = dir.join("s.jsonl");
    let mut args: Vec<&str> = vec!["sweep", "--speeds", "0.5,0.6,0.7,0.8,0.9", "--threads", "1"];
    args.extend([
        "--costs",
        "mcot",
        "--nodes",
        "80",
        "--transcription",
        "single",
    ]);
    args.extend(["--starts", "8", "--out", out_file.to_str().unwrap()]);
    let out = interrupt(spawn(&args), Duration::from_millis(800));
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{stderr}");
    assert!(stderr.contains("the same command resumes"), "{stderr}");
    let written = std::fs::read_to_string(&out_file).unwrap();
    for line in written.lines() {
        let v: serde_json::Value = serde_json::from_str(line).unwrap();
        assert_eq!(v["status"], "optimal", "{line}");
    }
    assert!(written.lines().count() < 5, "nothing was interrupted");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn ctrl_c_during_the_paper_study_leaves_no_empty_folders() {
    let dir = std::env::temp_dir().join(format!("stride-interrupt-paper-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out_dir = dir.join("out");
    let out = interrupt(
        spawn(&["paper", "--quick", "--out", out_dir.to_str().unwrap()]),
        Duration::from_millis(800),
    );
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{stderr}");
    assert!(stderr.contains("no results were written"), "{stderr}");
    assert!(
        !Path::new(&dir).exists(),
        "{} was left behind",
        dir.display()
    );
}

#[test]
fn ctrl_c_during_the_fd_vs_ad_study_writes_no_report() {
    let dir = std::env::temp_dir().join(format!("stride-interrupt-fdad-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out_dir = dir.join("out");
    let args = [
        "paper",
        "--fd-vs-ad",
        "--quick",
        "--out",
        out_dir.to_str().unwrap(),
    ];
    let out = interrupt(spawn(&args), Duration::from_millis(800));
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{stderr}");
    assert!(stderr.contains("no report was written"), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(
        !Path::new(&dir).exists(),
        "{} was left behind",
        dir.display()
    );
}
