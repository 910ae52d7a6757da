//! Integration tests of the layers under the solver: AD drivers, linear algebra, the NLP layer
//! and its derivative checker, decision variables, and the scalable models. One binary (beside
//! `solver` and `app`, so the three compile in parallel), the library linked once.

mod ad_drivers;
mod gradcheck;
mod linsol;
mod nlp_model;
mod scalable_models;
mod variables;
