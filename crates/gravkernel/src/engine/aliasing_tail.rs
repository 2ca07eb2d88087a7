//! The angular aliasing part of the error bar (docs/design.md, "Error model"): the harmonics
//! N - n and N + n that harmonic n of N samples also holds, extrapolated from the tail of the
//! resolved ones.

use super::error_bar::ALIASING_SAFETY;

/// |c_{N-n}| + |c_{N+n}| of one rotor, extrapolated from the tail of its harmonics `mags`
/// (n = 0 ..= N/2, h = N/2) of the aliases' own parity: an odd harmonic of an even N aliases
/// with odd ones only, which are small for a nearly half-turn-symmetric rotor (an eccentric
/// bar) whose even tail is not. Three envelopes e_1, e_2, e_3, each the larger of two
/// harmonics of that parity, at k_1 = k - 1, k_1 - 4, k_1 - 8 below the last one k <= h - 1.
/// Fewer harmonics than that (N < 26): [`aliasing_short`].
///
/// Where the decay is steady or steepening (e_1/e_2 <= e_2/e_3: the geometric regime of a
/// rotor well clear of the detector, |c_k| ~ q^k), |c_k| ~ e_1 q^(k - k_1) with
/// q = (e_1/e_2)^(1/4). Where it is slowing (near contact, where |c_k| ~ k^-p e^(-k g/a) is
/// still in its algebraic part), the geometric law would underestimate the tail: there
/// |c_k| ~ e_1 (k_1/k)^p with the local log-log slope p of e_1 against e_2, which lies above
/// every geometric law through the same two points (ln x <= x - 1).
pub(super) fn aliasing(mags: &[f64], n: usize, angles: usize) -> f64 {
    let h = angles / 2;
    let parity = (angles + n) % 2;
    let last = if (h - 1) % 2 == parity { h - 1 } else { h - 2 };
    if h < 13 || last < 11 {
        return aliasing_short(mags, n, angles);
    }
    let pair = |k: usize| mags[k].max(mags[k - 2]);
    let (e1, e2, e3) = (pair(last), pair(last - 4), pair(last - 8));
    let k1 = last as f64 - 1.0;
    tail_of(e1, e2, e3, k1, 4.0, n, angles)
}

/// The tail |c_{N-n}| + |c_{N+n}| from envelopes `e1`, `e2`, `e3` at `k1`, `k1 - step`,
/// `k1 - 2 step`, times [`ALIASING_SAFETY`]: geometric where the decay is steady or
/// steepening, algebraic where it slows (see [`aliasing`]).
fn tail_of(e1: f64, e2: f64, e3: f64, k1: f64, step: f64, n: usize, angles: usize) -> f64 {
    if e1 <= 0.0 {
        return 0.0;
    }
    let images = [angles as f64 - n as f64, angles as f64 + n as f64];
    let ratio = |a: f64, b: f64| if b > 0.0 { (a / b).min(1.0) } else { 1.0 };
    let (r12, r23) = (ratio(e1, e2), ratio(e2, e3));
    let tail: f64 = if r12 <= r23 {
        let q = r12.powf(1.0 / step);
        images.iter().map(|&k| e1 * q.powf(k - k1)).sum()
    } else {
        let p = (1.0 / r12).ln() / (k1 / (k1 - step)).ln();
        images.iter().map(|&k| e1 * (k1 / k).powf(p)).sum()
    };
    if tail.is_finite() {
        ALIASING_SAFETY * tail
    } else {
        2.0 * ALIASING_SAFETY * e1
    }
}

/// [`aliasing`] of a short turn (h = N/2 < 13): envelopes of both parities together, pairs
/// h - 1, h - 2; h - 3, h - 4; h - 5, h - 6 (a half-turn-symmetric rotor has even harmonics
/// only); and below h = 7 the largest harmonic bounds the tail.
fn aliasing_short(mags: &[f64], n: usize, angles: usize) -> f64 {
    let h = angles / 2;
    if h < 7 {
        let tail = mags.iter().skip(1).fold(0.0f64, |a, &b| a.max(b));
        return 2.0 * ALIASING_SAFETY * tail;
    }
    let pair = |k: usize| mags[k].max(mags[k - 1]);
    tail_of(
        pair(h - 1),
        pair(h - 3),
        pair(h - 5),
        h as f64 - 1.5,
        2.0,
        n,
        angles,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_aliasing_tail_is_extrapolated_from_the_last_harmonics() {
        // |c_n| = 2^-n over 64 angles (h = 32): a steady decay, so the geometric law. Harmonic
        // n = 2 aliases with 62 and 66 (even): the envelope's top is |c_28| (the larger of
        // 30 and 28) at k_1 = 29, q = 1/2 per harmonic.
        let mags: Vec<f64> = (0..=32).map(|n| 0.5f64.powi(n)).collect();
        let want = ALIASING_SAFETY
            * 0.5f64.powi(28)
            * (0.5f64.powf(62.0 - 29.0) + 0.5f64.powf(66.0 - 29.0));
        assert!((aliasing(&mags, 2, 64) - want).abs() < 1e-12 * want);
        // |c_n| = n^-3: the decay slows, so the algebraic law with the local slope, which lies
        // above the geometric one through the same two envelope points ...
        let mags: Vec<f64> = (0..=32).map(|n| (n.max(1) as f64).powi(-3)).collect();
        let algebraic = aliasing(&mags, 2, 64);
        let (e1, e2) = (mags[28], mags[24]);
        let q = (e1 / e2).powf(0.25);
        let geometric = ALIASING_SAFETY * e1 * (q.powf(62.0 - 29.0) + q.powf(66.0 - 29.0));
        assert!(algebraic > geometric, "{algebraic:e} <= {geometric:e}");
        // ... and covers the true images |c_62| + |c_66| of the n^-3 law.
        assert!(algebraic >= 62f64.powi(-3) + 66f64.powi(-3));
        // An eccentric bar: odd harmonics 1e-6 of the even ones. Its odd harmonics alias with
        // odd ones only, and their bound follows the odd tail.
        let mags: Vec<f64> = (0..=32)
            .map(|n| 0.8f64.powi(n) * if n % 2 == 1 { 1e-6 } else { 1.0 })
            .collect();
        assert!(aliasing(&mags, 1, 64) < 1e-5 * aliasing(&mags, 2, 64));
        // A short turn (16 angles, h = 8): both parities together, as pairs.
        let mags: Vec<f64> = (0..=8).map(|n| 0.5f64.powi(n)).collect();
        let want = ALIASING_SAFETY * 0.5f64.powi(6) * (0.5f64.powf(7.5) + 0.5f64.powf(11.5));
        assert!((aliasing(&mags, 2, 16) - want).abs() < 1e-15 * want);
        // Too few harmonics for a tail: the largest n >= 1 bounds it.
        assert_eq!(
            aliasing(&[5.0, 1.0, 3.0, 2.0], 1, 6),
            2.0 * ALIASING_SAFETY * 3.0
        );
        // A flat spectrum and none at all.
        assert_eq!(aliasing(&[1.0; 33], 2, 64), ALIASING_SAFETY * 2.0);
        assert_eq!(aliasing(&[0.0; 33], 2, 64), 0.0);
    }
}
