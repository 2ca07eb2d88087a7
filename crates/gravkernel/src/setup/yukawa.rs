//! The setup's Yukawa term (docs/design.md#yukawa-interaction): its `[yukawa]` table, the
//! checks of its parameters, and the shortest range the quadrature rules resolve.

use super::experiment::Setup;
use super::spec::YukawaSpec;
use crate::error::{Error, Result};
use crate::geometry::BodyShape;
use crate::numerics::quadrature::AxisRule;
use crate::numerics::resolution::{BarRule, BodyRule, DetectorModel, Resolution};

/// The shortest range a rule of point spacing h resolves is `RANGE_PER_SPACING` h: below it
/// e^(-r/lambda) falls by more than e^2 between neighbouring points, so the rule samples the
/// Yukawa term rather than integrating it (docs/design.md#yukawa-interaction).
pub const RANGE_PER_SPACING: f64 = 0.5;

/// A Yukawa term added to Newton's potential, V = -G m1 m2 / r (1 + alpha e^(-r / range)):
/// strength `alpha` (dimensionless, either sign) and range `range` = lambda, m. The pair force
/// becomes G m1 m2 / r^2 [1 + alpha (1 + r/lambda) e^(-r/lambda)].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Yukawa {
    /// Strength alpha relative to Newton's attraction.
    pub alpha: f64,
    /// Range lambda, m.
    pub range: f64,
}

impl YukawaSpec {
    /// The [`Yukawa`] this table describes (checked by [`Setup::validate`]).
    pub fn build(&self) -> Yukawa {
        Yukawa {
            alpha: self.alpha,
            range: self.range,
        }
    }

    /// The table that describes `yukawa`.
    pub fn from_yukawa(yukawa: Yukawa) -> Self {
        Self {
            alpha: yukawa.alpha,
            range: yukawa.range,
        }
    }
}

impl Yukawa {
    /// Checks that alpha is finite and the range finite and > 0 m.
    pub fn validate(&self) -> Result<()> {
        crate::error::check_finite("yukawa.alpha", self.alpha, "-")?;
        crate::error::check_positive("yukawa.range", self.range, "m")
    }
}

/// Mean point spacing of a composite rule over `size`, m.
fn spacing(size: f64, rule: &AxisRule) -> f64 {
    size / rule.points().max(1) as f64
}

/// The coarsest point spacing of a bar rule over a bar of the given sizes, m.
fn bar_spacing(size: [f64; 3], rule: &BarRule) -> f64 {
    spacing(size[0], &rule.length)
        .max(spacing(size[1], &rule.width))
        .max(spacing(size[2], &rule.height))
}

/// The coarsest point spacing of a cylinder's rule, m (a point body has none: its points are
/// the masses themselves).
fn body_spacing(shape: &BodyShape, rule: &BodyRule) -> f64 {
    match shape {
        BodyShape::Cylinder {
            radius,
            inner_radius,
            height,
            ..
        } => spacing(radius - inner_radius, &rule.radial)
            .max(std::f64::consts::TAU * radius / rule.azimuthal.max(1) as f64)
            .max(spacing(*height, &rule.height)),
        BodyShape::Sector {
            inner_radius,
            outer_radius,
            opening,
            height,
            ..
        } => {
            // The sector's angular rule has at least as many points as the azimuthal steps'
            // share of its opening (crates/gravkernel/src/geometry/sector.rs).
            let share = opening / std::f64::consts::TAU;
            let across = (rule.azimuthal as f64 * share).ceil().max(1.0);
            spacing(outer_radius - inner_radius, &rule.radial)
                .max(opening * outer_radius / across)
                .max(spacing(*height, &rule.height))
        }
        BodyShape::Parts(parts) => parts
            .iter()
            .map(|p| body_spacing(&p.shape, rule))
            .fold(0.0, f64::max),
        BodyShape::Points(_) => 0.0,
    }
}

/// The coarsest point spacing of a test mass's rule, m: along each of its own coordinates.
pub(crate) fn test_mass_spacing(
    test_mass: &crate::detector::TestMass,
    rule: &crate::numerics::DetectorRule,
) -> f64 {
    use crate::detector::TestMassShape;
    match test_mass.shape {
        TestMassShape::Cylinder { radius, length, .. } => spacing(length, &rule.length)
            .max(std::f64::consts::PI * radius / rule.width.points().max(1) as f64)
            .max(spacing(2.0 * radius, &rule.height)),
        TestMassShape::Cuboid {
            length,
            width,
            height,
        } => spacing(length, &rule.length)
            .max(spacing(width, &rule.width))
            .max(spacing(height, &rule.height)),
        TestMassShape::Sphere { radius } => spacing(radius, &rule.length)
            .max(std::f64::consts::PI * radius / rule.width.points().max(1) as f64)
            .max(std::f64::consts::TAU * radius / rule.height.points().max(1) as f64),
    }
}

impl Setup {
    /// The coarsest point spacing of the rules this setup is integrated with, m, and what it
    /// belongs to: the detector's nodes (only along the axis for the line model) and every
    /// rotor's points (a closed-form bar's Yukawa part is summed over its bar rule too).
    pub fn coarsest_spacing(&self, resolution: &Resolution) -> (f64, String) {
        let d = &self.detector;
        let rule = &resolution.detector;
        let mut coarsest = (spacing(d.length, &rule.length), "the detector".to_string());
        if resolution.model == DetectorModel::Volume {
            let across = spacing(d.width, &rule.width).max(spacing(d.height, &rule.height));
            coarsest.0 = coarsest.0.max(across);
        }
        for k in 0..self.rotor_count() {
            let h = match self.body(k) {
                Some(b) => body_spacing(&b.shape, &resolution.body),
                None => {
                    let b = &self.bars[k];
                    bar_spacing([b.length, b.width, b.height], &resolution.bar)
                }
            };
            if h > coarsest.0 {
                coarsest = (h, self.rotor_label(k));
            }
        }
        coarsest
    }

    /// Refuses a Yukawa range shorter than [`RANGE_PER_SPACING`] times the coarsest point
    /// spacing of `resolution`'s rules: they could not resolve it. Pure Newton passes.
    pub fn check_yukawa_resolution(&self, resolution: &Resolution) -> Result<()> {
        let Some(yukawa) = self.yukawa else {
            return Ok(());
        };
        let (h, what) = self.coarsest_spacing(resolution);
        check_range_resolved(yukawa, h, &what)
    }
}

/// Refuses `yukawa`'s range when below [`RANGE_PER_SPACING`] times the spacing `h` of the
/// rule of `what`.
pub(crate) fn check_range_resolved(yukawa: Yukawa, h: f64, what: &str) -> Result<()> {
    let smallest = RANGE_PER_SPACING * h;
    if yukawa.range >= smallest {
        Ok(())
    } else {
        Err(Error::OutOfRange {
            field: "yukawa.range".into(),
            value: yukawa.range,
            allowed: format!(
                "at least {smallest:.3e} m (half the point spacing {h:.3e} m of {what}'s rule; \
                 a finer resolution resolves a shorter range)"
            ),
        })
    }
}

/// The point spacing of a bar's rule, m, for callers with a bar alone.
pub(crate) fn bar_rule_spacing(size: [f64; 3], rule: &BarRule) -> f64 {
    bar_spacing(size, rule)
}

/// The point spacing of a body's rule, m, for callers with a body alone.
pub(crate) fn body_rule_spacing(shape: &BodyShape, rule: &BodyRule) -> f64 {
    body_spacing(shape, rule)
}
