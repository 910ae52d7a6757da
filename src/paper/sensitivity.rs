//! Sensitivity of the headline optima to the choices the paper leaves open: N, L_min, ε_abs
//! and ε_acos, one at a time from the defaults.

use super::figures::find;
use super::study::{Case, StudyOptions, Sweep, parallel_jobs};
use crate::gait::{
    CostKind, GaitError, GaitProblem, LegKind, NodeTrajectory, StartOutcome, best_of, solve_guess,
    solve_start,
};

/// A parameter the paper leaves open.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Parameter {
    /// Number of force intervals N.
    Nodes,
    /// Minimum leg length L_min.
    Lmin,
    /// ε of the smoothed |·| (MCOT only).
    EpsAbs,
    /// ε of the smoothed cos⁻¹.
    EpsAcos,
}

impl std::fmt::Display for Parameter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Parameter::Nodes => "N",
            Parameter::Lmin => "L_min",
            Parameter::EpsAbs => "ε_abs",
            Parameter::EpsAcos => "ε_acos",
        })
    }
}

/// The variations of the full study.
pub fn full_variations() -> Vec<(CostKind, Parameter, f64)> {
    let mut v = Vec::new();
    for cost in [CostKind::Mcot, CostKind::Tcot] {
        v.extend([
            (cost, Parameter::Nodes, 20.0),
            (cost, Parameter::Nodes, 80.0),
            (cost, Parameter::Lmin, 0.7),
            (cost, Parameter::Lmin, 0.9),
            (cost, Parameter::EpsAcos, 1e-6),
            (cost, Parameter::EpsAcos, 1e-3),
        ]);
    }
    v.extend([
        (CostKind::Mcot, Parameter::EpsAbs, 1e-4),
        (CostKind::Mcot, Parameter::EpsAbs, 1e-2),
    ]);
    v
}

/// One variation and its optimum.
#[derive(Debug, Clone)]
pub struct Sensitivity {
    /// The cost minimised (serial leg, r and V of the detail figures).
    pub cost: CostKind,
    /// The parameter changed.
    pub parameter: Parameter,
    /// Its value.
    pub value: f64,
    /// The optimum with it.
    pub optimum: f64,
    /// The optimum with the defaults.
    pub baseline: f64,
    /// NLP solves it took.
    pub solves: usize,
}

/// Solves each variation of the serial leg's detail case from the cold starts plus, where the
/// grid is the same, a warm start from the study's own optimum: every start of every variation
/// is one parallel job.
pub fn run(
    options: &StudyOptions,
    cases: &[Case],
    variations: &[(CostKind, Parameter, f64)],
) -> Result<Vec<Sensitivity>, GaitError> {
    let gait = options.gait_options();
    let mut set_up = Vec::new();
    for &(cost, parameter, value) in variations {
        let base = baseline(options, cases, cost)?;
        let (problem, warm) = varied(options, cost, parameter, value)?;
        set_up.push((problem, base, warm));
    }
    let mut jobs = Vec::new();
    for (i, (_, base, warm)) in set_up.iter().enumerate() {
        jobs.extend((0..options.starts).map(|k| (i, Start::Guess(k))));
        if *warm {
            jobs.push((i, Start::Warm(&base.result.trajectory)));
        }
    }
    let solved: Vec<Result<StartOutcome, GaitError>> = parallel_jobs(&jobs, |(i, start)| {
        let problem = &set_up[*i].0;
        match start {
            Start::Guess(k) => solve_guess(problem, &gait, *k, &mut std::io::sink()),
            Start::Warm(nodes) => solve_start(problem, &gait, nodes, &mut std::io::sink()),
        }
    });
    let mut starts: Vec<Vec<StartOutcome>> = vec![Vec::new(); variations.len()];
    for ((i, _), start) in jobs.iter().zip(solved) {
        starts[*i].push(start?);
    }
    let mut out = Vec::new();
    for ((&(cost, parameter, value), (problem, base, _)), starts) in
        variations.iter().zip(&set_up).zip(starts)
    {
        let solves = starts.len();
        let result = best_of(problem, &gait, starts)?;
        out.push(Sensitivity {
            cost,
            parameter,
            value,
            optimum: result.cost,
            baseline: base.result.cost,
            solves,
        });
    }
    Ok(out)
}

/// Where a sensitivity solve starts.
enum Start<'a> {
    /// A guess of [`crate::gait::solve_guess`].
    Guess(usize),
    /// The study's optimum.
    Warm(&'a NodeTrajectory<f64>),
}

/// The study's serial case the variations of `cost` start from.
fn baseline<'a>(
    options: &StudyOptions,
    cases: &'a [Case],
    cost: CostKind,
) -> Result<&'a Case, GaitError> {
    let (r, v) = (options.mcot_ratio, options.detail_speed);
    find(cases, cost, LegKind::Serial, r, v)
        .ok_or_else(|| GaitError::Invalid(format!("no {cost} serial case at r = {r}, V = {v}")))
}

/// The problem of one variation of the serial detail case, and whether the study's optimum
/// can warm-start it (not when the variation changes the grid).
fn varied(
    options: &StudyOptions,
    cost: CostKind,
    parameter: Parameter,
    value: f64,
) -> Result<(GaitProblem, bool), GaitError> {
    let mut problem = options.problem(&Sweep {
        cost,
        leg: LegKind::Serial,
        ratio: options.mcot_ratio,
    })?;
    problem.speed = options.detail_speed;
    let mut warm = true;
    match parameter {
        Parameter::Nodes => {
            problem.nodes = value as usize;
            warm = false;
        }
        Parameter::Lmin => problem.lmin = value,
        Parameter::EpsAbs => problem.biped.eps_abs = value,
        Parameter::EpsAcos => {
            problem.biped.leg = problem.biped.leg.with_eps_acos(value)?;
        }
    }
    Ok((problem, warm))
}
