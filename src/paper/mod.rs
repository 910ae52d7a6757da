//! `stride paper`: the study of `reference/seed-paper.md` recomputed — MCOT (Figs 3–5) and
//! TCOT (Figs 6–8) minimisation over the speed grid for every leg — with figures, results
//! and an honest report written to one folder.
//!
//! [`study`] runs the sweeps (multi-start plus continuation along V, every cold start a
//! parallel job), [`sensitivity`] varies the choices the paper leaves open, [`figures`] draws the
//! paper's figures and [`report`] writes `README.md`.

pub mod design;
pub mod fd_vs_ad;
pub mod figures;
pub mod report;
pub mod sensitivity;
pub mod study;

use crate::gait::GaitError;
use crate::plot::PlotError;
use sensitivity::Parameter;
use std::path::{Path, PathBuf};
use study::{Case, Progress, StudyOptions};

/// A paper run could not finish.
#[derive(Debug, thiserror::Error)]
pub enum PaperError {
    /// A case could not be set up or solved.
    #[error("{0}")]
    Study(#[from] GaitError),
    /// An output could not be written.
    #[error("cannot write '{path}': {source}")]
    Io {
        /// The file or folder.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
    /// A figure could not be drawn.
    #[error(transparent)]
    Plot(#[from] PlotError),
    /// A stop was requested ([`crate::solve::interrupt`]) during the study: nothing was
    /// written, and the folders this run created were removed.
    #[error("interrupted: no results written")]
    Interrupted,
}

/// Everything a paper run needs.
#[derive(Debug, Clone)]
pub struct PaperOptions {
    /// The study.
    pub study: StudyOptions,
    /// The sensitivity variations (cost, parameter, value).
    pub variations: Vec<(crate::gait::CostKind, Parameter, f64)>,
    /// Output folder (figures/, results/, README.md).
    pub out: PathBuf,
    /// The command line, quoted in the report.
    pub command: String,
}

/// What a run produced.
#[derive(Debug)]
pub struct PaperRun {
    /// Every case, in study order.
    pub cases: Vec<Case>,
    /// Wall time, seconds.
    pub seconds: f64,
    /// NLP solves.
    pub solves: usize,
    /// Files written.
    pub files: Vec<PathBuf>,
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> PaperError + '_ {
    move |source| PaperError::Io {
        path: path.display().to_string(),
        source,
    }
}

fn write(path: &Path, text: &str) -> Result<PathBuf, PaperError> {
    std::fs::write(path, text).map_err(io(path))?;
    Ok(path.to_path_buf())
}

/// Creates the output folders (returning those that did not exist, in creation order) and
/// checks that each is writable, before any solve: a study of minutes must not end on a
/// folder it cannot write.
pub(crate) fn prepare_folders(dirs: &[&PathBuf]) -> Result<Vec<PathBuf>, PaperError> {
    let mut created = Vec::new();
    for dir in dirs {
        let mut missing: Vec<PathBuf> = dir
            .ancestors()
            .take_while(|a| !a.as_os_str().is_empty() && !a.exists())
            .map(Path::to_path_buf)
            .collect();
        std::fs::create_dir_all(dir).map_err(io(dir))?;
        missing.reverse();
        created.extend(missing);
        let probe = dir.join(format!(".stride-write-check-{}", std::process::id()));
        std::fs::write(&probe, b"").map_err(io(dir))?;
        std::fs::remove_file(&probe).map_err(io(&probe))?;
    }
    Ok(created)
}

/// Removes the folders [`prepare_folders`] created, deepest first, each only if still empty.
pub(crate) fn remove_created(created: &[PathBuf]) {
    for dir in created.iter().rev() {
        let _ = std::fs::remove_dir(dir);
    }
}

/// Runs the study and writes its outputs; `on_progress` reports the study's progress.
pub fn run(
    options: &PaperOptions,
    on_progress: &(dyn Fn(Progress) + Sync),
) -> Result<PaperRun, PaperError> {
    let started = std::time::Instant::now();
    options.study.validate()?;
    let (figures_dir, results_dir) = (options.out.join("figures"), options.out.join("results"));
    let created = prepare_folders(&[&options.out, &figures_dir, &results_dir])?;
    let cases = study::run_sweeps(&options.study, on_progress)?;
    let sens = sensitivity::run(&options.study, &cases, &options.variations)?;
    let designs = design::run(&options.study, &cases);
    if crate::solve::interrupt::stop_requested() {
        remove_created(&created);
        return Err(PaperError::Interrupted);
    }
    let solves = cases.iter().map(|c| c.result.starts).sum::<usize>()
        + sens.iter().map(|s| s.solves).sum::<usize>();
    let mut files = figures::write_all(&figures_dir, &options.study, &cases)?;
    files.extend(design::figure(
        &figures_dir,
        &designs,
        options.study.detail_speed,
    )?);
    let json = serde_json::to_string_pretty(&cases).map_err(|e| PaperError::Io {
        path: "results.json".into(),
        source: e.into(),
    })?;
    files.push(write(&results_dir.join("results.json"), &json)?);
    files.push(write(&results_dir.join("cases.csv"), &cases_csv(&cases))?);
    files.push(write(
        &results_dir.join("design.json"),
        &design::to_json(&designs),
    )?);
    for case in &cases {
        if let Some(p) = &case.profile {
            let r = &case.result;
            let name = format!("profile_{}_{}_r{}.csv", r.cost_kind, r.leg, r.ratio);
            files.push(write(&results_dir.join(name), &profile_csv(p))?);
        }
    }
    let seconds = started.elapsed().as_secs_f64();
    let input = report::ReportInput {
        options: &options.study,
        cases: &cases,
        sensitivity: &sens,
        designs: &designs,
        seconds,
        solves,
        command: options.command.clone(),
    };
    files.push(write(
        &options.out.join("README.md"),
        &report::markdown(&input),
    )?);
    Ok(PaperRun {
        cases,
        seconds,
        solves,
        files,
    })
}

/// One line per case.
fn cases_csv(cases: &[Case]) -> String {
    let mut s = String::from(
        "cost_kind,leg,ratio,speed,step,nodes,cost,status,iterations,peak_torque_1,peak_torque_2,\
         max_violation,starts,starts_agreed,best_start\n",
    );
    for c in cases {
        let r = &c.result;
        s += &format!(
            "{},{},{},{},{},{},{:.10e},{:?},{},{:.6e},{:.6e},{:.3e},{},{},{}\n",
            r.cost_kind,
            r.leg,
            r.ratio,
            r.speed,
            r.step,
            r.nodes,
            r.cost,
            r.status,
            r.iterations,
            r.peak_torque[0],
            r.peak_torque[1],
            r.max_violation,
            r.starts,
            r.starts_agreed,
            r.best_start
        );
    }
    s
}

/// The sampled step of one detail case.
fn profile_csv(p: &crate::gait::GaitProfile) -> String {
    let mut s = String::from(
        "time,x,y,force,length,leg_power,torque_1,torque_2,joint_power_1,joint_power_2\n",
    );
    for k in 0..p.time.len() {
        s += &format!(
            "{:.8e},{:.8e},{:.8e},{:.8e},{:.8e},{:.8e},{:.8e},{:.8e},{:.8e},{:.8e}\n",
            p.time[k],
            p.x[k],
            p.y[k],
            p.force[k],
            p.length[k],
            p.leg_power[k],
            p.torques[0][k],
            p.torques[1][k],
            p.joint_power[0][k],
            p.joint_power[1][k]
        );
    }
    s
}
