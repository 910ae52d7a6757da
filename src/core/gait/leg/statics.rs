//! Jacobian, joint speeds and torques by virtual work (eqs 20–22), all by nested AD.

use super::links::Links;
use super::{Leg, VirtualLeg};
use crate::ad::Scalar;
use crate::ad::taylor::{InnerMap, transfer, transfer_univariate};
use nalgebra::{Const, U1};
use num_dual::{Dual, DualSVec};

/// Joint angles, speeds and torques of a leg in one instant of stance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegState<D> {
    /// Joint angles `Θ = q = (θ1, θ2)`.
    pub angles: [D; 2],
    /// Joint speeds `Θ̇`.
    pub speeds: [D; 2],
    /// Joint torques `Γ = Jᵀ F_vec`, eq (22), non-dimensionalised by `m g ℓ_max`.
    pub torques: [D; 2],
}

impl<D: Scalar> LegState<D> {
    /// Mechanical power of the motors `Γᵀ Θ̇`, the integrand of eq (4) before the `|·|`.
    pub fn power(&self) -> D {
        self.torques[0] * self.speeds[0] + self.torques[1] * self.speeds[1]
    }

    /// `ΓᵀΓ`, the integrand of eq (5).
    pub fn torque_squared(&self) -> D {
        self.torques[0] * self.torques[0] + self.torques[1] * self.torques[1]
    }
}

/// The statics of a leg at the leg length `ℓ`, per unit compressive leg force `F`.
///
/// None of it depends on the leg angle α, because every geometry is equivariant under
/// rotation: eqs (11)–(16) add α to θ1 (serial) or to α1 (five-bars, so to both joints),
/// `q(ℓ, α) = q(ℓ, 0) + α s`, and eqs (6)–(8) rotate the foot by θ1 or α1,
/// `g(q + α s) = R(α) g(q)`, so `J(q + α s) = R(α) J(q)`. The force acts along the leg,
/// `F_vec = F R(α) (0, −1)`, so `Γ = Jᵀ F_vec` is the same at every α, and so are
/// `Γᵀ ∂q/∂ℓ` and `Γᵀ ∂q/∂α`. The motor power is `Γᵀ Θ̇ = F (p_ℓ ℓ̇ + p_α α̇)`; for a
/// consistent leg eq (20) gives `p_ℓ = 1`, `p_α = 0` up to the `cos⁻¹` smoothing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RadialStatics<D> {
    /// `Γ/F`, eq (22).
    pub torques: [D; 2],
    /// `p_ℓ = Γᵀ (∂q/∂ℓ) / F`, the motor power per unit leg force and unit `ℓ̇`.
    pub per_length_rate: D,
    /// `p_α = Γᵀ (∂q/∂α) / F`, the motor power per unit leg force and unit `α̇`.
    pub per_angle_rate: D,
}

impl Leg {
    /// `J = ∂g/∂q` (row `i`, column `j` is `∂g_i/∂q_j`) of [`Leg::forward`], by forward-mode AD:
    /// one pass with the two-direction inner dual `DualSVec<D, 2>` over the caller's scalar
    /// `D`, so derivatives of `J` with respect to whatever `D` carries are exact too. (The cost
    /// integrands call it with narrow one-variable duals, see [`RadialStatics`].)
    pub fn jacobian<D: Scalar>(&self, q: [D; 2]) -> [[D; 2]; 2] {
        self.jacobian_with(Links::of(self), q)
    }

    /// [`Leg::jacobian`] with the link lengths `links`.
    fn jacobian_with<D: Scalar>(&self, links: Links<D>, q: [D; 2]) -> [[D; 2]; 2] {
        let seeded: [DualSVec<D, 2>; 2] =
            std::array::from_fn(|k| DualSVec::from_re(q[k]).derivative(k));
        let links = links.lift(DualSVec::from_re);
        self.forward_with(links, seeded).map(|g| {
            let d = g.eps.unwrap_generic(Const::<2>, U1);
            [d[0], d[1]]
        })
    }

    /// Joint torques `Γ = Jᵀ(q) F_vec`, eq (22), for the force `F_vec` the foot exerts on the
    /// ground (see [`VirtualLeg::force_vector`]).
    pub fn torques<D: Scalar>(&self, q: [D; 2], force_vector: [D; 2]) -> [D; 2] {
        self.torques_with(Links::of(self), q, force_vector)
    }

    /// [`Leg::torques`] with the link lengths `links`.
    fn torques_with<D: Scalar>(&self, links: Links<D>, q: [D; 2], force_vector: [D; 2]) -> [D; 2] {
        let j = self.jacobian_with(links, q);
        [0, 1].map(|k| j[0][k] * force_vector[0] + j[1][k] * force_vector[1])
    }

    /// Joint angles `q(ℓ, α)` ([`Leg::inverse`]) and speeds
    /// `Θ̇ = (∂q/∂ℓ) ℓ̇ + (∂q/∂α) α̇`, the chain rule through the inverse map taken as one
    /// directional derivative with the inner dual `Dual<D>`.
    pub fn joint_angles_and_speeds<D: Scalar>(&self, leg: &VirtualLeg<D>) -> ([D; 2], [D; 2]) {
        let q = self.inverse(
            Dual::new(leg.length, leg.length_rate),
            Dual::new(leg.angle, leg.angle_rate),
        );
        (q.map(|qi| qi.re), q.map(|qi| qi.eps))
    }

    /// `Γ/F` at the leg length `ℓ` for the leg pointing straight down, which by rotation
    /// equivariance are the torques per unit leg force at every leg angle (see
    /// [`RadialStatics`]).
    pub fn radial_torques<D: Scalar>(&self, length: D) -> [D; 2] {
        self.radial_torques_with(Links::of(self), length)
    }

    /// [`Leg::radial_torques`] with the link lengths `links`.
    fn radial_torques_with<D: Scalar>(&self, links: Links<D>, length: D) -> [D; 2] {
        // At α = 0 the leg points down, g/ℓ = (0, −1).
        let q = self.inverse_with(links, length, D::from(0.0));
        self.torques_with(links, q, [D::from(0.0), D::from(-1.0)])
    }

    /// The statics at the leg length `ℓ` per unit leg force, which hold at every leg angle α
    /// (see [`RadialStatics`]): the torques for the leg pointing straight down and the power
    /// per unit `ℓ̇` and per unit `α̇`.
    pub fn radial_statics<D: Scalar>(&self, length: D) -> RadialStatics<D> {
        self.radial_statics_with(Links::of(self), length)
    }

    /// [`Leg::radial_statics`] with the link lengths `links`.
    fn radial_statics_with<D: Scalar>(&self, links: Links<D>, length: D) -> RadialStatics<D> {
        let (zero, one) = (D::from(0.0), D::from(1.0));
        // (ℓ, α) seeded in two directions: one pass gives q, ∂q/∂ℓ and ∂q/∂α.
        let seeded: [DualSVec<D, 2>; 2] =
            std::array::from_fn(|k| DualSVec::from_re([length, zero][k]).derivative(k));
        let q = self.inverse_with(links.lift(DualSVec::from_re), seeded[0], seeded[1]);
        let dq = q.map(|qi| qi.eps.unwrap_generic(Const::<2>, U1));
        let torques = self.torques_with(links, q.map(|qi| qi.re), [zero, -one]);
        let along = |k: usize| torques[0] * dq[0][k] + torques[1] * dq[1][k];
        RadialStatics {
            torques,
            per_length_rate: along(0),
            per_angle_rate: along(1),
        }
    }

    /// `ΓᵀΓ` for the body position `(X, Y)` and compressive leg force `F` (the TCOT integrand,
    /// eq 5): `F² |Γ/F|²(ℓ)` from [`Leg::radial_torques`], whose derivatives are taken in a
    /// one-variable dual ([`transfer_univariate`]).
    pub fn torque_squared_at<D: Scalar>(&self, position: [D; 2], force: D) -> D {
        let [x, y] = position;
        let [w] = transfer_univariate(&RadialTorqueSquared(self), (x * x + y * y).sqrt());
        w * force * force
    }

    /// [`Leg::torque_squared_at`] for the leg of this kind with the ratio `r`, differentiated
    /// in `r` too: `|Γ/F|²(ℓ, r)` is taken in a two-variable dual.
    pub fn torque_squared_at_ratio<D: Scalar>(&self, position: [D; 2], force: D, ratio: D) -> D {
        let [x, y] = position;
        let [w] = transfer(
            &RadialTorqueSquaredInRatio(self),
            [(x * x + y * y).sqrt(), ratio],
        );
        w * force * force
    }

    /// The motor power per unit leg force and unit body velocity at the body position
    /// `(X, Y)`: `Γᵀ Θ̇ = F (a Ẋ + b Ẏ)` with `[a, b]` returned, since the torques are linear in
    /// `F` and the joint speeds linear in `(Ẋ, Ẏ)`. From `Γᵀ Θ̇ = F (p_ℓ ℓ̇ + p_α α̇)`
    /// ([`RadialStatics`]), with `(p_ℓ, p_α)(ℓ)` taken in a one-variable dual
    /// ([`transfer_univariate`]); the map of the MCOT integrand that depends on the position
    /// only, so its derivatives can be taken in a narrow dual.
    pub fn power_coefficients<D: Scalar>(&self, position: [D; 2]) -> [D; 2] {
        along_body_velocity(position, |length| {
            transfer_univariate(&RadialPower(self), length)
        })
    }

    /// [`Leg::power_coefficients`] for the leg of this kind with the ratio `r`, differentiated
    /// in `r` too: `(p_ℓ, p_α)(ℓ, r)` is taken in a two-variable dual.
    pub fn power_coefficients_at_ratio<D: Scalar>(&self, position: [D; 2], ratio: D) -> [D; 2] {
        along_body_velocity(position, |length| {
            transfer(&RadialPowerInRatio(self), [length, ratio])
        })
    }

    /// Joint angles, speeds and torques for the biped state `(X, Y, Ẋ, Ẏ)` (foot at the origin)
    /// and the compressive leg force `F`: the virtual leg of the state, `q` and `Θ̇` through the
    /// inverse map, and `Γ = Jᵀ F g/ℓ` with `g = −(X, Y)` the actual leg vector (not `g(q)`: the
    /// ground reaction acts along the biped's leg whatever the kinematics say, which is what
    /// makes the printed eq (13) violate eq (20)).
    ///
    /// For a consistent leg `Γᵀ Θ̇ = F ℓ̇` (eq 20, up to the `cos⁻¹` smoothing).
    pub fn torques_and_speeds<D: Scalar>(&self, state: [D; 4], force: D) -> LegState<D> {
        let leg = VirtualLeg::from_body_state(state);
        let (angles, speeds) = self.joint_angles_and_speeds(&leg);
        LegState {
            angles,
            speeds,
            torques: self.torques(angles, leg.force_vector(force)),
        }
    }
}

/// `[a, b]` of `Γᵀ Θ̇ = F (a Ẋ + b Ẏ)` at the body position `(X, Y)` from `radial(ℓ)`, the
/// power `(p_ℓ, p_α)` per unit leg force and unit `ℓ̇`, `α̇`: `ℓ̇ = (X Ẋ + Y Ẏ)/ℓ` and
/// `α̇ = (X Ẏ − Y Ẋ)/ℓ²`.
fn along_body_velocity<D: Scalar>(position: [D; 2], radial: impl FnOnce(D) -> [D; 2]) -> [D; 2] {
    let [x, y] = position;
    let length_sq = x * x + y * y;
    let length = length_sq.sqrt();
    let [p_length, p_angle] = radial(length);
    let (p_length, p_angle) = (p_length / length, p_angle / length_sq);
    [p_length * x - p_angle * y, p_length * y + p_angle * x]
}

/// `|Γ/F|²(ℓ)`, the TCOT integrand per unit leg force squared.
struct RadialTorqueSquared<'a>(&'a Leg);

impl InnerMap<1, 1> for RadialTorqueSquared<'_> {
    fn eval<E: Scalar>(&self, [length]: [E; 1]) -> [E; 1] {
        let [g0, g1] = self.0.radial_torques(length);
        [g0 * g0 + g1 * g1]
    }
}

/// `(p_ℓ, p_α)(ℓ)`, the motor power per unit leg force and unit `ℓ̇`, `α̇`.
struct RadialPower<'a>(&'a Leg);

impl InnerMap<1, 2> for RadialPower<'_> {
    fn eval<E: Scalar>(&self, [length]: [E; 1]) -> [E; 2] {
        let s = self.0.radial_statics(length);
        [s.per_length_rate, s.per_angle_rate]
    }
}

/// `|Γ/F|²(ℓ, r)`: [`RadialTorqueSquared`] with the ratio an input.
struct RadialTorqueSquaredInRatio<'a>(&'a Leg);

impl InnerMap<2, 1> for RadialTorqueSquaredInRatio<'_> {
    fn eval<E: Scalar>(&self, [length, ratio]: [E; 2]) -> [E; 1] {
        let [g0, g1] = self.0.radial_torques_with(Links::of_ratio(ratio), length);
        [g0 * g0 + g1 * g1]
    }
}

/// `(p_ℓ, p_α)(ℓ, r)`: [`RadialPower`] with the ratio an input.
struct RadialPowerInRatio<'a>(&'a Leg);

impl InnerMap<2, 2> for RadialPowerInRatio<'_> {
    fn eval<E: Scalar>(&self, [length, ratio]: [E; 2]) -> [E; 2] {
        let s = self.0.radial_statics_with(Links::of_ratio(ratio), length);
        [s.per_length_rate, s.per_angle_rate]
    }
}
