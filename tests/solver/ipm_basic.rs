//! The interior-point solver on small problems with known optima, both linear solvers, and
//! bad input.

use stride::ad::{EvalResult, Scalar};
use stride::algorithms::solve;
use stride::ipm::{MuStrategy, Settings, Status};
use stride::models::{ChainedRosenbrock, HangingChain, Hs071};
use stride::nlp::{Bounds, Model, ModelNlp};

fn quiet() -> Settings {
    Settings {
        print_level: 0,
        ..Settings::default()
    }
}

#[test]
fn hs071_reaches_the_published_optimum_with_every_linear_solver() {
    for solver in ["faer", "dense", "multifrontal"] {
        let settings = Settings {
            linear_solver: solver.parse().unwrap(),
            ..quiet()
        };
        let nlp = ModelNlp::exact(Hs071).unwrap();
        let (sol, report) = solve(&nlp, &settings).unwrap();
        assert_eq!(report.status, Status::Optimal, "{solver}");
        // f* = 17.0140173 (Hock & Schittkowski 1981, problem 71).
        assert!(
            (sol.objective - 17.014_017_3).abs() < 1e-6 * 17.0,
            "{solver}: {}",
            sol.objective
        );
        let x_star = [1.0, 4.742_999_6, 3.821_149_9, 1.379_408_3];
        for (x, xs) in sol.x.iter().zip(x_star) {
            assert!((x - xs).abs() < 1e-5, "{solver}: x = {:?}", sol.x);
        }
        assert!(report.errors.constraint_violation <= 1e-8);
        assert!(
            report.iterations < 20,
            "{solver}: {} iterations",
            report.iterations
        );
    }
}

#[test]
fn unconstrained_chained_rosenbrock_reaches_zero() {
    /// The chained Rosenbrock objective alone (no constraints).
    struct Plain(usize);
    impl Model for Plain {
        fn num_variables(&self) -> usize {
            self.0
        }
        fn start(&self) -> Vec<f64> {
            ChainedRosenbrock { n: self.0 }.start()
        }
        fn objective<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
            ChainedRosenbrock { n: self.0 }.objective(x)
        }
    }
    // For n = 3 the chained Rosenbrock function has a single minimiser, x = 1 (for
    // 4 ≤ n ≤ 7 there is a second local one near x_1 = −1; Kok & Sandrock 2009).
    let (sol, report) = solve(&ModelNlp::exact(Plain(3)).unwrap(), &quiet()).unwrap();
    assert_eq!(report.status, Status::Optimal);
    assert!(sol.objective.abs() < 1e-12, "f = {}", sol.objective);
    assert!(sol.x.iter().all(|x| (x - 1.0).abs() < 1e-6), "{:?}", sol.x);
}

#[test]
fn hanging_chain_approaches_the_catenary() {
    // For L = 1.5 the catenary parameter a solves 2a sinh(1/(2a)) = 1.5; its lowest point is
    // a − a cosh(1/(2a)). The discrete chain with N = 100 lies within O(1/N²) of it.
    let mut a: f64 = 0.3;
    for _ in 0..100 {
        let f = 2.0 * a * (0.5 / a).sinh() - 1.5;
        let df = 2.0 * (0.5 / a).sinh() - (0.5 / a).cosh() / a;
        a -= f / df;
    }
    let lowest = a - a * (0.5 / a).cosh();
    let chain = HangingChain::new(100, 1.5).unwrap();
    let (sol, report) = solve(&ModelNlp::exact(chain).unwrap(), &quiet()).unwrap();
    assert_eq!(report.status, Status::Optimal);
    let y_min = sol.x.iter().copied().fold(f64::INFINITY, f64::min);
    assert!(
        (y_min - lowest).abs() < 2e-3,
        "lowest point {y_min} vs catenary {lowest}"
    );
    assert!(report.errors.constraint_violation <= 1e-8);
}

/// min (x − 2)² s.t. x ≤ 1: the bound is active, with multiplier z_U = 2.
struct ActiveBound;

impl Model for ActiveBound {
    fn num_variables(&self) -> usize {
        1
    }
    fn variable_bounds(&self) -> Bounds {
        Bounds::uniform(1, f64::NEG_INFINITY, 1.0)
    }
    fn start(&self) -> Vec<f64> {
        vec![0.0]
    }
    fn objective<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
        Ok((x[0] - 2.0) * (x[0] - 2.0))
    }
}

#[test]
fn active_bound_has_the_right_multiplier() {
    let (sol, report) = solve(&ModelNlp::exact(ActiveBound).unwrap(), &quiet()).unwrap();
    assert_eq!(report.status, Status::Optimal);
    assert!((sol.x[0] - 1.0).abs() < 1e-7);
    assert!(
        (sol.z_upper[0] - 2.0).abs() < 1e-6,
        "z_U = {}",
        sol.z_upper[0]
    );
}

#[test]
fn report_serialises_and_counts_work() {
    let (_, report) = solve(&ModelNlp::exact(Hs071).unwrap(), &quiet()).unwrap();
    let json = serde_json::to_value(&report).unwrap();
    assert_eq!(json["status"], "optimal");
    assert_eq!(
        json["history"].as_array().unwrap().len(),
        report.iterations + 1
    );
    assert!(report.evaluations.hessian >= report.iterations);
    assert!(report.linear_algebra.factorizations >= report.iterations);
    assert_eq!(report.message, "Optimal Solution Found.");
}

#[test]
fn log_has_ipopt_columns_and_exit_line() {
    let mut out = Vec::new();
    let settings = Settings {
        print_level: 5,
        ..Settings::default()
    };
    stride::algorithms::solve_with_output(&ModelNlp::exact(Hs071).unwrap(), &settings, &mut out)
        .unwrap();
    let text = String::from_utf8(out).unwrap();
    assert!(text.contains(
        "iter    objective    inf_pr   inf_du lg(mu)  ||d||  lg(rg) alpha_du alpha_pr  ls"
    ));
    assert!(text.contains("Total number of variables............................:        4"));
    assert!(text.contains("EXIT: Optimal Solution Found."));
}

#[test]
fn bad_settings_are_rejected_with_the_option_named() {
    let mut s = Settings::default();
    let e = s.set("tol", "-1").unwrap_err().to_string();
    assert!(e.contains("invalid value '-1' for option 'tol'"), "{e}");
    let e = s.set("nonsense", "1").unwrap_err().to_string();
    assert_eq!(e, "unknown option 'nonsense'");
    let e = s.set("linear_solver", "ma57").unwrap_err().to_string();
    assert!(e.contains("must be one of: faer, dense"), "{e}");
    let e = s.set("mu_strategy", "adaptiv").unwrap_err().to_string();
    assert_eq!(
        e,
        "invalid value 'adaptiv' for option 'mu_strategy': must be one of: monotone, adaptive"
    );
    assert_eq!(
        s.mu_strategy,
        MuStrategy::Monotone,
        "a rejected value changes nothing"
    );
    s.set("mu_strategy", "adaptive").unwrap();
    assert_eq!(s.get("mu_strategy").as_deref(), Some("adaptive"));
    let e = s.set("algorithm", "snopt").unwrap_err().to_string();
    assert_eq!(
        e,
        "invalid value 'snopt' for option 'algorithm': must be one of: ipm, sqp"
    );
    s.set("algorithm", "sqp").unwrap();
    assert_eq!(stride::algorithms::algorithm(s.algorithm).name(), "sqp");
    s.set("algorithm", "ipm").unwrap();
    assert_eq!(stride::algorithms::algorithm(s.algorithm).name(), "ipm");
    let dir = std::env::temp_dir().join(format!("stride-opt-{}", std::process::id()));
    std::fs::write(&dir, "tol 1e-9  # tighter\n\nmax_iter abc\n").unwrap();
    let e = s.apply_options_file(&dir).unwrap_err().to_string();
    assert!(
        e.contains(":3: invalid value 'abc' for option 'max_iter'"),
        "{e}"
    );
    assert_eq!(s.tol, 1e-9);
    std::fs::remove_file(&dir).ok();
}

/// Settings built as a struct literal never pass through `set`; the solve validates every
/// declared range itself and names the option.
#[test]
fn out_of_range_struct_literal_settings_are_rejected_by_the_solve() {
    let nlp = ModelNlp::exact(Hs071).unwrap();
    let cases = [
        (
            Settings {
                bound_frac: 0.7,
                ..quiet()
            },
            "invalid value '0.7' for option 'bound_frac': must be in [",
        ),
        (
            Settings {
                tol: f64::NAN,
                ..quiet()
            },
            "invalid value 'NaN' for option 'tol'",
        ),
        (
            Settings {
                print_level: 13,
                ..quiet()
            },
            "invalid value '13' for option 'print_level': must be in [0, 12]",
        ),
    ];
    for (settings, expected) in cases {
        let e = solve(&nlp, &settings).unwrap_err().to_string();
        assert!(e.contains(expected), "{e}");
    }
}

/// A hand-written NLP whose patterns do not fit its dimensions or their order is refused
/// before anything indexes with them.
#[test]
fn hand_written_nlp_with_a_bad_pattern_is_an_error_not_a_panic() {
    use stride::ad::{EvalResult, SparsityPattern};
    use stride::nlp::{Bounds, Nlp, ProblemInfo};
    struct Patterned {
        info: ProblemInfo,
        jacobian: SparsityPattern,
        hessian: SparsityPattern,
    }
    impl Nlp for Patterned {
        fn info(&self) -> &ProblemInfo {
            &self.info
        }
        fn objective(&self, x: &[f64]) -> EvalResult<f64> {
            Ok(x[0] * x[0] + x[1] * x[1])
        }
        fn gradient(&self, x: &[f64], g: &mut [f64]) -> EvalResult<()> {
            g.copy_from_slice(&[2.0 * x[0], 2.0 * x[1]]);
            Ok(())
        }
        fn constraints(&self, x: &[f64], c: &mut [f64]) -> EvalResult<()> {
            c[0] = x[0] + x[1];
            Ok(())
        }
        fn jacobian_pattern(&self) -> &SparsityPattern {
            &self.jacobian
        }
        fn jacobian(&self, _: &[f64], values: &mut [f64]) -> EvalResult<()> {
            values.fill(1.0);
            Ok(())
        }
        fn hessian_pattern(&self) -> &SparsityPattern {
            &self.hessian
        }
        fn hessian(&self, _: &[f64], s: f64, _: &[f64], values: &mut [f64]) -> EvalResult<()> {
            values.fill(2.0 * s);
            Ok(())
        }
    }
    let pattern = |nrows, ncols, rows: &[usize], cols: &[usize]| {
        SparsityPattern::new(nrows, ncols, rows.to_vec(), cols.to_vec())
    };
    // Indices that do not form a pattern are refused when the pattern is built.
    let refused = [
        (
            pattern(1, 2, &[0, 3], &[0, 1]),
            "entry 1, (3, 1), is out of range of a 1 x 2 pattern",
        ),
        (
            pattern(1, 2, &[0, 0], &[1, 0]),
            "entry 1, (0, 0), is out of order",
        ),
        (
            pattern(1, 2, &[0, 0], &[0, 0]),
            "entry 1, (0, 0), is out of order",
        ),
        (
            pattern(2, 2, &[0, 1, 1], &[0, 1]),
            "3 row indices but 2 column indices",
        ),
    ];
    for (built, expected) in refused {
        let e = built.unwrap_err().to_string();
        assert!(e.contains(expected), "{e}");
    }
    let info = ProblemInfo {
        name: "patterned".into(),
        variable_bounds: Bounds::free(2),
        constraint_bounds: Bounds::equal(1, 1.0),
        start: vec![0.0, 0.0],
        variable_names: vec!["x".into(), "y".into()],
        constraint_names: vec!["sum".into()],
    };
    let good_jacobian = pattern(1, 2, &[0, 0], &[0, 1]).unwrap();
    let good_hessian = pattern(2, 2, &[0, 1], &[0, 1]).unwrap();
    // Valid patterns that do not fit the problem are refused by the solve's problem check.
    let cases = [
        (
            pattern(2, 2, &[0, 1], &[0, 1]).unwrap(),
            good_hessian.clone(),
            "the Jacobian pattern is 2 x 2, expected 1 x 2",
        ),
        (
            good_jacobian.clone(),
            pattern(2, 2, &[0, 0], &[0, 1]).unwrap(),
            "the Hessian pattern's entry 1, (0, 1), is above the diagonal",
        ),
    ];
    for (jacobian, hessian, expected) in cases {
        let nlp = Patterned {
            info: info.clone(),
            jacobian,
            hessian,
        };
        let e = solve(&nlp, &quiet()).unwrap_err().to_string();
        assert!(
            e.starts_with("invalid problem: ") && e.contains(expected),
            "{e}"
        );
    }
    let nlp = Patterned {
        info,
        jacobian: good_jacobian,
        hessian: good_hessian,
    };
    let (solution, report) = solve(&nlp, &quiet()).unwrap();
    assert_eq!(report.status, Status::Optimal);
    assert!((solution.x[0] - 0.5).abs() < 1e-8 && (solution.x[1] - 0.5).abs() < 1e-8);
}
