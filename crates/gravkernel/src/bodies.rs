//! Transmitter bodies: homogeneous cuboid bars and the point clouds they are split into.

use crate::error::{check_finite, check_positive, Result};
use crate::quadrature::AxisRule;
use nalgebra::{Rotation3, Vector3};

/// Point masses in a body's own frame, origin on the rotation axis, structure of arrays.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PointCloud {
    /// x coordinates, m.
    pub x: Vec<f64>,
    /// y coordinates, m.
    pub y: Vec<f64>,
    /// z coordinates, m.
    pub z: Vec<f64>,
    /// Masses, kg.
    pub m: Vec<f64>,
}

impl PointCloud {
    /// Number of point masses.
    pub fn len(&self) -> usize {
        self.m.len()
    }

    /// True when the cloud has no points.
    pub fn is_empty(&self) -> bool {
        self.m.is_empty()
    }

    /// Total mass, kg.
    pub fn total_mass(&self) -> f64 {
        self.m.iter().sum()
    }

    /// The cloud turned by `angle` (rad, counter-clockwise seen from +z) about the z axis and
    /// moved so that its origin lands on `centre`, written into `out` (reused to avoid
    /// allocating per angle).
    pub fn place_into(&self, angle: f64, centre: Vector3<f64>, out: &mut PointCloud) {
        let rotation = Rotation3::from_axis_angle(&Vector3::z_axis(), angle);
        out.x.clear();
        out.y.clear();
        out.z.clear();
        out.m.clear();
        for i in 0..self.len() {
            let p = centre + rotation * Vector3::new(self.x[i], self.y[i], self.z[i]);
            out.x.push(p.x);
            out.y.push(p.y);
            out.z.push(p.z);
            out.m.push(self.m[i]);
        }
    }
}

/// How a bar is split into point masses: one composite Gauss-Legendre rule per axis.
/// `order = 1` on every axis gives the paper's equal cells (99 x 2 x 2 = 396, App. B).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BarRule {
    /// Along the bar's length.
    pub length: AxisRule,
    /// Along its width.
    pub width: AxisRule,
    /// Along its height.
    pub height: AxisRule,
}

impl BarRule {
    /// Number of point masses this rule produces.
    pub fn points(&self) -> usize {
        self.length.points() * self.width.points() * self.height.points()
    }
}

/// A homogeneous cuboid bar turning about the vertical axis through its centre of mass.
#[derive(Debug, Clone, PartialEq)]
pub struct Bar {
    /// Length along the bar's own x axis, m.
    pub length: f64,
    /// Width (horizontal, across the length), m.
    pub width: f64,
    /// Height along z, m.
    pub height: f64,
    /// Mass, kg.
    pub mass: f64,
    /// Rotation centre along the detector axis, m.
    pub x: f64,
    /// Height of the rotation centre above the detector's axis, m.
    pub z: f64,
    /// Phase offset added to the bar's angle, rad (the paper's "bar angle difference").
    pub phase_offset: f64,
    /// Offset of the bar's centre of mass from the rotation axis in its own frame (along its
    /// length, across it), m. Non-zero values break the half-turn symmetry and give odd
    /// harmonics (paper Sec. MU: "eccentricity of 1 um").
    pub eccentricity: [f64; 2],
}

impl Bar {
    /// Checks the fields; errors name `bars[index].<field>`.
    pub fn validate(&self, index: usize) -> Result<()> {
        let f = |name: &str| format!("bars[{index}].{name}");
        check_positive(&f("length"), self.length, "m")?;
        check_positive(&f("width"), self.width, "m")?;
        check_positive(&f("height"), self.height, "m")?;
        check_positive(&f("mass"), self.mass, "kg")?;
        check_finite(&f("x"), self.x, "m")?;
        check_finite(&f("z"), self.z, "m")?;
        check_finite(&f("phase_offset_deg"), self.phase_offset, "deg")?;
        check_finite(&f("eccentricity_x"), self.eccentricity[0], "m")?;
        check_finite(&f("eccentricity_y"), self.eccentricity[1], "m")
    }

    /// True when a half turn maps the bar onto itself (no eccentricity).
    pub fn is_half_turn_symmetric(&self) -> bool {
        self.eccentricity == [0.0, 0.0]
    }

    /// Radius of the disc the bar sweeps over a full turn, m.
    pub fn swept_radius(&self) -> f64 {
        (0.5 * self.length + self.eccentricity[0].abs())
            .hypot(0.5 * self.width + self.eccentricity[1].abs())
    }

    /// z-moment of inertia about the rotation axis, kg m^2 (parallel-axis term included).
    pub fn moment_of_inertia_z(&self) -> f64 {
        let [ex, ey] = self.eccentricity;
        self.mass * ((self.length.powi(2) + self.width.powi(2)) / 12.0 + ex * ex + ey * ey)
    }

    /// The bar split into point masses in its own frame (long axis along x). Each point
    /// carries the mass of its quadrature weight, so the cloud integrates any smooth field
    /// over the bar's volume with the rule's accuracy.
    pub fn point_cloud(&self, rule: &BarRule) -> PointCloud {
        let (xs, wx) = rule.length.nodes_symmetric(0.5 * self.length);
        let (ys, wy) = rule.width.nodes_symmetric(0.5 * self.width);
        let (zs, wz) = rule.height.nodes_symmetric(0.5 * self.height);
        let density = self.mass / (self.length * self.width * self.height);
        let mut cloud = PointCloud::default();
        for (x, wxi) in xs.iter().zip(&wx) {
            for (y, wyi) in ys.iter().zip(&wy) {
                for (z, wzi) in zs.iter().zip(&wz) {
                    cloud.x.push(x + self.eccentricity[0]);
                    cloud.y.push(y + self.eccentricity[1]);
                    cloud.z.push(*z);
                    cloud.m.push(density * wxi * wyi * wzi);
                }
            }
        }
        cloud
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bar() -> Bar {
        Bar {
            length: 0.5,
            width: 0.01,
            height: 0.012,
            mass: 1.0,
            x: 0.1,
            z: 0.0,
            phase_offset: 0.0,
            eccentricity: [0.0, 0.0],
        }
    }

    #[test]
    fn cloud_keeps_mass_and_second_moments() {
        let rule = BarRule {
            length: AxisRule::new(5, 3),
            width: AxisRule::new(1, 2),
            height: AxisRule::new(1, 2),
        };
        let b = bar();
        let c = b.point_cloud(&rule);
        assert_eq!(c.len(), 60);
        assert!((c.total_mass() - 1.0).abs() < 1e-14);
        let izz: f64 = (0..c.len())
            .map(|i| c.m[i] * (c.x[i].powi(2) + c.y[i].powi(2)))
            .sum();
        assert!((izz - b.moment_of_inertia_z()).abs() < 1e-15);
    }

    #[test]
    fn placing_rotates_counter_clockwise() {
        let cloud = PointCloud {
            x: vec![1.0],
            y: vec![0.0],
            z: vec![0.0],
            m: vec![1.0],
        };
        let mut out = PointCloud::default();
        cloud.place_into(
            std::f64::consts::FRAC_PI_2,
            Vector3::new(0.5, 2.0, 0.0),
            &mut out,
        );
        assert!((out.x[0] - 0.5).abs() < 1e-15);
        assert!((out.y[0] - 3.0).abs() < 1e-15);
    }
}
