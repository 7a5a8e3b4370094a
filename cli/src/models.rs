//! The model registry: the one table where names picked on the command line or in a scene
//! file become types.
//!
//! [`dispatch`] matches the frames the case accepts and calls the case's generic,
//! monomorphised `run` once per frame. The Riemann solver, the limiter and the viscous model
//! are run-time values ([`AnyRiemann`], [`AnyLimiter`], [`AnyViscosity`]), and so is the
//! integrator ([`sph_solvers::Scheme`]), so none of them multiplies the instantiations: each
//! case is compiled once per frame, not 18 times. The operator matches on each once per block
//! of pairs and then runs the chosen type's own code, so the results are bit for bit those of
//! the types; what the matches cost is in the book's Performance chapter.

use crate::cases::{Case, FrameJob, FrameSet, RunOptions};
use crate::CaseError;
use clap::ValueEnum;
use serde::{Deserialize, Serialize};
use sph_kernel::{AnyLimiter, AnyRiemann, AnyViscosity, Exact, Frame, Limiter, RiemannSolver, Viscosity, WendlandC4};
use sph_solvers::{Models, Scheme};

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
    /// The gradient slope unlimited: second order, not TVD; for smooth flows only.
    Unlimited,
}

impl RiemannChoice {
    /// The solver this choice names, as a run-time value.
    pub fn model(self) -> AnyRiemann {
        match self {
            RiemannChoice::Acoustic => AnyRiemann::Acoustic,
            RiemannChoice::LowDissipation => AnyRiemann::LowDissipation,
            RiemannChoice::Exact => AnyRiemann::Exact(Exact::default()),
        }
    }
}

impl LimiterChoice {
    /// The limiter this choice names, as a run-time value.
    pub fn model(self) -> AnyLimiter {
        match self {
            LimiterChoice::FirstOrder => AnyLimiter::FirstOrder,
            LimiterChoice::Minmod => AnyLimiter::Minmod,
            LimiterChoice::VanLeer => AnyLimiter::VanLeer,
            LimiterChoice::Unlimited => AnyLimiter::Unlimited,
        }
    }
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

impl ViscosityChoice {
    /// The viscous model this choice names, as a run-time value.
    pub fn model(self) -> AnyViscosity {
        match self {
            ViscosityChoice::Morris => AnyViscosity::Morris,
            ViscosityChoice::FaceGradient => AnyViscosity::FaceGradient,
        }
    }
}

/// Frame choice.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FrameChoice {
    /// Fixed particles.
    Eulerian,
    /// Particles move with the flow.
    Lagrangian,
    /// Particles move with the flow plus a shifting velocity that keeps them evenly spread.
    Ale,
    /// Particles, ghosts and walls carried together by a towed body's translation (`sph
    /// towed`): the Eulerian frame of an observer riding with the body.
    Carried,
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

impl IntegratorChoice {
    /// The scheme this choice names.
    pub fn scheme(self) -> Scheme {
        match self {
            IntegratorChoice::Heun => Scheme::Heun,
            IntegratorChoice::SspRk3 => Scheme::SspRk3,
            IntegratorChoice::Rk4 => Scheme::Rk4,
            IntegratorChoice::Ab3 => Scheme::Ab3,
        }
    }

    /// The CFL number a case uses with this integrator when none is given
    /// ([`Scheme::default_cfl`]).
    pub fn default_cfl(self, case_default: f64) -> f64 {
        self.scheme().default_cfl(case_default)
    }

    /// The largest acoustic CFL number accepted with this integrator ([`Scheme::max_cfl`]).
    pub fn max_cfl(self) -> f64 {
        self.scheme().max_cfl()
    }
}

/// How the ALE frame's volume equation takes a wall ([`sph_kernel::WallSweep`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WallSweepChoice {
    /// The corrected wall area whole (the default of the cases with fixed walls).
    Area,
    /// Its normal part only (the default of the cases whose bodies move through the fluid).
    Normal,
}

/// The ALE frame's settings ([`sph_kernel::Ale`]), as the command line and `[models.ale]` give
/// them; used only with `--frame ale`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, clap::Args)]
#[serde(default, deny_unknown_fields)]
pub struct AleChoice {
    /// ALE: shifting coefficient, in units of h U.
    #[arg(long, default_value_t = 4.0, allow_negative_numbers = true)]
    pub shift_coefficient: f64,
    /// ALE: volume exchange coefficient kappa.
    #[arg(long, default_value_t = 0.2, allow_negative_numbers = true)]
    pub shift_exchange: f64,
    /// ALE: Lind et al.'s tensile coefficient of the shift.
    #[arg(long, default_value_t = 0.2, allow_negative_numbers = true)]
    pub shift_tensile: f64,
    /// ALE: distance from a wall, in support radii, within which particles stay with it.
    #[arg(long, default_value_t = 0.25, allow_negative_numbers = true)]
    pub band_fixed: f64,
    /// ALE: distance, in support radii, from which particles follow the flow fully (at most 1).
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub band_blend: f64,
    /// ALE: distance from a moving body's wall, in support radii, within which particles
    /// travel with the body [default: --band-fixed].
    #[arg(long, allow_negative_numbers = true)]
    pub body_band_fixed: Option<f64>,
    /// ALE: conjugate-gradient iterations per evaluation of the tracked area closure (0: off).
    #[arg(long, default_value_t = 0)]
    pub closure_iterations: usize,
    /// ALE: the volume equation's wall part [default: area; normal where bodies move].
    #[arg(long, value_enum)]
    pub wall_sweep: Option<WallSweepChoice>,
}

impl Default for AleChoice {
    fn default() -> Self {
        crate::defaults()
    }
}

impl AleChoice {
    /// The kernel's ALE frame with these settings, the wall sweep `sweep` unless they name
    /// one (each case has its default: [`crate::cases::Case::WALL_SWEEP`]).
    pub fn frame(&self, sweep: sph_kernel::WallSweep) -> sph_kernel::Ale {
        let mut a = sph_kernel::Ale::default();
        a.shifting.coefficient = self.shift_coefficient;
        a.shifting.exchange = self.shift_exchange;
        a.shifting.tensile = self.shift_tensile;
        if let Some(band) = a.wall_band.as_mut() {
            band.fixed = self.band_fixed;
            band.blend = self.band_blend;
            a.body_band = self
                .body_band_fixed
                .map(|fixed| sph_kernel::WallBand { fixed, ..*band });
        }
        a.closure = match self.closure_iterations {
            0 => sph_kernel::AreaClosure::Off,
            iterations => sph_kernel::AreaClosure::Tracked { iterations },
        };
        a.wall_sweep = match self.wall_sweep {
            None => sweep,
            Some(WallSweepChoice::Area) => sph_kernel::WallSweep::Area,
            Some(WallSweepChoice::Normal) => sph_kernel::WallSweep::Normal,
        };
        a
    }

    /// Checks the settings against the frame, naming the first bad one: each in its range,
    /// and none changed from its default outside the ALE frame.
    pub fn validate(&self, frame: FrameChoice) -> Result<(), CaseError> {
        if frame != FrameChoice::Ale && *self != AleChoice::default() {
            let d = AleChoice::default();
            let name = [
                ("shift-coefficient", self.shift_coefficient != d.shift_coefficient),
                ("shift-exchange", self.shift_exchange != d.shift_exchange),
                ("shift-tensile", self.shift_tensile != d.shift_tensile),
                ("band-fixed", self.band_fixed != d.band_fixed),
                ("band-blend", self.band_blend != d.band_blend),
                ("body-band-fixed", self.body_band_fixed != d.body_band_fixed),
                ("closure-iterations", self.closure_iterations != d.closure_iterations),
                ("wall-sweep", self.wall_sweep != d.wall_sweep),
            ]
            .into_iter()
            .find(|(_, changed)| *changed)
            .map_or("frame", |(n, _)| n);
            return Err(CaseError::input(
                name,
                "is a setting of the ALE frame, not used here: add --frame ale or leave it at its default".into(),
            ));
        }
        crate::range("shift-coefficient", self.shift_coefficient, 0.5, 100.0)?;
        crate::range("shift-exchange", self.shift_exchange, 0.0, 10.0)?;
        crate::range("shift-tensile", self.shift_tensile, 0.0, 10.0)?;
        crate::range("band-fixed", self.band_fixed, 0.0, 1.0)?;
        crate::range("band-blend", self.band_blend, 0.0, 1.0)?;
        if let Some(fixed) = self.body_band_fixed {
            crate::range("body-band-fixed", fixed, 0.0, 1.0)?;
            if self.band_blend < fixed {
                return Err(CaseError::input(
                    "body-band-fixed",
                    format!("{fixed} is above --band-blend {}", self.band_blend),
                ));
            }
        }
        if self.band_blend < self.band_fixed {
            return Err(CaseError::input(
                "band-blend",
                format!("{} is below --band-fixed {}", self.band_blend, self.band_fixed),
            ));
        }
        if self.closure_iterations > 1000 {
            return Err(CaseError::input(
                "closure-iterations",
                format!("{} is above 1000 per evaluation", self.closure_iterations),
            ));
        }
        Ok(())
    }
}

/// The model set of a run by name, as the command line and scene files (`[models]`) give it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, clap::Args)]
#[serde(default, deny_unknown_fields)]
pub struct ModelChoice {
    /// Riemann solver.
    #[arg(long, value_enum, default_value_t = RiemannChoice::LowDissipation)]
    pub riemann: RiemannChoice,
    /// MUSCL slope limiter.
    #[arg(long, value_enum, default_value_t = LimiterChoice::VanLeer)]
    pub limiter: LimiterChoice,
    /// Viscous model.
    #[arg(long, value_enum, default_value_t = ViscosityChoice::FaceGradient)]
    pub viscosity: ViscosityChoice,
    /// Reference frame [default: eulerian; ale for the cases whose bodies move].
    #[arg(long, value_enum)]
    pub frame: Option<FrameChoice>,
    /// Time integrator.
    #[arg(long, value_enum, default_value_t = IntegratorChoice::SspRk3)]
    pub integrator: IntegratorChoice,
    /// Renormalise kernel gradients with (B_i + B_j)/2.
    #[arg(long, default_value_t = true, action = clap::ArgAction::Set)]
    pub kernel_correction: bool,
    /// Correct wall weights for zero-order consistency next to walls.
    #[arg(long, default_value_t = true, action = clap::ArgAction::Set)]
    pub wall_consistency: bool,
    /// The interface's velocity across each pair axis as the mean of the two sides instead of
    /// the upwind side: no damping of the shear but the viscosity's, for resolved laminar flows
    /// (see the book's Choosing models chapter).
    #[arg(long, default_value_t = false, action = clap::ArgAction::Set)]
    pub central_tangential: bool,
    /// Share each particle's corrected wall areas among its wall elements so that a uniform
    /// pressure also puts on every element the force of its own area: a body's pressure force
    /// is then the surface integral of its wall pressures (see the book's Choosing models
    /// chapter).
    #[arg(long, default_value_t = false, action = clap::ArgAction::Set)]
    pub wall_sharing: bool,
    /// Let the walls' acoustic response act only on the part of each wall area that points out
    /// of the fluid, so that it never pulls a particle towards a wall (see the book's Choosing
    /// models chapter).
    #[arg(long, default_value_t = false, action = clap::ArgAction::Set)]
    pub dissipative_walls: bool,
    /// The ALE frame's settings (`[models.ale]` in a scene file).
    #[command(flatten)]
    pub ale: AleChoice,
}

impl Default for ModelChoice {
    fn default() -> Self {
        crate::defaults()
    }
}

impl ModelChoice {
    /// Checks the acoustic CFL number against the integrator's accepted range.
    pub fn check_cfl(&self, cfl: f64) -> Result<(), CaseError> {
        check_cfl(self.integrator.scheme(), cfl)
    }

    /// The typed model set with the given model values and this choice's settings, the ALE
    /// frame's wall sweep `sweep` unless the choice names one.
    fn models<R, L, V>(&self, riemann: R, limiter: L, viscosity: V, sweep: sph_kernel::WallSweep) -> Models<R, L, V> {
        Models {
            riemann,
            limiter,
            viscosity,
            integrator: self.integrator.scheme(),
            kernel_correction: self.kernel_correction,
            wall_consistency: self.wall_consistency,
            central_tangential: self.central_tangential,
            wall_sharing: self.wall_sharing,
            dissipative_walls: self.dissipative_walls,
            ale: self.ale.frame(sweep),
        }
    }
}

/// Checks an acoustic CFL number against the range `scheme` accepts.
pub fn check_cfl(scheme: Scheme, cfl: f64) -> Result<(), CaseError> {
    let hi = scheme.max_cfl();
    if cfl > hi {
        return Err(CaseError::input(
            "cfl",
            format!(
                "{cfl} is above {hi}, the largest accepted with --integrator {} (the largest CFL number at \
                 which it was measured stable, rounded up; see the book's Stability chapter)",
                scheme.name()
            ),
        ));
    }
    Ok(())
}

/// The kernel every command-line case uses (the paper's).
pub type CaseKernel = WendlandC4;

/// The last step of [`dispatch`]: the model types known, the frame still to pick.
struct Job<'a, C: Case<f64, D>, R, L, V, const D: usize> {
    params: &'a C::Params,
    models: Models<R, L, V>,
    options: &'a RunOptions,
}

impl<C, R, L, V, const D: usize> FrameJob for Job<'_, C, R, L, V, D>
where
    C: Case<f64, D>,
    R: RiemannSolver<f64>,
    L: Limiter,
    V: Viscosity<f64, D>,
{
    type Output = C::Report;
    fn with<F: Frame>(self) -> Result<C::Report, CaseError> {
        C::run::<CaseKernel, F, R, L, V>(self.params, &self.models, self.options)
    }
}

/// Turns the choice into types and runs case `C` (in `f64`, with the paper's kernel, in
/// dimension `D`): the one
/// `match` of the program. A frame the case does not accept is refused, not instantiated.
pub fn dispatch<C: Case<f64, D>, const D: usize>(
    params: &C::Params,
    m: &ModelChoice,
    options: &RunOptions,
) -> Result<C::Report, CaseError> {
    let frame = m.frame.unwrap_or(C::DEFAULT_FRAME);
    m.ale.validate(frame)?;
    if m.wall_sharing && !m.wall_consistency {
        return Err(CaseError::input(
            "wall-sharing",
            "shares the wall-consistency correction among the elements: it needs --wall-consistency true".into(),
        ));
    }
    <C::Frames as FrameSet>::pick(
        frame,
        C::FIXED_REASON,
        Job::<C, _, _, _, D> {
            params,
            models: m.models(m.riemann.model(), m.limiter.model(), m.viscosity.model(), C::WALL_SWEEP),
            options,
        },
    )
}
