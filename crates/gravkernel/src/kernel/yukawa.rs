//! The Yukawa interaction: the pair force G m1 m2 r_hat / r^2 [1 + alpha (1 + r/lambda)
//! e^(-r/lambda)] (docs/design.md#yukawa-interaction), i.e. the Newton sum's factor 1/r^3 per
//! pair times [`YukawaLaw::factor`]. This file holds the law, the portable chunked sum,
//! the field of a cloud and the plain double loop the fast paths are tested against; the SIMD
//! loops are in `x86`, the exponential in `exp`.

use super::exp::{exp2_neg, exp_neg};
use super::packed::{reduce_lanes, PackedNodes, Sources, LANES};
use crate::detector::DetectorNodes;
use crate::geometry::PointCloud;

/// What the Yukawa kernels sum per pair: factor(r) = `newton` + `alpha` (1 + r/lambda)
/// e^(-r/lambda) times Newton's 1/r^3. `newton` is 1 for the whole force and 0 for the Yukawa
/// part alone (what a closed-form bar adds to its Newton closed form).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct YukawaLaw {
    /// Weight of the Newton term: 1 (whole force) or 0 (Yukawa part only).
    pub newton: f64,
    /// alpha.
    pub alpha: f64,
    /// 1 / lambda, 1/m.
    pub inverse_range: f64,
}

impl YukawaLaw {
    /// Newton plus the Yukawa term of strength `alpha` and range `range` (m, > 0): the whole
    /// pair force.
    pub fn whole(alpha: f64, range: f64) -> Self {
        Self {
            newton: 1.0,
            alpha,
            inverse_range: 1.0 / range,
        }
    }

    /// The Yukawa term alone.
    pub fn yukawa_part(alpha: f64, range: f64) -> Self {
        Self {
            newton: 0.0,
            ..Self::whole(alpha, range)
        }
    }

    /// newton + alpha (1 + r/lambda) e^(-r/lambda) at distance `r`, m.
    #[inline(always)]
    pub fn factor(&self, r: f64) -> f64 {
        let x = r * self.inverse_range;
        self.newton + self.alpha * ((1.0 + x) * exp_neg(x))
    }

    /// [`YukawaLaw::factor`] with the standard library's exponential: the reference.
    pub fn factor_reference(&self, r: f64) -> f64 {
        let x = r * self.inverse_range;
        self.newton + self.alpha * ((1.0 + x) * (-x).exp())
    }

    /// An upper bound of |factor(r)| over all r: (1 + x) e^(-x) <= 1 for x >= 0.
    pub fn max_abs_factor(&self) -> f64 {
        self.newton.abs() + self.alpha.abs()
    }
}

/// Sources per pass of [`portable_sum_yukawa`].
const PASS: usize = 64;

/// The chunked Yukawa sum in plain Rust, in the two passes of the SIMD loops (`x86_yukawa`):
/// per block of nodes and [`PASS`] sources, first y = r log2(e) / lambda and w = m p . d / r^3
/// (exact sqrt and division), then the factor with [`exp2_neg`], lane by lane.
pub(super) fn portable_sum_yukawa(nodes: &PackedNodes, src: &Sources<'_>, law: YukawaLaw) -> f64 {
    let y_scale = law.inverse_range * std::f64::consts::LOG2_E;
    let slope = law.alpha * std::f64::consts::LN_2;
    let (mut ys, mut ws) = ([[0.0f64; LANES]; PASS], [[0.0f64; LANES]; PASS]);
    let mut total = 0.0;
    for c in 0..nodes.chunks() {
        let r = c * LANES..(c + 1) * LANES;
        let block = |v: &[f64]| -> [f64; LANES] { std::array::from_fn(|l| v[r.start + l]) };
        let (nx, ny, nz) = (block(&nodes.x), block(&nodes.y), block(&nodes.z));
        let (px, py, pz) = (block(&nodes.px), block(&nodes.py), block(&nodes.pz));
        let mut acc = [0.0f64; LANES];
        for start in (0..src.m.len()).step_by(PASS) {
            let [ex, ey, ez, m] = src.pass(start, PASS);
            let n = ex.len();
            for i in 0..n {
                for l in 0..LANES {
                    let (dx, dy, dz) = (ex[i] - nx[l], ey[i] - ny[l], ez[i] - nz[l]);
                    let r2 = dx * dx + dy * dy + dz * dz;
                    let dist = r2.sqrt();
                    ys[i][l] = dist * y_scale;
                    ws[i][l] = m[i] * (px[l] * dx + py[l] * dy + pz[l] * dz) / (r2 * dist);
                }
            }
            for (y, w) in ys[..n].iter().zip(&ws[..n]) {
                for l in 0..LANES {
                    let growth = law.alpha + slope * y[l];
                    acc[l] += w[l] * (law.newton + exp2_neg(y[l]) * growth);
                }
            }
        }
        total += reduce_lanes(acc);
    }
    total
}

/// The Yukawa sum written as the plain double loop with `f64::exp`: the reference.
pub fn modal_sum_yukawa_reference(
    nodes: &DetectorNodes,
    sources: &PointCloud,
    law: YukawaLaw,
) -> f64 {
    let mut total = 0.0;
    for n in 0..nodes.len() {
        for e in 0..sources.len() {
            let d = [
                sources.x[e] - nodes.x[n],
                sources.y[e] - nodes.y[n],
                sources.z[e] - nodes.z[n],
            ];
            let r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
            let r = r2.sqrt();
            let s = sources.m[e] * law.factor_reference(r) / (r2 * r);
            total += s * (nodes.px[n] * d[0] + nodes.py[n] * d[1] + nodes.pz[n] * d[2]);
        }
    }
    total
}

/// As `field_and_nearest_over_g` with the Yukawa factor: the field / G at `point`, kg/m^2,
/// and the smallest squared distance to a source, m^2.
pub fn field_and_nearest_over_g_yukawa(
    point: [f64; 3],
    sources: &PointCloud,
    law: YukawaLaw,
) -> ([f64; 3], f64) {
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
        let r = r2.sqrt();
        let s = sources.m[e] * law.factor(r) / (r2 * r);
        for k in 0..3 {
            g[k] += s * d[k];
        }
    }
    (g, nearest)
}

/// Field / G at `point` under the Yukawa law, kg/m^2.
pub fn field_over_g_yukawa(point: [f64; 3], sources: &PointCloud, law: YukawaLaw) -> [f64; 3] {
    field_and_nearest_over_g_yukawa(point, sources, law).0
}
