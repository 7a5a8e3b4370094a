//! # sph-boundaries
//!
//! Geometry and boundary plugins for `sph-kernel`: particle lattices and periodic boxes, wall
//! boundary elements with outward normals, non-reflecting velocity inlets and pressure outlets
//! (ghost buffers implementing [`sph_kernel::Boundary`]), and the channel builder of the
//! Poiseuille case. Depends only on `sph-kernel`.
#![warn(missing_docs)]
// Index loops over parallel structure-of-arrays fields read clearer than zipped iterators.
#![allow(clippy::needless_range_loop)]

pub mod channel;
pub mod lattice;
pub mod open;
pub mod walls;

pub use channel::{Channel, ChannelSet};
pub use lattice::{cartesian, PeriodicBox};
pub use open::{OpenBoundaries, OpenKind, OpenZone};
pub use walls::segment;
