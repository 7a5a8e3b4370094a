//! What every case does around its time loop, in one place: VTK snapshots
//! ([`crate::vtk::ParticleSnapshots`]) and Rerun frames as an observer, restart from a
//! checkpoint, the final checkpoint, and the last good state on a blow-up
//! ([`crate::checkpoint`]), with the messages the command line prints.

use super::RunError;
use super::RunOptions;
use sph_kernel::{Boundary, Domain, Eos, Frame, Kernel, Limiter, Real, RiemannSolver, State, Viscosity, Walls};
use sph_solvers::{BlowUp, Flow, Observer, RunStats, Simulation};
use std::any::Any;
use std::path::Path;

/// `x` as a `Y` when it is one (an `f64` run's value seen through a generic type), else `None`.
pub fn as_f64<X: Any, Y: Any>(x: &X) -> Option<&Y> {
    (x as &dyn Any).downcast_ref::<Y>()
}

/// Per-step outputs of a run: VTK snapshots every so many steps and Rerun frames. Snapshot
/// times are divided by `time_unit` (the case's time unit in simulation time).
pub struct Outputs<E> {
    /// Active particles (the ghosts are not written).
    pub n_active: usize,
    /// The equation of state (for the snapshots' pressure).
    pub eos: E,
    /// The case's time unit in simulation time.
    pub time_unit: f64,
    /// The snapshots, if any.
    pub snapshots: Option<crate::vtk::ParticleSnapshots<E>>,
    /// The recording (off when none was asked for).
    pub visual: crate::visual::Recorder,
    /// Steps between the snapshots asked for, on every process (only one writes them).
    snapshot_every: Option<u64>,
}

impl<E: Clone> Outputs<E> {
    /// The outputs `options` ask for, with the recording `visual`.
    pub fn new(options: &RunOptions, n_active: usize, eos: E, time_unit: f64, visual: crate::visual::Recorder) -> Self {
        Outputs {
            snapshots: options
                .snapshots
                .as_ref()
                .filter(|_| super::writes())
                .map(|(every, dir)| crate::vtk::ParticleSnapshots::new(*every, dir, n_active, eos.clone(), time_unit)),
            n_active,
            eos,
            time_unit,
            visual,
            snapshot_every: options.snapshots.as_ref().map(|(every, _)| (*every).max(1)),
        }
    }

    /// Whether [`Outputs::record`] reads the state after step `step`: a snapshot is due, or a
    /// recording runs. The same answer on every process of a distributed run.
    pub fn needs_state(&self, step: u64) -> bool {
        self.snapshot_every.is_some_and(|every| step.is_multiple_of(every)) || self.visual.is_on()
    }

    /// Gives the snapshots what they need besides the particles: `domain` and the smoothing
    /// lengths `h` of all particles (ghosts included) for the field `vorticity`, the SPH curl
    /// with kernel `K` ([`crate::vtk::ParticleSnapshots::with_vorticity`]: a scalar in 2D, a
    /// vector in 3D), and the wall elements `walls`, written once to
    /// `walls.vtu` beside the snapshots ([`crate::vtk::ParticleSnapshots::with_walls`]).
    pub fn geometry<T: Real, K: Kernel, const D: usize>(
        mut self,
        domain: &Domain<T, D>,
        h: &[T],
        walls: &Walls<T, D>,
    ) -> Self {
        self.snapshots = self
            .snapshots
            .map(|s| s.with_walls(walls).with_vorticity::<K, T, D>(domain, h));
        self
    }

    /// The walls as they are at time `t` and `step`, for walls that move: the snapshots write
    /// them beside each one from now on ([`crate::vtk::ParticleSnapshots::set_walls`]) and the
    /// recording draws them ([`crate::visual::Recorder::walls_now`]).
    pub fn walls_now<const D: usize>(&mut self, t: f64, step: u64, walls: &Walls<f64, D>) {
        if let Some(s) = &mut self.snapshots {
            s.set_walls(walls);
        }
        self.visual.walls_now(t, step, walls);
    }

    /// Writes and draws the first `n_active` particles from now on, with the smoothing
    /// lengths `h` of all particles (a run whose particles split). A snapshot collection with
    /// the vorticity field keeps the smoothing lengths it was given: give it none in such a
    /// run (the recording takes `h`).
    pub fn set_particles(&mut self, n_active: usize, h: &[f64]) {
        self.n_active = n_active;
        if let Some(s) = &mut self.snapshots {
            s.n_active = n_active;
        }
        self.visual.set_particles(n_active, h);
    }

    /// Continues the snapshot collection of an earlier session of a resumed run, up to `step`.
    pub fn resumed_at(&mut self, step: u64) {
        if let Some(snapshots) = &mut self.snapshots {
            snapshots.resumed_at(step);
        }
    }

    /// Writes a snapshot if one is due and logs a Rerun frame (kernel `K`, for the vorticity);
    /// a failed snapshot write is reported once and ends the series.
    pub fn record<T: Real, K: Kernel, const D: usize>(&mut self, t: T, step: u64, s: &State<T, D>)
    where
        E: Eos<T>,
    {
        if let Some(snapshots) = &mut self.snapshots {
            if let Err(e) = snapshots.record(t, step, s) {
                eprintln!("warning: snapshots stopped: {e}");
                self.snapshots = None;
            }
        }
        if let Some(s) = as_f64::<_, State<f64, D>>(s) {
            self.visual.frame::<K, D>(t.to_f64_(), step, s);
        }
    }
}

impl<E> Outputs<E> {
    /// After the run `run` of `sim`: unless it blew up, writes the snapshot of the final state
    /// if it was not due (so that the collection ends at the run's final time, also after a
    /// stop request; a blow-up's state is the `--last-good` checkpoint's business) and logs
    /// the final Rerun frame likewise; then closes the recording.
    pub fn finish<T: Real, const D: usize, K: Kernel, SE, R, L, V, F, B>(
        &mut self,
        sim: &Simulation<T, D, K, SE, R, L, V, F, B>,
        run: &Result<RunStats, BlowUp>,
    ) where
        E: Eos<T>,
    {
        if let (Some(snapshots), Ok(_)) = (&mut self.snapshots, run) {
            if let Err(e) = snapshots.finish(sim.t, sim.step, &sim.state) {
                eprintln!("warning: snapshots stopped: {e}");
                self.snapshots = None;
            }
        }
        if let (Some(s), Ok(_)) = (as_f64::<_, State<f64, D>>(&sim.state), run) {
            self.visual.final_frame::<K, D>(sim.t.to_f64_(), sim.step, s);
        }
        self.visual.finish();
    }
}

/// [`Outputs::record`] after every step, for kernel `K`.
pub struct Recording<'a, E, K> {
    /// The outputs.
    pub outputs: &'a mut Outputs<E>,
    kernel: core::marker::PhantomData<K>,
}

impl<'a, E, K> Recording<'a, E, K> {
    /// Records into `outputs`.
    pub fn new(outputs: &'a mut Outputs<E>) -> Self {
        Recording {
            outputs,
            kernel: core::marker::PhantomData,
        }
    }
}

impl<T: Real, const D: usize, E: Eos<T>, K: Kernel> Observer<T, D> for Recording<'_, E, K> {
    fn observe(&mut self, t: T, step: u64, s: &State<T, D>) -> Flow {
        self.outputs.record::<T, K, D>(t, step, s);
        Flow::Continue
    }

    fn needs_state(&self, step: u64) -> bool {
        self.outputs.needs_state(step)
    }
}

/// Sets `sim` up as `options` ask (the executor, per-stage timings, the last good state kept
/// for a blow-up) and puts the checkpoint `options.restart` names (if any) into it; returns
/// the time it starts from (`None`: from the initial state).
pub fn prepare<T: Real, const D: usize, K, E, R, L, V, F, B: Boundary<T, D>>(
    sim: &mut Simulation<T, D, K, E, R, L, V, F, B>,
    options: &RunOptions,
) -> Result<Option<f64>, RunError>
where
    K: Kernel,
    E: Eos<T>,
    R: RiemannSolver<T>,
    L: Limiter,
    V: Viscosity<T, D>,
    F: Frame,
{
    sim.exec = options.exec;
    sim.stage_times = Some(sph_solvers::StageTimes::default());
    sim.keep_last_good = true;
    let Some(path) = &options.restart else {
        return Ok(None);
    };
    crate::checkpoint::restart(sim, path)
        .map_err(|e| RunError::input("restart", format!("{}: {e}", path.display())))?;
    Ok(Some(sim.t.to_f64_()))
}

/// Writes the final checkpoint `options.checkpoint` names (if any); a failure is a warning.
pub fn checkpoint<T: Real, const D: usize, K, E, R, L, V, F, B: Boundary<T, D>>(
    sim: &Simulation<T, D, K, E, R, L, V, F, B>,
    options: &RunOptions,
) {
    if let Some(path) = options.checkpoint.as_ref().filter(|_| super::writes()) {
        if let Err(e) = crate::checkpoint::save(path, sim) {
            eprintln!("warning: could not write the checkpoint {}: {e}", path.display());
        }
    }
}

/// After the blow-up `b`, writes [`Simulation::last_good`] (when it was kept) to `path` as a
/// checkpoint (see [`crate::checkpoint`]; a `--restart` from it starts one step before the
/// failure) and says where on stderr; returns the error to report.
pub fn save_last_good<T: Real, const D: usize, K, E, R, L, V, F, B>(
    sim: &Simulation<T, D, K, E, R, L, V, F, B>,
    path: Option<&Path>,
    b: sph_solvers::BlowUp,
) -> RunError {
    save_last_good_as(sim, path, b, true)
}

/// [`save_last_good`] for a case that cannot restart from a checkpoint yet (its state holds
/// what the format does not: free bodies, erosion depths), when `restartable` is false: the
/// message then says the checkpoint holds the particles only.
pub fn save_last_good_as<T: Real, const D: usize, K, E, R, L, V, F, B>(
    sim: &Simulation<T, D, K, E, R, L, V, F, B>,
    path: Option<&Path>,
    b: sph_solvers::BlowUp,
    restartable: bool,
) -> RunError {
    if let Some(path) = path.filter(|_| super::writes()) {
        match crate::checkpoint::save_last_good(sim, path) {
            Ok(Some((step, t))) => {
                // In the units of the blow-up's message, where the case gave them.
                let t = match &b.units {
                    Some(u) => format!("{} {}", sph_solvers::run::sig4(t / u.time.0), u.time.1),
                    None => format!("{t:.6e}"),
                };
                if restartable {
                    eprintln!(
                        "last good state (step {step}, t = {t}) saved to {} (a checkpoint: --restart {} goes on from it)",
                        path.display(),
                        path.display()
                    )
                } else {
                    eprintln!(
                        "last good state (step {step}, t = {t}) saved to {} (the particles only: this case \
                         cannot restart from a checkpoint yet)",
                        path.display()
                    )
                }
            }
            Ok(None) => {}
            Err(e) => eprintln!(
                "warning: could not write the last good state to {}: {e}",
                path.display()
            ),
        }
    }
    RunError::Unstable(b)
}
