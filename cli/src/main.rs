//! `sph`: run the paper's cases and the validation cases from the command line.

use clap::{Parser, Subcommand};
use cli::cases::beltrami::{self, Beltrami};
use cli::cases::cavity::{self, Cavity};
use cli::cases::cylinder::{self, Cylinder};
use cli::cases::pipe::{self, Pipe};
use cli::cases::poiseuille::{self, Poiseuille};
use cli::cases::sphere::{self, Sphere};
use cli::cases::taylor_green::{self, TaylorGreen};
use cli::cases::RunOptions;
use cli::models::ModelChoice;
use cli::studies::{bench, stability, stress};
use std::process::ExitCode;

/// `print!` that treats a closed stdout (`sph ... | head`) as the end of the output, not a
/// panic.
macro_rules! say {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = write!(std::io::stdout(), $($t)*);
    }};
}

/// `println!` that treats a closed stdout as the end of the output, not a panic.
macro_rules! sayln {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout(), $($t)*);
    }};
}

#[derive(Parser)]
#[command(
    name = "sph",
    version,
    about = "SPH-ALE solver: the cases of Sjah & Vincens (2017) and validation runs"
)]
struct Cli {
    /// Worker threads for the pair loops (0: one per core). Results do not depend on it.
    #[arg(long, global = true, default_value_t = 0)]
    threads: usize,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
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
struct Files {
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
    fn out_or(&self, default: impl FnOnce() -> std::path::PathBuf) -> std::path::PathBuf {
        self.out.clone().or_else(|| self.resume.clone()).unwrap_or_else(default)
    }

    /// The run options of these files in the results directory `out`.
    fn options(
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

/// Options given on the command line that the run will not use, as warnings.
fn unused_options(matches: &clap::ArgMatches, command: &Command) -> Vec<String> {
    let (name, unused) = match command {
        Command::Cylinder { params, .. } => ("cylinder", params.unused()),
        Command::TaylorGreen { params, .. } => ("taylor-green", params.unused()),
        Command::Beltrami { params, .. } => ("beltrami", params.unused()),
        _ => return Vec::new(),
    };
    let Some(sub) = matches.subcommand_matches(name) else {
        return Vec::new();
    };
    unused
        .into_iter()
        .filter(|(flag, _)| sub.value_source(&flag.replace('-', "_")) == Some(clap::parser::ValueSource::CommandLine))
        .map(|(flag, why)| format!("--{flag} is not used here: {why}"))
        .collect()
}

fn main() -> ExitCode {
    use clap::{CommandFactory, FromArgMatches};
    let parsed = Cli::command()
        .try_get_matches()
        .and_then(|m| Cli::from_arg_matches(&m).map(|c| (m, c)));
    let (matches, cli) = match parsed {
        Ok(p) => p,
        Err(e) => {
            let _ = e.print();
            return ExitCode::from(if e.use_stderr() { 2 } else { 0 });
        }
    };
    for w in unused_options(&matches, &cli.command) {
        eprintln!("warning: {w}");
    }
    #[cfg(feature = "rayon")]
    if cli.threads > 0 {
        if let Err(e) = rayon::ThreadPoolBuilder::new().num_threads(cli.threads).build_global() {
            eprintln!("error: cannot start {} threads: {e}", cli.threads);
            return ExitCode::from(2);
        }
    }
    // The cases stop cleanly on a signal; the studies (bench, stability, stress), whose
    // partial results would mean nothing, keep the default: the signal ends them.
    if matches!(
        cli.command,
        Command::Poiseuille { .. }
            | Command::Cylinder { .. }
            | Command::Cavity { .. }
            | Command::TaylorGreen { .. }
            | Command::Beltrami { .. }
            | Command::Pipe { .. }
            | Command::Sphere { .. }
            | Command::Run { .. }
    ) {
        install_signal_handler();
    }
    let exec = if cli.threads == 1 {
        sph_solvers::Parallelism::Serial
    } else {
        sph_solvers::Parallelism::best()
    };
    let result = match cli.command {
        Command::TaylorGreen {
            params,
            files,
            models,
            visual,
            json,
        } => case_command(
            (files, visual, json, exec),
            || format!("out/taylor-green-n{}", params.resolution).into(),
            |o| taylor_green::run_with(&params, &models, o),
            (taylor_green::write_outputs, taylor_green::table, |r| r.regime),
        ),
        Command::Beltrami {
            params,
            files,
            models,
            visual,
            json,
        } => case_command(
            (files, visual, json, exec),
            || format!("out/beltrami-n{}", params.resolution).into(),
            |o| beltrami::run_with(&params, &models, o),
            (beltrami::write_outputs, beltrami::table, |r| r.regime),
        ),
        Command::Cylinder {
            params,
            files,
            models,
            visual,
            json,
        } => case_command(
            (files, visual, json, exec),
            || format!("out/cylinder-{}-re{}", params.shape.name(), params.re).into(),
            |o| cylinder::run_with(&params, &models, o),
            (cylinder::write_outputs, cylinder::table, |r| r.regime),
        ),
        Command::Poiseuille {
            params,
            files,
            models,
            visual,
            json,
        } => case_command(
            (files, visual, json, exec),
            || "out/poiseuille".into(),
            |o| poiseuille::run_with(&params, &models, o),
            (poiseuille::write_outputs, poiseuille::table, |r| r.regime),
        ),
        Command::Pipe {
            params,
            files,
            models,
            visual,
            json,
        } => case_command(
            (files, visual, json, exec),
            || format!("out/pipe-re{}-n{}", params.re, params.resolution).into(),
            |o| pipe::run_with(&params, &models, o),
            (pipe::write_outputs, pipe::table, |r| r.regime),
        ),
        Command::Sphere {
            params,
            files,
            models,
            visual,
            json,
        } => case_command(
            (files, visual, json, exec),
            || format!("out/sphere-re{}-n{}", params.re, params.resolution).into(),
            |o| sphere::run_with(&params, &models, o),
            (sphere::write_outputs, sphere::table, |r| r.regime),
        ),
        Command::Cavity {
            params,
            files,
            models,
            visual,
            json,
        } => case_command(
            (files, visual, json, exec),
            || format!("out/cavity-re{}-n{}", params.re, params.resolution).into(),
            |o| cavity::run_with(&params, &models, o),
            (cavity::write_outputs, cavity::table, |r| r.regime),
        ),
        Command::Stability {
            resolution,
            re,
            c0_over_u,
            h_over_dx,
            riemann,
            reconstruction,
            viscosity,
            steps,
            tolerance,
            out,
            json,
        } => {
            let case = stability::Stability {
                lattice: stability::Lattice {
                    resolution,
                    re,
                    c0_over_u,
                    h_over_dx,
                    ..stability::Lattice::default()
                },
                riemann,
                reconstruction,
                viscosity,
                steps,
                tolerance,
            };
            stability::run(&case).map(|r| {
                if let Err(e) = stability::write_stability_outputs(&r, &out) {
                    eprintln!("warning: could not write results to {}: {e}", out.display());
                }
                if json {
                    sayln!("{}", sph_io::to_json(&r));
                } else {
                    say!("{}", stability::stability_table(&r));
                }
                Finished::Done
            })
        }
        Command::Bench {
            case,
            quick,
            ladder,
            out,
            json,
        } => {
            let threads = if cli.threads == 1 { 1 } else { worker_threads() };
            bench::run(case, quick, &ladder, exec, threads, &mut |r| {
                if !json {
                    eprintln!(
                        "{} {} res {}: {:.2} s, error {:.3} %",
                        r.case,
                        r.curve(),
                        r.resolution,
                        r.wall_time_s,
                        100.0 * r.error
                    );
                }
            })
            .map(|rows| {
                if let Err(e) = bench::write_outputs(&rows, &out) {
                    eprintln!("warning: could not write results to {}: {e}", out.display());
                }
                if json {
                    sayln!("{}", sph_io::to_json(&rows));
                } else {
                    say!("{}", bench::table(&rows));
                    sayln!(
                        "written: {} and {}",
                        out.join("bench.csv").display(),
                        out.join("stages.csv").display()
                    );
                }
                Finished::Done
            })
        }
        Command::Run {
            scene,
            resume,
            mut set,
            out,
            json,
            visual,
        } => {
            if let Some(out) = &out {
                set.push(format!(
                    "output.dir={}",
                    sph_io::input::toml_string(&out.display().to_string())
                ));
            }
            let loaded = cli::scene::Spec::load_with(&scene, &set).and_then(|mut s| {
                if resume {
                    s.resume()?;
                }
                Ok(s)
            });
            let visual = match visual.spec() {
                Ok(v) => v,
                Err(e) => {
                    eprintln!("error: {e}");
                    return ExitCode::from(2);
                }
            };
            let spec = match loaded {
                Ok(mut s) => {
                    s.options.visual = visual;
                    s
                }
                Err(e) => {
                    eprintln!("error: {e}");
                    return ExitCode::from(e.exit_code() as u8);
                }
            };
            for w in &spec.warnings {
                eprintln!("warning: {w}");
            }
            match spec.run(exec, true) {
                Err(e) => {
                    eprintln!("error: {e}");
                    return ExitCode::from(e.exit_code() as u8);
                }
                Ok(report) => {
                    let out = spec.out.clone().unwrap_or_default();
                    use cli::scene::SceneReport as S;
                    let (text, stopped) = match report {
                        S::Poiseuille(r) => {
                            scene_output(&*r, r.regime, &out, json, poiseuille::write_outputs, poiseuille::table)
                        }
                        S::Cylinder(r) => {
                            scene_output(&*r, r.regime, &out, json, cylinder::write_outputs, cylinder::table)
                        }
                        S::Cavity(r) => scene_output(&*r, r.regime, &out, json, cavity::write_outputs, cavity::table),
                        S::Pipe(r) => scene_output(&*r, r.regime, &out, json, pipe::write_outputs, pipe::table),
                        S::Sphere(r) => scene_output(&*r, r.regime, &out, json, sphere::write_outputs, sphere::table),
                        S::TaylorGreen(r) | S::Beltrami(r) => scene_output(
                            &*r,
                            r.regime,
                            &out,
                            json,
                            taylor_green::write_outputs,
                            taylor_green::table,
                        ),
                    };
                    if json {
                        sayln!("{text}");
                    } else {
                        say!("{text}");
                    }
                    Ok(interrupted(stopped, &out, Resume::Scene(&scene)))
                }
            }
        }
        Command::Stress {
            only,
            provoke,
            long_steps,
            resolution,
            poiseuille_resolution,
            precision_steps,
            out,
            json,
        } => match provoke {
            Some(kind) => stress::provoke(kind, &out).map(|()| Finished::Done),
            None => {
                let case = stress::Stress {
                    sections: if only.is_empty() {
                        stress::Section::ALL.to_vec()
                    } else {
                        only
                    },
                    long_steps,
                    resolution,
                    poiseuille_resolution,
                    precision_steps,
                    progress: true,
                    ..stress::Stress::default()
                };
                stress::stress(&case).and_then(|r| {
                    let written = std::fs::create_dir_all(&out)
                        .and_then(|()| sph_io::write_atomic(&out.join("summary.json"), sph_io::to_json(&r).as_bytes()));
                    if let Err(e) = written {
                        eprintln!("warning: could not write results to {}: {e}", out.display());
                    }
                    if json {
                        sayln!("{}", sph_io::to_json(&r));
                    } else {
                        say!("{}", stress::stress_tables(&r));
                    }
                    match stress::first_failure(&r) {
                        Some(b) => Err(cli::CaseError::Unstable(b)),
                        None => Ok(Finished::Done),
                    }
                })
            }
        },
    };
    match result {
        Ok(Finished::Done) => ExitCode::SUCCESS,
        Ok(Finished::Interrupted) => ExitCode::from(cli::EXIT_INTERRUPTED),
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code() as u8)
        }
    }
}

/// A case's report functions: its outputs, its table and how its run ended.
type CaseFns<R> = (
    fn(&R, &std::path::Path) -> std::io::Result<()>,
    fn(&R) -> String,
    fn(&R) -> &'static str,
);

/// Runs a case's subcommand: the results directory (`--out`, `--resume`'s or `default_out`),
/// the run options, the run, its outputs, and the table or the JSON report.
fn case_command<R: serde::Serialize>(
    (files, visual, json, exec): (Files, cli::visual::VisualArgs, bool, sph_solvers::Parallelism),
    default_out: impl FnOnce() -> std::path::PathBuf,
    run: impl FnOnce(&RunOptions) -> Result<R, cli::CaseError>,
    fns: CaseFns<R>,
) -> Result<Finished, cli::CaseError> {
    let (write, table, regime) = fns;
    let visual = visual.spec()?;
    let out = files.out_or(default_out);
    let options = files.options(&out, exec, visual);
    run(&options).map(|r| {
        if let Err(e) = write(&r, &out) {
            eprintln!("warning: could not write results to {}: {e}", out.display());
        }
        if json {
            sayln!("{}", sph_io::to_json(&r));
        } else {
            say!("{}", table(&r));
        }
        interrupted(regime(&r) == "interrupted", &out, Resume::Flag)
    })
}

/// A scene run's outputs: writes its files into `out` and returns the JSON report or the
/// table, and whether a signal stopped it (`regime` is `"interrupted"`).
fn scene_output<R: serde::Serialize>(
    r: &R,
    regime: &str,
    out: &std::path::Path,
    json: bool,
    write: fn(&R, &std::path::Path) -> std::io::Result<()>,
    table: fn(&R) -> String,
) -> (String, bool) {
    if let Err(e) = write(r, out) {
        eprintln!("warning: could not write results to {}: {e}", out.display());
    }
    let text = if json { sph_io::to_json(r) } else { table(r) };
    (text, regime == "interrupted")
}

/// How a command that produced results ended.
enum Finished {
    /// It ran to its end.
    Done,
    /// A signal stopped it; its checkpoint and outputs so far are written.
    Interrupted,
}

/// [`Finished::Interrupted`] (saying where the outputs are) when `stopped`, else done.
fn interrupted(stopped: bool, out: &std::path::Path, how: Resume) -> Finished {
    if stopped {
        let again = match how {
            Resume::Flag => format!("the same command and options with --resume {}", out.display()),
            Resume::Scene(scene) => format!("sph run {} --resume", scene.display()),
        };
        eprintln!("outputs so far written to {}; go on with {again}", out.display());
        Finished::Interrupted
    } else {
        Finished::Done
    }
}

/// How an interrupted run goes on: `--resume DIR` on a case's command, or `sph run SCENE
/// --resume`.
enum Resume<'a> {
    Flag,
    Scene(&'a std::path::Path),
}

/// Stops the runs cleanly on the first SIGINT, SIGTERM or SIGHUP (the current step finishes,
/// a checkpoint and the outputs so far are written, exit code [`cli::EXIT_INTERRUPTED`]), and
/// at once on a second one (exit code 130).
fn install_signal_handler() {
    let result = ctrlc::set_handler(|| {
        if sph_solvers::interrupt::requested() {
            eprintln!("\nsecond signal: stopping now, without a checkpoint");
            std::process::exit(130);
        }
        eprintln!(
            "\nsignal received: finishing the current step and writing a checkpoint (send it again to stop at once)"
        );
        sph_solvers::interrupt::request();
    });
    if let Err(e) = result {
        eprintln!("warning: no clean stop on signals: {e}");
    }
}

/// Threads the pair loops use when not forced to one.
fn worker_threads() -> usize {
    #[cfg(feature = "rayon")]
    {
        rayon::current_num_threads()
    }
    #[cfg(not(feature = "rayon"))]
    {
        1
    }
}

#[cfg(test)]
mod tests {
    use super::Cli;
    use clap::CommandFactory;

    /// clap checks a command's definition (unique argument and group ids, valid defaults) only
    /// in debug builds and only when it parses; this checks it once for every subcommand in
    /// any profile, so a release-only test run cannot hide a definition a debug build refuses.
    #[test]
    fn command_line_definition_is_valid() {
        Cli::command().debug_assert();
    }
}
