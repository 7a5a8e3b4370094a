//! The operator's loops shared among the processes of an MPI run (feature `mpi`): every rank
//! holds the whole state and steps it as the serial run does, but computes only its share of
//! the gradients, pair fluxes and sums, and the shares are then exchanged (`MPI_Allgatherv`) so
//! that every rank has every particle's gradients and sums.
//!
//! This is replicated-data parallelism. The operator chooses the shares (ranges of consecutive
//! particles balanced by pair counts) and which pairs each share needs; this module moves the
//! data. The rest of a step (the neighbour search, the boundaries, the time integration, the
//! checks, the monitors) is done by every rank on the whole state. Each value is computed by the
//! same arithmetic on the same inputs as in one process, so that the results are bit-identical
//! to it for any number of ranks, and the reductions (time step, monitors, loads) need no
//! communication. What it does not do is divide the memory: each rank holds all particles, and
//! receives the gradients and sums of all the particles it does not own at each evaluation,
//! which bounds how far it scales (the book's MPI chapter has the numbers).

use crate::Parallelism;
use mpi::datatype::{Partition, PartitionMut};
use mpi::topology::{Communicator, SimpleCommunicator};
use mpi::traits::CommunicatorCollectives;
use mpi::Count;
use sph_kernel::{words, words_mut, Halo, Plain};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// An MPI run: initialises MPI when made and finalises it when dropped. At most one per
/// process, made before any [`Parallelism::Mpi`] is used.
pub struct Session {
    // Finalises MPI when dropped.
    _universe: mpi::environment::Universe,
    ranks: Ranks,
}

/// This process's rank and the number of ranks; made only by a [`Session`], so that a
/// [`Parallelism::Mpi`] always runs inside an initialised MPI.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Ranks {
    rank: usize,
    size: usize,
}

impl Ranks {
    /// This process's rank, from 0.
    pub fn rank(&self) -> usize {
        self.rank
    }

    /// The number of ranks.
    pub fn size(&self) -> usize {
        self.size
    }

    /// Whether this is rank 0, the one that prints and writes the outputs.
    pub fn is_root(&self) -> bool {
        self.rank == 0
    }
}

impl Session {
    /// Initialises MPI (a program started without `mpirun` is a run of one rank). `None` when
    /// MPI was already initialised in this process.
    pub fn init() -> Option<Session> {
        let universe = mpi::initialize()?;
        let world = universe.world();
        let ranks = Ranks {
            rank: world.rank() as usize,
            size: world.size() as usize,
        };
        Some(Session {
            _universe: universe,
            ranks,
        })
    }

    /// This process's rank and the number of ranks.
    pub fn ranks(&self) -> Ranks {
        self.ranks
    }

    /// The executor of this run, [`Parallelism::Mpi`], with more than one rank; `None` with
    /// one, where the caller's own executor (threads, say) serves.
    pub fn parallelism(&self) -> Option<Parallelism> {
        (self.ranks.size > 1).then_some(Parallelism::Mpi(self.ranks))
    }
}

/// Where this rank's time in the shared loops went, and what it exchanged, since the start of
/// the process.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Exchange {
    /// Exchanges made: two per right-hand side with gradients (the gradients, then the
    /// sums), one more for each completion of the pair fluxes and, with halos, one per field
    /// each time the ranks take every particle's state.
    pub exchanges: u64,
    /// Filling this rank's share.
    pub compute: Duration,
    /// In `MPI_Allgatherv`: the exchange, and the wait there for the slowest rank (the load
    /// imbalance, which the ranks' `compute` times show).
    pub exchange: Duration,
    /// Bytes this rank received (the other ranks' shares, or its halo).
    pub bytes_received: u64,
    /// Of the exchanges, those of a halo only (`MPI_Alltoallv`).
    pub halo_exchanges: u64,
    /// Particles this rank owned at its last halo exchange (0 without halos).
    pub owned: u64,
    /// Particles of the others in its halo then.
    pub halo: u64,
}

static STATS: Mutex<Exchange> = Mutex::new(Exchange {
    exchanges: 0,
    compute: Duration::ZERO,
    exchange: Duration::ZERO,
    bytes_received: 0,
    halo_exchanges: 0,
    owned: 0,
    halo: 0,
});

/// This rank's [`Exchange`] so far.
pub fn stats() -> Exchange {
    *STATS.lock().unwrap_or_else(|e| e.into_inner())
}

/// Every rank's [`Exchange`], in rank order. A collective call: every rank must make it.
pub fn gather() -> Vec<Exchange> {
    let world = SimpleCommunicator::world();
    let s = stats();
    let mine = [
        s.exchanges as f64,
        s.compute.as_secs_f64(),
        s.exchange.as_secs_f64(),
        s.bytes_received as f64,
        s.halo_exchanges as f64,
        s.owned as f64,
        s.halo as f64,
    ];
    let mut all = vec![0.0f64; mine.len() * world.size() as usize];
    world.all_gather_into(&mine[..], &mut all[..]);
    all.chunks(mine.len())
        .map(|c| Exchange {
            exchanges: c[0] as u64,
            compute: Duration::from_secs_f64(c[1]),
            exchange: Duration::from_secs_f64(c[2]),
            bytes_received: c[3] as u64,
            halo_exchanges: c[4] as u64,
            owned: c[5] as u64,
            halo: c[6] as u64,
        })
        .collect()
}

/// The first index of rank `r`'s share of `n` items split among `size` ranks in equal shares
/// of consecutive indices (the operator balances its own shares by pair counts; this split
/// is for any other loop).
fn share_start(n: usize, size: usize, r: usize) -> usize {
    (n as u128 * r as u128 / size as u128) as usize
}

/// The bounds of `size` equal shares of `n` items.
pub(crate) fn equal_shares(n: usize, size: usize) -> Vec<usize> {
    (0..=size).map(|r| share_start(n, size, r)).collect()
}

/// Fills rank `ranks.rank`'s part of `out` (`out[bounds[rank]..bounds[rank + 1]]`) with `f`
/// and gathers the other ranks' parts.
pub(crate) fn share<U: Plain, G: FnOnce(usize, &mut [U])>(ranks: Ranks, out: &mut [U], bounds: &[usize], f: G) {
    let world = SimpleCommunicator::world();
    let (rank, size, n) = (ranks.rank, ranks.size, out.len());
    assert!(
        bounds.len() == size + 1 && bounds[0] == 0 && bounds[size] == n && bounds.windows(2).all(|w| w[0] <= w[1]),
        "the shares {bounds:?} do not split {n} items among {size} ranks"
    );
    let (a, b) = (bounds[rank], bounds[rank + 1]);
    let t0 = Instant::now();
    f(a, &mut out[a..b]);
    let t1 = Instant::now();
    let per = core::mem::size_of::<U>() / 4;
    let words_of = |len: usize| -> Count {
        Count::try_from(len * per)
            .unwrap_or_else(|_| panic!("a share of {len} items is more than one MPI exchange carries: use more ranks"))
    };
    let counts: Vec<Count> = bounds.windows(2).map(|w| words_of(w[1] - w[0])).collect();
    let displs: Vec<Count> = bounds[..size].iter().map(|&start| words_of(start)).collect();
    let mine = words(&out[a..b]).to_vec();
    {
        let mut all = PartitionMut::new(words_mut(out), &counts[..], &displs[..]);
        world.all_gather_varcount_into(&mine[..], &mut all);
    }
    let t2 = Instant::now();
    let mut s = STATS.lock().unwrap_or_else(|e| e.into_inner());
    s.exchanges += 1;
    s.compute += t1 - t0;
    s.exchange += t2 - t1;
    s.bytes_received += ((n - (b - a)) * core::mem::size_of::<U>()) as u64;
}

/// Fills rank `ranks.rank`'s own part of `out` with `f`, then receives the entries of its
/// halo (`halo.recv`) from their owners, which send theirs (`halo.send`), in one
/// `MPI_Alltoallv`.
pub(crate) fn share_halo<U: Plain, G: FnOnce(usize, &mut [U])>(ranks: Ranks, out: &mut [U], halo: &Halo, f: G) {
    let world = SimpleCommunicator::world();
    assert!(
        halo.bounds.len() == ranks.size + 1 && halo.rank == ranks.rank && halo.bounds[ranks.size] == out.len(),
        "the halo of rank {} over {:?} does not fit {} items among {} ranks",
        halo.rank,
        halo.bounds,
        out.len(),
        ranks.size
    );
    let own = halo.own();
    let t0 = Instant::now();
    f(own.start, &mut out[own]);
    let t1 = Instant::now();
    let per = core::mem::size_of::<U>() / 4;
    let count = |lists: &[Vec<u32>]| -> (Vec<Count>, Vec<Count>) {
        let counts: Vec<Count> = lists
            .iter()
            .map(|l| {
                Count::try_from(l.len() * per)
                    .unwrap_or_else(|_| panic!("a halo of {} items is more than one MPI exchange carries", l.len()))
            })
            .collect();
        let displs = counts
            .iter()
            .scan(0 as Count, |at, &c| {
                let start = *at;
                *at += c;
                Some(start)
            })
            .collect();
        (counts, displs)
    };
    let (send_counts, send_displs) = count(&halo.send);
    let (recv_counts, recv_displs) = count(&halo.recv);
    let mut send: Vec<u32> = Vec::with_capacity(halo.sent_len() * per);
    for &i in halo.send.iter().flatten() {
        send.extend_from_slice(words(&out[i as usize..i as usize + 1]));
    }
    let mut recv = vec![0u32; halo.halo_len() * per];
    {
        let outgoing = Partition::new(&send[..], send_counts, &send_displs[..]);
        let mut incoming = PartitionMut::new(&mut recv[..], recv_counts, &recv_displs[..]);
        world.all_to_all_varcount_into(&outgoing, &mut incoming);
    }
    for (k, &i) in halo.recv.iter().flatten().enumerate() {
        words_mut(&mut out[i as usize..i as usize + 1]).copy_from_slice(&recv[k * per..(k + 1) * per]);
    }
    let t2 = Instant::now();
    let mut s = STATS.lock().unwrap_or_else(|e| e.into_inner());
    s.exchanges += 1;
    s.compute += t1 - t0;
    s.exchange += t2 - t1;
    s.bytes_received += (recv.len() * 4) as u64;
    s.halo_exchanges += 1;
    s.owned = (halo.own().len()) as u64;
    s.halo = halo.halo_len() as u64;
}

/// The smallest of `value` over the ranks.
pub(crate) fn min(value: f64) -> f64 {
    let world = SimpleCommunicator::world();
    let mut least = value;
    world.all_reduce_into(&value, &mut least, mpi::collective::SystemOperation::min());
    least
}

/// Whether `flag` holds on any rank (a logical-or over the ranks), so that all ranks take the
/// same branch: a stop requested by a signal that reached the ranks at different steps.
pub(crate) fn any(flag: bool) -> bool {
    let world = SimpleCommunicator::world();
    let mine = u8::from(flag);
    let mut all = 0u8;
    world.all_reduce_into(&mine, &mut all, mpi::collective::SystemOperation::max());
    all > 0
}

#[cfg(test)]
mod tests {
    use super::share_start;

    #[test]
    fn shares_cover_every_index_once() {
        for n in [0usize, 1, 2, 7, 1000] {
            for size in 1..5 {
                assert_eq!(share_start(n, size, 0), 0);
                assert_eq!(share_start(n, size, size), n);
                for r in 0..size {
                    let len = share_start(n, size, r + 1) - share_start(n, size, r);
                    assert!(
                        len == n / size || len == n / size + 1,
                        "n {n}, size {size}, rank {r}: {len}"
                    );
                }
            }
        }
    }
}
