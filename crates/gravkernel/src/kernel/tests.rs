//! Unit tests of the kernel: every path against the reference double loop.

use crate::detector::{DetectorNodes, FreeFreeBeam};
use crate::geometry::PointCloud;
use crate::kernel::*;
use crate::numerics::resolution::Resolution;
use crate::numerics::DetectorModel;
use crate::setup::Setup;

#[test]
fn each_interaction_is_exact_to_1e_14_from_micrometres_to_kilometres() {
    // One source against one block of nodes at distances spanning 12 decades: every path
    // must agree with exact sqrt and division to 1e-14 relative, interaction by interaction.
    for k in 0..=120 {
        let r = 10f64.powf(-6.0 + 0.1 * k as f64);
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
        let exact = modal_sum_reference(&nodes, &source);
        let packed = PackedNodes::new(&nodes);
        for path in [KernelPath::Portable, KernelPath::Avx2, KernelPath::Avx512] {
            if path.is_supported() {
                let got = modal_sum_with(path, &packed, &source);
                let rel = (got - exact).abs() / exact.abs();
                assert!(rel < 1e-14, "{path:?} at r = {r:e}: relative error {rel:e}");
            }
        }
    }
}

#[test]
fn every_supported_path_matches_the_reference() {
    let setup = Setup::paper();
    let res = Resolution::paper();
    let beam: &FreeFreeBeam = &setup.detector;
    let nodes = DetectorNodes::new(beam, DetectorModel::Volume, &res.detector).unwrap();
    let packed = PackedNodes::new(&nodes);
    let mut cloud = PointCloud::default();
    setup.bars[0].point_cloud(&res.bar).place_into(
        1.3,
        nalgebra::Vector3::new(0.1, 0.3, 0.0),
        &mut cloud,
    );
    let reference = modal_sum_reference(&nodes, &cloud);
    for path in [KernelPath::Portable, KernelPath::Avx2, KernelPath::Avx512] {
        if path.is_supported() {
            let fast = modal_sum_with(path, &packed, &cloud);
            let rel = (fast - reference).abs() / reference.abs();
            assert!(rel < 1e-12, "{path:?}: {fast} vs {reference} ({rel:e})");
        }
    }
}

#[test]
fn term_magnitudes_bound_the_sum_and_match_a_single_term() {
    let setup = Setup::paper();
    let res = Resolution::converged();
    let nodes = DetectorNodes::new(&setup.detector, DetectorModel::Volume, &res.detector).unwrap();
    let packed = PackedNodes::new(&nodes);
    let mut cloud = PointCloud::default();
    setup.bars[0].point_cloud(&res.bar).place_into(
        0.4,
        nalgebra::Vector3::new(0.0, 30.0, 0.0),
        &mut cloud,
    );
    let sum = modal_sum_with(KernelPath::Portable, &packed, &cloud);
    let t = term_magnitudes(&packed, &cloud);
    // The free-free mode cancels the uniform pull: 30 m away the terms are far larger than
    // their sum.
    assert!(t.abs_sum > 1e3 * sum.abs(), "{t:?} vs {sum}");
    assert!(t.lane_norm <= t.abs_sum && t.lane_norm * (nodes.len() as f64).sqrt() >= t.abs_sum);
    assert!(t.peak_partial >= sum.abs() * (1.0 - 1e-12) && t.peak_partial <= t.abs_sum);
    // One source, one node: one term, whose magnitude is the sum's.
    let one = DetectorNodes {
        x: vec![0.0],
        y: vec![0.0],
        z: vec![0.0],
        px: vec![0.7],
        py: vec![-0.2],
        pz: vec![0.1],
    };
    let source = PointCloud {
        x: vec![0.3],
        y: vec![0.2],
        z: vec![-0.1],
        m: vec![2.0],
    };
    let packed = PackedNodes::new(&one);
    let t = term_magnitudes(&packed, &source);
    let exact = modal_sum_reference(&one, &source);
    assert!((t.abs_sum - exact.abs()).abs() <= 1e-15 * exact.abs());
    assert!((t.peak_partial - exact.abs()).abs() <= 1e-15 * exact.abs());
}

#[test]
fn every_generalised_path_matches_the_plain_projection() {
    // A test mass's six coordinates on 27 nodes (a partial last block) against an irregular
    // cloud: each path's six sums equal the plain loop of field_over_g to 1e-14 of the
    // terms' magnitudes, and the portable path is the same loop bit for bit per node block.
    use crate::detector::{GeneralisedNodes, RIGID_COORDINATES};
    let mut nodes = GeneralisedNodes::with_coordinates(&RIGID_COORDINATES);
    for i in 0..27 {
        let t = i as f64;
        let r = [
            0.1 * (t * 0.37).sin(),
            0.08 * (t * 0.91).cos(),
            0.05 * (t * 1.3).sin(),
        ];
        let m = 1.0 + 0.1 * t;
        nodes.push(
            r,
            &[
                [m, 0.0, 0.0],
                [0.0, m, 0.0],
                [0.0, 0.0, m],
                [0.0, -m * r[2], m * r[1]],
                [m * r[2], 0.0, -m * r[0]],
                [-m * r[1], m * r[0], 0.0],
            ],
        );
    }
    let sources = PointCloud {
        x: (0..37).map(|e| 0.5 + 0.01 * e as f64).collect(),
        y: (0..37)
            .map(|e| 0.3 - 0.02 * (e as f64 * 0.7).sin())
            .collect(),
        z: (0..37).map(|e| 0.05 * (e as f64 * 1.1).cos()).collect(),
        m: (0..37).map(|e| 0.2 + 0.01 * e as f64).collect(),
    };
    let plain = nodes.project(|x, y, z| field_over_g([x, y, z], &sources));
    let scale = generalised_magnitudes(&nodes, &sources);
    for path in [KernelPath::Portable, KernelPath::Avx2, KernelPath::Avx512] {
        let fast = generalised_sums_with(path, &nodes, &sources, None);
        for ((f, p), s) in fast.iter().zip(&plain).zip(&scale) {
            assert!(
                (f - p).abs() <= 1e-14 * s,
                "{path:?}: {f} vs {p} (scale {s})"
            );
        }
    }
    // Under the Yukawa law every path, SIMD loops included, is the plain loop of
    // field_over_g_yukawa to 1e-14 of the terms' magnitudes times the largest factor: ranges
    // below, at and far above the pairs' distances (0.2 to 0.8 m), the whole force and the
    // Yukawa part alone, and a range so short that every exponential underflows to 0.
    for law in [
        YukawaLaw::whole(0.7, 0.3),
        YukawaLaw::whole(-1.5, 0.05),
        YukawaLaw::yukawa_part(2.0, 1.0),
        YukawaLaw::yukawa_part(1.0, 100.0),
        YukawaLaw::whole(1.0, 1e-4),
    ] {
        let plain = nodes.project(|x, y, z| field_over_g_yukawa([x, y, z], &sources, law));
        for path in [KernelPath::Portable, KernelPath::Avx2, KernelPath::Avx512] {
            let fast = generalised_sums_with(path, &nodes, &sources, Some(law));
            for ((f, p), s) in fast.iter().zip(&plain).zip(&scale) {
                assert!(
                    (f - p).abs() <= 1e-14 * s * law.max_abs_factor(),
                    "{path:?} {law:?}: {f} vs {p} (scale {s})"
                );
            }
        }
    }
}
