//! The 2D Taylor-Green vortex on a periodic unit box (Re = 100, c0 = 10 U): the decay rate of
//! the kinetic energy against the analytic `2b`, `b = -8 pi^2 / Re`.
//!
//! `u = -U e^{bt} cos 2 pi x sin 2 pi y`, `v = U e^{bt} sin 2 pi x cos 2 pi y`,
//! `p = -rho U^2 e^{2bt} (cos 4 pi x + cos 4 pi y) / 4`.

use crate::models::{CaseKernel, Models};
use crate::{CaseError, Progress};
use serde::Serialize;
use sph_boundaries::PeriodicBox;
use sph_kernel::{Eos, Frame, Limiter, RiemannSolver, SphAle, State, Tait, Vector, Viscosity};
use sph_solvers::{Flow, Integrator, Observer, Parallelism, RunConfig, Simulation};
use std::f64::consts::PI;
use std::time::Instant;

/// Parameters of the Taylor-Green run.
#[derive(Clone, Debug, PartialEq)]
pub struct TaylorGreen {
    /// Particles per side.
    pub resolution: usize,
    /// Reynolds number `U L / nu`.
    pub re: f64,
    /// Sound speed over the velocity scale.
    pub c0_over_u: f64,
    /// Smoothing length over spacing.
    pub h_over_dx: f64,
    /// Acoustic CFL number.
    pub cfl: f64,
    /// Run length in velocity e-folding times `1/|b|`.
    pub efoldings: f64,
    /// Show a progress bar.
    pub progress: bool,
    /// How the pair loops run (results do not depend on it).
    pub exec: Parallelism,
    /// A Rerun recording of the run (see [`crate::visual`]).
    pub visual: Option<crate::visual::Visual>,
}

impl Default for TaylorGreen {
    fn default() -> Self {
        TaylorGreen {
            resolution: 64,
            re: 100.0,
            c0_over_u: 10.0,
            h_over_dx: 1.5,
            cfl: 0.5,
            efoldings: 1.0,
            progress: false,
            exec: Parallelism::best(),
            visual: None,
        }
    }
}

impl TaylorGreen {
    /// Checks the parameters, naming the first bad one.
    pub fn validate(&self) -> Result<(), CaseError> {
        if self.resolution < 8 {
            return Err(CaseError::input(
                "resolution",
                format!(
                    "{} is below 8 particles per side (the kernel support must fit in half the box)",
                    self.resolution
                ),
            ));
        }
        crate::particle_budget("resolution", (self.resolution as f64).powi(2))?;
        crate::positive("re", self.re)?;
        crate::positive("c0-over-u", self.c0_over_u)?;
        crate::positive("efoldings", self.efoldings)?;
        crate::range("h-over-dx", self.h_over_dx, 1.0, 2.5)?;
        crate::range("cfl", self.cfl, 1e-6, crate::MAX_CFL)?;
        if let Some(v) = &self.visual {
            v.validate()?;
        }
        Ok(())
    }
}

/// What the run measured.
#[derive(Clone, Debug, Serialize)]
pub struct TaylorGreenReport {
    /// Always `"taylor-green"`.
    pub case: &'static str,
    /// Particles per side.
    pub resolution: usize,
    /// Particle count.
    pub particles: usize,
    /// Time steps.
    pub steps: u64,
    /// Wall-clock time of the time loop (s).
    pub wall_time_s: f64,
    /// Wall time per stage of the right-hand side over the time loop.
    pub stages: Vec<crate::StageTime>,
    /// Measured decay rate `b` of the velocity (least-squares slope of ln(KE)/2).
    pub decay_rate: f64,
    /// Analytic `b = -8 pi^2 / Re`.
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
    /// The models used.
    pub models: Models,
    /// Particle-steps per second of wall time.
    pub particle_steps_per_s: f64,
}

struct Energy<'a> {
    samples: Vec<(f64, f64)>,
    progress: &'a Progress,
    visual: crate::visual::Recorder,
}

impl Observer<f64, 2> for Energy<'_> {
    fn observe(&mut self, t: f64, step: u64, s: &State<f64, 2>) -> Flow {
        let e = s.kinetic_energy();
        self.samples.push((t, e));
        self.progress.set(t);
        self.visual.frame::<CaseKernel>(t, step, s);
        self.visual.monitors(t, step, &[("kinetic_energy", e)]);
        Flow::Continue
    }
}

/// Least-squares slope of `y` against `x`.
pub fn slope(xy: &[(f64, f64)]) -> f64 {
    let n = xy.len() as f64;
    let (sx, sy) = xy.iter().fold((0.0, 0.0), |(a, b), (x, y)| (a + x, b + y));
    let (mx, my) = (sx / n, sy / n);
    let (num, den) = xy.iter().fold((0.0, 0.0), |(a, b), (x, y)| {
        (a + (x - mx) * (y - my), b + (x - mx) * (x - mx))
    });
    num / den
}

impl crate::models::Case for &TaylorGreen {
    type Output = Result<TaylorGreenReport, CaseError>;
    fn run<R, L, V, F, I>(
        self,
        models: &Models,
        riemann: R,
        limiter: L,
        viscosity: V,
        frame: F,
        integrator: I,
    ) -> Self::Output
    where
        R: RiemannSolver<f64>,
        L: Limiter,
        V: Viscosity<f64, 2>,
        F: Frame,
        I: Integrator<f64>,
    {
        self.validate()?;
        models.check_cfl(self.cfl)?;
        let (u0, rho0, length) = (1.0, 1.0, 1.0);
        let mu = rho0 * u0 * length / self.re;
        let b = -8.0 * PI * PI / self.re;
        let eos = Tait::new(rho0, self.c0_over_u * u0);
        let lattice = PeriodicBox::<f64, 2>::new(length, self.resolution);
        let n = lattice.x.len();
        let k = 2.0 * PI / length;
        let vel = |x: &Vector<f64, 2>| {
            Vector([
                -u0 * (k * x[0]).cos() * (k * x[1]).sin(),
                u0 * (k * x[0]).sin() * (k * x[1]).cos(),
            ])
        };
        let pres = |x: &Vector<f64, 2>| -0.25 * rho0 * u0 * u0 * ((2.0 * k * x[0]).cos() + (2.0 * k * x[1]).cos());
        let rho: Vec<f64> = lattice.x.iter().map(|x| eos.density(pres(x))).collect();
        let v: Vec<Vector<f64, 2>> = lattice.x.iter().map(vel).collect();
        let state = State::from_primitive(lattice.x.clone(), lattice.vol.clone(), &rho, &v);
        let config = models.config(mu);
        let op = SphAle::new(
            CaseKernel::default(),
            eos,
            riemann,
            limiter,
            viscosity,
            frame,
            config,
            lattice.domain,
            vec![self.h_over_dx * lattice.dx; n],
        );
        let mut sim = Simulation::new(op, (), state);
        sim.exec = self.exec;
        sim.stage_times = Some(sph_solvers::StageTimes::default());
        let t_end = self.efoldings / b.abs();
        let cfg = RunConfig {
            cfl: self.cfl,
            ..RunConfig::until(t_end, eos.c0())
        };
        let progress = Progress::new(self.progress, t_end, "taylor-green");
        let visual = crate::visual::Recorder::open(self.visual.as_ref(), || crate::visual::Scene2D {
            case: "taylor-green".into(),
            units: "lengths in the box side L, pressure in rho U^2, speed in U, vorticity in U/L, time in L/U".into(),
            n_active: n,
            radii: vec![0.5 * lattice.dx],
            walls: sph_kernel::Walls::none(),
            normal_length: lattice.dx,
            outline: Vec::new(),
            boundary: vec![[0.0, 0.0], [length, 0.0], [length, length], [0.0, length], [0.0, 0.0]],
            domain: lattice.domain,
            h: vec![self.h_over_dx * lattice.dx; n],
            eos,
            scales: crate::visual::Scales {
                pressure: crate::visual::Range { lo: -0.5, hi: 0.5 },
                speed: crate::visual::Range { lo: 0.0, hi: 1.0 },
                vorticity: crate::visual::Range {
                    lo: -4.0 * PI,
                    hi: 4.0 * PI,
                },
            },
            monitors: vec!["kinetic_energy"],
        })?;
        let mut obs = Energy {
            samples: vec![(0.0, sim.state.kinetic_energy())],
            progress: &progress,
            visual,
        };
        obs.visual.frame::<CaseKernel>(sim.t, sim.step, &sim.state);
        let start = Instant::now();
        let stats = sim.run(integrator, &cfg, &mut obs).map_err(CaseError::Unstable)?;
        obs.visual.finish();
        let wall = start.elapsed().as_secs_f64();
        progress.finish();
        let logs: Vec<(f64, f64)> = obs.samples.iter().map(|(t, e)| (*t, 0.5 * e.ln())).collect();
        let decay = slope(&logs);
        // L1 velocity error against the analytic field at t_end, relative to the amplitude.
        let amp = u0 * (b * sim.t).exp();
        let l1 = (0..n)
            .map(|i| {
                let exact = vel(&sim.state.x[i]) * (b * sim.t).exp();
                (sim.state.vel(i) - exact).norm()
            })
            .sum::<f64>()
            / (n as f64 * amp);
        Ok(TaylorGreenReport {
            case: "taylor-green",
            resolution: self.resolution,
            particles: n,
            steps: stats.steps,
            wall_time_s: wall,
            stages: crate::stage_times(sim.stage_times.as_ref()),
            decay_rate: decay,
            analytic_decay_rate: b,
            decay_rate_error: (decay / b - 1.0).abs(),
            velocity_l1_error: l1,
            re: self.re,
            t_end,
            pairs: sim.op.pair_count(),
            models: *models,
            particle_steps_per_s: n as f64 * stats.steps as f64 / wall,
        })
    }
}

/// Runs the case with the chosen models.
pub fn run(case: &TaylorGreen, models: &Models) -> Result<TaylorGreenReport, CaseError> {
    crate::models::dispatch(models, case)
}
