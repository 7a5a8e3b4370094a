//! Wall boundary elements: zero-order consistency beside walls, the body-forced channel
//! (Morris et al. 1997's Poiseuille test) converging to the parabola, and Couette flow under
//! a sliding wall with fixed and with moving particles.

use sph_boundaries::{cartesian, segment};
use sph_kernel::*;
use sph_solvers::{RunConfig, Simulation, SspRk3};

/// A channel periodic in x with walls at y = 0 and y = 1, `ny` particles across.
fn channel(ny: usize, nx: usize) -> (Vec<Vector<f64, 2>>, f64, Walls<f64, 2>, Domain<f64, 2>) {
    let dx = 1.0 / ny as f64;
    let lx = nx as f64 * dx;
    let x = cartesian(Vector([0.0, 0.0]), [nx, ny], dx);
    let mut walls = segment(Vector([0.0, 0.0]), Vector([lx, 0.0]), dx, Vector([0.0, -1.0]));
    walls.extend(&segment(Vector([0.0, 1.0]), Vector([lx, 1.0]), dx, Vector([0.0, 1.0])));
    let mut domain = Domain::open(Vector([0.0, -1.0]), Vector([lx, 2.0]));
    domain.periodic = [true, false];
    (x, dx, walls, domain)
}

/// Largest momentum rate of a uniform state (pressure p(1.01) and a tangential velocity) beside
/// the walls, relative to the pressure force scale of one particle `2 p w_i / dx`.
fn uniform_residual(consistency: bool, h_over_dx: f64) -> f64 {
    let (x, dx, walls, domain) = channel(12, 12);
    let m = x.len();
    let rho = 1.01;
    let s = State::from_primitive(x, vec![dx * dx; m], &vec![rho; m], &vec![Vector([0.4, 0.0]); m]);
    let eos = Tait::new(1.0, 10.0);
    let cfg = Config {
        mu: 0.0,
        wall_consistency: consistency,
        ..Config::default()
    };
    let mut op = SphAle::new(
        WendlandC4,
        eos,
        Acoustic,
        VanLeer,
        Inviscid,
        Eulerian,
        cfg,
        domain,
        vec![h_over_dx * dx; m],
    )
    .with_walls(walls);
    let mut ds = State::zeros(m);
    op.rhs(0.0, &s, &mut (), &mut ds);
    let scale = 2.0 * eos.pressure(rho) * dx * dx / dx;
    ds.mom.iter().map(|q| q.norm()).fold(0.0, f64::max) / scale
}

#[test]
fn uniform_state_beside_walls_gives_zero_rhs() {
    for h in [1.3, 1.5, 2.0] {
        // With the consistency correction: round-off (each particle sums ~30 terms of size ~1).
        let on = uniform_residual(true, h);
        assert!(on < 1e-12, "h/dx = {h}: residual {on:e} with the correction");
        // Without it the plain sums miss by 0.3-2 % (method.md 5.1): the test can fail.
        let off = uniform_residual(false, h);
        assert!(
            off > 1e-4,
            "h/dx = {h}: residual {off:e} without the correction should be visible"
        );
    }
}

/// Steady body-forced flow between the walls: largest deviation of the velocity from
/// `u = g y (1 - y) / (2 nu)`, relative to `u_max = g / (8 nu)`.
fn forced_channel_error<V: Viscosity<f64, 2>>(ny: usize, viscosity: V) -> f64 {
    channel_error(ny, viscosity, Eulerian, 0.0)
}

/// Steady flow between the walls in `frame`: body-forced (`g = 1`, nu = 0.1) with the lid
/// at rest, or Couette flow with the upper wall sliding at `lid` and no force. The largest
/// deviation from `u = g y (1 - y) / (2 nu) + lid y`, relative to the largest speed.
fn channel_error<V: Viscosity<f64, 2>, F: Frame>(ny: usize, viscosity: V, frame: F, lid: f64) -> f64 {
    let (x, dx, mut walls, domain) = channel(ny, 8);
    let g = if lid == 0.0 { 1.0 } else { 0.0 };
    let upper = walls.len() / 2;
    for k in upper..walls.len() {
        walls.velocity[k] = Vector([lid, 0.0]);
    }
    let m = x.len();
    let nu = 0.1;
    let umax = g / (8.0 * nu) + lid;
    let eos = Tait::new(1.0, 10.0 * umax);
    let cfg = Config {
        mu: nu,
        gravity: Vector([g, 0.0]),
        ..Config::default()
    };
    let s = State::from_primitive(x, vec![dx * dx; m], &vec![1.0; m], &vec![Vector::zero(); m]);
    let op = SphAle::new(
        WendlandC4,
        eos,
        LowDissipation,
        VanLeer,
        viscosity,
        frame,
        cfg,
        domain,
        vec![1.5 * dx; m],
    )
    .with_walls(walls);
    let mut sim = Simulation::new(op, (), s);
    // Three viscous times H^2/nu: the slowest mode has decayed by e^-30.
    let run = RunConfig {
        cfl: 0.5,
        ..RunConfig::until(3.0 / nu, eos.c0())
    };
    sim.run(SspRk3, &run, &mut ()).expect("stable run");
    (0..m)
        .map(|i| {
            let y = sim.state.x[i][1];
            (sim.state.vel(i)[0] - g / (2.0 * nu) * y * (1.0 - y) - lid * y).abs() / umax
        })
        .fold(0.0, f64::max)
}

#[test]
fn couette_flow_is_exact_with_fixed_particles_and_needs_the_closure_when_they_move() {
    // The upper wall slides at 1 over the lower at rest, H/10: the linear profile is a steady
    // state of every consistent scheme. Fixed particles on the lattice keep it to round-off
    // (measured 1.2e-13). Particles of the ALE frame slide past each other row by row; their
    // areas no longer sum to zero, and the uniform viscous stress leaves a zero-order force:
    // 2.6e-3 of the wall speed at H/10 and 2.0e-3 at H/20 without the closure, 3.0e-4 (and
    // 5.5e-4 at H/20) with the tracked closure of 4 iterations per evaluation.
    let fixed = channel_error(10, FaceGradient, Eulerian, 1.0);
    assert!(fixed < 1e-11, "Eulerian Couette flow: {fixed:e}");
    let ale = |closure| {
        let frame = Ale {
            closure,
            ..Ale::default()
        };
        channel_error(10, FaceGradient, frame, 1.0)
    };
    let (off, tracked) = (ale(AreaClosure::Off), ale(AreaClosure::Tracked { iterations: 4 }));
    assert!(tracked < 6e-4, "ALE Couette flow with the tracked closure: {tracked:e}");
    assert!(off > 3.0 * tracked, "without the closure {off:e}, with it {tracked:e}");
}

#[test]
fn body_forced_channel_converges_to_the_parabola() {
    // Measured with the face-gradient model before the fluid-area closure: 0.95 % at H/10,
    // 0.19 % at H/20 (0.022 % at H/40); with it (it closes the band one to two supports from
    // the walls) 1.09 % and 0.30 % (order 1.8). Bounds: 1.5 % and 0.4 %, and an order above 1.5.
    let e10 = forced_channel_error(10, FaceGradient);
    let e20 = forced_channel_error(20, FaceGradient);
    eprintln!("forced channel: H/10 {e10:e}, H/20 {e20:e}");
    assert!(e10 < 0.015, "H/10: {e10}");
    assert!(e20 < 0.004, "H/20: {e20}");
    let order = (e10 / e20).log2();
    assert!(order > 1.5, "observed order {order} ({e10}, {e20})");
    // The paper's Morris model with the same walls is first order and far less accurate.
    let m20 = forced_channel_error(20, Morris);
    assert!(m20 > 3.0 * e20, "Morris {m20} against face-gradient {e20}");
}

/// The right-hand side beside walls of a non-uniform state with the Riemann solver `R`, the
/// limiter `L` and the viscous model `V`, each given as a type or as a run-time choice.
fn channel_rhs<R: RiemannSolver<f64>, L: Limiter, V: Viscosity<f64, 2>>(
    riemann: R,
    limiter: L,
    viscosity: V,
) -> State<f64, 2> {
    let (x, dx, walls, domain) = channel(12, 12);
    let m = x.len();
    let rho: Vec<f64> = x.iter().map(|p| 1.0 + 0.01 * (7.0 * p[0] + 3.0 * p[1]).sin()).collect();
    let v: Vec<Vector<f64, 2>> = x
        .iter()
        .map(|p| Vector([0.3 * (5.0 * p[1]).sin(), 0.1 * (3.0 * p[0]).cos()]))
        .collect();
    let s = State::from_primitive(x, vec![dx * dx; m], &rho, &v);
    let cfg = Config {
        mu: 0.01,
        ..Config::default()
    };
    let mut op = SphAle::new(
        WendlandC4,
        Tait::new(1.0, 10.0),
        riemann,
        limiter,
        viscosity,
        Eulerian,
        cfg,
        domain,
        vec![1.5 * dx; m],
    )
    .with_walls(walls);
    let mut ds = State::zeros(m);
    op.rhs(0.0, &s, &mut (), &mut ds);
    ds
}

#[test]
fn models_chosen_at_run_time_give_the_bits_of_their_types() {
    fn check<R: RiemannSolver<f64>, L: Limiter, V: Viscosity<f64, 2>>(
        typed: (R, L, V),
        chosen: (AnyRiemann, AnyLimiter, AnyViscosity),
    ) {
        let a = channel_rhs(typed.0, typed.1, typed.2);
        let b = channel_rhs(chosen.0, chosen.1, chosen.2);
        let names = (R::NAME, L::NAME, <V as Viscosity<f64, 2>>::NAME);
        assert!(a == b, "{names:?}: the run-time choice changed the right-hand side");
        assert!(a.mom.iter().all(|q| q.norm().is_finite()), "{names:?}: not finite");
        let chosen_names = (
            RiemannSolver::<f64>::name(&chosen.0),
            chosen.1.name(),
            Viscosity::<f64, 2>::name(&chosen.2),
        );
        assert_eq!(chosen_names, names);
    }
    use AnyLimiter as L;
    use AnyViscosity as V;
    let low = AnyRiemann::LowDissipation;
    check((LowDissipation, FirstOrder, Morris), (low, L::FirstOrder, V::Morris));
    check((LowDissipation, Minmod, Morris), (low, L::Minmod, V::Morris));
    check((LowDissipation, VanLeer, Morris), (low, L::VanLeer, V::Morris));
    check((LowDissipation, Unlimited, Morris), (low, L::Unlimited, V::Morris));
    check(
        (LowDissipation, FirstOrder, FaceGradient),
        (low, L::FirstOrder, V::FaceGradient),
    );
    check(
        (LowDissipation, Minmod, FaceGradient),
        (low, L::Minmod, V::FaceGradient),
    );
    check(
        (LowDissipation, VanLeer, FaceGradient),
        (low, L::VanLeer, V::FaceGradient),
    );
    check(
        (LowDissipation, Unlimited, FaceGradient),
        (low, L::Unlimited, V::FaceGradient),
    );
    check(
        (Acoustic, VanLeer, FaceGradient),
        (AnyRiemann::Acoustic, L::VanLeer, V::FaceGradient),
    );
    let exact = Exact::default();
    check(
        (exact, VanLeer, FaceGradient),
        (AnyRiemann::Exact(exact), L::VanLeer, V::FaceGradient),
    );
    // The choices differ from each other: a match that ran one model for all would fail here.
    let rhs = |r, l, v| channel_rhs::<AnyRiemann, AnyLimiter, AnyViscosity>(r, l, v);
    let base = rhs(low, L::VanLeer, V::Morris);
    assert!(
        base != rhs(low, L::FirstOrder, V::Morris),
        "the limiter choice changed nothing"
    );
    assert!(
        base != rhs(low, L::VanLeer, V::FaceGradient),
        "the viscosity choice changed nothing"
    );
    assert!(
        base != rhs(AnyRiemann::Acoustic, L::VanLeer, V::Morris),
        "the solver choice changed nothing"
    );
}
