//! Integration tests of the layers under the solver and the paper's model: AD drivers, the AMPL
//! reader and its expression evaluation, linear algebra, the NLP layer and its derivative
//! checker, decision variables, the scalable models, the ODE integrators and the gait's leg
//! kinematics. One binary (beside `solver` and `app`, so
//! the three compile in parallel), the library linked once.

mod ad_drivers;
mod ampl_mutation;
mod ampl_operators;
mod ampl_reader;
mod gait_leg;
mod gradcheck;
mod linsol;
mod nlp_model;
mod ode;
mod scalable_models;
mod variables;
