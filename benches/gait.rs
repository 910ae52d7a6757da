//! One gait solve (serial leg, r = 2, V = 0.7, D = 0.5, N = 20, one start), TCOT and MCOT,
//! multiple and single shooting: the performance targets of the gait issue.

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use stride::algorithms::solve_controlled;
use stride::gait::parametric::StepParameters;
use stride::gait::{
    CostKind, GaitOptions, GaitProblem, Leg, LegKind, Transcription, gait_settings, solve_gait,
};
use stride::ipm::{Settings, Status};
use stride::nlp::Nlp;
use stride::ocp::{OcpModel, OcpNlp};
use stride::solve::sensitivity::{Parameter, sensitivity};
use stride::solve::{SolveControl, WarmStart};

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

criterion_group!(benches, gait_solve, gait_evaluations, gait_sensitivity);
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

/// The cost of one sensitivity of a gait optimum (T and D, or T, D and r; N = 20, multiple
/// shooting) against one re-solve at a perturbed parameter (the speed 10⁻⁴ higher,
/// warm-started primal-dual from the optimum), what a central difference needs two of per
/// parameter. With r a parameter the cost's leg maps are of (X, Y, r): both are dearer.
fn gait_sensitivity(c: &mut Criterion) {
    let mut group = c.benchmark_group("gait/sensitivity-n20");
    group.sample_size(20);
    let settings = Settings {
        print_level: 0,
        ..gait_settings()
    };
    for (ratio, which) in [(false, "T,D"), (true, "T,D,r")] {
        for cost in [CostKind::Tcot, CostKind::Mcot] {
            let mut problem = GaitProblem::paper(Leg::new(LegKind::Serial, 2.0).unwrap(), cost);
            problem.nodes = 20;
            let parametric = |problem: &GaitProblem| {
                let t = problem.transcription(Transcription::Multiple);
                let step = StepParameters {
                    problem: problem.clone(),
                    ratio,
                };
                OcpNlp::new(OcpModel::new(step, t).unwrap()).unwrap()
            };
            let nlp = parametric(&problem);
            let (solution, report) =
                solve_controlled(&nlp, &settings, SolveControl::default()).unwrap();
            assert_eq!(report.status, Status::Optimal);
            let q = nlp.model().layout().parameters();
            let parameters: Vec<Parameter> = q.map(Parameter::Variable).collect();
            let id = |what: &str| BenchmarkId::new(format!("{what}/{which}"), cost.name());
            group.bench_function(id("sensitivity"), |b| {
                b.iter(|| sensitivity(black_box(&nlp), &solution, &parameters).unwrap())
            });
            let mut perturbed = problem.clone();
            perturbed.speed *= 1.0 + 1e-4;
            let resolve = parametric(&perturbed);
            let warm = WarmStart::from_solution(&solution);
            group.bench_function(id("warm-re-solve"), |b| {
                b.iter(|| {
                    let control = SolveControl {
                        warm_start: Some(&warm),
                        ..SolveControl::default()
                    };
                    solve_controlled(black_box(&resolve), &settings, control).unwrap()
                })
            });
        }
    }
    group.finish();
}
