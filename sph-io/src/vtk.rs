//! Particle snapshots for ParaView: VTK XML unstructured grids (`.vtu`, ASCII), one vertex
//! cell per particle, and `.pvd` collections that give ParaView the time of each snapshot.
//!
//! Numbers are written with Rust's shortest round-trip formatting, so [`Snapshot::parse_vtu`]
//! reads back exactly the values that were written.
//!
//! ```
//! use sph_io::vtk::Snapshot;
//! let s = Snapshot::new(vec![[0.0, 0.0, 0.0], [0.5, 0.25, 0.0]])
//!     .scalar("pressure", vec![1.0, -2.5])
//!     .vector("velocity", vec![[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]);
//! let back = Snapshot::parse_vtu(&s.to_vtu()).unwrap();
//! assert_eq!(back, s);
//! ```

use sph_kernel::{Eos, Real, State};
use sph_solvers::{Flow, Observer};
use std::fmt::Write as _;
use std::io;
use std::path::Path;

/// Points with named per-point scalar and 3-component vector fields.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Snapshot {
    /// Point positions (2D positions have `z = 0`).
    pub points: Vec<[f64; 3]>,
    /// Scalar fields, one value per point, in the order written.
    pub scalars: Vec<(String, Vec<f64>)>,
    /// Vector fields, one 3-vector per point, in the order written.
    pub vectors: Vec<(String, Vec<[f64; 3]>)>,
}

/// Pads a `D`-vector to three components.
fn pad<T: Real, const D: usize>(v: &[T; D]) -> [f64; 3] {
    let mut out = [0.0; 3];
    for (o, x) in out.iter_mut().zip(v) {
        *o = x.to_f64_();
    }
    out
}

impl Snapshot {
    /// A snapshot of `points` with no fields.
    pub fn new(points: Vec<[f64; 3]>) -> Self {
        Snapshot {
            points,
            ..Snapshot::default()
        }
    }

    /// Adds a scalar field (one value per point).
    pub fn scalar(mut self, name: &str, values: Vec<f64>) -> Self {
        assert_eq!(values.len(), self.points.len(), "field {name}: one value per point");
        self.scalars.push((name.to_string(), values));
        self
    }

    /// Adds a vector field (one 3-vector per point).
    pub fn vector(mut self, name: &str, values: Vec<[f64; 3]>) -> Self {
        assert_eq!(values.len(), self.points.len(), "field {name}: one vector per point");
        self.vectors.push((name.to_string(), values));
        self
    }

    /// The first `n` particles of `state` (the active ones; ghosts follow them): positions and
    /// the fields `volume`, `mass`, `density`, `pressure` (from `eos`) and `velocity`.
    pub fn particles<T: Real, const D: usize, E: Eos<T>>(state: &State<T, D>, n: usize, eos: &E) -> Self {
        let n = n.min(state.x.len());
        let rho: Vec<T> = (0..n).map(|i| state.mass[i] / state.vol[i]).collect();
        let vel: Vec<[f64; 3]> = (0..n).map(|i| pad(&(state.mom[i] / state.mass[i]).0)).collect();
        let f64s = |v: &[T]| v.iter().map(|x| x.to_f64_()).collect::<Vec<f64>>();
        Snapshot::new((0..n).map(|i| pad(&state.x[i].0)).collect())
            .scalar("volume", f64s(&state.vol[..n]))
            .scalar("mass", f64s(&state.mass[..n]))
            .scalar("pressure", rho.iter().map(|&r| eos.pressure(r).to_f64_()).collect())
            .scalar("density", f64s(&rho))
            .vector("velocity", vel)
    }

    /// The scalar field called `name`.
    pub fn scalar_field(&self, name: &str) -> Option<&[f64]> {
        self.scalars.iter().find(|(n, _)| n == name).map(|(_, v)| v.as_slice())
    }

    /// The vector field called `name`.
    pub fn vector_field(&self, name: &str) -> Option<&[[f64; 3]]> {
        self.vectors.iter().find(|(n, _)| n == name).map(|(_, v)| v.as_slice())
    }

    /// The snapshot as VTK XML (`UnstructuredGrid`, ASCII, one vertex cell per point).
    pub fn to_vtu(&self) -> String {
        let n = self.points.len();
        let mut s = String::new();
        s += "<?xml version=\"1.0\"?>\n";
        s += "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
        s += "  <UnstructuredGrid>\n";
        let _ = writeln!(s, "    <Piece NumberOfPoints=\"{n}\" NumberOfCells=\"{n}\">");
        s += "      <PointData>\n";
        for (name, v) in &self.scalars {
            let _ = writeln!(
                s,
                "        <DataArray type=\"Float64\" Name=\"{}\" format=\"ascii\">",
                xml_escape(name)
            );
            push_numbers(&mut s, v.iter().copied());
            s += "        </DataArray>\n";
        }
        for (name, v) in &self.vectors {
            let _ = writeln!(
                s,
                "        <DataArray type=\"Float64\" Name=\"{}\" NumberOfComponents=\"3\" format=\"ascii\">",
                xml_escape(name)
            );
            push_numbers(&mut s, v.iter().flatten().copied());
            s += "        </DataArray>\n";
        }
        s += "      </PointData>\n";
        s += "      <Points>\n";
        s += "        <DataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\" format=\"ascii\">\n";
        push_numbers(&mut s, self.points.iter().flatten().copied());
        s += "        </DataArray>\n";
        s += "      </Points>\n";
        s += "      <Cells>\n";
        s += "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
        push_ints(&mut s, 0..n);
        s += "        </DataArray>\n";
        s += "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
        push_ints(&mut s, 1..n + 1);
        s += "        </DataArray>\n";
        s += "        <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
        push_ints(&mut s, (0..n).map(|_| 1)); // VTK_VERTEX
        s += "        </DataArray>\n";
        s += "      </Cells>\n";
        s += "    </Piece>\n";
        s += "  </UnstructuredGrid>\n";
        s += "</VTKFile>\n";
        s
    }

    /// Writes the snapshot atomically as a `.vtu` file.
    pub fn write(&self, path: &Path) -> io::Result<()> {
        crate::write_atomic(path, self.to_vtu().as_bytes())
    }

    /// Reads back what [`Snapshot::to_vtu`] writes (ASCII `Float64` point data and points; the
    /// cells are checked to be one vertex per point). Not a general VTK reader.
    pub fn parse_vtu(text: &str) -> Result<Snapshot, String> {
        let piece = tag_attrs(text, "Piece").ok_or("no <Piece> element")?;
        let n: usize = attr(piece, "NumberOfPoints")
            .ok_or("no NumberOfPoints")?
            .parse()
            .map_err(|e| format!("NumberOfPoints: {e}"))?;
        let mut snap = Snapshot::default();
        let mut rest = text;
        let mut points = None;
        while let Some(start) = rest.find("<DataArray") {
            let open_end = rest[start..].find('>').ok_or("unterminated <DataArray")? + start;
            let attrs = &rest[start + "<DataArray".len()..open_end];
            let close = rest[open_end..]
                .find("</DataArray>")
                .ok_or("unterminated <DataArray>")?
                + open_end;
            let body = &rest[open_end + 1..close];
            rest = &rest[close + "</DataArray>".len()..];
            let name = attr(attrs, "Name").unwrap_or_default();
            let comps: usize =
                attr(attrs, "NumberOfComponents").map_or(Ok(1), |c| c.parse().map_err(|e| format!("{e}")))?;
            if attr(attrs, "format") != Some("ascii") {
                return Err(format!("array {name}: only ascii is read"));
            }
            let ty = attr(attrs, "type").unwrap_or_default();
            if ty != "Float64" {
                // Cells: one vertex per point.
                let count = body.split_whitespace().count();
                if count != n {
                    return Err(format!("cell array {name} has {count} entries for {n} points"));
                }
                continue;
            }
            let values: Vec<f64> = body
                .split_whitespace()
                .map(|w| w.parse::<f64>().map_err(|e| format!("array {name}: {w:?}: {e}")))
                .collect::<Result<_, _>>()?;
            if values.len() != n * comps {
                return Err(format!(
                    "array {name} has {} values, expected {} ({n} points x {comps})",
                    values.len(),
                    n * comps
                ));
            }
            match comps {
                1 => snap.scalars.push((name.to_string(), values)),
                3 => {
                    let v: Vec<[f64; 3]> = values.chunks(3).map(|c| [c[0], c[1], c[2]]).collect();
                    if name == "Points" {
                        points = Some(v);
                    } else {
                        snap.vectors.push((name.to_string(), v));
                    }
                }
                c => return Err(format!("array {name}: {c} components")),
            }
        }
        snap.points = points.ok_or("no <Points> array")?;
        Ok(snap)
    }
}

/// Writes a ParaView collection (`.pvd`) listing `(time, file)` pairs; file names are relative
/// to the collection's directory.
pub fn write_pvd(path: &Path, entries: &[(f64, String)]) -> io::Result<()> {
    let mut s = String::new();
    s += "<?xml version=\"1.0\"?>\n";
    s += "<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\">\n";
    s += "  <Collection>\n";
    for (t, file) in entries {
        let _ = writeln!(
            s,
            "    <DataSet timestep=\"{t:e}\" group=\"\" part=\"0\" file=\"{}\"/>",
            xml_escape(file)
        );
    }
    s += "  </Collection>\n";
    s += "</VTKFile>\n";
    crate::write_atomic(path, s.as_bytes())
}

/// Snapshots every `every` steps into one directory: `snapshot-STEP.vtu` files and a
/// `snapshots.pvd` collection, rewritten (atomically) after each snapshot.
#[derive(Clone, Debug)]
pub struct SnapshotSeries {
    /// Steps between snapshots.
    pub every: u64,
    /// Where the files go.
    pub dir: std::path::PathBuf,
    entries: Vec<(f64, String)>,
}

impl SnapshotSeries {
    /// A series every `every` steps (at least 1) into `dir`.
    pub fn new(every: u64, dir: impl Into<std::path::PathBuf>) -> Self {
        SnapshotSeries {
            every: every.max(1),
            dir: dir.into(),
            entries: Vec::new(),
        }
    }

    /// Whether step `step` is due for a snapshot.
    pub fn due(&self, step: u64) -> bool {
        step.is_multiple_of(self.every)
    }

    /// Writes `snap` as the snapshot of `step` at time `t` and updates the collection.
    pub fn push(&mut self, t: f64, step: u64, snap: &Snapshot) -> io::Result<()> {
        let name = format!("snapshot-{step:08}.vtu");
        snap.write(&self.dir.join(&name))?;
        self.entries.push((t, name));
        write_pvd(&self.dir.join("snapshots.pvd"), &self.entries)
    }

    /// The `(time, file)` pairs written so far.
    pub fn entries(&self) -> &[(f64, String)] {
        &self.entries
    }

    /// Takes over the collection an earlier session of the same run left in `dir` (a resumed
    /// run) that resumes at step `step`, keeping the snapshots before it (the resumed run
    /// writes that of `step`, if due, and those after it again). No collection: nothing to
    /// take over.
    pub fn continue_from(&mut self, step: u64) {
        let Ok(text) = std::fs::read_to_string(self.dir.join("snapshots.pvd")) else {
            return;
        };
        let attr = |line: &str, key: &str| -> Option<String> {
            let start = line.find(&format!("{key}=\""))? + key.len() + 2;
            let len = line[start..].find('"')?;
            Some(line[start..start + len].to_string())
        };
        self.entries = text
            .lines()
            .filter_map(|line| {
                let t: f64 = attr(line, "timestep")?.parse().ok()?;
                let file = attr(line, "file")?;
                let n: u64 = file.strip_prefix("snapshot-")?.strip_suffix(".vtu")?.parse().ok()?;
                (n < step).then_some((t, file))
            })
            .collect();
    }
}

/// A run's particle snapshots as an [`Observer`]: a [`SnapshotSeries`] of the first
/// `n_active` particles (the ghosts left out) with the pressure of `eos`, each time divided by
/// `time_unit` (the case's time unit in simulation time). A failed write ends the series and
/// is kept in [`ParticleSnapshots::failed`] (the run goes on).
#[derive(Debug)]
pub struct ParticleSnapshots<E> {
    /// The series (`None` once a write has failed).
    pub series: Option<SnapshotSeries>,
    /// Particles written.
    pub n_active: usize,
    /// The equation of state, for the pressure.
    pub eos: E,
    /// The case's time unit in simulation time.
    pub time_unit: f64,
    /// The error that ended the series, if one did.
    pub failed: Option<io::Error>,
}

impl<E> ParticleSnapshots<E> {
    /// Snapshots every `every` steps into `dir`.
    pub fn new(every: u64, dir: impl Into<std::path::PathBuf>, n_active: usize, eos: E, time_unit: f64) -> Self {
        ParticleSnapshots {
            series: Some(SnapshotSeries::new(every, dir)),
            n_active,
            eos,
            time_unit,
            failed: None,
        }
    }

    /// Continues the collection of an earlier session of a resumed run, up to `step`
    /// ([`SnapshotSeries::continue_from`]).
    pub fn resumed_at(&mut self, step: u64) {
        if let Some(series) = &mut self.series {
            series.continue_from(step);
        }
    }

    /// Writes the snapshot of `s` at time `t` (simulation time) if step `step` is due; a
    /// failure ends the series and is returned once, naming the directory.
    pub fn record<T: Real, const D: usize>(&mut self, t: T, step: u64, s: &State<T, D>) -> io::Result<()>
    where
        E: Eos<T>,
    {
        let Some(series) = &mut self.series else {
            return Ok(());
        };
        if !series.due(step) {
            return Ok(());
        }
        let snap = Snapshot::particles(s, self.n_active, &self.eos);
        if let Err(e) = series.push(t.to_f64_() / self.time_unit, step, &snap) {
            let e = io::Error::new(e.kind(), format!("cannot write to {}: {e}", series.dir.display()));
            self.series = None;
            return Err(e);
        }
        Ok(())
    }
}

impl<T: Real, const D: usize, E: Eos<T>> Observer<T, D> for ParticleSnapshots<E> {
    fn observe(&mut self, t: T, step: u64, s: &State<T, D>) -> Flow {
        if let Err(e) = self.record(t, step, s) {
            self.failed = Some(e);
        }
        Flow::Continue
    }
}

fn push_numbers(s: &mut String, values: impl Iterator<Item = f64>) {
    for (k, v) in values.enumerate() {
        s.push_str(if k % 6 == 0 { "          " } else { " " });
        let _ = write!(s, "{v:e}");
        if k % 6 == 5 {
            s.push('\n');
        }
    }
    if !s.ends_with('\n') {
        s.push('\n');
    }
}

fn push_ints(s: &mut String, values: impl Iterator<Item = usize>) {
    for (k, v) in values.enumerate() {
        s.push_str(if k % 12 == 0 { "          " } else { " " });
        let _ = write!(s, "{v}");
        if k % 12 == 11 {
            s.push('\n');
        }
    }
    if !s.ends_with('\n') {
        s.push('\n');
    }
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('"', "&quot;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// The attribute text of the first `<tag ...>` element.
fn tag_attrs<'a>(text: &'a str, tag: &str) -> Option<&'a str> {
    let open = format!("<{tag} ");
    let start = text.find(&open)? + open.len();
    let end = text[start..].find('>')? + start;
    Some(&text[start..end])
}

/// The value of attribute `name` in an element's attribute text.
fn attr<'a>(attrs: &'a str, name: &str) -> Option<&'a str> {
    let key = format!(" {name}=\"");
    let padded_start = attrs.find(&key).map(|p| p + key.len()).or_else(|| {
        let key0 = format!("{name}=\"");
        attrs.starts_with(&key0).then_some(key0.len())
    })?;
    let end = attrs[padded_start..].find('"')? + padded_start;
    Some(&attrs[padded_start..end])
}

#[cfg(test)]
mod tests {

    #[test]
    fn a_resumed_series_keeps_the_snapshots_before_its_checkpoint() {
        let dir = std::env::temp_dir().join(format!("sph-io-pvd-resume-{}", std::process::id()));
        let entries: Vec<(f64, String)> = [10u64, 20, 30]
            .iter()
            .map(|&k| (0.5 * k as f64, format!("snapshot-{k:08}.vtu")))
            .collect();
        std::fs::create_dir_all(&dir).unwrap();
        write_pvd(&dir.join("snapshots.pvd"), &entries).unwrap();
        let mut series = SnapshotSeries::new(10, &dir);
        series.continue_from(30);
        assert_eq!(series.entries(), &entries[..2]);
        series.continue_from(11);
        assert_eq!(series.entries(), &entries[..1]);
        std::fs::remove_dir_all(&dir).unwrap();
    }
    use super::*;
    use sph_kernel::{Tait, Vector};

    #[test]
    fn a_particle_snapshot_reads_back_with_its_values() {
        let b = sph_boundaries::PeriodicBox::<f64, 2>::new(1.0, 5);
        let n = b.x.len();
        let rho: Vec<f64> = (0..n).map(|i| 1.0 + 0.01 * i as f64).collect();
        let v: Vec<Vector<f64, 2>> = (0..n)
            .map(|i| Vector([0.1 * i as f64, -1.0 / (1.0 + i as f64)]))
            .collect();
        let s = State::from_primitive(b.x.clone(), b.vol.clone(), &rho, &v);
        let eos = Tait::new(1.0, 10.0);
        let dir = std::env::temp_dir().join(format!("sph-io-vtk-{}", std::process::id()));
        let mut series = SnapshotSeries::new(5, &dir);
        assert!(series.due(10) && !series.due(11));
        let snap = Snapshot::particles(&s, n, &eos);
        series.push(0.5, 10, &snap).unwrap();
        let text = std::fs::read_to_string(dir.join("snapshot-00000010.vtu")).unwrap();
        let back = Snapshot::parse_vtu(&text).unwrap();
        assert_eq!(back.points.len(), n);
        for i in 0..n {
            assert_eq!(back.points[i], [s.x[i][0], s.x[i][1], 0.0]);
            let rho_i = s.mass[i] / s.vol[i];
            assert_eq!(back.scalar_field("volume").unwrap()[i], s.vol[i]);
            assert_eq!(back.scalar_field("density").unwrap()[i], rho_i);
            assert_eq!(back.scalar_field("pressure").unwrap()[i], eos.pressure(rho_i));
            let u = s.mom[i] / s.mass[i];
            assert_eq!(back.vector_field("velocity").unwrap()[i], [u[0], u[1], 0.0]);
        }
        // The density field is what the test put in (to round-off of mass / volume).
        let d = back.scalar_field("density").unwrap();
        assert!((d[3] - 1.03).abs() < 1e-12, "{}", d[3]);
        assert_eq!(back, snap);
        let pvd = std::fs::read_to_string(dir.join("snapshots.pvd")).unwrap();
        assert!(
            pvd.contains("timestep=\"5e-1\"") && pvd.contains("file=\"snapshot-00000010.vtu\""),
            "{pvd}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn particle_snapshots_write_the_due_steps_and_a_failed_write_ends_them() {
        let b = sph_boundaries::PeriodicBox::<f64, 2>::new(1.0, 4);
        let n = b.x.len();
        let s = State::from_primitive(b.x.clone(), b.vol.clone(), &vec![1.0; n], &vec![Vector::zero(); n]);
        let dir = std::env::temp_dir().join(format!("sph-io-observer-{}", std::process::id()));
        let mut obs = ParticleSnapshots::new(2, &dir, n - 3, Tait::new(1.0, 10.0), 0.5);
        for step in 0..5 {
            Observer::<f64, 2>::observe(&mut obs, step as f64, step, &s);
        }
        assert!(obs.failed.is_none());
        let series = obs.series.as_ref().unwrap();
        // Steps 0, 2 and 4, at times divided by the time unit; the last three particles left out.
        let times: Vec<f64> = series.entries().iter().map(|e| e.0).collect();
        assert_eq!(times, [0.0, 4.0, 8.0]);
        let text = std::fs::read_to_string(dir.join("snapshot-00000004.vtu")).unwrap();
        assert_eq!(Snapshot::parse_vtu(&text).unwrap().points.len(), n - 3);
        std::fs::remove_dir_all(&dir).unwrap();
        // A directory that cannot be made (its parent is a file): the series stops, the run
        // goes on, and the error names the directory.
        let file = std::env::temp_dir().join(format!("sph-io-observer-file-{}", std::process::id()));
        std::fs::write(&file, b"").unwrap();
        let mut bad = ParticleSnapshots::new(1, file.join("snapshots"), n, Tait::new(1.0, 10.0), 1.0);
        assert_eq!(Observer::<f64, 2>::observe(&mut bad, 0.0, 0, &s), Flow::Continue);
        let e = bad.failed.take().expect("the write failed");
        assert!(e.to_string().contains("sph-io-observer-file"), "{e}");
        assert!(bad.series.is_none());
        assert!(bad.record(1.0, 1, &s).is_ok(), "nothing more is attempted");
        std::fs::remove_file(&file).unwrap();
    }

    #[test]
    fn a_truncated_or_inconsistent_file_is_an_error() {
        let s = Snapshot::new(vec![[0.0; 3], [1.0, 2.0, 3.0]]).scalar("p", vec![1.0, 2.0]);
        let text = s.to_vtu();
        assert!(Snapshot::parse_vtu(&text[..text.len() / 2]).is_err());
        let bad = text.replace("NumberOfPoints=\"2\"", "NumberOfPoints=\"3\"");
        assert!(Snapshot::parse_vtu(&bad).is_err());
    }
}
