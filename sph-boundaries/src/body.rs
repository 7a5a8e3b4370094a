//! A fixed body in a uniform stream (2D): the geometry of the paper's cylinder cases.
//!
//! [`Body`] is a circle or any closed polygon; it gives wall elements (normals pointing out of
//! the fluid, into the body), containment and distance. [`BodyFlow`] fills a box around it with
//! Eulerian particles on a quadtree of Cartesian lattices: spacing `dx` near the body, doubling
//! level by level away from it (the paper's refinement, generalised), with a periodic top and
//! bottom, a velocity inlet (reflecting, or non-reflecting with
//! [`BodyFlow::inlet_relaxation`]) and a non-reflecting pressure outlet. Where the spacing changes,
//! the particle arrangement is not symmetric; the operator's geometric closure
//! (`sph_kernel::Config::closure`) restores the zero-order consistency the fluxes need.

use crate::open::OpenBoundaries;
use sph_kernel::{Domain, Kernel, Real, Vector, Walls};

/// A closed body in the plane.
#[derive(Clone, Debug, PartialEq)]
pub enum Body<T> {
    /// A circle.
    Circle {
        /// Centre.
        centre: Vector<T, 2>,
        /// Radius.
        radius: T,
    },
    /// A simple polygon, vertices counter-clockwise.
    Polygon {
        /// Vertices.
        vertices: Vec<Vector<T, 2>>,
    },
}

impl<T: Real> Body<T> {
    /// A circle of diameter `diameter` centred at `centre`.
    pub fn circle(centre: Vector<T, 2>, diameter: T) -> Self {
        Body::Circle {
            centre,
            radius: T::lit(0.5) * diameter,
        }
    }

    /// An axis-aligned square of side `side` centred at `centre`.
    pub fn square(centre: Vector<T, 2>, side: T) -> Self {
        let a = T::lit(0.5) * side;
        let v = |x: T, y: T| centre + Vector([x, y]);
        Body::Polygon {
            vertices: vec![v(-a, -a), v(a, -a), v(a, a), v(-a, a)],
        }
    }

    /// A polygon from its vertices (either orientation; stored counter-clockwise). Errors on
    /// fewer than three vertices, a vertex that is not finite, repeated vertices, edges that
    /// cross or touch (the polygon must be simple) or a zero area.
    pub fn polygon(mut vertices: Vec<Vector<T, 2>>) -> Result<Self, String> {
        if vertices.len() < 3 {
            return Err(format!("a polygon needs at least 3 vertices, got {}", vertices.len()));
        }
        for (k, v) in vertices.iter().enumerate() {
            if !v.is_finite() {
                return Err(format!("vertex {k} is not finite"));
            }
            let w = vertices[(k + 1) % vertices.len()];
            if (*v - w).norm() == T::zero() {
                return Err(format!("vertices {k} and {} coincide", (k + 1) % vertices.len()));
            }
        }
        let n = vertices.len();
        for i in 0..n {
            // Edges that share a vertex meet there; any other contact makes it non-simple.
            for j in i + 1..n {
                let adjacent = j == i + 1 || (i == 0 && j == n - 1);
                let (a, b) = (vertices[i], vertices[(i + 1) % n]);
                let (c, d) = (vertices[j], vertices[(j + 1) % n]);
                let crossing = if adjacent {
                    // Adjacent edges overlap only if they fold back along one line.
                    let (shared, p, q) = if j == i + 1 { (b, a, d) } else { (a, b, c) };
                    let (u, v) = (p - shared, q - shared);
                    cross(u, v) == T::zero() && u.dot(&v) > T::zero()
                } else {
                    segments_touch(a, b, c, d)
                };
                if crossing {
                    return Err(format!(
                        "edges {i} ({i}-{}) and {j} ({j}-{}) cross or touch: the polygon must be simple",
                        (i + 1) % n,
                        (j + 1) % n
                    ));
                }
            }
        }
        let area = signed_area(&vertices);
        if area == T::zero() {
            return Err("the polygon has zero area".into());
        }
        if area < T::zero() {
            vertices.reverse();
        }
        Ok(Body::Polygon { vertices })
    }

    /// `Ok` when a spacing `dx` leaves at least two particles across the body's frontal
    /// height, else a message that says so.
    pub fn resolved_by(&self, dx: T) -> Result<(), String> {
        if self.frontal_height() < T::lit(2.0) * dx {
            return Err(format!(
                "dx = {} is coarser than half the body ({}): no particle could resolve it",
                dx,
                self.frontal_height()
            ));
        }
        Ok(())
    }

    /// Centroid (the centre of a circle, the vertex-area centroid of a polygon).
    pub fn centre(&self) -> Vector<T, 2> {
        match self {
            Body::Circle { centre, .. } => *centre,
            Body::Polygon { vertices } => {
                let (mut cx, mut cy, mut a) = (T::zero(), T::zero(), T::zero());
                for k in 0..vertices.len() {
                    let p = vertices[k];
                    let q = vertices[(k + 1) % vertices.len()];
                    let cr = p[0] * q[1] - q[0] * p[1];
                    a += cr;
                    cx += (p[0] + q[0]) * cr;
                    cy += (p[1] + q[1]) * cr;
                }
                let s = T::one() / (T::lit(3.0) * a);
                Vector([cx * s, cy * s])
            }
        }
    }

    /// Area enclosed.
    pub fn area(&self) -> T {
        match self {
            Body::Circle { radius, .. } => T::PI() * *radius * *radius,
            Body::Polygon { vertices } => signed_area(vertices),
        }
    }

    /// Lower and upper corners of the bounding box.
    pub fn bounds(&self) -> (Vector<T, 2>, Vector<T, 2>) {
        match self {
            Body::Circle { centre, radius } => (*centre - Vector::splat(*radius), *centre + Vector::splat(*radius)),
            Body::Polygon { vertices } => {
                let mut lo = vertices[0];
                let mut hi = vertices[0];
                for v in vertices {
                    for k in 0..2 {
                        lo.0[k] = lo[k].min(v[k]);
                        hi.0[k] = hi[k].max(v[k]);
                    }
                }
                (lo, hi)
            }
        }
    }

    /// Extent across the stream (`y`): the reference length of the force coefficients.
    pub fn frontal_height(&self) -> T {
        let (lo, hi) = self.bounds();
        hi[1] - lo[1]
    }

    /// Signed distance from `p` to the boundary: positive outside, negative inside.
    pub fn signed_distance(&self, p: &Vector<T, 2>) -> T {
        match self {
            Body::Circle { centre, radius } => (*p - *centre).norm() - *radius,
            Body::Polygon { vertices } => {
                let n = vertices.len();
                let mut d2 = T::infinity();
                let mut inside = false;
                for k in 0..n {
                    let a = vertices[k];
                    let b = vertices[(k + 1) % n];
                    let ab = b - a;
                    let t = ((*p - a).dot(&ab) / ab.norm2()).max(T::zero()).min(T::one());
                    d2 = d2.min((*p - (a + ab * t)).norm2());
                    // Even-odd crossing test on a ray towards +x.
                    if (a[1] > p[1]) != (b[1] > p[1]) {
                        let xc = a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
                        if p[0] < xc {
                            inside = !inside;
                        }
                    }
                }
                if inside {
                    -d2.sqrt()
                } else {
                    d2.sqrt()
                }
            }
        }
    }

    /// Wall elements about `spacing` wide around the boundary, normals pointing into the body
    /// (out of the fluid); a circle's elements sit on the arc itself.
    pub fn walls(&self, spacing: T) -> Walls<T, 2> {
        let mut w = Walls::none();
        match self {
            Body::Circle { centre, radius } => {
                // An even count puts element centres on both stagnation points.
                let m = 2 * ((T::PI() * *radius / spacing).round().to_f64_().max(4.0) as usize);
                let dth = T::TAU() / T::from_usize(m);
                for k in 0..m {
                    let th = T::from_usize(k) * dth;
                    let e = Vector([th.cos(), th.sin()]);
                    w.push(*centre + e * *radius, -e, *radius * dth);
                }
            }
            Body::Polygon { vertices } => {
                let n = vertices.len();
                for k in 0..n {
                    let a = vertices[k];
                    let b = vertices[(k + 1) % n];
                    let t = (b - a) / (b - a).norm();
                    // Counter-clockwise: the outward normal is (t_y, -t_x); into the body is its negative.
                    let inward = Vector([-t[1], t[0]]);
                    w.extend(&crate::walls::segment(a, b, spacing, inward));
                }
            }
        }
        w
    }

    /// One body-fitted layer of a polygon: particles about `spacing` apart along the curve at
    /// distance `offset` outside the boundary, each with the volume `spacing` times its share
    /// of the curve's length. The curve is every edge moved out by `offset` and, at convex
    /// vertices, the arc of radius `offset` between them; where it comes closer than `offset`
    /// to another part of the boundary (at concave vertices, across narrow gaps) it is cut off.
    /// Arc length is counted from where the curve crosses the ray from the centroid along
    /// `+x`, and the particles sit at `(k + phase)` steps: with `phase` 0 or 1/2, a body
    /// symmetric about that axis gets a symmetric layer. Empty for a circle.
    pub fn polygon_layer(&self, offset: T, spacing: T, phase: T) -> Vec<(Vector<T, 2>, T)> {
        let Body::Polygon { vertices } = self else {
            return Vec::new();
        };
        let n = vertices.len();
        let step = spacing / T::lit(16.0);
        // Loose enough for f32 round-off in the distances; at a concave vertex it keeps at
        // most about 1e-3 spacing of the curve beyond the cut.
        let tol = T::lit(1e-3) * spacing;
        let normal = |k: usize| {
            let t = vertices[(k + 1) % n] - vertices[k];
            let t = t / t.norm();
            Vector([t[1], -t[0]])
        };
        // The curve, sampled in order round the body (counter-clockwise).
        let mut pts: Vec<Vector<T, 2>> = Vec::new();
        for k in 0..n {
            let (n_in, n_out) = (normal((k + n - 1) % n), normal(k));
            if cross(n_in, n_out) > T::zero() {
                let (a0, a1) = (n_in[1].atan2(n_in[0]), n_out[1].atan2(n_out[0]));
                let mut sweep = a1 - a0;
                if sweep < T::zero() {
                    sweep += T::TAU();
                }
                let m = (sweep * offset / step).ceil().to_f64_().max(1.0) as usize;
                for i in 0..m {
                    let a = a0 + sweep * T::from_usize(i) / T::from_usize(m);
                    pts.push(vertices[k] + Vector([a.cos(), a.sin()]) * offset);
                }
            }
            let (a, b) = (vertices[k] + n_out * offset, vertices[(k + 1) % n] + n_out * offset);
            let m = ((b - a).norm() / step).ceil().to_f64_().max(1.0) as usize;
            for i in 0..m {
                pts.push(a + (b - a) * (T::from_usize(i) / T::from_usize(m)));
            }
        }
        let kept: Vec<bool> = pts
            .iter()
            .map(|p| (self.signed_distance(p) - offset).abs() < tol)
            .collect();
        let np = pts.len();
        // Start where the curve crosses the ray y = c_y, x > c_x (the crossing farthest
        // downstream): split that interval there.
        let c = self.centre();
        let mut start: Option<(usize, T, T)> = None;
        for i in 0..np {
            let (p, q) = (pts[i], pts[(i + 1) % np]);
            let (dp, dq) = (p[1] - c[1], q[1] - c[1]);
            if kept[i] && kept[(i + 1) % np] && dp <= T::zero() && dq > T::zero() {
                let f = -dp / (dq - dp);
                let x = p[0] + (q[0] - p[0]) * f;
                if x > c[0] && start.is_none_or(|(_, _, x0)| x > x0) {
                    start = Some((i, f, x));
                }
            }
        }
        let (i0, f0) = start.map_or((0, T::zero()), |(i, f, _)| (i, f));
        // The kept pieces as segments in order from the start.
        let mut segs: Vec<(Vector<T, 2>, Vector<T, 2>)> = Vec::new();
        for k in 0..=np {
            let i = (i0 + k) % np;
            let j = (i + 1) % np;
            if !(kept[i] && kept[j]) {
                continue;
            }
            let (mut p, mut q) = (pts[i], pts[j]);
            if k == 0 {
                p = p + (q - p) * f0;
            } else if k == np {
                q = p + (q - p) * f0;
            }
            segs.push((p, q));
        }
        let lens: Vec<T> = segs.iter().map(|(p, q)| (*q - *p).norm()).collect();
        let length = lens.iter().fold(T::zero(), |acc, &l| acc + l);
        let m = (length / spacing).round().to_f64_() as usize;
        if m == 0 {
            return Vec::new();
        }
        let ds = length / T::from_usize(m);
        let mut out = Vec::with_capacity(m);
        let (mut walked, mut seg) = (T::zero(), 0);
        for k in 0..m {
            let target = (T::from_usize(k) + phase) * ds;
            while seg + 1 < segs.len() && walked + lens[seg] < target {
                walked += lens[seg];
                seg += 1;
            }
            let (p, q) = segs[seg];
            let len = lens[seg];
            let f = if len > T::zero() {
                ((target - walked) / len).min(T::one())
            } else {
                T::zero()
            };
            out.push((p + (q - p) * f, ds * spacing));
        }
        out
    }

    /// Polar angle of `p` about the centre, measured from the upstream (`-x`) axis, in
    /// `[0, 2 pi)`: 0 is the front stagnation point of a stream along `+x`.
    pub fn theta(&self, p: &Vector<T, 2>) -> T {
        let d = *p - self.centre();
        let a = d[1].atan2(-d[0]);
        if a < T::zero() {
            a + T::TAU()
        } else {
            a
        }
    }
}

/// Whether the closed segments `ab` and `cd` have a point in common.
fn segments_touch<T: Real>(a: Vector<T, 2>, b: Vector<T, 2>, c: Vector<T, 2>, d: Vector<T, 2>) -> bool {
    let orient = |p: Vector<T, 2>, q: Vector<T, 2>, r: Vector<T, 2>| {
        let v = cross(q - p, r - p);
        if v > T::zero() {
            1
        } else if v < T::zero() {
            -1
        } else {
            0
        }
    };
    // `r` on the segment `pq`, given that the three are collinear.
    let within = |p: Vector<T, 2>, q: Vector<T, 2>, r: Vector<T, 2>| {
        r[0] >= p[0].min(q[0]) && r[0] <= p[0].max(q[0]) && r[1] >= p[1].min(q[1]) && r[1] <= p[1].max(q[1])
    };
    let (o1, o2, o3, o4) = (orient(a, b, c), orient(a, b, d), orient(c, d, a), orient(c, d, b));
    // A proper crossing, or an end point of one segment on the other.
    (o1 * o2 < 0 && o3 * o4 < 0)
        || (o1 == 0 && within(a, b, c))
        || (o2 == 0 && within(a, b, d))
        || (o3 == 0 && within(c, d, a))
        || (o4 == 0 && within(c, d, b))
}

/// The z component of `u x v`.
fn cross<T: Real>(u: Vector<T, 2>, v: Vector<T, 2>) -> T {
    u[0] * v[1] - u[1] * v[0]
}

fn signed_area<T: Real>(v: &[Vector<T, 2>]) -> T {
    let mut a = T::zero();
    for k in 0..v.len() {
        a += cross(v[k], v[(k + 1) % v.len()]);
    }
    T::lit(0.5) * a
}

/// A body in a uniform stream along `+x`: fluid in `[-upstream, downstream] x [-height/2,
/// height/2]` around the body's centre at the origin (shift the body, not the box), periodic
/// in `y`.
#[derive(Clone, Debug, PartialEq)]
pub struct BodyFlow<T> {
    /// The body (its centre should be at the origin).
    pub body: Body<T>,
    /// Distance from the body centre to the inlet.
    pub upstream: T,
    /// Distance from the body centre to the outlet.
    pub downstream: T,
    /// Height of the periodic box.
    pub height: T,
    /// Finest spacing, next to the body.
    pub dx: T,
    /// Number of coarser levels, each doubling the spacing (0: uniform).
    pub levels: usize,
    /// Thickness of each level's band, in that level's spacings.
    pub band: T,
    /// Length behind the body over which the refinement bands are swept downstream.
    pub wake: T,
    /// Smoothing length over spacing (each particle's `h` follows its own spacing).
    pub h_over_dx: T,
    /// Free-stream velocity (along `+x`), imposed at the inlet.
    pub velocity: T,
    /// `None`: the inlet imposes the velocity at every instant (it reflects acoustic waves).
    /// `Some(tau)`: a [`crate::OpenKind::NonReflectingInlet`] whose far-field pressure relaxes over
    /// `tau`, so that acoustic waves leave through the inlet too.
    pub inlet_relaxation: Option<T>,
    /// Outlet pressure.
    pub outlet_pressure: T,
    /// Particles whose centre is closer to the body than this many (finest) spacings are
    /// left out. 0 keeps every lattice cell whose centre is in the fluid, so that the cells
    /// left out have, on average, the body's area.
    pub clearance: T,
    /// Body-fitted layers at `(j + 1/2) dx` from the surface, `j < layers`, with the lattice
    /// starting `layers dx` out, so that the first particles sit half a spacing from the wall
    /// as they do beside a lattice-aligned face. Around a circle they are rings with the exact
    /// annulus areas as volumes; around a polygon, the curves of [`Body::polygon_layer`]
    /// (0 for a polygon whose faces lie on lattice lines, such as the square).
    pub layers: usize,
}

/// A built body-in-stream scene: particles (active first, then inlet and outlet ghosts), the
/// body's wall elements and the open boundaries.
#[derive(Clone, Debug)]
pub struct BodyFlowSet<T, const D: usize> {
    /// Positions.
    pub x: Vec<Vector<T, D>>,
    /// Volumes.
    pub vol: Vec<T>,
    /// Smoothing lengths.
    pub h: Vec<T>,
    /// Spacing of each particle.
    pub spacing: Vec<T>,
    /// Number of active (fluid) particles.
    pub n_active: usize,
    /// Wall elements of the body.
    pub walls: Walls<T, D>,
    /// Inlet and outlet.
    pub open: OpenBoundaries<T, D>,
    /// Periodic in `y`, open in `x`.
    pub domain: Domain<T, D>,
    /// Fluid particles per refinement level (finest first).
    pub per_level: Vec<usize>,
    /// The box actually used after rounding to the coarsest spacing: `(upstream, downstream, height)`.
    pub extent: (T, T, T),
}

impl<T: Real, const D: usize> BodyFlowSet<T, D> {
    /// The same scene rounded to precision `U` (through `f64`, which is exact from `T`): a
    /// scene built in `f64` runs in `f32` with the same particles, walls and donor stencils.
    pub fn cast<U: Real>(&self) -> BodyFlowSet<U, D> {
        let s = |a: &T| U::lit(a.to_f64_());
        BodyFlowSet {
            x: self.x.iter().map(Vector::cast).collect(),
            vol: self.vol.iter().map(s).collect(),
            h: self.h.iter().map(s).collect(),
            spacing: self.spacing.iter().map(s).collect(),
            n_active: self.n_active,
            walls: self.walls.cast(),
            open: self.open.cast(),
            domain: self.domain.cast(),
            per_level: self.per_level.clone(),
            extent: (s(&self.extent.0), s(&self.extent.1), s(&self.extent.2)),
        }
    }
}

impl<T: Real> BodyFlow<T> {
    /// Checks the parameters; the message names the bad one.
    pub fn validate(&self) -> Result<(), String> {
        let pos = crate::positive::<T>;
        pos("upstream", self.upstream)?;
        pos("downstream", self.downstream)?;
        pos("height", self.height)?;
        pos("dx", self.dx)?;
        pos("band", self.band)?;
        pos("h_over_dx", self.h_over_dx)?;
        pos("velocity", self.velocity)?;
        if !(self.wake.is_finite() && self.wake >= T::zero()) {
            return Err(format!("wake = {} must be finite and not negative", self.wake));
        }
        if !(self.clearance.is_finite() && self.clearance >= T::zero() && self.clearance < T::lit(2.0)) {
            return Err(format!("clearance = {} must lie in [0, 2)", self.clearance));
        }
        if !self.outlet_pressure.is_finite() {
            return Err("outlet_pressure must be finite".into());
        }
        if self.levels > 12 {
            return Err(format!("levels = {} is more than 12", self.levels));
        }
        let (lo, hi) = self.body.bounds();
        let margin = T::lit(2.0) * self.dx;
        if lo[0] - margin < -self.upstream
            || hi[0] + margin > self.downstream
            || lo[1] - margin < -T::lit(0.5) * self.height
            || hi[1] + margin > T::lit(0.5) * self.height
        {
            return Err(format!(
                "the body (bounds x {}..{}, y {}..{}) does not fit inside the box x {}..{}, y {}..{} with two spacings to spare",
                lo[0],
                hi[0],
                lo[1],
                hi[1],
                -self.upstream,
                self.downstream,
                -T::lit(0.5) * self.height,
                T::lit(0.5) * self.height
            ));
        }
        self.body.resolved_by(self.dx)
    }

    /// Builds the particle set for kernel `K`.
    pub fn build<K: Kernel>(&self) -> Result<BodyFlowSet<T, 2>, String> {
        self.validate()?;
        let bx = crate::stream::StreamBox::new(self.upstream, self.downstream, self.height, self.dx, self.levels);
        let refined = Refinement {
            dx: self.dx,
            levels: self.levels,
            band: self.band,
            sweep: (T::zero(), self.wake),
            layers: self.layers,
            clearance: self.clearance,
        };
        let leaves = refined.leaves(&self.body, &bx);
        let ends = crate::stream::Ends {
            velocity: self.velocity,
            inlet_relaxation: self.inlet_relaxation,
            outlet_pressure: self.outlet_pressure,
            h_over_dx: self.h_over_dx,
        };
        crate::stream::assemble::<K, T, 2>(
            leaves,
            &bx,
            (self.dx, self.levels, self.h_over_dx),
            Some(&ends),
            self.body.walls(self.dx),
        )
    }
}

/// How a body's particles are laid out: a quadtree over the box refined to the finest spacing
/// `dx` within bands around the body swept along `x` over `sweep` (the band of level `l` is
/// `band` of that level's spacings thick), body-fitted layers next to it, and what is left out
/// of the fluid (the body and, without layers, `clearance` spacings around it).
pub(crate) struct Refinement<T> {
    pub dx: T,
    pub levels: usize,
    pub band: T,
    /// The body's sweep along `x`, `(from, to)` with `from <= 0 <= to`.
    pub sweep: (T, T),
    pub layers: usize,
    pub clearance: T,
}

impl<T: Real> Refinement<T> {
    /// Distance from `p` to the body swept along `x` over `self.sweep`.
    fn swept_distance(&self, body: &Body<T>, p: &Vector<T, 2>) -> T {
        let (from, to) = self.sweep;
        match body {
            Body::Circle { centre, radius } => {
                let s = (p[0] - centre[0]).max(from).min(to);
                (*p - (*centre + Vector([s, T::zero()]))).norm() - *radius
            }
            Body::Polygon { .. } => {
                let m = ((to - from) / self.dx).ceil().to_f64_().max(0.0) as usize;
                let mut d = body.signed_distance(p);
                for k in 0..=m {
                    let s = from + (to - from) * T::from_usize(k) / T::from_usize(m.max(1));
                    d = d.min(body.signed_distance(&(*p - Vector([s, T::zero()]))));
                }
                d
            }
        }
    }

    /// Outer radius of level `l`'s band (level `l` is used where the swept distance is below it).
    fn band_edge(&self, l: usize) -> T {
        // sum_{k <= l} band * dx * 2^k
        self.band * self.dx * (T::lit(2.0).powi(l as i32 + 1) - T::one())
    }

    /// The fluid leaves `(centre, level, volume)` around `body` in the box `bx`.
    pub fn leaves(&self, body: &Body<T>, bx: &crate::stream::StreamBox<T>) -> Vec<(Vector<T, 2>, usize, T)> {
        let layered = self.layers > 0;
        let keep_from = if layered {
            T::from_usize(self.layers)
        } else {
            self.clearance
        };
        // Quadtree: refine a cell while any part of it may lie within the finer level's band.
        let sqrt2 = T::lit(2.0).sqrt();
        let mut leaves = crate::stream::tree_leaves(
            bx.corner(),
            bx.cells(),
            (bx.coarse, self.dx, self.levels),
            |c, size, l| self.swept_distance(body, c) - T::lit(0.5) * sqrt2 * size < self.band_edge(l - 1),
            |c| body.signed_distance(c) >= (keep_from - T::lit(1e-9)) * self.dx,
        );
        if let (Body::Circle { centre, radius }, true) = (body, layered) {
            for j in 0..self.layers {
                let r = *radius + (T::from_usize(j) + T::lit(0.5)) * self.dx;
                let m = (T::TAU() * r / self.dx).round().to_f64_().max(3.0) as usize;
                let dth = T::TAU() / T::from_usize(m);
                // Alternate rings are staggered by half a step; both phases are symmetric
                // about the stream axis.
                let phase = if j % 2 == 0 { T::zero() } else { T::lit(0.5) };
                let ring_area = T::TAU() * r * self.dx;
                for k in 0..m {
                    let th = (T::from_usize(k) + phase) * dth;
                    leaves.push((
                        *centre + Vector([th.cos(), th.sin()]) * r,
                        0,
                        ring_area / T::from_usize(m),
                    ));
                }
            }
        }
        if let (Body::Polygon { .. }, true) = (body, layered) {
            for j in 0..self.layers {
                let offset = (T::from_usize(j) + T::lit(0.5)) * self.dx;
                let phase = if j % 2 == 0 { T::zero() } else { T::lit(0.5) };
                for (p, v) in body.polygon_layer(offset, self.dx, phase) {
                    leaves.push((p, 0, v));
                }
            }
        }
        leaves
    }
}
