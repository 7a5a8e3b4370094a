//! The `mpi` feature: `mpirun -n N sph CASE ...` gives the results of the same command run in
//! one process, bit for bit (the final state's checkpoint byte for byte, the JSON summary to
//! the last digit but for the wall times), and only rank 0 writes. Needs `mpirun` (OpenMPI) on
//! the path; built only with `--features mpi`.
#![cfg(feature = "mpi")]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A fresh folder for one test's runs.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("sph-mpi-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("a scratch folder");
    dir
}

/// `sph args...` in one process (`ranks` = None) or under `mpirun -n ranks`, in `dir`.
fn sph(dir: &Path, ranks: Option<usize>, args: &[&str]) -> Output {
    let bin = env!("CARGO_BIN_EXE_sph");
    let mut cmd = match ranks {
        None => Command::new(bin),
        Some(n) => {
            // Under a time limit: ranks that part ways wait for each other for ever.
            let mut c = Command::new("timeout");
            c.args(["300", "mpirun", "-n", &n.to_string(), "--oversubscribe", bin]);
            c
        }
    };
    // CI runs as root, which OpenMPI refuses unless told.
    cmd.args(args)
        .current_dir(dir)
        .env("OMPI_ALLOW_RUN_AS_ROOT", "1")
        .env("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
        .output()
        .expect("the binary (or mpirun) starts: is OpenMPI installed?")
}

/// The JSON summary without the keys that measure wall time, which differ from run to run.
fn summary_without_times(stdout: &[u8]) -> serde_json::Value {
    let mut v: serde_json::Value = serde_json::from_slice(stdout).expect("a JSON summary");
    fn strip(v: &mut serde_json::Value) {
        match v {
            serde_json::Value::Object(m) => {
                m.retain(|k, _| !(k.contains("wall") || k == "stages" || k.contains("_per_s")));
                m.values_mut().for_each(strip);
            }
            serde_json::Value::Array(a) => a.iter_mut().for_each(strip),
            _ => {}
        }
    }
    strip(&mut v);
    v
}

/// Runs `args` (a case with `--json`) serially and on each of `ranks`, and checks that every
/// run's final checkpoint and summary are the serial run's, and that the ranks kept halos
/// (`halo`) or every particle current.
fn same_as_serial(name: &str, args: &[&str], ranks: &[usize], halo: bool) {
    let dir = scratch(name);
    let run = |r: Option<usize>, out: &str| {
        let mut a = args.to_vec();
        a.extend(["--json", "--checkpoint", "--out", out]);
        let o = sph(&dir, r, &a);
        assert!(
            o.status.success(),
            "{out}: {}\n{}",
            o.status,
            String::from_utf8_lossy(&o.stderr)
        );
        o
    };
    let serial = run(None, "serial");
    let state = std::fs::read(dir.join("serial/checkpoint.bin")).expect("the serial checkpoint");
    let summary = summary_without_times(&serial.stdout);
    for &n in ranks {
        let out = format!("ranks{n}");
        let o = run(Some(n), &out);
        let other = std::fs::read(dir.join(&out).join("checkpoint.bin")).expect("the MPI checkpoint");
        assert_eq!(state.len(), other.len(), "{name}, {n} ranks: checkpoint sizes differ");
        let first = state.iter().zip(&other).position(|(a, b)| a != b);
        assert_eq!(
            first, None,
            "{name}, {n} ranks: the final states differ from byte {first:?}"
        );
        assert_eq!(
            summary_without_times(&o.stdout),
            summary,
            "{name}, {n} ranks: the summaries differ"
        );
        // One summary on stdout (rank 0's), and the ranks' timings on stderr.
        assert_eq!(
            String::from_utf8_lossy(&o.stdout).matches("\"case\"").count(),
            1,
            "{name}, {n} ranks"
        );
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(&format!("mpi: {n} ranks")), "{name}, {n} ranks: {err}");
        assert_eq!(
            err.matches("reads ").count(),
            if halo { n } else { 0 },
            "{name}, {n} ranks: halos expected {halo}: {err}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn two_and_three_ranks_give_the_serial_channel_bit_for_bit() {
    same_as_serial(
        "channel",
        &["poiseuille", "--resolution", "10", "--t-max", "1"],
        &[2, 3],
        true,
    );
}

#[test]
fn two_ranks_give_the_serial_refined_cylinder_bit_for_bit() {
    // Two particle spacings (the finer round the body), the inlet and outlet buffers, the
    // wall elements: 9,508 particles, 77 steps.
    same_as_serial(
        "cylinder",
        &["cylinder", "--re", "100", "--resolution", "8", "--t-max", "1"],
        &[2],
        true,
    );
}

#[test]
fn two_ranks_keep_the_serial_bits_under_damping_a_multistep_scheme_and_in_the_moving_frames() {
    // Halos: the damping's filter and the scheme's history are gathered with the state.
    same_as_serial(
        "steady",
        &[
            "cylinder",
            "--re",
            "40",
            "--resolution",
            "8",
            "--steady",
            "--integrator",
            "ab3",
            "--max-steps",
            "120",
        ],
        &[2],
        true,
    );
    // Moving particles: every particle current on every rank.
    same_as_serial(
        "cavity",
        &["cavity", "--frame", "ale", "--resolution", "16", "--t-max", "2"],
        &[2],
        false,
    );
    // A carried window that reverses (the oscillating cylinder's periodic box).
    same_as_serial(
        "oscillating",
        &["oscillating", "--resolution", "8", "--side", "10", "--max-steps", "60"],
        &[2],
        false,
    );
}

#[test]
fn a_run_restarted_on_two_ranks_goes_on_as_the_one_process_restart() {
    // A checkpoint holds the whole state, so a change of rank count at a restart changes
    // nothing: one process to t = 0.5, then on to t = 1 in one process and on two ranks.
    let dir = scratch("restart");
    let args = ["poiseuille", "--resolution", "10", "--json"];
    let half = sph(
        &dir,
        None,
        &[&args[..], &["--t-max", "0.5", "--checkpoint", "half.bin"]].concat(),
    );
    assert!(half.status.success(), "{}", String::from_utf8_lossy(&half.stderr));
    let on = |ranks: Option<usize>, out: &str| {
        let rest = ["--t-max", "1", "--restart", "half.bin", "--checkpoint", "--out", out];
        let o = sph(&dir, ranks, &[&args[..], &rest[..]].concat());
        assert!(o.status.success(), "{out}: {}", String::from_utf8_lossy(&o.stderr));
        (
            std::fs::read(dir.join(out).join("checkpoint.bin")).expect("a checkpoint"),
            summary_without_times(&o.stdout),
        )
    };
    let (one, one_summary) = on(None, "one");
    let (two, two_summary) = on(Some(2), "two");
    assert!(one == two, "the restarted states differ");
    assert_eq!(one_summary, two_summary);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn several_ranks_refuse_the_studies_the_recordings_and_bad_options_with_one_message() {
    let dir = scratch("refuse");
    let o = sph(&dir, Some(2), &["stress"]);
    assert_eq!(o.status.code(), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(err.matches("runs in one process").count(), 1, "{err}");
    // So do the recordings; and an option a case refuses is refused by every rank alike (rank
    // 0 alone refusing it would leave the others waiting for it).
    for (args, says) in [
        (
            &["poiseuille", "--resolution", "10", "--rerun"][..],
            "record a run of one process",
        ),
        (
            &["slot-erosion", "--checkpoint"],
            "is not available for the slot erosion test",
        ),
    ] {
        let o = sph(&dir, Some(2), args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert_eq!(err.matches(says).count(), 1, "{args:?}: {err}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
