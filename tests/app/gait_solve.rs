//! Gait optimisation of the paper's minimal biped: both transcriptions reach the same optimum,
//! the MCOT of the headline case matches the paper, and the optimal gait has its shape.

use stride::gait::{
    CostKind, GaitOptions, GaitProblem, GaitResult, Leg, LegKind, Transcription, gait_settings,
    solve_gait,
};
use stride::ipm::{Settings, Status};

fn solve(kind: LegKind, cost: CostKind, nodes: usize, transcription: Transcription) -> GaitResult {
    let mut problem = GaitProblem::paper(Leg::new(kind, 2.0).unwrap(), cost);
    problem.nodes = nodes;
    let options = GaitOptions {
        transcription,
        starts: 1,
        settings: Settings {
            print_level: 0,
            ..gait_settings()
        },
        ..GaitOptions::default()
    };
    let result = solve_gait(&problem, &options, &mut std::io::sink()).unwrap();
    assert_eq!(
        result.status,
        Status::Optimal,
        "{kind:?} {cost:?} {transcription:?}"
    );
    assert!(result.max_violation <= 1e-8);
    result
}

#[test]
fn single_and_multiple_shooting_reach_the_same_optimum() {
    for cost in [CostKind::Tcot, CostKind::McotLeg] {
        let single = solve(LegKind::Serial, cost, 10, Transcription::Single);
        let multiple = solve(LegKind::Serial, cost, 10, Transcription::Multiple);
        let rel = (single.cost - multiple.cost).abs() / multiple.cost;
        println!(
            "{cost}: single {:.12} ({} it), multiple {:.12} ({} it), rel diff {rel:.1e}",
            single.cost, single.iterations, multiple.cost, multiple.iterations
        );
        assert!(rel <= 1e-6, "{cost}: {} vs {}", single.cost, multiple.cost);
        let (a, b) = (&single.trajectory.force, &multiple.trajectory.force);
        for (i, (fa, fb)) in a.iter().zip(b).enumerate() {
            assert!((fa - fb).abs() <= 1e-4, "{cost}: F[{i}] {fa} vs {fb}");
        }
    }
}

#[test]
fn headline_mcot_matches_the_paper_and_has_its_shape() {
    // Paper (Sec. IV): MCOT = 0.0823 at V = 0.7, D = 0.5, for every leg.
    let r = solve(LegKind::Serial, CostKind::Mcot, 40, Transcription::Multiple);
    let rel = (r.cost - 0.0823).abs() / 0.0823;
    println!(
        "MCOT serial r = 2, N = 40: {:.6} ({:.2}% from 0.0823)",
        r.cost,
        100.0 * rel
    );
    assert!(rel <= 0.02, "MCOT {}", r.cost);
    let t = &r.trajectory;
    let n = t.x.len() - 1;
    let length = |i: usize| t.x[i].hypot(t.y[i]);
    // Leg at full extension at both ends of stance.
    for i in [0, n] {
        assert!((length(i) - 1.0).abs() <= 1e-6, "ℓ[{i}] = {}", length(i));
    }
    // Near-constant leg length in between (an inverted-pendulum-like vault).
    let shortest = (0..=n).map(length).fold(f64::INFINITY, f64::min);
    assert!(shortest > 0.95, "leg shortens to {shortest}");
    // Foot strike: the leg is compressed against the force (negative power F·ℓ̇ < 0) right
    // after touch-down; push-off: positive power before lift-off.
    let power = |i: usize| t.force[i] * (t.x[i] * t.vx[i] + t.y[i] * t.vy[i]) / length(i);
    assert!(power(1) < 0.0, "foot-strike power {}", power(1));
    assert!(power(n - 1) > 0.0, "push-off power {}", power(n - 1));
}

/// AD against central differences for both transcriptions at a perturbed start. The FD step is
/// 1e-7, not the default 6e-6: near full extension the ε_acos = 1e-4 smoothing gives the
/// functions curvature on a 1e-4 scale, and the step sweep of `stride gradcheck --model gait`
/// shows the central-difference error falling as h² to 3e-8 at h = 1e-7 before rounding grows.
/// The perturbation radius 0.05 keeps the leg near its working range. AD differentiates the
/// discrete scheme on its own step sequence; a perturbed input may change that sequence, and
/// the function jumps by the order of DOP853's tolerance (1e-12): a jump of 7e-14 in the
/// objective moves a central difference at h = 1e-7 by 4e-7. So the threshold is 1e-3
/// relative with 1e-3 as the floor of the denominator, i.e. |FD − AD| ≤ 1e-6 on entries below
/// 1e-3; a wrong derivative term is off by far more. (The exact comparison with dense AD is
/// `gait_condensed.rs`.)
#[test]
fn gait_derivatives_match_central_differences() {
    use stride::ad::fd::Scheme;
    use stride::nlp::check::{CheckOptions, CheckPoint, check_derivatives};
    use stride::ocp::OcpNlp;
    let mut problem = GaitProblem::paper(Leg::new(LegKind::Serial, 2.0).unwrap(), CostKind::Tcot);
    problem.nodes = 6;
    let options = CheckOptions {
        point: CheckPoint::Perturbed {
            radius: 0.05,
            seed: 7,
        },
        scheme: Scheme::Central,
        step: 1e-7,
        tol: 1e-3,
        second_order: false,
        sweep: false,
    };
    let nlp = |kind| OcpNlp::new(problem.model(kind).unwrap()).unwrap();
    for report in [
        check_derivatives(&nlp(Transcription::Multiple), &options).unwrap(),
        check_derivatives(&nlp(Transcription::Single), &options).unwrap(),
    ] {
        println!(
            "{}: {} entries, max rel error {:.2e}",
            report.problem,
            report.entries.len(),
            report.max_rel_error
        );
        assert_eq!(
            report.flagged,
            0,
            "{}: {:?}",
            report.problem,
            &report.entries[..3]
        );
        assert_eq!(report.missing_from_pattern, 0);
    }
}

#[test]
fn low_speed_mcot_start_converges_without_stalling() {
    // MCOT, serial leg, V = 0.4, N = 40, guess 1. When the interval costs were variables tied
    // to the integration by equality rows, the iterates traded violation of those rows for a
    // negative objective and this start took 774 iterations (249 with the δ_w floor of
    // `gait_settings`). With the costs computed by the interval blocks it takes 60, with or
    // without the floor, to the same optimum.
    let mut problem = GaitProblem::paper(Leg::new(LegKind::Serial, 2.0).unwrap(), CostKind::Mcot);
    problem.speed = 0.4;
    let solve = |trigger: usize| {
        let options = GaitOptions {
            starts: 1,
            settings: Settings {
                print_level: 0,
                backtrack_perturbation_trigger: trigger,
                ..gait_settings()
            },
            ..GaitOptions::default()
        };
        let start = stride::gait::solve_guess(&problem, &options, 1, &mut std::io::sink()).unwrap();
        stride::gait::best_of(&problem, &options, vec![start]).unwrap()
    };
    let (plain, floored) = (solve(0), solve(4));
    println!(
        "trigger 0: {} it, {:.10}; trigger 4: {} it, {:.10}",
        plain.iterations, plain.cost, floored.iterations, floored.cost
    );
    for r in [&plain, &floored] {
        assert_eq!(r.status, Status::Optimal);
        assert!(r.iterations <= 100, "{} iterations", r.iterations);
        // The multi-start optimum of this case (4 starts, all agreeing).
        assert!(
            (r.cost - 0.036980259574).abs() <= 1e-8 * r.cost,
            "{}",
            r.cost
        );
    }
}

/// The SQP method (the paper's solver family) reaches the interior-point method's optimum of
/// the paper's problem at N = 20, TCOT and MCOT, serial leg, from the same start, within
/// 1e-6 relative (issue 22; the full table for three legs and N = 20, 40 is in
/// benches/README.md).
#[test]
fn sqp_reaches_the_interior_point_optimum_of_the_gait() {
    for cost in [CostKind::Tcot, CostKind::Mcot] {
        let mut problem = GaitProblem::paper(Leg::new(LegKind::Serial, 2.0).unwrap(), cost);
        problem.nodes = 20;
        let solve_with = |algorithm: &str| {
            let mut settings = Settings {
                print_level: 0,
                ..gait_settings()
            };
            settings.set("algorithm", algorithm).unwrap();
            let options = GaitOptions {
                starts: 1,
                settings,
                ..GaitOptions::default()
            };
            solve_gait(&problem, &options, &mut std::io::sink()).unwrap()
        };
        let (ipm, sqp) = (solve_with("ipm"), solve_with("sqp"));
        assert!(sqp.status.is_success(), "{cost:?}: {:?}", sqp.status);
        assert!(sqp.max_violation <= 1e-8);
        let rel = (sqp.cost - ipm.cost).abs() / ipm.cost;
        assert!(
            rel <= 1e-6,
            "{cost:?}: SQP {} vs IPM {}",
            sqp.cost,
            ipm.cost
        );
    }
}

/// MCOT, parallel-as-printed leg, r = 2, V = 0.9, N = 20 has two strict local minimisers,
/// 0.39002 and 0.39031 (F₀ at its upper bound or at its lower one). The IPM reaches the lower
/// from each of the first eight guesses, the SQP from three of them (guesses 2, 3 and 6), so
/// the study's four starts, not two, give both solvers its optimum (`StudyOptions::quick`;
/// the two-start SQP's cost is printed, not asserted: a better SQP may reach it from two).
#[test]
fn four_starts_give_the_sqp_the_interior_point_optimum_where_two_do_not() {
    let mut problem = GaitProblem::paper(
        Leg::new(LegKind::ParallelAsPrinted, 2.0).unwrap(),
        CostKind::Mcot,
    );
    problem.nodes = 20;
    problem.speed = 0.9;
    let solve_with = |algorithm: &str, starts: usize| {
        let mut settings = Settings {
            print_level: 0,
            ..gait_settings()
        };
        settings.set("algorithm", algorithm).unwrap();
        let options = GaitOptions {
            starts,
            settings,
            ..GaitOptions::default()
        };
        solve_gait(&problem, &options, &mut std::io::sink()).unwrap()
    };
    let ipm = solve_with("ipm", 2);
    let (two, four) = (solve_with("sqp", 2), solve_with("sqp", 4));
    println!(
        "IPM {:.10}; SQP from 2 starts {:.10}, from 4 {:.10} ({})",
        ipm.cost, two.cost, four.cost, four.best_start
    );
    assert_eq!(ipm.starts_agreed, 2);
    assert!(four.status.is_success() && four.max_violation <= 1e-8);
    assert!((four.cost - ipm.cost).abs() <= 1e-6 * ipm.cost);
}

/// MCOT, parallel-as-printed leg, r = 2, V = 0.4, N = 40, guess 1, by the SQP from λ₀ = 0
/// (`constr_mult_init_max=0`): from about iteration 50 the filter rejected every trial and the
/// merit fallback took α ≈ 10⁻¹⁰, which left x as it was up to rounding, so the next iteration
/// was the same one: 2950 of them to max_iter (100 s of the full paper study's 183). Such a
/// step counts as a tiny step since, and two in a row ended the start (`TinyStep`); with the
/// face step's active-set changes (`sqp::polish`) the start now reaches the optimum instead.
/// Either way it must end well before max_iter, at the IPM's optimum if it claims one
/// (`below_rounding` itself: `sqp::line_search`'s tests).
#[test]
fn an_sqp_start_whose_steps_no_longer_move_x_ends_instead_of_repeating_its_iterate() {
    let leg = Leg::new(LegKind::ParallelAsPrinted, 2.0).unwrap();
    let mut problem = GaitProblem::paper(leg, CostKind::Mcot);
    problem.speed = 0.4;
    let mut settings = Settings {
        print_level: 0,
        ..gait_settings()
    };
    settings.set("algorithm", "sqp").unwrap();
    settings.set("constr_mult_init_max", "0").unwrap();
    let options = GaitOptions {
        starts: 1,
        settings,
        ..GaitOptions::default()
    };
    let start = stride::gait::solve_guess(&problem, &options, 1, &mut std::io::sink()).unwrap();
    let result = stride::gait::best_of(&problem, &options, vec![start]).unwrap();
    assert!(result.iterations < 300, "{} iterations", result.iterations);
    match result.status {
        Status::TinyStep => {}
        Status::Optimal => {
            let ipm = GaitOptions {
                starts: 4,
                ..GaitOptions::default()
            };
            let reference = solve_gait(&problem, &ipm, &mut std::io::sink()).unwrap();
            let rel = (result.cost - reference.cost).abs() / reference.cost;
            assert!(rel <= 1e-6, "SQP {} vs IPM {}", result.cost, reference.cost);
        }
        other => panic!("ended {other:?}"),
    }
}
