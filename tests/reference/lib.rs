//! Dense reference computations for stride's tests.
//!
//! The test crates are compiled unoptimised (the root manifest's profile notes), and a generic
//! dense routine instantiated there runs unoptimised too: with nalgebra's symmetric eigensolver
//! instantiated in the layer tests, their largest KKT reference took 30 s. Instantiated here,
//! in a crate with the release profile, it is compiled once and optimised (the whole layer
//! test binary then runs in 1.4 s).

use nalgebra::{DMatrix, SymmetricEigen};

/// The eigenvalues of the symmetric matrix `a` (its lower triangle is read), in no order.
pub fn symmetric_eigenvalues(a: DMatrix<f64>) -> Vec<f64> {
    SymmetricEigen::new(a).eigenvalues.as_slice().to_vec()
}
