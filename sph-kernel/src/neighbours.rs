//! Cell-list neighbour search with periodic images (counting sort into CSR, 3^D cells).

use crate::{Real, Vector};
use alloc::vec;
use alloc::vec::Vec;

/// The computational box: bounds and which axes are periodic.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Domain<T, const D: usize> {
    /// Lower corner.
    pub lo: Vector<T, D>,
    /// Upper corner.
    pub hi: Vector<T, D>,
    /// Periodic axes; a periodic axis has period `hi - lo`.
    pub periodic: [bool; D],
}

impl<T: Real, const D: usize> Domain<T, D> {
    /// A box with no periodic axis.
    pub fn open(lo: Vector<T, D>, hi: Vector<T, D>) -> Self {
        Domain {
            lo,
            hi,
            periodic: [false; D],
        }
    }
    /// A fully periodic box.
    pub fn periodic(lo: Vector<T, D>, hi: Vector<T, D>) -> Self {
        Domain {
            lo,
            hi,
            periodic: [true; D],
        }
    }
    /// The same box rounded to precision `U` (through `f64`, which is exact from `T`).
    pub fn cast<U: Real>(&self) -> Domain<U, D> {
        Domain {
            lo: self.lo.cast(),
            hi: self.hi.cast(),
            periodic: self.periodic,
        }
    }
    /// Minimum-image difference `a - b`.
    #[inline(always)]
    pub fn delta(&self, a: &Vector<T, D>, b: &Vector<T, D>) -> Vector<T, D> {
        let mut d = *a - *b;
        for k in 0..D {
            if self.periodic[k] {
                let l = self.hi[k] - self.lo[k];
                let dk = d[k];
                d[k] = dk - l * round_near(dk / l);
            }
        }
        d
    }
    /// Wraps a position into the box along periodic axes.
    #[inline]
    pub fn wrap(&self, x: &Vector<T, D>) -> Vector<T, D> {
        let mut y = *x;
        for k in 0..D {
            if self.periodic[k] {
                let l = self.hi[k] - self.lo[k];
                y[k] = self.lo[k] + (y[k] - self.lo[k]) - l * ((y[k] - self.lo[k]) / l).floor();
            }
        }
        y
    }
}

/// `q.round()` (half away from zero), the same bits, without the library call for the
/// quotients of a minimum image (`|q| < 1.5`, points within one period): the moving frames
/// take a minimum image per candidate pair at every evaluation.
#[inline(always)]
fn round_near<T: Real>(q: T) -> T {
    let a = q.abs();
    if a < T::lit(0.5) {
        // Zero with the sign of `q`, as `round` gives.
        q * T::zero()
    } else if a < T::lit(1.5) {
        if q > T::zero() {
            T::one()
        } else {
            -T::one()
        }
    } else {
        q.round()
    }
}

/// A uniform grid of cells holding point indices (CSR), for radius queries.
#[derive(Clone, Debug)]
pub struct CellList<T, const D: usize> {
    domain: Domain<T, D>,
    origin: Vector<T, D>,
    size: Vector<T, D>,
    dims: [usize; D],
    start: Vec<u32>,
    items: Vec<u32>,
}

impl<T: Real, const D: usize> CellList<T, D> {
    /// Bins `points` into cells at least `cell` wide. Along periodic axes the cells tile the
    /// period exactly; along open axes they cover the points' bounding box.
    pub fn new(domain: &Domain<T, D>, points: &[Vector<T, D>], cell: T) -> Self {
        assert!(cell > T::zero() && cell.is_finite(), "cell size must be positive");
        let mut origin = Vector::zero();
        let mut size = Vector::zero();
        let mut dims = [1usize; D];
        for k in 0..D {
            if domain.periodic[k] {
                let l = domain.hi[k] - domain.lo[k];
                let n = (l / cell).floor().to_f64_().max(1.0) as usize;
                origin[k] = domain.lo[k];
                size[k] = l / T::from_usize(n);
                dims[k] = n;
            } else {
                let (mut lo, mut hi) = (T::infinity(), T::neg_infinity());
                for p in points {
                    lo = lo.min(p[k]);
                    hi = hi.max(p[k]);
                }
                if points.is_empty() {
                    lo = T::zero();
                    hi = T::zero();
                }
                let n = ((hi - lo) / cell).floor().to_f64_().max(0.0) as usize + 1;
                origin[k] = lo;
                size[k] = cell;
                dims[k] = n;
            }
        }
        let ncell: usize = dims.iter().product();
        let mut cl = CellList {
            domain: *domain,
            origin,
            size,
            dims,
            start: vec![0; ncell + 1],
            items: Vec::new(),
        };
        let ids: Vec<usize> = points.iter().map(|p| cl.cell_of(p)).collect();
        for &c in &ids {
            cl.start[c + 1] += 1;
        }
        for c in 0..ncell {
            cl.start[c + 1] += cl.start[c];
        }
        let mut fill = cl.start.clone();
        cl.items = vec![0; points.len()];
        for (i, &c) in ids.iter().enumerate() {
            cl.items[fill[c] as usize] = i as u32;
            fill[c] += 1;
        }
        cl
    }

    #[inline]
    fn coord(&self, p: &Vector<T, D>, k: usize) -> isize {
        let mut x = p[k];
        if self.domain.periodic[k] {
            x = self.domain.wrap(p)[k];
        }
        let c = ((x - self.origin[k]) / self.size[k]).floor().to_f64_() as isize;
        c.clamp(0, self.dims[k] as isize - 1)
    }

    #[inline]
    fn cell_of(&self, p: &Vector<T, D>) -> usize {
        let mut idx = 0;
        for k in (0..D).rev() {
            idx = idx * self.dims[k] + self.coord(p, k) as usize;
        }
        idx
    }

    /// Calls `f(j)` for every stored point `j` in the cells that a ball of radius at most one
    /// cell width around `x` can touch (each point at most once; the caller checks the distance).
    pub fn for_each_candidate(&self, x: &Vector<T, D>, mut f: impl FnMut(usize)) {
        let centre: [isize; D] = core::array::from_fn(|k| self.coord(x, k));
        let mut cells: [usize; 27] = [usize::MAX; 27];
        let mut ncells = 0;
        let total = 3usize.pow(D as u32);
        'outer: for m in 0..total {
            let mut rem = m;
            let mut idx = 0usize;
            let mut stride = 1usize;
            for k in 0..D {
                let off = (rem % 3) as isize - 1;
                rem /= 3;
                let mut c = centre[k] + off;
                let n = self.dims[k] as isize;
                if self.domain.periodic[k] {
                    c = c.rem_euclid(n);
                } else if c < 0 || c >= n {
                    continue 'outer;
                }
                idx += c as usize * stride;
                stride *= self.dims[k];
            }
            if !cells[..ncells].contains(&idx) {
                cells[ncells] = idx;
                ncells += 1;
            }
        }
        for &c in &cells[..ncells] {
            for &j in &self.items[self.start[c] as usize..self.start[c + 1] as usize] {
                f(j as usize);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::round_near;
    use alloc::vec;

    #[test]
    fn the_inline_rounding_is_the_library_rounding_bit_for_bit() {
        let mut q = vec![0.0, -0.0, 0.5, -0.5, 1.5, -1.5, 2.5, 1e300, f64::INFINITY];
        for base in [0.5f64, 1.5] {
            for s in [1.0, -1.0] {
                let x = s * base;
                q.extend([f64::from_bits(x.to_bits() - 1), x, f64::from_bits(x.to_bits() + 1)]);
            }
        }
        q.extend((0..2000).map(|k| (k as f64 - 1000.0) * 1.7e-3));
        assert!(round_near(f64::NAN).is_nan());
        for x in q.into_iter().filter(|x| !x.is_nan()) {
            assert_eq!(round_near(x).to_bits(), x.round().to_bits(), "{x:e}");
            assert_eq!(
                round_near(x as f32).to_bits(),
                (x as f32).round().to_bits(),
                "{x:e} in f32"
            );
        }
    }
}
