//! The `pipe` case of the command line (Hagen-Poiseuille flow in a circular pipe, 3D) on a
//! coarse pipe: the friction factor against 64/Re, and its input checks.

use cli::cases::pipe::{run, Pipe};
use cli::models::ModelChoice;
use cli::scene::Spec;

/// A short pipe at Re = 10 (entrance length 0.9D), D/8, window 1.5D-3.5D.
fn coarse() -> Pipe {
    Pipe {
        re: 10.0,
        resolution: 8,
        length: 4.0,
        measure_at: 1.5,
        t_max: 6.0,
        ..Pipe::default()
    }
}

#[test]
fn coarse_pipe_friction_factor_is_64_over_re() {
    // MEASURED
    let r = run(&coarse(), &ModelChoice::default()).unwrap();
    eprintln!(
        "D/8, Re 10: f_D {} ({} % off 64/Re), flow rate {} (volume mean {}), profile {} %, {} steps, t = {}",
        r.f_darcy,
        100.0 * r.f_darcy_error,
        r.mass_flow,
        r.mass_flux,
        100.0 * r.profile_max_error,
        r.steps,
        r.t_end
    );
    // 32 slices of 3 + 9 + 16 + 22 particles.
    assert_eq!((r.case, r.particles), ("pipe", 1600));
    assert!(r.steady, "not steady at t = {}", r.t_end);
    // f_D Re 62.94 measured (1.7 % below 64; 3.7 % below the 64/Re of the flow rate that
    // passes, 0.980 rho0 U: the wall discretisation's deficit at D/8). The band fails on a
    // factor 2, 24/Re or 48/Re.
    let f = r.f_darcy * r.re;
    assert!((58.0..70.0).contains(&f), "f_D Re = {f}, against 64");
    assert!((r.f_darcy_analytic - 6.4).abs() < 1e-12);
    assert!((r.dp12_analytic - 6.4).abs() < 1e-12);
    assert_eq!(r.profile.len(), 4);
    // The flow rate that the pair fluxes carry through the window: the ghosts impose rho0 U,
    // and a little less enters beside the wall (0.980 measured). The volume mean of rho u
    // reads lower still (0.958: its quadrature error on the ring lattice).
    assert!((0.97..1.0).contains(&r.mass_flow), "flow rate {}", r.mass_flow);
    assert!(r.mass_flux < r.mass_flow, "{} against {}", r.mass_flux, r.mass_flow);
}

#[test]
fn the_flux_control_holds_the_windows_flow_rate_at_rho0_u() {
    // Measured: 0.999998 rho0 U, f_D Re 61.68 (3.6 % below 64, the D/8 wall deficit of the
    // test above, now at the nominal flow rate), steady at t = 6.0 (of 12).
    let r = run(
        &Pipe {
            flux_control: 0.5,
            t_max: 12.0,
            ..coarse()
        },
        &ModelChoice::default(),
    )
    .unwrap();
    eprintln!(
        "flux control: flow rate {}, f_D Re {}, t = {}",
        r.mass_flow,
        r.f_darcy * r.re,
        r.t_end
    );
    assert!(r.steady, "not steady at t = {}", r.t_end);
    assert!((r.mass_flow - 1.0).abs() < 2e-3, "flow rate {}", r.mass_flow);
    let f = r.f_darcy * r.re;
    assert!((58.0..70.0).contains(&f), "f_D Re = {f}, against 64");
}

#[test]
fn bad_pipe_parameters_name_their_key() {
    let m = ModelChoice::default();
    let e = run(
        &Pipe {
            resolution: 4,
            ..coarse()
        },
        &m,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("resolution") && e.contains("below 6"), "{e}");
    let e = run(
        &Pipe {
            measure_at: 2.0,
            ..coarse()
        },
        &m,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("measure-at") && e.contains("does not fit"), "{e}");
    let e = run(
        &Pipe {
            length: 2.5,
            ..coarse()
        },
        &m,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("length"), "{e}");
    for (key, value) in [
        ("re", "-1.0"),
        ("t_max", "0.0"),
        ("h_over_dx", "3.0"),
        ("c0_over_u", "1.0"),
        ("flux_control", "-1.0"),
    ] {
        let e = run_scene(&format!("{key} = {value}\n"));
        assert!(e.contains(&format!("parameters.{key}")), "{key}: {e}");
    }
    // In a scene: the key and its line.
    let e = run_scene("resolution = 4\n");
    assert!(e.contains("line 3") && e.contains("parameters.resolution"), "{e}");
    let e = run_scene("length = 5.0\nmeasure_at = 3.0\n");
    assert!(e.contains("line 4") && e.contains("parameters.measure_at"), "{e}");
}

/// The error of a pipe scene with `parameters`.
fn run_scene(parameters: &str) -> String {
    let text = format!("case = \"pipe\"\n[parameters]\n{parameters}");
    Spec::from_text(&text, "pipe.toml").unwrap_err().to_string()
}
