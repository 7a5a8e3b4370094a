//! The `sphere` case of the command line on a coarse sphere: a short run's report, and the
//! input checks (a sphere larger than its box).

use cli::cases::sphere::{run, Sphere};
use cli::models::ModelChoice;
use cli::scene::Spec;

/// A coarse sphere at Re = 20, D/6 next to it, in a small box.
fn coarse() -> Sphere {
    Sphere {
        re: 20.0,
        resolution: 6,
        coarsest: 0.34,
        band: 4.0,
        layers: 2,
        upstream: 3.0,
        downstream: 5.0,
        width: 4.0,
        ..Sphere::default()
    }
}

#[test]
fn a_short_coarse_sphere_run_reports_every_part() {
    // A smoke run of 60 steps (t = 0.7 D/U): the validation runs are in the book (D/12 takes
    // 11 to 15 minutes); this checks the wiring of the case, not the drag's value.
    let r = run(
        &Sphere {
            max_steps: Some(60),
            ..coarse()
        },
        &ModelChoice::default(),
    )
    .unwrap();
    eprintln!(
        "D/6, Re 20, 60 steps: C_D {} (pressure {}, viscous {}), {} particles, {} wall elements, {} bands",
        r.cd_total,
        r.cdp,
        r.cdv,
        r.particles,
        r.wall_elements,
        r.bands.len()
    );
    assert_eq!((r.case, r.regime, r.steps), ("sphere", "unconverged", 60));
    assert_eq!(r.particles, r.per_level.iter().sum::<usize>());
    assert_eq!(r.history.len(), 6);
    assert!(r.cd_total.is_finite() && r.cdp > 0.0 && r.cdv > 0.0, "{r:?}");
    // The drag reference is the drag curve at Re = 20.
    assert!((r.cd_reference - 2.735).abs() < 5e-3);
    // An unconverged run has no wake figures.
    assert_eq!((r.separation_angle, r.recirculation_length), (None, None));
    // The bands run from the front to the rear, each at its own angle; the front carries the
    // stagnation pressure.
    let first = r.bands.first().unwrap();
    let last = r.bands.last().unwrap();
    assert!(first[0] < 20.0 && last[0] > 160.0, "{first:?} {last:?}");
    assert!(r.bands.windows(2).all(|w| w[1][0] > w[0][0]));
    assert!(first[1] > 0.5 && first[1] > last[1], "{first:?} {last:?}");
    // The start is axisymmetric and so is the flow: no transverse force beyond round-off noise.
    assert!(r.cl < 1e-2 * r.cd_total, "transverse {}", r.cl);
    assert!(r.warnings.is_empty(), "{:?}", r.warnings);
}

#[test]
fn a_sphere_larger_than_its_box_is_refused() {
    let m = ModelChoice::default();
    for (p, key) in [
        (Sphere { width: 1.2, ..coarse() }, "width"),
        (
            Sphere {
                downstream: 0.8,
                ..coarse()
            },
            "downstream",
        ),
        (
            Sphere {
                resolution: 3,
                ..coarse()
            },
            "resolution",
        ),
    ] {
        let e = run(&p, &m).unwrap_err().to_string();
        assert!(e.contains(key), "{key}: {e}");
    }
    let e = run(&Sphere { width: 1.2, ..coarse() }, &m).unwrap_err().to_string();
    assert!(e.contains("does not fit inside the box"), "{e}");
    // In a scene: the key and its line.
    let text = "case = \"sphere\"\n[parameters]\nre = 50.0\nwidth = 1.0\n";
    let e = Spec::from_text(text, "sphere.toml").unwrap_err().to_string();
    assert!(e.contains("line 4") && e.contains("parameters.width"), "{e}");
    let text = "case = \"sphere\"\n[parameters]\nre = -5.0\n";
    let e = Spec::from_text(text, "sphere.toml").unwrap_err().to_string();
    assert!(e.contains("line 3") && e.contains("parameters.re"), "{e}");
}
