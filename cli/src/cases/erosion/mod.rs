//! The erosion tests: the slot (2D, here and in `slot`) and the hole (3D, in `hole`), run by
//! one loop (`run`).
//!
//! The slot erosion test in a periodic slot (`sph slot-erosion`): flow between two erodible
//! plane walls, driven by a body force `g` (the pressure gradient `G = rho g` of a long slot),
//! eroding them by the excess-shear law ([`sph_kernel::erosion`]). Force balance holds the wall
//! shear at `tau = G h` at every half-height `h`, so the opening grows exponentially from the
//! critical half-height `h_c = tau_c / G` with the erosion time `t_er = rho_d / (k_er G)`:
//! `h(t) = h_c + (h0 - h_c) exp(t / t_er)` ([`sph_kernel::erosion::opening`]).
//!
//! Lengths are in the initial half-height `h0`, times in the viscous time `h0^2 / nu`, the fluid
//! density is 1. The flow starts as the steady Poiseuille profile of the initial slot; `t_er`
//! and `tau_c` are given relative to the viscous time and the initial wall shear. The quasi-steady
//! solution holds while the flow keeps up with the walls: the momentum the widening flow gains
//! takes `G h^2 h' / nu` from the shear, so the report also integrates
//! `h' = (h - h_c) / (t_er + h^2 / nu)`, the balance with that inertia, to show how far the
//! run's `t_er` is from the quasi-steady limit.

mod hole;
mod lubrication;
mod open;
mod report;
mod run;
mod slot;

pub use hole::HoleErosion;
pub use report::{figure, table, write_outputs};

use crate::CaseError;
use serde::{Deserialize, Serialize};
use sph_solvers::ModelNames;

/// Parameters of the slot erosion run: the flags of `sph slot-erosion` and the `[parameters]`
/// of a scene file, with one set of defaults.
#[derive(Clone, Debug, PartialEq, clap::Args, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
#[group(id = "slot-erosion-parameters")]
pub struct SlotErosion {
    /// Reynolds number rho U (2 h0) / mu on the initial mean velocity U and opening 2 h0.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub re: f64,
    /// Particles across the initial opening 2 h0.
    #[arg(long, default_value_t = 16)]
    pub resolution: usize,
    /// Length of the periodic slot, or of an open slot's erodible sample, in h0 (at least
    /// four smoothing lengths) [default: 2 periodic, 8 with --open].
    #[arg(long, allow_negative_numbers = true)]
    pub length: Option<f64>,
    /// Drive the flow by a pressure drop between an inlet and an outlet (a pressure held at
    /// each end) instead of a body force along a periodic slot: rigid walls of `--entry` h0 at
    /// each end, the erodible sample of `--length` h0 between them.
    #[arg(long)]
    pub open: bool,
    /// The rigid walls' length at each end of an open slot, in h0 (at least four kernel
    /// supports, so that the particles the open boundaries hold are clear of the sample).
    #[arg(long, default_value_t = 3.0, allow_negative_numbers = true)]
    pub entry: f64,
    /// The length, in h0, over which an open slot's erodibility rises from 0 at each rigid end
    /// to 1 (a smoothstep), so that the wall stays continuous where the sample meets the
    /// rigid walls.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub taper: f64,
    /// The soil's dry density over the fluid's.
    #[arg(long, default_value_t = 1.6, allow_negative_numbers = true)]
    pub dry_density: f64,
    /// The critical shear stress over the initial wall shear G h0 (at or above 1 nothing erodes).
    #[arg(long, default_value_t = 0.5, allow_negative_numbers = true)]
    pub critical: f64,
    /// The erosion time rho_d / (k_er G), in viscous times h0^2 / nu (long against the viscous
    /// time, so that the flow keeps up with the walls).
    #[arg(long, default_value_t = 500.0, allow_negative_numbers = true)]
    pub erosion_time: f64,
    /// The run ends when the half-height is this many times its initial value [default: 2
    /// periodic; 1.5 with --open, whose throttled sample stops eroding near 2 with the default
    /// lengths].
    #[arg(long, allow_negative_numbers = true)]
    pub stop: Option<f64>,
    /// Soil behind each wall, in h0: a wall that erodes through it stops the run.
    #[arg(long, default_value_t = 2.0, allow_negative_numbers = true)]
    pub soil_depth: f64,
    /// Sound speed over the largest velocity the run reaches (at the stop opening).
    #[arg(long, default_value_t = 10.0, allow_negative_numbers = true)]
    pub c0_over_u: f64,
    /// Smoothing length over particle spacing.
    #[arg(long, default_value_t = 1.5, allow_negative_numbers = true)]
    pub h_over_dx: f64,
    /// Acoustic CFL number [default: 0.8; 0.6 with --integrator heun, 0.2 with ab3].
    #[arg(long, allow_negative_numbers = true)]
    pub cfl: Option<f64>,
    /// Longest run, in erosion times (a slot at or below its critical opening never reaches the
    /// stop).
    #[arg(long, default_value_t = 3.0, allow_negative_numbers = true)]
    pub t_max: f64,
    /// A weak layer in the lower wall: the fraction of its length, centred, whose soil has the
    /// critical stress `--weak-critical` (0: none, the uniform slot of the analytic solution).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub weak_layer: f64,
    /// The weak layer's critical shear stress over the initial wall shear G h0.
    #[arg(long, default_value_t = 0.25, allow_negative_numbers = true)]
    pub weak_critical: f64,
}

impl Default for SlotErosion {
    fn default() -> Self {
        crate::defaults()
    }
}

/// The CFL number without `--cfl` (with SSP-RK3).
pub const DEFAULT_CFL: f64 = 0.8;

/// Steps between two samples.
pub(super) const CHUNK: u64 = 50;

/// The volume, over its initial one, at which a particle splits in two
/// ([`SphAle::split_particles`]): the halves start at 0.8 of it.
pub(super) const SPLIT_RATIO: f64 = 1.6;

impl SlotErosion {
    /// Checks the parameters, naming the first bad one.
    pub fn validate(&self) -> Result<(), CaseError> {
        crate::range("re", self.re, 1e-3, 100.0)?;
        if self.resolution < 4 || !self.resolution.is_multiple_of(2) {
            return Err(CaseError::input(
                "resolution",
                format!(
                    "{} must be even and at least 4 (particles across the opening)",
                    self.resolution
                ),
            ));
        }
        let dx = 2.0 / self.resolution as f64;
        let length = self.sample_length();
        crate::range("length", length, 4.0 * self.h_over_dx * dx, 100.0)?;
        if self.open {
            // The open band's reach: four supports of the Wendland kernel (2 h).
            let reach = 4.0 * 2.0 * self.h_over_dx * dx;
            crate::range("entry", self.entry, reach, 100.0)?;
            crate::range("taper", self.taper, 0.0, 0.5 * length)?;
            if self.weak_layer > 0.0 {
                return Err(CaseError::input(
                    "weak-layer",
                    "a weak layer is built in the periodic slot only (drop --open or --weak-layer)".into(),
                ));
            }
        }
        crate::range("dry-density", self.dry_density, 1e-3, 1e3)?;
        crate::range("critical", self.critical, 0.0, 1e3)?;
        crate::range("erosion-time", self.erosion_time, 1e-3, 1e7)?;
        crate::range("stop", self.stop(), 1.0 + 1e-6, 10.0)?;
        crate::range("soil-depth", self.soil_depth, 0.0, 100.0)?;
        crate::range("c0-over-u", self.c0_over_u, 1.0, 1e3)?;
        crate::range("h-over-dx", self.h_over_dx, 1.0, 3.0)?;
        crate::range("t-max", self.t_max, 1e-6, 1e3)?;
        crate::range("weak-layer", self.weak_layer, 0.0, 1.0)?;
        crate::range("weak-critical", self.weak_critical, 0.0, 1e3)?;
        crate::particle_budget(
            "resolution",
            self.total_length() / dx * self.resolution as f64 * self.stop().max(1.0),
        )?;
        Ok(())
    }

    /// The periodic slot's length, or an open slot's sample's, in h0.
    pub fn sample_length(&self) -> f64 {
        self.length.unwrap_or(if self.open { 8.0 } else { 2.0 })
    }

    /// The opening at which the run ends.
    pub fn stop(&self) -> f64 {
        self.stop.unwrap_or(if self.open { 1.5 } else { 2.0 })
    }

    /// The whole slot's length, in h0: the sample and an open slot's rigid ends.
    pub fn total_length(&self) -> f64 {
        self.sample_length() + if self.open { 2.0 * self.entry } else { 0.0 }
    }

    /// The body force (the pressure gradient G over rho) of the initial mean velocity
    /// `U = G a0^2 / (k mu)` (`k = 3` in a slot of half-height `a0`, 8 in a pipe of radius
    /// `a0`), with `a0 = 1`, `mu = 1` and `U = Re / 2` (Re on the opening `2 a0`).
    fn gradient(&self, k: f64) -> f64 {
        k * 0.5 * self.re
    }

    /// Why the outputs that checkpoint the state are refused, for the test named `test`.
    fn refusal(&self, test: &str) -> String {
        format!(
            "is not available for the {test} erosion test yet: its run loop neither writes nor reads checkpoints \
             (of the walls' depths and the suspended soil)"
        )
    }
}

/// The opening's history at one sample.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Sample {
    /// Time, in viscous times.
    pub t: f64,
    /// The opening (the half-height, mean of both walls; the radius, mean round the pipe), in
    /// its initial value.
    pub opening: f64,
    /// The quasi-steady solution's opening.
    pub analytic: f64,
    /// The opening of the balance with the flow's inertia.
    pub inertial: f64,
    /// The reference model's opening (the open slot's lubrication theory), if any.
    pub reference: Option<f64>,
    /// Mean wall shear stress over the initial one of the force balance (G h0, G R0 / 2).
    pub shear: f64,
    /// Largest deviation of an element's shear from the mean, over the mean.
    pub shear_spread: f64,
    /// Soil lost by the walls.
    pub eroded: f64,
    /// Soil in suspension.
    pub suspended: f64,
    /// Soil carried out through the open boundaries.
    pub outflow: f64,
    /// Total fluid mass over the fluid's volume (2 h L, pi R^2 L): the mean density.
    pub mean_density: f64,
}

/// What `sph slot-erosion` reports.
#[derive(Clone, Debug, Serialize)]
pub struct SlotErosionReport {
    /// `"slot-erosion"` or `"hole-erosion"`.
    pub case: &'static str,
    /// Reynolds number of the initial flow.
    pub re: f64,
    /// Particles across the initial opening.
    pub resolution: usize,
    /// Particles at the start.
    pub particles: usize,
    /// Particles at the end (they split as the slot opens).
    pub particles_end: usize,
    /// Steps taken.
    pub steps: u64,
    /// Wall time of the run, s.
    pub wall_time_s: f64,
    /// Particle-steps per second.
    pub particle_steps_per_s: f64,
    /// How the run ended: `opened` (reached the stop opening), `eroded-through` (a wall reached
    /// the end of its soil), `unconverged` (`t_max`), `interrupted`.
    pub regime: &'static str,
    /// Final time, in viscous times.
    pub t_end: f64,
    /// Final time over the erosion time.
    pub t_over_erosion_time: f64,
    /// The erosion time, in viscous times.
    pub erosion_time: f64,
    /// The critical opening over the initial one.
    pub critical_opening: f64,
    /// Final over initial opening.
    pub opening_ratio: f64,
    /// Largest relative deviation of the opening from the quasi-steady solution.
    pub opening_error: f64,
    /// Largest relative deviation from the balance with the flow's inertia.
    pub opening_error_inertial: f64,
    /// The reference model's final opening (the open slot's lubrication theory; `None`
    /// elsewhere).
    pub opening_reference: Option<f64>,
    /// Largest relative deviation of the opening from the reference model over the run.
    pub opening_error_reference: Option<f64>,
    /// The smallest and largest depth of the measured elements at the end (in the initial
    /// opening), and where along the slot or pipe the largest is.
    pub depth_min: f64,
    /// See `depth_min`.
    pub depth_max: f64,
    /// See `depth_min`.
    pub deepest_at: f64,
    /// Relative drift of the soil balance: |suspended + outflow - eroded| / eroded at the end.
    pub soil_mass_error: f64,
    /// The soil the walls have given the fluid at the end (mass per unit length in 2D).
    pub soil_eroded: f64,
    /// The soil in suspension at the end.
    pub soil_suspended: f64,
    /// The soil carried out through the open boundaries at the end (0 in a periodic test).
    pub soil_outflow: f64,
    /// The pressure drop between the inlet and the outlet (0 in a periodic test).
    pub pressure_drop: f64,
    /// The soil the walls have given the fluid against the volume their elements have swept
    /// at their depths (times `rho_d`), relative: the time integration's error of a wall whose
    /// areas grow with its depth, zero to round-off on plane walls.
    pub swept_soil_error: f64,
    /// Largest deviation of the mean density from 1 over the run.
    pub mean_density_drift: f64,
    /// Largest particle density deviation from 1 at the end.
    pub density_variation: f64,
    /// Largest particle volume over the initial one, at the end.
    pub volume_growth: f64,
    /// Wall shear at the end over the force balance's (G h, G R / 2: 1 in a quasi-steady flow).
    pub shear_balance: f64,
    /// The time the quasi-steady solution takes to the stop opening, in viscous times.
    pub analytic_stop_time: Option<f64>,
    /// The weak layer's mean depth at the end, in h0 (`None` without one).
    pub weak_layer_depth: Option<f64>,
    /// The mean depth of the rest of the lower wall at the end, in h0 (`None` without a weak
    /// layer).
    pub depth_elsewhere: Option<f64>,
    /// Models used.
    pub models: ModelNames,
    /// CFL number.
    pub cfl: f64,
    /// The history.
    #[serde(skip)]
    pub history: Vec<Sample>,
    /// The walls at the end: each lower-wall element's position along the slot, its depth and
    /// the depth of the upper-wall element above it; each slice of the pipe's position, its mean
    /// depth and the spread of depths round it (in the initial opening).
    #[serde(skip)]
    pub wall_profile: Vec<[f64; 3]>,
    /// The reference model's depth at each row of `wall_profile` (empty without one).
    #[serde(skip)]
    pub reference_profile: Vec<f64>,
}

/// The balance with the flow's inertia, `a' = (a - a_c) / (t_er + k a^2)` (viscous time units;
/// `k = 1` for a slot's half-height, 1/2 for a pipe's radius), integrated from `t0, a0` to `t`
/// by RK4 in steps of at most `t_er / 1000`.
fn inertial(t0: f64, h0: f64, t: f64, hc: f64, ter: f64, k: f64) -> f64 {
    let f = |h: f64| (h - hc).max(0.0) / (ter + k * h * h);
    let n = (((t - t0) / (ter / 1000.0)).ceil() as usize).max(1);
    let dt = (t - t0) / n as f64;
    let mut h = h0;
    for _ in 0..n {
        let k1 = f(h);
        let k2 = f(h + 0.5 * dt * k1);
        let k3 = f(h + 0.5 * dt * k2);
        let k4 = f(h + dt * k3);
        h += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    h
}

named_entry_points!(SlotErosion, SlotErosionReport);

/// The hole erosion test's entry points by model names.
pub mod hole_entry {
    use super::{HoleErosion, SlotErosionReport};
    named_entry_points!(HoleErosion, SlotErosionReport, 3);
}

#[cfg(test)]
mod tests {
    use super::*;
    use sph_kernel::erosion::opening;

    #[test]
    fn the_inertial_balance_lags_the_quasi_steady_solution_by_the_viscous_time() {
        // With t_er much longer than h^2/nu the two agree; the inertia delays the opening.
        let (hc, ter) = (0.5, 500.0);
        let t = ter * 3f64.ln();
        assert!((opening(t, 1.0, hc, ter) - 2.0).abs() < 1e-12);
        let h = inertial(0.0, 1.0, t, hc, ter, 1.0);
        assert!(h < 2.0 && h > 1.99, "{h}");
        // Without inertia (a vanishing viscous time against t_er) it is the analytic one.
        let h = inertial(0.0, 1.0, 1e6 * 3f64.ln(), hc, 1e6, 1.0);
        assert!((h - 2.0).abs() < 1e-6, "{h}");
    }
}
