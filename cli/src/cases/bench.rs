//! Run time against error: a case over a ladder of resolutions and model choices, written as
//! `bench.csv` and drawn as a log-log plot of error against wall time, one curve per model.
//!
//! The Poiseuille error is that of `f_D` against `24/Re`; the cylinder's (Re = 40, steady) is
//! that of `C_Dp` against 1.00, the mean of Dröge (2007, 1.02) and Posdziech & Grundmann
//! (2007, 0.98), the paper's Table 1.

use crate::cases::{cylinder, poiseuille};
use crate::models::{LimiterChoice, Models, RiemannChoice};
use crate::CaseError;
use serde::Serialize;
use sph_solvers::Parallelism;

/// Which case the ladder runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum BenchCase {
    /// Poiseuille flow at Re = 100 (error of f_D).
    Poiseuille,
    /// Circular cylinder at Re = 40 (error of C_Dp against 1.00).
    Cylinder,
}

/// One rung of the ladder.
#[derive(Clone, Debug, Serialize)]
pub struct BenchRow {
    /// `"poiseuille"` or `"cylinder"`.
    pub case: &'static str,
    /// Model label (Riemann solver / limiter).
    pub model: String,
    /// Particles per H (Poiseuille) or per D (cylinder).
    pub resolution: usize,
    /// Fluid particles.
    pub particles: usize,
    /// Time steps.
    pub steps: u64,
    /// Wall time of the time loop (s).
    pub wall_time_s: f64,
    /// Particle-steps per second.
    pub particle_steps_per_s: f64,
    /// Pair-flux evaluations per second (pairs times right-hand-side evaluations).
    pub pair_interactions_per_s: f64,
    /// Worker threads.
    pub threads: usize,
    /// Relative error of the case's quantity.
    pub error: f64,
}

/// The model choices of the ladder: the defaults, the paper's acoustic solver, and the two
/// cheaper reconstructions.
pub fn model_ladder() -> Vec<(String, Models)> {
    let d = Models::default();
    vec![
        ("low-dissipation/van-leer".into(), d),
        (
            "acoustic/van-leer".into(),
            Models {
                riemann: RiemannChoice::Acoustic,
                ..d
            },
        ),
        (
            "low-dissipation/minmod".into(),
            Models {
                limiter: LimiterChoice::Minmod,
                ..d
            },
        ),
        (
            "low-dissipation/first-order".into(),
            Models {
                limiter: LimiterChoice::FirstOrder,
                ..d
            },
        ),
    ]
}

/// Resolutions of the ladder.
pub fn resolutions(case: BenchCase, quick: bool) -> Vec<usize> {
    match (case, quick) {
        (BenchCase::Poiseuille, true) => vec![8, 12, 16],
        (BenchCase::Poiseuille, false) => vec![10, 20, 40],
        (BenchCase::Cylinder, true) => vec![6, 8],
        (BenchCase::Cylinder, false) => vec![10, 20],
    }
}

/// Runs the ladder; `log` sees each finished row. A model that fails at a rung is reported
/// with an infinite error, not dropped.
pub fn run(
    case: BenchCase,
    quick: bool,
    exec: Parallelism,
    threads: usize,
    mut log: impl FnMut(&BenchRow),
) -> Result<Vec<BenchRow>, CaseError> {
    let mut rows = Vec::new();
    for (label, models) in model_ladder() {
        for &res in &resolutions(case, quick) {
            let row = match case {
                BenchCase::Poiseuille => {
                    let c = poiseuille::Poiseuille {
                        resolution: res,
                        exec,
                        ..poiseuille::Poiseuille::default()
                    };
                    match poiseuille::run(&c, &models) {
                        Ok(r) => BenchRow {
                            error: r.f_d_error,
                            ..measured(
                                "poiseuille",
                                &label,
                                res,
                                threads,
                                r.particles,
                                r.steps,
                                r.wall_time_s,
                                r.pairs,
                                r.evaluations,
                            )
                        },
                        Err(CaseError::Unstable(_)) => failed("poiseuille", &label, res, threads),
                        Err(e) => return Err(e),
                    }
                }
                BenchCase::Cylinder => {
                    let c = cylinder::Cylinder {
                        re: 40.0,
                        resolution: res,
                        t_end: Some(if quick { 10.0 } else { 40.0 }),
                        exec,
                        ..cylinder::Cylinder::default()
                    };
                    match cylinder::run(&c, &models) {
                        Ok(r) => BenchRow {
                            error: (r.cdp - 1.0).abs(),
                            ..measured(
                                "cylinder",
                                &label,
                                res,
                                threads,
                                r.particles,
                                r.steps,
                                r.wall_time_s,
                                r.pairs,
                                r.evaluations,
                            )
                        },
                        Err(CaseError::Unstable(_)) => failed("cylinder", &label, res, threads),
                        Err(e) => return Err(e),
                    }
                }
            };
            log(&row);
            rows.push(row);
        }
    }
    Ok(rows)
}

/// A row from a finished run's counts (particle-steps and pair rates over the fluid
/// particles and the pairs of the neighbour build); the error is the caller's.
#[allow(clippy::too_many_arguments)]
fn measured(
    case: &'static str,
    label: &str,
    res: usize,
    threads: usize,
    particles: usize,
    steps: u64,
    wall: f64,
    pairs: usize,
    evaluations: u64,
) -> BenchRow {
    BenchRow {
        case,
        model: label.to_string(),
        resolution: res,
        particles,
        steps,
        wall_time_s: wall,
        particle_steps_per_s: particles as f64 * steps as f64 / wall,
        pair_interactions_per_s: pairs as f64 * evaluations as f64 / wall,
        threads,
        error: f64::NAN,
    }
}

fn failed(case: &'static str, label: &str, res: usize, threads: usize) -> BenchRow {
    BenchRow {
        case,
        model: label.to_string(),
        resolution: res,
        particles: 0,
        steps: 0,
        wall_time_s: f64::NAN,
        particle_steps_per_s: f64::NAN,
        pair_interactions_per_s: f64::NAN,
        threads,
        error: f64::INFINITY,
    }
}

/// Writes `bench.csv` and `bench.svg` into `dir`.
pub fn write_outputs(rows: &[BenchRow], dir: &std::path::Path) -> std::io::Result<()> {
    let mut text = String::from(
        "case,model,resolution,particles,steps,wall_time_s,particle_steps_per_s,pair_interactions_per_s,threads,error\n",
    );
    for r in rows {
        text += &format!(
            "{},{},{},{},{},{:.6e},{:.6e},{:.6e},{},{:.6e}\n",
            r.case,
            r.model,
            r.resolution,
            r.particles,
            r.steps,
            r.wall_time_s,
            r.particle_steps_per_s,
            r.pair_interactions_per_s,
            r.threads,
            r.error
        );
    }
    std::fs::create_dir_all(dir)?;
    sph_io::write_atomic(&dir.join("bench.csv"), text.as_bytes())?;
    figure(rows, &dir.join("bench.svg")).map_err(std::io::Error::other)
}

/// Log-log error against wall time, one curve per model.
pub fn figure(rows: &[BenchRow], path: &std::path::Path) -> Result<(), String> {
    use plotters::prelude::*;
    let e = |e: &dyn std::fmt::Display| e.to_string();
    let ok: Vec<&BenchRow> = rows
        .iter()
        .filter(|r| r.error.is_finite() && r.error > 0.0 && r.wall_time_s > 0.0)
        .collect();
    let (t0, t1) = ok.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), r| {
        (a.min(r.wall_time_s), b.max(r.wall_time_s))
    });
    let (e0, e1) = ok.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), r| {
        (a.min(r.error), b.max(r.error))
    });
    let (t0, t1, e0, e1) = if ok.is_empty() {
        (0.1, 10.0, 1e-3, 1.0)
    } else {
        (t0 / 1.5, t1 * 1.5, e0 / 1.5, e1 * 1.5)
    };
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (720, 520)).into_drawing_area();
        root.fill(&WHITE).map_err(|x| e(&x))?;
        let case = rows.first().map(|r| r.case).unwrap_or("bench");
        let mut chart = ChartBuilder::on(&root)
            .caption(format!("{case}: error against wall time"), ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d((t0..t1).log_scale(), (e0..e1).log_scale())
            .map_err(|x| e(&x))?;
        chart
            .configure_mesh()
            .x_desc("wall time (s)")
            .y_desc("relative error")
            .draw()
            .map_err(|x| e(&x))?;
        let palette = [BLUE, RED, GREEN, MAGENTA, BLACK];
        let mut labels: Vec<&str> = Vec::new();
        for r in &ok {
            if !labels.contains(&r.model.as_str()) {
                labels.push(&r.model);
            }
        }
        for (k, label) in labels.iter().enumerate() {
            let colour = palette[k % palette.len()];
            let pts: Vec<(f64, f64)> = ok
                .iter()
                .filter(|r| r.model == *label)
                .map(|r| (r.wall_time_s, r.error))
                .collect();
            chart
                .draw_series(LineSeries::new(pts.clone(), colour))
                .map_err(|x| e(&x))?
                .label(*label)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour));
            chart
                .draw_series(pts.iter().map(|&p| Circle::new(p, 3, colour.filled())))
                .map_err(|x| e(&x))?;
        }
        chart
            .configure_series_labels()
            .background_style(WHITE)
            .border_style(BLACK)
            .draw()
            .map_err(|x| e(&x))?;
        root.present().map_err(|x| e(&x))?;
    }
    sph_io::write_atomic(path, svg.as_bytes()).map_err(|x| x.to_string())
}

/// The rows as a table.
pub fn table(rows: &[BenchRow]) -> String {
    let mut s = format!(
        "{:<10} {:<28} {:>5} {:>9} {:>7} {:>9} {:>12} {:>12} {:>9}\n",
        "case", "model", "res", "particles", "steps", "wall (s)", "part-step/s", "pairs/s", "error %"
    );
    for r in rows {
        s += &format!(
            "{:<10} {:<28} {:>5} {:>9} {:>7} {:>9.2} {:>12.3e} {:>12.3e} {:>9.3}\n",
            r.case,
            r.model,
            r.resolution,
            r.particles,
            r.steps,
            r.wall_time_s,
            r.particle_steps_per_s,
            r.pair_interactions_per_s,
            100.0 * r.error
        );
    }
    s
}
