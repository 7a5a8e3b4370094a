//! Golden runs: the `sph` binary's results against runs of the code as it stood before the
//! rebuild of issue 21 (commit 5fc1f72), stored in `tests/golden/`. Every number of the stored
//! JSON summaries and every column of the stored CSV files must come out with the same digits
//! (serde writes the shortest representation that reads back to the same bits, so equal text
//! is equal bits); only wall times and rates, which no two runs share, are skipped. Keys and
//! columns the new code adds are allowed.
//!
//! The three runs: the default `sph poiseuille` (Re 100, H/40), the default
//! `sph taylor-green` (Re 100, 64 x 64) and a coarse cylinder, `sph cylinder --re 100
//! --resolution 10 --t-end 20`.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

/// Keys whose values depend on the machine and the moment, not on the arithmetic.
const UNTIMED: &[&str] = &[
    "wall_time_s",
    "stages",
    "particle_steps_per_s",
    "pair_interactions_per_s",
];

fn golden(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden").join(name)
}

/// Runs `sph ARGS --json` and returns the parsed summary from stdout.
fn run_json(args: &[&str]) -> Value {
    let out = Command::new(env!("CARGO_BIN_EXE_sph"))
        .args(args)
        .arg("--json")
        .output()
        .expect("the binary runs");
    assert!(
        out.status.success(),
        "sph {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("stdout is one JSON object")
}

/// Every key of `old` (recursively) is in `new` with the same value, but the untimed ones.
fn same_values(old: &Value, new: &Value, at: &str, diffs: &mut Vec<String>) {
    match (old, new) {
        (Value::Object(a), Value::Object(b)) => {
            for (k, v) in a {
                if UNTIMED.contains(&k.as_str()) {
                    continue;
                }
                match b.get(k) {
                    Some(w) => same_values(v, w, &format!("{at}.{k}"), diffs),
                    None => diffs.push(format!("{at}.{k}: missing")),
                }
            }
        }
        (Value::Array(a), Value::Array(b)) if a.len() == b.len() => {
            for (i, (v, w)) in a.iter().zip(b).enumerate() {
                same_values(v, w, &format!("{at}[{i}]"), diffs);
            }
        }
        _ if old == new => {}
        _ => diffs.push(format!("{at}: stored {old}, now {new}")),
    }
}

/// Every column of the stored CSV file is in the new one with the same text in every row.
fn same_columns(old: &Path, new: &Path, diffs: &mut Vec<String>) {
    let read = |p: &Path| std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    let (a, b) = (read(old), read(new));
    let table = |s: &str| -> Vec<Vec<String>> {
        s.lines()
            .filter(|l| !l.starts_with('#'))
            .map(|l| l.split(',').map(str::to_string).collect())
            .collect()
    };
    let (a, b) = (table(&a), table(&b));
    let name = old.file_name().unwrap().to_string_lossy().to_string();
    if a.len() != b.len() {
        diffs.push(format!("{name}: {} rows stored, {} now", a.len(), b.len()));
        return;
    }
    for (j, col) in a[0].iter().enumerate() {
        let Some(k) = b[0].iter().position(|c| c == col) else {
            diffs.push(format!("{name}: column {col} missing"));
            continue;
        };
        if let Some(r) = (1..a.len()).find(|&r| a[r].get(j) != b[r].get(k)) {
            diffs.push(format!(
                "{name}: column {col}, row {r}: stored {:?}, now {:?}",
                a[r].get(j),
                b[r].get(k)
            ));
        }
    }
}

/// Runs one case into a fresh output folder and compares it with `tests/golden/NAME`.
fn check(name: &str, args: &[&str], csv: &[&str], writes_out: bool) {
    let out = std::env::temp_dir().join(format!("sph-golden-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let out_s = out.to_string_lossy().to_string();
    let mut all: Vec<&str> = args.to_vec();
    if writes_out {
        all.extend(["--out", &out_s]);
    }
    let now = run_json(&all);
    let dir = golden(name);
    let stored: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).expect("stored summary")).unwrap();
    let mut diffs = Vec::new();
    same_values(&stored, &now, name, &mut diffs);
    for f in csv {
        same_columns(&dir.join(f), &out.join(f), &mut diffs);
    }
    let _ = std::fs::remove_dir_all(&out);
    assert!(
        diffs.is_empty(),
        "{name} differs from the stored run:\n{}",
        diffs.join("\n")
    );
}

#[test]
fn default_poiseuille_matches_the_stored_run() {
    check("poiseuille", &["poiseuille"], &["monitors.csv", "profile.csv"], true);
}

#[test]
fn default_taylor_green_matches_the_stored_run() {
    check("taylor-green", &["taylor-green"], &[], true);
}

#[test]
fn coarse_cylinder_at_re_100_matches_the_stored_run() {
    check(
        "cylinder-re100-d10",
        &["cylinder", "--re", "100", "--resolution", "10", "--t-end", "20"],
        &["forces.csv", "cp.csv"],
        true,
    );
}
