//! Figures for results folders: line and marker plots written as SVG files (feature `plot`).
//!
//! A [`Figure`] is one or more [`Panel`]s, stacked, side by side or in a grid; a panel has
//! two labelled axes (each with a given range or one fitted to the data with a little
//! padding, linear or logarithmic), [`Series`] of lines or markers with optional legend
//! labels and colours, and optional shaded bands. The cases and studies of the `sph` command
//! draw their figures with it, so a new case's figure is a few lines of data and labels;
//! the drawing itself is done by `plotters`, which does not appear in this API.
//!
//! Data that cannot be drawn is left out, not refused: a point with a non-finite coordinate
//! (or a non-positive one on a logarithmic axis) is skipped, and a line joins the points
//! either side of it. A series with no point left draws nothing and has no legend entry.
//! What is refused, with an [`std::io::Error`] that says why, is a figure with no panel, a
//! given range that is not finite or not increasing (or not positive on a log axis), and a
//! path that cannot be written (the message names it).
//!
//! ```
//! use sph_io::plot::{Colour, Figure, Panel, Series};
//! let path = std::env::temp_dir().join(format!("sph-io-plot-doc-{}.svg", std::process::id()));
//! let parabola: Vec<(f64, f64)> = (0..=50).map(|k| k as f64 / 50.0).map(|y| (6.0 * y * (1.0 - y), y)).collect();
//! Figure::new(640, 480)
//!     .panel(
//!         Panel::new("u / U", "y / H")
//!             .title("u(y)")
//!             .x_range(0.0, 1.6)
//!             .y_range(0.0, 1.0)
//!             .series(Series::line(parabola).label("analytic").colour(Colour::BLACK))
//!             .series(Series::markers([(1.0, 0.2), (1.5, 0.5)]).label("particles").colour(Colour::RED)),
//!     )
//!     .write_svg(&path)
//!     .unwrap();
//! let svg = std::fs::read_to_string(&path).unwrap();
//! assert!(svg.contains("u / U") && svg.contains("particles"));
//! std::fs::remove_file(&path).unwrap();
//! ```

use std::io;
use std::path::Path;

/// A colour, red, green and blue from 0 to 255.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Colour(pub u8, pub u8, pub u8);

impl Colour {
    /// Black.
    pub const BLACK: Colour = Colour(0, 0, 0);
    /// Pure blue.
    pub const BLUE: Colour = Colour(0, 0, 255);
    /// Pure red.
    pub const RED: Colour = Colour(255, 0, 0);
    /// Pure green.
    pub const GREEN: Colour = Colour(0, 255, 0);
    /// Magenta.
    pub const MAGENTA: Colour = Colour(255, 0, 255);
    /// Cyan.
    pub const CYAN: Colour = Colour(0, 255, 255);
    /// Orange.
    pub const ORANGE: Colour = Colour(230, 140, 0);
    /// Mid grey.
    pub const GREY: Colour = Colour(128, 128, 128);
    /// The colours a panel's series take in turn when none is given.
    pub const PALETTE: [Colour; 8] = [
        Colour::BLUE,
        Colour::RED,
        Colour::GREEN,
        Colour::MAGENTA,
        Colour::BLACK,
        Colour::CYAN,
        Colour::ORANGE,
        Colour::GREY,
    ];

    /// The `k`-th colour of [`Colour::PALETTE`], cycling.
    pub fn cycle(k: usize) -> Colour {
        Colour::PALETTE[k % Colour::PALETTE.len()]
    }
}

/// The shape of a marker series.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Marker {
    /// A filled disc.
    Circle,
    /// A filled triangle, point up.
    Triangle,
    /// A filled square.
    Square,
    /// A diagonal cross.
    Cross,
}

/// Where a panel's legend goes, inside the plotting area.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Legend {
    /// Top right corner (the default).
    #[default]
    UpperRight,
    /// Top left corner.
    UpperLeft,
    /// Bottom right corner.
    LowerRight,
    /// Bottom left corner.
    LowerLeft,
    /// Right edge, half way up.
    MiddleRight,
    /// Left edge, half way up.
    MiddleLeft,
    /// No legend, even where series have labels.
    Hidden,
}

/// How the panels of a figure are arranged; all panels have the same size.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Layout {
    /// One above the other (the default).
    #[default]
    Stacked,
    /// Side by side, left to right.
    SideBySide,
    /// Rows of `columns` panels, filled left to right, top to bottom.
    Grid {
        /// Panels in a row.
        columns: usize,
    },
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    Line,
    Markers(Marker),
}

/// One data series of a panel: a line through its points, or a marker at each.
#[derive(Clone, Debug)]
pub struct Series {
    points: Vec<(f64, f64)>,
    kind: Kind,
    label: Option<String>,
    colour: Option<Colour>,
    size: u32,
}

impl Series {
    /// A line through `points` (x, y), in their order, one pixel wide.
    pub fn line(points: impl IntoIterator<Item = (f64, f64)>) -> Self {
        Series {
            points: points.into_iter().collect(),
            kind: Kind::Line,
            label: None,
            colour: None,
            size: 1,
        }
    }

    /// A filled circle of radius 3 pixels at each of `points` (x, y).
    pub fn markers(points: impl IntoIterator<Item = (f64, f64)>) -> Self {
        Series {
            points: points.into_iter().collect(),
            kind: Kind::Markers(Marker::Circle),
            label: None,
            colour: None,
            size: 3,
        }
    }

    /// The legend entry; a series without one is not in the legend.
    pub fn label(mut self, label: impl Into<String>) -> Self {
        self.label = Some(label.into());
        self
    }

    /// The colour; without one, the series takes [`Colour::cycle`] of its place in the panel.
    pub fn colour(mut self, colour: Colour) -> Self {
        self.colour = Some(colour);
        self
    }

    /// The marker shape (a line series becomes a marker series).
    pub fn shape(mut self, shape: Marker) -> Self {
        self.kind = Kind::Markers(shape);
        self
    }

    /// Line width, or marker radius, in pixels.
    pub fn size(mut self, pixels: u32) -> Self {
        self.size = pixels;
        self
    }
}

#[derive(Clone, Debug, Default)]
struct Axis {
    label: String,
    range: Option<(f64, f64)>,
    log: bool,
}

impl Axis {
    fn new(label: impl Into<String>) -> Self {
        Axis {
            label: label.into(),
            range: None,
            log: false,
        }
    }

    /// Whether `v` can be drawn on this axis.
    fn keeps(&self, v: f64) -> bool {
        v.is_finite() && (!self.log || v > 0.0)
    }

    /// The given range, checked, or one fitted to `values` (the drawable ones) with 5 %
    /// padding (of the span of the logarithms on a log axis).
    fn resolve(&self, values: impl Iterator<Item = f64>, what: &str) -> io::Result<(f64, f64)> {
        if let Some((lo, hi)) = self.range {
            if !(lo.is_finite() && hi.is_finite() && lo < hi) || (self.log && lo <= 0.0) {
                let need = if self.log {
                    "positive, finite and increasing"
                } else {
                    "finite and increasing"
                };
                return Err(io::Error::new(
                    io::ErrorKind::InvalidInput,
                    format!("{what} range [{lo}, {hi}] of axis \"{}\" must be {need}", self.label),
                ));
            }
            return Ok((lo, hi));
        }
        let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
        let to = |v: f64| if self.log { v.log10() } else { v };
        let from = |v: f64| if self.log { 10f64.powf(v) } else { v };
        if lo > hi {
            // No data: a unit range (a decade on a log axis).
            return Ok(if self.log { (1.0, 10.0) } else { (0.0, 1.0) });
        }
        let (a, b) = (to(lo), to(hi));
        let pad = if b > a {
            0.05 * (b - a)
        } else if self.log {
            0.5
        } else {
            (0.1 * a.abs()).max(1.0)
        };
        Ok((from(a - pad), from(b + pad)))
    }
}

/// One chart of a figure: two axes, its series, bands and legend.
#[derive(Clone, Debug)]
pub struct Panel {
    title: Option<String>,
    x: Axis,
    y: Axis,
    series: Vec<Series>,
    bands: Vec<(f64, f64, Colour)>,
    legend: Legend,
}

impl Panel {
    /// A panel with these axis labels, ranges fitted to the data, linear axes, no series.
    pub fn new(x_label: impl Into<String>, y_label: impl Into<String>) -> Self {
        Panel {
            title: None,
            x: Axis::new(x_label),
            y: Axis::new(y_label),
            series: Vec::new(),
            bands: Vec::new(),
            legend: Legend::default(),
        }
    }

    /// The caption above the panel.
    pub fn title(mut self, title: impl Into<String>) -> Self {
        self.title = Some(title.into());
        self
    }

    /// Fixes the x axis to `lo..hi` instead of fitting it to the data.
    pub fn x_range(mut self, lo: f64, hi: f64) -> Self {
        self.x.range = Some((lo, hi));
        self
    }

    /// Fixes the y axis to `lo..hi` instead of fitting it to the data.
    pub fn y_range(mut self, lo: f64, hi: f64) -> Self {
        self.y.range = Some((lo, hi));
        self
    }

    /// A logarithmic x axis.
    pub fn x_log(mut self) -> Self {
        self.x.log = true;
        self
    }

    /// A logarithmic y axis.
    pub fn y_log(mut self) -> Self {
        self.y.log = true;
        self
    }

    /// Adds a series, drawn over the ones added before.
    pub fn series(mut self, series: Series) -> Self {
        self.series.push(series);
        self
    }

    /// Shades `x0..x1` over the panel's full height, under the series (a time window, say).
    /// Bands do not widen a fitted range.
    pub fn x_band(mut self, x0: f64, x1: f64, colour: Colour) -> Self {
        self.bands.push((x0, x1, colour));
        self
    }

    /// Where the legend goes; it is drawn only when a drawn series has a label.
    pub fn legend(mut self, legend: Legend) -> Self {
        self.legend = legend;
        self
    }

    /// The points of a series that both axes can draw.
    fn drawable<'a>(&'a self, s: &'a Series) -> impl Iterator<Item = (f64, f64)> + 'a {
        s.points
            .iter()
            .copied()
            .filter(|&(x, y)| self.x.keeps(x) && self.y.keeps(y))
    }

    fn ranges(&self, k: usize) -> io::Result<Ranges> {
        let all = || self.series.iter().flat_map(|s| self.drawable(s));
        let at = |what: &str| match &self.title {
            Some(t) => format!("panel {} (\"{t}\"): {what}", k + 1),
            None => format!("panel {}: {what}", k + 1),
        };
        Ok((
            self.x.resolve(all().map(|p| p.0), &at("x"))?,
            self.y.resolve(all().map(|p| p.1), &at("y"))?,
        ))
    }
}

/// A figure: panels, a layout, a size in pixels and an optional title over all panels.
#[derive(Clone, Debug)]
pub struct Figure {
    size: (u32, u32),
    title: Option<String>,
    layout: Layout,
    panels: Vec<Panel>,
}

impl Figure {
    /// An empty figure of `width` x `height` pixels, panels stacked.
    pub fn new(width: u32, height: u32) -> Self {
        Figure {
            size: (width, height),
            title: None,
            layout: Layout::default(),
            panels: Vec::new(),
        }
    }

    /// A title over the whole figure (each panel has its own with [`Panel::title`]).
    pub fn title(mut self, title: impl Into<String>) -> Self {
        self.title = Some(title.into());
        self
    }

    /// How the panels are arranged.
    pub fn layout(mut self, layout: Layout) -> Self {
        self.layout = layout;
        self
    }

    /// Adds a panel (after, below or right of the ones added before, by the layout).
    pub fn panel(mut self, panel: Panel) -> Self {
        self.panels.push(panel);
        self
    }

    /// The figure as SVG text.
    pub fn to_svg(&self) -> io::Result<String> {
        if self.panels.is_empty() {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                "a figure needs at least one panel",
            ));
        }
        let ranges = self
            .panels
            .iter()
            .enumerate()
            .map(|(k, p)| p.ranges(k))
            .collect::<io::Result<Vec<_>>>()?;
        let mut svg = String::new();
        render::figure(self, &ranges, &mut svg).map_err(|e| io::Error::other(format!("drawing a figure: {e}")))?;
        Ok(svg)
    }

    /// Writes the figure as an SVG file at `path` (atomically, creating its directory); an
    /// error names the path.
    pub fn write_svg(&self, path: &Path) -> io::Result<()> {
        let named = |e: io::Error| io::Error::new(e.kind(), format!("figure {}: {e}", path.display()));
        let svg = self.to_svg().map_err(named)?;
        crate::write_atomic(path, svg.as_bytes()).map_err(named)
    }
}

/// A panel's drawn ranges: `((x_lo, x_hi), (y_lo, y_hi))`.
type Ranges = ((f64, f64), (f64, f64));

/// The drawing, through `plotters`.
mod render {
    use super::{Colour, Figure, Kind, Layout, Legend, Marker, Panel, Ranges};
    use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
    use plotters::coord::Shift;
    use plotters::prelude::*;

    type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;

    fn rgb(c: Colour) -> RGBColor {
        RGBColor(c.0, c.1, c.2)
    }

    fn text<E: std::fmt::Display>(e: E) -> String {
        e.to_string()
    }

    pub(super) fn figure(fig: &Figure, ranges: &[Ranges], svg: &mut String) -> Result<(), String> {
        let root = SVGBackend::with_string(svg, fig.size).into_drawing_area();
        root.fill(&WHITE).map_err(text)?;
        let body = match &fig.title {
            Some(t) => root.titled(t, ("sans-serif", 20)).map_err(text)?,
            None => root.clone(),
        };
        let n = fig.panels.len();
        let (rows, columns) = match fig.layout {
            Layout::Stacked => (n, 1),
            Layout::SideBySide => (1, n),
            Layout::Grid { columns } => {
                let c = columns.clamp(1, n);
                (n.div_ceil(c), c)
            }
        };
        // One panel alone keeps the larger caption.
        let caption = if n == 1 && fig.title.is_none() { 20 } else { 18 };
        for ((panel, &(xr, yr)), area) in fig.panels.iter().zip(ranges).zip(body.split_evenly((rows, columns))) {
            let (x, y) = (xr.0..xr.1, yr.0..yr.1);
            match (panel.x.log, panel.y.log) {
                (false, false) => draw(&area, panel, x, y, yr, caption)?,
                (true, false) => draw(&area, panel, x.log_scale(), y, yr, caption)?,
                (false, true) => draw(&area, panel, x, y.log_scale(), yr, caption)?,
                (true, true) => draw(&area, panel, x.log_scale(), y.log_scale(), yr, caption)?,
            }
        }
        root.present().map_err(text)
    }

    fn draw<X, Y>(area: &Area, p: &Panel, x: X, y: Y, yr: (f64, f64), caption: u32) -> Result<(), String>
    where
        X: AsRangedCoord<Value = f64>,
        Y: AsRangedCoord<Value = f64>,
        X::CoordDescType: ValueFormatter<f64>,
        Y::CoordDescType: ValueFormatter<f64>,
    {
        let mut builder = ChartBuilder::on(area);
        builder
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(if p.y.log { 60 } else { 55 });
        if let Some(t) = &p.title {
            builder.caption(t, ("sans-serif", caption));
        }
        let mut chart = builder.build_cartesian_2d(x, y).map_err(text)?;
        chart
            .configure_mesh()
            .x_desc(&p.x.label)
            .y_desc(&p.y.label)
            .draw()
            .map_err(text)?;
        for &(x0, x1, c) in &p.bands {
            let band = Rectangle::new([(x0, yr.0), (x1, yr.1)], rgb(c).filled());
            chart.draw_series(std::iter::once(band)).map_err(text)?;
        }
        let mut labelled = false;
        for (k, s) in p.series.iter().enumerate() {
            let pts: Vec<(f64, f64)> = p.drawable(s).collect();
            if pts.is_empty() {
                continue;
            }
            let colour = rgb(s.colour.unwrap_or(Colour::cycle(k)));
            let (fill, r) = (colour.filled(), s.size as i32);
            // Draws the elements; with a label, also the legend entry, `glyph` at its left.
            macro_rules! series {
                ($elements:expr, $glyph:expr) => {{
                    let anno = chart.draw_series($elements).map_err(text)?;
                    if let Some(label) = &s.label {
                        anno.label(label.as_str()).legend($glyph);
                        labelled = true;
                    }
                }};
            }
            match s.kind {
                Kind::Line => {
                    let style = colour.stroke_width(s.size);
                    series!(LineSeries::new(pts, style), move |(x, y)| PathElement::new(
                        vec![(x, y), (x + 20, y)],
                        style
                    ))
                }
                Kind::Markers(Marker::Circle) => series!(
                    pts.iter().map(|&q| Circle::new(q, r, fill)),
                    move |(x, y)| Circle::new((x + 10, y), r, fill)
                ),
                Kind::Markers(Marker::Triangle) => {
                    series!(pts.iter().map(|&q| TriangleMarker::new(q, r, fill)), move |(x, y)| {
                        TriangleMarker::new((x + 10, y), r, fill)
                    })
                }
                Kind::Markers(Marker::Square) => series!(
                    pts.iter()
                        .map(|&q| EmptyElement::at(q) + Rectangle::new([(-r, -r), (r, r)], fill)),
                    move |(x, y)| EmptyElement::at((x + 10, y)) + Rectangle::new([(-r, -r), (r, r)], fill)
                ),
                Kind::Markers(Marker::Cross) => series!(
                    pts.iter().map(|&q| Cross::new(q, r, colour)),
                    move |(x, y)| Cross::new((x + 10, y), r, colour)
                ),
            }
        }
        let position = match p.legend {
            Legend::UpperRight => SeriesLabelPosition::UpperRight,
            Legend::UpperLeft => SeriesLabelPosition::UpperLeft,
            Legend::LowerRight => SeriesLabelPosition::LowerRight,
            Legend::LowerLeft => SeriesLabelPosition::LowerLeft,
            Legend::MiddleRight => SeriesLabelPosition::MiddleRight,
            Legend::MiddleLeft => SeriesLabelPosition::MiddleLeft,
            Legend::Hidden => return Ok(()),
        };
        if labelled {
            chart
                .configure_series_labels()
                .position(position)
                .background_style(WHITE)
                .border_style(BLACK)
                .draw()
                .map_err(text)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests;
