//! Monitors over particle fields and wall loads: what the cases measure.
//!
//! - [`section`]: section and region means, profiles across a section, and the friction of a
//!   plane channel ([`channel_friction`]).
//! - [`pipe`]: area-weighted section means, ring-averaged radial profiles, the centreline
//!   value and the friction of a circular pipe in 3D ([`pipe_friction`]).
//! - [`body`]: the loads on a body's wall elements as force and pressure coefficients
//!   ([`BodyLoads`], one [`Sample`] per instant).
//! - [`shedding`]: the statistics of a force history: lift up-crossings, window means, rms and
//!   peaks, the mean cycle peak and the Strouhal number ([`Stats`]).
//! - [`pressure`]: the time-averaged wall pressure coefficient against the angle round a body.
//! - [`wake`]: the recirculation length behind a body and its separation angles.
//! - [`distribution`]: how evenly the particles are spread (spacing, volumes, density).
//! - [`field`]: a particle field at any point (moving-least-squares fit), the stream function
//!   of a sampled 2D velocity and the centre of a vortex.
//!
//! The items of [`section`] are also re-exported here, where they lived first.

pub mod body;
pub mod distribution;
pub mod field;
pub mod pipe;
pub mod pressure;
pub mod section;
pub mod shedding;
pub mod wake;

pub use body::{BodyLoads, Sample};
pub use field::{mls, stream_function, vortex, Sampler};
pub use pipe::{centreline, pipe_friction, ring_profile, weighted_section_mean, PipeFriction};
pub use pressure::{cp_at, fold_cp, PressureHistory};
pub use section::{channel_friction, region_mean, section_mean, section_profile, ChannelFriction, Friction};
pub use shedding::{lift_cycles, mean_cycle_peak, periodic_windows, window_stats, Stats};
pub use wake::{
    angle_from, axis_profile, axisymmetric_separation, band_means, meridional_shear, rear_distance,
    recirculation_length, separation, wall_shear, Separation,
};
