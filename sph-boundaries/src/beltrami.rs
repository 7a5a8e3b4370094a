//! The Arnold-Beltrami-Childress (ABC) flow on a periodic cube: an exact, decaying solution of
//! the 3D Navier-Stokes equations, and the particle state that starts it.
//!
//! On the cube `[0, L)^3` with `k = 2 pi / L` and amplitude `u0` (A = B = C = u0),
//!
//! `u = u0 e^{bt} (sin kz + cos ky)`, `v = u0 e^{bt} (sin kx + cos kz)`,
//! `w = u0 e^{bt} (sin ky + cos kx)`,
//!
//! is a Beltrami field, `curl u = k u`: the Lamb vector `u x curl u` vanishes, so the nonlinear
//! term is the gradient `grad |u|^2 / 2`, balanced by the pressure
//! `p = rho0 (3 u0^2 e^{2bt} - |u|^2) / 2` (of zero mean over the cube), and the viscous term `nu lap u = -nu k^2 u` makes every component
//! decay at `b = -nu k^2 = -4 pi^2 u0 / (L Re)` with `Re = u0 L / nu` (Ethier & Steinman 1994
//! give the same construction for their exact 3D test flows). Unlike the 2D Taylor-Green
//! vortex, the velocity depends on all three coordinates and every component is non-zero, so
//! the check exercises every pair direction of the 3D kernel.
//!
//! ```
//! use sph_boundaries::beltrami::BeltramiFlow;
//! use sph_boundaries::PeriodicBox;
//! use sph_kernel::Tait;
//! let flow = BeltramiFlow::unit(100.0);
//! let lattice = PeriodicBox::<f64, 3>::new(flow.length, 8);
//! let state = flow.state(&lattice, &Tait::new(flow.rho0, 10.0));
//! assert_eq!(state.len(), 512);
//! // The initial state is the analytic field at t = 0 (to the rounding of v = mom / mass).
//! assert!(flow.velocity_l1_error(&state, 0.0) < 1e-15);
//! assert!((flow.decay_rate() + 4.0 * std::f64::consts::PI.powi(2) / 100.0).abs() < 1e-15);
//! ```

use crate::PeriodicBox;
use sph_kernel::{Eos, Real, State, Tait, Vector};
use std::f64::consts::PI;

/// The ABC flow's scales: amplitude, density, cube side and Reynolds number.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BeltramiFlow {
    /// Amplitude `u0` of each of the three modes.
    pub u0: f64,
    /// Reference density `rho0`.
    pub rho0: f64,
    /// Cube side `L`.
    pub length: f64,
    /// Reynolds number `u0 L / nu`.
    pub re: f64,
}

impl BeltramiFlow {
    /// The flow with `u0 = rho0 = L = 1` at Reynolds number `re`.
    pub fn unit(re: f64) -> Self {
        BeltramiFlow {
            u0: 1.0,
            rho0: 1.0,
            length: 1.0,
            re,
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
        self.rho0 * self.nu()
    }

    /// The velocity decay rate `b = -nu k^2`.
    pub fn decay_rate(&self) -> f64 {
        let k = self.wavenumber();
        -self.nu() * k * k
    }

    /// The analytic velocity at `x` and time `t`.
    pub fn velocity(&self, x: [f64; 3], t: f64) -> [f64; 3] {
        let k = self.wavenumber();
        let a = self.u0 * (self.decay_rate() * t).exp();
        let (sx, cx) = (k * x[0]).sin_cos();
        let (sy, cy) = (k * x[1]).sin_cos();
        let (sz, cz) = (k * x[2]).sin_cos();
        [a * (sz + cy), a * (sx + cz), a * (sy + cx)]
    }

    /// The analytic pressure `rho0 (3 u0^2 e^{2bt} - |u|^2) / 2` at `x` and time `t`: the
    /// constant makes its mean over the cube zero, as the Taylor-Green vortex's is.
    pub fn pressure(&self, x: [f64; 3], t: f64) -> f64 {
        let u = self.velocity(x, t);
        let a = self.u0 * (self.decay_rate() * t).exp();
        0.5 * self.rho0 * (3.0 * a * a - (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]))
    }

    /// The particles at `t = 0` on `lattice` (a cube of side [`Self::length`]): the analytic
    /// velocity, the lattice's volumes and densities from `eos` at the analytic pressure
    /// (evaluated in `f64`, then rounded to `T`).
    pub fn state<T: Real>(&self, lattice: &PeriodicBox<T, 3>, eos: &Tait<T>) -> State<T, 3> {
        let at = |x: &Vector<T, 3>| [x[0].to_f64_(), x[1].to_f64_(), x[2].to_f64_()];
        let v: Vec<Vector<T, 3>> = lattice
            .x
            .iter()
            .map(|x| Vector(self.velocity(at(x), 0.0).map(T::lit)))
            .collect();
        let rho: Vec<T> = lattice
            .x
            .iter()
            .map(|x| eos.density(T::lit(self.pressure(at(x), 0.0))))
            .collect();
        State::from_primitive(lattice.x.clone(), lattice.vol.clone(), &rho, &v)
    }

    /// The L1 error of the velocities of `s` against the analytic field at time `t`, relative
    /// to the amplitude `u0 e^{bt}`: `sum_i |v_i - u(x_i, t)| / (N u0 e^{bt})`.
    pub fn velocity_l1_error<T: Real>(&self, s: &State<T, 3>, t: f64) -> f64 {
        let n = s.len();
        let amp = self.u0 * (self.decay_rate() * t).exp();
        (0..n)
            .map(|i| {
                let x = s.x[i];
                let exact = Vector(self.velocity([x[0].to_f64_(), x[1].to_f64_(), x[2].to_f64_()], t));
                let v = s.vel(i);
                (Vector([v[0].to_f64_(), v[1].to_f64_(), v[2].to_f64_()]) - exact).norm()
            })
            .sum::<f64>()
            / (n as f64 * amp)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Central-difference derivative of component `c` of the velocity along axis `a`.
    fn d(flow: &BeltramiFlow, x: [f64; 3], c: usize, a: usize) -> f64 {
        let eps = 1e-6;
        let (mut p, mut m) = (x, x);
        p[a] += eps;
        m[a] -= eps;
        (flow.velocity(p, 0.2)[c] - flow.velocity(m, 0.2)[c]) / (2.0 * eps)
    }

    #[test]
    fn the_field_is_a_divergence_free_beltrami_field() {
        let flow = BeltramiFlow {
            u0: 2.0,
            rho0: 3.0,
            length: 0.5,
            re: 100.0,
        };
        let k = flow.wavenumber();
        for x in [[0.1, 0.2, 0.3], [0.33, 0.05, 0.41], [0.45, 0.4, 0.02]] {
            let div = d(&flow, x, 0, 0) + d(&flow, x, 1, 1) + d(&flow, x, 2, 2);
            assert!(div.abs() < 1e-6, "{div}");
            let curl = [
                d(&flow, x, 2, 1) - d(&flow, x, 1, 2),
                d(&flow, x, 0, 2) - d(&flow, x, 2, 0),
                d(&flow, x, 1, 0) - d(&flow, x, 0, 1),
            ];
            let u = flow.velocity(x, 0.2);
            for c in 0..3 {
                assert!((curl[c] - k * u[c]).abs() < 1e-5 * k, "curl {curl:?} against k u {u:?}");
            }
        }
        // The decay rate is -nu k^2; the pressure is -rho |u|^2 / 2 up to a constant, of zero
        // mean (a midpoint sum over the cube integrates the trigonometric terms exactly).
        assert!((flow.decay_rate() + flow.nu() * k * k).abs() < 1e-12);
        let (x0, x1) = ([0.1, 0.2, 0.3], [0.4, 0.05, 0.2]);
        let (u0, u1) = (flow.velocity(x0, 0.0), flow.velocity(x1, 0.0));
        let q = |u: [f64; 3]| 0.5 * 3.0 * (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
        assert!((flow.pressure(x0, 0.0) - flow.pressure(x1, 0.0) + q(u0) - q(u1)).abs() < 1e-12);
        let box8 = PeriodicBox::<f64, 3>::new(flow.length, 8);
        let mean = box8.x.iter().map(|x| flow.pressure(x.0, 0.3)).sum::<f64>() / box8.x.len() as f64;
        assert!(mean.abs() < 1e-12, "{mean}");
    }

    #[test]
    fn the_start_has_the_lattice_volumes_and_the_analytic_density() {
        let flow = BeltramiFlow::unit(50.0);
        let lattice = PeriodicBox::<f32, 3>::new(1.0, 6);
        let eos = Tait::new(1.0f32, 10.0);
        let s = flow.state(&lattice, &eos);
        assert_eq!(s.len(), 216);
        for i in 0..s.len() {
            let x = [s.x[i][0] as f64, s.x[i][1] as f64, s.x[i][2] as f64];
            let p = eos.pressure(s.rho(i)) as f64;
            assert!((p - flow.pressure(x, 0.0)).abs() < 1e-4, "{p}");
        }
        assert!(flow.velocity_l1_error(&s, 0.0) < 1e-6);
    }
}
