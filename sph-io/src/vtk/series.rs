//! Snapshot series on disk: the `.pvd` collection, a series written every so many steps, and
//! the run observer that writes a run's particles (with their vorticity) and its walls.

use super::{xml_escape, Snapshot};
use sph_kernel::{Domain, Eos, Kernel, Real, State, Vector, Walls};
use sph_solvers::monitors::field::curl;
use sph_solvers::{Flow, Observer};
use std::fmt::Write as _;
use std::io;
use std::path::Path;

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

    /// The file name of the snapshot of step `step`.
    fn file(step: u64) -> String {
        format!("snapshot-{step:08}.vtu")
    }

    /// Writes `snap` as the snapshot of `step` at time `t` and updates the collection.
    pub fn push(&mut self, t: f64, step: u64, snap: &Snapshot) -> io::Result<()> {
        let name = Self::file(step);
        snap.write(&self.dir.join(&name))?;
        self.entries.push((t, name));
        write_pvd(&self.dir.join("snapshots.pvd"), &self.entries)
    }

    /// Whether the last snapshot of the collection is that of step `step`.
    pub fn ends_at(&self, step: u64) -> bool {
        self.entries.last().is_some_and(|(_, f)| *f == Self::file(step))
    }

    /// Writes the wall elements `walls` ([`Snapshot::walls`]) to `walls.vtu` beside the
    /// snapshots: a file of their own, since they carry other fields than the particles (the
    /// pieces of one `.vtu` must carry the same arrays) and do not move. Open it in ParaView
    /// beside `snapshots.pvd`; it holds at every time.
    pub fn write_walls(&self, walls: &Snapshot) -> io::Result<()> {
        walls.write(&self.dir.join("walls.vtu"))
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
/// `time_unit` (the case's time unit in simulation time). With
/// [`ParticleSnapshots::with_vorticity`] each snapshot carries the field `vorticity` too, and
/// with [`ParticleSnapshots::with_walls`] the series writes `walls.vtu` with its first
/// snapshot. [`ParticleSnapshots::finish`] writes the run's last state when it was not due, so
/// that the collection ends at the run's final time. A failed write ends the series and is
/// kept in [`ParticleSnapshots::failed`] (the run goes on).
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
    vorticity: Option<Curl>,
    walls: Option<Snapshot>,
    /// Walls that move ([`ParticleSnapshots::set_walls`]): as last given, and the collection
    /// of their files.
    moving: Option<(Snapshot, Vec<(f64, String)>)>,
}

/// The SPH curl of one kernel in dimension `D`: [`curl`] of the first `n_active` particles of
/// a state, in a domain, with smoothing lengths.
type CurlFn<const D: usize> = fn(&State<f64, D>, usize, &Domain<f64, D>, &[f64]) -> Vec<[f64; 3]>;

/// What the vorticity of a snapshot needs besides the state: the neighbour-search box, the
/// smoothing length of every particle, and the SPH curl of the run's kernel, in the run's
/// dimension.
#[derive(Clone, Debug)]
enum Curl {
    /// A 2D run: the scalar `omega_z`.
    Plane(Domain<f64, 2>, Vec<f64>, CurlFn<2>),
    /// A 3D run: the vector.
    Space(Domain<f64, 3>, Vec<f64>, CurlFn<3>),
}

/// `s` in `f64` and dimension `E` when that is its dimension `D`.
fn as_dim<T: Real, const D: usize, const E: usize>(s: &State<T, D>) -> Option<State<f64, E>> {
    let v = |v: &Vector<T, D>| Vector::<f64, E>::from_fn(|a| v.0[a].to_f64_());
    let f64s = |v: &[T]| v.iter().map(|x| x.to_f64_()).collect::<Vec<f64>>();
    (D == E).then(|| State {
        x: s.x.iter().map(v).collect(),
        vol: f64s(&s.vol),
        mass: f64s(&s.mass),
        mom: s.mom.iter().map(v).collect(),
        body: f64s(&s.body),
        erosion: f64s(&s.erosion),
        soil: f64s(&s.soil),
    })
}

/// `domain` in `f64` and dimension `E` when that is its dimension `D`.
fn domain_as<T: Real, const D: usize, const E: usize>(domain: &Domain<T, D>) -> Option<Domain<f64, E>> {
    (D == E).then(|| Domain {
        lo: Vector::from_fn(|a| domain.lo.0[a].to_f64_()),
        hi: Vector::from_fn(|a| domain.hi.0[a].to_f64_()),
        periodic: core::array::from_fn(|a| domain.periodic[a]),
    })
}

impl Curl {
    /// The vorticity of a `D`-dimensional run, `None` in other dimensions than 2 and 3.
    fn new<K: Kernel, T: Real, const D: usize>(domain: &Domain<T, D>, h: &[T]) -> Option<Curl> {
        let h = h.iter().map(|h| h.to_f64_()).collect();
        if let Some(d) = domain_as::<T, D, 2>(domain) {
            return Some(Curl::Plane(d, h, curl::<K, 2>));
        }
        domain_as::<T, D, 3>(domain).map(|d| Curl::Space(d, h, curl::<K, 3>))
    }

    /// Adds the vorticity of the first `n` particles of `s` to `snap`: the scalar `vorticity`
    /// in 2D, the vector `vorticity` in 3D.
    fn add_to<T: Real, const D: usize>(&self, snap: Snapshot, s: &State<T, D>, n: usize) -> io::Result<Snapshot> {
        let h = match self {
            Curl::Plane(_, h, _) | Curl::Space(_, h, _) => h,
        };
        if h.len() != s.x.len() {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                format!("vorticity: {} smoothing lengths for {} particles", h.len(), s.x.len()),
            ));
        }
        Ok(match self {
            Curl::Plane(domain, h, curl) => match as_dim::<T, D, 2>(s) {
                Some(s2) => snap.scalar("vorticity", curl(&s2, n, domain, h).iter().map(|w| w[2]).collect()),
                None => snap,
            },
            Curl::Space(domain, h, curl) => match as_dim::<T, D, 3>(s) {
                Some(s3) => snap.vector("vorticity", curl(&s3, n, domain, h)),
                None => snap,
            },
        })
    }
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
            vorticity: None,
            walls: None,
            moving: None,
        }
    }

    /// The walls as they are now, for walls that move (receding or moving bodies): each
    /// snapshot from now on writes them beside it, `walls-STEP.vtu`, listed in `walls.pvd`,
    /// in place of the one `walls.vtu` of fixed walls. The caller gives them as often as it
    /// likes; a snapshot takes the last ones given.
    pub fn set_walls<T: Real, const D: usize>(&mut self, walls: &Walls<T, D>) {
        self.walls = None;
        let entries = self.moving.take().map(|(_, e)| e).unwrap_or_default();
        self.moving = Some((Snapshot::walls(walls), entries));
    }

    /// Adds the field `vorticity` to every snapshot: in 2D the scalar `omega_z = dv/dx - du/dy`,
    /// in 3D the vector `curl v`. It is the SPH curl
    /// `omega_i = sum_j V_j grad_i W_ij x (v_j - v_i)` with kernel `K` over all neighbours
    /// (ghosts included) in `domain` (minimum image across its periodic axes), smoothing
    /// lengths `h` of all particles (pair value `(h_i + h_j)/2`); see
    /// [`sph_solvers::monitors::field::curl`]. Computed from the snapshot's own state by a
    /// neighbour search of its own (the operator's velocity gradients belong to its last
    /// evaluation, a stage before the state an observer sees). A state whose particle count
    /// differs from `h`'s ends the series with an error.
    pub fn with_vorticity<K: Kernel, T: Real, const D: usize>(mut self, domain: &Domain<T, D>, h: &[T]) -> Self {
        self.vorticity = Curl::new::<K, T, D>(domain, h);
        self
    }

    /// Writes `walls` to `walls.vtu` ([`SnapshotSeries::write_walls`]) with the series' first
    /// snapshot; no file when there are none. Written once per series: the walls of every
    /// case are fixed (the cavity's lid slides along itself, its elements stay where they are),
    /// so their velocity is the one they carry here.
    pub fn with_walls<T: Real, const D: usize>(mut self, walls: &Walls<T, D>) -> Self {
        self.walls = (!walls.is_empty()).then(|| Snapshot::walls(walls));
        self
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
        match &self.series {
            Some(series) if series.due(step) => self.write(t, step, s),
            _ => Ok(()),
        }
    }

    /// Writes the snapshot of the run's last state `s`, at step `step` and time `t`, unless
    /// the series ends with it already (the step was due): the collection then ends at the
    /// run's final time, with no snapshot twice. A failure is as for
    /// [`ParticleSnapshots::record`].
    pub fn finish<T: Real, const D: usize>(&mut self, t: T, step: u64, s: &State<T, D>) -> io::Result<()>
    where
        E: Eos<T>,
    {
        match &self.series {
            Some(series) if !series.ends_at(step) => self.write(t, step, s),
            _ => Ok(()),
        }
    }

    /// Writes the snapshot of step `step` (and the walls, with the first one).
    fn write<T: Real, const D: usize>(&mut self, t: T, step: u64, s: &State<T, D>) -> io::Result<()>
    where
        E: Eos<T>,
    {
        let Some(series) = &mut self.series else {
            return Ok(());
        };
        let mut snap = Snapshot::particles(s, self.n_active, &self.eos);
        let done = (|| {
            if let Some(c) = &self.vorticity {
                let n = snap.points.len();
                snap = c.add_to(core::mem::take(&mut snap), s, n)?;
            }
            if let Some(walls) = &self.walls {
                series.write_walls(walls)?;
            }
            if let Some((walls, entries)) = &mut self.moving {
                let name = format!("walls-{step:08}.vtu");
                walls.write(&series.dir.join(&name))?;
                entries.push((t.to_f64_() / self.time_unit, name));
                write_pvd(&series.dir.join("walls.pvd"), entries)?;
            }
            series.push(t.to_f64_() / self.time_unit, step, &snap)
        })();
        if let Err(e) = done {
            let e = io::Error::new(e.kind(), format!("cannot write to {}: {e}", series.dir.display()));
            self.series = None;
            return Err(e);
        }
        self.walls = None;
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

#[cfg(test)]
mod tests {
    use super::*;
    use sph_kernel::{Tait, WendlandC4};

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
        let back = Snapshot::read(&dir.join("snapshot-00000010.vtu")).unwrap();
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
        let back = Snapshot::read(&dir.join("snapshot-00000004.vtu")).unwrap();
        assert_eq!(back.points.len(), n - 3);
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

    /// box, with `h = 1.5 dx`.
    fn lattice(m: usize, v: impl Fn([f64; 2]) -> [f64; 2]) -> (State<f64, 2>, Domain<f64, 2>, Vec<f64>) {
        let dx = 1.0 / m as f64;
        let x: Vec<Vector<f64, 2>> = (0..m * m)
            .map(|k| Vector([((k % m) as f64 + 0.5) * dx, ((k / m) as f64 + 0.5) * dx]))
            .collect();
        let vel: Vec<Vector<f64, 2>> = x.iter().map(|p| Vector(v(p.0))).collect();
        let s = State::from_primitive(x, vec![dx * dx; m * m], &vec![1.0; m * m], &vel);
        (
            s,
            Domain::open(Vector([0.0, 0.0]), Vector([1.0, 1.0])),
            vec![1.5 * dx; m * m],
        )
    }

    /// The `vorticity` field of the snapshot `ParticleSnapshots` writes of `s`, read back.
    fn written_vorticity<T: Real>(name: &str, s: &State<T, 2>, domain: &Domain<T, 2>, h: &[T]) -> Vec<f64>
    where
        Tait<T>: Eos<T>,
    {
        let dir = std::env::temp_dir().join(format!("sph-io-vort-{name}-{}", std::process::id()));
        let eos = Tait::new(T::one(), T::lit(10.0));
        let mut obs =
            ParticleSnapshots::new(1, &dir, s.x.len(), eos, 1.0).with_vorticity::<WendlandC4, T, 2>(domain, h);
        obs.record(T::zero(), 0, s).unwrap();
        let back = Snapshot::read(&dir.join("snapshot-00000000.vtu")).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
        back.scalar_field("vorticity").expect("a vorticity field").to_vec()
    }

    #[test]
    fn the_vorticity_of_a_solid_body_rotation_is_twice_its_rate_and_a_uniform_flow_has_none() {
        let (omega, m) = (3.0, 24);
        let (s, domain, h) = lattice(m, |p| [-omega * (p[1] - 0.5), omega * (p[0] - 0.5)]);
        let w = written_vorticity("rotation", &s, &domain, &h);
        // Interior: particles whose support (2h = 3 dx) lies inside the square, where the
        // lattice sum is the same for all; within 2 % of 2 Omega.
        let dx = 1.0 / m as f64;
        let mut interior = 0;
        for (i, p) in s.x.iter().enumerate() {
            if p.0.iter().all(|c| *c > 3.0 * dx && *c < 1.0 - 3.0 * dx) {
                assert!((w[i] / (2.0 * omega) - 1.0).abs() < 0.02, "{p:?}: {}", w[i]);
                interior += 1;
            }
        }
        assert_eq!(interior, (m - 6) * (m - 6));
        // The same from an f32 run's state, to f32 round-off.
        let s32 = State::<f32, 2> {
            x: s.x.iter().map(Vector::cast).collect(),
            vol: s.vol.iter().map(|v| *v as f32).collect(),
            mass: s.mass.iter().map(|v| *v as f32).collect(),
            mom: s.mom.iter().map(Vector::cast).collect(),
            body: Vec::new(),
            erosion: Vec::new(),
            soil: Vec::new(),
        };
        let h32: Vec<f32> = h.iter().map(|h| *h as f32).collect();
        let w32 = written_vorticity("rotation32", &s32, &domain.cast(), &h32);
        assert!(w.iter().zip(&w32).all(|(a, b)| (a - b).abs() < 1e-4 * omega), "f32");
        // A uniform flow has none, at the edges too, where the support is cut.
        let (u, domain, h) = lattice(m, |_| [1.0, -0.5]);
        let w = written_vorticity("uniform", &u, &domain, &h);
        assert!(w.iter().all(|v| v.abs() < 1e-12), "{:?}", &w[..4]);
    }

    #[test]
    fn the_vorticity_in_a_periodic_box_takes_its_neighbours_across_the_edges() {
        // u = sin(2 pi y): omega = -du/dy = -2 pi cos(2 pi y), largest at the edges y = 0, 1,
        // whose particles see half their neighbours only through the minimum image.
        let m = 32;
        let b = sph_boundaries::PeriodicBox::<f64, 2>::new(1.0, m);
        let k = 2.0 * std::f64::consts::PI;
        let v: Vec<Vector<f64, 2>> = b.x.iter().map(|p| Vector([(k * p[1]).sin(), 0.0])).collect();
        let s = State::from_primitive(b.x.clone(), b.vol.clone(), &vec![1.0; b.x.len()], &v);
        let h = vec![1.5 * b.dx; b.x.len()];
        let worst = |domain: &Domain<f64, 2>, name: &str| {
            let w = written_vorticity(name, &s, domain, &h);
            s.x.iter()
                .zip(&w)
                .map(|(p, w)| (w + k * (k * p[1]).cos()).abs() / k)
                .fold(0.0, f64::max)
        };
        // The kernel's smoothing at 32 particles a wavelength: 1.9 % of the amplitude.
        let periodic = worst(&b.domain, "periodic");
        assert!(periodic < 0.025, "largest error {periodic} of the amplitude 2 pi");
        // The same box taken as open misses the neighbours across the edges.
        let open = worst(&Domain::open(b.domain.lo, b.domain.hi), "open");
        assert!(open > 0.3, "largest error {open} without the minimum image");
    }

    #[test]
    fn the_series_writes_its_walls_once_and_ends_at_the_last_step() {
        let b = sph_boundaries::PeriodicBox::<f64, 2>::new(1.0, 4);
        let n = b.x.len();
        let s = State::from_primitive(b.x.clone(), b.vol.clone(), &vec![1.0; n], &vec![Vector::zero(); n]);
        let dir = std::env::temp_dir().join(format!("sph-io-walls-{}", std::process::id()));
        let mut walls = sph_kernel::Walls::<f64, 2>::none();
        walls.push(Vector([0.5, 0.0]), Vector([0.0, -1.0]), 0.25);
        walls.push(Vector([0.5, 1.0]), Vector([0.0, 1.0]), 0.25);
        walls.velocity[1] = Vector([2.0, 0.0]);
        let mut obs = ParticleSnapshots::new(2, &dir, n, Tait::new(1.0, 10.0), 1.0).with_walls(&walls);
        for step in 0..5 {
            obs.record(step as f64, step, &s).unwrap();
        }
        // Step 4 was due: nothing more; then a run that ends at step 5 gets it.
        obs.finish(4.0, 4, &s).unwrap();
        assert_eq!(obs.series.as_ref().unwrap().entries().len(), 3);
        obs.finish(5.0, 5, &s).unwrap();
        let times: Vec<f64> = obs.series.as_ref().unwrap().entries().iter().map(|e| e.0).collect();
        assert_eq!(times, [0.0, 2.0, 4.0, 5.0]);
        let back = Snapshot::read(&dir.join("walls.vtu")).unwrap();
        assert_eq!(back, Snapshot::walls(&walls));
        assert_eq!(back.vector_field("velocity").unwrap()[1], [2.0, 0.0, 0.0]);
        assert_eq!(back.scalar_field("area").unwrap(), [0.25, 0.25]);
        std::fs::remove_dir_all(&dir).unwrap();
        // No walls, no file; smoothing lengths that do not match the state end the series.
        let mut obs = ParticleSnapshots::new(1, &dir, n, Tait::new(1.0, 10.0), 1.0)
            .with_walls(&sph_kernel::Walls::<f64, 2>::none())
            .with_vorticity::<WendlandC4, f64, 2>(&b.domain, &vec![0.1; n - 1]);
        let e = obs.record(0.0, 0, &s).unwrap_err();
        assert!(e.to_string().contains("15 smoothing lengths for 16 particles"), "{e}");
        assert!(obs.series.is_none() && !dir.join("walls.vtu").exists());
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn a_3d_snapshot_carries_the_vorticity_vector() {
        // A shear flow u = (0, 0, a x) in an open 8^3 box: curl v = (0, -a, 0) inside.
        let (m, a) = (8, 2.0);
        let dx = 1.0 / m as f64;
        let n = m * m * m;
        let x: Vec<Vector<f64, 3>> = (0..n)
            .map(|q| Vector([q % m, (q / m) % m, q / (m * m)].map(|i| (i as f64 + 0.5) * dx)))
            .collect();
        let vel: Vec<Vector<f64, 3>> = x.iter().map(|p| Vector([0.0, 0.0, a * p[0]])).collect();
        let s = State::from_primitive(x.clone(), vec![dx * dx * dx; n], &vec![1.0; n], &vel);
        let domain = Domain::open(Vector([0.0; 3]), Vector([1.0; 3]));
        let dir = std::env::temp_dir().join(format!("sph-io-vort-3d-{}", std::process::id()));
        let mut obs = ParticleSnapshots::new(1, &dir, n, Tait::new(1.0, 10.0), 1.0)
            .with_vorticity::<WendlandC4, f64, 3>(&domain, &vec![1.5 * dx; n]);
        obs.record(0.0, 0, &s).unwrap();
        let back = Snapshot::read(&dir.join("snapshot-00000000.vtu")).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
        assert!(back.scalar_field("vorticity").is_none());
        let w = back.vector_field("vorticity").expect("a vorticity vector");
        assert_eq!(w.len(), n);
        let centre = (m / 2) * m * m + (m / 2) * m + m / 2;
        assert!((w[centre][1] / -a - 1.0).abs() < 0.02, "{:?}", w[centre]);
        assert!(
            w[centre][0].abs() < 1e-12 && w[centre][2].abs() < 1e-12,
            "{:?}",
            w[centre]
        );
    }
}
