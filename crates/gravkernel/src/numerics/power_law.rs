//! The power-law fit y = gamma x^-a of |Gamma| over d0 (paper Eq. 2, Table 2).
//!
//! The paper fits on the linear scale (MATLAB's `power1`). gamma is linear for fixed a, so the
//! least-squares problem is one-dimensional in a (variable projection, Golub & Pereyra 1973):
//! for each a the best gamma is sum(y u) / sum(u^2) with u = x^-a, and the exponent is the root
//! of the residual's derivative, found by Brent's method from the log-log slope. Without an
//! optimiser this reaches the same minimum as `scipy.optimize.curve_fit` on the same model
//! (`python_tests/test_fits.py` checks the exponents to 1e-9), and it costs microseconds.

use crate::error::{Error, Result};

/// Which least-squares problem [`fit_power_law`] solves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FitMethod {
    /// Least squares on the linear scale, as the paper's Table 2.
    Nonlinear,
    /// Ordinary least squares of ln y on ln x, which weights the far distances more.
    LogLog,
}

/// The fitted law y = `gamma` x^-`exponent`, with R^2 on the linear scale.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PowerLawFit {
    /// The amplitude, in the units of y times those of x to the power `exponent`.
    pub gamma: f64,
    /// The exponent a.
    pub exponent: f64,
    /// 1 - SS_res / SS_tot on the linear scale (1 when every y is equal).
    pub r2: f64,
}

/// Fits y = gamma x^-a to the samples (`x`, `y`).
///
/// # Errors
/// [`Error::Invalid`] for fewer than three different x or slices of different lengths,
/// [`Error::OutOfRange`] for an x or y that is not finite and positive, and
/// [`Error::NonFinite`] when the fit does not converge or gamma is beyond the range of f64.
///
/// ```
/// use gravkernel::numerics::power_law::{fit_power_law, FitMethod};
///
/// let x = [0.3, 0.4, 0.5, 0.6];
/// let y: Vec<f64> = x.iter().map(|d: &f64| 0.04 * d.powf(-4.35)).collect();
/// let fit = fit_power_law(&x, &y, FitMethod::Nonlinear)?;
/// assert!((fit.exponent - 4.35).abs() < 1e-12 && (fit.gamma / 0.04 - 1.0).abs() < 1e-12);
/// # Ok::<(), gravkernel::Error>(())
/// ```
pub fn fit_power_law(x: &[f64], y: &[f64], method: FitMethod) -> Result<PowerLawFit> {
    check(x, y)?;
    let log_x: Vec<f64> = x.iter().map(|v| v.ln()).collect();
    let log_y: Vec<f64> = y.iter().map(|v| v.ln()).collect();
    let (slope, intercept) = line_fit(&log_x, &log_y);
    let (gamma, exponent) = match method {
        FitMethod::Nonlinear => variable_projection(x, y, -slope)?,
        FitMethod::LogLog => (amplitude(intercept)?, -slope),
    };
    let n = y.len() as f64;
    let mean = y.iter().sum::<f64>() / n;
    let ss_res: f64 = x
        .iter()
        .zip(y)
        .map(|(xi, yi)| (yi - gamma * xi.powf(-exponent)).powi(2))
        .sum();
    let ss_tot: f64 = y.iter().map(|yi| (yi - mean).powi(2)).sum();
    let r2 = if ss_tot > 0.0 {
        1.0 - ss_res / ss_tot
    } else {
        1.0
    };
    Ok(PowerLawFit {
        gamma,
        exponent,
        r2,
    })
}

fn check(x: &[f64], y: &[f64]) -> Result<()> {
    if x.len() != y.len() {
        return Err(Error::Invalid {
            field: "power-law fit".into(),
            reason: format!("{} distances but {} values", x.len(), y.len()),
        });
    }
    if let Some(&bad) = x.iter().find(|v| !(v.is_finite() && **v > 0.0)) {
        return Err(crate::error::out_of_range("d0", bad, "finite and > 0 m"));
    }
    if let Some(&bad) = y.iter().find(|v| !(v.is_finite() && **v > 0.0)) {
        return Err(crate::error::out_of_range(
            "values",
            bad,
            "finite and > 0 for a power-law fit",
        ));
    }
    let mut sorted = x.to_vec();
    sorted.sort_by(f64::total_cmp);
    sorted.dedup();
    if sorted.len() < 3 {
        return Err(Error::Invalid {
            field: "d0".into(),
            reason: "a power-law fit needs at least 3 different distances".into(),
        });
    }
    Ok(())
}

/// (slope, intercept) of the least-squares line through (`t`, `v`), from centred sums.
fn line_fit(t: &[f64], v: &[f64]) -> (f64, f64) {
    let n = t.len() as f64;
    let mt = t.iter().sum::<f64>() / n;
    let mv = v.iter().sum::<f64>() / n;
    let stv: f64 = t.iter().zip(v).map(|(a, b)| (a - mt) * (b - mv)).sum();
    let stt: f64 = t.iter().map(|a| (a - mt) * (a - mt)).sum();
    let slope = stv / stt;
    (slope, mv - slope * mt)
}

/// exp(`log_gamma`), or an error where no normal f64 holds it.
fn amplitude(log_gamma: f64) -> Result<f64> {
    let (lo, hi) = (f64::MIN_POSITIVE.ln(), f64::MAX.ln());
    if !(lo < log_gamma && log_gamma < hi) {
        return Err(Error::NonFinite(format!(
            "the power law's amplitude gamma = exp({log_gamma:.4}) is beyond the floating-point \
             range: express d0 in another unit"
        )));
    }
    Ok(log_gamma.exp())
}

/// Minus d/da of the variable-projection residual, up to a positive factor.
///
/// The residual left for fixed a is S(a) = sum(y^2) - sum(y u)^2 / sum(u^2), u = x^-a. Its
/// derivative vanishes where the mean of ln x weighted by u^2 equals the mean weighted by y u,
/// so this is the difference of the two means: > 0 below the best exponent, < 0 above it, and
/// (unlike S itself) solvable to machine precision. The weights are formed in log space,
/// shifted by their maximum, so that no power over- or underflows.
fn stationarity(a: f64, log_x: &[f64], log_y: &[f64]) -> f64 {
    let weighted_mean = |log_w: &dyn Fn(usize) -> f64| {
        let top = (0..log_x.len())
            .map(log_w)
            .fold(f64::NEG_INFINITY, f64::max);
        let (mut sum_w, mut sum_wx) = (0.0, 0.0);
        for (i, lx) in log_x.iter().enumerate() {
            let w = (log_w(i) - top).exp();
            sum_w += w;
            sum_wx += w * lx;
        }
        sum_wx / sum_w
    };
    weighted_mean(&|i| -2.0 * a * log_x[i]) - weighted_mean(&|i| log_y[i] - a * log_x[i])
}

/// (gamma, a) of the least-squares fit on the linear scale, from the log-log exponent `start`:
/// the root of [`stationarity`] is bracketed by stepping out from `start` and then solved by
/// Brent's method.
fn variable_projection(x: &[f64], y: &[f64], start: f64) -> Result<(f64, f64)> {
    // Distances relative to their geometric centre: ln x is O(1) and centred, so the root is
    // well scaled. (sqrt of each: min * max overflows past 1e154.)
    let (min, max) = x.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), v| {
        (lo.min(*v), hi.max(*v))
    });
    let scale = min.sqrt() * max.sqrt();
    let log_x: Vec<f64> = x.iter().map(|v| (v / scale).ln()).collect();
    let log_y: Vec<f64> = y.iter().map(|v| v.ln()).collect();
    let f = |a: f64| stationarity(a, &log_x, &log_y);

    let (mut lo, mut hi) = (start, start);
    let (mut f_lo, mut f_hi) = (f(start), f(start));
    let mut step = 0.1 * start.abs().max(1.0);
    let mut bracketed = false;
    for _ in 0..64 {
        if (f_lo > 0.0 && 0.0 > f_hi) || f_lo == 0.0 || f_hi == 0.0 {
            bracketed = true;
            break;
        }
        if f_hi >= 0.0 {
            // The root lies above.
            (lo, f_lo) = (hi, f_hi);
            hi += step;
            f_hi = f(hi);
        } else {
            (hi, f_hi) = (lo, f_lo);
            lo -= step;
            f_lo = f(lo);
        }
        step *= 2.0;
    }
    if !bracketed {
        return Err(Error::NonFinite(
            "the data have no least-squares power law: the fit did not converge".into(),
        ));
    }
    let exponent = brent_root(f, lo, hi, f_lo, f_hi);
    // gamma in the scaled distances t = x / scale (x^-a = scale^-a t^-a), kept in logarithms:
    // scale^a alone overflows for d0 far from 1 m and a large a.
    let (mut yu, mut uu) = (0.0, 0.0);
    for (lx, yi) in log_x.iter().zip(y) {
        let u = (-exponent * lx).exp();
        yu += yi * u;
        uu += u * u;
    }
    let ratio = yu / uu;
    if !(ratio.is_finite() && ratio > 0.0) {
        return Err(Error::NonFinite(
            "the power law's amplitude is beyond the floating-point range: express d0 in another \
             unit"
                .into(),
        ));
    }
    Ok((amplitude(ratio.ln() + exponent * scale.ln())?, exponent))
}

/// Root of `f` in the bracket [a, b] (f(a) f(b) <= 0) by Brent's method (inverse quadratic
/// interpolation, secant and bisection; Brent 1973, ch. 4), to machine precision.
fn brent_root(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64, mut fa: f64, mut fb: f64) -> f64 {
    if fa == 0.0 {
        return a;
    }
    if fb == 0.0 {
        return b;
    }
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    for _ in 0..200 {
        if fb * fc > 0.0 {
            (c, fc) = (a, fa);
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            (a, b, c) = (b, c, b);
            (fa, fb, fc) = (fb, fc, fb);
        }
        let tol = 2.0 * f64::EPSILON * b.abs();
        let m = 0.5 * (c - b);
        if m.abs() <= tol || fb == 0.0 {
            return b;
        }
        if e.abs() >= tol && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q) = if a == c {
                // Secant.
                (2.0 * m * s, 1.0 - s)
            } else {
                // Inverse quadratic interpolation.
                let (qa, r) = (fa / fc, fb / fc);
                (
                    s * (2.0 * m * qa * (qa - r) - (b - a) * (r - 1.0)),
                    (qa - 1.0) * (r - 1.0) * (s - 1.0),
                )
            };
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        (a, fa) = (b, fb);
        b += if d.abs() > tol {
            d
        } else if m > 0.0 {
            tol
        } else {
            -tol
        };
        fb = f(b);
    }
    b
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    const D0: [f64; 7] = [0.30, 0.35, 0.40, 0.45, 0.50, 0.55, 0.60];

    #[test]
    fn an_exact_power_law_is_recovered_by_both_methods() {
        for method in [FitMethod::Nonlinear, FitMethod::LogLog] {
            let y: Vec<f64> = D0.iter().map(|d| 0.04 * d.powf(-4.35)).collect();
            let fit = fit_power_law(&D0, &y, method).unwrap();
            assert!((fit.exponent - 4.35).abs() < 1e-12, "{method:?}: {fit:?}");
            assert!(
                (fit.gamma / 0.04 - 1.0).abs() < 1e-12,
                "{method:?}: {fit:?}"
            );
            assert!((fit.r2 - 1.0).abs() < 1e-14);
        }
    }

    #[test]
    fn the_nonlinear_fit_minimises_the_linear_residual() {
        // Noisy data: the nonlinear fit's residual is no larger than at nearby (gamma, a), and
        // below the log-log solution's.
        let y: Vec<f64> = D0
            .iter()
            .enumerate()
            .map(|(i, d)| 0.04 * d.powf(-4.35) * (1.0 + 0.03 * if i % 2 == 0 { 1.0 } else { -1.0 }))
            .collect();
        let residual = |g: f64, a: f64| -> f64 {
            D0.iter()
                .zip(&y)
                .map(|(d, v)| (v - g * d.powf(-a)).powi(2))
                .sum()
        };
        let nl = fit_power_law(&D0, &y, FitMethod::Nonlinear).unwrap();
        let ll = fit_power_law(&D0, &y, FitMethod::LogLog).unwrap();
        let best = residual(nl.gamma, nl.exponent);
        assert!(best < residual(ll.gamma, ll.exponent));
        for (dg, da) in [(1e-6, 0.0), (-1e-6, 0.0), (0.0, 1e-6), (0.0, -1e-6)] {
            assert!(best <= residual(nl.gamma * (1.0 + dg), nl.exponent + da));
        }
    }

    #[test]
    fn bad_samples_are_refused() {
        let y = [3.0, 2.0, 1.0];
        assert!(matches!(
            fit_power_law(&[0.3, 0.4], &y, FitMethod::Nonlinear),
            Err(Error::Invalid { .. })
        ));
        assert!(matches!(
            fit_power_law(&[0.3, 0.3, 0.4], &y, FitMethod::Nonlinear),
            Err(Error::Invalid { .. })
        ));
        assert!(matches!(
            fit_power_law(&[0.3, -0.4, 0.5], &y, FitMethod::Nonlinear),
            Err(Error::OutOfRange { .. })
        ));
        assert!(matches!(
            fit_power_law(&[0.3, 0.4, 0.5], &[1.0, f64::NAN, 1.0], FitMethod::LogLog),
            Err(Error::OutOfRange { .. })
        ));
        assert!(matches!(
            fit_power_law(&[0.3, 0.4, 0.5], &[1.0, 0.0, 1.0], FitMethod::LogLog),
            Err(Error::OutOfRange { .. })
        ));
        // y = (x / 1e4)^-80 near x = 1e4: gamma = 1e320 is beyond f64 for both methods.
        let x = [1.0e4, 1.1e4, 1.2e4, 1.3e4];
        let y: Vec<f64> = x.iter().map(|d: &f64| (d / 1e4).powi(-80)).collect();
        for method in [FitMethod::Nonlinear, FitMethod::LogLog] {
            let err = fit_power_law(&x, &y, method).unwrap_err();
            assert!(
                matches!(err, Error::NonFinite(_))
                    && err.to_string().contains("beyond the floating-point range"),
                "{err}"
            );
        }
    }

    proptest! {
        #[test]
        fn exact_laws_over_wide_ranges(a in -8.0f64..12.0, log_g in -30.0f64..30.0, log_x0 in -6.0f64..6.0) {
            let x: Vec<f64> = (0..9).map(|i| (log_x0 + 0.1 * f64::from(i)).exp()).collect();
            let y: Vec<f64> = x.iter().map(|d| (log_g - a * d.ln()).exp()).collect();
            let fit = fit_power_law(&x, &y, FitMethod::Nonlinear).unwrap();
            prop_assert!((fit.exponent - a).abs() < 1e-9 * a.abs().max(1.0), "{fit:?}");
            prop_assert!((fit.gamma.ln() - log_g).abs() < 1e-7 * log_g.abs().max(1.0), "{fit:?}");
        }
    }
}
