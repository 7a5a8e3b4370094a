//! The lid-driven cavity at Re = 100 on a coarse lattice against Ghia, Ghia & Shin (1982):
//! bands that a wrong sign, a wrong lid speed or a viscosity off by a factor two would leave.

use cli::cases::cavity::{self, Cavity};
use cli::models::ModelChoice;

#[test]
fn a_coarse_cavity_at_re_100_is_steady_and_near_ghia() {
    // 16 x 16 particles, about a second. Measured when the case was written: u 3.0 %, v 4.4 %
    // of U, vortex (0.593, 0.739), psi_min -0.0893 (Ghia: (0.6172, 0.7344), -0.103423); the
    // bands below are those values with a margin, and the Re = 400 table's vortex (0.5547,
    // 0.6055) already lies outside the box.
    let case = Cavity {
        resolution: 16,
        ..Cavity::default()
    };
    let r = cavity::run(&case, &ModelChoice::default()).unwrap();
    assert!(r.steady && r.t_end < 40.0, "not steady by t = {}", r.t_end);
    // Steady to the tolerance of a single step: the figures are of the last step.
    assert_eq!((r.regime, r.averaged_over), ("steady", None));
    let (u, v) = (r.u_max_error.unwrap(), r.v_max_error.unwrap());
    assert!(u < 0.045, "u deviates by {u}");
    assert!(v < 0.065, "v deviates by {v}");
    assert!(
        (0.57..0.65).contains(&r.vortex_x) && (0.70..0.78).contains(&r.vortex_y),
        "vortex at ({}, {})",
        r.vortex_x,
        r.vortex_y
    );
    assert!((-0.115..-0.08).contains(&r.psi_min), "psi_min {}", r.psi_min);
    // Nothing blows up at the lid's corners; the flow stays weakly compressible.
    assert!(
        r.max_speed < 1.0 && r.corner_pressure < 2.0,
        "{} {}",
        r.max_speed,
        r.corner_pressure
    );
    assert!(r.density_variation < 0.02, "{}", r.density_variation);
    // The comparison leaves out the wall points (boundary values) and nothing else at Re = 100.
    assert_eq!(r.u_profile.iter().filter(|p| p.compared).count(), 15);
    assert_eq!(r.v_profile.iter().filter(|p| p.compared).count(), 15);
}

#[test]
fn a_coarse_ale_cavity_at_re_100_stays_bounded_and_near_ghia() {
    // 16 x 16 particles in the ALE frame to t = 20 L/U, about 6 s. Measured when the frame
    // first ran the cavity (last step): u 2.3 %, v 2.5 % of U, vortex (0.571, 0.726), psi_min
    // -0.0894, largest speed 0.81 U, density variation 0.63 %. The particles' noise keeps the
    // run from the steady-state test's tolerance, so it runs to t_max and is not asked to be
    // steady.
    let r = coarse_ale_cavity(ModelChoice {
        frame: Some(cli::models::FrameChoice::Ale),
        ..ModelChoice::default()
    });
    assert!(!r.models.dissipative_walls);
}

#[test]
fn a_coarse_ale_cavity_with_dissipative_walls_stays_as_near_ghia() {
    // The same run with the walls' acoustic response on the outward part of their areas only
    // (window means u 2.5 %, v 2.1 %, psi_min -0.0905, against 2.2 %, 2.2 %, -0.0898 without).
    let r = coarse_ale_cavity(ModelChoice {
        frame: Some(cli::models::FrameChoice::Ale),
        dissipative_walls: true,
        ..ModelChoice::default()
    });
    assert!(r.models.dissipative_walls, "the report names the option");
}

/// The 16 x 16 ALE cavity at Re 100 to t = 20 with `models`, checked against Ghia's profiles
/// and vortex within bands that a wrong sign or factor fails.
fn coarse_ale_cavity(models: ModelChoice) -> cavity::CavityReport {
    let case = Cavity {
        resolution: 16,
        t_max: 20.0,
        ..Cavity::default()
    };
    let r = cavity::run(&case, &models).unwrap();
    assert_eq!(r.frame, "ale");
    // The profiles and the vortex are of a whole window's mean flow (5 L/U by default), taken
    // after the lid's ramp, since the run is not steady to the tolerance of a single step.
    let [from, to] = r.averaged_over.expect("a window closed before t_max");
    assert!(
        from > case.ramp && to - from >= case.window && to <= r.t_end,
        "{from}..{to}"
    );
    assert!(r.mean_change.is_some_and(|c| c.is_finite()));
    let (u, v) = (r.u_max_error.unwrap(), r.v_max_error.unwrap());
    assert!(u < 0.04, "u deviates by {u}");
    assert!(v < 0.045, "v deviates by {v}");
    assert!(
        (0.54..0.65).contains(&r.vortex_x) && (0.69..0.77).contains(&r.vortex_y),
        "vortex at ({}, {})",
        r.vortex_x,
        r.vortex_y
    );
    assert!((-0.115..-0.075).contains(&r.psi_min), "psi_min {}", r.psi_min);
    assert!(r.max_speed < 1.0, "{}", r.max_speed);
    assert!(r.density_variation < 0.02, "{}", r.density_variation);
    r
}

#[test]
fn without_a_table_the_profiles_are_reported_and_no_error_is_made_up() {
    let case = Cavity {
        re: 250.0,
        resolution: 8,
        ramp: 0.1,
        t_max: 0.3,
        ..Cavity::default()
    };
    let r = cavity::run(&case, &ModelChoice::default()).unwrap();
    assert!(r.u_max_error.is_none() && r.v_max_error.is_none() && r.ghia_vortex.is_none());
    assert_eq!(r.u_profile.len(), 17);
    assert!(r.u_profile.iter().all(|p| p.sph.is_finite() && !p.compared));
    assert!(cavity::table(&r).contains("no table of Ghia"));
}

#[test]
fn a_run_steady_in_the_mean_stops_there_and_reports_its_last_window() {
    // A single-step tolerance no run meets, and a loose one on the means of 2 L/U windows:
    // the run stops at the sample that closed the second window within 5 % of the first.
    let case = Cavity {
        resolution: 12,
        steady_tol: 1e-12,
        window: 2.0,
        mean_tol: 0.05,
        ..Cavity::default()
    };
    let r = cavity::run(&case, &ModelChoice::default()).unwrap();
    assert_eq!(r.regime, "steady in the mean");
    assert!(r.steady);
    let [from, to] = r.averaged_over.unwrap();
    assert!(
        to - from >= 2.0 && (r.t_end - to).abs() < 1e-9,
        "{from}..{to}, t_end {}",
        r.t_end
    );
    assert!(r.mean_change.unwrap() < 0.05);
    assert!(cavity::table(&r).contains("mean flow over t ="));
    // The mean flow of a run that is settling is near its last step: within the bands of the
    // coarse steady run above, with the vortex a little weaker.
    assert!(r.u_max_error.unwrap() < 0.08 && r.v_max_error.unwrap() < 0.1);
    assert!((-0.115..-0.07).contains(&r.psi_min), "psi_min {}", r.psi_min);
}

#[test]
fn bad_averaging_parameters_are_refused_by_name() {
    for (case, name) in [
        (
            Cavity {
                window: 0.0,
                ..Cavity::default()
            },
            "window",
        ),
        (
            Cavity {
                mean_tol: f64::NAN,
                ..Cavity::default()
            },
            "mean-tol",
        ),
    ] {
        let e = cavity::run(&case, &ModelChoice::default()).unwrap_err();
        assert!(e.to_string().contains(name), "{e}");
    }
}

#[test]
fn the_ale_settings_are_refused_out_of_range_or_outside_the_ale_frame() {
    use cli::models::{AleChoice, FrameChoice};
    let case = Cavity {
        resolution: 8,
        ramp: 0.1,
        t_max: 0.2,
        ..Cavity::default()
    };
    let ale = |a: AleChoice| ModelChoice {
        frame: Some(FrameChoice::Ale),
        ale: a,
        ..ModelChoice::default()
    };
    let d = AleChoice::default();
    for (models, name) in [
        (
            ModelChoice {
                ale: AleChoice {
                    shift_exchange: 0.1,
                    ..d
                },
                ..ModelChoice::default()
            },
            "shift-exchange",
        ),
        (
            ale(AleChoice {
                shift_coefficient: f64::NAN,
                ..d
            }),
            "shift-coefficient",
        ),
        (
            ale(AleChoice {
                band_fixed: 0.5,
                band_blend: 0.4,
                ..d
            }),
            "band-blend",
        ),
        (
            ale(AleChoice {
                closure_iterations: 5000,
                ..d
            }),
            "closure-iterations",
        ),
        (
            ale(AleChoice {
                body_band_fixed: Some(1.5),
                ..d
            }),
            "body-band-fixed",
        ),
        (
            ModelChoice {
                ale: AleChoice {
                    body_band_fixed: Some(0.5),
                    ..d
                },
                ..ModelChoice::default()
            },
            "body-band-fixed",
        ),
    ] {
        let e = cavity::run(&case, &models).unwrap_err();
        assert!(e.to_string().contains(name), "{name}: {e}");
    }
    // In range, they reach the frame and the report.
    let r = cavity::run(
        &case,
        &ale(AleChoice {
            closure_iterations: 4,
            shift_exchange: 0.05,
            ..d
        }),
    )
    .unwrap();
    let a = r.models.ale.expect("the ALE frame's settings in the report");
    assert_eq!(
        (a.closure, a.closure_iterations, a.shift_exchange),
        ("tracked", 4, 0.05)
    );
}
