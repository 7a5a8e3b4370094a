//! Long runs through the binary: a run stopped by SIGINT (a clean stop: checkpoint, outputs so
//! far, exit code 75) or killed by SIGKILL (only its periodic checkpoints are left), then
//! resumed with `--resume`, ends with the same summary and the same CSV files, bit for bit, as
//! the same run left alone; damaged, foreign and mismatched checkpoints are refused with exit
//! code 2.
#![cfg(unix)]

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

/// Keys whose values depend on the machine, the moment or the session, not on the
/// arithmetic: a moving frame's neighbour searches count those of the session, and a resumed
/// run searches afresh when it starts.
const UNTIMED: &[&str] = &["wall_time_s", "stages", "particle_steps_per_s", "neighbour_searches"];

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sph-resume-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn sph(args: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_sph"));
    c.args(args).arg("--json");
    c
}

fn output(mut c: Command) -> Output {
    c.output().expect("the binary runs")
}

fn json(out: &Output) -> Value {
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "stdout is not one JSON object ({e}); stderr: {}",
            String::from_utf8_lossy(&out.stderr)
        )
    })
}

fn untimed(mut v: Value) -> Value {
    if let Value::Object(m) = &mut v {
        for k in UNTIMED {
            m.remove(*k);
        }
    }
    v
}

/// The CSV files of a results folder, by name.
fn csvs(dir: &Path) -> Vec<(String, String)> {
    let mut files: Vec<(String, String)> = std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .filter(|e| e.path().extension().is_some_and(|x| x == "csv"))
        .filter(|e| e.file_name() != "stages.csv")
        .map(|e| {
            (
                e.file_name().to_string_lossy().into(),
                std::fs::read_to_string(e.path()).unwrap(),
            )
        })
        .collect();
    files.sort();
    assert!(!files.is_empty(), "no CSV files in {}", dir.display());
    files
}

fn checkpoints(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir.join("checkpoints"))
        .into_iter()
        .flatten()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "ckpt"))
        .collect();
    v.sort();
    v
}

/// Waits until `dir` holds at least `n` checkpoints (or the child has ended).
fn wait_for_checkpoints(child: &mut Child, dir: &Path, n: usize) {
    let start = Instant::now();
    while checkpoints(dir).len() < n {
        assert!(
            child.try_wait().unwrap().is_none(),
            "the run ended before writing {n} checkpoints: make it longer"
        );
        assert!(start.elapsed() < Duration::from_secs(300), "no checkpoint after 300 s");
        std::thread::sleep(Duration::from_millis(5));
    }
}

fn signal(child: &Child, sig: &str) {
    let ok = Command::new("kill")
        .args([sig, &child.id().to_string()])
        .status()
        .unwrap()
        .success();
    assert!(ok, "kill {sig} failed");
}

/// The uninterrupted run of `args` in `plain`, then the same run with a checkpoint `every` so
/// often, stopped by `sig` after `n` checkpoints and resumed, in `stopped`: the same summary and
/// CSV files.
fn interrupted_and_resumed_is_the_run_left_alone(args: &[&str], every: &str, name: &str, sig: &str, n: usize) {
    let (plain, stopped) = (scratch(&format!("{name}-plain")), scratch(&format!("{name}-stopped")));
    let p = plain.to_str().unwrap();
    let reference = output({
        let mut c = sph(args);
        c.args(["--out", p]);
        c
    });
    assert!(
        reference.status.success(),
        "{}",
        String::from_utf8_lossy(&reference.stderr)
    );
    let s = stopped.to_str().unwrap();
    let mut child = sph(args)
        .args(["--out", s, "--checkpoint-every", every])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    wait_for_checkpoints(&mut child, &stopped, n);
    signal(&child, sig);
    let first = child.wait_with_output().unwrap();
    if sig == "-INT" {
        assert_eq!(
            first.status.code(),
            Some(75),
            "{}",
            String::from_utf8_lossy(&first.stderr)
        );
        assert_eq!(json(&first)["regime"], "interrupted");
        assert!(String::from_utf8_lossy(&first.stderr).contains("--resume"));
    } else {
        assert_eq!(first.status.code(), None, "SIGKILL ends the process");
    }
    let resumed = output({
        let mut c = sph(args);
        c.args(["--resume", s]);
        c
    });
    assert!(resumed.status.success(), "{}", String::from_utf8_lossy(&resumed.stderr));
    let (a, b) = (untimed(json(&reference)), untimed(json(&resumed)));
    assert_ne!(a["steps"], Value::Null);
    assert_eq!(a, b, "{name}: the resumed summary differs");
    assert_eq!(csvs(&plain), csvs(&stopped), "{name}: the resumed CSV files differ");
    assert!(
        checkpoints(&stopped).len() <= 2,
        "only the last two checkpoints are kept"
    );
    let _ = std::fs::remove_dir_all(&plain);
    let _ = std::fs::remove_dir_all(&stopped);
}

/// A short channel that runs for about 2 s on one core (2,700 steps: the tolerance keeps the
/// steady-state stop away). `--t-max` comes last.
const POISEUILLE: &[&str] = &[
    "poiseuille",
    "--resolution",
    "8",
    "--length",
    "3",
    "--measure-at",
    "0.5",
    "--steady-tol",
    "1e-14",
    "--t-max",
    "25",
];

/// A very coarse cylinder (8,000 particles, 57 steps, about a second).
const CYLINDER: &[&str] = &["cylinder", "--re", "40", "--resolution", "4", "--t-end", "1.5"];

#[test]
fn poiseuille_stopped_by_sigint_or_killed_and_resumed_is_bit_identical() {
    interrupted_and_resumed_is_the_run_left_alone(POISEUILLE, "2", "poiseuille-int", "-INT", 1);
    interrupted_and_resumed_is_the_run_left_alone(POISEUILLE, "2", "poiseuille-kill", "-KILL", 2);
}

#[test]
fn cylinder_stopped_by_sigint_and_resumed_is_bit_identical() {
    interrupted_and_resumed_is_the_run_left_alone(CYLINDER, "0.2", "cylinder-int", "-INT", 1);
}

/// A coarse cavity whose lid ramp lasts most of the run (1,700 steps, under a second): a stop
/// lands in the ramp, where the lid speed is set every 5 steps and must come back from the
/// checkpoint, not from the time of the resumed step.
const CAVITY: &[&str] = &["cavity", "--resolution", "16", "--ramp", "10", "--t-max", "12"];

#[test]
fn cavity_stopped_during_the_lid_ramp_and_resumed_is_bit_identical() {
    interrupted_and_resumed_is_the_run_left_alone(CAVITY, "2", "cavity-int", "-INT", 1);
    interrupted_and_resumed_is_the_run_left_alone(CAVITY, "2", "cavity-kill", "-KILL", 2);
}

/// A Taylor-Green vortex over three e-folding times (about 1,300 steps, a second).
const TAYLOR_GREEN: &[&str] = &["taylor-green", "--resolution", "24", "--efoldings", "3"];

#[test]
fn taylor_green_stopped_by_sigint_and_resumed_is_bit_identical() {
    interrupted_and_resumed_is_the_run_left_alone(TAYLOR_GREEN, "0.5", "taylor-green-int", "-INT", 1);
}

/// The oscillating cylinder at D/8 in a 10 D box over six periods (about 1,400 steps, a
/// second or two): its window moves back and forth with the body, and its force history, in
/// the checkpoint, makes the per-period coefficients.
const OSCILLATING: &[&str] = &["oscillating", "--resolution", "8", "--side", "10", "--periods", "6"];

#[test]
fn oscillating_cylinder_stopped_by_sigint_and_resumed_is_bit_identical() {
    interrupted_and_resumed_is_the_run_left_alone(OSCILLATING, "5", "oscillating-int", "-INT", 1);
}

/// The settling disc at d/6 in a channel 3 d wide and 8 d high, stopped at 4 d/U (414 steps,
/// two seconds): a free body, whose coordinates and velocity the checkpoint holds with the
/// fluid's state.
const SETTLING: &[&str] = &[
    "settling",
    "--re",
    "5",
    "--resolution",
    "6",
    "--width",
    "3",
    "--height",
    "8",
    "--stop",
    "0.5",
    "--t-max",
    "4",
];

#[test]
fn settling_disc_stopped_by_sigint_or_killed_and_resumed_is_bit_identical() {
    interrupted_and_resumed_is_the_run_left_alone(SETTLING, "1", "settling-int", "-INT", 1);
    interrupted_and_resumed_is_the_run_left_alone(SETTLING, "1", "settling-kill", "-KILL", 2);
}

/// A Poiseuille run of `t_max` with periodic checkpoints in `dir`.
fn checkpointed(dir: &Path, t_max: &str) -> Output {
    let mut args = POISEUILLE.to_vec();
    *args.last_mut().unwrap() = t_max;
    let out = output({
        let mut c = sph(&args);
        c.args(["--out", dir.to_str().unwrap(), "--checkpoint-every", "1"]);
        c
    });
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    out
}

fn resume_error(args: &[&str], dir: &Path) -> String {
    let out = output({
        let mut c = sph(args);
        c.args(["--resume", dir.to_str().unwrap()]);
        c
    });
    assert_eq!(out.status.code(), Some(2), "{}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stderr).into_owned()
}

#[test]
fn damaged_foreign_and_mismatched_checkpoints_are_refused_or_passed_over() {
    let dir = scratch("bad");
    checkpointed(&dir, "3");
    let files = checkpoints(&dir);
    assert_eq!(files.len(), 2, "the last two are kept: {files:?}");
    // Other parameters: refused, naming the key.
    let mut other = POISEUILLE.to_vec();
    *other.last_mut().unwrap() = "3";
    other.extend(["--re", "50"]);
    let e = resume_error(&other, &dir);
    assert!(e.contains("re: checkpoint 100.0, this run 50.0"), "{e}");
    // Another case.
    let e = resume_error(CYLINDER, &dir);
    assert!(e.contains("poiseuille case"), "{e}");
    // A truncated latest checkpoint: the earlier one is taken, with a warning.
    let latest = files.last().unwrap();
    let bytes = std::fs::read(latest).unwrap();
    std::fs::write(latest, &bytes[..bytes.len() / 2]).unwrap();
    let mut longer = POISEUILLE.to_vec();
    *longer.last_mut().unwrap() = "4";
    let out = output({
        let mut c = sph(&longer);
        c.args(["--resume", dir.to_str().unwrap()]);
        c
    });
    let stderr = String::from_utf8_lossy(&out.stderr);
    // (--t-max differs from the checkpoint's run: refused, after passing over the damaged file.)
    assert!(stderr.contains("not usable") && stderr.contains("checksum"), "{stderr}");
    assert!(stderr.contains("t_max: checkpoint 3.0, this run 4.0"), "{stderr}");
    // Only damaged or foreign-format files: refused.
    let earlier = &files[0];
    let mut v9 = std::fs::read(earlier).unwrap();
    v9[7] = b'9';
    std::fs::write(earlier, &v9).unwrap();
    let e = resume_error(POISEUILLE, &dir);
    assert!(e.contains("no usable checkpoint") && e.contains("format '9'"), "{e}");
    // No checkpoints at all.
    let e = resume_error(POISEUILLE, &dir.join("nothing-here"));
    assert!(e.contains("no checkpoint-*.ckpt files"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn resume_and_restart_together_and_bad_intervals_are_refused() {
    let out = output(sph(&["poiseuille", "--resume", "a", "--restart", "b"]));
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("give one"));
    // Every case reads its checkpoints the same way: a folder without any is refused.
    for case in ["cavity", "taylor-green", "cylinder"] {
        let out = output(sph(&[case, "--resume", "nowhere-at-all"]));
        assert_eq!(out.status.code(), Some(2), "{case}");
        assert!(
            String::from_utf8_lossy(&out.stderr).contains("no checkpoint-*.ckpt files"),
            "{case}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    for bad in ["0", "-1", "nan"] {
        let out = output(sph(&["poiseuille", "--checkpoint-every", bad]));
        assert_eq!(out.status.code(), Some(2), "--checkpoint-every {bad}");
        assert!(String::from_utf8_lossy(&out.stderr).contains("checkpoint-every"));
    }
}

/// A Taylor-Green scene writing into `dir` (a checkpoint every 0.5 L/U).
fn vortex_scene(dir: &Path) -> PathBuf {
    let text = format!(
        "case = \"taylor-green\"\n[parameters]\nresolution = 24\nefoldings = 3.0\n\
         [output]\ndir = \"{}\"\ncheckpoint_every = 0.5\n",
        dir.display()
    );
    std::fs::create_dir_all(dir).unwrap();
    let path = dir.with_extension("toml");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn a_scene_stopped_by_sigint_resumes_with_sph_run_resume() {
    let (plain, stopped) = (scratch("scene-plain"), scratch("scene-stopped"));
    let (a, b) = (vortex_scene(&plain), vortex_scene(&stopped));
    let reference = output(sph(&["run", a.to_str().unwrap()]));
    assert!(
        reference.status.success(),
        "{}",
        String::from_utf8_lossy(&reference.stderr)
    );
    let mut child = sph(&["run", b.to_str().unwrap()])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    wait_for_checkpoints(&mut child, &stopped, 1);
    signal(&child, "-INT");
    let first = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&first.stderr);
    assert_eq!(first.status.code(), Some(75), "{err}");
    // The hint is the scene's way to go on, not a flag the scene command does not take.
    assert!(err.contains(&format!("sph run {} --resume", b.display())), "{err}");
    let resumed = output(sph(&["run", b.to_str().unwrap(), "--resume"]));
    assert!(resumed.status.success(), "{}", String::from_utf8_lossy(&resumed.stderr));
    assert_eq!(untimed(json(&reference)), untimed(json(&resumed)));
    assert_eq!(csvs(&plain), csvs(&stopped));
    for d in [&plain, &stopped] {
        let _ = std::fs::remove_dir_all(d);
        let _ = std::fs::remove_file(d.with_extension("toml"));
    }
}
