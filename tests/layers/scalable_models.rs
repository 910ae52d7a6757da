//! The scalable models solved at small sizes against their independent references: the
//! cycloid (brachistochrone), Scherk's surface (minimal surface), both at the O(h²) rate of
//! their discretisations, and torsion in the cube against projected Gauss–Seidel. (The
//! elliptic control QP is cross-checked against clarabel in
//! `tests/convex_qp.rs`; the large sizes run in `examples/scalable.rs`.)

use stride::algorithms::solve;
use stride::ipm::{Settings, Solution, Status};
use stride::models::{Brachistochrone, MinimalSurface, Torsion3d};
use stride::nlp::{Model, ModelNlp};

fn solved<M: Model>(model: M) -> Solution {
    let name = model.name();
    let settings = Settings {
        print_level: 0,
        ..Settings::default()
    };
    let (solution, report) = solve(&ModelNlp::exact(model).unwrap(), &settings).unwrap();
    assert_eq!(report.status, Status::Optimal, "{name}");
    assert!(report.errors.constraint_violation <= 1e-8, "{name}");
    solution
}

#[test]
fn brachistochrone_time_converges_to_the_cycloid_at_second_order() {
    let exact = Brachistochrone::new(1).exact_time();
    let errors: Vec<f64> = [25, 50, 100]
        .into_iter()
        .map(|n| {
            let t = solved(Brachistochrone::new(n)).objective;
            println!(
                "N = {n}: T = {t:.12}, T* = {exact:.12}, error {:.3e}",
                t - exact
            );
            (t - exact).abs()
        })
        .collect();
    for pair in errors.windows(2) {
        let ratio = pair[0] / pair[1];
        assert!((3.0..5.0).contains(&ratio), "error ratio {ratio} (want ~4)");
    }
    assert!(errors[2] < 1e-4 * exact, "{errors:?}");
}

#[test]
fn minimal_surface_converges_to_scherks_surface_at_second_order() {
    let errors: Vec<f64> = [8, 16, 32]
        .into_iter()
        .map(|cells| {
            let model = MinimalSurface { cells };
            let z = solved(model.clone()).x;
            let worst = model
                .nodes()
                .iter()
                .zip(&z)
                .map(|(&(x, y), zi)| (zi - MinimalSurface::exact(x, y)).abs())
                .fold(0.0, f64::max);
            println!("M = {cells}: max |z − z_Scherk| = {worst:.3e}");
            worst
        })
        .collect();
    for pair in errors.windows(2) {
        let ratio = pair[0] / pair[1];
        assert!((3.0..5.0).contains(&ratio), "error ratio {ratio} (want ~4)");
    }
}

/// The discrete 3-D torsion problem solved independently of stride: projected Gauss–Seidel on
/// the 7-point stencil (minimise ½ vᵀ(hL)v − c h³ Σ v over |v_ijk| ≤ h min_axis min(i, M − i),
/// v = 0 on the boundary). Each sweep sets a node to its one-dimensional minimiser clamped to
/// its bounds, which converges for the SPD Laplacian; swept until no node moves by 1e-15.
fn torsion_3d_by_projected_gauss_seidel(cells: usize, twist: f64) -> (Vec<f64>, Vec<f64>) {
    let (s, h) = (cells - 1, 1.0 / cells as f64);
    let index = |i: usize, j: usize, k: usize| (k * s + j) * s + i;
    let bound = |i: usize, j: usize, k: usize| {
        let steps = [i, j, k].map(|a| (a + 1).min(cells - a - 1));
        steps.into_iter().min().unwrap() as f64 * h
    };
    let mut v = vec![0.0; s * s * s];
    for _ in 0..100_000 {
        let mut moved: f64 = 0.0;
        for k in 0..s {
            for j in 0..s {
                for i in 0..s {
                    let at = |di: isize, dj: isize, dk: isize, v: &[f64]| {
                        let (a, b, c) = (i as isize + di, j as isize + dj, k as isize + dk);
                        let inside = |x: isize| (0..s as isize).contains(&x);
                        if inside(a) && inside(b) && inside(c) {
                            v[index(a as usize, b as usize, c as usize)]
                        } else {
                            0.0
                        }
                    };
                    let neighbours = at(-1, 0, 0, &v)
                        + at(1, 0, 0, &v)
                        + at(0, -1, 0, &v)
                        + at(0, 1, 0, &v)
                        + at(0, 0, -1, &v)
                        + at(0, 0, 1, &v);
                    let d = bound(i, j, k);
                    let new = ((twist * h * h + neighbours) / 6.0).clamp(-d, d);
                    let old = &mut v[index(i, j, k)];
                    moved = moved.max((new - *old).abs());
                    *old = new;
                }
            }
        }
        if moved < 1e-15 {
            break;
        }
    }
    let bounds = (0..s * s * s)
        .map(|n| bound(n % s, (n / s) % s, n / (s * s)))
        .collect();
    (v, bounds)
}

#[test]
fn torsion_in_the_cube_matches_projected_gauss_seidel() {
    // The model's twist c = 5 (`Torsion3d`'s documentation). The default tol 1e-8 leaves
    // a weakly active bound (multiplier z near zero at the plastic region's edge) μ/z from
    // it, a few 1e-6 here; at 1e-10 the worst node is 4.0e-8 away (every other node far
    // closer), against a PGS solution converged to about 1e-14.
    let cells = 12;
    let (reference, bounds) = torsion_3d_by_projected_gauss_seidel(cells, 5.0);
    let settings = Settings {
        print_level: 0,
        tol: 1e-10,
        ..Settings::default()
    };
    let nlp = ModelNlp::exact(Torsion3d { cells }).unwrap();
    let (solution, report) = solve(&nlp, &settings).unwrap();
    assert_eq!(report.status, Status::Optimal);
    let v = solution.x;
    let worst = v
        .iter()
        .zip(&reference)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    let active = reference
        .iter()
        .zip(&bounds)
        .filter(|(v, d)| v.abs() >= *d - 1e-12)
        .count();
    println!(
        "M = {cells}: max |v − v_PGS| = {worst:.3e}, {active} of {} bounds active",
        v.len()
    );
    assert!(worst < 1e-7, "{worst}");
    assert!(active > v.len() / 20 && active < v.len() / 5, "{active}");
}
