//! A right-hand side shared among processes (an [`Executor`] with more than one
//! [`Executor::process`]): each process takes a contiguous range of particles, balanced by
//! their pair counts, computes their gradients, the fluxes of the pairs they need and their
//! sums, and the executor gives every process the gradients and sums of the others. The pair
//! fluxes stay with the processes that computed them until [`SphAle::complete_pair_fluxes`].

use super::{Executor, Frame, PairFlux, SphAle};
use crate::{Eos, Kernel, Limiter, Real, RiemannSolver, State, Viscosity};
use alloc::vec::Vec;
use core::ops::Range;

/// Pairs no process needs, between two that one process needs, that it computes anyway when
/// fewer than this: a longer run of consecutive pairs fills the flux loop's blocks.
const PAIR_GAP: usize = 8;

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
    /// The first particle of each of `procs` shares and, last, the particle count: ranges of
    /// consecutive particles of about equal work. A particle's work is its pair count (its
    /// incidences) for the gradients and as much again for the sums, which the buffer ghosts
    /// (`>= n_active`) do not need, plus one.
    pub(super) fn particle_shares(&self, procs: usize) -> Vec<usize> {
        let n = self.len();
        let start = &self.incidence.start;
        let n_active = self.n_active.min(n);
        let work = |i: usize| start[i] as u128 + start[i.min(n_active)] as u128 + i as u128;
        let total = work(n);
        let mut bounds: Vec<usize> = (0..procs)
            .map(|p| {
                let target = total * p as u128 / procs as u128;
                // The first particle whose preceding work reaches the target.
                let (mut lo, mut hi) = (0usize, n);
                while lo < hi {
                    let mid = lo + (hi - lo) / 2;
                    if work(mid) < target {
                        lo = mid + 1;
                    } else {
                        hi = mid;
                    }
                }
                lo
            })
            .collect();
        bounds.push(n);
        bounds
    }

    /// The first pair whose first particle is `particle` or later (the pair list is built by
    /// first particle, so each particle's own pairs are consecutive).
    fn first_pair(&self, particle: usize) -> usize {
        self.pairs.i.partition_point(|&i| (i as usize) < particle)
    }

    /// The first pair of each share of `particles` (and, last, the pair count): the pairs
    /// whose first particle is in the share.
    pub(super) fn pair_shares(&self, particles: &[usize]) -> Vec<usize> {
        particles.iter().map(|&a| self.first_pair(a)).collect()
    }

    /// The pairs that the sums of particles `a..b` read, as runs of consecutive pairs: those
    /// whose first particle is one of them, and before those the pairs whose second one is
    /// (pairs closer than [`PAIR_GAP`] merged into one run).
    pub(super) fn needed_pairs(&self, a: usize, b: usize) -> Vec<Range<usize>> {
        let (first, last) = (self.first_pair(a), self.first_pair(b));
        let inc = &self.incidence;
        let mut before: Vec<usize> = (a..b.min(self.n_active))
            .flat_map(|k| inc.items[inc.start[k] as usize..inc.start[k + 1] as usize].iter())
            .map(|&e| (e >> 1) as usize)
            .filter(|&q| q < first)
            .collect();
        before.sort_unstable();
        let mut runs: Vec<Range<usize>> = Vec::new();
        for q in before.into_iter().chain(first..last) {
            match runs.last_mut() {
                Some(r) if q < r.end + PAIR_GAP => r.end = r.end.max(q + 1),
                _ => runs.push(q..q + 1),
            }
        }
        runs
    }

    /// The fluxes of the pairs in `runs` (those [`SphAle::needed_pairs`] gives for a share's
    /// sums), into `pf` (the other entries are left as they were).
    pub(super) fn share_pair_fluxes(&self, runs: &[Range<usize>], pf: &mut [PairFlux<T, D>], s: &State<T, D>) {
        for run in runs {
            self.pair_fluxes(run.start, &mut pf[run.clone()], s);
        }
    }

    /// Gives every process all the pair fluxes of the last evaluation, where a distributed
    /// executor left each with those of its own particles' pairs; nothing to do otherwise.
    /// [`SphAle::mass_flux_through`] and [`SphAle::pair_mass_flux`] read them. Every process
    /// must call it at the same point.
    pub fn complete_pair_fluxes<X: Executor>(&mut self, exec: &X) {
        exchange_pair_fluxes(exec, &mut self.pair_flux, &mut self.pair_flux_shares);
    }

    /// Panics when the pair fluxes are one process's share only (see
    /// [`SphAle::complete_pair_fluxes`]).
    pub(super) fn assert_pair_fluxes_complete(&self) {
        assert!(
            self.pair_flux_shares.is_empty(),
            "the pair fluxes are this process's share only: call complete_pair_fluxes first"
        );
    }
}

/// Gives every process the pair fluxes `pf` of the others where `shares` (the first pair of
/// each process's share) says each holds its own only, and clears `shares`; nothing to do when
/// it is empty. Each process's own part is already in place: only the exchange remains.
pub(super) fn exchange_pair_fluxes<T: Real, const D: usize, X: Executor>(
    exec: &X,
    pf: &mut [PairFlux<T, D>],
    shares: &mut Vec<usize>,
) {
    if !shares.is_empty() {
        exec.share(pf, shares, |_, _| {});
        shares.clear();
    }
}
