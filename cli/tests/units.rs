//! The `cli` library's unit tests, one module per source file, as an integration test: the
//! library is compiled once for `cargo test`, not a second time with `cfg(test)` (about 50 of
//! a cold build's 470 unit-seconds).

mod cavity {
    use cli::cases::cavity::*;
    use cli::CaseError;

    #[test]
    fn the_lid_speeds_up_smoothly_and_stays_at_u() {
        let c = Cavity {
            lid_speed: 2.0,
            ramp: 1.0,
            ..Cavity::default()
        };
        // Time in L/U is t U / L: the ramp ends at t = 0.5 for U = 2.
        assert_eq!(c.lid_at(0.0), 0.0);
        assert!((c.lid_at(0.25) - 1.0).abs() < 1e-12, "{}", c.lid_at(0.25));
        assert_eq!((c.lid_at(0.5), c.lid_at(7.0)), (2.0, 2.0));
        let impulsive = Cavity { ramp: 0.0, ..c };
        assert_eq!(impulsive.lid_at(0.0), 2.0);
    }

    #[test]
    fn bad_parameters_name_themselves() {
        let name = |c: Cavity| match c.validate() {
            Err(CaseError::Input { name, .. }) => name,
            other => panic!("{other:?}"),
        };
        let d = Cavity::default;
        assert!(d().validate().is_ok());
        assert_eq!(name(Cavity { lid_speed: 0.0, ..d() }), "lid-speed");
        assert_eq!(
            name(Cavity {
                lid_speed: f64::NAN,
                ..d()
            }),
            "lid-speed"
        );
        assert_eq!(name(Cavity { re: -1.0, ..d() }), "re");
        assert_eq!(name(Cavity { re: f64::NAN, ..d() }), "re");
        assert_eq!(name(Cavity { resolution: 7, ..d() }), "resolution");
        assert_eq!(
            name(Cavity {
                resolution: 100_000,
                ..d()
            }),
            "resolution"
        );
        assert_eq!(name(Cavity { ramp: 70.0, ..d() }), "ramp");
        assert_eq!(name(Cavity { steady_tol: 0.0, ..d() }), "steady-tol");
    }
}

mod cylinder {
    use cli::cases::cylinder::*;
    use cli::CaseError;

    #[test]
    fn a_damped_run_that_is_not_steady_says_so() {
        let d = Some(Damping::default());
        assert_eq!(damping_failed(None, "periodic", None), None);
        assert_eq!(damping_failed(d, "steady", Some(1e-3)), None);
        for regime in ["periodic", "unconverged"] {
            let w = damping_failed(d, regime, Some(0.31)).unwrap();
            assert!(w.contains("0.31 U") && w.contains("--damping-gain"), "{w}");
        }
    }

    #[test]
    fn an_acoustic_period_near_the_shedding_period_is_flagged() {
        // The measured case: 64D box, c0 = 10 U, St = 0.167 (period 6.0 against H/c0 = 6.4).
        assert!(acoustic_coupling(64.0, 10.0, 0.167).is_some());
        // Twice the sound speed, the paper's 16D box, or a steady run: nothing to say.
        assert!(acoustic_coupling(64.0, 20.0, 0.167).is_none());
        assert!(acoustic_coupling(16.0, 10.0, 0.170).is_none());
        assert!(acoustic_coupling(64.0, 10.0, 0.0).is_none());
        // The band is 15 % of the shedding period on either side.
        assert!(acoustic_coupling(10.0 * 6.0 * 1.14, 10.0, 1.0 / 6.0).is_some());
        assert!(acoustic_coupling(10.0 * 6.0 * 1.16, 10.0, 1.0 / 6.0).is_none());
    }

    #[test]
    fn bad_parameters_are_named() {
        let bad = |c: Cylinder, key: &str| match c.validate() {
            Err(CaseError::Input { name, .. }) => assert_eq!(name, key),
            other => panic!("expected an error on {key}, got {other:?}"),
        };
        bad(
            Cylinder {
                re: -1.0,
                ..Cylinder::default()
            },
            "re",
        );
        bad(
            Cylinder {
                resolution: 2,
                ..Cylinder::default()
            },
            "resolution",
        );
        bad(
            Cylinder {
                cfl: Some(5.0),
                ..Cylinder::default()
            },
            "cfl",
        );
        bad(
            Cylinder {
                kick: f64::NAN,
                ..Cylinder::default()
            },
            "kick",
        );
        bad(
            Cylinder {
                t_end: Some(0.0),
                ..Cylinder::default()
            },
            "t-end",
        );
        bad(
            Cylinder {
                resolution: 4000,
                ..Cylinder::default()
            },
            "resolution",
        );
        let polygon = |vertices: &[[f64; 2]]| Cylinder {
            shape: Shape::Polygon,
            vertices: Vertices(vertices.to_vec()),
            ..Cylinder::default()
        };
        // No vertices, too few, a bow tie (self-crossing), and vertices for a circle.
        bad(polygon(&[]), "vertices");
        bad(polygon(&[[0.0, 0.0], [1.0, 0.0]]), "vertices");
        bad(polygon(&[[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]]), "vertices");
        bad(
            Cylinder {
                vertices: Vertices(vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]),
                ..Cylinder::default()
            },
            "vertices",
        );
        assert!(polygon(&[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]).validate().is_ok());
    }

    #[test]
    fn polygon_vertices_parse_and_centre() {
        let v = parse_vertices(" -0.5, 0 ; 0,-0.5;0.5,0; 0, 0.5 ;").unwrap();
        assert_eq!(v, vec![[-0.5, 0.0], [0.0, -0.5], [0.5, 0.0], [0.0, 0.5]]);
        for text in ["1,2,3", "1;2", "a,b", "1,inf", "1,NaN"] {
            let e = parse_vertices(text).unwrap_err();
            assert!(e.to_string().contains("vertex 0"), "{text}: {e}");
        }
        // A triangle given off the origin is moved onto its centroid.
        let c = Cylinder {
            shape: Shape::Polygon,
            vertices: Vertices(vec![[2.0, 1.0], [5.0, 1.0], [2.0, 4.0]]),
            ..Cylinder::default()
        };
        let centre = c.body().unwrap().centre();
        assert!(centre.norm() < 1e-12, "centroid at {centre:?}");
    }
}

mod pipe {
    use cli::cases::pipe::*;

    #[test]
    fn first_reaching_interpolates_between_slices() {
        let axial = [(0.5, 1.0), (1.5, 1.5), (2.5, 1.9), (3.5, 2.0)];
        assert_eq!(first_reaching(&axial, 1.7), Some(2.0));
        assert_eq!(first_reaching(&axial, 0.5), Some(0.5));
        assert_eq!(first_reaching(&axial, 2.1), None);
        assert!((Pipe::default().entrance_length() - 5.77).abs() < 0.01);
        // Rings of D/12 (r/R = 1/12, 3/12, ..., 11/12): 1/2 + (1/6)^2 / 4.
        let rings: Vec<(f64, f64)> = (0..6).map(|k| ((2 * k + 1) as f64 / 12.0, 0.0)).collect();
        assert!((parabola_ring_mean(&rings, 1.0 / 6.0) - (0.5 + 1.0 / 144.0)).abs() < 1e-14);
    }
}

mod sphere {
    use cli::cases::sphere::*;
    use cli::CaseError;

    #[test]
    fn bad_parameters_are_named() {
        let bad = |c: Sphere, key: &str| match c.validate() {
            Err(CaseError::Input { name, message }) => {
                assert_eq!(name, key, "{message}");
                message
            }
            other => panic!("expected an error on {key}, got {other:?}"),
        };
        bad(
            Sphere {
                re: -1.0,
                ..Sphere::default()
            },
            "re",
        );
        bad(
            Sphere {
                resolution: 3,
                ..Sphere::default()
            },
            "resolution",
        );
        bad(
            Sphere {
                wake: f64::NAN,
                ..Sphere::default()
            },
            "wake",
        );
        bad(
            Sphere {
                cfl: Some(0.0),
                ..Sphere::default()
            },
            "cfl",
        );
        bad(
            Sphere {
                h_over_dx: 3.0,
                ..Sphere::default()
            },
            "h-over-dx",
        );
        bad(
            Sphere {
                resolution: 400,
                coarsest: 0.01,
                ..Sphere::default()
            },
            "resolution",
        );
        let m = bad(
            Sphere {
                width: 1.0,
                ..Sphere::default()
            },
            "width",
        );
        assert!(m.contains("does not fit inside the box"), "{m}");
        bad(
            Sphere {
                upstream: 0.6,
                ..Sphere::default()
            },
            "upstream",
        );
        bad(
            Sphere {
                layers: 0,
                ..Sphere::default()
            },
            "layers",
        );
        assert!(Sphere::default().validate().is_ok());
        assert!(symmetry_lost(100.0, 1.2, 0.3).unwrap().contains("25 %"));
        assert_eq!(symmetry_lost(100.0, 1.2, 1e-3), None);
        assert_eq!(symmetry_lost(300.0, 1.2, 0.3), None);
        // D/12 with the spacing doubling up to 0.5 D: D/12, D/6 and D/3.
        assert_eq!(Sphere::default().levels(), 2);
    }
}

mod scene {
    use cli::cases::cylinder::Cylinder;
    use cli::cases::cylinder::{self, Shape};
    use cli::cases::poiseuille::Poiseuille;
    use cli::models::ModelChoice;
    use cli::scene::*;

    #[test]
    fn the_default_cfl_follows_the_integrator() {
        let cfl = |integrator: &str, extra: &str| {
            let text = format!(
                "case = \"poiseuille\"\n[parameters]\nre = 100.0\n{extra}[models]\nintegrator = \"{integrator}\"\n"
            );
            let spec = Spec::from_text(&text, "t.toml").unwrap();
            match spec.case {
                CaseSpec::Poiseuille(p) => p
                    .cfl
                    .unwrap_or_else(|| spec.models.integrator.default_cfl(cli::cases::poiseuille::DEFAULT_CFL)),
                other => panic!("{other:?}"),
            }
        };
        assert_eq!(cfl("ssp-rk3", ""), cli::cases::poiseuille::DEFAULT_CFL);
        assert_eq!(cfl("rk4", ""), cli::cases::poiseuille::DEFAULT_CFL);
        assert_eq!(cfl("heun", ""), 0.6);
        assert_eq!(cfl("ab3", ""), 0.2);
        // A CFL the scene gives is kept as it is, and one above AB3's limit names the key.
        assert_eq!(cfl("ab3", "cfl = 0.3\n"), 0.3);
        let text = "case = \"poiseuille\"\n[parameters]\nre = 100.0\ncfl = 0.5\n[models]\nintegrator = \"ab3\"\n";
        let e = Spec::from_text(text, "t.toml").unwrap_err().to_string();
        assert!(
            e.contains("line 4") && e.contains("parameters.cfl") && e.contains("0.4"),
            "{e}"
        );
    }

    #[test]
    fn a_scene_gives_the_subcommand_defaults_for_the_keys_it_leaves_out() {
        let spec = Spec::from_text("case = \"poiseuille\"\n", "t.toml").unwrap();
        assert_eq!(spec.case, CaseSpec::Poiseuille(Poiseuille::default()));
        assert_eq!(spec.models, ModelChoice::default());
        let spec = Spec::from_text(
            "case = \"cylinder\"\n[parameters]\nre = 40.0\nshape = \"square\"\n",
            "t.toml",
        )
        .unwrap();
        assert_eq!(
            spec.case,
            CaseSpec::Cylinder(Cylinder {
                re: 40.0,
                shape: Shape::Square,
                ..Cylinder::default()
            })
        );
        assert_eq!(spec.out, Some("out/cylinder-square-re40".into()));
    }

    #[test]
    fn the_steady_keys_turn_on_the_damping_and_name_themselves_when_wrong() {
        let cylinder = |keys: &str| {
            Spec::from_text(
                &format!("case = \"cylinder\"\n[parameters]\nre = 40.0\n{keys}"),
                "t.toml",
            )
        };
        let damping = |keys: &str| match cylinder(keys).unwrap().case {
            CaseSpec::Cylinder(c) => c.damping(),
            other => panic!("{other:?}"),
        };
        assert_eq!(damping("steady = true\n"), Some(cylinder::Damping::default()));
        assert_eq!(
            damping("steady = true\ndamping_width = 3.0\n"),
            Some(cylinder::Damping {
                width: 3.0,
                ..cylinder::Damping::default()
            })
        );
        assert_eq!(damping("steady = false\n"), None);
        // A gain without steady = true, and a negative gain, each name their key and line.
        for (keys, key, line) in [
            ("damping_gain = 0.5\n", "parameters.damping_gain", 4),
            ("steady = true\ndamping_gain = -0.5\n", "parameters.damping_gain", 5),
        ] {
            let SceneError::Input { error, .. } = cylinder(keys).unwrap_err() else {
                panic!("not an input error")
            };
            assert_eq!((error.key.as_deref(), error.line), (Some(key), Some(line)), "{keys}");
        }
        // A case without the damping refuses the key.
        let e = Spec::from_text("case = \"poiseuille\"\n[parameters]\nsteady = true\n", "t.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("parameters.steady"), "{e}");
    }

    #[test]
    fn a_case_error_is_mapped_to_its_scene_key_and_line() {
        let text = "case = \"poiseuille\"\n[parameters]\nre = 100.0\n\nt_max = -1.0\n";
        let e = Spec::from_text(text, "t.toml").unwrap_err();
        assert_eq!(e.exit_code(), 2);
        let SceneError::Input { error, .. } = e else {
            panic!("not an input error")
        };
        assert_eq!((error.key.as_deref(), error.line), (Some("parameters.t_max"), Some(5)));
    }
}

mod bench {
    use cli::cases::poiseuille::Poiseuille;
    use cli::cases::RunOptions;
    use cli::models::{dispatch, ModelChoice};
    use cli::studies::bench::*;
    use sph_kernel::WendlandC4;
    use sph_solvers::Parallelism;

    fn short(resolution: usize) -> Poiseuille {
        Poiseuille {
            resolution,
            t_max: 3.0,
            ..Poiseuille::default()
        }
    }

    fn serial() -> RunOptions {
        RunOptions {
            exec: Parallelism::Serial,
            ..RunOptions::quiet()
        }
    }

    #[test]
    fn the_typed_entry_point_is_the_dispatched_case() {
        // The kernel and precision rows compare against the case's own row: the recommended
        // models through the typed entry point must be the command line's default run, bit
        // for bit.
        let c = short(8);
        let case = dispatch::<Poiseuille, 2>(&c, &ModelChoice::default(), &serial()).unwrap();
        let ours = reference_channel::<f64, WendlandC4>(&c, &serial()).unwrap();
        assert_eq!(ours.f_d_error.to_bits(), case.f_d_error.to_bits());
        assert_eq!(
            (ours.particles, ours.steps, ours.evaluations, ours.pairs),
            (case.particles, case.steps, case.evaluations, case.pairs)
        );
        assert_eq!(ours.models, case.models);
    }

    #[test]
    fn f32_channel_runs_and_agrees_with_f64() {
        let c = short(8);
        let a = reference_channel::<f64, WendlandC4>(&c, &serial()).unwrap();
        let b = reference_channel::<f32, WendlandC4>(&c, &serial()).unwrap();
        assert_eq!(a.particles, b.particles);
        assert_eq!((a.models.real, b.models.real), ("f64", "f32"));
        // Lattice neighbours at exactly the support radius (weight zero) are in or out of
        // either build by round-off: the counts differ by a few percent, the fluxes by round-off.
        assert!(a.pairs.abs_diff(b.pairs) < a.pairs / 10, "{} vs {}", a.pairs, b.pairs);
        assert!(b.f_d_error.is_finite());
        // Same scheme, so the same error up to f32 round-off (a 1e-3 relative f_D difference
        // would be 0.1 percentage point).
        assert!(
            (a.f_d_error - b.f_d_error).abs() < 1e-2,
            "{} vs {}",
            a.f_d_error,
            b.f_d_error
        );
    }

    #[test]
    fn rungs_hold_the_reference_once() {
        let names = |l: &[Ladder]| rungs(l).iter().map(|r| rung_names(r)).collect::<Vec<_>>();
        assert_eq!(names(&[Ladder::Models]).len(), 4);
        assert_eq!(
            names(&[Ladder::Reference]),
            vec![(REFERENCE.to_string(), "wendland-c4", "f64")]
        );
        let k = names(&[Ladder::Kernels]);
        assert_eq!(k.len(), 3);
        assert_eq!(k[0], (REFERENCE.to_string(), "wendland-c4", "f64"));
        assert_eq!(k[1].1, "wendland-c2");
        assert_eq!(k[2].1, "cubic-spline");
        let all = names(&[Ladder::Models, Ladder::Kernels, Ladder::Precision]);
        assert_eq!(all.len(), 7);
        assert_eq!(
            all.iter()
                .filter(|r| r.0 == REFERENCE && r.1 == "wendland-c4" && r.2 == "f64")
                .count(),
            1
        );
        assert_eq!(all[6], (REFERENCE.to_string(), "wendland-c4", "f32"));
        assert!(run(
            BenchCase::Cylinder,
            true,
            &[Ladder::Kernels],
            Parallelism::Serial,
            1,
            &mut |_| {}
        )
        .is_err());
    }
}

mod visual {
    use cli::visual::*;

    #[test]
    fn without_the_feature_a_recording_is_refused_with_the_rebuild_hint() {
        let args = VisualArgs {
            rrd: Some("x.rrd".into()),
            rerun_every: 50,
            ..VisualArgs::default()
        };
        let spec = args.spec();
        if cfg!(feature = "rerun") {
            assert_eq!(spec.unwrap().map(|v| v.every), Some(50));
        } else {
            let e = spec.unwrap_err();
            assert_eq!(e.exit_code(), 2);
            assert!(e.to_string().contains("--features rerun"), "{e}");
        }
        assert_eq!(VisualArgs::default().spec().unwrap(), None);
    }
}
