//! The evaluation counters and clock the framework keeps around the user's NLP: every
//! algorithm sees the problem through [`Counted`], so counts and evaluation time mean the same
//! for every algorithm.

use crate::ad::{EvalResult, SparsityPattern};
use crate::nlp::{Nlp, ProblemInfo};
use serde::{Deserialize, Serialize};
use std::cell::Cell;
use std::time::Instant;

/// Numbers of model evaluations in a solve.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct EvalCounts {
    /// Objective values.
    pub objective: usize,
    /// Objective gradients.
    pub gradient: usize,
    /// Constraint values.
    pub constraints: usize,
    /// Constraint Jacobians.
    pub jacobian: usize,
    /// Lagrangian Hessians.
    pub hessian: usize,
}

impl EvalCounts {
    /// Every call, of any kind.
    pub fn total(&self) -> usize {
        self.objective + self.gradient + self.constraints + self.jacobian + self.hessian
    }
}

/// An NLP whose evaluations are counted and timed.
pub(crate) struct Counted<'a> {
    nlp: &'a dyn Nlp,
    counts: Cell<EvalCounts>,
    seconds: Cell<f64>,
}

impl<'a> Counted<'a> {
    pub fn new(nlp: &'a dyn Nlp) -> Self {
        Self {
            nlp,
            counts: Cell::new(EvalCounts::default()),
            seconds: Cell::new(0.0),
        }
    }

    /// Evaluation counts so far.
    pub fn counts(&self) -> EvalCounts {
        self.counts.get()
    }

    /// Seconds spent in evaluations so far.
    pub fn seconds(&self) -> f64 {
        self.seconds.get()
    }

    /// Runs one evaluation, counting it with `bump` and adding its time to the clock.
    fn timed<T>(&self, bump: impl FnOnce(&mut EvalCounts), eval: impl FnOnce() -> T) -> T {
        let mut c = self.counts.get();
        bump(&mut c);
        self.counts.set(c);
        let start = Instant::now();
        let result = eval();
        self.seconds
            .set(self.seconds.get() + start.elapsed().as_secs_f64());
        result
    }
}

impl Nlp for Counted<'_> {
    fn info(&self) -> &ProblemInfo {
        self.nlp.info()
    }

    fn objective(&self, x: &[f64]) -> EvalResult<f64> {
        self.timed(|c| c.objective += 1, || self.nlp.objective(x))
    }

    fn gradient(&self, x: &[f64], g: &mut [f64]) -> EvalResult<()> {
        self.timed(|c| c.gradient += 1, || self.nlp.gradient(x, g))
    }

    fn constraints(&self, x: &[f64], c: &mut [f64]) -> EvalResult<()> {
        self.timed(|n| n.constraints += 1, || self.nlp.constraints(x, c))
    }

    fn jacobian_pattern(&self) -> &SparsityPattern {
        self.nlp.jacobian_pattern()
    }

    fn jacobian(&self, x: &[f64], values: &mut [f64]) -> EvalResult<()> {
        self.timed(|c| c.jacobian += 1, || self.nlp.jacobian(x, values))
    }

    fn hessian_pattern(&self) -> &SparsityPattern {
        self.nlp.hessian_pattern()
    }

    fn hessian(&self, x: &[f64], sigma: f64, lambda: &[f64], values: &mut [f64]) -> EvalResult<()> {
        self.timed(
            |c| c.hessian += 1,
            || self.nlp.hessian(x, sigma, lambda, values),
        )
    }
}
