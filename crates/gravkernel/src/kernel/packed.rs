//! The layout the kernel loops read: detector nodes padded to whole blocks of [`LANES`], and
//! the sources as equal-length slices. Shared by the portable and the x86 paths.

use crate::detector::DetectorNodes;
use crate::geometry::PointCloud;

/// Lanes of the chunked loop: nodes are processed in blocks of this many so that one block of
/// accumulators stays in vector registers.
pub const LANES: usize = 8;

/// Detector nodes padded to a multiple of [`LANES`] for the chunked kernels. Padding nodes copy
/// the last real node's position (so distances stay finite) and carry zero weight.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PackedNodes {
    pub(super) x: Vec<f64>,
    pub(super) y: Vec<f64>,
    pub(super) z: Vec<f64>,
    pub(super) px: Vec<f64>,
    pub(super) py: Vec<f64>,
    pub(super) pz: Vec<f64>,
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

    /// Number of blocks of [`LANES`] nodes.
    pub(super) fn chunks(&self) -> usize {
        self.x.len() / LANES
    }
}

/// Sources as equal-length slices.
pub(super) struct Sources<'a> {
    pub(super) x: &'a [f64],
    pub(super) y: &'a [f64],
    pub(super) z: &'a [f64],
    pub(super) m: &'a [f64],
}

impl<'a> Sources<'a> {
    /// The points of `sources`, cut to the shortest of its arrays.
    pub(super) fn new(sources: &'a PointCloud) -> Self {
        let n = sources.len().min(sources.x.len()).min(sources.y.len());
        let n = n.min(sources.z.len()).min(sources.m.len());
        Self {
            x: &sources.x[..n],
            y: &sources.y[..n],
            z: &sources.z[..n],
            m: &sources.m[..n],
        }
    }

    /// The sources `start ..` of one pass of at most `pass` (fewer at the end): x, y, z and m,
    /// each of the pass's length.
    #[inline(always)]
    pub(super) fn pass(&self, start: usize, pass: usize) -> [&'a [f64]; 4] {
        let n = (self.m.len() - start).min(pass);
        [
            &self.x[start..][..n],
            &self.y[start..][..n],
            &self.z[start..][..n],
            &self.m[start..][..n],
        ]
    }
}

/// Fixed-order pairwise reduction of one block of lane accumulators.
#[inline(always)]
pub(super) fn reduce_lanes(mut acc: [f64; LANES]) -> f64 {
    let mut width = LANES;
    while width > 1 {
        width /= 2;
        for l in 0..width {
            acc[l] += acc[l + width];
        }
    }
    acc[0]
}
