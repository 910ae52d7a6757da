//! A solved transcription read back as trajectories: states, controls and parameters at the
//! nodes, and the costates from the multipliers of the dynamics.

use crate::ad::EvalResult;

use super::model::OcpModel;

/// Values on the grid's nodes.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    /// The node times t₀ … t_N.
    pub times: Vec<f64>,
    /// The state at each node.
    pub states: Vec<Vec<f64>>,
    /// The control in force at each node (for piecewise-constant controls the last node
    /// repeats the last interval's).
    pub controls: Vec<Vec<f64>>,
    /// The static parameters.
    pub parameters: Vec<f64>,
}

/// Costate estimates λ(t) at the times where the multipliers of the dynamics give them, with
/// the Hamiltonian H = L + λᵀf (so λ̇ = −∂H/∂x).
#[derive(Debug, Clone, PartialEq)]
pub struct Costates {
    /// The times.
    pub times: Vec<f64>,
    /// λ at each time.
    pub values: Vec<Vec<f64>>,
}

impl OcpModel {
    /// The node trajectory at the NLP point `x` (single shooting integrates the states).
    pub fn trajectory(&self, x: &[f64]) -> EvalResult<Trajectory> {
        let l = self.layout();
        let states = if l.node_states {
            (0..=l.intervals).map(|i| x[l.state(i)].to_vec()).collect()
        } else {
            self.node_states(x)?
        };
        Ok(Trajectory {
            times: self.node_times(x),
            states,
            controls: (0..=l.intervals)
                .map(|i| x[l.node_control(i)].to_vec())
                .collect(),
            parameters: x[l.parameters()].to_vec(),
        })
    }

    /// The costates from the constraint multipliers `lambda` (IPOPT's sign convention,
    /// `stride::solve::Solution::lambda`) at the point `x`.
    ///
    /// Multiple shooting: the multiplier of interval i's continuity rows is λ(t_{i+1}) (the
    /// adjoint recursion of the discrete problem is that of the costate), so the times are
    /// t₁ … t_N. Radau collocation: λ(t_ij) = −Λ_ij / w_j at every collocation point, the
    /// costate mapping of Garg et al. (Automatica 46, 2010) for defects in the interval's own
    /// time. Single shooting has no dynamics rows and so no costates here (empty): its
    /// costates are the state adjoints of the pass, [`OcpNlp::costates`](super::OcpNlp::costates).
    pub fn costates(&self, x: &[f64], lambda: &[f64]) -> Costates {
        let l = self.layout();
        let times = self.node_times(x);
        let mut out = Costates {
            times: Vec::new(),
            values: Vec::new(),
        };
        if !l.node_states {
            return out;
        }
        for i in 0..l.intervals {
            let rows = &lambda[l.dynamics(i)];
            match self.radau() {
                None => {
                    out.times.push(times[i + 1]);
                    out.values.push(rows.to_vec());
                }
                Some(radau) => {
                    let h = times[i + 1] - times[i];
                    for j in 1..=radau.degree() {
                        out.times.push(times[i] + radau.points[j] * h);
                        let w = radau.weights[j - 1];
                        out.values.push(
                            rows[(j - 1) * l.nx..j * l.nx]
                                .iter()
                                .map(|v| -v / w)
                                .collect(),
                        );
                    }
                }
            }
        }
        out
    }
}

impl OcpModel {
    /// The trajectory at `per_interval` equal steps inside every interval (both ends
    /// included, N·per_interval + 1 samples) at the NLP point `x`: shooting intervals are
    /// integrated again from their node states; collocation states come from each interval's
    /// collocation polynomial. Controls are those in force at each time (at an interval's end,
    /// the interval's own).
    pub fn sample(&self, x: &[f64], per_interval: usize) -> EvalResult<Trajectory> {
        let per = per_interval.max(1);
        let l = self.layout();
        let times = self.node_times(x);
        let sigmas: Vec<f64> = (0..=per).map(|k| k as f64 / per as f64).collect();
        let mut t = Trajectory {
            times: Vec::new(),
            states: Vec::new(),
            controls: Vec::new(),
            parameters: x[l.parameters()].to_vec(),
        };
        for i in 0..l.intervals {
            let inputs: Vec<f64> = l.interval_controls(i).iter().map(|&j| x[j]).collect();
            let states = self.interval_states(x, i, &sigmas)?;
            let first = if i == 0 { 0 } else { 1 };
            for (k, state) in states.into_iter().enumerate().skip(first) {
                t.times
                    .push(times[i] + sigmas[k] * (times[i + 1] - times[i]));
                t.states.push(state);
                t.controls.push(super::elements::interval_controls_at(
                    self.grid(),
                    l.nu,
                    &inputs,
                    sigmas[k],
                ));
            }
        }
        Ok(t)
    }
}
