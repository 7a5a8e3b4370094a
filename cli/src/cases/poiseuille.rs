//! Plane Poiseuille flow between two walls, the paper's section 4: a uniform velocity `U` at
//! the inlet, `p = 0` at the outlet, wall length `L = 10H`, Re = rho U H / mu = 100, particles
//! H/40 (16,000 fluid particles). The friction coefficient
//! `f_D = -(p2 - p1)/L12 * 2H/(rho v^2)` between x = 6H and 8H against the analytic `24/Re`,
//! with the pressure drop taken, as the paper says, from the generalized Bernoulli balance:
//! the static drop less the change of the momentum flux `<rho u^2>` between the sections (the
//! weakly compressible fluid speeds up by `Ma^2` as its density falls; this is not friction).
//! That generalized-Bernoulli drop is `dp12`; the plain static difference is `dp12_static`.
//!
//! The inlet imposes the mass flux `rho0 U` (the paper's "average speed" at the reference
//! density, which keeps Re = rho0 U H / mu exact while the weakly compressible inlet density
//! rises with the driving pressure).
//!
//! Units follow the paper's Table 3 (water, H = 25 mm, U = 4 mm/s), so the pressure drop reads
//! directly against its 3.842e-3 Pa.

use super::outputs::{as_f64, Outputs};
use super::{Case, FixedFrame, RunOptions};
use crate::{CaseError, Progress};
use serde::{Deserialize, Serialize};
use sph_boundaries::{Channel, InflowPerturbation};
use sph_io::run::{CaseInfo, Session};
use sph_kernel::{
    Eos, Frame, Kernel, Limiter, Primitives, Real, RiemannSolver, SphAle, State, Tait, Vector, Viscosity,
};
use sph_solvers::monitors::{channel_friction, section_profile, ChannelFriction};
use sph_solvers::reference::poiseuille_re100 as paper;
use sph_solvers::{Flow, ModelNames, Models, Observer, RunConfig, Simulation, SteadyState};

/// Parameters of the Poiseuille run: the flags of `sph poiseuille` and the `[parameters]` of a
/// scene file, with one set of defaults.
#[derive(Clone, Debug, PartialEq, clap::Args, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
// The group has its own id: the subcommand variant of the same name already takes the
// struct's name as its group, which clap's debug assertions refuse.
#[group(id = "poiseuille-parameters")]
pub struct Poiseuille {
    /// Reynolds number rho U H / mu.
    #[arg(long, default_value_t = 100.0, allow_negative_numbers = true)]
    pub re: f64,
    /// Particles across the channel height H.
    #[arg(long, default_value_t = 40)]
    pub resolution: usize,
    /// Channel length in H.
    #[arg(long = "length", default_value_t = 10.0, allow_negative_numbers = true)]
    #[serde(rename = "length")]
    pub length_over_h: f64,
    /// Sound speed over the mean velocity.
    #[arg(long, default_value_t = 15.0, allow_negative_numbers = true)]
    pub c0_over_u: f64,
    /// Smoothing length over particle spacing.
    #[arg(long, default_value_t = 1.5, allow_negative_numbers = true)]
    pub h_over_dx: f64,
    /// Acoustic CFL number, on h = h/dx * dx (at most 1.5 with SSP-RK3, 1.05 with Heun, 1.6 with RK4)
    /// [default: 0.8; 0.6 with --integrator heun, 0.2 with ab3].
    #[arg(long, allow_negative_numbers = true)]
    pub cfl: Option<f64>,
    /// Longest run in H/U (the run stops earlier at steady state).
    #[arg(long, default_value_t = 60.0, allow_negative_numbers = true)]
    pub t_max: f64,
    /// Steady-state tolerance: relative change of the monitors over one H/U.
    #[arg(long, default_value_t = 1e-4, allow_negative_numbers = true)]
    pub steady_tol: f64,
    /// Start of the 2H measurement window in H (P1; P2 is 2H further; the paper's 6).
    #[arg(long = "measure-at", default_value_t = 6.0, allow_negative_numbers = true)]
    #[serde(rename = "measure_at")]
    pub x1_over_h: f64,
    /// A disturbed inflow (the stress tests); `None` for the paper's uniform inflow.
    #[arg(skip)]
    #[serde(skip)]
    pub inflow: Option<Disturbance>,
}

/// A disturbance of the inlet's mass flux, `rho0 U (1 + a xi(t, y))` for `0 <= t < duration`,
/// with `xi` a sum of `modes` seeded Fourier modes in time and across the inlet of unit rms (see
/// [`sph_boundaries::InflowPerturbation`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Disturbance {
    /// Relative rms amplitude `a`.
    pub amplitude: f64,
    /// Modes in time and across the inlet.
    pub modes: usize,
    /// Period of the slowest mode, in H/U.
    pub period: f64,
    /// How long the disturbance lasts, in H/U.
    pub duration: f64,
    /// Seed of the phases.
    pub seed: u64,
}

impl Disturbance {
    /// The boundary's disturbance for a channel of height `height` whose inlet plane is at
    /// x = 0, in time units of `time_unit`.
    fn at_inlet<T: Real>(&self, height: f64, time_unit: f64) -> InflowPerturbation<T, 2> {
        InflowPerturbation {
            amplitude: T::lit(self.amplitude),
            modes: self.modes,
            period: T::lit(self.period * time_unit),
            origin: Vector([T::zero(), T::zero()]),
            across: Vector([T::zero(), T::one()]),
            width: T::lit(height),
            start: T::zero(),
            end: T::lit(self.duration * time_unit),
            seed: self.seed,
        }
    }
}

impl Default for Poiseuille {
    fn default() -> Self {
        crate::defaults()
    }
}

/// The paper's physical setup: water in a 25 mm channel at 4 mm/s (Re = 100 with mu = 1e-3).
const RHO0: f64 = 1000.0;
const HEIGHT: f64 = 0.025;
const U_MEAN: f64 = 0.004;
/// The units of the case's flags, in which its blow-up messages give times, positions, speeds
/// and densities (the run itself is in SI units).
pub fn message_units() -> sph_solvers::MessageUnits {
    sph_solvers::MessageUnits {
        length: (HEIGHT, "H"),
        speed: (U_MEAN, "U"),
        time: (HEIGHT / U_MEAN, "H/U"),
        density: (RHO0, "rho0"),
    }
}

/// The CFL number without `--cfl` (with SSP-RK3; see [`sph_solvers::Scheme::default_cfl`]).
pub const DEFAULT_CFL: f64 = 0.8;

impl Poiseuille {
    /// Checks the parameters, naming the first bad one.
    pub fn validate(&self) -> Result<(), CaseError> {
        crate::positive("re", self.re)?;
        if self.resolution < 4 {
            return Err(CaseError::input(
                "resolution",
                format!("{} must be at least 4 particles across the height", self.resolution),
            ));
        }
        crate::range("length", self.length_over_h, 2.5, 1e4)?;
        crate::particle_budget("resolution", self.length_over_h * (self.resolution as f64).powi(2))?;
        if !(self.x1_over_h >= 0.25 && self.x1_over_h <= self.length_over_h - 2.25) {
            return Err(CaseError::input(
                "measure-at",
                format!(
                    "the window {}H-{}H does not fit in a channel of length {}H (P2 = P1 + 2H must stay 0.25H from the outlet)",
                    self.x1_over_h,
                    self.x1_over_h + 2.0,
                    self.length_over_h
                ),
            ));
        }
        crate::range("c0-over-u", self.c0_over_u, 2.0, 1e3)?;
        crate::range("h-over-dx", self.h_over_dx, 1.0, 2.5)?;
        if let Some(cfl) = self.cfl {
            crate::range("cfl", cfl, 1e-6, crate::MAX_CFL)?;
        }
        crate::positive("t-max", self.t_max)?;
        crate::positive("steady-tol", self.steady_tol)?;
        if let Some(d) = &self.inflow {
            d.at_inlet::<f64>(HEIGHT, HEIGHT / U_MEAN)
                .validate()
                .map_err(|m| CaseError::input("inflow", m))?;
        }
        Ok(())
    }
}

/// What the Poiseuille run measured (errors are fractions).
#[derive(Clone, Debug, Serialize)]
pub struct PoiseuilleReport {
    /// Always `"poiseuille"`.
    pub case: &'static str,
    /// Reynolds number.
    pub re: f64,
    /// Particles across H.
    pub resolution: usize,
    /// Fluid particles (ghosts excluded).
    pub particles: usize,
    /// Time steps.
    pub steps: u64,
    /// Right-hand-side evaluations.
    pub evaluations: u64,
    /// Fluid pairs (ghosts included) in the neighbour build.
    pub pairs: usize,
    /// Wall time of the time loop (s).
    pub wall_time_s: f64,
    /// Wall time per stage of the right-hand side over the time loop.
    pub stages: Vec<crate::StageTime>,
    /// Simulated time in H/U.
    pub t_end: f64,
    /// Whether the steady-state criterion was met before `t_max`.
    pub steady: bool,
    /// How the run ended: `steady`, `unconverged` (at `t_max`) or `interrupted` (by a signal;
    /// a checkpoint was written for `--resume`).
    pub regime: &'static str,
    /// Pressure drop between 6H and 8H from the generalized Bernoulli (momentum) balance: the
    /// static drop less the change of the momentum flux `<rho u^2>` (Pa).
    pub dp12: f64,
    /// Static pressure difference `p(6H) - p(8H)` (Pa), which also pays for the `Ma^2`
    /// acceleration of the weakly compressible fluid.
    pub dp12_static: f64,
    /// Relative error of `dp12_static`.
    pub dp12_static_error: f64,
    /// Analytic pressure drop `12 mu U L12 / H^2` (Pa).
    pub dp12_analytic: f64,
    /// Relative error of `dp12`.
    pub dp12_error: f64,
    /// Friction coefficient.
    pub f_d: f64,
    /// Analytic `24/Re`.
    pub f_d_analytic: f64,
    /// Relative error of `f_d`.
    pub f_d_error: f64,
    /// Poiseuille number `f_D Re`.
    pub po: f64,
    /// Relative error of `po`.
    pub po_error: f64,
    /// Largest deviation of the velocity profile at 7H from the parabola, over the analytic
    /// centreline velocity 1.5 U.
    pub profile_max_error: f64,
    /// The velocity profile at 7H: (y/H, u/U) pairs.
    pub profile: Vec<(f64, f64)>,
    /// The models used, by name.
    pub models: ModelNames,
    /// The acoustic CFL number used.
    pub cfl: f64,
    /// Particle-steps per second of wall time.
    pub particle_steps_per_s: f64,
    /// Monitor history: (t in H/U, static dp12 in Pa, f_D, centreline u/U at 7H).
    #[serde(skip)]
    pub history: Vec<[f64; 4]>,
}

/// The channel monitors between `x1` and `x1 + 2H` (section means, as the paper measures).
fn measure<T: Real>(
    s: &State<T, 2>,
    n_active: usize,
    dx: T,
    x1: T,
    prim: &Primitives<T, 2>,
) -> Option<ChannelFriction<T>> {
    channel_friction(s, n_active, dx, T::lit(HEIGHT), x1, T::lit(2.0 * HEIGHT), |i| prim.p[i])
}

/// What the watch has measured so far: what a checkpoint keeps for a resume.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct Measured {
    steady: SteadyState,
    reached: bool,
    history: Vec<[f64; 4]>,
}

/// The steady-state watch: every `every` steps, the section means between `x1` and `x1 + 2H`.
struct Watch<'a, T: Real, K> {
    every: u64,
    x1: T,
    dx: T,
    m: Measured,
    progress: &'a Progress,
    outputs: Outputs<Tait<T>>,
    kernel: core::marker::PhantomData<K>,
}

impl<T: Real, K: Kernel> Observer<T, 2> for Watch<'_, T, K> {
    fn observe(&mut self, t: T, step: u64, s: &State<T, 2>) -> Flow {
        self.outputs.record::<T, K, 2>(t, step, s);
        if !step.is_multiple_of(self.every) {
            return Flow::Continue;
        }
        let time_unit = self.outputs.time_unit;
        let t = t.to_f64_();
        self.progress.set(t);
        // Primitive pressure from the state (the operator's copy is one stage old).
        let n_active = self.outputs.n_active;
        let mut prim = Primitives::with_len(0);
        prim.p = (0..n_active)
            .map(|i| self.outputs.eos.pressure(s.mass[i] / s.vol[i]))
            .collect();
        if let Some(m) = measure(s, n_active, self.dx, self.x1, &prim) {
            let (f_d, dp_friction, dp_static, u_centre) = (
                m.f_d.to_f64_(),
                m.dp_friction.to_f64_(),
                m.dp_static.to_f64_(),
                m.u_centre.to_f64_(),
            );
            self.progress.message(format!("f_D {f_d:.5}"));
            self.m.history.push([t / time_unit, dp_static, f_d, u_centre / U_MEAN]);
            self.outputs.visual.monitors(
                t,
                step,
                &[
                    ("f_D", f_d),
                    ("dp12", dp_friction),
                    ("dp12_static", dp_static),
                    ("u_centre_over_U", u_centre / U_MEAN),
                ],
            );
            if self
                .progress
                .is_steady(&mut self.m.steady, t / time_unit, vec![f_d, dp_friction, u_centre])
            {
                self.m.reached = true;
                return Flow::Stop;
            }
        }
        Flow::Continue
    }

    fn needs_state(&self, step: u64) -> bool {
        step.is_multiple_of(self.every) || self.outputs.needs_state(step)
    }
}

impl<T: Real> Case<T> for Poiseuille {
    const NAME: &'static str = "poiseuille";
    const FIXED_REASON: &'static str = "the channel's inlet and outlet need fixed particles: use --frame eulerian";
    type Params = Poiseuille;
    type Report = PoiseuilleReport;
    type Frames = FixedFrame;

    fn run<K, F, R, L, V>(
        p: &Poiseuille,
        models: &Models<R, L, V>,
        options: &RunOptions,
    ) -> Result<PoiseuilleReport, CaseError>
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
        super::recordable::<T>(options)?;
        let lit = T::lit;
        let mu = RHO0 * U_MEAN * HEIGHT / p.re;
        let eos = Tait::new(lit(RHO0), lit(p.c0_over_u * U_MEAN));
        let channel = Channel {
            length: lit(p.length_over_h * HEIGHT),
            height: lit(HEIGHT),
            resolution: p.resolution,
            h_over_dx: lit(p.h_over_dx),
            inlet_velocity: lit(U_MEAN),
            outlet_pressure: T::zero(),
            inlet_rho0: Some(lit(RHO0)),
        };
        let set = channel.build::<K>().map_err(|m| CaseError::input("resolution", m))?;
        let n = set.x.len();
        let state = State::from_primitive(
            set.x.clone(),
            set.vol.clone(),
            &vec![lit(RHO0); n],
            &vec![Vector([lit(U_MEAN), T::zero()]); n],
        );
        let builder = SphAle::builder(eos, set.domain, set.h.clone())
            .kernel(K::default())
            .frame(F::default());
        let op = models
            .operator(builder, lit(mu))
            .ghosts(set.n_active)
            .walls(set.walls.clone())
            .build();
        let mut open = set.open.clone();
        if let Some(d) = &p.inflow {
            open.zones[0].perturbation = Some(d.at_inlet(HEIGHT, HEIGHT / U_MEAN));
        }
        let mut sim = Simulation::new(op, open, state);
        let names = models.names_in::<T, 2, K, F>();
        let info = CaseInfo {
            name: "poiseuille",
            parameters: p,
            models: &names,
            time_unit: HEIGHT / U_MEAN,
            unit: "H/U",
        };
        let (mut session, resumed) =
            Session::open::<Measured, _, _, _, 2, _, _, _, _, _, _, _>(&mut sim, options, &info)?;
        let time_unit = HEIGHT / U_MEAN;
        let t_end = p.t_max * time_unit;
        let cfg = RunConfig {
            cfl: lit(cfl),
            ..RunConfig::until(lit(t_end), eos.c0())
        };
        let visual = crate::visual::Recorder::open(options.visual.as_ref(), || {
            let length = p.length_over_h * HEIGHT;
            let dp = 12.0 * mu * U_MEAN * length / (HEIGHT * HEIGHT);
            let walls = as_f64::<_, sph_kernel::Walls<f64, 2>>(&set.walls)
                .expect("an f64 run")
                .clone();
            crate::visual::Scene2D {
                case: "poiseuille".into(),
                units: "SI: lengths in m (H = 0.025), pressure in Pa (outlet 0), speed in m/s \
                        (U = 0.004), vorticity in 1/s, time in s (H/U = 6.25 s)"
                    .into(),
                n_active: set.n_active,
                radii: vec![0.5 * set.dx.to_f64_()],
                walls,
                normal_length: set.dx.to_f64_(),
                outline: vec![vec![[0.0, 0.0], [length, 0.0]], vec![[0.0, HEIGHT], [length, HEIGHT]]],
                boundary: Vec::new(),
                domain: *as_f64::<_, sph_kernel::Domain<f64, 2>>(&set.domain).expect("an f64 run"),
                h: set.h.iter().map(|h| h.to_f64_()).collect(),
                eos: Tait::new(RHO0, p.c0_over_u * U_MEAN),
                scales: crate::visual::Scales {
                    pressure: crate::visual::Range { lo: 0.0, hi: 1.2 * dp },
                    speed: crate::visual::Range {
                        lo: 0.0,
                        hi: 1.5 * U_MEAN,
                    },
                    vorticity: crate::visual::Range {
                        lo: -6.0 * U_MEAN / HEIGHT,
                        hi: 6.0 * U_MEAN / HEIGHT,
                    },
                },
                monitors: vec!["f_D", "dp12", "dp12_static", "u_centre_over_U"],
            }
        })?;
        let progress = Progress::new(options.progress, t_end, "poiseuille");
        let x1 = lit(p.x1_over_h * HEIGHT);
        let mut watch = Watch::<T, K> {
            every: 20,
            x1,
            dx: set.dx,
            m: Measured {
                steady: SteadyState::new(p.steady_tol, 1.0, 1e-12),
                reached: false,
                history: Vec::new(),
            },
            progress: &progress,
            outputs: Outputs::new(options, set.n_active, eos, time_unit, visual).geometry::<T, K, 2>(
                &set.domain,
                &set.h,
                &set.walls,
            ),
            kernel: core::marker::PhantomData,
        };
        if let Some(m) = resumed {
            watch.m = m;
            watch.outputs.resumed_at(sim.step);
        }
        watch.outputs.record::<T, K, 2>(sim.t, sim.step, &sim.state);
        let every = watch.every;
        let run = session
            .run(
                &mut sim,
                models.integrator,
                &cfg,
                every,
                None,
                &mut watch,
                |sim, watch, ck| {
                    ck.maybe_write(sim, &watch.m);
                    Flow::Continue
                },
            )
            .map_err(|b| b.in_units(message_units()));
        watch.outputs.finish(&sim, &run);
        let stats = session.finish(&sim, run, &watch.m)?;
        let wall = session.wall_time();
        progress.finish();
        let steps = session.steps(sim.step);
        // Final monitors from fresh primitives.
        let mut ds = State::zeros(n);
        let t = sim.t;
        sim.op.rhs(t, &sim.state, &mut sim.bc, &mut ds);
        let m = measure(&sim.state, set.n_active, set.dx, x1, &sim.op.prim)
            .ok_or_else(|| CaseError::input("length", "the channel is too short for sections at 6H and 8H".into()))?;
        let (f_d, dp_friction, dp_static) = (m.f_d.to_f64_(), m.dp_friction.to_f64_(), m.dp_static.to_f64_());
        let dp12_analytic = 12.0 * mu * U_MEAN * (2.0 * HEIGHT) / (HEIGHT * HEIGHT);
        let f_d_analytic = 24.0 / p.re;
        let s = &sim.state;
        let profile: Vec<(f64, f64)> = section_profile(
            &s.x,
            set.n_active,
            0,
            1,
            lit(p.x1_over_h * HEIGHT + HEIGHT),
            set.dx,
            |i| s.mom[i][0] / s.mass[i],
        )
        .into_iter()
        .map(|(y, u)| (y.to_f64_() / HEIGHT, u.to_f64_() / U_MEAN))
        .collect();
        let profile_max_error = profile
            .iter()
            .map(|(y, u)| (u - 6.0 * y * (1.0 - y)).abs() / 1.5)
            .fold(0.0, f64::max);
        Ok(PoiseuilleReport {
            case: "poiseuille",
            re: p.re,
            resolution: p.resolution,
            particles: set.n_active,
            steps,
            evaluations: stats.evaluations,
            pairs: sim.op.pair_count(),
            wall_time_s: wall,
            stages: crate::stage_times(sim.stage_times.as_ref()),
            t_end: sim.t.to_f64_() / time_unit,
            steady: watch.m.reached,
            regime: if stats.interrupted {
                "interrupted"
            } else if watch.m.reached {
                "steady"
            } else {
                "unconverged"
            },
            dp12: dp_friction,
            dp12_static: dp_static,
            dp12_static_error: (dp_static / dp12_analytic - 1.0).abs(),
            dp12_analytic,
            dp12_error: (dp_friction / dp12_analytic - 1.0).abs(),
            f_d,
            f_d_analytic,
            f_d_error: (f_d / f_d_analytic - 1.0).abs(),
            po: f_d * p.re,
            po_error: (f_d / f_d_analytic - 1.0).abs(),
            profile_max_error,
            profile,
            models: models.names_in::<T, 2, K, F>(),
            cfl,
            particle_steps_per_s: session.rate(n, &stats),
            history: watch.m.history,
        })
    }
}

named_entry_points!(Poiseuille, PoiseuilleReport);

/// The comparison table: quantity, analytic, ASPHODEL (the paper, at Re = 100), ours, error %.
pub fn table(r: &PoiseuilleReport) -> String {
    let paper = (r.re - 100.0).abs() < 1e-9;
    let col = |v: f64| {
        if paper {
            format!("{v:>12.4e}")
        } else {
            format!("{:>12}", "-")
        }
    };
    let mut s = String::new();
    s += &format!(
        "Poiseuille flow, Re = {}, H/{} ({} fluid particles)\n",
        r.re, r.resolution, r.particles
    );
    let m = &r.models;
    s += &format!(
        "models: riemann {}, limiter {}, viscosity {}, integrator {}, kernel {}, {}\n",
        m.riemann, m.limiter, m.viscosity, m.integrator, m.kernel, m.real
    );
    s += &format!(
        "{:<10} {:>12} {:>12} {:>12} {:>9}\n",
        "quantity", "analytic", "ASPHODEL", "ours", "error %"
    );
    let row = |name: &str, analytic: f64, paper: String, ours: f64, error: f64| {
        format!(
            "{name:<10} {analytic:>12.4e} {paper} {ours:>12.4e} {:>9.3}",
            100.0 * error
        )
    };
    s += &row(
        "dp12 (Pa)",
        r.dp12_analytic,
        col(paper::ASPHODEL_DP12),
        r.dp12,
        r.dp12_error,
    );
    s += "\n";
    s += &row(
        "dp12 stat.",
        r.dp12_analytic,
        format!("{:>12}", "-"),
        r.dp12_static,
        r.dp12_static_error,
    );
    s += "   (static p1 - p2, includes the Ma^2 acceleration)\n";
    s += &row("f_D", r.f_d_analytic, col(paper::ASPHODEL_F_D), r.f_d, r.f_d_error);
    s += "\n";
    s += &row("Po", paper::ANALYTIC_PO, col(paper::ASPHODEL_PO), r.po, r.po_error);
    s += "\n";
    s += &format!(
        "velocity profile at 7H: largest deviation from the parabola {:.3} % of 1.5 U\n",
        100.0 * r.profile_max_error
    );
    s += &format!(
        "wall time {:.1} s, {} fluid particles, {} steps, t = {:.2} H/U ({}), {:.3e} particle-steps/s\n",
        r.wall_time_s,
        r.particles,
        r.steps,
        r.t_end,
        if r.steady {
            "steady"
        } else {
            "not steady: raise --t-max"
        },
        r.particle_steps_per_s
    );
    s += &format!("right-hand-side stages: {}\n", crate::stage_line(&r.stages));
    s
}

/// Writes the monitor history and the final profile as CSV files into `dir`.
pub fn write_outputs(r: &PoiseuilleReport, dir: &std::path::Path) -> std::io::Result<()> {
    let mut h = sph_io::Csv::new(&["t_over_h_u", "dp12_static_pa", "f_d", "u_centre_over_u"]);
    for row in &r.history {
        h.push(row.to_vec());
    }
    h.write(&dir.join("monitors.csv"))?;
    let mut p = sph_io::Csv::new(&["y_over_h", "u_over_u", "parabola"]);
    for &(y, u) in &r.profile {
        p.push(vec![y, u, 6.0 * y * (1.0 - y)]);
    }
    p.write(&dir.join("profile.csv"))?;
    profile_figure(r, &dir.join("profile.svg"))?;
    sph_io::write_atomic(&dir.join("summary.json"), sph_io::to_json(r).as_bytes())
}

/// Draws the velocity profile at the middle of the measurement window against the parabola (SVG).
pub fn profile_figure(r: &PoiseuilleReport, path: &std::path::Path) -> std::io::Result<()> {
    use sph_io::plot::{Colour, Figure, Legend, Panel, Series};
    let parabola = (0..=200).map(|k| k as f64 / 200.0).map(|y| (6.0 * y * (1.0 - y), y));
    let particles = r.profile.iter().map(|&(y, u)| (u, y));
    let panel = Panel::new("u / U", "y / H")
        .title(format!("Poiseuille, Re = {}, H/{}: u(y) at 7H", r.re, r.resolution))
        .x_range(0.0, 1.6)
        .y_range(0.0, 1.0)
        .legend(Legend::MiddleRight)
        .series(
            Series::line(parabola)
                .label("analytic 6 y (1 - y)")
                .colour(Colour::BLACK),
        )
        .series(
            Series::markers(particles)
                .label("SPH-ALE particles")
                .colour(Colour::RED),
        );
    Figure::new(640, 480).panel(panel).write_svg(path)
}
