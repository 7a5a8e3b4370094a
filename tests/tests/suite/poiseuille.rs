//! The paper's Poiseuille channel (inlet/outlet, L = 10H, Re = 100) at H/10 against the
//! analytic friction coefficient f_D = 24/Re.

use cli::cases::poiseuille::{run, Poiseuille};
use cli::models::ModelChoice;

#[test]
fn poiseuille_at_h10_matches_the_analytic_friction_coefficient() {
    // The bounds are about twice the errors measured at H/10 (book, "Poiseuille flow",
    // convergence), small enough to catch a regression to the paper's 12 % or a missing wall
    // correction.
    let case = Poiseuille {
        resolution: 10,
        cfl: Some(1.0),
        ..Poiseuille::default()
    };
    let r = run(&case, &ModelChoice::default()).unwrap();
    assert!(r.steady, "not steady after {} H/U", r.t_end);
    assert!(r.f_d_error < 0.03, "f_D = {} against {}", r.f_d, r.f_d_analytic);
    assert!(r.profile_max_error < 0.05, "profile error {}", r.profile_max_error);
    assert!(r.dp12_error < 0.03, "dp12 = {} against {}", r.dp12, r.dp12_analytic);
}

#[test]
fn poiseuille_rejects_bad_parameters() {
    let m = ModelChoice::default();
    for (case, key) in [
        (
            Poiseuille {
                re: -5.0,
                ..Poiseuille::default()
            },
            "re",
        ),
        (
            Poiseuille {
                resolution: 0,
                ..Poiseuille::default()
            },
            "resolution",
        ),
        (
            Poiseuille {
                cfl: Some(10.0),
                ..Poiseuille::default()
            },
            "cfl",
        ),
        (
            Poiseuille {
                c0_over_u: f64::INFINITY,
                ..Poiseuille::default()
            },
            "c0",
        ),
    ] {
        let e = run(&case, &m).unwrap_err();
        assert_eq!(e.exit_code(), 2, "{e}");
        assert!(e.to_string().contains(key), "{e}");
    }
}
