//! `sph slot-erosion`: a coarse periodic slot opens along the exponential law, nothing erodes
//! below the critical stress, the soil is conserved, an open slot under a pressure drop
//! follows lubrication theory, and bad input is refused with a message.

mod common;

use common::{json, refused, sph};
use serde_json::Value;

fn f(r: &Value, key: &str) -> f64 {
    r[key].as_f64().unwrap_or_else(|| panic!("{key}: {}", r[key]))
}

#[test]
fn a_coarse_slot_opens_along_the_exponential_law_with_its_soil_conserved() {
    // h0/4, an erosion time of 50 viscous times, to 1.5 h0 (2,100 steps, under a second).
    // Measured when the test was written: h within 0.13 % of the balance with the flow's
    // inertia and 1.5 % of the quasi-steady solution (the short erosion time's inertia), the
    // soil balanced to 6e-16; twice the erosion rate would reach 1.5 h0 where the analytic
    // solution is at 1.21 h0, 24 % off.
    let r = json(&[
        "slot-erosion",
        "--resolution",
        "8",
        "--erosion-time",
        "50",
        "--stop",
        "1.5",
        "--json",
    ]);
    assert_eq!(r["case"], "slot-erosion");
    assert_eq!(r["regime"], "opened");
    assert!(f(&r, "opening_ratio") >= 1.5);
    assert!(
        f(&r, "opening_error_inertial") < 5e-3,
        "{}",
        r["opening_error_inertial"]
    );
    assert!(f(&r, "opening_error") < 0.04, "{}", r["opening_error"]);
    assert!(f(&r, "soil_mass_error") < 1e-12, "{}", r["soil_mass_error"]);
    assert!(f(&r, "mean_density_drift") < 1e-3, "{}", r["mean_density_drift"]);
}

#[test]
fn a_coarse_pipe_widens_along_the_exponential_law_with_its_soil_conserved() {
    // 6 particles across the diameter, to 1.3 R0 (1,150 steps, a few seconds). Measured when
    // the test was written: R within 0.026 % of the balance with inertia and 0.37 % of the
    // quasi-steady solution (the short erosion time's inertia); the soil balanced to 8e-16,
    // and 2.6e-8 from the volume the wall swept (the time integration of an area that grows
    // with the radius).
    let r = json(&[
        "hole-erosion",
        "--resolution",
        "6",
        "--erosion-time",
        "50",
        "--stop",
        "1.3",
        "--json",
    ]);
    assert_eq!(r["case"], "hole-erosion");
    assert_eq!(r["regime"], "opened");
    assert!(
        f(&r, "opening_error_inertial") < 5e-3,
        "{}",
        r["opening_error_inertial"]
    );
    assert!(f(&r, "opening_error") < 0.02, "{}", r["opening_error"]);
    assert!(f(&r, "soil_mass_error") < 1e-12, "{}", r["soil_mass_error"]);
    assert!(f(&r, "swept_soil_error") < 1e-6, "{}", r["swept_soil_error"]);
}

#[test]
fn below_the_critical_stress_the_slot_stays_as_it_is() {
    let r = json(&[
        "slot-erosion",
        "--resolution",
        "8",
        "--erosion-time",
        "50",
        "--critical",
        "1.2",
        "--t-max",
        "0.05",
        "--json",
    ]);
    assert_eq!(r["regime"], "unconverged");
    assert_eq!(f(&r, "opening_ratio"), 1.0);
    assert_eq!(f(&r, "soil_mass_error"), 0.0);
}

#[test]
fn a_weak_layer_erodes_first() {
    // A quarter of the lower wall with half the critical stress, h0/4, to 1.3 h0. Measured
    // when the test was written: 0.383 h0 in the layer against 0.305 h0 elsewhere, the upper
    // wall 0.297 h0.
    let r = json(&[
        "slot-erosion",
        "--resolution",
        "8",
        "--erosion-time",
        "50",
        "--weak-layer",
        "0.25",
        "--stop",
        "1.3",
        "--json",
    ]);
    let (weak, rest) = (f(&r, "weak_layer_depth"), f(&r, "depth_elsewhere"));
    assert!(weak > 1.15 * rest, "weak layer {weak}, elsewhere {rest}");
    assert!(f(&r, "soil_mass_error") < 1e-12);
}

#[test]
fn an_open_slot_under_a_pressure_drop_follows_lubrication_theory_and_carries_its_soil_out() {
    // h0/4, an 8 h0 sample between rigid ends of 3 h0, the erosion time 50, to 1.15 h0 (2,750
    // steps, about 10 s). Measured when the test was written: 0.28 % from the lubrication
    // model with the rigid ends, 4.3 % behind the uniform-shear solution of the same gradient
    // (the rigid ends throttle the widening sample), the soil balanced to 7e-16 with 24 % of
    // it carried out, the sample's middle eroded to 0.146 to 0.153 h0.
    let r = json(&[
        "slot-erosion",
        "--open",
        "--resolution",
        "8",
        "--erosion-time",
        "50",
        "--stop",
        "1.15",
        "--json",
    ]);
    assert_eq!(r["regime"], "opened");
    assert!(f(&r, "pressure_drop") > 0.0);
    let reference = f(&r, "opening_error_reference");
    assert!(reference < 6e-3, "{reference}");
    assert!(f(&r, "opening_error") > 10.0 * reference, "{}", r["opening_error"]);
    assert!(f(&r, "soil_mass_error") < 1e-10, "{}", r["soil_mass_error"]);
    let (out, eroded) = (f(&r, "soil_outflow"), f(&r, "soil_eroded"));
    assert!(out > 0.1 * eroded && out < eroded, "{out} of {eroded}");
    let (lo, hi) = (f(&r, "depth_min"), f(&r, "depth_max"));
    assert!(lo > 0.0 && hi - lo < 0.1 * hi, "{lo} to {hi}");
}

#[test]
fn the_snapshots_carry_the_walls_as_they_recede() {
    let dir = std::env::temp_dir().join(format!("sph-erosion-snapshots-{}", std::process::id()));
    std::fs::remove_dir_all(&dir).ok();
    let out = sph(&[
        "slot-erosion",
        "--resolution",
        "8",
        "--erosion-time",
        "20",
        "--stop",
        "1.1",
        "--snapshots",
        "200",
        "--json",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let snaps = dir.join("snapshots");
    let count = |prefix: &str| {
        std::fs::read_dir(&snaps)
            .unwrap()
            .filter(|f| f.as_ref().unwrap().file_name().to_string_lossy().starts_with(prefix))
            .count()
    };
    // A walls file beside every snapshot, both listed in their collections.
    assert!(count("snapshot-") >= 2);
    assert_eq!(count("walls-"), count("snapshot-"));
    let pvd = std::fs::read_to_string(snaps.join("walls.pvd")).unwrap();
    assert_eq!(pvd.matches("walls-").count(), count("walls-"), "{pvd}");
    // The last walls stand where the run left them: the lower wall's elements below -1.
    let last = std::fs::read_dir(&snaps)
        .unwrap()
        .map(|f| f.unwrap().path())
        .filter(|p| p.file_name().unwrap().to_string_lossy().starts_with("walls-"))
        .max()
        .unwrap();
    let walls = sph_io::vtk::Snapshot::read(&last).unwrap();
    let lowest = walls.points.iter().map(|p| p[1]).fold(f64::INFINITY, f64::min);
    assert!(lowest < -1.04, "{lowest}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_wall_that_erodes_through_its_soil_stops_the_run() {
    let out = sph(&[
        "slot-erosion",
        "--resolution",
        "8",
        "--erosion-time",
        "20",
        "--soil-depth",
        "0.1",
        "--json",
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(err.contains("eroded through"), "{err}");
    let r: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(r["regime"], "eroded-through");
    assert!(f(&r, "opening_ratio") < 1.2);
}

#[test]
fn the_slot_refuses_bad_input() {
    refused(&["slot-erosion", "--dry-density", "-1"], "dry-density");
    refused(&["slot-erosion", "--critical", "-0.5"], "critical");
    refused(&["slot-erosion", "--erosion-time", "0"], "erosion-time");
    refused(&["slot-erosion", "--resolution", "7"], "even");
    refused(&["slot-erosion", "--frame", "eulerian"], "ALE frame");
    refused(&["slot-erosion", "--checkpoint", "x.ckpt"], "checkpoint");
    refused(&["slot-erosion", "--open", "--entry", "1"], "entry");
    refused(&["slot-erosion", "--open", "--weak-layer", "0.2"], "periodic slot only");
    refused(&["slot-erosion", "--open", "--taper", "5"], "taper");
}
