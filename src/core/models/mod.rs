//! Built-in example models: small classics with known derivatives and optima, used by
//! `stride gradcheck`, the tests and the benches.

mod brachistochrone;
pub mod cops;
mod elliptic_control;
mod hanging_chain;
pub mod hs;
mod hs071;
mod minimal_surface;
mod ode_chain;
mod rosenbrock;
mod torsion_3d;

pub use brachistochrone::Brachistochrone;
pub use elliptic_control::EllipticControl;
pub use hanging_chain::{ChainShape, HangingChain};
pub use hs071::Hs071;
pub use minimal_surface::MinimalSurface;
pub use ode_chain::OdeChain;
pub use rosenbrock::ChainedRosenbrock;
pub use torsion_3d::Torsion3d;

/// Names of the built-in models, for `--model`.
pub const NAMES: [&str; 8] = [
    "rosenbrock",
    "hs071",
    "ode-chain",
    "hanging-chain",
    "brachistochrone",
    "minimal-surface",
    "elliptic-control",
    "torsion-3d",
];
