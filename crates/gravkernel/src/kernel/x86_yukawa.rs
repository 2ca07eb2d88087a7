//! The x86-64 SIMD paths of the Yukawa sum (AVX-512F and AVX2 + FMA), with e^(-x) computed on
//! the vector lanes by the algorithm of `exp` (range reduction, degree-13 Taylor series, 2^n
//! from the exponent bits; docs/design.md#yukawa-interaction).
//!
//! With `x86`, the only modules of gravkernel allowed `unsafe` code: the `#[target_feature]`
//! functions and the unaligned vector loads and stores they make.
#![allow(unsafe_code)]

use super::exp::{EXP_NEG_TAYLOR, EXP_UNDERFLOW, EXP_ZERO, LN2_HI, LN2_LO, SHIFTER};
use super::packed::{reduce_lanes, PackedNodes, Sources, LANES};
use super::yukawa::YukawaLaw;
use std::arch::x86_64::*;

/// The AVX-512F Yukawa sum, or `None` when this CPU lacks AVX-512F.
pub(super) fn avx512_yukawa(nodes: &PackedNodes, src: &Sources<'_>, law: YukawaLaw) -> Option<f64> {
    if std::arch::is_x86_feature_detected!("avx512f") {
        // SAFETY: the CPU supports AVX-512F (checked just above).
        Some(unsafe { modal_sum_yukawa_avx512(nodes, src, law) })
    } else {
        None
    }
}

/// The AVX2 + FMA Yukawa sum, or `None` when this CPU lacks either.
pub(super) fn avx2_yukawa(nodes: &PackedNodes, src: &Sources<'_>, law: YukawaLaw) -> Option<f64> {
    if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
        // SAFETY: the CPU supports AVX2 and FMA (checked just above).
        Some(unsafe { modal_sum_yukawa_avx2(nodes, src, law) })
    } else {
        None
    }
}

/// e^(-x) on 4 lanes, x >= 0; 0 where x > [`EXP_UNDERFLOW`] or x is NaN.
#[inline]
#[target_feature(enable = "avx2,fma")]
fn exp_neg_avx2(x: __m256d) -> __m256d {
    let far = _mm256_cmp_pd::<_CMP_NLE_UQ>(x, _mm256_set1_pd(EXP_UNDERFLOW));
    // min returns its second operand for a NaN x: the far branch, masked below.
    let clamped = _mm256_min_pd(x, _mm256_set1_pd(EXP_UNDERFLOW));
    let shifter = _mm256_set1_pd(SHIFTER);
    let t = _mm256_fnmadd_pd(clamped, _mm256_set1_pd(std::f64::consts::LOG2_E), shifter);
    let n = _mm256_sub_pd(t, shifter);
    let u = _mm256_fmadd_pd(n, _mm256_set1_pd(LN2_HI), clamped);
    let u = _mm256_fmadd_pd(n, _mm256_set1_pd(LN2_LO), u);
    let mut p = _mm256_set1_pd(EXP_NEG_TAYLOR[0]);
    for c in &EXP_NEG_TAYLOR[1..] {
        p = _mm256_fmadd_pd(p, u, _mm256_set1_pd(*c));
    }
    // The low bits of t hold n (two's complement); n + 1023 in [2, 1023] shifted into the
    // exponent field is 2^n.
    let bits = _mm256_add_epi64(_mm256_castpd_si256(t), _mm256_set1_epi64x(1023));
    let scale = _mm256_castsi256_pd(_mm256_slli_epi64::<52>(bits));
    _mm256_andnot_pd(far, _mm256_mul_pd(p, scale))
}

/// e^(-x) on 8 lanes, x >= 0, with fewer vector operations than [`exp_neg_avx2`] (the loop
/// is bound by them): n = round(-16 x / ln 2) = 16 k + j, u = x + n ln 2 / 16 (|u| <= ln 2 /
/// 32), e^(-x) = 2^k 2^(j/16) e^(-u) with 2^(j/16) from a 16-entry table in two registers
/// (`vpermt2pd`, indexed by the low bits of the shifted sum), e^(-u) by its Taylor series to
/// degree 7 (the first omitted term, u^8 / 8! < 1.3e-18, is far below half an ulp) and 2^k by
/// `vscalefpd`, which underflows gracefully; the clamp to [`EXP_ZERO`] guards the far lanes
/// (and a NaN, which min replaces by its second operand).
#[inline]
#[target_feature(enable = "avx512f")]
fn exp_neg_avx512(x: __m512d) -> __m512d {
    let clamped = _mm512_min_pd(x, _mm512_set1_pd(EXP_ZERO));
    let shifter = _mm512_set1_pd(SHIFTER);
    let sixteen_log2_e = _mm512_set1_pd(16.0 * std::f64::consts::LOG2_E);
    let t = _mm512_fnmadd_pd(clamped, sixteen_log2_e, shifter);
    let n = _mm512_sub_pd(t, shifter);
    // ln2_hi / 16 keeps ln2_hi's trailing zeros: n ln2_hi / 16 is exact for |n| < 2^15.
    let u = _mm512_fmadd_pd(n, _mm512_set1_pd(LN2_HI / 16.0), clamped);
    let u = _mm512_fmadd_pd(n, _mm512_set1_pd(LN2_LO / 16.0), u);
    let degree = EXP_NEG_TAYLOR.len() - 8;
    let mut p = _mm512_set1_pd(EXP_NEG_TAYLOR[degree]);
    for c in &EXP_NEG_TAYLOR[degree + 1..] {
        p = _mm512_fmadd_pd(p, u, _mm512_set1_pd(*c));
    }
    // SAFETY: both arrays hold 8 f64.
    let (low, high) = unsafe {
        (
            _mm512_loadu_pd(TWO_TO_J_SIXTEENTHS.as_ptr()),
            _mm512_loadu_pd(TWO_TO_J_SIXTEENTHS.as_ptr().add(8)),
        )
    };
    let fraction = _mm512_permutex2var_pd(low, _mm512_castpd_si512(t), high);
    // floor(n / 16) = k for n = 16 k + j, 0 <= j < 16.
    let k = _mm512_mul_pd(n, _mm512_set1_pd(1.0 / 16.0));
    _mm512_scalef_pd(_mm512_mul_pd(p, fraction), k)
}

/// 2^(j/16), j = 0..16, correctly rounded (the exponential's table on the AVX-512 path).
static TWO_TO_J_SIXTEENTHS: [f64; 16] = [
    1.0,
    1.044_273_782_427_413_8,
    1.090_507_732_665_257_7,
    1.138_788_634_756_691_6,
    1.189_207_115_002_721,
    1.241_857_812_073_484,
    1.296_839_554_651_009_6,
    1.354_255_546_936_892_7,
    std::f64::consts::SQRT_2,
    1.476_826_145_939_499_3,
    1.542_210_825_407_940_7,
    1.610_490_331_949_254_3,
    1.681_792_830_507_429,
    1.756_252_160_373_299_5,
    1.834_008_086_409_342_4,
    1.915_206_561_397_147_4,
];

/// e^(-x) on 4 lanes through the AVX2 path, for the tests of the vector exponential.
pub(super) fn exp_neg_lanes_avx2(x: [f64; 4]) -> Option<[f64; 4]> {
    if !(std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma"))
    {
        return None;
    }
    let mut out = [0.0; 4];
    // SAFETY: the CPU supports AVX2 and FMA (checked above); both arrays hold 4 f64.
    unsafe {
        let v = exp_neg_avx2(_mm256_loadu_pd(x.as_ptr()));
        _mm256_storeu_pd(out.as_mut_ptr(), v);
    }
    Some(out)
}

/// e^(-x) on 8 lanes through the AVX-512F path, for the tests of the vector exponential.
pub(super) fn exp_neg_lanes_avx512(x: [f64; 8]) -> Option<[f64; 8]> {
    if !std::arch::is_x86_feature_detected!("avx512f") {
        return None;
    }
    let mut out = [0.0; 8];
    // SAFETY: the CPU supports AVX-512F (checked above); both arrays hold 8 f64.
    unsafe {
        let v = exp_neg_avx512(_mm512_loadu_pd(x.as_ptr()));
        _mm512_storeu_pd(out.as_mut_ptr(), v);
    }
    Some(out)
}

/// AVX-512F Yukawa path: the Newton loop's refined r^-3 (see `x86`), r = r^2 r^2 r^-3, and
/// the factor newton + alpha (1 + x) e^(-x), x = r / lambda.
#[target_feature(enable = "avx512f")]
unsafe fn modal_sum_yukawa_avx512(nodes: &PackedNodes, src: &Sources<'_>, law: YukawaLaw) -> f64 {
    let mut total = 0.0;
    let one = _mm512_set1_pd(1.0);
    let inverse_range = _mm512_set1_pd(law.inverse_range);
    for c in 0..nodes.chunks() {
        let o = c * LANES;
        // SAFETY: o + LANES <= padded length of every node array.
        let (nx, ny, nz, px, py, pz) = unsafe {
            (
                _mm512_loadu_pd(nodes.x.as_ptr().add(o)),
                _mm512_loadu_pd(nodes.y.as_ptr().add(o)),
                _mm512_loadu_pd(nodes.z.as_ptr().add(o)),
                _mm512_loadu_pd(nodes.px.as_ptr().add(o)),
                _mm512_loadu_pd(nodes.py.as_ptr().add(o)),
                _mm512_loadu_pd(nodes.pz.as_ptr().add(o)),
            )
        };
        let mut acc = _mm512_setzero_pd();
        for e in 0..src.m.len() {
            let dx = _mm512_sub_pd(_mm512_set1_pd(src.x[e]), nx);
            let dy = _mm512_sub_pd(_mm512_set1_pd(src.y[e]), ny);
            let dz = _mm512_sub_pd(_mm512_set1_pd(src.z[e]), nz);
            let r2 = _mm512_fmadd_pd(dz, dz, _mm512_fmadd_pd(dy, dy, _mm512_mul_pd(dx, dx)));
            // m = 1: (1 y0) y0^2 is y0^3 bit for bit.
            let inv_r3 = super::x86::scaled_inv_r3_avx512(r2, one);
            let x = _mm512_mul_pd(_mm512_mul_pd(_mm512_mul_pd(r2, r2), inv_r3), inverse_range);
            let decay = exp_neg_avx512(x);
            let yukawa = _mm512_fmadd_pd(x, decay, decay);
            // m (newton + alpha yukawa) with the per-source products made once, in scalars.
            let (m_newton, m_alpha) = (src.m[e] * law.newton, src.m[e] * law.alpha);
            let factor = _mm512_fmadd_pd(_mm512_set1_pd(m_alpha), yukawa, _mm512_set1_pd(m_newton));
            let s = _mm512_mul_pd(inv_r3, factor);
            let dot = _mm512_fmadd_pd(pz, dz, _mm512_fmadd_pd(py, dy, _mm512_mul_pd(px, dx)));
            acc = _mm512_fmadd_pd(s, dot, acc);
        }
        let mut lanes = [0.0f64; LANES];
        // SAFETY: `lanes` holds exactly 8 f64.
        unsafe { _mm512_storeu_pd(lanes.as_mut_ptr(), acc) };
        total += reduce_lanes(lanes);
    }
    total
}

/// AVX2 + FMA Yukawa path: one 8-node block as two 4-lane halves, exact sqrt and division.
#[target_feature(enable = "avx2,fma")]
unsafe fn modal_sum_yukawa_avx2(nodes: &PackedNodes, src: &Sources<'_>, law: YukawaLaw) -> f64 {
    let mut total = 0.0;
    let one = _mm256_set1_pd(1.0);
    let newton = _mm256_set1_pd(law.newton);
    let alpha = _mm256_set1_pd(law.alpha);
    let inverse_range = _mm256_set1_pd(law.inverse_range);
    for c in 0..nodes.chunks() {
        let o = c * LANES;
        let load = |v: &[f64], k: usize| {
            // SAFETY: o + k + 4 <= padded length (k is 0 or 4).
            unsafe { _mm256_loadu_pd(v.as_ptr().add(o + k)) }
        };
        let (nx0, ny0, nz0) = (load(&nodes.x, 0), load(&nodes.y, 0), load(&nodes.z, 0));
        let (nx1, ny1, nz1) = (load(&nodes.x, 4), load(&nodes.y, 4), load(&nodes.z, 4));
        let (px0, py0, pz0) = (load(&nodes.px, 0), load(&nodes.py, 0), load(&nodes.pz, 0));
        let (px1, py1, pz1) = (load(&nodes.px, 4), load(&nodes.py, 4), load(&nodes.pz, 4));
        let mut acc0 = _mm256_setzero_pd();
        let mut acc1 = _mm256_setzero_pd();
        for e in 0..src.m.len() {
            let ex = _mm256_set1_pd(src.x[e]);
            let ey = _mm256_set1_pd(src.y[e]);
            let ez = _mm256_set1_pd(src.z[e]);
            let m = _mm256_set1_pd(src.m[e]);
            let term = |nx, ny, nz, px, py, pz| {
                let dx = _mm256_sub_pd(ex, nx);
                let dy = _mm256_sub_pd(ey, ny);
                let dz = _mm256_sub_pd(ez, nz);
                let r2 = _mm256_fmadd_pd(dz, dz, _mm256_fmadd_pd(dy, dy, _mm256_mul_pd(dx, dx)));
                let r = _mm256_sqrt_pd(r2);
                let inv_r3 = _mm256_div_pd(one, _mm256_mul_pd(r2, r));
                let x = _mm256_mul_pd(r, inverse_range);
                let decay = exp_neg_avx2(x);
                let yukawa = _mm256_fmadd_pd(x, decay, decay);
                let factor = _mm256_fmadd_pd(alpha, yukawa, newton);
                let dot = _mm256_fmadd_pd(pz, dz, _mm256_fmadd_pd(py, dy, _mm256_mul_pd(px, dx)));
                (_mm256_mul_pd(_mm256_mul_pd(m, inv_r3), factor), dot)
            };
            let (s0, d0) = term(nx0, ny0, nz0, px0, py0, pz0);
            let (s1, d1) = term(nx1, ny1, nz1, px1, py1, pz1);
            acc0 = _mm256_fmadd_pd(s0, d0, acc0);
            acc1 = _mm256_fmadd_pd(s1, d1, acc1);
        }
        let mut lanes = [0.0f64; LANES];
        // SAFETY: `lanes` holds exactly 8 f64.
        unsafe {
            _mm256_storeu_pd(lanes.as_mut_ptr(), acc0);
            _mm256_storeu_pd(lanes.as_mut_ptr().add(4), acc1);
        }
        total += reduce_lanes(lanes);
    }
    total
}
