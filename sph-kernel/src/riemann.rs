//! One-dimensional Riemann solvers along the pair axis.
//!
//! The operator extrapolates (MUSCL) the states of particles `i` (left) and `j` (right) to the
//! pair midpoint, projects the velocities on the axis `n = (x_j - x_i)/|x_j - x_i|`, and asks a
//! [`RiemannSolver`] for the interface state `(rho_E, u_E, p_E)`. The tangential velocity is
//! upwinded by the operator.

use crate::{Eos, Real};

// ANCHOR: side_star
/// One side of a 1D Riemann problem: density, normal velocity, pressure and sound speed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Side<T> {
    /// Density.
    pub rho: T,
    /// Velocity along the pair axis (from left to right).
    pub u: T,
    /// Pressure.
    pub p: T,
    /// Sound speed.
    pub c: T,
}

impl<T: Real> Side<T> {
    /// Builds a side from density and normal velocity, with `p` and `c` from the EOS.
    #[inline(always)]
    pub fn from_eos<E: Eos<T>>(eos: &E, rho: T, u: T) -> Self {
        Side {
            rho,
            u,
            p: eos.pressure(rho),
            c: eos.sound_speed(rho),
        }
    }

    /// The side's own state as an interface state: the upwind state of an interface that both
    /// waves leave behind (a supersonic interface).
    #[inline(always)]
    pub fn star(&self) -> Star<T> {
        Star {
            rho: self.rho,
            u: self.u,
            p: self.p,
        }
    }
}

/// The interface ("star") state of a Riemann problem.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Star<T> {
    /// Interface density `rho_E`.
    pub rho: T,
    /// Interface normal velocity `u_E`.
    pub u: T,
    /// Interface pressure `p_E`.
    pub p: T,
}
// ANCHOR_END: side_star

// ANCHOR: trait
/// An approximate or exact Riemann solver for the barotropic Euler equations.
///
/// `u_face` is the normal velocity of the interface (zero in the Eulerian frame); solvers that
/// upwind along the contact use it, the others may ignore it.
pub trait RiemannSolver<T: Real>: Copy + Send + Sync {
    /// Short kebab-case name for reports (of a type that is one solver; see
    /// [`RiemannSolver::name`]).
    const NAME: &'static str;
    /// Interface state from the left and right states.
    fn solve<E: Eos<T>>(&self, eos: &E, l: &Side<T>, r: &Side<T>, u_face: T) -> Star<T>;
    /// This value's name for reports: [`RiemannSolver::NAME`] unless the solver is chosen at
    /// run time ([`AnyRiemann`]).
    fn name(&self) -> &'static str {
        Self::NAME
    }
    /// Runs `f` with this solver as a type known at compile time: a solver chosen at run time
    /// matches once here, so that the loop inside `f` runs the chosen solver's code (and is
    /// vectorised as it would be) without a `match` at every pair.
    #[inline(always)]
    fn typed<W: WithRiemann<T>>(&self, f: W) -> W::Output {
        f.call(self)
    }
}

/// Code generic over a Riemann solver, which [`RiemannSolver::typed`] runs with the solver as
/// a type.
pub trait WithRiemann<T: Real> {
    /// What the code returns.
    type Output;
    /// Runs the code with `riemann`.
    fn call<R: RiemannSolver<T>>(self, riemann: &R) -> Self::Output;
}
// ANCHOR_END: trait

/// Linearised (acoustic, PVRS) solver, Toro 2009 section 9.3: the ASPHODEL choice.
///
/// `u* = (u_L+u_R)/2 + (p_L-p_R)/(2Z)`, `p* = (p_L+p_R)/2 + Z (u_L-u_R)/2`, `Z = rho_bar c_bar`,
/// and the linearised `rho* = rho_bar + (p* - p_bar)/c_bar^2` (the barotropic `EOS^-1(p*)` to
/// second order in the wave strength, without a fractional power per pair).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Acoustic;

impl<T: Real> RiemannSolver<T> for Acoustic {
    const NAME: &'static str = "acoustic";
    #[inline(always)]
    fn solve<E: Eos<T>>(&self, _eos: &E, l: &Side<T>, r: &Side<T>, _u_face: T) -> Star<T> {
        let half = T::lit(0.5);
        let rho = half * (l.rho + r.rho);
        let c = half * (l.c + r.c);
        let z = rho * c;
        let u = half * (l.u + r.u) + (l.p - r.p) / (z + z);
        let pbar = half * (l.p + r.p);
        let p = pbar + half * z * (l.u - r.u);
        Star {
            rho: rho + (p - pbar) / (c * c),
            u,
            p,
        }
    }
}

/// Low-dissipation acoustic solver of Zhang, Hu & Adams (2017, JCP 335:605).
///
/// The pressure dissipation acts only in compression and is quadratic in the velocity jump:
/// `p* = p_bar + rho_bar beta (u_L-u_R)/2`, `beta = min(3 max(u_L-u_R, 0), c_bar)`; `rho*` is
/// linearised as in [`Acoustic`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LowDissipation;

impl<T: Real> RiemannSolver<T> for LowDissipation {
    const NAME: &'static str = "low-dissipation";
    #[inline(always)]
    fn solve<E: Eos<T>>(&self, _eos: &E, l: &Side<T>, r: &Side<T>, _u_face: T) -> Star<T> {
        let half = T::lit(0.5);
        let rho = half * (l.rho + r.rho);
        let c = half * (l.c + r.c);
        let du = l.u - r.u;
        let beta = (T::lit(3.0) * du.max(T::zero())).min(c);
        let u = half * (l.u + r.u) + (l.p - r.p) / (T::lit(2.0) * rho * c);
        let pbar = half * (l.p + r.p);
        let p = pbar + half * rho * beta * du;
        Star {
            rho: rho + (p - pbar) / (c * c),
            u,
            p,
        }
    }
}

/// Exact solver for any barotropic EOS (Ivings, Causon & Toro 1998 for Tait).
///
/// Solves `f_L(rho*) + f_R(rho*) + u_R - u_L = 0` by safeguarded Newton iteration, with
/// `f_K = int_{rho_K}^{rho*} c/rho drho` for a rarefaction (Gauss-Legendre quadrature, exact to
/// round-off for Tait's smooth `c(rho)`) and the Rankine-Hugoniot jump
/// `f_K = sqrt((p*-p_K)(rho*-rho_K)/(rho* rho_K))` for a shock.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Exact {
    /// Relative tolerance on `rho*`.
    pub tol: f64,
    /// Newton iteration cap.
    pub max_iter: u32,
}

impl Default for Exact {
    fn default() -> Self {
        Exact {
            tol: 1e-13,
            max_iter: 50,
        }
    }
}

/// 8-point Gauss-Legendre nodes and weights on [-1, 1].
const GL8: [(f64, f64); 4] = [
    (0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (0.796_666_477_413_626_7, 0.222_381_034_453_374_5),
    (0.960_289_856_497_536_3, 0.101_228_536_290_376_26),
];

impl Exact {
    /// Wave function `f_K(rho)` and its derivative for side `k`.
    fn wave<T: Real, E: Eos<T>>(eos: &E, k: &Side<T>, rho: T) -> (T, T) {
        if rho <= k.rho {
            // rarefaction: integral of c/rho from rho_K to rho
            let (a, b) = (k.rho, rho);
            let mid = T::lit(0.5) * (a + b);
            let half = T::lit(0.5) * (b - a);
            let mut s = T::zero();
            for (x, w) in GL8 {
                for sgn in [-1.0, 1.0] {
                    let r = mid + half * T::lit(sgn * x);
                    s += T::lit(w) * eos.sound_speed(r) / r;
                }
            }
            (s * half, eos.sound_speed(rho) / rho)
        } else {
            let p = eos.pressure(rho);
            let dp = p - k.p;
            let dr = rho - k.rho;
            let g = dp * dr / (rho * k.rho);
            let f = g.max(T::zero()).sqrt();
            let c2 = eos.sound_speed(rho).powi(2);
            let dg = (c2 * dr + dp) / (rho * k.rho) - dp * dr / (rho * rho * k.rho);
            let tiny = T::epsilon() * k.c;
            let df = if f > tiny { dg / (f + f) } else { k.c / k.rho };
            (f, df)
        }
    }
}

impl<T: Real> RiemannSolver<T> for Exact {
    const NAME: &'static str = "exact";
    fn solve<E: Eos<T>>(&self, eos: &E, l: &Side<T>, r: &Side<T>, u_face: T) -> Star<T> {
        // Start from the acoustic estimate.
        let guess = Acoustic.solve(eos, l, r, u_face);
        let floor = T::lit(1e-6) * l.rho.min(r.rho);
        let mut rho = guess.rho.max(floor);
        let du = r.u - l.u;
        for _ in 0..self.max_iter {
            let (fl, dfl) = Self::wave(eos, l, rho);
            let (fr, dfr) = Self::wave(eos, r, rho);
            let res = fl + fr + du;
            let step = res / (dfl + dfr);
            let next = (rho - step).max(T::lit(0.5) * rho).max(floor);
            let done = (next - rho).abs() <= T::lit(self.tol) * rho;
            rho = next;
            if done {
                break;
            }
        }
        let (fl, _) = Self::wave(eos, l, rho);
        let (fr, _) = Self::wave(eos, r, rho);
        let u = T::lit(0.5) * (l.u + r.u) + T::lit(0.5) * (fr - fl);
        Star {
            rho,
            u,
            p: eos.pressure(rho),
        }
    }
}

/// A Riemann solver chosen at run time, among this module's: one type for all of them, so that
/// a program that lets its user pick the solver compiles its operator once, not once per
/// solver. Each call runs the chosen solver's own code, bit for bit; the operator's pair loop
/// matches once per block of pairs ([`RiemannSolver::typed`]), its wall terms at each call.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum AnyRiemann {
    /// [`Acoustic`].
    Acoustic,
    /// [`LowDissipation`] (the default).
    #[default]
    LowDissipation,
    /// [`Exact`], with its tolerance and iteration cap.
    Exact(Exact),
}

impl<T: Real> RiemannSolver<T> for AnyRiemann {
    const NAME: &'static str = "any";
    #[inline(always)]
    fn solve<E: Eos<T>>(&self, eos: &E, l: &Side<T>, r: &Side<T>, u_face: T) -> Star<T> {
        match self {
            AnyRiemann::Acoustic => Acoustic.solve(eos, l, r, u_face),
            AnyRiemann::LowDissipation => LowDissipation.solve(eos, l, r, u_face),
            AnyRiemann::Exact(x) => x.solve(eos, l, r, u_face),
        }
    }
    fn name(&self) -> &'static str {
        match self {
            AnyRiemann::Acoustic => <Acoustic as RiemannSolver<T>>::NAME,
            AnyRiemann::LowDissipation => <LowDissipation as RiemannSolver<T>>::NAME,
            AnyRiemann::Exact(_) => <Exact as RiemannSolver<T>>::NAME,
        }
    }
    #[inline(always)]
    fn typed<W: WithRiemann<T>>(&self, f: W) -> W::Output {
        match self {
            AnyRiemann::Acoustic => f.call(&Acoustic),
            AnyRiemann::LowDissipation => f.call(&LowDissipation),
            AnyRiemann::Exact(x) => f.call(x),
        }
    }
}
