//! The quadrature part of the error bar (docs/design.md, "Error model"): the full rule's error
//! from two embedded ones by Richardson's argument, the rate it may believe, and the guard of
//! one harmonic's estimate by its neighbours'.

use super::error_bar::{ASYMPTOTIC, MAX_RATE, MIN_RATE, ORDER_DROP_RATE, QUADRATURE_SAFETY};
use crate::geometry::BodyShape;
use crate::numerics::quadrature::AxisRule;
use crate::numerics::resolution::{BarModel, DetectorModel, Resolution};
use crate::setup::Setup;

/// |Gamma - Gamma*| from the full rule and two embedded ones, by Richardson's argument.
///
/// With an error shrinking by rho per refinement, d1 = |Gamma_c - Gamma| = (rho - 1) E and
/// d2 = |Gamma_cc - Gamma_c| = rho d1, so E = d1 / (rho - 1) with rho = d2 / d1, kept within
/// 2 .. `cap` (the fastest rate the rules can show there, [`order_drop_rate`]). Where the
/// first embedded rule is far off (d1 above [`ASYMPTOTIC`] of |Gamma|) and rho is below
/// [`MIN_RATE`] (not converging yet), the larger of d1 and d2 but at most d1 / (rho - 1) kept
/// within d1 .. 4 d1, and where rho is above the cap, d1 itself.
pub(super) fn quadrature_estimate(gamma: f64, d1: f64, d2: f64, cap: f64) -> f64 {
    let cap = cap.clamp(2.0, MAX_RATE);
    let rho = if d1 > 0.0 { d2 / d1 } else { f64::INFINITY };
    let richardson = d1 / (rho - 1.0).clamp(1.0, cap - 1.0);
    let far_off = d1 > ASYMPTOTIC * gamma;
    let estimate = if far_off && rho < MIN_RATE {
        // Not converging yet: the larger change, but no more than Richardson without the
        // reduction below d1 that a converged rate would justify. The coarser change d2 = rho d1
        // is not the full rule's error where the rules do converge (3 d2 was 30 to 67 times it
        // for a bar 3 mm from the detector); where they barely move or diverge (round-off noise
        // far away, rho near 1) it is kept.
        d1.max(d2).min(d1 / (rho - 1.0).clamp(0.25, 1.0))
    } else if far_off && rho > cap {
        d1
    } else {
        richardson
    };
    QUADRATURE_SAFETY * estimate
}

/// The fastest convergence per level the embedded rules are believed for the turning rotors
/// `turning` at `d0`: [`MAX_RATE`], or where an axis of one cell drops a Gauss point per level
/// (a bar's or a cylinder's cross-section, the volume detector's) [`ORDER_DROP_RATE`], unless
/// the gap allows more. Near the detector the rate measured against the crude one-point level
/// says nothing of the full rule's (75 to 1300 for bars 3 to 5 cm away, whose full rule's
/// error was 4 times a bar that believed it). Gauss-Legendre of order p on a half-extent a
/// converges as rho_B^(-2p), rho_B the Bernstein ellipse through the integrand's nearest
/// singularity; the other body a gap g beyond the interval's end puts it at s = 1 + g/a, so
/// rho_B = s + sqrt(s^2 - 1), and a level can gain rho_B^2: far away (g >> a) the fast rates
/// the far field shows are real, and a cap there made the bars 30 to 60 times the error.
pub(super) fn order_drop_rate(setup: &Setup, res: &Resolution, turning: &[bool], d0: f64) -> f64 {
    let drops = |r: AxisRule| r.cells == 1 && r.order >= 2;
    let bars = setup.bars.len();
    let mut half: f64 = 0.0;
    let mut gap = f64::INFINITY;
    for (k, _) in turning.iter().enumerate().filter(|(_, t)| **t) {
        gap = gap.min(setup.clearance(k, d0));
        if k < bars {
            let bar = &setup.bars[k];
            if res.bar_model == BarModel::Points {
                if drops(res.bar.width) {
                    half = half.max(0.5 * bar.width);
                }
                if drops(res.bar.height) {
                    half = half.max(0.5 * bar.height);
                }
            }
        } else if let BodyShape::Cylinder { height, .. } = &setup.bodies[k - bars].shape {
            if drops(res.body.height) {
                half = half.max(0.5 * height);
            }
        }
    }
    if res.model == DetectorModel::Volume {
        if drops(res.detector.width) {
            half = half.max(0.5 * setup.detector.width);
        }
        if drops(res.detector.height) {
            half = half.max(0.5 * setup.detector.height);
        }
    }
    if half <= 0.0 || !gap.is_finite() {
        return MAX_RATE;
    }
    let s = 1.0 + gap.max(0.0) / half;
    let rho = s + (s * s - 1.0).sqrt();
    (rho * rho).clamp(ORDER_DROP_RATE, MAX_RATE)
}

/// The harmonics `harmonics` and their neighbours of the same parity, n - 2 and n + 2, from 1
/// to `max_n`, sorted and without repeats.
pub(super) fn neighbourhood(harmonics: &[usize], max_n: usize) -> Vec<usize> {
    let mut out: Vec<usize> = harmonics
        .iter()
        .flat_map(|&n| [n.saturating_sub(2), n, n + 2])
        .filter(|&m| m >= 1 && m <= max_n)
        .collect();
    out.sort_unstable();
    out.dedup();
    out
}

/// What the neighbours n - 2 and n + 2 say of harmonic n's quadrature error: their geometric
/// mean, which a smoothly decaying error meets at n (so that it adds nothing there) while an
/// accidental cancellation of n's own difference falls below it; the one neighbour there is at
/// either end of the range.
pub(super) fn dip_guard(below: Option<f64>, above: Option<f64>) -> f64 {
    match (below, above) {
        (Some(b), Some(a)) => (a * b).sqrt(),
        (Some(x), None) | (None, Some(x)) => x,
        (None, None) => 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_richardson_estimate_follows_the_convergence_rate() {
        // A steady factor 16 per refinement: E = d1 / 15, times the safety factor.
        assert!(
            (quadrature_estimate(1.0, 1e-4, 1.6e-3, MAX_RATE) - QUADRATURE_SAFETY * 1e-4 / 15.0)
                .abs()
                < 1e-18
        );
        // Identical rules: no quadrature error.
        assert_eq!(quadrature_estimate(1.0, 0.0, 0.0, MAX_RATE), 0.0);
        // Far off and not converging: the larger change, but at most d1 / (rho - 1) within
        // d1 .. 4 d1: the first change where the rules converge (rho = 3), the second where
        // they barely move (rho = 1.6, 1.1) or diverge (rho = 0.2: the first).
        let far = |d2: f64| quadrature_estimate(1.0, 0.5, d2, MAX_RATE) / QUADRATURE_SAFETY;
        for (d2, want) in [(1.5, 0.5), (0.8, 0.8), (0.55, 0.55), (0.1, 0.5)] {
            assert!((far(d2) - want).abs() < 1e-15, "{d2}: {}", far(d2));
        }
        // Far off and faster than any steady rate: the first change itself.
        assert_eq!(
            quadrature_estimate(1.0, 0.5, 0.5 * 2.0 * MAX_RATE, MAX_RATE),
            QUADRATURE_SAFETY * 0.5
        );
        // A steady rate faster than the cap: the cap's.
        let capped = quadrature_estimate(1.0, 1e-6, 1e-6 * 2.0 * MAX_RATE, MAX_RATE);
        assert!((capped - QUADRATURE_SAFETY * 1e-6 / (MAX_RATE - 1.0)).abs() < 1e-20);
        // A rate measured above what the rules are believed (the one-point level): the cap's.
        let capped = quadrature_estimate(1.0, 3.5e-3, 3.5e-3 * 312.0, ORDER_DROP_RATE);
        assert!((capped - QUADRATURE_SAFETY * 3.5e-3 / 63.0).abs() < 1e-15);
        // Far off and faster than the geometry allows: the first change itself.
        assert_eq!(
            quadrature_estimate(1.0, 0.3, 0.3 * 75.0, 7.0),
            QUADRATURE_SAFETY * 0.3
        );
    }

    #[test]
    fn an_order_drop_level_gains_at_most_the_bernstein_rate_of_its_gap() {
        let setup = Setup::paper();
        let res = Resolution::converged();
        let both = [true, true];
        let contact = setup.min_distances().into_iter().fold(0.0, f64::max);
        let near = order_drop_rate(&setup, &res, &both, contact + 1e-3);
        let paper = order_drop_rate(&setup, &res, &both, 0.296);
        let far = order_drop_rate(&setup, &res, &both, 5.0);
        // Near contact, the order drop's own cap; further, what the gap allows (the paper's
        // thin bars at 0.296 m: more), up to the cap of the halving axes.
        assert_eq!(near, ORDER_DROP_RATE);
        assert!(
            near < paper && paper < far && far <= MAX_RATE,
            "{near} {paper} {far}"
        );
        // A bar whose cross-section rule halves cells has no order drop there, and prism bars
        // none at all: only the volume detector's one-cell axes are left.
        let mut halved = res;
        halved.bar.width = AxisRule { cells: 2, order: 3 };
        halved.bar.height = AxisRule { cells: 2, order: 3 };
        let mut prism = res;
        prism.bar_model = BarModel::Prism;
        let detector_only = order_drop_rate(&setup, &prism, &both, 0.296);
        assert_eq!(
            order_drop_rate(&setup, &halved, &both, 0.296),
            detector_only
        );
        // The line detector with prism bars: nothing drops an order.
        prism.model = DetectorModel::Line;
        assert_eq!(order_drop_rate(&setup, &prism, &both, 0.296), MAX_RATE);
    }

    #[test]
    fn the_dip_guard_interpolates_the_neighbours_geometrically() {
        // A smooth decay by 10 per two harmonics: the guard meets the harmonic's own estimate.
        assert!((dip_guard(Some(1e-4), Some(1e-6)) - 1e-5).abs() < 1e-18);
        assert_eq!(dip_guard(None, Some(3e-7)), 3e-7);
        assert_eq!(dip_guard(Some(2.0), None), 2.0);
        assert_eq!(dip_guard(None, None), 0.0);
    }

    #[test]
    fn the_neighbourhood_keeps_the_parity_and_the_range() {
        assert_eq!(neighbourhood(&[2, 4], 32), vec![2, 4, 6]);
        assert_eq!(neighbourhood(&[1], 32), vec![1, 3]);
        assert_eq!(neighbourhood(&[31, 2], 32), vec![2, 4, 29, 31]);
        assert_eq!(neighbourhood(&[], 32), Vec::<usize>::new());
    }
}
