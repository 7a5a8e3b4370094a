//! The cross-crate integration tests, one module per subject, in one test binary: linked
//! once, and the model types they share instantiated once (`cargo test --release -p tests`;
//! one subject: `cargo test --release -p tests -- poiseuille::`).

mod ale;
mod beltrami;
mod blowup;
mod bodies;
mod cylinder;
mod erosion;
mod open;
mod operator;
mod pipe;
mod pipe_case;
mod poiseuille;
mod shares;
mod sphere;
mod sphere_case;
mod stress;
mod taylor_green;
mod walls;
