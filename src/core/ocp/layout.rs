//! Where each state, control and parameter of a transcribed problem lives in the NLP's
//! variable vector, and where each constraint row lives.
//!
//! Variables, node by node so the KKT matrix is banded: for i = 0..=N the node state X_i, the
//! node's control U_i (every node for linear controls, nodes 0..N−1 for constant ones), then
//! for i < N the interval's K − 1 interior collocation states (none for shooting); the static
//! parameters last. Single shooting has the state at node 0 only. Rows: the dynamics of each
//! interval (n_x continuity rows for multiple shooting, K·n_x collocation rows, none for
//! single shooting), then the path constraints node by node, then the boundary rows, then
//! (single shooting) the bounded states at nodes 1..=N.

use std::ops::Range;

use super::transcription::Controls;

/// The index arithmetic of one transcription.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Layout {
    /// Intervals N.
    pub intervals: usize,
    /// States n_x.
    pub nx: usize,
    /// Controls n_u.
    pub nu: usize,
    /// Parameters n_p.
    pub np: usize,
    /// Path constraints per node n_c.
    pub nc: usize,
    /// Boundary constraints n_b.
    pub nb: usize,
    /// Interior collocation states per interval (K − 1; 0 for shooting).
    pub interior: usize,
    /// Dynamics rows per interval (n_x for shooting, K·n_x for collocation).
    pub dynamics_rows: usize,
    /// The control parametrisation.
    pub controls: Controls,
    /// Whether every node's state is a variable (false for single shooting: node 0 only).
    pub node_states: bool,
    /// The states whose bounds are rows at nodes 1..=N (single shooting; empty otherwise).
    pub bounded_states: Vec<usize>,
}

impl Layout {
    fn stride(&self) -> usize {
        if self.node_states {
            self.nx + self.nu + self.interior * self.nx
        } else {
            self.nu
        }
    }

    fn node_start(&self, i: usize) -> usize {
        i * self.stride()
    }

    /// Number of variables.
    pub fn num_variables(&self) -> usize {
        self.parameters().end
    }

    /// Number of constraint rows.
    pub fn num_constraints(&self) -> usize {
        self.last_row()
    }

    /// The state at node i (0..=N; only node 0 without [`Layout::node_states`]).
    pub fn state(&self, i: usize) -> Range<usize> {
        debug_assert!(
            self.node_states || i == 0,
            "single shooting has no state {i}"
        );
        let s = self.node_start(i);
        s..s + self.nx
    }

    /// Number of control vectors (N or N + 1).
    pub fn num_control_nodes(&self) -> usize {
        match self.controls {
            Controls::Constant => self.intervals,
            Controls::Linear => self.intervals + 1,
        }
    }

    /// Control vector k (0..[`Layout::num_control_nodes`]).
    pub fn control(&self, k: usize) -> Range<usize> {
        let s = self.node_start(k) + self.nx;
        s..s + self.nu
    }

    /// The control vector in force at node i: U_i, or U_{N−1} at the last node of
    /// piecewise-constant controls.
    pub fn node_control(&self, i: usize) -> Range<usize> {
        self.control(i.min(self.num_control_nodes() - 1))
    }

    /// The controls interval i reads: U_i, or U_i and U_{i+1} for linear controls.
    pub fn interval_controls(&self, i: usize) -> Vec<usize> {
        match self.controls {
            Controls::Constant => self.control(i).collect(),
            Controls::Linear => self.control(i).chain(self.control(i + 1)).collect(),
        }
    }

    /// Interior collocation state j (1..K) of interval i.
    pub fn interior_state(&self, i: usize, j: usize) -> Range<usize> {
        let s = self.node_start(i) + self.nx + self.nu + (j - 1) * self.nx;
        s..s + self.nx
    }

    /// The static parameters.
    pub fn parameters(&self) -> Range<usize> {
        let last = self.node_start(self.intervals) + self.nx;
        let s = match self.controls {
            Controls::Constant => last,
            Controls::Linear => last + self.nu,
        };
        s..s + self.np
    }

    /// The dynamics rows of interval i.
    pub fn dynamics(&self, i: usize) -> Range<usize> {
        let s = i * self.dynamics_rows;
        s..s + self.dynamics_rows
    }

    /// The path-constraint rows of node i.
    pub fn path(&self, i: usize) -> Range<usize> {
        let s = self.intervals * self.dynamics_rows + i * self.nc;
        s..s + self.nc
    }

    /// The boundary rows.
    pub fn boundary_rows(&self) -> Range<usize> {
        let s = self.intervals * self.dynamics_rows + (self.intervals + 1) * self.nc;
        s..s + self.nb
    }

    /// The rows of the [`Layout::bounded_states`] at node i (1..=N).
    pub fn state_rows(&self, i: usize) -> Range<usize> {
        let k = self.bounded_states.len();
        let s = self.boundary_rows().end + (i - 1) * k;
        s..s + k
    }

    fn last_row(&self) -> usize {
        if self.bounded_states.is_empty() {
            self.boundary_rows().end
        } else {
            self.state_rows(self.intervals).end
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_variable_and_row_has_one_place() {
        for (controls, interior) in [(Controls::Constant, 0), (Controls::Linear, 2)] {
            let l = Layout {
                intervals: 3,
                nx: 2,
                nu: 1,
                np: 2,
                nc: 1,
                nb: 2,
                interior,
                dynamics_rows: 2 * (interior + 1),
                controls,
                node_states: true,
                bounded_states: Vec::new(),
            };
            let mut seen = vec![0; l.num_variables()];
            let mut mark = |r: Range<usize>| r.for_each(|v| seen[v] += 1);
            for i in 0..=3 {
                mark(l.state(i));
            }
            for k in 0..l.num_control_nodes() {
                mark(l.control(k));
            }
            for i in 0..3 {
                for j in 1..=interior {
                    mark(l.interior_state(i, j));
                }
            }
            mark(l.parameters());
            assert!(seen.iter().all(|&c| c == 1), "{controls:?}: {seen:?}");
            let mut rows = vec![0; l.num_constraints()];
            let mut mark = |r: Range<usize>| r.for_each(|v| rows[v] += 1);
            (0..3).for_each(|i| mark(l.dynamics(i)));
            (0..=3).for_each(|i| mark(l.path(i)));
            mark(l.boundary_rows());
            assert!(rows.iter().all(|&c| c == 1));
        }
    }

    #[test]
    fn single_shooting_has_the_initial_state_controls_and_parameters() {
        let l = Layout {
            intervals: 3,
            nx: 2,
            nu: 1,
            np: 2,
            nc: 1,
            nb: 2,
            interior: 0,
            dynamics_rows: 0,
            controls: Controls::Linear,
            node_states: false,
            bounded_states: vec![1],
        };
        assert_eq!(l.state(0), 0..2);
        assert_eq!(
            (0..4).map(|k| l.control(k).start).collect::<Vec<_>>(),
            [2, 3, 4, 5]
        );
        assert_eq!(l.parameters(), 6..8);
        assert_eq!((l.path(0), l.boundary_rows()), (0..1, 4..6));
        assert_eq!((l.state_rows(1), l.state_rows(3)), (6..7, 8..9));
        assert_eq!(l.num_constraints(), 9);
    }
}
