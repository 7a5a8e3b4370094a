//! The neighbour search on the 64 x 64 periodic box (`h = 1.5 dx`, support `2h`): binning the
//! particles into a cell list, the pair search over it, and the operator's whole geometry
//! build (pairs, kernel gradients, renormalisation matrices, closure check, incidence) per
//! kernel: the build is where the kernel is evaluated (the Eulerian frame does it once, the
//! Lagrangian frame at every right-hand side). Throughput is in particles.
//!
//! ```sh
//! cargo bench -p sph-kernel --bench neighbours
//! ```

mod common;

use common::{lattice, operator, state, ThreadCpu, H_OVER_DX, SIDE};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use sph_kernel::*;
use std::hint::black_box;

/// Pairs `i < j` closer than `radius`, by the cell list.
fn search(cells: &CellList<f64, 2>, domain: &Domain<f64, 2>, x: &[Vector<f64, 2>], radius: f64) -> usize {
    let r2 = radius * radius;
    let mut pairs = 0;
    for (i, xi) in x.iter().enumerate() {
        cells.for_each_candidate(xi, |j| {
            if j > i && domain.delta(xi, &x[j]).norm2() < r2 {
                pairs += 1;
            }
        });
    }
    pairs
}

fn neighbours(c: &mut Criterion<ThreadCpu>) {
    let (x, _, domain, dx) = lattice::<f64>(SIDE);
    let radius = WendlandC4::radius(H_OVER_DX * dx);
    let s = state::<f64>(SIDE);
    let mut op = operator(SIDE, WendlandC4, LowDissipation, VanLeer, FaceGradient, Eulerian);
    op.build(&s);
    // The search finds exactly the operator's pairs, and each is what brute force finds.
    let cells = CellList::new(&domain, &x, radius);
    let found = search(&cells, &domain, &x, radius);
    assert_eq!(found, op.pair_count(), "cell-list search and operator disagree");
    let brute = (0..x.len())
        .flat_map(|i| (i + 1..x.len()).map(move |j| (i, j)))
        .filter(|&(i, j)| domain.delta(&x[i], &x[j]).norm2() < radius * radius)
        .count();
    assert_eq!(found, brute, "cell-list search misses pairs");

    let mut g = c.benchmark_group("neighbours");
    g.throughput(Throughput::Elements(x.len() as u64));
    g.bench_function("cell_list", |b| {
        b.iter(|| black_box(CellList::new(&domain, black_box(&x), radius)))
    });
    g.bench_function("cell_list+search", |b| {
        b.iter(|| {
            let cells = CellList::new(&domain, black_box(&x), radius);
            black_box(search(&cells, &domain, &x, radius))
        })
    });
    g.bench_function(format!("build/{}", WendlandC4::NAME), |b| {
        b.iter(|| op.build(black_box(&s)))
    });
    let mut op = operator(SIDE, WendlandC2, LowDissipation, VanLeer, FaceGradient, Eulerian);
    op.build(&s);
    assert_eq!(op.pair_count(), found, "same support, same pairs");
    g.bench_function(format!("build/{}", WendlandC2::NAME), |b| {
        b.iter(|| op.build(black_box(&s)))
    });
    let mut op = operator(SIDE, CubicSpline, LowDissipation, VanLeer, FaceGradient, Eulerian);
    op.build(&s);
    assert_eq!(op.pair_count(), found, "same support, same pairs");
    g.bench_function(format!("build/{}", CubicSpline::NAME), |b| {
        b.iter(|| op.build(black_box(&s)))
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = common::config();
    targets = neighbours
}
criterion_main!(benches);
