//! Initial guesses: states and controls interpolated between given samples, placed on the
//! transcription's grid.

use super::error::OcpError;
use super::layout::Layout;
use super::problem::{Horizon, Ocp};
use super::radau::Radau;
use super::transcription::Controls;

/// An initial guess. Samples are `(t, values)` at increasing times, interpolated linearly and
/// held constant beyond the first and last; every value is then moved into its bounds.
///
/// Without state samples the states run on a straight line from the initial to the final state
/// (each the point of its bounds nearest 0); without control samples the controls are the
/// point of their bounds nearest 0; without parameters likewise.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Guess {
    /// State samples (n_x values each).
    pub states: Vec<(f64, Vec<f64>)>,
    /// Control samples (n_u values each).
    pub controls: Vec<(f64, Vec<f64>)>,
    /// The parameters (n_p values), the horizon parameter included.
    pub parameters: Option<Vec<f64>>,
}

/// The point of [lower, upper] nearest `v`.
fn clamp(v: f64, lower: f64, upper: f64) -> f64 {
    v.max(lower).min(upper)
}

/// Linear interpolation of `samples` at `t`, constant outside.
fn interpolate(samples: &[(f64, Vec<f64>)], t: f64) -> Vec<f64> {
    let after = samples.partition_point(|(ts, _)| *ts <= t);
    match after {
        0 => samples[0].1.clone(),
        k if k == samples.len() => samples[k - 1].1.clone(),
        k => {
            let ((ta, a), (tb, b)) = (&samples[k - 1], &samples[k]);
            let w = (t - ta) / (tb - ta);
            a.iter().zip(b).map(|(a, b)| a + (b - a) * w).collect()
        }
    }
}

fn check_samples(what: &str, samples: &[(f64, Vec<f64>)], len: usize) -> Result<(), OcpError> {
    for (k, (t, v)) in samples.iter().enumerate() {
        if v.len() != len {
            return Err(OcpError::Guess(format!(
                "{what} sample {k} has {} values, expected {len}",
                v.len()
            )));
        }
        if !t.is_finite() || (k > 0 && *t <= samples[k - 1].0) {
            return Err(OcpError::Guess(format!(
                "{what} sample {k}: time {t} is not after the previous sample"
            )));
        }
    }
    Ok(())
}

impl Guess {
    /// The NLP start point of `problem` transcribed with layout `l` (and `radau`'s interior
    /// points for collocation) from this guess; see [`OcpModel::with_guess`](super::OcpModel::with_guess).
    pub(super) fn pack<P: Ocp>(
        &self,
        problem: &P,
        l: &Layout,
        radau: Option<&Radau>,
    ) -> Result<Vec<f64>, OcpError> {
        check_samples("state", &self.states, l.nx)?;
        check_samples("control", &self.controls, l.nu)?;
        let pb = problem.parameter_bounds();
        let parameters = match &self.parameters {
            Some(p) if p.len() != l.np => {
                return Err(OcpError::Guess(format!(
                    "{} parameters given, the problem has {}",
                    p.len(),
                    l.np
                )));
            }
            Some(p) => p.clone(),
            None => (0..l.np)
                .map(|j| clamp(0.0, pb.lower[j], pb.upper[j]))
                .collect(),
        };
        let t0 = problem.initial_time();
        let duration = match problem.horizon() {
            Horizon::Fixed(t) => t,
            Horizon::Parameter(k) => parameters[k],
        };
        let h = duration / l.intervals as f64;
        let line = self.states.is_empty().then(|| {
            let (a, b) = (problem.initial_state_bounds(), problem.final_state_bounds());
            let end = |b: &crate::nlp::Bounds| -> Vec<f64> {
                (0..l.nx)
                    .map(|j| clamp(0.0, b.lower[j], b.upper[j]))
                    .collect()
            };
            vec![
                (t0, end(&a)),
                (t0 + duration.max(f64::MIN_POSITIVE), end(&b)),
            ]
        });
        let state_samples = line.as_deref().unwrap_or(&self.states);
        let mut x = vec![0.0; l.num_variables()];
        let mut put = |range: std::ops::Range<usize>, v: Vec<f64>| {
            x[range].copy_from_slice(&v);
        };
        let sigmas: Vec<f64> = radau.map_or(Vec::new(), |r| r.points[1..r.degree()].to_vec());
        let nodes = if l.node_states { l.intervals } else { 0 };
        for i in 0..=nodes {
            let t = t0 + h * i as f64;
            put(l.state(i), interpolate(state_samples, t));
            if i < l.intervals {
                for (j, s) in sigmas.iter().enumerate() {
                    put(
                        l.interior_state(i, j + 1),
                        interpolate(state_samples, t + s * h),
                    );
                }
            }
        }
        for k in 0..l.num_control_nodes() {
            let t = match l.controls {
                Controls::Constant => t0 + h * (k as f64 + 0.5),
                Controls::Linear => t0 + h * k as f64,
            };
            let u = if self.controls.is_empty() {
                vec![0.0; l.nu]
            } else {
                interpolate(&self.controls, t)
            };
            put(l.control(k), u);
        }
        put(l.parameters(), parameters);
        let b = super::bounds::variables(problem, l);
        for (v, (lo, hi)) in x.iter_mut().zip(b.lower.iter().zip(&b.upper)) {
            *v = clamp(*v, *lo, *hi);
        }
        Ok(x)
    }
}
