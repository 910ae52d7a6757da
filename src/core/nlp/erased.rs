//! [`ErasedModel`]: a [`Model`] behind one vtable per scalar type, so that [`ModelNlp`] and
//! the derivative drivers are compiled once, here, for every model that goes through it.
//!
//! A `ModelNlp<M>` is compiled again for each model type M: its derivative drivers at every
//! dual width the model may need, the sparse scatter and the `Nlp` methods. A registry of a
//! hundred models (`stride-hs`, the HS and COPS sets) or a command line that checks a dozen
//! pays that a hundred or a dozen times. Erased, a model costs only its own element
//! functions at the scalar types the drivers use ([`visit_scalars`], between the model's
//! `MIN_ELEMENT_VARS` and `MAX_ELEMENT_VARS`), and its constant data (dimensions, bounds,
//! start, names, structure) is read once. The derivatives are the same bits: the drivers do
//! the same arithmetic on the same types, only the call into the model is indirect. This is
//! the model layer's counterpart of [`crate::ocp::ErasedOcp`].

use std::any::Any;
use std::sync::Arc;

use super::{Bounds, DerivativeMode, Model, ModelError, ModelNlp, Nlp, Structure};
use crate::ad::{EvalError, EvalResult, Scalar, ScalarTable, ScalarVisitor, visit_scalars};

/// The element functions of [`Model`] at one scalar type, as an object.
trait Elements<D>: Send + Sync {
    fn objective_term(&self, k: usize, x: &[D]) -> EvalResult<D>;
    fn constraint_block(&self, k: usize, x: &[D], g: &mut [D]) -> EvalResult<()>;
}

impl<M: Model + Send, D: Scalar> Elements<D> for M {
    fn objective_term(&self, k: usize, x: &[D]) -> EvalResult<D> {
        Model::objective_term(self, k, x)
    }
    fn constraint_block(&self, k: usize, x: &[D], g: &mut [D]) -> EvalResult<()> {
        Model::constraint_block(self, k, x, g)
    }
}

/// The full functions of [`Model`], evaluated in `f64` only (values and the consistency
/// check; derivatives come from the elements).
trait Full: Send + Sync {
    fn objective(&self, x: &[f64]) -> EvalResult<f64>;
    fn constraints(&self, x: &[f64], g: &mut [f64]) -> EvalResult<()>;
}

impl<M: Model + Send> Full for M {
    fn objective(&self, x: &[f64]) -> EvalResult<f64> {
        Model::objective(self, x)
    }
    fn constraints(&self, x: &[f64], g: &mut [f64]) -> EvalResult<()> {
        Model::constraints(self, x, g)
    }
}

/// Fills the table for model `M` (the entry of type D an `Arc<dyn Elements<D>>`) with the
/// types of [`visit_scalars`] between its element bounds.
struct TableBuilder<M> {
    model: Arc<M>,
    table: ScalarTable,
}

impl<M: Model + Send + 'static> ScalarVisitor for TableBuilder<M> {
    const MAX_INPUTS: usize = M::MAX_ELEMENT_VARS;
    const MIN_INPUTS: usize = M::MIN_ELEMENT_VARS;
    fn visit<D: Scalar>(&mut self) {
        let elements: Arc<dyn Elements<D>> = self.model.clone();
        self.table.push(elements);
    }
    fn skip(&mut self) {
        self.table.skip();
    }
}

/// The values of the model's non-generic methods.
struct Data {
    name: String,
    num_variables: usize,
    num_constraints: usize,
    variable_bounds: Bounds,
    constraint_bounds: Bounds,
    start: Vec<f64>,
    variable_names: Vec<String>,
    constraint_names: Vec<String>,
    structure: Option<Structure>,
    element_vars: std::ops::RangeInclusive<usize>,
}

/// A [`Model`] with its element functions compiled for the scalar types stride's drivers use
/// and its constant data read once; [`ErasedModel::into_nlp`] makes the `f64` [`Nlp`] of it
/// with the `ModelNlp` compiled in this crate.
#[derive(Clone)]
pub struct ErasedModel {
    full: Arc<dyn Full>,
    elements: Arc<ScalarTable>,
    data: Arc<Data>,
}

impl ErasedModel {
    /// Erases `model`: compiles its element functions for the scalar types its derivatives
    /// can need and reads its constant data. An erased model is returned as it is (with its
    /// model's element bounds, not the `usize::MAX` its type declares).
    pub fn new<M: Model + Send + 'static>(model: M) -> Self {
        if let Some(erased) = (&model as &dyn Any).downcast_ref::<Self>() {
            return erased.clone();
        }
        let data = Arc::new(Data {
            name: model.name(),
            num_variables: model.num_variables(),
            num_constraints: model.num_constraints(),
            variable_bounds: model.variable_bounds(),
            constraint_bounds: model.constraint_bounds(),
            start: model.start(),
            variable_names: model.variable_names(),
            constraint_names: model.constraint_names(),
            structure: model.structure(),
            element_vars: M::MIN_ELEMENT_VARS..=M::MAX_ELEMENT_VARS,
        });
        let mut builder = TableBuilder {
            model: Arc::new(model),
            table: ScalarTable::default(),
        };
        visit_scalars(&mut builder);
        Self {
            full: builder.model,
            elements: Arc::new(builder.table),
            data,
        }
    }

    /// The model as an `f64` [`Nlp`] with derivatives as `mode` says: [`ModelNlp::new`]'s
    /// checks, with the element sizes checked against the model's own
    /// `MIN_ELEMENT_VARS ..= MAX_ELEMENT_VARS`.
    pub fn into_nlp(self, mode: DerivativeMode) -> Result<Box<dyn Nlp + Send + Sync>, ModelError> {
        let sizes = self.data.element_vars.clone();
        Ok(Box::new(ModelNlp::with_element_sizes(self, mode, sizes)?))
    }

    /// The model's element functions at scalar type `D`. Every type the drivers evaluate an
    /// element with is in the table as long as the elements respect the model's declared
    /// sizes, which [`ErasedModel::into_nlp`] checks; a miss is a bug in stride, reported as
    /// an evaluation error.
    fn elements<D: Scalar>(&self) -> EvalResult<&dyn Elements<D>> {
        match self.elements.get::<D, dyn Elements<D>>() {
            Some(elements) => Ok(elements),
            None => Err(EvalError::new(format!(
                "stride bug: model '{}' (elements of {:?} variables) was evaluated with the \
                 scalar type {}, which its derivatives should not need",
                self.data.name,
                self.data.element_vars,
                std::any::type_name::<D>()
            ))),
        }
    }
}

/// `x` as `f64` values if `D` is `f64`, else an error naming what was asked.
fn as_values<D: Scalar>(x: &[D], what: &str) -> EvalResult<Vec<f64>> {
    let values = x
        .iter()
        .map(|v| (v as &dyn Any).downcast_ref::<f64>().copied());
    values.collect::<Option<Vec<f64>>>().ok_or_else(|| {
        EvalError::new(format!(
            "an erased model's {what} is evaluated in f64 only, not {}",
            std::any::type_name::<D>()
        ))
    })
}

impl Model for ErasedModel {
    fn name(&self) -> String {
        self.data.name.clone()
    }
    fn num_variables(&self) -> usize {
        self.data.num_variables
    }
    fn num_constraints(&self) -> usize {
        self.data.num_constraints
    }
    fn variable_bounds(&self) -> Bounds {
        self.data.variable_bounds.clone()
    }
    fn constraint_bounds(&self) -> Bounds {
        self.data.constraint_bounds.clone()
    }
    fn start(&self) -> Vec<f64> {
        self.data.start.clone()
    }
    fn variable_names(&self) -> Vec<String> {
        self.data.variable_names.clone()
    }
    fn constraint_names(&self) -> Vec<String> {
        self.data.constraint_names.clone()
    }
    fn objective<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
        let x = as_values(x, "objective")?;
        Ok(D::from(self.full.objective(&x)?))
    }
    fn constraints<D: Scalar>(&self, x: &[D], g: &mut [D]) -> EvalResult<()> {
        let x = as_values(x, "constraint function")?;
        let mut values = vec![0.0; g.len()];
        self.full.constraints(&x, &mut values)?;
        for (g, v) in g.iter_mut().zip(values) {
            *g = D::from(v);
        }
        Ok(())
    }
    fn structure(&self) -> Option<Structure> {
        self.data.structure.clone()
    }
    fn objective_term<D: Scalar>(&self, k: usize, x: &[D]) -> EvalResult<D> {
        self.elements::<D>()?.objective_term(k, x)
    }
    fn constraint_block<D: Scalar>(&self, k: usize, x: &[D], g: &mut [D]) -> EvalResult<()> {
        self.elements::<D>()?.constraint_block(k, x, g)
    }
}
