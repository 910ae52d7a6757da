//! `ModelNlp`: element-sparse derivatives against closed forms and against the dense path,
//! finite-difference mode, and the validation of model data.

use nalgebra::DMatrix;
use num_dual::DualSVec64;
use stride::ad::{EvalResult, Scalar, SparsityPattern};
use stride::gait::{CostKind, GaitProblem, Leg, LegKind, Transcription};
use stride::models::{ChainedRosenbrock, HangingChain, Hs071};
use stride::nlp::{Block, Bounds, DerivativeMode, ErasedModel, Model, ModelNlp, Nlp, Structure};

/// The same model without its element structure (derivatives by one dense element).
struct Dense<M>(M);

impl<M: Model> Model for Dense<M> {
    fn name(&self) -> String {
        self.0.name()
    }
    fn num_variables(&self) -> usize {
        self.0.num_variables()
    }
    fn num_constraints(&self) -> usize {
        self.0.num_constraints()
    }
    fn variable_bounds(&self) -> Bounds {
        self.0.variable_bounds()
    }
    fn constraint_bounds(&self) -> Bounds {
        self.0.constraint_bounds()
    }
    fn start(&self) -> Vec<f64> {
        self.0.start()
    }
    fn objective<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
        self.0.objective(x)
    }
    fn constraints<D: Scalar>(&self, x: &[D], g: &mut [D]) -> EvalResult<()> {
        self.0.constraints(x, g)
    }
}

fn dense(pattern: &SparsityPattern, values: &[f64]) -> DMatrix<f64> {
    let mut m = DMatrix::zeros(pattern.nrows(), pattern.ncols());
    for ((r, c), v) in pattern.entries().zip(values) {
        m[(r, c)] += v;
    }
    m
}

fn jacobian<N: Nlp>(nlp: &N, x: &[f64]) -> DMatrix<f64> {
    let mut v = vec![0.0; nlp.jacobian_pattern().nnz()];
    nlp.jacobian(x, &mut v).unwrap();
    dense(nlp.jacobian_pattern(), &v)
}

fn hessian<N: Nlp>(nlp: &N, x: &[f64], sigma: f64, lambda: &[f64]) -> DMatrix<f64> {
    let mut v = vec![0.0; nlp.hessian_pattern().nnz()];
    nlp.hessian(x, sigma, lambda, &mut v).unwrap();
    dense(nlp.hessian_pattern(), &v)
}

fn gradient<N: Nlp>(nlp: &N, x: &[f64]) -> Vec<f64> {
    let mut g = vec![0.0; nlp.info().n()];
    nlp.gradient(x, &mut g).unwrap();
    g
}

fn max_rel(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs() / y.abs().max(1.0))
        .fold(0.0, f64::max)
}

/// Closed-form gradient and lower Hessian of the chained Rosenbrock Lagrangian.
fn rosenbrock_exact(x: &[f64], sigma: f64, lambda: &[f64]) -> (Vec<f64>, DMatrix<f64>) {
    let n = x.len();
    let mut g = vec![0.0; n];
    let mut h = DMatrix::zeros(n, n);
    for i in 0..n - 1 {
        let u = x[i + 1] - x[i] * x[i];
        g[i] += -400.0 * x[i] * u - 2.0 * (1.0 - x[i]);
        g[i + 1] += 200.0 * u;
        h[(i, i)] += sigma * (1200.0 * x[i] * x[i] - 400.0 * x[i + 1] + 2.0);
        h[(i + 1, i + 1)] += sigma * 200.0;
        h[(i + 1, i)] += sigma * -400.0 * x[i];
    }
    for (i, l) in lambda.iter().enumerate() {
        let u = (x[i] - x[i + 2]) / 0.1;
        let s2 = std::f64::consts::FRAC_2_PI * 2.0 / (0.1 * (1.0 + u * u).powi(2));
        h[(i, i)] += l * s2;
        h[(i + 2, i + 2)] += l * s2;
        h[(i + 2, i)] -= l * s2;
    }
    (g, h)
}

#[test]
fn element_sparse_derivatives_match_closed_forms_and_dense_path() {
    let model = ChainedRosenbrock { n: 23 };
    let x: Vec<f64> = (0..23)
        .map(|i| 0.9 - 0.07 * i as f64 + 0.01 * (i % 3) as f64)
        .collect();
    let lambda: Vec<f64> = (0..21).map(|j| 0.5 - 0.05 * j as f64).collect();
    let sparse = ModelNlp::exact(model.clone()).unwrap();
    let full = ModelNlp::exact(Dense(model)).unwrap();

    // Patterns: 2 entries per constraint row; tridiagonal + distance-2 lower Hessian.
    assert_eq!(sparse.jacobian_pattern().nnz(), 2 * 21);
    assert_eq!(sparse.hessian_pattern().nnz(), 23 + 22 + 21);
    assert_eq!(full.hessian_pattern().nnz(), 23 * 24 / 2);

    let (g, h) = rosenbrock_exact(&x, 0.7, &lambda);
    assert!(max_rel(&gradient(&sparse, &x), &g) <= 1e-13);
    let hs = hessian(&sparse, &x, 0.7, &lambda);
    assert!(max_rel(hs.as_slice(), h.as_slice()) <= 1e-13);
    let hd = hessian(&full, &x, 0.7, &lambda);
    assert!(max_rel(hd.as_slice(), h.as_slice()) <= 1e-13);
    let (js, jd) = (jacobian(&sparse, &x), jacobian(&full, &x));
    assert!(max_rel(js.as_slice(), jd.as_slice()) <= 1e-14);
}

#[test]
fn finite_difference_mode_is_close_to_exact() {
    let exact = ModelNlp::exact(Hs071).unwrap();
    let fd = ModelNlp::new(Hs071, DerivativeMode::central()).unwrap();
    let x = [1.2, 4.5, 3.9, 1.4];
    let lambda = [0.3, -0.8];
    // Central differences at h = 6e-6: error ≈ h² |f'''| + ε|f|/h ≈ 1e-9 for these magnitudes.
    assert!(max_rel(&gradient(&fd, &x), &gradient(&exact, &x)) < 1e-8);
    assert!(
        max_rel(
            jacobian(&fd, &x).as_slice(),
            jacobian(&exact, &x).as_slice()
        ) < 1e-8
    );
    // Hessian from differenced FD gradients: outer step 1e-4 → error ≈ 1e-7.
    let (hf, he) = (
        hessian(&fd, &x, 1.0, &lambda),
        hessian(&exact, &x, 1.0, &lambda),
    );
    assert!(max_rel(hf.as_slice(), he.as_slice()) < 1e-5);
}

/// A configurable faulty model for the validation tests.
#[derive(Clone, Default)]
struct Faulty {
    start_len: Option<usize>,
    crossed: bool,
    nan_start: bool,
    bad_term: bool,
    overlap: bool,
    uncovered: bool,
}

impl Model for Faulty {
    fn name(&self) -> String {
        "faulty".into()
    }
    fn num_variables(&self) -> usize {
        3
    }
    fn num_constraints(&self) -> usize {
        2
    }
    fn variable_bounds(&self) -> Bounds {
        let mut b = Bounds::uniform(3, -1.0, 1.0);
        if self.crossed {
            b.lower[1] = 2.0;
        }
        b
    }
    fn start(&self) -> Vec<f64> {
        let mut x = vec![0.5; self.start_len.unwrap_or(3)];
        if self.nan_start {
            x[2] = f64::NAN;
        }
        x
    }
    fn objective<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
        Ok(x[0] * x[1] + x[2] * x[2])
    }
    fn constraints<D: Scalar>(&self, x: &[D], g: &mut [D]) -> EvalResult<()> {
        g[0] = x[0] + x[1];
        g[1] = x[1] * x[2];
        Ok(())
    }
    fn structure(&self) -> Option<Structure> {
        let second = match (self.overlap, self.uncovered) {
            (true, _) => 0..2,
            (_, true) => 0..1,
            _ => 1..2,
        };
        Some(Structure {
            objective_terms: vec![vec![0, 1], vec![2]],
            constraint_blocks: vec![
                Block {
                    vars: vec![0, 1],
                    rows: 0..1,
                    objective: false,
                },
                Block {
                    vars: vec![1, 2],
                    rows: second,
                    objective: false,
                },
            ],
        })
    }
    fn objective_term<D: Scalar>(&self, k: usize, x: &[D]) -> EvalResult<D> {
        let extra = if self.bad_term { 1.0 } else { 0.0 };
        Ok(if k == 0 {
            x[0] * x[1] + extra
        } else {
            x[0] * x[0]
        })
    }
    fn constraint_block<D: Scalar>(&self, k: usize, x: &[D], g: &mut [D]) -> EvalResult<()> {
        g[0] = if k == 0 { x[0] + x[1] } else { x[0] * x[1] };
        Ok(())
    }
}

fn error_of<M: Model>(model: M) -> String {
    match ModelNlp::exact(model) {
        Ok(_) => panic!("expected a validation error"),
        Err(e) => e.to_string(),
    }
}

/// Σ x_i² over n = 3 variables in one dense element, declaring elements of at most 2.
struct UnderDeclared;

impl Model for UnderDeclared {
    const MAX_ELEMENT_VARS: usize = 2;
    fn num_variables(&self) -> usize {
        3
    }
    fn start(&self) -> Vec<f64> {
        vec![1.0; 3]
    }
    fn objective<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
        Ok(x.iter().fold(D::from(0.0), |s, &v| s + v * v))
    }
}

/// Σ x_i² over n = 3 variables in one dense element, declaring elements of at least 4.
struct OverDeclared;

impl Model for OverDeclared {
    const MIN_ELEMENT_VARS: usize = 4;
    fn num_variables(&self) -> usize {
        3
    }
    fn start(&self) -> Vec<f64> {
        vec![1.0; 3]
    }
    fn objective<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
        Ok(x.iter().fold(D::from(0.0), |s, &v| s + v * v))
    }
}

#[test]
fn declared_element_bounds_keep_derivatives_and_reject_other_elements() {
    // Hs071 declares MIN_ELEMENT_VARS = MAX_ELEMENT_VARS = 4 = n; Dense(Hs071) declares no
    // bound.
    let (bounded, unbounded) = (
        ModelNlp::exact(Hs071).unwrap(),
        ModelNlp::exact(Dense(Hs071)).unwrap(),
    );
    let (x, lambda) = ([1.1, 4.7, 3.9, 1.3], [0.7, -1.9]);
    assert_eq!(gradient(&bounded, &x), gradient(&unbounded, &x));
    assert_eq!(jacobian(&bounded, &x), jacobian(&unbounded, &x));
    assert_eq!(
        hessian_values(&bounded, &x, 0.8, &lambda),
        hessian_values(&unbounded, &x, 0.8, &lambda)
    );
    let e = error_of(UnderDeclared);
    assert_eq!(
        e,
        "model 'model': objective term 0 has 3 variables but the model declares MAX_ELEMENT_VARS = 2"
    );
    let e = error_of(OverDeclared);
    assert_eq!(
        e,
        "model 'model': objective term 0 has 3 variables but the model declares MIN_ELEMENT_VARS = 4"
    );
}

/// Gradient, Jacobian and Hessian values of `nlp` at `x` with multipliers `lambda`.
fn derivatives(nlp: &dyn Nlp, x: &[f64], lambda: &[f64]) -> [Vec<f64>; 3] {
    let mut g = vec![0.0; nlp.info().n()];
    nlp.gradient(x, &mut g).unwrap();
    let mut j = vec![0.0; nlp.jacobian_pattern().nnz()];
    nlp.jacobian(x, &mut j).unwrap();
    let mut h = vec![0.0; nlp.hessian_pattern().nnz()];
    nlp.hessian(x, 0.7, lambda, &mut h).unwrap();
    [g, j, h]
}

/// Erased, a structured model (the hanging chain's small elements) and a dense one (HS071,
/// declaring its four variables as both element bounds) give the bits of their `ModelNlp`,
/// exact and by finite differences.
#[test]
fn an_erased_model_has_the_derivatives_of_the_model() {
    let chain = HangingChain::new(20, 1.5).unwrap();
    let x: Vec<f64> = chain.start().iter().map(|v| v + 0.01).collect();
    let lambda: Vec<f64> = (0..chain.num_constraints())
        .map(|i| 0.1 * i as f64 - 0.5)
        .collect();
    let hs071_x = [1.1, 4.7, 3.9, 1.3];
    for mode in [DerivativeMode::Exact, DerivativeMode::central()] {
        let plain = ModelNlp::new(chain.clone(), mode).unwrap();
        let erased = ErasedModel::new(chain.clone()).into_nlp(mode).unwrap();
        assert_eq!(plain.objective(&x).unwrap(), erased.objective(&x).unwrap());
        assert_eq!(
            derivatives(&plain, &x, &lambda),
            derivatives(erased.as_ref(), &x, &lambda)
        );
        let plain = ModelNlp::new(Hs071, mode).unwrap();
        let erased = ErasedModel::new(Hs071).into_nlp(mode).unwrap();
        let lambda = [0.7, -1.9];
        assert_eq!(
            derivatives(&plain, &hs071_x, &lambda),
            derivatives(erased.as_ref(), &hs071_x, &lambda)
        );
    }
}

/// The erased model's element sizes are checked against the model's declared bounds, with
/// `ModelNlp`'s error; its full functions take `f64` only, and say so.
#[test]
fn an_erased_model_keeps_its_bounds_and_evaluates_its_full_functions_in_f64() {
    let erased = ErasedModel::new(UnderDeclared).into_nlp(DerivativeMode::Exact);
    assert_eq!(erased.err().unwrap().to_string(), error_of(UnderDeclared));
    // Erased twice, the bounds are still the model's.
    let twice = ErasedModel::new(ErasedModel::new(UnderDeclared));
    let e = twice.into_nlp(DerivativeMode::Exact).err().unwrap();
    assert_eq!(e.to_string(), error_of(UnderDeclared));
    let model = ErasedModel::new(Hs071);
    let x = [DualSVec64::<1>::from_re(1.0); 4];
    let e = Model::objective(&model, &x).unwrap_err().to_string();
    assert!(e.contains("evaluated in f64 only"), "{e}");
    assert_eq!(
        Model::objective(&model, &[1.0, 5.0, 5.0, 1.0]).unwrap(),
        16.0
    );
}

#[test]
fn consistent_faulty_model_is_accepted() {
    assert!(ModelNlp::exact(Faulty::default()).is_ok());
}

#[test]
fn model_data_errors_name_what_is_wrong() {
    let msg = error_of(Faulty {
        start_len: Some(2),
        ..Default::default()
    });
    assert!(
        msg.contains("start point has length 2, expected 3"),
        "{msg}"
    );
    let msg = error_of(Faulty {
        crossed: true,
        ..Default::default()
    });
    assert!(
        msg.contains("variable 'x[1]' has lower bound 2 > upper bound 1"),
        "{msg}"
    );
    let msg = error_of(Faulty {
        nan_start: true,
        ..Default::default()
    });
    assert!(msg.contains("start value of 'x[2]' is NaN"), "{msg}");
    let msg = error_of(Faulty {
        bad_term: true,
        ..Default::default()
    });
    assert!(msg.contains("elements give objective"), "{msg}");
    // Blocks add into their rows: an overlapping block changes g[0], which no longer matches.
    let msg = error_of(Faulty {
        overlap: true,
        ..Default::default()
    });
    assert!(msg.contains("elements give g[0]"), "{msg}");
    let msg = error_of(Faulty {
        uncovered: true,
        ..Default::default()
    });
    assert!(
        msg.contains("row 'g[1]' is not computed by any constraint block"),
        "{msg}"
    );
}

/// Blocks that add into one row (the chain's total length) keep the Hessian tridiagonal and
/// agree with the dense path.
#[test]
fn summed_constraint_blocks_stay_sparse_and_match_dense() {
    let chain = stride::models::HangingChain::new(12, 1.5).unwrap();
    let sparse = ModelNlp::exact(chain.clone()).unwrap();
    let full = ModelNlp::exact(Dense(chain)).unwrap();
    assert_eq!(sparse.info().variable_names[3], "y[3]");
    assert_eq!(sparse.jacobian_pattern().nnz(), 11);
    assert_eq!(sparse.hessian_pattern().nnz(), 11 + 10);
    let x: Vec<f64> = (0..11)
        .map(|j| -0.3 * ((j as f64 + 1.0) * 0.26).sin())
        .collect();
    let (hs, hd) = (
        hessian(&sparse, &x, 1.3, &[-0.4]),
        hessian(&full, &x, 1.3, &[-0.4]),
    );
    assert!(max_rel(hs.as_slice(), hd.as_slice()) <= 1e-13);
    assert!(max_rel(&gradient(&sparse, &x), &gradient(&full, &x)) <= 1e-14);
    let (js, jd) = (jacobian(&sparse, &x), jacobian(&full, &x));
    assert!(max_rel(js.as_slice(), jd.as_slice()) <= 1e-14);
}

/// Values of the Hessian in pattern order.
fn hessian_values<N: Nlp>(nlp: &N, x: &[f64], sigma: f64, lambda: &[f64]) -> Vec<f64> {
    let mut v = vec![0.0; nlp.hessian_pattern().nnz()];
    nlp.hessian(x, sigma, lambda, &mut v).unwrap();
    v
}

/// A Jacobian evaluation keeps the small elements' Hessians; a Hessian at the same point uses
/// them and must give the same bits as a fresh evaluation, and one at another point must not
/// use them.
fn kept_hessians_match_fresh_evaluation<M: Model + Clone>(model: M, x: &[f64], x2: &[f64]) {
    let m = model.num_constraints();
    let lambda: Vec<f64> = (0..m).map(|j| 0.5 - 0.37 * j as f64 / m as f64).collect();
    let fresh = ModelNlp::exact(model.clone()).unwrap();
    let keeping = ModelNlp::exact(model).unwrap();
    let mut jac = vec![0.0; keeping.jacobian_pattern().nnz()];
    keeping.jacobian(x, &mut jac).unwrap();
    assert_eq!(
        hessian_values(&keeping, x, 0.7, &lambda),
        hessian_values(&fresh, x, 0.7, &lambda)
    );
    assert_eq!(
        hessian_values(&keeping, x2, 0.7, &lambda),
        hessian_values(&fresh, x2, 0.7, &lambda)
    );
}

#[test]
fn hessians_kept_by_the_jacobian_match_a_fresh_evaluation() {
    let model = ChainedRosenbrock { n: 23 };
    let x: Vec<f64> = (0..23).map(|i| 0.9 - 0.07 * i as f64).collect();
    let x2: Vec<f64> = x.iter().map(|v| v + 0.01).collect();
    kept_hessians_match_fresh_evaluation(model.clone(), &x, &x2);
    // And the kept Hessian is the closed form.
    let lambda: Vec<f64> = (0..21).map(|j| 0.5 - 0.05 * j as f64).collect();
    let nlp = ModelNlp::exact(model).unwrap();
    let mut jac = vec![0.0; nlp.jacobian_pattern().nnz()];
    nlp.jacobian(&x, &mut jac).unwrap();
    let (_, h) = rosenbrock_exact(&x, 0.7, &lambda);
    let kept = hessian(&nlp, &x, 0.7, &lambda);
    assert!(max_rel(kept.as_slice(), h.as_slice()) <= 1e-13);

    let mut problem = GaitProblem::paper(Leg::new(LegKind::Serial, 2.0).unwrap(), CostKind::Mcot);
    problem.nodes = 3;
    let gait = problem.model(Transcription::Multiple).unwrap();
    let x = gait.start();
    let x2: Vec<f64> = x.iter().map(|v| v * 0.999).collect();
    kept_hessians_match_fresh_evaluation(gait, &x, &x2);
}

/// A chain whose blocks compute, next to their constraint row, a term of the objective (as an
/// integrator's block computes a running cost next to its state): block k reads (x_k, x_{k+1}),
/// gives the row x_k² − x_{k+1} sin x_k and the objective term exp(x_k x_{k+1} / 2); one more
/// objective term x_0⁴. `wrong_term` breaks the blocks' objective output, `past_m` makes the
/// last block name a row past m.
#[derive(Clone, Default)]
struct Quadrature {
    wrong_term: bool,
    past_m: bool,
}

impl Quadrature {
    const N: usize = 6;

    fn row<D: Scalar>(a: D, b: D) -> D {
        a * a - b * a.sin()
    }

    fn term<D: Scalar>(a: D, b: D) -> D {
        (a * b * 0.5).exp()
    }
}

impl Model for Quadrature {
    fn num_variables(&self) -> usize {
        Self::N
    }
    fn num_constraints(&self) -> usize {
        Self::N - 1
    }
    fn start(&self) -> Vec<f64> {
        (0..Self::N).map(|i| 0.3 + 0.11 * i as f64).collect()
    }
    fn objective<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
        let chain = x.windows(2).map(|w| Self::term(w[0], w[1]));
        Ok(chain.fold(x[0].powi(4), |acc, t| acc + t))
    }
    fn constraints<D: Scalar>(&self, x: &[D], g: &mut [D]) -> EvalResult<()> {
        for (gk, w) in g.iter_mut().zip(x.windows(2)) {
            *gk = Self::row(w[0], w[1]);
        }
        Ok(())
    }
    fn structure(&self) -> Option<Structure> {
        let m = Self::N - 1;
        let blocks = (0..m).map(|k| Block {
            vars: vec![k, k + 1],
            rows: if self.past_m && k == m - 1 {
                k..k + 2
            } else {
                k..k + 1
            },
            objective: true,
        });
        Some(Structure {
            objective_terms: vec![vec![0]],
            constraint_blocks: blocks.collect(),
        })
    }
    fn objective_term<D: Scalar>(&self, _k: usize, x: &[D]) -> EvalResult<D> {
        Ok(x[0].powi(4))
    }
    fn constraint_block<D: Scalar>(&self, _k: usize, x: &[D], g: &mut [D]) -> EvalResult<()> {
        g[0] = Self::row(x[0], x[1]);
        g[1] = Self::term(x[0], x[1]) * if self.wrong_term { 1.01 } else { 1.0 };
        Ok(())
    }
}

/// A block's objective output enters the gradient and the Hessian (weighted by σ) exactly as
/// the same term written in the full objective: the element path matches the dense path, at a
/// point where the Jacobian kept the Hessians and at a point where it did not; and data errors
/// in such blocks are named.
#[test]
fn objective_outputs_of_blocks_match_the_dense_path() {
    let sparse = ModelNlp::exact(Quadrature::default()).unwrap();
    let full = ModelNlp::exact(Dense(Quadrature::default())).unwrap();
    assert_eq!(sparse.jacobian_pattern().nnz(), 2 * (Quadrature::N - 1));
    let lambda = [0.4, -1.1, 0.25, 0.9, -0.3];
    for shift in [0.0, 0.07] {
        let x: Vec<f64> = (0..Quadrature::N)
            .map(|i| 0.5 - 0.13 * i as f64 + shift)
            .collect();
        assert!(max_rel(&gradient(&sparse, &x), &gradient(&full, &x)) <= 1e-14);
        let (js, jd) = (jacobian(&sparse, &x), jacobian(&full, &x));
        assert!(max_rel(js.as_slice(), jd.as_slice()) <= 1e-14);
        let (hs, hd) = (
            hessian(&sparse, &x, 0.7, &lambda),
            hessian(&full, &x, 0.7, &lambda),
        );
        assert!(max_rel(hs.as_slice(), hd.as_slice()) <= 1e-13, "{hs} {hd}");
        // σ = 0 drops the blocks' objective outputs from the Hessian.
        let (hs, hd) = (
            hessian(&sparse, &x, 0.0, &lambda),
            hessian(&full, &x, 0.0, &lambda),
        );
        assert!(max_rel(hs.as_slice(), hd.as_slice()) <= 1e-13);
    }
    let x2: Vec<f64> = sparse.info().start.iter().map(|v| v * 0.9).collect();
    kept_hessians_match_fresh_evaluation(Quadrature::default(), &sparse.info().start, &x2);

    let msg = error_of(Quadrature {
        wrong_term: true,
        ..Default::default()
    });
    assert!(msg.contains("elements give objective"), "{msg}");
    let msg = error_of(Quadrature {
        past_m: true,
        ..Default::default()
    });
    assert!(
        msg.contains("element 5: output row 5 out of range (m = 5)"),
        "{msg}"
    );
}
