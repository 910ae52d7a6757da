//! The link lengths `ℓ1`, `ℓ2` in the scalar of a computation.

use super::Leg;
use crate::ad::Scalar;

/// The link lengths `ℓ1`, `ℓ2` a kinematic computation in the scalar `D` uses: the leg's own
/// constants, or `ℓ1 = 1/(1+r)`, `ℓ2 = r/(1+r)` of a ratio `r` that is itself differentiated
/// (the sensitivity of an optimum to the leg's geometry).
///
/// With constant lengths the triangle angles (eqs 17–19) are maps of the leg length alone and
/// take their derivatives in a one-variable dual; with varying ones they are evaluated in `D`.
#[derive(Debug, Clone, Copy)]
pub(super) struct Links<D> {
    pub l1: D,
    pub l2: D,
    constant: bool,
}

impl<D: Scalar> Links<D> {
    /// The leg's constant lengths.
    pub fn of(leg: &Leg) -> Self {
        Self {
            l1: D::from(leg.l1),
            l2: D::from(leg.l2),
            constant: true,
        }
    }

    /// The lengths of the ratio `r = ℓ2/ℓ1` with `ℓ1 + ℓ2 = 1`, varying with `r`.
    pub fn of_ratio(ratio: D) -> Self {
        // As `Leg::new`, so the values agree to the bit with the leg's constants.
        let sum = ratio + 1.0;
        Self {
            l1: sum.recip(),
            l2: ratio / sum,
            constant: false,
        }
    }

    /// Whether the lengths are constants of the computation.
    pub fn is_constant(&self) -> bool {
        self.constant
    }

    /// The same lengths in the scalar `E` (an inner dual over `D`, say).
    pub fn lift<E: Scalar>(self, into: impl Fn(D) -> E) -> Links<E> {
        Links {
            l1: into(self.l1),
            l2: into(self.l2),
            constant: self.constant,
        }
    }
}
