//! How far a rotor's Fourier series may be off between its samples, judged from the decay of
//! its own harmonic tail (docs/design.md#the-rotorseries-interpolation-bound).

use num_complex::Complex64;

/// Safety factor on the extrapolated tail. The worst angle can see every missing harmonic and
/// its alias in phase (the bound above is then reached), the decay fitted on the top
/// harmonics may be a little optimistic where the true decay slows, and the harmonics near
/// N/2 already hold some of their aliases. 4 covered every case of the paper's setup from
/// 0.2552 m to 0.5 m at N >= 64 where the spectrum beyond N/2 has no bump the kept harmonics
/// cannot see (docs/design.md#the-rotorseries-interpolation-bound).
const SAFETY: f64 = 4.0;

/// Blocks the top half of the harmonics is cut into; the decay is fitted between the last two.
const BLOCKS: usize = 4;

/// A tail whose largest harmonic is below this fraction of the peak is the samples' own
/// rounding (a flat floor, not a decay): the series is then converged to rounding.
const ROUNDING_FLOOR: f64 = 1e-12;

/// The interpolation error a [`crate::RotorSeries`] carries: bounds on |F - S| and
/// |dF/dphi - dS/dphi| between the samples, where S is the series and F the force it was
/// sampled from, each as a fraction of the series' own peak.
///
/// `value` is relative to P = sum_n w_n |c_n| (the most |S| can reach, and its peak when the
/// harmonics come into phase, as a bar's do facing the detector); `derivative` is relative to
/// D = sum_n w_n n |c_n|, the same for dS/dphi. Infinite when the harmonics do not decay over
/// the top half of the series (too few samples to see the force's shape).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InterpolationError {
    /// Bound on the error of [`crate::RotorSeries::eval`], a fraction of P.
    pub value: f64,
    /// Bound on the error of the slope of [`crate::RotorSeries::eval_with_derivative`], a
    /// fraction of D.
    pub derivative: f64,
}

impl InterpolationError {
    /// The larger of the two bounds.
    pub fn worst(&self) -> f64 {
        self.value.max(self.derivative)
    }

    /// Whether both bounds are at most `tolerance` (a fraction of their peaks).
    pub fn within(&self, tolerance: f64) -> bool {
        self.worst() <= tolerance
    }

    /// The estimate for coefficients c_0 ..= c_{N/2} of `samples` = N samples (the layout of
    /// [`crate::RotorSeries::coefficients`]).
    ///
    /// A trigonometric interpolant of N samples misses every harmonic |k| > N/2 and folds each
    /// onto a kept one, so between the samples |F - S| <= 2 sum_{|k| > N/2} |c_k| = 4 sum_{k >
    /// N/2} |c_k| (F real), and the slope's error <= 4 sum_{k > N/2} k |c_k|. Those harmonics
    /// are unknown; they are extrapolated from the decay of the kept ones. The top half
    /// [h/2, h] (h = N/2) is cut into four blocks and the envelope E of |c_k| is each block's
    /// largest (blocks, not single harmonics, so that the zero odd harmonics of a
    /// half-turn-symmetric rotor or a dip of the spectrum do not fake a decay). The decay per
    /// harmonic is q = (E_4 / E_3)^(1 / (k_4 - k_3)) between the maxima of the last two
    /// blocks, and the tail |c_k| ~ E_4 q^(k - k_4) is summed in closed form, times
    /// `SAFETY`. Harmonics that stop decaying there give an infinite bound; a top block at
    /// the rounding floor bounds the error by its own noise.
    pub fn of(coefficients: &[Complex64], samples: usize) -> Self {
        let h = coefficients.len().saturating_sub(1);
        let magnitude: Vec<f64> = coefficients.iter().map(|c| c.norm()).collect();
        let nyquist = samples.is_multiple_of(2).then_some(h);
        let weight = |n: usize| {
            if n == 0 || Some(n) == nyquist {
                1.0
            } else {
                2.0
            }
        };
        let peak: f64 = magnitude
            .iter()
            .enumerate()
            .map(|(n, m)| weight(n) * m)
            .sum();
        let slope_peak: f64 = magnitude
            .iter()
            .enumerate()
            .map(|(n, m)| weight(n) * n as f64 * m)
            .sum();
        if slope_peak == 0.0 {
            // A constant (or zero) series: it is the force exactly if the force is constant,
            // and no sample count shows otherwise.
            return Self {
                value: 0.0,
                derivative: 0.0,
            };
        }
        let unresolved = Self {
            value: f64::INFINITY,
            derivative: f64::INFINITY,
        };
        if h < 2 * BLOCKS {
            return unresolved;
        }
        // Four blocks of at least two harmonics each (a symmetric rotor's odd ones are zero).
        let lo = h.div_ceil(2).min(h + 1 - 2 * BLOCKS);
        let edge = |i: usize| lo + (i * (h + 1 - lo)) / BLOCKS;
        let largest = |block: usize| {
            (edge(block)..edge(block + 1))
                .map(|k| (k, magnitude[k]))
                .fold(
                    (0, 0.0),
                    |best, (k, m)| if m > best.1 { (k, m) } else { best },
                )
        };
        let (k1, e1) = largest(BLOCKS - 2);
        let (k2, e2) = largest(BLOCKS - 1);
        let mid = edge(BLOCKS - 1);
        // An even N's Nyquist harmonic has lost its sine part, so the tail starts there.
        let first = (if nyquist.is_some() { h } else { h + 1 }) as f64;
        let (tail, weighted_tail) = if e2 <= ROUNDING_FLOOR * peak {
            // At the rounding floor: no decay to extrapolate, and what the top block holds
            // is the samples' noise, which the series passes through.
            let noise: f64 = magnitude[mid..].iter().sum();
            (noise, first * noise)
        } else if e1 == 0.0 || e2 >= e1 {
            return unresolved;
        } else {
            let q = (e2 / e1).powf(1.0 / (k2 - k1) as f64);
            // sum_{k >= first} E_2 q^(k - k_2) and sum_{k >= first} k E_2 q^(k - k_2).
            let start = e2 * q.powf(first - k2 as f64);
            let sum = start / (1.0 - q);
            (
                sum,
                start * (first / (1.0 - q) + q / ((1.0 - q) * (1.0 - q))),
            )
        };
        Self {
            value: SAFETY * 4.0 * tail / peak,
            derivative: SAFETY * 4.0 * weighted_tail / slope_peak,
        }
    }
}
