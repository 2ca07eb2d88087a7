//! The generalised-coordinate sum: the field at each node, summed once over the sources, then
//! projected on every coordinate (docs/design.md#generalised-coordinates).
//!
//! For nodes r_n and coordinates k with vectors p_kn it returns
//! S_k = sum_n p_kn . sum_e m_e (r_e - r_n) w(|r_e - r_n|), w = r^-3 for Newton, so that the
//! generalised force is G S_k. One pass serves all coordinates: a rigid test mass's six cost
//! the same pairs as one beam mode. Nodes are taken in blocks of [`LANES`], each lane keeping
//! its own field sums in a fixed order, so the result does not depend on threads. The
//! field of a block runs on the SIMD paths of `x86_field` (Newton) and `x86_field_yukawa`
//! (Yukawa) where the CPU has them.

use super::dispatch::KernelPath;
use super::exp::exp2_neg;
use super::packed::{Sources, LANES};
use super::yukawa::YukawaLaw;
use crate::detector::GeneralisedNodes;
use crate::geometry::PointCloud;

/// The generalised sums S_k of `nodes` over `sources` under `law` (Newton when `None`), on
/// the fastest path this CPU supports (or the one `GRAVKERNEL_KERNEL` names), Newton and
/// Yukawa alike.
pub fn generalised_sums(
    nodes: &GeneralisedNodes,
    sources: &PointCloud,
    law: Option<YukawaLaw>,
) -> Vec<f64> {
    generalised_sums_with(KernelPath::active(), nodes, sources, law)
}

/// As [`generalised_sums`] on a chosen path; an unsupported path falls back to `Portable`.
pub fn generalised_sums_with(
    path: KernelPath,
    nodes: &GeneralisedNodes,
    sources: &PointCloud,
    law: Option<YukawaLaw>,
) -> Vec<f64> {
    let src = Sources::new(sources);
    if let Some(law) = law {
        #[cfg(target_arch = "x86_64")]
        match path {
            KernelPath::Avx512 => {
                if let Some(simd) = super::x86_field_yukawa::Avx512FieldYukawa::detect(&src, law) {
                    return blocked_sums(nodes, |x, y, z| simd.block(x, y, z, &src));
                }
            }
            KernelPath::Avx2 => {
                if let Some(simd) = super::x86_field_yukawa::Avx2FieldYukawa::detect(&src, law) {
                    return blocked_sums(nodes, |x, y, z| simd.block(x, y, z, &src));
                }
            }
            KernelPath::Portable => {}
        }
        return blocked_sums(nodes, |x, y, z| portable_yukawa_block(x, y, z, &src, law));
    }
    #[cfg(target_arch = "x86_64")]
    match path {
        KernelPath::Avx512 => {
            if let Some(simd) = super::x86_field::Avx512Field::detect() {
                return blocked_sums(nodes, |x, y, z| simd.block(x, y, z, &src));
            }
        }
        KernelPath::Avx2 => {
            if let Some(simd) = super::x86_field::Avx2Field::detect() {
                return blocked_sums(nodes, |x, y, z| simd.block(x, y, z, &src));
            }
        }
        KernelPath::Portable => {}
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = path;
    blocked_sums(nodes, |x, y, z| {
        portable_block(x, y, z, &src, |r2| 1.0 / (r2 * r2.sqrt()))
    })
}

/// Field sums (x, y, z) of one block of nodes.
type BlockField = [[f64; LANES]; 3];

/// The field of every source at one block of nodes in plain Rust, with the law's weight
/// `w(r^2)` inlined.
#[inline(always)]
fn portable_block(
    nx: &[f64; LANES],
    ny: &[f64; LANES],
    nz: &[f64; LANES],
    src: &Sources<'_>,
    weight: impl Fn(f64) -> f64,
) -> BlockField {
    let (mut gx, mut gy, mut gz) = ([0.0f64; LANES], [0.0f64; LANES], [0.0f64; LANES]);
    for e in 0..src.m.len() {
        let (ex, ey, ez, m) = (src.x[e], src.y[e], src.z[e], src.m[e]);
        for l in 0..LANES {
            let dx = ex - nx[l];
            let dy = ey - ny[l];
            let dz = ez - nz[l];
            let s = m * weight(dx * dx + dy * dy + dz * dz);
            gx[l] += s * dx;
            gy[l] += s * dy;
            gz[l] += s * dz;
        }
    }
    [gx, gy, gz]
}

/// Sources per pass of [`portable_yukawa_block`].
const PASS: usize = 64;

/// The field of every source at one block of nodes under `law` in plain Rust, in the two
/// passes of the SIMD loops (`x86_field_yukawa`): per [`PASS`] sources first
/// y = r log2(e) / lambda and w = m / r^3 (exact sqrt and division), then the factor with
/// [`exp2_neg`] times w d, lane by lane. One loop with the exponential in it ran at a seventh
/// of the Newton loop's pairs/s; the split lets the compiler vectorise each pass.
#[inline(always)]
fn portable_yukawa_block(
    nx: &[f64; LANES],
    ny: &[f64; LANES],
    nz: &[f64; LANES],
    src: &Sources<'_>,
    law: YukawaLaw,
) -> BlockField {
    let y_scale = law.inverse_range * std::f64::consts::LOG2_E;
    let slope = law.alpha * std::f64::consts::LN_2;
    let (mut ys, mut ws) = ([[0.0f64; LANES]; PASS], [[0.0f64; LANES]; PASS]);
    let (mut gx, mut gy, mut gz) = ([0.0f64; LANES], [0.0f64; LANES], [0.0f64; LANES]);
    for start in (0..src.m.len()).step_by(PASS) {
        let [ex, ey, ez, m] = src.pass(start, PASS);
        let n = ex.len();
        for i in 0..n {
            for l in 0..LANES {
                let (dx, dy, dz) = (ex[i] - nx[l], ey[i] - ny[l], ez[i] - nz[l]);
                let r2 = dx * dx + dy * dy + dz * dz;
                let dist = r2.sqrt();
                ys[i][l] = dist * y_scale;
                ws[i][l] = m[i] / (r2 * dist);
            }
        }
        for i in 0..n {
            for l in 0..LANES {
                let y = ys[i][l];
                let s = ws[i][l] * (law.newton + exp2_neg(y) * (law.alpha + slope * y));
                gx[l] += s * (ex[i] - nx[l]);
                gy[l] += s * (ey[i] - ny[l]);
                gz[l] += s * (ez[i] - nz[l]);
            }
        }
    }
    [gx, gy, gz]
}

/// Blocks of nodes through `field`, each block's field projected on every coordinate.
#[inline(always)]
fn blocked_sums(
    nodes: &GeneralisedNodes,
    mut field: impl FnMut(&[f64; LANES], &[f64; LANES], &[f64; LANES]) -> BlockField,
) -> Vec<f64> {
    let mut out = vec![0.0; nodes.coordinates()];
    let n = nodes.len();
    for start in (0..n).step_by(LANES) {
        let lanes = (n - start).min(LANES);
        // A partial last block repeats its last node; the repeats are never projected.
        let at = |v: &[f64], l: usize| v[start + l.min(lanes - 1)];
        let nx: [f64; LANES] = std::array::from_fn(|l| at(&nodes.x, l));
        let ny: [f64; LANES] = std::array::from_fn(|l| at(&nodes.y, l));
        let nz: [f64; LANES] = std::array::from_fn(|l| at(&nodes.z, l));
        let [gx, gy, gz] = field(&nx, &ny, &nz);
        for (o, [px, py, pz]) in out.iter_mut().zip(&nodes.weights) {
            for l in 0..lanes {
                let i = start + l;
                *o += px[i] * gx[l] + py[i] * gy[l] + pz[i] * gz[l];
            }
        }
    }
    out
}

/// The magnitude sum_n sum_e |m_e p_kn . d| w per coordinate: the scale of its rounding
/// (docs/design.md#rigid-test-masses, "error bar").
pub fn generalised_magnitudes(nodes: &GeneralisedNodes, sources: &PointCloud) -> Vec<f64> {
    let mut out = vec![0.0; nodes.coordinates()];
    for n in 0..nodes.len() {
        for e in 0..sources.len() {
            let d = [
                sources.x[e] - nodes.x[n],
                sources.y[e] - nodes.y[n],
                sources.z[e] - nodes.z[n],
            ];
            let r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
            let s = sources.m[e] / (r2 * r2.sqrt());
            for (o, [px, py, pz]) in out.iter_mut().zip(&nodes.weights) {
                *o += (s * (px[n] * d[0] + py[n] * d[1] + pz[n] * d[2])).abs();
            }
        }
    }
    out
}
