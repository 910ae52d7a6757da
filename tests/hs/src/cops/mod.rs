//! The COPS 3.0 problems of `stride_core::models::cops` as a registry: each instance's name
//! (with its size), the published optimal value of its objective where one exists, and a
//! constructor of its `Box<dyn Nlp>`.
//!
//! [`published`] holds the instances at the sizes of COPSBenchmark.jl's tests, with the COPS
//! 3.0 optimal values those tests quote (E. D. Dolan, J. J. Moré and T. S. Munson,
//! ANL/MCS-TM-273, 2004) and compare with to [`PUBLISHED_RTOL`]; [`large`] holds the same
//! problems at larger sizes.

use stride_core::nlp::{DerivativeMode, ErasedModel, ModelError, Nlp};

mod control;
mod estimation;
mod pde;

/// One instance of a COPS problem.
#[derive(Clone, Copy)]
pub struct Cops {
    /// The name with its size, e.g. `"bearing-50x50"`.
    pub name: &'static str,
    /// The published optimal value of this model's objective (a maximisation problem is
    /// minimised as its negative, and its value is negated likewise), as printed, so that the
    /// digits given are known; `None` where nothing is published at this size.
    pub published: Option<&'static str>,
    /// The optimum at exact feasibility, where the published value is reached only outside
    /// the constraints or nothing is published at this size (see [`Feasible`]).
    pub feasible: Option<Feasible>,
    build: fn(DerivativeMode) -> Result<Box<dyn Nlp + Send + Sync>, ModelError>,
}

/// An optimal value computed at exact feasibility by a solver other than stride, with how.
///
/// Some COPS optima depend on the feasibility tolerance far more than on the optimality
/// tolerance: cam shape's convexity rows form a chain of second differences, so a violation
/// ε of each row lets the radii grow by about ε n²/2 and the area by about 2·10⁴ ε at
/// n = 200. IPOPT relaxes every bound, rows included, by `bound_relax_factor` = 10⁻⁸ and
/// returns a point on the relaxed bounds; its default optimum then lies 2·10⁻⁴ above the
/// feasible one at n = 200 and 5·10⁻³ above it at n = 1000, and the published value itself
/// sits where violations of about 3·10⁻⁸ put it. stride relaxes variable bounds only, so its
/// solutions satisfy the rows, and its reference is the feasible optimum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Feasible {
    /// The value as printed (in the sense of this model's objective).
    pub value: &'static str,
    /// The solver and settings that computed it, and its largest row violation.
    pub source: &'static str,
}

impl Cops {
    /// An instance called `name` with the published value `published`, built by `build`.
    pub(crate) const fn new(
        name: &'static str,
        published: Option<&'static str>,
        build: fn(DerivativeMode) -> Result<Box<dyn Nlp + Send + Sync>, ModelError>,
    ) -> Self {
        Self {
            name,
            published,
            feasible: None,
            build,
        }
    }

    /// The instance with the feasible optimum `feasible`.
    pub(crate) const fn with_feasible(self, feasible: Feasible) -> Self {
        Self {
            feasible: Some(feasible),
            ..self
        }
    }

    /// The instance with derivatives computed as `mode` says.
    pub fn nlp_with(&self, mode: DerivativeMode) -> Result<Box<dyn Nlp + Send + Sync>, ModelError> {
        (self.build)(mode)
    }

    /// The optimal value a solve is judged against, as printed: the feasible optimum where
    /// there is one, else the published value.
    pub fn reference(&self) -> Option<&'static str> {
        self.feasible.map(|f| f.value).or(self.published)
    }

    /// The reference as a number.
    pub fn reference_value(&self) -> Option<f64> {
        self.reference()
            .map(|s| s.parse().expect("a reference value is a number"))
    }

    /// How far an optimum may lie from the reference and still agree with it
    /// ([`published_tolerance`]).
    pub fn reference_tolerance(&self) -> Option<f64> {
        self.reference().map(published_tolerance)
    }
}

impl std::fmt::Debug for Cops {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Cops")
            .field("name", &self.name)
            .field("published", &self.published)
            .field("feasible", &self.feasible)
            .finish()
    }
}

/// Relative agreement with a published COPS 3.0 value at the sizes of this registry: the
/// report prints values for its own discretisations, and COPSBenchmark.jl's tests, which use
/// these sizes, compare with them to this relative tolerance.
pub const PUBLISHED_RTOL: f64 = 1e-4;

/// How far an optimum may lie from the published value `printed` and still agree with it:
/// [`PUBLISHED_RTOL`] relative, or half a unit in the last printed digit where that is larger
/// (`"1.0"` allows 0.05). NaN (nothing agrees) for a value that is not a decimal number.
pub fn published_tolerance(printed: &str) -> f64 {
    let printed = printed.trim();
    match printed.parse::<f64>() {
        Ok(value) => (PUBLISHED_RTOL * value.abs()).max(half_unit_in_last_digit(printed)),
        Err(_) => f64::NAN,
    }
}

/// Half a unit in the last digit of the decimal `printed` (`"-1.5482e-1"` → 5e-6).
fn half_unit_in_last_digit(printed: &str) -> f64 {
    let lower = printed.to_ascii_lowercase();
    let (mantissa, exponent) = match lower.split_once('e') {
        Some((m, e)) => (m, e.parse::<i32>().unwrap_or(0)),
        None => (lower.as_str(), 0),
    };
    let decimals = mantissa.split_once('.').map_or(0, |(_, d)| d.len()) as i32;
    0.5 * 10f64.powi(exponent - decimals)
}

/// A model as a boxed [`Nlp`] with derivatives as `mode` says.
pub(crate) fn boxed<M: stride_core::nlp::Model + Send + Sync + 'static>(
    model: M,
    mode: DerivativeMode,
) -> Result<Box<dyn Nlp + Send + Sync>, ModelError> {
    ErasedModel::new(model).into_nlp(mode)
}

fn sorted(parts: [&'static [Cops]; 3]) -> Vec<&'static Cops> {
    let mut all: Vec<&'static Cops> = parts.into_iter().flatten().collect();
    all.sort_by_key(|p| p.name);
    all
}

/// The instances at the published sizes, in name order.
pub fn published() -> Vec<&'static Cops> {
    sorted([control::PUBLISHED, estimation::PUBLISHED, pde::PUBLISHED])
}

/// The instances at larger sizes, in name order.
pub fn large() -> Vec<&'static Cops> {
    sorted([control::LARGE, estimation::LARGE, pde::LARGE])
}

/// The instance called `name`, at either size.
pub fn find(name: &str) -> Option<&'static Cops> {
    published()
        .into_iter()
        .chain(large())
        .find(|p| p.name == name)
}
