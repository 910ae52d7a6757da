//! Large sparse solves: time per iteration, share of time in the linear solver, peak memory.
//!
//! `cargo run --release --example scalable -- MODEL SIZE` with MODEL one of `brachistochrone`
//! (SIZE intervals), `minimal-surface`, `elliptic-control`, `torsion-3d` (SIZE cells per side:
//! (SIZE − 1)³ variables for the cube), `rosenbrock`
//! (SIZE variables), `chain` (SIZE segments); any further arguments are options,
//! `NAME=VALUE` (e.g. `algorithm=sqp`).

use stride::algorithms::solve;
use stride::ipm::{Settings, SolveReport};
use stride::models::{
    Brachistochrone, ChainedRosenbrock, EllipticControl, HangingChain, MinimalSurface, Torsion3d,
};
use stride::nlp::{Model, ModelNlp};

fn peak_rss_mib() -> f64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    let kib = status
        .lines()
        .find(|l| l.starts_with("VmHWM:"))
        .and_then(|l| l.split_whitespace().nth(1))
        .and_then(|v| v.parse::<f64>().ok())
        .unwrap_or(f64::NAN);
    kib / 1024.0
}

fn run<M: Model>(model: M, options: &[String]) -> Result<(), Box<dyn std::error::Error>> {
    let mut settings = Settings {
        print_level: 0,
        ..Settings::default()
    };
    for option in options {
        let (name, value) = option
            .split_once('=')
            .ok_or_else(|| format!("'{option}' is not NAME=VALUE"))?;
        settings.set(name, value)?;
    }
    settings.validate()?;
    let (n, m, name) = (model.num_variables(), model.num_constraints(), model.name());
    let nlp = ModelNlp::exact(model)?;
    let (solution, report) = solve(&nlp, &settings)?;
    print(&name, n, m, solution.objective, &report);
    Ok(())
}

fn print(name: &str, n: usize, m: usize, objective: f64, r: &SolveReport) {
    let t = &r.timings;
    let share = |x: f64| 100.0 * x / t.total;
    println!(
        "{name} n={n} m={m}: {:?}, f = {objective:.10e}, {} iterations, {:.3} s ({:.1} ms/iter); \
         linear solver {:.0}%, evaluations {:.0}%, other {:.0}%; peak RSS {:.0} MiB",
        r.status,
        r.iterations,
        t.total,
        1e3 * t.total / r.iterations.max(1) as f64,
        share(t.linear_solver),
        share(t.evaluation),
        share(t.total - t.linear_solver - t.evaluation),
        peak_rss_mib()
    );
    println!("  evaluations: {:?}", r.evaluations);
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let which = args.get(1).map_or("brachistochrone", |s| s.as_str());
    let size: Option<usize> = args.get(2).map(|s| s.parse()).transpose()?;
    let options = args.get(3..).unwrap_or_default();
    match which {
        "brachistochrone" => run(Brachistochrone::new(size.unwrap_or(25_000)), options),
        "minimal-surface" => run(
            MinimalSurface {
                cells: size.unwrap_or(318),
            },
            options,
        ),
        "elliptic-control" => run(EllipticControl::new(size.unwrap_or(225)), options),
        "torsion-3d" => run(
            Torsion3d {
                cells: size.unwrap_or(47),
            },
            options,
        ),
        "rosenbrock" => run(
            ChainedRosenbrock {
                n: size.unwrap_or(100_000),
            },
            options,
        ),
        "chain" => run(HangingChain::new(size.unwrap_or(10_000), 1.5)?, options),
        other => Err(format!("unknown model '{other}'").into()),
    }
}
