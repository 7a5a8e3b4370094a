//! Executors for the operator's data-parallel loops: serial, or rayon with the `rayon` feature.
//!
//! Both give bit-identical results: the operator computes every pair flux and every particle
//! sum with the same arithmetic in the same order, and chunks only decide which thread does it.

use sph_kernel::Executor;

/// How the operator's loops run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Parallelism {
    /// On the calling thread.
    #[default]
    Serial,
    /// On rayon's thread pool (feature `rayon`).
    #[cfg(feature = "rayon")]
    Rayon,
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
        }
    }
}

/// Elements per rayon task: large enough to amortise scheduling, small enough to balance.
#[cfg(feature = "rayon")]
const CHUNK: usize = 2048;

impl Executor for Parallelism {
    #[inline]
    fn chunks<U: Send, G: Fn(usize, &mut [U]) + Sync>(&self, out: &mut [U], f: G) {
        match self {
            Parallelism::Serial => f(0, out),
            #[cfg(feature = "rayon")]
            Parallelism::Rayon => {
                use rayon::prelude::*;
                out.par_chunks_mut(CHUNK).enumerate().for_each(|(c, s)| f(c * CHUNK, s));
            }
        }
    }
}
