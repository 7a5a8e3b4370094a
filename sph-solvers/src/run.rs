//! The run loop: time-step control, observers, steady-state and blow-up detection.

use crate::damping::FrequencyDamping;
use crate::integrator::{Integrator, OdeSystem, Workspace};
use crate::parallel::Parallelism;
use crate::timing::StageTimes;
use core::fmt;
use sph_kernel::{Boundary, Eos, Frame, Kernel, Limiter, Real, RiemannSolver, SphAle, State, Viscosity};

mod sync;

/// An operator with its boundary plugin: the ODE system the integrators advance.
pub struct Simulation<T: Real, const D: usize, K, E, R, L, V, F, B> {
    /// The SPH-ALE operator.
    pub op: SphAle<T, D, K, E, R, L, V, F>,
    /// The ghost-particle boundary plugin (`()` for none).
    pub bc: B,
    /// The particle state.
    pub state: State<T, D>,
    /// Simulated time.
    pub t: T,
    /// Steps taken.
    pub step: u64,
    /// Right-hand-side evaluations so far.
    pub evaluations: u64,
    /// How the operator's loops run (results do not depend on it).
    pub exec: Parallelism,
    /// Keep a copy of the last state that passed the blow-up checks in [`Simulation::last_good`]
    /// (one state copy per step; off by default).
    pub keep_last_good: bool,
    /// With `keep_last_good`, the last state that passed the checks during [`Simulation::run`]:
    /// after a blow-up, the state one step before the failure.
    pub last_good: Option<Checkpoint<T, D>>,
    /// When set, every right-hand side reports the wall time of its stages here (off by
    /// default; see [`StageTimes`]).
    pub stage_times: Option<StageTimes>,
    /// The integrator's scratch states and history, kept between steps and runs (a multistep
    /// scheme continues across [`Simulation::run`] calls; see [`Simulation::reset_history`]).
    pub workspace: Workspace<T, State<T, D>>,
    damping: Option<FrequencyDamping<T, D>>,
}

impl<T: Real, const D: usize, K, E, R, L, V, F, B> Simulation<T, D, K, E, R, L, V, F, B> {
    /// The selective frequency damping in use, if any.
    pub fn damping(&self) -> Option<&FrequencyDamping<T, D>> {
        self.damping.as_ref()
    }

    /// The selective frequency damping in use, if any, to change its filter's state (a
    /// checkpoint's restore).
    pub fn damping_mut(&mut self) -> Option<&mut FrequencyDamping<T, D>> {
        self.damping.as_mut()
    }
}

/// A saved state with its time and step count.
#[derive(Clone, Debug, PartialEq)]
pub struct Checkpoint<T, const D: usize> {
    /// Simulated time of the state.
    pub t: T,
    /// Step count of the state.
    pub step: u64,
    /// The particle state.
    pub state: State<T, D>,
    /// The boundary plugin's memory at that time ([`Boundary::memory`]; empty for most).
    pub memory: Vec<T>,
}

/// The operator and boundary as an [`OdeSystem`] (the state is held outside).
pub struct System<'a, T: Real, const D: usize, K, E, R, L, V, F, B> {
    op: &'a mut SphAle<T, D, K, E, R, L, V, F>,
    bc: &'a mut B,
    evaluations: &'a mut u64,
    exec: Parallelism,
    timer: Option<&'a mut StageTimes>,
}

impl<T, const D: usize, K, E, R, L, V, F, B> OdeSystem<T> for System<'_, T, D, K, E, R, L, V, F, B>
where
    T: Real,
    K: Kernel,
    E: Eos<T>,
    R: RiemannSolver<T>,
    L: Limiter,
    V: Viscosity<T, D>,
    F: Frame,
    B: Boundary<T, D>,
{
    type State = State<T, D>;
    fn rhs(&mut self, t: T, y: &State<T, D>, dy: &mut State<T, D>) {
        *self.evaluations += 1;
        match self.timer.as_deref_mut() {
            Some(timer) => self.op.rhs_timed(&self.exec, t, y, self.bc, dy, timer),
            None => self.op.rhs_with(&self.exec, t, y, self.bc, dy),
        }
    }
    fn axpy(&self, y: &mut State<T, D>, a: T, x: &State<T, D>) {
        y.axpy(a, x, F::MOVING);
    }
    fn lincomb(&self, y: &mut State<T, D>, a: T, b: T, x: &State<T, D>) {
        y.lincomb(a, b, x, F::MOVING);
    }
}

/// What stopped a run early: the step, the particle, where it was and which quantity failed.
#[derive(Clone, Debug, PartialEq)]
pub struct BlowUp {
    /// Step at which the check failed (the state after this step is bad).
    pub step: u64,
    /// Simulated time after the failing step.
    pub t: f64,
    /// Particle index.
    pub particle: usize,
    /// Particle position.
    pub position: Vec<f64>,
    /// What went wrong.
    pub quantity: Quantity,
    /// The run's CFL number where it was above the integrator's measured stable one.
    pub cfl: Option<CflAbove>,
    /// The units the message gives the time, position, speed and density in; `None`: the
    /// run's own units, unnamed ([`BlowUp::in_units`]).
    pub units: Option<Box<MessageUnits>>,
}

/// The units of a [`BlowUp`] message, as a case's options give them: a channel run in SI units
/// whose flags are in its height `H` and mean speed `U` reports `x = 3.2 H` and `speed 1.8 U`.
/// Each unit is its size in the run's units and its name.
#[derive(Clone, Debug, PartialEq)]
pub struct MessageUnits {
    /// Length unit (positions), for example `(0.025, "H")`.
    pub length: (f64, &'static str),
    /// Speed unit, for example `(0.004, "U")`.
    pub speed: (f64, &'static str),
    /// Time unit, for example `(6.25, "H/U")`.
    pub time: (f64, &'static str),
    /// Density unit, for example `(1000.0, "rho0")`.
    pub density: (f64, &'static str),
}

impl BlowUp {
    /// The same failure, its message written in `units`.
    pub fn in_units(mut self, units: MessageUnits) -> Self {
        self.units = Some(Box::new(units));
        self
    }
}

/// A run's acoustic CFL number above the smallest at which its integrator was measured stable
/// ([`crate::Integrator::measured_stable_cfl`]): the likely cause of a blow-up.
#[derive(Clone, Debug, PartialEq)]
pub struct CflAbove {
    /// The run's CFL number.
    pub cfl: f64,
    /// The measured stable one.
    pub stable: f64,
    /// The integrator's name.
    pub integrator: &'static str,
}

/// The quantity that failed a blow-up check.
#[derive(Clone, Debug, PartialEq)]
pub enum Quantity {
    /// A NaN or infinity in the named field.
    NotFinite(&'static str),
    /// A non-positive density.
    NegativeDensity(f64),
    /// A speed above the bound.
    Speed {
        /// The speed found.
        value: f64,
        /// The bound it exceeded.
        bound: f64,
    },
}

impl Quantity {
    /// A short name of the quantity, as tables and tests show it.
    pub fn name(&self) -> &'static str {
        match self {
            Quantity::NotFinite(_) => "not finite",
            Quantity::NegativeDensity(_) => "negative density",
            Quantity::Speed { .. } => "speed",
        }
    }
}

impl fmt::Display for BlowUp {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.units {
            None => {
                let what = match &self.quantity {
                    Quantity::NotFinite(field) => format!("{field} is not finite"),
                    Quantity::NegativeDensity(r) => format!("density {r:.6e} is not positive"),
                    Quantity::Speed { value, bound } => {
                        format!("speed {value:.6e} exceeds the bound {bound:.6e}")
                    }
                };
                write!(
                    f,
                    "run became unstable at step {} (t = {:.6e}): particle {} at {:?}: {}",
                    self.step, self.t, self.particle, self.position, what
                )?;
            }
            Some(u) => {
                let (l, ln) = u.length;
                let what = match &self.quantity {
                    Quantity::NotFinite(field) => format!("{field} is not finite"),
                    Quantity::NegativeDensity(r) => {
                        format!("density {} {} is not positive", sig4(r / u.density.0), u.density.1)
                    }
                    Quantity::Speed { value, bound } => format!(
                        "speed {} {} exceeds the bound {} {}",
                        sig4(value / u.speed.0),
                        u.speed.1,
                        sig4(bound / u.speed.0),
                        u.speed.1
                    ),
                };
                let at: Vec<String> = self
                    .position
                    .iter()
                    .zip(["x", "y", "z"])
                    .map(|(v, axis)| format!("{axis} = {} {ln}", sig4(v / l)))
                    .collect();
                write!(
                    f,
                    "run became unstable at step {} (t = {} {}): particle {} at {}: {}",
                    self.step,
                    sig4(self.t / u.time.0),
                    u.time.1,
                    self.particle,
                    at.join(", "),
                    what
                )?;
            }
        }
        if let Some(c) = &self.cfl {
            write!(
                f,
                "; the acoustic CFL number {} is above {}, the smallest at which {} was measured \
                 stable: rerun at a CFL number of {} or less",
                c.cfl, c.stable, c.integrator, c.stable
            )?;
        }
        Ok(())
    }
}

/// `v` to four significant digits, without trailing zeros (`2.25`, `0.08333`, `31.5`).
pub fn sig4(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let decimals = (3 - v.abs().log10().floor() as i32).max(0) as usize;
    let s = format!("{v:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

impl std::error::Error for BlowUp {}

/// What an observer tells the loop after a step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Flow {
    /// Keep going.
    Continue,
    /// Stop now (for example, a steady state was reached).
    Stop,
}

/// Sees the simulation after every step. `()` observes nothing and costs nothing.
pub trait Observer<T: Real, const D: usize> {
    /// Called after each step with the time, the step count and the state.
    fn observe(&mut self, t: T, step: u64, state: &State<T, D>) -> Flow;

    /// Whether [`Observer::observe`] reads the state after step `step`. A distributed run
    /// that keeps halos gives every rank every particle before the steps that say so only
    /// (the others' state is then partly stale: each rank's own particles and halo are
    /// current). `true`, the default, is always safe.
    fn needs_state(&self, step: u64) -> bool {
        let _ = step;
        true
    }
}

impl<T: Real, const D: usize> Observer<T, D> for () {
    #[inline(always)]
    fn observe(&mut self, _t: T, _step: u64, _state: &State<T, D>) -> Flow {
        Flow::Continue
    }

    fn needs_state(&self, _step: u64) -> bool {
        false
    }
}

/// Settings of a run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunConfig<T> {
    /// Acoustic CFL number.
    pub cfl: T,
    /// End time.
    pub t_end: T,
    /// Step cap.
    pub max_steps: u64,
    /// Speed above which the run is declared unstable.
    pub speed_bound: T,
    /// Recompute the time step every this many steps (1 = every step).
    pub dt_every: u64,
}

impl<T: Real> RunConfig<T> {
    /// A run to `t_end` with CFL 0.5 and no step cap; the speed bound is the reference sound
    /// speed (a weakly compressible flow at Mach 1 has certainly failed).
    pub fn until(t_end: T, c0: T) -> Self {
        RunConfig {
            cfl: T::lit(0.5),
            t_end,
            max_steps: u64::MAX,
            speed_bound: c0,
            dt_every: 1,
        }
    }
}

/// What a finished run reports.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunStats {
    /// Steps taken.
    pub steps: u64,
    /// Final time.
    pub t: f64,
    /// Whether an observer stopped the run before `t_end`.
    pub stopped_early: bool,
    /// Whether the run stopped early on a [`crate::interrupt::request`] (then `stopped_early`
    /// is false unless the observer or monitor stopped it at the same step).
    pub interrupted: bool,
    /// Right-hand-side evaluations.
    pub evaluations: u64,
}

impl<T, const D: usize, K, E, R, L, V, F, B> Simulation<T, D, K, E, R, L, V, F, B>
where
    T: Real,
    K: Kernel,
    E: Eos<T>,
    R: RiemannSolver<T>,
    L: Limiter,
    V: Viscosity<T, D>,
    F: Frame,
    B: Boundary<T, D>,
{
    /// Wraps an operator, a boundary plugin and an initial state at `t = 0`.
    pub fn new(op: SphAle<T, D, K, E, R, L, V, F>, bc: B, state: State<T, D>) -> Self {
        assert_eq!(
            op.len(),
            state.len(),
            "operator and state disagree on the particle count"
        );
        Simulation {
            op,
            bc,
            state,
            t: T::zero(),
            step: 0,
            evaluations: 0,
            exec: Parallelism::Serial,
            keep_last_good: false,
            last_good: None,
            stage_times: None,
            workspace: Workspace::new(),
            damping: None,
        }
    }

    /// Applies selective frequency damping after every step from now on (see
    /// [`crate::damping`]), or stops it with `None`. Refused for moving particles.
    pub fn set_damping(&mut self, damping: Option<FrequencyDamping<T, D>>) -> Result<(), String> {
        if damping.is_some() && F::MOVING {
            return Err("selective frequency damping needs fixed (Eulerian) particles: moving \
                        particles have no fixed place for the filtered state"
                .into());
        }
        self.damping = damping;
        Ok(())
    }

    /// Makes a multistep integrator restart at the next step. Needed after changing the state
    /// by hand between steps; a change of `t` is detected without it.
    pub fn reset_history(&mut self) {
        self.workspace.reset();
    }

    /// Records the current state as the last good one (reusing the checkpoint's storage).
    fn save_last_good(&mut self) {
        match &mut self.last_good {
            Some(c) => {
                c.t = self.t;
                c.step = self.step;
                c.state.clone_from(&self.state);
                c.memory = self.bc.memory();
            }
            None => {
                self.last_good = Some(Checkpoint {
                    t: self.t,
                    step: self.step,
                    state: self.state.clone(),
                    memory: self.bc.memory(),
                })
            }
        }
    }

    /// Takes one step of size `dt` with integrator `I` (then the damping, if set).
    pub fn step_with<I: Integrator<T>>(&mut self, integrator: &I, dt: T) {
        let mut sys = System {
            op: &mut self.op,
            bc: &mut self.bc,
            evaluations: &mut self.evaluations,
            exec: self.exec,
            timer: self.stage_times.as_mut(),
        };
        integrator.step(&mut sys, self.t, dt, &mut self.state, &mut self.workspace);
        if let Some(d) = &mut self.damping {
            d.apply(dt, &mut self.state, self.op.n_active);
        }
        self.t += dt;
        self.step += 1;
    }

    /// Runs to `cfg.t_end` (or `cfg.max_steps`, or until the observer stops it), checking for
    /// blow-up after every step. On blow-up the state is the first bad one and the error names
    /// the step, the particle, its position and the quantity; with `keep_last_good`,
    /// [`Simulation::last_good`] then holds the state one step earlier (or the initial state, if
    /// it passed the checks and the first step failed).
    pub fn run<I: Integrator<T>, O: Observer<T, D>>(
        &mut self,
        integrator: I,
        cfg: &RunConfig<T>,
        observer: &mut O,
    ) -> Result<RunStats, BlowUp> {
        let stable_dt = |sim: &mut Self| {
            let (acoustic, viscous) = sim.stable_dt_parts(cfg.cfl);
            acoustic.min(viscous * T::lit(integrator.viscous_dt_scale()))
        };
        // A blow-up above the integrator's measured stable CFL number says so.
        let cfl = cfg.cfl.to_f64_();
        let noted = |mut b: BlowUp| {
            b.cfl = integrator
                .measured_stable_cfl()
                .filter(|&stable| cfl > stable)
                .map(|stable| CflAbove {
                    cfl,
                    stable,
                    integrator: integrator.name(),
                });
            b
        };
        let mut dt = stable_dt(self);
        let start = self.step;
        let mut stopped_early = false;
        let mut interrupted = false;
        if self.keep_last_good && self.check(cfg.speed_bound).is_ok() {
            self.save_last_good();
        }
        while self.t < cfg.t_end && self.step - start < cfg.max_steps {
            if (self.step - start).is_multiple_of(cfg.dt_every.max(1)) {
                dt = stable_dt(self);
            }
            if dt.is_nan() || dt <= T::zero() {
                // Only a bad state (a negative density makes the sound speed negative) gives a
                // non-positive step: report it rather than integrate backwards.
                self.check_step(cfg.speed_bound).map_err(noted)?;
            }
            let this_dt = dt.min(cfg.t_end - self.t);
            self.step_with(&integrator, this_dt);
            self.check_step(cfg.speed_bound).map_err(noted)?;
            if self.keep_last_good {
                self.save_last_good();
            }
            if observer.needs_state(self.step) {
                self.sync(false);
            }
            if observer.observe(self.t, self.step, &self.state) == Flow::Stop {
                stopped_early = true;
                break;
            }
            if self.exec.any(crate::interrupt::requested()) {
                interrupted = true;
                break;
            }
        }
        // Whoever called reads the state next.
        self.sync(true);
        Ok(RunStats {
            steps: self.step - start,
            t: self.t.to_f64_(),
            stopped_early,
            interrupted,
            evaluations: self.evaluations,
        })
    }
}

impl<T, const D: usize, K, E, R, L, V, F, B> Simulation<T, D, K, E, R, L, V, F, B>
where
    T: Real,
    K: Kernel,
    E: Eos<T>,
    R: RiemannSolver<T>,
    L: Limiter,
    V: Viscosity<T, D>,
    F: Frame,
    B: Boundary<T, D>,
{
    /// Runs to `cfg.t_end` in chunks of `every` steps, calling `monitor` with the whole
    /// simulation and the observer at every step that is a multiple of `every` (counted from
    /// step 0, so a resumed run looks where the uninterrupted one did) and at the end (to
    /// measure loads, which need the operator, and to apply stopping rules: [`Flow::Stop`]
    /// ends the run). `observer` still sees every step.
    /// `max_steps` caps the step count, counted from step 0 (a restarted run included); the
    /// run also ends at `cfg.t_end`. The steps and their time steps are those of one
    /// [`Simulation::run`] to the same end: only where the monitor looks changes.
    /// On a [`crate::interrupt::request`] the run stops after the current step (the monitor
    /// called first if the step is one of its steps) with [`RunStats::interrupted`].
    pub fn run_monitored<I, O, M>(
        &mut self,
        integrator: I,
        cfg: &RunConfig<T>,
        every: u64,
        max_steps: Option<u64>,
        observer: &mut O,
        mut monitor: M,
    ) -> Result<RunStats, BlowUp>
    where
        I: Integrator<T>,
        O: Observer<T, D>,
        M: FnMut(&mut Self, &mut O) -> Flow,
    {
        let every = every.max(1);
        let mut steps = 0;
        let mut stopped_early = false;
        let mut interrupted = false;
        loop {
            let to_boundary = every - self.step % every;
            let chunk = RunConfig {
                max_steps: max_steps.map_or(to_boundary, |m| to_boundary.min(m.saturating_sub(self.step))),
                ..*cfg
            };
            let stats = self.run(integrator, &chunk, observer)?;
            steps += stats.steps;
            if stats.stopped_early {
                stopped_early = true;
                break;
            }
            let done = self.t >= cfg.t_end * (T::one() - T::lit(1e-12));
            let capped = max_steps.is_some_and(|m| self.step >= m);
            if (self.step.is_multiple_of(every) || done || capped) && monitor(self, observer) == Flow::Stop {
                stopped_early = true;
                break;
            }
            if stats.interrupted {
                interrupted = true;
                break;
            }
            if done || capped || stats.steps == 0 {
                break;
            }
        }
        Ok(RunStats {
            steps,
            t: self.t.to_f64_(),
            stopped_early,
            interrupted,
            evaluations: self.evaluations,
        })
    }
}

/// Detects a steady state: every monitored value varied by less than `tol` (its range over the
/// last `window` time units, relative to its magnitude or to `floor` when that is larger).
#[derive(Clone, Debug)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SteadyState {
    /// Relative tolerance.
    pub tol: f64,
    /// Time window over which the variation is measured.
    pub window: f64,
    /// Absolute floor for the relative measure.
    pub floor: f64,
    history: Vec<(f64, Vec<f64>)>,
}

impl SteadyState {
    /// A detector with tolerance `tol` over `window` time units.
    pub fn new(tol: f64, window: f64, floor: f64) -> Self {
        SteadyState {
            tol,
            window,
            floor,
            history: Vec::new(),
        }
    }

    /// Records monitors at time `t`; once the history spans the window, returns the largest
    /// relative range of any monitor over it.
    pub fn push(&mut self, t: f64, values: Vec<f64>) -> Option<f64> {
        self.history.push((t, values));
        let t0 = t - self.window;
        let first = self.history.iter().position(|(s, _)| *s >= t0)?;
        if first == 0 {
            return None;
        }
        self.history.drain(..first - 1);
        let last = &self.history.last()?.1;
        let mut worst = 0.0f64;
        for (k, v) in last.iter().enumerate() {
            let (lo, hi) = self
                .history
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), (_, h)| {
                    (lo.min(h[k]), hi.max(h[k]))
                });
            worst = worst.max((hi - lo) / v.abs().max(self.floor));
        }
        Some(worst)
    }

    /// True when the last variation is below tolerance.
    pub fn is_steady(&mut self, t: f64, values: Vec<f64>) -> bool {
        matches!(self.push(t, values), Some(c) if c < self.tol)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A decaying shear wave in a 12 x 12 periodic box.
    fn shear_wave() -> Simulation<
        f64,
        2,
        sph_kernel::WendlandC4,
        sph_kernel::Tait<f64>,
        sph_kernel::LowDissipation,
        sph_kernel::VanLeer,
        sph_kernel::FaceGradient,
        sph_kernel::Eulerian,
        (),
    > {
        let b = sph_boundaries::PeriodicBox::<f64, 2>::new(1.0, 12);
        let k = 2.0 * core::f64::consts::PI;
        let v: Vec<_> =
            b.x.iter()
                .map(|x| sph_kernel::Vector([0.1 * (k * x[1]).sin(), 0.0]))
                .collect();
        let n = b.x.len();
        let state = State::from_primitive(b.x.clone(), b.vol.clone(), &vec![1.0; n], &v);
        let eos = sph_kernel::Tait::new(1.0, 10.0);
        let op = SphAle::builder(eos, b.domain, vec![1.5 * b.dx; n]).mu(0.01).build();
        Simulation::new(op, (), state)
    }

    #[test]
    fn a_monitored_run_takes_the_steps_of_a_plain_one_and_stops_when_told() {
        let cfg = RunConfig::until(0.2, 10.0);
        let (mut plain, mut chunked) = (shear_wave(), shear_wave());
        let a = plain.run(crate::SspRk3, &cfg, &mut ()).unwrap();
        let mut seen = Vec::new();
        let b = chunked
            .run_monitored(crate::Scheme::SspRk3, &cfg, 7, None, &mut (), |sim, _| {
                seen.push(sim.step);
                Flow::Continue
            })
            .unwrap();
        assert_eq!((a.steps, a.evaluations), (b.steps, b.evaluations));
        assert_eq!(plain.state, chunked.state);
        // Every 7 steps, and once more at the end.
        assert!(
            seen.iter().rev().skip(1).all(|s| s % 7 == 0) && *seen.last().unwrap() == b.steps,
            "{seen:?}"
        );
        // A monitor that says stop ends the run at its chunk; a step cap at its step.
        let mut sim = shear_wave();
        let c = sim.run_monitored(crate::Scheme::SspRk3, &cfg, 5, None, &mut (), |sim, _| {
            if sim.step >= 10 {
                Flow::Stop
            } else {
                Flow::Continue
            }
        });
        assert_eq!((c.unwrap().steps, sim.step), (10, 10));
        let mut sim = shear_wave();
        let d = sim.run_monitored(crate::Scheme::SspRk3, &cfg, 5, Some(12), &mut (), |_, _| Flow::Continue);
        assert_eq!((d.unwrap().stopped_early, sim.step), (false, 12));
    }

    #[test]
    fn steady_state_needs_a_quiet_window() {
        let mut s = SteadyState::new(1e-3, 1.0, 1e-12);
        // An oscillation whose period equals the window never looks steady.
        let mut steady = false;
        for k in 0..400 {
            let t = k as f64 * 0.01;
            steady |= s.is_steady(t, vec![1.0 + 0.01 * (2.0 * std::f64::consts::PI * t).sin()]);
        }
        assert!(!steady);
        // A decaying transient becomes steady once its variation over the window is small.
        let mut s = SteadyState::new(1e-3, 1.0, 1e-12);
        let t_hit = (0..2000)
            .map(|k| k as f64 * 0.01)
            .find(|&t| s.is_steady(t, vec![1.0 + (-t).exp()]))
            .unwrap();
        // Range over [t-1, t] is e^-(t-1) (1 - e^-1) < 1e-3 (1 + e^-t): t ~ 7.45.
        assert!((t_hit - 7.45).abs() < 0.05, "{t_hit}");
    }
}
