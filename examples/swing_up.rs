//! A pendulum swing-up by optimal control: θ̈ = −sin θ + u with |u| ≤ 0.45, from hanging at rest
//! to upright at rest in 12 s, minimising ∫u². The torque limit is below what a direct swing
//! needs, so the optimum pumps energy in over several swings.
//!
//! Run with `cargo run --release --example swing_up -- [TRANSCRIPTION]`, e.g.
//! `collocation:N=80,degree=3`, `single-shooting:N=60` or `multiple-shooting:N=60,rk4=8`
//! (default `multiple-shooting:N=60`).

use stride::ad::Scalar;
use stride::algorithms::solve;
use stride::nlp::Bounds;
use stride::ocp::{Horizon, Ocp, OcpModel, OcpNlp, Transcription};
use stride::solve::Settings;

struct SwingUp;

impl Ocp for SwingUp {
    fn num_states(&self) -> usize {
        2
    } // θ, ω
    fn num_controls(&self) -> usize {
        1
    } // torque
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
        let upright = vec![std::f64::consts::PI, 0.0];
        Bounds {
            lower: upright.clone(),
            upper: upright,
        }
    }
    fn control_bounds(&self) -> Bounds {
        Bounds::uniform(1, -0.45, 0.45)
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let arg = std::env::args().nth(1);
    let transcription: Transcription =
        arg.as_deref().unwrap_or("multiple-shooting:N=60").parse()?;
    let nlp = OcpNlp::new(OcpModel::new(SwingUp, transcription)?)?;
    let settings = Settings {
        print_level: 0,
        ..Settings::default()
    };
    let (solution, report) = solve(&nlp, &settings)?;
    println!(
        "{transcription}: {:?} after {} iterations, ∫u² = {:.6}",
        report.status, report.iterations, solution.objective
    );
    let trajectory = nlp.model().trajectory(&solution.x)?;
    println!("{:>6} {:>9} {:>9} {:>7}", "t", "θ", "ω", "u");
    for i in (0..trajectory.times.len()).step_by(5) {
        let (x, u) = (&trajectory.states[i], &trajectory.controls[i]);
        println!(
            "{:6.2} {:9.4} {:9.4} {:7.3}",
            trajectory.times[i], x[0], x[1], u[0]
        );
    }
    Ok(())
}
