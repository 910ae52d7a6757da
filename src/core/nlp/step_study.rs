//! What a flagged derivative entry's finite differences do as the step shrinks, so the checker
//! can say why an entry disagrees instead of only failing.
//!
//! Central differences of a smooth function converge as h shrinks (truncation O(h²)) until
//! rounding takes over (O(ε/h)): successive values agree ever better, then drift apart. Two
//! neighbouring steps that agree to the tolerance are a *settled* FD value. If FD settles on
//! the exact value, the entry is confirmed at that step (the check's own step was off for it);
//! if it settles elsewhere, the exact derivative is wrong; if it never settles, the function
//! is not smooth at the scale of the steps — an adaptive integrator's step control, a kink,
//! noise — and FD cannot check the entry (Moré & Wild 2011 estimate such noise the same way).

use super::Nlp;
use crate::ad::EvalResult;
use crate::ad::fd::{self, Scheme};
use serde::Serialize;

/// The relative steps of the study, 1e-2 … 1e-10.
const STEPS: std::ops::RangeInclusive<i32> = 2..=10;

/// The finding for one flagged entry.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FdVerdict {
    /// FD settles on the exact value at relative step `h`.
    Agrees {
        /// The step.
        h: f64,
    },
    /// FD settles on `fd`, away from the exact value: the exact derivative is wrong.
    Disagrees {
        /// The settled FD value.
        fd: f64,
    },
    /// No two neighbouring steps agree: FD cannot check this entry.
    Unsettled {
        /// Largest minus smallest FD value over the steps.
        spread: f64,
    },
}

impl FdVerdict {
    /// Whether the entry counts as a failure of the check.
    pub fn is_defect(&self) -> bool {
        matches!(self, FdVerdict::Disagrees { .. })
    }
}

/// The central FD values of one entry over the steps, and the verdict.
#[derive(Debug, Clone, Serialize)]
pub struct StepStudy {
    /// (relative step, FD value) for each step whose differences could be evaluated.
    pub values: Vec<(f64, f64)>,
    /// The finding.
    pub verdict: FdVerdict,
}

/// Studies the derivative along x_`col` of the scalar function `value` (a constraint or the
/// objective for a first-derivative entry, a first derivative for a Hessian entry) with exact
/// value `ad` at `x`; agreement is measured as the checker's relative error
/// `|a − b| / max(|ad|, tol)` against `tol`.
pub(super) fn study(
    nlp: &dyn Nlp,
    x: &[f64],
    col: usize,
    mut value: impl FnMut(&[f64]) -> EvalResult<f64>,
    (ad, tol): (f64, f64),
) -> EvalResult<StepStudy> {
    let bounds = &nlp.info().variable_bounds;
    let mut xw = x.to_vec();
    let mut values = Vec::new();
    for k in STEPS {
        let h = 10f64.powi(-k);
        let along = |t: &[f64], out: &mut [f64]| {
            xw[col] = t[0];
            out[0] = value(&xw)?;
            Ok(())
        };
        let d = fd::jacobian_within(
            along,
            1,
            &[x[col]],
            (h, Scheme::Central),
            &[bounds.lower[col]],
            &[bounds.upper[col]],
        )?;
        if d.failures.is_empty() {
            values.push((h, d.jacobian[(0, 0)]));
        }
    }
    let verdict = verdict(&values, ad, tol);
    Ok(StepStudy { values, verdict })
}

fn verdict(values: &[(f64, f64)], ad: f64, tol: f64) -> FdVerdict {
    let scale = ad.abs().max(tol);
    let close = |a: f64, b: f64| (a - b).abs() <= tol * scale;
    let settled: Vec<(f64, f64)> = values
        .windows(2)
        .filter(|w| close(w[0].1, w[1].1))
        .map(|w| w[1])
        .collect();
    if let Some(&(h, _)) = settled.iter().find(|(_, v)| close(*v, ad)) {
        FdVerdict::Agrees { h }
    } else if let Some(&(_, fd)) = settled.first() {
        FdVerdict::Disagrees { fd }
    } else {
        let (lo, hi) = values
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &(_, v)| {
                (lo.min(v), hi.max(v))
            });
        FdVerdict::Unsettled { spread: hi - lo }
    }
}

#[cfg(test)]
mod tests {
    use super::{FdVerdict, verdict};

    /// FD values converging on the exact value, on another value, and scattering.
    #[test]
    fn the_three_behaviours_are_told_apart() {
        let converging = [
            (1e-2, 1.1),
            (1e-3, 1.001),
            (1e-4, 1.00001),
            (1e-5, 1.0000001),
        ];
        assert_eq!(
            verdict(&converging, 1.0, 1e-4),
            FdVerdict::Agrees { h: 1e-5 }
        );
        let wrong = [
            (1e-2, 2.1),
            (1e-3, 2.001),
            (1e-4, 2.00001),
            (1e-5, 2.0000001),
        ];
        assert!(matches!(
            verdict(&wrong, 1.0, 1e-4),
            FdVerdict::Disagrees { fd } if (fd - 2.0).abs() < 1e-6
        ));
        let noisy = [(1e-2, 1.3), (1e-3, 0.7), (1e-4, 1.2), (1e-5, 0.9)];
        assert!(matches!(
            verdict(&noisy, 1.0, 1e-4),
            FdVerdict::Unsettled { spread } if (spread - 0.6).abs() < 1e-12
        ));
    }
}
