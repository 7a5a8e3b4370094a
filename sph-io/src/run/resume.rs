//! Long runs: checkpoints written at a set interval of simulated or wall time (the last two
//! kept), one written on a stop request (a signal), and `--resume DIR`, which goes on from the
//! last complete checkpoint with the case's monitors where they were, so that an interrupted
//! and resumed run ends with the same results, bit for bit, as the run left alone.
//!
//! A checkpoint is [`crate::checkpoint`]'s file (the state, the integrator's history, the
//! damping filter, a checksum) with a JSON envelope beside the state: the case, its parameters
//! and models (a resume under other ones is refused with what differs), the wall time so far
//! and the case's monitors.

use super::RunError;
use super::RunOptions;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use sph_kernel::{Boundary, Eos, Frame, Kernel, Limiter, Real, RiemannSolver, Viscosity};
use sph_solvers::Simulation;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The envelope's format; a resume refuses another.
const ENVELOPE_FORMAT: u32 = 1;

/// The file name of the checkpoint at `step` (zero-padded, so names sort as steps do).
fn file_name(step: u64) -> String {
    format!("checkpoint-{step:012}.ckpt")
}

/// When and where a run writes its checkpoints.
#[derive(Clone, Debug, PartialEq)]
pub struct Checkpoints {
    /// The folder of the checkpoint files.
    pub dir: PathBuf,
    /// Every so much simulated time, in the case's time unit (`None`: not by simulated time).
    pub every: Option<f64>,
    /// Every so many seconds of wall time (`None`: not by wall time).
    pub wall: Option<f64>,
}

impl Checkpoints {
    /// Checkpoints into `dir` only when the run is interrupted.
    pub fn on_interrupt(dir: PathBuf) -> Self {
        Checkpoints {
            dir,
            every: None,
            wall: None,
        }
    }

    /// Checks the intervals, naming the first bad one.
    pub fn validate(&self) -> Result<(), RunError> {
        if let Some(e) = self.every {
            super::positive("checkpoint-every", e)?;
        }
        if let Some(w) = self.wall {
            super::positive("checkpoint-wall", w)?;
        }
        Ok(())
    }
}

/// What a checkpoint keeps beside the simulation's state.
#[derive(Serialize, Deserialize)]
struct Envelope<M> {
    format: u32,
    case: String,
    parameters: serde_json::Value,
    models: serde_json::Value,
    /// Wall time of the run up to the checkpoint, over all its sessions.
    wall_time_s: f64,
    monitors: M,
}

/// Writes a run's checkpoints as its [`Checkpoints`] say, keeping the last two.
pub struct Writer {
    policy: Checkpoints,
    case: &'static str,
    parameters: serde_json::Value,
    models: serde_json::Value,
    /// Simulated time (case unit) of the last checkpoint, or the start.
    last_t: f64,
    last_wall: Instant,
    /// Wall time of earlier sessions of this run (a resumed one).
    wall_before: f64,
    start: Instant,
    /// Checkpoints written in this session, and the wall time spent writing them.
    written: u32,
    spent: f64,
}

impl Writer {
    /// The writer of a run of `case` with `parameters` and `models`, starting at time `t0`
    /// (case unit) after `wall_before` seconds of earlier sessions; `None` when `options` ask
    /// for no checkpoints.
    pub fn new<P: Serialize, M: Serialize>(
        options: &RunOptions,
        case: &'static str,
        parameters: &P,
        models: &M,
        t0: f64,
        wall_before: f64,
    ) -> Option<Self> {
        let policy = options.checkpoints.clone()?;
        Some(Writer {
            policy,
            case,
            parameters: to_value(parameters),
            models: to_value(models),
            last_t: t0,
            last_wall: Instant::now(),
            wall_before,
            start: Instant::now(),
            written: 0,
            spent: 0.0,
        })
    }

    /// At the end of a session: after a stop request (`interrupted`) writes the checkpoint to
    /// go on from and says on stderr where it is; then says how many checkpoints the session
    /// wrote and what they cost against its wall time.
    pub fn close<T: Real, const D: usize, K, E, R, L, V, F, B: Boundary<T, D>, Mo: Serialize>(
        &mut self,
        sim: &Simulation<T, D, K, E, R, L, V, F, B>,
        t: f64,
        monitors: &Mo,
        interrupted: bool,
    ) {
        if interrupted {
            self.interrupted(sim, t, monitors);
        }
        self.finish();
    }

    /// Says on stderr how many checkpoints this session wrote and what they cost against its
    /// wall time (nothing when none were written).
    fn finish(&self) {
        if self.written > 0 {
            let session = self.start.elapsed().as_secs_f64();
            eprintln!(
                "{} checkpoint(s) written in {:.3} s, {:.2} % of this session's {:.1} s",
                self.written,
                self.spent,
                100.0 * self.spent / session.max(1e-9),
                session
            );
        }
    }

    /// The run's wall time so far, over all its sessions.
    pub fn wall_time(&self) -> f64 {
        self.wall_before + self.start.elapsed().as_secs_f64()
    }

    /// Whether a periodic checkpoint is due at time `t` (case unit).
    pub fn due(&self, t: f64) -> bool {
        self.policy.every.is_some_and(|e| t >= self.last_t + e * (1.0 - 1e-12))
            || self
                .policy
                .wall
                .is_some_and(|w| self.last_wall.elapsed().as_secs_f64() >= w)
    }

    /// Writes the checkpoint of `sim` at time `t` (case unit) with the case's `monitors`, then
    /// removes all but the last two; returns the file.
    pub fn write<T: Real, const D: usize, K, E, R, L, V, F, B: Boundary<T, D>, Mo: Serialize>(
        &mut self,
        sim: &Simulation<T, D, K, E, R, L, V, F, B>,
        t: f64,
        monitors: &Mo,
    ) -> std::io::Result<PathBuf> {
        let envelope = Envelope {
            format: ENVELOPE_FORMAT,
            case: self.case.to_string(),
            parameters: self.parameters.clone(),
            models: self.models.clone(),
            wall_time_s: self.wall_time(),
            monitors,
        };
        let path = self.policy.dir.join(file_name(sim.step));
        if !super::writes() {
            // Another rank writes it.
            self.last_t = t;
            self.last_wall = Instant::now();
            return Ok(path);
        }
        let began = Instant::now();
        let extra = serde_json::to_vec(&envelope).map_err(std::io::Error::other)?;
        crate::checkpoint::save_with(&path, sim, &extra)?;
        self.last_t = t;
        self.last_wall = Instant::now();
        for old in checkpoint_files(&self.policy.dir).into_iter().skip(2) {
            let _ = std::fs::remove_file(old);
        }
        self.written += 1;
        self.spent += began.elapsed().as_secs_f64();
        Ok(path)
    }

    /// [`Writer::write`] when due, reporting a failure on stderr once per failure.
    pub fn maybe_write<T: Real, const D: usize, K, E, R, L, V, F, B: Boundary<T, D>, Mo: Serialize>(
        &mut self,
        sim: &Simulation<T, D, K, E, R, L, V, F, B>,
        t: f64,
        monitors: &Mo,
    ) {
        if self.due(t) {
            if let Err(e) = self.write(sim, t, monitors) {
                eprintln!(
                    "warning: could not write a checkpoint in {}: {e}",
                    self.policy.dir.display()
                );
                // Try again at the next interval, not at every step.
                self.last_t = t;
                self.last_wall = Instant::now();
            }
        }
    }

    /// After a stop request: writes a checkpoint of `sim` and says on stderr where it is (the
    /// caller, which knows how the run was started, says how to go on).
    fn interrupted<T: Real, const D: usize, K, E, R, L, V, F, B: Boundary<T, D>, Mo: Serialize>(
        &mut self,
        sim: &Simulation<T, D, K, E, R, L, V, F, B>,
        t: f64,
        monitors: &Mo,
    ) {
        match self.write(sim, t, monitors) {
            Ok(_) if !super::writes() => {}
            Ok(path) => eprintln!(
                "interrupted at step {} (t = {t:.6}): checkpoint {}",
                sim.step,
                path.display()
            ),
            Err(e) => eprintln!(
                "interrupted at step {}, but the checkpoint could not be written in {}: {e}",
                sim.step,
                self.policy.dir.display()
            ),
        }
    }
}

fn to_value<S: Serialize>(s: &S) -> serde_json::Value {
    serde_json::to_value(s).unwrap_or(serde_json::Value::Null)
}

/// The checkpoint files in `dir`, the latest first.
pub fn checkpoint_files(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .flatten()
        .map(|e| e.path())
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("checkpoint-") && n.ends_with(".ckpt"))
        })
        .collect();
    files.sort();
    files.reverse();
    files
}

/// What a resume found: the case's monitors and the wall time of the earlier sessions.
pub struct Resumed<M> {
    /// The case's monitors at the checkpoint.
    pub monitors: M,
    /// Wall time of the run before the resume.
    pub wall_time_s: f64,
    /// The checkpoint resumed from.
    pub file: PathBuf,
}

/// What `--resume` asks of a case: with `options.resume` set, [`resume`] from that folder and say
/// on stderr where the run goes on (its time in the case's unit: `time_unit` is that unit in
/// simulation time, `unit` its name); without it, `None`.
#[allow(clippy::too_many_arguments)]
pub fn from_options<M: DeserializeOwned, P: Serialize, Mo: Serialize, T: Real, const D: usize, K, E, R, L, V, F, B>(
    options: &RunOptions,
    sim: &mut Simulation<T, D, K, E, R, L, V, F, B>,
    case: &'static str,
    parameters: &P,
    models: &Mo,
    time_unit: f64,
    unit: &str,
) -> Result<Option<Resumed<M>>, RunError>
where
    K: Kernel,
    E: Eos<T>,
    R: RiemannSolver<T>,
    L: Limiter,
    V: Viscosity<T, D>,
    F: Frame,
    B: Boundary<T, D>,
{
    let Some(dir) = &options.resume else {
        return Ok(None);
    };
    let r = resume(dir, sim, case, parameters, models)?;
    if super::writes() {
        eprintln!(
            "resuming from {} (step {}, t = {:.4} {unit})",
            r.file.display(),
            sim.step,
            sim.t.to_f64_() / time_unit
        );
    }
    Ok(Some(r))
}

/// Puts the last complete checkpoint in `dir` into `sim` and returns the case's monitors: the
/// latest file first, an earlier one when the latest is damaged (a warning says so). Refused,
/// naming what differs, when the checkpoint is of another case or of other parameters or
/// models.
pub fn resume<M: DeserializeOwned, P: Serialize, Mo: Serialize, T: Real, const D: usize, K, E, R, L, V, F, B>(
    dir: &Path,
    sim: &mut Simulation<T, D, K, E, R, L, V, F, B>,
    case: &'static str,
    parameters: &P,
    models: &Mo,
) -> Result<Resumed<M>, RunError>
where
    K: Kernel,
    E: Eos<T>,
    R: RiemannSolver<T>,
    L: Limiter,
    V: Viscosity<T, D>,
    F: Frame,
    B: Boundary<T, D>,
{
    let err = |m: String| RunError::input("resume", m);
    let files = checkpoint_files(dir);
    if files.is_empty() {
        return Err(err(format!("no checkpoint-*.ckpt files in {}", dir.display())));
    }
    let mut problems = Vec::new();
    for file in &files {
        let saved = match crate::checkpoint::load::<D>(file) {
            Ok(s) => s,
            Err(e) => {
                if super::writes() {
                    eprintln!("warning: {} is not usable ({e}); trying an earlier one", file.display());
                }
                problems.push(format!("{}: {e}", file.display()));
                continue;
            }
        };
        // The monitors are read once the case and settings are known to match: another
        // case's monitors would not parse, and the error should say why.
        let envelope: Envelope<serde_json::Value> = serde_json::from_slice(&saved.extra).map_err(|e| {
            err(format!(
                "{} holds no run envelope this version reads ({e}): was it written by --checkpoint-every or an interrupt?",
                file.display()
            ))
        })?;
        if envelope.format != ENVELOPE_FORMAT {
            return Err(err(format!(
                "{}: envelope format {}, this version reads {ENVELOPE_FORMAT}",
                file.display(),
                envelope.format
            )));
        }
        if envelope.case != case {
            return Err(err(format!(
                "{} is a checkpoint of the {} case, not of {case}",
                file.display(),
                envelope.case
            )));
        }
        let mut diffs = differences("", &envelope.parameters, &to_value(parameters));
        diffs.extend(differences("models.", &envelope.models, &to_value(models)));
        if !diffs.is_empty() {
            return Err(err(format!(
                "{} was written with other settings; resume with the same ones ({})",
                file.display(),
                diffs.join("; ")
            )));
        }
        let monitors = M::deserialize(envelope.monitors)
            .map_err(|e| err(format!("{}: the case's monitors do not read back: {e}", file.display())))?;
        crate::checkpoint::restore(sim, saved).map_err(|e| err(format!("{}: {e}", file.display())))?;
        return Ok(Resumed {
            monitors,
            wall_time_s: envelope.wall_time_s,
            file: file.clone(),
        });
    }
    Err(err(format!("no usable checkpoint: {}", problems.join("; "))))
}

/// The keys whose values differ between the checkpoint's `saved` and this run's `now`, as
/// "key: checkpoint X, this run Y".
fn differences(prefix: &str, saved: &serde_json::Value, now: &serde_json::Value) -> Vec<String> {
    use serde_json::Value;
    match (saved, now) {
        (Value::Object(a), Value::Object(b)) => {
            let mut keys: Vec<&String> = a.keys().chain(b.keys()).collect();
            keys.sort();
            keys.dedup();
            keys.into_iter()
                .filter_map(|k| {
                    let (x, y) = (a.get(k).unwrap_or(&Value::Null), b.get(k).unwrap_or(&Value::Null));
                    (x != y).then(|| format!("{prefix}{k}: checkpoint {x}, this run {y}"))
                })
                .collect()
        }
        _ if saved != now => vec![format!("{prefix}: checkpoint {saved}, this run {now}")],
        _ => Vec::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn differences_name_each_key_that_differs() {
        let a = serde_json::json!({"re": 100.0, "resolution": 10, "cfl": null});
        let b = serde_json::json!({"re": 40.0, "resolution": 10, "cfl": 0.5});
        let d = differences("", &a, &b);
        assert_eq!(
            d,
            vec![
                "cfl: checkpoint null, this run 0.5",
                "re: checkpoint 100.0, this run 40.0"
            ]
        );
        assert!(differences("", &a, &a).is_empty());
    }

    #[test]
    fn checkpoint_names_sort_as_their_steps() {
        assert!(file_name(999) < file_name(1000));
        assert_eq!(file_name(42), "checkpoint-000000000042.ckpt");
    }
}
