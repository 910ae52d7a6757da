//! IPOPT's output: banner and problem statistics, the iteration log, the final summary.

use super::callback::PhaseKind;
use super::problem::Problem;
use super::report::{IterationRecord, SolveReport};
use super::scaling::Scaling;
use crate::nlp::Nlp;
use std::io::Write;

/// Banner and problem statistics.
pub(crate) fn header<N: Nlp>(out: &mut dyn Write, p: &Problem<'_, N>, solver: &str) {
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
        .rows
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
        "NLP scaling: objective factor {:.3e}; {} of {} constraints scaled (smallest factor {:.3e})\n",
        d.objective,
        scaled.len(),
        d.constraints.len(),
        smallest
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
    let rg = if r.regularization > 0.0 {
        format!("{:5.1}", r.regularization.log10())
    } else {
        "    -".into()
    };
    let iter = match r.phase {
        PhaseKind::Regular => r.iter.to_string(),
        PhaseKind::Restoration => format!("{}r", r.iter),
    };
    let tag = if r.tag == ' ' {
        String::new()
    } else {
        r.tag.to_string()
    };
    let _ = writeln!(
        out,
        "{iter:>4} {:14.7e} {:8.2e} {:8.2e} {:5.1} {:8.2e} {rg} {:8.2e} {:8.2e}{tag:1} {:3}",
        r.objective,
        r.inf_pr,
        r.inf_du,
        r.mu.log10(),
        r.step_norm,
        r.alpha_du,
        r.alpha_pr,
        r.line_search_trials
    );
}

/// The final summary and EXIT line.
pub(crate) fn summary(out: &mut dyn Write, r: &SolveReport) {
    let e = &r.errors;
    let _ = writeln!(out, "\nNumber of Iterations....: {}\n", r.iterations);
    let _ = writeln!(
        out,
        "                                   (scaled)                 (unscaled)"
    );
    let row = |out: &mut dyn Write, name: &str, scaled: f64, unscaled: f64| {
        let _ = writeln!(out, "{name:.<24}:   {scaled:<24.16e}  {unscaled:<24.16e}");
    };
    row(out, "Objective", r.scaled_objective, r.objective);
    row(
        out,
        "Dual infeasibility",
        e.scaled_dual_infeasibility / e.dual_scaling,
        e.dual_infeasibility,
    );
    row(
        out,
        "Constraint violation",
        e.scaled_primal_infeasibility,
        e.constraint_violation,
    );
    row(
        out,
        "Variable bound violation",
        e.bound_violation,
        e.bound_violation,
    );
    row(
        out,
        "Complementarity",
        e.scaled_complementarity / e.compl_scaling,
        e.complementarity,
    );
    row(
        out,
        "Overall NLP error",
        r.overall_error,
        e.unscaled_overall(),
    );
    let c = &r.evaluations;
    let _ = writeln!(
        out,
        "\nNumber of objective function evaluations             = {}",
        c.objective
    );
    let _ = writeln!(
        out,
        "Number of objective gradient evaluations             = {}",
        c.gradient
    );
    let _ = writeln!(
        out,
        "Number of constraint evaluations                     = {}",
        c.constraints
    );
    let _ = writeln!(
        out,
        "Number of constraint Jacobian evaluations            = {}",
        c.jacobian
    );
    let _ = writeln!(
        out,
        "Number of Lagrangian Hessian evaluations             = {}",
        c.hessian
    );
    let k = &r.linear_algebra;
    let _ = writeln!(
        out,
        "Number of KKT factorizations (inertia corrections)   = {} ({})",
        k.factorizations, k.inertia_corrections
    );
    let t = &r.timings;
    let _ = writeln!(
        out,
        "Total seconds in stride                              = {:.3}",
        t.total
    );
    let _ = writeln!(
        out,
        "  of which function evaluations / linear solver      = {:.3} / {:.3}",
        t.evaluation, t.linear_solver
    );
    let _ = writeln!(out, "\nEXIT: {}", r.message);
}
