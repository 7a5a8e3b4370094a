//! The 2D Taylor-Green vortex on a periodic unit box (Re = 100, c0 = 10 U): the decay rate of
//! the kinetic energy against the analytic `2b`, `b = -8 pi^2 / Re`.
//!
//! `u = -U e^{bt} cos 2 pi x sin 2 pi y`, `v = U e^{bt} sin 2 pi x cos 2 pi y`,
//! `p = -rho U^2 e^{2bt} (cos 4 pi x + cos 4 pi y) / 4`: the analytic flow, its particle start
//! and the L1 error against it are `sph_boundaries::taylor_green`.

use super::decay::{DecayReport, DecaySettings, DecayingFlow};
use super::{AnyFrame, Case, RunOptions};
use crate::CaseError;
use serde::{Deserialize, Serialize};
use sph_boundaries::taylor_green::{Start, TaylorGreenFlow};
use sph_boundaries::PeriodicBox;
use sph_kernel::{Frame, Kernel, Limiter, Real, RiemannSolver, State, Tait, Viscosity};
use sph_solvers::Models;
use std::f64::consts::PI;

/// Parameters of the Taylor-Green run: the flags of `sph taylor-green` and the `[parameters]`
/// of a scene file, with one set of defaults.
#[derive(Clone, Debug, PartialEq, clap::Args, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
// The group has its own id: the subcommand variant of the same name already takes the
// struct's name as its group, which clap's debug assertions refuse.
#[group(id = "taylor-green-parameters")]
pub struct TaylorGreen {
    /// Particles per side.
    #[arg(long, default_value_t = 64)]
    pub resolution: usize,
    /// Reynolds number U L / nu.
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

impl Default for TaylorGreen {
    fn default() -> Self {
        crate::defaults()
    }
}

impl TaylorGreen {
    /// The options the case leaves unused, as `(flag, why)` (see [`crate::cases::cylinder::Cylinder::unused`]).
    pub fn unused(&self) -> Vec<(&'static str, &'static str)> {
        vec![("wall-consistency", "the periodic box has no walls")]
    }

    /// Checks the parameters, naming the first bad one.
    pub fn validate(&self) -> Result<(), CaseError> {
        super::decay::validate(
            2,
            "box",
            self.resolution,
            [self.re, self.c0_over_u, self.efoldings, self.h_over_dx],
            self.cfl,
        )
    }
}

/// What the run measured (the report of every decaying periodic flow).
pub type TaylorGreenReport = DecayReport;

impl DecayingFlow<2> for TaylorGreenFlow {
    const TITLE: &'static str = "Taylor-Green vortex";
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
        TaylorGreenFlow::mu(self)
    }
    fn decay_rate(&self) -> f64 {
        TaylorGreenFlow::decay_rate(self)
    }
    fn start<T: Real>(&self, lattice: &PeriodicBox<T, 2>, eos: &Tait<T>) -> State<T, 2> {
        self.particles(lattice, eos, &Start::default()).state()
    }
    fn l1_error<T: Real>(&self, s: &State<T, 2>, t: f64) -> f64 {
        self.velocity_l1_error(s, t)
    }
}

impl<T: Real> Case<T> for TaylorGreen {
    const NAME: &'static str = "taylor-green";
    type Params = TaylorGreen;
    type Report = TaylorGreenReport;
    type Frames = AnyFrame;

    fn run<K, F, R, L, V>(
        p: &TaylorGreen,
        models: &Models<R, L, V>,
        options: &RunOptions,
    ) -> Result<TaylorGreenReport, CaseError>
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
        let flow = TaylorGreenFlow::unit(p.re);
        let settings = DecaySettings {
            case: "taylor-green",
            resolution: p.resolution,
            re: p.re,
            c0_over_u: p.c0_over_u,
            h_over_dx: p.h_over_dx,
            cfl,
            efoldings: p.efoldings,
        };
        let scales = crate::visual::Scales {
            pressure: crate::visual::Range { lo: -0.5, hi: 0.5 },
            speed: crate::visual::Range { lo: 0.0, hi: 1.0 },
            vorticity: crate::visual::Range {
                lo: -4.0 * PI,
                hi: 4.0 * PI,
            },
        };
        super::decay::run::<T, 2, K, F, R, L, V, _, _>(&flow, &settings, p, models, options, scales)
    }
}

pub use super::decay::{table, write_outputs};

named_entry_points!(TaylorGreen, TaylorGreenReport);
