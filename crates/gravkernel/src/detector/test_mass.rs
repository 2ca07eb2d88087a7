//! A rigid test mass: a calibrator's suspended mirror, or any rigid detector whose six
//! rigid-body motions are its generalised coordinates (docs/design.md#rigid-test-masses).
//!
//! It is centred at the origin with its axis along x, the sensing axis. Its quadrature is
//! Gauss-Legendre in the shape's own coordinates, mapped so that the integrand stays analytic
//! on the whole domain (no kinks at the flats, no square-root edge at the rim): the error then
//! falls geometrically with the order, and the engine's error bar can see it fall.

use super::coordinates::GeneralisedNodes;
use crate::error::{check_positive, Error, Result};
use crate::numerics::quadrature::AxisRule;
use crate::numerics::resolution::DetectorRule;

/// The shape of a [`TestMass`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TestMassShape {
    /// A cylinder with its axis along x, optionally with two flats: vertical planes parallel
    /// to the axis at y = +-sqrt(R^2 - (w/2)^2), w the chord width of each flat.
    Cylinder {
        /// Radius R, m.
        radius: f64,
        /// Length along the axis (x), m.
        length: f64,
        /// Chord width w of each flat, m; `None` for a round cylinder.
        flat_width: Option<f64>,
    },
    /// A cuboid: `length` along x, `width` along y, `height` along z, m.
    Cuboid {
        /// Size along x, m.
        length: f64,
        /// Size along y, m.
        width: f64,
        /// Size along z, m.
        height: f64,
    },
    /// A sphere of `radius`, m.
    Sphere {
        /// Radius, m.
        radius: f64,
    },
}

/// The rule the moments of inertia are integrated with: fine enough that they are exact to
/// rounding for every shape (the integrands are polynomials in the mapped coordinates, but
/// for the factor cos^2 phi of the cylinder's map, whose Gauss-Legendre error at 4 x 12 is
/// far below 1e-16).
const INERTIA_RULE: AxisRule = AxisRule::new(4, 12);

/// A homogeneous rigid test mass: its shape and total mass.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TestMass {
    /// The shape, centred at the origin with its axis along x.
    pub shape: TestMassShape,
    /// Total mass, kg (kept when flats are cut: the density follows from the cut volume).
    pub mass: f64,
}

/// Names of the six rigid-body coordinates, in the order the engine returns them: the force
/// components, then the torque about the centre of mass.
pub const RIGID_COORDINATES: [&str; 6] = [
    "force_x", "force_y", "force_z", "torque_x", "torque_y", "torque_z",
];

impl TestMass {
    /// Checks every field; errors name `detector.<field>`.
    pub fn validate(&self) -> Result<()> {
        check_positive("detector.mass", self.mass, "kg")?;
        match self.shape {
            TestMassShape::Cylinder {
                radius,
                length,
                flat_width,
            } => {
                check_positive("detector.radius", radius, "m")?;
                check_positive("detector.length", length, "m")?;
                if let Some(w) = flat_width {
                    if !(w.is_finite() && w > 0.0 && w < 2.0 * radius) {
                        return Err(Error::OutOfRange {
                            field: "detector.flat_width".into(),
                            value: w,
                            allowed: format!(
                                "finite, > 0 m and below the diameter 2 radius = {} m",
                                2.0 * radius
                            ),
                        });
                    }
                }
            }
            TestMassShape::Cuboid {
                length,
                width,
                height,
            } => {
                check_positive("detector.length", length, "m")?;
                check_positive("detector.width", width, "m")?;
                check_positive("detector.height", height, "m")?;
            }
            TestMassShape::Sphere { radius } => check_positive("detector.radius", radius, "m")?,
        }
        Ok(())
    }

    /// The shape's name in setup files: `cylinder`, `cuboid` or `sphere`.
    pub fn shape_name(&self) -> &'static str {
        match self.shape {
            TestMassShape::Cylinder { .. } => "cylinder",
            TestMassShape::Cuboid { .. } => "cuboid",
            TestMassShape::Sphere { .. } => "sphere",
        }
    }

    /// Half the angle phi_h of the cylinder's cross-section map, y = R sin phi with
    /// |phi| <= phi_h: pi/2 for a round cylinder, asin(h / R) with flats at y = +-h.
    fn half_angle(radius: f64, flat_width: Option<f64>) -> f64 {
        match flat_width {
            None => 0.5 * std::f64::consts::PI,
            Some(w) => {
                let h = (radius * radius - 0.25 * w * w).sqrt();
                (h / radius).asin()
            }
        }
    }

    /// Volume, m^3, in closed form (a round cylinder less its two circular segments).
    pub fn volume(&self) -> f64 {
        match self.shape {
            TestMassShape::Cylinder {
                radius,
                length,
                flat_width,
            } => {
                // Area of the section: integral of 2 R cos phi * R cos phi dphi over |phi| <= phi_h.
                let p = Self::half_angle(radius, flat_width);
                radius * radius * (2.0 * p + (2.0 * p).sin()) * length
            }
            TestMassShape::Cuboid {
                length,
                width,
                height,
            } => length * width * height,
            TestMassShape::Sphere { radius } => 4.0 / 3.0 * std::f64::consts::PI * radius.powi(3),
        }
    }

    /// Density of the homogeneous body, kg/m^3.
    pub fn density(&self) -> f64 {
        self.mass / self.volume()
    }

    /// Quadrature points (x, y, z) and volume weights (m^3) of the body under `rule`, whose
    /// three axis rules act on the shape's own coordinates:
    /// - cylinder: `length` on x; `width` on phi (y = R sin phi, |phi| <= phi_h); `height` on
    ///   t in [-1, 1] (z = R cos phi t); the volume element is R^2 cos^2 phi dx dphi dt;
    /// - cuboid: `length`, `width`, `height` on x, y, z;
    /// - sphere: `length` on r, `width` on u = cos(theta), and as many equal steps in azimuth
    ///   as `height` has points (the periodic trapezoid); the element is r^2 dr du dazimuth.
    ///
    /// The cylinder's and cuboid's point sets are symmetric under x -> -x, y -> -y and
    /// z -> -z, bit for bit; the sphere's up to rounding of its azimuths.
    pub fn volume_points(&self, rule: &DetectorRule) -> Vec<([f64; 3], f64)> {
        let mut out =
            Vec::with_capacity(rule.length.points() * rule.width.points() * rule.height.points());
        match self.shape {
            TestMassShape::Cylinder {
                radius,
                length,
                flat_width,
            } => {
                let (xs, wx) = rule.length.nodes_symmetric(0.5 * length);
                let (ps, wp) = rule
                    .width
                    .nodes_symmetric(Self::half_angle(radius, flat_width));
                let (ts, wt) = rule.height.nodes_symmetric(1.0);
                for (x, wxi) in xs.iter().zip(&wx) {
                    for (p, wpi) in ps.iter().zip(&wp) {
                        let (s, c) = p.sin_cos();
                        let (y, half_chord) = (radius * s, radius * c);
                        for (t, wti) in ts.iter().zip(&wt) {
                            let w = wxi * wpi * wti * half_chord * half_chord;
                            out.push(([*x, y, half_chord * t], w));
                        }
                    }
                }
            }
            TestMassShape::Cuboid {
                length,
                width,
                height,
            } => {
                let (xs, wx) = rule.length.nodes_symmetric(0.5 * length);
                let (ys, wy) = rule.width.nodes_symmetric(0.5 * width);
                let (zs, wz) = rule.height.nodes_symmetric(0.5 * height);
                for (x, wxi) in xs.iter().zip(&wx) {
                    for (y, wyi) in ys.iter().zip(&wy) {
                        for (z, wzi) in zs.iter().zip(&wz) {
                            out.push(([*x, *y, *z], wxi * wyi * wzi));
                        }
                    }
                }
            }
            TestMassShape::Sphere { radius } => {
                let (rs, wr) = rule.length.nodes_on(0.0, radius);
                let (us, wu) = rule.width.nodes_symmetric(1.0);
                // The azimuth is periodic: equal steps (the trapezoid) converge geometrically
                // where Gauss-Legendre's end points would waste its order.
                let steps = rule.height.points();
                let step = 2.0 * std::f64::consts::PI / steps as f64;
                for (r, wri) in rs.iter().zip(&wr) {
                    for (u, wui) in us.iter().zip(&wu) {
                        let sin_theta = (1.0 - u * u).max(0.0).sqrt();
                        for j in 0..steps {
                            let (s, c) = (step * (j as f64 + 0.5)).sin_cos();
                            let p = [r * sin_theta * c, r * sin_theta * s, r * u];
                            out.push((p, wri * wui * step * r * r));
                        }
                    }
                }
            }
        }
        out
    }

    /// The six rigid-body coordinates on the quadrature points of `rule`: for a point of mass
    /// dm = rho dV at r, the force coordinates project g on dm e_x, dm e_y, dm e_z, and the
    /// torque coordinates on dm (r x g)_k, so that tau = sum dm r x g about the centre of mass
    /// (docs/design.md#rigid-test-masses). The masses are scaled so that they sum to the
    /// given mass exactly: the monopole is exact, and what the rule misses is its error.
    pub fn coordinates(&self, rule: &DetectorRule) -> GeneralisedNodes {
        let points = self.volume_points(rule);
        let volume: f64 = points.iter().map(|(_, w)| w).sum();
        let rho = self.mass / volume;
        let mut nodes = GeneralisedNodes::with_coordinates(&RIGID_COORDINATES);
        for ([x, y, z], w) in points {
            let m = rho * w;
            // (r x g)_x = y g_z - z g_y, (r x g)_y = z g_x - x g_z, (r x g)_z = x g_y - y g_x.
            nodes.push(
                [x, y, z],
                &[
                    [m, 0.0, 0.0],
                    [0.0, m, 0.0],
                    [0.0, 0.0, m],
                    [0.0, -m * z, m * y],
                    [m * z, 0.0, -m * x],
                    [-m * y, m * x, 0.0],
                ],
            );
        }
        nodes
    }

    /// Principal moments of inertia about the centre of mass (I_xx, I_yy, I_zz), kg m^2: the
    /// axes of the shape are its principal axes (each shape is symmetric under every axis
    /// reflection).
    pub fn moments_of_inertia(&self) -> [f64; 3] {
        let rule = DetectorRule {
            length: INERTIA_RULE,
            width: INERTIA_RULE,
            height: INERTIA_RULE,
        };
        let points = self.volume_points(&rule);
        let volume: f64 = points.iter().map(|(_, w)| w).sum();
        let rho = self.mass / volume;
        let mut i = [0.0; 3];
        for ([x, y, z], w) in points {
            let m = rho * w;
            i[0] += m * (y * y + z * z);
            i[1] += m * (x * x + z * z);
            i[2] += m * (x * x + y * y);
        }
        i
    }

    /// Half extents of the test mass's bounding box (x, y, z), m: a rotor that stays out of
    /// this box over its whole turn cannot touch the test mass.
    pub fn half_extents(&self) -> [f64; 3] {
        match self.shape {
            TestMassShape::Cylinder {
                radius,
                length,
                flat_width,
            } => {
                let y = radius * Self::half_angle(radius, flat_width).sin();
                [0.5 * length, y, radius]
            }
            TestMassShape::Cuboid {
                length,
                width,
                height,
            } => [0.5 * length, 0.5 * width, 0.5 * height],
            TestMassShape::Sphere { radius } => [radius; 3],
        }
    }

    /// The largest distance from `point` of a point of the test mass, m.
    pub fn farthest_from(&self, point: [f64; 3]) -> f64 {
        let e = self.half_extents();
        let far = |k: usize| point[k].abs() + e[k];
        (far(0).powi(2) + far(1).powi(2) + far(2).powi(2)).sqrt()
    }
}
