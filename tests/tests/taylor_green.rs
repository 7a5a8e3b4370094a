//! The 2D Taylor-Green vortex (periodic, Re = 100, c0 = 10 U) decays at the analytic rate.

use cli::cases::taylor_green::{run, TaylorGreen};
use cli::models::{Models, RiemannChoice};

#[test]
fn taylor_green_decays_at_the_analytic_rate_at_64x64() {
    // The bound: 2 % over one e-folding time at 64 x 64. Measured: 0.15 % with the
    // low-dissipation solver, 1.1 % with the paper's acoustic one (both checked).
    for riemann in [RiemannChoice::LowDissipation, RiemannChoice::Acoustic] {
        let models = Models {
            riemann,
            ..Models::default()
        };
        let r = run(
            &TaylorGreen {
                resolution: 64,
                ..TaylorGreen::default()
            },
            &models,
        )
        .unwrap();
        assert!(
            r.decay_rate_error < 0.02,
            "{riemann:?}: decay rate {} against {}",
            r.decay_rate,
            r.analytic_decay_rate
        );
    }
}

#[test]
fn taylor_green_rejects_bad_parameters() {
    let m = Models::default();
    for (case, key) in [
        (
            TaylorGreen {
                resolution: 2,
                ..TaylorGreen::default()
            },
            "resolution",
        ),
        (
            TaylorGreen {
                re: -5.0,
                ..TaylorGreen::default()
            },
            "re",
        ),
        (
            TaylorGreen {
                re: f64::NAN,
                ..TaylorGreen::default()
            },
            "re",
        ),
        (
            TaylorGreen {
                cfl: 7.0,
                ..TaylorGreen::default()
            },
            "cfl",
        ),
    ] {
        let e = run(&case, &m).unwrap_err();
        assert_eq!(e.exit_code(), 2);
        assert!(e.to_string().contains(key), "{e}");
    }
}
