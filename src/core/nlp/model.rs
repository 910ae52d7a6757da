//! The trait a user implements once: dimensions, bounds, start point, objective and constraints
//! generic over the scalar, and optionally an element structure.

use crate::ad::{EvalError, EvalResult, Scalar};
use std::ops::Range;

/// Lower and upper bounds of a vector; ±∞ means unbounded, equal bounds an equality.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Bounds {
    /// Lower bounds.
    pub lower: Vec<f64>,
    /// Upper bounds.
    pub upper: Vec<f64>,
}

impl Bounds {
    /// `len` entries without bounds.
    pub fn free(len: usize) -> Self {
        Self {
            lower: vec![f64::NEG_INFINITY; len],
            upper: vec![f64::INFINITY; len],
        }
    }

    /// `len` entries fixed to `value` (equality constraints).
    pub fn equal(len: usize, value: f64) -> Self {
        Self {
            lower: vec![value; len],
            upper: vec![value; len],
        }
    }

    /// `len` entries in `[lower, upper]`.
    pub fn uniform(len: usize, lower: f64, upper: f64) -> Self {
        Self {
            lower: vec![lower; len],
            upper: vec![upper; len],
        }
    }

    /// Number of entries.
    pub fn len(&self) -> usize {
        self.lower.len()
    }

    /// True when there are no entries.
    pub fn is_empty(&self) -> bool {
        self.lower.is_empty()
    }
}

/// A block of constraint rows that reads only some variables and adds into its rows.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Block {
    /// The variables the block reads, in the order [`Model::constraint_block`] receives them.
    pub vars: Vec<usize>,
    /// The constraint rows the block computes.
    pub rows: Range<usize>,
    /// The block also computes a term of the objective, as one more output after its rows —
    /// for a value that comes out of the same work as the rows, such as an integrator's
    /// quadrature of a running cost next to the state it integrates.
    pub objective: bool,
}

/// The element structure of a model: the objective as a sum of terms (and of the objective
/// outputs of blocks with [`Block::objective`]) and the constraints as blocks of rows, each
/// reading only a few variables. Derivatives are then taken per element
/// with duals sized to the element, so their cost follows element size, not n.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Structure {
    /// For each objective term, the variables it reads.
    pub objective_terms: Vec<Vec<usize>>,
    /// The constraint blocks. Blocks add into their rows, so a constraint that is a sum of
    /// small pieces (a total length, a sum of costs) may be split over several blocks; every
    /// row must be computed by at least one block.
    pub constraint_blocks: Vec<Block>,
}

/// An optimisation model: minimise f(x) s.t. g_L ≤ g(x) ≤ g_U, x_L ≤ x ≤ x_U.
///
/// The evaluation methods are generic over [`Scalar`]: stride calls them with `f64` for values
/// and with dual numbers for exact derivatives, so no derivative code is written by hand.
///
/// A model with an element [`structure`](Model::structure) also implements
/// [`objective_term`](Model::objective_term) and [`constraint_block`](Model::constraint_block);
/// the full [`objective`](Model::objective) and [`constraints`](Model::constraints) must equal
/// the sum of the terms (with the blocks' objective outputs) and the sum of the blocks (checked at the start point when the model
/// is turned into an [`Nlp`](super::Nlp), and entry by entry by the derivative checker).
///
/// A model is `Sync`: its terms and blocks are evaluated in parallel on the current rayon pool
/// (always with the same result, whatever the number of threads).
pub trait Model: Sync {
    /// The most variables of any objective term or constraint block, or n for a model without
    /// [`structure`](Model::structure) (default: no bound). Declaring it lets the derivative
    /// drivers compile only the dual widths the model can need (e.g. a 4-variable problem
    /// skips the width-32 Jacobian and the 16×16 hyper-dual Hessian passes); a model whose
    /// elements are larger is rejected by [`ModelNlp::new`](super::ModelNlp::new).
    const MAX_ELEMENT_VARS: usize = usize::MAX;
    /// The fewest variables of any objective term or constraint block (default 0). A dense
    /// model of n variables (no [`structure`](Model::structure): one term and one block, each
    /// reading all n) declares n for both bounds, and the drivers compile one dual width per
    /// derivative pass instead of every width up to n (the HS registry's 82 models: stride-hs
    /// compiled in 59 s instead of 83 s, its library 15 MB instead of 21 MB). A model whose
    /// elements are smaller is rejected by [`ModelNlp::new`](super::ModelNlp::new).
    const MIN_ELEMENT_VARS: usize = 0;
    /// A short name for logs and reports.
    fn name(&self) -> String {
        "model".into()
    }
    /// Number of variables n.
    fn num_variables(&self) -> usize;
    /// Number of constraints m (default 0).
    fn num_constraints(&self) -> usize {
        0
    }
    /// Variable bounds (default: none).
    fn variable_bounds(&self) -> Bounds {
        Bounds::free(self.num_variables())
    }
    /// Constraint bounds (default: every constraint is the equality g_j(x) = 0).
    fn constraint_bounds(&self) -> Bounds {
        Bounds::equal(self.num_constraints(), 0.0)
    }
    /// The start point x0.
    fn start(&self) -> Vec<f64>;
    /// Variable names (default `x[i]`).
    fn variable_names(&self) -> Vec<String> {
        (0..self.num_variables())
            .map(|i| format!("x[{i}]"))
            .collect()
    }
    /// Constraint names (default `g[j]`).
    fn constraint_names(&self) -> Vec<String> {
        (0..self.num_constraints())
            .map(|j| format!("g[{j}]"))
            .collect()
    }
    /// The objective f(x).
    fn objective<D: Scalar>(&self, x: &[D]) -> EvalResult<D>;
    /// The constraints g(x) into `g` (length m). Default: no constraints.
    fn constraints<D: Scalar>(&self, x: &[D], g: &mut [D]) -> EvalResult<()> {
        let _ = (x, g);
        Ok(())
    }
    /// The element structure, if the model has one (default: dense).
    fn structure(&self) -> Option<Structure> {
        None
    }
    /// Objective term `k` at its variables `x` (in the order of `objective_terms[k]`).
    fn objective_term<D: Scalar>(&self, k: usize, x: &[D]) -> EvalResult<D> {
        if k == 0 && x.len() == self.num_variables() {
            return self.objective(x);
        }
        Err(EvalError::new(format!(
            "model '{}' declares an element structure but does not implement objective_term",
            self.name()
        )))
    }
    /// Constraint block `k` at its variables `x` into its rows `g` (in block order), followed
    /// by its objective term when the block has [`Block::objective`].
    fn constraint_block<D: Scalar>(&self, k: usize, x: &[D], g: &mut [D]) -> EvalResult<()> {
        if k == 0 && x.len() == self.num_variables() && g.len() == self.num_constraints() {
            return self.constraints(x, g);
        }
        Err(EvalError::new(format!(
            "model '{}' declares an element structure but does not implement constraint_block",
            self.name()
        )))
    }
}
