//! Scene files through the `sph` binary: every bad scene in `tests/scenes/bad/` exits with
//! code 2 and a message naming the key (and its line) given in the file's first line; the
//! shipped scenes in `cases/` are the subcommands' defaults (the Re = 40 one with a fixed
//! length); a tiny scene and the equivalent subcommand give the same numbers.

use cli::cases::beltrami::Beltrami;
use cli::cases::cavity::Cavity;
use cli::cases::cylinder::{Cylinder, Shape};
use cli::cases::erosion::{HoleErosion, SlotErosion};
use cli::cases::oscillating::Oscillating;
use cli::cases::pipe::Pipe;
use cli::cases::poiseuille::Poiseuille;
use cli::cases::settling::Settling;
use cli::cases::sphere::Sphere;
use cli::cases::taylor_green::TaylorGreen;
use cli::cases::towed::Towed;
use cli::models::{FrameChoice, ModelChoice, WallSweepChoice};
use cli::scene::{CaseSpec, Spec};
use std::path::{Path, PathBuf};
use std::process::Command;

/// Runs the binary in the temporary directory, so that a case's default results folder
/// (`out/...`) lands there and not in the source tree.
fn sph(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_sph"))
        .args(args)
        .current_dir(std::env::temp_dir())
        .output()
        .expect("the binary runs")
}

fn manifest_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sph-scenes-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// `# expect: KEY [line N]` from the first line.
fn expectation(path: &Path) -> (String, Option<usize>) {
    let bytes = std::fs::read(path).unwrap();
    let first = String::from_utf8_lossy(&bytes).lines().next().unwrap_or("").to_string();
    let rest = first
        .strip_prefix("# expect: ")
        .unwrap_or_else(|| panic!("{}: first line must be `# expect: KEY [line N]`", path.display()));
    let mut words = rest.split_whitespace();
    let key = words.next().expect("a key").to_string();
    let line = match (words.next(), words.next()) {
        (Some("line"), Some(n)) => Some(n.parse().expect("a line number")),
        (None, _) => None,
        _ => panic!("{}: bad expectation {rest:?}", path.display()),
    };
    (key, line)
}

#[test]
fn every_bad_scene_exits_with_code_2_naming_the_key_and_its_line() {
    let dir = manifest_dir().join("tests/scenes/bad");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 30, "only {} bad scenes", files.len());
    let mut failures = Vec::new();
    for f in &files {
        let (key, line) = expectation(f);
        let out = sph(&["run", f.to_str().unwrap()]);
        let err = String::from_utf8_lossy(&out.stderr).to_string();
        let named = if key.contains('.') || key.chars().all(|c| c.is_ascii_lowercase() || c == '_') {
            err.contains(&format!("key `{key}`"))
        } else {
            err.contains(&key)
        };
        let lined = line.is_none_or(|n| err.contains(&format!("line {n}:")));
        if out.status.code() != Some(2) || err.contains("panicked") || !named || !lined {
            failures.push(format!(
                "{}: exit {:?}, expected key {key} line {line:?}:\n{err}",
                f.file_name().unwrap().to_string_lossy(),
                out.status.code()
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} bad scenes:\n{}",
        failures.len(),
        files.len(),
        failures.join("\n")
    );
}

#[test]
fn an_unreadable_scene_file_exits_with_code_2() {
    let dir = temp_dir("unreadable");
    for path in [dir.join("no-such-scene.toml"), dir.clone()] {
        let out = sph(&["run", path.to_str().unwrap()]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(
            err.contains("cannot read the scene file") && !err.contains("panicked"),
            "{err}"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_shipped_scenes_are_the_subcommands_defaults() {
    let load = |name: &str| Spec::load(&manifest_dir().join("../cases").join(name)).unwrap();
    let cyl = |shape, re| Cylinder {
        shape,
        re,
        ..Cylinder::default()
    };
    for (file, case) in [
        ("poiseuille.toml", CaseSpec::Poiseuille(Poiseuille::default())),
        ("taylor-green.toml", CaseSpec::TaylorGreen(TaylorGreen::default())),
        (
            "cylinder-re40.toml",
            CaseSpec::Cylinder(Cylinder {
                t_end: Some(60.0),
                ..cyl(Shape::Circle, 40.0)
            }),
        ),
        ("cylinder-re100.toml", CaseSpec::Cylinder(cyl(Shape::Circle, 100.0))),
        ("cylinder-re1000.toml", CaseSpec::Cylinder(cyl(Shape::Circle, 1000.0))),
        ("square-re100.toml", CaseSpec::Cylinder(cyl(Shape::Square, 100.0))),
        ("cavity-re100.toml", CaseSpec::Cavity(Cavity::default())),
        ("beltrami.toml", CaseSpec::Beltrami(Beltrami::default())),
        ("pipe.toml", CaseSpec::Pipe(Pipe::default())),
        ("sphere.toml", CaseSpec::Sphere(Sphere::default())),
        ("settling.toml", CaseSpec::Settling(Settling::default())),
        ("oscillating.toml", CaseSpec::Oscillating(Oscillating::default())),
        ("slot-erosion.toml", CaseSpec::SlotErosion(SlotErosion::default())),
        ("hole-erosion.toml", CaseSpec::HoleErosion(HoleErosion::default())),
        (
            "slot-erosion-weak-layer.toml",
            CaseSpec::SlotErosion(SlotErosion {
                weak_layer: 0.25,
                stop: Some(1.5),
                ..SlotErosion::default()
            }),
        ),
        (
            "slot-erosion-open.toml",
            CaseSpec::SlotErosion(SlotErosion {
                open: true,
                ..SlotErosion::default()
            }),
        ),
        (
            "towed-re100.toml",
            CaseSpec::Towed(Towed {
                cylinder: cyl(Shape::Circle, 100.0),
            }),
        ),
    ] {
        let spec = load(file);
        assert_eq!(spec.case, case, "{file}");
        // The scenes name the frame (and the settling disc's the wall sweep) that the
        // subcommands take without a flag.
        let mut models = spec.models;
        let (frame, sweep) = (models.frame.take(), models.ale.wall_sweep.take());
        assert_eq!(models, ModelChoice::default(), "{file}");
        let moving = matches!(
            case,
            CaseSpec::Settling(_) | CaseSpec::SlotErosion(_) | CaseSpec::HoleErosion(_)
        );
        let expected = match case {
            CaseSpec::Settling(_) | CaseSpec::SlotErosion(_) | CaseSpec::HoleErosion(_) => FrameChoice::Ale,
            CaseSpec::Towed(_) | CaseSpec::Oscillating(_) => FrameChoice::Carried,
            _ => FrameChoice::Eulerian,
        };
        assert_eq!(frame, Some(expected), "{file}");
        assert_eq!(sweep, moving.then_some(WallSweepChoice::Normal), "{file}");
        assert!(spec.warnings.is_empty(), "{file}: {:?}", spec.warnings);
    }
    assert_eq!(load("cylinder-re40.toml").out, Some("out/cylinder-circle-re40".into()));
    assert_eq!(load("cavity-re100.toml").out, Some("out/cavity-re100-n50".into()));
    assert_eq!(load("pipe.toml").out, Some("out/pipe-re100-n12".into()));
    assert_eq!(load("sphere.toml").out, Some("out/sphere-re100-n12".into()));
    assert_eq!(load("oscillating.toml").out, Some("out/oscillating-re100-kc5".into()));
}

/// The JSON summary with the wall-clock fields (which differ between any two runs) zeroed.
/// The report with every timing (wall time, throughput, the stages' seconds) set to 0.
fn without_timings(json: &str) -> String {
    let mut s = json.trim().to_string();
    for key in ["\"wall_time_s\":", "\"particle_steps_per_s\":", "\"seconds\":"] {
        assert!(s.contains(key), "no {key} in {json}");
        let mut from = 0;
        while let Some(at) = s[from..].find(key) {
            let start = from + at + key.len();
            let end = start + s[start..].find([',', '}']).unwrap();
            s.replace_range(start..end, "0");
            from = start;
        }
    }
    s
}

fn json_of(args: &[&str]) -> String {
    let out = sph(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn a_tiny_scene_and_the_subcommand_give_the_same_numbers() {
    let dir = temp_dir("same");
    let a = dir.join("scene-out");
    let b = dir.join("sub-out");
    let scene = dir.join("tiny.toml");
    std::fs::write(
        &scene,
        format!(
            "case = \"poiseuille\"\n[parameters]\nre = 50.0\nc0_over_u = 12.0\ncfl = 0.6\nresolution = 6\n\
             length = 5.0\nmeasure_at = 2.0\nt_max = 0.4\n[models]\nriemann = \"acoustic\"\n\
             viscosity = \"morris\"\n[output]\ndir = {:?}\n",
            a.to_str().unwrap()
        ),
    )
    .unwrap();
    let from_scene = json_of(&["run", scene.to_str().unwrap(), "--json"]);
    let from_sub = json_of(&[
        "poiseuille",
        "--re",
        "50",
        "--c0-over-u",
        "12",
        "--riemann",
        "acoustic",
        "--viscosity",
        "morris",
        "--cfl",
        "0.6",
        "--resolution",
        "6",
        "--length",
        "5",
        "--measure-at",
        "2",
        "--t-max",
        "0.4",
        "--json",
        "--out",
        b.to_str().unwrap(),
    ]);
    assert!(from_scene.contains("\"steps\":"), "{from_scene}");
    assert_eq!(without_timings(&from_scene), without_timings(&from_sub));
    for f in ["monitors.csv", "profile.csv"] {
        assert_eq!(
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
            "{f} differs"
        );
    }

    let tg = dir.join("tg.toml");
    std::fs::write(
        &tg,
        "case = \"taylor-green\"\n[parameters]\nre = 100.0\nresolution = 12\nefoldings = 0.05\n",
    )
    .unwrap();
    let from_scene = json_of(&["run", tg.to_str().unwrap(), "--json"]);
    let from_sub = json_of(&["taylor-green", "--resolution", "12", "--efoldings", "0.05", "--json"]);
    assert_eq!(without_timings(&from_scene), without_timings(&from_sub));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn set_and_out_override_a_shipped_scene_as_the_same_keys_in_the_file_would() {
    let dir = temp_dir("set");
    let (a, b) = (dir.join("set-out"), dir.join("file-out"));
    let shipped = manifest_dir().join("../cases/poiseuille.toml");
    let text = std::fs::read_to_string(&shipped).unwrap();
    // The same run written into a copy of the file: new values in place, a new key in [parameters].
    let edited = text
        .replace("resolution = 40 ", "resolution = 6 ")
        .replace("t_max = 60.0 ", "t_max = 0.3 ")
        .replace("riemann = \"low-dissipation\"", "riemann = \"acoustic\"")
        .replace("[parameters]\n", "[parameters]\ncfl = 0.6\n")
        .replace("dir = \"out/poiseuille\"", &format!("dir = {:?}", b.to_str().unwrap()));
    assert!(edited.contains("resolution = 6 ") && edited.contains("t_max = 0.3 "));
    let copy = dir.join("edited.toml");
    std::fs::write(&copy, edited).unwrap();
    let from_set = json_of(&[
        "run",
        shipped.to_str().unwrap(),
        "--set",
        "parameters.resolution=6",
        "--set",
        "parameters.t_max=0.3",
        "--set",
        "models.riemann=acoustic",
        "--set",
        "parameters.cfl=0.6",
        "--out",
        a.to_str().unwrap(),
        "--json",
    ]);
    let from_file = json_of(&["run", copy.to_str().unwrap(), "--json"]);
    assert!(from_set.contains("\"resolution\":6"), "{from_set}");
    assert_eq!(without_timings(&from_set), without_timings(&from_file));
    assert_eq!(
        std::fs::read(a.join("monitors.csv")).unwrap(),
        std::fs::read(b.join("monitors.csv")).unwrap()
    );
    // A bad override is named as such, with exit code 2; an error elsewhere keeps its line.
    for (set, says) in [
        ("parameters.resolution=six", "(set by --set parameters.resolution=six)"),
        ("parameters.resolutio=6", "unknown field `resolutio`"),
        ("parameters", "expected key=value"),
        ("models=1", "is a table"),
    ] {
        let out = sph(&["run", shipped.to_str().unwrap(), "--set", set]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{set}: {err}");
        assert!(err.contains(says), "{set}: {err}");
    }
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, "case = \"poiseuille\"\n[parameters]\nre = -1.0\n").unwrap();
    let out = sph(&["run", bad.to_str().unwrap(), "--set", "parameters.resolution=6"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("line 3") && err.contains("parameters.re"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn poiseuille_snapshots_and_a_restart_from_its_checkpoint() {
    let dir = temp_dir("restart");
    let out = dir.join("out");
    let scene = |t_max: f64, restart: Option<&Path>| {
        let mut s = String::from("case = \"poiseuille\"\n");
        if let Some(p) = restart {
            s += &format!("restart = {:?}\n", p.to_str().unwrap());
        }
        s += &format!("[parameters]\nre = 100.0\nresolution = 4\nlength = 3.0\nmeasure_at = 0.5\nt_max = {t_max}\n");
        s += &format!(
            "[output]\ndir = {:?}\nsnapshots = 5\ncheckpoint = true\n",
            out.to_str().unwrap()
        );
        s
    };
    let first = dir.join("first.toml");
    std::fs::write(&first, scene(0.3, None)).unwrap();
    json_of(&["run", first.to_str().unwrap(), "--json"]);
    let pvd = std::fs::read_to_string(out.join("snapshots/snapshots.pvd")).unwrap();
    let vtu = out.join("snapshots/snapshot-00000005.vtu");
    let snap = sph_io::vtk::Snapshot::read(&vtu).unwrap();
    assert!(
        pvd.contains("snapshot-00000000.vtu") && pvd.contains("snapshot-00000005.vtu"),
        "{pvd}"
    );
    let rho = snap.scalar_field("density").unwrap();
    assert!(
        !rho.is_empty() && rho.iter().all(|r| (r / 1000.0 - 1.0).abs() < 0.05),
        "{rho:?}"
    );
    // The collection ends at the run's final time, t_max = 0.3 H/U, whether or not its last
    // step was due.
    let last: f64 = pvd
        .lines()
        .rev()
        .find_map(|l| l.split("timestep=\"").nth(1))
        .and_then(|t| t.split('"').next())
        .unwrap()
        .parse()
        .unwrap();
    assert!((last - 0.3).abs() < 1e-9, "the last snapshot at {last} H/U:\n{pvd}");
    // The channel's walls, normals out of the fluid: down at y = 0, up at y = H.
    let walls = sph_io::vtk::Snapshot::read(&out.join("snapshots/walls.vtu")).unwrap();
    let normals = walls.vector_field("normal").unwrap();
    assert!(!walls.points.is_empty());
    for (p, n) in walls.points.iter().zip(normals) {
        let below = p[1] < 0.0125;
        assert_eq!(n[1], if below { -1.0 } else { 1.0 }, "{p:?}: {n:?}");
    }
    let saved = sph_io::checkpoint::load::<2>(&out.join("checkpoint.bin")).unwrap();
    let steps_first = saved.checkpoint.step;
    assert!(steps_first > 10);

    let ckpt = dir.join("first.bin");
    std::fs::rename(out.join("checkpoint.bin"), &ckpt).unwrap();
    let second = dir.join("second.toml");
    std::fs::write(&second, scene(0.6, Some(&ckpt))).unwrap();
    let restarted = json_of(&["run", second.to_str().unwrap(), "--json"]);
    let end = sph_io::checkpoint::load::<2>(&out.join("checkpoint.bin")).unwrap();
    let straight = dir.join("straight.toml");
    std::fs::write(&straight, scene(0.6, None)).unwrap();
    let whole = json_of(&["run", straight.to_str().unwrap(), "--json"]);
    // The restarted run goes on from the checkpoint's step and time to the same end. (The
    // first run's last step was cut short to land on its t_max, so the two runs do not take
    // the same steps: the bit-exact restart is tested step for step in sph-io.)
    let num = |j: &str, key: &str| -> f64 {
        let k = j.find(&format!("\"{key}\":")).unwrap() + key.len() + 3;
        j[k..].split([',', '}']).next().unwrap().parse().unwrap()
    };
    assert_eq!(end.checkpoint.step, steps_first + num(&restarted, "steps") as u64);
    assert!((num(&whole, "steps") - num(&restarted, "steps") - steps_first as f64).abs() <= 1.0);
    assert_eq!(num(&restarted, "t_end"), num(&whole, "t_end"));
    let (a, b) = (num(&restarted, "f_d"), num(&whole, "f_d"));
    assert!((a / b - 1.0).abs() < 1e-3, "f_d {a} after a restart, {b} straight");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_scene_key_the_run_does_not_use_is_named_with_its_line() {
    let dir = temp_dir("unused");
    let scene = dir.join("square.toml");
    std::fs::write(
        &scene,
        "case = \"cylinder\"\n[parameters]\nshape = \"square\"\nresolution = 4\nlayers = 3\nmax_steps = 2\n",
    )
    .unwrap();
    let out_dir = dir.join("out");
    let run = |extra: &[&str]| {
        let mut args = vec!["run", scene.to_str().unwrap(), "--out", out_dir.to_str().unwrap()];
        args.extend_from_slice(extra);
        let out = sph(&args);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        String::from_utf8_lossy(&out.stderr)
            .lines()
            .filter(|l| l.starts_with("warning:"))
            .map(String::from)
            .collect::<Vec<_>>()
    };
    let w = run(&[]);
    assert!(
        w.len() == 1 && w[0].contains("line 5") && w[0].contains("parameters.layers"),
        "{w:?}"
    );
    let w = run(&["--set", "parameters.shape=circle"]);
    assert!(w.is_empty(), "{w:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}
