//! The FD-vs-AD study (`stride paper --fd-vs-ad`): what exact derivatives through the adaptive
//! DOP853 integrator buy on the paper's NLP, against the finite differences a user without
//! derivatives would hand to SNOPT or IPOPT.
//!
//! - [`accuracy`]: forward and central FD against AD for the gradient and the constraint
//!   Jacobian over FD steps 1e-2 … 1e-12, at the start and at the optimum, for several DOP853
//!   tolerances and for fixed-step RK4 (a smooth function of the variables), with the
//!   integrator's noise measured and the theoretical error curve of forward differences.
//! - [`cost`]: the time of one gradient, Jacobian and Hessian by AD and of one FD pass, as N
//!   grows.
//! - [`solves`]: every start of the multi-start solved by the IPM and the SQP with exact,
//!   quasi-Newton and FD derivatives, through `stride bench`'s runner and claim check.
//! - [`report`]: `fd-vs-ad.md`, its figures and `results/fd_vs_ad.json`.

pub mod accuracy;
pub mod cost;
pub mod report;
pub mod solves;

use crate::gait::{CostKind, GaitError, GaitProblem, Leg, LegKind, NodeTrajectory, Transcription};
use crate::ocp::{Integrator, OcpNlp};
use serde::Serialize;

/// One of the paper's NLPs: cost, leg (r = 2), transcription and N at V = 0.7, D = 0.5.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GaitCase {
    /// TCOT or MCOT.
    #[serde(serialize_with = "cost_name")]
    pub cost: CostKind,
    /// The leg geometry.
    #[serde(serialize_with = "leg_name")]
    pub leg: LegKind,
    /// Single or multiple shooting.
    pub transcription: Transcription,
    /// Force intervals N.
    pub nodes: usize,
}

fn cost_name<S: serde::Serializer>(c: &CostKind, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(c.name())
}

fn leg_name<S: serde::Serializer>(l: &LegKind, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(l.name())
}

impl GaitCase {
    /// The gait problem (DOP853 at the paper's 1e-12).
    pub fn problem(&self) -> Result<GaitProblem, GaitError> {
        let mut problem = GaitProblem::paper(Leg::new(self.leg, 2.0)?, self.cost);
        problem.nodes = self.nodes;
        Ok(problem)
    }

    /// `tcot-serial-single-N20`.
    pub fn name(&self) -> String {
        let t = match self.transcription {
            Transcription::Single => "single",
            Transcription::Multiple => "multiple",
        };
        format!(
            "{}-{}-{t}-N{}",
            self.cost.name(),
            self.leg.name(),
            self.nodes
        )
    }

    /// The NLP integrated by `integrator`, starting at `nodes`.
    pub fn nlp(
        &self,
        integrator: Integrator,
        nodes: &NodeTrajectory<f64>,
    ) -> Result<OcpNlp, GaitError> {
        let problem = self.problem()?;
        let model =
            problem.model_with(problem.transcription_with(self.transcription, integrator))?;
        let start = nodes.pack(&model)?;
        Ok(OcpNlp::new(model.with_start(start)?)?)
    }
}

/// Every combination of the given costs, legs, transcriptions and N.
pub fn cases(
    costs: &[CostKind],
    legs: &[LegKind],
    transcriptions: &[Transcription],
    nodes: &[usize],
) -> Vec<GaitCase> {
    let mut out = Vec::new();
    for &cost in costs {
        for &leg in legs {
            for &transcription in transcriptions {
                for &n in nodes {
                    out.push(GaitCase {
                        cost,
                        leg,
                        transcription,
                        nodes: n,
                    });
                }
            }
        }
    }
    out
}

/// Everything the study runs.
#[derive(Debug, Clone, Serialize)]
pub struct FdVsAdOptions {
    /// The problems of the accuracy part.
    pub accuracy_cases: Vec<GaitCase>,
    /// Its integrations.
    pub integrations: Vec<accuracy::Integration>,
    /// Its relative FD steps.
    pub steps: Vec<f64>,
    /// The problems of the cost part.
    pub cost_cases: Vec<GaitCase>,
    /// The solves.
    pub blocks: Vec<solves::SolveBlock>,
    /// Wall-time limit of one solve, seconds.
    pub time_limit: f64,
    /// Worker threads (0: one per core).
    #[serde(skip)]
    pub threads: usize,
    /// The command line, quoted in the report.
    pub command: String,
}

const COSTS: [CostKind; 2] = [CostKind::Tcot, CostKind::Mcot];
const LEGS: [LegKind; 3] = [LegKind::Serial, LegKind::Parallel, LegKind::Symmetric];
const SINGLE: [Transcription; 1] = [Transcription::Single];
const MULTIPLE: [Transcription; 1] = [Transcription::Multiple];

/// Relative FD steps 1e-2, 1e-3, …, 1e-12.
fn decades() -> Vec<f64> {
    (2..=12).map(|k| 10f64.powi(-k)).collect()
}

fn specs(names: &[&str]) -> Vec<String> {
    names.iter().map(|s| s.to_string()).collect()
}

impl FdVsAdOptions {
    /// The full study (about 8 minutes on two cores).
    ///
    /// - Accuracy: both costs and the three legs in single shooting and the serial leg in
    ///   multiple shooting, N = 20; DOP853 at 1e-6, 1e-9 and 1e-12 and RK4 with 8 steps per
    ///   interval.
    /// - Cost: the serial leg's MCOT in both transcriptions, N = 10, 20, 40, 80.
    /// - Solves: single shooting at N = 20 (the paper's transcription) from all 4 starts with
    ///   every variant; single shooting at N = 40 and multiple shooting at N = 20 from start
    ///   0 with the IPM and SQP variants that use AD or central differences. 10 s per solve,
    ///   a hundred times the AD solves'.
    pub fn full(command: String) -> Self {
        let mut accuracy_cases = cases(&COSTS, &LEGS, &SINGLE, &[20]);
        accuracy_cases.extend(cases(&COSTS, &[LegKind::Serial], &MULTIPLE, &[20]));
        let mut second = cases(&COSTS, &LEGS, &SINGLE, &[40]);
        second.extend(cases(&COSTS, &LEGS, &MULTIPLE, &[20]));
        Self {
            accuracy_cases,
            integrations: vec![
                accuracy::Integration::Dop853 { tol: 1e-6 },
                accuracy::Integration::Dop853 { tol: 1e-9 },
                accuracy::Integration::Dop853 { tol: 1e-12 },
                accuracy::Integration::Rk4 { steps: 8 },
            ],
            steps: decades(),
            cost_cases: cases(
                &[CostKind::Mcot],
                &[LegKind::Serial],
                &[Transcription::Single, Transcription::Multiple],
                &[10, 20, 40, 80],
            ),
            blocks: vec![
                solves::SolveBlock {
                    cases: cases(&COSTS, &LEGS, &SINGLE, &[20]),
                    starts: 4,
                    variants: specs(solves::VARIANTS),
                },
                solves::SolveBlock {
                    cases: second,
                    starts: 1,
                    variants: specs(&[
                        "ipm",
                        "ipm-lbfgs",
                        "ipm-fd-central",
                        "sqp",
                        "sqp-fd-central",
                    ]),
                },
            ],
            time_limit: 10.0,
            threads: 0,
            command,
        }
    }

    /// The quick form for CI (seconds): TCOT, serial leg, single shooting, N = 20; DOP853 at
    /// 1e-6 and 1e-12 and RK4; N = 10, 20 for the cost; start 0 with four variants.
    pub fn quick(command: String) -> Self {
        let case = cases(&[CostKind::Tcot], &[LegKind::Serial], &SINGLE, &[20]);
        Self {
            accuracy_cases: case.clone(),
            integrations: vec![
                accuracy::Integration::Dop853 { tol: 1e-6 },
                accuracy::Integration::Dop853 { tol: 1e-12 },
                accuracy::Integration::Rk4 { steps: 8 },
            ],
            steps: decades(),
            cost_cases: cases(&[CostKind::Tcot], &[LegKind::Serial], &SINGLE, &[10, 20]),
            blocks: vec![solves::SolveBlock {
                cases: case,
                starts: 1,
                variants: specs(&["ipm", "ipm-lbfgs", "ipm-fd-central", "sqp"]),
            }],
            time_limit: 10.0,
            threads: 0,
            command,
        }
    }
}

/// What the study found (`results/fd_vs_ad.json`).
#[derive(Debug, Clone, Serialize)]
pub struct FdVsAd {
    /// What was run.
    pub options: FdVsAdOptions,
    /// The accuracy experiments.
    pub accuracy: Vec<accuracy::AccuracyRun>,
    /// The derivative timings.
    pub cost: Vec<cost::CostRow>,
    /// The solves.
    pub solves: Vec<solves::SolveRow>,
    /// Wall time of the study, seconds.
    pub seconds: f64,
}

/// Progress of a study run.
pub enum FdVsAdProgress<'a> {
    /// A part began.
    Part(&'static str),
    /// A solve finished.
    Solve(&'a crate::bench::RunRecord),
}

/// Runs the study (the outputs are written by [`report::write_all`]). The records of the
/// solves come back beside it for the profiles.
pub fn run(
    options: &FdVsAdOptions,
    progress: &(dyn Fn(FdVsAdProgress) + Sync),
) -> Result<(FdVsAd, Vec<crate::bench::RunRecord>), GaitError> {
    use rayon::prelude::*;
    let started = std::time::Instant::now();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(options.threads)
        .build()
        .map_err(|e| GaitError::Invalid(e.to_string()))?;
    progress(FdVsAdProgress::Part("derivative cost"));
    let cost = options
        .cost_cases
        .iter()
        .map(cost::measure)
        .collect::<Result<Vec<_>, _>>()?;
    progress(FdVsAdProgress::Part("derivative accuracy"));
    let accuracy = pool.install(|| {
        options
            .accuracy_cases
            .par_iter()
            .flat_map_iter(|case| {
                [accuracy::Point::Start, accuracy::Point::Optimum]
                    .map(|point| accuracy_at(case, point, options))
            })
            .collect::<Result<Vec<_>, GaitError>>()
    })?;
    progress(FdVsAdProgress::Part("solves"));
    let bench = crate::bench::BenchOptions {
        repeat: 1,
        time_limit: options.time_limit,
        threads: options.threads,
    };
    let (solves, records) = solves::run(&options.blocks, &bench, &|r| {
        progress(FdVsAdProgress::Solve(r))
    })?;
    let study = FdVsAd {
        options: options.clone(),
        accuracy: accuracy.into_iter().flatten().collect(),
        cost,
        solves,
        seconds: started.elapsed().as_secs_f64(),
    };
    Ok((study, records))
}

/// The accuracy experiments of `case` at `point`.
fn accuracy_at(
    case: &GaitCase,
    point: accuracy::Point,
    options: &FdVsAdOptions,
) -> Result<Vec<accuracy::AccuracyRun>, GaitError> {
    let problem = case.problem()?;
    let nodes = match point {
        accuracy::Point::Start => crate::gait::start::guess(&problem, 0),
        accuracy::Point::Optimum => {
            let solve = crate::gait::GaitOptions {
                transcription: case.transcription,
                starts: 1,
                ..crate::gait::GaitOptions::default()
            };
            let result = crate::gait::solve_gait(&problem, &solve, &mut std::io::sink())?;
            if !result.status.is_success() {
                return Err(GaitError::Invalid(format!(
                    "{}: the AD solve from start 0 ended {:?}",
                    case.name(),
                    result.status
                )));
            }
            result.trajectory
        }
    };
    accuracy::run_case(case, point, &nodes, &options.integrations, &options.steps)
}
