//! 2. Symmetries of the paper's setup with identical bars (paper App. A, docs/design.md#configurations).

use crate::support::*;
use gravkernel::low_level::{self as kernel, PackedNodes};
use gravkernel::*;
use std::f64::consts::PI;

/// With two identical bars placed symmetrically about the beam's middle, the mirror x -> L - x
/// maps bar 1 at angle phi onto bar 2 at angle pi - phi, and the (symmetric) mode onto itself:
/// F_2(phi) = F_1(pi - phi) = F_1(-phi) (half-turn symmetry), so A2_n = conj(A1_n). With the
/// start at phi = 90 deg and even n this gives c(1) = c(2) for opposite directions and
/// c(1) = conj(c(2)) for the same direction, whose total is therefore real (App. A: "no phase
/// shift occurs"). A cuboid turning about its centre is symmetric under a half turn, so odd
/// harmonics vanish (docs/design.md#harmonics, Fig. 2a "only even harmonics").
#[test]
fn identical_bars_symmetries() {
    use Direction::{Ccw, Cw};
    let setup = symmetric_paper_setup();
    let full_res = Resolution {
        half_turn_symmetry: false,
        ..Resolution::paper()
    };
    let half_res = Resolution {
        half_turn_symmetry: true,
        ..full_res
    };
    let full = Engine::new(setup.clone(), full_res).unwrap();
    let half = Engine::new(setup.clone(), half_res).unwrap();
    let mut worst_pair = 0.0f64;
    let mut worst_odd = 0.0f64;
    let mut worst_paths = 0.0f64;
    for d0 in [0.29, 0.35, 0.45, 0.6] {
        let a = full.bar_coefficients(d0).unwrap();
        let a_half = half.bar_coefficients(d0).unwrap();
        for n in [2, 4] {
            for (d1, d2) in [(Ccw, Cw), (Cw, Ccw)] {
                let c1 = d1.time_coefficient(n, a[0][n], 0.0);
                let c2 = d2.time_coefficient(n, a[1][n], 0.0);
                worst_pair = worst_pair.max(rel(c1, c2));
                assert!(
                    rel(c1, c2) < 1e-9,
                    "d0={d0} n={n} {d1:?}-{d2:?}: {c1} vs {c2}"
                );
            }
            for d in [Ccw, Cw] {
                let c1 = d.time_coefficient(n, a[0][n], 0.0);
                let c2 = d.time_coefficient(n, a[1][n], 0.0);
                worst_pair = worst_pair.max(rel(c1, c2.conj()));
                assert!(
                    rel(c1, c2.conj()) < 1e-9,
                    "d0={d0} n={n} {d:?}: {c1} vs {c2}"
                );
                let sum = Configuration(vec![d, d]).combine(n, &[a[0][n], a[1][n]], &[0.0, 0.0]);
                assert!(
                    sum.im.abs() < 1e-9 * sum.norm(),
                    "d0={d0} n={n} {d:?}-{d:?}: total {sum} is not real"
                );
                // A zero phase also means zero phase through the high-level path.
                let sweep =
                    Sweep::new(setup.clone(), vec![d0], vec![a.clone()], full_res.angles).unwrap();
                let r = sweep.response(&Configuration(vec![d, d]), 0, n).unwrap();
                assert!(r.force_phase.sin().abs() < 1e-9, "{}", r.force_phase);
            }
        }
        for k in 0..2 {
            let static_pull = a[k][0].norm();
            // Odd harmonics, computed over the full turn: zero up to rounding.
            for n in (1..a[k].len()).step_by(2) {
                worst_odd = worst_odd.max(a[k][n].norm() / static_pull);
                assert!(
                    a[k][n].norm() < 1e-9 * static_pull,
                    "d0={d0} bar {k} n={n}: {} vs static {static_pull}",
                    a[k][n]
                );
                // With the half-turn shortcut they are zero by construction.
                assert!(a_half[k][n].norm() < 1e-14 * static_pull);
            }
            // Even harmonics: both paths agree to 1e-12 of the harmonic itself (n = 2..8, the
            // ones that carry signal), and to 1e-12 of the n = 2 harmonic for all higher ones,
            // which are many orders smaller and only carry rounding.
            for n in (0..a[k].len()).step_by(2) {
                let diff = (a[k][n] - a_half[k][n]).norm();
                let scale = if n <= 8 {
                    a[k][n].norm()
                } else {
                    a[k][2].norm()
                };
                worst_paths = worst_paths.max(diff / scale);
                assert!(
                    diff <= 1e-12 * scale,
                    "d0={d0} bar {k} n={n}: {} vs {}",
                    a[k][n],
                    a_half[k][n]
                );
            }
        }
    }
    eprintln!(
        "identical bars: worst c(1) vs c(2) {worst_pair:.1e}, odd/static {worst_odd:.1e}, \
         half-turn vs full-turn {worst_paths:.1e}"
    );
}

/// The superposition shortcut against the definitions. docs/design.md#conventions: a CCW bar is at
/// phi(t) = 90 deg + offset + Omega t, a CW bar at 90 deg + offset - Omega t, angles counted
/// counter-clockwise seen from +z; §2.4: c_n = (1/N) sum_j F(t_j) e^{-i n Omega t_j}. Here F(t_j)
/// is built directly, turning each bar's point cloud with a rotation written out in the test and
/// summing the kernel, for every configuration, and its DFT is taken by hand. It must equal what
/// the engine gets from per-bar coefficients over the bar's own angle and
/// `Direction::time_coefficient` (§2.5). The setup is asymmetric with off-grid phase offsets, so
/// a sign error in the rotation sense, the CW conjugation or the FFT convention shows up.
#[test]
fn configuration_coefficients_equal_the_direct_time_series() {
    let setup = Asymmetric::EXAMPLE.setup();
    let n_angles = 64;
    let res = coarse(n_angles);
    let d0 = Asymmetric::EXAMPLE.d0;
    let a = Engine::new(setup.clone(), res)
        .unwrap()
        .bar_coefficients(d0)
        .unwrap();
    let nodes = DetectorNodes::new(&setup.detector, res.model, &res.detector).unwrap();
    let packed = PackedNodes::new(&nodes);
    let clouds: Vec<PointCloud> = setup.bars.iter().map(|b| b.point_cloud(&res.bar)).collect();
    // Modal force of bar k at angle phi, with the rotation about +z written out.
    let force = |k: usize, phi: f64| {
        let (bar, cloud) = (&setup.bars[k], &clouds[k]);
        let (sin, cos) = phi.sin_cos();
        let placed = PointCloud {
            x: (0..cloud.len())
                .map(|i| bar.x + cos * cloud.x[i] - sin * cloud.y[i])
                .collect(),
            y: (0..cloud.len())
                .map(|i| d0 + sin * cloud.x[i] + cos * cloud.y[i])
                .collect(),
            z: cloud.z.iter().map(|z| bar.z + z).collect(),
            m: cloud.m.clone(),
        };
        setup.gravitational_constant * kernel::modal_sum(&packed, &placed)
    };
    let mut worst = 0.0f64;
    for config in all_configurations(2).unwrap() {
        let series: Vec<f64> = (0..n_angles)
            .map(|j| {
                let omega_t = 2.0 * PI * j as f64 / n_angles as f64;
                config
                    .directions()
                    .iter()
                    .enumerate()
                    .map(|(k, d)| {
                        let start = 0.5 * PI + setup.bars[k].phase_offset;
                        match d {
                            Direction::Ccw => force(k, start + omega_t),
                            Direction::Cw => force(k, start - omega_t),
                            Direction::Off => 0.0,
                        }
                    })
                    .sum()
            })
            .collect();
        let dft = |n: usize| -> Complex64 {
            series
                .iter()
                .enumerate()
                .map(|(j, f)| {
                    let t = 2.0 * PI * (n * j) as f64 / n_angles as f64;
                    Complex64::from_polar(*f, -t)
                })
                .sum::<Complex64>()
                / n_angles as f64
        };
        let scale = dft(2).norm();
        for n in 1..=6 {
            let direct = dft(n);
            let engine = total(&setup, &a, &config, n);
            let floor = if n.is_multiple_of(2) {
                direct.norm()
            } else {
                scale
            };
            let r = (direct - engine).norm() / floor;
            worst = worst.max(r);
            assert!(
                r < 1e-9,
                "{config} n={n}: direct {direct} vs engine {engine}"
            );
        }
    }
    eprintln!("direct time series vs superposition: worst {worst:.1e}");
}
