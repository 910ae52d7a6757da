//! One gait solve (serial leg, r = 2, V = 0.7, D = 0.5, N = 20, one start), TCOT and MCOT,
//! multiple and single shooting: the performance targets of the gait issue.

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use stride::gait::{
    CostKind, GaitOptions, GaitProblem, Leg, LegKind, Transcription, gait_settings, solve_gait,
};
use stride::ipm::{Settings, Status};
use stride::nlp::Nlp;
use stride::ocp::OcpNlp;

fn gait_solve(c: &mut Criterion) {
    let mut group = c.benchmark_group("gait/solve-n20");
    group.sample_size(10);
    for transcription in [Transcription::Multiple, Transcription::Single] {
        for cost in [CostKind::Tcot, CostKind::Mcot] {
            let mut problem = GaitProblem::paper(Leg::new(LegKind::Serial, 2.0).unwrap(), cost);
            problem.nodes = 20;
            let options = GaitOptions {
                transcription,
                starts: 1,
                settings: Settings {
                    print_level: 0,
                    ..gait_settings()
                },
                ..GaitOptions::default()
            };
            let check = solve_gait(&problem, &options, &mut std::io::sink()).unwrap();
            assert_eq!(check.status, Status::Optimal);
            let id = BenchmarkId::new(format!("{transcription:?}").to_lowercase(), cost.name());
            group.bench_function(id, |b| {
                b.iter(|| solve_gait(black_box(&problem), &options, &mut std::io::sink()).unwrap())
            });
        }
    }
    group.finish();
}

criterion_group!(benches, gait_solve, gait_evaluations);
criterion_main!(benches);

/// The evaluations one IPM iteration makes, at guess 0 (N = 20, multiple shooting): what a
/// solve spends per iteration outside the linear solver.
fn gait_evaluations(c: &mut Criterion) {
    let mut group = c.benchmark_group("gait/eval-n20");
    for cost in [CostKind::Tcot, CostKind::Mcot] {
        let mut problem = GaitProblem::paper(Leg::new(LegKind::Serial, 2.0).unwrap(), cost);
        problem.nodes = 20;
        let nlp = OcpNlp::new(problem.model(Transcription::Multiple).unwrap()).unwrap();
        let x = nlp.info().start.clone();
        let m = nlp.info().m();
        let mut g = vec![0.0; m];
        let mut jac = vec![0.0; nlp.jacobian_pattern().nnz()];
        let mut hess = vec![0.0; nlp.hessian_pattern().nnz()];
        let lambda = vec![1.0; m];
        group.bench_function(BenchmarkId::new("constraints", cost.name()), |b| {
            b.iter(|| nlp.constraints(black_box(&x), &mut g).unwrap())
        });
        group.bench_function(BenchmarkId::new("jacobian", cost.name()), |b| {
            b.iter(|| nlp.jacobian(black_box(&x), &mut jac).unwrap())
        });
        group.bench_function(BenchmarkId::new("hessian", cost.name()), |b| {
            b.iter(|| nlp.hessian(black_box(&x), 1.0, &lambda, &mut hess).unwrap())
        });
    }
    group.finish();
}
