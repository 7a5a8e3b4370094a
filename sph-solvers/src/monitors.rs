//! Monitors over particle fields: section averages, region averages and profiles.
//!
//! A section `x[axis] = s` is sampled by linear (hat) weights `1 - |x - s|/dx` over the
//! particles within one spacing of it, which on a lattice is exact linear interpolation between
//! the two columns that bracket the section.

use sph_kernel::{Real, Vector};

/// Mean of `f(i)` over the section `x[axis] = s`, with hat weights of width `dx`, over particles
/// `0..n`. `None` when no particle lies within `dx` of the section.
pub fn section_mean<T: Real, const D: usize>(
    x: &[Vector<T, D>],
    n: usize,
    axis: usize,
    s: T,
    dx: T,
    f: impl Fn(usize) -> T,
) -> Option<T> {
    let (mut num, mut den) = (T::zero(), T::zero());
    for (i, xi) in x.iter().enumerate().take(n) {
        let w = T::one() - (xi[axis] - s).abs() / dx;
        if w > T::zero() {
            num += w * f(i);
            den += w;
        }
    }
    (den > T::zero()).then(|| num / den)
}

/// Volume-weighted mean of `f(i)` over particles `0..n` with `lo <= x[axis] <= hi`.
pub fn region_mean<T: Real, const D: usize>(
    x: &[Vector<T, D>],
    vol: &[T],
    n: usize,
    axis: usize,
    lo: T,
    hi: T,
    f: impl Fn(usize) -> T,
) -> Option<T> {
    let (mut num, mut den) = (T::zero(), T::zero());
    for i in 0..n {
        let xi = x[i][axis];
        if xi >= lo && xi <= hi {
            num += vol[i] * f(i);
            den += vol[i];
        }
    }
    (den > T::zero()).then(|| num / den)
}

/// Profile of `f` across the section `x[axis] = s`: particles within `dx` of the section are
/// grouped by their coordinate along `across` (to a tolerance of `dx/100`) and hat-averaged.
/// Returns `(coordinate, value)` pairs sorted by coordinate.
pub fn section_profile<T: Real, const D: usize>(
    x: &[Vector<T, D>],
    n: usize,
    axis: usize,
    across: usize,
    s: T,
    dx: T,
    f: impl Fn(usize) -> T,
) -> Vec<(T, T)> {
    let mut rows: Vec<(T, T, T)> = Vec::new(); // (coordinate, sum w f, sum w)
    let tol = dx * T::lit(0.01);
    for (i, xi) in x.iter().enumerate().take(n) {
        let w = T::one() - (xi[axis] - s).abs() / dx;
        if w <= T::zero() {
            continue;
        }
        let y = xi[across];
        match rows.iter_mut().find(|r| (r.0 - y).abs() < tol) {
            Some(r) => {
                r.1 += w * f(i);
                r.2 += w;
            }
            None => rows.push((y, w * f(i), w)),
        }
    }
    let mut out: Vec<(T, T)> = rows.into_iter().map(|(y, a, b)| (y, a / b)).collect();
    out.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap_or(core::cmp::Ordering::Equal));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn section_mean_interpolates_a_linear_field_exactly() {
        // Lattice columns at x = 0.05, 0.15, ...; a field linear in x is recovered exactly at a
        // section between columns (round-off tolerance).
        let dx = 0.1;
        let x: Vec<Vector<f64, 2>> = (0..100)
            .map(|k| Vector([((k % 10) as f64 + 0.5) * dx, ((k / 10) as f64 + 0.5) * dx]))
            .collect();
        let f = |i: usize| 3.0 * x[i][0] + 1.0;
        let m = section_mean(&x, x.len(), 0, 0.42, dx, f).unwrap();
        assert!((m - (3.0 * 0.42 + 1.0)).abs() < 1e-12, "{m}");
        let prof = section_profile(&x, x.len(), 0, 1, 0.42, dx, |i| x[i][1] * x[i][1]);
        assert_eq!(prof.len(), 10);
        for (y, v) in prof {
            assert!((v - y * y).abs() < 1e-12);
        }
        assert!(section_mean(&x, x.len(), 0, 5.0, dx, f).is_none());
    }
}
