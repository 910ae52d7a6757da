//! The gait's optimal cost differentiated in the step's speed V, its length D and the leg's
//! link ratio r (`stride::gait::cost_sensitivity`, the parametric sensitivity of the optimum
//! through DOP853's exact derivatives) against central differences of re-solved optima
//! (relative step 10⁻⁴, each re-solve warm-started from the solved trajectory), TCOT and MCOT,
//! four legs.

use stride::gait::{
    CostKind, GaitOptions, GaitProblem, Leg, LegKind, StepParameter, cost_sensitivity,
    gait_settings, solve_gait, solve_gait_with,
};
use stride::ipm::{Settings, Status};

/// One start at tol 10⁻¹⁰: the optima that sensitivities and designs are checked at.
pub(crate) fn tight_options() -> GaitOptions {
    GaitOptions {
        starts: 1,
        settings: Settings {
            print_level: 0,
            tol: 1e-10,
            ..gait_settings()
        },
        ..GaitOptions::default()
    }
}

#[test]
fn the_optimal_cost_moves_with_speed_step_and_ratio_as_its_sensitivity_says() {
    let options = tight_options();
    for cost in [CostKind::Tcot, CostKind::Mcot] {
        for kind in [
            LegKind::Serial,
            LegKind::Parallel,
            LegKind::Symmetric,
            LegKind::ParallelAsPrinted,
        ] {
            let mut problem = GaitProblem::paper(Leg::new(kind, 2.0).unwrap(), cost);
            problem.nodes = 20;
            let sink = &mut std::io::sink();
            let at = solve_gait(&problem, &options, sink).unwrap();
            assert_eq!(at.status, Status::Optimal, "{cost} {kind}");
            let all = [
                StepParameter::Ratio,
                StepParameter::Speed,
                StepParameter::Step,
            ];
            let s = cost_sensitivity(&problem, &options, &at, &all).unwrap();
            assert!(
                (s.cost - at.cost).abs() <= 1e-9 * at.cost,
                "{cost} {kind}: the parametric optimum {} is not the solved {}",
                s.cost,
                at.cost
            );
            let resolved = |change: &dyn Fn(&mut GaitProblem)| {
                let mut p = problem.clone();
                change(&mut p);
                let warm = [at.trajectory.clone()];
                let mut cold = options.clone();
                cold.starts = 0;
                let r = solve_gait_with(&p, &cold, &warm, &mut std::io::sink()).unwrap();
                // A re-solve at tol 1e-10 may stall just short of it (MCOT serial at r + h
                // ends Acceptable after 29 iterations); its cost is still the reference's.
                assert!(
                    r.status.is_success(),
                    "{cost} {kind} re-solve {:?}",
                    r.status
                );
                r.cost
            };
            let (v, d, r) = (problem.speed, problem.step, 2.0);
            let (hv, hd, hr) = (1e-4 * v, 1e-4 * d, 1e-4 * r);
            let leg = |r: f64| Leg::new(kind, r).unwrap();
            let by_speed =
                (resolved(&|p| p.speed = v + hv) - resolved(&|p| p.speed = v - hv)) / (2.0 * hv);
            let by_step =
                (resolved(&|p| p.step = d + hd) - resolved(&|p| p.step = d - hd)) / (2.0 * hd);
            let by_ratio = (resolved(&|p| p.biped.leg = leg(r + hr))
                - resolved(&|p| p.biped.leg = leg(r - hr)))
                / (2.0 * hr);
            for (what, exact, central) in [
                ("V", s.speed, by_speed),
                ("D", s.step, by_step),
                ("r", s.ratio.unwrap(), by_ratio),
            ] {
                // A consistent leg's MCOT hardly depends on r (its motors deliver F ℓ̇ whatever
                // the links, eq 20; only the cos⁻¹ smoothing sees them), so dJ*/dr is near
                // zero and is measured against its natural scale J*/r.
                let scale = match what {
                    "r" => central.abs().max(at.cost / r),
                    _ => central.abs(),
                };
                let error = (exact - central).abs() / scale;
                let plain = (exact - central).abs() / central.abs();
                println!(
                    "{cost} {kind}: dJ*/d{what} = {exact:.10e}, central {central:.10e}, \
                     {error:.1e} ({plain:.1e} of |central|)"
                );
                assert!(
                    error < 1e-5,
                    "{cost} {kind}: dJ*/d{what} {exact} vs central {central}"
                );
            }
        }
    }
}
