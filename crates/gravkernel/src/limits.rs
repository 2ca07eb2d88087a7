//! Every cap on a count the caller controls, in one place, and the cost budget.
//!
//! Each cap is checked before anything of that size is allocated, and a request over a cap is
//! refused with [`Error::OutOfRange`] (a count) or [`Error::TooLarge`] (a product of counts),
//! naming the field. The caps are hard: they bound memory. The [`Budget`] bounds time instead,
//! and the caller may lift it (`force`).

use crate::error::{Error, Result};

/// Most rotors (bars + bodies) of one setup: 3^8 - 1 = 6560 configurations. Every
/// configuration is a superposition of per-rotor coefficients, so the cost of a sweep grows
/// only linearly with the rotors, but the number of configurations grows as 3^n.
pub const MAX_ROTORS: usize = 8;
/// Most distances d0 of one sweep.
pub const MAX_DISTANCES: usize = 10_000;
/// Most angle samples over one turn.
pub const MAX_ANGLES: usize = 65_536;
/// Most harmonics requested at once (each must also lie below the Nyquist harmonic
/// `angles / 2`, so this is only reached with repeats).
pub const MAX_HARMONICS: usize = MAX_ANGLES / 2;
/// Most responses of one grid: configurations x harmonics x distances (about 100 bytes each).
pub const MAX_GRID_RESPONSES: usize = 10_000_000;
/// Most point masses per body (a bar's rule, a cylinder's rule or a list of points).
pub const MAX_BODY_POINTS: usize = 5_000_000;
/// Fewest point masses of one hole of a cylinder, whatever the rule (one radial cell of at
/// least 4 Gauss points, at least 16 azimuthal steps, at least one height point).
pub const MIN_HOLE_POINTS: usize = 4 * 16;
/// Most holes of one cylinder: more could never fit in [`MAX_BODY_POINTS`] (each hole is at
/// least [`MIN_HOLE_POINTS`] point masses), and the bound keeps the holes' checks short.
pub const MAX_HOLES: usize = MAX_BODY_POINTS / MIN_HOLE_POINTS;
/// Most detector nodes.
pub const MAX_DETECTOR_NODES: usize = 5_000_000;
/// Most point-pair interactions per bar and distance (bar points x detector nodes x angle
/// samples, about an hour of work on a laptop): a hard cap, beyond what [`Budget`] lifts.
pub const MAX_INTERACTIONS_PER_DISTANCE: f64 = 1e13;
/// Largest distance d0, m. Far beyond any laboratory (and beyond where round-off leaves a
/// harmonic above noise, which the error bar reports), but far below where the squared
/// distances of the kernel would overflow (about 1e154 m).
pub const MAX_D0: f64 = 1e7;
/// Most Gauss-Legendre points per cell.
pub const MAX_ORDER: usize = 64;
/// Most cells along one axis of a rule.
pub const MAX_CELLS: usize = 100_000;
/// Most points per ring of a cylinder's rule.
pub const MAX_AZIMUTHAL: usize = 100_000;
/// Most samples of a sampled mode shape.
pub const MAX_MODE_SAMPLES: usize = 1_000_000;
/// Most points at which the field is evaluated in one call.
pub const MAX_FIELD_POINTS: usize = 1_000_000;
/// Most threads of one computation.
pub const MAX_THREADS: usize = 1024;
/// Most steps one jitter simulation may take (about a minute of computing).
pub const MAX_JITTER_STEPS: u64 = 2_000_000_000;
/// Most recorded samples of a jitter trace.
pub const MAX_TRACE_SAMPLES: u64 = 5_000_000;
/// Point-pair interactions one computation may cost unless the caller lifts the budget:
/// a few minutes on a laptop (the kernel does ~3e9 interactions per second on 2 cores).
pub const DEFAULT_INTERACTION_BUDGET: f64 = 1e12;

/// A time budget in point-pair interactions: work estimated above it is refused up front
/// (with [`Error::TooLarge`] naming the knobs), unless the budget is lifted.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Budget {
    /// Most interactions of one computation; infinite: no limit.
    pub max_interactions: f64,
}

impl Default for Budget {
    fn default() -> Self {
        Self {
            max_interactions: DEFAULT_INTERACTION_BUDGET,
        }
    }
}

impl Budget {
    /// No limit: the caller accepts any cost (the hard caps above still hold).
    pub const fn unlimited() -> Self {
        Self {
            max_interactions: f64::INFINITY,
        }
    }

    /// The default budget, or no limit when `force`.
    pub fn forced(force: bool) -> Self {
        if force {
            Self::unlimited()
        } else {
            Self::default()
        }
    }

    /// Refuses `interactions` over the budget; `breakdown` says what they are made of.
    pub fn check(&self, interactions: f64, breakdown: &str) -> Result<()> {
        if interactions > self.max_interactions {
            return Err(Error::TooLarge {
                what: "the computation".into(),
                estimate: format!("{interactions:.2e} point-pair interactions ({breakdown})"),
                limit: format!(
                    "{:.0e} (minutes of work); lower the resolution (detector, bar, angles) or \
                     the number of distances, or pass force to run it anyway",
                    self.max_interactions
                ),
            });
        }
        Ok(())
    }
}

/// Checks that a count lies in `lo..=hi` (an [`Error::OutOfRange`] naming `field` otherwise).
pub fn check_count(field: &str, value: usize, lo: usize, hi: usize) -> Result<()> {
    crate::error::check_count(field, value, lo, hi)
}

/// Refuses a body of `points` point masses (every one it creates: a cylinder's holes
/// included) over [`MAX_BODY_POINTS`]; `body` names it (`bodies[0]`).
pub fn check_body_points(body: &str, points: usize) -> Result<()> {
    if points > MAX_BODY_POINTS {
        return Err(Error::TooLarge {
            what: body.into(),
            estimate: format!("{points} point masses (holes included)"),
            limit: format!(
                "{MAX_BODY_POINTS} (a memory cap, which force does not lift); lower \
                 resolution.body or the number of holes"
            ),
        });
    }
    Ok(())
}

/// Refuses a body of `points` point masses whose interactions with `nodes` detector nodes at
/// `angles` angles, per distance, exceed [`MAX_INTERACTIONS_PER_DISTANCE`].
pub fn check_body_interactions(
    body: &str,
    points: usize,
    nodes: usize,
    angles: usize,
) -> Result<()> {
    let interactions = points as f64 * nodes as f64 * angles as f64;
    if interactions > MAX_INTERACTIONS_PER_DISTANCE {
        return Err(Error::TooLarge {
            what: body.into(),
            estimate: format!(
                "{interactions:.2e} interactions per distance ({points} point masses x {nodes} \
                 detector nodes x {angles} angles)"
            ),
            limit: format!(
                "{MAX_INTERACTIONS_PER_DISTANCE:.0e} (hours of work, which force does not lift)"
            ),
        });
    }
    Ok(())
}

/// Refuses a rotor count above [`MAX_ROTORS`], naming `bars`.
pub fn check_rotor_count(rotors: usize) -> Result<()> {
    if rotors > MAX_ROTORS {
        return Err(Error::OutOfRange {
            field: "bars".into(),
            value: rotors as f64,
            allowed: format!(
                "at most {MAX_ROTORS} rotors (bars + bodies): {} configurations",
                3usize.pow(MAX_ROTORS as u32) - 1
            ),
        });
    }
    Ok(())
}
