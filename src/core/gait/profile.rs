//! Time series of a solved gait: the quantities the paper plots over one step (Figs 3, 4, 6
//! and 8), sampled inside every interval by integrating eq (2) again from the node states.

use super::leg::VirtualLeg;
use super::problem::{GaitError, GaitProblem, Transcription};
use super::trajectory::NodeTrajectory;
use serde::Serialize;

/// One step sampled in time (all quantities non-dimensional, as in the paper).
#[derive(Debug, Clone, Default, Serialize)]
pub struct GaitProfile {
    /// Time τ from the start of stance.
    pub time: Vec<f64>,
    /// Body X (foot at the origin).
    pub x: Vec<f64>,
    /// Body height Y.
    pub y: Vec<f64>,
    /// Leg force F.
    pub force: Vec<f64>,
    /// Virtual leg length ℓ.
    pub length: Vec<f64>,
    /// Mechanical power of the virtual leg, F ℓ̇ (Fig 3 d).
    pub leg_power: Vec<f64>,
    /// Joint torques Γ₁, Γ₂ (eq 22).
    pub torques: [Vec<f64>; 2],
    /// Joint powers Γᵢ Θ̇ᵢ.
    pub joint_power: [Vec<f64>; 2],
}

impl GaitProfile {
    /// Samples `trajectory` of `problem` at `samples` points per interval (both ends of the
    /// step included), each interval integrated from its node state as multiple shooting does.
    pub fn sample(
        problem: &GaitProblem,
        trajectory: &NodeTrajectory<f64>,
        samples: usize,
    ) -> Result<Self, GaitError> {
        let model = problem.model(Transcription::Multiple)?;
        let x = trajectory.pack(&model)?;
        let sampled = model
            .sample(&x, samples)
            .map_err(|source| GaitError::Evaluation {
                what: "the step's profile",
                source,
            })?;
        let mut p = Self::default();
        for ((time, state), force) in sampled
            .times
            .iter()
            .zip(&sampled.states)
            .zip(&sampled.controls)
        {
            p.push(
                problem,
                *time,
                [state[0], state[1], state[2], state[3]],
                force[0],
            );
        }
        Ok(p)
    }

    fn push(&mut self, problem: &GaitProblem, time: f64, state: [f64; 4], force: f64) {
        let leg = VirtualLeg::from_body_state(state);
        let joints = problem.biped.leg.torques_and_speeds(state, force);
        self.time.push(time);
        self.x.push(state[0]);
        self.y.push(state[1]);
        self.force.push(force);
        self.length.push(leg.length);
        self.leg_power.push(force * leg.length_rate);
        for k in 0..2 {
            self.torques[k].push(joints.torques[k]);
            self.joint_power[k].push(joints.torques[k] * joints.speeds[k]);
        }
    }

    /// Peak |Γₖ| of each motor.
    pub fn peak_torques(&self) -> [f64; 2] {
        self.torques
            .each_ref()
            .map(|t| t.iter().fold(0.0f64, |m, g| m.max(g.abs())))
    }
}
