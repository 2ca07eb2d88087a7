//! The rigid test mass (docs/design.md#rigid-test-masses): the LIGO calibrator's published
//! numbers and the independent reference's, the leading-order quadrupole formula, the shell
//! theorem, Newton's third law (force and angular momentum) and the torque as the moment of the
//! force density. Symmetries, Virgo's calibrator and the response are in `test_mass_symmetry`,
//! the refusal of bad input in `test_mass_inputs`.

use gravkernel::low_level::field_over_g;
use gravkernel::nalgebra::Vector3;
use gravkernel::*;
use std::sync::atomic::AtomicBool;

/// A setup of examples/setups.
pub fn setup_file(name: &str) -> TestMassSetup {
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

/// d0 = rho sin(Phi) of the LIGO calibrator (examples/setups/ligo-ncal.toml).
pub const LIGO_D0: f64 = 0.933045713903854;

/// A rotor of point masses `[x, y, z, m]` in its own frame, its axis at (x, d0 + y, z).
pub fn point_rotor(points: &[[f64; 4]], x: f64, y: f64, z: f64) -> Body {
    Body {
        shape: BodyShape::Points(PointCloud {
            x: points.iter().map(|p| p[0]).collect(),
            y: points.iter().map(|p| p[1]).collect(),
            z: points.iter().map(|p| p[2]).collect(),
            m: points.iter().map(|p| p[3]).collect(),
        }),
        x,
        y,
        z,
        phase_offset: 0.0,
    }
}

/// A Newtonian setup of `test_mass` and `bodies`.
pub fn setup_of(test_mass: TestMass, bodies: Vec<Body>) -> TestMassSetup {
    TestMassSetup {
        test_mass,
        bodies,
        gravitational_constant: G_CODATA_2018,
        yukawa: None,
    }
}

pub fn sphere(radius: f64, mass: f64) -> TestMass {
    TestMass {
        shape: TestMassShape::Sphere { radius },
        mass,
    }
}

/// The test mass as point masses under `rule`, scaled to its mass (as the engine scales them).
fn test_mass_cloud(test_mass: &TestMass, rule: &DetectorRule) -> PointCloud {
    let points = test_mass.volume_points(rule);
    let volume: f64 = points.iter().map(|(_, w)| w).sum();
    let rho = test_mass.mass / volume;
    PointCloud {
        x: points.iter().map(|(p, _)| p[0]).collect(),
        y: points.iter().map(|(p, _)| p[1]).collect(),
        z: points.iter().map(|(p, _)| p[2]).collect(),
        m: points.iter().map(|(_, w)| rho * w).collect(),
    }
}

/// Rotor `k`'s point masses at angle `angle` and distance `d0`.
fn placed_rotor(
    setup: &TestMassSetup,
    k: usize,
    rule: &BodyRule,
    angle: f64,
    d0: f64,
) -> PointCloud {
    let mut placed = PointCloud::default();
    setup.bodies[k].point_cloud(rule).place_into(
        angle,
        Vector3::from(setup.centre(k, d0)),
        &mut placed,
    );
    placed
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn norm(a: &[f64]) -> f64 {
    a.iter().map(|v| v * v).sum::<f64>().sqrt()
}

fn angle(j: usize, n: usize) -> f64 {
    2.0 * std::f64::consts::PI * j as f64 / n as f64
}

/// LIGO: the finite-element numbers of Ross et al. (2021) to 0.5 %, the independent brute-force
/// reference (python_tests/_test_mass_reference.py) to 1e-5 with an error bar that covers the
/// difference, and the reference's number without the flats.
#[test]
fn ligo_ncal_published_and_reference_numbers() {
    let setup = setup_file("ligo-ncal.toml");
    let engine = TestMassEngine::new(setup.clone(), Resolution::test_mass()).unwrap();
    let sweep = engine.sweep(&[LIGO_D0], true).unwrap();
    let config = Configuration::parse_for_rotors("CCW", 1).unwrap();
    // (harmonic, finite elements, reference with flats), pN.
    for (n, fem, reference) in [(2, 19.18, 19.15202), (3, 9.07, 9.05787)] {
        let c = sweep.configuration_coefficients(&config, 0, n).unwrap();
        let e = sweep.configuration_errors(&config, 0, n).unwrap().unwrap();
        let (value, bar) = (2.0 * c[0].norm() * 1e12, 2.0 * e[0] * 1e12);
        eprintln!("LIGO {n}f |F_x| = {value:.6} pN +- {bar:.2e} (reference {reference})");
        assert!(
            (value / fem - 1.0).abs() < 5e-3,
            "{n}f: {value} vs FEM {fem}"
        );
        assert!(
            (value / reference - 1.0).abs() < 1e-5,
            "{n}f: {value} vs reference {reference}"
        );
        // The reference is quoted to 1e-5 pN: half of that is its own rounding.
        assert!(
            (value - reference).abs() <= bar + 0.5e-5,
            "{n}f: the bar {bar} does not cover |{value} - {reference}|"
        );
        assert!(bar > 0.0 && bar < 1e-5 * value, "{n}f: bar {bar} pN");
    }

    // Without the flats (the same mass): the reference's 19.16856 pN, the brute force 19.1686.
    let mut round = setup;
    if let TestMassShape::Cylinder { flat_width, .. } = &mut round.test_mass.shape {
        *flat_width = None;
    }
    let engine = TestMassEngine::new(round, Resolution::test_mass()).unwrap();
    let sweep = engine.sweep(&[LIGO_D0], true).unwrap();
    let c = sweep.configuration_coefficients(&config, 0, 2).unwrap();
    let e = sweep.configuration_errors(&config, 0, 2).unwrap().unwrap();
    let (value, bar) = (2.0 * c[0].norm() * 1e12, 2.0 * e[0] * 1e12);
    eprintln!("LIGO without flats 2f |F_x| = {value:.6} pN +- {bar:.2e}");
    assert!((value / 19.16856 - 1.0).abs() < 1e-5, "{value}");
    assert!((value / 19.1686 - 1.0).abs() < 1e-5, "{value}");
    assert!((value - 19.16856).abs() <= bar + 0.5e-5, "{value} +- {bar}");
}

/// The leading-order 2 c_2 of F_x of two point masses m at radius r, 180 deg apart, on a point
/// mass M, the rotor's centre at horizontal distance rho, azimuth Phi from +x and height z.
fn quadrupole_fx_2f(m_test: f64, m: f64, r: f64, rho: f64, z: f64, phi: f64) -> Complex64 {
    let zeta = 1.0 + (z / rho).powi(2);
    let a = 5.0 / (6.0 * zeta);
    let value = Complex64::from_polar(a - 2.0 / 3.0, -phi) + Complex64::from_polar(a, -3.0 * phi);
    value * (9.0 * G_CODATA_2018 * m_test * m * r * r / (2.0 * rho.powi(4)) * zeta.powf(-2.5))
}

/// Far away, a quadrupole of two point masses on a small sphere gives the leading-order
/// formula, modulus and phase, with a relative error that falls as (r/rho)^2.
#[test]
fn quadrupole_tends_to_the_leading_order_formula() {
    let (m_test, m, r) = (2.0, 1.5, 0.05);
    let (z_over_rho, phi): (f64, f64) = (0.4, 0.7);
    let mut errors = Vec::new();
    for rho in [0.5, 1.0, 2.0, 4.0] {
        let rotor = point_rotor(
            &[[r, 0.0, 0.0, m], [-r, 0.0, 0.0, m]],
            rho * phi.cos(),
            0.0,
            z_over_rho * rho,
        );
        let setup = setup_of(sphere(0.01, m_test), vec![rotor]);
        let engine = TestMassEngine::new(setup, Resolution::test_mass()).unwrap();
        let sweep = engine.sweep(&[rho * phi.sin()], false).unwrap();
        // Over the rotor's own angle (the formula's phase is the rotor angle's).
        let brute = 2.0 * sweep.coefficients()[0][0][0][2];
        let formula = quadrupole_fx_2f(m_test, m, r, rho, z_over_rho * rho, phi);
        let error = (brute - formula).norm() / formula.norm();
        eprintln!("rho = {rho}: 2 c_2 = {brute:.6e}, formula {formula:.6e}, rel {error:.3e}");
        // Also the amplitude in time of the CCW configuration.
        let config = Configuration::parse_for_rotors("CCW", 1).unwrap();
        let timed = sweep.configuration_coefficients(&config, 0, 2).unwrap()[0];
        assert!(((2.0 * timed.norm()) / formula.norm() - 1.0).abs() <= 1.01 * error + 1e-13);
        errors.push(error);
    }
    assert!(errors[0] < 0.05 && errors[3] < 1e-3, "{errors:?}");
    for pair in errors.windows(2) {
        let ratio = pair[0] / pair[1];
        assert!(
            (3.5..4.5).contains(&ratio),
            "error ratio {ratio} on doubling rho: {errors:?}"
        );
    }
}

/// A rotor of a cylinder part off its axis and two point masses, close beside a sphere.
fn lumpy_rotor(x: f64, z: f64) -> Body {
    let cylinder = Body {
        shape: BodyShape::Cylinder {
            radius: 0.02,
            inner_radius: 0.0,
            height: 0.03,
            density: 8000.0,
            holes: Vec::new(),
        },
        x: 0.04,
        y: 0.01,
        z: 0.005,
        phase_offset: 0.0,
    };
    let points = point_rotor(
        &[[-0.05, 0.02, 0.01, 0.3], [0.01, -0.06, -0.012, 0.2]],
        0.0,
        0.0,
        0.0,
    );
    Body {
        shape: BodyShape::Parts(vec![cylinder, points]),
        x,
        y: 0.0,
        z,
        phase_offset: 0.0,
    }
}

/// The point-mass force on `mass` at the origin from rotor 0 of `setup` at every angle of
/// `resolution`, through `body_field`.
fn point_mass_forces(
    setup: &TestMassSetup,
    resolution: &Resolution,
    mass: f64,
    d0: f64,
) -> Vec<[f64; 3]> {
    (0..resolution.angles)
        .map(|j| {
            let g = body_field(
                FieldSource::Body(&setup.bodies[0]),
                resolution,
                G_CODATA_2018,
                angle(j, resolution.angles),
                setup.centre(0, d0),
                &[[0.0; 3]],
            )
            .unwrap()[0];
            g.map(|g| mass * g)
        })
        .collect()
}

/// The shell theorem: a homogeneous sphere pulls and is pulled as a point mass at its centre,
/// and feels no torque about it, at every angle of a lumpy rotor close outside it (its nearest
/// mass 1.8 radii from the centre). The sphere's rule is raised on its polar and azimuthal
/// coordinates (the azimuth as equal steps, spectrally exact for a periodic integrand); at the
/// default rule, the error bar covers the error of every coefficient.
#[test]
fn sphere_acts_as_a_point_mass() {
    let (radius, mass) = (0.1, 10.0);
    let setup = setup_of(sphere(radius, mass), vec![lumpy_rotor(0.05, 0.03)]);
    let d0 = 0.25;
    let raised = Resolution {
        detector: DetectorRule {
            length: AxisRule::new(1, 4),
            width: AxisRule::new(1, 20),
            height: AxisRule::new(40, 1),
        },
        ..Resolution::test_mass()
    };
    let engine = TestMassEngine::new(setup.clone(), raised).unwrap();
    let samples = engine
        .samples_cancellable(d0, &AtomicBool::new(false))
        .unwrap();
    let point = point_mass_forces(&setup, &raised, mass, d0);
    let (mut worst_f, mut worst_t) = (0.0f64, 0.0f64);
    for (s, p) in samples[0].iter().zip(&point) {
        let diff: Vec<f64> = (0..3).map(|a| s[a] - p[a]).collect();
        worst_f = worst_f.max(norm(&diff) / norm(p));
        worst_t = worst_t.max(norm(&s[3..]) / (norm(p) * radius));
    }
    eprintln!("shell theorem: force rel {worst_f:.2e}, torque rel {worst_t:.2e}");
    assert!(worst_f < 1e-10, "force off by {worst_f}");
    assert!(worst_t < 1e-10, "torque {worst_t}");

    // The default rule: its error is far larger, and its bar still bounds it.
    let resolution = Resolution::test_mass();
    let engine = TestMassEngine::new(setup.clone(), resolution).unwrap();
    let sweep = engine.sweep(&[d0], true).unwrap();
    let point = point_mass_forces(&setup, &resolution, mass, d0);
    let config = Configuration::parse_for_rotors("CCW", 1).unwrap();
    let n = resolution.angles;
    for harmonic in 1..=4 {
        let c = sweep
            .configuration_coefficients(&config, 0, harmonic)
            .unwrap();
        let e = sweep
            .configuration_errors(&config, 0, harmonic)
            .unwrap()
            .unwrap();
        for a in 0..3 {
            // The point mass's c_n in time: the rotor at 90 deg + omega t.
            let exact: Complex64 = (0..n)
                .map(|j| {
                    let t = 2.0 * std::f64::consts::PI * (harmonic * j) as f64 / n as f64;
                    point[(j + n / 4) % n][a] * Complex64::from_polar(1.0, -t)
                })
                .sum::<Complex64>()
                / n as f64;
            let error = (c[a] - exact).norm();
            assert!(
                error <= e[a],
                "n={harmonic}, force {a}: error {error:.3e} above the bar {:.3e}",
                e[a]
            );
        }
        for a in 3..6 {
            assert!(
                c[a].norm() <= e[a],
                "n={harmonic}, torque {a}: {} > {}",
                c[a].norm(),
                e[a]
            );
        }
    }
}

/// Newton's third law, for the force and for the angular momentum: at every angle the force
/// and the torque (about the origin) on the test mass are minus those of the test mass on the
/// rotor, summed over the rotor's point masses.
#[test]
fn third_law_force_and_torque() {
    let setup = setup_file("ligo-ncal.toml");
    let resolution = Resolution::test_mass();
    let engine = TestMassEngine::new(setup.clone(), resolution).unwrap();
    let samples = engine
        .samples_cancellable(LIGO_D0, &AtomicBool::new(false))
        .unwrap();
    let test_mass = test_mass_cloud(&setup.test_mass, &resolution.detector);
    let g = G_CODATA_2018;
    let n = resolution.angles;
    for (j, s) in samples[0].iter().enumerate() {
        let rotor = placed_rotor(&setup, 0, &resolution.body, angle(j, n), LIGO_D0);
        let (mut force, mut torque, mut scale) = ([0.0; 3], [0.0; 3], 0.0);
        for e in 0..rotor.len() {
            let r = [rotor.x[e], rotor.y[e], rotor.z[e]];
            let f = field_over_g(r, &test_mass).map(|a| g * rotor.m[e] * a);
            let t = cross(r, f);
            for a in 0..3 {
                force[a] += f[a];
                torque[a] += t[a];
            }
            scale += norm(&r) * norm(&f);
        }
        let f_sum: Vec<f64> = (0..3).map(|a| s[a] + force[a]).collect();
        let t_sum: Vec<f64> = (0..3).map(|a| s[3 + a] + torque[a]).collect();
        assert!(norm(&f_sum) < 1e-12 * norm(&force), "angle {j}: {f_sum:?}");
        assert!(norm(&t_sum) < 1e-12 * scale, "angle {j}: {t_sum:?}");
    }
}

/// The torque about the centre of mass is the moment of the force density: at every angle,
/// sum over the test mass's points of rho w r x g(r), g the rotor's field.
#[test]
fn torque_is_the_moment_of_the_force_density() {
    let mut setup = setup_file("ligo-ncal.toml");
    // A rotor closer and off the mid-plane, so that every torque component is sizeable.
    setup.bodies[0].x = 0.3;
    setup.bodies[0].z = 0.12;
    let d0 = 0.45;
    let resolution = Resolution::test_mass();
    let engine = TestMassEngine::new(setup.clone(), resolution).unwrap();
    let samples = engine
        .samples_cancellable(d0, &AtomicBool::new(false))
        .unwrap();
    let test_mass = test_mass_cloud(&setup.test_mass, &resolution.detector);
    let n = resolution.angles;
    let mut largest = [0.0f64; 3];
    for (j, s) in samples[0].iter().enumerate() {
        let rotor = placed_rotor(&setup, 0, &resolution.body, angle(j, n), d0);
        let (mut force, mut torque, mut scale) = ([0.0; 3], [0.0; 3], 0.0);
        for t in 0..test_mass.len() {
            let r = [test_mass.x[t], test_mass.y[t], test_mass.z[t]];
            let f = field_over_g(r, &rotor).map(|a| G_CODATA_2018 * test_mass.m[t] * a);
            let moment = cross(r, f);
            for a in 0..3 {
                force[a] += f[a];
                torque[a] += moment[a];
            }
            scale += norm(&r) * norm(&f);
        }
        for a in 0..3 {
            assert!(
                (s[a] - force[a]).abs() < 1e-12 * norm(&force),
                "angle {j}, force {a}: {} vs {}",
                s[a],
                force[a]
            );
            assert!(
                (s[3 + a] - torque[a]).abs() < 1e-12 * scale,
                "angle {j}, torque {a}: {} vs {}",
                s[3 + a],
                torque[a]
            );
            largest[a] = largest[a].max(torque[a].abs() / scale);
        }
    }
    // Not a vacuous check: each component is well above the rounding.
    assert!(largest.iter().all(|&t| t > 1e-6), "{largest:?}");
}

/// Newton's third law through the public `body_field`: the test mass as a point body, its
/// field at the rotor's point masses summed over the rotor is minus the engine's force on
/// the test mass, at every angle.
#[test]
fn third_law_through_body_field() {
    let setup = setup_file("ligo-ncal.toml");
    let resolution = Resolution::test_mass();
    let engine = TestMassEngine::new(setup.clone(), resolution).unwrap();
    let samples = engine
        .samples_cancellable(LIGO_D0, &AtomicBool::new(false))
        .unwrap();
    let test_mass = Body {
        shape: BodyShape::Points(test_mass_cloud(&setup.test_mass, &resolution.detector)),
        x: 0.0,
        y: 0.0,
        z: 0.0,
        phase_offset: 0.0,
    };
    let n = resolution.angles;
    for (j, s) in samples[0].iter().enumerate().step_by(5) {
        let rotor = placed_rotor(&setup, 0, &resolution.body, angle(j, n), LIGO_D0);
        let points: Vec<[f64; 3]> = (0..rotor.len())
            .map(|e| [rotor.x[e], rotor.y[e], rotor.z[e]])
            .collect();
        let field = body_field(
            FieldSource::Body(&test_mass),
            &resolution,
            G_CODATA_2018,
            0.0,
            [0.0; 3],
            &points,
        )
        .unwrap();
        let mut on_rotor = [0.0; 3];
        for (e, g) in field.iter().enumerate() {
            for a in 0..3 {
                on_rotor[a] += rotor.m[e] * g[a];
            }
        }
        let sum: Vec<f64> = (0..3).map(|a| s[a] + on_rotor[a]).collect();
        assert!(norm(&sum) < 1e-12 * norm(&on_rotor), "angle {j}: {sum:?}");
    }
}
