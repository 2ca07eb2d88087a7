//! Cylinders and annuli with holes (the rotors of Newtonian calibrators): their checks and
//! their split into point masses.

use super::cloud::PointCloud;
use super::hole_overlap;
use crate::error::{check_finite, check_positive, Error, Result};
use crate::limits::{MAX_BODY_POINTS, MAX_HOLES, MIN_HOLE_POINTS};
use crate::numerics::{AxisRule, BodyRule};
use std::sync::atomic::AtomicBool;

/// A cylindrical hole through a disc, parallel to its axis, empty or filled with another
/// material (the rotors of Newtonian calibrators).
#[derive(Debug, Clone, PartialEq)]
pub struct Hole {
    /// Hole radius, m.
    pub radius: f64,
    /// Distance of the hole's axis from the disc's axis, m.
    pub distance: f64,
    /// Angle of the hole's centre in the disc's frame, counter-clockwise from its x axis, rad.
    pub angle: f64,
    /// Density of what fills the hole, kg/m^3 (0 for an empty hole).
    pub fill_density: f64,
}

/// The fields of [`BodyShape::Cylinder`](super::BodyShape::Cylinder), borrowed.
#[derive(Debug, Clone, Copy)]
pub(super) struct Cylinder<'a> {
    pub radius: &'a f64,
    pub inner_radius: &'a f64,
    pub height: &'a f64,
    pub density: &'a f64,
    pub holes: &'a [Hole],
}

impl Cylinder<'_> {
    /// Checks the disc and its holes; errors name `<name>.<field>` (`bodies[i]` in a setup).
    /// The overlap check of many holes stops with [`Error::Interrupted`] soon after `cancel`
    /// is set.
    pub fn validate_as(&self, name: &str, cancel: &AtomicBool) -> Result<()> {
        let Cylinder {
            radius,
            inner_radius,
            height,
            density,
            holes,
        } = *self;
        let f = |field: &str| format!("{name}.{field}");
        check_positive(&f("radius"), *radius, "m")?;
        check_positive(&f("height"), *height, "m")?;
        check_positive(&f("density"), *density, "kg/m^3")?;
        if !(inner_radius.is_finite() && *inner_radius >= 0.0 && inner_radius < radius) {
            return Err(Error::OutOfRange {
                field: f("inner_radius"),
                value: *inner_radius,
                allowed: format!("finite, >= 0 and below the radius {radius} m"),
            });
        }
        if holes.len() > MAX_HOLES {
            return Err(Error::OutOfRange {
                field: f("holes"),
                value: holes.len() as f64,
                allowed: format!(
                    "at most {MAX_HOLES} holes (each is at least {MIN_HOLE_POINTS} point masses, \
                     and a body at most {MAX_BODY_POINTS})"
                ),
            });
        }
        for (h, hole) in holes.iter().enumerate() {
            let g = |field: &str| format!("{name}.holes[{h}].{field}");
            check_positive(&g("radius"), hole.radius, "m")?;
            check_finite(&g("angle_deg"), hole.angle, "deg")?;
            if !(hole.fill_density.is_finite() && hole.fill_density >= 0.0) {
                return Err(Error::OutOfRange {
                    field: g("fill_density"),
                    value: hole.fill_density,
                    allowed: "finite and >= 0 kg/m^3".into(),
                });
            }
            let inside = hole.distance - hole.radius >= *inner_radius
                && hole.distance + hole.radius <= *radius;
            if !(hole.distance.is_finite() && inside) {
                return Err(Error::OutOfRange {
                    field: g("distance"),
                    value: hole.distance,
                    allowed: format!(
                        "such that the hole lies within the disc ({inner_radius} + {r} to {radius} - {r} m)",
                        r = hole.radius
                    ),
                });
            }
        }
        // Overlapping holes would remove the shared material twice.
        if let Some(overlap) = hole_overlap::first_overlap(holes, *radius, cancel)? {
            let (h, e, gap) = (overlap.later, overlap.earlier, overlap.gap);
            return Err(Error::OutOfRange {
                field: format!("{name}.holes[{h}].distance"),
                value: holes[h].distance,
                allowed: format!(
                    "such that hole {h} does not overlap hole {e} (they overlap by {:.6} m)",
                    -gap
                ),
            });
        }
        Ok(())
    }

    /// Point masses of [`Cylinder::point_cloud`] under `rule`, its holes included, counted
    /// without building them (saturating: the count is compared with a cap).
    pub fn point_count(&self, rule: &BodyRule) -> usize {
        ring_point_count(rule).saturating_add(
            self.holes
                .len()
                .saturating_mul(ring_point_count(&hole_rule(rule))),
        )
    }

    /// The disc as point masses in its own frame: the full annulus, then each hole as a
    /// cylinder of (fill - disc) density.
    pub fn point_cloud(&self, rule: &BodyRule) -> PointCloud {
        let Cylinder {
            radius,
            inner_radius,
            height,
            density,
            holes,
        } = *self;
        let mut cloud = PointCloud::default();
        ring_points(
            &mut cloud,
            [0.0, 0.0],
            *inner_radius,
            *radius,
            *height,
            *density,
            0.0,
            rule,
        );
        let hole_rule = hole_rule(rule);
        for hole in holes {
            let centre = [
                hole.distance * hole.angle.cos(),
                hole.distance * hole.angle.sin(),
            ];
            // A hole is the disc minus its material plus the fill: a cylinder of
            // (fill - disc) density, negative for an empty hole.
            ring_points(
                &mut cloud,
                centre,
                0.0,
                hole.radius,
                *height,
                hole.fill_density - density,
                0.0,
                &hole_rule,
            );
        }
        cloud
    }
}

/// The rule of each hole: one radial cell of at least 4 points, a quarter of the disc's
/// azimuthal steps (at least 16), the disc's height rule. So a hole is at least
/// [`MIN_HOLE_POINTS`] point masses.
fn hole_rule(rule: &BodyRule) -> BodyRule {
    BodyRule {
        radial: AxisRule::new(1, rule.radial.order.max(4)),
        azimuthal: (rule.azimuthal / 4).max(16),
        height: rule.height,
    }
}

/// Points of one annulus under `rule` (saturating: the count is compared with a cap).
fn ring_point_count(rule: &BodyRule) -> usize {
    rule.radial
        .cells
        .saturating_mul(rule.radial.order)
        .saturating_mul(rule.azimuthal.max(1))
        .saturating_mul(rule.height.cells.saturating_mul(rule.height.order))
}

/// Adds the points of an annulus (inner..outer radius, `height`, `density`) centred at
/// `centre` in the xy plane to `cloud`; `phase` turns the azimuthal grid.
#[allow(clippy::too_many_arguments)]
fn ring_points(
    cloud: &mut PointCloud,
    centre: [f64; 2],
    inner: f64,
    outer: f64,
    height: f64,
    density: f64,
    phase: f64,
    rule: &BodyRule,
) {
    let (rs, wr) = rule.radial.nodes_on(inner, outer);
    let (zs, wz) = rule.height.nodes_symmetric(0.5 * height);
    let n = rule.azimuthal.max(1);
    let dtheta = 2.0 * std::f64::consts::PI / n as f64;
    for (r, wri) in rs.iter().zip(&wr) {
        for j in 0..n {
            let theta = phase + dtheta * j as f64;
            for (z, wzi) in zs.iter().zip(&wz) {
                cloud.x.push(centre[0] + r * theta.cos());
                cloud.y.push(centre[1] + r * theta.sin());
                cloud.z.push(*z);
                // Area element r dr dtheta.
                cloud.m.push(density * r * wri * dtheta * wzi);
            }
        }
    }
}
