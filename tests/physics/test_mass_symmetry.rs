//! Symmetries of a rigid test mass and its rotor (mirrors in x, y and z, the sense of
//! rotation, a half-turn-symmetric rotor), and Virgo's calibrator (Estevez et al. 2018).

use super::test_mass::{point_rotor, setup_file, setup_of};
use gravkernel::*;
use std::sync::atomic::AtomicBool;

/// An asymmetric rotor of point masses `[x, y, z, m]`.
const LUMPS: [[f64; 4]; 4] = [
    [0.08, 0.0, 0.0, 2.0],
    [-0.03, 0.06, 0.01, 1.0],
    [0.02, -0.07, -0.015, 1.5],
    [-0.05, -0.02, 0.02, 0.7],
];

fn ligo_test_mass() -> TestMass {
    setup_file("ligo-ncal.toml").test_mass
}

/// Per-angle samples of a one-rotor setup.
fn samples(setup: TestMassSetup, d0: f64, resolution: Resolution) -> Vec<Rigid<f64>> {
    let engine = TestMassEngine::new(setup, resolution).unwrap();
    engine
        .samples_cancellable(d0, &AtomicBool::new(false))
        .unwrap()
        .remove(0)
}

/// The lumps with each coordinate multiplied by `sign`.
fn mirrored_lumps(sign: [f64; 3]) -> Vec<[f64; 4]> {
    LUMPS
        .iter()
        .map(|p| [sign[0] * p[0], sign[1] * p[1], sign[2] * p[2], p[3]])
        .collect()
}

/// Checks `b[index(j)] = sign * a[j]` for every angle j and coordinate, to 1e-12 of the largest
/// force (torque).
fn assert_mirrored(
    a: &[Rigid<f64>],
    b: &[Rigid<f64>],
    index: impl Fn(usize) -> usize,
    sign: Rigid<f64>,
    what: &str,
) {
    let largest = |range: std::ops::Range<usize>| {
        a.iter()
            .flat_map(|s| s[range.clone()].iter().map(|v| v.abs()))
            .fold(0.0, f64::max)
    };
    let (force, torque) = (largest(0..3), largest(3..6));
    assert!(force > 0.0 && torque > 0.0);
    for (j, s) in a.iter().enumerate() {
        let m = &b[index(j)];
        for c in 0..6 {
            let scale = if c < 3 { force } else { torque };
            assert!(
                (m[c] - sign[c] * s[c]).abs() <= 1e-12 * scale,
                "{what}: angle {j}, coordinate {c}: {} vs {}",
                m[c],
                sign[c] * s[c]
            );
        }
    }
}

/// Mirrors: a reflection M maps the rotor at angle phi onto the mirrored rotor (its centre and
/// its masses reflected) at angle -phi for a vertical mirror plane, +phi for the horizontal one;
/// the force turns as M F, the torque, a pseudovector, as det(M) M tau.
#[test]
fn mirrored_rotor_mirrors_force_and_torque() {
    let resolution = Resolution::test_mass();
    let n = resolution.angles;
    let back = move |j: usize| (n - j) % n;
    let tm = ligo_test_mass();
    let (x, z, d0) = (0.4, 0.03, 0.6);
    let base = samples(
        setup_of(tm, vec![point_rotor(&LUMPS, x, 0.0, z)]),
        d0,
        resolution,
    );

    // x -> -x: F (-x, y, z), tau (x, -y, -z).
    let rotor = point_rotor(&mirrored_lumps([-1.0, 1.0, 1.0]), -x, 0.0, z);
    let mirrored = samples(setup_of(tm, vec![rotor]), d0, resolution);
    let sign = [-1.0, 1.0, 1.0, 1.0, -1.0, -1.0];
    assert_mirrored(&base, &mirrored, back, sign, "x -> -x");

    // z -> -z: the same angle; F (x, y, -z), tau (-x, -y, z).
    let rotor = point_rotor(&mirrored_lumps([1.0, 1.0, -1.0]), x, 0.0, -z);
    let mirrored = samples(setup_of(tm, vec![rotor]), d0, resolution);
    let sign = [1.0, 1.0, -1.0, -1.0, -1.0, 1.0];
    assert_mirrored(&base, &mirrored, |j| j, sign, "z -> -z");

    // y -> -y: the rotor above the test mass (so that it may stand on either side of it) at
    // y = +-0.3 m; F (x, -y, z), tau (-x, y, -z).
    let (z_high, d0) = (0.3, 0.3);
    let base = samples(
        setup_of(tm, vec![point_rotor(&LUMPS, x, 0.0, z_high)]),
        d0,
        resolution,
    );
    let rotor = point_rotor(&mirrored_lumps([1.0, -1.0, 1.0]), x, -2.0 * d0, z_high);
    let mirrored = samples(setup_of(tm, vec![rotor]), d0, resolution);
    let sign = [1.0, -1.0, 1.0, -1.0, 1.0, -1.0];
    assert_mirrored(&base, &mirrored, back, sign, "y -> -y");
}

/// The sense of rotation: the configuration coefficients of CCW and CW against the DFT of the
/// time series built from the per-angle samples by the definitions (the rotor at
/// 90 deg + offset +- omega t), and CW the conjugate of CCW with equal amplitudes.
#[test]
fn turning_the_other_way_conjugates() {
    let resolution = Resolution::test_mass();
    let n = resolution.angles;
    let shift = 3; // the phase offset, in angle steps
    let mut rotor = point_rotor(&LUMPS, 0.35, 0.0, 0.02);
    rotor.phase_offset = 2.0 * std::f64::consts::PI * shift as f64 / n as f64;
    let setup = setup_of(ligo_test_mass(), vec![rotor]);
    let engine = TestMassEngine::new(setup.clone(), resolution).unwrap();
    let d0 = 0.5;
    let s = engine
        .samples_cancellable(d0, &AtomicBool::new(false))
        .unwrap()
        .remove(0);
    let sweep = engine.sweep(&[d0], false).unwrap();
    let quarter = n / 4;
    let ccw = Configuration::parse_for_rotors("CCW", 1).unwrap();
    let cw = Configuration::parse_for_rotors("CW", 1).unwrap();
    for harmonic in 1..=5 {
        let a = sweep.configuration_coefficients(&ccw, 0, harmonic).unwrap();
        let b = sweep.configuration_coefficients(&cw, 0, harmonic).unwrap();
        for c in 0..6 {
            let dft = |at: &dyn Fn(usize) -> usize| -> Complex64 {
                (0..n)
                    .map(|j| {
                        let t = 2.0 * std::f64::consts::PI * (harmonic * j) as f64 / n as f64;
                        s[at(j)][c] * Complex64::from_polar(1.0, -t)
                    })
                    .sum::<Complex64>()
                    / n as f64
            };
            let direct_ccw = dft(&|j| (j + quarter + shift) % n);
            let direct_cw = dft(&|j| (quarter + shift + n - j) % n);
            let scale = s.iter().map(|v| v[c].abs()).fold(0.0, f64::max);
            let tol = 1e-12 * scale;
            assert!((a[c] - direct_ccw).norm() <= tol, "CCW n={harmonic} c={c}");
            assert!((b[c] - direct_cw).norm() <= tol, "CW n={harmonic} c={c}");
            assert!(
                (b[c] - a[c].conj()).norm() <= tol,
                "conj n={harmonic} c={c}"
            );
            assert!((b[c].norm() - a[c].norm()).abs() <= tol);
            assert!(a[c].norm() > 1e-9 * scale, "vacuous: n={harmonic} c={c}");
        }
    }
}

/// The Virgo calibrator's distance d0 = d sin(Phi) (examples/setups/virgo-ncal.toml).
const VIRGO_D0: f64 = 0.31504947591320764;

/// Virgo's rotor (two opposite sectors) maps onto itself under a half turn: its odd harmonics
/// are exact zeros with exact-zero error bars, and sampling the whole turn shows they are zero
/// (to rounding) in the physics, not only by the engine's choice.
#[test]
fn half_turn_symmetric_rotor_has_no_odd_harmonics() {
    let setup = setup_file("virgo-ncal.toml");
    let config = Configuration::parse_for_rotors("CCW", 1).unwrap();
    let engine = TestMassEngine::new(setup.clone(), Resolution::test_mass()).unwrap();
    let sweep = engine.sweep(&[VIRGO_D0], true).unwrap();
    let whole_turn = Resolution {
        half_turn_symmetry: false,
        ..Resolution::test_mass()
    };
    let full = TestMassEngine::new(setup, whole_turn)
        .unwrap()
        .sweep(&[VIRGO_D0], false)
        .unwrap();
    for n in [1, 3, 5, 7] {
        let c = sweep.configuration_coefficients(&config, 0, n).unwrap();
        let e = sweep.configuration_errors(&config, 0, n).unwrap().unwrap();
        assert!(c.iter().all(|v| v.re == 0.0 && v.im == 0.0), "n={n}: {c:?}");
        assert!(e.iter().all(|v| *v == 0.0), "n={n}: {e:?}");
        // Rounding, on the scale of the largest force coefficient (the mean included), times
        // the mirror's length for a torque (the scale of its terms m r x g).
        let odd = full.configuration_coefficients(&config, 0, n).unwrap();
        let force_scale = full.coefficients()[0][0][..3]
            .iter()
            .flat_map(|c| c.iter().map(|v| v.norm()))
            .fold(0.0, f64::max);
        for (k, v) in odd.iter().enumerate() {
            let scale = if k < 3 {
                force_scale
            } else {
                0.2 * force_scale
            };
            assert!(v.norm() <= 1e-13 * scale, "n={n} c={k}: {v} of {scale}");
        }
    }
    // The even harmonics of the half and the whole turn agree.
    for n in [2, 4] {
        let a = sweep.configuration_coefficients(&config, 0, n).unwrap();
        let b = full.configuration_coefficients(&config, 0, n).unwrap();
        for k in 0..6 {
            assert!((a[k] - b[k]).norm() <= 1e-12 * b[k].norm().max(a[0].norm()));
        }
    }
}

/// Virgo (Estevez et al. 2018): the free-mass displacement of the mirror at 2 f_rot is
/// 3.3e-14 m (1 Hz / f)^2, to 1 %.
#[test]
fn virgo_ncal_displacement() {
    let setup = setup_file("virgo-ncal.toml");
    let engine = TestMassEngine::new(setup.clone(), Resolution::test_mass()).unwrap();
    let sweep = engine.sweep(&[VIRGO_D0], true).unwrap();
    let config = Configuration::parse_for_rotors("CCW", 1).unwrap();
    let c = sweep.configuration_coefficients(&config, 0, 2).unwrap();
    let e = sweep.configuration_errors(&config, 0, 2).unwrap().unwrap();
    let f_rot = 1.3;
    let response = TestMassResponse::new(&setup.test_mass, &c, 2, f_rot, Suspension::FREE).unwrap();
    let f = 2.0 * f_rot;
    let coefficient = 2.0 * response.displacement[0].norm() * f * f;
    let by_hand = 2.0 * c[0].norm()
        / (setup.test_mass.mass * (2.0 * std::f64::consts::PI * f).powi(2))
        * f
        * f;
    eprintln!(
        "Virgo |F_x(2f)| = {:.5} pN +- {:.1e}, x = {coefficient:.5e} m (1 Hz/f)^2 = {:.4} x 3.3e-14",
        2.0 * c[0].norm() * 1e12,
        2.0 * e[0] * 1e12,
        coefficient / 3.3e-14
    );
    assert!((coefficient / by_hand - 1.0).abs() < 1e-14);
    assert!((coefficient / 3.3e-14 - 1.0).abs() < 0.01, "{coefficient}");
    // The bar is far below the 1 % tested, and covers the change at finer rules.
    assert!(e[0] < 1e-3 * c[0].norm(), "bar {} of {}", e[0], c[0].norm());
    let finer = Resolution {
        detector: DetectorRule {
            length: AxisRule::new(1, 12),
            width: AxisRule::new(1, 12),
            height: AxisRule::new(1, 12),
        },
        body: BodyRule {
            radial: AxisRule::new(1, 8),
            azimuthal: 64,
            height: AxisRule::new(1, 8),
        },
        ..Resolution::test_mass()
    };
    let fine = TestMassEngine::new(setup, finer)
        .unwrap()
        .sweep(&[VIRGO_D0], false)
        .unwrap()
        .configuration_coefficients(&config, 0, 2)
        .unwrap();
    let change = (fine[0] - c[0]).norm();
    eprintln!(
        "Virgo at finer rules: |F_x(2f)| = {:.5} pN, change {change:.2e} N",
        2.0 * fine[0].norm() * 1e12
    );
    assert!(change <= e[0], "change {change} above the bar {}", e[0]);
}
