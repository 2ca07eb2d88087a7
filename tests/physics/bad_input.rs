//! 8. Bad input.

use crate::support::*;
use gravkernel::*;
use proptest::prelude::*;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// Sets one field of a setup.
type Mutator = (&'static str, fn(&mut Setup, f64));

/// Fields that must be finite and > 0.
const POSITIVE_FIELDS: [Mutator; 16] = [
    ("detector.length", |s, v| s.detector.length = v),
    ("detector.width", |s, v| s.detector.width = v),
    ("detector.height", |s, v| s.detector.height = v),
    ("detector.mass", |s, v| s.detector.mass = v),
    ("detector.bending_stiffness", |s, v| {
        s.detector.bending_stiffness = v
    }),
    ("detector.quality_factor", |s, v| {
        s.detector.quality_factor = v
    }),
    ("detector.resonance_frequency", |s, v| {
        s.detector.resonance_frequency = Some(v)
    }),
    ("gravitational_constant", |s, v| {
        s.gravitational_constant = v
    }),
    ("bars[0].length", |s, v| s.bars[0].length = v),
    ("bars[0].width", |s, v| s.bars[0].width = v),
    ("bars[0].height", |s, v| s.bars[0].height = v),
    ("bars[0].mass", |s, v| s.bars[0].mass = v),
    ("bars[1].length", |s, v| s.bars[1].length = v),
    ("bars[1].width", |s, v| s.bars[1].width = v),
    ("bars[1].height", |s, v| s.bars[1].height = v),
    ("bars[1].mass", |s, v| s.bars[1].mass = v),
];

/// Fields that must be finite.
const FINITE_FIELDS: [Mutator; 11] = [
    ("bars[0].x", |s, v| s.bars[0].x = v),
    ("bars[0].z", |s, v| s.bars[0].z = v),
    ("bars[0].phase_offset_deg", |s, v| {
        s.bars[0].phase_offset = v
    }),
    ("bars[0].eccentricity_x", |s, v| {
        s.bars[0].eccentricity[0] = v
    }),
    ("bars[0].eccentricity_y", |s, v| {
        s.bars[0].eccentricity[1] = v
    }),
    ("bars[1].x", |s, v| s.bars[1].x = v),
    ("bars[1].z", |s, v| s.bars[1].z = v),
    ("bars[1].phase_offset_deg", |s, v| {
        s.bars[1].phase_offset = v
    }),
    ("bars[1].eccentricity_x", |s, v| {
        s.bars[1].eccentricity[0] = v
    }),
    ("bars[1].eccentricity_y", |s, v| {
        s.bars[1].eccentricity[1] = v
    }),
    ("misalignment_deg", |s, v| s.misalignment = v),
];

fn assert_out_of_range<T: std::fmt::Debug>(result: Result<T>, name: &str) {
    match result {
        Err(e @ Error::OutOfRange { .. }) => {
            let Error::OutOfRange { field, .. } = &e else {
                unreachable!()
            };
            assert_eq!(field, name, "{e}");
            assert!(e.to_string().contains(name), "{e}");
        }
        Err(other) => panic!("{name}: expected OutOfRange, got {other:?}"),
        Ok(_) => panic!("{name}: expected OutOfRange, got Ok"),
    }
}

#[test]
fn invalid_fields_are_named() {
    for (name, set) in POSITIVE_FIELDS {
        for v in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 0.0, -0.0, -1.0] {
            let mut s = Setup::paper();
            set(&mut s, v);
            assert_out_of_range(Engine::new(s, coarse(8)), name);
        }
    }
    for (name, set) in FINITE_FIELDS {
        for v in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let mut s = Setup::paper();
            set(&mut s, v);
            assert_out_of_range(Engine::new(s, coarse(8)), name);
        }
    }
    let engine = Engine::new(Setup::paper(), coarse(8)).unwrap();
    for d0 in [f64::NAN, f64::INFINITY, 0.0, -0.3] {
        assert_out_of_range(engine.bar_coefficients(d0), "d0");
    }
    assert_out_of_range(
        Response::new(
            &Setup::paper().detector,
            G_CODATA_2018,
            0,
            Complex64::new(1.0, 0.0),
        ),
        "harmonic",
    );
    assert_out_of_range(with_threads(Some(0), || ()), "threads");
}

/// The bars' swept discs (radius hypot(l/2, w/2)) must clear the beam (half width w_d/2):
/// d0 > w_d/2 + sqrt(r^2 - dx^2), where dx is the bar's distance beyond the end of the beam.
#[test]
fn collisions_name_the_bar_and_the_minimum_distance() {
    let setup = Setup::paper();
    let engine = Engine::new(setup.clone(), coarse(8)).unwrap();
    let bar = &setup.bars[0];
    let expected_min = 0.5 * setup.detector.width + (0.5 * bar.length).hypot(0.5 * bar.width);
    let err = engine.bar_coefficients(0.2).unwrap_err();
    let Error::Collision { body, min_d0, .. } = &err else {
        panic!("expected a collision, got {err:?}");
    };
    assert_eq!(body, "bars[0]");
    assert!(
        (min_d0 - expected_min).abs() < 1e-12,
        "{min_d0} vs {expected_min}"
    );
    let message = err.to_string();
    assert!(message.contains("bars[0]"), "{message}");
    assert!(message.contains(&format!("{min_d0:.6}")), "{message}");
    // The minimum is the real threshold.
    assert!(engine.bar_coefficients(expected_min - 1e-9).is_err());
    assert!(engine.bar_coefficients(expected_min + 1e-9).is_ok());

    // Raise bar 1 above the beam: now bar 2 is the one that hits, and it is named.
    let mut raised = setup.clone();
    raised.bars[0].z = 0.02;
    let engine = Engine::new(raised, coarse(8)).unwrap();
    let err = engine.bar_coefficients(0.2).unwrap_err();
    assert!(
        matches!(&err, Error::Collision { body, .. } if body == "bars[1]"),
        "{err:?}"
    );
    assert!(err.to_string().contains("bars[1]"));

    // Two bars whose swept discs overlap.
    let mut crowded = setup;
    crowded.bars[1].x = crowded.bars[0].x + 0.3;
    let err = Engine::new(crowded, coarse(8)).unwrap_err();
    assert!(matches!(err, Error::BodiesOverlap { .. }), "{err:?}");
}

#[test]
fn unknown_configurations_are_refused() {
    for name in ["CCW-XX", "CCW", "off-off", "CCW-CW-CW", "", "ccw_cw"] {
        let err = Configuration::parse_for_rotors(name, 2).unwrap_err();
        assert!(
            matches!(err, Error::UnknownConfiguration { .. }),
            "{name}: {err:?}"
        );
        assert!(err.to_string().contains(name), "{err}");
    }
    // Case-insensitive names are accepted.
    assert!(Configuration::parse_for_rotors("ccw-Cw", 2).is_ok());
}

#[test]
fn bad_resolutions_are_refused() {
    let setup = Setup::paper();
    let base = Resolution::converged();
    type ResMutator = (&'static str, fn(&mut Resolution));
    let zero: [ResMutator; 9] = [
        ("resolution.bar.length.cells", |r| r.bar.length.cells = 0),
        ("resolution.bar.width.order", |r| r.bar.width.order = 0),
        ("resolution.bar.height.cells", |r| r.bar.height.cells = 0),
        ("resolution.detector.length.cells", |r| {
            r.detector.length.cells = 0
        }),
        ("resolution.detector.width.order", |r| {
            r.detector.width.order = 0
        }),
        ("resolution.detector.height.cells", |r| {
            r.detector.height.cells = 0
        }),
        ("resolution.angles", |r| r.angles = 0),
        ("resolution.angles", |r| r.angles = 1),
        ("resolution.detector.length.cells", |r| {
            r.detector.length.cells = usize::MAX
        }),
    ];
    for (name, set) in zero {
        let mut r = base;
        set(&mut r);
        assert_out_of_range(Engine::new(setup.clone(), r), name);
    }
    let huge: [ResMutator; 3] = [
        // 6.4e6 points per bar.
        ("resolution.bar", |r| {
            r.bar.length = AxisRule::new(100_000, 64)
        }),
        // 5.8e7 detector nodes.
        ("resolution.detector", |r| {
            r.detector.length = AxisRule::new(100_000, 64)
        }),
        // 1e6 points x 1e6 nodes x 64 angles = 6.4e13 interactions per distance.
        ("resolution", |r| {
            r.model = DetectorModel::Line;
            r.bar = BarRule {
                length: AxisRule::new(100_000, 10),
                width: AxisRule::new(1, 1),
                height: AxisRule::new(1, 1),
            };
            r.detector.length = AxisRule::new(100_000, 10);
        }),
    ];
    for (name, set) in huge {
        let mut r = base;
        set(&mut r);
        match Engine::new(setup.clone(), r) {
            Err(Error::TooLarge { what, .. }) => assert_eq!(what, name),
            other => panic!("{name}: expected TooLarge, got {other:?}"),
        }
    }
}

/// Any f64, with the special values over-represented.
fn nasty_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(0.0),
        Just(-0.0),
        Just(f64::MIN_POSITIVE),
        Just(5e-324),
        Just(f64::MAX),
        Just(-f64::MAX),
        -2.0..2.0f64,
        1e-12..1e-6f64,
        any::<f64>(),
    ]
}

fn small_resolution() -> impl Strategy<Value = Resolution> {
    let rule = || (0usize..3, 0usize..3).prop_map(|(c, o)| AxisRule::new(c, o));
    (
        [rule(), rule(), rule(), rule(), rule(), rule()],
        0usize..7,
        any::<bool>(),
        any::<bool>(),
        prop_oneof![
            Just(BarModel::Points),
            Just(BarModel::Prism),
            Just(BarModel::Rod)
        ],
    )
        .prop_map(|(r, angles, half, line, bar_model)| Resolution {
            bar: BarRule {
                length: r[0],
                width: r[1],
                height: r[2],
            },
            detector: DetectorRule {
                length: r[3],
                width: r[4],
                height: r[5],
            },
            model: if line {
                DetectorModel::Line
            } else {
                DetectorModel::Volume
            },
            angles,
            half_turn_symmetry: half,
            bar_model,
            ..Resolution::paper()
        })
}

proptest! {
    #![proptest_config(config(256))]

    /// Random garbage in any field (NaN, infinities, zeros, subnormals, huge values) gives Ok or
    /// Err, never a panic; and when the one changed field is invalid, the error names it.
    #[test]
    fn garbage_never_panics(
        field in 0usize..(POSITIVE_FIELDS.len() + FINITE_FIELDS.len()),
        value in nasty_f64(),
        extra_field in 0usize..(POSITIVE_FIELDS.len() + FINITE_FIELDS.len()),
        extra_value in nasty_f64(),
        two in any::<bool>(),
        d0 in nasty_f64(),
        res in small_resolution(),
    ) {
        let all: Vec<Mutator> = POSITIVE_FIELDS.iter().chain(&FINITE_FIELDS).copied().collect();
        let mut setup = Setup::paper();
        (all[field].1)(&mut setup, value);
        if two {
            (all[extra_field].1)(&mut setup, extra_value);
        }
        let outcome = catch_unwind(AssertUnwindSafe(|| {
            let engine = Engine::new(setup.clone(), res);
            let coefficients = engine.as_ref().ok().map(|e| e.bar_coefficients(d0));
            (engine.map(|_| ()), coefficients.map(|c| c.map(|_| ())))
        }));
        prop_assert!(outcome.is_ok(), "panicked for {setup:?} {res:?} d0={d0}");
        let (engine, _) = outcome.unwrap();
        // With only one field changed and a valid resolution, an invalid value must be named.
        let invalid = if field < POSITIVE_FIELDS.len() {
            !(value.is_finite() && value > 0.0)
        } else {
            !value.is_finite()
        };
        if !two && invalid && res.validate().is_ok() {
            match engine {
                Err(Error::OutOfRange { field: named, .. }) => prop_assert_eq!(named, all[field].0),
                other => prop_assert!(false, "{}: expected OutOfRange, got {other:?}", all[field].0),
            }
        }
    }
}
