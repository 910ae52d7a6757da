//! The closed set of scalar types the runtime-size drivers evaluate a function with, so a
//! function can be compiled for exactly those types ahead of time and called through one
//! vtable per type ([`crate::ocp::ErasedOcp`]; the model layer's `ErasedModel` likewise).

use super::Scalar;
use super::sym_dual2::{SymDual2Width, Width};
use num_dual::{DualSVec64, HyperDualSVec64};
use std::any::{Any, TypeId};
use std::marker::PhantomData;
use std::sync::Arc;

/// Something done once per scalar type, for a function of `MIN_INPUTS` to `MAX_INPUTS`
/// inputs.
pub trait ScalarVisitor {
    /// The most inputs the function is called with, as [`VectorFn::MAX_INPUTS`](super::VectorFn::MAX_INPUTS).
    const MAX_INPUTS: usize;
    /// The fewest inputs the function is called with, as
    /// [`VectorFn::MIN_INPUTS`](super::VectorFn::MIN_INPUTS) (default 0).
    const MIN_INPUTS: usize = 0;
    /// Called once for each type.
    fn visit<D: Scalar>(&mut self);
    /// Called in place of `visit` for a type of the full list that a function of
    /// `MIN_INPUTS` to `MAX_INPUTS` inputs does not need, so a visitor can keep every type's
    /// position.
    fn skip(&mut self) {}
}

/// Visits `f64` and every dual type that [`jacobian_into`](super::drivers::jacobian_into),
/// [`weighted_hessian_into`](super::drivers::weighted_hessian_into) and
/// [`jacobian_and_hessians_into`](super::drivers::jacobian_and_hessians_into) use for a function
/// of `V::MIN_INPUTS` to `V::MAX_INPUTS` inputs: the first-order widths 1, 2, 4, 8, 12, 16, 32,
/// the one-pass second-order widths 1 … 6 and the 4×4 and 16×16 hyper-dual blocks, always in
/// this order (a type not needed is skipped in its place). The guards are the drivers' own
/// (each width for the sizes the drivers choose it for), so a type not needed is not compiled
/// for the visitor either; the test below records what the drivers use and checks it against
/// this list.
pub fn visit_scalars<V: ScalarVisitor>(v: &mut V) {
    // A width is chosen for the sizes (previous width, width] and needed where they meet
    // [MIN_INPUTS, MAX_INPUTS]; `if const`, so a type not needed is not instantiated.
    v.visit::<f64>();
    if const { V::MIN_INPUTS <= 1 } {
        v.visit::<DualSVec64<1>>();
    } else {
        v.skip();
    }
    if const { V::MIN_INPUTS <= 2 } {
        v.visit::<DualSVec64<2>>();
    } else {
        v.skip();
    }
    if const { V::MAX_INPUTS > 2 && V::MIN_INPUTS <= 4 } {
        v.visit::<DualSVec64<4>>();
    } else {
        v.skip();
    }
    if const { V::MAX_INPUTS > 4 && V::MIN_INPUTS <= 8 } {
        v.visit::<DualSVec64<8>>();
    } else {
        v.skip();
    }
    if const { V::MAX_INPUTS > 8 && V::MIN_INPUTS <= 12 } {
        v.visit::<DualSVec64<12>>();
    } else {
        v.skip();
    }
    if const { V::MAX_INPUTS > 12 && V::MIN_INPUTS <= 16 } {
        v.visit::<DualSVec64<16>>();
    } else {
        v.skip();
    }
    if const { V::MAX_INPUTS > 16 } {
        v.visit::<DualSVec64<32>>();
    } else {
        v.skip();
    }
    if const { V::MIN_INPUTS <= 1 } {
        v.visit::<<Width<1> as SymDual2Width>::Dual>();
    } else {
        v.skip();
    }
    if const { V::MIN_INPUTS <= 2 } {
        v.visit::<<Width<2> as SymDual2Width>::Dual>();
    } else {
        v.skip();
    }
    if const { V::MAX_INPUTS > 2 && V::MIN_INPUTS <= 3 } {
        v.visit::<<Width<3> as SymDual2Width>::Dual>();
    } else {
        v.skip();
    }
    if const { V::MAX_INPUTS > 3 && V::MIN_INPUTS <= 4 } {
        v.visit::<<Width<4> as SymDual2Width>::Dual>();
    } else {
        v.skip();
    }
    if const { V::MAX_INPUTS > 4 && V::MIN_INPUTS <= 5 } {
        v.visit::<<Width<5> as SymDual2Width>::Dual>();
    } else {
        v.skip();
    }
    if const { V::MAX_INPUTS > 5 && V::MIN_INPUTS <= 6 } {
        v.visit::<<Width<6> as SymDual2Width>::Dual>();
    } else {
        v.skip();
    }
    if const { V::MAX_INPUTS > 6 && V::MIN_INPUTS <= 16 } {
        v.visit::<HyperDualSVec64<4, 4>>();
    } else {
        v.skip();
    }
    if const { V::MAX_INPUTS > 16 } {
        v.visit::<HyperDualSVec64<16, 16>>();
    } else {
        v.skip();
    }
}

/// The position of `D` in the full list of [`visit_scalars`] (`None`: not in it). Every
/// comparison is between constants once `D` is known, so the search compiles to its answer.
fn scalar_position<D: Scalar>() -> Option<usize> {
    let mut search = Position::<D> {
        next: 0,
        found: None,
        scalar: PhantomData,
    };
    visit_scalars(&mut search);
    search.found
}

/// The visitor of [`scalar_position`].
struct Position<D> {
    next: usize,
    found: Option<usize>,
    scalar: PhantomData<D>,
}

impl<D: Scalar> ScalarVisitor for Position<D> {
    const MAX_INPUTS: usize = usize::MAX;
    fn visit<T: Scalar>(&mut self) {
        if TypeId::of::<T>() == TypeId::of::<D>() {
            self.found = Some(self.next);
        }
        self.next += 1;
    }
    fn skip(&mut self) {
        self.next += 1;
    }
}

/// One object per scalar type of [`visit_scalars`], at that type's position in the full list
/// (`None` where a function did not need the type): the vtables of an erased function, filled
/// by a visitor with [`ScalarTable::push`] and [`ScalarTable::skip`] in `visit_scalars` order
/// and read with [`ScalarTable::get`].
#[derive(Default)]
pub struct ScalarTable(Vec<Option<Box<dyn Any + Send + Sync>>>);

impl ScalarTable {
    /// Adds the entry of the next type: `Arc<T>`, where T is the erased function's object
    /// type at that scalar type (e.g. `dyn Functions<D>`).
    pub fn push<T: ?Sized + Send + Sync + 'static>(&mut self, entry: Arc<T>) {
        self.0.push(Some(Box::new(entry)));
    }

    /// Skips the next type's place.
    pub fn skip(&mut self) {
        self.0.push(None);
    }

    /// The entry of scalar type `D` as a `T`, if it was pushed as one. The position is a
    /// constant once `D` is known, so the lookup is an index and one type comparison.
    pub fn get<D: Scalar, T: ?Sized + Send + Sync + 'static>(&self) -> Option<&T> {
        let entry = scalar_position::<D>().and_then(|k| self.0.get(k)?.as_ref())?;
        entry.downcast_ref::<Arc<T>>().map(|arc| arc.as_ref())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ad::drivers::{jacobian_and_hessians_into, jacobian_into, weighted_hessian_into};
    use crate::ad::{EvalResult, VectorFn};
    use std::any::TypeId;
    use std::collections::BTreeSet;
    use std::sync::Mutex;

    /// The type ids `visit_scalars` lists for `L` to `M` inputs.
    struct Listed<const L: usize, const M: usize>(BTreeSet<TypeId>);

    impl<const L: usize, const M: usize> ScalarVisitor for Listed<L, M> {
        const MAX_INPUTS: usize = M;
        const MIN_INPUTS: usize = L;
        fn visit<D: Scalar>(&mut self) {
            self.0.insert(TypeId::of::<D>());
        }
    }

    /// A function of `L` to `M` inputs recording the scalar type of every evaluation.
    struct Recording<const L: usize, const M: usize>(Mutex<BTreeSet<TypeId>>);

    impl<const L: usize, const M: usize> VectorFn for Recording<L, M> {
        const MAX_INPUTS: usize = M;
        const MIN_INPUTS: usize = L;
        fn len_out(&self) -> usize {
            2
        }
        fn eval<D: Scalar>(&self, x: &[D], out: &mut [D]) -> EvalResult<()> {
            self.0.lock().unwrap().insert(TypeId::of::<D>());
            out[0] = x.iter().fold(D::from(1.0), |a, &b| a * b);
            out[1] = x.iter().fold(D::from(0.0), |a, &b| a + b.sin());
            Ok(())
        }
    }

    /// Between their bounds the drivers use only listed types, and every listed type is used
    /// for some n when the upper bound is at least 40.
    fn drivers_use_only_listed_types<const L: usize, const M: usize>() {
        let f = Recording::<L, M>(Mutex::new(BTreeSet::new()));
        for n in L.max(1)..=M.min(40) {
            let x: Vec<f64> = (0..n).map(|i| 0.1 * (i + 1) as f64).collect();
            let (mut values, mut jac) = (vec![0.0; 2], vec![0.0; 2 * n]);
            jacobian_into(&f, &x, &mut values, &mut jac).unwrap();
            let (mut grad, mut hess) = (vec![0.0; n], vec![0.0; n * n]);
            weighted_hessian_into(&f, &x, &[1.0, 2.0], &mut grad, &mut hess).unwrap();
            if n <= 6 {
                let mut hessians = vec![0.0; n * (n + 1)];
                jacobian_and_hessians_into(&f, &x, &mut values, &mut jac, &mut hessians).unwrap();
            }
        }
        f.eval(&[1.0], &mut [0.0, 0.0]).unwrap();
        let mut listed = Listed::<L, M>(BTreeSet::new());
        visit_scalars(&mut listed);
        let used = f.0.into_inner().unwrap();
        assert!(
            used.is_subset(&listed.0),
            "L = {L}, M = {M}: the drivers used {} types, {} of them not listed",
            used.len(),
            used.difference(&listed.0).count()
        );
        if M >= 40 {
            assert_eq!(used, listed.0, "every listed type is used for some n ≤ 40");
        }
        if L == M {
            // A dense function of n inputs: f64, one Jacobian width and one second-order
            // type (the fused and the Hessian pass share `SymDual2` up to 6).
            assert_eq!(listed.0.len(), 3, "L = M = {M}");
        }
    }

    #[test]
    fn the_drivers_evaluate_only_the_listed_scalar_types() {
        drivers_use_only_listed_types::<0, 1>();
        drivers_use_only_listed_types::<0, 2>();
        drivers_use_only_listed_types::<0, 3>();
        drivers_use_only_listed_types::<0, 4>();
        drivers_use_only_listed_types::<0, 5>();
        drivers_use_only_listed_types::<0, 6>();
        drivers_use_only_listed_types::<0, 7>();
        drivers_use_only_listed_types::<0, 8>();
        drivers_use_only_listed_types::<0, 9>();
        drivers_use_only_listed_types::<0, 12>();
        drivers_use_only_listed_types::<0, 13>();
        drivers_use_only_listed_types::<0, 16>();
        drivers_use_only_listed_types::<0, 17>();
        drivers_use_only_listed_types::<0, 40>();
        drivers_use_only_listed_types::<0, { usize::MAX }>();
        drivers_use_only_listed_types::<2, 2>();
        drivers_use_only_listed_types::<3, 3>();
        drivers_use_only_listed_types::<3, 9>();
        drivers_use_only_listed_types::<6, 6>();
        drivers_use_only_listed_types::<7, 7>();
        drivers_use_only_listed_types::<10, 10>();
        drivers_use_only_listed_types::<13, 40>();
        drivers_use_only_listed_types::<16, 16>();
        drivers_use_only_listed_types::<17, 17>();
    }
}
