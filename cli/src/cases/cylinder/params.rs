//! The parameters of a cylinder run: the body, the box, the refinement, the run length and
//! the stopping rules, as flags, scene keys and a struct with one set of defaults.

use crate::CaseError;
use serde::Serialize;
use sph_boundaries::{Body, BodyFlow};
use sph_kernel::Vector;

/// The body's shape (`--shape`, and `parameters.shape` in a scene file).
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum, Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Shape {
    /// Circular cylinder of diameter D.
    Circle,
    /// Square cylinder of side D, faces normal to the stream.
    Square,
    /// Any simple closed polygon (`--vertices`), in units of the reference length D.
    Polygon,
}

impl Shape {
    /// Name used in reports and file names.
    pub fn name(self) -> &'static str {
        match self {
            Shape::Circle => "circle",
            Shape::Square => "square",
            Shape::Polygon => "polygon",
        }
    }
}

/// The inlet's acoustic condition.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum, Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Inlet {
    /// The velocity imposed at every instant: acoustic waves reflect off the inlet.
    Velocity,
    /// The velocity imposed in the long run, through a far-field pressure that relaxes over
    /// `inlet_relaxation`: acoustic waves leave through the inlet.
    NonReflecting,
}

/// Selective frequency damping toward the steady solution (`--steady`; see
/// [`sph_solvers::damping`]): the gain in U/D and the filter width in D/U.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Damping {
    /// Damping rate of what the filter takes out, in U/D.
    pub gain: f64,
    /// Width of the low-pass filter, in D/U (oscillations with periods well below
    /// `2 pi width` are damped).
    pub width: f64,
}

impl Default for Damping {
    /// Gain 0.2 U/D and width 1 D/U. At Re = 40 the undamped run is held by a slowly
    /// decaying wake mode (the lift's 8 D/U wander, decaying at about 0.045 U/D) and by
    /// acoustic ringing (periods near `H/c0`, 1.6 D/U in the 16D box). These settings damp
    /// them at about 0.10 and 0.21 U/D, and slow the drag's own approach (about 0.17 U/D)
    /// only to about 0.14 U/D (the damped system's eigenvalues for those modes). To hold an
    /// unstable flow at its base flow, the gain must exceed about twice the instability's
    /// growth rate.
    fn default() -> Self {
        Damping { gain: 0.2, width: 1.0 }
    }
}

/// Parameters of a cylinder run (lengths in D, times in D/U): the flags of `sph cylinder` and
/// the `[parameters]` of a scene file, with one set of defaults.
#[derive(Clone, Debug, PartialEq, clap::Args, Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
// The group has its own id: the subcommand variant of the same name already takes the
// struct's name as its group, which clap's debug assertions refuse.
#[group(id = "cylinder-parameters")]
pub struct Cylinder {
    /// Body shape.
    #[arg(long, value_enum, default_value_t = Shape::Circle)]
    pub shape: Shape,
    /// The polygon of `--shape polygon`: "x,y;x,y;..." in units of D (the reference length of
    /// Re and of the coefficients), either orientation; centred on its centroid. In a scene
    /// file, `[[x, y], ...]`.
    #[arg(
        long,
        value_name = "X,Y;X,Y;...",
        default_value = "",
        hide_default_value = true,
        allow_hyphen_values = true
    )]
    pub vertices: Vertices,
    /// Reynolds number rho U D / mu.
    #[arg(long, default_value_t = 100.0, allow_negative_numbers = true)]
    pub re: f64,
    /// Particles per diameter next to the body (the paper: 40).
    #[arg(long, default_value_t = 40)]
    pub resolution: usize,
    /// Coarsest particle spacing in D (levels double the spacing up to it).
    #[arg(long, default_value_t = 0.4, allow_negative_numbers = true)]
    pub coarsest: f64,
    /// Thickness of each refinement band, in that level's spacings.
    #[arg(long, default_value_t = 12.0, allow_negative_numbers = true)]
    pub band: f64,
    /// Length behind the body over which the refinement is swept, in D.
    #[arg(long, default_value_t = 3.0, allow_negative_numbers = true)]
    pub wake: f64,
    /// Body-fitted particle layers around a circle or a polygon (0: the lattice cut by the
    /// body); the square, whose faces lie on lattice lines, takes none.
    #[arg(long, default_value_t = 6)]
    pub layers: usize,
    /// Inlet distance from the body centre, in D.
    #[arg(long, default_value_t = 16.0, allow_negative_numbers = true)]
    pub upstream: f64,
    /// Outlet distance from the body centre, in D.
    #[arg(long, default_value_t = 16.0, allow_negative_numbers = true)]
    pub downstream: f64,
    /// Height of the periodic box, in D.
    #[arg(long, default_value_t = 16.0, allow_negative_numbers = true)]
    pub height: f64,
    /// Sound speed over U.
    #[arg(long, default_value_t = 10.0, allow_negative_numbers = true)]
    pub c0_over_u: f64,
    /// The inlet's acoustic condition: non-reflecting (acoustic waves leave through it) or
    /// velocity (the velocity imposed at every instant, which reflects them).
    #[arg(long, value_enum, default_value_t = Inlet::NonReflecting)]
    pub inlet: Inlet,
    /// Time in D/U over which the non-reflecting inlet's far-field pressure follows the inlet
    /// pressure (acoustic periods much shorter than it leave; the mean inflow returns to U
    /// within a few of it).
    #[arg(long, value_name = "TAU", default_value_t = 4.0, allow_negative_numbers = true)]
    pub inlet_relaxation: f64,
    /// Smoothing length over particle spacing.
    #[arg(long, default_value_t = 1.5, allow_negative_numbers = true)]
    pub h_over_dx: f64,
    /// Acoustic CFL number [default: 0.8; 0.6 with --integrator heun, 0.2 with ab3].
    #[arg(long, allow_negative_numbers = true)]
    pub cfl: Option<f64>,
    /// Fixed run length in D/U (default: stop when steady or when the statistics of two
    /// consecutive windows of shedding cycles agree).
    #[arg(long, allow_negative_numbers = true)]
    pub t_end: Option<f64>,
    /// Longest run in D/U when stopping by itself.
    #[arg(long, default_value_t = 300.0, allow_negative_numbers = true)]
    pub t_max: f64,
    /// Shedding cycles per statistics window.
    #[arg(long, default_value_t = 5)]
    pub cycles: usize,
    /// Relative agreement of two consecutive windows (St, mean C_D, C_L rms) that ends a
    /// periodic run.
    #[arg(long, default_value_t = 0.01, allow_negative_numbers = true)]
    pub periodic_tol: f64,
    /// Range of the 2 D/U running means of C_D and C_L over 5 D/U, relative to max(|C|, 1),
    /// that ends a steady run.
    #[arg(long, default_value_t = 5e-4, allow_negative_numbers = true)]
    pub steady_tol: f64,
    /// Initial transverse velocity blob behind the body, in U (breaks the symmetry so that
    /// shedding, where the flow is unstable, starts early; 0: none).
    #[arg(long, default_value_t = 0.1, allow_negative_numbers = true)]
    pub kick: f64,
    /// Seek the steady solution with selective frequency damping: the run then converges and
    /// stops even where a slowly decaying wake mode or acoustic ringing would hold it
    /// (Re = 40). A stable steady flow comes out unchanged; an unstable one (shedding) is held
    /// at its steady base flow if the gain exceeds about twice its growth rate.
    #[arg(long)]
    pub steady: bool,
    /// The damping's gain, in U/D (with --steady).
    #[arg(long, value_name = "CHI", requires = "steady", default_value_t = Damping::default().gain, allow_negative_numbers = true)]
    pub damping_gain: f64,
    /// The damping's low-pass filter width, in D/U (with --steady): oscillations with periods
    /// well below 2 pi times it are damped.
    #[arg(long, value_name = "DELTA", requires = "steady", default_value_t = Damping::default().width, allow_negative_numbers = true)]
    pub damping_width: f64,
    /// Stop after step N (counted from the start, restarts included).
    #[arg(long, value_name = "N")]
    pub max_steps: Option<u64>,
}

/// A polygon's vertices in D (`"x,y;x,y;..."` on the command line, `[[x, y], ...]` in a scene).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
#[serde(transparent)]
pub struct Vertices(pub Vec<[f64; 2]>);

impl<'de> serde::Deserialize<'de> for Vertices {
    fn deserialize<De: serde::Deserializer<'de>>(d: De) -> Result<Self, De::Error> {
        let rows = Vec::<Vec<f64>>::deserialize(d)?;
        rows.iter()
            .enumerate()
            .map(|(k, v)| match v.as_slice() {
                &[x, y] => Ok([x, y]),
                _ => Err(serde::de::Error::custom(format!(
                    "vertex {k} has {} numbers: each vertex is a pair [x, y]",
                    v.len()
                ))),
            })
            .collect::<Result<_, _>>()
            .map(Vertices)
    }
}

impl std::str::FromStr for Vertices {
    type Err = String;
    fn from_str(text: &str) -> Result<Self, String> {
        parse_vertices(text).map(Vertices).map_err(|e| match e {
            CaseError::Input { message, .. } => message,
            other => other.to_string(),
        })
    }
}

/// The CFL number without `--cfl` (with SSP-RK3; see [`sph_solvers::Scheme::default_cfl`]).
pub const DEFAULT_CFL: f64 = 0.8;

impl Default for Cylinder {
    fn default() -> Self {
        crate::defaults()
    }
}

impl Cylinder {
    /// The options these parameters leave unused, as `(flag, why)`: a run that is given one
    /// says so rather than ignore it without a word.
    pub fn unused(&self) -> Vec<(&'static str, &'static str)> {
        let mut v = Vec::new();
        if self.shape == Shape::Square {
            v.push((
                "layers",
                "the square takes no body-fitted layers (its faces lie on lattice lines)",
            ));
        }
        if self.inlet == Inlet::Velocity {
            v.push(("inlet-relaxation", "it applies to --inlet non-reflecting only"));
        }
        v
    }

    /// Checks the parameters, naming the first bad one.
    pub fn validate(&self) -> Result<(), CaseError> {
        crate::positive("re", self.re)?;
        if self.resolution < 4 {
            return Err(CaseError::input(
                "resolution",
                format!("{} must be at least 4 particles per diameter", self.resolution),
            ));
        }
        let dx = 1.0 / self.resolution as f64;
        crate::range("coarsest", self.coarsest, dx, 4.0)?;
        crate::range("band", self.band, 3.0, 1e3)?;
        crate::range("wake", self.wake, 0.0, 1e3)?;
        if self.layers > 64 {
            return Err(CaseError::input("layers", format!("{} is more than 64", self.layers)));
        }
        crate::range("upstream", self.upstream, 1.0, 1e3)?;
        crate::range("downstream", self.downstream, 1.0, 1e3)?;
        crate::range("height", self.height, 1.5, 1e3)?;
        crate::range("c0-over-u", self.c0_over_u, 2.0, 1e3)?;
        crate::range("inlet-relaxation", self.inlet_relaxation, 1e-3, 1e6)?;
        crate::range("h-over-dx", self.h_over_dx, 1.0, 2.5)?;
        if let Some(cfl) = self.cfl {
            crate::range("cfl", cfl, 1e-6, crate::MAX_CFL)?;
        }
        crate::positive("t-max", self.t_max)?;
        if let Some(t) = self.t_end {
            crate::positive("t-end", t)?;
        }
        if self.cycles < 2 {
            return Err(CaseError::input(
                "cycles",
                format!("{} must be at least 2", self.cycles),
            ));
        }
        crate::positive("periodic-tol", self.periodic_tol)?;
        crate::positive("steady-tol", self.steady_tol)?;
        crate::range("kick", self.kick, 0.0, 1.0)?;
        if let Some(d) = self.damping() {
            crate::range("damping-gain", d.gain, 1e-3, 1e3)?;
            crate::range("damping-width", d.width, 1e-3, 1e3)?;
        }
        if self.max_steps == Some(0) {
            return Err(CaseError::input("max-steps", "0 steps".into()));
        }
        // The body (a polygon's vertices) and whether it fits the box.
        self.scene()?.validate().map_err(|m| CaseError::input("geometry", m))?;
        // Upper bound of the particle count: the whole box at the finest spacing.
        crate::particle_budget(
            "resolution",
            (self.upstream + self.downstream) * self.height * (self.resolution as f64).powi(2),
        )?;
        Ok(())
    }

    /// The selective frequency damping of `--steady` (`None`: plain time integration).
    pub fn damping(&self) -> Option<Damping> {
        self.steady.then_some(Damping {
            gain: self.damping_gain,
            width: self.damping_width,
        })
    }

    /// Number of refinement levels above the finest.
    pub fn levels(&self) -> usize {
        let ratio = self.coarsest * self.resolution as f64;
        ratio.log2().floor().max(0.0) as usize
    }

    /// The non-reflecting inlet's relaxation time (`None` for a velocity inlet).
    pub fn far_field_relaxation(&self) -> Option<f64> {
        (self.inlet == Inlet::NonReflecting).then_some(self.inlet_relaxation)
    }

    /// The body, centred at the origin: a circle of diameter 1, a square of side 1, or the
    /// polygon of [`Cylinder::vertices`] moved so that its centroid is at the origin.
    pub fn body(&self) -> Result<Body<f64>, CaseError> {
        let centre = Vector([0.0, 0.0]);
        match (self.shape, self.vertices.0.is_empty()) {
            (Shape::Circle, true) => Ok(Body::circle(centre, 1.0)),
            (Shape::Square, true) => Ok(Body::square(centre, 1.0)),
            (Shape::Polygon, false) => {
                let vertices: Vec<Vector<f64, 2>> = self.vertices.0.iter().map(|&v| Vector(v)).collect();
                let bad = |m: String| CaseError::input("vertices", m);
                let c = Body::polygon(vertices.clone()).map_err(bad)?.centre();
                Body::polygon(vertices.into_iter().map(|v| v - c).collect()).map_err(bad)
            }
            (Shape::Polygon, true) => Err(CaseError::input(
                "vertices",
                "a polygon needs its vertices (at least three x,y pairs)".into(),
            )),
            (shape, false) => Err(CaseError::input(
                "vertices",
                format!(
                    "vertices are given, but the shape is {}: use --shape polygon",
                    shape.name()
                ),
            )),
        }
    }

    /// The scene builder.
    pub fn scene(&self) -> Result<BodyFlow<f64>, CaseError> {
        Ok(BodyFlow {
            body: self.body()?,
            upstream: self.upstream,
            downstream: self.downstream,
            height: self.height,
            dx: 1.0 / self.resolution as f64,
            levels: self.levels(),
            band: self.band,
            wake: self.wake,
            h_over_dx: self.h_over_dx,
            velocity: 1.0,
            inlet_relaxation: self.far_field_relaxation(),
            outlet_pressure: 0.0,
            clearance: 0.0,
            // The square's faces lie on lattice lines: its first row already sits half a
            // spacing from the wall.
            layers: if self.shape == Shape::Square { 0 } else { self.layers },
        })
    }
}

/// Parses polygon vertices written `"x,y;x,y;..."` (spaces allowed around the numbers).
pub fn parse_vertices(text: &str) -> Result<Vec<[f64; 2]>, CaseError> {
    let bad = |m: String| CaseError::input("vertices", m);
    text.split(';')
        .map(str::trim)
        .filter(|p| !p.is_empty())
        .enumerate()
        .map(|(k, pair)| {
            let xy: Vec<&str> = pair.split(',').map(str::trim).collect();
            match xy.as_slice() {
                [x, y] => match (x.parse::<f64>(), y.parse::<f64>()) {
                    (Ok(x), Ok(y)) if x.is_finite() && y.is_finite() => Ok([x, y]),
                    _ => Err(bad(format!("vertex {k} `{pair}`: x and y must be finite numbers"))),
                },
                _ => Err(bad(format!("vertex {k} `{pair}`: expected `x,y`"))),
            }
        })
        .collect()
}
