//! The Yukawa part of a closed-form bar (prism or rod): the closed forms are Newton's only, so
//! the term alpha (1 + r/lambda) e^(-r/lambda) / r^3 is summed over the bar's point cloud (its
//! bar rule) and added to the closed-form Newton sum (docs/design.md#yukawa-interaction).

use super::sweep::Engine;
use crate::detector::modes::Mode;
use crate::error::Result;
use crate::geometry::PointCloud;
use crate::kernel::{self, YukawaLaw};
use crate::limits::Budget;
use crate::numerics::resolution::Resolution;
use crate::setup::{Setup, Yukawa};
use nalgebra::Vector3;
use std::sync::atomic::{AtomicBool, Ordering};

/// The kernel laws of `yukawa`: the whole pair force (point-cloud rotors) and the Yukawa part
/// alone (closed-form bars); `None` for pure Newton.
pub(super) fn laws(yukawa: Option<Yukawa>) -> Option<(YukawaLaw, YukawaLaw)> {
    yukawa.map(|y| {
        (
            YukawaLaw::whole(y.alpha, y.range),
            YukawaLaw::yukawa_part(y.alpha, y.range),
        )
    })
}

impl Engine {
    /// The engine of an embedded (coarser) rule of the error bar: the user's resolution passed
    /// the shortest-range check, and a coarser rule's poorer Yukawa part is what the
    /// indicator is to measure, so it is not refused (docs/design.md#yukawa-interaction).
    pub(super) fn for_embedded_rule(
        setup: Setup,
        resolution: Resolution,
        mode: &Mode,
        distances: usize,
    ) -> Result<Self> {
        Self::build(
            setup,
            resolution,
            mode,
            Budget::forced(true),
            Some(distances),
            false,
        )
    }

    /// The Yukawa part of rotor `k`'s modal sum (divided by G) at `angle` about `centre`,
    /// summed over its kernel cloud placed into `placed`; 0 for pure Newton.
    pub(super) fn yukawa_part_sum(
        &self,
        k: usize,
        angle: f64,
        centre: [f64; 3],
        placed: &mut PointCloud,
        cancel: &AtomicBool,
    ) -> f64 {
        let Some((_, part)) = self.yukawa else {
            return 0.0;
        };
        self.kernel_cloud(k)
            .place_into(angle, Vector3::from(centre), placed);
        let mut total = 0.0;
        for piece in &self.packed {
            if cancel.load(Ordering::Relaxed) {
                return 0.0;
            }
            total += kernel::modal_sum_yukawa(piece, placed, part);
        }
        total
    }
}
