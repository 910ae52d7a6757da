//! The QP's Hessian B: the exact Lagrangian Hessian made positive definite ([`Convexifier`],
//! `hessian_approximation=exact`), the dense damped BFGS matrix ([`DampedBfgs`],
//! `hessian_approximation=bfgs`) or its limited-memory form, lifted into the QP
//! ([`LimitedBfgs`], `hessian_approximation=limited-memory`).

use super::bfgs::{self, DampedBfgs};
use super::convexify::{Active, Convexifier, Weights};
use super::lbfgs::{Lifting, LimitedBfgs};
use super::point::{Duals, Point, add_jacobian_transpose_times, jacobian_times, max_abs};
use super::qp::QpSolution;
use crate::nlp::{Bounds, Nlp};
use crate::solve::{HessianApproximation, Settings, SolveError};

/// What enters B's active-set term ([`Convexifier`]): rows and bounds.
pub(super) struct ActiveSet {
    rows: Vec<bool>,
    bounds: Vec<bool>,
}

impl ActiveSet {
    /// At the start: the equalities and every inequality and bound that is on its bound.
    pub fn initial(p: &Point, cb: &Bounds, xb: &Bounds) -> Self {
        let all = Self {
            rows: vec![true; p.c.len()],
            bounds: vec![true; p.x.len()],
        };
        all.at(p, cb, xb)
    }

    /// The part of this prediction that holds at `p`: the equalities, and the inequalities
    /// and bounds that are on their bound there. (On a row or bound merely near its bound the
    /// term ρ(J_i d)² or ρ d_j² would hold the step back from reaching it.)
    pub fn at(&self, p: &Point, cb: &Bounds, xb: &Bounds) -> Self {
        let on_either = |v: f64, lo: f64, up: f64| on(v, lo) || on(v, up);
        Self {
            rows: (0..p.c.len())
                .map(|i| {
                    let (lo, up) = (cb.lower[i], cb.upper[i]);
                    lo == up || self.rows[i] && on_either(p.c[i], lo, up)
                })
                .collect(),
            bounds: (0..p.x.len())
                .map(|j| self.bounds[j] && on_either(p.x[j], xb.lower[j], xb.upper[j]))
                .collect(),
        }
    }

    /// What the QP just solved has active: the equalities and every row or bound with a
    /// non-zero multiplier.
    pub fn of(solution: &QpSolution, cb: &Bounds) -> Self {
        let z = |j: usize| solution.z_lower[j].max(solution.z_upper[j]);
        let scale = max_abs(&solution.lambda)
            .max(max_abs(&solution.z_lower))
            .max(max_abs(&solution.z_upper))
            .max(1.0);
        Self {
            rows: solution
                .lambda
                .iter()
                .zip(cb.lower.iter().zip(&cb.upper))
                .map(|(&l, (&lo, &up))| lo == up || l.abs() > 1e-8 * scale)
                .collect(),
            bounds: (0..solution.step.len())
                .map(|j| z(j) > 1e-8 * scale)
                .collect(),
        }
    }

    /// This set without the rows that cannot carry the active-set term
    /// ([`Convexifier::penalised`]); `None` keeps every row.
    pub fn restricted_to(mut self, penalised: Option<&[bool]>) -> Self {
        if let Some(penalised) = penalised {
            for (a, &p) in self.rows.iter_mut().zip(penalised) {
                *a &= p;
            }
        }
        self
    }

    pub fn view(&self) -> Active<'_> {
        Active {
            rows: &self.rows,
            bounds: &self.bounds,
        }
    }
}

/// `equalities(cb)[i]`: row i is an equality (c_L = c_U).
fn equalities(cb: &Bounds) -> Vec<bool> {
    cb.lower
        .iter()
        .zip(&cb.upper)
        .map(|(lo, up)| lo == up)
        .collect()
}

/// Whether `v` lies on the bound `b` (to the QP solver's accuracy).
fn on(v: f64, b: f64) -> bool {
    b.is_finite() && (v - b).abs() <= 1e-8 * b.abs().max(1.0)
}

/// The multipliers of the unmodified QP from those of the one with the active-set term ρ
/// ([`Convexifier`]) at `p`: λ_i = λ̃_i + ρ (J d)_i, and z_U,j − z_L,j = z̃_U,j − z̃_L,j + ρ d_j
/// on the side whose bound x + d is at. Only for the rows and bounds active at the QP's
/// solution: on the others the term is plain convexification, and ρ (J d)_i would put a
/// multiplier on an inactive constraint (ρ may be large, and J d is never exactly 0).
pub(super) fn recover_multipliers(
    nlp: &dyn Nlp,
    p: &Point,
    active: &ActiveSet,
    rho: Weights,
    solution: &mut QpSolution,
) {
    if rho == Weights::default() {
        return;
    }
    let info = nlp.info();
    let (cb, xb) = (&info.constraint_bounds, &info.variable_bounds);
    let jd = jacobian_times(nlp, &p.jac, &solution.step);
    for (i, &a) in active.rows.iter().enumerate() {
        let next = p.c[i] + jd[i];
        if a && (on(next, cb.lower[i]) || on(next, cb.upper[i])) {
            solution.lambda[i] += rho.on_row(cb.lower[i] == cb.upper[i]) * jd[i];
        }
    }
    for (j, &a) in active.bounds.iter().enumerate() {
        let (d, next) = (solution.step[j], p.x[j] + solution.step[j]);
        if a && on(next, xb.upper[j]) {
            solution.z_upper[j] += rho.others * d;
        } else if a && on(next, xb.lower[j]) {
            solution.z_lower[j] -= rho.others * d;
        }
    }
}

/// B for one QP: its values on the model's pattern, what to add to its diagonal, the
/// inertia shift δ and the active-set weight ρ that made it.
pub(super) struct Made<'a> {
    pub values: &'a [f64],
    pub diagonal: &'a [f64],
    pub delta: f64,
    pub rho: Weights,
    /// A QP solver failing on B may be failing on its conditioning
    /// ([`Convexified::shifted_beside_large_penalty`](super::convexify::Convexified)).
    pub shifted_beside_large_penalty: bool,
}

/// Why no B could be made.
pub(super) enum NotMade {
    /// The model's Hessian failed to evaluate.
    Evaluation,
    /// The exact Hessian could not be made positive definite.
    NotConvexifiable,
}

/// The Hessian model of the QPs.
pub(super) enum HessianModel {
    Exact {
        convexifier: Box<Convexifier>,
        hessian: Vec<f64>,
    },
    Bfgs {
        bfgs: DampedBfgs,
        zeros: Vec<f64>,
    },
    LimitedMemory {
        bfgs: LimitedBfgs,
        zeros: Vec<f64>,
    },
}

impl HessianModel {
    /// The model `s.hessian_approximation` asks for.
    pub fn new(nlp: &dyn Nlp, s: &Settings) -> Result<Self, SolveError> {
        let info = nlp.info();
        let n = info.n();
        match s.hessian_approximation {
            HessianApproximation::Exact => {
                let (jac, hess) = (nlp.jacobian_pattern(), nlp.hessian_pattern());
                Ok(Self::Exact {
                    convexifier: Box::new(Convexifier::new(
                        n,
                        (hess.rows(), hess.cols()),
                        (jac.rows(), jac.cols()),
                        &equalities(&info.constraint_bounds),
                        s.linear_solver_order.into(),
                    )?),
                    hessian: vec![0.0; hess.nnz()],
                })
            }
            HessianApproximation::Bfgs if n <= bfgs::MAX_VARIABLES => Ok(Self::Bfgs {
                bfgs: DampedBfgs::new(n),
                zeros: vec![0.0; n],
            }),
            HessianApproximation::Bfgs => Err(SolveError::Problem(format!(
                "hessian_approximation=bfgs keeps a dense n × n matrix: n = {n} is above its \
                 limit of {}; use hessian_approximation=exact",
                bfgs::MAX_VARIABLES
            ))),
            HessianApproximation::LimitedMemory => Ok(Self::LimitedMemory {
                bfgs: LimitedBfgs::new(n, s.limited_memory_max_history),
                zeros: vec![0.0; n],
            }),
        }
    }

    /// The lower-triangle pattern of B (empty for the lifted limited-memory B).
    pub fn pattern(&self) -> (&[usize], &[usize]) {
        match self {
            Self::Exact { convexifier, .. } => convexifier.pattern(),
            Self::Bfgs { bfgs, .. } => bfgs.pattern(),
            Self::LimitedMemory { .. } => (&[], &[]),
        }
    }

    /// The rows that can carry the exact model's active-set term (`None`: every row).
    pub fn penalised_rows(&self) -> Option<&[bool]> {
        match self {
            Self::Exact { convexifier, .. } => Some(convexifier.penalised()),
            _ => None,
        }
    }

    /// The width of the limited-memory lifting, if B is lifted.
    pub fn lifting_width(&self) -> Option<usize> {
        match self {
            Self::LimitedMemory { bfgs, .. } => Some(bfgs.width()),
            _ => None,
        }
    }

    /// The limited-memory B's lifting ([`LimitedBfgs::lifting`]), if B is lifted.
    pub fn lifting(&self) -> Option<Lifting> {
        match self {
            Self::LimitedMemory { bfgs, .. } => Some(bfgs.lifting()),
            _ => None,
        }
    }

    /// Evaluates the Lagrangian Hessian at `p` with multipliers `duals`, for the exact model.
    pub fn evaluate(&mut self, nlp: &dyn Nlp, p: &Point, duals: &Duals) -> Result<(), NotMade> {
        if let Self::Exact { hessian, .. } = self {
            nlp.hessian(&p.x, 1.0, &duals.lambda, hessian)
                .map_err(|_| NotMade::Evaluation)?;
        }
        Ok(())
    }

    /// The exact model's ∇²L from the last [`evaluate`](Self::evaluate) on B's pattern,
    /// unconvexified ([`Convexifier::unmodified`]); `None` for the quasi-Newton models.
    pub fn unmodified(&mut self) -> Option<&[f64]> {
        match self {
            Self::Exact {
                convexifier,
                hessian,
            } => Some(convexifier.unmodified(hessian)),
            Self::Bfgs { .. } | Self::LimitedMemory { .. } => None,
        }
    }

    /// B at `p` from the last [`evaluate`](Self::evaluate); the exact model adds its
    /// active-set term on `active`.
    pub fn make(
        &mut self,
        p: &Point,
        active: &ActiveSet,
        s: &Settings,
    ) -> Result<Made<'_>, NotMade> {
        match self {
            Self::Exact {
                convexifier,
                hessian,
            } => {
                let b = convexifier
                    .convexify(hessian, &p.jac, active.view(), s)
                    .map_err(|_| NotMade::NotConvexifiable)?;
                Ok(Made {
                    values: b.values,
                    diagonal: b.diagonal,
                    delta: b.delta,
                    rho: b.rho,
                    shifted_beside_large_penalty: b.shifted_beside_large_penalty,
                })
            }
            Self::Bfgs { bfgs, zeros } => Ok(Made {
                values: bfgs.values(),
                diagonal: zeros,
                delta: 0.0,
                rho: Weights::default(),
                shifted_beside_large_penalty: false,
            }),
            Self::LimitedMemory { zeros, .. } => Ok(Made {
                values: &[],
                diagonal: zeros,
                delta: 0.0,
                rho: Weights::default(),
                shifted_beside_large_penalty: false,
            }),
        }
    }

    /// Whether the exact model's shift stage keeps the moderate active-set weight
    /// ([`Convexifier::moderate_shifted_penalty`]).
    pub fn moderate_shifted_penalty(&mut self, moderate: bool) {
        if let Self::Exact { convexifier, .. } = self {
            convexifier.moderate_shifted_penalty(moderate);
        }
    }

    /// After the step from `old` to `new` with the new multipliers λ: the BFGS update with
    /// s = x₊ − x and y = ∇ₓL(x₊, λ) − ∇ₓL(x, λ) (the bound terms cancel).
    pub fn after_step(&mut self, nlp: &dyn Nlp, old: &Point, new: &Point, lambda: &[f64]) {
        if matches!(self, Self::Exact { .. }) {
            return;
        }
        let s: Vec<f64> = new.x.iter().zip(&old.x).map(|(a, b)| a - b).collect();
        let mut y: Vec<f64> = new.grad.iter().zip(&old.grad).map(|(a, b)| a - b).collect();
        add_jacobian_transpose_times(nlp, &new.jac, lambda, &mut y);
        let minus: Vec<f64> = lambda.iter().map(|l| -l).collect();
        add_jacobian_transpose_times(nlp, &old.jac, &minus, &mut y);
        match self {
            Self::Bfgs { bfgs, .. } => bfgs.update(&s, &y),
            Self::LimitedMemory { bfgs, .. } => bfgs.update(&s, &y),
            Self::Exact { .. } => {}
        }
    }
}
