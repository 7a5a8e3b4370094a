//! The scene every benchmark of this crate times: a Taylor-Green vortex on a periodic unit box
//! (`n x n` particles, `h = 1.5 dx`, Tait with `c0 = 10`, Re = 100), built by hand so that the
//! benches depend on nothing but this crate.
//!
//! Each helper checks what the timed code computes before a benchmark times it, so a line
//! that claims "the pair loop" or "the neighbour search" does that work and gets the answer.
//!
//! The clock is the benchmark thread's CPU time ([`ThreadCpu`]), not the wall clock: the
//! timed code is single-threaded, and on a machine shared with other jobs the CPU time is
//! what one core spends on it (the wall time also counts the other jobs' turns).

#![allow(dead_code)]

use criterion::measurement::{Measurement, ValueFormatter, WallTime};
use criterion::{BenchmarkGroup, Criterion, Throughput};
use sph_kernel::*;
use std::f64::consts::PI;
use std::hint::black_box;
use std::time::Duration;

/// Particles per side of the timed box (4,096 particles, 49,152 pairs).
pub const SIDE: usize = 64;

/// Smoothing length over spacing (the cases' default).
pub const H_OVER_DX: f64 = 1.5;

/// The CPU time of the calling thread (`CLOCK_THREAD_CPUTIME_ID`; wall time where there is
/// no such clock).
pub struct ThreadCpu;

#[cfg(unix)]
fn now() -> Duration {
    let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: `ts` is a valid timespec for the call to write into.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    assert_eq!(rc, 0, "clock_gettime(CLOCK_THREAD_CPUTIME_ID) failed");
    Duration::new(ts.tv_sec as u64, ts.tv_nsec as u32)
}

#[cfg(not(unix))]
fn now() -> Duration {
    use std::sync::OnceLock;
    use std::time::Instant;
    static T0: OnceLock<Instant> = OnceLock::new();
    T0.get_or_init(Instant::now).elapsed()
}

static WALL: WallTime = WallTime;

impl Measurement for ThreadCpu {
    type Intermediate = Duration;
    type Value = Duration;
    fn start(&self) -> Duration {
        now()
    }
    fn end(&self, t0: Duration) -> Duration {
        now() - t0
    }
    fn add(&self, a: &Duration, b: &Duration) -> Duration {
        *a + *b
    }
    fn zero(&self) -> Duration {
        Duration::ZERO
    }
    fn to_f64(&self, v: &Duration) -> f64 {
        v.as_nanos() as f64
    }
    fn formatter(&self) -> &dyn ValueFormatter {
        // Nanoseconds, like the wall clock's.
        WALL.formatter()
    }
}

/// The benches' configuration: thread CPU time, short timings (the whole suite runs in a few
/// minutes on two cores).
pub fn config() -> Criterion<ThreadCpu> {
    Criterion::default()
        .with_measurement(ThreadCpu)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3))
        .sample_size(20)
}

/// The group type of the benches.
pub type Group<'a> = BenchmarkGroup<'a, ThreadCpu>;

/// The periodic box: positions, volumes, domain, spacing.
pub fn lattice<T: Real>(n: usize) -> (Vec<Vector<T, 2>>, Vec<T>, Domain<T, 2>, T) {
    let dx = 1.0 / n as f64;
    let x = (0..n * n)
        .map(|k| Vector([T::lit(((k % n) as f64 + 0.5) * dx), T::lit(((k / n) as f64 + 0.5) * dx)]))
        .collect();
    let vol = vec![T::lit(dx * dx); n * n];
    let domain = Domain::periodic(Vector([T::zero(), T::zero()]), Vector([T::one(), T::one()]));
    (x, vol, domain, T::lit(dx))
}

/// The equation of state of the scene.
pub fn eos<T: Real>() -> Tait<T> {
    Tait::new(T::one(), T::lit(10.0))
}

/// The Taylor-Green state (velocity amplitude 1, pressure in balance with it).
pub fn state<T: Real>(n: usize) -> State<T, 2> {
    let (x, vol, _, _) = lattice::<T>(n);
    let e = eos::<T>();
    let k = 2.0 * PI;
    let (rho, v): (Vec<T>, Vec<Vector<T, 2>>) = x
        .iter()
        .map(|p: &Vector<T, 2>| {
            let (px, py) = (p[0].to_f64_(), p[1].to_f64_());
            let pr = -0.25 * ((2.0 * k * px).cos() + (2.0 * k * py).cos());
            let v = Vector([
                T::lit(-(k * px).cos() * (k * py).sin()),
                T::lit((k * px).sin() * (k * py).cos()),
            ]);
            (e.density(T::lit(pr)), v)
        })
        .unzip();
    State::from_primitive(x, vol, &rho, &v)
}

/// An operator for the scene with the given models (`mu = 0.01`, the defaults otherwise).
#[allow(clippy::type_complexity)]
pub fn operator<T, K, R, L, V, F>(
    n: usize,
    kernel: K,
    riemann: R,
    limiter: L,
    viscosity: V,
    frame: F,
) -> SphAle<T, 2, K, Tait<T>, R, L, V, F>
where
    T: Real,
    K: Kernel,
    R: RiemannSolver<T>,
    L: Limiter,
    V: Viscosity<T, 2>,
    F: Frame,
{
    let (_, _, domain, dx) = lattice::<T>(n);
    let config = Config {
        mu: T::lit(0.01),
        ..Config::default()
    };
    SphAle::new(
        kernel,
        eos::<T>(),
        riemann,
        limiter,
        viscosity,
        frame,
        config,
        domain,
        vec![T::lit(H_OVER_DX) * dx; n * n],
    )
}

/// One right-hand side, checked: finite, not zero (the vortex is not at rest) and conservative
/// (the mass and momentum rates sum to zero on a periodic box, to round-off).
pub fn checked_rhs<T, K, R, L, V, F>(op: &mut SphAle<T, 2, K, Tait<T>, R, L, V, F>, s: &State<T, 2>) -> State<T, 2>
where
    T: Real,
    K: Kernel,
    R: RiemannSolver<T>,
    L: Limiter,
    V: Viscosity<T, 2>,
    F: Frame,
{
    let mut ds = State::zeros(s.len());
    op.rhs(T::zero(), s, &mut (), &mut ds);
    let (mut mass, mut mom, mut scale) = (0.0f64, [0.0f64; 2], 0.0f64);
    for i in 0..s.len() {
        assert!(ds.mass[i].is_finite() && ds.mom[i].is_finite(), "rhs not finite at {i}");
        mass += ds.mass[i].to_f64_();
        for (m, q) in mom.iter_mut().zip(ds.mom[i].0) {
            *m += q.to_f64_();
        }
        scale = scale.max(ds.mom[i].norm().to_f64_());
    }
    assert!(scale > 0.0, "the vortex has a zero right-hand side");
    let tol = scale * s.len() as f64 * T::epsilon().to_f64_() * 10.0;
    assert!(mass.abs() < tol, "mass rates sum to {mass:e} (tolerance {tol:e})");
    assert!(
        mom[0].abs() < tol && mom[1].abs() < tol,
        "momentum rates sum to {mom:?}"
    );
    ds
}

/// Times `op.rhs` on the scene after checking it, with the throughput in pair interactions
/// (pairs of the neighbour build per evaluation).
pub fn time_rhs<T, K, R, L, V, F>(
    g: &mut Group<'_>,
    id: &str,
    mut op: SphAle<T, 2, K, Tait<T>, R, L, V, F>,
    s: &State<T, 2>,
) where
    T: Real,
    K: Kernel,
    R: RiemannSolver<T>,
    L: Limiter,
    V: Viscosity<T, 2>,
    F: Frame,
{
    let mut ds = checked_rhs(&mut op, s);
    g.throughput(Throughput::Elements(op.pair_count() as u64));
    g.bench_function(id, |b| {
        b.iter(|| {
            op.rhs(T::zero(), black_box(s), &mut (), &mut ds);
            black_box(&ds);
        })
    });
}
