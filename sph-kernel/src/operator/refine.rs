//! Particle splitting behind receding walls: an eroding wall opens volume that the ALE frame's
//! particles fill by growing (the volume equation, the shift and the volume balance even the
//! growth out over the fluid), so a particle that has grown past a set ratio of its reference
//! volume is split in two along the normal of the nearest eroding element, the direction in
//! which the receding walls stretch the fluid. The two halves take half of everything the
//! particle carries (volume, mass, momentum, soil) and keep its smoothing length, so mass,
//! momentum, volume and soil are conserved exactly and a uniform state stays uniform.

use super::{Boundary, Frame, SphAle};
use crate::erosion::ErosionError;
use crate::{Eos, Kernel, Limiter, Real, RiemannSolver, State, Viscosity};
use alloc::vec::Vec;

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
    /// Splits every active particle of `s` whose volume exceeds `ratio` times its reference
    /// volume (its volume at the first call; a half keeps its parent's) into two along the
    /// normal of the nearest eroding wall element: the particle's cell, of extent
    /// `w / w_ref^((D-1)/D)` along that normal, is halved, each half at the middle of its part
    /// (about the particle, or from the wall's plane for a cell that would reach past it).
    /// One half keeps the particle's index, the others are inserted after the active
    /// particles, before the ghosts, and `bc` is told ([`Boundary::particles_inserted`]).
    /// Returns how many particles were split. Between steps only; a multistep integrator's
    /// history must then be restarted (the state has a new length).
    ///
    /// # Errors
    /// [`ErosionError::Boundary`] when `bc` cannot follow the ghosts' new indices (nothing is
    /// split then).
    ///
    /// # Panics
    /// If the operator has no erodible walls, or if `ratio` is not above 1.
    pub fn split_particles<B: Boundary<T, D>>(
        &mut self,
        s: &mut State<T, D>,
        ratio: T,
        bc: &mut B,
    ) -> Result<usize, ErosionError> {
        assert!(ratio > T::one(), "particles split above a volume ratio larger than 1");
        let Some(e) = &self.erosion else {
            panic!("particles split behind eroding walls only: the operator has none");
        };
        let (m, n) = (self.n_active, self.len());
        if self.reference_volume.len() != n {
            self.reference_volume = s.vol.clone();
        }
        let inv_d = T::one() / T::from_usize(D);
        let elements: Vec<usize> = e.element.iter().map(|&(k, ..)| k).collect();
        let due: Vec<usize> = (0..m)
            .filter(|&i| s.vol[i] > ratio * self.reference_volume[i])
            .collect();
        if due.is_empty() || elements.is_empty() {
            return Ok(0);
        }
        bc.particles_inserted(m, due.len()).map_err(ErosionError::Boundary)?;
        let mut added = State::<T, D>::zeros(0);
        let (mut added_h, mut added_ref) = (Vec::new(), Vec::new());
        for &i in &due {
            let reference = self.reference_volume[i];
            let xi = s.x[i];
            let nearest = elements.iter().min_by(|&&a, &&b| {
                let da = self.domain.delta(&xi, &self.walls.x[a]).norm2();
                let db = self.domain.delta(&xi, &self.walls.x[b]).norm2();
                da.partial_cmp(&db).unwrap_or(core::cmp::Ordering::Equal)
            });
            let k = *nearest.unwrap_or(&elements[0]);
            let n_k = self.walls.normal[k];
            // The cell's extent along the stretch: the volume over the tangential spacing of
            // the reference volume. A cell centred on the particle is halved about it; one
            // that would reach past the wall (a particle the wall band holds next to a
            // receding wall, whose cell has grown away from the wall) is taken from the
            // wall's plane, so that no half lands beyond the wall.
            let tangential = reference.powf(T::from_usize(D - 1) * inv_d);
            let extent = s.vol[i] / tangential;
            let quarter = T::lit(0.25) * extent;
            let to_wall = self.domain.delta(&self.walls.x[k], &xi).dot(&n_k);
            let (near, far) = if to_wall < T::lit(2.0) * quarter {
                (to_wall - quarter, to_wall - T::lit(3.0) * quarter)
            } else {
                (quarter, -quarter)
            };
            let half = T::lit(0.5);
            let (vol, mass, mom) = (s.vol[i] * half, s.mass[i] * half, s.mom[i] * half);
            s.x[i] = self.domain.wrap(&(xi + n_k * far));
            s.vol[i] = vol;
            s.mass[i] = mass;
            s.mom[i] = mom;
            added.x.push(self.domain.wrap(&(xi + n_k * near)));
            added.vol.push(vol);
            added.mass.push(mass);
            added.mom.push(mom);
            if let Some(c) = s.soil.get_mut(i) {
                *c *= half;
                added.soil.push(*c);
            }
            added_h.push(self.h[i]);
            added_ref.push(reference);
        }
        let count = added.x.len();
        // The new particles go after the active ones, before the ghosts.
        s.x.splice(m..m, added.x);
        s.vol.splice(m..m, added.vol);
        s.mass.splice(m..m, added.mass);
        s.mom.splice(m..m, added.mom);
        if !s.soil.is_empty() {
            s.soil.splice(m..m, added.soil);
        }
        self.h.splice(m..m, added_h);
        self.reference_volume.splice(m..m, added_ref);
        let total = self.len();
        self.n_active = m + count;
        self.prim = crate::Primitives::with_len(total);
        self.closure_l.clear();
        self.verlet.invalidate();
        self.ghost_cells = None;
        self.built = false;
        Ok(count)
    }
}
