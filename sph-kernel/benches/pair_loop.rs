//! The pair loop: one right-hand side of the SPH-ALE operator on the 64 x 64 periodic vortex
//! (Eulerian frame, so the neighbour lists are built once, before the timing), per kernel,
//! per Riemann solver and per float type. Throughput is in pair interactions.
//!
//! The Eulerian right-hand side reads kernel gradients stored at the build and evaluates no
//! kernel, so the three kernel lines time the same arithmetic on different numbers (and the
//! same pairs: all three have support `2h`); what a kernel costs is in the `neighbours`
//! bench's `build` lines.
//!
//! ```sh
//! cargo bench -p sph-kernel --bench pair_loop
//! ```

mod common;

use common::{operator, state, time_rhs, ThreadCpu, SIDE};
use criterion::{criterion_group, criterion_main, Criterion};
use sph_kernel::*;

/// Wendland C4, C2 and the cubic spline with the CLI's default models (low-dissipation,
/// van Leer, face-gradient viscosity).
fn kernels(c: &mut Criterion<ThreadCpu>) {
    let s = state::<f64>(SIDE);
    let mut g = c.benchmark_group("pair_loop/kernel");
    let op = operator(SIDE, WendlandC4, LowDissipation, VanLeer, FaceGradient, Eulerian);
    time_rhs(&mut g, WendlandC4::NAME, op, &s);
    let op = operator(SIDE, WendlandC2, LowDissipation, VanLeer, FaceGradient, Eulerian);
    time_rhs(&mut g, WendlandC2::NAME, op, &s);
    let op = operator(SIDE, CubicSpline, LowDissipation, VanLeer, FaceGradient, Eulerian);
    time_rhs(&mut g, CubicSpline::NAME, op, &s);
    g.finish();
}

/// The three Riemann solvers with Wendland C4 and the other defaults.
fn riemann(c: &mut Criterion<ThreadCpu>) {
    let s = state::<f64>(SIDE);
    let mut g = c.benchmark_group("pair_loop/riemann");
    let op = operator(SIDE, WendlandC4, Acoustic, VanLeer, FaceGradient, Eulerian);
    time_rhs(&mut g, <Acoustic as RiemannSolver<f64>>::NAME, op, &s);
    let op = operator(SIDE, WendlandC4, LowDissipation, VanLeer, FaceGradient, Eulerian);
    time_rhs(&mut g, <LowDissipation as RiemannSolver<f64>>::NAME, op, &s);
    let op = operator(SIDE, WendlandC4, Exact::default(), VanLeer, FaceGradient, Eulerian);
    time_rhs(&mut g, <Exact as RiemannSolver<f64>>::NAME, op, &s);
    g.finish();
}

/// The default models in f64 and in f32 (the operator is generic over `Real`).
fn precision(c: &mut Criterion<ThreadCpu>) {
    let mut g = c.benchmark_group("pair_loop/real");
    let op = operator(SIDE, WendlandC4, LowDissipation, VanLeer, FaceGradient, Eulerian);
    time_rhs::<f64, _, _, _, _, _>(&mut g, "f64", op, &state(SIDE));
    let op = operator(SIDE, WendlandC4, LowDissipation, VanLeer, FaceGradient, Eulerian);
    time_rhs::<f32, _, _, _, _, _>(&mut g, "f32", op, &state(SIDE));
    g.finish();
}

criterion_group! {
    name = benches;
    config = common::config();
    targets = kernels, riemann, precision
}
criterion_main!(benches);
