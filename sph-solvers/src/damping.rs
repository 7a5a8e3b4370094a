//! Selective frequency damping (Åkervik et al. 2006, Phys. Fluids 18, 068102): drives a run
//! with fixed (Eulerian) particles to its steady solution, whether that solution is stable or
//! not, by damping every oscillation faster than a low-pass filter.
//!
//! The state `q` (each particle's mass and momentum) is coupled to a filtered copy `q̄`:
//!
//! ```text
//! dq/dt = RHS(q) - chi (q - q̄),        dq̄/dt = (q - q̄) / width
//! ```
//!
//! At a steady state `q = q̄`, so the damping force vanishes and the steady solution of the
//! undamped equations is recovered exactly. Oscillations with periods well below
//! `2 pi width` (acoustic ringing between periodic sides, say) are damped at a rate of about
//! `chi`. The damping is applied after each step by integrating its linear part exactly (an
//! operator split: a time-step error that vanishes with `q - q̄` at convergence).
//!
//! It is a tool for steady flows only: it also suppresses a physical instability, such as
//! vortex shedding, whose growth rate is below about `chi`, and then converges to the unstable
//! steady base flow. Particles that move (a Lagrangian or ALE frame) have no fixed place at which a
//! filtered state means anything, so [`crate::Simulation::set_damping`] refuses them.

use sph_kernel::{Real, State, Vector};

/// The filter and the gain of selective frequency damping (see the module's text).
#[derive(Clone, Debug, PartialEq)]
pub struct FrequencyDamping<T, const D: usize> {
    gain: T,
    width: T,
    mass: Vec<T>,
    mom: Vec<Vector<T, D>>,
}

impl<T: Real, const D: usize> FrequencyDamping<T, D> {
    /// Damping at rate `gain` (1/time) of what a low-pass filter of width `width` (time) takes
    /// out. Both must be finite and positive. The filtered state starts from the state of the
    /// first step it is applied to.
    pub fn new(gain: T, width: T) -> Result<Self, String> {
        if !(gain.is_finite() && gain > T::zero()) {
            return Err(format!("damping gain = {gain}: must be finite and positive"));
        }
        if !(width.is_finite() && width > T::zero()) {
            return Err(format!("damping filter width = {width}: must be finite and positive"));
        }
        Ok(FrequencyDamping {
            gain,
            width,
            mass: Vec::new(),
            mom: Vec::new(),
        })
    }

    /// The gain `chi` (1/time).
    pub fn gain(&self) -> T {
        self.gain
    }

    /// The filter width (time).
    pub fn width(&self) -> T {
        self.width
    }

    /// The filtered state `(mass, momentum)` of the active particles (empty before the first
    /// step): what a checkpoint stores so that a resumed run goes on exactly.
    pub fn filtered(&self) -> (&[T], &[Vector<T, D>]) {
        (&self.mass, &self.mom)
    }

    /// Puts back a filtered state [`FrequencyDamping::filtered`] returned (both empty: start
    /// afresh). The two must have the same length.
    pub fn set_filtered(&mut self, mass: Vec<T>, mom: Vec<Vector<T, D>>) -> Result<(), String> {
        if mass.len() != mom.len() {
            return Err(format!(
                "the filtered state has {} masses and {} momenta",
                mass.len(),
                mom.len()
            ));
        }
        self.mass = mass;
        self.mom = mom;
        Ok(())
    }

    /// Advances the damping and the filter over `dt` for particles `0..n_active` of `state`.
    /// On the first call (or when the particle count changed) the filter starts from `state`.
    pub fn apply(&mut self, dt: T, state: &mut State<T, D>, n_active: usize) {
        if self.mass.len() != n_active {
            self.mass = state.mass[..n_active].to_vec();
            self.mom = state.mom[..n_active].to_vec();
            return;
        }
        // With e = q - q̄, de/dt = -(chi + 1/width) e, and q + chi width q̄ is constant.
        let cw = self.gain * self.width;
        let decay = T::one() - (-(self.gain + T::one() / self.width) * dt).exp();
        let to_state = cw / (T::one() + cw) * decay;
        let to_filter = decay / (T::one() + cw);
        for i in 0..n_active {
            let e = state.mass[i] - self.mass[i];
            state.mass[i] -= e * to_state;
            self.mass[i] += e * to_filter;
            let e = state.mom[i] - self.mom[i];
            state.mom[i] -= e * to_state;
            self.mom[i] += e * to_filter;
        }
    }

    /// The filtered masses and momenta, to write (a distributed run brings them up to date).
    pub(crate) fn filtered_mut(&mut self) -> (&mut [T], &mut [Vector<T, D>]) {
        (&mut self.mass, &mut self.mom)
    }

    /// The largest `|v - v̄|` over particles `0..n_active`, with `v̄ = mom̄ / mass̄` the
    /// filtered velocity: how far the state is from the filter's steady state (zero before the
    /// first step).
    pub fn residual(&self, state: &State<T, D>, n_active: usize) -> T {
        if self.mass.len() != n_active {
            return T::zero();
        }
        (0..n_active)
            .map(|i| (state.mom[i] / state.mass[i] - self.mom[i] / self.mass[i]).norm())
            .fold(T::zero(), |a, b| a.max(b))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn one_particle(mass: f64, v: f64) -> State<f64, 1> {
        State {
            x: vec![Vector([0.0])],
            vol: vec![1.0],
            mass: vec![mass],
            mom: vec![Vector([mass * v])],
            body: Vec::new(),
            erosion: Vec::new(),
            soil: Vec::new(),
        }
    }

    #[test]
    fn the_exact_update_keeps_its_invariant_and_decays_at_the_combined_rate() {
        let (gain, width) = (0.5, 2.0);
        let mut d = FrequencyDamping::<f64, 1>::new(gain, width).unwrap();
        let mut s = one_particle(1.0, 0.0);
        d.apply(0.1, &mut s, 1); // starts the filter at q = 1
        s.mass[0] = 2.0; // a jump the filter has not seen: e = 1
        let invariant = s.mass[0] + gain * width * d.mass[0];
        for _ in 0..10 {
            d.apply(0.1, &mut s, 1);
        }
        let e = s.mass[0] - d.mass[0];
        assert!((e - (-(gain + 1.0 / width) * 1.0f64).exp()).abs() < 1e-14, "{e}");
        let now = s.mass[0] + gain * width * d.mass[0];
        assert!((now - invariant).abs() < 1e-14);
        // Ten steps of 0.1 equal one step of 1: the update is exact, not a time-step scheme.
        let mut d1 = FrequencyDamping::<f64, 1>::new(gain, width).unwrap();
        let mut s1 = one_particle(1.0, 0.0);
        d1.apply(0.1, &mut s1, 1);
        s1.mass[0] = 2.0;
        d1.apply(1.0, &mut s1, 1);
        assert!((s1.mass[0] - s.mass[0]).abs() < 1e-14 && (d1.mass[0] - d.mass[0]).abs() < 1e-14);
    }

    #[test]
    fn an_unstable_fixed_point_becomes_attracting() {
        // dq/dt = sigma q + omega-rotation: an unstable focus at 0 (growth sigma, frequency
        // omega). With chi = 2 sigma and a filter slower than the oscillation, the damped
        // system spirals into the fixed point, which is unchanged.
        let (sigma, omega) = (0.1, 1.0);
        let mut d = FrequencyDamping::<f64, 2>::new(2.0 * sigma + 0.3, 2.0).unwrap();
        let mut s = State::<f64, 2> {
            x: vec![Vector([0.0, 0.0])],
            vol: vec![1.0],
            mass: vec![1.0],
            mom: vec![Vector([0.1, 0.0])],
            body: Vec::new(),
            erosion: Vec::new(),
            soil: Vec::new(),
        };
        let dt = 1e-3;
        let rhs = |m: Vector<f64, 2>| Vector([sigma * m[0] - omega * m[1], omega * m[0] + sigma * m[1]]);
        for _ in 0..200_000 {
            // Classical RK4 on the undamped part.
            let m = s.mom[0];
            let k1 = rhs(m);
            let k2 = rhs(m + k1 * (0.5 * dt));
            let k3 = rhs(m + k2 * (0.5 * dt));
            let k4 = rhs(m + k3 * dt);
            s.mom[0] = m + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0);
            d.apply(dt, &mut s, 1);
        }
        assert!(s.mom[0].norm() < 1e-6, "{:?}", s.mom[0]);
        assert!(d.residual(&s, 1) < 1e-6);
        // Undamped, the same focus grows by e^(0.1 * 200) = 5e8.
    }

    #[test]
    fn moving_particles_refuse_the_damping_and_fixed_ones_take_it() {
        use sph_boundaries::PeriodicBox;
        use sph_kernel::{Config, Eulerian, FaceGradient, Lagrangian, LowDissipation, Tait, VanLeer, WendlandC4};
        let b = PeriodicBox::<f64, 2>::new(1.0, 4);
        let n = b.x.len();
        let state = State::from_primitive(b.x.clone(), b.vol.clone(), &vec![1.0; n], &vec![Vector::zero(); n]);
        let eos = Tait::new(1.0, 10.0);
        let (c, h) = (Config::default(), vec![1.5 * b.dx; n]);
        let moving = sph_kernel::SphAle::new(
            WendlandC4,
            eos,
            LowDissipation,
            VanLeer,
            FaceGradient,
            Lagrangian,
            c,
            b.domain,
            h.clone(),
        );
        let mut sim = crate::Simulation::new(moving, (), state.clone());
        let e = sim
            .set_damping(Some(FrequencyDamping::new(0.2, 1.0).unwrap()))
            .unwrap_err();
        assert!(e.contains("Eulerian"), "{e}");
        assert!(sim.damping().is_none());
        let shifting = sph_kernel::SphAle::builder(eos, b.domain, h.clone())
            .frame(sph_kernel::Ale::default())
            .build();
        let mut sim = crate::Simulation::new(shifting, (), state.clone());
        let e = sim
            .set_damping(Some(FrequencyDamping::new(0.2, 1.0).unwrap()))
            .unwrap_err();
        assert!(e.contains("Eulerian"), "{e}");
        let fixed = sph_kernel::SphAle::new(
            WendlandC4,
            eos,
            LowDissipation,
            VanLeer,
            FaceGradient,
            Eulerian,
            c,
            b.domain,
            h,
        );
        let mut sim = crate::Simulation::new(fixed, (), state);
        sim.set_damping(Some(FrequencyDamping::new(0.2, 1.0).unwrap())).unwrap();
        assert_eq!(sim.damping().map(|d| (d.gain(), d.width())), Some((0.2, 1.0)));
    }

    #[test]
    fn bad_parameters_are_refused_by_name() {
        let e = FrequencyDamping::<f64, 2>::new(-1.0, 1.0).unwrap_err();
        assert!(e.contains("gain"), "{e}");
        let e = FrequencyDamping::<f64, 2>::new(1.0, f64::NAN).unwrap_err();
        assert!(e.contains("width"), "{e}");
    }
}
