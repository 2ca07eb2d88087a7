//! The force kernel: Newton's law between point masses and detector nodes, projected on a mode.
//!
//! For sources (x_e, m_e) and detector nodes (r_n, p_n) it returns
//! S = sum_n sum_e m_e p_n . (r_e - r_n) / |r_e - r_n|^3, so that the modal force is G S
//! (paper Eq. 1 and App. B; DESIGN.md §2.1). Memory is O(nodes + sources): there is no
//! nodes x sources temporary. The summation order is fixed by the code, never by the number
//! of threads, so results are bitwise reproducible.

use crate::bodies::PointCloud;
use crate::detector::DetectorNodes;

/// Lanes of the chunked loop: nodes are processed in blocks of this many so that the compiler
/// keeps one accumulator per lane in vector registers.
pub const LANES: usize = 8;

/// Detector nodes padded to a multiple of [`LANES`] for the chunked kernel. Padding nodes copy
/// the last real node's position (so distances stay finite) and carry zero weight.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PackedNodes {
    x: Vec<f64>,
    y: Vec<f64>,
    z: Vec<f64>,
    px: Vec<f64>,
    py: Vec<f64>,
    pz: Vec<f64>,
    len: usize,
}

impl PackedNodes {
    /// Packs `nodes`; an empty node set packs to an empty set.
    pub fn new(nodes: &DetectorNodes) -> Self {
        let len = nodes.len();
        let padded = len.div_ceil(LANES) * LANES;
        let pad = |v: &[f64], fill: f64| {
            let mut out = v.to_vec();
            out.resize(padded, fill);
            out
        };
        let last = |v: &[f64]| v.last().copied().unwrap_or(0.0);
        Self {
            x: pad(&nodes.x, last(&nodes.x)),
            y: pad(&nodes.y, last(&nodes.y)),
            z: pad(&nodes.z, last(&nodes.z)),
            px: pad(&nodes.px, 0.0),
            py: pad(&nodes.py, 0.0),
            pz: pad(&nodes.pz, 0.0),
            len,
        }
    }

    /// Number of real (unpadded) nodes.
    pub fn len(&self) -> usize {
        self.len
    }

    /// True when there are no nodes.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
}

/// The projected sum S over all pairs, chunked for vectorisation (the production path).
pub fn modal_sum(nodes: &PackedNodes, sources: &PointCloud) -> f64 {
    let mut total = 0.0;
    let chunks = nodes.x.len() / LANES;
    for c in 0..chunks {
        let r = c * LANES..(c + 1) * LANES;
        total += chunk_sum(
            &nodes.x[r.clone()],
            &nodes.y[r.clone()],
            &nodes.z[r.clone()],
            &nodes.px[r.clone()],
            &nodes.py[r.clone()],
            &nodes.pz[r],
            sources,
        );
    }
    total
}

#[inline(always)]
fn chunk_sum(
    nx: &[f64],
    ny: &[f64],
    nz: &[f64],
    px: &[f64],
    py: &[f64],
    pz: &[f64],
    sources: &PointCloud,
) -> f64 {
    let mut acc = [0.0f64; LANES];
    for e in 0..sources.len() {
        let (ex, ey, ez, m) = (sources.x[e], sources.y[e], sources.z[e], sources.m[e]);
        for l in 0..LANES {
            let dx = ex - nx[l];
            let dy = ey - ny[l];
            let dz = ez - nz[l];
            let r2 = dx * dx + dy * dy + dz * dz;
            let inv_r3 = 1.0 / (r2 * r2.sqrt());
            acc[l] += m * (px[l] * dx + py[l] * dy + pz[l] * dz) * inv_r3;
        }
    }
    // Pairwise, fixed-order lane reduction.
    let mut width = LANES;
    while width > 1 {
        width /= 2;
        for l in 0..width {
            acc[l] += acc[l + width];
        }
    }
    acc[0]
}

/// The same sum written as the plain double loop, kept as the reference the fast path is
/// tested against.
pub fn modal_sum_reference(nodes: &DetectorNodes, sources: &PointCloud) -> f64 {
    let mut total = 0.0;
    for n in 0..nodes.len() {
        let mut g = [0.0; 3];
        for e in 0..sources.len() {
            let d = [
                sources.x[e] - nodes.x[n],
                sources.y[e] - nodes.y[n],
                sources.z[e] - nodes.z[n],
            ];
            let r = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
            for k in 0..3 {
                g[k] += sources.m[e] * d[k] / (r * r * r);
            }
        }
        total += nodes.px[n] * g[0] + nodes.py[n] * g[1] + nodes.pz[n] * g[2];
    }
    total
}

/// Gravitational acceleration divided by G at `point` from `sources`, m^-2 kg.
pub fn field_over_g(point: [f64; 3], sources: &PointCloud) -> [f64; 3] {
    let mut g = [0.0; 3];
    for e in 0..sources.len() {
        let d = [
            sources.x[e] - point[0],
            sources.y[e] - point[1],
            sources.z[e] - point[2],
        ];
        let r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        let s = sources.m[e] / (r2 * r2.sqrt());
        for k in 0..3 {
            g[k] += s * d[k];
        }
    }
    g
}
