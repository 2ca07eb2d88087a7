//! The Yukawa interaction (docs/design.md#yukawa-interaction) against its exact results: the
//! force between two uniform spheres (the closed form with Phi(x) = 3 (x cosh x - sinh x) /
//! x^3), with point clouds and with a rigid test-mass sphere, alpha times Newton as
//! lambda -> infinity, linearity in alpha, nothing as lambda -> 0, pure Newton unchanged bit
//! for bit, the closed-form bar models against the point model, and a range too short for the
//! rules refused.

use gravkernel::limits::Budget;
use gravkernel::numerics::quadrature::gauss_legendre;
use gravkernel::*;

/// A uniform sphere of radius `radius` and mass `mass` about the origin as point masses:
/// Gauss-Legendre in r (weight 3 r^2 / R^3, smooth, unlike a rule in r^3) and in cos(theta),
/// equal steps in azimuth (periodic: exponentially accurate).
fn sphere_points(radius: f64, mass: f64, n: [usize; 3]) -> PointCloud {
    let (tr, wr) = gauss_legendre(n[0]);
    let (tc, wc) = gauss_legendre(n[1]);
    let mut out = PointCloud::default();
    for (a, wa) in tr.iter().zip(&wr) {
        let r = 0.5 * radius * (a + 1.0);
        // Fraction of the mass in the shell: 3 r^2 dr / R^3, dr = R/2 da.
        let shell = 1.5 * r * r / (radius * radius) * wa;
        for (b, wb) in tc.iter().zip(&wc) {
            let sin_theta = (1.0 - b * b).sqrt();
            for k in 0..n[2] {
                let phi = std::f64::consts::TAU * (k as f64 + 0.5) / n[2] as f64;
                out.x.push(r * sin_theta * phi.cos());
                out.y.push(r * sin_theta * phi.sin());
                out.z.push(r * b);
                out.m.push(mass * shell * 0.5 * wb / n[2] as f64);
            }
        }
    }
    out
}

/// Phi(x) = 3 (x cosh x - sinh x) / x^3, the sphere's Yukawa form factor (1 at x = 0), by its
/// series for small x where the closed form cancels.
fn form_factor(x: f64) -> f64 {
    if x < 1e-2 {
        1.0 + x * x / 10.0 + x.powi(4) / 280.0
    } else {
        3.0 * (x * x.cosh() - x.sinh()) / x.powi(3)
    }
}

/// Harmonic `n` of rotor `k` at distance `i` of `sweep`, N.
fn coefficient(sweep: &Sweep, i: usize, k: usize, n: usize) -> Complex64 {
    sweep.coefficients()[i][k][n]
}

fn points_body(cloud: PointCloud) -> Body {
    Body {
        shape: BodyShape::Points(cloud),
        x: 0.0,
        y: 0.0,
        z: 0.0,
        phase_offset: 0.0,
    }
}

/// The x force (N) on sphere 2 (points `target`, centred at distance `r` along x) from
/// sphere 1 (points `source`), under `yukawa`.
fn sphere_force(source: &Body, target: &PointCloud, r: f64, yukawa: Option<Yukawa>) -> f64 {
    let points: Vec<[f64; 3]> = (0..target.len())
        .map(|e| [target.x[e] + r, target.y[e], target.z[e]])
        .collect();
    let res = Resolution::converged();
    let limits = FieldLimits {
        budget: Budget::unlimited(),
        cancel: None,
    };
    let field = body_field_yukawa(
        FieldSource::Body(source),
        &res,
        G_CODATA_2018,
        yukawa,
        0.0,
        [0.0; 3],
        &points,
        limits,
    )
    .unwrap();
    field.iter().zip(&target.m).map(|(f, m)| f[0] * m).sum()
}

#[test]
fn two_spheres_match_the_closed_form_to_1e_10() {
    let (r1, m1, r2, m2) = (0.1, 3.0, 0.07, 1.5);
    let source = points_body(sphere_points(r1, m1, [14, 16, 32]));
    let target = sphere_points(r2, m2, [14, 16, 32]);
    let newton_points = |r: f64| sphere_force(&source, &target, r, None);
    for (r, lambda) in [(0.25, 0.1), (0.25, 0.5), (0.4, 0.05), (0.3, 2.0)] {
        let alpha = 0.7;
        let yukawa = Yukawa {
            alpha,
            range: lambda,
        };
        // The Yukawa part: the whole force less Newton's over the same points.
        let part = sphere_force(&source, &target, r, Some(yukawa)) - newton_points(r);
        // Attraction: the force on sphere 2 points back towards sphere 1 (-x).
        let exact = -G_CODATA_2018 * m1 * m2 * alpha * (1.0 + r / lambda) * (-r / lambda).exp()
            / (r * r)
            * form_factor(r1 / lambda)
            * form_factor(r2 / lambda);
        let rel = (part - exact).abs() / exact.abs();
        assert!(
            rel < 1e-10,
            "r = {r}, lambda = {lambda}: {part:e} vs {exact:e} ({rel:e})"
        );
        // And Newton's part is the point masses' G M m / r^2 (shell theorem).
        let newton = -G_CODATA_2018 * m1 * m2 / (r * r);
        let rel = (newton_points(r) - newton).abs() / newton.abs();
        assert!(rel < 1e-10, "Newton at r = {r}: {rel:e}");
    }
}

#[test]
fn a_long_range_is_alpha_times_newton_and_the_force_is_linear_in_alpha() {
    let setup = Setup::paper();
    let res = Resolution::paper();
    let distances = [0.3, 0.45];
    let newton = Engine::new(setup.clone(), res)
        .unwrap()
        .sweep(&distances)
        .unwrap();
    let with = |alpha: f64, range: f64| {
        let setup = Setup {
            yukawa: Some(Yukawa { alpha, range }),
            ..setup.clone()
        };
        Engine::new(setup, res).unwrap().sweep(&distances).unwrap()
    };
    // lambda = 1e6 m: (1 + r/lambda) e^(-r/lambda) = 1 - (r/lambda)^2 / 2 + ..., 1 to 1e-12.
    let alpha = 0.3;
    let far = with(alpha, 1e6);
    let half = with(0.5 * alpha, 1.0);
    let full = with(alpha, 1.0);
    for i in 0..distances.len() {
        for k in 0..setup.bars.len() {
            for n in [2, 4] {
                let c0 = coefficient(&newton, i, k, n);
                let c = coefficient(&far, i, k, n);
                let rel = (c - (1.0 + alpha) * c0).norm() / c0.norm();
                assert!(
                    rel < 1e-10,
                    "lambda -> inf at d0[{i}], bar {k}, n = {n}: {rel:e}"
                );
                // Linear in alpha: full - newton = 2 (half - newton).
                let (h, f) = (coefficient(&half, i, k, n), coefficient(&full, i, k, n));
                let rel = ((f - c0) - 2.0 * (h - c0)).norm() / (f - c0).norm();
                assert!(
                    rel < 1e-10,
                    "linearity at d0[{i}], bar {k}, n = {n}: {rel:e}"
                );
            }
        }
    }
}

#[test]
fn a_short_range_leaves_newton() {
    // At d0 = 0.35 m a bar's tip passes ~0.1 m from the detector's nodes; lambda = 0.6 h (h
    // the paper rule's coarsest point spacing, a few mm, the shortest range allowed being
    // h / 2) leaves e^(-0.1 m / lambda) < 1e-9 of alpha at the nearest pair.
    let res = Resolution::paper();
    let (h, _) = Setup::paper().coarsest_spacing(&res);
    let range = 0.6 * h;
    let setup = Setup {
        yukawa: Some(Yukawa { alpha: 1.0, range }),
        ..Setup::paper()
    };
    let newton = Engine::new(Setup::paper(), res)
        .unwrap()
        .sweep(&[0.35])
        .unwrap();
    let yukawa = Engine::new(setup, res).unwrap().sweep(&[0.35]).unwrap();
    for k in 0..2 {
        let (c0, c) = (coefficient(&newton, 0, k, 2), coefficient(&yukawa, 0, k, 2));
        let rel = (c - c0).norm() / c0.norm();
        assert!(rel < 1e-6, "bar {k}: {rel:e} (range {range} m)");
    }
}

#[test]
fn pure_newton_is_unchanged_bit_for_bit() {
    // `yukawa: None` runs the Newton loops: the same numbers as a setup built without it.
    let res = Resolution::paper();
    let a = Engine::new(Setup::paper(), res)
        .unwrap()
        .sweep(&[0.3])
        .unwrap();
    let b = Engine::new(
        Setup {
            yukawa: None,
            ..Setup::paper()
        },
        res,
    )
    .unwrap()
    .sweep(&[0.3])
    .unwrap();
    assert_eq!(a, b);
}

#[test]
fn closed_form_bars_add_the_yukawa_part_of_their_points() {
    // Prism and rod give Newton in closed form and the Yukawa part from the bar rule: at a
    // fine enough rule the prism agrees with the point model under the same law.
    let yukawa = Some(Yukawa {
        alpha: 2.0,
        range: 0.1,
    });
    let setup = Setup {
        yukawa,
        ..Setup::paper()
    };
    let points = Resolution::converged();
    let prism = Resolution {
        bar_model: BarModel::Prism,
        ..points
    };
    let a = Engine::new(setup.clone(), points)
        .unwrap()
        .sweep(&[0.3])
        .unwrap();
    let b = Engine::new(setup.clone(), prism)
        .unwrap()
        .sweep(&[0.3])
        .unwrap();
    let newton = Engine::new(Setup::paper(), prism)
        .unwrap()
        .sweep(&[0.3])
        .unwrap();
    for k in 0..2 {
        let (ca, cb, c0) = (
            coefficient(&a, 0, k, 2),
            coefficient(&b, 0, k, 2),
            coefficient(&newton, 0, k, 2),
        );
        assert!((ca - cb).norm() < 1e-6 * ca.norm(), "bar {k}: {ca} vs {cb}");
        // The Yukawa part is there and of the size alpha e^(-d/lambda) makes it.
        assert!(
            (cb - c0).norm() > 1e-3 * c0.norm(),
            "bar {k}: {cb} vs Newton {c0}"
        );
    }
}

#[test]
fn a_range_the_rules_cannot_resolve_is_refused_naming_yukawa_range() {
    let res = Resolution::paper();
    let setup = Setup {
        yukawa: Some(Yukawa {
            alpha: 1.0,
            range: 1e-5,
        }),
        ..Setup::paper()
    };
    let err = Engine::new(setup, res).unwrap_err().to_string();
    assert!(err.starts_with("yukawa.range = "), "{err}");
    assert!(err.contains("at least") && !err.contains('\n'), "{err}");
    for (alpha, range, field) in [
        (f64::NAN, 1.0, "yukawa.alpha"),
        (1.0, 0.0, "yukawa.range"),
        (1.0, -1.0, "yukawa.range"),
        (1.0, f64::INFINITY, "yukawa.range"),
    ] {
        let setup = Setup {
            yukawa: Some(Yukawa { alpha, range }),
            ..Setup::paper()
        };
        let err = setup.validate().unwrap_err().to_string();
        assert!(err.starts_with(field), "{err}");
    }
}

/// A rigid test mass under the Yukawa law (its six-coordinate kernel): a uniform sphere pulled
/// by a point mass orbiting beside it feels G M m p / |p|^3 [1 + alpha (1 + r/lambda)
/// e^(-r/lambda) Phi(R/lambda)] (the sphere's form factor; the point's is 1) towards the point
/// at p, and no torque about its centre, at every angle of the turn, to 1e-10. The sphere's
/// rule is raised on every coordinate (its radial order against e^(r/lambda) across it).
#[test]
fn a_test_mass_sphere_matches_the_yukawa_closed_form_to_1e_10() {
    use std::sync::atomic::AtomicBool;
    let (radius, mass, m) = (0.1, 10.0, 0.5);
    let rotor = Body {
        shape: BodyShape::Points(PointCloud {
            x: vec![0.05],
            y: vec![0.0],
            z: vec![0.02],
            m: vec![m],
        }),
        x: 0.03,
        y: 0.0,
        z: 0.01,
        phase_offset: 0.0,
    };
    let raised = Resolution {
        detector: DetectorRule {
            length: AxisRule::new(1, 14),
            width: AxisRule::new(1, 24),
            height: AxisRule::new(48, 1),
        },
        ..Resolution::test_mass()
    };
    let d0 = 0.22;
    for (alpha, lambda) in [(0.7, 0.05), (-1.3, 0.2), (2.0, 1.0)] {
        let setup = TestMassSetup {
            test_mass: TestMass {
                shape: TestMassShape::Sphere { radius },
                mass,
            },
            bodies: vec![rotor.clone()],
            gravitational_constant: G_CODATA_2018,
            yukawa: Some(Yukawa {
                alpha,
                range: lambda,
            }),
        };
        let engine = TestMassEngine::new(setup.clone(), raised).unwrap();
        let samples = engine
            .samples_cancellable(d0, &AtomicBool::new(false))
            .unwrap();
        let mut worst = (0.0f64, 0.0f64);
        for (j, s) in samples[0].iter().enumerate() {
            let angle = std::f64::consts::TAU * j as f64 / raised.angles as f64;
            let mut placed = PointCloud::default();
            setup.bodies[0].point_cloud(&raised.body).place_into(
                angle,
                gravkernel::nalgebra::Vector3::from(setup.centre(0, d0)),
                &mut placed,
            );
            let p = [placed.x[0], placed.y[0], placed.z[0]];
            let r = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
            let factor = 1.0
                + alpha * (1.0 + r / lambda) * (-r / lambda).exp() * form_factor(radius / lambda);
            let exact = p.map(|c| G_CODATA_2018 * mass * m * c / r.powi(3) * factor);
            let size = G_CODATA_2018 * mass * m / (r * r);
            let force_off = (0..3)
                .map(|a| (s[a] - exact[a]).powi(2))
                .sum::<f64>()
                .sqrt();
            let torque = (3..6).map(|a| s[a] * s[a]).sum::<f64>().sqrt();
            worst.0 = worst.0.max(force_off / size);
            worst.1 = worst.1.max(torque / (size * radius));
        }
        assert!(
            worst.0 < 1e-10 && worst.1 < 1e-10,
            "alpha = {alpha}, lambda = {lambda}: force off by {:e}, torque {:e}",
            worst.0,
            worst.1
        );
    }
}
