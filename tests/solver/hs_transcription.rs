//! Transcription checks of the Hock–Schittkowski set that need no solver: the published x*
//! gives the published f* and is feasible, the start point gives the published f(x0), every
//! model is a valid `ModelNlp` whose exact derivatives (first and second order) agree with
//! finite differences, and the set is large enough with unique names.

use stride::nlp::check::{CheckOptions, check_derivatives};
use stride::nlp::{DerivativeMode, Nlp};
use stride_hs::{self as hs, Problem};

/// Relative tolerance on f(x*) against f*. A transcription slip (a wrong coefficient, sign or
/// exponent) moves f(x*) far more than this.
const F_STAR_REL: f64 = 1e-6;
/// Absolute tolerance on f(x*) when f* = 0 (the minimisers are then given exactly).
const F_STAR_ABS: f64 = 1e-8;
/// The published x* are printed with at least 7 significant digits, so each entry is off by at
/// most half a unit in the 7th digit, 5e-7 relative. At a constrained optimum ∇f ≠ 0 and that
/// rounding moves f by up to Σ |∂f/∂x_i| · 5e-7 |x_i| to first order; this allowance is added
/// to the 1e-6 relative tolerance (it matters only where f* is small against |∇f|·|x|, e.g.
/// HS077, and stays far below the effect of a slip).
const X_STAR_DIGITS_REL: f64 = 5e-7;
/// Largest bound or constraint violation at the published x*, each relative to the natural
/// scale of the row: max(1, |bound|, Σ_i |∂g_j/∂x_i| |x_i|). The last term is what a relative
/// perturbation of x changes g_j by, so rounding x* to 7 digits (5e-7 relative) violates a
/// constraint by at most ≈ 5e-7 of it; 1e-5 leaves a factor of 20 for printed x* that are
/// themselves only accurate to the solver tolerance of the source.
const VIOLATION: f64 = 1e-5;
/// Relative tolerance on f(x0) against its published value (plus half a unit in the last
/// printed digit, the rounding of the published value itself).
const F_START_REL: f64 = 1e-8;

fn objective(nlp: &dyn Nlp, x: &[f64]) -> f64 {
    nlp.objective(x).expect("objective evaluates")
}

/// Largest scaled violation of the variable and constraint bounds at x (see [`VIOLATION`]).
fn violation(nlp: &dyn Nlp, x: &[f64]) -> f64 {
    let info = nlp.info();
    let scaled = |v: f64, lo: f64, hi: f64, scale: f64| {
        let below = (lo - v) / lo.abs().max(scale);
        let above = (v - hi) / hi.abs().max(scale);
        below.max(above).max(0.0)
    };
    let xb = &info.variable_bounds;
    let mut worst = 0.0f64;
    for (i, &xi) in x.iter().enumerate() {
        worst = worst.max(scaled(xi, xb.lower[i], xb.upper[i], 1.0));
    }
    let m = info.m();
    let mut g = vec![0.0; m];
    nlp.constraints(x, &mut g).expect("constraints evaluate");
    let pattern = nlp.jacobian_pattern();
    let mut values = vec![0.0; pattern.nnz()];
    nlp.jacobian(x, &mut values).expect("jacobian evaluates");
    let mut row_scale = vec![1.0f64; m];
    for ((r, c), v) in pattern.entries().zip(&values) {
        row_scale[r] += (v * x[c]).abs();
    }
    let gb = &info.constraint_bounds;
    for j in 0..m {
        worst = worst.max(scaled(g[j], gb.lower[j], gb.upper[j], row_scale[j]));
    }
    worst
}

/// First-order change of f when every x_i moves by X_STAR_DIGITS_REL · |x_i|.
fn rounding_allowance(nlp: &dyn Nlp, x: &[f64]) -> f64 {
    let mut grad = vec![0.0; x.len()];
    nlp.gradient(x, &mut grad).expect("gradient evaluates");
    grad.iter()
        .zip(x)
        .map(|(gi, xi)| (gi * xi).abs() * X_STAR_DIGITS_REL)
        .sum()
}

/// Collects one line per failing problem.
#[derive(Default)]
struct Failures {
    checked: usize,
    lines: Vec<String>,
}

impl Failures {
    fn assert_none(&self, what: &str) {
        assert!(
            self.lines.is_empty(),
            "{what}: {} of {} problems fail:\n{}",
            self.lines.len(),
            self.checked,
            self.lines.join("\n")
        );
    }
}

/// f(x*) = f* and x* feasible, for a problem with a published x*.
fn check_optimum(problem: &Problem, failures: &mut Failures) {
    let Some(x_star) = problem.reference.x_star else {
        return;
    };
    failures.checked += 1;
    let name = problem.name;
    let nlp = problem.nlp();
    if x_star.len() != nlp.info().n() {
        failures
            .lines
            .push(format!("{name}: x* has the wrong length"));
        return;
    }
    let f = objective(&*nlp, x_star);
    let f_star = problem.reference.f_star;
    let ok = if f_star == 0.0 {
        f.abs() <= F_STAR_ABS
    } else {
        let tol = F_STAR_REL * f_star.abs() + rounding_allowance(&*nlp, x_star);
        (f - f_star).abs() <= tol
    };
    if !ok {
        let rel = (f - f_star).abs() / f_star.abs().max(1e-300);
        failures.lines.push(format!(
            "{name}: f(x*) = {f:.12e}, f* = {f_star:.12e} (rel {rel:.1e})"
        ));
    }
    let v = violation(&*nlp, x_star);
    if v > VIOLATION {
        failures.lines.push(format!(
            "{name}: scaled violation {v:.2e} at the published x*"
        ));
    }
}

/// Runs `check` on every problem of the set.
fn check_all(check: fn(&Problem, &mut Failures)) -> Failures {
    let mut failures = Failures::default();
    for problem in hs::PROBLEMS {
        check(problem, &mut failures);
    }
    failures
}

#[test]
fn published_optimum_gives_published_value_and_is_feasible() {
    let failures = check_all(check_optimum);
    failures.assert_none("f(x*) = f* and feasibility");
    assert!(
        failures.checked >= 40,
        "only {} x* checked",
        failures.checked
    );
}

/// f(x0) equals the published value, where one is published.
fn check_start(problem: &Problem, failures: &mut Failures) {
    let reference = &problem.reference;
    let Some(published) = reference.f_start_value() else {
        return;
    };
    failures.checked += 1;
    let rounding = reference.f_start_rounding().unwrap_or(0.0);
    let nlp = problem.nlp();
    let f0 = objective(&*nlp, &nlp.info().start);
    let tol = F_START_REL * published.abs().max(1e-300) + rounding;
    if (f0 - published).abs() > tol {
        failures.lines.push(format!(
            "{}: f(x0) = {f0:.12e}, published {}",
            problem.name,
            reference.f_start.unwrap_or_default()
        ));
    }
}

#[test]
fn start_point_gives_published_start_value() {
    let failures = check_all(check_start);
    failures.assert_none("f(x0)");
    assert!(
        failures.checked >= 30,
        "only {} f(x0) checked",
        failures.checked
    );
}

/// The model is valid and its exact first and second derivatives agree with finite differences.
fn check_model_derivatives(problem: &Problem, failures: &mut Failures) {
    failures.checked += 1;
    let name = problem.name;
    let nlp = match problem.nlp_with(DerivativeMode::Exact) {
        Ok(nlp) => nlp,
        Err(e) => {
            failures.lines.push(format!("{name}: invalid model: {e}"));
            return;
        }
    };
    let options = CheckOptions {
        second_order: true,
        sweep: false,
        ..Default::default()
    };
    match check_derivatives(&*nlp, &options) {
        Ok(report) if report.passed() => {}
        Ok(report) => {
            let worst: Vec<String> = report
                .entries
                .iter()
                .filter(|e| e.flagged)
                .take(3)
                .map(|e| format!("{} ad {:e} fd {:e}", e.name, e.ad, e.fd))
                .collect();
            failures.lines.push(format!(
                "{name}: {} flagged: {}",
                report.flagged,
                worst.join("; ")
            ));
        }
        Err(e) => failures.lines.push(format!("{name}: check failed: {e}")),
    }
}

#[test]
fn every_model_is_valid_and_its_derivatives_match_finite_differences() {
    check_all(check_model_derivatives).assert_none("derivative check");
}

#[test]
fn at_least_45_problems_with_unique_names_in_order() {
    let names: Vec<&str> = hs::PROBLEMS.iter().map(|p| p.name).collect();
    assert!(names.len() >= 45, "only {} problems", names.len());
    let mut sorted = names.clone();
    sorted.sort();
    sorted.dedup();
    assert_eq!(sorted, names, "names must be unique and in order");
    for problem in hs::PROBLEMS {
        assert_eq!(problem.nlp().info().name, problem.name);
        assert_eq!(hs::find(problem.name).map(|p| p.name), Some(problem.name));
    }
    assert!(hs::find("hs999").is_none());
}
