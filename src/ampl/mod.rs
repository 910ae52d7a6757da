//! The AMPL solver interface: `.nl` in, `.sol` out, so that AMPL, Pyomo and JuMP (through
//! AmplNLWriter) call stride as they call IPOPT. The reader and the problem are re-exported
//! from `stride-core` (see its module documentation); the solver's side is here:
//!
//! * [`sol`]: the `.sol` writer with IPOPT's `solve_result_num` codes;
//! * [`options`] and [`driver`]: `stride stub -AMPL`, `stride_options`, `key=value`;
//! * [`ipopt_options`]: the IPOPT options the driver implements or accepts with a note;
//! * [`sens`]: sIPOPT's `run_sens` convention, the sensitivity of the solution to parameters.

pub use stride_core::ampl::*;

mod constant;
pub mod driver;
pub mod ipopt_options;
pub mod options;
pub mod sens;
pub mod sol;
mod tee;
