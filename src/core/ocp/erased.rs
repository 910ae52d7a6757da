//! [`ErasedOcp`]: a user's [`Ocp`] behind one vtable per scalar type, so the transcriptions,
//! the integrators and the derivative drivers are compiled once, in stride, for every problem.
//!
//! A generic `OcpModel<P>` would be compiled again in the user's crate for each problem type
//! P: every transcription × integrator × dual width of the drivers, a minute of build time
//! for a ten-line problem. Erased, the user's crate compiles only the problem's own
//! functions at the scalar types the drivers use ([`visit_scalars`]), and the problem's
//! constant data (dimensions, bounds, names, measurements) is read once.

use std::any::Any;
use std::sync::Arc;

use crate::ad::{Scalar, ScalarTable, ScalarVisitor, visit_scalars};
use crate::nlp::Bounds;

use super::problem::{Horizon, Measurement, Ocp};

/// The generic functions of [`Ocp`] at one scalar type, as an object.
trait Functions<D>: Send + Sync {
    fn dynamics(&self, t: D, x: &[D], u: &[D], p: &[D], dx: &mut [D]);
    fn running_cost(&self, t: D, x: &[D], u: &[D], p: &[D]) -> D;
    fn terminal_cost(&self, xf: &[D], p: &[D]) -> D;
    fn path_constraints(&self, t: D, x: &[D], u: &[D], p: &[D], c: &mut [D]);
    fn boundary_constraints(&self, x0: &[D], xf: &[D], p: &[D], b: &mut [D]);
    fn output(&self, t: D, x: &[D], p: &[D], y: &mut [D]);
}

impl<P: Ocp + Send, D: Scalar> Functions<D> for P {
    fn dynamics(&self, t: D, x: &[D], u: &[D], p: &[D], dx: &mut [D]) {
        Ocp::dynamics(self, t, x, u, p, dx)
    }
    fn running_cost(&self, t: D, x: &[D], u: &[D], p: &[D]) -> D {
        Ocp::running_cost(self, t, x, u, p)
    }
    fn terminal_cost(&self, xf: &[D], p: &[D]) -> D {
        Ocp::terminal_cost(self, xf, p)
    }
    fn path_constraints(&self, t: D, x: &[D], u: &[D], p: &[D], c: &mut [D]) {
        Ocp::path_constraints(self, t, x, u, p, c)
    }
    fn boundary_constraints(&self, x0: &[D], xf: &[D], p: &[D], b: &mut [D]) {
        Ocp::boundary_constraints(self, x0, xf, p, b)
    }
    fn output(&self, t: D, x: &[D], p: &[D], y: &mut [D]) {
        Ocp::output(self, t, x, p, y)
    }
}

/// Fills the table for problem `P` (the entry of type D an `Arc<dyn Functions<D>>`) with the
/// types of [`visit_scalars`] up to `P`'s [`Ocp::MAX_ELEMENT_VARS`].
struct TableBuilder<P> {
    problem: Arc<P>,
    table: ScalarTable,
}

impl<P: Ocp + Send + 'static> ScalarVisitor for TableBuilder<P> {
    const MAX_INPUTS: usize = P::MAX_ELEMENT_VARS;
    fn visit<D: Scalar>(&mut self) {
        let functions: Arc<dyn Functions<D>> = self.problem.clone();
        self.table.push(functions);
    }
    fn skip(&mut self) {
        self.table.skip();
    }
}

/// An [`Ocp`] with its functions compiled for the scalar types stride's drivers use and its
/// constant data read once. It is itself an `Ocp`; [`OcpModel::new`](super::OcpModel::new)
/// makes one of every problem, and [`ErasedOcp::downcast_ref`] gives the problem back.
#[derive(Clone)]
pub struct ErasedOcp {
    problem: Arc<dyn Any + Send + Sync>,
    functions: Arc<ScalarTable>,
    max_element_vars: usize,
    data: Arc<Data>,
}

/// The values of the problem's non-generic methods.
struct Data {
    name: String,
    num_states: usize,
    num_controls: usize,
    num_parameters: usize,
    initial_time: f64,
    horizon: Horizon,
    running_cost_scale: f64,
    num_path_constraints: usize,
    path_bounds: Bounds,
    num_boundary_constraints: usize,
    boundary_bounds: Bounds,
    state_bounds: Bounds,
    initial_state_bounds: Bounds,
    final_state_bounds: Bounds,
    control_bounds: Bounds,
    parameter_bounds: Bounds,
    measurements: Vec<Measurement>,
    num_outputs: usize,
    state_names: Vec<String>,
    control_names: Vec<String>,
    parameter_names: Vec<String>,
}

impl Data {
    fn of<P: Ocp>(p: &P) -> Self {
        Self {
            name: p.name(),
            num_states: p.num_states(),
            num_controls: p.num_controls(),
            num_parameters: p.num_parameters(),
            initial_time: p.initial_time(),
            horizon: p.horizon(),
            running_cost_scale: p.running_cost_scale(),
            num_path_constraints: p.num_path_constraints(),
            path_bounds: p.path_bounds(),
            num_boundary_constraints: p.num_boundary_constraints(),
            boundary_bounds: p.boundary_bounds(),
            state_bounds: p.state_bounds(),
            initial_state_bounds: p.initial_state_bounds(),
            final_state_bounds: p.final_state_bounds(),
            control_bounds: p.control_bounds(),
            parameter_bounds: p.parameter_bounds(),
            measurements: p.measurements(),
            num_outputs: p.num_outputs(),
            state_names: p.state_names(),
            control_names: p.control_names(),
            parameter_names: p.parameter_names(),
        }
    }
}

impl ErasedOcp {
    /// Erases `problem`: compiles its functions for the scalar types its transcriptions can
    /// need and reads its constant data.
    pub fn new<P: Ocp + Send + 'static>(problem: P) -> Self {
        if let Some(erased) = (&problem as &dyn Any).downcast_ref::<Self>() {
            return erased.clone();
        }
        let data = Arc::new(Data::of(&problem));
        let mut builder = TableBuilder {
            problem: Arc::new(problem),
            table: ScalarTable::default(),
        };
        visit_scalars(&mut builder);
        Self {
            problem: builder.problem,
            functions: Arc::new(builder.table),
            max_element_vars: P::MAX_ELEMENT_VARS,
            data,
        }
    }

    /// The problem, if it is a `P`.
    pub fn downcast_ref<P: 'static>(&self) -> Option<&P> {
        self.problem.downcast_ref()
    }

    /// The problem's [`Ocp::MAX_ELEMENT_VARS`]: the largest element its functions were
    /// compiled for.
    pub fn max_element_vars(&self) -> usize {
        self.max_element_vars
    }

    /// The problem's functions at scalar type `D`. Every type a transcription evaluates with
    /// is in the table as long as its elements respect [`ErasedOcp::max_element_vars`],
    /// which [`OcpModel::new`](super::OcpModel::new) and the estimators check; a miss is a
    /// bug in stride, not in the problem.
    fn functions<D: Scalar>(&self) -> &dyn Functions<D> {
        match self.functions.get::<D, dyn Functions<D>>() {
            Some(functions) => functions,
            None => panic!(
                "stride bug: problem '{}' (MAX_ELEMENT_VARS = {}) was evaluated with the scalar \
                 type {}, which its transcription should not need",
                self.data.name,
                self.max_element_vars,
                std::any::type_name::<D>()
            ),
        }
    }
}

impl Ocp for ErasedOcp {
    fn name(&self) -> String {
        self.data.name.clone()
    }
    fn num_states(&self) -> usize {
        self.data.num_states
    }
    fn num_controls(&self) -> usize {
        self.data.num_controls
    }
    fn num_parameters(&self) -> usize {
        self.data.num_parameters
    }
    fn initial_time(&self) -> f64 {
        self.data.initial_time
    }
    fn horizon(&self) -> Horizon {
        self.data.horizon
    }
    fn dynamics<D: Scalar>(&self, t: D, x: &[D], u: &[D], p: &[D], dx: &mut [D]) {
        self.functions::<D>().dynamics(t, x, u, p, dx)
    }
    fn running_cost<D: Scalar>(&self, t: D, x: &[D], u: &[D], p: &[D]) -> D {
        self.functions::<D>().running_cost(t, x, u, p)
    }
    fn running_cost_scale(&self) -> f64 {
        self.data.running_cost_scale
    }
    fn terminal_cost<D: Scalar>(&self, xf: &[D], p: &[D]) -> D {
        self.functions::<D>().terminal_cost(xf, p)
    }
    fn num_path_constraints(&self) -> usize {
        self.data.num_path_constraints
    }
    fn path_constraints<D: Scalar>(&self, t: D, x: &[D], u: &[D], p: &[D], c: &mut [D]) {
        self.functions::<D>().path_constraints(t, x, u, p, c)
    }
    fn path_bounds(&self) -> Bounds {
        self.data.path_bounds.clone()
    }
    fn num_boundary_constraints(&self) -> usize {
        self.data.num_boundary_constraints
    }
    fn boundary_constraints<D: Scalar>(&self, x0: &[D], xf: &[D], p: &[D], b: &mut [D]) {
        self.functions::<D>().boundary_constraints(x0, xf, p, b)
    }
    fn boundary_bounds(&self) -> Bounds {
        self.data.boundary_bounds.clone()
    }
    fn state_bounds(&self) -> Bounds {
        self.data.state_bounds.clone()
    }
    fn initial_state_bounds(&self) -> Bounds {
        self.data.initial_state_bounds.clone()
    }
    fn final_state_bounds(&self) -> Bounds {
        self.data.final_state_bounds.clone()
    }
    fn control_bounds(&self) -> Bounds {
        self.data.control_bounds.clone()
    }
    fn parameter_bounds(&self) -> Bounds {
        self.data.parameter_bounds.clone()
    }
    fn measurements(&self) -> Vec<Measurement> {
        self.data.measurements.clone()
    }
    fn num_outputs(&self) -> usize {
        self.data.num_outputs
    }
    fn output<D: Scalar>(&self, t: D, x: &[D], p: &[D], y: &mut [D]) {
        self.functions::<D>().output(t, x, p, y)
    }
    fn state_names(&self) -> Vec<String> {
        self.data.state_names.clone()
    }
    fn control_names(&self) -> Vec<String> {
        self.data.control_names.clone()
    }
    fn parameter_names(&self) -> Vec<String> {
        self.data.parameter_names.clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_dual::DualSVec64;

    /// ẋ = p·x with a declared bound of four element variables.
    struct Growth {
        rate: f64,
    }

    impl Ocp for Growth {
        const MAX_ELEMENT_VARS: usize = 4;
        fn num_states(&self) -> usize {
            1
        }
        fn horizon(&self) -> Horizon {
            Horizon::Fixed(1.0)
        }
        fn dynamics<D: Scalar>(&self, _t: D, x: &[D], _u: &[D], _p: &[D], dx: &mut [D]) {
            dx[0] = x[0] * self.rate;
        }
    }

    #[test]
    fn an_erased_problem_evaluates_as_the_original_and_gives_it_back() {
        let erased = ErasedOcp::new(Growth { rate: 3.0 });
        let x = [DualSVec64::<2>::from_re(2.0).derivative(0)];
        let mut dx = [DualSVec64::<2>::from_re(0.0)];
        Ocp::dynamics(&erased, DualSVec64::from_re(0.0), &x, &[], &[], &mut dx);
        assert_eq!(dx[0].re, 6.0);
        assert_eq!(dx[0].eps.unwrap_generic(nalgebra::U2, nalgebra::U1)[0], 3.0);
        assert_eq!(erased.downcast_ref::<Growth>().map(|g| g.rate), Some(3.0));
        assert!(erased.downcast_ref::<f64>().is_none());
        // Erasing again keeps the table and the declared bound, not usize::MAX.
        let again = ErasedOcp::new(erased.clone());
        assert_eq!(again.max_element_vars(), 4);
        assert!(again.downcast_ref::<Growth>().is_some());
    }
}
