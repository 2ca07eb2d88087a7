//! 7. Fast kernel vs reference, and thread-count independence.

use crate::support::*;
use gravkernel::low_level::{self as kernel, KernelPath, PackedNodes};
use gravkernel::*;
use proptest::prelude::*;
use std::f64::consts::PI;

/// Sum of |terms| of the modal sum, the scale against which two summation orders can be compared
/// (the sum itself cancels strongly because integral U = 0).
fn absolute_scale(nodes: &DetectorNodes, cloud: &PointCloud) -> f64 {
    let mut s = 0.0;
    for n in 0..nodes.len() {
        for e in 0..cloud.len() {
            let d = [
                cloud.x[e] - nodes.x[n],
                cloud.y[e] - nodes.y[n],
                cloud.z[e] - nodes.z[n],
            ];
            let r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
            let p = nodes.px[n].abs() + nodes.py[n].abs() + nodes.pz[n].abs();
            s += cloud.m[e] * p / r2;
        }
    }
    s
}

fn cloud_strategy() -> impl Strategy<Value = PointCloud> {
    prop::collection::vec(
        (-0.5..1.5f64, 0.02..1.0f64, -0.3..0.3f64, 1e-3..2.0f64),
        1..40,
    )
    .prop_map(|points| PointCloud {
        x: points.iter().map(|p| p.0).collect(),
        y: points.iter().map(|p| p.1).collect(),
        z: points.iter().map(|p| p.2).collect(),
        m: points.iter().map(|p| p.3).collect(),
    })
}

proptest! {
    #![proptest_config(config(48))]

    /// The chunked, padded production kernel (and each SIMD path the CPU supports) computes the
    /// same sum as the plain double loop, to 1e-12 of the sum of |terms|. That is the right
    /// scale for two summation orders: the modal sum cancels by design (integral U = 0), so for
    /// a random cloud the result itself can be far smaller than its terms. Node sets: 3D
    /// converged (864 nodes), 1D paper (144) and 21 nodes (not a multiple of the 8 lanes, so the
    /// zero-weight padding is exercised).
    #[test]
    fn fast_kernel_matches_reference(cloud in cloud_strategy()) {
        let beam = Setup::paper().detector;
        let odd = DetectorRule {
            length: AxisRule::new(7, 3),
            ..Resolution::paper().detector
        };
        for (model, rule) in [
            (DetectorModel::Volume, Resolution::converged().detector),
            (DetectorModel::Line, Resolution::paper().detector),
            (DetectorModel::Line, odd),
            (DetectorModel::Volume, odd),
        ] {
            let nodes = DetectorNodes::new(&beam, model, &rule).unwrap();
            let packed = PackedNodes::new(&nodes);
            let reference = kernel::modal_sum_reference(&nodes, &cloud);
            let scale = absolute_scale(&nodes, &cloud);
            // The production entry point, and every code path this CPU supports.
            let mut results = vec![("modal_sum", kernel::modal_sum(&packed, &cloud))];
            for path in [KernelPath::Portable, KernelPath::Avx2, KernelPath::Avx512] {
                if path.is_supported() {
                    results.push((path.name(), kernel::modal_sum_with(path, &packed, &cloud)));
                }
            }
            for (name, fast) in results {
                prop_assert!(
                    (fast - reference).abs() <= 1e-12 * scale,
                    "{name} {model:?} {} nodes: {fast:e} vs {reference:e} (scale {scale:e})",
                    nodes.len()
                );
            }
            // And both equal the projection of the field computed point by point.
            let projected = nodes.project(|x, y, z| kernel::field_over_g([x, y, z], &cloud));
            prop_assert!((projected - reference).abs() <= 1e-12 * scale);
        }
    }

    /// The workload that matters: the paper's bar 1 (396 cells) at any angle and distance, on
    /// the paper's 3D (576 nodes) and 1D (144 nodes) detector. Here the fast paths equal the
    /// reference to 1e-13 of the sum of |terms| (measured: below 2e-15) and to 1e-12 of the
    /// modal force itself (measured: below 7e-13) wherever it is not close to a zero crossing.
    #[test]
    fn fast_kernel_matches_reference_for_the_paper_bar(phi in 0.0..(2.0 * PI), d0 in 0.27..0.8f64) {
        let setup = Setup::paper();
        let res = Resolution::paper();
        let (bar, cloud) = (&setup.bars[0], setup.bars[0].point_cloud(&res.bar));
        let (sin, cos) = phi.sin_cos();
        let placed = PointCloud {
            x: (0..cloud.len()).map(|i| bar.x + cos * cloud.x[i] - sin * cloud.y[i]).collect(),
            y: (0..cloud.len()).map(|i| d0 + sin * cloud.x[i] + cos * cloud.y[i]).collect(),
            z: cloud.z.clone(),
            m: cloud.m.clone(),
        };
        for model in MODELS {
            let nodes = DetectorNodes::new(&setup.detector, model, &res.detector).unwrap();
            let packed = PackedNodes::new(&nodes);
            let reference = kernel::modal_sum_reference(&nodes, &placed);
            let mut results = vec![("modal_sum", kernel::modal_sum(&packed, &placed))];
            for path in [KernelPath::Portable, KernelPath::Avx2, KernelPath::Avx512] {
                if path.is_supported() {
                    results.push((path.name(), kernel::modal_sum_with(path, &packed, &placed)));
                }
            }
            let scale = absolute_scale(&nodes, &placed);
            for (name, fast) in results {
                let diff = (fast - reference).abs();
                prop_assert!(
                    diff <= 1e-13 * scale,
                    "{name} {model:?} phi={phi} d0={d0}: {fast:e} vs {reference:e}"
                );
                // F(phi) changes sign during a turn, so "relative to the result" only makes
                // sense away from its zero crossings.
                if reference.abs() > 1e-3 * scale {
                    prop_assert!(
                        diff <= 1e-12 * reference.abs(),
                        "{name} {model:?} phi={phi} d0={d0}: {fast:e} vs {reference:e}"
                    );
                }
            }
        }
    }
}

/// The summation order is fixed by the code, never by the thread count (kernel.rs docs): per-bar
/// coefficients must be bitwise identical with 1, 2 and 3 threads and the global pool.
#[test]
fn results_do_not_depend_on_the_thread_count() {
    let setup = Setup::paper();
    let engine = Engine::new(setup, Resolution::paper()).unwrap();
    let bits = |a: Vec<Vec<Complex64>>| -> Vec<u64> {
        a.iter()
            .flatten()
            .flat_map(|c| [c.re.to_bits(), c.im.to_bits()])
            .collect()
    };
    let run = |threads: Option<usize>| {
        with_threads(threads, || bits(engine.bar_coefficients(0.31).unwrap())).unwrap()
    };
    let one = run(Some(1));
    assert_eq!(one, run(Some(2)));
    assert_eq!(one, run(Some(3)));
    assert_eq!(one, run(None));
}
