//! Checks of a problem's declared dimensions, bounds, horizon and measurements before it is
//! transcribed, and the assignment of measurements to intervals.

use crate::nlp::Bounds;

use super::elements::Grid;
use super::error::OcpError;
use super::problem::{Horizon, Ocp};
use super::transcription::Controls;

fn invalid<P: Ocp>(problem: &P, message: String) -> OcpError {
    OcpError::Problem {
        problem: problem.name(),
        message,
    }
}

fn bounds_fit<P: Ocp>(problem: &P, what: &str, b: &Bounds, len: usize) -> Result<(), OcpError> {
    if b.lower.len() != len || b.upper.len() != len {
        return Err(invalid(
            problem,
            format!(
                "{what} have {} lower and {} upper entries, expected {len}",
                b.lower.len(),
                b.upper.len()
            ),
        ));
    }
    for (j, (lo, hi)) in b.lower.iter().zip(&b.upper).enumerate() {
        if lo.is_nan() || hi.is_nan() || lo > hi {
            return Err(invalid(
                problem,
                format!("{what}[{j}]: [{lo}, {hi}] is empty"),
            ));
        }
    }
    Ok(())
}

/// Dimensions and bounds agree, the horizon is positive or a bounded-positive parameter.
pub(super) fn problem<P: Ocp>(problem: &P) -> Result<(), OcpError> {
    let (nx, nu, np) = (
        problem.num_states(),
        problem.num_controls(),
        problem.num_parameters(),
    );
    if nx == 0 {
        return Err(invalid(problem, "the problem has no states".into()));
    }
    bounds_fit(problem, "state bounds", &problem.state_bounds(), nx)?;
    bounds_fit(
        problem,
        "initial state bounds",
        &problem.initial_state_bounds(),
        nx,
    )?;
    bounds_fit(
        problem,
        "final state bounds",
        &problem.final_state_bounds(),
        nx,
    )?;
    bounds_fit(problem, "control bounds", &problem.control_bounds(), nu)?;
    bounds_fit(problem, "parameter bounds", &problem.parameter_bounds(), np)?;
    let nc = problem.num_path_constraints();
    bounds_fit(
        problem,
        "path constraint bounds",
        &problem.path_bounds(),
        nc,
    )?;
    let nb = problem.num_boundary_constraints();
    bounds_fit(
        problem,
        "boundary constraint bounds",
        &problem.boundary_bounds(),
        nb,
    )?;
    for (what, names, len) in [
        ("state names", problem.state_names(), nx),
        ("control names", problem.control_names(), nu),
        ("parameter names", problem.parameter_names(), np),
    ] {
        if names.len() != len {
            return Err(invalid(
                problem,
                format!("{} {what} for {len} entries", names.len()),
            ));
        }
    }
    match problem.horizon() {
        Horizon::Fixed(t) if !(t > 0.0 && t.is_finite()) => Err(invalid(
            problem,
            format!("the horizon T = {t} must be positive and finite"),
        )),
        Horizon::Parameter(k) if k >= np => Err(invalid(
            problem,
            format!("the horizon is parameter {k}, but the problem has {np} parameters"),
        )),
        Horizon::Parameter(k)
            if problem.parameter_bounds().lower[k].partial_cmp(&0.0)
                != Some(std::cmp::Ordering::Greater) =>
        {
            Err(invalid(
                problem,
                format!(
                    "the horizon parameter {k} needs a lower bound > 0 (has {})",
                    problem.parameter_bounds().lower[k]
                ),
            ))
        }
        _ => Ok(()),
    }
}

/// The grid of `intervals` equal intervals with each measurement assigned to the interval
/// (t_i, t_{i+1}] that holds it (t₀ to the first).
pub(super) fn grid<P: Ocp>(
    problem: &P,
    intervals: usize,
    controls: Controls,
) -> Result<Grid, OcpError> {
    let t0 = problem.initial_time();
    let horizon = problem.horizon();
    let measurements = problem.measurements();
    let mut measured = vec![Vec::new(); intervals];
    if !measurements.is_empty() {
        let Horizon::Fixed(duration) = horizon else {
            return Err(invalid(
                problem,
                "measurements need a fixed horizon (their times are absolute)".into(),
            ));
        };
        let ny = problem.num_outputs();
        for (k, m) in measurements.iter().enumerate() {
            let s = (m.time - t0) / duration * intervals as f64;
            if !(0.0..=intervals as f64).contains(&s) {
                return Err(invalid(
                    problem,
                    format!(
                        "measurement {k} at t = {} is outside [{t0}, {}]",
                        m.time,
                        t0 + duration
                    ),
                ));
            }
            if m.values.len() != ny || m.std_dev.len() != ny {
                return Err(invalid(
                    problem,
                    format!(
                        "measurement {k} has {} values and {} standard deviations, expected {ny}",
                        m.values.len(),
                        m.std_dev.len()
                    ),
                ));
            }
            if let Some(j) = m.std_dev.iter().position(|s| !(*s > 0.0 && s.is_finite())) {
                return Err(invalid(
                    problem,
                    format!("measurement {k}: standard deviation {j} must be positive"),
                ));
            }
            let i = (s.ceil() as usize).saturating_sub(1).min(intervals - 1);
            measured[i].push((s - i as f64, k));
        }
        for list in &mut measured {
            list.sort_by(|a, b| a.0.total_cmp(&b.0));
        }
    }
    Ok(Grid {
        t0,
        horizon,
        intervals,
        controls,
        measured,
        measurements,
    })
}
