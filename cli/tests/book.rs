//! The book against the binary: the small run that `book/src/getting-started.md` documents
//! (`sph poiseuille --resolution 10`) must print the sample output the chapter shows, and the
//! figures the book quotes for the small documented runs must be what those runs print:
//! Poiseuille at H/10 and H/20 (`poiseuille.md`, `choosing-models.md`, `own-model.md`) and the
//! Taylor-Green vortex at 32² and 64² (`validation.md`, `choosing-models.md`) and the Beltrami
//! flow at 16³ (`three-d.md`; the run `getting-started.md` shows). A change that
//! moves these numbers must update the book with it. Only the wall time, the rate of
//! particle-steps and the shares of the right-hand-side stages, which no two runs share, are
//! not compared.
//!
//! A quoted figure agrees when the printed value, rounded to as many decimals as the book
//! gives, is the book's figure (`0.41 %` for 0.4069 %, `0.200 %` for 0.19976 %).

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
    let run = sph_into(DOCUMENTED, &out);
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

    // The convergence table: | H/10 | 1,000 | f_D % | dp12 % | profile % | steps | t | ...,
    // and the H/10 row of the table of own models: | H/10 | models | f_D % | dp12 % | ...
    let summary = summary_in(&out);
    poiseuille_row(&summary, "poiseuille.md", "| H/10 |", 2);
    poiseuille_row(&summary, "own-model.md", "| H/10 | toolkit defaults", 2);
    let f_d = || percent(&summary, "f_d_error");
    quoted(
        &cell("choosing-models.md", "| `low-dissipation` (default) |", 1),
        f_d(),
        "H/10",
    );
    quoted(
        &cell("choosing-models.md", "| `van-leer` (default) |", 1),
        f_d(),
        "H/10",
    );
    let _ = std::fs::remove_dir_all(&out);
}

/// The cells of the table row of `name` that starts with `prefix` (the first such row).
fn row(name: &str, prefix: &str) -> Vec<String> {
    row_after(name, "", prefix)
}

/// The cells of the first row that starts with `prefix` after the line `heading` of `name`
/// (`""`: from the top).
fn row_after(name: &str, heading: &str, prefix: &str) -> Vec<String> {
    let text = chapter(name);
    let mut lines = text.lines().skip_while(|l| !heading.is_empty() && l.trim() != heading);
    let line = lines
        .find(|l| l.starts_with(prefix))
        .unwrap_or_else(|| panic!("{name} has no row `{prefix}` after `{heading}`"));
    line.trim()
        .trim_matches('|')
        .split('|')
        .map(|c| c.trim().to_string())
        .collect()
}

/// Cell `i` (0: the row's first) of the row `prefix` of `name`.
fn cell(name: &str, prefix: &str, i: usize) -> String {
    row(name, prefix)[i].clone()
}

/// Checks that `text` starts with a figure (`0.41 %`, `1150`, `0.200 % (0.9 s)`) that is `value`
/// rounded to the figure's decimals.
fn quoted(text: &str, value: f64, what: &str) {
    let figure = text.split(' ').next().unwrap_or_default();
    let decimals = figure.split('.').nth(1).map_or(0, str::len);
    assert!(
        figure.parse::<f64>().is_ok(),
        "{what}: `{text}` does not start with a figure"
    );
    assert_eq!(
        figure,
        format!("{value:.decimals$}"),
        "{what}: the book quotes `{text}` where the binary gives {value}"
    );
}

/// `summary[key]` (a fraction) in percent.
fn percent(summary: &Value, key: &str) -> f64 {
    100.0 * summary[key].as_f64().unwrap_or_else(|| panic!("no {key} in {summary}"))
}

/// The summary.json a run wrote into `out`.
fn summary_in(out: &Path) -> Value {
    let path = out.join("summary.json");
    serde_json::from_str(&std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))).unwrap()
}

/// Runs `sph ARGS --out OUT`, which must succeed.
fn sph_into(args: &str, out: &Path) -> std::process::Output {
    let run = Command::new(env!("CARGO_BIN_EXE_sph"))
        .args(args.split(' '))
        .arg("--out")
        .arg(out)
        .output()
        .expect("the binary runs");
    assert!(
        run.status.success(),
        "sph {args} failed: {}",
        String::from_utf8_lossy(&run.stderr)
    );
    run
}

/// Runs `sph ARGS --out TMP` and returns its summary.
fn run(args: &str, name: &str) -> Value {
    let out = std::env::temp_dir().join(format!("sph-book-{name}-{}", std::process::id()));
    sph_into(args, &out);
    let summary = summary_in(&out);
    let _ = std::fs::remove_dir_all(&out);
    summary
}

/// The f_D, dp12 and profile errors and the steps of a Poiseuille table row, from cell `first`
/// (the f_D error; 0 is the row's first cell) on.
fn poiseuille_row(summary: &Value, name: &str, prefix: &str, first: usize) {
    let cells = row(name, prefix);
    let what = |q: &str| format!("{name} `{prefix}` {q}");
    quoted(&cells[first], percent(summary, "f_d_error"), &what("f_D error"));
    quoted(&cells[first + 1], percent(summary, "dp12_error"), &what("dp12 error"));
    quoted(
        &cells[first + 2],
        percent(summary, "profile_max_error"),
        &what("profile error"),
    );
    assert_eq!(cells[first + 3], summary["steps"].to_string(), "{}", what("steps"));
}

#[test]
fn the_h20_figures_are_what_the_binary_prints() {
    let summary = run("poiseuille --resolution 20", "h20");
    // | H/20 | 4,000 | f_D % | dp12 % | profile % | steps | ...
    poiseuille_row(&summary, "poiseuille.md", "| H/20 |", 2);
    poiseuille_row(&summary, "own-model.md", "| H/20 | toolkit defaults", 2);
    let f_d = percent(&summary, "f_d_error");
    quoted(
        &cell("choosing-models.md", "| `low-dissipation` (default) |", 2),
        f_d,
        "H/20",
    );
    quoted(&cell("choosing-models.md", "| `van-leer` (default) |", 2), f_d, "H/20");
    quoted(
        &cell("choosing-models.md", "| `face-gradient` (default) |", 1),
        f_d,
        "H/20",
    );
    // The `defaults` rows of the tables of one change at a time at H/20.
    for (name, heading) in [
        ("choosing-models.md", "## Consistency corrections"),
        ("poiseuille.md", "## What mattered"),
    ] {
        let cells = row_after(name, heading, "| defaults |");
        quoted(&cells[1], f_d, &format!("{name} {heading}: defaults at H/20"));
    }
}

#[test]
fn the_taylor_green_rows_are_what_the_binary_prints() {
    // | 32² | low-dissipation (default) | decay-rate % | L1 velocity % | steps | wall time |
    for (n, riemann, label) in [
        (32, "low-dissipation", "low-dissipation (default)"),
        (32, "acoustic", "acoustic (the paper's)"),
        (64, "low-dissipation", "low-dissipation (default)"),
    ] {
        let args = format!("taylor-green --resolution {n} --riemann {riemann} --threads 1 --json");
        let summary = run(&args, &format!("tg{n}{riemann}"));
        let prefix = format!("| {n}² | {label} |");
        let cells = row("validation.md", &prefix);
        quoted(
            &cells[2],
            percent(&summary, "decay_rate_error"),
            &format!("{prefix} decay rate"),
        );
        quoted(
            &cells[3],
            percent(&summary, "velocity_l1_error"),
            &format!("{prefix} L1 error"),
        );
        assert_eq!(cells[4], summary["steps"].to_string(), "{prefix} steps");
        // choosing-models.md: | 32² | low-dissipation % (time) | acoustic % (time) |
        let column = if riemann == "acoustic" { 2 } else { 1 };
        let decay = percent(&summary, "decay_rate_error");
        quoted(
            &cell("choosing-models.md", &format!("| {n}² | "), column),
            decay,
            &format!("choosing-models {n}²"),
        );
        if riemann == "low-dissipation" {
            let column = if n == 32 { 3 } else { 4 };
            quoted(
                &cell("choosing-models.md", "| `van-leer` (default) |", column),
                decay,
                &format!("van Leer {n}²"),
            );
        }
    }
}

#[test]
fn the_beltrami_16_row_is_what_the_binary_prints() {
    // three-d.md: | 16³ | particles | neighbours | decay-rate % | L1 velocity % | steps | wall |
    let summary = run("beltrami --resolution 16 --json", "beltrami16");
    let cells = row("three-d.md", "| 16³ |");
    quoted(
        &cells[3],
        percent(&summary, "decay_rate_error"),
        "Beltrami 16³ decay rate",
    );
    quoted(
        &cells[4],
        percent(&summary, "velocity_l1_error"),
        "Beltrami 16³ L1 error",
    );
    assert_eq!(cells[5], summary["steps"].to_string(), "Beltrami 16³ steps");
}
