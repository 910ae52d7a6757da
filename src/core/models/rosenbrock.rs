//! The chained Rosenbrock function, element-structured, with a chain of smooth-abs constraints.

use crate::ad::{EvalResult, Scalar, smooth_abs};
use crate::nlp::{Block, Bounds, Model, Structure};

/// Chained Rosenbrock: f(x) = Σ_{i<n−1} 100 (x_{i+1} − x_i²)² + (1 − x_i)², minimum 0 at x = 1,
/// with n − 2 inequality constraints `smooth_abs(x_i − x_{i+2}, 0.1) ≤ 4` (inactive at the
/// optimum) so the model has a sparse Jacobian. Start: x_i = −1.2 (even i), 1 (odd i).
#[derive(Debug, Clone)]
pub struct ChainedRosenbrock {
    /// Number of variables (≥ 2).
    pub n: usize,
}

impl ChainedRosenbrock {
    fn term<D: Scalar>(a: D, b: D) -> D {
        let u = b - a * a;
        let v = -a + 1.0;
        u * u * 100.0 + v * v
    }

    fn link<D: Scalar>(a: D, c: D) -> D {
        smooth_abs(a - c, 0.1)
    }
}

impl Model for ChainedRosenbrock {
    /// Every term and block reads two variables.
    const MAX_ELEMENT_VARS: usize = 2;
    fn name(&self) -> String {
        format!("rosenbrock-{}", self.n)
    }
    fn num_variables(&self) -> usize {
        self.n
    }
    fn num_constraints(&self) -> usize {
        self.n.saturating_sub(2)
    }
    fn constraint_bounds(&self) -> Bounds {
        Bounds::uniform(self.num_constraints(), f64::NEG_INFINITY, 4.0)
    }
    fn start(&self) -> Vec<f64> {
        (0..self.n)
            .map(|i| if i % 2 == 0 { -1.2 } else { 1.0 })
            .collect()
    }
    fn objective<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
        Ok(x.windows(2)
            .fold(D::from(0.0), |acc, w| acc + Self::term(w[0], w[1])))
    }
    fn constraints<D: Scalar>(&self, x: &[D], g: &mut [D]) -> EvalResult<()> {
        for (gi, w) in g.iter_mut().zip(x.windows(3)) {
            *gi = Self::link(w[0], w[2]);
        }
        Ok(())
    }
    fn structure(&self) -> Option<Structure> {
        Some(Structure {
            objective_terms: (0..self.n.saturating_sub(1))
                .map(|i| vec![i, i + 1])
                .collect(),
            constraint_blocks: (0..self.num_constraints())
                .map(|i| Block {
                    vars: vec![i, i + 2],
                    rows: i..i + 1,
                    objective: false,
                })
                .collect(),
        })
    }
    fn objective_term<D: Scalar>(&self, _k: usize, x: &[D]) -> EvalResult<D> {
        Ok(Self::term(x[0], x[1]))
    }
    fn constraint_block<D: Scalar>(&self, _k: usize, x: &[D], g: &mut [D]) -> EvalResult<()> {
        g[0] = Self::link(x[0], x[1]);
        Ok(())
    }
}
