//! [`OcpNlp`]: a transcribed problem as the NLP the solvers take, with the derivatives its
//! method calls for.

use crate::ad::{EvalResult, SparsityPattern};
use crate::nlp::{ModelNlp, Nlp, ProblemInfo};

use super::condensed::CondensedNlp;
use super::error::OcpError;
use super::model::OcpModel;
use super::problem::Ocp;
use super::solution::Costates;

/// An [`OcpModel`] as an NLP: element-wise exact derivatives ([`ModelNlp::exact`]) for
/// multiple shooting and collocation, condensed ones ([`CondensedNlp`]) for single shooting.
pub enum OcpNlp {
    /// Multiple shooting or collocation.
    Elements(Box<ModelNlp<OcpModel>>),
    /// Single shooting.
    Condensed(Box<CondensedNlp>),
}

impl OcpNlp {
    /// The NLP of `model`; errors name the bound, start or name list that is inconsistent.
    pub fn new(model: OcpModel) -> Result<Self, OcpError> {
        if !model.layout().node_states {
            return Ok(Self::Condensed(Box::new(CondensedNlp::new(model)?)));
        }
        let problem = model.problem().name();
        ModelNlp::exact(model)
            .map(|nlp| Self::Elements(Box::new(nlp)))
            .map_err(|e| OcpError::Problem {
                problem,
                message: e.to_string(),
            })
    }

    /// The transcribed problem.
    pub fn model(&self) -> &OcpModel {
        match self {
            Self::Elements(nlp) => nlp.model(),
            Self::Condensed(nlp) => nlp.model(),
        }
    }

    /// The costates at the NLP point `x` from the multipliers `lambda` (IPOPT's sign
    /// convention, `stride::solve::Solution::lambda`): those of
    /// [`OcpModel::costates`] for multiple shooting and collocation, and for single shooting
    /// the state adjoints of the pass ([`CondensedNlp::costates`]) at t₁ … t_N, the same λ(t)
    /// multiple shooting gives.
    pub fn costates(&self, x: &[f64], lambda: &[f64]) -> EvalResult<Costates> {
        match self {
            Self::Elements(nlp) => Ok(nlp.model().costates(x, lambda)),
            Self::Condensed(nlp) => nlp.costates(x, lambda),
        }
    }

    fn inner(&self) -> &dyn Nlp {
        match self {
            Self::Elements(nlp) => nlp.as_ref(),
            Self::Condensed(nlp) => nlp.as_ref(),
        }
    }
}

impl Nlp for OcpNlp {
    fn info(&self) -> &ProblemInfo {
        self.inner().info()
    }
    fn objective(&self, x: &[f64]) -> EvalResult<f64> {
        self.inner().objective(x)
    }
    fn gradient(&self, x: &[f64], g: &mut [f64]) -> EvalResult<()> {
        self.inner().gradient(x, g)
    }
    fn constraints(&self, x: &[f64], c: &mut [f64]) -> EvalResult<()> {
        self.inner().constraints(x, c)
    }
    fn jacobian_pattern(&self) -> &SparsityPattern {
        self.inner().jacobian_pattern()
    }
    fn jacobian(&self, x: &[f64], values: &mut [f64]) -> EvalResult<()> {
        self.inner().jacobian(x, values)
    }
    fn hessian_pattern(&self) -> &SparsityPattern {
        self.inner().hessian_pattern()
    }
    fn hessian(&self, x: &[f64], sigma: f64, lambda: &[f64], values: &mut [f64]) -> EvalResult<()> {
        self.inner().hessian(x, sigma, lambda, values)
    }
}
