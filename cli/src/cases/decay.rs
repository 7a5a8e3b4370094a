//! A decaying periodic flow with an exact solution, in any dimension: the run, the observer, the
//! report and its table shared by the 2D Taylor-Green vortex ([`super::taylor_green`]) and the
//! 3D Arnold-Beltrami-Childress flow ([`super::beltrami`]).
//!
//! The measure is the decay rate `b` of the velocity, the least-squares slope of `ln(KE)/2`
//! over every step, against the flow's analytic rate, with the L1 velocity error at the end and
//! the particle distribution (smallest spacing, volume spread) sampled over the run.

use super::outputs::Outputs;
use super::RunOptions;
use crate::visual::{box_edges, Recorder, Scales, Scene};
use crate::{CaseError, Progress};
use serde::{Deserialize, Serialize};
use sph_boundaries::PeriodicBox;
use sph_io::run::{CaseInfo, Session};
use sph_kernel::{Eos, Frame, Kernel, Limiter, Real, RiemannSolver, SphAle, State, Tait, Viscosity};
use sph_solvers::monitors::distribution::{density_spread, distribution, slope, DistributionSample};
use sph_solvers::{Flow, ModelNames, Models, Observer, RunConfig, Simulation};

/// A periodic flow of a cube of side `length` whose velocity decays exactly as `e^{bt}`.
pub trait DecayingFlow<const D: usize> {
    /// The flow's name in the table's title.
    const TITLE: &'static str;
    /// Velocity amplitude.
    fn u0(&self) -> f64;
    /// Reference density.
    fn rho0(&self) -> f64;
    /// Side of the periodic box.
    fn length(&self) -> f64;
    /// Dynamic viscosity.
    fn mu(&self) -> f64;
    /// The analytic velocity decay rate `b` (negative).
    fn decay_rate(&self) -> f64;
    /// The state at `t = 0` on `lattice`.
    fn start<T: Real>(&self, lattice: &PeriodicBox<T, D>, eos: &Tait<T>) -> State<T, D>;
    /// The L1 velocity error of `s` at time `t`, relative to the amplitude.
    fn l1_error<T: Real>(&self, s: &State<T, D>, t: f64) -> f64;
}

/// What a decay run is given besides the flow: the numerical parameters of the case.
#[derive(Clone, Copy, Debug)]
pub struct DecaySettings {
    /// The case's name, as its reports spell it.
    pub case: &'static str,
    /// Particles per side.
    pub resolution: usize,
    /// Reynolds number.
    pub re: f64,
    /// Sound speed over the velocity amplitude.
    pub c0_over_u: f64,
    /// Smoothing length over spacing.
    pub h_over_dx: f64,
    /// Acoustic CFL number.
    pub cfl: f64,
    /// Run length in velocity e-folding times `1/|b|`.
    pub efoldings: f64,
}

/// The checks of a decaying periodic flow's parameters, naming the first bad one: at least 8
/// particles per side of the `shape` (box or cube) of dimension `dimension`, within the particle
/// budget, and `[re, c0_over_u, efoldings, h_over_dx]` and `cfl` in their ranges.
pub fn validate(
    dimension: i32,
    shape: &str,
    resolution: usize,
    [re, c0_over_u, efoldings, h_over_dx]: [f64; 4],
    cfl: Option<f64>,
) -> Result<(), CaseError> {
    if resolution < 8 {
        return Err(CaseError::input(
            "resolution",
            format!("{resolution} is below 8 particles per side (the kernel support must fit in half the {shape})"),
        ));
    }
    crate::particle_budget("resolution", (resolution as f64).powi(dimension))?;
    crate::positive("re", re)?;
    crate::positive("c0-over-u", c0_over_u)?;
    crate::positive("efoldings", efoldings)?;
    crate::range("h-over-dx", h_over_dx, 1.0, 2.5)?;
    if let Some(cfl) = cfl {
        crate::range("cfl", cfl, 1e-6, crate::MAX_CFL)?;
    }
    Ok(())
}

/// What the run measured.
#[derive(Clone, Debug, Serialize)]
pub struct DecayReport {
    /// `"taylor-green"` or `"beltrami"`.
    pub case: &'static str,
    /// The flow's name, as the table's title gives it.
    #[serde(skip)]
    pub title: &'static str,
    /// The dimension (2 or 3).
    pub dimension: usize,
    /// Particles per side.
    pub resolution: usize,
    /// Particle count.
    pub particles: usize,
    /// Time steps (of all the sessions of a resumed run).
    pub steps: u64,
    /// Wall-clock time of the time loop (s; of all the sessions of a resumed run).
    pub wall_time_s: f64,
    /// How the run ended: `done` (at the end time) or `interrupted` (by a signal; a checkpoint
    /// was written for `--resume`, and the figures are those of the run so far).
    pub regime: &'static str,
    /// Wall time per stage of the right-hand side over the time loop.
    pub stages: Vec<crate::StageTime>,
    /// Measured decay rate `b` of the velocity (least-squares slope of ln(KE)/2).
    pub decay_rate: f64,
    /// The analytic decay rate.
    pub analytic_decay_rate: f64,
    /// `|b_measured / b_analytic - 1|`.
    pub decay_rate_error: f64,
    /// L1 velocity error relative to the amplitude at the end.
    pub velocity_l1_error: f64,
    /// Reynolds number.
    pub re: f64,
    /// End time.
    pub t_end: f64,
    /// Fluid pairs.
    pub pairs: usize,
    /// The models used, by name.
    pub models: ModelNames,
    /// The acoustic CFL number used.
    pub cfl: f64,
    /// Right-hand-side evaluations.
    pub evaluations: u64,
    /// Neighbour searches: 1 in the Eulerian frame; in a moving frame the searches of its
    /// Verlet list in this session (a resumed run searches afresh), so that
    /// `neighbour_searches / evaluations` is the share of evaluations that rebuild the lists.
    pub neighbour_searches: u64,
    /// Particle-steps per second of wall time.
    pub particle_steps_per_s: f64,
    /// Largest density spread `(max rho - min rho) / rho0` over the steps of the run.
    pub density_variation: f64,
    /// Smallest particle distance over the initial spacing, over the [`Self::distribution`]
    /// samples (1 on the lattice; a clumping run drives it towards 0).
    pub min_spacing: f64,
    /// The particle distribution sampled over the run (about 40 samples).
    pub distribution: Vec<DistributionSample>,
    /// Kinetic energy after every step, `(t, KE)` in L/U and rho U^2 L^D (`energy.csv`).
    #[serde(skip)]
    pub energy: Vec<(f64, f64)>,
}

/// What the observer has measured so far: what a checkpoint keeps for a resume.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct Measured {
    /// `(t, KE)` after every step.
    samples: Vec<(f64, f64)>,
    /// The next distribution sample's time, and the samples.
    next: f64,
    dist: Vec<DistributionSample>,
    density_variation: f64,
}

struct Energy<'a, T: Real, K, const D: usize> {
    m: Measured,
    /// Time between distribution samples.
    every: f64,
    domain: sph_kernel::Domain<T, D>,
    dx: T,
    rho0: f64,
    progress: &'a Progress,
    outputs: Outputs<Tait<T>>,
    kernel: core::marker::PhantomData<K>,
}

impl<T: Real, K: Kernel, const D: usize> Observer<T, D> for Energy<'_, T, K, D> {
    fn observe(&mut self, t: T, step: u64, s: &State<T, D>) -> Flow {
        self.outputs.record::<T, K, D>(t, step, s);
        let (t, e) = (t.to_f64_(), s.kinetic_energy().to_f64_());
        let m = &mut self.m;
        m.samples.push((t, e));
        m.density_variation = m.density_variation.max(density_spread(s, self.rho0));
        if t >= m.next {
            m.dist.push(distribution(t, s, &self.domain, self.dx, self.rho0));
            m.next += self.every;
        }
        self.progress.set(t);
        self.outputs.visual.monitors(t, step, &[("kinetic_energy", e)]);
        Flow::Continue
    }
}

/// The Rerun scene of the periodic box of side `length` (the flow's units) that `set` fills
/// with `n` particles, with colour ranges `scales`.
fn box_scene<const D: usize>(set: &DecaySettings, n: usize, length: f64, eos: Tait<f64>, scales: Scales) -> Scene<D> {
    let dx = length / set.resolution as f64;
    let h = set.h_over_dx * dx;
    Scene {
        case: set.case.into(),
        units: "lengths in the box side L, pressure in rho U^2, speed in U, vorticity in U/L, time in L/U".into(),
        n_active: n,
        radii: vec![0.5 * dx],
        walls: sph_kernel::Walls::none(),
        normal_length: dx,
        outline: Vec::new(),
        boundary: box_edges([0.0; D], [length; D]),
        domain: sph_kernel::Domain::periodic(sph_kernel::Vector::zero(), sph_kernel::Vector::splat(length)),
        h: vec![h; n],
        eos,
        scales,
        monitors: vec!["kinetic_energy"],
    }
}

/// Runs `flow` on a periodic lattice of `set.resolution^D` particles with kernel `K`, frame
/// `F` and `models`, recording (in `f64` runs only) with the colour ranges `scales`;
/// `parameters` are the case's, stored in checkpoints.
pub fn run<T, const D: usize, K, F, R, L, V, Fl, P>(
    flow: &Fl,
    set: &DecaySettings,
    parameters: &P,
    models: &Models<R, L, V>,
    options: &RunOptions,
    scales: Scales,
) -> Result<DecayReport, CaseError>
where
    T: Real,
    K: Kernel,
    F: Frame,
    R: RiemannSolver<T>,
    L: Limiter,
    V: Viscosity<T, D>,
    Fl: DecayingFlow<D>,
    P: Serialize,
{
    super::recordable::<T>(options)?;
    let lit = T::lit;
    let (u0, rho0, length) = (flow.u0(), flow.rho0(), flow.length());
    let b = flow.decay_rate();
    let eos = Tait::new(lit(rho0), lit(set.c0_over_u * u0));
    let lattice = PeriodicBox::<T, D>::new(lit(length), set.resolution);
    let n = lattice.x.len();
    let state = flow.start(&lattice, &eos);
    let h = vec![lit(set.h_over_dx) * lattice.dx; n];
    let builder = SphAle::builder(eos, lattice.domain, h.clone())
        .kernel(K::default())
        .frame(models.frame::<F>());
    let op = models.operator(builder, lit(flow.mu())).build();
    let mut sim = Simulation::new(op, (), state);
    let names = models.names_in::<T, D, K, F>();
    let info = CaseInfo {
        name: set.case,
        parameters,
        models: &names,
        time_unit: length / u0,
        unit: "L/U",
    };
    let (mut session, resumed) = Session::open::<Measured, _, _, _, D, _, _, _, _, _, _, _>(&mut sim, options, &info)?;
    let t_end = set.efoldings / b.abs();
    let cfg = RunConfig {
        cfl: lit(set.cfl),
        ..RunConfig::until(lit(t_end), eos.c0())
    };
    let progress = Progress::new(options.progress, t_end, set.case);
    let visual = Recorder::open(options.visual.as_ref(), || {
        box_scene::<D>(set, n, length, Tait::new(rho0, set.c0_over_u * u0), scales)
    })?;
    let mut obs = Energy::<T, K, D> {
        m: Measured {
            samples: vec![(sim.t.to_f64_(), sim.state.kinetic_energy().to_f64_())],
            next: sim.t.to_f64_() + t_end / 40.0,
            dist: vec![distribution(
                sim.t.to_f64_(),
                &sim.state,
                &lattice.domain,
                lattice.dx,
                rho0,
            )],
            density_variation: density_spread(&sim.state, rho0),
        },
        every: t_end / 40.0,
        domain: lattice.domain,
        dx: lattice.dx,
        rho0,
        progress: &progress,
        outputs: Outputs::new(options, n, eos, length / u0, visual).geometry::<T, K, D>(
            &lattice.domain,
            &h,
            &sph_kernel::Walls::none(),
        ),
        kernel: core::marker::PhantomData,
    };
    if let Some(m) = resumed {
        obs.m = m;
        obs.outputs.resumed_at(sim.step);
    }
    obs.outputs.record::<T, K, D>(sim.t, sim.step, &sim.state);
    // The observer sees every step; the checkpoint writer looks after each one.
    let run = session.run(&mut sim, models.integrator, &cfg, 1, None, &mut obs, |sim, obs, ck| {
        ck.maybe_write(sim, &obs.m);
        Flow::Continue
    });
    obs.outputs.finish(&sim, &run);
    let stats = session.finish(&sim, run, &obs.m)?;
    let wall = session.wall_time();
    progress.finish();
    let m = obs.m;
    let logs: Vec<(f64, f64)> = m.samples.iter().map(|(t, e)| (*t, 0.5 * e.ln())).collect();
    let decay = slope(&logs);
    let t = sim.t.to_f64_();
    let l1 = flow.l1_error(&sim.state, t);
    let steps = session.steps(sim.step);
    Ok(DecayReport {
        case: set.case,
        title: Fl::TITLE,
        dimension: D,
        resolution: set.resolution,
        particles: n,
        steps,
        wall_time_s: wall,
        regime: if stats.interrupted { "interrupted" } else { "done" },
        stages: crate::stage_times(sim.stage_times.as_ref()),
        decay_rate: decay,
        analytic_decay_rate: b,
        decay_rate_error: (decay / b - 1.0).abs(),
        velocity_l1_error: l1,
        re: set.re,
        t_end: if stats.interrupted { t } else { t_end },
        pairs: sim.op.pair_count(),
        models: names,
        cfl: set.cfl,
        evaluations: stats.evaluations,
        neighbour_searches: if F::MOVING { sim.op.verlet.searches } else { 1 },
        particle_steps_per_s: session.rate(n, &stats),
        density_variation: m.density_variation,
        min_spacing: m.dist.iter().map(|d| d.min_spacing).fold(f64::INFINITY, f64::min),
        distribution: m.dist,
        energy: m.samples,
    })
}

/// The report as the table the case prints.
pub fn table(r: &DecayReport) -> String {
    use std::fmt::Write;
    let m = &r.models;
    let mut s = String::new();
    let side = vec![r.resolution.to_string(); r.dimension].join("x");
    let _ = writeln!(s, "{}, Re = {}, {} particles ({} pairs)", r.title, r.re, side, r.pairs);
    let _ = writeln!(
        s,
        "models: riemann {}, limiter {}, viscosity {}, frame {}, integrator {}, kernel {}",
        m.riemann, m.limiter, m.viscosity, m.frame, m.integrator, m.kernel
    );
    let _ = writeln!(
        s,
        "{:<28} {:>14} {:>14} {:>10}",
        "quantity", "analytic", "ours", "error %"
    );
    let _ = writeln!(
        s,
        "{:<28} {:>14.6} {:>14.6} {:>10.3}",
        "velocity decay rate b",
        r.analytic_decay_rate,
        r.decay_rate,
        100.0 * r.decay_rate_error
    );
    let _ = writeln!(
        s,
        "{:<28} {:>14} {:>14.3e}",
        "L1 velocity error (rel.)", "-", r.velocity_l1_error
    );
    let _ = writeln!(
        s,
        "density spread {:.3} % (largest over the run), smallest particle distance {:.3} dx",
        100.0 * r.density_variation,
        r.min_spacing
    );
    let _ = writeln!(
        s,
        "wall time {:.2} s, {} steps to t = {:.4}{}, {:.3e} particle-steps/s, {} neighbour searches in {} evaluations",
        r.wall_time_s,
        r.steps,
        r.t_end,
        if r.regime == "interrupted" {
            " (interrupted)"
        } else {
            ""
        },
        r.particle_steps_per_s,
        r.neighbour_searches,
        r.evaluations
    );
    let _ = writeln!(s, "right-hand-side stages: {}", crate::stage_line(&r.stages));
    s
}

/// Writes `summary.json`, `energy.csv` (the kinetic energy after every step, with the analytic
/// `KE(0) e^{2bt}`) and `distribution.csv` (the particle-distribution samples) into `dir`.
pub fn write_outputs(r: &DecayReport, dir: &std::path::Path) -> std::io::Result<()> {
    let mut e = sph_io::Csv::new(&["t", "kinetic_energy", "analytic"]);
    let e0 = r.energy.first().map_or(0.0, |s| s.1);
    let t0 = r.energy.first().map_or(0.0, |s| s.0);
    for &(t, ke) in &r.energy {
        e.push(vec![t, ke, e0 * (2.0 * r.analytic_decay_rate * (t - t0)).exp()]);
    }
    e.write(&dir.join("energy.csv"))?;
    let mut d = sph_io::Csv::new(&["t", "min_spacing", "volume_std", "density_variation"]);
    for s in &r.distribution {
        d.push(vec![s.t, s.min_spacing, s.volume_std, s.density_variation]);
    }
    d.write(&dir.join("distribution.csv"))?;
    sph_io::write_atomic(&dir.join("summary.json"), sph_io::to_json(r).as_bytes())
}
