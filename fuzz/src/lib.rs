//! The bodies of the fuzz targets, as plain functions.
//!
//! `fuzz_targets/*.rs` hand the fuzzer's bytes to these functions, and the ordinary test
//! `tests/fuzz_replay.rs` (run by `cargo test`) includes this file and replays every input in
//! `fuzz/seeds/<target>/` through the same functions, so the seed corpus and every past crash
//! input stay regression tests without cargo-fuzz or a nightly compiler. Each function must
//! return normally for any input: a panic (including a failed assertion) is a finding.

use arbitrary::{Arbitrary, Unstructured};
use gravkernel::geometry::{Body, BodyShape, Hole};
use gravkernel::{AxisRule, Bar, Engine, FreeFreeBeam, Resolution, Setup, SetupSpec};

/// Any bytes as a setup file: parsing, validation and (for valid setups) one evaluation must
/// return Ok or Err, never panic, and never return a non-finite number.
pub fn setup_file(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(spec) = SetupSpec::from_toml_str(text) else {
        return;
    };
    let _ = spec.to_toml_string();
    let Ok(setup) = spec.build() else {
        return;
    };
    // A coarse resolution keeps each run short; the geometry is the fuzzer's.
    let mut res = Resolution::paper();
    res.bar.length = AxisRule::new(3, 1);
    res.bar.width = AxisRule::new(1, 1);
    res.bar.height = AxisRule::new(1, 1);
    res.detector.length = AxisRule::new(2, 2);
    res.body.radial = AxisRule::new(1, 2);
    res.body.azimuthal = 4;
    res.angles = 8;
    let d0 = (0..setup.rotor_count())
        .map(|k| setup.min_distance(k))
        .fold(0.0, f64::max)
        * 1.5
        + 1e-3;
    let Ok(engine) = Engine::new(setup, res) else {
        return;
    };
    if let Ok(c) = engine.bar_coefficients(d0) {
        assert!(c
            .iter()
            .flatten()
            .all(|z| z.re.is_finite() && z.im.is_finite()));
    }
}

/// The structured input of [`geometry`]: every field drawn by the fuzzer (including NaN,
/// infinities, zeros and extremes).
#[derive(Debug, Arbitrary)]
pub struct GeometryInput {
    /// Beam length, width, height, mass, bending stiffness, quality factor.
    pub beam: [f64; 6],
    /// Per bar: length, width, height, mass, x, z, phase offset, eccentricity x and y.
    pub bars: [[f64; 9]; 2],
    /// Optional disc: radius, inner radius, height, density, hole radius, distance, angle,
    /// fill density, x.
    pub disc: Option<[f64; 9]>,
    /// Cells and orders of the six bar and detector axis rules.
    pub cells: [u8; 6],
    /// Angle samples (2 + angles % 16).
    pub angles: u8,
    /// Distance, m.
    pub d0: f64,
    /// Transmitter misalignment, rad.
    pub misalignment: f64,
    /// Bar model (model % 3) and detector model (bit 2).
    pub model: u8,
}

/// Decodes fuzzer bytes into a [`GeometryInput`] exactly as `fuzz_target!` does.
pub fn geometry_bytes(data: &[u8]) {
    if let Ok(input) = GeometryInput::arbitrary_take_rest(Unstructured::new(data)) {
        geometry(input);
    }
}

/// Structured geometry: engine construction and evaluation must return Ok or Err, never panic;
/// an Ok result is finite.
pub fn geometry(input: GeometryInput) {
    let b = input.beam;
    let detector = FreeFreeBeam {
        length: b[0],
        width: b[1],
        height: b[2],
        mass: b[3],
        bending_stiffness: b[4],
        quality_factor: b[5],
        resonance_frequency: None,
    };
    let bars = input
        .bars
        .iter()
        .map(|v| Bar {
            length: v[0],
            width: v[1],
            height: v[2],
            mass: v[3],
            x: v[4],
            z: v[5],
            phase_offset: v[6],
            eccentricity: [v[7], v[8]],
        })
        .collect();
    let bodies = input
        .disc
        .map(|v| Body {
            shape: BodyShape::Cylinder {
                radius: v[0],
                inner_radius: v[1],
                height: v[2],
                density: v[3],
                holes: vec![Hole {
                    radius: v[4],
                    distance: v[5],
                    angle: v[6],
                    fill_density: v[7],
                }],
            },
            x: v[8],
            y: 0.0,
            z: 0.0,
            phase_offset: 0.0,
        })
        .into_iter()
        .collect();
    let setup = Setup {
        detector,
        bars,
        bodies,
        gravitational_constant: gravkernel::G_CODATA_2018,
        misalignment: input.misalignment,
        yukawa: None,
    };
    let c = |i: usize| {
        AxisRule::new(
            1 + (input.cells[i] % 4) as usize,
            1 + (input.cells[i] / 64) as usize,
        )
    };
    let mut res = Resolution::paper();
    res.bar.length = c(0);
    res.bar.width = c(1);
    res.bar.height = c(2);
    res.detector.length = c(3);
    res.detector.width = c(4);
    res.detector.height = c(5);
    res.body.radial = AxisRule::new(1, 2);
    res.body.azimuthal = 4;
    res.angles = 2 + (input.angles % 16) as usize;
    res.bar_model = match input.model % 3 {
        0 => gravkernel::BarModel::Points,
        1 => gravkernel::BarModel::Prism,
        _ => gravkernel::BarModel::Rod,
    };
    res.model = if input.model & 4 == 0 {
        gravkernel::DetectorModel::Volume
    } else {
        gravkernel::DetectorModel::Line
    };
    let Ok(engine) = Engine::new(setup, res) else {
        return;
    };
    if let Ok(c) = engine.bar_coefficients(input.d0) {
        assert!(c
            .iter()
            .flatten()
            .all(|z| z.re.is_finite() && z.im.is_finite()));
    }
}
