//! Runtime model choice: the one place where names picked on the command line become types.
//!
//! [`dispatch`] is a single `match` over the choices that calls a case's generic, monomorphised
//! `run`; nothing evaluated per particle pair is dynamically dispatched.

use clap::ValueEnum;
use serde::{Deserialize, Serialize};
use sph_kernel::{
    Acoustic, Eulerian, Exact, FaceGradient, FirstOrder, Frame, Lagrangian, Limiter, LowDissipation, Minmod, Morris,
    RiemannSolver, VanLeer, Viscosity, WendlandC4,
};
use sph_solvers::{Ab3, Heun, Integrator, Rk4, SspRk3};

/// Riemann solver choice.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RiemannChoice {
    /// Linearised acoustic solver (the paper's).
    Acoustic,
    /// Zhang, Hu & Adams (2017) low-dissipation solver.
    LowDissipation,
    /// Exact barotropic solver.
    Exact,
}

/// Limiter choice.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LimiterChoice {
    /// No reconstruction.
    FirstOrder,
    /// Minmod.
    Minmod,
    /// Van Leer.
    VanLeer,
}

/// Viscosity choice.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ViscosityChoice {
    /// Morris et al. (1997), the paper's.
    Morris,
    /// Face-gradient Newtonian stress.
    FaceGradient,
}

/// Frame choice.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FrameChoice {
    /// Fixed particles.
    Eulerian,
    /// Particles move with the flow.
    Lagrangian,
}

/// Integrator choice.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum IntegratorChoice {
    /// Heun (SSP-RK2).
    Heun,
    /// SSP-RK3.
    SspRk3,
    /// Classical RK4.
    Rk4,
    /// Third-order Adams-Bashforth: one evaluation per step, at a smaller stable step.
    Ab3,
}

/// The model set of a run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, clap::Args)]
pub struct Models {
    /// Riemann solver.
    #[arg(long, value_enum, default_value_t = RiemannChoice::LowDissipation)]
    pub riemann: RiemannChoice,
    /// MUSCL slope limiter.
    #[arg(long, value_enum, default_value_t = LimiterChoice::VanLeer)]
    pub limiter: LimiterChoice,
    /// Viscous model.
    #[arg(long, value_enum, default_value_t = ViscosityChoice::FaceGradient)]
    pub viscosity: ViscosityChoice,
    /// Reference frame.
    #[arg(long, value_enum, default_value_t = FrameChoice::Eulerian)]
    pub frame: FrameChoice,
    /// Time integrator.
    #[arg(long, value_enum, default_value_t = IntegratorChoice::SspRk3)]
    pub integrator: IntegratorChoice,
    /// Renormalise kernel gradients with (B_i + B_j)/2.
    #[arg(long, default_value_t = true, action = clap::ArgAction::Set)]
    pub kernel_correction: bool,
    /// Correct wall weights for zero-order consistency next to walls.
    #[arg(long, default_value_t = true, action = clap::ArgAction::Set)]
    pub wall_consistency: bool,
}

impl Default for Models {
    fn default() -> Self {
        Models {
            riemann: RiemannChoice::LowDissipation,
            limiter: LimiterChoice::VanLeer,
            viscosity: ViscosityChoice::FaceGradient,
            frame: FrameChoice::Eulerian,
            integrator: IntegratorChoice::SspRk3,
            kernel_correction: true,
            wall_consistency: true,
        }
    }
}

impl IntegratorChoice {
    /// The CFL number a case uses with this integrator when none is given: the case's own
    /// default, or less for the two schemes whose measured limits lie below it (`sph stress`:
    /// Heun 0.73 in the channel with the default solver, AB3 0.21 to 0.31): at most 0.6 for
    /// Heun and 0.2 for AB3.
    pub fn default_cfl(self, case_default: f64) -> f64 {
        match self {
            IntegratorChoice::Heun => case_default.min(0.6),
            IntegratorChoice::Ab3 => case_default.min(0.2),
            _ => case_default,
        }
    }

    /// The largest acoustic CFL number accepted with this integrator: [`crate::MAX_CFL`] for the
    /// Runge-Kutta schemes; 0.4 for AB3, whose stability region is about a quarter the size of
    /// SSP-RK3's (`sph stress` finds 0.28 against 0.98 on the periodic lattice with the default
    /// models).
    pub fn max_cfl(self) -> f64 {
        match self {
            IntegratorChoice::Ab3 => 0.4,
            _ => crate::MAX_CFL,
        }
    }
}

impl Models {
    /// Checks the acoustic CFL number against the integrator's accepted range.
    pub fn check_cfl(&self, cfl: f64) -> Result<(), crate::CaseError> {
        let hi = self.integrator.max_cfl();
        if cfl > hi {
            return Err(crate::CaseError::input(
                "cfl",
                format!(
                    "{cfl} is above {hi}, the largest accepted with --integrator {} (AB3 is stable \
                     to 0.21 to 0.31 with the default models; without --cfl it runs at 0.2)",
                    self.integrator
                        .to_possible_value()
                        .map_or("?".into(), |v| v.get_name().to_string())
                ),
            ));
        }
        Ok(())
    }

    /// The operator settings of this model set for dynamic viscosity `mu`.
    pub fn config(&self, mu: f64) -> sph_kernel::Config<f64, 2> {
        sph_kernel::Config {
            mu,
            kernel_correction: self.kernel_correction,
            wall_consistency: self.wall_consistency,
            ..sph_kernel::Config::default()
        }
    }
}

/// A case that can run with any model set (2D, f64, Wendland C4).
pub trait Case {
    /// What the case returns.
    type Output;
    /// Runs the case with the given model types.
    fn run<R, L, V, F, I>(
        self,
        models: &Models,
        riemann: R,
        limiter: L,
        viscosity: V,
        frame: F,
        integrator: I,
    ) -> Self::Output
    where
        R: RiemannSolver<f64>,
        L: Limiter,
        V: Viscosity<f64, 2>,
        F: Frame,
        I: Integrator<f64>;
}

/// The kernel every CLI case uses (the paper's).
pub type CaseKernel = WendlandC4;

/// Turns the runtime choice into types and runs the case: the one `match` of the program.
pub fn dispatch<C: Case>(m: &Models, case: C) -> C::Output {
    macro_rules! integrator {
        ($r:expr, $l:expr, $v:expr, $f:expr) => {
            match m.integrator {
                IntegratorChoice::Heun => case.run(m, $r, $l, $v, $f, Heun),
                IntegratorChoice::SspRk3 => case.run(m, $r, $l, $v, $f, SspRk3),
                IntegratorChoice::Rk4 => case.run(m, $r, $l, $v, $f, Rk4),
                IntegratorChoice::Ab3 => case.run(m, $r, $l, $v, $f, Ab3),
            }
        };
    }
    macro_rules! frame {
        ($r:expr, $l:expr, $v:expr) => {
            match m.frame {
                FrameChoice::Eulerian => integrator!($r, $l, $v, Eulerian),
                FrameChoice::Lagrangian => integrator!($r, $l, $v, Lagrangian),
            }
        };
    }
    macro_rules! viscosity {
        ($r:expr, $l:expr) => {
            match m.viscosity {
                ViscosityChoice::Morris => frame!($r, $l, Morris),
                ViscosityChoice::FaceGradient => frame!($r, $l, FaceGradient),
            }
        };
    }
    macro_rules! limiter {
        ($r:expr) => {
            match m.limiter {
                LimiterChoice::FirstOrder => viscosity!($r, FirstOrder),
                LimiterChoice::Minmod => viscosity!($r, Minmod),
                LimiterChoice::VanLeer => viscosity!($r, VanLeer),
            }
        };
    }
    match m.riemann {
        RiemannChoice::Acoustic => limiter!(Acoustic),
        RiemannChoice::LowDissipation => limiter!(LowDissipation),
        RiemannChoice::Exact => limiter!(Exact::default()),
    }
}
