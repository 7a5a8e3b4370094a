//! A disc settling under its weight in a closed vertical channel, a free body driven by the
//! flow, compared at low Reynolds number with Faxén's drag on a cylinder midway between two
//! plane walls (Faxén 1946, as given by Happel & Brenner 1965, Low Reynolds number
//! hydrodynamics, §7-4):
//!
//! ```text
//! F = 4 pi mu U / (ln(l/a) - 0.9157 + 1.7244 k^2 - 1.7302 k^4 + 2.4056 k^6 - 4.5913 k^8),  k = a/l
//! ```
//!
//! per unit length, for a cylinder of radius `a` moving at `U` along the walls, `l` from each.
//! The weight less the buoyancy is set so that Faxén's terminal velocity is the velocity unit:
//! the run's terminal velocity over it is the error.
//!
//! The disc diameter `d` is the length unit and the fluid density 1; the fluid has no gravity
//! (its pressure is the dynamic one) and the disc takes its weight less its buoyancy,
//! `(rho_s - rho_f) pi a^2 g`, as a constant force. The particles fill the channel on a
//! Cartesian lattice outside a few body-fitted rings around the disc; the ALE frame carries
//! them with the disc through its wall band. The channel's sides and ends are contact planes
//! of a spring-dashpot law, so a disc started near a wall bounces off it rather than through.

mod report;

pub use report::{figure, table, write_outputs};

use super::outputs::{Outputs, Recording};
use super::{AleOnly, Case, RunOptions};
use crate::models::FrameChoice;
use crate::{CaseError, Progress};
use serde::{Deserialize, Serialize};
use sph_boundaries::{lattice::cartesian, walls::segment, Body};
use sph_io::run::{CaseInfo, Session};
use sph_kernel::bodies::{body_pose, coordinates, pose};
use sph_kernel::{
    Bodies, Domain, Eos, Frame, Kernel, Limiter, Plane, Pose, RiemannSolver, RigidBody, SphAle, SpringDashpot, State,
    Tait, Vector, Viscosity, WallSweep, Walls,
};
use sph_solvers::{Flow, ModelNames, Models, RunConfig, Simulation};
use std::f64::consts::PI;
use std::sync::Arc;

/// Parameters of the settling run: the flags of `sph settling` and the `[parameters]` of a
/// scene file, with one set of defaults.
#[derive(Clone, Debug, PartialEq, clap::Args, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
#[group(id = "settling-parameters")]
pub struct Settling {
    /// Reynolds number U d / nu on Faxén's terminal velocity U (his drag is the Stokes limit: compare at small Re).
    #[arg(long, default_value_t = 0.1, allow_negative_numbers = true)]
    pub re: f64,
    /// Disc-to-fluid density ratio (above 1 the disc sinks, below 1 it rises).
    #[arg(long, default_value_t = 1.5, allow_negative_numbers = true)]
    pub density: f64,
    /// Particles per disc diameter.
    #[arg(long, default_value_t = 8)]
    pub resolution: usize,
    /// Channel width over the disc diameter.
    #[arg(long, default_value_t = 4.0, allow_negative_numbers = true)]
    pub width: f64,
    /// Channel height over the disc diameter.
    #[arg(long, default_value_t = 20.0, allow_negative_numbers = true)]
    pub height: f64,
    /// Starting height of the disc's centre over the channel height.
    #[arg(long, default_value_t = 0.7, allow_negative_numbers = true)]
    pub start: f64,
    /// The run ends when the disc's centre is this many channel widths above the bottom
    /// (where the bottom begins to hold it back: Stokes disturbances in a channel decay by
    /// about exp(-4.2 y / W)).
    #[arg(long, default_value_t = 1.5, allow_negative_numbers = true)]
    pub stop: f64,
    /// Starting distance of the disc's centre from the channel's axis, in d.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub offset: f64,
    /// Sound speed over the larger of U and sqrt(nu U / a) (Morris et al. 1997: the viscous
    /// pressure must stay small against rho c^2 too).
    #[arg(long, default_value_t = 15.0, allow_negative_numbers = true)]
    pub c0_over_u: f64,
    /// Smoothing length over particle spacing.
    #[arg(long, default_value_t = 1.5, allow_negative_numbers = true)]
    pub h_over_dx: f64,
    /// Acoustic CFL number [default: 0.8; 0.6 with --integrator heun, 0.2 with ab3].
    #[arg(long, allow_negative_numbers = true)]
    pub cfl: Option<f64>,
    /// Longest run, in d/U.
    #[arg(long, default_value_t = 40.0, allow_negative_numbers = true)]
    pub t_max: f64,
    /// Time the disc takes to reach its terminal velocity, in viscous times (W/2)^2 / nu: the
    /// terminal velocity is the mean settling speed after it.
    #[arg(long, default_value_t = 2.0, allow_negative_numbers = true)]
    pub settle: f64,
    /// Discs: 1, or 2 for the drafting, kissing and tumbling of a second disc started behind
    /// the first (at `--gap` behind it and `--stagger` to the side; Fortes, Joseph & Lundgren
    /// 1987 observed it at Reynolds numbers of tens).
    #[arg(long, default_value_t = 1)]
    pub discs: usize,
    /// Distance between the two discs' centres at the start, in d.
    #[arg(long, default_value_t = 2.0, allow_negative_numbers = true)]
    pub gap: f64,
    /// The second disc's offset to the side of the first at the start, in d.
    #[arg(long, default_value_t = 0.05, allow_negative_numbers = true)]
    pub stagger: f64,
    /// Restitution coefficient of the discs' contacts (with each other and the walls).
    #[arg(long, default_value_t = 0.5, allow_negative_numbers = true)]
    pub restitution: f64,
}

impl Default for Settling {
    fn default() -> Self {
        crate::defaults()
    }
}

/// The CFL number without `--cfl` (with SSP-RK3).
pub const DEFAULT_CFL: f64 = 0.8;

/// Steps between two samples of the disc.
const CHUNK: u64 = 10;

/// How far beyond its surface a disc touches, in particle spacings: two discs in contact keep
/// two spacings of fluid between them (with half a spacing each, the particles squeezed
/// between two discs meeting at Re = 40 were expelled at twice the sound speed).
const CONTACT_MARGIN: f64 = 1.0;

/// Body-fitted rings of particles around the disc.
const RINGS: usize = 2;

/// What the run has measured and its stopping rule remembers: what a checkpoint keeps, so
/// that a resumed run reports as the uninterrupted one.
#[derive(Default, Serialize, Deserialize)]
struct Monitors {
    /// The first disc's samples `(t, x - W/2, y, u, v, spin)`.
    history: Vec<[f64; 6]>,
    /// The second disc's (empty with one).
    second: Vec<[f64; 6]>,
    kissing_time: Option<f64>,
    tumbling_time: Option<f64>,
    /// The smallest distance between the two discs' surfaces so far.
    min_gap: Option<f64>,
}

/// Faxén's denominator `ln(l/a) - 0.9157 + 1.7244 k^2 - 1.7302 k^4 + 2.4056 k^6 - 4.5913 k^8`
/// for a cylinder of radius `a` midway between walls `l` from its axis, `k = a / l`.
pub fn faxen_denominator(k: f64) -> f64 {
    let k2 = k * k;
    -k.ln() - 0.9157 + k2 * (1.7244 + k2 * (-1.7302 + k2 * (2.4056 - 4.5913 * k2)))
}

/// Faxén's drag per unit length over `mu U`, `4 pi / faxen_denominator(k)`.
pub fn faxen_drag(k: f64) -> f64 {
    4.0 * PI / faxen_denominator(k)
}

impl Settling {
    /// Checks the parameters, naming the first bad one.
    pub fn validate(&self) -> Result<(), CaseError> {
        crate::range("re", self.re, 1e-4, 200.0)?;
        if !(self.density > 0.0 && self.density <= 1e3 && (self.density - 1.0).abs() > 1e-6) {
            return Err(CaseError::input(
                "density",
                format!(
                    "{} must be positive, at most 1000 and not 1 (above 1 the disc sinks, below it rises; \
                     at 1 it floats)",
                    self.density
                ),
            ));
        }
        if self.resolution < 4 {
            return Err(CaseError::input(
                "resolution",
                format!("{} is below 4 particles per diameter", self.resolution),
            ));
        }
        crate::range("width", self.width, 1.5, 100.0)?;
        crate::range("height", self.height, 2.0, 1000.0)?;
        if (self.width * self.resolution as f64).fract().abs() > 1e-9
            || (self.height * self.resolution as f64).fract().abs() > 1e-9
        {
            return Err(CaseError::input(
                "width",
                format!(
                    "width {} and height {} must be whole numbers of particle spacings (1/{} d)",
                    self.width, self.height, self.resolution
                ),
            ));
        }
        crate::particle_budget(
            "resolution",
            self.width * self.height * (self.resolution as f64).powi(2),
        )?;
        crate::range("start", self.start, 0.0, 1.0)?;
        let room = 0.5 * self.width - 0.5 - 1.0 / self.resolution as f64;
        if self.offset.abs() > room {
            return Err(CaseError::input(
                "offset",
                format!("{} d puts the disc into a side wall (at most {room:.3} d)", self.offset),
            ));
        }
        let centre = self.start * self.height;
        if centre < 1.0 || centre > self.height - 1.0 {
            return Err(CaseError::input(
                "start",
                format!(
                    "{} puts the disc's centre {centre:.3} d from the bottom: at least 1 d from either end",
                    self.start
                ),
            ));
        }
        crate::range("c0-over-u", self.c0_over_u, 2.0, 1e3)?;
        crate::range("h-over-dx", self.h_over_dx, 1.0, 2.5)?;
        if let Some(cfl) = self.cfl {
            crate::range("cfl", cfl, 1e-6, crate::MAX_CFL)?;
        }
        crate::positive("t-max", self.t_max)?;
        crate::range("settle", self.settle, 0.0, 1e3)?;
        let end = self.stop * self.width;
        let ahead = if self.sinks() { centre } else { self.height - centre };
        if !(end >= 1.0 && end < ahead) {
            return Err(CaseError::input(
                "stop",
                format!(
                    "{} W = {end:.3} d from the end the disc moves to must lie between 1 d and its start \
                     ({ahead:.3} d from that end)",
                    self.stop
                ),
            ));
        }
        crate::range("restitution", self.restitution, 1e-3, 1.0)?;
        if !(1..=2).contains(&self.discs) {
            return Err(CaseError::input("discs", format!("{} discs: 1 or 2", self.discs)));
        }
        if self.discs == 2 {
            let spacing = 1.0 / self.resolution as f64;
            let least = 1.0 + (2 * RINGS + 1) as f64 * spacing;
            if !(self.gap >= least && self.gap <= 0.5 * self.height) {
                return Err(CaseError::input(
                    "gap",
                    format!(
                        "{} d: the discs' centres must start between {least:.3} d apart (their rings of \
                         particles must not overlap) and half the channel's height",
                        self.gap
                    ),
                ));
            }
            let behind = centre + if self.sinks() { self.gap } else { -self.gap };
            if behind > self.height - 1.0 || behind < 1.0 || (self.offset + self.stagger).abs() > room {
                return Err(CaseError::input(
                    "gap",
                    format!(
                        "{} d behind the first disc (and {} d to its side) puts the second one outside the channel",
                        self.gap, self.stagger
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Whether the disc is heavier than the fluid.
    pub fn sinks(&self) -> bool {
        self.density > 1.0
    }

    /// The viscous time `(W/2)^2 / nu` in d/U.
    pub fn viscous_time(&self) -> f64 {
        0.25 * self.width * self.width * self.re
    }
}

/// What the settling run measured (lengths in d, velocities in Faxén's terminal velocity U,
/// times in d/U).
#[derive(Clone, Debug, Serialize)]
pub struct SettlingReport {
    /// Always `"settling"`.
    pub case: &'static str,
    /// Reynolds number on Faxén's terminal velocity.
    pub re: f64,
    /// Disc-to-fluid density ratio.
    pub density: f64,
    /// Particles per diameter.
    pub resolution: usize,
    /// Channel width and height in d.
    pub channel: [f64; 2],
    /// The frame, by name.
    pub frame: &'static str,
    /// Fluid particles.
    pub particles: usize,
    /// Wall elements (the disc's and the channel's).
    pub wall_elements: usize,
    /// Time steps.
    pub steps: u64,
    /// Neighbour searches of the Verlet list in this session (a resumed run searches afresh
    /// when it starts).
    pub neighbour_searches: u64,
    /// Right-hand-side evaluations.
    pub evaluations: u64,
    /// Wall time of the time loop (s).
    pub wall_time_s: f64,
    /// Particle-steps per second of wall time.
    pub particle_steps_per_s: f64,
    /// Simulated time in d/U.
    pub t_end: f64,
    /// `arrived` (the disc reached `--stop`), `unconverged` (at `--t-max` before it) or
    /// `interrupted` (by a signal, after writing a checkpoint to resume from).
    pub regime: &'static str,
    /// The span `[from, to]` in d/U over which the terminal velocity is the mean settling
    /// speed (from `--settle` viscous times to the end).
    pub averaged_over: [f64; 2],
    /// The disc's mean speed along its net weight over `averaged_over`, in U.
    pub terminal_velocity: f64,
    /// The rms of that speed about its mean over the same span, in U.
    pub velocity_rms: f64,
    /// `terminal_velocity - 1`: the relative deviation from Faxén's (`None` with two discs,
    /// which are not Faxén's problem).
    pub terminal_velocity_error: Option<f64>,
    /// Reynolds number of the measured terminal velocity.
    pub terminal_re: f64,
    /// Faxén's drag per unit length over `mu U` at this confinement.
    pub faxen_drag: f64,
    /// Distance the disc travelled along its weight less its buoyancy (down when it sinks,
    /// up when it rises), in d.
    pub fall: f64,
    /// Its distance from the channel's axis at the end, in d.
    pub lateral_position: f64,
    /// Its rotation rate at the end, in U/d.
    pub spin: f64,
    /// Fluid particles inside the disc at the end (none if the wall held).
    pub particles_inside: usize,
    /// Largest `|rho / rho0 - 1|` at the end.
    pub density_variation: f64,
    /// The change of the particles' total volume over the run relative to the fluid's area
    /// (the channel less the discs, which the volume equation keeps): its drift.
    pub volume_drift: f64,
    /// The models used, by name.
    pub models: ModelNames,
    /// The acoustic CFL number used.
    pub cfl: f64,
    /// With two discs: when the second first touched the first (their contact radii, a
    /// spacing beyond the surfaces), in d/U.
    pub kissing_time: Option<f64>,
    /// With two discs: when the second first passed the first along the fall, in d/U.
    pub tumbling_time: Option<f64>,
    /// With two discs: the smallest distance between their surfaces, in d.
    pub min_gap: Option<f64>,
    /// (t, x - W/2, y, u, v, spin) of the (first) disc at each sample, in d, U and d/U.
    #[serde(skip)]
    pub history: Vec<[f64; 6]>,
    /// The same of the second disc (empty with one).
    #[serde(skip)]
    pub second: Vec<[f64; 6]>,
}

/// The settling channel's fluid and walls: the particles (body-fitted rings around each disc,
/// a Cartesian lattice outside them), the wall elements (each disc's, normals into it, then
/// the channel's four sides, normals out of the fluid) and the sides as contact planes.
pub struct Channel {
    /// Particle positions.
    pub x: Vec<Vector<f64, 2>>,
    /// Particle volumes.
    pub vol: Vec<f64>,
    /// Wall elements, the discs' first.
    pub walls: Walls<f64, 2>,
    /// Each disc's elements among `walls`.
    pub discs: Vec<std::ops::Range<usize>>,
    /// The channel's sides and ends, normals into the fluid.
    pub planes: Vec<Plane<f64, 2>>,
}

/// The channel `[0, width] x [0, height]` at spacing `dx` around discs of unit diameter at
/// `centres` (see [`Channel`]).
pub fn channel(width: f64, height: f64, dx: f64, centres: &[Vector<f64, 2>]) -> Channel {
    let a = 0.5;
    let mut x = Vec::new();
    let mut vol = Vec::new();
    for c0 in centres {
        for ring in 0..RINGS {
            let r = a + (ring as f64 + 0.5) * dx;
            let m = (2.0 * PI * r / dx).round() as usize;
            for q in 0..m {
                let th = (q as f64 + 0.5 * (ring % 2) as f64) * 2.0 * PI / m as f64;
                x.push(*c0 + Vector([th.cos(), th.sin()]) * r);
                vol.push(2.0 * PI * r / m as f64 * dx);
            }
        }
    }
    let clear = a + RINGS as f64 * dx;
    let nx = (width / dx).round() as usize;
    let ny = (height / dx).round() as usize;
    for q in cartesian(Vector([0.0, 0.0]), [nx, ny], dx) {
        if centres.iter().all(|c0| (q - *c0).norm() >= clear) {
            x.push(q);
            vol.push(dx * dx);
        }
    }
    let mut walls = Walls::none();
    let mut discs = Vec::new();
    for c0 in centres {
        let from = walls.len();
        walls.extend(&Body::circle(*c0, 2.0 * a).walls(dx));
        discs.push(from..walls.len());
    }
    let c = |cx: f64, cy: f64| Vector([cx, cy]);
    let (w, l) = (width, height);
    walls.extend(&segment(c(0.0, 0.0), c(w, 0.0), dx, c(0.0, -1.0)));
    walls.extend(&segment(c(w, 0.0), c(w, l), dx, c(1.0, 0.0)));
    walls.extend(&segment(c(w, l), c(0.0, l), dx, c(0.0, 1.0)));
    walls.extend(&segment(c(0.0, l), c(0.0, 0.0), dx, c(-1.0, 0.0)));
    let plane = |point, normal| Plane { point, normal };
    let planes = vec![
        plane(c(0.0, 0.0), c(0.0, 1.0)),
        plane(c(w, 0.0), c(-1.0, 0.0)),
        plane(c(0.0, l), c(0.0, -1.0)),
        plane(c(0.0, 0.0), c(1.0, 0.0)),
    ];
    Channel {
        x,
        vol,
        walls,
        discs,
        planes,
    }
}

impl Case<f64> for Settling {
    const NAME: &'static str = "settling";
    const FIXED_REASON: &'static str =
        "the settling disc moves through the fluid: it runs in the ALE frame only (--frame ale, the default)";
    const DEFAULT_FRAME: FrameChoice = FrameChoice::Ale;
    const WALL_SWEEP: WallSweep = WallSweep::Normal;
    type Params = Settling;
    type Report = SettlingReport;
    type Frames = AleOnly;

    fn run<K, F, R, L, V>(
        p: &Settling,
        models: &Models<R, L, V>,
        options: &RunOptions,
    ) -> Result<SettlingReport, CaseError>
    where
        K: Kernel,
        F: Frame,
        R: RiemannSolver<f64>,
        L: Limiter,
        V: Viscosity<f64, 2>,
    {
        p.validate()?;
        options.validate()?;
        let cfl = p.cfl.unwrap_or_else(|| models.integrator.default_cfl(DEFAULT_CFL));
        crate::models::check_cfl(models.integrator, cfl)?;
        let (d, a, rho0, u) = (1.0, 0.5, 1.0, 1.0);
        let (w, l_ch) = (p.width * d, p.height * d);
        let mu = rho0 * u * d / p.re;
        let nu = mu / rho0;
        let dx = d / p.resolution as f64;
        let h = p.h_over_dx * dx;
        let k = a / (0.5 * w);
        let drag = faxen_drag(k);
        let scale = u.max((nu * u / a).sqrt());
        let eos = Tait::new(rho0, p.c0_over_u * scale);
        let centre = Vector([0.5 * w + p.offset * d, p.start * l_ch]);
        let down = if p.sinks() { -1.0 } else { 1.0 };
        let mut centres = vec![centre];
        if p.discs == 2 {
            centres.push(centre + Vector([p.stagger * d, -down * p.gap * d]));
        }
        let Channel {
            x,
            vol,
            walls,
            discs: ranges,
            planes,
        } = channel(w, l_ch, dx, &centres);
        let n = x.len();
        let pad = K::radius(h) + dx;
        let domain = Domain::open(Vector([-pad, -pad]), Vector([w + pad, l_ch + pad]));
        // The disc: its weight less its buoyancy is Faxén's drag at U.
        let mut body = RigidBody::ball(a, p.density * rho0);
        let weight = drag * mu * u;
        body.force = Vector([0.0, down * weight]);
        // Contact a spacing before the wall elements would touch; a stiffness that holds the
        // disc's weight within a twentieth of a spacing.
        body.contact_radius = a + CONTACT_MARGIN * dx;
        let law = SpringDashpot {
            stiffness: 20.0 * weight / dx,
            restitution: p.restitution,
            friction: 0.2,
        };
        let bodies = Bodies::new(vec![body; centres.len()]).with_contact(Arc::new(law), planes);
        let start: Vec<Pose<f64, 2>> = centres
            .iter()
            .map(|c0| Pose::translating(*c0, Vector::zero()))
            .collect();
        let mut state = State::from_primitive(x, vol, &vec![rho0; n], &vec![Vector::zero(); n]);
        state.body = coordinates(&start);
        let hv = vec![h; n];
        let builder = SphAle::builder(eos, domain, hv.clone())
            .kernel(K::default())
            .frame(models.frame::<F>());
        let op = models
            .operator(builder, mu)
            .walls(walls.clone())
            .build()
            .with_free_bodies(bodies, ranges, &start)
            .map_err(|e| CaseError::input("offset", e.to_string()))?;
        let volume0: f64 = state.vol.iter().sum();
        let mut sim = Simulation::new(op, (), state);
        let names = models.names_in::<f64, 2, K, F>();
        let time_unit = d / u;
        let info = CaseInfo {
            name: "settling",
            parameters: p,
            models: &names,
            time_unit,
            unit: "d/U",
        };
        let (mut session, resumed) =
            Session::open::<Monitors, _, _, _, 2, _, _, _, _, _, _, _>(&mut sim, options, &info)?;
        let t_visc = p.viscous_time();
        let t_end = p.t_max * time_unit;
        let run_cfg = RunConfig {
            cfl,
            ..RunConfig::until(t_end, eos.c0())
        };
        let (stop_low, stop_high) = if p.sinks() {
            (p.stop * w, f64::INFINITY)
        } else {
            (f64::NEG_INFINITY, l_ch - p.stop * w)
        };
        let mut reached = false;
        let progress = Progress::new(options.progress, p.t_max, "settling");
        // The discs' walls as they move, beside each snapshot and in the recording.
        let visual = sph_io::visual::Recorder::open(options.visual.as_ref(), || sph_io::visual::Scene {
            case: format!("settling (Re = {}, density ratio {})", p.re, p.density),
            units: "lengths in the disc's diameter d, time in d/U, speed in U (Faxén's settling speed), \
                    pressure in rho U^2"
                .into(),
            n_active: n,
            radii: vec![0.5 * dx],
            walls: walls.clone(),
            normal_length: dx,
            outline: Vec::new(),
            boundary: sph_io::visual::box_edges(domain.lo.0, domain.hi.0),
            domain,
            h: hv.clone(),
            eos,
            scales: sph_io::visual::Scales {
                pressure: sph_io::visual::Range { lo: -1.0, hi: 1.0 },
                speed: sph_io::visual::Range { lo: 0.0, hi: 1.5 },
                vorticity: sph_io::visual::Range { lo: -4.0, hi: 4.0 },
            },
            monitors: vec!["fall_speed_over_U", "lateral_position", "spin"],
        })?;
        let mut out = Outputs::new(options, n, eos, time_unit, visual).geometry::<f64, K, 2>(&domain, &hv, &walls);
        if options.resume.is_some() {
            out.resumed_at(sim.step);
        }
        out.walls_now(sim.t, sim.step, &sim.op.walls);
        out.record::<f64, K, 2>(sim.t, sim.step, &sim.state);
        let sample = |s: &State<f64, 2>, t: f64, b: usize| {
            let q = body_pose::<f64, 2>(&s.body, b);
            [
                t,
                q.centre[0] - 0.5 * w,
                q.centre[1],
                q.velocity[0] / u,
                q.velocity[1] / u,
                q.spin.0[1].0[0] * d / u,
            ]
        };
        let two = centres.len() == 2;
        let mut mon = resumed.unwrap_or_default();
        if mon.history.is_empty() {
            let t = sim.t / time_unit;
            mon.history.push(sample(&sim.state, t, 0));
            if two {
                mon.second.push(sample(&sim.state, t, 1));
            }
        }
        let touch = 2.0 * (a + CONTACT_MARGIN * dx);
        let run = {
            let mut rec = Recording::<_, K>::new(&mut out);
            session.run(
                &mut sim,
                models.integrator,
                &run_cfg,
                CHUNK,
                None,
                &mut rec,
                |sim, rec, ck| {
                    let t = sim.t / time_unit;
                    let row = sample(&sim.state, t, 0);
                    mon.history.push(row);
                    // The walls as the step's last stage placed them.
                    rec.outputs.walls_now(sim.t, sim.step, &sim.op.walls);
                    rec.outputs.visual.monitors(
                        sim.t,
                        sim.step,
                        &[
                            ("fall_speed_over_U", down * row[4]),
                            ("lateral_position", row[1]),
                            ("spin", row[5]),
                        ],
                    );
                    let mut ahead = row[2];
                    if two {
                        let other = sample(&sim.state, t, 1);
                        mon.second.push(other);
                        let dist = ((other[1] - row[1]).powi(2) + (other[2] - row[2]).powi(2)).sqrt();
                        mon.min_gap = Some(mon.min_gap.map_or(dist - d, |g: f64| g.min(dist - d)));
                        if dist <= touch && mon.kissing_time.is_none() {
                            mon.kissing_time = Some(t);
                        }
                        if down * (other[2] - row[2]) > 0.0 && mon.tumbling_time.is_none() {
                            mon.tumbling_time = Some(t);
                        }
                        ahead = if p.sinks() {
                            row[2].min(other[2])
                        } else {
                            row[2].max(other[2])
                        };
                    }
                    progress.set(t);
                    progress.message(format!("speed {:.5} U", down * row[4]));
                    if ahead <= stop_low || ahead >= stop_high {
                        reached = true;
                        return Flow::Stop;
                    }
                    ck.maybe_write(sim, &mon);
                    Flow::Continue
                },
            )
        };
        out.finish(&sim, &run);
        // A stop request that came with the disc arrived is no interruption.
        let run = run.map(|mut s| {
            s.interrupted = s.interrupted && !reached;
            s
        });
        let stats = session.finish(&sim, run, &mon)?;
        let wall_time_s = session.wall_time();
        let steps = session.steps(sim.step);
        let rate = session.rate(n, &stats);
        progress.finish();
        let Monitors {
            history,
            second,
            kissing_time,
            tumbling_time,
            min_gap,
        } = mon;
        let s = &sim.state;
        let last = history.last().copied().unwrap_or([0.0; 6]);
        let end = pose::<f64, 2>(&s.body);
        let particles_inside = (0..n).filter(|&i| (s.x[i] - end.centre).norm() < a).count();
        let density_variation = (0..n)
            .map(|i| (s.mass[i] / s.vol[i] / rho0 - 1.0).abs())
            .fold(0.0, f64::max);
        let from = p.settle * t_visc;
        let after: Vec<f64> = history.iter().filter(|q| q[0] >= from).map(|q| down * q[4]).collect();
        let (terminal_velocity, velocity_rms) = if after.is_empty() {
            if crate::is_root() {
                eprintln!(
                    "warning: the run ended at t = {:.3} d/U, before the disc settled ({from:.3} d/U): its last speed is reported",
                    last[0]
                );
            }
            (down * last[4], 0.0)
        } else {
            let count = after.len() as f64;
            let mean = after.iter().sum::<f64>() / count;
            (
                mean,
                (after.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / count).sqrt(),
            )
        };
        let fluid_area = w * l_ch - centres.len() as f64 * PI * a * a;
        let volume_drift = (s.vol[..n].iter().sum::<f64>() - volume0) / fluid_area;
        Ok(SettlingReport {
            case: "settling",
            re: p.re,
            density: p.density,
            resolution: p.resolution,
            channel: [p.width, p.height],
            frame: F::NAME,
            particles: n,
            wall_elements: walls.len(),
            steps,
            neighbour_searches: sim.op.verlet.searches,
            evaluations: stats.evaluations,
            wall_time_s,
            particle_steps_per_s: rate,
            t_end: sim.t / time_unit,
            regime: if stats.interrupted {
                "interrupted"
            } else if reached {
                "arrived"
            } else {
                "unconverged"
            },
            averaged_over: [from.min(last[0]), last[0]],
            terminal_velocity,
            velocity_rms,
            terminal_velocity_error: (!two).then_some(terminal_velocity - 1.0),
            terminal_re: terminal_velocity * p.re,
            faxen_drag: drag,
            fall: down * (end.centre[1] - centre[1]),
            lateral_position: end.centre[0] - 0.5 * w,
            spin: last[5],
            particles_inside,
            density_variation,
            volume_drift,
            models: names,
            cfl,
            kissing_time,
            tumbling_time,
            min_gap: if two { min_gap } else { None },
            history,
            second,
        })
    }
}

named_entry_points!(Settling, SettlingReport);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn faxen_drag_grows_with_confinement_towards_the_known_limit() {
        // Far from the walls the denominator is ln(l/a) - 0.9157 to within the k^2 terms.
        let k = 1e-3;
        assert!((faxen_denominator(k) - ((1.0 / k).ln() - 0.9157)).abs() < 1e-5);
        // Closer walls hold the disc back more.
        assert!(faxen_drag(0.25) > faxen_drag(0.125));
    }
}
