//! The geometric closure ([`Config::closure`](super::Config::closure)): an antisymmetric
//! correction of the fluid areas, solved by conjugate gradients, that closes their sums.

use super::{AreaClosure, Frame, SphAle};
use crate::{Eos, Kernel, Limiter, Real, RiemannSolver, State, Vector, Viscosity};
use alloc::vec;
use alloc::vec::Vec;

/// What the geometric closure ([`Config::closure`](super::Config::closure)) did at the last
/// neighbour build. The residuals are the largest `|sum_j w_j A_ij| w_i^(1/D)` over the
/// particles it closes (dimensionless; about 1 for a one-sided support), before and after.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ClosureStats {
    /// Conjugate-gradient iterations (0 when nothing needed closing).
    pub iterations: usize,
    /// Largest residual before.
    pub before: f64,
    /// Largest residual after.
    pub after: f64,
}

impl<T, const D: usize, K, E, R, L, V, F> SphAle<T, D, K, E, R, L, V, F>
where
    T: Real,
    K: Kernel,
    E: Eos<T>,
    R: RiemannSolver<T>,
    L: Limiter,
    V: Viscosity<T, D>,
    F: Frame,
{
    /// Geometric closure: adds `W_ij (l_i - l_j)` to every fluid area so that
    /// `sum_j w_j A_ij = 0` for each active particle not in `fixed`, with `l` (one vector per
    /// particle, zero on ghosts and fixed particles) solving the weighted graph-Laplacian
    /// system `sum_j w_i w_j W_ij (l_i - l_j) = -w_i f_i` by Jacobi-preconditioned conjugate
    /// gradients. The correction is antisymmetric, so conservation stays exact; on a
    /// symmetric lattice `f = 0` and nothing is solved.
    ///
    /// `closure` says how: [`AreaClosure::Full`] from zero to round-off,
    /// [`AreaClosure::Tracked`] from the last call's `l` and for at most its iterations.
    pub(super) fn close_areas(&mut self, s: &State<T, D>, fixed: &[bool], closure: AreaClosure) {
        let budget = match closure {
            AreaClosure::Tracked { iterations } => Some(iterations),
            AreaClosure::Full | AreaClosure::Off => None,
        };
        let n = self.len();
        let p = &self.pairs;
        let np = p.i.len();
        let mut f = vec![Vector::<T, D>::zero(); n];
        for q in 0..np {
            let (i, j) = (p.i[q] as usize, p.j[q] as usize);
            f[i] += p.area[q] * s.vol[j];
            f[j] -= p.area[q] * s.vol[i];
        }
        let inv_d = T::one() / T::from_usize(D);
        let free: Vec<bool> = (0..n).map(|i| i < self.n_active && !fixed[i]).collect();
        let scale = |i: usize| f[i].norm() * s.vol[i].powf(inv_d);
        let before = (0..n).filter(|&i| free[i]).map(scale).fold(T::zero(), T::max);
        let tiny = T::epsilon() * T::lit(1e3);
        if before <= tiny {
            self.closure_stats = ClosureStats::default();
            self.closure_l.clear();
            return;
        }
        let w: Vec<T> = (0..np)
            .map(|q| {
                let (i, j) = (p.i[q] as usize, p.j[q] as usize);
                K::w::<T, D>(p.r[q], T::lit(0.5) * (self.h[i] + self.h[j]))
            })
            .collect();
        let c: Vec<T> = (0..np)
            .map(|q| w[q] * s.vol[p.i[q] as usize] * s.vol[p.j[q] as usize])
            .collect();
        let mut diag = vec![T::zero(); n];
        for q in 0..np {
            let (i, j) = (p.i[q] as usize, p.j[q] as usize);
            diag[i] += c[q];
            diag[j] += c[q];
        }
        let apply = |x: &[Vector<T, D>], y: &mut [Vector<T, D>]| {
            y.iter_mut().for_each(|v| *v = Vector::zero());
            for q in 0..np {
                let (i, j) = (p.i[q] as usize, p.j[q] as usize);
                let d = (x[i] - x[j]) * c[q];
                if free[i] {
                    y[i] += d;
                }
                if free[j] {
                    y[j] -= d;
                }
            }
        };
        let dot = |a: &[Vector<T, D>], b: &[Vector<T, D>]| {
            let mut acc = [T::zero(); D];
            for (u, v) in a.iter().zip(b) {
                for k in 0..D {
                    acc[k] += u[k] * v[k];
                }
            }
            acc
        };
        let precond = |r: &[Vector<T, D>], z: &mut Vec<Vector<T, D>>| {
            z.clear();
            z.extend((0..n).map(|i| {
                if free[i] && diag[i] > T::zero() {
                    r[i] / diag[i]
                } else {
                    Vector::zero()
                }
            }));
        };
        // Without a fixed particle coupled to the free ones (a periodic box), the system is
        // singular with the constants as null space: keep the residual orthogonal to them, or
        // round-off grows a constant in `l` until `l_i - l_j` loses its digits.
        let grounded = (0..np).any(|q| free[p.i[q] as usize] != free[p.j[q] as usize]);
        let n_free = free.iter().filter(|&&f| f).count().max(1);
        let project = |r: &mut [Vector<T, D>]| {
            if grounded {
                return;
            }
            let mut mean = Vector::<T, D>::zero();
            for i in 0..n {
                if free[i] {
                    mean += r[i];
                }
            }
            mean = mean / T::from_usize(n_free);
            for i in 0..n {
                if free[i] {
                    r[i] -= mean;
                }
            }
        };
        let mut r: Vec<Vector<T, D>> = (0..n)
            .map(|i| if free[i] { f[i] * (-s.vol[i]) } else { Vector::zero() })
            .collect();
        project(&mut r);
        let b_norm = dot(&r, &r);
        // A tracked closure starts from the last solution (zero on particles that are no longer
        // free or are new): r = b - A x.
        let mut x = vec![Vector::<T, D>::zero(); n];
        if budget.is_some() && self.closure_l.len() == n {
            for i in 0..n {
                if free[i] {
                    x[i] = self.closure_l[i];
                }
            }
            project(&mut x);
            let mut ax = vec![Vector::<T, D>::zero(); n];
            apply(&x, &mut ax);
            for i in 0..n {
                r[i] -= ax[i];
            }
            project(&mut r);
        }
        let mut z = Vec::with_capacity(n);
        precond(&r, &mut z);
        let mut d = z.clone();
        let mut rz = dot(&r, &z);
        let mut ad = vec![Vector::<T, D>::zero(); n];
        let tol2 = (T::epsilon() * T::lit(100.0)).powi(2);
        let max_iter = budget.unwrap_or(20 * n + 100);
        let mut iterations = 0;
        while iterations < max_iter {
            let rr = dot(&r, &r);
            if (0..D).all(|k| rr[k] <= tol2 * b_norm[k]) {
                break;
            }
            iterations += 1;
            apply(&d, &mut ad);
            let dad = dot(&d, &ad);
            let alpha: [T; D] = core::array::from_fn(|k| if dad[k] > T::zero() { rz[k] / dad[k] } else { T::zero() });
            for i in 0..n {
                for k in 0..D {
                    x[i].0[k] += alpha[k] * d[i][k];
                    r[i].0[k] -= alpha[k] * ad[i][k];
                }
            }
            project(&mut r);
            project(&mut x);
            precond(&r, &mut z);
            let rz_new = dot(&r, &z);
            let beta: [T; D] = core::array::from_fn(|k| {
                if rz[k] > T::zero() {
                    rz_new[k] / rz[k]
                } else {
                    T::zero()
                }
            });
            rz = rz_new;
            for i in 0..n {
                for k in 0..D {
                    d[i].0[k] = z[i][k] + beta[k] * d[i][k];
                }
            }
        }
        if budget.is_some() {
            self.closure_l.clone_from(&x);
        }
        let p = &mut self.pairs;
        let old_area = p.area.clone();
        for q in 0..np {
            let (i, j) = (p.i[q] as usize, p.j[q] as usize);
            p.area[q] += (x[i] - x[j]) * w[q];
        }
        let mut g = vec![Vector::<T, D>::zero(); n];
        for q in 0..np {
            let (i, j) = (p.i[q] as usize, p.j[q] as usize);
            g[i] += p.area[q] * s.vol[j];
            g[j] -= p.area[q] * s.vol[i];
        }
        let after = (0..n)
            .filter(|&i| free[i])
            .map(|i| g[i].norm() * s.vol[i].powf(inv_d))
            .fold(T::zero(), T::max);
        // A solve that did not help (it should not happen) leaves the areas as they were.
        if after.is_nan() || after >= before {
            p.area = old_area;
            self.closure_l.clear();
            self.closure_stats = ClosureStats {
                iterations,
                before: before.to_f64_(),
                after: before.to_f64_(),
            };
            return;
        }
        self.closure_stats = ClosureStats {
            iterations,
            before: before.to_f64_(),
            after: after.to_f64_(),
        };
    }
}
