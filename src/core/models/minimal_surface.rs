//! The minimal-surface problem on a square with the boundary values of Scherk's surface.

use crate::ad::{EvalError, EvalResult, Scalar};
use crate::nlp::{Model, Structure};

/// Minimise the area of the piecewise-linear graph z(x, y) over [−1, 1]² on an M × M grid of
/// cells, each cut into two triangles, with z fixed on the boundary to Scherk's first surface
/// z = ln(cos y / cos x), which is the exact minimal surface there.
///
/// Variables: the (M − 1)² interior heights, row by row. Area of a cell with corners
/// a = (i, j), b = (i+1, j), c = (i, j+1), d = (i+1, j+1):
/// h²/2 [√(1 + ((b−a)/h)² + ((c−a)/h)²) + √(1 + ((d−c)/h)² + ((d−b)/h)²)].
/// One objective term per cell, reading its interior corners, so the Hessian has the 7-point
/// pattern of the triangulation. Start: z = 0 inside. The discrete minimiser approaches Scherk's
/// surface at O(h²) ([`MinimalSurface::exact`]).
#[derive(Debug, Clone)]
pub struct MinimalSurface {
    /// Cells per side M (≥ 2).
    pub cells: usize,
}

impl MinimalSurface {
    /// Grid spacing h = 2/M.
    fn spacing(&self) -> f64 {
        2.0 / self.cells as f64
    }

    /// Coordinate of grid line `i`.
    fn coordinate(&self, i: usize) -> f64 {
        -1.0 + i as f64 * self.spacing()
    }

    /// Scherk's surface z = ln(cos y / cos x).
    pub fn exact(x: f64, y: f64) -> f64 {
        (y.cos() / x.cos()).ln()
    }

    /// The node (i, j), 0 ≤ i, j ≤ M, as a variable index, or `None` on the boundary.
    fn variable(&self, i: usize, j: usize) -> Option<usize> {
        let m = self.cells;
        (i > 0 && j > 0 && i < m && j < m).then(|| (j - 1) * (m - 1) + (i - 1))
    }

    /// Grid position (x, y) of every variable, in variable order.
    pub fn nodes(&self) -> Vec<(f64, f64)> {
        let m = self.cells;
        (1..m)
            .flat_map(|j| (1..m).map(move |i| (i, j)))
            .map(|(i, j)| (self.coordinate(i), self.coordinate(j)))
            .collect()
    }

    /// The corners (a, b, c, d) of cell `k`, as grid indices.
    fn corners(&self, k: usize) -> [(usize, usize); 4] {
        let (i, j) = (k % self.cells, k / self.cells);
        [(i, j), (i + 1, j), (i, j + 1), (i + 1, j + 1)]
    }

    /// Area of the two triangles of a cell with corner heights `z = [a, b, c, d]`.
    fn cell_area<D: Scalar>(&self, z: [D; 4]) -> D {
        let inv_h = 1.0 / self.spacing();
        let [a, b, c, d] = z;
        let slope = |p: D, q: D| {
            let (p, q) = (p * inv_h, q * inv_h);
            (p * p + q * q + 1.0).sqrt()
        };
        let half_area = 0.5 * self.spacing() * self.spacing();
        (slope(b - a, c - a) + slope(d - c, d - b)) * half_area
    }

    /// The variables among the corners of cell `k`, in corner order.
    fn interior_corners(&self, k: usize) -> impl Iterator<Item = usize> + '_ {
        self.corners(k)
            .into_iter()
            .filter_map(|(i, j)| self.variable(i, j))
    }

    /// Corner heights of cell `k`: interior corners taken in order from `values`, boundary
    /// corners from Scherk's surface; an error when `values` has the wrong length.
    fn corner_heights<D: Scalar>(&self, k: usize, values: &[D]) -> EvalResult<[D; 4]> {
        if values.len() != self.interior_corners(k).count() {
            return Err(EvalError::new(format!(
                "cell {k} of '{}' has {} interior corners, got {} values",
                self.name(),
                self.interior_corners(k).count(),
                values.len()
            )));
        }
        let mut next = values.iter();
        Ok(self.corners(k).map(|(i, j)| match self.variable(i, j) {
            Some(_) => *next.next().unwrap_or(&values[0]),
            None => D::from(Self::exact(self.coordinate(i), self.coordinate(j))),
        }))
    }
}

impl Model for MinimalSurface {
    /// A cell reads its four corners.
    const MAX_ELEMENT_VARS: usize = 4;
    fn name(&self) -> String {
        format!("minimal-surface-{}", self.cells)
    }
    fn num_variables(&self) -> usize {
        (self.cells - 1) * (self.cells - 1)
    }
    fn start(&self) -> Vec<f64> {
        vec![0.0; self.num_variables()]
    }
    fn objective<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
        let mut area = D::from(0.0);
        for k in 0..self.cells * self.cells {
            let mut local = [D::from(0.0); 4];
            let mut len = 0;
            for v in self.interior_corners(k) {
                local[len] = x[v];
                len += 1;
            }
            area += self.cell_area(self.corner_heights(k, &local[..len])?);
        }
        Ok(area)
    }
    fn structure(&self) -> Option<Structure> {
        let terms = (0..self.cells * self.cells).map(|k| self.interior_corners(k).collect());
        Some(Structure {
            objective_terms: terms.collect(),
            constraint_blocks: Vec::new(),
        })
    }
    fn objective_term<D: Scalar>(&self, k: usize, x: &[D]) -> EvalResult<D> {
        Ok(self.cell_area(self.corner_heights(k, x)?))
    }
}
