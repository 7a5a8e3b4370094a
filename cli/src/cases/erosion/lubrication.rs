//! The open slot's reference history: lubrication theory along a slot whose half-height
//! `h(x)` varies slowly, driven by a pressure drop between its ends, each wall eroding by the
//! excess-shear law where it is erodible.
//!
//! A locally plane Poiseuille flow of half-height `h` carries the volume flux (per unit width)
//! `q = 2 h^3 G / (3 mu)` under the local gradient `G = -dp/dx`, with the wall shear
//! `tau = G h = 3 mu q / (2 h^2)`. The mass flux `m = rho(p) q` is the same at every section of a
//! steady flow, so `rho(p) dp = -(3 mu m / 2) dx / h^3`: with `F(p) = int_0^p rho(p') dp'`
//! (in closed form for Tait's equation of state),
//!
//! ```text
//! F(p(x)) = F(p_in) - (3 mu m / 2) I(x),   I(x) = int_0^x dx' / h^3,
//! m = 2 (F(p_in) - F(p_out)) / (3 mu I(L)),
//! ```
//!
//! which gives the pressure, the density and the wall shear `tau = 3 mu m / (2 rho h^2)` at
//! every section. Each wall element then recedes at `f k_er (tau - tau_c)+ / rho_d`, with `f`
//! its erodibility, times the lag of the flow behind the quasi-steady profile,
//! `t_er / (t_er + h^2 / nu)`, the periodic slot's inertial balance (approximate here, where
//! the local erosion time varies along the slot). Both walls erode alike, so one depth per
//! section is tracked and the half-height is `1 + d`.

use sph_kernel::{Eos, Tait};

/// The lubrication model of an open slot, in the erosion tests' units (`h0 = 1`, `mu = 1`).
pub(super) struct Lubrication {
    /// Cell width along the slot.
    pub dx: f64,
    /// Each cell's erodibility (0 on the rigid walls).
    pub factor: Vec<f64>,
    /// Each cell's depth (both walls).
    pub depth: Vec<f64>,
    /// The pressures held at the inlet and the outlet.
    pub p_in: f64,
    /// See `p_in`.
    pub p_out: f64,
    /// The law: `k_er / rho_d` and `tau_c`.
    pub rate: f64,
    /// See `rate`.
    pub critical_stress: f64,
    /// The nominal erosion time, for the inertial lag.
    pub erosion_time: f64,
    /// The fluid's equation of state.
    pub eos: Tait<f64>,
    /// The time the depths are at.
    pub t: f64,
}

impl Lubrication {
    /// `F(p) = int_0^p rho dp` for Tait's law `rho = rho0 (1 + p / B)^(1 / gamma)`.
    fn f(&self, p: f64) -> f64 {
        let (b, g, rho0) = (self.eos.b(), self.eos.gamma(), self.eos.rho0());
        rho0 * b * g / (g + 1.0) * ((1.0 + p / b).powf((g + 1.0) / g) - 1.0)
    }

    /// The inverse of [`Lubrication::f`].
    fn f_inverse(&self, f: f64) -> f64 {
        let (b, g, rho0) = (self.eos.b(), self.eos.gamma(), self.eos.rho0());
        b * ((1.0 + f * (g + 1.0) / (rho0 * b * g)).powf(g / (g + 1.0)) - 1.0)
    }

    /// The wall shear of each cell at the depths `depth`.
    pub fn shear(&self, depth: &[f64]) -> Vec<f64> {
        let inv3 = |d: f64| (1.0 + d).powi(-3);
        let total: f64 = depth.iter().map(|&d| inv3(d) * self.dx).sum();
        let (f_in, f_out) = (self.f(self.p_in), self.f(self.p_out));
        let m = 2.0 * (f_in - f_out) / (3.0 * total);
        let mut before = 0.0;
        depth
            .iter()
            .map(|&d| {
                let i = before + 0.5 * self.dx * inv3(d);
                before += self.dx * inv3(d);
                let rho = self.eos.density(self.f_inverse(f_in - 1.5 * m * i));
                1.5 * m / (rho * (1.0 + d) * (1.0 + d))
            })
            .collect()
    }

    /// The depths' rates at `depth`.
    fn rates(&self, depth: &[f64]) -> Vec<f64> {
        let ter = self.erosion_time;
        self.shear(depth)
            .iter()
            .zip(depth)
            .zip(&self.factor)
            .map(|((&tau, &d), &f)| {
                let h = 1.0 + d;
                f * self.rate * (tau - self.critical_stress).max(0.0) * ter / (ter + h * h)
            })
            .collect()
    }

    /// Advances the depths to `t` by RK4 in steps of at most a thousandth of the erosion time.
    pub fn advance(&mut self, t: f64) {
        if t <= self.t {
            return;
        }
        let n = (((t - self.t) / (self.erosion_time / 1000.0)).ceil() as usize).max(1);
        let dt = (t - self.t) / n as f64;
        let along = |d: &[f64], k: &[f64], s: f64| d.iter().zip(k).map(|(a, b)| a + s * b).collect::<Vec<_>>();
        for _ in 0..n {
            let d = &self.depth;
            let k1 = self.rates(d);
            let k2 = self.rates(&along(d, &k1, 0.5 * dt));
            let k3 = self.rates(&along(d, &k2, 0.5 * dt));
            let k4 = self.rates(&along(d, &k3, dt));
            for (i, x) in self.depth.iter_mut().enumerate() {
                *x += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
        self.t = t;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sph_kernel::erosion::opening;

    fn slot(factor: Vec<f64>, dp: f64, c0: f64) -> Lubrication {
        let n = factor.len();
        Lubrication {
            dx: 10.0 / n as f64,
            depth: vec![0.0; n],
            factor,
            p_in: dp,
            p_out: 0.0,
            rate: 1.0,
            critical_stress: 0.0,
            erosion_time: 1.0,
            eos: Tait::new(1.0, c0),
            t: 0.0,
        }
    }

    #[test]
    fn a_uniform_incompressible_slot_has_the_force_balance_shear_and_the_exponential_opening() {
        // G = dp / L = 1.5: tau = G h at every section.
        let mut s = slot(vec![1.0; 20], 15.0, 1e5);
        let tau = s.shear(&s.depth);
        assert!(tau.iter().all(|t| (t - 1.5).abs() < 1e-6), "{tau:?}");
        // With k_er / rho_d = 1 / (G t_er), tau_c = G h_c, and a long erosion time (no lag),
        // the half-height follows h_c + (1 - h_c) exp(t / t_er).
        s.rate = 1.0 / (1.5 * 1e3);
        s.erosion_time = 1e3;
        s.critical_stress = 1.5 * 0.5;
        s.advance(1e3 * 3f64.ln());
        let h = 1.0 + s.depth[7];
        let exact = opening(1e3 * 3f64.ln(), 1.0, 0.5, 1e3);
        assert!((h / exact - 1.0).abs() < 2e-3, "{h} against {exact}");
        assert!((exact - 2.0).abs() < 1e-12);
    }

    #[test]
    fn rigid_ends_throttle_the_sample_and_compressibility_speeds_the_outlet_side() {
        // A wider middle carries the same mass flux at a lower gradient: its shear is
        // (1 + d)^-2 of the ends' in an incompressible slot.
        let mut s = slot(vec![1.0; 30], 15.0, 1e5);
        s.depth = (0..30).map(|k| if (10..20).contains(&k) { 0.5 } else { 0.0 }).collect();
        let tau = s.shear(&s.depth);
        assert!((tau[15] / tau[5] - 1.0 / 2.25).abs() < 1e-6, "{}", tau[15] / tau[5]);
        // Compressible: the density falls along the slot, the velocity and the shear rise.
        s.eos = Tait::new(1.0, 10.0);
        let tau = s.shear(&s.depth);
        assert!(tau[25] > tau[5] * 1.01, "{} against {}", tau[25], tau[5]);
        // Rigid cells do not move.
        let mut r = slot((0..10).map(|k| if k < 5 { 0.0 } else { 1.0 }).collect(), 15.0, 1e5);
        r.advance(0.1);
        assert!(r.depth[..5].iter().all(|&d| d == 0.0) && r.depth[5..].iter().all(|&d| d > 0.0));
    }
}
