//! Rerun recordings of the cases (only with the `rerun` feature):
//! `cargo test -p cli --features rerun --test rerun`.
//!
//! A few steps of a tiny Poiseuille channel, a tiny cylinder, a tiny open slot eroding, a
//! tiny 3D pipe and a tiny 3D Beltrami box are recorded to `.rrd` files,
//! which are then read back in Rust (`sph_io::rerun::read_rrd`) and checked for the particles,
//! the walls and every monitor; and, as an outside check, with the `rerun` CLI of the same
//! version (`rerun rrd verify`, `rerun rrd print`), found through `RERUN_BIN` or `PATH`. With
//! the feature on, a missing CLI fails the test: install it with
//! `pip install rerun-sdk==0.36.3` (a virtual environment will do; point `RERUN_BIN` at its
//! `bin/rerun`).
#![cfg(feature = "rerun")]

use sph_io::rerun::{read_rrd, EntitySummary, RERUN_VERSION};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

fn sph(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_sph"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sph-rerun-{name}-{}", std::process::id()));
    std::fs::remove_dir_all(&d).ok();
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn run_ok(args: &[&str]) -> String {
    let out = sph(args);
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(out.status.success(), "{args:?}: {err}");
    err
}

/// The entity `path`, with at least `rows` timed rows (or `statics` static ones) and the
/// components named.
fn expect<'a>(
    e: &'a BTreeMap<String, EntitySummary>,
    path: &str,
    rows: usize,
    statics: usize,
    components: &[&str],
) -> &'a EntitySummary {
    let s = e
        .get(path)
        .unwrap_or_else(|| panic!("no entity {path} in {:?}", e.keys().collect::<Vec<_>>()));
    assert!(s.rows >= rows && s.static_rows >= statics, "{path}: {s:?}");
    for c in components {
        assert!(s.components.contains(*c), "{path}: no component {c} in {s:?}");
    }
    if rows > 0 {
        assert!(
            s.timelines.contains("time") && s.timelines.contains("step"),
            "{path}: {s:?}"
        );
    }
    s
}

/// The `rerun` CLI: `RERUN_BIN`, else `rerun` on `PATH`; panics with how to install it.
fn rerun_cli() -> PathBuf {
    let candidate = std::env::var_os("RERUN_BIN")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("rerun"));
    match Command::new(&candidate).arg("--version").output() {
        Ok(o) if o.status.success() => {
            let v = String::from_utf8_lossy(&o.stdout);
            assert!(
                v.contains(RERUN_VERSION),
                "{} is not Rerun {RERUN_VERSION}: {v}",
                candidate.display()
            );
            candidate
        }
        _ => panic!(
            "the rerun CLI ({}) is needed by this test with the `rerun` feature on: \
             `python3 -m venv VENV && VENV/bin/pip install rerun-sdk=={RERUN_VERSION}`, then set \
             RERUN_BIN=VENV/bin/rerun (or put it on PATH)",
            candidate.display()
        ),
    }
}

/// Runs `rerun rrd SUBCOMMAND file` with analytics kept in a temporary home; returns stdout.
fn rerun_rrd(cli: &Path, sub: &str, file: &Path, home: &Path) -> String {
    let out = Command::new(cli)
        .args(["rrd", sub])
        .arg(file)
        .env("XDG_CONFIG_HOME", home.join("config"))
        .env("XDG_DATA_HOME", home.join("data"))
        .output()
        .expect("rerun runs");
    assert!(
        out.status.success(),
        "rerun rrd {sub} {}: {}",
        file.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).to_string()
}

#[test]
fn rerun_recordings_of_poiseuille_and_cylinder_hold_particles_walls_and_monitors() {
    let dir = temp_dir("cases");
    let p = dir.join("poiseuille.rrd");
    let err = run_ok(&[
        "poiseuille",
        "--resolution",
        "6",
        "--length",
        "3",
        "--measure-at",
        "0.5",
        "--t-max",
        "0.3",
        "--rerun-every",
        "10",
        "--rerun-field",
        "vorticity",
        "--rrd",
        p.to_str().unwrap(),
        "--json",
        "--out",
        dir.join("p").to_str().unwrap(),
    ]);
    assert!(
        err.contains("Rerun recording:") && err.contains("poiseuille.rrd"),
        "{err}"
    );
    let e = read_rrd(&p).unwrap();
    let particles = expect(
        &e,
        "/world/particles",
        2,
        0,
        &["Points2D:positions", "Points2D:colors", "vorticity"],
    );
    assert!(particles.components.contains("Points2D:radii"), "{particles:?}");
    expect(&e, "/world/walls/elements", 0, 1, &["Points2D:positions"]);
    expect(
        &e,
        "/world/walls/normals",
        0,
        1,
        &["Arrows2D:vectors", "Arrows2D:origins"],
    );
    expect(&e, "/world/walls/outline", 0, 1, &["LineStrips2D:strips"]);
    expect(&e, "/info", 0, 1, &["TextDocument:text"]);
    for m in ["f_D", "dp12", "dp12_static", "u_centre_over_U"] {
        expect(&e, &format!("/monitors/{m}"), 1, 0, &["Scalars:scalars"]);
    }

    let c = dir.join("cylinder.rrd");
    run_ok(&[
        "cylinder",
        "--re",
        "40",
        "--resolution",
        "6",
        "--max-steps",
        "30",
        "--rerun-every",
        "10",
        "--rerun-field",
        "speed",
        "--rrd",
        c.to_str().unwrap(),
        "--json",
        "--out",
        dir.join("c").to_str().unwrap(),
    ]);
    let e = read_rrd(&c).unwrap();
    // Frames at steps 0, 10, 20 and 30.
    expect(&e, "/world/particles", 4, 0, &["Points2D:positions", "speed"]);
    expect(&e, "/world/walls/normals", 0, 1, &["Arrows2D:vectors"]);
    expect(&e, "/world/walls/outline", 0, 1, &["LineStrips2D:strips"]);
    expect(&e, "/world/box", 0, 1, &["LineStrips2D:strips"]);
    for m in ["C_Dp", "C_Dv", "C_Lp", "C_Lv", "C_Dp_surface", "p_inlet"] {
        let s = expect(&e, &format!("/monitors/{m}"), 3, 0, &["Scalars:scalars"]);
        assert_eq!(s.rows, 3, "{m}: one value per 10-step chunk");
    }

    // The same files through the viewer's own CLI.
    let cli = rerun_cli();
    for f in [&p, &c] {
        rerun_rrd(&cli, "verify", f, &dir);
        let text = rerun_rrd(&cli, "print", f, &dir);
        for entity in ["/world/particles", "/world/walls/normals", "/monitors/"] {
            assert!(
                text.contains(entity),
                "rerun rrd print {}: no {entity}\n{text}",
                f.display()
            );
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn rerun_recordings_of_eroding_walls_and_a_falling_disc_hold_the_walls_as_they_move() {
    // The open slot at h0/4 to 1.05 h0: its particles split (the count changes between
    // frames), the walls recede and the soil leaves through the outlet.
    let dir = temp_dir("erosion");
    let r = dir.join("slot.rrd");
    run_ok(&[
        "slot-erosion",
        "--open",
        "--resolution",
        "8",
        "--erosion-time",
        "20",
        "--stop",
        "1.05",
        "--rerun-every",
        "100",
        "--rrd",
        r.to_str().unwrap(),
        "--json",
        "--out",
        dir.join("s").to_str().unwrap(),
    ]);
    let e = read_rrd(&r).unwrap();
    expect(&e, "/world/particles", 2, 0, &["Points2D:positions", "pressure"]);
    expect(&e, "/world/walls/elements", 0, 1, &["Points2D:positions"]);
    expect(&e, "/world/moving_walls/elements", 2, 0, &["Points2D:positions"]);
    expect(&e, "/world/moving_walls/normals", 2, 0, &["Arrows2D:vectors"]);
    for m in [
        "opening",
        "analytic",
        "shear_over_balance",
        "eroded_soil",
        "suspended_soil",
        "outflow_soil",
    ] {
        expect(&e, &format!("/monitors/{m}"), 2, 0, &["Scalars:scalars"]);
    }
    // The settling disc: its walls move with it.
    let d = dir.join("disc.rrd");
    run_ok(&[
        "settling",
        "--resolution",
        "4",
        "--height",
        "10",
        "--t-max",
        "0.2",
        "--rerun-every",
        "100",
        "--rrd",
        d.to_str().unwrap(),
        "--json",
        "--out",
        dir.join("d").to_str().unwrap(),
    ]);
    let e = read_rrd(&d).unwrap();
    expect(&e, "/world/particles", 2, 0, &["Points2D:positions"]);
    expect(&e, "/world/moving_walls/elements", 2, 0, &["Points2D:positions"]);
    for m in ["fall_speed_over_U", "lateral_position", "spin"] {
        expect(&e, &format!("/monitors/{m}"), 2, 0, &["Scalars:scalars"]);
    }
    let cli = rerun_cli();
    for f in [&r, &d] {
        rerun_rrd(&cli, "verify", f, &dir);
        assert!(rerun_rrd(&cli, "print", f, &dir).contains("/world/moving_walls"));
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn rerun_recordings_of_3d_runs_hold_3d_points_walls_and_monitors() {
    let dir = temp_dir("3d");
    let p = dir.join("pipe.rrd");
    run_ok(&[
        "pipe",
        "--resolution",
        "6",
        "--length",
        "4",
        "--measure-at",
        "1",
        "--t-max",
        "0.6",
        "--rerun-every",
        "20",
        "--rerun-field",
        "vorticity",
        "--rrd",
        p.to_str().unwrap(),
        "--json",
        "--out",
        dir.join("p").to_str().unwrap(),
    ]);
    let e = read_rrd(&p).unwrap();
    expect(
        &e,
        "/world/particles",
        2,
        0,
        &["Points3D:positions", "Points3D:colors", "vorticity"],
    );
    expect(&e, "/world/walls/elements", 0, 1, &["Points3D:positions"]);
    expect(
        &e,
        "/world/walls/normals",
        0,
        1,
        &["Arrows3D:vectors", "Arrows3D:origins"],
    );
    expect(&e, "/world/box", 0, 1, &["LineStrips3D:strips"]);
    for m in ["f_D", "dp", "dp_static", "u_centre_over_U"] {
        expect(&e, &format!("/monitors/{m}"), 1, 0, &["Scalars:scalars"]);
    }

    let b = dir.join("beltrami.rrd");
    run_ok(&[
        "beltrami",
        "--resolution",
        "8",
        "--efoldings",
        "0.02",
        "--rerun-every",
        "5",
        "--rerun-field",
        "speed",
        "--rrd",
        b.to_str().unwrap(),
        "--json",
        "--out",
        dir.join("b").to_str().unwrap(),
    ]);
    let e = read_rrd(&b).unwrap();
    expect(&e, "/world/particles", 2, 0, &["Points3D:positions", "speed"]);
    expect(&e, "/world/box", 0, 1, &["LineStrips3D:strips"]);
    expect(&e, "/monitors/kinetic_energy", 1, 0, &["Scalars:scalars"]);

    let cli = rerun_cli();
    for f in [&p, &b] {
        rerun_rrd(&cli, "verify", f, &dir);
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn rerun_viewer_that_cannot_start_is_an_input_error_not_a_panic() {
    // Only meaningful when nothing listens on the viewer's port (a running viewer would simply
    // receive the stream).
    if std::net::TcpStream::connect(("127.0.0.1", 9876)).is_ok() {
        eprintln!("skipped: a Rerun viewer is listening on 9876");
        return;
    }
    let out = Command::new(env!("CARGO_BIN_EXE_sph"))
        .args(["taylor-green", "--resolution", "16", "--efoldings", "0.01", "--rerun"])
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("no display") && err.contains("--rerun"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}
