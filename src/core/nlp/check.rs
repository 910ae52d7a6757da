//! The derivative checker: an NLP's derivatives (exact AD, or whatever the NLP provides)
//! against finite differences of its own function values.
//!
//! Per entry it reports the absolute error and the relative error `|fd − ad| / max(|ad|, tol)`
//! (IPOPT's measure), worst entries first; it flags entries that finite differences find
//! non-zero outside the declared sparsity pattern; and it sweeps the FD step from 1e-1 to 1e-14
//! so the V shape of FD error (truncation falling with h, rounding rising as 1/h) can be seen
//! against the exact value.

use super::Nlp;
use super::problem::stacked_values;
use super::step_study::{self, FdVerdict, StepStudy};
use crate::ad::fd::{self, Scheme};
use crate::ad::{EvalError, EvalResult};
use hessian::compare_second;
use serde::Serialize;

mod hessian;

/// Where the derivatives are checked.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum CheckPoint {
    /// At the start point itself.
    Start,
    /// At the start point perturbed by `radius·max(1, |x_i|)·u_i`, u_i uniform in [−1, 1]
    /// from a seeded generator, then clipped to the bounds.
    Perturbed {
        /// Relative perturbation radius.
        radius: f64,
        /// Seed of the generator.
        seed: u64,
    },
    /// At a given point.
    Given(Vec<f64>),
}

/// Settings of a derivative check.
#[derive(Debug, Clone, Serialize)]
pub struct CheckOptions {
    /// The point (default: start perturbed with radius 0.1, seed 42).
    pub point: CheckPoint,
    /// FD scheme (default central).
    pub scheme: Scheme,
    /// Relative FD step (default: the scheme's best step, 6e-6 central, 1e-8 forward).
    pub step: f64,
    /// Relative-error threshold above which an entry is flagged, and the floor of the
    /// denominator of the relative error (default 1e-4, IPOPT's `derivative_test_tol`).
    pub tol: f64,
    /// Also check the Hessians of the objective and of each constraint (default false).
    pub second_order: bool,
    /// Run the FD step sweep (default true).
    pub sweep: bool,
}

impl Default for CheckOptions {
    fn default() -> Self {
        Self {
            point: CheckPoint::Perturbed {
                radius: 0.1,
                seed: 42,
            },
            scheme: Scheme::Central,
            step: Scheme::Central.default_step(),
            tol: 1e-4,
            second_order: false,
            sweep: true,
        }
    }
}

/// Which derivative an entry belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum EntryKind {
    /// ∂f/∂x_col.
    Gradient,
    /// ∂g_row/∂x_col.
    Jacobian,
    /// ∂²f/∂x_row∂x_col.
    ObjectiveHessian,
    /// ∂²g_k/∂x_row∂x_col.
    ConstraintHessian {
        /// The constraint.
        constraint: usize,
    },
}

/// One compared derivative entry.
#[derive(Debug, Clone, Serialize)]
pub struct EntryCheck {
    /// Which derivative.
    pub kind: EntryKind,
    /// Readable name, e.g. `jac_g[c1, x[3]]`.
    pub name: String,
    /// Row: the constraint (Jacobian), m (gradient), or the variable (Hessians).
    pub row: usize,
    /// Column (variable) index.
    pub col: usize,
    /// Value from the NLP's derivatives (0 outside the pattern).
    pub ad: f64,
    /// Finite-difference value.
    pub fd: f64,
    /// `|fd − ad|`.
    pub abs_error: f64,
    /// `|fd − ad| / max(|ad|, tol)`.
    pub rel_error: f64,
    /// Whether the entry is in the declared sparsity pattern.
    pub in_pattern: bool,
    /// Flagged: relative error above tol, or FD non-zero outside the pattern.
    pub flagged: bool,
    /// For a flagged entry in the pattern: what its FD values do as the step shrinks (see
    /// [`super::step_study`]; a Hessian entry's are differences of a first derivative).
    pub study: Option<StepStudy>,
    /// Why a flagged entry is not a defect, from a study of the model the checker cannot run
    /// itself (see [`CheckReport::explain`]).
    pub explanation: Option<String>,
}

impl EntryCheck {
    /// Whether the entry is flagged and neither its step study nor an explanation clears it.
    pub fn is_defect(&self) -> bool {
        let cleared = self.explanation.is_some()
            || self.study.as_ref().is_some_and(|s| !s.verdict.is_defect());
        self.flagged && !cleared
    }
}

/// FD error at one step, maximised over all first-derivative entries.
#[derive(Debug, Clone, Serialize)]
pub struct SweepRow {
    /// Relative step h.
    pub h: f64,
    /// Max absolute error of forward differences.
    pub forward: f64,
    /// Max absolute error of central differences.
    pub central: f64,
    /// Variables whose differences failed at this step (left out of the maxima).
    pub failed_columns: usize,
}

/// Result of a derivative check.
#[derive(Debug, Clone, Serialize)]
pub struct CheckReport {
    /// Problem name.
    pub problem: String,
    /// Settings used.
    pub options: CheckOptions,
    /// The point checked.
    pub x: Vec<f64>,
    /// Every compared entry (pattern entries and FD non-zeros), worst relative error first.
    pub entries: Vec<EntryCheck>,
    /// Number of flagged entries.
    pub flagged: usize,
    /// Number of entries FD found non-zero outside the declared pattern.
    pub missing_from_pattern: usize,
    /// Largest absolute error.
    pub max_abs_error: f64,
    /// Largest relative error.
    pub max_rel_error: f64,
    /// The FD step sweep (empty unless requested).
    pub sweep: Vec<SweepRow>,
    /// Difference columns whose evaluation failed at the stepped point (a model that cannot
    /// evaluate outside its domain): their entries are not compared, the rest are.
    pub failures: Vec<CheckFailure>,
}

/// A variable whose finite differences could not be evaluated.
#[derive(Debug, Clone, Serialize)]
pub struct CheckFailure {
    /// The variable's index.
    pub variable: usize,
    /// Its name.
    pub name: String,
    /// The value it was stepped to.
    pub at: f64,
    /// The evaluation's error.
    pub message: String,
    /// The derivative entries left unchecked (the variable's gradient and Jacobian entries,
    /// or its Hessian column in the second-order check).
    pub affected: Vec<String>,
}

impl CheckReport {
    /// True when every flagged entry is explained by its step study and every difference
    /// could be evaluated.
    pub fn passed(&self) -> bool {
        self.flagged == self.explained() && self.failures.is_empty()
    }

    /// Flagged entries that are cleared: by their step study (FD settles on the exact value at
    /// another step, or never settles, so FD cannot check them) or by an explanation.
    pub fn explained(&self) -> usize {
        self.entries
            .iter()
            .filter(|e| e.flagged && !e.is_defect())
            .count()
    }
}

/// How far a derivative check has got, for a progress display on a long run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CheckProgress {
    /// The part running: "first derivatives", "second derivatives" or "step sweep".
    pub stage: &'static str,
    /// Difference columns evaluated so far, over all parts.
    pub done: usize,
    /// Difference columns of the whole check.
    pub total: usize,
}

/// Counts difference columns and reports them to the caller's observer.
pub(super) struct Progress<'a> {
    observer: &'a mut dyn FnMut(CheckProgress),
    done: usize,
    total: usize,
}

impl Progress<'_> {
    /// One more difference column of `stage` evaluated.
    pub(super) fn column(&mut self, stage: &'static str) {
        self.done += 1;
        let (done, total) = (self.done, self.total);
        (self.observer)(CheckProgress { stage, done, total });
    }
}

/// The steps of the FD step sweep: h = 1e-1 … 1e-14, forward and central at each.
const SWEEP_STEPS: i32 = 14;

/// Checks the NLP's gradient, Jacobian (and optionally Hessians) against finite differences.
///
/// Difference steps stay within the variable bounds (one-sided at a bound). A variable whose
/// stepped point cannot be evaluated is listed in [`CheckReport::failures`] with that point and
/// the entries it leaves unchecked; the other entries are still compared. Only a failure at the
/// check point itself is an error, and it says which point.
///
/// The differences are taken and compared one column at a time, so memory is O(n + m + nnz)
/// (plus the report's entries) whatever the size of the problem.
pub fn check_derivatives(nlp: &dyn Nlp, options: &CheckOptions) -> EvalResult<CheckReport> {
    check_derivatives_observed(nlp, options, &mut |_| {})
}

/// [`check_derivatives`], calling `observer` after every difference column.
pub fn check_derivatives_observed(
    nlp: &dyn Nlp,
    options: &CheckOptions,
    observer: &mut dyn FnMut(CheckProgress),
) -> EvalResult<CheckReport> {
    let n = nlp.info().n();
    let passes = 1
        + usize::from(options.second_order)
        + 2 * SWEEP_STEPS as usize * usize::from(options.sweep);
    let mut progress = Progress {
        observer,
        done: 0,
        total: passes * n,
    };
    let x = check_point(nlp, &options.point)?;
    let at_point = |e: EvalError| {
        EvalError::new(format!(
            "at the check point ({}): {e}",
            describe(&options.point)
        ))
    };
    let exact = FirstDerivatives::at(nlp, &x).map_err(at_point)?;
    let m1 = nlp.info().m() + 1;
    let mut f0 = vec![0.0; m1];
    stacked_values(nlp, &x, &mut f0).map_err(at_point)?;
    let noise = noise_floor(&f0, options.step);
    let (mut entries, failed) = compare_first(nlp, &x, &exact, &noise, options, &mut progress)?;
    let mut failures = first_order_failures(nlp, &failed);
    if options.second_order {
        let (second, failed) = compare_second(nlp, &x, options.tol, &mut progress)?;
        entries.extend(second);
        failures.extend(failed);
    }
    entries.sort_by(|a, b| {
        b.rel_error
            .total_cmp(&a.rel_error)
            .then(a.name.cmp(&b.name))
    });
    study_flagged(nlp, &x, &mut entries, options.tol)?;
    let sweep = if options.sweep {
        step_sweep(nlp, &x, &exact, &mut progress)?
    } else {
        Vec::new()
    };
    Ok(CheckReport {
        problem: nlp.info().name.clone(),
        options: options.clone(),
        flagged: entries.iter().filter(|e| e.flagged).count(),
        missing_from_pattern: entries
            .iter()
            .filter(|e| !e.in_pattern && e.flagged)
            .count(),
        max_abs_error: entries.iter().map(|e| e.abs_error).fold(0.0, f64::max),
        max_rel_error: entries.iter().map(|e| e.rel_error).fold(0.0, f64::max),
        x,
        entries,
        sweep,
        failures,
    })
}

/// Flagged entries the step study examines, at most (the worst ones).
const MAX_STUDIED: usize = 20;

/// Runs the step study on the worst flagged entries of the patterns: a first derivative is
/// studied by differencing its function, a Hessian entry (r, c) of function k by differencing
/// the first derivative ∂(k)/∂x_r along x_c.
fn study_flagged(nlp: &dyn Nlp, x: &[f64], entries: &mut [EntryCheck], tol: f64) -> EvalResult<()> {
    let m = nlp.info().m();
    let jac = nlp.jacobian_pattern();
    let studied = entries
        .iter_mut()
        .filter(|e| e.flagged && e.in_pattern)
        .take(MAX_STUDIED);
    let mut stacked = vec![0.0; m + 1];
    let mut first = (vec![0.0; jac.nnz()], vec![0.0; nlp.info().n()]);
    for e in studied {
        let (r, c) = (e.row, e.col);
        let study = match e.kind {
            EntryKind::Gradient | EntryKind::Jacobian => {
                let value = |x: &[f64]| {
                    stacked_values(nlp, x, &mut stacked)?;
                    Ok(stacked[r])
                };
                step_study::study(nlp, x, c, value, (e.ad, tol))?
            }
            EntryKind::ObjectiveHessian => {
                let value = |x: &[f64]| {
                    nlp.gradient(x, &mut first.1)?;
                    Ok(first.1[r])
                };
                step_study::study(nlp, x, c, value, (e.ad, tol))?
            }
            EntryKind::ConstraintHessian { constraint } => {
                // a stray entry (the constraint does not depend on x_r) has nothing to difference
                let Some(p) = jac.find(constraint, r) else {
                    continue;
                };
                let value = |x: &[f64]| {
                    nlp.jacobian(x, &mut first.0)?;
                    Ok(first.0[p])
                };
                step_study::study(nlp, x, c, value, (e.ad, tol))?
            }
        };
        e.study = Some(study);
    }
    Ok(())
}

/// The difference columns of the stacked (constraints, objective) values within the variable
/// bounds, one at a time (see [`fd::columns_within`]); returns the failed columns.
fn difference_columns(
    nlp: &dyn Nlp,
    x: &[f64],
    step: (f64, Scheme),
    visit: impl FnMut(usize, &[f64]),
) -> EvalResult<Vec<fd::ColumnFailure>> {
    let b = &nlp.info().variable_bounds;
    let values = |x: &[f64], out: &mut [f64]| stacked_values(nlp, x, out);
    let m1 = nlp.info().m() + 1;
    fd::columns_within(values, m1, x, step, (&b.lower, &b.upper), visit)
}

/// The failed columns of the first-order differences with the entries they leave unchecked.
fn first_order_failures(nlp: &dyn Nlp, failed: &[fd::ColumnFailure]) -> Vec<CheckFailure> {
    let info = nlp.info();
    let pattern = nlp.jacobian_pattern();
    failed
        .iter()
        .map(|f| {
            let var = &info.variable_names[f.variable];
            let mut affected = vec![format!("grad_f[{var}]")];
            affected.extend(
                pattern
                    .entries()
                    .filter(|&(_, c)| c == f.variable)
                    .map(|(r, _)| format!("jac_g[{}, {var}]", info.constraint_names[r])),
            );
            CheckFailure {
                variable: f.variable,
                name: var.clone(),
                at: f.at,
                message: f.message.clone(),
                affected,
            }
        })
        .collect()
}

fn describe(point: &CheckPoint) -> String {
    match point {
        CheckPoint::Start => "the start point".to_string(),
        CheckPoint::Perturbed { radius, seed } => {
            format!("the start point perturbed (radius {radius}, seed {seed})")
        }
        CheckPoint::Given(_) => "the given point".to_string(),
    }
}

impl CheckReport {
    /// Clears flagged entry `index` with `reason`: the finding of a study of the model that
    /// the checker cannot run itself (e.g. the entry's error falling with an integration
    /// tolerance). An entry already cleared, or not flagged, is left as it is.
    pub fn explain(&mut self, index: usize, reason: String) {
        let entry = &mut self.entries[index];
        if entry.is_defect() {
            entry.explanation = Some(reason);
        }
    }

    /// The report as text: the settings, the counts, the `top` worst entries, the failed
    /// differences, the step sweep and the verdict (what `stride gradcheck` prints).
    pub fn write_text(&self, out: &mut dyn std::io::Write, top: usize) -> std::io::Result<()> {
        let o = &self.options;
        writeln!(
            out,
            "Derivative check of '{}' at {}",
            self.problem,
            describe(&o.point)
        )?;
        writeln!(
            out,
            "  {:?} differences, h = {:.1e}, tol = {:.1e}",
            o.scheme, o.step, o.tol
        )?;
        writeln!(
            out,
            "  {} entries compared, {} flagged ({} outside the declared pattern); max abs error {:.2e}, max rel error {:.2e}",
            self.entries.len(),
            self.flagged,
            self.missing_from_pattern,
            self.max_abs_error,
            self.max_rel_error
        )?;
        writeln!(
            out,
            "  {:<36} {:>16} {:>16} {:>10} {:>10}",
            "worst entries", "exact (AD)", "finite diff.", "abs err", "rel err"
        )?;
        for e in self.entries.iter().take(top) {
            let mark = match (e.flagged, e.in_pattern) {
                (true, false) => "* (not in pattern)",
                (true, true) => "*",
                _ => "",
            };
            writeln!(
                out,
                "  {:<36} {:>16.9e} {:>16.9e} {:>10.2e} {:>10.2e} {mark}",
                e.name, e.ad, e.fd, e.abs_error, e.rel_error
            )?;
        }
        self.write_studies(out)?;
        for f in &self.failures {
            writeln!(
                out,
                "  * {} = {:e}: evaluation failed ({}); unchecked: {}",
                f.name,
                f.at,
                f.message,
                f.affected.join(", ")
            )?;
        }
        if !self.sweep.is_empty() {
            writeln!(
                out,
                "  FD step sweep, max |FD - AD| over all first derivatives:"
            )?;
            writeln!(
                out,
                "  {:>8} {:>12} {:>12} {:>7}",
                "h", "forward", "central", "failed"
            )?;
            for row in &self.sweep {
                writeln!(
                    out,
                    "  {:>8.0e} {:>12.3e} {:>12.3e} {:>7}",
                    row.h, row.forward, row.central, row.failed_columns
                )?;
            }
        }
        let verdict = match (self.passed(), self.explained()) {
            (true, 0) => "PASSED".to_string(),
            (true, n) => format!("PASSED ({n} of the flagged entries explained above)"),
            (false, _) => "FAILED".to_string(),
        };
        writeln!(out, "  {verdict}\n")
    }

    /// What the step study found for each studied entry.
    fn write_studies(&self, out: &mut dyn std::io::Write) -> std::io::Result<()> {
        let studied: Vec<_> = self
            .entries
            .iter()
            .filter_map(|e| Some((e, e.study.as_ref()?)))
            .collect();
        if studied.is_empty() {
            return Ok(());
        }
        writeln!(
            out,
            "  FD step study of the flagged entries (central, h = 1e-2 … 1e-10):"
        )?;
        for (e, s) in studied {
            let finding = match s.verdict {
                FdVerdict::Agrees { h } => format!(
                    "FD settles on the exact value at h = {h:.0e}: the check's step does not suit this entry; confirmed"
                ),
                FdVerdict::Disagrees { fd } => match &e.explanation {
                    Some(reason) => {
                        format!("FD settles on {fd:.9e}, not the exact value, but {reason}")
                    }
                    None => format!(
                        "FD settles on {fd:.9e}, not the exact value: the exact derivative is wrong"
                    ),
                },
                FdVerdict::Unsettled { spread } => format!(
                    "FD does not settle as h shrinks (spread {spread:.2e}): the function is not smooth at these steps (adaptive step control, a kink, noise); FD cannot check this entry"
                ),
            };
            writeln!(out, "  {}: {finding}", e.name)?;
            let values: Vec<String> = s
                .values
                .iter()
                .map(|(h, v)| format!("{h:.0e}: {v:.9e}"))
                .collect();
            writeln!(out, "      {}", values.join(", "))?;
        }
        Ok(())
    }
}

/// The check point: start, perturbed start (clipped to bounds) or a given point.
fn check_point(nlp: &dyn Nlp, point: &CheckPoint) -> EvalResult<Vec<f64>> {
    let info = nlp.info();
    let mut x = info.start.clone();
    match point {
        CheckPoint::Start => {}
        CheckPoint::Given(given) => {
            if given.len() != x.len() {
                let msg = format!(
                    "check point has {} entries, the problem has {}",
                    given.len(),
                    x.len()
                );
                return Err(EvalError::new(msg));
            }
            x.clone_from(given);
        }
        CheckPoint::Perturbed { radius, seed } => {
            let mut rng = SplitMix64(*seed);
            let bounds = &info.variable_bounds;
            for (i, xi) in x.iter_mut().enumerate() {
                *xi += radius * xi.abs().max(1.0) * (2.0 * rng.next_unit() - 1.0);
                *xi = xi.clamp(bounds.lower[i], bounds.upper[i]);
            }
        }
    }
    Ok(x)
}

/// A tiny deterministic generator (SplitMix64), so a seed gives the same point everywhere.
struct SplitMix64(u64);

impl SplitMix64 {
    fn next_unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// The NLP's first derivatives as the stacked (m + 1) × n matrix [J; ∇fᵀ], by column: the
/// rows of column c (the Jacobian's, ascending, then ∇f's row m) with their values.
pub(super) struct FirstDerivatives {
    start: Vec<usize>,
    rows: Vec<usize>,
    values: Vec<f64>,
}

impl FirstDerivatives {
    fn at(nlp: &dyn Nlp, x: &[f64]) -> EvalResult<Self> {
        let (n, m) = (nlp.info().n(), nlp.info().m());
        let pattern = nlp.jacobian_pattern();
        let mut jacobian = vec![0.0; pattern.nnz()];
        nlp.jacobian(x, &mut jacobian)?;
        let mut gradient = vec![0.0; n];
        nlp.gradient(x, &mut gradient)?;
        let mut start = Vec::with_capacity(n + 1);
        let mut rows = Vec::with_capacity(pattern.nnz() + n);
        let mut values = Vec::with_capacity(pattern.nnz() + n);
        let mut entries = pattern.entries().zip(jacobian).peekable();
        for (c, g) in gradient.into_iter().enumerate() {
            start.push(rows.len());
            while let Some(((r, _), v)) = entries.next_if(|&((_, col), _)| col == c) {
                rows.push(r);
                values.push(v);
            }
            rows.push(m);
            values.push(g);
        }
        start.push(rows.len());
        Ok(Self {
            start,
            rows,
            values,
        })
    }

    /// The (row, value) pairs of column `c`.
    fn column(&self, c: usize) -> impl Iterator<Item = (usize, f64)> + '_ {
        let range = self.start[c]..self.start[c + 1];
        self.rows[range.clone()]
            .iter()
            .copied()
            .zip(self.values[range].iter().copied())
    }
}

/// Per output row, the size of FD rounding noise: ~ 100 ε |y_r| / h.
fn noise_floor(y: &[f64], h: f64) -> Vec<f64> {
    y.iter()
        .map(|v| 100.0 * f64::EPSILON * v.abs().max(1.0) / h)
        .collect()
}

/// Every pattern entry and every FD non-zero outside the pattern (above the rounding noise),
/// column by column; returns the entries and the columns whose differences failed.
fn compare_first(
    nlp: &dyn Nlp,
    x: &[f64],
    exact: &FirstDerivatives,
    noise: &[f64],
    options: &CheckOptions,
    progress: &mut Progress,
) -> EvalResult<(Vec<EntryCheck>, Vec<fd::ColumnFailure>)> {
    let info = nlp.info();
    let m = info.m();
    let mut entries = Vec::new();
    let mut in_pattern = vec![false; m + 1];
    let tol = options.tol;
    let failed = difference_columns(nlp, x, (options.step, options.scheme), |c, d| {
        for (r, ad) in exact.column(c) {
            in_pattern[r] = true;
            entries.push(first_entry(info, (r, c), ad, d[r], true, tol));
        }
        for (r, &fd) in d.iter().enumerate() {
            if !in_pattern[r] && fd.abs() > noise[r] {
                entries.push(first_entry(info, (r, c), 0.0, fd, false, tol));
            }
        }
        for (r, _) in exact.column(c) {
            in_pattern[r] = false;
        }
        progress.column("first derivatives");
    })?;
    Ok((entries, failed))
}

/// A gradient (row m) or Jacobian entry.
fn first_entry(
    info: &super::ProblemInfo,
    (r, c): (usize, usize),
    ad: f64,
    fd: f64,
    in_pattern: bool,
    tol: f64,
) -> EntryCheck {
    let var = &info.variable_names[c];
    let (kind, name) = if r == info.m() {
        (EntryKind::Gradient, format!("grad_f[{var}]"))
    } else {
        let name = format!("jac_g[{}, {var}]", info.constraint_names[r]);
        (EntryKind::Jacobian, name)
    };
    entry(kind, name, (r, c), ad, fd, in_pattern, tol)
}

fn entry(
    kind: EntryKind,
    name: String,
    (row, col): (usize, usize),
    ad: f64,
    fd: f64,
    in_pattern: bool,
    tol: f64,
) -> EntryCheck {
    let abs_error = (fd - ad).abs();
    let rel_error = abs_error / ad.abs().max(tol);
    let flagged = !in_pattern || rel_error.is_nan() || rel_error > tol;
    EntryCheck {
        kind,
        name,
        row,
        col,
        ad,
        fd,
        abs_error,
        rel_error,
        in_pattern,
        flagged,
        study: None,
        explanation: None,
    }
}

/// Max absolute FD error over the first-derivative entries for h = 1e-1 … 1e-14, leaving out
/// the variables whose differences fail at that step.
fn step_sweep(
    nlp: &dyn Nlp,
    x: &[f64],
    exact: &FirstDerivatives,
    progress: &mut Progress,
) -> EvalResult<Vec<SweepRow>> {
    let mut dense = vec![0.0; nlp.info().m() + 1];
    let mut worst_error = |step: (f64, Scheme)| -> EvalResult<(f64, usize)> {
        let mut worst: f64 = 0.0;
        let failed = difference_columns(nlp, x, step, |c, d| {
            for (r, v) in exact.column(c) {
                dense[r] = v;
            }
            for (fd, ad) in d.iter().zip(&dense) {
                let error = (fd - ad).abs();
                if error.is_finite() {
                    worst = worst.max(error);
                }
            }
            for (r, _) in exact.column(c) {
                dense[r] = 0.0;
            }
            progress.column("step sweep");
        })?;
        Ok((worst, failed.len()))
    };
    (1..=SWEEP_STEPS)
        .map(|k| {
            let h = 10f64.powi(-k);
            let (forward, failed_forward) = worst_error((h, Scheme::Forward))?;
            let (central, failed_central) = worst_error((h, Scheme::Central))?;
            Ok(SweepRow {
                h,
                forward,
                central,
                failed_columns: failed_forward.max(failed_central),
            })
        })
        .collect()
}
