//! The book against the binary: the small run that `book/src/getting-started.md` documents
//! (`sph poiseuille --resolution 10`) must print the sample output the chapter shows, and the
//! H/10 row of the convergence table in `book/src/poiseuille.md` must give that run's errors.
//! A change that moves these numbers must update the book with it. Only the wall time, the
//! rate of particle-steps and the shares of the right-hand-side stages, which no two runs
//! share, are not compared.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The command the chapter documents, as it writes it after `cargo run --release -p cli --`.
const DOCUMENTED: &str = "poiseuille --resolution 10";

fn chapter(name: &str) -> String {
    let path: PathBuf = Path::new(env!("CARGO_MANIFEST_DIR")).join("../book/src").join(name);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The lines of the first ```text block after the line that holds `command`.
fn sample_after(text: &str, command: &str) -> Vec<String> {
    let mut lines = text.lines().skip_while(|l| !l.contains(command));
    assert!(lines.next().is_some(), "the chapter no longer shows `{command}`");
    lines
        .skip_while(|l| l.trim() != "```text")
        .skip(1)
        .take_while(|l| l.trim() != "```")
        .map(|l| l.trim_end().to_string())
        .collect()
}

/// A line without the fields that change from run to run: the wall time (first field of the
/// line that starts with it) and the rate (its last field); the stage timings entirely.
fn untimed(line: &str) -> String {
    if line.starts_with("right-hand-side stages:") {
        "right-hand-side stages:".to_string()
    } else if line.starts_with("wall time") {
        let fields: Vec<&str> = line.split(", ").collect();
        fields[1..fields.len() - 1].join(", ")
    } else {
        line.to_string()
    }
}

#[test]
fn the_getting_started_sample_and_the_h10_row_are_what_the_binary_prints() {
    let out = std::env::temp_dir().join(format!("sph-book-{}", std::process::id()));
    let run = Command::new(env!("CARGO_BIN_EXE_sph"))
        .args(DOCUMENTED.split(' '))
        .arg("--out")
        .arg(&out)
        .output()
        .expect("the binary runs");
    assert!(
        run.status.success(),
        "sph {DOCUMENTED} failed: {}",
        String::from_utf8_lossy(&run.stderr)
    );
    let printed: Vec<String> = String::from_utf8_lossy(&run.stdout)
        .lines()
        .map(|l| untimed(l.trim_end()))
        .collect();

    let sample = sample_after(&chapter("getting-started.md"), &format!("-- {DOCUMENTED}"));
    assert!(sample.len() >= 5, "the sample output is too short: {sample:?}");
    for line in &sample {
        assert!(
            printed.contains(&untimed(line)),
            "getting-started.md shows\n  {line}\nbut `sph {DOCUMENTED}` printed\n  {}",
            printed.join("\n  ")
        );
    }

    // The convergence table: | H/10 | 1,000 | f_D % | dp12 % | profile % | steps | t | ...
    let summary: Value = serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let text = chapter("poiseuille.md");
    let row: Vec<&str> = text
        .lines()
        .find(|l| l.starts_with("| H/10 |"))
        .expect("poiseuille.md has an H/10 row")
        .split('|')
        .map(str::trim)
        .collect();
    let percent = |key: &str| format!("{:.2} %", 100.0 * summary[key].as_f64().unwrap());
    assert_eq!(row[3], percent("f_d_error"), "f_D error of the H/10 row");
    assert_eq!(row[4], percent("dp12_error"), "dp12 error of the H/10 row");
    assert_eq!(row[5], percent("profile_max_error"), "profile error of the H/10 row");
    assert_eq!(row[6], summary["steps"].to_string(), "steps of the H/10 row");
    let _ = std::fs::remove_dir_all(&out);
}
