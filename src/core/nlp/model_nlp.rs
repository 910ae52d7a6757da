//! A [`Model`] turned into an `f64` [`Nlp`] with exact AD or finite-difference derivatives.

use super::{Model, Nlp, ProblemInfo};
use crate::ad::fd::Scheme;
use crate::ad::sparse::{
    ElementHessians, ElementStructure, LocalDerivatives, SparseHessian, SparseJacobian,
    StructureError,
};
use crate::ad::{Element, ElementFn, EvalError, EvalResult, Scalar, SparsityPattern};
use std::ops::RangeInclusive;
use std::sync::Mutex;
use thiserror::Error;

/// How [`ModelNlp`] computes derivatives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DerivativeMode {
    /// Exact, by forward-mode AD per element.
    Exact,
    /// Finite differences per element (gradient/Jacobian with step `h`; Hessian by central
    /// differences of those gradients with step `hessian_h`).
    FiniteDifference {
        /// Difference scheme for first derivatives.
        scheme: Scheme,
        /// Relative step for first derivatives.
        h: f64,
        /// Relative step for differencing gradients into the Hessian.
        hessian_h: f64,
    },
}

impl DerivativeMode {
    /// Central differences with their default steps (6e-6; Hessian 1e-4).
    pub fn central() -> Self {
        Self::FiniteDifference {
            scheme: Scheme::Central,
            h: 6e-6,
            hessian_h: 1e-4,
        }
    }

    fn first(self) -> LocalDerivatives {
        match self {
            Self::Exact => LocalDerivatives::Exact,
            Self::FiniteDifference { scheme, h, .. } => {
                LocalDerivatives::FiniteDifference { scheme, h }
            }
        }
    }

    fn second(self) -> LocalDerivatives {
        match self {
            Self::Exact => LocalDerivatives::Exact,
            Self::FiniteDifference {
                scheme, hessian_h, ..
            } => LocalDerivatives::FiniteDifference {
                scheme,
                h: hessian_h,
            },
        }
    }
}

/// A model's declared data is inconsistent.
#[derive(Debug, Error)]
pub enum ModelError {
    /// A vector has the wrong length.
    #[error("model '{model}': {what} has length {got}, expected {expected}")]
    Length {
        /// Model name.
        model: String,
        /// Which vector.
        what: &'static str,
        /// Its length.
        got: usize,
        /// The expected length.
        expected: usize,
    },
    /// A bound pair is crossed or NaN.
    #[error("model '{model}': {what} '{name}' has lower bound {lower} > upper bound {upper}")]
    CrossedBounds {
        /// Model name.
        model: String,
        /// "variable" or "constraint".
        what: &'static str,
        /// Entry name.
        name: String,
        /// Lower bound.
        lower: f64,
        /// Upper bound.
        upper: f64,
    },
    /// The start point is not finite.
    #[error("model '{model}': start value of '{name}' is {value}")]
    NonFiniteStart {
        /// Model name.
        model: String,
        /// Variable name.
        name: String,
        /// The value.
        value: f64,
    },
    /// The element structure is invalid.
    #[error("model '{model}': {source}")]
    Structure {
        /// Model name.
        model: String,
        /// What is wrong.
        source: StructureError,
    },
    /// An element has more variables than the model declares
    /// ([`Model::MAX_ELEMENT_VARS`](super::Model::MAX_ELEMENT_VARS)).
    #[error(
        "model '{model}': {element} has {vars} variables but the model declares MAX_ELEMENT_VARS = {max}"
    )]
    ElementTooLarge {
        /// Model name.
        model: String,
        /// Which element ("objective term k" or "constraint block k").
        element: String,
        /// Its number of variables.
        vars: usize,
        /// The declared bound.
        max: usize,
    },
    /// An element has fewer variables than the model declares
    /// ([`Model::MIN_ELEMENT_VARS`](super::Model::MIN_ELEMENT_VARS)).
    #[error(
        "model '{model}': {element} has {vars} variables but the model declares MIN_ELEMENT_VARS = {min}"
    )]
    ElementTooSmall {
        /// Model name.
        model: String,
        /// Which element ("objective term k" or "constraint block k").
        element: String,
        /// Its number of variables.
        vars: usize,
        /// The declared bound.
        min: usize,
    },
    /// A constraint row is computed by no block.
    #[error("model '{model}': constraint row '{row}' is not computed by any constraint block")]
    UncoveredRow {
        /// Model name.
        model: String,
        /// Row name.
        row: String,
    },
    /// The elements do not reproduce the full functions at the start point.
    #[error(
        "model '{model}': at the start point the elements give {what} = {elements} but the full function gives {full}"
    )]
    InconsistentElements {
        /// Model name.
        model: String,
        /// Which value.
        what: String,
        /// Value from the elements.
        elements: f64,
        /// Value from the full function.
        full: f64,
    },
    /// The model cannot be evaluated at its start point.
    #[error("model '{model}': evaluation at the start point failed: {source}")]
    StartEvaluation {
        /// Model name.
        model: String,
        /// The evaluation error.
        source: EvalError,
    },
}

/// The objective terms followed by the constraint blocks, as one [`ElementFn`] whose outputs
/// are the m constraint rows and, as row m, the objective.
struct Stacked<'a, M> {
    model: &'a M,
    n_terms: usize,
}

impl<M: Model> ElementFn for Stacked<'_, M> {
    const MAX_ELEMENT_VARS: usize = M::MAX_ELEMENT_VARS;
    const MIN_ELEMENT_VARS: usize = M::MIN_ELEMENT_VARS;
    fn eval_element<D: Scalar>(&self, e: usize, x: &[D], out: &mut [D]) -> EvalResult<()> {
        if e < self.n_terms {
            out[0] = self.model.objective_term(e, x)?;
            Ok(())
        } else {
            self.model.constraint_block(e - self.n_terms, x, out)
        }
    }
}

/// Where each entry of the stacked (m + 1)-row Jacobian goes: the constraint Jacobian's
/// entries in its pattern order, then the objective gradient's.
#[derive(Debug, Clone)]
struct Split {
    /// The constraint Jacobian's pattern (rows < m of the stacked pattern).
    pattern: SparsityPattern,
    /// For each constraint Jacobian entry, its position among the stacked entries.
    jacobian: Vec<usize>,
    /// For each gradient entry (row m), its column and position among the stacked entries.
    gradient: Vec<(usize, usize)>,
}

impl Split {
    fn new(stacked: &SparsityPattern, m: usize) -> Self {
        let (mut jacobian, mut gradient) = (Vec::new(), Vec::new());
        for (k, (row, col)) in stacked.entries().enumerate() {
            if row < m {
                jacobian.push(k);
            } else {
                gradient.push((col, k));
            }
        }
        Self {
            pattern: stacked.filtered(m, |row, _| row < m),
            jacobian,
            gradient,
        }
    }
}

/// The first derivatives of every element at one point, and (exact mode) the element
/// Hessians taken along, for the gradient, Jacobian and Hessian at that point.
#[derive(Debug, Default)]
struct Derivatives {
    x: Option<Vec<f64>>,
    stacked: Vec<f64>,
    kept: ElementHessians,
}

/// A [`Model`] as an `f64` [`Nlp`]: values from the model's full functions (so the derivative
/// checker differences them independently of the elements), derivatives per element (exact or
/// finite differences, in parallel), sparsity patterns computed once.
///
/// The objective terms and the constraint blocks are one element structure with the objective
/// as row m, so one pass over the elements gives the gradient and the Jacobian at a point — a
/// block's objective output ([`Block::objective`](super::Block::objective)) comes from the
/// same evaluation as its rows — and in exact mode the element Hessians as well.
pub struct ModelNlp<M> {
    model: M,
    info: ProblemInfo,
    mode: DerivativeMode,
    n_terms: usize,
    stacked: SparseJacobian,
    split: Split,
    hessian: SparseHessian,
    at: Mutex<Derivatives>,
}

impl<M: Model> ModelNlp<M> {
    /// The model with exact derivatives.
    pub fn exact(model: M) -> Result<Self, ModelError> {
        Self::new(model, DerivativeMode::Exact)
    }

    /// The model with derivatives computed as `mode` says; validates dimensions, bounds, the
    /// element structure and its consistency with the full functions at the start point.
    pub fn new(model: M, mode: DerivativeMode) -> Result<Self, ModelError> {
        Self::with_element_sizes(model, mode, M::MIN_ELEMENT_VARS..=M::MAX_ELEMENT_VARS)
    }

    /// [`ModelNlp::new`] with the elements' numbers of variables checked against `sizes`
    /// instead of `M`'s declared bounds (an erased model's are its model's).
    pub(super) fn with_element_sizes(
        model: M,
        mode: DerivativeMode,
        sizes: RangeInclusive<usize>,
    ) -> Result<Self, ModelError> {
        let info = ProblemInfo::of_model(&model)?;
        let (n, m) = (info.n(), info.m());
        let structure = model.structure().unwrap_or_else(|| dense_structure(n, m));
        let (elements, n_terms) = stacked_elements(&info, &structure, sizes)?;
        let stacked = SparseJacobian::new(elements.clone());
        let nlp = Self {
            split: Split::new(stacked.pattern(), m),
            hessian: SparseHessian::new(elements),
            stacked,
            at: Mutex::default(),
            model,
            info,
            mode,
            n_terms,
        };
        nlp.check_consistency()?;
        Ok(nlp)
    }

    /// The model.
    pub fn model(&self) -> &M {
        &self.model
    }

    /// The derivative mode.
    pub fn mode(&self) -> DerivativeMode {
        self.mode
    }

    fn stacked_fn(&self) -> Stacked<'_, M> {
        Stacked {
            model: &self.model,
            n_terms: self.n_terms,
        }
    }

    /// At x0: the elements' objective (terms and block outputs) = f and their rows = g, to
    /// 1e-10 relative.
    fn check_consistency(&self) -> Result<(), ModelError> {
        let x0 = &self.info.start;
        let model = self.info.name.clone();
        let fail = |source| ModelError::StartEvaluation {
            model: model.clone(),
            source,
        };
        let m = self.info.m();
        let full_f = self.objective(x0).map_err(fail)?;
        let mut full_g = vec![0.0; m];
        self.model.constraints(x0, &mut full_g).map_err(fail)?;
        let mut elements = vec![0.0; m + 1];
        self.stacked
            .structure()
            .values(&self.stacked_fn(), x0, &mut elements)
            .map_err(fail)?;
        full_functions_match_elements(&self.info, (full_f, &full_g), &elements)
    }

    /// Runs `use_at` on the elements' derivatives at `x`, computing them unless the last call
    /// was at the same point: in exact mode the elements are differentiated to second order
    /// where they are small, and their Hessians kept for [`hessian`](Nlp::hessian).
    fn with_derivatives<T>(
        &self,
        x: &[f64],
        use_at: impl FnOnce(&Derivatives) -> T,
    ) -> EvalResult<T> {
        let mut at = self.at.lock().unwrap_or_else(|e| e.into_inner());
        if at.x.as_deref() != Some(x) {
            at.x = None;
            let d = &mut *at;
            d.stacked.resize(self.stacked.pattern().nnz(), 0.0);
            match self.mode {
                DerivativeMode::Exact => self.stacked.eval_keeping_hessians(
                    &self.stacked_fn(),
                    x,
                    &mut d.stacked,
                    &mut d.kept,
                )?,
                DerivativeMode::FiniteDifference { .. } => {
                    d.kept = ElementHessians::default();
                    self.stacked
                        .eval(&self.stacked_fn(), x, self.mode.first(), &mut d.stacked)?
                }
            }
            at.x = Some(x.to_vec());
        }
        Ok(use_at(&at))
    }
}

/// The full functions (f, g) at the start point equal the sums of their elements, `elements`
/// = (g, f) stacked, to 1e-10 relative.
fn full_functions_match_elements(
    info: &ProblemInfo,
    (full_f, full_g): (f64, &[f64]),
    elements: &[f64],
) -> Result<(), ModelError> {
    let m = info.m();
    let pairs = std::iter::once(("objective".to_string(), elements[m], full_f)).chain(
        elements
            .iter()
            .zip(full_g)
            .zip(&info.constraint_names)
            .map(|((&e, &f), name)| (name.clone(), e, f)),
    );
    for (what, elements, full) in pairs {
        if !full.is_finite() {
            return Err(ModelError::StartEvaluation {
                model: info.name.clone(),
                source: EvalError(format!("{what} is {full}")),
            });
        }
        let gap = (elements - full).abs();
        if gap.is_nan() || gap > 1e-10 * full.abs().max(1.0) {
            return Err(ModelError::InconsistentElements {
                model: info.name.clone(),
                what,
                elements,
                full,
            });
        }
    }
    Ok(())
}

fn dense_structure(n: usize, m: usize) -> super::Structure {
    let all: Vec<usize> = (0..n).collect();
    let blocks = if m > 0 {
        vec![super::Block {
            vars: all.clone(),
            rows: 0..m,
            objective: false,
        }]
    } else {
        vec![]
    };
    super::Structure {
        objective_terms: vec![all],
        constraint_blocks: blocks,
    }
}

impl ProblemInfo {
    /// The dimensions, bounds, start and names of `model`, validated: every length matches,
    /// no bound pair is crossed or NaN, the start is finite.
    pub fn of_model<M: Model>(model: &M) -> Result<Self, ModelError> {
        let info = ProblemInfo {
            name: model.name(),
            variable_bounds: model.variable_bounds(),
            constraint_bounds: model.constraint_bounds(),
            start: model.start(),
            variable_names: model.variable_names(),
            constraint_names: model.constraint_names(),
        };
        validate_info(&info, model.num_variables(), model.num_constraints())?;
        Ok(info)
    }
}

/// Every length of `info` matches n and m, no bound pair is crossed or NaN, the start is finite.
fn validate_info(info: &ProblemInfo, n: usize, m: usize) -> Result<(), ModelError> {
    let name = info.name.clone();
    let lengths = [
        ("start point", info.start.len(), n),
        ("variable lower bounds", info.variable_bounds.lower.len(), n),
        ("variable upper bounds", info.variable_bounds.upper.len(), n),
        ("variable names", info.variable_names.len(), n),
        (
            "constraint lower bounds",
            info.constraint_bounds.lower.len(),
            m,
        ),
        (
            "constraint upper bounds",
            info.constraint_bounds.upper.len(),
            m,
        ),
        ("constraint names", info.constraint_names.len(), m),
    ];
    for (what, got, expected) in lengths {
        if got != expected {
            return Err(ModelError::Length {
                model: name,
                what,
                got,
                expected,
            });
        }
    }
    check_bounds(
        &name,
        "variable",
        &info.variable_bounds,
        &info.variable_names,
    )?;
    check_bounds(
        &name,
        "constraint",
        &info.constraint_bounds,
        &info.constraint_names,
    )?;
    if let Some((value, var)) = info
        .start
        .iter()
        .zip(&info.variable_names)
        .find(|(v, _)| !v.is_finite())
    {
        return Err(ModelError::NonFiniteStart {
            model: name,
            name: var.clone(),
            value: *value,
        });
    }
    Ok(())
}

fn check_bounds(
    model: &str,
    what: &'static str,
    bounds: &super::Bounds,
    names: &[String],
) -> Result<(), ModelError> {
    for ((&lower, &upper), name) in bounds.lower.iter().zip(&bounds.upper).zip(names) {
        if lower.is_nan() || upper.is_nan() || lower > upper {
            let (model, name) = (model.to_string(), name.clone());
            return Err(ModelError::CrossedBounds {
                model,
                what,
                name,
                lower,
                upper,
            });
        }
    }
    Ok(())
}

/// The model's objective terms and constraint blocks as the elements of the stacked function
/// (g, f) — a term's row is m, a block's rows its own and m if it adds to the objective —
/// after checking that the blocks cover every row at least once and that every element has a
/// number of variables in `sizes` ([`Model::MIN_ELEMENT_VARS`](super::Model::MIN_ELEMENT_VARS)
/// ..= [`Model::MAX_ELEMENT_VARS`](super::Model::MAX_ELEMENT_VARS)).
/// Also the number of objective terms. Not generic, so compiled once for every model.
fn stacked_elements(
    info: &ProblemInfo,
    structure: &super::Structure,
    sizes: RangeInclusive<usize>,
) -> Result<(ElementStructure, usize), ModelError> {
    check_row_coverage(info, structure)?;
    check_element_sizes(info, structure, sizes)?;
    let (n, m) = (info.n(), info.m());
    let terms = structure.objective_terms.iter().map(|vars| Element {
        vars: vars.clone(),
        rows: vec![m],
    });
    let blocks = structure.constraint_blocks.iter().map(|b| Element {
        vars: b.vars.clone(),
        rows: b.rows.clone().chain(b.objective.then_some(m)).collect(),
    });
    let elements = terms.chain(blocks).enumerate().collect();
    let elements =
        ElementStructure::new(n, m + 1, elements).map_err(|source| ModelError::Structure {
            model: info.name.clone(),
            source,
        })?;
    Ok((elements, structure.objective_terms.len()))
}

/// Every element's number of variables in `sizes`.
fn check_element_sizes(
    info: &ProblemInfo,
    structure: &super::Structure,
    sizes: RangeInclusive<usize>,
) -> Result<(), ModelError> {
    let terms = (structure.objective_terms.iter().enumerate())
        .map(|(k, vars)| (format!("objective term {k}"), vars.len()));
    let blocks = (structure.constraint_blocks.iter().enumerate())
        .map(|(k, b)| (format!("constraint block {k}"), b.vars.len()));
    let Some((element, vars)) = terms.chain(blocks).find(|(_, vars)| !sizes.contains(vars)) else {
        return Ok(());
    };
    let model = info.name.clone();
    Err(if vars > *sizes.end() {
        ModelError::ElementTooLarge {
            model,
            element,
            vars,
            max: *sizes.end(),
        }
    } else {
        ModelError::ElementTooSmall {
            model,
            element,
            vars,
            min: *sizes.start(),
        }
    })
}

fn check_row_coverage(info: &ProblemInfo, structure: &super::Structure) -> Result<(), ModelError> {
    let m = info.m();
    let mut covered = vec![false; m];
    for (k, block) in structure.constraint_blocks.iter().enumerate() {
        if block.rows.end > m {
            let source = StructureError::RowOutOfRange {
                element: structure.objective_terms.len() + k,
                row: block.rows.start.max(m),
                m,
            };
            return Err(ModelError::Structure {
                model: info.name.clone(),
                source,
            });
        }
        for r in block.rows.clone() {
            covered[r] = true;
        }
    }
    match covered.iter().position(|&c| !c) {
        Some(r) => Err(ModelError::UncoveredRow {
            model: info.name.clone(),
            row: info.constraint_names[r].clone(),
        }),
        None => Ok(()),
    }
}

impl<M: Model> Nlp for ModelNlp<M> {
    fn info(&self) -> &ProblemInfo {
        &self.info
    }

    fn objective(&self, x: &[f64]) -> EvalResult<f64> {
        self.model.objective(x)
    }

    fn gradient(&self, x: &[f64], g: &mut [f64]) -> EvalResult<()> {
        self.with_derivatives(x, |d| {
            g.fill(0.0);
            for &(col, k) in &self.split.gradient {
                g[col] = d.stacked[k];
            }
        })
    }

    fn constraints(&self, x: &[f64], c: &mut [f64]) -> EvalResult<()> {
        self.model.constraints(x, c)
    }

    fn jacobian_pattern(&self) -> &SparsityPattern {
        &self.split.pattern
    }

    fn jacobian(&self, x: &[f64], values: &mut [f64]) -> EvalResult<()> {
        self.with_derivatives(x, |d| {
            for (v, &k) in values.iter_mut().zip(&self.split.jacobian) {
                *v = d.stacked[k];
            }
        })
    }

    fn hessian_pattern(&self) -> &SparsityPattern {
        self.hessian.pattern()
    }

    /// The element Hessians kept by the last gradient or Jacobian evaluation at `x` are
    /// weighted by (λ, σ); the others are differentiated here.
    fn hessian(&self, x: &[f64], sigma: f64, lambda: &[f64], values: &mut [f64]) -> EvalResult<()> {
        let mut w = lambda.to_vec();
        w.push(sigma);
        let at = self.at.lock().unwrap_or_else(|e| e.into_inner());
        let stacked = self.stacked_fn();
        self.hessian
            .eval_kept(&stacked, x, &w, self.mode.second(), &at.kept, values)
    }
}
