//! A rotor's modal force as a Fourier series over its angle: every harmonic up to N/2 of the N
//! angle samples, so that the series interpolates the samples exactly (docs/design.md#harmonics: c_n = (1/N) sum_j F_j e^{-i n phi_j}).

use super::series_error::InterpolationError;
use crate::error::{Error, Result};
use num_complex::Complex64;
use std::f64::consts::TAU;
use std::sync::Arc;

/// One rotor's modal force F(phi) (N) as the trigonometric interpolant of its N angle samples:
/// F(phi) = c_0 + sum_{0 < n < N/2} 2 Re(c_n e^{i n phi}) + w Re(c_{N/2} e^{i N/2 phi}), with
/// w = 1 for even N (the Nyquist term is shared between +N/2 and -N/2, so it counts once) and
/// w = 2 for odd N.
///
/// `phi` is the absolute angle of [`crate::Engine::modal_forces`]: radians, counter-clockwise
/// from +x, phi = pi/2 pointing at the detector, the rotor's phase offset added inside. Cheap to
/// clone (the coefficients are shared) and `Send + Sync`.
///
/// **Accuracy between the samples.** The series equals the force at the N sample angles; in
/// between it misses the harmonics above N/2 (they alias onto the ones kept). For the paper's
/// bars at d0 = 0.3 m that is about 1e-5 of the peak at mid-sample angles with the default 64
/// angles, and it falls geometrically with N: 256 angles give about 1e-12; near contact it
/// falls far more slowly. Each series carries a bound on that error, for values and slopes,
/// estimated from the decay of its own top harmonics ([`RotorSeries::interpolation_error`],
/// docs/design.md#the-rotorseries-interpolation-bound);
/// [`crate::Engine::rotor_series_within`] doubles N until the bound meets a tolerance, and
/// [`crate::Engine::modal_forces`] evaluates the force directly at any angle.
#[derive(Debug, Clone, PartialEq)]
pub struct RotorSeries {
    /// c_n over the absolute angle, n = 0 ..= N/2.
    coefficients: Arc<[Complex64]>,
    /// The weighted coefficients the evaluation sums: w_n c_n, w_0 = 1.
    weighted: Arc<[Complex64]>,
    /// Number of angle samples the series came from.
    samples: usize,
    /// The rotor's phase offset, rad.
    phase_offset: f64,
    /// The bound on the error between the samples (from `coefficients`).
    error: InterpolationError,
}

impl RotorSeries {
    /// The series of `own[n]`, the coefficients over the rotor's own angle (as
    /// [`crate::Engine::bar_coefficients`] gives them) from `samples` angle samples, for a
    /// rotor with `phase_offset` (rad). The absolute-angle coefficients are
    /// c_n = own_n e^{i n offset}, since F(phi) = F_own(phi + offset).
    ///
    /// Refuses a sample count outside 2 ..= [`crate::limits::MAX_ANGLES`], a coefficient count
    /// other than N/2 + 1, and a non-finite coefficient or offset ([`Error::OutOfRange`] or
    /// [`Error::Invalid`], naming the field). Any finite offset is allowed: it is reduced
    /// modulo a turn before it multiplies the harmonic number.
    pub fn new(own: &[Complex64], samples: usize, phase_offset: f64) -> Result<Self> {
        crate::error::check_count("samples", samples, 2, crate::limits::MAX_ANGLES)?;
        if own.len() != samples / 2 + 1 {
            return Err(Error::Invalid {
                field: "coefficients".into(),
                reason: format!(
                    "{} harmonic(s) given: N = {samples} angle samples give N/2 + 1 = {}",
                    own.len(),
                    samples / 2 + 1
                ),
            });
        }
        if let Some(c) = own.iter().find(|c| !c.is_finite()) {
            return Err(Error::Invalid {
                field: "coefficients".into(),
                reason: format!("{c} is not finite: every coefficient must be"),
            });
        }
        crate::error::check_finite("phase_offset", phase_offset, "rad")?;
        // n * offset overflows to infinity for a huge offset (and the phasor turns NaN), and
        // loses the phase long before: reduce the offset modulo a turn first. `%` (fmod) is
        // exact and leaves an offset within a turn, of either sign, bit for bit as it was,
        // so every earlier series is unchanged (rem_euclid would round a negative one).
        let turned = phase_offset % TAU;
        let coefficients: Arc<[Complex64]> = own
            .iter()
            .enumerate()
            .map(|(n, c)| c * Complex64::from_polar(1.0, n as f64 * turned))
            .collect();
        let nyquist = samples.is_multiple_of(2).then_some(samples / 2);
        let weighted = coefficients
            .iter()
            .enumerate()
            .map(|(n, c)| {
                if n == 0 || Some(n) == nyquist {
                    *c
                } else {
                    2.0 * c
                }
            })
            .collect();
        let error = InterpolationError::of(&coefficients, samples);
        Ok(Self {
            coefficients,
            weighted,
            samples,
            phase_offset,
            error,
        })
    }

    /// Number of angle samples N the series interpolates.
    pub fn samples(&self) -> usize {
        self.samples
    }

    /// Highest harmonic held, N/2 (rounded down).
    pub fn max_harmonic(&self) -> usize {
        self.coefficients.len() - 1
    }

    /// The rotor's phase offset, rad.
    pub fn phase_offset(&self) -> f64 {
        self.phase_offset
    }

    /// Coefficient c_n (N) of harmonic `n` over the absolute angle, `None` above N/2; the
    /// amplitude of harmonic n >= 1 below N/2 is 2 |c_n|.
    pub fn harmonic(&self, n: usize) -> Option<Complex64> {
        self.coefficients.get(n).copied()
    }

    /// The bound on the series' error between its samples, for [`RotorSeries::eval`] (a
    /// fraction of the peak sum_n w_n |c_n|) and for the slope of
    /// [`RotorSeries::eval_with_derivative`] (a fraction of sum_n w_n n |c_n|): see
    /// [`InterpolationError`].
    pub fn interpolation_error(&self) -> InterpolationError {
        self.error
    }

    /// The peak P = sum_n w_n |c_n| (N) the value bound is relative to: the most |F| of the
    /// series can reach.
    pub fn peak(&self) -> f64 {
        self.weighted.iter().map(|a| a.norm()).sum()
    }

    /// The peak D = sum_n w_n n |c_n| (N/rad) the slope bound is relative to.
    pub fn slope_peak(&self) -> f64 {
        self.weighted
            .iter()
            .enumerate()
            .map(|(n, a)| n as f64 * a.norm())
            .sum()
    }

    /// Whether both bounds of [`RotorSeries::interpolation_error`] are at most `tolerance`.
    pub fn meets_tolerance(&self, tolerance: f64) -> bool {
        self.error.within(tolerance)
    }

    /// All coefficients c_0 ..= c_{N/2} over the absolute angle.
    pub fn coefficients(&self) -> &[Complex64] {
        &self.coefficients
    }

    /// F(phi), N.
    pub fn eval(&self, phi: f64) -> f64 {
        self.eval_with_derivative(phi).0
    }

    /// (F(phi), dF/dphi), N and N/rad. The powers e^{i n phi} come from one `sin_cos` and a
    /// recurrence z_{n+1} = z_n e^{i phi}: about 8 flops per harmonic and no further
    /// trigonometric calls. Its rounding grows by about one ulp per step, so at N/2 = 32
    /// harmonics it stays below 1e-14 of the peak.
    pub fn eval_with_derivative(&self, phi: f64) -> (f64, f64) {
        let (s, c) = phi.sin_cos();
        let step = Complex64::new(c, s);
        let mut z = Complex64::new(1.0, 0.0);
        let (mut value, mut slope) = (0.0, 0.0);
        for (n, a) in self.weighted.iter().enumerate() {
            // Re(a z) and d/dphi Re(a z) = Re(i n a z) = -n Im(a z).
            let re = a.re * z.re - a.im * z.im;
            let im = a.re * z.im + a.im * z.re;
            value += re;
            slope -= n as f64 * im;
            z *= step;
        }
        (value, slope)
    }
}
