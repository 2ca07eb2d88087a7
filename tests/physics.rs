//! Physics tests of gravkernel, through its public API only.
//!
//! Every test here checks a property that follows from the physics (DESIGN.md §1-3, the paper
//! `two-rotating-bars.tex`), not a snapshot of the engine's output, and would fail if that
//! physics were implemented wrongly:
//!
//! 1. quadrature exactness: a uniform field or a uniform gradient does no work on the mode;
//! 2. symmetries of the paper's setup with two identical bars (App. A), and the configuration
//!    superposition against a time series built directly from the definitions (DESIGN.md §1, §2.4);
//! 3. mirror symmetries x -> L - x and z -> -z of an asymmetric setup;
//! 4. analytic limits: a point mass on the line model and on the 3D model (independent
//!    integrals), and the far-field distance law;
//! 5. the paper's published numbers (DESIGN.md §3);
//! 6. convergence of `Resolution::converged()` to 1e-4 in Gamma, and agreement with the exact
//!    prism field;
//! 7. the fast kernel against the reference double loop, and thread-count independence;
//! 8. bad input is refused with errors that name the field, and never panics.
//!
//! Run with `cargo test --release --test physics -- --nocapture` to see the printed values.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

use gravkernel::kernel::{self, KernelPath, PackedNodes};
use gravkernel::*;
use proptest::prelude::*;
use std::f64::consts::PI;
use std::panic::{catch_unwind, AssertUnwindSafe};

// ---------------------------------------------------------------------------------------------
// Shared helpers
// ---------------------------------------------------------------------------------------------

/// Proptest settings: `cases` cases, failures saved next to this file as
/// `physics.proptest-regressions` (the default looks for a lib.rs/main.rs that an integration
/// test under the workspace root does not have, and warns on every run).
fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        failure_persistence: Some(Box::new(
            proptest::test_runner::FileFailurePersistence::WithSource("proptest-regressions"),
        )),
        ..ProptestConfig::default()
    }
}

/// |a - b| / max(|a|, |b|), the relative complex difference.
fn rel(a: Complex64, b: Complex64) -> f64 {
    let scale = a.norm().max(b.norm());
    if scale == 0.0 {
        0.0
    } else {
        (a - b).norm() / scale
    }
}

/// The paper's four two-bar configurations: CCW-CW, CW-CCW, CCW-CCW, CW-CW (DESIGN.md §1).
fn two_bar_configurations() -> Vec<Configuration> {
    all_configurations(2).into_iter().take(4).collect()
}

/// Total coefficient c_n of `config` from per-bar coefficients `a[k][n]` (DESIGN.md §2.5).
fn total(setup: &Setup, a: &[Vec<Complex64>], config: &Configuration, n: usize) -> Complex64 {
    let per_bar: Vec<Complex64> = a.iter().map(|ak| ak[n]).collect();
    let offsets: Vec<f64> = setup.bars.iter().map(|b| b.phase_offset).collect();
    config.combine(n, &per_bar, &offsets)
}

/// Gamma (paper Eq. 2) of `config` and harmonic `n` from per-bar coefficients.
fn gamma(setup: &Setup, a: &[Vec<Complex64>], config: &Configuration, n: usize) -> Complex64 {
    let c = total(setup, a, config, n);
    Response::new(&setup.detector, setup.gravitational_constant, n, c)
        .unwrap()
        .gamma
}

/// A coarse but complete resolution for the symmetry tests: symmetries hold exactly (to
/// rounding) at any resolution whose point sets are themselves symmetric, so there is no need to
/// pay for a converged one.
fn coarse(angles: usize) -> Resolution {
    Resolution {
        bar: BarRule {
            length: AxisRule::new(6, 2),
            width: AxisRule::new(1, 2),
            height: AxisRule::new(1, 2),
        },
        detector: DetectorRule {
            length: AxisRule::new(8, 3),
            width: AxisRule::new(1, 2),
            height: AxisRule::new(1, 2),
        },
        model: DetectorModel::Volume,
        angles,
        half_turn_symmetry: false,
        // Point-mass bars (the paper's method), default rules for other bodies.
        ..Resolution::paper()
    }
}

/// Bar 1 of the paper: the template for other bars' remaining fields (no eccentricity).
fn paper_bar() -> Bar {
    Setup::paper().bars[0].clone()
}

/// The paper's setup with bar 2 made identical to bar 1 and placed at x = L - x1, the ideal
/// symmetric situation of App. A.
fn symmetric_paper_setup() -> Setup {
    let mut setup = Setup::paper();
    let bar1 = setup.bars[0].clone();
    setup.bars[1] = Bar {
        x: setup.detector.length - bar1.x,
        ..bar1
    };
    setup
}

// ---------------------------------------------------------------------------------------------
// 1. Quadrature exactness (DESIGN.md §2.3, "quadrature warning")
// ---------------------------------------------------------------------------------------------

/// The detector rules the engine ships with: converged (default) and the paper's (App. B).
fn shipped_detector_rules() -> [(&'static str, DetectorRule); 2] {
    [
        ("converged", Resolution::converged().detector),
        ("paper", Resolution::paper().detector),
    ]
}

const MODELS: [DetectorModel; 2] = [DetectorModel::Line, DetectorModel::Volume];

proptest! {
    #![proptest_config(config(64))]

    /// For a free-free mode, integral U dx = 0 and integral (x - L/2) U dx = 0 (the elastic mode
    /// is orthogonal to the rigid-body modes, translation and rotation, DESIGN.md §2.3), and in
    /// the 3D model integral y dA = 0 and integral U' dx = U(L) - U(0) = 0. So a uniform field,
    /// and a field with a uniform gradient, must give zero modal force (DESIGN.md §2.3,
    /// "quadrature warning"). At d0 = 0.3 m the bars pull on the beam with ~1e-9 N in total,
    /// about ten times the n = 2 modal force (~8e-11 N), so a rule that breaks this leaks the
    /// static pull straight into Gamma. We require zero to 1e-12 of the total force M_d |g|.
    #[test]
    fn uniform_field_and_uniform_gradient_do_no_work(
        length in 0.2..3.0f64,
        g in prop::array::uniform3(-10.0..10.0f64),
        a in -10.0..10.0f64,
        b in -100.0..100.0f64,
        c in -10.0..10.0f64,
        e in -100.0..100.0f64,
    ) {
        let mut beam = Setup::paper().detector;
        beam.length = length;
        let half = 0.5 * length;
        for (name, rule) in shipped_detector_rules() {
            for model in MODELS {
                let nodes = DetectorNodes::new(&beam, model, &rule).unwrap();
                let uniform = nodes.project(|_, _, _| g);
                let scale = beam.mass * g.iter().map(|v| v * v).sum::<f64>().sqrt();
                prop_assert!(
                    uniform.abs() <= 1e-12 * scale,
                    "{name} {model:?}: uniform field gives {uniform:e} N (scale {scale:e} N)"
                );
                // g_y = a + b (x - L/2), g_x = c + e y, g_z arbitrary (pz = 0).
                let gradient = nodes.project(|x, y, _| [c + e * y, a + b * (x - half), g[2]]);
                let g_max = a.abs() + b.abs() * half + c.abs() + e.abs() * 0.5 * beam.width;
                let scale = beam.mass * g_max;
                prop_assert!(
                    gradient.abs() <= 1e-12 * scale,
                    "{name} {model:?}: gradient field gives {gradient:e} N (scale {scale:e} N)"
                );
            }
        }
    }
}

/// The test above has teeth: the midpoint rule with 10 equal cells along the beam (what a naive
/// implementation would use) does NOT integrate U to zero. Its error is about
/// h^2/24 (U'(L) - U'(0)) = h^2/24 * 2 s beta / L ~ 4e-3 of the uniform force, i.e. nine orders of
/// magnitude above the tolerance.
#[test]
fn midpoint_rule_leaks_the_uniform_pull() {
    let beam = Setup::paper().detector;
    let naive = DetectorRule {
        length: AxisRule::new(10, 1),
        width: AxisRule::new(1, 1),
        height: AxisRule::new(1, 1),
    };
    for model in MODELS {
        let nodes = DetectorNodes::new(&beam, model, &naive).unwrap();
        let leak = nodes.project(|_, _, _| [0.0, 1.0, 0.0]) / beam.mass;
        eprintln!("midpoint rule, 10 cells, {model:?}: uniform g_y leaks {leak:.3e} of M_d g");
        assert!(leak.abs() > 1e-3, "{model:?}: {leak:e}");
    }
}

// ---------------------------------------------------------------------------------------------
// 2. Symmetries of the paper's setup with identical bars (paper App. A, DESIGN.md §2.5)
// ---------------------------------------------------------------------------------------------

/// With two identical bars placed symmetrically about the beam's middle, the mirror x -> L - x
/// maps bar 1 at angle phi onto bar 2 at angle pi - phi, and the (symmetric) mode onto itself:
/// F_2(phi) = F_1(pi - phi) = F_1(-phi) (half-turn symmetry), so A2_n = conj(A1_n). With the
/// start at phi = 90 deg and even n this gives c(1) = c(2) for opposite directions and
/// c(1) = conj(c(2)) for the same direction, whose total is therefore real (App. A: "no phase
/// shift occurs"). A cuboid turning about its centre is symmetric under a half turn, so odd
/// harmonics vanish (DESIGN.md §2.4, Fig. 2a "only even harmonics").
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
                let sweep = Sweep {
                    distances: vec![d0],
                    coefficients: vec![a.clone()],
                };
                let r = sweep
                    .response(&setup, &Configuration(vec![d, d]), 0, n)
                    .unwrap();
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

/// The superposition shortcut against the definitions. DESIGN.md §1: a CCW bar is at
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
    for config in all_configurations(2) {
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

// ---------------------------------------------------------------------------------------------
// 3. Mirror symmetries of a deliberately asymmetric setup
// ---------------------------------------------------------------------------------------------

/// Parameters of an asymmetric two-bar setup (different masses, lengths, widths, heights,
/// positions, z offsets and phase offsets).
#[derive(Debug, Clone, Copy)]
struct Asymmetric {
    x1: f64,
    x2: f64,
    l1: f64,
    l2: f64,
    m1: f64,
    m2: f64,
    z1: f64,
    z2: f64,
    o1: f64,
    o2: f64,
    d0: f64,
}

impl Asymmetric {
    /// A fixed example: bars of different sizes at x = 0.15 and 0.8, one raised, non-zero offsets.
    const EXAMPLE: Self = Self {
        x1: 0.15,
        x2: 0.8,
        l1: 0.28,
        l2: 0.36,
        m1: 0.7,
        m2: 1.3,
        z1: 0.012,
        z2: 0.0,
        o1: 0.3,
        o2: -1.1,
        d0: 0.3,
    };

    fn setup(&self) -> Setup {
        let mut setup = Setup::paper();
        setup.bars = vec![
            Bar {
                length: self.l1,
                width: 9e-3,
                height: 11e-3,
                mass: self.m1,
                x: self.x1,
                z: self.z1,
                phase_offset: self.o1,
                ..paper_bar()
            },
            Bar {
                length: self.l2,
                width: 12e-3,
                height: 8e-3,
                mass: self.m2,
                x: self.x2,
                z: self.z2,
                phase_offset: self.o2,
                ..paper_bar()
            },
        ];
        setup
    }
}

/// The mirror image x -> L - x: positions reflected, bar order swapped so that bar 1 is still
/// the one at smaller x, phase offsets negated (a reflection reverses angles: phi -> pi - phi).
fn mirror_x(setup: &Setup) -> Setup {
    let l = setup.detector.length;
    let mut mirrored = setup.clone();
    mirrored.bars = setup
        .bars
        .iter()
        .rev()
        .map(|b| Bar {
            x: l - b.x,
            phase_offset: -b.phase_offset,
            ..b.clone()
        })
        .collect();
    mirrored
}

/// The configuration seen in the x mirror: bar order swapped, each direction reversed.
fn mirror_config(config: &Configuration) -> Configuration {
    Configuration(config.0.iter().rev().map(|d| d.mirrored()).collect())
}

/// The mirror image z -> -z.
fn mirror_z(setup: &Setup) -> Setup {
    let mut mirrored = setup.clone();
    for b in &mut mirrored.bars {
        b.z = -b.z;
    }
    mirrored
}

/// Checks both mirror symmetries for `geometry` at a coarse resolution with 16 angles; returns
/// the worst relative differences (x mirror, z mirror, and the "no mirror of the directions"
/// control that must differ).
fn check_mirrors(geometry: &Asymmetric) -> (f64, f64, f64) {
    let setup = geometry.setup();
    let res = coarse(16);
    let d0 = geometry.d0;
    let a = Engine::new(setup.clone(), res)
        .unwrap()
        .bar_coefficients(d0)
        .unwrap();
    let mx = mirror_x(&setup);
    let ax = Engine::new(mx.clone(), res)
        .unwrap()
        .bar_coefficients(d0)
        .unwrap();
    let mz = mirror_z(&setup);
    let az = Engine::new(mz.clone(), res)
        .unwrap()
        .bar_coefficients(d0)
        .unwrap();
    let (mut worst_x, mut worst_z, mut control) = (0.0f64, 0.0f64, f64::INFINITY);
    for config in all_configurations(2) {
        // Sum of the turning bars' |coefficients|: the scale of the rounding, even when the two
        // bars' contributions cancel in the total.
        let per_bar = |n: usize| -> f64 {
            config
                .directions()
                .iter()
                .zip(&a)
                .filter(|(d, _)| **d != Direction::Off)
                .map(|(_, ak)| ak[n].norm())
                .sum()
        };
        for n in 1..=8 {
            let c = total(&setup, &a, &config, n);
            let cx = total(&mx, &ax, &mirror_config(&config), n);
            let cz = total(&mz, &az, &config, n);
            // n = 2 and 4 carry the signal and are compared with their own per-bar scale; the
            // others (odd n, zero by the half-turn symmetry, and n = 6, 8, which are tiny, n = 8
            // being the Nyquist bin of 16 angles) with the n = 2 one.
            let floor = if n == 2 || n == 4 {
                per_bar(n)
            } else {
                per_bar(2)
            };
            let dx = (c - cx).norm() / floor;
            let dz = (c - cz).norm() / floor;
            worst_x = worst_x.max(dx);
            worst_z = worst_z.max(dz);
            assert!(
                dx < 1e-9,
                "{geometry:?} {config} n={n}: x mirror {c} vs {cx}"
            );
            // The z mirror maps every point onto its exact negative, so only the summation
            // order differs; 1e-10 leaves room for the rounding of small harmonics at large d0
            // (seen up to ~1e-12), while a real z asymmetry (z offsets of cm) changes Gamma at
            // the 1e-3 level.
            assert!(
                dz < 1e-10,
                "{geometry:?} {config} n={n}: z mirror {c} vs {cz}"
            );
            // Control: swapping the bars but forgetting to mirror their directions gives a
            // different answer, so the agreement above is not trivial.
            if n == 2 && config.0.iter().all(|d| *d != Direction::Off) {
                let wrong = Configuration(config.0.iter().rev().copied().collect());
                let cw = total(&mx, &ax, &wrong, n);
                control = control.min(rel(c, cw));
            }
        }
    }
    (worst_x, worst_z, control)
}

#[test]
fn mirror_symmetry_of_an_asymmetric_setup() {
    let (x, z, control) = check_mirrors(&Asymmetric::EXAMPLE);
    eprintln!(
        "mirror: x -> L-x worst {x:.1e}, z -> -z worst {z:.1e}, unmirrored control {control:.2}"
    );
    assert!(control > 1e-2, "control {control}");
}

proptest! {
    #![proptest_config(config(12))]

    #[test]
    fn mirror_symmetry_holds_for_random_asymmetric_setups(
        x1 in 0.05..0.25f64,
        x2 in 0.7..0.95f64,
        l1 in 0.15..0.4f64,
        l2 in 0.15..0.4f64,
        m1 in 0.3..2.0f64,
        m2 in 0.3..2.0f64,
        z1 in -0.05..0.05f64,
        z2 in -0.05..0.05f64,
        o1 in -PI..PI,
        o2 in -PI..PI,
        d0 in 0.23..0.8f64,
    ) {
        // Bars never overlap: x2 - x1 >= 0.45 > r1 + r2 <= 0.4; d0 > 0.23 clears the detector.
        let g = Asymmetric { x1, x2, l1, l2, m1, m2, z1, z2, o1, o2, d0 };
        check_mirrors(&g);
    }
}

// ---------------------------------------------------------------------------------------------
// 4. Analytic limits
// ---------------------------------------------------------------------------------------------

/// beta_1 of the free-free beam, cos(beta) cosh(beta) = 1 (DESIGN.md §2.3).
const BETA1: f64 = 4.730040744862704;

/// The first free-free mode, written out from DESIGN.md §2.3 independently of the engine.
fn mode_shape(x: f64, l: f64) -> f64 {
    let s = (BETA1.cosh() - BETA1.cos()) / (BETA1.sinh() - BETA1.sin());
    let bx = BETA1 * x / l;
    0.5 * (bx.cosh() + bx.cos() - s * (bx.sinh() + bx.sin()))
}

/// dU/dx of [`mode_shape`], differentiated by hand.
fn mode_slope(x: f64, l: f64) -> f64 {
    let s = (BETA1.cosh() - BETA1.cos()) / (BETA1.sinh() - BETA1.sin());
    let b = BETA1 / l;
    let bx = b * x;
    0.5 * b * (bx.sinh() - bx.sin() - s * (bx.cosh() + bx.cos()))
}

/// Romberg integration of `f` over [a, b] (trapezoid rule with Richardson extrapolation), an
/// independent reference quadrature, with at most 2^(levels-1) + 1 evaluations. Returns the value
/// and the last change, an error bound (infinite when it did not converge).
fn romberg_levels(f: impl Fn(f64) -> f64, a: f64, b: f64, levels: usize) -> (f64, f64) {
    const COLUMNS: usize = 8;
    let mut prev = vec![0.5 * (b - a) * (f(a) + f(b))];
    let mut h = b - a;
    let mut trapezoid = prev[0];
    for i in 1..levels {
        h *= 0.5;
        let points = 1usize << (i - 1);
        let sum: f64 = (0..points).map(|k| f(a + (2 * k + 1) as f64 * h)).sum();
        trapezoid = 0.5 * trapezoid + h * sum;
        let mut row = vec![trapezoid];
        let mut factor = 1.0;
        for j in 1..=i.min(COLUMNS) {
            factor *= 4.0;
            row.push(row[j - 1] + (row[j - 1] - prev[j - 1]) / (factor - 1.0));
        }
        let best = *row.last().unwrap();
        let change = (best - prev.last().unwrap()).abs();
        // Stop at the first level whose extrapolated value moved by less than 1e-12: Romberg
        // converges faster than geometrically here, so the true error is far below that change
        // (further levels only accumulate rounding).
        if i >= 4 && change <= 1e-12 * best.abs() {
            return (best, change);
        }
        prev = row;
    }
    let best = *prev.last().unwrap();
    (best, f64::INFINITY)
}

fn romberg(f: impl Fn(f64) -> f64, a: f64, b: f64) -> (f64, f64) {
    romberg_levels(f, a, b, 20)
}

/// A small cube of mass `mass` centred at `x` (side 0.1 mm): its quadrupole moment vanishes by
/// cubic symmetry, so its field is that of a point mass up to (s/d)^4 ~ 1e-12 at d = 0.1 m.
fn point_like_bar(mass: f64, x: f64) -> Bar {
    Bar {
        length: 1e-4,
        width: 1e-4,
        height: 1e-4,
        mass,
        x,
        z: 0.0,
        phase_offset: 0.0,
        ..paper_bar()
    }
}

/// The line model (paper Eq. 1): F = integral of f_y U dx with f_y = G M mu d0 / r^3 for a
/// point mass M at (x_p, d0, 0). We compare the engine with an independent Romberg integration of
/// exactly that integral, for the mass inside, near the end of and beyond the beam, and from
/// d0 = 0.2 m (comparable to L) to d0 = 5 m >> L, where the answer is ~(L/d0)^2 smaller than the
/// pull of either half of the beam and only survives because the quadrature cancels the rest.
#[test]
fn point_mass_on_the_line_model_matches_the_integral() {
    let mut setup = Setup::paper();
    let beam = setup.detector.clone();
    let (big_g, mu, l) = (
        setup.gravitational_constant,
        beam.linear_density(),
        beam.length,
    );
    let point_rule = BarRule {
        length: AxisRule::new(1, 2),
        width: AxisRule::new(1, 2),
        height: AxisRule::new(1, 2),
    };
    let line = Resolution {
        bar: point_rule,
        model: DetectorModel::Line,
        angles: 4,
        half_turn_symmetry: false,
        ..Resolution::converged()
    };
    // The 3D model with a vanishing cross-section must tend to the line model (the -g_x y U'
    // term and the spread of g_y over the section vanish like (w/d0)^2).
    let mut thin = setup.clone();
    thin.detector.width = 1e-5;
    thin.detector.height = 1e-5;
    let volume = Resolution {
        model: DetectorModel::Volume,
        ..line
    };
    let mass = 1.3;
    let mut worst = 0.0f64;
    let mut worst_thin = 0.0f64;
    for x_p in [-0.4, 0.1, 0.37, 0.5, 0.95, 1.6] {
        for d0 in [0.2, 0.3, 0.6, 1.0, 2.0, 5.0] {
            setup.bars = vec![point_like_bar(mass, x_p)];
            thin.bars = setup.bars.clone();
            let engine = Engine::new(setup.clone(), line).unwrap();
            let samples = engine.angular_samples(d0).unwrap();
            let (reference, err) = romberg(
                |x| mode_shape(x, l) * d0 / ((x - x_p).powi(2) + d0 * d0).powf(1.5),
                0.0,
                l,
            );
            assert!(
                err <= 1e-12 * reference.abs(),
                "Romberg did not converge: {err:e}"
            );
            let expected = big_g * mass * mu * reference;
            for s in &samples[0] {
                let r = (s - expected).abs() / expected.abs();
                worst = worst.max(r);
                assert!(
                    r < 1e-10,
                    "x_p={x_p} d0={d0}: engine {s:e} vs integral {expected:e}"
                );
            }
            let thin_f = Engine::new(thin.clone(), volume)
                .unwrap()
                .angular_samples(d0)
                .unwrap()[0][0];
            let r = (thin_f - expected).abs() / expected.abs();
            worst_thin = worst_thin.max(r);
            assert!(
                r < 1e-6,
                "x_p={x_p} d0={d0}: thin 3D {thin_f:e} vs {expected:e}"
            );
        }
    }
    eprintln!(
        "point mass: line model vs Romberg worst {worst:.1e}; thin 3D vs line worst {worst_thin:.1e}"
    );
}

/// The 3D model (paper App. B, DESIGN.md §2.3): with Euler-Bernoulli kinematics u_y = U(x),
/// u_x = -y U'(x), the generalised force of a body force rho g is
/// F = integral over the beam's volume of rho (g_y U - g_x y U') dV. We check the engine against
/// that triple integral done independently (nested Romberg) for a point mass close to the beam,
/// off its axis in z, at several x. This pins the sign and size of the -g_x y U' term, the
/// density, and the cross-section's placement (y in [-w/2, w/2], z in [-h/2, h/2]).
#[test]
fn point_mass_on_the_volume_model_matches_the_triple_integral() {
    let mut setup = Setup::paper();
    let beam = setup.detector.clone();
    let (big_g, rho, l) = (setup.gravitational_constant, beam.density(), beam.length);
    let (hw, hh) = (0.5 * beam.width, 0.5 * beam.height);
    let res = Resolution {
        bar: BarRule {
            length: AxisRule::new(1, 2),
            width: AxisRule::new(1, 2),
            height: AxisRule::new(1, 2),
        },
        // Finer than `converged()` across the section: with 3 points the cross-section rule
        // errs by ~(w/2d0)^6 ~ 1e-8 at d0 = 0.1 m, which would blur the comparison.
        detector: DetectorRule {
            length: AxisRule::new(16, 8),
            width: AxisRule::new(1, 6),
            height: AxisRule::new(1, 6),
        },
        angles: 4,
        half_turn_symmetry: false,
        ..Resolution::converged()
    };
    let mass = 0.8;
    let mut worst = 0.0f64;
    let mut worst_line = 0.0f64;
    for (x_p, d0, z_p) in [
        (0.1, 0.1, 0.0),
        (0.37, 0.15, 0.03),
        (0.9, 0.3, -0.02),
        (1.2, 0.1, 0.01),
    ] {
        let mut bar = point_like_bar(mass, x_p);
        bar.z = z_p;
        setup.bars = vec![bar];
        let engine = Engine::new(setup.clone(), res).unwrap();
        let f = engine.angular_samples(d0).unwrap()[0][0];
        // Integral over the cross-section at fixed x (nested Romberg).
        let section = |h: &dyn Fn(f64, f64) -> f64| {
            romberg_levels(|y| romberg_levels(|z| h(y, z), -hh, hh, 12).0, -hw, hw, 12).0
        };
        // Field per unit G M at (x, y, z): it points from the element towards the mass.
        let field = |x: f64, y: f64, z: f64| {
            let (dx, dy, dz) = (x_p - x, d0 - y, z_p - z);
            let r3 = (dx * dx + dy * dy + dz * dz).powf(1.5);
            [dx / r3, dy / r3]
        };
        let (bending, e1) = romberg(
            |x| mode_shape(x, l) * section(&|y, z| field(x, y, z)[1]),
            0.0,
            l,
        );
        let (rotation, e2) = romberg(
            |x| mode_slope(x, l) * section(&|y, z| y * field(x, y, z)[0]),
            0.0,
            l,
        );
        assert!(e1 <= 1e-12 * bending.abs() && e2 <= 1e-12 * rotation.abs());
        let expected = big_g * mass * rho * (bending - rotation);
        let r = (f - expected).abs() / expected.abs();
        worst = worst.max(r);
        eprintln!(
            "3D point mass at ({x_p}, {d0}, {z_p}): engine {f:.10e} N, integral {expected:.10e} N, \
             -g_x y U' term {:.2e} of the total",
            -rotation / (bending - rotation)
        );
        assert!(r < 1e-10, "({x_p}, {d0}, {z_p}): {f:e} vs {expected:e}");
        // The rotation term is what distinguishes the 3D model; make sure it is visible at
        // this tolerance, so a wrong sign of it would fail.
        assert!(rotation.abs() > 1e-6 * bending.abs());
        let line = Engine::new(
            setup.clone(),
            Resolution {
                model: DetectorModel::Line,
                ..res
            },
        )
        .unwrap()
        .angular_samples(d0)
        .unwrap()[0][0];
        worst_line = worst_line.max((line - f).abs() / f.abs());
    }
    eprintln!("3D point mass: worst engine vs triple integral {worst:.1e}; 3D vs 1D up to {worst_line:.1e}");
}

/// Far-field distance law of the n = 2 harmonic of one bar.
///
/// The rotating part of a bar's field is, to leading order, that of its rotating mass quadrupole:
/// potential ~ G M l^2 / r^3, field ~ r^-4. The mode is free-free, so integral U = 0 and
/// integral (x - L/2) U = 0: the uniform part and the uniform gradient of the field along the
/// beam do no work (DESIGN.md §2.3), and the first term that does is the second x-derivative of
/// the field, integral (x - L/2)^2 U dx * d^2 g_y / dx^2 ~ r^-6. So |Gamma_2| ~ d0^-6 once d0 is
/// large compared with both L_d and the bar's length, and the local exponent
/// a(d0) = -log2(|Gamma_2(2 d0)| / |Gamma_2(d0)|) tends to 6 with corrections O((L/d0)^2). (The
/// classical a = 5 quoted in the paper's Sec. 2 is for a quadrupole antenna, which couples to the
/// tidal field itself; the near-field exponents of Table 2, ~4.35, are far from either.)
#[test]
fn far_field_exponent_tends_to_six() {
    let mut setup = Setup::paper();
    setup.bars.truncate(1);
    let res = Resolution {
        bar: BarRule {
            length: AxisRule::new(4, 6),
            width: AxisRule::new(1, 2),
            height: AxisRule::new(1, 2),
        },
        detector: DetectorRule {
            length: AxisRule::new(8, 6),
            width: AxisRule::new(1, 2),
            height: AxisRule::new(1, 2),
        },
        angles: 16,
        ..Resolution::converged()
    };
    let engine = Engine::new(setup.clone(), res).unwrap();
    let config = Configuration::parse("CCW", 1).unwrap();
    let gamma2 = |d0: f64| gamma(&setup, &engine.bar_coefficients(d0).unwrap(), &config, 2).norm();
    let near = -(gamma2(0.6) / gamma2(0.3)).log2();
    let distances = [1.0, 2.0, 4.0, 8.0, 16.0, 32.0];
    let g: Vec<f64> = distances.iter().map(|&d| gamma2(d)).collect();
    let exponents: Vec<f64> = g.windows(2).map(|w| -(w[1] / w[0]).log2()).collect();
    eprintln!("near-field exponent 0.3 -> 0.6 m: {near:.3}");
    for (d, a) in distances.iter().zip(&exponents) {
        eprintln!("far-field exponent {d} -> {} m: {a:.4}", 2.0 * d);
    }
    // Meaningful check: the deviation from 6 shrinks with distance roughly like (L/d0)^2 (a
    // factor ~4 per doubling) and is tiny at the largest distance; the near field is clearly not
    // in this regime.
    for a in &exponents[1..] {
        assert!((5.0..7.0).contains(a), "{exponents:?}");
    }
    for w in exponents[1..].windows(2) {
        assert!(
            (w[1] - 6.0).abs() < 0.5 * (w[0] - 6.0).abs(),
            "not converging to 6: {exponents:?}"
        );
    }
    assert!(
        (exponents.last().unwrap() - 6.0).abs() < 0.01,
        "{exponents:?}"
    );
    assert!((near - 6.0).abs() > 1.0, "near-field exponent {near}");
}

// ---------------------------------------------------------------------------------------------
// 5. The paper's numbers (DESIGN.md §3)
// ---------------------------------------------------------------------------------------------

#[test]
fn paper_numbers() {
    let setup = Setup::paper();
    let engine = Engine::new(setup.clone(), Resolution::converged()).unwrap();
    let sweep = engine
        .sweep(&[0.296, 0.3], |_, _| std::ops::ControlFlow::Continue(()))
        .unwrap();
    let config = |name: &str| Configuration::parse(name, 2).unwrap();
    let response = |name: &str, i: usize, n: usize| sweep.response(&setup, &config(name), i, n);

    // Sec. 3: dissipated power at d0 = 296 mm, n = 2, CW-CCW: 3.75e-18 W.
    let power = response("CW-CCW", 0, 2).unwrap().power;
    eprintln!("dissipated power (0.296 m, n=2, CW-CCW): {power:.4e} W (paper 3.75e-18 W)");
    assert!((power / 3.75e-18 - 1.0).abs() < 0.02, "{power:e}");

    // Sec. 2 and App. A: the same direction is about 8 % smaller than the opposite one.
    let g = |name: &str| response(name, 1, 2).unwrap().gamma.norm();
    let ratio_ccw = g("CCW-CCW") / g("CCW-CW");
    let ratio_cw = g("CW-CW") / g("CW-CCW");
    eprintln!("|Gamma| same / opposite (0.3 m, n=2): CCW-CCW/CCW-CW {ratio_ccw:.4}, CW-CW/CW-CCW {ratio_cw:.4}");
    assert!((0.90..=0.95).contains(&ratio_ccw), "{ratio_ccw}");
    assert!((0.90..=0.95).contains(&ratio_cw), "{ratio_cw}");

    // App. A, Fig. S5: single-bar phase about +-23 deg at 300 mm, n = 2.
    let phase = response("CCW-off", 1, 2).unwrap().force_phase.to_degrees();
    eprintln!("single-bar phase (CCW-off, 0.3 m, n=2): {phase:.2} deg (paper about +-23 deg)");
    assert!((20.0..=25.0).contains(&phase.abs()), "{phase}");
    // The phase of one bar and the 8 % reduction are the same fact (App. A): with equal bars,
    // |c1 + conj(c1)| / |2 c1| = |cos(phase)|.
    let cos = phase.to_radians().cos().abs();
    assert!(
        (cos - ratio_ccw).abs() < 0.01,
        "cos {cos} vs ratio {ratio_ccw}"
    );

    // App. C, Eq. 5: GW power of one bar at Omega = omega0 / 2 is about 4.2e-43 W.
    let omega0 = setup.detector.angular_frequency();
    let gw = gravitational_wave_power(&setup.bars[0], omega0 / 2.0, setup.gravitational_constant);
    eprintln!(
        "GW power of one bar (Omega = omega0/2): {gw:.4e} W (paper 4.2e-43 W); near-field / GW = {:.2e}",
        power / gw
    );
    assert!((gw / 4.2e-43 - 1.0).abs() < 0.02, "{gw:e}");
    assert!((1e24..1e26).contains(&(power / gw)));

    // Sec. 3: detector time constant tau = 2 Q / omega0, about 5.5 min.
    let tau_min = setup.detector.time_constant() / 60.0;
    eprintln!("detector time constant: {tau_min:.3} min (paper about 5.5 min)");
    assert!((tau_min / 5.5 - 1.0).abs() < 0.05, "{tau_min}");

    // Abstract: velocity up to about 100 nm/s at resonance.
    let r = response("CW-CCW", 1, 2).unwrap();
    let v = r.velocity.norm();
    eprintln!(
        "detector velocity (CW-CCW, 0.3 m, n=2): {:.2} nm/s, displacement {:.1} pm",
        v * 1e9,
        r.displacement_amplitude * 1e12
    );
    assert!((50e-9..=150e-9).contains(&v), "{v:e}");
}

// ---------------------------------------------------------------------------------------------
// 6. Convergence of Resolution::converged()
// ---------------------------------------------------------------------------------------------

/// Doubles one resolution axis (or, for the last entry, swaps the bar quadrature for the exact
/// field of the cuboid).
type Refinement = (&'static str, fn(&mut Resolution));

const REFINEMENTS: [Refinement; 8] = [
    ("doubling bar length cells", |r| r.bar.length.cells *= 2),
    ("doubling bar width points", |r| r.bar.width.order *= 2),
    ("doubling bar height points", |r| r.bar.height.order *= 2),
    ("doubling detector length cells", |r| {
        r.detector.length.cells *= 2
    }),
    ("doubling detector width points", |r| {
        r.detector.width.order *= 2
    }),
    ("doubling detector height points", |r| {
        r.detector.height.order *= 2
    }),
    ("doubling angles", |r| r.angles *= 2),
    // Not a doubling but an independent reference for the whole bar quadrature: the closed-form
    // field of the homogeneous cuboid (Nagy et al. 2000, DESIGN.md §2.2).
    ("bars as exact prisms", |r| r.bar_model = BarModel::Prism),
];

/// `Resolution::converged()` is documented as converged to 1e-4 in Gamma from d0 = 0.29 m. Doubling
/// any one axis must change |Gamma| and the complex Gamma by less than 1e-4 relative, for the four
/// two-bar configurations, n = 2 and 4. d0 = 0.29 m is the paper's closest distance (App. B),
/// where the bar tips pass 3.6 cm from the beam and the field varies fastest.
///
/// Cost: 3 distances x (1 + 7 x 2) x 30e6 = 1.35e9 interactions plus the prism row: about 1 s
/// in release and 30-90 s in the debug profile on 2 cores (the heaviest test of this file; it is
/// kept at full strength because debug still fits in the ~3 min budget).
#[test]
fn converged_resolution_is_converged() {
    let setup = Setup::paper();
    let base = Resolution::converged();
    let configs = two_bar_configurations();
    let distances = [0.29, 0.3, 0.6];
    let gammas = |res: Resolution, d0: f64| -> Vec<Complex64> {
        let a = Engine::new(setup.clone(), res)
            .unwrap()
            .bar_coefficients(d0)
            .unwrap();
        configs
            .iter()
            .flat_map(|c| [2, 4].map(|n| gamma(&setup, &a, c, n)))
            .collect()
    };
    let reference: Vec<Vec<Complex64>> = distances.iter().map(|&d| gammas(base, d)).collect();
    let mut failures = Vec::new();
    for (name, refine) in REFINEMENTS {
        let mut res = base;
        refine(&mut res);
        let (mut worst_abs, mut worst_complex) = (0.0f64, 0.0f64);
        for (i, &d0) in distances.iter().enumerate() {
            for (g0, g1) in reference[i].iter().zip(gammas(res, d0)) {
                worst_abs = worst_abs.max((g1.norm() - g0.norm()).abs() / g0.norm());
                worst_complex = worst_complex.max((g1 - g0).norm() / g0.norm());
            }
        }
        eprintln!(
            "convergence, {name:<32}: worst |d|Gamma||/|Gamma| {worst_abs:.2e}, \
             |dGamma|/|Gamma| {worst_complex:.2e}"
        );
        if worst_abs >= 1e-4 || worst_complex >= 1e-4 {
            failures.push(name);
        }
    }
    assert!(failures.is_empty(), "not converged along {failures:?}");
}

// ---------------------------------------------------------------------------------------------
// 7. Fast kernel vs reference, and thread-count independence
// ---------------------------------------------------------------------------------------------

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
        parallel::with_threads(threads, || bits(engine.bar_coefficients(0.31).unwrap())).unwrap()
    };
    let one = run(Some(1));
    assert_eq!(one, run(Some(2)));
    assert_eq!(one, run(Some(3)));
    assert_eq!(one, run(None));
}

// ---------------------------------------------------------------------------------------------
// 8. Bad input
// ---------------------------------------------------------------------------------------------

/// Sets one field of a setup.
type Mutator = (&'static str, fn(&mut Setup, f64));

/// Fields that must be finite and > 0.
const POSITIVE_FIELDS: [Mutator; 16] = [
    ("detector.length", |s, v| s.detector.length = v),
    ("detector.width", |s, v| s.detector.width = v),
    ("detector.height", |s, v| s.detector.height = v),
    ("detector.mass", |s, v| s.detector.mass = v),
    ("detector.bending_stiffness", |s, v| {
        s.detector.bending_stiffness = v
    }),
    ("detector.quality_factor", |s, v| {
        s.detector.quality_factor = v
    }),
    ("detector.resonance_frequency", |s, v| {
        s.detector.resonance_frequency = Some(v)
    }),
    ("gravitational_constant", |s, v| {
        s.gravitational_constant = v
    }),
    ("bars[0].length", |s, v| s.bars[0].length = v),
    ("bars[0].width", |s, v| s.bars[0].width = v),
    ("bars[0].height", |s, v| s.bars[0].height = v),
    ("bars[0].mass", |s, v| s.bars[0].mass = v),
    ("bars[1].length", |s, v| s.bars[1].length = v),
    ("bars[1].width", |s, v| s.bars[1].width = v),
    ("bars[1].height", |s, v| s.bars[1].height = v),
    ("bars[1].mass", |s, v| s.bars[1].mass = v),
];

/// Fields that must be finite.
const FINITE_FIELDS: [Mutator; 11] = [
    ("bars[0].x", |s, v| s.bars[0].x = v),
    ("bars[0].z", |s, v| s.bars[0].z = v),
    ("bars[0].phase_offset_deg", |s, v| {
        s.bars[0].phase_offset = v
    }),
    ("bars[0].eccentricity_x", |s, v| {
        s.bars[0].eccentricity[0] = v
    }),
    ("bars[0].eccentricity_y", |s, v| {
        s.bars[0].eccentricity[1] = v
    }),
    ("bars[1].x", |s, v| s.bars[1].x = v),
    ("bars[1].z", |s, v| s.bars[1].z = v),
    ("bars[1].phase_offset_deg", |s, v| {
        s.bars[1].phase_offset = v
    }),
    ("bars[1].eccentricity_x", |s, v| {
        s.bars[1].eccentricity[0] = v
    }),
    ("bars[1].eccentricity_y", |s, v| {
        s.bars[1].eccentricity[1] = v
    }),
    ("misalignment_deg", |s, v| s.misalignment = v),
];

fn assert_out_of_range<T: std::fmt::Debug>(result: Result<T>, name: &str) {
    match result {
        Err(e @ Error::OutOfRange { .. }) => {
            let Error::OutOfRange { field, .. } = &e else {
                unreachable!()
            };
            assert_eq!(field, name, "{e}");
            assert!(e.to_string().contains(name), "{e}");
        }
        Err(other) => panic!("{name}: expected OutOfRange, got {other:?}"),
        Ok(_) => panic!("{name}: expected OutOfRange, got Ok"),
    }
}

#[test]
fn invalid_fields_are_named() {
    for (name, set) in POSITIVE_FIELDS {
        for v in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 0.0, -0.0, -1.0] {
            let mut s = Setup::paper();
            set(&mut s, v);
            assert_out_of_range(Engine::new(s, coarse(8)), name);
        }
    }
    for (name, set) in FINITE_FIELDS {
        for v in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let mut s = Setup::paper();
            set(&mut s, v);
            assert_out_of_range(Engine::new(s, coarse(8)), name);
        }
    }
    let engine = Engine::new(Setup::paper(), coarse(8)).unwrap();
    for d0 in [f64::NAN, f64::INFINITY, 0.0, -0.3] {
        assert_out_of_range(engine.bar_coefficients(d0), "d0");
    }
    assert_out_of_range(
        Response::new(
            &Setup::paper().detector,
            G_CODATA_2018,
            0,
            Complex64::new(1.0, 0.0),
        ),
        "harmonic",
    );
    assert_out_of_range(parallel::with_threads(Some(0), || ()), "threads");
}

/// The bars' swept discs (radius hypot(l/2, w/2)) must clear the beam (half width w_d/2):
/// d0 > w_d/2 + sqrt(r^2 - dx^2), where dx is the bar's distance beyond the end of the beam.
#[test]
fn collisions_name_the_bar_and_the_minimum_distance() {
    let setup = Setup::paper();
    let engine = Engine::new(setup.clone(), coarse(8)).unwrap();
    let bar = &setup.bars[0];
    let expected_min = 0.5 * setup.detector.width + (0.5 * bar.length).hypot(0.5 * bar.width);
    let err = engine.bar_coefficients(0.2).unwrap_err();
    let Error::Collision { body, min_d0, .. } = &err else {
        panic!("expected a collision, got {err:?}");
    };
    assert_eq!(body, "bars[0]");
    assert!(
        (min_d0 - expected_min).abs() < 1e-12,
        "{min_d0} vs {expected_min}"
    );
    let message = err.to_string();
    assert!(message.contains("bars[0]"), "{message}");
    assert!(message.contains(&format!("{min_d0:.6}")), "{message}");
    // The minimum is the real threshold.
    assert!(engine.bar_coefficients(expected_min - 1e-9).is_err());
    assert!(engine.bar_coefficients(expected_min + 1e-9).is_ok());

    // Raise bar 1 above the beam: now bar 2 is the one that hits, and it is named.
    let mut raised = setup.clone();
    raised.bars[0].z = 0.02;
    let engine = Engine::new(raised, coarse(8)).unwrap();
    let err = engine.bar_coefficients(0.2).unwrap_err();
    assert!(
        matches!(&err, Error::Collision { body, .. } if body == "bars[1]"),
        "{err:?}"
    );
    assert!(err.to_string().contains("bars[1]"));

    // Two bars whose swept discs overlap.
    let mut crowded = setup;
    crowded.bars[1].x = crowded.bars[0].x + 0.3;
    let err = Engine::new(crowded, coarse(8)).unwrap_err();
    assert!(matches!(err, Error::BodiesOverlap { .. }), "{err:?}");
}

#[test]
fn unknown_configurations_are_refused() {
    for name in ["CCW-XX", "CCW", "off-off", "CCW-CW-CW", "", "ccw_cw"] {
        let err = Configuration::parse(name, 2).unwrap_err();
        assert!(
            matches!(err, Error::UnknownConfiguration { .. }),
            "{name}: {err:?}"
        );
        assert!(err.to_string().contains(name), "{err}");
    }
    // Case-insensitive names are accepted.
    assert!(Configuration::parse("ccw-Cw", 2).is_ok());
}

#[test]
fn bad_resolutions_are_refused() {
    let setup = Setup::paper();
    let base = Resolution::converged();
    type ResMutator = (&'static str, fn(&mut Resolution));
    let zero: [ResMutator; 9] = [
        ("resolution.bar.length.cells", |r| r.bar.length.cells = 0),
        ("resolution.bar.width.order", |r| r.bar.width.order = 0),
        ("resolution.bar.height.cells", |r| r.bar.height.cells = 0),
        ("resolution.detector.length.cells", |r| {
            r.detector.length.cells = 0
        }),
        ("resolution.detector.width.order", |r| {
            r.detector.width.order = 0
        }),
        ("resolution.detector.height.cells", |r| {
            r.detector.height.cells = 0
        }),
        ("resolution.angles", |r| r.angles = 0),
        ("resolution.angles", |r| r.angles = 1),
        ("resolution.detector.length.cells", |r| {
            r.detector.length.cells = usize::MAX
        }),
    ];
    for (name, set) in zero {
        let mut r = base;
        set(&mut r);
        assert_out_of_range(Engine::new(setup.clone(), r), name);
    }
    let huge: [ResMutator; 3] = [
        // 6.4e6 points per bar.
        ("resolution.bar", |r| {
            r.bar.length = AxisRule::new(100_000, 64)
        }),
        // 5.8e7 detector nodes.
        ("resolution.detector", |r| {
            r.detector.length = AxisRule::new(100_000, 64)
        }),
        // 1e6 points x 1e6 nodes x 64 angles = 6.4e13 interactions per distance.
        ("resolution", |r| {
            r.model = DetectorModel::Line;
            r.bar = BarRule {
                length: AxisRule::new(100_000, 10),
                width: AxisRule::new(1, 1),
                height: AxisRule::new(1, 1),
            };
            r.detector.length = AxisRule::new(100_000, 10);
        }),
    ];
    for (name, set) in huge {
        let mut r = base;
        set(&mut r);
        match Engine::new(setup.clone(), r) {
            Err(Error::TooLarge { what, .. }) => assert_eq!(what, name),
            other => panic!("{name}: expected TooLarge, got {other:?}"),
        }
    }
}

/// Any f64, with the special values over-represented.
fn nasty_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(0.0),
        Just(-0.0),
        Just(f64::MIN_POSITIVE),
        Just(5e-324),
        Just(f64::MAX),
        Just(-f64::MAX),
        -2.0..2.0f64,
        1e-12..1e-6f64,
        any::<f64>(),
    ]
}

fn small_resolution() -> impl Strategy<Value = Resolution> {
    let rule = || (0usize..3, 0usize..3).prop_map(|(c, o)| AxisRule::new(c, o));
    (
        [rule(), rule(), rule(), rule(), rule(), rule()],
        0usize..7,
        any::<bool>(),
        any::<bool>(),
        prop_oneof![
            Just(BarModel::Points),
            Just(BarModel::Prism),
            Just(BarModel::Rod)
        ],
    )
        .prop_map(|(r, angles, half, line, bar_model)| Resolution {
            bar: BarRule {
                length: r[0],
                width: r[1],
                height: r[2],
            },
            detector: DetectorRule {
                length: r[3],
                width: r[4],
                height: r[5],
            },
            model: if line {
                DetectorModel::Line
            } else {
                DetectorModel::Volume
            },
            angles,
            half_turn_symmetry: half,
            bar_model,
            ..Resolution::paper()
        })
}

proptest! {
    #![proptest_config(config(256))]

    /// Random garbage in any field (NaN, infinities, zeros, subnormals, huge values) gives Ok or
    /// Err, never a panic; and when the one changed field is invalid, the error names it.
    #[test]
    fn garbage_never_panics(
        field in 0usize..(POSITIVE_FIELDS.len() + FINITE_FIELDS.len()),
        value in nasty_f64(),
        extra_field in 0usize..(POSITIVE_FIELDS.len() + FINITE_FIELDS.len()),
        extra_value in nasty_f64(),
        two in any::<bool>(),
        d0 in nasty_f64(),
        res in small_resolution(),
    ) {
        let all: Vec<Mutator> = POSITIVE_FIELDS.iter().chain(&FINITE_FIELDS).copied().collect();
        let mut setup = Setup::paper();
        (all[field].1)(&mut setup, value);
        if two {
            (all[extra_field].1)(&mut setup, extra_value);
        }
        let outcome = catch_unwind(AssertUnwindSafe(|| {
            let engine = Engine::new(setup.clone(), res);
            let coefficients = engine.as_ref().ok().map(|e| e.bar_coefficients(d0));
            (engine.map(|_| ()), coefficients.map(|c| c.map(|_| ())))
        }));
        prop_assert!(outcome.is_ok(), "panicked for {setup:?} {res:?} d0={d0}");
        let (engine, _) = outcome.unwrap();
        // With only one field changed and a valid resolution, an invalid value must be named.
        let invalid = if field < POSITIVE_FIELDS.len() {
            !(value.is_finite() && value > 0.0)
        } else {
            !value.is_finite()
        };
        if !two && invalid && res.validate().is_ok() {
            match engine {
                Err(Error::OutOfRange { field: named, .. }) => prop_assert_eq!(named, all[field].0),
                other => prop_assert!(false, "{}: expected OutOfRange, got {other:?}", all[field].0),
            }
        }
    }
}
