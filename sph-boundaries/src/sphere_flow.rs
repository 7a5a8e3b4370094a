//! A sphere in a uniform stream along `+x` (the 3D counterpart of [`crate::BodyFlow`]): an
//! octree of lattice cells refined towards the sphere and its wake, body-fitted spherical
//! shells next to it, a velocity (or non-reflecting) inlet and a pressure outlet at the ends
//! of the stream, and periodic sides in `y` and `z`.
//!
//! The shells and the wall elements come from [`Sphere`]'s equal-area partition with its pole
//! on the stream axis, so that each band of elements lies at one angle from the front
//! stagnation point: the axisymmetric mean of a steady flow is then a mean over a band.

use crate::{BodyFlowSet, Sphere};
use sph_kernel::{Kernel, Real, Vector};

/// A sphere of diameter `diameter` at the origin in a stream along `+x`: fluid in
/// `[-upstream, downstream] x [-width/2, width/2]^2`, periodic in `y` and `z`.
///
/// ```
/// use sph_boundaries::SphereFlow;
/// use sph_kernel::WendlandC4;
/// let scene = SphereFlow { dx: 0.25, levels: 1, ..SphereFlow::<f64>::default() };
/// let set = scene.build::<WendlandC4>().unwrap();
/// // The fluid's volume is the box's less the sphere's, to the lattice's rounding.
/// let (up, down, w) = set.extent;
/// let fluid: f64 = set.vol[..set.n_active].iter().sum();
/// let exact = (up + down) * w * w - std::f64::consts::PI / 6.0;
/// assert!((fluid / exact - 1.0).abs() < 0.01, "{fluid} against {exact}");
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct SphereFlow<T> {
    /// Diameter of the sphere.
    pub diameter: T,
    /// Distance from the sphere's centre to the inlet.
    pub upstream: T,
    /// Distance from the sphere's centre to the outlet.
    pub downstream: T,
    /// Side of the periodic cross-section.
    pub width: T,
    /// Finest spacing, next to the sphere.
    pub dx: T,
    /// Number of coarser levels, each doubling the spacing (0: uniform).
    pub levels: usize,
    /// Thickness of each level's band, in that level's spacings.
    pub band: T,
    /// Length behind the sphere over which the refinement bands are swept downstream.
    pub wake: T,
    /// Smoothing length over spacing (each particle's `h` follows its own spacing).
    pub h_over_dx: T,
    /// Free-stream velocity (along `+x`), imposed at the inlet.
    pub velocity: T,
    /// `None`: a velocity inlet; `Some(tau)`: a non-reflecting inlet relaxing over `tau`.
    pub inlet_relaxation: Option<T>,
    /// Outlet pressure.
    pub outlet_pressure: T,
    /// Body-fitted shells `dx` thick next to the sphere (at least 1); the lattice starts
    /// `layers dx` out.
    pub layers: usize,
}

impl<T: Real> Default for SphereFlow<T> {
    /// A unit sphere 4 diameters from the inlet, 8 from the outlet, in a 6 x 6 cross-section,
    /// at `D/16` with two coarser levels.
    fn default() -> Self {
        SphereFlow {
            diameter: T::one(),
            upstream: T::lit(4.0),
            downstream: T::lit(8.0),
            width: T::lit(6.0),
            dx: T::lit(1.0 / 16.0),
            levels: 2,
            band: T::lit(6.0),
            wake: T::lit(2.0),
            h_over_dx: T::lit(1.5),
            velocity: T::one(),
            inlet_relaxation: None,
            outlet_pressure: T::zero(),
            layers: 4,
        }
    }
}

impl<T: Real> SphereFlow<T> {
    /// The sphere, at the origin.
    pub fn sphere(&self) -> Sphere<T> {
        Sphere {
            centre: Vector::zero(),
            diameter: self.diameter,
        }
    }

    /// Checks the parameters; the message names the bad one.
    pub fn validate(&self) -> Result<(), String> {
        let pos = crate::positive::<T>;
        pos("diameter", self.diameter)?;
        pos("upstream", self.upstream)?;
        pos("downstream", self.downstream)?;
        pos("width", self.width)?;
        pos("dx", self.dx)?;
        pos("band", self.band)?;
        pos("h_over_dx", self.h_over_dx)?;
        pos("velocity", self.velocity)?;
        if !(self.wake.is_finite() && self.wake >= T::zero()) {
            return Err(format!("wake = {} must be finite and not negative", self.wake));
        }
        if !self.outlet_pressure.is_finite() {
            return Err("outlet_pressure must be finite".into());
        }
        if self.levels > 12 {
            return Err(format!("levels = {} is more than 12", self.levels));
        }
        if self.layers == 0 {
            return Err("layers = 0: the sphere needs at least one body-fitted shell".into());
        }
        if self.diameter < T::lit(4.0) * self.dx {
            return Err(format!(
                "dx = {} is coarser than a quarter of the diameter ({}): fewer than 4 particles across the sphere",
                self.dx, self.diameter
            ));
        }
        let reach = self.reach();
        if reach > self.upstream || reach > self.downstream || reach > T::lit(0.5) * self.width {
            return Err(format!(
                "the sphere (diameter {}, with its {} shells and two spacings to spare: {} from its centre) does not \
                 fit inside the box x {}..{}, y and z within +-{}",
                self.diameter,
                self.layers,
                reach,
                -self.upstream,
                self.downstream,
                T::lit(0.5) * self.width
            ));
        }
        Ok(())
    }

    /// How far from its centre the sphere reaches with its shells and two spacings to spare:
    /// the room it needs upstream, downstream and to either side.
    pub fn reach(&self) -> T {
        T::lit(0.5) * self.diameter + T::from_usize(self.layers + 2) * self.dx
    }

    /// Distance from `p` to the sphere swept downstream over the wake length.
    fn swept_distance(&self, p: &Vector<T, 3>) -> T {
        let s = p[0].max(T::zero()).min(self.wake);
        let mut q = *p;
        q[0] -= s;
        q.norm() - T::lit(0.5) * self.diameter
    }

    /// Outer radius of level `l`'s band.
    fn band_edge(&self, l: usize) -> T {
        self.band * self.dx * (T::lit(2.0).powi(l as i32 + 1) - T::one())
    }

    /// Builds the particle set for kernel `K`: fluid particles (finest first in
    /// [`BodyFlowSet::per_level`]), then the inlet's and the outlet's ghosts; `extent` is
    /// `(upstream, downstream, width)` after rounding to the coarsest spacing.
    pub fn build<K: Kernel>(&self) -> Result<BodyFlowSet<T, 3>, String> {
        self.validate()?;
        let bx = crate::stream::StreamBox::new(self.upstream, self.downstream, self.width, self.dx, self.levels);
        let sphere = self.sphere();
        let r = sphere.radius();
        let keep_from = r + (T::from_usize(self.layers) - T::lit(1e-9)) * self.dx;
        let half_diagonal = T::lit(0.5) * T::lit(3.0).sqrt();
        let mut leaves = crate::stream::tree_leaves(
            bx.corner(),
            bx.cells(),
            (bx.coarse, self.dx, self.levels),
            |c, size, l| self.swept_distance(c) - half_diagonal * size < self.band_edge(l - 1),
            |c| c.norm() >= keep_from,
        );
        let (shell_x, shell_vol) = sphere.shells_along(self.dx, self.layers, 0)?;
        leaves.extend(shell_x.into_iter().zip(shell_vol).map(|(p, v)| (p, 0, v)));
        let ends = crate::stream::Ends {
            velocity: self.velocity,
            inlet_relaxation: self.inlet_relaxation,
            outlet_pressure: self.outlet_pressure,
            h_over_dx: self.h_over_dx,
        };
        crate::stream::assemble::<K, T, 3>(
            leaves,
            &bx,
            (self.dx, self.levels, self.h_over_dx),
            Some(&ends),
            sphere.walls_along(self.dx, 0)?,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sph_kernel::WendlandC4;

    #[test]
    fn the_scene_is_refined_towards_the_sphere_and_its_parts_fit() {
        let scene = SphereFlow {
            dx: 0.125,
            levels: 2,
            band: 3.0,
            layers: 2,
            ..SphereFlow::<f64>::default()
        };
        let set = scene.build::<WendlandC4>().unwrap();
        assert_eq!(set.per_level.iter().sum::<usize>(), set.n_active);
        assert!(set.per_level.iter().all(|&n| n > 0), "{:?}", set.per_level);
        // Every fluid particle lies in the box and outside the sphere; the finest ones near it.
        let (up, down, w) = set.extent;
        for i in 0..set.n_active {
            let p = set.x[i];
            assert!(p.norm() > 0.5, "{p:?} inside the sphere");
            assert!(p[0] > -up && p[0] < down && p[1].abs() < 0.5 * w && p[2].abs() < 0.5 * w);
            if set.spacing[i] > 0.2 {
                assert!(p.norm() > 0.5 + 3.0 * 0.125, "a coarse particle at {p:?}");
            }
        }
        // The walls: an inward normal at each element, areas summing to the sphere's.
        let area: f64 = set.walls.area.iter().sum();
        assert!((area / std::f64::consts::PI - 1.0).abs() < 1e-12);
        // Two open zones, one at each end, and ghosts beyond them.
        assert_eq!(set.open.zones.len(), 2);
        assert!(set.x[set.n_active..].iter().all(|p| p[0] < -up || p[0] > down));
        assert_eq!(set.domain.periodic, [false, true, true]);
    }

    #[test]
    fn a_sphere_larger_than_its_box_is_refused() {
        let e = SphereFlow {
            width: 1.2,
            ..SphereFlow::<f64>::default()
        }
        .validate()
        .unwrap_err();
        assert!(e.contains("does not fit inside the box"), "{e}");
        let e = SphereFlow {
            dx: 0.3,
            ..SphereFlow::<f64>::default()
        }
        .validate()
        .unwrap_err();
        assert!(e.contains("fewer than 4 particles across"), "{e}");
        let e = SphereFlow {
            layers: 0,
            ..SphereFlow::<f64>::default()
        }
        .validate()
        .unwrap_err();
        assert!(e.contains("layers"), "{e}");
        assert!(SphereFlow::<f64>::default().validate().is_ok());
    }
}
