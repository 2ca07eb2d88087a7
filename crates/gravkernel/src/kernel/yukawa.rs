//! The Yukawa interaction: the pair force G m1 m2 r_hat / r^2 [1 + alpha (1 + r/lambda)
//! e^(-r/lambda)] (docs/design.md#yukawa-interaction), i.e. the Newton sum's factor 1/r^3 per
//! pair times [`YukawaLaw::factor`]. This file holds the law, the portable chunked sum,
//! the field of a cloud and the plain double loop the fast paths are tested against; the SIMD
//! loops are in `x86`, the exponential in `exp`.

use super::exp::exp_neg;
use super::packed::{PackedNodes, Sources};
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

/// The chunked Yukawa sum in plain Rust: the loop of `portable_sum` with the factor.
pub(super) fn portable_sum_yukawa(nodes: &PackedNodes, src: &Sources<'_>, law: YukawaLaw) -> f64 {
    super::portable::chunked_sum(nodes, src, |r2| {
        let dist = r2.sqrt();
        law.factor(dist) / (r2 * dist)
    })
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
