//! Whether any two holes of a disc overlap, in O(n) expected time on every input (issue 23,
//! item 2: the pairwise check took 19.7 s for 20 000 holes), and cancellable.
//!
//! A hierarchical grid: a hole of radius r in [2^L, 2^(L+1)) sits at level L, in the grid of
//! cells 2^(L+2) wide, which exceeds the distance of the centres of any two overlapping holes
//! of level L or below (their radii sum to less than 2^(L+2)). So a hole meets every hole of
//! its own level or above that it overlaps among the 3 x 3 cells around its own at that level;
//! each pair is found from its smaller hole.
//!
//! Holes that do not overlap have disjoint areas, so one cell holds at most 11 holes of its
//! level (discs of radius >= 2^L centred in a square of side 4 * 2^L lie in one of side
//! 6 * 2^L: 36 / pi < 12). A cell holding more proves an overlap, found among a few of its
//! holes; the search stops there, and at the first overlap it meets. Before it stops every
//! cell holds a bounded number of holes of its level, so the work per hole is bounded by the
//! number of levels in use, whatever the input (20 000 coincident holes compared 2e8 pairs
//! when the search went on to name the pair a pairwise loop names first).

use std::collections::HashMap;
use std::sync::atomic::{AtomicBool, Ordering};

use super::cylinder::Hole;
use crate::error::{Error, Result};

/// Holes handled between two looks at the cancel flag (well under a millisecond).
const HOLES_PER_POLL: usize = 256;

/// Levels this far below the disc's radius are merged into one, so that cell indices stay far
/// inside i64 (a hole 2^-60 of the disc's size is far below any rule's resolution anyway).
const DEEPEST_LEVEL_BELOW_DISC: i32 = 60;

/// Holes of a cell's own level that prove an overlap among them. The packing bound is 11;
/// 16 discs (area 16 pi > 50 of their radius squared, in 36) overlap by far more than any
/// rounding of the gaps, so the pairs among the first 16 of a crowded cell name one for sure.
const CROWDED: usize = 16;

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

/// An overlapping pair of `holes` (the first the grid meets, not necessarily the pairwise
/// loop's first), or `None` when no two overlap. The holes must have finite, positive radii
/// and finite centres inside a disc of radius `disc_radius` (checked before). Stops with
/// [`Error::Interrupted`] soon after `cancel` is set.
pub(super) fn first_overlap(
    holes: &[Hole],
    disc_radius: f64,
    cancel: &AtomicBool,
) -> Result<Option<Overlap>> {
    search(holes, disc_radius, cancel).map(|(found, _)| found)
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
    let pair = |i: usize, j: usize, gap: f64| Overlap {
        later: i.max(j),
        earlier: i.min(j),
        gap,
    };
    let mut compared = 0;
    // A crowded cell proves an overlap: name one found among its first CROWDED holes. The
    // merged deepest level is left out (its holes may be far smaller than its cells, so no
    // packing bound holds there); the search below finds its overlaps.
    let mut crowded: Vec<&Vec<usize>> = grid
        .iter()
        .filter(|((level, _, _), members)| *level > shallowest && members.len() >= CROWDED)
        .map(|(_, members)| members)
        .collect();
    // The HashMap's order is random: the lowest indices first, so the pair named is the same
    // on every run.
    crowded.sort_unstable_by_key(|members| members[0]);
    if let Some(members) = crowded.first() {
        let few = &members[..CROWDED];
        for (a, &i) in few.iter().enumerate() {
            for &j in &few[..a] {
                compared += 1;
                let g = gap(&holes[i], &holes[j]);
                if g < 0.0 {
                    return Ok((Some(pair(i, j, g)), compared));
                }
            }
        }
        // Only rounding past all belief gets here: the search below is still right.
    }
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
                        // A pair of one level is met from both holes: compared once.
                        if j == i || (levels[j] == own && j < i) {
                            continue;
                        }
                        compared += 1;
                        let g = gap(hole, &holes[j]);
                        if g < 0.0 {
                            // One pair is all the error needs, and going on to name the
                            // pairwise loop's first is what made crowded input quadratic.
                            return Ok((Some(pair(i, j, g)), compared));
                        }
                    }
                }
            }
        }
    }
    Ok((None, compared))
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

    /// Whether the pair named truly overlaps.
    fn overlaps(holes: &[Hole], (later, earlier): (usize, usize)) -> bool {
        let centre = |h: &Hole| [h.distance * h.angle.cos(), h.distance * h.angle.sin()];
        let (a, b) = (&holes[later], &holes[earlier]);
        let (p, q) = (centre(a), centre(b));
        later > earlier && (p[0] - q[0]).hypot(p[1] - q[1]) < a.radius + b.radius
    }

    #[test]
    fn the_grid_finds_an_overlap_exactly_when_the_pairwise_loop_does() {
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
            let (grid, reference) = (found(&holes), pairwise(&holes));
            assert_eq!(
                grid.is_some(),
                reference.is_some(),
                "case {case}: {holes:?}"
            );
            if let Some(named) = grid {
                assert!(
                    overlaps(&holes, named),
                    "case {case}: {named:?} of {holes:?}"
                );
            }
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
    fn crowded_holes_stop_the_search_at_once() {
        // 20 000 coincident holes all fall in one cell: the search that went on to name the
        // pairwise loop's first pair compared 2e8 pairs (9.3 s). The same at the merged
        // deepest level (no packing bound there), and coincident holes behind 20 000 small
        // ones spread over the disc, each of which meets the crowded cell's level.
        let coincident = vec![hole(1e-3, 0.5, 1.0); 20_000];
        let tiny = vec![hole(1e-300, 0.5, 1.0); 20_000];
        let mut behind: Vec<Hole> = (0..20_000)
            .map(|i| hole(1e-4, 0.2 + 3e-3 * (i / 200) as f64, (i % 200) as f64 * 0.03))
            .collect();
        behind.extend(vec![hole(0.02, 0.5, 1.0); 20_000]);
        for holes in [coincident, tiny, behind] {
            let (found, compared) = search(&holes, 1.0, &AtomicBool::new(false)).unwrap();
            let named = found.map(|o| (o.later, o.earlier)).unwrap();
            assert!(overlaps(&holes, named), "{named:?}");
            assert!(compared < 20 * holes.len(), "{compared} pairs compared");
        }
        let (_, compared) = search(
            &vec![hole(1e-3, 0.5, 1.0); 20_000],
            1.0,
            &AtomicBool::new(false),
        )
        .unwrap();
        assert!(compared <= CROWDED * CROWDED, "{compared} pairs compared");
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
