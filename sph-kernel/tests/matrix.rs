//! `Matrix` inverse and determinant in 2D and 3D.

use proptest::prelude::*;
use sph_kernel::{Matrix, Real, Vector};

fn from_rows<T: Real, const D: usize>(e: &[f64]) -> Matrix<T, D> {
    Matrix(core::array::from_fn(|a| Vector::from_fn(|b| T::lit(e[a * D + b]))))
}

/// Infinity norm (largest absolute row sum), in f64.
fn norm_inf<T: Real, const D: usize>(m: &Matrix<T, D>) -> f64 {
    m.0.iter()
        .map(|r| r.0.iter().map(|x| x.abs().to_f64_()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// Largest entry of `|m - identity|`.
fn dist_to_identity<T: Real, const D: usize>(m: &Matrix<T, D>) -> f64 {
    let mut e: f64 = 0.0;
    for a in 0..D {
        for b in 0..D {
            let id = if a == b { 1.0 } else { 0.0 };
            e = e.max((m.0[a].0[b].to_f64_() - id).abs());
        }
    }
    e
}

/// A well-conditioned matrix: `s (A + (D+1) I)` with A's entries in [-1, 1] and s in
/// [1e-3, 1e3]. Each row is then strictly diagonally dominant by a margin >= s
/// (diagonal >= D s, off-diagonal sum <= (D-1) s), so Varah's bound gives
/// `||M^-1||_inf <= 1/s`, and `||M||_inf <= (2D+1) s`: the condition number is at most 2D+1.
fn well_conditioned<const D: usize>() -> impl Strategy<Value = (Vec<f64>, f64)> {
    (proptest::collection::vec(-1.0f64..1.0, D * D), -3.0f64..3.0).prop_map(|(mut e, ls)| {
        let s = 10f64.powf(ls);
        for a in 0..D {
            e[a * D + a] += (D + 1) as f64;
        }
        (e.into_iter().map(|x| x * s).collect(), s)
    })
}

/// `M M^-1 = M^-1 M = I` and `(M^-1)^-1 = M`.
fn check_inverse<T: Real, const D: usize>(e: &[f64]) {
    let m: Matrix<T, D> = from_rows(e);
    let inv = m.inverse().expect("a well-conditioned matrix must be invertible");
    // Backward error of the cofactor inverse: every entry of `M X - I` is a sum of D products
    // of entries computed with O(D) roundings each, i.e. |M X - I| <~ c D eps kappa with
    // kappa <= 2D+1 = 7 in 3D; c D = 64 covers the constant generously (f64: 1e-13,
    // f32: 5e-5), independent of the scale s, which cancels in M X.
    let kappa = (2 * D + 1) as f64;
    let tol = 64.0 * T::epsilon().to_f64_() * kappa;
    let left = dist_to_identity(&inv.mul_mat(&m));
    let right = dist_to_identity(&m.mul_mat(&inv));
    assert!(
        left <= tol && right <= tol,
        "D={D}: |M^-1 M - I| = {left:e}, |M M^-1 - I| = {right:e}"
    );
    // Inverting twice returns M, to the same relative accuracy (relative to ||M||).
    let back = inv
        .inverse()
        .expect("the inverse of a well-conditioned matrix is invertible");
    let scale = norm_inf(&m);
    for a in 0..D {
        for b in 0..D {
            let d = (back.0[a].0[b] - m.0[a].0[b]).abs().to_f64_();
            assert!(
                d <= tol * scale,
                "D={D}: (M^-1)^-1 differs from M by {d:e} at ({a},{b})"
            );
        }
    }
}

/// `det(A B) = det(A) det(B)` for arbitrary (not necessarily well-conditioned) matrices.
fn check_det_product<const D: usize>(ea: &[f64], eb: &[f64]) {
    let (a, b): (Matrix<f64, D>, Matrix<f64, D>) = (from_rows(ea), from_rows(eb));
    let lhs = a.mul_mat(&b).det();
    let rhs = a.det() * b.det();
    // A determinant of a D x D matrix computed in floating point is off by at most
    // ~ D * D! * eps * prod(row sums of |M|) <= 18 eps ||M||_inf^D (D = 3); the product AB
    // adds D eps |A||B| per entry. With ||AB|| <= ||A|| ||B||, both sides are within
    // ~ 40 eps (||A|| ||B||)^D of the exact value: 100 eps (||A|| ||B||)^D is safe.
    // (An absolute bound is needed: det may be arbitrarily close to zero.)
    let tol = 100.0 * f64::EPSILON * (norm_inf(&a) * norm_inf(&b)).powi(D as i32);
    assert!(
        (lhs - rhs).abs() <= tol,
        "D={D}: det(AB) = {lhs}, det A det B = {rhs}, tol {tol:e}"
    );
}

fn entries<const D: usize>() -> impl Strategy<Value = Vec<f64>> {
    proptest::collection::vec(-1.0f64..1.0, D * D)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn inverse_2d((e, _s) in well_conditioned::<2>()) {
        check_inverse::<f64, 2>(&e);
        check_inverse::<f32, 2>(&e);
    }

    #[test]
    fn inverse_3d((e, _s) in well_conditioned::<3>()) {
        check_inverse::<f64, 3>(&e);
        check_inverse::<f32, 3>(&e);
    }

    #[test]
    fn det_of_product_2d(a in entries::<2>(), b in entries::<2>()) {
        check_det_product::<2>(&a, &b);
    }

    #[test]
    fn det_of_product_3d(a in entries::<3>(), b in entries::<3>()) {
        check_det_product::<3>(&a, &b);
    }

    #[test]
    fn det_transpose_and_scaling_3d(e in entries::<3>(), s in 0.1f64..10.0) {
        // det(M^T) = det(M): the cofactor expansion of M^T is a re-association of the same
        // six products, so they agree to ~18 eps ||M||^3 (with ||M||_inf <= 3: 1e-13).
        let m: Matrix<f64, 3> = from_rows(&e);
        prop_assert!((m.transpose().det() - m.det()).abs() <= 1e-13);
        // det(s M) = s^3 det(M), to the same bound scaled by s^3.
        let scaled = m.scale(s).det();
        prop_assert!((scaled - s.powi(3) * m.det()).abs() <= 1e-13 * s.powi(3));
    }

    #[test]
    fn rank_deficient_has_no_inverse(r0 in entries::<3>(), al in -1.0f64..1.0, be in -1.0f64..1.0, s in -3.0f64..3.0) {
        // Third row = al * row0 + be * row1: singular. Its computed determinant is round-off,
        // at most ~30 eps scale^3 (six rounded triple products plus the rounding of the
        // combined row), below the inverse's threshold 1e3 eps scale^3 at any scale.
        let s = 10f64.powf(s);
        let mut e: Vec<f64> = r0[..6].iter().map(|x| x * s).collect();
        for k in 0..3 {
            e.push(al * e[k] + be * e[3 + k]);
        }
        let m: Matrix<f64, 3> = from_rows(&e);
        prop_assert!(m.inverse().is_none(), "singular {m:?} inverted, det = {}", m.det());
        // The same in 2D with a multiple of the first row.
        let m2: Matrix<f64, 2> = from_rows(&[e[0], e[1], al * e[0], al * e[1]]);
        prop_assert!(m2.inverse().is_none(), "singular {m2:?} inverted");
    }
}

#[test]
fn identity_and_known_values() {
    let id: Matrix<f64, 3> = Matrix::identity();
    assert_eq!(id.det(), 1.0);
    assert_eq!(id.inverse(), Some(id));
    // det [[2, 1], [1, 3]] = 5, inverse [[3, -1], [-1, 2]] / 5 (exact in binary except 1/5).
    let m: Matrix<f64, 2> = from_rows(&[2.0, 1.0, 1.0, 3.0]);
    assert_eq!(m.det(), 5.0);
    let inv = m.inverse().unwrap();
    let expected = [[0.6, -0.2], [-0.2, 0.4]];
    for (row, exp_row) in inv.0.iter().zip(expected) {
        for (x, e) in row.0.iter().zip(exp_row) {
            // Each entry is one product with the rounded 1/5, compared with a rounded decimal
            // literal: three roundings of eps/2, so <= 1.5 eps relative to |entry| <= 0.6.
            assert!((x - e).abs() <= 2.0 * f64::EPSILON * 0.6, "{x} vs {e}");
        }
    }
    // A 3D matrix with integer inverse: [[1, 2, 0], [0, 1, 0], [0, 0, 2]] (det 2).
    let m: Matrix<f64, 3> = from_rows(&[1.0, 2.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 2.0]);
    assert_eq!(m.det(), 2.0);
    let inv = m.inverse().unwrap();
    let expected: Matrix<f64, 3> = from_rows(&[1.0, -2.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.5]);
    assert_eq!(inv, expected);
}
