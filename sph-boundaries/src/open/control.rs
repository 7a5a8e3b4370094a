//! A flux-regulated inlet: a factor on an inlet's imposed velocity, integrated in time so that
//! the flux through a slab of fluid beside the inlet settles on the imposed one.
//!
//! An inlet imposes its velocity on the ghosts, but the flux that enters is what the pair
//! fluxes at the plane carry: beside a no-slip wall they average the ghosts' inflow with the
//! slow fluid there, and a uniform inflow loses a share of order `dx` times the wall's
//! perimeter over the section (2.5 % at 8 particles across a pipe, 1 % at 16). The control
//! measures the volume mean of the normal flux over a slab of fluid particles at a depth range
//! behind the plane (`rho u` for a mass-flux inlet, `u` for a velocity inlet) and integrates
//! `df/dt = (1 - q / q_in) / tau`, the error of the flux ratio over the relaxation time, into the
//! factor `f` that multiplies the imposed velocity. In steady flow the mass flux is the same at
//! every section, so the flux that passes is then the imposed one, as at the mass-flow inlet of
//! a finite-volume code; the shape of the inflow stays uniform.
//!
//! The slab's particles and volumes are taken when the control is built: for fixed (Eulerian)
//! particles, and for an inlet that spans the fluid's whole section (a channel, a pipe). The
//! volume mean carries a quadrature error of the order of the spacing squared times the
//! profile's curvature (2 % of a parabola in a pipe at 8 particles across); a caller that has
//! the discrete equations' own flow rate (the pair fluxes through a section,
//! `SphAle::mass_flux_through`) builds the control without a slab
//! ([`FluxControl::given`]) and feeds it that rate ([`crate::OpenZone::regulate_given`]).

use sph_kernel::{Primitives, Real, Vector};

/// The flux control of one inlet (see the module's text).
#[derive(Clone, Debug, PartialEq)]
pub struct FluxControl<T> {
    /// Time `tau` over which the factor corrects the flux ratio's error (positive).
    pub relaxation: T,
    /// The slab's active particles and their volumes; `None` for a flux the caller measures
    /// and gives ([`FluxControl::given`]).
    pub probe: Option<Vec<(usize, T)>>,
    /// The factor on the imposed velocity and the time it was last advanced to (`None` until
    /// the first call, then started at 1); checkpoints store it.
    pub factor: Option<(T, T)>,
}

impl<T: Real> FluxControl<T> {
    /// A control over the active particles `0..n_active` of `x` whose depth behind the plane
    /// (`point`, outward unit `normal`) lies in `depth.0 <= s < depth.1`, with volumes `vol`.
    ///
    /// # Errors
    /// A relaxation time that is not positive, a depth range that is empty or negative, or a
    /// slab that holds no particle.
    pub fn new<const D: usize>(
        relaxation: T,
        depth: (T, T),
        (point, normal): (Vector<T, D>, Vector<T, D>),
        x: &[Vector<T, D>],
        vol: &[T],
        n_active: usize,
    ) -> Result<Self, String> {
        let mut control = Self::given(relaxation)?;
        if !(depth.0 >= T::zero() && depth.1 > depth.0 && depth.1.is_finite()) {
            return Err(format!(
                "the flux control's slab {} .. {} behind the plane must be a finite, non-negative depth range",
                depth.0, depth.1
            ));
        }
        let probe: Vec<(usize, T)> = x
            .iter()
            .zip(vol)
            .take(n_active)
            .enumerate()
            .filter(|(_, (xi, _))| {
                let s = (point - **xi).dot(&normal);
                s >= depth.0 && s < depth.1
            })
            .map(|(i, (_, &v))| (i, v))
            .collect();
        if probe.is_empty() {
            return Err(format!(
                "the flux control's slab {} .. {} behind the plane holds no fluid particle",
                depth.0, depth.1
            ));
        }
        control.probe = Some(probe);
        Ok(control)
    }

    /// A control whose flux the caller measures and gives ([`crate::OpenZone::regulate_given`]).
    ///
    /// # Errors
    /// A relaxation time that is not positive and finite.
    pub fn given(relaxation: T) -> Result<Self, String> {
        if !(relaxation.is_finite() && relaxation > T::zero()) {
            return Err(format!(
                "relaxation = {relaxation}: a flux control needs a positive, finite relaxation time"
            ));
        }
        Ok(FluxControl {
            relaxation,
            probe: None,
            factor: None,
        })
    }

    /// The same control rounded to precision `U` (through `f64`, which is exact from `T`).
    pub fn cast<U: Real>(&self) -> FluxControl<U> {
        let s = |a: T| U::lit(a.to_f64_());
        FluxControl {
            relaxation: s(self.relaxation),
            probe: self
                .probe
                .as_ref()
                .map(|probe| probe.iter().map(|&(i, v)| (i, s(v))).collect()),
            factor: self.factor.map(|(f, t)| (s(f), s(t))),
        }
    }

    /// The slab's volume mean of the flux along `-normal`: `rho u_n` with `mass`, `u_n` without
    /// (`None` for a control without a slab).
    pub fn measured<const D: usize>(&self, prim: &Primitives<T, D>, normal: &Vector<T, D>, mass: bool) -> Option<T> {
        let probe = self.probe.as_ref()?;
        let (mut q, mut v) = (T::zero(), T::zero());
        for &(i, w) in probe {
            let un = -prim.v[i].dot(normal);
            q += w * if mass { prim.rho[i] * un } else { un };
            v += w;
        }
        Some(q / v)
    }

    /// The factor as it stands (1 before the first advance).
    pub fn current(&self) -> T {
        self.factor.map_or(T::one(), |f| f.0)
    }

    /// Advances the factor to `t` with the flux ratio `ratio` (forwards in time only: a
    /// Runge-Kutta stage that goes back uses the factor as it stands) and returns it.
    pub fn advance(&mut self, t: T, ratio: T) -> T {
        let now = match self.factor {
            None => (T::one(), t),
            Some((f, t0)) if t > t0 => (f + (t - t0) * (T::one() - ratio) / self.relaxation, t),
            Some(f) => f,
        };
        self.factor = Some(now);
        now.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{OpenBoundaries, OpenKind, OpenZone};
    use sph_kernel::{Boundary, WendlandC4};

    /// A 2D strip `0 <= x < 1` of 10 x 4 particles (spacing 0.1, volume 0.01), an inlet plane
    /// at `x = 0` with outward normal `-x`, and 4 ghosts behind it.
    fn strip() -> (Vec<Vector<f64, 2>>, Vec<f64>, usize) {
        let mut x = Vec::new();
        for i in 0..10 {
            for j in 0..4 {
                x.push(Vector([0.05 + 0.1 * i as f64, 0.05 + 0.1 * j as f64]));
            }
        }
        let n_active = x.len();
        for j in 0..4 {
            x.push(Vector([-0.05, 0.05 + 0.1 * j as f64]));
        }
        let vol = vec![0.01; x.len()];
        (x, vol, n_active)
    }

    fn inlet(kind: OpenKind<f64, 2>) -> OpenZone<f64, 2> {
        let (x, _, n_active) = strip();
        let h = vec![0.15; x.len()];
        OpenZone::new::<WendlandC4>(
            kind,
            Vector::zero(),
            Vector([-1.0, 0.0]),
            (n_active..x.len()).collect(),
            &x,
            &h,
            n_active,
        )
        .unwrap()
    }

    fn primitives(n: usize, rho: f64, u: f64) -> Primitives<f64, 2> {
        Primitives {
            rho: vec![rho; n],
            v: vec![Vector([u, 0.0]); n],
            p: vec![0.0; n],
            c: vec![10.0; n],
            ..Default::default()
        }
    }

    #[test]
    fn the_slab_holds_the_particles_at_its_depths_and_measures_their_mean_flux() {
        let (x, vol, n_active) = strip();
        let normal = Vector([-1.0, 0.0]);
        let c = FluxControl::new(0.5, (0.3, 0.6), (Vector::zero(), normal), &x, &vol, n_active).unwrap();
        // Columns at x = 0.35, 0.45, 0.55: 12 particles; no ghost.
        let probe = c.probe.clone().unwrap();
        assert_eq!(probe.len(), 12);
        assert!(probe.iter().all(|&(i, v)| i < n_active && v == 0.01));
        let mut prim = primitives(x.len(), 1.02, 0.9);
        // One particle of the slab slower: the volume mean follows it.
        prim.v[probe[0].0] = Vector([0.3, 0.0]);
        let expected = 1.02 * (11.0 * 0.9 + 0.3) / 12.0;
        assert!((c.measured(&prim, &normal, true).unwrap() - expected).abs() < 1e-14);
        assert!((c.measured(&prim, &normal, false).unwrap() - expected / 1.02).abs() < 1e-14);
        assert_eq!(FluxControl::given(0.5).unwrap().measured(&prim, &normal, true), None);
    }

    #[test]
    fn the_factor_integrates_the_flux_ratios_error_forwards_in_time_only() {
        let (x, vol, n_active) = strip();
        let mut c = FluxControl::new(
            0.5,
            (0.3, 0.6),
            (Vector::zero(), Vector([-1.0, 0.0])),
            &x,
            &vol,
            n_active,
        )
        .unwrap();
        assert_eq!(c.advance(1.0, 0.9), 1.0);
        // 0.25 of time at a 10 % deficit over tau = 0.5: +5 %.
        assert!((c.advance(1.25, 0.9) - 1.05).abs() < 1e-15);
        // A stage back in time uses the factor as it stands.
        assert!((c.advance(1.1, 0.5) - 1.05).abs() < 1e-15);
        // Above the target, the factor falls.
        assert!((c.advance(1.5, 1.1) - 1.0).abs() < 1e-15);
    }

    #[test]
    fn a_controlled_inlet_raises_its_ghosts_velocity_until_the_flux_matches() {
        let kind = OpenKind::MassFluxInlet {
            velocity: Vector([1.0, 0.0]),
            rho0: 1.0,
        };
        let (x, vol, n_active) = strip();
        let zone = inlet(kind)
            .with_flux_control(0.5, (0.3, 0.6), &x, &vol, n_active)
            .unwrap();
        let mut bc = OpenBoundaries { zones: vec![zone] };
        // The fluid carries 0.98 of the imposed flux: the ghosts' velocity rises with time.
        let mut prim = primitives(x.len(), 1.0, 0.98);
        bc.impose(0.0, &x, n_active, &mut prim);
        assert!((prim.v[n_active][0] - 1.0).abs() < 1e-15);
        bc.impose(0.5, &x, n_active, &mut prim);
        assert!((prim.v[n_active][0] - 1.02).abs() < 1e-14, "{}", prim.v[n_active][0]);
        // The factor is the zone's memory: it round-trips, and a wrong length is refused.
        let memory = bc.memory();
        assert_eq!(memory.len(), 2);
        assert!((memory[0] - 1.02).abs() < 1e-14 && memory[1] == 0.5);
        let mut other = bc.clone();
        other.restore_memory(&[]).unwrap();
        assert_eq!(other.zones[0].control.as_ref().unwrap().factor, None);
        other.restore_memory(&memory).unwrap();
        assert_eq!(other.zones[0].control, bc.zones[0].control);
        assert!(other.restore_memory(&[1.0]).unwrap_err().contains("flux control"));
        // The probe's particles are active: an insertion below them is refused.
        assert!(bc.particles_inserted(5, 2).unwrap_err().contains("flux probe"));
        // Rounded to f32, the control keeps its factor.
        let cast = bc.cast::<f32>();
        assert!((cast.zones[0].control.as_ref().unwrap().factor.unwrap().0 - 1.02).abs() < 1e-6);
    }

    #[test]
    fn bad_controls_are_refused_with_their_reason() {
        let (x, vol, n_active) = strip();
        let frame = (Vector::zero(), Vector([-1.0, 0.0]));
        let err = |r: Result<FluxControl<f64>, String>| r.unwrap_err();
        assert!(err(FluxControl::new(0.0, (0.3, 0.6), frame, &x, &vol, n_active)).contains("relaxation"));
        assert!(err(FluxControl::new(f64::NAN, (0.3, 0.6), frame, &x, &vol, n_active)).contains("relaxation"));
        assert!(err(FluxControl::new(0.5, (0.6, 0.3), frame, &x, &vol, n_active)).contains("depth range"));
        assert!(err(FluxControl::new(0.5, (-0.1, 0.3), frame, &x, &vol, n_active)).contains("depth range"));
        assert!(err(FluxControl::new(0.5, (2.0, 3.0), frame, &x, &vol, n_active)).contains("no fluid particle"));
        let outlet = inlet(OpenKind::PressureOutlet {
            pressure: 0.0,
            reference_velocity: Vector([1.0, 0.0]),
        });
        let e = outlet
            .with_flux_control(0.5, (0.3, 0.6), &x, &vol, n_active)
            .unwrap_err();
        assert!(e.contains("inlet"), "{e}");
        let backwards = inlet(OpenKind::VelocityInlet {
            velocity: Vector([-1.0, 0.0]),
        });
        let e = backwards
            .with_flux_control(0.5, (0.3, 0.6), &x, &vol, n_active)
            .unwrap_err();
        assert!(e.contains("flows into"), "{e}");
    }
}
