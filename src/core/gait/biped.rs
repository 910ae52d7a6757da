//! The minimal biped in stance (eq 2) and the integrands of the costs of transport (eqs 4
//! and 5), which `step.rs` makes an optimal-control problem.

use super::leg::{Leg, VirtualLeg};
use crate::ad::taylor::{InnerMap, transfer};
use crate::ad::{Scalar, smooth_abs};
use serde::Serialize;
use std::fmt;
use std::str::FromStr;

/// The cost of transport being minimised.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum CostKind {
    /// Mechanical cost of transport, eq (4): (1/D) ∫ |Γᵀ Θ̇| dτ with |·| smoothed.
    Mcot,
    /// The same cost by virtual work, (1/D) ∫ |F ℓ̇| dτ: geometry-independent (eq 20).
    McotLeg,
    /// Torque-squared cost of transport, eq (5): (1/D) ∫ ΓᵀΓ dτ.
    Tcot,
}

impl CostKind {
    /// Every cost, in CLI order.
    pub const ALL: [CostKind; 3] = [CostKind::Mcot, CostKind::McotLeg, CostKind::Tcot];

    /// The CLI name.
    pub fn name(self) -> &'static str {
        match self {
            CostKind::Mcot => "mcot",
            CostKind::McotLeg => "mcot-leg",
            CostKind::Tcot => "tcot",
        }
    }
}

impl fmt::Display for CostKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for CostKind {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .into_iter()
            .find(|c| c.name() == s)
            .ok_or_else(|| format!("unknown cost '{s}' (expected mcot, mcot-leg or tcot)"))
    }
}

/// One stance phase of the minimal biped: the leg, the cost and the integration settings.
#[derive(Debug, Clone)]
pub struct Biped {
    /// The leg geometry mapping the virtual leg to motor torques.
    pub leg: Leg,
    /// The cost integrand.
    pub cost: CostKind,
    /// ε of the smoothed |·| in the MCOT integrands (default 1e-3).
    pub eps_abs: f64,
    /// DOP853 relative and absolute tolerance (default 1e-12, as the paper).
    pub tol: f64,
}

impl Biped {
    /// A biped with the default ε_abs = 1e-3 and tolerance 1e-12.
    pub fn new(leg: Leg, cost: CostKind) -> Self {
        Self {
            leg,
            cost,
            eps_abs: 1e-3,
            tol: 1e-12,
        }
    }

    /// The right-hand side of eq (2), X'' = F X/ℓ, Y'' = F Y/ℓ − 1, for the state
    /// (X, Y, Ẋ, Ẏ).
    pub fn dynamics<D: Scalar>(&self, y: &[D], force: D, dy: &mut [D]) {
        let length = (y[0] * y[0] + y[1] * y[1]).sqrt();
        dy[0] = y[2];
        dy[1] = y[3];
        let per_length = force / length;
        dy[2] = per_length * y[0];
        dy[3] = per_length * y[1] - 1.0;
    }

    /// The cost integrand at a state and leg force.
    ///
    /// The leg enters through maps of the body position alone — `ΓᵀΓ = F² w(X, Y)` and
    /// `Γᵀ Θ̇ = F (a(X, Y) Ẋ + b(X, Y) Ẏ)` — evaluated by [`transfer`], so inside an element
    /// Hessian the leg's kinematics run in a two-variable dual rather than the element's.
    pub fn integrand<D: Scalar>(&self, state: [D; 4], force: D) -> D {
        self.integrand_with(state, force, None)
    }

    /// [`Biped::integrand`] of the leg of this kind with the link ratio `r` (equal to the
    /// leg's own in value), differentiated in `r` too: the maps are of `(X, Y, r)`.
    pub fn integrand_at_ratio<D: Scalar>(&self, state: [D; 4], force: D, ratio: D) -> D {
        self.integrand_with(state, force, Some(ratio))
    }

    fn integrand_with<D: Scalar>(&self, state: [D; 4], force: D, ratio: Option<D>) -> D {
        let [x, y, vx, vy] = state;
        let leg = &self.leg;
        match self.cost {
            CostKind::Mcot => {
                let [a, b] = match ratio {
                    None => transfer(&PowerCoefficients(leg), [x, y]),
                    Some(r) => transfer(&PowerCoefficientsInRatio(leg), [x, y, r]),
                };
                smooth_abs(force * (a * vx + b * vy), self.eps_abs)
            }
            CostKind::McotLeg => {
                let leg = VirtualLeg::from_body_state(state);
                smooth_abs(force * leg.length_rate, self.eps_abs)
            }
            CostKind::Tcot => {
                let [w] = match ratio {
                    None => transfer(&TorqueWeight(leg), [x, y]),
                    Some(r) => transfer(&TorqueWeightInRatio(leg), [x, y, r]),
                };
                w * force * force
            }
        }
    }
}

/// `w(X, Y) = ΓᵀΓ / F²`, the TCOT integrand per unit leg force squared.
struct TorqueWeight<'a>(&'a Leg);

impl InnerMap<2, 1> for TorqueWeight<'_> {
    fn eval<E: Scalar>(&self, position: [E; 2]) -> [E; 1] {
        [self.0.torque_squared_at(position, E::from(1.0))]
    }
}

/// `(a, b)(X, Y)` of [`Leg::power_coefficients`].
struct PowerCoefficients<'a>(&'a Leg);

impl InnerMap<2, 2> for PowerCoefficients<'_> {
    fn eval<E: Scalar>(&self, position: [E; 2]) -> [E; 2] {
        self.0.power_coefficients(position)
    }
}

/// `w(X, Y, r)`: [`TorqueWeight`] with the ratio an input.
struct TorqueWeightInRatio<'a>(&'a Leg);

impl InnerMap<3, 1> for TorqueWeightInRatio<'_> {
    fn eval<E: Scalar>(&self, [x, y, ratio]: [E; 3]) -> [E; 1] {
        [self.0.torque_squared_at_ratio([x, y], E::from(1.0), ratio)]
    }
}

/// `(a, b)(X, Y, r)`: [`PowerCoefficients`] with the ratio an input.
struct PowerCoefficientsInRatio<'a>(&'a Leg);

impl InnerMap<3, 2> for PowerCoefficientsInRatio<'_> {
    fn eval<E: Scalar>(&self, [x, y, ratio]: [E; 3]) -> [E; 2] {
        self.0.power_coefficients_at_ratio([x, y], ratio)
    }
}
