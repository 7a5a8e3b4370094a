//! The 2D Taylor-Green vortex (periodic, Re = 100, c0 = 10 U) decays at the analytic rate.

use cli::cases::taylor_green::{run, TaylorGreen};
use cli::models::{ModelChoice, RiemannChoice};

#[test]
fn taylor_green_decays_at_the_analytic_rate_at_64x64() {
    // Over one e-folding time at 64 x 64, against bounds about twice the errors measured
    // (book, "Validation"): a regression to the paper's acoustic solver fails the first.
    for (riemann, bound) in [(RiemannChoice::LowDissipation, 0.003), (RiemannChoice::Acoustic, 0.02)] {
        let models = ModelChoice {
            riemann,
            ..ModelChoice::default()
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
            r.decay_rate_error < bound,
            "{riemann:?}: decay rate {} against {}",
            r.decay_rate,
            r.analytic_decay_rate
        );
    }
}

#[test]
fn taylor_green_rejects_bad_parameters() {
    let m = ModelChoice::default();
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
                cfl: Some(7.0),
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
