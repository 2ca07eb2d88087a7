//! The numerical error bar of a sweep's Gamma (docs/design.md, "Error model").
//!
//! Three parts, each a bound on the error of the coefficient c_n of one configuration, added
//! in absolute value (their sources are independent, and so are the rotors' contributions):
//!
//! - round-off: the kernel's bound on one angular sample ([`Engine::sample_roundoff`]),
//!   carried through the angle DFT, plus the DFT's own rounding; it grows without bound in
//!   the far field, where the n = 2 force falls as d0^-6 while the summed terms fall as d0^-2;
//! - angular aliasing: harmonic n of N samples also holds harmonics N - n and N + n,
//!   extrapolated from the resolved tail of their parity, geometrically or, where its decay
//!   slows (near contact), algebraically (`aliasing_tail.rs`);
//! - bar, body and detector quadrature: two embedded lower-order rules (one step coarser on
//!   every spatial axis, then one more) estimate the full rule's error by Richardson's
//!   argument; the bars' cross-section, which those rules misjudge away from contact, is
//!   measured directly one Gauss point finer on a cheap carrier rule where it explains the
//!   first embedded change (`cross_section.rs`). Where a turning point body passes the
//!   detector nearer than half the detector's node spacing, no rule resolves it and there is
//!   no bound: the bar is infinite.

use super::aliasing_tail::aliasing;
use super::configuration::Direction;
use super::grid::{ResponseGrid, SweepGrid};
use super::quadrature_indicator::{dip_guard, neighbourhood, order_drop_rate, quadrature_estimate};
use super::sweep::{Engine, Sweep};
use crate::detector::modes::Mode;
use crate::error::Result;
use crate::geometry::BodyShape;
use crate::numerics::quadrature::AxisRule;
use crate::numerics::resolution::{DetectorModel, Resolution};
use crate::setup::Setup;
use std::ops::ControlFlow;
use std::sync::atomic::AtomicBool;

/// Coverage factor of the statistical round-off bound: the sample errors are sums of many
/// independent roundings, so their DFT is close to Gaussian and 3 sigma covers 99.7 %.
pub const ROUNDOFF_COVERAGE: f64 = 3.0;

/// Safety factor of the Richardson estimate of the quadrature error: the embedded rules halve
/// cells on some axes and drop an order on others, so their convergence rate is estimated.
pub const QUADRATURE_SAFETY: f64 = 3.0;

/// Relative change between the full and the first embedded rule above which the rules are
/// taken as far from their asymptotic convergence (no Richardson reduction).
pub const ASYMPTOTIC: f64 = 1e-1;

/// Largest convergence factor per level the Richardson estimate believes: 2^(2p) of a
/// composite Gauss rule of order 6, the default's, per halving of its cells. An axis of one
/// cell that drops a Gauss point per level is held to the rate its gap allows
/// (`order_drop_rate`). A single cap of 64 made the bar of a converged far-field result up to
/// 64 times the error.
pub const MAX_RATE: f64 = 4096.0;

/// Largest convergence factor per level believed of an axis of one cell that drops a Gauss
/// point per level, unless its gap allows more (`order_drop_rate`): 2^(2p) of order 3, the
/// default's cross-sections.
pub const ORDER_DROP_RATE: f64 = 64.0;

/// Smallest convergence factor per halving of a far-off rule taken as converging: a midpoint
/// rule's 4 and a margin.
pub const MIN_RATE: f64 = 10.0;

/// A one-point axis has no coarser rule: its error is estimated at the first embedded level
/// from the same axis with two points, whose error is a quarter of one point's, so
/// E(1 point) = 4/3 |Gamma(2 points) - Gamma(1 point)|.
pub const MIDPOINT_FACTOR: f64 = 4.0 / 3.0;

/// Safety factor of the geometric extrapolation of the harmonic tail.
pub const ALIASING_SAFETY: f64 = 2.0;

/// A point body passing the detector closer than this fraction of the detector's node spacing
/// is not resolved by any of the rules: Gamma has no error bar there (infinite).
pub const UNRESOLVED_CLEARANCE: f64 = 0.5;

/// The error bar of a sweep's responses, each field row-major over (configuration, harmonic,
/// distance) as [`ResponseGrid::responses`].
#[derive(Debug, Clone, PartialEq)]
pub struct ErrorBar {
    /// The whole bar, kg/m^2 (`inf` where [`ErrorBar::unresolved`]: no bound).
    pub error: Vec<f64>,
    /// Its round-off part alone, kg/m^2.
    pub roundoff: Vec<f64>,
    /// The harmonic content the bar is judged against, kg/m^2: 2 / (G m*) times the sum over
    /// the turning rotors of their largest harmonic n >= 1.
    pub content: Vec<f64>,
    /// Where a turning point body passes nearer than [`UNRESOLVED_CLEARANCE`] of the node
    /// spacing.
    pub unresolved: Vec<bool>,
    /// The clearance of the closest turning point body, m (`inf` where none turns).
    pub clearance: Vec<f64>,
    /// The detector's largest node spacing, m.
    pub spacing: f64,
}

/// One step down of an axis rule: half the cells (the error of a composite Gauss rule of
/// order p then grows by a steady 2^(2p)), or one Gauss point less in a single cell.
pub(super) fn lower(rule: AxisRule) -> AxisRule {
    if rule.cells >= 2 {
        AxisRule {
            cells: rule.cells / 2,
            order: rule.order,
        }
    } else {
        AxisRule {
            cells: 1,
            order: rule.order.saturating_sub(1).max(1),
        }
    }
}

/// `res` one step coarser on every spatial axis (bars, bodies, detector), with the same
/// angles: the embedded rule of the quadrature indicator.
pub fn spatially_coarsened(res: &Resolution) -> Resolution {
    let mut out = *res;
    for rule in [
        &mut out.bar.length,
        &mut out.bar.width,
        &mut out.bar.height,
        &mut out.detector.length,
        &mut out.detector.width,
        &mut out.detector.height,
        &mut out.body.radial,
        &mut out.body.height,
    ] {
        *rule = lower(*rule);
    }
    out.body.azimuthal = (out.body.azimuthal / 2).max(1);
    out
}

/// Picks one spatial axis rule out of a resolution.
type AxisOf = fn(&mut Resolution) -> &mut AxisRule;

/// Spatial axes of one point (one cell of order 1), which no embedded rule coarsens: for
/// each, the first embedded level with that axis at two cells of one point.
fn single_point_variants(res: &Resolution, coarse: &Resolution) -> Vec<Resolution> {
    let two = AxisRule { cells: 2, order: 1 };
    let mut out = Vec::new();
    let volume = res.model == DetectorModel::Volume;
    let axes: [(AxisRule, AxisOf, bool); 6] = [
        (res.bar.length, |r| &mut r.bar.length, true),
        (res.bar.width, |r| &mut r.bar.width, true),
        (res.bar.height, |r| &mut r.bar.height, true),
        (res.detector.length, |r| &mut r.detector.length, true),
        (res.detector.width, |r| &mut r.detector.width, volume),
        (res.detector.height, |r| &mut r.detector.height, volume),
    ];
    for (rule, field, applies) in axes {
        if applies && rule.points() == 1 {
            let mut variant = *coarse;
            *field(&mut variant) = two;
            out.push(variant);
        }
    }
    out
}

impl Engine {
    /// The error bar of `responses`, the responses of `sweep` on `grid` with `mode` (its
    /// round-off part from [`Engine::sample_roundoff`] over the grid's distances). With `quadrature`
    /// the embedded-rule indicator is included (two coarser sweeps and, for bars of point
    /// masses, four carrier sweeps of their cross-section: together about a tenth of the
    /// default sweep's cost, a fifth of the line model's); without it, only round-off and aliasing (for a caller that refines every axis
    /// itself).
    ///
    /// # Errors
    /// Those of the embedded sweeps, and [`crate::Error::Interrupted`] when `cancel` is set.
    pub fn error_bar(
        &self,
        grid: &SweepGrid,
        sweep: &Sweep,
        responses: &ResponseGrid,
        mode: &Mode,
        quadrature: bool,
        cancel: &AtomicBool,
    ) -> Result<ErrorBar> {
        let [nc, nh, nd] = responses.shape;
        let roundoff = self.sample_roundoff(&grid.distances, cancel)?;
        let scale = gamma_per_coefficient(self, mode);
        let rotors = self.setup.rotor_count();
        let angles = self.resolution.angles;
        let computed = self.computed_angle_counts();
        let turning: Vec<Vec<f64>> = grid
            .configurations
            .iter()
            .map(|c| {
                c.directions()
                    .iter()
                    .map(|d| if *d == Direction::Off { 0.0 } else { 1.0 })
                    .collect()
            })
            .collect();
        // A rotor computed over half a turn repeats its samples exactly, so its odd harmonics
        // are exact zeros of the DFT: it adds nothing to an odd harmonic's bar (design.md,
        // "Half-turn symmetry").
        let odd_free: Vec<bool> = computed.iter().map(|&m| 2 * m == angles).collect();
        // Per (distance, rotor, harmonic): round-off and aliasing; per (distance, rotor): the
        // largest harmonic n >= 1.
        let mut per_round = vec![0.0; nd * rotors * nh];
        let mut per_alias = vec![0.0; nd * rotors * nh];
        let mut largest = vec![0.0; nd * rotors];
        for i in 0..nd {
            for k in 0..rotors {
                let mags: Vec<f64> = sweep.coefficients()[i][k]
                    .iter()
                    .map(|c| c.norm())
                    .collect();
                let size: f64 = mags.iter().sum();
                let fft = f64::EPSILON * (angles as f64).log2().max(1.0) * 2.0 * size;
                let round = ROUNDOFF_COVERAGE * roundoff[i][k] / (computed[k] as f64).sqrt() + fft;
                largest[i * rotors + k] = mags.iter().skip(1).fold(0.0f64, |a, &b| a.max(b));
                for (j, &n) in grid.harmonics.iter().enumerate() {
                    if odd_free[k] && n % 2 == 1 {
                        continue;
                    }
                    per_round[(i * rotors + k) * nh + j] = round;
                    per_alias[(i * rotors + k) * nh + j] = aliasing(&mags, n, angles);
                }
            }
        }
        let at = |c: usize, j: usize, i: usize| (c * nh + j) * nd + i;
        let size = nc * nh * nd;
        let (mut round, mut error, mut content) =
            (vec![0.0; size], vec![0.0; size], vec![0.0; size]);
        for (c, t) in turning.iter().enumerate() {
            for j in 0..nh {
                for i in 0..nd {
                    let (mut r, mut a, mut top) = (0.0, 0.0, 0.0);
                    for k in 0..rotors {
                        r += per_round[(i * rotors + k) * nh + j] * t[k];
                        a += per_alias[(i * rotors + k) * nh + j] * t[k];
                        top += largest[i * rotors + k] * t[k];
                    }
                    round[at(c, j, i)] = scale * r;
                    error[at(c, j, i)] = scale * r + scale * a;
                    content[at(c, j, i)] = 2.0 * scale * top;
                }
            }
        }
        if quadrature {
            // The embedded rules run on the neighbours n - 2, n + 2 of every harmonic as well:
            // one harmonic's difference can cancel by accident, while the quadrature error
            // varies smoothly over the harmonics of one parity (a half-turn-symmetric rotor's
            // odd ones stay exactly zero).
            let wide = SweepGrid {
                harmonics: neighbourhood(&grid.harmonics, super::sweep::max_harmonic(angles)),
                ..grid.clone()
            };
            let full: Vec<_> = wide
                .responses(sweep, mode)?
                .responses
                .iter()
                .map(|r| r.gamma)
                .collect();
            let coarse = spatially_coarsened(&self.resolution);
            let level1 = self.embedded_gamma(&wide, &coarse, mode, cancel)?;
            let level2 = self.embedded_gamma(&wide, &spatially_coarsened(&coarse), mode, cancel)?;
            let nw = wide.harmonics.len();
            let caps: Vec<f64> = turning
                .iter()
                .flat_map(|t| {
                    let on: Vec<bool> = t.iter().map(|&t| t > 0.0).collect();
                    grid.distances
                        .iter()
                        .map(move |&d0| order_drop_rate(&self.setup, &self.resolution, &on, d0))
                })
                .collect();
            let mut estimate: Vec<f64> = full
                .iter()
                .zip(level1.iter().zip(&level2))
                .enumerate()
                .map(|(at_wide, (g, (c1, c2)))| {
                    let (c, i) = (at_wide / (nw * nd), at_wide % nd);
                    quadrature_estimate(
                        g.norm(),
                        (c1 - g).norm(),
                        (c2 - c1).norm(),
                        caps[c * nd + i],
                    )
                })
                .collect();
            for variant in single_point_variants(&self.resolution, &coarse) {
                let two = self.embedded_gamma(&wide, &variant, mode, cancel)?;
                for (e, (t, c1)) in estimate.iter_mut().zip(two.iter().zip(&level1)) {
                    *e += QUADRATURE_SAFETY * MIDPOINT_FACTOR * (t - c1).norm();
                }
            }
            let of = |c: usize, i: usize, m: usize| {
                wide.harmonics
                    .iter()
                    .position(|&k| k == m)
                    .map(|w| estimate[(c * nw + w) * nd + i])
            };
            // Gamma of the full and the first embedded rule on the grid's own harmonics, for
            // the bars' cross-section measured directly (`cross_section.rs`).
            let on_grid = |values: &[num_complex::Complex64]| -> Vec<num_complex::Complex64> {
                (0..size)
                    .map(|e| {
                        let (c, j, i) = (e / (nh * nd), (e / nd) % nh, e % nd);
                        let w = wide.harmonics.iter().position(|&k| k == grid.harmonics[j]);
                        w.map_or(num_complex::Complex64::new(0.0, 0.0), |w| {
                            values[(c * nw + w) * nd + i]
                        })
                    })
                    .collect()
            };
            let cross =
                self.cross_section(grid, &on_grid(&full), &on_grid(&level1), mode, cancel)?;
            for c in 0..nc {
                for (j, &n) in grid.harmonics.iter().enumerate() {
                    for i in 0..nd {
                        let own = of(c, i, n).unwrap_or(0.0);
                        let below = n
                            .checked_sub(2)
                            .filter(|&m| m >= 1)
                            .and_then(|m| of(c, i, m));
                        let above = of(c, i, n + 2);
                        let embedded = own.max(dip_guard(below, above));
                        error[at(c, j, i)] += cross
                            .as_ref()
                            .map_or(embedded, |x| x[at(c, j, i)].bound(embedded));
                    }
                }
            }
        }
        let (unresolved, clearance, spacing) = unresolved(&self.setup, &self.resolution, grid);
        for (e, &u) in error.iter_mut().zip(&unresolved) {
            if u {
                *e = f64::INFINITY;
            }
        }
        Ok(ErrorBar {
            error,
            roundoff: round,
            content,
            unresolved,
            clearance,
            spacing,
        })
    }

    /// Gamma on `grid` at resolution `res` (an embedded rule), row-major as the responses.
    pub(super) fn embedded_gamma(
        &self,
        grid: &SweepGrid,
        res: &Resolution,
        mode: &Mode,
        cancel: &AtomicBool,
    ) -> Result<Vec<num_complex::Complex64>> {
        let engine =
            Engine::for_embedded_rule(self.setup.clone(), *res, mode, grid.distances.len())?;
        let sweep =
            engine.sweep_cancellable(&grid.distances, cancel, |_, _| ControlFlow::Continue(()))?;
        Ok(grid
            .responses(&sweep, mode)?
            .responses
            .iter()
            .map(|r| r.gamma)
            .collect())
    }
}

/// Where a turning point body passes the detector closer than [`UNRESOLVED_CLEARANCE`] of
/// its node spacing on `grid`, row-major (configuration, harmonic, distance); the clearance of
/// the closest turning point body (m, `inf` where none turns); the spacing (m).
///
/// The clearance is the gap between the body's swept volume and the detector's box over a
/// full turn ([`Setup::clearance`]). A bar or a cylinder, whose own quadrature spreads its
/// mass, is left to the embedded rules.
pub fn unresolved(
    setup: &Setup,
    resolution: &Resolution,
    grid: &SweepGrid,
) -> (Vec<bool>, Vec<f64>, f64) {
    let spacing = detector_spacing(setup, resolution);
    let bars = setup.bars.len();
    let points: Vec<bool> = (0..setup.rotor_count())
        .map(|k| k >= bars && matches!(setup.bodies[k - bars].shape, BodyShape::Points(_)))
        .collect();
    let size = grid.configurations.len() * grid.harmonics.len() * grid.distances.len();
    let (mut mask, mut nearest) = (Vec::with_capacity(size), Vec::with_capacity(size));
    for config in &grid.configurations {
        let gaps: Vec<f64> = grid
            .distances
            .iter()
            .map(|&d0| {
                config
                    .directions()
                    .iter()
                    .enumerate()
                    .filter(|(k, d)| points[*k] && **d != Direction::Off)
                    .map(|(k, _)| setup.clearance(k, d0))
                    .fold(f64::INFINITY, f64::min)
            })
            .collect();
        for _ in &grid.harmonics {
            mask.extend(gaps.iter().map(|g| *g < UNRESOLVED_CLEARANCE * spacing));
            nearest.extend_from_slice(&gaps);
        }
    }
    (mask, nearest, spacing)
}

/// The detector's largest node spacing, m: each axis's cell width over its Gauss order (its
/// length, and in the volume model its cross section).
fn detector_spacing(setup: &Setup, resolution: &Resolution) -> f64 {
    let beam = &setup.detector;
    let rule = &resolution.detector;
    let along = |size: f64, r: AxisRule| size / r.cells as f64 / r.order as f64;
    let mut spacing = along(beam.length, rule.length);
    if resolution.model == DetectorModel::Volume {
        spacing = spacing
            .max(along(beam.width, rule.width))
            .max(along(beam.height, rule.height));
    }
    spacing
}

/// 2 / (G m*): Gamma = 2 c_n / (G m*) with the modal mass the responses use (paper Eq. 2):
/// the beam's for the first bending mode, the projected mode's own for any other.
pub fn gamma_per_coefficient(engine: &Engine, mode: &Mode) -> f64 {
    let setup = engine.setup();
    let modal_mass = if mode.is_first_bending() {
        setup.detector.modal_mass()
    } else {
        mode.modal_mass(&setup.detector)
    };
    2.0 / (setup.gravitational_constant * modal_mass)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Engine, Mode, Resolution, Setup, SweepGrid};

    fn bar_of(setup: Setup, res: Resolution, d0: &[f64], quadrature: bool) -> (ErrorBar, Vec<f64>) {
        let mode = Mode::Bending(setup.detector.mode().unwrap());
        let names = crate::engine::all_names(setup.rotor_count()).unwrap();
        let grid = SweepGrid::new(&setup, &res, &names, &[2, 4], d0).unwrap();
        let engine = Engine::new(setup, res).unwrap();
        let never = AtomicBool::new(false);
        let sweep = engine.sweep(d0).unwrap();
        let responses = grid.responses(&sweep, &mode).unwrap();
        let bar = engine
            .error_bar(&grid, &sweep, &responses, &mode, quadrature, &never)
            .unwrap();
        let gamma = responses.responses.iter().map(|r| r.gamma.norm()).collect();
        (bar, gamma)
    }

    #[test]
    fn the_paper_setup_at_the_default_resolution_is_converged_within_its_bar() {
        let (bar, gamma) = bar_of(
            Setup::paper(),
            Resolution::converged(),
            &[0.3, 0.45, 0.6],
            true,
        );
        for (e, g) in bar.error.iter().zip(&gamma) {
            assert!(
                e.is_finite() && *e > 0.0 && e / g < 1e-3,
                "bar {e:e} of {g:e}"
            );
        }
        // Round-off is part of the bar, and far below it this close.
        for (r, e) in bar.roundoff.iter().zip(&bar.error) {
            assert!(*r > 0.0 && r <= e);
        }
        assert!(bar.unresolved.iter().all(|u| !u));
        assert!(bar.clearance.iter().all(|c| c.is_infinite()));
    }

    #[test]
    fn a_coarse_bar_covers_its_error_against_a_finer_run() {
        let mut coarse = Resolution::converged();
        coarse.bar.length = AxisRule { cells: 2, order: 2 };
        coarse.detector.length = AxisRule { cells: 2, order: 3 };
        let mut fine = coarse;
        fine.bar.length = AxisRule {
            cells: 16,
            order: 6,
        };
        fine.detector.length = AxisRule {
            cells: 32,
            order: 6,
        };
        let d0 = [0.3, 0.4, 0.5];
        let (bar, gamma) = bar_of(Setup::paper(), coarse, &d0, true);
        let (_, reference) = bar_of(Setup::paper(), fine, &d0, false);
        for ((e, g), r) in bar.error.iter().zip(&gamma).zip(&reference) {
            assert!(
                *e >= (g - r).abs(),
                "bar {e:e} below the error {:e}",
                (g - r).abs()
            );
        }
        // Without the embedded rules, only round-off and aliasing: much smaller here.
        let (plain, _) = bar_of(Setup::paper(), coarse, &d0, false);
        assert!(plain.error.iter().zip(&bar.error).all(|(p, q)| p < q));
    }

    #[test]
    fn the_embedded_rules_are_one_step_coarser_on_every_spatial_axis() {
        let res = Resolution::converged();
        let c = spatially_coarsened(&res);
        assert_eq!(c.bar.length.cells, res.bar.length.cells / 2);
        assert_eq!(c.bar.height.order, res.bar.height.order - 1);
        assert_eq!(c.body.azimuthal, res.body.azimuthal / 2);
        assert_eq!(c.angles, res.angles);
        assert_eq!(
            lower(AxisRule { cells: 1, order: 1 }),
            AxisRule { cells: 1, order: 1 }
        );
    }
}
