//! Open boundaries in a tube periodic across: a plane acoustic pulse meets the inlet (the
//! velocity inlet reflects it, the non-reflecting inlet lets it out) or the outlet (which lets
//! it out), a raised outlet pressure leaves the mean inflow at the imposed velocity only
//! when the inlet's far-field pressure relaxes, and pressure boundaries at both ends hold
//! their pressure whatever the flow through them.

use sph_boundaries::{OpenBoundaries, OpenKind, OpenZone};
use sph_kernel::*;
use sph_solvers::{RunConfig, Simulation, SspRk3};

const DX: f64 = 1.0 / 40.0;
const NX: usize = 120; // tube length 3
const NY: usize = 4;
const C0: f64 = 10.0;
const U: f64 = 1.0;

type Tube =
    Simulation<f64, 2, WendlandC4, Tait<f64>, LowDissipation, VanLeer, FaceGradient, Eulerian, OpenBoundaries<f64, 2>>;

/// The tube with `inlet` at `x = 0`, a pressure outlet at `p_out` at `x = 3`, a uniform stream
/// `U` and, on top, a plane pulse of pressure amplitude `pulse` centred at `x = 1.5`, running
/// upstream (`toward = -1`, to the inlet) or downstream (`toward = 1`, to the outlet).
fn tube(inlet: OpenKind<f64, 2>, p_out: f64, pulse: f64, toward: f64) -> Tube {
    let outlet = OpenKind::PressureOutlet {
        pressure: p_out,
        reference_velocity: Vector([U, 0.0]),
    };
    tube_between(inlet, outlet, pulse, toward)
}

/// The tube of [`tube`] with `outlet` at `x = 3`.
fn tube_between(inlet: OpenKind<f64, 2>, outlet: OpenKind<f64, 2>, pulse: f64, toward: f64) -> Tube {
    let h = 1.5 * DX;
    let layers = (WendlandC4::radius(h) / DX).ceil() as usize;
    let length = NX as f64 * DX;
    let column = |x: f64| (0..NY).map(move |j| Vector([x, (j as f64 + 0.5) * DX]));
    let mut x: Vec<Vector<f64, 2>> = (0..NX).flat_map(|i| column((i as f64 + 0.5) * DX)).collect();
    let n_active = x.len();
    let inlet_ids: Vec<usize> = (x.len()..x.len() + layers * NY).collect();
    x.extend((0..layers).flat_map(|k| column(-(k as f64 + 0.5) * DX)));
    let outlet_ids: Vec<usize> = (x.len()..x.len() + layers * NY).collect();
    x.extend((0..layers).flat_map(|k| column(length + (k as f64 + 0.5) * DX)));
    let n = x.len();
    let hv = vec![h; n];
    let zin = OpenZone::new::<WendlandC4>(
        inlet,
        Vector([0.0, 0.0]),
        Vector([-1.0, 0.0]),
        inlet_ids,
        &x,
        &hv,
        n_active,
    )
    .unwrap();
    let zout = OpenZone::new::<WendlandC4>(
        outlet,
        Vector([length, 0.0]),
        Vector([1.0, 0.0]),
        outlet_ids,
        &x,
        &hv,
        n_active,
    )
    .unwrap();
    let pad = (layers + 2) as f64 * DX;
    let domain = Domain {
        lo: Vector([-pad, 0.0]),
        hi: Vector([length + pad, NY as f64 * DX]),
        periodic: [false, true],
    };
    // Linear acoustics: d rho = dp / c0^2, and a wave running along `toward` has
    // du = toward dp / (rho0 c0).
    let dp = |x: &Vector<f64, 2>| pulse * (-((x[0] - 1.5) / 0.15).powi(2)).exp();
    let rho: Vec<f64> = x.iter().map(|x| 1.0 + dp(x) / (C0 * C0)).collect();
    let v: Vec<Vector<f64, 2>> = x.iter().map(|x| Vector([U + toward * dp(x) / C0, 0.0])).collect();
    let state = State::from_primitive(x, vec![DX * DX; n], &rho, &v);
    let op = SphAle::new(
        WendlandC4,
        Tait::new(1.0, C0),
        LowDissipation,
        VanLeer,
        FaceGradient,
        Eulerian,
        Config {
            mu: 1e-3,
            ..Config::default()
        },
        domain,
        hv,
    )
    .with_ghosts(n_active);
    Simulation::new(op, OpenBoundaries { zones: vec![zin, zout] }, state)
}

fn run_to(sim: &mut Tube, t_end: f64) {
    let cfg = RunConfig {
        cfl: 0.8,
        ..RunConfig::until(t_end, C0)
    };
    sim.run(SspRk3, &cfg, &mut ()).unwrap();
}

/// Largest pressure deviation from `p0` over the fluid particles.
fn largest_pressure_deviation(sim: &Tube, p0: f64) -> f64 {
    let eos = Tait::new(1.0, C0);
    let n_active = NX * NY;
    (0..n_active)
        .map(|i| (eos.pressure(sim.state.mass[i] / sim.state.vol[i]) - p0).abs())
        .fold(0.0, f64::max)
}

fn mean_velocity(sim: &Tube) -> f64 {
    let n_active = NX * NY;
    (0..n_active)
        .map(|i| sim.state.mom[i][0] / sim.state.mass[i])
        .sum::<f64>()
        / n_active as f64
}

#[test]
fn a_plane_pulse_leaves_through_the_non_reflecting_inlet_and_bounces_off_the_velocity_inlet() {
    let velocity = Vector([U, 0.0]);
    let amplitude = 1e-2;
    // The pulse reaches the inlet at t = 1.5 / (c0 - U) = 0.17; a reflection would be back at
    // x = 0.75 by t = 0.24, while the incident pulse has left the domain.
    let t1 = 1.5 / (C0 - U) + 0.75 / (C0 + U);
    let mut left = Vec::new();
    for inlet in [
        OpenKind::VelocityInlet { velocity },
        OpenKind::NonReflectingInlet {
            velocity,
            relaxation: 1.0,
        },
    ] {
        let mut sim = tube(inlet, 0.0, amplitude, -1.0);
        let before = largest_pressure_deviation(&sim, 0.0);
        run_to(&mut sim, t1);
        left.push(largest_pressure_deviation(&sim, 0.0) / before);
    }
    eprintln!(
        "pressure left in the tube, over the pulse's: velocity inlet {:.4}, non-reflecting {:.4}",
        left[0], left[1]
    );
    // A velocity inlet sends the pulse back whole (measured: 0.937 of it, the rest lost to
    // numerical dissipation on the way).
    assert!(left[0] > 0.8, "velocity inlet: {}", left[0]);
    // The non-reflecting inlet lets it out. The relaxation alone would reflect
    // |R| = 1/sqrt(1 + 4 omega^2 tau^2) < 1 % of this pulse; the ghosts' discretisation leaves
    // 0.038 (mirror images of the outgoing invariant without the linear continuation: 0.19).
    assert!(left[1] < 0.05, "non-reflecting inlet: {}", left[1]);
}

#[test]
fn a_plane_pulse_leaves_through_the_pressure_outlet() {
    let amplitude = 1e-2;
    // The pulse reaches the outlet at t = 1.5 / (c0 + U) = 0.14; a reflection would be back at
    // x = 2.25 by t = 0.22, while the incident pulse has left the domain.
    let t1 = 1.5 / (C0 + U) + 0.75 / (C0 - U);
    let inlet = OpenKind::NonReflectingInlet {
        velocity: Vector([U, 0.0]),
        relaxation: 1.0,
    };
    let mut sim = tube(inlet, 0.0, amplitude, 1.0);
    let before = largest_pressure_deviation(&sim, 0.0);
    run_to(&mut sim, t1);
    let left = largest_pressure_deviation(&sim, 0.0) / before;
    eprintln!("pressure left in the tube, over the pulse's: pressure outlet {left:.4}");
    // Measured: 0.078 (the section-mean characteristic condition on mirror images; continuing
    // the outgoing invariant linearly into the ghosts, as the inlet does, gave 0.037).
    assert!(left < 0.1, "pressure outlet: {left}");
}

#[test]
fn the_mean_inflow_returns_to_the_imposed_velocity_when_the_far_field_pressure_relaxes() {
    let velocity = Vector([U, 0.0]);
    let p_out = 0.05;
    let mut deficit = Vec::new();
    for relaxation in [f64::INFINITY, 0.2] {
        let mut sim = tube(OpenKind::NonReflectingInlet { velocity, relaxation }, p_out, 0.0, -1.0);
        run_to(&mut sim, 3.0);
        deficit.push(U - mean_velocity(&sim));
        if relaxation.is_finite() {
            // The whole tube then sits at the outlet pressure.
            let dp = largest_pressure_deviation(&sim, p_out);
            assert!(dp < 1e-3 * p_out / 0.05, "pressure off the outlet's by {dp}");
        }
    }
    eprintln!(
        "mean velocity deficit: frozen far field {:.3e}, relaxed {:.3e}",
        deficit[0], deficit[1]
    );
    // Frozen at its first value (p = 0), the far field lets the inflow drop by
    // p_out / (2 rho0 c0) = 2.5e-3: the inlet and outlet split the pressure step between them.
    assert!(
        (deficit[0] / (p_out / (2.0 * C0)) - 1.0).abs() < 0.05,
        "frozen: {}",
        deficit[0]
    );
    // Relaxed over 0.2 D/U, the deficit is gone 15 relaxation times later.
    assert!(deficit[1].abs() < 1e-5, "relaxed: {}", deficit[1]);
}

#[test]
fn the_inlet_memory_round_trips_and_bad_input_is_an_error() {
    let velocity = Vector([U, 0.0]);
    let mut sim = tube(
        OpenKind::NonReflectingInlet {
            velocity,
            relaxation: 0.5,
        },
        0.05,
        0.0,
        -1.0,
    );
    let fresh = sim.bc.memory();
    assert!(fresh.len() == 2 && fresh.iter().all(|v| v.is_nan()), "{fresh:?}");
    run_to(&mut sim, 0.1);
    let m = sim.bc.memory();
    assert!(m.iter().all(|v| v.is_finite()) && m[1] > 0.0, "{m:?}");
    let mut other = tube(
        OpenKind::NonReflectingInlet {
            velocity,
            relaxation: 0.5,
        },
        0.05,
        0.0,
        -1.0,
    );
    other.bc.restore_memory(&m).unwrap();
    assert_eq!(other.bc.memory(), m);
    let e = other.bc.restore_memory(&[1.0]).unwrap_err();
    assert!(e.contains("keep 2 values") && e.contains("1 were given"), "{e}");
    other.bc.restore_memory(&[]).unwrap();
    assert!(other.bc.memory().iter().all(|v| v.is_nan()));
    // A velocity inlet and an outlet keep nothing.
    assert!(tube(OpenKind::VelocityInlet { velocity }, 0.0, 0.0, -1.0)
        .bc
        .memory()
        .is_empty());
    // The relaxation time must be positive.
    for relaxation in [0.0, -1.0, f64::NAN] {
        let x = vec![Vector([0.5 * DX, 0.5 * DX]), Vector([-0.5 * DX, 0.5 * DX])];
        let h = vec![1.5 * DX; 2];
        let kind = OpenKind::NonReflectingInlet { velocity, relaxation };
        let e =
            OpenZone::new::<WendlandC4>(kind, Vector([0.0, 0.0]), Vector([-1.0, 0.0]), vec![1], &x, &h, 1).unwrap_err();
        assert!(e.contains("relaxation"), "{e}");
    }
}

#[test]
fn pressure_boundaries_at_both_ends_hold_their_pressure_whatever_the_flow() {
    // A stream U at p = 0 between two ends that hold p = 0.05: the step enters from both ends
    // as acoustic waves, which leave, and the tube settles at the held pressure with the
    // stream still running. With a fixed reference velocity instead (the pressure outlet's,
    // here 1 % below the stream's, at the inlet), the inlet's characteristic condition
    // `p + Z u_n = p_given + Z u_ref` and the held pressure at the outlet leave the stream
    // only the reference velocity: a pressure condition that fixes the flow rate.
    let p = 0.05;
    let hold = OpenKind::Pressure {
        pressure: p,
        relaxation: 0.2,
    };
    let mut sim = tube_between(hold, hold, 0.0, 1.0);
    assert_eq!(sim.bc.memory().len(), 4);
    run_to(&mut sim, 3.0);
    let dp = largest_pressure_deviation(&sim, p);
    let u = mean_velocity(&sim);
    eprintln!("held pressure: largest deviation {dp:.3e}, mean velocity {u:.6}");
    assert!(dp < 1e-3 * p, "pressure off the held one by {dp}");
    // The waves carried du = +-dp / (rho c) = 5e-3 each way: the stream keeps its speed.
    assert!((u - U).abs() < 2e-3, "mean velocity {u}");
    let m = sim.bc.memory();
    // Each end's memory: the relaxed normal velocity (outward) and its time.
    assert!(
        (m[0] + u).abs() < 1e-3 && (m[2] - u).abs() < 1e-3 && m[1] > 2.9,
        "{m:?}"
    );
    let fixed = OpenKind::PressureOutlet {
        pressure: p,
        reference_velocity: Vector([0.99 * U, 0.0]),
    };
    let mut off = tube_between(fixed, hold, 0.0, 1.0);
    run_to(&mut off, 3.0);
    let slowed = U - mean_velocity(&off);
    eprintln!("with a fixed reference velocity 1 % below the stream: the stream slowed by {slowed:.3e}");
    assert!((slowed / (0.01 * U) - 1.0).abs() < 0.2, "{slowed}");
    // A pressure boundary's relaxation must be positive, too.
    let x = vec![Vector([0.5 * DX, 0.5 * DX]), Vector([-0.5 * DX, 0.5 * DX])];
    let h = vec![1.5 * DX; 2];
    let kind = OpenKind::Pressure {
        pressure: p,
        relaxation: 0.0,
    };
    let e = OpenZone::new::<WendlandC4>(kind, Vector([0.0, 0.0]), Vector([-1.0, 0.0]), vec![1], &x, &h, 1).unwrap_err();
    assert!(e.contains("pressure boundary needs a positive relaxation"), "{e}");
}
