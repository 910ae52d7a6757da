//! Parameter estimation: the four Lotka–Volterra rates from noisy counts of prey and predators,
//! by multiple shooting with exact derivatives through DOP853, then the Gauss–Newton standard
//! errors of the estimates.
//!
//! Run with `cargo run --release --example parameter_fit`.

use stride::ad::Scalar;
use stride::algorithms::solve;
use stride::nlp::Bounds;
use stride::ocp::{Guess, Horizon, Measurement, Ocp, OcpModel, OcpNlp, Transcription, fit};
use stride::ode::{Dop853, Options};
use stride::solve::Settings;

/// ẋ = αx − βxy, ẏ = δxy − γy from (10, 5); both populations counted at the data's times.
struct PredatorPrey {
    data: Vec<Measurement>,
}

impl Ocp for PredatorPrey {
    fn num_states(&self) -> usize {
        2
    }
    fn num_parameters(&self) -> usize {
        4
    } // α, β, δ, γ
    fn horizon(&self) -> Horizon {
        Horizon::Fixed(10.0)
    }
    fn dynamics<D: Scalar>(&self, _t: D, x: &[D], _u: &[D], p: &[D], dx: &mut [D]) {
        dx[0] = p[0] * x[0] - p[1] * x[0] * x[1];
        dx[1] = p[2] * x[0] * x[1] - p[3] * x[1];
    }
    fn initial_state_bounds(&self) -> Bounds {
        Bounds {
            lower: vec![10.0, 5.0],
            upper: vec![10.0, 5.0],
        }
    }
    fn state_bounds(&self) -> Bounds {
        Bounds::uniform(2, 0.0, f64::INFINITY)
    }
    fn parameter_bounds(&self) -> Bounds {
        Bounds::uniform(4, 0.0, 10.0)
    }
    fn measurements(&self) -> Vec<Measurement> {
        self.data.clone()
    }
    fn parameter_names(&self) -> Vec<String> {
        ["alpha", "beta", "delta", "gamma"]
            .map(String::from)
            .to_vec()
    }
}

/// Counts at t = 0.5, 1, …, 10 simulated with α = 1, β = 0.1, δ = 0.075, γ = 1.5 and
/// Gaussian noise of standard deviation `sigma` (seeded xorshift and Box–Muller).
fn synthetic_data(sigma: f64) -> Vec<Measurement> {
    let truth = PredatorPrey { data: Vec::new() };
    let times: Vec<f64> = (1..=20).map(|k| 0.5 * k as f64).collect();
    let mut state = 0x5EED_2026_u64;
    let mut uniform = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut data = Vec::new();
    let mut x = [10.0, 5.0];
    let rhs = |t, x: &[f64], dx: &mut [f64]| truth.dynamics(t, x, &[], &[1.0, 0.1, 0.075, 1.5], dx);
    let ode = Dop853::new(Options::with_tol(1e-12, 1e-12)).integrate_to_times(
        rhs,
        0.0,
        &times,
        &mut x,
        |_, t, x| {
            let mut noisy = |v: f64| {
                v + sigma
                    * (-2.0 * uniform().max(1e-300).ln()).sqrt()
                    * (std::f64::consts::TAU * uniform()).cos()
            };
            let values = vec![noisy(x[0]), noisy(x[1])];
            data.push(Measurement {
                time: t,
                values,
                std_dev: vec![sigma; 2],
            });
        },
    );
    ode.expect("the true model integrates");
    data
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let data = synthetic_data(0.25);
    // start the states on the data and the rates at a rough guess
    let guess = Guess {
        states: data.iter().map(|m| (m.time, m.values.clone())).collect(),
        parameters: Some(vec![0.8, 0.12, 0.06, 1.2]),
        ..Guess::default()
    };
    let model = OcpModel::new(PredatorPrey { data }, Transcription::multiple_shooting(20))?
        .with_guess(&guess)?;
    let nlp = OcpNlp::new(model)?;
    let (solution, report) = solve(
        &nlp,
        &Settings {
            print_level: 0,
            ..Settings::default()
        },
    )?;
    let stats = fit(nlp.model(), &solution.x, 1e-10)?;
    println!(
        "{:?} after {} iterations; misfit ½‖r‖² = {:.3} for {} residuals",
        report.status,
        report.iterations,
        stats.misfit,
        stats.residuals.len()
    );
    for (j, name) in stats.names.iter().enumerate() {
        let (value, se) = (stats.estimates[j], stats.standard_errors[j]);
        println!("{name:>6} = {value:.4} ± {se:.4}");
    }
    Ok(())
}
