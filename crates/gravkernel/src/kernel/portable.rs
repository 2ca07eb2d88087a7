//! The portable path in plain Rust (exact sqrt and division, the same chunked loop as the
//! SIMD paths), and the plain double loop the fast paths are tested against.

use super::packed::{reduce_lanes, PackedNodes, Sources, LANES};
use crate::detector::DetectorNodes;
use crate::geometry::PointCloud;

/// The chunked sum in plain Rust.
pub(super) fn portable_sum(nodes: &PackedNodes, src: &Sources<'_>) -> f64 {
    chunked_sum(nodes, src, |r2| 1.0 / (r2 * r2.sqrt()))
}

/// The chunked loop of every portable path: sum over node blocks and sources of
/// m (p . d) w(|d|^2), with the interaction's weight `w` of the squared distance (Newton's
/// r^-3, or a modified law's); inlined, so that each law compiles to its own loop.
#[inline(always)]
pub(super) fn chunked_sum(
    nodes: &PackedNodes,
    src: &Sources<'_>,
    weight: impl Fn(f64) -> f64,
) -> f64 {
    let mut total = 0.0;
    for c in 0..nodes.chunks() {
        let r = c * LANES..(c + 1) * LANES;
        let (nx, ny, nz) = (
            &nodes.x[r.clone()],
            &nodes.y[r.clone()],
            &nodes.z[r.clone()],
        );
        let (px, py, pz) = (&nodes.px[r.clone()], &nodes.py[r.clone()], &nodes.pz[r]);
        let mut acc = [0.0f64; LANES];
        for e in 0..src.m.len() {
            let (ex, ey, ez, m) = (src.x[e], src.y[e], src.z[e], src.m[e]);
            for l in 0..LANES {
                let dx = ex - nx[l];
                let dy = ey - ny[l];
                let dz = ez - nz[l];
                let r2 = dx * dx + dy * dy + dz * dz;
                acc[l] += m * (px[l] * dx + py[l] * dy + pz[l] * dz) * weight(r2);
            }
        }
        total += reduce_lanes(acc);
    }
    total
}

/// The magnitudes that set the round-off of `portable_sum` (docs/design.md, "Error model").
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct TermMagnitudes {
    /// sum_n sum_e |m_e p_n . (r_e - r_n)| / |r_e - r_n|^3: every term's magnitude.
    pub abs_sum: f64,
    /// sqrt(sum_n A_n^2), A_n the magnitude sum of node n's lane: the scale of independent
    /// rounding errors made lane by lane.
    pub lane_norm: f64,
    /// The largest |running total| while the blocks of nodes are added in order.
    pub peak_partial: f64,
}

/// The [`TermMagnitudes`] of the chunked sum, in the same order as `portable_sum`. Padding
/// nodes carry zero weight and add nothing.
pub fn term_magnitudes(nodes: &PackedNodes, sources: &PointCloud) -> TermMagnitudes {
    let src = Sources::new(sources);
    let mut out = TermMagnitudes::default();
    let (mut squares, mut total) = (0.0f64, 0.0f64);
    for c in 0..nodes.chunks() {
        let r = c * LANES..(c + 1) * LANES;
        let (nx, ny, nz) = (
            &nodes.x[r.clone()],
            &nodes.y[r.clone()],
            &nodes.z[r.clone()],
        );
        let (px, py, pz) = (&nodes.px[r.clone()], &nodes.py[r.clone()], &nodes.pz[r]);
        let mut magnitude = [0.0f64; LANES];
        let mut signed = [0.0f64; LANES];
        for e in 0..src.m.len() {
            let (ex, ey, ez, m) = (src.x[e], src.y[e], src.z[e], src.m[e]);
            for l in 0..LANES {
                let dx = ex - nx[l];
                let dy = ey - ny[l];
                let dz = ez - nz[l];
                let r2 = dx * dx + dy * dy + dz * dz;
                let term = m * (px[l] * dx + py[l] * dy + pz[l] * dz) / (r2 * r2.sqrt());
                signed[l] += term;
                magnitude[l] += term.abs();
            }
        }
        squares += magnitude.iter().map(|a| a * a).sum::<f64>();
        out.abs_sum += reduce_lanes(magnitude);
        total += reduce_lanes(signed);
        out.peak_partial = out.peak_partial.max(total.abs());
    }
    out.lane_norm = squares.sqrt();
    out
}

/// The same sum written as the plain double loop, kept as the reference the fast paths are
/// tested against.
pub fn modal_sum_reference(nodes: &DetectorNodes, sources: &PointCloud) -> f64 {
    let mut total = 0.0;
    for n in 0..nodes.len() {
        let g = field_over_g([nodes.x[n], nodes.y[n], nodes.z[n]], sources);
        total += nodes.px[n] * g[0] + nodes.py[n] * g[1] + nodes.pz[n] * g[2];
    }
    total
}

/// As [`field_over_g`], also returning the smallest squared distance from `point` to a
/// source, m^2: a caller refuses a point that sits on a mass up to rounding, where the sum is
/// finite but meaningless.
pub fn field_and_nearest_over_g(point: [f64; 3], sources: &PointCloud) -> ([f64; 3], f64) {
    let mut g = [0.0; 3];
    let mut nearest = f64::INFINITY;
    for e in 0..sources.len() {
        let d = [
            sources.x[e] - point[0],
            sources.y[e] - point[1],
            sources.z[e] - point[2],
        ];
        let r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        nearest = nearest.min(r2);
        let s = sources.m[e] / (r2 * r2.sqrt());
        for k in 0..3 {
            g[k] += s * d[k];
        }
    }
    (g, nearest)
}

/// Gravitational acceleration divided by G at `point` from `sources`, kg/m^2.
pub fn field_over_g(point: [f64; 3], sources: &PointCloud) -> [f64; 3] {
    field_and_nearest_over_g(point, sources).0
}
