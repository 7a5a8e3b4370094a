//! The wall terms: the half-Riemann problem of each particle-wall pair, and the loads the fluid
//! puts on the wall elements.

use super::{Frame, SphAle};
use crate::{Eos, Kernel, Limiter, Real, RiemannSolver, Side, State, Vector, Viscosity, ViscousWall};
use alloc::vec;
use alloc::vec::Vec;

/// The fluid's load on one wall element (see [`SphAle::wall_loads`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallLoad<T, const D: usize> {
    /// Pressure force on the element.
    pub pressure: Vector<T, D>,
    /// Viscous force on the element.
    pub viscous: Vector<T, D>,
    /// `sum_i w_i s_k W_ik p_E,ik` over the particles that see the element.
    pub p_weighted: T,
    /// `sum_i w_i s_k W_ik`.
    pub weight: T,
    /// Force a uniform unit pressure would exert, `sum_i 2 w_i A_ik`: zero for a closed body up
    /// to discretisation error, so `pressure - p_ref * unit_pressure` removes the part of
    /// that error proportional to a reference pressure `p_ref`.
    pub unit_pressure: Vector<T, D>,
}

impl<T: Real, const D: usize> Default for WallLoad<T, D> {
    fn default() -> Self {
        WallLoad {
            pressure: Vector::zero(),
            viscous: Vector::zero(),
            p_weighted: T::zero(),
            weight: T::zero(),
            unit_pressure: Vector::zero(),
        }
    }
}

impl<T: Real, const D: usize> WallLoad<T, D> {
    /// Kernel-averaged wall pressure, `None` when no particle sees the element.
    pub fn pressure_mean(&self) -> Option<T> {
        (self.weight > T::zero()).then(|| self.p_weighted / self.weight)
    }
    /// The same load rounded to precision `U` (through `f64`, which is exact from `T`): an
    /// `f32` run's loads summed in `f64`, say.
    pub fn cast<U: Real>(&self) -> WallLoad<U, D> {
        WallLoad {
            pressure: self.pressure.cast(),
            viscous: self.viscous.cast(),
            p_weighted: U::lit(self.p_weighted.to_f64_()),
            weight: U::lit(self.weight.to_f64_()),
            unit_pressure: self.unit_pressure.cast(),
        }
    }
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
    /// Momentum flux of wall pair `q` (particle `i`, half-Riemann problem against the mirror).
    #[inline(always)]
    pub(super) fn wall_flux(&self, q: usize, i: usize, s: &State<T, D>) -> Vector<T, D> {
        let (pressure, viscous, _) = self.wall_terms(q, i, s);
        pressure + viscous
    }

    /// The pressure and viscous parts of wall pair `q`'s momentum flux out of particle `i`
    /// (what the wall receives), and the wall pressure `p_E` of its half-Riemann problem.
    #[inline(always)]
    pub(super) fn wall_terms(&self, q: usize, i: usize, s: &State<T, D>) -> (Vector<T, D>, Vector<T, D>, T) {
        let two = T::lit(2.0);
        let pr = &self.prim;
        let wp = &self.wall_pairs;
        let k = wp.k[q] as usize;
        let n = self.walls.normal[k];
        let vw = self.walls.velocity[k];
        let (mut rho_l, mut v_l) = (pr.rho[i], pr.v[i]);
        if self.limiter.active() {
            let dx = wp.dx[q];
            rho_l += pr.grad_rho[i].dot(&dx);
            v_l += pr.grad_v[i].mul_vec(&dx);
            if rho_l <= T::zero() {
                rho_l = pr.rho[i];
            }
        }
        let u_w = vw.dot(&n);
        let left = Side::from_eos(&self.eos, rho_l, v_l.dot(&n));
        let right = Side {
            u: two * u_w - left.u,
            ..left
        };
        let star = self.riemann.solve(&self.eos, &left, &right, u_w);
        let a = wp.area[q];
        let pressure = if self.config.dissipative_walls {
            // The pressure at rest on the whole area; the response to the motion across the
            // face along the normal, on the area's outward normal part only.
            let rest = Side { u: u_w, ..left };
            let p0 = self.riemann.solve(&self.eos, &rest, &rest, u_w).p;
            let outward = a.dot(&n).max(T::zero());
            (a * p0 + n * (outward * (star.p - p0))) * (two * s.vol[i])
        } else {
            a * (two * star.p * s.vol[i])
        };
        let mut viscous = Vector::zero();
        if V::ACTIVE && wp.weight[q] > T::zero() {
            let vw_term = self.viscosity.wall(&ViscousWall {
                d: wp.d[q],
                n,
                area: a,
                v_i: pr.v[i],
                v_w: vw,
                grad_v_i: pr.grad_v[i],
                mu: self.config.mu,
            });
            viscous = vw_term * (-s.vol[i]);
        }
        (pressure, viscous, star.p)
    }

    /// Loads on each wall element: the pressure and viscous forces the fluid exerts on it (the
    /// momentum the fluid loses through it, so that the fluid's momentum balance and the body
    /// force agree exactly) and the kernel-weighted wall pressure. Uses the primitives of the
    /// last evaluation: call [`SphAle::rhs`] at the same state first.
    pub fn wall_loads(&self, s: &State<T, D>) -> Vec<WallLoad<T, D>> {
        let mut out = vec![WallLoad::default(); self.walls.len()];
        let wp = &self.wall_pairs;
        if wp.start.is_empty() {
            return out;
        }
        for i in 0..self.n_active {
            for q in wp.start[i] as usize..wp.start[i + 1] as usize {
                let (pressure, viscous, p_wall) = self.wall_terms(q, i, s);
                let e = &mut out[wp.k[q] as usize];
                e.pressure += pressure;
                e.viscous += viscous;
                let w = wp.weight[q] * s.vol[i];
                e.p_weighted += w * p_wall;
                e.weight += w;
                e.unit_pressure += wp.area[q] * (T::lit(2.0) * s.vol[i]);
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use crate::*;
    use alloc::vec;
    use alloc::vec::Vec;

    /// The operator of the tests: the recommended models in the Eulerian frame.
    type Op = SphAle<f64, 2, WendlandC4, Tait<f64>, LowDissipation, VanLeer, FaceGradient, Eulerian>;

    /// A closed unit box of `n x n` particles at rest at a density 1 % above the reference (so
    /// that the pressure is not zero), each moved off its lattice site by up to a fifth of a
    /// spacing (a fixed pseudo-random sequence), with wall elements every spacing on the four
    /// sides.
    fn jittered_box(n: usize) -> (State<f64, 2>, Walls<f64, 2>, Domain<f64, 2>, Vec<f64>) {
        let dx = 1.0 / n as f64;
        let mut seed = 12345u64;
        let mut jitter = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 0.4 * dx
        };
        let x: Vec<Vector<f64, 2>> = (0..n * n)
            .map(|k| {
                let (a, b) = ((k % n) as f64 + 0.5, (k / n) as f64 + 0.5);
                Vector([a * dx + jitter(), b * dx + jitter()])
            })
            .collect();
        let m = x.len();
        let state = State::from_primitive(x, vec![dx * dx; m], &vec![1.01; m], &vec![Vector::zero(); m]);
        let mut walls = Walls::none();
        for k in 0..n {
            let s = (k as f64 + 0.5) * dx;
            for (p, nk) in [
                ([s, 0.0], [0.0, -1.0]),
                ([s, 1.0], [0.0, 1.0]),
                ([0.0, s], [-1.0, 0.0]),
                ([1.0, s], [1.0, 0.0]),
            ] {
                walls.x.push(Vector(p));
                walls.normal.push(Vector(nk));
                walls.area.push(dx);
                walls.velocity.push(Vector::zero());
            }
        }
        let domain = Domain::open(Vector([-0.5, -0.5]), Vector([1.5, 1.5]));
        (state, walls, domain, vec![1.5 * dx; m])
    }

    /// The largest work per unit time, over the particles and eight directions of a velocity
    /// `0.1 c0` given to one particle at a time, that the walls' pressure response (the wall
    /// pairs' pressure forces minus their values at rest) does on the particle, over
    /// `2 w_i rho0 c0 |v|^2 / dx`; and the largest change of the right-hand side at rest
    /// against the default.
    fn wall_work(dissipative: bool) -> (f64, f64) {
        let n = 12;
        let (s, walls, domain, h) = jittered_box(n);
        let build = |dissipative_walls: bool| -> Op {
            SphAle::builder(Tait::new(1.0, 10.0), domain, h.clone())
                .config(Config {
                    mu: 0.01,
                    dissipative_walls,
                    ..Config::default()
                })
                .walls(walls.clone())
                .build()
        };
        let (mut op, mut base) = (build(dissipative), build(false));
        let (mut ds, mut ds0) = (State::zeros(s.len()), State::zeros(s.len()));
        op.rhs(0.0, &s, &mut (), &mut ds);
        base.rhs(0.0, &s, &mut (), &mut ds0);
        let at_rest = (0..s.len())
            .map(|i| (ds.mom[i] - ds0.mom[i]).norm())
            .fold(0.0, f64::max);
        let force = |op: &Op, i: usize| {
            let wp = &op.wall_pairs;
            (wp.start[i] as usize..wp.start[i + 1] as usize)
                .fold(Vector::zero(), |f: Vector<f64, 2>, q| f - op.wall_terms(q, i, &s).0)
        };
        let (c0, dx) = (10.0, 1.0 / n as f64);
        let mut worst = f64::NEG_INFINITY;
        for i in 0..s.len() {
            let rest = force(&op, i);
            for k in 0..8 {
                let (sn, cs) = (k as f64 * core::f64::consts::FRAC_PI_4).sin_cos();
                let v = Vector([cs, sn]) * (0.1 * c0);
                op.prim.v[i] = v;
                let work = v.dot(&(force(&op, i) - rest));
                worst = worst.max(work / (2.0 * s.vol[i] * c0 * v.norm2() / dx));
            }
            op.prim.v[i] = Vector::zero();
        }
        (worst, at_rest)
    }

    #[test]
    fn dissipative_walls_never_do_work_on_a_particle_and_keep_the_state_at_rest() {
        let (default_work, _) = wall_work(false);
        let (work, at_rest) = wall_work(true);
        // Without the option some pair's area points into the fluid and its response pulls
        // (0.25 of the scale here).
        assert!(default_work > 1e-3, "default walls: largest work {default_work:e}");
        assert!(work <= 1e-12, "dissipative walls: largest work {work:e}");
        // The same pressure at rest on the same areas: the uniform state's right-hand side is
        // the default's to round-off (a wall pair's force at rest is about 2 w p / dx = 0.17).
        assert!(at_rest < 1e-13, "at rest: {at_rest:e}");
    }
}
