//! The gravitational field of a bare body (a bar, a cylinder with holes, a point cloud) at
//! arbitrary points: no detector and no clearance check, for users who need the field itself.

use crate::error::{Error, Result};
use crate::geometry::{Bar, Body, PointCloud};
use crate::kernel::{self, YukawaLaw};
use crate::limits::Budget;
use crate::numerics::{BarModel, Resolution};
use crate::parallel::iter::*;
use crate::setup::Yukawa;
use nalgebra::Vector3;
use std::sync::atomic::{AtomicBool, Ordering};

/// A point closer to a point mass than this many units of rounding of the coordinates
/// (relative to the size of the placed body, its centre and the point) is on the mass: the
/// field there is finite only by the accident of rounding.
const ON_A_MASS: f64 = 64.0 * f64::EPSILON;

/// What bounds a long [`body_field_limited`] call: its cost budget (in point-pair
/// interactions, as [`crate::Engine::sweep`] counts them), and a flag that stops it with
/// [`Error::Interrupted`] within a few milliseconds of being set.
#[derive(Debug, Clone, Copy, Default)]
pub struct FieldLimits<'a> {
    /// Refuses work over it before anything is computed.
    pub budget: Budget,
    /// Set from another thread (a Ctrl-C handler) to stop the call.
    pub cancel: Option<&'a AtomicBool>,
}

/// A body whose field [`body_field`] computes.
#[derive(Debug, Clone, Copy)]
pub enum FieldSource<'a> {
    /// A bar, by `resolution.bar_model`: point masses, the exact prism, or the thin rod.
    Bar(&'a Bar),
    /// A general body (cylinder with holes, point cloud), as the point masses of
    /// `resolution.body`.
    Body(&'a Body),
}

/// Gravitational acceleration (m/s^2) of `source` at `points` (m), the body turned by `angle`
/// (rad, counter-clockwise about z) about its rotation axis placed at `centre` (m), with
/// gravitational constant `g`. The bar's own `x`, `z` and the body's placement fields are not
/// used: `centre` places it. A point inside a prism gets the exact interior field; a point on a
/// point mass (up to the rounding of the coordinates) is refused with
/// [`Error::SingularFieldPoint`] naming the point. Work over the default [`Budget`] is refused
/// before it starts; [`body_field_limited`] takes another budget and a cancel flag.
pub fn body_field(
    source: FieldSource<'_>,
    resolution: &Resolution,
    g: f64,
    angle: f64,
    centre: [f64; 3],
    points: &[[f64; 3]],
) -> Result<Vec<[f64; 3]>> {
    body_field_limited(
        source,
        resolution,
        g,
        angle,
        centre,
        points,
        FieldLimits::default(),
    )
}

/// As [`body_field`], bounded by `limits`: its budget, and its cancel flag (checked between
/// pieces of a few milliseconds of work). The points are spread over the thread pool (feature
/// `parallel`); each point's sum has a fixed order, so the result does not depend on it.
pub fn body_field_limited(
    source: FieldSource<'_>,
    resolution: &Resolution,
    g: f64,
    angle: f64,
    centre: [f64; 3],
    points: &[[f64; 3]],
    limits: FieldLimits<'_>,
) -> Result<Vec<[f64; 3]>> {
    body_field_yukawa(source, resolution, g, None, angle, centre, points, limits)
}

/// As [`body_field_limited`] with the pair force of `yukawa` added to Newton's
/// (docs/design.md#yukawa-interaction; `None` is [`body_field_limited`] itself). A closed-form
/// bar's Yukawa part is summed over its bar rule; a range shorter than that rule (or the
/// body's) resolves is refused naming `yukawa.range`.
#[allow(clippy::too_many_arguments)]
pub fn body_field_yukawa(
    source: FieldSource<'_>,
    resolution: &Resolution,
    g: f64,
    yukawa: Option<Yukawa>,
    angle: f64,
    centre: [f64; 3],
    points: &[[f64; 3]],
    limits: FieldLimits<'_>,
) -> Result<Vec<[f64; 3]>> {
    let stop = AtomicBool::new(false);
    let cancel = limits.cancel.unwrap_or(&stop);
    crate::error::check_positive("gravitational_constant", g, "m^3 kg^-1 s^-2")?;
    crate::error::check_finite("angle", angle, "rad")?;
    for (q, c) in centre.iter().enumerate() {
        crate::error::check_finite(&format!("centre[{q}]"), *c, "m")?;
    }
    if let Some(i) = points.iter().position(|p| p.iter().any(|v| !v.is_finite())) {
        let v = points[i]
            .iter()
            .copied()
            .find(|v| !v.is_finite())
            .unwrap_or(f64::NAN);
        crate::error::check_finite(&format!("points[{i}]"), v, "m")?;
    }
    let (s, c) = angle.sin_cos();
    let closed_form = match source {
        FieldSource::Bar(bar) if resolution.bar_model != BarModel::Points => Some(bar),
        _ => None,
    };
    // Zero cells would give a field of exactly zero, a huge rule an abort on allocation
    // (issue 23, item 1): the rule is checked, then the cost counted, before any point mass
    // is made.
    resolution.validate()?;
    // A bare body is named `body`, not by the index of a setup it is not in.
    match source {
        FieldSource::Bar(bar) => bar.validate_as("body")?,
        FieldSource::Body(body) => body.validate_as_cancellable("body", cancel)?,
    }
    if let Some(y) = yukawa {
        y.validate()?;
        let (h, what) = match source {
            FieldSource::Bar(b) => (
                crate::setup::yukawa::bar_rule_spacing(
                    [b.length, b.width, b.height],
                    &resolution.bar,
                ),
                "the bar",
            ),
            FieldSource::Body(b) => (
                crate::setup::yukawa::body_rule_spacing(&b.shape, &resolution.body),
                "the body",
            ),
        };
        crate::setup::yukawa::check_range_resolved(y, h, what)?;
    }
    // A closed-form bar's Yukawa part is summed over its point cloud.
    let yukawa_part = match (closed_form, yukawa) {
        (Some(_), Some(y)) => Some(YukawaLaw::yukawa_part(y.alpha, y.range)),
        _ => None,
    };
    let whole = yukawa.map(|y| YukawaLaw::whole(y.alpha, y.range));
    let sources = match (source, closed_form) {
        (_, Some(_)) if yukawa_part.is_some() => {
            super::sweep::CLOSED_FORM_COST + resolution.bar.points()
        }
        (_, Some(_)) => super::sweep::CLOSED_FORM_COST,
        (FieldSource::Bar(_), None) => resolution.bar.points(),
        (FieldSource::Body(body), None) => {
            let count = body.point_count(&resolution.body);
            crate::limits::check_body_points("body", count)?;
            count
        }
    };
    let per_point = sources.max(1);
    limits.budget.check(
        points.len() as f64 * per_point as f64,
        &format!("{} point(s) x {per_point} source(s)", points.len()),
    )?;
    let cloud = match (source, closed_form) {
        (FieldSource::Bar(bar), Some(_)) if yukawa_part.is_some() => {
            bar.point_cloud(&resolution.bar)
        }
        (_, Some(_)) => PointCloud::default(),
        (FieldSource::Bar(bar), None) => bar.point_cloud(&resolution.bar),
        (FieldSource::Body(body), None) => body.point_cloud(&resolution.body),
    };
    let mut placed = PointCloud::default();
    cloud.place_into(angle, Vector3::from(centre), &mut placed);
    // The scale the rounding of a difference of coordinates is relative to.
    let extent = (0..placed.len())
        .map(|e| {
            (placed.x[e] - centre[0])
                .abs()
                .max((placed.y[e] - centre[1]).abs())
                .max((placed.z[e] - centre[2]).abs())
        })
        .fold(0.0, f64::max);
    let centre_size = centre.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let field_at = |p: &[f64; 3]| -> [f64; 3] {
        if let Some(bar) = closed_form {
            let offset = [p[0] - centre[0], p[1] - centre[1], p[2] - centre[2]];
            let mut f = bar.closed_form_field_over_g_turned(resolution.bar_model, (s, c), offset);
            if let Some(part) = yukawa_part {
                let y = kernel::field_over_g_yukawa(*p, &placed, part);
                for q in 0..3 {
                    f[q] += y[q];
                }
            }
            f.map(|x| g * x)
        } else {
            let (f, nearest) = match whole {
                None => kernel::field_and_nearest_over_g(*p, &placed),
                Some(law) => kernel::field_and_nearest_over_g_yukawa(*p, &placed, law),
            };
            let size = p.iter().fold(centre_size + extent, |a, v| a.max(v.abs()));
            if nearest.sqrt() <= ON_A_MASS * size {
                return [f64::NAN; 3]; // on a mass: refused below, naming the point
            }
            f.map(|x| g * x)
        }
    };
    // Pieces of a few milliseconds, with a look at the cancel flag before each.
    let piece = (super::sweep::TASK_INTERACTIONS / per_point).max(1);
    let values: Vec<[f64; 3]> = points
        .par_chunks(piece)
        .map(|chunk| {
            if cancel.load(Ordering::Relaxed) {
                return Err(Error::Interrupted);
            }
            Ok(chunk.iter().map(field_at).collect::<Vec<_>>())
        })
        .collect::<Result<Vec<_>>>()?
        .concat();
    if let Some(i) = values.iter().position(|v| v.iter().any(|x| !x.is_finite())) {
        return Err(Error::SingularFieldPoint {
            index: i,
            point: points[i],
        });
    }
    Ok(values)
}
