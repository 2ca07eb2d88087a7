//! The setup file's schema: one struct per TOML table, and the one source of the JSON schema
//! ([`super::schema`]), so each key's doc comment is its description and carries its unit.
//!
//! The part of the schema listed in issue 2 is fixed so that files written today keep working;
//! keys may be added, never renamed. Unknown keys are errors, so a typo never silently falls
//! back to a default. [`super::conversion`] turns a spec into a [`super::Setup`] and back, and
//! [`super::toml_file`] reads and writes it as TOML.

#[cfg(feature = "schema")]
use super::experiment::G_CODATA_2018;
#[cfg(feature = "schema")]
use schemars::JsonSchema;
#[cfg(feature = "serde")]
use serde::{Deserialize, Serialize};

/// The detector: `kind = "beam"` (the default), a free-free Euler-Bernoulli beam along x
/// (from x = 0 to its length), bending along y (its width), z up, given `bending_stiffness` or
/// `youngs_modulus`, not both; or `kind = "test-mass"`, a rigid test mass centred at the origin
/// with its axis along x, the sensing axis, of `shape` "cylinder" (radius, length, optional
/// flat_width), "cuboid" (length, width, height) or "sphere" (radius).
///
/// Each key that applies to one kind or shape only lists it in `x-kinds`; `x-required-for`
/// names those that need it.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(Serialize, Deserialize))]
#[cfg_attr(feature = "schema", derive(JsonSchema))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
#[cfg_attr(feature = "schema", schemars(extend(
    "x-table" = "[detector]",
    "x-kind-summaries" = {
        "beam": "The detector beam: a free-free Euler-Bernoulli beam along x, bending along y.",
        "test-mass": "A rigid test mass (a calibrator's suspended mirror), centred at the origin with its axis along x; its shape is a cylinder, cuboid or sphere."
    }
)))]
pub struct DetectorSpec {
    /// the kind of detector: "beam" (the default) or "test-mass"
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    #[cfg_attr(feature = "schema", schemars(extend("x-unit" = "-", "enum" = ["beam", "test-mass"], "default" = "beam")))]
    pub kind: Option<String>,
    /// shape of a test mass: "cylinder", "cuboid" or "sphere"
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    #[cfg_attr(feature = "schema", schemars(extend(
        "x-unit" = "-",
        "enum" = ["cylinder", "cuboid", "sphere"],
        "x-kinds" = ["test-mass"],
        "x-required-for" = ["test-mass"]
    )))]
    pub shape: Option<String>,
    /// size along x, the beam's or the test mass's axis
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    #[cfg_attr(feature = "schema", schemars(extend(
        "x-unit" = "m",
        "exclusiveMinimum" = 0,
        "x-kinds" = ["beam", "test-mass"],
        "x-required-for" = ["beam", "test-mass cylinder", "test-mass cuboid"]
    )))]
    pub length: Option<f64>,
    /// size along y, the beam's bending direction (a cuboid test mass's width)
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    #[cfg_attr(feature = "schema", schemars(extend(
        "x-unit" = "m",
        "exclusiveMinimum" = 0,
        "x-kinds" = ["beam", "test-mass"],
        "x-required-for" = ["beam", "test-mass cuboid"]
    )))]
    pub width: Option<f64>,
    /// size along z
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    #[cfg_attr(feature = "schema", schemars(extend(
        "x-unit" = "m",
        "exclusiveMinimum" = 0,
        "x-kinds" = ["beam", "test-mass"],
        "x-required-for" = ["beam", "test-mass cuboid"]
    )))]
    pub height: Option<f64>,
    /// radius of a cylinder or sphere test mass
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    #[cfg_attr(feature = "schema", schemars(extend(
        "x-unit" = "m",
        "exclusiveMinimum" = 0,
        "x-kinds" = ["test-mass"],
        "x-required-for" = ["test-mass cylinder", "test-mass sphere"]
    )))]
    pub radius: Option<f64>,
    /// chord width of each of a cylinder test mass's two flats, vertical planes parallel to
    /// its axis at y = +-sqrt(radius^2 - (flat_width/2)^2) (default: no flats)
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    #[cfg_attr(feature = "schema", schemars(extend(
        "x-unit" = "m",
        "exclusiveMinimum" = 0,
        "x-kinds" = ["test-mass"]
    )))]
    pub flat_width: Option<f64>,
    /// mass of the beam or test mass (a test mass with flats keeps it)
    #[cfg_attr(feature = "schema", schemars(extend("x-unit" = "kg", "exclusiveMinimum" = 0)))]
    pub mass: f64,
    /// E I_z of bending along y
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    #[cfg_attr(feature = "schema", schemars(extend("x-unit" = "Pa m^4", "exclusiveMinimum" = 0, "x-kinds" = ["beam"])))]
    pub bending_stiffness: Option<f64>,
    /// Young's modulus E, instead of bending_stiffness (I_z = height width^3 / 12)
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    #[cfg_attr(feature = "schema", schemars(extend("x-unit" = "Pa", "exclusiveMinimum" = 0, "x-kinds" = ["beam"])))]
    pub youngs_modulus: Option<f64>,
    /// Q of the first bending mode
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    #[cfg_attr(feature = "schema", schemars(extend("x-unit" = "-", "exclusiveMinimum" = 0, "x-kinds" = ["beam"], "x-required-for" = ["beam"])))]
    pub quality_factor: Option<f64>,
    /// measured first bending resonance f0 (default: from the stiffness)
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    #[cfg_attr(feature = "schema", schemars(extend("x-unit" = "Hz", "exclusiveMinimum" = 0, "x-kinds" = ["beam"])))]
    pub resonance_frequency: Option<f64>,
}

/// One table per transmitter bar, bar 1 first: a homogeneous cuboid turning about the vertical
/// axis through its centre. Its angle counts counter-clockwise from +x; at 90 deg it points at
/// the detector.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(Serialize, Deserialize))]
#[cfg_attr(feature = "schema", derive(JsonSchema))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
#[cfg_attr(feature = "schema", schemars(extend("x-table" = "[[bars]]")))]
pub struct BarSpec {
    /// size along the bar's own axis
    #[cfg_attr(feature = "schema", schemars(extend("x-unit" = "m", "exclusiveMinimum" = 0)))]
    pub length: f64,
    /// size across the bar, horizontal
    #[cfg_attr(feature = "schema", schemars(extend("x-unit" = "m", "exclusiveMinimum" = 0)))]
    pub width: f64,
    /// size along z
    #[cfg_attr(feature = "schema", schemars(extend("x-unit" = "m", "exclusiveMinimum" = 0)))]
    pub height: f64,
    /// mass of the bar
    #[cfg_attr(feature = "schema", schemars(extend("x-unit" = "kg", "exclusiveMinimum" = 0)))]
    pub mass: f64,
    /// rotation centre along the detector axis (the detector spans 0..length)
    #[cfg_attr(feature = "schema", schemars(extend("x-unit" = "m")))]
    pub x: f64,
    /// height of the rotation centre above the detector's mid-plane
    #[cfg_attr(feature = "serde", serde(default))]
    #[cfg_attr(feature = "schema", schemars(extend("x-unit" = "m")))]
    pub z: f64,
    /// offset added to the bar's angle (the paper's bar angle difference)
    #[cfg_attr(feature = "serde", serde(default))]
    #[cfg_attr(feature = "schema", schemars(extend("x-unit" = "deg")))]
    pub phase_offset_deg: f64,
    /// centre-of-mass offset from the rotation axis along the bar (breaks the half-turn
    /// symmetry)
    #[cfg_attr(feature = "serde", serde(default, skip_serializing_if = "is_zero"))]
    #[cfg_attr(feature = "schema", schemars(extend("x-unit" = "m", "default" = 0.0)))]
    pub eccentricity_x: f64,
    /// centre-of-mass offset from the rotation axis across the bar
    #[cfg_attr(feature = "serde", serde(default, skip_serializing_if = "is_zero"))]
    #[cfg_attr(feature = "schema", schemars(extend("x-unit" = "m", "default" = 0.0)))]
    pub eccentricity_y: f64,
}

/// serde's `skip_serializing_if` test: zero offsets are left out of a written file.
#[cfg(feature = "serde")]
pub(super) fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

/// A hole through the preceding cylinder, parallel to its axis.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(Serialize, Deserialize))]
#[cfg_attr(feature = "schema", derive(JsonSchema))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
#[cfg_attr(feature = "schema", schemars(extend("x-table" = "[[bodies.holes]]")))]
pub struct HoleSpec {
    /// hole radius
    #[cfg_attr(feature = "schema", schemars(extend("x-unit" = "m", "exclusiveMinimum" = 0)))]
    pub radius: f64,
    /// distance of the hole's axis from the disc's axis
    #[cfg_attr(feature = "schema", schemars(extend("x-unit" = "m")))]
    pub distance: f64,
    /// angle of the hole in the disc's frame, counter-clockwise from its x axis
    #[cfg_attr(feature = "serde", serde(default))]
    #[cfg_attr(feature = "schema", schemars(extend("x-unit" = "deg")))]
    pub angle_deg: f64,
    /// density of what fills the hole (0: empty)
    #[cfg_attr(feature = "serde", serde(default))]
    #[cfg_attr(feature = "schema", schemars(extend("x-unit" = "kg m^-3"), range(min = 0)))]
    pub fill_density: f64,
}

/// A general rotor after the bars, turning about its own vertical axis: `kind = "cylinder"`
/// (radius, height, density, optional inner_radius and holes) or `kind = "points"` (x_points,
/// y_points, z_points, masses in the body's frame).
///
/// Each key that applies to one kind only lists it in `x-kinds`; `x-required-for` names the
/// kinds that need it.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(Serialize, Deserialize))]
#[cfg_attr(feature = "schema", derive(JsonSchema))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
#[cfg_attr(feature = "schema", schemars(extend(
    "x-table" = "[[bodies]]",
    "x-kind-summaries" = {
        "cylinder": "A general rotor after the bars: a homogeneous disc or annulus turning about its own vertical axis, with optional holes (a Newtonian calibrator's rotor).",
        "points": "A general rotor after the bars: point masses turning rigidly about a vertical axis.",
        "sector": "A general rotor after the bars: a homogeneous annular sector (radius, inner_radius, opening_angle_deg, height, density), its opening centred on the body's x axis (Virgo's calibrator).",
        "parts": "A general rotor after the bars made of several parts turning as one (a calibrator's masses in their holder): [[bodies.parts]] tables."
    }
)))]
pub struct BodySpec {
    /// the kind of body: "cylinder", "sector", "points" or "parts"
    #[cfg_attr(feature = "schema", schemars(extend("x-unit" = "-", "enum" = ["cylinder", "sector", "points", "parts"])))]
    pub kind: String,
    /// rotation axis along the detector axis
    #[cfg_attr(feature = "schema", schemars(extend("x-unit" = "m")))]
    pub x: f64,
    /// offset of the rotation axis from d0 along y
    #[cfg_attr(feature = "serde", serde(default))]
    #[cfg_attr(feature = "schema", schemars(extend("x-unit" = "m")))]
    pub y: f64,
    /// height of the body's middle (a point body's frame origin) above the detector's mid-plane
    #[cfg_attr(feature = "serde", serde(default))]
    #[cfg_attr(feature = "schema", schemars(extend("x-unit" = "m")))]
    pub z: f64,
    /// offset added to its angle
    #[cfg_attr(feature = "serde", serde(default))]
    #[cfg_attr(feature = "schema", schemars(extend("x-unit" = "deg")))]
    pub phase_offset_deg: f64,
    /// outer radius
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    #[cfg_attr(feature = "schema", schemars(extend(
        "x-unit" = "m",
        "exclusiveMinimum" = 0,
        "x-kinds" = ["cylinder", "sector"],
        "x-required-for" = ["cylinder", "sector"]
    )))]
    pub radius: Option<f64>,
    /// inner radius of an annulus
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    #[cfg_attr(feature = "schema", schemars(extend("x-unit" = "m", "x-kinds" = ["cylinder", "sector"]), range(min = 0)))]
    pub inner_radius: Option<f64>,
    /// size along z
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    #[cfg_attr(feature = "schema", schemars(extend(
        "x-unit" = "m",
        "exclusiveMinimum" = 0,
        "x-kinds" = ["cylinder", "sector"],
        "x-required-for" = ["cylinder", "sector"]
    )))]
    pub height: Option<f64>,
    /// density of the disc or sector
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    #[cfg_attr(feature = "schema", schemars(extend(
        "x-unit" = "kg m^-3",
        "exclusiveMinimum" = 0,
        "x-kinds" = ["cylinder", "sector"],
        "x-required-for" = ["cylinder", "sector"]
    )))]
    pub density: Option<f64>,
    /// holes through the disc: `[[bodies.holes]]` tables
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Vec::is_empty")
    )]
    #[cfg_attr(feature = "schema", schemars(extend("x-unit" = "-", "x-kinds" = ["cylinder"])))]
    pub holes: Vec<HoleSpec>,
    /// x of each point in the body's frame, origin on its axis
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Vec::is_empty")
    )]
    #[cfg_attr(feature = "schema", schemars(extend("x-unit" = "m", "x-kinds" = ["points"], "x-required-for" = ["points"])))]
    pub x_points: Vec<f64>,
    /// y of each point in the body's frame
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Vec::is_empty")
    )]
    #[cfg_attr(feature = "schema", schemars(extend("x-unit" = "m", "x-kinds" = ["points"], "x-required-for" = ["points"])))]
    pub y_points: Vec<f64>,
    /// z of each point in the body's frame
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Vec::is_empty")
    )]
    #[cfg_attr(feature = "schema", schemars(extend("x-unit" = "m", "x-kinds" = ["points"], "x-required-for" = ["points"])))]
    pub z_points: Vec<f64>,
    /// mass of each point
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Vec::is_empty")
    )]
    #[cfg_attr(feature = "schema", schemars(
        extend(
            "x-unit" = "kg",
            "x-kinds" = ["points"],
            "x-required-for" = ["points"],
            "items" = {"type": "number", "format": "double", "exclusiveMinimum": 0}
        )
    ))]
    pub masses: Vec<f64>,
    /// opening angle of a sector, centred on the body's x axis
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    #[cfg_attr(feature = "schema", schemars(extend(
        "x-unit" = "deg",
        "exclusiveMinimum" = 0,
        "maximum" = 360,
        "x-kinds" = ["sector"],
        "x-required-for" = ["sector"]
    )))]
    pub opening_angle_deg: Option<f64>,
    /// the parts of one rotor: `[[bodies.parts]]` tables, each a cylinder, sector or points
    /// body whose x, y, z place its own axis in the rotor's frame and whose phase_offset_deg
    /// turns it about that axis
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Vec::is_empty")
    )]
    #[cfg_attr(feature = "schema", schemars(extend("x-unit" = "-", "x-kinds" = ["parts"], "x-required-for" = ["parts"])))]
    pub parts: Vec<BodySpec>,
}

/// A whole setup file: the keys before the first table, then the tables.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(Serialize, Deserialize))]
#[cfg_attr(feature = "schema", derive(JsonSchema))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
#[cfg_attr(feature = "schema", schemars(title = "gravpy setup file", extend("x-table" = "")))]
pub struct SetupSpec {
    /// the gravitational constant G (default: CODATA 2018)
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    #[cfg_attr(feature = "schema", schemars(extend(
        "x-unit" = "m^3 kg^-1 s^-2",
        "exclusiveMinimum" = 0,
        "default" = G_CODATA_2018
    )))]
    pub gravitational_constant: Option<f64>,
    /// angle about z from the detector axis to the line through the rotation centres; the
    /// transmitter turns about (L/2, d0)
    #[cfg_attr(feature = "serde", serde(default, skip_serializing_if = "is_zero"))]
    #[cfg_attr(feature = "schema", schemars(extend(
        "x-unit" = "deg",
        "exclusiveMinimum" = -45,
        "exclusiveMaximum" = 45,
        "default" = 0.0
    )))]
    pub misalignment_deg: f64,
    /// the detector, a beam or a test mass: the `[detector]` table
    #[cfg_attr(feature = "schema", schemars(extend("x-unit" = "-")))]
    pub detector: DetectorSpec,
    /// the transmitter bars, bar 1 first: `[[bars]]` tables
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Vec::is_empty")
    )]
    #[cfg_attr(feature = "schema", schemars(extend("x-unit" = "-")))]
    pub bars: Vec<BarSpec>,
    /// general rotors after the bars: `[[bodies]]` tables
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Vec::is_empty")
    )]
    #[cfg_attr(feature = "schema", schemars(extend("x-unit" = "-")))]
    pub bodies: Vec<BodySpec>,
    /// a Yukawa term added to Newton's law: the `[yukawa]` table (default: none, pure Newton)
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    #[cfg_attr(feature = "schema", schemars(extend("x-unit" = "-")))]
    pub yukawa: Option<YukawaSpec>,
}

/// A Yukawa term added to Newton's potential, V = -G m1 m2 / r (1 + alpha e^(-r / range)):
/// the pair force becomes G m1 m2 / r^2 (1 + alpha (1 + r / range) e^(-r / range)).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(Serialize, Deserialize))]
#[cfg_attr(feature = "schema", derive(JsonSchema))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
#[cfg_attr(feature = "schema", schemars(extend("x-table" = "[yukawa]")))]
pub struct YukawaSpec {
    /// strength alpha relative to Newton's attraction (either sign)
    #[cfg_attr(feature = "schema", schemars(extend("x-unit" = "-")))]
    pub alpha: f64,
    /// range lambda of the Yukawa term
    #[cfg_attr(feature = "schema", schemars(extend("x-unit" = "m", "exclusiveMinimum" = 0)))]
    pub range: f64,
}
