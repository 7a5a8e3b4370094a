//! Checkpoint and restart: the full state of a [`Simulation`] (time, step and evaluation
//! counts, positions, volumes, masses, momenta of every particle, ghosts included, the
//! boundary's memory, a multistep integrator's history and the damping filter's state) in a
//! small binary file with every `f64` stored bit for bit, a checksum, and room for what the
//! caller keeps beside it (a case's monitors), written atomically.
//!
//! Format (little endian): the 8 bytes `SPHCKPT4`, the dimension `D` (u32), the particle count
//! `n` (u64), `t` (f64 bits), `step` (u64), `evaluations` (u64), then the state's fields: `x`
//! (n D f64), `vol`, `mass` (n f64 each), `mom` (n D f64), and the free bodies' coordinates,
//! the eroding walls' recession and the soil's state, each as its length (u64) and its values;
//! the boundary's memory ([`Boundary::memory`]): its
//! length (u64) and its values; the integrator's history ([`sph_solvers::Workspace::parts`]):
//! its depth (u64; 0 and nothing more when there is none), the two past step sizes, the end
//! of the last step, the number of states (u64) and each state as its particle count (u64)
//! and its fields; the damping filter ([`sph_solvers::FrequencyDamping::filtered`]): its
//! particle count (u64; 0 for none) and its masses and momenta; the caller's bytes (a length
//! and the bytes); and last the CRC-32 (u32) of everything before it. A file whose checksum does
//! not match is refused, so a write cut short is never taken for a checkpoint.
//!
//! Files of the earlier formats still read: `SPHCKPT3` (no bodies, recession or soil),
//! `SPHCKPT2` (the state and the boundary's memory, no checksum) and `SPHCKPT1` (the state
//! alone); what they lack starts afresh.
//!
//! The operator and the boundary are not stored, beyond the boundary's memory: they are rebuilt
//! from the scene, and [`restore`] checks that the particle count matches. In a fixed (Eulerian) or moving frame
//! the operator's geometry is rebuilt from the restored positions on the first evaluation, so
//! N steps, a checkpoint, a restart and N more steps give the same bits as 2N steps straight;
//! the carried frame's is built from the scene's positions before they are replaced (see
//! [`restore`]).

use sph_kernel::{Boundary, Eos, Frame, Kernel, Limiter, Real, RiemannSolver, State, Vector, Viscosity};
use sph_solvers::run::Checkpoint;
use sph_solvers::{Simulation, Workspace};
use std::io;
use std::path::Path;

const MAGIC: &[u8; 8] = b"SPHCKPT4";
/// The third format: the state without its bodies, recession and soil (still read).
const MAGIC_V3: &[u8; 8] = b"SPHCKPT3";
/// The second format: no history, filter, caller's bytes or checksum (still read).
const MAGIC_V2: &[u8; 8] = b"SPHCKPT2";
/// The first format, without the boundary's memory either (still read).
const MAGIC_V1: &[u8; 8] = b"SPHCKPT1";

/// A multistep integrator's history as a checkpoint stores it (see [`Workspace::parts`]).
#[derive(Clone, Debug, PartialEq)]
pub struct History<const D: usize> {
    /// The workspace's states, scratch and history.
    pub states: Vec<State<f64, D>>,
    /// The past step sizes, the latest first.
    pub steps: [f64; 2],
    /// The history's depth.
    pub depth: usize,
    /// Where the last step ended.
    pub t_last: f64,
}

/// A checkpoint with everything besides the state that a run needs to go on exactly.
#[derive(Clone, Debug, PartialEq)]
pub struct Saved<const D: usize> {
    /// Time, step and state.
    pub checkpoint: Checkpoint<f64, D>,
    /// Right-hand-side evaluations up to the checkpoint.
    pub evaluations: u64,
    /// The integrator's history (`None`: none was kept, the integrator starts afresh).
    pub history: Option<History<D>>,
    /// The damping filter's state `(mass, momentum)` (`None`: no damping, or not yet started).
    pub filter: Option<(Vec<f64>, Vec<Vector<f64, D>>)>,
    /// What the caller stored beside the state (empty for none).
    pub extra: Vec<u8>,
}

struct Writer(Vec<u8>);

impl Writer {
    fn u64(&mut self, v: u64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn f<T: Real>(&mut self, v: T) {
        self.u64(v.to_f64_().to_bits());
    }
    fn vectors<T: Real, const D: usize>(&mut self, v: &[Vector<T, D>]) {
        v.iter().flat_map(|x| x.0).for_each(|c| self.f(c));
    }
    fn scalars<T: Real>(&mut self, v: &[T]) {
        v.iter().for_each(|&c| self.f(c));
    }
    /// Positions, volumes, masses and momenta: the fields of every format.
    fn flow_fields<T: Real, const D: usize>(&mut self, s: &State<T, D>) {
        self.vectors(&s.x);
        self.scalars(&s.vol);
        self.scalars(&s.mass);
        self.vectors(&s.mom);
    }
    fn fields<T: Real, const D: usize>(&mut self, s: &State<T, D>) {
        self.flow_fields(s);
        for extra in [&s.body, &s.erosion, &s.soil] {
            self.u64(extra.len() as u64);
            self.scalars(extra);
        }
    }
}

/// A workspace's parts as [`Workspace::parts`] lends them.
type WorkspaceParts<'a, T, const D: usize> = (&'a [State<T, D>], [T; 2], usize, T);

/// The parts of a checkpoint besides the time, counts and state, borrowed from where they live.
struct Extras<'a, T, const D: usize> {
    memory: &'a [T],
    history: Option<WorkspaceParts<'a, T, D>>,
    filter: Option<(&'a [T], &'a [Vector<T, D>])>,
    extra: &'a [u8],
}

/// A time, step, evaluation count, state and the rest in the checkpoint format.
fn encode<T: Real, const D: usize>(t: T, step: u64, evaluations: u64, s: &State<T, D>, e: Extras<'_, T, D>) -> Vec<u8> {
    let n = s.x.len();
    let mut w = Writer(Vec::with_capacity(
        96 + 8 * (n * (2 * D + 2) + e.memory.len()) + e.extra.len(),
    ));
    w.0.extend_from_slice(MAGIC);
    w.0.extend_from_slice(&(D as u32).to_le_bytes());
    w.u64(n as u64);
    w.f(t);
    w.u64(step);
    w.u64(evaluations);
    w.fields(s);
    w.u64(e.memory.len() as u64);
    w.scalars(e.memory);
    match e.history {
        Some((states, steps, depth, t_last)) if depth > 0 => {
            w.u64(depth as u64);
            w.f(steps[0]);
            w.f(steps[1]);
            w.f(t_last);
            w.u64(states.len() as u64);
            for st in states {
                w.u64(st.x.len() as u64);
                w.fields(st);
            }
        }
        _ => w.u64(0),
    }
    match e.filter {
        Some((mass, mom)) if !mass.is_empty() => {
            w.u64(mass.len() as u64);
            w.scalars(mass);
            w.vectors(mom);
        }
        _ => w.u64(0),
    }
    w.u64(e.extra.len() as u64);
    w.0.extend_from_slice(e.extra);
    let crc = crc32fast::hash(&w.0);
    w.0.extend_from_slice(&crc.to_le_bytes());
    w.0
}

/// The checkpoint of `sim` as bytes, with the caller's `extra` bytes beside it (an `f32`
/// run's values are stored as the `f64` they convert to exactly, so they read back to the same
/// bits).
pub fn to_bytes_with<T: Real, const D: usize, K, E, R, L, V, F, B: Boundary<T, D>>(
    sim: &Simulation<T, D, K, E, R, L, V, F, B>,
    extra: &[u8],
) -> Vec<u8> {
    let memory = sim.bc.memory();
    encode(
        sim.t,
        sim.step,
        sim.evaluations,
        &sim.state,
        Extras {
            memory: &memory,
            history: Some(sim.workspace.parts()),
            filter: sim.damping().map(|d| d.filtered()),
            extra,
        },
    )
}

/// The checkpoint of `sim` as bytes.
pub fn to_bytes<T: Real, const D: usize, K, E, R, L, V, F, B: Boundary<T, D>>(
    sim: &Simulation<T, D, K, E, R, L, V, F, B>,
) -> Vec<u8> {
    to_bytes_with(sim, &[])
}

/// Writes a [`Checkpoint`] (for example [`Simulation::last_good`] after a blow-up) to `path`
/// atomically, in the same format as [`save`], with `evaluations` as its evaluation count
/// (and no integrator history or filter state: a run from it starts those afresh).
pub fn save_checkpoint<T: Real, const D: usize>(path: &Path, c: &Checkpoint<T, D>, evaluations: u64) -> io::Result<()> {
    let extras = Extras {
        memory: &c.memory,
        history: None,
        filter: None,
        extra: &[],
    };
    write_durable(path, &encode(c.t, c.step, evaluations, &c.state, extras))
}

/// Writes the checkpoint of `sim` to `path` atomically.
pub fn save<T: Real, const D: usize, K, E, R, L, V, F, B: Boundary<T, D>>(
    path: &Path,
    sim: &Simulation<T, D, K, E, R, L, V, F, B>,
) -> io::Result<()> {
    write_durable(path, &to_bytes(sim))
}

/// Writes the checkpoint of `sim` with the caller's `extra` bytes to `path` atomically.
pub fn save_with<T: Real, const D: usize, K, E, R, L, V, F, B: Boundary<T, D>>(
    path: &Path,
    sim: &Simulation<T, D, K, E, R, L, V, F, B>,
    extra: &[u8],
) -> io::Result<()> {
    write_durable(path, &to_bytes_with(sim, extra))
}

/// [`crate::write_atomic`], with the bytes on disk (not only in the system's cache) before the
/// rename, so that a checkpoint survives a crash of the machine as well as of the process.
fn write_durable(path: &Path, bytes: &[u8]) -> io::Result<()> {
    use std::io::Write;
    if let Some(dir) = path.parent() {
        if !dir.as_os_str().is_empty() {
            std::fs::create_dir_all(dir)?;
        }
    }
    let name = path
        .file_name()
        .ok_or_else(|| io::Error::new(io::ErrorKind::InvalidInput, "path has no file name"))?;
    let tmp = path.with_file_name(format!(".{}.tmp{}", name.to_string_lossy(), std::process::id()));
    let mut f = std::fs::File::create(&tmp)?;
    f.write_all(bytes)?;
    f.sync_all()?;
    drop(f);
    std::fs::rename(&tmp, path)
}

fn invalid(msg: String) -> io::Error {
    io::Error::new(io::ErrorKind::InvalidData, msg)
}

/// Reads the fields of a checkpoint in order, refusing to read past its end.
struct Reader<'a> {
    bytes: &'a [u8],
    pos: usize,
}

impl Reader<'_> {
    fn u64(&mut self) -> io::Result<u64> {
        let b = self
            .bytes
            .get(self.pos..self.pos + 8)
            .ok_or_else(|| invalid(format!("the checkpoint ends early ({} bytes)", self.bytes.len())))?;
        self.pos += 8;
        Ok(u64::from_le_bytes(b.try_into().expect("8 bytes")))
    }
    fn f(&mut self) -> io::Result<f64> {
        self.u64().map(f64::from_bits)
    }
    /// A count of `per`-value items, checked against the bytes left.
    fn count(&mut self, per: usize, what: &str) -> io::Result<usize> {
        let n = self.u64()?;
        let left = (self.bytes.len() - self.pos) as u128;
        if n as u128 * per as u128 * 8 > left {
            return Err(invalid(format!(
                "the checkpoint's {what} count {n} does not fit in its {left} remaining bytes"
            )));
        }
        Ok(n as usize)
    }
    fn scalars(&mut self, n: usize) -> io::Result<Vec<f64>> {
        (0..n).map(|_| self.f()).collect()
    }
    fn vectors<const D: usize>(&mut self, n: usize) -> io::Result<Vec<Vector<f64, D>>> {
        (0..n)
            .map(|_| {
                let mut v = [0.0; D];
                for c in &mut v {
                    *c = self.f()?;
                }
                Ok(Vector(v))
            })
            .collect()
    }
    /// A state's fields; before the fourth format, without bodies, recession or soil.
    fn fields<const D: usize>(&mut self, n: usize, version: u8) -> io::Result<State<f64, D>> {
        let mut s = State {
            x: self.vectors(n)?,
            vol: self.scalars(n)?,
            mass: self.scalars(n)?,
            mom: self.vectors(n)?,
            body: Vec::new(),
            erosion: Vec::new(),
            soil: Vec::new(),
        };
        if version >= 4 {
            for (extra, what) in [
                (&mut s.body, "body coordinate"),
                (&mut s.erosion, "recession"),
                (&mut s.soil, "soil"),
            ] {
                let m = self.count(1, what)?;
                *extra = self.scalars(m)?;
            }
        }
        Ok(s)
    }
}

/// Reads a checkpoint from bytes; a wrong magic, dimension, length or checksum is an error.
pub fn from_bytes<const D: usize>(bytes: &[u8]) -> io::Result<Saved<D>> {
    let version = match bytes.get(..8) {
        Some(m) if m == MAGIC => 4,
        Some(m) if m == MAGIC_V3 => 3,
        Some(m) if m == MAGIC_V2 => 2,
        Some(m) if m == MAGIC_V1 => 1,
        Some(m) if m.starts_with(b"SPHCKPT") => {
            return Err(invalid(format!(
                "a checkpoint of format {:?}, which this version does not read (it reads 1 to 4)",
                m[7] as char
            )))
        }
        _ => return Err(invalid("not an SPH checkpoint (bad header)".into())),
    };
    let body = if version >= 3 {
        if bytes.len() < 12 {
            return Err(invalid("the checkpoint ends early".into()));
        }
        let (body, crc) = bytes.split_at(bytes.len() - 4);
        if crc32fast::hash(body) != u32::from_le_bytes(crc.try_into().expect("4 bytes")) {
            return Err(invalid(
                "the checkpoint's checksum does not match its contents (a write cut short, or a damaged file)".into(),
            ));
        }
        body
    } else {
        bytes
    };
    let dim = body
        .get(8..12)
        .map(|b| u32::from_le_bytes(b.try_into().expect("4 bytes")) as usize)
        .ok_or_else(|| invalid("the checkpoint ends early".into()))?;
    if dim != D {
        return Err(invalid(format!("the checkpoint is {dim}D, the simulation {D}D")));
    }
    let mut r = Reader { bytes: body, pos: 12 };
    let n = r.count(2 * D + 2, "particle")?;
    let t = r.f()?;
    let step = r.u64()?;
    let evaluations = r.u64()?;
    let state = r.fields(n, version)?;
    let memory = if version >= 2 {
        let m = r.count(1, "boundary value")?;
        r.scalars(m)?
    } else {
        Vec::new()
    };
    let (mut history, mut filter, mut extra) = (None, None, Vec::new());
    if version >= 3 {
        let depth = r.u64()? as usize;
        if depth > 0 {
            let steps = [r.f()?, r.f()?];
            let t_last = r.f()?;
            let count = r.count(1, "history state")?;
            let states = (0..count)
                .map(|_| {
                    let m = r.count(2 * D + 2, "history particle")?;
                    r.fields(m, version)
                })
                .collect::<io::Result<Vec<_>>>()?;
            history = Some(History {
                states,
                steps,
                depth,
                t_last,
            });
        }
        let m = r.count(D + 1, "filter particle")?;
        if m > 0 {
            filter = Some((r.scalars(m)?, r.vectors(m)?));
        }
        let len = r.u64()? as usize;
        extra = body
            .get(r.pos..r.pos.saturating_add(len))
            .ok_or_else(|| invalid("the checkpoint's stored bytes run past its end".into()))?
            .to_vec();
        r.pos += len;
    }
    if r.pos != body.len() {
        return Err(invalid(format!(
            "the checkpoint of {n} particles should be {} bytes, it is {}",
            r.pos + (bytes.len() - body.len()),
            bytes.len()
        )));
    }
    Ok(Saved {
        checkpoint: Checkpoint { t, step, state, memory },
        evaluations,
        history,
        filter,
        extra,
    })
}

/// Reads the checkpoint at `path` into `sim` ([`load`] then [`restore`]): a restart. Returns
/// the caller's bytes.
pub fn restart<T: Real, const D: usize, K, E, R, L, V, F, B: Boundary<T, D>>(
    sim: &mut Simulation<T, D, K, E, R, L, V, F, B>,
    path: &Path,
) -> io::Result<Vec<u8>>
where
    K: Kernel,
    E: Eos<T>,
    R: RiemannSolver<T>,
    L: Limiter,
    V: Viscosity<T, D>,
    F: Frame,
{
    restore(sim, load::<D>(path)?)
}

/// Writes [`Simulation::last_good`], the state one step before a blow-up (kept when
/// [`Simulation::keep_last_good`] is set), to `path` as a checkpoint that [`restart`] goes on
/// from; returns its step and time, or `None` when no state was kept.
pub fn save_last_good<T: Real, const D: usize, K, E, R, L, V, F, B>(
    sim: &Simulation<T, D, K, E, R, L, V, F, B>,
    path: &Path,
) -> io::Result<Option<(u64, f64)>> {
    let Some(good) = &sim.last_good else {
        return Ok(None);
    };
    save_checkpoint(path, good, sim.evaluations)?;
    Ok(Some((good.step, good.t.to_f64_())))
}

/// Reads a checkpoint file.
pub fn load<const D: usize>(path: &Path) -> io::Result<Saved<D>> {
    from_bytes(&std::fs::read(path)?)
}

/// Puts a saved state into `sim` (a fresh simulation built from the same scene): time, step,
/// evaluation count, state, the boundary's memory, the integrator's history and, when `sim`
/// damps, the filter's state. The particle count must match the operator's, and the memory's
/// length the boundary's. An `f32` simulation takes the values rounded to `f32` (exact for a
/// checkpoint an `f32` run wrote). Returns the caller's bytes.
pub fn restore<T: Real, const D: usize, K, E, R, L, V, F, B: Boundary<T, D>>(
    sim: &mut Simulation<T, D, K, E, R, L, V, F, B>,
    saved: Saved<D>,
) -> io::Result<Vec<u8>>
where
    K: Kernel,
    E: Eos<T>,
    R: RiemannSolver<T>,
    L: Limiter,
    V: Viscosity<T, D>,
    F: Frame,
{
    let n = saved.checkpoint.state.x.len();
    if n != sim.op.h.len() {
        return Err(invalid(format!(
            "the checkpoint has {n} particles, the simulation {}",
            sim.op.h.len()
        )));
    }
    // The carried frame builds its pair geometry once: from the positions the simulation holds
    // (the scene's, in one fresh from it), not from the checkpoint's, which the window has
    // carried away (their differences would change in the last bits, and the pairs might come
    // in another order), so that a resumed run goes on as the uninterrupted one.
    if F::RIGID && !sim.op.is_built() {
        sim.op.build(&sim.state);
    }
    let c = saved.checkpoint;
    let memory: Vec<T> = c.memory.iter().map(|&v| T::lit(v)).collect();
    sim.bc
        .restore_memory(&memory)
        .map_err(|e| invalid(format!("the checkpoint's boundary memory does not fit: {e}")))?;
    let vecs =
        |v: Vec<Vector<f64, D>>| -> Vec<Vector<T, D>> { v.into_iter().map(|x| Vector(x.0.map(T::lit))).collect() };
    let scalars = |v: Vec<f64>| -> Vec<T> { v.into_iter().map(T::lit).collect() };
    let state = |s: State<f64, D>| State {
        x: vecs(s.x),
        vol: scalars(s.vol),
        mass: scalars(s.mass),
        mom: vecs(s.mom),
        body: scalars(s.body),
        erosion: scalars(s.erosion),
        soil: scalars(s.soil),
    };
    if let Some(d) = sim.damping_mut() {
        let (mass, mom) = saved.filter.unwrap_or_default();
        d.set_filtered(scalars(mass), vecs(mom)).map_err(invalid)?;
    }
    sim.workspace = match saved.history {
        Some(h) => Workspace::from_parts(
            h.states.into_iter().map(state).collect(),
            h.steps.map(T::lit),
            h.depth,
            T::lit(h.t_last),
        ),
        None => Workspace::new(),
    };
    sim.t = T::lit(c.t);
    sim.step = c.step;
    sim.evaluations = saved.evaluations;
    sim.state = state(c.state);
    Ok(saved.extra)
}

#[cfg(test)]
mod tests {
    use super::*;
    use sph_boundaries::PeriodicBox;
    use sph_kernel::{Config, Eulerian, FaceGradient, Lagrangian, LowDissipation, SphAle, Tait, VanLeer, WendlandC4};
    use sph_solvers::{RunConfig, SspRk3};

    /// A 12 x 12 periodic box with a shear wave and a density wave of amplitude `bump`.
    fn sim<F: sph_kernel::Frame>(
        frame: F,
        bump: f64,
    ) -> Simulation<f64, 2, WendlandC4, Tait<f64>, LowDissipation, VanLeer, FaceGradient, F, ()> {
        let b = PeriodicBox::<f64, 2>::new(1.0, 12);
        let m = b.x.len();
        let tau = 2.0 * std::f64::consts::PI;
        let rho: Vec<f64> = b.x.iter().map(|x| 1.0 + bump * (tau * x[0]).cos()).collect();
        let v: Vec<Vector<f64, 2>> =
            b.x.iter()
                .map(|x| Vector([0.2 * (tau * x[1]).sin(), 0.1 * (tau * x[0]).sin()]))
                .collect();
        let s = State::from_primitive(b.x.clone(), b.vol.clone(), &rho, &v);
        let op = SphAle::new(
            WendlandC4,
            Tait::new(1.0, 10.0),
            LowDissipation,
            VanLeer,
            FaceGradient,
            frame,
            Config {
                mu: 0.01,
                ..Config::default()
            },
            b.domain,
            vec![1.5 * b.dx; m],
        );
        Simulation::new(op, (), s)
    }

    fn bits(s: &State<f64, 2>) -> Vec<u64> {
        s.x.iter()
            .flat_map(|x| x.0)
            .chain(s.vol.iter().copied())
            .chain(s.mass.iter().copied())
            .chain(s.mom.iter().flat_map(|m| m.0))
            .map(f64::to_bits)
            .collect()
    }

    fn restart_matches_straight<F: sph_kernel::Frame + Copy>(frame: F, bump: f64, name: &str) {
        let n_steps = 15;
        let cfg = RunConfig {
            cfl: 0.5,
            max_steps: n_steps,
            ..RunConfig::until(1e9, 10.0)
        };
        let mut straight = sim(frame, bump);
        straight.run(SspRk3, &cfg, &mut ()).unwrap();
        straight.run(SspRk3, &cfg, &mut ()).unwrap();

        let mut first = sim(frame, bump);
        first.run(SspRk3, &cfg, &mut ()).unwrap();
        let path = std::env::temp_dir().join(format!("sph-io-ckpt-{name}-{}/state.ckpt", std::process::id()));
        save(&path, &first).unwrap();
        drop(first);
        let mut second = sim(frame, bump);
        restore(&mut second, load(&path).unwrap()).unwrap();
        assert_eq!(second.step, n_steps);
        second.run(SspRk3, &cfg, &mut ()).unwrap();

        assert_eq!(second.step, 2 * n_steps);
        assert_eq!(second.t.to_bits(), straight.t.to_bits(), "{name}: time");
        assert_eq!(second.evaluations, straight.evaluations);
        // The flow moved: the test would catch a restart that dropped the state.
        let initial = sim(frame, bump);
        assert_ne!(bits(&straight.state), bits(&initial.state), "{name}: nothing happened");
        assert_eq!(bits(&second.state), bits(&straight.state), "{name}: state differs");
        std::fs::remove_dir_all(path.parent().unwrap()).unwrap();
    }

    #[test]
    fn n_steps_checkpoint_restart_n_steps_is_bit_identical_to_2n_straight() {
        restart_matches_straight(Eulerian, 0.01, "eulerian");
        restart_matches_straight(Lagrangian, 0.01, "lagrangian");
    }

    #[test]
    fn a_saved_checkpoint_struct_reads_back_bit_for_bit() {
        let s = sim(Eulerian, 0.01);
        let c = Checkpoint {
            t: 0.25,
            step: 7,
            state: s.state.clone(),
            memory: vec![0.5, -3.0e-300, 1.0e10],
        };
        let path = std::env::temp_dir().join(format!("sph-io-ckpt-struct-{}/last-good.ckpt", std::process::id()));
        save_checkpoint(&path, &c, 21).unwrap();
        let back = load::<2>(&path).unwrap();
        assert_eq!(back.checkpoint, c);
        assert_eq!(back.evaluations, 21);
        std::fs::remove_dir_all(path.parent().unwrap()).unwrap();
    }

    /// The state and memory of `s` in the second format (as the previous version wrote it).
    fn v2_bytes(
        s: &Simulation<f64, 2, WendlandC4, Tait<f64>, LowDissipation, VanLeer, FaceGradient, Eulerian, ()>,
    ) -> Vec<u8> {
        let mut w = Writer(MAGIC_V2.to_vec());
        w.0.extend_from_slice(&2u32.to_le_bytes());
        w.u64(s.state.x.len() as u64);
        w.f(s.t);
        w.u64(s.step);
        w.u64(s.evaluations);
        w.flow_fields(&s.state);
        w.u64(0);
        w.0
    }

    #[test]
    fn a_checkpoint_keeps_the_bodies_the_recession_and_the_soil_bit_for_bit() {
        let mut s = sim(Eulerian, 0.01);
        s.state.body = vec![0.1, -2.5e-17, 3.0, f64::MIN_POSITIVE];
        s.state.erosion = vec![1e-9; 3];
        s.state.soil = vec![0.25];
        let back = from_bytes::<2>(&to_bytes(&s)).unwrap().checkpoint.state;
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&back.body), bits(&s.state.body));
        assert_eq!(bits(&back.erosion), bits(&s.state.erosion));
        assert_eq!(bits(&back.soil), bits(&s.state.soil));
        // The third format has none of them: a file of it reads with them empty.
        let v4 = to_bytes(&sim(Eulerian, 0.01));
        let mut v3 = v4[..v4.len() - 4].to_vec();
        v3[..8].copy_from_slice(MAGIC_V3);
        // The three empty lengths after the state's fields (n particles of 2D + 2 values,
        // after the 44 bytes of header, time and counts).
        let n = s.state.x.len();
        let at = 44 + 8 * n * 6;
        assert_eq!(v3[at..at + 24], [0u8; 24]);
        v3.drain(at..at + 24);
        let crc = crc32fast::hash(&v3);
        v3.extend_from_slice(&crc.to_le_bytes());
        let old = from_bytes::<2>(&v3).unwrap();
        assert_eq!(bits(&old.checkpoint.state.mass), bits(&s.state.mass));
        assert!(old.checkpoint.state.body.is_empty());
    }

    #[test]
    fn earlier_format_checkpoints_still_read_with_what_they_lack_empty() {
        let s = sim(Eulerian, 0.01);
        let v3 = from_bytes::<2>(&to_bytes(&s)).unwrap();
        let v2 = v2_bytes(&s);
        // The first format: another magic, and no memory length at the end.
        let mut v1 = v2[..v2.len() - 8].to_vec();
        v1[..8].copy_from_slice(MAGIC_V1);
        let (a, b) = (from_bytes::<2>(&v1).unwrap(), from_bytes::<2>(&v2).unwrap());
        assert_eq!(a, b);
        assert_eq!(a, v3);
        assert!(a.checkpoint.memory.is_empty() && a.history.is_none() && a.extra.is_empty());
        // A memory length that does not match the bytes after it is an error.
        let mut bad = v2.clone();
        let k = bad.len() - 8;
        bad[k..].copy_from_slice(&3u64.to_le_bytes());
        assert!(from_bytes::<2>(&bad).is_err());
        // A later format is named as such.
        let mut later = to_bytes(&s);
        later[7] = b'9';
        let e = from_bytes::<2>(&later).unwrap_err().to_string();
        assert!(e.contains("format '9'"), "{e}");
    }

    #[test]
    fn a_multistep_history_and_the_callers_bytes_survive_a_checkpoint() {
        use sph_solvers::Ab3;
        let cfg = RunConfig {
            cfl: 0.2,
            max_steps: 12,
            ..RunConfig::until(1e9, 10.0)
        };
        let mut straight = sim(Eulerian, 0.01);
        straight.run(Ab3, &cfg, &mut ()).unwrap();
        let bytes = to_bytes_with(&straight, b"monitors");
        straight.run(Ab3, &cfg, &mut ()).unwrap();
        let mut resumed = sim(Eulerian, 0.01);
        let extra = restore(&mut resumed, from_bytes::<2>(&bytes).unwrap()).unwrap();
        assert_eq!(extra, b"monitors");
        assert_eq!(resumed.workspace.depth(), 2, "the history came back");
        resumed.run(Ab3, &cfg, &mut ()).unwrap();
        assert_eq!(
            bits(&resumed.state),
            bits(&straight.state),
            "AB3 went on as it would have"
        );
    }

    #[test]
    fn a_damaged_checkpoint_is_an_error_not_a_panic() {
        let s = sim(Eulerian, 0.01);
        let bytes = to_bytes(&s);
        assert!(from_bytes::<2>(&bytes).is_ok());
        assert!(from_bytes::<2>(&bytes[..bytes.len() - 1]).is_err());
        // One flipped bit anywhere is caught by the checksum.
        let mut flipped = bytes.clone();
        flipped[100] ^= 4;
        let e = from_bytes::<2>(&flipped).unwrap_err().to_string();
        assert!(e.contains("checksum"), "{e}");
        assert!(from_bytes::<3>(&bytes).is_err());
        assert!(from_bytes::<2>(b"SPHCKPT0").is_err());
        let mut other = sim(Eulerian, 0.01);
        let mut small = from_bytes::<2>(&bytes).unwrap();
        small.checkpoint.state.x.pop();
        assert!(restore(&mut other, small).is_err());
    }
}
