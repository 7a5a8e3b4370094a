//! The Verlet list of the moving frames: candidate pairs within the kernel support plus a
//! skin, searched again only when some particle has moved more than half the skin since the
//! last search.

use super::{Frame, SphAle};
use crate::{CellList, Domain, Eos, Kernel, Limiter, Real, RiemannSolver, State, Vector, Viscosity};
use alloc::vec::Vec;

/// Candidate pairs `i < j` of a moving frame within `support + skin` at the last search, with
/// the positions of that search (CSR by first particle, each row sorted by second particle).
///
/// Between two searches a particle moves by `d_i`, so a pair within the support `R` now was
/// within `R + |d_i| + |d_j|` at the search; the list therefore holds every pair within the
/// support for as long as no particle has moved more than half the skin, the standard
/// criterion. Each evaluation filters the candidates by their current distance, in the list's
/// order (first particle, then second), which is the order a search at that very moment would
/// give: the pairs, and so the results, do not depend on the skin or on when the last search
/// happened, bit for bit.
#[derive(Clone, Debug)]
pub struct VerletList<T, const D: usize> {
    /// The skin in units of the largest kernel support radius (0: search at every evaluation
    /// whose positions differ from the last search's).
    pub skin: f64,
    /// Searches made (each one a cell-list search of all particles).
    pub searches: u64,
    /// Evaluations that filtered the list.
    pub uses: u64,
    /// Positions at the last search.
    x0: Vec<Vector<T, D>>,
    /// The search radius of the last search, support plus skin (zero before the first).
    radius: T,
    /// CSR offsets by first particle.
    pub(super) start: Vec<u32>,
    /// Second particles, ascending within each row.
    pub(super) items: Vec<u32>,
}

/// The skin of [`VerletList::default`], in kernel support radii: on the ALE Taylor-Green
/// vortex at 64^2, skins of 0.2 to 0.5 cost the same within the noise, 0.1 and 0 more (see the
/// book's chapter on the frames).
pub const DEFAULT_SKIN: f64 = 0.2;

impl<T: Real, const D: usize> Default for VerletList<T, D> {
    fn default() -> Self {
        VerletList {
            skin: DEFAULT_SKIN,
            searches: 0,
            uses: 0,
            x0: Vec::new(),
            radius: T::zero(),
            start: Vec::new(),
            items: Vec::new(),
        }
    }
}

impl<T: Real, const D: usize> VerletList<T, D> {
    /// Whether the list still holds every pair within `support` of `x` in `domain`: searched,
    /// for as many points, and no point has moved further than `(radius - support) / 2`.
    pub fn holds(&self, domain: &Domain<T, D>, x: &[Vector<T, D>], support: T) -> bool {
        if self.x0.len() != x.len() || self.radius <= T::zero() {
            return false;
        }
        let margin = T::lit(0.5) * (self.radius - support);
        if margin < T::zero() {
            return false;
        }
        let m2 = margin * margin;
        x.iter()
            .zip(&self.x0)
            .all(|(a, b)| domain.delta(a, b).norm2() <= m2 && a.is_finite())
    }

    /// Searches the candidate pairs `i < j` of `x` within `support (1 + skin)`.
    pub fn search(&mut self, domain: &Domain<T, D>, x: &[Vector<T, D>], support: T) {
        let radius = support * (T::one() + T::lit(self.skin.max(0.0)));
        let cells = CellList::new(domain, x, radius);
        let r2 = radius * radius;
        self.start.clear();
        self.items.clear();
        self.start.push(0);
        let mut row: Vec<u32> = Vec::new();
        for (i, xi) in x.iter().enumerate() {
            row.clear();
            cells.for_each_candidate(xi, |j| {
                if j > i && domain.delta(xi, &x[j]).norm2() < r2 {
                    row.push(j as u32);
                }
            });
            row.sort_unstable();
            self.items.extend_from_slice(&row);
            self.start.push(self.items.len() as u32);
        }
        self.x0.clear();
        self.x0.extend_from_slice(x);
        self.radius = radius;
        self.searches += 1;
    }

    /// Forgets the last search, so that the next evaluation searches again.
    pub fn invalidate(&mut self) {
        self.radius = T::zero();
    }

    /// Number of candidate pairs.
    pub fn len(&self) -> usize {
        self.items.len()
    }

    /// True before the first search (or with no candidate pair).
    pub fn is_empty(&self) -> bool {
        self.items.is_empty()
    }
}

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
    /// The largest kernel support radius of the particles.
    pub(super) fn support(&self) -> T {
        K::radius(self.h.iter().copied().fold(T::zero(), T::max))
    }

    /// Whether the Verlet list must be searched again before filtering it at `s`.
    pub(super) fn search_due(&self, s: &State<T, D>) -> bool {
        !self.verlet.holds(&self.domain, &s.x, self.support())
    }

    /// Searches the Verlet list at the positions of `s`.
    pub(super) fn search(&mut self, s: &State<T, D>) {
        let support = self.support();
        self.verlet.search(&self.domain, &s.x, support);
    }

    /// The moving frame's pairs and their geometry at `s`, filtered from the Verlet list (the
    /// caller searches first when [`Self::search_due`]).
    pub(super) fn update_pairs(&mut self, s: &State<T, D>) {
        assert_eq!(s.len(), self.len(), "state and operator disagree on the particle count");
        self.pairs_from_list(s);
        self.pair_geometry(s);
        self.verlet.uses += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_list_holds_until_a_particle_moves_half_the_skin() {
        let domain = Domain::periodic(Vector([0.0, 0.0]), Vector([1.0, 1.0]));
        let x: Vec<Vector<f64, 2>> = (0..100)
            .map(|k| Vector([(k % 10) as f64 * 0.1 + 0.05, (k / 10) as f64 * 0.1 + 0.05]))
            .collect();
        let mut list = VerletList::<f64, 2> {
            skin: 0.5,
            ..Default::default()
        };
        assert!(!list.holds(&domain, &x, 0.2));
        list.search(&domain, &x, 0.2);
        assert_eq!(list.searches, 1);
        assert!(list.holds(&domain, &x, 0.2));
        // Radius 0.3: half the skin is 0.05.
        let mut y = x.clone();
        y[7][0] += 0.049;
        assert!(list.holds(&domain, &y, 0.2));
        y[7][0] += 0.002;
        assert!(!list.holds(&domain, &y, 0.2));
        // A larger support leaves a smaller margin (0.025 for 0.25), one beyond the search
        // radius none; a different count needs a new search too.
        assert!(list.holds(&domain, &x, 0.25));
        let mut z = x.clone();
        z[3][1] += 0.026;
        assert!(!list.holds(&domain, &z, 0.25));
        assert!(!list.holds(&domain, &x, 0.31));
        assert!(!list.holds(&domain, &x[..99], 0.2));
        // Each row is sorted and lists only later particles within the radius.
        for i in 0..100 {
            let row = &list.items[list.start[i] as usize..list.start[i + 1] as usize];
            assert!(row.windows(2).all(|w| w[0] < w[1]));
            assert!(row.iter().all(|&j| j as usize > i));
            // The search radius as the search computes it (the lattice has pairs at 0.3).
            let r = 0.2 * (1.0 + 0.5);
            let within = (i + 1..100)
                .filter(|&j| domain.delta(&x[i], &x[j]).norm2() < r * r)
                .count();
            assert_eq!(row.len(), within);
        }
        list.invalidate();
        assert!(!list.holds(&domain, &x, 0.2));
    }
}
