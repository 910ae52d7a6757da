//! Integration tests of the applications and interfaces: the gait transcriptions and their
//! solves, the paper study, the AMPL interface and the command line. One binary, the library
//! linked once; it is in the `stride` package because it runs the `stride` binary.

mod ampl_cli;
mod ampl_mutation;
mod ampl_operators;
mod ampl_reader;
mod ampl_solve;
mod bench;
mod cli;
mod cli_sweep;
mod fd_vs_ad;
mod gait_condensed;
mod gait_solve;
mod interrupt;
mod paper_quick;
