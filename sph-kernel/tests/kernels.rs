//! Properties of the smoothing kernels (`WendlandC4`, `WendlandC2`, `CubicSpline`) through the
//! `Kernel` trait, for `D` in {1, 2, 3} and `T` in {`f32`, `f64`}.
//!
//! Every check is instantiated by the `kernel_tests!` macro at the bottom, one `#[test]` per
//! kernel, scalar type, dimension and property, so a failure names the exact combination.

use proptest::prelude::*;
use sph_kernel::{CubicSpline, Kernel, Real, Vector, WendlandC2, WendlandC4};
use std::f64::consts::PI;

/// Smoothing lengths used throughout: a unit one and two that exercise the `h^D` scaling
/// (one small, one large, neither a power of two so that `r / h` really rounds).
const HS: [f64; 3] = [1.0, 0.013, 2.7];

/// Picks a tolerance by scalar type.
fn pick<T: Real>(single: f64, double: f64) -> f64 {
    if core::mem::size_of::<T>() == 4 {
        single
    } else {
        double
    }
}

fn w<K: Kernel, T: Real, const D: usize>(r: f64, h: f64) -> f64 {
    K::w::<T, D>(T::lit(r), T::lit(h)).to_f64_()
}

/// The 8-point Gauss-Legendre rule on [-1, 1] (exact for polynomials of degree <= 15).
const GL8: [(f64, f64); 8] = [
    (-0.960_289_856_497_536_3, 0.101_228_536_290_376_26),
    (-0.796_666_477_413_626_7, 0.222_381_034_453_374_5),
    (-0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (-0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (0.796_666_477_413_626_7, 0.222_381_034_453_374_5),
    (0.960_289_856_497_536_3, 0.101_228_536_290_376_26),
];

/// Area of the unit-radius sphere `S^{D-1}` times `r^{D-1}`: 2, 2 pi r, 4 pi r^2.
fn shell(d: usize, r: f64) -> f64 {
    match d {
        1 => 2.0,
        2 => 2.0 * PI * r,
        _ => 4.0 * PI * r * r,
    }
}

/// (a) `int_{R^D} W dV = 1` by radial composite Gauss-Legendre quadrature on `[0, SUPPORT h]`.
fn check_normalisation<K: Kernel, T: Real, const D: usize>() {
    // 64 panels; the panel boundaries include q = 1 (the cubic spline's knot), so on every
    // panel the integrand `W(r) r^{D-1}` is a polynomial of degree <= 8 + 2 = 10 in r and the
    // 8-point rule is exact: in f64 the only error is round-off (~64 * 8 terms * 1e-16), so
    // 1e-12 is a safe bound. In f32 each W value carries a relative error of a few f32 ulps
    // (~1e-7, from sigma, h^D, the shape polynomial and the rounding of r itself), which the
    // positive-weight quadrature passes to the integral unchanged (observed: <= 1.1e-7 in
    // f32, <= 1.3e-15 in f64): 1e-6 for f32 leaves a ~10x margin.
    let tol = pick::<T>(1e-6, 1e-12);
    let panels = 64;
    for h in HS {
        let rmax = K::SUPPORT * h;
        let dr = rmax / panels as f64;
        let mut integral = 0.0;
        for p in 0..panels {
            let mid = (p as f64 + 0.5) * dr;
            for (x, wt) in GL8 {
                let r = mid + 0.5 * dr * x;
                integral += 0.5 * dr * wt * w::<K, T, D>(r, h) * shell(D, r);
            }
        }
        assert!(
            (integral - 1.0).abs() <= tol,
            "{} D={D} h={h}: int W = {integral}, |err| = {:e} > {tol:e}",
            K::NAME,
            (integral - 1.0).abs()
        );
    }
}

/// Decodes the flat index `idx` of an `n^D` grid into a multi-index.
fn multi_index<const D: usize>(mut idx: usize, n: usize) -> [usize; D] {
    let mut m = [0; D];
    for mk in m.iter_mut() {
        *mk = idx % n;
        idx /= n;
    }
    m
}

/// Tensor-product midpoint sums over `[-SUPPORT h, SUPPORT h]^D` of `grad_k W` and of
/// `x_k grad_k W` (no sum over k), with `grad W = dW/dr x / r` computed in `T`.
///
/// The grid is shifted by a non-symmetric fraction of a cell so that `int grad W = 0` is not
/// obtained for free from the mirror symmetry of the nodes but has to come from the quadrature.
fn grid_moments<K: Kernel, T: Real, const D: usize>(h: f64, n: usize) -> ([f64; D], [f64; D]) {
    const SHIFT: [f64; 3] = [0.313_7, 0.271_8, 0.141_4];
    let half = K::SUPPORT * h;
    let dx = 2.0 * half / n as f64;
    let dv = dx.powi(D as i32);
    let (mut grad, mut moment) = ([0.0; D], [0.0; D]);
    let ht = T::lit(h);
    for idx in 0..n.pow(D as u32) {
        let m = multi_index::<D>(idx, n);
        let x: Vector<T, D> = Vector::from_fn(|k| T::lit(-half + (m[k] as f64 + 0.5 + SHIFT[k]) * dx));
        let r = x.norm();
        if r >= T::lit(K::SUPPORT) * ht {
            continue;
        }
        let dw = K::dw_dr::<T, D>(r, ht);
        for k in 0..D {
            let g = dw * x[k] / r;
            grad[k] += g.to_f64_() * dv;
            moment[k] += (x[k] * g).to_f64_() * dv;
        }
    }
    (grad, moment)
}

/// Grid resolution per dimension: enough cells per h that the midpoint rule is converged well
/// below the tolerance of `check_gradient_moments`, but at most ~2e6 evaluations in 3D.
fn grid_cells(d: usize) -> usize {
    match d {
        1 => 4000,
        2 => 600,
        _ => 120,
    }
}

/// (b) `int grad_k W dV = 0` and the first-moment identity `int x_k grad_k W dV = -1`
/// (integration by parts: `int x_k d_k W = [x_k W] - int W = -1`, the boundary term vanishing
/// by compact support).
fn check_gradient_moments<K: Kernel, T: Real, const D: usize>() {
    // The midpoint rule on a shifted lattice converges like `dx^(s+1+(D-1)/2)` for an
    // integrand whose s-th derivative jumps across a sphere (Poisson summation), and the
    // kernels are smooth enough (C2 to C4 at r = 2h) that at the resolutions of `grid_cells`
    // (dx = h/1000, h/150, h/30) the quadrature error is tiny: the largest observed f64 error
    // is 5e-9 (cubic spline, 3D; Wendland C4 is at 6e-12). The f64 tolerance 1e-7 keeps a 20x
    // margin while still catching e.g. a 1e-6 error in sigma or a wrong sign/power in dW/dr.
    // In f32 each term carries a (partly systematic) relative error of a few f32 ulps from
    // sigma, h^(D+1), the shape polynomial and r itself; the sums are accumulated in f64, so
    // the error is ~ 3 ulps = 4e-7 at worst (observed <= 6e-8): tolerance 1e-6.
    // The gradient integral carries the same error relative to its scale
    // `int |grad W| ~ 1/h`, hence the comparison of `h * int grad W` with the same bound.
    let tol = pick::<T>(1e-6, 1e-7);
    for h in [1.0, 0.013] {
        let (grad, moment) = grid_moments::<K, T, D>(h, grid_cells(D));
        for k in 0..D {
            assert!(
                grad[k].abs() * h <= tol,
                "{} D={D} h={h}: int d_{k} W = {:e} (scaled by h), tol {tol:e}",
                K::NAME,
                grad[k] * h
            );
            assert!(
                (moment[k] + 1.0).abs() <= tol,
                "{} D={D} h={h}: int x_{k} d_{k} W = {}, expected -1 (tol {tol:e})",
                K::NAME,
                moment[k]
            );
        }
    }
}

/// (c) `dw_dr` agrees with a central finite difference of `w`.
fn check_derivative<K: Kernel, T: Real, const D: usize>() {
    // Step `delta = eps^(1/3) h` balances truncation `delta^2/6 max|W'''|` against rounding
    // `~ eps max|W| / delta`. With `S = sigma/h^(D+1)` the natural scale of W', `max|f'''| <= 15`
    // for the three shapes (15 for WendlandC2, 12.6 for C4, 4.5 for the spline) and `max f = 1`,
    // the two add to at most `(15/6 + a few) eps^(2/3) S`; the bound `20 eps^(2/3) S` (f64:
    // 7e-10 S, f32: 5e-4 S) keeps a safety factor of ~3 over that estimate (the observed
    // worst case is 20% of the bound, WendlandC2 near q = 0). The difference is taken over the
    // actually represented step `rp - rm`, so the rounding of `r +- delta` does not enter.
    let eps = T::epsilon().to_f64_();
    let tol_unit = 20.0 * eps.powf(2.0 / 3.0);
    for h in HS {
        let ht = T::lit(h);
        let delta = T::lit(eps.cbrt() * h);
        let scale = K::sigma(D) / h.powi(D as i32 + 1);
        // q from 0.01 to 1.99, including the spline's knot q = 1.
        for i in 1..=199 {
            let r = T::lit(0.01 * i as f64 * h);
            let (rp, rm) = (r + delta, r - delta);
            let fd = (K::w::<T, D>(rp, ht) - K::w::<T, D>(rm, ht)).to_f64_() / (rp - rm).to_f64_();
            let exact = K::dw_dr::<T, D>(r, ht).to_f64_();
            assert!(
                (fd - exact).abs() <= tol_unit * scale,
                "{} D={D} h={h} q={}: dw_dr = {exact}, central difference = {fd}",
                K::NAME,
                0.01 * i as f64
            );
        }
    }
}

/// (d) Compact support: `W` and `dW/dr` are exactly zero at and beyond `SUPPORT h`; `W > 0`
/// and `dW/dr < 0` inside (for `r > 0`), `dW/dr(0) = 0`.
fn check_support<K: Kernel, T: Real, const D: usize>() {
    for h in HS {
        let ht = T::lit(h);
        let edge = T::lit(K::SUPPORT) * ht;
        assert_eq!(K::radius(ht), edge, "radius() must be SUPPORT * h");
        // At the edge, at the next representable value above it, and well beyond.
        let beyond = [edge, edge.next_up_(), edge * T::lit(1.5), edge * T::lit(1e6)];
        for r in beyond {
            assert!(K::w::<T, D>(r, ht) == T::zero(), "{} W({r}) != 0 at r >= 2h", K::NAME);
            assert!(
                K::dw_dr::<T, D>(r, ht) == T::zero(),
                "{} dW({r}) != 0 at r >= 2h",
                K::NAME
            );
        }
        // Inside: q = 0, 1/512, ..., 2 - 1/512 (at 2 - 1/512 the smallest value, (1/1024)^6 in
        // WendlandC4, is ~1e-18 sigma/h^D and still a normal number in f32).
        for i in 0..1024 {
            let r = T::lit(i as f64 / 512.0 * h);
            let wv = K::w::<T, D>(r, ht);
            assert!(wv > T::zero(), "{} D={D} h={h}: W({r}) = {wv} not positive", K::NAME);
            let dw = K::dw_dr::<T, D>(r, ht);
            if i == 0 {
                assert!(dw == T::zero(), "{}: dW/dr(0) = {dw}, not 0", K::NAME);
            } else {
                assert!(dw < T::zero(), "{} D={D} h={h}: dW/dr({r}) = {dw} >= 0", K::NAME);
            }
        }
    }
}

/// `W(0, h) = sigma_D / h^D shape(0)`, and `sigma_D` equals the value from the literature
/// (Dehnen & Aly 2012 for the Wendland kernels with support 2h, Monaghan 1992 for the spline).
fn check_origin<K: Kernel, T: Real, const D: usize>(reference_sigma: [f64; 3]) {
    // Exact comparisons where the computation is literally the same; the literature constants
    // are compared to 1 f64 ulp-ish (4e-16) as they are written differently (e.g. 9/(4 pi)).
    let s = K::sigma(D);
    assert!(
        (s - reference_sigma[D - 1]).abs() <= 4e-16 * s,
        "{} sigma({D}) = {s}",
        K::NAME
    );
    assert_eq!(K::shape(T::zero()), T::one(), "{}: shape(0) != 1", K::NAME);
    for h in HS {
        let ht = T::lit(h);
        let expected = T::lit(s) / ht.powi(D as i32) * K::shape(T::zero());
        assert_eq!(K::w::<T, D>(T::zero(), ht), expected, "{} D={D} h={h}", K::NAME);
    }
}

/// The next representable value above a positive float (for the "just beyond" support test).
trait NextUp {
    fn next_up_(self) -> Self;
}
impl<T: Real> NextUp for T {
    fn next_up_(self) -> Self {
        // Round-trips through the concrete type (both conversions are exact).
        if core::mem::size_of::<T>() == 4 {
            let x = self.to_f64_() as f32;
            T::lit(f32::from_bits(x.to_bits() + 1) as f64)
        } else {
            let x = self.to_f64_();
            T::lit(f64::from_bits(x.to_bits() + 1))
        }
    }
}

const SIGMA_C4: [f64; 3] = [27.0 / 32.0, 9.0 / (4.0 * PI), 495.0 / (256.0 * PI)];
const SIGMA_C2: [f64; 3] = [3.0 / 4.0, 7.0 / (4.0 * PI), 21.0 / (16.0 * PI)];
const SIGMA_SPLINE: [f64; 3] = [2.0 / 3.0, 10.0 / (7.0 * PI), 1.0 / PI];

macro_rules! dim_tests {
    ($K:ty, $T:ty, $D:literal, $sigma:expr) => {
        #[test]
        fn normalisation() {
            check_normalisation::<$K, $T, $D>();
        }
        #[test]
        fn gradient_integral_and_first_moment() {
            check_gradient_moments::<$K, $T, $D>();
        }
        #[test]
        fn derivative_matches_central_difference() {
            check_derivative::<$K, $T, $D>();
        }
        #[test]
        fn compact_support() {
            check_support::<$K, $T, $D>();
        }
        #[test]
        fn value_at_origin() {
            check_origin::<$K, $T, $D>($sigma);
        }
    };
}

macro_rules! type_tests {
    ($K:ty, $T:ty, $sigma:expr) => {
        mod d1 {
            use super::*;
            dim_tests!($K, $T, 1, $sigma);
        }
        mod d2 {
            use super::*;
            dim_tests!($K, $T, 2, $sigma);
        }
        mod d3 {
            use super::*;
            dim_tests!($K, $T, 3, $sigma);
        }
    };
}

macro_rules! kernel_tests {
    ($name:ident, $K:ty, $sigma:expr) => {
        mod $name {
            use super::*;
            mod single {
                use super::*;
                type_tests!($K, f32, $sigma);
            }
            mod double {
                use super::*;
                type_tests!($K, f64, $sigma);
            }
        }
    };
}

kernel_tests!(wendland_c4, WendlandC4, SIGMA_C4);
kernel_tests!(wendland_c2, WendlandC2, SIGMA_C2);
kernel_tests!(cubic_spline, CubicSpline, SIGMA_SPLINE);

/// (e) For a pair (i, j): `grad_i W_ij = dW/dr(r_ij) (x_i - x_j)/r_ij` is exactly antisymmetric
/// and `W_ij` exactly symmetric. Both hold bit for bit: `x_j - x_i` is the exact negation of
/// `x_i - x_j` in IEEE arithmetic, so `r_ij` and `r_ji` have the same bits, and the products
/// and quotients then differ only in sign. The gradient also points from j to i or vanishes
/// (`dW/dr <= 0`), i.e. `grad_i W_ij . (x_i - x_j) <= 0`.
fn pair_properties<K: Kernel, const D: usize>(xi: [f64; D], xj: [f64; D], h: f64) {
    let (xi, xj) = (Vector(xi), Vector(xj));
    let (dij, dji) = (xi - xj, xj - xi);
    let (rij, rji) = (dij.norm(), dji.norm());
    if rij == 0.0 {
        return;
    }
    assert_eq!(rij, rji);
    let gi = dij * (K::dw_dr::<f64, D>(rij, h) / rij);
    let gj = dji * (K::dw_dr::<f64, D>(rji, h) / rji);
    assert_eq!(gj, -gi, "{}: grad_j W_ji != -grad_i W_ij", K::NAME);
    assert_eq!(K::w::<f64, D>(rij, h), K::w::<f64, D>(rji, h));
    assert!(
        gi.dot(&dij) <= 0.0,
        "{}: gradient points away from the neighbour",
        K::NAME
    );
}

fn coords<const D: usize>() -> impl Strategy<Value = [f64; D]> {
    proptest::array::uniform::<_, D>(-1.0f64..1.0)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn pair_gradient_antisymmetric_2d(xi in coords::<2>(), xj in coords::<2>(), h in 0.05f64..1.5) {
        pair_properties::<WendlandC4, 2>(xi, xj, h);
        pair_properties::<WendlandC2, 2>(xi, xj, h);
        pair_properties::<CubicSpline, 2>(xi, xj, h);
    }

    #[test]
    fn pair_gradient_antisymmetric_3d(xi in coords::<3>(), xj in coords::<3>(), h in 0.05f64..1.5) {
        pair_properties::<WendlandC4, 3>(xi, xj, h);
        pair_properties::<WendlandC2, 3>(xi, xj, h);
        pair_properties::<CubicSpline, 3>(xi, xj, h);
    }
}
