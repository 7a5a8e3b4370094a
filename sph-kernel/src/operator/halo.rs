//! Halos for a distributed executor ([`Executor::exchanges_halos`]): each process owns a range of
//! particles ([`SphAle::partition`]) and keeps current only those and the others' particles its
//! gradients, pair fluxes and sums read (its halo), which it receives at each evaluation. The
//! halo is found from the pair lists, so it always covers a whole support; it needs pair lists
//! that do not change between evaluations (the Eulerian frame without erosion or bodies) and a
//! boundary that names what it reads ([`Boundary::reads`]). Otherwise every process keeps every
//! particle current, as [`Executor::share`] does.

use super::{Boundary, Executor, Frame, SphAle};
use crate::{Eos, Kernel, Limiter, Real, RiemannSolver, Viscosity};
use alloc::format;
use alloc::string::String;
use alloc::vec;
use alloc::vec::Vec;
use core::ops::Range;

/// Which particles each process of a distributed run owns, and which particles of the others
/// this process reads: what [`Executor::share_halo`] sends and receives.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Halo {
    /// The first particle each process owns and, last, the particle count.
    pub bounds: Vec<usize>,
    /// This process.
    pub rank: usize,
    /// For each process, the particles this process owns that that process reads, ascending.
    pub send: Vec<Vec<u32>>,
    /// For each process, the particles that process owns that this one reads (the halo),
    /// ascending.
    pub recv: Vec<Vec<u32>>,
    /// Whether this process keeps each particle current (its own and its halo).
    current: Vec<bool>,
    /// The runs of consecutive pairs this process computes (`SphAle::needed_pairs` of its
    /// own particles), found with the halo and fixed with it.
    pub(super) runs: Vec<Range<usize>>,
}

impl Halo {
    /// The particles this process owns.
    pub fn own(&self) -> Range<usize> {
        self.bounds[self.rank]..self.bounds[self.rank + 1]
    }

    /// How many particles of the others this process reads.
    pub fn halo_len(&self) -> usize {
        self.recv.iter().map(Vec::len).sum()
    }

    /// How many of its particles this process sends to the others (counted once per process
    /// that reads it).
    pub fn sent_len(&self) -> usize {
        self.send.iter().map(Vec::len).sum()
    }

    /// Whether particle `i` is current on this process: its own or in its halo.
    pub fn is_current(&self, i: usize) -> bool {
        self.current[i]
    }
}

/// Whether the operator keeps every particle current on every process, or a halo: decided at
/// the first distributed evaluation after a build.
#[derive(Clone, Debug, Default)]
pub(super) enum HaloState {
    /// Not decided yet.
    #[default]
    Unknown,
    /// Every particle current on every process.
    Off,
    /// Own particles and the halo only.
    On(Halo),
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
    /// The first particle of each of `procs` processes' shares and, last, the particle count
    /// (consecutive particles of about equal work, from the pair lists of the last build; equal
    /// numbers before the first). An error when some process would own no particle.
    pub fn partition(&self, procs: usize) -> Result<Vec<usize>, String> {
        let procs = procs.max(1);
        let bounds = if self.incidence.start.len() == self.len() + 1 {
            self.particle_shares(procs)
        } else {
            // Not built yet: consecutive particles in equal numbers.
            (0..=procs).map(|p| self.len() * p / procs).collect()
        };
        match bounds.windows(2).position(|w| w[0] == w[1]) {
            Some(r) => Err(format!(
                "{} particles cannot be shared among {procs} processes: process {r} would own none (use fewer)",
                self.len()
            )),
            None => Ok(bounds),
        }
    }

    /// The halo this process keeps under a distributed executor (`None`: every particle is
    /// current on every process, or one process runs).
    pub fn halo(&self) -> Option<&Halo> {
        match &self.halo {
            HaloState::On(h) => Some(h),
            _ => None,
        }
    }

    /// Whether the scene lets each process keep only its halo current: pair lists fixed from
    /// one evaluation to the next and nothing that sums over all particles in an evaluation.
    fn halo_allowed(&self) -> bool {
        !F::MOVING
            && self.erosion.is_none()
            && self.bodies.is_none()
            && self.moving_walls.is_empty()
            && self.carrier.is_none()
    }

    /// Decides, at the first evaluation of `exec` with more than one process after a build,
    /// whether this process keeps a halo (`shares`: the particle shares).
    pub(super) fn settle_halo<X: Executor, B: Boundary<T, D>>(&mut self, exec: &X, bc: &B, shares: &[usize]) {
        if !matches!(self.halo, HaloState::Unknown) {
            return;
        }
        let reads = bc.reads().filter(|_| exec.exchanges_halos() && self.halo_allowed());
        self.halo = match reads {
            Some(reads) => HaloState::On(self.halo_plan(shares, exec.process().0, &reads)),
            None => HaloState::Off,
        };
    }

    /// The halo of process `rank` for the shares `bounds`: for every process, the particles
    /// of the others that its gradients (every partner of its particles), its pair fluxes
    /// (both particles of each pair it computes) and the boundary (`reads`) need.
    fn halo_plan(&self, bounds: &[usize], rank: usize, reads: &[usize]) -> Halo {
        let n = self.len();
        let procs = bounds.len() - 1;
        let inc = &self.incidence;
        let mut mark = vec![usize::MAX; n];
        let mut needed: Vec<Vec<u32>> = Vec::with_capacity(procs);
        let mut runs = Vec::new();
        for q in 0..procs {
            let own = bounds[q]..bounds[q + 1];
            let mut list: Vec<u32> = Vec::new();
            let mut add = |i: usize| {
                if !own.contains(&i) && mark[i] != q {
                    mark[i] = q;
                    list.push(i as u32);
                }
            };
            for i in own.clone() {
                for &o in &inc.other[inc.start[i] as usize..inc.start[i + 1] as usize] {
                    add(o as usize);
                }
            }
            let pairs = self.needed_pairs(own.start, own.end);
            for p in pairs.iter().cloned().flatten() {
                add(self.pairs.i[p] as usize);
                add(self.pairs.j[p] as usize);
            }
            if q == rank {
                runs = pairs;
            }
            for &i in reads {
                add(i);
            }
            list.sort_unstable();
            needed.push(list);
        }
        // The owner of particle i: the last process whose share starts at or before it.
        let owner = |i: u32| bounds.partition_point(|&s| s <= i as usize) - 1;
        let send = needed
            .iter()
            .map(|list| list.iter().copied().filter(|&i| owner(i) == rank).collect())
            .collect();
        let recv: Vec<Vec<u32>> = (0..procs)
            .map(|q| needed[rank].iter().copied().filter(|&i| owner(i) == q).collect())
            .collect();
        let mut current = vec![false; n];
        current[bounds[rank]..bounds[rank + 1]].fill(true);
        for &i in recv.iter().flatten() {
            current[i as usize] = true;
        }
        Halo {
            bounds: bounds.to_vec(),
            rank,
            send,
            recv,
            current,
            runs,
        }
    }
}
