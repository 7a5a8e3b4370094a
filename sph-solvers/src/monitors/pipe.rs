//! Section monitors of a circular pipe along x in 3D (axis `y = z = 0`): area-weighted section
//! means, the radial profile of a field averaged ring by ring, the centreline value of a
//! profile, and the friction of the pipe, the 3D counterpart of
//! [`channel_friction`](super::section::channel_friction).
//!
//! The particles of a body-fitted pipe cross-section ([`sph_boundaries::Pipe`]) have unequal
//! areas from ring to ring, so the section means here weight each particle by its volume as
//! well as by the axial hat `1 - |x - s|/dx` of [`super::section`]: the mean over the disk,
//! not over the particles.

use super::section::Friction;
use sph_kernel::{Real, State, Vector};

/// Volume-and-hat-weighted mean of `f(i)` over the section `x[axis] = s` (hat width `dx`),
/// over particles `0..n`. `None` when no particle lies within `dx` of the section.
pub fn weighted_section_mean<T: Real, const D: usize>(
    x: &[Vector<T, D>],
    vol: &[T],
    n: usize,
    axis: usize,
    s: T,
    dx: T,
    f: impl Fn(usize) -> T,
) -> Option<T> {
    let (mut num, mut den) = (T::zero(), T::zero());
    for i in 0..n {
        let w = (T::one() - (x[i][axis] - s).abs() / dx) * vol[i];
        if w > T::zero() {
            num += w * f(i);
            den += w;
        }
    }
    (den > T::zero()).then(|| num / den)
}

/// Radial profile of `f` across the section `x = s` of a pipe along x: the particles within
/// `dx` of the section are grouped by their radius `sqrt(y^2 + z^2)` (to `dx/100`, one group
/// per ring of a body-fitted set) and averaged with the weights of
/// [`weighted_section_mean`]. Returns `(r, mean)` pairs sorted by radius.
pub fn ring_profile<T: Real>(
    x: &[Vector<T, 3>],
    vol: &[T],
    n: usize,
    s: T,
    dx: T,
    f: impl Fn(usize) -> T,
) -> Vec<(T, T)> {
    let mut rows: Vec<(T, T, T)> = Vec::new(); // (radius, sum w f, sum w)
    let tol = dx * T::lit(0.01);
    for i in 0..n {
        let w = (T::one() - (x[i][0] - s).abs() / dx) * vol[i];
        if w <= T::zero() {
            continue;
        }
        let r = (x[i][1] * x[i][1] + x[i][2] * x[i][2]).sqrt();
        match rows.iter_mut().find(|row| (row.0 - r).abs() < tol) {
            Some(row) => {
                row.1 += w * f(i);
                row.2 += w;
            }
            None => rows.push((r, w * f(i), w)),
        }
    }
    let mut out: Vec<(T, T)> = rows.into_iter().map(|(r, a, b)| (r, a / b)).collect();
    out.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap_or(core::cmp::Ordering::Equal));
    out
}

/// The value on the axis of a radial profile sorted by radius ([`ring_profile`]): `a` of the
/// curve `a + b r^2` through its two innermost points, exact for the Hagen-Poiseuille parabola
/// (the innermost point itself when it lies on the axis, or when it is the only one). `None`
/// for an empty profile.
pub fn centreline<T: Real>(profile: &[(T, T)]) -> Option<T> {
    match profile {
        [] => None,
        [(_, u)] => Some(*u),
        [(r1, u1), (r2, u2), ..] => {
            let (a, b) = (*r1 * *r1, *r2 * *r2);
            Some((*u1 * b - *u2 * a) / (b - a))
        }
    }
}

/// The friction measurement of a pipe ([`pipe_friction`]); its `u_centre` is the
/// [`centreline`] of the [`ring_profile`] at the window's middle.
pub type PipeFriction<T> = Friction<T>;

/// Measures [`PipeFriction`] in a pipe of diameter `diameter` along x with the flow along x,
/// over the particles `0..n` of `s` (axial hat width `dx`); `pressure(i)` is the pressure of
/// particle `i`. `None` when a section has no particle within `dx`.
///
/// The momentum balance of the fluid between the sections is `(p1 - p2) A - F_wall = (M2 -
/// M1) A`, `M` the section mean of `rho u^2`: the weakly compressible fluid speeds up along
/// the pressure drop as its density falls (by about `Ma^2`), and in a developing flow its
/// profile sharpens; both raise `M` and cost pressure that is not wall friction, so `f_D`
/// takes `dp_friction = (p1 - p2) - (M2 - M1)`.
///
/// `flux` is the window's mean mass flux `rho v` where the caller has it (the mass flow rate
/// that the pair fluxes carry, over the section's area, `SphAle::mass_flux_through`); then
/// `f_D = dp_friction / L * D * 2 rho / flux^2`, with `rho` the window's mean density. Without
/// it `v` is the window's volume mean of `u`, which on a ring lattice reads below the mass
/// that passes by about 2 % at 8 particles across.
#[allow(clippy::too_many_arguments)]
pub fn pipe_friction<T: Real>(
    s: &State<T, 3>,
    n: usize,
    dx: T,
    diameter: T,
    x1: T,
    length: T,
    pressure: impl Fn(usize) -> T,
    flux: Option<T>,
) -> Option<PipeFriction<T>> {
    let x2 = x1 + length;
    let mean = |at: T, f: &dyn Fn(usize) -> T| weighted_section_mean(&s.x, &s.vol, n, 0, at, dx, f);
    let p1 = mean(x1, &pressure)?;
    let p2 = mean(x2, &pressure)?;
    let rho_u2 = |i: usize| s.mom[i][0] * s.mom[i][0] / (s.mass[i] * s.vol[i]);
    let m1 = mean(x1, &rho_u2)?;
    let m2 = mean(x2, &rho_u2)?;
    let v = super::section::region_mean(&s.x, &s.vol, n, 0, x1, x2, |i| s.mom[i][0] / s.mass[i])?;
    let rho = super::section::region_mean(&s.x, &s.vol, n, 0, x1, x2, |i| s.mass[i] / s.vol[i])?;
    let mid = x1 + T::lit(0.5) * length;
    let u_centre = centreline(&ring_profile(&s.x, &s.vol, n, mid, dx, |i| s.mom[i][0] / s.mass[i]))?;
    let dp_static = p1 - p2;
    let dp_friction = dp_static - (m2 - m1);
    let rho_v = flux.unwrap_or(rho * v);
    let f_d = dp_friction / length * diameter / (T::lit(0.5) * rho_v * rho_v / rho);
    Some(Friction {
        dp_static,
        dp_friction,
        f_d,
        u_centre,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use sph_boundaries::Pipe;
    use sph_kernel::WendlandC4;

    #[test]
    fn hagen_poiseuille_fields_give_the_analytic_friction_and_profile() {
        // A body-fitted pipe of unit diameter carrying the exact Hagen-Poiseuille field
        // u = 2U (1 - 4 r^2) at uniform density with the pressure p = -G x, G = 32 mu U: every
        // monitor has its closed form (the ring means of u are point values of each ring).
        let pipe = Pipe::<f64> {
            length: 4.0,
            diameter: 1.0,
            resolution: 12,
            h_over_dx: 1.5,
            inlet_velocity: 1.0,
            outlet_pressure: 0.0,
            inlet_rho0: None,
            periodic: true,
        };
        let set = pipe.build::<WendlandC4>().unwrap();
        let (rho0, u, mu) = (2.0, 0.5, 0.01);
        let g = 32.0 * mu * u;
        let exact = |x: &Vector<f64, 3>| 2.0 * u * (1.0 - 4.0 * (x[1] * x[1] + x[2] * x[2]));
        let v: Vec<Vector<f64, 3>> = set.x.iter().map(|x| Vector([exact(x), 0.0, 0.0])).collect();
        let n = set.n_active;
        let s = State::from_primitive(set.x.clone(), set.vol.clone(), &vec![rho0; n], &v);
        let m = pipe_friction(&s, n, set.dx, 1.0, 1.5, 2.0, |i| -g * set.x[i][0], None).unwrap();
        assert!((m.dp_static - 2.0 * g).abs() < 1e-12, "{m:?}");
        assert!((m.dp_friction - 2.0 * g).abs() < 1e-12, "{m:?}");
        // The rings carry u at their mid radius, where r^2 is below its mean over the annulus
        // by dx^2/4: the volume-weighted mean velocity is U (1 + 2 dx^2), and f_D falls short
        // of 64/Re by its square.
        let re = rho0 * u / mu;
        let v = u * (1.0 + 2.0 * set.dx * set.dx);
        assert!((m.f_d - 64.0 / re * (u / v).powi(2)).abs() < 1e-12, "{m:?}");
        // Given the exact flux, f_D is 64/Re.
        let exact_flux = pipe_friction(&s, n, set.dx, 1.0, 1.5, 2.0, |i| -g * set.x[i][0], Some(rho0 * u)).unwrap();
        assert!((exact_flux.f_d - 64.0 / re).abs() < 1e-12, "{exact_flux:?}");
        assert!((m.u_centre - 2.0 * u).abs() < 1e-12, "{m:?}");
        let profile = ring_profile(&s.x, &s.vol, n, 2.5, set.dx, |i| s.mom[i][0] / s.mass[i]);
        assert_eq!(profile.len(), 6);
        for (r, ur) in &profile {
            assert!((ur - 2.0 * u * (1.0 - 4.0 * r * r)).abs() < 1e-12);
        }
        // The section mean of a field linear in x is exact between the slices.
        let p = weighted_section_mean(&s.x, &s.vol, n, 0, 1.53, set.dx, |i| 3.0 * s.x[i][0]).unwrap();
        assert!((p - 4.59).abs() < 1e-12, "{p}");
        assert!(pipe_friction(&s, n, set.dx, 1.0, 3.5, 2.0, |_| 0.0, None).is_none());
        assert_eq!(centreline::<f64>(&[]), None);
        assert_eq!(centreline(&[(0.0, 3.0), (0.1, 2.0)]), Some(3.0));
    }
}
