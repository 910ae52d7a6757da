//! The scalable models solved at small sizes against their independent references: the
//! cycloid (brachistochrone), Scherk's surface (minimal surface), both at the O(h²) rate of
//! their discretisations. (The elliptic control QP is cross-checked against clarabel in
//! `tests/convex_qp.rs`; the large sizes run in `examples/scalable.rs`.)

use stride::algorithms::solve;
use stride::ipm::{Settings, Solution, Status};
use stride::models::{Brachistochrone, MinimalSurface};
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
