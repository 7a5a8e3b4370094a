//! The slot erosion test's table, its CSV history and its figure.

use super::SlotErosionReport;

/// The table `sph slot-erosion` prints.
pub fn table(r: &SlotErosionReport) -> String {
    let mut s = format!(
        "Slot erosion (periodic slot), Re = {} initially, h0/{}: {} particles\n",
        r.re,
        r.resolution / 2,
        r.particles
    );
    let m = &r.models;
    s += &format!(
        "models: riemann {}, limiter {}, viscosity {}, integrator {}, kernel {}, frame {}\n",
        m.riemann, m.limiter, m.viscosity, m.integrator, m.kernel, m.frame
    );
    s += &format!(
        "{} after t = {:.2} h0^2/nu = {:.4} t_er ({} steps, {:.1} s, {:.3e} particle-steps/s)\n",
        r.regime, r.t_end, r.t_over_erosion_time, r.steps, r.wall_time_s, r.particle_steps_per_s
    );
    s += &format!(
        "erosion time {} h0^2/nu, critical half-height {} h0{}\n",
        r.erosion_time,
        r.critical_half_height,
        r.analytic_stop_time.map_or(String::new(), |t| format!(
            ", the analytic solution reaches the stop at t = {t:.2}"
        ))
    );
    s += "quantity                     SPH-ALE        analytic       error\n";
    let last = r.history.last();
    if let Some(l) = last {
        s += &format!(
            "half-height h / h0           {:<14.6} {:<14.6} {:+.3} %\n",
            l.half_height,
            l.analytic,
            100.0 * (l.half_height / l.analytic - 1.0)
        );
        s += &format!(
            "  with the flow's inertia                   {:<14.6} {:+.3} %\n",
            l.inertial,
            100.0 * (l.half_height / l.inertial - 1.0)
        );
    }
    s += &format!(
        "largest deviation of h over the run: {:.3} % (quasi-steady), {:.3} % (with inertia)\n",
        100.0 * r.opening_error,
        100.0 * r.opening_error_inertial
    );
    s += &format!(
        "wall shear / (G h) at the end {:.5}; soil balance (suspended vs eroded) {:.2e}; mean density drift {:.2e}\n",
        r.shear_balance, r.soil_mass_error, r.mean_density_drift
    );
    if let (Some(weak), Some(rest)) = (r.weak_layer_depth, r.depth_elsewhere) {
        s += &format!(
            "weak layer: the lower wall has receded {weak:.5} h0 there and {rest:.5} h0 elsewhere \
             (the uniform solution is for a slot without it)\n"
        );
    }
    s += &format!(
        "densities within {:.2} %; largest particle volume {:.3} times the initial\n",
        100.0 * r.density_variation,
        r.volume_growth
    );
    s
}

/// Writes the history (`opening.csv`), the walls' depths at the end (`wall-profile.csv`), the
/// figure (`opening.svg`) and `summary.json` into `dir`.
pub fn write_outputs(r: &SlotErosionReport, dir: &std::path::Path) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    let mut c = sph_io::Csv::new(&[
        "t_h0sq_over_nu",
        "half_height_h0",
        "analytic_h0",
        "inertial_h0",
        "shear_over_g_h0",
        "shear_spread",
        "eroded_soil",
        "suspended_soil",
        "mean_density",
    ]);
    for q in &r.history {
        c.push(vec![
            q.t,
            q.half_height,
            q.analytic,
            q.inertial,
            q.shear,
            q.shear_spread,
            q.eroded,
            q.suspended,
            q.mean_density,
        ]);
    }
    c.write(&dir.join("opening.csv"))?;
    let mut w = sph_io::Csv::new(&["x_h0", "lower_depth_h0", "upper_depth_h0"]);
    for row in &r.wall_profile {
        w.push(row.to_vec());
    }
    w.write(&dir.join("wall-profile.csv"))?;
    figure(r, &dir.join("opening.svg"))?;
    sph_io::write_atomic(&dir.join("summary.json"), sph_io::to_json(r).as_bytes())
}

/// The half-height against time with the analytic solution, the wall shear against the force
/// balance, and the walls' depths along the slot at the end.
pub fn figure(r: &SlotErosionReport, path: &std::path::Path) -> std::io::Result<()> {
    use sph_io::plot::{Colour, Figure, Layout, Legend, Panel, Series};
    let t_end = r.history.last().map_or(1.0, |q| q.t).max(1e-9);
    let top = r
        .history
        .iter()
        .map(|q| q.half_height.max(q.analytic))
        .fold(1.0, f64::max);
    let opening = Panel::new("t nu / h0^2", "half-height / h0")
        .title(format!(
            "slot erosion, Re = {} initially, h0/{}",
            r.re,
            r.resolution / 2
        ))
        .x_range(0.0, t_end)
        .y_range(0.9, 1.05 * top)
        .series(
            Series::line(r.history.iter().map(|q| (q.t, q.half_height)))
                .label("SPH-ALE")
                .colour(Colour::BLUE),
        )
        .series(
            Series::line(r.history.iter().map(|q| (q.t, q.analytic)))
                .label("h_c + (h0 - h_c) exp(t / t_er)")
                .colour(Colour::RED),
        )
        .legend(Legend::UpperLeft);
    let shear = Panel::new("t nu / h0^2", "wall shear / (G h)")
        .title("force balance")
        .x_range(0.0, t_end)
        .y_range(0.9, 1.1)
        .series(
            Series::line(r.history.iter().map(|q| (q.t, q.shear / q.half_height)))
                .label("SPH-ALE, mean over the walls")
                .colour(Colour::BLUE),
        )
        .series(
            Series::line([(0.0, 1.0), (t_end, 1.0)])
                .label("quasi-steady")
                .colour(Colour::RED),
        )
        .legend(Legend::LowerRight);
    let x_end = r.wall_profile.last().map_or(1.0, |q| q[0]) + r.wall_profile.first().map_or(0.0, |q| q[0]);
    let deepest = r.wall_profile.iter().map(|q| q[1].max(q[2])).fold(1e-3, f64::max);
    let profile = Panel::new("x / h0", "depth receded / h0")
        .title("the walls at the end")
        .x_range(0.0, x_end.max(1e-9))
        .y_range(0.0, 1.1 * deepest)
        .series(
            Series::line(r.wall_profile.iter().map(|q| (q[0], q[1])))
                .label("lower wall")
                .colour(Colour::BLUE),
        )
        .series(
            Series::line(r.wall_profile.iter().map(|q| (q[0], q[2])))
                .label("upper wall")
                .colour(Colour::GREEN),
        )
        .legend(Legend::LowerRight);
    Figure::new(1500, 480)
        .layout(Layout::SideBySide)
        .panel(opening)
        .panel(shear)
        .panel(profile)
        .write_svg(path)
}
