//! The NLP's variable and constraint bounds and names from the problem's, placed by the
//! [`Layout`].

use crate::nlp::Bounds;

use super::layout::Layout;
use super::problem::Ocp;

fn place(b: &mut Bounds, at: std::ops::Range<usize>, from: &Bounds) {
    b.lower[at.clone()].copy_from_slice(&from.lower);
    b.upper[at].copy_from_slice(&from.upper);
}

/// State bounds on every node and collocation state (the initial and final ones at the first
/// and last node), control and parameter bounds.
pub(super) fn variables<P: Ocp>(problem: &P, l: &Layout) -> Bounds {
    let mut b = Bounds::free(l.num_variables());
    let states = problem.state_bounds();
    let nodes = if l.node_states { l.intervals } else { 0 };
    for i in 0..=nodes {
        let node = match i {
            0 => problem.initial_state_bounds(),
            i if i == l.intervals => problem.final_state_bounds(),
            _ => states.clone(),
        };
        place(&mut b, l.state(i), &node);
        if i < l.intervals {
            for j in 1..=l.interior {
                place(&mut b, l.interior_state(i, j), &states);
            }
        }
    }
    let controls = problem.control_bounds();
    for k in 0..l.num_control_nodes() {
        place(&mut b, l.control(k), &controls);
    }
    place(&mut b, l.parameters(), &problem.parameter_bounds());
    b
}

/// Dynamics rows are equalities; path and boundary rows take the problem's bounds, and the
/// state rows of single shooting the state bounds (the final state's at node N).
pub(super) fn constraints<P: Ocp>(problem: &P, l: &Layout) -> Bounds {
    let mut b = Bounds::equal(l.num_constraints(), 0.0);
    let path = problem.path_bounds();
    for i in 0..=l.intervals {
        place(&mut b, l.path(i), &path);
    }
    place(&mut b, l.boundary_rows(), &problem.boundary_bounds());
    if !l.bounded_states.is_empty() {
        let pick = |all: Bounds| Bounds {
            lower: l.bounded_states.iter().map(|&j| all.lower[j]).collect(),
            upper: l.bounded_states.iter().map(|&j| all.upper[j]).collect(),
        };
        let (states, last) = (
            pick(problem.state_bounds()),
            pick(problem.final_state_bounds()),
        );
        for i in 1..=l.intervals {
            let node = if i == l.intervals { &last } else { &states };
            place(&mut b, l.state_rows(i), node);
        }
    }
    b
}

/// The states with a finite bound on some node after the first: under single shooting those
/// bounds become rows.
pub(super) fn bounded_states<P: Ocp>(problem: &P) -> Vec<usize> {
    let (states, last) = (problem.state_bounds(), problem.final_state_bounds());
    let finite = |b: &Bounds, j: usize| b.lower[j].is_finite() || b.upper[j].is_finite();
    (0..problem.num_states())
        .filter(|&j| finite(&states, j) || finite(&last, j))
        .collect()
}

/// `x1[3]` for state x1 at node 3, `x1[3.2]` at interval 3's second collocation point, `u0[3]`
/// for control vector 3, and the parameter names.
pub(super) fn variable_names<P: Ocp>(problem: &P, l: &Layout) -> Vec<String> {
    let mut names = vec![String::new(); l.num_variables()];
    let (states, controls) = (problem.state_names(), problem.control_names());
    let nodes = if l.node_states { l.intervals } else { 0 };
    for i in 0..=nodes {
        for (v, s) in l.state(i).zip(&states) {
            names[v] = format!("{s}[{i}]");
        }
        if i < l.intervals {
            for j in 1..=l.interior {
                for (v, s) in l.interior_state(i, j).zip(&states) {
                    names[v] = format!("{s}[{i}.{j}]");
                }
            }
        }
    }
    for k in 0..l.num_control_nodes() {
        for (v, c) in l.control(k).zip(&controls) {
            names[v] = format!("{c}[{k}]");
        }
    }
    for (v, p) in l.parameters().zip(problem.parameter_names()) {
        names[v] = p;
    }
    names
}

/// `x1'[3]` for the continuity of state x1 over interval 3 (shooting), `x1'[3.2]` for its
/// collocation condition at the interval's second point, `path0[3]` for path constraint 0 at
/// node 3, `boundary1` for boundary constraint 1, `x1[3]` for the bound row of state x1 at
/// node 3 (single shooting).
pub(super) fn constraint_names<P: Ocp>(problem: &P, l: &Layout) -> Vec<String> {
    let mut names = vec![String::new(); l.num_constraints()];
    let states = problem.state_names();
    let points = l.dynamics_rows / l.nx.max(1);
    for i in 0..l.intervals {
        for (r, row) in l.dynamics(i).enumerate() {
            let s = &states[r % l.nx];
            names[row] = if points == 1 {
                format!("{s}'[{i}]")
            } else {
                format!("{s}'[{i}.{}]", r / l.nx + 1)
            };
        }
    }
    for i in 0..=l.intervals {
        for (k, row) in l.path(i).enumerate() {
            names[row] = format!("path{k}[{i}]");
        }
    }
    for (k, row) in l.boundary_rows().enumerate() {
        names[row] = format!("boundary{k}");
    }
    if !l.bounded_states.is_empty() {
        for i in 1..=l.intervals {
            for (row, &j) in l.state_rows(i).zip(&l.bounded_states) {
                names[row] = format!("{}[{i}]", states[j]);
            }
        }
    }
    names
}
