//! The error type of the linear solvers.

/// Why a linear-solver call failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LinsolError {
    /// `rows` and `cols` of a pattern have different lengths.
    #[error("pattern has {rows} row indices but {cols} column indices")]
    PatternLength {
        /// Length of `rows`.
        rows: usize,
        /// Length of `cols`.
        cols: usize,
    },
    /// A pattern entry lies outside the lower triangle of the n×n matrix.
    #[error("pattern entry {entry} at (row {row}, col {col}) is invalid for n = {n}: {reason}")]
    InvalidEntry {
        /// Position of the entry in the pattern.
        entry: usize,
        /// Its row index.
        row: usize,
        /// Its column index.
        col: usize,
        /// The matrix dimension.
        n: usize,
        /// What is wrong with it.
        reason: &'static str,
    },
    /// The value slice does not have one value per pattern entry.
    #[error("expected {expected} values (one per pattern entry), got {got}")]
    ValueCount {
        /// Number of pattern entries.
        expected: usize,
        /// Number of values given.
        got: usize,
    },
    /// A matrix value is NaN or infinite.
    #[error("value {entry} of the matrix is not finite ({value})")]
    NonFiniteValue {
        /// Position of the value in pattern order.
        entry: usize,
        /// The offending value.
        value: f64,
    },
    /// `factor` was called before `analyze`.
    #[error("no pattern analysed yet: call analyze first")]
    NotAnalyzed,
    /// `solve` was called before a successful `factor`.
    #[error("no valid factorisation: call factor first")]
    NotFactored,
    /// The right-hand side does not have length n.
    #[error("right-hand side has length {got}, expected {expected}")]
    RhsLength {
        /// The matrix dimension.
        expected: usize,
        /// Length of the given right-hand side.
        got: usize,
    },
    /// The symbolic analysis (ordering, elimination tree) failed.
    #[error("symbolic analysis failed: {0}")]
    Analysis(String),
    /// The numeric factorisation failed (zero pivot without regularisation, overflow, NaN).
    #[error("numeric factorisation failed: {0}")]
    Factorization(String),
    /// The factored matrix is singular and the backend cannot solve with it.
    #[error("matrix is singular ({zero} zero eigenvalues): cannot solve")]
    Singular {
        /// Number of zero eigenvalues detected.
        zero: usize,
    },
    /// A solve produced NaN or infinite entries.
    #[error("solution is not finite")]
    NonFiniteSolution,
    /// An unknown linear-solver name was given.
    #[error("unknown linear solver '{0}' (expected \"faer\", \"multifrontal\" or \"dense\")")]
    UnknownSolver(String),
}
