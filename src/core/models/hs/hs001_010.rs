//! HS001–HS010 (Hock & Schittkowski 1981, problems 1–10): two-variable problems —
//! Rosenbrock's function with bounds, small bound-constrained and equality-constrained
//! problems, and one inequality-constrained problem.

use super::{INF, fill, hs_problem};

/// Rosenbrock's function 100 (x2 − x1²)² + (1 − x1)², generic over the scalar.
pub(crate) fn rosenbrock<D: crate::ad::Scalar>(x1: D, x2: D) -> D {
    let a = x2 - x1 * x1;
    let b = -x1 + 1.0;
    a * a * 100.0 + b * b
}

hs_problem! {
    /// HS001 (bounds): Rosenbrock's function with x2 ≥ −1.5; f* = 0 at (1, 1) (HS 1981, no. 1).
    Hs001 = "hs001", Bounds;
    n = 2, m = 0;
    start = vec![-2.0, 1.0];
    x_bounds = vec![-INF, -1.5], fill(2, INF);
    g_bounds = vec![], vec![];
    f_star = 0.0, x_star = Some(&[1.0, 1.0]), f_start = Some("909");
    objective(x) { rosenbrock(x[0], x[1]) }
    constraints(x, g) {}
}

hs_problem! {
    /// HS002 (bounds): Rosenbrock's function with x2 ≥ 1.5; f* = 0.0504261879 (HS 1981, no. 2).
    Hs002 = "hs002", Bounds;
    n = 2, m = 0;
    start = vec![-2.0, 1.0];
    x_bounds = vec![-INF, 1.5], fill(2, INF);
    g_bounds = vec![], vec![];
    f_star = 0.0504261879, x_star = Some(&[1.224370749, 1.5]), f_start = Some("909");
    objective(x) { rosenbrock(x[0], x[1]) }
    constraints(x, g) {}
}

hs_problem! {
    /// HS003 (bounds): x2 + 1e-5 (x2 − x1)² with x2 ≥ 0; f* = 0 at (0, 0) (HS 1981, no. 3).
    Hs003 = "hs003", Bounds;
    n = 2, m = 0;
    start = vec![10.0, 1.0];
    x_bounds = vec![-INF, 0.0], fill(2, INF);
    g_bounds = vec![], vec![];
    f_star = 0.0, x_star = Some(&[0.0, 0.0]), f_start = Some("1.00081");
    objective(x) { x[1] + (x[1] - x[0]).powi(2) * 1e-5 }
    constraints(x, g) {}
}

hs_problem! {
    /// HS004 (bounds): (x1 + 1)³/3 + x2 with x1 ≥ 1, x2 ≥ 0; f* = 8/3 (HS 1981, no. 4).
    Hs004 = "hs004", Bounds;
    n = 2, m = 0;
    start = vec![1.125, 0.125];
    x_bounds = vec![1.0, 0.0], fill(2, INF);
    g_bounds = vec![], vec![];
    f_star = 8.0 / 3.0, x_star = Some(&[1.0, 0.0]), f_start = Some("3.323568");
    objective(x) { (x[0] + 1.0).powi(3) / 3.0 + x[1] }
    constraints(x, g) {}
}

hs_problem! {
    /// HS005 (bounds): McCormick's function sin(x1 + x2) + (x1 − x2)² − 1.5 x1 + 2.5 x2 + 1 on a
    /// box; f* = −√3/2 − π/3 (HS 1981, no. 5).
    Hs005 = "hs005", Bounds;
    n = 2, m = 0;
    start = vec![0.0, 0.0];
    x_bounds = vec![-1.5, -3.0], vec![4.0, 3.0];
    g_bounds = vec![], vec![];
    f_star = -0.8660254037844386 - std::f64::consts::FRAC_PI_3,
    x_star = Some(&[
        0.5 - std::f64::consts::FRAC_PI_3,
        -0.5 - std::f64::consts::FRAC_PI_3,
    ]),
    f_start = Some("1");
    objective(x) {
        (x[0] + x[1]).sin() + (x[0] - x[1]).powi(2) - x[0] * 1.5 + x[1] * 2.5 + 1.0
    }
    constraints(x, g) {}
}

hs_problem! {
    /// HS006 (equality): (1 − x1)² s.t. 10 (x2 − x1²) = 0; f* = 0 at (1, 1) (HS 1981, no. 6).
    Hs006 = "hs006", Equality;
    n = 2, m = 1;
    start = vec![-1.2, 1.0];
    x_bounds = fill(2, -INF), fill(2, INF);
    g_bounds = vec![0.0], vec![0.0];
    f_star = 0.0, x_star = Some(&[1.0, 1.0]), f_start = Some("4.84");
    objective(x) { (-x[0] + 1.0).powi(2) }
    constraints(x, g) {
        g[0] = (x[1] - x[0] * x[0]) * 10.0;
    }
}

hs_problem! {
    /// HS007 (equality): ln(1 + x1²) − x2 s.t. (1 + x1²)² + x2² = 4; f* = −√3 (HS 1981, no. 7).
    Hs007 = "hs007", Equality;
    n = 2, m = 1;
    start = vec![2.0, 2.0];
    x_bounds = fill(2, -INF), fill(2, INF);
    g_bounds = vec![0.0], vec![0.0];
    f_star = -1.7320508075688772, x_star = Some(&[0.0, 1.7320508075688772]),
    f_start = Some("-0.39056");
    objective(x) { (x[0] * x[0] + 1.0).ln() - x[1] }
    constraints(x, g) {
        g[0] = (x[0] * x[0] + 1.0).powi(2) + x[1] * x[1] - 4.0;
    }
}

hs_problem! {
    /// HS008 (equality): constant objective −1 s.t. x1² + x2² = 25, x1 x2 = 9 (a feasibility
    /// problem); f* = −1 (HS 1981, no. 8).
    Hs008 = "hs008", Equality;
    n = 2, m = 2;
    start = vec![2.0, 1.0];
    x_bounds = fill(2, -INF), fill(2, INF);
    g_bounds = vec![0.0, 0.0], vec![0.0, 0.0];
    f_star = -1.0, x_star = Some(&[4.601594917683296, 1.9558436066187048]), f_start = Some("-1");
    objective(x) { x[0] * 0.0 - 1.0 }
    constraints(x, g) {
        g[0] = x[0] * x[0] + x[1] * x[1] - 25.0;
        g[1] = x[0] * x[1] - 9.0;
    }
}

hs_problem! {
    /// HS009 (equality): sin(π x1/12) cos(π x2/16) s.t. 4 x1 − 3 x2 = 0; f* = −0.5 at
    /// (12k − 3, 16k − 4) (HS 1981, no. 9).
    Hs009 = "hs009", Equality;
    n = 2, m = 1;
    start = vec![0.0, 0.0];
    x_bounds = fill(2, -INF), fill(2, INF);
    g_bounds = vec![0.0], vec![0.0];
    f_star = -0.5, x_star = Some(&[-3.0, -4.0]), f_start = Some("0");
    objective(x) {
        (x[0] * (std::f64::consts::PI / 12.0)).sin() * (x[1] * (std::f64::consts::PI / 16.0)).cos()
    }
    constraints(x, g) {
        g[0] = x[0] * 4.0 - x[1] * 3.0;
    }
}

hs_problem! {
    /// HS010 (inequality): x1 − x2 s.t. −3 x1² + 2 x1 x2 − x2² + 1 ≥ 0; f* = −1 at (0, 1)
    /// (HS 1981, no. 10).
    Hs010 = "hs010", Inequality;
    n = 2, m = 1;
    start = vec![-10.0, 10.0];
    x_bounds = fill(2, -INF), fill(2, INF);
    g_bounds = vec![0.0], vec![INF];
    f_star = -1.0, x_star = Some(&[0.0, 1.0]), f_start = Some("-20");
    objective(x) { x[0] - x[1] }
    constraints(x, g) {
        g[0] = x[0] * x[0] * -3.0 + x[0] * x[1] * 2.0 - x[1] * x[1] + 1.0;
    }
}
