//! The lid-driven square cavity (side L, lid at y = L moving at U in +x, Re = U L / nu) run
//! to a steady state and compared with Ghia, Ghia & Shin (1982): the centreline profiles
//! u(y) at x = L/2 and v(x) at y = L/2, and the primary vortex (its centre and stream
//! function).
//!
//! Fluid particles fill the cavity on a cell-centred lattice; the four sides are wall elements
//! with outward normals, the lid's carrying the tangential velocity that the wall viscous term
//! and the half-Riemann problem see. The lid starts from rest and reaches U over `ramp` L/U
//! (`U sin^2(pi t / 2 ramp)`); it is uniform up to the corners, as in Ghia's problem, whose
//! velocity jump at the two top corners the particle spacing resolves (see the book's chapter).
//!
//! The case runs in the Eulerian and the ALE frame (`Case::Frames`); everything it measures
//! is sampled from the particles by kernel interpolation, not read off the lattice, so the
//! moving particles of the ALE frame need no other change here.

pub use sph_solvers::reference::ghia;
pub mod post;
mod report;

use post::{max_error, ProfilePoint};
pub use report::{profiles_figure, table, write_outputs};
use sph_solvers::monitors::{stream_function, vortex, Sampler};

use super::outputs::{as_f64, Outputs, Recording};
use super::{Case, FixedOrAle, RunOptions};
use crate::{CaseError, Progress};
use serde::{Deserialize, Serialize};
use sph_boundaries::{lattice::cartesian, walls::segment};
use sph_io::run::{CaseInfo, Session};
use sph_kernel::{Domain, Eos, Frame, Kernel, Limiter, Real, RiemannSolver, SphAle, State, Tait, Vector, Viscosity};
use sph_solvers::{Flow, ModelNames, Models, RunConfig, Simulation, SteadyState, WindowMeans};
use std::f64::consts::PI;

/// Parameters of the cavity run: the flags of `sph cavity` and the `[parameters]` of a scene
/// file, with one set of defaults.
#[derive(Clone, Debug, PartialEq, clap::Args, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
// The group has its own id: the subcommand variant of the same name already takes the
// struct's name as its group, which clap's debug assertions refuse.
#[group(id = "cavity-parameters")]
pub struct Cavity {
    /// Reynolds number U L / nu.
    #[arg(long, default_value_t = 100.0, allow_negative_numbers = true)]
    pub re: f64,
    /// Particles per side of the cavity.
    #[arg(long, default_value_t = 50)]
    pub resolution: usize,
    /// Lid speed U (the cavity side is L = 1 and the density 1, so U sets the time unit L/U).
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub lid_speed: f64,
    /// Sound speed over the lid speed.
    #[arg(long, default_value_t = 10.0, allow_negative_numbers = true)]
    pub c0_over_u: f64,
    /// Smoothing length over particle spacing.
    #[arg(long, default_value_t = 1.5, allow_negative_numbers = true)]
    pub h_over_dx: f64,
    /// Acoustic CFL number [default: 0.8; 0.6 with --integrator heun, 0.2 with ab3].
    #[arg(long, allow_negative_numbers = true)]
    pub cfl: Option<f64>,
    /// Time over which the lid speeds up from rest to U, in L/U.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub ramp: f64,
    /// Longest run in L/U (the run stops earlier at steady state).
    #[arg(long, default_value_t = 60.0, allow_negative_numbers = true)]
    pub t_max: f64,
    /// Steady-state tolerance: relative change of the kinetic energy and of the stream
    /// function's minimum over one L/U.
    #[arg(long, default_value_t = 1e-4, allow_negative_numbers = true)]
    pub steady_tol: f64,
    /// Length of the averaging windows in L/U. A run that does not settle to `--steady-tol`
    /// (the ALE frame's particles keep the monitors fluctuating) stops once two consecutive
    /// windows have the same means to `--mean-tol`, and reports the profiles and the vortex of
    /// the last window's mean flow.
    #[arg(long, default_value_t = 5.0, allow_negative_numbers = true)]
    pub window: f64,
    /// Tolerance of the steady state in the mean: relative change of the kinetic energy's and
    /// psi_min's means between two consecutive windows.
    #[arg(long, default_value_t = 1e-3, allow_negative_numbers = true)]
    pub mean_tol: f64,
}

impl Default for Cavity {
    fn default() -> Self {
        crate::defaults()
    }
}

/// The CFL number without `--cfl` (with SSP-RK3; see [`sph_solvers::Scheme::default_cfl`]).
pub const DEFAULT_CFL: f64 = 0.8;

/// Steps between two updates of the lid speed during the ramp (and between monitor samples).
const CHUNK: u64 = 5;

impl Cavity {
    /// Checks the parameters, naming the first bad one.
    pub fn validate(&self) -> Result<(), CaseError> {
        crate::positive("re", self.re)?;
        crate::positive("lid-speed", self.lid_speed)?;
        if self.resolution < 8 {
            return Err(CaseError::input(
                "resolution",
                format!(
                    "{} is below 8 particles per side (the kernel support must fit well inside the cavity)",
                    self.resolution
                ),
            ));
        }
        crate::particle_budget("resolution", (self.resolution as f64).powi(2))?;
        crate::range("c0-over-u", self.c0_over_u, 2.0, 1e3)?;
        crate::range("h-over-dx", self.h_over_dx, 1.0, 2.5)?;
        if let Some(cfl) = self.cfl {
            crate::range("cfl", cfl, 1e-6, crate::MAX_CFL)?;
        }
        crate::range("ramp", self.ramp, 0.0, 1e3)?;
        crate::positive("t-max", self.t_max)?;
        if self.ramp >= self.t_max {
            return Err(CaseError::input(
                "ramp",
                format!("{} L/U does not end before --t-max {} L/U", self.ramp, self.t_max),
            ));
        }
        crate::positive("steady-tol", self.steady_tol)?;
        crate::positive("window", self.window)?;
        crate::positive("mean-tol", self.mean_tol)?;
        Ok(())
    }

    /// The lid speed at time `t` (in simulation time, L = 1): `U sin^2(pi t / 2 ramp)` during
    /// the ramp, `U` after.
    pub fn lid_at(&self, t: f64) -> f64 {
        let t = t * self.lid_speed;
        if t >= self.ramp {
            self.lid_speed
        } else {
            self.lid_speed * (0.5 * PI * t / self.ramp).sin().powi(2)
        }
    }
}

/// What the cavity run measured (lengths in L, velocities in U, stream function in U L).
#[derive(Clone, Debug, Serialize)]
pub struct CavityReport {
    /// Always `"cavity"`.
    pub case: &'static str,
    /// Reynolds number.
    pub re: f64,
    /// Particles per side.
    pub resolution: usize,
    /// The frame, by name.
    pub frame: &'static str,
    /// Fluid particles.
    pub particles: usize,
    /// Wall elements.
    pub wall_elements: usize,
    /// Time steps (of all the sessions of a resumed run).
    pub steps: u64,
    /// Right-hand-side evaluations.
    pub evaluations: u64,
    /// Neighbour searches: 1 in the Eulerian frame; in a moving frame the searches of its
    /// Verlet list in this session (a resumed run searches afresh), so that
    /// `neighbour_searches / evaluations` is the share of evaluations that rebuild the lists.
    pub neighbour_searches: u64,
    /// Wall time of the time loop (s; of all the sessions of a resumed run).
    pub wall_time_s: f64,
    /// Wall time per stage of the right-hand side over the time loop.
    pub stages: Vec<crate::StageTime>,
    /// Particle-steps per second of wall time.
    pub particle_steps_per_s: f64,
    /// Simulated time in L/U.
    pub t_end: f64,
    /// Whether a steady state (instantaneous or in the mean) was reached before `t_max`.
    pub steady: bool,
    /// How the run ended: `steady` (to `--steady-tol`), `steady in the mean` (two windows'
    /// means within `--mean-tol`), `unconverged` (at `t_max`) or `interrupted` (by a signal;
    /// a checkpoint was written for `--resume`, and the profiles are those of the run so far).
    pub regime: &'static str,
    /// The time span `[from, to]` in L/U of the window whose mean flow the profiles, the vortex
    /// and their errors are of; `None` when they are of the last step (a run steady to
    /// `--steady-tol`, or one stopped before a window closed).
    pub averaged_over: Option<[f64; 2]>,
    /// Relative change of the kinetic energy's and psi_min's means between the last two
    /// windows (`None` before two closed).
    pub mean_change: Option<f64>,
    /// Largest `|u - u_Ghia|` over Ghia's interior points on x = 0.5 (`None`: no table at this Re).
    pub u_max_error: Option<f64>,
    /// Largest `|v - v_Ghia|` over Ghia's interior points on y = 0.5, a flagged misprint left out.
    pub v_max_error: Option<f64>,
    /// u(y) on x = 0.5 at Ghia's points (or at 17 even points without a table).
    pub u_profile: Vec<ProfilePoint>,
    /// v(x) on y = 0.5 at Ghia's points.
    pub v_profile: Vec<ProfilePoint>,
    /// Primary vortex centre, x.
    pub vortex_x: f64,
    /// Primary vortex centre, y.
    pub vortex_y: f64,
    /// Stream function at the primary vortex centre (its minimum; `psi = 0` on the walls).
    pub psi_min: f64,
    /// Ghia's vortex centre and stream function, `(x, y, psi)`.
    pub ghia_vortex: Option<(f64, f64, f64)>,
    /// Distance of the vortex centre from Ghia's.
    pub vortex_distance: Option<f64>,
    /// `|psi_min / psi_Ghia - 1|`.
    pub psi_error: Option<f64>,
    /// Stream function left at the lid after integrating u up every column (largest |psi| on
    /// the top row of the sampling lattice; zero for a divergence-free field).
    pub psi_lid: f64,
    /// Largest `|rho / rho0 - 1|` at the end.
    pub density_variation: f64,
    /// Largest particle speed seen at the samples, in U (the corners included).
    pub max_speed: f64,
    /// Largest `|p - p_mean| / (rho0 U^2)` at the end over the particles within two kernel
    /// supports of the lid's corners.
    pub corner_pressure: f64,
    /// The models used, by name.
    pub models: ModelNames,
    /// The acoustic CFL number used.
    pub cfl: f64,
    /// u(y) on x = 0.5 at 101 even points, `(y, u)`, for the figure.
    #[serde(skip)]
    pub u_line: Vec<[f64; 2]>,
    /// v(x) on y = 0.5 at 101 even points, `(x, v)`, for the figure.
    #[serde(skip)]
    pub v_line: Vec<[f64; 2]>,
    /// Monitor history: (t in L/U, kinetic energy in rho U^2 L^2, psi_min in U L, lid speed in U).
    #[serde(skip)]
    pub history: Vec<[f64; 4]>,
}

/// What the monitors have measured so far, and the lid speed they last set: what a checkpoint
/// keeps for a resume.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct Measured {
    steady: SteadyState,
    reached: bool,
    /// The window means of the kinetic energy, psi_min, the profile points, the two lines and
    /// the `u` lattice (the layout of [`Snapshot::averaged`]), after the ramp.
    means: WindowMeans,
    /// Whether the steady state in the mean was reached.
    reached_in_mean: bool,
    max_speed: f64,
    /// (t in L/U, kinetic energy, psi_min, lid speed in U) at the monitor samples.
    history: Vec<[f64; 4]>,
    /// The lid speed set at the last monitor step (it is set every `CHUNK` steps).
    lid: f64,
}

/// What the monitors see of a state: its velocities sampled by [`Sampler`] on the `m x m`
/// cell-centred lattice of the cavity (`m` the resolution), the stream function there, the
/// vortex and the kinetic energy.
struct Snapshot {
    /// `u` on the sampling lattice, row-major.
    u: Vec<f64>,
    psi: Vec<f64>,
    vortex: (f64, f64, f64),
    kinetic_energy: f64,
    lines: Lines,
}

/// Points of each centreline line for the figure.
const LINE: usize = 101;

/// The velocities sampled on the centrelines, in U (NaN where nothing is near): `u` at the
/// u-profile points, `v` at the v-profile points, and `u` on the vertical and `v` on the
/// horizontal centreline at [`LINE`] even points.
struct Lines {
    u_at: Vec<f64>,
    v_at: Vec<f64>,
    u_line: Vec<f64>,
    v_line: Vec<f64>,
}

impl Lines {
    /// How many values [`Lines::flat`] gives.
    const LEN: usize = 2 * 17 + 2 * LINE;

    /// The values in one sequence, in the field order.
    fn flat(&self) -> impl Iterator<Item = &f64> {
        self.u_at
            .iter()
            .chain(&self.v_at)
            .chain(&self.u_line)
            .chain(&self.v_line)
    }

    /// The lines of a sequence laid out by [`Lines::flat`].
    fn from_flat(v: &[f64]) -> Lines {
        let (u_at, rest) = v.split_at(17);
        let (v_at, rest) = rest.split_at(17);
        let (u_line, v_line) = rest.split_at(LINE);
        Lines {
            u_at: u_at.to_vec(),
            v_at: v_at.to_vec(),
            u_line: u_line.to_vec(),
            v_line: v_line.to_vec(),
        }
    }
}

impl Snapshot {
    /// What the window means average: the kinetic energy and psi_min (the monitors the steady
    /// test compares), the lines, the `u` lattice.
    fn averaged(&self) -> Vec<f64> {
        let mut v = vec![self.kinetic_energy, self.vortex.2];
        v.extend(self.lines.flat());
        v.extend(&self.u);
        v
    }

    /// The snapshot of a window's means (laid out by [`Snapshot::averaged`]), its stream
    /// function and vortex those of the mean `u`.
    fn of_means(means: &[f64], m: usize) -> Snapshot {
        let lines = Lines::from_flat(&means[2..2 + Lines::LEN]);
        let u = means[2 + Lines::LEN..].to_vec();
        let dx = 1.0 / m as f64;
        let psi = stream_function(&u, m, dx);
        let vortex = vortex(&psi, m, dx);
        Snapshot {
            u,
            psi,
            vortex,
            kinetic_energy: means[0],
            lines,
        }
    }
}

/// The coordinates of the profile points: Ghia's `y` and `x` where he has a table at this Re,
/// 17 even points from the lid down otherwise.
fn profile_points(re: f64) -> ([f64; 17], [f64; 17]) {
    match ghia::table(re) {
        Some(_) => (ghia::Y, ghia::X),
        None => {
            let even = core::array::from_fn(|k| 1.0 - k as f64 / 16.0);
            (even, even)
        }
    }
}

/// Positions, volumes and the velocity components of the first `n` particles, in f64.
fn fields<T: Real>(s: &State<T, 2>, n: usize) -> (Vec<[f64; 2]>, Vec<f64>, [Vec<f64>; 2]) {
    let x = (0..n).map(|i| [s.x[i][0].to_f64_(), s.x[i][1].to_f64_()]).collect();
    let vol = (0..n).map(|i| s.vol[i].to_f64_()).collect();
    let v = [0, 1].map(|a| (0..n).map(|i| (s.mom[i][a] / s.mass[i]).to_f64_()).collect());
    (x, vol, v)
}

fn snapshot<T: Real, K: Kernel>(s: &State<T, 2>, n: usize, m: usize, h: f64, u_lid: f64, re: f64) -> Snapshot {
    let (x, vol, v) = fields(s, n);
    let sampler = Sampler::new::<K>(&x, &vol, h);
    let at = |q: [f64; 2], a: usize| sampler.value::<K>(q, &v[a]).unwrap_or(f64::NAN) / u_lid;
    let (ys, xs) = profile_points(re);
    let along = |k: usize| k as f64 / (LINE - 1) as f64;
    let lines = Lines {
        u_at: ys.iter().map(|&y| at([0.5, y], 0)).collect(),
        v_at: xs.iter().map(|&x| at([x, 0.5], 1)).collect(),
        u_line: (0..LINE).map(|k| at([0.5, along(k)], 0)).collect(),
        v_line: (0..LINE).map(|k| at([along(k), 0.5], 1)).collect(),
    };
    let dx = 1.0 / m as f64;
    let u: Vec<f64> = (0..m * m)
        .map(|k| {
            let p = [((k % m) as f64 + 0.5) * dx, ((k / m) as f64 + 0.5) * dx];
            sampler.value::<K>(p, &v[0]).unwrap_or(0.0) / u_lid
        })
        .collect();
    let psi = stream_function(&u, m, dx);
    let vortex = vortex(&psi, m, dx);
    let kinetic_energy = s.kinetic_energy().to_f64_() / (u_lid * u_lid);
    Snapshot {
        u,
        psi,
        vortex,
        kinetic_energy,
        lines,
    }
}

impl<T: Real> Case<T> for Cavity {
    const NAME: &'static str = "cavity";
    const FIXED_REASON: &'static str =
        "the cavity runs in the Eulerian or the ALE frame: without a shift the Lagrangian frame's particles \
         clump (see the book's frames chapter): use --frame ale or --frame eulerian";
    type Params = Cavity;
    type Report = CavityReport;
    type Frames = FixedOrAle;

    fn run<K, F, R, L, V>(p: &Cavity, models: &Models<R, L, V>, options: &RunOptions) -> Result<CavityReport, CaseError>
    where
        K: Kernel,
        F: Frame,
        R: RiemannSolver<T>,
        L: Limiter,
        V: Viscosity<T, 2>,
    {
        p.validate()?;
        options.validate()?;
        let cfl = p.cfl.unwrap_or_else(|| models.integrator.default_cfl(DEFAULT_CFL));
        crate::models::check_cfl(models.integrator, cfl)?;
        crate::cases::recordable::<T>(options)?;
        let lit = T::lit;
        let (side, rho0, u_lid) = (1.0, 1.0, p.lid_speed);
        let mu = rho0 * u_lid * side / p.re;
        let n_side = p.resolution;
        let dx = side / n_side as f64;
        let h = p.h_over_dx * dx;
        let eos = Tait::new(lit(rho0), lit(p.c0_over_u * u_lid));
        let x = cartesian(Vector([T::zero(), T::zero()]), [n_side, n_side], lit(dx));
        let n = x.len();
        // The four sides, counter-clockwise from the bottom; the lid last, so that its
        // elements are the final `n_side`.
        let corner = |cx: f64, cy: f64| Vector([lit(cx), lit(cy)]);
        let normal = |nx: f64, ny: f64| Vector([lit(nx), lit(ny)]);
        let mut walls = segment(corner(0.0, 0.0), corner(side, 0.0), lit(dx), normal(0.0, -1.0));
        walls.extend(&segment(
            corner(side, 0.0),
            corner(side, side),
            lit(dx),
            normal(1.0, 0.0),
        ));
        walls.extend(&segment(
            corner(0.0, side),
            corner(0.0, 0.0),
            lit(dx),
            normal(-1.0, 0.0),
        ));
        let lid_start = walls.len();
        walls.extend(&segment(
            corner(0.0, side),
            corner(side, side),
            lit(dx),
            normal(0.0, 1.0),
        ));
        let lid = lid_start..walls.len();
        let pad = lit(K::radius(h) + dx);
        let domain = Domain::open(Vector([-pad, -pad]), Vector([lit(side) + pad, lit(side) + pad]));
        let state = State::from_primitive(
            x.clone(),
            vec![lit(dx * dx); n],
            &vec![lit(rho0); n],
            &vec![Vector::zero(); n],
        );
        let hv = vec![lit(h); n];
        let builder = SphAle::builder(eos, domain, hv.clone())
            .kernel(K::default())
            .frame(models.frame::<F>());
        let op = models.operator(builder, lit(mu)).walls(walls.clone()).build();
        let mut sim = Simulation::new(op, (), state);
        let names = models.names_in::<T, 2, K, F>();
        let info = CaseInfo {
            name: "cavity",
            parameters: p,
            models: &names,
            time_unit: side / u_lid,
            unit: "L/U",
        };
        let (mut session, resumed) =
            Session::open::<Measured, _, _, _, 2, _, _, _, _, _, _, _>(&mut sim, options, &info)?;
        let resuming = resumed.is_some();
        let time_unit = side / u_lid;
        let t_end = p.t_max * time_unit;
        let cfg = RunConfig {
            cfl: lit(cfl),
            ..RunConfig::until(lit(t_end), eos.c0())
        };
        let set_lid = |sim: &mut Simulation<T, 2, K, Tait<T>, R, L, V, F, ()>, speed: f64| {
            for k in lid.clone() {
                sim.op.walls.velocity[k] = Vector([lit(speed), T::zero()]);
            }
        };
        let mut m = Measured {
            steady: SteadyState::new(p.steady_tol, 1.0, 1e-3),
            reached: false,
            means: WindowMeans::new(p.window),
            reached_in_mean: false,
            max_speed: 0.0,
            history: Vec::new(),
            lid: p.lid_at(sim.t.to_f64_()),
        };
        if let Some(r) = resumed {
            m = r;
        }
        set_lid(&mut sim, m.lid);
        let visual = crate::visual::Recorder::open(options.visual.as_ref(), || crate::visual::Scene2D {
            case: "cavity".into(),
            units: "lengths in the cavity side L, pressure in rho U^2, speed in U, vorticity in U/L, time in L/U"
                .into(),
            n_active: n,
            radii: vec![0.5 * dx],
            walls: as_f64::<_, sph_kernel::Walls<f64, 2>>(&walls)
                .expect("an f64 run")
                .clone(),
            normal_length: dx,
            outline: vec![vec![[0.0, 0.0], [side, 0.0], [side, side], [0.0, side], [0.0, 0.0]]],
            boundary: Vec::new(),
            domain: *as_f64::<_, Domain<f64, 2>>(&domain).expect("an f64 run"),
            h: vec![h; n],
            eos: Tait::new(rho0, p.c0_over_u * u_lid),
            scales: crate::visual::Scales {
                pressure: crate::visual::Range { lo: -0.2, hi: 0.2 },
                speed: crate::visual::Range { lo: 0.0, hi: 1.0 },
                vorticity: crate::visual::Range { lo: -10.0, hi: 10.0 },
            },
            monitors: vec!["kinetic_energy", "psi_min", "lid_speed"],
        })?;
        let progress = Progress::new(options.progress, p.t_max, "cavity");
        // The snapshots' walls.vtu shows the lid at its full speed U (it starts from rest and
        // ramps up; the monitors have its speed at each time).
        let mut shown = walls.clone();
        for k in lid.clone() {
            shown.velocity[k] = Vector([lit(u_lid), T::zero()]);
        }
        let mut out = Outputs::new(options, n, eos, time_unit, visual).geometry::<T, K, 2>(&domain, &hv, &shown);
        if resuming {
            out.resumed_at(sim.step);
        }
        out.record::<T, K, 2>(sim.t, sim.step, &sim.state);
        let run = {
            let mut rec = Recording::<_, K>::new(&mut out);
            session.run(
                &mut sim,
                models.integrator,
                &cfg,
                CHUNK,
                None,
                &mut rec,
                |sim, rec, ck| {
                    let t = sim.t.to_f64_() / time_unit;
                    m.lid = p.lid_at(sim.t.to_f64_());
                    set_lid(sim, m.lid);
                    if (sim.step / CHUNK).is_multiple_of(4) {
                        let snap = snapshot::<T, K>(&sim.state, n, n_side, h, u_lid, p.re);
                        let fastest = (0..n).map(|i| sim.state.vel(i).norm().to_f64_()).fold(0.0, f64::max);
                        m.max_speed = m.max_speed.max(fastest / u_lid);
                        progress.set(t);
                        progress.message(format!("psi_min {:.5}", snap.vortex.2));
                        m.history.push([t, snap.kinetic_energy, snap.vortex.2, m.lid / u_lid]);
                        rec.outputs.visual.monitors(
                            sim.t.to_f64_(),
                            sim.step,
                            &[
                                ("kinetic_energy", snap.kinetic_energy),
                                ("psi_min", snap.vortex.2),
                                ("lid_speed", m.lid / u_lid),
                            ],
                        );
                        // Only once the lid is at full speed.
                        if t > p.ramp && progress.is_steady(&mut m.steady, t, vec![snap.kinetic_energy, snap.vortex.2])
                        {
                            m.reached = true;
                            return Flow::Stop;
                        }
                        if t > p.ramp
                            && m.means.push(t, &snap.averaged())
                            && m.means.change(2, 1e-3).is_some_and(|c| c < p.mean_tol)
                        {
                            m.reached_in_mean = true;
                            return Flow::Stop;
                        }
                    }
                    ck.maybe_write(sim, &m);
                    Flow::Continue
                },
            )
        };
        out.finish(&sim, &run);
        let stats = session.finish(&sim, run, &m)?;
        let wall = session.wall_time();
        progress.finish();
        let s = &sim.state;
        let xs = fields(s, n).0;
        let table = ghia::table(p.re);
        let last = snapshot::<T, K>(s, n, n_side, h, u_lid, p.re);
        // The profiles and the vortex: of the last step when it is steady, of the last
        // window's mean flow otherwise (when one closed).
        let window = if m.reached { None } else { m.means.last.as_ref() };
        let mean = window.map(|w| Snapshot::of_means(&w.means, n_side));
        let snap = mean.as_ref().unwrap_or(&last);
        let (ys, xs_v) = profile_points(p.re);
        let on_wall = |c: f64| c <= 0.0 || c >= 1.0;
        let u_profile: Vec<ProfilePoint> = (0..ys.len())
            .map(|k| ProfilePoint {
                at: ys[k],
                sph: snap.lines.u_at[k],
                ghia: table.map_or(f64::NAN, |t| t.u[k]),
                compared: table.is_some() && !on_wall(ys[k]),
            })
            .collect();
        let v_profile: Vec<ProfilePoint> = (0..xs_v.len())
            .map(|k| ProfilePoint {
                at: xs_v[k],
                sph: snap.lines.v_at[k],
                ghia: table.map_or(f64::NAN, |t| t.v[k]),
                compared: table.is_some_and(|t| t.suspect_v != Some(k)) && !on_wall(xs_v[k]),
            })
            .collect();
        let line = |values: &[f64]| -> Vec<[f64; 2]> {
            values
                .iter()
                .enumerate()
                .map(|(k, &v)| [k as f64 / (LINE - 1) as f64, v])
                .collect()
        };
        let (u_line, v_line) = (line(&snap.lines.u_line), line(&snap.lines.v_line));
        let (vx, vy, psi_min) = snap.vortex;
        let psi_lid = (0..n_side)
            .map(|i| last.psi[i + n_side * (n_side - 1)] + 0.5 * dx * last.u[i + n_side * (n_side - 1)])
            .map(f64::abs)
            .fold(0.0, f64::max);
        let rho: Vec<f64> = (0..n).map(|i| (s.mass[i] / s.vol[i]).to_f64_()).collect();
        let density_variation = rho.iter().map(|r| (r / rho0 - 1.0).abs()).fold(0.0, f64::max);
        let pressure: Vec<f64> = rho.iter().map(|&r| sim.op.eos.pressure(lit(r)).to_f64_()).collect();
        let p_mean = pressure.iter().sum::<f64>() / n as f64;
        let near_corner = |q: &[f64; 2]| {
            let r = 2.0 * K::radius(h);
            q[1] > side - r && (q[0] < r || q[0] > side - r)
        };
        let corner_pressure = (0..n)
            .filter(|&i| near_corner(&xs[i]))
            .map(|i| (pressure[i] - p_mean).abs() / (rho0 * u_lid * u_lid))
            .fold(0.0, f64::max);
        Ok(CavityReport {
            case: "cavity",
            re: p.re,
            resolution: n_side,
            frame: F::NAME,
            particles: n,
            wall_elements: walls.len(),
            steps: session.steps(sim.step),
            evaluations: stats.evaluations,
            neighbour_searches: if F::MOVING { sim.op.verlet.searches } else { 1 },
            wall_time_s: wall,
            stages: crate::stage_times(sim.stage_times.as_ref()),
            particle_steps_per_s: session.rate(n, &stats),
            t_end: sim.t.to_f64_() / time_unit,
            steady: m.reached || m.reached_in_mean,
            regime: if stats.interrupted {
                "interrupted"
            } else if m.reached {
                "steady"
            } else if m.reached_in_mean {
                "steady in the mean"
            } else {
                "unconverged"
            },
            averaged_over: window.map(|w| [w.from, w.to]),
            mean_change: m.means.change(2, 1e-3),
            u_max_error: table.map(|_| max_error(&u_profile)),
            v_max_error: table.map(|_| max_error(&v_profile)),
            u_profile,
            v_profile,
            vortex_x: vx,
            vortex_y: vy,
            psi_min,
            ghia_vortex: table.map(|t| (t.vortex[0], t.vortex[1], t.psi_min)),
            vortex_distance: table.map(|t| ((vx - t.vortex[0]).powi(2) + (vy - t.vortex[1]).powi(2)).sqrt()),
            psi_error: table.map(|t| (psi_min / t.psi_min - 1.0).abs()),
            psi_lid,
            density_variation,
            max_speed: m.max_speed,
            corner_pressure,
            models: names,
            cfl,
            u_line,
            v_line,
            history: m.history,
        })
    }
}

named_entry_points!(Cavity, CavityReport);
