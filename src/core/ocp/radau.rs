//! Legendre–Gauss–Radau collocation on the unit interval: points, differentiation matrix and
//! quadrature weights (the Radau IIA scheme; Hairer & Wanner, *Solving ODEs II*, IV.5).

/// The K Radau points τ₁ < … < τ_K = 1 in (0, 1] with the start point τ₀ = 0, the matrix of
/// the Lagrange basis derivatives and the quadrature weights.
#[derive(Debug, Clone, PartialEq)]
pub struct Radau {
    /// τ₀ = 0, τ₁, …, τ_K = 1.
    pub points: Vec<f64>,
    /// `derivative[j][l]` = ℓ_l'(τ_j) for j = 1..=K (row j − 1) and l = 0..=K, where ℓ_l is the
    /// Lagrange basis polynomial of degree K on `points`.
    pub derivative: Vec<Vec<f64>>,
    /// Quadrature weights w₁ … w_K on (0, 1], exact for polynomials of degree 2K − 2.
    pub weights: Vec<f64>,
}

/// The largest supported collocation degree.
pub const MAX_DEGREE: usize = 9;

impl Radau {
    /// The scheme of degree `k` (1 ≤ k ≤ [`MAX_DEGREE`]); `k = 1` is the implicit Euler method.
    pub fn new(k: usize) -> Option<Self> {
        if !(1..=MAX_DEGREE).contains(&k) {
            return None;
        }
        let mut points = vec![0.0];
        points.extend(radau_points(k));
        let derivative = (1..=k)
            .map(|j| {
                (0..=k)
                    .map(|l| basis_derivative(&points, l, points[j]))
                    .collect()
            })
            .collect();
        let weights = quadrature_weights(&points[1..]);
        Some(Self {
            points,
            derivative,
            weights,
        })
    }

    /// The degree K.
    pub fn degree(&self) -> usize {
        self.points.len() - 1
    }

    /// The Lagrange basis ℓ_l(σ), l = 0..=K, at σ (interpolation of the collocation polynomial).
    pub fn basis(&self, sigma: f64) -> Vec<f64> {
        (0..self.points.len())
            .map(|l| basis_value(&self.points, l, sigma))
            .collect()
    }
}

/// Legendre polynomials P_{k−1}(x) and P_k(x) by the three-term recurrence.
fn legendre_pair(k: usize, x: f64) -> (f64, f64) {
    let (mut prev, mut cur) = (1.0, x);
    if k == 0 {
        return (0.0, 1.0);
    }
    for n in 1..k {
        let next = ((2 * n + 1) as f64 * x * cur - n as f64 * prev) / (n + 1) as f64;
        prev = cur;
        cur = next;
    }
    (prev, cur)
}

/// The roots of P_k − P_{k−1} mapped from [−1, 1] to (0, 1]: x = 1 and k − 1 interior roots,
/// bracketed on a fine grid and bisected to machine precision.
fn radau_points(k: usize) -> Vec<f64> {
    let r = |x: f64| {
        let (pm, p) = legendre_pair(k, x);
        p - pm
    };
    let grid = 4000;
    let mut roots = Vec::with_capacity(k);
    let mut a = -1.0;
    for s in 1..grid {
        let b = -1.0 + 2.0 * s as f64 / grid as f64;
        if r(a) * r(b) < 0.0 {
            let (mut lo, mut hi) = (a, b);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if r(lo) * r(mid) <= 0.0 {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            roots.push(0.5 * (lo + hi));
        }
        a = b;
    }
    roots.push(1.0);
    roots.iter().map(|x| 0.5 * (x + 1.0)).collect()
}

fn basis_value(points: &[f64], l: usize, s: f64) -> f64 {
    points
        .iter()
        .enumerate()
        .filter(|&(m, _)| m != l)
        .map(|(_, &pm)| (s - pm) / (points[l] - pm))
        .product()
}

/// ℓ_l'(s) = Σ_{m≠l} 1/(τ_l − τ_m) Π_{q≠l,m} (s − τ_q)/(τ_l − τ_q).
fn basis_derivative(points: &[f64], l: usize, s: f64) -> f64 {
    let others = || (0..points.len()).filter(move |&m| m != l);
    others()
        .map(|m| {
            let rest: f64 = others()
                .filter(|&q| q != m)
                .map(|q| (s - points[q]) / (points[l] - points[q]))
                .product();
            rest / (points[l] - points[m])
        })
        .sum()
}

/// Weights w with Σ_j w_j τ_j^q = 1/(q + 1) for q = 0..K−1 (the Vandermonde system, solved by
/// Gaussian elimination with partial pivoting; K ≤ 9 keeps it well conditioned).
fn quadrature_weights(nodes: &[f64]) -> Vec<f64> {
    let k = nodes.len();
    let mut a: Vec<Vec<f64>> = (0..k)
        .map(|q| {
            let mut row: Vec<f64> = nodes.iter().map(|t| t.powi(q as i32)).collect();
            row.push(1.0 / (q + 1) as f64);
            row
        })
        .collect();
    for c in 0..k {
        let pivot = (c..k)
            .max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))
            .unwrap_or(c);
        a.swap(c, pivot);
        let (top, bottom) = a.split_at_mut(c + 1);
        let pivot_row = &top[c];
        for row in bottom.iter_mut() {
            let factor = row[c] / pivot_row[c];
            for (v, p) in row[c..].iter_mut().zip(&pivot_row[c..]) {
                *v -= factor * p;
            }
        }
    }
    let mut w = vec![0.0; k];
    for r in (0..k).rev() {
        let tail: f64 = (r + 1..k).map(|q| a[r][q] * w[q]).sum();
        w[r] = (a[r][k] - tail) / a[r][r];
    }
    w
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn degree_two_and_three_match_radau_iia() {
        // Hairer & Wanner II, Table IV.5.5/5.6: c = (1/3, 1) with b = (3/4, 1/4), and
        // c = ((4 − √6)/10, (4 + √6)/10, 1) with b = ((16 − √6)/36, (16 + √6)/36, 1/9).
        let r2 = Radau::new(2).unwrap();
        assert!((r2.points[1] - 1.0 / 3.0).abs() < 1e-15);
        assert!((r2.weights[0] - 0.75).abs() < 1e-14 && (r2.weights[1] - 0.25).abs() < 1e-14);
        let r3 = Radau::new(3).unwrap();
        let s6 = 6f64.sqrt();
        let c = [(4.0 - s6) / 10.0, (4.0 + s6) / 10.0, 1.0];
        let b = [(16.0 - s6) / 36.0, (16.0 + s6) / 36.0, 1.0 / 9.0];
        for j in 0..3 {
            assert!((r3.points[j + 1] - c[j]).abs() < 1e-15, "c{j}");
            assert!((r3.weights[j] - b[j]).abs() < 1e-14, "b{j}");
        }
    }

    #[test]
    fn derivative_matrix_is_exact_for_polynomials_of_degree_k() {
        for k in 1..=MAX_DEGREE {
            let r = Radau::new(k).unwrap();
            for p in 0..=k {
                for (j, row) in r.derivative.iter().enumerate() {
                    let t = r.points[j + 1];
                    let d: f64 = row
                        .iter()
                        .zip(&r.points)
                        .map(|(c, s)| c * s.powi(p as i32))
                        .sum();
                    let exact = if p == 0 {
                        0.0
                    } else {
                        p as f64 * t.powi(p as i32 - 1)
                    };
                    assert!((d - exact).abs() < 1e-9, "k = {k}, p = {p}: {d} vs {exact}");
                }
            }
            // the quadrature is exact to degree 2K − 2
            let q = 2 * k - 2;
            let sum: f64 = r
                .weights
                .iter()
                .zip(&r.points[1..])
                .map(|(w, t)| w * t.powi(q as i32))
                .sum();
            assert!((sum - 1.0 / (q + 1) as f64).abs() < 1e-12, "k = {k}");
        }
        assert!(Radau::new(0).is_none() && Radau::new(MAX_DEGREE + 1).is_none());
    }
}
