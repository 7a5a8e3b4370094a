//! # sph-kernel
//!
//! The physics of an SPH-ALE solver (Vila 1999; Sjah & Vincens 2017), `no_std` with `alloc`:
//! scalar and vector types generic over `f32`/`f64` and the dimension `D`, the model traits
//! ([`Kernel`], [`Eos`], [`RiemannSolver`], [`Limiter`], [`Viscosity`]) with their standard
//! implementations, particle storage as a structure of arrays, cell-list neighbour search with
//! periodic images, and the semi-discrete operator [`SphAle`] in a fixed, Lagrangian or ALE
//! [`Frame`], with wall elements that may move as rigid bodies ([`SphAle::with_moving_walls`]
//! and a [`Motion`]).
//!
//! Nothing here knows about files, threads or logging. It depends only on `num-traits` (with
//! `libm`, so it builds without `std`) and, optionally, `serde`. The other crates of the
//! toolkit build on it: `sph-boundaries` (geometry and open boundaries), `sph-solvers` (time
//! integration and the run loop).
//!
//! Features:
//! - `std` (default): float maths through `std`; without it through `libm`, for targets that
//!   have no `std` (the crate itself is always `no_std` + `alloc`). With `std`, the operator's
//!   hot loops also pick AVX2 at run time where the CPU has it ([`Isa`]).
//! - `serde`: `Serialize`/`Deserialize` for the equation-of-state parameters ([`Tait`],
//!   [`LinearEos`]).
//!
//! A new model is a type that implements one of the traits; the operator is generic over them,
//! so nothing per pair is dynamically dispatched. [`SphAle::builder`] assembles the operator
//! with the recommended models, each of which a setter replaces ([`SphAleBuilder`]).
//!
//! ```
//! use sph_kernel::*;
//! // A 2D periodic box of 8 x 8 particles at rest: the right-hand side vanishes.
//! let n = 8;
//! let dx = 1.0 / n as f64;
//! let x: Vec<Vector<f64, 2>> = (0..n * n)
//!     .map(|k| Vector([((k % n) as f64 + 0.5) * dx, ((k / n) as f64 + 0.5) * dx]))
//!     .collect();
//! let m = x.len();
//! let state = State::from_primitive(x, vec![dx * dx; m], &vec![1.0; m], &vec![Vector::zero(); m]);
//! let domain = Domain::periodic(Vector([0.0, 0.0]), Vector([1.0, 1.0]));
//! // The paper's models (acoustic Riemann solver, Morris viscosity) on the defaults (Wendland C4,
//! // van Leer, Eulerian frame).
//! let mut op = SphAle::builder(Tait::new(1.0, 10.0), domain, vec![1.5 * dx; m]).paper().mu(0.01).build();
//! let mut rhs = State::zeros(m);
//! op.rhs(0.0, &state, &mut (), &mut rhs);
//! assert!(rhs.mom.iter().all(|q| q.norm() < 1e-12));
//! ```
#![no_std]
#![warn(missing_docs)]
// Index loops over parallel structure-of-arrays fields read clearer than zipped iterators.
#![allow(clippy::needless_range_loop)]

extern crate alloc;
#[cfg(feature = "std")]
extern crate std;

pub mod bodies;
pub mod eos;
pub mod erosion;
pub mod isa;
pub mod kernel;
pub mod limiter;
pub mod neighbours;
pub mod operator;
pub mod particles;
pub mod real;
pub mod riemann;
pub mod vector;
pub mod viscosity;

pub use bodies::{Bodies, BodyError, ContactLaw, Plane, RigidBody, SpringDashpot, Touch};
pub use eos::{Eos, LinearEos, Tait};
pub use erosion::{ErodibleWalls, ErosionError, ErosionLaw, ExcessShear};
pub use isa::Isa;
pub use kernel::{CubicSpline, Kernel, WendlandC2, WendlandC4};
pub use limiter::{AnyLimiter, FirstOrder, Limiter, Minmod, Unlimited, VanLeer, WithLimiter};
pub use neighbours::{CellList, Domain};
pub use operator::{
    words, words_mut, Ale, AreaClosure, Boundary, Carried, ClosureStats, Config, Eulerian, Executor, Frame, Halo,
    Incidence, Lagrangian, Motion, MovingWalls, OpenBand, Oscillation, PairFlux, Pairs, Plain, Pose, Serial,
    SharingStats, Shifting, SphAle, SphAleBuilder, Stage, StageTimer, Translation, VerletList, WallBand, WallLoad,
    WallPairs, WallSweep, BODY_RELAXATION, DEFAULT_SKIN,
};
pub use particles::{Primitives, State, Walls};
pub use real::Real;
pub use riemann::{Acoustic, AnyRiemann, Exact, LowDissipation, RiemannSolver, Side, Star, WithRiemann};
pub use vector::{Matrix, Vector};
pub use viscosity::{AnyViscosity, FaceGradient, Inviscid, Morris, Viscosity, ViscousPair, ViscousWall, WithViscosity};
