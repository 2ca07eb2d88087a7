//! The field of a thin rod on a bar's axis: cheap, and blind to the bar's cross-section
//! (docs/design.md#exact-prism-and-thin-rod). Near the rod, the closed form; far from it, the
//! monopole plus the rest of the line mass's multipole series, so that turning the rod does
//! not turn the monopole's rounding into spurious harmonics.

use super::prism::segment;

/// Attraction divided by G of a thin rod of mass `mass` on the x axis from `a` to `b`
/// (a < b) at `p`, kg/m^2: g_x = lambda (1/R_a - 1/R_b), and across the rod
/// lambda (u_b/R_b - u_a/R_a) / rho towards it, both as products of differences
/// ([`segment`](super::prism)) so that neither cancels far from the rod (where the plain
/// differences lose distance / length digits) nor on and near its axis line.
pub fn rod_field_over_g(a: f64, b: f64, mass: f64, p: [f64; 3]) -> [f64; 3] {
    let lambda = mass / (b - a);
    segment(a - p[0], b - p[0], b - a, -p[1], -p[2]).map(|x| lambda * x)
}

/// Truncation error allowed of the far-field series, relative to its first term (the
/// quadrupole's, (h / R)^2 of the monopole): the rounding of the series itself, so that the
/// angle-dependent part is as exact as its own rounding, and the field, monopole included, as
/// exact as the closed form where the series takes over (the field does not jump there).
pub const SERIES_TOLERANCE: f64 = 0.5 * f64::EPSILON;

/// Most terms l >= 1 the far-field series may take; where it would need more, the closed form
/// is used. With 9 terms the series takes over beyond 3.85 rod lengths from the centre
/// ([`SERIES_MAX_RATIO2`]).
pub const SERIES_MAX_TERMS: usize = 9;

/// The largest (h / R)^2 at which [`SERIES_MAX_TERMS`] terms meet [`SERIES_TOLERANCE`]: the
/// root of x^(N+1) = tol x (1 - x) (the truncation bound of [`rod_far_field_over_g`]), found
/// by bisection when compiling.
pub const SERIES_MAX_RATIO2: f64 = {
    let (mut lo, mut hi) = (0.0, 1.0);
    let mut step = 0;
    while step < 80 {
        let mid = 0.5 * (lo + hi);
        let mut power = 1.0;
        let mut l = 0;
        while l < SERIES_MAX_TERMS {
            power *= mid;
            l += 1;
        }
        if power <= SERIES_TOLERANCE * (1.0 - mid) {
            lo = mid;
        } else {
            hi = mid;
        }
        step += 1;
    }
    lo
};

/// For each k = 0 ..= 2 N: [(2k + 1) / (k + 1), k / (k + 1), 1 / (k + 1)], the coefficients of
/// the Legendre recurrence (`legendre_step`) and of the series' weights, so that the series
/// divides only once.
const RECURRENCE: [[f64; 3]; 2 * SERIES_MAX_TERMS + 1] = {
    let mut table = [[0.0; 3]; 2 * SERIES_MAX_TERMS + 1];
    let mut k = 0;
    while k < table.len() {
        let kf = k as f64;
        table[k] = [
            (2.0 * kf + 1.0) / (kf + 1.0),
            kf / (kf + 1.0),
            1.0 / (kf + 1.0),
        ];
        k += 1;
    }
    table
};

/// A rod's far field split as [`rod_far_field_over_g`] computes it, kg/m^2 (attraction / G).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RodFarField {
    /// -m r / R^3: the same at every direction of the rod.
    pub monopole: [f64; 3],
    /// The quadrupole and higher terms, which carry the direction.
    pub rest: [f64; 3],
}

impl RodFarField {
    /// The field, monopole plus the rest.
    pub fn total(&self) -> [f64; 3] {
        [0, 1, 2].map(|q| self.rest[q] + self.monopole[q])
    }
}

/// The far field, as monopole and rest ([`RodFarField`]), of a thin rod of mass `mass` and
/// half-length `half`, centred at the origin along the unit vector `u`, at `r` (any frame,
/// the result in the same frame), kg/m^2; `None` where the series would need more than
/// [`SERIES_MAX_TERMS`] terms.
///
/// The line mass's potential is -G m / R sum_l (h / R)^2l / (2l + 1) P_2l(t), t = u.r / R,
/// and since grad (R^-(k+1) P_k(t)) = R^-(k+2) (P_k'(t) u - P_k+1'(t) r / R),
/// g / G = -m r / R^3 + m / R^2 sum_{l >= 1} (h / R)^2l / (2l + 1) (P_2l' u - P_2l+1' r / R).
/// The first term, the monopole, does not depend on the rod's direction: computed from `r`
/// alone it is the same, to the last bit, at every angle of a turning rod. The sum, the
/// quadrupole and up, carries the angle, and rounds relative to itself. Computed in the bar's
/// frame instead, the whole field would carry the rounding of the turned point, about 1e-16
/// of the monopole, which is (R / h)^2 times the quadrupole (1e-8 of it at 1e4 lengths) and
/// not the same at an angle and half a turn further: a 1 Omega harmonic the symmetric rod
/// cannot have. Every term of the sum is even in `u`, so a rod turned by exactly a half turn gives
/// the same bits.
///
/// Each term's gradient is at most (k + 1) R^-(k+2) (its value on the axis), so the terms
/// after the l-th sum to at most (h/R)^2(l+1) / (1 - (h/R)^2) of the monopole: the series
/// stops there once that is below [`SERIES_TOLERANCE`] times (h/R)^2, the first term's size.
#[inline]
pub fn rod_far_field_over_g(half: f64, mass: f64, u: [f64; 3], r: [f64; 3]) -> Option<RodFarField> {
    let r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    // Also refuses a NaN or infinite r, and r at the centre, and leaves them to the closed form.
    // Inlined, this test is all the near field pays for the far field's existence.
    if half * half <= SERIES_MAX_RATIO2 * r2 {
        Some(rod_far_series(half, mass, u, r))
    } else {
        None
    }
}

/// [`rod_far_field_over_g`] without the test whether it applies (for callers that test
/// `half^2 <= SERIES_MAX_RATIO2 |r|^2` themselves).
pub(crate) fn rod_far_series(half: f64, mass: f64, u: [f64; 3], r: [f64; 3]) -> RodFarField {
    let r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    let inverse_r2 = 1.0 / r2;
    let x2 = half * half * inverse_r2;
    let bound = SERIES_TOLERANCE * x2 * (1.0 - x2);
    let inverse_r = inverse_r2.sqrt();
    let rhat = r.map(|x| x * inverse_r);
    let t = u[0] * rhat[0] + u[1] * rhat[1] + u[2] * rhat[2];
    // P_k and P_k' up to k = 2l + 1 (`legendre_step`); each keeps its parity in t exactly.
    let mut legendre = [1.0, t, 1.0];
    let (mut along_u, mut along_r) = (0.0, 0.0);
    let mut power = 1.0;
    for l in 1..=SERIES_MAX_TERMS {
        legendre_step(2 * l - 1, t, &mut legendre);
        let dp_even = legendre[2];
        legendre_step(2 * l, t, &mut legendre);
        power *= x2;
        let weight = power * RECURRENCE[2 * l][2];
        along_u += weight * dp_even;
        along_r += weight * legendre[2];
        if power * x2 <= bound {
            break;
        }
    }
    let scale = mass * inverse_r2;
    RodFarField {
        monopole: rhat.map(|x| -scale * x),
        rest: [0, 1, 2].map(|q| scale * (along_u * u[q] - along_r * rhat[q])),
    }
}

/// From [P_k-1, P_k, P_k'] at `t` to [P_k, P_k+1, P_k+1'], by
/// P_k+1 = ((2k + 1) t P_k - k P_k-1) / (k + 1) and P_k+1' = (k + 1) P_k + t P_k'.
fn legendre_step(k: usize, t: f64, legendre: &mut [f64; 3]) {
    let [p_prev, p, dp] = *legendre;
    let [a, b, _] = RECURRENCE[k];
    *legendre = [p, a * t * p - b * p_prev, (k as f64 + 1.0) * p + t * dp];
}
