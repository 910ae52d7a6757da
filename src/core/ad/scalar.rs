//! The one scalar bound every model in stride is written against.

use num_dual::DualNum;

/// A real number or a (possibly nested) forward-mode dual number over `f64`.
///
/// Write a model once as `fn f<D: Scalar>(x: &[D]) -> D` and stride evaluates it with `f64` for
/// values, with `DualSVec64<N>` for gradients and Jacobians, and with second-order duals for
/// Hessians. The bound is `DualNum<Primitive = f64> + Copy`:
///
/// * arithmetic with plain constants works with the constant on the **right** (`x * 2.0`, not
///   `2.0 * x`); lift a constant with `D::from(2.0)`;
/// * comparisons (`x < 0.5`, `x < y`) look at the real part only, so branches are allowed and the
///   derivative is that of the branch taken;
/// * `x.re()` gives the real part as `f64` for first-level duals.
///
/// Dynamically sized duals (`DualDVec64`) are not `Copy` and so are not `Scalar`; stride's
/// derivative drivers use fixed-width duals in chunks instead (see [`crate::ad::drivers`]).
/// A scalar owns its data (`'static`), so a problem can be put behind one vtable per scalar
/// type ([`crate::ocp::ErasedOcp`]).
pub trait Scalar: DualNum<Primitive = f64> + Copy + 'static {}

impl<T: DualNum<Primitive = f64> + Copy + 'static> Scalar for T {}
