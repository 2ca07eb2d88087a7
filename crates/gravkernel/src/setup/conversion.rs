//! From a setup file's spec to the validated [`Setup`] the engine uses, and back: degrees to
//! radians, the stiffness from Young's modulus, G's default, and a body's table to its shape.

use super::experiment::{Setup, G_CODATA_2018};
use super::spec::{BarSpec, BodySpec, DetectorSpec, HoleSpec, SetupSpec, YukawaSpec};
use crate::detector::FreeFreeBeam;
use crate::error::{Error, Result};
use crate::geometry::{Bar, Body, BodyShape, Hole, PointCloud};
use std::sync::atomic::AtomicBool;

impl BarSpec {
    /// The bar this table describes (degrees to radians); not yet validated.
    pub fn build(&self) -> Bar {
        Bar {
            length: self.length,
            width: self.width,
            height: self.height,
            mass: self.mass,
            x: self.x,
            z: self.z,
            phase_offset: self.phase_offset_deg.to_radians(),
            eccentricity: [self.eccentricity_x, self.eccentricity_y],
        }
    }
}

impl BodySpec {
    /// The body this table describes; errors name `bodies[index]`. Not yet validated
    /// ([`Body::validate`] checks the fields).
    pub fn build(&self, index: usize) -> Result<Body> {
        self.build_named(&format!("bodies[{index}]"))
    }

    /// As [`BodySpec::build`], errors naming `name` (`bodies[0].parts[1]` for a part).
    pub fn build_named(&self, name: &str) -> Result<Body> {
        let need = |v: Option<f64>, key: &str| {
            v.ok_or_else(|| {
                Error::SetupFile(format!("{name}: kind = \"{}\" needs `{key}`", self.kind))
            })
        };
        let forbid = |present: bool, key: &str| {
            if present {
                Err(Error::SetupFile(format!(
                    "{name}: `{key}` does not apply to kind = \"{}\"",
                    self.kind
                )))
            } else {
                Ok(())
            }
        };
        let points_given = !self.masses.is_empty() || !self.x_points.is_empty();
        if self.kind != "sector" {
            forbid(self.opening_angle_deg.is_some(), "opening_angle_deg")?;
        }
        if self.kind != "parts" {
            forbid(!self.parts.is_empty(), "parts")?;
        }
        let shape = match self.kind.as_str() {
            "sector" => {
                forbid(points_given, "x_points/masses")?;
                forbid(!self.holes.is_empty(), "holes")?;
                BodyShape::Sector {
                    inner_radius: self.inner_radius.unwrap_or(0.0),
                    outer_radius: need(self.radius, "radius")?,
                    opening: need(self.opening_angle_deg, "opening_angle_deg")?.to_radians(),
                    height: need(self.height, "height")?,
                    density: need(self.density, "density")?,
                }
            }
            "parts" => {
                forbid(points_given, "x_points/masses")?;
                forbid(!self.holes.is_empty(), "holes")?;
                forbid(
                    self.radius.is_some() || self.density.is_some() || self.height.is_some(),
                    "radius/height/density",
                )?;
                BodyShape::Parts(
                    self.parts
                        .iter()
                        .enumerate()
                        .map(|(j, p)| p.build_named(&format!("{name}.parts[{j}]")))
                        .collect::<Result<_>>()?,
                )
            }
            "cylinder" => {
                forbid(points_given, "x_points/masses")?;
                BodyShape::Cylinder {
                    radius: need(self.radius, "radius")?,
                    inner_radius: self.inner_radius.unwrap_or(0.0),
                    height: need(self.height, "height")?,
                    density: need(self.density, "density")?,
                    holes: self
                        .holes
                        .iter()
                        .map(|h| Hole {
                            radius: h.radius,
                            distance: h.distance,
                            angle: h.angle_deg.to_radians(),
                            fill_density: h.fill_density,
                        })
                        .collect(),
                }
            }
            "points" => {
                forbid(self.radius.is_some() || self.density.is_some(), "radius/density")?;
                forbid(!self.holes.is_empty(), "holes")?;
                BodyShape::Points(PointCloud {
                    x: self.x_points.clone(),
                    y: self.y_points.clone(),
                    z: self.z_points.clone(),
                    m: self.masses.clone(),
                })
            }
            other => {
                return Err(Error::SetupFile(format!(
                    "{name}.kind = \"{other}\" is not allowed: use \"cylinder\", \"sector\", \"points\" or \"parts\" (bars go in [[bars]])"
                )))
            }
        };
        Ok(Body {
            shape,
            x: self.x,
            y: self.y,
            z: self.z,
            phase_offset: self.phase_offset_deg.to_radians(),
        })
    }

    /// The table that describes `b`.
    pub(super) fn from_body(b: &Body) -> Self {
        let mut spec = BodySpec {
            kind: String::new(),
            x: b.x,
            y: b.y,
            z: b.z,
            phase_offset_deg: b.phase_offset.to_degrees(),
            radius: None,
            inner_radius: None,
            height: None,
            density: None,
            holes: Vec::new(),
            x_points: Vec::new(),
            y_points: Vec::new(),
            z_points: Vec::new(),
            masses: Vec::new(),
            opening_angle_deg: None,
            parts: Vec::new(),
        };
        match &b.shape {
            BodyShape::Cylinder {
                radius,
                inner_radius,
                height,
                density,
                holes,
            } => {
                spec.kind = "cylinder".into();
                spec.radius = Some(*radius);
                spec.inner_radius = Some(*inner_radius);
                spec.height = Some(*height);
                spec.density = Some(*density);
                spec.holes = holes
                    .iter()
                    .map(|h| HoleSpec {
                        radius: h.radius,
                        distance: h.distance,
                        angle_deg: h.angle.to_degrees(),
                        fill_density: h.fill_density,
                    })
                    .collect();
            }
            BodyShape::Points(c) => {
                spec.kind = "points".into();
                spec.x_points = c.x.clone();
                spec.y_points = c.y.clone();
                spec.z_points = c.z.clone();
                spec.masses = c.m.clone();
            }
            BodyShape::Sector {
                inner_radius,
                outer_radius,
                opening,
                height,
                density,
            } => {
                spec.kind = "sector".into();
                spec.radius = Some(*outer_radius);
                spec.inner_radius = Some(*inner_radius);
                spec.opening_angle_deg = Some(opening.to_degrees());
                spec.height = Some(*height);
                spec.density = Some(*density);
            }
            BodyShape::Parts(parts) => {
                spec.kind = "parts".into();
                spec.parts = parts.iter().map(BodySpec::from_body).collect();
            }
        }
        spec
    }
}

impl SetupSpec {
    /// Turns the spec into a validated [`Setup`].
    pub fn build(&self) -> Result<Setup> {
        self.build_cancellable(&AtomicBool::new(false))
    }

    /// As [`SetupSpec::build`], stopping with [`Error::Interrupted`] soon after `cancel` is
    /// set (see [`Setup::validate_cancellable`]).
    pub fn build_cancellable(&self, cancel: &AtomicBool) -> Result<Setup> {
        let d = &self.detector;
        if self.is_test_mass() {
            return Err(Error::Invalid {
                field: "detector.kind".into(),
                reason: "\"test-mass\" here needs a beam: a test-mass setup is a \
                         TestMassSetup (SetupSpec::build_test_mass)"
                    .into(),
            });
        }
        d.check_kind_keys(
            "beam",
            &[
                ("shape", d.shape.is_some()),
                ("radius", d.radius.is_some()),
                ("flat_width", d.flat_width.is_some()),
            ],
        )?;
        let need = |v: Option<f64>, key: &str| {
            v.ok_or_else(|| Error::SetupFile(format!("[detector]: missing field `{key}`")))
        };
        let (length, width, height) = (
            need(d.length, "length")?,
            need(d.width, "width")?,
            need(d.height, "height")?,
        );
        let quality_factor = need(d.quality_factor, "quality_factor")?;
        let bending_stiffness = match (d.bending_stiffness, d.youngs_modulus) {
            (Some(ei), None) => ei,
            (None, Some(e)) => {
                crate::error::check_positive("detector.youngs_modulus", e, "Pa")?;
                FreeFreeBeam::stiffness_from_youngs_modulus(e, width, height)
            }
            (Some(_), Some(_)) => {
                return Err(Error::SetupFile(
                    "[detector]: give bending_stiffness or youngs_modulus, not both".into(),
                ))
            }
            (None, None) => {
                return Err(Error::SetupFile(
                    "[detector]: missing field `bending_stiffness` (or `youngs_modulus`)".into(),
                ))
            }
        };
        let setup = Setup {
            detector: FreeFreeBeam {
                length,
                width,
                height,
                mass: d.mass,
                bending_stiffness,
                quality_factor,
                resonance_frequency: d.resonance_frequency,
            },
            bars: self.bars.iter().map(BarSpec::build).collect(),
            bodies: self
                .bodies
                .iter()
                .enumerate()
                .map(|(i, b)| b.build(i))
                .collect::<Result<_>>()?,
            gravitational_constant: self.gravitational_constant.unwrap_or(G_CODATA_2018),
            misalignment: self.misalignment_deg.to_radians(),
            yukawa: self.yukawa.as_ref().map(YukawaSpec::build),
        };
        setup.validate_cancellable(cancel)?;
        Ok(setup)
    }

    /// The spec that describes `setup` (stiffness given as E I).
    pub fn from_setup(setup: &Setup) -> Self {
        let d = &setup.detector;
        Self {
            gravitational_constant: Some(setup.gravitational_constant),
            misalignment_deg: setup.misalignment.to_degrees(),
            detector: DetectorSpec {
                kind: None,
                shape: None,
                length: Some(d.length),
                width: Some(d.width),
                height: Some(d.height),
                radius: None,
                flat_width: None,
                mass: d.mass,
                bending_stiffness: Some(d.bending_stiffness),
                youngs_modulus: None,
                quality_factor: Some(d.quality_factor),
                resonance_frequency: d.resonance_frequency,
            },
            bars: setup
                .bars
                .iter()
                .map(|b| BarSpec {
                    length: b.length,
                    width: b.width,
                    height: b.height,
                    mass: b.mass,
                    x: b.x,
                    z: b.z,
                    phase_offset_deg: b.phase_offset.to_degrees(),
                    eccentricity_x: b.eccentricity[0],
                    eccentricity_y: b.eccentricity[1],
                })
                .collect(),
            bodies: setup.bodies.iter().map(BodySpec::from_body).collect(),
            yukawa: setup.yukawa.map(YukawaSpec::from_yukawa),
        }
    }
}
