//! Benchmarks of the rigid test mass (criterion 0.8; `cargo bench -p gravkernel --bench
//! test_mass`), on the LIGO calibrator (examples/setups/ligo-ncal.toml):
//!
//! 1. `generalised`: the six-coordinate kernel alone, the test mass's 1000 default nodes
//!    against the rotor's 1280 points at one angle, in point-pair interactions per second, on
//!    each path this CPU supports; beside it, the beam's one-coordinate `modal_sum` on the
//!    same pairs (force x alone), for the cost of six coordinates in one pass; and the six
//!    under the Yukawa law on every path, for its share of the Newton rate.
//! 2. `ligo`: building the engine, the 2f and 3f forces at the default resolution, without and
//!    with the error bar, and one sample of the QMC's resolution (8 points per axis); on every
//!    core.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use gravkernel::low_level::{self as kernel, KernelPath, PackedNodes, YukawaLaw};
use gravkernel::*;
use nalgebra::Vector3;
use std::hint::black_box;
use std::time::Duration;

/// rho sin(Phi) of the LIGO calibrator (the file's header).
const LIGO_D0: f64 = 0.933045713903854;

fn ligo() -> TestMassSetup {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/setups/ligo-ncal.toml"
    );
    let text = std::fs::read_to_string(path).unwrap();
    SetupSpec::from_toml_str(&text)
        .unwrap()
        .build_test_mass()
        .unwrap()
}

fn bench_generalised(c: &mut Criterion) {
    let setup = ligo();
    let res = Resolution::test_mass();
    let nodes = setup.test_mass.coordinates(&res.detector);
    let mut placed = PointCloud::default();
    setup.bodies[0].point_cloud(&res.body).place_into(
        0.3,
        Vector3::from(setup.centre(0, LIGO_D0)),
        &mut placed,
    );
    let pairs = (nodes.len() * placed.len()) as u64;
    let mut group = c.benchmark_group("generalised");
    group.measurement_time(Duration::from_secs(3));
    group.throughput(Throughput::Elements(pairs));
    // Newton, then the Yukawa law on the same pairs and paths (alpha = 1, lambda = 0.1 m:
    // every pair's exponential is evaluated whatever the range), for its share of the rate.
    for (kind, law) in [
        ("six", None),
        ("six-yukawa", Some(YukawaLaw::whole(1.0, 0.1))),
    ] {
        for path in [KernelPath::Portable, KernelPath::Avx2, KernelPath::Avx512] {
            if path.is_supported() {
                group.bench_function(
                    format!("{kind}/{}/{}x{}", path.name(), placed.len(), nodes.len()),
                    |b| {
                        b.iter(|| {
                            kernel::generalised_sums_with(
                                path,
                                black_box(&nodes),
                                black_box(&placed),
                                law,
                            )
                        })
                    },
                );
            }
        }
    }
    let force_x = PackedNodes::new(&nodes.coordinate(0));
    group.bench_function(
        format!("one/modal_sum/{}x{}", placed.len(), nodes.len()),
        |b| b.iter(|| kernel::modal_sum(black_box(&force_x), black_box(&placed))),
    );
    group.finish();
}

fn bench_ligo(c: &mut Criterion) {
    let setup = ligo();
    let mut group = c.benchmark_group("ligo");
    group
        .measurement_time(Duration::from_secs(5))
        .sample_size(20);
    group.bench_function("engine-new", |b| {
        b.iter(|| TestMassEngine::new(black_box(setup.clone()), Resolution::test_mass()).unwrap())
    });
    let engine = TestMassEngine::new(setup.clone(), Resolution::test_mass()).unwrap();
    group.bench_function("2f3f/default/no-bar", |b| {
        b.iter(|| engine.sweep(black_box(&[LIGO_D0]), false).unwrap())
    });
    group.bench_function("2f3f/default/with-bar", |b| {
        b.iter(|| engine.sweep(black_box(&[LIGO_D0]), true).unwrap())
    });
    let mut qmc = Resolution::test_mass();
    qmc.detector = DetectorRule {
        length: AxisRule::new(1, 8),
        width: AxisRule::new(1, 8),
        height: AxisRule::new(1, 8),
    };
    let sample = TestMassEngine::new(setup, qmc).unwrap();
    group.bench_function("2f3f/qmc-sample", |b| {
        b.iter(|| sample.sweep(black_box(&[LIGO_D0]), false).unwrap())
    });
    group.finish();
}

criterion_group!(benches, bench_generalised, bench_ligo);
criterion_main!(benches);
