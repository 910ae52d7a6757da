//! Single shooting's pieces: the elements of the grid pass (intervals, path nodes, boundary,
//! terminal cost), where each reads its inputs — a state of the pass or a variable — and the
//! values of the pass itself. [`CondensedNlp`](super::CondensedNlp) differentiates the same
//! elements.

use crate::ad::{EvalResult, Scalar};

use super::elements::{self, Grid};
use super::layout::Layout;
use super::problem::Ocp;
use super::transcription::Integrator;

/// One elementary map of the single-shooting pass.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Element {
    /// Interval i: (s_i, its controls, p) ↦ (s_{i+1}, its objective term).
    Interval(usize),
    /// The path constraints at node i: (s_i, the node's control, p).
    Path(usize),
    /// The boundary constraints: (s_0, s_N, p).
    Boundary,
    /// The terminal cost: (s_N, p).
    Terminal,
}

/// Where an element's input comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Input {
    /// Component r of the state s_i of the pass.
    State(usize, usize),
    /// Variable j of the NLP.
    Var(usize),
}

/// The single-shooting pass of a problem on its grid.
pub(super) struct Pass<'a, P> {
    pub problem: &'a P,
    pub grid: &'a Grid,
    pub layout: &'a Layout,
    pub integrator: Integrator,
}

impl<P: Ocp> Pass<'_, P> {
    /// The elements in pass order: intervals, path nodes, boundary, terminal cost.
    pub(super) fn elements(&self) -> Vec<Element> {
        let l = self.layout;
        let paths = if l.nc > 0 { l.intervals + 1 } else { 0 };
        let mut all: Vec<Element> = (0..l.intervals).map(Element::Interval).collect();
        all.extend((0..paths).map(Element::Path));
        if l.nb > 0 {
            all.push(Element::Boundary);
        }
        all.push(Element::Terminal);
        all
    }

    /// The inputs of element `e`, in the order its function reads them.
    pub(super) fn element_inputs(&self, e: Element) -> Vec<Input> {
        let l = self.layout;
        let state = |i: usize| (0..l.nx).map(move |r| Input::State(i, r));
        let vars = |v: Vec<usize>| v.into_iter().map(Input::Var);
        let params = l.parameters().map(Input::Var);
        match e {
            Element::Interval(i) => state(i)
                .chain(vars(l.interval_controls(i)))
                .chain(params)
                .collect(),
            Element::Path(i) => state(i)
                .chain(vars(l.node_control(i).collect()))
                .chain(params)
                .collect(),
            Element::Boundary => state(0).chain(state(l.intervals)).chain(params).collect(),
            Element::Terminal => state(l.intervals).chain(params).collect(),
        }
    }

    /// Number of outputs of element `e`.
    pub(super) fn element_outputs(&self, e: Element) -> usize {
        let l = self.layout;
        match e {
            Element::Interval(_) => l.nx + 1,
            Element::Path(_) => l.nc,
            Element::Boundary => l.nb,
            Element::Terminal => 1,
        }
    }

    /// Element `e` at its inputs `v`.
    pub(super) fn eval_element<D: Scalar>(
        &self,
        e: Element,
        v: &[D],
        out: &mut [D],
    ) -> EvalResult<()> {
        match e {
            Element::Interval(i) => {
                elements::shooting_interval(self.problem, self.grid, self.integrator, i, v, out)?
            }
            Element::Path(i) => elements::path_node(self.problem, self.grid, i, v, out),
            Element::Boundary => elements::boundary(self.problem, v, out),
            Element::Terminal => out[0] = elements::terminal(self.problem, v),
        }
        Ok(())
    }

    /// The values of `inputs` from the pass's node `states` and the variables `x`.
    pub(super) fn gather<D: Scalar>(&self, inputs: &[Input], states: &[Vec<D>], x: &[D]) -> Vec<D> {
        inputs
            .iter()
            .map(|input| match *input {
                Input::State(i, r) => states[i][r],
                Input::Var(j) => x[j],
            })
            .collect()
    }

    /// The intervals' outputs along the grid, each starting from the previous one's end.
    pub(super) fn chain<D: Scalar>(&self, x: &[D]) -> EvalResult<Vec<Vec<D>>> {
        let l = self.layout;
        let mut states = vec![x[l.state(0)].to_vec()];
        let mut outputs = Vec::with_capacity(l.intervals);
        for i in 0..l.intervals {
            let v = self.gather(&self.element_inputs(Element::Interval(i)), &states, x);
            let mut out = vec![D::from(0.0); l.nx + 1];
            self.eval_element(Element::Interval(i), &v, &mut out)?;
            states.push(out[..l.nx].to_vec());
            outputs.push(out);
        }
        Ok(outputs)
    }

    /// The node states s_0 … s_N from the intervals' outputs at `x`.
    pub(super) fn states_of<D: Scalar>(&self, x: &[D], intervals: &[Vec<D>]) -> Vec<Vec<D>> {
        let nx = self.layout.nx;
        let first = x[self.layout.state(0)].to_vec();
        std::iter::once(first)
            .chain(intervals.iter().map(|o| o[..nx].to_vec()))
            .collect()
    }

    /// The terminal cost at the end of the pass.
    pub(super) fn terminal<D: Scalar>(&self, x: &[D], intervals: &[Vec<D>]) -> D {
        let states = self.states_of(x, intervals);
        let v = self.gather(&self.element_inputs(Element::Terminal), &states, x);
        elements::terminal(self.problem, &v)
    }

    /// Path, boundary and state-bound rows of the pass.
    pub(super) fn constraints<D: Scalar>(
        &self,
        x: &[D],
        intervals: &[Vec<D>],
        g: &mut [D],
    ) -> EvalResult<()> {
        let l = self.layout;
        let states = self.states_of(x, intervals);
        for e in self.elements() {
            let rows = match e {
                Element::Path(i) => l.path(i),
                Element::Boundary => l.boundary_rows(),
                Element::Interval(_) | Element::Terminal => continue,
            };
            let v = self.gather(&self.element_inputs(e), &states, x);
            self.eval_element(e, &v, &mut g[rows])?;
        }
        if !l.bounded_states.is_empty() {
            for (i, state) in states.iter().enumerate().skip(1) {
                for (row, &j) in l.state_rows(i).zip(&l.bounded_states) {
                    g[row] = state[j];
                }
            }
        }
        Ok(())
    }
}
