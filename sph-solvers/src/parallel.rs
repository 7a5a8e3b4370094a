//! Executors for the operator's data-parallel loops: serial, rayon with the `rayon` feature,
//! or shared among MPI ranks with the `mpi` feature.
//!
//! All give bit-identical results: the operator computes every pair flux and every particle
//! sum with the same arithmetic in the same order, and chunks only decide which thread (or
//! rank) does it.

use sph_kernel::{Executor, Halo, Plain};

/// How the operator's loops run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Parallelism {
    /// On the calling thread.
    #[default]
    Serial,
    /// On rayon's thread pool (feature `rayon`).
    #[cfg(feature = "rayon")]
    Rayon,
    /// Shared among the ranks of an MPI run, each on one thread (feature `mpi`; made by
    /// [`crate::distributed::Session::parallelism`]).
    #[cfg(feature = "mpi")]
    Mpi(crate::distributed::Ranks),
}

impl Parallelism {
    /// Rayon when the feature is compiled in, serial otherwise.
    pub fn best() -> Self {
        #[cfg(feature = "rayon")]
        {
            Parallelism::Rayon
        }
        #[cfg(not(feature = "rayon"))]
        {
            Parallelism::Serial
        }
    }

    /// Threads the loops use.
    pub fn threads(&self) -> usize {
        match self {
            Parallelism::Serial => 1,
            #[cfg(feature = "rayon")]
            Parallelism::Rayon => rayon::current_num_threads(),
            #[cfg(feature = "mpi")]
            Parallelism::Mpi(_) => 1,
        }
    }

    /// The smallest of `value` over the processes of the run (itself, but for
    /// `Parallelism::Mpi`): exact, so the same bits on every rank as in one process.
    pub fn min(&self, value: f64) -> f64 {
        match self {
            #[cfg(feature = "mpi")]
            Parallelism::Mpi(_) => crate::distributed::min(value),
            _ => value,
        }
    }

    /// Whether `flag` holds in any process of the run (itself, but for `Parallelism::Mpi`,
    /// where the ranks agree), so that every rank takes the same branch.
    pub fn any(&self, flag: bool) -> bool {
        match self {
            #[cfg(feature = "mpi")]
            Parallelism::Mpi(_) => crate::distributed::any(flag),
            _ => flag,
        }
    }
}

/// Elements per rayon task: large enough to amortise scheduling, small enough to balance.
#[cfg(feature = "rayon")]
const CHUNK: usize = 2048;

impl Executor for Parallelism {
    #[inline]
    fn chunks<U: Plain, G: Fn(usize, &mut [U]) + Sync>(&self, out: &mut [U], f: G) {
        match self {
            Parallelism::Serial => f(0, out),
            #[cfg(feature = "rayon")]
            Parallelism::Rayon => {
                use rayon::prelude::*;
                out.par_chunks_mut(CHUNK).enumerate().for_each(|(c, s)| f(c * CHUNK, s));
            }
            #[cfg(feature = "mpi")]
            Parallelism::Mpi(ranks) => {
                let bounds = crate::distributed::equal_shares(out.len(), ranks.size());
                crate::distributed::share(*ranks, out, &bounds, f)
            }
        }
    }

    fn process(&self) -> (usize, usize) {
        match self {
            #[cfg(feature = "mpi")]
            Parallelism::Mpi(ranks) => (ranks.rank(), ranks.size()),
            _ => (0, 1),
        }
    }

    fn share<U: Plain, G: FnOnce(usize, &mut [U])>(&self, out: &mut [U], bounds: &[usize], f: G) {
        match self {
            #[cfg(feature = "mpi")]
            Parallelism::Mpi(ranks) => crate::distributed::share(*ranks, out, bounds, f),
            _ => {
                let _ = bounds;
                f(0, out)
            }
        }
    }

    fn exchanges_halos(&self) -> bool {
        match self {
            #[cfg(feature = "mpi")]
            Parallelism::Mpi(_) => true,
            _ => false,
        }
    }

    fn share_halo<U: Plain, G: FnOnce(usize, &mut [U])>(&self, out: &mut [U], halo: &Halo, f: G) {
        match self {
            #[cfg(feature = "mpi")]
            Parallelism::Mpi(ranks) => crate::distributed::share_halo(*ranks, out, halo, f),
            _ => {
                let own = halo.own();
                f(own.start, &mut out[own])
            }
        }
    }
}
