//! HS081–HS118 (Hock & Schittkowski 1981, a selection of problems 81–118): larger problems from
//! applications — Colville's and Himmelblau's test problems, transformer design (HS093),
//! reactor design (HS104), a nine-variable area problem (HS108), chemical equilibrium (HS112),
//! the alkylation process (HS114), and a quadratic production-scheduling problem (HS118).

use super::hs071_080::hs078_constraints;
use super::{INF, fill, hs_problem};

hs_problem! {
    /// HS081 (equality): exp(x1 x2 x3 x4 x5) − (x1³ + x2³ + 1)²/2 s.t. the equalities of HS078
    /// on the box of HS080; f* = 0.0539498478 (HS 1981, no. 81).
    Hs081 = "hs081", Equality;
    n = 5, m = 3;
    start = vec![-2.0, 2.0, 2.0, -1.0, -1.0];
    x_bounds = vec![-2.3, -2.3, -3.2, -3.2, -3.2], vec![2.3, 2.3, 3.2, 3.2, 3.2];
    g_bounds = fill(3, 0.0), fill(3, 0.0);
    f_star = 0.0539498478,
    x_star = Some(&[-1.717143, 1.595709, 1.827247, -0.7636413, -0.7636450]),
    f_start = None;
    objective(x) {
        (x[0] * x[1] * x[2] * x[3] * x[4]).exp() - (x[0].powi(3) + x[1].powi(3) + 1.0).powi(2) * 0.5
    }
    constraints(x, g) { hs078_constraints(x, g); }
}

hs_problem! {
    /// HS083 (inequality): Colville's no. 3 (Himmelblau's quadratic), three two-sided quadratic
    /// constraints on a box; f* = −30665.53867 (HS 1981, no. 83).
    Hs083 = "hs083", Inequality;
    n = 5, m = 3;
    start = vec![78.0, 33.0, 27.0, 27.0, 27.0];
    x_bounds = vec![78.0, 33.0, 27.0, 27.0, 27.0], vec![102.0, 45.0, 45.0, 45.0, 45.0];
    g_bounds = vec![0.0, 90.0, 20.0], vec![92.0, 110.0, 25.0];
    f_star = -30665.53867,
    x_star = Some(&[78.0, 33.0, 29.99526, 45.0, 36.77581]),
    f_start = Some("-32217.4");
    objective(x) {
        x[2] * x[2] * 5.3578547 + x[0] * x[4] * 0.8356891 + x[0] * 37.293239 - 40792.141
    }
    constraints(x, g) {
        g[0] = x[1] * x[4] * 0.0056858 + x[0] * x[3] * 0.0006262 - x[2] * x[4] * 0.0022053
            + 85.334407;
        g[1] = x[1] * x[4] * 0.0071317 + x[0] * x[1] * 0.0029955 + x[2] * x[2] * 0.0021813
            + 80.51249;
        g[2] = x[2] * x[4] * 0.0047026 + x[0] * x[2] * 0.0012547 + x[2] * x[3] * 0.0019085
            + 9.300961;
    }
}

hs_problem! {
    /// HS093 (inequality): transformer design, a polynomial cost s.t. two polynomial
    /// inequalities, x ≥ 0; f* = 135.075961 (HS 1981, no. 93).
    Hs093 = "hs093", Inequality;
    n = 6, m = 2;
    start = vec![5.54, 4.4, 12.02, 11.82, 0.702, 0.852];
    x_bounds = fill(6, 0.0), fill(6, INF);
    g_bounds = fill(2, 0.0), fill(2, INF);
    f_star = 135.075961,
    x_star = Some(&[5.332666, 4.656744, 10.43299, 12.08230, 0.7526074, 0.8786508]),
    f_start = Some("137.066");
    objective(x) {
        let s = x[0] + x[1] + x[2];
        let t = x[0] + x[1] * 1.57 + x[3];
        x[0] * x[3] * s * 0.0204
            + x[1] * x[2] * t * 0.0187
            + x[0] * x[3] * x[4] * x[4] * s * 0.0607
            + x[1] * x[2] * x[5] * x[5] * t * 0.0437
    }
    constraints(x, g) {
        let s = x[0] + x[1] + x[2];
        let t = x[0] + x[1] * 1.57 + x[3];
        g[0] = x[0] * x[1] * x[2] * x[3] * x[4] * x[5] * 0.001 - 2.07;
        g[1] = -x[0] * x[3] * x[4] * x[4] * s * 0.00062 - x[1] * x[2] * x[5] * x[5] * t * 0.00058
            + 1.0;
    }
}

hs_problem! {
    /// HS100 (inequality): a seven-variable polynomial objective s.t. four polynomial
    /// inequalities; f* = 680.6300573 (HS 1981, no. 100).
    Hs100 = "hs100", Inequality;
    n = 7, m = 4;
    start = vec![1.0, 2.0, 0.0, 4.0, 0.0, 1.0, 1.0];
    x_bounds = fill(7, -INF), fill(7, INF);
    g_bounds = fill(4, 0.0), fill(4, INF);
    f_star = 680.6300573,
    x_star = Some(&[2.330499, 1.951372, -0.4775414, 4.365726, -0.6244870, 1.038131, 1.594227]),
    f_start = Some("714");
    objective(x) {
        (x[0] - 10.0).powi(2)
            + (x[1] - 12.0).powi(2) * 5.0
            + x[2].powi(4)
            + (x[3] - 11.0).powi(2) * 3.0
            + x[4].powi(6) * 10.0
            + x[5] * x[5] * 7.0
            + x[6].powi(4)
            - x[5] * x[6] * 4.0
            - x[5] * 10.0
            - x[6] * 8.0
    }
    constraints(x, g) {
        g[0] = -x[0] * x[0] * 2.0 - x[1].powi(4) * 3.0 - x[2] - x[3] * x[3] * 4.0 - x[4] * 5.0
            + 127.0;
        g[1] = -x[0] * 7.0 - x[1] * 3.0 - x[2] * x[2] * 10.0 - x[3] + x[4] + 282.0;
        g[2] = -x[0] * 23.0 - x[1] * x[1] - x[5] * x[5] * 6.0 + x[6] * 8.0 + 196.0;
        g[3] = -x[0] * x[0] * 4.0 - x[1] * x[1] + x[0] * x[1] * 3.0 - x[2] * x[2] * 2.0
            - x[5] * 5.0
            + x[6] * 11.0;
    }
}

/// The objective of HS104 (also its fifth constraint).
fn hs104_objective<D: crate::ad::Scalar>(x: &[D]) -> D {
    x[0].powf(0.67) * x[6].powf(-0.67) * 0.4 + x[1].powf(0.67) * x[7].powf(-0.67) * 0.4 + 10.0
        - x[0]
        - x[1]
}

hs_problem! {
    /// HS104 (inequality): reactor design, a signomial objective s.t. four signomial
    /// inequalities and 1 ≤ f(x) ≤ 4.2, 0.1 ≤ x ≤ 10; f* = 3.9511634396 (HS 1981, no. 104).
    Hs104 = "hs104", Inequality;
    n = 8, m = 5;
    start = vec![6.0, 3.0, 0.4, 0.2, 6.0, 6.0, 1.0, 0.5];
    x_bounds = fill(8, 0.1), fill(8, 10.0);
    g_bounds = vec![0.0, 0.0, 0.0, 0.0, 1.0], vec![INF, INF, INF, INF, 4.2];
    f_star = 3.9511634396,
    x_star = Some(&[
        6.465114, 2.232709, 0.6673975, 0.5957564, 5.932676, 5.527235, 1.013322, 0.4006682,
    ]),
    f_start = Some("3.6573657");
    objective(x) { hs104_objective(x) }
    constraints(x, g) {
        g[0] = -x[4] * x[6] * 0.0588 - x[0] * 0.1 + 1.0;
        g[1] = -x[5] * x[7] * 0.0588 - x[0] * 0.1 - x[1] * 0.1 + 1.0;
        g[2] = -x[2] / x[4] * 4.0 - x[2].powf(-0.71) / x[4] * 2.0 - x[2].powf(-1.3) * x[6] * 0.0588
            + 1.0;
        g[3] = -x[3] / x[5] * 4.0 - x[3].powf(-0.71) / x[5] * 2.0 - x[3].powf(-1.3) * x[7] * 0.0588
            + 1.0;
        g[4] = hs104_objective(x);
    }
}

hs_problem! {
    /// HS108 (inequality): maximise the area of a hexagon of unit diameter, a bilinear
    /// objective under thirteen quadratic inequalities, x9 ≥ 0; f* = −√3/2 (HS 1981, no. 108).
    Hs108 = "hs108", Inequality;
    n = 9, m = 13;
    start = vec![1.0; 9];
    x_bounds = {
        let mut lower = fill(9, -INF);
        lower[8] = 0.0;
        lower
    }, fill(9, INF);
    g_bounds = fill(13, 0.0), fill(13, INF);
    f_star = -0.8660254038,
    x_star = Some(&[
        0.8841292, 0.4672425, 0.03742076, 0.9992996, 0.8841292, 0.4672425, 0.03742076, 0.9992996,
        0.0,
    ]),
    f_start = Some("0");
    objective(x) {
        (x[0] * x[3] - x[1] * x[2] + x[2] * x[8] - x[4] * x[8] + x[4] * x[7] - x[5] * x[6]) * -0.5
    }
    constraints(x, g) {
        let one = |a: D, b: D| -a * a - b * b + 1.0;
        g[0] = one(x[2], x[3]);
        g[1] = -x[8] * x[8] + 1.0;
        g[2] = one(x[4], x[5]);
        g[3] = one(x[0], x[1] - x[8]);
        g[4] = one(x[0] - x[4], x[1] - x[5]);
        g[5] = one(x[0] - x[6], x[1] - x[7]);
        g[6] = one(x[2] - x[4], x[3] - x[5]);
        g[7] = one(x[2] - x[6], x[3] - x[7]);
        g[8] = one(x[6], x[7] - x[8]);
        g[9] = x[0] * x[3] - x[1] * x[2];
        g[10] = x[2] * x[8];
        g[11] = -x[4] * x[8];
        g[12] = x[4] * x[7] - x[5] * x[6];
    }
}

hs_problem! {
    /// HS110 (bounds): Σ [ln²(x_i − 2) + ln²(10 − x_i)] − (Π x_i)^0.2 on 2.001 ≤ x ≤ 9.999,
    /// n = 10; f* = −45.77846971 (HS 1981, no. 110).
    Hs110 = "hs110", Bounds;
    n = 10, m = 0;
    start = vec![9.0; 10];
    x_bounds = fill(10, 2.001), fill(10, 9.999);
    g_bounds = vec![], vec![];
    f_star = -45.77846971, x_star = Some(&[9.35025655; 10]), f_start = Some("-43.134337");
    objective(x) {
        let logs = x
            .iter()
            .map(|&xi| (xi - 2.0).ln().powi(2) + (-xi + 10.0).ln().powi(2))
            .sum::<D>();
        logs - x.iter().copied().product::<D>().powf(0.2)
    }
    constraints(x, g) {}
}

/// The free-energy constants c_j of HS112.
const HS112_C: [f64; 10] = [
    -6.089, -17.164, -34.054, -5.914, -24.721, -14.986, -24.100, -10.708, -26.662, -22.179,
];

hs_problem! {
    /// HS112 (equality): chemical equilibrium, Σ x_j (c_j + ln(x_j / Σ x)) s.t. three mass
    /// balances, x ≥ 1e-6; f* = −47.76109026 (HS 1981, no. 112).
    Hs112 = "hs112", Equality;
    n = 10, m = 3;
    start = vec![0.1; 10];
    x_bounds = fill(10, 1e-6), fill(10, INF);
    g_bounds = fill(3, 0.0), fill(3, 0.0);
    f_star = -47.76109026,
    x_star = None,
    f_start = Some("-20.96029");
    objective(x) {
        let total = x.iter().copied().sum::<D>();
        x.iter()
            .zip(HS112_C.iter())
            .map(|(&xj, &cj)| xj * ((xj / total).ln() + cj))
            .sum::<D>()
    }
    constraints(x, g) {
        g[0] = x[0] + x[1] * 2.0 + x[2] * 2.0 + x[5] + x[9] - 2.0;
        g[1] = x[3] + x[4] * 2.0 + x[5] + x[6] - 1.0;
        g[2] = x[2] + x[6] + x[7] + x[8] * 2.0 + x[9] - 1.0;
    }
}

hs_problem! {
    /// HS113 (inequality): Wong's no. 2, a convex quadratic in ten variables s.t. three
    /// linear and five convex quadratic inequalities; f* = 24.3062091 (HS 1981, no. 113).
    Hs113 = "hs113", Inequality;
    n = 10, m = 8;
    start = vec![2.0, 3.0, 5.0, 5.0, 1.0, 2.0, 7.0, 3.0, 6.0, 10.0];
    x_bounds = fill(10, -INF), fill(10, INF);
    g_bounds = fill(8, 0.0), fill(8, INF);
    f_star = 24.3062091,
    x_star = Some(&[
        2.171996, 2.363683, 8.773926, 5.095984, 0.9906548, 1.430574, 1.321644, 9.828726, 8.280092,
        8.375927,
    ]),
    f_start = Some("753");
    objective(x) {
        x[0] * x[0] + x[1] * x[1] + x[0] * x[1] - x[0] * 14.0 - x[1] * 16.0
            + (x[2] - 10.0).powi(2)
            + (x[3] - 5.0).powi(2) * 4.0
            + (x[4] - 3.0).powi(2)
            + (x[5] - 1.0).powi(2) * 2.0
            + x[6] * x[6] * 5.0
            + (x[7] - 11.0).powi(2) * 7.0
            + (x[8] - 10.0).powi(2) * 2.0
            + (x[9] - 7.0).powi(2)
            + 45.0
    }
    constraints(x, g) {
        g[0] = -x[0] * 4.0 - x[1] * 5.0 + x[6] * 3.0 - x[7] * 9.0 + 105.0;
        g[1] = -x[0] * 10.0 + x[1] * 8.0 + x[6] * 17.0 - x[7] * 2.0;
        g[2] = x[0] * 8.0 - x[1] * 2.0 - x[8] * 5.0 + x[9] * 2.0 + 12.0;
        g[3] = -(x[0] - 2.0).powi(2) * 3.0 - (x[1] - 3.0).powi(2) * 4.0 - x[2] * x[2] * 2.0
            + x[3] * 7.0
            + 120.0;
        g[4] = -x[0] * x[0] * 5.0 - x[1] * 8.0 - (x[2] - 6.0).powi(2) + x[3] * 2.0 + 40.0;
        g[5] = -(x[0] - 8.0).powi(2) * 0.5 - (x[1] - 4.0).powi(2) * 2.0 - x[4] * x[4] * 3.0
            + x[5]
            + 30.0;
        g[6] = -x[0] * x[0] - (x[1] - 2.0).powi(2) * 2.0 + x[0] * x[1] * 2.0 - x[4] * 14.0
            + x[5] * 6.0;
        g[7] = x[0] * 3.0 - x[1] * 6.0 - (x[8] - 8.0).powi(2) * 12.0 + x[9] * 7.0;
    }
}

hs_problem! {
    /// HS114 (mixed): the alkylation process (Bracken & McCormick), eight inequalities and
    /// three equalities on a box; f* = −1768.80696 (HS 1981, no. 114).
    Hs114 = "hs114", Mixed;
    n = 10, m = 11;
    start = vec![1745.0, 12000.0, 110.0, 3048.0, 1974.0, 89.2, 92.8, 8.0, 3.6, 145.0];
    x_bounds = vec![1e-5, 1e-5, 1e-5, 1e-5, 1e-5, 85.0, 90.0, 3.0, 1.2, 145.0],
        vec![2000.0, 16000.0, 120.0, 5000.0, 2000.0, 93.0, 95.0, 12.0, 4.0, 162.0];
    g_bounds = fill(11, 0.0), vec![INF, INF, INF, INF, INF, INF, INF, INF, 0.0, 0.0, 0.0];
    f_star = -1768.80696,
    x_star = Some(&[
        1698.096, 15818.73, 54.10228, 3031.226, 2000.0, 90.11542, 95.0, 10.49336, 1.561636,
        153.5354,
    ]),
    f_start = Some("-872.3872");
    objective(x) {
        x[0] * 5.04 + x[1] * 0.035 + x[2] * 10.0 + x[4] * 3.36 - x[3] * x[6] * 0.063
    }
    constraints(x, g) {
        let (a, b) = (0.99, 0.9);
        let yield_ratio = x[0] * 1.12 + x[0] * x[7] * 0.13167 - x[0] * x[7] * x[7] * 0.00667;
        let octane = x[7] * 1.098 - x[7] * x[7] * 0.038 + x[5] * 0.325 + 57.425;
        g[0] = -x[9] * 0.222 - x[8] * b + 35.82;
        g[1] = x[6] * 3.0 - x[9] * a - 133.0;
        g[2] = x[9] * 0.222 + x[8] / b - 35.82;
        g[3] = -x[6] * 3.0 + x[9] / a + 133.0;
        g[4] = yield_ratio - x[3] * a;
        g[5] = octane - x[6] * a;
        g[6] = -yield_ratio + x[3] / a;
        g[7] = -octane + x[6] / a;
        g[8] = x[3] * 1.22 - x[0] - x[4];
        g[9] = x[2] * 98000.0 / (x[3] * x[8] + x[2] * 1000.0) - x[5];
        g[10] = (x[1] + x[4]) / x[0] - x[7];
    }
}

hs_problem! {
    /// HS118 (inequality): a separable convex quadratic production-scheduling problem in 15
    /// variables, 17 linear inequalities (ramping limits as ranges, demands) on a box;
    /// f* = 664.82045 (HS 1981, no. 118).
    Hs118 = "hs118", Inequality;
    n = 15, m = 17;
    start = {
        let mut x0 = vec![20.0, 55.0, 15.0];
        for _ in 0..4 {
            x0.extend_from_slice(&[20.0, 60.0, 20.0]);
        }
        x0
    };
    x_bounds = {
        let mut lower = fill(15, 0.0);
        lower[..3].copy_from_slice(&[8.0, 43.0, 3.0]);
        lower
    }, {
        let mut upper = vec![21.0, 57.0, 16.0];
        for _ in 0..4 {
            upper.extend_from_slice(&[90.0, 120.0, 60.0]);
        }
        upper
    };
    g_bounds = {
        let mut lower = fill(12, 0.0);
        lower.extend_from_slice(&[60.0, 50.0, 70.0, 85.0, 100.0]);
        lower
    }, {
        let mut upper = Vec::new();
        for _ in 0..4 {
            upper.extend_from_slice(&[13.0, 14.0, 13.0]);
        }
        upper.extend_from_slice(&[INF; 5]);
        upper
    };
    f_star = 664.82045,
    x_star = Some(&[
        8.0, 49.0, 3.0, 1.0, 56.0, 0.0, 1.0, 63.0, 6.0, 3.0, 70.0, 12.0, 5.0, 77.0, 18.0,
    ]),
    f_start = Some("942.71625");
    objective(x) {
        (0..5)
            .map(|k| {
                let (a, b, c) = (x[3 * k], x[3 * k + 1], x[3 * k + 2]);
                a * 2.3 + a * a * 0.0001 + b * 1.7 + b * b * 0.0001 + c * 2.2 + c * c * 0.00015
            })
            .sum::<D>()
    }
    constraints(x, g) {
        for j in 0..4 {
            for i in 0..3 {
                g[3 * j + i] = x[3 * (j + 1) + i] - x[3 * j + i] + 7.0;
            }
        }
        for k in 0..5 {
            g[12 + k] = x[3 * k] + x[3 * k + 1] + x[3 * k + 2];
        }
    }
}
