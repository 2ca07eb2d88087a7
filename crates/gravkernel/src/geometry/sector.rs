//! Annular sectors (the rotors of Virgo's Newtonian calibrator): their checks and their
//! split into point masses.

use super::cloud::PointCloud;
use crate::error::{check_positive, Error, Result};
use crate::numerics::{AxisRule, BodyRule};

/// The fields of [`BodyShape::Sector`](super::BodyShape::Sector), borrowed.
#[derive(Debug, Clone, Copy)]
pub(super) struct Sector {
    pub inner_radius: f64,
    pub outer_radius: f64,
    pub opening: f64,
    pub height: f64,
    pub density: f64,
}

/// Largest Gauss-Legendre order across the opening; more points come as more cells.
const ANGULAR_ORDER: usize = 8;

impl Sector {
    /// Checks the sector; errors name `<name>.<field>`.
    pub fn validate_as(&self, name: &str) -> Result<()> {
        let f = |field: &str| format!("{name}.{field}");
        check_positive(&f("radius"), self.outer_radius, "m")?;
        check_positive(&f("height"), self.height, "m")?;
        check_positive(&f("density"), self.density, "kg/m^3")?;
        if !(self.inner_radius.is_finite()
            && self.inner_radius >= 0.0
            && self.inner_radius < self.outer_radius)
        {
            return Err(Error::OutOfRange {
                field: f("inner_radius"),
                value: self.inner_radius,
                allowed: format!("finite, >= 0 and below the radius {} m", self.outer_radius),
            });
        }
        let full = 2.0 * std::f64::consts::PI;
        if !(self.opening.is_finite() && self.opening > 0.0 && self.opening <= full) {
            return Err(Error::OutOfRange {
                field: f("opening_angle_deg"),
                value: self.opening.to_degrees(),
                allowed: "finite, > 0 and at most 360 deg".into(),
            });
        }
        Ok(())
    }

    /// The Gauss-Legendre rule across the opening: as many points as the body rule's
    /// azimuthal steps give the opening's share of a turn, at least `ANGULAR_ORDER`.
    fn angular_rule(&self, rule: &BodyRule) -> AxisRule {
        let share = self.opening / (2.0 * std::f64::consts::PI);
        let points = ((rule.azimuthal as f64 * share).ceil() as usize).max(ANGULAR_ORDER);
        AxisRule::new(points.div_ceil(ANGULAR_ORDER), ANGULAR_ORDER)
    }

    /// Point masses of [`Sector::point_cloud`], counted without building them (saturating).
    pub fn point_count(&self, rule: &BodyRule) -> usize {
        rule.radial
            .points()
            .saturating_mul(self.angular_rule(rule).points())
            .saturating_mul(rule.height.points())
    }

    /// The sector as point masses in its own frame, its opening centred on +x: Gauss-Legendre
    /// in radius, angle and height, with the area element r dr dtheta.
    pub fn point_cloud(&self, rule: &BodyRule) -> PointCloud {
        let (rs, wr) = rule.radial.nodes_on(self.inner_radius, self.outer_radius);
        let (ts, wt) = self.angular_rule(rule).nodes_symmetric(0.5 * self.opening);
        let (zs, wz) = rule.height.nodes_symmetric(0.5 * self.height);
        let mut cloud = PointCloud::default();
        for (r, wri) in rs.iter().zip(&wr) {
            for (t, wti) in ts.iter().zip(&wt) {
                let (s, c) = t.sin_cos();
                for (z, wzi) in zs.iter().zip(&wz) {
                    cloud.x.push(r * c);
                    cloud.y.push(r * s);
                    cloud.z.push(*z);
                    cloud.m.push(self.density * r * wri * wti * wzi);
                }
            }
        }
        cloud
    }
}
