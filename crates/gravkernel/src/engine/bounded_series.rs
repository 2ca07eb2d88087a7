//! Each rotor's Fourier series with as many angle samples as its interpolation bound needs:
//! the sample count doubles from the resolution's until every rotor's bound meets the
//! caller's tolerance, or a cap stops it (docs/design.md#the-rotorseries-interpolation-bound).

use super::sweep::Engine;
use crate::error::{Error, Result};
use crate::limits::MAX_ANGLES;
use crate::numerics::RotorSeries;
use std::sync::atomic::AtomicBool;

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
    /// doubled until every rotor meets it. When the first count meets it, the series are
    /// exactly [`Engine::rotor_series`]'s. A doubling that would pass [`MAX_ANGLES`], the hard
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
        let mut coarser: Option<Vec<RotorSeries>> = None;
        loop {
            let within = series.iter().all(|s| s.meets_tolerance(tolerance));
            // The model of the tail can miss structure beyond N/2 that the kept harmonics do
            // not show, so the bounds are trusted only once the bounds one doubling coarser
            // covered that series' error, measured exactly against these.
            let confirmed = within
                && coarser
                    .as_ref()
                    .is_none_or(|c| bounds_cover_measured_error(c, &series));
            if within && confirmed {
                return Ok(BoundedSeries {
                    series,
                    tolerance,
                    stopped_by: None,
                });
            }
            let why = if within {
                "bounds under the tolerance but not yet confirmed (the coarser series' bound \
                 fell short of its measured error)"
            } else {
                "bounds over the tolerance"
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

/// Whether each coarse series' bounds cover its error between its samples, measured at its
/// mid-sample angles against the twice-as-fine series (exact there up to its own, far smaller,
/// error: those angles are its odd samples).
fn bounds_cover_measured_error(coarse: &[RotorSeries], fine: &[RotorSeries]) -> bool {
    coarse.iter().zip(fine).all(|(c, f)| {
        let n = c.samples();
        let bound = c.interpolation_error();
        let (peak, slope_peak) = (c.peak(), c.slope_peak());
        (0..n).all(|j| {
            let phi = std::f64::consts::TAU * (j as f64 + 0.5) / n as f64;
            let (v, dv) = c.eval_with_derivative(phi);
            let (w, dw) = f.eval_with_derivative(phi);
            (v - w).abs() <= (bound.value + ROUNDING_ALLOWANCE) * peak
                && (dv - dw).abs() <= (bound.derivative + ROUNDING_ALLOWANCE) * slope_peak
        })
    })
}
