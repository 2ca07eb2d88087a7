//! e^(-x) for x >= 0: the scalar function of the portable paths and the constants of the
//! vector exponentials in `x86_yukawa` (docs/design.md#yukawa-interaction).
//!
//! Scalar ([`exp_neg`], the factor of the field sums and of [`super::YukawaLaw::factor`]):
//! range reduction -x = n ln 2 - u with n = round(-x / ln 2) and |u| <= ln 2 / 2 (Cody and
//! Waite: ln 2 in two parts, the first with trailing zeros so that n ln2_hi is exact), e^(-u)
//! from the degree-11 minimax polynomial [`EXP_NEG_MINIMAX`] and the scaling by 2^n built in
//! the exponent bits. It needs no fused multiply-add, which the portable path's baseline
//! x86-64 build lacks.
//!
//! The Yukawa loops reduce in base 2 instead, e^(-x) = 2^(-y/N) with y = x N / ln 2: N = 16
//! on AVX-512 (a 16-entry table of 2^(j/16), [`EXP2_NEG_SIXTEENTHS`]), N = 1 on AVX2 and
//! the portable loop ([`exp2_neg`], [`EXP2_NEG`]). n = round(y) comes from the shifter and
//! s = y - n is exact (Sterbenz), so the reduction is three additions: no multiplication and
//! no two-part constant. The loops take y = r N / (lambda ln 2) as a product of r's factors
//! with the constant folded into 1/lambda, rounded as x = r / lambda itself would be: either
//! way e^(-r/lambda) carries the relative error x (a few 1e-16) of its rounded argument.
//!
//! Measured against `f64::exp(-x)` on 4e6 points of 0 <= x <= [`EXP_UNDERFLOW`], y taken to
//! about 2^-100 from x (test `exp_max_ulp_error_over_the_whole_range`), in units of the
//! spacing of doubles at the value: [`exp_neg`] within 1 ulp, AVX2 within 1 ulp, AVX-512
//! within 2 ulp (the table's rounding, the polynomial's last step and the scaling each add up
//! to half an ulp); [`exp2_neg`] is within 1 ulp of `f64::exp2(-y)` (unit test). Beyond
//! [`EXP_UNDERFLOW`] e^(-x) < 3.3e-308 would be subnormal: every path returns exactly 0
//! there (so also from [`EXP_ZERO`] on), for x = inf and for NaN, so a far pair adds nothing
//! and never a NaN.

/// Largest x for which [`exp_neg`] and the vector exponentials return a normal number; above
/// it, exactly 0.
pub const EXP_UNDERFLOW: f64 = 708.0;

/// From this x on every path returns exactly 0 (e^(-746) is below half the smallest
/// subnormal).
pub const EXP_ZERO: f64 = 746.0;

/// 1.5 2^52: adding it rounds a double below 2^51 in size to an integer held in the low bits
/// of the sum's mantissa.
pub(super) const SHIFTER: f64 = 6_755_399_441_055_744.0;

/// ln 2 to 32 significant bits, 0.693147180369123816490 (fdlibm's ln2_hi: n ln2_hi is exact
/// for |n| < 2^20).
const LN2_HI: f64 = f64::from_bits(0x3FE6_2E42_FEE0_0000);
/// ln 2 - LN2_HI, 1.90821492927058770002e-10 (fdlibm's ln2_lo).
const LN2_LO: f64 = f64::from_bits(0x3DEA_39EF_3579_3C76);

/// log2(e) - `LOG2_E` (mpmath at 50 digits): with it the vector exponentials' own entry
/// points take y = x log2(e) to about 2^-100 (the Yukawa loops need not, see the module docs).
pub(super) const LOG2_E_LO: f64 = 2.035_527_374_093_103_3e-17;

// The polynomials below are minimax in relative error (scripts/exp_minimax.py, whose output
// they are: Remez exchange in mpmath at 60 digits on the interval widened by 1e-6), their
// coefficients rounded to doubles; the rounded polynomial's relative error, measured on 20001
// points, is quoted with each. Highest degree first, for Horner's scheme.

/// e^(-u), |u| <= ln 2 / 2, degree 11: relative error 2.3e-17 (0.2 ulp).
pub(super) const EXP_NEG_MINIMAX: [f64; 12] = [
    -2.499_430_390_721_266_2e-8,
    2.763_229_344_775_596e-7,
    -2.755_762_253_475_153e-6,
    2.480_148_652_097_213_2e-5,
    -1.984_126_943_267_383_3e-4,
    1.388_888_895_122_441_2e-3,
    -8.333_333_333_559_274e-3,
    4.166_666_666_649_277e-2,
    -0.166_666_666_666_661_7,
    0.500_000_000_000_001_8,
    -1.0,
    1.0,
];

/// 2^(-s), |s| <= 1/2, degree 11 (the AVX2 exponential): relative error 3.4e-17 (0.3 ulp).
pub(super) const EXP2_NEG: [f64; 12] = [
    -4.435_280_771_132_784_7e-10,
    7.074_105_669_330_91e-9,
    -1.017_819_803_476_130_8e-7,
    1.321_543_308_935_200_5e-6,
    -1.525_273_348_995_665_1e-5,
    1.540_353_046_251_508_3e-4,
    -1.333_355_814_678_995_5e-3,
    9.618_129_107_588_335e-3,
    -5.550_410_866_481_992_5e-2,
    0.240_226_506_959_101_55,
    // The minimax value rounds to ln 2 itself.
    -std::f64::consts::LN_2,
    1.0,
];

/// 2^(-s/16), |s| <= 1/2, degree 6 (the AVX-512 exponential): relative error 7.8e-18
/// (0.07 ulp). A degree-5 polynomial would be 4.5e-15 (40 ulp).
pub(super) const EXP2_NEG_SIXTEENTHS: [f64; 7] = [
    9.181_084_956_983_258e-12,
    -1.271_612_053_710_940_4e-9,
    1.467_610_033_133_291_7e-7,
    -1.355_080_777_639_024_7e-5,
    9.383_847_928_089_782e-4,
    -4.332_169_878_499_668e-2,
    1.0,
];

/// 2^(-y) for y >= 0 with the reduction and polynomial of the AVX2 exponential, in plain
/// arithmetic (no FMA): t = [`SHIFTER`] - y holds -round(y), s = y - round(y) is exact, and
/// 2^(-round(y)) is built in the exponent bits; 0 for y > [`EXP_UNDERFLOW`] log2(e) and NaN.
/// The portable Yukawa loop's exponential, y = r log2(e) / lambda.
#[inline(always)]
pub(super) fn exp2_neg(y: f64) -> f64 {
    let near = y <= EXP_UNDERFLOW * std::f64::consts::LOG2_E;
    let t = SHIFTER - y;
    let s = y + (t - SHIFTER);
    let mut p = EXP2_NEG[0];
    for c in &EXP2_NEG[1..] {
        p = p * s + c;
    }
    // -round(y) in [-1022, 0] (where near) shifted into the exponent field of 1.0.
    let scale = f64::from_bits((t.to_bits() << 52).wrapping_add(1.0f64.to_bits()));
    // A mask rather than a select, which compiles to a branch that keeps the loop scalar.
    f64::from_bits((p * scale).to_bits() & 0u64.wrapping_sub(u64::from(near)))
}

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
    let mut p = EXP_NEG_MINIMAX[0];
    for c in &EXP_NEG_MINIMAX[1..] {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exp2_neg_is_within_1_ulp_of_the_standard_library_and_0_past_the_underflow() {
        let top = EXP_UNDERFLOW * std::f64::consts::LOG2_E;
        let count = 1_000_000;
        for k in 0..=count {
            let y = top * k as f64 / count as f64;
            let (got, want) = (exp2_neg(y), (-y).exp2());
            let spacing = f64::from_bits(want.to_bits() + 1) - want;
            assert!(
                (got - want).abs() <= spacing,
                "y = {y}: {got:e} vs {want:e}"
            );
        }
        for y in [top * (1.0 + 1e-15), 1030.0, 1e5, f64::INFINITY, f64::NAN] {
            assert_eq!(exp2_neg(y), 0.0, "y = {y}");
        }
    }
}
