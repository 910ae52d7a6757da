//! The SQP method beside the interior-point method on the same solves: hs071 and hs118 (exact
//! Hessian and damped BFGS) and the N = 20 gait (serial leg, r = 2, V = 0.7, one start, TCOT
//! and MCOT, multiple shooting). Medians and ratios are in benches/README.md.

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use stride::algorithms::solve;
use stride::gait::{CostKind, GaitOptions, GaitProblem, Leg, LegKind, gait_settings, solve_gait};
use stride::ipm::{Settings, Status};
use stride::models::hs::{Hs071, Hs118};
use stride::nlp::{Model, ModelNlp};

/// The variants compared: (name, options).
const VARIANTS: [(&str, &[(&str, &str)]); 3] = [
    ("ipm", &[]),
    ("sqp", &[("algorithm", "sqp")]),
    (
        "sqp-bfgs",
        &[("algorithm", "sqp"), ("hessian_approximation", "bfgs")],
    ),
];

fn settings(base: Settings, options: &[(&str, &str)]) -> Settings {
    let mut s = Settings {
        print_level: 0,
        ..base
    };
    for (k, v) in options {
        s.set(k, v).unwrap();
    }
    s
}

fn hock_schittkowski(c: &mut Criterion) {
    let mut group = c.benchmark_group("sqp/hs");
    fn one<M: Model + Clone>(
        group: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
        name: &str,
        model: &M,
    ) {
        for (variant, options) in VARIANTS {
            let s = settings(Settings::default(), options);
            let nlp = ModelNlp::exact(model.clone()).unwrap();
            let (_, report) = solve(&nlp, &s).unwrap();
            assert_eq!(report.status, Status::Optimal, "{name} {variant}");
            group.bench_function(BenchmarkId::new(variant, name), |b| {
                b.iter(|| solve(&nlp, black_box(&s)).unwrap())
            });
        }
    }
    one(&mut group, "hs071", &Hs071);
    one(&mut group, "hs118", &Hs118);
    group.finish();
}

fn gait(c: &mut Criterion) {
    let mut group = c.benchmark_group("sqp/gait-n20");
    group.sample_size(10);
    for cost in [CostKind::Tcot, CostKind::Mcot] {
        let mut problem = GaitProblem::paper(Leg::new(LegKind::Serial, 2.0).unwrap(), cost);
        problem.nodes = 20;
        for (variant, options) in &VARIANTS[..2] {
            let options = GaitOptions {
                starts: 1,
                settings: settings(gait_settings(), options),
                ..GaitOptions::default()
            };
            let check = solve_gait(&problem, &options, &mut std::io::sink()).unwrap();
            assert_eq!(check.status, Status::Optimal, "{} {variant}", cost.name());
            group.bench_function(BenchmarkId::new(*variant, cost.name()), |b| {
                b.iter(|| solve_gait(black_box(&problem), &options, &mut std::io::sink()).unwrap())
            });
        }
    }
    group.finish();
}

criterion_group!(benches, hock_schittkowski, gait);
criterion_main!(benches);
