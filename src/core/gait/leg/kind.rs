//! The leg geometries of Fig. 2.

use super::LegError;
use std::fmt;
use std::str::FromStr;

/// A leg geometry (paper Fig. 2), with the printed eq (13) as a separate variant.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum LegKind {
    /// Serial (open) leg: hip motor θ1, knee motor θ2 relative to the thigh; eqs (6), (11), (12).
    Serial,
    /// Parallel five-bar (ATRIAS): eqs (7), (10), (14) and the consistent eq (13),
    /// `α1 = α − ½(π + φ_ℓ2 − φ_ℓ1)`.
    Parallel,
    /// Parallel five-bar with eq (13) as printed, `α1 = α − ½(π − φ_ℓ2 − φ_ℓ1)`: the foot
    /// points off the virtual leg by `φ_ℓ2` (see the module docs).
    ParallelAsPrinted,
    /// Symmetric five-bar (Minitaur): eqs (8), (10), (15), (16).
    Symmetric,
}

impl LegKind {
    /// Every kind, in the order of the paper (the erratum variant after the consistent one).
    pub const ALL: [LegKind; 4] = [
        LegKind::Serial,
        LegKind::Parallel,
        LegKind::ParallelAsPrinted,
        LegKind::Symmetric,
    ];

    /// The name used on the command line and in results: `serial`, `parallel`,
    /// `parallel-as-printed`, `symmetric`.
    pub fn name(self) -> &'static str {
        match self {
            LegKind::Serial => "serial",
            LegKind::Parallel => "parallel",
            LegKind::ParallelAsPrinted => "parallel-as-printed",
            LegKind::Symmetric => "symmetric",
        }
    }

    /// The valid names, comma-separated (for error messages).
    pub(super) fn valid_names() -> String {
        LegKind::ALL.map(LegKind::name).join(", ")
    }
}

impl fmt::Display for LegKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for LegKind {
    type Err = LegError;

    /// Parses a [`name`](LegKind::name) exactly.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        LegKind::ALL
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or_else(|| LegError::UnknownKind(s.to_string()))
    }
}
