//! Each rotor's Fourier series with as many angle samples as its interpolation bound needs:
//! the sample count doubles from the resolution's until every rotor's bound meets the
//! caller's tolerance, or a cap stops it (docs/design.md#the-rotorseries-interpolation-bound).

use super::sweep::Engine;
use crate::error::{Error, Result};
use crate::limits::MAX_ANGLES;
use crate::numerics::RotorSeries;
use num_complex::Complex64;
use realfft::RealFftPlanner;
use std::f64::consts::TAU;
use std::sync::atomic::{AtomicBool, Ordering};

/// The interpolation tolerance of [`Engine::rotor_series_within`] that gravpy uses when the
/// caller names none: 1e-6 of the peak, for values and slopes.
pub const DEFAULT_SERIES_TOLERANCE: f64 = 1e-6;

/// Each rotor's series from [`Engine::rotor_series_within`], and the tolerance asked of them.
#[derive(Debug, Clone, PartialEq)]
pub struct BoundedSeries {
    /// One series per rotor, bars first, all of the same sample count.
    pub series: Vec<RotorSeries>,
    /// The tolerance asked for, a fraction of the peak (values and slopes alike).
    pub tolerance: f64,
    /// Why the doubling stopped short of the tolerance, when it did (one line): the cap or
    /// the budget that a further doubling would have crossed, and whether the bounds were over
    /// the tolerance or not yet confirmed. `None` when the tolerance is met.
    pub stopped_by: Option<String>,
}

impl BoundedSeries {
    /// Whether the tolerance is met: every rotor's bounds (values and slopes) are at most it,
    /// and the bounds one doubling coarser covered the error measured against these series.
    /// When not, the series are the most finely sampled the caps and the budget allowed.
    pub fn meets_tolerance(&self) -> bool {
        self.stopped_by.is_none()
    }

    /// The largest bound over the rotors, values and slopes (a fraction of the peak).
    pub fn worst_error(&self) -> f64 {
        self.series
            .iter()
            .map(|s| s.interpolation_error().worst())
            .fold(0.0, f64::max)
    }

    /// The sample count N of every series.
    pub fn samples(&self) -> usize {
        self.series.first().map_or(0, RotorSeries::samples)
    }
}

impl Engine {
    /// Each rotor's series at `d0` whose interpolation bound ([`RotorSeries::interpolation_error`],
    /// values and slopes) is at most `tolerance` of the peak: the resolution's angle count,
    /// doubled until every rotor meets it. A count's bounds are accepted once the bounds of
    /// the count one doubling coarser covered that series' error measured against it: for
    /// the first count that is the series of half its angles (an odd count, or one that
    /// cannot be halved, is confirmed by doubling). When the first count is so confirmed,
    /// the series are exactly [`Engine::rotor_series`]'s. A doubling that would pass [`MAX_ANGLES`], the hard
    /// cap on interactions per distance or the time budget is not made: the result then
    /// holds the finest series computed, [`BoundedSeries::meets_tolerance`] is false and
    /// [`BoundedSeries::stopped_by`] says which limit stopped it.
    ///
    /// Refuses a `tolerance` that is not finite and positive ([`Error::OutOfRange`]).
    pub fn rotor_series_within(&self, d0: f64, tolerance: f64) -> Result<BoundedSeries> {
        self.rotor_series_within_cancellable(d0, tolerance, &AtomicBool::new(false))
    }

    /// As [`Engine::rotor_series_within`], stopping with [`Error::Interrupted`] soon after
    /// `cancel` is set.
    pub fn rotor_series_within_cancellable(
        &self,
        d0: f64,
        tolerance: f64,
        cancel: &AtomicBool,
    ) -> Result<BoundedSeries> {
        if !(tolerance.is_finite() && tolerance > 0.0) {
            return Err(Error::OutOfRange {
                field: "tolerance".into(),
                value: tolerance,
                allowed: "finite and > 0 (a fraction of the peak)".into(),
            });
        }
        let mut series = self.rotor_series_cancellable(d0, cancel)?;
        // The first count's bounds are confirmed as every later count's are, by the series
        // one doubling coarser: half the count (half the cost of these). Without it (an odd
        // count, or one too small to halve) they are confirmed by doubling instead.
        let mut coarser = if series.iter().all(|s| s.meets_tolerance(tolerance)) {
            self.halved(d0, series[0].samples(), cancel)?
        } else {
            None
        };
        loop {
            let within = series.iter().all(|s| s.meets_tolerance(tolerance));
            // The model of the tail can miss structure beyond N/2 that the kept harmonics do
            // not show, so the bounds are trusted only once the bounds one doubling coarser
            // covered that series' error, measured exactly against these.
            let covered = match (&coarser, within) {
                (Some(c), true) => Some(bounds_cover_measured_error(c, &series, cancel)?),
                _ => None,
            };
            if covered == Some(true) {
                return Ok(BoundedSeries {
                    series,
                    tolerance,
                    stopped_by: None,
                });
            }
            let why = match covered {
                Some(_) => {
                    "bounds under the tolerance but not yet confirmed (the coarser series' bound \
                     fell short of its measured error)"
                }
                None if within => {
                    "bounds under the tolerance but not yet confirmed (no coarser series to \
                     check them against)"
                }
                None => "bounds over the tolerance",
            };
            let angles = 2 * series[0].samples();
            let finer = if angles > MAX_ANGLES {
                Err(Error::TooLarge {
                    what: "the sample count".into(),
                    estimate: format!("N = {angles}"),
                    limit: format!("limits::MAX_ANGLES = {MAX_ANGLES}"),
                })
            } else {
                self.with_angles(angles)
                    .and_then(|engine| engine.rotor_series_cancellable(d0, cancel))
            };
            match finer {
                Ok(next) => coarser = Some(std::mem::replace(&mut series, next)),
                // Over a cap or the budget: keep what was computed and say why.
                Err(Error::TooLarge {
                    what,
                    estimate,
                    limit,
                }) => {
                    return Ok(BoundedSeries {
                        series,
                        tolerance,
                        stopped_by: Some(format!("{why}; {what} to {estimate} would pass {limit}")),
                    })
                }
                Err(other) => return Err(other),
            }
        }
    }

    /// The series of half of `samples` angles (the coarser series that confirms the first
    /// count's bounds), or `None` when `samples` is odd, or half of it is below a valid count
    /// or over a cap.
    fn halved(
        &self,
        d0: f64,
        samples: usize,
        cancel: &AtomicBool,
    ) -> Result<Option<Vec<RotorSeries>>> {
        if !samples.is_multiple_of(2) {
            return Ok(None);
        }
        match self
            .with_angles(samples / 2)
            .and_then(|engine| engine.rotor_series_cancellable(d0, cancel))
        {
            Ok(series) => Ok(Some(series)),
            Err(Error::TooLarge { .. } | Error::OutOfRange { .. }) => Ok(None),
            Err(other) => Err(other),
        }
    }

    /// The same engine sampling `angles` angles per turn (the clouds and nodes do not depend
    /// on it), checked against the resolution's hard caps.
    fn with_angles(&self, angles: usize) -> Result<Engine> {
        let mut resolution = self.resolution;
        resolution.angles = angles;
        resolution.validate()?;
        let mut engine = self.clone();
        engine.resolution = resolution;
        Ok(engine)
    }
}

/// What the measured error may exceed a bound by: the two series' own rounding (a slope's
/// rounding grows with the harmonic number, to about 1e-12 of its peak at N = 4096).
const ROUNDING_ALLOWANCE: f64 = 1e-11;

/// Whether each coarse series' bounds cover its error, measured at the fine series' samples
/// against it (the fine series is the force there, up to rounding; for twice the count those
/// are the coarse series' samples and its mid-sample angles). Both series are evaluated on
/// that grid by one inverse FFT of their difference, values and slopes: O(N log N) per rotor
/// (evaluating both in full at every angle was O(N^2), 1.6e9 multiply-adds per rotor at
/// N = 32768), and the cancel flag is polled between rotors.
fn bounds_cover_measured_error(
    coarse: &[RotorSeries],
    fine: &[RotorSeries],
    cancel: &AtomicBool,
) -> Result<bool> {
    let mut planner = RealFftPlanner::<f64>::new();
    for (c, f) in coarse.iter().zip(fine) {
        if cancel.load(Ordering::Relaxed) {
            return Err(Error::Interrupted);
        }
        let Some((values, slopes)) = difference_on_samples(c, f, &mut planner) else {
            return Ok(false);
        };
        let bound = c.interpolation_error();
        let value_limit = (bound.value + ROUNDING_ALLOWANCE) * c.peak();
        let slope_limit = (bound.derivative + ROUNDING_ALLOWANCE) * c.slope_peak();
        let within = |d: &Vec<f64>, limit: f64| d.iter().all(|x| x.abs() <= limit);
        if !(within(&values, value_limit) && within(&slopes, slope_limit)) {
            return Ok(false);
        }
    }
    Ok(true)
}

/// (S_c - S_f, dS_c/dphi - dS_f/dphi) at the M sample angles of `fine` (absolute angles
/// 2 pi m / M - offset), from one inverse real FFT each. `None` when `coarse` holds harmonics
/// `fine` cannot (a count over the fine one's, or an odd fine count), or the FFT fails.
fn difference_on_samples(
    coarse: &RotorSeries,
    fine: &RotorSeries,
    planner: &mut RealFftPlanner<f64>,
) -> Option<(Vec<f64>, Vec<f64>)> {
    let m = fine.samples();
    let h = m / 2;
    if !m.is_multiple_of(2) || coarse.max_harmonic() > h {
        return None;
    }
    // The series' weights: 1 for c_0 and an even count's Nyquist harmonic, 2 for the others.
    let weighted = |s: &RotorSeries, n: usize| {
        let w = if n == 0 || (s.samples().is_multiple_of(2) && n == s.samples() / 2) {
            1.0
        } else {
            2.0
        };
        s.harmonic(n).map_or(Complex64::new(0.0, 0.0), |c| w * c)
    };
    // The fine samples sit at own angles 2 pi m / M, absolute angles 2 pi m / M - offset.
    let start = -(fine.phase_offset() % TAU);
    // d(start + 2 pi m / M) = Re sum_n b_n e^{2 pi i n m / M}, b_n = (weighted difference)
    // e^{i n start}; the inverse real FFT sums X_0 + 2 Re sum X_n e^{..} + X_h (-1)^m.
    let b: Vec<Complex64> = (0..=h)
        .map(|n| {
            (weighted(coarse, n) - weighted(fine, n)) * Complex64::from_polar(1.0, n as f64 * start)
        })
        .collect();
    let spectrum = |b_n: &dyn Fn(usize) -> Complex64| -> Vec<Complex64> {
        (0..=h)
            .map(|n| {
                let x = b_n(n);
                if n == 0 || n == h {
                    Complex64::new(x.re, 0.0)
                } else {
                    0.5 * x
                }
            })
            .collect()
    };
    let inverse = planner.plan_fft_inverse(m);
    let grid = |mut x: Vec<Complex64>| {
        let mut out = inverse.make_output_vec();
        inverse.process(&mut x, &mut out).ok().map(|()| out)
    };
    let values = grid(spectrum(&|n| b[n]))?;
    let slopes = grid(spectrum(&|n| Complex64::new(0.0, n as f64) * b[n]))?;
    Some((values, slopes))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Resolution, Setup};

    /// A series of `samples` angles with coefficients falling as 0.8^n, phases spread.
    fn decaying(samples: usize, offset: f64) -> RotorSeries {
        let own: Vec<Complex64> = (0..=samples / 2)
            .map(|n| Complex64::from_polar(0.8f64.powi(n as i32), 0.7 * n as f64))
            .collect();
        RotorSeries::new(&own, samples, offset).unwrap()
    }

    #[test]
    fn the_difference_by_fft_is_the_direct_one_at_every_fine_sample() {
        let mut planner = RealFftPlanner::<f64>::new();
        for (n, offset) in [(16, 0.0), (16, 2.3), (17, -40.1), (64, 1e5)] {
            let (coarse, fine) = (decaying(n, offset), decaying(2 * n, offset));
            let (values, slopes) = difference_on_samples(&coarse, &fine, &mut planner).unwrap();
            for (m, (v, s)) in values.iter().zip(&slopes).enumerate() {
                let phi = TAU * m as f64 / (2 * n) as f64 - offset % TAU;
                let (a, da) = coarse.eval_with_derivative(phi);
                let (b, db) = fine.eval_with_derivative(phi);
                assert!(
                    (v - (a - b)).abs() < 1e-12,
                    "N = {n}, m = {m}: {v} vs {}",
                    a - b
                );
                assert!(
                    (s - (da - db)).abs() < 1e-11,
                    "N = {n}, m = {m}: {s} vs {}",
                    da - db
                );
            }
        }
    }

    #[test]
    fn the_check_is_cheap_at_the_largest_counts_and_cancellable() {
        // N = 32768 against 65536: evaluating both in full at every angle was 1.6e9
        // multiply-adds per rotor, uncancellable.
        let coarse = vec![decaying(32_768, 0.4); 2];
        let fine = vec![decaying(65_536, 0.4); 2];
        assert!(bounds_cover_measured_error(&coarse, &fine, &AtomicBool::new(false)).unwrap());
        assert_eq!(
            bounds_cover_measured_error(&coarse, &fine, &AtomicBool::new(true)),
            Err(Error::Interrupted)
        );
    }

    #[test]
    fn the_first_count_is_confirmed_too() {
        // Far from contact 64 angles meet 1e-6; the series one halving coarser confirms them
        // (its bound covers its error against them), so they are kept as computed.
        let engine = Engine::new(Setup::paper(), Resolution::default()).unwrap();
        let far = engine.rotor_series_within(0.5, 1e-6).unwrap();
        assert!(far.meets_tolerance());
        assert_eq!(far.series, engine.rotor_series(0.5).unwrap());
        let halved = engine.with_angles(32).unwrap().rotor_series(0.5).unwrap();
        let never = AtomicBool::new(false);
        assert!(bounds_cover_measured_error(&halved, &far.series, &never).unwrap());
        // An odd first count cannot be halved: it is confirmed by doubling, and the first
        // count was accepted unconfirmed.
        let odd = Engine::new(
            Setup::paper(),
            Resolution {
                angles: 65,
                ..Resolution::default()
            },
        )
        .unwrap();
        assert!(odd
            .rotor_series(0.5)
            .unwrap()
            .iter()
            .all(|s| s.meets_tolerance(1e-6)));
        let bounded = odd.rotor_series_within(0.5, 1e-6).unwrap();
        assert!(bounded.meets_tolerance(), "{:?}", bounded.stopped_by);
        assert_eq!(bounded.samples(), 130);
    }
}
