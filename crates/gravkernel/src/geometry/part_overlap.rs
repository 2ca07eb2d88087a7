//! Refusal of a rotor whose parts overlap: two parts that share volume would count its mass
//! twice (docs/design.md#rotors-of-calibrators).
//!
//! Each part's quadrature points that lie in its own solid are tested against every other
//! part's solid, in that part's own frame. A part inside another's empty hole or bore does not
//! overlap it; a filled hole is solid. Point-mass parts have no volume and overlap nothing.

use super::body::{Body, BodyShape};
use super::cloud::PointCloud;
use crate::error::{Error, Result};
use crate::numerics::{AxisRule, BodyRule};
use std::sync::atomic::{AtomicBool, Ordering};

/// A coarse rule: interior points enough to see a part placed inside another.
fn probe_rule() -> BodyRule {
    BodyRule {
        radial: AxisRule::new(1, 3),
        azimuthal: 16,
        height: AxisRule::new(1, 3),
    }
}

/// Refuses `parts` of the rotor `name` when one part's interior reaches into another's solid.
pub(super) fn check_parts_apart(parts: &[Body], name: &str, cancel: &AtomicBool) -> Result<()> {
    let rule = probe_rule();
    let clouds: Vec<PointCloud> = parts
        .iter()
        .map(|p| {
            let mut placed = PointCloud::default();
            p.point_cloud(&rule).place_into(
                p.phase_offset,
                nalgebra::Vector3::new(p.x, p.y, p.z),
                &mut placed,
            );
            placed
        })
        .collect();
    for (i, a) in parts.iter().enumerate() {
        for (j, cloud) in clouds.iter().enumerate() {
            if i == j {
                continue;
            }
            if cancel.load(Ordering::Relaxed) {
                return Err(Error::Interrupted);
            }
            // Only points of part j's own solid: a holed disc's cloud also holds the
            // negative masses of its empty holes, where another part may sit.
            let inside = (0..cloud.len()).any(|n| {
                let q = [cloud.x[n], cloud.y[n], cloud.z[n]];
                cloud.m[n] != 0.0 && contains(&parts[j], q) && contains(a, q)
            });
            if inside {
                let (first, second) = (i.min(j), i.max(j));
                return Err(Error::Invalid {
                    field: format!("{name}.parts[{second}]"),
                    reason: format!(
                        "it overlaps {name}.parts[{first}]: parts may not share volume (its \
                         mass would count twice); a part inside another's empty hole is fine"
                    ),
                });
            }
        }
    }
    Ok(())
}

/// True when the rotor-frame point `p` lies inside the solid of `part` (placed by its x, y, z
/// and turned by its phase offset).
fn contains(part: &Body, p: [f64; 3]) -> bool {
    let (s, c) = (-part.phase_offset).sin_cos();
    let (dx, dy) = (p[0] - part.x, p[1] - part.y);
    let (x, y, z) = (c * dx - s * dy, s * dx + c * dy, p[2] - part.z);
    match &part.shape {
        BodyShape::Cylinder {
            radius,
            inner_radius,
            height,
            holes,
            ..
        } => {
            let r = x.hypot(y);
            if z.abs() >= 0.5 * height || r >= *radius || r <= *inner_radius {
                return false;
            }
            // Inside an empty hole is outside the solid; a filled hole is solid.
            !holes.iter().any(|h| {
                h.fill_density == 0.0
                    && (x - h.distance * h.angle.cos()).hypot(y - h.distance * h.angle.sin())
                        < h.radius
            })
        }
        BodyShape::Sector {
            inner_radius,
            outer_radius,
            opening,
            height,
            ..
        } => {
            let r = x.hypot(y);
            z.abs() < 0.5 * height
                && r > *inner_radius
                && r < *outer_radius
                && y.atan2(x).abs() < 0.5 * opening
        }
        BodyShape::Points(_) | BodyShape::Parts(_) => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Hole;

    fn cylinder(x: f64, y: f64, radius: f64, holes: Vec<Hole>) -> Body {
        Body {
            shape: BodyShape::Cylinder {
                radius,
                inner_radius: 0.0,
                height: 0.05,
                density: 19_000.0,
                holes,
            },
            x,
            y,
            z: 0.0,
            phase_offset: 0.0,
        }
    }

    fn check(parts: &[Body]) -> Result<()> {
        check_parts_apart(parts, "bodies[0]", &AtomicBool::new(false))
    }

    #[test]
    fn overlapping_cylinders_are_refused_naming_both() {
        let err = check(&[
            cylinder(0.0, 0.0, 0.02, vec![]),
            cylinder(0.03, 0.0, 0.02, vec![]),
        ])
        .unwrap_err()
        .to_string();
        assert!(
            err.contains("bodies[0].parts[1]") && err.contains("parts[0]"),
            "{err}"
        );
        // Apart, and touching: fine.
        check(&[
            cylinder(0.0, 0.0, 0.02, vec![]),
            cylinder(0.05, 0.0, 0.02, vec![]),
        ])
        .unwrap();
        check(&[
            cylinder(0.0, 0.0, 0.02, vec![]),
            cylinder(0.04, 0.0, 0.02, vec![]),
        ])
        .unwrap();
    }

    #[test]
    fn a_part_in_an_empty_hole_is_fine_in_a_filled_one_not() {
        let hole = |fill: f64| Hole {
            radius: 0.021,
            distance: 0.06,
            angle: 0.0,
            fill_density: fill,
        };
        let holder = |fill: f64| cylinder(0.0, 0.0, 0.13, vec![hole(fill)]);
        check(&[holder(0.0), cylinder(0.06, 0.0, 0.02, vec![])]).unwrap();
        assert!(check(&[holder(19_000.0), cylinder(0.06, 0.0, 0.02, vec![])]).is_err());
        // Beside the hole, in the disc's material.
        assert!(check(&[holder(0.0), cylinder(-0.06, 0.0, 0.02, vec![])]).is_err());
    }

    #[test]
    fn sectors_half_a_turn_apart_are_apart() {
        let sector = |phase: f64| Body {
            shape: BodyShape::Sector {
                inner_radius: 0.055,
                outer_radius: 0.19,
                opening: std::f64::consts::FRAC_PI_4,
                height: 0.052,
                density: 2800.0,
            },
            x: 0.0,
            y: 0.0,
            z: 0.0,
            phase_offset: phase,
        };
        check(&[sector(0.0), sector(std::f64::consts::PI)]).unwrap();
        assert!(check(&[sector(0.0), sector(0.5)]).is_err());
        // A cylinder in the sector's bore, inside its inner radius: apart.
        check(&[sector(0.0), cylinder(0.0, 0.0, 0.05, vec![])]).unwrap();
    }
}
