//! The numerical studies of the stability chapter, as library code that a command line or a
//! test drives: the set-ups, the runs and what they measure, without presentation.
//!
//! - [`vortex`]: the Taylor-Green vortex of the stress tests on the periodic unit box
//!   (optionally drifting, disordered or forced), a run that watches conservation, the energy
//!   bound and the decay rate ([`vortex::vortex_run`]), and the provoked failures that must
//!   stop a run ([`vortex::provoke`]);
//! - [`lattice`]: the small periodic lattice in uniform flow of the linear stability analysis
//!   and of the empirical CFL sweeps;
//! - [`stress`]: the sections of the stress study built on those two (the periodic CFL sweep,
//!   the long run, disorder, extreme parameters, f32 against f64) and the comparison of
//!   disturbed-inflow histories.
//!
//! Bad parameters are reported as a [`ParamError`] naming the parameter.
//!
//! ```
//! use sph_kernel::{Eulerian, FaceGradient, LowDissipation, VanLeer, WendlandC4};
//! use sph_solvers::studies::vortex::{vortex_run, Vortex};
//! use sph_solvers::SspRk3;
//! // A coarse vortex for 50 steps: bounded, and mass conserved to round-off.
//! let v = Vortex { resolution: 8, t_end: f64::MAX, max_steps: 50, ..Vortex::default() };
//! v.validate().unwrap();
//! let o = vortex_run::<f64, _, _, _, _, _, _>(
//!     &v, WendlandC4, LowDissipation, VanLeer, FaceGradient, Eulerian, SspRk3,
//! );
//! assert!(o.blow_up.is_none() && o.steps == 50);
//! assert!(o.mass_drift < 1e-13 && o.ke_max_ratio <= 1.0 + 1e-12);
//! ```

pub mod lattice;
pub mod stress;
pub mod vortex;

use std::fmt;

/// The velocity scale of the studies' periodic boxes (the flow speed or the vortex amplitude).
pub const U: f64 = 1.0;
/// The reference density of the studies.
pub const RHO0: f64 = 1.0;
/// The side of the studies' periodic box.
pub const L_BOX: f64 = 1.0;

/// A bad study parameter: its name and what is wrong.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParamError {
    /// The parameter, as the command line spells it (`c0-over-u`).
    pub name: &'static str,
    /// What is wrong with it.
    pub message: String,
}

impl ParamError {
    /// The error for parameter `name`.
    pub fn new(name: &'static str, message: String) -> Self {
        ParamError { name, message }
    }
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.name, self.message)
    }
}

impl std::error::Error for ParamError {}

/// Checks that `value` is finite and positive.
pub fn positive(name: &'static str, value: f64) -> Result<(), ParamError> {
    if !value.is_finite() || value <= 0.0 {
        return Err(ParamError::new(
            name,
            format!("{value} must be a finite positive number"),
        ));
    }
    Ok(())
}

/// Checks that `value` lies in `[lo, hi]`.
pub fn range(name: &'static str, value: f64, lo: f64, hi: f64) -> Result<(), ParamError> {
    if !value.is_finite() || value < lo || value > hi {
        return Err(ParamError::new(
            name,
            format!("{value} is outside the accepted range [{lo}, {hi}]"),
        ));
    }
    Ok(())
}
