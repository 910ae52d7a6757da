//! Automatic differentiation: the [`Scalar`] bound, smooth replacements for non-smooth
//! functions, derivative drivers (dense and element-sparse), and finite
//! differences. It knows no problem: the derivative checker of an NLP lives in `nlp`.

pub mod drivers;
mod error;
pub mod fd;
mod function;
pub mod noise;
mod scalar;
pub mod scalars;
pub mod smooth;
pub mod sparse;
pub mod sym_dual2;
pub mod taylor;

pub use drivers::{
    gradient, gradient_static, hessian, hessian_static, jacobian, jacobian_static, weighted_hessian,
};
pub use error::{EvalError, EvalResult};
pub use function::{ScalarFn, VectorFn};
pub use scalar::Scalar;
pub use scalars::{ScalarTable, ScalarVisitor, visit_scalars};
pub use smooth::{smooth_abs, smooth_acos, smooth_clamp, smooth_max, smooth_min};
pub use sparse::{Element, ElementFn, PatternError, PatternLocator, SparsityPattern};
pub use sym_dual2::SymDual2;
