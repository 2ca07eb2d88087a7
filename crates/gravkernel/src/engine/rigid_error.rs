//! The error bar of a test mass's coefficients (docs/design.md#rigid-test-masses, "error bar").
//!
//! Each coefficient's bound is the sum of four parts:
//! - the test mass's quadrature and the rotors' quadrature, each from the same coefficient
//!   at its rule made one and two steps coarser (values v, v1, v2): with d1 = |v - v1| and
//!   d2 = |v1 - v2|, the observed rate is r = d1 / d2, and the base error, about d1 r where
//!   the rule converges geometrically, is bounded by min(d1, SAFETY d1 r);
//! - aliasing: twice the largest same-parity coefficient among the last harmonics below
//!   Nyquist (harmonic n aliases with N - n, of n's parity for even N, and a rotor's spectrum
//!   decays beyond those);
//! - rounding: a few epsilon per level of the summation tree times the sum of the terms'
//!   magnitudes.
//!
//! Without evidence of convergence (r >= 1 / SAFETY) the bound is d1 itself: the change of
//! one step, which bounds the error of a rule converging at least twofold per step.

use super::rigid_engine::{Rigid, TestMassEngine};
use crate::error::Result;
use crate::numerics::quadrature::AxisRule;
use crate::numerics::resolution::{BodyRule, DetectorRule, Resolution};
use num_complex::Complex64;
use std::sync::atomic::AtomicBool;

/// Harmonics below Nyquist whose size sets the aliasing part.
const TAIL_HARMONICS: usize = 4;

/// How many times the rate-based estimate d1 r the quadrature part takes.
const SAFETY: f64 = 3.0;

/// The comparison engines one error bar needs: the test mass's rule, then the rotors', one
/// and two steps coarser.
#[derive(Debug)]
pub(super) struct CoefficientBars {
    detector: [TestMassEngine; 2],
    body: [TestMassEngine; 2],
}

/// The quadrature part from a coefficient `v` and its values one and two steps coarser.
fn quadrature_bound(v: Complex64, v1: Complex64, v2: Complex64) -> f64 {
    let (d1, d2) = ((v - v1).norm(), (v1 - v2).norm());
    if d2 > 0.0 {
        d1.min(SAFETY * d1 * d1 / d2)
    } else {
        d1
    }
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
        let detector = |steps: usize| {
            let mut rule = base.detector;
            for _ in 0..steps {
                rule = compared_detector(rule);
            }
            with(Resolution {
                detector: rule,
                ..base
            })
        };
        let body = |steps: usize| {
            let mut rule = base.body;
            for _ in 0..steps {
                rule = compared_body(rule);
            }
            with(Resolution { body: rule, ..base })
        };
        Ok(Self {
            detector: [detector(1)?, detector(2)?],
            body: [body(1)?, body(2)?],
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
        let at = |e: &TestMassEngine| e.coefficients_cancellable(d0, cancel);
        let (detector, detector2) = (at(&self.detector[0])?, at(&self.detector[1])?);
        let (body, body2) = (at(&self.body[0])?, at(&self.body[1])?);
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
                            let quadrature =
                                quadrature_bound(own[n], detector[k][c][n], detector2[k][c][n])
                                    + quadrature_bound(own[n], body[k][c][n], body2[k][c][n]);
                            quadrature + 2.0 * tails[n % 2] + roundoff[k][c]
                        })
                        .collect()
                })
            })
            .collect())
    }
}
