//! The modal force of a bar from its closed-form field (exact prism, thin rod): the node sum
//! and the sample angles it is evaluated at (docs/design.md#exact-prism-and-thin-rod).

use super::sweep::{Engine, CLOSED_FORM_PIECE};
use std::sync::atomic::{AtomicBool, Ordering};

/// Sine and cosine of sample angle 2 pi j / n, those of j + n/2 (n even) being the exact
/// negatives of those of j. A half-turn-symmetric bar's closed-form samples a half turn apart
/// are then the same bits (its far field is even in the bar's direction), so its odd
/// harmonics are exactly zero, not the rounding of two evaluations of sin and cos.
pub(super) fn sample_sin_cos(j: usize, n: usize) -> (f64, f64) {
    if n.is_multiple_of(2) && j >= n / 2 {
        let (s, c) = sample_sin_cos(j - n / 2, n);
        return (-s, -c);
    }
    (2.0 * std::f64::consts::PI * j as f64 / n as f64).sin_cos()
}

impl Engine {
    /// The projected sum for bar `k` at `centre` turned by the angle of sine and cosine
    /// `(s, c)`, from the bar's closed-form field: each node is taken into the bar's frame, and
    /// the field back out of it. Checks `cancel` every [`CLOSED_FORM_PIECE`] nodes (the sum is
    /// then meaningless: 0).
    pub(super) fn closed_form_sum(
        &self,
        k: usize,
        centre: [f64; 3],
        (s, c): (f64, f64),
        cancel: &AtomicBool,
    ) -> f64 {
        let bar = &self.setup.bars[k];
        let model = self.resolution.bar_model;
        let nodes = &self.nodes;
        // The far-field switch per node only where a node can be far from the rod, so that the
        // paper's sweeps, all near, run the loop they always ran.
        let any_far = bar.far_field_may_apply(model, self.setup.detector.farthest_from(centre));
        // One running sum in node order, as a single `sum()` over all nodes would make. Where
        // the rod's far field applies, its part that turns is summed apart: the node terms of
        // the monopole cancel (a free-free mode ignores a uniform field and its gradient), and
        // their rounding would swamp 2 Omega far out (docs/design.md#exact-prism-and-thin-rod).
        let (mut total, mut turning) = (0.0, 0.0);
        for start in (0..nodes.len()).step_by(CLOSED_FORM_PIECE) {
            if cancel.load(Ordering::Relaxed) {
                return 0.0;
            }
            let end = (start + CLOSED_FORM_PIECE).min(nodes.len());
            if any_far {
                (total, turning) = (start..end).fold((total, turning), |acc, i| {
                    let offset = [
                        nodes.x[i] - centre[0],
                        nodes.y[i] - centre[1],
                        nodes.z[i] - centre[2],
                    ];
                    let (f, t) = bar.closed_form_field_over_g_split(model, (s, c), offset);
                    let project =
                        |g: [f64; 3]| nodes.px[i] * g[0] + nodes.py[i] * g[1] + nodes.pz[i] * g[2];
                    (acc.0 + project(f), acc.1 + project(t))
                });
                continue;
            }
            total = (start..end).fold(total, |acc, i| {
                let (dx, dy) = (nodes.x[i] - centre[0], nodes.y[i] - centre[1]);
                let p = [c * dx + s * dy, -s * dx + c * dy, nodes.z[i] - centre[2]];
                let gb = bar.closed_form_field_over_g(model, p);
                let gx = c * gb[0] - s * gb[1];
                let gy = s * gb[0] + c * gb[1];
                acc + (nodes.px[i] * gx + nodes.py[i] * gy + nodes.pz[i] * gb[2])
            });
        }
        turning + total
    }
}
