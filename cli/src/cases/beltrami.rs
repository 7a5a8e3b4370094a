//! The 3D Arnold-Beltrami-Childress flow on a periodic unit cube (Re = 100, c0 = 10 U): the
//! decay rate of the kinetic energy against the analytic `2b`, `b = -4 pi^2 / Re`.
//!
//! The exact field, its particle start and the L1 error against it are
//! `sph_boundaries::beltrami`; the run, its report and its table are those of every decaying
//! periodic flow ([`super::decay`]), the 2D Taylor-Green vortex's.

use super::decay::{DecayReport, DecaySettings, DecayingFlow};
use super::{Case, FixedOrAle, RunOptions};
use crate::CaseError;
use serde::{Deserialize, Serialize};
use sph_boundaries::beltrami::BeltramiFlow;
use sph_boundaries::PeriodicBox;
use sph_kernel::{Frame, Kernel, Limiter, Real, RiemannSolver, State, Tait, Viscosity};
use sph_solvers::Models;

/// Parameters of the Beltrami run: the flags of `sph beltrami` and the `[parameters]` of a
/// scene file, with one set of defaults.
#[derive(Clone, Debug, PartialEq, clap::Args, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
#[group(id = "beltrami-parameters")]
pub struct Beltrami {
    /// Particles per side of the cube.
    #[arg(long, default_value_t = 32)]
    pub resolution: usize,
    /// Reynolds number U L / nu, U the amplitude of each mode.
    #[arg(long, default_value_t = 100.0, allow_negative_numbers = true)]
    pub re: f64,
    /// Sound speed over the velocity amplitude.
    #[arg(long, default_value_t = 10.0, allow_negative_numbers = true)]
    pub c0_over_u: f64,
    /// Smoothing length over particle spacing.
    #[arg(long, default_value_t = 1.5, allow_negative_numbers = true)]
    pub h_over_dx: f64,
    /// Acoustic CFL number [default: 0.5; at most 0.2 with --integrator ab3].
    #[arg(long, allow_negative_numbers = true)]
    pub cfl: Option<f64>,
    /// Run length in velocity e-folding times 1/|b|.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub efoldings: f64,
}

/// The CFL number without `--cfl` (with SSP-RK3; see [`sph_solvers::Scheme::default_cfl`]).
pub const DEFAULT_CFL: f64 = 0.5;

impl Default for Beltrami {
    fn default() -> Self {
        crate::defaults()
    }
}

impl Beltrami {
    /// The options the case leaves unused, as `(flag, why)` (see [`crate::cases::cylinder::Cylinder::unused`]).
    pub fn unused(&self) -> Vec<(&'static str, &'static str)> {
        vec![("wall-consistency", "the periodic cube has no walls")]
    }

    /// Checks the parameters, naming the first bad one.
    pub fn validate(&self) -> Result<(), CaseError> {
        super::decay::validate(
            3,
            "cube",
            self.resolution,
            [self.re, self.c0_over_u, self.efoldings, self.h_over_dx],
            self.cfl,
        )
    }
}

impl DecayingFlow<3> for BeltramiFlow {
    const TITLE: &'static str = "Arnold-Beltrami-Childress flow";
    fn u0(&self) -> f64 {
        self.u0
    }
    fn rho0(&self) -> f64 {
        self.rho0
    }
    fn length(&self) -> f64 {
        self.length
    }
    fn mu(&self) -> f64 {
        BeltramiFlow::mu(self)
    }
    fn decay_rate(&self) -> f64 {
        BeltramiFlow::decay_rate(self)
    }
    fn start<T: Real>(&self, lattice: &PeriodicBox<T, 3>, eos: &Tait<T>) -> State<T, 3> {
        self.state(lattice, eos)
    }
    fn l1_error<T: Real>(&self, s: &State<T, 3>, t: f64) -> f64 {
        self.velocity_l1_error(s, t)
    }
}

impl<T: Real> Case<T, 3> for Beltrami {
    const NAME: &'static str = "beltrami";
    type Params = Beltrami;
    type Report = DecayReport;
    type Frames = FixedOrAle;
    const FIXED_REASON: &'static str =
        "the Lagrangian frame clumps the particles of a vortical flow (the book's Frames chapter): use --frame eulerian or ale";

    fn run<K, F, R, L, V>(
        p: &Beltrami,
        models: &Models<R, L, V>,
        options: &RunOptions,
    ) -> Result<DecayReport, CaseError>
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
        let settings = DecaySettings {
            case: "beltrami",
            resolution: p.resolution,
            re: p.re,
            c0_over_u: p.c0_over_u,
            h_over_dx: p.h_over_dx,
            cfl,
            efoldings: p.efoldings,
        };
        let flow = BeltramiFlow::unit(p.re);
        // Each of the three modes has amplitude u0: speeds up to about 2.5 u0, and the vorticity
        // is k v with k = 2 pi / L.
        let k = 2.0 * core::f64::consts::PI / flow.length;
        let scales = crate::visual::Scales {
            pressure: crate::visual::Range { lo: -1.5, hi: 1.5 },
            speed: crate::visual::Range { lo: 0.0, hi: 2.5 },
            vorticity: crate::visual::Range { lo: 0.0, hi: 2.5 * k },
        };
        super::decay::run::<T, 3, K, F, R, L, V, _, _>(&flow, &settings, p, models, options, scales)
    }
}

pub use super::decay::{table, write_outputs};

named_entry_points!(Beltrami, DecayReport, 3);
