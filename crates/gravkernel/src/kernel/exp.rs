//! e^(-x) for x >= 0 in plain arithmetic, the algorithm the SIMD paths run lane by lane
//! (docs/design.md#yukawa-interaction).
//!
//! Range reduction y = -x = n ln 2 + t with n = round(y / ln 2) and |t| <= ln 2 / 2 (Cody and
//! Waite: ln 2 in two parts, the first with trailing zeros so that n ln2_hi is exact), then
//! e^t from its Taylor series to degree 13 (the first omitted term, t^14 / 14! < 5e-18, is far
//! below half an ulp of e^t >= 0.7) and the scaling by 2^n built from the exponent bits. The
//! result is within a few ulp of `f64::exp(-x)` for 0 <= x <= [`EXP_UNDERFLOW`]; beyond it
//! (where e^(-x) < 3.3e-308 would be subnormal) it is exactly 0, as it is for x = inf, so a
//! far pair adds nothing and never a NaN.

/// Largest x for which [`exp_neg`] returns a normal number; above it, 0.
pub const EXP_UNDERFLOW: f64 = 708.0;

/// ln 2 to 32 significant bits, 0.693147180369123816490 (fdlibm's ln2_hi: n ln2_hi is exact
/// for |n| < 2^20).
pub(super) const LN2_HI: f64 = f64::from_bits(0x3FE6_2E42_FEE0_0000);
/// ln 2 - LN2_HI, 1.90821492927058770002e-10 (fdlibm's ln2_lo).
pub(super) const LN2_LO: f64 = f64::from_bits(0x3DEA_39EF_3579_3C76);

/// Taylor coefficients 1/k! of e^t, highest degree first (for Horner's scheme).
pub(super) const EXP_TAYLOR: [f64; 14] = [
    1.0 / 6_227_020_800.0,
    1.0 / 479_001_600.0,
    1.0 / 39_916_800.0,
    1.0 / 3_628_800.0,
    1.0 / 362_880.0,
    1.0 / 40_320.0,
    1.0 / 5_040.0,
    1.0 / 720.0,
    1.0 / 120.0,
    1.0 / 24.0,
    1.0 / 6.0,
    0.5,
    1.0,
    1.0,
];

/// e^(-x) for x >= 0 (module docs); 0 for x > [`EXP_UNDERFLOW`] and for x = inf.
#[inline(always)]
pub fn exp_neg(x: f64) -> f64 {
    if x.is_nan() || x > EXP_UNDERFLOW {
        // NaN cannot come from a finite geometry; treating it as far keeps the sum finite
        // where the Newton term already is.
        return 0.0;
    }
    let y = -x;
    let n = (y * std::f64::consts::LOG2_E).round();
    let t = (y - n * LN2_HI) - n * LN2_LO;
    let mut p = EXP_TAYLOR[0];
    for c in &EXP_TAYLOR[1..] {
        p = p * t + c;
    }
    // n is in [-1022, 0] here: 2^n is a normal number.
    let scale = f64::from_bits(((n as i64 + 1023) as u64) << 52);
    p * scale
}
