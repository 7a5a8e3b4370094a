//! What the caller plugs into an evaluation: the [`Boundary`] that imposes ghost states, the
//! [`StageTimer`] that times the [`Stage`]s, and the [`Executor`] that runs the loops.

use super::Halo;
use crate::{Matrix, Primitives, Real, Vector};
use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;

/// A boundary plugin that imposes the state of ghost particles (indices `>= n_active`: inlet and
/// outlet buffers) before the fluxes are computed. `()` does nothing.
pub trait Boundary<T: Real, const D: usize> {
    /// Overwrites `prim` (density, velocity, pressure, sound speed) of the ghost particles.
    fn impose(&mut self, t: T, x: &[Vector<T, D>], n_active: usize, prim: &mut Primitives<T, D>);

    /// What the plugin carries from one call to the next (a filter's memory, say), so that a
    /// checkpoint can store it. Empty, the default, for a plugin without memory.
    fn memory(&self) -> Vec<T> {
        Vec::new()
    }

    /// Puts back what [`Boundary::memory`] returned. An empty slice means "start afresh" (a
    /// checkpoint written without it); any other length than the plugin's is an error, with a
    /// message saying what was expected.
    fn restore_memory(&mut self, memory: &[T]) -> Result<(), String> {
        if memory.is_empty() {
            Ok(())
        } else {
            Err(format!(
                "this boundary keeps no memory, but {} values were given",
                memory.len()
            ))
        }
    }

    /// Tells the plugin that `count` particles were inserted at index `at`, where the first
    /// ghost was (a split, [`SphAle::split_particles`](super::SphAle::split_particles)): the
    /// active particles keep their indices, every ghost moves up by `count`. The default
    /// refuses, so that a plugin holding ghost indices is never left with stale ones; a plugin
    /// that holds none returns `Ok`.
    fn particles_inserted(&mut self, at: usize, count: usize) -> Result<(), String> {
        let _ = (at, count);
        Err("this boundary cannot follow particles inserted before its ghosts".into())
    }

    /// The particles whose primitives [`Boundary::impose`] reads (the donors of its ghosts,
    /// say), so that a distributed run keeps them current on every process. `None`, the
    /// default, when the plugin does not say: every process then keeps every particle current.
    fn reads(&self) -> Option<Vec<usize>> {
        None
    }
}

impl<T: Real, const D: usize> Boundary<T, D> for () {
    #[inline(always)]
    fn impose(&mut self, _t: T, _x: &[Vector<T, D>], _n: usize, _prim: &mut Primitives<T, D>) {}

    fn particles_inserted(&mut self, _at: usize, _count: usize) -> Result<(), String> {
        Ok(())
    }

    fn reads(&self) -> Option<Vec<usize>> {
        Some(Vec::new())
    }
}

// ANCHOR: stage_timer
/// The phases of one right-hand side, as reported to a [`StageTimer`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Stage {
    /// The moving frames' Verlet-list search, only when a particle has moved more than half
    /// the skin (the Eulerian frame's one search is part of [`Stage::Build`]).
    Search,
    /// Pair geometry, from the Verlet list in a moving frame; neighbour search and pair
    /// geometry at once in the Eulerian frame ([`SphAle::build`](super::SphAle::build), once).
    Build,
    /// Density, velocity, pressure and sound speed of every particle.
    Primitives,
    /// The [`Boundary`] plugin imposing the ghost particles' states.
    Boundary,
    /// The transport velocities of a shifting frame (only there).
    Shifting,
    /// Renormalised density and velocity gradients (MUSCL and face-gradient viscosity).
    Gradients,
    /// Reconstruction, Riemann problem and viscous term of every pair.
    PairFluxes,
    /// Sums of the pair and wall fluxes per particle.
    Gather,
    /// Gravity and the derivative of the state.
    Assemble,
}

impl Stage {
    /// Every stage, in the order an evaluation runs them, which is also their declaration
    /// order (`stage as usize` indexes this array).
    pub const ALL: [Stage; 9] = [
        Stage::Search,
        Stage::Build,
        Stage::Primitives,
        Stage::Boundary,
        Stage::Shifting,
        Stage::Gradients,
        Stage::PairFluxes,
        Stage::Gather,
        Stage::Assemble,
    ];
    /// Short name for reports.
    pub fn name(self) -> &'static str {
        match self {
            Stage::Search => "search",
            Stage::Build => "build",
            Stage::Primitives => "primitives",
            Stage::Boundary => "boundary",
            Stage::Shifting => "shifting",
            Stage::Gradients => "gradients",
            Stage::PairFluxes => "pair_fluxes",
            Stage::Gather => "gather",
            Stage::Assemble => "assemble",
        }
    }
}

/// Told when each [`Stage`] of a right-hand side begins and ends, to time them (the kernel has
/// no clock: the caller brings one). `()` does nothing and compiles away.
pub trait StageTimer {
    /// Stage `stage` begins.
    fn begin(&mut self, stage: Stage);
    /// Stage `stage` ends.
    fn end(&mut self, stage: Stage);
}

impl StageTimer for () {
    #[inline(always)]
    fn begin(&mut self, _stage: Stage) {}
    #[inline(always)]
    fn end(&mut self, _stage: Stage) {}
}
// ANCHOR_END: stage_timer

/// Runs the operator's data-parallel loops. [`Serial`] runs them on the calling thread; a
/// threaded executor (sph-solvers' `rayon` feature) splits `out` into chunks; a distributed one
/// (its `mpi` feature) has each process fill a part and exchanges the parts as [`words`].
pub trait Executor: Sync {
    /// Calls `f(first_index, chunk)` on disjoint chunks that together cover `out`.
    fn chunks<U: Plain, G: Fn(usize, &mut [U]) + Sync>(&self, out: &mut [U], f: G);

    /// This process's index and the number of processes that share the loops: `(0, 1)` but
    /// for a distributed executor.
    fn process(&self) -> (usize, usize) {
        (0, 1)
    }

    /// Fills this process's part of `out`, `out[bounds[p]..bounds[p + 1]]` for process `p`,
    /// with `f(bounds[p], part)`, then gives every process the parts the others filled.
    /// `bounds` runs from 0 to `out.len()` with one entry more than there are processes; for
    /// one process (the default) this is `f(0, out)`.
    fn share<U: Plain, G: FnOnce(usize, &mut [U])>(&self, out: &mut [U], bounds: &[usize], f: G) {
        let _ = bounds;
        f(0, out)
    }

    /// Whether [`Executor::share_halo`] moves data between processes, so that the operator may
    /// keep current only each process's own particles and its halo ([`Halo`]) where the
    /// scene allows it. `false`, the default: every process receives every particle's
    /// gradients and sums through [`Executor::share`].
    fn exchanges_halos(&self) -> bool {
        false
    }

    /// Fills this process's own part of `out` (`halo.own()`) with `f(first, part)`, then
    /// writes into `out` the entries this process reads from the others (`halo.recv`) with the
    /// values their owners computed (each process sends its `halo.send` lists). Only the fill,
    /// the default, for an executor that does not exchange halos.
    fn share_halo<U: Plain, G: FnOnce(usize, &mut [U])>(&self, out: &mut [U], halo: &Halo, f: G) {
        let own = halo.own();
        f(own.start, &mut out[own])
    }
}

/// What the operator's loops write: values made of `f32`s or `f64`s only, with no padding and
/// no pointers, so that an executor may copy them between processes as 32-bit [`words`].
///
/// # Safety
/// An implementor must consist of `f32` or `f64` fields only (directly, or through arrays and
/// `#[repr(C)]` or `#[repr(transparent)]` structs of them): no padding byte, every bit pattern a
/// valid value, size and alignment multiples of 4.
pub unsafe trait Plain: Copy + Send + Sync + 'static {}

// SAFETY: each is a float, or an array or `repr(C)`/`repr(transparent)` struct of one `Real`
// type, which is `f32` or `f64` (the trait is sealed).
unsafe impl<T: Real> Plain for T {}
unsafe impl<T: Real, const D: usize> Plain for Vector<T, D> {}
unsafe impl<T: Real, const D: usize> Plain for Matrix<T, D> {}

/// The 32-bit words that hold `data`, for an executor that sends them to other processes.
pub fn words<U: Plain>(data: &[U]) -> &[u32] {
    let n = core::mem::size_of_val(data) / 4;
    // SAFETY: `U: Plain` has no padding and an alignment of at least 4, so its bytes are
    // initialised and the pointer is aligned for `u32`; the length covers the same bytes.
    unsafe { core::slice::from_raw_parts(data.as_ptr().cast::<u32>(), n) }
}

/// [`words`], writable: whatever is written is a valid `U` (every bit pattern is).
pub fn words_mut<U: Plain>(data: &mut [U]) -> &mut [u32] {
    let n = core::mem::size_of_val(data) / 4;
    // SAFETY: as in `words`; any bit pattern written through the words is a valid `U`.
    unsafe { core::slice::from_raw_parts_mut(data.as_mut_ptr().cast::<u32>(), n) }
}

/// The single-threaded executor.
#[derive(Clone, Copy, Debug, Default)]
pub struct Serial;

impl Executor for Serial {
    #[inline]
    fn chunks<U: Plain, G: Fn(usize, &mut [U]) + Sync>(&self, out: &mut [U], f: G) {
        f(0, out)
    }
}
