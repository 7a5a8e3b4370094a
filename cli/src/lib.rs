//! # cli
//!
//! The library behind the `sph` binary: the paper's cases and the validation cases as
//! implementations of [`cases::Case`], generic over the kernel, the frame and the model types
//! (so tests, benchmarks and user crates call them directly, with their own models through
//! [`cases::run_case`]), the registry of named models ([`models::dispatch`]), and small helpers
//! for errors and progress.
//!
//! Depends on every other crate of the toolkit (`sph-kernel`, `sph-boundaries`, `sph-solvers`,
//! `sph-io`, with its `plot` feature for the SVG figures) and on `clap`, `indicatif` and
//! `serde` for the command line, the progress bar and the JSON summaries. Features:
//! - `rayon` (default): the cases run their pair loops on all cores
//!   ([`sph_solvers::Parallelism::best`]); results are bit-identical to one thread.
//! - `rerun` (off): the cases' `--rerun` and `--rrd FILE` record particles, walls and monitors
//!   for the Rerun viewer ([`visual`]); without it those flags are an input error.
//!
//! ```
//! use cli::cases::taylor_green::{run, TaylorGreen};
//! use cli::models::ModelChoice;
//! // The Taylor-Green vortex at 32 x 32 particles with the default models (about a second):
//! // the decay rate is within 0.2 % of the analytic one.
//! let case = TaylorGreen { resolution: 32, ..TaylorGreen::default() };
//! let report = run(&case, &ModelChoice::default()).unwrap();
//! assert!(report.decay_rate_error < 0.01, "{}", report.decay_rate_error);
//! ```
#![warn(missing_docs)]
// Index loops over parallel structure-of-arrays fields read clearer than zipped iterators.
#![allow(clippy::needless_range_loop)]

pub mod cases;
pub mod models;
pub mod reference;
pub mod scene;
pub mod studies;
pub mod visual;

/// The largest acoustic CFL number accepted (the stability limit of RK4 on the imaginary axis
/// is 2.83 in units of the signal time; SPH-ALE's spectrum leaves a margin below that).
pub const MAX_CFL: f64 = 2.0;

/// The exit code of a run stopped by a signal after writing its checkpoint and its outputs so
/// far: `EX_TEMPFAIL` of the BSD `sysexits.h` ("try again later"), which a job script can test
/// to resubmit the run with `--resume`. The others: 0 done, 1 unstable, 2 bad input, 130 a
/// second signal (stopped at once).
pub const EXIT_INTERRUPTED: u8 = 75;

pub use sph_io::run::{positive, range, RunError as CaseError};

/// The defaults of a parameter struct as its command-line flags give them (`clap::Args` with
/// no flags on the command line): the one place a case's defaults are written.
pub fn defaults<A: clap::Args + clap::FromArgMatches>() -> A {
    let cmd = A::augment_args(clap::Command::new("defaults").no_binary_name(true));
    let matches = cmd.get_matches_from(std::iter::empty::<&str>());
    A::from_arg_matches(&matches).expect("every flag has a default")
}

/// The largest particle count a case accepts (about 10 GB of state and pair geometry).
pub const MAX_PARTICLES: f64 = 2.0e7;

/// Checks that an estimated particle count fits in [`MAX_PARTICLES`].
pub fn particle_budget(name: &'static str, particles: f64) -> Result<(), CaseError> {
    if particles > MAX_PARTICLES {
        return Err(CaseError::input(
            name,
            format!("the run would need about {particles:.2e} particles, above the limit of {MAX_PARTICLES:.0e}"),
        ));
    }
    Ok(())
}

/// Progress on stderr over simulated time: a bar when stderr is a terminal, otherwise (a log
/// file, a pipe) a plain line at most every 30 s of wall time.
pub struct Progress {
    bar: Option<indicatif::ProgressBar>,
    log: Option<std::cell::RefCell<LogLine>>,
    t_end: f64,
}

struct LogLine {
    label: String,
    last: std::time::Instant,
    start: std::time::Instant,
    msg: String,
}

impl Progress {
    /// Progress from 0 to `t_end`; nothing when `show` is false.
    pub fn new(show: bool, t_end: f64, label: &str) -> Self {
        use std::io::IsTerminal;
        let tty = std::io::stderr().is_terminal();
        let bar = (show && tty).then(|| {
            let b = indicatif::ProgressBar::new(1000);
            b.set_style(
                indicatif::ProgressStyle::with_template(
                    "{prefix} [{elapsed_precise}] {wide_bar} {percent}% eta {eta} {msg}",
                )
                .expect("valid progress template"),
            );
            b.set_prefix(label.to_string());
            b
        });
        let now = std::time::Instant::now();
        let log = (show && !tty).then(|| {
            std::cell::RefCell::new(LogLine {
                label: label.to_string(),
                last: now,
                start: now,
                msg: String::new(),
            })
        });
        Progress { bar, log, t_end }
    }
    /// Moves the bar to simulated time `t`.
    pub fn set(&self, t: f64) {
        if let Some(b) = &self.bar {
            b.set_position((1000.0 * t / self.t_end).clamp(0.0, 1000.0) as u64);
        }
        if let Some(l) = &self.log {
            let mut l = l.borrow_mut();
            if l.last.elapsed().as_secs_f64() >= 30.0 {
                l.last = std::time::Instant::now();
                eprintln!(
                    "{}: t = {:.3} of {:.3} ({:.1} %), {:.0} s elapsed {}",
                    l.label,
                    t,
                    self.t_end,
                    100.0 * t / self.t_end,
                    l.start.elapsed().as_secs_f64(),
                    l.msg
                );
            }
        }
    }
    /// Sets the message shown after the bar.
    pub fn message(&self, msg: String) {
        if let Some(b) = &self.bar {
            b.set_message(msg);
        } else if let Some(l) = &self.log {
            l.borrow_mut().msg = msg;
        }
    }
    /// Removes the bar.
    pub fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}

/// Wall time of one stage of the operator's right-hand side over a whole run, as the reports
/// carry it (from [`sph_solvers::StageTimes`]).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct StageTime {
    /// Stage name ([`sph_kernel::Stage::name`]).
    pub stage: &'static str,
    /// Total wall time (s).
    pub seconds: f64,
    /// How many times it ran.
    pub calls: u64,
}

/// The stages of a run, in evaluation order (empty when none were timed).
pub fn stage_times(times: Option<&sph_solvers::StageTimes>) -> Vec<StageTime> {
    times
        .map(|t| {
            t.rows()
                .map(|(stage, d, calls)| StageTime {
                    stage: stage.name(),
                    seconds: d.as_secs_f64(),
                    calls,
                })
                .collect()
        })
        .unwrap_or_default()
}

/// One line for the text reports: each stage's share of the timed right-hand sides, largest
/// first, e.g. `pair_fluxes 61.2 %, gradients 27.9 %, ...`.
pub fn stage_line(stages: &[StageTime]) -> String {
    let sum: f64 = stages.iter().map(|s| s.seconds).sum();
    if sum <= 0.0 {
        return String::from("not timed");
    }
    let mut sorted: Vec<&StageTime> = stages.iter().filter(|s| s.calls > 0).collect();
    sorted.sort_by(|a, b| b.seconds.total_cmp(&a.seconds));
    let parts: Vec<String> = sorted
        .iter()
        .map(|s| format!("{} {:.1} %", s.stage, 100.0 * s.seconds / sum))
        .collect();
    format!("{} (of {:.1} s)", parts.join(", "), sum)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stage_line_orders_by_share_and_skips_stages_that_never_ran() {
        let st = |stage, seconds, calls| StageTime { stage, seconds, calls };
        let stages = [st("build", 0.0, 0), st("gradients", 1.0, 3), st("pair_fluxes", 3.0, 3)];
        assert_eq!(stage_line(&stages), "pair_fluxes 75.0 %, gradients 25.0 % (of 4.0 s)");
        assert_eq!(stage_line(&[]), "not timed");
        assert!(stage_times(None).is_empty());
    }
}
