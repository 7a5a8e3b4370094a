//! Steady flow past a fixed sphere (3D): Eulerian particles on an octree refined towards the
//! sphere and its wake, body-fitted shells next to it ([`sph_boundaries::SphereFlow`]), a
//! non-reflecting (or velocity) inlet, a pressure outlet at `p = 0` and periodic sides.
//! Everything is in units of the diameter `D`, the free-stream velocity `U` and `rho0`.
//!
//! Why a periodic box and not a confined one: side walls would need their own boundary
//! layers resolved and would block the stream by their displacement thickness, while a
//! periodic box only sets an array of spheres `W` apart, whose mutual interference decays as
//! the cube of the distance (the dipole of the potential flow about a sphere); the effect of
//! the width is measured in the book, not assumed.
//!
//! Loads are those of the cylinder case, in 3D: the momentum the fluid loses through the
//! sphere's wall elements, pressure and viscous parts, referenced to the section-mean static
//! pressure at the inlet, over `1/2 rho U^2 pi D^2/4`. The run stops once the drag has been
//! steady (its 2 D/U running means varying by less than `steady_tol` over 5 D/U). The steady
//! wake is then measured from the final state: the recirculation length behind the sphere on
//! the axis, and the separation angle, where the azimuthal (band) mean of the meridional wall
//! shear changes sign ([`sph_solvers::monitors::axisymmetric_separation`]).
//!
//! The drag and the separation angle read against the correlations of Clift, Grace & Weber
//! (1978, *Bubbles, Drops and Particles*: the standard drag curve, and the separation angle
//! fitted to Taneda's measurements), [`sph_solvers::reference::sphere_drag`] and
//! [`sph_solvers::reference::sphere_separation`]; at Re = 100 both agree with the resolved
//! simulations of Johnson & Patel (1999, J. Fluid Mech. 378, 19).
//!
//! Measured at D/12 (the default, 62,881 fluid particles, 11 to 15 minutes on 2 cores): C_D
//! 0.22 %, 3.9 % and 10.1 % above the drag curve at Re = 20, 50 and 100, the excess all in the
//! pressure part; at Re = 100 the separation angle 127.7 degrees (correlation 126.5) and the
//! closed wake 0.89D. The book's "Three dimensions" chapter gives the runs and what holds the
//! drag at Re = 100 (6.7 % at D/16).

use super::outputs::{Outputs, Recording};
use super::{Case, FixedFrame, RunOptions};
use crate::cases::cylinder::Inlet;
use crate::{CaseError, Progress};
use serde::{Deserialize, Serialize};
use sph_boundaries::SphereFlow;
use sph_io::run::{CaseInfo, Session};
use sph_kernel::{
    Config, Frame, Kernel, Limiter, Real, RiemannSolver, SphAle, State, Tait, Vector, Viscosity, WallLoad,
};
use sph_solvers::monitors::{self, section_mean, BodyLoads};
use sph_solvers::{Flow, ModelNames, Models, RunConfig, Simulation, SteadyState};

/// Parameters of the sphere run: the flags of `sph sphere` and the `[parameters]` of a scene
/// file, with one set of defaults.
#[derive(Clone, Debug, PartialEq, clap::Args, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
#[group(id = "sphere-parameters")]
pub struct Sphere {
    /// Reynolds number rho U D / mu.
    #[arg(long, default_value_t = 100.0, allow_negative_numbers = true)]
    pub re: f64,
    /// Particles across the diameter D next to the sphere (at least 4).
    #[arg(long, default_value_t = 12)]
    pub resolution: usize,
    /// Coarsest spacing in D, far from the sphere (the number of levels follows).
    #[arg(long, default_value_t = 0.5, allow_negative_numbers = true)]
    pub coarsest: f64,
    /// Thickness of each refinement level's band, in that level's spacings.
    #[arg(long, default_value_t = 6.0, allow_negative_numbers = true)]
    pub band: f64,
    /// Length in D behind the sphere over which the refinement is swept downstream.
    #[arg(long, default_value_t = 2.0, allow_negative_numbers = true)]
    pub wake: f64,
    /// Body-fitted shells one finest spacing thick next to the sphere.
    #[arg(long, default_value_t = 4)]
    pub layers: usize,
    /// Inlet distance from the sphere's centre, in D.
    #[arg(long, default_value_t = 5.0, allow_negative_numbers = true)]
    pub upstream: f64,
    /// Outlet distance from the sphere's centre, in D.
    #[arg(long, default_value_t = 10.0, allow_negative_numbers = true)]
    pub downstream: f64,
    /// Side of the periodic cross-section, in D.
    #[arg(long, default_value_t = 8.0, allow_negative_numbers = true)]
    pub width: f64,
    /// Sound speed over the free-stream velocity.
    #[arg(long, default_value_t = 10.0, allow_negative_numbers = true)]
    pub c0_over_u: f64,
    /// Inlet condition.
    #[arg(long, value_enum, default_value_t = Inlet::NonReflecting)]
    pub inlet: Inlet,
    /// Relaxation time in D/U of the non-reflecting inlet's far-field pressure.
    #[arg(long, value_name = "TAU", default_value_t = 4.0, allow_negative_numbers = true)]
    pub inlet_relaxation: f64,
    /// Smoothing length over particle spacing.
    #[arg(long, default_value_t = 1.5, allow_negative_numbers = true)]
    pub h_over_dx: f64,
    /// Acoustic CFL number [default: 0.8; 0.6 with --integrator heun, 0.2 with ab3].
    #[arg(long, allow_negative_numbers = true)]
    pub cfl: Option<f64>,
    /// Longest run in D/U (the run stops earlier at steady state).
    #[arg(long, default_value_t = 60.0, allow_negative_numbers = true)]
    pub t_max: f64,
    /// Steady-state tolerance: relative range of the drag's 2 D/U means over 5 D/U.
    #[arg(long, default_value_t = 1e-3, allow_negative_numbers = true)]
    pub steady_tol: f64,
    /// Wall distance of the wall shear to the nearest wall element's tangent plane (the
    /// curved-wall correction of the pipe case).
    #[arg(long, default_value_t = true, action = clap::ArgAction::Set)]
    pub nearest_wall_plane: bool,
    /// Stop after this many steps (a smoke run).
    #[arg(long)]
    pub max_steps: Option<u64>,
}

impl Default for Sphere {
    fn default() -> Self {
        crate::defaults()
    }
}

/// The CFL number without `--cfl` (with SSP-RK3).
pub const DEFAULT_CFL: f64 = 0.8;

impl Sphere {
    /// Checks the parameters, naming the first bad one (a sphere that does not fit its box
    /// names the side that is too short).
    pub fn validate(&self) -> Result<(), CaseError> {
        crate::positive("re", self.re)?;
        if !(4..=400).contains(&self.resolution) {
            return Err(CaseError::input(
                "resolution",
                format!("{} particles across D: give 4 to 400", self.resolution),
            ));
        }
        for (name, v) in [
            ("coarsest", self.coarsest),
            ("band", self.band),
            ("upstream", self.upstream),
            ("downstream", self.downstream),
            ("width", self.width),
            ("inlet-relaxation", self.inlet_relaxation),
            ("t-max", self.t_max),
            ("steady-tol", self.steady_tol),
        ] {
            crate::positive(name, v)?;
        }
        if !(self.wake.is_finite() && self.wake >= 0.0) {
            return Err(CaseError::input(
                "wake",
                format!("{} must be finite and not negative", self.wake),
            ));
        }
        crate::range("c0-over-u", self.c0_over_u, 2.0, 1e3)?;
        crate::range("h-over-dx", self.h_over_dx, 1.0, 2.5)?;
        if let Some(cfl) = self.cfl {
            crate::range("cfl", cfl, 1e-6, crate::MAX_CFL)?;
        }
        crate::particle_budget("resolution", self.particle_estimate())?;
        // The sphere with its shells and two spacings to spare must fit the box: the
        // parameter that is too small is named.
        let reach = self.scene().reach();
        for (name, room) in [
            ("upstream", self.upstream),
            ("downstream", self.downstream),
            ("width", 0.5 * self.width),
        ] {
            if reach > room {
                return Err(CaseError::input(
                    name,
                    format!(
                        "the sphere (diameter 1, with its {} shells and two spacings to spare: {reach:.3}D from its \
                         centre) does not fit inside the box: {name} gives {room}D of room",
                        self.layers
                    ),
                ));
            }
        }
        self.scene().validate().map_err(|m| CaseError::input("layers", m))
    }

    /// An upper estimate of the fluid particles: the box at the coarsest spacing, plus each
    /// level's band (a sphere swept over the wake) at that level's spacing.
    pub fn particle_estimate(&self) -> f64 {
        let dx = 1.0 / self.resolution as f64;
        let box_volume = (self.upstream + self.downstream) * self.width * self.width;
        let mut n = box_volume / (dx * 2f64.powi(self.levels() as i32)).powi(3);
        for l in 0..self.levels() {
            let r = 0.5 + self.band * dx * (2f64.powi(l as i32 + 1) - 1.0);
            let swept = core::f64::consts::PI * (4.0 / 3.0 * r.powi(3) + r * r * self.wake);
            n += swept.min(box_volume) / (dx * 2f64.powi(l as i32)).powi(3);
        }
        n
    }

    /// Coarser levels: the spacing doubles until it would exceed `coarsest`.
    pub fn levels(&self) -> usize {
        (self.coarsest * self.resolution as f64).log2().floor().max(0.0) as usize
    }

    /// The scene: a unit sphere at the origin in the box of the parameters.
    pub fn scene(&self) -> SphereFlow<f64> {
        SphereFlow {
            diameter: 1.0,
            upstream: self.upstream,
            downstream: self.downstream,
            width: self.width,
            dx: 1.0 / self.resolution as f64,
            levels: self.levels(),
            band: self.band,
            wake: self.wake,
            h_over_dx: self.h_over_dx,
            velocity: 1.0,
            inlet_relaxation: (self.inlet == Inlet::NonReflecting).then_some(self.inlet_relaxation),
            outlet_pressure: 0.0,
            layers: self.layers,
        }
    }
}

/// One force sample: time, pressure and viscous drag, and the pressure drag of the surface
/// integral (a check), all over `1/2 rho U^2 pi D^2/4`; the transverse force's magnitude.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// Time in D/U.
    pub t: f64,
    /// Pressure drag coefficient.
    pub cdp: f64,
    /// Viscous drag coefficient.
    pub cdv: f64,
    /// Pressure drag from the surface integral of the wall pressures.
    pub cdp_surface: f64,
    /// Magnitude of the transverse (lift) force coefficient, pressure and viscous.
    pub cl: f64,
}

/// What the sphere run measured (lengths in D, angles in degrees, times in D/U).
#[derive(Clone, Debug, Serialize)]
pub struct SphereReport {
    /// Always `"sphere"`.
    pub case: &'static str,
    /// Reynolds number.
    pub re: f64,
    /// Particles across D next to the sphere.
    pub resolution: usize,
    /// Fluid particles (ghosts excluded).
    pub particles: usize,
    /// Fluid particles per level, finest first.
    pub per_level: Vec<usize>,
    /// The box after rounding: (upstream, downstream, width).
    pub extent: (f64, f64, f64),
    /// Wall elements on the sphere.
    pub wall_elements: usize,
    /// Time steps.
    pub steps: u64,
    /// Right-hand-side evaluations.
    pub evaluations: u64,
    /// Fluid pairs (ghosts included) in the neighbour build.
    pub pairs: usize,
    /// Wall time of the time loop (s).
    pub wall_time_s: f64,
    /// Wall time per stage of the right-hand side.
    pub stages: Vec<crate::StageTime>,
    /// Particle-steps per second of wall time.
    pub particle_steps_per_s: f64,
    /// Simulated time.
    pub t_end: f64,
    /// How the run ended: `steady`, `unconverged` (at `t_max` or `max_steps`) or `interrupted`.
    pub regime: &'static str,
    /// Total drag coefficient (mean over the last 2 D/U).
    pub cd_total: f64,
    /// Pressure drag coefficient.
    pub cdp: f64,
    /// Viscous drag coefficient.
    pub cdv: f64,
    /// Pressure drag from the surface integral of the wall pressures (a check on `cdp`).
    pub cdp_surface: f64,
    /// Transverse force coefficient's magnitude (zero for an axisymmetric flow).
    pub cl: f64,
    /// The drag of the correlation of Clift, Grace & Weber (1978) at this Re.
    pub cd_reference: f64,
    /// Relative deviation of `cd_total` from `cd_reference`.
    pub cd_error: f64,
    /// Length of the closed wake behind the sphere, in D (steady runs; `None` when it does
    /// not close in the box).
    pub recirculation_length: Option<f64>,
    /// Separation angle from the front stagnation point (steady runs; `None` when attached).
    pub separation_angle: Option<f64>,
    /// The separation angle of the correlation of Clift, Grace & Weber (1978), `None`
    /// outside its range.
    pub separation_reference: Option<f64>,
    /// Pressure coefficient at the front stagnation point (its band nearest to it).
    pub cp0: f64,
    /// Pressure coefficient at the rear (its band nearest to it).
    pub cp180: f64,
    /// Band means of the final state: (angle from the front, C_p, meridional wall shear over
    /// `1/2 rho U^2`).
    pub bands: Vec<[f64; 3]>,
    /// Whether the wall shear used the nearest wall element's plane.
    pub nearest_wall_plane: bool,
    /// The models used, by name.
    pub models: ModelNames,
    /// The acoustic CFL number used.
    pub cfl: f64,
    /// What the run found suspect (printed under the table).
    pub warnings: Vec<String>,
    /// Force history.
    #[serde(skip)]
    pub history: Vec<Sample>,
}

/// The monitors a checkpoint keeps for a resume.
#[derive(Serialize, Deserialize)]
struct Monitors {
    history: Vec<Sample>,
    steady: SteadyState,
}

/// The means of the samples from `t0` on, at the last sample's time.
fn window_mean(h: &[Sample], t0: f64) -> Sample {
    let w = &h[h.partition_point(|s| s.t < t0)..];
    let n = w.len().max(1) as f64;
    let sum = |f: fn(&Sample) -> f64| w.iter().map(f).sum::<f64>() / n;
    Sample {
        t: h.last().map_or(0.0, |s| s.t),
        cdp: sum(|s| s.cdp),
        cdv: sum(|s| s.cdv),
        cdp_surface: sum(|s| s.cdp_surface),
        cl: sum(|s| s.cl),
    }
}

impl<T: Real> Case<T, 3> for Sphere {
    const NAME: &'static str = "sphere";
    const FIXED_REASON: &'static str =
        "the sphere case needs fixed particles (inlet, outlet, refinement): use --frame eulerian";
    type Params = Sphere;
    type Report = SphereReport;
    type Frames = FixedFrame;

    fn run<K, F, R, L, V>(c: &Sphere, models: &Models<R, L, V>, options: &RunOptions) -> Result<SphereReport, CaseError>
    where
        K: Kernel,
        F: Frame,
        R: RiemannSolver<T>,
        L: Limiter,
        V: Viscosity<T, 3>,
    {
        c.validate()?;
        options.validate()?;
        let cfl = c.cfl.unwrap_or_else(|| models.integrator.default_cfl(DEFAULT_CFL));
        crate::models::check_cfl(models.integrator, cfl)?;
        super::recordable::<T>(options)?;
        let lit = T::lit;
        let set = c.scene().build::<K>().map_err(|m| CaseError::input("geometry", m))?;
        let run_set = set.cast::<T>();
        let (n, n_active) = (set.x.len(), set.n_active);
        let mu = 1.0 / c.re;
        let eos = Tait::new(T::one(), lit(c.c0_over_u));
        let u0 = vec![Vector([T::one(), T::zero(), T::zero()]); n];
        let state = State::from_primitive(run_set.x, run_set.vol, &vec![T::one(); n], &u0);
        let builder = SphAle::builder(eos, run_set.domain, run_set.h)
            .kernel(K::default())
            .frame(F::default());
        let config = Config {
            nearest_wall_plane: c.nearest_wall_plane,
            ..models.config(lit(mu))
        };
        let op = models
            .operator(builder, lit(mu))
            .config(config)
            .ghosts(n_active)
            .walls(run_set.walls)
            .build();
        let mut sim = Simulation::new(op, run_set.open, state);
        let names = models.names_in::<T, 3, K, F>();
        let info = CaseInfo {
            name: "sphere",
            parameters: c,
            models: &names,
            time_unit: 1.0,
            unit: "D/U",
        };
        let (mut session, resumed) =
            Session::open::<Monitors, _, _, _, 3, _, _, _, _, _, _, _>(&mut sim, options, &info)?;
        let walls = &set.walls;
        let m = walls.len();
        let q = 0.5 * core::f64::consts::PI / 4.0; // 1/2 rho U^2 times the frontal area pi D^2/4
        let (upstream, downstream, _) = set.extent;
        let coarse = set.spacing[..n_active].iter().copied().fold(0.0, f64::max);
        let x_ref = -upstream + 0.5 * coarse;
        let positions = |s: &State<T, 3>| -> Vec<Vector<f64, 3>> { s.x.iter().map(Vector::cast).collect() };
        let cfg = RunConfig {
            cfl: lit(cfl),
            ..RunConfig::until(lit(c.t_max), sph_kernel::Eos::c0(&eos))
        };
        let visual = crate::visual::Recorder::open(options.visual.as_ref(), || {
            let (lo, hi) = (set.domain.lo.0, set.domain.hi.0);
            crate::visual::Scene {
                case: format!("sphere (Re = {})", c.re),
                units: "lengths in D (sphere at the origin), pressure in rho U^2 (outlet 0), speed in U, \
                        vorticity in U/D, time in D/U"
                    .into(),
                n_active,
                radii: set.spacing[..n_active].iter().map(|d| 0.5 * d).collect(),
                walls: walls.clone(),
                normal_length: 1.0 / c.resolution as f64,
                outline: Vec::new(),
                boundary: crate::visual::box_edges([-upstream, lo[1], lo[2]], [downstream, hi[1], hi[2]]),
                domain: set.domain,
                h: set.h.clone(),
                eos: Tait::new(1.0, c.c0_over_u),
                scales: crate::visual::Scales {
                    pressure: crate::visual::Range { lo: -0.5, hi: 0.5 },
                    speed: crate::visual::Range { lo: 0.0, hi: 1.3 },
                    vorticity: crate::visual::Range { lo: 0.0, hi: 6.0 },
                },
                monitors: vec!["C_D", "C_Dp", "C_Dv", "C_Dp_surface", "C_L", "p_inlet"],
            }
        })?;
        let mut outputs =
            Outputs::new(options, n_active, eos, 1.0, visual).geometry::<f64, K, 3>(&set.domain, &set.h, walls);
        if options.resume.is_some() {
            outputs.resumed_at(sim.step);
        }
        outputs.record::<T, K, 3>(sim.t, sim.step, &sim.state);
        let progress = Progress::new(options.progress, c.t_max, "sphere");
        let mut mon = Monitors {
            history: Vec::new(),
            steady: SteadyState::new(c.steady_tol, 5.0, 1.0),
        };
        if let Some(r) = resumed {
            mon = r;
        }
        let mut ds = State::zeros(n);
        let mut last: Option<(Vec<WallLoad<f64, 3>>, f64)> = None;
        let mut regime = "unconverged";
        let mut recording = Recording::<_, K>::new(&mut outputs);
        let run = session.run(
            &mut sim,
            models.integrator,
            &cfg,
            10,
            c.max_steps,
            &mut recording,
            |sim, recording, ck| {
                sim.op.rhs(sim.t, &sim.state, &mut sim.bc, &mut ds);
                let t = sim.t.to_f64_();
                let loads: Vec<WallLoad<f64, 3>> = sim.op.wall_loads(&sim.state).iter().map(WallLoad::cast).collect();
                let prim = &sim.op.prim;
                let p_inlet = section_mean(&positions(&sim.state), n_active, 0, x_ref, coarse, |i| {
                    prim.p[i].to_f64_()
                })
                .unwrap_or(0.0);
                let body = BodyLoads::new(&loads, walls, 0..m, p_inlet, q);
                let lift = |v: Vector<f64, 3>| (v[1] * v[1] + v[2] * v[2]).sqrt();
                let s = Sample {
                    t,
                    cdp: body.pressure[0] / q,
                    cdv: body.viscous[0] / q,
                    cdp_surface: body.surface[0] / q,
                    cl: lift(body.pressure + body.viscous) / q,
                };
                mon.history.push(s);
                recording.outputs.visual.monitors(
                    t,
                    sim.step,
                    &[
                        ("C_D", s.cdp + s.cdv),
                        ("C_Dp", s.cdp),
                        ("C_Dv", s.cdv),
                        ("C_Dp_surface", s.cdp_surface),
                        ("C_L", s.cl),
                        ("p_inlet", p_inlet),
                    ],
                );
                last = Some((loads, p_inlet));
                progress.set(t);
                progress.message(format!("C_D {:.4} (pressure {:.4})", s.cdp + s.cdv, s.cdp));
                if t >= 10.0 {
                    let recent = window_mean(&mon.history, t - 2.0);
                    if progress.is_steady(&mut mon.steady, t, vec![recent.cdp + recent.cdv, recent.cdp]) {
                        regime = "steady";
                        return Flow::Stop;
                    }
                }
                ck.maybe_write(sim, &mon);
                Flow::Continue
            },
        );
        outputs.finish(&sim, &run);
        let run = run.map(|mut s| {
            s.interrupted = s.interrupted && regime == "unconverged";
            s
        });
        let stats = session.finish(&sim, run, &mon)?;
        if stats.interrupted {
            regime = "interrupted";
        }
        progress.finish();
        let t_end = sim.t.to_f64_();
        let mean = window_mean(&mon.history, t_end - 2.0);
        // The wall bands of the final state: C_p and the meridional shear.
        let (centre, front) = (Vector([0.0; 3]), Vector([-1.0, 0.0, 0.0]));
        let (loads, p_ref) = last.unwrap_or_else(|| (vec![WallLoad::default(); m], 0.0));
        let body = BodyLoads::new(&loads, walls, 0..m, p_ref, 0.5);
        let shear = monitors::meridional_shear(&loads, walls, centre, front);
        let angle = |p: &Vector<f64, 3>| monitors::angle_from(*p, centre, front);
        let cp: Vec<(f64, f64)> = walls.x.iter().map(angle).zip(body.cp.iter().copied()).collect();
        let tol = 1e-6;
        let shear_bands: Vec<(f64, f64)> = monitors::band_means(&shear, tol)
            .into_iter()
            .map(|(th, tau)| (th, tau / 0.5))
            .collect();
        let cp_bands = monitors::band_means(&cp, tol);
        let bands: Vec<[f64; 3]> = cp_bands
            .iter()
            .map(|&(th, cp)| {
                let tau = shear_bands
                    .iter()
                    .find(|b| (b.0 - th).abs() <= tol)
                    .map_or(f64::NAN, |b| b.1);
                [th, cp, tau]
            })
            .collect();
        let steady = regime == "steady";
        let separation_angle = steady
            .then(|| monitors::axisymmetric_separation(&shear_bands))
            .flatten();
        let recirculation_length = steady
            .then(|| {
                let s = &sim.state;
                let axis = Vector([1.0, 0.0, 0.0]);
                let rear = monitors::rear_distance(&walls.x, centre, axis);
                let profile = monitors::axis_profile(
                    &positions(s),
                    &set.spacing,
                    n_active,
                    centre,
                    axis,
                    (rear, downstream - coarse, 0.5 / c.resolution as f64),
                    |i| (s.mom[i] / s.mass[i]).cast(),
                );
                monitors::recirculation_length(&profile, rear)
            })
            .flatten();
        let cd_total = mean.cdp + mean.cdv;
        let cd_reference = sph_solvers::reference::sphere_drag(c.re);
        Ok(SphereReport {
            case: "sphere",
            re: c.re,
            resolution: c.resolution,
            particles: n_active,
            per_level: set.per_level.clone(),
            extent: set.extent,
            wall_elements: m,
            steps: session.steps(sim.step),
            evaluations: sim.evaluations,
            pairs: sim.op.pair_count(),
            wall_time_s: session.wall_time(),
            stages: crate::stage_times(sim.stage_times.as_ref()),
            particle_steps_per_s: session.rate(n, &stats),
            t_end,
            regime,
            cd_total,
            cdp: mean.cdp,
            cdv: mean.cdv,
            cdp_surface: mean.cdp_surface,
            cl: mean.cl,
            cd_reference,
            cd_error: (cd_total / cd_reference - 1.0).abs(),
            recirculation_length,
            separation_angle,
            separation_reference: sph_solvers::reference::sphere_separation(c.re),
            cp0: cp_bands.first().map_or(f64::NAN, |b| b.1),
            cp180: cp_bands.last().map_or(f64::NAN, |b| b.1),
            bands,
            nearest_wall_plane: c.nearest_wall_plane,
            models: names,
            cfl,
            warnings: symmetry_lost(c.re, cd_total, mean.cl).into_iter().collect(),
            history: mon.history,
        })
    }
}

/// Below Re = 210 the steady wake of a sphere is axisymmetric (Johnson & Patel 1999; Natarajan
/// & Acrivos 1993): a transverse force above 5 % of the drag there is numerical, most likely
/// particles next to the sphere gone unstable (measured at D/8, Re = 100, with the
/// low-dissipation solver).
pub fn symmetry_lost(re: f64, cd: f64, cl: f64) -> Option<String> {
    (re < 210.0 && cl > 0.05 * cd.abs()).then(|| {
        format!(
            "the transverse force ({cl:.3}) is {:.0} % of the drag, where the wake should be axisymmetric \
             (Re < 210): the particles next to the sphere are probably unstable. Raise --resolution, or use \
             --riemann acoustic",
            100.0 * cl / cd.abs()
        )
    })
}

named_entry_points!(Sphere, SphereReport, 3);

/// The comparison table printed by `sph sphere`.
pub fn table(r: &SphereReport) -> String {
    let mut s = format!(
        "Flow past a sphere (3D), Re = {}, D/{} next to it ({} fluid particles: {:?} per level), box {}D + {}D x {}D^2\n",
        r.re, r.resolution, r.particles, r.per_level, r.extent.0, r.extent.1, r.extent.2
    );
    let m = &r.models;
    s += &format!(
        "models: riemann {}, limiter {}, viscosity {}, integrator {}, kernel {}, {}\n",
        m.riemann, m.limiter, m.viscosity, m.integrator, m.kernel, m.real
    );
    s += &format!(
        "C_D {:.4} (pressure {:.4}, viscous {:.4}; surface integral of the pressure {:.4}), transverse {:.1e}\n",
        r.cd_total, r.cdp, r.cdv, r.cdp_surface, r.cl
    );
    s += &format!(
        "Clift, Grace & Weber (1978): C_D {:.4}; deviation {:.2} %\n",
        r.cd_reference,
        100.0 * r.cd_error
    );
    let opt = |v: Option<f64>, unit: &str| v.map_or("-".to_string(), |v| format!("{v:.3}{unit}"));
    s += &format!(
        "separation angle {} (correlation {}), recirculation length {} behind the sphere\n",
        opt(r.separation_angle, " deg"),
        opt(r.separation_reference, " deg"),
        opt(r.recirculation_length, " D")
    );
    s += &format!("C_p front {:.3}, rear {:.3}\n", r.cp0, r.cp180);
    s += &format!(
        "wall time {:.1} s, {} steps, t = {:.2} D/U ({}), {:.3e} particle-steps/s\n",
        r.wall_time_s,
        r.steps,
        r.t_end,
        match r.regime {
            "steady" => "steady",
            "interrupted" => "interrupted",
            _ => "not steady: raise --t-max or --max-steps",
        },
        r.particle_steps_per_s
    );
    s += &format!("right-hand-side stages: {}\n", crate::stage_line(&r.stages));
    for w in &r.warnings {
        s += &format!("warning: {w}\n");
    }
    s
}

/// Writes `summary.json`, `forces.csv` (the force history) and `bands.csv` (C_p and wall
/// shear against the angle from the front) into `dir`.
pub fn write_outputs(r: &SphereReport, dir: &std::path::Path) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    let mut f = sph_io::Csv::new(&["t_over_d_u", "cd_p", "cd_v", "cd_p_surface", "cl"]);
    for s in &r.history {
        f.push(vec![s.t, s.cdp, s.cdv, s.cdp_surface, s.cl]);
    }
    f.write(&dir.join("forces.csv"))?;
    let mut b = sph_io::Csv::new(&["theta_deg", "cp", "shear_over_q"]);
    for row in &r.bands {
        b.push(row.to_vec());
    }
    b.write(&dir.join("bands.csv"))?;
    sph_io::write_atomic(&dir.join("summary.json"), sph_io::to_json(r).as_bytes())
}
