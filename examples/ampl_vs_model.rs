//! Reading and setting up a large `.nl`, and the time per interior-point iteration against the
//! same problem as a Rust `Model`.
//!
//! `cargo run --release --example ampl_vs_model -- FILE.nl N [ITERATIONS]` with FILE.nl the
//! chained Rosenbrock of `tests/data/ampl/make_fixtures.py` with N variables (the Rust twin is
//! `stride::models::ChainedRosenbrock { n: N }`); both solves stop after ITERATIONS (default 40).

use std::time::Instant;
use stride::algorithms::solve;
use stride::ampl::{AmplNlp, read_nl};
use stride::ipm::{Settings, SolveReport};
use stride::models::ChainedRosenbrock;
use stride::nlp::{ModelNlp, Nlp};

fn line(what: &str, r: &SolveReport) {
    let t = &r.timings;
    println!(
        "{what:<12} {:>4} iterations {:>8.3} s  {:>8.2} ms/iter  (evaluations {:.3} s, linear solver {:.3} s), f = {:.10e}",
        r.iterations,
        t.total,
        1e3 * t.total / r.iterations.max(1) as f64,
        t.evaluation,
        t.linear_solver,
        r.objective
    );
}

/// Seconds per call of each evaluation at the start point (best of 5).
fn evals<N: Nlp>(what: &str, nlp: &N) {
    let x = nlp.info().start.clone();
    let (n, m) = (nlp.info().n(), nlp.info().m());
    let time = |f: &mut dyn FnMut()| {
        (0..5)
            .map(|_| {
                let t = Instant::now();
                f();
                t.elapsed().as_secs_f64()
            })
            .fold(f64::INFINITY, f64::min)
    };
    let (mut g, mut c) = (vec![0.0; n], vec![0.0; m]);
    let mut j = vec![0.0; nlp.jacobian_pattern().nnz()];
    let mut h = vec![0.0; nlp.hessian_pattern().nnz()];
    let lambda = vec![0.5; m];
    let tf = time(&mut || drop(nlp.objective(&x)));
    let tg = time(&mut || drop(nlp.gradient(&x, &mut g)));
    let tc = time(&mut || drop(nlp.constraints(&x, &mut c)));
    let tj = time(&mut || drop(nlp.jacobian(&x, &mut j)));
    let th = time(&mut || drop(nlp.hessian(&x, 1.0, &lambda, &mut h)));
    println!(
        "{what:<12} ms per call: f {:.2}, grad {:.2}, g {:.2}, jac {:.2}, hess {:.2}",
        tf * 1e3,
        tg * 1e3,
        tc * 1e3,
        tj * 1e3,
        th * 1e3
    );
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let path = args
        .get(1)
        .ok_or("usage: ampl_vs_model FILE.nl N [ITERATIONS]")?;
    let n: usize = args.get(2).ok_or("missing N")?.parse()?;
    let iters: usize = args.get(3).map_or(Ok(40), |s| s.parse())?;
    let settings = Settings {
        print_level: 0,
        max_iter: iters,
        ..Settings::default()
    };
    let t = Instant::now();
    let nl = read_nl(std::path::Path::new(path))?;
    let t_read = t.elapsed().as_secs_f64();
    let nlp = AmplNlp::new(&nl, None)?;
    let t_setup = t.elapsed().as_secs_f64() - t_read;
    let bytes = std::fs::metadata(path)?.len();
    println!(
        "{path}: {} bytes, n = {}, m = {}, {} Jacobian and {} Hessian nonzeros; read {:.3} s, setup {:.3} s",
        bytes,
        nlp.info().n(),
        nlp.info().m(),
        nlp.jacobian_pattern().nnz(),
        nlp.hessian_pattern().nnz(),
        t_read,
        t_setup
    );
    evals(".nl", &nlp);
    let (_, r) = solve(&nlp, &settings)?;
    line(".nl", &r);
    let t = Instant::now();
    let model = ModelNlp::exact(ChainedRosenbrock { n })?;
    println!("Rust model setup {:.3} s", t.elapsed().as_secs_f64());
    evals("Rust model", &model);
    let (_, r) = solve(&model, &settings)?;
    line("Rust model", &r);
    Ok(())
}
