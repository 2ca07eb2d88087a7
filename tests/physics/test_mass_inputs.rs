//! The response of a suspended test mass against a hand computation, and bad input to it and
//! to a test-mass setup file, refused with errors that name the field.

use gravkernel::*;
use std::f64::consts::PI;

fn round_cylinder() -> TestMass {
    TestMass {
        shape: TestMassShape::Cylinder {
            radius: 0.17,
            length: 0.2,
            flat_width: None,
        },
        mass: 40.0,
    }
}

/// The pendulum x_n = F_n / (M (w0^2 - w^2 + i w w0 / Q)) and the free rotation
/// theta_n = -tau_n / (I w^2) by hand, with the cylinder's moments of inertia in closed form.
#[test]
fn suspended_response_by_hand() {
    let tm = round_cylinder();
    let (radius, length, mass) = (0.17, 0.2, 40.0);
    let c: Rigid<Complex64> = [
        Complex64::new(3e-12, -1e-12),
        Complex64::new(-2e-12, 0.5e-12),
        Complex64::new(0.1e-12, 0.7e-12),
        Complex64::new(1e-14, 2e-14),
        Complex64::new(-3e-14, 1e-14),
        Complex64::new(0.0, -4e-14),
    ];
    let (n, f_rot, f0, q) = (2, 1.3, 0.75, 50.0);
    let pendulum = Suspension {
        resonance_frequency: f0,
        quality_factor: q,
    };
    let r = TestMassResponse::new(&tm, &c, n, f_rot, pendulum).unwrap();
    let w = 2.0 * PI * n as f64 * f_rot;
    let w0 = 2.0 * PI * f0;
    // 1 / (a + i b) = (a - i b) / (a^2 + b^2).
    let (a, b) = (mass * (w0 * w0 - w * w), mass * w * w0 / q);
    let inv = Complex64::new(a / (a * a + b * b), -b / (a * a + b * b));
    let inertia = [
        0.5 * mass * radius * radius,
        mass * (3.0 * radius * radius + length * length) / 12.0,
        mass * (3.0 * radius * radius + length * length) / 12.0,
    ];
    for (k, i) in inertia.iter().enumerate() {
        assert!(
            (tm.moments_of_inertia()[k] / i - 1.0).abs() < 1e-13,
            "I[{k}]"
        );
    }
    for k in 0..3 {
        let x = c[k] * inv;
        assert!((r.displacement[k] - x).norm() <= 1e-14 * x.norm(), "x[{k}]");
        let theta = -c[3 + k] / (inertia[k] * w * w);
        assert!(
            (r.angle[k] - theta).norm() <= 1e-13 * theta.norm(),
            "theta[{k}]"
        );
    }
    let h = r.strain(4000.0).unwrap();
    assert!((h - r.displacement[0] / 4000.0).norm() <= 1e-15 * h.norm());

    // Far above the resonance the pendulum moves as a free mass, -F / (M w^2), in antiphase.
    let free = TestMassResponse::new(&tm, &c, n, f_rot, Suspension::FREE).unwrap();
    let x = -c[0] / (mass * w * w);
    assert!((free.displacement[0] - x).norm() <= 1e-14 * x.norm());
    let high = TestMassResponse::new(&tm, &c, n, 1000.0 * f_rot, pendulum).unwrap();
    let free_high = TestMassResponse::new(&tm, &c, n, 1000.0 * f_rot, Suspension::FREE).unwrap();
    let rel = (high.displacement[0] - free_high.displacement[0]).norm()
        / free_high.displacement[0].norm();
    // The damping term falls only as w0 / (Q w).
    assert!(rel < 1.01 * f0 / (q * 1000.0 * n as f64 * f_rot), "{rel}");
    // Far below it, the static spring F / (M w0^2).
    let low = TestMassResponse::new(&tm, &c, n, 1e-4 * f_rot, pendulum).unwrap();
    let x = c[0] / (mass * w0 * w0);
    // Off by (w / w0)^2 and the damping w / (Q w0), about 1e-7 and 7e-6 here.
    assert!((low.displacement[0] - x).norm() < 1e-5 * x.norm());
}

fn message_of<T: std::fmt::Debug>(r: Result<T>) -> String {
    format!("{}", r.unwrap_err())
}

#[test]
fn bad_response_inputs_are_refused() {
    let tm = round_cylinder();
    let c: Rigid<Complex64> = [Complex64::new(1e-12, 0.0); 6];
    let pendulum = |f0: f64, q: f64| Suspension {
        resonance_frequency: f0,
        quality_factor: q,
    };
    let cases: [(Suspension, usize, f64, &str); 10] = [
        (pendulum(-1.0, 10.0), 2, 1.0, "pendulum_frequency"),
        (pendulum(f64::NAN, 10.0), 2, 1.0, "pendulum_frequency"),
        (pendulum(f64::INFINITY, 10.0), 2, 1.0, "pendulum_frequency"),
        (pendulum(1.0, 0.0), 2, 1.0, "quality_factor"),
        (pendulum(1.0, -5.0), 2, 1.0, "quality_factor"),
        (pendulum(1.0, f64::NAN), 2, 1.0, "quality_factor"),
        (Suspension::FREE, 2, -1.0, "rotor_frequency"),
        (Suspension::FREE, 2, f64::NAN, "rotor_frequency"),
        (Suspension::FREE, 0, 1.0, "harmonic"),
        // Undamped, driven exactly at its resonance.
        (pendulum(2.0, f64::INFINITY), 2, 1.0, "rotor_frequency"),
    ];
    for (suspension, n, f_rot, field) in cases {
        let m = message_of(TestMassResponse::new(&tm, &c, n, f_rot, suspension));
        assert!(m.contains(field), "{suspension:?}, n={n}, f={f_rot}: {m}");
    }
    let r = TestMassResponse::new(&tm, &c, 2, 1.0, Suspension::FREE).unwrap();
    assert!(message_of(r.strain(0.0)).contains("arm_length"));
    assert!(message_of(r.strain(f64::NAN)).contains("arm_length"));
}

const DETECTOR: &str = r#"
[detector]
kind = "test-mass"
shape = "cylinder"
radius = 0.17
length = 0.2
mass = 40.0
"#;

const ROTOR: &str = r#"
[[bodies]]
kind = "cylinder"
x = 0.0
radius = 0.05
height = 0.05
density = 8000.0
"#;

fn build(text: &str) -> Result<TestMassSetup> {
    SetupSpec::from_toml_str(text)?.build_test_mass()
}

fn refused(text: &str, names: &[&str]) {
    let m = message_of(build(text));
    for name in names {
        assert!(m.contains(name), "{name} not in: {m}\n{text}");
    }
}

#[test]
fn bad_test_mass_setup_files_are_refused() {
    let good = format!("{DETECTOR}{ROTOR}");
    let setup = build(&good).unwrap();

    refused(&good.replace("radius = 0.17\n", ""), &["radius"]);
    refused(
        &good.replace("\"cylinder\"\nradius", "\"cone\"\nradius"),
        &["shape", "cone"],
    );
    refused(&good.replace("shape = \"cylinder\"\n", ""), &["shape"]);
    for w in ["0.34", "0.5", "0.0", "-0.1", "nan"] {
        let flats = good.replace("mass = 40.0", &format!("mass = 40.0\nflat_width = {w}"));
        refused(&flats, &["detector.flat_width"]);
    }
    let flats = good.replace("mass = 40.0", "mass = 40.0\nflat_width = 0.339");
    build(&flats).unwrap();
    refused(
        &good.replace("mass = 40.0", "mass = 40.0\nquality_factor = 10.0"),
        &["quality_factor"],
    );
    refused(
        &good.replace("mass = 40.0", "mass = -1.0"),
        &["detector.mass"],
    );
    refused(
        &good.replace("length = 0.2", "length = 0.0"),
        &["detector.length"],
    );

    // Bars belong to a beam's setup.
    let bars = format!(
        "{good}\n[[bars]]\nlength = 0.5\nwidth = 0.01\nheight = 0.01\nmass = 1.0\nx = 0.0\n"
    );
    let e = build(&bars).unwrap_err();
    assert!(
        matches!(&e, Error::Invalid { field, .. } if field == "bars"),
        "{e}"
    );

    // A rotor that would touch the test mass at d0: refused at that distance only.
    let min_d0 = setup.min_distance(0);
    assert!((min_d0 - 0.22).abs() < 1e-12, "{min_d0}");
    let engine = TestMassEngine::new(setup, Resolution::test_mass()).unwrap();
    for d0 in [0.1, 0.22] {
        let e = engine.sweep(&[d0], false).unwrap_err();
        assert!(
            matches!(&e, Error::Collision { body, .. } if body == "bodies[0]"),
            "{d0}: {e}"
        );
    }
    engine.sweep(&[0.2201], false).unwrap();
}

#[test]
fn bad_sectors_and_parts_are_refused() {
    let sector = |opening: &str| {
        format!(
            "{DETECTOR}\n[[bodies]]\nkind = \"sector\"\nx = 0.0\nradius = 0.19\n\
             inner_radius = 0.055\nheight = 0.05\ndensity = 2800.0\nopening_angle_deg = {opening}\n"
        )
    };
    for opening in ["0.0", "-45.0", "360.5", "720.0", "nan"] {
        refused(&sector(opening), &["bodies[0].opening_angle_deg"]);
    }
    for opening in ["0.5", "45.0", "360.0"] {
        build(&sector(opening)).unwrap();
    }
    let inner = sector("45.0").replace("inner_radius = 0.055", "inner_radius = 0.2");
    refused(&inner, &["bodies[0].inner_radius"]);
    let missing = sector("45.0").replace("opening_angle_deg = 45.0\n", "");
    refused(&missing, &["opening_angle_deg"]);

    let nested = format!(
        "{DETECTOR}\n[[bodies]]\nkind = \"parts\"\nx = 0.0\n\n[[bodies.parts]]\nkind = \"parts\"\n\
         x = 0.0\n\n[[bodies.parts.parts]]\nkind = \"cylinder\"\nx = 0.0\nradius = 0.05\n\
         height = 0.05\ndensity = 8000.0\n"
    );
    refused(&nested, &["bodies[0].parts[0]", "nest"]);
    let empty = format!("{DETECTOR}\n[[bodies]]\nkind = \"parts\"\nx = 0.0\n");
    refused(&empty, &["bodies[0].parts"]);
}

/// A rotor frequency so small or large that w^2 underflows or overflows in part, or an arm so
/// short that the strain overflows, is refused rather than answered with inf or NaN.
#[test]
fn extreme_response_frequencies_are_refused() {
    let tm = round_cylinder();
    let c: Rigid<Complex64> = [Complex64::new(1e-11, 1e-12); 6];
    for f_rot in [1e-162, 1e300] {
        let m = message_of(TestMassResponse::new(&tm, &c, 2, f_rot, Suspension::FREE));
        assert!(m.contains("rotor_frequency"), "f = {f_rot}: {m}");
    }
    let r = TestMassResponse::new(&tm, &c, 2, 1e-10, Suspension::FREE).unwrap();
    assert!(message_of(r.strain(1e-320)).contains("arm_length"));
}

/// A test mass's d0 has the beam's cap: beyond it round-off is all that is left.
#[test]
fn test_mass_d0_is_capped() {
    let setup = build(&format!("{DETECTOR}{ROTOR}")).unwrap();
    let m = message_of(setup.check_distance(1e10));
    assert!(m.contains("d0") && m.contains("at most"), "{m}");
    setup.check_distance(1e6).unwrap();
}

/// The error bar's coarser sweeps count in the budget: a sweep whose value fits but whose
/// value and bar do not is refused up front (without the bar it runs).
#[test]
fn the_error_bar_counts_in_the_budget() {
    let setup = build(&format!("{DETECTOR}{ROTOR}")).unwrap();
    let resolution = Resolution::test_mass();
    let engine = TestMassEngine::new(setup.clone(), resolution).unwrap();
    let value = engine.estimated_interactions(1);
    let budget = gravkernel::limits::Budget {
        max_interactions: 1.5 * value,
    };
    let engine = TestMassEngine::with_budget(setup, resolution, budget).unwrap();
    engine.sweep(&[0.5], false).unwrap();
    let m = message_of(engine.sweep(&[0.5], true));
    assert!(m.contains("error bar"), "{m}");
}
