//! `sph`: run the paper's cases and the validation cases from the command line.

mod command;

use cli::cases::beltrami;
use cli::cases::cavity;
use cli::cases::cylinder;
use cli::cases::erosion;
use cli::cases::oscillating;
use cli::cases::pipe;
use cli::cases::poiseuille;
use cli::cases::settling;
use cli::cases::sphere;
use cli::cases::taylor_green;
use cli::cases::towed;
use cli::cases::RunOptions;
use cli::studies::{bench, stability, stress};
use command::{Cli, Command, Files};
use std::process::ExitCode;

/// `print!` that treats a closed stdout (`sph ... | head`) as the end of the output, not a
/// panic.
macro_rules! say {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        if cli::is_root() {
            let _ = write!(std::io::stdout(), $($t)*);
        }
    }};
}

/// `println!` that treats a closed stdout as the end of the output, not a panic.
macro_rules! sayln {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        if cli::is_root() {
            let _ = writeln!(std::io::stdout(), $($t)*);
        }
    }};
}

/// Options given on the command line that the run will not use, as warnings.
fn unused_options(matches: &clap::ArgMatches, command: &Command) -> Vec<String> {
    let (name, unused) = match command {
        Command::Cylinder { params, .. } => ("cylinder", params.unused()),
        Command::Towed { params, .. } => ("towed", params.cylinder.unused()),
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
    #[cfg(feature = "mpi")]
    let mpi = sph_solvers::distributed::Session::init();
    #[cfg(feature = "mpi")]
    if let Some(ranks) = mpi.as_ref().map(|m| m.ranks()) {
        cli::set_root(ranks.is_root());
        // A recording is made by one process: rank 0 alone would open the viewer, and a
        // failure to open it there would part the ranks.
        let recorded = matches.subcommand().is_some_and(|(_, m)| {
            m.try_get_one::<bool>("rerun").ok().flatten() == Some(&true)
                || m.try_get_one::<std::path::PathBuf>("rrd").ok().flatten().is_some()
        });
        let refusal = if ranks.size() < 2 {
            None
        } else if recorded {
            Some("--rerun and --rrd record a run of one process: start it without mpirun".to_string())
        } else if !is_case(&cli.command) {
            Some(format!(
                "`sph {}` runs in one process: start it without mpirun (the cases and `sph run` share their loops among MPI ranks)",
                matches.subcommand_name().unwrap_or_default()
            ))
        } else {
            None
        };
        if let Some(why) = refusal {
            if ranks.is_root() {
                eprintln!("error: {why}");
            }
            return ExitCode::from(2);
        }
    }
    if cli::is_root() {
        for w in unused_options(&matches, &cli.command) {
            eprintln!("warning: {w}");
        }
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
    if is_case(&cli.command) {
        install_signal_handler();
    }
    let exec = if cli.threads == 1 {
        sph_solvers::Parallelism::Serial
    } else {
        sph_solvers::Parallelism::best()
    };
    #[cfg(feature = "mpi")]
    let exec = mpi.as_ref().and_then(|m| m.parallelism()).unwrap_or(exec);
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
        Command::Towed {
            params,
            files,
            models,
            visual,
            json,
        } => case_command(
            (files, visual, json, exec),
            || format!("out/towed-{}-re{}", params.cylinder.shape.name(), params.cylinder.re).into(),
            |o| towed::run_with(&params, &models, o),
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
        Command::Oscillating {
            params,
            files,
            models,
            visual,
            json,
        } => case_command(
            (files, visual, json, exec),
            || format!("out/oscillating-re{}-kc{}", params.re, params.kc).into(),
            |o| oscillating::run_with(&params, &models, o),
            (oscillating::write_outputs, oscillating::table, |r| r.regime),
        ),
        Command::Settling {
            params,
            files,
            models,
            visual,
            json,
        } => case_command(
            (files, visual, json, exec),
            || format!("out/settling-re{}-n{}", params.re, params.resolution).into(),
            |o| settling::run_with(&params, &models, o),
            (settling::write_outputs, settling::table, |r| r.regime),
        ),
        Command::SlotErosion {
            params,
            files,
            models,
            visual,
            json,
        } => case_command(
            (files, visual, json, exec),
            || format!("out/slot-erosion-re{}-n{}", params.re, params.resolution).into(),
            |o| erosion::run_with(&params, &models, o),
            (erosion::write_outputs, erosion::table, |r| r.regime),
        ),
        Command::HoleErosion {
            params,
            files,
            models,
            visual,
            json,
        } => case_command(
            (files, visual, json, exec),
            || format!("out/hole-erosion-re{}-n{}", params.re, params.resolution).into(),
            |o| erosion::hole_entry::run_with(&params, &models, o),
            (erosion::write_outputs, erosion::table, |r| r.regime),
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
            for w in spec.warnings.iter().filter(|_| cli::is_root()) {
                eprintln!("warning: {w}");
            }
            match spec.run(exec, cli::is_root()) {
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
                        S::Oscillating(r) => scene_output(
                            &*r,
                            r.regime,
                            &out,
                            json,
                            oscillating::write_outputs,
                            oscillating::table,
                        ),
                        S::Settling(r) => {
                            scene_output(&*r, r.regime, &out, json, settling::write_outputs, settling::table)
                        }
                        S::SlotErosion(r) => {
                            scene_output(&*r, r.regime, &out, json, erosion::write_outputs, erosion::table)
                        }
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
    #[cfg(feature = "mpi")]
    if let Some(ranks) = mpi.as_ref().map(|m| m.ranks()).filter(|r| r.size() > 1) {
        let all = sph_solvers::distributed::gather();
        if ranks.is_root() && all.iter().any(|e| e.exchanges > 0) {
            eprintln!("{}", mpi_summary(&all));
        }
    }
    match result {
        Ok(Finished::Done) => ExitCode::SUCCESS,
        Ok(Finished::Interrupted) => ExitCode::from(cli::EXIT_INTERRUPTED),
        Err(e) => {
            if cli::is_root() {
                eprintln!("error: {e}");
            }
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
        write_results(write, &r, &out);
        if json {
            sayln!("{}", sph_io::to_json(&r));
        } else {
            say!("{}", table(&r));
        }
        interrupted(regime(&r) == "interrupted", &out, Resume::Flag)
    })
}

/// Writes a run's result files into `out` (on rank 0 only of an MPI run), warning when they
/// cannot be written: the results are still printed.
fn write_results<R>(write: fn(&R, &std::path::Path) -> std::io::Result<()>, r: &R, out: &std::path::Path) {
    if !cli::is_root() {
        return;
    }
    if let Err(e) = write(r, out) {
        eprintln!("warning: could not write results to {}: {e}", out.display());
    }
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
    write_results(write, r, out);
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
        if cli::is_root() {
            eprintln!("outputs so far written to {}; go on with {again}", out.display());
        }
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
        // Every rank of an MPI run receives the signal; rank 0 alone says so.
        if sph_solvers::interrupt::requested() {
            if cli::is_root() {
                eprintln!("\nsecond signal: stopping now, without a checkpoint");
            }
            std::process::exit(130);
        }
        if cli::is_root() {
            eprintln!(
                "\nsignal received: finishing the current step and writing a checkpoint (send it again to stop at once)"
            );
        }
        sph_solvers::interrupt::request();
    });
    if let Err(e) = result {
        eprintln!("warning: no clean stop on signals: {e}");
    }
}

/// Whether `command` is one of the cases (a case's subcommand or `sph run`): what stops
/// cleanly on a signal and what an MPI run may share among its ranks. The studies (bench,
/// stability, stress), whose partial results would mean nothing, are not.
fn is_case(command: &Command) -> bool {
    matches!(
        command,
        Command::Poiseuille { .. }
            | Command::Cylinder { .. }
            | Command::Towed { .. }
            | Command::Cavity { .. }
            | Command::Settling { .. }
            | Command::Oscillating { .. }
            | Command::SlotErosion { .. }
            | Command::HoleErosion { .. }
            | Command::TaylorGreen { .. }
            | Command::Beltrami { .. }
            | Command::Pipe { .. }
            | Command::Sphere { .. }
            | Command::Run { .. }
    )
}

/// Where the ranks' time in the shared loops went: one line per rank, and how far the slowest
/// rank's computing lies above the mean (the load imbalance).
#[cfg(feature = "mpi")]
fn mpi_summary(all: &[sph_solvers::distributed::Exchange]) -> String {
    let mut text = format!("mpi: {} ranks, loops shared over the ranks (seconds):", all.len());
    for (r, e) in all.iter().enumerate() {
        text.push_str(&format!(
            "\n  rank {r}: compute {:.3}, exchange {:.3} (waiting included); {} exchanges ({} of a halo), {:.1} MB received",
            e.compute.as_secs_f64(),
            e.exchange.as_secs_f64(),
            e.exchanges,
            e.halo_exchanges,
            e.bytes_received as f64 / 1e6
        ));
        if e.halo_exchanges > 0 {
            text.push_str(&format!(
                "; owns {} particles, reads {} of the others' ({:.1} %)",
                e.owned,
                e.halo,
                100.0 * e.halo as f64 / e.owned.max(1) as f64
            ));
        }
    }
    let compute: Vec<f64> = all.iter().map(|e| e.compute.as_secs_f64()).collect();
    let mean = compute.iter().sum::<f64>() / compute.len().max(1) as f64;
    let slowest = compute.iter().copied().fold(0.0, f64::max);
    if mean > 0.0 {
        text.push_str(&format!(
            "\n  the slowest rank computed {:.1} % longer than the mean",
            100.0 * (slowest / mean - 1.0)
        ));
    }
    text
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
