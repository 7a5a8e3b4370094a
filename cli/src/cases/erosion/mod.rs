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

mod report;

pub use report::{figure, table, write_outputs};

use super::outputs::{Outputs, Recording};
use super::{AleOnly, Case, RunOptions};
use crate::models::FrameChoice;
use crate::{CaseError, Progress};
use serde::{Deserialize, Serialize};
use sph_boundaries::{lattice::cartesian, walls::segment};
use sph_kernel::erosion::{opening, slot_erosion_time, time_to_open};
use sph_kernel::{
    Domain, ErodibleWalls, ExcessShear, Frame, Kernel, Limiter, RiemannSolver, SphAle, State, Tait, Vector, Viscosity,
    WallSweep,
};
use sph_solvers::{Flow, ModelNames, Models, RunConfig, Simulation};
use std::sync::Arc;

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
    /// Length of the periodic slot, in h0 (at least four smoothing lengths).
    #[arg(long, default_value_t = 2.0, allow_negative_numbers = true)]
    pub length: f64,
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
    /// The run ends when the half-height is this many times its initial value.
    #[arg(long, default_value_t = 2.0, allow_negative_numbers = true)]
    pub stop: f64,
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
const CHUNK: u64 = 50;

/// The volume, over its initial one, at which a particle splits in two
/// ([`SphAle::split_particles`]): the halves start at 0.8 of it.
const SPLIT_RATIO: f64 = 1.6;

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
        crate::range("length", self.length, 4.0 * self.h_over_dx * dx, 100.0)?;
        crate::range("dry-density", self.dry_density, 1e-3, 1e3)?;
        crate::range("critical", self.critical, 0.0, 1e3)?;
        crate::range("erosion-time", self.erosion_time, 1e-3, 1e7)?;
        crate::range("stop", self.stop, 1.0 + 1e-6, 10.0)?;
        crate::range("soil-depth", self.soil_depth, 0.0, 100.0)?;
        crate::range("c0-over-u", self.c0_over_u, 1.0, 1e3)?;
        crate::range("h-over-dx", self.h_over_dx, 1.0, 3.0)?;
        crate::range("t-max", self.t_max, 1e-6, 1e3)?;
        crate::range("weak-layer", self.weak_layer, 0.0, 1.0)?;
        crate::range("weak-critical", self.weak_critical, 0.0, 1e3)?;
        crate::particle_budget(
            "resolution",
            self.length / dx * self.resolution as f64 * self.stop.max(1.0),
        )?;
        Ok(())
    }

    /// The body force (the pressure gradient G over rho) of the initial mean velocity.
    fn gradient(&self) -> f64 {
        // U = G h0^2 / (3 mu) with h0 = 1, mu = 1: G = 3 U, U = Re / 2.
        1.5 * self.re
    }
}

/// The opening's history at one sample.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Sample {
    /// Time, in viscous times.
    pub t: f64,
    /// Half-height (mean of both walls' positions), in h0.
    pub half_height: f64,
    /// The quasi-steady solution's half-height.
    pub analytic: f64,
    /// The half-height of the balance with the flow's inertia.
    pub inertial: f64,
    /// Mean wall shear stress over G h0.
    pub shear: f64,
    /// Largest deviation of an element's shear from the mean, over the mean.
    pub shear_spread: f64,
    /// Soil lost by the walls.
    pub eroded: f64,
    /// Soil in suspension.
    pub suspended: f64,
    /// Total fluid mass over the slot's volume 2 h L (the mean density).
    pub mean_density: f64,
}

/// What `sph slot-erosion` reports.
#[derive(Clone, Debug, Serialize)]
pub struct SlotErosionReport {
    /// `"slot-erosion"`.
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
    /// The critical half-height, in h0.
    pub critical_half_height: f64,
    /// Final over initial opening.
    pub opening_ratio: f64,
    /// Largest relative deviation of the half-height from the quasi-steady solution.
    pub opening_error: f64,
    /// Largest relative deviation from the balance with the flow's inertia.
    pub opening_error_inertial: f64,
    /// Relative drift of the soil balance: |suspended - eroded| / eroded at the end.
    pub soil_mass_error: f64,
    /// Largest deviation of the mean density from 1 over the run.
    pub mean_density_drift: f64,
    /// Largest particle density deviation from 1 at the end.
    pub density_variation: f64,
    /// Largest particle volume over the initial one, at the end.
    pub volume_growth: f64,
    /// Wall shear at the end over G h (force balance: 1 in a quasi-steady flow).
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
    /// the depth of the upper-wall element above it, in h0.
    #[serde(skip)]
    pub wall_profile: Vec<[f64; 3]>,
}

/// The elements of the lower wall `x` (ordered along the slot of length `length`) in its
/// centred fraction `fraction`: the weak layer.
fn weak_layer(x: &[Vector<f64, 2>], length: f64, fraction: f64) -> std::ops::Range<usize> {
    let (a, b) = (0.5 * length * (1.0 - fraction), 0.5 * length * (1.0 + fraction));
    let start = x.partition_point(|q| q[0] < a);
    let end = x.partition_point(|q| q[0] < b);
    if fraction > 0.0 {
        start..end.max(start + 1).min(x.len())
    } else {
        start..start
    }
}

/// The balance with the flow's inertia, `h' = (h - h_c) / (t_er + h^2)` (viscous time units),
/// integrated from `t0, h0` to `t` by RK4 in steps of at most `t_er / 1000`.
fn inertial(t0: f64, h0: f64, t: f64, hc: f64, ter: f64) -> f64 {
    let f = |h: f64| (h - hc).max(0.0) / (ter + h * h);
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

impl Case<f64> for SlotErosion {
    const NAME: &'static str = "slot-erosion";
    const FIXED_REASON: &'static str =
        "the slot's walls recede: it runs in the ALE frame only (--frame ale, the default)";
    const DEFAULT_FRAME: FrameChoice = FrameChoice::Ale;
    const WALL_SWEEP: WallSweep = WallSweep::Normal;
    type Params = SlotErosion;
    type Report = SlotErosionReport;
    type Frames = AleOnly;

    fn run<K, F, R, L, V>(
        p: &SlotErosion,
        models: &Models<R, L, V>,
        options: &RunOptions,
    ) -> Result<SlotErosionReport, CaseError>
    where
        K: Kernel,
        F: Frame,
        R: RiemannSolver<f64>,
        L: Limiter,
        V: Viscosity<f64, 2>,
    {
        p.validate()?;
        options.validate()?;
        super::refuse_state_outputs(
            options,
            "is not available for the slot erosion test yet: checkpoints have no place for the walls' \
             depths and the suspended soil, and the recordings draw fixed walls only",
        )?;
        let cfl = p.cfl.unwrap_or_else(|| models.integrator.default_cfl(DEFAULT_CFL));
        crate::models::check_cfl(models.integrator, cfl)?;
        let (rho0, mu) = (1.0, 1.0);
        let g = p.gradient();
        let tau0 = rho0 * g;
        let tau_c = p.critical * tau0;
        let hc = p.critical;
        let ter = p.erosion_time;
        let k_er = p.dry_density / (ter * rho0 * g);
        debug_assert!((slot_erosion_time(p.dry_density, k_er, rho0 * g) - ter).abs() < 1e-9 * ter);
        let ny = p.resolution;
        let dx = 2.0 / ny as f64;
        let nx = (p.length / dx).round().max(1.0) as usize;
        let length = nx as f64 * dx;
        let x = cartesian(Vector([0.0, -1.0]), [nx, ny], dx);
        let n = x.len();
        let mut walls = segment(Vector([0.0, -1.0]), Vector([length, -1.0]), dx, Vector([0.0, -1.0]));
        let bottom = walls.len();
        walls.extend(&segment(
            Vector([0.0, 1.0]),
            Vector([length, 1.0]),
            dx,
            Vector([0.0, 1.0]),
        ));
        let reach = 1.0 + p.soil_depth;
        let mut domain = Domain::open(Vector([0.0, -reach]), Vector([length, reach]));
        domain.periodic = [true, false];
        // The fastest flow, at the stop opening: U_max = G h^2 / (2 mu).
        let u_top = g * p.stop.max(1.0).powi(2) / (2.0 * mu);
        let eos = Tait::new(rho0, p.c0_over_u * u_top);
        let u0: Vec<Vector<f64, 2>> = x
            .iter()
            .map(|q| Vector([g / (2.0 * mu) * (1.0 - q[1] * q[1]), 0.0]))
            .collect();
        let mut state = State::from_primitive(x, vec![dx * dx; n], &vec![rho0; n], &u0);
        let h = p.h_over_dx * dx;
        let law = Arc::new(ExcessShear {
            coefficient: k_er,
            critical_stress: tau_c,
        });
        // The wall shear averaged over a kernel support along each wall; the weak layer (if
        // any) a set of its own in the lower wall.
        let smoothing = K::radius(h);
        let layer = weak_layer(&walls.x[..bottom], length, p.weak_layer);
        let weak = Arc::new(ExcessShear {
            coefficient: k_er,
            critical_stress: p.weak_critical * tau0,
        });
        let set = |r: std::ops::Range<usize>, law: Arc<ExcessShear<f64>>| {
            ErodibleWalls::plane(r, p.dry_density, law).with_smoothing(smoothing)
        };
        let mut sets: Vec<_> = [0..layer.start, layer.clone(), layer.end..bottom]
            .into_iter()
            .zip([law.clone(), weak, law.clone()])
            .filter(|(r, _)| !r.is_empty())
            .map(|(r, l)| set(r, l))
            .collect();
        sets.push(set(bottom..walls.len(), law));
        let builder = SphAle::builder(eos, domain, vec![h; n])
            .kernel(K::default())
            .frame(models.frame::<F>());
        let mut op = models
            .operator(builder, mu)
            .walls(walls.clone())
            .build()
            .with_erodible_walls(sets)
            .map_err(|e| CaseError::input("frame", e.to_string()))?;
        op.config.gravity = Vector([g, 0.0]);
        op.erosion_start(&mut state);
        let mut sim = Simulation::new(op, (), state);
        super::outputs::prepare(&mut sim, options)?;
        let names = models.names_in::<f64, 2, K, F>();
        let t_end = p.t_max * ter;
        let run_cfg = RunConfig {
            cfl,
            ..RunConfig::until(t_end, p.c0_over_u * u_top)
        };
        let m = walls.len();
        // Each sample evaluates the right-hand side at the state, so that the wall shear is the
        // state's (the last evaluation of a step is one of its stages).
        let mut ds = State::zeros(n);
        let mut sample = |sim: &mut Simulation<f64, 2, K, Tait<f64>, R, L, V, F, ()>| {
            sim.op.rhs(sim.t, &sim.state, &mut (), &mut ds);
            let s = &sim.state;
            let t = sim.t;
            let half = 1.0 + s.erosion.iter().sum::<f64>() / m as f64;
            let (shear, _) = sim.op.erosion_rates();
            let mean = shear.iter().sum::<f64>() / m as f64;
            let spread = shear.iter().map(|x| (x - mean).abs()).fold(0.0, f64::max) / mean.max(1e-300);
            Sample {
                t,
                half_height: half,
                analytic: opening(t, 1.0, hc, ter),
                inertial: inertial(0.0, 1.0, t, hc, ter),
                shear: mean / tau0,
                shear_spread: spread,
                eroded: sim.op.eroded_soil(s),
                suspended: s.soil.iter().sum(),
                mean_density: s.total_mass() / (2.0 * half * length),
            }
        };
        let mut history = Vec::new();
        let progress = Progress::new(options.progress, t_end / ter, "slot erosion");
        // No walls file (the walls recede) and no vorticity (its smoothing lengths would not
        // follow the particles that split).
        let mut out = Outputs::new(options, n, eos, 1.0, sph_io::visual::Recorder::off());
        out.record::<f64, K, 2>(sim.t, sim.step, &sim.state);
        let mut opened = false;
        let mut eroded_through = None;
        let clock = std::time::Instant::now();
        let run = {
            let mut rec = Recording::<_, K>::new(&mut out);
            sim.run_monitored(models.integrator, &run_cfg, CHUNK, None, &mut rec, |sim, rec| {
                if sim.op.split_particles(&mut sim.state, SPLIT_RATIO) > 0 {
                    sim.workspace.reset();
                    rec.outputs.set_active(sim.state.len());
                }
                let row = sample(sim);
                history.push(row);
                progress.set(sim.t / ter);
                progress.message(format!(
                    "h/h0 {:.4} (analytic {:.4}), tau/(G h) {:.4}",
                    row.half_height,
                    row.analytic,
                    row.shear / row.half_height
                ));
                if let Err(e) = sim.op.erosion_check(&sim.state) {
                    eroded_through = Some(e);
                    return Flow::Stop;
                }
                if row.half_height >= p.stop {
                    opened = true;
                    return Flow::Stop;
                }
                Flow::Continue
            })
        };
        out.finish(&sim, &run);
        let wall_time_s = clock.elapsed().as_secs_f64();
        progress.finish();
        let stats = match run {
            Ok(stats) => stats,
            Err(b) => {
                return Err(super::outputs::save_last_good_as(
                    &sim,
                    options.last_good.as_deref(),
                    b,
                    false,
                ))
            }
        };
        if let Some(e) = &eroded_through {
            eprintln!("warning: {e} at t = {:.4} viscous times: the run stopped there", sim.t);
        }
        let last = sample(&mut sim);
        history.push(last);
        let s = &sim.state;
        let rel = |a: f64, b: f64| (a - b).abs() / b;
        let opening_error = history
            .iter()
            .map(|r| rel(r.half_height, r.analytic))
            .fold(0.0, f64::max);
        let opening_error_inertial = history
            .iter()
            .map(|r| rel(r.half_height, r.inertial))
            .fold(0.0, f64::max);
        let depth = &s.erosion;
        let wall_profile: Vec<[f64; 3]> = (0..bottom)
            .map(|k| [walls.x[k][0], depth[k], depth.get(bottom + k).copied().unwrap_or(0.0)])
            .collect();
        let mean = |r: &mut dyn Iterator<Item = f64>| {
            let (sum, count) = r.fold((0.0, 0usize), |(s, c), d| (s + d, c + 1));
            (count > 0).then(|| sum / count as f64)
        };
        let (weak_layer_depth, depth_elsewhere) = if layer.is_empty() {
            (None, None)
        } else {
            (
                mean(&mut depth[layer.clone()].iter().copied()),
                mean(&mut (0..bottom).filter(|k| !layer.contains(k)).map(|k| depth[k])),
            )
        };
        let soil_mass_error = if last.eroded > 0.0 {
            rel(last.suspended, last.eroded)
        } else {
            last.suspended.abs()
        };
        Ok(SlotErosionReport {
            case: "slot-erosion",
            re: p.re,
            resolution: p.resolution,
            particles: n,
            steps: sim.step,
            wall_time_s,
            particle_steps_per_s: n as f64 * sim.step as f64 / wall_time_s.max(1e-9),
            regime: if stats.interrupted {
                "interrupted"
            } else if eroded_through.is_some() {
                "eroded-through"
            } else if opened {
                "opened"
            } else {
                "unconverged"
            },
            t_end: sim.t,
            t_over_erosion_time: sim.t / ter,
            erosion_time: ter,
            critical_half_height: hc,
            opening_ratio: last.half_height,
            opening_error,
            opening_error_inertial,
            soil_mass_error,
            mean_density_drift: history.iter().map(|r| (r.mean_density - 1.0).abs()).fold(0.0, f64::max),
            density_variation: (0..s.len()).map(|i| (s.rho(i) / rho0 - 1.0).abs()).fold(0.0, f64::max),
            volume_growth: s.vol.iter().copied().fold(0.0, f64::max) / (dx * dx),
            particles_end: s.len(),
            shear_balance: last.shear / last.half_height,
            analytic_stop_time: time_to_open(p.stop, 1.0, hc, ter),
            weak_layer_depth,
            depth_elsewhere,
            models: names,
            cfl,
            history,
            wall_profile,
        })
    }
}

named_entry_points!(SlotErosion, SlotErosionReport);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_inertial_balance_lags_the_quasi_steady_solution_by_the_viscous_time() {
        // With t_er much longer than h^2/nu the two agree; the inertia delays the opening.
        let (hc, ter) = (0.5, 500.0);
        let t = ter * 3f64.ln();
        assert!((opening(t, 1.0, hc, ter) - 2.0).abs() < 1e-12);
        let h = inertial(0.0, 1.0, t, hc, ter);
        assert!(h < 2.0 && h > 1.99, "{h}");
        // Without inertia (a vanishing viscous time against t_er) it is the analytic one.
        let h = inertial(0.0, 1.0, 1e6 * 3f64.ln(), hc, 1e6);
        assert!((h - 2.0).abs() < 1e-6, "{h}");
    }
}
