//! The cases the `sph` binary runs. Each is one implementation of [`Case`], generic over the
//! kernel, the frame and the models (and, where it says so, the float type), so a user crate
//! runs it with its own model types through [`run_case`]; the command line picks the types by
//! name through [`crate::models::dispatch`].

/// A case's two entry points by model names, `run` (no outputs) and `run_with`: plain
/// functions, so that the model registry is instantiated for the case once, in this crate (a
/// generic call from another crate would instantiate every model set again).
macro_rules! named_entry_points {
    ($case:ident, $report:ident) => {
        named_entry_points!($case, $report, 2);
    };
    ($case:ident, $report:ident, $dim:literal) => {
        /// Runs the case with the models `choice` names and no outputs.
        pub fn run(case: &$case, choice: &$crate::models::ModelChoice) -> Result<$report, $crate::CaseError> {
            run_with(case, choice, &$crate::cases::RunOptions::quiet())
        }

        /// Runs the case with the models `choice` names and `options`, as the binary does.
        pub fn run_with(
            case: &$case,
            choice: &$crate::models::ModelChoice,
            options: &$crate::cases::RunOptions,
        ) -> Result<$report, $crate::CaseError> {
            $crate::models::dispatch::<$case, $dim>(case, choice, options)
        }
    };
}

pub mod beltrami;
pub mod cavity;
pub mod cylinder;
pub mod decay;
pub mod erosion;
pub mod oscillating;
pub mod pipe;
pub mod poiseuille;
pub mod settling;
pub mod sphere;
pub mod taylor_green;
pub mod towed;

use crate::CaseError;
pub use sph_io::run::{outputs, resume, RunOptions};
use sph_kernel::{
    Ale, Carried, Eulerian, Frame, Kernel, Lagrangian, Limiter, Real, RiemannSolver, Viscosity, WallSweep,
};
use sph_solvers::Models;

/// One case: its parameters, its report, the frames it accepts and how it runs.
///
/// `T` is the float type the case runs in; a case generic over it implements `Case<T>` for
/// every [`Real`], one that is not implements `Case<f64>`. `D` is the case's dimension (2 unless
/// it says otherwise): the kernel, the models and the run driver are the same for every `D`.
pub trait Case<T: Real = f64, const D: usize = 2> {
    /// The case's name, as the command line and the reports spell it.
    const NAME: &'static str;
    /// Its parameters.
    type Params;
    /// What a run reports.
    type Report;
    /// The frames it accepts: [`FixedFrame`], [`FixedOrAle`] or [`AnyFrame`].
    type Frames: FrameSet;
    /// Why a frame outside [`Case::Frames`] is refused.
    const FIXED_REASON: &'static str = "this case needs fixed particles: use --frame eulerian";
    /// The frame without `--frame`.
    const DEFAULT_FRAME: crate::models::FrameChoice = crate::models::FrameChoice::Eulerian;
    /// The ALE frame's wall sweep without `--wall-sweep`: [`WallSweep::Area`] next to fixed
    /// walls, [`WallSweep::Normal`] where bodies move through the fluid (the book's Moving
    /// bodies chapter).
    const WALL_SWEEP: WallSweep = WallSweep::Area;
    /// Runs the case with kernel `K`, frame `F` and the model set `models`.
    fn run<K, F, R, L, V>(
        params: &Self::Params,
        models: &Models<R, L, V>,
        options: &RunOptions,
    ) -> Result<Self::Report, CaseError>
    where
        K: Kernel,
        F: Frame,
        R: RiemannSolver<T>,
        L: Limiter,
        V: Viscosity<T, D>;
}

/// Runs case `C` in float type `T` with kernel `K`, frame `F` and the given model types: the
/// entry point of a user crate with models of its own.
///
/// ```
/// use cli::cases::{run_case, poiseuille::Poiseuille, RunOptions};
/// use sph_kernel::{Eulerian, WendlandC4};
/// use sph_solvers::Models;
/// // The paper's channel at H/10 with the recommended models (a few seconds); a model of your
/// // own goes in with a setter, e.g. `Models::recommended().riemann(MySolver)`.
/// let params = Poiseuille { resolution: 10, ..Poiseuille::default() };
/// let r = run_case::<Poiseuille, f64, WendlandC4, Eulerian, _, _, _>(&params, &Models::recommended(), &RunOptions::quiet())
///     .unwrap();
/// assert_eq!((r.models.riemann, r.models.kernel), ("low-dissipation", "wendland-c4"));
/// assert!(r.f_d_error < 0.03, "{}", r.f_d_error);
/// ```
pub fn run_case<C, T, K, F, R, L, V>(
    params: &C::Params,
    models: &Models<R, L, V>,
    options: &RunOptions,
) -> Result<C::Report, CaseError>
where
    C: Case<T>,
    T: Real,
    K: Kernel,
    F: Frame,
    R: RiemannSolver<T>,
    L: Limiter,
    V: Viscosity<T, 2>,
{
    run_case_in::<C, T, K, F, R, L, V, 2>(params, models, options)
}

/// [`run_case`] for a case of any dimension `D` (a 3D case: `D = 3`).
///
/// ```no_run
/// use cli::cases::{run_case_in, beltrami::Beltrami, RunOptions};
/// use sph_kernel::{Ale, WendlandC4};
/// use sph_solvers::Models;
/// let params = Beltrami { resolution: 16, ..Beltrami::default() };
/// let r = run_case_in::<Beltrami, f64, WendlandC4, Ale, _, _, _, 3>(&params, &Models::recommended(), &RunOptions::quiet())
///     .unwrap();
/// assert!(r.decay_rate_error < 0.02);
/// ```
pub fn run_case_in<C, T, K, F, R, L, V, const D: usize>(
    params: &C::Params,
    models: &Models<R, L, V>,
    options: &RunOptions,
) -> Result<C::Report, CaseError>
where
    C: Case<T, D>,
    T: Real,
    K: Kernel,
    F: Frame,
    R: RiemannSolver<T>,
    L: Limiter,
    V: Viscosity<T, D>,
{
    C::run::<K, F, R, L, V>(params, models, options)
}

/// Refuses a Rerun recording of a run in another float type than `f64`: the recorder draws
/// `f64` states only.
pub(crate) fn recordable<T: Real>(options: &RunOptions) -> Result<(), CaseError> {
    if options.visual.is_some() && outputs::as_f64::<T, f64>(&T::zero()).is_none() {
        return Err(CaseError::input("rerun", "recordings are made of f64 runs only".into()));
    }
    Ok(())
}

/// Refuses the outputs that a case whose state the checkpoints do not hold yet (free bodies'
/// coordinates, erosion depths) cannot give: checkpoints, restarts, resumes, periodic
/// checkpoints and, unless the case records its moving walls (`records`), Rerun recordings,
/// each with `why`.
pub(crate) fn refuse_state_outputs(options: &RunOptions, why: &str, records: bool) -> Result<(), CaseError> {
    let wanted = [
        ("checkpoint", options.checkpoint.is_some()),
        ("restart", options.restart.is_some()),
        ("resume", options.resume.is_some()),
        (
            "checkpoint-every",
            options
                .checkpoints
                .as_ref()
                .is_some_and(|c| c.every.is_some() || c.wall.is_some()),
        ),
        ("rerun", !records && options.visual.is_some()),
    ];
    match wanted.iter().find(|(_, on)| *on) {
        Some((name, _)) => Err(CaseError::input(name, why.into())),
        None => Ok(()),
    }
}

/// Why the carried frame is refused by a case that does not tow a body.
const NOT_TOWED: &str = "the carried frame moves a towed body's window: only `sph towed` runs in it";

/// Which frames a case accepts: the dispatch instantiates the case only with those.
pub trait FrameSet {
    /// Calls `job` with the frame `choice` names, or refuses it with `refusal`.
    fn pick<J: FrameJob>(
        choice: crate::models::FrameChoice,
        refusal: &'static str,
        job: J,
    ) -> Result<J::Output, CaseError>;
}

/// Work to do once the frame type is known (the dispatch's last step).
pub trait FrameJob {
    /// What the work returns.
    type Output;
    /// Does the work in frame `F`.
    fn with<F: Frame>(self) -> Result<Self::Output, CaseError>;
}

/// Fixed particles only (inlets, outlets, refined particle sets).
pub struct FixedFrame;

impl FrameSet for FixedFrame {
    fn pick<J: FrameJob>(
        choice: crate::models::FrameChoice,
        refusal: &'static str,
        job: J,
    ) -> Result<J::Output, CaseError> {
        match choice {
            crate::models::FrameChoice::Eulerian => job.with::<Eulerian>(),
            crate::models::FrameChoice::Lagrangian | crate::models::FrameChoice::Ale => {
                Err(CaseError::input("frame", refusal.into()))
            }
            crate::models::FrameChoice::Carried => Err(CaseError::input("frame", NOT_TOWED.into())),
        }
    }
}

/// Fixed particles or the ALE frame; the Lagrangian frame, whose particles clump without a
/// shift, is refused (closed boxes of walls).
pub struct FixedOrAle;

impl FrameSet for FixedOrAle {
    fn pick<J: FrameJob>(
        choice: crate::models::FrameChoice,
        refusal: &'static str,
        job: J,
    ) -> Result<J::Output, CaseError> {
        match choice {
            crate::models::FrameChoice::Eulerian => job.with::<Eulerian>(),
            crate::models::FrameChoice::Ale => job.with::<Ale>(),
            crate::models::FrameChoice::Lagrangian => Err(CaseError::input("frame", refusal.into())),
            crate::models::FrameChoice::Carried => Err(CaseError::input("frame", NOT_TOWED.into())),
        }
    }
}

/// The ALE frame only: bodies that move through the fluid would overrun fixed particles, and
/// the Lagrangian frame's particles clump.
pub struct AleOnly;

impl FrameSet for AleOnly {
    fn pick<J: FrameJob>(
        choice: crate::models::FrameChoice,
        refusal: &'static str,
        job: J,
    ) -> Result<J::Output, CaseError> {
        match choice {
            crate::models::FrameChoice::Ale => job.with::<Ale>(),
            crate::models::FrameChoice::Carried => Err(CaseError::input("frame", NOT_TOWED.into())),
            _ => Err(CaseError::input("frame", refusal.into())),
        }
    }
}

/// Fixed or moving particles, with or without shifting.
pub struct AnyFrame;

impl FrameSet for AnyFrame {
    fn pick<J: FrameJob>(
        choice: crate::models::FrameChoice,
        _refusal: &'static str,
        job: J,
    ) -> Result<J::Output, CaseError> {
        match choice {
            crate::models::FrameChoice::Eulerian => job.with::<Eulerian>(),
            crate::models::FrameChoice::Lagrangian => job.with::<Lagrangian>(),
            crate::models::FrameChoice::Ale => job.with::<Ale>(),
            crate::models::FrameChoice::Carried => Err(CaseError::input("frame", NOT_TOWED.into())),
        }
    }
}

/// The carried frame only: the towed body's particles travel with it.
pub struct CarriedOnly;

impl FrameSet for CarriedOnly {
    fn pick<J: FrameJob>(
        choice: crate::models::FrameChoice,
        refusal: &'static str,
        job: J,
    ) -> Result<J::Output, CaseError> {
        match choice {
            crate::models::FrameChoice::Carried => job.with::<Carried>(),
            _ => Err(CaseError::input("frame", refusal.into())),
        }
    }
}
