//! The setup file: a TOML schema, its parser and its writer.
//!
//! The part of the schema listed in issue 2 is fixed so that files written today keep working;
//! keys may be added, never renamed. Unknown keys are errors, so a typo never silently falls
//! back to a default.

use crate::beam::FreeFreeBeam;
use crate::bodies::{Bar, Body, BodyShape, Hole, PointCloud};
use crate::error::{Error, Result};
use crate::setup::{Setup, G_CODATA_2018};
use serde::{Deserialize, Serialize};

/// `[detector]`: a free-free beam along x, bending along y. SI units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DetectorSpec {
    /// Length along x, m.
    pub length: f64,
    /// Width along y (bending direction), m.
    pub width: f64,
    /// Height along z, m.
    pub height: f64,
    /// Mass, kg.
    pub mass: f64,
    /// Bending stiffness E I_z, Pa m^4 (give this or `youngs_modulus`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bending_stiffness: Option<f64>,
    /// Young's modulus, Pa (give this or `bending_stiffness`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub youngs_modulus: Option<f64>,
    /// Quality factor of the first bending mode.
    pub quality_factor: f64,
    /// Measured first bending resonance, Hz (optional; else from the stiffness).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub resonance_frequency: Option<f64>,
}

/// `[[bars]]`: one homogeneous cuboid transmitter bar, bar 1 first.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BarSpec {
    /// Length, m.
    pub length: f64,
    /// Width, m.
    pub width: f64,
    /// Height, m.
    pub height: f64,
    /// Mass, kg.
    pub mass: f64,
    /// Rotation centre along the detector axis (the detector spans 0..length), m.
    pub x: f64,
    /// Height offset of the rotation centre, m.
    #[serde(default)]
    pub z: f64,
    /// Phase offset added to the bar's angle, degrees.
    #[serde(default)]
    pub phase_offset_deg: f64,
    /// Centre-of-mass offset from the rotation axis along the bar's length, m.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub eccentricity_x: f64,
    /// Centre-of-mass offset from the rotation axis across the bar, m.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub eccentricity_y: f64,
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

/// `[[bodies.holes]]`: a hole through a disc, parallel to its axis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HoleSpec {
    /// Radius, m.
    pub radius: f64,
    /// Distance of the hole's axis from the disc's axis, m.
    pub distance: f64,
    /// Angle of the hole in the disc's frame, degrees.
    #[serde(default)]
    pub angle_deg: f64,
    /// Density of the fill, kg/m^3 (0: empty).
    #[serde(default)]
    pub fill_density: f64,
}

/// `[[bodies]]`: a general rigid transmitter turning about a vertical axis.
/// `kind = "cylinder"` (radius, height, density, optional inner_radius and holes) or
/// `kind = "points"` (x_points, y_points, z_points, masses in the body's frame).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodySpec {
    /// `cylinder` or `points`.
    pub kind: String,
    /// Rotation axis along the detector axis, m.
    pub x: f64,
    /// Offset of the rotation axis from d0 along y, m.
    #[serde(default)]
    pub y: f64,
    /// Height of the body's middle, m.
    #[serde(default)]
    pub z: f64,
    /// Phase offset, degrees.
    #[serde(default)]
    pub phase_offset_deg: f64,
    /// Cylinder: outer radius, m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius: Option<f64>,
    /// Cylinder: inner radius, m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inner_radius: Option<f64>,
    /// Cylinder: height, m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub height: Option<f64>,
    /// Cylinder: density, kg/m^3.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub density: Option<f64>,
    /// Cylinder: holes.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub holes: Vec<HoleSpec>,
    /// Points: x in the body's frame, m.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub x_points: Vec<f64>,
    /// Points: y in the body's frame, m.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub y_points: Vec<f64>,
    /// Points: z in the body's frame, m.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub z_points: Vec<f64>,
    /// Points: masses, kg.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub masses: Vec<f64>,
}

impl BodySpec {
    fn build(&self, index: usize) -> Result<Body> {
        let need = |v: Option<f64>, key: &str| {
            v.ok_or_else(|| {
                Error::SetupFile(format!(
                    "bodies[{index}]: kind = \"{}\" needs `{key}`",
                    self.kind
                ))
            })
        };
        let forbid = |present: bool, key: &str| {
            if present {
                Err(Error::SetupFile(format!(
                    "bodies[{index}]: `{key}` does not apply to kind = \"{}\"",
                    self.kind
                )))
            } else {
                Ok(())
            }
        };
        let shape = match self.kind.as_str() {
            "cylinder" => {
                forbid(!self.masses.is_empty() || !self.x_points.is_empty(), "x_points/masses")?;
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
                    "bodies[{index}].kind = \"{other}\" is not allowed: use \"cylinder\" or \"points\" (bars go in [[bars]])"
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

    fn from_body(b: &Body) -> Self {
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
        }
        spec
    }
}

/// A whole setup file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SetupSpec {
    /// G, m^3 kg^-1 s^-2 (CODATA 2018 when absent).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gravitational_constant: Option<f64>,
    /// Angle from the detector axis to the line through the rotation centres, degrees.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub misalignment_deg: f64,
    /// The detector.
    pub detector: DetectorSpec,
    /// The bars.
    #[serde(default)]
    pub bars: Vec<BarSpec>,
    /// General bodies, after the bars.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub bodies: Vec<BodySpec>,
}

impl SetupSpec {
    /// Parses a TOML document. Errors give the line, the table and serde's message (which
    /// names the unknown or missing key), on one line.
    pub fn from_toml_str(text: &str) -> Result<Self> {
        toml::from_str(text).map_err(|e| {
            let message = e.message().trim().replace('\n', " ");
            match e.span() {
                Some(span) => {
                    let start = span.start.min(text.len());
                    let line = text[..start].matches('\n').count() + 1;
                    let field = field_at(text, line);
                    Error::SetupFile(format!("line {line}: {field}{message}"))
                }
                None => Error::SetupFile(message),
            }
        })
    }

    /// Writes the spec as TOML.
    pub fn to_toml_string(&self) -> Result<String> {
        toml::to_string(self).map_err(|e| Error::SetupFile(e.to_string()))
    }

    /// Turns the spec into a validated [`Setup`].
    pub fn build(&self) -> Result<Setup> {
        let d = &self.detector;
        let bending_stiffness = match (d.bending_stiffness, d.youngs_modulus) {
            (Some(ei), None) => ei,
            (None, Some(e)) => {
                crate::error::check_positive("detector.youngs_modulus", e, "Pa")?;
                FreeFreeBeam::stiffness_from_youngs_modulus(e, d.width, d.height)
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
                length: d.length,
                width: d.width,
                height: d.height,
                mass: d.mass,
                bending_stiffness,
                quality_factor: d.quality_factor,
                resonance_frequency: d.resonance_frequency,
            },
            bars: self
                .bars
                .iter()
                .map(|b| Bar {
                    length: b.length,
                    width: b.width,
                    height: b.height,
                    mass: b.mass,
                    x: b.x,
                    z: b.z,
                    phase_offset: b.phase_offset_deg.to_radians(),
                    eccentricity: [b.eccentricity_x, b.eccentricity_y],
                })
                .collect(),
            bodies: self
                .bodies
                .iter()
                .enumerate()
                .map(|(i, b)| b.build(i))
                .collect::<Result<_>>()?,
            gravitational_constant: self.gravitational_constant.unwrap_or(G_CODATA_2018),
            misalignment: self.misalignment_deg.to_radians(),
        };
        setup.validate()?;
        Ok(setup)
    }

    /// The spec that describes `setup` (stiffness given as E I).
    pub fn from_setup(setup: &Setup) -> Self {
        let d = &setup.detector;
        Self {
            gravitational_constant: Some(setup.gravitational_constant),
            misalignment_deg: setup.misalignment.to_degrees(),
            detector: DetectorSpec {
                length: d.length,
                width: d.width,
                height: d.height,
                mass: d.mass,
                bending_stiffness: Some(d.bending_stiffness),
                youngs_modulus: None,
                quality_factor: d.quality_factor,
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
        }
    }
}

/// The dotted name (`bars[1].mass`, `detector`, ...) of what stands on 1-based `line`, with a
/// trailing ": ", so that a type error names its key even where serde's message does not.
fn field_at(text: &str, line: usize) -> String {
    let lines: Vec<&str> = text.lines().collect();
    let mut table = String::new();
    let mut bars = 0usize;
    let mut bodies = 0usize;
    for l in lines.iter().take(line) {
        let t = l.trim();
        if t.starts_with("[[") {
            let name = t.trim_start_matches('[').trim_end_matches(']').trim();
            if name == "bars" {
                bars += 1;
                table = format!("bars[{}]", bars - 1);
            } else if name == "bodies" {
                bodies += 1;
                table = format!("bodies[{}]", bodies - 1);
            } else {
                table = name.to_string();
            }
        } else if t.starts_with('[') {
            table = t
                .trim_start_matches('[')
                .trim_end_matches(']')
                .trim()
                .to_string();
        }
    }
    let current = lines
        .get(line.wrapping_sub(1))
        .map(|l| l.trim())
        .unwrap_or("");
    let key = if current.starts_with('[') {
        ""
    } else {
        current.split('=').next().unwrap_or("").trim()
    };
    match (table.is_empty(), key.is_empty()) {
        (true, true) => String::new(),
        (true, false) => format!("{key}: "),
        (false, true) => format!("{table}: "),
        (false, false) => format!("{table}.{key}: "),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const ISSUE_EXAMPLE: &str = r#"
[detector]
length = 1.0
width = 8.49e-3
height = 16.97e-3
mass = 0.6477
bending_stiffness = 92.924
quality_factor = 44819

[[bars]]
length = 0.49986
width = 10.06e-3
height = 10.06e-3
mass = 0.9708
x = 0.1
"#;

    #[test]
    fn the_documented_example_parses() {
        let spec = SetupSpec::from_toml_str(ISSUE_EXAMPLE).unwrap();
        let setup = spec.build().unwrap();
        assert_eq!(setup.bars.len(), 1);
        assert_eq!(setup.bars[0].z, 0.0);
        assert_eq!(setup.gravitational_constant, G_CODATA_2018);
    }

    #[test]
    fn unknown_and_missing_keys_are_named() {
        let typo = ISSUE_EXAMPLE.replace("mass = 0.9708", "mas = 0.9708");
        let err = SetupSpec::from_toml_str(&typo).unwrap_err().to_string();
        assert!(err.contains("mas") && err.contains("bars[0]"), "{err}");
        let missing = ISSUE_EXAMPLE.replace("quality_factor = 44819", "");
        let err = SetupSpec::from_toml_str(&missing).unwrap_err().to_string();
        assert!(err.contains("quality_factor"), "{err}");
        let text = ISSUE_EXAMPLE.replace("mass = 0.9708", "mass = \"heavy\"");
        let err = SetupSpec::from_toml_str(&text).unwrap_err().to_string();
        assert!(err.contains("bars[0].mass"), "{err}");
        let bad = ISSUE_EXAMPLE.replace("mass = 0.9708", "mass = -1.0");
        let err = SetupSpec::from_toml_str(&bad).unwrap().build().unwrap_err();
        assert!(err.to_string().contains("bars[0].mass"), "{err}");
    }

    #[test]
    fn round_trip_through_toml() {
        let spec = SetupSpec::from_setup(&Setup::paper());
        let text = spec.to_toml_string().unwrap();
        let back = SetupSpec::from_toml_str(&text).unwrap();
        assert_eq!(back.build().unwrap(), Setup::paper());
    }
}
