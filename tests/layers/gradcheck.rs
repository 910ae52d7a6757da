//! The derivative checker: it passes correct derivatives, catches a planted wrong entry and a
//! planted missing sparsity entry, and its step sweep shows the FD error orders.

use stride::ad::fd::Scheme;
use stride::ad::{EvalResult, Scalar, SparsityPattern};
use stride::models::{ChainedRosenbrock, Hs071, OdeChain};
use stride::nlp::check::{CheckOptions, CheckPoint, EntryKind, check_derivatives};
use stride::nlp::{Block, Bounds, Model, ModelNlp, Nlp, ProblemInfo, Structure};

/// HS071 with hand-written derivatives, a wrong entry or a missing pattern entry on demand.
struct HandHs071 {
    info: ProblemInfo,
    jac: SparsityPattern,
    hess: SparsityPattern,
    jac_scale: f64,
    hess_scale: f64,
}

impl HandHs071 {
    fn new(drop_jacobian_entry: bool) -> Self {
        let nlp = ModelNlp::exact(Hs071).unwrap();
        let full = nlp.jacobian_pattern();
        // Without ∂(sphere)/∂x[3], row 1 and column 3, if asked to forget it.
        let kept = |(r, c): &(usize, usize)| !(drop_jacobian_entry && (*r, *c) == (1, 3));
        let (rows, cols) = full.entries().filter(kept).unzip();
        let jac = SparsityPattern::new(full.nrows(), full.ncols(), rows, cols).unwrap();
        let hess = nlp.hessian_pattern().clone();
        Self {
            info: nlp.info().clone(),
            jac,
            hess,
            jac_scale: 1.0,
            hess_scale: 1.0,
        }
    }
}

impl Nlp for HandHs071 {
    fn info(&self) -> &ProblemInfo {
        &self.info
    }
    fn objective(&self, x: &[f64]) -> EvalResult<f64> {
        Ok(x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2])
    }
    fn gradient(&self, x: &[f64], g: &mut [f64]) -> EvalResult<()> {
        g[0] = x[3] * (2.0 * x[0] + x[1] + x[2]);
        g[1] = x[0] * x[3];
        g[2] = x[0] * x[3] + 1.0;
        g[3] = x[0] * (x[0] + x[1] + x[2]);
        Ok(())
    }
    fn constraints(&self, x: &[f64], c: &mut [f64]) -> EvalResult<()> {
        c[0] = x[0] * x[1] * x[2] * x[3];
        c[1] = x.iter().map(|v| v * v).sum();
        Ok(())
    }
    fn jacobian_pattern(&self) -> &SparsityPattern {
        &self.jac
    }
    fn jacobian(&self, x: &[f64], values: &mut [f64]) -> EvalResult<()> {
        let p: f64 = x.iter().product();
        for (k, (r, c)) in self.jac.entries().enumerate() {
            values[k] = if r == 0 { p / x[c] } else { 2.0 * x[c] };
            if (r, c) == (0, 2) {
                values[k] *= self.jac_scale;
            }
        }
        Ok(())
    }
    fn hessian_pattern(&self) -> &SparsityPattern {
        &self.hess
    }
    fn hessian(&self, x: &[f64], s: f64, l: &[f64], values: &mut [f64]) -> EvalResult<()> {
        for (k, (r, c)) in self.hess.entries().enumerate() {
            let f = match (r, c) {
                (0, 0) => 2.0 * x[3],
                (1, 0) | (2, 0) => x[3],
                (3, 0) => 2.0 * x[0] + x[1] + x[2],
                (3, 1) | (3, 2) => x[0],
                _ => 0.0,
            };
            let g0 = if r == c {
                0.0
            } else {
                (0..4).filter(|&i| i != r && i != c).map(|i| x[i]).product()
            };
            let g1 = if r == c { 2.0 } else { 0.0 };
            values[k] = s * f + l[0] * g0 + l[1] * g1;
            if (r, c) == (3, 0) {
                values[k] += s * (self.hess_scale - 1.0) * f;
            }
        }
        Ok(())
    }
}

fn second_order() -> CheckOptions {
    CheckOptions {
        second_order: true,
        ..CheckOptions::default()
    }
}

#[test]
fn correct_hand_derivatives_pass_first_and_second_order() {
    let report = check_derivatives(&HandHs071::new(false), &second_order()).unwrap();
    assert!(
        report.passed(),
        "flagged: {:?}",
        report
            .entries
            .iter()
            .filter(|e| e.flagged)
            .collect::<Vec<_>>()
    );
    // 4 gradient + 8 Jacobian entries, and the non-zeros of the lower Hessians: 6 of f,
    // 6 of the product (no diagonal), 4 of the sphere (diagonal only); an entry zero in both
    // the exact Hessian and the differences is not listed.
    assert_eq!(report.entries.len(), 4 + 8 + 6 + 6 + 4);
    assert!(report.max_rel_error < 1e-7);
}

#[test]
fn planted_wrong_jacobian_entry_is_caught_and_ranked_first() {
    let mut nlp = HandHs071::new(false);
    nlp.jac_scale = 1.001;
    let report = check_derivatives(&nlp, &CheckOptions::default()).unwrap();
    assert_eq!(report.flagged, 1);
    let worst = &report.entries[0];
    assert_eq!(worst.name, "jac_g[product, x[2]]");
    assert!(worst.flagged && worst.in_pattern);
    assert!(
        (worst.rel_error - 1e-3).abs() < 1e-5,
        "rel error {}",
        worst.rel_error
    );
    // The step study finds FD settling on the true value, 1/1.001 of the planted one.
    use stride::nlp::step_study::FdVerdict;
    let study = worst.study.as_ref().expect("the flagged entry is studied");
    match study.verdict {
        FdVerdict::Disagrees { fd } => assert!(
            (fd * 1.001 / worst.ad - 1.0).abs() < 1e-6,
            "settled FD {fd} vs planted {}",
            worst.ad
        ),
        ref other => panic!("{other:?}"),
    }
    assert_eq!(report.explained(), 0);
    assert!(!report.passed());
}

#[test]
fn planted_wrong_hessian_entry_is_caught() {
    let mut nlp = HandHs071::new(false);
    nlp.hess_scale = 1.01;
    let report = check_derivatives(&nlp, &second_order()).unwrap();
    let flagged: Vec<_> = report.entries.iter().filter(|e| e.flagged).collect();
    assert_eq!(flagged.len(), 1, "{flagged:?}");
    assert_eq!(flagged[0].kind, EntryKind::ObjectiveHessian);
    assert_eq!(flagged[0].name, "hess_f[x[3], x[0]]");
}

#[test]
fn planted_missing_pattern_entry_is_caught() {
    let report = check_derivatives(&HandHs071::new(true), &CheckOptions::default()).unwrap();
    assert_eq!(report.missing_from_pattern, 1);
    let missing: Vec<_> = report.entries.iter().filter(|e| !e.in_pattern).collect();
    assert_eq!(missing.len(), 1);
    assert_eq!(missing[0].name, "jac_g[sphere, x[3]]");
    assert_eq!(missing[0].ad, 0.0);
    assert!((missing[0].fd - 2.0 * report.x[3]).abs() < 1e-8);
}

/// A chain g_k = x_k² x_{k+1} (k = 0..3) with min Σ x_i², hand-written derivatives: constraints
/// k and k + 2 share no variable, so the checker evaluates their Hessians together. On demand
/// g_2's ∂²/∂x_3∂x_2 is 1 % off, or g_0 claims a second derivative in x_4, which it does not
/// depend on.
struct Chain {
    info: ProblemInfo,
    jac: SparsityPattern,
    hess: SparsityPattern,
    wrong_entry: bool,
    stray_entry: bool,
}

impl Chain {
    fn new(wrong_entry: bool, stray_entry: bool) -> Self {
        let n: usize = 5;
        // column c: rows c − 1 and c; lower Hessian column i: (i, i), (i + 1, i)
        let jac_entries: Vec<(usize, usize)> = (0..n)
            .flat_map(|c| [(c.wrapping_sub(1), c), (c, c)])
            .filter(|&(r, _)| r < n - 1)
            .collect();
        let hess_entries: Vec<(usize, usize)> = (0..n)
            .flat_map(|i| [(i, i), (i + 1, i)])
            .filter(|&(r, _)| r < n)
            .collect();
        let pattern = |nrows, entries: Vec<(usize, usize)>| {
            let (rows, cols) = entries.into_iter().unzip();
            SparsityPattern::new(nrows, n, rows, cols).unwrap()
        };
        Self {
            info: ProblemInfo {
                name: "chain".into(),
                variable_bounds: Bounds::free(n),
                constraint_bounds: Bounds::equal(n - 1, 1.0),
                start: vec![1.1, 0.9, 1.3, 0.7, 1.2],
                variable_names: (0..n).map(|i| format!("x[{i}]")).collect(),
                constraint_names: (0..n - 1).map(|k| format!("c{k}")).collect(),
            },
            jac: pattern(n - 1, jac_entries),
            hess: pattern(n, hess_entries),
            wrong_entry,
            stray_entry,
        }
    }
}

impl Nlp for Chain {
    fn info(&self) -> &ProblemInfo {
        &self.info
    }
    fn objective(&self, x: &[f64]) -> EvalResult<f64> {
        Ok(x.iter().map(|v| v * v).sum())
    }
    fn gradient(&self, x: &[f64], g: &mut [f64]) -> EvalResult<()> {
        for (gi, xi) in g.iter_mut().zip(x) {
            *gi = 2.0 * xi;
        }
        Ok(())
    }
    fn constraints(&self, x: &[f64], c: &mut [f64]) -> EvalResult<()> {
        for (k, ck) in c.iter_mut().enumerate() {
            *ck = x[k] * x[k] * x[k + 1];
        }
        Ok(())
    }
    fn jacobian_pattern(&self) -> &SparsityPattern {
        &self.jac
    }
    fn jacobian(&self, x: &[f64], values: &mut [f64]) -> EvalResult<()> {
        for ((k, c), v) in self.jac.entries().zip(values) {
            *v = if c == k {
                2.0 * x[k] * x[k + 1]
            } else {
                x[k] * x[k]
            };
        }
        Ok(())
    }
    fn hessian_pattern(&self) -> &SparsityPattern {
        &self.hess
    }
    fn hessian(&self, x: &[f64], s: f64, l: &[f64], values: &mut [f64]) -> EvalResult<()> {
        let m = l.len();
        for ((r, c), v) in self.hess.entries().zip(values) {
            // ∂²g_c/∂x_c² = 2 x_{c+1}, ∂²g_c/∂x_{c+1}∂x_c = 2 x_c
            *v = match r == c {
                true => 2.0 * s + if c < m { l[c] * 2.0 * x[c + 1] } else { 0.0 },
                false => l[c] * 2.0 * x[c],
            };
            if self.wrong_entry && (r, c) == (3, 2) {
                *v += l[2] * 0.01 * 2.0 * x[2];
            }
            if self.stray_entry && (r, c) == (4, 4) {
                *v += l[0] * 3.0;
            }
        }
        Ok(())
    }
}

#[test]
fn constraint_hessians_are_checked_one_by_one_from_grouped_evaluations() {
    let report = check_derivatives(&Chain::new(false, false), &second_order()).unwrap();
    assert!(
        report.passed(),
        "{:?}",
        report
            .entries
            .iter()
            .filter(|e| e.flagged)
            .collect::<Vec<_>>()
    );
    // 5 gradient + 8 Jacobian entries, 5 of f's Hessian, 2 non-zeros of each g_k's
    assert_eq!(report.entries.len(), 5 + 8 + 5 + 4 * 2);
    let names: Vec<&str> = report.entries.iter().map(|e| e.name.as_str()).collect();
    for k in 0..4 {
        assert!(
            names.contains(&format!("hess_c{k}[x[{k}], x[{k}]]").as_str()),
            "{names:?}"
        );
        let off = format!("hess_c{k}[x[{}], x[{k}]]", k + 1);
        assert!(names.contains(&off.as_str()), "{names:?}");
    }

    let report = check_derivatives(&Chain::new(true, false), &second_order()).unwrap();
    let flagged: Vec<_> = report.entries.iter().filter(|e| e.flagged).collect();
    assert_eq!(flagged.len(), 1, "{flagged:?}");
    assert_eq!(flagged[0].name, "hess_c2[x[3], x[2]]");
    assert_eq!(
        flagged[0].kind,
        EntryKind::ConstraintHessian { constraint: 2 }
    );
    assert!(
        (flagged[0].rel_error - 0.01 / 1.01).abs() < 1e-6,
        "{flagged:?}"
    );

    let report = check_derivatives(&Chain::new(false, true), &second_order()).unwrap();
    let flagged: Vec<_> = report.entries.iter().filter(|e| e.flagged).collect();
    assert_eq!(flagged.len(), 1, "{flagged:?}");
    assert_eq!(flagged[0].name, "hess_c0[x[4], x[4]]");
    assert_eq!((flagged[0].ad, flagged[0].fd), (3.0, 0.0));
    assert!(!report.passed());
}

/// A model whose constraint block forgets a variable the full constraint reads: the element
/// hard-codes x[2] at its start value, so it agrees at the start point only.
struct ForgetfulBlock;

impl Model for ForgetfulBlock {
    fn num_variables(&self) -> usize {
        3
    }
    fn num_constraints(&self) -> usize {
        1
    }
    fn start(&self) -> Vec<f64> {
        vec![1.0, 2.0, 0.5]
    }
    fn objective<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
        Ok(x[0] * x[0] + x[1] * x[1] + x[2] * x[2])
    }
    fn constraints<D: Scalar>(&self, x: &[D], g: &mut [D]) -> EvalResult<()> {
        g[0] = x[0] + x[1] * x[2];
        Ok(())
    }
    fn structure(&self) -> Option<Structure> {
        Some(Structure {
            objective_terms: vec![vec![0, 1, 2]],
            constraint_blocks: vec![Block {
                vars: vec![0, 1],
                rows: 0..1,
                objective: false,
            }],
        })
    }
    fn objective_term<D: Scalar>(&self, _k: usize, x: &[D]) -> EvalResult<D> {
        self.objective(x)
    }
    fn constraint_block<D: Scalar>(&self, _k: usize, x: &[D], g: &mut [D]) -> EvalResult<()> {
        g[0] = x[0] + x[1] * 0.5;
        Ok(())
    }
}

#[test]
fn element_structure_missing_a_variable_is_caught() {
    let nlp = ModelNlp::exact(ForgetfulBlock).unwrap();
    let report = check_derivatives(&nlp, &CheckOptions::default()).unwrap();
    let missing: Vec<_> = report.entries.iter().filter(|e| !e.in_pattern).collect();
    assert_eq!(missing.len(), 1);
    assert_eq!(missing[0].name, "jac_g[g[0], x[2]]");
    assert!(!report.passed());
}

#[test]
fn built_in_models_pass_with_second_order() {
    let opts = second_order();
    let r =
        check_derivatives(&ModelNlp::exact(ChainedRosenbrock { n: 9 }).unwrap(), &opts).unwrap();
    assert!(r.passed());
    let r = check_derivatives(&ModelNlp::exact(Hs071).unwrap(), &opts).unwrap();
    assert!(r.passed());
    let r = check_derivatives(
        &ModelNlp::exact(OdeChain { n: 5, steps: 100 }).unwrap(),
        &opts,
    )
    .unwrap();
    assert!(r.passed());
}

#[test]
fn check_point_is_seeded_and_clipped_to_bounds() {
    let nlp = ModelNlp::exact(Hs071).unwrap();
    let opts = |seed| CheckOptions {
        point: CheckPoint::Perturbed { radius: 5.0, seed },
        sweep: false,
        ..CheckOptions::default()
    };
    let a = check_derivatives(&nlp, &opts(7)).unwrap();
    let b = check_derivatives(&nlp, &opts(7)).unwrap();
    let c = check_derivatives(&nlp, &opts(8)).unwrap();
    assert_eq!(a.x, b.x);
    assert_ne!(a.x, c.x);
    assert!(a.x.iter().chain(&c.x).all(|&v| (1.0..=5.0).contains(&v)));
    let at_start = CheckOptions {
        point: CheckPoint::Start,
        ..CheckOptions::default()
    };
    assert_eq!(
        check_derivatives(&nlp, &at_start).unwrap().x,
        vec![1.0, 5.0, 5.0, 1.0]
    );
}

/// The sweep shows forward error O(h) and central O(h²) in the truncation regime, rounding
/// error growing as h shrinks, and the minima near √ε and ε^{1/3}.
#[test]
fn step_sweep_shows_the_fd_error_orders() {
    let nlp = ModelNlp::exact(OdeChain { n: 6, steps: 200 }).unwrap();
    let opts = CheckOptions {
        scheme: Scheme::Central,
        ..CheckOptions::default()
    };
    let sweep = check_derivatives(&nlp, &opts).unwrap().sweep;
    assert_eq!(sweep.len(), 14);
    let at = |h: f64| sweep.iter().find(|r| (r.h / h - 1.0).abs() < 1e-9).unwrap();
    let forward_ratio = at(1e-2).forward / at(1e-3).forward;
    let central_ratio = at(1e-2).central / at(1e-3).central;
    assert!(
        (forward_ratio - 10.0).abs() < 1.0,
        "forward ratio {forward_ratio}"
    );
    assert!(
        (central_ratio - 100.0).abs() < 10.0,
        "central ratio {central_ratio}"
    );
    let argmin = |pick: fn(&stride::nlp::check::SweepRow) -> f64| {
        sweep
            .iter()
            .min_by(|a, b| pick(a).total_cmp(&pick(b)))
            .unwrap()
            .h
    };
    let (hf, hc) = (argmin(|r| r.forward), argmin(|r| r.central));
    assert!((1e-10..=1e-6).contains(&hf), "forward minimum at {hf}");
    assert!((1e-7..=1e-4).contains(&hc), "central minimum at {hc}");
    assert!(at(1e-14).forward > 100.0 * at(hf).forward);
    assert!(at(1e-14).central > 100.0 * at(hc).central);
}

#[test]
fn given_point_of_wrong_length_is_an_error() {
    let nlp = ModelNlp::exact(Hs071).unwrap();
    let opts = CheckOptions {
        point: CheckPoint::Given(vec![1.0; 3]),
        ..CheckOptions::default()
    };
    let msg = check_derivatives(&nlp, &opts).unwrap_err().to_string();
    assert_eq!(msg, "check point has 3 entries, the problem has 4");
}

/// f = 3 ln x0 + √(2 − x1) + x1², evaluated only for x0 ≥ 1 and x1 ≤ 2: x0 is bounded below by
/// 1 (the edge of its domain), x1 is not, so a step past 2 fails.
struct EdgeOfDomain;

impl Model for EdgeOfDomain {
    fn name(&self) -> String {
        "edge of domain".into()
    }
    fn num_variables(&self) -> usize {
        2
    }
    fn variable_bounds(&self) -> stride::nlp::Bounds {
        stride::nlp::Bounds {
            lower: vec![1.0, f64::NEG_INFINITY],
            upper: vec![f64::INFINITY, f64::INFINITY],
        }
    }
    fn start(&self) -> Vec<f64> {
        vec![1.0, 2.0 - 1e-9]
    }
    fn objective<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
        if x[0].re() < 1.0 || x[1].re() > 2.0 {
            return Err(stride::ad::EvalError::new(format!(
                "outside the domain at ({}, {})",
                x[0].re(),
                x[1].re()
            )));
        }
        Ok(x[0].ln() * 3.0 + (-x[1] + 2.0).sqrt() + x[1] * x[1])
    }
}

#[test]
fn a_model_failing_outside_its_domain_is_checked_where_it_can_be() {
    let nlp = ModelNlp::exact(EdgeOfDomain).unwrap();
    let opts = CheckOptions {
        point: CheckPoint::Start,
        ..CheckOptions::default()
    };
    let report = check_derivatives(&nlp, &opts).unwrap();
    // x0 sits on its bound: its difference is one-sided into the domain and agrees with AD;
    // x1's step past 2 fails and is reported with the point and the entry it leaves unchecked
    assert_eq!(report.failures.len(), 1, "{:?}", report.failures);
    let failure = &report.failures[0];
    assert_eq!(failure.variable, 1);
    assert!(
        failure.at > 2.0 && failure.message.contains("outside the domain"),
        "{failure:?}"
    );
    assert_eq!(failure.affected, vec!["grad_f[x[1]]".to_string()]);
    let x0 = report
        .entries
        .iter()
        .find(|e| e.name == "grad_f[x[0]]")
        .unwrap();
    assert!(!x0.flagged && (x0.ad - 3.0).abs() < 1e-12, "{x0:?}");
    assert!(report.entries.iter().all(|e| e.col == 0));
    assert!(!report.passed());
    let mut text = Vec::new();
    report.write_text(&mut text, 5).unwrap();
    let text = String::from_utf8(text).unwrap();
    assert!(
        text.contains("x[1] = 2") && text.contains("evaluation failed"),
        "{text}"
    );
    // the sweep survives too: x1's steps 2h reach past 2 down to h = 1e-9
    for row in &report.sweep {
        assert_eq!(
            row.failed_columns,
            usize::from(row.h >= 1e-9),
            "h = {}",
            row.h
        );
    }
}

#[test]
fn steps_at_a_bound_are_one_sided_and_accurate() {
    // away from x1's edge: x0 on its bound is off-limits to a central step (x0 − h is outside
    // the domain), so the check steps forward only, and every entry passes
    let nlp = ModelNlp::exact(EdgeOfDomain).unwrap();
    let opts = CheckOptions {
        point: CheckPoint::Given(vec![1.0, 1.0]),
        ..CheckOptions::default()
    };
    let report = check_derivatives(&nlp, &opts).unwrap();
    assert!(report.passed(), "{:?}", report.entries);
    assert!(report.failures.is_empty());
}
