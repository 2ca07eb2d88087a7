//! The energy balance and the coherent gravitational-wave luminosity.

use crate::dynamics::energy::*;
use crate::dynamics::modal::ModalModel;
use crate::engine::response::gravitational_wave_power_of_inertia;
use crate::engine::Configuration;
use crate::setup::Setup;
use num_complex::Complex64;
use std::f64::consts::FRAC_PI_2;

#[test]
fn coherent_gw_power_adds_as_it_should() {
    let setup = Setup::paper();
    let omega = setup.detector.angular_frequency() / 2.0;
    let g = setup.gravitational_constant;
    let single: Vec<f64> = setup
        .bars
        .iter()
        .map(|b| {
            let p = b.mass * (b.length.powi(2) - b.width.powi(2)) / 12.0;
            gravitational_wave_power_of_inertia(p, omega, g)
        })
        .collect();
    let cfg = |s: &str| Configuration::parse_for_rotors(s, 2).unwrap();
    let one = coherent_gravitational_wave_power(&setup, &cfg("CCW-off"), omega).unwrap();
    assert!((one / single[0] - 1.0).abs() < 1e-12);
    let opposite = coherent_gravitational_wave_power(&setup, &cfg("CW-CCW"), omega).unwrap();
    assert!((opposite / (single[0] + single[1]) - 1.0).abs() < 1e-12);
    // Same direction, both pointing at the detector at t = 0: amplitudes add.
    let same = coherent_gravitational_wave_power(&setup, &cfg("CCW-CCW"), omega).unwrap();
    let amp = single[0].sqrt() + single[1].sqrt();
    assert!((same / (amp * amp) - 1.0).abs() < 1e-12);
    // A quarter turn between same-direction bars: their quadrupoles cancel.
    let mut turned = setup.clone();
    turned.bars[1].phase_offset = FRAC_PI_2;
    let cancel = coherent_gravitational_wave_power(&turned, &cfg("CCW-CCW"), omega).unwrap();
    assert!(cancel < 1e-4 * one);
}

#[test]
fn energy_flow_is_the_work_done_by_the_force() {
    let setup = Setup::paper();
    let c = Complex64::new(3.96987437e-11, -1.55028877e-11);
    let cfg = Configuration::parse_for_rotors("CW-CCW", 2).unwrap();
    let e = energy_flow(&setup, &cfg, 2, c).unwrap();
    // Mean input power 1/2 Re(conj(F) v) of the modal force on mode 1 at resonance.
    let model = ModalModel::paper(&setup.detector).unwrap();
    let w0 = setup.detector.angular_frequency();
    let z = Complex64::new(0.0, 0.0);
    let f = 2.0 * c;
    let q = model.solve(w0, &[f, z, z, z, z]).unwrap();
    let work = 0.5 * (f.conj() * Complex64::I * w0 * q[0]).re;
    assert!((e.power / work - 1.0).abs() < 1e-9);
    assert!((e.power / 3.75e-18 - 1.0).abs() < 0.02);
    assert!((e.gw_power / 4.2e-43 - 1.0).abs() < 0.02);
    assert!(e.ratio > 5e24 && e.ratio < 2e25);
    assert!(e.gw_power_coherent.unwrap() > e.gw_power);
    assert!(energy_flow(&setup, &cfg, 0, c).is_err());
}

#[test]
fn energy_flow_refuses_a_setup_with_a_negative_g() {
    // A G < 0 flips Gamma (issue 23, item 5): every function that computes with a setup's G
    // validates the setup.
    let mut setup = Setup::paper();
    setup.gravitational_constant = -setup.gravitational_constant;
    let cfg = Configuration::parse("CCW-CW", &setup).unwrap();
    let err = energy_flow(&setup, &cfg, 2, Complex64::new(1e-12, 0.0)).unwrap_err();
    assert!(
        err.to_string().starts_with("gravitational_constant = -"),
        "{err}"
    );
}
