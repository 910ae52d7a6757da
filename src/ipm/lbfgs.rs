//! The limited-memory BFGS approximation of the Lagrangian Hessian (IPOPT's
//! `hessian_approximation limited-memory`), in the compact form of Byrd, Nocedal & Schnabel
//! (1994), eq. (2.17):
//!
//! ```text
//! B = ξ I − U M⁻¹ Uᵀ,   U = [ξ S  Y],   M = [[ξ SᵀS, L], [Lᵀ, −D]]
//! ```
//!
//! with S, Y the last k steps and gradient differences of the Lagrangian, L the strictly lower
//! triangle of SᵀY and D its diagonal. The KKT matrix with B is the sparse matrix K₀ with ξ I in
//! place of the Hessian minus the rank-2k term; [`LowRank`] solves with it by the
//! Sherman–Morrison–Woodbury formula around K₀'s factorisation.

use std::collections::VecDeque;

/// The stored pairs and the scaling ξ.
#[derive(Debug, Clone)]
pub(crate) struct Lbfgs {
    memory: usize,
    steps: VecDeque<Vec<f64>>,
    changes: VecDeque<Vec<f64>>,
    xi: f64,
    xi_min: f64,
    xi_max: f64,
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

impl Lbfgs {
    /// An empty memory of `memory` pairs with B₀ = `init` I, ξ kept within [`xi_min`, `xi_max`].
    pub fn new(memory: usize, init: f64, xi_min: f64, xi_max: f64) -> Self {
        Self {
            memory,
            steps: VecDeque::new(),
            changes: VecDeque::new(),
            xi: init,
            xi_min,
            xi_max,
        }
    }

    /// The scaling ξ of B₀ = ξ I.
    pub fn xi(&self) -> f64 {
        self.xi
    }

    /// Adds the pair (s, y) if it has curvature sᵀy > √ε ‖s‖ ‖y‖ (otherwise B would lose
    /// positive definiteness), dropping the oldest beyond the memory, and sets ξ = sᵀy / sᵀs
    /// (IPOPT's `scalar1` initialisation).
    pub fn update(&mut self, s: Vec<f64>, y: Vec<f64>) {
        let sy = dot(&s, &y);
        let (ss, yy) = (dot(&s, &s), dot(&y, &y));
        let curved = sy > f64::EPSILON.sqrt() * (ss * yy).sqrt();
        if self.memory == 0 || !curved {
            return;
        }
        self.xi = (sy / ss).clamp(self.xi_min, self.xi_max);
        self.steps.push_back(s);
        self.changes.push_back(y);
        if self.steps.len() > self.memory {
            self.steps.pop_front();
            self.changes.pop_front();
        }
    }

    /// Forgets the oldest pair.
    pub fn drop_oldest(&mut self) {
        self.steps.pop_front();
        self.changes.pop_front();
    }

    /// The low-rank part −U M⁻¹ Uᵀ of B − ξ I, with U's columns padded by zeros to length
    /// `dim` (the KKT dimension); `None` while no pair is stored.
    pub fn low_rank(&self, dim: usize) -> Option<LowRank> {
        let k = self.steps.len();
        if k == 0 {
            return None;
        }
        let xi = self.xi;
        let pad = |v: &[f64], scale: f64| {
            let mut c = vec![0.0; dim];
            for (ci, vi) in c.iter_mut().zip(v) {
                *ci = scale * vi;
            }
            c
        };
        let mut columns: Vec<Vec<f64>> = self.steps.iter().map(|s| pad(s, xi)).collect();
        columns.extend(self.changes.iter().map(|y| pad(y, 1.0)));
        let mut m = vec![0.0; 4 * k * k];
        let at = |i: usize, j: usize| i * 2 * k + j;
        for i in 0..k {
            for j in 0..k {
                m[at(i, j)] = xi * dot(&self.steps[i], &self.steps[j]);
                let l = if i > j {
                    dot(&self.steps[i], &self.changes[j])
                } else {
                    0.0
                };
                m[at(i, k + j)] = l;
                m[at(k + j, i)] = l;
            }
            m[at(k + i, k + i)] = -dot(&self.steps[i], &self.changes[i]);
        }
        Some(LowRank { columns, m })
    }
}

/// K = K₀ − U M⁻¹ Uᵀ, solved as K⁻¹ b = K₀⁻¹ b + Z (M − UᵀZ)⁻¹ Uᵀ K₀⁻¹ b with Z = K₀⁻¹ U.
#[derive(Debug, Clone)]
pub(crate) struct LowRank {
    columns: Vec<Vec<f64>>,
    /// M, row-major, 2k × 2k.
    m: Vec<f64>,
}

/// The part of the Woodbury formula that depends on K₀'s factorisation.
#[derive(Debug, Clone)]
pub(crate) struct Woodbury {
    z: Vec<Vec<f64>>,
    capacitance: DenseLu,
}

impl LowRank {
    /// The columns of U.
    pub fn columns(&self) -> &[Vec<f64>] {
        &self.columns
    }

    /// The Woodbury factors from Z = K₀⁻¹ U (`z`, one solve per column of U).
    pub fn woodbury(&self, z: Vec<Vec<f64>>) -> Option<Woodbury> {
        let r = self.columns.len();
        let mut g = self.m.clone();
        for i in 0..r {
            for j in 0..r {
                g[i * r + j] -= dot(&self.columns[i], &z[j]);
            }
        }
        Some(Woodbury {
            z,
            capacitance: DenseLu::new(g, r)?,
        })
    }

    /// x ← x + Z (M − UᵀZ)⁻¹ Uᵀ x, turning x = K₀⁻¹ b into K⁻¹ b.
    pub fn correct(&self, w: &Woodbury, x: &mut [f64]) {
        let mut t: Vec<f64> = self.columns.iter().map(|u| dot(u, x)).collect();
        w.capacitance.solve(&mut t);
        for (zj, tj) in w.z.iter().zip(&t) {
            for (xi, zi) in x.iter_mut().zip(zj) {
                *xi += tj * zi;
            }
        }
    }
}

/// LU with partial pivoting of a small dense matrix.
#[derive(Debug, Clone)]
struct DenseLu {
    lu: Vec<f64>,
    pivots: Vec<usize>,
    n: usize,
}

impl DenseLu {
    /// Factorises the row-major `n × n` matrix `a`; `None` if it is singular.
    fn new(mut a: Vec<f64>, n: usize) -> Option<Self> {
        let mut pivots = Vec::with_capacity(n);
        let scale = a.iter().fold(0.0f64, |s, v| s.max(v.abs()));
        for c in 0..n {
            let p = (c..n).max_by(|&i, &j| a[i * n + c].abs().total_cmp(&a[j * n + c].abs()))?;
            let usable = a[p * n + c].abs() > 1e-14 * scale;
            if !usable {
                return None;
            }
            pivots.push(p);
            for j in 0..n {
                a.swap(c * n + j, p * n + j);
            }
            for i in c + 1..n {
                let f = a[i * n + c] / a[c * n + c];
                a[i * n + c] = f;
                for j in c + 1..n {
                    a[i * n + j] -= f * a[c * n + j];
                }
            }
        }
        Some(Self { lu: a, pivots, n })
    }

    fn solve(&self, b: &mut [f64]) {
        let n = self.n;
        for (c, &p) in self.pivots.iter().enumerate() {
            b.swap(c, p);
        }
        for i in 0..n {
            for j in 0..i {
                b[i] -= self.lu[i * n + j] * b[j];
            }
        }
        for i in (0..n).rev() {
            for j in i + 1..n {
                b[i] -= self.lu[i * n + j] * b[j];
            }
            b[i] /= self.lu[i * n + i];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// B from the compact form equals the recursive BFGS update from ξ I (with ξ the last
    /// scaling, as the compact form uses one B₀ for all pairs).
    #[test]
    fn compact_form_matches_the_recursive_update() {
        let n = 4;
        let pairs = [
            (vec![1.0, 0.2, -0.3, 0.5], vec![2.0, 0.1, -0.2, 0.9]),
            (vec![-0.4, 1.0, 0.1, 0.0], vec![-0.5, 1.7, 0.3, 0.2]),
            (vec![0.3, -0.2, 0.8, 0.1], vec![0.2, -0.1, 1.5, 0.4]),
        ];
        let mut q = Lbfgs::new(5, 1.0, 1e-8, 1e8);
        for (s, y) in &pairs {
            q.update(s.clone(), y.clone());
        }
        let xi = q.xi();
        let mut b = vec![0.0; n * n];
        for i in 0..n {
            b[i * n + i] = xi;
        }
        for (s, y) in &pairs {
            let bs: Vec<f64> = (0..n).map(|i| dot(&b[i * n..(i + 1) * n], s)).collect();
            let (sbs, sy) = (dot(s, &bs), dot(s, y));
            for i in 0..n {
                for j in 0..n {
                    b[i * n + j] += y[i] * y[j] / sy - bs[i] * bs[j] / sbs;
                }
            }
        }
        let low = q.low_rank(n).unwrap();
        let r = low.columns().len();
        let lu = DenseLu::new(low.m.clone(), r).unwrap();
        for e in 0..n {
            // Column e of ξ I − U M⁻¹ Uᵀ.
            let mut t: Vec<f64> = low.columns().iter().map(|u| u[e]).collect();
            lu.solve(&mut t);
            for i in 0..n {
                let correction: f64 = low.columns().iter().zip(&t).map(|(u, t)| u[i] * t).sum();
                let compact = if i == e { xi } else { 0.0 } - correction;
                assert!((compact - b[i * n + e]).abs() < 1e-12, "({i}, {e})");
            }
        }
    }

    #[test]
    fn pairs_without_curvature_are_skipped() {
        let mut q = Lbfgs::new(3, 1.0, 1e-8, 1e8);
        q.update(vec![1.0, 0.0], vec![-1.0, 0.0]);
        assert!(q.low_rank(2).is_none());
        assert_eq!(q.xi(), 1.0);
    }
}
