//! # sph-solvers
//!
//! Time integration for the SPH-ALE operator of `sph-kernel`: explicit Runge-Kutta schemes
//! behind [`Integrator`] (Euler, Heun, SSP-RK3, RK4), the run loop [`Simulation::run`] with
//! acoustic/viscous time-step control, an [`Observer`] hook (`()` for none), steady-state
//! detection and blow-up detection that names the step, the particle and the quantity.
//!
//! Depends on `sph-kernel` and `sph-boundaries`. Feature `rayon`: parallel pair loops.
#![warn(missing_docs)]
// Index loops over parallel structure-of-arrays fields read clearer than zipped iterators.
#![allow(clippy::needless_range_loop)]

pub mod integrator;
pub mod monitors;
pub mod parallel;
pub mod run;

pub use integrator::{Euler, FnSystem, Heun, Integrator, OdeSystem, Rk4, SspRk3};
pub use parallel::Parallelism;
pub use run::{BlowUp, Flow, Observer, Quantity, RunConfig, RunStats, Simulation, SteadyState, System};
