//! The 2D Taylor-Green vortex on a periodic box: the analytic solution and the particle state
//! that starts it.
//!
//! On the box `[0, L)^2` with `k = 2 pi / L`, amplitude `u0`, density `rho0` and kinematic
//! viscosity `nu = u0 L / Re`, the incompressible Navier-Stokes equations have the decaying
//! solution
//!
//! `u = -u0 e^{bt} cos kx sin ky`, `v = u0 e^{bt} sin kx cos ky`,
//! `p = -rho0 u0^2 e^{2bt} (cos 2kx + cos 2ky) / 4`, with `b = -2 nu k^2 = -8 pi^2 u0 / (L Re)`
//! (`-8 pi^2 / Re` for `u0 = L = 1`).
//!
//! It lives here, next to the [`PeriodicBox`] it fills and the seeded [`SplitMix64`] that
//! disorders it, because it is geometry and initial data, not time stepping: the
//! `sph taylor-green` case and the stress study of `sph_solvers::studies` both start from
//! [`TaylorGreenFlow::particles`] and measure against [`TaylorGreenFlow::velocity`].
//!
//! ```
//! use sph_boundaries::taylor_green::{Start, TaylorGreenFlow};
//! use sph_boundaries::PeriodicBox;
//! use sph_kernel::Tait;
//! let flow = TaylorGreenFlow::unit(100.0);
//! let lattice = PeriodicBox::<f64, 2>::new(flow.length, 16);
//! let p = flow.particles(&lattice, &Tait::new(flow.rho0, 10.0), &Start::default());
//! let state = p.state();
//! // The initial state is the analytic field at t = 0: no L1 error.
//! assert_eq!(flow.velocity_l1_error(&state, 0.0), 0.0);
//! assert!((flow.decay_rate() + 8.0 * std::f64::consts::PI.powi(2) / 100.0).abs() < 1e-15);
//! ```

use crate::random::SplitMix64;
use crate::PeriodicBox;
use sph_kernel::{Eos, Real, State, Tait, Vector};
use std::f64::consts::PI;

/// The Taylor-Green flow's scales: amplitude, density, box side and Reynolds number.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TaylorGreenFlow {
    /// Velocity amplitude `u0`.
    pub u0: f64,
    /// Reference density `rho0`.
    pub rho0: f64,
    /// Box side `L`.
    pub length: f64,
    /// Reynolds number `u0 L / nu`.
    pub re: f64,
}

/// How the particles start besides the analytic field: a seeded disorder of the lattice and a
/// uniform drift.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Start {
    /// Each particle is moved to a point uniform in the disc of radius `disorder dx` about its
    /// lattice site (wrapped into the box); 0 keeps the lattice.
    pub disorder: f64,
    /// Seed of the disorder.
    pub seed: u64,
    /// A uniform velocity added to the vortex's, when given. (`None` and a zero drift differ
    /// only in the sign of zero velocity components: adding `0.0` turns `-0.0` into `+0.0`.)
    pub drift: Option<[f64; 2]>,
}

/// The primitive fields of a particle start, in precision `T`.
#[derive(Clone, Debug, PartialEq)]
pub struct Particles<T> {
    /// Positions.
    pub x: Vec<Vector<T, 2>>,
    /// Volumes.
    pub vol: Vec<T>,
    /// Densities.
    pub rho: Vec<T>,
    /// Velocities.
    pub v: Vec<Vector<T, 2>>,
}

impl<T: Real> Particles<T> {
    /// The conserved state (`mass = rho vol`, `momentum = mass v`, in `T`).
    pub fn state(&self) -> State<T, 2> {
        State::from_primitive(self.x.clone(), self.vol.clone(), &self.rho, &self.v)
    }

    /// The same fields rounded to precision `U` (through `f64`, which is exact from `T`).
    pub fn cast<U: Real>(&self) -> Particles<U> {
        let s = |a: &T| U::lit(a.to_f64_());
        let v = |a: &Vector<T, 2>| Vector([s(&a[0]), s(&a[1])]);
        Particles {
            x: self.x.iter().map(v).collect(),
            vol: self.vol.iter().map(s).collect(),
            rho: self.rho.iter().map(s).collect(),
            v: self.v.iter().map(v).collect(),
        }
    }
}

impl TaylorGreenFlow {
    /// The flow with `u0 = rho0 = L = 1` at Reynolds number `re`.
    pub fn unit(re: f64) -> Self {
        TaylorGreenFlow {
            u0: 1.0,
            rho0: 1.0,
            length: 1.0,
            re,
        }
    }

    /// The flow of amplitude `u0`, density `rho0` and box side `length` with kinematic
    /// viscosity `nu` (`Re = u0 L / nu`).
    pub fn with_viscosity(u0: f64, rho0: f64, length: f64, nu: f64) -> Self {
        TaylorGreenFlow {
            u0,
            rho0,
            length,
            re: u0 * length / nu,
        }
    }

    /// The wavenumber `k = 2 pi / L`.
    pub fn wavenumber(&self) -> f64 {
        2.0 * PI / self.length
    }

    /// The kinematic viscosity `nu = u0 L / Re`.
    pub fn nu(&self) -> f64 {
        self.u0 * self.length / self.re
    }

    /// The dynamic viscosity `mu = rho0 u0 L / Re`.
    pub fn mu(&self) -> f64 {
        self.rho0 * self.u0 * self.length / self.re
    }

    /// The velocity decay rate `b = -2 nu k^2 = -8 pi^2 u0 / (L Re)`.
    pub fn decay_rate(&self) -> f64 {
        -8.0 * PI * PI / self.re * (self.u0 / self.length)
    }

    /// The analytic velocity at `x` and time `t`.
    pub fn velocity(&self, x: [f64; 2], t: f64) -> [f64; 2] {
        let k = self.wavenumber();
        let e = (self.decay_rate() * t).exp();
        [
            -self.u0 * (k * x[0]).cos() * (k * x[1]).sin() * e,
            self.u0 * (k * x[0]).sin() * (k * x[1]).cos() * e,
        ]
    }

    /// The analytic pressure at `x` and time `t`.
    pub fn pressure(&self, x: [f64; 2], t: f64) -> f64 {
        let k = self.wavenumber();
        let e = (2.0 * self.decay_rate() * t).exp();
        -0.25 * self.rho0 * self.u0 * self.u0 * ((2.0 * k * x[0]).cos() + (2.0 * k * x[1]).cos()) * e
    }

    /// The particles at `t = 0` on `lattice` (a box of side [`Self::length`]): positions
    /// disordered as `start` says, the analytic velocity (plus `start`'s drift), volumes of the
    /// lattice and densities from `eos` at the analytic pressure. The field is evaluated in
    /// `f64` at the positions converted to `f64`, then rounded to `T`.
    pub fn particles<T: Real>(&self, lattice: &PeriodicBox<T, 2>, eos: &Tait<T>, start: &Start) -> Particles<T> {
        let mut rng = SplitMix64::new(start.seed);
        let dx = lattice.dx.to_f64_();
        let x: Vec<Vector<T, 2>> = lattice
            .x
            .iter()
            .map(|x| {
                if start.disorder == 0.0 {
                    return *x;
                }
                // Uniform in the disc of radius disorder * dx.
                let r = start.disorder * dx * rng.uniform().sqrt();
                let a = 2.0 * PI * rng.uniform();
                Vector([
                    T::lit((x[0].to_f64_() + r * a.cos()).rem_euclid(self.length)),
                    T::lit((x[1].to_f64_() + r * a.sin()).rem_euclid(self.length)),
                ])
            })
            .collect();
        let at = |x: &Vector<T, 2>| [x[0].to_f64_(), x[1].to_f64_()];
        let v = x
            .iter()
            .map(|x| {
                let u = Vector(self.velocity(at(x), 0.0));
                let u = match start.drift {
                    Some(d) => u + Vector(d),
                    None => u,
                };
                Vector([T::lit(u[0]), T::lit(u[1])])
            })
            .collect();
        let rho = x
            .iter()
            .map(|x| eos.density(T::lit(self.pressure(at(x), 0.0))))
            .collect();
        Particles {
            x,
            vol: lattice.vol.clone(),
            rho,
            v,
        }
    }

    /// The L1 error of the velocities of `s` against the analytic field at time `t`, relative
    /// to the amplitude `u0 e^{bt}`: `sum_i |v_i - u(x_i, t)| / (N u0 e^{bt})`.
    pub fn velocity_l1_error<T: Real>(&self, s: &State<T, 2>, t: f64) -> f64 {
        let n = s.len();
        let amp = self.u0 * (self.decay_rate() * t).exp();
        (0..n)
            .map(|i| {
                let exact = Vector(self.velocity([s.x[i][0].to_f64_(), s.x[i][1].to_f64_()], t));
                let v = s.vel(i);
                (Vector([v[0].to_f64_(), v[1].to_f64_()]) - exact).norm()
            })
            .sum::<f64>()
            / (n as f64 * amp)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_field_solves_the_vorticity_decay_and_is_divergence_free() {
        let flow = TaylorGreenFlow::with_viscosity(2.0, 3.0, 0.5, 0.01);
        assert!((flow.re - 100.0).abs() < 1e-12);
        let k = flow.wavenumber();
        assert!((flow.decay_rate() + 2.0 * flow.nu() * k * k).abs() < 1e-12);
        // Central differences of the divergence at a few points.
        let eps = 1e-6;
        for x in [[0.1, 0.2], [0.33, 0.05], [0.45, 0.4]] {
            let du = flow.velocity([x[0] + eps, x[1]], 0.3)[0] - flow.velocity([x[0] - eps, x[1]], 0.3)[0];
            let dv = flow.velocity([x[0], x[1] + eps], 0.3)[1] - flow.velocity([x[0], x[1] - eps], 0.3)[1];
            assert!(((du + dv) / (2.0 * eps)).abs() < 1e-6);
        }
        assert!((flow.pressure([0.0, 0.0], 0.0) + 0.5 * flow.rho0 * flow.u0 * flow.u0).abs() < 1e-12);
    }

    #[test]
    fn disorder_moves_particles_within_the_disc_and_drift_adds() {
        let flow = TaylorGreenFlow::unit(100.0);
        let lattice = PeriodicBox::<f64, 2>::new(1.0, 8);
        let eos = Tait::new(1.0, 10.0);
        let plain = flow.particles(&lattice, &eos, &Start::default());
        let start = Start {
            disorder: 0.3,
            seed: 5,
            drift: Some([0.5, 0.25]),
        };
        let moved = flow.particles(&lattice, &eos, &start);
        for (a, b) in plain.x.iter().zip(&moved.x) {
            let d = lattice.domain.delta(a, b).norm();
            assert!(d <= 0.3 * lattice.dx + 1e-15 && d > 0.0);
        }
        let s = moved.state();
        let mean: f64 = (0..s.len()).map(|i| s.vel(i)[0]).sum::<f64>() / s.len() as f64;
        assert!((mean - 0.5).abs() < 0.1, "{mean}");
        assert_eq!(moved, flow.particles(&lattice, &eos, &start));
    }
}
