//! The slot erosion test's table, its CSV history and its figure.

use super::SlotErosionReport;

/// The table `sph slot-erosion` prints.
pub fn table(r: &SlotErosionReport) -> String {
    let (name, a) = names(r);
    let mut s = format!(
        "{name}, Re = {} initially, {a}0/{}: {} particles ({} at the end)\n",
        r.re,
        r.resolution as f64 / 2.0,
        r.particles,
        r.particles_end
    );
    let m = &r.models;
    s += &format!(
        "models: riemann {}, limiter {}, viscosity {}, integrator {}, kernel {}, frame {}\n",
        m.riemann, m.limiter, m.viscosity, m.integrator, m.kernel, m.frame
    );
    s += &format!(
        "{} after t = {:.2} {a}0^2/nu = {:.4} t_er ({} steps, {:.1} s, {:.3e} particle-steps/s)\n",
        r.regime, r.t_end, r.t_over_erosion_time, r.steps, r.wall_time_s, r.particle_steps_per_s
    );
    s += &format!(
        "erosion time {} {a}0^2/nu, critical opening {} {a}0{}\n",
        r.erosion_time,
        r.critical_opening,
        r.analytic_stop_time.map_or(String::new(), |t| format!(
            ", the analytic solution reaches the stop at t = {t:.2}"
        ))
    );
    s += "quantity                     SPH-ALE        analytic       error\n";
    let last = r.history.last();
    if let Some(l) = last {
        s += &format!(
            "opening {a} / {a}0             {:<14.6} {:<14.6} {:+.3} %\n",
            l.opening,
            l.analytic,
            100.0 * (l.opening / l.analytic - 1.0)
        );
        s += &format!(
            "  with the flow's inertia                   {:<14.6} {:+.3} %\n",
            l.inertial,
            100.0 * (l.opening / l.inertial - 1.0)
        );
        if let Some(b) = l.reference {
            s += &format!(
                "  lubrication theory, rigid ends            {:<14.6} {:+.3} %\n",
                b,
                100.0 * (l.opening / b - 1.0)
            );
        }
    }
    s += &format!(
        "largest deviation of the opening over the run: {:.3} % (quasi-steady), {:.3} % (with inertia)\n",
        100.0 * r.opening_error,
        100.0 * r.opening_error_inertial
    );
    if let Some(e) = r.opening_error_reference {
        s += &format!(
            "  against lubrication theory with the rigid ends: {:.3} %; the sample's depths at the end {:.5} to {:.5} h0, deepest at x = {:.3} h0\n",
            100.0 * e,
            r.depth_min,
            r.depth_max,
            r.deepest_at
        );
    }
    s += &format!(
        "wall shear / force balance at the end {:.5}; eroded vs swept soil {:.2e}; mean density drift {:.2e}\n",
        r.shear_balance, r.swept_soil_error, r.mean_density_drift
    );
    s += &format!(
        "soil: eroded {:.6e}, in suspension {:.6e}, carried out {:.6e}; balance error {:.2e}\n",
        r.soil_eroded, r.soil_suspended, r.soil_outflow, r.soil_mass_error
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

/// The test's name and its opening's letter.
fn names(r: &SlotErosionReport) -> (&'static str, &'static str) {
    if r.case == "hole-erosion" {
        ("Hole erosion (periodic pipe)", "R")
    } else if r.pressure_drop > 0.0 {
        ("Slot erosion (open slot, pressure drop)", "h")
    } else {
        ("Slot erosion (periodic slot)", "h")
    }
}

/// Writes the history (`opening.csv`), the walls' depths at the end (`wall-profile.csv`), the
/// figure (`opening.svg`) and `summary.json` into `dir`.
pub fn write_outputs(r: &SlotErosionReport, dir: &std::path::Path) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    let mut c = sph_io::Csv::new(&[
        "t_h0sq_over_nu",
        "opening",
        "analytic",
        "inertial",
        "reference",
        "shear_over_balance0",
        "shear_spread",
        "eroded_soil",
        "suspended_soil",
        "outflow_soil",
        "mean_density",
    ]);
    for q in &r.history {
        c.push(vec![
            q.t,
            q.opening,
            q.analytic,
            q.inertial,
            q.reference.unwrap_or(f64::NAN),
            q.shear,
            q.shear_spread,
            q.eroded,
            q.suspended,
            q.outflow,
            q.mean_density,
        ]);
    }
    c.write(&dir.join("opening.csv"))?;
    let mut w = if r.case == "hole-erosion" {
        sph_io::Csv::new(&["x", "mean_depth", "depth_spread"])
    } else {
        sph_io::Csv::new(&["x", "lower_depth", "upper_depth"])
    };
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
    let top = r.history.iter().map(|q| q.opening.max(q.analytic)).fold(1.0, f64::max);
    let (name, a) = names(r);
    let opening = Panel::new(format!("t nu / {a}0^2"), format!("{a} / {a}0"))
        .title(format!("{name}, Re = {} initially", r.re))
        .x_range(0.0, t_end)
        .y_range(0.9, 1.05 * top)
        .series(
            Series::line(r.history.iter().map(|q| (q.t, q.opening)))
                .label("SPH-ALE")
                .colour(Colour::BLUE),
        )
        .series(
            Series::line(r.history.iter().map(|q| (q.t, q.analytic)))
                .label(format!("{a}_c + ({a}0 - {a}_c) exp(t / t_er)"))
                .colour(Colour::RED),
        )
        .legend(Legend::UpperLeft);
    let shear = Panel::new(format!("t nu / {a}0^2"), "wall shear / force balance")
        .title("force balance")
        .x_range(0.0, t_end)
        .y_range(0.9, 1.1)
        .series(
            Series::line(r.history.iter().map(|q| (q.t, q.shear / q.opening)))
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
    let profile = Panel::new(format!("x / {a}0"), format!("depth receded / {a}0"))
        .title("the walls at the end")
        .x_range(0.0, x_end.max(1e-9))
        .y_range(0.0, 1.1 * deepest)
        .series(
            Series::line(r.wall_profile.iter().map(|q| (q[0], q[1])))
                .label(if a == "R" { "mean round the pipe" } else { "lower wall" })
                .colour(Colour::BLUE),
        )
        .series(
            Series::line(r.wall_profile.iter().map(|q| (q[0], q[2])))
                .label(if a == "R" {
                    "spread round the pipe"
                } else {
                    "upper wall"
                })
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
