//! HS051–HS066 (Hock & Schittkowski 1981, problems 51–66, a selection): five-variable
//! equality-constrained quadratics, a small linear-exponential problem (HS055), a
//! trigonometric reformulation (HS056), a data-fitting problem (HS057) and three-variable
//! problems from engineering design (HS062, HS064).

use super::{INF, fill, hs_problem};

hs_problem! {
    /// HS051 (equality): (x1 − x2)² + (x2 + x3 − 2)² + (x4 − 1)² + (x5 − 1)² s.t. three linear
    /// equalities; f* = 0 (HS 1981, no. 51).
    Hs051 = "hs051", Equality;
    n = 5, m = 3;
    start = vec![2.5, 0.5, 2.0, -1.0, 0.5];
    x_bounds = fill(5, -INF), fill(5, INF);
    g_bounds = fill(3, 0.0), fill(3, 0.0);
    f_star = 0.0, x_star = Some(&[1.0; 5]), f_start = Some("8.5");
    objective(x) { hs051_objective(x) }
    constraints(x, g) {
        g[0] = x[0] + x[1] * 3.0 - 4.0;
        g[1] = x[2] + x[3] - x[4] * 2.0;
        g[2] = x[1] - x[4];
    }
}

/// The objective of HS051 and HS053.
fn hs051_objective<D: crate::ad::Scalar>(x: &[D]) -> D {
    (x[0] - x[1]).powi(2)
        + (x[1] + x[2] - 2.0).powi(2)
        + (x[3] - 1.0).powi(2)
        + (x[4] - 1.0).powi(2)
}

/// The objective of HS052.
fn hs052_objective<D: crate::ad::Scalar>(x: &[D]) -> D {
    (x[0] * 4.0 - x[1]).powi(2)
        + (x[1] + x[2] - 2.0).powi(2)
        + (x[3] - 1.0).powi(2)
        + (x[4] - 1.0).powi(2)
}

/// The constraints of HS052 and HS053.
fn hs052_constraints<D: crate::ad::Scalar>(x: &[D], g: &mut [D]) {
    g[0] = x[0] + x[1] * 3.0;
    g[1] = x[2] + x[3] - x[4] * 2.0;
    g[2] = x[1] - x[4];
}

hs_problem! {
    /// HS052 (equality): (4 x1 − x2)² + (x2 + x3 − 2)² + (x4 − 1)² + (x5 − 1)² s.t. three
    /// linear equalities; f* = 1859/349 (HS 1981, no. 52).
    Hs052 = "hs052", Equality;
    n = 5, m = 3;
    start = vec![2.0; 5];
    x_bounds = fill(5, -INF), fill(5, INF);
    g_bounds = fill(3, 0.0), fill(3, 0.0);
    f_star = 1859.0 / 349.0,
    x_star = Some(&[
        -33.0 / 349.0,
        11.0 / 349.0,
        180.0 / 349.0,
        -158.0 / 349.0,
        11.0 / 349.0,
    ]),
    f_start = Some("42");
    objective(x) { hs052_objective(x) }
    constraints(x, g) { hs052_constraints(x, g); }
}

hs_problem! {
    /// HS053 (equality): the objective of HS051 under the constraints of HS052, −10 ≤ x ≤ 10;
    /// f* = 176/43 (HS 1981, no. 53).
    Hs053 = "hs053", Equality;
    n = 5, m = 3;
    start = vec![2.0; 5];
    x_bounds = fill(5, -10.0), fill(5, 10.0);
    g_bounds = fill(3, 0.0), fill(3, 0.0);
    f_star = 176.0 / 43.0,
    x_star = Some(&[-33.0 / 43.0, 11.0 / 43.0, 27.0 / 43.0, -5.0 / 43.0, 11.0 / 43.0]),
    f_start = Some("6");
    objective(x) { hs051_objective(x) }
    constraints(x, g) { hs052_constraints(x, g); }
}

hs_problem! {
    /// HS055 (equality): x1 + 2 x2 + 4 x5 + exp(x1 x4) s.t. six linear equalities, x ≥ 0,
    /// x1, x4 ≤ 1; f* = 19/3 (HS 1981, no. 55).
    Hs055 = "hs055", Equality;
    n = 6, m = 6;
    start = vec![1.0, 2.0, 0.0, 0.0, 0.0, 2.0];
    x_bounds = fill(6, 0.0), vec![1.0, INF, INF, 1.0, INF, INF];
    g_bounds = fill(6, 0.0), fill(6, 0.0);
    f_star = 19.0 / 3.0,
    x_star = Some(&[0.0, 4.0 / 3.0, 5.0 / 3.0, 1.0, 2.0 / 3.0, 1.0 / 3.0]),
    f_start = Some("6");
    objective(x) { x[0] + x[1] * 2.0 + x[4] * 4.0 + (x[0] * x[3]).exp() }
    constraints(x, g) {
        g[0] = x[0] + x[1] * 2.0 + x[4] * 5.0 - 6.0;
        g[1] = x[0] + x[1] + x[2] - 3.0;
        g[2] = x[3] + x[4] + x[5] - 2.0;
        g[3] = x[0] + x[3] - 1.0;
        g[4] = x[1] + x[4] - 2.0;
        g[5] = x[2] + x[5] - 2.0;
    }
}

hs_problem! {
    /// HS056 (equality): −x1 x2 x3 s.t. x_i = 4.2 sin² x_{i+3} (i = 1, 2, 3) and
    /// x1 + 2 x2 + 2 x3 = 7.2 sin² x7 (inequalities 0 ≤ x_i ≤ 4.2, x1 + 2 x2 + 2 x3 ≤ 7.2
    /// written as equalities through sines);
    /// f* = −3.456 (HS 1981, no. 56).
    Hs056 = "hs056", Equality;
    n = 7, m = 4;
    start = {
        let a = (1.0f64 / 4.2).sqrt().asin();
        let b = (5.0f64 / 7.2).sqrt().asin();
        vec![1.0, 1.0, 1.0, a, a, a, b]
    };
    x_bounds = fill(7, -INF), fill(7, INF);
    g_bounds = fill(4, 0.0), fill(4, 0.0);
    f_star = -3.456,
    x_star = Some(&[
        2.4,
        1.2,
        1.2,
        0.8570719478501309,
        0.5639426413606289,
        0.5639426413606289,
        std::f64::consts::FRAC_PI_2,
    ]),
    f_start = Some("-1");
    objective(x) { -x[0] * x[1] * x[2] }
    constraints(x, g) {
        g[0] = x[0] - x[3].sin().powi(2) * 4.2;
        g[1] = x[1] - x[4].sin().powi(2) * 4.2;
        g[2] = x[2] - x[5].sin().powi(2) * 4.2;
        g[3] = x[0] + x[1] * 2.0 + x[2] * 2.0 - x[6].sin().powi(2) * 7.2;
    }
}

/// The 44 observations (a_i, b_i) of HS057.
const HS057_A: [f64; 44] = [
    8.0, 8.0, 10.0, 10.0, 10.0, 10.0, 12.0, 12.0, 12.0, 12.0, 14.0, 14.0, 14.0, 16.0, 16.0, 16.0,
    18.0, 18.0, 20.0, 20.0, 20.0, 22.0, 22.0, 22.0, 24.0, 24.0, 24.0, 26.0, 26.0, 26.0, 28.0, 28.0,
    30.0, 30.0, 30.0, 32.0, 32.0, 34.0, 36.0, 36.0, 38.0, 38.0, 40.0, 42.0,
];
/// See [`HS057_A`].
const HS057_B: [f64; 44] = [
    0.49, 0.49, 0.48, 0.47, 0.48, 0.47, 0.46, 0.46, 0.45, 0.43, 0.45, 0.43, 0.43, 0.44, 0.43, 0.43,
    0.46, 0.45, 0.42, 0.42, 0.43, 0.41, 0.41, 0.40, 0.42, 0.40, 0.40, 0.41, 0.40, 0.41, 0.41, 0.40,
    0.40, 0.40, 0.38, 0.41, 0.40, 0.40, 0.41, 0.38, 0.40, 0.40, 0.39, 0.39,
];

hs_problem! {
    /// HS057 (inequality): least-squares fit of b ≈ x1 + (0.49 − x1) exp(−x2 (a − 8)) to 44
    /// observations s.t. 0.49 x2 − x1 x2 ≥ 0.09, x1 ≥ 0.4, x2 ≥ −4; f* = 0.02845966972
    /// (HS 1981, no. 57).
    Hs057 = "hs057", Inequality;
    n = 2, m = 1;
    start = vec![0.42, 5.0];
    x_bounds = vec![0.4, -4.0], fill(2, INF);
    g_bounds = vec![0.0], vec![INF];
    f_star = 0.02845966972, x_star = Some(&[0.419952675, 1.284845629]), f_start = None;
    objective(x) {
        HS057_A
            .iter()
            .zip(HS057_B.iter())
            .map(|(&a, &b)| {
                let r = -x[0] - (-x[0] + 0.49) * (x[1] * (8.0 - a)).exp() + b;
                r * r
            })
            .sum::<D>()
    }
    constraints(x, g) {
        g[0] = x[1] * 0.49 - x[0] * x[1] - 0.09;
    }
}

hs_problem! {
    /// HS060 (equality): (x1 − 1)² + (x1 − x2)² + (x2 − x3)⁴ s.t. x1 (1 + x2²) + x3⁴ = 4 + 3√2,
    /// −10 ≤ x ≤ 10; f* = 0.0325682002 (HS 1981, no. 60).
    Hs060 = "hs060", Equality;
    n = 3, m = 1;
    start = vec![2.0, 2.0, 2.0];
    x_bounds = fill(3, -10.0), fill(3, 10.0);
    g_bounds = vec![0.0], vec![0.0];
    f_star = 0.0325682002, x_star = Some(&[1.104859024, 1.196674194, 1.535262257]), f_start = Some("1");
    objective(x) { (x[0] - 1.0).powi(2) + (x[0] - x[1]).powi(2) + (x[1] - x[2]).powi(4) }
    constraints(x, g) {
        g[0] = x[0] * (x[1] * x[1] + 1.0) + x[2].powi(4) - 4.0 - 3.0 * std::f64::consts::SQRT_2;
    }
}

hs_problem! {
    /// HS061 (equality): 4 x1² + 2 x2² + 2 x3² − 33 x1 + 16 x2 − 24 x3 s.t. two quadratic
    /// equalities; f* = −143.6461422 (HS 1981, no. 61).
    Hs061 = "hs061", Equality;
    n = 3, m = 2;
    start = vec![0.0, 0.0, 0.0];
    x_bounds = fill(3, -INF), fill(3, INF);
    g_bounds = fill(2, 0.0), fill(2, 0.0);
    f_star = -143.6461422, x_star = Some(&[5.32677016, -2.11899864, 3.21046424]), f_start = Some("0");
    objective(x) {
        x[0] * x[0] * 4.0 + x[1] * x[1] * 2.0 + x[2] * x[2] * 2.0 - x[0] * 33.0 + x[1] * 16.0
            - x[2] * 24.0
    }
    constraints(x, g) {
        g[0] = x[0] * 3.0 - x[1] * x[1] * 2.0 - 7.0;
        g[1] = x[0] * 4.0 - x[2] * x[2] - 11.0;
    }
}

hs_problem! {
    /// HS062 (equality): a logarithmic three-stage allocation objective s.t. x1 + x2 + x3 = 1,
    /// 0 ≤ x ≤ 1; f* = −26272.51448 (HS 1981, no. 62).
    Hs062 = "hs062", Equality;
    n = 3, m = 1;
    start = vec![0.7, 0.2, 0.1];
    x_bounds = fill(3, 0.0), fill(3, 1.0);
    g_bounds = vec![0.0], vec![0.0];
    f_star = -26272.51448,
    x_star = Some(&[0.6178126908, 0.3282013326, 0.05398597475]),
    f_start = Some("-25698.3");
    objective(x) {
        let b3 = x[2] + 0.03;
        let b2 = x[1] + b3;
        let b1 = x[0] + b2;
        let t1 = (b1 / (x[0] * 0.09 + b2)).ln() * 255.0;
        let t2 = (b2 / (x[1] * 0.07 + b3)).ln() * 280.0;
        let t3 = (b3 / (x[2] * 0.13 + 0.03)).ln() * 290.0;
        -(t1 + t2 + t3) * 32.174
    }
    constraints(x, g) {
        g[0] = x[0] + x[1] + x[2] - 1.0;
    }
}

hs_problem! {
    /// HS063 (equality): 1000 − x1² − 2 x2² − x3² − x1 x2 − x1 x3 s.t. a plane and a sphere,
    /// x ≥ 0; f* = 961.7151721 (HS 1981, no. 63).
    Hs063 = "hs063", Equality;
    n = 3, m = 2;
    start = vec![2.0, 2.0, 2.0];
    x_bounds = fill(3, 0.0), fill(3, INF);
    g_bounds = fill(2, 0.0), fill(2, 0.0);
    f_star = 961.7151721,
    x_star = Some(&[3.512118414, 0.2169881741, 3.552174034]),
    f_start = Some("976");
    objective(x) {
        -x[0] * x[0] - x[1] * x[1] * 2.0 - x[2] * x[2] - x[0] * x[1] - x[0] * x[2] + 1000.0
    }
    constraints(x, g) {
        g[0] = x[0] * 8.0 + x[1] * 14.0 + x[2] * 7.0 - 56.0;
        g[1] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] - 25.0;
    }
}

hs_problem! {
    /// HS064 (inequality): 5 x1 + 50000/x1 + 20 x2 + 72000/x2 + 10 x3 + 144000/x3 s.t.
    /// 1 − 4/x1 − 32/x2 − 120/x3 ≥ 0, x ≥ 1e-5; f* = 6299.842428 (HS 1981, no. 64).
    Hs064 = "hs064", Inequality;
    n = 3, m = 1;
    start = vec![1.0, 1.0, 1.0];
    x_bounds = fill(3, 1e-5), fill(3, INF);
    g_bounds = vec![0.0], vec![INF];
    f_star = 6299.842428,
    x_star = Some(&[108.7347175, 85.12613942, 204.3247078]),
    f_start = Some("266035");
    objective(x) {
        x[0] * 5.0 + x[0].recip() * 50000.0 + x[1] * 20.0 + x[1].recip() * 72000.0 + x[2] * 10.0
            + x[2].recip() * 144000.0
    }
    constraints(x, g) {
        g[0] = -x[0].recip() * 4.0 - x[1].recip() * 32.0 - x[2].recip() * 120.0 + 1.0;
    }
}

hs_problem! {
    /// HS065 (inequality): (x1 − x2)² + (x1 + x2 − 10)²/9 + (x3 − 5)² s.t. Σ x_i² ≤ 48 on a
    /// box; f* = 0.9535288567 (HS 1981, no. 65).
    Hs065 = "hs065", Inequality;
    n = 3, m = 1;
    start = vec![-5.0, 5.0, 0.0];
    x_bounds = vec![-4.5, -4.5, -5.0], vec![4.5, 4.5, 5.0];
    g_bounds = vec![0.0], vec![INF];
    f_star = 0.9535288567,
    x_star = Some(&[3.650461821, 3.650461821, 4.620417557]),
    f_start = Some("136.1111");
    objective(x) {
        (x[0] - x[1]).powi(2) + (x[0] + x[1] - 10.0).powi(2) / 9.0 + (x[2] - 5.0).powi(2)
    }
    constraints(x, g) {
        g[0] = -x[0] * x[0] - x[1] * x[1] - x[2] * x[2] + 48.0;
    }
}

hs_problem! {
    /// HS066 (inequality): 0.2 x3 − 0.8 x1 s.t. x2 ≥ exp(x1), x3 ≥ exp(x2) on a box;
    /// f* = 0.5181632741 (HS 1981, no. 66).
    Hs066 = "hs066", Inequality;
    n = 3, m = 2;
    start = vec![0.0, 1.05, 2.9];
    x_bounds = fill(3, 0.0), vec![100.0, 100.0, 10.0];
    g_bounds = fill(2, 0.0), fill(2, INF);
    f_star = 0.5181632741,
    x_star = Some(&[0.1841264879, 1.202167873, 3.327322322]),
    f_start = Some("0.58");
    objective(x) { x[2] * 0.2 - x[0] * 0.8 }
    constraints(x, g) {
        g[0] = x[1] - x[0].exp();
        g[1] = x[2] - x[1].exp();
    }
}
