//! The final summary of a solve in IPOPT's layout, ending with the EXIT line.

use super::report::SolveReport;
use std::io::Write;

/// The final summary and EXIT line.
pub(crate) fn write(out: &mut dyn Write, r: &SolveReport) {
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
