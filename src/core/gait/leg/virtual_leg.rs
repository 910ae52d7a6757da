//! The virtual (telescopic) leg of the minimal biped, eq (2), and its rates.

use crate::ad::Scalar;
use num_dual::Dual;

/// Length `ℓ`, angle `α` and their rates of the virtual leg from the foot (origin) to the body.
///
/// `ℓ = √(X² + Y²)`, `α = atan2(−X, Y)` from the downward vertical (foot ahead of the body for
/// α > 0), so that the foot relative to the body is `g = −(X, Y) = ℓ (sin α, −cos α)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VirtualLeg<D> {
    /// Leg length `ℓ`.
    pub length: D,
    /// Leg angle `α` from the downward vertical.
    pub angle: D,
    /// `ℓ̇ = (X Ẋ + Y Ẏ)/ℓ`.
    pub length_rate: D,
    /// `α̇ = (X Ẏ − Y Ẋ)/ℓ²`.
    pub angle_rate: D,
}

impl<D: Scalar> VirtualLeg<D> {
    /// The virtual leg of the biped state `(X, Y, Ẋ, Ẏ)` (body position and velocity, foot at the
    /// origin, eq 2). The rates are the directional derivative of `(ℓ, α)` along `(Ẋ, Ẏ)`, taken
    /// with a dual number. Needs `Y > 0` (body above the foot) for a finite `α̇`.
    pub fn from_body_state(state: [D; 4]) -> Self {
        let [x, y, vx, vy] = state;
        let (length, angle) = polar(Dual::new(x, vx), Dual::new(y, vy));
        Self {
            length: length.re,
            angle: angle.re,
            length_rate: length.eps,
            angle_rate: angle.eps,
        }
    }

    /// Unit vector from the body to the foot, `g/ℓ = (sin α, −cos α)`.
    pub fn direction(&self) -> [D; 2] {
        let (s, c) = self.angle.sin_cos();
        [s, -c]
    }

    /// The foot relative to the body, `g = ℓ (sin α, −cos α) = −(X, Y)`.
    pub fn vector(&self) -> [D; 2] {
        self.direction().map(|u| u * self.length)
    }

    /// The force the leg exerts on the ground, `F_vec = F g/ℓ`, for a compressive leg force `F`
    /// (the ground pushes the body with `−F_vec = F (X, Y)/ℓ`, eq 2).
    pub fn force_vector(&self, force: D) -> [D; 2] {
        self.direction().map(|u| u * force)
    }
}

/// `(ℓ, α) = (√(X² + Y²), atan2(−X, Y))`.
fn polar<E: Scalar>(x: E, y: E) -> (E, E) {
    ((x * x + y * y).sqrt(), (-x).atan2(y))
}
