//! The x86-64 SIMD paths of the Yukawa sum (AVX-512F and AVX2 + FMA), with e^(-x) computed on
//! the vector lanes as 2^(-y/N) (`exp`; docs/design.md#yukawa-interaction).
//!
//! Each block of nodes takes the sources in passes of [`PASS`]: the first computes the
//! geometry of every pair (r^-3 as the Newton loop does, y = r N / (lambda ln 2) and
//! w = r^-3 p . d) into a buffer, the second the exponential and the factor. One loop doing
//! both ran at 26 % of the Newton loop's pairs/s: a pair's chain of dependent operations,
//! about 100 cycles from the loads to the sum, kept too many operations waiting for the
//! out-of-order window to overlap enough pairs, whatever the operation count (docs/design.md
//! has the measurements). Split, each pass's chain is short and the passes fill the vector
//! pipes.
//!
//! With `x86`, `x86_field` and `x86_field_yukawa`, the only modules of gravkernel allowed
//! `unsafe` code: the `#[target_feature]` functions and the unaligned vector loads and stores
//! they make.
#![allow(unsafe_code)]

use super::exp::{EXP2_NEG, EXP2_NEG_SIXTEENTHS, EXP_UNDERFLOW, LOG2_E_LO, SHIFTER};
use super::packed::{PackedNodes, Sources};
use super::x86::{
    node_block_avx512, node_half_block_avx2, reduce_avx2, reduce_avx512, scaled_inv_r3_avx512,
};
use super::yukawa::YukawaLaw;
use std::arch::x86_64::*;
use std::f64::consts::{LN_2, LOG2_E};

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

/// Sources per pass: the buffer of y and w (2 x 64 vectors, 8 kB on AVX-512) stays in the L1
/// cache; 32 and 128 ran as fast on AVX-512, 8 as fast on AVX2.
pub(super) const PASS: usize = 64;

/// The law's per-source scalars, made once per call: m newton, m alpha and m alpha ln 2 / N,
/// so that factor = m newton + e^(-x) (m alpha + m alpha ln 2 / N y) costs two FMAs.
pub(super) struct SourceLaw {
    pub(super) newton: Vec<f64>,
    pub(super) alpha: Vec<f64>,
    pub(super) slope: Vec<f64>,
}

impl SourceLaw {
    pub(super) fn new(src: &Sources<'_>, law: YukawaLaw, per_octave: f64) -> Self {
        let scaled = |k: f64| src.m.iter().map(|m| m * k).collect();
        Self {
            newton: scaled(law.newton),
            alpha: scaled(law.alpha),
            slope: scaled(law.alpha * LN_2 / per_octave),
        }
    }

    /// The scalars (newton, alpha, slope) of the sources `start .. start + n`.
    #[inline(always)]
    pub(super) fn pass(&self, start: usize, n: usize) -> [&[f64]; 3] {
        [
            &self.newton[start..][..n],
            &self.alpha[start..][..n],
            &self.slope[start..][..n],
        ]
    }
}

/// One source's factor m newton + m alpha (1 + r/lambda) e^(-r/lambda) on 8 lanes, from
/// y = 16 r log2(e) / lambda and the source's scalars of [`SourceLaw`] (N = 16): the modal and
/// the field loops evaluate the law through this one function.
#[inline]
#[target_feature(enable = "avx512f")]
pub(super) fn factor_avx512(y: __m512d, newton: f64, alpha: f64, slope: f64) -> __m512d {
    let shifter = _mm512_set1_pd(SHIFTER);
    let t = _mm512_sub_pd(shifter, y);
    let s = _mm512_add_pd(y, _mm512_sub_pd(t, shifter));
    // Far lanes (x > EXP_UNDERFLOW) and NaN fail the ordered compare: exactly 0.
    let y_near = _mm512_set1_pd(EXP_UNDERFLOW * (16.0 * LOG2_E));
    let near = _mm512_cmp_pd_mask::<_CMP_LE_OQ>(y, y_near);
    let decay = exp2_sixteenths_avx512(t, s, near);
    let growth = _mm512_fmadd_pd(_mm512_set1_pd(slope), y, _mm512_set1_pd(alpha));
    _mm512_fmadd_pd(decay, growth, _mm512_set1_pd(newton))
}

/// [`factor_avx512`] on 4 lanes from y = r log2(e) / lambda (N = 1).
#[inline]
#[target_feature(enable = "avx2,fma")]
pub(super) fn factor_avx2(y: __m256d, newton: f64, alpha: f64, slope: f64) -> __m256d {
    let shifter = _mm256_set1_pd(SHIFTER);
    let t = _mm256_sub_pd(shifter, y);
    let s = _mm256_add_pd(y, _mm256_sub_pd(t, shifter));
    let near = _mm256_cmp_pd::<_CMP_LE_OQ>(y, _mm256_set1_pd(EXP_UNDERFLOW * LOG2_E));
    let decay = exp2_avx2(t, s, near);
    let growth = _mm256_fmadd_pd(_mm256_set1_pd(slope), y, _mm256_set1_pd(alpha));
    _mm256_fmadd_pd(decay, growth, _mm256_set1_pd(newton))
}

/// 2^(j/16), j = 0..16, correctly rounded (the AVX-512 exponential's table).
const TWO_TO_J_SIXTEENTHS: [f64; 16] = [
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

/// The bits of 2^(j/16) less j 2^48: adding the shifted sum t 2^48, which brings
/// (16 k + j) 2^48 (mod 2^64), then gives 2^(j/16) with k added to its exponent.
static SIXTEENTHS_BITS: [u64; 16] = {
    let mut bits = [0u64; 16];
    let mut j = 0;
    while j < 16 {
        bits[j] = TWO_TO_J_SIXTEENTHS[j]
            .to_bits()
            .wrapping_sub((j as u64) << 48);
        j += 1;
    }
    bits
};

/// 2^(-y/16) on 8 lanes from t = [`SHIFTER`] - y (whose low bits hold -n, n = round(y)) and
/// s = y - n, |s| <= 1/2: 2^(-n/16) = 2^(-k) 2^(j/16) for -n = 16 k' + j, the fraction from
/// the table in two registers (`vpermt2q`, indexed by t's low 4 bits), 2^(k') added to its
/// exponent as an integer (a normal result, since `near` masks every lane whose k' would pass
/// -1022), times the degree-6 polynomial 2^(-s/16). Lanes outside `near` are exactly 0.
#[inline]
#[target_feature(enable = "avx512f")]
fn exp2_sixteenths_avx512(t: __m512d, s: __m512d, near: __mmask8) -> __m512d {
    let mut p = _mm512_set1_pd(EXP2_NEG_SIXTEENTHS[0]);
    for c in &EXP2_NEG_SIXTEENTHS[1..] {
        p = _mm512_fmadd_pd(p, s, _mm512_set1_pd(*c));
    }
    // SAFETY: the table holds 16 u64.
    let (low, high) = unsafe {
        (
            _mm512_loadu_si512(SIXTEENTHS_BITS.as_ptr().cast()),
            _mm512_loadu_si512(SIXTEENTHS_BITS.as_ptr().add(8).cast()),
        )
    };
    let bits = _mm512_castpd_si512(t);
    let fraction = _mm512_permutex2var_epi64(low, bits, high);
    let scale = _mm512_add_epi64(fraction, _mm512_slli_epi64::<48>(bits));
    _mm512_maskz_mul_pd(near, p, _mm512_castsi512_pd(scale))
}

/// 2^(-y) on 4 lanes from t = [`SHIFTER`] - y and s = y - round(y): 2^(-n) from the
/// exponent bits (normal where `near` is set, 0 elsewhere) times the degree-11 polynomial.
#[inline]
#[target_feature(enable = "avx2,fma")]
fn exp2_avx2(t: __m256d, s: __m256d, near: __m256d) -> __m256d {
    let mut p = _mm256_set1_pd(EXP2_NEG[0]);
    for c in &EXP2_NEG[1..] {
        p = _mm256_fmadd_pd(p, s, _mm256_set1_pd(*c));
    }
    // t's low bits hold -n (two's complement), -n in [-1022, 0] where `near`: shifted into
    // the exponent field of 1.0 it makes 2^(-n).
    let one = _mm256_castpd_si256(_mm256_set1_pd(1.0));
    let bits = _mm256_slli_epi64::<52>(_mm256_castpd_si256(t));
    let scale = _mm256_castsi256_pd(_mm256_add_epi64(bits, one));
    _mm256_and_pd(near, _mm256_mul_pd(p, scale))
}

/// e^(-x) on 8 lanes through the AVX-512F exponential, y = 16 x log2(e) taken to about
/// 2^-100 first (the loop's y is a product like x), for the tests of the vector exponential.
pub(super) fn exp_neg_lanes_avx512(x: [f64; 8]) -> Option<[f64; 8]> {
    if !std::arch::is_x86_feature_detected!("avx512f") {
        return None;
    }
    #[target_feature(enable = "avx512f")]
    fn lanes(x: __m512d) -> __m512d {
        let (c_hi, c_lo) = (
            _mm512_set1_pd(16.0 * LOG2_E),
            _mm512_set1_pd(16.0 * LOG2_E_LO),
        );
        let y = _mm512_mul_pd(x, c_hi);
        let y_lo = _mm512_fmadd_pd(x, c_lo, _mm512_fmsub_pd(x, c_hi, y));
        let shifter = _mm512_set1_pd(SHIFTER);
        let t = _mm512_sub_pd(shifter, y);
        let s = _mm512_add_pd(_mm512_add_pd(y, _mm512_sub_pd(t, shifter)), y_lo);
        let near = _mm512_cmp_pd_mask::<_CMP_LE_OQ>(x, _mm512_set1_pd(EXP_UNDERFLOW));
        exp2_sixteenths_avx512(t, s, near)
    }
    let mut out = [0.0; 8];
    // SAFETY: the CPU supports AVX-512F (checked above); both arrays hold 8 f64.
    unsafe { _mm512_storeu_pd(out.as_mut_ptr(), lanes(_mm512_loadu_pd(x.as_ptr()))) };
    Some(out)
}

/// e^(-x) on 4 lanes through the AVX2 exponential, y = x log2(e) taken to about 2^-100
/// first, for the tests of the vector exponential.
pub(super) fn exp_neg_lanes_avx2(x: [f64; 4]) -> Option<[f64; 4]> {
    if !(std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma"))
    {
        return None;
    }
    #[target_feature(enable = "avx2,fma")]
    fn lanes(x: __m256d) -> __m256d {
        let (c_hi, c_lo) = (_mm256_set1_pd(LOG2_E), _mm256_set1_pd(LOG2_E_LO));
        let y = _mm256_mul_pd(x, c_hi);
        let y_lo = _mm256_fmadd_pd(x, c_lo, _mm256_fmsub_pd(x, c_hi, y));
        let shifter = _mm256_set1_pd(SHIFTER);
        let t = _mm256_sub_pd(shifter, y);
        let s = _mm256_add_pd(_mm256_add_pd(y, _mm256_sub_pd(t, shifter)), y_lo);
        let near = _mm256_cmp_pd::<_CMP_LE_OQ>(x, _mm256_set1_pd(EXP_UNDERFLOW));
        exp2_avx2(t, s, near)
    }
    let mut out = [0.0; 4];
    // SAFETY: the CPU supports AVX2 and FMA (checked above); both arrays hold 4 f64.
    unsafe { _mm256_storeu_pd(out.as_mut_ptr(), lanes(_mm256_loadu_pd(x.as_ptr()))) };
    Some(out)
}

/// AVX-512F Yukawa path in two passes per [`PASS`] sources (module docs): first the Newton
/// loop's refined r^-3 (`x86`), y = ((r^2 c) r^2) r^-3 = r c with c = 16 log2(e) / lambda,
/// and w = r^-3 p . d; then the factor m newton + m alpha (1 + x) 2^(-y/16), x = y ln 2 / 16,
/// times w into the block's sum.
#[target_feature(enable = "avx512f")]
unsafe fn modal_sum_yukawa_avx512(nodes: &PackedNodes, src: &Sources<'_>, law: YukawaLaw) -> f64 {
    let per_source = SourceLaw::new(src, law, 16.0);
    let one = _mm512_set1_pd(1.0);
    let y_scale = _mm512_set1_pd(law.inverse_range * (16.0 * LOG2_E));
    let (mut y_buf, mut w_buf) = ([_mm512_setzero_pd(); PASS], [_mm512_setzero_pd(); PASS]);
    let mut total = 0.0;
    for c in 0..nodes.chunks() {
        let [nx, ny, nz, px, py, pz] = node_block_avx512(nodes, c);
        let mut acc = _mm512_setzero_pd();
        for start in (0..src.m.len()).step_by(PASS) {
            let [ex, ey, ez, _] = src.pass(start, PASS);
            let n = ex.len();
            let (ys, ws) = (&mut y_buf[..n], &mut w_buf[..n]);
            for i in 0..n {
                let dx = _mm512_sub_pd(_mm512_set1_pd(ex[i]), nx);
                let dy = _mm512_sub_pd(_mm512_set1_pd(ey[i]), ny);
                let dz = _mm512_sub_pd(_mm512_set1_pd(ez[i]), nz);
                let r2 = _mm512_fmadd_pd(dz, dz, _mm512_fmadd_pd(dy, dy, _mm512_mul_pd(dx, dx)));
                // m = 1: (1 y0) y0^2 is y0^3 bit for bit.
                let inv_r3 = scaled_inv_r3_avx512(r2, one);
                let dot = _mm512_fmadd_pd(pz, dz, _mm512_fmadd_pd(py, dy, _mm512_mul_pd(px, dx)));
                ys[i] = _mm512_mul_pd(_mm512_mul_pd(_mm512_mul_pd(r2, y_scale), r2), inv_r3);
                ws[i] = _mm512_mul_pd(inv_r3, dot);
            }
            let [newton, alpha, slope] = per_source.pass(start, n);
            for i in 0..n {
                let factor = factor_avx512(ys[i], newton[i], alpha[i], slope[i]);
                acc = _mm512_fmadd_pd(ws[i], factor, acc);
            }
        }
        total += reduce_avx512(acc);
    }
    total
}

/// AVX2 + FMA Yukawa path: one 8-node block as two 4-lane halves, exact sqrt and division, in
/// the two passes of the AVX-512 path with y = r log2(e) / lambda and 2^(-y).
#[target_feature(enable = "avx2,fma")]
unsafe fn modal_sum_yukawa_avx2(nodes: &PackedNodes, src: &Sources<'_>, law: YukawaLaw) -> f64 {
    let per_source = SourceLaw::new(src, law, 1.0);
    let one = _mm256_set1_pd(1.0);
    let y_scale = _mm256_set1_pd(law.inverse_range * LOG2_E);
    let zero = _mm256_setzero_pd();
    let (mut y_buf, mut w_buf) = ([[zero; 2]; PASS], [[zero; 2]; PASS]);
    let mut total = 0.0;
    for c in 0..nodes.chunks() {
        let halves = [
            node_half_block_avx2(nodes, c, 0),
            node_half_block_avx2(nodes, c, 4),
        ];
        let mut acc = [zero; 2];
        for start in (0..src.m.len()).step_by(PASS) {
            let [ex, ey, ez, _] = src.pass(start, PASS);
            let n = ex.len();
            let (ys, ws) = (&mut y_buf[..n], &mut w_buf[..n]);
            for i in 0..n {
                let (sx, sy, sz) = (
                    _mm256_set1_pd(ex[i]),
                    _mm256_set1_pd(ey[i]),
                    _mm256_set1_pd(ez[i]),
                );
                for (h, [nx, ny, nz, px, py, pz]) in halves.iter().enumerate() {
                    let dx = _mm256_sub_pd(sx, *nx);
                    let dy = _mm256_sub_pd(sy, *ny);
                    let dz = _mm256_sub_pd(sz, *nz);
                    let r2 =
                        _mm256_fmadd_pd(dz, dz, _mm256_fmadd_pd(dy, dy, _mm256_mul_pd(dx, dx)));
                    let r = _mm256_sqrt_pd(r2);
                    let inv_r3 = _mm256_div_pd(one, _mm256_mul_pd(r2, r));
                    let dot =
                        _mm256_fmadd_pd(*pz, dz, _mm256_fmadd_pd(*py, dy, _mm256_mul_pd(*px, dx)));
                    ys[i][h] = _mm256_mul_pd(r, y_scale);
                    ws[i][h] = _mm256_mul_pd(inv_r3, dot);
                }
            }
            let [newton, alpha, slope] = per_source.pass(start, n);
            for i in 0..n {
                for h in 0..2 {
                    let factor = factor_avx2(ys[i][h], newton[i], alpha[i], slope[i]);
                    acc[h] = _mm256_fmadd_pd(ws[i][h], factor, acc[h]);
                }
            }
        }
        total += reduce_avx2(acc[0], acc[1]);
    }
    total
}
