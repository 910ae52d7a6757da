//! How an [`Ocp`](super::Ocp) becomes an NLP: the method, the grid and the control
//! parametrisation, chosen by value or by name.

use std::fmt;
use std::str::FromStr;

use super::radau::MAX_DEGREE;

/// How the controls vary on the grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Controls {
    /// One value per interval (N values).
    Constant,
    /// Values at the nodes, linear in between (N + 1 values).
    Linear,
}

/// The integrator of a shooting interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Integrator {
    /// Adaptive DOP853 with relative and absolute tolerance `tol`; derivatives are exact for
    /// the discrete scheme on the step sequence of the `f64` solve.
    Dop853 {
        /// The tolerance (relative = absolute).
        tol: f64,
    },
    /// Classical RK4 with a fixed number of steps per interval.
    Rk4 {
        /// Steps per interval (≥ 1).
        steps: usize,
    },
}

/// The discretisation method.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Method {
    /// Single shooting: the initial state, the controls and the parameters are the variables;
    /// one pass over the grid integrates every interval from the end of the previous one.
    /// Derivatives are condensed interval by interval ([`CondensedNlp`](super::CondensedNlp)):
    /// dense, exact, O(N) element passes. State bounds after the initial node become
    /// constraint rows at the nodes.
    SingleShooting(Integrator),
    /// Multiple shooting: the states at the nodes are variables, each interval is integrated
    /// from its start state (one element per interval) and continuity rows join them.
    MultipleShooting(Integrator),
    /// Direct collocation at the Legendre–Gauss–Radau points (Radau IIA) of the given degree
    /// in every interval (the scheme of pyomo.dae's `collocation` with `scheme='LAGRANGE-RADAU'`
    /// and of CasADi's `collocation_points(d, 'radau')`).
    Collocation {
        /// Points per interval K (1 ≤ K ≤ 9; order 2K − 1 at the nodes).
        degree: usize,
    },
}

/// A transcription: the method, N intervals of equal length and the control parametrisation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transcription {
    /// The method.
    pub method: Method,
    /// Number of intervals N (≥ 1).
    pub intervals: usize,
    /// The control parametrisation.
    pub controls: Controls,
}

/// The default DOP853 tolerance of a shooting interval.
pub const DEFAULT_TOL: f64 = 1e-10;

impl Transcription {
    /// Multiple shooting with DOP853 at [`DEFAULT_TOL`] and piecewise-constant controls.
    pub fn multiple_shooting(intervals: usize) -> Self {
        Self {
            method: Method::MultipleShooting(Integrator::Dop853 { tol: DEFAULT_TOL }),
            intervals,
            controls: Controls::Constant,
        }
    }

    /// Single shooting with DOP853 at [`DEFAULT_TOL`] and piecewise-constant controls.
    pub fn single_shooting(intervals: usize) -> Self {
        Self {
            method: Method::SingleShooting(Integrator::Dop853 { tol: DEFAULT_TOL }),
            intervals,
            controls: Controls::Constant,
        }
    }

    /// Radau collocation of `degree` points per interval, piecewise-constant controls.
    pub fn collocation(intervals: usize, degree: usize) -> Self {
        Self {
            method: Method::Collocation { degree },
            intervals,
            controls: Controls::Constant,
        }
    }

    /// The same transcription with another control parametrisation.
    pub fn with_controls(self, controls: Controls) -> Self {
        Self { controls, ..self }
    }

    /// The same transcription with another shooting integrator (no effect on collocation).
    pub fn with_integrator(self, integrator: Integrator) -> Self {
        let method = match self.method {
            Method::SingleShooting(_) => Method::SingleShooting(integrator),
            Method::MultipleShooting(_) => Method::MultipleShooting(integrator),
            Method::Collocation { .. } => return self,
        };
        Self { method, ..self }
    }

    /// Checks the options; the message names the one that is wrong.
    pub fn validate(&self) -> Result<(), String> {
        if self.intervals == 0 {
            return Err("intervals: must be at least 1".into());
        }
        match self.method {
            Method::SingleShooting(integrator) | Method::MultipleShooting(integrator) => {
                match integrator {
                    Integrator::Dop853 { tol } if !(tol > 0.0 && tol < 1.0) => {
                        Err(format!("dop853 tolerance {tol}: must be in (0, 1)"))
                    }
                    Integrator::Rk4 { steps: 0 } => Err("rk4 steps: must be at least 1".into()),
                    _ => Ok(()),
                }
            }
            Method::Collocation { degree } if !(1..=MAX_DEGREE).contains(&degree) => Err(format!(
                "collocation degree {degree}: must be in 1..={MAX_DEGREE}"
            )),
            _ => Ok(()),
        }
    }
}

impl fmt::Display for Transcription {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let controls = match self.controls {
            Controls::Constant => "constant",
            Controls::Linear => "linear",
        };
        let (name, integrator) = match self.method {
            Method::SingleShooting(integrator) => ("single-shooting", integrator),
            Method::MultipleShooting(integrator) => ("multiple-shooting", integrator),
            Method::Collocation { degree } => {
                return write!(
                    f,
                    "collocation:N={},degree={degree},controls={controls}",
                    self.intervals
                );
            }
        };
        match integrator {
            Integrator::Dop853 { tol } => write!(
                f,
                "{name}:N={},dop853={tol:e},controls={controls}",
                self.intervals
            ),
            Integrator::Rk4 { steps } => write!(
                f,
                "{name}:N={},rk4={steps},controls={controls}",
                self.intervals
            ),
        }
    }
}

/// Parses `METHOD[:key=value,...]` with METHOD `single-shooting` (alias `ss`),
/// `multiple-shooting` (alias `ms`) or `collocation` (alias `radau`) and keys `N`, `dop853`
/// (tolerance), `rk4` (steps), `degree` and `controls` (`constant` or `linear`), e.g.
/// `collocation:N=40,degree=3` — the form
/// [`Display`](fmt::Display) writes. Defaults: N = 20, DOP853 at [`DEFAULT_TOL`], degree 3,
/// constant controls.
impl FromStr for Transcription {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        let (name, options) = s.split_once(':').unwrap_or((s, ""));
        let mut t = match name {
            "single-shooting" | "ss" => Self::single_shooting(20),
            "multiple-shooting" | "ms" => Self::multiple_shooting(20),
            "collocation" | "radau" => Self::collocation(20, 3),
            other => {
                return Err(format!(
                    "unknown transcription '{other}' (expected single-shooting, multiple-shooting or collocation)"
                ));
            }
        };
        for item in options.split(',').filter(|i| !i.is_empty()) {
            let (key, value) = item
                .split_once('=')
                .ok_or_else(|| format!("transcription option '{item}': expected key=value"))?;
            let number = |v: &str| {
                v.parse::<f64>()
                    .map_err(|_| format!("transcription option {key}: '{v}' is not a number"))
            };
            let count = |v: &str| {
                v.parse::<usize>()
                    .map_err(|_| format!("transcription option {key}: '{v}' is not a count"))
            };
            match (key, &t.method) {
                ("N", _) => t.intervals = count(value)?,
                ("controls", _) => {
                    t.controls = match value {
                        "constant" => Controls::Constant,
                        "linear" => Controls::Linear,
                        v => {
                            return Err(format!(
                                "transcription option controls: '{v}' (expected constant or linear)"
                            ));
                        }
                    }
                }
                ("dop853", Method::SingleShooting(_) | Method::MultipleShooting(_)) => {
                    t = t.with_integrator(Integrator::Dop853 {
                        tol: number(value)?,
                    })
                }
                ("rk4", Method::SingleShooting(_) | Method::MultipleShooting(_)) => {
                    t = t.with_integrator(Integrator::Rk4 {
                        steps: count(value)?,
                    })
                }
                ("degree", Method::Collocation { .. }) => {
                    t.method = Method::Collocation {
                        degree: count(value)?,
                    }
                }
                _ => {
                    return Err(format!(
                        "transcription option '{key}' does not apply to {name}"
                    ));
                }
            }
        }
        t.validate()?;
        Ok(t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_bad_options_are_named() {
        for t in [
            Transcription::multiple_shooting(7),
            Transcription::multiple_shooting(3).with_integrator(Integrator::Rk4 { steps: 5 }),
            Transcription::single_shooting(9).with_controls(Controls::Linear),
            Transcription::collocation(12, 4).with_controls(Controls::Linear),
        ] {
            assert_eq!(t.to_string().parse::<Transcription>(), Ok(t));
        }
        assert_eq!("ms".parse(), Ok(Transcription::multiple_shooting(20)));
        let err = |s: &str| s.parse::<Transcription>().unwrap_err();
        assert!(err("shooting").contains("unknown transcription 'shooting'"));
        assert!(err("collocation:degree=12").contains("degree 12"));
        assert!(err("collocation:rk4=3").contains("'rk4' does not apply"));
        assert!(err("ms:N=x").contains("'x' is not a count"));
        assert!(err("ms:N=0").contains("intervals"));
        assert!(err("ms:controls=cubic").contains("'cubic'"));
    }
}
