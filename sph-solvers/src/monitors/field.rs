//! Particle fields seen on points and lattices: the value of a particle field at any point by
//! a first-order moving-least-squares fit ([`mls`], and [`Sampler`] for many points), the
//! stream function of a 2D velocity sampled on a cell-centred lattice ([`stream_function`]) and
//! its extremum, the centre of a vortex ([`vortex`]), and the SPH vorticity of the particles
//! ([`vorticity`] in 2D, the vector [`curl`] in 2D and 3D).

use sph_kernel::{CellList, Domain, Kernel, State};

/// The value at `p` of the field `f` carried by particles at `x` with volumes `vol`, by a
/// first-order moving-least-squares fit with kernel `K` of smoothing length `h`: the weighted
/// least-squares plane `a + b . (x_j - p)` through the neighbours (weights `V_j W(|x_j - p|, h)`)
/// is evaluated at `p` (Liu & Liu 2003, ch. 6; the linear correction of Bonet & Lok 1999).
/// It reproduces linear fields exactly, so a wall-bounded profile is not flattened next to the
/// wall as by the Shepard average `sum V_j W f_j / sum V_j W`, which it falls back to where
/// the moment matrix is singular (fewer than three neighbours in general position).
pub fn mls<K: Kernel>(p: [f64; 2], x: &[[f64; 2]], vol: &[f64], f: &[f64], h: f64) -> Option<f64> {
    mls_over::<K>(p, 0..x.len(), x, vol, f, h)
}

/// [`mls`] over the candidate particles `near` only (those outside the support are skipped).
fn mls_over<K: Kernel>(
    p: [f64; 2],
    near: impl Iterator<Item = usize>,
    x: &[[f64; 2]],
    vol: &[f64],
    f: &[f64],
    h: f64,
) -> Option<f64> {
    let radius = K::radius(h);
    let (mut m, mut r) = ([[0.0f64; 3]; 3], [0.0f64; 3]);
    for j in near {
        let d = [x[j][0] - p[0], x[j][1] - p[1]];
        let dist = (d[0] * d[0] + d[1] * d[1]).sqrt();
        if dist >= radius {
            continue;
        }
        let w = vol[j] * K::w::<f64, 2>(dist, h);
        let q = [1.0, d[0] / h, d[1] / h];
        for a in 0..3 {
            r[a] += w * q[a] * f[j];
            for b in 0..3 {
                m[a][b] += w * q[a] * q[b];
            }
        }
    }
    if m[0][0] <= 0.0 {
        return None;
    }
    let shepard = r[0] / m[0][0];
    // Cramer's rule on the 3 x 3 moments, refused when nearly singular relative to m00^3.
    let det3 = |m: &[[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let det = det3(&m);
    if det.abs() <= 1e-10 * m[0][0].powi(3) {
        return Some(shepard);
    }
    let mut m0 = m;
    for a in 0..3 {
        m0[a][0] = r[a];
    }
    Some(det3(&m0) / det)
}

/// [`mls`] at many points: the particles binned in square cells of one kernel support, so
/// that each point visits only the 3 x 3 cells around it.
pub struct Sampler<'a> {
    x: &'a [[f64; 2]],
    vol: &'a [f64],
    h: f64,
    lo: [f64; 2],
    cell: f64,
    dims: [usize; 2],
    start: Vec<usize>,
    items: Vec<usize>,
}

impl<'a> Sampler<'a> {
    /// Bins the particles at `x` (volumes `vol`) for kernel `K` at smoothing length `h`.
    pub fn new<K: Kernel>(x: &'a [[f64; 2]], vol: &'a [f64], h: f64) -> Self {
        let cell = K::radius(h);
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for p in x {
            for a in 0..2 {
                lo[a] = lo[a].min(p[a]);
                hi[a] = hi[a].max(p[a]);
            }
        }
        if x.is_empty() {
            (lo, hi) = ([0.0; 2], [0.0; 2]);
        }
        let dims = [0, 1].map(|a| ((hi[a] - lo[a]) / cell) as usize + 1);
        let mut s = Sampler {
            x,
            vol,
            h,
            lo,
            cell,
            dims,
            start: vec![0; dims[0] * dims[1] + 1],
            items: vec![0; x.len()],
        };
        let bins: Vec<usize> = x.iter().map(|p| s.bin(s.cell_of(p))).collect();
        for &b in &bins {
            s.start[b + 1] += 1;
        }
        for b in 0..dims[0] * dims[1] {
            s.start[b + 1] += s.start[b];
        }
        let mut fill = s.start.clone();
        for (j, &b) in bins.iter().enumerate() {
            s.items[fill[b]] = j;
            fill[b] += 1;
        }
        s
    }

    fn cell_of(&self, p: &[f64; 2]) -> [usize; 2] {
        [0, 1].map(|a| (((p[a] - self.lo[a]) / self.cell).max(0.0) as usize).min(self.dims[a] - 1))
    }

    fn bin(&self, c: [usize; 2]) -> usize {
        c[0] + self.dims[0] * c[1]
    }

    /// The fit of [`mls`] at `p` of the particle field `f`.
    pub fn value<K: Kernel>(&self, p: [f64; 2], f: &[f64]) -> Option<f64> {
        let c = self.cell_of(&p);
        let near = (c[1].saturating_sub(1)..(c[1] + 2).min(self.dims[1])).flat_map(move |cy| {
            (c[0].saturating_sub(1)..(c[0] + 2).min(self.dims[0])).flat_map(move |cx| {
                let b = self.bin([cx, cy]);
                self.items[self.start[b]..self.start[b + 1]].iter().copied()
            })
        });
        mls_over::<K>(p, near, self.x, self.vol, f, self.h)
    }
}

/// The stream function on an `n x n` cell-centred lattice of spacing `dx` whose lower-left
/// corner is a wall (point `i + n j` at `((i + 1/2) dx, (j + 1/2) dx)` from that corner), with
/// `u = d psi / dy` and `psi = 0` on the bottom wall: `psi_ij = dx (sum_{k<j} u_ik + u_ij / 2)`, the midpoint rule
/// up each column. Row-major like the lattice.
pub fn stream_function(u: &[f64], n: usize, dx: f64) -> Vec<f64> {
    let mut psi = vec![0.0; n * n];
    for i in 0..n {
        let mut below = 0.0;
        for j in 0..n {
            let uij = u[i + n * j];
            psi[i + n * j] = dx * (below + 0.5 * uij);
            below += uij;
        }
    }
    psi
}

/// The minimum of `psi` on the lattice of [`stream_function`] and its position, refined by a
/// parabola through the minimum and its two neighbours along each axis (where it has both):
/// `(x, y, psi_min)`.
pub fn vortex(psi: &[f64], n: usize, dx: f64) -> (f64, f64, f64) {
    let k = (0..psi.len()).min_by(|&a, &b| psi[a].total_cmp(&psi[b])).unwrap_or(0);
    let (i, j) = (k % n, k / n);
    let at = |i: usize, j: usize| psi[i + n * j];
    // Vertex offset (in cells, within half a cell) and the drop of a parabola through three
    // equally spaced values.
    let fit = |a: f64, b: f64, c: f64| {
        let curv = a - 2.0 * b + c;
        if curv > 0.0 {
            let s = (0.5 * (a - c) / curv).clamp(-0.5, 0.5);
            (s, 0.5 * curv * s * s + 0.5 * (c - a) * s)
        } else {
            (0.0, 0.0)
        }
    };
    let (sx, dpx) = if i > 0 && i + 1 < n {
        fit(at(i - 1, j), at(i, j), at(i + 1, j))
    } else {
        (0.0, 0.0)
    };
    let (sy, dpy) = if j > 0 && j + 1 < n {
        fit(at(i, j - 1), at(i, j), at(i, j + 1))
    } else {
        (0.0, 0.0)
    };
    (
        (i as f64 + 0.5 + sx) * dx,
        (j as f64 + 0.5 + sy) * dx,
        at(i, j) + dpx + dpy,
    )
}

/// The SPH vorticity `dv/dx - du/dy` of the first `n_active` particles of `s`: the curl
/// `sum_j V_j (v_j - v_i) x grad_i W_ij` over all neighbours (ghosts included) within the
/// support of `K`, smoothing lengths `h` (pair value `(h_i + h_j)/2`), in `domain`. The difference
/// form vanishes for a uniform flow even where the support is cut by a wall; next to a wall,
/// where the support holds no particles on one side, it underestimates. The third component of
/// [`curl`] in 2D.
pub fn vorticity<K: Kernel>(s: &State<f64, 2>, n_active: usize, domain: &Domain<f64, 2>, h: &[f64]) -> Vec<f64> {
    curl::<K, 2>(s, n_active, domain, h).into_iter().map(|w| w[2]).collect()
}

/// The SPH vorticity vector `omega = curl v` of the first `n_active` particles of `s`, in 2D
/// (`[0, 0, dv/dx - du/dy]`) or 3D: `omega_i = sum_j V_j grad_i W_ij x (v_j - v_i)`, the curl of
/// the SPH velocity gradient `d v_a / d x_b = sum_j V_j (v_j - v_i)_a (grad_i W_ij)_b`, over all
/// neighbours (ghosts included) within the support of `K` with smoothing lengths `h` (pair
/// value `(h_i + h_j)/2`), in `domain` (minimum image across its periodic axes). As for
/// [`vorticity`], a uniform flow gives zero, and next to a wall it underestimates.
pub fn curl<K: Kernel, const D: usize>(
    s: &State<f64, D>,
    n_active: usize,
    domain: &Domain<f64, D>,
    h: &[f64],
) -> Vec<[f64; 3]> {
    let hmax = h.iter().copied().fold(0.0, f64::max);
    let cells = CellList::new(domain, &s.x, K::radius(hmax));
    let vel = |i: usize| s.mom[i] / s.mass[i];
    // The components of a `D`-vector as a 3-vector (the plane's third component zero).
    let three = |v: sph_kernel::Vector<f64, D>| core::array::from_fn::<f64, 3, _>(|a| if a < D { v[a] } else { 0.0 });
    (0..n_active.min(s.x.len()))
        .map(|i| {
            let (xi, vi) = (s.x[i], vel(i));
            let mut w = [0.0; 3];
            cells.for_each_candidate(&xi, |j| {
                if j == i {
                    return;
                }
                let hij = 0.5 * (h[i] + h[j]);
                let d = domain.delta(&xi, &s.x[j]);
                let r = d.norm();
                if r == 0.0 || r >= K::radius(hij) {
                    return;
                }
                let g = three(d * (K::dw_dr::<f64, D>(r, hij) / r));
                let dv = three(vel(j) - vi);
                if D == 3 {
                    w[0] += s.vol[j] * (dv[2] * g[1] - dv[1] * g[2]);
                    w[1] += s.vol[j] * (dv[0] * g[2] - dv[2] * g[0]);
                }
                w[2] += s.vol[j] * (dv[1] * g[0] - dv[0] * g[1]);
            });
            w
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use sph_kernel::{Vector, WendlandC4};

    fn lattice(n: usize) -> (Vec<[f64; 2]>, f64) {
        let dx = 1.0 / n as f64;
        let x = (0..n * n)
            .map(|k| [((k % n) as f64 + 0.5) * dx, ((k / n) as f64 + 0.5) * dx])
            .collect();
        (x, dx)
    }

    #[test]
    fn the_fit_reproduces_a_linear_field_next_to_the_wall_where_shepard_does_not() {
        let (x, dx) = lattice(16);
        let vol = vec![dx * dx; x.len()];
        let f: Vec<f64> = x.iter().map(|p| 2.0 * p[0] - 3.0 * p[1] + 0.5).collect();
        let sampler = Sampler::new::<WendlandC4>(&x, &vol, 1.5 * dx);
        for p in [[0.5, 0.5], [0.5, 0.02], [0.97, 0.3], [0.01, 0.99], [0.5, 1.0]] {
            let exact = 2.0 * p[0] - 3.0 * p[1] + 0.5;
            let got = mls::<WendlandC4>(p, &x, &vol, &f, 1.5 * dx).unwrap();
            assert!((got - exact).abs() < 1e-9, "{p:?}: {got} against {exact}");
            // The binned search finds the same neighbours as the brute-force one.
            assert!(
                (sampler.value::<WendlandC4>(p, &f).unwrap() - got).abs() < 1e-12,
                "{p:?}"
            );
        }
        // The Shepard average is biased at the wall: a check that the test can tell them apart.
        let p = [0.5, 0.02];
        let (mut num, mut den) = (0.0, 0.0);
        for j in 0..x.len() {
            let d = ((x[j][0] - p[0]).powi(2) + (x[j][1] - p[1]).powi(2)).sqrt();
            let w = WendlandC4::w::<f64, 2>(d, 1.5 * dx);
            num += w * f[j];
            den += w;
        }
        assert!((num / den - (2.0 * p[0] - 3.0 * p[1] + 0.5)).abs() > 0.01);
        assert_eq!(mls::<WendlandC4>([5.0, 5.0], &x, &vol, &f, 1.5 * dx), None);
    }

    #[test]
    fn the_column_integral_recovers_a_quadratic_stream_function_and_its_minimum() {
        // psi = y^2 - 1.4 y + (x - 0.6)^2 has u = d psi / dy = 2 (y - 0.7) and its minimum
        // -0.49 at (0.6, 0.7); the x part is added after the column integral of u.
        let n = 40;
        let (x, dx) = lattice(n);
        let u: Vec<f64> = x.iter().map(|p| 2.0 * (p[1] - 0.7)).collect();
        let psi = stream_function(&u, n, dx);
        // The midpoint rule integrates the linear u exactly at the cell centres: psi = y^2 - 1.4 y
        // plus a constant dx^2/4 defect from the half cell at the wall.
        for (k, p) in x.iter().enumerate() {
            let exact = p[1] * p[1] - 1.4 * p[1];
            assert!((psi[k] - exact).abs() < dx * dx, "{k}: {} against {exact}", psi[k]);
        }
        let psi2: Vec<f64> = psi
            .iter()
            .zip(&x)
            .map(|(s, p)| s + (p[0] - 0.6) * (p[0] - 0.6))
            .collect();
        let (vx, vy, m) = vortex(&psi2, n, dx);
        assert!((vx - 0.6).abs() < 1e-9 && (vy - 0.7).abs() < 1e-9, "({vx}, {vy})");
        assert!((m + 0.49).abs() < dx * dx, "{m}");
    }

    /// A `m x m` lattice of spacing `dx` in an open box, with velocity `v(x)`.
    fn moving_lattice(
        m: usize,
        v: impl Fn(Vector<f64, 2>) -> Vector<f64, 2>,
    ) -> (State<f64, 2>, Domain<f64, 2>, Vec<f64>) {
        let dx = 1.0 / m as f64;
        let x: Vec<Vector<f64, 2>> = (0..m * m)
            .map(|k| Vector([((k % m) as f64 + 0.5) * dx, ((k / m) as f64 + 0.5) * dx]))
            .collect();
        let vel: Vec<Vector<f64, 2>> = x.iter().map(|p| v(*p)).collect();
        let s = State::from_primitive(x, vec![dx * dx; m * m], &vec![1.0; m * m], &vel);
        let domain = Domain::open(Vector([0.0, 0.0]), Vector([1.0, 1.0]));
        (s, domain, vec![1.5 * dx; m * m])
    }

    #[test]
    fn the_sph_curl_of_a_rigid_rotation_is_twice_its_rate_inside_the_box() {
        let omega = 3.0;
        let m = 24;
        let (s, domain, h) = moving_lattice(m, |p| Vector([-omega * (p[1] - 0.5), omega * (p[0] - 0.5)]));
        let w = vorticity::<WendlandC4>(&s, m * m, &domain, &h);
        let centre = (m / 2) * m + m / 2;
        assert!((w[centre] / (2.0 * omega) - 1.0).abs() < 0.02, "{}", w[centre]);
        // A uniform flow has none, even at the edges where the support is cut.
        let (u, domain, h) = moving_lattice(m, |_| Vector([1.0, 0.5]));
        let w = vorticity::<WendlandC4>(&u, m * m, &domain, &h);
        assert!(w.iter().all(|v| v.abs() < 1e-12), "{:?}", &w[..4]);
    }

    #[test]
    fn the_3d_curl_of_an_abc_flow_is_k_times_the_flow() {
        // The Arnold-Beltrami-Childress field is an eigenfunction of the curl: curl v = k v.
        let (m, k) = (20, 2.0 * std::f64::consts::PI);
        let (a, b, c) = (1.0, 0.7, 0.4);
        let v = |p: Vector<f64, 3>| {
            Vector([
                a * (k * p[2]).sin() + c * (k * p[1]).cos(),
                b * (k * p[0]).sin() + a * (k * p[2]).cos(),
                c * (k * p[1]).sin() + b * (k * p[0]).cos(),
            ])
        };
        let dx = 1.0 / m as f64;
        let n = m * m * m;
        let x: Vec<Vector<f64, 3>> = (0..n)
            .map(|q| Vector([q % m, (q / m) % m, q / (m * m)].map(|i| (i as f64 + 0.5) * dx)))
            .collect();
        let vel: Vec<Vector<f64, 3>> = x.iter().map(|p| v(*p)).collect();
        let s = State::from_primitive(x.clone(), vec![dx * dx * dx; n], &vec![1.0; n], &vel);
        let domain = Domain::periodic(Vector([0.0; 3]), Vector([1.0; 3]));
        let h = vec![1.5 * dx; n];
        let w = curl::<WendlandC4, 3>(&s, n, &domain, &h);
        let scale = k * (a + b + c);
        let worst = (0..n)
            .map(|i| (0..3).map(|d| (w[i][d] - k * vel[i][d]).abs()).fold(0.0, f64::max))
            .fold(0.0, f64::max);
        // The kernel sum's smoothing error at k dx = 0.31: a few per cent, the same sign everywhere.
        assert!(worst < 0.05 * scale, "largest deviation {worst} of a scale {scale}");
    }
}
