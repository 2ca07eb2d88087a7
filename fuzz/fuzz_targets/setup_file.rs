//! Any bytes as a setup file: parsing, validation and (for valid setups) one evaluation must
//! return Ok or Err, never panic, and never return a non-finite number.
#![no_main]

use gravkernel::{AxisRule, Engine, Resolution, SetupSpec};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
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
        assert!(c.iter().flatten().all(|z| z.re.is_finite() && z.im.is_finite()));
    }
});
