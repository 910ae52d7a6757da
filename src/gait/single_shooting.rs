//! Single shooting, the paper's transcription: the initial state and the force nodes are the
//! variables; one pass over the grid (DOP853 restarted at every grid point, where the force has
//! its kinks) gives the periodicity and leg-length constraints and the cost.

use super::problem::GaitProblem;
use super::trajectory::NodeTrajectory;
use crate::Variables;
use crate::ad::{EvalError, EvalResult, Scalar};
use crate::nlp::{Bounds, Model};
use crate::variables::Layout;

/// The decision variables of the paper: X0, Y0, Ẋ0, Ẏ0, F_0 … F_N.
#[derive(Variables, Debug, Clone)]
pub struct InitialStateAndForces<D> {
    /// X(0).
    #[var(lower = -1.0, upper = 1.0)]
    pub x0: D,
    /// Y(0).
    #[var(lower = 0.1, upper = 1.0, start = 0.95)]
    pub y0: D,
    /// Ẋ(0).
    #[var(lower = -10.0, upper = 10.0)]
    pub vx0: D,
    /// Ẏ(0).
    #[var(lower = -10.0, upper = 10.0)]
    pub vy0: D,
    /// Leg force at the grid points (upper bound set by `fmax`).
    #[var(lower = 0.0, upper = 3.0, start = 1.0)]
    pub force: Vec<D>,
}

/// The single-shooting transcription of a [`GaitProblem`]: rows are periodicity (4), then the
/// leg length at the N + 1 grid points; dense derivatives.
#[derive(Debug, Clone)]
pub struct SingleShooting {
    /// The problem.
    pub problem: GaitProblem,
    layout: Layout,
    initial: Option<Vec<f64>>,
}

impl SingleShooting {
    /// The transcription of `problem` (validated).
    pub fn new(problem: GaitProblem) -> Result<Self, super::GaitError> {
        problem.validate()?;
        let layout = InitialStateAndForces::<f64>::layout_for(&[problem.nodes + 1])?;
        Ok(Self {
            problem,
            layout,
            initial: None,
        })
    }

    /// Starts the solve from `x` (a warm start or another guess) instead of guess 0.
    pub fn with_start(mut self, x: Vec<f64>) -> Result<Self, super::GaitError> {
        self.layout.ensure_len(x.len())?;
        self.initial = Some(x);
        Ok(self)
    }

    /// The variable layout.
    pub fn layout(&self) -> &Layout {
        &self.layout
    }

    /// The single-shooting variables of a node trajectory (its node 0 and forces).
    pub fn from_nodes(t: &NodeTrajectory<f64>) -> InitialStateAndForces<f64> {
        InitialStateAndForces {
            x0: t.x[0],
            y0: t.y[0],
            vx0: t.vx[0],
            vy0: t.vy[0],
            force: t.force.clone(),
        }
    }

    /// Integrates the step: the states at the N + 1 grid points and the cost (1/D)∫.
    pub fn simulate<D: Scalar>(&self, x: &[D]) -> EvalResult<(Vec<[D; 4]>, D)> {
        let v = InitialStateAndForces::unpack(&self.layout, x)
            .map_err(|e| EvalError::new(e.to_string()))?;
        let p = &self.problem;
        let mut states = vec![[v.x0, v.y0, v.vx0, v.vy0]];
        let mut cost = D::from(0.0);
        for i in 0..p.nodes {
            let end = p
                .biped
                .interval(states[i], v.force[i], v.force[i + 1], p.interval())?;
            states.push(end.state);
            cost += end.cost;
        }
        Ok((states, cost * (1.0 / p.step)))
    }
}

impl Model for SingleShooting {
    fn name(&self) -> String {
        format!(
            "gait-{}-{}-single",
            self.problem.leg_kind().name(),
            self.problem.biped.cost.name()
        )
    }
    fn num_variables(&self) -> usize {
        self.layout.len()
    }
    fn num_constraints(&self) -> usize {
        self.problem.nodes + 5
    }
    fn variable_bounds(&self) -> Bounds {
        let mut b = Bounds {
            lower: self.layout.lower_bounds(),
            upper: self.layout.upper_bounds(),
        };
        for u in &mut b.upper[4..] {
            *u = self.problem.fmax;
        }
        b
    }
    fn constraint_bounds(&self) -> Bounds {
        let mut b = Bounds::equal(self.num_constraints(), 0.0);
        for row in 4..self.num_constraints() {
            b.lower[row] = self.problem.lmin;
            b.upper[row] = self.problem.lmax;
        }
        b
    }
    fn start(&self) -> Vec<f64> {
        if let Some(x) = &self.initial {
            return x.clone();
        }
        Self::from_nodes(&super::start::guess(&self.problem, 0)).to_vec()
    }
    fn variable_names(&self) -> Vec<String> {
        self.layout.names()
    }
    fn constraint_names(&self) -> Vec<String> {
        let periodic = ["x", "y", "vx", "vy"].map(|w| format!("periodic_{w}"));
        let lengths = (0..=self.problem.nodes).map(|i| format!("leg_length[{i}]"));
        periodic.into_iter().chain(lengths).collect()
    }
    fn objective<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
        Ok(self.simulate(x)?.1)
    }
    fn constraints<D: Scalar>(&self, x: &[D], g: &mut [D]) -> EvalResult<()> {
        let (states, _) = self.simulate(x)?;
        let (first, last) = (states[0], states[self.problem.nodes]);
        g[0] = last[0] - first[0] - self.problem.step;
        for r in 1..4 {
            g[r] = last[r] - first[r];
        }
        for (gi, s) in g[4..].iter_mut().zip(&states) {
            *gi = (s[0] * s[0] + s[1] * s[1]).sqrt();
        }
        Ok(())
    }
}
