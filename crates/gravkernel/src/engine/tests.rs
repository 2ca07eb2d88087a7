//! Unit tests of the engine stage.

mod configuration {
    use crate::engine::configuration::*;
    use num_complex::Complex64;

    #[test]
    fn names_round_trip_and_bad_names_fail() {
        for name in all_names(2).unwrap() {
            assert_eq!(
                Configuration::parse_for_rotors(&name, 2)
                    .unwrap()
                    .to_string(),
                name
            );
        }
        assert_eq!(all_names(2).unwrap().len(), 8);
        assert!(Configuration::parse_for_rotors("CCW-XW", 2).is_err());
        assert!(Configuration::parse_for_rotors("CCW", 2).is_err());
        assert!(Configuration::parse_for_rotors("off-off", 2).is_err());
        assert_eq!(all_names(1).unwrap(), vec!["CCW", "CW"]);
        assert_eq!(all_names(3).unwrap().len(), 26);
    }

    #[test]
    fn cw_of_a_real_signal_is_time_reversal() {
        // A bar whose force over its own angle is cos(2 phi + 0.4): CW turning gives
        // cos(2 (90deg - Omega t) + 0.4) = cos(2 Omega t - pi - 0.4).
        let a = Complex64::from_polar(0.5, 0.4);
        let c = Direction::Cw.time_coefficient(2, a, 0.0);
        assert!(
            (c.arg() - (-std::f64::consts::PI - 0.4 + 2.0 * std::f64::consts::PI)).abs() < 1e-12
        );
    }
}

mod grid {
    use crate::detector::Mode;
    use crate::engine::*;
    use crate::error::Error;
    use crate::numerics::{AxisRule, BarRule, DetectorRule, Resolution};
    use crate::setup::Setup;

    /// A cheap resolution: the grid's bookkeeping does not depend on the accuracy.
    fn coarse() -> Resolution {
        Resolution {
            bar: BarRule {
                length: AxisRule::new(4, 2),
                width: AxisRule::new(1, 1),
                height: AxisRule::new(1, 1),
            },
            detector: DetectorRule {
                length: AxisRule::new(8, 2),
                width: AxisRule::new(1, 1),
                height: AxisRule::new(1, 1),
            },
            angles: 16,
            ..Resolution::converged()
        }
    }

    fn names(names: &[&str]) -> Vec<String> {
        names.iter().map(|s| s.to_string()).collect()
    }

    fn sweep(mode: &Mode, distances: &[f64]) -> (Setup, Sweep) {
        let setup = Setup::paper();
        let engine = Engine::with_mode(setup.clone(), coarse(), mode).unwrap();
        let sweep = engine.sweep(distances).unwrap();
        (setup, sweep)
    }

    #[test]
    fn the_grid_is_every_response_in_configuration_harmonic_distance_order() {
        let distances = [0.3, 0.35, 0.45];
        let setup = Setup::paper();
        let mode = Mode::named("bending1", &setup.detector).unwrap();
        let (setup, sweep) = sweep(&mode, &distances);
        let configs = names(&["CW-CCW", "CCW-off", "CCW-CCW"]);
        let grid = SweepGrid::new(&setup, &coarse(), &configs, &[2, 4], &distances).unwrap();
        let out = grid.responses(&sweep, &mode).unwrap();
        assert_eq!(out.shape, [3, 2, 3]);
        assert!(out.resonant);
        assert_eq!(out.responses.len(), 18);
        for (c, config) in grid.configurations.iter().enumerate() {
            for (h, &n) in grid.harmonics.iter().enumerate() {
                for i in 0..distances.len() {
                    let expected = sweep.response(config, i, n).unwrap();
                    assert_eq!(out.responses[(c * 2 + h) * 3 + i], expected);
                }
            }
            for i in 0..distances.len() {
                let c0 = sweep.configuration_coefficient(config, i, 0).unwrap();
                assert_eq!(out.static_force[c * 3 + i], c0.re);
            }
        }
        // The static pull of a single bar is the n = 0 coefficient of that bar alone.
        let single = out.static_force[3];
        assert_eq!(single, sweep.coefficients()[0][0][0].re);
        assert!(single != 0.0);
    }

    #[test]
    fn another_mode_uses_its_own_modal_mass_and_is_not_resonant() {
        let setup = Setup::paper();
        let mode = Mode::named("translation", &setup.detector).unwrap();
        let (setup, sweep) = sweep(&mode, &[0.32]);
        let grid = SweepGrid::new(&setup, &coarse(), &names(&["CCW-CCW"]), &[2], &[0.32]).unwrap();
        let out = grid.responses(&sweep, &mode).unwrap();
        assert!(!out.resonant);
        let r = out.responses[0];
        // Translation: m* = M, not the bending mode's M/4.
        let expected = 2.0 * r.coefficient / (setup.gravitational_constant * setup.detector.mass);
        assert!((r.gamma - expected).norm() <= 1e-12 * expected.norm());
        let bending = crate::engine::Response::new(
            &setup.detector,
            setup.gravitational_constant,
            2,
            r.coefficient,
        )
        .unwrap();
        assert!((bending.gamma / r.gamma - 4.0).norm() < 1e-12);
    }

    #[test]
    fn bad_requests_name_the_field() {
        let setup = Setup::paper();
        let res = coarse();
        let ok = names(&["CW-CCW"]);
        // 16 angles: harmonic 8 is the Nyquist harmonic, refused like 0 and 9.
        for n in [0, 8, 9] {
            let err = SweepGrid::new(&setup, &res, &ok, &[2, n], &[0.3]).unwrap_err();
            assert_eq!(
                err.to_string(),
                format!(
                    "harmonic = {n} is not allowed: it must be an integer from 1 to 7 (below \
                     the Nyquist harmonic angles / 2 = 8 at 16 angles; raise \
                     resolution.angles for higher harmonics)"
                )
            );
        }
        let err = SweepGrid::new(&setup, &res, &names(&["CW"]), &[2], &[0.3]).unwrap_err();
        assert!(matches!(err, Error::UnknownConfiguration { .. }), "{err}");
        // Configurations are checked before harmonics, harmonics before distances.
        let err = SweepGrid::new(&setup, &res, &names(&["CW"]), &[0], &[0.01]).unwrap_err();
        assert!(matches!(err, Error::UnknownConfiguration { .. }), "{err}");
        let err = SweepGrid::new(&setup, &res, &ok, &[0], &[0.01]).unwrap_err();
        assert!(err.to_string().starts_with("harmonic = 0"), "{err}");
        let err = SweepGrid::new(&setup, &res, &ok, &[2], &[0.3, 0.01]).unwrap_err();
        assert!(matches!(err, Error::Collision { .. }), "{err}");
        // A sweep over other distances than the grid's is refused.
        let mode = Mode::named("bending1", &setup.detector).unwrap();
        let (setup, sweep) = sweep(&mode, &[0.3]);
        let grid = SweepGrid::new(&setup, &res, &ok, &[2], &[0.31]).unwrap();
        assert!(grid.responses(&sweep, &mode).is_err());
    }

    #[test]
    fn flat_coefficients_are_distance_rotor_harmonic_major() {
        let setup = Setup::paper();
        let mode = Mode::named("bending1", &setup.detector).unwrap();
        let (_, sweep) = sweep(&mode, &[0.3, 0.4]);
        let flat = sweep.flat_coefficients();
        assert_eq!(flat.len(), 2 * 2 * 9);
        assert_eq!(flat[9 + 3], sweep.coefficients()[0][1][3]);
        assert_eq!(flat[18 + 5], sweep.coefficients()[1][0][5]);
    }

    #[test]
    fn a_sweep_built_from_coefficients_answers_as_the_computed_one() {
        let setup = Setup::paper();
        let mode = Mode::named("bending1", &setup.detector).unwrap();
        let (_, computed) = sweep(&mode, &[0.3, 0.4]);
        assert_eq!(computed.setup(), &setup);
        let rebuilt = Sweep::new(
            setup.clone(),
            computed.distances().to_vec(),
            computed.coefficients().to_vec(),
            computed.angles(),
        )
        .unwrap();
        assert_eq!(rebuilt, computed);
        let config = Configuration::parse("CW-CCW", &setup).unwrap();
        assert_eq!(
            rebuilt.response(&config, 1, 2).unwrap(),
            computed.response(&config, 1, 2).unwrap()
        );
        // Shapes that do not fit the setup or the angle count are refused, naming the field.
        let c = computed.coefficients();
        let one_rotor = vec![vec![c[0][0].clone()], vec![c[1][0].clone()]];
        let short = vec![
            vec![c[0][0][..5].to_vec(), c[0][1][..5].to_vec()],
            c[1].clone(),
        ];
        for (distances, coefficients) in [
            (vec![0.3], c.to_vec()),
            (vec![0.3, 0.4], one_rotor),
            (vec![0.3, 0.4], short),
        ] {
            let err =
                Sweep::new(setup.clone(), distances, coefficients, computed.angles()).unwrap_err();
            assert!(
                matches!(err, Error::Invalid { ref field, .. } if field == "coefficients"),
                "{err}"
            );
        }
    }
}

mod power_and_field {
    use crate::engine::*;
    use crate::error::Error;
    use crate::numerics::Resolution;
    use crate::setup::Setup;

    #[test]
    fn rotor_gw_power_checks_the_index_and_omega() {
        let setup = Setup::paper();
        let omega = 2.0 * std::f64::consts::PI * 21.3;
        let p = rotor_gravitational_wave_power(&setup, 1, omega).unwrap();
        let expected =
            gravitational_wave_power(&setup.bars[1], omega, setup.gravitational_constant);
        // powi may be folded at compile time in one call and not the other: a few ulp.
        assert!((p / expected - 1.0).abs() < 1e-15, "{p:e} vs {expected:e}");
        let err = rotor_gravitational_wave_power(&setup, 2, omega).unwrap_err();
        assert!(
            err.to_string().starts_with("bar = 2 is not allowed"),
            "{err}"
        );
        assert!(err.to_string().contains("has 2 rotor(s)"), "{err}");
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let err = rotor_gravitational_wave_power(&setup, 0, bad).unwrap_err();
            assert!(matches!(err, Error::OutOfRange { ref field, .. } if field == "omega"));
        }
    }

    #[test]
    fn field_refuses_points_that_are_not_finite() {
        let engine = Engine::new(Setup::paper(), Resolution::paper()).unwrap();
        let err = engine
            .field(0.3, &[0.0, 0.0], &[[0.5, 0.0, 0.0], [f64::NAN, 0.0, 0.0]])
            .unwrap_err();
        assert_eq!(
            err.to_string(),
            "points = NaN is not allowed: it must be finite (m)"
        );
        // Checked before the distance.
        assert!(engine
            .field(0.01, &[0.0, 0.0], &[[f64::INFINITY; 3]])
            .is_err());
        let g = engine.field(0.3, &[0.0, 0.0], &[[0.5, 0.0, 0.0]]).unwrap();
        // Both bars pull the middle of the beam towards them (+y).
        assert!(g[0][1] > 0.0);
    }
}

mod roundoff {
    use crate::engine::Engine;
    use crate::numerics::resolution::Resolution;
    use crate::setup::Setup;
    use std::sync::atomic::AtomicBool;

    #[test]
    fn the_round_off_scale_swamps_the_n2_force_in_the_far_field() {
        // The terms fall as d0^-2 and the n = 2 force as d0^-6: relative to the coefficient the
        // round-off bound grows as d0^4, from far below 1e-10 at the paper's distance to noise.
        let engine = Engine::new(Setup::paper(), Resolution::converged()).unwrap();
        let distances = [0.3, 10.0, 1e4];
        let bounds = engine
            .sample_roundoff(&distances, &AtomicBool::new(false))
            .unwrap();
        let relative: Vec<f64> = distances
            .iter()
            .zip(&bounds)
            .map(|(&d0, b)| {
                let c = engine.bar_coefficients(d0).unwrap();
                assert!(b.iter().all(|v| v.is_finite() && *v > 0.0), "{b:?}");
                b[0] / c[0][2].norm()
            })
            .collect();
        assert!(relative[0] < 1e-12, "{relative:?}");
        assert!(relative[1] > 1e3 * relative[0], "{relative:?}");
        assert!(relative[2] > 1.0, "{relative:?}");
    }

    #[test]
    fn the_round_off_scale_stops_when_cancelled() {
        let engine = Engine::new(Setup::paper(), Resolution::converged()).unwrap();
        let cancel = AtomicBool::new(true);
        assert!(engine.sample_roundoff(&[0.3], &cancel).is_err());
    }
}
