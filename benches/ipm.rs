//! Whole interior-point solves: a few Hock–Schittkowski problems, the scalable models at a
//! moderate size, and the KKT backend (sparse faer LDLᵀ vs dense LBLᵀ) on the same solve at
//! growing sizes. (Factorisation alone, sparse vs dense, is in `benches/linsol.rs`.)

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use stride::algorithms::solve;
use stride::ipm::{Settings, Status};
use stride::models::hs::{Hs035, Hs071, Hs100, Hs118};
use stride::models::{Brachistochrone, EllipticControl, MinimalSurface};
use stride::nlp::{Model, ModelNlp};

fn settings(linear_solver: &str) -> Settings {
    Settings {
        print_level: 0,
        linear_solver: linear_solver.parse().unwrap(),
        ..Settings::default()
    }
}

/// Benchmarks one solve of `model` (derivative set-up included) after checking it succeeds.
fn bench_solve<M: Model + Clone>(
    group: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    id: BenchmarkId,
    model: &M,
    s: &Settings,
) {
    let nlp = ModelNlp::exact(model.clone()).unwrap();
    let (_, report) = solve(&nlp, s).unwrap();
    assert_eq!(report.status, Status::Optimal, "{}", model.name());
    group.bench_function(id, |b| {
        b.iter(|| {
            let nlp = ModelNlp::exact(black_box(model.clone())).unwrap();
            solve(&nlp, s).unwrap()
        })
    });
}

fn hock_schittkowski(c: &mut Criterion) {
    let mut group = c.benchmark_group("ipm/hs");
    let s = settings("faer");
    bench_solve(&mut group, BenchmarkId::from_parameter("hs035"), &Hs035, &s);
    bench_solve(&mut group, BenchmarkId::from_parameter("hs071"), &Hs071, &s);
    bench_solve(&mut group, BenchmarkId::from_parameter("hs100"), &Hs100, &s);
    bench_solve(&mut group, BenchmarkId::from_parameter("hs118"), &Hs118, &s);
    group.finish();
}

fn scalable(c: &mut Criterion) {
    let mut group = c.benchmark_group("ipm/scalable");
    group.sample_size(10);
    let s = settings("faer");
    let id = |name: &str, n: usize| BenchmarkId::new(name, n);
    let b = Brachistochrone::new(1000);
    bench_solve(&mut group, id("brachistochrone", b.num_variables()), &b, &s);
    let m = MinimalSurface { cells: 64 };
    bench_solve(&mut group, id("minimal-surface", m.num_variables()), &m, &s);
    let e = EllipticControl::new(48);
    bench_solve(
        &mut group,
        id("elliptic-control", e.num_variables()),
        &e,
        &s,
    );
    group.finish();
}

fn kkt_backend(c: &mut Criterion) {
    let mut group = c.benchmark_group("ipm/kkt-backend");
    group.sample_size(10);
    // n = 2(M − 1)², m = (M − 1)²: KKT dimension 75, 243, 867.
    for cells in [6, 10, 18] {
        let model = EllipticControl::new(cells);
        let dim = model.num_variables() + model.num_constraints();
        for backend in ["faer", "dense"] {
            let id = BenchmarkId::new(backend, dim);
            bench_solve(&mut group, id, &model, &settings(backend));
        }
    }
    group.finish();
}

criterion_group!(benches, hock_schittkowski, scalable, kkt_backend);
criterion_main!(benches);
