//! The settling disc (a free body in the ALE frame) on a coarse lattice against Faxén's Stokes
//! drag between two walls, and the inputs the case refuses.

use cli::cases::settling::{self, Settling};
use cli::models::{FrameChoice, ModelChoice};

/// A short channel at d/4: the disc falls 2.5 d, about 7 s.
fn short() -> Settling {
    Settling {
        resolution: 4,
        height: 10.0,
        start: 0.75,
        stop: 1.25,
        ..Settling::default()
    }
}

#[test]
fn a_coarse_disc_settles_near_faxens_terminal_velocity() {
    // Measured when the case was written: 0.99344 U (-0.66 %), rms 2.5 % about the mean,
    // density within 1.4 %, 1,440 steps. The band fails a drag or a net weight off by 20 %,
    // a disc that does not move, or one the fluid does not hold back.
    let r = settling::run(&short(), &ModelChoice::default()).unwrap();
    assert_eq!(r.regime, "arrived");
    assert_eq!(r.frame, "ale");
    assert!(
        r.terminal_velocity_error.unwrap().abs() < 0.08,
        "terminal velocity {} U",
        r.terminal_velocity
    );
    assert!(r.velocity_rms < 0.06, "rms {}", r.velocity_rms);
    assert!((r.fall - 2.5).abs() < 0.1, "fell {} d", r.fall);
    assert_eq!(r.particles_inside, 0);
    // Started on the axis, the disc stays on it and does not turn.
    assert!(
        r.lateral_position.abs() < 1e-6 && r.spin.abs() < 1e-5,
        "{} {}",
        r.lateral_position,
        r.spin
    );
    assert!(r.density_variation < 0.03, "{}", r.density_variation);
}

#[test]
fn the_settling_case_refuses_what_it_cannot_do() {
    let refused = |case: Settling, models: ModelChoice| settling::run(&case, &models).unwrap_err().to_string();
    let msg = refused(
        short(),
        ModelChoice {
            frame: Some(FrameChoice::Eulerian),
            ..ModelChoice::default()
        },
    );
    assert!(msg.contains("ALE frame only"), "{msg}");
    let msg = refused(
        Settling {
            density: 1.0,
            ..short()
        },
        ModelChoice::default(),
    );
    assert!(msg.contains("density") && msg.contains("not 1"), "{msg}");
    let msg = refused(Settling { offset: 1.6, ..short() }, ModelChoice::default());
    assert!(msg.contains("offset") && msg.contains("side wall"), "{msg}");
    let msg = refused(Settling { stop: 3.0, ..short() }, ModelChoice::default());
    assert!(msg.contains("stop"), "{msg}");
    let msg = refused(Settling { width: 4.1, ..short() }, ModelChoice::default());
    assert!(msg.contains("whole numbers of particle spacings"), "{msg}");
}

#[test]
fn the_snapshots_carry_the_disc_as_it_falls() {
    let dir = std::env::temp_dir().join(format!("sph-settling-snapshots-{}", std::process::id()));
    std::fs::remove_dir_all(&dir).ok();
    let options = cli::cases::RunOptions {
        snapshots: Some((400, dir.clone())),
        ..cli::cases::RunOptions::quiet()
    };
    let case = Settling { t_max: 1.0, ..short() };
    settling::run_with(&case, &ModelChoice::default(), &options).unwrap();
    let walls: Vec<std::path::PathBuf> = {
        let mut v: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|f| f.unwrap().path())
            .filter(|p| p.file_name().unwrap().to_string_lossy().starts_with("walls-"))
            .collect();
        v.sort();
        v
    };
    let snapshots = std::fs::read_dir(&dir)
        .unwrap()
        .filter(|f| {
            f.as_ref()
                .unwrap()
                .file_name()
                .to_string_lossy()
                .starts_with("snapshot-")
        })
        .count();
    assert!(
        snapshots >= 2 && walls.len() == snapshots,
        "{snapshots} snapshots, {} walls",
        walls.len()
    );
    // The channel's walls stay; the disc's elements go down with it.
    let lowest_disc = |p: &std::path::Path| {
        let w = sph_io::vtk::Snapshot::read(p).unwrap();
        let y: Vec<f64> = w.points.iter().map(|q| q[1]).collect();
        y.iter().sum::<f64>() / y.len() as f64
    };
    let (first, last) = (lowest_disc(&walls[0]), lowest_disc(walls.last().unwrap()));
    assert!(last < first - 1e-3, "mean wall height {first} then {last}");
    std::fs::remove_dir_all(&dir).ok();
}
