//! Particle storage as a structure of arrays: the evolved state, the primitive variables, and
//! wall boundary elements.

use crate::{Matrix, Real, Vector};
use alloc::vec;
use alloc::vec::Vec;

/// The evolved state of the particles (one array per field).
///
/// `mass = w rho` and `mom = w rho v` are the conserved variables of SPH-ALE; `x` and `vol` (the
/// weight `w`) only change in a moving frame. `body` holds the coordinates of the free rigid
/// bodies ([`crate::bodies`]), `erosion` how far each erodible wall element has receded and
/// `soil` the eroded soil each particle carries ([`crate::erosion`]), all integrated with the
/// particles in the same steps; each is empty without them.
#[derive(Clone, Debug, PartialEq)]
pub struct State<T, const D: usize> {
    /// Positions.
    pub x: Vec<Vector<T, D>>,
    /// Volumes (weights `w_i`).
    pub vol: Vec<T>,
    /// Masses `w_i rho_i`.
    pub mass: Vec<T>,
    /// Momenta `w_i rho_i v_i`.
    pub mom: Vec<Vector<T, D>>,
    /// Coordinates of the free rigid bodies, [`crate::bodies::dof`] values per body.
    pub body: Vec<T>,
    /// How far each erodible wall element has receded along its normal, in the order of the
    /// operator's erodible sets, then the soil mass each has given the fluid, then the soil
    /// carried out through open boundaries.
    pub erosion: Vec<T>,
    /// The eroded soil's mass in suspension in each particle (empty without erodible walls).
    pub soil: Vec<T>,
}

impl<T: Real, const D: usize> State<T, D> {
    /// A state of `n` particles, all fields zero.
    pub fn zeros(n: usize) -> Self {
        State {
            x: vec![Vector::zero(); n],
            vol: vec![T::zero(); n],
            mass: vec![T::zero(); n],
            mom: vec![Vector::zero(); n],
            body: Vec::new(),
            erosion: Vec::new(),
            soil: Vec::new(),
        }
    }
    /// Builds the state from positions, volumes, densities and velocities.
    pub fn from_primitive(x: Vec<Vector<T, D>>, vol: Vec<T>, rho: &[T], v: &[Vector<T, D>]) -> Self {
        let n = x.len();
        assert!(vol.len() == n && rho.len() == n && v.len() == n, "field lengths differ");
        let mass: Vec<T> = (0..n).map(|i| vol[i] * rho[i]).collect();
        let mom = (0..n).map(|i| v[i] * mass[i]).collect();
        State {
            x,
            vol,
            mass,
            mom,
            body: Vec::new(),
            erosion: Vec::new(),
            soil: Vec::new(),
        }
    }
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.x.len()
    }
    /// True when there are no particles.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }
    /// Density of particle `i`.
    #[inline]
    pub fn rho(&self, i: usize) -> T {
        self.mass[i] / self.vol[i]
    }
    /// Velocity of particle `i`.
    #[inline]
    pub fn vel(&self, i: usize) -> Vector<T, D> {
        self.mom[i] / self.mass[i]
    }
    /// Sets every field to zero, keeping the length.
    pub fn set_zero(&mut self) {
        self.x.fill(Vector::zero());
        self.vol.fill(T::zero());
        self.mass.fill(T::zero());
        self.mom.fill(Vector::zero());
        self.body.fill(T::zero());
        self.erosion.fill(T::zero());
        self.soil.fill(T::zero());
    }
    /// `self += a * o`, field by field. Positions are skipped when `moving` is false.
    pub fn axpy(&mut self, a: T, o: &Self, moving: bool) {
        if moving {
            for (x, y) in self.x.iter_mut().zip(&o.x) {
                *x += *y * a;
            }
            for (x, y) in self.vol.iter_mut().zip(&o.vol) {
                *x += *y * a;
            }
        }
        for (x, y) in self.mass.iter_mut().zip(&o.mass) {
            *x += *y * a;
        }
        for (x, y) in self.mom.iter_mut().zip(&o.mom) {
            *x += *y * a;
        }
        for (x, y) in self.extras_mut().zip(o.extras()) {
            *x += *y * a;
        }
    }
    /// `self = a * self + b * o`, field by field. Positions are skipped when `moving` is false.
    pub fn lincomb(&mut self, a: T, b: T, o: &Self, moving: bool) {
        if moving {
            for (x, y) in self.x.iter_mut().zip(&o.x) {
                *x = *x * a + *y * b;
            }
            for (x, y) in self.vol.iter_mut().zip(&o.vol) {
                *x = *x * a + *y * b;
            }
        }
        for (x, y) in self.mass.iter_mut().zip(&o.mass) {
            *x = *x * a + *y * b;
        }
        for (x, y) in self.mom.iter_mut().zip(&o.mom) {
            *x = *x * a + *y * b;
        }
        for (x, y) in self.extras_mut().zip(o.extras()) {
            *x = *x * a + *y * b;
        }
    }
    /// The scalars beside the particles' own fields: body coordinates, erosion depths, soil.
    fn extras(&self) -> impl Iterator<Item = &T> {
        self.body.iter().chain(&self.erosion).chain(&self.soil)
    }
    /// [`State::extras`], to change.
    fn extras_mut(&mut self) -> impl Iterator<Item = &mut T> {
        self.body
            .iter_mut()
            .chain(self.erosion.iter_mut())
            .chain(self.soil.iter_mut())
    }
    /// Total mass.
    pub fn total_mass(&self) -> T {
        self.mass.iter().copied().sum()
    }
    /// Total momentum.
    pub fn total_momentum(&self) -> Vector<T, D> {
        self.mom.iter().fold(Vector::zero(), |s, m| s + *m)
    }
    /// Total kinetic energy `sum m |v|^2 / 2`.
    pub fn kinetic_energy(&self) -> T {
        (0..self.len())
            .map(|i| T::lit(0.5) * self.mom[i].norm2() / self.mass[i])
            .sum()
    }
}

/// Primitive variables and gradients, recomputed at every right-hand-side evaluation.
#[derive(Clone, Debug, Default)]
pub struct Primitives<T, const D: usize> {
    /// Density.
    pub rho: Vec<T>,
    /// Velocity.
    pub v: Vec<Vector<T, D>>,
    /// Pressure.
    pub p: Vec<T>,
    /// Sound speed.
    pub c: Vec<T>,
    /// Density gradient (filled when reconstruction or the viscous model needs it).
    pub grad_rho: Vec<Vector<T, D>>,
    /// Velocity gradient, `grad_v[i][a][b] = d v_a / d x_b`.
    pub grad_v: Vec<Matrix<T, D>>,
}

impl<T: Real, const D: usize> Primitives<T, D> {
    /// Storage for `n` particles.
    pub fn with_len(n: usize) -> Self {
        Primitives {
            rho: vec![T::zero(); n],
            v: vec![Vector::zero(); n],
            p: vec![T::zero(); n],
            c: vec![T::zero(); n],
            grad_rho: vec![Vector::zero(); n],
            grad_v: vec![Matrix::zero(); n],
        }
    }
}

/// Wall boundary elements: points on the wall with an outward normal (out of the fluid, into
/// the solid), an area (a length in 2D) and a wall velocity.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Walls<T, const D: usize> {
    /// Element centres.
    pub x: Vec<Vector<T, D>>,
    /// Unit normals pointing out of the fluid.
    pub normal: Vec<Vector<T, D>>,
    /// Element areas `s_k`.
    pub area: Vec<T>,
    /// Wall velocities (no-slip value).
    pub velocity: Vec<Vector<T, D>>,
}

impl<T: Real, const D: usize> Walls<T, D> {
    /// No walls.
    pub fn none() -> Self {
        Walls {
            x: Vec::new(),
            normal: Vec::new(),
            area: Vec::new(),
            velocity: Vec::new(),
        }
    }
    /// Number of elements.
    pub fn len(&self) -> usize {
        self.x.len()
    }
    /// True when there are no elements.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }
    /// The velocity of element `k`'s face: the normal part of its velocity, since a face
    /// sliding along itself (a cavity's lid) stays in place.
    #[inline(always)]
    pub fn face_velocity(&self, k: usize) -> Vector<T, D> {
        let n = self.normal[k];
        n * self.velocity[k].dot(&n)
    }
    /// Appends one element at rest.
    pub fn push(&mut self, x: Vector<T, D>, normal: Vector<T, D>, area: T) {
        self.x.push(x);
        self.normal.push(normal);
        self.area.push(area);
        self.velocity.push(Vector::zero());
    }
    /// Appends all elements of `o`.
    pub fn extend(&mut self, o: &Self) {
        self.x.extend_from_slice(&o.x);
        self.normal.extend_from_slice(&o.normal);
        self.area.extend_from_slice(&o.area);
        self.velocity.extend_from_slice(&o.velocity);
    }
    /// The same elements rounded to precision `U` (through `f64`, which is exact from `T`).
    pub fn cast<U: Real>(&self) -> Walls<U, D> {
        let v = |a: &Vector<T, D>| a.cast::<U>();
        Walls {
            x: self.x.iter().map(v).collect(),
            normal: self.normal.iter().map(v).collect(),
            area: self.area.iter().map(|a| U::lit(a.to_f64_())).collect(),
            velocity: self.velocity.iter().map(v).collect(),
        }
    }
}
