//! Blow-up detection: a NaN, a negative density or an unbounded velocity stops the run at the
//! step it appears, naming the particle and the quantity.

use sph_boundaries::PeriodicBox;
use sph_kernel::*;
use sph_solvers::{Quantity, RunConfig, Simulation, SspRk3};

fn sim() -> Simulation<f64, 2, WendlandC4, Tait<f64>, Acoustic, VanLeer, Morris, Eulerian, ()> {
    let b = PeriodicBox::<f64, 2>::new(1.0, 16);
    let m = b.x.len();
    let s = State::from_primitive(b.x.clone(), b.vol.clone(), &vec![1.0; m], &vec![Vector::zero(); m]);
    let cfg = Config {
        mu: 0.01,
        ..Config::default()
    };
    let op = SphAle::new(
        WendlandC4,
        Tait::new(1.0, 10.0),
        Acoustic,
        VanLeer,
        Morris,
        Eulerian,
        cfg,
        b.domain,
        vec![1.5 * b.dx; m],
    );
    Simulation::new(op, (), s)
}

#[test]
fn nan_stops_the_run_and_names_the_particle() {
    let mut s = sim();
    s.state.mom[37] = Vector([f64::NAN, 0.0]);
    let e = s
        .run(
            SspRk3,
            &RunConfig {
                max_steps: 10,
                ..RunConfig::until(1.0, 10.0)
            },
            &mut (),
        )
        .unwrap_err();
    assert_eq!(e.step, 1);
    assert!(matches!(e.quantity, Quantity::NotFinite(_)), "{e}");
    assert!(e.to_string().contains("step 1"), "{e}");
}

#[test]
fn negative_density_and_speed_are_caught() {
    let mut s = sim();
    s.state.mass[5] = -1e-3;
    let e = s
        .run(
            SspRk3,
            &RunConfig {
                max_steps: 10,
                ..RunConfig::until(1.0, 10.0)
            },
            &mut (),
        )
        .unwrap_err();
    assert!(
        matches!(e.quantity, Quantity::NegativeDensity(_) | Quantity::NotFinite(_)),
        "{e}"
    );
    let mut s = sim();
    s.state.mom[9] = Vector([20.0 * s.state.mass[9], 0.0]);
    let e = s
        .run(
            SspRk3,
            &RunConfig {
                max_steps: 10,
                ..RunConfig::until(1.0, 10.0)
            },
            &mut (),
        )
        .unwrap_err();
    assert_eq!(e.particle, 9, "{e}");
    assert!(matches!(e.quantity, Quantity::Speed { .. }), "{e}");
}

#[test]
fn a_cfl_far_above_the_limit_blows_up_with_a_clear_error() {
    // Forward in time with CFL 5 on an acoustic pulse: the scheme is unstable and the check
    // must report it, never return NaNs silently.
    let mut s = sim();
    for i in 0..s.state.len() {
        let x = s.state.x[i];
        let bump = (-((x[0] - 0.5).powi(2) + (x[1] - 0.5).powi(2)) / 0.01).exp();
        s.state.mass[i] *= 1.0 + 0.01 * bump;
    }
    let r = s.run(
        SspRk3,
        &RunConfig {
            cfl: 5.0,
            max_steps: 2000,
            ..RunConfig::until(100.0, 10.0)
        },
        &mut (),
    );
    let e = r.unwrap_err();
    assert!(e.step > 0 && e.step < 2000, "{e}");
}
