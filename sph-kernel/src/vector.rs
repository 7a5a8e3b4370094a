//! Small fixed-size vectors and matrices over `[T; D]`, for `D` in 1..=3.

use crate::Real;
use core::ops::{Add, AddAssign, Div, Index, IndexMut, Mul, Neg, Sub, SubAssign};

/// A `D`-dimensional vector.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(transparent)]
pub struct Vector<T, const D: usize>(pub [T; D]);

impl<T: Real, const D: usize> Default for Vector<T, D> {
    fn default() -> Self {
        Self::zero()
    }
}

impl<T: Real, const D: usize> Vector<T, D> {
    /// The zero vector.
    #[inline(always)]
    pub fn zero() -> Self {
        Vector([T::zero(); D])
    }
    /// A vector with every component equal to `a`.
    #[inline(always)]
    pub fn splat(a: T) -> Self {
        Vector([a; D])
    }
    /// The unit vector along axis `k`.
    #[inline(always)]
    pub fn unit(k: usize) -> Self {
        let mut v = Self::zero();
        v.0[k] = T::one();
        v
    }
    /// Builds a vector from a function of the component index.
    #[inline(always)]
    pub fn from_fn(f: impl FnMut(usize) -> T) -> Self {
        Vector(core::array::from_fn(f))
    }
    /// Dot product.
    #[inline(always)]
    pub fn dot(&self, o: &Self) -> T {
        let mut s = T::zero();
        for k in 0..D {
            s += self.0[k] * o.0[k];
        }
        s
    }
    /// Squared Euclidean norm.
    #[inline(always)]
    pub fn norm2(&self) -> T {
        self.dot(self)
    }
    /// Euclidean norm.
    #[inline(always)]
    pub fn norm(&self) -> T {
        self.norm2().sqrt()
    }
    /// Outer product `self ⊗ o` (row `a`, column `b` is `self[a] * o[b]`).
    #[inline(always)]
    pub fn outer(&self, o: &Self) -> Matrix<T, D> {
        Matrix(core::array::from_fn(|a| Vector::from_fn(|b| self.0[a] * o.0[b])))
    }
    /// True when every component is finite.
    #[inline]
    pub fn is_finite(&self) -> bool {
        self.0.iter().all(|x| x.is_finite())
    }
    /// Largest absolute component.
    #[inline]
    pub fn max_abs(&self) -> T {
        self.0.iter().fold(T::zero(), |m, x| m.max(x.abs()))
    }
    /// The same vector rounded to precision `U` (through `f64`, which is exact from `T`).
    #[inline]
    pub fn cast<U: Real>(&self) -> Vector<U, D> {
        Vector(self.0.map(|x| U::lit(x.to_f64_())))
    }
}

impl<T: Real, const D: usize> Index<usize> for Vector<T, D> {
    type Output = T;
    #[inline(always)]
    fn index(&self, k: usize) -> &T {
        &self.0[k]
    }
}
impl<T: Real, const D: usize> IndexMut<usize> for Vector<T, D> {
    #[inline(always)]
    fn index_mut(&mut self, k: usize) -> &mut T {
        &mut self.0[k]
    }
}
impl<T: Real, const D: usize> Add for Vector<T, D> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Vector::from_fn(|k| self.0[k] + o.0[k])
    }
}
impl<T: Real, const D: usize> Sub for Vector<T, D> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Vector::from_fn(|k| self.0[k] - o.0[k])
    }
}
impl<T: Real, const D: usize> AddAssign for Vector<T, D> {
    #[inline(always)]
    fn add_assign(&mut self, o: Self) {
        for k in 0..D {
            self.0[k] += o.0[k];
        }
    }
}
impl<T: Real, const D: usize> SubAssign for Vector<T, D> {
    #[inline(always)]
    fn sub_assign(&mut self, o: Self) {
        for k in 0..D {
            self.0[k] -= o.0[k];
        }
    }
}
impl<T: Real, const D: usize> Mul<T> for Vector<T, D> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, a: T) -> Self {
        Vector::from_fn(|k| self.0[k] * a)
    }
}
impl<T: Real, const D: usize> Div<T> for Vector<T, D> {
    type Output = Self;
    #[inline(always)]
    fn div(self, a: T) -> Self {
        Vector::from_fn(|k| self.0[k] / a)
    }
}
impl<T: Real, const D: usize> Neg for Vector<T, D> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Vector::from_fn(|k| -self.0[k])
    }
}

/// A `D x D` matrix stored as rows.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(transparent)]
pub struct Matrix<T, const D: usize>(pub [Vector<T, D>; D]);

impl<T: Real, const D: usize> Default for Matrix<T, D> {
    fn default() -> Self {
        Self::zero()
    }
}

impl<T: Real, const D: usize> Matrix<T, D> {
    /// The zero matrix.
    #[inline(always)]
    pub fn zero() -> Self {
        Matrix([Vector::zero(); D])
    }
    /// The matrix of entries `f(row, column)`.
    #[inline(always)]
    pub fn from_fn(mut f: impl FnMut(usize, usize) -> T) -> Self {
        Matrix(core::array::from_fn(|a| Vector::from_fn(|b| f(a, b))))
    }
    /// The identity matrix.
    #[inline(always)]
    pub fn identity() -> Self {
        Matrix(core::array::from_fn(Vector::unit))
    }
    /// Matrix-vector product.
    #[inline(always)]
    pub fn mul_vec(&self, v: &Vector<T, D>) -> Vector<T, D> {
        Vector::from_fn(|a| self.0[a].dot(v))
    }
    /// Transpose.
    #[inline(always)]
    pub fn transpose(&self) -> Self {
        Matrix(core::array::from_fn(|a| Vector::from_fn(|b| self.0[b].0[a])))
    }
    /// Trace.
    #[inline(always)]
    pub fn trace(&self) -> T {
        let mut s = T::zero();
        for a in 0..D {
            s += self.0[a].0[a];
        }
        s
    }
    /// Element-wise sum.
    #[inline(always)]
    pub fn add(&self, o: &Self) -> Self {
        Matrix(core::array::from_fn(|a| self.0[a] + o.0[a]))
    }
    /// Multiplication by a scalar.
    #[inline(always)]
    pub fn scale(&self, s: T) -> Self {
        Matrix(core::array::from_fn(|a| self.0[a] * s))
    }
    /// Matrix product.
    #[inline]
    pub fn mul_mat(&self, o: &Self) -> Self {
        let ot = o.transpose();
        Matrix(core::array::from_fn(|a| Vector::from_fn(|b| self.0[a].dot(&ot.0[b]))))
    }
    /// Determinant (closed form for D = 1, 2, 3).
    pub fn det(&self) -> T {
        let m = |a: usize, b: usize| self.0[a].0[b];
        match D {
            1 => m(0, 0),
            2 => m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0),
            3 => {
                m(0, 0) * (m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1)) - m(0, 1) * (m(1, 0) * m(2, 2) - m(1, 2) * m(2, 0))
                    + m(0, 2) * (m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0))
            }
            _ => panic!("Matrix::det supports D = 1, 2, 3"),
        }
    }
    /// Inverse by cofactors, or `None` when the matrix is singular relative to its scale.
    pub fn inverse(&self) -> Option<Self> {
        let det = self.det();
        let scale = self.0.iter().fold(T::zero(), |s, r| s.max(r.max_abs()));
        let tiny = T::epsilon() * T::lit(1e3) * scale.powi(D as i32);
        if !det.is_finite() || det.abs() <= tiny {
            return None;
        }
        let m = |a: usize, b: usize| self.0[a].0[b];
        let inv_det = T::one() / det;
        let mut r = Self::zero();
        match D {
            1 => r.0[0].0[0] = inv_det,
            2 => {
                r.0[0].0[0] = m(1, 1) * inv_det;
                r.0[0].0[1] = -m(0, 1) * inv_det;
                r.0[1].0[0] = -m(1, 0) * inv_det;
                r.0[1].0[1] = m(0, 0) * inv_det;
            }
            3 => {
                for a in 0..3 {
                    for b in 0..3 {
                        // cofactor of (b, a) gives the adjugate entry (a, b)
                        let (r0, r1) = ((b + 1) % 3, (b + 2) % 3);
                        let (c0, c1) = ((a + 1) % 3, (a + 2) % 3);
                        r.0[a].0[b] = (m(r0, c0) * m(r1, c1) - m(r0, c1) * m(r1, c0)) * inv_det;
                    }
                }
            }
            _ => return None,
        }
        Some(r)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_times_matrix_is_identity_3d() {
        let m: Matrix<f64, 3> = Matrix([
            Vector([2.0, 0.3, -0.1]),
            Vector([0.2, 1.5, 0.4]),
            Vector([-0.3, 0.1, 0.9]),
        ]);
        let p = m.mul_mat(&m.inverse().unwrap());
        for a in 0..3 {
            for b in 0..3 {
                let e = if a == b { 1.0 } else { 0.0 };
                assert!((p.0[a].0[b] - e).abs() < 1e-14);
            }
        }
    }

    #[test]
    fn singular_matrix_has_no_inverse() {
        let m: Matrix<f64, 2> = Matrix([Vector([1.0, 2.0]), Vector([2.0, 4.0])]);
        assert!(m.inverse().is_none());
    }
}
