//! The Yukawa kernels (docs/design.md#yukawa-interaction): the vector exponential against `f64::exp`, every path
//! against the reference double loop (fixed cases and proptest), the generalised-coordinate
//! (test-mass) paths against the portable one, and the Yukawa part as the whole law less
//! Newton's.

use gravkernel::low_level::*;
use gravkernel::{DetectorModel, DetectorNodes, PointCloud, Resolution, Setup};
use proptest::prelude::*;

const PATHS: [KernelPath; 3] = [KernelPath::Portable, KernelPath::Avx2, KernelPath::Avx512];

/// Distance in ulps of `got` from `want` (both positive normal numbers).
fn ulps(got: f64, want: f64) -> f64 {
    (got - want).abs() / (want * f64::EPSILON)
}

#[test]
fn exp_is_within_3_ulp_of_the_standard_library_and_underflows_to_zero() {
    // 2e5 arguments from 0 to the underflow bound, on every path, lane by lane.
    let count = 200_000;
    let mut worst = [0.0f64; 3];
    for start in (0..count).step_by(LANES) {
        let x: [f64; LANES] =
            std::array::from_fn(|l| EXP_UNDERFLOW * ((start + l) as f64 / count as f64).powi(2));
        for (p, path) in PATHS.iter().enumerate() {
            let got = exp_neg_with(*path, x);
            for l in 0..LANES {
                worst[p] = worst[p].max(ulps(got[l], (-x[l]).exp()));
            }
        }
    }
    assert!(
        worst.iter().all(|w| *w <= 3.0),
        "worst ulps per path: {worst:?}"
    );
    // Small arguments, where e^(-x) ~ 1 - x must keep x's digits.
    for k in 0..=300 {
        let x = 10f64.powf(-18.0 + 0.06 * k as f64);
        assert!(ulps(exp_neg(x), (-x).exp()) <= 2.0, "x = {x:e}");
    }
    // Past the bound: e^(-x) below e^(-708) = 3.3e-308, or 0 (exactly 0 on the portable
    // path), never negative nor NaN.
    let subnormal: [f64; LANES] = [708.0001, 709.0, 710.0, 720.0, 730.0, 740.0, 745.2, 745.99];
    for path in PATHS {
        for v in exp_neg_with(path, subnormal) {
            assert!(
                (0.0..=(-EXP_UNDERFLOW).exp()).contains(&v),
                "{path:?}: {v:e}"
            );
        }
    }
    assert_eq!(exp_neg(708.0001), 0.0);
    // From EXP_ZERO on, infinity and NaN: exactly 0 on every path.
    let far = [
        EXP_ZERO,
        800.0,
        1e4,
        1e300,
        f64::MAX,
        f64::INFINITY,
        f64::NAN,
        -f64::NAN,
    ];
    for path in PATHS {
        assert_eq!(exp_neg_with(path, far), [0.0; LANES], "{path:?}");
    }
    assert_eq!(exp_neg(0.0), 1.0);
}

fn one_block(r: f64) -> (DetectorNodes, PointCloud) {
    let nodes = DetectorNodes {
        x: (0..LANES).map(|l| -r * (1.0 + 0.01 * l as f64)).collect(),
        y: vec![0.3 * r; LANES],
        z: vec![-0.2 * r; LANES],
        px: (0..LANES).map(|l| if l == 3 { 1.0 } else { 0.0 }).collect(),
        py: vec![0.0; LANES],
        pz: vec![0.0; LANES],
    };
    let source = PointCloud {
        x: vec![0.0],
        y: vec![0.0],
        z: vec![0.0],
        m: vec![1.0],
    };
    (nodes, source)
}

#[test]
fn each_yukawa_interaction_is_exact_to_1e_14_over_ranges_and_distances() {
    // r / lambda from 1e-6 to 700: the factor 1 + alpha (1 + x) e^(-x) on every path to 1e-14.
    for k in 0..=60 {
        let r = 10f64.powf(-4.0 + 0.1 * k as f64);
        let (nodes, source) = one_block(r);
        let packed = PackedNodes::new(&nodes);
        for ratio in [1e-6, 0.01, 0.5, 1.0, 3.0, 30.0, 700.0] {
            let law = YukawaLaw::whole(-0.4, r / ratio);
            let exact = modal_sum_yukawa_reference(&nodes, &source, law);
            for path in PATHS.into_iter().filter(|p| p.is_supported()) {
                let got = modal_sum_yukawa_with(path, &packed, &source, law);
                let rel = (got - exact).abs() / exact.abs();
                assert!(
                    rel < 1e-14,
                    "{path:?}, r = {r:e}, r/lambda = {ratio}: {rel:e}"
                );
            }
        }
    }
}

fn paper_nodes_and_bar(angle: f64, y: f64) -> (DetectorNodes, PointCloud) {
    let setup = Setup::paper();
    let res = Resolution::paper();
    let nodes = DetectorNodes::new(&setup.detector, DetectorModel::Volume, &res.detector).unwrap();
    let mut cloud = PointCloud::default();
    setup.bars[0].point_cloud(&res.bar).place_into(
        angle,
        nalgebra::Vector3::new(0.1, y, 0.0),
        &mut cloud,
    );
    (nodes, cloud)
}

#[test]
fn every_supported_yukawa_path_matches_the_reference_and_the_part_is_whole_less_newton() {
    let (nodes, cloud) = paper_nodes_and_bar(1.3, 0.3);
    let packed = PackedNodes::new(&nodes);
    let (whole, part) = (
        YukawaLaw::whole(1.5, 0.07),
        YukawaLaw::yukawa_part(1.5, 0.07),
    );
    let reference = modal_sum_yukawa_reference(&nodes, &cloud, whole);
    let newton = modal_sum_reference(&nodes, &cloud);
    for path in PATHS.into_iter().filter(|p| p.is_supported()) {
        let fast = modal_sum_yukawa_with(path, &packed, &cloud, whole);
        let rel = (fast - reference).abs() / reference.abs();
        assert!(rel < 1e-12, "{path:?}: {fast} vs {reference} ({rel:e})");
        let split = modal_sum_yukawa_with(path, &packed, &cloud, part) + newton;
        let rel = (split - reference).abs() / reference.abs();
        assert!(
            rel < 1e-12,
            "{path:?}: part + Newton {split} vs {reference} ({rel:e})"
        );
    }
    // The law chosen once per call: `None` is the Newton loop itself, bit for bit.
    assert_eq!(
        modal_sum_under(&packed, &cloud, None).to_bits(),
        modal_sum(&packed, &cloud).to_bits()
    );
}

/// sum_n sum_e |m_e p_n . (r_e - r_n)| / |r_e - r_n|^3: the size the sum's rounding is
/// relative to.
fn magnitude_sum(nodes: &DetectorNodes, cloud: &PointCloud) -> f64 {
    let mut total = 0.0;
    for n in 0..nodes.len() {
        for e in 0..cloud.len() {
            let d = [
                cloud.x[e] - nodes.x[n],
                cloud.y[e] - nodes.y[n],
                cloud.z[e] - nodes.z[n],
            ];
            let r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
            let dot = nodes.px[n] * d[0] + nodes.py[n] * d[1] + nodes.pz[n] * d[2];
            total += (cloud.m[e] * dot).abs() / (r2 * r2.sqrt());
        }
    }
    total
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Every SIMD path agrees with the portable scalar path for any geometry and law.
    #[test]
    fn simd_yukawa_paths_agree_with_the_portable_path(
        angle in 0.0..std::f64::consts::TAU,
        y in 0.28f64..5.0,
        alpha in -10.0f64..10.0,
        log_range in -2.5f64..3.0,
        newton in prop::bool::ANY,
    ) {
        let (nodes, cloud) = paper_nodes_and_bar(angle, y);
        let packed = PackedNodes::new(&nodes);
        let range = 10f64.powf(log_range);
        let law = if newton {
            YukawaLaw::whole(alpha, range)
        } else {
            YukawaLaw::yukawa_part(alpha, range)
        };
        let portable = modal_sum_yukawa_with(KernelPath::Portable, &packed, &cloud, law);
        // The sum cancels (a free-free mode ignores a uniform pull): compare against the
        // magnitudes' scale, the size its rounding is relative to.
        let scale = magnitude_sum(&nodes, &cloud) * law.max_abs_factor();
        for path in [KernelPath::Avx2, KernelPath::Avx512] {
            if path.is_supported() {
                let fast = modal_sum_yukawa_with(path, &packed, &cloud, law);
                prop_assert!((fast - portable).abs() <= 1e-13 * scale,
                    "{:?}: {} vs {} (scale {})", path, fast, portable, scale);
            }
        }
    }
}

/// The paper's detector nodes as a rigid body's six coordinates (unit weights): the test
/// mass's kind of generalised nodes, on a grid the size of the beam.
fn rigid_nodes(nodes: &DetectorNodes) -> gravkernel::GeneralisedNodes {
    let mut rigid = gravkernel::GeneralisedNodes::with_coordinates(&gravkernel::RIGID_COORDINATES);
    for n in 0..nodes.len() {
        let r = [nodes.x[n], nodes.y[n], nodes.z[n]];
        rigid.push(
            r,
            &[
                [1.0, 0.0, 0.0],
                [0.0, 1.0, 0.0],
                [0.0, 0.0, 1.0],
                [0.0, -r[2], r[1]],
                [r[2], 0.0, -r[0]],
                [-r[1], r[0], 0.0],
            ],
        );
    }
    rigid
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    /// The generalised-coordinate sums (a rigid body's six) under the Yukawa law: every SIMD
    /// path agrees with the portable one for any geometry and law.
    #[test]
    fn simd_yukawa_generalised_paths_agree_with_the_portable_path(
        angle in 0.0..std::f64::consts::TAU,
        y in 0.28f64..5.0,
        alpha in -10.0f64..10.0,
        log_range in -2.5f64..3.0,
        newton in prop::bool::ANY,
    ) {
        let (nodes, cloud) = paper_nodes_and_bar(angle, y);
        let rigid = rigid_nodes(&nodes);
        let range = 10f64.powf(log_range);
        let law = if newton {
            YukawaLaw::whole(alpha, range)
        } else {
            YukawaLaw::yukawa_part(alpha, range)
        };
        let portable = generalised_sums_with(KernelPath::Portable, &rigid, &cloud, Some(law));
        let scale = generalised_magnitudes(&rigid, &cloud);
        for path in [KernelPath::Avx2, KernelPath::Avx512] {
            if path.is_supported() {
                let fast = generalised_sums_with(path, &rigid, &cloud, Some(law));
                for ((f, p), s) in fast.iter().zip(&portable).zip(&scale) {
                    prop_assert!((f - p).abs() <= 1e-13 * s * law.max_abs_factor(),
                        "{:?}: {} vs {} (scale {})", path, f, p, s);
                }
            }
        }
    }
}

/// |got - want| in units of the spacing of doubles at `want` (a positive normal number).
fn spacing_ulps(got: f64, want: f64) -> f64 {
    (got - want).abs() / (f64::from_bits(want.to_bits() + 1) - want)
}

#[test]
fn exp_max_ulp_error_over_the_whole_range() {
    // 4e6 arguments evenly spread over [0, EXP_UNDERFLOW] (and the first 1e5 of them again
    // on [0, 1e-3]), every path lane by lane: the worst error in ulps (the spacing of
    // doubles at f64::exp's value) is the figure exp.rs and docs/design.md quote.
    let count = 4_000_000;
    let mut worst = [0.0f64; 3];
    for start in (0..count).step_by(LANES) {
        let x: [f64; LANES] = std::array::from_fn(|l| {
            let k = (start + l) as f64;
            if start < 100_000 {
                1e-3 * k / 1e5
            } else {
                EXP_UNDERFLOW * k / (count - 1) as f64
            }
        });
        for (p, path) in PATHS.iter().enumerate() {
            let got = exp_neg_with(*path, x);
            for l in 0..LANES {
                worst[p] = worst[p].max(spacing_ulps(got[l], (-x[l]).exp()));
            }
        }
    }
    assert!(
        worst[0] <= 1.0 && worst[1] <= 1.0 && worst[2] <= 2.0,
        "worst ulps per path: {worst:?}"
    );
    // Above EXP_UNDERFLOW, where e^(-x) would be subnormal, up to EXP_ZERO: exactly 0.
    for k in 1..=1000 {
        let x = [EXP_UNDERFLOW + (EXP_ZERO - EXP_UNDERFLOW) * k as f64 / 1000.0; LANES];
        for path in PATHS {
            assert_eq!(exp_neg_with(path, x), [0.0; LANES], "{path:?} at {}", x[0]);
        }
    }
}
