//! What every run does around its time loop, for any case: the options cases share
//! ([`RunOptions`]), the error a run ends with ([`RunError`]), per-step outputs (VTK snapshots
//! and Rerun frames, [`outputs`]), and long runs that survive interruption (periodic
//! checkpoints with the case's monitors and `--resume`, [`resume`]), and the progress shown
//! on stderr ([`Progress`]).
//!
//! A case builds its [`sph_solvers::Simulation`], opens a [`Session`] on it (set-up,
//! `--restart`, `--resume`), runs through [`Session::run`] with an observer holding its
//! monitors and an [`outputs::Outputs`], and ends with [`Session::finish`] (the last good
//! state on a blow-up, checkpoints after the run).

pub mod outputs;
pub mod progress;
pub mod resume;
pub mod session;

pub use progress::Progress;
pub use session::{CaseInfo, Checkpointer, Session};

use crate::visual::Visual;
use sph_solvers::Parallelism;
use std::fmt;
use std::path::PathBuf;

/// Why a run could not produce a result.
#[derive(Debug)]
pub enum RunError {
    /// A bad parameter: its name (the flag or scene key without `--`) and what is wrong
    /// (exit code 2).
    Input {
        /// The parameter.
        name: &'static str,
        /// What is wrong with it.
        message: String,
    },
    /// The run became unstable (exit code 1).
    Unstable(sph_solvers::BlowUp),
}

impl RunError {
    /// A bad-input error for parameter `name`.
    pub fn input(name: &'static str, message: String) -> Self {
        RunError::Input { name, message }
    }
    /// The process exit code for this error.
    pub fn exit_code(&self) -> i32 {
        match self {
            RunError::Input { .. } => 2,
            RunError::Unstable(_) => 1,
        }
    }
}

impl fmt::Display for RunError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RunError::Input { name, message } => write!(f, "invalid --{name}: {message}"),
            RunError::Unstable(b) => write!(f, "{b}"),
        }
    }
}

impl std::error::Error for RunError {}

/// A study's bad parameter is a bad input (exit code 2), named the same way.
impl From<sph_solvers::studies::ParamError> for RunError {
    fn from(e: sph_solvers::studies::ParamError) -> Self {
        RunError::Input {
            name: e.name,
            message: e.message,
        }
    }
}

/// The largest particle count a case accepts (about 10 GB of state and pair geometry).
pub const MAX_PARTICLES: f64 = 2.0e7;

/// Checks that an estimated particle count fits in [`MAX_PARTICLES`].
pub fn particle_budget(name: &'static str, particles: f64) -> Result<(), RunError> {
    if particles > MAX_PARTICLES {
        return Err(RunError::input(
            name,
            format!("the run would need about {particles:.2e} particles, above the limit of {MAX_PARTICLES:.0e}"),
        ));
    }
    Ok(())
}

/// Checks that `value` is finite and positive.
pub fn positive(name: &'static str, value: f64) -> Result<(), RunError> {
    if !value.is_finite() || value <= 0.0 {
        return Err(RunError::input(
            name,
            format!("{value} must be a finite positive number"),
        ));
    }
    Ok(())
}

/// Checks that `value` lies in `[lo, hi]`.
pub fn range(name: &'static str, value: f64, lo: f64, hi: f64) -> Result<(), RunError> {
    if !value.is_finite() || value < lo || value > hi {
        return Err(RunError::input(
            name,
            format!("{value} is outside the accepted range [{lo}, {hi}]"),
        ));
    }
    Ok(())
}

static WRITES: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(true);

/// Whether this process writes the runs' files (snapshots, checkpoints, the last good state)
/// and shows their progress: true, but on the ranks other than 0 of an MPI run, which compute
/// the same run with the same options (so that they take the same branches) and leave the
/// files to rank 0.
pub fn writes() -> bool {
    WRITES.load(std::sync::atomic::Ordering::Relaxed)
}

/// Sets [`writes`] for the whole process (a program under `mpirun`, from its rank).
pub fn set_writes(on: bool) {
    WRITES.store(on, std::sync::atomic::Ordering::Relaxed);
}

/// The options every case shares: how the loops run, progress, output files and recordings.
#[derive(Clone, Debug, PartialEq)]
pub struct RunOptions {
    /// How the pair loops run (results do not depend on it).
    pub exec: Parallelism,
    /// Show progress on stderr.
    pub progress: bool,
    /// Particle snapshots for ParaView: every so many steps and at the run's last step into a
    /// directory (`.vtu` files, `snapshots.pvd`, the walls in `walls.vtu`; see
    /// [`crate::vtk::ParticleSnapshots`]); `None` for none.
    pub snapshots: Option<(u64, PathBuf)>,
    /// Write a checkpoint of the final state to this file (see [`crate::checkpoint`]).
    pub checkpoint: Option<PathBuf>,
    /// Start from this checkpoint (written by a run with the same parameters) instead of the
    /// initial state.
    pub restart: Option<PathBuf>,
    /// On a blow-up, write the last good state (a checkpoint one step before the failure) to
    /// this file.
    pub last_good: Option<PathBuf>,
    /// Periodic checkpoints, and the one written when the run is interrupted (`None`: none).
    pub checkpoints: Option<resume::Checkpoints>,
    /// Go on from the last complete checkpoint in this folder (written by `checkpoints`), with
    /// the case's monitors where they were.
    pub resume: Option<PathBuf>,
    /// A Rerun recording of the run (see [`crate::visual`]).
    pub visual: Option<Visual>,
}

impl RunOptions {
    /// No progress, no files, the best executor: what tests and benchmarks use.
    pub fn quiet() -> Self {
        RunOptions {
            exec: Parallelism::best(),
            progress: false,
            snapshots: None,
            checkpoint: None,
            restart: None,
            last_good: None,
            checkpoints: None,
            resume: None,
            visual: None,
        }
    }

    /// Checks the options, naming the first bad one.
    pub fn validate(&self) -> Result<(), RunError> {
        if matches!(self.snapshots, Some((0, _))) {
            return Err(RunError::input("snapshots", "0 steps between snapshots".into()));
        }
        if let Some(v) = &self.visual {
            v.validate()?;
        }
        if let Some(c) = &self.checkpoints {
            c.validate()?;
        }
        if self.resume.is_some() && self.restart.is_some() {
            return Err(RunError::input(
                "resume",
                "--resume goes on with an interrupted run, --restart starts a new one from a state: give one".into(),
            ));
        }
        Ok(())
    }
}

impl Default for RunOptions {
    fn default() -> Self {
        Self::quiet()
    }
}
