//! The AMPL solver interface: `.nl` in, `.sol` out, so that AMPL, Pyomo and JuMP (through
//! AmplNLWriter) call stride as they call IPOPT. The reader and the problem are re-exported
//! from `stride-core` (see its module documentation); the solver's side is here:
//!
//! * [`sol`]: the `.sol` writer with IPOPT's `solve_result_num` codes;
//! * [`options`] and [`driver`]: `stride stub -AMPL`, `stride_options`, `key=value`.

pub use stride_core::ampl::*;

pub mod driver;
pub mod options;
pub mod sol;
