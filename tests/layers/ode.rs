//! Integration tests of `stride::ode`: DOP853 and RK4 against independent references
//! (closed forms, conserved quantities, the reference data of shared/reference/ode, the
//! variational equations on the same step sequence, and central finite differences).

use nalgebra::{Const, U1};
use num_dual::{Derivative, DualNum, DualSVec64, DualVec};
use stride::ad::Scalar;
use stride::ode::tableau::{self, B, B_K, BHH, C, ER};
use stride::ode::{Dop853, Integrator, OdeError, Options, Rk4, Stats};

// ---------------------------------------------------------------- helpers

fn seed<const N: usize>(re: f64, i: usize) -> DualSVec64<N> {
    DualVec::new(re, Derivative::derivative_generic(Const::<N>, U1, i))
}

fn konst<const N: usize>(re: f64) -> DualSVec64<N> {
    DualVec::new(re, Derivative::none())
}

fn tangent<const N: usize>(x: &DualSVec64<N>) -> [f64; N] {
    let v = x.eps.unwrap_generic(Const::<N>, U1);
    std::array::from_fn(|i| v[i])
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

fn dop(tol: f64) -> Dop853<f64> {
    Dop853::new(Options::with_tol(tol, tol))
}

/// Hairer's NFCN: 1 (f0) + 1 (HINIT) + 11 per attempted step + 1 (FSAL) per accepted step.
fn hairer_nfev(s: &Stats) -> usize {
    2 + 11 * s.nstep + s.naccept
}

// ---------------------------------------------------------------- tableau

#[test]
fn tableau_row_sums_and_quadrature_conditions() {
    // Each coefficient carries its f64 rounding (≤ 1.1e-16 relative), so the row sum can only
    // agree with c_i to 1e-15 relative to the size of its terms (row 9 has |a| up to 43).
    // The sum itself is formed accurately by a compensated (Neumaier) summation.
    let a = tableau::a_full();
    for i in 0..16 {
        let (mut s, mut comp, mut mag) = (0.0f64, 0.0f64, 0.0f64);
        for &v in &a[i] {
            let t = s + v;
            comp += if s.abs() >= v.abs() {
                (s - t) + v
            } else {
                (v - t) + s
            };
            s = t;
            mag += v.abs();
        }
        let s = s + comp;
        assert!(
            (s - C[i]).abs() <= 1e-15 * mag.max(1.0),
            "row {} sum {s} vs c = {}",
            i + 1,
            C[i]
        );
    }
    // b: Σ b_j c_j^(q-1) = 1/q for q = 1..8 (order 8 quadrature conditions)
    for q in 1..=8 {
        let s: f64 = B.iter().zip(B_K).map(|(b, j)| b * C[j].powi(q - 1)).sum();
        assert!((s - 1.0 / q as f64).abs() <= 1e-14, "q = {q}: {s}");
    }
    // 5th-order estimator and 3rd-order embedded weights
    let e: f64 = ER.iter().sum();
    assert!(e.abs() <= 1e-15, "Σ er = {e}");
    assert!((BHH.iter().sum::<f64>() - 1.0).abs() <= 1e-15);
    // FSAL row and c12 = c13 = 1 (ode_solvers has c12 = 0)
    assert_eq!(C[11], 1.0);
    assert_eq!(C[12], 1.0);
}

// ---------------------------------------------------------------- Arenstorf

const MU: f64 = 0.012277471;
const AR_Y0: [f64; 4] = [0.994, 0.0, 0.0, -2.0015851063790824];
const AR_T: f64 = 17.065216560157964;

/// Arenstorf orbit, Hairer–Nørsett–Wanner I, eq. (0.1) of Sec. II.0 (reference/ode/arenstorf.json).
fn arenstorf<D: Scalar>(_t: D, y: &[D], dy: &mut [D]) {
    let mup = 1.0 - MU;
    let d1 = ((y[0] + MU).powi(2) + y[1].powi(2)).powf(1.5);
    let d2 = ((y[0] - mup).powi(2) + y[1].powi(2)).powf(1.5);
    dy[0] = y[2];
    dy[1] = y[3];
    dy[2] = y[0] + y[3] * 2.0 - (y[0] + MU) * mup / d1 - (y[0] - mup) * MU / d2;
    dy[3] = y[1] - y[2] * 2.0 - y[1] * mup / d1 - y[1] * MU / d2;
}

#[test]
fn arenstorf_returns_with_hairer_step_counts() {
    // (tol, naccept, nreject, error figure) from notes/ode.md; the counts are reproduced exactly.
    for (tol, acc, rej, fig) in [
        (1e-6, 65, 22, 6.9e-3),
        (1e-9, 136, 49, 7.3e-6),
        (1e-12, 298, 59, 1e-9),
    ] {
        let mut y = AR_Y0;
        let st = dop(tol).integrate(arenstorf, 0.0, AR_T, &mut y).unwrap();
        let err = max_abs_diff(&y, &AR_Y0);
        assert_eq!((st.naccept, st.nreject), (acc, rej), "tol {tol:e}: {st}");
        assert_eq!(st.nfev, hairer_nfev(&st));
        assert!(
            err > fig / 10.0 && err < fig * 10.0,
            "tol {tol:e}: error {err:e} vs {fig:e}"
        );
    }
}

#[test]
fn arenstorf_dual_same_steps_and_tangent_matches_fd() {
    let tol = 1e-12;
    for tend in [AR_T, AR_T / 2.0] {
        let mut yf = AR_Y0;
        let sf = dop(tol).integrate(arenstorf, 0.0, tend, &mut yf).unwrap();
        let mut yd: [DualSVec64<4>; 4] = std::array::from_fn(|i| seed(AR_Y0[i], i));
        let mut ode = Dop853::<DualSVec64<4>>::new(Options::with_tol(tol, tol));
        let sd = ode
            .integrate(arenstorf, konst(0.0), konst(tend), &mut yd)
            .unwrap();
        assert_eq!(sf, sd, "dual run must take the f64 run's steps");
        // Real parts are the f64 computation up to rounding: num-dual divides through the
        // reciprocal and forms powf(x, 1.5) as x^-1.5·x·x·x, so the last bits differ and the
        // flow amplifies them by its condition (max |∂y(T)/∂y0| = 2.2e6 over the full orbit,
        // 3.1e3 over the half orbit).
        let dre = max_abs_diff(&yd.map(|v| v.re), &yf);
        let cond = yd
            .iter()
            .flat_map(tangent)
            .fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(dre <= 1e-14 * cond, "T = {tend}: {dre:e} vs cond {cond:e}");
        if tend == AR_T {
            // FD over the full orbit is dominated by its nonlinearity (cond 2.2e6): check half.
            continue;
        }
        // central FD on the adaptive f64 solves, relative step 1e-7
        let mut worst = 0.0f64;
        for j in 0..4 {
            let d = 1e-7 * AR_Y0[j].abs().max(1.0);
            let (mut yp, mut ym) = (AR_Y0, AR_Y0);
            yp[j] += d;
            ym[j] -= d;
            dop(tol).integrate(arenstorf, 0.0, tend, &mut yp).unwrap();
            dop(tol).integrate(arenstorf, 0.0, tend, &mut ym).unwrap();
            for i in 0..4 {
                let fd = (yp[i] - ym[i]) / (2.0 * d);
                worst = worst.max((fd - tangent(&yd[i])[j]).abs());
            }
        }
        // measured 6.5e-8: truncation ~δ² y''' plus step-sequence noise ~tol/δ, times cond
        assert!(worst / cond < 1e-6, "FD vs dual: {:e}", worst / cond);
    }
}

/// A span in plain numbers takes the same steps and gives the same state and tangents as the
/// same span lifted into the dual: only the last step's length changes type.
#[test]
fn real_span_matches_dual_span() {
    for tend in [AR_T / 2.0, -AR_T / 3.0] {
        let start: [DualSVec64<4>; 4] = std::array::from_fn(|i| seed(AR_Y0[i], i));
        let mut ode = Dop853::<DualSVec64<4>>::new(Options::with_tol(1e-10, 1e-10));
        let (mut dual, mut real) = (start, start);
        let sd = ode
            .integrate(arenstorf, konst(0.0), konst(tend), &mut dual)
            .unwrap();
        let sr = ode.integrate_span(arenstorf, 0.0, tend, &mut real).unwrap();
        assert_eq!(sd, sr, "T = {tend}: the same steps");
        for (d, r) in dual.iter().zip(&real) {
            assert_eq!(d.re, r.re, "T = {tend}");
            assert_eq!(tangent(d), tangent(r), "T = {tend}");
        }
    }
}

// ---------------------------------------------------------------- linear 3x3

const LA: [[f64; 3]; 3] = [[-0.1, 2.0, 0.0], [-2.0, -0.1, 0.5], [0.0, 0.0, -0.3]];
/// mpmath expm(A·10)·y0 at 40 digits (reference/ode/linear3.json)
const L_REF: [f64; 3] = [
    0.13360209154052624,
    -0.25023805056220405,
    0.049787068367863944,
];

fn linear3<D: Scalar>(_t: D, y: &[D], dy: &mut [D]) {
    for i in 0..3 {
        dy[i] = y[0] * LA[i][0] + y[1] * LA[i][1] + y[2] * LA[i][2];
    }
}

/// Closed form of the linear system from y0 = (1, 0, 1): y3 = e^{-0.3t}; z = y1 + i y2 obeys
/// z' = λz + 0.5 i y3 with λ = −0.1 − 2i, so z = e^{λt} + K (e^{−0.3t} − e^{λt}) with
/// K = 0.5 i / (−0.3 − λ) = 0.5 i / (−0.2 + 2i).
fn linear3_exact(t: f64) -> [f64; 3] {
    let e3 = (-0.3 * t).exp();
    let (er, ei) = (
        (-0.1 * t).exp() * (2.0 * t).cos(),
        -(-0.1 * t).exp() * (2.0 * t).sin(),
    );
    // w = 0.5 i (e3 - e^{λt}) = 0.5 i ((e3 - er) - i ei) = 0.5 ei + 0.5 i (e3 - er)
    let (wr, wi) = (0.5 * ei, 0.5 * (e3 - er));
    // divide by (-0.2 + 2i)
    let (dr, di) = (-0.2, 2.0);
    let den = dr * dr + di * di;
    let (qr, qi) = ((wr * dr + wi * di) / den, (wi * dr - wr * di) / den);
    [er + qr, ei + qi, e3]
}

#[test]
fn linear3_closed_form_matches_reference() {
    assert!(max_abs_diff(&linear3_exact(10.0), &L_REF) < 1e-15);
    assert_eq!(linear3_exact(0.0), [1.0, 0.0, 1.0]);
}

#[test]
fn linear3_against_matrix_exponential() {
    for (tol, acc, fig) in [(1e-6, 18, 1.6e-6), (1e-9, 40, 1.8e-9), (1e-12, 93, 1.9e-12)] {
        let mut y = [1.0, 0.0, 1.0];
        let st = dop(tol).integrate(linear3, 0.0, 10.0, &mut y).unwrap();
        let err = max_abs_diff(&y, &L_REF);
        assert_eq!((st.naccept, st.nreject), (acc, 0), "tol {tol:e}: {st}");
        assert!(err > fig / 10.0 && err < fig * 10.0, "tol {tol:e}: {err:e}");
    }
}

#[test]
fn backward_integration_recovers_initial_state() {
    let mut y = L_REF;
    dop(1e-12).integrate(linear3, 10.0, 0.0, &mut y).unwrap();
    assert!(max_abs_diff(&y, &[1.0, 0.0, 1.0]) < 1e-10, "{y:?}");
}

#[test]
fn dense_output_matches_closed_form_without_changing_steps() {
    let tol = 1e-9;
    let times: Vec<f64> = (0..=27).map(|i| i as f64 * 0.37).collect();
    let mut plain = [1.0, 0.0, 1.0];
    let sp = dop(tol)
        .integrate(linear3, 0.0, times[27], &mut plain)
        .unwrap();
    let mut o = Options::with_tol(tol, tol);
    o.dense = true;
    let mut y = [1.0, 0.0, 1.0];
    let mut worst = 0.0f64;
    let mut seen = 0;
    let sd = Dop853::new(o)
        .integrate_to_times(linear3, 0.0, &times, &mut y, |i, t, yt| {
            assert_eq!(t, times[i]);
            assert_eq!(i, seen);
            seen += 1;
            worst = worst.max(max_abs_diff(yt, &linear3_exact(t)));
        })
        .unwrap();
    assert_eq!(seen, times.len());
    assert_eq!(
        (sd.naccept, sd.nreject, sd.nstep),
        (sp.naccept, sp.nreject, sp.nstep)
    );
    assert_eq!(sd.nfev, sp.nfev + 3 * sp.naccept);
    assert_eq!(y, plain, "the end state is the step's, not interpolated");
    assert!(worst < 20.0 * tol, "dense output error {worst:e}");
}

#[test]
fn exact_output_times_step_onto_each_time() {
    let tol = 1e-10;
    let times = [0.0, 0.5, 0.5, 2.0, 7.25, 10.0];
    let mut y = [1.0, 0.0, 1.0];
    let mut got = vec![];
    let st = dop(tol)
        .integrate_to_times(linear3, 0.0, &times, &mut y, |i, t, yt| {
            got.push((i, t, yt.to_vec()))
        })
        .unwrap();
    assert_eq!(got.len(), times.len());
    for (i, t, yt) in &got {
        assert_eq!(*t, times[*i]);
        assert!(max_abs_diff(yt, &linear3_exact(*t)) < 20.0 * tol, "t = {t}");
    }
    assert!(max_abs_diff(&y, &L_REF) < 20.0 * tol);
    // no restart: one f0 and one HINIT evaluation in total
    assert_eq!(st.nfev, hairer_nfev(&st));
    // a single output time is exactly `integrate`
    let (mut a, mut b) = ([1.0, 0.0, 1.0], [1.0, 0.0, 1.0]);
    let sa = dop(tol).integrate(linear3, 0.0, 10.0, &mut a).unwrap();
    let sb = dop(tol)
        .integrate_to_times(linear3, 0.0, &[10.0], &mut b, |_, _, _| {})
        .unwrap();
    assert_eq!((a, sa), (b, sb));
}

// ---------------------------------------------------------------- Kepler (conserved quantities)

fn kepler<D: Scalar>(_t: D, y: &[D], dy: &mut [D]) {
    let r2 = y[0] * y[0] + y[1] * y[1];
    let r3 = r2 * r2.sqrt();
    dy[0] = y[2];
    dy[1] = y[3];
    dy[2] = -y[0] / r3;
    dy[3] = -y[1] / r3;
}

#[test]
fn kepler_orbit_conserves_energy_and_angular_momentum_and_closes() {
    let e: f64 = 0.6;
    let y0 = [1.0 - e, 0.0, 0.0, ((1.0 + e) / (1.0 - e)).sqrt()];
    let energy = |y: &[f64]| 0.5 * (y[2] * y[2] + y[3] * y[3]) - 1.0 / y[0].hypot(y[1]);
    let ang = |y: &[f64]| y[0] * y[3] - y[1] * y[2];
    let (h0, l0) = (energy(&y0), ang(&y0));
    assert!((h0 + 0.5).abs() < 1e-15 && (l0 - (1.0 - e * e).sqrt()).abs() < 1e-15);
    let period = 2.0 * std::f64::consts::PI; // semi-major axis 1
    let mut y = y0;
    let mut worst = 0.0f64;
    let times: Vec<f64> = (1..=30).map(|i| i as f64 * period / 10.0).collect();
    dop(1e-12)
        .integrate_to_times(kepler, 0.0, &times, &mut y, |_, _, yt| {
            worst = worst.max((energy(yt) - h0).abs()).max((ang(yt) - l0).abs());
        })
        .unwrap();
    assert!(worst < 1e-10, "drift of the invariants {worst:e}");
    assert!(max_abs_diff(&y, &y0) < 1e-8, "after 3 periods {:?}", y);
}

// ---------------------------------------------------------------- sensitivities

/// Damped pendulum driven by a force linear in t: θ'' = −p0 sin θ − p1 θ' + p2 + p3 t.
fn forced<D: Scalar>(p: [D; 4]) -> impl Fn(D, &[D], &mut [D]) {
    move |t, y, dy| {
        dy[0] = y[1];
        dy[1] = -p[0] * y[0].sin() - p[1] * y[1] + p[2] + p[3] * t;
    }
}

const P: [f64; 4] = [1.3, 0.1, 0.2, 0.3];
const Y0: [f64; 2] = [1.0, 0.0];
const TF: f64 = 10.0;

/// The forced pendulum plus its variational equations S' = J S + ∂f/∂p, with S = ∂y/∂(y0, p)
/// (2 × 6, row-major after the state), written out by hand.
fn forced_variational(t: f64, z: &[f64], dz: &mut [f64]) {
    forced(P)(t, &z[..2], &mut dz[..2]);
    let (c, s) = (z[0].cos(), z[0].sin());
    let fp = [0.0, 0.0, -s, -z[1], 1.0, t];
    for col in 0..6 {
        let (s0, s1) = (z[2 + col], z[8 + col]);
        dz[2 + col] = s1;
        dz[8 + col] = -P[0] * c * s0 - P[1] * s1 + fp[col];
    }
}

/// A plain DOP853 step written from the full tableau, applied on a given step sequence.
fn rk8_on_steps(f: impl Fn(f64, &[f64], &mut [f64]), ts: &[f64], y: &mut [f64]) {
    let a = tableau::a_full();
    let mut b = [0.0; 12];
    for (c, &j) in B.iter().zip(&B_K) {
        b[j] = *c;
    }
    let n = y.len();
    for w in ts.windows(2) {
        let (t, h) = (w[0], w[1] - w[0]);
        let mut k = vec![vec![0.0; n]; 12];
        for s in 0..12 {
            let ys: Vec<f64> = (0..n)
                .map(|i| y[i] + h * (0..s).map(|j| a[s][j] * k[j][i]).sum::<f64>())
                .collect();
            f(t + C[s] * h, &ys, &mut k[s]);
        }
        for i in 0..n {
            y[i] += h * (0..12).map(|j| b[j] * k[j][i]).sum::<f64>();
        }
    }
}

#[test]
fn dual_tangents_equal_variational_equations_on_the_same_steps() {
    for tol in [1e-6, 1e-9, 1e-12] {
        // the f64 solve and its step sequence
        let mut ts = vec![0.0];
        let mut yf = Y0;
        let sf = dop(tol)
            .integrate_observed(forced(P), 0.0, TF, &mut yf, |st| ts.push(st.t))
            .unwrap();
        // the dual solve with respect to (y0, p)
        let p: [DualSVec64<6>; 4] = std::array::from_fn(|i| seed(P[i], 2 + i));
        let mut yd: [DualSVec64<6>; 2] = std::array::from_fn(|i| seed(Y0[i], i));
        let sd = Dop853::new(Options::with_tol(tol, tol))
            .integrate(forced(p), konst(0.0), konst(TF), &mut yd)
            .unwrap();
        assert_eq!(sf, sd);
        // the variational equations integrated by DOP853 on the same steps
        let mut z = [0.0; 14];
        z[..2].copy_from_slice(&Y0);
        z[2] = 1.0; // ∂θ/∂θ0
        z[9] = 1.0; // ∂θ'/∂θ0'
        rk8_on_steps(forced_variational, &ts, &mut z);
        assert!(max_abs_diff(&z[..2], &yf) < 1e-13);
        let ad: Vec<f64> = tangent(&yd[0]).into_iter().chain(tangent(&yd[1])).collect();
        let rel = max_abs_diff(&ad, &z[2..]) / z[2..].iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(rel <= 1e-12, "tol {tol:e}: relative difference {rel:e}");
    }
}

#[test]
fn dual_tangents_match_central_fd_nonautonomous() {
    let tol = 1e-12;
    let p: [DualSVec64<6>; 4] = std::array::from_fn(|i| seed(P[i], 2 + i));
    let mut yd: [DualSVec64<6>; 2] = std::array::from_fn(|i| seed(Y0[i], i));
    Dop853::new(Options::with_tol(tol, tol))
        .integrate(forced(p), konst(0.0), konst(TF), &mut yd)
        .unwrap();
    let x0: Vec<f64> = Y0.iter().chain(&P).copied().collect();
    let solve = |x: &[f64]| {
        let mut y = [x[0], x[1]];
        dop(tol)
            .integrate(forced([x[2], x[3], x[4], x[5]]), 0.0, TF, &mut y)
            .unwrap();
        y
    };
    let mut worst = 0.0f64;
    for j in 0..6 {
        let d = 1e-6 * x0[j].abs().max(1.0);
        let (mut xp, mut xm) = (x0.clone(), x0.clone());
        xp[j] += d;
        xm[j] -= d;
        let (yp, ym) = (solve(&xp), solve(&xm));
        for i in 0..2 {
            let fd = (yp[i] - ym[i]) / (2.0 * d);
            worst = worst.max((fd - tangent(&yd[i])[j]).abs() / fd.abs().max(1.0));
        }
    }
    // FD accuracy at this tolerance: truncation ~δ², step-sequence noise ~tol/δ = 1e-6
    assert!(worst < 1e-6, "FD vs dual: {worst:e}");
}

#[test]
fn dual_end_time_keeps_its_tangent() {
    let tol = 1e-12;
    // force F(t) = p2 + p3 t / T: T enters both the end time and the right-hand side
    let rhs = |tt: f64| {
        move |t: f64, y: &[f64], dy: &mut [f64]| {
            dy[0] = y[1];
            dy[1] = -P[0] * y[0].sin() - P[1] * y[1] + P[2] + t / tt * P[3];
        }
    };
    let t_dual: DualSVec64<1> = seed(TF, 0);
    let mut yd = [konst::<1>(Y0[0]), konst(Y0[1])];
    Dop853::new(Options::with_tol(tol, tol))
        .integrate(
            move |t: DualSVec64<1>, y: &[DualSVec64<1>], dy: &mut [DualSVec64<1>]| {
                dy[0] = y[1];
                dy[1] = -(y[0].sin() * P[0]) - y[1] * P[1] + P[2] + t / t_dual * P[3];
            },
            konst(0.0),
            t_dual,
            &mut yd,
        )
        .unwrap();
    let d = 1e-5;
    let (mut yp, mut ym) = (Y0, Y0);
    dop(tol)
        .integrate(rhs(TF + d), 0.0, TF + d, &mut yp)
        .unwrap();
    dop(tol)
        .integrate(rhs(TF - d), 0.0, TF - d, &mut ym)
        .unwrap();
    for i in 0..2 {
        let fd = (yp[i] - ym[i]) / (2.0 * d);
        let ad = tangent(&yd[i])[0];
        assert!(
            (fd - ad).abs() < 1e-6 * fd.abs().max(1.0),
            "dy{i}/dT: fd {fd} ad {ad}"
        );
    }
    // with T only in the end time, d y(T)/dT is the right-hand side at the end point
    let mut yd = [konst::<1>(Y0[0]), konst(Y0[1])];
    let pk = P.map(konst::<1>);
    Dop853::new(Options::with_tol(tol, tol))
        .integrate(forced(pk), konst(0.0), t_dual, &mut yd)
        .unwrap();
    let mut f = [konst::<1>(0.0); 2];
    forced(pk)(t_dual, &yd, &mut f);
    for i in 0..2 {
        assert!((tangent(&yd[i])[0] - f[i].re).abs() < 1e-9, "component {i}");
    }
}

// ---------------------------------------------------------------- error paths

#[test]
fn max_steps_is_an_error() {
    let mut o = Options::with_tol(1e-12, 1e-12);
    o.max_steps = 10;
    let mut y = AR_Y0;
    let e = Dop853::new(o)
        .integrate(arenstorf, 0.0, AR_T, &mut y)
        .unwrap_err();
    assert!(matches!(e, OdeError::MaxSteps { max_steps: 10, .. }), "{e}");
    assert!(e.to_string().contains("t = "));
    assert_eq!(y, AR_Y0, "y untouched on failure");
}

#[test]
fn nan_in_the_rhs_is_an_error() {
    let rhs = |t: f64, y: &[f64], dy: &mut [f64]| {
        dy[0] = if t > 0.5 { f64::NAN } else { -y[0] };
    };
    let mut y = [1.0];
    let e = dop(1e-8).integrate(rhs, 0.0, 1.0, &mut y).unwrap_err();
    match e {
        OdeError::NonFinite { t, .. } => assert!(t <= 0.5 && t > 0.0, "{t}"),
        other => panic!("expected NonFinite, got {other}"),
    }
    // NaN already at t0 and in the initial state
    let e = dop(1e-8)
        .integrate(|_, _, dy| dy[0] = f64::NAN, 0.0, 1.0, &mut [1.0])
        .unwrap_err();
    assert!(matches!(e, OdeError::NonFinite { t: 0.0, .. }));
    let e = dop(1e-8)
        .integrate(|_, y, dy| dy[0] = y[0], 0.0, 1.0, &mut [f64::INFINITY])
        .unwrap_err();
    assert!(matches!(e, OdeError::NonFinite { .. }));
    // RK4 too
    let e = Rk4::new(10)
        .integrate(rhs, 0.0, 1.0, &mut [1.0])
        .unwrap_err();
    assert!(matches!(e, OdeError::NonFinite { .. }));
}

#[test]
fn step_too_small_is_an_error() {
    // y' = y², y(1) = -1 blows up... use y(0) = 1: solution 1/(1 - t) explodes at t = 1
    let mut y = [1.0];
    let e = dop(1e-8)
        .integrate(|_, y, dy| dy[0] = y[0] * y[0], 0.0, 2.0, &mut y)
        .unwrap_err();
    match e {
        OdeError::StepTooSmall { t, h } => {
            assert!((t - 1.0).abs() < 1e-6 && h.abs() < 1e-14, "{t} {h}")
        }
        other => panic!("expected StepTooSmall, got {other}"),
    }
}

#[test]
fn invalid_input_is_an_error() {
    let o = Options {
        rtol: -1.0,
        ..Options::default()
    };
    let e = Dop853::new(o)
        .integrate(linear3, 0.0, 1.0, &mut [1.0, 0.0, 1.0])
        .unwrap_err();
    assert!(matches!(e, OdeError::InvalidOption { name: "rtol", .. }));
    for bad in [
        Options {
            safety: 1.5,
            ..Options::default()
        },
        Options {
            fac1: 0.0,
            ..Options::default()
        },
        Options {
            beta: 0.5,
            ..Options::default()
        },
        Options {
            h_max: Some(-1.0),
            ..Options::default()
        },
        Options {
            max_steps: 0,
            ..Options::default()
        },
        Options {
            rtol: 0.0,
            atol: 0.0,
            ..Options::default()
        },
    ] {
        assert!(bad.validate().is_err(), "{bad:?}");
    }
    assert!(Options::default().validate().is_ok());
    let e = dop(1e-6).integrate(linear3, 0.0, 1.0, &mut []).unwrap_err();
    assert_eq!(e, OdeError::EmptyState);
    let e = dop(1e-6)
        .integrate_to_times(
            linear3,
            0.0,
            &[1.0, 0.5, 2.0],
            &mut [1.0, 0.0, 1.0],
            |_, _, _| {},
        )
        .unwrap_err();
    assert!(matches!(e, OdeError::OutputTimes { index: 1, .. }));
    let e = Rk4::new(0)
        .integrate(linear3, 0.0, 1.0, &mut [1.0, 0.0, 1.0])
        .unwrap_err();
    assert!(matches!(e, OdeError::InvalidOption { name: "steps", .. }));
}

// ---------------------------------------------------------------- RK4, trait, workspace

fn solve_with<I: Integrator<f64>>(integ: &mut I) -> [f64; 3] {
    let mut y = [1.0, 0.0, 1.0];
    integ.integrate(linear3, 0.0, 10.0, &mut y).unwrap();
    y
}

#[test]
fn rk4_is_fourth_order_and_swappable() {
    let e1 = max_abs_diff(&solve_with(&mut Rk4::new(200)), &L_REF);
    let e2 = max_abs_diff(&solve_with(&mut Rk4::new(400)), &L_REF);
    let ratio = e1 / e2;
    assert!((ratio - 16.0).abs() < 1.0, "RK4 error ratio {ratio}");
    assert!(max_abs_diff(&solve_with(&mut dop(1e-12)), &L_REF) < 1e-11);
    let st = Rk4::new(7)
        .integrate(linear3, 0.0, 1.0, &mut [1.0, 0.0, 1.0])
        .unwrap();
    assert_eq!((st.nfev, st.nstep, st.naccept, st.nreject), (28, 7, 7, 0));
    // output times: `steps` steps per segment
    let mut y = [1.0, 0.0, 1.0];
    let mut n = 0;
    let st = Rk4::new(400)
        .integrate_to_times(linear3, 0.0, &[2.0, 5.0, 10.0], &mut y, |_, t, yt| {
            n += 1;
            assert!(max_abs_diff(yt, &linear3_exact(t)) < 1e-8);
        })
        .unwrap();
    assert_eq!((n, st.nstep), (3, 1200));
    // a dual end time keeps its tangent through RK4 as well: dy/dT = f(T, y(T)) + O(h^4)
    let t_dual: DualSVec64<1> = seed(10.0, 0);
    let mut yd = [konst::<1>(1.0), konst(0.0), konst(1.0)];
    Rk4::new(2000)
        .integrate(linear3, konst(0.0), t_dual, &mut yd)
        .unwrap();
    let mut f = [konst::<1>(0.0); 3];
    linear3(t_dual, &yd, &mut f);
    for i in 0..3 {
        assert!((tangent(&yd[i])[0] - f[i].re).abs() < 1e-9);
    }
}

#[test]
fn workspace_is_reusable_across_dimensions() {
    let mut ode = dop(1e-10);
    let a = solve_with(&mut ode);
    let mut y4 = AR_Y0;
    ode.integrate(arenstorf, 0.0, 1.0, &mut y4).unwrap();
    let b = solve_with(&mut ode);
    assert_eq!(a, b);
    assert_eq!(a, solve_with(&mut dop(1e-10)));
    // zero-length interval: nothing to do
    let mut y = [1.0, 0.0, 1.0];
    assert_eq!(
        ode.integrate(linear3, 3.0, 3.0, &mut y).unwrap(),
        Stats::default()
    );
}
