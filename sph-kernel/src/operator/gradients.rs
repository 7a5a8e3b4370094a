//! The gradient pass: renormalised density and velocity gradients of every particle, for the
//! MUSCL reconstruction and the face-gradient viscosity.

use super::dispatch::isa_dispatch;
use super::{Executor, Frame, SphAle};
use crate::{Eos, Kernel, Limiter, Matrix, Real, RiemannSolver, Vector, Viscosity};

/// One particle's renormalised density and velocity gradients, as the gradient pass writes them.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C)]
pub(super) struct Gradients<T, const D: usize> {
    /// Density gradient.
    pub(super) rho: Vector<T, D>,
    /// Velocity gradient, one row per component.
    pub(super) v: Matrix<T, D>,
}

impl<T: Real, const D: usize> Default for Gradients<T, D> {
    fn default() -> Self {
        Gradients {
            rho: Vector::zero(),
            v: Matrix::zero(),
        }
    }
}

// SAFETY: `repr(C)` fields of one `Real` type (`f32` or `f64`) through transparent arrays.
unsafe impl<T: Real, const D: usize> super::Plain for Gradients<T, D> {}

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
    /// The renormalised gradients: the per-particle pass of [`SphAle::rhs`], run by `exec`.
    /// With more than one process, `shares` are the particle shares
    /// ([`SphAle::particle_shares`]), and a halo ([`super::Halo`]) has each process receive
    /// only the gradients it reads.
    pub(super) fn gradients<X: Executor>(&mut self, exec: &X, shares: &[usize]) {
        let n = self.len();
        let mut grads = core::mem::take(&mut self.grad_buf);
        grads.resize(n, Gradients::default());
        {
            let this = &*self;
            match (&this.halo, shares.is_empty()) {
                (_, true) => exec.chunks(&mut grads, |i0, out| this.gradient_chunk(i0, out)),
                (super::halo::HaloState::On(halo), false) => {
                    exec.share_halo(&mut grads, halo, |i0, out| this.gradient_chunk(i0, out))
                }
                _ => exec.share(&mut grads, shares, |i0, out| this.gradient_chunk(i0, out)),
            }
        }
        for (i, g) in grads.iter().enumerate() {
            self.prim.grad_rho[i] = g.rho;
            self.prim.grad_v[i] = g.v;
        }
        self.grad_buf = grads;
    }

    isa_dispatch! {
        /// The renormalised density and velocity gradients of particles `i0..i0 + out.len()`.
        fn gradient_chunk / gradient_chunk_avx2(&self, i0: usize, out: &mut [Gradients<T, D>]) {
            let pr = &self.prim;
            let gw = &self.grad_w;
            let inc = &self.incidence;
            for (k, g_out) in out.iter_mut().enumerate() {
                let i = i0 + k;
                let mut gr = Vector::<T, D>::zero();
                let mut gv = Matrix::<T, D>::zero();
                let range = inc.start[i] as usize..inc.start[i + 1] as usize;
                for (g, &o) in gw[range.clone()].iter().zip(&inc.other[range]) {
                    let o = o as usize;
                    let g = *g;
                    gr += g * (pr.rho[o] - pr.rho[i]);
                    for a in 0..D {
                        gv.0[a] += g * (pr.v[o][a] - pr.v[i][a]);
                    }
                }
                let b = &self.b[i];
                let mut gvb = Matrix::zero();
                for a in 0..D {
                    gvb.0[a] = b.mul_vec(&gv.0[a]);
                }
                *g_out = Gradients {
                    rho: b.mul_vec(&gr),
                    v: gvb,
                };
            }
        }
    }
}
