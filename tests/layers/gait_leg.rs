//! Leg kinematics and statics (paper Section III-C) against independent references: the leg
//! vector of the biped state, closed-form torques for a radial force, the virtual-work identity
//! (eq 20), and central finite differences for every derivative.

use nalgebra::{Const, U1};
use num_dual::{Dual2SVec64, DualSVec64};
use stride::ad::{Scalar, smooth_abs};
use stride::gait::{Biped, CostKind, DEFAULT_EPS_ACOS, Leg, LegError, LegKind, VirtualLeg};

/// The three geometries whose kinematics are consistent (eq 13 corrected).
const CONSISTENT: [LegKind; 3] = [LegKind::Serial, LegKind::Parallel, LegKind::Symmetric];
const RATIOS: [f64; 3] = [1.0, 2.0, 4.0];

/// `ε_acos` at which the smoothing is below rounding in the working range: the smoothed `cos⁻¹`
/// is off by ≈ ε²/(4δ)/√(2δ) at distance δ from ±1 (`stride::ad::smooth_acos`), and the
/// arguments of eqs (17)–(19) stay ≥ δ = 2.4e-3 away from ±1 for ℓ ≤ 0.99, r ≤ 4; with ε = 1e-9
/// that is ≤ 2e-15. The identities of the exact kinematics are tested with this leg; the
/// default ε = 1e-4 is tested separately against the same estimate.
const EXACT_EPS_ACOS: f64 = 1e-9;

fn leg(kind: LegKind, r: f64) -> Leg {
    Leg::new(kind, r).unwrap()
}

fn exact_leg(kind: LegKind, r: f64) -> Leg {
    leg(kind, r).with_eps_acos(EXACT_EPS_ACOS).unwrap()
}

/// splitmix64: a deterministic uniform generator, so every run checks the same states.
struct Rng(u64);

impl Rng {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        lo + (hi - lo) * (z >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A stance state (X, Y, Ẋ, Ẏ) with ℓ ∈ [0.8, lmax], α ∈ [−0.5, 0.5] and walking-like
    /// velocities, and a force F ∈ [0, 3].
    fn stance(&mut self, lmax: f64) -> ([f64; 4], f64) {
        let (l, a) = (self.uniform(0.8, lmax), self.uniform(-0.5, 0.5));
        let state = [
            -l * a.sin(),
            l * a.cos(),
            self.uniform(0.2, 1.5),
            self.uniform(-0.8, 0.8),
        ];
        (state, self.uniform(0.0, 3.0))
    }
}

/// The (ℓ, α) grid of the working range, away from full extension.
fn working_grid() -> impl Iterator<Item = (f64, f64)> {
    let lengths = [0.8, 0.85, 0.9, 0.95, 0.97, 0.99];
    let angles = [-0.5, -0.3, -0.1, 0.0, 0.2, 0.4, 0.5];
    lengths
        .into_iter()
        .flat_map(move |l| angles.into_iter().map(move |a| (l, a)))
}

/// The leg vector g = ℓ (sin α, −cos α), written out independently of the library.
fn leg_vector(l: f64, a: f64) -> [f64; 2] {
    [l * a.sin(), -l * a.cos()]
}

fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// Cosines of the triangle angles φ_ℓ, φ_ℓ1, φ_ℓ2 (eqs 17–19) and the distance of the
/// nearest one to ±1.
fn triangle_cosines(leg: &Leg, l: f64) -> ([f64; 3], f64) {
    let (l1, l2) = (leg.l1(), leg.l2());
    let c = [
        (l1 * l1 + l2 * l2 - l * l) / (2.0 * l1 * l2),
        (l * l + l2 * l2 - l1 * l1) / (2.0 * l2 * l),
        (l * l + l1 * l1 - l2 * l2) / (2.0 * l1 * l),
    ];
    let delta = c
        .iter()
        .map(|c| 1.0 - c.abs())
        .fold(f64::INFINITY, f64::min);
    (c, delta)
}

#[test]
fn kinds_parse_by_name_and_bad_data_is_an_error() {
    for kind in LegKind::ALL {
        assert_eq!(kind.name().parse::<LegKind>(), Ok(kind));
        assert_eq!(kind.to_string(), kind.name());
    }
    let names: Vec<_> = LegKind::ALL.iter().map(|k| k.name()).collect();
    assert_eq!(
        names,
        ["serial", "parallel", "parallel-as-printed", "symmetric"]
    );
    let err = "five-bar".parse::<LegKind>().unwrap_err();
    assert_eq!(err, LegError::UnknownKind("five-bar".into()));
    let message = err.to_string();
    assert!(message.contains("`five-bar`"), "{message}");
    for name in names {
        assert!(message.contains(name), "{message} lacks {name}");
    }

    for r in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            Leg::new(LegKind::Serial, r),
            Err(LegError::InvalidRatio(_))
        ));
    }
    for e in [0.0, -1e-4, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            leg(LegKind::Symmetric, 2.0).with_eps_acos(e),
            Err(LegError::InvalidEpsAcos(_))
        ));
    }
    for r in [0.5, 1.0, 2.0, 4.0] {
        let leg = leg(LegKind::Parallel, r);
        assert_eq!((leg.kind(), leg.ratio()), (LegKind::Parallel, r));
        assert_eq!(leg.eps_acos(), DEFAULT_EPS_ACOS);
        assert!((leg.l1() + leg.l2() - 1.0).abs() <= 1e-16);
        assert!((leg.l2() / leg.l1() - r).abs() <= 4e-16 * r);
    }
}

#[test]
fn forward_of_inverse_is_the_leg_vector() {
    let mut worst: f64 = 0.0;
    for kind in CONSISTENT {
        for r in RATIOS {
            let leg = exact_leg(kind, r);
            for (l, a) in working_grid() {
                let foot = leg.forward(leg.inverse(l, a));
                let err = dist(foot, leg_vector(l, a));
                assert!(err <= 1e-12, "{kind} r={r} ℓ={l} α={a}: off by {err:e}");
                worst = worst.max(err);
            }
        }
    }
    eprintln!("FK(IK) max error (ε_acos = {EXACT_EPS_ACOS:e}): {worst:e}");
}

#[test]
fn printed_parallel_foot_points_off_by_phi_l2() {
    for r in RATIOS {
        let leg = exact_leg(LegKind::ParallelAsPrinted, r);
        let mut worst_miss: f64 = 0.0;
        for (l, a) in working_grid() {
            let g = leg_vector(l, a);
            let foot = leg.forward(leg.inverse(l, a));
            // The printed foot is the leg vector rotated by φ_ℓ2 (eq 19, here with std acos).
            let phi_l2 = triangle_cosines(&leg, l).0[2].acos();
            let turn = (g[0] * foot[1] - g[1] * foot[0]).atan2(g[0] * foot[0] + g[1] * foot[1]);
            assert!((turn - phi_l2).abs() <= 1e-12, "r={r} ℓ={l}");
            assert!((foot[0].hypot(foot[1]) - l).abs() <= 1e-12, "r={r} ℓ={l}");
            worst_miss = worst_miss.max(dist(foot, g));
        }
        assert!(
            worst_miss > 0.1,
            "r={r}: printed eq 13 misses by {worst_miss}"
        );
    }
}

/// With the default ε_acos = 1e-4 the smoothed cos⁻¹ moves the foot off the leg vector by the
/// smoothing error, not by more: the error is bounded by the estimate ε²/δ^{3/2} of the smooth
/// clamp (δ the distance of the nearest triangle cosine to ±1), and it is not below rounding.
#[test]
fn default_smoothing_moves_the_foot_by_the_smoothing_error_only() {
    let e = DEFAULT_EPS_ACOS;
    let mut worst_ratio: f64 = 0.0;
    let mut worst: f64 = 0.0;
    for kind in CONSISTENT {
        for r in RATIOS {
            let leg = leg(kind, r);
            for (l, a) in working_grid() {
                let err = dist(leg.forward(leg.inverse(l, a)), leg_vector(l, a));
                let delta = triangle_cosines(&leg, l).1;
                let estimate = e * e / delta.powf(1.5);
                assert!(
                    err <= estimate,
                    "{kind} r={r} ℓ={l}: {err:e} > {estimate:e}"
                );
                worst_ratio = worst_ratio.max(err / estimate);
                worst = worst.max(err);
            }
        }
    }
    assert!(
        worst > 1e-9,
        "the smoothing error {worst:e} should be visible"
    );
    eprintln!("FK(IK) max error (ε_acos = {e:e}): {worst:e}, at most {worst_ratio:.3} × ε²/δ^1.5");

    // Virtual work: F_vecᵀ d/dt of that error. Its ℓ-derivative is ≈ ε²/δ^{5/2}·|dc/dℓ|
    // (|dc/dℓ| ≤ ℓ/(ℓ1 ℓ2) for the knee cosine, the steepest), its α-derivative rotates the error.
    let mut rng = Rng(7);
    let (mut worst, mut worst_ratio): (f64, f64) = (0.0, 0.0);
    for kind in CONSISTENT {
        for r in RATIOS {
            let leg = leg(kind, r);
            for _ in 0..200 {
                let (x, f) = rng.stance(0.99);
                let l = x[0].hypot(x[1]);
                let l_dot = (x[0] * x[2] + x[1] * x[3]) / l;
                let err = (leg.torques_and_speeds(x, f).power() - f * l_dot).abs();
                let a_dot = (x[0] * x[3] - x[1] * x[2]) / (l * l);
                let delta = triangle_cosines(&leg, l).1;
                let slope = l / (leg.l1() * leg.l2());
                let estimate = f
                    * e
                    * e
                    * (l_dot.abs() * slope / delta.powf(2.5) + a_dot.abs() / delta.powf(1.5));
                assert!(
                    err <= estimate,
                    "{kind} r={r} {x:?}: {err:e} > {estimate:e}"
                );
                worst_ratio = worst_ratio.max(err / estimate);
                worst = worst.max(err);
            }
        }
    }
    eprintln!("|ΓᵀΘ̇ − F ℓ̇| max (ε_acos = {e:e}): {worst:e}, at most {worst_ratio:.3} × estimate");
}

#[test]
fn full_extension_stays_finite() {
    for kind in LegKind::ALL {
        for r in [1.0, 2.0, 4.0] {
            let leg = leg(kind, r);
            for l in [1.0, 1.0 + 1e-9, 1.02f64] {
                for a in [-0.4, 0.0, 0.3f64] {
                    let x = [-l * a.sin(), l * a.cos(), 0.9, -0.3, 2.5];
                    let s = leg.torques_and_speeds([x[0], x[1], x[2], x[3]], x[4]);
                    let values: Vec<f64> = [s.angles, s.speeds, s.torques].concat();
                    assert!(
                        values.iter().all(|v| v.is_finite()),
                        "{kind} r={r} ℓ={l}: {s:?}"
                    );
                    let (_, grad) = Cost::Power.gradient(&leg, x);
                    let (_, _, hess) = Cost::TorqueSquared.hessian(&leg, x);
                    assert!(grad.iter().all(|v| v.is_finite()), "{kind} r={r} ℓ={l}");
                    assert!(
                        hess.iter().flatten().all(|v| v.is_finite()),
                        "{kind} r={r} ℓ={l}"
                    );
                }
            }
        }
    }
}

#[test]
fn virtual_work_gives_the_leg_power() {
    let mut rng = Rng(1);
    let mut worst: f64 = 0.0;
    for kind in CONSISTENT {
        for r in RATIOS {
            let leg = exact_leg(kind, r);
            for _ in 0..200 {
                let (x, f) = rng.stance(0.99);
                let s = leg.torques_and_speeds(x, f);
                let l = x[0].hypot(x[1]);
                let l_dot = (x[0] * x[2] + x[1] * x[3]) / l;
                let err = (s.power() - f * l_dot).abs();
                assert!(err <= 1e-10, "{kind} r={r} {x:?}: {err:e}");
                worst = worst.max(err);
            }
        }
    }
    eprintln!("|ΓᵀΘ̇ − F ℓ̇| max (ε_acos = {EXACT_EPS_ACOS:e}): {worst:e}");
}

#[test]
fn virtual_work_fails_for_the_printed_parallel_leg() {
    let mut rng = Rng(2);
    for r in RATIOS {
        let leg = exact_leg(LegKind::ParallelAsPrinted, r);
        let worst = (0..200)
            .map(|_| {
                let (x, f) = rng.stance(0.99);
                let l_dot = (x[0] * x[2] + x[1] * x[3]) / x[0].hypot(x[1]);
                (leg.torques_and_speeds(x, f).power() - f * l_dot).abs()
            })
            .fold(0.0, f64::max);
        assert!(worst > 1e-3, "r={r}: printed eq 13 off by only {worst:e}");
        eprintln!("parallel-as-printed r={r}: max |ΓᵀΘ̇ − F ℓ̇| = {worst:.3}");
    }
}

#[test]
fn radial_force_torques_have_the_closed_forms() {
    let mut rng = Rng(3);
    let (mut worst_hip, mut worst_ratio): (f64, f64) = (0.0, 0.0);
    for r in RATIOS {
        let serial = exact_leg(LegKind::Serial, r);
        let parallel = exact_leg(LegKind::Parallel, r);
        let symmetric = exact_leg(LegKind::Symmetric, r);
        let (l1, l2) = (serial.l1(), serial.l2());
        let (mut sym_ratio_lo, mut sym_ratio_hi) = (f64::INFINITY, 0.0f64);
        for _ in 0..200 {
            let (x, f) = rng.stance(0.99);
            let l = x[0].hypot(x[1]);
            let [c_knee, _, c_hip] = triangle_cosines(&serial, l).0;
            let sin_knee = (1.0 - c_knee * c_knee).sqrt();

            // Serial: the hip sees no torque, the knee F ℓ1 ℓ2 sin φ_ℓ / ℓ.
            let s = serial.torques_and_speeds(x, f).torques;
            let knee = f * l1 * l2 * sin_knee / l;
            assert!(s[0].abs() <= 1e-12, "serial hip r={r} {x:?}: {:e}", s[0]);
            assert!((s[1] - knee).abs() <= 1e-12, "serial knee r={r} {x:?}");
            worst_hip = worst_hip.max(s[0].abs());
            let serial_sq = s[0] * s[0] + s[1] * s[1];

            // Parallel: both motors carry the serial knee torque, with opposite signs.
            let p = parallel.torques_and_speeds(x, f).torques;
            assert!((p[0] + knee).abs() <= 1e-12 && (p[1] - knee).abs() <= 1e-12);
            let parallel_sq = p[0] * p[0] + p[1] * p[1];
            let rel = (parallel_sq - 2.0 * serial_sq).abs() / serial_sq.max(1e-300);
            assert!(rel <= 1e-12 || serial_sq < 1e-300, "r={r} {x:?}: {rel:e}");
            worst_ratio = worst_ratio.max(rel);

            // Symmetric: g = ρ(α2) e(α1), so Γ = ±½ F ρ'(α2) at α2 = φ_ℓ2.
            let (sa, ca) = (1.0 - c_hip * c_hip).sqrt().atan2(c_hip).sin_cos();
            let root = (l2 * l2 - l1 * l1 * sa * sa).sqrt();
            let rho_prime = -l1 * sa - l1 * l1 * sa * ca / root;
            let y = symmetric.torques_and_speeds(x, f).torques;
            assert!((y[0] - 0.5 * f * rho_prime).abs() <= 1e-12, "r={r} {x:?}");
            assert!((y[1] + 0.5 * f * rho_prime).abs() <= 1e-12, "r={r} {x:?}");
            let symmetric_sq = y[0] * y[0] + y[1] * y[1];
            if r == 1.0 {
                let rel = (symmetric_sq - 2.0 * serial_sq).abs() / serial_sq.max(1e-300);
                assert!(rel <= 1e-12 || serial_sq < 1e-300, "{x:?}: {rel:e}");
                worst_ratio = worst_ratio.max(rel);
            }
            if f > 0.1 {
                sym_ratio_lo = sym_ratio_lo.min(symmetric_sq / serial_sq);
                sym_ratio_hi = sym_ratio_hi.max(symmetric_sq / serial_sq);
            }
        }
        if r != 1.0 {
            // Away from r = 1 the factor 2 is not an identity (so the check above can fail).
            assert!(sym_ratio_hi - sym_ratio_lo > 1e-2, "r={r}");
        }
        eprintln!("r={r}: symmetric/serial ΓᵀΓ in [{sym_ratio_lo:.4}, {sym_ratio_hi:.4}]");
    }
    eprintln!("serial |Γ1| max {worst_hip:e}; ΓᵀΓ = 2× serial max rel. error {worst_ratio:e}");
}

/// Central differences of `g` with h = 1e-6: truncation h²/6·|g'''| ≤ 2e-13 (|g'''| ≤ ℓ1 + ℓ2
/// = 1 for the serial and parallel legs, a few for the symmetric one) and rounding
/// ≈ 1e-16/h = 1e-10, so 1e-8 leaves a factor 100.
#[test]
fn jacobian_matches_central_differences() {
    let h = 1e-6;
    let mut rng = Rng(4);
    let mut worst: f64 = 0.0;
    for kind in LegKind::ALL {
        for r in RATIOS {
            let leg = leg(kind, r);
            for _ in 0..50 {
                let q = leg.inverse(rng.uniform(0.8, 0.99), rng.uniform(-0.5, 0.5));
                let j = leg.jacobian(q);
                for col in 0..2 {
                    let (mut qp, mut qm) = (q, q);
                    qp[col] += h;
                    qm[col] -= h;
                    let (gp, gm) = (leg.forward(qp), leg.forward(qm));
                    for row in 0..2 {
                        let fd = (gp[row] - gm[row]) / (2.0 * h);
                        let err = (j[row][col] - fd).abs();
                        assert!(err <= 1e-8, "{kind} r={r} q={q:?} J[{row}][{col}]: {err:e}");
                        worst = worst.max(err);
                    }
                }
            }
        }
    }
    eprintln!("J vs central FD max error: {worst:e}");
}

/// The two cost integrands of the paper, for any scalar.
#[derive(Clone, Copy, Debug)]
enum Cost {
    /// ΓᵀΓ, eq (5).
    TorqueSquared,
    /// Γᵀ Θ̇, eq (4).
    Power,
}

impl Cost {
    /// The integrand at the state x = (X, Y, Ẋ, Ẏ, F).
    fn eval<D: Scalar>(self, leg: &Leg, x: [D; 5]) -> D {
        let s = leg.torques_and_speeds([x[0], x[1], x[2], x[3]], x[4]);
        match self {
            Cost::TorqueSquared => s.torque_squared(),
            Cost::Power => s.power(),
        }
    }

    /// Value and gradient by an outer `DualSVec64<5>`.
    fn gradient(self, leg: &Leg, x: [f64; 5]) -> (f64, [f64; 5]) {
        let xd = std::array::from_fn(|i| DualSVec64::<5>::from_re(x[i]).derivative(i));
        let y = self.eval(leg, xd);
        let g = y.eps.unwrap_generic(Const::<5>, U1);
        (y.re, std::array::from_fn(|i| g[i]))
    }

    /// Value, gradient and Hessian by an outer `Dual2SVec64<5>`.
    fn hessian(self, leg: &Leg, x: [f64; 5]) -> (f64, [f64; 5], [[f64; 5]; 5]) {
        let xd = std::array::from_fn(|i| Dual2SVec64::<5>::from_re(x[i]).derivative(i));
        let y = self.eval(leg, xd);
        let g = y.v1.unwrap_generic(U1, Const::<5>);
        let h = y.v2.unwrap_generic(Const::<5>, Const::<5>);
        (
            y.re,
            std::array::from_fn(|i| g[i]),
            std::array::from_fn(|i| std::array::from_fn(|j| h[(i, j)])),
        )
    }
}

/// Outer derivatives flow through the nested Jacobian and the chain rule: gradients of ΓᵀΓ and
/// Γᵀ Θ̇ with respect to (X, Y, Ẋ, Ẏ, F) by an outer dual against central differences
/// (h = 1e-6), and their Hessians against central differences of the AD gradient. The leg uses
/// the default ε_acos = 1e-4 (the derivatives are those of what is actually evaluated) and
/// ℓ ≤ 0.95, where the third derivatives of the smoothed cos⁻¹ stay ≲ 1e5: truncation
/// h²/6·|f'''| ≲ 2e-8, rounding ≈ 1e-16·|f|/h ≲ 1e-9; tolerance 2e-7·max(1, |∂f|).
#[test]
fn outer_derivatives_match_central_differences() {
    let h = 1e-6;
    let mut rng = Rng(5);
    let (mut worst_g, mut worst_h): (f64, f64) = (0.0, 0.0);
    for kind in LegKind::ALL {
        for r in RATIOS {
            let leg = leg(kind, r);
            for _ in 0..20 {
                let (s, f) = rng.stance(0.95);
                let x = [s[0], s[1], s[2], s[3], f];
                for cost in [Cost::TorqueSquared, Cost::Power] {
                    let v0 = cost.eval(&leg, x);
                    let (v, grad) = cost.gradient(&leg, x);
                    let (v2, grad2, hess) = cost.hessian(&leg, x);
                    assert!((v - v0).abs() <= 1e-15 * v0.abs().max(1.0));
                    assert!((v2 - v0).abs() <= 1e-15 * v0.abs().max(1.0));
                    for i in 0..5 {
                        let (mut xp, mut xm) = (x, x);
                        xp[i] += h;
                        xm[i] -= h;
                        let fd = (cost.eval(&leg, xp) - cost.eval(&leg, xm)) / (2.0 * h);
                        let err = (grad[i] - fd).abs() / grad[i].abs().max(1.0);
                        assert!(err <= 2e-7, "{kind} r={r} {cost:?} ∂x{i} at {x:?}: {err:e}");
                        assert!((grad2[i] - grad[i]).abs() <= 1e-13 * grad[i].abs().max(1.0));
                        worst_g = worst_g.max(err);

                        let (gp, gm) = (cost.gradient(&leg, xp).1, cost.gradient(&leg, xm).1);
                        for j in 0..5 {
                            let fd = (gp[j] - gm[j]) / (2.0 * h);
                            let err = (hess[i][j] - fd).abs() / hess[i][j].abs().max(1.0);
                            assert!(err <= 2e-7, "{kind} r={r} {cost:?} ∂x{i}∂x{j}: {err:e}");
                            worst_h = worst_h.max(err);
                        }
                    }
                }
            }
        }
    }
    eprintln!("outer gradient vs FD max rel. error {worst_g:e}, Hessian vs FD {worst_h:e}");
}

#[test]
fn virtual_leg_of_the_body_state() {
    // Independent reference: ℓ̇ = (X Ẋ + Y Ẏ)/ℓ, α̇ = (X Ẏ − Y Ẋ)/ℓ².
    let mut rng = Rng(6);
    for _ in 0..100 {
        let (x, _) = rng.stance(0.99);
        let v = VirtualLeg::from_body_state(x);
        let l2 = x[0] * x[0] + x[1] * x[1];
        assert!((v.length - l2.sqrt()).abs() <= 1e-15);
        assert!((v.length_rate - (x[0] * x[2] + x[1] * x[3]) / l2.sqrt()).abs() <= 1e-14);
        assert!((v.angle_rate - (x[0] * x[3] - x[1] * x[2]) / l2).abs() <= 1e-14);
        // The foot relative to the body is −(X, Y), and the leg pushes the ground along it.
        assert!(dist(v.vector(), [-x[0], -x[1]]) <= 1e-15);
        let fv = v.force_vector(2.0);
        assert!(dist(fv, [-2.0 * x[0] / v.length, -2.0 * x[1] / v.length]) <= 1e-15);
    }
    // α > 0 when the foot is ahead of the body.
    let v = VirtualLeg::from_body_state([-0.3, 0.9, 1.0, 0.0]);
    assert!((v.angle - 0.3f64.atan2(0.9)).abs() <= 1e-16 && v.angle_rate < 0.0);
}

/// The statics at the leg length alone (rotation equivariance) give the full statics' torques
/// and power at every leg angle, including the printed parallel leg, for which the power is
/// not `F ℓ̇`.
#[test]
fn radial_statics_match_full_statics_at_every_angle() {
    for kind in LegKind::ALL {
        for r in [1.0, 2.0, 4.0] {
            let leg = Leg::new(kind, r).unwrap();
            for (x, y, vx, vy, f) in [
                (-0.2f64, 0.97f64, 0.6, -0.1, 2.5f64),
                (0.05, 0.9, 0.8, 0.2, 0.7),
                (0.3, 0.85, 0.5, 0.3, 1.2),
                (0.6, 0.79, 0.4, -0.5, 0.9),
            ] {
                let full = leg.torques_and_speeds([x, y, vx, vy], f);
                let v = VirtualLeg::from_body_state([x, y, vx, vy]);
                let radial = leg.radial_statics(v.length);
                for k in 0..2 {
                    let t = radial.torques[k] * f;
                    assert!(
                        (t - full.torques[k]).abs() <= 1e-14 * (1.0 + t.abs()),
                        "{kind:?} r = {r}: Γ{k} {t} vs {}",
                        full.torques[k]
                    );
                }
                let power = f
                    * (radial.per_length_rate * v.length_rate
                        + radial.per_angle_rate * v.angle_rate);
                assert!(
                    (power - full.power()).abs() <= 1e-14 * (1.0 + power.abs()),
                    "{kind:?} r = {r}: power {power} vs {}",
                    full.power()
                );
            }
        }
    }
}

/// The biped's cost integrands, which take the leg's derivatives in a two-variable dual and
/// carry them into the caller's scalar (`stride::ad::taylor`), equal the direct evaluation of
/// eqs (4) and (5) through the full statics: values, gradients and Hessians with respect to
/// (X, Y, Ẋ, Ẏ, F), to rounding.
#[test]
fn biped_integrands_match_direct_statics_with_derivatives() {
    let mut rng = Rng(9);
    for kind in LegKind::ALL {
        for r in RATIOS {
            let leg = leg(kind, r);
            for cost in [CostKind::Tcot, CostKind::Mcot] {
                let biped = Biped::new(leg, cost);
                let direct = |x: [Dual2SVec64<5>; 5]| {
                    let s = leg.torques_and_speeds([x[0], x[1], x[2], x[3]], x[4]);
                    match cost {
                        CostKind::Tcot => s.torque_squared(),
                        _ => smooth_abs(s.power(), biped.eps_abs),
                    }
                };
                for _ in 0..10 {
                    let (s, f) = rng.stance(0.97);
                    let x = [s[0], s[1], s[2], s[3], f];
                    let xd = std::array::from_fn(|i| Dual2SVec64::<5>::from_re(x[i]).derivative(i));
                    let ours = biped.integrand([xd[0], xd[1], xd[2], xd[3]], xd[4]);
                    let reference = direct(xd);
                    let scale = 1.0 + reference.re.abs();
                    assert!((ours.re - reference.re).abs() <= 1e-13 * scale);
                    let (g, gr) = (
                        ours.v1.unwrap_generic(U1, Const::<5>),
                        reference.v1.unwrap_generic(U1, Const::<5>),
                    );
                    let (h, hr) = (
                        ours.v2.unwrap_generic(Const::<5>, Const::<5>),
                        reference.v2.unwrap_generic(Const::<5>, Const::<5>),
                    );
                    let gscale = 1.0 + gr.amax();
                    let hscale = 1.0 + hr.amax();
                    assert!(
                        (g - gr).amax() <= 1e-12 * gscale,
                        "{kind} r={r} {cost}: ∇ {g} vs {gr}"
                    );
                    assert!(
                        (h - hr).amax() <= 1e-11 * hscale,
                        "{kind} r={r} {cost}: ∇² {h} vs {hr}"
                    );
                    let plain = biped.integrand(s, f);
                    assert!((plain - reference.re).abs() <= 1e-13 * scale);
                }
            }
        }
    }
}

/// The cost integrands with the link ratio as a differentiated input
/// (`Biped::integrand_at_ratio`, what the sensitivity of an optimum to r evaluates): at the
/// leg's own ratio the value is the constant leg's to rounding, and the derivatives in
/// (X, Y, Ẋ, Ẏ, F, r), taken in one `Dual2SVec64<6>`, match central differences of the
/// constant-ratio integrand — first derivatives in r directly, the Hessian's r column from
/// the gradient at r ± h.
#[test]
fn integrands_differentiate_in_the_link_ratio() {
    let h = 1e-6;
    let mut rng = Rng(11);
    let mut worst: f64 = 0.0;
    let at_ratio = |biped: &Biped, x: [f64; 5], r: f64| {
        let d: [Dual2SVec64<6>; 6] = std::array::from_fn(|i| {
            Dual2SVec64::from_re([x[0], x[1], x[2], x[3], x[4], r][i]).derivative(i)
        });
        let y = biped.integrand_at_ratio([d[0], d[1], d[2], d[3]], d[4], d[5]);
        let grad = y.v1.unwrap_generic(Const::<1>, Const::<6>);
        let hess = y.v2.unwrap_generic(Const::<6>, Const::<6>);
        (y.re, grad, hess)
    };
    for kind in LegKind::ALL {
        for r in RATIOS {
            for cost in [CostKind::Tcot, CostKind::Mcot] {
                let biped = |r: f64| Biped::new(leg(kind, r), cost);
                for _ in 0..10 {
                    let (s, f) = rng.stance(0.95);
                    let x = [s[0], s[1], s[2], s[3], f];
                    let plain = biped(r).integrand(s, f);
                    let (value, grad, hess) = at_ratio(&biped(r), x, r);
                    assert!((value - plain).abs() <= 1e-15 * plain.abs().max(1.0));
                    let fd =
                        (biped(r + h).integrand(s, f) - biped(r - h).integrand(s, f)) / (2.0 * h);
                    let scale = grad[5].abs().max(1.0);
                    let err = (grad[5] - fd).abs() / scale;
                    assert!(
                        err <= 2e-7,
                        "{kind} r={r} {cost} ∂r at {x:?}: {} vs {fd}",
                        grad[5]
                    );
                    worst = worst.max(err);
                    let (gp, gm) = (
                        at_ratio(&biped(r + h), x, r + h).1,
                        at_ratio(&biped(r - h), x, r - h).1,
                    );
                    for i in 0..6 {
                        let fd = (gp[i] - gm[i]) / (2.0 * h);
                        let err = (hess[(i, 5)] - fd).abs() / hess[(i, 5)].abs().max(1.0);
                        assert!(
                            err <= 2e-7,
                            "{kind} r={r} {cost} ∂{i}∂r: {} vs {fd}",
                            hess[(i, 5)]
                        );
                        worst = worst.max(err);
                    }
                }
            }
        }
    }
    eprintln!("ratio derivatives vs FD max rel. error {worst:e}");
}
