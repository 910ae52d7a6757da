//! KKT factorisation, sparse (faer LDLᵀ and the pivoting multifrontal LDLᵀ) vs dense (faer
//! LBLᵀ): analyze, factor (refactor on an analysed pattern) and solve, on 2-D grid KKT matrices
//! `[[L + 0.01 I, Aᵀ], [A, −1e-8 I]]` with L the 5-point Laplacian and A 3 nonzeros per row.

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use stride::linsol::{DenseLblt, FaerLdlt, MultifrontalLdlt, SymmetricPattern, SymmetricSolver};

/// Grid KKT of side `s`: s² primal unknowns, s²/2 constraints; lower-triangle triplets.
struct Kkt {
    pattern: SymmetricPattern,
    values: Vec<f64>,
}

fn grid_kkt(s: usize) -> Kkt {
    let nx = s * s;
    let m = nx / 2;
    let (mut rows, mut cols, mut values) = (vec![], vec![], vec![]);
    let mut push = |r: usize, c: usize, v: f64| {
        rows.push(r.max(c));
        cols.push(r.min(c));
        values.push(v);
    };
    for i in 0..s {
        for j in 0..s {
            let k = i * s + j;
            push(k, k, 4.01);
            if j + 1 < s {
                push(k + 1, k, -1.0);
            }
            if i + 1 < s {
                push(k + s, k, -1.0);
            }
        }
    }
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

criterion_group!(benches, kkt_factorisation);
criterion_main!(benches);
