//! `RotorSeries` and its interpolation bound on forces whose every harmonic is known: the
//! Poisson kernel F(phi) = (1 - r^2) / (1 - 2 r cos(m phi) + r^2) = sum_k r^|k| e^{i k m phi},
//! which decays geometrically like a rotor's force (r -> 1 as the gap closes), and with m = 2
//! has only even harmonics, as a half-turn-symmetric rotor does.

use super::{InterpolationError, RotorSeries};
use crate::error::Error;
use num_complex::Complex64;
use std::f64::consts::TAU;

/// (F, dF/dphi) of the Poisson kernel in m phi.
fn poisson(r: f64, m: f64, phi: f64) -> (f64, f64) {
    let d = 1.0 - 2.0 * r * (m * phi).cos() + r * r;
    let f = (1.0 - r * r) / d;
    (f, -f * 2.0 * r * m * (m * phi).sin() / d)
}

/// The series of N samples of the kernel: the samples' DFT, c_n = (1/N) sum_j F_j e^{-i n phi_j}.
fn sampled(r: f64, m: f64, n: usize) -> RotorSeries {
    let f: Vec<f64> = (0..n)
        .map(|j| poisson(r, m, TAU * j as f64 / n as f64).0)
        .collect();
    let own: Vec<Complex64> = (0..=n / 2)
        .map(|k| {
            f.iter()
                .enumerate()
                .map(|(j, v)| v * Complex64::from_polar(1.0, -TAU * (k * j) as f64 / n as f64))
                .sum::<Complex64>()
                / n as f64
        })
        .collect();
    RotorSeries::new(&own, n, 0.0).unwrap()
}

/// The largest |S - F| / P and |S' - F'| / D over 16 angles per sample interval.
fn actual(s: &RotorSeries, r: f64, m: f64) -> (f64, f64) {
    let w = |k: usize| {
        if k == 0 || 2 * k == s.samples() {
            1.0
        } else {
            2.0
        }
    };
    let c = s.coefficients();
    let peak: f64 = (0..c.len()).map(|k| w(k) * c[k].norm()).sum();
    let slope_peak: f64 = (0..c.len()).map(|k| w(k) * k as f64 * c[k].norm()).sum();
    let points = 16 * s.samples();
    (0..points)
        .map(|j| {
            let phi = TAU * (j as f64 + 0.37) / points as f64;
            let (f, df) = poisson(r, m, phi);
            let (v, dv) = s.eval_with_derivative(phi);
            ((v - f).abs() / peak, (dv - df).abs() / slope_peak)
        })
        .fold((0.0, 0.0), |(a, b), (x, y)| {
            (f64::max(a, x), f64::max(b, y))
        })
}

#[test]
fn series_bound_covers_the_actual_error_and_is_within_100_times_of_it() {
    // r from a far rotor (0.5) to near contact (0.97); m = 2: only even harmonics.
    for (r, m) in [(0.5, 1.0), (0.8, 1.0), (0.9, 2.0), (0.97, 1.0), (0.97, 2.0)] {
        for n in [32usize, 64, 128, 256, 512, 1024] {
            let s = sampled(r, m, n);
            let bound = s.interpolation_error();
            let (value, slope) = actual(&s, r, m);
            println!(
                "r = {r}, m = {m}, N = {n}: bound {bound:?}, actual {value:.2e} / {slope:.2e}"
            );
            if value < 1e-13 {
                continue; // converged to rounding: nothing left to bound
            }
            let label = format!("r = {r}, m = {m}, N = {n}");
            assert!(
                bound.value >= value,
                "{label}: value {value:e} over its bound {bound:?}"
            );
            assert!(
                bound.derivative >= slope,
                "{label}: slope {slope:e} over its bound {bound:?}"
            );
            if value > 1e-3 {
                continue; // off by more than 0.1 %: too coarse for the tail to show its decay
            }
            assert!(
                bound.value <= 100.0 * value,
                "{label}: value bound {bound:?} vs {value:e}"
            );
            assert!(
                bound.derivative <= 100.0 * slope,
                "{label}: slope bound {bound:?} vs {slope:e}"
            );
        }
    }
}

#[test]
fn series_bound_is_infinite_where_the_harmonics_do_not_decay_and_zero_for_a_constant() {
    // A Nyquist-strong spectrum: (-1)^j samples are not resolved by any count.
    let own: Vec<Complex64> = (0..=8)
        .map(|k| Complex64::new(if k == 8 { 1.0 } else { 0.1 }, 0.0))
        .collect();
    let s = RotorSeries::new(&own, 16, 0.0).unwrap();
    assert_eq!(s.interpolation_error().value, f64::INFINITY);
    assert!(!s.meets_tolerance(1.0));
    let mut constant = vec![Complex64::new(0.0, 0.0); 9];
    constant[0] = Complex64::new(3.0, 0.0);
    let s = RotorSeries::new(&constant, 16, 0.0).unwrap();
    assert_eq!(
        s.interpolation_error(),
        InterpolationError {
            value: 0.0,
            derivative: 0.0
        }
    );
}

#[test]
fn series_bound_reaches_only_the_rounding_floor_when_converged() {
    let s = sampled(0.5, 1.0, 256);
    assert!(
        s.interpolation_error().worst() < 1e-9,
        "{:?}",
        s.interpolation_error()
    );
}

#[test]
fn series_takes_a_huge_phase_offset_modulo_a_turn() {
    // Issue 23, item 5: n * 1e305 overflowed to infinity and every coefficient above c_0 was NaN.
    let n = 65_536;
    let mut own = vec![Complex64::new(0.0, 0.0); n / 2 + 1];
    own[0] = Complex64::new(1.0, 0.0);
    own[2] = Complex64::new(0.5, -0.25);
    let huge = RotorSeries::new(&own, n, 1e305).unwrap();
    assert!(huge.coefficients().iter().all(|c| c.is_finite()));
    assert!(huge.eval(0.3).is_finite());
    let reduced = RotorSeries::new(&own, n, 1e305 % TAU).unwrap();
    assert_eq!(huge.coefficients(), reduced.coefficients());
    assert_eq!(huge.phase_offset(), 1e305);
    // An offset within a turn, of either sign, is used as given (earlier series unchanged).
    for offset in [-0.3, 2.0, -6.2] {
        let s = RotorSeries::new(&own[..5], 8, offset).unwrap();
        assert_eq!(
            s.harmonic(2),
            Some(own[2] * Complex64::from_polar(1.0, 2.0 * offset))
        );
    }
}

#[test]
fn series_refuses_a_non_finite_phase_offset_naming_it() {
    let own = vec![Complex64::new(1.0, 0.0); 5];
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        match RotorSeries::new(&own, 8, bad) {
            Err(Error::OutOfRange { field, .. }) => assert_eq!(field, "phase_offset"),
            other => panic!("offset {bad}: {other:?}"),
        }
    }
}
