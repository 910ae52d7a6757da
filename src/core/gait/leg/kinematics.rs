//! Forward kinematics `g(q)` (eqs 6–10) and the inverse map `(ℓ, α) → q` (eqs 11–19).

use super::links::Links;
use super::{Leg, LegKind};
use crate::ad::taylor::{InnerMap, transfer_univariate};
use crate::ad::{Scalar, smooth_acos};
use std::f64::consts::{FRAC_PI_2, PI};

/// `R(θ) v` with the rotation matrix of eq (9).
fn rotate<D: Scalar>(theta: D, v: [D; 2]) -> [D; 2] {
    let (s, c) = theta.sin_cos();
    [c * v[0] - s * v[1], s * v[0] + c * v[1]]
}

impl Leg {
    /// Foot position relative to the body, `g(q)` for `q = (θ1, θ2)`, eqs (6)–(10).
    ///
    /// * Serial, eq (6): `g = R(θ1) (ℓ1 + ℓ2 cos θ2, ℓ2 sin θ2)` — thigh at the absolute angle
    ///   θ1, shank at θ1 + θ2.
    /// * Parallel (both variants), eq (7): `g = R(α1) (ℓ2 R(α2) + ℓ1 Rᵀ(α2)) e₁
    ///   = ℓ2 (cos θ1, sin θ1) + ℓ1 (cos θ2, sin θ2)`.
    /// * Symmetric, eq (8): `g = R(α1) (ℓ1 cos α2 + √(ℓ2² − ℓ1² sin² α2), 0)` — motor links at
    ///   α1 ± α2; real for `ℓ1 |sin α2| ≤ ℓ2`, which always holds for `r ≥ 1`.
    ///
    /// For the five-bars `α1 = ½(θ1 + θ2)`, `α2 = ½(θ1 − θ2)`, eq (10).
    pub fn forward<D: Scalar>(&self, q: [D; 2]) -> [D; 2] {
        self.forward_with(Links::of(self), q)
    }

    /// [`Leg::forward`] with the link lengths `links`.
    pub(super) fn forward_with<D: Scalar>(&self, links: Links<D>, q: [D; 2]) -> [D; 2] {
        let [theta1, theta2] = q;
        let Links { l1, l2, .. } = links;
        match self.kind {
            LegKind::Serial => {
                let (s2, c2) = theta2.sin_cos();
                rotate(theta1, [c2 * l2 + l1, s2 * l2])
            }
            LegKind::Parallel | LegKind::ParallelAsPrinted => {
                let (alpha1, alpha2) = ((theta1 + theta2) * 0.5, (theta1 - theta2) * 0.5);
                let (s2, c2) = alpha2.sin_cos();
                // ℓ2 R(α2) e₁ + ℓ1 Rᵀ(α2) e₁ = ((ℓ1 + ℓ2) cos α2, (ℓ2 − ℓ1) sin α2).
                rotate(alpha1, [c2 * (l1 + l2), s2 * (l2 - l1)])
            }
            LegKind::Symmetric => {
                let (alpha1, alpha2) = ((theta1 + theta2) * 0.5, (theta1 - theta2) * 0.5);
                let (s2, c2) = alpha2.sin_cos();
                let reach = c2 * l1 + (-(s2 * s2) * (l1 * l1) + l2 * l2).sqrt();
                rotate(alpha1, [reach, D::from(0.0)])
            }
        }
    }

    /// Joint angles `q = (θ1, θ2)` that put the foot at `g = ℓ (sin α, −cos α)`, eqs (11)–(19).
    ///
    /// * Serial: `θ1 = α − π/2 + φ_ℓ2` (11), `θ2 = π + φ_ℓ` (12).
    /// * Parallel: `α1 = α − ½(π + φ_ℓ2 − φ_ℓ1)` (13, corrected), `α2 = ½(φ_ℓ1 + φ_ℓ2)` (14).
    /// * Parallel as printed: `α1 = α − ½(π − φ_ℓ2 − φ_ℓ1)` (13 as printed), α2 by (14).
    /// * Symmetric: `α1 = α − π/2` (15), `α2 = φ_ℓ2` (16).
    ///
    /// For the five-bars the joints are `(θ1, θ2) = (α1 + α2, α1 − α2)`, the inverse of eq (10).
    /// The triangle angles φ are eqs (17)–(19) with the smoothed `cos⁻¹`, so the result is finite
    /// at and beyond full extension; it reproduces the leg vector up to the smoothing error
    /// (see [`Leg::with_eps_acos`]), except for the printed parallel leg.
    pub fn inverse<D: Scalar>(&self, length: D, angle: D) -> [D; 2] {
        self.inverse_with(Links::of(self), length, angle)
    }

    /// [`Leg::inverse`] with the link lengths `links`.
    pub(super) fn inverse_with<D: Scalar>(&self, links: Links<D>, length: D, angle: D) -> [D; 2] {
        let angle_of = |corner| self.triangle_angle(links, corner, length);
        let half_sum_diff = |alpha1: D, alpha2: D| [alpha1 + alpha2, alpha1 - alpha2];
        match self.kind {
            LegKind::Serial => [
                angle - FRAC_PI_2 + angle_of(Corner::OppositeL2),
                angle_of(Corner::Knee) + PI,
            ],
            LegKind::Parallel => {
                let (phi1, phi2) = (angle_of(Corner::OppositeL1), angle_of(Corner::OppositeL2));
                half_sum_diff(angle - (phi2 - phi1 + PI) * 0.5, (phi1 + phi2) * 0.5)
            }
            LegKind::ParallelAsPrinted => {
                let (phi1, phi2) = (angle_of(Corner::OppositeL1), angle_of(Corner::OppositeL2));
                half_sum_diff(angle - (-phi2 - phi1 + PI) * 0.5, (phi1 + phi2) * 0.5)
            }
            LegKind::Symmetric => half_sum_diff(angle - FRAC_PI_2, angle_of(Corner::OppositeL2)),
        }
    }

    /// A triangle angle, eqs (17)–(19). With constant lengths it is a function of the leg
    /// length alone, so its derivatives are taken in a one-variable dual
    /// ([`transfer_univariate`]) instead of the caller's nested one.
    fn triangle_angle<D: Scalar>(&self, links: Links<D>, corner: Corner, length: D) -> D {
        if links.is_constant() {
            transfer_univariate(&TriangleAngle { leg: self, corner }, length)[0]
        } else {
            corner.angle(links, length, self.eps_acos)
        }
    }
}

/// Which angle of the triangle with sides `ℓ1`, `ℓ2` and `ℓ` (eqs 17–19).
#[derive(Clone, Copy)]
enum Corner {
    /// `φ_ℓ = cos⁻¹((ℓ1² + ℓ2² − ℓ²)/(2 ℓ1 ℓ2))`, between the links (opposite `ℓ`), eq (17).
    Knee,
    /// `φ_ℓ1 = cos⁻¹((ℓ² + ℓ2² − ℓ1²)/(2 ℓ2 ℓ))`, between `ℓ2` and the virtual leg (opposite
    /// `ℓ1`), eq (18).
    OppositeL1,
    /// `φ_ℓ2 = cos⁻¹((ℓ² + ℓ1² − ℓ2²)/(2 ℓ1 ℓ))`, between `ℓ1` and the virtual leg (opposite
    /// `ℓ2`), eq (19).
    OppositeL2,
}

impl Corner {
    /// The angle by the law of cosines with the smoothed `cos⁻¹`.
    fn angle<E: Scalar>(self, links: Links<E>, length: E, eps_acos: f64) -> E {
        let Links { l1, l2, .. } = links;
        let c = match self {
            Corner::Knee => (-(length * length) + (l1 * l1 + l2 * l2)) / (l1 * l2 * 2.0),
            Corner::OppositeL1 => (length * length + (l2 * l2 - l1 * l1)) / (length * (l2 * 2.0)),
            Corner::OppositeL2 => (length * length + (l1 * l1 - l2 * l2)) / (length * (l1 * 2.0)),
        };
        smooth_acos(c, eps_acos)
    }
}

/// A triangle angle of the leg's constant lengths, as a map of the leg length.
struct TriangleAngle<'a> {
    leg: &'a Leg,
    corner: Corner,
}

impl InnerMap<1, 1> for TriangleAngle<'_> {
    fn eval<E: Scalar>(&self, [length]: [E; 1]) -> [E; 1] {
        [self
            .corner
            .angle(Links::of(self.leg), length, self.leg.eps_acos)]
    }
}
