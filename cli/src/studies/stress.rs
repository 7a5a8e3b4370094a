//! `sph stress`: the stability stress tests (CFL sweeps on the periodic lattice and the
//! Poiseuille channel, a long run, disordered particles, high Reynolds and low Mach numbers,
//! f32 against f64, a disturbed inflow) and their tables, and the provoked failures of
//! `sph stress --provoke`. The runs and what they measure are `sph_solvers::studies`; this
//! module picks the sections, dispatches the Riemann solvers by name, runs the Poiseuille case
//! and prints.

use crate::models::RiemannChoice;
use crate::CaseError;
use clap::ValueEnum;
use serde::Serialize;
use sph_kernel::{Acoustic, Exact, LowDissipation};
use sph_solvers::stability::bisect_cfl;
use sph_solvers::studies::lattice::Lattice;
use sph_solvers::studies::stress as lib;
pub use sph_solvers::studies::stress::{Expected, PrecisionRow, VortexRow};
use sph_solvers::studies::vortex::{provoke as provoke_run, Provocation, Provoked, VortexOutcome};
use std::path::Path;
use std::time::Instant;

/// A section of `sph stress`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Section {
    /// Largest stable CFL per integrator and Riemann solver on the periodic lattice.
    Cfl,
    /// Largest CFL without blow-up per integrator and Riemann solver on the Poiseuille channel.
    Poiseuille,
    /// A long run: energy bound and conservation.
    Long,
    /// Disordered particles, Eulerian and Lagrangian.
    Disorder,
    /// High Reynolds numbers and low Mach numbers.
    Extremes,
    /// f32 against f64.
    Precision,
    /// The Poiseuille channel under a disturbed inflow.
    Inflow,
}

impl Section {
    /// Every section, in the order the command runs them.
    pub const ALL: [Section; 7] = [
        Section::Cfl,
        Section::Poiseuille,
        Section::Long,
        Section::Disorder,
        Section::Extremes,
        Section::Precision,
        Section::Inflow,
    ];
}

/// Parameters of `sph stress`.
#[derive(Clone, Debug, PartialEq)]
pub struct Stress {
    /// Sections to run.
    pub sections: Vec<Section>,
    /// Particles per side of the periodic CFL sweep.
    pub cfl_resolution: usize,
    /// Steps of each CFL-sweep run.
    pub cfl_steps: u64,
    /// Relative width of the CFL bisections.
    pub tolerance: f64,
    /// Particles across the Poiseuille channel.
    pub poiseuille_resolution: usize,
    /// Run length of each Poiseuille sweep run, in H/U.
    pub poiseuille_t: f64,
    /// Particles per side of the long run.
    pub long_resolution: usize,
    /// Steps of the long run.
    pub long_steps: u64,
    /// Particles per side of the disorder, extremes and precision runs.
    pub resolution: usize,
    /// Reynolds numbers of the extremes section.
    pub reynolds: Vec<f64>,
    /// Sound speeds over U of the extremes section.
    pub c0_over_u: Vec<f64>,
    /// Run length of the disorder and extremes runs, in L/U.
    pub t_end: f64,
    /// Steps of the f32/f64 runs.
    pub precision_steps: u64,
    /// Relative rms amplitudes of the disturbed-inflow runs.
    pub inflow_amplitudes: Vec<f64>,
    /// How long the inflow is disturbed, in H/U.
    pub inflow_duration: f64,
    /// Run length of the disturbed-inflow runs, in H/U.
    pub inflow_t: f64,
    /// Show progress lines on stderr.
    pub progress: bool,
}

impl Default for Stress {
    fn default() -> Self {
        Stress {
            sections: Section::ALL.to_vec(),
            cfl_resolution: 16,
            cfl_steps: 2000,
            tolerance: 0.01,
            poiseuille_resolution: 8,
            poiseuille_t: 4.0,
            long_resolution: 8,
            long_steps: 100_000,
            resolution: 16,
            reynolds: vec![100.0, 1e3, 1e4],
            c0_over_u: vec![10.0, 20.0, 50.0, 100.0],
            t_end: 2.0,
            precision_steps: 20_000,
            inflow_amplitudes: vec![0.05, 0.2, 0.5, 1.0, 2.0],
            inflow_duration: 10.0,
            inflow_t: 40.0,
            progress: false,
        }
    }
}

/// One cell of a CFL sweep.
#[derive(Clone, Debug, Serialize)]
pub struct CflCell {
    /// Integrator.
    pub integrator: &'static str,
    /// Riemann solver.
    pub riemann: RiemannChoice,
    /// Largest stable CFL found.
    pub max_cfl: f64,
    /// Runs the bisection took.
    pub runs: usize,
}

/// One disturbed-inflow run of the Poiseuille channel against the undisturbed one.
#[derive(Clone, Debug, Serialize)]
pub struct InflowRow {
    /// Relative rms amplitude of the disturbance (0 for the reference run).
    pub amplitude: f64,
    /// How long the inflow was disturbed, in H/U.
    pub duration: f64,
    /// Time steps.
    pub steps: u64,
    /// Largest `|f_D - f_D,ref| / f_D,ref` while the inflow is disturbed.
    pub response: f64,
    /// `|f_D - f_D,ref| / f_D,ref` at the end, `inflow_t - inflow_duration` H/U after the
    /// disturbance stopped.
    pub residual: f64,
    /// Largest `|u_c - u_c,ref| / U` of the centre-line speed at 7H over the last 10 % of
    /// the run. For the reference run: half the range of its own `u_c / U` over that window,
    /// the acoustic noise floor the others are compared against.
    pub centre_residual: f64,
    /// `f_D` error against `24/Re` at the end.
    pub f_d_error: f64,
    /// Wall time (s).
    pub wall_time_s: f64,
    /// `None` when the run stayed bounded; else the message of the stop.
    pub error: Option<String>,
}

/// What `sph stress` measured.
#[derive(Clone, Debug, Default, Serialize)]
pub struct StressReport {
    /// Always `"stress"`.
    pub case: &'static str,
    /// Periodic-lattice CFL sweep (perturbed uniform flow, van Leer, face-gradient viscosity).
    pub cfl_sweep: Vec<CflCell>,
    /// Poiseuille CFL sweep (blow-up within the run).
    pub poiseuille_sweep: Vec<CflCell>,
    /// The long run.
    pub long_run: Vec<VortexRow>,
    /// Disordered particles.
    pub disorder: Vec<VortexRow>,
    /// High Re and low Mach.
    pub extremes: Vec<VortexRow>,
    /// f32 against f64.
    pub precision: Vec<PrecisionRow>,
    /// The disturbed inflow, one row per amplitude, after the undisturbed reference.
    pub inflow: Vec<InflowRow>,
    /// Blow-ups in runs that should have stayed bounded (long run, ordered-lattice Eulerian
    /// disorder run, precision; [`Expected::Bounded`]). The ordered Lagrangian run's blow-up is
    /// the finding of its row, not a failure.
    pub failures: Vec<String>,
    /// Wall-clock seconds.
    pub wall_time_s: f64,
}

impl Stress {
    /// Checks the parameters, naming the first bad one.
    pub fn validate(&self) -> Result<(), CaseError> {
        for (name, n) in [
            ("cfl-resolution", self.cfl_resolution),
            ("long-resolution", self.long_resolution),
            ("resolution", self.resolution),
        ] {
            if !(8..=128).contains(&n) {
                return Err(CaseError::input(name, format!("{n} is outside 8..=128")));
            }
        }
        if !(4..=64).contains(&self.poiseuille_resolution) {
            return Err(CaseError::input(
                "poiseuille-resolution",
                format!("{} is outside 4..=64", self.poiseuille_resolution),
            ));
        }
        crate::range("tolerance", self.tolerance, 1e-4, 0.5)?;
        crate::positive("poiseuille-t", self.poiseuille_t)?;
        crate::positive("t-end", self.t_end)?;
        for &a in &self.inflow_amplitudes {
            if !(a.is_finite() && a >= 0.0) {
                return Err(CaseError::input(
                    "inflow-amplitudes",
                    format!("{a} must be finite and not negative"),
                ));
            }
        }
        crate::positive("inflow-duration", self.inflow_duration)?;
        if self.inflow_t.is_nan() || self.inflow_t <= self.inflow_duration {
            return Err(CaseError::input(
                "inflow-t",
                format!(
                    "{} must exceed the disturbance's duration {} (the run measures the recovery)",
                    self.inflow_t, self.inflow_duration
                ),
            ));
        }
        for &re in &self.reynolds {
            crate::positive("reynolds", re)?;
        }
        for &c in &self.c0_over_u {
            crate::range("c0-over-u", c, 2.0, 1e4)?;
        }
        Ok(())
    }
}

/// Serial runs without outputs (the stress runs are timed one core each).
fn serial() -> crate::cases::RunOptions {
    crate::cases::RunOptions {
        exec: sph_solvers::Parallelism::Serial,
        ..crate::cases::RunOptions::quiet()
    }
}

fn note(show: bool, msg: &str) {
    if show {
        eprintln!("stress: {msg}");
    }
}

/// The periodic CFL sweep for one Riemann solver (perturbed uniform flow, van Leer,
/// face-gradient viscosity: the CLI's default limiter and viscosity).
fn cfl_sweep_for<R: sph_kernel::RiemannSolver<f64>>(st: &Stress, choice: RiemannChoice, riemann: R) -> Vec<CflCell> {
    let lat = Lattice {
        resolution: st.cfl_resolution,
        ..Lattice::default()
    };
    lib::periodic_cfl_sweep(&lat, riemann, st.cfl_steps, st.tolerance)
        .into_iter()
        .map(|(scheme, max_cfl, runs)| CflCell {
            integrator: scheme.name(),
            riemann: choice,
            max_cfl,
            runs,
        })
        .collect()
}

const RIEMANN: [RiemannChoice; 3] = [
    RiemannChoice::Acoustic,
    RiemannChoice::LowDissipation,
    RiemannChoice::Exact,
];

/// Runs `sph stress`.
pub fn stress(st: &Stress) -> Result<StressReport, CaseError> {
    st.validate()?;
    let start = Instant::now();
    let mut rep = StressReport {
        case: "stress",
        ..StressReport::default()
    };
    let has = |s: Section| st.sections.contains(&s);
    if has(Section::Cfl) {
        for choice in RIEMANN {
            note(st.progress, &format!("periodic CFL sweep, {choice:?}"));
            let cells = match choice {
                RiemannChoice::Acoustic => cfl_sweep_for(st, choice, Acoustic),
                RiemannChoice::LowDissipation => cfl_sweep_for(st, choice, LowDissipation),
                RiemannChoice::Exact => cfl_sweep_for(st, choice, Exact::default()),
            };
            rep.cfl_sweep.extend(cells);
        }
    }
    if has(Section::Poiseuille) {
        use crate::cases::poiseuille::Poiseuille;
        use crate::models::{IntegratorChoice, ModelChoice};
        for choice in RIEMANN {
            for integ in [
                IntegratorChoice::Heun,
                IntegratorChoice::SspRk3,
                IntegratorChoice::Rk4,
                IntegratorChoice::Ab3,
            ] {
                note(st.progress, &format!("Poiseuille CFL sweep, {choice:?}, {integ:?}"));
                let models = ModelChoice {
                    riemann: choice,
                    integrator: integ,
                    ..ModelChoice::default()
                };
                let stable = |cfl: f64| {
                    let case = Poiseuille {
                        resolution: st.poiseuille_resolution,
                        cfl: Some(cfl),
                        t_max: st.poiseuille_t,
                        // Never steady within the run: every run goes to t_max.
                        steady_tol: 1e-300,
                        ..Poiseuille::default()
                    };
                    crate::models::dispatch::<Poiseuille, 2>(&case, &models, &serial()).is_ok()
                };
                // Up to the ceiling the case accepts: a run above it would be refused, not
                // unstable.
                let (max_cfl, runs) = bisect_cfl(stable, 0.5, integ.max_cfl(), st.tolerance);
                rep.poiseuille_sweep.push(CflCell {
                    integrator: match integ {
                        IntegratorChoice::Heun => "heun",
                        IntegratorChoice::SspRk3 => "ssp-rk3",
                        IntegratorChoice::Rk4 => "rk4",
                        IntegratorChoice::Ab3 => "ab3",
                    },
                    riemann: choice,
                    max_cfl,
                    runs,
                });
            }
        }
    }
    let show = |msg: &str| note(st.progress, msg);
    if has(Section::Long) {
        show(&format!("long run, {} steps", st.long_steps));
        rep.long_run.push(lib::long_run(st.long_resolution, st.long_steps));
    }
    if has(Section::Disorder) {
        rep.disorder = lib::disorder_rows(st.resolution, st.t_end, show);
    }
    if has(Section::Extremes) {
        rep.extremes = lib::extremes_rows(st.resolution, &st.reynolds, &st.c0_over_u, st.t_end, show);
    }
    if has(Section::Precision) {
        show(&format!("f32 against f64, {} steps", st.precision_steps));
        rep.precision
            .push(lib::precision_row(st.resolution, st.precision_steps));
    }
    if has(Section::Inflow) {
        rep.inflow = inflow_runs(st);
    }
    rep.failures = failures(&rep);
    rep.wall_time_s = start.elapsed().as_secs_f64();
    Ok(rep)
}

/// The Poiseuille channel (Re = 100, the CLI's default models) with its inlet mass flux
/// disturbed by 4 seeded modes (slowest period 2 H/U) for `inflow_duration`, against the
/// undisturbed run: the response while disturbed and the residual after the disturbance has
/// been carried out through the non-reflecting outlet.
pub fn inflow_runs(st: &Stress) -> Vec<InflowRow> {
    use crate::cases::poiseuille::{Disturbance, Poiseuille};
    let run = |amplitude: f64| {
        note(st.progress, &format!("disturbed inflow, amplitude {amplitude}"));
        let case = Poiseuille {
            resolution: st.poiseuille_resolution,
            t_max: st.inflow_t,
            // Fixed length: every run samples the same times.
            steady_tol: 1e-300,
            inflow: (amplitude > 0.0).then_some(Disturbance {
                amplitude,
                modes: 4,
                period: 2.0,
                duration: st.inflow_duration,
                seed: 7,
            }),
            ..Poiseuille::default()
        };
        let start = Instant::now();
        (
            crate::models::dispatch::<Poiseuille, 2>(&case, &crate::models::ModelChoice::default(), &serial()),
            start.elapsed().as_secs_f64(),
        )
    };
    let failed = |amplitude: f64, wall_time_s: f64, e: CaseError| InflowRow {
        amplitude,
        duration: st.inflow_duration,
        steps: 0,
        response: f64::NAN,
        residual: f64::NAN,
        centre_residual: f64::NAN,
        f_d_error: f64::NAN,
        wall_time_s,
        error: Some(e.to_string()),
    };
    let reference = match run(0.0) {
        (Ok(r), wall) => {
            let row = InflowRow {
                amplitude: 0.0,
                duration: st.inflow_duration,
                steps: r.steps,
                response: 0.0,
                residual: 0.0,
                centre_residual: lib::late_half_range(&r.history, 0.9 * st.inflow_t),
                f_d_error: r.f_d_error,
                wall_time_s: wall,
                error: None,
            };
            (r, row)
        }
        (Err(e), wall) => return vec![failed(0.0, wall, e)],
    };
    let (reference, row) = reference;
    let mut rows = vec![row];
    for &a in st.inflow_amplitudes.iter().filter(|&&a| a > 0.0) {
        rows.push(match run(a) {
            (Ok(r), wall) => {
                let (response, centre) =
                    lib::inflow_response(&reference.history, &r.history, st.inflow_duration, 0.9 * st.inflow_t);
                InflowRow {
                    amplitude: a,
                    duration: st.inflow_duration,
                    steps: r.steps,
                    response,
                    residual: (r.f_d / reference.f_d - 1.0).abs(),
                    centre_residual: centre,
                    f_d_error: r.f_d_error,
                    wall_time_s: wall,
                    error: None,
                }
            }
            (Err(e), wall) => failed(a, wall, e),
        });
    }
    rows
}

/// The blow-ups of the runs that should have stayed bounded ([`Expected::Bounded`], the
/// precision runs, the disturbed inflows up to amplitude 0.5), as the report lists them.
fn failures(rep: &StressReport) -> Vec<String> {
    let mut f = Vec::new();
    for r in rep.long_run.iter().filter(|r| r.failed()) {
        f.extend(r.outcome.blow_up.as_ref().map(|b| format!("long run: {b}")));
    }
    for r in rep.disorder.iter().filter(|r| r.failed()) {
        f.extend(r.outcome.blow_up.as_ref().map(|b| format!("{}: {b}", r.label)));
    }
    for p in &rep.precision {
        for (name, o) in [("f64", &p.f64), ("f32", &p.f32)] {
            f.extend(o.blow_up.as_ref().map(|e| format!("precision {name}: {e}")));
        }
    }
    for r in rep.inflow.iter().filter(|r| r.amplitude <= 0.5) {
        f.extend(
            r.error
                .as_ref()
                .map(|e| format!("disturbed inflow, amplitude {}: {e}", r.amplitude)),
        );
    }
    f
}

/// The first blow-up among the vortex runs that should have stayed bounded, if any: the long
/// run, the ordered Eulerian disorder run and the precision runs. The ordered Lagrangian run is
/// expected to blow up ([`Expected::BlowUp`]): that blow-up is the finding its row reports,
/// not a failure of the study.
pub fn first_failure(rep: &StressReport) -> Option<sph_solvers::BlowUp> {
    let bounded = rep
        .long_run
        .iter()
        .chain(&rep.disorder)
        .filter(|r| r.expected == Expected::Bounded)
        .map(|r| &r.outcome)
        .chain(rep.precision.iter().flat_map(|p| [&p.f64, &p.f32]));
    bounded.filter_map(|o| o.error.clone()).next()
}

fn outcome_cell(o: &VortexOutcome, expected: Expected) -> String {
    match (&o.error, expected) {
        (None, Expected::BlowUp) => "bounded (a blow-up was expected)".into(),
        (None, _) => "bounded".into(),
        (Some(e), _) => format!(
            "BLOW-UP step {} ({}){}",
            e.step,
            e.quantity.name(),
            if expected == Expected::BlowUp { ", expected" } else { "" }
        ),
    }
}

/// The stress tables.
pub fn stress_tables(rep: &StressReport) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    for (title, cells) in [
        (
            "Largest stable CFL, periodic lattice (perturbed uniform flow, van Leer, face-gradient)",
            &rep.cfl_sweep,
        ),
        (
            "Largest CFL without blow-up, Poiseuille channel (van Leer, face-gradient)",
            &rep.poiseuille_sweep,
        ),
    ] {
        if cells.is_empty() {
            continue;
        }
        let _ = writeln!(s, "{title}");
        let _ = writeln!(
            s,
            "{:<10} {:>12} {:>16} {:>10}",
            "integrator", "acoustic", "low-dissipation", "exact"
        );
        let mut names: Vec<&str> = Vec::new();
        for c in cells.iter() {
            if !names.contains(&c.integrator) {
                names.push(c.integrator);
            }
        }
        for name in names {
            let get = |r: RiemannChoice| {
                cells
                    .iter()
                    .find(|c| c.integrator == name && c.riemann == r)
                    .map_or("-".to_string(), |c| format!("{:.3}", c.max_cfl))
            };
            let _ = writeln!(
                s,
                "{:<10} {:>12} {:>16} {:>10}",
                name,
                get(RiemannChoice::Acoustic),
                get(RiemannChoice::LowDissipation),
                get(RiemannChoice::Exact)
            );
        }
        let _ = writeln!(s);
    }
    for (title, rows) in [
        (
            "Long run (vortex advected by U (0.5, 0.25), SSP-RK3, CFL 0.5)",
            &rep.long_run,
        ),
        (
            "Disordered particles (Taylor-Green, Re = 100, SSP-RK3, CFL 0.5)",
            &rep.disorder,
        ),
        ("High Re and low Mach (Taylor-Green, SSP-RK3, CFL 0.5)", &rep.extremes),
    ] {
        if rows.is_empty() {
            continue;
        }
        let _ = writeln!(s, "{title}");
        let _ = writeln!(
            s,
            "{:<30} {:>5} {:>8} {:>10} {:>9} {:>9} {:>10} {:>10} {:>10} {:>7}  outcome",
            "run", "n", "steps", "t", "b err %", "KEmax/0", "mass", "momentum", "|drho|/rho", "wall s"
        );
        for r in rows {
            let o = &r.outcome;
            let _ = writeln!(
                s,
                "{:<30} {:>5} {:>8} {:>10.4} {:>9.2} {:>9.6} {:>10.2e} {:>10.2e} {:>10.2e} {:>7.2}  {}",
                r.label,
                r.vortex.resolution,
                o.steps,
                o.t,
                100.0 * o.decay_rate_error,
                o.ke_max_ratio,
                o.mass_drift,
                o.momentum_drift,
                o.density_variation,
                o.wall_time_s,
                outcome_cell(o, r.expected)
            );
        }
        let _ = writeln!(s);
    }
    for p in &rep.precision {
        let _ = writeln!(
            s,
            "f32 against f64 ({n}x{n} vortex advected by U (0.5, 0.25), SSP-RK3, CFL 0.5)",
            n = p.vortex.resolution
        );
        let _ = writeln!(
            s,
            "{:<6} {:>8} {:>12} {:>10} {:>10} {:>10} {:>7}  outcome",
            "", "steps", "t", "mass", "momentum", "KEmax/0", "wall s"
        );
        for (name, o) in [("f64", &p.f64), ("f32", &p.f32)] {
            let _ = writeln!(
                s,
                "{:<6} {:>8} {:>12.6} {:>10.2e} {:>10.2e} {:>10.6} {:>7.2}  {}",
                name,
                o.steps,
                o.t,
                o.mass_drift,
                o.momentum_drift,
                o.ke_max_ratio,
                o.wall_time_s,
                outcome_cell(o, Expected::Bounded)
            );
        }
        let _ = writeln!(
            s,
            "largest |v_f32 - v_f64| / U at the end: {:.3e}\n",
            p.velocity_difference
        );
    }
    if !rep.inflow.is_empty() {
        let _ = writeln!(
            s,
            "Disturbed inflow (Poiseuille, Re = 100, 4 modes, slowest period 2 H/U, for {} H/U; compared with the undisturbed run)",
            rep.inflow[0].duration
        );
        let _ = writeln!(
            s,
            "{:>9} {:>8} {:>12} {:>12} {:>12} {:>10} {:>7}  outcome",
            "amplitude", "steps", "response %", "residual %", "u_c resid/U", "f_D err %", "wall s"
        );
        for r in &rep.inflow {
            let _ = writeln!(
                s,
                "{:>9} {:>8} {:>12.3} {:>12.4} {:>12.2e} {:>10.3} {:>7.2}  {}",
                r.amplitude,
                r.steps,
                100.0 * r.response,
                100.0 * r.residual,
                r.centre_residual,
                100.0 * r.f_d_error,
                r.wall_time_s,
                r.error.as_deref().unwrap_or("bounded")
            );
        }
        let _ = writeln!(s);
    }
    for f in &rep.failures {
        let _ = writeln!(s, "FAILED: {f}");
    }
    let _ = writeln!(s, "wall time {:.1} s", rep.wall_time_s);
    s
}

/// Which failure `sph stress --provoke` provokes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Provoke {
    /// A NaN momentum in one particle after a few good steps.
    Nan,
    /// A negative mass (so density) in one particle after a few good steps.
    NegativeDensity,
    /// A body force that accelerates the flow past the speed bound.
    Speed,
}

impl From<Provoke> for Provocation {
    fn from(p: Provoke) -> Self {
        match p {
            Provoke::Nan => Provocation::Nan,
            Provoke::NegativeDensity => Provocation::NegativeDensity,
            Provoke::Speed => Provocation::Speed,
        }
    }
}

/// Provokes a failure ([`provoke_run`]): the run stops at the failing step with
/// [`CaseError::Unstable`], and the last good state is written to `dir/last-good-state.csv`.
/// `Ok` means the run did not stop, which is a bug.
pub fn provoke(kind: Provoke, dir: &Path) -> Result<(), CaseError> {
    let Provoked { blow_up, last_good } = provoke_run(kind.into());
    let Some(blow_up) = blow_up else {
        return Ok(());
    };
    std::fs::create_dir_all(dir)
        .map_err(|e| CaseError::input("out", format!("cannot create {}: {e}", dir.display())))?;
    if let Some(good) = &last_good {
        let path = dir.join("last-good-state.csv");
        match sph_io::write_state_csv(&good.state, &path) {
            Ok(()) => eprintln!(
                "last good state (step {}, t = {:.6e}) saved to {}",
                good.step,
                good.t,
                path.display()
            ),
            Err(e) => eprintln!("warning: could not write {}: {e}", path.display()),
        }
    }
    Err(CaseError::Unstable(blow_up))
}
