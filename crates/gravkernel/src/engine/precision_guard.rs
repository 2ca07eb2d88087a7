//! The precision guard the error bar drives (docs/design.md, "Error model"): which value, if
//! any, is refused as round-off noise, and which one is worst against the warning threshold.
//! The callers word the refusal and the warning; the decision is here, once for Rust and
//! Python.

/// Relative error bar of |Gamma| above which a result is warned about; at or above 1 it is
/// noise.
pub const RELATIVE_WARNING: f64 = 1e-3;

/// A result at or below its error bar is refused as noise only where the round-off is also at
/// least this fraction of the rotors' harmonic content (the far field, where every harmonic
/// drowns): a harmonic that symmetry makes zero is then reported as zero within its bar.
pub const NOISE_CONTENT: f64 = 1e-3;

/// One value of a sweep the guard points at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Flagged {
    /// Its index in the row-major (configuration, harmonic, distance) grid.
    pub index: usize,
    /// Its error bar over |Gamma|.
    pub relative: f64,
    /// True when round-off is most of the bar (at least half), else discretisation.
    pub roundoff_dominated: bool,
}

/// What the guard decided for a whole sweep.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Verdict {
    /// The worst value that is round-off noise (bar at least |Gamma|, mostly round-off, and
    /// round-off at least [`NOISE_CONTENT`] of the harmonic content): refuse it unless forced.
    pub noise: Option<Flagged>,
    /// The value with the largest relative bar, when that is above [`RELATIVE_WARNING`].
    pub warning: Option<Flagged>,
}

/// The guard over `gamma_abs`, `error`, `roundoff` and `content`, all row-major over the same
/// grid. Values without a bound (an infinite bar) are left out: they have their own warning.
/// Ties go to the first index.
pub fn precision_verdict(
    gamma_abs: &[f64],
    error: &[f64],
    roundoff: &[f64],
    content: &[f64],
) -> Verdict {
    let flagged = |i: usize| {
        let e = error[i];
        // No bound, no error, or no number (NaN): not judged here, as before.
        let relative = if e.is_infinite() || e.is_nan() || e <= 0.0 {
            0.0
        } else {
            e / gamma_abs[i]
        };
        Flagged {
            index: i,
            relative,
            roundoff_dominated: roundoff[i] >= 0.5 * e,
        }
    };
    let (mut noise, mut worst): (Option<Flagged>, Option<Flagged>) = (None, None);
    for i in 0..error.len() {
        let f = flagged(i);
        let is_noise =
            f.relative >= 1.0 && f.roundoff_dominated && roundoff[i] >= NOISE_CONTENT * content[i];
        if is_noise && noise.is_none_or(|n| f.relative > n.relative) {
            noise = Some(f);
        }
        if worst.is_none_or(|w| f.relative > w.relative) {
            worst = Some(f);
        }
    }
    Verdict {
        noise,
        warning: worst.filter(|w| w.relative > RELATIVE_WARNING),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn noise_is_refused_and_the_worst_value_warned_about() {
        // 0: converged; 1: discretisation at 1e-2; 2: round-off noise; 3: no bound.
        let gamma = [1.0, 1.0, 1e-20, 1.0];
        let error = [1e-9, 1e-2, 1e-19, f64::INFINITY];
        let roundoff = [1e-12, 1e-6, 1e-19, 1e-12];
        let content = [1.0, 1.0, 1e-17, 1.0];
        let v = precision_verdict(&gamma, &error, &roundoff, &content);
        assert_eq!(v.noise.map(|f| f.index), Some(2));
        let w = v.warning.unwrap();
        assert_eq!(w.index, 2);
        assert!(w.roundoff_dominated);
        // Without the noise, the discretisation warning.
        let v = precision_verdict(&gamma[..2], &error[..2], &roundoff[..2], &content[..2]);
        assert_eq!(v.noise, None);
        let w = v.warning.unwrap();
        assert_eq!((w.index, w.roundoff_dominated), (1, false));
        assert!((w.relative - 1e-2).abs() < 1e-18);
        // A harmonic zero by symmetry (round-off far below the content) is not refused.
        let v = precision_verdict(&[1e-20], &[1e-19], &[1e-19], &[1.0]);
        assert_eq!(v.noise, None);
        assert!(v.warning.is_some());
        // A NaN bar is not judged (and does not hide the others' warning).
        let v = precision_verdict(&[1.0, 1.0], &[f64::NAN, 0.5], &[0.0, 0.0], &[1.0, 1.0]);
        assert_eq!(v.warning.map(|w| w.index), Some(1));
        // All converged: nothing.
        assert_eq!(
            precision_verdict(&[1.0], &[1e-9], &[1e-12], &[1.0]),
            Verdict::default()
        );
    }
}
