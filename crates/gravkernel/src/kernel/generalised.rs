//! The generalised-coordinate sum: the field at each node, summed once over the sources, then
//! projected on every coordinate (docs/design.md#generalised-coordinates).
//!
//! For nodes r_n and coordinates k with vectors p_kn it returns
//! S_k = sum_n p_kn . sum_e m_e (r_e - r_n) w(|r_e - r_n|), w = r^-3 for Newton, so that the
//! generalised force is G S_k. One pass serves all coordinates: a rigid test mass's six cost
//! the same pairs as one beam mode. Nodes are taken in blocks of [`LANES`], each lane keeping
//! its own field sums in a fixed order, so the result does not depend on threads. The
//! field of a block runs on the SIMD paths of `x86_field` where the CPU has them.

use super::dispatch::KernelPath;
use super::packed::{Sources, LANES};
use super::yukawa::YukawaLaw;
use crate::detector::GeneralisedNodes;
use crate::geometry::PointCloud;

/// The generalised sums S_k of `nodes` over `sources` under `law` (Newton when `None`), on
/// the fastest path this CPU supports (or the one `GRAVKERNEL_KERNEL` names; the Yukawa law
/// runs on the portable path).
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
        return blocked_sums(nodes, |x, y, z| {
            portable_block(x, y, z, &src, |r2| {
                let r = r2.sqrt();
                law.factor(r) / (r2 * r)
            })
        });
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
