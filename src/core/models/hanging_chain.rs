//! A hanging chain (discretised catenary), with decision variables declared by
//! `#[derive(Variables)]` and a length constraint split into per-segment blocks.

use crate::Variables;
use crate::ad::{EvalError, EvalResult, Scalar};
use crate::nlp::{Block, Bounds, Model, Structure};
use crate::variables::Layout;

/// The decision variables: heights of the interior nodes (the ends hang at height 0).
#[derive(Variables, Debug, Clone)]
pub struct ChainShape<D> {
    /// Node heights y_1 … y_{N−1}.
    #[var(lower = -2.0, upper = 0.0, start = -0.2)]
    pub y: Vec<D>,
}

/// A chain of N straight segments of equal horizontal spacing 1/N hanging between (0, 0) and
/// (1, 0): minimise the potential energy Σ_i ½ (y_i + y_{i+1}) ℓ_i subject to the total length
/// Σ_i ℓ_i = L, with ℓ_i = √(1/N² + (y_{i+1} − y_i)²). As N → ∞ the optimum is the catenary
/// y = a cosh((x − ½)/a) − a cosh(1/(2a)) with 2a sinh(1/(2a)) = L.
#[derive(Debug, Clone)]
pub struct HangingChain {
    /// Number of segments N (≥ 2).
    pub segments: usize,
    /// Chain length L (> 1).
    pub length: f64,
    layout: Layout,
}

impl HangingChain {
    /// A chain of `segments` segments and total `length`.
    pub fn new(segments: usize, length: f64) -> Result<Self, crate::variables::LayoutError> {
        let layout = ChainShape::<f64>::layout_for(&[segments.saturating_sub(1)])?;
        Ok(Self {
            segments,
            length,
            layout,
        })
    }

    /// Node heights of segment `k` (ends are 0) from its local variables.
    fn ends<D: Scalar>(&self, k: usize, local: &[D]) -> (D, D) {
        let zero = D::from(0.0);
        match (k, self.segments - 1 - k) {
            (0, 0) => (zero, zero),
            (0, _) => (zero, local[0]),
            (_, 0) => (local[0], zero),
            _ => (local[0], local[1]),
        }
    }

    /// The interior variables segment `k` reads.
    fn segment_vars(&self, k: usize) -> Vec<usize> {
        // Segment k joins nodes k and k + 1; interior node j + 1 is variable j.
        let left = (k >= 1).then(|| k - 1);
        let right = (k + 1 < self.segments).then_some(k);
        left.into_iter().chain(right).collect()
    }

    fn segment_length<D: Scalar>(&self, a: D, b: D) -> D {
        let dx = 1.0 / self.segments as f64;
        ((b - a) * (b - a) + dx * dx).sqrt()
    }

    fn heights<D: Scalar>(&self, x: &[D]) -> EvalResult<Vec<D>> {
        let shape =
            ChainShape::unpack(&self.layout, x).map_err(|e| EvalError::new(e.to_string()))?;
        let zero = D::from(0.0);
        Ok(std::iter::once(zero)
            .chain(shape.y)
            .chain(std::iter::once(zero))
            .collect())
    }
}

impl Model for HangingChain {
    /// A segment reads its two end heights.
    const MAX_ELEMENT_VARS: usize = 2;
    fn name(&self) -> String {
        format!("hanging-chain-{}", self.segments)
    }
    fn num_variables(&self) -> usize {
        self.layout.len()
    }
    fn num_constraints(&self) -> usize {
        1
    }
    fn variable_bounds(&self) -> Bounds {
        Bounds {
            lower: self.layout.lower_bounds(),
            upper: self.layout.upper_bounds(),
        }
    }
    fn constraint_bounds(&self) -> Bounds {
        Bounds::equal(1, self.length)
    }
    fn start(&self) -> Vec<f64> {
        self.layout.start()
    }
    fn variable_names(&self) -> Vec<String> {
        self.layout.names()
    }
    fn constraint_names(&self) -> Vec<String> {
        vec!["length".into()]
    }
    fn objective<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
        let y = self.heights(x)?;
        Ok(y.windows(2).fold(D::from(0.0), |acc, w| {
            acc + (w[0] + w[1]) * self.segment_length(w[0], w[1]) * 0.5
        }))
    }
    fn constraints<D: Scalar>(&self, x: &[D], g: &mut [D]) -> EvalResult<()> {
        let y = self.heights(x)?;
        g[0] = y
            .windows(2)
            .fold(D::from(0.0), |acc, w| acc + self.segment_length(w[0], w[1]));
        Ok(())
    }
    fn structure(&self) -> Option<Structure> {
        let segments = 0..self.segments;
        Some(Structure {
            objective_terms: segments.clone().map(|k| self.segment_vars(k)).collect(),
            constraint_blocks: segments
                .map(|k| Block {
                    vars: self.segment_vars(k),
                    rows: 0..1,
                    objective: false,
                })
                .collect(),
        })
    }
    fn objective_term<D: Scalar>(&self, k: usize, x: &[D]) -> EvalResult<D> {
        let (a, b) = self.ends(k, x);
        Ok((a + b) * self.segment_length(a, b) * 0.5)
    }
    fn constraint_block<D: Scalar>(&self, k: usize, x: &[D], g: &mut [D]) -> EvalResult<()> {
        let (a, b) = self.ends(k, x);
        g[0] = self.segment_length(a, b);
        Ok(())
    }
}
