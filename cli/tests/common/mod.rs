//! What the binary's tests share: running `sph` in the temporary directory, reading the JSON it
//! prints, checking that it refuses an input with a message. Each test file uses a part.
#![allow(dead_code)]

use serde_json::Value;
use std::process::{Command, Output};

/// Runs the binary in the temporary directory, so that a case's default results folder
/// (`out/...`) lands there and not in the source tree.
pub fn sph(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sph"))
        .args(args)
        .current_dir(std::env::temp_dir())
        .output()
        .expect("the binary runs")
}

/// The JSON object a successful run prints on stdout.
pub fn json(args: &[&str]) -> Value {
    let out = sph(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("JSON on stdout")
}

/// Exit code 2, a message on stderr that contains `needle`, and no panic.
pub fn refused(args: &[&str], needle: &str) {
    let out = sph(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    assert!(err.contains(needle), "{args:?}: {err}");
}
