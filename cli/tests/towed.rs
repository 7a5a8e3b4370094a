//! `sph towed`: the cylinder towed through fluid at rest in the carried frame gives the fixed
//! cylinder's force history to round-off (the Galilean check of the moving-frame terms), and
//! the frames and options it cannot take are refused with a message.

mod common;

use common::{json, refused};

#[test]
fn a_towed_cylinder_feels_the_fixed_cylinders_forces_to_round_off() {
    // D/5 in an 8D box to t = 3 D/U (a few hundred steps). Measured when the test was
    // written: every force column agrees to 1e-13 of the drag.
    let common = ["--re", "100", "--resolution", "5", "--height", "8", "--upstream", "6"];
    let tail = ["--downstream", "8", "--t-max", "3", "--json"];
    let args = |case: &'static str, dir: &std::path::Path| {
        let mut a: Vec<String> = vec![case.into()];
        a.extend(common.iter().chain(&tail).map(|s| s.to_string()));
        a.extend(["--out".into(), dir.display().to_string()]);
        a
    };
    let dir = std::env::temp_dir();
    let fixed_dir = dir.join("towed-test-fixed");
    let towed_dir = dir.join("towed-test-towed");
    let run = |a: Vec<String>| json(&a.iter().map(String::as_str).collect::<Vec<_>>());
    let fixed = run(args("cylinder", &fixed_dir));
    let towed = run(args("towed", &towed_dir));
    assert_eq!(towed["case"], "towed");
    assert_eq!(towed["models"]["frame"], "carried");
    assert_eq!(fixed["steps"], towed["steps"]);
    let (a, b) = (forces(&fixed_dir), forces(&towed_dir));
    assert!(
        a.len() > 10 && a.len() == b.len(),
        "{} and {} samples",
        a.len(),
        b.len()
    );
    // Columns: t, C_Dp, C_Dv, C_Lp, C_Lv, surface C_D and C_L, inlet pressure.
    let cd = a.last().unwrap()[1];
    assert!(cd > 0.5, "no drag: {cd}");
    let worst = a
        .iter()
        .zip(&b)
        .flat_map(|(x, y)| x.iter().zip(y).map(|(p, q)| (p - q).abs()))
        .fold(0.0, f64::max);
    assert!(worst < 1e-9 * cd, "towed and fixed differ by {worst:e}");
}

/// The rows of `dir/forces.csv`.
fn forces(dir: &std::path::Path) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(dir.join("forces.csv")).expect("forces.csv written");
    text.lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().expect("a number")).collect())
        .collect()
}

#[test]
fn the_towed_cylinder_refuses_what_it_cannot_run() {
    refused(&["towed", "--frame", "eulerian"], "carried frame");
    refused(&["cylinder", "--frame", "carried"], "only `sph towed`");
    refused(&["towed", "--steady"], "fixed particles");
    refused(&["towed", "--rerun"], "Rerun");
}
