//! A cylinder towed at `U` through fluid at rest (`sph towed`): the cylinder case's body, box,
//! refinement and monitors ([`super::cylinder`]) in the carried frame ([`sph_kernel::Carried`]),
//! where the particles, the inlet's and outlet's ghosts and the body's walls all travel with
//! the body along `-x`. The particles start at rest in the laboratory; the inlet and outlet
//! hold the fluid at rest far from the body (the window's oncoming stream). The laboratory frame
//! is inertial, so the loads are the fixed body's monitors unchanged. Against the fixed
//! cylinder of the same box and resolution this is the Galilean check of the moving-frame
//! terms (fluxes through moving interfaces, moving walls, open boundaries in a moving window):
//! the book's Moving bodies chapter has the comparison.

use super::cylinder::{Cylinder, CylinderReport};
use super::{CarriedOnly, Case, RunOptions};
use crate::models::FrameChoice;
use crate::CaseError;
use serde::{Deserialize, Serialize};
use sph_kernel::{Frame, Kernel, Limiter, Real, RiemannSolver, Viscosity};
use sph_solvers::Models;

/// Parameters of a towed cylinder: those of the fixed cylinder ([`Cylinder`]), with the
/// free-stream speed `U` now the towing speed.
#[derive(Clone, Debug, Default, PartialEq, clap::Args, Serialize, Deserialize)]
#[serde(transparent)]
#[group(id = "towed-parameters")]
pub struct Towed {
    /// The body, the box and the run, as for the fixed cylinder.
    #[command(flatten)]
    pub cylinder: Cylinder,
}

impl<T: Real> Case<T> for Towed {
    const NAME: &'static str = "towed";
    const FIXED_REASON: &'static str =
        "the towed cylinder runs in the carried frame (--frame carried): its particles travel with the body";
    const DEFAULT_FRAME: FrameChoice = FrameChoice::Carried;
    type Params = Towed;
    type Report = CylinderReport;
    type Frames = CarriedOnly;

    fn run<K, F, R, L, V>(
        params: &Towed,
        models: &Models<R, L, V>,
        options: &RunOptions,
    ) -> Result<CylinderReport, CaseError>
    where
        K: Kernel,
        F: Frame,
        R: RiemannSolver<T>,
        L: Limiter,
        V: Viscosity<T, 2>,
    {
        if options.visual.is_some() {
            return Err(CaseError::input(
                "rerun",
                "the towed cylinder has no Rerun scene yet (its walls move with the window): use --snapshots".into(),
            ));
        }
        if params.cylinder.steady {
            return Err(CaseError::input(
                "steady",
                "selective frequency damping needs fixed particles: run the fixed cylinder with --steady".into(),
            ));
        }
        <Cylinder as Case<T>>::run::<K, F, R, L, V>(&params.cylinder, models, options)
    }
}

named_entry_points!(Towed, CylinderReport);
