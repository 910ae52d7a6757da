//! Integration tests of the applications: the gait transcriptions and their solves, the paper
//! study and the command line. One binary, the library linked once; it is in the `stride`
//! package because it runs the `stride` binary. (The AMPL reader and its solves are tested in
//! `layers` and `solver`, which are compiled unoptimised.)

mod ampl_cli;
mod bench;
mod bench_shard;
mod cli;
mod cli_sweep;
mod fd_vs_ad;
mod gait_condensed;
mod gait_design;
mod gait_sensitivity;
mod gait_solve;
mod interrupt;
mod paper_quick;
