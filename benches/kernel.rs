//! Benchmarks of gravkernel (criterion 0.8; `cargo bench -p gravkernel --bench kernel`).
//!
//! 1. `kernel`: the force kernel alone (`kernel::modal_sum`), one bar at paper resolution
//!    (396 point masses, App. B) against the 3D (576 nodes) and 1D (144 nodes) detector, in
//!    point-pair interactions per second; `modal_sum` (the dispatched fastest path) and each
//!    `KernelPath` the CPU supports, each beside its Yukawa twin (`yukawa/...`, alpha = 1,
//!    lambda = 0.1 m) on the same work. Single-threaded.
//! 2. `distance`: one full distance, `Engine::bar_coefficients(0.3)` plus the responses of all
//!    8 configurations for n = 2 and 4, at paper and converged resolution.
//! 3. `table2`: the whole Table 2 job: 31 distances 0.30..0.60 m at converged resolution, and
//!    the paper's 3D workload, 37 distances 0.29..0.60 m (App. B) without the half-turn shortcut,
//!    i.e. exactly 37 x 2 x 64 x 396 x 576 interactions, counted unfolded: the sweep sums each
//!    mirror pair of bar points about the detector's mid-plane once (docs/design.md, "Mirror
//!    symmetry"; 1 of the paper rule's 2 points in height), so its throughput includes that.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

use criterion::{criterion_group, criterion_main, Criterion, SamplingMode, Throughput};
use gravkernel::low_level::{self as kernel, KernelPath, PackedNodes, YukawaLaw};
use gravkernel::*;
use nalgebra::Vector3;
use std::hint::black_box;
use std::time::Duration;

/// `count` distances evenly spaced from `from` to `to` inclusive.
fn linspace(from: f64, to: f64, count: usize) -> Vec<f64> {
    (0..count)
        .map(|i| from + (to - from) * i as f64 / (count - 1) as f64)
        .collect()
}

/// Point-pair interactions one distance costs: bars x computed angles x points x nodes.
fn interactions_per_distance(setup: &Setup, res: &Resolution) -> u64 {
    let angles = if res.half_turn_symmetry && res.angles.is_multiple_of(2) {
        res.angles / 2
    } else {
        res.angles
    };
    (setup.bars.len() * angles * res.bar.points() * res.detector_nodes()) as u64
}

/// Bar 1 of the paper turned by `phi` about its centre at (x, d0, z), placed as the engine does.
fn placed_bar(setup: &Setup, res: &Resolution, phi: f64, d0: f64) -> PointCloud {
    let mut placed = PointCloud::default();
    setup.bars[0].point_cloud(&res.bar).place_into(
        phi,
        Vector3::from(setup.centre(0, d0)),
        &mut placed,
    );
    placed
}

fn bench_kernel(c: &mut Criterion) {
    let setup = Setup::paper();
    let res = Resolution::paper();
    let cloud = placed_bar(&setup, &res, 1.2, 0.3);
    let mut group = c.benchmark_group("kernel");
    group.measurement_time(Duration::from_secs(3));
    for (label, model) in [("3d", DetectorModel::Volume), ("1d", DetectorModel::Line)] {
        let nodes = DetectorNodes::new(&setup.detector, model, &res.detector).unwrap();
        let packed = PackedNodes::new(&nodes);
        let pairs = (nodes.len() * cloud.len()) as u64;
        group.throughput(Throughput::Elements(pairs));
        group.bench_function(
            format!("modal_sum/{label}/{}x{}", cloud.len(), nodes.len()),
            |b| b.iter(|| kernel::modal_sum(black_box(&packed), black_box(&cloud))),
        );
        // The same work under a Yukawa law (alpha = 1, lambda = 0.1 m): its own loop, with
        // the vectorised exponential.
        let law = YukawaLaw::whole(1.0, 0.1);
        group.bench_function(
            format!("yukawa/modal_sum/{label}/{}x{}", cloud.len(), nodes.len()),
            |b| b.iter(|| kernel::modal_sum_yukawa(black_box(&packed), black_box(&cloud), law)),
        );
        // Each code path this CPU supports (`modal_sum` above runs the fastest one).
        for path in [KernelPath::Portable, KernelPath::Avx2, KernelPath::Avx512] {
            if path.is_supported() {
                group.bench_function(
                    format!("{}/{label}/{}x{}", path.name(), cloud.len(), nodes.len()),
                    |b| {
                        b.iter(|| {
                            kernel::modal_sum_with(path, black_box(&packed), black_box(&cloud))
                        })
                    },
                );
                group.bench_function(
                    format!(
                        "yukawa/{}/{label}/{}x{}",
                        path.name(),
                        cloud.len(),
                        nodes.len()
                    ),
                    |b| {
                        b.iter(|| {
                            kernel::modal_sum_yukawa_with(
                                path,
                                black_box(&packed),
                                black_box(&cloud),
                                law,
                            )
                        })
                    },
                );
            }
        }
    }
    group.finish();
}

fn bench_distance(c: &mut Criterion) {
    let setup = Setup::paper();
    let configs = all_configurations(setup.bars.len()).unwrap();
    let mut group = c.benchmark_group("distance");
    group.sample_size(20);
    for (label, res) in [
        ("paper", Resolution::paper()),
        ("converged", Resolution::converged()),
    ] {
        let engine = Engine::new(setup.clone(), res).unwrap();
        group.throughput(Throughput::Elements(interactions_per_distance(
            &setup, &res,
        )));
        group.bench_function(format!("d0=0.3/{label}"), |b| {
            b.iter(|| {
                let a = engine.bar_coefficients(black_box(0.3)).unwrap();
                let sweep = Sweep::new(setup.clone(), vec![0.3], vec![a], res.angles).unwrap();
                let mut total = 0.0;
                for config in &configs {
                    for n in [2, 4] {
                        total += sweep.response(config, 0, n).unwrap().power;
                    }
                }
                total
            })
        });
    }
    group.finish();
}

fn bench_table2(c: &mut Criterion) {
    let setup = Setup::paper();
    let mut group = c.benchmark_group("table2");
    // About 0.5 s per iteration on 2 cores: 10 flat samples of one iteration each.
    group
        .sample_size(10)
        .sampling_mode(SamplingMode::Flat)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(8));
    let jobs = [
        (
            "converged/31x0.30..0.60",
            Resolution::converged(),
            linspace(0.30, 0.60, 31),
        ),
        (
            "paper-3d-full-turn/37x0.29..0.60",
            Resolution {
                half_turn_symmetry: false,
                ..Resolution::paper()
            },
            linspace(0.29, 0.60, 37),
        ),
    ];
    for (label, res, distances) in jobs {
        let engine = Engine::new(setup.clone(), res).unwrap();
        let count = distances.len() as u64 * interactions_per_distance(&setup, &res);
        if !res.half_turn_symmetry {
            // The paper's workload, exactly (App. B): 37 distances x 2 bars x 64 angles x 396
            // point masses x 576 nodes.
            assert_eq!(count, 37 * 2 * 64 * 396 * 576);
        }
        group.throughput(Throughput::Elements(count));
        group.bench_function(label, |b| {
            b.iter(|| engine.sweep(black_box(&distances)).unwrap())
        });
    }
    group.finish();
}

criterion_group!(benches, bench_kernel, bench_distance, bench_table2);
criterion_main!(benches);
