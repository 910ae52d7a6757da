//! Solver settings: IPOPT's option names and defaults, validation, and IPOPT-style
//! `key value` option files.

use super::format::short;
use thiserror::Error;

/// An option name or value is invalid.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SettingsError {
    /// No option has this name.
    #[error("{origin}unknown option '{name}'")]
    Unknown {
        /// Where it came from (file and line), or empty.
        origin: String,
        /// The name.
        name: String,
    },
    /// The value does not parse or is out of range.
    #[error("{origin}invalid value '{value}' for option '{name}': {reason}")]
    Invalid {
        /// Where it came from (file and line), or empty.
        origin: String,
        /// The option.
        name: String,
        /// The value given.
        value: String,
        /// What is wrong.
        reason: String,
    },
    /// The options file cannot be read.
    #[error("cannot read options file '{path}': {reason}")]
    File {
        /// The path.
        path: String,
        /// The I/O error.
        reason: String,
    },
}

/// `Ok` when `value` lies in the declared range `[lo, hi]` (`[..]`: every value of its type);
/// NaN lies in no range.
macro_rules! check_range {
    ($value:expr, [..]) => {
        Ok::<(), String>(())
    };
    ($value:expr, [$lo:expr, $hi:expr]) => {{
        let (v, lo, hi) = ($value, $lo, $hi);
        if lo <= v && v <= hi {
            Ok(())
        } else {
            // Debug: 1e-9 and 1e20 as such, not 0.000000001 and 100000000000000000000.
            Err(format!("must be in [{lo:?}, {hi:?}]"))
        }
    }};
}

/// Declares the settings struct, its defaults, and name-based access, from one table: each
/// option's name, type, IPOPT's default and its range (`[..]` for a choice, whose type knows
/// its values).
macro_rules! settings {
    ($( $(#[doc = $doc:literal])* $name:ident : $ty:ty = $default:expr, $range:tt; )*) => {
        /// Solver settings. Names, meanings and defaults follow IPOPT's options.
        #[derive(Debug, Clone, PartialEq, serde::Serialize)]
        pub struct Settings {
            $( $(#[doc = $doc])* pub $name: $ty, )*
        }

        impl Default for Settings {
            fn default() -> Self {
                Self { $( $name: $default, )* }
            }
        }

        impl Settings {
            /// All option names, in declaration order.
            pub const NAMES: &'static [&'static str] = &[$( stringify!($name), )*];

            /// Sets option `name` from its text value (parsed and range-checked).
            pub fn set(&mut self, name: &str, value: &str) -> Result<(), SettingsError> {
                match name {
                    $( stringify!($name) => {
                        let parsed = <$ty as OptionValue>::parse(value)
                            .map_err(|reason| invalid(name, value, reason))?;
                        check_range!(parsed, $range).map_err(|reason| invalid(name, value, reason))?;
                        self.$name = parsed;
                        Ok(())
                    } )*
                    _ => Err(SettingsError::Unknown { origin: String::new(), name: name.to_string() }),
                }
            }

            /// Checks every option against its declared range (settings built as a struct
            /// literal never went through [`set`](Self::set)).
            fn check_ranges(&self) -> Result<(), SettingsError> {
                $(
                    check_range!(self.$name, $range).map_err(|reason| {
                        invalid(stringify!($name), &format!("{:?}", self.$name), reason)
                    })?;
                )*
                Ok(())
            }

            /// The value of option `name` as text.
            pub fn get(&self, name: &str) -> Option<String> {
                match name {
                    $( stringify!($name) => Some(self.$name.to_string()), )*
                    _ => None,
                }
            }
        }
    };
}

settings! {
    /// The algorithm: `ipm` (the interior-point method, the default) or `sqp`; see
    /// [`AlgorithmKind`].
    algorithm: AlgorithmKind = AlgorithmKind::Ipm, [..];
    /// Desired convergence tolerance (scaled optimality error).
    tol: f64 = 1e-8, [0.0, f64::INFINITY];
    /// Maximum number of iterations.
    max_iter: usize = 3000, [0, usize::MAX];
    /// Maximum wall-clock time in seconds.
    max_wall_time: f64 = 1e20, [0.0, f64::INFINITY];
    /// Threshold for the unscaled dual infeasibility at an optimal point.
    dual_inf_tol: f64 = 1.0, [0.0, f64::INFINITY];
    /// Threshold for the unscaled constraint violation at an optimal point.
    constr_viol_tol: f64 = 1e-4, [0.0, f64::INFINITY];
    /// Threshold for the unscaled complementarity at an optimal point.
    compl_inf_tol: f64 = 1e-4, [0.0, f64::INFINITY];
    /// "Acceptable" convergence tolerance.
    acceptable_tol: f64 = 1e-6, [0.0, f64::INFINITY];
    /// Consecutive acceptable iterations before stopping as acceptable (0 disables).
    acceptable_iter: usize = 15, [0, usize::MAX];
    /// Acceptable constraint violation.
    acceptable_constr_viol_tol: f64 = 1e-2, [0.0, f64::INFINITY];
    /// Acceptable dual infeasibility.
    acceptable_dual_inf_tol: f64 = 1e10, [0.0, f64::INFINITY];
    /// Acceptable complementarity.
    acceptable_compl_inf_tol: f64 = 1e-2, [0.0, f64::INFINITY];
    /// Output verbosity: 0 silent, ≥ 1 summary, ≥ 5 header and iteration log.
    print_level: usize = 5, [0, 12];
    /// Print every k-th line of the iteration log (IPOPT's `print_frequency_iter`).
    print_frequency_iter: usize = 1, [1, usize::MAX];
    /// Initial barrier parameter.
    mu_init: f64 = 0.1, [f64::MIN_POSITIVE, f64::INFINITY];
    /// Lower bound for the barrier parameter.
    mu_min: f64 = 1e-11, [0.0, f64::INFINITY];
    /// κ_μ: linear decrease factor of the monotone barrier update.
    mu_linear_decrease_factor: f64 = 0.2, [f64::MIN_POSITIVE, 1.0];
    /// θ_μ: superlinear decrease power of the monotone barrier update.
    mu_superlinear_decrease_power: f64 = 1.5, [1.0, 2.0];
    /// Barrier update: `monotone` (the default) or `adaptive`; see [`MuStrategy`].
    mu_strategy: MuStrategy = MuStrategy::Monotone, [..];
    /// Adaptive μ: upper bound of the probing factor σ.
    sigma_max: f64 = 100.0, [f64::MIN_POSITIVE, f64::INFINITY];
    /// Adaptive μ: lower bound of the probing factor σ.
    sigma_min: f64 = 1e-6, [0.0, f64::INFINITY];
    /// Adaptive μ: μ ≤ mu_max_fact × the initial average complementarity.
    mu_max_fact: f64 = 1e3, [f64::MIN_POSITIVE, f64::INFINITY];
    /// Adaptive μ: absolute upper bound of μ.
    mu_max: f64 = 1e5, [f64::MIN_POSITIVE, f64::INFINITY];
    /// Adaptive μ: number of reference errors of the KKT-error globalization.
    adaptive_mu_kkterror_red_iters: usize = 4, [0, usize::MAX];
    /// Adaptive μ: required reduction of the KKT error against a reference.
    adaptive_mu_kkterror_red_fact: f64 = 0.9999, [0.0, 1.0];
    /// Adaptive μ: on entering fixed mode, μ = this × the average complementarity.
    adaptive_mu_monotone_init_factor: f64 = 0.8, [f64::MIN_POSITIVE, f64::INFINITY];
    /// κ_ε: the barrier problem counts as solved when its error ≤ κ_ε μ.
    barrier_tol_factor: f64 = 10.0, [f64::MIN_POSITIVE, f64::INFINITY];
    /// κ₁: absolute push of the start point into the bounds.
    bound_push: f64 = 1e-2, [f64::MIN_POSITIVE, f64::INFINITY];
    /// κ₂: relative push of the start point into two-sided bounds.
    bound_frac: f64 = 1e-2, [f64::MIN_POSITIVE, 0.5];
    /// Absolute push of the initial slacks into their bounds.
    slack_bound_push: f64 = 1e-2, [f64::MIN_POSITIVE, f64::INFINITY];
    /// Relative push of the initial slacks into two-sided bounds.
    slack_bound_frac: f64 = 1e-2, [f64::MIN_POSITIVE, 0.5];
    /// Relative relaxation of every bound before solving.
    bound_relax_factor: f64 = 1e-8, [0.0, f64::INFINITY];
    /// Project the returned x into the original (unrelaxed) variable bounds (IPOPT 3.14's
    /// default `no`: the point may then lie outside by about `bound_relax_factor`). Fixed
    /// variables (lower = upper) come back exactly at their value either way.
    honor_original_bounds: YesNo = YesNo::No, [..];
    /// Fixed variables (lower = upper): taken out of the problem (`make_parameter`, IPOPT's
    /// default), likewise without their bound multipliers (`make_parameter_nodual`), or kept
    /// with relaxed bounds (`relax_bounds`); see [`FixedVariableTreatment`].
    fixed_variable_treatment: FixedVariableTreatment = FixedVariableTreatment::MakeParameter, [..];
    /// Initial value of the bound multipliers.
    bound_mult_init_val: f64 = 1.0, [f64::MIN_POSITIVE, f64::INFINITY];
    /// Least-squares constraint multipliers larger than this (max-norm) are discarded.
    constr_mult_init_max: f64 = 1e3, [0.0, f64::INFINITY];
    /// τ_min: lower bound of the fraction-to-the-boundary parameter.
    tau_min: f64 = 0.99, [0.0, 1.0];
    /// s_max: scaling threshold of the optimality error.
    s_max: f64 = 100.0, [1.0, f64::INFINITY];
    /// First trial δ_w of the inertia correction.
    first_hessian_perturbation: f64 = 1e-4, [f64::MIN_POSITIVE, f64::INFINITY];
    /// Smallest δ_w.
    min_hessian_perturbation: f64 = 1e-20, [0.0, f64::INFINITY];
    /// Largest δ_w before the step computation fails.
    max_hessian_perturbation: f64 = 1e20, [f64::MIN_POSITIVE, f64::INFINITY];
    /// Increase factor of δ_w when there is no previous perturbation.
    perturb_inc_fact_first: f64 = 100.0, [1.0, f64::INFINITY];
    /// Increase factor of δ_w.
    perturb_inc_fact: f64 = 8.0, [1.0, f64::INFINITY];
    /// Decrease factor of δ_w relative to the last iteration's.
    perturb_dec_fact: f64 = 1.0 / 3.0, [0.0, 1.0];
    /// stride's own, not IPOPT's: after a step cut by this many backtracks or more, the
    /// next factorisations use δ_w ≥ a floor raised tenfold (from
    /// first_hessian_perturbation); a step taken without backtracking lowers it tenfold.
    /// 0 (the default) turns it off.
    backtrack_perturbation_trigger: usize = 0, [0, usize::MAX];
    /// δ_c = jacobian_regularization_value · μ^jacobian_regularization_exponent.
    jacobian_regularization_value: f64 = 1e-8, [0.0, f64::INFINITY];
    /// Exponent of μ in δ_c.
    jacobian_regularization_exponent: f64 = 0.25, [0.0, f64::INFINITY];
    /// θ_max = theta_max_fact · max(1, θ(x₀)).
    theta_max_fact: f64 = 1e4, [f64::MIN_POSITIVE, f64::INFINITY];
    /// θ_min = theta_min_fact · max(1, θ(x₀)).
    theta_min_fact: f64 = 1e-4, [f64::MIN_POSITIVE, f64::INFINITY];
    /// η_φ: Armijo constant.
    eta_phi: f64 = 1e-8, [0.0, 0.5];
    /// δ of the switching condition.
    delta: f64 = 1.0, [f64::MIN_POSITIVE, f64::INFINITY];
    /// s_φ: exponent of the barrier-objective term of the switching condition.
    s_phi: f64 = 2.3, [1.0, f64::INFINITY];
    /// s_θ: exponent of the infeasibility term of the switching condition.
    s_theta: f64 = 1.1, [1.0, f64::INFINITY];
    /// γ_φ: sufficient-decrease margin of the barrier objective.
    gamma_phi: f64 = 1e-8, [0.0, 1.0];
    /// γ_θ: sufficient-decrease margin of the infeasibility.
    gamma_theta: f64 = 1e-5, [0.0, 1.0];
    /// γ_α: safety factor of the minimal step size α_min.
    alpha_min_frac: f64 = 0.05, [0.0, 1.0];
    /// Maximum number of second-order corrections per iteration.
    max_soc: usize = 4, [0, 100];
    /// Most times a solve's filter is emptied because it alone kept rejecting trial steps
    /// (IPOPT's heuristic; 0 turns it off).
    max_filter_resets: usize = 5, [0, usize::MAX];
    /// Successive iterations whose line search had a trial rejected by the filter alone
    /// that empty the filter (while `max_filter_resets` allows).
    filter_reset_trigger: usize = 5, [1, usize::MAX];
    /// κ_soc: required infeasibility reduction between corrections.
    kappa_soc: f64 = 0.99, [0.0, f64::INFINITY];
    /// κ_Σ: bound-multiplier safeguard factor.
    kappa_sigma: f64 = 1e10, [1.0, f64::INFINITY];
    /// κ_d: weight of the linear damping term for one-sided bounds in the barrier objective.
    kappa_d: f64 = 1e-5, [0.0, f64::INFINITY];
    /// Maximum iterative-refinement steps per linear solve.
    max_refinement_steps: usize = 10, [0, 1000];
    /// Relative residual that ends iterative refinement.
    residual_ratio_max: f64 = 1e-10, [0.0, f64::INFINITY];
    /// Relative residual after refinement above which the KKT matrix is treated as singular
    /// and δ_w is increased.
    residual_ratio_singular: f64 = 1e-5, [0.0, f64::INFINITY];
    /// The solve stops as diverging when some |x_i| exceeds this.
    diverging_iterates_tol: f64 = 1e20, [f64::MIN_POSITIVE, f64::INFINITY];
    /// The solve also stops as diverging when the (unscaled) objective falls below −this at
    /// an iterate whose constraint violation is within `constr_viol_tol`, as SNOPT's
    /// "unbounded objective value" (same default): along a direction without curvature the
    /// Newton steps grow only as 1/δ_w, and the iterates of an unbounded problem can take
    /// thousands of iterations to reach `diverging_iterates_tol`. Infinity turns it off.
    diverging_objective_tol: f64 = 1e15, [f64::MIN_POSITIVE, f64::INFINITY];
    /// κ_resto: restoration returns once θ ≤ κ_resto θ_R and the filter accepts the point.
    required_infeasibility_reduction: f64 = 0.9, [0.0, 1.0];
    /// ρ: weight of the elastic variables p, n in the restoration objective.
    resto_penalty_parameter: f64 = 1000.0, [f64::MIN_POSITIVE, f64::INFINITY];
    /// After restoration, bound multipliers above this are reset to 1.
    bound_mult_reset_threshold: f64 = 1000.0, [0.0, f64::INFINITY];
    /// Absolute push of a warm-start x into its bounds.
    warm_start_bound_push: f64 = 1e-3, [f64::MIN_POSITIVE, f64::INFINITY];
    /// Relative push of a warm-start x into two-sided bounds.
    warm_start_bound_frac: f64 = 1e-3, [f64::MIN_POSITIVE, 0.5];
    /// Absolute push of warm-start slacks into their bounds.
    warm_start_slack_bound_push: f64 = 1e-3, [f64::MIN_POSITIVE, f64::INFINITY];
    /// Relative push of warm-start slacks into two-sided bounds.
    warm_start_slack_bound_frac: f64 = 1e-3, [f64::MIN_POSITIVE, 0.5];
    /// Smallest warm-start bound multiplier.
    warm_start_mult_bound_push: f64 = 1e-3, [f64::MIN_POSITIVE, f64::INFINITY];
    /// Warm-start multipliers are clipped to ±this.
    warm_start_mult_init_max: f64 = 1e6, [f64::MIN_POSITIVE, f64::INFINITY];
    /// Hessian: `exact` (the default), `limited-memory` or `bfgs` (dense, SQP only); see
    /// [`HessianApproximation`].
    hessian_approximation: HessianApproximation = HessianApproximation::Exact, [..];
    /// L-BFGS: number of stored pairs.
    limited_memory_max_history: usize = 6, [0, 1000];
    /// L-BFGS: B₀ = this × I before the first pair.
    limited_memory_init_val: f64 = 1.0, [f64::MIN_POSITIVE, f64::INFINITY];
    /// L-BFGS: lower bound of the scaling ξ = sᵀy / sᵀs.
    limited_memory_init_val_min: f64 = 1e-8, [f64::MIN_POSITIVE, f64::INFINITY];
    /// L-BFGS: upper bound of the scaling ξ.
    limited_memory_init_val_max: f64 = 1e8, [f64::MIN_POSITIVE, f64::INFINITY];
    /// NLP scaling: `gradient-based` (the default: objective and each constraint scaled so that
    /// the largest gradient entry at the start point is at most `nlp_scaling_max_gradient`)
    /// or `none`.
    nlp_scaling_method: NlpScalingMethod = NlpScalingMethod::GradientBased, [..];
    /// Largest gradient entry at the start point that gradient-based scaling leaves as is.
    nlp_scaling_max_gradient: f64 = 100.0, [f64::MIN_POSITIVE, f64::INFINITY];
    /// Smallest factor gradient-based scaling applies.
    nlp_scaling_min_value: f64 = 1e-8, [0.0, 1.0];
    /// A further factor on the objective (on top of gradient-based scaling).
    obj_scaling_factor: f64 = 1.0, [f64::MIN_POSITIVE, f64::INFINITY];
    /// Linear solver: `faer` (sparse LDLᵀ, the default), `multifrontal` (pivoting sparse
    /// LDLᵀ) or `dense` (dense LBLᵀ).
    linear_solver: LinearSolver = LinearSolver::Faer, [..];
    /// The fill-reducing ordering of the sparse linear solvers: `auto` (the default), `amd`
    /// or `metis`; see [`LinearSolverOrder`]. Named after IPOPT's `ma86_order` and
    /// `ma97_order`, whose values these are; through the AMPL interface those two,
    /// `pardiso_order`, `mumps_pivot_order` and `ma57_pivot_order` set it.
    linear_solver_order: LinearSolverOrder = LinearSolverOrder::Auto, [..];
    /// stride's own: how the SQP method accepts steps, `filter` (the default) or `merit`;
    /// see [`SqpGlobalization`].
    sqp_globalization: SqpGlobalization = SqpGlobalization::Filter, [..];
    /// stride's own: κ of the SQP filter's funnel, which narrows θ_max to at least
    /// κ θ_max after each h-type step that reduced θ (Gould & Toint 2010); 1 turns it off
    /// and keeps IPOPT's fixed θ_max.
    sqp_funnel_fact: f64 = 0.9, [0.0, 1.0];
}

/// Reads an IPOPT-style options file (`name value` per line, `#` starts a comment) and hands
/// each pair to `set` with its origin (`file:line: `).
pub fn read_options_file(
    path: &std::path::Path,
    mut set: impl FnMut(&str, &str, &str) -> Result<(), SettingsError>,
) -> Result<(), SettingsError> {
    let text = std::fs::read_to_string(path).map_err(|e| SettingsError::File {
        path: path.display().to_string(),
        reason: e.to_string(),
    })?;
    for (k, line) in text.lines().enumerate() {
        let origin = format!("{}:{}: ", path.display(), k + 1);
        let content = line.split('#').next().unwrap_or("").trim();
        if content.is_empty() {
            continue;
        }
        let mut words = content.split_whitespace();
        let (Some(name), Some(value), None) = (words.next(), words.next(), words.next()) else {
            let reason = "expected 'name value'".to_string();
            let (name, value) = (content.to_string(), String::new());
            return Err(SettingsError::Invalid {
                origin,
                name,
                value,
                reason,
            });
        };
        set(name, value, &origin)?;
    }
    Ok(())
}

/// A type an option can have: parsed from its text form.
trait OptionValue: Sized {
    fn parse(value: &str) -> Result<Self, String>;
}

impl OptionValue for f64 {
    fn parse(value: &str) -> Result<f64, String> {
        value.parse().map_err(|_| "not a number".to_string())
    }
}

impl OptionValue for usize {
    fn parse(value: &str) -> Result<usize, String> {
        value
            .parse()
            .map_err(|_| "not a non-negative integer".to_string())
    }
}

fn invalid(name: &str, value: &str, reason: String) -> SettingsError {
    SettingsError::Invalid {
        origin: String::new(),
        name: name.to_string(),
        value: value.to_string(),
        reason,
    }
}

/// Declares an option whose value is one of a few names: the enum, its parsing from IPOPT's
/// names (an unknown name is an error listing the valid ones), its display and serialisation
/// as that name.
macro_rules! choice {
    ($(#[doc = $doc:literal])* $ty:ident { $( $(#[doc = $vdoc:literal])* $variant:ident = $text:literal, )* }) => {
        $(#[doc = $doc])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        pub enum $ty {
            $( $(#[doc = $vdoc])* $variant, )*
        }

        impl $ty {
            /// The valid values, by name.
            pub const NAMES: &'static [&'static str] = &[$( $text, )*];

            /// The value's name, as options are written.
            pub fn name(self) -> &'static str {
                match self {
                    $( Self::$variant => $text, )*
                }
            }
        }

        impl std::str::FromStr for $ty {
            type Err = String;
            fn from_str(value: &str) -> Result<Self, String> {
                match value {
                    $( $text => Ok(Self::$variant), )*
                    _ => Err(format!("must be one of: {}", Self::NAMES.join(", "))),
                }
            }
        }

        impl OptionValue for $ty {
            fn parse(value: &str) -> Result<Self, String> {
                value.parse()
            }
        }

        impl std::fmt::Display for $ty {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.name())
            }
        }

        impl serde::Serialize for $ty {
            fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
                serializer.serialize_str(self.name())
            }
        }
    };
}

choice! {
    /// A switch, named as IPOPT names its values.
    YesNo {
        /// Off.
        No = "no",
        /// On.
        Yes = "yes",
    }
}

choice! {
    /// What the solve does with fixed variables (`fixed_variable_treatment`).
    FixedVariableTreatment {
        /// Removed from the problem; their bound multipliers recovered from ∇f + Jᵀλ.
        MakeParameter = "make_parameter",
        /// Removed from the problem; their bound multipliers 0.
        MakeParameterNodual = "make_parameter_nodual",
        /// Kept as variables whose bounds are relaxed by `bound_relax_factor`.
        RelaxBounds = "relax_bounds",
    }
}

choice! {
    /// The NLP algorithm (`algorithm`, stride's own option).
    AlgorithmKind {
        /// The filter line-search interior-point method ([`crate::ipm`]).
        Ipm = "ipm",
        /// Sequential quadratic programming on clarabel QPs ([`crate::sqp`]).
        Sqp = "sqp",
    }
}

choice! {
    /// The SQP method's step acceptance (`sqp_globalization`, stride's own option).
    SqpGlobalization {
        /// The filter of the interior-point method, on (‖v(c)‖₁, f).
        Filter = "filter",
        /// The ℓ1 exact merit function f + ν‖v(c)‖₁.
        Merit = "merit",
    }
}

choice! {
    /// The barrier-parameter update (`mu_strategy`).
    MuStrategy {
        /// Fiacco–McCormick: μ decreases once the barrier problem is solved to κ_ε μ.
        Monotone = "monotone",
        /// Mehrotra probing in free mode, KKT-error globalization with a monotone fixed mode.
        Adaptive = "adaptive",
    }
}

choice! {
    /// The Hessian of the Lagrangian (`hessian_approximation`).
    HessianApproximation {
        /// The model's exact Hessian.
        Exact = "exact",
        /// L-BFGS (damped, for the SQP method); the model's Hessian is never evaluated.
        LimitedMemory = "limited-memory",
        /// Dense damped BFGS (stride's own value, for `algorithm=sqp` and n ≤ 2000).
        Bfgs = "bfgs",
    }
}

choice! {
    /// The NLP scaling (`nlp_scaling_method`).
    NlpScalingMethod {
        /// Objective and constraints scaled by their gradients at the start point.
        GradientBased = "gradient-based",
        /// No scaling.
        None = "none",
    }
}

choice! {
    /// The linear solver of the KKT systems (`linear_solver`).
    LinearSolver {
        /// faer's sparse LDLᵀ.
        Faer = "faer",
        /// Dense LBLᵀ.
        Dense = "dense",
        /// stride's multifrontal LDLᵀ with threshold pivoting.
        Multifrontal = "multifrontal",
    }
}

choice! {
    /// The fill-reducing ordering of the sparse KKT factorisations (`linear_solver_order`).
    LinearSolverOrder {
        /// Approximate minimum degree, or METIS's nested dissection where the matrix has
        /// 10 000 unknowns or more, AMD's factor is as dense as a 3-D grid's and METIS's
        /// takes fewer operations ([`crate::linsol::Ordering::Auto`]).
        Auto = "auto",
        /// Approximate minimum degree.
        Amd = "amd",
        /// METIS's nested dissection.
        Metis = "metis",
    }
}

impl From<LinearSolver> for crate::linsol::LinearSolverChoice {
    fn from(solver: LinearSolver) -> Self {
        match solver {
            LinearSolver::Faer => Self::Faer,
            LinearSolver::Dense => Self::Dense,
            LinearSolver::Multifrontal => Self::Multifrontal,
        }
    }
}

impl From<LinearSolverOrder> for crate::linsol::Ordering {
    fn from(order: LinearSolverOrder) -> Self {
        match order {
            LinearSolverOrder::Auto => Self::Auto,
            LinearSolverOrder::Amd => Self::Amd,
            LinearSolverOrder::Metis => Self::Metis,
        }
    }
}

impl Settings {
    /// Reads an IPOPT-style options file (`name value` per line, `#` starts a comment) on top
    /// of these settings; errors name the file and line.
    pub fn apply_options_file(&mut self, path: &std::path::Path) -> Result<(), SettingsError> {
        read_options_file(path, |name, value, origin| {
            self.set(name, value).map_err(|e| with_origin(e, origin))
        })
    }

    /// Checks every option against its range, and the relations between options that single
    /// ranges cannot express. (`tol` may be looser than `acceptable_tol`, as IPOPT allows: the
    /// optimality test then ends the solve first.)
    pub fn validate(&self) -> Result<(), SettingsError> {
        self.check_ranges()?;
        let pairs = [
            ("sigma_max", self.sigma_max, "sigma_min", self.sigma_min),
            (
                "limited_memory_init_val_max",
                self.limited_memory_init_val_max,
                "limited_memory_init_val_min",
                self.limited_memory_init_val_min,
            ),
            (
                "max_hessian_perturbation",
                self.max_hessian_perturbation,
                "first_hessian_perturbation",
                self.first_hessian_perturbation,
            ),
        ];
        for (big, bv, small, sv) in pairs {
            if bv < sv {
                return Err(SettingsError::Invalid {
                    origin: String::new(),
                    name: big.to_string(),
                    value: short(bv),
                    reason: format!("must not be smaller than {small} = {}", short(sv)),
                });
            }
        }
        let unsupported = match (self.algorithm, self.hessian_approximation) {
            (AlgorithmKind::Ipm, HessianApproximation::Bfgs) => {
                Some("algorithm=ipm takes exact or limited-memory")
            }
            _ => None,
        };
        if let Some(reason) = unsupported {
            return Err(invalid(
                "hessian_approximation",
                self.hessian_approximation.name(),
                reason.to_string(),
            ));
        }
        Ok(())
    }
}

/// The error with its origin (a file, an environment variable, ...) replaced by `origin`.
pub(crate) fn with_origin(e: SettingsError, origin: &str) -> SettingsError {
    match e {
        SettingsError::Unknown { name, .. } => SettingsError::Unknown {
            origin: origin.into(),
            name,
        },
        SettingsError::Invalid {
            name,
            value,
            reason,
            ..
        } => SettingsError::Invalid {
            origin: origin.into(),
            name,
            value,
            reason,
        },
        other => other,
    }
}
