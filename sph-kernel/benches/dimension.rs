//! What a pair costs in 3D against 2D: one right-hand side of a 64 x 64 periodic vortex (2D,
//! 4,096 particles) and a 32^3 periodic Beltrami flow (3D, 32,768), with the default models
//! and with first-order reconstruction and the Morris viscosity, and the 3D box once more with
//! its particles in Morton (Z-curve) order instead of lattice order. Throughput is in pair
//! interactions, so equal lines mean an equal cost per pair.
//!
//! ```sh
//! cargo bench -p sph-kernel --bench dimension
//! ```

mod common;

use common::{checked_rhs, eos, state, Group, ThreadCpu, H_OVER_DX, SIDE};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use sph_kernel::*;
use std::f64::consts::PI;
use std::hint::black_box;

/// Particles per side of the 3D box: large enough that its pair records (1.5 million) do not
/// fit in the caches, as in the 3D cases.
const SIDE_3D: usize = 32;

/// The 3D box: the ABC flow (amplitude 1, `k = 2 pi`) on a cell-centred lattice, axis 0
/// fastest, or in Morton order when `morton` is set.
fn state_3d(n: usize, morton: bool) -> State<f64, 3> {
    let dx = 1.0 / n as f64;
    let mut cells: Vec<[usize; 3]> = (0..n * n * n).map(|m| [m % n, (m / n) % n, m / (n * n)]).collect();
    if morton {
        // Interleave the bits of the three cell indices: particles close in space sit close in
        // memory along all three axes, not only along the fastest one.
        let key = |c: &[usize; 3]| -> u64 {
            (0..21).fold(0u64, |k, b| {
                k | (((c[0] >> b) & 1) as u64) << (3 * b)
                    | (((c[1] >> b) & 1) as u64) << (3 * b + 1)
                    | (((c[2] >> b) & 1) as u64) << (3 * b + 2)
            })
        };
        cells.sort_by_key(key);
    }
    let x: Vec<Vector<f64, 3>> = cells.iter().map(|c| Vector(c.map(|i| (i as f64 + 0.5) * dx))).collect();
    let k = 2.0 * PI;
    let e = eos::<f64>();
    let (rho, v): (Vec<f64>, Vec<Vector<f64, 3>>) = x
        .iter()
        .map(|p| {
            let (sx, cx) = (k * p[0]).sin_cos();
            let (sy, cy) = (k * p[1]).sin_cos();
            let (sz, cz) = (k * p[2]).sin_cos();
            let u = Vector([sz + cy, sx + cz, sy + cx]);
            (e.density(0.5 * (3.0 - u.norm2())), u)
        })
        .unzip();
    State::from_primitive(x, vec![dx * dx * dx; n * n * n], &rho, &v)
}

/// An operator on the periodic unit box of dimension `D` with `n` particles per side.
fn operator<const D: usize, L: Limiter, V: Viscosity<f64, D>>(
    n: usize,
    limiter: L,
    viscosity: V,
) -> SphAle<f64, D, WendlandC4, Tait<f64>, LowDissipation, L, V, Eulerian> {
    let dx = 1.0 / n as f64;
    let config = Config {
        mu: 0.01,
        ..Config::default()
    };
    let domain = Domain::periodic(Vector::zero(), Vector::splat(1.0));
    let count = n.pow(D as u32);
    SphAle::new(
        WendlandC4,
        eos::<f64>(),
        LowDissipation,
        limiter,
        viscosity,
        Eulerian,
        config,
        domain,
        vec![H_OVER_DX * dx; count],
    )
}

/// Times `op.rhs` on `s` after one evaluation checked to be finite and conservative (in 3D
/// the check is the mass and momentum rates' sums, as [`checked_rhs`] does in 2D).
fn time<const D: usize, L: Limiter, V: Viscosity<f64, D>>(
    g: &mut Group<'_>,
    id: &str,
    mut op: SphAle<f64, D, WendlandC4, Tait<f64>, LowDissipation, L, V, Eulerian>,
    s: &State<f64, D>,
) {
    let mut ds = State::zeros(s.len());
    op.rhs(0.0, s, &mut (), &mut ds);
    let scale = ds.mom.iter().map(|q| q.norm()).fold(0.0, f64::max);
    assert!(scale > 0.0 && scale.is_finite(), "{id}: right-hand side {scale}");
    let mom = ds.mom.iter().fold(Vector::<f64, D>::zero(), |a, q| a + *q);
    let mass: f64 = ds.mass.iter().sum();
    let tol = scale * s.len() as f64 * f64::EPSILON * 10.0;
    assert!(
        mass.abs() < tol && mom.norm() < tol,
        "{id}: rates sum to {mass:e}, {mom:?}"
    );
    g.throughput(Throughput::Elements(op.pair_count() as u64));
    g.bench_function(id, |b| {
        b.iter(|| {
            op.rhs(0.0, black_box(s), &mut (), &mut ds);
            black_box(&ds);
        })
    });
}

fn dimension(c: &mut Criterion<ThreadCpu>) {
    let s2 = state::<f64>(SIDE);
    let (lattice, morton) = (state_3d(SIDE_3D, false), state_3d(SIDE_3D, true));
    let mut g = c.benchmark_group("dimension");
    // The 2D scene's own check (Taylor-Green), as the pair_loop bench runs it.
    checked_rhs(&mut operator::<2, _, _>(SIDE, VanLeer, FaceGradient), &s2);
    time(
        &mut g,
        "2d/default",
        operator::<2, _, _>(SIDE, VanLeer, FaceGradient),
        &s2,
    );
    time(
        &mut g,
        "3d/default",
        operator::<3, _, _>(SIDE_3D, VanLeer, FaceGradient),
        &lattice,
    );
    time(
        &mut g,
        "3d-morton/default",
        operator::<3, _, _>(SIDE_3D, VanLeer, FaceGradient),
        &morton,
    );
    time(
        &mut g,
        "2d/first-order-morris",
        operator::<2, _, _>(SIDE, FirstOrder, Morris),
        &s2,
    );
    time(
        &mut g,
        "3d/first-order-morris",
        operator::<3, _, _>(SIDE_3D, FirstOrder, Morris),
        &lattice,
    );
    time(
        &mut g,
        "3d-morton/first-order-morris",
        operator::<3, _, _>(SIDE_3D, FirstOrder, Morris),
        &morton,
    );
    g.finish();
}

criterion_group! {
    name = benches;
    config = common::config();
    targets = dimension
}
criterion_main!(benches);
