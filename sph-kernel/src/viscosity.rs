//! Viscous momentum terms, pairwise (fluid-fluid) and against wall elements.
//!
//! A model returns `V_ij` such that `d(w_i rho_i v_i)/dt += w_i w_j V_ij` and
//! `d(w_j rho_j v_j)/dt -= w_i w_j V_ij` (so `V` must be antisymmetric under `i <-> j` for
//! momentum conservation), and a wall term `V_ik` with `d(w_i rho_i v_i)/dt += w_i V_ik`.

use crate::{Matrix, Real, Vector};

// ANCHOR: inputs
/// What a viscous model may read for one fluid pair `(i, j)`.
#[derive(Clone, Copy, Debug)]
pub struct ViscousPair<T, const D: usize> {
    /// `x_i - x_j` (minimum image).
    pub x_ij: Vector<T, D>,
    /// `|x_i - x_j|`.
    pub r: T,
    /// `1 / r` (precomputed with the pair geometry).
    pub inv_r: T,
    /// Unit vector from `i` to `j`, `(x_j - x_i)/r`.
    pub n: Vector<T, D>,
    /// Kernel gradient `grad_i W_ij` (corrected if the operator corrects gradients).
    pub grad_w: Vector<T, D>,
    /// Velocity of `i`.
    pub v_i: Vector<T, D>,
    /// Velocity of `j`.
    pub v_j: Vector<T, D>,
    /// Velocity gradient of `i`, rows are components: `(grad v)[a][b] = d v_a / d x_b`
    /// (zero unless the model sets [`Viscosity::NEEDS_GRADIENT`] or the limiter is active).
    pub grad_v_i: Matrix<T, D>,
    /// Velocity gradient of `j`.
    pub grad_v_j: Matrix<T, D>,
    /// Dynamic viscosity `mu` (Pa s).
    pub mu: T,
    /// Regularisation `eta^2 = 0.01 h_ij^2`.
    pub eta2: T,
}

/// What a viscous model may read for one particle `i` and one wall element `k`.
#[derive(Clone, Copy, Debug)]
pub struct ViscousWall<T, const D: usize> {
    /// Distance from `x_i` to the wall line along the element's normal, floored at half a spacing.
    pub d: T,
    /// Unit normal of the element, pointing out of the fluid.
    pub n: Vector<T, D>,
    /// Area-weighted wall kernel vector (`s_k W_ik n_k`, consistency-corrected).
    pub area: Vector<T, D>,
    /// Velocity of `i`.
    pub v_i: Vector<T, D>,
    /// Velocity of the wall.
    pub v_w: Vector<T, D>,
    /// Velocity gradient of `i`.
    pub grad_v_i: Matrix<T, D>,
    /// Dynamic viscosity.
    pub mu: T,
}
// ANCHOR_END: inputs

// ANCHOR: trait
/// A viscous model. `ACTIVE = false` compiles the viscous term out of the pair loop.
pub trait Viscosity<T: Real, const D: usize>: Copy + Send + Sync {
    /// Whether the model contributes at all.
    const ACTIVE: bool = true;
    /// Whether the model reads velocity gradients (forces the gradient pass).
    const NEEDS_GRADIENT: bool = false;
    /// Short kebab-case name for reports.
    const NAME: &'static str;
    /// Pair term `V_ij` (antisymmetric).
    fn pair(&self, p: &ViscousPair<T, D>) -> Vector<T, D>;
    /// Wall term `V_ik` (no-slip against a wall element).
    fn wall(&self, w: &ViscousWall<T, D>) -> Vector<T, D>;
    /// Whether this value reads velocity gradients: [`Viscosity::NEEDS_GRADIENT`] unless the
    /// model is chosen at run time ([`AnyViscosity`]).
    #[inline(always)]
    fn needs_gradient(&self) -> bool {
        Self::NEEDS_GRADIENT
    }
    /// This value's name for reports: [`Viscosity::NAME`] unless the model is chosen at run
    /// time.
    fn name(&self) -> &'static str {
        Self::NAME
    }
    /// Runs `f` with this model as a type known at compile time: a model chosen at run time
    /// matches once here, so that the loop inside `f` runs the chosen model's code without a
    /// `match` at every pair.
    #[inline(always)]
    fn typed<W: WithViscosity<T, D>>(&self, f: W) -> W::Output {
        f.call(self)
    }
}

/// Code generic over a viscous model, which [`Viscosity::typed`] runs with the model as a type.
pub trait WithViscosity<T: Real, const D: usize> {
    /// What the code returns.
    type Output;
    /// Runs the code with `viscosity`.
    fn call<V: Viscosity<T, D>>(self, viscosity: &V) -> Self::Output;
}
// ANCHOR_END: trait

/// Inviscid flow: a zero-sized no-op that costs nothing.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Inviscid;

impl<T: Real, const D: usize> Viscosity<T, D> for Inviscid {
    const ACTIVE: bool = false;
    const NAME: &'static str = "inviscid";
    #[inline(always)]
    fn pair(&self, _p: &ViscousPair<T, D>) -> Vector<T, D> {
        Vector::zero()
    }
    #[inline(always)]
    fn wall(&self, _w: &ViscousWall<T, D>) -> Vector<T, D> {
        Vector::zero()
    }
}

/// Morris, Fox & Zhu (1997): `V_ij = (mu_i + mu_j) (x_ij . grad W) / (r^2 + eta^2) v_ij`,
/// the paper's model. Walls: a first-order shear `mu (v_w - v_i)/d`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Morris;

impl<T: Real, const D: usize> Viscosity<T, D> for Morris {
    const NAME: &'static str = "morris";
    #[inline(always)]
    fn pair(&self, p: &ViscousPair<T, D>) -> Vector<T, D> {
        let f = (p.mu + p.mu) * p.x_ij.dot(&p.grad_w) / (p.r * p.r + p.eta2);
        (p.v_i - p.v_j) * f
    }
    #[inline(always)]
    fn wall(&self, w: &ViscousWall<T, D>) -> Vector<T, D> {
        let dv_dn = (w.v_w - w.v_i) / w.d;
        dv_dn * (T::lit(2.0) * w.mu * w.area.dot(&w.n))
    }
}

/// Face-gradient viscous flux: the full Newtonian stress at the pair midpoint,
/// `tau = mu (G + G^T - 2/3 tr(G) I)`, with `G = g_bar + [(v_j - v_i)/r - g_bar n] (x) n` and
/// `g_bar` the mean of the two (renormalised) velocity gradients. `V_ij = 2 tau . grad W`.
///
/// Exact for quadratic velocity fields on a regular lattice and includes the `grad(div v)` term
/// of weakly compressible flow. At walls the shear is the two-point `mu (v_w - v_i)/d` spread
/// by the consistency-corrected wall weights; with them, the body-forced channel profile
/// converges at second order (0.95 %, 0.19 %, 0.022 % of u_max at H/10, H/20, H/40), where a
/// quadratic fit through the wall value was less accurate and unstable in long runs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FaceGradient;

impl<T: Real, const D: usize> Viscosity<T, D> for FaceGradient {
    const NEEDS_GRADIENT: bool = true;
    const NAME: &'static str = "face-gradient";
    #[inline(always)]
    fn pair(&self, p: &ViscousPair<T, D>) -> Vector<T, D> {
        let half = T::lit(0.5);
        let n = p.n;
        let gbar = p.grad_v_i.add(&p.grad_v_j).scale(half);
        let jump = (p.v_j - p.v_i) * p.inv_r - gbar.mul_vec(&n);
        let g = gbar.add(&jump.outer(&n));
        let mut tau = g.add(&g.transpose());
        let tr = g.trace() * T::lit(2.0 / 3.0);
        for a in 0..D {
            tau.0[a].0[a] -= tr;
        }
        tau.mul_vec(&p.grad_w) * (T::lit(2.0) * p.mu)
    }
    #[inline(always)]
    fn wall(&self, w: &ViscousWall<T, D>) -> Vector<T, D> {
        Morris.wall(w)
    }
}

/// A viscous model chosen at run time, among this module's active ones: one type for both, so
/// that a program that lets its user pick the model compiles its solver once, not once per
/// model. Each call runs the chosen model's own code, bit for bit;
/// [`Viscosity::needs_gradient`] is the chosen model's, so Morris with a first-order limiter
/// skips the gradient pass as [`Morris`] does.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum AnyViscosity {
    /// [`Morris`].
    Morris,
    /// [`FaceGradient`] (the default).
    #[default]
    FaceGradient,
}

impl<T: Real, const D: usize> Viscosity<T, D> for AnyViscosity {
    const NEEDS_GRADIENT: bool = true;
    const NAME: &'static str = "any";
    #[inline(always)]
    fn pair(&self, p: &ViscousPair<T, D>) -> Vector<T, D> {
        match self {
            AnyViscosity::Morris => Morris.pair(p),
            AnyViscosity::FaceGradient => FaceGradient.pair(p),
        }
    }
    #[inline(always)]
    fn wall(&self, w: &ViscousWall<T, D>) -> Vector<T, D> {
        match self {
            AnyViscosity::Morris => Viscosity::<T, D>::wall(&Morris, w),
            AnyViscosity::FaceGradient => Viscosity::<T, D>::wall(&FaceGradient, w),
        }
    }
    #[inline(always)]
    fn needs_gradient(&self) -> bool {
        matches!(self, AnyViscosity::FaceGradient)
    }
    #[inline(always)]
    fn typed<W: WithViscosity<T, D>>(&self, f: W) -> W::Output {
        match self {
            AnyViscosity::Morris => f.call(&Morris),
            AnyViscosity::FaceGradient => f.call(&FaceGradient),
        }
    }
    fn name(&self) -> &'static str {
        match self {
            AnyViscosity::Morris => <Morris as Viscosity<T, D>>::NAME,
            AnyViscosity::FaceGradient => <FaceGradient as Viscosity<T, D>>::NAME,
        }
    }
}
