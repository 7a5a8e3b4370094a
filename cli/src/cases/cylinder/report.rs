//! What a cylinder run reports: the report, the comparison table against the paper and the
//! literature, the CSV files and the figures.

use super::{Damping, Inlet, Shape};
use serde::Serialize;
use sph_solvers::{monitors, ModelNames};

/// Force coefficients of one instant (see [`monitors::Sample`]); the reference pressure
/// `p_ref` is the static pressure at the inlet (units of rho U^2).
pub type Sample = monitors::Sample<f64>;

/// Statistics over a window of the force history (see [`monitors::Stats`]; times in D/U).
pub type Stats = monitors::Stats<f64>;

/// What a cylinder run measured.
#[derive(Clone, Debug, Serialize)]
pub struct CylinderReport {
    /// `"cylinder"`, or `"towed"` for the body towed through fluid at rest (`sph towed`).
    pub case: &'static str,
    /// Body shape.
    pub shape: Shape,
    /// A polygon's vertices as given (before centring; absent for a circle or a square).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub vertices: Vec<[f64; 2]>,
    /// Reynolds number.
    pub re: f64,
    /// Particles per D next to the body.
    pub resolution: usize,
    /// Fluid particles (ghosts excluded).
    pub particles: usize,
    /// Fluid particles per level, finest first.
    pub per_level: Vec<usize>,
    /// Box actually used: upstream, downstream, height (D).
    pub extent: (f64, f64, f64),
    /// Sound speed over U.
    pub c0_over_u: f64,
    /// The inlet's acoustic condition.
    pub inlet: Inlet,
    /// The non-reflecting inlet's relaxation time in D/U (`None` for a velocity inlet).
    pub inlet_relaxation: Option<f64>,
    /// Time steps.
    pub steps: u64,
    /// Right-hand-side evaluations of the time integration (the monitors' extra ones excluded).
    pub evaluations: u64,
    /// Fluid pairs (ghosts included) in the neighbour build.
    pub pairs: usize,
    /// Wall time of the time loop (s).
    pub wall_time_s: f64,
    /// Wall time per stage of the right-hand side over the time loop.
    pub stages: Vec<crate::StageTime>,
    /// Particle-steps per second of wall time.
    pub particle_steps_per_s: f64,
    /// Simulated time (D/U).
    pub t_end: f64,
    /// `"steady"`, `"periodic"` or `"unconverged"`.
    pub regime: &'static str,
    /// The selective frequency damping used (`None`: plain time integration).
    pub damping: Option<Damping>,
    /// With damping, the largest `|v - v̄|` at the end (in U): how far the state is from the
    /// filtered one, which a steady solution of the undamped equations makes zero.
    pub damping_residual: Option<f64>,
    /// Mean pressure drag coefficient.
    pub cdp: f64,
    /// Mean viscous drag coefficient.
    pub cdv: f64,
    /// Surface-integral pressure drag (check on `cdp`).
    pub cdp_surface: f64,
    /// RMS pressure lift.
    pub cl_rms: f64,
    /// Largest |pressure lift|.
    pub cl_max: f64,
    /// Mean of each shedding cycle's largest |pressure lift| (0 when steady).
    pub cl_peak: f64,
    /// Mean total (pressure plus viscous) drag coefficient.
    pub cd_total: f64,
    /// RMS of the total (pressure plus viscous) lift.
    pub cl_rms_total: f64,
    /// Largest |total lift|.
    pub cl_max_total: f64,
    /// Mean pressure coefficient at the front stagnation point.
    pub cp0: f64,
    /// Mean pressure coefficient at the rear (theta = 180 degrees).
    pub cp180: f64,
    /// Strouhal number; `None` (`null` in the JSON) when the lift did not oscillate (a steady
    /// run, or one too short for a shedding cycle). `stats.st` holds the same, 0 there.
    pub st: Option<f64>,
    /// Length of the closed wake of a steady run in D, from the body's rear point to where the
    /// mean streamwise velocity on the axis behind it turns positive again (see
    /// [`monitors::recirculation_length`]); `None` when the run is not steady, or the wake
    /// does not close within the box.
    pub recirculation_length: Option<f64>,
    /// Separation angle of a steady run in degrees from the front stagnation point, where the
    /// wall shear changes sign, the mean of the two halves (see [`monitors::separation`]);
    /// `None` when the run is not steady or the flow does not separate.
    pub separation_angle: Option<f64>,
    /// The statistics window.
    pub stats: Stats,
    /// Mean C_p against theta in degrees from the upstream axis, about the body's centroid:
    /// folded onto 0-180 for a circle or a square, 0-360 for a polygon.
    pub cp: Vec<(f64, f64)>,
    /// The geometric closure at the neighbour build.
    pub closure_iterations: usize,
    /// Largest closure residual before and after.
    pub closure_residual: (f64, f64),
    /// The models used, by name.
    pub models: ModelNames,
    /// The acoustic CFL number used.
    pub cfl: f64,
    /// The time (D/U) of the checkpoint a restarted run started from (`None`: from the initial
    /// state). The history, stopping rules and statistics cover only the time after it.
    pub restarted_at: Option<f64>,
    /// What the run suspects about its own result (see [`acoustic_coupling`]); empty when
    /// nothing is suspect.
    pub warnings: Vec<String>,
    /// Force history.
    #[serde(skip)]
    pub history: Vec<Sample>,
}

/// A warning when the lowest transverse acoustic mode between the periodic sides, of period
/// `H/c0`, lies within 15 % of the shedding period `D/(St U)`: the lift can then lock onto it
/// and beat (measured: at Re = 100, D/20, a 64D box with `c0 = 10 U`, `H/c0` = 6.4 against a
/// shedding period of 6.0, gave a `C_Lrms` 17 % below that of the same box at `c0 = 20 U`).
/// `height` is in D, `c0_over_u` the sound speed over U; `None` for a steady run.
pub fn acoustic_coupling(height: f64, c0_over_u: f64, st: f64) -> Option<String> {
    if st <= 0.0 || !st.is_finite() {
        return None;
    }
    let (acoustic, shedding) = (height / c0_over_u, 1.0 / st);
    ((acoustic - shedding).abs() < 0.15 * shedding).then(|| {
        format!(
            "the transverse acoustic period H/c0 = {acoustic:.2} D/U is within 15 % of the \
             shedding period {shedding:.2} D/U: the lift may couple to it; rerun with a \
             different --height or a larger --c0-over-u"
        )
    })
}

/// The comparison table: the paper's rows (ASPHODEL and the literature) and ours.
pub fn table(r: &CylinderReport) -> String {
    let rows = sph_solvers::reference::body_rows(r.shape.name(), r.re);
    let f = |v: f64| {
        if v.is_nan() {
            format!("{:>8}", "-")
        } else {
            format!("{v:>8.3}")
        }
    };
    let mut s = String::new();
    s += &format!(
        "Flow past a {} cylinder, Re = {}, D/{} next to the body ({} fluid particles; per level {:?})\n",
        r.shape.name(),
        r.re,
        r.resolution,
        r.particles,
        r.per_level
    );
    s += &format!(
        "{:<28} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8}\n",
        "source", "C_Dp", "C_Lrms", "C_Lmax", "Cp(0)", "Cp(180)", "St"
    );
    let fit = sph_solvers::reference::strouhal_fit::row(r.shape.name(), r.re);
    for row in rows.iter().chain(fit.as_ref()) {
        s += &format!(
            "{:<28} {} {} {} {} {} {}\n",
            row.source,
            f(row.cdp),
            f(row.clrms),
            f(row.clmax),
            f(row.cp0),
            f(row.cp180),
            f(row.st)
        );
    }
    let st = r.st.unwrap_or(f64::NAN);
    let unsteady = r.stats.cycles > 0;
    s += &format!(
        "{:<28} {} {} {} {} {} {}\n",
        "ours (SPH-ALE, this code)",
        f(r.cdp),
        f(if unsteady { r.cl_rms } else { f64::NAN }),
        f(if unsteady { r.cl_max } else { f64::NAN }),
        f(r.cp0),
        f(r.cp180),
        f(st)
    );
    s += &format!(
        "viscous drag C_Dv {:.4} (total C_D {:.4}); surface-integral C_Dp {:.4}; mean C_L {:+.4}\n",
        r.cdv, r.cd_total, r.cdp_surface, r.stats.cl_mean
    );
    if unsteady {
        s += &format!(
            "total (pressure + viscous) lift: C_Lrms {:.4}, C_Lmax {:.4}\n",
            r.cl_rms_total, r.cl_max_total
        );
    }
    if r.regime == "steady" {
        let or_dash = |v: Option<f64>, digits: usize| v.map_or("-".to_string(), |v| format!("{v:.digits$}"));
        s += &format!(
            "steady wake: recirculation length L/D {} behind the rear; separation at {} degrees from the front \
             stagnation point ({} from the rear)\n",
            or_dash(r.recirculation_length, 3),
            or_dash(r.separation_angle, 1),
            or_dash(r.separation_angle.map(|a| 180.0 - a), 1)
        );
    }
    s += &format!(
        "statistics over t = {:.2}..{:.2} D/U ({}; {} cycles); box {} x {} D ({} D upstream)\n",
        r.stats.t0,
        r.stats.t1,
        r.regime,
        r.stats.cycles,
        r.extent.0 + r.extent.1,
        r.extent.2,
        r.extent.0
    );
    if unsteady {
        s += &format!(
            "lift: mean of the {} cycles' peak |C_Lp| {:.3} (C_Lmax, the largest in the window, grows with the \
             number of cycles when the peaks vary)\n",
            r.stats.cycles, r.cl_peak
        );
    }
    if let (Some(d), Some(res)) = (r.damping, r.damping_residual) {
        s += &format!(
            "selective frequency damping (gain {} U/D, filter {} D/U), max |v - v_filtered| = {res:.1e} U at the end: \
             the steady solution, which need not be stable\n",
            d.gain, d.width
        );
    }
    s += &format!(
        "wall time {:.1} s, {} steps to t = {:.1} D/U, {:.3e} particle-steps/s\n",
        r.wall_time_s, r.steps, r.t_end, r.particle_steps_per_s
    );
    s += &format!("right-hand-side stages: {}\n", crate::stage_line(&r.stages));
    if let Some(t0) = r.restarted_at {
        s += &format!(
            "restarted from a checkpoint at t = {t0:.2} D/U: the history and statistics cover only the time after it\n"
        );
    }
    for w in &r.warnings {
        s += &format!("warning: {w}\n");
    }
    s
}

/// Writes `forces.csv`, `cp.csv`, `summary.json` and the figures `forces.svg` and `cp.svg`.
pub fn write_outputs(r: &CylinderReport, dir: &std::path::Path) -> std::io::Result<()> {
    let mut h = sph_io::Csv::new(&[
        "t_over_d_u",
        "cd_p",
        "cd_v",
        "cl_p",
        "cl_v",
        "cd_surface",
        "cl_surface",
        "p_inlet",
    ]);
    for s in &r.history {
        h.push(vec![
            s.t,
            s.cd_p,
            s.cd_v,
            s.cl_p,
            s.cl_v,
            s.cd_surface,
            s.cl_surface,
            s.p_ref,
        ]);
    }
    h.write(&dir.join("forces.csv"))?;
    let mut c = sph_io::Csv::new(&["theta_deg", "cp"]);
    for &(t, v) in &r.cp {
        c.push(vec![t, v]);
    }
    c.write(&dir.join("cp.csv"))?;
    forces_figure(r, &dir.join("forces.svg"))?;
    cp_figure(r, &dir.join("cp.svg"))?;
    sph_io::write_atomic(&dir.join("summary.json"), sph_io::to_json(r).as_bytes())
}

/// C_Dp(t) and C_Lp(t) (SVG), with the statistics window shaded.
pub fn forces_figure(r: &CylinderReport, path: &std::path::Path) -> std::io::Result<()> {
    use sph_io::plot::{Colour, Figure, Panel, Series};
    let panel = |label: &str, f: fn(&Sample) -> f64| {
        Panel::new("t U / D", label)
            .title(format!(
                "{} cylinder, Re = {}, D/{}: {label}",
                r.shape.name(),
                r.re,
                r.resolution
            ))
            .x_range(0.0, r.t_end.max(1e-9))
            .x_band(r.stats.t0, r.stats.t1, Colour(220, 230, 255))
            .series(Series::line(r.history.iter().map(|s| (s.t, f(s)))).colour(Colour::BLUE))
    };
    let figure = Figure::new(800, 600).panel(panel("C_Dp", |s| s.cd_p));
    figure.panel(panel("C_Lp", |s| s.cl_p)).write_svg(path)
}

/// Mean C_p(theta) against the published stagnation and base values (SVG).
pub fn cp_figure(r: &CylinderReport, path: &std::path::Path) -> std::io::Result<()> {
    use sph_io::plot::{Colour, Figure, Legend, Marker, Panel, Series};
    let lo = r.cp.iter().map(|c| c.1).fold(-1.0, f64::min) - 0.1;
    // A polygon's C_p is not folded: it runs round the whole body.
    let x_max = if r.cp.iter().any(|c| c.0 > 180.0) { 360.0 } else { 180.0 };
    let mut panel = Panel::new("theta (degrees from the front stagnation point)", "C_p")
        .title(format!("{} cylinder, Re = {}: mean C_p", r.shape.name(), r.re))
        .x_range(0.0, x_max)
        .y_range(lo, 1.5)
        .legend(Legend::MiddleRight)
        .series(
            Series::line(r.cp.iter().copied())
                .label("SPH-ALE (this code)")
                .colour(Colour::BLUE),
        );
    for (k, row) in sph_solvers::reference::body_rows(r.shape.name(), r.re)
        .iter()
        .enumerate()
    {
        let published = Series::markers([(0.0, row.cp0), (180.0, row.cp180)])
            .shape(Marker::Triangle)
            .size(7);
        panel = panel.series(published.label(row.source).colour(Colour::cycle(k + 1)));
    }
    Figure::new(640, 480).panel(panel).write_svg(path)
}
