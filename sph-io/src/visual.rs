//! Visual debugging of a run in the Rerun viewer, for any 2D or 3D case: what a recording is
//! asked for ([`Visual`]: viewer or `.rrd` file, the field that colours the particles, how
//! often), what a case shows besides its particles ([`Scene`]), and the observer glue
//! ([`Recorder`]) that logs particles, walls and monitors through the `rerun` module.
//!
//! The recording itself needs the `rerun` feature of this crate (off by default: it pulls in
//! the Rerun SDK, about 400 crates). Built without it, asking for a recording is an input error
//! (exit code 2) that says how to rebuild; everything else here ([`field_values`],
//! [`contour`], the no-op [`Recorder`]) is plain code that compiles and is tested in every
//! build.
//!
//! What a recording holds (entity paths):
//! - `world/particles`: the fluid particles (`Points2D`, or `Points3D` in 3D), coloured by the
//!   chosen field through
//!   a colour map with a stated range, radius half the local spacing; the field's values ride
//!   along as a per-point component named after the field. Logged every `--rerun-every` steps
//!   (and at the first step of the run).
//! - `world/walls/elements`, `world/walls/normals` (static): wall elements and their outward
//!   normals (`Arrows2D` or `Arrows3D`); `world/walls/outline` (static): the walls or the
//!   body's contour as line strips; `world/box` (static): the computational box.
//! - `monitors/<name>`: every monitor the case computes, as a time series, each time it is
//!   computed.
//! - `info` (static): the case, the field, its colour range and units.
//!
//! Timelines: `time` (the case's time variable, logged as seconds: seconds for Poiseuille,
//! D/U for the cylinder, the box's time unit for Taylor-Green) and `step`.

use crate::run::RunError;
use sph_kernel::{Domain, Eos, Kernel, State, Tait, Walls};
use sph_solvers::monitors::field::curl;
use std::path::PathBuf;

/// How to get a build that records.
pub const ENABLE_HINT: &str =
    "rebuild with the `rerun` feature (for the `sph` binary: cargo run --release -p cli --features rerun -- ...)";

/// The field that colours the particles.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Field {
    /// Pressure from the equation of state.
    #[default]
    Pressure,
    /// Velocity magnitude.
    Speed,
    /// Vorticity `dv/dx - du/dy` in 2D, the magnitude of the vorticity vector in 3D: an SPH curl
    /// over the kernel neighbours.
    Vorticity,
}

impl Field {
    /// The name used for the per-point component and in notes.
    pub fn name(self) -> &'static str {
        match self {
            Field::Pressure => "pressure",
            Field::Speed => "speed",
            Field::Vorticity => "vorticity",
        }
    }
}

/// A colour range `lo..hi` of the field.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    /// Value drawn with the palette's first colour.
    pub lo: f64,
    /// Value drawn with the palette's last colour.
    pub hi: f64,
}

/// Parses `LO,HI` (finite, `LO < HI`).
pub fn parse_range(s: &str) -> Result<Range, String> {
    let (a, b) = s
        .split_once(',')
        .ok_or_else(|| format!("{s:?}: expected LO,HI (for example -0.5,0.5)"))?;
    let num = |t: &str| t.trim().parse::<f64>().map_err(|e| format!("{t:?}: {e}"));
    let r = Range {
        lo: num(a)?,
        hi: num(b)?,
    };
    if !(r.lo.is_finite() && r.hi.is_finite() && r.lo < r.hi) {
        return Err(format!("{s:?}: LO and HI must be finite with LO < HI"));
    }
    Ok(r)
}

/// A recording a case makes (see the [module documentation](self)).
#[derive(Clone, Debug, PartialEq)]
pub struct Visual {
    /// Stream to a viewer.
    pub viewer: bool,
    /// Save to this `.rrd` file.
    pub rrd: Option<PathBuf>,
    /// Field that colours the particles.
    pub field: Field,
    /// Steps between particle frames.
    pub every: u64,
    /// Colour range (`None`: the case's default).
    pub range: Option<Range>,
}

impl Visual {
    /// The flag the error is reported on.
    fn flag(&self) -> &'static str {
        if self.viewer {
            "rerun"
        } else {
            "rrd"
        }
    }

    /// Checks the settings, and that this build can record at all.
    pub fn validate(&self) -> Result<(), RunError> {
        if !cfg!(feature = "rerun") {
            return Err(RunError::input(
                self.flag(),
                format!("this build has no Rerun support; {ENABLE_HINT}"),
            ));
        }
        if self.every == 0 {
            return Err(RunError::input("rerun-every", "0 steps between frames".into()));
        }
        if let Some(p) = &self.rrd {
            if p.as_os_str().is_empty() || p.is_dir() {
                return Err(RunError::input("rrd", format!("{:?} is not a file name", p.display())));
            }
        }
        Ok(())
    }
}

/// Default colour ranges of the three fields, in the case's units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scales {
    /// Pressure.
    pub pressure: Range,
    /// Speed.
    pub speed: Range,
    /// Vorticity.
    pub vorticity: Range,
}

/// What a case shows besides its particles, in dimension `D` (2 or 3): geometry, units and
/// the data the fields need.
#[derive(Clone, Debug)]
pub struct Scene<const D: usize> {
    /// The subcommand (shown in `info`).
    pub case: String,
    /// Units of length, pressure, speed, vorticity and time (shown in `info`).
    pub units: String,
    /// Active (fluid) particles; ghosts follow them in the state and are not drawn.
    pub n_active: usize,
    /// Drawn radius of each active particle (or one for all).
    pub radii: Vec<f64>,
    /// Wall elements.
    pub walls: Walls<f64, D>,
    /// Length of the drawn wall normals.
    pub normal_length: f64,
    /// Wall or body contours (line strips).
    pub outline: Vec<Vec<[f64; D]>>,
    /// The computational box as line strips (empty: none drawn).
    pub boundary: Vec<Vec<[f64; D]>>,
    /// The neighbour-search box (periodic axes) for the vorticity.
    pub domain: Domain<f64, D>,
    /// Smoothing lengths of all particles, ghosts included.
    pub h: Vec<f64>,
    /// Equation of state for the pressure.
    pub eos: Tait<f64>,
    /// Default colour ranges.
    pub scales: Scales,
    /// The names of the monitors the case logs (one time-series view each in the layout).
    pub monitors: Vec<&'static str>,
}

/// A 2D case's scene.
pub type Scene2D = Scene<2>;

/// The edges of the box from `lo` to `hi` as line strips: the closed outline in 2D, the twelve
/// edges (as two closed faces and four struts) in 3D.
pub fn box_edges<const D: usize>(lo: [f64; D], hi: [f64; D]) -> Vec<Vec<[f64; D]>> {
    let corner = |bits: usize| -> [f64; D] { core::array::from_fn(|a| if bits >> a & 1 == 1 { hi[a] } else { lo[a] }) };
    // A closed loop round the face of the first two axes, at corner offset `base`.
    let face = |base: usize| [0, 1, 3, 2, 0].iter().map(|&b| corner(base | b)).collect::<Vec<_>>();
    if D < 3 {
        return vec![face(0)];
    }
    let mut strips = vec![face(0), face(4)];
    strips.extend((0..4).map(|b| vec![corner(b), corner(b | 4)]));
    strips
}

/// The values of `field` at the first `n_active` particles of `s`. The vorticity is the SPH
/// curl ([`curl`]) over all neighbours (ghosts included) within the kernel support of `K`
/// with smoothing lengths `h` (pair value `(h_i + h_j)/2`), in `domain`: its `z` component in
/// 2D, its magnitude in 3D.
pub fn field_values<K: Kernel, const D: usize>(
    field: Field,
    s: &State<f64, D>,
    n_active: usize,
    eos: &Tait<f64>,
    domain: &Domain<f64, D>,
    h: &[f64],
) -> Vec<f64> {
    let n = n_active.min(s.x.len());
    match field {
        Field::Pressure => (0..n).map(|i| eos.pressure(s.mass[i] / s.vol[i])).collect(),
        Field::Speed => (0..n).map(|i| (s.mom[i] / s.mass[i]).norm()).collect(),
        Field::Vorticity => curl::<K, D>(s, n, domain, h)
            .into_iter()
            .map(|w| {
                if D == 2 {
                    w[2]
                } else {
                    w.iter().map(|c| c * c).sum::<f64>().sqrt()
                }
            })
            .collect(),
    }
}

/// An open recording's scene, in the run's dimension.
#[cfg(feature = "rerun")]
#[derive(Debug)]
enum Scenes {
    Plane(Scene<2>),
    Space(Scene<3>),
}

/// A recording in progress, or nothing: every method is a no-op when off, so a case calls
/// them unconditionally.
pub struct Recorder {
    #[cfg(feature = "rerun")]
    live: Option<Live>,
}

#[cfg(feature = "rerun")]
struct Live {
    rec: crate::rerun::Recorder,
    scene: Scenes,
    spec: Visual,
    map: crate::rerun::ColorMap,
    frames: u64,
    last_step: Option<u64>,
}

impl Recorder {
    /// No recording.
    pub fn off() -> Self {
        Recorder {
            #[cfg(feature = "rerun")]
            live: None,
        }
    }

    /// Opens the recording `spec` asks for (nothing for `None`) and logs the static geometry
    /// of `scene()` (called only when recording), in 2D or 3D as the scene is. A viewer that
    /// cannot be reached or a file that cannot be created is an input error, before the run
    /// starts; so is a scene of another dimension.
    pub fn open<const D: usize>(spec: Option<&Visual>, scene: impl FnOnce() -> Scene<D>) -> Result<Self, RunError> {
        let Some(spec) = spec else {
            return Ok(Recorder::off());
        };
        spec.validate()?;
        if D != 2 && D != 3 {
            return Err(RunError::input(spec.flag(), format!("a {D}D run cannot be recorded")));
        }
        #[cfg(not(feature = "rerun"))]
        {
            // validate() has refused already; this build cannot record.
            let _ = scene;
            Err(RunError::input(spec.flag(), ENABLE_HINT.into()))
        }
        #[cfg(feature = "rerun")]
        {
            use crate::rerun::{ColorMap, Palette, Recorder as Rec};
            let err = |e: crate::rerun::RecorderError| RunError::input(spec.flag(), e.to_string());
            let rec = match (&spec.rrd, spec.viewer) {
                (Some(p), true) => Rec::save_and_view(p),
                (Some(p), false) => Rec::save(p),
                (None, _) => Rec::viewer(),
            }
            .map_err(err)?;
            let scene = scene();
            let range = spec.range.unwrap_or(match spec.field {
                Field::Pressure => scene.scales.pressure,
                Field::Speed => scene.scales.speed,
                Field::Vorticity => scene.scales.vorticity,
            });
            let palette = match (spec.field, D) {
                (Field::Speed, _) | (Field::Vorticity, 3) => Palette::Viridis,
                _ => Palette::CoolWarm,
            };
            let map = ColorMap::new(palette, range.lo, range.hi);
            rec.set_name(&format!("sph {}", scene.case));
            if D == 2 {
                rec.mirror_y("world");
            }
            rec.layout(D, "world", &scene.monitors, "info");
            let w = &scene.walls;
            let pts = |v: &[sph_kernel::Vector<f64, D>]| v.iter().map(|p| p.0).collect::<Vec<_>>();
            if !w.x.is_empty() {
                rec.walls_static("world/walls", &pts(&w.x), &pts(&w.normal), scene.normal_length);
            }
            if !scene.outline.is_empty() {
                rec.outline_static("world/walls/outline", &scene.outline);
            }
            if !scene.boundary.is_empty() {
                rec.outline_static("world/box", &scene.boundary);
            }
            rec.text(
                "info",
                &format!(
                    "# sph {}\n\nParticles (`world/particles`, {} of them) coloured by **{}** with the {} \
                     palette from {} (first colour) to {} (last colour); values outside are clamped, \
                     and each particle's value is its `{}` component. A frame every {} steps.\n\n\
                     Walls: `world/walls/elements` with their outward normals `world/walls/normals`, \
                     contours `world/walls/outline`. Monitors: `monitors/*`, as the case computes them.\n\n\
                     Units: {}.\n",
                    scene.case,
                    scene.n_active,
                    match (spec.field, D) {
                        (Field::Vorticity, 3) => "the vorticity's magnitude",
                        (f, _) => f.name(),
                    },
                    match palette {
                        Palette::Viridis => "viridis (dark blue to yellow)",
                        Palette::CoolWarm => "cool-warm (blue, white, red)",
                    },
                    range.lo,
                    range.hi,
                    spec.field.name(),
                    spec.every,
                    scene.units
                ),
            );
            let any: Box<dyn core::any::Any> = Box::new(scene);
            let scene = match any.downcast::<Scene<2>>() {
                Ok(s) => Scenes::Plane(*s),
                Err(any) => Scenes::Space(*any.downcast::<Scene<3>>().expect("a 2D or 3D scene")),
            };
            Ok(Recorder {
                live: Some(Live {
                    rec,
                    scene,
                    spec: spec.clone(),
                    map,
                    frames: 0,
                    last_step: None,
                }),
            })
        }
    }

    /// Whether a recording is open.
    pub fn is_on(&self) -> bool {
        #[cfg(feature = "rerun")]
        {
            self.live.is_some()
        }
        #[cfg(not(feature = "rerun"))]
        {
            false
        }
    }

    /// Logs the particles at `step` if a frame is due (every `--rerun-every` steps, and the
    /// first call of a run); `K` is the case's kernel (for the vorticity). A state of another
    /// dimension than the scene's is not drawn.
    pub fn frame<K: Kernel, const D: usize>(&mut self, t: f64, step: u64, s: &State<f64, D>) {
        self.log_frame::<K, D>(t, step, s, false);
    }

    /// Logs the particles of a run's final state at `step` whether a frame is due or not
    /// (unless that step was logged already), so that the recording ends where the run did.
    pub fn final_frame<K: Kernel, const D: usize>(&mut self, t: f64, step: u64, s: &State<f64, D>) {
        self.log_frame::<K, D>(t, step, s, true);
    }

    // `K` serves the recording only, which a build without `rerun` leaves out.
    #[cfg_attr(not(feature = "rerun"), allow(clippy::extra_unused_type_parameters))]
    fn log_frame<K: Kernel, const D: usize>(&mut self, t: f64, step: u64, s: &State<f64, D>, always: bool) {
        #[cfg(feature = "rerun")]
        if let Some(l) = &mut self.live {
            let due = always || l.frames == 0 || step.is_multiple_of(l.spec.every);
            if !due || l.last_step == Some(step) {
                return;
            }
            use crate::run::outputs::as_f64;
            let logged = match &l.scene {
                Scenes::Plane(sc) => as_f64::<_, State<f64, 2>>(s).map(|s| l.particles::<K, 2>(sc, t, step, s)),
                Scenes::Space(sc) => as_f64::<_, State<f64, 3>>(s).map(|s| l.particles::<K, 3>(sc, t, step, s)),
            };
            if logged.is_some() {
                l.frames += 1;
                l.last_step = Some(step);
            }
        }
        #[cfg(not(feature = "rerun"))]
        let _ = (t, step, s, always);
    }

    /// Logs the wall elements `walls` as they are at time `t` and `step` (`world/moving_walls`:
    /// receding or moving walls; the walls the recording opened with stay at `world/walls`).
    /// Walls of another dimension than the scene's are not drawn.
    pub fn walls_now<const D: usize>(&self, t: f64, step: u64, walls: &Walls<f64, D>) {
        #[cfg(feature = "rerun")]
        if let Some(l) = &self.live {
            let (length, dimension) = match &l.scene {
                Scenes::Plane(sc) => (sc.normal_length, 2),
                Scenes::Space(sc) => (sc.normal_length, 3),
            };
            if D == dimension {
                let pts = |v: &[sph_kernel::Vector<f64, D>]| v.iter().map(|p| p.0).collect::<Vec<_>>();
                l.rec.set_time(t, step);
                l.rec
                    .walls("world/moving_walls", &pts(&walls.x), &pts(&walls.normal), length);
            }
        }
        #[cfg(not(feature = "rerun"))]
        let _ = (t, step, walls);
    }

    /// Draws the first `n_active` particles from now on, with smoothing lengths `h` (all
    /// particles, ghosts included, for the vorticity): a run whose particles split.
    pub fn set_particles(&mut self, n_active: usize, h: &[f64]) {
        #[cfg(feature = "rerun")]
        if let Some(l) = &mut self.live {
            match &mut l.scene {
                Scenes::Plane(sc) => (sc.n_active, sc.h) = (n_active, h.to_vec()),
                Scenes::Space(sc) => (sc.n_active, sc.h) = (n_active, h.to_vec()),
            }
        }
        #[cfg(not(feature = "rerun"))]
        let _ = (n_active, h);
    }

    /// Logs monitor values (`monitors/<name>`) at time `t` and `step`.
    pub fn monitors(&self, t: f64, step: u64, values: &[(&str, f64)]) {
        #[cfg(feature = "rerun")]
        if let Some(l) = &self.live {
            l.rec.set_time(t, step);
            for (name, v) in values {
                l.rec.scalar(name, *v);
            }
        }
        #[cfg(not(feature = "rerun"))]
        let _ = (t, step, values);
    }

    /// Flushes the recording and says where it went (on stderr); closes it.
    pub fn finish(&mut self) {
        #[cfg(feature = "rerun")]
        if let Some(l) = self.live.take() {
            if let Err(e) = l.rec.flush() {
                eprintln!("warning: {e}");
            }
            if let Some(p) = &l.spec.rrd {
                eprintln!(
                    "Rerun recording: {} ({} particle frames); view it with `rerun {}`",
                    p.display(),
                    l.frames,
                    p.display()
                );
            }
        }
    }
}

#[cfg(feature = "rerun")]
impl Live {
    /// Logs the particles of `s` at `t` and `step`, coloured by the recording's field.
    fn particles<K: Kernel, const D: usize>(&self, sc: &Scene<D>, t: f64, step: u64, s: &State<f64, D>) {
        let values = field_values::<K, D>(self.spec.field, s, sc.n_active, &sc.eos, &sc.domain, &sc.h);
        let pos: Vec<[f64; D]> = s.x[..sc.n_active].iter().map(|p| p.0).collect();
        self.rec.set_time(t, step);
        self.rec.particles(
            "world/particles",
            self.spec.field.name(),
            &pos,
            &values,
            &self.map,
            &sc.radii,
        );
    }
}

impl Drop for Recorder {
    fn drop(&mut self) {
        self.finish();
    }
}

/// A closed polygon through `points` ordered by their angle about `centre` (a body's contour
/// from its wall elements).
pub fn contour(points: &[[f64; 2]], centre: [f64; 2]) -> Vec<[f64; 2]> {
    let mut p = points.to_vec();
    let angle = |q: &[f64; 2]| (q[1] - centre[1]).atan2(q[0] - centre[0]);
    p.sort_by(|a, b| angle(a).total_cmp(&angle(b)));
    if let Some(&first) = p.first() {
        p.push(first);
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_parse_and_bad_ones_are_refused() {
        assert_eq!(parse_range("-0.5,2").unwrap(), Range { lo: -0.5, hi: 2.0 });
        for bad in ["1", "2,1", "a,1", "nan,1", "0,inf"] {
            assert!(parse_range(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn a_contour_is_closed_and_ordered_by_angle() {
        let c = contour(&[[0.0, 1.0], [1.0, 0.0], [-1.0, 0.0], [0.0, -1.0]], [0.0, 0.0]);
        assert_eq!(c, vec![[0.0, -1.0], [1.0, 0.0], [0.0, 1.0], [-1.0, 0.0], [0.0, -1.0]]);
    }

    #[test]
    fn box_edges_close_the_rectangle_and_give_the_twelve_edges_of_a_box() {
        let r = box_edges([0.0, 0.0], [2.0, 1.0]);
        assert_eq!(
            r,
            vec![vec![[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.0, 1.0], [0.0, 0.0]]]
        );
        let b = box_edges([0.0; 3], [1.0, 2.0, 3.0]);
        let edges: usize = b.iter().map(|s| s.len() - 1).sum();
        assert_eq!(edges, 12);
        // Every edge joins two corners that differ along one axis only, by the box's side.
        for s in &b {
            for w in s.windows(2) {
                let d: Vec<f64> = (0..3).map(|a| (w[1][a] - w[0][a]).abs()).collect();
                assert_eq!(d.iter().filter(|x| **x > 0.0).count(), 1, "{w:?}");
                assert!(d.iter().all(|x| [0.0, 1.0, 2.0, 3.0].contains(x)), "{w:?}");
            }
        }
    }
}
