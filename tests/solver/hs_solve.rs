//! The Hock–Schittkowski set solved by the interior-point method with default settings: each
//! problem must reach the published f* within 1e-6 relative (1e-8 absolute when f* = 0) with
//! constraint violation ≤ 1e-8 and variable-bound violation within the bound relaxation
//! (`bound_relax_factor` = 1e-8 times max(1, |bound|), as IPOPT 3.14 reports it).
//!
//! Problems the solver does not yet solve are listed in `KNOWN_FAILURES` with the reason; the
//! test fails if one of them starts to pass (so the list cannot go stale) and if any other
//! problem fails.

use stride::algorithms::solve;
use stride::ipm::{Settings, Status};
use stride_hs::{self as hs, Problem};

/// Problems whose published f* is not reached, and why. "Same local optimum as IPOPT" means
/// IPOPT 3.14 (casadi 3.6.7, MUMPS, defaults) ends at the same point from the same start
/// (`benches/ipopt_hs/ipopt_reference.json`): these problems have several local minima.
const KNOWN_FAILURES: &[(&str, &str)] = &[
    ("hs002", "same local optimum as IPOPT (f = 4.9412)"),
    (
        "hs013",
        "degenerate constraint at the optimum; IPOPT also stops short (f = 0.9946)",
    ),
    ("hs016", "same local optimum as IPOPT (f = 3.9821)"),
    ("hs020", "same local optimum as IPOPT (f = 40.1987)"),
    ("hs044", "same local optimum as IPOPT (f = -13)"),
    (
        "hs055",
        "another local point (f = 6.6667); IPOPT also misses f* (f = 6.7149)",
    ),
    ("hs057", "same local optimum as IPOPT (f = 0.030648)"),
    ("hs108", "same local optimum as IPOPT (f = -0.67498)"),
];

struct Outcome {
    name: String,
    status: Status,
    objective: f64,
    f_star: f64,
    violation: f64,
    bound_violation: f64,
    largest_bound: f64,
    iterations: usize,
    /// Wall time of the solve, derivative set-up included.
    seconds: f64,
}

impl Outcome {
    fn solved(&self) -> bool {
        let scale = self.f_star.abs();
        let close = if scale == 0.0 {
            self.objective.abs() <= 1e-8
        } else {
            (self.objective - self.f_star).abs() <= 1e-6 * scale
        };
        let relaxation = 1e-8 * self.largest_bound.max(1.0);
        self.status.is_success()
            && close
            && self.violation <= 1e-8
            && self.bound_violation <= relaxation
    }
}

/// Solves every problem with `settings` (print level forced to 0).
struct Runner {
    settings: Settings,
}

impl Runner {
    fn run(settings: Settings) -> Vec<Outcome> {
        let settings = Settings {
            print_level: 0,
            ..settings
        };
        let runner = Runner { settings };
        hs::PROBLEMS.iter().map(|p| runner.outcome(p)).collect()
    }
}

fn print_table(outcomes: &[Outcome]) {
    for o in outcomes {
        println!(
            "{:<6} {:<18} {:>4} it {:>8.2} ms  f = {:<22.15e} f* = {:<14.8e} viol = {:.1e}{}",
            o.name,
            format!("{:?}", o.status),
            o.iterations,
            o.seconds * 1e3,
            o.objective,
            o.f_star,
            o.violation,
            if o.solved() { "" } else { "   <-- not solved" }
        );
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let k = v.len() / 2;
    if v.len() % 2 == 1 {
        v[k]
    } else {
        0.5 * (v[k - 1] + v[k])
    }
}

impl Runner {
    fn outcome(&self, problem: &Problem) -> Outcome {
        let nlp = problem.nlp();
        let bounds = &nlp.info().variable_bounds;
        let finite = bounds
            .lower
            .iter()
            .chain(&bounds.upper)
            .filter(|b| b.is_finite());
        let largest_bound = finite.fold(0.0f64, |a, b| a.max(b.abs()));
        let clock = std::time::Instant::now();
        let (sol, report) = solve(&*nlp, &self.settings).expect("solve starts");
        let seconds = clock.elapsed().as_secs_f64();
        Outcome {
            name: problem.name.to_string(),
            status: report.status,
            objective: sol.objective,
            f_star: problem.reference.f_star,
            violation: report.errors.constraint_violation,
            bound_violation: report.errors.bound_violation,
            largest_bound,
            iterations: report.iterations,
            seconds,
        }
    }
}

#[test]
fn hock_schittkowski_problems_reach_published_optima() {
    let outcomes = Runner::run(Settings::default());
    print_table(&outcomes);
    let mut unexpected = Vec::new();
    for o in &outcomes {
        let known = KNOWN_FAILURES.iter().any(|(n, _)| *n == o.name);
        if o.solved() == known {
            unexpected.push(o.name.clone());
        }
    }
    let solved = outcomes.iter().filter(|o| o.solved()).count();
    println!("solved {solved} of {}", outcomes.len());
    assert!(
        unexpected.is_empty(),
        "unexpected outcomes (update KNOWN_FAILURES or fix): {unexpected:?}"
    );
    assert!(solved >= 40, "only {solved} problems solved");
}

/// The adaptive barrier update (Mehrotra probing, KKT-error globalization) on the same set,
/// side by side with the monotone default. IPOPT 3.14 with `mu_strategy adaptive` (casadi 3.6.7,
/// `benches/ipopt_hs/ipopt_reference_adaptive.json`) reaches f* on 75 of the 82 problems.
#[test]
fn adaptive_barrier_update_solves_the_hs_set() {
    let solved = compare_with_default("mu_strategy", "adaptive");
    assert!(solved >= 70, "adaptive μ solved only {solved} problems");
}

/// L-BFGS (history 6) instead of exact Hessians. IPOPT 3.14 with `hessian_approximation
/// limited-memory` (`benches/ipopt_hs/ipopt_reference_lbfgs.json`) reaches f* on 77 of 82,
/// median 10.5 iterations (9 with exact Hessians).
#[test]
fn limited_memory_bfgs_solves_the_hs_set() {
    let solved = compare_with_default("hessian_approximation", "limited-memory");
    assert!(solved >= 60, "L-BFGS solved only {solved} problems");
}

/// Runs the set with the default settings and with `option = value`, prints the second run's
/// table and a comparison, and returns how many problems the second run solved.
fn compare_with_default(option: &str, value: &str) -> usize {
    let reference = Runner::run(Settings::default());
    let mut settings = Settings::default();
    settings.set(option, value).unwrap();
    let variant = Runner::run(settings);
    print_table(&variant);
    let solved = variant.iter().filter(|o| o.solved()).count();
    let both: Vec<(usize, usize)> = reference
        .iter()
        .zip(&variant)
        .filter(|(r, v)| r.solved() && v.solved())
        .map(|(r, v)| (r.iterations, v.iterations))
        .collect();
    let ratio = median(
        both.iter()
            .map(|&(r, v)| v as f64 / r.max(1) as f64)
            .collect(),
    );
    let median_variant = median(variant.iter().map(|o| o.iterations as f64).collect());
    println!(
        "{option} = {value}: solved {solved} of {}; median iterations {median_variant}; \
         median iteration ratio against the default on the {} solved by both: {ratio:.2}",
        variant.len(),
        both.len()
    );
    solved
}

/// The SQP method (`algorithm=sqp`: exact Hessians made positive definite, clarabel QPs,
/// elastic QPs on inconsistent linearisations, the filter with second-order corrections) on
/// the same set, to the same f* tolerance. Issue 22 asks for 90 % (74 of 82); it solves 77.
/// Beyond the interior-point method's it reaches f* on hs044, hs057 and hs108; it misses,
/// like the interior-point method, hs002, hs016, hs020 and hs055 (other local optima), and
/// hs013 (no KKT point at the optimum: the iterates cycle round the cusp to max_iter).
#[test]
fn sequential_quadratic_programming_solves_the_hs_set() {
    let solved = compare_with_default("algorithm", "sqp");
    assert!(solved >= 77, "SQP solved only {solved} problems");
}

/// The SQP method with the damped BFGS Hessian, dense (`hessian_approximation=bfgs`) and
/// limited-memory (history 6, lifted into the QP): 78 of 82 each.
#[test]
fn sqp_with_damped_bfgs_solves_the_hs_set() {
    for hessian in ["bfgs", "limited-memory"] {
        let mut settings = Settings::default();
        settings.set("algorithm", "sqp").unwrap();
        settings.set("hessian_approximation", hessian).unwrap();
        let outcomes = Runner::run(settings);
        print_table(&outcomes);
        let solved = outcomes.iter().filter(|o| o.solved()).count();
        println!("SQP with {hessian}: solved {solved} of {}", outcomes.len());
        assert!(
            solved >= 78,
            "SQP with {hessian} solved only {solved} problems"
        );
    }
}
