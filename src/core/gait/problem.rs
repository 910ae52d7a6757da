//! The optimisation problem of Section III-B: one periodic step of given speed and length,
//! the leg force piecewise linear on N intervals, leg-length and force bounds.

use super::biped::{Biped, CostKind};
use super::leg::{Leg, LegError, LegKind};
use crate::ad::EvalError;
use crate::nlp::ModelError;
use crate::ocp::OcpError;
use serde::Serialize;

/// How the NLP is transcribed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Transcription {
    /// The paper's: the initial state and the forces are the variables; one integration over
    /// the whole step (grid point to grid point) gives every constraint. Dense derivatives,
    /// condensed from the intervals' ([`CondensedNlp`](crate::ocp::CondensedNlp)).
    Single,
    /// Node states are variables too, with continuity constraints per interval: sparse,
    /// element-structured derivatives, one short integration per element.
    Multiple,
}

impl std::str::FromStr for Transcription {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "single" => Ok(Transcription::Single),
            "multiple" => Ok(Transcription::Multiple),
            other => Err(format!(
                "unknown transcription '{other}' (expected single or multiple)"
            )),
        }
    }
}

/// The range of speeds [`GaitProblem::validate`] accepts (units of √(g L_max)).
pub const MIN_SPEED: f64 = 1e-3;
/// See [`MIN_SPEED`].
pub const MAX_SPEED: f64 = 10.0;

/// The walking problem: leg, speed V, step length D, cost, grid and bounds.
#[derive(Debug, Clone)]
pub struct GaitProblem {
    /// Biped (leg, cost, smoothing, integration tolerance).
    pub biped: Biped,
    /// Step speed V (D = V T).
    pub speed: f64,
    /// Step length D.
    pub step: f64,
    /// Number of force intervals N (N + 1 force nodes).
    pub nodes: usize,
    /// Minimum leg length L_min.
    pub lmin: f64,
    /// Maximum leg length L_max (= ℓ1 + ℓ2 = 1 in the paper's units).
    pub lmax: f64,
    /// Maximum leg force (3 body weights).
    pub fmax: f64,
}

/// Why a gait problem (or a study of them) could not be set up or solved.
#[derive(Debug, thiserror::Error)]
pub enum GaitError {
    /// A parameter is invalid; the message names it.
    #[error("invalid gait problem: {0}")]
    Invalid(String),
    /// The leg geometry is invalid.
    #[error(transparent)]
    Leg(#[from] LegError),
    /// The transcription is not a valid model.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The step could not be transcribed.
    #[error(transparent)]
    Ocp(#[from] OcpError),
    /// The solver could not start (a `stride::solve::SolveError`: the solver is in the crate
    /// above this one, which converts its error into this variant).
    #[error(transparent)]
    Solve(Box<dyn std::error::Error + Send + Sync>),
    /// The model could not be evaluated where it had to be.
    #[error("{what}: {source}")]
    Evaluation {
        /// What was being evaluated.
        what: &'static str,
        /// The evaluation error.
        source: EvalError,
    },
    /// An error with the case or step it happened in.
    #[error("{context}: {source}")]
    Context {
        /// Where it happened.
        context: String,
        /// The error.
        source: Box<GaitError>,
    },
}

impl GaitError {
    /// The error with where it happened.
    pub fn context(self, context: impl Into<String>) -> Self {
        Self::Context {
            context: context.into(),
            source: Box::new(self),
        }
    }
}

impl GaitProblem {
    /// The paper's headline case for a leg: r = 2 unless given, V = 0.7, D = 0.5, N = 40,
    /// L_min = 0.8, L_max = 1, F ≤ 3.
    pub fn paper(leg: Leg, cost: CostKind) -> Self {
        Self {
            biped: Biped::new(leg, cost),
            speed: 0.7,
            step: 0.5,
            nodes: 40,
            lmin: 0.8,
            lmax: 1.0,
            fmax: 3.0,
        }
    }

    /// Checks every parameter, naming the one at fault.
    pub fn validate(&self) -> Result<(), GaitError> {
        let positive = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(GaitError::Invalid(format!(
                    "{name} must be positive and finite, got {v}"
                )))
            }
        };
        positive("speed", self.speed)?;
        positive("step", self.step)?;
        positive("lmin", self.lmin)?;
        positive("fmax", self.fmax)?;
        positive("eps_abs", self.biped.eps_abs)?;
        positive("tol", self.biped.tol)?;
        if self.nodes == 0 || self.nodes > 100_000 {
            return Err(GaitError::Invalid(format!(
                "nodes must be in 1..=100000, got {}",
                self.nodes
            )));
        }
        if self.lmin >= self.lmax || self.lmax > 1.0 {
            return Err(GaitError::Invalid(format!(
                "need lmin < lmax <= 1 (the leg's full length), got lmin = {}, lmax = {}",
                self.lmin, self.lmax
            )));
        }
        if !(MIN_SPEED..=MAX_SPEED).contains(&self.speed) {
            return Err(GaitError::Invalid(format!(
                "speed V = {:e} is outside [{MIN_SPEED:e}, {MAX_SPEED:e}] (in units of \
                 √(g L_max); the paper's are 0.3 to 1.0): the step's duration D/V must be one \
                 the integrator can resolve",
                self.speed
            )));
        }
        let (l1, l2) = (self.biped.leg.l1(), self.biped.leg.l2());
        if (l2 - l1).abs() >= self.lmin {
            let (lo, hi) = (
                (1.0 - self.lmin) / (1.0 + self.lmin),
                (1.0 + self.lmin) / (1.0 - self.lmin),
            );
            return Err(GaitError::Invalid(format!(
                "leg ratio r = {:e} cannot shorten the leg to lmin = {}: its shortest reach \
                 |l2 - l1| is {:.4}; with this lmin, r must lie in ({lo:.4}, {hi:.4})",
                self.biped.leg.ratio(),
                self.lmin,
                (l2 - l1).abs()
            )));
        }
        if self.step >= 2.0 * self.lmax {
            return Err(GaitError::Invalid(format!(
                "step {} is longer than two leg lengths",
                self.step
            )));
        }
        Ok(())
    }

    /// Step duration T = D/V.
    pub fn duration(&self) -> f64 {
        self.step / self.speed
    }

    /// The leg geometry.
    pub fn leg_kind(&self) -> LegKind {
        self.biped.leg.kind()
    }
}
