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
        "D/8, Re 10: f_D {} ({} % off 64/Re), mass flux {}, profile {} %, {} steps, t = {}",
        r.f_darcy,
        100.0 * r.f_darcy_error,
        r.mass_flux,
        100.0 * r.profile_max_error,
        r.steps,
        r.t_end
    );
    // 32 slices of 3 + 9 + 16 + 22 particles.
    assert_eq!((r.case, r.particles), ("pipe", 1600));
    assert!(r.steady, "not steady at t = {}", r.t_end);
    let f = r.f_darcy * r.re;
    assert!((61.0..69.0).contains(&f), "f_D Re = {f}, against 64");
    assert!((r.f_darcy_analytic - 6.4).abs() < 1e-12);
    assert!((r.dp12_analytic - 6.4).abs() < 1e-12);
    assert_eq!(r.profile.len(), 4);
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
