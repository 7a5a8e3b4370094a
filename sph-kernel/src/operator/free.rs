//! Free rigid bodies in the operator: their wall elements placed where the state's body
//! coordinates have them, and the coordinates' derivative from the loads the fluid puts on the
//! elements (the momentum the fluid loses through them, so that fluid and bodies together
//! conserve momentum), the contact forces and gravity. Explicit coupling: the bodies are
//! integrated with the particles, stage by stage of the same scheme.

use super::{Driver, Frame, MovingWalls, Pose, SphAle};
use crate::bodies::{self, Bodies, BodyError};
use crate::{Eos, Kernel, Limiter, Matrix, Real, RiemannSolver, State, Vector, Viscosity};
use alloc::vec;
use alloc::vec::Vec;
use core::ops::Range;

/// No body owns the element.
const NONE: u32 = u32::MAX;

impl<T, const D: usize, K, E, R, L, V, F> SphAle<T, D, K, E, R, L, V, F>
where
    T: Real,
    K: Kernel,
    E: Eos<T>,
    R: RiemannSolver<T>,
    L: Limiter,
    V: Viscosity<T, D>,
    F: Frame,
{
    /// Adds free bodies: body `b` owns the wall elements `elements[b]` and starts at
    /// `start[b]`. Put [`bodies::coordinates`] of the same poses into the state's
    /// [`State::body`]. The operator's gravity acts on the bodies too.
    ///
    /// # Errors
    /// What [`Bodies::check`] finds (a mass or inertia not positive, overlapping bodies, a
    /// body outside the domain), and elements beyond the walls or given to two bodies.
    ///
    /// # Panics
    /// In a frame whose particles do not move, or in the carried frame, as
    /// [`SphAle::with_moving_walls`].
    pub fn with_free_bodies(
        mut self,
        bodies: Bodies<T, D>,
        elements: impl IntoIterator<Item = Range<usize>>,
        start: &[Pose<T, D>],
    ) -> Result<Self, BodyError> {
        let elements: Vec<Range<usize>> = elements.into_iter().collect();
        assert!(
            F::MOVING,
            "free bodies need a frame whose particles move (the ALE frame): the {} frame's fixed particles would be overrun",
            F::NAME
        );
        assert!(
            !F::RIGID,
            "free bodies move relative to the particles, which the {} frame carries as one rigid set",
            F::NAME
        );
        assert!(self.bodies.is_none(), "free bodies are added once, all together");
        let n = bodies.len();
        if elements.len() != n || start.len() != n {
            return Err(BodyError::Count {
                bodies: n,
                elements: elements.len(),
                starts: start.len(),
            });
        }
        let y = bodies::coordinates(start);
        bodies.check(&y, &self.domain)?;
        let mut owner = vec![NONE; self.walls.len()];
        for (b, range) in elements.iter().enumerate() {
            if range.end > self.walls.len() || owner[range.clone()].iter().any(|&o| o != NONE) {
                return Err(BodyError::Elements {
                    body: b,
                    elements: (range.start, range.end),
                    walls: self.walls.len(),
                });
            }
            owner[range.clone()].fill(b as u32);
            let set = MovingWalls::with_driver(&self.walls, range.clone(), Driver::Free(b), &start[b]);
            set.place_at(&start[b], &mut self.walls);
            self.moving_walls.push(set);
        }
        self.wall_body = owner;
        self.bodies = Some(bodies);
        Ok(self)
    }

    /// The fluid's force and torque (about each body's centre, as a skew matrix) on each free
    /// body at state `s`, from the primitives of the last evaluation.
    pub fn body_loads(&self, s: &State<T, D>) -> (Vec<Vector<T, D>>, Vec<Matrix<T, D>>) {
        let n = self.bodies.as_ref().map_or(0, Bodies::len);
        let mut force = vec![Vector::zero(); n];
        let mut torque = vec![Matrix::zero(); n];
        let wp = &self.wall_pairs;
        let Some(set) = self.bodies.as_ref().filter(|_| !wp.start.is_empty()) else {
            return (force, torque);
        };
        let centres: Vec<Vector<T, D>> = (0..n).map(|b| set.centre(&s.body, b)).collect();
        for i in 0..self.n_active {
            for q in wp.start[i] as usize..wp.start[i + 1] as usize {
                let k = wp.k[q] as usize;
                let b = self.wall_body[k];
                if b == NONE {
                    continue;
                }
                let b = b as usize;
                let (p, v, _) = self.wall_terms(q, i, s);
                let f = p + v;
                force[b] += f;
                let arm = self.domain.delta(&self.walls.x[k], &centres[b]);
                torque[b] = torque[b].add(&bodies::torque(&arm, &f));
            }
        }
        (force, torque)
    }

    /// Checks that the state carries the free bodies' coordinates.
    ///
    /// # Panics
    /// When it does not: [`State::body`] must hold [`bodies::coordinates`] of the poses given to
    /// [`SphAle::with_free_bodies`].
    pub(super) fn check_body_state(&self, s: &State<T, D>) {
        if let Some(b) = &self.bodies {
            let want = b.len() * bodies::dof(D);
            assert!(
                s.body.len() == want,
                "the state carries {} body coordinates; the operator's {} free bodies need {want} \
                 (set State::body to bodies::coordinates of their start)",
                s.body.len(),
                b.len()
            );
        }
    }

    /// Fills `ds.body` with the bodies' coordinate rates at `s` (after the fluid's part of the
    /// same evaluation).
    pub(super) fn body_rates(&self, s: &State<T, D>, ds: &mut State<T, D>) {
        let Some(bodies) = &self.bodies else {
            ds.body.clear();
            return;
        };
        ds.body.resize(s.body.len(), T::zero());
        let (mut force, mut torque) = self.body_loads(s);
        bodies.derivative(
            &s.body,
            &self.domain,
            self.config.gravity,
            &mut force,
            &mut torque,
            &mut ds.body,
        );
    }
}
