//! The command line of `sph`: the subcommands, their flags and the result files they share.

use clap::{Parser, Subcommand};
use cli::cases::beltrami::Beltrami;
use cli::cases::cavity::Cavity;
use cli::cases::cylinder::Cylinder;
use cli::cases::erosion::{HoleErosion, SlotErosion};
use cli::cases::oscillating::Oscillating;
use cli::cases::pipe::Pipe;
use cli::cases::poiseuille::Poiseuille;
use cli::cases::settling::Settling;
use cli::cases::sphere::Sphere;
use cli::cases::taylor_green::TaylorGreen;
use cli::cases::towed::Towed;
use cli::cases::RunOptions;
use cli::models::ModelChoice;
use cli::studies::{bench, stability, stress};

#[derive(Parser)]
#[command(
    name = "sph",
    version,
    about = "SPH-ALE solver: the cases of Sjah & Vincens (2017) and validation runs"
)]
pub(crate) struct Cli {
    /// Worker threads for the pair loops (0: one per core). Results do not depend on it.
    #[arg(long, global = true, default_value_t = 0)]
    pub(crate) threads: usize,
    #[command(subcommand)]
    pub(crate) command: Command,
}

#[derive(Subcommand)]
pub(crate) enum Command {
    /// 2D Taylor-Green vortex (periodic, Re = 100): decay rate against the analytic one.
    TaylorGreen {
        #[command(flatten)]
        params: TaylorGreen,
        #[command(flatten)]
        files: Files,
        #[command(flatten)]
        models: ModelChoice,
        #[command(flatten)]
        visual: cli::visual::VisualArgs,
        /// Print one JSON object on stdout instead of the table (progress stays on stderr).
        #[arg(long)]
        json: bool,
    },
    /// 3D Arnold-Beltrami-Childress flow (periodic cube, Re = 100): decay rate against the
    /// analytic one.
    Beltrami {
        #[command(flatten)]
        params: Beltrami,
        #[command(flatten)]
        files: Files,
        #[command(flatten)]
        models: ModelChoice,
        #[command(flatten)]
        visual: cli::visual::VisualArgs,
        /// Print one JSON object on stdout instead of the table (progress stays on stderr).
        #[arg(long)]
        json: bool,
    },
    /// Flow past a fixed circular or square cylinder (the paper's Tables 1 and 2): periodic
    /// sides 16D apart, non-reflecting inlet and outlet, refinement near the body.
    Cylinder {
        #[command(flatten)]
        params: Cylinder,
        #[command(flatten)]
        files: Files,
        #[command(flatten)]
        models: ModelChoice,
        #[command(flatten)]
        visual: cli::visual::VisualArgs,
        /// Print one JSON object on stdout instead of the table (progress stays on stderr).
        #[arg(long)]
        json: bool,
    },
    /// The cylinder towed at U along -x through fluid at rest, in the carried frame (the
    /// particles, inlet, outlet and walls travel with the body): `sph cylinder`'s flags and
    /// outputs, a Galilean check of the moving-frame terms against the fixed cylinder.
    Towed {
        #[command(flatten)]
        params: Towed,
        #[command(flatten)]
        files: Files,
        #[command(flatten)]
        models: ModelChoice,
        #[command(flatten)]
        visual: cli::visual::VisualArgs,
        /// Print one JSON object on stdout instead of the table (progress stays on stderr).
        #[arg(long)]
        json: bool,
    },
    /// Plane Poiseuille flow at Re = 100 (the paper's Table 3): inlet/outlet channel, L = 10H.
    Poiseuille {
        #[command(flatten)]
        params: Poiseuille,
        #[command(flatten)]
        files: Files,
        #[command(flatten)]
        models: ModelChoice,
        #[command(flatten)]
        visual: cli::visual::VisualArgs,
        /// Print one JSON object on stdout instead of the table (progress stays on stderr).
        #[arg(long)]
        json: bool,
    },
    /// Hagen-Poiseuille flow in a circular pipe (3D, Re = 100): inlet/outlet pipe, L = 10D;
    /// f_D against 64/Re, the parabolic profile and the development length.
    Pipe {
        #[command(flatten)]
        params: Pipe,
        #[command(flatten)]
        files: Files,
        #[command(flatten)]
        models: ModelChoice,
        #[command(flatten)]
        visual: cli::visual::VisualArgs,
        /// Print one JSON object on stdout instead of the table (progress stays on stderr).
        #[arg(long)]
        json: bool,
    },
    /// Steady flow past a sphere (3D, Re = 100): drag against the standard drag curve, the
    /// separation angle and the recirculation length at steady state.
    Sphere {
        #[command(flatten)]
        params: Sphere,
        #[command(flatten)]
        files: Files,
        #[command(flatten)]
        models: ModelChoice,
        #[command(flatten)]
        visual: cli::visual::VisualArgs,
        /// Print one JSON object on stdout instead of the table (progress stays on stderr).
        #[arg(long)]
        json: bool,
    },
    /// Lid-driven square cavity (Ghia, Ghia & Shin 1982): centreline profiles and the primary
    /// vortex at steady state.
    Cavity {
        #[command(flatten)]
        params: Cavity,
        #[command(flatten)]
        files: Files,
        #[command(flatten)]
        models: ModelChoice,
        #[command(flatten)]
        visual: cli::visual::VisualArgs,
        /// Print one JSON object on stdout instead of the table (progress stays on stderr).
        #[arg(long)]
        json: bool,
    },
    /// A cylinder oscillating in line through fluid at rest (Dütsch et al. 1998: Re = 100, KC
    /// = 5), in a doubly periodic box carried with it: the in-line force, its drag and
    /// added-mass coefficients against Stokes's solution and Dütsch et al.'s Morison fit.
    Oscillating {
        #[command(flatten)]
        params: Oscillating,
        #[command(flatten)]
        files: Files,
        #[command(flatten)]
        models: ModelChoice,
        #[command(flatten)]
        visual: cli::visual::VisualArgs,
        /// Print one JSON object on stdout instead of the table (progress stays on stderr).
        #[arg(long)]
        json: bool,
    },
    /// A disc settling in a closed channel (a free body in the ALE frame): terminal velocity
    /// against Faxén's drag between two walls in Stokes flow.
    Settling {
        #[command(flatten)]
        params: Settling,
        #[command(flatten)]
        files: Files,
        #[command(flatten)]
        models: ModelChoice,
        #[command(flatten)]
        visual: cli::visual::VisualArgs,
        /// Print one JSON object on stdout instead of the table (progress stays on stderr).
        #[arg(long)]
        json: bool,
    },
    /// The slot erosion test in a periodic slot: two erodible walls recede under the shear of a
    /// body-forced flow, against the exponential opening of the excess-shear law.
    SlotErosion {
        #[command(flatten)]
        params: SlotErosion,
        #[command(flatten)]
        files: Files,
        #[command(flatten)]
        models: ModelChoice,
        #[command(flatten)]
        visual: cli::visual::VisualArgs,
        /// Print one JSON object on stdout instead of the table (progress stays on stderr).
        #[arg(long)]
        json: bool,
    },
    /// The hole erosion test in a periodic pipe (3D): the wall recedes under the shear of a
    /// body-forced flow, against the exponential growth of the radius.
    HoleErosion {
        #[command(flatten)]
        params: HoleErosion,
        #[command(flatten)]
        files: Files,
        #[command(flatten)]
        models: ModelChoice,
        #[command(flatten)]
        visual: cli::visual::VisualArgs,
        /// Print one JSON object on stdout instead of the table (progress stays on stderr).
        #[arg(long)]
        json: bool,
    },
    /// Run a scene file (TOML): a case with its parameters, models and outputs, e.g.
    /// `sph run cases/poiseuille.toml`.
    Run {
        /// The scene file.
        scene: std::path::PathBuf,
        /// Go on with the interrupted run of this scene from the last complete checkpoint in
        /// its results directory.
        #[arg(long)]
        resume: bool,
        /// Set a key of the scene for this run, without editing the file: a dotted key and a
        /// TOML value (a bare word is taken as a string), e.g. `--set parameters.resolution=10`
        /// or `--set models.integrator=heun`. Repeatable; a later one wins.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// Results directory, in place of the scene's `output.dir` (`--set output.dir=DIR`).
        #[arg(long)]
        out: Option<std::path::PathBuf>,
        /// Print one JSON object on stdout instead of the table (progress stays on stderr).
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        visual: cli::visual::VisualArgs,
    },
    /// Linear stability: the spectrum of the linearised operator on a small periodic lattice,
    /// the largest stable CFL of each integrator predicted from it and found by actual runs
    /// (needs the `stability` feature: cargo run --release -p cli --features stability).
    Stability {
        /// Particles per side (8 to 32).
        #[arg(long, default_value_t = 12)]
        resolution: usize,
        /// Reynolds number on the box side.
        #[arg(long, default_value_t = 100.0, allow_negative_numbers = true)]
        re: f64,
        /// Sound speed over the flow speed.
        #[arg(long, default_value_t = 10.0, allow_negative_numbers = true)]
        c0_over_u: f64,
        /// Smoothing length over particle spacing.
        #[arg(long, default_value_t = 1.5, allow_negative_numbers = true)]
        h_over_dx: f64,
        /// Riemann solver.
        #[arg(long, value_enum, default_value_t = cli::models::RiemannChoice::Acoustic)]
        riemann: cli::models::RiemannChoice,
        /// Reconstruction (first-order and unlimited are linear, so the analysis is exact).
        #[arg(long, value_enum, default_value_t = stability::Reconstruction::FirstOrder)]
        reconstruction: stability::Reconstruction,
        /// Viscous model.
        #[arg(long, value_enum, default_value_t = cli::models::ViscosityChoice::Morris)]
        viscosity: cli::models::ViscosityChoice,
        /// Steps of each empirical run.
        #[arg(long, default_value_t = 2000)]
        steps: u64,
        /// Relative width at which the CFL bisection stops.
        #[arg(long, default_value_t = 0.005, allow_negative_numbers = true)]
        tolerance: f64,
        /// Directory for spectrum.csv, summary.json and stability-spectrum.svg.
        #[arg(long, default_value = "out/stability")]
        out: std::path::PathBuf,
        /// Print one JSON object on stdout instead of the table.
        #[arg(long)]
        json: bool,
    },
    /// Run time against error: a case over a ladder of resolutions and models, written to
    /// bench.csv with a log-log plot (bench.svg), and each run's time per right-hand-side
    /// stage to stages.csv.
    Bench {
        /// The case of the ladder.
        #[arg(long, value_enum, default_value_t = bench::BenchCase::Poiseuille)]
        case: bench::BenchCase,
        /// A ladder small enough for about a minute.
        #[arg(long)]
        quick: bool,
        /// Which rows: the reference alone, the model choices, the kernels (Wendland C2, cubic
        /// spline), f32; the reference row (defaults, Wendland C4, f64) is always run.
        /// Comma-separated.
        #[arg(long, value_enum, value_delimiter = ',', default_value = "models")]
        ladder: Vec<bench::Ladder>,
        /// Directory for bench.csv, bench.svg and stages.csv.
        #[arg(long, default_value = "bench-results")]
        out: std::path::PathBuf,
        /// Print the rows as JSON instead of the table.
        #[arg(long)]
        json: bool,
    },
    /// Stress tests: CFL sweeps, a long run, disordered particles, high Re and low Mach, f32
    /// against f64, a disturbed inflow; or provoke a failure and check that it stops the run.
    Stress {
        /// Sections to run (default: all).
        #[arg(long, value_enum, value_delimiter = ',')]
        only: Vec<stress::Section>,
        /// Provoke a failure instead (exit code 1, last good state in --out).
        #[arg(long, value_enum)]
        provoke: Option<stress::Provoke>,
        /// Steps of the long run.
        #[arg(long, default_value_t = 100_000)]
        long_steps: u64,
        /// Particles per side of the disorder, extremes and precision runs.
        #[arg(long, default_value_t = 16)]
        resolution: usize,
        /// Particles across the Poiseuille channel of the CFL sweep.
        #[arg(long, default_value_t = 8)]
        poiseuille_resolution: usize,
        /// Steps of the f32/f64 runs.
        #[arg(long, default_value_t = 20_000)]
        precision_steps: u64,
        /// Directory for summary.json (and last-good-state.csv with --provoke).
        #[arg(long, default_value = "out/stress")]
        out: std::path::PathBuf,
        /// Print one JSON object on stdout instead of the tables (progress stays on stderr).
        #[arg(long)]
        json: bool,
    },
}

/// The output files of a case that writes a results directory.
#[derive(clap::Args)]
pub(crate) struct Files {
    /// Directory for the results, the figures and summary.json (default: out/CASE...).
    #[arg(long)]
    out: Option<std::path::PathBuf>,
    /// Particle snapshots for ParaView every N steps and at the last step (OUT/snapshots/*.vtu,
    /// snapshots.pvd, the walls in walls.vtu).
    #[arg(long, value_name = "N")]
    snapshots: Option<u64>,
    /// Write the final state to FILE (default OUT/checkpoint.bin; bit-exact, for --restart).
    #[arg(long, value_name = "FILE", num_args = 0..=1)]
    checkpoint: Option<Option<std::path::PathBuf>>,
    /// Start a new run from a checkpoint written by a run with the same parameters.
    #[arg(long, value_name = "FILE")]
    restart: Option<std::path::PathBuf>,
    /// Write a checkpoint every T of simulated time (in the case's time unit) into
    /// OUT/checkpoints, keeping the last two (one is always written on SIGINT or SIGTERM).
    #[arg(long, value_name = "T", allow_negative_numbers = true)]
    checkpoint_every: Option<f64>,
    /// Write a checkpoint every S seconds of wall time into OUT/checkpoints.
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    checkpoint_wall: Option<f64>,
    /// Go on with the interrupted run in DIR (its results folder) from its last complete
    /// checkpoint, with the same options; the outputs go to DIR unless --out says otherwise.
    #[arg(long, value_name = "DIR")]
    resume: Option<std::path::PathBuf>,
}

impl Files {
    /// The results folder: `--out`, else the folder `--resume` names, else `default`.
    pub(crate) fn out_or(&self, default: impl FnOnce() -> std::path::PathBuf) -> std::path::PathBuf {
        self.out.clone().or_else(|| self.resume.clone()).unwrap_or_else(default)
    }

    /// The run options of these files in the results directory `out`.
    pub(crate) fn options(
        self,
        out: &std::path::Path,
        exec: sph_solvers::Parallelism,
        visual: Option<cli::visual::Visual>,
    ) -> RunOptions {
        RunOptions {
            exec,
            progress: true,
            snapshots: self.snapshots.map(|n| (n, out.join("snapshots"))),
            checkpoint: self.checkpoint.map(|f| f.unwrap_or_else(|| out.join("checkpoint.bin"))),
            restart: self.restart,
            last_good: Some(out.join("last-good.ckpt")),
            checkpoints: Some(cli::cases::resume::Checkpoints {
                dir: out.join("checkpoints"),
                every: self.checkpoint_every,
                wall: self.checkpoint_wall,
            }),
            resume: self.resume.map(|d| d.join("checkpoints")),
            visual,
        }
    }
}
