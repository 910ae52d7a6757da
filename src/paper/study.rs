//! The study of the paper: which cases are solved, and how — multi-start plus continuation
//! along the speed grid. Every cold start is a parallel job; then the chains of warm starts
//! along the speeds run in parallel over the sweeps.

use crate::gait::{
    CostKind, GaitError, GaitOptions, GaitProblem, GaitProfile, GaitResult, Leg, LegKind,
    NodeTrajectory, StartOutcome, Transcription, best_of, gait_settings, solve_guess, solve_start,
};
use crate::solve::AlgorithmKind;
use crate::solve::Settings;
use serde::Serialize;
use std::sync::atomic::{AtomicUsize, Ordering};

/// What the study solves.
#[derive(Debug, Clone)]
pub struct StudyOptions {
    /// Speeds V of the sweeps (default 0.3, 0.4, …, 1.0, the paper's Figs 5 and 7).
    pub speeds: Vec<f64>,
    /// Step length D (0.5).
    pub step: f64,
    /// Force intervals N (40).
    pub nodes: usize,
    /// Minimum leg length L_min (0.8).
    pub lmin: f64,
    /// Cold starts (inverted-pendulum guesses) per case (4); each case after the first of a
    /// sweep also starts from its neighbour's optimum.
    pub starts: usize,
    /// Leg ratios of the TCOT study (1, 2, 4; Fig 7).
    pub tcot_ratios: Vec<f64>,
    /// Leg ratio of the MCOT study (2; Figs 3–5).
    pub mcot_ratio: f64,
    /// The speed of the detailed figures 3, 4, 6 and 8 (0.7).
    pub detail_speed: f64,
    /// Leg geometries (all four).
    pub legs: Vec<LegKind>,
    /// Transcription of every solve (multiple shooting; the paper's single shooting needs
    /// fewer iterations on the low-speed MCOT cases but as many solve-seconds over the study,
    /// and one sensitivity start of it stalls, see `benches/README.md`).
    pub transcription: Transcription,
    /// The NLP algorithm of every solve (the interior-point method; `sqp` for the paper's own
    /// solver family).
    pub algorithm: AlgorithmKind,
    /// Whether MCOT's r* is designed at every speed, as TCOT's is (`false`: at the detail
    /// speed only; MCOT's designs cost ten times TCOT's, and its dependence on r is the cos⁻¹
    /// smoothing's).
    pub mcot_designs_at_every_speed: bool,
}

impl Default for StudyOptions {
    fn default() -> Self {
        Self {
            speeds: (3..=10).map(|k| k as f64 / 10.0).collect(),
            step: 0.5,
            nodes: 40,
            lmin: 0.8,
            starts: 4,
            tcot_ratios: vec![1.0, 2.0, 4.0],
            mcot_ratio: 2.0,
            detail_speed: 0.7,
            legs: LegKind::ALL.to_vec(),
            transcription: Transcription::Multiple,
            algorithm: AlgorithmKind::Ipm,
            mcot_designs_at_every_speed: false,
        }
    }
}

impl StudyOptions {
    /// A coarse study for CI: three speeds (including the detail speed) and N = 20, with the
    /// full study's four starts. Two starts were too few for the SQP: in MCOT
    /// parallel-as-printed r = 2, V = 0.9 three of its first eight starts reach the optimum
    /// (the IPM: all eight), and not the first two (`benches/README.md`, "The SQP on HS, COPS
    /// and the paper").
    pub fn quick() -> Self {
        Self {
            speeds: vec![0.5, 0.7, 0.9],
            nodes: 20,
            ..Self::default()
        }
    }

    /// Checks the options, naming the one at fault.
    pub fn validate(&self) -> Result<(), GaitError> {
        let bad = |m: String| Err(GaitError::Invalid(m));
        if self.speeds.is_empty() || self.speeds.iter().any(|v| !(v.is_finite() && *v > 0.0)) {
            return bad(format!("speeds must be positive, got {:?}", self.speeds));
        }
        if !self.speeds.contains(&self.detail_speed) {
            return bad(format!(
                "the detail speed {} must be one of the speeds {:?}",
                self.detail_speed, self.speeds
            ));
        }
        if self.starts == 0 {
            return bad("starts must be at least 1".into());
        }
        if self.legs.is_empty() {
            return bad("at least one leg is needed".into());
        }
        for &r in self.tcot_ratios.iter().chain([&self.mcot_ratio]) {
            Leg::new(LegKind::Serial, r)?;
        }
        self.problem(&Sweep {
            cost: CostKind::Tcot,
            leg: self.legs[0],
            ratio: self.mcot_ratio,
        })?
        .validate()
    }

    /// Every sweep of the study: MCOT at the MCOT ratio, TCOT at each TCOT ratio, every leg.
    pub fn sweeps(&self) -> Vec<Sweep> {
        let mut sweeps = Vec::new();
        for &leg in &self.legs {
            sweeps.push(Sweep {
                cost: CostKind::Mcot,
                leg,
                ratio: self.mcot_ratio,
            });
        }
        for &ratio in &self.tcot_ratios {
            for &leg in &self.legs {
                sweeps.push(Sweep {
                    cost: CostKind::Tcot,
                    leg,
                    ratio,
                });
            }
        }
        sweeps
    }

    /// The problem of one sweep (at the first speed).
    pub(crate) fn problem(&self, sweep: &Sweep) -> Result<GaitProblem, GaitError> {
        let leg = Leg::new(sweep.leg, sweep.ratio)?;
        let mut p = GaitProblem::paper(leg, sweep.cost);
        p.step = self.step;
        p.nodes = self.nodes;
        p.lmin = self.lmin;
        p.speed = self.speeds[0];
        Ok(p)
    }

    /// The study's NLP solves: every cold start, plus a warm start at each speed after a
    /// sweep's first.
    pub fn solves(&self) -> usize {
        let speeds = self.sorted_speeds().len();
        self.sweeps().len() * (speeds * self.starts + speeds.saturating_sub(1))
    }

    /// The speeds in sweep order: ascending, without repeats.
    pub fn sorted_speeds(&self) -> Vec<f64> {
        let mut v = self.speeds.clone();
        v.sort_by(f64::total_cmp);
        v.dedup();
        v
    }
}

/// One sweep along the speed grid: a cost, a leg and a ratio.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sweep {
    /// The cost minimised.
    pub cost: CostKind,
    /// The leg geometry.
    pub leg: LegKind,
    /// The leg ratio r.
    pub ratio: f64,
}

/// One solved case of the study.
#[derive(Debug, Clone, Serialize)]
pub struct Case {
    /// The result, with the fields of `stride solve --json`.
    #[serde(flatten)]
    pub result: GaitResult,
    /// The step sampled in time (only for cases at the detail speed).
    #[serde(skip)]
    pub profile: Option<GaitProfile>,
}

/// Samples per interval of the detailed profiles.
const PROFILE_SAMPLES: usize = 8;

/// What the study reports while it runs.
pub enum Progress<'a> {
    /// One NLP solve finished.
    Solve,
    /// A sweep finished, with its cases.
    Sweep(&'a Sweep, &'a [Case]),
}

/// The cold starts of one sweep, by speed (in [`StudyOptions::sorted_speeds`] order).
type ColdStarts = Vec<Vec<StartOutcome>>;

/// Solves the cold starts of every sweep: one parallel job per (sweep, speed, guess), so the
/// two cores stay busy whatever the sweeps cost. In sweep order.
fn solve_cold_starts(
    options: &StudyOptions,
    sweeps: &[Sweep],
    on_progress: &(dyn Fn(Progress) + Sync),
) -> Result<Vec<ColdStarts>, GaitError> {
    let speeds = options.sorted_speeds();
    let gait = options.gait_options();
    let mut jobs = Vec::new();
    for (i, sweep) in sweeps.iter().enumerate() {
        for (j, &speed) in speeds.iter().enumerate() {
            jobs.extend((0..options.starts).map(|k| (i, j, speed, k, sweep)));
        }
    }
    let solved: Vec<Result<StartOutcome, GaitError>> =
        parallel_jobs(&jobs, |&(_, _, speed, k, sweep)| {
            let mut problem = options.problem(sweep)?;
            problem.speed = speed;
            let start = solve_guess(&problem, &gait, k, &mut std::io::sink())
                .map_err(|e| e.context(format!("{} at V = {speed}", describe(sweep))));
            on_progress(Progress::Solve);
            start
        });
    let mut cold: Vec<ColdStarts> = vec![vec![Vec::new(); speeds.len()]; sweeps.len()];
    for (&(i, j, ..), start) in jobs.iter().zip(solved) {
        cold[i][j].push(start?);
    }
    Ok(cold)
}

/// Finishes one sweep from its cold starts: along the speeds, a warm start from the previous
/// speed's optimum with its velocities rescaled (continuation), then the best of all starts.
fn finish_sweep(
    options: &StudyOptions,
    sweep: &Sweep,
    cold: ColdStarts,
    on_progress: &(dyn Fn(Progress) + Sync),
) -> Result<Vec<Case>, GaitError> {
    let mut problem = options.problem(sweep)?;
    let gait = options.gait_options();
    let mut cases: Vec<Case> = Vec::new();
    for (speed, mut starts) in options.sorted_speeds().into_iter().zip(cold) {
        problem.speed = speed;
        let context = |e: GaitError| e.context(format!("{} at V = {speed}", describe(sweep)));
        if let Some(previous) = cases.last() {
            let warm = rescaled(&previous.result.trajectory, speed / previous.result.speed);
            starts
                .push(solve_start(&problem, &gait, &warm, &mut std::io::sink()).map_err(context)?);
            on_progress(Progress::Solve);
        }
        let result = best_of(&problem, &gait, starts).map_err(context)?;
        let profile = if speed == options.detail_speed {
            Some(
                GaitProfile::sample(&problem, &result.trajectory, PROFILE_SAMPLES)
                    .map_err(|e| e.context(describe(sweep)))?,
            )
        } else {
            None
        };
        cases.push(Case { result, profile });
    }
    on_progress(Progress::Sweep(sweep, &cases));
    Ok(cases)
}

impl StudyOptions {
    /// The gait options of every solve: the study's starts and transcription, no solver log
    /// (the cases run unattended).
    pub(crate) fn gait_options(&self) -> GaitOptions {
        GaitOptions {
            starts: self.starts,
            transcription: self.transcription,
            settings: Settings {
                print_level: 0,
                algorithm: self.algorithm,
                ..gait_settings()
            },
            ..GaitOptions::default()
        }
    }
}

/// A neighbour's optimum as a start at a speed `factor` times its own: same positions and
/// forces, velocities scaled (the step keeps its length and takes 1/factor of the time).
fn rescaled(t: &NodeTrajectory<f64>, factor: f64) -> NodeTrajectory<f64> {
    let mut t = t.clone();
    for v in t.vx.iter_mut().chain(t.vy.iter_mut()) {
        *v *= factor;
    }
    t
}

/// `tcot serial r = 2`.
pub fn describe(sweep: &Sweep) -> String {
    format!(
        "{} {} r = {}",
        sweep.cost.name(),
        sweep.leg.name(),
        sweep.ratio
    )
}

/// Runs every sweep: first every cold start in parallel, then the sweeps' continuations in
/// parallel over the sweeps (each along its speeds). `on_progress` is called from the worker
/// threads. The result is in sweep order and does not depend on the number of threads.
pub fn run_sweeps(
    options: &StudyOptions,
    on_progress: &(dyn Fn(Progress) + Sync),
) -> Result<Vec<Case>, GaitError> {
    options.validate()?;
    let sweeps = options.sweeps();
    let cold = solve_cold_starts(options, &sweeps, on_progress)?;
    let jobs: Vec<(&Sweep, ColdStarts)> = sweeps.iter().zip(cold).collect();
    let solved = parallel_jobs(&jobs, |(sweep, cold)| {
        finish_sweep(options, sweep, cold.clone(), on_progress)
    });
    let mut all = Vec::new();
    for cases in solved {
        all.extend(cases?);
    }
    Ok(all)
}

/// `work` on every job, in job order, on as many worker threads as the current rayon pool
/// has; each worker takes the next job when done with one. A worker runs its jobs on a rayon
/// pool of one thread, so the model evaluations inside a job stay sequential: the jobs
/// already keep every core busy, and rayon's nested parallelism would suspend whole jobs on
/// each other's stacks and leave cores idle at the end.
pub(crate) fn parallel_jobs<J: Sync, T: Send>(jobs: &[J], work: impl Fn(&J) -> T + Sync) -> Vec<T> {
    let next = AtomicUsize::new(0);
    let worker = || {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().ok();
        let mut done = Vec::new();
        loop {
            let i = next.fetch_add(1, Ordering::Relaxed);
            let Some(job) = jobs.get(i) else { break };
            let out = match &pool {
                Some(pool) => pool.install(|| work(job)),
                None => work(job),
            };
            done.push((i, out));
        }
        done
    };
    let workers = rayon::current_num_threads().clamp(1, jobs.len().max(1));
    let mut done: Vec<(usize, T)> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..workers).map(|_| scope.spawn(worker)).collect();
        let mut all = Vec::new();
        for handle in handles {
            match handle.join() {
                Ok(done) => all.extend(done),
                Err(panic) => std::panic::resume_unwind(panic),
            }
        }
        all
    });
    done.sort_by_key(|(i, _)| *i);
    done.into_iter().map(|(_, out)| out).collect()
}
