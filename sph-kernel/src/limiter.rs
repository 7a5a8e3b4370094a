//! MUSCL slope limiters `L(a, b)` for the reconstruction at the pair midpoint:
//! `phi_L = phi_i + L(s_i, Delta)/2`, `phi_R = phi_j - L(s_j, Delta)/2`, with `s` the gradient
//! slope along the pair and `Delta = phi_j - phi_i`.

use crate::Real;

/// A symmetric slope limiter. `ACTIVE = false` means first order: no reconstruction and no
/// gradient pass at all.
pub trait Limiter: Copy + Default + Send + Sync + 'static {
    /// Whether the type may reconstruct: `false` compiles the reconstruction (and, unless the
    /// viscous model reads gradients, the gradient pass) out.
    const ACTIVE: bool;
    /// Short kebab-case name for reports (of a type that is one limiter; see
    /// [`Limiter::name`]).
    const NAME: &'static str;
    /// Limited slope from the gradient slope `a` and the pair difference `b`.
    fn limit<T: Real>(&self, a: T, b: T) -> T;
    /// Whether this value reconstructs: [`Limiter::ACTIVE`] unless the limiter is chosen at run
    /// time ([`AnyLimiter`]).
    #[inline(always)]
    fn active(&self) -> bool {
        Self::ACTIVE
    }
    /// This value's name for reports: [`Limiter::NAME`] unless the limiter is chosen at run
    /// time.
    fn name(&self) -> &'static str {
        Self::NAME
    }
    /// Runs `f` with this limiter as a type known at compile time: a limiter chosen at run time
    /// matches once here, so that the loop inside `f` runs the chosen limiter's code without a
    /// `match` at every call.
    #[inline(always)]
    fn typed<W: WithLimiter>(&self, f: W) -> W::Output {
        f.call(self)
    }
}

/// Code generic over a limiter, which [`Limiter::typed`] runs with the limiter as a type.
pub trait WithLimiter {
    /// What the code returns.
    type Output;
    /// Runs the code with `limiter`.
    fn call<L: Limiter>(self, limiter: &L) -> Self::Output;
}

/// First-order upwinding: the particle states themselves.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FirstOrder;

impl Limiter for FirstOrder {
    const ACTIVE: bool = false;
    const NAME: &'static str = "first-order";
    #[inline(always)]
    fn limit<T: Real>(&self, _a: T, _b: T) -> T {
        T::zero()
    }
}

/// Minmod: `sgn(a) min(|a|, |b|)` when `a b > 0`, else 0. The most dissipative TVD limiter.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Minmod;

impl Limiter for Minmod {
    const ACTIVE: bool = true;
    const NAME: &'static str = "minmod";
    #[inline(always)]
    fn limit<T: Real>(&self, a: T, b: T) -> T {
        if a * b <= T::zero() {
            T::zero()
        } else if a.abs() < b.abs() {
            a
        } else {
            b
        }
    }
}

/// Van Leer: `2ab/(a+b)` when `a b > 0`, else 0. Smooth and less clipping than minmod.
///
/// In `f32` the product `a b` leaves the normal range for slopes beyond about `1e19` (it
/// overflows) or below about `1e-19` (it loses digits, then underflows); there the formula
/// runs on the arguments scaled by a power of two, and the result is scaled back, so that it
/// stays finite and TVD for all normal arguments. Elsewhere the scale is one and the formula
/// runs as it reads, bit for bit. In `f64` the same limits lie at `1e154` and `1e-154`, beyond
/// any slope of physical data, and the formula runs as it reads everywhere, so that the
/// default precision's pair loop does not pay for the scaling.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct VanLeer;

impl Limiter for VanLeer {
    const ACTIVE: bool = true;
    const NAME: &'static str = "van-leer";
    #[inline(always)]
    fn limit<T: Real>(&self, a: T, b: T) -> T {
        // `Real` is `f32` or `f64`; the test is resolved at compile time.
        if core::mem::size_of::<T>() == 4 {
            van_leer_scaled(a, b)
        } else {
            van_leer_plain(a, b)
        }
    }
}

/// Van Leer's formula as it reads.
#[inline(always)]
fn van_leer_plain<T: Real>(a: T, b: T) -> T {
    let ab = a * b;
    if ab <= T::zero() {
        T::zero()
    } else {
        (ab + ab) / (a + b)
    }
}

/// Van Leer's formula on `f32` arguments scaled by `s`: one where the product `a b` is normal
/// and at most half the largest float (the plain formula, bit for bit); `2^-65` above, where
/// the product comes from two arguments of at least `1/2` and the scaled one lies between
/// `2^-3` and `2^126`; `2^65` below, where the scaled product of two normal arguments is
/// normal. Scaling by a power of two is exact, so the result, scaled back, is the formula's
/// without exponent limits (up to a subnormal result's rounding). The scale is chosen by
/// selects and combined with `&`, not branches, so that the pair loop stays one block the
/// compiler can vectorise.
#[inline(always)]
#[allow(clippy::neg_cmp_op_on_partial_ord)] // `!(x > 0)` on purpose: true for a NaN
fn van_leer_scaled<T: Real>(a: T, b: T) -> T {
    let (z, one) = (T::zero(), T::one());
    // 2^-65 and 2^65, from their exponent bits.
    let (down, up) = (
        T::lit(f64::from_bits((1023 - 65) << 52)),
        T::lit(f64::from_bits((1023 + 65) << 52)),
    );
    let ab = a * b;
    let m = ab.abs();
    let big = m > T::max_value() * T::lit(0.5);
    let small = m < T::min_positive_value();
    let s = if big {
        down
    } else if small {
        up
    } else {
        one
    };
    let unscale = if big {
        up
    } else if small {
        down
    } else {
        one
    };
    let (a2, b2) = (a * s, b * s);
    let ab2 = a2 * b2;
    // Zero for opposite signs or a zero argument, as in the plain formula: `ab <= 0`, unless
    // the scaled product shows a same-sign product that underflowed (a zero argument whose
    // partner the scaling overflows gives a NaN there, and zero here).
    if (ab <= z) & !(ab2 > z) {
        z
    } else {
        (ab2 + ab2) / (a2 + b2) * unscale
    }
}

/// No limiting: the unlimited gradient slope (second order, not TVD). For smooth flows only.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Unlimited;

impl Limiter for Unlimited {
    const ACTIVE: bool = true;
    const NAME: &'static str = "unlimited";
    #[inline(always)]
    fn limit<T: Real>(&self, a: T, _b: T) -> T {
        a
    }
}

/// A limiter chosen at run time, among this module's: one type for all of them, so that a
/// program that lets its user pick the limiter compiles its solver once, not once per limiter.
///
/// Each call matches on the choice and then runs the chosen limiter's own code, so results
/// are bit for bit those of the limiter's own type; [`Limiter::active`] is false for
/// [`AnyLimiter::FirstOrder`], which skips the reconstruction as [`FirstOrder`] does. What it
/// costs per pair against a compiled-in limiter is measured in `sph-kernel`'s `skip` bench
/// (the operator matches once per block of pairs, through [`Limiter::typed`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum AnyLimiter {
    /// [`FirstOrder`].
    FirstOrder,
    /// [`Minmod`].
    Minmod,
    /// [`VanLeer`] (the default).
    #[default]
    VanLeer,
    /// [`Unlimited`].
    Unlimited,
}

impl Limiter for AnyLimiter {
    const ACTIVE: bool = true;
    const NAME: &'static str = "any";
    #[inline(always)]
    fn limit<T: Real>(&self, a: T, b: T) -> T {
        match self {
            AnyLimiter::FirstOrder => FirstOrder.limit(a, b),
            AnyLimiter::Minmod => Minmod.limit(a, b),
            AnyLimiter::VanLeer => VanLeer.limit(a, b),
            AnyLimiter::Unlimited => Unlimited.limit(a, b),
        }
    }
    #[inline(always)]
    fn active(&self) -> bool {
        !matches!(self, AnyLimiter::FirstOrder)
    }
    #[inline(always)]
    fn typed<W: WithLimiter>(&self, f: W) -> W::Output {
        match self {
            AnyLimiter::FirstOrder => f.call(&FirstOrder),
            AnyLimiter::Minmod => f.call(&Minmod),
            AnyLimiter::VanLeer => f.call(&VanLeer),
            AnyLimiter::Unlimited => f.call(&Unlimited),
        }
    }
    fn name(&self) -> &'static str {
        match self {
            AnyLimiter::FirstOrder => FirstOrder::NAME,
            AnyLimiter::Minmod => Minmod::NAME,
            AnyLimiter::VanLeer => VanLeer::NAME,
            AnyLimiter::Unlimited => Unlimited::NAME,
        }
    }
}
