//! The right-hand side shared among processes (`sph-kernel/src/operator/shares.rs` and
//! `halo.rs`), without MPI: threads that each hold a copy of the operator and exchange their
//! parts through shared memory, as the MPI executor's ranks do through `MPI_Allgatherv` (or,
//! keeping halos, `MPI_Alltoallv`), give the one-process bits.

use sph_boundaries::{Body, BodyFlow};
use sph_kernel::*;
use std::sync::{Barrier, Mutex};

/// One of `size` in-process "ranks": fills its part of a loop and copies the others' parts
/// from a board they all write to (with `halos`, only the parts its halo lists).
struct Rank<'a> {
    rank: usize,
    size: usize,
    barrier: &'a Barrier,
    board: &'a Mutex<Vec<u32>>,
    halos: bool,
}

impl Rank<'_> {
    /// Puts `out[a..b]` on the board and waits for the others to put theirs.
    fn post<U: Plain>(&self, out: &[U], a: usize, b: usize) {
        let per = std::mem::size_of::<U>() / 4;
        {
            let mut board = self.board.lock().unwrap();
            board.resize(out.len() * per, 0);
            board[a * per..b * per].copy_from_slice(words(&out[a..b]));
        }
        self.barrier.wait();
    }
}

impl Executor for Rank<'_> {
    fn chunks<U: Plain, G: Fn(usize, &mut [U]) + Sync>(&self, out: &mut [U], f: G) {
        let n = out.len();
        let bounds: Vec<usize> = (0..=self.size).map(|r| n * r / self.size).collect();
        self.share(out, &bounds, f)
    }

    fn process(&self) -> (usize, usize) {
        (self.rank, self.size)
    }

    fn share<U: Plain, G: FnOnce(usize, &mut [U])>(&self, out: &mut [U], bounds: &[usize], f: G) {
        let (a, b) = (bounds[self.rank], bounds[self.rank + 1]);
        f(a, &mut out[a..b]);
        self.post(out, a, b);
        words_mut(out).copy_from_slice(&self.board.lock().unwrap());
        // Nobody writes the next exchange before everybody has read this one.
        self.barrier.wait();
    }

    fn exchanges_halos(&self) -> bool {
        self.halos
    }

    fn share_halo<U: Plain, G: FnOnce(usize, &mut [U])>(&self, out: &mut [U], halo: &Halo, f: G) {
        let own = halo.own();
        f(own.start, &mut out[own.clone()]);
        self.post(out, own.start, own.end);
        let per = std::mem::size_of::<U>() / 4;
        {
            let board = self.board.lock().unwrap();
            for &i in halo.recv.iter().flatten() {
                let i = i as usize;
                words_mut(&mut out[i..i + 1]).copy_from_slice(&board[i * per..(i + 1) * per]);
            }
        }
        self.barrier.wait();
    }
}

type Op = SphAle<f64, 2, WendlandC4, Tait<f64>, LowDissipation, VanLeer, FaceGradient, Eulerian>;

/// A refined cylinder scene (two spacings, walls, inlet and outlet ghosts) with a velocity
/// field that varies everywhere, its operator and state.
fn cylinder() -> (Op, State<f64, 2>) {
    let set = BodyFlow {
        body: Body::circle(Vector([0.0, 0.0]), 1.0),
        upstream: 3.0,
        downstream: 4.0,
        height: 6.0,
        dx: 1.0 / 8.0,
        levels: 2,
        band: 6.0,
        wake: 1.0,
        h_over_dx: 1.5,
        velocity: 1.0,
        inlet_relaxation: None,
        outlet_pressure: 0.0,
        clearance: 0.0,
        layers: 6,
    }
    .build::<WendlandC4>()
    .unwrap();
    let n = set.x.len();
    assert!(
        n > 1000 && set.walls.x.len() > 20 && set.n_active < n,
        "{n} particles, {} active, {} wall elements",
        set.n_active,
        set.walls.x.len()
    );
    let eos = Tait::new(1.0, 10.0);
    let v: Vec<Vector<f64, 2>> = set
        .x
        .iter()
        .map(|x: &Vector<f64, 2>| Vector([1.0 + 0.1 * (2.0 * x[1]).sin(), 0.05 * (3.0 * x[0]).cos()]))
        .collect();
    let rho: Vec<f64> = set.x.iter().map(|x| eos.density(0.02 * x[0])).collect();
    let s = State::from_primitive(set.x.clone(), set.vol.clone(), &rho, &v);
    let op = SphAle::builder(eos, set.domain, set.h.clone())
        .config(Config {
            mu: 0.01,
            ..Config::default()
        })
        .ghosts(set.n_active)
        .walls(set.walls.clone())
        .build();
    (op, s)
}

/// Runs `work` on `size` threads, each a [`Rank`] (keeping halos if `halos`) with its own copy
/// of `op`, and returns their results in rank order.
fn on_ranks<R: Send>(op: &Op, size: usize, halos: bool, work: impl Fn(&Rank<'_>, &mut Op) -> R + Sync) -> Vec<R> {
    let barrier = Barrier::new(size);
    let board = Mutex::new(Vec::new());
    std::thread::scope(|scope| {
        let handles: Vec<_> = (0..size)
            .map(|rank| {
                let mut op = op.clone();
                let (barrier, board, work) = (&barrier, &board, &work);
                scope.spawn(move || {
                    let exec = Rank {
                        rank,
                        size,
                        barrier,
                        board,
                        halos,
                    };
                    work(&exec, &mut op)
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    })
}

#[test]
fn ranks_sharing_the_right_hand_side_give_the_one_process_bits() {
    let (op, s) = cylinder();
    let mut serial = op.clone();
    let mut ds = State::zeros(s.len());
    serial.rhs(0.0, &s, &mut (), &mut ds);
    let planes = [-1.0, 0.7, 2.5];
    let flux: Vec<u64> = planes
        .iter()
        .map(|&at| serial.mass_flux_through(&s.x, 0, at).to_bits())
        .collect();
    for size in [2, 3, 4] {
        let results = on_ranks(&op, size, false, |exec, op| {
            let mut ds = State::zeros(s.len());
            // Two evaluations: the second one reuses the first one's buffers.
            op.rhs_with(exec, 0.0, &s, &mut (), &mut ds);
            op.rhs_with(exec, 0.0, &s, &mut (), &mut ds);
            op.complete_pair_fluxes(exec);
            let flux: Vec<u64> = planes
                .iter()
                .map(|&at| op.mass_flux_through(&s.x, 0, at).to_bits())
                .collect();
            (ds, flux)
        });
        for (rank, (ds_rank, flux_rank)) in results.iter().enumerate() {
            assert!(*ds_rank == ds, "{size} ranks: rank {rank}'s right-hand side differs");
            assert_eq!(*flux_rank, flux, "{size} ranks: rank {rank}'s pair fluxes differ");
        }
    }
}

#[test]
fn ranks_keeping_halos_compute_their_particles_from_their_halo_alone() {
    let (op, s) = cylinder();
    let mut serial = op.clone();
    let mut ds = State::zeros(s.len());
    serial.rhs(0.0, &s, &mut (), &mut ds);
    let n = s.len();
    for size in [2, 3, 4] {
        let results = on_ranks(&op, size, true, |exec, op| {
            let mut ds = State::zeros(s.len());
            // The first evaluation settles the halo; the second sees NaN wherever this rank
            // keeps nothing current, which no rate it computes may read.
            op.rhs_with(exec, 0.0, &s, &mut (), &mut ds);
            let halo = op.halo().expect("a fixed scene keeps a halo").clone();
            let mut poisoned = s.clone();
            for i in (0..s.len()).filter(|&i| !halo.is_current(i)) {
                poisoned.mass[i] = f64::NAN;
                poisoned.mom[i] = Vector([f64::NAN; 2]);
            }
            op.rhs_with(exec, 0.0, &poisoned, &mut (), &mut ds);
            (ds, halo)
        });
        let bits = |st: &State<f64, 2>, i: usize| (st.mass[i].to_bits(), st.mom[i].0.map(f64::to_bits));
        let mut owners = vec![0usize; n];
        for (rank, (ds_rank, halo)) in results.iter().enumerate() {
            let own = halo.own();
            assert!(!own.is_empty(), "{size} ranks: rank {rank} owns nothing");
            owners[own.clone()].iter_mut().for_each(|o| *o += 1);
            assert!(halo.halo_len() > 0 && halo.halo_len() < n - own.len());
            for i in 0..n {
                if halo.is_current(i) {
                    assert_eq!(
                        bits(ds_rank, i),
                        bits(&ds, i),
                        "{size} ranks: rank {rank}, particle {i}"
                    );
                } else {
                    assert_eq!((ds_rank.mass[i], ds_rank.mom[i]), (0.0, Vector::zero()));
                }
            }
            // What each rank sends another is what that one receives from it.
            for (q, (_, other)) in results.iter().enumerate() {
                assert_eq!(halo.send[q], other.recv[rank], "{size} ranks: {rank} to {q}");
            }
        }
        assert!(
            owners.iter().all(|&o| o == 1),
            "{size} ranks: every particle owned once"
        );
    }
}

/// The first of two processes, alone: it fills its own parts and receives nothing.
struct FirstOfTwo;

impl Executor for FirstOfTwo {
    fn chunks<U: Plain, G: Fn(usize, &mut [U]) + Sync>(&self, out: &mut [U], f: G) {
        f(0, out)
    }

    fn process(&self) -> (usize, usize) {
        (0, 2)
    }

    fn share<U: Plain, G: FnOnce(usize, &mut [U])>(&self, out: &mut [U], bounds: &[usize], f: G) {
        f(bounds[0], &mut out[bounds[0]..bounds[1]]);
    }
}

#[test]
#[should_panic(expected = "call complete_pair_fluxes first")]
fn reading_one_share_of_the_pair_fluxes_as_all_of_them_is_stopped() {
    let (mut op, s) = cylinder();
    let mut ds = State::zeros(s.len());
    op.rhs_with(&FirstOfTwo, 0.0, &s, &mut (), &mut ds);
    op.mass_flux_through(&s.x, 0, 0.7);
}

#[test]
fn a_partition_that_leaves_a_process_without_particles_is_refused() {
    let (mut op, s) = cylinder();
    let n = s.len();
    // Before the first build the shares are equal counts, after it they follow the pairs.
    for built in [false, true] {
        if built {
            op.rhs(0.0, &s, &mut (), &mut State::zeros(n));
        }
        let bounds = op.partition(4).unwrap();
        assert!(bounds.len() == 5 && bounds[0] == 0 && bounds[4] == n && bounds.windows(2).all(|w| w[0] < w[1]));
        let e = op.partition(n + 1).unwrap_err();
        assert!(
            e.contains(&format!("{n} particles cannot be shared among {} processes", n + 1)) && e.contains("own none"),
            "{e}"
        );
    }
}
