//! The cavity's comparison table against Ghia et al. (1982), its CSV files and its figure.

use super::{CavityReport, ProfilePoint};

/// The comparison table: the two centreline profiles point by point, their largest
/// deviations, and the primary vortex against Ghia's.
pub fn table(r: &CavityReport) -> String {
    let mut s = String::new();
    s += &format!(
        "Lid-driven cavity, Re = {}, {}x{} particles ({} frame), {} wall elements\n",
        r.re, r.resolution, r.resolution, r.frame, r.wall_elements
    );
    let m = &r.models;
    s += &format!(
        "models: riemann {}, limiter {}, viscosity {}, integrator {}, kernel {}, {}\n",
        m.riemann, m.limiter, m.viscosity, m.integrator, m.kernel, m.real
    );
    if let Some(a) = &m.ale {
        let band = a.band.map_or("none".to_string(), |[f, b]| format!("{f} to {b} R"));
        s += &format!(
            "ALE frame: shift {} h U, exchange {}, wall band {band}, closure {} ({} iterations), wall sweep {}\n",
            a.shift_coefficient, a.shift_exchange, a.closure, a.closure_iterations, a.wall_sweep
        );
    }
    let ghia = r.ghia_vortex.is_some();
    if !ghia {
        s += "no table of Ghia et al. (1982) at this Re (they give 100, 400 and 1000 here): profiles only\n";
    }
    let rows = |s: &mut String, name: &str, coord: &str, pts: &[ProfilePoint]| {
        *s += &format!("{name}\n{coord:>8} {:>10} {:>10} {:>9}\n", "SPH", "Ghia", "diff");
        for q in pts {
            let note = if q.compared || !ghia {
                ""
            } else if q.at <= 0.0 || q.at >= 1.0 {
                "  (wall)"
            } else {
                "  (misprint in the table: not compared)"
            };
            *s += &format!(
                "{:>8.4} {:>10.5} {:>10.5} {:>9.5}{note}\n",
                q.at,
                q.sph,
                q.ghia,
                q.sph - q.ghia
            );
        }
    };
    rows(&mut s, "u/U on the vertical centreline x = 0.5", "y", &r.u_profile);
    rows(&mut s, "v/U on the horizontal centreline y = 0.5", "x", &r.v_profile);
    let pct = |e: Option<f64>| e.map_or("-".to_string(), |e| format!("{:.2} % of U", 100.0 * e));
    if let Some([a, b]) = r.averaged_over {
        s += &format!(
            "profiles and vortex of the mean flow over t = {a:.2} to {b:.2} L/U (change of the means from the \
             window before: {})\n",
            r.mean_change.map_or("-".to_string(), |c| format!("{:.2e}", c))
        );
    }
    s += &format!(
        "largest deviation from Ghia: u {}, v {} (interior points; first-order MLS interpolation)\n",
        pct(r.u_max_error),
        pct(r.v_max_error)
    );
    s += &format!(
        "primary vortex: ({:.4}, {:.4}), psi = {:.6}",
        r.vortex_x, r.vortex_y, r.psi_min
    );
    if let (Some((gx, gy, gpsi)), Some(d), Some(e)) = (r.ghia_vortex, r.vortex_distance, r.psi_error) {
        s += &format!(
            "; Ghia ({gx:.4}, {gy:.4}), psi = {gpsi:.6}: {d:.4} L away, psi off by {:.2} %",
            100.0 * e
        );
    }
    s += "\n";
    s += &format!(
        "checks: psi left at the lid {:.2e} U L, density variation {:.3} %, largest speed {:.3} U, \
         pressure near the lid corners {:.3} rho U^2\n",
        r.psi_lid,
        100.0 * r.density_variation,
        r.max_speed,
        r.corner_pressure
    );
    s += &format!(
        "wall time {:.1} s, {} particles, {} steps, t = {:.2} L/U ({}), {:.3e} particle-steps/s, \
         {} neighbour searches in {} evaluations\n",
        r.wall_time_s,
        r.particles,
        r.steps,
        r.t_end,
        if r.steady {
            r.regime
        } else {
            "not steady: raise --t-max"
        },
        r.particle_steps_per_s,
        r.neighbour_searches,
        r.evaluations
    );
    s += &format!("right-hand-side stages: {}\n", crate::stage_line(&r.stages));
    s
}

/// Writes the two profiles (`u_profile.csv`, `v_profile.csv`), the monitor history
/// (`monitors.csv`), the figure (`profiles.svg`) and `summary.json` into `dir`.
pub fn write_outputs(r: &CavityReport, dir: &std::path::Path) -> std::io::Result<()> {
    for (name, coord, pts) in [("u_profile", "y", &r.u_profile), ("v_profile", "x", &r.v_profile)] {
        let value = if name == "u_profile" { "u_over_u" } else { "v_over_u" };
        let mut c = sph_io::Csv::new(&[coord, value, "ghia", "compared"]);
        for q in pts.iter() {
            c.push(vec![q.at, q.sph, q.ghia, if q.compared { 1.0 } else { 0.0 }]);
        }
        c.write(&dir.join(format!("{name}.csv")))?;
    }
    let mut h = sph_io::Csv::new(&["t_over_l_u", "kinetic_energy", "psi_min", "lid_speed_over_u"]);
    for row in &r.history {
        h.push(row.to_vec());
    }
    h.write(&dir.join("monitors.csv"))?;
    profiles_figure(r, &dir.join("profiles.svg"))?;
    sph_io::write_atomic(&dir.join("summary.json"), sph_io::to_json(r).as_bytes())
}

/// Draws u(y) on x = 0.5 and v(x) on y = 0.5 (SPH lines) against Ghia's points (SVG, two panels).
pub fn profiles_figure(r: &CavityReport, path: &std::path::Path) -> std::io::Result<()> {
    use sph_io::plot::{Colour, Figure, Layout, Legend, Panel, Series};
    let panel = |on: &str, x: (&str, f64, f64), y: (&str, f64, f64), sph: Vec<_>, ghia: Vec<_>| {
        Panel::new(x.0, y.0)
            .title(format!("cavity, Re = {}, N = {}: {on}", r.re, r.resolution))
            .x_range(x.1, x.2)
            .y_range(y.1, y.2)
            .series(
                Series::line(sph)
                    .label("SPH-ALE (MLS interpolation)")
                    .colour(Colour::BLUE),
            )
            .series(
                Series::markers(ghia)
                    .size(4)
                    .label("Ghia, Ghia & Shin (1982)")
                    .colour(Colour::RED),
            )
    };
    // u(y): u across, y up.
    let u_sph = r.u_line.iter().map(|q| (q[1], q[0])).collect();
    let u_ghia = r.u_profile.iter().map(|q| (q.ghia, q.at)).collect();
    let u = panel(
        "u on x = 0.5",
        ("u / U", -0.6, 1.05),
        ("y / L", 0.0, 1.0),
        u_sph,
        u_ghia,
    );
    // v(x): x across, v up.
    let v_sph = r.v_line.iter().map(|q| (q[0], q[1])).collect();
    let v_ghia = r.v_profile.iter().map(|q| (q.at, q.ghia)).collect();
    let v = panel(
        "v on y = 0.5",
        ("x / L", 0.0, 1.0),
        ("v / U", -0.6, 0.45),
        v_sph,
        v_ghia,
    );
    let figure = Figure::new(1000, 480)
        .layout(Layout::SideBySide)
        .panel(u.legend(Legend::LowerRight));
    figure.panel(v.legend(Legend::LowerLeft)).write_svg(path)
}
