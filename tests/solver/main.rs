//! Integration tests of the solver layers: AD drivers, linear algebra, the NLP layer and its
//! derivative checker, the interior-point method on the HS set and the scalable models.
//! One binary, so the library is linked once and generic code instantiated once.

mod ad_drivers;
mod convex_qp;
mod gradcheck;
mod hs_solve;
mod hs_transcription;
mod ipm_basic;
mod ipm_robustness;
mod ipm_scaling;
mod linsol;
mod module_graph;
mod nlp_model;
mod scalable_models;
mod variables;
