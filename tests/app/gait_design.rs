//! The leg ratio that minimises the optimal cost (`stride::gait::design::design_ratio`,
//! Newton on dJ*/dr from the sensitivity of each optimum) against re-solves of the step: at an
//! interior r* the optima at r*(1 ± 1%) are both higher, and dJ*/dr vanishes there; at an end
//! of the interval the derivative points out of it. The parallel five-bar's MCOT has an
//! independent reference: swapping its links (r → 1/r) mirrors the mechanism and leaves J*
//! unchanged, so r = 1 is stationary.

use crate::gait_sensitivity::tight_options;
use stride::gait::design::{Boundary, DesignOptions, design_ratio};
use stride::gait::{CostKind, GaitProblem, Leg, LegKind, solve_gait_with};

#[test]
fn the_designed_ratio_is_a_minimum_of_the_optimal_cost() {
    let options = tight_options();
    let cases = [
        (LegKind::Serial, CostKind::Tcot),
        (LegKind::Parallel, CostKind::Tcot),
        (LegKind::Symmetric, CostKind::Tcot),
        (LegKind::Parallel, CostKind::Mcot),
        (LegKind::ParallelAsPrinted, CostKind::Mcot),
    ];
    for (kind, cost) in cases {
        let mut problem = GaitProblem::paper(Leg::new(kind, 2.0).unwrap(), cost);
        problem.nodes = 20;
        let d = design_ratio(&problem, &options, &DesignOptions::default()).unwrap();
        println!(
            "{cost} {kind}: r* = {:.8}, J* = {:.10e}, dJ*/dr = {:.2e}, {:?}, {} solves, {:.2} s",
            d.ratio, d.cost, d.dcost_dratio, d.boundary, d.solves, d.seconds
        );
        let at = |r: f64| {
            let mut p = problem.clone();
            p.biped.leg = Leg::new(kind, r).unwrap();
            let mut warm = options.clone();
            warm.starts = 0;
            let sink = &mut std::io::sink();
            let result =
                solve_gait_with(&p, &warm, std::slice::from_ref(&d.result.trajectory), sink)
                    .unwrap();
            assert!(result.status.is_success(), "{cost} {kind} at r = {r}");
            result.cost
        };
        if (kind, cost) == (LegKind::Parallel, CostKind::Mcot) {
            assert!(
                d.boundary.is_none() && (d.ratio - 1.0).abs() < 1e-5,
                "{}",
                d.ratio
            );
        }
        match d.boundary {
            None => {
                let scale = d.cost / d.ratio;
                assert!(
                    d.dcost_dratio.abs() <= 1e-6 * scale,
                    "{cost} {kind}: dJ*/dr = {} at r*",
                    d.dcost_dratio
                );
                for r in [d.ratio * 0.99, d.ratio * 1.01] {
                    let j = at(r);
                    println!("  J*({r:.6}) − J*(r*) = {:.3e}", j - d.cost);
                    assert!(
                        j > d.cost,
                        "{cost} {kind}: J*({r}) = {j} below J*(r*) = {}",
                        d.cost
                    );
                }
            }
            Some(Boundary::Lower) => assert!(d.dcost_dratio > 0.0 && d.ratio == d.interval.0),
            Some(Boundary::Upper) => assert!(d.dcost_dratio < 0.0 && d.ratio == d.interval.1),
        }
    }
}

/// TCOT's step has several local optima at low speeds, and the branch the warm starts follow
/// from the first solve need not stay the lowest: for the parallel leg at V = 0.3 (N = 40, the
/// study's size) it reaches the interval's upper end at J* = 7.7·10⁻³, where a solve from the
/// guesses finds 1.35·10⁻³. The design's J*(r*) must be no higher than a multi-start solve's
/// at the same ratio (an independent solve: the guesses alone, not the design's optimum), and
/// r* the upper end, with dJ*/dr there from the 1.35·10⁻³ optimum itself: re-solved from its
/// primal point alone, the parametric problem that gives the slope reached the 7.7·10⁻³
/// branch, and the slope of another optimum is refused, not used.
#[test]
fn the_design_ends_on_the_lowest_branch_a_multi_start_solve_finds() {
    let mut problem = GaitProblem::paper(Leg::new(LegKind::Parallel, 2.0).unwrap(), CostKind::Tcot);
    problem.speed = 0.3;
    let options = stride::gait::GaitOptions::default();
    let d = design_ratio(&problem, &options, &DesignOptions::default()).unwrap();
    problem.biped.leg = Leg::new(LegKind::Parallel, d.ratio).unwrap();
    let cold = stride::gait::solve_gait(&problem, &options, &mut std::io::sink()).unwrap();
    println!(
        "r* = {:.6} ({:?}), J* = {:.10e} in {} solves; from the guesses: {:.10e}",
        d.ratio, d.boundary, d.cost, d.solves, cold.cost
    );
    assert!(cold.status.is_success());
    assert!(
        d.cost <= cold.cost * (1.0 + 1e-6),
        "the design's J* = {} above the multi-start optimum {} at r* = {}",
        d.cost,
        cold.cost,
        d.ratio
    );
    assert_eq!(d.boundary, Some(Boundary::Upper));
}

/// The symmetric leg's MCOT at V = 0.3 falls with r towards the interval's lower end, where
/// a warm start from r = 2 lands on a higher branch of optima (J* = 0.0377 at r = 0.1133
/// against 0.0248 at r = 0.2, N = 20) with dJ*/dr > 0 there too: the search once ended on it
/// as a "boundary optimum". A trial that rises although dJ*/dr pointed to it is now solved
/// again from the guesses (which find the lower branch, 0.0233) or becomes a barrier. The
/// design must end below an independent multi-start solve at a ratio it passed downhill.
#[test]
fn a_design_does_not_end_on_a_higher_branch_it_stepped_onto() {
    let mut problem =
        GaitProblem::paper(Leg::new(LegKind::Symmetric, 2.0).unwrap(), CostKind::Mcot);
    problem.speed = 0.3;
    problem.nodes = 20;
    let options = stride::gait::GaitOptions::default();
    let d = design_ratio(&problem, &options, &DesignOptions::default()).unwrap();
    let mut passed = problem.clone();
    passed.biped.leg = Leg::new(LegKind::Symmetric, 0.2).unwrap();
    let cold = stride::gait::solve_gait(&passed, &options, &mut std::io::sink()).unwrap();
    println!(
        "r* = {:.6} ({:?}, {:?}), J* = {:.10e} in {} solves; J*(0.2) from the guesses {:.10e}",
        d.ratio, d.boundary, d.limit, d.cost, d.solves, cold.cost
    );
    assert!(cold.status.is_success());
    assert!(
        d.cost < cold.cost,
        "the design's J* = {} at r* = {} is above the optimum {} at r = 0.2",
        d.cost,
        d.ratio,
        cold.cost
    );
    assert!(d.ratio < 0.2, "r* = {}", d.ratio);
}

/// The serial leg's TCOT at V = 0.4 (N = 40, the study's size) falls with r to the interval's
/// upper end. Warm-started from the trajectory alone, the IPM's solve at r = 8.77 left the
/// branch of its neighbour at r = 8.72 (J* = 4.31·10⁻³ against 9.02·10⁻⁴), so did the one from
/// the guesses, and the search stopped at r = 8.72 reporting that the branch ended there. From
/// the neighbour's primal-dual point ([`stride::gait::solve_continued`]) it follows the branch
/// to the end. Reference: the SQP's design, another algorithm, whose warm starts did not leave
/// the branch before either (J* = 8.9376·10⁻⁴ at the upper end).
#[test]
fn a_design_follows_its_branch_where_a_primal_warm_start_left_it() {
    let mut problem = GaitProblem::paper(Leg::new(LegKind::Serial, 2.0).unwrap(), CostKind::Tcot);
    problem.speed = 0.4;
    let design_with = |algorithm: &str| {
        let mut options = stride::gait::GaitOptions::default();
        options.settings.set("algorithm", algorithm).unwrap();
        design_ratio(&problem, &options, &DesignOptions::default()).unwrap()
    };
    let (ipm, sqp) = (design_with("ipm"), design_with("sqp"));
    println!(
        "IPM r* = {:.6} ({:?}, {:?}), J* = {:.10e} in {} solves; SQP r* = {:.6}, J* = {:.10e}",
        ipm.ratio, ipm.boundary, ipm.limit, ipm.cost, ipm.solves, sqp.ratio, sqp.cost
    );
    assert_eq!(sqp.boundary, Some(Boundary::Upper));
    assert_eq!(ipm.boundary, Some(Boundary::Upper), "{:?}", ipm.limit);
    assert!(ipm.limit.is_none(), "{:?}", ipm.limit);
    assert!(
        (ipm.cost - sqp.cost).abs() <= 1e-6 * sqp.cost,
        "IPM J* = {} against the SQP's {}",
        ipm.cost,
        sqp.cost
    );
}
