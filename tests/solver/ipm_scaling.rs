//! Gradient-based NLP scaling: the factors follow the rule d = min(1, 100/‖∇‖∞) at the start
//! point with the floor `nlp_scaling_min_value`, and everything reported (solution, multipliers,
//! errors, callback snapshots) is in the original problem's terms.

use stride::ad::{EvalResult, Scalar};
use stride::algorithms::{solve, solve_controlled};
use stride::ipm::{Flow, NlpScalingMethod, Settings, Snapshot, SolveControl, Status, WarmStart};
use stride::nlp::{Bounds, Model, ModelNlp};

fn quiet() -> Settings {
    Settings {
        print_level: 0,
        ..Settings::default()
    }
}

/// min a (x₁² + x₂²)  s.t.  b (x₁ + x₂) ≥ 2b,  c x₁ ≤ 10c; or, with `equality`,
/// b (x₁ + x₂) = 2b,  c (x₁ − x₂³) = 0 (whose only solution is (1, 1)).
///
/// Optimum x = (1, 1), f = 2a; the first constraint is active with λ₁ = −2a/b (IPOPT's sign
/// convention ∇f + Jᵀλ = 0) and λ₂ = 0. From x₀ = (3, −1): ‖∇f‖∞ = 6a, ‖∇g₁‖∞ = b,
/// ‖∇g₂‖∞ = c.
#[derive(Clone, Copy)]
struct BadlyScaled {
    a: f64,
    b: f64,
    c: f64,
    equality: bool,
}

const START: [f64; 2] = [3.0, -1.0];

impl Model for BadlyScaled {
    fn num_variables(&self) -> usize {
        2
    }
    fn num_constraints(&self) -> usize {
        2
    }
    fn constraint_bounds(&self) -> Bounds {
        if self.equality {
            Bounds {
                lower: vec![2.0 * self.b, 0.0],
                upper: vec![2.0 * self.b, 0.0],
            }
        } else {
            Bounds {
                lower: vec![2.0 * self.b, f64::NEG_INFINITY],
                upper: vec![f64::INFINITY, 10.0 * self.c],
            }
        }
    }
    fn start(&self) -> Vec<f64> {
        START.to_vec()
    }
    fn objective<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
        Ok((x[0] * x[0] + x[1] * x[1]) * self.a)
    }
    fn constraints<D: Scalar>(&self, x: &[D], g: &mut [D]) -> EvalResult<()> {
        g[0] = (x[0] + x[1]) * self.b;
        g[1] = if self.equality {
            (x[0] - x[1] * x[1] * x[1]) * self.c
        } else {
            x[0] * self.c
        };
        Ok(())
    }
}

impl BadlyScaled {
    /// ‖∇f + Jᵀλ‖∞ at (x, λ) (no variable bounds), by hand.
    fn dual_infeasibility(&self, x: &[f64], lambda: &[f64]) -> f64 {
        let (j20, j21) = if self.equality {
            (self.c, -3.0 * self.c * x[1] * x[1])
        } else {
            (self.c, 0.0)
        };
        let d0 = 2.0 * self.a * x[0] + self.b * lambda[0] + j20 * lambda[1];
        let d1 = 2.0 * self.a * x[1] + self.b * lambda[0] + j21 * lambda[1];
        d0.abs().max(d1.abs())
    }

    /// The violation of the constraint bounds at x, by hand.
    fn violation(&self, x: &[f64]) -> f64 {
        let sum = (x[0] + x[1] - 2.0) * self.b;
        if self.equality {
            sum.abs().max(((x[0] - x[1].powi(3)) * self.c).abs())
        } else {
            (-sum).max(0.0).max((x[0] - 10.0).max(0.0) * self.c)
        }
    }
}

const MODEL: BadlyScaled = BadlyScaled {
    a: 1e3,
    b: 1e4,
    c: 1.0,
    equality: false,
};

#[test]
fn factors_cap_the_largest_gradient_at_the_start() {
    let (_, report) = solve(&ModelNlp::exact(MODEL).unwrap(), &quiet()).unwrap();
    assert_eq!(report.status, Status::Optimal);
    let d = &report.scaling;
    assert!((d.objective - 100.0 / (6.0 * MODEL.a)).abs() <= 1e-15);
    assert!((d.constraints[0] - 100.0 / MODEL.b).abs() <= 1e-15);
    assert_eq!(d.constraints[1], 1.0);
    // The scaled objective of the report is d_f f.
    assert!((report.scaled_objective - d.objective * report.objective).abs() <= 1e-12);
}

#[test]
fn factors_are_floored_and_can_be_turned_off() {
    let huge = BadlyScaled { a: 1e12, ..MODEL };
    let (_, report) = solve(&ModelNlp::exact(huge).unwrap(), &quiet()).unwrap();
    assert_eq!(
        report.scaling.objective, 1e-8,
        "100 / 6e12 is below the floor"
    );
    let settings = Settings {
        nlp_scaling_min_value: 1e-12,
        ..quiet()
    };
    let (_, report) = solve(&ModelNlp::exact(huge).unwrap(), &settings).unwrap();
    assert!((report.scaling.objective - 100.0 / 6e12).abs() <= 1e-25);
    let none = Settings {
        nlp_scaling_method: NlpScalingMethod::None,
        ..quiet()
    };
    let (_, report) = solve(&ModelNlp::exact(MODEL).unwrap(), &none).unwrap();
    assert_eq!(report.scaling.objective, 1.0);
    assert_eq!(report.scaling.constraints, vec![1.0, 1.0]);
    let doubled = Settings {
        obj_scaling_factor: 2.0,
        ..quiet()
    };
    let (_, report) = solve(&ModelNlp::exact(MODEL).unwrap(), &doubled).unwrap();
    assert!((report.scaling.objective - 200.0 / (6.0 * MODEL.a)).abs() <= 1e-15);
}

#[test]
fn the_solution_is_reported_in_the_original_problem() {
    let (sol, report) = solve(&ModelNlp::exact(MODEL).unwrap(), &quiet()).unwrap();
    assert_eq!(report.status, Status::Optimal);
    assert!((sol.x[0] - 1.0).abs() < 1e-7 && (sol.x[1] - 1.0).abs() < 1e-7);
    assert!((sol.objective - 2.0 * MODEL.a).abs() <= 1e-7 * MODEL.a);
    let lambda = -2.0 * MODEL.a / MODEL.b;
    assert!(
        (sol.lambda[0] - lambda).abs() <= 1e-6 * lambda.abs(),
        "λ₁ = {}",
        sol.lambda[0]
    );
    assert!(sol.lambda[1].abs() <= 1e-6, "λ₂ = {}", sol.lambda[1]);
    assert!((sol.constraints[0] - 2.0 * MODEL.b).abs() <= 1e-6 * MODEL.b);
    assert!((sol.constraints[1] - sol.x[0]).abs() <= 1e-12);
    // The unscaled errors are those of the original problem at the solution returned.
    let dual = MODEL.dual_infeasibility(&sol.x, &sol.lambda);
    assert!(report.errors.dual_infeasibility >= dual * (1.0 - 1e-6));
    assert!(report.errors.dual_infeasibility <= 1e-8 * MODEL.a);
}

#[test]
fn errors_part_way_are_unscaled() {
    // With equality rows only, every component of the dual residual comes from (x, λ): the
    // report after two iterations must match the hand computation at the point returned.
    let model = BadlyScaled {
        equality: true,
        c: 1e5,
        ..MODEL
    };
    let settings = Settings {
        max_iter: 2,
        ..quiet()
    };
    let (sol, report) = solve(&ModelNlp::exact(model).unwrap(), &settings).unwrap();
    assert_eq!(report.status, Status::MaxIterations);
    assert!(report.scaling.constraints[1] < 1.0);
    let dual = model.dual_infeasibility(&sol.x, &sol.lambda);
    let e = &report.errors;
    // Rounding: the residual is a difference of terms of size |∇f| ≈ 2a; reporting the scaled
    // problem's residual instead would be off by the factor 1/d_f = 60.
    let terms = 2.0 * model.a * sol.x[0].abs().max(sol.x[1].abs());
    assert!(
        (e.dual_infeasibility - dual).abs() <= 1e-13 * terms && dual > 100.0 * 1e-13 * terms,
        "reported {} vs {dual}",
        e.dual_infeasibility
    );
    let violation = model.violation(&sol.x);
    assert!((e.constraint_violation - violation).abs() <= 1e-10 * violation.max(1e-300));
    assert!(e.constraint_violation > 0.0);
    assert!((sol.objective - model.a * (sol.x[0].powi(2) + sol.x[1].powi(2))).abs() < 1e-9);
}

#[test]
fn callback_snapshots_are_unscaled() {
    let model = BadlyScaled {
        equality: true,
        c: 1e5,
        ..MODEL
    };
    let mut checked = 0;
    let mut callback = |s: &Snapshot<'_>| {
        let f = model.a * (s.x[0].powi(2) + s.x[1].powi(2));
        assert!(
            (s.objective - f).abs() <= 1e-12 * f,
            "iteration {}",
            s.iteration
        );
        let violation = model.violation(s.x);
        assert!((s.constraint_violation - violation).abs() <= 1e-10 * violation.max(1.0));
        let dual = model.dual_infeasibility(s.x, s.lambda);
        let terms = 2.0 * model.a * s.x[0].abs().max(s.x[1].abs());
        assert!(
            (s.dual_infeasibility - dual).abs() <= 1e-13 * terms,
            "iteration {}: {} vs {dual}",
            s.iteration,
            s.dual_infeasibility
        );
        checked += 1;
        Flow::Continue
    };
    let control = SolveControl {
        callback: Some(&mut callback),
        ..SolveControl::default()
    };
    let nlp = ModelNlp::exact(model).unwrap();
    let (_, report) = solve_controlled(&nlp, &quiet(), control).unwrap();
    assert_eq!(report.status, Status::Optimal);
    assert_eq!(checked, report.iterations + 1);
}

#[test]
fn warm_start_from_a_scaled_solution_converges_at_once() {
    let nlp = ModelNlp::exact(MODEL).unwrap();
    let (sol, cold) = solve(&nlp, &quiet()).unwrap();
    let warm = WarmStart {
        mu: Some(1e-9),
        ..WarmStart::from_solution(&sol)
    };
    let control = SolveControl {
        warm_start: Some(&warm),
        ..SolveControl::default()
    };
    let (again, report) = solve_controlled(&nlp, &quiet(), control).unwrap();
    assert_eq!(report.status, Status::Optimal);
    assert!(
        report.iterations < cold.iterations && report.iterations <= 3,
        "warm {} vs cold {}",
        report.iterations,
        cold.iterations
    );
    assert!((again.lambda[0] - sol.lambda[0]).abs() <= 1e-6 * sol.lambda[0].abs());
}
