//! IPOPT's output: banner and problem statistics, and the iteration log (the final summary is
//! the framework's, [`crate::solve`]).

use super::problem::Problem;
use crate::solve::format::sci;
use crate::solve::{IterationRecord, PhaseKind, Scaling};
use std::io::Write;

/// Banner and problem statistics.
pub(crate) fn header(out: &mut dyn Write, p: &Problem<'_>, solver: &str) {
    let info = p.nlp.info();
    let (xl, xu) = (&info.variable_bounds.lower, &info.variable_bounds.upper);
    let (gl, gu) = (&info.constraint_bounds.lower, &info.constraint_bounds.upper);
    let count = |lo: &[f64], hi: &[f64], idx: &mut dyn Iterator<Item = usize>, a: bool, b: bool| {
        idx.filter(|&i| lo[i].is_finite() == a && hi[i].is_finite() == b)
            .count()
    };
    let n = info.n();
    let jac = p.jacobian_pattern();
    let eq_nnz = jac
        .rows()
        .iter()
        .filter(|&&r| p.row_slack[r].is_none())
        .count();
    let ineq_rows = &p.slack_rows;
    let _ = writeln!(
        out,
        "This is stride's interior-point solver (the IPOPT algorithm), linear solver {solver}.\n"
    );
    let _ = writeln!(
        out,
        "Number of nonzeros in equality constraint Jacobian...: {:>8}",
        eq_nnz
    );
    let _ = writeln!(
        out,
        "Number of nonzeros in inequality constraint Jacobian.: {:>8}",
        jac.nnz() - eq_nnz
    );
    let _ = writeln!(
        out,
        "Number of nonzeros in Lagrangian Hessian.............: {:>8}\n",
        p.hessian_pattern().nnz()
    );
    let _ = writeln!(
        out,
        "Total number of variables............................: {n:>8}"
    );
    let _ = writeln!(
        out,
        "                     variables with only lower bounds: {:>8}",
        count(xl, xu, &mut (0..n), true, false)
    );
    let _ = writeln!(
        out,
        "                variables with lower and upper bounds: {:>8}",
        count(xl, xu, &mut (0..n), true, true)
    );
    let _ = writeln!(
        out,
        "                     variables with only upper bounds: {:>8}",
        count(xl, xu, &mut (0..n), false, true)
    );
    let _ = writeln!(
        out,
        "Total number of equality constraints.................: {:>8}",
        p.m - ineq_rows.len()
    );
    let _ = writeln!(
        out,
        "Total number of inequality constraints...............: {:>8}",
        ineq_rows.len()
    );
    let _ = writeln!(
        out,
        "        inequality constraints with only lower bounds: {:>8}",
        count(gl, gu, &mut ineq_rows.iter().copied(), true, false)
    );
    let _ = writeln!(
        out,
        "   inequality constraints with lower and upper bounds: {:>8}",
        count(gl, gu, &mut ineq_rows.iter().copied(), true, true)
    );
    let _ = writeln!(
        out,
        "        inequality constraints with only upper bounds: {:>8}\n",
        count(gl, gu, &mut ineq_rows.iter().copied(), false, true)
    );
    scaling(out, &p.scaling);
}

/// The NLP scaling line, when some factor is not 1.
fn scaling(out: &mut dyn Write, d: &Scaling) {
    if !d.is_active() {
        return;
    }
    let scaled: Vec<f64> = d
        .constraints
        .iter()
        .copied()
        .filter(|&c| c != 1.0)
        .collect();
    let smallest = scaled.iter().fold(1.0f64, |a, &c| a.min(c));
    let _ = writeln!(
        out,
        "NLP scaling: objective factor {}; {} of {} constraints scaled (smallest factor {})\n",
        sci(d.objective, 3),
        scaled.len(),
        d.constraints.len(),
        sci(smallest, 3)
    );
}

/// One line of the iteration log; the column header every 10 iterations.
pub(crate) fn iteration(out: &mut dyn Write, r: &IterationRecord) {
    if r.iter.is_multiple_of(10) {
        let _ = writeln!(
            out,
            "iter    objective    inf_pr   inf_du lg(mu)  ||d||  lg(rg) alpha_du alpha_pr  ls"
        );
    }
    // IPOPT's columns: "%4d%c%14.7e %7.2e %7.2e %5.1f %7.2e %5s %7.2e %7.2e%c%3d", the
    // character after the iteration an `r` in restoration, "   - " when there is no δ_w.
    let rg = if r.regularization > 0.0 {
        format!("{:5.1}", r.regularization.log10())
    } else {
        "   - ".into()
    };
    let phase = match r.phase {
        PhaseKind::Regular => ' ',
        PhaseKind::Restoration => 'r',
    };
    let _ = writeln!(
        out,
        "{:>4}{phase}{:>14} {} {} {:5.1} {} {rg} {} {}{}{:3}",
        r.iter,
        sci(r.objective, 7),
        sci(r.inf_pr, 2),
        sci(r.inf_du, 2),
        r.mu.log10(),
        sci(r.step_norm, 2),
        sci(r.alpha_du, 2),
        sci(r.alpha_pr, 2),
        r.tag,
        r.line_search_trials
    );
}
