//! Stokes's (1851) solution for a circular cylinder oscillating along a line in viscous fluid
//! at rest, the limit of small amplitudes (`KC -> 0`, where the convective terms vanish): for
//! a velocity `U(t) = Re(U0 e^{i w t})` the force per unit length is
//!
//! ```text
//! F = -rho pi a^2 G dU/dt,   G = 1 + 4 K1(k a) / (k a K0(k a)),   k = sqrt(i w / nu)
//! ```
//!
//! (Stokes 1851, On the effect of the internal friction of fluids on the motion of pendulums,
//! Trans. Camb. Phil. Soc. 9, §§ 31-38; in this form in Landau & Lifshitz, Fluid Mechanics,
//! § 24, problem 5). `Re G` is the added-mass coefficient and `-Im G` the part of the force in
//! phase with the velocity: with the Stokes number `beta = D^2 / (nu T) = Re / KC`,
//! `Re G = 1 + 4 (pi beta)^(-1/2) + (pi beta)^(-3/2) + ...` and the Fourier-averaged drag
//! coefficient `C_d = -(3 pi^3 / (8 KC)) Im G = (3 pi^3 / (2 KC)) ((pi beta)^(-1/2) +
//! (pi beta)^(-1) - (pi beta)^(-3/2) / 4 + ...)` (Wang 1968, J. Fluid Mech. 32, 55), the
//! expansions the tests check the Bessel functions against.

/// A complex number `(re, im)`: the few operations the solution needs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Complex(pub f64, pub f64);

impl Complex {
    fn mul(self, o: Complex) -> Complex {
        Complex(self.0 * o.0 - self.1 * o.1, self.0 * o.1 + self.1 * o.0)
    }

    fn div(self, o: Complex) -> Complex {
        let d = o.0 * o.0 + o.1 * o.1;
        Complex((self.0 * o.0 + self.1 * o.1) / d, (self.1 * o.0 - self.0 * o.1) / d)
    }

    fn exp(self) -> Complex {
        let m = self.0.exp();
        Complex(m * self.1.cos(), m * self.1.sin())
    }
}

/// The modified Bessel function of the second kind `K_nu(z)` for `Re z > 0`.
///
/// # Panics
/// If `Re z <= 0`.
pub fn bessel_k(nu: f64, z: Complex) -> Complex {
    bessel_k_scaled(nu, z).mul(Complex(-z.0, -z.1).exp())
}

/// `e^z K_nu(z)` for `Re z > 0`, from the integral `int_0^inf exp(-z (cosh t - 1)) cosh(nu t)
/// dt`, by the trapezoidal rule (the integrand is even and analytic in `t`, so the rule
/// converges faster than any power of the step); the step follows the integrand's oscillation
/// `Im z sinh t`, the range its decay. Scaled, it neither underflows nor overflows at large
/// `|z|`.
///
/// # Panics
/// If `Re z <= 0`.
pub fn bessel_k_scaled(nu: f64, z: Complex) -> Complex {
    assert!(z.0 > 0.0, "K_nu(z) is integrated for Re z > 0 only (z = {z:?})");
    // exp(-Re z (cosh t - 1)) below 1e-18 there.
    let t_max = (42.0 / z.0 + 1.0).acosh();
    let rate = (z.1.abs() + z.0) * t_max.sinh() + nu.abs();
    let n = ((t_max * rate.max(1.0) * 8.0).ceil() as usize).clamp(400, 400_000);
    let dt = t_max / n as f64;
    let mut sum = Complex(0.0, 0.0);
    for j in 0..=n {
        let t = j as f64 * dt;
        let w = if j == 0 || j == n { 0.5 } else { 1.0 };
        let c = t.cosh() - 1.0;
        let f = Complex(-z.0 * c, -z.1 * c).exp();
        let c = (nu * t).cosh() * w;
        sum = Complex(sum.0 + c * f.0, sum.1 + c * f.1);
    }
    Complex(sum.0 * dt, sum.1 * dt)
}

/// Stokes's `G = 1 + 4 K1(k a) / (k a K0(k a))` at the Stokes number `beta = D^2 / (nu T)`:
/// `k a = sqrt(i w a^2 / nu)` with `w a^2 / nu = pi beta / 2`.
pub fn stokes_g(beta: f64) -> Complex {
    let m = (0.5 * std::f64::consts::PI * beta).sqrt();
    let ka = Complex(m * std::f64::consts::FRAC_1_SQRT_2, m * std::f64::consts::FRAC_1_SQRT_2);
    let r = bessel_k_scaled(1.0, ka).div(ka.mul(bessel_k_scaled(0.0, ka)));
    Complex(1.0 + 4.0 * r.0, 4.0 * r.1)
}

/// The added-mass coefficient `C_a` and the Fourier-averaged drag coefficient `C_d` (over
/// `1/2 rho D U_m^2`) of Stokes's solution at Keulegan-Carpenter number `kc` and Stokes
/// number `beta`: the force `F = -C_a rho (pi D^2 / 4) dU/dt - (4 / (3 pi)) rho D C_d U_m U`
/// for `U = U_m cos(w t)`.
pub fn stokes_coefficients(kc: f64, beta: f64) -> (f64, f64) {
    let g = stokes_g(beta);
    let pi = std::f64::consts::PI;
    (g.0, -3.0 * pi.powi(3) / (8.0 * kc) * g.1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn the_bessel_functions_match_tabulated_real_values() {
        // Abramowitz & Stegun, Table 9.8: K0(1) = 0.4210244382, K1(1) = 0.6019072302,
        // K0(5) = 3.691098334e-3, K1(5) = 4.044613445e-3.
        let cases = [(0.0, 1.0, 0.4210244382), (1.0, 1.0, 0.6019072302)];
        for (nu, x, k) in cases {
            let v = bessel_k(nu, Complex(x, 0.0));
            assert!((v.0 - k).abs() < 1e-9 && v.1 == 0.0, "K{nu}({x}) = {v:?}");
        }
        let cases = [(0.0, 5.0, 3.691098334e-3), (1.0, 5.0, 4.044613445e-3)];
        for (nu, x, k) in cases {
            let v = bessel_k(nu, Complex(x, 0.0));
            assert!((v.0 - k).abs() < 1e-11, "K{nu}({x}) = {v:?}");
        }
    }

    #[test]
    fn a_complex_argument_satisfies_the_recurrence_and_the_asymptotic_form() {
        // K2(z) = K0(z) + (2/z) K1(z) at a complex argument.
        let z = Complex(2.0, 2.0);
        let (k0, k1, k2) = (bessel_k(0.0, z), bessel_k(1.0, z), bessel_k(2.0, z));
        let rhs = Complex(2.0, 0.0).div(z).mul(k1);
        assert!((k2.0 - k0.0 - rhs.0).abs() < 1e-12 && (k2.1 - k0.1 - rhs.1).abs() < 1e-12);
        // Large |z|: K0(z) ~ sqrt(pi / 2z) e^-z (1 - 1/(8z) + 9/(2 (8z)^2) - ...).
        let z = Complex(20.0, 20.0);
        let k0 = bessel_k(0.0, z);
        let inv = Complex(1.0, 0.0).div(z);
        let s = Complex(
            1.0 - 0.125 * inv.0 + 9.0 / 128.0 * inv.mul(inv).0,
            -0.125 * inv.1 + 9.0 / 128.0 * inv.mul(inv).1,
        );
        // sqrt(pi / 2z) for z = 20 (1 + i): |2z| = 40 sqrt 2, arg pi/4.
        let r = (PI / (40.0 * 2f64.sqrt())).sqrt();
        let root = Complex(r * (-PI / 8.0).cos(), r * (-PI / 8.0).sin());
        let a = root.mul(Complex(-z.0, -z.1).exp()).mul(s);
        let err = ((k0.0 - a.0).powi(2) + (k0.1 - a.1).powi(2)).sqrt() / (a.0 * a.0 + a.1 * a.1).sqrt();
        assert!(err < 1e-5, "relative {err:e}");
    }

    #[test]
    fn the_coefficients_approach_wangs_expansion_at_large_stokes_numbers() {
        for beta in [200.0, 2000.0] {
            let (ca, cd) = stokes_coefficients(1.0, beta);
            let s = 1.0 / (PI * beta).sqrt();
            let wang_ca = 1.0 + 4.0 * s + s.powi(3);
            let wang_cd = 1.5 * PI.powi(3) * (s + s * s - 0.25 * s.powi(3));
            // The next terms are O(beta^-2) for C_a and O(beta^-2) for C_d / C_d.
            assert!(
                (ca - wang_ca).abs() < 2.0 * s.powi(4),
                "beta {beta}: C_a {ca} against {wang_ca}"
            );
            assert!(
                ((cd - wang_cd) / wang_cd).abs() < 2.0 * s.powi(3),
                "beta {beta}: C_d {cd} against {wang_cd}"
            );
        }
        // Inviscid limit: the added mass of the displaced fluid, no drag.
        let (ca, cd) = stokes_coefficients(1.0, 1e8);
        assert!((ca - 1.0).abs() < 1e-3 && cd < 1e-2);
    }
}
