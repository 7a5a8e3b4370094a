//! The small periodic lattice in uniform flow `v = U (0.8, 0.6)`, `rho = rho0` of the linear
//! stability analysis and the empirical CFL sweeps: an exact steady state of the Eulerian
//! operator, its random perturbation and the perturbation energy that tells a stable run.

use super::{positive, range, ParamError, L_BOX, RHO0, U};
use crate::stability::stable_run;
use crate::{Integrator, RunConfig};
use sph_boundaries::random::SplitMix64;
use sph_boundaries::PeriodicBox;
use sph_kernel::{Config, Eulerian, Kernel, Limiter, RiemannSolver, SphAle, State, Tait, Vector, Viscosity};

/// The operator type of the analysis: 2D, f64, Tait.
pub type Op<K, R, L, V, F> = SphAle<f64, 2, K, Tait<f64>, R, L, V, F>;

/// A small periodic lattice in uniform flow `U (0.8, 0.6)` at the reference density.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Lattice {
    /// Particles per side.
    pub resolution: usize,
    /// Reynolds number `rho0 U L / mu` on the box side `L`.
    pub re: f64,
    /// Sound speed over the flow speed.
    pub c0_over_u: f64,
    /// Smoothing length over spacing.
    pub h_over_dx: f64,
    /// Relative amplitude of the random perturbation of the empirical runs.
    pub amplitude: f64,
    /// Seed of the perturbation.
    pub seed: u64,
}

impl Default for Lattice {
    fn default() -> Self {
        Lattice {
            resolution: 12,
            re: 100.0,
            c0_over_u: 10.0,
            h_over_dx: 1.5,
            amplitude: 1e-6,
            seed: 7,
        }
    }
}

/// The uniform flow.
pub const FLOW: Vector<f64, 2> = Vector([0.8 * U, 0.6 * U]);

impl Lattice {
    /// Checks the parameters, naming the first bad one.
    pub fn validate(&self) -> Result<(), ParamError> {
        if !(8..=32).contains(&self.resolution) {
            return Err(ParamError::new(
                "resolution",
                format!(
                    "{} is outside 8..=32 (the kernel support must fit in half the box; the dense \
                     eigenvalue problem grows as the cube of the particle count)",
                    self.resolution
                ),
            ));
        }
        positive("re", self.re)?;
        range("c0-over-u", self.c0_over_u, 2.0, 1e4)?;
        range("h-over-dx", self.h_over_dx, 1.0, 2.5)?;
        range("amplitude", self.amplitude, 1e-12, 1e-2)?;
        Ok(())
    }

    /// The equation of state.
    pub fn eos(&self) -> Tait<f64> {
        Tait::new(RHO0, self.c0_over_u * U)
    }

    /// The operator on this lattice with the given kernel and models, and the uniform-flow
    /// state.
    pub fn build<K, R, L, V>(
        &self,
        kernel: K,
        riemann: R,
        limiter: L,
        viscosity: V,
    ) -> (Op<K, R, L, V, Eulerian>, State<f64, 2>)
    where
        K: Kernel,
        R: RiemannSolver<f64>,
        L: Limiter,
        V: Viscosity<f64, 2>,
    {
        let lattice = PeriodicBox::<f64, 2>::new(L_BOX, self.resolution);
        let n = lattice.x.len();
        let state = State::from_primitive(lattice.x.clone(), lattice.vol.clone(), &vec![RHO0; n], &vec![FLOW; n]);
        let config = Config {
            mu: RHO0 * U * L_BOX / self.re,
            ..Config::default()
        };
        let op = SphAle::new(
            kernel,
            self.eos(),
            riemann,
            limiter,
            viscosity,
            Eulerian,
            config,
            lattice.domain,
            vec![self.h_over_dx * lattice.dx; n],
        );
        (op, state)
    }

    /// The uniform state with a random perturbation of relative size `amplitude`: velocity by
    /// `amplitude U`, density by `amplitude rho0 U / c0` (about equal kinetic and acoustic
    /// energy).
    pub fn perturbed(&self, base: &State<f64, 2>) -> State<f64, 2> {
        let mut rng = SplitMix64::new(self.seed);
        let mut s = base.clone();
        let c0 = self.c0_over_u * U;
        for i in 0..s.len() {
            let rho = RHO0 * (1.0 + self.amplitude * U / c0 * rng.symmetric());
            let v = FLOW + Vector([rng.symmetric(), rng.symmetric()]) * (self.amplitude * U);
            s.mass[i] = s.vol[i] * rho;
            s.mom[i] = v * s.mass[i];
        }
        s
    }

    /// The perturbation energy
    /// `E' = sum_i w_i [rho0 |v_i - U|^2 + c0^2 (rho_i - rho0)^2 / rho0] / 2` of `s` about the
    /// uniform flow.
    pub fn energy(&self, s: &State<f64, 2>) -> f64 {
        let c0 = self.c0_over_u * U;
        (0..s.len())
            .map(|i| {
                let rho = s.rho(i);
                let dv = s.vel(i) - FLOW;
                0.5 * s.vol[i] * (RHO0 * dv.norm2() + c0 * c0 * (rho - RHO0).powi(2) / RHO0)
            })
            .sum()
    }

    /// One empirical run ([`stable_run`]): `steps` steps of `integrator` at `cfl` from `start`,
    /// with the sound speed as speed bound, stable when the perturbation energy has not grown.
    pub fn stable_run<K, R, L, V, I>(
        &self,
        op: &Op<K, R, L, V, Eulerian>,
        start: &State<f64, 2>,
        integrator: I,
        cfl: f64,
        steps: u64,
    ) -> bool
    where
        K: Kernel,
        R: RiemannSolver<f64>,
        L: Limiter,
        V: Viscosity<f64, 2>,
        I: Integrator<f64>,
    {
        let cfg = RunConfig {
            cfl,
            max_steps: steps,
            ..RunConfig::until(f64::MAX, self.c0_over_u * U)
        };
        stable_run(op, start, integrator, &cfg, |s| self.energy(s))
    }
}
