//! # sph-boundaries
//!
//! Geometry and boundary plugins for `sph-kernel`: particle lattices and periodic boxes, wall
//! boundary elements with outward normals, non-reflecting velocity inlets and pressure outlets
//! (ghost buffers implementing [`sph_kernel::Boundary`]), the channel builder of the
//! Poiseuille case, the circular pipe in 3D ([`Pipe`]: body-fitted rings, cylinder walls, open
//! or periodic ends), the sphere in 3D ([`Sphere`]: equal-area wall elements and body-fitted
//! shells), the body-in-a-stream builders of the cylinder cases ([`BodyFlow`], a quadtree)
//! and of the sphere ([`SphereFlow`], an octree), a body in a doubly periodic box ([`BodyBox`]), the seeded
//! generator [`random::SplitMix64`] of reproducible perturbations, and the analytic Taylor-Green
//! vortex with its particle start ([`taylor_green`]) and its 3D counterpart, the decaying
//! Arnold-Beltrami-Childress flow ([`beltrami`]). Depends only on `sph-kernel`.
//!
//! No optional features. The builders return plain particle sets (positions, volumes,
//! smoothing lengths, walls and open boundaries) that a user hands to
//! [`sph_kernel::SphAle`] and, to run in time, to `sph_solvers::Simulation`.
//!
//! ```
//! use sph_boundaries::Channel;
//! use sph_kernel::{Kernel, WendlandC4};
//! // The Poiseuille channel of Sjah & Vincens (2017): L = 10H, here at H/10.
//! let channel = Channel::<f64> {
//!     length: 0.25,
//!     height: 0.025,
//!     resolution: 10,
//!     h_over_dx: 1.5,
//!     inlet_velocity: 0.004,
//!     outlet_pressure: 0.0,
//!     inlet_rho0: Some(1000.0), // impose the mass flux rho0 U
//! };
//! let set = channel.build::<WendlandC4>().unwrap();
//! assert_eq!(set.n_active, 100 * 10); // fluid particles first, then the ghosts
//! // One kernel support of ghost layers behind the inlet and the outlet.
//! let layers = (WendlandC4::radius(1.5 * set.dx) / set.dx).ceil() as usize;
//! assert_eq!(set.x.len(), set.n_active + 2 * layers * 10);
//! assert_eq!(set.open.zones.len(), 2);
//! ```
#![warn(missing_docs)]
// Index loops over parallel structure-of-arrays fields read clearer than zipped iterators.
#![allow(clippy::needless_range_loop)]

pub mod beltrami;
pub mod body;
pub mod body_box;
pub mod channel;
pub mod lattice;
pub mod open;
pub mod pipe;
pub mod random;
pub mod sphere;
pub mod sphere_flow;
mod stream;
pub mod taylor_green;
pub mod walls;

pub use body::{Body, BodyFlow, BodyFlowSet};
pub use body_box::BodyBox;
pub use channel::{Channel, ChannelSet};
pub use lattice::{cartesian, PeriodicBox};
pub use open::{FluxControl, InflowPerturbation, OpenBoundaries, OpenKind, OpenZone};
pub use pipe::Pipe;
pub use sphere::Sphere;
pub use sphere_flow::SphereFlow;
pub use walls::segment;

/// `Ok` when `v` is finite and positive, else a message naming `name`.
pub(crate) fn positive<T: sph_kernel::Real>(name: &str, v: T) -> Result<(), String> {
    if v.is_finite() && v > T::zero() {
        Ok(())
    } else {
        Err(format!("{name} = {v} must be finite and positive"))
    }
}
