//! The SPH-ALE operator on periodic boxes: a uniform state is preserved to round-off (zero-order
//! consistency) in 2D and 3D, and mass and momentum are conserved to round-off in both frames.

use sph_boundaries::random::SplitMix64;
use sph_boundaries::PeriodicBox;
use sph_kernel::*;

/// The workspace's seeded generator, uniform in `[-1/2, 1/2)`.
struct Rng(SplitMix64);
impl Rng {
    fn new(seed: u64) -> Self {
        Rng(SplitMix64::new(seed))
    }
    fn next(&mut self) -> f64 {
        self.0.uniform() - 0.5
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
    let mut rng = Rng::new(0x9E3779B97F4A7C15);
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
fn mass_and_momentum_are_conserved_in_every_frame() {
    // 20 steps of ~10^3 particles: accumulated round-off stays near 1e-14; 1e-12 is the bound.
    let tol = 1e-12;
    for (name, (dm, dp)) in [
        ("eulerian 2d", conservation::<Eulerian, 2>(16, 20, 0.0)),
        ("lagrangian 2d", conservation::<Lagrangian, 2>(16, 20, 0.0)),
        ("eulerian 2d disordered", conservation::<Eulerian, 2>(16, 20, 0.2)),
        ("lagrangian 2d disordered", conservation::<Lagrangian, 2>(16, 20, 0.2)),
        ("eulerian 3d", conservation::<Eulerian, 3>(8, 5, 0.1)),
        ("lagrangian 3d", conservation::<Lagrangian, 3>(8, 5, 0.1)),
        ("ale 3d", conservation::<Ale, 3>(8, 5, 0.1)),
    ] {
        assert!(dm < tol, "{name}: relative mass change {dm:e}");
        assert!(dp < tol, "{name}: relative momentum change {dp:e}");
    }
}

/// A periodic `side x side` box of unit size, with densities `1 +- amplitude / 2` and
/// velocity components in `+-0.25`, drawn from `seed`.
fn jittered_state(side: usize, seed: u64, amplitude: f64) -> (PeriodicBox<f64, 2>, State<f64, 2>) {
    let b = PeriodicBox::<f64, 2>::new(1.0, side);
    let m = b.x.len();
    let mut rng = Rng::new(seed);
    let rho: Vec<f64> = (0..m).map(|_| 1.0 + amplitude * rng.next()).collect();
    let v: Vec<Vector<f64, 2>> = (0..m).map(|_| Vector::from_fn(|_| 0.5 * rng.next())).collect();
    let s = State::from_primitive(b.x.clone(), b.vol.clone(), &rho, &v);
    (b, s)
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
    let (b, s) = jittered_state(side, seed, 0.01);
    let m = b.x.len();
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
    // The Eulerian frame builds once (its one search part of the build), has no Verlet list
    // to search and never shifts; every other stage runs at every evaluation (the gradient
    // pass too: van Leer and the face-gradient viscosity need it).
    for (stage, t, calls) in times.rows() {
        let expected = match stage {
            Stage::Build => 1,
            Stage::Search | Stage::Shifting => 0,
            _ => evaluations,
        };
        assert_eq!(calls, expected, "{}", stage.name());
        assert!(
            t.as_nanos() > 0 || matches!(stage, Stage::Boundary | Stage::Search | Stage::Shifting),
            "{} took no time",
            stage.name()
        );
    }
    assert!(times.time(Stage::PairFluxes) > times.time(Stage::Primitives));
}

/// The Eulerian right-hand side summed pair by pair, one pair at a time, from the operator's
/// public pair geometry and primitives: the arithmetic the staged, blocked pair loop must
/// reproduce bit for bit (periodic box, no walls, no ghosts).
fn one_pair_at_a_time<R: RiemannSolver<f64>, E: Eos<f64>>(
    op: &SphAle<f64, 2, WendlandC4, E, R, VanLeer, FaceGradient, Eulerian>,
    s: &State<f64, 2>,
) -> (Vec<f64>, Vec<Vector<f64, 2>>) {
    let (pr, p) = (&op.prim, &op.pairs);
    let flux = |q: usize| {
        let (i, j) = (p.i[q] as usize, p.j[q] as usize);
        let dxji = -p.xij[q];
        let (n, a) = (p.n[q], p.area[q]);
        let d = pr.rho[j] - pr.rho[i];
        let rho_l = pr.rho[i] + 0.5 * VanLeer.limit(pr.grad_rho[i].dot(&dxji), d);
        let rho_r = pr.rho[j] - 0.5 * VanLeer.limit(pr.grad_rho[j].dot(&dxji), d);
        let (mut v_l, mut v_r) = (pr.v[i], pr.v[j]);
        for c in 0..2 {
            let d = pr.v[j][c] - pr.v[i][c];
            v_l[c] += 0.5 * VanLeer.limit(pr.grad_v[i].0[c].dot(&dxji), d);
            v_r[c] -= 0.5 * VanLeer.limit(pr.grad_v[j].0[c].dot(&dxji), d);
        }
        let left = Side::from_eos(&op.eos, rho_l, v_l.dot(&n));
        let right = Side::from_eos(&op.eos, rho_r, v_r.dot(&n));
        let star = op.riemann.solve(&op.eos, &left, &right, 0.0);
        let vk = if star.u >= 0.0 { v_l } else { v_r };
        let v_e = vk + n * (star.u - vk.dot(&n));
        let rel = v_e.dot(&a);
        let wij = s.vol[i] * s.vol[j];
        let mut mom = (v_e * (star.rho * rel) + a * star.p) * (2.0 * wij);
        let vp = op.viscosity.pair(&ViscousPair {
            x_ij: p.xij[q],
            r: p.r[q],
            inv_r: p.inv_r[q],
            n,
            grad_w: a,
            v_i: pr.v[i],
            v_j: pr.v[j],
            grad_v_i: pr.grad_v[i],
            grad_v_j: pr.grad_v[j],
            mu: op.config.mu,
            eta2: p.eta2[q],
        });
        mom -= vp * wij;
        (2.0 * star.rho * rel * wij, mom)
    };
    let fluxes: Vec<_> = (0..p.i.len()).map(flux).collect();
    let inc = &op.incidence;
    (0..s.len())
        .map(|i| {
            let (mut mass, mut mom) = (0.0, Vector::zero());
            for &e in &inc.items[inc.start[i] as usize..inc.start[i + 1] as usize] {
                let (fm, fv) = fluxes[(e >> 1) as usize];
                let sign = if e & 1 == 0 { -1.0 } else { 1.0 };
                mass += sign * fm;
                mom += fv * sign;
            }
            (mass, mom)
        })
        .unzip()
}

fn check_blocked_against_one_pair_at_a_time<R: RiemannSolver<f64>, E: Eos<f64>>(riemann: R, eos: E, isa: Isa) {
    // 23 x 23 particles: a pair count that is not a multiple of the block.
    let (b, s) = jittered_state(23, 3, 0.02);
    let m = b.x.len();
    let cfg = Config {
        mu: 0.01,
        ..Config::default()
    };
    let h = vec![1.5 * b.dx; m];
    let mut op = SphAle::new(
        WendlandC4,
        eos,
        riemann,
        VanLeer,
        FaceGradient,
        Eulerian,
        cfg,
        b.domain,
        h,
    )
    .with_isa(isa);
    let mut ds = State::zeros(m);
    op.rhs(0.0, &s, &mut (), &mut ds);
    assert!(op.pairs.i.len() % 32 != 0);
    let (mass, mom) = one_pair_at_a_time(&op, &s);
    let name = format!("{} with {}", R::NAME, op.isa().name());
    assert!(
        ds.mass.iter().any(|&d| d != 0.0),
        "{name}: the test state must not be steady"
    );
    for i in 0..m {
        assert_eq!(
            ds.mass[i].to_bits(),
            mass[i].to_bits(),
            "{name}: mass rate of particle {i}"
        );
        let bits = |v: Vector<f64, 2>| v.0.map(f64::to_bits);
        assert_eq!(bits(ds.mom[i]), bits(mom[i]), "{name}: momentum rate of particle {i}");
    }
}

#[test]
fn the_blocked_pair_loop_gives_the_bits_of_a_one_pair_at_a_time_loop() {
    for isa in Isa::ALL {
        // Tait with gamma = 7 takes the written-out branch of `Eos::states`, gamma = 1.4 the
        // general one, LinearEos the trait's default.
        check_blocked_against_one_pair_at_a_time(LowDissipation, Tait::new(1.0, 10.0), isa);
        check_blocked_against_one_pair_at_a_time(Acoustic, Tait::with_gamma(1.0, 10.0, 1.4), isa);
        check_blocked_against_one_pair_at_a_time(Exact::default(), Tait::new(1.0, 10.0), isa);
        check_blocked_against_one_pair_at_a_time(LowDissipation, LinearEos::new(1.0, 10.0), isa);
    }
}

#[test]
fn every_instruction_set_gives_the_same_bits() {
    let run = |isa: Isa| {
        jittered_run(30, 5, LowDissipation, 4, |sim| {
            sim.op = sim.op.clone().with_isa(isa);
            assert_eq!(sim.op.isa(), if isa.supported() { isa } else { Isa::Baseline });
        })
        .state
    };
    let base = run(Isa::Baseline);
    for isa in Isa::ALL {
        if !isa.supported() {
            eprintln!("{} is not supported on this CPU: not compared", isa.name());
        }
        assert!(run(isa) == base, "{} differs from the baseline", isa.name());
    }
}

/// The Eulerian operator of the jittered box (`mu = 0.01`, van Leer, face-gradient), with the
/// cross-axis interface velocity central or upwind.
fn box_operator(
    b: &PeriodicBox<f64, 2>,
    central_tangential: bool,
) -> SphAle<f64, 2, WendlandC4, Tait<f64>, LowDissipation, VanLeer, FaceGradient, Eulerian> {
    let cfg = Config {
        mu: 0.01,
        central_tangential,
        ..Config::default()
    };
    let m = b.x.len();
    SphAle::new(
        WendlandC4,
        Tait::new(1.0, 10.0),
        LowDissipation,
        VanLeer,
        FaceGradient,
        Eulerian,
        cfg,
        b.domain,
        vec![1.5 * b.dx; m],
    )
}

#[test]
fn the_mass_flux_through_a_plane_balances_the_mass_rate_between_two_planes() {
    // Mass moves between particles only through the pair fluxes, so the mass rate of the
    // particles between two planes is the flux through the first less the flux through the
    // second, for any state: the definition of `mass_flux_through`, to round-off.
    let (b, s) = jittered_state(20, 7, 0.05);
    let mut op = box_operator(&b, false);
    let mut ds = State::zeros(s.len());
    op.rhs(0.0, &s, &mut (), &mut ds);
    for (x1, x2) in [(0.3, 0.7), (0.12, 0.91), (0.5, 0.55)] {
        let inside: f64 = (0..s.len())
            .filter(|&i| s.x[i][0] >= x1 && s.x[i][0] < x2)
            .map(|i| ds.mass[i])
            .sum();
        let through = op.mass_flux_through(&s.x, 0, x1) - op.mass_flux_through(&s.x, 0, x2);
        let scale: f64 = (0..op.pair_count()).map(|q| op.pair_mass_flux(q).unwrap().abs()).sum();
        assert!(
            (inside - through).abs() < 1e-13 * scale,
            "{x1}..{x2}: {inside} against {through}"
        );
    }
    // The flux through a plane of a uniform stream is rho u_x times the box's side (the
    // corrected kernel gradients sum to the section exactly on a lattice).
    let m = b.x.len();
    let (rho, v) = (1.02, Vector([0.3, 0.2]));
    let uniform = State::from_primitive(b.x.clone(), b.vol.clone(), &vec![rho; m], &vec![v; m]);
    op.rhs(0.0, &uniform, &mut (), &mut ds);
    let q = op.mass_flux_through(&uniform.x, 0, 0.3);
    assert!(
        (q - rho * v[0]).abs() < 1e-12,
        "uniform stream: {q} against {}",
        rho * v[0]
    );
    assert_eq!(op.mass_flux_through(&uniform.x, 1, 2.0), 0.0);
    // Before the first evaluation there is nothing to sum.
    let fresh = box_operator(&b, false);
    assert_eq!(
        (fresh.pair_mass_flux(0), fresh.mass_flux_through(&s.x, 0, 0.3)),
        (None, 0.0)
    );
}

#[test]
fn the_central_cross_axis_velocity_keeps_uniform_states_and_conservation() {
    // The mean of the two sides in place of the upwind side: a uniform stream still gives a
    // zero right-hand side, every pair still trades momentum antisymmetrically (mass and
    // momentum conserved to round-off), and a sheared state feels a different momentum rate.
    let b = PeriodicBox::<f64, 2>::new(1.0, 16);
    let m = b.x.len();
    let uniform = State::from_primitive(b.x.clone(), b.vol.clone(), &vec![1.02; m], &vec![Vector([0.3, 0.2]); m]);
    let mut op = box_operator(&b, true);
    let mut ds = State::zeros(m);
    op.rhs(0.0, &uniform, &mut (), &mut ds);
    let largest = (0..m).map(|i| ds.mom[i].norm()).fold(0.0f64, f64::max);
    assert!(largest < 1e-12, "uniform stream: momentum rate {largest}");
    let (_, s) = jittered_state(16, 11, 0.02);
    op.rhs(0.0, &s, &mut (), &mut ds);
    let (mass, mom) = (
        (0..m).map(|i| ds.mass[i]).sum::<f64>(),
        (0..m).fold(Vector::<f64, 2>::zero(), |a, i| a + ds.mom[i]),
    );
    let scale: f64 = (0..m).map(|i| ds.mom[i].norm()).sum();
    assert!(
        mass.abs() < 1e-13 * scale && mom.norm() < 1e-13 * scale,
        "{mass} {mom:?}"
    );
    let mut upwind = box_operator(&b, false);
    let mut du = State::zeros(m);
    upwind.rhs(0.0, &s, &mut (), &mut du);
    let change = (0..m).map(|i| (ds.mom[i] - du.mom[i]).norm()).fold(0.0f64, f64::max);
    assert!(
        change > 1e-6 * scale / m as f64,
        "the central choice changed nothing: {change}"
    );
}
