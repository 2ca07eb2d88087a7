//! Precision of the exact bar fields against 90-digit references (issue 15, "a stable prism").
//!
//! `tests/data/prism_reference.tsv` holds the cuboid field (Nagy et al. 2000) and the thin-rod
//! field evaluated with mpmath at 90 digits by `scripts/prism_reference.py`, for a cube, the
//! paper's bar, a 1000:1 rod, a 1000:1 plate, a 1e4:1 needle, a 1e4:1 plate and a
//! 1 : 1e-2 : 1e-4 strip, at points from the surface (down to 1e-9 diagonals from it) out to
//! 1e6 diagonals, on faces, edges and corners, and inside. Every point must come out within
//! 1e-13 relative of the reference. The plain corner sum of the closed form misses that by up
//! to five orders of magnitude between one and three diagonals, and by two near the surface of
//! a 1e4:1 needle, so these tests fail for it.
//!
//! The rod far from its centre is checked against `tests/data/rod_far_reference.tsv` (60-digit
//! mpmath values by `scripts/rod_far_reference.py`): no 1 Omega harmonic, a 2 Omega one that
//! matches, and no jump where the closed form hands over to the far-field series.
//!
//! Run with `cargo test --release --test prism_precision -- --nocapture` for the tables.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

use gravkernel::detector::DetectorNodes;
use gravkernel::geometry::{rod_far_field_over_g, rod_field_over_g, Bar, Cuboid};
use gravkernel::numerics::harmonics::coefficients;
use gravkernel::*;
use std::collections::BTreeMap;
use std::f64::consts::PI;

/// Relative error allowed anywhere, outside, on or inside the body.
const TOLERANCE: f64 = 1e-13;

/// Distance bands in diagonals from the centre; band 0 starts at the surface.
const BANDS: [(&str, f64); 5] = [
    ("surface-1", 1.0),
    ("1-3", 3.0),
    ("3-10", 10.0),
    ("10-100", 100.0),
    ("100-1e6", f64::INFINITY),
];

struct Reference {
    shapes: BTreeMap<String, Cuboid>,
    /// (kind, shape or rod ends, point, field).
    rows: Vec<(String, String, [f64; 3], [f64; 3])>,
    /// Rod rows: (a, b, point, field per unit line density).
    rods: Vec<(f64, f64, [f64; 3], [f64; 3])>,
}

fn reference() -> Reference {
    let text = include_str!("data/prism_reference.tsv");
    let mut r = Reference {
        shapes: BTreeMap::new(),
        rows: Vec::new(),
        rods: Vec::new(),
    };
    for line in text.lines().filter(|l| !l.starts_with('#')) {
        let f: Vec<&str> = line.split('\t').collect();
        let num = |i: usize| f[i].parse::<f64>().unwrap();
        let v3 = |i: usize| [num(i), num(i + 1), num(i + 2)];
        match f[0] {
            "shape" => {
                let c = Cuboid {
                    lo: v3(2),
                    hi: v3(5),
                    density: 1.0,
                };
                r.shapes.insert(f[1].to_string(), c);
            }
            "point" | "sweep" => r.rows.push((f[0].into(), f[1].into(), v3(2), v3(5))),
            "rod" => r.rods.push((num(1), num(2), v3(3), v3(6))),
            other => panic!("unknown row kind {other}"),
        }
    }
    r
}

fn norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

fn rel_error(got: [f64; 3], want: [f64; 3]) -> f64 {
    let e = norm([got[0] - want[0], got[1] - want[1], got[2] - want[2]]) / norm(want);
    if e.is_nan() {
        f64::INFINITY
    } else {
        e
    }
}

fn inside_or_on(c: &Cuboid, p: [f64; 3]) -> bool {
    (0..3).all(|q| p[q] >= c.lo[q] && p[q] <= c.hi[q])
}

fn band(c: &Cuboid, p: [f64; 3]) -> usize {
    let centre = c.centre();
    let d = norm([p[0] - centre[0], p[1] - centre[1], p[2] - centre[2]]) / c.diagonal();
    BANDS
        .iter()
        .position(|&(_, hi)| d < hi)
        .unwrap_or(BANDS.len() - 1)
}

#[test]
fn cuboid_field_is_within_1e13_of_90_digit_references_from_the_surface_to_1e6_diagonals() {
    let r = reference();
    // shape -> (max error per band, on/inside), and the worst point.
    let mut table: BTreeMap<&str, ([f64; 6], [usize; 6])> = BTreeMap::new();
    let mut worst = (0.0, String::new());
    for (kind, name, p, want) in &r.rows {
        if kind != "point" {
            continue;
        }
        let c = &r.shapes[name];
        let got = c.field_over_g(*p);
        let e = rel_error(got, *want);
        let col = if inside_or_on(c, *p) { 5 } else { band(c, *p) };
        let entry = table.entry(name.as_str()).or_insert(([0.0; 6], [0; 6]));
        entry.0[col] = entry.0[col].max(e);
        entry.1[col] += 1;
        if e > worst.0 {
            worst = (e, format!("{name} at {p:?}: {got:?} vs {want:?}"));
        }
    }
    println!(
        "max relative error of Cuboid::field_over_g against 90-digit mpmath (points per cell)"
    );
    print!("{:>10}", "shape");
    for (label, _) in BANDS {
        print!("  {label:>14}");
    }
    println!("  {:>14}", "on/inside");
    for (name, (errors, counts)) in &table {
        print!("{name:>10}");
        for col in 0..6 {
            print!("  {:>9.2e} ({:>2})", errors[col], counts[col]);
        }
        println!();
    }
    println!("worst: {:.2e}, {}", worst.0, worst.1);
    assert_eq!(table.len(), r.shapes.len());
    assert!(
        table.values().all(|(_, n)| n.iter().all(|&n| n > 0)),
        "every band of every shape has points"
    );
    assert!(worst.0 <= TOLERANCE, "worst {:.2e}: {}", worst.0, worst.1);
}

#[test]
fn a_sweep_across_three_diagonals_has_a_smooth_error_without_a_jump() {
    // The old evaluation switched from the closed form to a point expansion at a fixed three
    // diagonals, and the field jumped there by the closed form's error (3e-8 for a 1000:1 rod).
    let r = reference();
    for shape in ["bar", "rod1000"] {
        let c = &r.shapes[shape];
        let sweep: Vec<(f64, f64)> = r
            .rows
            .iter()
            .filter(|(kind, name, _, _)| kind == "sweep" && name == shape)
            .map(|(_, _, p, want)| {
                (
                    norm(*p) / c.diagonal(),
                    rel_error(c.field_over_g(*p), *want),
                )
            })
            .collect();
        assert_eq!(sweep.len(), 30);
        let line: Vec<String> = sweep.iter().map(|(_, e)| format!("{e:.0e}")).collect();
        println!("{shape}, 1 to 6 diagonals: {}", line.join(" "));
        let jump = sweep
            .windows(2)
            .map(|w| (w[1].1 - w[0].1).abs())
            .fold(0.0, f64::max);
        let max = sweep.iter().map(|s| s.1).fold(0.0, f64::max);
        println!("{shape}: max error {max:.2e}, largest step between neighbours {jump:.2e}");
        assert!(max <= TOLERANCE && jump <= TOLERANCE, "{shape}: {sweep:?}");
    }
}

#[test]
fn rod_field_is_within_1e13_of_90_digit_references_out_to_1e6_lengths() {
    let r = reference();
    let mut worst = (0.0, String::new());
    let mut per_decade: BTreeMap<i32, f64> = BTreeMap::new();
    for &(a, b, p, want) in &r.rods {
        // Unit line density: mass = length.
        let got = rod_field_over_g(a, b, b - a, p);
        let e = rel_error(got, want);
        let decade = norm(p).log10().floor() as i32;
        let slot = per_decade.entry(decade).or_insert(0.0);
        *slot = slot.max(e);
        if e > worst.0 {
            worst = (e, format!("at {p:?}: {got:?} vs {want:?}"));
        }
    }
    let line: Vec<String> = per_decade
        .iter()
        .map(|(d, e)| format!("1e{d}: {e:.1e}"))
        .collect();
    println!(
        "rod, max relative error per decade of distance (lengths): {}",
        line.join(", ")
    );
    assert!(r.rods.len() >= 60);
    assert!(worst.0 <= TOLERANCE, "worst {:.2e} {}", worst.0, worst.1);
}

/// Amplitudes |c_1| and |c_2| of g_y at the detector's end over one turn of the paper's first
/// bar, sampled at 64 angles through `Engine::field` (the bar's frame and back, as every
/// closed-form evaluation in the engine), at `lengths` bar lengths.
fn first_harmonics(model: BarModel, rule: Option<BarRule>, lengths: f64) -> (f64, f64) {
    let mut setup = Setup::paper();
    setup.bars.truncate(1);
    let mut res = Resolution {
        half_turn_symmetry: false,
        bar_model: model,
        ..Resolution::paper()
    };
    if let Some(rule) = rule {
        res.bar = rule;
    }
    let engine = Engine::new(setup.clone(), res).unwrap();
    let d0 = lengths * setup.bars[0].length;
    let n = 64;
    let gy: Vec<f64> = (0..n)
        .map(|j| {
            let angle = 2.0 * std::f64::consts::PI * j as f64 / n as f64;
            engine.field(d0, &[angle], &[[0.1, 0.0, 0.0]]).unwrap()[0][1]
        })
        .collect();
    let c = gravkernel::numerics::harmonics::coefficients(&gy).unwrap();
    (c[1].norm(), c[2].norm())
}

#[test]
fn the_rod_keeps_its_2_omega_harmonic_and_no_1_omega_far_out() {
    // A half turn maps the symmetric rod onto itself, so its field has no 1 Omega harmonic;
    // the 2 Omega one is the quadrupole's, (L / d)^2 ~ 1e-9 of the field at 1e4 lengths. The
    // plain differences 1/R_a - 1/R_b lost d / L digits: at 3000 lengths 2 Omega was off by
    // 1e-5 and 1 Omega was 4e-6 of it (2e-4 at 1e4 lengths). Both now sit at the floor that
    // the rounding of the sample points themselves sets (the bar frame's coordinates carry
    // 1e-16 relative errors, 1e-7 of the quadrupole at 1e4 lengths), the floor that point
    // masses and the prism share. The reference for 2 Omega is the same rod as 40
    // Gauss-Legendre point masses on its axis.
    let on_axis = BarRule {
        length: AxisRule::new(1, 40),
        width: AxisRule::new(1, 1),
        height: AxisRule::new(1, 1),
    };
    for lengths in [300.0, 3000.0, 1e4] {
        let (rod1, rod2) = first_harmonics(BarModel::Rod, None, lengths);
        let (_, line2) = first_harmonics(BarModel::Points, Some(on_axis), lengths);
        let ratio = rod1 / rod2;
        let off = (rod2 - line2).abs() / line2;
        println!(
            "rod at {lengths:>6} lengths: |c1|/|c2| = {ratio:.1e}, 2 Omega vs 40 points on the axis {off:.1e}"
        );
        assert!(ratio < 1e-12, "{lengths}: 1 Omega / 2 Omega = {ratio:.2e}");
        assert!(off < 1e-6, "{lengths}: 2 Omega off by {off:.2e}");
    }
}

// The thin rod far from its centre (issue 15, item 1, the rod): `tests/data/rod_far_reference.tsv`
// holds 60-digit mpmath values written by `scripts/rod_far_reference.py`.

const LENGTHS: [f64; 3] = [300.0, 3000.0, 1e4];
const ANGLES: usize = 64;

struct FarReference {
    sweep: Vec<([f64; 3], [f64; 3])>,
    /// (bar lengths, c_2 of g_y / G).
    harmonics: Vec<(f64, Complex64)>,
}

fn far_reference() -> FarReference {
    let mut r = FarReference {
        sweep: Vec::new(),
        harmonics: Vec::new(),
    };
    for line in include_str!("data/rod_far_reference.tsv").lines() {
        if line.starts_with('#') {
            continue;
        }
        let f: Vec<&str> = line.split('\t').collect();
        let num = |i: usize| f[i].parse::<f64>().unwrap();
        match f[0] {
            "sweep" => r
                .sweep
                .push(([num(1), num(2), num(3)], [num(4), num(5), num(6)])),
            "harmonic" => r.harmonics.push((num(1), Complex64::new(num(2), num(3)))),
            other => panic!("unknown row kind {other}"),
        }
    }
    r
}

fn angle(j: usize) -> f64 {
    2.0 * PI * j as f64 / ANGLES as f64
}

/// The paper's first bar alone, with the engine's setup and resolution for `model`.
fn paper_bar(model: BarModel) -> (Setup, Resolution) {
    let mut setup = Setup::paper();
    setup.bars.truncate(1);
    let res = Resolution {
        half_turn_symmetry: false,
        bar_model: model,
        ..Resolution::paper()
    };
    (setup, res)
}

/// The detector point of the harmonic references, from the bar's rotation centre, m.
fn detector_offset(setup: &Setup, d0: f64) -> [f64; 3] {
    let c = setup.centre(0, d0);
    [0.1 - c[0], -c[1], -c[2]]
}

#[test]
fn the_switch_to_the_far_field_series_does_not_jump() {
    // A unit rod turned by 0.3 rad, on a line from 3 to 5 lengths across the switch at 3.85:
    // the closed form before it, the series after it, both within 1e-15 of 60-digit values.
    let bar = Bar {
        length: 1.0,
        width: 1e-3,
        height: 1e-3,
        mass: 1.0,
        x: 0.0,
        z: 0.0,
        phase_offset: 0.0,
        eccentricity: [0.0, 0.0],
    };
    let turn = 0.3f64.sin_cos();
    let u = [turn.1, turn.0, 0.0];
    let r = far_reference();
    assert_eq!(r.sweep.len(), 40);
    let mut errors = Vec::new();
    let (mut near, mut far) = (0, 0);
    for (p, want) in &r.sweep {
        let got = bar.closed_form_field_over_g_turned(BarModel::Rod, turn, *p);
        match rod_far_field_over_g(0.5, 1.0, u, *p) {
            Some(series) => {
                far += 1;
                assert_eq!(got, series.total(), "the series beyond the switch");
            }
            None => near += 1,
        }
        errors.push(rel_error(got, *want));
    }
    let line: Vec<String> = errors.iter().map(|e| format!("{e:.0e}")).collect();
    println!("rod, 3 to 5 lengths: {}", line.join(" "));
    let max = errors.iter().copied().fold(0.0, f64::max);
    let jump = errors
        .windows(2)
        .map(|w| (w[1] - w[0]).abs())
        .fold(0.0, f64::max);
    println!("{near} near, {far} far; max error {max:.2e}, largest step {jump:.2e}");
    assert!(near >= 10 && far >= 10, "the line crosses the switch");
    assert!(max <= 1e-15, "max error {max:.2e}: {errors:?}");
}

#[test]
fn the_rods_quadrupole_and_up_match_60_digit_references_far_out() {
    // The far field's angle-dependent part, on its own, to 1e-13 of the 60-digit 2 Omega
    // coefficient. The bar-frame closed form minus the same monopole is off by the rounding
    // of the turned point (1e-16 of the monopole, (d / L)^2 times 2 Omega), printed beside.
    let (setup, _) = paper_bar(BarModel::Rod);
    let bar = &setup.bars[0];
    for (lengths, want) in far_reference().harmonics {
        let offset = detector_offset(&setup, lengths * bar.length);
        let (mut rest, mut old) = (Vec::new(), Vec::new());
        for j in 0..ANGLES {
            let (s, c) = angle(j).sin_cos();
            let far = rod_far_field_over_g(0.5 * bar.length, bar.mass, [c, s, 0.0], offset)
                .expect("far from the rod");
            rest.push(far.rest[1]);
            let p = [
                c * offset[0] + s * offset[1],
                -s * offset[0] + c * offset[1],
                0.0,
            ];
            let g = rod_field_over_g(-0.5 * bar.length, 0.5 * bar.length, bar.mass, p);
            old.push(s * g[0] + c * g[1] - far.monopole[1]);
        }
        let got = coefficients(&rest).unwrap()[2];
        let before = coefficients(&old).unwrap()[2];
        let error = (got - want).norm() / want.norm();
        let old_error = (before - want).norm() / want.norm();
        println!(
            "{lengths:>6} lengths: 2 Omega of the series' rest {error:.1e}, of the bar-frame closed form {old_error:.1e}"
        );
        assert!(error <= 1e-13, "{lengths}: {error:.2e}");
    }
}

#[test]
fn engine_field_has_no_1_omega_and_a_2_omega_within_its_own_rounding() {
    // Through `Engine::field`, g_y is a double of the size of the monopole, so 2 Omega can be
    // no better than about 1e-16 |c_0| / |c_2| ((d / L)^2 1e-16); within that, it matches the
    // references, and to 1e-10 where that allows (300 lengths). 1 Omega is nothing: a half
    // turn gives the same bits.
    let (setup, res) = paper_bar(BarModel::Rod);
    let engine = Engine::new(setup.clone(), res).unwrap();
    let g = setup.gravitational_constant;
    for (lengths, want) in far_reference().harmonics {
        let d0 = lengths * setup.bars[0].length;
        let gy: Vec<f64> = (0..ANGLES)
            .map(|j| engine.field(d0, &[angle(j)], &[[0.1, 0.0, 0.0]]).unwrap()[0][1] / g)
            .collect();
        let c = coefficients(&gy).unwrap();
        let error = (c[2] - want).norm() / want.norm();
        let floor = 8.0 * f64::EPSILON * c[0].norm() / want.norm();
        let ratio = c[1].norm() / c[2].norm();
        println!(
            "{lengths:>6} lengths: |c1|/|c2| = {ratio:.1e}, 2 Omega error {error:.1e} (rounding floor {floor:.1e})"
        );
        assert!(ratio < 1e-12, "{lengths}: 1 Omega / 2 Omega = {ratio:.2e}");
        assert!(error <= floor.max(1e-10), "{lengths}: {error:.2e}");
    }
}

#[test]
fn the_modal_force_of_the_rod_has_no_1_omega_and_2_omega_at_its_rounding() {
    // Through the modal force (`bar_coefficients`, every angle computed). Its node terms
    // cancel: a free-free mode ignores a uniform field and its gradient, so the modal force
    // is (L_d / d)^2 of the terms. The monopole's terms, the same at every angle, are summed
    // apart from the terms that turn, whose rounding alone then bounds both harmonics:
    // 2 Omega matches the sum over the nodes of their weights times the 60-digit-exact
    // 2 Omega of the series' rest within it, and 1 Omega, which symmetry forces to zero, is
    // below 1e-12 of 2 Omega at every distance. Summed together, the monopole's rounding
    // made 2 Omega 1e-6 off at 300 lengths and noise at 1e4.
    let (setup, res) = paper_bar(BarModel::Rod);
    let engine = Engine::new(setup.clone(), res).unwrap();
    let nodes = DetectorNodes::new(&setup.detector, res.model, &res.detector).unwrap();
    let bar = &setup.bars[0];
    let g = setup.gravitational_constant;
    for lengths in LENGTHS {
        let d0 = lengths * bar.length;
        let c = &engine.bar_coefficients(d0).unwrap()[0];
        let centre = setup.centre(0, d0);
        let mut want = Complex64::new(0.0, 0.0);
        let mut scale = 0.0;
        for i in 0..nodes.len() {
            let offset = [
                nodes.x[i] - centre[0],
                nodes.y[i] - centre[1],
                nodes.z[i] - centre[2],
            ];
            let rest: Vec<[f64; 3]> = (0..ANGLES)
                .map(|j| {
                    let (s, co) = angle(j).sin_cos();
                    rod_far_field_over_g(0.5 * bar.length, bar.mass, [co, s, 0.0], offset)
                        .expect("far from the rod")
                        .rest
                })
                .collect();
            let weights = [nodes.px[i], nodes.py[i], nodes.pz[i]];
            for q in 0..3 {
                let series: Vec<f64> = rest.iter().map(|r| r[q]).collect();
                want += coefficients(&series).unwrap()[2] * (g * weights[q]);
            }
            let largest = rest.iter().map(|r| norm(*r)).fold(0.0, f64::max);
            scale += g * norm(weights) * largest;
        }
        let floor = 8.0 * f64::EPSILON * scale;
        let ratio = c[1].norm() / c[2].norm();
        let error = (c[2] - want).norm() / want.norm();
        println!(
            "{lengths:>6} lengths: modal force |c1|/|c2| = {ratio:.1e}, 2 Omega vs the nodes' sum {error:.1e} (rounding floor {:.1e})",
            floor / want.norm()
        );
        assert!(
            c[1].norm() <= floor,
            "{lengths}: 1 Omega {:.2e}",
            c[1].norm()
        );
        assert!(
            error <= (floor / want.norm()).max(1e-10),
            "{lengths}: {error:.2e}"
        );
        // The engine's sample angles are half-turn symmetric to the bit (`sample_sin_cos`),
        // so the turning terms a half turn apart are the same bits: no 1 Omega at all.
        assert!(ratio < 1e-12, "{lengths}: 1 Omega / 2 Omega = {ratio:.2e}");
    }
}
