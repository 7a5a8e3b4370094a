//! Visual debugging in the [Rerun](https://rerun.io) viewer (feature `rerun`, off by default).
//!
//! A [`Recorder`] wraps a `rerun::RecordingStream` (application id `"sph"`) that either saves
//! an `.rrd` file ([`Recorder::save`]), streams to a viewer ([`Recorder::viewer`]: one already
//! listening on the default port, or a freshly spawned `rerun` process), or both
//! ([`Recorder::save_and_view`]). What it logs is deliberately generic, so any 2D or 3D case
//! can use it (points of `D = 2` components are logged as Rerun's 2D archetypes, of `D = 3` as
//! its 3D ones):
//! - [`Recorder::particles`]: positions as `Points2D` or `Points3D`, coloured by a scalar field
//!   through a [`ColorMap`] with a stated range, radii from the particle spacing, and the field
//!   values themselves as a per-point component (hover a particle to read it);
//! - [`Recorder::walls_static`] (or [`Recorder::walls`] for walls that move): wall elements as
//!   points with their normals as `Arrows2D` or `Arrows3D`, and [`Recorder::outline_static`]
//!   for line strips (a body's contour, a channel's walls, the box);
//! - [`Recorder::scalar`]: one monitor value as a time series (`Scalars`), under
//!   `monitors/<name>`;
//! - [`Recorder::text`]: a Markdown note (what the colours mean);
//! - [`Recorder::layout`]: a viewer layout with the 2D or 3D view on top and the monitors
//!   below.
//!
//! Everything logged after [`Recorder::set_time`] carries the timelines `time` (the
//! simulation's time, logged as seconds) and `step`; the `*_static` variants log timeless data
//! (geometry that never moves). Rerun's 2D views draw `y` downwards: [`Recorder::mirror_y`]
//! logs a static transform that mirrors `y` for everything under one entity (the CLI puts its
//! particles and walls under `world`), so that the flow appears upright while hovering still
//! shows the solver's coordinates.
//!
//! [`read_rrd`] decodes a recording back (entities, their components, row counts and
//! timelines), which is how the tests check what was written without a viewer.
//!
//! ```no_run
//! use sph_io::rerun::{ColorMap, Palette, Recorder};
//! let rec = Recorder::save("run.rrd".as_ref()).unwrap();
//! rec.mirror_y("world");
//! rec.outline_static("world/walls/outline", &[vec![[0.0, 0.0], [1.0, 0.0]]]);
//! let map = ColorMap::new(Palette::Viridis, 0.0, 1.0);
//! for step in 0..3u64 {
//!     rec.set_time(0.1 * step as f64, step);
//!     rec.particles("world/particles", "speed", &[[0.5, 0.5]], &[0.3], &map, &[0.01]);
//!     rec.scalar("f_D", 0.24);
//! }
//! rec.flush().unwrap();
//! ```

use ::rerun::archetypes::{
    Arrows2D, Arrows3D, LineStrips2D, LineStrips3D, Points2D, Points3D, Scalars, TextDocument, Transform3D,
};
use ::rerun::components::{Color, Radius};
use ::rerun::{AnyValues, AsComponents, ComponentIdentifier, RecordingStream, RecordingStreamBuilder};
use std::collections::{BTreeMap, BTreeSet};
use std::fmt;
use std::net::{SocketAddr, TcpStream};
use std::path::Path;
use std::time::Duration;

/// The Rerun SDK's version, which a viewer or the `rerun` CLI should match.
pub const RERUN_VERSION: &str = "0.36.3";

/// The first `E` components of `p` in `f32` (zero past its `D`).
fn f32s<const D: usize, const E: usize>(p: &[f64; D]) -> [f32; E] {
    core::array::from_fn(|a| if a < D { p[a] as f32 } else { 0.0 })
}

/// Why a recording could not be opened or written.
#[derive(Debug)]
pub enum RecorderError {
    /// The `.rrd` file could not be created.
    Save(String),
    /// No viewer could be reached or started (no display, no `rerun` executable, ...).
    Viewer(String),
    /// Data could not be flushed to the sink.
    Flush(String),
}

impl fmt::Display for RecorderError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RecorderError::Save(m) => write!(f, "cannot save the recording: {m}"),
            RecorderError::Viewer(m) => write!(f, "cannot stream to a Rerun viewer: {m}"),
            RecorderError::Flush(m) => write!(f, "cannot flush the recording: {m}"),
        }
    }
}

impl std::error::Error for RecorderError {}

/// A colour palette for [`ColorMap`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Palette {
    /// Perceptually uniform dark blue to yellow: magnitudes (speed).
    Viridis,
    /// Diverging blue, white, red: signed fields (pressure, vorticity), white at mid-range.
    CoolWarm,
}

/// Viridis at 9 evenly spaced stops.
const VIRIDIS: [[u8; 3]; 9] = [
    [68, 1, 84],
    [71, 44, 122],
    [59, 81, 139],
    [44, 113, 142],
    [33, 144, 141],
    [39, 173, 129],
    [92, 200, 99],
    [170, 220, 50],
    [253, 231, 37],
];

/// Moreland's cool-warm at 5 stops.
const COOL_WARM: [[u8; 3]; 5] = [
    [59, 76, 192],
    [141, 176, 254],
    [221, 221, 221],
    [244, 154, 123],
    [180, 4, 38],
];

/// Maps a scalar field onto colours: `lo` to the palette's first colour, `hi` to its last,
/// values outside clamped, NaN grey.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ColorMap {
    /// The palette.
    pub palette: Palette,
    /// Value drawn with the first colour.
    pub lo: f64,
    /// Value drawn with the last colour.
    pub hi: f64,
}

impl ColorMap {
    /// A map of `[lo, hi]` onto `palette`.
    pub fn new(palette: Palette, lo: f64, hi: f64) -> Self {
        ColorMap { palette, lo, hi }
    }

    /// The colour of `v` as RGB.
    pub fn rgb(&self, v: f64) -> [u8; 3] {
        if !v.is_finite() {
            return [128, 128, 128];
        }
        let width = self.hi - self.lo;
        let s = if width > 0.0 {
            ((v - self.lo) / width).clamp(0.0, 1.0)
        } else {
            0.5
        };
        let stops: &[[u8; 3]] = match self.palette {
            Palette::Viridis => &VIRIDIS,
            Palette::CoolWarm => &COOL_WARM,
        };
        let x = s * (stops.len() - 1) as f64;
        let k = (x.floor() as usize).min(stops.len() - 2);
        let f = x - k as f64;
        let mix = |c: usize| (stops[k][c] as f64 * (1.0 - f) + stops[k + 1][c] as f64 * f).round() as u8;
        [mix(0), mix(1), mix(2)]
    }
}

/// Is a TCP listener at `addr`?
fn listening(addr: &SocketAddr, wait: Duration) -> bool {
    TcpStream::connect_timeout(addr, wait).is_ok()
}

/// A display a spawned viewer can open a window on.
fn has_display() -> bool {
    if cfg!(any(target_os = "macos", target_os = "windows")) {
        return true;
    }
    ["DISPLAY", "WAYLAND_DISPLAY"]
        .iter()
        .any(|v| std::env::var_os(v).is_some_and(|s| !s.is_empty()))
}

/// The gRPC address of a viewer listening on Rerun's default port.
fn viewer_addr() -> SocketAddr {
    SocketAddr::from(([127, 0, 0, 1], ::rerun::DEFAULT_SERVER_PORT))
}

/// The proxy URL of the viewer at [`viewer_addr`].
fn viewer_url() -> String {
    format!("rerun+http://{}/proxy", viewer_addr())
}

/// Makes sure a viewer listens on the default port: one already running, or a `rerun` process
/// spawned from `PATH` (which needs a display). Never panics: a missing executable, no display,
/// or a viewer that does not come up in 20 s is an error that says what to do instead.
fn ensure_viewer() -> Result<(), RecorderError> {
    let addr = viewer_addr();
    if listening(&addr, Duration::from_millis(500)) {
        return Ok(());
    }
    if !has_display() {
        return Err(RecorderError::Viewer(format!(
            "no viewer is listening on {addr} and there is no display to open one on (neither \
             DISPLAY nor WAYLAND_DISPLAY is set); save a recording instead and open it later with \
             `rerun FILE.rrd`"
        )));
    }
    let opts = ::rerun::SpawnOptions::default();
    ::rerun::spawn(&opts).map_err(|e| {
        RecorderError::Viewer(format!(
            "{e}\n(the viewer is the `rerun` executable: `pip install rerun-sdk=={RERUN_VERSION}`)"
        ))
    })?;
    for _ in 0..100 {
        if listening(&addr, Duration::from_millis(200)) {
            return Ok(());
        }
        std::thread::sleep(Duration::from_millis(200));
    }
    Err(RecorderError::Viewer(format!(
        "the spawned `rerun` viewer did not listen on {addr} within 20 s (did it fail to open a \
         window?); save a recording instead"
    )))
}

/// An open recording (see the [module documentation](self)).
pub struct Recorder {
    rec: RecordingStream,
}

impl fmt::Debug for Recorder {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Recorder").finish_non_exhaustive()
    }
}

impl Recorder {
    /// A stream whose batcher gathers rows for up to `tick` before it writes a chunk (Rerun's
    /// default of 200 ms makes one chunk, about 1 kB, of every monitor value of a slow run).
    fn builder(tick: Duration) -> RecordingStreamBuilder {
        RecordingStreamBuilder::new("sph").batcher_config(::rerun::log::ChunkBatcherConfig {
            flush_tick: tick,
            ..::rerun::log::ChunkBatcherConfig::DEFAULT
        })
    }

    /// Mirrors `y` for everything under the entity `path` (a static transform), so that 2D
    /// data with `y` up is drawn upright in Rerun's `y`-down 2D views.
    pub fn mirror_y(&self, path: &str) {
        self.log_static(path, &Transform3D::default().with_scale([1.0, -1.0, 1.0]));
    }

    /// A recording saved to `path` (an `.rrd` file; works without a display).
    pub fn save(path: &Path) -> Result<Recorder, RecorderError> {
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|e| RecorderError::Save(format!("{}: {e}", dir.display())))?;
        }
        let rec = Self::builder(Duration::from_secs(10))
            .save(path)
            .map_err(|e| RecorderError::Save(format!("{}: {e}", path.display())))?;
        Ok(Recorder { rec })
    }

    /// A recording streamed to a viewer: one already listening on Rerun's default port, or
    /// a spawned `rerun` process (which needs a display; see [`RecorderError::Viewer`]).
    pub fn viewer() -> Result<Recorder, RecorderError> {
        ensure_viewer()?;
        let rec = Self::builder(Duration::from_millis(500))
            .connect_grpc_opts(viewer_url())
            .map_err(|e| RecorderError::Viewer(e.to_string()))?;
        Ok(Recorder { rec })
    }

    /// A recording saved to `path` and streamed to a viewer at the same time.
    pub fn save_and_view(path: &Path) -> Result<Recorder, RecorderError> {
        ensure_viewer()?;
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|e| RecorderError::Save(format!("{}: {e}", dir.display())))?;
        }
        let rec = Self::builder(Duration::from_millis(500))
            .buffered()
            .map_err(|e| RecorderError::Save(e.to_string()))?;
        let file =
            ::rerun::sink::FileSink::new(path).map_err(|e| RecorderError::Save(format!("{}: {e}", path.display())))?;
        let uri = viewer_url()
            .parse()
            .map_err(|e| RecorderError::Viewer(format!("{e}")))?;
        let grpc = ::rerun::sink::GrpcSink::new(uri);
        rec.set_sinks((file, grpc));
        Ok(Recorder { rec })
    }

    /// Names the recording (shown in the viewer's recording list).
    pub fn set_name(&self, name: &str) {
        if let Err(e) = self.rec.send_recording_name(name) {
            eprintln!("warning: rerun: cannot name the recording: {e}");
        }
    }

    /// Sends a viewer layout: a 2D view (`dimension` 2) or a 3D view (3) of everything under
    /// the entity `spatial` on top (drawn from the root, so that [`Recorder::mirror_y`]
    /// applies), below it one time-series view per monitor in `monitors` (see
    /// [`Recorder::scalar`]) and a text view of `notes` (an entity logged with
    /// [`Recorder::text`]); the time panel on the `time` timeline, following the latest data
    /// (so that a live run, or a file as it loads, shows its last frame).
    pub fn layout(&self, dimension: usize, spatial: &str, monitors: &[&str], notes: &str) {
        use ::rerun::blueprint::components::PlayState;
        use ::rerun::blueprint::{
            Blueprint, BlueprintActivation, ContainerLike, Grid, Spatial2DView, Spatial3DView, TextDocumentView,
            TimePanel, TimeSeriesView, Vertical,
        };
        let contents = [format!("+ /{spatial}/**")];
        let view: ContainerLike = if dimension == 3 {
            Spatial3DView::new(spatial)
                .with_origin("/")
                .with_contents(contents)
                .into()
        } else {
            Spatial2DView::new(spatial)
                .with_origin("/")
                .with_contents(contents)
                .into()
        };
        let mut below: Vec<ContainerLike> = monitors
            .iter()
            .map(|m| TimeSeriesView::new(*m).with_origin(format!("/monitors/{m}")).into())
            .collect();
        below.push(TextDocumentView::new(notes).with_origin(format!("/{notes}")).into());
        let root = Vertical::new([view, Grid::new(below).into()]).with_row_shares([3.0, 2.0]);
        let activation = BlueprintActivation {
            make_active: true,
            make_default: true,
        };
        let time = TimePanel::new()
            .with_timeline("time")
            .with_play_state(PlayState::Following);
        if let Err(e) = Blueprint::new(root).with_time_panel(time).send(&self.rec, activation) {
            eprintln!("warning: rerun: cannot send the layout: {e}");
        }
    }

    /// The underlying stream, for anything this wrapper does not cover.
    pub fn stream(&self) -> &RecordingStream {
        &self.rec
    }

    /// Logs `what` at `path` on the current timelines; a failure is a warning, never a panic.
    fn log(&self, path: &str, what: &dyn AsComponents) {
        if let Err(e) = self.rec.log(path, what) {
            eprintln!("warning: rerun: cannot log {path}: {e}");
        }
    }

    /// Logs `what` at `path` as static (timeless) data.
    fn log_static(&self, path: &str, what: &dyn AsComponents) {
        if let Err(e) = self.rec.log_static(path, what) {
            eprintln!("warning: rerun: cannot log {path}: {e}");
        }
    }

    /// Sets the timelines for what follows: `time` (the simulation's time, as seconds) and
    /// `step`.
    pub fn set_time(&self, t: f64, step: u64) {
        self.rec.set_duration_secs("time", t.max(0.0));
        self.rec.set_time_sequence("step", step.min(i64::MAX as u64) as i64);
    }

    /// Logs particles at `path`: `positions` (of 2 or 3 components: `Points2D` or `Points3D`),
    /// coloured by `values` (the field called `field`) through `map`, with `radii` (one per
    /// particle, or one for all). The values are also logged as the per-point component
    /// `field` of the same entity (plain `f64`s, not a Rerun `Scalar`, so that the viewer does
    /// not plot each particle as a time series).
    pub fn particles<const D: usize>(
        &self,
        path: &str,
        field: &str,
        positions: &[[f64; D]],
        values: &[f64],
        map: &ColorMap,
        radii: &[f64],
    ) {
        assert_eq!(positions.len(), values.len(), "one value per particle");
        let colours: Vec<Color> = values
            .iter()
            .map(|&v| {
                let [r, g, b] = map.rgb(v);
                Color::from_rgb(r, g, b)
            })
            .collect();
        let radii: Vec<Radius> = radii.iter().map(|&r| Radius::new_scene_units(r as f32)).collect();
        if D == 3 {
            let points = Points3D::new(positions.iter().map(f32s::<D, 3>))
                .with_colors(colours)
                .with_radii(radii);
            self.log(path, &points);
        } else {
            let points = Points2D::new(positions.iter().map(f32s::<D, 2>))
                .with_colors(colours)
                .with_radii(radii);
            self.log(path, &points);
        }
        match ComponentIdentifier::try_new(field) {
            Ok(id) => {
                let array = ::rerun::external::arrow::array::Float64Array::from(values.to_vec());
                let raw = AnyValues::default().with_component_from_data(id, std::sync::Arc::new(array));
                self.log(path, &raw);
            }
            Err(e) => eprintln!("warning: rerun: field name {field:?}: {e}"),
        }
    }

    /// Wall elements at `path`: static points at `centres` (`path/elements`) and the outward
    /// normals drawn `length` long (`path/normals`), in 2D or 3D as the points are.
    pub fn walls_static<const D: usize>(&self, path: &str, centres: &[[f64; D]], normals: &[[f64; D]], length: f64) {
        self.log_walls(path, centres, normals, length, true);
    }

    /// Line strips at `path` (static): a body's contour, a channel's walls, the box; in 2D or
    /// 3D as the points are.
    pub fn outline_static<const D: usize>(&self, path: &str, strips: &[Vec<[f64; D]>]) {
        let colour = [Color::from_rgb(20, 20, 20)];
        if D == 3 {
            let strips = strips.iter().map(|s| s.iter().map(f32s::<D, 3>).collect::<Vec<_>>());
            self.log_static(path, &LineStrips3D::new(strips).with_colors(colour));
        } else {
            let strips = strips.iter().map(|s| s.iter().map(f32s::<D, 2>).collect::<Vec<_>>());
            self.log_static(path, &LineStrips2D::new(strips).with_colors(colour));
        }
    }

    /// Moving wall elements at `path` on the current timelines (same entities as
    /// [`Recorder::walls_static`]).
    pub fn walls<const D: usize>(&self, path: &str, centres: &[[f64; D]], normals: &[[f64; D]], length: f64) {
        self.log_walls(path, centres, normals, length, false);
    }

    /// [`Recorder::walls_static`] (`fixed`) or [`Recorder::walls`].
    fn log_walls<const D: usize>(
        &self,
        path: &str,
        centres: &[[f64; D]],
        normals: &[[f64; D]],
        length: f64,
        fixed: bool,
    ) {
        assert_eq!(centres.len(), normals.len(), "one normal per wall element");
        let radius = [Radius::new_scene_units((0.15 * length) as f32)];
        let (dark, orange) = ([Color::from_rgb(40, 40, 40)], [Color::from_rgb(200, 60, 0)]);
        let scaled = |n: &[f64; D]| n.map(|c| c * length);
        let log = |what: &str, x: &dyn AsComponents| {
            let p = format!("{path}/{what}");
            if fixed {
                self.log_static(&p, x)
            } else {
                self.log(&p, x)
            }
        };
        if D == 3 {
            let c = || centres.iter().map(f32s::<D, 3>);
            log("elements", &Points3D::new(c()).with_radii(radius).with_colors(dark));
            let v = normals.iter().map(|n| f32s::<D, 3>(&scaled(n)));
            log(
                "normals",
                &Arrows3D::from_vectors(v).with_origins(c()).with_colors(orange),
            );
        } else {
            let c = || centres.iter().map(f32s::<D, 2>);
            log("elements", &Points2D::new(c()).with_radii(radius).with_colors(dark));
            let v = normals.iter().map(|n| f32s::<D, 2>(&scaled(n)));
            log(
                "normals",
                &Arrows2D::from_vectors(v).with_origins(c()).with_colors(orange),
            );
        }
    }

    /// One value of the monitor `name` (a time series at `monitors/<name>`).
    pub fn scalar(&self, name: &str, value: f64) {
        self.log(&format!("monitors/{name}"), &Scalars::single(value));
    }

    /// A static Markdown note at `path`.
    pub fn text(&self, path: &str, markdown: &str) {
        self.log_static(path, &TextDocument::from_markdown(markdown));
    }

    /// Sends everything logged so far to the sink (the file or the viewer), waiting at most
    /// 30 s. Dropping the recorder flushes too, but reports nothing.
    pub fn flush(&self) -> Result<(), RecorderError> {
        self.rec
            .flush_with_timeout(Duration::from_secs(30))
            .map_err(|e| RecorderError::Flush(e.to_string()))
    }
}

/// What a recording holds for one entity.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct EntitySummary {
    /// Rows logged on a timeline.
    pub rows: usize,
    /// Rows logged as static data.
    pub static_rows: usize,
    /// Component identifiers (`Points2D:positions`, `Scalars:scalars`, or a custom name).
    pub components: BTreeSet<String>,
    /// Timelines the rows carry.
    pub timelines: BTreeSet<String>,
}

/// Decodes the `.rrd` recording at `path`: every entity path (as written, e.g. `/particles`)
/// with what was logged to it. Blueprint stores are skipped.
pub fn read_rrd(path: &Path) -> std::io::Result<BTreeMap<String, EntitySummary>> {
    use ::rerun::external::re_log_encoding::DecoderApp;
    use ::rerun::log::{Chunk, LogMsg};
    let file = std::fs::File::open(path)?;
    let mut out: BTreeMap<String, EntitySummary> = BTreeMap::new();
    let bad = |e: String| std::io::Error::new(std::io::ErrorKind::InvalidData, e);
    for msg in DecoderApp::decode_lazy(std::io::BufReader::new(file)) {
        let msg = msg.map_err(|e| bad(e.to_string()))?;
        let LogMsg::ArrowMsg(store, arrow) = msg else {
            continue;
        };
        if store.kind() != ::rerun::StoreKind::Recording {
            continue;
        }
        let chunk = Chunk::from_arrow_msg(&arrow).map_err(|e| bad(e.to_string()))?;
        let e = out.entry(chunk.entity_path().to_string()).or_default();
        if chunk.is_static() {
            e.static_rows += chunk.num_rows();
        } else {
            e.rows += chunk.num_rows();
        }
        e.components
            .extend(chunk.component_descriptors().map(|d| d.component.to_string()));
        e.timelines.extend(chunk.timelines().keys().map(|t| t.to_string()));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn colour_maps_clamp_and_hit_their_end_stops() {
        let m = ColorMap::new(Palette::Viridis, -1.0, 1.0);
        assert_eq!(m.rgb(-1.0), VIRIDIS[0]);
        assert_eq!(m.rgb(-5.0), VIRIDIS[0]);
        assert_eq!(m.rgb(1.0), VIRIDIS[8]);
        assert_eq!(m.rgb(0.0), VIRIDIS[4]);
        assert_eq!(m.rgb(f64::NAN), [128, 128, 128]);
        let c = ColorMap::new(Palette::CoolWarm, 0.0, 4.0);
        assert_eq!(c.rgb(2.0), COOL_WARM[2]);
        assert_eq!(c.rgb(9.0), COOL_WARM[4]);
    }

    #[test]
    fn a_saved_recording_reads_back_with_its_entities() {
        let dir = std::env::temp_dir().join(format!("sph-io-rerun-{}", std::process::id()));
        let path = dir.join("t.rrd");
        {
            let rec = Recorder::save(&path).unwrap();
            rec.walls_static("walls", &[[0.0, 0.0], [1.0, 0.0]], &[[0.0, -1.0], [0.0, -1.0]], 0.1);
            rec.outline_static("walls/outline", &[vec![[0.0, 0.0], [1.0, 0.0]]]);
            let map = ColorMap::new(Palette::CoolWarm, -1.0, 1.0);
            for step in 0..3u64 {
                rec.set_time(0.5 * step as f64, step);
                rec.particles(
                    "particles",
                    "pressure",
                    &[[0.2, 0.3], [0.6, 0.3]],
                    &[-0.5, 0.5],
                    &map,
                    &[0.05],
                );
                rec.scalar("f_D", 0.24 + step as f64);
            }
            rec.flush().unwrap();
        }
        let e = read_rrd(&path).unwrap();
        let p = &e["/particles"];
        assert_eq!(p.static_rows, 0);
        assert!(p.rows >= 3, "{p:?}");
        assert!(
            p.components.contains("Points2D:positions") && p.components.contains("pressure"),
            "{p:?}"
        );
        assert!(p.timelines.contains("time") && p.timelines.contains("step"), "{p:?}");
        assert!(e["/walls/normals"].static_rows == 1 && e["/walls/normals"].rows == 0);
        assert!(e["/walls/elements"].components.contains("Points2D:positions"));
        assert!(e["/walls/outline"].components.contains("LineStrips2D:strips"));
        assert_eq!(e["/monitors/f_D"].rows, 3);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn points_of_three_components_are_logged_as_3d_archetypes() {
        let dir = std::env::temp_dir().join(format!("sph-io-rerun-3d-{}", std::process::id()));
        let path = dir.join("t.rrd");
        {
            let rec = Recorder::save(&path).unwrap();
            rec.walls_static("walls", &[[0.0, 0.0, 1.0]], &[[0.0, 0.0, -1.0]], 0.1);
            rec.outline_static("box", &[vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 1.0]]]);
            let map = ColorMap::new(Palette::Viridis, 0.0, 1.0);
            rec.set_time(0.0, 0);
            rec.particles("particles", "speed", &[[0.2, 0.3, 0.4]], &[0.5], &map, &[0.05]);
            rec.walls("moving", &[[0.0, 1.0, 0.0]], &[[0.0, 1.0, 0.0]], 0.1);
            rec.flush().unwrap();
        }
        let e = read_rrd(&path).unwrap();
        assert!(
            e["/particles"].components.contains("Points3D:positions"),
            "{:?}",
            e["/particles"]
        );
        assert!(e["/walls/elements"].components.contains("Points3D:positions"));
        assert!(e["/walls/normals"].components.contains("Arrows3D:vectors") && e["/walls/normals"].static_rows == 1);
        assert!(e["/moving/normals"].components.contains("Arrows3D:origins") && e["/moving/normals"].rows == 1);
        assert!(e["/box"].components.contains("LineStrips3D:strips"));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
