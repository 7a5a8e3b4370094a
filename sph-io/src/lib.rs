//! # sph-io
//!
//! Results that last: JSON summaries (feature `serde`, on by default), CSV time series and
//! atomic file writes (a temporary file renamed into place, so a killed run never leaves a
//! half-written file). Depends on `sph-solvers` (re-exported, so a results writer names one
//! crate) and, with `serde`, on `serde` and `serde_json`. Features:
//! - `serde` (default): [`to_json`], one-line JSON of any `Serialize` summary, and [`input`],
//!   TOML input files whose errors name the key and its line.
//! - `rerun` (off): the module `rerun`, particles, walls and monitors logged to the
//!   Rerun viewer or to an `.rrd` recording (pulls in the Rerun SDK, about 400 crates).
//! - `plot` (off): the module `plot`, line and marker figures written as SVG files
//!   (pulls in `plotters`).
//! - `run` (off, implies `serde`): the module `run`, the run driver of the cases (pulls in
//!   `indicatif` for the progress bar).
//!
//! Also: [`vtk`], particle snapshots for ParaView (`.vtu` files and `.pvd` collections),
//! [`checkpoint`], a bit-exact checkpoint and restart of a simulation's state, and (with
//! `run`) [`run`], what every case does around its time loop (shared options, outputs,
//! restart, periodic checkpoints and `--resume`), with [`visual`], a case's Rerun recording.
//!
//! ```
//! let dir = std::env::temp_dir().join(format!("sph-io-doc-{}", std::process::id()));
//! let mut csv = sph_io::Csv::new(&["t", "kinetic_energy"]);
//! csv.push(vec![0.0, 0.5]);
//! csv.push(vec![0.1, 0.25]);
//! csv.write(&dir.join("energy.csv")).unwrap();
//! let text = std::fs::read_to_string(dir.join("energy.csv")).unwrap();
//! assert_eq!(text, "t,kinetic_energy\n0e0,5e-1\n1e-1,2.5e-1\n");
//! #[cfg(feature = "serde")]
//! assert_eq!(sph_io::to_json(&("f_d", 0.2409)), r#"["f_d",0.2409]"#);
//! std::fs::remove_dir_all(&dir).unwrap();
//! ```
#![warn(missing_docs)]
// Index loops over parallel structure-of-arrays fields read clearer than zipped iterators.
#![allow(clippy::needless_range_loop)]

use std::fmt::Write as _;
use std::io;
use std::path::Path;

pub use sph_solvers;

pub mod checkpoint;
#[cfg(feature = "serde")]
pub mod input;
#[cfg(feature = "plot")]
pub mod plot;
#[cfg(feature = "rerun")]
pub mod rerun;
#[cfg(feature = "run")]
pub mod run;
#[cfg(feature = "run")]
pub mod visual;
pub mod vtk;

/// Writes `bytes` to `path` atomically: a temporary file in the same directory, then a rename.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> io::Result<()> {
    if let Some(dir) = path.parent() {
        if !dir.as_os_str().is_empty() {
            std::fs::create_dir_all(dir)?;
        }
    }
    let name = path
        .file_name()
        .ok_or_else(|| io::Error::new(io::ErrorKind::InvalidInput, "path has no file name"))?;
    let tmp = path.with_file_name(format!(".{}.tmp{}", name.to_string_lossy(), std::process::id()));
    std::fs::write(&tmp, bytes)?;
    std::fs::rename(&tmp, path)
}

/// A CSV table built in memory: a header and rows of numbers.
#[derive(Clone, Debug, Default)]
pub struct Csv {
    header: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Csv {
    /// A table with the given column names.
    pub fn new(header: &[&str]) -> Self {
        Csv {
            header: header.iter().map(|s| s.to_string()).collect(),
            rows: Vec::new(),
        }
    }
    /// Appends a row; it must have one value per column.
    pub fn push(&mut self, row: Vec<f64>) {
        assert_eq!(row.len(), self.header.len(), "CSV row has the wrong number of columns");
        self.rows.push(row);
    }
    /// Number of rows.
    pub fn len(&self) -> usize {
        self.rows.len()
    }
    /// True when there are no rows.
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }
    /// The table as CSV text (full round-trip precision).
    pub fn to_string_csv(&self) -> String {
        let mut s = self.header.join(",");
        s.push('\n');
        for r in &self.rows {
            for (k, v) in r.iter().enumerate() {
                if k > 0 {
                    s.push(',');
                }
                let _ = write!(s, "{v:e}");
            }
            s.push('\n');
        }
        s
    }
    /// Writes the table atomically.
    pub fn write(&self, path: &Path) -> io::Result<()> {
        write_atomic(path, self.to_string_csv().as_bytes())
    }
}

/// Writes every particle of a state as CSV, one row each: the position (`x, y[, z]`), `vol`,
/// `rho`, the velocity (`u, v[, w]`), `mass` and the momentum (`mom_x, mom_y[, mom_z]`).
/// Used for the last good state of a run that blew up.
pub fn write_state_csv<T: sph_kernel::Real, const D: usize>(
    s: &sph_kernel::State<T, D>,
    path: &Path,
) -> io::Result<()> {
    let axis = |names: [&str; 3], k: usize| names.get(k).map_or(format!("{}{k}", names[0]), |n| n.to_string());
    let mut header: Vec<String> = (0..D).map(|k| axis(["x", "y", "z"], k)).collect();
    header.extend(["vol".to_string(), "rho".to_string()]);
    header.extend((0..D).map(|k| axis(["u", "v", "w"], k)));
    header.push("mass".to_string());
    header.extend((0..D).map(|k| format!("mom_{}", axis(["x", "y", "z"], k))));
    let names: Vec<&str> = header.iter().map(String::as_str).collect();
    let mut csv = Csv::new(&names);
    for i in 0..s.len() {
        let v = s.vel(i);
        let mut row: Vec<f64> = s.x[i].0.iter().map(|c| c.to_f64_()).collect();
        row.extend([s.vol[i].to_f64_(), s.rho(i).to_f64_()]);
        row.extend(v.0.iter().map(|c| c.to_f64_()));
        row.push(s.mass[i].to_f64_());
        row.extend(s.mom[i].0.iter().map(|c| c.to_f64_()));
        csv.push(row);
    }
    csv.write(path)
}

/// Serialises a summary as one line of JSON.
#[cfg(feature = "serde")]
pub fn to_json<S: serde::Serialize>(value: &S) -> String {
    serde_json::to_string(value).expect("summaries serialise to JSON")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atomic_write_replaces_the_file_and_leaves_no_temporary() {
        let dir = std::env::temp_dir().join(format!("sph-io-test-{}", std::process::id()));
        let path = dir.join("a.csv");
        let mut csv = Csv::new(&["t", "e"]);
        csv.push(vec![0.0, 1.5]);
        csv.write(&path).unwrap();
        csv.push(vec![1.0, 0.25]);
        csv.write(&path).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert_eq!(text, "t,e\n0e0,1.5e0\n1e0,2.5e-1\n");
        let names: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names.len(), 1, "temporary files left behind: {names:?}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_3d_state_is_written_with_its_columns_in_order() {
        use sph_kernel::{State, Vector};
        let dir = std::env::temp_dir().join(format!("sph-io-state-{}", std::process::id()));
        let path = dir.join("state.csv");
        let s = State::<f32, 3>::from_primitive(
            vec![Vector([1.0, 2.0, 3.0])],
            vec![0.5],
            &[2.0],
            &[Vector([0.25, -1.0, 4.0])],
        );
        write_state_csv(&s, &path).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert_eq!(
            text,
            "x,y,z,vol,rho,u,v,w,mass,mom_x,mom_y,mom_z\n1e0,2e0,3e0,5e-1,2e0,2.5e-1,-1e0,4e0,1e0,2.5e-1,-1e0,4e0\n"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
