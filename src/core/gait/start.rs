//! Inverted-pendulum-like initial guesses for multi-start.

use super::problem::GaitProblem;
use super::trajectory::NodeTrajectory;

/// Mid-stance dips of the guesses, in leg lengths: guess k uses `DIPS[k % 4]` (and the force
/// level `FORCES[k / 4 % 3]`), so the first four guesses differ in how much the leg shortens.
const DIPS: [f64; 4] = [0.0, 0.03, 0.06, 0.1];
const FORCES: [f64; 3] = [1.0, 0.9, 1.1];

/// Guess `k`: the body moves at constant horizontal speed V from X = −D/2 to D/2 on an arc of
/// a leg slightly shorter than L_max, lowered at mid-stance by a parabolic dip; constant
/// force.
pub fn guess(p: &GaitProblem, k: usize) -> NodeTrajectory<f64> {
    let (n, half) = (p.nodes, 0.5 * p.step);
    let (dip, force) = (DIPS[k % 4], FORCES[(k / 4) % 3]);
    let radius = 0.995 * p.lmax;
    let mut t = NodeTrajectory {
        x: Vec::new(),
        y: Vec::new(),
        vx: Vec::new(),
        vy: Vec::new(),
        force: vec![force; n + 1],
    };
    for i in 0..=n {
        let x = -half + p.step * i as f64 / n as f64;
        let s = x / half;
        let arc = (radius * radius - x * x).max(0.0).sqrt();
        let height = arc - dip * (1.0 - s * s);
        // A step of nearly two leg lengths puts the arc's ends at the ground (arc = 0): there
        // the guess is flat, and the floor below lifts it.
        let slope = if arc > 0.0 {
            -x / arc + dip * 2.0 * s / half
        } else {
            0.0
        };
        let height = height.max(p.lmin * 1.01);
        t.x.push(x);
        t.y.push(height);
        t.vx.push(p.speed);
        t.vy.push(slope * p.speed);
    }
    t
}
