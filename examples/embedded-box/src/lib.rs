//! An SPH-ALE periodic box stepped by a plain loop, the way an embedded or game program would
//! use the toolkit: no CLI and no I/O crate. The Riemann solver ([`Rusanov`]) and the viscous
//! model ([`Laplacian`]) are defined here, outside the toolkit, through its public traits.
#![warn(missing_docs)]

use sph_boundaries::PeriodicBox;
use sph_kernel::{
    Config, Eos, Eulerian, RiemannSolver, Side, SphAle, Star, State, Tait, VanLeer, Vector, Viscosity, ViscousPair,
    ViscousWall, WendlandC4,
};
use sph_solvers::{Integrator, SspRk3, Workspace};

// ANCHOR: rusanov
/// The local Lax-Friedrichs (Rusanov) flux written as an interface state: the central state
/// plus a pressure dissipation `rho_bar s_max (u_L - u_R)/2` with `s_max` the largest signal
/// speed. More dissipative than the toolkit's solvers; shown because it is the simplest.
#[derive(Clone, Copy, Debug, Default)]
pub struct Rusanov;

impl<T: sph_kernel::Real> RiemannSolver<T> for Rusanov {
    const NAME: &'static str = "rusanov";
    fn solve<E: Eos<T>>(&self, _eos: &E, l: &Side<T>, r: &Side<T>, _u_face: T) -> Star<T> {
        let half = T::lit(0.5);
        let rho = half * (l.rho + r.rho);
        let s_max = (l.u.abs() + l.c).max(r.u.abs() + r.c);
        let u = half * (l.u + r.u) + (l.p - r.p) / (T::lit(2.0) * rho * s_max);
        let p = half * (l.p + r.p) + half * rho * s_max * (l.u - r.u);
        let c = half * (l.c + r.c);
        Star {
            rho: rho + (p - half * (l.p + r.p)) / (c * c),
            u,
            p,
        }
    }
}
// ANCHOR_END: rusanov

// ANCHOR: laplacian
/// A textbook SPH Laplacian `2 mu (x_ij . grad W)/(r^2 + eta^2) (v_i - v_j)` with no wall term.
#[derive(Clone, Copy, Debug, Default)]
pub struct Laplacian;

impl<T: sph_kernel::Real, const D: usize> Viscosity<T, D> for Laplacian {
    const NAME: &'static str = "laplacian";
    fn pair(&self, p: &ViscousPair<T, D>) -> Vector<T, D> {
        (p.v_i - p.v_j) * (T::lit(2.0) * p.mu * p.x_ij.dot(&p.grad_w) / (p.r * p.r + p.eta2))
    }
    fn wall(&self, _w: &ViscousWall<T, D>) -> Vector<T, D> {
        Vector::zero()
    }
}
// ANCHOR_END: laplacian

/// Steps a Taylor-Green vortex (Re = 100, c0 = 10 U) on an `n x n` periodic box for `steps`
/// steps and returns `(time, kinetic energy)` after each one.
pub fn run(n: usize, steps: usize) -> Vec<(f64, f64)> {
    let b = PeriodicBox::<f64, 2>::new(1.0, n);
    let k = 2.0 * std::f64::consts::PI;
    let eos = Tait::new(1.0, 10.0);
    let v: Vec<Vector<f64, 2>> =
        b.x.iter()
            .map(|x| {
                Vector([
                    -(k * x[0]).cos() * (k * x[1]).sin(),
                    (k * x[0]).sin() * (k * x[1]).cos(),
                ])
            })
            .collect();
    let rho: Vec<f64> =
        b.x.iter()
            .map(|x| eos.density(-0.25 * ((2.0 * k * x[0]).cos() + (2.0 * k * x[1]).cos())))
            .collect();
    let mut state = State::from_primitive(b.x.clone(), b.vol.clone(), &rho, &v);
    let m = state.len();
    let config = Config {
        mu: 0.01,
        ..Config::default()
    };
    let mut op = SphAle::new(
        WendlandC4,
        eos,
        Rusanov,
        VanLeer,
        Laplacian,
        Eulerian,
        config,
        b.domain,
        vec![1.5 * b.dx; m],
    );
    // The integrators need only an `OdeSystem`; `sph_solvers::Simulation` wraps the same thing
    // with time-step control and blow-up checks.
    let dt = 0.5 * 1.5 * b.dx / (eos.c0() + 1.0);
    let mut ws = Workspace::new();
    let mut out = Vec::with_capacity(steps);
    let mut t = 0.0;
    for _ in 0..steps {
        SspRk3.step(&mut Box2(&mut op), t, dt, &mut state, &mut ws);
        t += dt;
        out.push((t, state.kinetic_energy()));
    }
    out
}

/// The operator of this example.
pub type BoxOperator = SphAle<f64, 2, WendlandC4, Tait<f64>, Rusanov, VanLeer, Laplacian, Eulerian>;

/// The operator as an ODE system (Eulerian frame: positions and volumes stay put).
pub struct Box2<'a>(pub &'a mut BoxOperator);

impl sph_solvers::OdeSystem<f64> for Box2<'_> {
    type State = State<f64, 2>;
    fn rhs(&mut self, t: f64, y: &State<f64, 2>, dy: &mut State<f64, 2>) {
        self.0.rhs(t, y, &mut (), dy)
    }
    fn axpy(&self, y: &mut State<f64, 2>, a: f64, x: &State<f64, 2>) {
        y.axpy(a, x, false)
    }
    fn lincomb(&self, y: &mut State<f64, 2>, a: f64, b: f64, x: &State<f64, 2>) {
        y.lincomb(a, b, x, false)
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_embedded_box_decays_near_the_analytic_rate() {
        // 24 x 24 for 150 steps (t ~ 0.2): the user-defined Rusanov flux is dissipative, so the
        // decay rate is allowed 25 % (analytic: KE ~ e^{2bt}, b = -8 pi^2/100). The check fails
        // on a sign or factor error in either plugged-in model.
        let e = super::run(24, 150);
        let (t0, e0) = e[0];
        let (t1, e1) = *e.last().unwrap();
        let b = 0.5 * (e1 / e0).ln() / (t1 - t0);
        let exact = -8.0 * std::f64::consts::PI.powi(2) / 100.0;
        assert!((b / exact - 1.0).abs() < 0.25, "decay rate {b}, analytic {exact}");
    }
}
