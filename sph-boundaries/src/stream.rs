//! The parts every body-in-a-stream builder shares, in any dimension: the box rounded to
//! whole coarse cells, the refinement tree (a quadtree in 2D, an octree in 3D) over it, the
//! memory order of the particles, the inlet and outlet at the two ends of the stream axis `x`,
//! and the assembled particle set.

use crate::{BodyFlowSet, OpenBoundaries, OpenKind, OpenZone};
use sph_kernel::{Domain, Kernel, Real, Vector, Walls};

/// The fluid box `[-upstream, downstream] x [-half, half]^(D-1)` of a stream along `x`, each
/// extent rounded to a whole number (at least one) of coarse cells `coarse = dx 2^levels`.
pub(crate) struct StreamBox<T> {
    /// Distance from the body's centre to the inlet.
    pub upstream: T,
    /// Distance from the body's centre to the outlet.
    pub downstream: T,
    /// Half the side of the periodic cross-section.
    pub half: T,
    /// The coarsest spacing.
    pub coarse: T,
}

impl<T: Real> StreamBox<T> {
    /// The box of the given extents (`side` the full cross-section) at finest spacing `dx`
    /// with `levels` coarser levels.
    pub fn new(upstream: T, downstream: T, side: T, dx: T, levels: usize) -> Self {
        let coarse = dx * T::lit(2.0).powi(levels as i32);
        let round = |v: T| (v / coarse).round().max(T::one()) * coarse;
        StreamBox {
            upstream: round(upstream),
            downstream: round(downstream),
            half: round(T::lit(0.5) * side),
            coarse,
        }
    }

    /// The lower corner `(-upstream, -half, ...)`.
    pub fn corner<const D: usize>(&self) -> Vector<T, D> {
        let mut lo = Vector::splat(-self.half);
        lo[0] = -self.upstream;
        lo
    }

    /// The number of coarse cells along each axis.
    pub fn cells<const D: usize>(&self) -> [usize; D] {
        let count = |len: T| (len / self.coarse).round().to_f64_() as usize;
        let mut n = [count(T::lit(2.0) * self.half); D];
        n[0] = count(self.upstream + self.downstream);
        n
    }
}

/// A refinement tree over `counts` coarse cells of size `coarse` from the corner `lo`: a cell
/// of level `l` (size `dx 2^l`) splits into `2^D` cells of level `l - 1` while
/// `refine(centre, size, l)` holds and `l > 0`; a leaf is kept when `keep(centre)`. Returns
/// the leaves as `(centre, level, volume)`, in no particular order.
pub(crate) fn tree_leaves<T: Real, const D: usize>(
    lo: Vector<T, D>,
    counts: [usize; D],
    (coarse, dx, levels): (T, T, usize),
    refine: impl Fn(&Vector<T, D>, T, usize) -> bool,
    keep: impl Fn(&Vector<T, D>) -> bool,
) -> Vec<(Vector<T, D>, usize, T)> {
    let half = T::lit(0.5);
    let mut stack: Vec<(Vector<T, D>, usize)> = Vec::new();
    let total: usize = counts.iter().product();
    for k in 0..total {
        // Axis 0 fastest, as nested loops with the last axis outermost.
        let mut c = lo;
        let mut rest = k;
        for a in 0..D {
            c[a] = lo[a] + (T::from_usize(rest % counts[a]) + half) * coarse;
            rest /= counts[a];
        }
        stack.push((c, levels));
    }
    let mut leaves = Vec::new();
    let two = T::lit(2.0);
    while let Some((c, l)) = stack.pop() {
        let size = dx * two.powi(l as i32);
        if l > 0 && refine(&c, size, l) {
            let q = T::lit(0.25) * size;
            for child in 0..1usize << D {
                let mut p = c;
                for a in 0..D {
                    p[a] += if child >> a & 1 == 0 { -q } else { q };
                }
                stack.push((p, l - 1));
            }
        } else if keep(&c) {
            let mut v = size;
            for _ in 1..D {
                v *= size;
            }
            leaves.push((c, l, v));
        }
    }
    leaves
}

/// Sorts the leaves so that neighbours stay close in memory: blocks `col` wide along every
/// axis but the last (from the corner `lo`), then the last axis, then the first.
pub(crate) fn sort_columns<T: Real, const D: usize>(leaves: &mut [(Vector<T, D>, usize, T)], lo: Vector<T, D>, col: T) {
    let key = |p: &Vector<T, D>| {
        let mut k = [0.0f64; D];
        for a in 0..D - 1 {
            k[a] = ((p[a] - lo[a]) / col).floor().to_f64_();
        }
        k[D - 1] = p[D - 1].to_f64_();
        k
    };
    leaves.sort_by(|a, b| {
        let (ka, kb) = (key(&a.0), key(&b.0));
        ka.iter()
            .zip(&kb)
            .fold(core::cmp::Ordering::Equal, |o, (u, v)| o.then(u.total_cmp(v)))
            .then(a.0[0].to_f64_().total_cmp(&b.0[0].to_f64_()))
    });
}

/// The open ends of a stream along `+x`: the inlet at `x = -upstream`, the outlet at
/// `x = downstream` of a [`StreamBox`].
pub(crate) struct Ends<T> {
    /// Free-stream speed along `+x`.
    pub velocity: T,
    /// `None`: a velocity inlet; `Some(tau)`: a non-reflecting one relaxing over `tau`.
    pub inlet_relaxation: Option<T>,
    /// Outlet pressure.
    pub outlet_pressure: T,
    /// Smoothing length over spacing.
    pub h_over_dx: T,
}

/// The particle set of a stream: sorts the fluid `leaves` (`(centre, level, volume)`, level
/// 0 at the finest spacing `dx`) into memory order, adds the ghosts of the open `ends` and the
/// domain (open along `x` with room for the ghosts, periodic across), with the body's `walls`.
/// Without ends the box is periodic along every axis, `x` included, and has no ghosts.
pub(crate) fn assemble<K: Kernel, T: Real, const D: usize>(
    mut leaves: Vec<(Vector<T, D>, usize, T)>,
    bx: &StreamBox<T>,
    (dx, levels, h_over_dx): (T, usize, T),
    ends: Option<&Ends<T>>,
    walls: Walls<T, D>,
) -> Result<BodyFlowSet<T, D>, String> {
    if leaves.is_empty() {
        return Err("the box holds no fluid particle".into());
    }
    // Columns a few finest supports wide: neighbours stay close in memory.
    let col = T::lit(4.0) * K::radius(h_over_dx * dx);
    sort_columns(&mut leaves, bx.corner(), col);
    let mut per_level = vec![0usize; levels + 1];
    for &(_, l, _) in &leaves {
        per_level[l] += 1;
    }
    let n_active = leaves.len();
    let two = T::lit(2.0);
    let mut x: Vec<Vector<T, D>> = leaves.iter().map(|e| e.0).collect();
    let mut spacing: Vec<T> = leaves.iter().map(|e| dx * two.powi(e.1 as i32)).collect();
    let mut vol: Vec<T> = leaves.iter().map(|e| e.2).collect();
    let (mut lo, mut hi) = (bx.corner::<D>(), Vector::splat(bx.half));
    hi[0] = bx.downstream;
    let mut periodic = [true; D];
    let (h, zones) = match ends {
        Some(ends) => {
            let built = ends.build::<K, D>(bx, &mut x, &mut spacing, &mut vol, n_active)?;
            let pad = T::lit(4.0) * K::radius(h_over_dx * bx.coarse);
            lo[0] = -bx.upstream - pad;
            hi[0] = bx.downstream + pad;
            periodic[0] = false;
            built
        }
        None => (spacing.iter().map(|&s| h_over_dx * s).collect(), Vec::new()),
    };
    Ok(BodyFlowSet {
        x,
        vol,
        h,
        spacing,
        n_active,
        walls,
        open: OpenBoundaries { zones },
        domain: Domain { lo, hi, periodic },
        per_level,
        extent: (bx.upstream, bx.downstream, two * bx.half),
    })
}

impl<T: Real> Ends<T> {
    /// Appends to `x`, `spacing` and `vol` the ghosts of the inlet and the outlet of `bx`
    /// (mirror images of the active particles `0..n_active` within one support of each plane)
    /// and returns the smoothing lengths of all particles with the two zones.
    pub fn build<K: Kernel, const D: usize>(
        &self,
        bx: &StreamBox<T>,
        x: &mut Vec<Vector<T, D>>,
        spacing: &mut Vec<T>,
        vol: &mut Vec<T>,
        n_active: usize,
    ) -> Result<(Vec<T>, Vec<OpenZone<T, D>>), String> {
        let planes = [(-bx.upstream, -T::one()), (bx.downstream, T::one())];
        let mut ghost_ids: Vec<Vec<usize>> = vec![Vec::new(), Vec::new()];
        for (z, &(x0, sign)) in planes.iter().enumerate() {
            for i in 0..n_active {
                let depth = (x0 - x[i][0]) * sign;
                let reach = K::radius(self.h_over_dx * spacing[i]);
                if depth < reach {
                    ghost_ids[z].push(x.len());
                    let mut g = x[i];
                    g[0] = x0 + (x0 - x[i][0]);
                    x.push(g);
                    spacing.push(spacing[i]);
                    vol.push(vol[i]);
                }
            }
        }
        let h: Vec<T> = spacing.iter().map(|&s| self.h_over_dx * s).collect();
        let mut u = Vector::<T, D>::zero();
        u[0] = self.velocity;
        // Built component by component, so that the zero components stay +0.
        let along = |a: T| {
            let mut v = Vector::<T, D>::zero();
            v[0] = a;
            v
        };
        let inlet = match self.inlet_relaxation {
            None => OpenKind::VelocityInlet { velocity: u },
            Some(relaxation) => OpenKind::NonReflectingInlet {
                velocity: u,
                relaxation,
            },
        };
        let [gin, gout]: [Vec<usize>; 2] = ghost_ids.try_into().expect("two planes");
        let zin = OpenZone::new::<K>(inlet, along(-bx.upstream), along(-T::one()), gin, x, &h, n_active)?;
        let outlet = OpenKind::PressureOutlet {
            pressure: self.outlet_pressure,
            reference_velocity: u,
        };
        let zout = OpenZone::new::<K>(outlet, along(bx.downstream), along(T::one()), gout, x, &h, n_active)?;
        Ok((h, vec![zin, zout]))
    }
}
