//! [`Scheme`]: the toolkit's integrators as one runtime choice, with their names and the CFL
//! numbers the cases run them at.

use crate::integrator::{Ab3, Euler, Heun, Integrator, OdeSystem, Rk4, SspRk3, Workspace};
use core::fmt;
use core::str::FromStr;
use sph_kernel::Real;

/// One of the toolkit's integrators chosen at run time: a single integrator type for every
/// scheme, so that a case is compiled once rather than once per scheme.
///
/// Each step calls the step of the unit type it names ([`Euler`], [`Heun`], [`SspRk3`],
/// [`Rk4`], [`Ab3`]), so the results are bit-identical to running that type.
///
/// ```
/// use sph_solvers::Scheme;
/// let scheme: Scheme = "rk4".parse().unwrap();
/// assert_eq!(scheme, Scheme::Rk4);
/// assert_eq!((scheme.stages(), scheme.order()), (4, 4));
/// assert!("rk5".parse::<Scheme>().is_err());
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Scheme {
    /// [`Euler`].
    Euler,
    /// [`Heun`].
    Heun,
    /// [`SspRk3`] (the default).
    #[default]
    SspRk3,
    /// [`Rk4`].
    Rk4,
    /// [`Ab3`].
    Ab3,
}

impl Scheme {
    /// The five schemes: the Runge-Kutta ones by order, then Adams-Bashforth.
    pub const ALL: [Scheme; 5] = [Scheme::Euler, Scheme::Heun, Scheme::SspRk3, Scheme::Rk4, Scheme::Ab3];

    /// The name the scheme's integrator reports: "euler", "heun", "ssp-rk3", "rk4" or "ab3".
    pub fn name(&self) -> &'static str {
        Integrator::<f64>::name(self)
    }

    /// Right-hand-side evaluations per step ([`Integrator::stages`]).
    pub fn stages(&self) -> usize {
        Integrator::<f64>::stages(self)
    }

    /// Formal order of accuracy ([`Integrator::order`]).
    pub fn order(&self) -> usize {
        Integrator::<f64>::order(self)
    }

    /// The acoustic CFL number a case runs at with this scheme when none is given:
    /// `case_default`, capped at 0.6 for Heun and at 0.2 for AB3, whose measured stable CFL
    /// numbers (`sph stress`) lie below the usual case defaults.
    pub fn default_cfl(self, case_default: f64) -> f64 {
        match self {
            Scheme::Heun => case_default.min(0.6),
            Scheme::Ab3 => case_default.min(0.2),
            _ => case_default,
        }
    }

    /// The largest acoustic CFL number a case accepts with this scheme: the largest measured
    /// stable one over the model sets and cases of the book's Stability chapter, rounded up
    /// (Euler 0.512 on the periodic lattice; Heun 1.008, SSP-RK3 1.453, RK4 1.531 and AB3
    /// 0.324 on the Poiseuille channel). Above it a run is refused; below it, a run that blows
    /// up above [`Integrator::measured_stable_cfl`] says so.
    pub fn max_cfl(self) -> f64 {
        match self {
            Scheme::Euler => 0.6,
            Scheme::Heun => 1.05,
            Scheme::SspRk3 => 1.5,
            Scheme::Rk4 => 1.6,
            Scheme::Ab3 => 0.4,
        }
    }
}

/// Calls `$call` on the unit integrator type that `$scheme` names (bound to `$unit`).
macro_rules! on_unit {
    ($scheme:expr, $unit:ident => $call:expr) => {
        match $scheme {
            Scheme::Euler => {
                let $unit = Euler;
                $call
            }
            Scheme::Heun => {
                let $unit = Heun;
                $call
            }
            Scheme::SspRk3 => {
                let $unit = SspRk3;
                $call
            }
            Scheme::Rk4 => {
                let $unit = Rk4;
                $call
            }
            Scheme::Ab3 => {
                let $unit = Ab3;
                $call
            }
        }
    };
}

impl<T: Real> Integrator<T> for Scheme {
    fn name(&self) -> &'static str {
        on_unit!(self, u => Integrator::<T>::name(&u))
    }
    fn stages(&self) -> usize {
        on_unit!(self, u => Integrator::<T>::stages(&u))
    }
    fn order(&self) -> usize {
        on_unit!(self, u => Integrator::<T>::order(&u))
    }
    fn viscous_dt_scale(&self) -> f64 {
        on_unit!(self, u => Integrator::<T>::viscous_dt_scale(&u))
    }
    fn measured_stable_cfl(&self) -> Option<f64> {
        on_unit!(self, u => Integrator::<T>::measured_stable_cfl(&u))
    }
    fn step<S: OdeSystem<T>>(&self, sys: &mut S, t: T, dt: T, y: &mut S::State, ws: &mut Workspace<T, S::State>) {
        on_unit!(self, u => u.step(sys, t, dt, y, ws))
    }
}

impl fmt::Display for Scheme {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A name that is not one of [`Scheme::ALL`]'s.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnknownScheme(pub String);

impl fmt::Display for UnknownScheme {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "unknown integrator \"{}\" (expected one of:", self.0)?;
        for (k, s) in Scheme::ALL.iter().enumerate() {
            write!(f, "{} {}", if k == 0 { "" } else { "," }, s.name())?;
        }
        f.write_str(")")
    }
}

impl std::error::Error for UnknownScheme {}

impl FromStr for Scheme {
    type Err = UnknownScheme;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Scheme::ALL
            .into_iter()
            .find(|scheme| scheme.name() == s)
            .ok_or_else(|| UnknownScheme(s.to_string()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrator::FnSystem;

    /// A few steps of a nonlinear system (a forced Van der Pol oscillator) with uneven steps,
    /// on a fresh workspace.
    fn trajectory<I: Integrator<f64>>(integrator: I) -> Vec<Vec<f64>> {
        let mut sys = FnSystem(|t: f64, y: &[f64], dy: &mut [f64]| {
            dy[0] = y[1];
            dy[1] = 3.0 * (1.0 - y[0] * y[0]) * y[1] - y[0] + 0.5 * t.cos();
        });
        let (mut y, mut ws, mut t) = (vec![0.5, -0.25], Workspace::new(), 0.0);
        let mut out = Vec::new();
        for k in 0..8 {
            let dt = 0.02 + 0.01 * ((k * 3 % 4) as f64);
            integrator.step(&mut sys, t, dt, &mut y, &mut ws);
            t += dt;
            out.push(y.clone());
        }
        out
    }

    #[test]
    fn the_runtime_scheme_is_bit_identical_to_its_unit_type() {
        let pairs = [
            (Scheme::Euler, trajectory(Euler)),
            (Scheme::Heun, trajectory(Heun)),
            (Scheme::SspRk3, trajectory(SspRk3)),
            (Scheme::Rk4, trajectory(Rk4)),
            (Scheme::Ab3, trajectory(Ab3)),
        ];
        for (scheme, unit) in pairs {
            let runtime = trajectory(scheme);
            let bits = |v: &Vec<Vec<f64>>| v.iter().flatten().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&runtime), bits(&unit), "{scheme}");
            // The trajectories move (the comparison is not of constants).
            assert_ne!(unit[0], unit[7], "{scheme}");
        }
        // Names, stages, orders and the viscous scale are the unit types' too.
        let units: [(&str, usize, usize, f64); 5] = [
            (
                Integrator::<f64>::name(&Euler),
                Integrator::<f64>::stages(&Euler),
                Integrator::<f64>::order(&Euler),
                Integrator::<f64>::viscous_dt_scale(&Euler),
            ),
            (
                Integrator::<f64>::name(&Heun),
                Integrator::<f64>::stages(&Heun),
                Integrator::<f64>::order(&Heun),
                Integrator::<f64>::viscous_dt_scale(&Heun),
            ),
            (
                Integrator::<f64>::name(&SspRk3),
                Integrator::<f64>::stages(&SspRk3),
                Integrator::<f64>::order(&SspRk3),
                Integrator::<f64>::viscous_dt_scale(&SspRk3),
            ),
            (
                Integrator::<f64>::name(&Rk4),
                Integrator::<f64>::stages(&Rk4),
                Integrator::<f64>::order(&Rk4),
                Integrator::<f64>::viscous_dt_scale(&Rk4),
            ),
            (
                Integrator::<f64>::name(&Ab3),
                Integrator::<f64>::stages(&Ab3),
                Integrator::<f64>::order(&Ab3),
                Integrator::<f64>::viscous_dt_scale(&Ab3),
            ),
        ];
        for (scheme, unit) in Scheme::ALL.into_iter().zip(units) {
            let s = &scheme;
            let runtime = (
                Integrator::<f64>::name(s),
                Integrator::<f64>::stages(s),
                Integrator::<f64>::order(s),
                Integrator::<f64>::viscous_dt_scale(s),
            );
            assert_eq!(runtime, unit, "{scheme}");
        }
    }

    #[test]
    fn schemes_parse_from_their_names() {
        let names = ["euler", "heun", "ssp-rk3", "rk4", "ab3"];
        for (scheme, name) in Scheme::ALL.into_iter().zip(names) {
            assert_eq!(scheme.name(), name);
            assert_eq!(name.parse::<Scheme>(), Ok(scheme));
            assert_eq!(scheme.to_string(), name);
        }
        let err = "rk2".parse::<Scheme>().unwrap_err().to_string();
        assert_eq!(
            err,
            "unknown integrator \"rk2\" (expected one of: euler, heun, ssp-rk3, rk4, ab3)"
        );
        assert_eq!(Scheme::default(), Scheme::SspRk3);
    }

    #[test]
    fn the_cfl_policy_caps_heun_and_ab3() {
        assert_eq!(Scheme::SspRk3.default_cfl(0.8), 0.8);
        assert_eq!(Scheme::Heun.default_cfl(0.8), 0.6);
        assert_eq!(Scheme::Heun.default_cfl(0.5), 0.5);
        assert_eq!(Scheme::Ab3.default_cfl(0.8), 0.2);
        // Each ceiling sits above the largest CFL number measured stable with the scheme, and
        // above the smallest, which a blow-up names.
        for s in Scheme::ALL {
            let stable = Integrator::<f64>::measured_stable_cfl(&s).unwrap();
            assert!(stable < s.max_cfl(), "{s:?}");
        }
        // The cases' integrators run their default CFL numbers (0.8, 0.5 before the caps).
        for s in [Scheme::Heun, Scheme::SspRk3, Scheme::Rk4, Scheme::Ab3] {
            assert!(s.default_cfl(0.8) <= s.max_cfl(), "{s:?}");
        }
        assert_eq!(Scheme::Ab3.max_cfl(), 0.4);
        assert_eq!(Scheme::SspRk3.max_cfl(), 1.5);
    }
}
