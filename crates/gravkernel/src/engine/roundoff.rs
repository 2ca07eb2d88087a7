//! The round-off scale of the angular samples: how far from the exact sum of its own quadrature
//! each sample of the modal force can be after floating-point summation (docs/design.md,
//! "Error model"). The numerical error bar of a sweep combines it with the discretisation
//! indicators; it is what makes far-field results (the n = 2 force falls as d0^-6 while the
//! terms of the sum fall as d0^-2) recognisable as noise.

use super::sweep::Engine;
use crate::error::{Error, Result};
use crate::geometry::PointCloud;
use crate::kernel::{self, LANES};
use crate::parallel::iter::*;
use nalgebra::Vector3;
use std::sync::atomic::{AtomicBool, Ordering};

/// Angles (as fractions of the computed range) at which the magnitude sum is taken: the sum of
/// |terms| is positive and varies slowly with the angle, so its larger value at two angles a
/// quarter of a turn apart (half the computed range of a half-turn-symmetric rotor) stands
/// in for all of them.
const PROBES: usize = 2;

/// Sources the magnitudes are summed over, at most: every k-th point of a larger cloud, its
/// masses scaled to the cloud's total. The magnitudes are smooth sums of positive terms, so
/// a subsample estimates them well, at a few per cent of one angle sample's cost.
const MAGNITUDE_SOURCES: usize = 32;

/// Per-term relative error of one interaction: the coordinate differences, r^2, r^3, the
/// division (or the refined reciprocal square root) and the projection each round once.
const TERM_ROUNDINGS: f64 = 3.0;

impl Engine {
    /// Per distance and rotor: a statistical bound on the round-off of one angular sample of
    /// the modal force, N (`[i][k]`).
    ///
    /// The sample is summed lane by lane (one lane per node, `s` sources each), then block by
    /// block (the kernel's `term_magnitudes` replays that summation with magnitudes at the
    /// sample's angle). Rounding errors are half an ulp, independent from one operation to
    /// the next, so their r.m.s. adds in quadrature: each term rounds a few times (coordinates,
    /// r^2, r^3, the division, the projection), each lane's partial sums grow to its
    /// magnitude A_n over `s` additions (r.m.s. A_n sqrt(s / 3) / 2 ulps), and the `b` block
    /// totals add at most the peak partial sum P each. The bound is
    /// G eps (3 |A|_2 + sqrt(s / 3) / 2 |A|_2 + sqrt(b) / 2 P), |A|_2 the root sum of squares
    /// of the lanes' magnitudes; a closed-form rotor is bounded from the same point cloud.
    pub fn sample_roundoff(&self, distances: &[f64], cancel: &AtomicBool) -> Result<Vec<Vec<f64>>> {
        let rotors = self.setup.rotor_count();
        let computed = self.computed_angles();
        let tasks: Vec<(usize, usize, usize)> = (0..distances.len())
            .flat_map(|i| (0..rotors).flat_map(move |k| (0..PROBES).map(move |p| (i, k, p))))
            .collect();
        let g = self.setup.gravitational_constant;
        let n = self.resolution.angles;
        let blocks = self.nodes.len().div_ceil(LANES) as f64;
        let bounds: Vec<f64> = tasks
            .par_iter()
            .map_init(
                || (PointCloud::default(), PointCloud::default()),
                |(placed, sample), &(i, k, p)| {
                    let j = p * computed[k] / PROBES;
                    let angle = 2.0 * std::f64::consts::PI * j as f64 / n as f64;
                    let centre = self.setup.centre(k, distances[i]);
                    // The cloud the sample sums (folded where that is exact): the bound is
                    // of that summation, lane by lane.
                    let cloud = self.kernel_cloud(k);
                    cloud.place_into(angle, Vector3::from(centre), placed);
                    subsample(placed, sample);
                    let placed = &*sample;
                    let (mut squares, mut peak) = (0.0f64, 0.0f64);
                    for piece in &self.packed {
                        if cancel.load(Ordering::Relaxed) {
                            return 0.0;
                        }
                        let t = kernel::term_magnitudes(piece, placed);
                        squares += t.lane_norm * t.lane_norm;
                        // Pieces are added in order: |running total| <= the sum of their peaks.
                        peak += t.peak_partial;
                    }
                    let depth = (cloud.len() as f64 / 3.0).sqrt() / 2.0;
                    let lanes = squares.sqrt() * (TERM_ROUNDINGS + depth);
                    // Under a Yukawa law each term is the Newton term times a factor of size
                    // at most |newton| + |alpha| ((1 + x) e^(-x) <= 1), computed to a few ulp
                    // (one rounding more per term, inside TERM_ROUNDINGS' margin):
                    // the Newton bound scaled by it bounds the sum
                    // (docs/design.md#yukawa-interaction).
                    let scale = self.yukawa.map_or(1.0, |(whole, _)| whole.max_abs_factor());
                    scale * g * f64::EPSILON * (lanes + blocks.sqrt() / 2.0 * peak)
                },
            )
            .collect();
        if cancel.load(Ordering::Relaxed) {
            return Err(Error::Interrupted);
        }
        let mut out = vec![vec![0.0f64; rotors]; distances.len()];
        for (t, &(i, k, _)) in tasks.iter().enumerate() {
            out[i][k] = out[i][k].max(bounds[t]);
        }
        if let Some(row) = out.iter().position(|r| r.iter().any(|v| !v.is_finite())) {
            return Err(Error::NonFinite(format!(
                "the round-off scale at d0 = {} m is not finite",
                distances[row]
            )));
        }
        Ok(out)
    }

    /// Angle samples computed per rotor (the rest repeat them by half-turn symmetry).
    pub fn computed_angle_counts(&self) -> Vec<usize> {
        self.computed_angles()
    }
}

/// Every k-th point of `cloud` into `out` (at most [`MAGNITUDE_SOURCES`]), masses scaled so
/// that the subsample's total is the cloud's.
fn subsample(cloud: &PointCloud, out: &mut PointCloud) {
    let stride = cloud.len().div_ceil(MAGNITUDE_SOURCES).max(1);
    out.x.clear();
    out.y.clear();
    out.z.clear();
    out.m.clear();
    for e in (0..cloud.len()).step_by(stride) {
        out.x.push(cloud.x[e]);
        out.y.push(cloud.y[e]);
        out.z.push(cloud.z[e]);
        out.m.push(cloud.m[e]);
    }
    let total: f64 = cloud.m.iter().sum();
    let kept: f64 = out.m.iter().sum();
    if kept != 0.0 {
        let scale = total / kept;
        out.m.iter_mut().for_each(|m| *m *= scale);
    }
}
