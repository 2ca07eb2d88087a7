//! The x86-64 SIMD loops of the generalised-coordinate sum under the Yukawa law
//! ([`super::generalised`]; docs/design.md#yukawa-interaction): the field of every source at
//! one block of [`LANES`] nodes, sum_e m_e factor(r) d / r^3, AVX-512F or AVX2 + FMA.
//!
//! They take the sources in the two passes of the modal Yukawa loops (`x86_yukawa`), for the
//! same reason: one loop with the exponential in it keeps too long a chain per pair for the
//! out-of-order window. The first pass stores y (the exponential's argument) and r^-3 per
//! pair, the second recomputes the offset d (three subtractions, cheaper than two more
//! buffers) and adds m factor r^-3 d. The exponential and the per-source scalars are
//! `x86_yukawa`'s, so the field and the modal sums evaluate the same law bit for bit per pair.
//!
//! With `x86`, `x86_field` and `x86_yukawa`, the only modules of gravkernel allowed `unsafe`
//! code.
#![allow(unsafe_code)]

use super::packed::{Sources, LANES};
use super::x86::scaled_inv_r3_avx512;
use super::x86_field::BlockField;
use super::x86_yukawa::{factor_avx2, factor_avx512, SourceLaw, PASS};
use super::yukawa::YukawaLaw;
use std::arch::x86_64::*;
use std::f64::consts::LOG2_E;

/// The AVX-512F Yukawa field loop with its per-source scalars: only
/// [`Avx512FieldYukawa::detect`] makes one, where the CPU has AVX-512F.
pub(super) struct Avx512FieldYukawa {
    per_source: SourceLaw,
    /// 16 log2(e) / lambda: y = r times it, e^(-r/lambda) = 2^(-y/16).
    y_scale: f64,
}

/// The AVX2 + FMA Yukawa field loop with its per-source scalars: only
/// [`Avx2FieldYukawa::detect`] makes one, where the CPU has AVX2 and FMA.
pub(super) struct Avx2FieldYukawa {
    per_source: SourceLaw,
    /// log2(e) / lambda: y = r times it, e^(-r/lambda) = 2^(-y).
    y_scale: f64,
}

impl Avx512FieldYukawa {
    /// The loop for `law` over `src`, when this CPU has AVX-512F.
    pub(super) fn detect(src: &Sources<'_>, law: YukawaLaw) -> Option<Self> {
        std::arch::is_x86_feature_detected!("avx512f").then(|| Self {
            per_source: SourceLaw::new(src, law, 16.0),
            y_scale: law.inverse_range * (16.0 * LOG2_E),
        })
    }

    /// The field sums of the block of nodes (x, y, z) over `src` (the sources it was made for).
    pub(super) fn block(
        &self,
        x: &[f64; LANES],
        y: &[f64; LANES],
        z: &[f64; LANES],
        src: &Sources<'_>,
    ) -> BlockField {
        debug_assert_eq!(src.m.len(), self.per_source.newton.len(), "not its sources");
        // SAFETY: the value exists only where the CPU supports AVX-512F.
        unsafe { field_yukawa_avx512(x, y, z, src, self) }
    }
}

impl Avx2FieldYukawa {
    /// The loop for `law` over `src`, when this CPU has AVX2 and FMA.
    pub(super) fn detect(src: &Sources<'_>, law: YukawaLaw) -> Option<Self> {
        (std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma"))
            .then(|| Self {
                per_source: SourceLaw::new(src, law, 1.0),
                y_scale: law.inverse_range * LOG2_E,
            })
    }

    /// The field sums of the block of nodes (x, y, z) over `src` (the sources it was made for).
    pub(super) fn block(
        &self,
        x: &[f64; LANES],
        y: &[f64; LANES],
        z: &[f64; LANES],
        src: &Sources<'_>,
    ) -> BlockField {
        debug_assert_eq!(src.m.len(), self.per_source.newton.len(), "not its sources");
        // SAFETY: the value exists only where the CPU supports AVX2 and FMA.
        unsafe { field_yukawa_avx2(x, y, z, src, self) }
    }
}

/// AVX-512F: per [`PASS`] sources, first the Newton loop's refined r^-3 and
/// y = ((r^2 c) r^2) r^-3 = r c, c = 16 log2(e) / lambda; then the factor
/// m newton + m alpha (1 + r/lambda) 2^(-y/16) times r^-3 d into the block's field.
#[target_feature(enable = "avx512f")]
unsafe fn field_yukawa_avx512(
    x: &[f64; LANES],
    y: &[f64; LANES],
    z: &[f64; LANES],
    src: &Sources<'_>,
    law: &Avx512FieldYukawa,
) -> BlockField {
    // SAFETY: each array holds exactly 8 f64.
    let (nx, ny, nz) = unsafe {
        (
            _mm512_loadu_pd(x.as_ptr()),
            _mm512_loadu_pd(y.as_ptr()),
            _mm512_loadu_pd(z.as_ptr()),
        )
    };
    let one = _mm512_set1_pd(1.0);
    let y_scale = _mm512_set1_pd(law.y_scale);
    let zero = _mm512_setzero_pd();
    let (mut y_buf, mut w_buf) = ([zero; PASS], [zero; PASS]);
    let (mut gx, mut gy, mut gz) = (zero, zero, zero);
    for start in (0..src.m.len()).step_by(PASS) {
        let [ex, ey, ez, _] = src.pass(start, PASS);
        let n = ex.len();
        let (ys, ws) = (&mut y_buf[..n], &mut w_buf[..n]);
        for i in 0..n {
            let dx = _mm512_sub_pd(_mm512_set1_pd(ex[i]), nx);
            let dy = _mm512_sub_pd(_mm512_set1_pd(ey[i]), ny);
            let dz = _mm512_sub_pd(_mm512_set1_pd(ez[i]), nz);
            let r2 = _mm512_fmadd_pd(dz, dz, _mm512_fmadd_pd(dy, dy, _mm512_mul_pd(dx, dx)));
            let inv_r3 = scaled_inv_r3_avx512(r2, one);
            ys[i] = _mm512_mul_pd(_mm512_mul_pd(_mm512_mul_pd(r2, y_scale), r2), inv_r3);
            ws[i] = inv_r3;
        }
        let [newton, alpha, slope] = law.per_source.pass(start, n);
        for i in 0..n {
            let factor = factor_avx512(ys[i], newton[i], alpha[i], slope[i]);
            let scale = _mm512_mul_pd(ws[i], factor);
            gx = _mm512_fmadd_pd(scale, _mm512_sub_pd(_mm512_set1_pd(ex[i]), nx), gx);
            gy = _mm512_fmadd_pd(scale, _mm512_sub_pd(_mm512_set1_pd(ey[i]), ny), gy);
            gz = _mm512_fmadd_pd(scale, _mm512_sub_pd(_mm512_set1_pd(ez[i]), nz), gz);
        }
    }
    let mut out = [[0.0f64; LANES]; 3];
    // SAFETY: each row holds exactly 8 f64.
    unsafe {
        _mm512_storeu_pd(out[0].as_mut_ptr(), gx);
        _mm512_storeu_pd(out[1].as_mut_ptr(), gy);
        _mm512_storeu_pd(out[2].as_mut_ptr(), gz);
    }
    out
}

/// AVX2 + FMA: the block as two 4-lane halves, exact square root and division, in the two
/// passes of the AVX-512 loop with y = r log2(e) / lambda and 2^(-y).
#[target_feature(enable = "avx2,fma")]
unsafe fn field_yukawa_avx2(
    x: &[f64; LANES],
    y: &[f64; LANES],
    z: &[f64; LANES],
    src: &Sources<'_>,
    law: &Avx2FieldYukawa,
) -> BlockField {
    let one = _mm256_set1_pd(1.0);
    let y_scale = _mm256_set1_pd(law.y_scale);
    let zero = _mm256_setzero_pd();
    let (mut y_buf, mut w_buf) = ([zero; PASS], [zero; PASS]);
    // SAFETY: k is 0 or 4, and each array holds 8 f64.
    let load = |v: &[f64; LANES], k: usize| unsafe { _mm256_loadu_pd(v.as_ptr().add(k)) };
    let mut out = [[0.0f64; LANES]; 3];
    for k in [0, 4] {
        let (nx, ny, nz) = (load(x, k), load(y, k), load(z, k));
        let (mut gx, mut gy, mut gz) = (zero, zero, zero);
        for start in (0..src.m.len()).step_by(PASS) {
            let [ex, ey, ez, _] = src.pass(start, PASS);
            let n = ex.len();
            let (ys, ws) = (&mut y_buf[..n], &mut w_buf[..n]);
            for i in 0..n {
                let dx = _mm256_sub_pd(_mm256_set1_pd(ex[i]), nx);
                let dy = _mm256_sub_pd(_mm256_set1_pd(ey[i]), ny);
                let dz = _mm256_sub_pd(_mm256_set1_pd(ez[i]), nz);
                let r2 = _mm256_fmadd_pd(dz, dz, _mm256_fmadd_pd(dy, dy, _mm256_mul_pd(dx, dx)));
                let r = _mm256_sqrt_pd(r2);
                ys[i] = _mm256_mul_pd(r, y_scale);
                ws[i] = _mm256_div_pd(one, _mm256_mul_pd(r2, r));
            }
            let [newton, alpha, slope] = law.per_source.pass(start, n);
            for i in 0..n {
                let factor = factor_avx2(ys[i], newton[i], alpha[i], slope[i]);
                let scale = _mm256_mul_pd(ws[i], factor);
                gx = _mm256_fmadd_pd(scale, _mm256_sub_pd(_mm256_set1_pd(ex[i]), nx), gx);
                gy = _mm256_fmadd_pd(scale, _mm256_sub_pd(_mm256_set1_pd(ey[i]), ny), gy);
                gz = _mm256_fmadd_pd(scale, _mm256_sub_pd(_mm256_set1_pd(ez[i]), nz), gz);
            }
        }
        // SAFETY: k + 4 <= 8.
        unsafe {
            _mm256_storeu_pd(out[0].as_mut_ptr().add(k), gx);
            _mm256_storeu_pd(out[1].as_mut_ptr().add(k), gy);
            _mm256_storeu_pd(out[2].as_mut_ptr().add(k), gz);
        }
    }
    out
}
