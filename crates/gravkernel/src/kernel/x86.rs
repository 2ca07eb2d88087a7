//! The x86-64 SIMD paths, AVX-512F and AVX2 + FMA, behind safe entry points that check the
//! CPU first.
//!
//! With `x86_field`, `x86_yukawa` and `x86_field_yukawa`, the only modules of gravkernel
//! allowed `unsafe` code (the crate denies it everywhere else):
//! the `#[target_feature]` functions and the unaligned vector loads and stores they make.
#![allow(unsafe_code)]

use super::packed::{reduce_lanes, PackedNodes, Sources, LANES};
use std::arch::x86_64::*;

/// The AVX-512F sum, or `None` when this CPU lacks AVX-512F.
pub(super) fn avx512(nodes: &PackedNodes, src: &Sources<'_>) -> Option<f64> {
    if std::arch::is_x86_feature_detected!("avx512f") {
        // SAFETY: the CPU supports AVX-512F (checked just above).
        Some(unsafe { modal_sum_avx512(nodes, src) })
    } else {
        None
    }
}

/// The AVX2 + FMA sum, or `None` when this CPU lacks either.
pub(super) fn avx2(nodes: &PackedNodes, src: &Sources<'_>) -> Option<f64> {
    if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
        // SAFETY: the CPU supports AVX2 and FMA (checked just above).
        Some(unsafe { modal_sum_avx2(nodes, src) })
    } else {
        None
    }
}

/// AVX-512F path: one 8-lane block of nodes against every source.
///
/// 1/r^3 without a square root or a division: y0 = `vrsqrt14pd`(r^2) has relative error
/// below 2^-14, so e = 1 - r^2 y0^2 is below 2^-13 in size and
/// r^-3 = y0^3 (1 - e)^(-3/2) = y0^3 (1 + 3/2 e + 15/8 e^2 + 35/16 e^3 + O(e^4)).
/// The truncated term, 315/128 e^4 < 2^-51, leaves a relative error of a few 1e-16,
/// and the series costs 6 vector operations where two Newton steps and a cube cost 9.
#[target_feature(enable = "avx512f")]
unsafe fn modal_sum_avx512(nodes: &PackedNodes, src: &Sources<'_>) -> f64 {
    let mut total = 0.0;
    for c in 0..nodes.chunks() {
        let [nx, ny, nz, px, py, pz] = node_block_avx512(nodes, c);
        let mut acc = _mm512_setzero_pd();
        for e in 0..src.m.len() {
            let dx = _mm512_sub_pd(_mm512_set1_pd(src.x[e]), nx);
            let dy = _mm512_sub_pd(_mm512_set1_pd(src.y[e]), ny);
            let dz = _mm512_sub_pd(_mm512_set1_pd(src.z[e]), nz);
            let r2 = _mm512_fmadd_pd(dz, dz, _mm512_fmadd_pd(dy, dy, _mm512_mul_pd(dx, dx)));
            let s = scaled_inv_r3_avx512(r2, _mm512_set1_pd(src.m[e]));
            let dot = _mm512_fmadd_pd(pz, dz, _mm512_fmadd_pd(py, dy, _mm512_mul_pd(px, dx)));
            acc = _mm512_fmadd_pd(s, dot, acc);
        }
        total += reduce_avx512(acc);
    }
    total
}

/// AVX2 + FMA path: one 8-node block as two 4-lane halves, exact sqrt and division.
#[target_feature(enable = "avx2,fma")]
unsafe fn modal_sum_avx2(nodes: &PackedNodes, src: &Sources<'_>) -> f64 {
    let mut total = 0.0;
    let one = _mm256_set1_pd(1.0);
    for c in 0..nodes.chunks() {
        let [nx0, ny0, nz0, px0, py0, pz0] = node_half_block_avx2(nodes, c, 0);
        let [nx1, ny1, nz1, px1, py1, pz1] = node_half_block_avx2(nodes, c, 4);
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
                let inv_r3 = _mm256_div_pd(one, _mm256_mul_pd(r2, _mm256_sqrt_pd(r2)));
                let dot = _mm256_fmadd_pd(pz, dz, _mm256_fmadd_pd(py, dy, _mm256_mul_pd(px, dx)));
                (_mm256_mul_pd(m, inv_r3), dot)
            };
            let (s0, d0) = term(nx0, ny0, nz0, px0, py0, pz0);
            let (s1, d1) = term(nx1, ny1, nz1, px1, py1, pz1);
            acc0 = _mm256_fmadd_pd(s0, d0, acc0);
            acc1 = _mm256_fmadd_pd(s1, d1, acc1);
        }
        total += reduce_avx2(acc0, acc1);
    }
    total
}

/// One block of nodes, `c`-th of [`LANES`]: x, y, z, px, py, pz on 8 lanes (the prologue of
/// every AVX-512F modal loop).
#[target_feature(enable = "avx512f")]
#[inline]
pub(super) fn node_block_avx512(nodes: &PackedNodes, c: usize) -> [__m512d; 6] {
    let o = c * LANES;
    assert!(
        o + LANES <= nodes.x.len(),
        "block {c} past the padded nodes"
    );
    // SAFETY: o + LANES <= the padded length, the same for all six arrays.
    unsafe {
        [
            _mm512_loadu_pd(nodes.x.as_ptr().add(o)),
            _mm512_loadu_pd(nodes.y.as_ptr().add(o)),
            _mm512_loadu_pd(nodes.z.as_ptr().add(o)),
            _mm512_loadu_pd(nodes.px.as_ptr().add(o)),
            _mm512_loadu_pd(nodes.py.as_ptr().add(o)),
            _mm512_loadu_pd(nodes.pz.as_ptr().add(o)),
        ]
    }
}

/// Half `k` (0 or 4) of the `c`-th block of nodes on 4 lanes: x, y, z, px, py, pz (the
/// prologue of every AVX2 modal loop).
#[target_feature(enable = "avx2")]
#[inline]
pub(super) fn node_half_block_avx2(nodes: &PackedNodes, c: usize, k: usize) -> [__m256d; 6] {
    let o = c * LANES + k;
    assert!(
        k <= 4 && o + 4 <= nodes.x.len(),
        "half block {c}, {k} past the padded nodes"
    );
    // SAFETY: o + 4 <= the padded length, the same for all six arrays.
    unsafe {
        [
            _mm256_loadu_pd(nodes.x.as_ptr().add(o)),
            _mm256_loadu_pd(nodes.y.as_ptr().add(o)),
            _mm256_loadu_pd(nodes.z.as_ptr().add(o)),
            _mm256_loadu_pd(nodes.px.as_ptr().add(o)),
            _mm256_loadu_pd(nodes.py.as_ptr().add(o)),
            _mm256_loadu_pd(nodes.pz.as_ptr().add(o)),
        ]
    }
}

/// The block's 8 lane sums added in the fixed order of [`reduce_lanes`] (the epilogue of
/// every AVX-512F modal loop).
#[target_feature(enable = "avx512f")]
#[inline]
pub(super) fn reduce_avx512(acc: __m512d) -> f64 {
    let mut lanes = [0.0f64; LANES];
    // SAFETY: `lanes` holds exactly 8 f64.
    unsafe { _mm512_storeu_pd(lanes.as_mut_ptr(), acc) };
    reduce_lanes(lanes)
}

/// Lanes 0-3 from `low`, 4-7 from `high`, added in the fixed order of [`reduce_lanes`] (the
/// epilogue of every AVX2 modal loop).
#[target_feature(enable = "avx")]
#[inline]
pub(super) fn reduce_avx2(low: __m256d, high: __m256d) -> f64 {
    let mut lanes = [0.0f64; LANES];
    // SAFETY: `lanes` holds exactly 8 f64.
    unsafe {
        _mm256_storeu_pd(lanes.as_mut_ptr(), low);
        _mm256_storeu_pd(lanes.as_mut_ptr().add(4), high);
    }
    reduce_lanes(lanes)
}

/// m r^-3 from r^2 and m on 8 lanes: y0 = `vrsqrt14pd`(r^2), e = 1 - r^2 y0^2, and
/// m y0^3 (1 + e (3/2 + e (15/8 + 35/16 e))) (the series of [`modal_sum_avx512`]). Every
/// AVX-512F loop of the kernel (modal, field, Yukawa) takes r^-3 from here; inlined into
/// each, the constants are hoisted out of its loop.
#[target_feature(enable = "avx512f")]
#[inline]
pub(super) fn scaled_inv_r3_avx512(r2: __m512d, m: __m512d) -> __m512d {
    let one = _mm512_set1_pd(1.0);
    let c1 = _mm512_set1_pd(1.5);
    let c2 = _mm512_set1_pd(15.0 / 8.0);
    let c3 = _mm512_set1_pd(35.0 / 16.0);
    let y0 = _mm512_rsqrt14_pd(r2);
    let y0_sq = _mm512_mul_pd(y0, y0);
    let err = _mm512_fnmadd_pd(r2, y0_sq, one);
    let series = _mm512_fmadd_pd(_mm512_fmadd_pd(c3, err, c2), err, c1);
    // m y0^3, then the correction m y0^3 (1 + e series).
    let m_y0_cubed = _mm512_mul_pd(_mm512_mul_pd(m, y0), y0_sq);
    _mm512_fmadd_pd(_mm512_mul_pd(m_y0_cubed, err), series, m_y0_cubed)
}
