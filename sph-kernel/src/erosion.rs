//! Erodible walls: wall elements backed by a soil that the flow's shear erodes, the erosion
//! laws as a trait, and the analytic solutions of the slot and hole erosion tests.
//!
//! A soil of dry density `rho_d` loses a mass `m'(tau)` per unit area and time under the wall
//! shear stress `tau` ([`ErosionLaw`]); its wall recedes along its normal at `m'(tau) / rho_d`.
//! The law of the hole and slot erosion tests (Wan & Fell 2004) is [`ExcessShear`],
//! `m' = k_er (tau - tau_c)` above the critical stress `tau_c`, zero below.
//!
//! With a uniform wall shear set by the driving pressure gradient `G` (or a body force
//! `rho g = G`), force balance gives `tau = G h` on the walls of a plane slot of half-height `h`
//! and `tau = G R / 2` on the wall of a pipe of radius `R`. The law then makes the opening grow
//! exponentially away from the critical one, at which `tau = tau_c`:
//!
//! ```text
//! slot: dh/dt = (k_er G / rho_d) (h - h_c),        h_c = tau_c / G,     t_er = rho_d / (k_er G)
//! pipe: dR/dt = (k_er G / (2 rho_d)) (R - R_c),    R_c = 2 tau_c / G,   t_er = 2 rho_d / (k_er G)
//! opening(t) = c + (opening(0) - c) exp(t / t_er)
//! ```
//!
//! (Bonelli, Brivois, Borghi & Benahmed 2006 derive the pipe's form for the hole erosion test;
//! the slot's is the same balance with `h` for `R / 2`.) The solutions hold while the flow keeps
//! up with the walls, `t_er` long against the viscous time `h^2 / nu`.

use alloc::string::String;
use alloc::sync::Arc;
use alloc::vec::Vec;
use core::fmt::{self, Debug};
use core::ops::Range;

use crate::Real;

/// An erosion law: the soil mass eroded per unit wall area and time under a wall shear stress.
/// A new law (a power law, a threshold that varies with depth) is an implementation of this
/// trait, like a Riemann solver.
pub trait ErosionLaw<T>: Debug + Send + Sync {
    /// The eroded mass per unit area and time under the shear stress magnitude `shear`
    /// (never negative).
    fn mass_rate(&self, shear: T) -> T;
    /// A short name for reports.
    fn name(&self) -> &'static str;
}

/// The excess-shear law of the hole and slot erosion tests (Wan & Fell 2004):
/// `m' = k_er (tau - tau_c)` where `tau > tau_c`, zero below.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExcessShear<T> {
    /// The coefficient of soil erosion `k_er` (s/m: mass per area, time and stress).
    pub coefficient: T,
    /// The critical shear stress `tau_c` (Pa).
    pub critical_stress: T,
}

impl<T: Real> ErosionLaw<T> for ExcessShear<T> {
    #[inline]
    fn mass_rate(&self, shear: T) -> T {
        self.coefficient * (shear - self.critical_stress).max(T::zero())
    }
    fn name(&self) -> &'static str {
        "excess-shear"
    }
}

/// A set of erodible wall elements: the elements `elements` of the operator's walls, backed by
/// a soil of dry density `dry_density` that erodes by `law`. Each element recedes along its own
/// normal (out of the fluid); its area changes with the wall's curvatures as it goes
/// (`curvatures[k] = [k1, k2]`, the principal curvatures of the wall at the element, positive
/// where the fluid side is concave as inside a pipe: `[1/R, 0]` for a pipe of radius `R` in 3D,
/// `[1/R, 0]` for a circle in 2D, zero for a plane), so that an element of area `s0` that has
/// receded by `d` has `s0 (1 + k1 d)(1 + k2 d)`.
#[derive(Clone, Debug)]
pub struct ErodibleWalls<T> {
    /// The elements among the operator's walls.
    pub elements: Range<usize>,
    /// The soil's dry density `rho_d`.
    pub dry_density: T,
    /// The erosion law.
    pub law: Arc<dyn ErosionLaw<T>>,
    /// Each element's principal curvatures (empty: a plane wall).
    pub curvatures: Vec<[T; 2]>,
    /// The radius over which the wall shear is averaged along the wall (over the eroding
    /// elements of any set whose normals are within 60 degrees of the element's) before the
    /// law takes it (zero: each element its own). The shear of one element is the sum of the viscous
    /// terms of the few particles that see it, and carries their noise; the soil responds to
    /// the stress over a patch of the wall, and a kernel average over a support keeps a
    /// uniform shear uniform.
    pub smoothing: T,
    /// Each element's erodibility, the factor on the law's rate (empty: 1 for every element):
    /// a soil whose erodibility varies along the wall, or a sample whose ends are held (a
    /// factor rising from 0 at the rigid wall it meets, so that the wall stays continuous).
    pub erodibility: Vec<T>,
    /// The elements are a chain along a 2D wall, consecutive and in order (default false):
    /// each element's normal and area then follow the wall through its neighbours as it
    /// erodes unevenly (a weak layer, a sample between rigid walls), the neighbours beyond the
    /// set's ends being the wall elements just before and after it when they are within one
    /// and a half spacings (fixed if they do not erode; the set's other end on a periodic
    /// wall). Each element still moves along its initial normal, at the rate that recedes its
    /// face along the current normal. Without it the normals do not turn: a wall that erodes
    /// unevenly becomes a staircase whose risers have no elements.
    pub chain: bool,
}

impl<T: Real> ErodibleWalls<T> {
    /// Plane erodible walls `elements` with dry density `dry_density` and law `law`.
    pub fn plane(elements: Range<usize>, dry_density: T, law: Arc<dyn ErosionLaw<T>>) -> Self {
        ErodibleWalls {
            elements,
            dry_density,
            law,
            curvatures: Vec::new(),
            smoothing: T::zero(),
            erodibility: Vec::new(),
            chain: false,
        }
    }

    /// The same walls as a chain along a 2D wall ([`ErodibleWalls::chain`]).
    pub fn as_chain(mut self) -> Self {
        self.chain = true;
        self
    }

    /// The same walls with the erodibility `factors`, one per element (see
    /// [`ErodibleWalls::erodibility`]).
    pub fn with_erodibility(mut self, factors: Vec<T>) -> Self {
        self.erodibility = factors;
        self
    }

    /// The rate at which element `q` of the set (counted from the set's start) recedes under
    /// the wall shear `shear`: the law's mass rate times its erodibility, over the dry density.
    #[inline]
    pub fn recession_rate(&self, q: usize, shear: T) -> T {
        let factor = self.erodibility.get(q).copied().unwrap_or(T::one());
        self.law.mass_rate(shear) * factor / self.dry_density
    }

    /// The same walls with the wall shear averaged over `radius` along the wall.
    pub fn with_smoothing(mut self, radius: T) -> Self {
        self.smoothing = radius;
        self
    }

    /// The same walls with the principal curvatures `curvatures`, one pair per element.
    pub fn with_curvatures(mut self, curvatures: Vec<[T; 2]>) -> Self {
        self.curvatures = curvatures;
        self
    }

    /// The area of element `q` of the set (counted from the set's start) at depth `d`, from
    /// its initial area `s0`.
    #[inline]
    pub fn area(&self, q: usize, s0: T, d: T) -> T {
        match self.curvatures.get(q) {
            Some([k1, k2]) => s0 * (T::one() + *k1 * d) * (T::one() + *k2 * d),
            None => s0,
        }
    }

    /// The soil volume element `q` has lost at depth `d`: the integral of its area over the
    /// depth, `s0 (d + (k1 + k2) d^2 / 2 + k1 k2 d^3 / 3)`.
    pub fn eroded_volume(&self, q: usize, s0: T, d: T) -> T {
        match self.curvatures.get(q) {
            Some([k1, k2]) => {
                let (half, third) = (T::lit(0.5), T::one() / T::lit(3.0));
                s0 * (d + (*k1 + *k2) * d * d * half + *k1 * *k2 * d * d * d * third)
            }
            None => s0 * d,
        }
    }
}

/// What is wrong with a set of erodible walls.
#[derive(Clone, Debug, PartialEq)]
pub enum ErosionError {
    /// The dry density is not positive and finite.
    DryDensity(f64),
    /// The set's elements reach beyond the walls, or it has none.
    Elements {
        /// The set's range.
        start: usize,
        /// Its end.
        end: usize,
        /// How many wall elements there are.
        walls: usize,
    },
    /// Two sets share an element, or a set shares one with moving walls.
    Shared(usize),
    /// The erodibility factors are not one per element, or one is negative or not finite.
    Erodibility {
        /// Factors given.
        given: usize,
        /// Elements in the set.
        elements: usize,
        /// The first bad factor, if any.
        bad: Option<f64>,
    },
    /// The curvatures are not one pair per element.
    Curvatures {
        /// Pairs given.
        given: usize,
        /// Elements in the set.
        elements: usize,
    },
    /// The law gives a negative or non-finite rate (at the shear stress given).
    Law {
        /// The shear stress tried.
        shear: f64,
        /// The rate it gave.
        rate: f64,
    },
    /// The frame cannot follow receding walls.
    Frame(&'static str),
    /// The boundary plugin could not follow particles inserted before its ghosts (a split).
    Boundary(String),
    /// A chain of elements ([`ErodibleWalls::chain`]) outside two dimensions.
    Chain(usize),
    /// An element has receded out of the domain.
    Outside {
        /// The element.
        element: usize,
        /// Its position.
        position: Vec<f64>,
    },
}

impl fmt::Display for ErosionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ErosionError::DryDensity(r) => write!(f, "the soil's dry density must be positive and finite, not {r}"),
            ErosionError::Elements { start, end, walls } => write!(
                f,
                "the erodible elements {start}..{end} are empty or reach beyond the {walls} wall elements"
            ),
            ErosionError::Shared(k) => write!(
                f,
                "wall element {k} is in two erodible sets, or also moves as a body"
            ),
            ErosionError::Curvatures { given, elements } => write!(
                f,
                "{given} curvature pairs were given for {elements} erodible elements (one per element, or none for a plane)"
            ),
            ErosionError::Law { shear, rate } => write!(
                f,
                "the erosion law gives {rate} at a shear stress of {shear}: rates must be finite and not negative (is a coefficient negative?)"
            ),
            ErosionError::Frame(name) => write!(
                f,
                "erodible walls need the ALE frame, whose particles follow the receding walls: the {name} frame cannot"
            ),
            ErosionError::Erodibility { given, elements, bad: Some(x) } => write!(
                f,
                "erodibility factor {x} is negative or not finite ({given} given for {elements} elements)"
            ),
            ErosionError::Erodibility { given, elements, bad: None } => write!(
                f,
                "{given} erodibility factors were given for {elements} erodible elements (one per element, or none)"
            ),
            ErosionError::Chain(d) => write!(
                f,
                "an erodible chain turns its elements' normals along a 2D wall; this run is {d}D"
            ),
            ErosionError::Boundary(why) => write!(f, "particles could not be split beside the ghosts: {why}"),
            ErosionError::Outside { element, position } => write!(
                f,
                "erodible wall element {element} has receded out of the domain, to {position:?}: the soil is eroded through"
            ),
        }
    }
}

/// The critical half-height `h_c = tau_c / G` of a plane slot under the pressure gradient (or
/// body force per volume) `gradient`.
pub fn slot_critical_half_height<T: Real>(critical_stress: T, gradient: T) -> T {
    critical_stress / gradient
}

/// The erosion time `t_er = rho_d / (k_er G)` of a plane slot.
pub fn slot_erosion_time<T: Real>(dry_density: T, coefficient: T, gradient: T) -> T {
    dry_density / (coefficient * gradient)
}

/// The critical radius `R_c = 2 tau_c / G` of a pipe.
pub fn pipe_critical_radius<T: Real>(critical_stress: T, gradient: T) -> T {
    T::lit(2.0) * critical_stress / gradient
}

/// The erosion time `t_er = 2 rho_d / (k_er G)` of a pipe.
pub fn pipe_erosion_time<T: Real>(dry_density: T, coefficient: T, gradient: T) -> T {
    T::lit(2.0) * dry_density / (coefficient * gradient)
}

/// The opening (a slot's half-height or a pipe's radius) at time `t` under uniform shear:
/// `c + (a0 - c) exp(t / t_er)` above the critical opening `c`; an opening at or below it does
/// not erode and stays `a0`.
pub fn opening<T: Real>(t: T, a0: T, critical: T, erosion_time: T) -> T {
    if a0 <= critical {
        a0
    } else {
        critical + (a0 - critical) * (t / erosion_time).exp()
    }
}

/// The time at which the opening reaches `a` from `a0 > critical` (the inverse of [`opening`]),
/// `None` if it never does.
pub fn time_to_open<T: Real>(a: T, a0: T, critical: T, erosion_time: T) -> Option<T> {
    (a0 > critical && a >= a0).then(|| erosion_time * ((a - critical) / (a0 - critical)).ln())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_excess_shear_law_is_zero_below_the_critical_stress() {
        let law = ExcessShear {
            coefficient: 0.5,
            critical_stress: 2.0,
        };
        assert_eq!(law.mass_rate(1.0), 0.0);
        assert_eq!(law.mass_rate(2.0), 0.0);
        assert_eq!(law.mass_rate(5.0), 1.5);
    }

    #[test]
    fn the_analytic_openings_match_hand_computed_values() {
        // Slot: G = 2, tau_c = 1, rho_d = 1.6, k_er = 0.1: h_c = 0.5, t_er = 8. From h0 = 1,
        // h(8) = 0.5 + 0.5 e = 1.859141...
        let (hc, ter): (f64, f64) = (slot_critical_half_height(1.0, 2.0), slot_erosion_time(1.6, 0.1, 2.0));
        assert_eq!((hc, ter), (0.5, 8.0));
        let h = opening(8.0, 1.0, hc, ter);
        assert!((h - 1.859_140_914_229_522_6).abs() < 1e-14, "{h}");
        // Pipe: R_c = 2 tau_c / G = 1, t_er = 2 rho_d / (k_er G) = 16.
        assert_eq!(
            (pipe_critical_radius(1.0, 2.0), pipe_erosion_time(1.6, 0.1, 2.0)),
            (1.0, 16.0)
        );
        // The opening doubles from h0 = 1 when e^(t/8) = 3.
        let t = time_to_open(2.0, 1.0, hc, ter).unwrap();
        assert!((t - 8.0 * 3f64.ln()).abs() < 1e-14 && (opening(t, 1.0, hc, ter) - 2.0).abs() < 1e-14);
        // At or below the critical opening nothing erodes.
        assert_eq!(opening(100.0, 0.5, hc, ter), 0.5);
        assert_eq!(time_to_open(2.0, 0.4, hc, ter), None);
        // The exponential law is dh/dt = (h - h_c) / t_er.
        let e = 1e-6;
        let rate = (opening(3.0 + e, 1.0, hc, ter) - opening(3.0 - e, 1.0, hc, ter)) / (2.0 * e);
        assert!((rate - (opening(3.0, 1.0, hc, ter) - hc) / ter).abs() < 1e-8);
    }

    #[test]
    fn a_curved_walls_area_grows_with_its_depth_and_its_lost_volume_is_the_integral() {
        let law: Arc<dyn ErosionLaw<f64>> = Arc::new(ExcessShear {
            coefficient: 1.0,
            critical_stress: 0.0,
        });
        let w = ErodibleWalls::plane(0..1, 1.0, law).with_curvatures(alloc::vec![[0.5, 0.25]]);
        assert_eq!(w.area(0, 2.0, 2.0), 2.0 * 2.0 * 1.5);
        // The volume is the area's integral: compare with the midpoint rule on a fine grid.
        let n = 20_000;
        let numeric: f64 = (0..n)
            .map(|i| w.area(0, 2.0, (i as f64 + 0.5) * 2.0 / n as f64) * 2.0 / n as f64)
            .sum();
        assert!((w.eroded_volume(0, 2.0, 2.0) - numeric).abs() < 1e-7);
        let plane = ErodibleWalls::plane(0..1, 1.0, w.law.clone());
        assert_eq!((plane.area(0, 2.0, 3.0), plane.eroded_volume(0, 2.0, 3.0)), (2.0, 6.0));
    }
}
