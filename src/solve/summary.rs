//! The final summary of a solve in IPOPT's layout, ending with the EXIT line.

use super::format::sci;
use super::report::SolveReport;
use crate::nlp::ProblemInfo;
use std::io::Write;

/// The final summary and EXIT line of a solve of the problem `info` describes.
pub(crate) fn write(out: &mut dyn Write, r: &SolveReport, info: &ProblemInfo) {
    let e = &r.errors;
    let _ = writeln!(out, "\nNumber of Iterations....: {}\n", r.iterations);
    let _ = writeln!(
        out,
        "                                   (scaled)                 (unscaled)"
    );
    let row = |out: &mut dyn Write, name: &str, scaled: f64, unscaled: f64| {
        let (scaled, unscaled) = (sci(scaled, 16), sci(unscaled, 16));
        let _ = writeln!(out, "{name:.<24}:   {scaled:>23}    {unscaled:>23}");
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
    // One evaluation of c(x) evaluates the equality and the inequality constraints together;
    // IPOPT counts them separately.
    let c = &r.evaluations;
    let b = &info.constraint_bounds;
    let equalities = (0..info.m()).filter(|&j| b.lower[j] == b.upper[j]).count();
    let (eq, ineq) = (equalities > 0, equalities < info.m());
    let per_kind = |has: bool, count: usize| if has { count } else { 0 };
    let counts = [
        ("objective function", c.objective),
        ("objective gradient", c.gradient),
        ("equality constraint", per_kind(eq, c.constraints)),
        ("inequality constraint", per_kind(ineq, c.constraints)),
        ("equality constraint Jacobian", per_kind(eq, c.jacobian)),
        ("inequality constraint Jacobian", per_kind(ineq, c.jacobian)),
        ("Lagrangian Hessian", c.hessian),
    ];
    let _ = writeln!(out);
    for (what, count) in counts {
        let label = format!("Number of {what} evaluations");
        let _ = writeln!(out, "{label:<52} = {count}");
    }
    let k = &r.linear_algebra;
    let _ = writeln!(
        out,
        "Number of KKT factorizations (inertia corrections)   = {} ({})",
        k.factorizations, k.inertia_corrections
    );
    let t = &r.timings;
    // IPOPT 3.14's label, so that scripts reading the solve time from the log find it.
    let _ = writeln!(
        out,
        "Total seconds in IPOPT                               = {:.3}",
        t.total
    );
    let _ = writeln!(
        out,
        "  of which function evaluations / linear solver      = {:.3} / {:.3}",
        t.evaluation, t.linear_solver
    );
    let _ = writeln!(out, "\nEXIT: {}", r.message);
}
