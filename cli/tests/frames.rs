//! The `--frame` flag: the ALE frame on a coarse Taylor-Green vortex, and clear refusals of an
//! unknown frame and of moving frames where a case needs fixed particles.

mod common;

use common::{refused, sph};
use serde_json::Value;

#[test]
fn an_unknown_frame_is_refused_with_the_valid_names() {
    refused(&["taylor-green", "--frame", "rotating"], "eulerian, lagrangian, ale");
}

#[test]
fn cases_with_fixed_particles_refuse_the_ale_frame() {
    refused(&["poiseuille", "--frame", "ale"], "fixed particles");
    refused(&["cylinder", "--frame", "ale"], "fixed particles");
}

#[test]
fn a_coarse_ale_taylor_green_vortex_decays_at_the_analytic_rate() {
    // 16 x 16 particles for half an e-folding time (about 140 steps). Measured when the test was
    // written: decay-rate error 2.9 %, density spread 1.06 % (the initial pressure field's own
    // 1 %), smallest particle distance 0.74 dx. The bands fail on a wrong sign or factor of
    // the shift or of the moving-frame fluxes, and on clumping.
    let out = sph(&[
        "taylor-green",
        "--frame",
        "ale",
        "--resolution",
        "16",
        "--efoldings",
        "0.5",
        "--json",
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let r: Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
    assert_eq!(r["models"]["frame"], "ale");
    let error = r["decay_rate_error"].as_f64().unwrap();
    let spread = r["density_variation"].as_f64().unwrap();
    let spacing = r["min_spacing"].as_f64().unwrap();
    assert!(error < 0.06, "decay-rate error {error}");
    assert!(spread < 0.02, "density spread {spread}");
    assert!(spacing > 0.5, "smallest particle distance {spacing} dx");
}
