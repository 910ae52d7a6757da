//! Distributed control of the Poisson equation with control bounds: a sparse convex QP.

use crate::ad::{EvalResult, Scalar};
use crate::nlp::{Block, Bounds, Model, Structure};
use std::f64::consts::PI;

/// Track the target state y_d = sin(2πx) sin(2πy) on the unit square by a bounded distributed
/// control: minimise ½ Σ_k (y_k − y_d,k)² + α/2 Σ_k u_k² subject to the five-point
/// discretisation of −Δy = u with y = 0 on the boundary, scaled by h²:
/// 4 y_k − Σ_{neighbours} y_l − h² u_k = 0, and `u_min ≤ u_k ≤ u_max`.
///
/// M cells per side, K = (M − 1)² interior nodes, variables (y_k, u_k) interleaved per node
/// (n = 2K), one constraint per node (m = K). Tracking y_d exactly needs u = 8π² y_d, about
/// ±79; the default bounds ±50 are active on a large part of the domain. Start: y = u = 0.
///
/// The cost is the L² cost ½‖y − y_d‖² + α/2 ‖u‖² divided by h²: as a plain node sum its
/// gradient entries are O(1), where the h²-weighted integral would make them O(α h²), below
/// the absolute dual-infeasibility tolerance of an IPOPT-type stopping test.
#[derive(Debug, Clone)]
pub struct EllipticControl {
    /// Cells per side M (≥ 2).
    pub cells: usize,
    /// Control cost α (> 0).
    pub alpha: f64,
    /// Lower control bound.
    pub u_min: f64,
    /// Upper control bound.
    pub u_max: f64,
}

impl EllipticControl {
    /// The default instance on `cells` × `cells` cells: α = 1e-4, −50 ≤ u ≤ 50.
    pub fn new(cells: usize) -> Self {
        Self {
            cells,
            alpha: 1e-4,
            u_min: -50.0,
            u_max: 50.0,
        }
    }

    fn spacing(&self) -> f64 {
        1.0 / self.cells as f64
    }

    /// Interior nodes per side.
    fn side(&self) -> usize {
        self.cells - 1
    }

    /// The target state at interior node `k`.
    fn target(&self, k: usize) -> f64 {
        let h = self.spacing();
        let (i, j) = (k % self.side() + 1, k / self.side() + 1);
        (2.0 * PI * i as f64 * h).sin() * (2.0 * PI * j as f64 * h).sin()
    }

    /// The interior neighbours of node `k` (west, east, south, north).
    fn neighbours(&self, k: usize) -> impl Iterator<Item = usize> {
        let s = self.side();
        let (i, j) = (k % s, k / s);
        [
            (i > 0).then(|| k - 1),
            (i + 1 < s).then(|| k + 1),
            (j > 0).then(|| k - s),
            (j + 1 < s).then(|| k + s),
        ]
        .into_iter()
        .flatten()
    }

    /// The tracking and control cost of node `k` from (y_k, u_k).
    fn node_cost<D: Scalar>(&self, k: usize, y: D, u: D) -> D {
        let e = y - self.target(k);
        (e * e + u * u * self.alpha) * 0.5
    }

    /// The scaled Poisson row of node `k` from `[y_k, y_neighbours…, u_k]`.
    fn poisson_row<D: Scalar>(&self, local: &[D]) -> D {
        let h2 = self.spacing() * self.spacing();
        let last = local.len() - 1;
        let sum = local[1..last].iter().fold(D::from(0.0), |acc, &y| acc + y);
        local[0] * 4.0 - sum - local[last] * h2
    }
}

impl Model for EllipticControl {
    /// A node's block reads its state, its four neighbours and its control.
    const MAX_ELEMENT_VARS: usize = 6;
    fn name(&self) -> String {
        format!("elliptic-control-{}", self.cells)
    }
    fn num_variables(&self) -> usize {
        2 * self.side() * self.side()
    }
    fn num_constraints(&self) -> usize {
        self.side() * self.side()
    }
    fn variable_bounds(&self) -> Bounds {
        let mut b = Bounds::free(self.num_variables());
        for k in 0..self.num_constraints() {
            b.lower[2 * k + 1] = self.u_min;
            b.upper[2 * k + 1] = self.u_max;
        }
        b
    }
    fn start(&self) -> Vec<f64> {
        vec![0.0; self.num_variables()]
    }
    fn objective<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
        let nodes = 0..self.num_constraints();
        Ok(nodes.fold(D::from(0.0), |acc, k| {
            acc + self.node_cost(k, x[2 * k], x[2 * k + 1])
        }))
    }
    fn constraints<D: Scalar>(&self, x: &[D], g: &mut [D]) -> EvalResult<()> {
        let mut local = Vec::with_capacity(6);
        for (k, gk) in g.iter_mut().enumerate() {
            local.clear();
            local.push(x[2 * k]);
            local.extend(self.neighbours(k).map(|l| x[2 * l]));
            local.push(x[2 * k + 1]);
            *gk = self.poisson_row(&local);
        }
        Ok(())
    }
    fn structure(&self) -> Option<Structure> {
        let nodes = 0..self.num_constraints();
        Some(Structure {
            objective_terms: nodes.clone().map(|k| vec![2 * k, 2 * k + 1]).collect(),
            constraint_blocks: nodes
                .map(|k| Block {
                    vars: std::iter::once(2 * k)
                        .chain(self.neighbours(k).map(|l| 2 * l))
                        .chain([2 * k + 1])
                        .collect(),
                    rows: k..k + 1,
                    objective: false,
                })
                .collect(),
        })
    }
    fn objective_term<D: Scalar>(&self, k: usize, x: &[D]) -> EvalResult<D> {
        Ok(self.node_cost(k, x[0], x[1]))
    }
    fn constraint_block<D: Scalar>(&self, _k: usize, x: &[D], g: &mut [D]) -> EvalResult<()> {
        g[0] = self.poisson_row(x);
        Ok(())
    }
}
