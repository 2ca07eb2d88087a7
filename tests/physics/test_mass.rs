//! The rigid test mass (docs/design.md#rigid-test-masses): the calibrators' published numbers,
//! the shell theorem, Newton's third law, the torque as the moment of the force density, and
//! symmetries.

use gravkernel::*;

fn setup_file(name: &str) -> TestMassSetup {
    let path = format!(
        "{}/../../examples/setups/{name}",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path).unwrap();
    SetupSpec::from_toml_str(&text)
        .unwrap()
        .build_test_mass()
        .unwrap()
}

pub const LIGO_D0: f64 = 0.933045713903854;

#[test]
fn ligo_ncal_forces() {
    let setup = setup_file("ligo-ncal.toml");
    let engine = TestMassEngine::new(setup, Resolution::test_mass()).unwrap();
    let t = std::time::Instant::now();
    let sweep = engine.sweep(&[LIGO_D0], true).unwrap();
    eprintln!("sweep {:?}", t.elapsed());
    let config = Configuration::parse_for_rotors("CCW", 1).unwrap();
    for n in [2, 3] {
        let c = sweep.configuration_coefficients(&config, 0, n).unwrap();
        let e = sweep.configuration_errors(&config, 0, n).unwrap().unwrap();
        eprintln!(
            "n={n} |F| = {:?} pN, bar {:?}",
            c.map(|c| 2.0 * c.norm() * 1e12),
            e.map(|e| 2.0 * e * 1e12)
        );
    }
}
