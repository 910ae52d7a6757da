//! The COPS 3.0 problems at the sizes of COPSBenchmark.jl's tests (`stride_hs::cops::published`),
//! solved by the interior-point method with default settings: each must end Optimal at the
//! COPS 3.0 optimal value (to `stride_hs::cops::PUBLISHED_RTOL`, as those tests compare),
//! feasible to 1e-6.
//!
//! Problems not yet solved so are listed in `KNOWN_FAILURES` with the reason; the test fails if
//! one of them starts to pass (so the list cannot go stale) and if any other problem fails.
//! The reference beside each reason is IPOPT 3.14 (casadi 3.6.7, MUMPS) on the independent
//! Pyomo transcription of `benches/cops/cops_pyomo.py` (`benches/cops/ipopt_reference.json`).

use stride::algorithms::solve;
use stride::solve::{Settings, Solution, Status};
use stride_hs::cops::{self, Cops};

/// Instances that do not reach the COPS value, and why.
const KNOWN_FAILURES: &[(&str, &str)] = &[(
    "camshape-200",
    "another local maximum (area 4.27850; IPOPT 4.27871, COPS 4.2791): the convexity rows are \
     nonconvex and the paths part at iteration 4",
)];

struct Outcome {
    name: &'static str,
    status: Status,
    objective: f64,
    published: Option<f64>,
    tolerance: f64,
    violation: f64,
    iterations: usize,
}

impl Outcome {
    fn passes(&self) -> bool {
        let at_published = self
            .published
            .is_none_or(|f| (self.objective - f).abs() <= self.tolerance);
        self.status == Status::Optimal && at_published && self.violation <= 1e-6
    }
}

fn solve_instance(instance: &'static Cops) -> Outcome {
    let nlp = instance
        .nlp_with(stride::nlp::DerivativeMode::Exact)
        .unwrap_or_else(|e| panic!("{}: {e}", instance.name));
    let settings = Settings {
        print_level: 0,
        ..Settings::default()
    };
    let (solution, report) =
        solve(&*nlp, &settings).unwrap_or_else(|e| panic!("{}: {e}", instance.name));
    Outcome {
        name: instance.name,
        status: solution.status,
        objective: solution.objective,
        published: instance.published_value(),
        tolerance: instance.published_tolerance().unwrap_or(0.0),
        violation: report.errors.constraint_violation,
        iterations: report.iterations,
    }
}

/// `name` solved by the SQP within `max_iter` iterations, Optimal at its published value.
fn sqp_solves_to_the_published_value(name: &str, max_iter: usize) -> Solution {
    let instance = cops::find(name).unwrap();
    let nlp = instance
        .nlp_with(stride::nlp::DerivativeMode::Exact)
        .unwrap();
    let mut settings = Settings {
        print_level: 0,
        max_iter,
        ..Settings::default()
    };
    settings.set("algorithm", "sqp").unwrap();
    let (solution, report) = solve(&*nlp, &settings).unwrap();
    assert_eq!(
        solution.status,
        Status::Optimal,
        "{name}: {} iterations",
        report.iterations
    );
    let published = instance.published_value().unwrap();
    assert!(
        (solution.objective - published).abs() <= instance.published_tolerance().unwrap(),
        "{name}: f = {} against the published {published}",
        solution.objective
    );
    solution
}

/// The robot arm's reduced Hessian is indefinite for most of the SQP's path, by little (its
/// most negative eigenvalue about −5·10⁻⁴) beside much negative curvature across the
/// dynamics rows: with the active-set weight on those rows as small as on the bounds, the
/// shift δ had to cover both, and 600 iterations of steps shortened by δ ≈ 0.2 did not
/// reach the optimum in 30 s (issue 47).
#[test]
fn the_sqp_takes_newton_like_steps_on_the_robot_arm() {
    sqp_solves_to_the_published_value("robot-200", 40);
}

/// The Goddard rocket's rows v(0) = 0, h(0) = 1, m(0) = 1 and m(t_f) = 0.6 pin variables on
/// their bounds, and its objective, the final height, is linear. With λ₀ = 0 the first QP
/// was an LP up to B's shift, whose step raised the final height from 1 to 59; the QP's
/// multipliers split between the pinning rows and the bounds grew to ±10⁴ and beyond, and the
/// SQP ended in a failed restoration at −1.00966 (issue 47). With least-squares multipliers
/// at the start and the pinned bounds left out of the QP it reaches the published optimum,
/// its multipliers of the size of the interior-point method's (‖λ‖∞ ≈ 4.6, ‖z‖∞ < 10⁻²).
#[test]
fn the_sqp_reaches_the_goddard_rockets_optimum_with_bounded_multipliers() {
    let solution = sqp_solves_to_the_published_value("rocket-400", 100);
    let largest = |v: &[f64]| v.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    let z = largest(&solution.z_lower).max(largest(&solution.z_upper));
    assert!(
        largest(&solution.lambda) < 10.0 && z < 1.0,
        "‖λ‖∞ = {}, ‖z‖∞ = {z}",
        largest(&solution.lambda)
    );
}

#[test]
fn every_cops_problem_reaches_its_published_value() {
    let outcomes: Vec<Outcome> = cops::published().into_iter().map(solve_instance).collect();
    for o in &outcomes {
        println!(
            "{:<20} {:>5} it  {:<12} f = {:.8e}  published {:?}",
            o.name,
            o.iterations,
            format!("{:?}", o.status),
            o.objective,
            o.published
        );
    }
    let known = |name: &str| KNOWN_FAILURES.iter().any(|(k, _)| *k == name);
    let failed: Vec<&str> = outcomes
        .iter()
        .filter(|o| !o.passes() && !known(o.name))
        .map(|o| o.name)
        .collect();
    let fixed: Vec<&str> = outcomes
        .iter()
        .filter(|o| o.passes() && known(o.name))
        .map(|o| o.name)
        .collect();
    assert!(
        failed.is_empty(),
        "not solved to the published value: {failed:?}"
    );
    assert!(
        fixed.is_empty(),
        "now solved, remove from KNOWN_FAILURES: {fixed:?}"
    );
}
