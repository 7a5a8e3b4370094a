//! A plane channel between two walls with a velocity inlet and a pressure outlet: the geometry
//! of the Poiseuille case (Sjah & Vincens 2017, section 4).

use crate::lattice::cartesian;
use crate::open::{OpenBoundaries, OpenKind, OpenZone};
use crate::walls::segment;
use sph_kernel::{Domain, Kernel, Real, Vector, Walls};

/// Channel parameters: fluid in `[0, length] x [0, height]`, walls at `y = 0` and `y = height`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Channel<T> {
    /// Length between inlet and outlet.
    pub length: T,
    /// Height between the walls.
    pub height: T,
    /// Particles across the height.
    pub resolution: usize,
    /// Smoothing length over spacing.
    pub h_over_dx: T,
    /// Mean inlet velocity (imposed uniformly across the inlet).
    pub inlet_velocity: T,
    /// Outlet pressure.
    pub outlet_pressure: T,
    /// When set, the inlet imposes the mass flux `rho0 * inlet_velocity` at this reference
    /// density instead of the velocity itself.
    pub inlet_rho0: Option<T>,
}

/// A built channel or pipe ([`crate::Pipe`]): particles (active first, then the inlet and
/// outlet ghosts), walls and the open boundaries.
#[derive(Clone, Debug)]
pub struct ChannelSet<T, const D: usize> {
    /// Positions.
    pub x: Vec<Vector<T, D>>,
    /// Volumes.
    pub vol: Vec<T>,
    /// Smoothing lengths.
    pub h: Vec<T>,
    /// Number of active (fluid) particles.
    pub n_active: usize,
    /// Wall elements (extending through the ghost buffers).
    pub walls: Walls<T, D>,
    /// Inlet and outlet.
    pub open: OpenBoundaries<T, D>,
    /// The box (open, except a periodic pipe's, which is periodic along x).
    pub domain: Domain<T, D>,
    /// Spacing (across the pipe for a [`crate::Pipe`]; see [`crate::Pipe::axial_spacing`]).
    pub dx: T,
}

impl<T: Real> Channel<T> {
    /// Checks the parameters; the message names the bad one.
    pub fn validate(&self) -> Result<(), String> {
        let pos = crate::positive::<T>;
        pos("length", self.length)?;
        pos("height", self.height)?;
        pos("h_over_dx", self.h_over_dx)?;
        pos("inlet_velocity", self.inlet_velocity)?;
        if self.resolution < 4 {
            return Err(format!(
                "resolution = {} must be at least 4 particles across the height",
                self.resolution
            ));
        }
        if !self.outlet_pressure.is_finite() {
            return Err("outlet_pressure must be finite".into());
        }
        let dx = self.height / T::from_usize(self.resolution);
        if self.length < T::lit(4.0) * self.h_over_dx * dx {
            return Err(format!("length = {} is shorter than two kernel supports", self.length));
        }
        Ok(())
    }

    /// Builds the particle set for kernel `K`.
    pub fn build<K: Kernel>(&self) -> Result<ChannelSet<T, 2>, String> {
        self.validate()?;
        let dx = self.height / T::from_usize(self.resolution);
        let h = self.h_over_dx * dx;
        let layers = (K::radius(h) / dx).ceil().to_f64_() as usize;
        let nx = (self.length / dx).round().to_f64_() as usize;
        let ny = self.resolution;
        // Column by column (y fastest): neighbours then sit within a few columns of each other
        // in memory, which keeps the pair loops in cache.
        let mut fluid = cartesian(Vector([T::zero(), T::zero()]), [ny, nx], dx);
        for x in &mut fluid {
            x.0.swap(0, 1);
        }
        let inlet = cartesian(Vector([-T::from_usize(layers) * dx, T::zero()]), [layers, ny], dx);
        let outlet = cartesian(Vector([T::from_usize(nx) * dx, T::zero()]), [layers, ny], dx);
        let n_active = fluid.len();
        let mut x = fluid;
        let inlet_ids: Vec<usize> = (x.len()..x.len() + inlet.len()).collect();
        x.extend(inlet);
        let outlet_ids: Vec<usize> = (x.len()..x.len() + outlet.len()).collect();
        x.extend(outlet);
        let n = x.len();
        let hv = vec![h; n];
        let length = T::from_usize(nx) * dx;
        let x0 = -T::from_usize(layers) * dx;
        let x1 = length + T::from_usize(layers) * dx;
        let mut walls = segment(
            Vector([x0, T::zero()]),
            Vector([x1, T::zero()]),
            dx,
            Vector([T::zero(), -T::one()]),
        );
        walls.extend(&segment(
            Vector([x0, self.height]),
            Vector([x1, self.height]),
            dx,
            Vector([T::zero(), T::one()]),
        ));
        let u_in = Vector([self.inlet_velocity, T::zero()]);
        let inlet_kind = match self.inlet_rho0 {
            Some(rho0) => OpenKind::MassFluxInlet { velocity: u_in, rho0 },
            None => OpenKind::VelocityInlet { velocity: u_in },
        };
        let zin = OpenZone::new::<K>(
            inlet_kind,
            Vector([T::zero(), T::zero()]),
            Vector([-T::one(), T::zero()]),
            inlet_ids,
            &x,
            &hv,
            n_active,
        )?;
        let zout = OpenZone::new::<K>(
            OpenKind::PressureOutlet {
                pressure: self.outlet_pressure,
                reference_velocity: u_in,
            },
            Vector([length, T::zero()]),
            Vector([T::one(), T::zero()]),
            outlet_ids,
            &x,
            &hv,
            n_active,
        )?;
        let pad = T::from_usize(layers + 1) * dx;
        let domain = Domain::open(Vector([x0 - pad, -pad]), Vector([x1 + pad, self.height + pad]));
        Ok(ChannelSet {
            vol: vec![dx * dx; n],
            h: hv,
            n_active,
            walls,
            open: OpenBoundaries { zones: vec![zin, zout] },
            domain,
            dx,
            x,
        })
    }
}
