//! The limited-memory damped BFGS Hessian of the SQP method (`hessian_approximation=
//! limited-memory`), in a form clarabel can take although B is dense.
//!
//! The last k pairs (s_i, r_i) (r_i Powell's damped y_i, as in [`super::bfgs`]) define
//! B = ξI + Σ_i (r_i r_iᵀ / r_iᵀs_i − b_i b_iᵀ / s_iᵀb_i) with b_i = B_i s_i, B_i the matrix
//! before pair i is added (the BFGS recursion unrolled). B − ξI lives on the span of the
//! r_i and b_i; with U an orthonormal basis of it and E = Uᵀ(B/ξ − I)U (2k × 2k),
//!
//! B = ξ (I + U T Uᵀ)²,  T = (I + E)^{1/2} − I,
//!
//! since (I + T)² = I + E and U T Uᵀ vanishes off the span. So ½dᵀBd = ½ξ‖t‖² for
//! t = d + U v, v = T Uᵀ d: the QP gets the 2k + n auxiliary variables (v, t), the equality rows
//! v − T Uᵀd = 0 and t − d − U v = 0, and the diagonal P = ξI on t. Its pattern is fixed (U and
//! T padded with zeros up to the memory), its storage O(nk).

use super::bfgs::{damped_change, dot};
use super::qp::{QpData, QpShape, QpSolution};
use crate::nlp::Bounds;

/// The stored pairs and ξ.
pub(super) struct LimitedBfgs {
    n: usize,
    memory: usize,
    steps: Vec<Vec<f64>>,
    changes: Vec<Vec<f64>>,
    xi: f64,
}

/// The lifting of B for one QP: U (n × 2k, column-major) and T (2k × 2k), padded to the
/// memory.
pub(super) struct Lifting {
    pub basis: Vec<Vec<f64>>,
    pub root: Vec<Vec<f64>>,
    pub xi: f64,
}

fn axpy(alpha: f64, x: &[f64], y: &mut [f64]) {
    for (y, x) in y.iter_mut().zip(x) {
        *y += alpha * x;
    }
}

impl LimitedBfgs {
    /// B = I on n variables, keeping `memory` pairs.
    pub fn new(n: usize, memory: usize) -> Self {
        Self {
            n,
            memory: memory.max(1),
            steps: Vec::new(),
            changes: Vec::new(),
            xi: 1.0,
        }
    }

    /// The lifting's width 2k at full memory.
    pub fn width(&self) -> usize {
        2 * self.memory
    }

    /// The rank-one terms of B − ξI: (vector, weight) with weight ±1 / curvature.
    fn terms(&self) -> Vec<(Vec<f64>, f64)> {
        let mut terms: Vec<(Vec<f64>, f64)> = Vec::new();
        for (s, r) in self.steps.iter().zip(&self.changes) {
            let b = self.times_with(&terms, s);
            let (sb, sr) = (dot(s, &b), dot(s, r));
            terms.push((r.clone(), 1.0 / sr));
            terms.push((b, -1.0 / sb));
        }
        terms
    }

    /// (ξI + Σ w v vᵀ) x over `terms`.
    fn times_with(&self, terms: &[(Vec<f64>, f64)], x: &[f64]) -> Vec<f64> {
        let mut out: Vec<f64> = x.iter().map(|v| self.xi * v).collect();
        for (v, w) in terms {
            axpy(w * dot(v, x), v, &mut out);
        }
        out
    }

    /// The damped update with the pair (s, y) (Procedure 18.2), dropping the oldest pair
    /// beyond the memory; ξ = rᵀr / sᵀr for the first pair (eq. 6.20).
    pub fn update(&mut self, s: &[f64], y: &[f64]) {
        let bs = self.times_with(&self.terms(), s);
        let Some((r, _)) = damped_change(s, y, &bs) else {
            return;
        };
        if self.steps.is_empty() {
            let scale = dot(&r, &r) / dot(s, &r);
            if scale.is_finite() && scale > 0.0 {
                self.xi = scale;
            }
        }
        self.steps.push(s.to_vec());
        self.changes.push(r);
        if self.steps.len() > self.memory {
            self.steps.remove(0);
            self.changes.remove(0);
        }
    }

    /// U and T of B = ξ(I + U T Uᵀ)², padded with zero columns to the memory's width.
    pub fn lifting(&self) -> Lifting {
        let width = self.width();
        let terms = self.terms();
        let mut basis: Vec<Vec<f64>> = Vec::new();
        for (v, _) in &terms {
            let mut u = v.clone();
            for _ in 0..2 {
                for q in &basis {
                    let c = dot(q, &u);
                    axpy(-c, q, &mut u);
                }
            }
            let norm = dot(&u, &u).sqrt();
            if norm > 1e-10 * dot(v, v).sqrt() && norm > 0.0 {
                u.iter_mut().for_each(|x| *x /= norm);
                basis.push(u);
            }
        }
        let k = basis.len();
        let mut e = vec![vec![0.0; k]; k];
        for (v, w) in &terms {
            let p: Vec<f64> = basis.iter().map(|q| dot(q, v)).collect();
            for a in 0..k {
                for b in 0..k {
                    e[a][b] += w * p[a] * p[b] / self.xi;
                }
            }
        }
        let mut root = symmetric_root_minus_identity(e);
        for row in &mut root {
            row.resize(width, 0.0);
        }
        root.resize(width, vec![0.0; width]);
        basis.resize(width, vec![0.0; self.n]);
        Lifting {
            basis,
            root,
            xi: self.xi,
        }
    }
}

/// (I + E)^{1/2} − I for a small symmetric E with I + E positive definite, by Jacobi
/// rotations (eigenvalues of I + E below 1e-12 are raised to it).
fn symmetric_root_minus_identity(mut a: Vec<Vec<f64>>) -> Vec<Vec<f64>> {
    let k = a.len();
    for (i, row) in a.iter_mut().enumerate() {
        row[i] += 1.0;
    }
    let mut v: Vec<Vec<f64>> = (0..k)
        .map(|i| (0..k).map(|j| f64::from(u8::from(i == j))).collect())
        .collect();
    for _sweep in 0..100 {
        let off: f64 = (0..k)
            .flat_map(|i| (0..k).filter(move |&j| j != i).map(move |j| (i, j)))
            .map(|(i, j)| a[i][j] * a[i][j])
            .sum();
        if off <= 1e-30 {
            break;
        }
        for p in 0..k {
            for q in p + 1..k {
                if a[p][q].abs() < 1e-300 {
                    continue;
                }
                let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let (c, s) = (1.0 / (t * t + 1.0).sqrt(), t / (t * t + 1.0).sqrt());
                for row in a.iter_mut() {
                    let (arp, arq) = (row[p], row[q]);
                    row[p] = c * arp - s * arq;
                    row[q] = s * arp + c * arq;
                }
                let (ap, aq) = (a[p].clone(), a[q].clone());
                a[p] = ap.iter().zip(&aq).map(|(x, y)| c * x - s * y).collect();
                a[q] = ap.iter().zip(&aq).map(|(x, y)| s * x + c * y).collect();
                for row in v.iter_mut() {
                    let (vp, vq) = (row[p], row[q]);
                    row[p] = c * vp - s * vq;
                    row[q] = s * vp + c * vq;
                }
            }
        }
    }
    let roots: Vec<f64> = (0..k).map(|i| a[i][i].max(1e-12).sqrt() - 1.0).collect();
    (0..k)
        .map(|i| {
            (0..k)
                .map(|j| (0..k).map(|l| v[i][l] * roots[l] * v[j][l]).sum())
                .collect()
        })
        .collect()
}

/// The QP on the lifted variables (d, v, t) of a [`Lifting`]: its shape and the buffers of
/// its data.
pub(super) struct Lift {
    n: usize,
    m: usize,
    width: usize,
    jacobian_rows: Vec<usize>,
    jacobian_cols: Vec<usize>,
    constraint_bounds: Bounds,
    variable_bounds: Bounds,
    jacobian: Vec<f64>,
    diagonal: Vec<f64>,
    gradient: Vec<f64>,
    constraints: Vec<f64>,
    x: Vec<f64>,
}

impl Lift {
    /// The lifted shape of `shape` (whose Hessian pattern must be empty) for a lifting of
    /// `width` columns.
    pub fn new(shape: &QpShape<'_>, width: usize) -> Self {
        let (n, m, w) = (shape.n, shape.constraint_bounds.lower.len(), width);
        let (mut rows, mut cols) = (shape.jacobian.0.to_vec(), shape.jacobian.1.to_vec());
        for r in 0..w {
            rows.extend(std::iter::repeat_n(m + r, n + 1));
            cols.extend((0..n).chain([n + r]));
        }
        for i in 0..n {
            rows.extend(std::iter::repeat_n(m + w + i, w + 2));
            cols.extend([i].into_iter().chain(n..n + w).chain([n + w + i]));
        }
        let extend = |b: &Bounds, lo: f64, up: f64, len: usize| Bounds {
            lower: b
                .lower
                .iter()
                .copied()
                .chain(std::iter::repeat_n(lo, len))
                .collect(),
            upper: b
                .upper
                .iter()
                .copied()
                .chain(std::iter::repeat_n(up, len))
                .collect(),
        };
        let values = rows.len();
        Self {
            n,
            m,
            width: w,
            jacobian_rows: rows,
            jacobian_cols: cols,
            constraint_bounds: extend(shape.constraint_bounds, 0.0, 0.0, w + n),
            variable_bounds: extend(
                shape.variable_bounds,
                f64::NEG_INFINITY,
                f64::INFINITY,
                w + n,
            ),
            jacobian: vec![0.0; values],
            diagonal: vec![0.0; 2 * n + w],
            gradient: vec![0.0; 2 * n + w],
            constraints: vec![0.0; m + w + n],
            x: vec![0.0; 2 * n + w],
        }
    }

    /// The lifted QP's shape.
    pub fn shape(&self) -> QpShape<'_> {
        QpShape {
            n: 2 * self.n + self.width,
            hessian: (&[], &[]),
            jacobian: (&self.jacobian_rows, &self.jacobian_cols),
            constraint_bounds: &self.constraint_bounds,
            variable_bounds: &self.variable_bounds,
        }
    }

    /// The lifted QP of `data` (whose Hessian values are empty) with the lifting `l`.
    pub fn data(&mut self, data: &QpData<'_>, l: &Lifting) -> QpData<'_> {
        let (n, w) = (self.n, self.width);
        let nnz = data.jacobian.len();
        self.jacobian[..nnz].copy_from_slice(data.jacobian);
        let mut k = nnz;
        for r in 0..w {
            for j in 0..n {
                let tu: f64 = (0..w).map(|q| l.root[r][q] * l.basis[q][j]).sum();
                self.jacobian[k] = -tu;
                k += 1;
            }
            self.jacobian[k] = 1.0;
            k += 1;
        }
        for i in 0..n {
            self.jacobian[k] = -1.0;
            for r in 0..w {
                self.jacobian[k + 1 + r] = -l.basis[r][i];
            }
            self.jacobian[k + w + 1] = 1.0;
            k += w + 2;
        }
        self.diagonal[..n].copy_from_slice(data.diagonal);
        self.diagonal[n + w..].fill(l.xi);
        self.gradient[..n].copy_from_slice(data.gradient);
        self.constraints[..self.m].copy_from_slice(data.constraints);
        self.x[..n].copy_from_slice(data.x);
        QpData {
            hessian: &[],
            diagonal: &self.diagonal,
            gradient: &self.gradient,
            jacobian: &self.jacobian,
            constraints: &self.constraints,
            x: &self.x,
        }
    }

    /// The solution on d and the NLP's rows only.
    pub fn truncate(&self, solution: &mut QpSolution) {
        solution.step.truncate(self.n);
        solution.z_lower.truncate(self.n);
        solution.z_upper.truncate(self.n);
        solution.lambda.truncate(self.m);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ξ(I + U T Uᵀ)² equals B = ξI + Σ terms, and B s = r for the last pair.
    #[test]
    fn the_lifting_reproduces_the_matrix() {
        let n = 5;
        let mut bfgs = LimitedBfgs::new(n, 2);
        let pairs = [
            ([1.0, 0.2, 0.0, -0.3, 0.5], [2.0, 0.1, 0.3, -0.2, 1.0]),
            ([0.0, 1.0, 0.4, 0.0, -0.1], [0.2, 3.0, 0.5, 0.1, 0.0]),
            ([0.3, 0.0, 1.0, 0.2, 0.0], [0.1, 0.4, 0.5, 0.3, -0.2]),
        ];
        for (s, y) in &pairs {
            bfgs.update(s, y);
        }
        let l = bfgs.lifting();
        let terms = bfgs.terms();
        for j in 0..n {
            let e: Vec<f64> = (0..n).map(|i| f64::from(u8::from(i == j))).collect();
            let b = bfgs.times_with(&terms, &e);
            // (I + U T Uᵀ) e, then its square times ξ.
            let apply = |x: &[f64]| {
                let ux: Vec<f64> = l.basis.iter().map(|u| dot(u, x)).collect();
                let tux: Vec<f64> = l.root.iter().map(|row| dot(row, &ux)).collect();
                let mut out = x.to_vec();
                for (u, c) in l.basis.iter().zip(&tux) {
                    axpy(*c, u, &mut out);
                }
                out
            };
            let lifted: Vec<f64> = apply(&apply(&e)).iter().map(|v| l.xi * v).collect();
            for (a, b) in lifted.iter().zip(&b) {
                assert!(
                    (a - b).abs() < 1e-10 * (1.0 + b.abs()),
                    "{lifted:?} vs {b:?}"
                );
            }
        }
        let (s, r) = (&bfgs.steps[1], &bfgs.changes[1]);
        let bs = bfgs.times_with(&terms, s);
        for (a, b) in bs.iter().zip(r) {
            assert!((a - b).abs() < 1e-10 * (1.0 + b.abs()));
        }
    }
}
