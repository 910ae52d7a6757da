//! Leg kinematics and statics (paper Section III-C, eqs 6–22).
//!
//! A [`Leg`] is one of the paper's geometries ([`LegKind`]) with link ratio `r = ℓ2/ℓ1` and
//! links `ℓ1 = 1/(1+r)`, `ℓ2 = r/(1+r)` (so `ℓ1 + ℓ2 = L_max = 1`). It provides
//!
//! * the forward kinematics `g(q)`, `q = (θ1, θ2)`, eqs (6)–(10): [`Leg::forward`];
//! * the inverse map `(ℓ, α) → q`, eqs (11)–(19): [`Leg::inverse`];
//! * the Jacobian `J = ∂g/∂q`, by nested forward-mode AD: [`Leg::jacobian`];
//! * the torques `Γ = Jᵀ F_vec`, eq (22): [`Leg::torques`];
//! * the joint speeds `Θ̇ = (∂q/∂(ℓ, α)) (ℓ̇, α̇)`, by AD through the inverse map:
//!   [`Leg::joint_angles_and_speeds`];
//! * all of it from the biped state `(X, Y, Ẋ, Ẏ)` and the leg force `F`:
//!   [`Leg::torques_and_speeds`], returning a [`LegState`] with the mechanical power `Γᵀ Θ̇`
//!   (eq 4) and `ΓᵀΓ` (eq 5);
//! * the same statics reduced to functions of the leg length alone, by the geometries'
//!   rotation equivariance: [`Leg::radial_statics`], what the cost integrands evaluate.
//!
//! # Conventions
//!
//! * **Body and foot** (eq 2): the foot is at the origin and the body at `(X, Y)`, `Y > 0`.
//!   The kinematic maps describe the foot relative to the body (the hip), `g = −(X, Y)`.
//! * **Virtual leg** ([`VirtualLeg`]): length `ℓ = |g| = √(X² + Y²)` and angle
//!   `α = atan2(−X, Y)` measured from the downward vertical, positive when the foot is ahead of
//!   the body (`X < 0`, i.e. early in a step that moves in `+x`). Equivalently
//!   `g = ℓ (sin α, −cos α) = ℓ R(α − π/2) e₁`: the polar angle of `g` is `α − π/2`. This is the
//!   convention under which eqs (11), (15) and the corrected eq (13) all put the foot on the
//!   virtual leg — each of them is "polar angle of `g` = `α − π/2`" plus the angle between the
//!   virtual leg and the link that the rotation `R(θ1)` or `R(α1)` of eqs (6)–(8) refers to.
//! * **Triangle angles** (eqs 17–19): in the triangle with sides `ℓ1`, `ℓ2`, `ℓ`, `φ_ℓ` is the
//!   angle between the two links (opposite `ℓ`), `φ_ℓ1` the angle between `ℓ2` and the virtual
//!   leg (opposite `ℓ1`), `φ_ℓ2` the angle between `ℓ1` and the virtual leg (opposite `ℓ2`);
//!   `φ_ℓ + φ_ℓ1 + φ_ℓ2 = π`. Every `cos⁻¹` is [`smooth_acos`](crate::ad::smooth_acos) with
//!   `e = ε_acos` ([`DEFAULT_EPS_ACOS`]), so the maps stay finite and twice differentiable at
//!   and beyond full extension `ℓ = ℓ1 + ℓ2`.
//! * **Force** (eqs 2, 20–22): `F ≥ 0` is a compressive leg force: it pushes the body away from
//!   the foot, `(Ẍ, Ÿ + 1) = F (X, Y)/ℓ`. The force vector in eq (22) is the force the leg
//!   exerts on the ground at the foot, `F_vec = F g/ℓ` (from the hip towards the foot; the ground
//!   pushes back on the body with `−F_vec`). With this sign `Γ = Jᵀ F_vec` are the motor torques
//!   that hold the load, and `Γᵀ Θ̇ = F_vecᵀ J q̇ = F_vecᵀ ġ = F ℓ̇` (eq 20) is the mechanical
//!   power the motors deliver: positive when the compressed leg extends.
//!
//! # Erratum, eq (13)
//!
//! Eq (7) puts the link `ℓ1` at the absolute angle `θ2 = α1 − α2` and `ℓ2` at `θ1 = α1 + α2`,
//! so the polar angle of `g` is `θ2 + φ_ℓ2 = α1 + ½(φ_ℓ2 − φ_ℓ1)` (with eq 14,
//! `2α2 = φ_ℓ1 + φ_ℓ2 = π − φ_ℓ`). Setting it to `α − π/2` gives
//! `α1 = α − ½(π + φ_ℓ2 − φ_ℓ1)` ([`LegKind::Parallel`]). The printed
//! `α1 = α − ½(π − φ_ℓ2 − φ_ℓ1)` is larger by `φ_ℓ2`, so its foot points off the virtual leg
//! by `φ_ℓ2` and the virtual-work identity fails; it is kept as
//! [`LegKind::ParallelAsPrinted`] to examine the paper's own parallel-leg numbers.

mod kind;
mod kinematics;
mod links;
mod statics;
mod virtual_leg;

pub use kind::LegKind;
pub use statics::{LegState, RadialStatics};
pub use virtual_leg::VirtualLeg;

use thiserror::Error;

/// Default smoothing `ε_acos` of the `cos⁻¹` in eqs (17)–(19) (DESIGN: smooth clamp, e = 1e-4).
pub const DEFAULT_EPS_ACOS: f64 = 1e-4;

/// Invalid leg data.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum LegError {
    /// A leg kind name that is not one of [`LegKind::ALL`].
    #[error("unknown leg kind `{0}`; valid kinds: {valid}", valid = LegKind::valid_names())]
    UnknownKind(String),
    /// The link ratio `r = ℓ2/ℓ1` is not a positive finite number.
    #[error("leg ratio r must be positive and finite, got {0}")]
    InvalidRatio(f64),
    /// The `cos⁻¹` smoothing `ε_acos` is not a positive finite number.
    #[error("leg eps_acos must be positive and finite, got {0}")]
    InvalidEpsAcos(f64),
}

/// One leg geometry with its link lengths, normalised to `ℓ1 + ℓ2 = L_max = 1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Leg {
    kind: LegKind,
    ratio: f64,
    l1: f64,
    l2: f64,
    eps_acos: f64,
}

impl Leg {
    /// A leg of the given kind and link ratio `r = ℓ2/ℓ1`: `ℓ1 = 1/(1+r)`, `ℓ2 = r/(1+r)`,
    /// smoothing `ε_acos =` [`DEFAULT_EPS_ACOS`].
    pub fn new(kind: LegKind, ratio: f64) -> Result<Self, LegError> {
        if !(ratio.is_finite() && ratio > 0.0) {
            return Err(LegError::InvalidRatio(ratio));
        }
        Ok(Self {
            kind,
            ratio,
            l1: 1.0 / (1.0 + ratio),
            l2: ratio / (1.0 + ratio),
            eps_acos: DEFAULT_EPS_ACOS,
        })
    }

    /// The same leg with the `cos⁻¹` smoothing `ε_acos` replaced (it must be positive and
    /// finite). The smoothed `cos⁻¹` differs from the exact one by `O(ε²/δ^{3/2})` at distance
    /// `δ` from ±1, so the identities of the exact kinematics (foot on the virtual leg, virtual
    /// work) hold to that order.
    pub fn with_eps_acos(self, eps_acos: f64) -> Result<Self, LegError> {
        if !(eps_acos.is_finite() && eps_acos > 0.0) {
            return Err(LegError::InvalidEpsAcos(eps_acos));
        }
        Ok(Self { eps_acos, ..self })
    }

    /// The geometry.
    pub fn kind(&self) -> LegKind {
        self.kind
    }

    /// The link ratio `r = ℓ2/ℓ1`.
    pub fn ratio(&self) -> f64 {
        self.ratio
    }

    /// The first link `ℓ1 = 1/(1+r)` (the thigh in eq 6, the hip-driven links in eq 8).
    pub fn l1(&self) -> f64 {
        self.l1
    }

    /// The second link `ℓ2 = r/(1+r)`.
    pub fn l2(&self) -> f64 {
        self.l2
    }

    /// The `cos⁻¹` smoothing `ε_acos`.
    pub fn eps_acos(&self) -> f64 {
        self.eps_acos
    }
}
