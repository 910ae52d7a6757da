//! The optimal-control layer against independent references: the minimum-energy double
//! integrator (closed form, and the exact optimum of its piecewise-constant discretisation), a
//! pendulum swing-up re-simulated by an independent integration, and a Lotka–Volterra fit on
//! seeded noisy data.

use stride::ad::Scalar;
use stride::algorithms::solve;
use stride::nlp::{Bounds, Model, ModelNlp, Nlp};
use stride::ocp::{
    CondensedNlp, Controls, GaussNewtonNlp, Horizon, Integrator, Measurement, Ocp, OcpError,
    OcpModel, OcpNlp, Transcription,
};
use stride::ode::{Dop853, Options};
use stride::solve::{Settings, Solution, Status};

/// ẍ = u from rest at 0 to rest at 1 in unit time, minimising ∫u²: u* = 6 − 12t, J* = 12,
/// costates λ = (−24, 24t − 12) for H = u² + λ₁v + λ₂u.
struct DoubleIntegrator;

impl Ocp for DoubleIntegrator {
    /// Radau degree 3 with linear controls: 4·2 + 2 inputs per interval.
    const MAX_ELEMENT_VARS: usize = 12;
    fn name(&self) -> String {
        "double integrator".into()
    }
    fn num_states(&self) -> usize {
        2
    }
    fn num_controls(&self) -> usize {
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
    fn initial_state_bounds(&self) -> Bounds {
        Bounds::equal(2, 0.0)
    }
    fn final_state_bounds(&self) -> Bounds {
        Bounds {
            lower: vec![1.0, 0.0],
            upper: vec![1.0, 0.0],
        }
    }
}

fn quiet() -> Settings {
    Settings {
        print_level: 0,
        tol: 1e-10,
        ..Settings::default()
    }
}

fn solved(model: OcpModel) -> (OcpNlp, Solution) {
    let nlp = OcpNlp::new(model).unwrap();
    let (solution, report) = solve(&nlp, &quiet()).unwrap();
    assert_eq!(report.status, Status::Optimal, "{}", nlp.model().name());
    (nlp, solution)
}

/// The optimum of min h Σ u_k² s.t. v(1) = h Σ u_k = 0, x(1) = h Σ u_k (1 − (k + ½)h) = 1
/// (piecewise-constant u on N intervals, exact integration): J = h cᵀ(AAᵀ)⁻¹c with c = (0, 1).
fn piecewise_constant_optimum(n: usize) -> f64 {
    let h = 1.0 / n as f64;
    let a: Vec<f64> = vec![h; n];
    let b: Vec<f64> = (0..n).map(|k| h * (1.0 - (k as f64 + 0.5) * h)).collect();
    let dot = |p: &[f64], q: &[f64]| p.iter().zip(q).map(|(x, y)| x * y).sum::<f64>();
    let (aa, ab, bb) = (dot(&a, &a), dot(&a, &b), dot(&b, &b));
    // (AAᵀ)⁻¹ applied to (0, 1): second component is aa / det
    h * aa / (aa * bb - ab * ab)
}

fn transcriptions(n: usize) -> [Transcription; 4] {
    [
        Transcription::single_shooting(n),
        Transcription::multiple_shooting(n),
        Transcription::multiple_shooting(n).with_integrator(Integrator::Rk4 { steps: 4 }),
        Transcription::collocation(n, 3),
    ]
}

#[test]
fn every_transcription_reaches_the_discrete_optimum_and_converges_at_second_order() {
    let mut errors = Vec::new();
    for n in [10, 20, 40] {
        let reference = piecewise_constant_optimum(n);
        for t in transcriptions(n) {
            let (_, s) = solved(OcpModel::new(DoubleIntegrator, t).unwrap());
            // RK4 and Radau-3 are exact for these piecewise-cubic states; the end states
            // are equal bounds, which the solver relaxes by its bound_relax_factor (1e-8, as
            // IPOPT), and the objective moves by the multiplier (~24) times that
            assert!(
                (s.objective - reference).abs() < 2e-7 * reference,
                "{t}: {} vs {reference}",
                s.objective
            );
        }
        errors.push(reference - 12.0);
    }
    for pair in errors.windows(2) {
        let order = (pair[0] / pair[1]).log2();
        assert!((order - 2.0).abs() < 0.05, "observed order {order}");
    }
}

#[test]
fn linear_controls_recover_the_closed_form_control_and_costates() {
    for t in transcriptions(8) {
        let t = t.with_controls(Controls::Linear);
        let (nlp, s) = solved(OcpModel::new(DoubleIntegrator, t).unwrap());
        assert!((s.objective - 12.0).abs() < 2e-6, "{t}: {}", s.objective);
        let model = nlp.model();
        let traj = model.trajectory(&s.x).unwrap();
        for (time, u) in traj.times.iter().zip(&traj.controls) {
            assert!(
                (u[0] - (6.0 - 12.0 * time)).abs() < 1e-6,
                "{t}: u({time}) = {}",
                u[0]
            );
        }
        // single shooting's come from the adjoints of its pass, the others' from multipliers
        let costates = nlp.costates(&s.x, &s.lambda).unwrap();
        assert!(costates.times.len() >= 8, "{t}: {:?}", costates.times);
        for (time, l) in costates.times.iter().zip(&costates.values) {
            assert!((l[0] + 24.0).abs() < 1e-5, "{t}: λ1({time}) = {}", l[0]);
            assert!(
                (l[1] - (24.0 * time - 12.0)).abs() < 1e-5,
                "{t}: λ2({time}) = {}",
                l[1]
            );
        }
    }
}

/// θ̈ = −sin θ + u (g/l = 1), |u| ≤ 0.45, from hanging at rest to upright at rest in T = 12,
/// minimising ∫u² (without the limit the optimum needs |u| up to 0.59; the problem has several
/// local optima, and the transcriptions may find different ones).
struct SwingUp;

impl Ocp for SwingUp {
    /// Radau degree 3: 4·2 + 1 inputs per interval.
    const MAX_ELEMENT_VARS: usize = 12;
    fn num_states(&self) -> usize {
        2
    }
    fn num_controls(&self) -> usize {
        1
    }
    fn horizon(&self) -> Horizon {
        Horizon::Fixed(12.0)
    }
    fn dynamics<D: Scalar>(&self, _t: D, x: &[D], u: &[D], _p: &[D], dx: &mut [D]) {
        dx[0] = x[1];
        dx[1] = u[0] - x[0].sin();
    }
    fn running_cost<D: Scalar>(&self, _t: D, _x: &[D], u: &[D], _p: &[D]) -> D {
        u[0] * u[0]
    }
    fn initial_state_bounds(&self) -> Bounds {
        Bounds::equal(2, 0.0)
    }
    fn final_state_bounds(&self) -> Bounds {
        let pi = std::f64::consts::PI;
        Bounds {
            lower: vec![pi, 0.0],
            upper: vec![pi, 0.0],
        }
    }
    fn control_bounds(&self) -> Bounds {
        Bounds::uniform(1, -0.45, 0.45)
    }
}

/// The end state of the pendulum driven by piecewise-constant `controls` over [0, T],
/// integrated in f64 at 1e-12 (independent of the transcription's elements).
fn simulate_swing_up(controls: &[f64], horizon: f64) -> [f64; 2] {
    let mut y = [0.0, 0.0];
    let h = horizon / controls.len() as f64;
    for (i, &u) in controls.iter().enumerate() {
        let mut ode = Dop853::<f64>::new(Options::with_tol(1e-12, 1e-12));
        ode.integrate(
            |_t, y: &[f64], dy: &mut [f64]| {
                dy[0] = y[1];
                dy[1] = u - y[0].sin();
            },
            i as f64 * h,
            (i + 1) as f64 * h,
            &mut y,
        )
        .unwrap();
    }
    y
}

#[test]
fn pendulum_swing_up_reaches_the_upright_state() {
    let n = 60;
    for (t, tol) in [
        (Transcription::single_shooting(n), 1e-6),
        (Transcription::multiple_shooting(n), 1e-6),
        (Transcription::collocation(n, 3), 1e-3),
    ] {
        let (nlp, s) = solved(OcpModel::new(SwingUp, t).unwrap());
        let model = nlp.model();
        let traj = model.trajectory(&s.x).unwrap();
        let controls: Vec<f64> = traj.controls[..n].iter().map(|u| u[0]).collect();
        assert!(
            controls.iter().all(|u| u.abs() <= 0.45 + 1e-7),
            "{t}: torque limit"
        );
        let end = simulate_swing_up(&controls, 12.0);
        assert!(
            (end[0] - std::f64::consts::PI).abs() < tol && end[1].abs() < tol,
            "{t}: re-simulated end state {end:?}"
        );
    }
}

/// Lotka–Volterra with unknown (α, β, δ, γ): ẋ = αx − βxy, ẏ = δxy − γy from (10, 5), both
/// populations measured every 0.5 time units with σ = 0.25. Without `prey_known` the initial
/// prey count is estimated too (bounds [0, 100]).
#[derive(Clone)]
struct PredatorPrey {
    data: Vec<Measurement>,
    prey_known: bool,
}

const TRUE_INITIAL_PREY: f64 = 10.0;

const TRUE_PARAMETERS: [f64; 4] = [1.0, 0.1, 0.075, 1.5];

fn lotka_volterra<D: Scalar>(x: &[D], p: &[D], dx: &mut [D]) {
    dx[0] = p[0] * x[0] - p[1] * x[0] * x[1];
    dx[1] = p[2] * x[0] * x[1] - p[3] * x[1];
}

impl Ocp for PredatorPrey {
    /// Radau degree 4: 5·2 states and 4 parameters per interval.
    const MAX_ELEMENT_VARS: usize = 16;
    fn num_states(&self) -> usize {
        2
    }
    fn num_parameters(&self) -> usize {
        4
    }
    fn horizon(&self) -> Horizon {
        Horizon::Fixed(10.0)
    }
    fn dynamics<D: Scalar>(&self, _t: D, x: &[D], _u: &[D], p: &[D], dx: &mut [D]) {
        lotka_volterra(x, p, dx)
    }
    fn initial_state_bounds(&self) -> Bounds {
        let prey = if self.prey_known { 10.0 } else { 100.0 };
        Bounds {
            lower: vec![if self.prey_known { 10.0 } else { 0.0 }, 5.0],
            upper: vec![prey, 5.0],
        }
    }
    fn state_bounds(&self) -> Bounds {
        Bounds::uniform(2, 0.0, f64::INFINITY)
    }
    fn parameter_bounds(&self) -> Bounds {
        Bounds::uniform(4, 0.0, 10.0)
    }
    fn measurements(&self) -> Vec<Measurement> {
        self.data.clone()
    }
}

/// A seeded standard normal sample (xorshift64* and Box–Muller), so the data are the same
/// on every machine.
struct Normal(u64);

impl Normal {
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn sample(&mut self) -> f64 {
        let (a, b) = (self.uniform().max(1e-300), self.uniform());
        (-2.0 * a.ln()).sqrt() * (2.0 * std::f64::consts::PI * b).cos()
    }
}

fn noisy_data(sigma: f64, seed: u64) -> Vec<Measurement> {
    let times: Vec<f64> = (1..=20).map(|k| 0.5 * k as f64).collect();
    let mut y = [10.0, 5.0];
    let mut states = Vec::new();
    Dop853::<f64>::new(Options::with_tol(1e-12, 1e-12))
        .integrate_to_times(
            |_t, x: &[f64], dx: &mut [f64]| lotka_volterra(x, &TRUE_PARAMETERS, dx),
            0.0,
            &times,
            &mut y,
            |_, _, s| states.push([s[0], s[1]]),
        )
        .unwrap();
    let mut noise = Normal(seed);
    times
        .iter()
        .zip(states)
        .map(|(&time, s)| Measurement {
            time,
            values: s.iter().map(|v| v + sigma * noise.sample()).collect(),
            std_dev: vec![sigma; 2],
        })
        .collect()
}

#[test]
fn lotka_volterra_fit_recovers_the_estimates_within_two_standard_errors() {
    let sigma = 0.25;
    let data = noisy_data(sigma, 0x5EED_1234);
    let guess = stride::ocp::Guess {
        parameters: Some(vec![0.8, 0.12, 0.06, 1.2]),
        states: data.iter().map(|m| (m.time, m.values.clone())).collect(),
        ..Default::default()
    };
    let cases = [
        (Transcription::multiple_shooting(20), true),
        (Transcription::collocation(40, 4), true),
        (Transcription::multiple_shooting(20), false),
        (Transcription::single_shooting(20), false),
    ];
    for (t, prey_known) in cases {
        let problem = PredatorPrey {
            data: data.clone(),
            prey_known,
        };
        let model = OcpModel::new(problem, t)
            .unwrap()
            .with_guess(&guess)
            .unwrap();
        let (nlp, s) = solved(model);
        let fit = stride::ocp::fit(nlp.model(), &s.x, 1e-10).unwrap();
        let (names, truth): (Vec<&str>, Vec<f64>) = if prey_known {
            (vec!["p0", "p1", "p2", "p3"], TRUE_PARAMETERS.to_vec())
        } else {
            let truth = [&[TRUE_INITIAL_PREY][..], &TRUE_PARAMETERS].concat();
            (vec!["x0[0]", "p0", "p1", "p2", "p3"], truth)
        };
        assert_eq!(fit.names, names, "{t}");
        assert_eq!(
            fit.estimates[fit.names.len() - 4..],
            s.x[nlp.model().layout().parameters()]
        );
        for (j, name) in names.iter().enumerate() {
            let (value, se) = (fit.estimates[j], fit.standard_errors[j]);
            let z = (value - truth[j]) / se;
            assert!(
                z.abs() < 2.0,
                "{t}: {name} = {value} is {z:.2} SE from the truth"
            );
            assert!(se < 0.1 * truth[j], "{t}: SE of {name} {se}");
        }
        // the weighted misfit of a right model is about half the number of residuals
        assert!((5.0..40.0).contains(&fit.misfit), "misfit {}", fit.misfit);
    }
}

#[test]
fn gauss_newton_reaches_the_exact_hessian_optimum_with_the_fit_information_as_hessian() {
    let data = noisy_data(0.25, 0x5EED_1234);
    let guess = stride::ocp::Guess {
        parameters: Some(vec![0.8, 0.12, 0.06, 1.2]),
        states: data.iter().map(|m| (m.time, m.values.clone())).collect(),
        ..Default::default()
    };
    let problem = PredatorPrey {
        data,
        prey_known: false,
    };
    for t in [
        Transcription::multiple_shooting(20),
        Transcription::single_shooting(20),
    ] {
        let model = OcpModel::new(problem.clone(), t)
            .unwrap()
            .with_guess(&guess)
            .unwrap();
        let exact_nlp = OcpNlp::new(model.clone()).unwrap();
        let (exact, exact_report) = solve(&exact_nlp, &quiet()).unwrap();
        assert_eq!(exact_report.status, Status::Optimal, "{t}");
        let gn = GaussNewtonNlp::new(model).unwrap();
        let (s, report) = solve(&gn, &quiet()).unwrap();
        assert_eq!(report.status, Status::Optimal, "{t}");
        let relative = (s.objective - exact.objective).abs() / exact.objective;
        assert!(
            relative < 1e-9,
            "{t}: {} against {}",
            s.objective,
            exact.objective
        );
        let p = gn.model().layout().parameters();
        for (a, b) in s.x[p.clone()].iter().zip(&exact.x[p.clone()]) {
            assert!((a - b).abs() < 1e-6 * b.abs(), "{t}: {a} against {b}");
        }
        // The Hessian at the optimum is the information matrix JᵀJ of the fit statistics (in
        // the prey's initial count and p; the predator's is fixed), a separate computation.
        let fit = stride::ocp::fit(gn.model(), &s.x, 1e-10).unwrap();
        let information = fit.covariance.clone().try_inverse().unwrap();
        let pattern = gn.hessian_pattern();
        let mut h = vec![0.0; pattern.nnz()];
        gn.hessian(&s.x, 1.0, &s.lambda, &mut h).unwrap();
        let layout = gn.model().layout();
        let variables: Vec<usize> = [layout.state(0).start].into_iter().chain(p).collect();
        if matches!(t.method, stride::ocp::Method::SingleShooting(_)) {
            for (a, &va) in variables.iter().enumerate() {
                for (b, &vb) in variables.iter().enumerate().take(a + 1) {
                    let entry = h[pattern.find(va, vb).unwrap()];
                    let reference = information[(a, b)];
                    assert!(
                        (entry - reference).abs() <= 1e-6 * reference.abs().max(1.0),
                        "{t}: H({va}, {vb}) = {entry}, JᵀJ {reference}"
                    );
                }
            }
        }
        eprintln!(
            "{t}: Gauss–Newton {} iterations, exact Hessian {} (objective {:.6})",
            report.iterations, exact_report.iterations, s.objective
        );
    }
}

#[test]
fn inconsistent_problems_are_named_errors() {
    struct Bad(Bounds);
    impl Ocp for Bad {
        fn name(&self) -> String {
            "bad".into()
        }
        fn num_states(&self) -> usize {
            2
        }
        fn horizon(&self) -> Horizon {
            Horizon::Parameter(0)
        }
        fn num_parameters(&self) -> usize {
            1
        }
        fn parameter_bounds(&self) -> Bounds {
            self.0.clone()
        }
        fn dynamics<D: Scalar>(&self, _t: D, x: &[D], _u: &[D], _p: &[D], dx: &mut [D]) {
            dx.copy_from_slice(x);
        }
    }
    let err = |b: Bounds| match OcpModel::new(Bad(b), Transcription::multiple_shooting(4)) {
        Err(OcpError::Problem { problem, message }) => format!("{problem}: {message}"),
        Err(e) => panic!("unexpected {e}"),
        Ok(_) => panic!("accepted"),
    };
    assert!(
        err(Bounds::uniform(1, 0.0, 5.0)).contains("horizon parameter 0 needs a lower bound > 0")
    );
    assert!(err(Bounds::uniform(2, 1.0, 5.0)).contains("parameter bounds have 2 lower"));
    assert!(err(Bounds::uniform(1, 5.0, 1.0)).contains("parameter bounds[0]: [5, 1] is empty"));
    let names = stride::nlp::Model::constraint_names(
        &OcpModel::new(SwingUp, Transcription::collocation(2, 2)).unwrap(),
    );
    assert_eq!(
        names,
        [
            "x0'[0.1]", "x1'[0.1]", "x0'[0.2]", "x1'[0.2]", "x0'[1.1]", "x1'[1.1]", "x0'[1.2]",
            "x1'[1.2]"
        ]
    );
    let t = Transcription::collocation(4, 12);
    assert!(matches!(
        OcpModel::new(Bad(Bounds::uniform(1, 1.0, 2.0)), t),
        Err(OcpError::Transcription(..))
    ));
    let measured = PredatorPrey {
        prey_known: true,
        data: vec![Measurement {
            time: 11.0,
            values: vec![1.0, 1.0],
            std_dev: vec![0.1, 0.1],
        }],
    };
    let e = OcpModel::new(measured, Transcription::multiple_shooting(4))
        .err()
        .unwrap();
    assert!(
        e.to_string()
            .contains("measurement 0 at t = 11 is outside [0, 10]"),
        "{e}"
    );
}

/// The double integrator reaching x(1) = a at rest: u* = a(6 − 12t), J* = 12a².
struct Reach(f64);

impl Ocp for Reach {
    /// Radau degree 3 with linear controls: 4·2 + 2 inputs per interval.
    const MAX_ELEMENT_VARS: usize = 12;
    fn num_states(&self) -> usize {
        2
    }
    fn num_controls(&self) -> usize {
        1
    }
    fn horizon(&self) -> Horizon {
        Horizon::Fixed(1.0)
    }
    fn dynamics<D: Scalar>(&self, t: D, x: &[D], u: &[D], p: &[D], dx: &mut [D]) {
        DoubleIntegrator.dynamics(t, x, u, p, dx)
    }
    fn running_cost<D: Scalar>(&self, _t: D, _x: &[D], u: &[D], _p: &[D]) -> D {
        u[0] * u[0]
    }
    fn initial_state_bounds(&self) -> Bounds {
        Bounds::equal(2, 0.0)
    }
    fn final_state_bounds(&self) -> Bounds {
        Bounds {
            lower: vec![self.0, 0.0],
            upper: vec![self.0, 0.0],
        }
    }
}

#[test]
fn continuation_warm_starts_each_step_and_reaches_every_optimum() {
    let values = [1.0, 1.25, 1.5, 1.75, 2.0];
    let t = Transcription::collocation(10, 3).with_controls(Controls::Linear);
    let build = |a: f64| {
        let model = OcpModel::new(Reach(a), t)
            .map_err(|e| stride::solve::SolveError::Problem(e.to_string()))?;
        ModelNlp::exact(model).map_err(|e| stride::solve::SolveError::Problem(e.to_string()))
    };
    let steps = stride::algorithms::continuation(&values, build, &quiet());
    assert_eq!(steps.len(), values.len());
    for (k, step) in steps.iter().enumerate() {
        let (s, report) = step.run.as_ref().unwrap();
        assert_eq!(report.status, Status::Optimal);
        let exact = 12.0 * step.value * step.value;
        assert!(
            (s.objective - exact).abs() < 1e-6 * exact,
            "a = {}: {}",
            step.value,
            s.objective
        );
        assert_eq!(step.warm, k > 0);
    }
    // a warm step needs no more iterations than the same problem from its cold start
    let cold = solve(&build(2.0).unwrap(), &quiet()).unwrap().1.iterations;
    let warm = steps[4].run.as_ref().unwrap().1.iterations;
    assert!(warm <= cold, "warm {warm} vs cold {cold} iterations");
}

#[test]
fn dense_samples_follow_the_closed_form_states() {
    // with linear controls every transcription is exact: x(t) = 3t² − 2t³, v(t) = 6t − 6t²
    for t in transcriptions(6) {
        let t = t.with_controls(Controls::Linear);
        let (nlp, s) = solved(OcpModel::new(DoubleIntegrator, t).unwrap());
        let dense = nlp.model().sample(&s.x, 7).unwrap();
        assert_eq!(dense.times.len(), 6 * 7 + 1);
        for ((time, x), u) in dense.times.iter().zip(&dense.states).zip(&dense.controls) {
            let (pos, vel) = (
                3.0 * time * time - 2.0 * time.powi(3),
                6.0 * time - 6.0 * time * time,
            );
            assert!(
                (x[0] - pos).abs() < 1e-6 && (x[1] - vel).abs() < 1e-6,
                "{t}: x({time}) = {x:?}"
            );
            assert!((u[0] - (6.0 - 12.0 * time)).abs() < 1e-6, "{t}: u({time})");
        }
    }
}

/// A problem using every piece single shooting condenses: a free horizon and a gain as
/// parameters, linear controls, a running and a terminal cost, a path constraint, boundary
/// constraints and a state bound (a row at every node after the first).
struct Everything;

impl Ocp for Everything {
    /// The dense reference differentiates all 10 variables at once.
    const MAX_ELEMENT_VARS: usize = 12;
    fn num_states(&self) -> usize {
        2
    }
    fn num_controls(&self) -> usize {
        1
    }
    fn num_parameters(&self) -> usize {
        2
    }
    fn horizon(&self) -> Horizon {
        Horizon::Parameter(0)
    }
    fn dynamics<D: Scalar>(&self, t: D, x: &[D], u: &[D], p: &[D], dx: &mut [D]) {
        dx[0] = x[1] + t * 0.1;
        dx[1] = -x[0].sin() + u[0] * p[1];
    }
    fn running_cost<D: Scalar>(&self, _t: D, x: &[D], u: &[D], _p: &[D]) -> D {
        u[0] * u[0] + x[0] * x[0] * x[1] * 0.1
    }
    fn terminal_cost<D: Scalar>(&self, xf: &[D], p: &[D]) -> D {
        xf[0] * xf[0] * p[1] + xf[1].cos()
    }
    fn num_path_constraints(&self) -> usize {
        1
    }
    fn path_constraints<D: Scalar>(&self, _t: D, x: &[D], u: &[D], _p: &[D], c: &mut [D]) {
        c[0] = x[0] * u[0] + x[1] * x[1];
    }
    fn path_bounds(&self) -> Bounds {
        Bounds::uniform(1, -10.0, 10.0)
    }
    fn num_boundary_constraints(&self) -> usize {
        2
    }
    fn boundary_constraints<D: Scalar>(&self, x0: &[D], xf: &[D], p: &[D], b: &mut [D]) {
        b[0] = xf[0] - x0[0] * p[1];
        b[1] = xf[1] + x0[1] * x0[1];
    }
    fn state_bounds(&self) -> Bounds {
        Bounds {
            lower: vec![-5.0, f64::NEG_INFINITY],
            upper: vec![5.0, f64::INFINITY],
        }
    }
    fn parameter_bounds(&self) -> Bounds {
        Bounds::uniform(2, 0.5, 3.0)
    }
}

/// Dense pattern values as a full row-major matrix.
fn full(pattern: &stride::ad::SparsityPattern, values: &[f64]) -> Vec<f64> {
    let n = pattern.ncols();
    let mut m = vec![0.0; pattern.nrows() * n];
    for ((r, c), v) in pattern.entries().zip(values) {
        m[r * n + c] = *v;
    }
    m
}

/// Everything `nlp` says at `x`: objective, constraints, gradient, Jacobian and Hessian.
fn derivatives(nlp: &dyn Nlp, x: &[f64]) -> Vec<Vec<f64>> {
    let (n, m) = (nlp.info().n(), nlp.info().m());
    let (mut c, mut g) = (vec![0.0; m], vec![0.0; n]);
    nlp.constraints(x, &mut c).unwrap();
    nlp.gradient(x, &mut g).unwrap();
    let mut j = vec![0.0; nlp.jacobian_pattern().nnz()];
    nlp.jacobian(x, &mut j).unwrap();
    let lambda: Vec<f64> = (0..m).map(|k| (k as f64 * 0.7).cos()).collect();
    let mut h = vec![0.0; nlp.hessian_pattern().nnz()];
    nlp.hessian(x, 0.8, &lambda, &mut h).unwrap();
    vec![
        vec![nlp.objective(x).unwrap()],
        c,
        g,
        full(nlp.jacobian_pattern(), &j),
        full(nlp.hessian_pattern(), &h),
    ]
}

#[test]
fn condensed_single_shooting_equals_dense_ad_of_the_whole_pass() {
    for integrator in [
        Integrator::Dop853 { tol: 1e-10 },
        Integrator::Rk4 { steps: 3 },
    ] {
        let t = Transcription::single_shooting(5)
            .with_controls(Controls::Linear)
            .with_integrator(integrator);
        let model = || OcpModel::new(Everything, t).unwrap();
        // n = 2 + 6 + 2; rows: 6 path, 2 boundary, 5 bounds of x0
        assert_eq!(
            (model().num_variables(), model().num_constraints()),
            (10, 13)
        );
        let dense = ModelNlp::exact(model()).unwrap();
        let condensed = CondensedNlp::new(model()).unwrap();
        for shift in [0.0, 0.3] {
            let x: Vec<f64> = (0..10)
                .map(|j| 0.2 + 0.3 * ((j as f64) * 1.7 + shift).sin())
                .map(|v| if v < 0.6 { v + 0.8 } else { v })
                .collect();
            let (a, b) = (derivatives(&dense, &x), derivatives(&condensed, &x));
            for (what, (a, b)) in ["f", "g", "∇f", "J", "H"].iter().zip(a.iter().zip(&b)) {
                let scale = a.iter().fold(1.0f64, |m, v| m.max(v.abs()));
                let gap = a
                    .iter()
                    .zip(b)
                    .fold(0.0f64, |m, (p, q)| m.max((p - q).abs()));
                assert!(
                    gap <= 1e-11 * scale,
                    "{t}: {what} differs by {gap:.2e} (scale {scale:.1e})"
                );
            }
        }
    }
    let multiple = OcpModel::new(Everything, Transcription::multiple_shooting(5)).unwrap();
    assert!(matches!(
        CondensedNlp::new(multiple),
        Err(OcpError::Transcription(..))
    ));
}
