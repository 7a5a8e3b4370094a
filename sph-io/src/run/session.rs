//! One session of a case's run, from set-up to the files after it: [`Session::open`] sets the
//! simulation up as the [`RunOptions`] ask (executor, stage timings, the last good state kept,
//! `--restart`) and goes on from a `--resume` checkpoint with the case's monitors;
//! [`Session::run`] runs the time loop of [`Simulation::run_monitored`] with a
//! [`Checkpointer`] handed to the case's monitor, so that periodic checkpoints carry the
//! monitors; [`Session::finish`] writes the last good state after a blow-up, or else the
//! checkpoint of a stop request and the final checkpoint.
//!
//! Wall time, the steps of the run and its rate count every session of a resumed run, so that
//! a report reads the same whether the run was interrupted or not.

use super::outputs;
use super::resume::{self, Writer};
use super::{RunError, RunOptions};
use serde::de::DeserializeOwned;
use serde::Serialize;
use sph_kernel::{Boundary, Eos, Executor, Frame, Kernel, Limiter, Real, RiemannSolver, Viscosity};
use sph_solvers::{BlowUp, Flow, Integrator, Observer, RunConfig, RunStats, Simulation};
use std::time::Instant;

/// What the driver needs to know of the case: its name, its parameters and models (a resume
/// under other ones is refused), and its time unit.
pub struct CaseInfo<'a, P, M> {
    /// The case's name, as its reports spell it.
    pub name: &'static str,
    /// Its parameters (stored in checkpoints, compared on a resume).
    pub parameters: &'a P,
    /// Its models, likewise.
    pub models: &'a M,
    /// The case's time unit in simulation time (1 when the case runs in its own units).
    pub time_unit: f64,
    /// The unit's name in messages (`"D/U"`).
    pub unit: &'static str,
}

/// A session of a run (see the [module documentation](self)).
pub struct Session<'o> {
    options: &'o RunOptions,
    writer: Option<Writer>,
    time_unit: f64,
    first_step: u64,
    restarted_at: Option<f64>,
    resumed: bool,
    wall_before: f64,
    start: Instant,
}

/// Writes the periodic checkpoints of a run as they fall due; the case's monitor calls
/// [`Checkpointer::maybe_write`] with the monitors a resume must find.
pub struct Checkpointer<'w> {
    writer: &'w mut Option<Writer>,
    time_unit: f64,
}

impl Checkpointer<'_> {
    /// Writes a checkpoint of `sim` with `monitors` if one is due (a failure is a warning).
    pub fn maybe_write<T: Real, const D: usize, K, E, R, L, V, F, B: Boundary<T, D>, M: Serialize>(
        &mut self,
        sim: &Simulation<T, D, K, E, R, L, V, F, B>,
        monitors: &M,
    ) {
        if let Some(w) = self.writer {
            w.maybe_write(sim, sim.t.to_f64_() / self.time_unit, monitors);
        }
    }
}

impl<'o> Session<'o> {
    /// Sets `sim` up as `options` ask and, with `--resume`, puts the last complete checkpoint
    /// into it; returns the session and the case's monitors at that checkpoint (`None` for a
    /// fresh run or a `--restart`).
    pub fn open<Mon, P, M, T, const D: usize, K, E, R, L, V, F, B>(
        sim: &mut Simulation<T, D, K, E, R, L, V, F, B>,
        options: &'o RunOptions,
        case: &CaseInfo<'_, P, M>,
    ) -> Result<(Self, Option<Mon>), RunError>
    where
        Mon: DeserializeOwned,
        P: Serialize,
        M: Serialize,
        T: Real,
        K: Kernel,
        E: Eos<T>,
        R: RiemannSolver<T>,
        L: Limiter,
        V: Viscosity<T, D>,
        F: Frame,
        B: Boundary<T, D>,
    {
        let restarted_at = outputs::prepare(sim, options)?;
        let resumed = resume::from_options::<Mon, _, _, _, D, _, _, _, _, _, _, _>(
            options,
            sim,
            case.name,
            case.parameters,
            case.models,
            case.time_unit,
            case.unit,
        )?;
        // A distributed run: every process must own particles (the fixed frames' shares are
        // balanced by pair counts, which the pair lists give).
        let procs = sim.exec.process().1;
        if procs > 1 {
            if !F::MOVING {
                sim.op.build(&sim.state);
            }
            sim.op.partition(procs).map_err(|m| RunError::input("ranks", m))?;
        }
        // Steps of this run: all of them for a fresh or resumed run, those after the state of
        // a --restart.
        let first_step = if resumed.is_some() { 0 } else { sim.step };
        let (monitors, wall_before) = match resumed {
            Some(r) => (Some(r.monitors), r.wall_time_s),
            None => (None, 0.0),
        };
        let writer = Writer::new(
            options,
            case.name,
            case.parameters,
            case.models,
            sim.t.to_f64_() / case.time_unit,
            wall_before,
        );
        let session = Session {
            options,
            writer,
            time_unit: case.time_unit,
            first_step,
            restarted_at,
            resumed: monitors.is_some(),
            wall_before,
            start: Instant::now(),
        };
        Ok((session, monitors))
    }

    /// The time (simulation time) of the `--restart` state the run started from, if any.
    pub fn restarted_at(&self) -> Option<f64> {
        self.restarted_at
    }

    /// Whether this session goes on from a `--resume` checkpoint.
    pub fn resumed(&self) -> bool {
        self.resumed
    }

    /// [`Simulation::run_monitored`] with `monitor` called every `every` steps and handed a
    /// [`Checkpointer`]; the wall clock of the session starts here.
    #[allow(clippy::too_many_arguments)]
    pub fn run<T: Real, const D: usize, K, E, R, L, V, F, B: Boundary<T, D>, I, O, Mo>(
        &mut self,
        sim: &mut Simulation<T, D, K, E, R, L, V, F, B>,
        integrator: I,
        cfg: &RunConfig<T>,
        every: u64,
        max_steps: Option<u64>,
        observer: &mut O,
        mut monitor: Mo,
    ) -> Result<RunStats, BlowUp>
    where
        I: Integrator<T>,
        O: Observer<T, D>,
        Mo: FnMut(&mut Simulation<T, D, K, E, R, L, V, F, B>, &mut O, &mut Checkpointer<'_>) -> Flow,
        K: Kernel,
        E: Eos<T>,
        R: RiemannSolver<T>,
        L: Limiter,
        V: Viscosity<T, D>,
        F: Frame,
    {
        self.start = Instant::now();
        let mut ck = Checkpointer {
            writer: &mut self.writer,
            time_unit: self.time_unit,
        };
        sim.run_monitored(integrator, cfg, every, max_steps, observer, |sim, obs| {
            monitor(sim, obs, &mut ck)
        })
    }

    /// After the run: on a blow-up, writes the last good state (`--last-good`) and returns the
    /// error; else, after a stop request, writes the checkpoint to go on from (with `monitors`),
    /// then the final checkpoint (`--checkpoint`).
    pub fn finish<T: Real, const D: usize, K, E, R, L, V, F, B: Boundary<T, D>, M: Serialize>(
        &mut self,
        sim: &Simulation<T, D, K, E, R, L, V, F, B>,
        run: Result<RunStats, BlowUp>,
        monitors: &M,
    ) -> Result<RunStats, RunError> {
        let stats = run.map_err(|b| outputs::save_last_good(sim, self.options.last_good.as_deref(), b))?;
        if let Some(w) = &mut self.writer {
            w.close(sim, sim.t.to_f64_() / self.time_unit, monitors, stats.interrupted);
        }
        outputs::checkpoint(sim, self.options);
        Ok(stats)
    }

    /// Wall time of the run so far, over all its sessions.
    pub fn wall_time(&self) -> f64 {
        self.wall_before + self.start.elapsed().as_secs_f64()
    }

    /// Wall time of the sessions before this one (0 for a run that was not resumed).
    pub fn wall_before(&self) -> f64 {
        self.wall_before
    }

    /// Steps of the run up to `step`: all of them for a fresh or resumed run, those after the
    /// state of a `--restart`.
    pub fn steps(&self, step: u64) -> u64 {
        step - self.first_step
    }

    /// Particle steps per second of wall time in this session, for `n` particles and the
    /// session's `stats`.
    pub fn rate(&self, n: usize, stats: &RunStats) -> f64 {
        n as f64 * stats.steps as f64 / self.start.elapsed().as_secs_f64()
    }
}
