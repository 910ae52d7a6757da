//! The node trajectory: the biped's state and leg force at the N + 1 grid nodes, the decision
//! variables of multiple shooting and what every transcription and start guess exchanges.

use crate::Variables;

/// The decision variables of the multiple-shooting NLP.
#[derive(Variables, Debug, Clone)]
pub struct NodeTrajectory<D> {
    /// Body X at the N + 1 nodes (foot at the origin).
    #[var(lower = -1.0, upper = 1.0)]
    pub x: Vec<D>,
    /// Body height Y at the nodes.
    #[var(lower = 0.1, upper = 1.0, start = 0.95)]
    pub y: Vec<D>,
    /// Ẋ at the nodes.
    #[var(lower = -10.0, upper = 10.0)]
    pub vx: Vec<D>,
    /// Ẏ at the nodes.
    #[var(lower = -10.0, upper = 10.0)]
    pub vy: Vec<D>,
    /// Leg force F at the nodes, in body weights (upper bound set by `fmax`).
    #[var(lower = 0.0, upper = 3.0, start = 1.0)]
    pub force: Vec<D>,
}
