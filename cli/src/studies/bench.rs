//! Run time against error: a case over a ladder of resolutions and model choices, written as
//! `bench.csv` and drawn as a log-log plot of error against wall time, one curve per model
//! (and per kernel and float type where the ladder varies them).
//!
//! The Poiseuille error is that of `f_D` against `24/Re`; the cylinder's (Re = 40, steady) is
//! that of `C_Dp` against 1.00, the mean of Dröge (2007, 1.02) and Posdziech & Grundmann
//! (2007, 0.98), the paper's Table 1.
//!
//! Beside the reference row ([`Ladder::Reference`]) and the model choices
//! ([`Ladder::Models`]), the Poiseuille ladder has rows for the kernels ([`Ladder::Kernels`]:
//! Wendland C2 and the cubic spline against the paper's Wendland C4) and for the float type
//! ([`Ladder::Precision`]: the whole run in `f32` against `f64`). Those rows call the
//! Poiseuille case itself with the kernel or float type as a type parameter
//! ([`crate::cases::run_case`]).

use crate::cases::cylinder::Cylinder;
use crate::cases::poiseuille::{Poiseuille, PoiseuilleReport};
use crate::cases::{run_case, RunOptions};
use crate::models::{dispatch, LimiterChoice, ModelChoice, RiemannChoice};
use crate::CaseError;
use serde::Serialize;
use sph_kernel::{CubicSpline, Eulerian, Kernel, WendlandC2, WendlandC4};
use sph_solvers::{Models, Parallelism};

/// Which case the ladder runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum BenchCase {
    /// Poiseuille flow at Re = 100 (error of f_D).
    Poiseuille,
    /// Circular cylinder at Re = 40 (error of C_Dp against 1.00).
    Cylinder,
}

/// Which rows the ladder has. The reference row (low-dissipation, van Leer, Wendland C4,
/// `f64`) is always there: every other row compares against it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Ladder {
    /// The reference row alone (for timing threads or machines).
    Reference,
    /// The model choices: the paper's acoustic solver, minmod, first order.
    Models,
    /// The kernels: Wendland C2 and the cubic spline (Poiseuille only).
    Kernels,
    /// The whole run in `f32` (Poiseuille only).
    Precision,
}

/// One rung of the ladder.
#[derive(Clone, Debug, Serialize)]
pub struct BenchRow {
    /// `"poiseuille"` or `"cylinder"`.
    pub case: &'static str,
    /// Model label (Riemann solver / limiter).
    pub model: String,
    /// Kernel name (`wendland-c4` unless the kernel ladder varies it).
    pub kernel: &'static str,
    /// Float type, `f64` or `f32`.
    pub real: &'static str,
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
    /// Instruction set of the operator's hot loops ([`sph_kernel::Isa`]: `baseline` or
    /// `avx2-fma`, picked at run time; `SPH_ISA=baseline` forces the first).
    pub isa: &'static str,
    /// Relative error of the case's quantity.
    pub error: f64,
    /// Wall time per stage of the right-hand side (written to `stages.csv`).
    pub stages: Vec<crate::StageTime>,
}

impl BenchRow {
    /// The row's curve in the figure: the model label, with the kernel and float type when
    /// they are not the reference's.
    pub fn curve(&self) -> String {
        let mut s = self.model.clone();
        if self.kernel != WendlandC4::NAME {
            s += &format!(" {}", self.kernel);
        }
        if self.real != "f64" {
            s += &format!(" {}", self.real);
        }
        s
    }
}

/// The model choices of the ladder: the defaults, the paper's acoustic solver, and the two
/// cheaper reconstructions.
pub fn model_ladder() -> Vec<(String, ModelChoice)> {
    let d = ModelChoice::default();
    vec![
        ("low-dissipation/van-leer".into(), d),
        (
            "acoustic/van-leer".into(),
            ModelChoice {
                riemann: RiemannChoice::Acoustic,
                ..d
            },
        ),
        (
            "low-dissipation/minmod".into(),
            ModelChoice {
                limiter: LimiterChoice::Minmod,
                ..d
            },
        ),
        (
            "low-dissipation/first-order".into(),
            ModelChoice {
                limiter: LimiterChoice::FirstOrder,
                ..d
            },
        ),
    ]
}

/// The reference row's label (the first of [`model_ladder`]).
pub const REFERENCE: &str = "low-dissipation/van-leer";

/// A row of the ladder beside the resolution: a model set, or the reference models with
/// another kernel or float type.
#[derive(Clone, Debug, PartialEq)]
pub enum Rung {
    /// A model set (Wendland C4, `f64`) with its label.
    Models(String, ModelChoice),
    /// The reference models with Wendland C2.
    WendlandC2,
    /// The reference models with the cubic spline.
    CubicSpline,
    /// The reference models in `f32`.
    F32,
}

/// The rows of the chosen ladders, the reference first and once.
pub fn rungs(ladders: &[Ladder]) -> Vec<Rung> {
    let mut out: Vec<Rung> = model_ladder()
        .into_iter()
        .enumerate()
        .filter(|(k, _)| *k == 0 || ladders.contains(&Ladder::Models))
        .map(|(_, (label, m))| Rung::Models(label, m))
        .collect();
    if ladders.contains(&Ladder::Kernels) {
        out.extend([Rung::WendlandC2, Rung::CubicSpline]);
    }
    if ladders.contains(&Ladder::Precision) {
        out.push(Rung::F32);
    }
    out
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
/// with an infinite error, not dropped. The kernel and precision ladders need the Poiseuille
/// case. `log` is a trait object, so that the binary links the ladder this crate compiled
/// instead of compiling every case of it again for its closure.
pub fn run(
    case: BenchCase,
    quick: bool,
    ladders: &[Ladder],
    exec: Parallelism,
    threads: usize,
    log: &mut dyn FnMut(&BenchRow),
) -> Result<Vec<BenchRow>, CaseError> {
    if case == BenchCase::Cylinder && ladders.iter().any(|l| matches!(l, Ladder::Kernels | Ladder::Precision)) {
        return Err(CaseError::input(
            "ladder",
            "the kernel and precision rows run the Poiseuille channel only: use --case poiseuille".into(),
        ));
    }
    let mut rows = Vec::new();
    for rung in rungs(ladders) {
        for &res in &resolutions(case, quick) {
            let row = match (case, &rung) {
                (BenchCase::Poiseuille, rung) => {
                    let c = Poiseuille {
                        resolution: res,
                        ..Poiseuille::default()
                    };
                    let o = RunOptions {
                        exec,
                        ..RunOptions::quiet()
                    };
                    let (label, kernel, real) = rung_names(rung);
                    let result = match rung {
                        Rung::Models(_, models) => dispatch::<Poiseuille, 2>(&c, models, &o),
                        Rung::WendlandC2 => reference_channel::<f64, WendlandC2>(&c, &o),
                        Rung::CubicSpline => reference_channel::<f64, CubicSpline>(&c, &o),
                        Rung::F32 => reference_channel::<f32, WendlandC4>(&c, &o),
                    };
                    match result {
                        Ok(r) => BenchRow {
                            kernel,
                            real,
                            error: r.f_d_error,
                            stages: r.stages.clone(),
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
                        Err(CaseError::Unstable(_)) => BenchRow {
                            kernel,
                            real,
                            ..failed("poiseuille", &label, res, threads)
                        },
                        Err(e) => return Err(e),
                    }
                }
                (BenchCase::Cylinder, Rung::Models(label, models)) => {
                    let c = Cylinder {
                        re: 40.0,
                        resolution: res,
                        t_end: Some(if quick { 10.0 } else { 40.0 }),
                        ..Cylinder::default()
                    };
                    let o = RunOptions {
                        exec,
                        ..RunOptions::quiet()
                    };
                    match dispatch::<Cylinder, 2>(&c, models, &o) {
                        Ok(r) => BenchRow {
                            error: (r.cdp - 1.0).abs(),
                            stages: r.stages.clone(),
                            ..measured(
                                "cylinder",
                                label,
                                res,
                                threads,
                                r.particles,
                                r.steps,
                                r.wall_time_s,
                                r.pairs,
                                r.evaluations,
                            )
                        },
                        Err(CaseError::Unstable(_)) => failed("cylinder", label, res, threads),
                        Err(e) => return Err(e),
                    }
                }
                (BenchCase::Cylinder, _) => unreachable!("checked above"),
            };
            log(&row);
            rows.push(row);
        }
    }
    Ok(rows)
}

/// Model label, kernel name and float type of a rung.
pub fn rung_names(rung: &Rung) -> (String, &'static str, &'static str) {
    match rung {
        Rung::Models(label, _) => (label.clone(), WendlandC4::NAME, "f64"),
        Rung::WendlandC2 => (REFERENCE.into(), WendlandC2::NAME, "f64"),
        Rung::CubicSpline => (REFERENCE.into(), CubicSpline::NAME, "f64"),
        Rung::F32 => (REFERENCE.into(), WendlandC4::NAME, "f32"),
    }
}

/// The Poiseuille case with the recommended models in float type `T` with kernel `K`.
pub fn reference_channel<T: sph_kernel::Real, K: Kernel>(
    c: &Poiseuille,
    o: &RunOptions,
) -> Result<PoiseuilleReport, CaseError> {
    run_case::<Poiseuille, T, K, Eulerian, _, _, _>(c, &Models::recommended(), o)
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
        kernel: WendlandC4::NAME,
        real: "f64",
        resolution: res,
        particles,
        steps,
        wall_time_s: wall,
        particle_steps_per_s: particles as f64 * steps as f64 / wall,
        pair_interactions_per_s: pairs as f64 * evaluations as f64 / wall,
        threads,
        isa: sph_kernel::Isa::detect().name(),
        error: f64::NAN,
        stages: Vec::new(),
    }
}

fn failed(case: &'static str, label: &str, res: usize, threads: usize) -> BenchRow {
    BenchRow {
        case,
        model: label.to_string(),
        kernel: WendlandC4::NAME,
        real: "f64",
        resolution: res,
        particles: 0,
        steps: 0,
        wall_time_s: f64::NAN,
        particle_steps_per_s: f64::NAN,
        pair_interactions_per_s: f64::NAN,
        threads,
        isa: sph_kernel::Isa::detect().name(),
        error: f64::INFINITY,
        stages: Vec::new(),
    }
}

/// Writes `bench.csv` and `bench.svg` into `dir`.
pub fn write_outputs(rows: &[BenchRow], dir: &std::path::Path) -> std::io::Result<()> {
    let mut text = String::from(
        "case,model,kernel,real,resolution,particles,steps,wall_time_s,particle_steps_per_s,pair_interactions_per_s,threads,isa,error\n",
    );
    for r in rows {
        text += &format!(
            "{},{},{},{},{},{},{},{:.6e},{:.6e},{:.6e},{},{},{:.6e}\n",
            r.case,
            r.model,
            r.kernel,
            r.real,
            r.resolution,
            r.particles,
            r.steps,
            r.wall_time_s,
            r.particle_steps_per_s,
            r.pair_interactions_per_s,
            r.threads,
            r.isa,
            r.error
        );
    }
    std::fs::create_dir_all(dir)?;
    sph_io::write_atomic(&dir.join("bench.csv"), text.as_bytes())?;
    let mut stages = String::from("case,model,kernel,real,resolution,stage,seconds,calls,share\n");
    for r in rows {
        let sum: f64 = r.stages.iter().map(|s| s.seconds).sum();
        for st in &r.stages {
            stages += &format!(
                "{},{},{},{},{},{},{:.6e},{},{:.4}\n",
                r.case,
                r.model,
                r.kernel,
                r.real,
                r.resolution,
                st.stage,
                st.seconds,
                st.calls,
                if sum > 0.0 { st.seconds / sum } else { 0.0 }
            );
        }
    }
    sph_io::write_atomic(&dir.join("stages.csv"), stages.as_bytes())?;
    figure(rows, &dir.join("bench.svg"))
}

/// Log-log error against wall time, one curve per model.
pub fn figure(rows: &[BenchRow], path: &std::path::Path) -> std::io::Result<()> {
    use sph_io::plot::{Colour, Figure, Legend, Panel, Series};
    let case = rows.first().map(|r| r.case).unwrap_or("bench");
    let mut curves: Vec<String> = Vec::new();
    for r in rows {
        if !curves.contains(&r.curve()) {
            curves.push(r.curve());
        }
    }
    // Failed runs (no error, or none measured) are left out by the log axes.
    let mut panel = Panel::new("wall time (s)", "relative error")
        .title(format!("{case}: error against wall time"))
        .x_log()
        .y_log()
        .legend(Legend::MiddleRight);
    for (k, curve) in curves.iter().enumerate() {
        let runs = rows.iter().filter(|r| r.curve() == *curve);
        let points: Vec<(f64, f64)> = runs.map(|r| (r.wall_time_s, r.error)).collect();
        let line = Series::line(points.clone())
            .label(curve.as_str())
            .colour(Colour::cycle(k));
        panel = panel
            .series(line)
            .series(Series::markers(points).colour(Colour::cycle(k)));
    }
    Figure::new(720, 520).panel(panel).write_svg(path)
}

/// The rows as a table.
pub fn table(rows: &[BenchRow]) -> String {
    let mut s = format!(
        "{:<10} {:<28} {:<12} {:<4} {:>5} {:>9} {:>7} {:>9} {:>12} {:>12} {:>9}\n",
        "case", "model", "kernel", "real", "res", "particles", "steps", "wall (s)", "part-step/s", "pairs/s", "error %"
    );
    for r in rows {
        s += &format!(
            "{:<10} {:<28} {:<12} {:<4} {:>5} {:>9} {:>7} {:>9.2} {:>12.3e} {:>12.3e} {:>9.3}\n",
            r.case,
            r.model,
            r.kernel,
            r.real,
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
