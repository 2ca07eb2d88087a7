//! The error bar of a test mass's coefficients (docs/design.md#rigid-test-masses, "error bar").
//!
//! Each coefficient's bound is the sum of four parts:
//! - the test mass's quadrature: the change when its rule is made one step coarser;
//! - the rotors' quadrature: the same for their rule;
//! - aliasing: twice the largest same-parity coefficient among the last harmonics below
//!   Nyquist (harmonic n aliases with N - n, of n's parity for even N, and the spectrum of a
//!   rotor decays beyond those);
//! - rounding: a few epsilon per level of the summation tree times the sum of the terms'
//!   magnitudes.
//!
//! A coarser rule's error is at least twice the base one's wherever Gauss-Legendre or the
//! trapezoid converge geometrically from the coarser step on, so its change bounds the base
//! error; where it cannot (the rule has nothing to drop), the change towards a finer rule
//! stands in. The bar is a bound, not an estimate: loose by the convergence rate of one step.

use super::rigid_engine::{Rigid, TestMassEngine};
use crate::error::Result;
use crate::numerics::quadrature::AxisRule;
use crate::numerics::resolution::{BodyRule, DetectorRule, Resolution};
use num_complex::Complex64;
use std::sync::atomic::AtomicBool;

/// Harmonics below Nyquist whose size sets the aliasing part.
const TAIL_HARMONICS: usize = 4;

/// The comparison engines one error bar needs.
#[derive(Debug)]
pub(super) struct CoefficientBars {
    detector: TestMassEngine,
    body: TestMassEngine,
}

/// One step coarser on an axis: two Gauss points fewer, or half the cells at order <= 2;
/// `None` when the rule is a single point.
fn coarser_axis(a: AxisRule) -> Option<AxisRule> {
    if a.order > 2 {
        Some(AxisRule::new(a.cells, a.order - 2))
    } else if a.cells > 1 {
        Some(AxisRule::new(a.cells.div_ceil(2), a.order))
    } else if a.order == 2 {
        Some(AxisRule::new(1, 1))
    } else {
        None
    }
}

/// The axis one step coarser, or two points finer where nothing can be dropped.
fn compared_axis(a: AxisRule) -> AxisRule {
    coarser_axis(a).unwrap_or(AxisRule::new(a.cells, a.order + 2))
}

fn compared_detector(rule: DetectorRule) -> DetectorRule {
    DetectorRule {
        length: compared_axis(rule.length),
        width: compared_axis(rule.width),
        height: compared_axis(rule.height),
    }
}

fn compared_body(rule: BodyRule) -> BodyRule {
    BodyRule {
        radial: compared_axis(rule.radial),
        azimuthal: if rule.azimuthal >= 8 {
            rule.azimuthal * 3 / 4
        } else {
            rule.azimuthal * 2
        },
        height: compared_axis(rule.height),
    }
}

impl CoefficientBars {
    /// The comparison engines of `engine`: its resolution with the test mass's rule, then the
    /// rotors' rule, one step coarser.
    pub(super) fn new(engine: &TestMassEngine) -> Result<Self> {
        let base = *engine.resolution();
        let with = |resolution: Resolution| {
            TestMassEngine::with_budget(
                engine.setup().clone(),
                resolution,
                crate::limits::Budget::unlimited(),
            )
        };
        Ok(Self {
            detector: with(Resolution {
                detector: compared_detector(base.detector),
                ..base
            })?,
            body: with(Resolution {
                body: compared_body(base.body),
                ..base
            })?,
        })
    }

    /// The bars `[k][c][n]` of the coefficients `base` that `engine` gave at `d0`.
    pub(super) fn at(
        &self,
        engine: &TestMassEngine,
        d0: f64,
        base: &[Rigid<Vec<Complex64>>],
        cancel: &AtomicBool,
    ) -> Result<Vec<Rigid<Vec<f64>>>> {
        let detector = self.detector.coefficients_cancellable(d0, cancel)?;
        let body = self.body.coefficients_cancellable(d0, cancel)?;
        let roundoff = engine.roundoff(d0);
        let angles = engine.resolution().angles;
        Ok((0..base.len())
            .map(|k| {
                std::array::from_fn(|c| {
                    let own = &base[k][c];
                    let nyquist = angles / 2;
                    let tail = |parity: usize| {
                        (nyquist.saturating_sub(TAIL_HARMONICS).max(1)..=nyquist)
                            .filter(|h| h % 2 == parity)
                            .map(|h| own[h].norm())
                            .fold(0.0, f64::max)
                    };
                    let tails = [tail(0), tail(1)];
                    (0..own.len())
                        .map(|n| {
                            if own[n] == Complex64::new(0.0, 0.0)
                                && detector[k][c][n] == own[n]
                                && body[k][c][n] == own[n]
                            {
                                // An exact zero by symmetry stays one at every resolution.
                                return 0.0;
                            }
                            let quadrature = (own[n] - detector[k][c][n]).norm()
                                + (own[n] - body[k][c][n]).norm();
                            quadrature + 2.0 * tails[n % 2] + roundoff[k][c]
                        })
                        .collect()
                })
            })
            .collect())
    }
}
