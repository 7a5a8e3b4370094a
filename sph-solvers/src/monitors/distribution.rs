//! How evenly the particles of a moving frame are spread: the smallest distance between two
//! particles, the spread of their volumes and of their density ([`distribution`]), and the
//! least-squares slope of a sampled history ([`slope`], a decay rate from `ln E(t)`).

use sph_kernel::{CellList, Domain, Real, State};

/// How evenly the particles are spread at one time of the run.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct DistributionSample {
    /// Time.
    pub t: f64,
    /// Smallest distance between two particles over the initial spacing.
    pub min_spacing: f64,
    /// Standard deviation of the particle volumes over their mean.
    pub volume_std: f64,
    /// Density spread `(max rho - min rho) / rho0`.
    pub density_variation: f64,
}

/// The distribution measures of `s` at time `t` in `domain` (minimum image across its
/// periodic axes), `dx` the initial spacing and `rho0` the reference density.
pub fn distribution<T: Real, const D: usize>(
    t: f64,
    s: &State<T, D>,
    domain: &Domain<T, D>,
    dx: T,
    rho0: f64,
) -> DistributionSample {
    let cells = CellList::new(domain, &s.x, dx * T::lit(1.5));
    let mut min2 = f64::INFINITY;
    for (i, xi) in s.x.iter().enumerate() {
        cells.for_each_candidate(xi, |j| {
            if j != i {
                min2 = min2.min(domain.delta(xi, &s.x[j]).norm2().to_f64_());
            }
        });
    }
    let n = s.len() as f64;
    let vol: Vec<f64> = s.vol.iter().map(|v| v.to_f64_()).collect();
    let mean = vol.iter().sum::<f64>() / n;
    let var = vol.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n;
    DistributionSample {
        t,
        min_spacing: min2.sqrt() / dx.to_f64_(),
        volume_std: var.sqrt() / mean,
        density_variation: density_spread(s, rho0),
    }
}

/// `(max rho - min rho) / rho0` over the particles of `s`.
pub fn density_spread<T: Real, const D: usize>(s: &State<T, D>, rho0: f64) -> f64 {
    let (lo, hi) = (0..s.len()).fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), i| {
        let r = (s.mass[i] / s.vol[i]).to_f64_();
        (lo.min(r), hi.max(r))
    });
    (hi - lo) / rho0
}

/// Least-squares slope of `y` against `x`.
pub fn slope(xy: &[(f64, f64)]) -> f64 {
    let n = xy.len() as f64;
    let (sx, sy) = xy.iter().fold((0.0, 0.0), |(a, b), (x, y)| (a + x, b + y));
    let (mx, my) = (sx / n, sy / n);
    let (num, den) = xy.iter().fold((0.0, 0.0), |(a, b), (x, y)| {
        (a + (x - mx) * (y - my), b + (x - mx) * (x - mx))
    });
    num / den
}

#[cfg(test)]
mod tests {
    use super::*;
    use sph_kernel::Vector;

    #[test]
    fn a_lattice_has_unit_spacing_and_no_spread_and_a_line_has_its_slope() {
        let m = 6;
        let dx = 1.0 / m as f64;
        let x: Vec<Vector<f64, 2>> = (0..m * m)
            .map(|k| Vector([((k % m) as f64 + 0.5) * dx, ((k / m) as f64 + 0.5) * dx]))
            .collect();
        let mut rho = vec![1.0; m * m];
        rho[3] = 1.02;
        let s = State::from_primitive(x, vec![dx * dx; m * m], &rho, &vec![Vector::zero(); m * m]);
        let domain = Domain::periodic(Vector([0.0, 0.0]), Vector([1.0, 1.0]));
        let d = distribution(0.5, &s, &domain, dx, 1.0);
        assert!((d.min_spacing - 1.0).abs() < 1e-12 && d.volume_std < 1e-12, "{d:?}");
        assert!((d.density_variation - 0.02).abs() < 1e-12, "{d:?}");
        assert!((slope(&[(0.0, 1.0), (1.0, -1.0), (2.0, -3.0)]) + 2.0).abs() < 1e-12);
    }
}
