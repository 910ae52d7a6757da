//! Solve HS071 with the interior-point solver and print IPOPT's log.
//!
//! Run with `cargo run --release --example solve_hs071`.

use stride::algorithms::solve;
use stride::ipm::Settings;
use stride::models::Hs071;
use stride::nlp::ModelNlp;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let nlp = ModelNlp::exact(Hs071)?;
    let (solution, report) = solve(&nlp, &Settings::default())?;
    println!("\nx* = {:?}", solution.x);
    println!("report: {}", serde_json::to_string(&report.timings)?);
    Ok(())
}
