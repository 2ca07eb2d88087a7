//! 5. The paper's numbers (docs/design.md#reference-numbers).

use gravkernel::*;

#[test]
fn paper_numbers() {
    let setup = Setup::paper();
    let engine = Engine::new(setup.clone(), Resolution::converged()).unwrap();
    let sweep = engine.sweep(&[0.296, 0.3]).unwrap();
    let config = |name: &str| Configuration::parse_for_rotors(name, 2).unwrap();
    let response = |name: &str, i: usize, n: usize| sweep.response(&config(name), i, n);

    // Sec. 3: dissipated power at d0 = 296 mm, n = 2, CW-CCW: 3.75e-18 W.
    let power = response("CW-CCW", 0, 2).unwrap().power;
    eprintln!("dissipated power (0.296 m, n=2, CW-CCW): {power:.4e} W (paper 3.75e-18 W)");
    assert!((power / 3.75e-18 - 1.0).abs() < 0.02, "{power:e}");

    // Sec. 2 and App. A: the same direction is about 8 % smaller than the opposite one.
    let g = |name: &str| response(name, 1, 2).unwrap().gamma.norm();
    let ratio_ccw = g("CCW-CCW") / g("CCW-CW");
    let ratio_cw = g("CW-CW") / g("CW-CCW");
    eprintln!("|Gamma| same / opposite (0.3 m, n=2): CCW-CCW/CCW-CW {ratio_ccw:.4}, CW-CW/CW-CCW {ratio_cw:.4}");
    assert!((0.90..=0.95).contains(&ratio_ccw), "{ratio_ccw}");
    assert!((0.90..=0.95).contains(&ratio_cw), "{ratio_cw}");

    // App. A, Fig. S5: single-bar phase about +-23 deg at 300 mm, n = 2.
    let phase = response("CCW-off", 1, 2).unwrap().force_phase.to_degrees();
    eprintln!("single-bar phase (CCW-off, 0.3 m, n=2): {phase:.2} deg (paper about +-23 deg)");
    assert!((20.0..=25.0).contains(&phase.abs()), "{phase}");
    // The phase of one bar and the 8 % reduction are the same fact (App. A): with equal bars,
    // |c1 + conj(c1)| / |2 c1| = |cos(phase)|.
    let cos = phase.to_radians().cos().abs();
    assert!(
        (cos - ratio_ccw).abs() < 0.01,
        "cos {cos} vs ratio {ratio_ccw}"
    );

    // App. C, Eq. 5: GW power of one bar at Omega = omega0 / 2 is about 4.2e-43 W.
    let omega0 = setup.detector.angular_frequency();
    let gw = gravitational_wave_power(&setup.bars[0], omega0 / 2.0, setup.gravitational_constant);
    eprintln!(
        "GW power of one bar (Omega = omega0/2): {gw:.4e} W (paper 4.2e-43 W); near-field / GW = {:.2e}",
        power / gw
    );
    assert!((gw / 4.2e-43 - 1.0).abs() < 0.02, "{gw:e}");
    assert!((1e24..1e26).contains(&(power / gw)));

    // Sec. 3: detector time constant tau = 2 Q / omega0, about 5.5 min.
    let tau_min = setup.detector.time_constant() / 60.0;
    eprintln!("detector time constant: {tau_min:.3} min (paper about 5.5 min)");
    assert!((tau_min / 5.5 - 1.0).abs() < 0.05, "{tau_min}");

    // Abstract: velocity up to about 100 nm/s at resonance.
    let r = response("CW-CCW", 1, 2).unwrap();
    let v = r.velocity.norm();
    eprintln!(
        "detector velocity (CW-CCW, 0.3 m, n=2): {:.2} nm/s, displacement {:.1} pm",
        v * 1e9,
        r.displacement_amplitude * 1e12
    );
    assert!((50e-9..=150e-9).contains(&v), "{v:e}");
}
