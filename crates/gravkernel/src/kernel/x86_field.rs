//! The x86-64 SIMD loops of the generalised-coordinate sum ([`super::generalised`]): the
//! field of every source at one block of [`LANES`] nodes, AVX-512F or AVX2 + FMA, with the
//! same arithmetic as the modal loops of `x86` (AVX-512F: `vrsqrt14pd` refined by a short
//! series, a relative error of a few 1e-16; AVX2: exact square root and division).
//!
//! With `x86`, `x86_yukawa` and `x86_field_yukawa`, the only modules of gravkernel allowed
//! `unsafe` code.
#![allow(unsafe_code)]

use super::packed::{Sources, LANES};
use std::arch::x86_64::*;

/// Field sums (x, y, z) of one block of nodes: sum_e m_e d / |d|^3, d = r_e - r_n.
pub(super) type BlockField = [[f64; LANES]; 3];
// One vector of nodes per block: two vectors per source (two independent chains) ran at half
// the speed in `cargo bench --bench test_mass`, their 12 accumulators and node vectors with
// the series' constants and temporaries spilling the 32 registers.

/// Proof that this CPU runs the AVX-512F loop: only [`Avx512Field::detect`] makes one.
#[derive(Debug, Clone, Copy)]
pub(super) struct Avx512Field(());

/// Proof that this CPU runs the AVX2 + FMA loop: only [`Avx2Field::detect`] makes one.
#[derive(Debug, Clone, Copy)]
pub(super) struct Avx2Field(());

impl Avx512Field {
    /// The loop, when this CPU has AVX-512F.
    pub(super) fn detect() -> Option<Self> {
        std::arch::is_x86_feature_detected!("avx512f").then_some(Self(()))
    }

    /// The field sums of the block of nodes (x, y, z) over `src`.
    pub(super) fn block(
        self,
        x: &[f64; LANES],
        y: &[f64; LANES],
        z: &[f64; LANES],
        src: &Sources<'_>,
    ) -> BlockField {
        // SAFETY: the token exists only where the CPU supports AVX-512F.
        unsafe { field_avx512(x, y, z, src) }
    }
}

impl Avx2Field {
    /// The loop, when this CPU has AVX2 and FMA.
    pub(super) fn detect() -> Option<Self> {
        (std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma"))
            .then_some(Self(()))
    }

    /// The field sums of the block of nodes (x, y, z) over `src`.
    pub(super) fn block(
        self,
        x: &[f64; LANES],
        y: &[f64; LANES],
        z: &[f64; LANES],
        src: &Sources<'_>,
    ) -> BlockField {
        // SAFETY: the token exists only where the CPU supports AVX2 and FMA.
        unsafe { field_avx2(x, y, z, src) }
    }
}

/// AVX-512F: r^-3 = y0^3 (1 + 3/2 e + 15/8 e^2 + 35/16 e^3), y0 = `vrsqrt14pd`(r^2),
/// e = 1 - r^2 y0^2 (the derivation is `x86`'s).
#[target_feature(enable = "avx512f")]
unsafe fn field_avx512(
    x: &[f64; LANES],
    y: &[f64; LANES],
    z: &[f64; LANES],
    src: &Sources<'_>,
) -> BlockField {
    // SAFETY: each array holds exactly 8 f64.
    let (nx, ny, nz) = unsafe {
        (
            _mm512_loadu_pd(x.as_ptr()),
            _mm512_loadu_pd(y.as_ptr()),
            _mm512_loadu_pd(z.as_ptr()),
        )
    };
    let (mut gx, mut gy, mut gz) = (
        _mm512_setzero_pd(),
        _mm512_setzero_pd(),
        _mm512_setzero_pd(),
    );
    for e in 0..src.m.len() {
        let dx = _mm512_sub_pd(_mm512_set1_pd(src.x[e]), nx);
        let dy = _mm512_sub_pd(_mm512_set1_pd(src.y[e]), ny);
        let dz = _mm512_sub_pd(_mm512_set1_pd(src.z[e]), nz);
        let r2 = _mm512_fmadd_pd(dz, dz, _mm512_fmadd_pd(dy, dy, _mm512_mul_pd(dx, dx)));
        let s = super::x86::scaled_inv_r3_avx512(r2, _mm512_set1_pd(src.m[e]));
        gx = _mm512_fmadd_pd(s, dx, gx);
        gy = _mm512_fmadd_pd(s, dy, gy);
        gz = _mm512_fmadd_pd(s, dz, gz);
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

/// AVX2 + FMA: the block as two 4-lane halves, exact square root and division.
#[target_feature(enable = "avx2,fma")]
unsafe fn field_avx2(
    x: &[f64; LANES],
    y: &[f64; LANES],
    z: &[f64; LANES],
    src: &Sources<'_>,
) -> BlockField {
    let one = _mm256_set1_pd(1.0);
    // SAFETY: k is 0 or 4, and each array holds 8 f64.
    let load = |v: &[f64; LANES], k: usize| unsafe { _mm256_loadu_pd(v.as_ptr().add(k)) };
    let mut out = [[0.0f64; LANES]; 3];
    for k in [0, 4] {
        let (nx, ny, nz) = (load(x, k), load(y, k), load(z, k));
        let (mut gx, mut gy, mut gz) = (
            _mm256_setzero_pd(),
            _mm256_setzero_pd(),
            _mm256_setzero_pd(),
        );
        for e in 0..src.m.len() {
            let dx = _mm256_sub_pd(_mm256_set1_pd(src.x[e]), nx);
            let dy = _mm256_sub_pd(_mm256_set1_pd(src.y[e]), ny);
            let dz = _mm256_sub_pd(_mm256_set1_pd(src.z[e]), nz);
            let r2 = _mm256_fmadd_pd(dz, dz, _mm256_fmadd_pd(dy, dy, _mm256_mul_pd(dx, dx)));
            let inv_r3 = _mm256_div_pd(one, _mm256_mul_pd(r2, _mm256_sqrt_pd(r2)));
            let s = _mm256_mul_pd(_mm256_set1_pd(src.m[e]), inv_r3);
            gx = _mm256_fmadd_pd(s, dx, gx);
            gy = _mm256_fmadd_pd(s, dy, gy);
            gz = _mm256_fmadd_pd(s, dz, gz);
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
