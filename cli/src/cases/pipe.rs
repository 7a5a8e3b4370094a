//! Hagen-Poiseuille flow in a circular pipe (3D), the plane Poiseuille case
//! ([`super::poiseuille`]) around the axis: a uniform mass flux `rho0 U` at the inlet, `p = 0`
//! at the non-reflecting outlet, a body-fitted ring lattice ([`sph_boundaries::Pipe`]).
//! Nondimensional: D = 1, U = 1 (the mean velocity), rho0 = 1, mu = 1/Re; time in D/U.
//!
//! Measured, as in the plane case, between the sections x1 = `measure_at` and x2 = x1 + 2D:
//! the Darcy friction factor `f_D = dp12 / L12 * D / ((rho v)^2 / (2 rho))` (`rho v` the mass
//! flux that the pair fluxes carry through the window's sections, `rho` the window's mean
//! density) against the analytic `64/Re`, with `dp12`
//! the generalized Bernoulli drop, the static drop of the area-weighted
//! section means less the change of the momentum flux `<rho u^2>` between them (the weakly
//! compressible fluid speeds up by about `Ma^2` as its density falls, and a profile still
//! developing sharpens; neither is wall friction), against `32 mu U L12 / D^2`; and the
//! axial velocity at the window's middle, averaged ring by ring over the slices around it,
//! against `u = 2U (1 - (r/R)^2)` (`profile_max_error`, relative to `u_max = 2U`).
//!
//! The development length is where the ratio of the centreline velocity to the section's mean
//! velocity first reaches 99 % of its value at the window's middle (1 for the uniform inflow,
//! 2 for the parabola): the centreline velocity of each slice is the `a` of `a + b r^2` through
//! its two innermost rings' means ([`sph_solvers::monitors::centreline`], exact for the
//! parabola), the mean is the slice's area-weighted mean, and the length, in D from the inlet
//! plane, is interpolated linearly between the slices. The ratio, not the centreline velocity
//! itself, because the weakly compressible fluid speeds up along the pipe as its density falls
//! with the pressure (by `dp/(rho c0^2)`, a few per cent over the pipe), which would move a
//! threshold on the velocity. It reads against the laminar entrance length of Durst et al.
//! (2005, J. Fluids Eng. 127:1154), `L_e/D = [0.619^1.6 + (0.0567 Re)^1.6]^(1/1.6)`, 5.8 at
//! Re = 100.
//!
//! The inlet imposes the mass flux `rho0 U` on its ghosts; a few tenths of a per cent less
//! enters (the pair fluxes at the inlet plane beside the wall average the ghosts' inflow with
//! the slow fluid there). The report reads the mass flow rate from the pair fluxes through the
//! planes between the window's slices (`mass_flow`, over `rho0 U pi D^2 / 4`;
//! `SphAle::mass_flux_through`): the mass that passes, the same through every section of a
//! steady flow, and the flow rate of the friction factor. The volume mean of `rho u` over the
//! window (`mass_flux`), which the friction factor used before, reads 1.2 % lower at D/12 (the
//! figures then: 2.2 % and 1.17 % above `64/Re` at D/12 and D/16, read as an inlet deficit of
//! 1.5 % and 1.0 %). Neither is free of the ring lattice: carried exactly at the particles,
//! the parabola gives a volume mean `2 dx^2` and a pair-flux rate about `4 dx^2` above its flow
//! rate (`tests/tests/suite/pipe.rs`), so against the mass that passes the friction factor of
//! an exact profile reads low by 2.5 % at D/12 and 1.5 % at D/16. The report gives the friction
//! factor's error against the `64/Re` of the flow rate that passes (`f_darcy_flux_error`) and
//! the profile's against the parabola of the section's mean velocity (`profile_shape_error`),
//! beside the errors against the nominal U.
//! `--flux-control TAU` holds the window's flow rate at `rho0 U`
//! ([`sph_boundaries::OpenZone::regulate_given`]): the inlet's velocity follows the flow rate's
//! error over `TAU`, so that the nominal Re is the one that passes.
//!
//! Why 10D by default: the flow is developed to 99 % at 5.8D (Re = 100), the 2D window
//! 6D-8D then lies in developed flow, and 2D remain before the outlet, whose non-reflecting
//! condition disturbs about one kernel support upstream. A shorter pipe (with a window nearer
//! the inlet) serves a lower Re: at Re = 10, `L_e = 0.9D`. The centreline ratio still grows by
//! about 0.5 % between 7D and the outlet: a profile test finer than 1 % needs a longer pipe.
//!
//! The wall shear uses `Config::nearest_wall_plane` (the particle-wall distance measured to the
//! tangent plane of the nearest wall element, a geometric correction for curved walls; off in
//! the kernel's default, `--nearest-wall-plane false`). It is on: without it the wall shear is
//! too low, as in the periodic pipe of the tests (1.75 % against 0.75 % at D/12).
//!
//! Measured (defaults; errors against 64/Re and 2U, then against the flow rate that passes,
//! `q`; 2 cores, one run at a time):
//!
//! | D/n | particles | steps | t_end | wall | f_D | error | vs 64/(Re q) | q | profile | shape | L_dev |
//! | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |
//! | 8 | 4,000 | 720 | 8.79 | 22 s | 0.6694 | 4.6 % | 4.2 % | 0.9961 | 10.5 % | 4.7 % | 3.84 |
//! | 12 | 13,560 | 1,040 | 8.42 | 105 s | 0.6391 | 0.13 % | 0.44 % | 0.9970 | 5.9 % | 2.4 % | 4.60 |
//! | 16 | 32,160 | 1,380 | 8.36 | 318 s | 0.6382 | 0.28 % | 0.59 % | 0.9968 | 4.4 % | 1.8 % | 4.89 |
//!
//! The profile's shape is the upwinded cross-axis velocity's: with `--central-tangential true`
//! it is 0.54 % at D/12 (in a 12D pipe), but the friction factor reads 3 % low against the
//! mass that passes, about the lattice's quadrature above (the book's Choosing models chapter). The development length approaches Durst's 5.8 from below as the discrete
//! profile's centreline ratio (1.92 at D/12) approaches 2.

use super::outputs::Outputs;
use super::{Case, FixedFrame, RunOptions};
use crate::{CaseError, Progress};
use serde::{Deserialize, Serialize};
use sph_boundaries::Pipe as PipeGeometry;
use sph_io::run::{CaseInfo, Session};
use sph_kernel::{
    Config, Eos, Frame, Kernel, Limiter, Primitives, Real, RiemannSolver, SphAle, State, Tait, Vector, Viscosity,
};
use sph_solvers::monitors::{
    centreline, pipe_friction, region_mean, ring_profile, weighted_section_mean, PipeFriction,
};
use sph_solvers::{Flow, ModelNames, Models, Observer, RunConfig, Simulation, SteadyState};

/// Parameters of the pipe run: the flags of `sph pipe` and the `[parameters]` of a scene
/// file, with one set of defaults.
#[derive(Clone, Debug, PartialEq, clap::Args, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
#[group(id = "pipe-parameters")]
pub struct Pipe {
    /// Reynolds number rho U D / mu on the mean velocity U.
    #[arg(long, default_value_t = 100.0, allow_negative_numbers = true)]
    pub re: f64,
    /// Particles across the diameter D (at least 6).
    #[arg(long, default_value_t = 12)]
    pub resolution: usize,
    /// Pipe length in D.
    #[arg(long, default_value_t = 10.0, allow_negative_numbers = true)]
    pub length: f64,
    /// Start x1 of the 2D measurement window in D (x2 = x1 + 2D).
    #[arg(long, default_value_t = 6.0, allow_negative_numbers = true)]
    pub measure_at: f64,
    /// Sound speed over the mean velocity.
    #[arg(long, default_value_t = 10.0, allow_negative_numbers = true)]
    pub c0_over_u: f64,
    /// Smoothing length over particle spacing.
    #[arg(long, default_value_t = 1.5, allow_negative_numbers = true)]
    pub h_over_dx: f64,
    /// Acoustic CFL number [default: 0.8; 0.6 with --integrator heun, 0.2 with ab3].
    #[arg(long, allow_negative_numbers = true)]
    pub cfl: Option<f64>,
    /// Longest run in D/U (the run stops earlier at steady state).
    #[arg(long, default_value_t = 40.0, allow_negative_numbers = true)]
    pub t_max: f64,
    /// Steady-state tolerance: relative change of the monitors over one D/U.
    #[arg(long, default_value_t = 1e-4, allow_negative_numbers = true)]
    pub steady_tol: f64,
    /// Wall distance of the wall shear to the nearest wall element's tangent plane (the
    /// curved-wall correction; see the module documentation).
    #[arg(long, default_value_t = true, action = clap::ArgAction::Set)]
    pub nearest_wall_plane: bool,
    /// Relaxation time in D/U of the inlet's flux control, which holds the flow rate that the
    /// pair fluxes carry through the measurement window at rho0 U pi D^2/4, as a flow meter
    /// would; 0, the default, turns it off: the ghosts then impose rho0 U and a little less
    /// passes (0.3 % at D/12).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub flux_control: f64,
}

impl Default for Pipe {
    fn default() -> Self {
        crate::defaults()
    }
}

/// The CFL number without `--cfl` (with SSP-RK3; see [`sph_solvers::Scheme::default_cfl`]).
pub const DEFAULT_CFL: f64 = 0.8;
/// Distance in D that the measurement window keeps from the inlet and the outlet planes.
pub const WINDOW_MARGIN: f64 = 0.5;

impl Pipe {
    /// Checks the parameters, naming the first bad one.
    pub fn validate(&self) -> Result<(), CaseError> {
        crate::positive("re", self.re)?;
        if self.resolution < 6 {
            return Err(CaseError::input(
                "resolution",
                format!(
                    "{} is below 6 particles across the diameter: a pipe needs at least 3 rings of \
                     particles for the kernel support",
                    self.resolution
                ),
            ));
        }
        crate::range("length", self.length, 2.0 + 2.0 * WINDOW_MARGIN, 1e3)?;
        let area = core::f64::consts::FRAC_PI_4 * (self.resolution as f64).powi(2);
        crate::particle_budget("resolution", self.length * self.resolution as f64 * area)?;
        let (x1, x2) = (self.measure_at, self.measure_at + 2.0);
        if !(x1 >= WINDOW_MARGIN && x2 <= self.length - WINDOW_MARGIN) {
            return Err(CaseError::input(
                "measure-at",
                format!(
                    "the window {x1}D-{x2}D does not fit in a pipe of length {}D (it must stay \
                     {WINDOW_MARGIN}D from the inlet and the outlet)",
                    self.length
                ),
            ));
        }
        crate::range("c0-over-u", self.c0_over_u, 2.0, 1e3)?;
        crate::range("h-over-dx", self.h_over_dx, 1.0, 2.5)?;
        if let Some(cfl) = self.cfl {
            crate::range("cfl", cfl, 1e-6, crate::MAX_CFL)?;
        }
        crate::positive("t-max", self.t_max)?;
        if !(self.flux_control.is_finite() && self.flux_control >= 0.0) {
            return Err(CaseError::input(
                "flux-control",
                format!(
                    "{} must be a relaxation time of at least 0 D/U (0 turns the control off)",
                    self.flux_control
                ),
            ));
        }
        crate::positive("steady-tol", self.steady_tol)
    }

    /// The laminar entrance length in D of Durst et al. (2005) at this Re.
    pub fn entrance_length(&self) -> f64 {
        (0.619f64.powf(1.6) + (0.0567 * self.re).powf(1.6)).powf(1.0 / 1.6)
    }
}

/// What the pipe run measured (errors are fractions; lengths in D, velocities in U,
/// pressures in rho0 U^2, times in D/U).
#[derive(Clone, Debug, Serialize)]
pub struct PipeReport {
    /// Always `"pipe"`.
    pub case: &'static str,
    /// Reynolds number.
    pub re: f64,
    /// Particles across D.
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
    /// Simulated time.
    pub t_end: f64,
    /// Whether the steady-state criterion was met before `t_max`.
    pub steady: bool,
    /// How the run ended: `steady`, `unconverged` (at `t_max`) or `interrupted`.
    pub regime: &'static str,
    /// Start of the window.
    pub x1: f64,
    /// Friction drop over the window (generalized Bernoulli).
    pub dp12: f64,
    /// Static drop of the section-mean pressures over the window.
    pub dp12_static: f64,
    /// Analytic drop `32 mu U L12 / D^2`.
    pub dp12_analytic: f64,
    /// Darcy friction factor.
    pub f_darcy: f64,
    /// Analytic `64/Re`.
    pub f_darcy_analytic: f64,
    /// Relative error of `f_darcy`.
    pub f_darcy_error: f64,
    /// Largest deviation of the ring-averaged profile at the window's middle from the
    /// parabola, over `u_max = 2U`.
    pub profile_max_error: f64,
    /// Largest deviation of the same profile from the parabola `u_0 (1 - (r/R)^2)` whose ring
    /// values have the section's mean velocity there, over `u_0`: the profile's shape, whatever
    /// the flux.
    pub profile_shape_error: f64,
    /// Mass flux through the window, the volume mean of `rho u` over it, over `rho0 U` (with
    /// the ring lattice's quadrature error; [`PipeReport::mass_flow`] is the exact one).
    pub mass_flux: f64,
    /// Mass flow rate that the pair fluxes carry through the window's sections (the mean over
    /// the planes between its slices), over `rho0 U pi D^2 / 4`: the mass that passes, the
    /// same through every section of a steady flow (`SphAle::mass_flux_through`).
    pub mass_flow: f64,
    /// Relative error of `f_darcy` against `64/Re_q`, `Re_q = Re * mass_flow` the Reynolds
    /// number of the flow rate that passes.
    pub f_darcy_flux_error: f64,
    /// Where the centreline velocity over the section's mean velocity first reaches 99 % of
    /// its value at the window's middle (see the module documentation).
    pub development_length: Option<f64>,
    /// The laminar entrance length of Durst et al. (2005).
    pub development_length_durst: f64,
    /// Centreline velocity at the window's middle.
    pub u_centre: f64,
    /// Whether the wall shear used the nearest wall element's plane.
    pub nearest_wall_plane: bool,
    /// The profile at the window's middle: (r/R, u/U) pairs, one per ring.
    pub profile: Vec<(f64, f64)>,
    /// Along the pipe, one per slice: x, the centreline velocity and the section's mean velocity.
    pub axial: Vec<[f64; 3]>,
    /// The models used, by name.
    pub models: ModelNames,
    /// The acoustic CFL number used.
    pub cfl: f64,
    /// Particle-steps per second of wall time.
    pub particle_steps_per_s: f64,
    /// Monitor history: (t, static dp12, f_D, centreline u at the window's middle).
    #[serde(skip)]
    pub history: Vec<[f64; 4]>,
}

/// What the watch has measured so far: what a checkpoint keeps for a resume.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct Measured {
    steady: SteadyState,
    reached: bool,
    history: Vec<[f64; 4]>,
}

/// The steady-state watch: every `every` steps, the friction monitors of the window.
struct Watch<'a, T: Real, K> {
    every: u64,
    x1: T,
    dx: T,
    m: Measured,
    progress: &'a Progress,
    outputs: Outputs<Tait<T>>,
    /// The window's mass flux from the pair fluxes, as last measured ([`window_flux`]).
    flux: Option<T>,
    kernel: core::marker::PhantomData<K>,
}

/// The window's monitors over the active particles `0..n` with pressures `p` and, where
/// measured, the window's mass flux from the pair fluxes.
fn measure<T: Real>(s: &State<T, 3>, n: usize, dx: T, x1: T, p: &[T], flux: Option<T>) -> Option<PipeFriction<T>> {
    pipe_friction(s, n, dx, T::one(), x1, T::lit(2.0), |i| p[i], flux)
}

/// The mean mass flux `rho u` over the section `pi D^2 / 4` that the pair fluxes of the last
/// evaluation carry through the planes `planes` (`None` before the first evaluation).
fn window_flux<T, K, E, R, L, V, F>(op: &SphAle<T, 3, K, E, R, L, V, F>, x: &[Vector<T, 3>], planes: &[T]) -> Option<T>
where
    T: Real,
    K: Kernel,
    E: Eos<T>,
    R: RiemannSolver<T>,
    L: Limiter,
    V: Viscosity<T, 3>,
    F: Frame,
{
    op.pair_mass_flux(0)?;
    let area = T::lit(core::f64::consts::FRAC_PI_4);
    let total = planes
        .iter()
        .fold(T::zero(), |a, &at| a + op.mass_flux_through(x, 0, at));
    Some(total / (T::from_usize(planes.len().max(1)) * area))
}

impl<T: Real, K: Kernel> Observer<T, 3> for Watch<'_, T, K> {
    fn observe(&mut self, t: T, step: u64, s: &State<T, 3>) -> Flow {
        self.outputs.record::<T, K, 3>(t, step, s);
        if !step.is_multiple_of(self.every) {
            return Flow::Continue;
        }
        let t = t.to_f64_();
        self.progress.set(t);
        // Pressure from the state (the operator's copy is one stage old).
        let n = self.outputs.n_active;
        let p: Vec<T> = (0..n)
            .map(|i| self.outputs.eos.pressure(s.mass[i] / s.vol[i]))
            .collect();
        if let Some(m) = measure(s, n, self.dx, self.x1, &p, self.flux) {
            let (f_d, dp, dp_static, u_c) = (
                m.f_d.to_f64_(),
                m.dp_friction.to_f64_(),
                m.dp_static.to_f64_(),
                m.u_centre.to_f64_(),
            );
            self.progress.message(format!("f_D {f_d:.5}"));
            self.outputs.visual.monitors(
                t,
                step,
                &[
                    ("f_D", f_d),
                    ("dp", dp),
                    ("dp_static", dp_static),
                    ("u_centre_over_U", u_c),
                ],
            );
            self.m.history.push([t, dp_static, f_d, u_c]);
            if self.progress.is_steady(&mut self.m.steady, t, vec![f_d, dp, u_c]) {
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

/// The mean of `1 - (r/R)^2` over the rings of `profile` (radii `r/R`, spacing `dr`), each
/// weighted by its annulus `r -+ dr/2` (the disk of radius `dr/2` for a ring on the axis): the
/// section mean that the ring values of the exact parabola give, `1/2 + dr^2/4` for an even
/// resolution rather than the continuous `1/2`.
pub fn parabola_ring_mean(profile: &[(f64, f64)], dr: f64) -> f64 {
    let weight = |r: f64| if r < 0.25 * dr { 0.25 * dr * dr } else { 2.0 * r * dr };
    let total: f64 = profile.iter().map(|&(r, _)| weight(r)).sum();
    profile.iter().map(|&(r, _)| weight(r) * (1.0 - r * r)).sum::<f64>() / total
}

/// Where `axial` (x, u) first reaches `level`, interpolated linearly; `None` if it never does.
pub fn first_reaching(axial: &[(f64, f64)], level: f64) -> Option<f64> {
    let first = axial.first()?;
    if first.1 >= level {
        return Some(first.0);
    }
    axial.windows(2).find(|w| w[1].1 >= level).map(|w| {
        let ((x0, u0), (x1, u1)) = (w[0], w[1]);
        x0 + (level - u0) / (u1 - u0) * (x1 - x0)
    })
}

impl<T: Real> Case<T, 3> for Pipe {
    const NAME: &'static str = "pipe";
    const FIXED_REASON: &'static str = "the pipe's inlet and outlet need fixed particles: use --frame eulerian";
    type Params = Pipe;
    type Report = PipeReport;
    type Frames = FixedFrame;

    fn run<K, F, R, L, V>(p: &Pipe, models: &Models<R, L, V>, options: &RunOptions) -> Result<PipeReport, CaseError>
    where
        K: Kernel,
        F: Frame,
        R: RiemannSolver<T>,
        L: Limiter,
        V: Viscosity<T, 3>,
    {
        p.validate()?;
        options.validate()?;
        let cfl = p.cfl.unwrap_or_else(|| models.integrator.default_cfl(DEFAULT_CFL));
        crate::models::check_cfl(models.integrator, cfl)?;
        super::recordable::<T>(options)?;
        let lit = T::lit;
        let mu = 1.0 / p.re;
        let eos = Tait::new(T::one(), lit(p.c0_over_u));
        let geometry = PipeGeometry {
            length: lit(p.length),
            diameter: T::one(),
            resolution: p.resolution,
            h_over_dx: lit(p.h_over_dx),
            inlet_velocity: T::one(),
            outlet_pressure: T::zero(),
            inlet_rho0: Some(T::one()),
            periodic: false,
        };
        let mut set = geometry.build::<K>().map_err(|m| CaseError::input("resolution", m))?;
        if p.flux_control > 0.0 {
            let inlet = set.open.zones.remove(0);
            let inlet = inlet
                .with_given_flux_control(lit(p.flux_control))
                .map_err(|m| CaseError::input("flux-control", m))?;
            set.open.zones.insert(0, inlet);
        }
        let n = set.x.len();
        let state = State::from_primitive(
            set.x.clone(),
            set.vol.clone(),
            &vec![T::one(); n],
            &vec![Vector([T::one(), T::zero(), T::zero()]); n],
        );
        let builder = SphAle::builder(eos, set.domain, set.h.clone())
            .kernel(K::default())
            .frame(F::default());
        let config = Config {
            nearest_wall_plane: p.nearest_wall_plane,
            ..models.config(lit(mu))
        };
        let op = models
            .operator(builder, lit(mu))
            .config(config)
            .ghosts(set.n_active)
            .walls(set.walls.clone())
            .build();
        let mut sim = Simulation::new(op, set.open.clone(), state);
        let names = models.names_in::<T, 3, K, F>();
        let info = CaseInfo {
            name: "pipe",
            parameters: p,
            models: &names,
            time_unit: 1.0,
            unit: "D/U",
        };
        let (mut session, resumed) =
            Session::open::<Measured, _, _, _, 3, _, _, _, _, _, _, _>(&mut sim, options, &info)?;
        let cfg = RunConfig {
            cfl: lit(cfl),
            ..RunConfig::until(lit(p.t_max), eos.c0())
        };
        let progress = Progress::new(options.progress, p.t_max, "pipe");
        let x1 = lit(p.measure_at);
        let visual = crate::visual::Recorder::open(options.visual.as_ref(), || {
            let domain: sph_kernel::Domain<f64, 3> = set.domain.cast();
            let dx = set.dx.to_f64_();
            crate::visual::Scene {
                case: format!("pipe (Re = {})", p.re),
                units: "lengths in D (axis along x, inlet at 0), pressure in rho U^2 (outlet 0), speed in U, \
                        vorticity in U/D, time in D/U"
                    .into(),
                n_active: set.n_active,
                radii: vec![0.5 * dx],
                walls: set.walls.cast(),
                normal_length: dx,
                outline: Vec::new(),
                boundary: crate::visual::box_edges(domain.lo.0, domain.hi.0),
                domain,
                h: set.h.iter().map(|h| h.to_f64_()).collect(),
                eos: Tait::new(1.0, p.c0_over_u),
                scales: crate::visual::Scales {
                    // The laminar pressure drop over the pipe, 64/Re (L/D) / 2 in rho U^2.
                    pressure: crate::visual::Range {
                        lo: 0.0,
                        hi: 32.0 / p.re * p.length,
                    },
                    speed: crate::visual::Range { lo: 0.0, hi: 2.0 },
                    // The wall vorticity of the developed flow is 8 U/D.
                    vorticity: crate::visual::Range { lo: 0.0, hi: 8.0 },
                },
                monitors: vec!["f_D", "dp", "dp_static", "u_centre_over_U"],
            }
        })?;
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
            outputs: Outputs::new(options, set.n_active, eos, 1.0, visual).geometry::<T, K, 3>(
                &set.domain,
                &set.h,
                &set.walls,
            ),
            flux: None,
            kernel: core::marker::PhantomData,
        };
        // The planes between the window's slices, where the pair fluxes give the flow rate.
        let ax = geometry.axial_spacing();
        let planes: Vec<T> = (0..=geometry.slices())
            .map(|k| T::from_usize(k) * ax)
            .filter(|&x| x > x1 && x < x1 + lit(2.0))
            .collect();
        if let Some(m) = resumed {
            watch.m = m;
            watch.outputs.resumed_at(sim.step);
        }
        watch.outputs.record::<T, K, 3>(sim.t, sim.step, &sim.state);
        let every = watch.every;
        let run = session.run(
            &mut sim,
            models.integrator,
            &cfg,
            every,
            None,
            &mut watch,
            |sim, watch, ck| {
                // The flow rate that the pair fluxes carry through the window: the friction
                // factor's flux, and what the inlet's flux control holds at rho0 U (every
                // process's pair fluxes, under MPI).
                sim.op.complete_pair_fluxes(&sim.exec);
                watch.flux = window_flux(&sim.op, &sim.state.x, &planes);
                if let (Some(flux), Some(inlet)) = (watch.flux, sim.bc.zones.first_mut()) {
                    inlet.regulate_given(sim.t, flux);
                }
                ck.maybe_write(sim, &watch.m);
                Flow::Continue
            },
        );
        watch.outputs.finish(&sim, &run);
        let stats = session.finish(&sim, run, &watch.m)?;
        let wall = session.wall_time();
        progress.finish();
        let steps = session.steps(sim.step);
        // Final monitors from fresh primitives.
        let mut ds = State::zeros(n);
        let t = sim.t;
        sim.op.rhs(t, &sim.state, &mut sim.bc, &mut ds);
        let prim: &Primitives<T, 3> = &sim.op.prim;
        let flux = window_flux(&sim.op, &sim.state.x, &planes);
        let m = measure(&sim.state, set.n_active, set.dx, x1, &prim.p, flux)
            .ok_or_else(|| CaseError::input("measure-at", "the window's sections hold no particles".into()))?;
        let (f_darcy, dp12, dp12_static) = (m.f_d.to_f64_(), m.dp_friction.to_f64_(), m.dp_static.to_f64_());
        let s = &sim.state;
        let u_axial = |i: usize| s.mom[i][0] / s.mass[i];
        let mid = p.measure_at + 1.0;
        let profile: Vec<(f64, f64)> = ring_profile(&s.x, &s.vol, set.n_active, lit(mid), set.dx, u_axial)
            .into_iter()
            .map(|(r, u)| (2.0 * r.to_f64_(), u.to_f64_()))
            .collect();
        let profile_max_error = profile
            .iter()
            .map(|(r, u)| (u - 2.0 * (1.0 - r * r)).abs() / 2.0)
            .fold(0.0, f64::max);
        let na = set.n_active;
        let u_mean = |x: T| weighted_section_mean(&s.x, &s.vol, na, 0, x, set.dx, u_axial).map(|u| u.to_f64_());
        let u_mid = u_mean(lit(mid)).unwrap_or(f64::NAN);
        let u_peak = u_mid / parabola_ring_mean(&profile, 2.0 / p.resolution as f64);
        let profile_shape_error = profile
            .iter()
            .map(|(r, u)| (u - u_peak * (1.0 - r * r)).abs() / u_peak)
            .fold(0.0, f64::max);
        let axial: Vec<[f64; 3]> = (0..geometry.slices())
            .filter_map(|k| {
                let x = (T::from_usize(k) + lit(0.5)) * ax;
                let ring = ring_profile(&s.x, &s.vol, na, x, set.dx, u_axial);
                Some([x.to_f64_(), centreline(&ring)?.to_f64_(), u_mean(x)?])
            })
            .collect();
        let u_centre = m.u_centre.to_f64_();
        let ratio: Vec<(f64, f64)> = axial.iter().map(|a| (a[0], a[1] / a[2])).collect();
        let mass_flux = region_mean(&s.x, &s.vol, na, 0, x1, x1 + lit(2.0), |i| s.mom[i][0] / s.vol[i])
            .map_or(f64::NAN, |q| q.to_f64_());
        let mass_flow = flux.map_or(f64::NAN, |q| q.to_f64_());
        let f_darcy_analytic = 64.0 / p.re;
        Ok(PipeReport {
            case: "pipe",
            re: p.re,
            resolution: p.resolution,
            particles: set.n_active,
            steps,
            evaluations: stats.evaluations,
            pairs: sim.op.pair_count(),
            wall_time_s: wall,
            stages: crate::stage_times(sim.stage_times.as_ref()),
            t_end: sim.t.to_f64_(),
            steady: watch.m.reached,
            regime: if stats.interrupted {
                "interrupted"
            } else if watch.m.reached {
                "steady"
            } else {
                "unconverged"
            },
            x1: p.measure_at,
            dp12,
            dp12_static,
            dp12_analytic: 32.0 * mu * 2.0,
            f_darcy,
            f_darcy_analytic,
            f_darcy_error: (f_darcy / f_darcy_analytic - 1.0).abs(),
            profile_max_error,
            profile_shape_error,
            mass_flux,
            mass_flow,
            f_darcy_flux_error: (f_darcy * p.re * mass_flow / 64.0 - 1.0).abs(),
            development_length: first_reaching(&ratio, 0.99 * u_centre / u_mid),
            development_length_durst: p.entrance_length(),
            u_centre,
            nearest_wall_plane: p.nearest_wall_plane,
            profile,
            axial,
            models: names,
            cfl,
            particle_steps_per_s: session.rate(n, &stats),
            history: watch.m.history,
        })
    }
}

named_entry_points!(Pipe, PipeReport, 3);

/// The comparison table printed by `sph pipe`: quantity, analytic, ours, error %.
pub fn table(r: &PipeReport) -> String {
    let mut s = format!(
        "Hagen-Poiseuille pipe flow (3D), Re = {}, D/{} ({} fluid particles), window {}D-{}D\n",
        r.re,
        r.resolution,
        r.particles,
        r.x1,
        r.x1 + 2.0
    );
    let m = &r.models;
    s += &format!(
        "models: riemann {}, limiter {}, viscosity {}, integrator {}, kernel {}, {}, nearest wall plane {}\n",
        m.riemann,
        m.limiter,
        m.viscosity,
        m.integrator,
        m.kernel,
        m.real,
        if r.nearest_wall_plane { "on" } else { "off" }
    );
    s += &format!(
        "{:<12} {:>12} {:>12} {:>9}\n",
        "quantity", "analytic", "ours", "error %"
    );
    let row = |name: &str, analytic: f64, ours: f64| {
        format!(
            "{name:<12} {analytic:>12.4e} {ours:>12.4e} {:>9.3}\n",
            100.0 * (ours / analytic - 1.0).abs()
        )
    };
    s += &row("dp12", r.dp12_analytic, r.dp12);
    s += &row("dp12 stat.", r.dp12_analytic, r.dp12_static);
    s += &row("f_D", r.f_darcy_analytic, r.f_darcy);
    s += &row("u_centre/U", 2.0, r.u_centre);
    s += &format!(
        "velocity profile at {}D: largest deviation from 2U (1 - (r/R)^2) {:.3} % of 2U\n",
        r.x1 + 1.0,
        100.0 * r.profile_max_error
    );
    s += &format!(
        "mass flux {:.4} rho0 U (pair fluxes' flow rate {:.4}): f_D against 64/(Re q) {:.3} %, profile shape against the parabola of that flux {:.3} %\n",
        r.mass_flux,
        r.mass_flow,
        100.0 * r.f_darcy_flux_error,
        100.0 * r.profile_shape_error
    );
    s += &match r.development_length {
        Some(l) => format!(
            "development length (u_centre/u_mean at 99 % of its value at {}D): {l:.2}D (Durst et al. 2005: {:.2}D)\n",
            r.x1 + 1.0,
            r.development_length_durst
        ),
        None => "development length: u_centre/u_mean never reaches 99 % of its value at the window\n".into(),
    };
    s += &format!(
        "wall time {:.1} s, {} steps, t = {:.2} D/U ({}), {:.3e} particle-steps/s\n",
        r.wall_time_s,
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

/// Writes `summary.json`, `profile.csv`, `history.csv` (the monitors over time) and
/// `axial.csv` (the centreline velocity along x) into `dir`.
pub fn write_outputs(r: &PipeReport, dir: &std::path::Path) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    let mut h = sph_io::Csv::new(&["t_over_d_u", "dp12_static", "f_d", "u_centre_over_u"]);
    for row in &r.history {
        h.push(row.to_vec());
    }
    h.write(&dir.join("history.csv"))?;
    let mut p = sph_io::Csv::new(&["r_over_r", "u_over_u", "parabola"]);
    for &(r, u) in &r.profile {
        p.push(vec![r, u, 2.0 * (1.0 - r * r)]);
    }
    p.write(&dir.join("profile.csv"))?;
    let mut a = sph_io::Csv::new(&["x_over_d", "u_centre_over_u", "u_mean_over_u", "u_centre_over_u_mean"]);
    for &[x, u, v] in &r.axial {
        a.push(vec![x, u, v, u / v]);
    }
    a.write(&dir.join("axial.csv"))?;
    sph_io::write_atomic(&dir.join("summary.json"), sph_io::to_json(r).as_bytes())
}
