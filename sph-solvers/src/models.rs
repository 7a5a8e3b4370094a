//! The model set of a run as types: the Riemann solver, the limiter and the viscous model that
//! the operator is monomorphised over, with the integrator chosen at run time and the two wall
//! and gradient corrections. A case takes one of these; a user crate builds it from its own
//! model types.

use crate::scheme::Scheme;
use sph_kernel::{
    Acoustic, Config, Eos, FaceGradient, Frame, Kernel, Limiter, LowDissipation, Morris, Real, RiemannSolver,
    SphAleBuilder, VanLeer, Viscosity,
};

/// The models of a run: three model types and the run-time settings that go with them.
///
/// ```
/// use sph_kernel::{Exact, Minmod};
/// use sph_solvers::{Models, Scheme};
/// // The recommended set with the exact Riemann solver, minmod and RK4.
/// let m = Models::recommended().riemann(Exact::default()).limiter(Minmod).integrator(Scheme::Rk4);
/// assert_eq!(m.names::<sph_kernel::WendlandC4, sph_kernel::Eulerian>().riemann, "exact");
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Models<R, L, V> {
    /// The Riemann solver at each pair midpoint.
    pub riemann: R,
    /// The MUSCL slope limiter.
    pub limiter: L,
    /// The viscous model.
    pub viscosity: V,
    /// The time integrator.
    pub integrator: Scheme,
    /// Renormalise kernel gradients with `(B_i + B_j)/2`.
    pub kernel_correction: bool,
    /// Correct wall weights for zero-order consistency next to walls.
    pub wall_consistency: bool,
    /// The interface's velocity across the pair axis as the mean of the two sides instead of
    /// the upwind side ([`Config::central_tangential`]); off in every preset.
    pub central_tangential: bool,
    /// Share the corrected wall areas so that each element also receives its own area vector
    /// under a uniform pressure ([`Config::wall_sharing`]); off in every preset.
    pub wall_sharing: bool,
    /// The walls' acoustic response on the outward normal part of each wall area only
    /// ([`Config::dissipative_walls`]); off in every preset.
    pub dissipative_walls: bool,
    /// The ALE frame's settings (shift, wall band, closure, wall sweep), used when the frame
    /// is [`Ale`](sph_kernel::Ale) ([`Models::frame`]).
    pub ale: sph_kernel::Ale,
}

impl Models<LowDissipation, VanLeer, FaceGradient> {
    /// The recommended set: the low-dissipation Riemann solver, van Leer, the face-gradient
    /// viscous stress, SSP-RK3, both corrections on.
    pub fn recommended() -> Self {
        Models {
            riemann: LowDissipation,
            limiter: VanLeer,
            viscosity: FaceGradient,
            integrator: Scheme::SspRk3,
            kernel_correction: true,
            wall_consistency: true,
            central_tangential: false,
            wall_sharing: false,
            dissipative_walls: false,
            ale: sph_kernel::Ale::default(),
        }
    }
}

impl Default for Models<LowDissipation, VanLeer, FaceGradient> {
    fn default() -> Self {
        Self::recommended()
    }
}

impl Models<Acoustic, VanLeer, Morris> {
    /// The models of the paper's code (Sjah & Vincens 2017): the linearised acoustic Riemann
    /// solver and Morris et al.'s (1997) viscosity, MUSCL with van Leer, SSP-RK3, both
    /// corrections on.
    pub fn paper() -> Self {
        Models {
            riemann: Acoustic,
            limiter: VanLeer,
            viscosity: Morris,
            integrator: Scheme::SspRk3,
            kernel_correction: true,
            wall_consistency: true,
            central_tangential: false,
            wall_sharing: false,
            dissipative_walls: false,
            ale: sph_kernel::Ale::default(),
        }
    }
}

impl<R, L, V> Models<R, L, V> {
    /// The frame `F` with this set's ALE settings where `F` has them ([`Frame::with_settings`]).
    pub fn frame<F: sph_kernel::Frame>(&self) -> F {
        F::with_settings(&self.ale)
    }

    /// The same set with another Riemann solver.
    pub fn riemann<R2>(self, riemann: R2) -> Models<R2, L, V> {
        Models {
            riemann,
            limiter: self.limiter,
            viscosity: self.viscosity,
            integrator: self.integrator,
            kernel_correction: self.kernel_correction,
            wall_consistency: self.wall_consistency,
            central_tangential: self.central_tangential,
            wall_sharing: self.wall_sharing,
            dissipative_walls: self.dissipative_walls,
            ale: self.ale,
        }
    }

    /// The same set with another limiter.
    pub fn limiter<L2>(self, limiter: L2) -> Models<R, L2, V> {
        Models {
            riemann: self.riemann,
            limiter,
            viscosity: self.viscosity,
            integrator: self.integrator,
            kernel_correction: self.kernel_correction,
            wall_consistency: self.wall_consistency,
            central_tangential: self.central_tangential,
            wall_sharing: self.wall_sharing,
            dissipative_walls: self.dissipative_walls,
            ale: self.ale,
        }
    }

    /// The same set with another viscous model.
    pub fn viscosity<V2>(self, viscosity: V2) -> Models<R, L, V2> {
        Models {
            riemann: self.riemann,
            limiter: self.limiter,
            viscosity,
            integrator: self.integrator,
            kernel_correction: self.kernel_correction,
            wall_consistency: self.wall_consistency,
            central_tangential: self.central_tangential,
            wall_sharing: self.wall_sharing,
            dissipative_walls: self.dissipative_walls,
            ale: self.ale,
        }
    }

    /// The same set with another integrator.
    pub fn integrator(self, integrator: Scheme) -> Self {
        Models { integrator, ..self }
    }

    /// The operator settings of this set for dynamic viscosity `mu` (the other settings at
    /// their defaults).
    pub fn config<T: Real, const D: usize>(&self, mu: T) -> Config<T, D> {
        Config {
            mu,
            kernel_correction: self.kernel_correction,
            wall_consistency: self.wall_consistency,
            central_tangential: self.central_tangential,
            wall_sharing: self.wall_sharing,
            dissipative_walls: self.dissipative_walls,
            ..Config::default()
        }
    }

    /// The operator `builder` with this set's models and corrections, and dynamic viscosity `mu`
    /// (the builder's other settings at their defaults).
    ///
    /// ```
    /// use sph_kernel::{Acoustic, Domain, SphAle, Tait, Vector};
    /// use sph_solvers::Models;
    /// let domain = Domain::periodic(Vector([0.0, 0.0]), Vector([1.0, 1.0]));
    /// let op = Models::paper().operator(SphAle::builder(Tait::new(1.0, 10.0), domain, vec![0.1; 100]), 1e-3).build();
    /// assert_eq!((op.config.mu, op.riemann), (1e-3, Acoustic));
    /// ```
    pub fn operator<T, const D: usize, K, E, R0, L0, V0, F>(
        &self,
        builder: SphAleBuilder<T, D, K, E, R0, L0, V0, F>,
        mu: T,
    ) -> SphAleBuilder<T, D, K, E, R, L, V, F>
    where
        T: Real,
        K: Kernel,
        E: Eos<T>,
        R: RiemannSolver<T>,
        L: Limiter,
        V: Viscosity<T, D>,
        F: Frame,
    {
        builder
            .riemann(self.riemann)
            .limiter(self.limiter)
            .viscosity(self.viscosity)
            .config(self.config(mu))
    }

    /// The names of the models, as reports print them, for kernel `K` and frame `F`.
    pub fn names<K: Kernel, F: Frame>(&self) -> ModelNames
    where
        R: RiemannSolver<f64>,
        L: Limiter,
        V: Viscosity<f64, 2>,
    {
        self.names_in::<f64, 2, K, F>()
    }

    /// [`Models::names`] for a set of float type `T` in dimension `D`.
    pub fn names_in<T: Real, const D: usize, K: Kernel, F: Frame>(&self) -> ModelNames
    where
        R: RiemannSolver<T>,
        L: Limiter,
        V: Viscosity<T, D>,
    {
        ModelNames {
            riemann: self.riemann.name(),
            limiter: self.limiter.name(),
            viscosity: self.viscosity.name(),
            frame: F::NAME,
            integrator: self.integrator.name(),
            kernel_correction: self.kernel_correction,
            wall_consistency: self.wall_consistency,
            central_tangential: self.central_tangential,
            wall_sharing: self.wall_sharing,
            dissipative_walls: self.dissipative_walls,
            kernel: K::NAME,
            real: core::any::type_name::<T>(),
            ale: F::SHIFTING.then(|| AleNames::of(&self.ale)),
        }
    }
}

/// The ALE frame's settings as a report records them.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct AleNames {
    /// Shifting coefficient, in units of `h U`.
    pub shift_coefficient: f64,
    /// Volume exchange coefficient.
    pub shift_exchange: f64,
    /// The wall band's fixed and blend distances in support radii (`None`: no band).
    pub band: Option<[f64; 2]>,
    /// The moving bodies' band, where it differs from the wall band's.
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub body_band: Option<[f64; 2]>,
    /// The closure of the fluid areas: `off`, `full` or `tracked`.
    pub closure: &'static str,
    /// Conjugate-gradient iterations per evaluation of a tracked closure.
    pub closure_iterations: usize,
    /// The volume equation's wall part: `area` or `normal`.
    pub wall_sweep: &'static str,
}

impl AleNames {
    /// The names of `ale`'s settings.
    pub fn of(ale: &sph_kernel::Ale) -> Self {
        let (closure, closure_iterations) = match ale.closure {
            sph_kernel::AreaClosure::Off => ("off", 0),
            sph_kernel::AreaClosure::Full => ("full", 0),
            sph_kernel::AreaClosure::Tracked { iterations } => ("tracked", iterations),
        };
        AleNames {
            shift_coefficient: ale.shifting.coefficient,
            shift_exchange: ale.shifting.exchange,
            band: ale.wall_band.map(|b| [b.fixed, b.blend]),
            body_band: ale
                .body_band
                .filter(|b| ale.wall_band.is_some_and(|w| w != *b))
                .map(|b| [b.fixed, b.blend]),
            closure,
            closure_iterations,
            wall_sweep: match ale.wall_sweep {
                sph_kernel::WallSweep::Area => "area",
                sph_kernel::WallSweep::Normal => "normal",
            },
        }
    }
}

/// The models of a run by name, as the reports record them (from the types' `NAME`s, so a
/// user's model is printed under its own name).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct ModelNames {
    /// Riemann solver.
    pub riemann: &'static str,
    /// Limiter.
    pub limiter: &'static str,
    /// Viscous model.
    pub viscosity: &'static str,
    /// Reference frame.
    pub frame: &'static str,
    /// Time integrator.
    pub integrator: &'static str,
    /// Kernel-gradient correction.
    pub kernel_correction: bool,
    /// Wall-weight correction.
    pub wall_consistency: bool,
    /// The interface's cross-axis velocity as the mean of the two sides (not written when
    /// off, the default).
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "core::ops::Not::not"))]
    pub central_tangential: bool,
    /// The wall areas shared so that each element receives its own area vector (not written
    /// when off, the default).
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "core::ops::Not::not"))]
    pub wall_sharing: bool,
    /// The walls' acoustic response on the outward normal part of each area only (not written
    /// when off, the default).
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "core::ops::Not::not"))]
    pub dissipative_walls: bool,
    /// Smoothing kernel.
    pub kernel: &'static str,
    /// Float type (`f64` or `f32`).
    pub real: &'static str,
    /// The ALE frame's settings (`None` in the frames without a shift).
    pub ale: Option<AleNames>,
}
