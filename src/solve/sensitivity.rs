//! Parametric sensitivity of an optimum (Fiacco 1976; the sIPOPT form of Pirnay,
//! López-Negrete & Biegler, *Math. Prog. Comp.* 4, 2012): how the solution x*(p), its
//! multipliers and the optimal value f*(p) move with parameters p the problem's functions
//! depend on.
//!
//! **Parameters are variables fixed by equal bounds**, as sIPOPT and AMPL have them: a model
//! declares p once, as variables with x_L = x_U = p, and its functions are written in them
//! like in any variable. Solvers take fixed variables out of the problem (IPOPT's
//! `make_parameter`), so a parametric model solves as the problem at p, and the exact first
//! and second derivatives in p come from the same AD as those in x: the parameter columns of
//! the constraint Jacobian are ∂c/∂p, and the parameter rows of the Lagrangian Hessian
//! ∂(∇ₓL)/∂p. An [`Ocp`](crate::ocp::Ocp)'s static parameters with equal bounds are fixed
//! parameters in this sense, for every transcription. **Or a parameter is the value b of an
//! equality row** c_i(x) = b ([`Parameter::RowValue`]), as sIPOPT's `sens_init_constr` rows
//! x_p − p₀ = 0 are: its right-hand side in the system below is e_i in the row's place, and
//! df*/db = −λ_i.
//!
//! At a KKT point with the active set A (the equality rows and the inequality sides and
//! variable bounds that hold with a positive multiplier), differentiating the stationarity
//! ∇ₓL − z_L + z_U = 0 and the active constraints in p_k gives, on the free variables F (not
//! parameters, not on an active bound),
//!
//! ```text
//! [ H_FF  J_AFᵀ ] [ ∂x_F/∂p_k ]     [ H_F,p_k ]
//! [ J_AF  0     ] [ ∂λ_A/∂p_k ] = − [ J_A,p_k ]
//! ```
//!
//! (H = ∇²ₓₓL, J = ∂c/∂x), one factorisation for all parameters and one solve per
//! parameter; the variables on active bounds stay there, and their bound multipliers'
//! derivatives follow from their own stationarity rows. The optimal value's gradient is the
//! Lagrangian's partial derivative, df*/dp_k = ∂L/∂p_k = ∂f/∂p_k + λᵀ∂c/∂p_k (the envelope
//! theorem), and its Hessian d²f*/dp_k dp_l = (H ∂x/∂p_l + Jᵀ ∂λ/∂p_l)_{p_k} with ∂p/∂p_l =
//! e_l.
//!
//! **Assumptions** (Fiacco's theorem): the linear independence of the active constraints'
//! gradients (LICQ), strict complementarity and second-order sufficiency. Where they fail the
//! optimum need not be differentiable in p, and this module says so instead of returning a
//! number: a bound or row at its bound with a zero multiplier is weakly active
//! ([`SensitivityError::WeaklyActive`]), and a KKT matrix without the inertia (|F|, |A|, 0)
//! has dependent active gradients or a reduced Hessian that is not positive definite
//! ([`SensitivityError::Inertia`]).

use super::{Solution, Status};
use crate::ad::EvalError;
use crate::linsol::{
    Inertia, LinsolError, MultifrontalLdlt, MultifrontalOptions, SymmetricPattern, SymmetricSolver,
    refine_from, symmetric_matvec,
};
use crate::nlp::Nlp;
use thiserror::Error;

/// The test of strict complementarity on a bound or a row side at a solution, with its slack
/// relative to max(1, |bound|) and its multiplier relative to max(1, the largest entry of ∇f
/// and of the multipliers). At a KKT point slack × multiplier ≈ μ, the final barrier
/// parameter of an interior-point solve (0 for an active-set one): a strictly complementary
/// pair has one of the two near 1 and the other near μ, a weakly active one (at its bound
/// with a zero multiplier) both near √μ, or both 0. Weakly active: both below [`NEAR_ZERO`]
/// with the smaller at least [`COMPARABLE`] times the larger, or both below [`ZERO`].
fn weakly_active((slack, multiplier): (f64, f64)) -> bool {
    let (low, high) = (slack.min(multiplier), slack.max(multiplier));
    high <= ZERO || (high <= NEAR_ZERO && low >= COMPARABLE * high)
}

/// See [`weakly_active`]: √μ at IPOPT's μ_min 10⁻¹¹ is 3·10⁻⁶, at μ = 10⁻⁷ (an
/// acceptable solve) 3·10⁻⁴.
pub const NEAR_ZERO: f64 = 1e-3;
/// See [`weakly_active`]: at the corner of `tests/solver/sensitivity.rs` (a bound with a zero
/// multiplier) the interior-point solution has slack 4·10⁻⁶ and multiplier 8·10⁻⁶; a gait's
/// force bound held by a multiplier of 4·10⁻⁵ has slack 7·10⁻⁷ at `tol` = 10⁻⁸ (a factor 57)
/// and 2·10⁻⁷ at 10⁻¹⁰.
pub const COMPARABLE: f64 = 0.1;
/// See [`weakly_active`]: a pair this small is at its bound without a multiplier whatever
/// their ratio (an active-set solution's exact zeros, up to rounding).
pub const ZERO: f64 = 1e-12;
/// Pivots below this, relative to max(1, the KKT matrix's largest entry), count as zero
/// eigenvalues: a dependent active row leaves a pivot at rounding level, ~10⁻¹⁶ of the
/// entries. The factorisation pivots (`linsol`'s multifrontal LDLᵀ with threshold 1×1 and
/// 2×2 pivots), so the matrix is factorised as it is, without a regularisation that would
/// hide its singularity.
const ZERO_PIVOT: f64 = 1e-12;
/// The pivot threshold of the factorisation (IPOPT's largest, `ma27_pivtolmax`): accuracy
/// matters more here than in an interior-point iteration.
const PIVOT_THRESHOLD: f64 = 1e-4;
/// Refinement steps against the exact KKT matrix, and the residual ratio that ends them.
const REFINEMENT_STEPS: usize = 10;
const REFINEMENT_TOLERANCE: f64 = 1e-15;
/// The residual ratio above which the refined solve counts as failed (a singular KKT matrix
/// whose regularised factor hid it).
const SOLVE_ACCURACY: f64 = 1e-9;

/// A parameter of an optimum.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Parameter {
    /// The variable with this index, fixed by equal bounds x_L = x_U = p.
    Variable(usize),
    /// The value b of the equality row with this index, c_i(x) = b (c_L = c_U = b).
    RowValue(usize),
}

/// The derivatives of an optimum in its parameters; index k runs over the parameters in the
/// order they were given.
#[derive(Debug, Clone, PartialEq)]
pub struct Sensitivity {
    /// The parameters.
    pub parameters: Vec<Parameter>,
    /// Their names (the variables' or the rows').
    pub names: Vec<String>,
    /// df*/dp_k.
    pub objective: Vec<f64>,
    /// d²f*/dp_k dp_l (symmetric up to rounding).
    pub objective_hessian: Vec<Vec<f64>>,
    /// dx*/dp_k (length n; at a parameter variable 1 for itself, 0 for the others).
    pub x: Vec<Vec<f64>>,
    /// dλ*/dp_k (length m).
    pub lambda: Vec<Vec<f64>>,
    /// dz_L*/dp_k and dz_U*/dp_k (length n; 0 at the parameters, whose bound multipliers
    /// are df*/dp rather than sensitivities).
    pub z_lower: Vec<Vec<f64>>,
    /// See [`Sensitivity::z_lower`].
    pub z_upper: Vec<Vec<f64>>,
}

impl Sensitivity {
    /// The first-order estimate x* + Σ_k (dx*/dp_k) Δp_k of the solution at p + Δp.
    pub fn estimate(&self, x: &[f64], delta: &[f64]) -> Vec<f64> {
        first_order(x, &self.x, delta)
    }
}

/// v + Σ_k (dv/dp_k) Δp_k for the value `v` at the optimum, its derivatives `derivatives`
/// (one vector per parameter) and the parameters' changes `delta`: the first-order estimate
/// of x, λ or z at p + Δp.
pub fn first_order(v: &[f64], derivatives: &[Vec<f64>], delta: &[f64]) -> Vec<f64> {
    let mut estimate = v.to_vec();
    for (dv, &dp) in derivatives.iter().zip(delta) {
        for (e, d) in estimate.iter_mut().zip(dv) {
            *e += d * dp;
        }
    }
    estimate
}

/// Why no sensitivity was computed.
#[derive(Debug, Error)]
pub enum SensitivityError {
    /// A parameter is not a fixed variable or an equality row.
    #[error(
        "'{name}' is not a parameter: a parameter is a variable fixed by equal bounds \
         (x_L = x_U) or the value of an equality row, and its bounds are [{lower}, {upper}]"
    )]
    NotFixed {
        /// The variable's name.
        name: String,
        /// Its bounds.
        lower: f64,
        /// See `lower`.
        upper: f64,
    },
    /// A parameter index is not a variable (or row) of the problem, or appears twice.
    #[error(
        "parameter {parameter:?} is not a variable or row of the problem (n = {n}, m = {m}) \
         or is repeated"
    )]
    BadIndex {
        /// The parameter.
        parameter: Parameter,
        /// The number of variables.
        n: usize,
        /// The number of rows.
        m: usize,
    },
    /// The solve did not end at an optimum.
    #[error("the solve ended '{0:?}', not at an optimum: sensitivities need a KKT point")]
    NotSolved(Status),
    /// Strict complementarity fails: the optimum need not be differentiable in p.
    #[error(
        "strict complementarity fails at the solution: {what} is at its bound (slack \
         {slack:e}) with a zero multiplier ({multiplier:e}), so the active set may change \
         with any change of the parameters and the optimum need not be differentiable there"
    )]
    WeaklyActive {
        /// The bound or row, by name.
        what: String,
        /// Its slack.
        slack: f64,
        /// Its multiplier.
        multiplier: f64,
    },
    /// The KKT matrix on the active set has the wrong inertia.
    #[error(
        "the KKT matrix on the active set has inertia (+{}, -{}, 0×{}) where (+{free}, \
         -{active}, 0×0) is needed: {}",
        inertia.positive,
        inertia.negative,
        inertia.zero,
        inertia_reason(inertia, *free, *active)
    )]
    Inertia {
        /// The inertia found.
        inertia: Inertia,
        /// The free variables |F|.
        free: usize,
        /// The active constraints |A|.
        active: usize,
    },
    /// The model could not be evaluated at the solution.
    #[error("evaluation at the solution: {0}")]
    Evaluation(#[from] EvalError),
    /// The linear solver failed.
    #[error(transparent)]
    Linsol(#[from] LinsolError),
}

fn inertia_reason(inertia: &Inertia, free: usize, active: usize) -> &'static str {
    if inertia.zero > 0 || inertia.negative < active {
        "the active constraints' gradients are linearly dependent (LICQ fails) or the reduced \
         Hessian is singular"
    } else if inertia.negative > active || inertia.positive < free {
        "the reduced Hessian is not positive definite (second-order sufficiency fails)"
    } else {
        "the matrix is singular"
    }
}

/// df*/dp_k = ∂L/∂p_k at the optimum `solution` alone, from its multipliers (the envelope
/// theorem), without the KKT factorisation of [`sensitivity`]. The first derivatives of the
/// optimal value need less than the solution's: they hold where a bound is weakly active
/// (strict complementarity fails, and f* may lose its second derivative there but keeps its
/// first), provided the multipliers are unique — LICQ, which this function does not check
/// ([`sensitivity`] does).
pub fn objective_derivatives(
    nlp: &dyn Nlp,
    solution: &Solution,
    parameters: &[Parameter],
) -> Result<Vec<f64>, SensitivityError> {
    if !solution.status.is_success() {
        return Err(SensitivityError::NotSolved(solution.status));
    }
    check_parameters(nlp, parameters)?;
    let mut gradient = vec![0.0; nlp.info().n()];
    nlp.gradient(&solution.x, &mut gradient)?;
    let mut jacobian = vec![0.0; nlp.jacobian_pattern().nnz()];
    nlp.jacobian(&solution.x, &mut jacobian)?;
    Ok(lagrangian_gradient(
        nlp, solution, gradient, &jacobian, parameters,
    ))
}

/// The derivatives of the optimum `solution` of `nlp` in `parameters` (fixed variables or
/// the values of equality rows). `nlp` is the problem as solved, parameter variables
/// included, with exact derivatives.
pub fn sensitivity(
    nlp: &dyn Nlp,
    solution: &Solution,
    parameters: &[Parameter],
) -> Result<Sensitivity, SensitivityError> {
    if !solution.status.is_success() {
        return Err(SensitivityError::NotSolved(solution.status));
    }
    let info = nlp.info();
    check_parameters(nlp, parameters)?;
    let variables: Vec<usize> = parameters
        .iter()
        .filter_map(|p| match p {
            Parameter::Variable(j) => Some(*j),
            Parameter::RowValue(_) => None,
        })
        .collect();
    let x = &solution.x;
    let mut gradient = vec![0.0; info.n()];
    nlp.gradient(x, &mut gradient)?;
    let active = ActiveSet::at(nlp, solution, &gradient, &variables)?;
    let mut jacobian = vec![0.0; nlp.jacobian_pattern().nnz()];
    nlp.jacobian(x, &mut jacobian)?;
    let mut hessian = vec![0.0; nlp.hessian_pattern().nnz()];
    nlp.hessian(x, 1.0, &solution.lambda, &mut hessian)?;
    let mut kkt = Kkt::new(nlp, &active, &jacobian, &hessian);
    kkt.factor()?;
    let hp = nlp.hessian_pattern();
    let hessian_pattern = SymmetricPattern::new(info.n(), hp.rows().to_vec(), hp.cols().to_vec());
    let mut out = Sensitivity {
        parameters: parameters.to_vec(),
        names: parameters
            .iter()
            .map(|p| match *p {
                Parameter::Variable(j) => info.variable_names[j].clone(),
                Parameter::RowValue(i) => info.constraint_names[i].clone(),
            })
            .collect(),
        objective: lagrangian_gradient(nlp, solution, gradient, &jacobian, parameters),
        objective_hessian: Vec::new(),
        x: Vec::new(),
        lambda: Vec::new(),
        z_lower: Vec::new(),
        z_upper: Vec::new(),
    };
    for &parameter in parameters {
        let (dx, dlambda) = kkt.solve(parameter, &jacobian, &hessian)?;
        let stationarity =
            stationarity_change(nlp, (&hessian_pattern, &hessian), &jacobian, &dx, &dlambda);
        let (dz_lower, dz_upper) = bound_multiplier_changes(&active, solution, &stationarity);
        // d(∂L/∂p_k)/dp_l: the parameter variable's stationarity row, or −dλ_i for a row.
        out.objective_hessian.push(
            parameters
                .iter()
                .map(|p| match *p {
                    Parameter::Variable(j) => stationarity[j],
                    Parameter::RowValue(i) => -dlambda[i],
                })
                .collect(),
        );
        out.x.push(dx);
        out.lambda.push(dlambda);
        out.z_lower.push(dz_lower);
        out.z_upper.push(dz_upper);
    }
    // Column l holds d(∂L/∂p_k)/dp_l for every k; entry [k][l] is its k-th.
    let columns = std::mem::take(&mut out.objective_hessian);
    out.objective_hessian = (0..parameters.len())
        .map(|k| columns.iter().map(|column| column[k]).collect())
        .collect();
    Ok(out)
}

/// d z_L/dp and d z_U/dp from the change of the stationarity rows (H dx + Jᵀ dλ), which
/// the bound multipliers of the variables held at a bound must cancel: at a lower bound
/// dz_L = its row, at an upper bound dz_U = −its row (a fixed variable that is not a
/// parameter takes it on the side whose multiplier is the larger).
fn bound_multiplier_changes(
    active: &ActiveSet,
    solution: &Solution,
    stationarity: &[f64],
) -> (Vec<f64>, Vec<f64>) {
    let n = stationarity.len();
    let (mut dz_lower, mut dz_upper) = (vec![0.0; n], vec![0.0; n]);
    for (j, side) in active.bounds.iter().enumerate() {
        let lower = match side {
            Some(Side::Fixed) => solution.z_lower[j] >= solution.z_upper[j],
            Some(side) => *side == Side::Lower,
            None => continue,
        };
        if lower {
            dz_lower[j] = stationarity[j];
        } else {
            dz_upper[j] = -stationarity[j];
        }
    }
    (dz_lower, dz_upper)
}

/// Every parameter distinct, and a variable fixed by equal bounds or an equality row.
fn check_parameters(nlp: &dyn Nlp, parameters: &[Parameter]) -> Result<(), SensitivityError> {
    let info = nlp.info();
    let (n, m) = (info.n(), info.m());
    for (k, &parameter) in parameters.iter().enumerate() {
        let (bounds, names, index, count) = match parameter {
            Parameter::Variable(j) => (&info.variable_bounds, &info.variable_names, j, n),
            Parameter::RowValue(i) => (&info.constraint_bounds, &info.constraint_names, i, m),
        };
        if index >= count || parameters[..k].contains(&parameter) {
            return Err(SensitivityError::BadIndex { parameter, n, m });
        }
        if bounds.lower[index] != bounds.upper[index] {
            return Err(SensitivityError::NotFixed {
                name: names[index].clone(),
                lower: bounds.lower[index],
                upper: bounds.upper[index],
            });
        }
    }
    Ok(())
}

/// The side of a bound or an inequality row that is active, or a variable fixed by equal
/// bounds that is not a parameter (an OCP's initial state, say).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Side {
    Lower,
    Upper,
    Fixed,
}

impl Side {
    fn name(self) -> &'static str {
        match self {
            Side::Lower => "lower",
            Side::Upper => "upper",
            Side::Fixed => "fixed",
        }
    }
}

/// The active set read from a solution: for each variable, the bound it is held at (none for
/// the parameters, which are not variables of the sensitivity system), and for each row
/// whether it is active (the equalities always).
struct ActiveSet {
    bounds: Vec<Option<Side>>,
    rows: Vec<bool>,
    parameter: Vec<bool>,
}

impl ActiveSet {
    fn at(
        nlp: &dyn Nlp,
        solution: &Solution,
        gradient: &[f64],
        parameters: &[usize],
    ) -> Result<Self, SensitivityError> {
        let info = nlp.info();
        let (xb, cb) = (&info.variable_bounds, &info.constraint_bounds);
        let mut parameter = vec![false; info.n()];
        for &j in parameters {
            parameter[j] = true;
        }
        let largest = gradient
            .iter()
            .chain(&solution.lambda)
            .chain(&solution.z_lower)
            .chain(&solution.z_upper)
            .fold(1.0f64, |a, v| a.max(v.abs()));
        let classify = |what: &dyn Fn() -> String,
                        value: f64,
                        bounds: (f64, f64),
                        multipliers: (f64, f64)|
         -> Result<Option<Side>, SensitivityError> {
            let mut held = None;
            for (side, bound, multiplier) in [
                (Side::Lower, bounds.0, multipliers.0),
                (Side::Upper, bounds.1, multipliers.1),
            ] {
                if !bound.is_finite() {
                    continue;
                }
                let slack = (value - bound).abs();
                let relative = (slack / bound.abs().max(1.0), multiplier.max(0.0) / largest);
                if weakly_active(relative) {
                    return Err(SensitivityError::WeaklyActive {
                        what: format!("{} ({} bound {bound})", what(), side.name()),
                        slack,
                        multiplier,
                    });
                }
                if relative.0 < relative.1 {
                    held = Some(side);
                }
            }
            Ok(held)
        };
        let mut bounds = vec![None; info.n()];
        for j in (0..info.n()).filter(|&j| !parameter[j]) {
            if xb.lower[j] == xb.upper[j] {
                bounds[j] = Some(Side::Fixed);
                continue;
            }
            bounds[j] = classify(
                &|| format!("variable '{}'", info.variable_names[j]),
                solution.x[j],
                (xb.lower[j], xb.upper[j]),
                (solution.z_lower[j], solution.z_upper[j]),
            )?;
        }
        let mut rows = vec![false; info.m()];
        for (i, row) in rows.iter_mut().enumerate() {
            let (lo, up) = (cb.lower[i], cb.upper[i]);
            *row = lo == up
                || classify(
                    &|| format!("constraint '{}'", info.constraint_names[i]),
                    solution.constraints[i],
                    (lo, up),
                    ((-solution.lambda[i]).max(0.0), solution.lambda[i].max(0.0)),
                )?
                .is_some();
        }
        Ok(Self {
            bounds,
            rows,
            parameter,
        })
    }

    /// A free variable: not a parameter, not held at a bound.
    fn free(&self, j: usize) -> bool {
        !self.parameter[j] && self.bounds[j].is_none()
    }
}

/// The KKT matrix on the free variables and active rows of `nlp`, factorised once.
struct Kkt<'a> {
    nlp: &'a dyn Nlp,
    /// Position of each variable among the free ones.
    free_position: Vec<Option<usize>>,
    /// Position of each row among the active ones (after the free variables).
    row_position: Vec<Option<usize>>,
    free: usize,
    active: usize,
    pattern: SymmetricPattern,
    values: Vec<f64>,
    solver: MultifrontalLdlt,
}

impl<'a> Kkt<'a> {
    fn new(nlp: &'a dyn Nlp, active: &ActiveSet, jacobian: &[f64], hessian: &[f64]) -> Self {
        let info = nlp.info();
        let (n, m) = (info.n(), info.m());
        let mut free_position = vec![None; n];
        let mut free = 0;
        for (j, position) in free_position.iter_mut().enumerate() {
            if active.free(j) {
                *position = Some(free);
                free += 1;
            }
        }
        let mut row_position = vec![None; m];
        let mut count = 0;
        for (i, position) in row_position.iter_mut().enumerate() {
            if active.rows[i] {
                *position = Some(free + count);
                count += 1;
            }
        }
        let (jp, hp) = (nlp.jacobian_pattern(), nlp.hessian_pattern());
        let (mut rows, mut cols, mut values) = (Vec::new(), Vec::new(), Vec::new());
        for ((&r, &c), &v) in hp.rows().iter().zip(hp.cols()).zip(hessian) {
            if let (Some(a), Some(b)) = (free_position[r], free_position[c]) {
                rows.push(a.max(b));
                cols.push(a.min(b));
                values.push(v);
            }
        }
        for ((&i, &j), &v) in jp.rows().iter().zip(jp.cols()).zip(jacobian) {
            if let (Some(a), Some(b)) = (row_position[i], free_position[j]) {
                rows.push(a);
                cols.push(b);
                values.push(v);
            }
        }
        let dim = free + count;
        rows.extend(0..dim);
        cols.extend(0..dim);
        values.extend(std::iter::repeat_n(0.0, dim));
        Self {
            nlp,
            free_position,
            row_position,
            free,
            active: count,
            pattern: SymmetricPattern::new(dim, rows, cols),
            values,
            solver: MultifrontalLdlt::new(),
        }
    }

    /// Factorises the matrix and checks its inertia.
    fn factor(&mut self) -> Result<(), SensitivityError> {
        let dim = self.free + self.active;
        if dim == 0 {
            return Ok(());
        }
        let scale = self.values.iter().fold(1.0f64, |a, v| a.max(v.abs()));
        self.solver = MultifrontalLdlt::with_options(MultifrontalOptions {
            pivot_tol: PIVOT_THRESHOLD,
            zero_pivot_tol: ZERO_PIVOT * scale,
            ..MultifrontalOptions::default()
        });
        self.solver.analyze(&self.pattern)?;
        let inertia = self.solver.factor(&self.values)?;
        if !inertia.is(self.free, self.active) {
            return Err(SensitivityError::Inertia {
                inertia,
                free: self.free,
                active: self.active,
            });
        }
        Ok(())
    }

    /// −(H_{F,q}; J_{A,q}): the parameter variable q's column of the Hessian on the free
    /// variables and of the Jacobian on the active rows, negated.
    fn variable_rhs(&self, q: usize, jacobian: &[f64], hessian: &[f64], rhs: &mut [f64]) {
        let (jp, hp) = (self.nlp.jacobian_pattern(), self.nlp.hessian_pattern());
        for ((&r, &c), &v) in hp.rows().iter().zip(hp.cols()).zip(hessian) {
            if r == q
                && let Some(a) = self.free_position[c]
            {
                rhs[a] -= v;
            }
            if c == q
                && r != q
                && let Some(a) = self.free_position[r]
            {
                rhs[a] -= v;
            }
        }
        for ((&i, &j), &v) in jp.rows().iter().zip(jp.cols()).zip(jacobian) {
            if j == q
                && let Some(a) = self.row_position[i]
            {
                rhs[a] -= v;
            }
        }
    }

    /// (dx/dp, dλ/dp) for `parameter`.
    fn solve(
        &mut self,
        parameter: Parameter,
        jacobian: &[f64],
        hessian: &[f64],
    ) -> Result<(Vec<f64>, Vec<f64>), SensitivityError> {
        let dim = self.free + self.active;
        let mut rhs = vec![0.0; dim];
        match parameter {
            Parameter::Variable(q) => self.variable_rhs(q, jacobian, hessian, &mut rhs),
            Parameter::RowValue(i) => {
                // The row c_i(x) − b = 0 is active (an equality): d/db moves −1 to the
                // right-hand side as +1.
                let a = self.row_position[i].expect("an equality row is active");
                rhs[a] = 1.0;
            }
        }
        let mut solution = rhs.clone();
        if dim > 0 {
            self.solver.solve(&mut solution)?;
            let refined = refine_from(
                &mut self.solver,
                &self.pattern,
                &self.values,
                &rhs,
                &mut solution,
                REFINEMENT_STEPS,
                REFINEMENT_TOLERANCE,
            )?;
            if refined.ratio > SOLVE_ACCURACY {
                return Err(SensitivityError::Inertia {
                    inertia: Inertia {
                        positive: self.free,
                        negative: self.active,
                        zero: 1,
                    },
                    free: self.free,
                    active: self.active,
                });
            }
        }
        let mut dx = gather(&self.free_position, &solution);
        if let Parameter::Variable(q) = parameter {
            dx[q] = 1.0;
        }
        Ok((dx, gather(&self.row_position, &solution)))
    }
}

/// The entries of `solution` at `positions` (0 where there is none).
fn gather(positions: &[Option<usize>], solution: &[f64]) -> Vec<f64> {
    positions
        .iter()
        .map(|p| p.map_or(0.0, |a| solution[a]))
        .collect()
}

/// The derivative of ∇ₓL along (dx, dλ): H dx + Jᵀ dλ (0 at the free variables; at a
/// variable on an active bound, the change of z_L − z_U; at a parameter, of ∂L/∂p), with H
/// as its pattern and values.
fn stationarity_change(
    nlp: &dyn Nlp,
    (pattern, hessian): (&SymmetricPattern, &[f64]),
    jacobian: &[f64],
    dx: &[f64],
    dlambda: &[f64],
) -> Vec<f64> {
    let mut out = vec![0.0; dx.len()];
    symmetric_matvec(pattern, hessian, dx, &mut out);
    let jp = nlp.jacobian_pattern();
    for ((&i, &j), &v) in jp.rows().iter().zip(jp.cols()).zip(jacobian) {
        out[j] += v * dlambda[i];
    }
    out
}

/// ∂L/∂p_k at the solution: ∂f/∂p_k + λᵀ ∂c/∂p_k for a parameter variable, −λ_i for the
/// value of row i.
fn lagrangian_gradient(
    nlp: &dyn Nlp,
    solution: &Solution,
    mut gradient: Vec<f64>,
    jacobian: &[f64],
    parameters: &[Parameter],
) -> Vec<f64> {
    let jp = nlp.jacobian_pattern();
    for ((&i, &j), &v) in jp.rows().iter().zip(jp.cols()).zip(jacobian) {
        gradient[j] += v * solution.lambda[i];
    }
    parameters
        .iter()
        .map(|p| match *p {
            Parameter::Variable(j) => gradient[j],
            Parameter::RowValue(i) => -solution.lambda[i],
        })
        .collect()
}
