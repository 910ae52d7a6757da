//! Dense reference computations for stride's tests.
//!
//! The test crates are compiled unoptimised (the root manifest's profile notes), and a generic
//! dense routine instantiated there runs unoptimised too: nalgebra's symmetric eigensolver on a
//! 550 × 550 KKT matrix took 30 s instead of 1. Instantiated here, in a crate with the release
//! profile, it is compiled once and optimised.

use nalgebra::{DMatrix, SymmetricEigen};

/// The eigenvalues of the symmetric matrix `a` (its lower triangle is read), in no order.
pub fn symmetric_eigenvalues(a: DMatrix<f64>) -> Vec<f64> {
    SymmetricEigen::new(a).eigenvalues.as_slice().to_vec()
}
