//! HS041–HS050 (Hock & Schittkowski 1981, problems 41–50): four- and five-variable problems,
//! mostly equality constrained, with the Rosen–Suzuki problem (HS043) and a bilinear
//! problem (HS044).

use super::{INF, fill, hs_problem};

hs_problem! {
    /// HS041 (equality): 2 − x1 x2 x3 s.t. x1 + 2 x2 + 2 x3 − x4 = 0 on a box; f* = 52/27
    /// (HS 1981, no. 41).
    Hs041 = "hs041", Equality;
    n = 4, m = 1;
    start = vec![2.0, 2.0, 2.0, 2.0];
    x_bounds = fill(4, 0.0), vec![1.0, 1.0, 1.0, 2.0];
    g_bounds = vec![0.0], vec![0.0];
    f_star = 52.0 / 27.0, x_star = Some(&[2.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0, 2.0]), f_start = Some("-6");
    objective(x) { -x[0] * x[1] * x[2] + 2.0 }
    constraints(x, g) {
        g[0] = x[0] + x[1] * 2.0 + x[2] * 2.0 - x[3];
    }
}

hs_problem! {
    /// HS042 (equality): Σ (x_i − i)² s.t. x1 = 2, x3² + x4² = 2; f* = 28 − 10√2
    /// (HS 1981, no. 42).
    Hs042 = "hs042", Equality;
    n = 4, m = 2;
    start = vec![1.0, 1.0, 1.0, 1.0];
    x_bounds = fill(4, -INF), fill(4, INF);
    g_bounds = fill(2, 0.0), fill(2, 0.0);
    f_star = 13.857864376269049,
    x_star = Some(&[2.0, 2.0, 0.848528137423857, 1.1313708498984762]),
    f_start = Some("14");
    objective(x) {
        (x[0] - 1.0).powi(2) + (x[1] - 2.0).powi(2) + (x[2] - 3.0).powi(2) + (x[3] - 4.0).powi(2)
    }
    constraints(x, g) {
        g[0] = x[0] - 2.0;
        g[1] = x[2] * x[2] + x[3] * x[3] - 2.0;
    }
}

hs_problem! {
    /// HS043 (inequality): the Rosen–Suzuki problem, a convex quadratic under three convex
    /// quadratic inequalities; f* = −44 (HS 1981, no. 43).
    Hs043 = "hs043", Inequality;
    n = 4, m = 3;
    start = vec![0.0, 0.0, 0.0, 0.0];
    x_bounds = fill(4, -INF), fill(4, INF);
    g_bounds = fill(3, 0.0), fill(3, INF);
    f_star = -44.0, x_star = Some(&[0.0, 1.0, 2.0, -1.0]), f_start = Some("0");
    objective(x) {
        x[0] * x[0] + x[1] * x[1] + x[2] * x[2] * 2.0 + x[3] * x[3]
            - x[0] * 5.0 - x[1] * 5.0 - x[2] * 21.0 + x[3] * 7.0
    }
    constraints(x, g) {
        let sq: [D; 4] = [x[0] * x[0], x[1] * x[1], x[2] * x[2], x[3] * x[3]];
        g[0] = -sq[0] - sq[1] - sq[2] - sq[3] - x[0] + x[1] - x[2] + x[3] + 8.0;
        g[1] = -sq[0] - sq[1] * 2.0 - sq[2] - sq[3] * 2.0 + x[0] + x[3] + 10.0;
        g[2] = -sq[0] * 2.0 - sq[1] - sq[2] - x[0] * 2.0 + x[1] + x[3] + 5.0;
    }
}

hs_problem! {
    /// HS044 (inequality): a bilinear objective under six linear inequalities, x ≥ 0;
    /// f* = −15 (HS 1981, no. 44).
    Hs044 = "hs044", Inequality;
    n = 4, m = 6;
    start = vec![0.0, 0.0, 0.0, 0.0];
    x_bounds = fill(4, 0.0), fill(4, INF);
    g_bounds = fill(6, 0.0), fill(6, INF);
    f_star = -15.0, x_star = Some(&[0.0, 3.0, 0.0, 4.0]), f_start = Some("0");
    objective(x) {
        x[0] - x[1] - x[2] - x[0] * x[2] + x[0] * x[3] + x[1] * x[2] - x[1] * x[3]
    }
    constraints(x, g) {
        g[0] = -x[0] - x[1] * 2.0 + 8.0;
        g[1] = -x[0] * 4.0 - x[1] + 12.0;
        g[2] = -x[0] * 3.0 - x[1] * 4.0 + 12.0;
        g[3] = -x[2] * 2.0 - x[3] + 8.0;
        g[4] = -x[2] - x[3] * 2.0 + 8.0;
        g[5] = -x[2] - x[3] + 5.0;
    }
}

hs_problem! {
    /// HS045 (bounds): 2 − x1 x2 x3 x4 x5 / 120 on 0 ≤ x_i ≤ i; f* = 1 (HS 1981, no. 45).
    Hs045 = "hs045", Bounds;
    n = 5, m = 0;
    start = vec![2.0; 5];
    x_bounds = fill(5, 0.0), vec![1.0, 2.0, 3.0, 4.0, 5.0];
    g_bounds = vec![], vec![];
    f_star = 1.0, x_star = Some(&[1.0, 2.0, 3.0, 4.0, 5.0]), f_start = Some("1.7333333");
    objective(x) { -x[0] * x[1] * x[2] * x[3] * x[4] / 120.0 + 2.0 }
    constraints(x, g) {}
}

hs_problem! {
    /// HS046 (equality): (x1 − x2)² + (x3 − 1)² + (x4 − 1)⁴ + (x5 − 1)⁶ s.t. two nonlinear
    /// equalities (one with a sine); f* = 0 (HS 1981, no. 46).
    Hs046 = "hs046", Equality;
    n = 5, m = 2;
    start = vec![0.5 * std::f64::consts::SQRT_2, 1.75, 0.5, 2.0, 2.0];
    x_bounds = fill(5, -INF), fill(5, INF);
    g_bounds = fill(2, 0.0), fill(2, 0.0);
    f_star = 0.0, x_star = Some(&[1.0; 5]), f_start = Some("3.33763");
    objective(x) {
        (x[0] - x[1]).powi(2) + (x[2] - 1.0).powi(2) + (x[3] - 1.0).powi(4) + (x[4] - 1.0).powi(6)
    }
    constraints(x, g) {
        g[0] = x[0] * x[0] * x[3] + (x[3] - x[4]).sin() - 1.0;
        g[1] = x[1] + x[2].powi(4) * x[3] * x[3] - 2.0;
    }
}

hs_problem! {
    /// HS047 (equality): (x1 − x2)² + (x2 − x3)³ + (x3 − x4)⁴ + (x4 − x5)⁴ s.t. three
    /// polynomial equalities; f* = 0 (HS 1981, no. 47).
    Hs047 = "hs047", Equality;
    n = 5, m = 3;
    start = vec![
        2.0,
        std::f64::consts::SQRT_2,
        -1.0,
        2.0 - std::f64::consts::SQRT_2,
        0.5,
    ];
    x_bounds = fill(5, -INF), fill(5, INF);
    g_bounds = fill(3, 0.0), fill(3, 0.0);
    f_star = 0.0, x_star = Some(&[1.0; 5]), f_start = Some("20.7381");
    objective(x) {
        (x[0] - x[1]).powi(2) + (x[1] - x[2]).powi(3) + (x[2] - x[3]).powi(4) + (x[3] - x[4]).powi(4)
    }
    constraints(x, g) {
        g[0] = x[0] + x[1] * x[1] + x[2].powi(3) - 3.0;
        g[1] = x[1] - x[2] * x[2] + x[3] - 1.0;
        g[2] = x[0] * x[4] - 1.0;
    }
}

hs_problem! {
    /// HS048 (equality): (x1 − 1)² + (x2 − x3)² + (x4 − x5)² s.t. two linear equalities; f* = 0
    /// (HS 1981, no. 48).
    Hs048 = "hs048", Equality;
    n = 5, m = 2;
    start = vec![3.0, 5.0, -3.0, 2.0, -2.0];
    x_bounds = fill(5, -INF), fill(5, INF);
    g_bounds = fill(2, 0.0), fill(2, 0.0);
    f_star = 0.0, x_star = Some(&[1.0; 5]), f_start = Some("84");
    objective(x) { (x[0] - 1.0).powi(2) + (x[1] - x[2]).powi(2) + (x[3] - x[4]).powi(2) }
    constraints(x, g) {
        g[0] = x[0] + x[1] + x[2] + x[3] + x[4] - 5.0;
        g[1] = x[2] - (x[3] + x[4]) * 2.0 + 3.0;
    }
}

hs_problem! {
    /// HS049 (equality): (x1 − x2)² + (x3 − 1)² + (x4 − 1)⁴ + (x5 − 1)⁶ s.t. two linear
    /// equalities; f* = 0 (HS 1981, no. 49).
    Hs049 = "hs049", Equality;
    n = 5, m = 2;
    start = vec![10.0, 7.0, 2.0, -3.0, 0.8];
    x_bounds = fill(5, -INF), fill(5, INF);
    g_bounds = fill(2, 0.0), fill(2, 0.0);
    f_star = 0.0, x_star = Some(&[1.0; 5]), f_start = Some("266.0");
    objective(x) {
        (x[0] - x[1]).powi(2) + (x[2] - 1.0).powi(2) + (x[3] - 1.0).powi(4) + (x[4] - 1.0).powi(6)
    }
    constraints(x, g) {
        g[0] = x[0] + x[1] + x[2] + x[3] * 4.0 - 7.0;
        g[1] = x[2] + x[4] * 5.0 - 6.0;
    }
}

hs_problem! {
    /// HS050 (equality): (x1 − x2)² + (x2 − x3)² + (x3 − x4)⁴ + (x4 − x5)² s.t. three linear
    /// equalities; f* = 0 (HS 1981, no. 50).
    Hs050 = "hs050", Equality;
    n = 5, m = 3;
    start = vec![35.0, -31.0, 11.0, 5.0, -5.0];
    x_bounds = fill(5, -INF), fill(5, INF);
    g_bounds = fill(3, 0.0), fill(3, 0.0);
    f_star = 0.0, x_star = Some(&[1.0; 5]), f_start = Some("7516");
    objective(x) {
        (x[0] - x[1]).powi(2) + (x[1] - x[2]).powi(2) + (x[2] - x[3]).powi(4) + (x[3] - x[4]).powi(2)
    }
    constraints(x, g) {
        g[0] = x[0] + x[1] * 2.0 + x[2] * 3.0 - 6.0;
        g[1] = x[1] + x[2] * 2.0 + x[3] * 3.0 - 6.0;
        g[2] = x[2] + x[3] * 2.0 + x[4] * 3.0 - 6.0;
    }
}
