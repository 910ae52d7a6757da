//! The node trajectory: the biped's state and leg force at the N + 1 grid nodes, what every
//! transcription, start guess and plot exchanges.

use super::problem::GaitError;
use crate::ad::EvalResult;
use crate::ocp::OcpModel;

/// The step at the grid nodes.
#[derive(Debug, Clone, PartialEq)]
pub struct NodeTrajectory<D> {
    /// Body X at the N + 1 nodes (foot at the origin).
    pub x: Vec<D>,
    /// Body height Y at the nodes.
    pub y: Vec<D>,
    /// Ẋ at the nodes.
    pub vx: Vec<D>,
    /// Ẏ at the nodes.
    pub vy: Vec<D>,
    /// Leg force F at the nodes, in body weights.
    pub force: Vec<D>,
}

impl NodeTrajectory<f64> {
    /// The state (X, Y, Ẋ, Ẏ) at node i.
    pub fn state(&self, i: usize) -> [f64; 4] {
        [self.x[i], self.y[i], self.vx[i], self.vy[i]]
    }

    /// The variable vector of `model` (multiple shooting: every node; single shooting: the
    /// first node's state) with these states and forces.
    pub fn pack(&self, model: &OcpModel) -> Result<Vec<f64>, GaitError> {
        let l = model.layout();
        let nodes = l.intervals + 1;
        let lengths = [&self.x, &self.y, &self.vx, &self.vy, &self.force].map(Vec::len);
        if lengths.iter().any(|&len| len != nodes) {
            return Err(GaitError::Invalid(format!(
                "trajectory field lengths {lengths:?} do not fit N = {} ({nodes} nodes each)",
                l.intervals
            )));
        }
        let mut x = vec![0.0; l.num_variables()];
        let states = if l.node_states { nodes } else { 1 };
        for i in 0..states {
            x[l.state(i)].copy_from_slice(&self.state(i));
        }
        for k in 0..l.num_control_nodes() {
            x[l.control(k)][0] = self.force[k];
        }
        Ok(x)
    }

    /// The node trajectory of `model` at its variable vector `x` (single shooting integrates
    /// the states).
    pub fn from_model(model: &OcpModel, x: &[f64]) -> EvalResult<Self> {
        let t = model.trajectory(x)?;
        let column = |r: usize| t.states.iter().map(|s| s[r]).collect();
        Ok(Self {
            x: column(0),
            y: column(1),
            vx: column(2),
            vy: column(3),
            force: t.controls.iter().map(|u| u[0]).collect(),
        })
    }
}
