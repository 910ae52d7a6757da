//! Hock–Schittkowski test problems as [`Model`](crate::nlp::Model)s.
//!
//! Every problem is transcribed from its statement in
//! W. Hock and K. Schittkowski, *Test Examples for Nonlinear Programming Codes*, Lecture Notes
//! in Economics and Mathematical Systems 187, Springer 1981. The objective and constraint
//! functions, bounds, start points, optimal values f* and optimal points x* are the published
//! ones (x* where the book's closed form is known is given to full precision, otherwise to the
//! printed digits); the code is written from the problem statements. f(x0) is the book's value
//! to the digits given here; it agrees with an independent Python transcription of the same
//! statements (`benches/ipopt_hs/hs_ipopt.py`) at x0.
//!
//! Where the book and later practice disagree, the book's problem is kept and noted on the
//! problem (e.g. HS112's x* is omitted: the digits at hand did not reproduce its f*).
//!
//! Conventions:
//! * problem `k` is the unit struct `HsKKK` named `"hsKKK"` (three digits);
//! * inequalities of the book, `g(x) ≥ 0`, have constraint bounds `[0, +∞)`, unless a range
//!   `a ≤ c(x) ≤ b` is the natural form (then the constraint is `c` with bounds `[a, b]`);
//!   equalities `h(x) = 0` have bounds `[0, 0]`;
//! * the [`Reference`] of each problem holds f*, x* (when published), f(x0) and the
//!   problem [`Kind`].
//!
//! `Model`'s methods are generic, so models are not object safe; the workspace crate
//! `stride-hs` (`tests/hs`) holds the set as a registry of constructors of `Box<dyn Nlp>`, so
//! the generic model code is compiled once, there, and not into this library.

mod hs001_010;
mod hs011_020;
mod hs021_030;
mod hs031_040;
mod hs041_050;
mod hs051_070;
mod hs071_080;
mod hs081_119;

pub use hs001_010::*;
pub use hs011_020::*;
pub use hs021_030::*;
pub use hs031_040::*;
pub use hs041_050::*;
pub use hs051_070::*;
pub use hs071_080::*;
pub use hs081_119::*;

/// The constraint structure of a problem.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Kind {
    /// No bounds, no constraints.
    Unconstrained,
    /// Variable bounds only.
    Bounds,
    /// Equality constraints only (variable bounds allowed).
    Equality,
    /// Inequality constraints only (variable bounds allowed).
    Inequality,
    /// Both equality and inequality constraints.
    Mixed,
}

/// Published reference values of a problem.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reference {
    /// The published optimal objective value f*.
    pub f_star: f64,
    /// The published optimal point x*, when the source gives one (to the digits printed).
    pub x_star: Option<&'static [f64]>,
    /// The published objective value at the start point, f(x0), as a decimal string so that the
    /// number of digits given (and so its rounding) is known.
    pub f_start: Option<&'static str>,
    /// The constraint structure.
    pub kind: Kind,
}

impl Reference {
    /// The published f(x0) as a number.
    pub fn f_start_value(&self) -> Option<f64> {
        self.f_start
            .map(|s| s.parse().expect("f_start is a number"))
    }

    /// Half a unit in the last printed digit of f(x0): the rounding error of the published value
    /// (0 for values printed as integers, which are exact).
    pub fn f_start_rounding(&self) -> Option<f64> {
        let s = self.f_start?;
        let mantissa = s.split(['e', 'E']).next().unwrap_or(s);
        let exponent: i32 = s
            .split(['e', 'E'])
            .nth(1)
            .map_or(0, |e| e.parse().expect("exponent"));
        let decimals = mantissa.split('.').nth(1).map_or(0, |d| d.len() as i32);
        if decimals == 0 && exponent == 0 {
            return Some(0.0);
        }
        Some(0.5 * 10f64.powi(exponent - decimals))
    }
}

/// Declares a problem: the unit struct, its `Model` impl and its [`Reference`].
macro_rules! hs_problem {
    (
        $(#[$doc:meta])*
        $ty:ident = $label:literal, $kind:ident;
        n = $n:expr, m = $m:expr;
        start = $start:expr;
        x_bounds = $xl:expr, $xu:expr;
        g_bounds = $gl:expr, $gu:expr;
        f_star = $fstar:expr, x_star = $xstar:expr, f_start = $fstart:expr;
        objective($x:ident) $obj:block
        constraints($xc:ident, $g:ident) $cons:block
    ) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, Default)]
        pub struct $ty;

        impl $ty {
            /// The published reference values.
            pub const REFERENCE: $crate::models::hs::Reference = $crate::models::hs::Reference {
                f_star: $fstar,
                x_star: $xstar,
                f_start: $fstart,
                kind: $crate::models::hs::Kind::$kind,
            };
        }

        impl $crate::nlp::Model for $ty {
            const MAX_ELEMENT_VARS: usize = $n;
            const MIN_ELEMENT_VARS: usize = $n;
            fn name(&self) -> String {
                $label.into()
            }
            fn num_variables(&self) -> usize {
                $n
            }
            fn num_constraints(&self) -> usize {
                $m
            }
            fn variable_bounds(&self) -> $crate::nlp::Bounds {
                $crate::nlp::Bounds {
                    lower: $xl,
                    upper: $xu,
                }
            }
            fn constraint_bounds(&self) -> $crate::nlp::Bounds {
                $crate::nlp::Bounds {
                    lower: $gl,
                    upper: $gu,
                }
            }
            fn start(&self) -> Vec<f64> {
                $start
            }
            #[allow(clippy::eq_op, clippy::identity_op)]
            fn objective<D: $crate::ad::Scalar>(&self, $x: &[D]) -> $crate::ad::EvalResult<D> {
                Ok($obj)
            }
            #[allow(unused_variables, clippy::eq_op, clippy::identity_op)]
            fn constraints<D: $crate::ad::Scalar>(
                &self,
                $xc: &[D],
                $g: &mut [D],
            ) -> $crate::ad::EvalResult<()> {
                $cons
                Ok(())
            }
        }
    };
}
pub(crate) use hs_problem;

/// +∞, for bounds.
pub(crate) const INF: f64 = f64::INFINITY;

/// `len` copies of `value`.
pub(crate) fn fill(len: usize, value: f64) -> Vec<f64> {
    vec![value; len]
}
