//! Wall boundary elements along lines and closed polylines (2D), with outward normals.

use sph_kernel::{Real, Vector, Walls};

/// Elements of width `spacing` along the segment `a -> b`, each at the centre of its sub-segment,
/// with unit normal `normal` (pointing out of the fluid) and area equal to its width.
pub fn segment<T: Real>(a: Vector<T, 2>, b: Vector<T, 2>, spacing: T, normal: Vector<T, 2>) -> Walls<T, 2> {
    let len = (b - a).norm();
    let n = (len / spacing).round().to_f64_().max(1.0) as usize;
    let ds = len / T::from_usize(n);
    let t = (b - a) / len;
    let nn = normal / normal.norm();
    let mut w = Walls::none();
    for k in 0..n {
        let x = a + t * ((T::from_usize(k) + T::lit(0.5)) * ds);
        w.push(x, nn, ds);
    }
    w
}
