//! The study's outputs: `fd-vs-ad.md` (tables, figures and a conclusion whose numbers come
//! from the run), `results/fd_vs_ad.json` and the figures in `figures/` (SVG and PNG).

use super::accuracy::{AccuracyRun, EXPLAINED_BAND, Integration, Point};
use super::cost::CostRow;
use super::solves::{REFERENCE_VARIANT, SolveRow};
use super::{FdVsAd, GaitCase};
use crate::bench::RunRecord;
use crate::gait::{LegKind, Transcription};
use crate::paper::PaperError;
use crate::plot::{Panel, Series, panels};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Writes the report, the JSON and the figures under `out`; returns the files written.
pub fn write_all(
    out: &Path,
    study: &FdVsAd,
    records: &[RunRecord],
) -> Result<Vec<PathBuf>, PaperError> {
    let (figures, results) = (out.join("figures"), out.join("results"));
    let mut files = Vec::new();
    for run in study.accuracy.iter().filter(|r| figure_case(&r.case)) {
        let path = figures.join(format!("fd_vs_ad_accuracy_{}.svg", run.case.name()));
        if !files.contains(&path) {
            accuracy_figure(&path, &run.case, &study.accuracy)?;
            files.push(path);
        }
    }
    if !study.cost.is_empty() {
        let path = figures.join("fd_vs_ad_cost.svg");
        cost_figure(&path, &study.cost)?;
        files.push(path);
    }
    let first_block: Vec<RunRecord> = first_block_records(study, records);
    if !first_block.is_empty() {
        let path = figures.join("fd_vs_ad_profiles.svg");
        crate::bench::report::profiles(
            &path,
            "FD vs AD: single shooting, all starts",
            &first_block,
        )?;
        files.push(path);
    }
    let json = serde_json::to_string_pretty(study).map_err(|e| PaperError::Io {
        path: "fd_vs_ad.json".into(),
        source: e.into(),
    })?;
    files.push(write_whole(&results.join("fd_vs_ad.json"), &(json + "\n"))?);
    let figure_names: Vec<String> = files
        .iter()
        .filter(|p| p.extension().is_some_and(|e| e == "svg"))
        .filter_map(|p| p.file_name().map(|n| n.to_string_lossy().into_owned()))
        .collect();
    files.push(write_whole(
        &out.join("fd-vs-ad.md"),
        &markdown(study, &figure_names),
    )?);
    Ok(files)
}

/// Written beside, then renamed: the file is whole or not there.
fn write_whole(path: &Path, text: &str) -> Result<PathBuf, PaperError> {
    let name = path
        .file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
    let partial = path.with_file_name(format!(".{name}.partial"));
    std::fs::write(&partial, text)
        .and_then(|()| std::fs::rename(&partial, path))
        .map_err(|source| PaperError::Io {
            path: path.display().to_string(),
            source,
        })?;
    Ok(path.to_path_buf())
}

/// Accuracy figures are drawn for the serial leg.
fn figure_case(case: &GaitCase) -> bool {
    case.leg == LegKind::Serial
}

/// The records of the first block (the profiles compare variants on one problem set).
fn first_block_records(study: &FdVsAd, records: &[RunRecord]) -> Vec<RunRecord> {
    let Some(block) = study.options.blocks.first() else {
        return Vec::new();
    };
    let count = block.cases.len() * block.starts * block.variants.len();
    records.iter().take(count).cloned().collect()
}

fn log_points(sweep: impl Iterator<Item = (f64, f64)>) -> Vec<(f64, f64)> {
    sweep
        .filter(|(_, e)| e.is_finite() && *e > 0.0)
        .map(|(h, e)| (h.log10(), e))
        .collect()
}

fn accuracy_figure(path: &Path, case: &GaitCase, runs: &[AccuracyRun]) -> Result<(), PaperError> {
    let mine: Vec<&AccuracyRun> = runs.iter().filter(|r| r.case == *case).collect();
    let panel = |r: &AccuracyRun| {
        let s = &r.sweep;
        let line = |label: &str, f: &dyn Fn(&super::accuracy::StepErrors) -> f64| Series {
            label: label.into(),
            points: log_points(s.iter().map(|e| (e.h, f(e)))),
        };
        Panel {
            title: format!("{} at the {}", r.label, point_name(r.point)),
            x: "log10 of the relative FD step h".into(),
            y: "relative error".into(),
            series: vec![
                line("forward, gradient", &|e| e.forward.gradient),
                line("central, gradient", &|e| e.central.gradient),
                line("forward, Jacobian", &|e| e.forward.jacobian),
                line("central, Jacobian", &|e| e.central.jacobian),
                line("forward gradient, theory", &|e| e.forward_gradient_theory),
            ],
            log_y: true,
            markers: true,
        }
    };
    let figure: Vec<Panel> = mine.iter().map(|r| panel(r)).collect();
    let cols = mine
        .iter()
        .filter(|r| r.point == Point::Start)
        .count()
        .max(1);
    panels(
        path,
        &format!("FD against AD: {}", case.name()),
        cols,
        &figure,
    )?;
    Ok(())
}

fn point_name(point: Point) -> &'static str {
    match point {
        Point::Start => "start",
        Point::Optimum => "optimum",
    }
}

fn transcription_name(t: Transcription) -> &'static str {
    match t {
        Transcription::Single => "single",
        Transcription::Multiple => "multiple",
    }
}

fn cost_figure(path: &Path, rows: &[CostRow]) -> Result<(), PaperError> {
    let mut figure = Vec::new();
    for t in [Transcription::Single, Transcription::Multiple] {
        let mine: Vec<&CostRow> = rows.iter().filter(|r| r.case.transcription == t).collect();
        if mine.is_empty() {
            continue;
        }
        let line = |label: &str, f: fn(&CostRow) -> f64| Series {
            label: label.into(),
            points: mine.iter().map(|r| (r.case.nodes as f64, f(r))).collect(),
        };
        figure.push(Panel {
            title: format!("{} shooting", transcription_name(t)),
            x: "force intervals N".into(),
            y: "seconds per call".into(),
            series: vec![
                line("f and c", |r| r.values),
                line("AD gradient + Jacobian", |r| r.gradient + r.jacobian),
                line("AD Hessian of L", |r| r.hessian),
                line("FD forward pass", |r| r.fd_forward),
                line("FD central pass", |r| r.fd_central),
            ],
            log_y: true,
            markers: true,
        });
    }
    panels(path, "The cost of one derivative evaluation", 2, &figure)?;
    Ok(())
}

/// The median of the finite values.
fn median(mut v: Vec<f64>) -> f64 {
    v.retain(|x| x.is_finite());
    crate::bench::stats::median(&mut v)
}

fn sci(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.1e}")
    } else {
        "–".into()
    }
}

/// The report.
pub fn markdown(study: &FdVsAd, figures: &[String]) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# Finite differences against AD on the paper's NLP\n");
    let _ = writeln!(
        s,
        "Made by `{}` in {:.0} s. Every number below comes from that run; the data are in \
         `results/fd_vs_ad.json`.\n",
        study.options.command, study.seconds
    );
    let _ = writeln!(
        s,
        "The paper integrated one step with DOP853 at 1e-12 and gave SNOPT derivatives it does \
         not describe. If they were finite differences through the adaptive integrator, what \
         did that cost? stride differentiates the integrator exactly (forward-mode AD of the \
         discrete scheme on its own step sequence, first and second order), so it can answer \
         by solving the same NLP both ways. Published figures for context (not tuned to): in \
         direct-collocation biomechanics AD was 1.8–17.8× faster than FD (Falisse et al., \
         PLoS ONE 2019); with IPOPT, central FD was cheaper per iteration but needed more \
         iterations than exact second derivatives (Agamawi & Rao, AIAA J. 2020).\n"
    );
    accuracy_section(&mut s, study, figures);
    cost_section(&mut s, &study.cost);
    solves_section(&mut s, study);
    conclusion(&mut s, study);
    s
}

fn accuracy_section(s: &mut String, study: &FdVsAd, figures: &[String]) {
    let _ = writeln!(s, "## 1. Derivative accuracy\n");
    let _ = writeln!(
        s,
        "Forward and central differences, as the solvers' FD mode takes them (relative step h, \
         variable i stepped by h·max(1, |x_i|)), against AD at the same point and with the \
         same integrator. Error: ‖FD − AD‖_max / ‖AD‖_max over the gradient and over the \
         Jacobian's entries; steps 1e-2 … 1e-12. The *start* is guess 0; the *optimum* is the \
         AD solve's from it (IPM, exact Hessian, DOP853 at 1e-12). RK4 with fixed steps is the \
         control: a smooth function of the variables. ε_i is the noise of f along variable i \
         (difference table of Moré & Wild 2011, 13 samples 1e-5, 1e-7 or 1e-9 apart); the \
         *theory* column is the best forward gradient error the model \
         max_i (h·s_i|∂²f/∂x_i²|/2 + 2ε_i/(h·s_i)) / ‖∇f‖ predicts on the same steps, with the \
         curvature from the AD Hessian. *AD error* is AD against \
         AD through DOP853 at 1e-13: the integration error AD inherits.\n"
    );
    for f in figures
        .iter()
        .filter(|f| f.starts_with("fd_vs_ad_accuracy"))
    {
        let _ = writeln!(s, "![{f}](figures/{f})\n");
    }
    let _ = writeln!(
        s,
        "| problem | point | integration | median ε_i/|f| | max ε_i/|f| | AD error ∇f | AD error J | forward ∇f (h) | \
         theory | central ∇f (h) | forward J (h) | central J (h) |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|---|---|");
    for r in &study.accuracy {
        let best = |b: super::accuracy::Best| format!("{} ({})", sci(b.error), sci(b.h));
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            r.case.name(),
            point_name(r.point),
            r.label,
            sci(r.theory.median_relative_noise),
            sci(r.theory.max_relative_noise),
            sci(r.ad_error.gradient),
            sci(r.ad_error.jacobian),
            best(r.best_forward_gradient),
            sci(r.predicted_best_forward_gradient.error),
            best(r.best_central_gradient),
            best(r.best_forward_jacobian),
            best(r.best_central_jacobian),
        );
    }
    let _ = writeln!(s);
    let unexplained: Vec<&AccuracyRun> = study.accuracy.iter().filter(|r| !r.explained).collect();
    let _ = writeln!(
        s,
        "The theory explains {} of {} sweeps (smallest forward gradient error within a factor \
         {}–{} of the predicted one).",
        study.accuracy.len() - unexplained.len(),
        study.accuracy.len(),
        EXPLAINED_BAND.0,
        EXPLAINED_BAND.1
    );
    if !unexplained.is_empty() {
        let _ = writeln!(
            s,
            " Where it does not, truncation and noise do not account for the FD error. When \
             that error is of the size of AD's own integration error (within 10×), FD and AD \
             differentiate different functions: FD the computed f, whose step sequence moves \
             with x, AD the discrete scheme on the unperturbed step sequence; both then differ \
             from the exact derivative by about the integration error. Otherwise the cause is \
             not identified by this study. Those sweeps:\n"
        );
        for r in unexplained {
            let fd = r.best_forward_gradient.error;
            let same = fd <= 10.0 * r.ad_error.gradient && r.ad_error.gradient <= 10.0 * fd;
            let _ = writeln!(
                s,
                "- {} at the {}, {}: smallest forward error {} against {} predicted; AD's error \
                 against the 1e-13 reference {} ({}).",
                r.case.name(),
                point_name(r.point),
                r.label,
                sci(fd),
                sci(r.predicted_best_forward_gradient.error),
                sci(r.ad_error.gradient),
                if same {
                    "the same size: different functions differentiated"
                } else {
                    "not the same size: cause not identified"
                }
            );
        }
    }
    let _ = writeln!(s);
}

fn cost_section(s: &mut String, rows: &[CostRow]) {
    let _ = writeln!(s, "## 2. The cost of a derivative\n");
    let _ = writeln!(
        s,
        "Median wall time of one call at start guess 0, DOP853 at 1e-12, one thread. An FD pass \
         gives the gradient and the Jacobian together (n + 1 values of f and c forward, 2n \
         central); AD needs a gradient and a Jacobian call, and the exact-Hessian solvers a \
         Hessian call too.\n"
    );
    if rows.is_empty() {
        return;
    }
    let _ = writeln!(s, "![cost](figures/fd_vs_ad_cost.svg)\n");
    let _ = writeln!(
        s,
        "| problem | n | m | f and c (ms) | AD ∇f (ms) | AD J (ms) | AD ∇²L (ms) | FD forward (ms) \
         | FD central (ms) | FD central / AD ∇f + J |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|");
    for r in rows {
        let ms = |v: f64| format!("{:.3}", 1e3 * v);
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {:.1} |",
            r.case.name(),
            r.n,
            r.m,
            ms(r.values),
            ms(r.gradient),
            ms(r.jacobian),
            ms(r.hessian),
            ms(r.fd_forward),
            ms(r.fd_central),
            r.fd_central / (r.gradient + r.jacobian)
        );
    }
    let _ = writeln!(s);
}

/// The solves of one variant on one problem group (transcription and N).
struct Group<'a> {
    label: String,
    variant: &'a str,
    rows: Vec<&'a SolveRow>,
}

fn groups(rows: &[SolveRow]) -> Vec<Group<'_>> {
    let mut out: Vec<Group> = Vec::new();
    for r in rows {
        let label = format!(
            "{} N = {}",
            transcription_name(r.case.transcription),
            r.case.nodes
        );
        match out
            .iter_mut()
            .find(|g| g.label == label && g.variant == r.variant)
        {
            Some(g) => g.rows.push(r),
            None => out.push(Group {
                label,
                variant: &r.variant,
                rows: vec![r],
            }),
        }
    }
    out
}

fn solves_section(s: &mut String, study: &FdVsAd) {
    let _ = writeln!(s, "## 3. What the derivatives do to a solve\n");
    let _ = writeln!(
        s,
        "Each problem (TCOT and MCOT, three legs, r = 2, V = 0.7, D = 0.5) solved from each \
         start with `stride bench`'s runner, {} s per solve. *Solved*: the solver claimed \
         success and the claim passed the check of the unscaled KKT conditions at 1e-6 with \
         the exact derivatives; a *false claim* is a success the check refutes. *Gap*: \
         (f − f_AD) / f_AD against the `{REFERENCE_VARIANT}` optimum from the same start. The \
         variants' options are `stride bench`'s (`ipm-fd-central` = L-BFGS with central \
         differences, `sqp-fd-central` = BFGS with central differences).\n",
        study.options.time_limit
    );
    if study
        .solves
        .iter()
        .any(|r| r.case.transcription == Transcription::Single)
    {
        let _ = writeln!(s, "![profiles](figures/fd_vs_ad_profiles.svg)\n");
    }
    let _ = writeln!(
        s,
        "| problems | variant | runs | solved | false claims | median iterations | median KKT \
         error | median |gap| (solved) | max |gap| (solved) | median time (s) | median \
         evaluations |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|---|");
    for g in groups(&study.solves) {
        let solved: Vec<&&SolveRow> = g.rows.iter().filter(|r| r.solved).collect();
        let false_claims = g.rows.iter().filter(|r| r.claimed && !r.solved).count();
        let gaps: Vec<f64> = solved.iter().map(|r| r.optimum_gap.abs()).collect();
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {:.3} | {} |",
            g.label,
            g.variant,
            g.rows.len(),
            solved.len(),
            false_claims,
            median(solved.iter().map(|r| r.iterations as f64).collect()),
            sci(median(g.rows.iter().map(|r| r.kkt_error).collect())),
            sci(median(gaps.clone())),
            sci(gaps.iter().copied().fold(f64::NAN, f64::max)),
            median(g.rows.iter().map(|r| r.seconds).collect()),
            median(g.rows.iter().map(|r| r.evaluations as f64).collect()),
        );
    }
    let _ = writeln!(s);
    let failed: Vec<&SolveRow> = study.solves.iter().filter(|r| !r.solved).collect();
    if !failed.is_empty() {
        let _ = writeln!(
            s,
            "Runs not solved ({}):\n\n| problem | start | variant | status | iterations | KKT \
             error | gap |\n|---|---|---|---|---|---|---|",
            failed.len()
        );
        for r in failed {
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} | {} | {} |",
                r.case.name(),
                r.start,
                r.variant,
                r.status,
                r.iterations,
                sci(r.kkt_error),
                sci(r.optimum_gap)
            );
        }
        let _ = writeln!(s);
    }
}

/// The accuracy run of the first case at `point` with `integration`.
fn accuracy_of(study: &FdVsAd, point: Point, integration: Integration) -> Option<&AccuracyRun> {
    let first = study.accuracy.first()?.case;
    study
        .accuracy
        .iter()
        .find(|r| r.case == first && r.point == point && r.integration == integration)
}

/// Solved runs, false claims, runs, total time and iterations of `variant` in the first group.
fn tally(study: &FdVsAd, variant: &str) -> Option<(usize, usize, usize, f64, usize)> {
    let first = groups(&study.solves).into_iter().next()?.label;
    let g = groups(&study.solves)
        .into_iter()
        .find(|g| g.label == first && g.variant == variant)?;
    Some((
        g.rows.iter().filter(|r| r.solved).count(),
        g.rows.iter().filter(|r| r.claimed && !r.solved).count(),
        g.rows.len(),
        g.rows.iter().map(|r| r.seconds).sum(),
        g.rows.iter().map(|r| r.iterations).sum(),
    ))
}

/// The plain-words summary of the first solve group: AD with the exact Hessian against
/// central differences, for the IPM and the SQP, beside the published figures.
fn in_plain_words(s: &mut String, study: &FdVsAd) {
    for (exact, fd, solver) in [
        ("ipm", "ipm-fd-central", "the IPM"),
        ("sqp", "sqp-fd-central", "the SQP"),
    ] {
        let (Some(a), Some(b)) = (tally(study, exact), tally(study, fd)) else {
            continue;
        };
        let per_iteration = (b.3 / b.4.max(1) as f64) / (a.3 / a.4.max(1) as f64);
        let _ = writeln!(
            s,
            "With exact derivatives {solver} solved {} of {} problems and starts; with central \
             differences it solved {}, and {} more of its successes were refuted by the KKT \
             check (the FD gradient is not accurate enough for a 1e-6 tolerance on \
             stationarity). Central differences took {:.0}× the time in total — {:.1}× the \
             iterations and {:.1}× the time per iteration, against the 1.8–17.8× AD advantage \
             Falisse et al. report for collocation. {}\n",
            a.0,
            a.2,
            b.0,
            b.1,
            b.3 / a.3,
            b.4 as f64 / a.4.max(1) as f64,
            per_iteration,
            if per_iteration > 1.0 {
                "Unlike Agamawi & Rao's IPOPT runs, where central FD was cheaper per iteration \
                 than exact second derivatives, an FD iteration here costs more: through the \
                 integrator one FD pass costs many AD passes (section 2)."
            } else {
                "As in Agamawi & Rao's IPOPT runs, central FD was cheaper per iteration than \
                 exact second derivatives, and needed more iterations."
            }
        );
    }
}

fn conclusion(s: &mut String, study: &FdVsAd) {
    let _ = writeln!(s, "## 4. Conclusion\n");
    in_plain_words(s, study);
    for integration in &study.options.integrations {
        if let Some(r) = accuracy_of(study, Point::Optimum, *integration) {
            let _ = writeln!(
                s,
                "- **Accuracy, {} at the optimum of {}**: the best forward difference of the \
                 gradient errs by {} (at h = {}), the best central one by {} (h = {}); for the \
                 Jacobian {} and {}. The noise in f along a variable is {} of f (median); AD's own error against the \
                 1e-13 reference is {}.",
                r.label,
                r.case.name(),
                sci(r.best_forward_gradient.error),
                sci(r.best_forward_gradient.h),
                sci(r.best_central_gradient.error),
                sci(r.best_central_gradient.h),
                sci(r.best_forward_jacobian.error),
                sci(r.best_central_jacobian.error),
                sci(r.theory.median_relative_noise),
                sci(r.ad_error.gradient.max(r.ad_error.jacobian)),
            );
        }
    }
    if let Some(r) = study
        .cost
        .iter()
        .max_by_key(|r| (r.case.transcription == Transcription::Single, r.case.nodes))
    {
        let ad = r.gradient + r.jacobian;
        let _ = writeln!(
            s,
            "- **Cost, {}** (n = {}): one central FD pass takes {:.1}× the time of an AD \
             gradient and Jacobian, a forward pass {:.1}×; the exact Hessian adds {:.1}× of \
             that AD time.",
            r.case.name(),
            r.n,
            r.fd_central / ad,
            r.fd_forward / ad,
            r.hessian / ad
        );
    }
    let all = groups(&study.solves);
    for g in &all {
        if g.variant == REFERENCE_VARIANT {
            continue;
        }
        let Some(reference) = all
            .iter()
            .find(|r| r.label == g.label && r.variant == REFERENCE_VARIANT)
        else {
            continue;
        };
        let solved = g.rows.iter().filter(|r| r.solved).count();
        let false_claims = g.rows.iter().filter(|r| r.claimed && !r.solved).count();
        let ref_solved = reference.rows.iter().filter(|r| r.solved).count();
        let time = |rows: &[&SolveRow]| rows.iter().map(|r| r.seconds).sum::<f64>();
        let iterations = |rows: &[&SolveRow]| rows.iter().map(|r| r.iterations).sum::<usize>();
        let per_iteration = |rows: &[&SolveRow]| time(rows) / iterations(rows).max(1) as f64;
        let _ = writeln!(
            s,
            "- **Solves, {}, `{}`**: solved {} of {} ({} false claims) against {} of {} for \
             `{REFERENCE_VARIANT}`; {:.1}× its total time, {:.1}× its iterations, {:.1}× its \
             time per iteration.",
            g.label,
            g.variant,
            solved,
            g.rows.len(),
            false_claims,
            ref_solved,
            reference.rows.len(),
            time(&g.rows) / time(&reference.rows),
            iterations(&g.rows) as f64 / iterations(&reference.rows).max(1) as f64,
            per_iteration(&g.rows) / per_iteration(&reference.rows),
        );
    }
    let _ = writeln!(s);
}
