//! A user's crate: the plane Poiseuille channel of Sjah & Vincens (2017, *Int. J. Technology*
//! 8(6), section 4) run with a Riemann solver ([`Hllc`]) and a viscous model
//! ([`CorrectedMorris`]) written here, outside the toolkit, through its public traits.
//!
//! It depends only on `sph-kernel` (the traits and the operator), `sph-boundaries` (the
//! channel) and `sph-solvers` (the run loop and the monitors), and prints the same table as
//! `sph poiseuille`:
//!
//! ```sh
//! cargo run --release -p custom-poiseuille -- --resolution 20
//! ```

use sph_boundaries::Channel;
use sph_kernel::{
    Config, Eos, Eulerian, Real, RiemannSolver, Side, SphAle, Star, State, Tait, VanLeer, Vector, Viscosity,
    ViscousPair, ViscousWall, WendlandC4,
};
use sph_solvers::monitors::{channel_friction, section_profile, ChannelFriction};
use sph_solvers::{Flow, Observer, RunConfig, Simulation, SspRk3, SteadyState};
use std::time::Instant;

// ANCHOR: hllc
/// HLLC for the barotropic Euler equations (Toro 2009, *Riemann Solvers and Numerical Methods
/// for Fluid Dynamics*, chapter 10), with Davis's wave-speed estimates. With `limited`, the
/// dissipative part of `p*` is scaled by `beta = min(3 max(u_L - u_R, 0)/c, 1)`, the
/// compression-only limiter of Zhang, Hu & Adams (2017, *J. Comput. Phys.* 335:605): plain
/// HLLC, like any acoustic solver, dissipates `c/U` times the dynamic pressure at low Mach.
#[derive(Clone, Copy, Debug)]
pub struct Hllc {
    /// Limit the pressure dissipation (low-Mach flows).
    pub limited: bool,
}

impl<T: Real> RiemannSolver<T> for Hllc {
    const NAME: &'static str = "hllc";
    fn solve<E: Eos<T>>(&self, _eos: &E, l: &Side<T>, r: &Side<T>, u_face: T) -> Star<T> {
        let s_l = (l.u - l.c).min(r.u - r.c);
        let s_r = (l.u + l.c).max(r.u + r.c);
        if s_l >= u_face || s_r <= u_face {
            // Supersonic relative to the interface: the upwind state itself.
            let k = if s_l >= u_face { l } else { r };
            return Star {
                rho: k.rho,
                u: k.u,
                p: k.p,
            };
        }
        // Mass fluxes through the two outer waves, and the contact speed S*.
        let (m_l, m_r) = (l.rho * (s_l - l.u), r.rho * (s_r - r.u));
        let s_star = (r.p - l.p + m_l * l.u - m_r * r.u) / (m_l - m_r);
        // p* = p_L + m_L (S* - u_L) = p_R + m_R (S* - u_R): their mean splits into the central
        // pressure and a dissipative part.
        let half = T::lit(0.5);
        let dissipation = half * (m_l * (s_star - l.u) + m_r * (s_star - r.u));
        let beta = if self.limited {
            (T::lit(3.0) * (l.u - r.u).max(T::zero()) / (half * (l.c + r.c))).min(T::one())
        } else {
            T::one()
        };
        // Density of the star region on the side the contact leaves behind the interface.
        let rho = if s_star >= u_face {
            m_l / (s_l - s_star)
        } else {
            m_r / (s_r - s_star)
        };
        Star {
            rho,
            u: s_star,
            p: half * (l.p + r.p) + beta * dissipation,
        }
    }
}
// ANCHOR_END: hllc

// ANCHOR: viscosity
/// The Morris, Fox & Zhu (1997, *J. Comput. Phys.* 136:214) Laplacian with its two-point
/// velocity difference replaced by the corrected face gradient of finite-volume codes
/// (Moukalled, Mangani & Darwish 2016, *The Finite Volume Method in Computational Fluid
/// Dynamics*, Springer): `G = g + [(v_j - v_i)/r - g n] (x) n`, with `g` the mean of the two
/// particles' velocity gradients, and `V_ij = 2 mu G grad W`. Without the `g` terms it is
/// Morris's model. Walls: the two-point shear `mu (v_w - v_i)/d`.
#[derive(Clone, Copy, Debug, Default)]
pub struct CorrectedMorris;

impl<T: Real, const D: usize> Viscosity<T, D> for CorrectedMorris {
    const NEEDS_GRADIENT: bool = true;
    const NAME: &'static str = "corrected-morris";
    fn pair(&self, p: &ViscousPair<T, D>) -> Vector<T, D> {
        let g = p.grad_v_i.add(&p.grad_v_j).scale(T::lit(0.5));
        let jump = (p.v_j - p.v_i) * (T::one() / p.r) - g.mul_vec(&p.n);
        g.add(&jump.outer(&p.n)).mul_vec(&p.grad_w) * (T::lit(2.0) * p.mu)
    }
    fn wall(&self, w: &ViscousWall<T, D>) -> Vector<T, D> {
        (w.v_w - w.v_i) * (T::lit(2.0) * w.mu * w.area.dot(&w.n) / w.d)
    }
}
// ANCHOR_END: viscosity

/// The paper's units (water in a 25 mm channel at 4 mm/s, so Re = 100 with mu = 1e-3 Pa s).
const RHO0: f64 = 1000.0;
const HEIGHT: f64 = 0.025;
const U_MEAN: f64 = 0.004;
const RE: f64 = 100.0;
/// ASPHODEL's results at H/40 (Sjah & Vincens 2017, Table 3): dp12 (Pa), f_D, Po.
const ASPHODEL: [f64; 3] = [4.380e-3, 0.2681, 27.2];

/// What one run measured.
#[derive(Clone, Debug)]
pub struct Report {
    /// Particles across the height.
    pub resolution: usize,
    /// Fluid particles (ghosts excluded).
    pub particles: usize,
    /// Time steps.
    pub steps: u64,
    /// Wall time of the time loop (s).
    pub wall_time_s: f64,
    /// Simulated time in H/U.
    pub t_end: f64,
    /// Whether the monitors settled before 60 H/U.
    pub steady: bool,
    /// The friction measurement between 6H and 8H.
    pub friction: ChannelFriction<f64>,
    /// Analytic pressure drop `12 mu U L12 / H^2` (Pa).
    pub dp12_analytic: f64,
    /// Largest deviation of the profile at 7H from `6 U y (1 - y)`, over 1.5 U.
    pub profile_max_error: f64,
}

impl Report {
    /// Relative error of `f_D` against `24/Re`.
    pub fn f_d_error(&self) -> f64 {
        (self.friction.f_d * RE / 24.0 - 1.0).abs()
    }
}

// ANCHOR: observer
/// Samples the channel every 20 steps and stops the run when `f_D`, the friction drop and the
/// centreline velocity vary by less than 1e-4 over one H/U.
struct Watch {
    eos: Tait<f64>,
    n_active: usize,
    dx: f64,
    steady: SteadyState,
    reached: bool,
}

impl Watch {
    fn measure(&self, s: &State<f64, 2>) -> Option<ChannelFriction<f64>> {
        let p = |i: usize| self.eos.pressure(s.mass[i] / s.vol[i]);
        channel_friction(s, self.n_active, self.dx, HEIGHT, 6.0 * HEIGHT, 2.0 * HEIGHT, p)
    }
}

impl Observer<f64, 2> for Watch {
    fn observe(&mut self, t: f64, step: u64, s: &State<f64, 2>) -> Flow {
        if !step.is_multiple_of(20) {
            return Flow::Continue;
        }
        if let Some(m) = self.measure(s) {
            if self
                .steady
                .is_steady(t * U_MEAN / HEIGHT, vec![m.f_d, m.dp_friction, m.u_centre])
            {
                self.reached = true;
                return Flow::Stop;
            }
        }
        Flow::Continue
    }
}
// ANCHOR_END: observer

// ANCHOR: case
/// Runs the channel (Re = 100, L = 10H, H/`resolution`) with the given Riemann solver.
pub fn run(resolution: usize, riemann: Hllc) -> Result<Report, String> {
    let mu = RHO0 * U_MEAN * HEIGHT / RE;
    let eos = Tait::new(RHO0, 15.0 * U_MEAN);
    let channel = Channel {
        length: 10.0 * HEIGHT,
        height: HEIGHT,
        resolution,
        h_over_dx: 1.5,
        inlet_velocity: U_MEAN,
        outlet_pressure: 0.0,
        inlet_rho0: Some(RHO0), // impose the mass flux rho0 U
    };
    let set = channel.build::<WendlandC4>()?;
    let n = set.x.len();
    let state = State::from_primitive(
        set.x.clone(),
        set.vol.clone(),
        &vec![RHO0; n],
        &vec![Vector([U_MEAN, 0.0]); n],
    );
    let config = Config {
        mu,
        ..Config::default()
    };
    let op = SphAle::new(
        WendlandC4,
        eos,
        riemann,
        VanLeer,
        CorrectedMorris,
        Eulerian,
        config,
        set.domain,
        set.h,
    )
    .with_ghosts(set.n_active)
    .with_walls(set.walls);
    let mut sim = Simulation::new(op, set.open, state);
    let cfg = RunConfig {
        cfl: 0.8,
        ..RunConfig::until(60.0 * HEIGHT / U_MEAN, eos.c0())
    };
    let mut watch = Watch {
        eos,
        n_active: set.n_active,
        dx: set.dx,
        steady: SteadyState::new(1e-4, 1.0, 1e-12),
        reached: false,
    };
    let start = Instant::now();
    let stats = sim.run(SspRk3, &cfg, &mut watch).map_err(|e| e.to_string())?;
    let wall_time_s = start.elapsed().as_secs_f64();
    let s = &sim.state;
    let friction = watch.measure(s).ok_or("the channel has no particles at 6H or 8H")?;
    let profile = section_profile(&s.x, set.n_active, 0, 1, 7.0 * HEIGHT, set.dx, |i| {
        s.mom[i][0] / s.mass[i]
    });
    let profile_max_error = profile
        .iter()
        .map(|&(y, u)| (u / U_MEAN - 6.0 * (y / HEIGHT) * (1.0 - y / HEIGHT)).abs() / 1.5)
        .fold(0.0, f64::max);
    Ok(Report {
        resolution,
        particles: set.n_active,
        steps: stats.steps,
        wall_time_s,
        t_end: sim.t * U_MEAN / HEIGHT,
        steady: watch.reached,
        friction,
        dp12_analytic: 12.0 * mu * U_MEAN * 2.0 * HEIGHT / (HEIGHT * HEIGHT),
        profile_max_error,
    })
}
// ANCHOR_END: case

/// The table of `sph poiseuille`: quantity, analytic, ASPHODEL, ours, error %.
pub fn table(r: &Report) -> String {
    let m = &r.friction;
    let row = |name: &str, analytic: f64, paper: Option<f64>, ours: f64| {
        let paper = paper.map_or(format!("{:>12}", "-"), |v| format!("{v:>12.4e}"));
        let error = 100.0 * (ours / analytic - 1.0).abs();
        format!("{name:<10} {analytic:>12.4e} {paper} {ours:>12.4e} {error:>9.3}")
    };
    let f_d = 24.0 / RE;
    let mut s = format!(
        "Poiseuille flow, Re = {RE}, H/{} ({} fluid particles), HLLC + corrected Morris (user-defined)\n",
        r.resolution, r.particles
    );
    s += &format!(
        "{:<10} {:>12} {:>12} {:>12} {:>9}\n",
        "quantity", "analytic", "ASPHODEL", "ours", "error %"
    );
    s += &row("dp12 (Pa)", r.dp12_analytic, Some(ASPHODEL[0]), m.dp_friction);
    s += "\n";
    s += &row("dp12 stat.", r.dp12_analytic, None, m.dp_static);
    s += "   (static p1 - p2, includes the Ma^2 acceleration)\n";
    s += &row("f_D", f_d, Some(ASPHODEL[1]), m.f_d);
    s += "\n";
    s += &row("Po", 24.0, Some(ASPHODEL[2]), m.f_d * RE);
    s += "\n";
    s += &format!(
        "velocity profile at 7H: largest deviation from the parabola {:.3} % of 1.5 U\n",
        100.0 * r.profile_max_error
    );
    s += &format!(
        "wall time {:.1} s, {} fluid particles, {} steps, t = {:.2} H/U ({})\n",
        r.wall_time_s,
        r.particles,
        r.steps,
        r.t_end,
        if r.steady { "steady" } else { "not steady after 60 H/U" }
    );
    s
}

const USAGE: &str = "usage: custom-poiseuille [--resolution N] [--unlimited]
  --resolution N   particles across the channel height (default 10; the paper's is 40)
  --unlimited      plain HLLC, without the low-Mach limiter of its pressure dissipation";

fn main() {
    let mut resolution = 10;
    let mut riemann = Hllc { limited: true };
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--resolution" => match args.next().and_then(|v| v.parse().ok()) {
                Some(n) => resolution = n,
                None => exit_with("--resolution needs a whole number"),
            },
            "--unlimited" => riemann.limited = false,
            "--help" | "-h" => {
                println!("{USAGE}");
                return;
            }
            other => exit_with(&format!("unknown argument {other}")),
        }
    }
    match run(resolution, riemann) {
        Ok(r) => print!("{}", table(&r)),
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    }
}

fn exit_with(message: &str) -> ! {
    eprintln!("error: {message}\n{USAGE}");
    std::process::exit(2);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hllc_reduces_to_the_acoustic_solver_at_low_mach_and_keeps_walls_closed() {
        // Mach 1e-3 compression: plain HLLC and the linearised acoustic solver agree to O(Ma).
        let eos = Tait::<f64>::new(1000.0, 1.0);
        let l = Side::from_eos(&eos, 1000.05, 1e-3);
        let r = Side::from_eos(&eos, 999.95, -1e-3);
        let plain = Hllc { limited: false }.solve(&eos, &l, &r, 0.0);
        let acoustic = sph_kernel::Acoustic.solve(&eos, &l, &r, 0.0);
        let p_bar = 0.5 * (l.p + r.p);
        assert!(
            (plain.p - acoustic.p).abs() < 1e-2 * (acoustic.p - p_bar).abs(),
            "{plain:?} {acoustic:?}"
        );
        assert!(
            (plain.u - acoustic.u).abs() < 1e-2 * acoustic.u.abs(),
            "{plain:?} {acoustic:?}"
        );
        assert!(
            (plain.rho - acoustic.rho).abs() < 1e-2 * (acoustic.rho - 1000.0).abs(),
            "{plain:?} {acoustic:?}"
        );
        // A mirrored wall state: no flow through the wall.
        let mirror = Side { u: -l.u, ..l };
        assert!(Hllc { limited: true }.solve(&eos, &l, &mirror, 0.0).u.abs() < 1e-15);
        // In expansion the limited solver keeps the central pressure.
        let e = Hllc { limited: true }.solve(&eos, &r, &l, 0.0);
        assert!((e.p - p_bar).abs() <= 1e-12 * p_bar.abs(), "{e:?}");
    }

    #[test]
    fn the_channel_at_h10_matches_the_analytic_friction_coefficient() {
        let r = run(10, Hllc { limited: true }).unwrap();
        assert!(r.steady, "not steady after {} H/U", r.t_end);
        // Measured at H/10: f_D 1.29 %, dp12 0.52 %, profile 2.5 % (the toolkit's default models:
        // 1.55 %, 0.26 %, 2.44 %). Bounds of 3 %, 3 % and 5 % catch a sign or factor error in
        // either model, the unlimited HLLC (50 %) and the paper's 12 %.
        assert!(r.f_d_error() < 0.03, "f_D = {} against 24/Re = 0.24", r.friction.f_d);
        assert!(r.profile_max_error < 0.05, "profile error {}", r.profile_max_error);
        let dp12_error = (r.friction.dp_friction / r.dp12_analytic - 1.0).abs();
        assert!(
            dp12_error < 0.03,
            "dp12 = {} against {}",
            r.friction.dp_friction,
            r.dp12_analytic
        );
    }
}
