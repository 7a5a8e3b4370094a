//! A body in a square box periodic along both axes, with no inlet or outlet: the scene of a
//! body moving through fluid otherwise at rest (the in-line oscillating cylinder), which the
//! carried frame ([`sph_kernel::Carried`]) moves with the body. The particles are laid out as
//! around a body in a stream ([`crate::BodyFlow`]): a quadtree refined towards the body,
//! with body-fitted layers next to a circle, but the refined bands are swept both ways along
//! `x`, the direction the body moves in.

use crate::body::Refinement;
use crate::{Body, BodyFlowSet};
use sph_kernel::{Kernel, Real};

/// A body at the origin in the periodic box `[-side/2, side/2]^2`.
#[derive(Clone, Debug, PartialEq)]
pub struct BodyBox<T> {
    /// The body (its centre should be at the origin).
    pub body: Body<T>,
    /// Side of the periodic box, rounded to whole coarsest cells.
    pub side: T,
    /// Finest spacing, next to the body.
    pub dx: T,
    /// Number of coarser levels, each doubling the spacing (0: uniform).
    pub levels: usize,
    /// Thickness of each level's band, in that level's spacings.
    pub band: T,
    /// The refinement bands are swept along `x` over `[-reach, reach]`: where the flow
    /// carries the body's vortices to and fro.
    pub reach: T,
    /// Smoothing length over spacing (each particle's `h` follows its own spacing).
    pub h_over_dx: T,
    /// Body-fitted layers, as for [`crate::BodyFlow::layers`].
    pub layers: usize,
}

impl<T: Real> BodyBox<T> {
    /// Checks the parameters; the message names the bad one.
    pub fn validate(&self) -> Result<(), String> {
        let pos = crate::positive::<T>;
        pos("side", self.side)?;
        pos("dx", self.dx)?;
        pos("band", self.band)?;
        pos("h_over_dx", self.h_over_dx)?;
        if !(self.reach.is_finite() && self.reach >= T::zero()) {
            return Err(format!("reach = {} must be finite and not negative", self.reach));
        }
        if self.levels > 12 {
            return Err(format!("levels = {} is more than 12", self.levels));
        }
        let (lo, hi) = self.body.bounds();
        let (half, margin) = (T::lit(0.5) * self.side, T::lit(2.0) * self.dx);
        if lo[0] - margin < -half || hi[0] + margin > half || lo[1] - margin < -half || hi[1] + margin > half {
            return Err(format!(
                "the body (bounds x {}..{}, y {}..{}) does not fit inside the box of side {} centred on it with two \
                 spacings to spare",
                lo[0], hi[0], lo[1], hi[1], self.side
            ));
        }
        self.body.resolved_by(self.dx)
    }

    /// Builds the particle set for kernel `K`: fluid particles only (no ghosts, no open
    /// boundaries), the body's walls, a domain periodic along both axes; `extent` is
    /// `(side/2, side/2, side)` after rounding to the coarsest spacing.
    pub fn build<K: Kernel>(&self) -> Result<BodyFlowSet<T, 2>, String> {
        self.validate()?;
        let half = T::lit(0.5) * self.side;
        let bx = crate::stream::StreamBox::new(half, half, self.side, self.dx, self.levels);
        let refined = Refinement {
            dx: self.dx,
            levels: self.levels,
            band: self.band,
            sweep: (-self.reach, self.reach),
            layers: self.layers,
            clearance: T::zero(),
        };
        let leaves = refined.leaves(&self.body, &bx);
        crate::stream::assemble::<K, T, 2>(
            leaves,
            &bx,
            (self.dx, self.levels, self.h_over_dx),
            None,
            self.body.walls(self.dx),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sph_kernel::{Vector, WendlandC4};

    fn scene(levels: usize) -> BodyBox<f64> {
        BodyBox {
            body: Body::circle(Vector([0.0, 0.0]), 1.0),
            side: 8.0,
            dx: 0.1,
            levels,
            band: 6.0,
            reach: 1.0,
            h_over_dx: 1.5,
            layers: 3,
        }
    }

    #[test]
    fn the_periodic_box_is_filled_with_the_fluid_area_and_has_no_ghosts() {
        for levels in [0, 2] {
            let set = scene(levels).build::<WendlandC4>().unwrap();
            assert_eq!(set.x.len(), set.n_active);
            assert!(set.open.zones.is_empty());
            assert_eq!(set.domain.periodic, [true, true]);
            let side = set.domain.hi[0] - set.domain.lo[0];
            assert_eq!(side, set.domain.hi[1] - set.domain.lo[1]);
            // The box less the disc, to the lattice cells cut by the rings' outer edge (a
            // quarter of the cells along it).
            let area: f64 = set.vol.iter().sum();
            let fluid = side * side - std::f64::consts::PI * 0.25;
            assert!(
                (area - fluid).abs() < 0.25 * 0.1 * 0.1 * (std::f64::consts::TAU * 0.8 / 0.1),
                "{area} against {fluid}"
            );
            assert!(set.x.iter().all(|p| p.norm() > 0.5));
            if levels > 0 {
                // Refined both ways along x: as many fine particles ahead of the body as behind.
                let fine = |sign: f64| {
                    (0..set.n_active)
                        .filter(|&i| set.spacing[i] < 0.11 && sign * set.x[i][0] > 1.5)
                        .count()
                };
                assert!(fine(1.0) > 0);
                assert_eq!(fine(1.0), fine(-1.0));
            }
        }
    }

    #[test]
    fn a_body_that_does_not_fit_is_refused_with_its_bounds() {
        let mut s = scene(1);
        s.side = 1.2;
        let e = s.build::<WendlandC4>().unwrap_err();
        assert!(e.contains("does not fit"), "{e}");
        s.side = 8.0;
        s.reach = f64::NAN;
        assert!(s.build::<WendlandC4>().unwrap_err().contains("reach"));
    }
}
