//! KKT factorisation, sparse (faer LDLᵀ and the pivoting multifrontal LDLᵀ) vs dense (faer
//! LBLᵀ): analyze, factor (refactor on an analysed pattern) and solve, on 2-D grid KKT matrices
//! `[[L + 0.01 I, Aᵀ], [A, −1e-8 I]]` with L the 5-point Laplacian and A 3 nonzeros per row;
//! and the fill-reducing orderings (`linsol/ordering`: AMD against METIS, analysis and
//! factorisation, on 2-D grids up to n = 10⁶ and 3-D grids with the 7-point Laplacian).

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use stride::linsol::{
    DenseLblt, FactorThreads, FaerLdlt, FaerLdltOptions, MultifrontalLdlt, Ordering,
    SymmetricPattern, SymmetricSolver,
};

/// Grid KKT of side `s`: s² primal unknowns, s²/2 constraints; lower-triangle triplets.
struct Kkt {
    pattern: SymmetricPattern,
    values: Vec<f64>,
}

fn grid_kkt(s: usize) -> Kkt {
    grid_kkt_of(&[s, s])
}

/// Grid KKT with `sides` points along each axis: the (2d + 1)-point Laplacian of the grid's
/// N points plus 0.01 I, and N/2 constraint rows of 3 entries.
fn grid_kkt_of(sides: &[usize]) -> Kkt {
    let nx: usize = sides.iter().product();
    let m = nx / 2;
    let (mut rows, mut cols, mut values) = (vec![], vec![], vec![]);
    let mut push = |r: usize, c: usize, v: f64| {
        rows.push(r.max(c));
        cols.push(r.min(c));
        values.push(v);
    };
    let strides: Vec<usize> = (0..sides.len())
        .map(|d| sides[..d].iter().product())
        .collect();
    for k in 0..nx {
        push(k, k, 2.0 * sides.len() as f64 + 0.01);
        for (&side, &step) in sides.iter().zip(&strides) {
            if (k / step) % side + 1 < side {
                push(k + step, k, -1.0);
            }
        }
    }
    let s = sides[0];
    for r in 0..m {
        for (c, v) in [(2 * r, 1.0), (2 * r + 1, -0.5), ((2 * r + s) % nx, 0.25)] {
            push(nx + r, c, v);
        }
        push(nx + r, nx + r, -1e-8);
    }
    let pattern = SymmetricPattern::new(nx + m, rows, cols);
    Kkt { pattern, values }
}

/// A named constructor of a fresh solver.
type Backend = (&'static str, fn() -> Box<dyn SymmetricSolver>);

fn faer() -> Box<dyn SymmetricSolver> {
    Box::new(FaerLdlt::new())
}

fn multifrontal() -> Box<dyn SymmetricSolver> {
    Box::new(MultifrontalLdlt::new())
}

fn dense() -> Box<dyn SymmetricSolver> {
    Box::new(DenseLblt::new())
}

/// Dense only up to n = 2000 (O(n³)).
fn backends(n: usize) -> Vec<Backend> {
    let mut backends: Vec<Backend> = vec![("faer-ldlt", faer), ("multifrontal-ldlt", multifrontal)];
    if n <= 2000 {
        backends.push(("dense-lblt", dense));
    }
    backends
}

fn bench_kkt(c: &mut Criterion, s: usize) {
    let kkt = grid_kkt(s);
    let n = kkt.pattern.n;
    let b: Vec<f64> = (0..n)
        .map(|i| ((i * 7919) % 101) as f64 / 50.0 - 1.0)
        .collect();
    for (name, make) in backends(n) {
        let mut group = c.benchmark_group(format!("linsol/{name}"));
        group.sample_size(10);
        group.bench_function(BenchmarkId::new("analyze", n), |bench| {
            bench.iter(|| make().analyze(black_box(&kkt.pattern)).unwrap())
        });
        let mut solver = make();
        solver.analyze(&kkt.pattern).unwrap();
        let inertia = solver.factor(&kkt.values).unwrap();
        assert!(
            inertia.is(s * s, s * s / 2),
            "{name} n = {n}: inertia {inertia:?}"
        );
        group.bench_function(BenchmarkId::new("factor", n), |bench| {
            bench.iter(|| solver.factor(black_box(&kkt.values)).unwrap())
        });
        let mut x = b.clone();
        group.bench_function(BenchmarkId::new("solve", n), |bench| {
            bench.iter(|| {
                x.copy_from_slice(&b);
                solver.solve(black_box(&mut x)).unwrap();
            })
        });
        group.finish();
    }
}

fn kkt_factorisation(c: &mut Criterion) {
    // n = 1.5 s²: 96, 384, 1536 (sparse and dense), 10 086 and 99 846 (sparse only).
    for s in [8, 16, 32, 82, 258] {
        bench_kkt(c, s);
    }
}

/// faer's LDLᵀ under each ordering: `analyze` (the ordering and the symbolic factor, once
/// per solve), `factor` (every iteration) serial and `factor-parallel` on rayon's threads,
/// with the factor's size printed.
fn orderings(c: &mut Criterion) {
    let grids: [&[usize]; 6] = [
        &[82, 82],
        &[258, 258],
        &[816, 816],
        &[22, 22, 22],
        &[30, 30, 30],
        &[40, 40, 40],
    ];
    for sides in grids {
        let kkt = grid_kkt_of(sides);
        let n = kkt.pattern.n;
        let label = format!("{}d-{n}", sides.len());
        let mut group = c.benchmark_group("linsol/ordering");
        group.sample_size(10);
        for (name, ordering) in [("amd", Ordering::Amd), ("metis", Ordering::Metis)] {
            let make = |threads| {
                FaerLdlt::with_options(FaerLdltOptions {
                    ordering,
                    threads,
                    ..Default::default()
                })
            };
            group.bench_function(BenchmarkId::new(format!("{name}/analyze"), &label), |b| {
                b.iter(|| {
                    make(FactorThreads::Serial)
                        .analyze(black_box(&kkt.pattern))
                        .unwrap()
                })
            });
            for (kind, threads) in [
                ("factor", FactorThreads::Serial),
                ("factor-parallel", FactorThreads::Parallel),
            ] {
                let mut solver = make(threads);
                solver.analyze(&kkt.pattern).unwrap();
                solver.factor(&kkt.values).unwrap();
                println!(
                    "linsol/ordering {name} {label}: factor entries {}",
                    solver.factor_nnz().unwrap()
                );
                group.bench_function(BenchmarkId::new(format!("{name}/{kind}"), &label), |b| {
                    b.iter(|| solver.factor(black_box(&kkt.values)).unwrap())
                });
            }
        }
        group.finish();
    }
}

criterion_group!(benches, kkt_factorisation, orderings);
criterion_main!(benches);
