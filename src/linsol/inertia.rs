//! The inertia of a symmetric matrix and how to read it off block-diagonal pivots.

/// Inertia of a symmetric matrix: numbers of positive, negative and zero eigenvalues.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
pub struct Inertia {
    /// Number of positive eigenvalues.
    pub positive: usize,
    /// Number of negative eigenvalues.
    pub negative: usize,
    /// Number of zero eigenvalues (pivots at or below the zero tolerance). For a backend without
    /// pivoting ([`super::FaerLdlt`]) a nonzero count means "singular or not factorisable
    /// without regularisation"; the other two counts are then not reliable.
    pub zero: usize,
}

impl Inertia {
    /// Dimension of the matrix: `positive + negative + zero`.
    pub fn dim(&self) -> usize {
        self.positive + self.negative + self.zero
    }

    /// True if the matrix has exactly `n` positive and `m` negative eigenvalues and no zero one
    /// (the inertia the IPM wants for its KKT matrix with n primal and m dual unknowns).
    pub fn is(&self, positive: usize, negative: usize) -> bool {
        self.positive == positive && self.negative == negative && self.zero == 0
    }

    /// Counts one eigenvalue `lambda`; `|lambda| <= zero_tol` counts as zero.
    pub(crate) fn count(&mut self, lambda: f64, zero_tol: f64) {
        if lambda.abs() <= zero_tol {
            self.zero += 1;
        } else if lambda > 0.0 {
            self.positive += 1;
        } else {
            self.negative += 1;
        }
    }

    /// Counts the two eigenvalues of the symmetric 2×2 block `[[a, b], [b, c]]`: the larger
    /// one in magnitude, mean ± radius with the sign of the mean (no cancellation), and the
    /// other as det / larger (mean − radius would lose the small eigenvalue of a block such
    /// as [[10⁴, 10⁻⁵], [10⁻⁵, −10⁻⁹]] to rounding).
    pub(crate) fn count_block(&mut self, a: f64, b: f64, c: f64, zero_tol: f64) {
        let mean = 0.5 * (a + c);
        let radius = (0.5 * (a - c)).hypot(b);
        let larger = if mean >= 0.0 {
            mean + radius
        } else {
            mean - radius
        };
        let smaller = if larger == 0.0 {
            0.0
        } else {
            (a * c - b * b) / larger
        };
        self.count(larger, zero_tol);
        self.count(smaller, zero_tol);
    }
}
