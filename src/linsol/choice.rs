//! Run-time choice of the linear solver (the option `linear_solver`).

use std::fmt;
use std::str::FromStr;

use super::{
    DenseLblt, FaerLdlt, FaerLdltOptions, LinsolError, MultifrontalLdlt, MultifrontalOptions,
    Ordering, SymmetricSolver,
};

/// Which backend the option `linear_solver` selects.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum LinearSolverChoice {
    /// Sparse LDLᵀ ([`FaerLdlt`]), the default.
    #[default]
    Faer,
    /// Dense Bunch–Kaufman LBLᵀ ([`DenseLblt`]).
    Dense,
    /// Multifrontal LDLᵀ with threshold pivoting ([`MultifrontalLdlt`]).
    Multifrontal,
}

impl LinearSolverChoice {
    /// A fresh solver of this kind with default options and the fill-reducing `ordering`
    /// (which the dense solver has no use for).
    pub fn build(self, ordering: Ordering) -> Box<dyn SymmetricSolver> {
        match self {
            Self::Faer => Box::new(FaerLdlt::with_options(FaerLdltOptions {
                ordering,
                ..Default::default()
            })),
            Self::Dense => Box::new(DenseLblt::new()),
            Self::Multifrontal => Box::new(MultifrontalLdlt::with_options(MultifrontalOptions {
                ordering,
                ..Default::default()
            })),
        }
    }

    /// The option value naming this choice.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Faer => "faer",
            Self::Dense => "dense",
            Self::Multifrontal => "multifrontal",
        }
    }
}

impl FromStr for LinearSolverChoice {
    type Err = LinsolError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "faer" => Ok(Self::Faer),
            "dense" => Ok(Self::Dense),
            "multifrontal" => Ok(Self::Multifrontal),
            _ => Err(LinsolError::UnknownSolver(s.to_string())),
        }
    }
}

impl fmt::Display for LinearSolverChoice {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}
