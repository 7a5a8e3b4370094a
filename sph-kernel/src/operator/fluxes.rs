//! The pair fluxes (reconstruction, Riemann problem and viscous term of every pair, staged
//! over blocks of pairs) and their gather into per-particle sums.

use super::dispatch::isa_dispatch;
use super::{Frame, SphAle, WallSweep};
use crate::{
    Eos, Kernel, Limiter, Real, RiemannSolver, Side, State, Vector, Viscosity, ViscousPair, WithLimiter, WithRiemann,
    WithViscosity,
};

/// Pairs per block of the staged pair-flux loop ([`SphAle::rhs`]'s hot loop). 16 and 32 ran
/// alike on the Taylor-Green vortex at 100^2, 64 2 % slower.
const PAIR_BLOCK: usize = 32;

/// The fluxes of one pair as seen by its first particle (also used for per-particle sums).
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C)]
pub struct PairFlux<T, const D: usize> {
    /// Mass rate.
    pub mass: T,
    /// Momentum rate.
    pub mom: Vector<T, D>,
    /// Volume rate.
    pub vol: T,
}

// SAFETY: `repr(C)` fields of one `Real` type (`f32` or `f64`) and an array of it: no padding.
unsafe impl<T: Real, const D: usize> super::Plain for PairFlux<T, D> {}

impl<T: Real, const D: usize> Default for PairFlux<T, D> {
    fn default() -> Self {
        PairFlux {
            mass: T::zero(),
            mom: Vector::zero(),
            vol: T::zero(),
        }
    }
}

/// Per-pair intermediates of one block of the staged pair-flux loop, as arrays so that the
/// Riemann stage can run several pairs per instruction.
struct BlockScratch<T, const D: usize> {
    v_l: [Vector<T, D>; PAIR_BLOCK],
    v_r: [Vector<T, D>; PAIR_BLOCK],
    rho_l: [T; PAIR_BLOCK],
    rho_r: [T; PAIR_BLOCK],
    u_l: [T; PAIR_BLOCK],
    u_r: [T; PAIR_BLOCK],
    u_face: [T; PAIR_BLOCK],
    p_l: [T; PAIR_BLOCK],
    p_r: [T; PAIR_BLOCK],
    c_l: [T; PAIR_BLOCK],
    c_r: [T; PAIR_BLOCK],
    star_rho: [T; PAIR_BLOCK],
    star_u: [T; PAIR_BLOCK],
    star_p: [T; PAIR_BLOCK],
}

impl<T: Real, const D: usize> BlockScratch<T, D> {
    /// Densities and sound speeds start at one, so that the entries a short first block leaves
    /// unused still give the Riemann stage finite (and discarded) states.
    fn new() -> Self {
        let (zero, one) = ([T::zero(); PAIR_BLOCK], [T::one(); PAIR_BLOCK]);
        BlockScratch {
            v_l: [Vector::zero(); PAIR_BLOCK],
            v_r: [Vector::zero(); PAIR_BLOCK],
            rho_l: one,
            rho_r: one,
            u_l: zero,
            u_r: zero,
            u_face: zero,
            p_l: zero,
            p_r: zero,
            c_l: one,
            c_r: one,
            star_rho: zero,
            star_u: zero,
            star_p: zero,
        }
    }
}

/// The pair-flux loop over blocks, as code generic over the viscous model
/// ([`Viscosity::typed`]): a model chosen at run time is matched once per call, not per pair.
struct Blocks<'a, Op, T, const D: usize> {
    op: &'a Op,
    q0: usize,
    out: &'a mut [PairFlux<T, D>],
    s: &'a State<T, D>,
}

impl<T, const D: usize, K, E, R, L, V, F> WithViscosity<T, D> for Blocks<'_, SphAle<T, D, K, E, R, L, V, F>, T, D>
where
    T: Real,
    K: Kernel,
    E: Eos<T>,
    R: RiemannSolver<T>,
    L: Limiter,
    V: Viscosity<T, D>,
    F: Frame,
{
    type Output = ();
    #[inline(always)]
    fn call<W: Viscosity<T, D>>(self, viscosity: &W) {
        let mut scratch = BlockScratch::new();
        for (b, block) in self.out.chunks_mut(PAIR_BLOCK).enumerate() {
            self.op
                .pair_flux_block(self.q0 + b * PAIR_BLOCK, block, self.s, &mut scratch, viscosity);
        }
    }
}

/// Stage 2 of a block after the equation of state, the Riemann problem of every pair, as
/// code generic over the solver ([`RiemannSolver::typed`]): a solver chosen at run time is
/// matched once per block, and the loop, which reads and writes only the block's arrays, is
/// vectorised as it is for the solver's own type.
struct Solve<'a, E, T, const D: usize> {
    eos: &'a E,
    scratch: &'a mut BlockScratch<T, D>,
}

impl<T: Real, E: Eos<T>, const D: usize> WithRiemann<T> for Solve<'_, E, T, D> {
    type Output = ();
    #[inline(always)]
    fn call<R: RiemannSolver<T>>(self, riemann: &R) {
        let b = self.scratch;
        for k in 0..PAIR_BLOCK {
            let left = Side {
                rho: b.rho_l[k],
                u: b.u_l[k],
                p: b.p_l[k],
                c: b.c_l[k],
            };
            let right = Side {
                rho: b.rho_r[k],
                u: b.u_r[k],
                p: b.p_r[k],
                c: b.c_r[k],
            };
            let st = riemann.solve(self.eos, &left, &right, b.u_face[k]);
            b.star_rho[k] = st.rho;
            b.star_u[k] = st.u;
            b.star_p[k] = st.p;
        }
    }
}

/// Stage 1 of a block, the MUSCL reconstruction at each pair midpoint, as code generic over
/// the limiter ([`Limiter::typed`]): a limiter chosen at run time is matched once per block,
/// not at every slope.
struct Reconstruct<'a, Op, T, const D: usize> {
    op: &'a Op,
    q0: usize,
    m: usize,
    scratch: &'a mut BlockScratch<T, D>,
}

impl<T, const D: usize, K, E, R, L, V, F> WithLimiter for Reconstruct<'_, SphAle<T, D, K, E, R, L, V, F>, T, D>
where
    T: Real,
    K: Kernel,
    E: Eos<T>,
    R: RiemannSolver<T>,
    L: Limiter,
    V: Viscosity<T, D>,
    F: Frame,
{
    type Output = ();
    #[inline(always)]
    fn call<M: Limiter>(self, limiter: &M) {
        let Reconstruct { op, q0, m, scratch } = self;
        let half = T::lit(0.5);
        let (pr, p) = (&op.prim, &op.pairs);
        for k in 0..m {
            let q = q0 + k;
            let (i, j) = (p.i[q] as usize, p.j[q] as usize);
            let dxji = -p.xij[q];
            let n = p.n[q];
            let (mut rl, mut rr) = (pr.rho[i], pr.rho[j]);
            let (mut vl, mut vr) = (pr.v[i], pr.v[j]);
            if limiter.active() {
                let d = rr - rl;
                rl += half * limiter.limit(pr.grad_rho[i].dot(&dxji), d);
                rr -= half * limiter.limit(pr.grad_rho[j].dot(&dxji), d);
                for c in 0..D {
                    let d = pr.v[j][c] - pr.v[i][c];
                    vl[c] += half * limiter.limit(pr.grad_v[i].0[c].dot(&dxji), d);
                    vr[c] -= half * limiter.limit(pr.grad_v[j].0[c].dot(&dxji), d);
                }
            }
            scratch.v_l[k] = vl;
            scratch.v_r[k] = vr;
            scratch.rho_l[k] = rl;
            scratch.rho_r[k] = rr;
            scratch.u_l[k] = vl.dot(&n);
            scratch.u_r[k] = vr.dot(&n);
            if F::MOVING {
                scratch.u_face[k] = ((op.v0(i) + op.v0(j)) * half).dot(&n) + op.exchange_speed(i, j);
            }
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
    isa_dispatch! {
        /// The fluxes of pairs `q0..q0 + out.len()`, block by block.
        pub(super) fn pair_fluxes / pair_fluxes_avx2(&self, q0: usize, out: &mut [PairFlux<T, D>], s: &State<T, D>) {
            self.viscosity.typed(Blocks { op: self, q0, out, s })
        }

        /// The summed fluxes of particles `i0..i0 + out.len()`.
        pub(super) fn gather_chunk / gather_chunk_avx2(
            &self,
            i0: usize,
            out: &mut [PairFlux<T, D>],
            s: &State<T, D>,
            pf: &[PairFlux<T, D>],
        ) {
            for (k, d) in out.iter_mut().enumerate() {
                *d = self.gather(i0 + k, s, pf);
            }
        }
    }

    /// Mass, momentum and volume fluxes of the pairs `q0..q0 + out.len()` (at most
    /// [`PAIR_BLOCK`]), as seen by their first particles.
    ///
    /// The work is staged over the block: the reconstruction of every pair, then every Riemann
    /// problem, then the fluxes. Each stage's iterations are independent, so the divisions of
    /// one pair overlap those of the next instead of forming one long chain per pair. Each
    /// pair's arithmetic, and so its result, is that of a one-pair-at-a-time loop.
    #[inline(always)]
    fn pair_flux_block<W: Viscosity<T, D>>(
        &self,
        q0: usize,
        out: &mut [PairFlux<T, D>],
        s: &State<T, D>,
        scratch: &mut BlockScratch<T, D>,
        viscosity: &W,
    ) {
        let half = T::lit(0.5);
        let two = T::lit(2.0);
        let pr = &self.prim;
        let p = &self.pairs;
        let m = out.len();
        debug_assert!(m <= PAIR_BLOCK);
        // Stage 1: the MUSCL reconstruction at the midpoints, with the limiter as a type.
        self.limiter.typed(Reconstruct {
            op: self,
            q0,
            m,
            scratch: &mut *scratch,
        });
        // Stage 2: the equation of state on both sides, and the Riemann problem. It reads and
        // writes only the block's arrays, over the whole block (entries past `m` hold the last
        // block's values and are not used), so the compiler can vectorise it.
        self.eos.states(&scratch.rho_l, &mut scratch.p_l, &mut scratch.c_l);
        self.eos.states(&scratch.rho_r, &mut scratch.p_r, &mut scratch.c_r);
        self.riemann.typed(Solve {
            eos: &self.eos,
            scratch: &mut *scratch,
        });
        let BlockScratch {
            v_l,
            v_r,
            u_face,
            star_rho,
            star_u,
            star_p,
            ..
        } = scratch;
        // Stage 3: the fluxes.
        for (k, f) in out.iter_mut().enumerate() {
            let q = q0 + k;
            let (i, j) = (p.i[q] as usize, p.j[q] as usize);
            if i >= self.n_active && j >= self.n_active {
                *f = PairFlux::default();
                continue;
            }
            let a = p.area[q];
            let n = p.n[q];
            let v0 = if F::MOVING {
                (self.v0(i) + self.v0(j)) * half
            } else {
                Vector::zero()
            };
            let (st_rho, st_u) = (star_rho[k], star_u[k]);
            let vk = if self.config.central_tangential {
                (v_l[k] + v_r[k]) * half
            } else if st_u >= u_face[k] {
                v_l[k]
            } else {
                v_r[k]
            };
            let v_e = vk + n * (st_u - vk.dot(&n));
            let rel = (v_e - v0).dot(&a) - self.exchange_speed(i, j) * n.dot(&a);
            let wij = s.vol[i] * s.vol[j];
            let mut mom = (v_e * (st_rho * rel) + a * star_p[k]) * (two * wij);
            if W::ACTIVE {
                let vp = viscosity.pair(&ViscousPair {
                    x_ij: p.xij[q],
                    r: p.r[q],
                    inv_r: p.inv_r[q],
                    n,
                    grad_w: a,
                    v_i: pr.v[i],
                    v_j: pr.v[j],
                    grad_v_i: pr.grad_v[i],
                    grad_v_j: pr.grad_v[j],
                    mu: self.config.mu,
                    eta2: p.eta2[q],
                });
                mom -= vp * wij;
            }
            // A shifting frame sums its volume rates in the gather (see there).
            let vol = if F::MOVING && !F::SHIFTING && !F::RIGID {
                (self.v0(j) - self.v0(i)).dot(&a) * wij
            } else {
                T::zero()
            };
            *f = PairFlux {
                mass: two * st_rho * rel * wij,
                mom,
                vol,
            };
        }
    }

    /// Sum of the pair and wall terms of particle `i`.
    #[inline(always)]
    fn gather(&self, i: usize, s: &State<T, D>, pf: &[PairFlux<T, D>]) -> PairFlux<T, D> {
        if i >= self.n_active {
            return PairFlux::default();
        }
        let inc = &self.incidence;
        let (mut mass, mut mom, mut vol) = (T::zero(), Vector::<T, D>::zero(), T::zero());
        let range = inc.start[i] as usize..inc.start[i + 1] as usize;
        if F::SHIFTING {
            for (&e, &o) in inc.items[range.clone()].iter().zip(&inc.other[range]) {
                let q = (e >> 1) as usize;
                let f = &pf[q];
                let sign = if e & 1 == 0 { -T::one() } else { T::one() };
                mass += sign * f.mass;
                mom += f.mom * sign;
                // Vila's volume rate with the shift's part in flux form,
                // `w_i w_o [(v_o - v_i) + (dv_i + dv_o)] . A_io`: equal to
                // `(v0_o - v0_i) . A_io` where the areas are closed, and built from the same
                // `dv_i + dv_o` as the mass flux, so a uniform state stays uniform while the
                // particles shift, closed areas or not.
                let o = o as usize;
                // (A frame that moves with the shift alone has no flow part: `dv = v0`.)
                let (vi, vo) = (self.flow_part(i), self.flow_part(o));
                let (dvi, dvo) = (self.transport[i] - vi, self.transport[o] - vo);
                let a = self.pairs.area[q] * (-sign);
                let exchange = self.exchange_speed(self.pairs.i[q] as usize, self.pairs.j[q] as usize);
                let swept = ((vo - vi) + (dvi + dvo)).dot(&a) + T::lit(2.0) * exchange * self.pairs.n[q].dot(&a);
                vol += swept * (s.vol[i] * s.vol[o]);
            }
        } else {
            for &e in &inc.items[range] {
                let f = &pf[(e >> 1) as usize];
                // The first particle of a pair loses what the second gains.
                let sign = if e & 1 == 0 { -T::one() } else { T::one() };
                mass += sign * f.mass;
                mom += f.mom * sign;
                vol += f.vol;
            }
        }
        let wp = &self.wall_pairs;
        if !wp.start.is_empty() {
            for q in wp.start[i] as usize..wp.start[i + 1] as usize {
                mom -= self.wall_flux(q, i, s);
                // (Nothing moves relative to anything in the carried frame.)
                if F::MOVING && !F::RIGID {
                    // The wall face moves with the normal part of a fixed wall's velocity (a
                    // face sliding along itself, as a cavity's lid, stays in place) or with a
                    // moving body ([`SphAle::wall_motion`]): `2 (v_f - v_i) . A_ik`, or its
                    // normal part ([`WallSweep`]), is the volume equation's boundary part (the
                    // areas next to a wall are closed by the wall elements), so that a particle
                    // held in place next to a wall keeps its volume. A shift's part is already
                    // in the pair sum's flux form.
                    let k = wp.k[q] as usize;
                    let relative = self.wall_motion(k) - self.flow_part(i);
                    let swept = match self.frame.wall_sweep() {
                        WallSweep::Area => relative.dot(&wp.area[q]),
                        WallSweep::Normal => {
                            let nk = self.walls.normal[k];
                            relative.dot(&nk) * nk.dot(&wp.area[q])
                        }
                    };
                    vol += swept * (T::lit(2.0) * s.vol[i]);
                }
            }
        }
        PairFlux { mass, mom, vol }
    }
}
