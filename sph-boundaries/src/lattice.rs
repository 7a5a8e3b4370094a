//! Particle lattices: cell-centred Cartesian sets in boxes.

use sph_kernel::{Real, Vector};

/// Cell centres of a Cartesian lattice of `n[k]` cells of width `dx` along each axis, starting at
/// `lo`; positions are ordered with axis 0 fastest.
pub fn cartesian<T: Real, const D: usize>(lo: Vector<T, D>, n: [usize; D], dx: T) -> Vec<Vector<T, D>> {
    let total: usize = n.iter().product();
    let mut out = Vec::with_capacity(total);
    for m in 0..total {
        let mut rem = m;
        let x = Vector::from_fn(|k| {
            let c = rem % n[k];
            rem /= n[k];
            lo[k] + (T::from_usize(c) + T::lit(0.5)) * dx
        });
        out.push(x);
    }
    out
}

/// A fully periodic box `[lo, lo + n dx)` filled with a cell-centred lattice.
#[derive(Clone, Debug)]
pub struct PeriodicBox<T, const D: usize> {
    /// Particle positions.
    pub x: Vec<Vector<T, D>>,
    /// Particle volumes (`dx^D`).
    pub vol: Vec<T>,
    /// The periodic domain.
    pub domain: sph_kernel::Domain<T, D>,
    /// Lattice spacing.
    pub dx: T,
}

impl<T: Real, const D: usize> PeriodicBox<T, D> {
    /// `n` particles per side of a box of side `length` with lower corner at the origin.
    pub fn new(length: T, n: usize) -> Self {
        assert!(n > 0, "a periodic box needs at least one particle per side");
        let dx = length / T::from_usize(n);
        let x = cartesian(Vector::zero(), [n; D], dx);
        let vol = vec![dx.powi(D as i32); x.len()];
        let domain = sph_kernel::Domain::periodic(Vector::zero(), Vector::splat(length));
        PeriodicBox { x, vol, domain, dx }
    }
}
