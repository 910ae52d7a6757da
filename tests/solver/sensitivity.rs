//! Parametric sensitivity (`stride::solve::sensitivity`) against central differences of
//! re-solved optima (relative step 10⁻⁴, warm-started) and closed forms, and the cases where
//! its assumptions fail, reported as such.

use stride::ad::{EvalResult, Scalar};
use stride::algorithms::{solve, solve_controlled};
use stride::nlp::{Bounds, Model, ModelNlp, Nlp};
use stride::ocp::{Horizon, Integrator, Ocp, OcpModel, OcpNlp, Transcription};
use stride::solve::sensitivity::{
    Parameter, Sensitivity, SensitivityError, objective_derivatives, sensitivity,
};
use stride::solve::{Settings, Solution, SolveControl, Status, WarmStart};

fn tight() -> Settings {
    Settings {
        print_level: 0,
        tol: 1e-10,
        ..Settings::default()
    }
}

/// Solves `nlp`, warm-started from `warm` if given, to `tol` = 10⁻¹⁰.
fn solved(nlp: &dyn Nlp, warm: Option<&Solution>) -> Solution {
    let warm = warm.map(WarmStart::from_solution);
    let control = SolveControl {
        warm_start: warm.as_ref(),
        ..SolveControl::default()
    };
    let (solution, report) = solve_controlled(nlp, &tight(), control).unwrap();
    assert_eq!(report.status, Status::Optimal, "{}", nlp.info().name);
    solution
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

/// HS071 with the product constraint's bound as the parameter p, the variable x₄ fixed at p:
/// min x₀x₃(x₀ + x₁ + x₂) + x₂ s.t. x₀x₁x₂x₃ − p ≥ 0, Σ xᵢ² = 40, 1 ≤ xᵢ ≤ 5. p = 25 is
/// HS071 itself.
struct Hs071 {
    p: f64,
}

impl Model for Hs071 {
    fn name(&self) -> String {
        format!("hs071 at p = {}", self.p)
    }
    fn num_variables(&self) -> usize {
        5
    }
    fn num_constraints(&self) -> usize {
        2
    }
    fn variable_bounds(&self) -> Bounds {
        Bounds {
            lower: vec![1.0, 1.0, 1.0, 1.0, self.p],
            upper: vec![5.0, 5.0, 5.0, 5.0, self.p],
        }
    }
    fn constraint_bounds(&self) -> Bounds {
        Bounds {
            lower: vec![0.0, 40.0],
            upper: vec![f64::INFINITY, 40.0],
        }
    }
    fn start(&self) -> Vec<f64> {
        vec![1.0, 5.0, 5.0, 1.0, self.p]
    }
    fn variable_names(&self) -> Vec<String> {
        ["x1", "x2", "x3", "x4", "p"].map(String::from).to_vec()
    }
    fn objective<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
        Ok(x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2])
    }
    fn constraints<D: Scalar>(&self, x: &[D], g: &mut [D]) -> EvalResult<()> {
        g[0] = x[0] * x[1] * x[2] * x[3] - x[4];
        g[1] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3];
        Ok(())
    }
}

/// The optimum of `model(p)` and its sensitivity in the parameter variable `q`, with the
/// optima re-solved at p(1 ± 10⁻⁴) from it.
struct Differenced {
    at: Solution,
    sensitivity: Sensitivity,
    up: Solution,
    down: Solution,
    step: f64,
}

fn differenced<M: Model>(model: impl Fn(f64) -> M, p: f64, q: usize) -> Differenced {
    let nlp = ModelNlp::exact(model(p)).unwrap();
    let at = solved(&nlp, None);
    let sensitivity = sensitivity(&nlp, &at, &[Parameter::Variable(q)]).unwrap();
    let step = 1e-4 * p;
    let resolve = |p: f64| solved(&ModelNlp::exact(model(p)).unwrap(), Some(&at));
    Differenced {
        up: resolve(p + step),
        down: resolve(p - step),
        at,
        sensitivity,
        step,
    }
}

#[test]
fn the_optimal_value_moves_with_a_constraint_bound_by_the_bounds_multiplier() {
    let d = differenced(|p| Hs071 { p }, 25.0, 4);
    let s = &d.sensitivity;
    assert!(
        (d.at.objective - 17.0140173).abs() < 1e-6,
        "{}",
        d.at.objective
    );
    // The envelope theorem: df*/dp = ∂L/∂p = λ₀ ∂g₀/∂p = −λ₀ (IPOPT's signs, λ₀ < 0 on an
    // active lower side).
    assert!(d.at.lambda[0] < 0.0);
    assert!(relative(s.objective[0], -d.at.lambda[0]) < 1e-9);
    let central = (d.up.objective - d.down.objective) / (2.0 * d.step);
    assert!(
        relative(s.objective[0], central) < 1e-5,
        "df*/dp {} against central differences {central}",
        s.objective[0]
    );
    // x₀ sits on its lower bound 1 (dx₀/dp = 0); the other three move.
    for j in 0..4 {
        let central = (d.up.x[j] - d.down.x[j]) / (2.0 * d.step);
        let error = (s.x[0][j] - central).abs() / central.abs().max(1e-3);
        assert!(error < 1e-5, "dx{j}/dp {} against {central}", s.x[0][j]);
    }
    assert_eq!(s.x[0][0], 0.0);
    assert_eq!(s.x[0][4], 1.0);
    // dλ/dp and d²f*/dp² against the differences of the re-solved multipliers.
    for i in 0..2 {
        let central = (d.up.lambda[i] - d.down.lambda[i]) / (2.0 * d.step);
        assert!(
            relative(s.lambda[0][i], central) < 1e-5,
            "dλ{i}/dp {} against {central}",
            s.lambda[0][i]
        );
    }
    let second = (-d.up.lambda[0] + d.down.lambda[0]) / (2.0 * d.step);
    assert!(relative(s.objective_hessian[0][0], second) < 1e-5);
    // The first-order estimate of the perturbed solution is second-order accurate.
    let estimate = s.estimate(&d.at.x, &[d.step]);
    let miss = (0..4).fold(0.0f64, |a, j| a.max((estimate[j] - d.up.x[j]).abs()));
    assert!(miss < 10.0 * d.step * d.step, "{miss}");
}

/// ẍ = u from rest at 0 to rest at the distance d (the parameter p₀, fixed) in unit time,
/// min ∫u² with u piecewise constant on N intervals: J* = 12 d² N²/(N² − 1) (the exact
/// optimum of the discretisation; 12d² as N → ∞), so dJ*/dd = 24 d N²/(N² − 1), and the
/// optimal trajectory is proportional to d.
struct Reach {
    distance: f64,
}

impl Ocp for Reach {
    const MAX_ELEMENT_VARS: usize = 12;
    fn num_states(&self) -> usize {
        2
    }
    fn num_controls(&self) -> usize {
        1
    }
    fn num_parameters(&self) -> usize {
        1
    }
    fn horizon(&self) -> Horizon {
        Horizon::Fixed(1.0)
    }
    fn dynamics<D: Scalar>(&self, _t: D, x: &[D], u: &[D], _p: &[D], dx: &mut [D]) {
        dx[0] = x[1];
        dx[1] = u[0];
    }
    fn running_cost<D: Scalar>(&self, _t: D, _x: &[D], u: &[D], _p: &[D]) -> D {
        u[0] * u[0]
    }
    fn num_boundary_constraints(&self) -> usize {
        2
    }
    fn boundary_constraints<D: Scalar>(&self, _x0: &[D], xf: &[D], p: &[D], b: &mut [D]) {
        b[0] = xf[0] - p[0];
        b[1] = xf[1];
    }
    fn initial_state_bounds(&self) -> Bounds {
        Bounds::equal(2, 0.0)
    }
    fn parameter_bounds(&self) -> Bounds {
        Bounds::equal(1, self.distance)
    }
}

#[test]
fn every_transcription_differentiates_the_reach_in_its_fixed_distance() {
    let n = 10;
    let factor = (n * n) as f64 / (n * n - 1) as f64;
    let transcriptions = [
        Transcription::single_shooting(n),
        Transcription::multiple_shooting(n),
        Transcription::multiple_shooting(n).with_integrator(Integrator::Rk4 { steps: 4 }),
        Transcription::collocation(n, 3),
    ];
    for t in transcriptions {
        let d = 0.7;
        let nlp = |d: f64| OcpNlp::new(OcpModel::new(Reach { distance: d }, t).unwrap());
        let at_d = nlp(d).unwrap();
        let q = at_d.model().layout().parameters().start;
        let at = solved(&at_d, None);
        assert!(
            relative(at.objective, 12.0 * d * d * factor) < 1e-9,
            "{t}: {}",
            at.objective
        );
        let s = sensitivity(&at_d, &at, &[Parameter::Variable(q)]).unwrap();
        let closed = 24.0 * d * factor;
        assert!(
            relative(s.objective[0], closed) < 1e-8,
            "{t}: {} vs {closed}",
            s.objective[0]
        );
        assert!(
            relative(s.objective_hessian[0][0], 24.0 * factor) < 1e-8,
            "{t}"
        );
        // x*(d) = d x*(1): dx*/dd = x*/d, in every variable.
        for (j, (&dx, &x)) in s.x[0].iter().zip(&at.x).enumerate() {
            assert!(
                (dx - x / d).abs() < 1e-8 * (1.0 + (x / d).abs()),
                "{t}: x[{j}]: {dx} vs {}",
                x / d
            );
        }
        let step = 1e-4 * d;
        let up = solved(&nlp(d + step).unwrap(), Some(&at)).objective;
        let down = solved(&nlp(d - step).unwrap(), Some(&at)).objective;
        let central = (up - down) / (2.0 * step);
        assert!(
            relative(s.objective[0], central) < 1e-5,
            "{t}: {} vs {central}",
            s.objective[0]
        );
    }
}

/// min (x₀ − c)² + (x₁ − p)², x₀ ≤ 1, p fixed: with c = 1 the optimum x₀ = 1 is on its bound
/// with a zero multiplier (weakly active); with c = 2 the bound holds it with multiplier 2.
struct Corner {
    c: f64,
}

impl Model for Corner {
    fn num_variables(&self) -> usize {
        3
    }
    fn variable_bounds(&self) -> Bounds {
        Bounds {
            lower: vec![f64::NEG_INFINITY, f64::NEG_INFINITY, 0.5],
            upper: vec![1.0, f64::INFINITY, 0.5],
        }
    }
    fn start(&self) -> Vec<f64> {
        vec![0.0, 0.0, 0.5]
    }
    fn objective<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
        let a = x[0] - self.c;
        let b = x[1] - x[2];
        Ok(a * a + b * b)
    }
}

#[test]
fn a_bound_active_with_a_zero_multiplier_is_reported_not_differentiated() {
    let nlp = ModelNlp::exact(Corner { c: 1.0 }).unwrap();
    let (at, _) = solve(&nlp, &tight()).unwrap();
    match sensitivity(&nlp, &at, &[Parameter::Variable(2)]) {
        Err(SensitivityError::WeaklyActive { what, .. }) => {
            assert!(what.contains("x[0]") && what.contains("upper"), "{what}")
        }
        other => panic!("expected a weakly active bound, got {other:?}"),
    }
    // Held by a positive multiplier, the same bound is differentiable: x₀ stays, x₁ follows p.
    let nlp = ModelNlp::exact(Corner { c: 2.0 }).unwrap();
    let (at, _) = solve(&nlp, &tight()).unwrap();
    let s = sensitivity(&nlp, &at, &[Parameter::Variable(2)]).unwrap();
    assert_eq!(s.x[0][0], 0.0);
    assert!((s.x[0][1] - 1.0).abs() < 1e-12);
    assert!(s.objective[0].abs() < 1e-9, "{}", s.objective[0]);
    assert!(
        s.z_upper[0][0].abs() < 1e-12,
        "the multiplier 2(c − x₀) does not move with p"
    );
}

/// min (x₀ − p)² + 3p, x₀ ≤ 1, at p = 1: the bound is weakly active (multiplier 2(p − x₀) =
/// 0), and f*(p) = 3p for p ≤ 1, (p − 1)² + 3p beyond: its second derivative jumps at p = 1,
/// its first, 3, does not.
struct Kink;

impl Model for Kink {
    fn num_variables(&self) -> usize {
        2
    }
    fn variable_bounds(&self) -> Bounds {
        Bounds {
            lower: vec![f64::NEG_INFINITY, 1.0],
            upper: vec![1.0, 1.0],
        }
    }
    fn start(&self) -> Vec<f64> {
        vec![0.0, 1.0]
    }
    fn objective<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
        let a = x[0] - x[1];
        Ok(a * a + x[1] * 3.0)
    }
}

#[test]
fn a_weakly_active_bound_keeps_the_first_derivative_of_the_optimal_value() {
    let nlp = ModelNlp::exact(Kink).unwrap();
    let (at, _) = solve(&nlp, &tight()).unwrap();
    assert!(matches!(
        sensitivity(&nlp, &at, &[Parameter::Variable(1)]),
        Err(SensitivityError::WeaklyActive { .. })
    ));
    let df = objective_derivatives(&nlp, &at, &[Parameter::Variable(1)]).unwrap();
    // An interior point stops at a distance ~√μ from a weakly active bound, and ∂L/∂p =
    // 3 + 2(1 − x₀) there: 3 up to that distance, and exactly the envelope's value at x*.
    let slack = 1.0 - at.x[0];
    assert!(slack > 0.0 && slack < 1e-4, "x₀ = {}", at.x[0]);
    assert!((df[0] - (3.0 + 2.0 * slack)).abs() < 1e-12, "{}", df[0]);
    // As for sensitivity, a parameter must be one.
    assert!(matches!(
        objective_derivatives(&nlp, &at, &[Parameter::Variable(0)]),
        Err(SensitivityError::NotFixed { .. })
    ));
}

/// min x₀² + x₁² s.t. x₀ + x₁ = p and 2x₀ + 2x₁ = 2p: a solvable problem whose active
/// gradients are dependent, so its multipliers are not unique (LICQ fails).
struct Twice;

impl Model for Twice {
    fn num_variables(&self) -> usize {
        3
    }
    fn num_constraints(&self) -> usize {
        2
    }
    fn variable_bounds(&self) -> Bounds {
        Bounds {
            lower: vec![f64::NEG_INFINITY, f64::NEG_INFINITY, 1.0],
            upper: vec![f64::INFINITY, f64::INFINITY, 1.0],
        }
    }
    fn start(&self) -> Vec<f64> {
        vec![0.0, 0.0, 1.0]
    }
    fn objective<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
        Ok(x[0] * x[0] + x[1] * x[1])
    }
    fn constraints<D: Scalar>(&self, x: &[D], g: &mut [D]) -> EvalResult<()> {
        g[0] = x[0] + x[1] - x[2];
        g[1] = (x[0] + x[1] - x[2]) * 2.0;
        Ok(())
    }
}

#[test]
fn dependent_active_constraints_and_misnamed_parameters_are_reported() {
    let nlp = ModelNlp::exact(Twice).unwrap();
    let (at, report) = solve(&nlp, &tight()).unwrap();
    assert!(report.status.is_success());
    let error = sensitivity(&nlp, &at, &[Parameter::Variable(2)]).unwrap_err();
    assert!(
        matches!(error, SensitivityError::Inertia { .. }) && error.to_string().contains("LICQ"),
        "{error}"
    );
    // A free variable is not a parameter, nor is an index beyond n.
    let error = sensitivity(&nlp, &at, &[Parameter::Variable(0)]).unwrap_err();
    assert!(
        error.to_string().contains("'x[0]' is not a parameter"),
        "{error}"
    );
    assert!(matches!(
        sensitivity(&nlp, &at, &[Parameter::Variable(3)]),
        Err(SensitivityError::BadIndex { n: 3, m: 2, .. })
    ));
    let twice = [Parameter::Variable(2), Parameter::Variable(2)];
    assert!(matches!(
        sensitivity(&nlp, &at, &twice),
        Err(SensitivityError::BadIndex { .. })
    ));
}

/// HS071 as sIPOPT and Pyomo's sensitivity toolbox pose it: the parameter a free variable
/// x₄ held by the row x₄ = b (`sens_init_constr`), b = 25 the row's value.
struct Hs071Row;

impl Model for Hs071Row {
    fn num_variables(&self) -> usize {
        5
    }
    fn num_constraints(&self) -> usize {
        3
    }
    fn variable_bounds(&self) -> Bounds {
        Bounds {
            lower: vec![1.0, 1.0, 1.0, 1.0, f64::NEG_INFINITY],
            upper: vec![5.0, 5.0, 5.0, 5.0, f64::INFINITY],
        }
    }
    fn constraint_bounds(&self) -> Bounds {
        Bounds {
            lower: vec![0.0, 40.0, 25.0],
            upper: vec![f64::INFINITY, 40.0, 25.0],
        }
    }
    fn start(&self) -> Vec<f64> {
        vec![1.0, 5.0, 5.0, 1.0, 25.0]
    }
    fn objective<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
        Hs071 { p: 25.0 }.objective(x)
    }
    fn constraints<D: Scalar>(&self, x: &[D], g: &mut [D]) -> EvalResult<()> {
        Hs071 { p: 25.0 }.constraints(x, &mut g[..2])?;
        g[2] = x[4];
        Ok(())
    }
}

#[test]
fn the_value_of_an_equality_row_is_a_parameter_as_sipopt_has_it() {
    let by_variable = differenced(|p| Hs071 { p }, 25.0, 4);
    let nlp = ModelNlp::exact(Hs071Row).unwrap();
    let at = solved(&nlp, None);
    let s = sensitivity(&nlp, &at, &[Parameter::RowValue(2)]).unwrap();
    let v = &by_variable.sensitivity;
    // The same derivatives as with the parameter a fixed variable: df*/db = −λ₂.
    assert!(relative(s.objective[0], -at.lambda[2]) < 1e-12);
    assert!(
        relative(s.objective[0], v.objective[0]) < 1e-7,
        "{} {}",
        s.objective[0],
        v.objective[0]
    );
    assert!(relative(s.objective_hessian[0][0], v.objective_hessian[0][0]) < 1e-6);
    for j in 0..5 {
        assert!(
            (s.x[0][j] - v.x[0][j]).abs() < 1e-7,
            "dx{j}: {} {}",
            s.x[0][j],
            v.x[0][j]
        );
    }
    // A row with a range is not a parameter.
    let error = sensitivity(&nlp, &at, &[Parameter::RowValue(0)]).unwrap_err();
    assert!(
        matches!(error, SensitivityError::NotFixed { .. }),
        "{error}"
    );
}
