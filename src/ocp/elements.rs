//! The element functions of a transcribed problem: one shooting interval (integrated with its
//! running cost and measurements), one collocation interval, and the node, boundary and
//! terminal pieces. Each is generic over the scalar and reads only its own variables.

use crate::ad::{EvalError, EvalResult, Scalar};
use crate::ode::{Dop853, Integrator as _, Options, Rk4};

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
fn controls_at<D: Scalar>(controls: Controls, inputs: &[D], nu: usize, sigma: D, u: &mut [D]) {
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

/// Shooting interval i: inputs (X_i, its controls, p); outputs (the state at t_{i+1}, the
/// interval's running cost plus its measurement misfits). The ODE is integrated in the
/// interval's own time σ ∈ [0, 1] (t = t_i + σh, dx/dσ = h f), so a free horizon enters
/// through h and the integrator's span stays a plain number.
pub(super) fn shooting_interval<P: Ocp, D: Scalar>(
    problem: &P,
    grid: &Grid,
    integrator: Integrator,
    i: usize,
    v: &[D],
    out: &mut [D],
) -> EvalResult<()> {
    let (nx, nu) = (problem.num_states(), problem.num_controls());
    let nuc = control_inputs(grid.controls, nu);
    let (x0, rest) = v.split_at(nx);
    let (uin, p) = rest.split_at(nuc);
    let (h, ti) = grid.node_time(p, i);
    let mut u = vec![D::from(0.0); nu];
    let rhs = |s: D, y: &[D], dy: &mut [D]| {
        controls_at(grid.controls, uin, nu, s, &mut u);
        let t = ti + h * s;
        problem.dynamics(t, &y[..nx], &u, p, &mut dy[..nx]);
        for d in &mut dy[..nx] {
            *d *= h;
        }
        dy[nx] = problem.running_cost(t, &y[..nx], &u, p) * h;
    };
    let mut y: Vec<D> = x0.iter().copied().chain([D::from(0.0)]).collect();
    let mut misfit = D::from(0.0);
    let measured = &grid.measured[i];
    let result = if measured.is_empty() {
        match integrator {
            Integrator::Dop853 { tol } => Dop853::new(Options::with_tol(tol, tol))
                .integrate_span(rhs, 0.0, 1.0, &mut y)
                .map(|_| ()),
            Integrator::Rk4 { steps } => Rk4::new(steps)
                .integrate(rhs, D::from(0.0), D::from(1.0), &mut y)
                .map(|_| ()),
        }
    } else {
        let mut times: Vec<D> = measured.iter().map(|&(s, _)| D::from(s)).collect();
        times.push(D::from(1.0));
        let mut ybuf = vec![D::from(0.0); problem.num_outputs()];
        let observe = |j: usize, s: D, state: &[D]| {
            if let Some(&(_, k)) = measured.get(j) {
                problem.output(ti + h * s, &state[..nx], p, &mut ybuf);
                misfit += grid.misfit(k, &ybuf);
            }
        };
        match integrator {
            Integrator::Dop853 { tol } => Dop853::new(Options::with_tol(tol, tol))
                .integrate_to_times(rhs, D::from(0.0), &times, &mut y, observe)
                .map(|_| ()),
            Integrator::Rk4 { steps } => Rk4::new(steps)
                .integrate_to_times(rhs, D::from(0.0), &times, &mut y, observe)
                .map(|_| ()),
        }
    };
    result.map_err(|e| EvalError::new(format!("interval {i}: {e}")))?;
    out[..nx].copy_from_slice(&y[..nx]);
    out[nx] = y[nx] + misfit;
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
        let s = D::from(radau.points[j]);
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
        cost += problem.running_cost(t, point(j), &u, p) * (h * radau.weights[j - 1]);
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
    let (h, ti) = grid.node_time(p, i);
    let mut u = vec![0.0; nu];
    let rhs = |s: f64, y: &[f64], dy: &mut [f64]| {
        controls_at(grid.controls, uin, nu, s, &mut u);
        problem.dynamics(ti + h * s, y, &u, p, dy);
        dy.iter_mut().for_each(|d| *d *= h);
    };
    let mut y = x0.to_vec();
    let mut out = Vec::with_capacity(sigmas.len());
    let keep = |_: usize, _: f64, state: &[f64]| out.push(state.to_vec());
    match integrator {
        Integrator::Dop853 { tol } => Dop853::new(Options::with_tol(tol, tol))
            .integrate_to_times(rhs, 0.0, sigmas, &mut y, keep)
            .map(|_| ()),
        Integrator::Rk4 { steps } => Rk4::new(steps)
            .integrate_to_times(rhs, 0.0, sigmas, &mut y, keep)
            .map(|_| ()),
    }
    .map_err(|e| EvalError::new(format!("interval {i}: {e}")))?;
    Ok(out)
}

/// The controls of interval i at σ from its control inputs.
pub(super) fn interval_controls_at(grid: &Grid, nu: usize, inputs: &[f64], sigma: f64) -> Vec<f64> {
    let mut u = vec![0.0; nu];
    controls_at(grid.controls, inputs, nu, sigma, &mut u);
    u
}
