//! What the run-time model choice costs: the operator with the models as types against the
//! same models as run-time values (`AnyRiemann`, `AnyLimiter`, `AnyViscosity`, what the `sph`
//! binary runs), on the 64 x 64 periodic vortex. The two are timed in turn, 50 right-hand
//! sides per sample, and the fastest of 30 samples of each is kept, so that a neighbour's load
//! on a shared machine slows both alike and drops out; criterion's separate groups (`skip`,
//! `chosen-at-run-time`) do not interleave and drifted by more than the difference here.
//!
//! ```sh
//! cargo bench -p sph-kernel --bench dispatch
//! ```

mod common;

use common::{checked_rhs, operator, state, SIDE};
use sph_kernel::*;
use std::time::Instant;

type Op<R, L, V> = SphAle<f64, 2, WendlandC4, Tait<f64>, R, L, V, Eulerian>;

/// Seconds per right-hand side of one sample.
fn sample<R: RiemannSolver<f64>, L: Limiter, V: Viscosity<f64, 2>>(
    op: &mut Op<R, L, V>,
    s: &State<f64, 2>,
    ds: &mut State<f64, 2>,
) -> f64 {
    let t = Instant::now();
    for _ in 0..50 {
        op.rhs(0.0, s, &mut (), ds);
    }
    t.elapsed().as_secs_f64() / 50.0
}

/// The fastest sample of the typed and the run-time operators, timed in turn.
fn compare<R, L, V>(label: &str, mut typed: Op<R, L, V>, mut chosen: Op<AnyRiemann, AnyLimiter, AnyViscosity>)
where
    R: RiemannSolver<f64>,
    L: Limiter,
    V: Viscosity<f64, 2>,
{
    let s = state::<f64>(SIDE);
    let (a, b) = (checked_rhs(&mut typed, &s), checked_rhs(&mut chosen, &s));
    assert_eq!(a, b, "{label}: the run-time choice changed the right-hand side");
    let mut ds = State::zeros(s.len());
    let (mut t, mut c) = (f64::MAX, f64::MAX);
    for _ in 0..30 {
        t = t.min(sample(&mut typed, &s, &mut ds));
        c = c.min(sample(&mut chosen, &s, &mut ds));
    }
    println!(
        "{label:40} types {:.3} ms, run-time {:.3} ms ({:+.1} %)",
        t * 1e3,
        c * 1e3,
        (c / t - 1.0) * 100.0
    );
}

fn main() {
    // `cargo bench` passes `--bench`; this target takes no options.
    compare(
        "low-dissipation / van Leer / face-gradient",
        operator(SIDE, WendlandC4, LowDissipation, VanLeer, FaceGradient, Eulerian),
        operator(
            SIDE,
            WendlandC4,
            AnyRiemann::LowDissipation,
            AnyLimiter::VanLeer,
            AnyViscosity::FaceGradient,
            Eulerian,
        ),
    );
    compare(
        "acoustic / van Leer / Morris",
        operator(SIDE, WendlandC4, Acoustic, VanLeer, Morris, Eulerian),
        operator(
            SIDE,
            WendlandC4,
            AnyRiemann::Acoustic,
            AnyLimiter::VanLeer,
            AnyViscosity::Morris,
            Eulerian,
        ),
    );
    compare(
        "exact / minmod / Morris",
        operator(SIDE, WendlandC4, Exact::default(), Minmod, Morris, Eulerian),
        operator(
            SIDE,
            WendlandC4,
            AnyRiemann::Exact(Exact::default()),
            AnyLimiter::Minmod,
            AnyViscosity::Morris,
            Eulerian,
        ),
    );
    compare(
        "low-dissipation / first order / Morris",
        operator(SIDE, WendlandC4, LowDissipation, FirstOrder, Morris, Eulerian),
        operator(
            SIDE,
            WendlandC4,
            AnyRiemann::LowDissipation,
            AnyLimiter::FirstOrder,
            AnyViscosity::Morris,
            Eulerian,
        ),
    );
}
