//! The parts of a rotor grouped into copies of one another turned about the rotor's axis
//! (docs/design.md#rigid-test-masses, "Congruent parts").
//!
//! A calibrator's rotor repeats its masses: LIGO's five tungsten cylinders are two copies at
//! one radius (180 degrees apart) and three at another (120 degrees apart). A copy turned by
//! delta about the rotor's axis sees at rotor angle phi what the first sees at phi + delta, so
//! its Fourier coefficients are the first's times e^(i n delta): an engine sums one part of
//! each group over the turn and multiplies, instead of summing every part.

use super::body::{Body, BodyShape};
use super::cloud::PointCloud;
use crate::numerics::BodyRule;

/// Relative tolerance, against the rotor's size, within which two parts' positions agree.
const SAME_PLACE: f64 = 1e-12;

/// Parts of one rotor that are copies of one part turned about the rotor's axis.
#[derive(Debug, Clone, PartialEq)]
pub struct PartOrbit {
    /// The first part's point masses in the rotor's frame.
    pub cloud: PointCloud,
    /// The turn of each copy from the first about the rotor's axis, rad (the first's is 0).
    pub turns: Vec<f64>,
}

impl Body {
    /// The body's parts grouped into [`PartOrbit`]s; a body without parts is one group of
    /// one. The parts that have no copy are gathered into one group of one, their clouds in
    /// the parts' order (so a rotor without copies is its own [`Body::point_cloud`], summed
    /// and bounded as a whole); it comes first. The groups' clouds and turns together are
    /// the body: every part is in exactly one group.
    pub fn part_orbits(&self, rule: &BodyRule) -> Vec<PartOrbit> {
        let BodyShape::Parts(parts) = &self.shape else {
            return vec![PartOrbit {
                cloud: self.point_cloud(rule),
                turns: vec![0.0],
            }];
        };
        let scale = self.swept_radius().max(f64::MIN_POSITIVE);
        let mut grouped = vec![false; parts.len()];
        let mut orbits = Vec::new();
        let mut singles = Vec::new();
        for (i, first) in parts.iter().enumerate() {
            if grouped[i] {
                continue;
            }
            grouped[i] = true;
            let mut turns = vec![0.0];
            for (j, other) in parts.iter().enumerate().skip(i + 1) {
                if grouped[j] {
                    continue;
                }
                if let Some(turn) = turn_between(first, other, scale) {
                    grouped[j] = true;
                    turns.push(turn);
                }
            }
            let mut cloud = PointCloud::default();
            let centre = nalgebra::Vector3::new(first.x, first.y, first.z);
            first
                .point_cloud(rule)
                .place_into(first.phase_offset, centre, &mut cloud);
            if turns.len() == 1 {
                singles.push(cloud);
            } else {
                orbits.push(PartOrbit { cloud, turns });
            }
        }
        if !singles.is_empty() {
            let mut cloud = PointCloud::default();
            for single in singles {
                cloud.x.extend_from_slice(&single.x);
                cloud.y.extend_from_slice(&single.y);
                cloud.z.extend_from_slice(&single.z);
                cloud.m.extend_from_slice(&single.m);
            }
            orbits.insert(
                0,
                PartOrbit {
                    cloud,
                    turns: vec![0.0],
                },
            );
        }
        orbits
    }
}

/// True for a shape that a turn about its own axis maps onto itself: a cylinder or annulus
/// without holes (its azimuthal rule is then turned with it, an equally exact rule).
fn is_axisymmetric(shape: &BodyShape) -> bool {
    matches!(shape, BodyShape::Cylinder { holes, .. } if holes.is_empty())
}

/// The turn about the rotor's axis that carries part `a` onto part `b`, if one does.
fn turn_between(a: &Body, b: &Body, scale: f64) -> Option<f64> {
    let close = |u: f64, v: f64| (u - v).abs() <= SAME_PLACE * scale;
    if a.shape != b.shape || !close(a.z, b.z) {
        return None;
    }
    let (ra, rb) = (a.x.hypot(a.y), b.x.hypot(b.y));
    if !close(ra, rb) {
        return None;
    }
    let own = b.phase_offset - a.phase_offset;
    if close(ra, 0.0) {
        // Both on the axis: the part's own turn is the whole turn.
        return Some(if is_axisymmetric(&a.shape) { 0.0 } else { own });
    }
    let turn = b.y.atan2(b.x) - a.y.atan2(a.x);
    if is_axisymmetric(&a.shape) {
        return Some(turn);
    }
    // A part that is not round must also be turned by the same angle about its own axis.
    let mismatch = (own - turn).rem_euclid(std::f64::consts::TAU);
    let mismatch = mismatch.min(std::f64::consts::TAU - mismatch);
    // The mismatch moves the part's points by up to its own swept radius times the angle.
    (mismatch * a.swept_radius() <= SAME_PLACE * scale).then_some(turn)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cylinder_at(x: f64, y: f64, phase: f64, holes: Vec<crate::geometry::Hole>) -> Body {
        Body {
            shape: BodyShape::Cylinder {
                radius: 0.02,
                inner_radius: 0.0,
                height: 0.05,
                density: 19_000.0,
                holes,
            },
            x,
            y,
            z: 0.0,
            phase_offset: phase,
        }
    }

    fn rotor(parts: Vec<Body>) -> Body {
        Body {
            shape: BodyShape::Parts(parts),
            x: 0.0,
            y: 0.0,
            z: 0.0,
            phase_offset: 0.0,
        }
    }

    fn sector(phase: f64) -> Body {
        Body {
            shape: BodyShape::Sector {
                inner_radius: 0.05,
                outer_radius: 0.19,
                opening: std::f64::consts::FRAC_PI_4,
                height: 0.05,
                density: 2800.0,
            },
            x: 0.0,
            y: 0.0,
            z: 0.0,
            phase_offset: phase,
        }
    }

    #[test]
    fn ligo_like_rotor_is_two_orbits() {
        let (r1, r2) = (0.06, 0.105);
        let at = |r: f64, deg: f64| {
            let a = deg.to_radians();
            cylinder_at(r * a.cos(), r * a.sin(), 0.0, vec![])
        };
        let body = rotor(vec![
            at(r1, 0.0),
            at(r1, 180.0),
            at(r2, 0.0),
            at(r2, 120.0),
            at(r2, -120.0),
        ]);
        let orbits = body.part_orbits(&BodyRule::default());
        assert_eq!(orbits.len(), 2);
        assert_eq!(orbits[0].turns.len(), 2);
        assert!((orbits[0].turns[1] - std::f64::consts::PI).abs() < 1e-12);
        assert_eq!(orbits[1].turns.len(), 3);
        assert!((orbits[1].turns[1] - 120f64.to_radians()).abs() < 1e-12);
        assert!((orbits[1].turns[2] + 120f64.to_radians()).abs() < 1e-12);
        // Together they hold every point mass.
        let points: usize = orbits.iter().map(|o| o.cloud.len() * o.turns.len()).sum();
        assert_eq!(points, body.point_cloud(&BodyRule::default()).len());
    }

    #[test]
    fn different_parts_stay_apart() {
        let mut other = cylinder_at(-0.06, 0.0, 0.0, vec![]);
        other.z = 0.01;
        let body = rotor(vec![cylinder_at(0.06, 0.0, 0.0, vec![]), other]);
        let orbits = body.part_orbits(&BodyRule::default());
        // Parts without copies are one group: the whole rotor, point for point.
        assert_eq!(orbits.len(), 1);
        assert_eq!(orbits[0].turns, vec![0.0]);
        assert_eq!(orbits[0].cloud, body.point_cloud(&BodyRule::default()));
        // A different radius; a pair beside them is its own group, after the single.
        let body = rotor(vec![
            cylinder_at(0.06, 0.0, 0.0, vec![]),
            cylinder_at(-0.07, 0.0, 0.0, vec![]),
            cylinder_at(0.0, 0.1, 0.0, vec![]),
            cylinder_at(0.0, -0.1, 0.0, vec![]),
        ]);
        let orbits = body.part_orbits(&BodyRule::default());
        assert_eq!(orbits.len(), 2);
        assert_eq!(orbits[0].turns, vec![0.0]);
        assert_eq!(orbits[1].turns.len(), 2);
        let points: usize = orbits.iter().map(|o| o.cloud.len() * o.turns.len()).sum();
        assert_eq!(points, body.point_cloud(&BodyRule::default()).len());
    }

    #[test]
    fn a_part_that_is_not_round_must_turn_with_its_place() {
        let hole = crate::geometry::Hole {
            radius: 0.005,
            distance: 0.01,
            angle: 0.0,
            fill_density: 0.0,
        };
        let holed = |x: f64, phase: f64| cylinder_at(x, 0.0, phase, vec![hole.clone()]);
        let pi = std::f64::consts::PI;
        // Turned by pi in place and about its own axis: one orbit.
        let body = rotor(vec![holed(0.06, 0.0), holed(-0.06, pi)]);
        let orbits = body.part_orbits(&BodyRule::default());
        assert_eq!(orbits.len(), 1);
        // Its turned cloud is the copy's, point for point.
        let mut turned = PointCloud::default();
        orbits[0]
            .cloud
            .place_into(orbits[0].turns[1], nalgebra::Vector3::zeros(), &mut turned);
        let mut copy = PointCloud::default();
        let b = holed(-0.06, pi);
        b.point_cloud(&BodyRule::default()).place_into(
            b.phase_offset,
            nalgebra::Vector3::new(b.x, b.y, b.z),
            &mut copy,
        );
        for i in 0..copy.len() {
            assert!((turned.x[i] - copy.x[i]).abs() < 1e-15);
            assert!((turned.y[i] - copy.y[i]).abs() < 1e-15);
        }
        // Moved but not turned about its own axis: no copies.
        let body = rotor(vec![holed(0.06, 0.0), holed(-0.06, 0.0)]);
        let orbits = body.part_orbits(&BodyRule::default());
        assert_eq!((orbits.len(), orbits[0].turns.len()), (1, 1));
        // Sectors on the axis, half a turn apart (Virgo's rotor): one orbit.
        let orbits = rotor(vec![sector(0.0), sector(pi)]).part_orbits(&BodyRule::default());
        assert_eq!(orbits.len(), 1);
        assert_eq!(orbits[0].turns, vec![0.0, pi]);
    }

    #[test]
    fn a_body_without_parts_is_one_orbit_of_itself() {
        let body = cylinder_at(0.0, 0.0, 0.0, vec![]);
        let orbits = body.part_orbits(&BodyRule::default());
        assert_eq!(orbits.len(), 1);
        assert_eq!(orbits[0].turns, vec![0.0]);
        assert_eq!(orbits[0].cloud, body.point_cloud(&BodyRule::default()));
    }
}
