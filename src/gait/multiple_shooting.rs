//! Multiple shooting: node states are variables, each interval is integrated on its own and
//! joined to the next node by continuity constraints. Sparse and element-structured: every
//! derivative is taken over one interval's six variables.

use super::problem::GaitProblem;
use super::start::guess;
use super::trajectory::NodeTrajectory;
use crate::Variables;
use crate::ad::{EvalResult, Scalar};
use crate::nlp::{Block, Bounds, Model, Structure};
use crate::variables::{Layout, LayoutError};
use rayon::prelude::*;
use std::sync::Mutex;

/// The multiple-shooting transcription of a [`GaitProblem`].
///
/// Rows: per interval i, four continuity rows φ(z_i, F_i, F_{i+1}) − z_{i+1} = 0; then
/// periodicity z_N − z_0 − (D, 0, 0, 0) = 0; then L_min ≤ √(X_i² + Y_i²) ≤ L_max at every node.
/// Objective Σ c_i(z_i, F_i, F_{i+1}), each interval's cost (1/D) ∫ integrand dτ integrated
/// with its state, so the interval's block computes it next to its continuity rows.
///
/// The costs are not variables tied to the integration by equality rows: an iterate that
/// violates such rows can lower Σ c_i below every feasible cost (the MCOT integrand is
/// non-negative, its variables were not), and the line search then trades that violation for
/// objective, which made the low-speed MCOT solves take two to three times the iterations.
#[derive(Debug, Clone)]
pub struct MultipleShooting {
    /// The problem.
    pub problem: GaitProblem,
    layout: Layout,
    initial: Option<Vec<f64>>,
    values: LastValues,
}

/// The intervals' end states and costs at the last point whose values were asked for, so the
/// objective and the constraints at one trial point share one integration.
#[derive(Debug, Default)]
struct LastValues(Mutex<Option<IntervalValues>>);

/// A point and every interval's (φ, c_i) there.
#[derive(Debug)]
struct IntervalValues {
    x: Vec<f64>,
    ends: Vec<[f64; 5]>,
}

impl Clone for LastValues {
    fn clone(&self) -> Self {
        Self::default()
    }
}

/// Which kind of element a constraint block is.
enum BlockKind {
    /// The integration of interval i: reads (z_i, F_i, F_{i+1}).
    Integrate(usize),
    /// The linear part of interval i's rows: reads z_{i+1}.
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
        let layout = NodeTrajectory::<f64>::layout_for(&[n + 1; 5])?;
        Ok(Self {
            problem,
            layout,
            initial: None,
            values: LastValues::default(),
        })
    }

    /// Starts the solve from `x` (a warm start or another guess) instead of guess 0.
    pub fn with_start(mut self, x: Vec<f64>) -> Result<Self, super::GaitError> {
        self.layout.ensure_len(x.len())?;
        self.initial = Some(x);
        Ok(self)
    }

    /// The variable layout.
    pub fn layout(&self) -> &Layout {
        &self.layout
    }

    /// Index of entry `k` of field `field` (0 x, 1 y, 2 vx, 3 vy, 4 force).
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
                rows: 4 * i..4 * i + 4,
                objective: true,
            },
            BlockKind::Join(i) => Block {
                vars: self.state_vars(i + 1).to_vec(),
                rows: 4 * i..4 * i + 4,
                objective: false,
            },
            BlockKind::Periodic => Block {
                vars: [self.state_vars(0), self.state_vars(n)].concat(),
                rows: 4 * n..4 * n + 4,
                objective: false,
            },
            BlockKind::Length(i) => Block {
                vars: vec![self.var(0, i), self.var(1, i)],
                rows: 4 * n + 4 + i..4 * n + 5 + i,
                objective: false,
            },
        }
    }

    fn num_blocks(&self) -> usize {
        3 * self.problem.nodes + 2
    }

    /// Calls `each(i, out)` with interval i's end state and cost `out` = (φ, c_i) at `x`, in
    /// order. Values (`f64`) come from one parallel integration per point, kept for the next
    /// call at the same point; dual numbers are integrated here.
    fn for_each_interval<D: Scalar>(
        &self,
        x: &[D],
        mut each: impl FnMut(usize, [D; 5]),
    ) -> EvalResult<()> {
        if D::NDERIV > 0 {
            for i in 0..self.problem.nodes {
                each(i, self.interval_end(x, i)?);
            }
            return Ok(());
        }
        let at: Vec<f64> = x.iter().map(|v| v.re()).collect();
        let mut last = self.values.0.lock().unwrap_or_else(|e| e.into_inner());
        if last.as_ref().is_none_or(|kept| kept.x != at) {
            let ends = self.interval_values(&at)?;
            *last = Some(IntervalValues { x: at, ends });
        }
        let kept = last.as_ref().expect("values just stored");
        for (i, end) in kept.ends.iter().enumerate() {
            each(i, end.map(D::from));
        }
        Ok(())
    }

    /// Every interval's (φ, c_i) at `x`, integrated in parallel.
    fn interval_values(&self, x: &[f64]) -> EvalResult<Vec<[f64; 5]>> {
        (0..self.problem.nodes)
            .into_par_iter()
            .map(|i| self.interval_end(x, i))
            .collect()
    }

    /// Interval i's (φ, c_i) at `x`: its integration block at the block's variables.
    fn interval_end<D: Scalar>(&self, x: &[D], i: usize) -> EvalResult<[D; 5]> {
        let inputs: Vec<D> = self.block(i).vars.iter().map(|&v| x[v]).collect();
        let mut out = [D::from(0.0); 5];
        self.problem.interval_element(&inputs, &mut out)?;
        Ok(out)
    }

    /// Packs a trajectory into the flat variable vector.
    pub fn pack(&self, t: &NodeTrajectory<f64>) -> Result<Vec<f64>, super::GaitError> {
        let expected: Vec<usize> = self.layout.fields().iter().map(|f| f.len).collect();
        if t.vec_lengths() != expected {
            return Err(super::GaitError::Invalid(format!(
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
    /// The largest block is the periodicity condition on the first and last states (4 + 4);
    /// an interval has 6 variables (its start state and the two node forces).
    const MAX_ELEMENT_VARS: usize = 8;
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
        5 * self.problem.nodes + 5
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
        for row in 4 * n + 4..self.num_constraints() {
            b.lower[row] = self.problem.lmin;
            b.upper[row] = self.problem.lmax;
        }
        b
    }
    fn start(&self) -> Vec<f64> {
        if let Some(x) = &self.initial {
            return x.clone();
        }
        self.pack(&guess(&self.problem, 0))
            .unwrap_or_else(|_| self.layout.start())
    }
    fn variable_names(&self) -> Vec<String> {
        self.layout.names()
    }
    fn constraint_names(&self) -> Vec<String> {
        let n = self.problem.nodes;
        let mut names = Vec::with_capacity(self.num_constraints());
        for i in 0..n {
            for what in ["x", "y", "vx", "vy"] {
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
        let mut f = D::from(0.0);
        self.for_each_interval(x, |_, out| f += out[4])?;
        Ok(f)
    }
    fn constraints<D: Scalar>(&self, x: &[D], g: &mut [D]) -> EvalResult<()> {
        let n = self.problem.nodes;
        self.for_each_interval(x, |i, out| {
            let next = self.state_vars(i + 1).map(|v| x[v]);
            for r in 0..4 {
                g[4 * i + r] = out[r] - next[r];
            }
        })?;
        for k in 2 * n..self.num_blocks() {
            let block = self.block(k);
            let local: Vec<D> = block.vars.iter().map(|&v| x[v]).collect();
            self.constraint_block(k, &local, &mut g[block.rows])?;
        }
        Ok(())
    }
    fn structure(&self) -> Option<Structure> {
        Some(Structure {
            objective_terms: Vec::new(),
            constraint_blocks: (0..self.num_blocks()).map(|k| self.block(k)).collect(),
        })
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
