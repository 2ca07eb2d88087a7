//! Unit tests of the engine's caps, cost budget, cancellation, thread pools and the Nyquist
//! harmonic (issue 11).

use crate::detector::Mode;
use crate::engine::*;
use crate::error::Error;
use crate::geometry::Bar;
use crate::limits::{Budget, MAX_DISTANCES, MAX_ROTORS};
use crate::numerics::{AxisRule, BarRule, DetectorRule, Resolution};
use crate::parallel::with_threads;
use crate::setup::Setup;
use proptest::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

fn coarse(angles: usize) -> Resolution {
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
        angles,
        ..Resolution::converged()
    }
}

/// A setup of `n` small bars along the detector (valid for any n: they do not overlap).
fn small_bars(n: usize) -> Setup {
    let mut setup = Setup::paper();
    let template = setup.bars[0].clone();
    setup.bars = (0..n)
        .map(|i| Bar {
            length: 0.02,
            width: 0.005,
            height: 0.005,
            mass: 0.01,
            x: 0.025 + 0.05 * i as f64,
            ..template.clone()
        })
        .collect();
    setup
}

/// The configurations in the documented order, from a plain eager enumeration.
fn reference_order(bars: usize) -> Vec<String> {
    let mut all: Vec<(usize, String)> = (0..3usize.pow(bars as u32))
        .filter_map(|code| {
            let mut c = code;
            let names: Vec<&str> = (0..bars)
                .map(|_| {
                    let d = ["CCW", "CW", "off"][c % 3];
                    c /= 3;
                    d
                })
                .collect();
            let off = names.iter().filter(|d| **d == "off").count();
            (off < bars).then(|| (off, names.join("-")))
        })
        .collect();
    all.sort_by_key(|(off, _)| *off);
    all.into_iter().map(|(_, name)| name).collect()
}

#[test]
fn configurations_are_enumerated_lazily_in_the_documented_order() {
    for bars in [1, 3, 4] {
        assert_eq!(
            all_names(bars).unwrap(),
            reference_order(bars),
            "{bars} bars"
        );
    }
    // The paper's own order for two bars.
    assert_eq!(
        all_names(2).unwrap(),
        ["CCW-CW", "CW-CCW", "CCW-CCW", "CW-CW", "CCW-off", "CW-off", "off-CCW", "off-CW"]
    );
    // Lazy: the first few of the largest setup without building all 6560.
    let first: Vec<String> = configurations(MAX_ROTORS)
        .unwrap()
        .take(2)
        .map(|c| c.to_string())
        .collect();
    assert_eq!(
        first,
        [
            "CCW-CCW-CCW-CCW-CCW-CCW-CCW-CCW",
            "CW-CCW-CCW-CCW-CCW-CCW-CCW-CCW"
        ]
    );
    assert_eq!(configurations(MAX_ROTORS).unwrap().count(), 6560);
}

#[test]
fn more_rotors_than_the_cap_are_refused_naming_bars_and_the_cap() {
    for rotors in [MAX_ROTORS + 1, 20, 1000] {
        let err = all_configurations(rotors).unwrap_err();
        assert!(
            matches!(&err, Error::OutOfRange { field, .. } if field == "bars"),
            "{err}"
        );
        let text = err.to_string();
        assert!(text.contains("at most 8 rotors (bars + bodies)"), "{text}");
        let err = small_bars(rotors).validate().unwrap_err();
        assert_eq!(err.to_string(), text);
    }
    small_bars(MAX_ROTORS).validate().unwrap();
    // A wrong-length name on a setup at the cap does not list 6560 names.
    let err = Configuration::parse_for_rotors("CW-CCW", MAX_ROTORS)
        .unwrap_err()
        .to_string();
    assert!(err.len() < 300, "{err}");
}

#[test]
fn a_setup_at_the_rotor_cap_computes_one_configuration() {
    let setup = small_bars(MAX_ROTORS);
    let engine = Engine::new(setup.clone(), coarse(16)).unwrap();
    let config = vec![["CW"; MAX_ROTORS].join("-")];
    let grid = SweepGrid::new(&setup, &coarse(16), &config, &[2], &[0.3]).unwrap();
    let sweep = engine.sweep(&[0.3]).unwrap();
    let mode = Mode::named("bending1", &setup.detector).unwrap();
    let out = grid.responses(&sweep, &mode).unwrap();
    assert!(out.responses[0].gamma.norm() > 0.0);
}

#[test]
fn the_nyquist_harmonic_is_refused_everywhere_naming_harmonic_and_angles() {
    let setup = Setup::paper();
    let ok = vec!["CCW-CW".to_string()];
    let engine = Engine::new(setup.clone(), coarse(16)).unwrap();
    let sweep = engine.sweep(&[0.3]).unwrap();
    let config = Configuration::parse_for_rotors("CCW-CW", 2).unwrap();
    // The coefficient is stored (the FFT's last bin) but no response is made from it.
    assert_eq!(sweep.coefficients()[0][0].len(), 9);
    let err = sweep.response(&config, 0, 8).unwrap_err().to_string();
    assert!(err.starts_with("harmonic = 8 is not allowed"), "{err}");
    assert!(
        err.contains("Nyquist harmonic angles / 2 = 8 at 16 angles"),
        "{err}"
    );
    sweep.response(&config, 0, 7).unwrap();
    let err = SweepGrid::new(&setup, &coarse(64), &ok, &[32], &[0.3]).unwrap_err();
    assert!(err.to_string().contains("from 1 to 31"), "{err}");
    // With an odd count the last bin is a genuine harmonic.
    SweepGrid::new(&setup, &coarse(63), &ok, &[31], &[0.3]).unwrap();
    assert_eq!(max_harmonic(64), 31);
    assert_eq!(max_harmonic(63), 31);
    assert_eq!(max_harmonic(2), 0);
}

#[test]
fn the_highest_allowed_harmonic_is_right_where_the_nyquist_one_is_not() {
    // The force of one bar at 16 angles against 64: harmonic 2 agrees up to the aliasing of
    // harmonics 14 and 18 (a few 1e-3 of it at 300 mm); harmonic 8 at 16 angles is a real
    // bin carrying aliased amplitude: exactly the kind of number the refusal keeps out.
    let setup = Setup::paper();
    let few = Engine::new(setup.clone(), coarse(16)).unwrap();
    let many = Engine::new(setup, coarse(64)).unwrap();
    let a = few.bar_coefficients(0.3).unwrap();
    let b = many.bar_coefficients(0.3).unwrap();
    let rel = |x: num_complex::Complex64, y: num_complex::Complex64| (x - y).norm() / y.norm();
    assert!(rel(a[0][2], b[0][2]) < 1e-2, "{} vs {}", a[0][2], b[0][2]);
    assert!(a[0][8].im == 0.0, "the Nyquist bin is real: {}", a[0][8]);
    assert!(b[0][8].im != 0.0, "harmonic 8 has a phase: {}", b[0][8]);
}

proptest! {
    #[test]
    fn a_harmonic_is_accepted_iff_below_the_nyquist_harmonic(angles in 2usize..300, n in 0usize..200) {
        let setup = Setup::paper();
        let res = Resolution { angles, ..coarse(16) };
        let ok = SweepGrid::new(&setup, &res, &["CCW-CW".to_string()], &[n], &[0.3]).is_ok();
        prop_assert_eq!(ok, n >= 1 && 2 * n < angles);
    }

    #[test]
    fn the_rotor_cap_holds_for_any_count(rotors in 0usize..40) {
        prop_assert_eq!(all_configurations(rotors).is_ok(), rotors <= MAX_ROTORS);
        if rotors <= 5 {
            let names = all_names(rotors).unwrap();
            prop_assert_eq!(names.len(), 3usize.pow(rotors as u32).saturating_sub(1));
            let unique: std::collections::HashSet<_> = names.iter().collect();
            prop_assert_eq!(unique.len(), names.len());
        }
    }
}

#[test]
fn work_over_the_budget_is_refused_before_the_nodes_are_built_unless_forced() {
    let setup = Setup::paper();
    let mode = Mode::named("bending1", &setup.detector).unwrap();
    let big = Resolution {
        detector: DetectorRule {
            length: AxisRule::new(5000, 64),
            width: AxisRule::new(1, 3),
            height: AxisRule::new(1, 3),
        },
        angles: 4096,
        ..Resolution::converged()
    };
    let start = Instant::now();
    let err = Engine::for_distances(setup.clone(), big, &mode, Budget::default(), 1).unwrap_err();
    assert!(
        start.elapsed() < Duration::from_millis(500),
        "{:?}",
        start.elapsed()
    );
    assert!(matches!(err, Error::TooLarge { .. }), "{err}");
    let text = err.to_string();
    for word in [
        "interactions",
        "2880000 detector nodes",
        "4096 angle samples",
        "force",
    ] {
        assert!(text.contains(word), "{word}: {text}");
    }
    // The estimate is the work: points x nodes x computed angles (half a turn) x rotors.
    let small = Engine::new(setup.clone(), coarse(16)).unwrap();
    let expected = 2.0 * 8.0 * 16.0 * 8.0 * 3.0;
    assert_eq!(small.estimated_interactions(3), expected);
    // A small budget refuses what the default allows; lifting it allows anything.
    let tiny = Budget {
        max_interactions: expected - 1.0,
    };
    let engine = Engine::for_distances(setup.clone(), coarse(16), &mode, tiny, 3);
    assert!(matches!(engine, Err(Error::TooLarge { .. })));
    let tight = small.clone().with_budget(tiny);
    assert!(tight.sweep(&[0.3, 0.4, 0.5]).is_err());
    assert!(tight.sweep(&[0.3, 0.4]).is_ok());
    let forced = Engine::for_distances(setup, coarse(16), &mode, Budget::forced(true), 3);
    assert!(forced.is_ok());
}

#[test]
fn more_distances_than_the_cap_are_refused_naming_d0() {
    let setup = Setup::paper();
    let engine = Engine::new(setup.clone(), coarse(16))
        .unwrap()
        .with_budget(Budget::unlimited());
    let d0 = vec![0.3; MAX_DISTANCES + 1];
    let err = engine.sweep(&d0).unwrap_err();
    assert_eq!(
        err.to_string(),
        "d0 = 10001 is not allowed: it must be at most 10000 distances per sweep"
    );
    let ok = vec!["CCW-CW".to_string()];
    let err = SweepGrid::new(&setup, &coarse(16), &ok, &[2], &d0).unwrap_err();
    assert!(err.to_string().starts_with("d0 = 10001"), "{err}");
    // The grid's size is capped too: 6560 configurations x 7 harmonics x 10000 distances.
    let setup8 = small_bars(MAX_ROTORS);
    let names = all_names(MAX_ROTORS).unwrap();
    let d0 = vec![0.3; MAX_DISTANCES];
    let err = SweepGrid::new(&setup8, &coarse(16), &names, &[1, 2, 3, 4, 5, 6, 7], &d0);
    assert!(matches!(err, Err(Error::TooLarge { .. })), "{err:?}");
}

/// An engine whose tasks are split in several pieces (21 600 nodes x 540 points).
fn pieced() -> Engine {
    let res = Resolution {
        detector: DetectorRule {
            length: AxisRule::new(400, 6),
            width: AxisRule::new(1, 3),
            height: AxisRule::new(1, 3),
        },
        angles: 8,
        ..Resolution::converged()
    };
    Engine::new(Setup::paper(), res).unwrap()
}

#[test]
fn pieced_tasks_are_bitwise_reproducible_across_thread_counts_and_agree_with_one_piece() {
    let engine = pieced();
    assert!(engine.packed.len() >= 3, "{} pieces", engine.packed.len());
    let one = with_threads(Some(1), || engine.angular_samples(0.3).unwrap()).unwrap();
    let three = with_threads(Some(3), || engine.angular_samples(0.3).unwrap()).unwrap();
    assert_eq!(one, three);
    // One kernel call over all the nodes sums in another order, and over the unfolded cloud.
    let whole = crate::kernel::PackedNodes::new(&engine.nodes);
    let mut placed = crate::geometry::PointCloud::default();
    let centre = nalgebra::Vector3::from(engine.setup.centre(0, 0.3));
    engine.clouds[0].place_into(0.0, centre, &mut placed);
    let direct = engine.setup.gravitational_constant * crate::kernel::modal_sum(&whole, &placed);
    assert!(
        (one[0][0] - direct).abs() <= 1e-12 * direct.abs(),
        "{} vs {direct}",
        one[0][0]
    );
}

#[test]
fn a_set_cancel_flag_stops_a_long_computation_within_milliseconds() {
    // About 2e11 interactions: minutes of work if it ran.
    let res = Resolution {
        detector: DetectorRule {
            length: AxisRule::new(4000, 6),
            width: AxisRule::new(1, 3),
            height: AxisRule::new(1, 3),
        },
        angles: 512,
        ..Resolution::converged()
    };
    let engine = Engine::new(Setup::paper(), res).unwrap();
    let cancel = AtomicBool::new(false);
    let (result, latency) = std::thread::scope(|scope| {
        let worker = scope.spawn(|| {
            with_threads(Some(2), || {
                engine.sweep_cancellable(&[0.3, 0.4], &cancel, |_, _| {
                    std::ops::ControlFlow::Continue(())
                })
            })
        });
        std::thread::sleep(Duration::from_millis(200));
        let asked = Instant::now();
        cancel.store(true, Ordering::Relaxed);
        let result = worker.join().unwrap();
        (result, asked.elapsed())
    });
    assert!(matches!(result, Ok(Err(Error::Interrupted))), "{result:?}");
    assert!(latency < Duration::from_millis(200), "{latency:?}");
}

#[test]
fn an_interrupt_cancels_tokens_made_before_it_only() {
    let before = crate::cancel::CancelToken::new();
    assert!(!before.poll());
    crate::cancel::interrupt_all();
    let after = crate::cancel::CancelToken::new();
    assert!(before.poll() && before.flag().load(Ordering::Relaxed));
    assert!(!after.poll());
}
