//! Open boundaries as ghost buffers: a velocity inlet and a non-reflecting pressure outlet.
//!
//! Ghost particles sit outside the fluid, within one kernel support of the boundary plane.
//! Before every flux evaluation, [`OpenBoundaries::impose`] gives each ghost the state of the
//! fluid at its mirror point (Shepard interpolation over the active particles), then applies
//! the acoustic characteristic conditions of `method.md` section 5.2, with `n` the outward
//! normal and `Z = rho c`:
//!
//! - velocity inlet (or mass-flux inlet, `v_b = v_in rho0 / rho`): `v_b = v_in`, and the outgoing invariant `p + Z u_n` carried from the
//!   fluid fixes `p_b = p_int + Z (u_n,int - u_n,b)`; the Riemann solver at the interface then
//!   returns exactly `u* = v_in . n`;
//! - pressure outlet (non-reflecting for plane waves): the outgoing invariant is extrapolated
//!   and the incoming one `w- = p_out - Z u_ref` is set from the far field, applied to the
//!   section-averaged state so that the velocity profile passes through unchanged:
//!   `p_b = p_int + (W+ + w-)/2 - <p_int>`, `u_n,b = u_n,int + (W+ - w-)/(2Z) - <u_n,int>`.

use sph_kernel::{Boundary, Kernel, Primitives, Real, Vector};

/// What an open boundary imposes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum OpenKind<T, const D: usize> {
    /// Prescribed velocity (acoustically a reflecting condition; waves leave at the outlet).
    VelocityInlet {
        /// The imposed velocity.
        velocity: Vector<T, D>,
    },
    /// Prescribed mass flux `rho0 v_in`: the velocity `v_in rho0 / rho` follows the local
    /// density, so that the Reynolds number `rho0 U H / mu` is exact for a weakly compressible
    /// fluid whose inlet density rises with the pressure needed to drive the flow.
    MassFluxInlet {
        /// Velocity at the reference density.
        velocity: Vector<T, D>,
        /// Reference density.
        rho0: T,
    },
    /// Prescribed far-field pressure, non-reflecting for plane acoustic waves.
    PressureOutlet {
        /// Far-field pressure.
        pressure: T,
        /// Far-field velocity used in the incoming characteristic (the bulk outflow velocity).
        reference_velocity: Vector<T, D>,
    },
}

/// One open boundary: a plane, the ghosts behind it and their donor stencils.
#[derive(Clone, Debug)]
pub struct OpenZone<T, const D: usize> {
    /// The condition.
    pub kind: OpenKind<T, D>,
    /// A point on the boundary plane.
    pub point: Vector<T, D>,
    /// Unit normal pointing out of the fluid.
    pub normal: Vector<T, D>,
    /// Ghost particle indices.
    pub ghosts: Vec<usize>,
    /// For each ghost, the active particles and Shepard weights interpolating at its mirror point.
    pub donors: Vec<Vec<(usize, T)>>,
}

/// A set of open boundaries, implementing [`Boundary`] for the operator.
#[derive(Clone, Debug, Default)]
pub struct OpenBoundaries<T, const D: usize> {
    /// The zones.
    pub zones: Vec<OpenZone<T, D>>,
}

impl<T: Real, const D: usize> OpenZone<T, D> {
    /// Builds a zone: ghosts are `ghosts` (indices into `x`), donors are searched among the
    /// active particles `0..n_active` within the kernel support of each mirror point.
    #[allow(clippy::too_many_arguments)]
    pub fn new<K: Kernel>(
        kind: OpenKind<T, D>,
        point: Vector<T, D>,
        normal: Vector<T, D>,
        ghosts: Vec<usize>,
        x: &[Vector<T, D>],
        h: &[T],
        n_active: usize,
    ) -> Result<Self, String> {
        let normal = normal / normal.norm();
        let mut donors = Vec::with_capacity(ghosts.len());
        for &g in &ghosts {
            let depth = (x[g] - point).dot(&normal);
            let mirror = x[g] - normal * (depth + depth);
            let rc = K::radius(h[g]);
            let mut list = Vec::new();
            let mut total = T::zero();
            for (j, xj) in x.iter().enumerate().take(n_active) {
                let r = (*xj - mirror).norm();
                if r < rc {
                    let w = K::w::<T, D>(r, h[g]);
                    if w > T::zero() {
                        list.push((j, w));
                        total += w;
                    }
                }
            }
            if list.is_empty() {
                return Err(format!(
                    "ghost particle {g} has no fluid particle within one kernel support of its mirror point"
                ));
            }
            for e in &mut list {
                e.1 /= total;
            }
            donors.push(list);
        }
        Ok(OpenZone {
            kind,
            point,
            normal,
            ghosts,
            donors,
        })
    }
}

impl<T: Real, const D: usize> Boundary<T, D> for OpenBoundaries<T, D> {
    fn impose(&mut self, _t: T, _x: &[Vector<T, D>], _n_active: usize, prim: &mut Primitives<T, D>) {
        for z in &self.zones {
            let m = z.ghosts.len();
            if m == 0 {
                continue;
            }
            // Interior state at each mirror point.
            let mut interior: Vec<(T, Vector<T, D>, T, T)> = Vec::with_capacity(m);
            for d in &z.donors {
                let (mut rho, mut v, mut p, mut c) = (T::zero(), Vector::zero(), T::zero(), T::zero());
                for &(j, w) in d {
                    rho += prim.rho[j] * w;
                    v += prim.v[j] * w;
                    p += prim.p[j] * w;
                    c += prim.c[j] * w;
                }
                interior.push((rho, v, p, c));
            }
            match z.kind {
                OpenKind::VelocityInlet { velocity } => {
                    let un_b = velocity.dot(&z.normal);
                    for (k, &g) in z.ghosts.iter().enumerate() {
                        let (rho, v, p, c) = interior[k];
                        let zi = rho * c;
                        let pb = p + zi * (v.dot(&z.normal) - un_b);
                        set(prim, g, pb, velocity, rho, p, c);
                    }
                }
                OpenKind::MassFluxInlet { velocity, rho0 } => {
                    for (k, &g) in z.ghosts.iter().enumerate() {
                        let (rho, v, p, c) = interior[k];
                        let vb = velocity * (rho0 / rho);
                        let zi = rho * c;
                        let pb = p + zi * (v.dot(&z.normal) - vb.dot(&z.normal));
                        set(prim, g, pb, vb, rho, p, c);
                    }
                }
                OpenKind::PressureOutlet {
                    pressure,
                    reference_velocity,
                } => {
                    let inv = T::one() / T::from_usize(m);
                    let (mut pm, mut um, mut zm) = (T::zero(), T::zero(), T::zero());
                    for &(rho, v, p, c) in &interior {
                        pm += p * inv;
                        um += v.dot(&z.normal) * inv;
                        zm += rho * c * inv;
                    }
                    let w_out = pm + zm * um;
                    let w_in = pressure - zm * reference_velocity.dot(&z.normal);
                    let pb_mean = T::lit(0.5) * (w_out + w_in);
                    let ub_mean = (w_out - w_in) / (zm + zm);
                    for (k, &g) in z.ghosts.iter().enumerate() {
                        let (rho, v, p, c) = interior[k];
                        let pb = p + pb_mean - pm;
                        let vb = v + z.normal * (ub_mean - um);
                        set(prim, g, pb, vb, rho, p, c);
                    }
                }
            }
        }
    }
}

/// Writes a ghost's state; density and sound speed follow the pressure change linearly
/// (`d rho = dp / c^2`), which is exact to second order for any barotropic EOS.
#[inline]
fn set<T: Real, const D: usize>(prim: &mut Primitives<T, D>, g: usize, pb: T, vb: Vector<T, D>, rho: T, p: T, c: T) {
    prim.p[g] = pb;
    prim.rho[g] = rho + (pb - p) / (c * c);
    prim.c[g] = c;
    prim.v[g] = vb;
}
