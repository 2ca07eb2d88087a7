//! Congruent parts (docs/design.md#rigid-test-masses, "Congruent parts"): a rotor's harmonics
//! summed over one part of each group of copies turned about its axis, then multiplied by
//! the copies' phases, are the harmonics of the whole rotor's samples. Exactly where the
//! copies are a whole number of angle steps apart; within the error bar where they are not.

use super::test_mass::{setup_file, LIGO_D0};
use gravkernel::*;
use std::sync::atomic::AtomicBool;

/// c_n = (1/N) sum_j F_j e^(-2 pi i n j / N) of each coordinate, by the plain sum.
fn dft(samples: &[Rigid<f64>], n: usize) -> Rigid<Complex64> {
    let count = samples.len();
    std::array::from_fn(|c| {
        samples
            .iter()
            .enumerate()
            .map(|(j, s)| {
                let phase = -std::f64::consts::TAU * (n * j % count) as f64 / count as f64;
                Complex64::from_polar(s[c], phase)
            })
            .sum::<Complex64>()
            / count as f64
    })
}

/// The largest |c_n| of coordinate `c` over the harmonics below Nyquist.
fn largest(coefficients: &[Complex64]) -> f64 {
    coefficients.iter().map(|v| v.norm()).fold(0.0, f64::max)
}

/// LIGO's rotor is two groups (two cylinders half a turn apart, three a third of a turn
/// apart): at 48 angles every copy is a whole number of steps from its group's first, and
/// the harmonics equal those of the whole rotor's samples to rounding.
#[test]
fn ligo_groups_equal_the_whole_rotor_at_whole_steps() {
    let setup = setup_file("ligo-ncal.toml");
    let resolution = Resolution {
        angles: 48,
        ..Resolution::test_mass()
    };
    let engine = TestMassEngine::new(setup, resolution).unwrap();
    let cancel = AtomicBool::new(false);
    let grouped = engine.coefficients_cancellable(LIGO_D0, &cancel).unwrap();
    let whole = engine.samples_cancellable(LIGO_D0, &cancel).unwrap();
    for (c, coordinate) in grouped[0].iter().enumerate() {
        let scale = largest(coordinate);
        for (n, value) in coordinate.iter().enumerate().take(24) {
            let diff = (value - dft(&whole[0], n)[c]).norm();
            assert!(diff <= 1e-12 * scale, "c {c} n {n}: {diff:e} of {scale:e}");
        }
        // The half-turn pair has no odd harmonics and the triple only multiples of 3, so
        // n = 1, 5, 7 vanish (to rounding).
        for n in [1, 5, 7] {
            assert!(coordinate[n].norm() <= 1e-12 * scale, "c {c} n {n}");
        }
    }
    // One cylinder per group is summed: 2 of the 5 cylinders' pairs.
    let cylinder = setup_file("ligo-ncal.toml").bodies[0].point_count(&resolution.body) / 5;
    let nodes = resolution.detector.length.points()
        * resolution.detector.width.points()
        * resolution.detector.height.points();
    assert_eq!(
        engine.estimated_interactions(1),
        (2 * cylinder * nodes * 48) as f64
    );
}

/// At the default 32 angles the triple's copies are 10 2/3 steps apart: the grouped harmonics
/// then differ from the samples' by the first cylinder's aliased harmonics, which the error
/// bar bounds. Moved close to the test mass and sampled coarsely (16 angles), where aliasing
/// is large, the grouped coefficients stay within their bar of a turn resolved at 512 angles.
#[test]
fn copies_between_steps_stay_within_the_bar() {
    let setup = setup_file("ligo-ncal.toml");
    let cancel = AtomicBool::new(false);
    let engine = TestMassEngine::new(setup.clone(), Resolution::test_mass()).unwrap();
    let grouped = engine.coefficients_cancellable(LIGO_D0, &cancel).unwrap();
    let whole = engine.samples_cancellable(LIGO_D0, &cancel).unwrap();
    for (c, coordinate) in grouped[0].iter().enumerate() {
        let scale = largest(coordinate);
        for (n, value) in coordinate.iter().enumerate().take(16).skip(1) {
            let diff = (value - dft(&whole[0], n)[c]).norm();
            assert!(diff <= 1e-12 * scale, "c {c} n {n}: {diff:e} of {scale:e}");
        }
    }
    // The rotor's rim 5 mm from the test mass's: rotor centre at 0.17011 + 0.1232 + 0.005 m.
    let mut near = setup;
    near.bodies[0].x = 0.0;
    near.bodies[0].z = 0.0;
    // Each cylinder's own azimuthal rule turned with its place, so that the reference rotor
    // is exactly 2- and 3-fold symmetric (with the rules unturned its n = 1 and 7 were 1e-13
    // and 4e-12 of the peak 5 mm away, the grouped values' 1e-16).
    if let BodyShape::Parts(parts) = &mut near.bodies[0].shape {
        for p in parts {
            p.phase_offset = p.y.atan2(p.x);
        }
    }
    let d0 = 0.17011 + 0.10478 + 0.018415 + 0.005;
    let coarse = Resolution {
        angles: 16,
        ..Resolution::test_mass()
    };
    let sweep = TestMassEngine::new(near.clone(), coarse)
        .unwrap()
        .sweep(&[d0], true)
        .unwrap();
    let fine = Resolution {
        angles: 512,
        ..Resolution::test_mass()
    };
    let truth = TestMassEngine::new(near, fine)
        .unwrap()
        .samples_cancellable(d0, &cancel)
        .unwrap();
    let config = Configuration::parse_for_rotors("CCW", 1).unwrap();
    let mut aliased = 0.0f64;
    for n in 1..8 {
        let value: Rigid<Complex64> = std::array::from_fn(|c| sweep.coefficients()[0][0][c][n]);
        let bar = sweep.configuration_errors(&config, 0, n).unwrap().unwrap();
        let exact = dft(&truth[0], n);
        for c in 0..6 {
            // The reference's rounding, of the peak force (torque).
            let peak = truth[0].iter().map(|s| s[c].abs()).fold(0.0, f64::max);
            let error = (value[c] - exact[c]).norm();
            if exact[c].norm() > 1e-3 * peak {
                aliased = aliased.max(error / exact[c].norm());
            }
            assert!(
                error <= bar[c] + 1e-12 * peak,
                "n {n} c {c}: error {error:e} > bar {:e}",
                bar[c]
            );
        }
    }
    // The case does test aliasing: 16 angles are visibly off on some large harmonic.
    assert!(aliased > 1e-6, "largest relative error {aliased:e}");
}

/// A rotor whose parts have no copies (LIGO's five cylinders at five different radii) is summed
/// as a whole, as before the groups: its coefficients are the FFT of its samples bit for bit.
#[test]
fn a_rotor_without_copies_is_summed_whole_bit_for_bit() {
    let mut setup = setup_file("ligo-ncal.toml");
    if let BodyShape::Parts(parts) = &mut setup.bodies[0].shape {
        for (i, p) in parts.iter_mut().enumerate() {
            let scale = 1.0 + 0.01 * i as f64;
            p.x *= scale;
            p.y *= scale;
        }
    }
    let engine = TestMassEngine::new(setup, Resolution::test_mass()).unwrap();
    let cancel = AtomicBool::new(false);
    let grouped = engine.coefficients_cancellable(LIGO_D0, &cancel).unwrap();
    let whole = engine.samples_cancellable(LIGO_D0, &cancel).unwrap();
    for (c, coordinate) in grouped[0].iter().enumerate() {
        let series: Vec<f64> = whole[0].iter().map(|s| s[c]).collect();
        assert_eq!(
            coordinate,
            &gravkernel::numerics::harmonics::coefficients(&series).unwrap()
        );
    }
}
