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
            "steady"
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
    profiles_figure(r, &dir.join("profiles.svg")).map_err(std::io::Error::other)?;
    sph_io::write_atomic(&dir.join("summary.json"), sph_io::to_json(r).as_bytes())
}

/// One panel of [`profiles_figure`]: an SPH line against Ghia's points.
struct Panel {
    caption: String,
    x: (std::ops::Range<f64>, &'static str),
    y: (std::ops::Range<f64>, &'static str),
    line: Vec<(f64, f64)>,
    points: Vec<(f64, f64)>,
    legend: plotters::chart::SeriesLabelPosition,
}

impl Panel {
    fn draw(
        self,
        area: &plotters::drawing::DrawingArea<plotters::prelude::SVGBackend<'_>, plotters::coord::Shift>,
    ) -> Result<(), String> {
        use plotters::prelude::*;
        let e = |e: &dyn std::fmt::Display| e.to_string();
        let mut chart = ChartBuilder::on(area)
            .caption(self.caption, ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(50)
            .build_cartesian_2d(self.x.0, self.y.0)
            .map_err(|x| e(&x))?;
        chart
            .configure_mesh()
            .x_desc(self.x.1)
            .y_desc(self.y.1)
            .draw()
            .map_err(|x| e(&x))?;
        chart
            .draw_series(LineSeries::new(self.line, &BLUE))
            .map_err(|x| e(&x))?
            .label("SPH-ALE (MLS interpolation)")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE));
        chart
            .draw_series(self.points.into_iter().map(|q| Circle::new(q, 4, RED.filled())))
            .map_err(|x| e(&x))?
            .label("Ghia, Ghia & Shin (1982)")
            .legend(|(x, y)| Circle::new((x + 10, y), 4, RED.filled()));
        chart
            .configure_series_labels()
            .position(self.legend)
            .background_style(WHITE)
            .border_style(BLACK)
            .draw()
            .map_err(|x| e(&x))
    }
}

/// Draws u(y) on x = 0.5 and v(x) on y = 0.5 (SPH lines) against Ghia's points (SVG, two panels).
pub fn profiles_figure(r: &CavityReport, path: &std::path::Path) -> Result<(), String> {
    use plotters::prelude::*;
    let e = |e: &dyn std::fmt::Display| e.to_string();
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1000, 480)).into_drawing_area();
        root.fill(&WHITE).map_err(|x| e(&x))?;
        let (left, right) = root.split_horizontally(500);
        let finite = |v: f64| v.is_finite();
        // u(y): u across, y up.
        Panel {
            caption: format!("cavity, Re = {}, N = {}: u on x = 0.5", r.re, r.resolution),
            x: (-0.6..1.05, "u / U"),
            y: (0.0..1.0, "y / L"),
            line: r.u_line.iter().filter(|q| finite(q[1])).map(|q| (q[1], q[0])).collect(),
            points: r
                .u_profile
                .iter()
                .filter(|q| finite(q.ghia))
                .map(|q| (q.ghia, q.at))
                .collect(),
            legend: SeriesLabelPosition::LowerRight,
        }
        .draw(&left)?;
        // v(x): x across, v up.
        Panel {
            caption: format!("cavity, Re = {}, N = {}: v on y = 0.5", r.re, r.resolution),
            x: (0.0..1.0, "x / L"),
            y: (-0.6..0.45, "v / U"),
            line: r.v_line.iter().filter(|q| finite(q[1])).map(|q| (q[0], q[1])).collect(),
            points: r
                .v_profile
                .iter()
                .filter(|q| finite(q.ghia))
                .map(|q| (q.at, q.ghia))
                .collect(),
            legend: SeriesLabelPosition::LowerLeft,
        }
        .draw(&right)?;
        root.present().map_err(|x| e(&x))?;
    }
    sph_io::write_atomic(path, svg.as_bytes()).map_err(|x| e(&x))
}
