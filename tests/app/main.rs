//! Integration tests of the applications and interfaces: the ODE integrators, the gait
//! model and its transcriptions, the paper study, the AMPL interface and the command line.
//! One binary, the library linked once.

mod ampl_cli;
mod ampl_mutation;
mod ampl_operators;
mod ampl_reader;
mod ampl_solve;
mod cli;
mod cli_sweep;
mod gait_condensed;
mod gait_leg;
mod gait_solve;
mod ode;
mod paper_quick;
