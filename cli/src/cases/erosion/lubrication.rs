//! The open slot's reference history: lubrication theory along a slot whose half-height
//! `h(x)` varies slowly, driven by a pressure drop between its ends, each wall eroding by the
//! excess-shear law where it is erodible.
//!
//! A locally plane Poiseuille flow of half-height `h` carries the volume flux (per unit width)
//! `q = 2 h^3 G / (3 mu)` under the local gradient `G = -dp/dx`, with the wall shear
//! `tau = G h = 3 mu q / (2 h^2)`. The mass flux `m = rho(p) q` is the same at every section,
//! and when it changes the fluid's momentum takes its share of the gradient: per unit length,
//! `dm/dt = 2 h G - 2 tau`, so `G = m' / (2 h) + 3 mu m / (2 rho h^3)`. With
//! `F(p) = int_0^p rho(p') dp'` (in closed form for Tait's equation of state) and the fluid's
//! inertia taken at the reference density,
//!
//! ```text
//! F(p(x)) = F(p_in) - (3 mu m / 2) I(x) - (m' / 2) J(x),   I = int dx / h^3,   J = int dx / h,
//! m' = 2 (F(p_in) - F(p_out) - (3 mu m / 2) I(L)) / J(L),
//! ```
//!
//! which gives the flux's rate, the pressure, the density and the wall shear
//! `tau = 3 mu m / (2 rho h^2)` at every section. Each wall element recedes at
//! `f k_er (tau - tau_c)+ / rho_d`, with `f` its erodibility; the depths and the flux are
//! integrated together. In a uniform slot this is the periodic slot's balance with the flow's
//! inertia, `h' = (h - h_c) / (t_er + h^2 / nu)`. Both walls erode alike, so one depth per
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
    /// The mass flux per unit width (`None`: the steady one of the depths, at the first step).
    pub flux: Option<f64>,
    /// The pressures held at the inlet and the outlet.
    pub p_in: f64,
    /// See `p_in`.
    pub p_out: f64,
    /// The law: `k_er / rho_d` and `tau_c`.
    pub rate: f64,
    /// See `rate`.
    pub critical_stress: f64,
    /// The erosion time, for the step of the integration.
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

    /// The steady mass flux of the depths `depth`.
    pub fn steady_flux(&self, depth: &[f64]) -> f64 {
        let total: f64 = depth.iter().map(|&d| self.dx * (1.0 + d).powi(-3)).sum();
        2.0 * (self.f(self.p_in) - self.f(self.p_out)) / (3.0 * total)
    }

    /// The flux's rate and each cell's wall shear at the depths `depth` and the flux `m`.
    pub fn shear(&self, depth: &[f64], m: f64) -> (f64, Vec<f64>) {
        let (i_total, j_total) = depth.iter().fold((0.0, 0.0), |(i, j), &d| {
            let h = 1.0 + d;
            (i + self.dx / (h * h * h), j + self.dx / h)
        });
        let (f_in, f_out) = (self.f(self.p_in), self.f(self.p_out));
        let rate = 2.0 * (f_in - f_out - 1.5 * m * i_total) / j_total;
        let (mut i, mut j) = (0.0, 0.0);
        let tau = depth
            .iter()
            .map(|&d| {
                let h = 1.0 + d;
                let (di, dj) = (self.dx / (h * h * h), self.dx / h);
                let (ic, jc) = (i + 0.5 * di, j + 0.5 * dj);
                i += di;
                j += dj;
                let rho = self.eos.density(self.f_inverse(f_in - 1.5 * m * ic - 0.5 * rate * jc));
                1.5 * m / (rho * h * h)
            })
            .collect();
        (rate, tau)
    }

    /// The depths' and the flux's rates at `depth` and `m`.
    fn rates(&self, depth: &[f64], m: f64) -> (Vec<f64>, f64) {
        let (flux_rate, tau) = self.shear(depth, m);
        let rates = tau
            .iter()
            .zip(&self.factor)
            .map(|(&tau, &f)| f * self.rate * (tau - self.critical_stress).max(0.0))
            .collect();
        (rates, flux_rate)
    }

    /// Advances the depths and the flux to `t` by RK4 in steps of at most a thousandth of the
    /// erosion time and a tenth of the viscous time `h0^2 / nu` (the flux relaxes to its
    /// steady value over about `h^2 / (3 nu)`).
    pub fn advance(&mut self, t: f64) {
        if t <= self.t {
            return;
        }
        let mut m = self.flux.unwrap_or_else(|| self.steady_flux(&self.depth));
        let n = (((t - self.t) / (self.erosion_time / 1000.0).min(0.1)).ceil() as usize).max(1);
        let dt = (t - self.t) / n as f64;
        let along = |d: &[f64], k: &[f64], s: f64| d.iter().zip(k).map(|(a, b)| a + s * b).collect::<Vec<_>>();
        for _ in 0..n {
            let d = &self.depth;
            let (k1, q1) = self.rates(d, m);
            let (k2, q2) = self.rates(&along(d, &k1, 0.5 * dt), m + 0.5 * dt * q1);
            let (k3, q3) = self.rates(&along(d, &k2, 0.5 * dt), m + 0.5 * dt * q2);
            let (k4, q4) = self.rates(&along(d, &k3, dt), m + dt * q3);
            for (i, x) in self.depth.iter_mut().enumerate() {
                *x += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
            m += dt / 6.0 * (q1 + 2.0 * q2 + 2.0 * q3 + q4);
        }
        self.flux = Some(m);
        self.t = t;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn slot(factor: Vec<f64>, dp: f64, c0: f64) -> Lubrication {
        let n = factor.len();
        Lubrication {
            dx: 10.0 / n as f64,
            depth: vec![0.0; n],
            flux: None,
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
    fn a_uniform_incompressible_slot_follows_the_periodic_slots_balance_with_inertia() {
        // G = dp / L = 1.5: the steady flux 2 G / 3 = 1 and tau = G h at every section.
        let mut s = slot(vec![1.0; 20], 15.0, 1e5);
        let m = s.steady_flux(&s.depth);
        assert!((m - 1.0).abs() < 1e-6, "{m}");
        let (rate, tau) = s.shear(&s.depth, m);
        assert!(
            rate.abs() < 1e-6 && tau.iter().all(|t| (t - 1.5).abs() < 1e-6),
            "{rate} {tau:?}"
        );
        // With k_er / rho_d = 1 / (G t_er) and tau_c = G h_c, the half-height follows
        // h' = (h - h_c) / (t_er + h^2 / nu) (the periodic slot's `inertial`).
        let ter = 50.0;
        s.rate = 1.0 / (1.5 * ter);
        s.erosion_time = ter;
        s.critical_stress = 1.5 * 0.5;
        s.advance(ter * 3f64.ln());
        let h = 1.0 + s.depth[7];
        let balance = super::super::inertial(0.0, 1.0, ter * 3f64.ln(), 0.5, ter, 1.0);
        assert!((h / balance - 1.0).abs() < 2e-3, "{h} against {balance}");
        assert!(balance < 1.97, "the inertia matters here: {balance}");
    }

    #[test]
    fn rigid_ends_throttle_the_sample_and_compressibility_speeds_the_outlet_side() {
        // A wider middle carries the same mass flux at a lower gradient: its shear is
        // (1 + d)^-2 of the ends' in an incompressible slot.
        let mut s = slot(vec![1.0; 30], 15.0, 1e5);
        s.depth = (0..30).map(|k| if (10..20).contains(&k) { 0.5 } else { 0.0 }).collect();
        let m = s.steady_flux(&s.depth);
        let (rate, tau) = s.shear(&s.depth, m);
        assert!(rate.abs() < 1e-9, "{rate}");
        assert!((tau[15] / tau[5] - 1.0 / 2.25).abs() < 1e-6, "{}", tau[15] / tau[5]);
        // A flux below the steady one accelerates.
        assert!(s.shear(&s.depth, 0.5 * m).0 > 0.0);
        // Compressible: the density falls along the slot, the velocity and the shear rise.
        s.eos = Tait::new(1.0, 10.0);
        let m = s.steady_flux(&s.depth);
        let (_, tau) = s.shear(&s.depth, m);
        assert!(tau[25] > tau[5] * 1.01, "{} against {}", tau[25], tau[5]);
        // Rigid cells do not move.
        let mut r = slot((0..10).map(|k| if k < 5 { 0.0 } else { 1.0 }).collect(), 15.0, 1e5);
        r.advance(0.1);
        assert!(r.depth[..5].iter().all(|&d| d == 0.0) && r.depth[5..].iter().all(|&d| d > 0.0));
    }
}
