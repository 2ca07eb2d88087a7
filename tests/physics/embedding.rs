//! The embedding API: the modal force at arbitrary angles (`Engine::modal_forces`), each
//! rotor's Fourier series (`Engine::rotor_series`), and the angle convention
//! (`Configuration::angles`) against the harmonic path.

use gravkernel::*;
use realfft::RealFftPlanner;
use std::f64::consts::{PI, TAU};

/// The paper's setup with what breaks its symmetries: a phase offset on bar 2, an eccentric
/// bar 1 (odd harmonics) and a misalignment, so a wrong offset or sign shows.
fn asymmetric_setup() -> Setup {
    let mut setup = Setup::paper();
    setup.bars[0].eccentricity = [2e-3, -1e-3];
    setup.bars[1].phase_offset = 0.3;
    setup.misalignment = 0.01;
    setup
}

fn fft(samples: &[f64]) -> Vec<Complex64> {
    let fft = RealFftPlanner::<f64>::new().plan_fft_forward(samples.len());
    let mut input = samples.to_vec();
    let mut out = fft.make_output_vec();
    fft.process(&mut input, &mut out).unwrap();
    out.into_iter().map(|c| c / samples.len() as f64).collect()
}

#[test]
fn series_and_direct_evaluation_agree_to_1e_12_of_the_peak_at_256_angles() {
    // A series from 256 angle samples, evaluated on its samples and half-way between them
    // (where a truncated or wrongly weighted series is worst).
    let resolution = Resolution {
        angles: 256,
        ..Resolution::converged()
    };
    let engine = Engine::new(asymmetric_setup(), resolution).unwrap();
    let d0 = 0.33;
    let series = engine.rotor_series(d0).unwrap();
    assert_eq!(series.len(), 2);
    let rotors = series.len();
    let mut worst: f64 = 0.0;
    for j in 0..512 {
        let phi = TAU * j as f64 / 512.0;
        let direct = engine.modal_forces(d0, &vec![phi; rotors]).unwrap();
        for (k, s) in series.iter().enumerate() {
            let peak = s.coefficients().iter().map(|c| 2.0 * c.norm()).sum::<f64>();
            let err = (s.eval(phi) - direct[k]).abs() / peak;
            worst = worst.max(err);
            assert!(
                err < 1e-12,
                "rotor {k}, phi = {phi}: {} vs {} ({err:e})",
                s.eval(phi),
                direct[k]
            );
        }
    }
    println!("series vs direct, 256 angles: worst {worst:.2e} of the peak");
}

#[test]
fn the_default_64_angle_series_is_good_to_about_1e_5_of_the_peak_between_samples() {
    // What the RotorSeries docs promise: between the samples the series misses the harmonics
    // above N/2, about 1e-5 of the peak for the paper's bars at 0.3 m with 64 angles.
    let setup = Setup::paper();
    let engine = Engine::new(setup, Resolution::converged()).unwrap();
    let d0 = 0.3;
    let series = engine.rotor_series(d0).unwrap();
    let mut worst: f64 = 0.0;
    for j in 0..128 {
        let phi = TAU * (j as f64 + 0.5) / 128.0;
        let direct = engine.modal_forces(d0, &vec![phi; series.len()]).unwrap();
        for (k, s) in series.iter().enumerate() {
            let peak = s.coefficients().iter().map(|c| 2.0 * c.norm()).sum::<f64>();
            worst = worst.max((s.eval(phi) - direct[k]).abs() / peak);
        }
    }
    println!("series vs direct, 64 angles: worst {worst:.2e} of the peak");
    assert!(worst > 1e-7 && worst < 1e-4, "{worst:e}");
}

#[test]
fn fft_of_modal_forces_over_a_turn_reproduces_bar_coefficients() {
    let engine = Engine::new(asymmetric_setup(), Resolution::converged()).unwrap();
    let (d0, n) = (0.35, engine.resolution().angles);
    let own = engine.bar_coefficients(d0).unwrap();
    for (k, own_k) in own.iter().enumerate() {
        let offset = engine.setup().phase_offset(k);
        // Own angle 2 pi j / N: the absolute angle minus the offset that modal_forces adds.
        let samples: Vec<f64> = (0..n)
            .map(|j| {
                let phi = TAU * j as f64 / n as f64 - offset;
                engine.modal_forces(d0, &[phi, phi]).unwrap()[k]
            })
            .collect();
        let got = fft(&samples);
        let peak = own_k.iter().map(|c| c.norm()).fold(0.0, f64::max);
        for (m, (a, b)) in got.iter().zip(own_k).enumerate() {
            assert!(
                (a - b).norm() < 1e-12 * peak,
                "rotor {k}, n = {m}: {a} vs {b}"
            );
        }
    }
}

#[test]
fn the_series_interpolates_its_samples_with_the_nyquist_term_weighted_once() {
    // Samples with a strong Nyquist component: F_j = (-1)^j + 0.5 cos(phi_j).
    for n in [8usize, 9] {
        let samples: Vec<f64> = (0..n)
            .map(|j| {
                (if j % 2 == 0 { 1.0 } else { -1.0 }) + 0.5 * (TAU * j as f64 / n as f64).cos()
            })
            .collect();
        let s = RotorSeries::new(&fft(&samples), n, 0.0).unwrap();
        for (j, f) in samples.iter().enumerate() {
            let got = s.eval(TAU * j as f64 / n as f64);
            assert!((got - f).abs() < 1e-13, "N = {n}, j = {j}: {got} vs {f}");
        }
    }
}

#[test]
fn the_derivative_is_the_slope_of_the_series() {
    let engine = Engine::new(asymmetric_setup(), Resolution::converged()).unwrap();
    let series = engine.rotor_series(0.3).unwrap();
    let h = 1e-5;
    for s in &series {
        let peak = s.coefficients().iter().map(|c| 2.0 * c.norm()).sum::<f64>();
        for phi in [0.0, 0.7, 2.0, 4.4] {
            let (_, slope) = s.eval_with_derivative(phi);
            // Central difference, error O(h^2 n^3 peak).
            let fd = (s.eval(phi + h) - s.eval(phi - h)) / (2.0 * h);
            assert!(
                (slope - fd).abs() < 1e-6 * peak,
                "phi = {phi}: {slope} vs {fd}"
            );
        }
    }
}

#[test]
fn harmonic_n_carries_the_phase_offset_of_the_absolute_angle() {
    let engine = Engine::new(asymmetric_setup(), Resolution::converged()).unwrap();
    let own = engine.bar_coefficients(0.3).unwrap();
    let series = engine.rotor_series(0.3).unwrap();
    for (k, s) in series.iter().enumerate() {
        let offset = engine.setup().phase_offset(k);
        assert_eq!(s.max_harmonic(), 32);
        assert!(s.harmonic(33).is_none());
        for n in 0..=32 {
            let expected = own[k][n] * Complex64::from_polar(1.0, n as f64 * offset);
            assert!((s.harmonic(n).unwrap() - expected).norm() <= 1e-15 * own[k][2].norm());
        }
    }
}

#[test]
fn forces_along_configuration_angles_give_the_harmonic_path_coefficients() {
    // The time series F(t) = sum_k F_k(phi_k(t)) over one period 2 pi / Omega, sampled at N
    // times, has the time coefficients of Sweep::configuration_coefficient. The time samples
    // fall on shifted angles (pi/2 + offset), so the two agree up to aliasing of harmonics
    // near N: 256 angles make it negligible.
    let setup = asymmetric_setup();
    let resolution = Resolution {
        angles: 256,
        ..Resolution::converged()
    };
    let engine = Engine::new(setup.clone(), resolution).unwrap();
    let d0 = 0.32;
    let sweep = engine.sweep(&[d0]).unwrap();
    let omega = 2.0 * PI * 3.0;
    let n = engine.resolution().angles;
    for config in all_configurations(2).unwrap() {
        let samples: Vec<f64> = (0..n)
            .map(|j| {
                let t = TAU / omega * j as f64 / n as f64;
                let f = engine.modal_forces(d0, &config.angles(omega, t)).unwrap();
                config
                    .directions()
                    .iter()
                    .zip(&f)
                    .filter(|(d, _)| **d != Direction::Off)
                    .map(|(_, f)| f)
                    .sum()
            })
            .collect();
        let got = fft(&samples);
        for (h, got_h) in got.iter().enumerate().take(5).skip(1) {
            let expected = sweep.configuration_coefficient(&config, 0, h).unwrap();
            let scale = samples.iter().fold(0.0, |m: f64, f| m.max(f.abs()));
            assert!(
                (got_h - expected).norm() < 1e-11 * scale,
                "{config}, n = {h}: {got_h} vs {expected}"
            );
        }
    }
}

#[test]
fn modal_forces_refuses_bad_angles_and_distances() {
    let engine = Engine::new(Setup::paper(), Resolution::converged()).unwrap();
    let e = engine.modal_forces(0.3, &[0.0]).unwrap_err();
    assert!(e.to_string().contains("angles"), "{e}");
    let e = engine.modal_forces(0.3, &[0.0, f64::NAN]).unwrap_err();
    assert!(e.to_string().contains("angles"), "{e}");
    let e = engine.modal_forces(0.01, &[0.0, 0.0]).unwrap_err();
    assert!(e.to_string().contains("d0"), "{e}");
}

#[test]
fn rotor_series_is_send_sync_and_cheap_to_clone() {
    fn send_sync<T: Send + Sync + Clone>() {}
    send_sync::<RotorSeries>();
}

#[test]
fn modal_forces_rows_are_the_single_evaluations_and_stop_on_cancel() {
    use std::sync::atomic::AtomicBool;
    let engine = Engine::new(asymmetric_setup(), Resolution::converged()).unwrap();
    let angles = [0.1, 1.2, 2.0, -0.4, 3.3, 0.0];
    let rows = engine
        .modal_forces_rows(0.3, &angles, &AtomicBool::new(false))
        .unwrap();
    for (row, got) in angles.chunks(2).zip(rows.chunks(2)) {
        assert_eq!(engine.modal_forces(0.3, row).unwrap(), got);
    }
    let odd = engine.modal_forces_rows(0.3, &angles[..5], &AtomicBool::new(false));
    assert!(odd
        .unwrap_err()
        .to_string()
        .contains("multiple of the rotor count"));
    let cancelled = engine.modal_forces_rows(0.3, &angles, &AtomicBool::new(true));
    assert!(matches!(cancelled, Err(Error::Interrupted)));
    let tiny = engine.clone().with_budget(limits::Budget {
        max_interactions: 1.0,
    });
    assert!(tiny
        .modal_forces_rows(0.3, &angles, &AtomicBool::new(false))
        .is_err());
}

#[test]
fn configuration_parse_counts_the_bodies_of_the_setup() {
    // A setup with [[bodies]]: the doc pattern used to count the bars only.
    let mut setup = Setup::paper();
    setup.bodies.push(Body {
        shape: BodyShape::Points(PointCloud {
            x: vec![0.01],
            y: vec![0.0],
            z: vec![0.0],
            m: vec![1.0],
        }),
        x: 2.0,
        y: 0.0,
        z: 0.0,
        phase_offset: 0.0,
    });
    let config = Configuration::parse("CW-CCW-off", &setup).unwrap();
    assert_eq!(config.directions().len(), 3);
    let err = Configuration::parse("CW-CCW", &setup).unwrap_err();
    assert!(err.to_string().contains("the setup has 3"), "{err}");
}

/// The largest |S - F| / P over `m` angles between the samples, F the direct force; and
/// the largest |S' - F'| / D, F' the slope of `reference`, a series of twice the samples.
fn series_errors(
    engine: &Engine,
    d0: f64,
    series: &[RotorSeries],
    reference: &[RotorSeries],
    m: usize,
) -> Vec<(f64, f64)> {
    let mut worst = vec![(0.0f64, 0.0f64); series.len()];
    for j in 0..m {
        // Off the samples of every series (an irrational fraction of a step).
        let phi = TAU * (j as f64 + 0.5 + 0.0137) / m as f64;
        let direct = engine.modal_forces(d0, &vec![phi; series.len()]).unwrap();
        for (k, s) in series.iter().enumerate() {
            let (v, dv) = s.eval_with_derivative(phi);
            let (_, dref) = reference[k].eval_with_derivative(phi);
            worst[k].0 = worst[k].0.max((v - direct[k]).abs() / s.peak());
            worst[k].1 = worst[k].1.max((dv - dref).abs() / s.slope_peak());
        }
    }
    worst
}

#[test]
fn the_series_bound_covers_its_error_between_samples_from_0_296_m_to_near_contact() {
    // Issue 23, item 3: at 64 angles the paper's series is 2.8e-5 of the peak off at 0.296 m
    // and 2.2e-2 at 0.2552 m (its slope 68 %), with no bound. Each series now carries one; it
    // must cover the error measured between the samples, and (values) lie within 100 times
    // of it. The series of `rotor_series_within` are checked, and the default 64 angles
    // (docs/design.md#the-rotorseries-interpolation-bound: where the spectrum rises again
    // beyond N/2 a bound can fall short, which `rotor_series_within` guards against).
    let engine = Engine::new(Setup::paper(), Resolution::default()).unwrap();
    for d0 in [0.296, 0.26, 0.2552] {
        let bounded = engine.rotor_series_within(d0, 1e-6).unwrap();
        assert!(
            bounded.meets_tolerance(),
            "d0 = {d0}: {:?}",
            bounded.stopped_by
        );
        let n = bounded.samples();
        let dense = Engine::new(
            Setup::paper(),
            Resolution {
                angles: (2 * n).min(limits::MAX_ANGLES),
                ..Resolution::default()
            },
        )
        .unwrap()
        .rotor_series(d0)
        .unwrap();
        let mut cases = vec![(n, bounded.series.clone())];
        cases.push((64, engine.rotor_series(d0).unwrap()));
        for (n, series) in cases {
            let errors = series_errors(&engine, d0, &series, &dense, n.max(256));
            for (k, (s, (value, slope))) in series.iter().zip(errors).enumerate() {
                let bound = s.interpolation_error();
                println!(
                    "d0 = {d0}, N = {n}, rotor {k}: value {:.2e} (bound {:.2e}), slope {:.2e} \
                     (bound {:.2e})",
                    value, bound.value, slope, bound.derivative
                );
                // Below 1e-13 the direct force's own rounding is what is measured.
                assert!(bound.value >= value || value < 1e-13, "d0 = {d0}, N = {n}");
                // The known shortfall: 64 angles near contact, where the near field's slowly
                // falling harmonics, all beyond N/2, weigh by k in the slope (up to 2x short;
                // docs/design.md#the-rotorseries-interpolation-bound).
                let known_short = n == 64 && d0 < 0.28 && slope <= 2.5 * bound.derivative;
                assert!(
                    bound.derivative >= slope || slope < 1e-10 || known_short,
                    "d0 = {d0}, N = {n}"
                );
                // Tight where there is more than rounding to bound.
                assert!(
                    bound.value <= 100.0 * value || value < 1e-12,
                    "d0 = {d0}, N = {n}"
                );
            }
        }
    }
}

#[test]
fn a_tolerance_the_caps_cannot_meet_is_reported_not_refused() {
    let engine = Engine::new(Setup::paper(), Resolution::default()).unwrap();
    let capped = engine.clone().with_budget(limits::Budget {
        max_interactions: 2.0 * engine.estimated_interactions(1),
    });
    let bounded = capped.rotor_series_within(0.2552, 1e-6).unwrap();
    assert!(!bounded.meets_tolerance());
    assert_eq!(bounded.samples(), 128);
    let why = bounded.stopped_by.unwrap();
    assert!(why.contains("256 angle samples"), "{why}");
    // The first count meeting the tolerance gives exactly the fixed-count series.
    let far = engine.rotor_series_within(0.5, 1e-6).unwrap();
    assert!(far.meets_tolerance());
    assert_eq!(far.series, engine.rotor_series(0.5).unwrap());
    for bad in [0.0, -1e-6, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            engine.rotor_series_within(0.3, bad),
            Err(Error::OutOfRange { ref field, .. }) if field == "tolerance"
        ));
    }
}
