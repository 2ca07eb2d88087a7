//! A test-mass setup: a rigid test mass and the rotors beside it (docs/design.md#rigid-test-masses),
//! its checks, and its setup file, the same tables as a beam's with `[detector] kind = "test-mass"`.

use super::experiment::G_CODATA_2018;
use super::spec::{BodySpec, DetectorSpec, SetupSpec, YukawaSpec};
use super::yukawa::Yukawa;
use crate::detector::{TestMass, TestMassShape};
use crate::error::{check_positive, Error, Result};
use crate::geometry::Body;
use std::sync::atomic::AtomicBool;

/// A rigid test mass, centred at the origin with its axis along x, and its rotors: rotor k's
/// axis stands at (x, d0 + y, z) from its own keys and the distance d0, as on a beam's setup.
#[derive(Debug, Clone, PartialEq)]
pub struct TestMassSetup {
    /// The test mass.
    pub test_mass: TestMass,
    /// The rotors.
    pub bodies: Vec<Body>,
    /// Gravitational constant, m^3 kg^-1 s^-2.
    pub gravitational_constant: f64,
    /// A Yukawa term added to Newton's law; `None` is pure Newton.
    pub yukawa: Option<Yukawa>,
}

impl TestMassSetup {
    /// Checks every field; errors name the field. The overlap check of many holes stops with
    /// [`Error::Interrupted`] soon after `cancel` is set.
    pub fn validate_cancellable(&self, cancel: &AtomicBool) -> Result<()> {
        self.test_mass.validate()?;
        check_positive(
            "gravitational_constant",
            self.gravitational_constant,
            "m^3 kg^-1 s^-2",
        )?;
        if let Some(yukawa) = self.yukawa {
            yukawa.validate()?;
        }
        if self.bodies.is_empty() {
            return Err(Error::OutOfRange {
                field: "bodies".into(),
                value: 0.0,
                allowed: "at least one body (a test-mass setup takes its rotors as [[bodies]])"
                    .into(),
            });
        }
        crate::limits::check_rotor_count(self.bodies.len())?;
        for (i, body) in self.bodies.iter().enumerate() {
            body.validate_cancellable(i, cancel)?;
        }
        for i in 0..self.bodies.len() {
            for j in i + 1..self.bodies.len() {
                let (a, b) = (&self.bodies[i], &self.bodies[j]);
                let ((a_lo, a_hi), (b_lo, b_hi)) = (a.z_extent(), b.z_extent());
                let z_overlap = a.z + a_lo <= b.z + b_hi && b.z + b_lo <= a.z + a_hi;
                let gap = (a.x - b.x).hypot(a.y - b.y) - a.swept_radius() - b.swept_radius();
                if z_overlap && gap <= 0.0 {
                    return Err(Error::BodiesOverlap {
                        body: format!("bodies[{i}]"),
                        other: format!("bodies[{j}]"),
                        gap,
                    });
                }
            }
        }
        Ok(())
    }

    /// As [`TestMassSetup::validate_cancellable`], without a way to stop.
    pub fn validate(&self) -> Result<()> {
        self.validate_cancellable(&AtomicBool::new(false))
    }

    /// Number of rotors.
    pub fn rotor_count(&self) -> usize {
        self.bodies.len()
    }

    /// `bodies[k]`.
    pub fn rotor_label(&self, k: usize) -> String {
        format!("bodies[{k}]")
    }

    /// Axis of rotor `k` at distance `d0`: (x, d0 + y, z), m.
    pub fn centre(&self, k: usize, d0: f64) -> [f64; 3] {
        let b = &self.bodies[k];
        [b.x, d0 + b.y, b.z]
    }

    /// Phase offset of rotor `k`, rad.
    pub fn phase_offset(&self, k: usize) -> f64 {
        self.bodies[k].phase_offset
    }

    /// Smallest d0 at which rotor `k` clears the test mass over its whole turn, m: its swept
    /// cylinder (swept radius, z extent) must stay out of the test mass's bounding box, whose
    /// footprint in the horizontal plane is the test mass's own for a cylinder on its axis
    /// and for a cuboid. A rotor above or below the box never touches it (-inf). This is the
    /// bound for a rotor on the +y side; [`TestMassSetup::check_distance`] checks either side.
    pub fn min_distance(&self, k: usize) -> f64 {
        let b = &self.bodies[k];
        let [ex, ey, ez] = self.test_mass.half_extents();
        let (lo, hi) = b.z_extent();
        if b.z + lo > ez || b.z + hi < -ez {
            return f64::NEG_INFINITY;
        }
        let swept = b.swept_radius();
        let dx = (b.x.abs() - ex).max(0.0);
        if dx > swept {
            return f64::NEG_INFINITY;
        }
        ey + (swept * swept - dx * dx).sqrt() - b.y
    }

    /// Largest d0 at which rotor `k`, offset along -y past the test mass, clears it on the
    /// other side (0 when no d0 > 0 does).
    pub fn clear_below(&self, k: usize) -> f64 {
        let b = &self.bodies[k];
        let [ex, ey, ez] = self.test_mass.half_extents();
        let (lo, hi) = b.z_extent();
        let swept = b.swept_radius();
        let dx = (b.x.abs() - ex).max(0.0);
        if b.z + lo > ez || b.z + hi < -ez || dx > swept {
            return 0.0;
        }
        (-ey - (swept * swept - dx * dx).sqrt() - b.y).max(0.0)
    }

    /// Gap between rotor `k`'s swept cylinder and the test mass's bounding box at `d0`, m
    /// (negative: they overlap; infinite: the rotor passes above or below the box).
    pub fn clearance(&self, k: usize, d0: f64) -> f64 {
        let b = &self.bodies[k];
        let [ex, ey, ez] = self.test_mass.half_extents();
        let (lo, hi) = b.z_extent();
        if b.z + lo > ez || b.z + hi < -ez {
            return f64::INFINITY;
        }
        let [cx, cy, _] = self.centre(k, d0);
        let dx = (cx.abs() - ex).max(0.0);
        let dy = (cy.abs() - ey).max(0.0);
        dx.hypot(dy) - b.swept_radius()
    }

    /// Refuses a distance that is not finite and > 0, or at which a rotor would touch the
    /// test mass in any part of its turn (on either side of it).
    pub fn check_distance(&self, d0: f64) -> Result<()> {
        check_positive("d0", d0, "m")?;
        if d0 > crate::limits::MAX_D0 {
            return Err(Error::OutOfRange {
                field: "d0".into(),
                value: d0,
                allowed: format!("at most {:e} m", crate::limits::MAX_D0),
            });
        }
        for k in 0..self.bodies.len() {
            let clearance = self.clearance(k, d0);
            if clearance.is_nan() || clearance <= 0.0 {
                return Err(Error::Collision {
                    body: self.rotor_label(k),
                    other: "the test mass".into(),
                    d0,
                    clearance,
                    min_d0: self.min_distance(k).max(0.0),
                    clear_below: self.clear_below(k),
                });
            }
        }
        Ok(())
    }
}

impl DetectorSpec {
    /// Refuses each key of `present` that is given although it does not apply to `kind`.
    pub(super) fn check_kind_keys(&self, kind: &str, present: &[(&str, bool)]) -> Result<()> {
        match present.iter().find(|(_, given)| *given) {
            Some((key, _)) => Err(Error::SetupFile(format!(
                "[detector]: `{key}` does not apply to kind = \"{kind}\""
            ))),
            None => Ok(()),
        }
    }

    /// The test mass this table describes (kind = "test-mass"); not yet validated.
    fn build_test_mass(&self) -> Result<TestMass> {
        let need = |v: Option<f64>, key: &str, shape: &str| {
            v.ok_or_else(|| {
                Error::SetupFile(format!(
                    "[detector]: a test mass of shape = \"{shape}\" needs `{key}`"
                ))
            })
        };
        self.check_kind_keys(
            "test-mass",
            &[
                ("bending_stiffness", self.bending_stiffness.is_some()),
                ("youngs_modulus", self.youngs_modulus.is_some()),
                ("quality_factor", self.quality_factor.is_some()),
                ("resonance_frequency", self.resonance_frequency.is_some()),
            ],
        )?;
        let shape_name = self.shape.as_deref().ok_or_else(|| {
            Error::SetupFile(
                "[detector]: kind = \"test-mass\" needs `shape` (\"cylinder\", \"cuboid\" or \"sphere\")"
                    .into(),
            )
        })?;
        let shape = match shape_name {
            "cylinder" => {
                self.check_kind_keys(
                    "test-mass cylinder",
                    &[("width", self.width.is_some()), ("height", self.height.is_some())],
                )?;
                TestMassShape::Cylinder {
                    radius: need(self.radius, "radius", shape_name)?,
                    length: need(self.length, "length", shape_name)?,
                    flat_width: self.flat_width,
                }
            }
            "cuboid" => {
                self.check_kind_keys(
                    "test-mass cuboid",
                    &[("radius", self.radius.is_some()), ("flat_width", self.flat_width.is_some())],
                )?;
                TestMassShape::Cuboid {
                    length: need(self.length, "length", shape_name)?,
                    width: need(self.width, "width", shape_name)?,
                    height: need(self.height, "height", shape_name)?,
                }
            }
            "sphere" => {
                self.check_kind_keys(
                    "test-mass sphere",
                    &[
                        ("length", self.length.is_some()),
                        ("width", self.width.is_some()),
                        ("height", self.height.is_some()),
                        ("flat_width", self.flat_width.is_some()),
                    ],
                )?;
                TestMassShape::Sphere {
                    radius: need(self.radius, "radius", shape_name)?,
                }
            }
            other => {
                return Err(Error::SetupFile(format!(
                    "[detector].shape = \"{other}\" is not allowed: use \"cylinder\", \"cuboid\" or \"sphere\""
                )))
            }
        };
        Ok(TestMass {
            shape,
            mass: self.mass,
        })
    }

    /// The table that describes `test_mass`.
    fn from_test_mass(test_mass: &TestMass) -> Self {
        let mut spec = DetectorSpec {
            kind: Some("test-mass".into()),
            shape: Some(test_mass.shape_name().into()),
            length: None,
            width: None,
            height: None,
            radius: None,
            flat_width: None,
            mass: test_mass.mass,
            bending_stiffness: None,
            youngs_modulus: None,
            quality_factor: None,
            resonance_frequency: None,
        };
        match test_mass.shape {
            TestMassShape::Cylinder {
                radius,
                length,
                flat_width,
            } => {
                spec.radius = Some(radius);
                spec.length = Some(length);
                spec.flat_width = flat_width;
            }
            TestMassShape::Cuboid {
                length,
                width,
                height,
            } => {
                spec.length = Some(length);
                spec.width = Some(width);
                spec.height = Some(height);
            }
            TestMassShape::Sphere { radius } => spec.radius = Some(radius),
        }
        spec
    }
}

impl SetupSpec {
    /// True when the `[detector]` table is a test mass (`kind = "test-mass"`).
    pub fn is_test_mass(&self) -> bool {
        self.detector.kind.as_deref() == Some("test-mass")
    }

    /// Turns a test-mass spec into a validated [`TestMassSetup`].
    pub fn build_test_mass(&self) -> Result<TestMassSetup> {
        self.build_test_mass_cancellable(&AtomicBool::new(false))
    }

    /// As [`SetupSpec::build_test_mass`], stopping with [`Error::Interrupted`] soon after
    /// `cancel` is set.
    pub fn build_test_mass_cancellable(&self, cancel: &AtomicBool) -> Result<TestMassSetup> {
        match self.detector.kind.as_deref() {
            Some("test-mass") => {}
            other => {
                return Err(Error::Invalid {
                    field: "detector.kind".into(),
                    reason: format!(
                        "{} is not a test mass: use kind = \"test-mass\"",
                        other.unwrap_or("beam (the default)")
                    ),
                })
            }
        }
        if !self.bars.is_empty() {
            return Err(Error::Invalid {
                field: "bars".into(),
                reason: "a test-mass setup takes its rotors as [[bodies]], not [[bars]]".into(),
            });
        }
        if self.misalignment_deg != 0.0 {
            return Err(Error::Invalid {
                field: "misalignment_deg".into(),
                reason: "applies to a beam's transmitter line only; place each rotor with its \
                         x, y, z"
                    .into(),
            });
        }
        let setup = TestMassSetup {
            test_mass: self.detector.build_test_mass()?,
            bodies: self
                .bodies
                .iter()
                .enumerate()
                .map(|(i, b)| b.build(i))
                .collect::<Result<_>>()?,
            gravitational_constant: self.gravitational_constant.unwrap_or(G_CODATA_2018),
            yukawa: self.yukawa.as_ref().map(YukawaSpec::build),
        };
        setup.validate_cancellable(cancel)?;
        Ok(setup)
    }

    /// The spec that describes a test-mass setup.
    pub fn from_test_mass_setup(setup: &TestMassSetup) -> Self {
        Self {
            gravitational_constant: Some(setup.gravitational_constant),
            misalignment_deg: 0.0,
            detector: DetectorSpec::from_test_mass(&setup.test_mass),
            bars: Vec::new(),
            bodies: setup.bodies.iter().map(BodySpec::from_body).collect(),
            yukawa: setup.yukawa.map(YukawaSpec::from_yukawa),
        }
    }
}
