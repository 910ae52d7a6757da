//! Integration tests of the interior-point method and its framework: settings, the problem
//! check, robustness, scaling and warm start, the Hock–Schittkowski set, AMPL models against
//! their native forms, convex QPs against clarabel, and the module graph. One binary, the
//! library linked once.

mod ampl_solve;
mod convex_qp;
mod cops;
mod hs_solve;
mod hs_transcription;
mod ipm_basic;
mod ipm_robustness;
mod ipm_scaling;
mod module_graph;
mod multi_start;
mod ocp;
mod sensitivity;
mod sqp;
