//! The Taylor-Green vortex of the stress tests: a set-up on the periodic unit box (optionally
//! advected, disordered or forced) from [`sph_boundaries::taylor_green`], a run that watches
//! conservation, the energy bound and the decay rate, and the provoked failures that a run
//! must stop on.

use super::{range, ParamError, L_BOX, RHO0, U};
use crate::run::Checkpoint;
use crate::{BlowUp, Flow, Integrator, Observer, RunConfig, Simulation, SspRk3};
use sph_boundaries::taylor_green::{Start, TaylorGreenFlow};
use sph_boundaries::PeriodicBox;
use sph_kernel::{
    Config, Eulerian, FaceGradient, Frame, Kernel, Limiter, LowDissipation, Real, RiemannSolver, SphAle, State, Tait,
    VanLeer, Vector, Viscosity, WendlandC4,
};
use std::time::Instant;

/// A Taylor-Green vortex of amplitude `U` on the periodic unit box, optionally advected by a
/// uniform drift, on a disordered lattice or under a body force.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Vortex {
    /// Particles per side.
    pub resolution: usize,
    /// Reynolds number `U L / nu`.
    pub re: f64,
    /// Sound speed over the vortex amplitude.
    pub c0_over_u: f64,
    /// Smoothing length over spacing.
    pub h_over_dx: f64,
    /// Acoustic CFL number.
    pub cfl: f64,
    /// Uniform drift velocity, in `U`.
    pub drift: [f64; 2],
    /// Random displacement of each particle, at most this fraction of the spacing.
    pub disorder: f64,
    /// Seed of the displacement.
    pub seed: u64,
    /// Body acceleration, in `U^2 / L`.
    pub gravity: [f64; 2],
    /// End time, in `L / U`.
    pub t_end: f64,
    /// Step cap.
    pub max_steps: u64,
}

impl Default for Vortex {
    fn default() -> Self {
        Vortex {
            resolution: 16,
            re: 100.0,
            c0_over_u: 10.0,
            h_over_dx: 1.5,
            cfl: 0.5,
            drift: [0.0, 0.0],
            disorder: 0.0,
            seed: 11,
            gravity: [0.0, 0.0],
            t_end: 1.0,
            max_steps: u64::MAX,
        }
    }
}

/// The simulation type of a vortex run.
pub type VortexSim<T, K, R, L, V, F> = Simulation<T, 2, K, Tait<T>, R, L, V, F, ()>;

impl Vortex {
    /// The analytic flow: amplitude `U`, density `RHO0`, side `L_BOX`, this Reynolds number.
    pub fn flow(&self) -> TaylorGreenFlow {
        TaylorGreenFlow {
            u0: U,
            rho0: RHO0,
            length: L_BOX,
            re: self.re,
        }
    }

    /// The analytic velocity decay rate `b = -8 pi^2 / Re`.
    pub fn analytic_decay_rate(&self) -> f64 {
        self.flow().decay_rate()
    }

    /// Checks the parameters, naming the first bad one.
    pub fn validate(&self) -> Result<(), ParamError> {
        if !(8..=256).contains(&self.resolution) {
            return Err(ParamError::new(
                "resolution",
                format!("{} is outside 8..=256", self.resolution),
            ));
        }
        super::positive("re", self.re)?;
        range("c0-over-u", self.c0_over_u, 2.0, 1e4)?;
        range("h-over-dx", self.h_over_dx, 1.0, 2.5)?;
        range("cfl", self.cfl, 1e-6, 8.0)?;
        range("disorder", self.disorder, 0.0, 0.5)?;
        super::positive("t-end", self.t_end)?;
        Ok(())
    }

    /// The simulation at `t = 0` with the given kernel and models, in precision `T`: the
    /// particles are set up in `f64` and rounded to `T`.
    pub fn simulation<T, K, R, L, V, F>(
        &self,
        kernel: K,
        riemann: R,
        limiter: L,
        viscosity: V,
        frame: F,
    ) -> VortexSim<T, K, R, L, V, F>
    where
        T: Real,
        K: Kernel,
        R: RiemannSolver<T>,
        L: Limiter,
        V: Viscosity<T, 2>,
        F: Frame,
    {
        let flow = self.flow();
        let lattice = PeriodicBox::<f64, 2>::new(L_BOX, self.resolution);
        let n = lattice.x.len();
        let start = Start {
            disorder: self.disorder,
            seed: self.seed,
            drift: Some((Vector(self.drift) * U).0),
        };
        let eos64 = Tait::new(RHO0, self.c0_over_u * U);
        let state = flow.particles(&lattice, &eos64, &start).cast::<T>().state();
        let config = Config {
            mu: T::lit(flow.mu()),
            gravity: Vector([T::lit(self.gravity[0]), T::lit(self.gravity[1])]),
            ..Config::default()
        };
        let domain = sph_kernel::Domain::periodic(Vector::zero(), Vector::splat(T::lit(L_BOX)));
        let eos = Tait::new(T::lit(RHO0), T::lit(self.c0_over_u * U));
        let op = SphAle::builder(eos, domain, vec![T::lit(self.h_over_dx * lattice.dx); n])
            .kernel(kernel)
            .riemann(riemann)
            .limiter(limiter)
            .viscosity(viscosity)
            .frame(frame)
            .config(config)
            .build();
        Simulation::new(op, (), state)
    }

    /// The run settings: to `t_end` or `max_steps`, speed bound `c0`.
    pub fn run_config<T: Real>(&self) -> RunConfig<T> {
        RunConfig {
            cfl: T::lit(self.cfl),
            max_steps: self.max_steps,
            ..RunConfig::until(T::lit(self.t_end), T::lit(self.c0_over_u * U))
        }
    }
}

/// Mass, momentum and kinetic energy of a state, summed in f64.
pub fn totals<T: Real>(s: &State<T, 2>) -> (f64, Vector<f64, 2>, f64) {
    let mut m = 0.0;
    let mut p = Vector([0.0, 0.0]);
    let mut ke = 0.0;
    for i in 0..s.len() {
        let mi = s.mass[i].to_f64_();
        let q = Vector([s.mom[i][0].to_f64_(), s.mom[i][1].to_f64_()]);
        m += mi;
        p += q;
        ke += 0.5 * q.norm2() / mi;
    }
    (m, p, ke)
}

/// An observer of a vortex run: conservation, the energy bound, the density range and the
/// least-squares fit of the vortex's decay.
#[derive(Clone, Debug)]
pub struct Watch {
    m0: f64,
    p0: Vector<f64, 2>,
    ke0: f64,
    /// Largest kinetic energy seen.
    pub ke_max: f64,
    /// Largest `|M(t) - M(0)| / M(0)`.
    pub mass_drift: f64,
    /// Largest `|P(t) - P(0)| / (M(0) U)`.
    pub momentum_drift: f64,
    /// Largest `|rho / rho0 - 1|`.
    pub density_variation: f64,
    /// Least-squares sums of `(t, ln(KE_vortex)/2)`: n, t, y, t^2, t y.
    fit: [f64; 5],
}

impl Watch {
    /// The watch of a run starting from `s` (at `t = 0`, which is its first sample).
    pub fn new<T: Real>(s: &State<T, 2>) -> Self {
        let (m0, p0, ke0) = totals(s);
        let mut w = Watch {
            m0,
            p0,
            ke0,
            ke_max: ke0,
            mass_drift: 0.0,
            momentum_drift: 0.0,
            density_variation: 0.0,
            fit: [0.0; 5],
        };
        w.sample(0.0, s);
        w
    }

    /// Takes the state `s` at time `t` into the measures.
    pub fn sample<T: Real>(&mut self, t: f64, s: &State<T, 2>) {
        let (m, p, ke) = totals(s);
        self.ke_max = self.ke_max.max(ke);
        self.mass_drift = self.mass_drift.max((m - self.m0).abs() / self.m0);
        self.momentum_drift = self.momentum_drift.max((p - self.p0).norm() / (self.m0 * U));
        for i in 0..s.len() {
            let rho = s.rho(i).to_f64_();
            self.density_variation = self.density_variation.max((rho / RHO0 - 1.0).abs());
        }
        // The vortex's energy: the total less that of the mean motion.
        let kv = ke - 0.5 * p.norm2() / m;
        if kv > 1e-12 * self.ke0 {
            let y = 0.5 * kv.ln();
            let f = &mut self.fit;
            f[0] += 1.0;
            f[1] += t;
            f[2] += y;
            f[3] += t * t;
            f[4] += t * y;
        }
    }

    /// The initial kinetic energy.
    pub fn ke0(&self) -> f64 {
        self.ke0
    }

    /// The measured velocity decay rate: the least-squares slope of `ln(KE_vortex)/2`.
    pub fn decay_rate(&self) -> f64 {
        let [n, st, sy, stt, sty] = self.fit;
        (n * sty - st * sy) / (n * stt - st * st)
    }
}

impl<T: Real> Observer<T, 2> for Watch {
    fn observe(&mut self, t: T, _step: u64, s: &State<T, 2>) -> Flow {
        self.sample(t.to_f64_(), s);
        Flow::Continue
    }
}

/// What one vortex run gave.
#[derive(Clone, Debug)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct VortexOutcome {
    /// Steps taken.
    pub steps: u64,
    /// Time reached.
    pub t: f64,
    /// The blow-up message, when the run stopped on one.
    pub blow_up: Option<String>,
    /// Measured velocity decay rate of the vortex (least-squares slope of `ln(KE_vortex)/2`).
    pub decay_rate: f64,
    /// Analytic `-8 pi^2 / Re`.
    pub analytic_decay_rate: f64,
    /// `|measured / analytic - 1|`.
    pub decay_rate_error: f64,
    /// Largest kinetic energy over the initial one.
    pub ke_max_ratio: f64,
    /// Largest `|M(t) - M(0)| / M(0)`.
    pub mass_drift: f64,
    /// Largest `|P(t) - P(0)| / (M(0) U)`.
    pub momentum_drift: f64,
    /// Largest `|rho / rho0 - 1|`.
    pub density_variation: f64,
    /// Wall-clock seconds.
    pub wall_time_s: f64,
    /// Final velocities (not serialised).
    #[cfg_attr(feature = "serde", serde(skip))]
    pub velocity: Vec<[f64; 2]>,
    /// The blow-up itself (not serialised).
    #[cfg_attr(feature = "serde", serde(skip))]
    pub error: Option<BlowUp>,
}

/// Runs the vortex with the given kernel, models and integrator in precision `T`; a blow-up
/// ends the run and is reported in the outcome, never as a panic.
pub fn vortex_run<T, K, R, L, V, F, I>(
    v: &Vortex,
    kernel: K,
    riemann: R,
    limiter: L,
    viscosity: V,
    frame: F,
    integrator: I,
) -> VortexOutcome
where
    T: Real,
    K: Kernel,
    R: RiemannSolver<T>,
    L: Limiter,
    V: Viscosity<T, 2>,
    F: Frame,
    I: Integrator<T>,
{
    let mut sim = v.simulation::<T, K, R, L, V, F>(kernel, riemann, limiter, viscosity, frame);
    let mut watch = Watch::new(&sim.state);
    let start = Instant::now();
    let result = sim.run(integrator, &v.run_config::<T>(), &mut watch);
    let wall = start.elapsed().as_secs_f64();
    let b = v.analytic_decay_rate();
    let decay = watch.decay_rate();
    VortexOutcome {
        steps: sim.step,
        t: sim.t.to_f64_(),
        blow_up: result.as_ref().err().map(|e| e.to_string()),
        decay_rate: decay,
        analytic_decay_rate: b,
        decay_rate_error: (decay / b - 1.0).abs(),
        ke_max_ratio: watch.ke_max / watch.ke0,
        mass_drift: watch.mass_drift,
        momentum_drift: watch.momentum_drift,
        density_variation: watch.density_variation,
        wall_time_s: wall,
        velocity: (0..sim.state.len())
            .map(|i| {
                let u = sim.state.vel(i);
                [u[0].to_f64_(), u[1].to_f64_()]
            })
            .collect(),
        error: result.err(),
    }
}

/// [`vortex_run`] with the recommended models (low-dissipation Riemann solver, van Leer,
/// face-gradient viscosity), Wendland C4 and SSP-RK3, in the given frame.
pub fn recommended_run<T: Real, F: Frame>(v: &Vortex, frame: F) -> VortexOutcome {
    vortex_run::<T, _, _, _, _, _, _>(v, WendlandC4, LowDissipation, VanLeer, FaceGradient, frame, SspRk3)
}

/// A failure that [`provoke`] provokes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Provocation {
    /// A NaN momentum in one particle after a few good steps.
    Nan,
    /// A negative mass (so density) in one particle after a few good steps.
    NegativeDensity,
    /// A body force that accelerates the flow past the speed bound.
    Speed,
}

/// The particle that [`provoke`] corrupts.
pub const PROVOKED_PARTICLE: usize = 37;
/// The good steps [`provoke`] takes before corrupting the state.
pub const PROVOKED_AFTER: u64 = 20;

/// What a provoked run gave.
#[derive(Clone, Debug)]
pub struct Provoked {
    /// The blow-up that stopped the run; `None` means it did not stop, which is a bug.
    pub blow_up: Option<BlowUp>,
    /// The last state that passed the checks.
    pub last_good: Option<Checkpoint<f64, 2>>,
}

/// Provokes a failure in a 16 x 16 vortex (f64, [`recommended_run`]'s models, the Eulerian
/// frame, `t_end = 10`, the last good state kept) and lets the run loop catch it.
///
/// `Nan` and `NegativeDensity` take [`PROVOKED_AFTER`] good steps, then give particle
/// [`PROVOKED_PARTICLE`] a NaN momentum or a negative mass and go on (the NaN spreads over the
/// kernel supports within the next step, which then fails at the lowest index it reached; the
/// negative density makes the next time step negative, so the run loop checks and reports it
/// before stepping); `Speed` accelerates a uniform drift by a body force
/// `g = 50 U^2/L` until the fastest particle passes the speed bound `c0 = 10 U`.
pub fn provoke(kind: Provocation) -> Provoked {
    let mut v = Vortex {
        t_end: 10.0,
        ..Vortex::default()
    };
    if kind == Provocation::Speed {
        v.gravity = [50.0, 0.0];
    }
    let mut sim = v.simulation::<f64, _, _, _, _, _>(WendlandC4, LowDissipation, VanLeer, FaceGradient, Eulerian);
    sim.keep_last_good = true;
    let cfg = v.run_config::<f64>();
    let mut result = Ok(());
    if kind != Provocation::Speed {
        let first = RunConfig {
            max_steps: PROVOKED_AFTER,
            ..cfg
        };
        result = sim.run(SspRk3, &first, &mut ()).map(|_| ());
        if result.is_ok() {
            let i = PROVOKED_PARTICLE;
            match kind {
                Provocation::Nan => sim.state.mom[i] = Vector([f64::NAN, 0.0]),
                _ => sim.state.mass[i] = -sim.state.mass[i],
            }
        }
    }
    if result.is_ok() {
        result = sim.run(SspRk3, &cfg, &mut ()).map(|_| ());
    }
    Provoked {
        blow_up: result.err(),
        last_good: sim.last_good,
    }
}
