//! `body_field`: the field of a bare prism against a dense quadrature near it, finite on its
//! faces, edges and corners, Poisson's equation inside, and a clear error on a point mass.

use gravkernel::numerics::quadrature::gauss_legendre;
use gravkernel::*;

fn bar() -> Bar {
    Bar {
        length: 0.5,
        width: 0.1,
        height: 0.2,
        mass: 20.0,
        x: 0.0,
        z: 0.0,
        phase_offset: 0.0,
        eccentricity: [0.0, 0.0],
    }
}

fn prism() -> Resolution {
    Resolution {
        bar_model: BarModel::Prism,
        ..Resolution::converged()
    }
}

/// The field over G of the centred `bar` at `p` by 16^3 sub-boxes of an 8^3 Gauss rule each.
fn dense_quadrature(bar: &Bar, p: [f64; 3]) -> [f64; 3] {
    let (t, w) = gauss_legendre(8);
    let size = [bar.length, bar.width, bar.height];
    let rho = bar.mass / (size[0] * size[1] * size[2]);
    let k = 16;
    let h = size.map(|s| s / k as f64);
    let mut g = [0.0; 3];
    for (i, j, l) in (0..k).flat_map(|i| (0..k).flat_map(move |j| (0..k).map(move |l| (i, j, l)))) {
        let lo = [i, j, l];
        for (a, wa) in t.iter().zip(&w) {
            for (b, wb) in t.iter().zip(&w) {
                for (c, wc) in t.iter().zip(&w) {
                    let x = [a, b, c];
                    let q: [f64; 3] = std::array::from_fn(|d| {
                        -0.5 * size[d] + h[d] * (lo[d] as f64 + 0.5 + 0.5 * x[d])
                    });
                    let dm = rho * wa * wb * wc * h[0] * h[1] * h[2] / 8.0;
                    let r = [q[0] - p[0], q[1] - p[1], q[2] - p[2]];
                    let r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
                    let s = dm / (r2 * r2.sqrt());
                    for d in 0..3 {
                        g[d] += s * r[d];
                    }
                }
            }
        }
    }
    g
}

#[test]
fn prism_field_matches_a_dense_quadrature_near_the_body() {
    let b = bar();
    let points = [[0.0, 0.1, 0.0], [0.3, 0.02, 0.05], [-0.1, -0.08, 0.15]];
    let got = body_field(FieldSource::Bar(&b), &prism(), 1.0, 0.0, [0.0; 3], &points).unwrap();
    for (p, g) in points.iter().zip(&got) {
        let want = dense_quadrature(&b, *p);
        let scale = want.iter().map(|x| x * x).sum::<f64>().sqrt();
        for d in 0..3 {
            assert!(
                (g[d] - want[d]).abs() < 1e-12 * scale,
                "{p:?}[{d}]: {} vs {}",
                g[d],
                want[d]
            );
        }
    }
}

#[test]
fn prism_field_is_finite_on_faces_edges_and_corners_and_obeys_poisson_inside() {
    let b = bar();
    let (hx, hy, hz) = (0.25, 0.05, 0.1);
    let on_surface = [
        [hx, 0.0, 0.0],
        [0.0, hy, 0.0],
        [hx, hy, 0.0],
        [hx, hy, hz],
        [0.1, -hy, hz],
    ];
    let got = body_field(
        FieldSource::Bar(&b),
        &prism(),
        1.0,
        0.3,
        [1.0, 2.0, 0.5],
        &[[0.0; 3]],
    );
    assert!(got.is_ok());
    let got = body_field(
        FieldSource::Bar(&b),
        &prism(),
        1.0,
        0.0,
        [0.0; 3],
        &on_surface,
    )
    .unwrap();
    assert!(got.iter().flatten().all(|x| x.is_finite()), "{got:?}");
    // Inside, div g = -4 pi G rho (central differences of the exact interior field).
    let rho = b.mass / (0.5 * 0.1 * 0.2);
    let p = [0.05, 0.01, -0.03];
    let h = 1e-4;
    let mut div = 0.0;
    for d in 0..3 {
        let (mut a, mut c) = (p, p);
        a[d] += h;
        c[d] -= h;
        let f = body_field(FieldSource::Bar(&b), &prism(), 1.0, 0.0, [0.0; 3], &[a, c]).unwrap();
        div += (f[0][d] - f[1][d]) / (2.0 * h);
    }
    let want = -4.0 * std::f64::consts::PI * rho;
    assert!(
        (div - want).abs() < 1e-5 * want.abs(),
        "div g = {div}, -4 pi rho = {want}"
    );
}

#[test]
fn a_turned_and_moved_bar_gives_the_rotated_field() {
    let b = bar();
    let angle = 0.7;
    let (s, c) = f64::sin_cos(angle);
    let centre = [1.0, -2.0, 0.3];
    let own = [0.2, 0.3, 0.1];
    let p = [
        centre[0] + c * own[0] - s * own[1],
        centre[1] + s * own[0] + c * own[1],
        centre[2] + own[2],
    ];
    let f0 = body_field(FieldSource::Bar(&b), &prism(), 1.0, 0.0, [0.0; 3], &[own]).unwrap()[0];
    let f = body_field(FieldSource::Bar(&b), &prism(), 1.0, angle, centre, &[p]).unwrap()[0];
    let want = [c * f0[0] - s * f0[1], s * f0[0] + c * f0[1], f0[2]];
    for d in 0..3 {
        assert!((f[d] - want[d]).abs() < 1e-13 * f0[1].abs());
    }
}

#[test]
fn a_point_on_a_point_mass_is_refused_by_name() {
    let cloud = PointCloud {
        x: vec![0.1],
        y: vec![0.0],
        z: vec![0.0],
        m: vec![1.0],
    };
    let body = Body {
        shape: BodyShape::Points(cloud),
        x: 0.0,
        y: 0.0,
        z: 0.0,
        phase_offset: 0.0,
    };
    let res = Resolution::converged();
    let f = body_field(
        FieldSource::Body(&body),
        &res,
        1.0,
        0.0,
        [0.0; 3],
        &[[0.0, 0.1, 0.0]],
    )
    .unwrap();
    // Newton: m (r_e - p) / |r_e - p|^3 with r_e - p = (0.1, -0.1, 0).
    let want = 0.1 / 0.02_f64.powf(1.5);
    assert!((f[0][0] - want).abs() < 1e-12 * want && (f[0][1] + want).abs() < 1e-12 * want);
    let e = body_field(
        FieldSource::Body(&body),
        &res,
        1.0,
        0.0,
        [0.0; 3],
        &[[1.0, 1.0, 1.0], [0.1, 0.0, 0.0]],
    )
    .unwrap_err();
    assert!(e.to_string().contains("points[1]"), "{e}");
}

fn one_mass_at(x: f64) -> Body {
    Body {
        shape: BodyShape::Points(PointCloud {
            x: vec![x, -x],
            y: vec![0.0, 0.0],
            z: vec![0.0, 0.0],
            m: vec![1.0, 1.0],
        }),
        x: 0.0,
        y: 0.0,
        z: 0.0,
        phase_offset: 0.0,
    }
}

#[test]
fn a_point_on_a_turned_or_moved_point_mass_is_refused_despite_rounding() {
    // Turned by 90 deg the mass at (0.1, 0, 0) lands at (6e-18, 0.1, 0), and moved by 0.2 it
    // lands at 0.30000000000000004: the plain sum gives 1e34 and 3e32 there, finite noise.
    let body = one_mass_at(0.1);
    let res = Resolution::converged();
    let turned = body_field(
        FieldSource::Body(&body),
        &res,
        1.0,
        std::f64::consts::FRAC_PI_2,
        [0.0; 3],
        &[[0.0, 0.1, 0.0]],
    );
    assert!(
        matches!(turned, Err(Error::SingularFieldPoint { index: 0, .. })),
        "{turned:?}"
    );
    let moved = body_field(
        FieldSource::Body(&body),
        &res,
        1.0,
        0.0,
        [0.2, 0.0, 0.0],
        &[[1.0, 2.0, 3.0], [0.3, 0.0, 0.0]],
    );
    assert!(
        matches!(moved, Err(Error::SingularFieldPoint { index: 1, .. })),
        "{moved:?}"
    );
    // A point a micrometre off the mass is not on it: Newton's law, to rounding.
    let near = body_field(
        FieldSource::Body(&body),
        &res,
        1.0,
        0.0,
        [0.2, 0.0, 0.0],
        &[[0.3 + 1e-6, 0.0, 0.0]],
    )
    .unwrap();
    let want = -(1.0 / 1e-12 + 1.0 / (0.2 + 1e-6_f64).powi(2));
    assert!((near[0][0] - want).abs() < 1e-6 * want.abs(), "{near:?}");
}

#[test]
fn a_bare_body_is_named_body_and_long_or_cancelled_calls_stop() {
    let mut b = bar();
    b.mass = -1.0;
    let e = body_field(
        FieldSource::Bar(&b),
        &Resolution::converged(),
        1.0,
        0.0,
        [0.0; 3],
        &[[1.0, 1.0, 1.0]],
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("body.mass") && !e.contains("bars[0]"), "{e}");
    let b = bar();
    let points = vec![[1.0, 1.0, 1.0]; 1000];
    // Over a budget: refused before any work.
    let small = FieldLimits {
        budget: limits::Budget {
            max_interactions: 10.0,
        },
        cancel: None,
    };
    let e = body_field_limited(
        FieldSource::Bar(&b),
        &Resolution::converged(),
        1.0,
        0.0,
        [0.0; 3],
        &points,
        small,
    )
    .unwrap_err();
    assert!(matches!(e, Error::TooLarge { .. }), "{e}");
    // A set cancel flag stops the call.
    let cancel = std::sync::atomic::AtomicBool::new(true);
    let e = body_field_limited(
        FieldSource::Bar(&b),
        &Resolution::converged(),
        1.0,
        0.0,
        [0.0; 3],
        &points,
        FieldLimits {
            cancel: Some(&cancel),
            ..FieldLimits::default()
        },
    )
    .unwrap_err();
    assert!(matches!(e, Error::Interrupted), "{e}");
}
