//! What a scene saves by not doing what it does not need, each as an on/off pair of lines on
//! the 64 x 64 periodic vortex (Wendland C4, low-dissipation solver; one right-hand side per
//! iteration, throughput in pair interactions):
//!
//! - `frame`: the Eulerian frame reuses its neighbour lists, kernel gradients and
//!   renormalisation matrices (`eulerian-reuse`); against rebuilding them before every
//!   evaluation in the same frame (`eulerian-rebuild`, bit-identical result) and the
//!   Lagrangian frame, which rebuilds them at every evaluation (`lagrangian`);
//! - `viscosity`: `Inviscid` compiles the viscous term out; against `Morris` and
//!   `FaceGradient` (van Leer);
//! - `reconstruction`: `FirstOrder` against van Leer, with `Morris` (first order then skips
//!   the gradient pass) and with `FaceGradient` (which needs the gradients anyway, so first
//!   order only skips the reconstruction);
//! - `chosen-at-run-time`: the Riemann solver, the limiter and the viscous model as types
//!   against the same models as run-time choices (`AnyRiemann`, `AnyLimiter`, `AnyViscosity`,
//!   what the `sph` binary runs).
//!
//! ```sh
//! cargo bench -p sph-kernel --bench skip
//! ```

mod common;

use common::{checked_rhs, operator, state, time_rhs, ThreadCpu, SIDE};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use sph_kernel::*;
use std::hint::black_box;

type Op<L, V, F> = SphAle<f64, 2, WendlandC4, Tait<f64>, LowDissipation, L, V, F>;

fn frame(c: &mut Criterion<ThreadCpu>) {
    let s = state::<f64>(SIDE);
    let mut g = c.benchmark_group("skip/frame");
    time_rhs(
        &mut g,
        "eulerian-reuse",
        operator(SIDE, WendlandC4, LowDissipation, VanLeer, FaceGradient, Eulerian),
        &s,
    );
    // The rebuild gives the same bits: the reuse saves work, not accuracy.
    let mut op = operator(SIDE, WendlandC4, LowDissipation, VanLeer, FaceGradient, Eulerian);
    let reused = checked_rhs(&mut op, &s);
    op.build(&s);
    let rebuilt = checked_rhs(&mut op, &s);
    assert_eq!(reused, rebuilt, "a rebuild changed the right-hand side");
    let mut ds = rebuilt;
    g.throughput(Throughput::Elements(op.pair_count() as u64));
    g.bench_function("eulerian-rebuild", |b| {
        b.iter(|| {
            op.build(black_box(&s));
            op.rhs(0.0, black_box(&s), &mut (), &mut ds);
            black_box(&ds);
        })
    });
    time_rhs(
        &mut g,
        "lagrangian",
        operator(SIDE, WendlandC4, LowDissipation, VanLeer, FaceGradient, Lagrangian),
        &s,
    );
    g.finish();
}

fn viscosity(c: &mut Criterion<ThreadCpu>) {
    const { assert!(!<Inviscid as Viscosity<f64, 2>>::ACTIVE) };
    let s = state::<f64>(SIDE);
    // The viscous term contributes where it is on (so compiling it out removes real work).
    let inviscid = checked_rhs(
        &mut operator(SIDE, WendlandC4, LowDissipation, VanLeer, Inviscid, Eulerian),
        &s,
    );
    let morris = checked_rhs(
        &mut operator(SIDE, WendlandC4, LowDissipation, VanLeer, Morris, Eulerian),
        &s,
    );
    assert_ne!(inviscid.mom, morris.mom, "Morris viscosity changed nothing");
    let mut g = c.benchmark_group("skip/viscosity");
    let op = operator(SIDE, WendlandC4, LowDissipation, VanLeer, Inviscid, Eulerian);
    time_rhs(&mut g, "inviscid", op, &s);
    let op = operator(SIDE, WendlandC4, LowDissipation, VanLeer, Morris, Eulerian);
    time_rhs(&mut g, "morris", op, &s);
    let op = operator(SIDE, WendlandC4, LowDissipation, VanLeer, FaceGradient, Eulerian);
    time_rhs(&mut g, "face-gradient", op, &s);
    g.finish();
}

fn reconstruction(c: &mut Criterion<ThreadCpu>) {
    // What each pair of lines compares: the gradient pass is skipped only by first order with
    // a viscosity that does not read velocity gradients.
    fn needs<L: Limiter, V: Viscosity<f64, 2>>(l: L, v: V) -> bool {
        let op: Op<L, V, Eulerian> = operator(SIDE, WendlandC4, LowDissipation, l, v, Eulerian);
        op.needs_gradients()
    }
    assert!(!needs(FirstOrder, Morris));
    assert!(needs(VanLeer, Morris));
    assert!(needs(FirstOrder, FaceGradient));
    let s = state::<f64>(SIDE);
    let mut g = c.benchmark_group("skip/reconstruction");
    let op = operator(SIDE, WendlandC4, LowDissipation, FirstOrder, Morris, Eulerian);
    time_rhs(&mut g, "first-order/morris", op, &s);
    let op = operator(SIDE, WendlandC4, LowDissipation, VanLeer, Morris, Eulerian);
    time_rhs(&mut g, "van-leer/morris", op, &s);
    let op = operator(SIDE, WendlandC4, LowDissipation, FirstOrder, FaceGradient, Eulerian);
    time_rhs(&mut g, "first-order/face-gradient", op, &s);
    let op = operator(SIDE, WendlandC4, LowDissipation, VanLeer, FaceGradient, Eulerian);
    time_rhs(&mut g, "van-leer/face-gradient", op, &s);
    g.finish();
}

fn chosen_at_run_time(c: &mut Criterion<ThreadCpu>) {
    // The same models as types and as run-time choices: the same bits, and what the choices'
    // matches cost.
    let s = state::<f64>(SIDE);
    let typed = checked_rhs(
        &mut operator(SIDE, WendlandC4, LowDissipation, VanLeer, FaceGradient, Eulerian),
        &s,
    );
    let chosen = checked_rhs(
        &mut operator(
            SIDE,
            WendlandC4,
            AnyRiemann::LowDissipation,
            AnyLimiter::VanLeer,
            AnyViscosity::FaceGradient,
            Eulerian,
        ),
        &s,
    );
    assert_eq!(typed, chosen, "the run-time choice changed the right-hand side");
    let mut g = c.benchmark_group("skip/chosen-at-run-time");
    let op = operator(SIDE, WendlandC4, LowDissipation, VanLeer, FaceGradient, Eulerian);
    time_rhs(&mut g, "types/van-leer/face-gradient", op, &s);
    let op = operator(
        SIDE,
        WendlandC4,
        AnyRiemann::LowDissipation,
        AnyLimiter::VanLeer,
        AnyViscosity::FaceGradient,
        Eulerian,
    );
    time_rhs(&mut g, "run-time/van-leer/face-gradient", op, &s);
    let op = operator(SIDE, WendlandC4, LowDissipation, VanLeer, Morris, Eulerian);
    time_rhs(&mut g, "types/van-leer/morris", op, &s);
    let op = operator(
        SIDE,
        WendlandC4,
        AnyRiemann::LowDissipation,
        AnyLimiter::VanLeer,
        AnyViscosity::Morris,
        Eulerian,
    );
    time_rhs(&mut g, "run-time/van-leer/morris", op, &s);
    g.finish();
}

criterion_group! {
    name = benches;
    config = common::config();
    targets = frame, viscosity, reconstruction, chosen_at_run_time
}
criterion_main!(benches);
