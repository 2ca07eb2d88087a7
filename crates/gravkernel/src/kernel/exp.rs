//! e^(-x) for x >= 0 in plain arithmetic, the algorithm the SIMD paths run lane by lane
//! (docs/design.md#yukawa-interaction).
//!
//! Range reduction -x = n ln 2 - u with n = round(-x / ln 2) and |u| <= ln 2 / 2 (Cody and
//! Waite: ln 2 in two parts, the first with trailing zeros so that n ln2_hi is exact), then
//! e^(-u) from its Taylor series to degree 13 (the first omitted term, u^14 / 14! < 5e-18, is
//! far below half an ulp of e^(-u) >= 0.7) and the scaling by 2^n. The result is within 3 ulp
//! of `f64::exp(-x)` for 0 <= x <= [`EXP_UNDERFLOW`]. Beyond it e^(-x) < 3.3e-308 would be
//! subnormal: this function returns exactly 0 there, the AVX-512 path (whose `vscalefpd`
//! scales without building the exponent) the subnormal or 0, and every path exactly 0 from
//! [`EXP_ZERO`] on, for x = inf and for NaN, so a far pair adds nothing and never a NaN.

/// Largest x for which [`exp_neg`] returns a normal number; above it, 0 (the SIMD paths
/// may return the subnormal e^(-x) up to [`EXP_ZERO`]).
pub const EXP_UNDERFLOW: f64 = 708.0;

/// From this x on every path returns exactly 0.
pub const EXP_ZERO: f64 = 746.0;

/// 1.5 2^52: adding it rounds a double below 2^51 in size to an integer held in the low bits
/// of the sum's mantissa.
pub(super) const SHIFTER: f64 = 6_755_399_441_055_744.0;

/// ln 2 to 32 significant bits, 0.693147180369123816490 (fdlibm's ln2_hi: n ln2_hi is exact
/// for |n| < 2^20).
pub(super) const LN2_HI: f64 = f64::from_bits(0x3FE6_2E42_FEE0_0000);
/// ln 2 - LN2_HI, 1.90821492927058770002e-10 (fdlibm's ln2_lo).
pub(super) const LN2_LO: f64 = f64::from_bits(0x3DEA_39EF_3579_3C76);

/// Taylor coefficients (-1)^k / k! of e^(-u), highest degree first (for Horner's scheme): the
/// reduced argument is u = x + n ln 2 and e^(-x) = 2^n e^(-u), so no negation is needed.
pub(super) const EXP_NEG_TAYLOR: [f64; 14] = [
    -1.0 / 6_227_020_800.0,
    1.0 / 479_001_600.0,
    -1.0 / 39_916_800.0,
    1.0 / 3_628_800.0,
    -1.0 / 362_880.0,
    1.0 / 40_320.0,
    -1.0 / 5_040.0,
    1.0 / 720.0,
    -1.0 / 120.0,
    1.0 / 24.0,
    -1.0 / 6.0,
    0.5,
    -1.0,
    1.0,
];

/// e^(-x) for x >= 0 (module docs); 0 for x > [`EXP_UNDERFLOW`], x = inf and NaN. Written
/// without branches (a select at the end) so that the portable loop vectorises.
#[inline(always)]
pub fn exp_neg(x: f64) -> f64 {
    // NaN cannot come from a finite geometry; treating it as far keeps the sum finite
    // where the Newton term already is.
    let far = x.is_nan() || x > EXP_UNDERFLOW;
    let clamped = x.min(EXP_UNDERFLOW);
    // t holds n = round(-x / ln 2) in its low mantissa bits; n is in [-1021, 0].
    let t = SHIFTER - clamped * std::f64::consts::LOG2_E;
    let n = t - SHIFTER;
    let u = (clamped + n * LN2_HI) + n * LN2_LO;
    let mut p = EXP_NEG_TAYLOR[0];
    for c in &EXP_NEG_TAYLOR[1..] {
        p = p * u + c;
    }
    // n + 1023 in [2, 1023] in the exponent field is 2^n, a normal number.
    let scale = f64::from_bits(t.to_bits().wrapping_add(1023) << 52);
    if far {
        0.0
    } else {
        p * scale
    }
}
