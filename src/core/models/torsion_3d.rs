//! Elastic-plastic torsion in a cube: a bound-constrained convex QP whose Hessian is the
//! 7-point Laplacian, the 3-D grid problem of the large-KKT benchmarks.

use crate::ad::{EvalError, EvalResult, Scalar};
use crate::nlp::{Bounds, Model, Structure};

/// The three-dimensional analogue of COPS's torsion problem
/// ([`crate::models::cops::Torsion`]): minimise q(v) = ∫ ½ |∇v|² − c v over
/// |v| ≤ dist(·, ∂Ω) on the unit cube Ω, v = 0 on ∂Ω.
///
/// Discretisation: M cells per side, h = 1/M, the (M − 1)³ interior nodes (i, j, k) as
/// variables in x-fastest order (the boundary nodes are zero and not variables). Finite
/// differences on the grid's edges: q_h(v) = h³ [½ Σ_edges ((v_a − v_b)/h)² − c Σ_nodes v],
/// so the Hessian is h times the 7-point Laplacian stencil (6 on the diagonal, −1 to each
/// neighbour). Bounds −d ≤ v ≤ d with d = h min_axis min(i, M − i), the max-norm distance
/// to the boundary. One objective term per node: the edges to its lower neighbour along
/// each axis (a boundary neighbour counts as zero), the edge to the upper boundary for a node
/// next to it, and its share −c h³ v of the load; every edge is in exactly one term. Start:
/// v = 0. With COPS's twist c = 5 about a tenth of the bounds are active at the solution
/// (11 % at M = 20 and 40), where the elastic solution would be steeper than the distance.
#[derive(Debug, Clone)]
pub struct Torsion3d {
    /// Cells per side M (≥ 2).
    pub cells: usize,
}

/// The twist c, as in COPS's two-dimensional problem.
const TWIST: f64 = 5.0;

impl Torsion3d {
    /// Grid spacing h = 1/M.
    fn spacing(&self) -> f64 {
        1.0 / self.cells as f64
    }

    /// Interior nodes per side, M − 1.
    fn side(&self) -> usize {
        self.cells - 1
    }

    /// The grid position (i, j, k), each in 1..M, of variable `v`.
    fn position(&self, v: usize) -> [usize; 3] {
        let s = self.side();
        [v % s + 1, (v / s) % s + 1, v / (s * s) + 1]
    }

    /// The bound d of variable `v`: h min over axes of min(i, M − i).
    pub fn distance(&self, v: usize) -> f64 {
        let m = self.cells;
        let steps = self.position(v).map(|i| i.min(m - i));
        steps.into_iter().min().unwrap_or(0) as f64 * self.spacing()
    }

    /// The interior lower neighbours of variable `v` along x, y, z.
    fn lower_neighbours(&self, v: usize) -> impl Iterator<Item = usize> {
        let s = self.side();
        let stride = [1, s, s * s];
        let position = self.position(v);
        (0..3)
            .filter(move |&axis| position[axis] > 1)
            .map(move |axis| v - stride[axis])
    }

    /// The term of variable `v` from `[v, lower neighbours…]` as [`Self::lower_neighbours`]
    /// lists them; boundary neighbours are zero.
    fn node_term<D: Scalar>(&self, v: usize, local: &[D]) -> D {
        let h = self.spacing();
        let centre = local[0];
        let position = self.position(v);
        let boundary_edges = position.iter().filter(|&&i| i == 1).count()
            + position.iter().filter(|&&i| i == self.side()).count();
        let interior = local[1..].iter().fold(D::from(0.0), |acc, &w| {
            let d = centre - w;
            acc + d * d
        });
        let to_boundary = centre * centre * boundary_edges as f64;
        (interior + to_boundary) * (0.5 * h) - centre * (TWIST * h * h * h)
    }
}

impl Model for Torsion3d {
    /// A node's term reads the node and its three lower neighbours.
    const MAX_ELEMENT_VARS: usize = 4;
    fn name(&self) -> String {
        format!("torsion-3d-{}", self.cells)
    }
    fn num_variables(&self) -> usize {
        self.side().pow(3)
    }
    fn variable_bounds(&self) -> Bounds {
        let upper: Vec<f64> = (0..self.num_variables())
            .map(|v| self.distance(v))
            .collect();
        Bounds {
            lower: upper.iter().map(|d| -d).collect(),
            upper,
        }
    }
    fn start(&self) -> Vec<f64> {
        vec![0.0; self.num_variables()]
    }
    fn objective<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
        let mut total = D::from(0.0);
        let mut local = Vec::with_capacity(Self::MAX_ELEMENT_VARS);
        for v in 0..self.num_variables() {
            local.clear();
            local.push(x[v]);
            local.extend(self.lower_neighbours(v).map(|w| x[w]));
            total += self.node_term(v, &local);
        }
        Ok(total)
    }
    fn structure(&self) -> Option<Structure> {
        let terms = (0..self.num_variables())
            .map(|v| std::iter::once(v).chain(self.lower_neighbours(v)).collect());
        Some(Structure {
            objective_terms: terms.collect(),
            constraint_blocks: Vec::new(),
        })
    }
    fn objective_term<D: Scalar>(&self, v: usize, x: &[D]) -> EvalResult<D> {
        let expected = 1 + self.lower_neighbours(v).count();
        if x.len() != expected {
            return Err(EvalError::new(format!(
                "node {v} of '{}' reads {expected} values, got {}",
                self.name(),
                x.len()
            )));
        }
        Ok(self.node_term(v, x))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_constant_field_has_the_energy_of_its_boundary_layer() {
        // v = 1 at every interior node: the only nonzero differences are on the edges from
        // the 6 (M − 1)² boundary-adjacent nodes' faces to the boundary, each (1/h)², and
        // the load is c h³ (M − 1)³.
        let model = Torsion3d { cells: 5 };
        let (h, s) = (0.2, 4.0);
        let x = vec![1.0; model.num_variables()];
        let f = model.objective::<f64>(&x).unwrap();
        let expected = h * h * h * (0.5 * 6.0 * s * s / (h * h) - TWIST * s * s * s);
        assert!((f - expected).abs() < 1e-12, "{f} against {expected}");
    }

    #[test]
    fn the_bounds_are_the_max_norm_distance_to_the_boundary() {
        let model = Torsion3d { cells: 4 };
        let d: Vec<f64> = (0..27).map(|v| model.distance(v)).collect();
        assert_eq!(d[13], 0.5, "the centre");
        assert_eq!(d[0], 0.25, "a corner node");
        assert_eq!(d.iter().filter(|&&x| x == 0.5).count(), 1);
    }
}
