//! Whether any two holes of a disc overlap, in O(n) expected time (issue 23, item 2: the
//! pairwise check took 19.7 s for 20 000 holes), and cancellable.
//!
//! A hierarchical grid: a hole of radius r in [2^L, 2^(L+1)) sits at level L, in the grid of
//! cells 2^(L+2) wide, which exceeds the distance of the centres of any two overlapping holes
//! of level L or below (their radii sum to less than 2^(L+2)). So a hole meets every hole of
//! its own level or above that it overlaps among the 3 x 3 cells around its own at that level;
//! each pair is found from its smaller hole. Holes that do not overlap have disjoint areas, so
//! a 3 x 3 block of level L holds at most about 60 holes of that level: the work per hole is
//! bounded by the number of levels in use.

use std::collections::HashMap;
use std::sync::atomic::{AtomicBool, Ordering};

use super::cylinder::Hole;
use crate::error::{Error, Result};

/// Holes handled between two looks at the cancel flag (well under a millisecond).
const HOLES_PER_POLL: usize = 256;

/// Levels this far below the disc's radius are merged into one, so that cell indices stay far
/// inside i64 (a hole 2^-60 of the disc's size is far below any rule's resolution anyway).
const DEEPEST_LEVEL_BELOW_DISC: i32 = 60;

/// Two holes that overlap.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Overlap {
    /// Index of the later hole.
    pub later: usize,
    /// Index of the earlier hole, below `later`.
    pub earlier: usize,
    /// Gap between their rims (negative), m.
    pub gap: f64,
}

/// The first overlapping pair of `holes`, as the pairwise loop over (later, earlier) met it,
/// or `None`. The holes must have finite, positive radii
/// and finite centres inside a disc of radius `disc_radius` (checked before). Stops with
/// [`Error::Interrupted`] soon after `cancel` is set.
pub(super) fn first_overlap(
    holes: &[Hole],
    disc_radius: f64,
    cancel: &AtomicBool,
) -> Result<Option<Overlap>> {
    search(holes, disc_radius, cancel).map(|(first, _)| first)
}

/// [`first_overlap`], and how many pairs it compared (for the tests of its cost).
fn search(
    holes: &[Hole],
    disc_radius: f64,
    cancel: &AtomicBool,
) -> Result<(Option<Overlap>, usize)> {
    let shallowest = disc_radius.log2().floor() as i32 - DEEPEST_LEVEL_BELOW_DISC;
    let level_of = |r: f64| (r.log2().floor() as i32).max(shallowest);
    let centre = |h: &Hole| [h.distance * h.angle.cos(), h.distance * h.angle.sin()];
    let cell_of = |p: [f64; 2], level: i32| {
        let width = 2f64.powi(level + 2);
        // Saturating casts: in range by DEEPEST_LEVEL_BELOW_DISC; saturated, still correct.
        ((p[0] / width).floor() as i64, (p[1] / width).floor() as i64)
    };
    let mut grid: HashMap<(i32, i64, i64), Vec<usize>> = HashMap::new();
    let mut levels: Vec<i32> = Vec::new();
    for (i, hole) in holes.iter().enumerate() {
        if i % HOLES_PER_POLL == 0 && cancel.load(Ordering::Relaxed) {
            return Err(Error::Interrupted);
        }
        let level = level_of(hole.radius);
        let (cx, cy) = cell_of(centre(hole), level);
        grid.entry((level, cx, cy)).or_default().push(i);
        levels.push(level);
    }
    let mut used: Vec<i32> = levels.clone();
    used.sort_unstable();
    used.dedup();
    let gap = |a: &Hole, b: &Hole| {
        let (p, q) = (centre(a), centre(b));
        (p[0] - q[0]).hypot(p[1] - q[1]) - a.radius - b.radius
    };
    // Of all overlapping pairs, the one the pairwise loop named first: the smallest later
    // hole, then the smallest earlier one.
    let mut first: Option<Overlap> = None;
    let mut compared = 0;
    for (i, hole) in holes.iter().enumerate() {
        if i % HOLES_PER_POLL == 0 && cancel.load(Ordering::Relaxed) {
            return Err(Error::Interrupted);
        }
        let p = centre(hole);
        let own = levels[i];
        for &level in used.iter().filter(|&&l| l >= own) {
            let (cx, cy) = cell_of(p, level);
            for dx in -1..=1i64 {
                for dy in -1..=1i64 {
                    let key = (level, cx.saturating_add(dx), cy.saturating_add(dy));
                    for &j in grid.get(&key).map_or(&[][..], Vec::as_slice) {
                        // A pair of one level is met from both holes: counted once.
                        if j == i || (levels[j] == own && j < i) {
                            continue;
                        }
                        compared += 1;
                        let g = gap(hole, &holes[j]);
                        if g < 0.0 {
                            let pair = Overlap {
                                later: i.max(j),
                                earlier: i.min(j),
                                gap: g,
                            };
                            let key = |o: &Overlap| (o.later, o.earlier);
                            if first.is_none_or(|f| key(&pair) < key(&f)) {
                                first = Some(pair);
                            }
                        }
                    }
                }
            }
        }
    }
    Ok((first, compared))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hole(radius: f64, distance: f64, angle: f64) -> Hole {
        Hole {
            radius,
            distance,
            angle,
            fill_density: 0.0,
        }
    }

    /// The pairwise loop the grid replaces: the reference.
    fn pairwise(holes: &[Hole]) -> Option<(usize, usize)> {
        let centre = |h: &Hole| [h.distance * h.angle.cos(), h.distance * h.angle.sin()];
        (0..holes.len()).find_map(|h| {
            (0..h).find_map(|e| {
                let (p, q) = (centre(&holes[h]), centre(&holes[e]));
                let gap = (p[0] - q[0]).hypot(p[1] - q[1]) - holes[h].radius - holes[e].radius;
                (gap < 0.0).then_some((h, e))
            })
        })
    }

    fn found(holes: &[Hole]) -> Option<(usize, usize)> {
        first_overlap(holes, 1.0, &AtomicBool::new(false))
            .unwrap()
            .map(|o| (o.later, o.earlier))
    }

    #[test]
    fn the_grid_names_the_pair_the_pairwise_loop_named() {
        // Radii over five octaves, a big hole among small ones, holes on one radial line (one
        // x for all, which defeats a sweep along x), overlapping and not.
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut uniform = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for case in 0..200 {
            let count = 2 + case % 40;
            let holes: Vec<Hole> = (0..count)
                .map(|_| {
                    let radius = 0.002 * 2f64.powf(5.0 * uniform());
                    let angle = if case % 3 == 0 { 0.5 } else { 6.3 * uniform() };
                    hole(radius, 0.1 + 0.8 * uniform(), angle)
                })
                .collect();
            assert_eq!(found(&holes), pairwise(&holes), "case {case}: {holes:?}");
        }
        let big_among_small = vec![
            hole(0.001, 0.5, 0.0),
            hole(0.3, 0.5, 0.01),
            hole(0.001, 0.9, 3.0),
        ];
        assert_eq!(found(&big_among_small), Some((1, 0)));
        assert_eq!(
            found(&[hole(0.01, 0.5, 0.0), hole(0.01, 0.5, 0.0)]),
            Some((1, 0))
        );
        assert_eq!(
            found(&[hole(1e-300, 0.5, 0.0), hole(1e-300, 0.5, 1e-299)]),
            None
        );
        assert_eq!(
            found(&[hole(1e-300, 0.5, 0.0), hole(1e-300, 0.5, 0.0)]),
            Some((1, 0))
        );
    }

    #[test]
    fn a_set_cancel_flag_stops_the_check() {
        let holes: Vec<Hole> = (0..1000)
            .map(|i| hole(1e-4, 0.5, i as f64 * 1e-3))
            .collect();
        let cancel = AtomicBool::new(true);
        assert_eq!(first_overlap(&holes, 1.0, &cancel), Err(Error::Interrupted));
    }

    #[test]
    fn the_work_grows_linearly_with_the_holes() {
        // 50 000 holes on one radial line (all at x = 0, which defeats a sweep along x), and
        // as many spread over the disc with a big one among them: the pairwise loop compared
        // 1.25e9 pairs.
        let in_a_row: Vec<Hole> = (0..50_000)
            .map(|i| hole(4e-6, 0.1 + 1e-5 * i as f64, std::f64::consts::FRAC_PI_2))
            .collect();
        let mut spread: Vec<Hole> = (0..50_000)
            .map(|i| {
                hole(
                    1e-4,
                    0.2 + 3e-3 * (i / 250) as f64,
                    (i % 250) as f64 * 0.025,
                )
            })
            .collect();
        spread.push(hole(0.05, 0.9, 0.0));
        for holes in [in_a_row, spread] {
            let (first, compared) = search(&holes, 1.0, &AtomicBool::new(false)).unwrap();
            assert_eq!(first, None);
            assert!(compared < 20 * holes.len(), "{compared} pairs compared");
        }
    }
}
