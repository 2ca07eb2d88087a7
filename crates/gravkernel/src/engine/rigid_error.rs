//! The error bar of a test mass's coefficients (docs/design.md#rigid-test-masses, "error bar").
//!
//! Each coefficient's bound is the sum of four parts:
//! - the test mass's quadrature and the rotors', axis by axis, each from the same coefficient
//!   with that axis of its rule made one and two steps coarser (v, v1, v2): d1 = |v - v1|,
//!   d2 = |v1 - v2|, the observed rate r = d1 / d2, and the base error, about d1 r where
//!   the rule converges geometrically, is bounded by min(d1, SAFETY d1 max(r, 1 / MAX_GAIN));
//! - aliasing: twice the largest same-parity coefficient among the last harmonics below
//!   Nyquist (harmonic n aliases with N - n, of n's parity for even N, and a rotor's spectrum
//!   decays beyond those), of each group of congruent parts times |P_n|, the size of its
//!   copies' phase sum (`rigid_orbits`);
//! - rounding: a few epsilon per level of the summation tree times the sum of the terms'
//!   magnitudes.
//!
//! Without evidence of convergence (r >= 1 / SAFETY) the bound is d1 itself: the change of
//! one step, which bounds the error of a rule converging at least twofold per step.

use super::rigid_engine::{Rigid, TestMassEngine};
use super::rigid_orbits::RotorCoefficients;
use crate::error::Result;
use crate::numerics::quadrature::AxisRule;
use crate::numerics::resolution::{BodyRule, DetectorRule, Resolution};
use num_complex::Complex64;
use std::sync::atomic::AtomicBool;

/// How many times the rate-based estimate d1 r the quadrature part takes.
const SAFETY: f64 = 3.0;

/// The fastest convergence per step the bound believes: Gauss-Legendre's rate can slow
/// down between the orders it is observed at and the base one (a round cylinder's
/// cross-section map gains 1000x from 4 to 6 points, then 12x from 6 to 8), so the
/// observed rate is not trusted beyond this.
const MAX_GAIN: f64 = 16.0;

/// The comparison engines one error bar needs, one and two steps coarser on one axis at a
/// time: each axis of the test mass's rule, then of the rotors' (so that the axes' errors, of
/// either sign, cannot cancel in one difference).
#[derive(Debug)]
pub(super) struct CoefficientBars {
    comparisons: Vec<[TestMassEngine; 2]>,
}

/// The quadrature part from a coefficient `v` and its values one and two steps coarser.
fn quadrature_bound(v: Complex64, v1: Complex64, v2: Complex64) -> f64 {
    let (d1, d2) = ((v - v1).norm(), (v1 - v2).norm());
    let rate = if d2 > 0.0 { d1 / d2 } else { 0.0 };
    d1.min(SAFETY * d1 * rate.max(1.0 / MAX_GAIN))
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

/// The test mass's rule with axis `axis` (0: length, 1: width, 2: height) one step coarser.
fn compared_detector(rule: DetectorRule, axis: usize) -> DetectorRule {
    let mut out = rule;
    match axis {
        0 => out.length = compared_axis(rule.length),
        1 => out.width = compared_axis(rule.width),
        _ => out.height = compared_axis(rule.height),
    }
    out
}

/// The rotors' rule with axis `axis` (0: radial, 1: azimuthal, 2: height) `steps` steps
/// coarser. The azimuthal trapezoid loses the same even number of points per step (16, 12,
/// 8): its error depends on the parity of the count, and a step that changed the parity
/// would make the observed rate meaningless.
fn compared_body(rule: BodyRule, axis: usize, steps: usize) -> BodyRule {
    let mut out = rule;
    for _ in 0..steps {
        match axis {
            0 => out.radial = compared_axis(out.radial),
            1 => {}
            _ => out.height = compared_axis(out.height),
        }
    }
    if axis == 1 {
        let step = (rule.azimuthal / 8 * 2).max(2);
        out.azimuthal = if rule.azimuthal > steps * step {
            rule.azimuthal - steps * step
        } else {
            rule.azimuthal + steps * step
        };
    }
    out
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
        let detector = |axis: usize, steps: usize| {
            let mut rule = base.detector;
            for _ in 0..steps {
                rule = compared_detector(rule, axis);
            }
            with(Resolution {
                detector: rule,
                ..base
            })
        };
        let body = |axis: usize, steps: usize| {
            with(Resolution {
                body: compared_body(base.body, axis, steps),
                ..base
            })
        };
        let mut comparisons = Vec::with_capacity(6);
        for axis in 0..3 {
            comparisons.push([detector(axis, 1)?, detector(axis, 2)?]);
        }
        for axis in 0..3 {
            comparisons.push([body(axis, 1)?, body(axis, 2)?]);
        }
        Ok(Self { comparisons })
    }

    /// Point-pair interactions of the comparison sweeps over `distances` distances.
    pub(super) fn estimated_interactions(&self, distances: usize) -> f64 {
        self.comparisons
            .iter()
            .flatten()
            .map(|e| e.estimated_interactions(distances))
            .sum()
    }

    /// Number of comparison sweeps.
    pub(super) fn len(&self) -> usize {
        2 * self.comparisons.len()
    }

    /// The bars `[k][c][n]` of the coefficients `base` that `engine` gave at `d0`.
    pub(super) fn at(
        &self,
        engine: &TestMassEngine,
        d0: f64,
        base: &[RotorCoefficients],
        cancel: &AtomicBool,
    ) -> Result<Vec<Rigid<Vec<f64>>>> {
        let at = |e: &TestMassEngine| e.coefficients_cancellable(d0, cancel);
        let compared: Vec<[Vec<Rigid<Vec<Complex64>>>; 2]> = self
            .comparisons
            .iter()
            .map(|[one, two]| Ok([at(one)?, at(two)?]))
            .collect::<Result<_>>()?;
        let roundoff = engine.roundoff(d0);
        Ok((0..base.len())
            .map(|k| {
                std::array::from_fn(|c| {
                    let own = &base[k].coefficients[c];
                    let aliasing = &base[k].aliasing[c];
                    (0..own.len())
                        .map(|n| {
                            let zero = Complex64::new(0.0, 0.0);
                            if own[n] == zero
                                && compared
                                    .iter()
                                    .all(|[a, b]| a[k][c][n] == zero && b[k][c][n] == zero)
                            {
                                // An exact zero by symmetry stays one at every resolution.
                                return 0.0;
                            }
                            let quadrature: f64 = compared
                                .iter()
                                .map(|[a, b]| quadrature_bound(own[n], a[k][c][n], b[k][c][n]))
                                .sum();
                            quadrature + aliasing[n] + roundoff[k][c]
                        })
                        .collect()
                })
            })
            .collect())
    }
}
