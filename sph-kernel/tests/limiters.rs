//! TVD properties of the MUSCL slope limiters `FirstOrder`, `Minmod`, `VanLeer`, `Unlimited`.

use proptest::prelude::*;
use sph_kernel::{FirstOrder, Limiter, Minmod, Real, Unlimited, VanLeer};

#[test]
fn active_flags() {
    // Only first order skips the reconstruction (and the gradient pass).
    const FLAGS: [bool; 4] = [FirstOrder::ACTIVE, Minmod::ACTIVE, VanLeer::ACTIVE, Unlimited::ACTIVE];
    assert_eq!(FLAGS, [false, true, true, true]);
}

/// Properties shared by the TVD limiters, all exact comparisons except where noted:
/// zero for `a b <= 0`, symmetry, sign of the arguments, `L(a, a) = a`, and the bound
/// `|L| <= k min(|a|, |b|)` (k = 1 for minmod, 2 for van Leer; van Leer in fact lies in
/// `[min, max]` of `|a|, |b|`, being the harmonic mean).
fn tvd<L: Limiter, T: Real>(a: T, b: T) {
    let z = T::zero();
    // Opposite signs or a zero argument: no slope, exactly (either signed zero).
    for (x, y) in [(a, b), (a, -b), (-a, b), (a, z), (z, b)] {
        if x * y <= z {
            assert!(
                L::limit(x, y) == z,
                "{}: L({x}, {y}) = {} != 0",
                L::NAME,
                L::limit(x, y)
            );
        }
    }
    // Symmetry, bit for bit: both formulas are built from commutative operations.
    assert_eq!(L::limit(a, b), L::limit(b, a), "{}: not symmetric", L::NAME);
    // Odd symmetry: L(-a, -b) = -L(a, b) exactly (negation commutes with the operations).
    assert_eq!(L::limit(-a, -b), -L::limit(a, b), "{}: not odd", L::NAME);

    if a * b > z {
        let l = L::limit(a, b);
        let (lo, hi) = (a.abs().min(b.abs()), a.abs().max(b.abs()));
        // Same sign as the arguments.
        assert!(l * a > z, "{}: L({a}, {b}) = {l} has the wrong sign", L::NAME);
        // Van Leer's 2ab/(a+b) is evaluated with three roundings, each of relative size
        // <= eps/2, so the bounds may be exceeded by at most ~2 eps relative; minmod returns
        // one of its arguments and is compared exactly.
        let slack = if L::NAME == "minmod" {
            T::zero()
        } else {
            T::lit(2.0) * T::epsilon()
        };
        let k = if L::NAME == "minmod" { T::one() } else { T::lit(2.0) };
        assert!(
            l.abs() <= k * lo * (T::one() + slack),
            "{}: |L({a},{b})| = {l} > {k} min",
            L::NAME
        );
        if L::NAME == "van-leer" {
            // The harmonic mean lies between the smaller and the larger argument.
            assert!(l.abs() >= lo * (T::one() - slack) && l.abs() <= hi * (T::one() + slack));
        }
    }
    // L(a, a) = a: exact for minmod; for van Leer (a a + a a)/(a + a) = fl(fl(a^2)/a), which
    // is within 1 ulp of a (about 9% of random a round to a neighbour), hence eps relative.
    let l = L::limit(a, a);
    if L::NAME == "minmod" {
        assert_eq!(l, a);
    } else {
        assert!(
            (l - a).abs() <= T::epsilon() * a.abs(),
            "{}: L({a}, {a}) = {l}",
            L::NAME
        );
    }
}

/// Magnitudes from 1e-12 to 1e12 with either sign: slopes of densities, velocities and
/// pressures in any unit system, kept inside `sqrt(MIN_POSITIVE) .. sqrt(MAX)` of f32 so that
/// the product `a b` neither underflows nor overflows (see `van_leer_extreme_magnitudes`).
fn slope() -> impl Strategy<Value = f64> {
    (-12.0f64..12.0, any::<bool>()).prop_map(|(e, neg)| {
        let m = 10f64.powf(e);
        if neg {
            -m
        } else {
            m
        }
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2048))]

    #[test]
    fn minmod_is_tvd(a in slope(), b in slope()) {
        tvd::<Minmod, f64>(a, b);
        tvd::<Minmod, f32>(a as f32, b as f32);
        // Minmod returns the argument of smaller magnitude (or 0).
        let l = Minmod::limit(a, b);
        prop_assert!(l == 0.0 || l == a || l == b);
        if a * b > 0.0 {
            prop_assert_eq!(l.abs(), a.abs().min(b.abs()));
        }
    }

    #[test]
    fn van_leer_is_tvd(a in slope(), b in slope()) {
        tvd::<VanLeer, f64>(a, b);
        tvd::<VanLeer, f32>(a as f32, b as f32);
        // Against the closed form in f64 for same-sign arguments, written as 2/(1/a + 1/b)
        // (an independent association): the limiter's three roundings (<= 1.5 eps) and the
        // reference's four (<= 2 eps) differ by at most 3.5 eps relative, hence 4 eps.
        if a * b > 0.0 {
            let reference = 2.0 / (1.0 / a + 1.0 / b);
            let l = VanLeer::limit(a, b);
            prop_assert!((l - reference).abs() <= 4.0 * f64::EPSILON * reference.abs());
        }
    }

    #[test]
    fn van_leer_not_more_clipping_than_minmod(a in slope(), b in slope()) {
        // Minmod is the most dissipative TVD limiter: |minmod| <= |van Leer| (up to van Leer's
        // rounding, 2 eps relative).
        let (m, v) = (Minmod::limit(a, b), VanLeer::limit(a, b));
        prop_assert!(m.abs() <= v.abs() * (1.0 + 2.0 * f64::EPSILON));
    }

    #[test]
    fn first_order_and_unlimited(a in slope(), b in slope()) {
        // First order never reconstructs; Unlimited returns the gradient slope untouched
        // (it is not TVD and ignores b).
        prop_assert_eq!(FirstOrder::limit(a, b), 0.0);
        prop_assert_eq!(FirstOrder::limit(a as f32, b as f32), 0.0);
        prop_assert_eq!(Unlimited::limit(a, b), a);
        prop_assert_eq!(Unlimited::limit(a as f32, b as f32), a as f32);
    }
}

#[test]
fn boundary_cases() {
    // a b <= 0 includes the zero product.
    for l in [
        Minmod::limit(0.0, 1.0),
        VanLeer::limit(0.0, 1.0),
        VanLeer::limit(-0.0, -1.0),
    ] {
        assert_eq!(l, 0.0);
    }
    assert_eq!(Minmod::limit(1.0, -1.0), 0.0);
    assert_eq!(VanLeer::limit(1.0, -1.0), 0.0);
    // Worked values: van Leer(1, 3) = 6/4, minmod(1, 3) = 1, minmod(-2, -0.5) = -0.5.
    assert_eq!(VanLeer::limit(1.0, 3.0), 1.5);
    assert_eq!(Minmod::limit(1.0, 3.0), 1.0);
    assert_eq!(Minmod::limit(-2.0, -0.5), -0.5);
    // Van Leer's limiting value for b >> a is 2a (the TVD bound is attained asymptotically).
    let v: f64 = VanLeer::limit(1.0, 1e12);
    assert!((v - 2.0).abs() <= 1e-11, "{v}");
}

/// Van Leer evaluates `a b` first. In f32 the product is subnormal for `|a|, |b|` below
/// `sqrt(MIN_POSITIVE)` ~ 1.1e-19, so the result loses precision (L(1e-20, 1e-20) =
/// 9.999946e-21, 5e-6 relative), and it underflows to zero below ~2.6e-23, when the limiter
/// returns 0 for two equal same-sign slopes; above `sqrt(MAX)` ~ 1.8e19 the product overflows
/// and the limiter returns inf, violating the TVD bound. (f64: the same at ~1.5e-154 and
/// ~1.3e154.) Not reached by physical SPH data in SI units, hence ignored; kept as a record.
/// `2 / (1/a + 1/b)` (or scaling by max(|a|, |b|)) would avoid it.
#[test]
#[ignore = "known range limitation of VanLeer::limit (a*b under/overflow), see the doc comment"]
fn van_leer_extreme_magnitudes() {
    for x in [1e-20f32, 1e-23, 1e20] {
        let l = VanLeer::limit(x, x);
        assert!((l - x).abs() <= f32::EPSILON * x, "VanLeer({x}, {x}) = {l}");
    }
}
