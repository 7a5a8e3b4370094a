//! The `sph` binary: exit codes on bad input and the JSON summary's keys.

use std::process::Command;

/// Panics unless the JSON text has every key.
fn assert_has_keys(text: &str, keys: &[&str]) {
    for key in keys {
        assert!(text.contains(&format!("\"{key}\":")), "missing {key} in {text}");
    }
}

fn sph(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_sph"))
        .args(args)
        .output()
        .expect("the binary runs")
}

#[test]
fn bad_input_exits_with_code_2_and_a_message() {
    for args in [
        &["poiseuille", "--re", "-5"][..],
        &["poiseuille", "--resolution", "0"],
        &["poiseuille", "--cfl", "abc"],
        &["poiseuille", "--no-such-option"],
        &["taylor-green", "--resolution", "3"],
        &["taylor-green", "--re", "nan"],
        &["taylor-green", "--resolution", "100000"],
        &["poiseuille", "--resolution", "5000"],
        &["poiseuille", "--length", "3"],
        &["poiseuille", "--h-over-dx", "0.2"],
        &["poiseuille", "--threads", "-1"],
        &["no-such-case"],
        &["cylinder", "--re", "0"],
        &["cylinder", "--shape", "triangle"],
        &["cylinder", "--resolution", "2"],
        &["cylinder", "--cfl", "3"],
        &["cylinder", "--upstream", "0.2"],
        &["cylinder", "--t-end", "-1"],
        &["cylinder", "--height", "nan"],
        &["cylinder", "--kick", "2"],
    ] {
        let out = sph(args);
        assert_eq!(
            out.status.code(),
            Some(2),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert!(!err.trim().is_empty(), "{args:?}: no message");
    }
}

#[test]
fn taylor_green_json_has_the_documented_keys() {
    let out = sph(&["taylor-green", "--resolution", "16", "--efoldings", "0.1", "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    assert_has_keys(
        &text,
        &[
            "case",
            "resolution",
            "particles",
            "steps",
            "wall_time_s",
            "decay_rate",
            "decay_rate_error",
        ],
    );
}

#[test]
fn poiseuille_json_has_the_documented_keys() {
    let dir = std::env::temp_dir().join(format!("sph-cli-test-{}", std::process::id()));
    let out = sph(&[
        "poiseuille",
        "--resolution",
        "6",
        "--t-max",
        "0.5",
        "--json",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    assert_has_keys(
        &text,
        &[
            "case",
            "re",
            "resolution",
            "particles",
            "steps",
            "wall_time_s",
            "dp12",
            "f_d",
            "po",
            "f_d_error",
            "profile_max_error",
        ],
    );
    assert!(dir.join("monitors.csv").exists() && dir.join("profile.csv").exists());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn cylinder_json_has_the_documented_keys() {
    let dir = std::env::temp_dir().join(format!("sph-cli-cyl-{}", std::process::id()));
    let out = sph(&[
        "cylinder",
        "--re",
        "40",
        "--resolution",
        "6",
        "--t-end",
        "0.5",
        "--json",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    assert_has_keys(
        &text,
        &[
            "case",
            "shape",
            "re",
            "resolution",
            "particles",
            "steps",
            "wall_time_s",
            "cdp",
            "cdv",
            "cl_rms",
            "cl_max",
            "cp0",
            "cp180",
            "st",
        ],
    );
    for file in ["forces.csv", "cp.csv", "summary.json", "forces.svg", "cp.svg"] {
        assert!(dir.join(file).exists(), "{file} not written");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_provoked_blow_up_exits_with_code_1_and_names_the_quantity() {
    let dir = std::env::temp_dir().join(format!("sph-cli-provoke-{}", std::process::id()));
    let out = sph(&[
        "stress",
        "--provoke",
        "negative-density",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1), "{}", String::from_utf8_lossy(&out.stderr));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("density") && err.contains("step"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}
