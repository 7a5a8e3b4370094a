//! A circular pipe in 3D along x: a body-fitted particle set in rings, wall elements on the
//! cylinder, and either inlet/outlet ghost buffers or a periodic axis.

use crate::channel::ChannelSet;
use crate::open::{OpenBoundaries, OpenKind, OpenZone};
use sph_kernel::{Domain, Kernel, Real, Vector, Walls};

/// Pipe parameters: fluid in the cylinder `0 <= x <= length`, `y^2 + z^2 < (diameter/2)^2`,
/// the wall at `r = diameter/2`.
///
/// The cross-section is body-fitted: `resolution / 2` rings of width `dx = diameter /
/// resolution`, ring `k` at radius `(k + 1/2) dx` holding `m_k = max(3, round(2 pi (k + 1/2)))`
/// particles, each of cross-section area `pi (2k + 1) dx^2 / m_k` (the ring's exact area shared
/// out), so the areas sum to `pi R^2` exactly. An odd resolution puts one particle on the axis,
/// owning the disk of radius `dx/2`, and rings `k = 1..=(resolution - 1)/2` at radius `k dx`
/// with `round(2 pi k)` particles over the annulus `(k -+ 1/2) dx`. Axially there are
/// `nx = round(length/dx)` slices of the same cross-section, spaced `length / nx` (within
/// `dx/(2 nx)` of `dx`), so the volumes sum to `pi R^2 length` exactly.
///
/// ```
/// use sph_boundaries::Pipe;
/// use sph_kernel::{Kernel, WendlandC4};
/// let pipe = Pipe::<f64> {
///     length: 1.0,
///     diameter: 0.2,
///     resolution: 10,
///     h_over_dx: 1.5,
///     inlet_velocity: 0.01,
///     outlet_pressure: 0.0,
///     inlet_rho0: Some(1000.0), // impose the mass flux rho0 U
///     periodic: false,
/// };
/// let set = pipe.build::<WendlandC4>().unwrap();
/// // 50 slices of 3 + 9 + 16 + 22 + 28 = 78 particles, then the ghosts.
/// assert_eq!(pipe.per_slice(), 78);
/// assert_eq!(set.n_active, 50 * 78);
/// let layers = (WendlandC4::radius(1.5 * set.dx) / pipe.axial_spacing()).ceil() as usize;
/// assert_eq!(set.x.len(), set.n_active + 2 * layers * 78);
/// assert_eq!(set.open.zones.len(), 2);
/// let volume: f64 = set.vol[..set.n_active].iter().sum();
/// assert!((volume / (std::f64::consts::PI * 0.01) - 1.0).abs() < 1e-12);
///
/// // The same pipe periodic along x, for a body-forced run: no ghosts, no open boundaries.
/// let set = Pipe { periodic: true, ..pipe }.build::<WendlandC4>().unwrap();
/// assert_eq!(set.x.len(), set.n_active);
/// assert_eq!(set.domain.periodic, [true, false, false]);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pipe<T> {
    /// Fluid length along x between the inlet plane `x = 0` and the outlet plane
    /// `x = length` (the period when `periodic`).
    pub length: T,
    /// Inner diameter.
    pub diameter: T,
    /// Particles across the diameter (`dx = diameter / resolution`), at least 6.
    pub resolution: usize,
    /// Smoothing length over spacing.
    pub h_over_dx: T,
    /// Mean inlet velocity along +x (imposed uniformly across the inlet; ignored when
    /// `periodic`).
    pub inlet_velocity: T,
    /// Outlet pressure (ignored when `periodic`).
    pub outlet_pressure: T,
    /// When set, the inlet imposes the mass flux `rho0 * inlet_velocity` at this reference
    /// density instead of the velocity itself.
    pub inlet_rho0: Option<T>,
    /// Periodic along x with period `length`: no inlet, outlet or ghosts (body-forced runs).
    pub periodic: bool,
}

/// `x >= bound` up to round-off, so that a length of exactly two supports passes.
fn at_least<T: Real>(x: T, bound: T) -> bool {
    x >= bound * (T::one() - T::epsilon() * T::lit(64.0))
}

impl<T: Real> Pipe<T> {
    /// Cross-section spacing `diameter / resolution` (the `dx` of the built set).
    pub fn dx(&self) -> T {
        self.diameter / T::from_usize(self.resolution)
    }

    /// Number of axial slices of fluid, `round(length / dx)` (at least 1).
    pub fn slices(&self) -> usize {
        ((self.length / self.dx()).round().to_f64_() as usize).max(1)
    }

    /// Axial spacing `length / slices()`.
    pub fn axial_spacing(&self) -> T {
        self.length / T::from_usize(self.slices())
    }

    /// Particles in one cross-section slice.
    pub fn per_slice(&self) -> usize {
        rings::<T>(self.resolution).iter().map(|r| r.count).sum()
    }

    /// Checks the parameters; the message names the bad one.
    pub fn validate(&self) -> Result<(), String> {
        let pos = crate::positive::<T>;
        pos("length", self.length)?;
        pos("diameter", self.diameter)?;
        pos("h_over_dx", self.h_over_dx)?;
        if self.resolution < 6 {
            return Err(format!(
                "resolution = {}: a pipe with fewer than 6 particles across its diameter is not \
                 resolved (at least 3 rings of kernel support are needed)",
                self.resolution
            ));
        }
        if self.periodic {
            if !self.inlet_velocity.is_finite() {
                return Err("inlet_velocity must be finite".into());
            }
        } else {
            pos("inlet_velocity", self.inlet_velocity)?;
        }
        if !self.outlet_pressure.is_finite() {
            return Err("outlet_pressure must be finite".into());
        }
        if let Some(rho0) = self.inlet_rho0 {
            pos("inlet_rho0", rho0)?;
        }
        // Two supports of the library's kernels (support 2h); `build` checks its kernel's.
        self.check_length(T::lit(2.0) * self.h_over_dx * self.dx())
    }

    /// The length must be at least two kernel supports of radius `rc`: for the ghost buffers
    /// and their donors, and, when periodic, because pairs take the minimum image: with a
    /// period below `2 rc` a particle would see two images of one neighbour (or its own) and
    /// the search keeps only the nearer.
    fn check_length(&self, rc: T) -> Result<(), String> {
        let bound = T::lit(2.0) * rc;
        if at_least(self.length, bound) {
            return Ok(());
        }
        let why = if self.periodic {
            "a periodic pipe's period must hold two supports, or a particle meets two images of one neighbour"
        } else {
            "the inlet and outlet buffers need two supports of fluid between them"
        };
        Err(format!(
            "length = {} is shorter than two kernel supports ({bound}): {why}",
            self.length
        ))
    }

    /// Builds the particle set for kernel `K`: active particles slice by slice (each slice's
    /// particles contiguous, ring by ring from the axis), then the inlet ghosts, then the
    /// outlet ghosts; the walls run through the ghost buffers. When `periodic`, there are no
    /// ghosts and `domain` is periodic along x only.
    pub fn build<K: Kernel>(&self) -> Result<ChannelSet<T, 3>, String> {
        self.validate()?;
        let dx = self.dx();
        let h = self.h_over_dx * dx;
        let rc = K::radius(h);
        self.check_length(rc)?;
        let radius = T::lit(0.5) * self.diameter;
        let nx = self.slices();
        let ax = self.axial_spacing();
        let section = cross_section(self.resolution, dx);
        let layers = if self.periodic {
            0
        } else {
            (rc / ax).ceil().to_f64_() as usize
        };
        let slice_x = |i: isize| (T::lit(i as f64) + T::lit(0.5)) * ax;
        let mut x = Vec::with_capacity((nx + 2 * layers) * section.len());
        let mut vol = Vec::with_capacity(x.capacity());
        let mut push_slices = |range: core::ops::Range<isize>, x: &mut Vec<Vector<T, 3>>| {
            for i in range {
                let xi = slice_x(i);
                for &(y, z, a) in &section {
                    x.push(Vector([xi, y, z]));
                    vol.push(a * ax);
                }
            }
        };
        push_slices(0..nx as isize, &mut x);
        let n_active = x.len();
        let (nx_i, layers_i) = (nx as isize, layers as isize);
        push_slices(-layers_i..0, &mut x);
        let n_inlet = x.len();
        push_slices(nx_i..nx_i + layers_i, &mut x);
        let n = x.len();
        let hv = vec![h; n];
        // Wall elements: one ring per slice, through the ghost buffers, at the midpoints of
        // equal arcs; the areas are the true surface `2 pi R ax` per slice.
        let m_w = ((T::lit(2.0) * T::PI() * radius / dx).round().to_f64_() as usize).max(3);
        let dtheta = T::lit(2.0) * T::PI() / T::from_usize(m_w);
        let area = dtheta * radius * ax;
        let mut walls = Walls::none();
        for i in -layers_i..nx_i + layers_i {
            let xi = slice_x(i);
            for j in 0..m_w {
                let theta = (T::from_usize(j) + T::lit(0.5)) * dtheta;
                let (s, c) = theta.sin_cos();
                walls.push(Vector([xi, radius * c, radius * s]), Vector([T::zero(), c, s]), area);
            }
        }
        let pad = T::from_usize(layers + 1) * dx.max(ax);
        let (open, domain) = if self.periodic {
            let mut domain = Domain::open(
                Vector([T::zero(), -radius - pad, -radius - pad]),
                Vector([self.length, radius + pad, radius + pad]),
            );
            domain.periodic = [true, false, false];
            (OpenBoundaries { zones: Vec::new() }, domain)
        } else {
            let u_in = Vector([self.inlet_velocity, T::zero(), T::zero()]);
            let inlet_kind = match self.inlet_rho0 {
                Some(rho0) => OpenKind::MassFluxInlet { velocity: u_in, rho0 },
                None => OpenKind::VelocityInlet { velocity: u_in },
            };
            let zin = OpenZone::new::<K>(
                inlet_kind,
                Vector::zero(),
                Vector([-T::one(), T::zero(), T::zero()]),
                (n_active..n_inlet).collect(),
                &x,
                &hv,
                n_active,
            )?;
            let zout = OpenZone::new::<K>(
                OpenKind::PressureOutlet {
                    pressure: self.outlet_pressure,
                    reference_velocity: u_in,
                },
                Vector([self.length, T::zero(), T::zero()]),
                Vector([T::one(), T::zero(), T::zero()]),
                (n_inlet..n).collect(),
                &x,
                &hv,
                n_active,
            )?;
            let x0 = -T::from_usize(layers) * ax;
            let x1 = self.length + T::from_usize(layers) * ax;
            let domain = Domain::open(
                Vector([x0 - pad, -radius - pad, -radius - pad]),
                Vector([x1 + pad, radius + pad, radius + pad]),
            );
            (OpenBoundaries { zones: vec![zin, zout] }, domain)
        };
        Ok(ChannelSet {
            x,
            vol,
            h: hv,
            n_active,
            walls,
            open,
            domain,
            dx,
        })
    }
}

/// One ring of the cross-section: inner and outer radius (in units of `dx`), its particle
/// count and the angular offset of its first particle (in units of its angular step).
#[derive(Clone, Copy, Debug)]
struct Ring<T> {
    inner: T,
    outer: T,
    count: usize,
    offset: T,
}

/// The rings of a cross-section `resolution` spacings across (see [`Pipe`]).
fn rings<T: Real>(resolution: usize) -> Vec<Ring<T>> {
    let half = T::lit(0.5);
    // Successive rings are turned by the golden fraction of their angular step. Without it,
    // counts in near-integer ratios (3 and 9 on the first two rings) put one ring's particles
    // on radial spokes through the next one's, a directional structure the closure and the
    // renormalisation then have to undo; the golden fraction never repeats, and it is
    // deterministic.
    let golden = (T::lit(5.0).sqrt() - T::one()) * half;
    let offset = |k: usize| {
        let t = golden * T::from_usize(k);
        t - t.floor()
    };
    let mut out = Vec::new();
    let odd = resolution % 2 == 1;
    if odd {
        out.push(Ring {
            inner: T::zero(),
            outer: half,
            count: 1,
            offset: T::zero(),
        });
    }
    let first = if odd { half } else { T::zero() };
    for k in 0..resolution / 2 {
        let inner = first + T::from_usize(k);
        let outer = inner + T::one();
        let mid = half * (inner + outer);
        let count = ((T::lit(2.0) * T::PI() * mid).round().to_f64_() as usize).max(3);
        out.push(Ring {
            inner,
            outer,
            count,
            offset: offset(k),
        });
    }
    out
}

/// `(y, z, area)` of each particle of a cross-section of `resolution` spacings `dx` across, ring
/// by ring from the axis; the areas sum to `pi (resolution dx / 2)^2`.
fn cross_section<T: Real>(resolution: usize, dx: T) -> Vec<(T, T, T)> {
    let two_pi = T::lit(2.0) * T::PI();
    let mut out = Vec::new();
    for ring in rings::<T>(resolution) {
        let m = T::from_usize(ring.count);
        let area = T::PI() * (ring.outer * ring.outer - ring.inner * ring.inner) * dx * dx / m;
        if ring.count == 1 {
            out.push((T::zero(), T::zero(), area));
            continue;
        }
        let r = T::lit(0.5) * (ring.inner + ring.outer) * dx;
        for j in 0..ring.count {
            let theta = (T::from_usize(j) + T::lit(0.5) + ring.offset) * two_pi / m;
            let (s, c) = theta.sin_cos();
            out.push((r * c, r * s, area));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::PI;
    use sph_kernel::WendlandC4;

    fn pipe(resolution: usize, periodic: bool) -> Pipe<f64> {
        Pipe {
            length: 0.37,
            diameter: 0.1,
            resolution,
            h_over_dx: 1.5,
            inlet_velocity: 0.02,
            outlet_pressure: 0.0,
            inlet_rho0: None,
            periodic,
        }
    }

    #[test]
    fn volumes_sum_to_the_pipe_volume_and_particles_lie_inside() {
        for res in [6, 7, 10, 13, 16] {
            for periodic in [false, true] {
                let p = pipe(res, periodic);
                let s = p.build::<WendlandC4>().unwrap();
                let r = 0.05;
                let vol: f64 = s.vol[..s.n_active].iter().sum();
                let exact = PI * r * r * p.length;
                assert!((vol - exact).abs() < 1e-12 * exact, "{res}: {vol} vs {exact}");
                assert!(s.vol.iter().all(|&v| v > 0.0));
                for x in &s.x {
                    assert!(x[1].hypot(x[2]) < r, "{res}: {x:?} outside");
                    assert!(x[0] > -p.length && x[0] < 2.0 * p.length);
                }
                for x in &s.x[..s.n_active] {
                    assert!(x[0] > 0.0 && x[0] < p.length);
                }
                // Slice by slice: each slice's particles contiguous.
                let m = p.per_slice();
                assert_eq!(s.n_active, m * p.slices());
                for (c, chunk) in s.x.chunks(m).enumerate() {
                    assert!(chunk.iter().all(|x| x[0] == chunk[0][0]), "slice {c} mixed");
                }
            }
        }
    }

    #[test]
    fn walls_cover_the_cylinder_with_unit_radial_normals() {
        for periodic in [false, true] {
            let p = pipe(10, periodic);
            let s = p.build::<WendlandC4>().unwrap();
            let r = 0.05;
            let layers = if periodic {
                0
            } else {
                (WendlandC4::radius(1.5 * s.dx) / p.axial_spacing()).ceil() as usize
            };
            let total_length = (p.slices() + 2 * layers) as f64 * p.axial_spacing();
            let area: f64 = s.walls.area.iter().sum();
            let exact = 2.0 * PI * r * total_length;
            assert!((area - exact).abs() < 1e-12 * exact, "{area} vs {exact}");
            for k in 0..s.walls.len() {
                let (x, n) = (s.walls.x[k], s.walls.normal[k]);
                assert!((x[1].hypot(x[2]) - r).abs() < 1e-15);
                assert!((n.norm() - 1.0).abs() < 1e-15);
                assert_eq!(n[0], 0.0);
                assert!((n[1] - x[1] / r).abs() < 1e-14 && (n[2] - x[2] / r).abs() < 1e-14);
            }
        }
    }

    #[test]
    fn ghosts_are_one_support_of_slices_at_each_end() {
        let p = pipe(12, false);
        let s = p.build::<WendlandC4>().unwrap();
        let layers = (WendlandC4::radius(1.5 * s.dx) / p.axial_spacing()).ceil() as usize;
        assert_eq!(s.x.len() - s.n_active, 2 * layers * p.per_slice());
        assert_eq!(s.open.zones.len(), 2);
        for z in &s.open.zones {
            assert_eq!(z.ghosts.len(), layers * p.per_slice());
        }
        assert!(s.x[s.n_active..].iter().all(|x| x[0] < 0.0 || x[0] > p.length));
        let periodic = pipe(12, true).build::<WendlandC4>().unwrap();
        assert_eq!(periodic.x.len(), periodic.n_active);
        assert!(periodic.open.zones.is_empty());
        assert_eq!(periodic.domain.periodic, [true, false, false]);
        assert_eq!(periodic.domain.hi[0] - periodic.domain.lo[0], p.length);
    }

    #[test]
    fn bad_inputs_name_the_field() {
        let ok = pipe(10, false);
        let cases: [(Pipe<f64>, &str); 8] = [
            (Pipe { resolution: 5, ..ok }, "fewer than 6 particles across"),
            (Pipe { length: -1.0, ..ok }, "length"),
            (
                Pipe {
                    diameter: f64::NAN,
                    ..ok
                },
                "diameter",
            ),
            (Pipe { h_over_dx: 0.0, ..ok }, "h_over_dx"),
            (
                Pipe {
                    inlet_velocity: 0.0,
                    ..ok
                },
                "inlet_velocity",
            ),
            (
                Pipe {
                    outlet_pressure: f64::INFINITY,
                    ..ok
                },
                "outlet_pressure",
            ),
            (
                Pipe {
                    inlet_rho0: Some(-1.0),
                    ..ok
                },
                "inlet_rho0",
            ),
            (Pipe { length: 0.05, ..ok }, "two kernel supports"),
        ];
        for (p, word) in cases {
            let e = p.build::<WendlandC4>().unwrap_err();
            assert!(e.contains(word), "{e:?} should name {word}");
        }
        // Periodic: no inflow needed, but the period must hold two supports (4 h = 6 dx here).
        let per = Pipe {
            inlet_velocity: 0.0,
            ..pipe(10, true)
        };
        assert!(per.build::<WendlandC4>().is_ok());
        let e = Pipe { length: 0.055, ..per }.build::<WendlandC4>().unwrap_err();
        assert!(e.contains("length") && e.contains("periodic"), "{e}");
        assert!(Pipe { length: 0.06, ..per }.build::<WendlandC4>().is_ok());
    }
}
