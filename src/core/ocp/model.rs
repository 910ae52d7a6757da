//! [`OcpModel`]: a problem and its transcription as an [`nlp::Model`](crate::nlp::Model) with
//! its element structure, so [`ModelNlp`](crate::nlp::ModelNlp) takes exact, sparse
//! derivatives element by element.

use std::sync::Mutex;

use rayon::prelude::*;

use crate::ad::{EvalResult, Scalar};
use crate::nlp::{Block, Bounds, Model, Structure};

use super::elements::{self, Grid};
use super::erased::ErasedOcp;
use super::error::OcpError;
use super::guess::Guess;
use super::layout::Layout;
use super::problem::Ocp;
use super::radau::Radau;
use super::single::{Element, Pass};
use super::transcription::{Method, Transcription};

/// An [`Ocp`] transcribed into an NLP.
///
/// ```
/// use stride::ad::Scalar;
/// use stride::nlp::Bounds;
/// use stride::ocp::{Horizon, Ocp, OcpModel, OcpNlp, Transcription};
///
/// /// Minimum energy: ẍ = u from rest at 0 to rest at 1 in unit time (optimum ∫u² = 12).
/// struct DoubleIntegrator;
/// impl Ocp for DoubleIntegrator {
///     fn num_states(&self) -> usize { 2 }
///     fn num_controls(&self) -> usize { 1 }
///     fn horizon(&self) -> Horizon { Horizon::Fixed(1.0) }
///     fn dynamics<D: Scalar>(&self, _t: D, x: &[D], u: &[D], _p: &[D], dx: &mut [D]) {
///         dx[0] = x[1];
///         dx[1] = u[0];
///     }
///     fn running_cost<D: Scalar>(&self, _t: D, _x: &[D], u: &[D], _p: &[D]) -> D { u[0] * u[0] }
///     fn initial_state_bounds(&self) -> Bounds { Bounds::equal(2, 0.0) }
///     fn final_state_bounds(&self) -> Bounds {
///         Bounds { lower: vec![1.0, 0.0], upper: vec![1.0, 0.0] }
///     }
/// }
///
/// let model = OcpModel::new(DoubleIntegrator, Transcription::collocation(40, 3)).unwrap();
/// let nlp = OcpNlp::new(model).unwrap();
/// let (solution, _) = stride::algorithms::solve(&nlp, &Default::default()).unwrap();
/// assert!((solution.objective - 12.0).abs() < 0.01);
/// ```
pub struct OcpModel {
    problem: ErasedOcp,
    transcription: Transcription,
    layout: Layout,
    grid: Grid,
    radau: Option<Radau>,
    start: Vec<f64>,
    /// The `f64` outputs of every interval at the last point, shared by the objective and
    /// the constraints (both need every interval integrated).
    values: Mutex<Option<KeptOutputs>>,
}

/// A point and the `f64` outputs of every interval there.
type KeptOutputs = (Vec<f64>, Vec<Vec<f64>>);

/// What block k of the structure is.
enum BlockKind {
    Interval(usize),
    /// −X_{i+1} in interval i's continuity rows (shooting only).
    Join(usize),
    Path(usize),
    Boundary,
}

/// A copy with its own (empty) cache of interval values.
impl Clone for OcpModel {
    fn clone(&self) -> Self {
        Self {
            problem: self.problem.clone(),
            transcription: self.transcription,
            layout: self.layout.clone(),
            grid: self.grid.clone(),
            radau: self.radau.clone(),
            start: self.start.clone(),
            values: Mutex::new(None),
        }
    }
}

impl OcpModel {
    /// Transcribes `problem`; the start point is [`Guess::default`] (see
    /// [`OcpModel::with_guess`]). Errors name the dimension, bound, measurement or option
    /// that is inconsistent.
    ///
    /// The problem is erased ([`ErasedOcp`]): its functions are compiled for the scalar types
    /// its transcriptions need, and everything else was compiled once, in stride.
    pub fn new<P: Ocp + Send + 'static>(
        problem: P,
        transcription: Transcription,
    ) -> Result<Self, OcpError> {
        Self::transcribe(ErasedOcp::new(problem), transcription)
    }

    fn transcribe(problem: ErasedOcp, transcription: Transcription) -> Result<Self, OcpError> {
        let name = problem.name();
        transcription
            .validate()
            .map_err(|m| OcpError::Transcription(name.clone(), m))?;
        super::check::problem(&problem)?;
        let n = transcription.intervals;
        let radau = match transcription.method {
            Method::Collocation { degree } => Radau::new(degree),
            Method::SingleShooting(_) | Method::MultipleShooting(_) => None,
        };
        let single = matches!(transcription.method, Method::SingleShooting(_));
        let k = radau.as_ref().map_or(1, Radau::degree);
        let nx = problem.num_states();
        let layout = Layout {
            intervals: n,
            nx,
            nu: problem.num_controls(),
            np: problem.num_parameters(),
            nc: problem.num_path_constraints(),
            nb: problem.num_boundary_constraints(),
            interior: k - 1,
            dynamics_rows: if single { 0 } else { k * nx },
            controls: transcription.controls,
            node_states: !single,
            bounded_states: if single {
                super::bounds::bounded_states(&problem)
            } else {
                Vec::new()
            },
        };
        let grid = super::check::grid(&problem, n, transcription.controls)?;
        let mut model = Self {
            problem,
            transcription,
            layout,
            grid,
            radau,
            start: Vec::new(),
            values: Mutex::new(None),
        };
        model.check_element_sizes()?;
        model.start = Guess::default().pack(&model.problem, &model.layout, model.radau.as_ref())?;
        Ok(model)
    }

    /// The same model starting from `guess`.
    pub fn with_guess(mut self, guess: &Guess) -> Result<Self, OcpError> {
        self.start = guess.pack(&self.problem, &self.layout, self.radau.as_ref())?;
        Ok(self)
    }

    /// The same model starting from the NLP point `x` (a previous solution, say).
    pub fn with_start(mut self, x: Vec<f64>) -> Result<Self, OcpError> {
        if x.len() != self.layout.num_variables() {
            return Err(OcpError::Guess(format!(
                "the start point has {} entries, the transcription has {} variables",
                x.len(),
                self.layout.num_variables()
            )));
        }
        self.start = x;
        Ok(self)
    }

    /// The problem (erased; [`ErasedOcp::downcast_ref`] gives the original type back).
    pub fn problem(&self) -> &ErasedOcp {
        &self.problem
    }

    /// The transcription.
    pub fn transcription(&self) -> &Transcription {
        &self.transcription
    }

    /// Where each state, control and parameter lives in the variable vector.
    pub fn layout(&self) -> &Layout {
        &self.layout
    }

    /// The node times t₀ … t_N at the point `x` (the horizon may be a parameter).
    pub fn node_times(&self, x: &[f64]) -> Vec<f64> {
        let p = &x[self.layout.parameters()];
        (0..=self.layout.intervals)
            .map(|i| self.grid.node_time(p, i).1)
            .collect()
    }

    pub(super) fn grid(&self) -> &Grid {
        &self.grid
    }

    /// The states of interval i at the interval times `sigmas` (increasing, in [0, 1]): the
    /// shooting interval integrated again, or the collocation polynomial evaluated.
    pub(super) fn interval_states(
        &self,
        x: &[f64],
        i: usize,
        sigmas: &[f64],
    ) -> EvalResult<Vec<Vec<f64>>> {
        let nx = self.layout.nx;
        match (&self.transcription.method, &self.radau) {
            (Method::SingleShooting(integrator), _) => {
                let states = self.node_states(x)?;
                let pass = self.pass();
                let v = pass.gather(&pass.element_inputs(Element::Interval(i)), &states, x);
                elements::shooting_samples(&self.problem, &self.grid, *integrator, i, &v, sigmas)
            }
            (Method::MultipleShooting(integrator), _) => {
                let v: Vec<f64> = self.block(i).vars.iter().map(|&j| x[j]).collect();
                elements::shooting_samples(&self.problem, &self.grid, *integrator, i, &v, sigmas)
            }
            (_, Some(radau)) => {
                let v: Vec<f64> = self.block(i).vars.iter().map(|&j| x[j]).collect();
                Ok(sigmas
                    .iter()
                    .map(|&s| {
                        let mut state = vec![0.0; nx];
                        for (l, b) in radau.basis(s).iter().enumerate() {
                            for (xr, p) in state.iter_mut().zip(&v[l * nx..(l + 1) * nx]) {
                                *xr += p * b;
                            }
                        }
                        state
                    })
                    .collect())
            }
            (Method::Collocation { .. }, None) => unreachable!("collocation has its scheme"),
        }
    }

    pub(super) fn radau(&self) -> Option<&Radau> {
        self.radau.as_ref()
    }

    fn num_blocks(&self) -> usize {
        let n = self.layout.intervals;
        let joins = if self.radau.is_none() { n } else { 0 };
        let paths = if self.layout.nc > 0 { n + 1 } else { 0 };
        n + joins + paths + usize::from(self.layout.nb > 0)
    }

    fn block_kind(&self, k: usize) -> BlockKind {
        let n = self.layout.intervals;
        let joins = if self.radau.is_none() { n } else { 0 };
        let paths = if self.layout.nc > 0 { n + 1 } else { 0 };
        if k < n {
            BlockKind::Interval(k)
        } else if k < n + joins {
            BlockKind::Join(k - n)
        } else if k < n + joins + paths {
            BlockKind::Path(k - n - joins)
        } else {
            BlockKind::Boundary
        }
    }

    fn block(&self, k: usize) -> Block {
        let l = &self.layout;
        let params = l.parameters();
        let vars = |parts: Vec<std::ops::Range<usize>>| -> Vec<usize> {
            parts.into_iter().flatten().chain(params.clone()).collect()
        };
        match self.block_kind(k) {
            BlockKind::Interval(i) => {
                let mut states: Vec<usize> = l.state(i).collect();
                if self.radau.is_some() {
                    for j in 1..=l.interior {
                        states.extend(l.interior_state(i, j));
                    }
                    states.extend(l.state(i + 1));
                }
                states.extend(l.interval_controls(i));
                states.extend(params);
                Block {
                    vars: states,
                    rows: l.dynamics(i),
                    objective: true,
                }
            }
            BlockKind::Join(i) => Block {
                vars: l.state(i + 1).collect(),
                rows: l.dynamics(i),
                objective: false,
            },
            BlockKind::Path(i) => Block {
                vars: vars(vec![l.state(i), l.node_control(i)]),
                rows: l.path(i),
                objective: false,
            },
            BlockKind::Boundary => Block {
                vars: vars(vec![l.state(0), l.state(l.intervals)]),
                rows: l.boundary_rows(),
                objective: false,
            },
        }
    }

    fn terminal_vars(&self) -> Vec<usize> {
        let l = &self.layout;
        l.state(l.intervals).chain(l.parameters()).collect()
    }

    /// Interval i's outputs (dynamics rows, then its objective term) at its inputs `v`.
    fn interval<D: Scalar>(&self, i: usize, v: &[D], out: &mut [D]) -> EvalResult<()> {
        match (&self.transcription.method, &self.radau) {
            (Method::SingleShooting(integrator) | Method::MultipleShooting(integrator), _) => {
                elements::shooting_interval(&self.problem, &self.grid, *integrator, i, v, out)
            }
            (Method::Collocation { .. }, Some(radau)) => {
                elements::collocation_interval(&self.problem, &self.grid, radau, i, v, out)
            }
            (Method::Collocation { .. }, None) => unreachable!("collocation has its scheme"),
        }
    }

    fn interval_outputs<D: Scalar>(&self, x: &[D], i: usize) -> EvalResult<Vec<D>> {
        let block = self.block(i);
        let v: Vec<D> = block.vars.iter().map(|&j| x[j]).collect();
        let mut out = vec![D::from(0.0); block.rows.len() + 1];
        self.interval(i, &v, &mut out)?;
        Ok(out)
    }

    /// Every interval's outputs at `x`: in order along the grid for single shooting, where
    /// each interval starts from the previous one's end, else each from its own variables.
    fn compute_intervals<D: Scalar>(&self, x: &[D]) -> EvalResult<Vec<Vec<D>>> {
        let n = self.layout.intervals;
        if !self.layout.node_states {
            return self.pass().chain(x);
        }
        if D::NDERIV > 0 {
            (0..n).map(|i| self.interval_outputs(x, i)).collect()
        } else {
            let at: Vec<f64> = x.iter().map(|v| v.re()).collect();
            let outputs = (0..n)
                .into_par_iter()
                .map(|i| self.interval_outputs(&at, i))
                .collect::<EvalResult<Vec<_>>>()?;
            Ok(outputs
                .into_iter()
                .map(|o| o.into_iter().map(D::from).collect())
                .collect())
        }
    }

    /// Every interval's outputs at `x` (the state rows or end state, then its objective
    /// term). Values (`f64`) are kept for the next call at the same point: the objective and
    /// the constraints both need every interval integrated.
    fn intervals_at<D: Scalar>(&self, x: &[D]) -> EvalResult<Vec<Vec<D>>> {
        if D::NDERIV > 0 {
            return self.compute_intervals(x);
        }
        let at: Vec<f64> = x.iter().map(|v| v.re()).collect();
        let mut kept = self.values.lock().unwrap_or_else(|e| e.into_inner());
        if kept.as_ref().is_none_or(|(point, _)| *point != at) {
            *kept = Some((at.clone(), self.compute_intervals(&at)?));
        }
        let (_, outputs) = kept.as_ref().expect("outputs just stored");
        Ok(outputs
            .iter()
            .map(|o| o.iter().map(|&v| D::from(v)).collect())
            .collect())
    }

    /// The pass of single shooting (the only method that has one).
    pub(super) fn pass(&self) -> Pass<'_, ErasedOcp> {
        let Method::SingleShooting(integrator) = self.transcription.method else {
            unreachable!("only single shooting integrates along the whole grid")
        };
        Pass {
            problem: &self.problem,
            grid: &self.grid,
            layout: &self.layout,
            integrator,
        }
    }

    /// The node states s_0 … s_N of the single-shooting pass at `x`.
    pub(super) fn node_states<D: Scalar>(&self, x: &[D]) -> EvalResult<Vec<Vec<D>>> {
        let intervals = self.intervals_at(x)?;
        Ok(self.pass().states_of(x, &intervals))
    }

    /// Checks that every element fits the problem's [`Ocp::MAX_ELEMENT_VARS`].
    fn check_element_sizes(&self) -> Result<(), OcpError> {
        let largest = if self.layout.node_states {
            (0..self.num_blocks())
                .map(|k| self.block(k).vars.len())
                .chain([self.terminal_vars().len()])
                .max()
        } else {
            let pass = self.pass();
            pass.elements()
                .into_iter()
                .map(|e| pass.element_inputs(e).len())
                .max()
        }
        .unwrap_or(0);
        let max = self.problem.max_element_vars();
        if largest > max {
            return Err(OcpError::Transcription(
                self.problem.name(),
                format!(
                    "its largest element has {largest} variables, more than the problem's \
                     MAX_ELEMENT_VARS = {max}"
                ),
            ));
        }
        Ok(())
    }
}

impl Model for OcpModel {
    const MAX_ELEMENT_VARS: usize = usize::MAX;
    fn name(&self) -> String {
        format!("{} ({})", self.problem.name(), self.transcription)
    }
    fn num_variables(&self) -> usize {
        self.layout.num_variables()
    }
    fn num_constraints(&self) -> usize {
        self.layout.num_constraints()
    }
    fn variable_bounds(&self) -> Bounds {
        super::bounds::variables(&self.problem, &self.layout)
    }
    fn constraint_bounds(&self) -> Bounds {
        super::bounds::constraints(&self.problem, &self.layout)
    }
    fn start(&self) -> Vec<f64> {
        self.start.clone()
    }
    fn variable_names(&self) -> Vec<String> {
        super::bounds::variable_names(&self.problem, &self.layout)
    }
    fn constraint_names(&self) -> Vec<String> {
        super::bounds::constraint_names(&self.problem, &self.layout)
    }
    fn objective<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
        let intervals = self.intervals_at(x)?;
        let mut f = D::from(0.0);
        for out in &intervals {
            f += out[out.len() - 1];
        }
        if !self.layout.node_states {
            return Ok(f + self.pass().terminal(x, &intervals));
        }
        let v: Vec<D> = self.terminal_vars().iter().map(|&j| x[j]).collect();
        Ok(f + elements::terminal(&self.problem, &v))
    }
    fn constraints<D: Scalar>(&self, x: &[D], g: &mut [D]) -> EvalResult<()> {
        let l = &self.layout;
        let intervals = self.intervals_at(x)?;
        if !l.node_states {
            return self.pass().constraints(x, &intervals, g);
        }
        let shooting = self.radau.is_none();
        for (i, out) in intervals.iter().enumerate() {
            let next = l.state(i + 1);
            for (r, row) in l.dynamics(i).enumerate() {
                g[row] = if shooting {
                    out[r] - x[next.start + r]
                } else {
                    out[r]
                };
            }
        }
        let n_interval_blocks = if shooting {
            2 * l.intervals
        } else {
            l.intervals
        };
        for k in n_interval_blocks..self.num_blocks() {
            let block = self.block(k);
            let v: Vec<D> = block.vars.iter().map(|&j| x[j]).collect();
            self.constraint_block(k, &v, &mut g[block.rows])?;
        }
        Ok(())
    }
    /// Element structure for multiple shooting and collocation; none for single shooting,
    /// whose derivatives [`CondensedNlp`](super::CondensedNlp) condenses.
    fn structure(&self) -> Option<Structure> {
        if !self.layout.node_states {
            return None;
        }
        Some(Structure {
            objective_terms: vec![self.terminal_vars()],
            constraint_blocks: (0..self.num_blocks()).map(|k| self.block(k)).collect(),
        })
    }
    /// The terminal cost; without structure (single shooting) the whole objective.
    fn objective_term<D: Scalar>(&self, _k: usize, x: &[D]) -> EvalResult<D> {
        if !self.layout.node_states {
            return self.objective(x);
        }
        Ok(elements::terminal(&self.problem, x))
    }
    /// Block k; without structure (single shooting) all the constraints.
    fn constraint_block<D: Scalar>(&self, k: usize, x: &[D], g: &mut [D]) -> EvalResult<()> {
        if !self.layout.node_states {
            return self.constraints(x, g);
        }
        match self.block_kind(k) {
            BlockKind::Interval(i) => self.interval(i, x, g)?,
            BlockKind::Join(_) => {
                for (gi, xi) in g.iter_mut().zip(x) {
                    *gi = -*xi;
                }
            }
            BlockKind::Path(i) => elements::path_node(&self.problem, &self.grid, i, x, g),
            BlockKind::Boundary => elements::boundary(&self.problem, x, g),
        }
        Ok(())
    }
}
