//! Stability stress tests at CI size: conservation over a long-ish run, the CFL predicted by
//! the linearised operator against the one actual runs find, and provoked failures that stop
//! the run with the quantity named, a non-zero exit code and the last good state saved.

#[cfg(feature = "stability")]
use cli::studies::stability::{self, Stability};
use cli::studies::stress::{self, Provoke};
use cli::CaseError;
use sph_kernel::{Acoustic, Eulerian, FaceGradient, FirstOrder, LowDissipation, Morris, VanLeer, Vector, WendlandC4};
use sph_solvers::studies::lattice::Lattice;
use sph_solvers::studies::vortex::{vortex_run, Vortex, PROVOKED_AFTER, PROVOKED_PARTICLE};
use sph_solvers::{Quantity, RunConfig, SspRk3};

/// Needs the eigenvalue analysis: `cargo test --release -p tests --features stability --
/// stress::`.
#[cfg(feature = "stability")]
#[test]
fn predicted_and_empirical_cfl_agree_on_a_tiny_lattice() {
    // 8 x 8 lattice, first-order acoustic scheme (the linearisation is exact): the CFL limit
    // from the spectrum and the one of a bisection over 800-step runs agree within 3 %.
    let case = Stability {
        lattice: Lattice {
            resolution: 8,
            ..Lattice::default()
        },
        steps: 800,
        tolerance: 0.005,
        ..Stability::default()
    };
    let r = stability::run(&case).expect("analysis runs");
    assert!(r.linear);
    assert!(
        r.base_residual < 1e-12,
        "uniform flow is not steady: {}",
        r.base_residual
    );
    assert!(r.max_real_part < 1e-8, "unstable spectrum: {}", r.max_real_part);
    assert_eq!(r.integrators.len(), 5);
    for row in &r.integrators {
        assert!(row.predicted_max_cfl > 0.1 && row.predicted_max_cfl < 3.0, "{row:?}");
        assert!(row.difference.abs() < 0.03, "{row:?}");
    }
    // AB3's region is the smallest: along the dissipative first-order spectrum its stable step
    // is below a third of SSP-RK3's, so it costs more evaluations per unit time.
    assert_eq!(r.integrators[4].name, "ab3");
    assert!(r.integrators[4].predicted_max_cfl < r.integrators[2].predicted_max_cfl / 3.0);
    // Higher-order schemes allow larger steps on this dissipative spectrum.
    assert!(r.integrators[3].predicted_max_cfl > r.integrators[2].predicted_max_cfl);
    assert!(r.integrators[2].predicted_max_cfl > r.integrators[1].predicted_max_cfl);
}

#[test]
fn a_run_above_the_predicted_limit_grows_and_one_below_decays() {
    let lat = Lattice {
        resolution: 8,
        ..Lattice::default()
    };
    let (op, base) = lat.build(WendlandC4, Acoustic, FirstOrder, Morris);
    let start = lat.perturbed(&base);
    assert!(lat.energy(&start) > 0.0 && lat.energy(&base) < 1e-28);
    assert!(lat.stable_run(&op, &start, SspRk3, 0.5, 400));
    assert!(!lat.stable_run(&op, &start, SspRk3, 1.5, 400));
}

#[test]
fn long_run_conserves_mass_and_momentum_to_round_off() {
    // 8 x 8 vortex advected by a uniform drift, 20000 steps of SSP-RK3 with the CLI's default
    // models: kinetic energy never above its start, mass and momentum to round-off.
    let v = Vortex {
        resolution: 8,
        drift: [0.5, 0.25],
        t_end: f64::MAX,
        max_steps: 20_000,
        ..Vortex::default()
    };
    let o =
        vortex_run::<f64, _, _, _, _, _, _>(&v, WendlandC4, LowDissipation, VanLeer, FaceGradient, Eulerian, SspRk3);
    assert!(o.blow_up.is_none(), "{:?}", o.blow_up);
    assert_eq!(o.steps, 20_000);
    assert!(o.ke_max_ratio <= 1.0 + 1e-12, "{}", o.ke_max_ratio);
    // Round-off: each step rounds every particle's update, a random walk of
    // eps sqrt(steps N) relative; allow ten times that (2.5e-12 here).
    let round_off = 10.0 * f64::EPSILON * (20_000.0 * 64.0f64).sqrt();
    assert!(o.mass_drift < round_off, "mass drift {}", o.mass_drift);
    assert!(o.momentum_drift < round_off, "momentum drift {}", o.momentum_drift);
    // The drift survives (momentum is conserved) while the vortex decays.
    let mean_u: f64 = o.velocity.iter().map(|u| u[0]).sum::<f64>() / o.velocity.len() as f64;
    assert!((mean_u - 0.5).abs() < 1e-2, "{mean_u}");
}

#[test]
fn f32_drifts_from_f64_but_stays_bounded() {
    let v = Vortex {
        resolution: 8,
        drift: [0.5, 0.25],
        t_end: f64::MAX,
        max_steps: 2000,
        ..Vortex::default()
    };
    let a =
        vortex_run::<f64, _, _, _, _, _, _>(&v, WendlandC4, LowDissipation, VanLeer, FaceGradient, Eulerian, SspRk3);
    let b =
        vortex_run::<f32, _, _, _, _, _, _>(&v, WendlandC4, LowDissipation, VanLeer, FaceGradient, Eulerian, SspRk3);
    assert!(a.blow_up.is_none() && b.blow_up.is_none());
    assert!(b.ke_max_ratio <= 1.0 + 1e-5, "{}", b.ke_max_ratio);
    // Round-off in each precision: a random walk of eps sqrt(steps N) relative, within ten
    // times that; f32's is some 1e8 times f64's.
    let walk = (2000.0 * 64.0f64).sqrt();
    assert!(a.mass_drift < 10.0 * f64::EPSILON * walk, "{}", a.mass_drift);
    assert!(b.mass_drift < 10.0 * f32::EPSILON as f64 * walk, "{}", b.mass_drift);
    assert!(b.mass_drift > 1e4 * a.mass_drift, "{} {}", b.mass_drift, a.mass_drift);
    let diff = a
        .velocity
        .iter()
        .zip(&b.velocity)
        .map(|(p, q)| (p[0] - q[0]).hypot(p[1] - q[1]))
        .fold(0.0, f64::max);
    assert!(diff > 0.0 && diff < 1e-3, "{diff}");
}

#[test]
fn disordered_lagrangian_particles_stay_bounded() {
    let v = Vortex {
        resolution: 12,
        disorder: 0.3,
        t_end: 0.3,
        ..Vortex::default()
    };
    let o = vortex_run::<f64, _, _, _, _, _, _>(
        &v,
        WendlandC4,
        LowDissipation,
        VanLeer,
        FaceGradient,
        sph_kernel::Lagrangian,
        SspRk3,
    );
    assert!(o.blow_up.is_none(), "{:?}", o.blow_up);
    assert!(o.ke_max_ratio < 1.05, "{}", o.ke_max_ratio);
    assert!(o.momentum_drift < 1e-12, "{}", o.momentum_drift);
}

fn provoked(kind: Provoke) -> (sph_solvers::BlowUp, std::path::PathBuf, i32) {
    let dir = std::env::temp_dir().join(format!("sph-stress-test-{kind:?}-{}", std::process::id()));
    let err = stress::provoke(kind, &dir).expect_err("the provoked failure must stop the run");
    let code = err.exit_code();
    let CaseError::Unstable(b) = err else {
        panic!("expected an instability, got {err}");
    };
    (b, dir, code)
}

fn read_csv(path: &std::path::Path) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(path).expect("last good state written");
    text.lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect())
        .collect()
}

/// The state after `PROVOKED_AFTER` good steps of the provoked case, computed independently.
fn state_after_good_steps() -> sph_kernel::State<f64, 2> {
    let v = Vortex {
        t_end: 10.0,
        ..Vortex::default()
    };
    let mut sim = v.simulation::<f64, _, _, _, _, _>(WendlandC4, LowDissipation, VanLeer, FaceGradient, Eulerian);
    let cfg = RunConfig {
        max_steps: PROVOKED_AFTER,
        ..v.run_config::<f64>()
    };
    sim.run(SspRk3, &cfg, &mut ()).unwrap();
    sim.state
}

#[test]
fn provoked_nan_stops_with_the_quantity_and_saves_the_last_good_state() {
    let (b, dir, code) = provoked(Provoke::Nan);
    assert_eq!(code, 1);
    assert!(matches!(b.quantity, Quantity::NotFinite(_)), "{b}");
    assert_eq!(b.step, PROVOKED_AFTER + 1, "{b}");
    let msg = b.to_string();
    assert!(
        msg.contains("not finite") && msg.contains(&format!("step {}", b.step)),
        "{msg}"
    );
    // The NaN spreads over at most three kernel supports (3 stages) in the failing step.
    let good = state_after_good_steps();
    let x0 = good.x[PROVOKED_PARTICLE];
    let d = Vector([b.position[0] - x0[0], b.position[1] - x0[1]]).norm();
    assert!(d < 3.0 * 2.0 * 1.5 / 16.0 + 1e-12, "{b}");
    let rows = read_csv(&dir.join("last-good-state.csv"));
    assert_eq!(rows.len(), good.len());
    for (i, r) in rows.iter().enumerate() {
        assert!(r.iter().all(|v| v.is_finite()), "row {i}: {r:?}");
        assert!((r[6] - good.mass[i]).abs() <= 1e-15 * good.mass[i], "row {i}");
        assert!((r[7] - good.mom[i][0]).abs() <= 1e-15 * good.mass[i], "row {i}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn provoked_negative_density_names_the_particle() {
    let (b, dir, code) = provoked(Provoke::NegativeDensity);
    assert_eq!(code, 1);
    assert_eq!(b.particle, PROVOKED_PARTICLE, "{b}");
    assert!(matches!(b.quantity, Quantity::NegativeDensity(r) if r < 0.0), "{b}");
    assert!(b.to_string().contains("is not positive"), "{b}");
    let rows = read_csv(&dir.join("last-good-state.csv"));
    assert!(
        rows.iter().all(|r| r[3] > 0.0),
        "the saved state has a non-positive density"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn provoked_speed_stops_at_the_bound() {
    let (b, dir, code) = provoked(Provoke::Speed);
    assert_eq!(code, 1);
    let Quantity::Speed { value, bound } = b.quantity else {
        panic!("expected a speed failure: {b}");
    };
    assert!(value > bound && bound == 10.0, "{b}");
    assert!(b.step > 1, "the body force needs several steps: {b}");
    assert!(b.to_string().contains("exceeds the bound"), "{b}");
    // The saved state is the step before, every speed still within the bound.
    let rows = read_csv(&dir.join("last-good-state.csv"));
    let fastest = rows.iter().map(|r| r[4].hypot(r[5])).fold(0.0, f64::max);
    assert!(fastest <= bound && fastest > 0.9 * bound, "{fastest}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_simulation_keeps_the_last_good_state_only_when_asked() {
    let v = Vortex {
        resolution: 8,
        ..Vortex::default()
    };
    let cfg = RunConfig {
        max_steps: 5,
        ..v.run_config::<f64>()
    };
    let mut sim = v.simulation::<f64, _, _, _, _, _>(WendlandC4, Acoustic, FirstOrder, Morris, Eulerian);
    sim.run(SspRk3, &cfg, &mut ()).unwrap();
    assert!(sim.last_good.is_none());
    sim.keep_last_good = true;
    sim.run(SspRk3, &cfg, &mut ()).unwrap();
    let before = sim.state.clone();
    let good = sim.last_good.as_ref().expect("kept");
    assert_eq!((good.step, &good.state), (10, &before));
    sim.state.mom[3] = Vector([f64::NAN, 0.0]);
    let e = sim.run(SspRk3, &cfg, &mut ()).unwrap_err();
    assert_eq!(e.step, 11);
    let good = sim.last_good.as_ref().unwrap();
    assert_eq!((good.step, &good.state), (10, &before));
}

#[test]
fn a_disturbed_inflow_is_carried_out_and_the_channel_recovers() {
    // H/8 channel; the inlet mass flux is disturbed by 20 % rms (4 modes in time and across the
    // inlet) for 10 H/U, then the undisturbed flow must come back: the disturbance leaves
    // through the non-reflecting outlet instead of ringing in the channel.
    let st = stress::Stress {
        poiseuille_resolution: 8,
        inflow_amplitudes: vec![0.2],
        inflow_duration: 10.0,
        inflow_t: 40.0,
        ..stress::Stress::default()
    };
    let rows = stress::inflow_runs(&st);
    eprintln!("{rows:#?}");
    assert_eq!(rows.len(), 2);
    let r = &rows[1];
    assert!(r.error.is_none(), "{:?}", r.error);
    // The disturbance is felt: f_D moves by more than 1 % while the inflow is disturbed.
    assert!(r.response > 0.01, "response {}", r.response);
    // ...and is gone 30 H/U later: measured 8.0e-7 in f_D and 2.3e-5 U on the centre line.
    assert!(r.residual < 1e-4, "residual {}", r.residual);
    assert!(r.centre_residual < 5e-4, "centre residual {}", r.centre_residual);
}

#[test]
fn the_ordered_lagrangian_blow_up_is_a_finding_not_a_failure() {
    // The disorder section to t = 1: the ordered Lagrangian vortex blows up (a particle past
    // the speed bound near t = 0.7: clumping without shifting; the step depends on round-off,
    // as the clumping grows from it), which its row
    // reports as expected; the runs that must stay bounded did, so the study has no failure.
    let st = stress::Stress {
        sections: vec![stress::Section::Disorder],
        t_end: 1.0,
        ..stress::Stress::default()
    };
    let rep = stress::stress(&st).expect("the study runs");
    assert_eq!(rep.disorder.len(), 4);
    let lagrangian = &rep.disorder[1];
    assert_eq!(lagrangian.label, "lattice lagrangian");
    assert_eq!(lagrangian.expected, stress::Expected::BlowUp);
    let b = lagrangian
        .outcome
        .error
        .as_ref()
        .expect("the ordered Lagrangian run blows up");
    assert!(b.step > 50 && b.t < 1.0, "{b}");
    assert!(matches!(b.quantity, Quantity::Speed { .. }), "{b}");
    assert!(!lagrangian.failed());
    let eulerian = &rep.disorder[0];
    assert_eq!(eulerian.expected, stress::Expected::Bounded);
    assert!(eulerian.outcome.error.is_none() && !eulerian.failed());
    assert!(rep.failures.is_empty(), "{:?}", rep.failures);
    assert!(stress::first_failure(&rep).is_none());
    let table = stress::stress_tables(&rep);
    assert!(
        table.contains(&format!("BLOW-UP step {} (speed), expected", b.step)),
        "{table}"
    );
    assert!(!table.contains("FAILED"), "{table}");
    // Had a run that must stay bounded blown up, that would be the study's failure.
    let mut broken = rep.clone();
    broken.disorder[0].outcome.error = Some(b.clone());
    assert_eq!(stress::first_failure(&broken).as_ref(), Some(b));
}
