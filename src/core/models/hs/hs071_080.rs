//! HS071–HS080 (Hock & Schittkowski 1981, problems 71–80, a selection): HS071 (the model
//! lives in [`crate::models::Hs071`]; its reference values are here), a reliability design
//! problem (HS072), a cattle-feed blend (HS073), an electrical-network problem (HS074), a
//! convex QP (HS076) and five-variable equality-constrained problems (HS077–HS080).

use super::{INF, Kind, Reference, fill, hs_problem};

pub use crate::models::Hs071;

impl Hs071 {
    /// The published reference values (HS 1981, no. 71): f* = 17.0140173 at
    /// (1, 4.7429994, 3.8211503, 1.3794082); f(x0) = 16.
    pub const REFERENCE: Reference = Reference {
        f_star: 17.0140173,
        x_star: Some(&[1.0, 4.7429994, 3.8211503, 1.3794082]),
        f_start: Some("16"),
        kind: Kind::Mixed,
    };
}

hs_problem! {
    /// HS072 (inequality): 1 + Σ x_i s.t. two reciprocal (posynomial) inequalities,
    /// 0.001 ≤ x_i ≤ (5 − i)·1e5; f* = 727.67937 (HS 1981, no. 72).
    Hs072 = "hs072", Inequality;
    n = 4, m = 2;
    start = vec![1.0; 4];
    x_bounds = fill(4, 0.001), vec![4e5, 3e5, 2e5, 1e5];
    g_bounds = fill(2, 0.0), fill(2, INF);
    f_star = 727.67937, x_star = Some(&[193.4071, 179.5475, 185.0186, 168.7062]), f_start = Some("5");
    objective(x) { x[0] + x[1] + x[2] + x[3] + 1.0 }
    constraints(x, g) {
        let r: [D; 4] = [x[0].recip(), x[1].recip(), x[2].recip(), x[3].recip()];
        g[0] = -r[0] * 4.0 - r[1] * 2.25 - r[2] - r[3] * 0.25 + 0.0401;
        g[1] = -r[0] * 0.16 - r[1] * 0.36 - (r[2] + r[3]) * 0.64 + 0.010085;
    }
}

hs_problem! {
    /// HS073 (mixed): cattle-feed cost 24.55 x1 + 26.75 x2 + 39 x3 + 40.5 x4 s.t. a linear and
    /// a chance-constraint (square-root) inequality and Σ x_i = 1, x ≥ 0; f* = 29.894378
    /// (HS 1981, no. 73).
    Hs073 = "hs073", Mixed;
    n = 4, m = 3;
    start = vec![1.0; 4];
    x_bounds = fill(4, 0.0), fill(4, INF);
    g_bounds = fill(3, 0.0), vec![INF, INF, 0.0];
    f_star = 29.894378, x_star = Some(&[0.6355216, 0.0, 0.3127019, 0.05177655]), f_start = Some("130.8");
    objective(x) { x[0] * 24.55 + x[1] * 26.75 + x[2] * 39.0 + x[3] * 40.5 }
    constraints(x, g) {
        g[0] = x[0] * 2.3 + x[1] * 5.6 + x[2] * 11.1 + x[3] * 1.3 - 5.0;
        let q = x[0] * x[0] * 0.28 + x[1] * x[1] * 0.19 + x[2] * x[2] * 20.5 + x[3] * x[3] * 0.62;
        g[1] = x[0] * 12.0 + x[1] * 11.9 + x[2] * 41.8 + x[3] * 52.1 - 21.0 - q.sqrt() * 1.645;
        g[2] = x[0] + x[1] + x[2] + x[3] - 1.0;
    }
}

hs_problem! {
    /// HS074 (mixed): 3 x1 + 1e-6 x1³ + 2 x2 + (2e-6/3) x2³ s.t. |x3 − x4| ≤ 0.55 and three
    /// trigonometric network equalities on a box; f* = 5126.4981 (HS 1981, no. 74).
    Hs074 = "hs074", Mixed;
    n = 4, m = 5;
    start = vec![0.0; 4];
    x_bounds = vec![0.0, 0.0, -0.55, -0.55], vec![1200.0, 1200.0, 0.55, 0.55];
    g_bounds = fill(5, 0.0), vec![INF, INF, 0.0, 0.0, 0.0];
    f_star = 5126.4981,
    x_star = Some(&[679.9453, 1026.067, 0.1188764, -0.3962336]),
    f_start = Some("0");
    objective(x) {
        x[0] * 3.0 + x[0].powi(3) * 1e-6 + x[1] * 2.0 + x[1].powi(3) * (2e-6 / 3.0)
    }
    constraints(x, g) {
        g[0] = x[3] - x[2] + 0.55;
        g[1] = x[2] - x[3] + 0.55;
        g[2] = (-x[2] - 0.25).sin() * 1000.0 + (-x[3] - 0.25).sin() * 1000.0 + 894.8 - x[0];
        g[3] = (x[2] - 0.25).sin() * 1000.0 + (x[2] - x[3] - 0.25).sin() * 1000.0 + 894.8 - x[1];
        g[4] = (x[3] - 0.25).sin() * 1000.0 + (x[3] - x[2] - 0.25).sin() * 1000.0 + 1294.8;
    }
}

hs_problem! {
    /// HS076 (inequality): a convex QP under three linear inequalities, x ≥ 0; f* = −103/22
    /// (HS 1981, no. 76).
    Hs076 = "hs076", Inequality;
    n = 4, m = 3;
    start = vec![0.5; 4];
    x_bounds = fill(4, 0.0), fill(4, INF);
    g_bounds = fill(3, 0.0), fill(3, INF);
    f_star = -103.0 / 22.0,
    x_star = Some(&[3.0 / 11.0, 23.0 / 11.0, 0.0, 6.0 / 11.0]),
    f_start = Some("-1.25");
    objective(x) {
        x[0] * x[0] + x[1] * x[1] * 0.5 + x[2] * x[2] + x[3] * x[3] * 0.5 - x[0] * x[2]
            + x[2] * x[3]
            - x[0]
            - x[1] * 3.0
            + x[2]
            - x[3]
    }
    constraints(x, g) {
        g[0] = -x[0] - x[1] * 2.0 - x[2] - x[3] + 5.0;
        g[1] = -x[0] * 3.0 - x[1] - x[2] * 2.0 + x[3] + 4.0;
        g[2] = x[1] + x[2] * 4.0 - 1.5;
    }
}

hs_problem! {
    /// HS077 (equality): (x1 − 1)² + (x1 − x2)² + (x3 − 1)² + (x4 − 1)⁴ + (x5 − 1)⁶ s.t. two
    /// nonlinear equalities; f* = 0.24150513 (HS 1981, no. 77).
    Hs077 = "hs077", Equality;
    n = 5, m = 2;
    start = vec![2.0; 5];
    x_bounds = fill(5, -INF), fill(5, INF);
    g_bounds = fill(2, 0.0), fill(2, 0.0);
    f_star = 0.24150513,
    x_star = Some(&[1.166172, 1.182111, 1.380257, 1.506036, 0.6109203]),
    f_start = Some("4");
    objective(x) {
        (x[0] - 1.0).powi(2)
            + (x[0] - x[1]).powi(2)
            + (x[2] - 1.0).powi(2)
            + (x[3] - 1.0).powi(4)
            + (x[4] - 1.0).powi(6)
    }
    constraints(x, g) {
        g[0] = x[0] * x[0] * x[3] + (x[3] - x[4]).sin() - 2.0 * std::f64::consts::SQRT_2;
        g[1] = x[1] + x[2].powi(4) * x[3] * x[3] - 8.0 - std::f64::consts::SQRT_2;
    }
}

/// The three equalities of HS078, HS080 and HS081.
pub(crate) fn hs078_constraints<D: crate::ad::Scalar>(x: &[D], g: &mut [D]) {
    g[0] = x.iter().map(|&xi| xi * xi).sum::<D>() - 10.0;
    g[1] = x[1] * x[2] - x[3] * x[4] * 5.0;
    g[2] = x[0].powi(3) + x[1].powi(3) + 1.0;
}

hs_problem! {
    /// HS078 (equality): x1 x2 x3 x4 x5 s.t. three polynomial equalities; f* = −2.91970041
    /// (HS 1981, no. 78).
    Hs078 = "hs078", Equality;
    n = 5, m = 3;
    start = vec![-2.0, 1.5, 2.0, -1.0, -1.0];
    x_bounds = fill(5, -INF), fill(5, INF);
    g_bounds = fill(3, 0.0), fill(3, 0.0);
    f_star = -2.91970041,
    x_star = Some(&[-1.717142, 1.595708, 1.827248, -0.7636429, -0.7636435]),
    f_start = Some("-6");
    objective(x) { x[0] * x[1] * x[2] * x[3] * x[4] }
    constraints(x, g) { hs078_constraints(x, g); }
}

hs_problem! {
    /// HS079 (equality): (x1 − 1)² + (x1 − x2)² + (x2 − x3)² + (x3 − x4)⁴ + (x4 − x5)⁴ s.t.
    /// three polynomial equalities; f* = 0.0787768209 (HS 1981, no. 79).
    Hs079 = "hs079", Equality;
    n = 5, m = 3;
    start = vec![2.0; 5];
    x_bounds = fill(5, -INF), fill(5, INF);
    g_bounds = fill(3, 0.0), fill(3, 0.0);
    f_star = 0.0787768209,
    x_star = Some(&[1.191127, 1.362603, 1.472818, 1.635017, 1.679081]),
    f_start = Some("1");
    objective(x) {
        (x[0] - 1.0).powi(2)
            + (x[0] - x[1]).powi(2)
            + (x[1] - x[2]).powi(2)
            + (x[2] - x[3]).powi(4)
            + (x[3] - x[4]).powi(4)
    }
    constraints(x, g) {
        let s2 = std::f64::consts::SQRT_2;
        g[0] = x[0] + x[1] * x[1] + x[2].powi(3) - 2.0 - 3.0 * s2;
        g[1] = x[1] - x[2] * x[2] + x[3] + 2.0 - 2.0 * s2;
        g[2] = x[0] * x[4] - 2.0;
    }
}

hs_problem! {
    /// HS080 (equality): exp(x1 x2 x3 x4 x5) s.t. the equalities of HS078 on a box;
    /// f* = 0.0539498478 (HS 1981, no. 80).
    Hs080 = "hs080", Equality;
    n = 5, m = 3;
    start = vec![-2.0, 2.0, 2.0, -1.0, -1.0];
    x_bounds = vec![-2.3, -2.3, -3.2, -3.2, -3.2], vec![2.3, 2.3, 3.2, 3.2, 3.2];
    g_bounds = fill(3, 0.0), fill(3, 0.0);
    f_star = 0.0539498478,
    x_star = Some(&[-1.717143, 1.595709, 1.827247, -0.7636413, -0.7636450]),
    f_start = Some("3.354626e-4");
    objective(x) { (x[0] * x[1] * x[2] * x[3] * x[4]).exp() }
    constraints(x, g) { hs078_constraints(x, g); }
}
