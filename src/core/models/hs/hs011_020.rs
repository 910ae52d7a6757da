//! HS011–HS020 (Hock & Schittkowski 1981, problems 11–20): two-variable problems with
//! inequality constraints, several on Rosenbrock's function.

use super::hs001_010::rosenbrock;
use super::{INF, fill, hs_problem};

hs_problem! {
    /// HS011 (inequality): (x1 − 5)² + x2² − 25 s.t. x2 ≥ x1²; f* = −8.498464223 (HS 1981, no. 11).
    Hs011 = "hs011", Inequality;
    n = 2, m = 1;
    start = vec![4.9, 0.1];
    x_bounds = fill(2, -INF), fill(2, INF);
    g_bounds = vec![0.0], vec![INF];
    f_star = -8.498464223, x_star = Some(&[1.234772825, 1.524663929]), f_start = Some("-24.98");
    objective(x) { (x[0] - 5.0).powi(2) + x[1] * x[1] - 25.0 }
    constraints(x, g) {
        g[0] = -x[0] * x[0] + x[1];
    }
}

hs_problem! {
    /// HS012 (inequality): 0.5 x1² + x2² − x1 x2 − 7 x1 − 7 x2 s.t. 25 − 4 x1² − x2² ≥ 0;
    /// f* = −30 at (2, 3) (HS 1981, no. 12).
    Hs012 = "hs012", Inequality;
    n = 2, m = 1;
    start = vec![0.0, 0.0];
    x_bounds = fill(2, -INF), fill(2, INF);
    g_bounds = vec![0.0], vec![INF];
    f_star = -30.0, x_star = Some(&[2.0, 3.0]), f_start = Some("0");
    objective(x) {
        x[0] * x[0] * 0.5 + x[1] * x[1] - x[0] * x[1] - x[0] * 7.0 - x[1] * 7.0
    }
    constraints(x, g) {
        g[0] = -x[0] * x[0] * 4.0 - x[1] * x[1] + 25.0;
    }
}

hs_problem! {
    /// HS013 (inequality): (x1 − 2)² + x2² s.t. (1 − x1)³ − x2 ≥ 0, x ≥ 0 (the optimum (1, 0)
    /// is not a KKT point); f* = 1 (HS 1981, no. 13).
    Hs013 = "hs013", Inequality;
    n = 2, m = 1;
    start = vec![-2.0, -2.0];
    x_bounds = fill(2, 0.0), fill(2, INF);
    g_bounds = vec![0.0], vec![INF];
    f_star = 1.0, x_star = Some(&[1.0, 0.0]), f_start = Some("20");
    objective(x) { (x[0] - 2.0).powi(2) + x[1] * x[1] }
    constraints(x, g) {
        g[0] = (-x[0] + 1.0).powi(3) - x[1];
    }
}

hs_problem! {
    /// HS014 (mixed): (x1 − 2)² + (x2 − 1)² s.t. 1 − x1²/4 − x2² ≥ 0, x1 − 2 x2 + 1 = 0;
    /// f* = 9 − 2.875 √7 (HS 1981, no. 14).
    Hs014 = "hs014", Mixed;
    n = 2, m = 2;
    start = vec![2.0, 2.0];
    x_bounds = fill(2, -INF), fill(2, INF);
    g_bounds = vec![0.0, 0.0], vec![INF, 0.0];
    f_star = 1.393464980689302,
    x_star = Some(&[0.8228756555322954, 0.9114378277661477]),
    f_start = Some("1");
    objective(x) { (x[0] - 2.0).powi(2) + (x[1] - 1.0).powi(2) }
    constraints(x, g) {
        g[0] = -x[0] * x[0] * 0.25 - x[1] * x[1] + 1.0;
        g[1] = x[0] - x[1] * 2.0 + 1.0;
    }
}

hs_problem! {
    /// HS015 (inequality): Rosenbrock s.t. x1 x2 ≥ 1, x1 + x2² ≥ 0, x1 ≤ 0.5; f* = 306.5
    /// (HS 1981, no. 15).
    Hs015 = "hs015", Inequality;
    n = 2, m = 2;
    start = vec![-2.0, 1.0];
    x_bounds = fill(2, -INF), vec![0.5, INF];
    g_bounds = fill(2, 0.0), fill(2, INF);
    f_star = 306.5, x_star = Some(&[0.5, 2.0]), f_start = Some("909");
    objective(x) { rosenbrock(x[0], x[1]) }
    constraints(x, g) {
        g[0] = x[0] * x[1] - 1.0;
        g[1] = x[0] + x[1] * x[1];
    }
}

hs_problem! {
    /// HS016 (inequality): Rosenbrock s.t. x1 + x2² ≥ 0, x1² + x2 ≥ 0, −2 ≤ x1 ≤ 0.5, x2 ≤ 1;
    /// f* = 0.25 (HS 1981, no. 16).
    Hs016 = "hs016", Inequality;
    n = 2, m = 2;
    start = vec![-2.0, 1.0];
    x_bounds = vec![-2.0, -INF], vec![0.5, 1.0];
    g_bounds = fill(2, 0.0), fill(2, INF);
    f_star = 0.25, x_star = Some(&[0.5, 0.25]), f_start = Some("909");
    objective(x) { rosenbrock(x[0], x[1]) }
    constraints(x, g) {
        g[0] = x[0] + x[1] * x[1];
        g[1] = x[0] * x[0] + x[1];
    }
}

hs_problem! {
    /// HS017 (inequality): Rosenbrock s.t. x2² − x1 ≥ 0, x1² − x2 ≥ 0, −0.5 ≤ x1 ≤ 0.5, x2 ≤ 1;
    /// f* = 1 at (0, 0) (HS 1981, no. 17).
    Hs017 = "hs017", Inequality;
    n = 2, m = 2;
    start = vec![-2.0, 1.0];
    x_bounds = vec![-0.5, -INF], vec![0.5, 1.0];
    g_bounds = fill(2, 0.0), fill(2, INF);
    f_star = 1.0, x_star = Some(&[0.0, 0.0]), f_start = Some("909");
    objective(x) { rosenbrock(x[0], x[1]) }
    constraints(x, g) {
        g[0] = x[1] * x[1] - x[0];
        g[1] = x[0] * x[0] - x[1];
    }
}

hs_problem! {
    /// HS018 (inequality): 0.01 x1² + x2² s.t. x1 x2 ≥ 25, x1² + x2² ≥ 25, 2 ≤ x1 ≤ 50,
    /// 0 ≤ x2 ≤ 50; f* = 5 at (√250, √2.5) (HS 1981, no. 18).
    Hs018 = "hs018", Inequality;
    n = 2, m = 2;
    start = vec![2.0, 2.0];
    x_bounds = vec![2.0, 0.0], vec![50.0, 50.0];
    g_bounds = fill(2, 0.0), fill(2, INF);
    f_star = 5.0, x_star = Some(&[15.811388300841896, 1.5811388300841898]), f_start = Some("4.04");
    objective(x) { x[0] * x[0] * 0.01 + x[1] * x[1] }
    constraints(x, g) {
        g[0] = x[0] * x[1] - 25.0;
        g[1] = x[0] * x[0] + x[1] * x[1] - 25.0;
    }
}

hs_problem! {
    /// HS019 (inequality): (x1 − 10)³ + (x2 − 20)³ outside one disc and inside another,
    /// 13 ≤ x1 ≤ 100, 0 ≤ x2 ≤ 100; f* = −6961.81381 (HS 1981, no. 19).
    Hs019 = "hs019", Inequality;
    n = 2, m = 2;
    start = vec![20.1, 5.84];
    x_bounds = vec![13.0, 0.0], vec![100.0, 100.0];
    g_bounds = fill(2, 0.0), fill(2, INF);
    f_star = -6961.81381, x_star = Some(&[14.095, 0.84296079]), f_start = Some("-1808.858");
    objective(x) { (x[0] - 10.0).powi(3) + (x[1] - 20.0).powi(3) }
    constraints(x, g) {
        g[0] = (x[0] - 5.0).powi(2) + (x[1] - 5.0).powi(2) - 100.0;
        g[1] = -(x[1] - 5.0).powi(2) - (x[0] - 6.0).powi(2) + 82.81;
    }
}

hs_problem! {
    /// HS020 (inequality): Rosenbrock s.t. x2 + x1² ≥ 0, x1 + x2² ≥ 0, x1² + x2² ≥ 1,
    /// −0.5 ≤ x1 ≤ 0.5; f* = 81.5 − 25√3 (HS 1981, no. 20).
    Hs020 = "hs020", Inequality;
    n = 2, m = 3;
    start = vec![-2.0, 1.0];
    x_bounds = vec![-0.5, -INF], vec![0.5, INF];
    g_bounds = fill(3, 0.0), fill(3, INF);
    f_star = 38.19872981077807, x_star = Some(&[0.5, 0.8660254037844386]), f_start = Some("909");
    objective(x) { rosenbrock(x[0], x[1]) }
    constraints(x, g) {
        g[0] = x[1] + x[0] * x[0];
        g[1] = x[0] + x[1] * x[1];
        g[2] = x[0] * x[0] + x[1] * x[1] - 1.0;
    }
}
