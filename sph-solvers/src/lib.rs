//! # sph-solvers
//!
//! Time integration for the SPH-ALE operator of `sph-kernel`: explicit schemes behind
//! [`Integrator`] (Runge-Kutta: Euler, Heun, SSP-RK3, RK4; multistep: AB3), chosen by type or at
//! run time with [`Scheme`], the run loop [`Simulation::run`] with
//! acoustic/viscous time-step control, an [`Observer`] hook (`()` for none), steady-state
//! detection (also in the mean over windows, [`WindowMeans`]) and blow-up detection that names the step, the particle and the quantity, and
//! [`FrequencyDamping`] to drive a fixed-particle run to its steady solution.
//!
//! [`stability`] has the linear and empirical stability analysis: each scheme's stability
//! function, the largest stable step for a spectrum, the finite-difference Jacobian of the
//! operator, the perturbation-growth run and the CFL bisection. [`studies`] has the studies
//! built on it: the stress tests' Taylor-Green vortex runs with their conservation watch, the
//! provoked failures, and the periodic lattice of the stability analysis.
//!
//! [`monitors`] has what the cases measure with: section and region averages, the friction of
//! a plane channel ([`monitors::channel_friction`]), the loads on a body and their coefficients
//! ([`monitors::BodyLoads`]), the statistics of a shedding wake ([`monitors::window_stats`]),
//! the mean wall pressure round a body ([`monitors::fold_cp`]) and the length and separation
//! angles of a steady wake ([`monitors::wake`]).
//!
//! Depends on `sph-kernel` (the operator it advances and the `Boundary` trait of the ghost
//! plugins it calls between stages) and `sph-boundaries` (the geometry the runs start from, as
//! in the example below). Features:
//! - `rayon` (off by default): `Parallelism::Rayon` runs the operator's pair and particle
//!   loops on rayon's thread pool, with results bit-identical to the serial run.
//! - `serde` (off by default): `Serialize` for the monitors' records, and `Deserialize` for
//!   those a checkpoint stores (so that a resumed run's monitors go on where they were).
//! - `eigenvalues` (off by default): `stability::eigenvalues`, the dense spectrum of a
//!   linearised operator with faer; the rest of [`stability`] needs no feature.
//! - `mpi` (off by default): `distributed`, the operator's loops shared among the processes
//!   of an MPI run (rsmpi over the system's MPI library), results bit-identical to the serial
//!   run.
//!
//! ```
//! use sph_boundaries::PeriodicBox;
//! use sph_kernel::*;
//! use sph_solvers::{RunConfig, Simulation, SspRk3};
//! // A decaying shear wave u = 0.1 sin(2 pi y) in a periodic box, nu = 0.01, run to t = 0.05:
//! // the kinetic energy decays as exp(-2 nu k^2 t).
//! let b = PeriodicBox::<f64, 2>::new(1.0, 16);
//! let k = 2.0 * std::f64::consts::PI;
//! let v: Vec<Vector<f64, 2>> = b.x.iter().map(|x| Vector([0.1 * (k * x[1]).sin(), 0.0])).collect();
//! let n = b.x.len();
//! let state = State::from_primitive(b.x.clone(), b.vol.clone(), &vec![1.0; n], &v);
//! let eos = Tait::new(1.0, 10.0);
//! let config = Config { mu: 0.01, ..Config::default() };
//! let op = SphAle::new(
//!     WendlandC4, eos, LowDissipation, VanLeer, FaceGradient, Eulerian,
//!     config, b.domain, vec![1.5 * b.dx; n],
//! );
//! let mut sim = Simulation::new(op, (), state); // `()`: no open boundaries
//! let e0 = sim.state.kinetic_energy();
//! let stats = sim.run(SspRk3, &RunConfig::until(0.05, eos.c0()), &mut ()).unwrap();
//! let decay = sim.state.kinetic_energy() / e0;
//! let exact = (-2.0 * 0.01 * k * k * sim.t).exp();
//! assert!(stats.steps > 0 && (decay / exact - 1.0).abs() < 0.01, "{decay} against {exact}");
//! ```
#![warn(missing_docs)]
// Index loops over parallel structure-of-arrays fields read clearer than zipped iterators.
#![allow(clippy::needless_range_loop)]

pub mod averages;
pub mod damping;
#[cfg(feature = "mpi")]
pub mod distributed;
pub mod integrator;
pub mod interrupt;
pub mod models;
pub mod monitors;
pub mod parallel;
pub mod reference;
pub mod run;
pub mod scheme;
pub mod stability;
pub mod studies;
pub mod timing;

pub use averages::{Window, WindowMeans};
pub use damping::FrequencyDamping;
pub use integrator::{Ab3, Euler, FnSystem, Heun, Integrator, OdeSystem, Rk4, SspRk3, Workspace};
pub use models::{AleNames, ModelNames, Models};
pub use parallel::Parallelism;
pub use run::{
    BlowUp, CflAbove, Flow, MessageUnits, Observer, Quantity, RunConfig, RunStats, Simulation, SteadyState, System,
};
pub use scheme::{Scheme, UnknownScheme};
pub use timing::StageTimes;
