//! The element functions of a transcribed problem: one shooting interval (integrated with its
//! running cost and measurements), one collocation interval, and the node, boundary and
//! terminal pieces. Each is generic over the scalar and reads only its own variables.

use crate::ad::{EvalError, EvalResult, Scalar};
use crate::ode::{Dop853, Integrator as _, OdeError, Options, Rk4};

use super::problem::{Horizon, Measurement, Ocp};
use super::radau::Radau;
use super::transcription::{Controls, Integrator};

/// What a problem's elements need besides the problem: the grid and the measurements.
#[derive(Debug, Clone)]
pub(super) struct Grid {
    pub t0: f64,
    pub horizon: Horizon,
    pub intervals: usize,
    pub controls: Controls,
    /// For each interval, its measurements as (σ ∈ [0, 1] within the interval, index).
    pub measured: Vec<Vec<(f64, usize)>>,
    pub measurements: Vec<Measurement>,
}

impl Grid {
    /// The duration T, fixed or the horizon parameter.
    pub fn duration<D: Scalar>(&self, p: &[D]) -> D {
        match self.horizon {
            Horizon::Fixed(t) => D::from(t),
            Horizon::Parameter(k) => p[k],
        }
    }

    /// The interval length h = T/N and node i's time t₀ + i·h.
    pub fn node_time<D: Scalar>(&self, p: &[D], i: usize) -> (D, D) {
        let h = self.duration(p) * (1.0 / self.intervals as f64);
        (h, h * i as f64 + self.t0)
    }

    /// ½ Σ ((y − ŷ)/σ)² of measurement `k` for the outputs `y`.
    fn misfit<D: Scalar>(&self, k: usize, y: &[D]) -> D {
        let m = &self.measurements[k];
        let mut sum = D::from(0.0);
        for ((yi, v), s) in y.iter().zip(&m.values).zip(&m.std_dev) {
            let r = (*yi - *v) * (1.0 / s);
            sum += r * r * 0.5;
        }
        sum
    }
}

/// The controls at σ ∈ [0, 1] of an interval from its control inputs (one or two vectors).
fn controls_at<D: Scalar>(controls: Controls, inputs: &[D], nu: usize, sigma: f64, u: &mut [D]) {
    match controls {
        Controls::Constant => u.copy_from_slice(&inputs[..nu]),
        Controls::Linear => {
            for j in 0..nu {
                u[j] = inputs[j] + (inputs[nu + j] - inputs[j]) * sigma;
            }
        }
    }
}

fn control_inputs(controls: Controls, nu: usize) -> usize {
    match controls {
        Controls::Constant => nu,
        Controls::Linear => 2 * nu,
    }
}

/// The integration variable of a shooting interval. With a fixed horizon it is the time
/// since the interval's start, s ∈ [0, h], and the ODE is integrated as given. With a free
/// horizon it is σ ∈ [0, 1] with t = t_i + σh and dx/dσ = h f, so T enters through h and the
/// integrator's span stays a plain number.
struct Clock<D> {
    ti: D,
    h: D,
    free: bool,
}

impl<D: Scalar> Clock<D> {
    fn new(grid: &Grid, p: &[D], i: usize) -> Self {
        let (h, ti) = grid.node_time(p, i);
        let free = matches!(grid.horizon, Horizon::Parameter(_));
        Self { ti, h, free }
    }

    /// The span of s: 1 or h.
    fn span(&self) -> f64 {
        if self.free { 1.0 } else { self.h.re() }
    }

    /// The time at s; with a fixed horizon a plain number, so it costs no dual product.
    fn time(&self, s: D) -> D {
        if self.free {
            self.ti + self.h * s
        } else {
            D::from(self.ti.re() + s.re())
        }
    }

    /// dx/ds from dx/dt.
    fn scale(&self, d: &mut [D]) {
        if self.free {
            d.iter_mut().for_each(|v| *v *= self.h);
        }
    }
}

/// The controls of a shooting interval as a function of s: constant, or U_i + (U_{i+1} −
/// U_i)·s/span with the slope formed once per interval.
struct Ramp<D> {
    start: Vec<D>,
    slope: Option<Vec<D>>,
}

impl<D: Scalar> Ramp<D> {
    fn new(controls: Controls, inputs: &[D], nu: usize, span: f64) -> Self {
        let start = inputs[..nu].to_vec();
        let slope = (controls == Controls::Linear).then(|| {
            (0..nu)
                .map(|j| (inputs[nu + j] - inputs[j]) * (1.0 / span))
                .collect()
        });
        Self { start, slope }
    }

    fn at(&self, s: f64, u: &mut [D]) {
        match &self.slope {
            None => u.copy_from_slice(&self.start),
            Some(slope) => {
                for ((u, a), b) in u.iter_mut().zip(&self.start).zip(slope) {
                    *u = *a + *b * s;
                }
            }
        }
    }
}

/// Integrates `rhs` over [0, span] from `y`, calling `observe(k, s, y(s))` at each of the
/// output times `times` (increasing, inside [0, span]) without restarting there.
fn integrate<D: Scalar>(
    integrator: Integrator,
    rhs: impl FnMut(D, &[D], &mut [D]),
    span: f64,
    times: &[f64],
    y: &mut [D],
    mut observe: impl FnMut(usize, D, &[D]),
) -> Result<(), OdeError> {
    if times.is_empty() {
        return match integrator {
            Integrator::Dop853 { tol } => {
                Dop853::new(Options::with_tol(tol, tol)).integrate_span(rhs, 0.0, span, y)
            }
            Integrator::Rk4 { steps } => {
                Rk4::new(steps).integrate(rhs, D::from(0.0), D::from(span), y)
            }
        }
        .map(|_| ());
    }
    let ends: Vec<D> = times.iter().chain([&span]).map(|&s| D::from(s)).collect();
    let outputs = times.len();
    let observe = |k: usize, s: D, state: &[D]| {
        if k < outputs {
            observe(k, s, state);
        }
    };
    match integrator {
        Integrator::Dop853 { tol } => Dop853::new(Options::with_tol(tol, tol)).integrate_to_times(
            rhs,
            D::from(0.0),
            &ends,
            y,
            observe,
        ),
        Integrator::Rk4 { steps } => {
            Rk4::new(steps).integrate_to_times(rhs, D::from(0.0), &ends, y, observe)
        }
    }
    .map(|_| ())
}

/// Shooting interval i: inputs (X_i, its controls, p); outputs (the state at t_{i+1}, the
/// interval's running cost plus its measurement misfits), the running cost integrated with
/// the state as a quadrature (so the step control sees it).
pub(super) fn shooting_interval<P: Ocp, D: Scalar>(
    problem: &P,
    grid: &Grid,
    integrator: Integrator,
    i: usize,
    v: &[D],
    out: &mut [D],
) -> EvalResult<()> {
    let (nx, nu) = (problem.num_states(), problem.num_controls());
    let (x0, rest) = v.split_at(nx);
    let (uin, p) = rest.split_at(control_inputs(grid.controls, nu));
    let clock = Clock::new(grid, p, i);
    let ramp = Ramp::new(grid.controls, uin, nu, clock.span());
    let mut u = vec![D::from(0.0); nu];
    let rhs = |s: D, y: &[D], dy: &mut [D]| {
        ramp.at(s.re(), &mut u);
        let t = clock.time(s);
        problem.dynamics(t, &y[..nx], &u, p, &mut dy[..nx]);
        dy[nx] = problem.running_cost(t, &y[..nx], &u, p);
        clock.scale(dy);
    };
    let mut y: Vec<D> = x0.iter().copied().chain([D::from(0.0)]).collect();
    let measured = &grid.measured[i];
    let times: Vec<f64> = measured.iter().map(|&(s, _)| s * clock.span()).collect();
    let mut misfit = D::from(0.0);
    let mut outputs = vec![D::from(0.0); problem.num_outputs()];
    let observe = |k: usize, s: D, state: &[D]| {
        problem.output(clock.time(s), &state[..nx], p, &mut outputs);
        misfit += grid.misfit(measured[k].1, &outputs);
    };
    integrate(integrator, rhs, clock.span(), &times, &mut y, observe)
        .map_err(|e| EvalError::new(format!("interval {i}: {e}")))?;
    out[..nx].copy_from_slice(&y[..nx]);
    out[nx] = y[nx] * problem.running_cost_scale() + misfit;
    Ok(())
}

/// Collocation interval i: inputs (X_i, the K − 1 interior states, X_{i+1}, its controls, p);
/// outputs the K·n_x defects Σ_l D_jl X_l − h f(t_j, X_j, u_j, p), j = 1..K, and the
/// quadrature h Σ_j w_j L_j plus the interval's measurement misfits (the states at the
/// measurement times from the collocation polynomial).
pub(super) fn collocation_interval<P: Ocp, D: Scalar>(
    problem: &P,
    grid: &Grid,
    radau: &Radau,
    i: usize,
    v: &[D],
    out: &mut [D],
) -> EvalResult<()> {
    let (nx, nu) = (problem.num_states(), problem.num_controls());
    let k = radau.degree();
    let (states, rest) = v.split_at((k + 1) * nx);
    let (uin, p) = rest.split_at(control_inputs(grid.controls, nu));
    let (h, ti) = grid.node_time(p, i);
    let point = |l: usize| &states[l * nx..(l + 1) * nx];
    let mut u = vec![D::from(0.0); nu];
    let mut f = vec![D::from(0.0); nx];
    let mut cost = D::from(0.0);
    for j in 1..=k {
        let s = radau.points[j];
        controls_at(grid.controls, uin, nu, s, &mut u);
        let t = ti + h * s;
        problem.dynamics(t, point(j), &u, p, &mut f);
        let rows = &mut out[(j - 1) * nx..j * nx];
        for (r, row) in rows.iter_mut().enumerate() {
            let mut d = D::from(0.0);
            for (l, c) in radau.derivative[j - 1].iter().enumerate() {
                d += point(l)[r] * *c;
            }
            *row = d - h * f[r];
        }
        let weight = h * (radau.weights[j - 1] * problem.running_cost_scale());
        cost += problem.running_cost(t, point(j), &u, p) * weight;
    }
    let mut x = vec![D::from(0.0); nx];
    let mut y = vec![D::from(0.0); problem.num_outputs()];
    for &(s, m) in &grid.measured[i] {
        x.fill(D::from(0.0));
        for (l, b) in radau.basis(s).iter().enumerate() {
            for (xr, pr) in x.iter_mut().zip(point(l)) {
                *xr += *pr * *b;
            }
        }
        problem.output(ti + h * s, &x, p, &mut y);
        cost += grid.misfit(m, &y);
    }
    out[k * nx] = cost;
    if out.iter().any(|o| !o.re().is_finite()) {
        return Err(EvalError::new(format!(
            "collocation interval {i}: the dynamics or the running cost is not finite"
        )));
    }
    Ok(())
}

/// Path constraints at node i: inputs (X_i, the node's controls, p).
pub(super) fn path_node<P: Ocp, D: Scalar>(
    problem: &P,
    grid: &Grid,
    i: usize,
    v: &[D],
    out: &mut [D],
) {
    let (nx, nu) = (problem.num_states(), problem.num_controls());
    let (x, rest) = v.split_at(nx);
    let (u, p) = rest.split_at(nu);
    let (_, t) = grid.node_time(p, i);
    problem.path_constraints(t, x, u, p, out);
}

/// Boundary constraints: inputs (X_0, X_N, p).
pub(super) fn boundary<P: Ocp, D: Scalar>(problem: &P, v: &[D], out: &mut [D]) {
    let nx = problem.num_states();
    let (x0, rest) = v.split_at(nx);
    let (xf, p) = rest.split_at(nx);
    problem.boundary_constraints(x0, xf, p, out);
}

/// The terminal cost: inputs (X_N, p).
pub(super) fn terminal<P: Ocp, D: Scalar>(problem: &P, v: &[D]) -> D {
    let (xf, p) = v.split_at(problem.num_states());
    problem.terminal_cost(xf, p)
}

/// The states of shooting interval i (inputs as [`shooting_interval`]) at the interval times
/// `sigmas` (increasing, in [0, 1]), integrated in `f64`.
pub(super) fn shooting_samples<P: Ocp>(
    problem: &P,
    grid: &Grid,
    integrator: Integrator,
    i: usize,
    v: &[f64],
    sigmas: &[f64],
) -> EvalResult<Vec<Vec<f64>>> {
    let (nx, nu) = (problem.num_states(), problem.num_controls());
    let (x0, rest) = v.split_at(nx);
    let (uin, p) = rest.split_at(control_inputs(grid.controls, nu));
    let clock = Clock::new(grid, p, i);
    let ramp = Ramp::new(grid.controls, uin, nu, clock.span());
    let mut u = vec![0.0; nu];
    let rhs = |s: f64, y: &[f64], dy: &mut [f64]| {
        ramp.at(s, &mut u);
        problem.dynamics(clock.time(s), y, &u, p, dy);
        clock.scale(dy);
    };
    let times: Vec<f64> = sigmas.iter().map(|s| s * clock.span()).collect();
    let mut y = x0.to_vec();
    let mut out = Vec::with_capacity(sigmas.len());
    let keep = |_: usize, _: f64, state: &[f64]| out.push(state.to_vec());
    integrate(integrator, rhs, clock.span(), &times, &mut y, keep)
        .map_err(|e| EvalError::new(format!("interval {i}: {e}")))?;
    Ok(out)
}

/// The controls of interval i at σ from its control inputs.
pub(super) fn interval_controls_at(grid: &Grid, nu: usize, inputs: &[f64], sigma: f64) -> Vec<f64> {
    let mut u = vec![0.0; nu];
    controls_at(grid.controls, inputs, nu, sigma, &mut u);
    u
}
