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
                L::default().limit(x, y) == z,
                "{}: L({x}, {y}) = {} != 0",
                L::NAME,
                L::default().limit(x, y)
            );
        }
    }
    // Symmetry, bit for bit: both formulas are built from commutative operations.
    assert_eq!(
        L::default().limit(a, b),
        L::default().limit(b, a),
        "{}: not symmetric",
        L::NAME
    );
    // Odd symmetry: L(-a, -b) = -L(a, b) exactly (negation commutes with the operations).
    assert_eq!(
        L::default().limit(-a, -b),
        -L::default().limit(a, b),
        "{}: not odd",
        L::NAME
    );

    if a * b > z {
        let l = L::default().limit(a, b);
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
    let l = L::default().limit(a, a);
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
        let l = Minmod.limit(a, b);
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
            let l = VanLeer.limit(a, b);
            prop_assert!((l - reference).abs() <= 4.0 * f64::EPSILON * reference.abs());
        }
    }

    #[test]
    fn van_leer_not_more_clipping_than_minmod(a in slope(), b in slope()) {
        // Minmod is the most dissipative TVD limiter: |minmod| <= |van Leer| (up to van Leer's
        // rounding, 2 eps relative).
        let (m, v) = (Minmod.limit(a, b), VanLeer.limit(a, b));
        prop_assert!(m.abs() <= v.abs() * (1.0 + 2.0 * f64::EPSILON));
    }

    #[test]
    fn first_order_and_unlimited(a in slope(), b in slope()) {
        // First order never reconstructs; Unlimited returns the gradient slope untouched
        // (it is not TVD and ignores b).
        prop_assert_eq!(FirstOrder.limit(a, b), 0.0);
        prop_assert_eq!(FirstOrder.limit(a as f32, b as f32), 0.0);
        prop_assert_eq!(Unlimited.limit(a, b), a);
        prop_assert_eq!(Unlimited.limit(a as f32, b as f32), a as f32);
    }
}

#[test]
fn boundary_cases() {
    // a b <= 0 includes the zero product.
    for l in [
        Minmod.limit(0.0, 1.0),
        VanLeer.limit(0.0, 1.0),
        VanLeer.limit(-0.0, -1.0),
    ] {
        assert_eq!(l, 0.0);
    }
    assert_eq!(Minmod.limit(1.0, -1.0), 0.0);
    assert_eq!(VanLeer.limit(1.0, -1.0), 0.0);
    // Worked values: van Leer(1, 3) = 6/4, minmod(1, 3) = 1, minmod(-2, -0.5) = -0.5.
    assert_eq!(VanLeer.limit(1.0, 3.0), 1.5);
    assert_eq!(Minmod.limit(1.0, 3.0), 1.0);
    assert_eq!(Minmod.limit(-2.0, -0.5), -0.5);
    // Van Leer's limiting value for b >> a is 2a (the TVD bound is attained asymptotically).
    let v: f64 = VanLeer.limit(1.0, 1e12);
    assert!((v - 2.0).abs() <= 1e-11, "{v}");
}

/// Van Leer evaluates `a b` first. In f32 the product is subnormal for `|a|, |b|` below
/// `sqrt(MIN_POSITIVE)` ~ 1.1e-19, underflows to zero below ~2.6e-23 and overflows above
/// `sqrt(MAX)` ~ 1.8e19; there the limiter runs the formula on arguments scaled by a power of
/// two, so that `L(x, x)` stays within an ulp of `x`. (f64 keeps the plain formula, whose
/// range, ~1.5e-154 to ~1.3e154, holds any physical slope.)
#[test]
fn van_leer_extreme_magnitudes() {
    for x in [
        1e-20f32,
        1e-23,
        1e-30,
        1e-37,
        1e20,
        1e30,
        1e38,
        f32::MAX,
        f32::MIN_POSITIVE,
    ] {
        for x in [x, -x] {
            let l = VanLeer.limit(x, x);
            assert!((l - x).abs() <= f32::EPSILON * x.abs(), "VanLeer({x}, {x}) = {l}");
        }
    }
    for x in [1e-150f64, 1e150] {
        let l = VanLeer.limit(x, x);
        assert!((l - x).abs() <= f64::EPSILON * x, "VanLeer({x}, {x}) = {l}");
    }
    // Opposite signs still give zero when the product underflows (to -0) or overflows.
    for (a, b) in [(1e-30f32, -1e-30), (-1e30, 1e30), (f32::MAX, -f32::MAX), (0.0, 1e30)] {
        assert_eq!(VanLeer.limit(a, b), 0.0, "VanLeer({a}, {b})");
    }
    // A NaN stays a NaN, as with the plain formula.
    assert!(VanLeer.limit(f32::NAN, 1.0).is_nan() && VanLeer.limit(-1.0, f64::NAN).is_nan());
}

/// The largest f32 slopes: the harmonic mean of any two of the top 500 floats and 500 more
/// spread over the next 18,500 (where a rounding up could overflow) is finite and within its
/// TVD bounds, up to the ulp by which the roundings of `L(a, a)` may exceed `a`.
#[test]
fn van_leer_near_the_largest_float() {
    let below_max = (0..500).chain((1..=500).map(|k| 500 + 37 * k));
    let top: Vec<f32> = below_max.map(|k| f32::from_bits(f32::MAX.to_bits() - k)).collect();
    for &a in &top {
        for &b in &top {
            let l = VanLeer.limit(a, b);
            let (lo, hi) = (a.min(b), a.max(b));
            assert!(
                l.is_finite() && l >= lo * (1.0 - 2.0 * f32::EPSILON) && l.to_bits() <= hi.to_bits() + 1,
                "VanLeer({a}, {b}) = {l}"
            );
        }
    }
}

/// Slopes of magnitude `10^lo` to `10^hi`, either sign.
fn wide_slope(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo..hi, any::<bool>()).prop_map(|(e, neg)| if neg { -(10f64.powf(e)) } else { 10f64.powf(e) })
}

/// Van Leer at slopes of any magnitude its type handles: symmetric, odd, TVD (between the smaller and the larger
/// argument, never above twice the smaller), and the closed form `2 / (1/a + 1/b)` in f64 to
/// 4 eps.
fn van_leer_wide<T: Real>(a: T, b: T) {
    let l = VanLeer.limit(a, b);
    assert_eq!(l, VanLeer.limit(b, a), "not symmetric");
    assert_eq!(VanLeer.limit(-a, -b), -l, "not odd");
    let z = T::zero();
    if (a > z) != (b > z) {
        assert!(l == z, "L({a}, {b}) = {l} != 0");
        return;
    }
    let (lo, hi) = (a.abs().min(b.abs()), a.abs().max(b.abs()));
    let slack = T::lit(2.0) * T::epsilon();
    assert!(l != z && (l > z) == (a > z), "L({a}, {b}) = {l} has the wrong sign");
    assert!(
        l.abs() >= lo * (T::one() - slack) && l.abs() <= hi * (T::one() + slack),
        "L({a}, {b}) = {l}"
    );
    assert!(l.abs() <= T::lit(2.0) * lo * (T::one() + slack), "L({a}, {b}) = {l}");
    let (a, b) = (a.to_f64_(), b.to_f64_());
    let reference = 2.0 / (1.0 / a + 1.0 / b);
    assert!((l.to_f64_() - reference).abs() <= 4.0 * T::epsilon().to_f64_() * reference.abs());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4096))]

    /// Every normal magnitude in f32, 1e-37 to 1e38; in f64, 1e-150 to 1e150, where the plain
    /// formula's product stays normal.
    #[test]
    fn van_leer_over_the_whole_range(
        (a, b) in (wide_slope(-37.0, 38.0), wide_slope(-37.0, 38.0)),
        (c, d) in (wide_slope(-150.0, 150.0), wide_slope(-150.0, 150.0)),
    ) {
        van_leer_wide(a as f32, b as f32);
        van_leer_wide(c, d);
    }

    /// Where `a b` and `2 a b` are normal, the limiter is the formula as it reads, bit for bit
    /// (so results of normal-range data do not depend on the scaling): slopes of 1e-12 to 1e12
    /// in both types, and of 1e-18 to 1e18 in f32, whose products span most of its range.
    #[test]
    fn van_leer_is_the_plain_formula_in_the_normal_range(
        a in slope(),
        b in slope(),
        (c, d) in (wide_slope(-18.0, 18.0), wide_slope(-18.0, 18.0)),
    ) {
        fn plain<T: Real>(a: T, b: T) -> T {
            let ab = a * b;
            if ab <= T::zero() { T::zero() } else { (ab + ab) / (a + b) }
        }
        prop_assert_eq!(VanLeer.limit(a, b).to_bits(), plain(a, b).to_bits());
        let (a, b) = (a as f32, b as f32);
        prop_assert_eq!(VanLeer.limit(a, b).to_bits(), plain(a, b).to_bits());
        let (c, d) = (c as f32, d as f32);
        prop_assert_eq!(VanLeer.limit(c, d).to_bits(), plain(c, d).to_bits());
    }
}
