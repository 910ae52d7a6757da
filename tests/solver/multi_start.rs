//! Multi-start on a problem with two local minima: each start reaches the minimum of its basin
//! (the roots of f' by bisection, independently), the best is the lower one, a bad start is a
//! failed run and not the end, and the result does not depend on the number of threads.

use stride::ad::{EvalResult, Scalar};
use stride::algorithms::multi_start;
use stride::nlp::{Model, ModelNlp};
use stride::solve::Settings;

/// f(x) = (x² − 1)² + 0.2x: minima near −1.02 (the lower) and 0.97.
struct TwoWells;

impl Model for TwoWells {
    fn name(&self) -> String {
        "two wells".into()
    }
    fn num_variables(&self) -> usize {
        1
    }
    fn start(&self) -> Vec<f64> {
        vec![0.0]
    }
    fn objective<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
        let w = x[0] * x[0] - 1.0;
        Ok(w * w + x[0] * 0.2)
    }
}

/// The root of f'(x) = 4x³ − 4x + 0.2 in [a, b] by bisection.
fn stationary(mut a: f64, mut b: f64) -> f64 {
    let d = |x: f64| 4.0 * x * x * x - 4.0 * x + 0.2;
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if d(a) * d(m) <= 0.0 {
            b = m;
        } else {
            a = m;
        }
    }
    0.5 * (a + b)
}

fn settings() -> Settings {
    Settings {
        print_level: 0,
        tol: 1e-12,
        ..Settings::default()
    }
}

#[test]
fn every_start_reaches_its_basins_minimum_and_the_lower_one_is_best() {
    let nlp = ModelNlp::exact(TwoWells).unwrap();
    let starts = vec![vec![2.0], vec![-2.0], vec![1.0, 2.0], vec![0.6]];
    let result = multi_start(&nlp, &starts, &settings());
    let (right, left) = (stationary(0.5, 1.5), stationary(-1.5, -0.5));
    let x = |k: usize| result.runs[k].as_ref().unwrap().0.x[0];
    assert!((x(0) - right).abs() < 1e-7, "{} vs {right}", x(0));
    assert!((x(1) - left).abs() < 1e-7, "{} vs {left}", x(1));
    assert!((x(3) - right).abs() < 1e-7);
    let err = result.runs[2].as_ref().unwrap_err().to_string();
    assert!(
        err.contains("a start point has 2 entries, 'two wells' has 1"),
        "{err}"
    );
    assert_eq!(result.best, Some(1));
}

#[test]
fn the_result_does_not_depend_on_the_number_of_threads() {
    let nlp = ModelNlp::exact(TwoWells).unwrap();
    let starts: Vec<Vec<f64>> = (0..12).map(|k| vec![-2.0 + 0.37 * k as f64]).collect();
    let run = |threads| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let r = multi_start(&nlp, &starts, &settings());
            let xs: Vec<u64> = r
                .runs
                .iter()
                .map(|r| r.as_ref().unwrap().0.x[0].to_bits())
                .collect();
            (xs, r.best)
        })
    };
    assert_eq!(run(1), run(3));
}
