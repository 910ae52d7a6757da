//! `stride design`: the leg's link ratio that minimises the optimal cost of transport.

use super::solve::{StepArgs, setup};
use super::{CliError, say};
use crate::gait::design::{Boundary, Design, DesignOptions, design_ratio, ratio_interval};
use std::process::ExitCode;

/// Arguments of `stride design`: the step of `stride solve`, whose `--ratio` is where the
/// search starts.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    step: StepArgs,
    /// Lower end of the ratios searched (default: 2 % inside the smallest ratio whose leg
    /// folds to L_min, (1 − L_min)/(1 + L_min)).
    #[arg(long)]
    ratio_min: Option<f64>,
    /// Upper end of the ratios searched (default: 2 % inside (1 + L_min)/(1 − L_min)).
    #[arg(long)]
    ratio_max: Option<f64>,
    /// Stop when the Newton step, or the bracket of r*, is below this times r.
    #[arg(long, default_value_t = 1e-6)]
    tolerance: f64,
}

/// Runs `stride design`: exit 0 with r*, 1 if the search failed to converge.
pub fn run(args: &Args) -> Result<ExitCode, CliError> {
    let (problem, options) = setup(&args.step)?;
    let (lo, hi) = ratio_interval(&problem);
    let interval = (args.ratio_min.unwrap_or(lo), args.ratio_max.unwrap_or(hi));
    let design = DesignOptions {
        interval: Some(interval),
        start: args.step.ratio,
        tolerance: args.tolerance,
        ..DesignOptions::default()
    };
    if !(interval.0 > 0.0 && interval.0 < interval.1) {
        return Err(CliError::Invalid {
            arg: "--ratio-min",
            message: format!(
                "need 0 < --ratio-min < --ratio-max, got [{}, {}]",
                interval.0, interval.1
            ),
        });
    }
    let options = crate::gait::GaitOptions {
        settings: crate::solve::Settings {
            print_level: 0,
            ..options.settings
        },
        ..options
    };
    let found = match design_ratio(&problem, &options, &design) {
        Ok(found) => found,
        Err(_) if crate::solve::interrupt::stop_requested() => {
            return Ok(super::interrupt::report("no ratio was reported"));
        }
        Err(e) => {
            eprintln!("stride design: {e}");
            return Ok(ExitCode::from(1));
        }
    };
    if args.step.json {
        let failed = |e: serde_json::Error| CliError::Failed(e.to_string());
        let mut value = serde_json::to_value(&found).map_err(failed)?;
        if let Some(object) = value.as_object_mut() {
            let r = &found.result;
            for (key, v) in [
                ("leg", serde_json::Value::from(r.leg.clone())),
                ("cost_kind", r.cost_kind.clone().into()),
                ("speed", r.speed.into()),
                ("step", r.step.into()),
                ("nodes", r.nodes.into()),
            ] {
                object.insert(key.into(), v);
            }
        }
        say!("{value}")?;
    } else {
        print_summary(&found)?;
    }
    Ok(ExitCode::SUCCESS)
}

fn print_summary(d: &Design) -> Result<(), CliError> {
    say!(
        "{:>4} {:>14} {:>20} {:>14} {:>11}",
        "eval",
        "r",
        "J*",
        "dJ*/dr",
        "d2J*/dr2"
    )?;
    for (k, s) in d.history.iter().enumerate() {
        say!(
            "{:4} {:14.10} {:20.14e} {:14.6e} {:>11}",
            k + 1,
            s.ratio,
            s.cost,
            s.dcost_dratio,
            s.d2cost_dratio2
                .map_or("(weak)".into(), |h| format!("{h:.3e}"))
        )?;
    }
    let place = match (d.boundary, &d.limit) {
        (None, Some(limit)) => format!("against a ratio whose optimum has no derivative, {limit}"),
        (None, None) => "an interior minimum".to_string(),
        (Some(Boundary::Lower), _) => "on the interval's lower end, dJ*/dr > 0 there".into(),
        (Some(Boundary::Upper), _) => "on the interval's upper end, dJ*/dr < 0 there".into(),
    };
    say!()?;
    say!(
        "design: {} leg, {}: r* = {:.8} ({place}; interval [{:.4}, {:.4}]), J* = {:.10e}, \
         dJ*/dr = {:.3e}; {} solves in {:.2} s",
        d.result.leg,
        d.result.cost_kind,
        d.ratio,
        d.interval.0,
        d.interval.1,
        d.cost,
        d.dcost_dratio,
        d.solves,
        d.seconds
    )?;
    Ok(())
}
