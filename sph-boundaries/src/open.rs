//! Open boundaries as ghost buffers: a velocity inlet and a non-reflecting pressure outlet.
//!
//! Ghost particles sit outside the fluid, within one kernel support of the boundary plane.
//! Before every flux evaluation, [`OpenBoundaries::impose`] gives each ghost the state of the
//! fluid at its mirror point (Shepard interpolation over the active particles), then applies
//! the acoustic characteristic conditions of `method.md` section 5.2, with `n` the outward
//! normal and `Z = rho c`:
//!
//! - velocity inlet (or mass-flux inlet, `v_b = v_in rho0 / rho`): `v_b = v_in`, and the outgoing invariant `p + Z u_n` carried from the
//!   fluid fixes `p_b = p_int + Z (u_n,int - u_n,b)`; the Riemann solver at the interface then
//!   returns exactly `u* = v_in . n`;
//! - non-reflecting velocity inlet: each ghost takes the incoming invariant
//!   `w- = p_far - Z v_in . n` from a far-field pressure `p_far` that relaxes towards the
//!   inlet's mean pressure over a time `tau`, and the outgoing one `w+ = p + Z u_n` continued
//!   linearly through the plane (its mirror value minus twice the section-mean slope times the
//!   depth: a mirror image alone would send back a wave shaped like the outgoing one's
//!   gradient); tangential velocity from `v_in`. Plane acoustic waves much faster than `tau`
//!   leave (the relaxation alone reflects `|R| = 1/sqrt(1 + 4 omega^2 tau^2)` of the pressure),
//!   while the mean inflow returns to `v_in` with the steady pressure the flow sets up behind
//!   the inlet;
//! - pressure outlet (non-reflecting for plane waves): the outgoing invariant is extrapolated
//!   and the incoming one `w- = p_out - Z u_ref` is set from the far field, applied to the
//!   section-averaged state so that the velocity profile passes through unchanged:
//!   `p_b = p_int + (W+ + w-)/2 - <p_int>`, `u_n,b = u_n,int + (W+ - w-)/(2Z) - <u_n,int>`.
//!   The inlet's linear continuation of `w+` is not applied here: it halves the reflection of
//!   a plane pulse, but it moved the Re = 1000 cylinder wake to another state (see the book's
//!   non-reflecting inlet section).
//!
//! An inlet may carry an [`InflowPerturbation`]: a deterministic, smooth disturbance of the
//! imposed velocity in time and across the inlet, for stress tests and for disturbed inflows.

mod control;

pub use control::FluxControl;

use crate::random::SplitMix64;
use sph_kernel::{Boundary, Kernel, Primitives, Real, Vector};

/// What an open boundary imposes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum OpenKind<T, const D: usize> {
    /// Prescribed velocity (acoustically a reflecting condition; waves leave at the outlet).
    VelocityInlet {
        /// The imposed velocity.
        velocity: Vector<T, D>,
    },
    /// Prescribed mass flux `rho0 v_in`: the velocity `v_in rho0 / rho` follows the local
    /// density, so that the Reynolds number `rho0 U H / mu` is exact for a weakly compressible
    /// fluid whose inlet density rises with the pressure needed to drive the flow.
    MassFluxInlet {
        /// Velocity at the reference density.
        velocity: Vector<T, D>,
        /// Reference density.
        rho0: T,
    },
    /// Prescribed velocity in the long run, non-reflecting for plane acoustic waves faster than
    /// `relaxation` (see the module's text). The zone keeps the relaxed far-field pressure
    /// between calls ([`OpenZone::far_field`]); checkpoints store it.
    NonReflectingInlet {
        /// The imposed velocity.
        velocity: Vector<T, D>,
        /// Time over which the far-field pressure follows the inlet's mean pressure (positive;
        /// `T::infinity()` keeps it at its first value, a fully non-reflecting inlet whose mean
        /// inflow then drifts with the inlet pressure).
        relaxation: T,
    },
    /// A pressure held in the long run at the boundary plane, at an inlet or an outlet: the
    /// pressure outlet's characteristic condition, applied at the plane to the interior's
    /// section values continued linearly from the mirror points, with a reference velocity
    /// that follows the plane's normal velocity over a time `relaxation` (the zone's memory,
    /// [`OpenZone::far_field`]); each ghost continues the line through the plane's state.
    /// Plane acoustic waves much faster than `relaxation` leave, and once the flow settles the
    /// plane's pressure is `pressure`, whatever the flow rate and the pressure gradient
    /// through the plane: two of them drive a flow by a pressure drop (a slot or a pipe that
    /// widens as it erodes).
    Pressure {
        /// The pressure held.
        pressure: T,
        /// Time over which the reference velocity follows the mean normal velocity (positive).
        relaxation: T,
    },
    /// Prescribed far-field pressure, non-reflecting for plane acoustic waves.
    PressureOutlet {
        /// Far-field pressure.
        pressure: T,
        /// Far-field velocity used in the incoming characteristic (the bulk outflow velocity).
        reference_velocity: Vector<T, D>,
    },
}

impl<T: Real, const D: usize> OpenKind<T, D> {
    /// The same condition rounded to precision `U` (through `f64`, which is exact from `T`).
    pub fn cast<U: Real>(&self) -> OpenKind<U, D> {
        let s = |a: T| U::lit(a.to_f64_());
        match *self {
            OpenKind::VelocityInlet { velocity } => OpenKind::VelocityInlet {
                velocity: velocity.cast(),
            },
            OpenKind::MassFluxInlet { velocity, rho0 } => OpenKind::MassFluxInlet {
                velocity: velocity.cast(),
                rho0: s(rho0),
            },
            OpenKind::NonReflectingInlet { velocity, relaxation } => OpenKind::NonReflectingInlet {
                velocity: velocity.cast(),
                relaxation: s(relaxation),
            },
            OpenKind::Pressure { pressure, relaxation } => OpenKind::Pressure {
                pressure: s(pressure),
                relaxation: s(relaxation),
            },
            OpenKind::PressureOutlet {
                pressure,
                reference_velocity,
            } => OpenKind::PressureOutlet {
                pressure: s(pressure),
                reference_velocity: reference_velocity.cast(),
            },
        }
    }
}

/// One open boundary: a plane, the ghosts behind it and their donor stencils.
#[derive(Clone, Debug)]
pub struct OpenZone<T, const D: usize> {
    /// The condition.
    pub kind: OpenKind<T, D>,
    /// A point on the boundary plane.
    pub point: Vector<T, D>,
    /// Unit normal pointing out of the fluid.
    pub normal: Vector<T, D>,
    /// Ghost particle indices.
    pub ghosts: Vec<usize>,
    /// For each ghost, the active particles and Shepard weights interpolating at its mirror point.
    pub donors: Vec<Vec<(usize, T)>>,
    /// A disturbance of the imposed inlet velocity (ignored by an outlet); `None` by default.
    pub perturbation: Option<InflowPerturbation<T, D>>,
    /// The memory of a zone that keeps one, and the time it was last advanced to (`None` until
    /// the first call): a [`OpenKind::NonReflectingInlet`]'s relaxed far-field pressure
    /// (started at the inlet's mean pressure), a [`OpenKind::Pressure`] zone's relaxed
    /// reference velocity (started at the mean normal velocity).
    pub far_field: Option<(T, T)>,
    /// The flux control of an inlet ([`OpenZone::with_flux_control`]); `None` by default.
    pub control: Option<FluxControl<T>>,
}

/// A deterministic disturbance of an inlet's velocity: `v_b = v_in (1 + a xi(t, s))` while
/// `start <= t < end`, with `s = (x - x0) . across` the coordinate across the inlet and
///
/// `xi(t, s) = (2 / sqrt(M)) sum_{m=1..M} sin(2 pi m t / period + phi_m) cos(m pi s / width + psi_m)`,
///
/// whose phases `phi_m`, `psi_m` are drawn from `seed`. Over one period in time and `2 width`
/// across the inlet the modes are orthogonal, so the root mean square of `xi` is exactly 1. The
/// disturbance is smooth in time, so every stage of a Runge-Kutta step sees a consistent inflow,
/// and the same seed gives the same run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InflowPerturbation<T, const D: usize> {
    /// Relative amplitude `a` (0.1 = 10 % of the inlet velocity, rms).
    pub amplitude: T,
    /// Number of modes `M` (at least 1).
    pub modes: usize,
    /// Period of the slowest mode in time.
    pub period: T,
    /// Origin of `s`.
    pub origin: Vector<T, D>,
    /// Unit direction across the inlet.
    pub across: Vector<T, D>,
    /// Width of the inlet (the slowest mode's half wavelength across it).
    pub width: T,
    /// Time the disturbance starts.
    pub start: T,
    /// Time the disturbance stops (`T::infinity()` for never).
    pub end: T,
    /// Seed of the phases.
    pub seed: u64,
}

impl<T: Real, const D: usize> InflowPerturbation<T, D> {
    /// Checks the parameters; the message names the bad one.
    pub fn validate(&self) -> Result<(), String> {
        if !(self.amplitude.is_finite() && self.amplitude >= T::zero()) {
            return Err(format!(
                "amplitude = {} must be finite and not negative",
                self.amplitude
            ));
        }
        if self.modes == 0 {
            return Err("modes = 0: a disturbance needs at least one mode".into());
        }
        crate::positive("period", self.period)?;
        crate::positive("width", self.width)?;
        let norm = self.across.norm();
        if !(norm.is_finite() && norm > T::zero()) {
            return Err("across must be a non-zero, finite direction".into());
        }
        if self.start.is_nan() || self.end.is_nan() || self.end < self.start {
            return Err(format!(
                "the window start = {} .. end = {} is empty or NaN",
                self.start, self.end
            ));
        }
        Ok(())
    }

    /// The same disturbance rounded to precision `U` (through `f64`, which is exact from `T`).
    pub fn cast<U: Real>(&self) -> InflowPerturbation<U, D> {
        let s = |a: T| U::lit(a.to_f64_());
        InflowPerturbation {
            amplitude: s(self.amplitude),
            modes: self.modes,
            period: s(self.period),
            origin: self.origin.cast(),
            across: self.across.cast(),
            width: s(self.width),
            start: s(self.start),
            end: s(self.end),
            seed: self.seed,
        }
    }

    /// The relative disturbance `a xi(t, s)` at time `t` and position `x` (0 outside the window).
    pub fn factor(&self, t: T, x: &Vector<T, D>) -> T {
        if t < self.start || t >= self.end || self.amplitude == T::zero() {
            return T::zero();
        }
        let s = (*x - self.origin).dot(&self.across) / self.across.norm();
        let two_pi = T::PI() + T::PI();
        let mut rng = SplitMix64::new(self.seed ^ 0x9E37_79B9_7F4A_7C15);
        let mut xi = T::zero();
        for m in 1..=self.modes {
            let phi = T::lit(rng.uniform()) * two_pi;
            let psi = T::lit(rng.uniform()) * two_pi;
            let k = T::from_usize(m);
            xi += (two_pi * k * t / self.period + phi).sin() * (T::PI() * k * s / self.width + psi).cos();
        }
        self.amplitude * T::lit(2.0) / T::from_usize(self.modes).sqrt() * xi
    }
}

/// A set of open boundaries, implementing [`Boundary`] for the operator.
#[derive(Clone, Debug, Default)]
pub struct OpenBoundaries<T, const D: usize> {
    /// The zones.
    pub zones: Vec<OpenZone<T, D>>,
}

impl<T: Real, const D: usize> OpenBoundaries<T, D> {
    /// The same zones rounded to precision `U` (see [`OpenZone::cast`]).
    pub fn cast<U: Real>(&self) -> OpenBoundaries<U, D> {
        OpenBoundaries {
            zones: self.zones.iter().map(OpenZone::cast).collect(),
        }
    }
}

impl<T: Real, const D: usize> OpenZone<T, D> {
    /// Whether the zone keeps a memory between calls (a non-reflecting inlet).
    pub fn remembers(&self) -> bool {
        matches!(
            self.kind,
            OpenKind::NonReflectingInlet { .. } | OpenKind::Pressure { .. }
        )
    }

    /// The same zone rounded to precision `U` (through `f64`, which is exact from `T`): the
    /// condition, the plane, the donor weights (whose sum, 1 in `T`, is 1 in `U` up to `U`'s
    /// round-off), the disturbance and the far-field memory.
    pub fn cast<U: Real>(&self) -> OpenZone<U, D> {
        let s = |a: T| U::lit(a.to_f64_());
        OpenZone {
            kind: self.kind.cast(),
            point: self.point.cast(),
            normal: self.normal.cast(),
            ghosts: self.ghosts.clone(),
            donors: self
                .donors
                .iter()
                .map(|list| list.iter().map(|&(j, w)| (j, s(w))).collect())
                .collect(),
            perturbation: self.perturbation.as_ref().map(InflowPerturbation::cast),
            far_field: self.far_field.map(|(p, t)| (s(p), s(t))),
            control: self.control.as_ref().map(FluxControl::cast),
        }
    }

    /// The zone with its imposed velocity regulated so that the flux through the slab of
    /// active particles at depths `depth.0 <= s < depth.1` behind the plane settles on the
    /// imposed one over the time `relaxation` (see [`FluxControl`]): a velocity, mass-flux or
    /// non-reflecting inlet that spans the fluid's section, with fixed particles of volumes `vol`.
    ///
    /// # Errors
    /// An outlet or pressure zone, an inlet whose velocity has no inflow component, or the
    /// errors of [`FluxControl::new`].
    pub fn with_flux_control(
        mut self,
        relaxation: T,
        depth: (T, T),
        x: &[Vector<T, D>],
        vol: &[T],
        n_active: usize,
    ) -> Result<Self, String> {
        self.inflow()?;
        let control = FluxControl::new(relaxation, depth, (self.point, self.normal), x, vol, n_active)?;
        self.control = Some(control);
        Ok(self)
    }

    /// The zone with its imposed velocity regulated by a flux that the caller measures and
    /// gives at times of its choosing ([`OpenZone::regulate_given`]), over the time
    /// `relaxation` (see [`FluxControl`]).
    ///
    /// # Errors
    /// As [`OpenZone::with_flux_control`].
    pub fn with_given_flux_control(mut self, relaxation: T) -> Result<Self, String> {
        self.inflow()?;
        self.control = Some(FluxControl::given(relaxation)?);
        Ok(self)
    }

    /// Advances the flux control's factor to `t` with a measured mean flux `flux` through the
    /// section (`rho u_n` for a mass-flux inlet, `u_n` for the others, along the inflow) and
    /// returns the factor; `None` without a control.
    pub fn regulate_given(&mut self, t: T, flux: T) -> Option<T> {
        let (target, _) = self.inflow().ok()?;
        let control = self.control.as_mut()?;
        Some(control.advance(t, flux / target))
    }

    /// The imposed inflow flux along `-normal` (`rho0 v_in` for a mass-flux inlet, `v_in`
    /// for the others) and whether it is a mass flux.
    fn inflow(&self) -> Result<(T, bool), String> {
        let (velocity, mass) = match self.kind {
            OpenKind::MassFluxInlet { velocity, rho0 } => (velocity * rho0, true),
            OpenKind::VelocityInlet { velocity } | OpenKind::NonReflectingInlet { velocity, .. } => (velocity, false),
            _ => return Err("a flux control needs a velocity, mass-flux or non-reflecting inlet".into()),
        };
        let target = -velocity.dot(&self.normal);
        if target.is_nan() || target <= T::zero() {
            return Err("a flux control needs an inlet velocity that flows into the fluid".into());
        }
        Ok((target, mass))
    }

    /// The factor on the imposed velocity at `t`: a slab control's, advanced with the flux
    /// ratio measured in `prim`; a given control's as it stands; 1 without a control.
    fn regulate(&mut self, t: T, prim: &Primitives<T, D>) -> T {
        let Ok((target, mass)) = self.inflow() else {
            return T::one();
        };
        let normal = self.normal;
        let Some(control) = self.control.as_mut() else {
            return T::one();
        };
        match control.measured(prim, &normal, mass) {
            Some(flux) => control.advance(t, flux / target),
            None => control.current(),
        }
    }

    /// Builds a zone: ghosts are `ghosts` (indices into `x`), donors are searched among the
    /// active particles `0..n_active` within the kernel support of each mirror point.
    #[allow(clippy::too_many_arguments)]
    pub fn new<K: Kernel>(
        kind: OpenKind<T, D>,
        point: Vector<T, D>,
        normal: Vector<T, D>,
        ghosts: Vec<usize>,
        x: &[Vector<T, D>],
        h: &[T],
        n_active: usize,
    ) -> Result<Self, String> {
        let relaxation = match kind {
            OpenKind::NonReflectingInlet { relaxation, .. } => Some(("a non-reflecting inlet", relaxation)),
            OpenKind::Pressure { relaxation, .. } => Some(("a pressure boundary", relaxation)),
            _ => None,
        };
        if let Some((what, relaxation)) = relaxation {
            if relaxation.is_nan() || relaxation <= T::zero() {
                return Err(format!(
                    "relaxation = {relaxation}: {what} needs a positive relaxation time"
                ));
            }
        }
        let normal = normal / normal.norm();
        let mut donors = Vec::with_capacity(ghosts.len());
        for &g in &ghosts {
            let depth = (x[g] - point).dot(&normal);
            let mirror = x[g] - normal * (depth + depth);
            let rc = K::radius(h[g]);
            let mut list = Vec::new();
            let mut total = T::zero();
            for (j, xj) in x.iter().enumerate().take(n_active) {
                let r = (*xj - mirror).norm();
                if r < rc {
                    let w = K::w::<T, D>(r, h[g]);
                    if w > T::zero() {
                        list.push((j, w));
                        total += w;
                    }
                }
            }
            if list.is_empty() {
                return Err(format!(
                    "ghost particle {g} has no fluid particle within one kernel support of its mirror point"
                ));
            }
            for e in &mut list {
                e.1 /= total;
            }
            donors.push(list);
        }
        Ok(OpenZone {
            kind,
            point,
            normal,
            ghosts,
            donors,
            perturbation: None,
            far_field: None,
            control: None,
        })
    }
}

impl<T: Real, const D: usize> Boundary<T, D> for OpenBoundaries<T, D> {
    /// Two values per zone with a memory ([`OpenKind::NonReflectingInlet`],
    /// [`OpenKind::Pressure`]), in zone order: the relaxed value and its time (both NaN before
    /// the first call); then two per zone with a flux control: its factor and time.
    fn memory(&self) -> Vec<T> {
        let pair = |v: Option<(T, T)>| {
            let (a, t) = v.unwrap_or((T::nan(), T::nan()));
            [a, t]
        };
        let relaxed = self.zones.iter().filter(|z| z.remembers()).map(|z| pair(z.far_field));
        let controls = self
            .zones
            .iter()
            .filter_map(|z| z.control.as_ref())
            .map(|c| pair(c.factor));
        relaxed.chain(controls).flatten().collect()
    }

    fn restore_memory(&mut self, memory: &[T]) -> Result<(), String> {
        if memory.is_empty() {
            for z in &mut self.zones {
                z.far_field = None;
                if let Some(c) = z.control.as_mut() {
                    c.factor = None;
                }
            }
            return Ok(());
        }
        let relaxed = self.zones.iter().filter(|z| z.remembers()).count();
        let controls = self.zones.iter().filter(|z| z.control.is_some()).count();
        let expected = 2 * (relaxed + controls);
        if memory.len() != expected {
            return Err(format!(
                "the open boundaries keep {expected} values (two per non-reflecting inlet or pressure boundary, two per flux control), {} were given",
                memory.len()
            ));
        }
        let value = |m: &[T]| (!m[0].is_nan() && !m[1].is_nan()).then_some((m[0], m[1]));
        let (first, rest) = memory.split_at(2 * relaxed);
        for (z, m) in self.zones.iter_mut().filter(|z| z.remembers()).zip(first.chunks(2)) {
            z.far_field = value(m);
        }
        for (c, m) in self
            .zones
            .iter_mut()
            .filter_map(|z| z.control.as_mut())
            .zip(rest.chunks(2))
        {
            c.factor = value(m);
        }
        Ok(())
    }

    /// The donors of every zone's ghosts and the flux controls' probes, ascending: each
    /// zone's section means read them all.
    fn reads(&self) -> Option<Vec<usize>> {
        let mut reads: Vec<usize> = self
            .zones
            .iter()
            .flat_map(|z| {
                let probe = z.control.iter().flat_map(|c| c.probe.iter().flatten());
                z.donors.iter().flatten().chain(probe).map(|&(j, _)| j)
            })
            .collect();
        reads.sort_unstable();
        reads.dedup();
        Some(reads)
    }

    /// Moves the ghost indices from `at` on up by `count`; the donors, active particles
    /// below `at`, keep theirs.
    fn particles_inserted(&mut self, at: usize, count: usize) -> Result<(), String> {
        if self
            .zones
            .iter()
            .flat_map(|z| {
                let probe = z.control.iter().flat_map(|c| c.probe.iter().flatten());
                z.donors.iter().flatten().chain(probe)
            })
            .any(|&(j, _)| j >= at)
        {
            return Err(format!(
                "an open boundary's donor or flux probe is at or beyond index {at}, where particles were inserted"
            ));
        }
        for g in self.zones.iter_mut().flat_map(|z| z.ghosts.iter_mut()) {
            if *g >= at {
                *g += count;
            }
        }
        Ok(())
    }

    fn impose(&mut self, t: T, x: &[Vector<T, D>], _n_active: usize, prim: &mut Primitives<T, D>) {
        for z in &mut self.zones {
            let m = z.ghosts.len();
            if m == 0 {
                continue;
            }
            // Interior state at each mirror point.
            let mut interior: Vec<(T, Vector<T, D>, T, T)> = Vec::with_capacity(m);
            for d in &z.donors {
                let (mut rho, mut v, mut p, mut c) = (T::zero(), Vector::zero(), T::zero(), T::zero());
                for &(j, w) in d {
                    rho += prim.rho[j] * w;
                    v += prim.v[j] * w;
                    p += prim.p[j] * w;
                    c += prim.c[j] * w;
                }
                interior.push((rho, v, p, c));
            }
            // The disturbance factor `1 + a xi` at each ghost (1 without a disturbance), times
            // the flux control's factor (1 without a control).
            let gain = z.regulate(t, prim);
            let perturbation = z.perturbation;
            let scale = |g: usize| match &perturbation {
                Some(d) => gain * (T::one() + d.factor(t, &x[g])),
                None => gain,
            };
            match z.kind {
                OpenKind::VelocityInlet { velocity } => {
                    for (k, &g) in z.ghosts.iter().enumerate() {
                        let (rho, v, p, c) = interior[k];
                        let vb = velocity * scale(g);
                        let zi = rho * c;
                        let pb = p + zi * (v.dot(&z.normal) - vb.dot(&z.normal));
                        set(prim, g, pb, vb, rho, p, c);
                    }
                }
                OpenKind::MassFluxInlet { velocity, rho0 } => {
                    for (k, &g) in z.ghosts.iter().enumerate() {
                        let (rho, v, p, c) = interior[k];
                        let vb = velocity * (rho0 / rho * scale(g));
                        let zi = rho * c;
                        let pb = p + zi * (v.dot(&z.normal) - vb.dot(&z.normal));
                        set(prim, g, pb, vb, rho, p, c);
                    }
                }
                OpenKind::NonReflectingInlet { velocity, relaxation } => {
                    let (pm, _, _) = section_mean(&interior, &z.normal);
                    // Advance the far-field pressure to `t` (only forwards: the stages of a
                    // Runge-Kutta step may go back in time, and a stage then uses the value
                    // as it stands).
                    let far = match z.far_field {
                        None => (pm, t),
                        Some((pf, t0)) if t > t0 => {
                            let keep = (-(t - t0) / relaxation).exp();
                            (pm + (pf - pm) * keep, t)
                        }
                        Some(f) => f,
                    };
                    z.far_field = Some(far);
                    // The outgoing invariant `w+ = p + Z u_n` continues linearly through the
                    // plane: its section-mean slope over the mirror depths `d` gives each ghost
                    // `w+(mirror) - 2 slope d`. The incoming one comes from the far field.
                    let w_plus: Vec<T> = interior
                        .iter()
                        .map(|&(rho, v, p, c)| p + rho * c * v.dot(&z.normal))
                        .collect();
                    let depth: Vec<T> = z.ghosts.iter().map(|&g| (x[g] - z.point).dot(&z.normal)).collect();
                    let slope = linear_slope(&depth, &w_plus);
                    for (k, &g) in z.ghosts.iter().enumerate() {
                        let (rho, _, p, c) = interior[k];
                        let zi = rho * c;
                        let target = velocity * scale(g);
                        let wp = w_plus[k] - (slope + slope) * depth[k];
                        let wm = far.0 - zi * target.dot(&z.normal);
                        let pb = T::lit(0.5) * (wp + wm);
                        let un = (wp - wm) / (zi + zi);
                        let vb = target + z.normal * (un - target.dot(&z.normal));
                        set(prim, g, pb, vb, rho, p, c);
                    }
                }
                OpenKind::Pressure { pressure, relaxation } => {
                    // The interior's section values continued linearly to the plane, from
                    // the values interpolated for the mirror points (`s` along the outward
                    // normal from the plane): each taken where its donors' weights centre it,
                    // `s = sum_j w_j s_j`, where the Shepard interpolation of a linear field is
                    // exact (beside the plane the donors lie deeper than the mirror point). A
                    // gradient through the plane (the pressure drop of a channel) then puts
                    // no offset on the held pressure.
                    let s_mirror: Vec<T> = z
                        .donors
                        .iter()
                        .map(|d| {
                            d.iter()
                                .fold(T::zero(), |a, &(j, w)| a + w * (x[j] - z.point).dot(&z.normal))
                        })
                        .collect();
                    let ps: Vec<T> = interior.iter().map(|q| q.2).collect();
                    let us: Vec<T> = interior.iter().map(|q| q.1.dot(&z.normal)).collect();
                    let (pm, um, zm) = section_mean(&interior, &z.normal);
                    let (slope_p, slope_u) = (linear_slope(&s_mirror, &ps), linear_slope(&s_mirror, &us));
                    let sm = s_mirror.iter().fold(T::zero(), |a, &v| a + v) / T::from_usize(m);
                    let (p0, u0) = (pm - slope_p * sm, um - slope_u * sm);
                    // The reference velocity follows the plane's normal velocity, forwards in
                    // time only (as the non-reflecting inlet's far-field pressure).
                    let reference = match z.far_field {
                        None => (u0, t),
                        Some((ur, t0)) if t > t0 => (u0 + (ur - u0) * (-(t - t0) / relaxation).exp(), t),
                        Some(f) => f,
                    };
                    z.far_field = Some(reference);
                    // The characteristic condition at the plane; then each ghost, at `s = d`
                    // beyond it, the line's continuation through the plane's state,
                    // `b + slope d`, plus its mirror's deviation from the line (the profile
                    // across the boundary passes through).
                    let (w_out, w_in) = (p0 + zm * u0, pressure - zm * reference.0);
                    let pb = T::lit(0.5) * (w_out + w_in);
                    let ub = (w_out - w_in) / (zm + zm);
                    for (k, &g) in z.ghosts.iter().enumerate() {
                        let (rho, v, p, c) = interior[k];
                        let d = (x[g] - z.point).dot(&z.normal);
                        let (line_p, line_u) = (p0 + slope_p * s_mirror[k], u0 + slope_u * s_mirror[k]);
                        let vb = v + z.normal * (ub + slope_u * d - line_u);
                        set(prim, g, p + pb + slope_p * d - line_p, vb, rho, p, c);
                    }
                }
                OpenKind::PressureOutlet {
                    pressure,
                    reference_velocity,
                } => {
                    let (pm, um, zm) = section_mean(&interior, &z.normal);
                    let w_in = pressure - zm * reference_velocity.dot(&z.normal);
                    characteristic(prim, z, &interior, (pm, um, zm), w_in);
                }
            }
        }
    }
}

/// The pressure conditions' ghost states from the incoming invariant `w_in`: the outgoing one
/// `W+ = <p> + Z <u_n>` of the section means `(pm, um, zm)` at the mirror points, applied to
/// the section-averaged state so that the profile across the boundary passes through.
fn characteristic<T: Real, const D: usize>(
    prim: &mut Primitives<T, D>,
    z: &OpenZone<T, D>,
    interior: &[(T, Vector<T, D>, T, T)],
    (pm, um, zm): (T, T, T),
    w_in: T,
) {
    let w_out = pm + zm * um;
    let pb_mean = T::lit(0.5) * (w_out + w_in);
    let ub_mean = (w_out - w_in) / (zm + zm);
    for (k, &g) in z.ghosts.iter().enumerate() {
        let (rho, v, p, c) = interior[k];
        let pb = p + pb_mean - pm;
        let vb = v + z.normal * (ub_mean - um);
        set(prim, g, pb, vb, rho, p, c);
    }
}

/// Section means of the interior pressure, normal velocity and impedance `rho c` at the
/// mirror points.
fn section_mean<T: Real, const D: usize>(interior: &[(T, Vector<T, D>, T, T)], normal: &Vector<T, D>) -> (T, T, T) {
    let inv = T::one() / T::from_usize(interior.len());
    let (mut pm, mut um, mut zm) = (T::zero(), T::zero(), T::zero());
    for &(rho, v, p, c) in interior {
        pm += p * inv;
        um += v.dot(normal) * inv;
        zm += rho * c * inv;
    }
    (pm, um, zm)
}

/// Least-squares slope of `y` against `x` (0 when `x` does not vary).
fn linear_slope<T: Real>(x: &[T], y: &[T]) -> T {
    let inv = T::one() / T::from_usize(x.len());
    let xm = x.iter().fold(T::zero(), |a, &v| a + v * inv);
    let ym = y.iter().fold(T::zero(), |a, &v| a + v * inv);
    let (mut sxy, mut sxx) = (T::zero(), T::zero());
    for (&a, &b) in x.iter().zip(y) {
        sxy += (a - xm) * (b - ym);
        sxx += (a - xm) * (a - xm);
    }
    if sxx > T::zero() {
        sxy / sxx
    } else {
        T::zero()
    }
}

/// Writes a ghost's state; density and sound speed follow the pressure change linearly
/// (`d rho = dp / c^2`), which is exact to second order for any barotropic EOS.
#[inline]
fn set<T: Real, const D: usize>(prim: &mut Primitives<T, D>, g: usize, pb: T, vb: Vector<T, D>, rho: T, p: T, c: T) {
    prim.p[g] = pb;
    prim.rho[g] = rho + (pb - p) / (c * c);
    prim.c[g] = c;
    prim.v[g] = vb;
}

#[cfg(test)]
mod tests {
    use super::*;

    fn disturbance(amplitude: f64, modes: usize) -> InflowPerturbation<f64, 2> {
        InflowPerturbation {
            amplitude,
            modes,
            period: 2.0,
            origin: Vector([0.0, 1.0]),
            across: Vector([0.0, 3.0]), // need not be unit length
            width: 0.5,
            start: 1.0,
            end: 5.0,
            seed: 11,
        }
    }

    #[test]
    fn the_disturbance_has_the_stated_rms_and_window() {
        for modes in [1, 4] {
            let d = disturbance(0.3, modes);
            assert!(d.validate().is_ok());
            // Mean square over one period in time and one period (2 width) across the inlet.
            let (nt, ns) = (400, 200);
            let mut sum = 0.0;
            for a in 0..nt {
                let t = d.start + d.period * (a as f64 + 0.5) / nt as f64;
                for b in 0..ns {
                    let y = 1.0 + 2.0 * d.width * (b as f64 + 0.5) / ns as f64;
                    sum += d.factor(t, &Vector([7.0, y])).powi(2);
                }
            }
            let rms = (sum / (nt * ns) as f64).sqrt();
            assert!((rms / 0.3 - 1.0).abs() < 1e-3, "{modes} modes: rms {rms}");
        }
        let d = disturbance(0.3, 4);
        let x = Vector([0.0, 1.2]);
        assert_eq!(d.factor(0.99, &x), 0.0);
        assert_eq!(d.factor(5.0, &x), 0.0);
        assert!(d.factor(2.3, &x).abs() > 0.0);
        // Deterministic: the same seed gives the same value; another seed another.
        assert_eq!(d.factor(2.3, &x), disturbance(0.3, 4).factor(2.3, &x));
        let other = InflowPerturbation { seed: 12, ..d };
        assert_ne!(d.factor(2.3, &x), other.factor(2.3, &x));
    }

    #[test]
    fn bad_disturbances_are_named() {
        let d = disturbance(0.3, 4);
        for (bad, key) in [
            (InflowPerturbation { amplitude: -0.1, ..d }, "amplitude"),
            (
                InflowPerturbation {
                    amplitude: f64::NAN,
                    ..d
                },
                "amplitude",
            ),
            (InflowPerturbation { modes: 0, ..d }, "modes"),
            (InflowPerturbation { period: 0.0, ..d }, "period"),
            (InflowPerturbation { width: -1.0, ..d }, "width"),
            (
                InflowPerturbation {
                    across: Vector([0.0, 0.0]),
                    ..d
                },
                "across",
            ),
            (InflowPerturbation { end: 0.5, ..d }, "window"),
        ] {
            let e = bad.validate().unwrap_err();
            assert!(e.contains(key), "{e}");
        }
    }
}
