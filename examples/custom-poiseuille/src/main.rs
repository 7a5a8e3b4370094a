//! A user's crate: the paper's Poiseuille channel (Sjah & Vincens 2017, section 4) with a
//! Riemann solver ([`Hllc`]) and a viscous model ([`CorrectedMorris`]) written here, run by the
//! toolkit's own case ([`cli::cases::run_case`]), which prints `sph poiseuille`'s table:
//! `cargo run --release -p custom-poiseuille -- --resolution 20 [--unlimited]`.

use cli::cases::poiseuille::{self, Poiseuille, PoiseuilleReport};
use cli::cases::{run_case, RunOptions};
use sph_kernel::{
    Eos, Eulerian, Real, RiemannSolver, Side, Star, Vector, Viscosity, ViscousPair, ViscousWall, WendlandC4,
};
use sph_solvers::Models;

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
            return if s_l >= u_face { l.star() } else { r.star() };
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

// ANCHOR: case
/// The paper's channel at H/`resolution` with the two models above (van Leer, SSP-RK3).
pub fn run(resolution: usize, riemann: Hllc) -> Result<PoiseuilleReport, cli::CaseError> {
    let params = Poiseuille {
        resolution,
        ..Poiseuille::default()
    };
    let models = Models::recommended().riemann(riemann).viscosity(CorrectedMorris);
    run_case::<Poiseuille, f64, WendlandC4, Eulerian, _, _, _>(&params, &models, &RunOptions::quiet())
}
// ANCHOR_END: case

/// The command line: `--resolution N` across the height (the paper's 40), `--unlimited` HLLC.
#[derive(clap::Parser)]
struct Args {
    #[arg(long, default_value_t = 10)]
    resolution: usize,
    #[arg(long)]
    unlimited: bool,
}

fn main() {
    let args = <Args as clap::Parser>::parse();
    let limited = !args.unlimited;
    let r = run(args.resolution, Hllc { limited }).unwrap_or_else(|e| {
        eprintln!("error: {e}");
        std::process::exit(e.exit_code())
    });
    print!("{}", poiseuille::table(&r));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hllc_reduces_to_the_acoustic_solver_at_low_mach_and_keeps_walls_closed() {
        // Mach 1e-3 compression: plain HLLC and the linearised acoustic solver agree to O(Ma).
        let eos = sph_kernel::Tait::<f64>::new(1000.0, 1.0);
        let (l, r) = (Side::from_eos(&eos, 1000.05, 1e-3), Side::from_eos(&eos, 999.95, -1e-3));
        let plain = Hllc { limited: false }.solve(&eos, &l, &r, 0.0);
        let acoustic = sph_kernel::Acoustic.solve(&eos, &l, &r, 0.0);
        let p_bar = 0.5 * (l.p + r.p);
        let close = (plain.p - acoustic.p).abs() < 1e-2 * (acoustic.p - p_bar).abs()
            && (plain.u - acoustic.u).abs() < 1e-2 * acoustic.u.abs();
        assert!(close, "{plain:?} {acoustic:?}");
        // A mirrored wall state: no flow through the wall; in expansion, the central pressure.
        let wall = Hllc { limited: true }.solve(&eos, &l, &Side { u: -l.u, ..l }, 0.0);
        let e = Hllc { limited: true }.solve(&eos, &r, &l, 0.0);
        let closed = wall.u.abs() < 1e-15 && (e.p - p_bar).abs() <= 1e-12 * p_bar.abs();
        assert!(closed, "{wall:?} {e:?}");
    }

    #[test]
    fn the_channel_at_h10_matches_the_analytic_friction_coefficient() {
        // Bounds of 3 %, 3 % and 5 % (the book's "Writing your own model" has the measured
        // errors) catch a sign or factor error in either model and the paper's 12 %.
        let r = run(10, Hllc { limited: true }).unwrap();
        assert!(r.steady && r.models.riemann == "hllc" && r.models.viscosity == "corrected-morris");
        assert!(r.f_d_error < 0.03, "f_D = {} against {}", r.f_d, r.f_d_analytic);
        assert!(r.profile_max_error < 0.05, "profile error {}", r.profile_max_error);
        assert!(r.dp12_error < 0.03, "dp12 = {} against {}", r.dp12, r.dp12_analytic);
    }
}
