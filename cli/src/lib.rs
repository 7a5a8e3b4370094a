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
//! - `mpi` (off): under `mpirun -n N`, the cases share their pair and particle loops among the
//!   N ranks (`sph_solvers::distributed`), bit-identical to one process; rank 0 writes.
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

/// Whether this process prints and writes the results: always, but on the ranks other than 0
/// of an MPI run (feature `mpi`), which compute the same run with the same options and stay
/// silent ([`sph_io::run::writes`]).
pub fn is_root() -> bool {
    sph_io::run::writes()
}

/// Sets [`is_root`] (the `sph` binary does, from its MPI rank).
pub fn set_root(root: bool) {
    sph_io::run::set_writes(root);
}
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

pub use sph_io::run::{particle_budget, positive, range, Progress, RunError as CaseError, MAX_PARTICLES};
pub use sph_solvers::timing::{stage_line, stage_times, StageTime};

/// The defaults of a parameter struct as its command-line flags give them (`clap::Args` with
/// no flags on the command line): the one place a case's defaults are written.
pub fn defaults<A: clap::Args + clap::FromArgMatches>() -> A {
    let cmd = A::augment_args(clap::Command::new("defaults").no_binary_name(true));
    let matches = cmd.get_matches_from(std::iter::empty::<&str>());
    A::from_arg_matches(&matches).expect("every flag has a default")
}
