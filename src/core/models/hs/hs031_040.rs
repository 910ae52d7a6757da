//! HS031–HS040 (Hock & Schittkowski 1981, problems 31–40): three- and four-variable problems:
//! products of variables under budget constraints, Wood's function, and equality-constrained
//! problems.

use super::{INF, fill, hs_problem};

hs_problem! {
    /// HS031 (inequality): 9 x1² + x2² + 9 x3² s.t. x1 x2 ≥ 1 on a box; f* = 6 (HS 1981, no. 31).
    Hs031 = "hs031", Inequality;
    n = 3, m = 1;
    start = vec![1.0, 1.0, 1.0];
    x_bounds = vec![-10.0, 1.0, -10.0], vec![10.0, 10.0, 1.0];
    g_bounds = vec![0.0], vec![INF];
    f_star = 6.0,
    x_star = Some(&[0.5773502691896258, 1.7320508075688772, 0.0]),
    f_start = Some("19");
    objective(x) { x[0] * x[0] * 9.0 + x[1] * x[1] + x[2] * x[2] * 9.0 }
    constraints(x, g) {
        g[0] = x[0] * x[1] - 1.0;
    }
}

hs_problem! {
    /// HS032 (mixed): (x1 + 3 x2 + x3)² + 4 (x1 − x2)² s.t. 6 x2 + 4 x3 − x1³ − 3 ≥ 0,
    /// x1 + x2 + x3 = 1, x ≥ 0; f* = 1 (HS 1981, no. 32).
    Hs032 = "hs032", Mixed;
    n = 3, m = 2;
    start = vec![0.1, 0.7, 0.2];
    x_bounds = fill(3, 0.0), fill(3, INF);
    g_bounds = vec![0.0, 0.0], vec![INF, 0.0];
    f_star = 1.0, x_star = Some(&[0.0, 0.0, 1.0]), f_start = Some("7.2");
    objective(x) { (x[0] + x[1] * 3.0 + x[2]).powi(2) + (x[0] - x[1]).powi(2) * 4.0 }
    constraints(x, g) {
        g[0] = x[1] * 6.0 + x[2] * 4.0 - x[0].powi(3) - 3.0;
        g[1] = -x[0] - x[1] - x[2] + 1.0;
    }
}

hs_problem! {
    /// HS033 (inequality): (x1 − 1)(x1 − 2)(x1 − 3) + x3 s.t. two quadratic inequalities,
    /// x ≥ 0, x3 ≤ 5; f* = √2 − 6 (HS 1981, no. 33).
    Hs033 = "hs033", Inequality;
    n = 3, m = 2;
    start = vec![0.0, 0.0, 3.0];
    x_bounds = fill(3, 0.0), vec![INF, INF, 5.0];
    g_bounds = fill(2, 0.0), fill(2, INF);
    f_star = -4.585786437626905,
    x_star = Some(&[0.0, std::f64::consts::SQRT_2, std::f64::consts::SQRT_2]),
    f_start = Some("-3");
    objective(x) { (x[0] - 1.0) * (x[0] - 2.0) * (x[0] - 3.0) + x[2] }
    constraints(x, g) {
        g[0] = x[2] * x[2] - x[0] * x[0] - x[1] * x[1];
        g[1] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] - 4.0;
    }
}

hs_problem! {
    /// HS034 (inequality): −x1 s.t. x2 ≥ exp(x1), x3 ≥ exp(x2) on a box; f* = −ln ln 10
    /// (HS 1981, no. 34).
    Hs034 = "hs034", Inequality;
    n = 3, m = 2;
    start = vec![0.0, 1.05, 2.9];
    x_bounds = fill(3, 0.0), vec![100.0, 100.0, 10.0];
    g_bounds = fill(2, 0.0), fill(2, INF);
    f_star = -0.834032445247956,
    x_star = Some(&[0.834032445247956, std::f64::consts::LN_10, 10.0]),
    f_start = Some("0");
    objective(x) { -x[0] }
    constraints(x, g) {
        g[0] = x[1] - x[0].exp();
        g[1] = x[2] - x[1].exp();
    }
}

hs_problem! {
    /// HS035 (inequality): a convex quadratic s.t. x1 + x2 + 2 x3 ≤ 3, x ≥ 0; f* = 1/9
    /// (HS 1981, no. 35).
    Hs035 = "hs035", Inequality;
    n = 3, m = 1;
    start = vec![0.5, 0.5, 0.5];
    x_bounds = fill(3, 0.0), fill(3, INF);
    g_bounds = vec![0.0], vec![INF];
    f_star = 1.0 / 9.0, x_star = Some(&[4.0 / 3.0, 7.0 / 9.0, 4.0 / 9.0]), f_start = Some("2.25");
    objective(x) {
        -x[0] * 8.0 - x[1] * 6.0 - x[2] * 4.0
            + x[0] * x[0] * 2.0
            + x[1] * x[1] * 2.0
            + x[2] * x[2]
            + x[0] * x[1] * 2.0
            + x[0] * x[2] * 2.0
            + 9.0
    }
    constraints(x, g) {
        g[0] = -x[0] - x[1] - x[2] * 2.0 + 3.0;
    }
}

hs_problem! {
    /// HS036 (inequality): −x1 x2 x3 s.t. x1 + 2 x2 + 2 x3 ≤ 72 on a box; f* = −3300
    /// (HS 1981, no. 36).
    Hs036 = "hs036", Inequality;
    n = 3, m = 1;
    start = vec![10.0, 10.0, 10.0];
    x_bounds = fill(3, 0.0), vec![20.0, 11.0, 42.0];
    g_bounds = vec![0.0], vec![INF];
    f_star = -3300.0, x_star = Some(&[20.0, 11.0, 15.0]), f_start = Some("-1000");
    objective(x) { -x[0] * x[1] * x[2] }
    constraints(x, g) {
        g[0] = -x[0] - x[1] * 2.0 - x[2] * 2.0 + 72.0;
    }
}

hs_problem! {
    /// HS037 (inequality): −x1 x2 x3 s.t. 0 ≤ x1 + 2 x2 + 2 x3 ≤ 72, 0 ≤ x ≤ 42; f* = −3456
    /// (HS 1981, no. 37).
    Hs037 = "hs037", Inequality;
    n = 3, m = 2;
    start = vec![10.0, 10.0, 10.0];
    x_bounds = fill(3, 0.0), fill(3, 42.0);
    g_bounds = fill(2, 0.0), fill(2, INF);
    f_star = -3456.0, x_star = Some(&[24.0, 12.0, 12.0]), f_start = Some("-1000");
    objective(x) { -x[0] * x[1] * x[2] }
    constraints(x, g) {
        g[0] = -x[0] - x[1] * 2.0 - x[2] * 2.0 + 72.0;
        g[1] = x[0] + x[1] * 2.0 + x[2] * 2.0;
    }
}

hs_problem! {
    /// HS038 (bounds): Wood's (Colville's) four-variable function on −10 ≤ x ≤ 10; f* = 0
    /// (HS 1981, no. 38).
    Hs038 = "hs038", Bounds;
    n = 4, m = 0;
    start = vec![-3.0, -1.0, -3.0, -1.0];
    x_bounds = fill(4, -10.0), fill(4, 10.0);
    g_bounds = vec![], vec![];
    f_star = 0.0, x_star = Some(&[1.0, 1.0, 1.0, 1.0]), f_start = Some("19192");
    objective(x) {
        (x[1] - x[0] * x[0]).powi(2) * 100.0
            + (-x[0] + 1.0).powi(2)
            + (x[3] - x[2] * x[2]).powi(2) * 90.0
            + (-x[2] + 1.0).powi(2)
            + ((x[1] - 1.0).powi(2) + (x[3] - 1.0).powi(2)) * 10.1
            + (x[1] - 1.0) * (x[3] - 1.0) * 19.8
    }
    constraints(x, g) {}
}

hs_problem! {
    /// HS039 (equality): −x1 s.t. x2 − x1³ − x3² = 0, x1² − x2 − x4² = 0; f* = −1
    /// (HS 1981, no. 39).
    Hs039 = "hs039", Equality;
    n = 4, m = 2;
    start = vec![2.0, 2.0, 2.0, 2.0];
    x_bounds = fill(4, -INF), fill(4, INF);
    g_bounds = fill(2, 0.0), fill(2, 0.0);
    f_star = -1.0, x_star = Some(&[1.0, 1.0, 0.0, 0.0]), f_start = Some("-2");
    objective(x) { -x[0] }
    constraints(x, g) {
        g[0] = x[1] - x[0].powi(3) - x[2] * x[2];
        g[1] = x[0] * x[0] - x[1] - x[3] * x[3];
    }
}

hs_problem! {
    /// HS040 (equality): −x1 x2 x3 x4 s.t. three polynomial equalities; f* = −0.25
    /// (HS 1981, no. 40).
    Hs040 = "hs040", Equality;
    n = 4, m = 3;
    start = vec![0.8, 0.8, 0.8, 0.8];
    x_bounds = fill(4, -INF), fill(4, INF);
    g_bounds = fill(3, 0.0), fill(3, 0.0);
    f_star = -0.25,
    x_star = Some(&[
        0.7937005259840998,
        std::f64::consts::FRAC_1_SQRT_2,
        0.5297315471796477,
        0.8408964152537145,
    ]),
    f_start = Some("-0.4096");
    objective(x) { -x[0] * x[1] * x[2] * x[3] }
    constraints(x, g) {
        g[0] = x[0].powi(3) + x[1] * x[1] - 1.0;
        g[1] = x[0] * x[0] * x[3] - x[2];
        g[2] = x[3] * x[3] - x[1];
    }
}
