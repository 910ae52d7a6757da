//! HS021–HS030 (Hock & Schittkowski 1981, problems 21–30): two- and three-variable problems
//! with inequality and equality constraints.

use super::{INF, fill, hs_problem};

hs_problem! {
    /// HS021 (inequality): 0.01 x1² + x2² − 100 s.t. 10 x1 − x2 ≥ 10, 2 ≤ x1 ≤ 50,
    /// −50 ≤ x2 ≤ 50 (a convex QP); f* = −99.96 (HS 1981, no. 21).
    Hs021 = "hs021", Inequality;
    n = 2, m = 1;
    start = vec![-1.0, -1.0];
    x_bounds = vec![2.0, -50.0], vec![50.0, 50.0];
    g_bounds = vec![0.0], vec![INF];
    f_star = -99.96, x_star = Some(&[2.0, 0.0]), f_start = Some("-98.99");
    objective(x) { x[0] * x[0] * 0.01 + x[1] * x[1] - 100.0 }
    constraints(x, g) {
        g[0] = x[0] * 10.0 - x[1] - 10.0;
    }
}

hs_problem! {
    /// HS022 (inequality): (x1 − 2)² + (x2 − 1)² s.t. x1 + x2 ≤ 2, x2 ≥ x1²; f* = 1
    /// (HS 1981, no. 22).
    Hs022 = "hs022", Inequality;
    n = 2, m = 2;
    start = vec![2.0, 2.0];
    x_bounds = fill(2, -INF), fill(2, INF);
    g_bounds = fill(2, 0.0), fill(2, INF);
    f_star = 1.0, x_star = Some(&[1.0, 1.0]), f_start = Some("1");
    objective(x) { (x[0] - 2.0).powi(2) + (x[1] - 1.0).powi(2) }
    constraints(x, g) {
        g[0] = -x[0] - x[1] + 2.0;
        g[1] = -x[0] * x[0] + x[1];
    }
}

hs_problem! {
    /// HS023 (inequality): x1² + x2² s.t. five nonlinear inequalities, −50 ≤ x ≤ 50; f* = 2
    /// (HS 1981, no. 23).
    Hs023 = "hs023", Inequality;
    n = 2, m = 5;
    start = vec![3.0, 1.0];
    x_bounds = fill(2, -50.0), fill(2, 50.0);
    g_bounds = fill(5, 0.0), fill(5, INF);
    f_star = 2.0, x_star = Some(&[1.0, 1.0]), f_start = Some("10");
    objective(x) { x[0] * x[0] + x[1] * x[1] }
    constraints(x, g) {
        g[0] = x[0] + x[1] - 1.0;
        g[1] = x[0] * x[0] + x[1] * x[1] - 1.0;
        g[2] = x[0] * x[0] * 9.0 + x[1] * x[1] - 9.0;
        g[3] = x[0] * x[0] - x[1];
        g[4] = x[1] * x[1] - x[0];
    }
}

hs_problem! {
    /// HS024 (inequality): ((x1 − 3)² − 9) x2³ / (27 √3) on a triangle, x ≥ 0; f* = −1 at (3, √3)
    /// (HS 1981, no. 24).
    Hs024 = "hs024", Inequality;
    n = 2, m = 3;
    start = vec![1.0, 0.5];
    x_bounds = fill(2, 0.0), fill(2, INF);
    g_bounds = fill(3, 0.0), fill(3, INF);
    f_star = -1.0, x_star = Some(&[3.0, 1.7320508075688772]), f_start = Some("-0.01336459");
    objective(x) {
        ((x[0] - 3.0).powi(2) - 9.0) * x[1].powi(3) / (27.0 * 3f64.sqrt())
    }
    constraints(x, g) {
        let s3 = 3f64.sqrt();
        g[0] = x[0] / s3 - x[1];
        g[1] = x[0] + x[1] * s3;
        g[2] = -x[0] - x[1] * s3 + 6.0;
    }
}

hs_problem! {
    /// HS026 (equality): (x1 − x2)² + (x2 − x3)⁴ s.t. (1 + x2²) x1 + x3⁴ = 3; f* = 0 at (1, 1, 1)
    /// (HS 1981, no. 26).
    Hs026 = "hs026", Equality;
    n = 3, m = 1;
    start = vec![-2.6, 2.0, 2.0];
    x_bounds = fill(3, -INF), fill(3, INF);
    g_bounds = vec![0.0], vec![0.0];
    f_star = 0.0, x_star = Some(&[1.0, 1.0, 1.0]), f_start = Some("21.16");
    objective(x) { (x[0] - x[1]).powi(2) + (x[1] - x[2]).powi(4) }
    constraints(x, g) {
        g[0] = (x[1] * x[1] + 1.0) * x[0] + x[2].powi(4) - 3.0;
    }
}

hs_problem! {
    /// HS027 (equality): 0.01 (x1 − 1)² + (x2 − x1²)² s.t. x1 + x3² + 1 = 0; f* = 0.04
    /// (HS 1981, no. 27).
    Hs027 = "hs027", Equality;
    n = 3, m = 1;
    start = vec![2.0, 2.0, 2.0];
    x_bounds = fill(3, -INF), fill(3, INF);
    g_bounds = vec![0.0], vec![0.0];
    f_star = 0.04, x_star = Some(&[-1.0, 1.0, 0.0]), f_start = Some("4.01");
    objective(x) { (x[0] - 1.0).powi(2) * 0.01 + (x[1] - x[0] * x[0]).powi(2) }
    constraints(x, g) {
        g[0] = x[0] + x[2] * x[2] + 1.0;
    }
}

hs_problem! {
    /// HS028 (equality): (x1 + x2)² + (x2 + x3)² s.t. x1 + 2 x2 + 3 x3 = 1; f* = 0
    /// (HS 1981, no. 28).
    Hs028 = "hs028", Equality;
    n = 3, m = 1;
    start = vec![-4.0, 1.0, 1.0];
    x_bounds = fill(3, -INF), fill(3, INF);
    g_bounds = vec![0.0], vec![0.0];
    f_star = 0.0, x_star = Some(&[0.5, -0.5, 0.5]), f_start = Some("13");
    objective(x) { (x[0] + x[1]).powi(2) + (x[1] + x[2]).powi(2) }
    constraints(x, g) {
        g[0] = x[0] + x[1] * 2.0 + x[2] * 3.0 - 1.0;
    }
}

hs_problem! {
    /// HS029 (inequality): −x1 x2 x3 s.t. x1² + 2 x2² + 4 x3² ≤ 48; f* = −16√2 (HS 1981, no. 29).
    Hs029 = "hs029", Inequality;
    n = 3, m = 1;
    start = vec![1.0, 1.0, 1.0];
    x_bounds = fill(3, -INF), fill(3, INF);
    g_bounds = vec![0.0], vec![INF];
    f_star = -22.627416997969522,
    x_star = Some(&[4.0, 2.8284271247461903, 2.0]),
    f_start = Some("-1");
    objective(x) { -x[0] * x[1] * x[2] }
    constraints(x, g) {
        g[0] = -x[0] * x[0] - x[1] * x[1] * 2.0 - x[2] * x[2] * 4.0 + 48.0;
    }
}

hs_problem! {
    /// HS030 (inequality): x1² + x2² + x3² s.t. x1² + x2² ≥ 1, 1 ≤ x1 ≤ 10, −10 ≤ x2, x3 ≤ 10;
    /// f* = 1 (HS 1981, no. 30).
    Hs030 = "hs030", Inequality;
    n = 3, m = 1;
    start = vec![1.0, 1.0, 1.0];
    x_bounds = vec![1.0, -10.0, -10.0], fill(3, 10.0);
    g_bounds = vec![0.0], vec![INF];
    f_star = 1.0, x_star = Some(&[1.0, 0.0, 0.0]), f_start = Some("3");
    objective(x) { x[0] * x[0] + x[1] * x[1] + x[2] * x[2] }
    constraints(x, g) {
        g[0] = x[0] * x[0] + x[1] * x[1] - 1.0;
    }
}
