//! The AMPL calling convention end to end with the `stride` binary: `stride stub -AMPL` writes
//! `stub.sol` (also on failure, with a failure code), options arrive from `stride_options` and
//! `key=value` arguments, `stride -=` lists them, `stride ampl FILE.nl` prints the solution.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/ampl")
        .join(name)
}

/// A fresh directory holding a copy of fixture `name` as `stub.nl`.
fn workdir(test: &str, name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("stride-ampl-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(fixture(&format!("{name}.nl")), dir.join("stub.nl")).unwrap();
    dir
}

fn stride(dir: &Path, args: &[&str], env: Option<&str>) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_stride"));
    c.current_dir(dir).args(args).env_remove("stride_options");
    if let Some(e) = env {
        c.env("stride_options", e);
    }
    c.output().expect("run stride")
}

/// The parts of a `.sol` file.
#[derive(Debug)]
struct Sol {
    message: String,
    options: Vec<i64>,
    duals: Vec<f64>,
    primals: Vec<f64>,
    code: i32,
    suffix_lines: Vec<String>,
}

fn read_sol(path: &Path) -> Sol {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let mut message = String::new();
    for l in lines.by_ref() {
        if l == "Options" {
            break;
        }
        message.push_str(l);
        message.push('\n');
    }
    let mut int = || lines.next().unwrap().trim().parse::<i64>().unwrap();
    let n = int() as usize;
    let options: Vec<i64> = (0..n).map(|_| int()).collect();
    let (_ncon, ndual, _nvar, nprimal) = (int(), int() as usize, int(), int() as usize);
    let mut num = || lines.next().unwrap().trim().parse::<f64>().unwrap();
    let duals = (0..ndual).map(|_| num()).collect();
    let primals = (0..nprimal).map(|_| num()).collect();
    let objno: Vec<&str> = lines.next().unwrap().split_whitespace().collect();
    assert_eq!(objno[0], "objno");
    assert_eq!(objno[1], "0");
    Sol {
        message,
        options,
        duals,
        primals,
        code: objno[2].parse().unwrap(),
        suffix_lines: lines.map(str::to_string).collect(),
    }
}

const HS071_X: [f64; 4] = [1.0, 4.74299963, 3.82114998, 1.37940829];

#[test]
fn stub_ampl_writes_the_solution() {
    let dir = workdir("stub", "hs071");
    for stub in ["stub", "stub.nl"] {
        let _ = std::fs::remove_file(dir.join("stub.sol"));
        let out = stride(&dir, &[stub, "-AMPL"], None);
        let log = String::from_utf8_lossy(&out.stdout);
        assert_eq!(out.status.code(), Some(0), "{log}");
        assert!(log.contains("iter"), "{log}");
        let sol = read_sol(&dir.join("stub.sol"));
        assert_eq!(sol.code, 0);
        assert!(
            sol.message.contains("Optimal Solution Found"),
            "{}",
            sol.message
        );
        assert_eq!(sol.options, vec![1, 1, 0]);
        for (x, r) in sol.primals.iter().zip(HS071_X) {
            assert!((x - r).abs() < 1e-7, "{x} vs {r}");
        }
        // AMPL's convention: dual = ∂f*/∂(rhs). Raising the product bound 25 raises f*, and the
        // sphere's multiplier is negative (IPOPT's λ = (−0.5522, 0.1615), negated).
        assert!((sol.duals[0] - 0.55229366).abs() < 1e-6, "{:?}", sol.duals);
        assert!((sol.duals[1] + 0.16146856).abs() < 1e-6, "{:?}", sol.duals);
        // x0 sits on its lower bound: its bound multiplier is returned as a suffix.
        assert!(
            sol.suffix_lines.iter().any(|l| l == "ipopt_zL_out"),
            "{:?}",
            sol.suffix_lines
        );
    }
}

#[test]
fn options_reach_the_solver_from_the_environment_and_the_arguments() {
    let dir = workdir("options", "hs071");
    let out = stride(&dir, &["stub", "-AMPL"], Some("max_iter=2 print_level=0"));
    assert_eq!(out.status.code(), Some(0));
    assert!(!String::from_utf8_lossy(&out.stdout).contains("iter    objective"));
    let sol = read_sol(&dir.join("stub.sol"));
    assert_eq!(sol.code, 400, "{}", sol.message);
    assert!(sol.message.contains("Maximum Number of Iterations"));
    assert_eq!(sol.primals.len(), 4);
    // Arguments override the environment; synonyms work.
    let out = stride(
        &dir,
        &["stub", "-AMPL", "maxit=3000", "outlev=0"],
        Some("max_iter=2"),
    );
    assert_eq!(out.status.code(), Some(0));
    assert_eq!(read_sol(&dir.join("stub.sol")).code, 0);
    // `key value` pairs in the environment, as AMPL's `option stride_options` allows.
    let out = stride(&dir, &["stub", "-AMPL"], Some("max_iter 1 mu_init 1e-2"));
    assert_eq!(out.status.code(), Some(0));
    assert_eq!(read_sol(&dir.join("stub.sol")).code, 400);
    // An options file in the working directory, overridden by the environment.
    std::fs::write(dir.join("stride.opt"), "max_iter 1\n").unwrap();
    let out = stride(&dir, &["stub", "-AMPL", "print_level=0"], None);
    assert_eq!(out.status.code(), Some(0));
    assert_eq!(read_sol(&dir.join("stub.sol")).code, 400);
    let out = stride(
        &dir,
        &["stub", "-AMPL", "print_level=0"],
        Some("max_iter=100"),
    );
    assert_eq!(out.status.code(), Some(0));
    assert_eq!(read_sol(&dir.join("stub.sol")).code, 0);
}

#[test]
fn bad_options_and_bad_files_still_write_a_sol_with_a_failure_code() {
    let dir = workdir("bad", "hs071");
    let out = stride(&dir, &["stub", "-AMPL", "bogus=1"], None);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("unknown option 'bogus'"), "{err}");
    assert!(!err.contains("panicked"));
    assert_eq!(read_sol(&dir.join("stub.sol")).code, 552);
    let out = stride(&dir, &["stub", "-AMPL"], Some("max_iter=-3"));
    assert_eq!(out.status.code(), Some(2));
    let sol = read_sol(&dir.join("stub.sol"));
    assert_eq!(sol.code, 552);
    assert!(sol.message.contains("max_iter"), "{}", sol.message);
    // A corrupt .nl: the message names the file, line and segment.
    let text = std::fs::read_to_string(dir.join("stub.nl")).unwrap();
    std::fs::write(dir.join("stub.nl"), text.replacen("o54", "o99", 1)).unwrap();
    let out = stride(&dir, &["stub", "-AMPL"], None);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("stub.nl: line 20: segment C (constraint 1): unknown opcode o99"),
        "{err}"
    );
    let sol = read_sol(&dir.join("stub.sol"));
    assert_eq!(sol.code, 560);
    assert!(sol.message.contains("unknown opcode o99"));
    // A missing file.
    let out = stride(&dir, &["nothere", "-AMPL"], None);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("nothere.nl: end of file: file: cannot read")
    );
    assert_eq!(read_sol(&dir.join("nothere.sol")).code, 560);
}

#[test]
fn option_listing_and_version() {
    let dir = workdir("list", "hs071");
    let out = stride(&dir, &["-="], None);
    let s = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(0));
    for name in [
        "max_iter", "tol", "mu_init", "wantsol", "maxit", "outlev", "objno",
    ] {
        assert!(s.contains(name), "{name} in {s}");
    }
    let out = stride(&dir, &["-v"], None);
    assert!(String::from_utf8_lossy(&out.stdout).starts_with("stride "));
}

#[test]
fn human_subcommand_prints_the_solution() {
    let dir = workdir("human", "hs071");
    let out = stride(&dir, &["ampl", "stub.nl", "print_level=0"], None);
    let s = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{s}");
    assert!(s.contains("Optimal Solution Found"), "{s}");
    assert!(s.contains("primal values"), "{s}");
    assert!(!dir.join("stub.sol").exists());
    let out = stride(&dir, &["ampl", "stub.nl", "max_iter=1", "wantsol=1"], None);
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(read_sol(&dir.join("stub.sol")).code, 400);
    let out = stride(&dir, &["ampl", "missing.nl"], None);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn maximisation_duals_follow_amples_convention() {
    let dir = workdir("max", "hs035");
    std::fs::copy(fixture("hs035max.nl"), dir.join("max.nl")).unwrap();
    assert_eq!(
        stride(&dir, &["stub", "-AMPL", "print_level=0"], None)
            .status
            .code(),
        Some(0)
    );
    assert_eq!(
        stride(&dir, &["max", "-AMPL", "print_level=0"], None)
            .status
            .code(),
        Some(0)
    );
    let a = read_sol(&dir.join("stub.sol"));
    let b = read_sol(&dir.join("max.sol"));
    // min f s.t. c ≥ 0 and max −f s.t. c ≥ 0: ∂(max −f)/∂rhs = −∂(min f)/∂rhs.
    assert!(a.duals[0] > 0.0, "{:?}", a.duals);
    assert!(
        (a.duals[0] + b.duals[0]).abs() < 1e-7,
        "{:?} {:?}",
        a.duals,
        b.duals
    );
    // objno=0: no objective, a feasibility problem.
    assert_eq!(
        stride(&dir, &["stub", "-AMPL", "objno=0", "print_level=0"], None)
            .status
            .code(),
        Some(0)
    );
    assert_eq!(read_sol(&dir.join("stub.sol")).code, 0);
    assert_eq!(
        stride(&dir, &["stub", "-AMPL", "objno=2"], None)
            .status
            .code(),
        Some(2)
    );
}
