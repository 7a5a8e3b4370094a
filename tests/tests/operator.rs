//! The SPH-ALE operator on periodic boxes: a uniform state is preserved to round-off (zero-order
//! consistency) in 2D and 3D, and mass and momentum are conserved to round-off in both frames.

use sph_boundaries::PeriodicBox;
use sph_kernel::*;

/// A small deterministic generator (xorshift) so the tests need no extra dependency.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    }
}

fn uniform_rhs_max<const D: usize, R: RiemannSolver<f64>, L: Limiter, V: Viscosity<f64, D>, F: Frame>(
    n: usize,
    riemann: R,
    limiter: L,
    viscosity: V,
    frame: F,
) -> (f64, f64) {
    let b = PeriodicBox::<f64, D>::new(1.0, n);
    let m = b.x.len();
    let v = Vector::from_fn(|k| 0.3 + 0.2 * k as f64);
    let rho = 1.02; // p != 0: the pressure flux is exercised
    let s = State::from_primitive(b.x.clone(), b.vol.clone(), &vec![rho; m], &vec![v; m]);
    let eos = Tait::new(1.0, 10.0);
    let cfg = Config {
        mu: 0.01,
        ..Config::default()
    };
    let mut op = SphAle::new(
        WendlandC4,
        eos,
        riemann,
        limiter,
        viscosity,
        frame,
        cfg,
        b.domain,
        vec![1.5 * b.dx; m],
    );
    let mut ds = State::zeros(m);
    op.rhs(0.0, &s, &mut (), &mut ds);
    // Scale of one particle's flux terms: 2 (rho v v + p) |A| w_i with |sum_j w_j |A_ij|| ~ 1/dx.
    let scale = 2.0 * (rho * v.norm2() + eos.pressure(rho)) * b.vol[0] / b.dx;
    let mom = ds.mom.iter().map(|q| q.norm()).fold(0.0, f64::max) / scale;
    let mass = ds.mass.iter().map(|q| q.abs()).fold(0.0, f64::max) / (2.0 * rho * v.norm() * b.vol[0] / b.dx);
    (mom, mass)
}

#[test]
fn uniform_state_gives_zero_rhs_in_2d_and_3d() {
    // Round-off level: each particle sums ~24 (2D) to ~110 (3D) terms of size ~1, so 1e-12
    // relative leaves a margin of about 100 ulps per term.
    let tol = 1e-12;
    let cases = [
        (
            "2d acoustic van-leer face-gradient eulerian",
            uniform_rhs_max::<2, _, _, _, _>(16, Acoustic, VanLeer, FaceGradient, Eulerian),
        ),
        (
            "2d low-dissipation minmod morris lagrangian",
            uniform_rhs_max::<2, _, _, _, _>(16, LowDissipation, Minmod, Morris, Lagrangian),
        ),
        (
            "2d exact first-order inviscid eulerian",
            uniform_rhs_max::<2, _, _, _, _>(16, Exact::default(), FirstOrder, Inviscid, Eulerian),
        ),
        (
            "3d acoustic van-leer face-gradient eulerian",
            uniform_rhs_max::<3, _, _, _, _>(8, Acoustic, VanLeer, FaceGradient, Eulerian),
        ),
        (
            "3d low-dissipation van-leer morris lagrangian",
            uniform_rhs_max::<3, _, _, _, _>(8, LowDissipation, VanLeer, Morris, Lagrangian),
        ),
    ];
    for (name, (mom, mass)) in cases {
        assert!(
            mom < tol && mass < tol,
            "{name}: relative momentum residual {mom:e}, mass residual {mass:e}"
        );
    }
}

/// Random density and velocity perturbations in a periodic box, `steps` RK3 steps: total mass
/// and momentum must not change beyond round-off.
fn conservation<F: Frame, const D: usize>(n: usize, steps: usize, jitter: f64) -> (f64, f64) {
    use sph_solvers::{RunConfig, Simulation, SspRk3};
    let b = PeriodicBox::<f64, D>::new(1.0, n);
    let m = b.x.len();
    let mut rng = Rng(0x9E3779B97F4A7C15);
    let x: Vec<Vector<f64, D>> =
        b.x.iter()
            .map(|x| *x + Vector::from_fn(|_| jitter * b.dx * rng.next()))
            .collect();
    let rho: Vec<f64> = (0..m).map(|_| 1.0 + 0.01 * rng.next()).collect();
    let v: Vec<Vector<f64, D>> = (0..m).map(|_| Vector::from_fn(|_| 0.5 * rng.next())).collect();
    let s = State::from_primitive(x, b.vol.clone(), &rho, &v);
    let eos = Tait::new(1.0, 10.0);
    let cfg = Config {
        mu: 0.01,
        ..Config::default()
    };
    let op = SphAle::new(
        WendlandC4,
        eos,
        LowDissipation,
        VanLeer,
        FaceGradient,
        F::default(),
        cfg,
        b.domain,
        vec![1.5 * b.dx; m],
    );
    let mut sim = Simulation::new(op, (), s);
    let (m0, p0) = (sim.state.total_mass(), sim.state.total_momentum());
    let run = RunConfig {
        max_steps: steps as u64,
        ..RunConfig::until(1.0, 10.0)
    };
    sim.run(SspRk3, &run, &mut ()).expect("stable run");
    let (m1, p1) = (sim.state.total_mass(), sim.state.total_momentum());
    // Momentum is compared to the momentum scale sum m |v|.
    let pscale: f64 = (0..m).map(|i| sim.state.mom[i].norm()).sum();
    ((m1 - m0).abs() / m0, (p1 - p0).norm() / pscale)
}

#[test]
fn mass_and_momentum_are_conserved_in_both_frames() {
    // 20 steps of ~10^3 particles: accumulated round-off stays near 1e-14; 1e-12 is the bound.
    let tol = 1e-12;
    for (name, (dm, dp)) in [
        ("eulerian 2d", conservation::<Eulerian, 2>(16, 20, 0.0)),
        ("lagrangian 2d", conservation::<Lagrangian, 2>(16, 20, 0.0)),
        ("eulerian 2d disordered", conservation::<Eulerian, 2>(16, 20, 0.2)),
        ("lagrangian 2d disordered", conservation::<Lagrangian, 2>(16, 20, 0.2)),
        ("eulerian 3d", conservation::<Eulerian, 3>(8, 5, 0.1)),
        ("lagrangian 3d", conservation::<Lagrangian, 3>(8, 5, 0.1)),
    ] {
        assert!(dm < tol, "{name}: relative mass change {dm:e}");
        assert!(dp < tol, "{name}: relative momentum change {dp:e}");
    }
}

/// A periodic `side x side` box with jittered density and random velocities (seeded), the
/// Eulerian operator with `riemann`, van Leer and face-gradient viscosity, as a simulation run
/// for `steps` SSP-RK3 steps after `prepare`.
fn jittered_run<R: RiemannSolver<f64>>(
    side: usize,
    seed: u64,
    riemann: R,
    steps: u64,
    prepare: impl FnOnce(
        &mut sph_solvers::Simulation<f64, 2, WendlandC4, Tait<f64>, R, VanLeer, FaceGradient, Eulerian, ()>,
    ),
) -> sph_solvers::Simulation<f64, 2, WendlandC4, Tait<f64>, R, VanLeer, FaceGradient, Eulerian, ()> {
    use sph_solvers::{RunConfig, Simulation, SspRk3};
    let b = PeriodicBox::<f64, 2>::new(1.0, side);
    let m = b.x.len();
    let mut rng = Rng(seed);
    let rho: Vec<f64> = (0..m).map(|_| 1.0 + 0.01 * rng.next()).collect();
    let v: Vec<Vector<f64, 2>> = (0..m).map(|_| Vector::from_fn(|_| 0.5 * rng.next())).collect();
    let s = State::from_primitive(b.x.clone(), b.vol.clone(), &rho, &v);
    let cfg = Config {
        mu: 0.01,
        ..Config::default()
    };
    let op = SphAle::new(
        WendlandC4,
        Tait::new(1.0, 10.0),
        riemann,
        VanLeer,
        FaceGradient,
        Eulerian,
        cfg,
        b.domain,
        vec![1.5 * b.dx; m],
    );
    let mut sim = Simulation::new(op, (), s);
    prepare(&mut sim);
    let cfg = RunConfig {
        max_steps: steps,
        ..RunConfig::until(1.0, 10.0)
    };
    sim.run(SspRk3, &cfg, &mut ()).unwrap();
    sim
}

#[test]
fn serial_and_threaded_runs_are_bit_identical() {
    use sph_solvers::Parallelism;
    let run = |exec: Parallelism| jittered_run(48, 7, Acoustic, 5, |sim| sim.exec = exec).state;
    let a = run(Parallelism::Serial);
    let b = run(Parallelism::best());
    assert!(a == b, "threaded run differs from the serial one");
}

#[test]
fn stage_timing_sees_every_stage_and_changes_nothing() {
    use sph_solvers::StageTimes;
    let plain = jittered_run(24, 11, LowDissipation, 4, |_| {});
    let timed = jittered_run(24, 11, LowDissipation, 4, |sim| {
        sim.stage_times = Some(StageTimes::default())
    });
    assert!(plain.stage_times.is_none());
    assert!(plain.state == timed.state, "timing the stages changed the result");
    let times = timed.stage_times.expect("stage times were requested");
    let evaluations = timed.evaluations;
    assert_eq!(evaluations, 12, "4 SSP-RK3 steps");
    // The Eulerian frame builds once; every other stage runs at every evaluation (the gradient
    // pass too: van Leer and the face-gradient viscosity need it).
    for (stage, t, calls) in times.rows() {
        let expected = if stage == Stage::Build { 1 } else { evaluations };
        assert_eq!(calls, expected, "{}", stage.name());
        assert!(
            t.as_nanos() > 0 || stage == Stage::Boundary,
            "{} took no time",
            stage.name()
        );
    }
    assert!(times.time(Stage::PairFluxes) > times.time(Stage::Primitives));
}
