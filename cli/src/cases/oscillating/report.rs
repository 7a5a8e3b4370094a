//! The oscillating cylinder's coefficients per period, its table, CSV file and figure.

use super::stokes::stokes_coefficients;
use super::{Oscillating, PhaseProfile};
use serde::Serialize;
use sph_solvers::reference::oscillating_cylinder as dutsch;
use sph_solvers::ModelNames;
use std::f64::consts::PI;

/// The Fourier-averaged coefficients of one period of the oscillation.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Period {
    /// Which period, from 1.
    pub index: usize,
    /// Drag coefficient `(3/8) int C_F cos(theta) dtheta`.
    pub cd: f64,
    /// Added-mass (inertia) coefficient `-(KC / pi^3) int C_F sin(theta) dtheta`.
    pub ci: f64,
    /// Largest `|C_F|` over the period.
    pub cf_max: f64,
}

/// What the oscillating cylinder measured (lengths in D, speeds in U_m, times in D/U_m, force
/// coefficients over `1/2 rho U_m^2 D`).
#[derive(Clone, Debug, Serialize)]
pub struct OscillatingReport {
    /// Always `"oscillating"`.
    pub case: &'static str,
    /// Reynolds number on the largest speed.
    pub re: f64,
    /// Keulegan-Carpenter number.
    pub kc: f64,
    /// Stokes number `Re / KC`.
    pub beta: f64,
    /// Particles per D next to the body.
    pub resolution: usize,
    /// Fluid particles.
    pub particles: usize,
    /// Fluid particles per refinement level, finest first.
    pub per_level: Vec<usize>,
    /// Side of the periodic box after rounding, in D.
    pub side: f64,
    /// Time steps.
    pub steps: u64,
    /// Wall time of the time loop (s).
    pub wall_time_s: f64,
    /// Particle-steps per second of wall time.
    pub particle_steps_per_s: f64,
    /// Simulated time, in D/U_m.
    pub t_end: f64,
    /// `complete` (every period run), `stopped` (by `--max-steps`) or `interrupted`.
    pub regime: &'static str,
    /// The coefficients of each complete period.
    pub periods: Vec<Period>,
    /// Drag coefficient of the last complete period (`None` before one is complete).
    pub cd: Option<f64>,
    /// Added-mass coefficient of the last complete period.
    pub ci: Option<f64>,
    /// Stokes's drag coefficient at this KC and Stokes number (exact as KC -> 0).
    pub stokes_cd: f64,
    /// Stokes's added-mass coefficient.
    pub stokes_ci: f64,
    /// Dütsch et al.'s Morison coefficients `[C_d, C_i]`, at their Re = 100, KC = 5 only.
    pub dutsch: Option<[f64; 2]>,
    /// `cd / C_d - 1` against Dütsch et al.'s.
    pub cd_error: Option<f64>,
    /// `ci / C_i - 1` against Dütsch et al.'s.
    pub ci_error: Option<f64>,
    /// What `force_max_error` compares with: `"morison-dutsch"` (the Morison force with
    /// Dütsch et al.'s coefficients, at their parameters) or `"stokes"` (Stokes's solution).
    pub force_reference: &'static str,
    /// Largest deviation of the in-line force over the last period from the reference's,
    /// relative to the reference's amplitude.
    pub force_max_error: Option<f64>,
    /// The same against Stokes's solution (whatever the parameters; it holds for KC << 1).
    pub stokes_force_max_error: Option<f64>,
    /// Largest `|rho / rho0 - 1|` at the end.
    pub density_variation: f64,
    /// Sound speed, in U_m.
    pub c0: f64,
    /// The models used, by name.
    pub models: ModelNames,
    /// The acoustic CFL number used.
    pub cfl: f64,
    /// The phases (degrees) at which the velocity profiles of the last period were taken
    /// (`profiles.csv`; empty when the run stopped before them).
    pub profile_phases: Vec<f64>,
    /// `(t, C_Fx pressure, C_Fx viscous, C_Fy)` every few steps.
    #[serde(skip)]
    pub history: Vec<[f64; 4]>,
    /// The velocity profiles of the last period.
    #[serde(skip)]
    pub profiles: Vec<PhaseProfile>,
}

/// The facts of a run that the report takes as they are.
pub(super) struct RunFacts {
    pub particles: usize,
    pub per_level: Vec<usize>,
    pub side: f64,
    pub steps: u64,
    pub wall_time_s: f64,
    pub particle_steps_per_s: f64,
    pub t_end: f64,
    pub interrupted: bool,
    pub density_variation: f64,
    pub models: ModelNames,
    pub cfl: f64,
    pub c0: f64,
}

/// Whether the run is at Dütsch et al.'s parameters (to a part in a million).
fn at_dutsch(p: &Oscillating) -> bool {
    (p.re / dutsch::RE - 1.0).abs() < 1e-6 && (p.kc / dutsch::KC - 1.0).abs() < 1e-6
}

/// The in-line force coefficient of the Morison equation with `(cd, ci)` at phase `theta`,
/// for the body's velocity `-cos(theta)`: `-cd |u| u - ci (pi^2 / KC) sin(theta)`.
pub fn morison(cd: f64, ci: f64, kc: f64, theta: f64) -> f64 {
    let u = -theta.cos();
    -cd * u.abs() * u - ci * PI * PI / kc * theta.sin()
}

/// Stokes's in-line force coefficient at phase `theta`: `-ca (pi^2 / KC) sin(theta) +
/// (8 / (3 pi)) cd cos(theta)`, linear in the velocity.
pub fn stokes_force(cd: f64, ca: f64, kc: f64, theta: f64) -> f64 {
    -ca * PI * PI / kc * theta.sin() + 8.0 / (3.0 * PI) * cd * theta.cos()
}

/// The samples `(theta - 2 pi k, C_F)` of period `k` (from 0), with the ends interpolated.
fn period_samples(history: &[[f64; 4]], omega: f64, k: usize) -> Option<Vec<(f64, f64)>> {
    let (t0, t1) = (2.0 * PI * k as f64 / omega, 2.0 * PI * (k + 1) as f64 / omega);
    let cf = |h: &[f64; 4]| h[1] + h[2];
    let at = |t: f64| {
        // A period's end computed as 2 pi k / w may lie an ulp past the final sample.
        let t = match history.last() {
            Some(h) if t > h[0] && t - h[0] <= 1e-9 * t => h[0],
            _ => t,
        };
        let j = history.partition_point(|h| h[0] < t);
        if j >= history.len() || (j == 0 && history[0][0] > t) {
            return None;
        }
        if j == 0 {
            return Some(cf(&history[0]));
        }
        let (a, b) = (&history[j - 1], &history[j]);
        let w = (t - a[0]) / (b[0] - a[0]);
        Some(cf(a) + w * (cf(b) - cf(a)))
    };
    let (c0, c1) = (at(t0)?, at(t1)?);
    let mut s = vec![(0.0, c0)];
    s.extend(
        history
            .iter()
            .filter(|h| h[0] > t0 && h[0] < t1)
            .map(|h| (omega * h[0] - 2.0 * PI * k as f64, cf(h))),
    );
    s.push((2.0 * PI, c1));
    Some(s)
}

/// The Fourier-averaged coefficients of one period's samples (trapezoidal rule in `theta`).
fn coefficients(s: &[(f64, f64)], kc: f64, index: usize) -> Period {
    let (mut cos, mut sin) = (0.0, 0.0);
    for w in s.windows(2) {
        let ((a, fa), (b, fb)) = (w[0], w[1]);
        cos += 0.5 * (b - a) * (fa * a.cos() + fb * b.cos());
        sin += 0.5 * (b - a) * (fa * a.sin() + fb * b.sin());
    }
    Period {
        index,
        cd: 3.0 / 8.0 * cos,
        ci: -kc / PI.powi(3) * sin,
        cf_max: s.iter().map(|q| q.1.abs()).fold(0.0, f64::max),
    }
}

/// Largest `|C_F - reference|` over the samples relative to the reference's amplitude.
fn max_error(s: &[(f64, f64)], reference: impl Fn(f64) -> f64) -> f64 {
    let amplitude = (0..720)
        .map(|j| reference(j as f64 * PI / 360.0).abs())
        .fold(0.0, f64::max);
    s.iter().map(|&(th, f)| (f - reference(th)).abs()).fold(0.0, f64::max) / amplitude.max(1e-300)
}

/// The report of a run from its facts and force history.
pub(super) fn assemble(
    p: &Oscillating,
    f: RunFacts,
    history: Vec<[f64; 4]>,
    profiles: Vec<PhaseProfile>,
) -> OscillatingReport {
    let mut profile_phases: Vec<f64> = profiles.iter().map(|q| q.phase_deg).collect();
    profile_phases.dedup();
    let omega = p.omega();
    let complete = (f.t_end * omega / (2.0 * PI) + 1e-9).floor() as usize;
    // After a restart the history starts at the restart: the periods before it are left out.
    let samples: Vec<(usize, Vec<(f64, f64)>)> = (0..complete)
        .filter_map(|k| period_samples(&history, omega, k).map(|s| (k, s)))
        .collect();
    let periods: Vec<Period> = samples.iter().map(|(k, s)| coefficients(s, p.kc, k + 1)).collect();
    let samples: Vec<Vec<(f64, f64)>> = samples.into_iter().map(|(_, s)| s).collect();
    let (stokes_ci, stokes_cd) = stokes_coefficients(p.kc, p.beta());
    let dutsch = at_dutsch(p).then_some([dutsch::CD, dutsch::CI]);
    let last = periods.last();
    let stokes = |th: f64| stokes_force(stokes_cd, stokes_ci, p.kc, th);
    let stokes_force_max_error = samples.last().map(|s| max_error(s, stokes));
    let (force_reference, force_max_error) = match dutsch {
        Some([cd, ci]) => (
            "morison-dutsch",
            samples.last().map(|s| max_error(s, |th| morison(cd, ci, p.kc, th))),
        ),
        None => ("stokes", stokes_force_max_error),
    };
    OscillatingReport {
        case: "oscillating",
        re: p.re,
        kc: p.kc,
        beta: p.beta(),
        resolution: p.resolution,
        particles: f.particles,
        per_level: f.per_level,
        side: f.side,
        steps: f.steps,
        wall_time_s: f.wall_time_s,
        particle_steps_per_s: f.particle_steps_per_s,
        t_end: f.t_end,
        regime: if f.interrupted {
            "interrupted"
        } else if complete < p.periods {
            "stopped"
        } else {
            "complete"
        },
        cd: last.map(|q| q.cd),
        ci: last.map(|q| q.ci),
        cd_error: dutsch.zip(last).map(|(d, q)| q.cd / d[0] - 1.0),
        ci_error: dutsch.zip(last).map(|(d, q)| q.ci / d[1] - 1.0),
        periods,
        stokes_cd,
        stokes_ci,
        dutsch,
        force_reference,
        force_max_error,
        stokes_force_max_error,
        density_variation: f.density_variation,
        c0: f.c0,
        models: f.models,
        cfl: f.cfl,
        profile_phases,
        history,
        profiles,
    }
}

/// The table `sph oscillating` prints.
pub fn table(r: &OscillatingReport) -> String {
    let mut s = format!(
        "Oscillating cylinder, Re = {} (on U_m), KC = {}, beta = {:.3}: D/{}, {} particles {:?} in a periodic box \
         of {} D\n",
        r.re, r.kc, r.beta, r.resolution, r.particles, r.per_level, r.side
    );
    let m = &r.models;
    s += &format!(
        "models: riemann {}, limiter {}, viscosity {}, integrator {}, kernel {}; c0 = {:.2} U_m\n",
        m.riemann, m.limiter, m.viscosity, m.integrator, m.kernel, r.c0
    );
    s += &format!(
        "{} after t = {:.3} D/U_m ({} steps, {:.1} s, {:.3e} particle-steps/s); density within {:.2} %\n",
        r.regime,
        r.t_end,
        r.steps,
        r.wall_time_s,
        r.particle_steps_per_s,
        100.0 * r.density_variation
    );
    s += "period   C_d      C_i      max |C_F|\n";
    for q in &r.periods {
        s += &format!("{:>6}   {:.4}   {:.4}   {:.4}\n", q.index, q.cd, q.ci, q.cf_max);
    }
    s += &format!(
        "Stokes (KC -> 0): C_d {:.4}, C_i {:.4}; the last period's force within {} of it\n",
        r.stokes_cd,
        r.stokes_ci,
        percent(r.stokes_force_max_error)
    );
    if let Some([cd, ci]) = r.dutsch {
        s += &format!(
            "Dütsch et al. 1998 (Morison fit): C_d {cd}, C_i {ci}; here {} and {}; the last period's force within {} \
             of their Morison force\n",
            percent_signed(r.cd_error),
            percent_signed(r.ci_error),
            percent(r.force_max_error)
        );
    }
    s
}

fn percent(e: Option<f64>) -> String {
    e.map_or("-".into(), |e| format!("{:.2} %", 100.0 * e))
}

fn percent_signed(e: Option<f64>) -> String {
    e.map_or("-".into(), |e| format!("{:+.2} %", 100.0 * e))
}

/// Writes the force history (`force.csv`), the figure (`force.svg`) and `summary.json` into
/// `dir`.
pub fn write_outputs(r: &OscillatingReport, dir: &std::path::Path) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    let omega = 2.0 * PI / r.kc;
    let mut c = sph_io::Csv::new(&[
        "t_d_over_u",
        "phase_deg",
        "cf_pressure",
        "cf_viscous",
        "cf",
        "cf_y",
        "cf_stokes",
    ]);
    for h in &r.history {
        let th = omega * h[0];
        c.push(vec![
            h[0],
            (th.to_degrees()) % 360.0,
            h[1],
            h[2],
            h[1] + h[2],
            h[3],
            stokes_force(r.stokes_cd, r.stokes_ci, r.kc, th),
        ]);
    }
    c.write(&dir.join("force.csv"))?;
    figure(r, &dir.join("force.svg"))?;
    if !r.profiles.is_empty() {
        let mut c = sph_io::Csv::new(&["target_phase_deg", "phase_deg", "x_d", "y_d", "u_over_um", "v_over_um"]);
        for q in &r.profiles {
            for k in 0..q.y.len() {
                c.push(vec![q.target_deg, q.phase_deg, q.station, q.y[k], q.u[k], q.v[k]]);
            }
        }
        c.write(&dir.join("profiles.csv"))?;
        profiles_figure(r, &dir.join("profiles.svg"))?;
    }
    sph_io::write_atomic(&dir.join("summary.json"), sph_io::to_json(r).as_bytes())
}

/// The velocity profiles of the last period: `u` and `v` against the height at each station,
/// a row of two panels per phase.
pub fn profiles_figure(r: &OscillatingReport, path: &std::path::Path) -> std::io::Result<()> {
    use sph_io::plot::{Colour, Figure, Layout, Legend, Panel, Series};
    let colours = [Colour::BLUE, Colour::RED, Colour::GREEN, Colour::ORANGE];
    let mut fig = Figure::new(1000, 420 * super::PROFILE_PHASES.len() as u32).layout(Layout::Grid { columns: 2 });
    for target in super::PROFILE_PHASES {
        let at: Vec<&PhaseProfile> = r.profiles.iter().filter(|q| q.target_deg == target).collect();
        let Some(first) = at.first() else { continue };
        for (name, pick) in [("u", 0usize), ("v", 1)] {
            let mut panel = Panel::new(format!("{name} / U_m"), "y / D")
                .title(format!("phase {:.1}° (for {target}°)", first.phase_deg))
                .x_range(-1.5, 1.5)
                .y_range(-1.5, 1.5)
                .legend(Legend::LowerRight);
            for (q, colour) in at.iter().zip(colours) {
                let f = if pick == 0 { &q.u } else { &q.v };
                panel = panel.series(
                    Series::line(f.iter().zip(&q.y).map(|(a, y)| (*a, *y)))
                        .label(format!("x = {} D", q.station))
                        .colour(colour),
                );
            }
            fig = fig.panel(panel);
        }
    }
    fig.write_svg(path)
}

/// The in-line force over the last complete period against phase, with Stokes's and (at their
/// parameters) Dütsch et al.'s Morison force; and the whole history.
pub fn figure(r: &OscillatingReport, path: &std::path::Path) -> std::io::Result<()> {
    use sph_io::plot::{Colour, Figure, Layout, Legend, Panel, Series};
    let omega = 2.0 * PI / r.kc;
    let k = r.periods.last().map_or(0, |q| q.index - 1);
    let (t0, t1) = (2.0 * PI * k as f64 / omega, 2.0 * PI * (k + 1) as f64 / omega);
    let last: Vec<(f64, f64)> = r
        .history
        .iter()
        .filter(|h| h[0] >= t0 && h[0] <= t1)
        .map(|h| ((omega * h[0]).to_degrees() - 360.0 * k as f64, h[1] + h[2]))
        .collect();
    fn curve(f: impl Fn(f64) -> f64) -> Vec<(f64, f64)> {
        (0..=360).map(|d| (d as f64, f((d as f64).to_radians()))).collect()
    }
    let span = r.history.iter().map(|h| (h[1] + h[2]).abs()).fold(1e-3, f64::max) * 1.15;
    let mut phase = Panel::new("phase w t (degrees)", "in-line force F / (1/2 rho U_m^2 D)")
        .title(format!(
            "oscillating cylinder, Re = {}, KC = {}, D/{}",
            r.re, r.kc, r.resolution
        ))
        .x_range(0.0, 360.0)
        .y_range(-span, span)
        .series(Series::line(last).label("SPH-ALE, last period").colour(Colour::BLUE))
        .series(
            Series::line(curve(|th| stokes_force(r.stokes_cd, r.stokes_ci, r.kc, th)))
                .label("Stokes (KC -> 0)")
                .colour(Colour::GREEN),
        )
        .legend(Legend::LowerRight);
    if let Some([cd, ci]) = r.dutsch {
        phase = phase.series(
            Series::line(curve(|th| morison(cd, ci, r.kc, th)))
                .label("Morison, Dütsch et al. 1998")
                .colour(Colour::RED),
        );
    }
    let history = Panel::new("t U_m / D", "F / (1/2 rho U_m^2 D)")
        .title("in-line force history")
        .x_range(0.0, r.t_end.max(1e-9))
        .y_range(-span, span)
        .series(Series::line(r.history.iter().map(|h| (h[0], h[1] + h[2]))).colour(Colour::BLUE));
    Figure::new(1000, 480)
        .layout(Layout::SideBySide)
        .panel(phase)
        .panel(history)
        .write_svg(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A history of `periods` periods sampled `per` times each from the force `cf(theta)`.
    fn history(kc: f64, periods: usize, per: usize, cf: impl Fn(f64) -> f64) -> Vec<[f64; 4]> {
        let omega = 2.0 * PI / kc;
        (0..=periods * per)
            .map(|j| {
                let t = j as f64 * 2.0 * PI / (omega * per as f64);
                [t, 0.75 * cf(omega * t), 0.25 * cf(omega * t), 0.0]
            })
            .collect()
    }

    #[test]
    fn the_fourier_averages_give_back_the_morison_and_stokes_coefficients() {
        let kc = 5.0;
        let h = history(kc, 2, 400, |th| morison(2.09, 1.45, kc, th));
        for k in 0..2 {
            let q = coefficients(&period_samples(&h, 2.0 * PI / kc, k).unwrap(), kc, k + 1);
            assert!((q.cd - 2.09).abs() < 1e-4 && (q.ci - 1.45).abs() < 1e-4, "{q:?}");
        }
        let h = history(kc, 1, 400, |th| stokes_force(1.3, 1.5, kc, th));
        let q = coefficients(&period_samples(&h, 2.0 * PI / kc, 0).unwrap(), kc, 1);
        assert!((q.cd - 1.3).abs() < 1e-4 && (q.ci - 1.5).abs() < 1e-4, "{q:?}");
        // The force is its own reference; a force of the wrong sign is off by twice its size.
        let s = period_samples(&h, 2.0 * PI / kc, 0).unwrap();
        assert!(max_error(&s, |th| stokes_force(1.3, 1.5, kc, th)) < 1e-12);
        assert!((max_error(&s, |th| -stokes_force(1.3, 1.5, kc, th)) - 2.0).abs() < 1e-3);
    }

    #[test]
    fn a_period_the_history_does_not_cover_has_no_coefficients() {
        let kc = 2.0;
        let h = history(kc, 1, 50, |th| th.sin());
        assert!(period_samples(&h, 2.0 * PI / kc, 0).is_some());
        assert!(period_samples(&h, 2.0 * PI / kc, 1).is_none());
        assert!(period_samples(&h[10..], 2.0 * PI / kc, 0).is_none());
    }
}
