//! `stride.bench`: `stride bench`'s runner (every problem of a suite with every variant,
//! each claimed success re-checked), the run records handed back for `pandas.DataFrame`.

use crate::{errors, interrupt};
use pyo3::prelude::*;
use stride::bench::{BenchOptions, Suite, Variant, run_benchmark};

/// Runs `suite` (`hs`, `scalable`, `cops`, `cops-large`, `gait`, `nl:DIR`) with `variants`
/// (presets or `name:key=value,...`), optionally only the problems `only`; returns the
/// records as a JSON list.
#[pyfunction]
#[pyo3(signature = (suite, variants, only, repeat, time_limit, threads))]
pub fn bench(
    py: Python<'_>,
    suite: String,
    variants: Vec<String>,
    only: Option<Vec<String>>,
    repeat: usize,
    time_limit: f64,
    threads: Option<usize>,
) -> PyResult<String> {
    let bad = |arg: &str, e: String| errors::option(format!("invalid value for {arg}: {e}"));
    if repeat == 0 {
        return Err(bad("repeat", "must be at least 1".into()));
    }
    if time_limit.is_nan() || time_limit <= 0.0 {
        return Err(bad(
            "time_limit",
            format!("{time_limit:e} is not a positive number of seconds"),
        ));
    }
    if variants.is_empty() {
        return Err(bad("variants", "give at least one variant".into()));
    }
    let mut parsed: Vec<Variant> = Vec::new();
    for spec in &variants {
        let v = Variant::parse(spec).map_err(|e| bad("variants", e))?;
        if parsed.iter().any(|w| w.name == v.name) {
            return Err(bad(
                "variants",
                format!("the name '{}' is used twice", v.name),
            ));
        }
        parsed.push(v);
    }
    let mut problems = Suite::named(&suite).map_err(|e| bad("suite", e))?;
    if let Some(only) = &only {
        for name in only {
            if !problems.problems.iter().any(|p| p.name() == *name) {
                return Err(bad(
                    "only",
                    format!("suite '{suite}' has no problem '{name}'"),
                ));
            }
        }
        problems.problems.retain(|p| only.contains(&p.name()));
    }
    let options = BenchOptions {
        repeat,
        time_limit,
        threads: match threads {
            Some(0) => return Err(bad("threads", "must be at least 1".into())),
            Some(t) => t,
            None => 0,
        },
    };
    // SAFETY: the runner touches no Python object.
    let records = unsafe {
        interrupt::detached(py, || run_benchmark(&problems, &parsed, &options, &|_| {}))
    }?
    .map_err(errors::solve)?;
    serde_json::to_string(&records).map_err(|e| errors::solve(e.to_string()))
}
