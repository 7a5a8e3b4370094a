//! `sph oscillating`: at a small amplitude the in-line force of the oscillating cylinder is
//! Stokes's (exact as KC -> 0), and the parameters and frames it cannot run are refused with a
//! message.

mod common;

use common::{json, refused};

#[test]
fn a_small_oscillation_feels_stokess_added_mass_and_damping() {
    // KC = 0.5, beta = 20 (Re = 10) at D/10 in a 12 D box over two periods (4,454 particles,
    // 1,057 steps). Measured when the test was written: the second period's C_i 1.482, 1.6 %
    // under Stokes's 1.5062, its C_d 13.367, 1.5 % over his 13.170, and the force within 9.0 %
    // of his (the box's acoustic ringing); a force of the wrong sign or without its added mass
    // is off by far more than the bands.
    let dir = std::env::temp_dir().join("oscillating-test-stokes");
    let r = json(&[
        "oscillating",
        "--kc",
        "0.5",
        "--re",
        "10",
        "--resolution",
        "10",
        "--side",
        "12",
        "--periods",
        "2",
        "--json",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(r["case"], "oscillating");
    assert_eq!(r["models"]["frame"], "carried");
    assert_eq!(r["regime"], "complete");
    assert_eq!(r["force_reference"], "stokes");
    let periods = r["periods"].as_array().unwrap();
    assert_eq!(periods.len(), 2);
    let (ci, cd) = (r["ci"].as_f64().unwrap(), r["cd"].as_f64().unwrap());
    let (ci0, cd0) = (r["stokes_ci"].as_f64().unwrap(), r["stokes_cd"].as_f64().unwrap());
    assert!(
        (ci0 - 1.5062).abs() < 1e-3 && (cd0 - 13.170).abs() < 1e-2,
        "Stokes {ci0} {cd0}"
    );
    assert!((ci / ci0 - 1.0).abs() < 0.03, "C_i {ci} against Stokes's {ci0}");
    assert!((cd / cd0 - 1.0).abs() < 0.06, "C_d {cd} against Stokes's {cd0}");
    let e = r["force_max_error"].as_f64().unwrap();
    assert!(e < 0.15, "the force is {e} of its amplitude off Stokes's");
    assert!(r["density_variation"].as_f64().unwrap() < 0.01);
    let csv = std::fs::read_to_string(dir.join("force.csv")).expect("force.csv written");
    assert!(csv.lines().count() > 100);
    assert!(dir.join("force.svg").is_file() && dir.join("summary.json").is_file());
    // The velocity profiles of the last period at Dütsch et al.'s three phases, within the
    // five steps between two samples of each.
    let phases: Vec<f64> = r["profile_phases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p.as_f64().unwrap())
        .collect();
    assert_eq!(phases.len(), 3, "{phases:?}");
    for (p, target) in phases.iter().zip([180.0, 210.0, 330.0]) {
        assert!((p - target).abs() < 10.0, "{p} for {target}");
    }
    let profiles = std::fs::read_to_string(dir.join("profiles.csv")).expect("profiles.csv written");
    assert!(profiles.lines().count() > 3 * 4 * 20);
}

#[test]
fn the_oscillating_cylinder_refuses_what_it_cannot_run() {
    refused(&["oscillating", "--frame", "eulerian"], "carried frame");
    refused(&["oscillating", "--frame", "ale"], "carried frame");
    refused(&["oscillating", "--rerun"], "Rerun");
    refused(&["oscillating", "--kc", "0"], "kc");
    refused(&["oscillating", "--kc", "nan"], "kc");
    refused(&["oscillating", "--re", "-5"], "re");
    refused(&["oscillating", "--resolution", "4"], "below 6 particles");
    refused(&["oscillating", "--side", "3", "--kc", "10"], "from the box's edge");
    refused(&["oscillating", "--periods", "0"], "periods");
    refused(&["oscillating", "--cfl", "3"], "cfl");
}
