//! The `.sol` writer (the ASL's `write_sol` layout, as AMPL and Pyomo read it): message,
//! the `Options` block echoing the `.nl` header's options, dimensions, duals, primals,
//! `objno 0 <solve_result_num>`, and real-valued suffixes.

use crate::solve::Status;
use std::fmt::Write as _;

/// The `solve_result_num` and message IPOPT's AMPL driver reports for a status:
/// 0 optimal, 1 acceptable (solved with a caveat would be 100–199), 200 infeasible,
/// 300 unbounded/diverging, 400 iteration limit, 402 time limit, 500+ failures (503, a user stop,
/// and 504, a stalled SQP solve, are our choices inside that range).
pub fn solve_result(status: Status) -> (i32, &'static str) {
    match status {
        Status::Optimal => (0, "Optimal Solution Found"),
        Status::Acceptable => (1, "Solved To Acceptable Level."),
        Status::MaxIterations => (400, "Maximum Number of Iterations Exceeded."),
        Status::TimeLimit => (402, "Maximum wallclock time exceeded."),
        Status::TinyStep => (500, "Search Direction is becoming Too Small."),
        Status::LocalInfeasibility => (
            200,
            "Converged to a locally infeasible point. Problem may be infeasible.",
        ),
        Status::Diverging => (300, "Iterates diverging; problem might be unbounded."),
        Status::RestorationFailed => (501, "Restoration Phase Failed."),
        Status::UserStop => (
            503,
            "Stopping optimization at current point as requested by user.",
        ),
        Status::StepComputationFailed => (502, "Error in step computation!"),
        Status::Stalled => (504, "Stopped making progress."),
        Status::EvaluationError => (
            550,
            "Invalid number in NLP function or derivative detected.",
        ),
    }
}

/// `solve_result_num` for an invalid option.
pub const INVALID_OPTION: i32 = 552;
/// `solve_result_num` for a `.nl` file that cannot be read or set up.
pub const INVALID_PROBLEM: i32 = 560;
/// `solve_result_num` for an internal error.
pub const INTERNAL_ERROR: i32 = 554;

/// A real-valued suffix to return (e.g. `ipopt_zL_out`).
#[derive(Debug, Clone, PartialEq)]
pub struct SolSuffix {
    /// Suffix name.
    pub name: String,
    /// 0 variables, 1 constraints, 2 objectives, 3 problem.
    pub target: u8,
    /// Index, value (only the non-zero ones need be given).
    pub values: Vec<(usize, f64)>,
}

/// The contents of a `.sol` file.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SolFile {
    /// The solver message (any number of lines).
    pub message: String,
    /// The `.nl` header's AMPL options.
    pub options: Vec<i64>,
    /// The `.nl` header's vbtol, when it had one.
    pub vbtol: Option<f64>,
    /// Number of constraints of the problem.
    pub n_con: usize,
    /// Number of variables of the problem.
    pub n_var: usize,
    /// Duals in AMPL's sign convention (empty: none returned).
    pub duals: Vec<f64>,
    /// Primal values (empty: none returned).
    pub primals: Vec<f64>,
    /// The objective number reported on the `objno` line.
    pub objno: usize,
    /// `solve_result_num`.
    pub solve_result_num: i32,
    /// Suffixes.
    pub suffixes: Vec<SolSuffix>,
}

impl SolFile {
    /// The file's text.
    pub fn to_text(&self) -> String {
        let mut s = String::new();
        for line in self.message.lines() {
            // A line reading "Options" would end the message for the reader.
            if line.trim() == "Options" {
                s.push_str(" Options\n");
            } else {
                s.push_str(line);
                s.push('\n');
            }
        }
        s.push('\n');
        s.push_str("Options\n");
        let extra = if self.vbtol.is_some() { 2 } else { 0 };
        let _ = writeln!(s, "{}", self.options.len() + extra);
        for o in &self.options {
            let _ = writeln!(s, "{o}");
        }
        let _ = writeln!(s, "{}", self.n_con);
        let _ = writeln!(s, "{}", self.duals.len());
        let _ = writeln!(s, "{}", self.n_var);
        let _ = writeln!(s, "{}", self.primals.len());
        if let Some(v) = self.vbtol {
            let _ = writeln!(s, "{}", fmt_num(v));
        }
        for v in self.duals.iter().chain(&self.primals) {
            let _ = writeln!(s, "{}", fmt_num(*v));
        }
        let _ = writeln!(s, "objno {} {}", self.objno, self.solve_result_num);
        for suf in &self.suffixes {
            let values: Vec<_> = suf.values.iter().filter(|v| v.1 != 0.0).collect();
            if values.is_empty() {
                continue;
            }
            let _ = writeln!(
                s,
                "suffix {} {} {} 0 0",
                4 + u32::from(suf.target),
                values.len(),
                suf.name.len() + 1
            );
            let _ = writeln!(s, "{}", suf.name);
            for (i, v) in values {
                let _ = writeln!(s, "{i} {}", fmt_num(*v));
            }
        }
        s
    }

    /// Writes the file.
    pub fn write(&self, path: &std::path::Path) -> std::io::Result<()> {
        std::fs::write(path, self.to_text())
    }
}

/// Shortest text that reads back to the same `f64` (Rust's `Display` is round-trip exact).
fn fmt_num(v: f64) -> String {
    if v.is_finite() {
        format!("{v:?}")
    } else if v.is_nan() {
        "NaN".into()
    } else if v > 0.0 {
        "Infinity".into()
    } else {
        "-Infinity".into()
    }
}
