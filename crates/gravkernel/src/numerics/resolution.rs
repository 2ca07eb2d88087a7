//! Numerical resolution: how finely bars, bodies, the detector and the turn are sampled.
//!
//! The sampling rules of each stage live here, not beside the bodies and the detector they
//! sample, so that geometry and detector depend on numerics and never the other way round.

use super::quadrature::AxisRule;
use crate::error::{check_count, Error, Result};

pub use crate::limits::{
    MAX_ANGLES, MAX_AZIMUTHAL, MAX_BODY_POINTS, MAX_DETECTOR_NODES, MAX_INTERACTIONS_PER_DISTANCE,
};

/// How a bar is split into point masses: one composite Gauss-Legendre rule per axis.
/// `order = 1` on every axis gives the paper's equal cells (99 x 2 x 2 = 396, App. B).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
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

/// How cylinders are split into point masses: Gauss-Legendre in radius and height, equal
/// steps in azimuth (the periodic trapezoidal rule, exponentially accurate in angle).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct BodyRule {
    /// Across the radius.
    pub radial: AxisRule,
    /// Points per ring.
    pub azimuthal: usize,
    /// Along the height.
    pub height: AxisRule,
}

impl Default for BodyRule {
    fn default() -> Self {
        Self {
            radial: AxisRule::new(4, 6),
            azimuthal: 96,
            height: AxisRule::new(1, 4),
        }
    }
}

/// Which detector model the modal force is integrated over (docs/design.md#detector-and-modes).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum DetectorModel {
    /// A line mass mu = M_d / L_d on the beam's axis (the paper's 1D model, Eq. 1).
    #[cfg_attr(feature = "serde", serde(rename = "1d"))]
    Line,
    /// The beam's volume with Euler-Bernoulli kinematics (the paper's 3D model, App. B).
    #[cfg_attr(feature = "serde", serde(rename = "3d"))]
    Volume,
}

/// How the detector is sampled: composite Gauss-Legendre along each axis. The width and height
/// rules are ignored by the line model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct DetectorRule {
    /// Along the beam, x.
    pub length: AxisRule,
    /// Across the width, y.
    pub width: AxisRule,
    /// Across the height, z.
    pub height: AxisRule,
}

/// How bars are integrated (docs/design.md#transmitters).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum BarModel {
    /// Point masses at the nodes of the bar rule (the paper's method, App. B).
    #[default]
    Points,
    /// The exact closed-form field of the homogeneous cuboid (Nagy et al. 2000).
    Prism,
    /// The closed-form field of a thin rod on the bar's axis (cheap, ignores the cross-section).
    Rod,
}

/// Everything that sets the numerical error.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Resolution {
    /// How each bar is split into point masses.
    pub bar: BarRule,
    /// How the detector is sampled.
    pub detector: DetectorRule,
    /// 1D line or 3D volume detector.
    pub model: DetectorModel,
    /// Angle samples over one full turn (docs/design.md#harmonics), 64 by default.
    pub angles: usize,
    /// Use the half-turn symmetry of a symmetric bar: sample half a turn and repeat it.
    pub half_turn_symmetry: bool,
    /// Point masses, exact prism or thin rod for the bars (other bodies are point clouds).
    #[cfg_attr(feature = "serde", serde(default))]
    pub bar_model: BarModel,
    /// How discs and cylinders are split into point masses.
    #[cfg_attr(feature = "serde", serde(default))]
    pub body: BodyRule,
}

impl Resolution {
    /// The paper's resolution (App. B): 396 equal cells per bar (99 x 2 x 2), 64 angles, and a
    /// 3D detector of 576 Gauss-Legendre nodes (36 cells x 4 along x, 2 x 2 across).
    pub const fn paper() -> Self {
        Self {
            bar: BarRule {
                length: AxisRule::new(99, 1),
                width: AxisRule::new(2, 1),
                height: AxisRule::new(2, 1),
            },
            detector: DetectorRule {
                length: AxisRule::new(36, 4),
                width: AxisRule::new(1, 2),
                height: AxisRule::new(1, 2),
            },
            model: DetectorModel::Volume,
            angles: 64,
            half_turn_symmetry: true,
            bar_model: BarModel::Points,
            body: BodyRule {
                radial: AxisRule::new(4, 6),
                azimuthal: 96,
                height: AxisRule::new(1, 4),
            },
        }
    }

    /// The default: Gauss-Legendre throughout, 3D, converged to better than 1e-4 relative in
    /// Gamma for the paper's setup from d0 = 0.29 m outwards (checked by the convergence tests).
    pub const fn converged() -> Self {
        Self {
            bar: BarRule {
                length: AxisRule::new(10, 6),
                width: AxisRule::new(1, 3),
                height: AxisRule::new(1, 3),
            },
            detector: DetectorRule {
                length: AxisRule::new(16, 6),
                width: AxisRule::new(1, 3),
                height: AxisRule::new(1, 3),
            },
            model: DetectorModel::Volume,
            angles: 64,
            half_turn_symmetry: true,
            bar_model: BarModel::Points,
            body: BodyRule {
                radial: AxisRule::new(4, 6),
                azimuthal: 96,
                height: AxisRule::new(1, 4),
            },
        }
    }

    /// The default for a rigid test mass (docs/design.md#rigid-test-masses): 10 Gauss-Legendre
    /// points along each of the test mass's own coordinates (1000 nodes), rotor parts at
    /// 4 radial x 16 azimuthal x 4 height points, and 32 angles: the LIGO calibrator's 2f and
    /// 3f forces to about 1e-9, with an error bar that shows it. The bar shows where a setup
    /// needs more (a rotor close to the test mass).
    pub const fn test_mass() -> Self {
        Self {
            bar: Self::converged().bar,
            detector: DetectorRule {
                length: AxisRule::new(1, 10),
                width: AxisRule::new(1, 10),
                height: AxisRule::new(1, 10),
            },
            model: DetectorModel::Volume,
            angles: 32,
            half_turn_symmetry: true,
            bar_model: BarModel::Points,
            body: BodyRule {
                radial: AxisRule::new(1, 4),
                azimuthal: 16,
                height: AxisRule::new(1, 4),
            },
        }
    }

    /// Detector nodes this resolution produces.
    pub fn detector_nodes(&self) -> usize {
        match self.model {
            DetectorModel::Line => self.detector.length.points(),
            DetectorModel::Volume => {
                self.detector.length.points()
                    * self.detector.width.points()
                    * self.detector.height.points()
            }
        }
    }

    /// Checks every count and refuses work that would exhaust memory or run for hours.
    pub fn validate(&self) -> Result<()> {
        self.bar.length.validate("resolution.bar.length")?;
        self.bar.width.validate("resolution.bar.width")?;
        self.bar.height.validate("resolution.bar.height")?;
        self.detector
            .length
            .validate("resolution.detector.length")?;
        self.detector.width.validate("resolution.detector.width")?;
        self.detector
            .height
            .validate("resolution.detector.height")?;
        check_count("resolution.angles", self.angles, 2, MAX_ANGLES)?;
        self.body.radial.validate("resolution.body.radial")?;
        self.body.height.validate("resolution.body.height")?;
        check_count(
            "resolution.body.azimuthal",
            self.body.azimuthal,
            1,
            MAX_AZIMUTHAL,
        )?;
        let bar_points = self.bar.points();
        let body_points =
            self.body.radial.points() * self.body.azimuthal * self.body.height.points();
        let nodes = self.detector_nodes();
        // Hard caps: they bound memory (each point mass is 32 bytes, copied once per thread
        // when placed), so unlike the time budget (limits::Budget) no `force` lifts them.
        for (what, count, unit, cap) in [
            (
                "resolution.bar",
                bar_points,
                "point masses per bar",
                MAX_BODY_POINTS,
            ),
            (
                "resolution.body",
                body_points,
                "point masses per cylinder",
                MAX_BODY_POINTS,
            ),
            ("resolution.detector", nodes, "nodes", MAX_DETECTOR_NODES),
        ] {
            if count > cap {
                return Err(Error::TooLarge {
                    what: what.into(),
                    estimate: format!("{count} {unit}"),
                    limit: format!("{cap} (a memory cap, which force does not lift)"),
                });
            }
        }
        let interactions = bar_points as f64 * nodes as f64 * self.angles as f64;
        if interactions > MAX_INTERACTIONS_PER_DISTANCE {
            return Err(Error::TooLarge {
                what: "resolution".into(),
                estimate: format!("{interactions:.2e} interactions per bar and distance"),
                limit: format!(
                    "{MAX_INTERACTIONS_PER_DISTANCE:.0e} (hours of work, which force does not lift)"
                ),
            });
        }
        Ok(())
    }
}

impl Default for Resolution {
    fn default() -> Self {
        Self::converged()
    }
}
