//! The SQP method (`algorithm=sqp`) on problems built to exercise one of its parts: the
//! second-order correction against the Maratos effect, the elastic mode on inconsistent
//! linearisations, local infeasibility, an unbounded QP, and the statuses it shares with the
//! interior-point method.

use stride::ad::{EvalResult, Scalar};
use stride::algorithms::solve_with_output;
use stride::algorithms::{solve, solve_controlled};
use stride::ipm::{Flow, Settings, Snapshot, SolveControl, Status};
use stride::models::{HangingChain, Hs071, Torsion3d};
use stride::nlp::{Block, Bounds, Model, ModelNlp, Structure};
use stride_hs as hs;

fn sqp(options: &[(&str, &str)]) -> Settings {
    let mut s = Settings {
        print_level: 0,
        ..Settings::default()
    };
    s.set("algorithm", "sqp").unwrap();
    for (k, v) in options {
        s.set(k, v).unwrap();
    }
    s
}

/// Powell's example of the Maratos effect (Nocedal & Wright, Example 15.4):
/// min 2(x₁² + x₂² − 1) − x₁ s.t. x₁² + x₂² = 1, solution (1, 0) with f* = −1 and, in
/// IPOPT's sign convention (∇f + λ∇c = 0), λ* = −3/2.
/// From a point on the circle near the solution the full SQP step increases both f and the
/// violation, so the filter and the merit function reject it.
struct Powell {
    angle: f64,
}

impl Model for Powell {
    fn num_variables(&self) -> usize {
        2
    }
    fn num_constraints(&self) -> usize {
        1
    }
    fn constraint_bounds(&self) -> Bounds {
        Bounds::equal(1, 1.0)
    }
    fn start(&self) -> Vec<f64> {
        vec![self.angle.cos(), self.angle.sin()]
    }
    fn objective<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
        Ok((x[0] * x[0] + x[1] * x[1] - 1.0) * 2.0 - x[0])
    }
    fn constraints<D: Scalar>(&self, x: &[D], g: &mut [D]) -> EvalResult<()> {
        g[0] = x[0] * x[0] + x[1] * x[1];
        Ok(())
    }
}

/// With multipliers near λ* the full step from (cos θ, sin θ) is rejected; the second-order
/// correction is taken instead (tag F or H), without backtracking, where with `max_soc=0`
/// the step is cut. Both reach (1, 0).
#[test]
fn the_second_order_correction_overcomes_the_maratos_effect() {
    let nlp = ModelNlp::exact(Powell { angle: 0.3 }).unwrap();
    let warm = stride::ipm::WarmStart {
        x: Powell { angle: 0.3 }.start(),
        lambda: vec![-1.5],
        z_lower: vec![0.0; 2],
        z_upper: vec![0.0; 2],
        mu: None,
    };
    let run = |options: &[(&str, &str)]| {
        let control = SolveControl {
            warm_start: Some(&warm),
            ..SolveControl::default()
        };
        let (sol, report) = solve_controlled(&nlp, &sqp(options), control).unwrap();
        assert_eq!(report.status, Status::Optimal, "{options:?}");
        // tol = 1e-8 leaves a violation of about 2e-10, which f weighs by 2.
        assert!((sol.objective + 1.0).abs() < 1e-9, "f = {}", sol.objective);
        assert!(
            (sol.x[0] - 1.0).abs() < 1e-8 && sol.x[1].abs() < 1e-8,
            "{:?}",
            sol.x
        );
        report
    };
    for globalization in ["filter", "merit"] {
        let corrected = run(&[("sqp_globalization", globalization)]);
        let first = &corrected.history[1];
        assert!(
            matches!(first.tag, 'F' | 'H' | 'M') && first.line_search_trials == 0,
            "{globalization}: first step {:?}",
            first
        );
        let plain = run(&[("sqp_globalization", globalization), ("max_soc", "0")]);
        assert!(
            plain.history[1].line_search_trials > 0,
            "{globalization}: without corrections the full step was not cut: {:?}",
            plain.history[1]
        );
    }
}

/// hs063's linearisation at its start is inconsistent with its bounds (the QP is
/// infeasible; without the elastic mode the solve ended there): the log marks the elastic
/// QP's iteration count with `e`, and the solve reaches f* = 961.7151721 (Hock &
/// Schittkowski 1981).
#[test]
fn the_elastic_mode_gets_past_an_inconsistent_linearisation() {
    let problem = hs::PROBLEMS.iter().find(|p| p.name == "hs063").unwrap();
    let nlp = problem.nlp();
    let settings = Settings {
        print_level: 5,
        ..sqp(&[])
    };
    let mut log = Vec::new();
    let (sol, report) = solve_with_output(&*nlp, &settings, &mut log).unwrap();
    let log = String::from_utf8(log).unwrap();
    let elastic = log.lines().any(|l| {
        l.split_whitespace().any(|w| {
            w.strip_suffix('e')
                .is_some_and(|n| n.parse::<u32>().is_ok())
        })
    });
    assert!(elastic, "no elastic QP in the log:\n{log}");
    assert_eq!(report.status, Status::Optimal);
    assert!(
        (sol.objective - 961.715_172_1).abs() < 1e-6 * 961.7,
        "f = {}",
        sol.objective
    );
}

/// x₁ + x₂ ≥ 3 with x ∈ [0, 1]²: every QP is infeasible, the elastic QP moves to (1, 1)
/// and then cannot reduce the violation 1 any further.
struct Unreachable;

impl Model for Unreachable {
    fn num_variables(&self) -> usize {
        2
    }
    fn num_constraints(&self) -> usize {
        1
    }
    fn variable_bounds(&self) -> Bounds {
        Bounds::uniform(2, 0.0, 1.0)
    }
    fn constraint_bounds(&self) -> Bounds {
        Bounds {
            lower: vec![3.0],
            upper: vec![f64::INFINITY],
        }
    }
    fn start(&self) -> Vec<f64> {
        vec![0.5, 0.2]
    }
    fn objective<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
        Ok(x[0] * x[0] + x[1] * x[1])
    }
    fn constraints<D: Scalar>(&self, x: &[D], g: &mut [D]) -> EvalResult<()> {
        g[0] = x[0] + x[1];
        Ok(())
    }
}

#[test]
fn an_infeasible_problem_ends_as_local_infeasibility_at_the_least_violation() {
    for globalization in ["filter", "merit"] {
        let nlp = ModelNlp::exact(Unreachable).unwrap();
        let (sol, report) = solve(&nlp, &sqp(&[("sqp_globalization", globalization)])).unwrap();
        assert_eq!(report.status, Status::LocalInfeasibility, "{globalization}");
        assert!(
            (sol.x[0] - 1.0).abs() < 1e-8 && (sol.x[1] - 1.0).abs() < 1e-8,
            "{globalization}: {:?}",
            sol.x
        );
        assert!((report.errors.constraint_violation - 1.0).abs() < 1e-8);
    }
}

/// min −x₁ − x₂ s.t. x₁ − x₂ = 0: the QPs are unbounded (the Hessian is 0), the QP solver
/// says so, B gets a diagonal shift, and the steps grow until the iterates diverge.
struct Unbounded;

impl Model for Unbounded {
    fn num_variables(&self) -> usize {
        2
    }
    fn num_constraints(&self) -> usize {
        1
    }
    fn constraint_bounds(&self) -> Bounds {
        Bounds::equal(1, 0.0)
    }
    fn start(&self) -> Vec<f64> {
        vec![0.0, 0.0]
    }
    fn objective<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
        Ok(-x[0] - x[1])
    }
    fn constraints<D: Scalar>(&self, x: &[D], g: &mut [D]) -> EvalResult<()> {
        g[0] = x[0] - x[1];
        Ok(())
    }
}

#[test]
fn an_unbounded_problem_diverges() {
    let nlp = ModelNlp::exact(Unbounded).unwrap();
    let (sol, report) = solve(&nlp, &sqp(&[("diverging_iterates_tol", "1e6")])).unwrap();
    assert_eq!(report.status, Status::Diverging, "{report:?}");
    assert!(sol.x[0] > 1e6 && (sol.x[0] - sol.x[1]).abs() < 1e-6 * sol.x[0]);
}

/// The limits and the callback end an SQP solve as they end an interior-point one.
#[test]
fn limits_and_the_callback_give_the_shared_statuses() {
    let nlp = ModelNlp::exact(Hs071).unwrap();
    let (_, report) = solve(&nlp, &sqp(&[("max_iter", "2")])).unwrap();
    assert_eq!(report.status, Status::MaxIterations);
    assert_eq!(report.iterations, 2);
    let (_, report) = solve(&nlp, &sqp(&[("max_wall_time", "0")])).unwrap();
    assert_eq!(report.status, Status::TimeLimit);
    let mut seen = Vec::new();
    let mut callback = |s: &Snapshot<'_>| {
        seen.push(s.iteration);
        if s.iteration == 2 {
            Flow::Stop
        } else {
            Flow::Continue
        }
    };
    let control = SolveControl {
        callback: Some(&mut callback),
        ..SolveControl::default()
    };
    let (_, report) = solve_controlled(&nlp, &sqp(&[]), control).unwrap();
    assert_eq!(report.status, Status::UserStop);
    assert_eq!(seen, [0, 1, 2]);
    let (sol, report) = solve(&nlp, &sqp(&[("hessian_approximation", "bfgs")])).unwrap();
    assert_eq!(report.status, Status::Optimal);
    assert!((sol.objective - 17.014_017_3).abs() < 1e-6 * 17.0);
}

/// The dense BFGS is the SQP method's: with the interior-point method the error names the
/// option.
#[test]
fn dense_bfgs_is_rejected_for_the_interior_point_method() {
    let mut s = Settings::default();
    s.set("hessian_approximation", "bfgs").unwrap();
    let e = s.validate().unwrap_err().to_string();
    assert!(
        e.contains("hessian_approximation") && e.contains("algorithm=ipm"),
        "{e}"
    );
    assert!(
        sqp(&[("hessian_approximation", "limited-memory")])
            .validate()
            .is_ok()
    );
}

/// Solves the registry problem `name` with the exact-Hessian SQP and returns f and the
/// iteration count, asserting the status is Optimal and f is the published f*.
fn solves_hs_to_f_star(name: &str) -> usize {
    let problem = hs::find(name).unwrap();
    let (sol, report) = solve(&*problem.nlp(), &sqp(&[])).unwrap();
    assert_eq!(report.status, Status::Optimal, "{name}");
    let f_star = problem.reference.f_star;
    assert!(
        (sol.objective - f_star).abs() <= 1e-6 * f_star.abs().max(1.0),
        "{name}: f = {} against f* = {f_star}",
        sol.objective
    );
    report.iterations
}

/// hs064's multipliers are of order 10³–10⁵: clarabel's relative tolerances left its QP
/// multipliers, and so the dual infeasibility, near 1e-5 at every iterate, and the solve ran
/// to max_iter at the optimum. The QP's solution polished on its active set is exact, and
/// the method converges as Newton's method does (15 iterations; the IPM takes 17).
#[test]
fn a_qp_solution_polished_on_its_active_set_lets_the_dual_infeasibility_converge() {
    let iterations = solves_hs_to_f_star("hs064");
    assert!(iterations <= 30, "{iterations} iterations");
}

/// On hs081 clarabel, reused across QPs through its data updates, kept the equilibration of
/// the first QP and stopped with `InsufficientProgress` on later ones of other scales; each
/// failure raised a diagonal shift of the Hessian up to 10⁸ and the solve crawled (1135
/// iterations). A QP that clarabel does not conclude is solved again by a new clarabel
/// solver, equilibrated afresh (16 iterations; the IPM takes 7).
#[test]
fn a_qp_the_reused_clarabel_solver_cannot_conclude_is_solved_afresh() {
    let iterations = solves_hs_to_f_star("hs081");
    assert!(iterations <= 40, "{iterations} iterations");
}

/// min x₂² + 3x₁ + x₁x₂ s.t. x₁ = 0 (a row of one entry), x₁ + x₂ ≥ 1, x₁ ≥ 0: the row pins
/// x₁ on its bound. The solution is (0, 1) with f* = 1, λ₂ = −2 on the inequality, and only
/// λ₁ − z₁ = −2 determined: the set of multipliers is unbounded (z₁ ≥ 0 free), and an
/// interior-point QP solver heads for large z₁ (rocket-400: ±10⁴). The SQP's QP leaves the
/// pinned bound out, so the row's multiplier carries the sum: λ₁ = −2, z₁ = 0.
struct PinnedOnItsBound;

impl Model for PinnedOnItsBound {
    fn num_variables(&self) -> usize {
        2
    }
    fn num_constraints(&self) -> usize {
        2
    }
    fn variable_bounds(&self) -> Bounds {
        Bounds {
            lower: vec![0.0, f64::NEG_INFINITY],
            upper: vec![f64::INFINITY; 2],
        }
    }
    fn constraint_bounds(&self) -> Bounds {
        Bounds {
            lower: vec![0.0, 1.0],
            upper: vec![0.0, f64::INFINITY],
        }
    }
    fn start(&self) -> Vec<f64> {
        vec![0.5, 3.0]
    }
    fn objective<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
        Ok(x[1] * x[1] + x[0] * 3.0 + x[0] * x[1])
    }
    fn constraints<D: Scalar>(&self, x: &[D], g: &mut [D]) -> EvalResult<()> {
        g[0] = x[0];
        g[1] = x[0] + x[1];
        Ok(())
    }
    /// A block per row: the Jacobian's pattern shows row 0 with one entry (a model without a
    /// structure has a dense pattern).
    fn structure(&self) -> Option<Structure> {
        let block = |vars: Vec<usize>, row: usize| Block {
            vars,
            rows: row..row + 1,
            objective: false,
        };
        Some(Structure {
            objective_terms: vec![vec![0, 1]],
            constraint_blocks: vec![block(vec![0], 0), block(vec![0, 1], 1)],
        })
    }
    fn constraint_block<D: Scalar>(&self, k: usize, x: &[D], g: &mut [D]) -> EvalResult<()> {
        g[0] = if k == 0 { x[0] } else { x[0] + x[1] };
        Ok(())
    }
}

#[test]
fn a_row_that_pins_a_variable_on_its_bound_carries_the_whole_multiplier() {
    let nlp = ModelNlp::exact(PinnedOnItsBound).unwrap();
    let (sol, report) = solve(&nlp, &sqp(&[])).unwrap();
    assert_eq!(report.status, Status::Optimal);
    assert!((sol.objective - 1.0).abs() < 1e-10, "f = {}", sol.objective);
    assert!(
        sol.x[0] == 0.0 && (sol.x[1] - 1.0).abs() < 1e-10,
        "{:?}",
        sol.x
    );
    assert_eq!(sol.z_lower[0], 0.0);
    assert!((sol.lambda[0] + 2.0).abs() < 1e-8, "λ = {:?}", sol.lambda);
    assert!((sol.lambda[1] + 2.0).abs() < 1e-8, "λ = {:?}", sol.lambda);
}

/// hs013 (min (x₁ − 2)² + x₂² s.t. (1 − x₁)³ ≥ x₂, x ≥ 0) has its minimiser (1, 0) at a cusp
/// of the feasible set, where no multipliers exist. The QP steps cycle about it with the
/// dual infeasibility between 1 and 2, and the SQP ran to max_iter (3000); it now ends
/// Stalled once 100 iterations have not lowered its best optimality error, near the
/// minimiser, and does not claim success.
#[test]
fn an_sqp_solve_that_stops_making_progress_ends_stalled() {
    let problem = hs::find("hs013").unwrap();
    let (sol, report) = solve(&*problem.nlp(), &sqp(&[])).unwrap();
    assert_eq!(report.status, Status::Stalled);
    assert!(report.iterations < 300, "{} iterations", report.iterations);
    assert!((sol.objective - 1.0).abs() < 1e-2, "f = {}", sol.objective);
}

/// The potential energy of the catenary of length L = 1.5 hanging between (0, 0) and (1, 0):
/// ∫ y ds with y = a cosh((x − ½)/a) − a cosh(1/(2a)) and 2a sinh(1/(2a)) = L, by the
/// midpoint rule on 10⁵ intervals. The chain of N segments lies within O(1/N²) of it.
fn catenary_energy() -> f64 {
    let mut a: f64 = 0.3;
    for _ in 0..100 {
        let f = 2.0 * a * (0.5 / a).sinh() - 1.5;
        let df = 2.0 * (0.5 / a).sinh() - (0.5 / a).cosh() / a;
        a -= f / df;
    }
    let intervals = 100_000;
    (0..intervals)
        .map(|i| {
            let u = ((i as f64 + 0.5) / intervals as f64 - 0.5) / a;
            (a * u.cosh() - a * (0.5 / a).cosh()) * u.cosh() / intervals as f64
        })
        .sum()
}

/// The hanging chain of 1000 segments from its flat start: for 280 iterations the iterates
/// stay at θ ≈ 10⁻⁶, then steps that lengthen the chain in ways its linearised length row
/// does not see lower f past the optimum. Under IPOPT's fixed θ_max the filter took them,
/// θ grew to 10² and the SQP method ran to max_iter (3000 iterations); the funnel narrowed
/// to the θ of the feasible iterations keeps them there (Optimal in about 320). The optimum
/// is the interior-point method's and the catenary's to the discretisation error.
#[test]
fn the_sqp_method_solves_the_hanging_chain_of_1000_segments() {
    let nlp = ModelNlp::exact(HangingChain::new(1000, 1.5).unwrap()).unwrap();
    let (sol, report) = solve(&nlp, &sqp(&[])).unwrap();
    assert_eq!(report.status, Status::Optimal);
    assert!(report.iterations <= 500, "{} iterations", report.iterations);
    let quiet = Settings {
        print_level: 0,
        ..Settings::default()
    };
    let (ipm, ipm_report) = solve(&nlp, &quiet).unwrap();
    assert_eq!(ipm_report.status, Status::Optimal);
    assert!(
        (sol.objective - ipm.objective).abs() <= 1e-9 * ipm.objective.abs(),
        "SQP f = {} against the IPM's {}",
        sol.objective,
        ipm.objective
    );
    let continuous = catenary_energy();
    assert!(
        (sol.objective - continuous).abs() <= 1e-5,
        "f = {} against the catenary's {continuous}",
        sol.objective
    );
}

/// `linear_solver_order` reaches the SQP's own LDLᵀ factorisations (the convexification's
/// inertia test and the polish's faces): on the 3-D torsion QP, a grid where AMD and nested
/// dissection order the Hessian differently, the two orderings reach the same optimum by
/// different roundings. Were the option ignored, the two solves would be the same bits, as
/// `auto` and `amd` are (auto keeps AMD below 10⁴ columns).
#[test]
fn the_sqp_factorisations_follow_linear_solver_order() {
    let nlp = ModelNlp::exact(Torsion3d { cells: 12 }).unwrap();
    let solved = |order: &str| {
        let (sol, report) = solve(&nlp, &sqp(&[("linear_solver_order", order)])).unwrap();
        assert_eq!(report.status, Status::Optimal, "{order}");
        sol
    };
    let (amd, metis) = (solved("amd"), solved("metis"));
    let worst = amd
        .x
        .iter()
        .zip(&metis.x)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-7, "max |x_amd − x_metis| = {worst}");
    assert!(
        (amd.objective - metis.objective).abs() <= 1e-10 * amd.objective.abs(),
        "{} against {}",
        amd.objective,
        metis.objective
    );
    assert!(worst > 0.0, "the orderings gave the same bits");
    assert_eq!(solved("auto").x, amd.x, "auto is AMD at this size");
}
