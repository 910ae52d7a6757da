//! Multiple shooting: node states are variables, each interval is integrated on its own and
//! joined to the next node by continuity constraints. Sparse and element-structured: every
//! derivative is taken over one interval's six variables.

use super::problem::GaitProblem;
use crate::Variables;
use crate::ad::{EvalResult, Scalar};
use crate::nlp::{Block, Bounds, Model, Structure};
use crate::variables::{Layout, LayoutError};

/// The decision variables of the multiple-shooting NLP.
#[derive(Variables, Debug, Clone)]
pub struct NodeTrajectory<D> {
    /// Body X at the N + 1 nodes (foot at the origin).
    #[var(lower = -1.0, upper = 1.0)]
    pub x: Vec<D>,
    /// Body height Y at the nodes.
    #[var(lower = 0.1, upper = 1.0, start = 0.95)]
    pub y: Vec<D>,
    /// Ẋ at the nodes.
    #[var(lower = -10.0, upper = 10.0)]
    pub vx: Vec<D>,
    /// Ẏ at the nodes.
    #[var(lower = -10.0, upper = 10.0)]
    pub vy: Vec<D>,
    /// Leg force F at the nodes, in body weights (upper bound set by `fmax`).
    #[var(lower = 0.0, upper = 3.0, start = 1.0)]
    pub force: Vec<D>,
    /// Cost of each interval, (1/D) ∫ integrand dτ, tied to the integration by a constraint.
    pub cost: Vec<D>,
}

/// The multiple-shooting transcription of a [`GaitProblem`].
///
/// Rows: per interval i, four continuity rows φ(z_i, F_i, F_{i+1}) − z_{i+1} = 0 and the cost
/// row c_i(z_i, F_i, F_{i+1}) − c_i = 0; then periodicity z_N − z_0 − (D, 0, 0, 0) = 0; then
/// L_min ≤ √(X_i² + Y_i²) ≤ L_max at every node. Objective Σ c_i.
#[derive(Debug, Clone)]
pub struct MultipleShooting {
    /// The problem.
    pub problem: GaitProblem,
    layout: Layout,
    initial: Option<Vec<f64>>,
}

/// Which kind of element a constraint block is.
enum BlockKind {
    /// The integration of interval i: reads (z_i, F_i, F_{i+1}).
    Integrate(usize),
    /// The linear part of interval i's rows: reads (z_{i+1}, c_i).
    Join(usize),
    /// Periodicity: reads z_0 and z_N.
    Periodic,
    /// Leg length at node i: reads (X_i, Y_i).
    Length(usize),
}

impl MultipleShooting {
    /// The transcription of `problem` (validated).
    pub fn new(problem: GaitProblem) -> Result<Self, super::GaitError> {
        problem.validate()?;
        let n = problem.nodes;
        let layout = NodeTrajectory::<f64>::layout_for(&[n + 1, n + 1, n + 1, n + 1, n + 1, n])
            .map_err(|e| super::GaitError(e.to_string()))?;
        Ok(Self {
            problem,
            layout,
            initial: None,
        })
    }

    /// Starts the solve from `x` (a warm start or another guess) instead of guess 0.
    pub fn with_start(mut self, x: Vec<f64>) -> Result<Self, super::GaitError> {
        self.layout
            .ensure_len(x.len())
            .map_err(|e| super::GaitError(e.to_string()))?;
        self.initial = Some(x);
        Ok(self)
    }

    /// The variable layout.
    pub fn layout(&self) -> &Layout {
        &self.layout
    }

    /// Index of entry `k` of field `field` (0 x, 1 y, 2 vx, 3 vy, 4 force, 5 cost).
    fn var(&self, field: usize, k: usize) -> usize {
        self.layout.fields()[field].range().start + k
    }

    /// The state variables (X, Y, Ẋ, Ẏ) of node i.
    fn state_vars(&self, i: usize) -> [usize; 4] {
        [0, 1, 2, 3].map(|f| self.var(f, i))
    }

    fn block_kind(&self, k: usize) -> BlockKind {
        let n = self.problem.nodes;
        match k {
            k if k < n => BlockKind::Integrate(k),
            k if k < 2 * n => BlockKind::Join(k - n),
            k if k == 2 * n => BlockKind::Periodic,
            k => BlockKind::Length(k - 2 * n - 1),
        }
    }

    fn block(&self, k: usize) -> Block {
        let n = self.problem.nodes;
        match self.block_kind(k) {
            BlockKind::Integrate(i) => Block {
                vars: [
                    &self.state_vars(i)[..],
                    &[self.var(4, i), self.var(4, i + 1)],
                ]
                .concat(),
                rows: 5 * i..5 * i + 5,
            },
            BlockKind::Join(i) => Block {
                vars: [&self.state_vars(i + 1)[..], &[self.var(5, i)]].concat(),
                rows: 5 * i..5 * i + 5,
            },
            BlockKind::Periodic => Block {
                vars: [self.state_vars(0), self.state_vars(n)].concat(),
                rows: 5 * n..5 * n + 4,
            },
            BlockKind::Length(i) => Block {
                vars: vec![self.var(0, i), self.var(1, i)],
                rows: 5 * n + 4 + i..5 * n + 5 + i,
            },
        }
    }

    fn num_blocks(&self) -> usize {
        3 * self.problem.nodes + 2
    }

    /// Packs a trajectory into the flat variable vector.
    pub fn pack(&self, t: &NodeTrajectory<f64>) -> Result<Vec<f64>, super::GaitError> {
        let expected: Vec<usize> = self.layout.fields().iter().map(|f| f.len).collect();
        if t.vec_lengths() != expected {
            return Err(super::GaitError(format!(
                "trajectory field lengths {:?} do not fit N = {} (expected {expected:?})",
                t.vec_lengths(),
                self.problem.nodes
            )));
        }
        Ok(t.to_vec())
    }

    /// Unpacks the flat variable vector.
    pub fn unpack(&self, x: &[f64]) -> Result<NodeTrajectory<f64>, LayoutError> {
        NodeTrajectory::unpack(&self.layout, x)
    }
}

impl Model for MultipleShooting {
    fn name(&self) -> String {
        format!(
            "gait-{}-{}-multiple",
            self.problem.leg_kind().name(),
            self.problem.biped.cost.name()
        )
    }
    fn num_variables(&self) -> usize {
        self.layout.len()
    }
    fn num_constraints(&self) -> usize {
        6 * self.problem.nodes + 5
    }
    fn variable_bounds(&self) -> Bounds {
        let mut b = Bounds {
            lower: self.layout.lower_bounds(),
            upper: self.layout.upper_bounds(),
        };
        for i in 0..=self.problem.nodes {
            b.upper[self.var(4, i)] = self.problem.fmax;
        }
        b
    }
    fn constraint_bounds(&self) -> Bounds {
        let n = self.problem.nodes;
        let mut b = Bounds::equal(self.num_constraints(), 0.0);
        for row in 5 * n + 4..self.num_constraints() {
            b.lower[row] = self.problem.lmin;
            b.upper[row] = self.problem.lmax;
        }
        b
    }
    fn start(&self) -> Vec<f64> {
        if let Some(x) = &self.initial {
            return x.clone();
        }
        super::start::guess(&self.problem, 0)
            .ok()
            .and_then(|t| self.pack(&t).ok())
            .unwrap_or_else(|| self.layout.start())
    }
    fn variable_names(&self) -> Vec<String> {
        self.layout.names()
    }
    fn constraint_names(&self) -> Vec<String> {
        let n = self.problem.nodes;
        let mut names = Vec::with_capacity(self.num_constraints());
        for i in 0..n {
            for what in ["x", "y", "vx", "vy", "cost"] {
                names.push(format!("continuity_{what}[{i}]"));
            }
        }
        for what in ["x", "y", "vx", "vy"] {
            names.push(format!("periodic_{what}"));
        }
        names.extend((0..=n).map(|i| format!("leg_length[{i}]")));
        names
    }
    fn objective<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
        let costs = (0..self.problem.nodes).map(|i| x[self.var(5, i)]);
        Ok(costs.fold(D::from(0.0), |acc, c| acc + c))
    }
    fn constraints<D: Scalar>(&self, x: &[D], g: &mut [D]) -> EvalResult<()> {
        g.fill(D::from(0.0));
        let mut local = Vec::new();
        let mut out = Vec::new();
        for k in 0..self.num_blocks() {
            let block = self.block(k);
            local.clear();
            local.extend(block.vars.iter().map(|&v| x[v]));
            out.clear();
            out.resize(block.rows.len(), D::from(0.0));
            self.constraint_block(k, &local, &mut out)?;
            for (gi, oi) in g[block.rows].iter_mut().zip(&out) {
                *gi += *oi;
            }
        }
        Ok(())
    }
    fn structure(&self) -> Option<Structure> {
        Some(Structure {
            objective_terms: (0..self.problem.nodes)
                .map(|i| vec![self.var(5, i)])
                .collect(),
            constraint_blocks: (0..self.num_blocks()).map(|k| self.block(k)).collect(),
        })
    }
    fn objective_term<D: Scalar>(&self, _k: usize, x: &[D]) -> EvalResult<D> {
        Ok(x[0])
    }
    fn constraint_block<D: Scalar>(&self, k: usize, x: &[D], g: &mut [D]) -> EvalResult<()> {
        let p = &self.problem;
        match self.block_kind(k) {
            BlockKind::Integrate(_) => p.interval_element(x, g)?,
            BlockKind::Join(_) => {
                for (gi, xi) in g.iter_mut().zip(x) {
                    *gi = -*xi;
                }
            }
            BlockKind::Periodic => {
                g[0] = x[4] - x[0] - p.step;
                for r in 1..4 {
                    g[r] = x[4 + r] - x[r];
                }
            }
            BlockKind::Length(_) => g[0] = (x[0] * x[0] + x[1] * x[1]).sqrt(),
        }
        Ok(())
    }
}
