//! Consistency of the barotropic equations of state `Tait` and `LinearEos`.

use proptest::prelude::*;
use sph_kernel::{Eos, LinearEos, Real, Tait};

const RHO0: f64 = 1000.0;
const C0: f64 = 20.0;

/// Reference state, `p = p(rho)` inverse, and `c^2 = dp/drho` for one EOS in type T.
fn check<T: Real, E: Eos<T>>(eos: &E, rho: f64) {
    let eps = T::epsilon().to_f64_();
    let (r0, c0) = (eos.rho0(), eos.c0());
    // At the reference density: p = 0 up to the rounding of (rho0/rho0)^gamma = 1 (exact for
    // the integer fast path, ~1 ulp of B for powf), c = c0 to 2 ulps.
    assert!(eos.pressure(r0).abs().to_f64_() <= 2.0 * eps * (r0 * c0 * c0).to_f64_());
    assert!((eos.sound_speed(r0) - c0).abs().to_f64_() <= 2.0 * eps * c0.to_f64_());

    let rt = T::lit(rho);
    // Round trip: p(rho) loses nothing but a few roundings of x^gamma (the cancellation in
    // x^gamma - 1 is undone by the 1 + p/B of the inverse), and the 1/gamma power divides the
    // relative error by gamma: a few eps in total, so 8 eps.
    let back = eos.density(eos.pressure(rt)).to_f64_();
    assert!(
        (back - rho).abs() <= 8.0 * eps * rho,
        "density(pressure({rho})) = {back}"
    );

    // c^2 = dp/drho by central differences in f64 arithmetic on T's pressure; only meaningful
    // in f64 (in f32, p's rounding over any step giving a useful truncation error is ~1e-3).
    if core::mem::size_of::<T>() == 8 {
        let d = 1e-5 * rho;
        let (rp, rm) = (T::lit(rho + d), T::lit(rho - d));
        let dpdr = (eos.pressure(rp) - eos.pressure(rm)).to_f64_() / (rp - rm).to_f64_();
        let c2 = eos.sound_speed(rt).to_f64_().powi(2);
        // Truncation: (d/rho)^2 p'''/(6 p') rho^2 = 1e-10 * (gamma-1)(gamma-2)/6 = 5e-10 for
        // Tait; rounding: eps p / (d p') ~ 1e-16 * 1e5 / 7 ~ 3e-12. Tolerance 1e-8 relative.
        assert!(
            (dpdr - c2).abs() <= 1e-8 * c2,
            "rho = {rho}: dp/drho = {dpdr}, c^2 = {c2}"
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn tait_and_linear_are_consistent(rho in 0.8 * RHO0..1.2 * RHO0) {
        check::<f64, _>(&Tait::new(RHO0, C0), rho);
        check::<f32, _>(&Tait::new(RHO0 as f32, C0 as f32), rho);
        check::<f64, _>(&LinearEos::new(RHO0, C0), rho);
        check::<f32, _>(&LinearEos::new(RHO0 as f32, C0 as f32), rho);
        // A non-integer exponent (the general powf path).
        check::<f64, _>(&Tait::with_gamma(RHO0, C0, 7.15), rho);
    }

    #[test]
    fn tait_gamma7_matches_closed_form(rho in 0.8 * RHO0..1.2 * RHO0) {
        // p = B ((rho/rho0)^7 - 1) with B = rho0 c0^2 / 7, c = c0 (rho/rho0)^3. The crate may
        // use x^7 by multiplications or powf; either is within a few ulps of x^7, hence
        // 8 eps relative to B (the pressure itself can be ~0) and 8 eps relative to c.
        let eos = Tait::new(RHO0, C0);
        let b = RHO0 * C0 * C0 / 7.0;
        let x = rho / RHO0;
        let p = b * (x.powi(7) - 1.0);
        prop_assert!((eos.pressure(rho) - p).abs() <= 8.0 * f64::EPSILON * b * x.powi(7));
        let c = C0 * x.powi(3);
        prop_assert!((eos.sound_speed(rho) - c).abs() <= 8.0 * f64::EPSILON * c);
        // Pressure is increasing in density.
        prop_assert!(eos.pressure(rho * (1.0 + 1e-9)) > eos.pressure(rho));
    }
}
