//! Hock–Schittkowski problem 71, the classic first IPOPT example.

use crate::ad::{EvalResult, Scalar};
use crate::nlp::{Bounds, Model};

/// HS071: min x1 x4 (x1 + x2 + x3) + x3 s.t. x1 x2 x3 x4 ≥ 25, Σ x_i² = 40, 1 ≤ x ≤ 5;
/// start (1, 5, 5, 1); optimum f* = 17.0140173 at (1, 4.7430, 3.8211, 1.3794)
/// (Hock & Schittkowski 1981).
#[derive(Debug, Clone, Copy, Default)]
pub struct Hs071;

impl Model for Hs071 {
    const MAX_ELEMENT_VARS: usize = 4;
    const MIN_ELEMENT_VARS: usize = 4;
    fn name(&self) -> String {
        "hs071".into()
    }
    fn num_variables(&self) -> usize {
        4
    }
    fn num_constraints(&self) -> usize {
        2
    }
    fn variable_bounds(&self) -> Bounds {
        Bounds::uniform(4, 1.0, 5.0)
    }
    fn constraint_bounds(&self) -> Bounds {
        Bounds {
            lower: vec![25.0, 40.0],
            upper: vec![f64::INFINITY, 40.0],
        }
    }
    fn start(&self) -> Vec<f64> {
        vec![1.0, 5.0, 5.0, 1.0]
    }
    fn constraint_names(&self) -> Vec<String> {
        vec!["product".into(), "sphere".into()]
    }
    fn objective<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
        Ok(x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2])
    }
    fn constraints<D: Scalar>(&self, x: &[D], g: &mut [D]) -> EvalResult<()> {
        g[0] = x[0] * x[1] * x[2] * x[3];
        g[1] = x.iter().fold(D::from(0.0), |acc, &xi| acc + xi * xi);
        Ok(())
    }
}
