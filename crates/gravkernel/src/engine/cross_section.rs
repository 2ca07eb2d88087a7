//! The bars' cross-section in the quadrature part of the error bar (docs/design.md, "Error
//! model"): measured directly, one Gauss point finer, on a cheap carrier rule.
//!
//! Away from contact a bar's error is its cross-section's (the points model against the
//! exact prism), and that is where the embedded rules misjudge it. Harmonic n of a bar
//! element's field is, to leading multipole order, a polynomial of degree n in the element's
//! transverse offset, which a rule of p Gauss points integrates exactly below degree 2p. So
//! the embedded levels (3, 2 and 1 points by default) do not converge at a steady rate: at
//! n = 4 and 5 the two-point rule misses the leading polynomial's y^4 term, which the full rule
//! integrates exactly, while the one-point level's change is of the same leading term; from
//! n = 6 on the binomial weights of (x + iy)^n fall from one moment to the next. The rate the
//! levels show was 5 to 140 times slower than the full rule's for bars 0.1 to 5 m from the
//! detector at n >= 4 (the median over five seeds of the contract's setups), and the bar as
//! many times too wide.
//!
//! The cross-section's own error is measured instead: the change X of Gamma when every
//! cross-section axis of the bars gets one Gauss point more, on a carrier rule (the bars'
//! length as one cell of [`CARRIER_BAR_ORDER`] points, the detector's length as
//! [`CARRIER_DETECTOR_CELLS`] cells of its order, the bodies at one point, whose terms cancel
//! in every difference, and as few of the resolution's angles as keep the harmonics asked for
//! within a quarter of them): four sweeps at a few per cent of the full one's cost. The
//! carrier stands in for the full rule where the cross-section's step that the first embedded
//! rule takes, measured on the carrier, is the first embedded change: where the part r of that
//! change it leaves unexplained is at most [`CROSS_SECTION_MATCH`] (the other axes are
//! converged), and where the carrier itself carries the bars' field (a fourth sweep, the
//! carrier with its bars' length and the detector's length refined, moves Gamma by at most
//! [`CARRIER_RESOLVED`] of it), the quadrature part is at most SAFETY X plus r times the
//! embedded rules' estimate. Elsewhere the embedded estimate stands: near contact, where the
//! carrier's coarse length rules miss the field (there r alone once fell under a tenth by
//! coincidence while the carrier's X was an eighth of the full rule's, a bar at 0.91 of the
//! error), where bodies or the detector's cross-section make the first change, and where a
//! cross-section axis of the bars has one point (the first embedded rule keeps that axis, so
//! the check could not see it, while its own error reaches X only through a step of one to
//! two points, which misses the same terms: a bar at 0.63 of the error at n = 8).

use super::error_bar::{lower, QUADRATURE_SAFETY};
use super::grid::SweepGrid;
use super::sweep::Engine;
use crate::detector::modes::Mode;
use crate::error::Result;
use crate::numerics::quadrature::AxisRule;
use crate::numerics::resolution::{BarModel, BodyRule, Resolution};
use num_complex::Complex64;
use std::sync::atomic::AtomicBool;

/// Gauss points of the carrier's single cell along the bars' length: harmonic n of a bar
/// element at most a few bar lengths away varies along the bar as a polynomial of low degree,
/// which four points carry (the check against the first embedded change says where not).
pub const CARRIER_BAR_ORDER: usize = 4;

/// Cells of the carrier along the detector's length, each of the resolution's order: the
/// first bending mode and the field of a rotor a few centimetres away or more (one cell
/// missed the field of bars a few tenths of a metre away).
pub const CARRIER_DETECTOR_CELLS: usize = 2;

/// Largest part of the first embedded change the cross-section may leave unexplained for its
/// direct measurement to be used: a tenth, as [`super::error_bar::ASYMPTOTIC`].
pub const CROSS_SECTION_MATCH: f64 = 0.1;

/// Largest change of the carrier's Gamma, relative to it, when its bars' length gets two
/// Gauss points more and the detector's length twice the cells: where the carrier moves more,
/// its coarse length rules do not carry the bars' field (near contact) and its X does not
/// stand for the full rule's.
pub const CARRIER_RESOLVED: f64 = 0.01;

/// The cross-section's check at one entry (configuration, harmonic, distance).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct CrossSection {
    /// |Gamma(cross-section one point finer) - Gamma| on the carrier, kg/m^2.
    pub direct: f64,
    /// |delta_1 - delta_x| / |delta_1|: delta_1 the first embedded rule's change of Gamma,
    /// delta_x the carrier's when only the bars' cross-section takes the same step (infinite
    /// where delta_1 is zero).
    pub unexplained: f64,
    /// |Gamma(carrier with finer lengths) - Gamma(carrier)| / |Gamma(carrier)| (infinite where
    /// the carrier's Gamma is zero).
    pub carrier_change: f64,
}

impl CrossSection {
    /// The quadrature part of the bar from the embedded rules' estimate `embedded`: at most
    /// SAFETY X + r `embedded` where the cross-section explains the first embedded change and
    /// the carrier is resolved.
    pub fn bound(&self, embedded: f64) -> f64 {
        if self.unexplained <= CROSS_SECTION_MATCH && self.carrier_change <= CARRIER_RESOLVED {
            embedded.min(QUADRATURE_SAFETY * self.direct + self.unexplained * embedded)
        } else {
            embedded
        }
    }
}

/// The carrier rules of `res` for harmonics up to `max_n`: the bars' cross-section as the
/// first embedded rule takes it, as `res` has it, and one Gauss point finer per cell; then the
/// carrier with its lengths refined (the bars' two Gauss points more, the detector's twice the
/// cells). `None` where there is nothing to measure or the check cannot see it: bars that are
/// not point masses (the prism and the rod are exact across), a cross-section axis of one
/// point (the first embedded rule keeps it), or a finer rule past the resolution's limits.
pub(super) fn carrier_rules(res: &Resolution, max_n: usize) -> Option<[Resolution; 4]> {
    let (width, height) = (res.bar.width, res.bar.height);
    if res.bar_model != BarModel::Points || lower(width) == width || lower(height) == height {
        return None;
    }
    let mut carrier = *res;
    if res.bar.length.points() > CARRIER_BAR_ORDER {
        carrier.bar.length = AxisRule::new(1, CARRIER_BAR_ORDER);
    }
    if res.detector.length.cells > CARRIER_DETECTOR_CELLS {
        carrier.detector.length = AxisRule::new(CARRIER_DETECTOR_CELLS, res.detector.length.order);
    }
    // As few angles as keep every harmonic asked for at most half the carrier's Nyquist
    // harmonic (a quarter of its angles): the check against the first embedded change (at
    // the full angles) sees what aliasing adds.
    while carrier.angles.is_multiple_of(4) && 8 * max_n <= carrier.angles {
        carrier.angles /= 2;
    }
    carrier.body = BodyRule {
        radial: AxisRule::new(1, 1),
        azimuthal: 1,
        height: AxisRule::new(1, 1),
    };
    let finer = |r: AxisRule| AxisRule::new(r.cells, r.order + 1);
    let (mut coarse, mut fine) = (carrier, carrier);
    coarse.bar.width = lower(width);
    coarse.bar.height = lower(height);
    fine.bar.width = finer(width);
    fine.bar.height = finer(height);
    fine.validate().ok()?;
    let mut lengths = carrier;
    lengths.bar.length = AxisRule::new(carrier.bar.length.cells, carrier.bar.length.order + 2);
    lengths.detector.length = AxisRule::new(
        2 * carrier.detector.length.cells,
        carrier.detector.length.order,
    );
    lengths.validate().ok()?;
    Some([coarse, carrier, fine, lengths])
}

impl Engine {
    /// The cross-section's check at every entry of `grid`, row-major as the responses, from
    /// Gamma of the full rule `full` and of the first embedded rule `level1` on `grid`;
    /// `None` where [`carrier_rules`] has nothing to measure.
    ///
    /// # Errors
    /// Those of the carrier sweeps, and [`crate::Error::Interrupted`] when `cancel` is set.
    pub(super) fn cross_section(
        &self,
        grid: &SweepGrid,
        full: &[Complex64],
        level1: &[Complex64],
        mode: &Mode,
        cancel: &AtomicBool,
    ) -> Result<Option<Vec<CrossSection>>> {
        let max_n = grid.harmonics.iter().copied().max().unwrap_or(0);
        let Some([coarse, carrier, fine, lengths]) = carrier_rules(&self.resolution, max_n) else {
            return Ok(None);
        };
        let at_coarse = self.embedded_gamma(grid, &coarse, mode, cancel)?;
        let at_carrier = self.embedded_gamma(grid, &carrier, mode, cancel)?;
        let at_fine = self.embedded_gamma(grid, &fine, mode, cancel)?;
        let at_lengths = self.embedded_gamma(grid, &lengths, mode, cancel)?;
        Ok(Some(
            (0..full.len())
                .map(|e| {
                    let first = level1[e] - full[e];
                    let step = at_coarse[e] - at_carrier[e];
                    CrossSection {
                        direct: (at_fine[e] - at_carrier[e]).norm(),
                        unexplained: if first.norm() > 0.0 {
                            (first - step).norm() / first.norm()
                        } else {
                            f64::INFINITY
                        },
                        carrier_change: if at_carrier[e].norm() > 0.0 {
                            (at_lengths[e] - at_carrier[e]).norm() / at_carrier[e].norm()
                        } else {
                            f64::INFINITY
                        },
                    }
                })
                .collect(),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_direct_measurement_replaces_the_embedded_estimate_where_it_explains_the_change() {
        let explained = CrossSection {
            direct: 1e-9,
            unexplained: 0.01,
            carrier_change: 1e-4,
        };
        // The cross-section explains the change: SAFETY X plus the unexplained share.
        let want = QUADRATURE_SAFETY * 1e-9 + 0.01 * 1e-6;
        assert!((explained.bound(1e-6) - want).abs() < 1e-22);
        // Never above the embedded estimate.
        assert_eq!(explained.bound(1e-9), 1e-9);
        // Not explained (or no first change at all), or a carrier that its own refinement
        // moves (near contact): the embedded estimate.
        for (unexplained, carrier_change) in [
            (0.5, 1e-4),
            (f64::INFINITY, 1e-4),
            (0.01, 0.02),
            (0.01, f64::INFINITY),
        ] {
            let check = CrossSection {
                direct: 0.0,
                unexplained,
                carrier_change,
            };
            assert_eq!(check.bound(1e-6), 1e-6);
        }
    }

    #[test]
    fn the_carrier_is_cheap_and_steps_only_the_bars_cross_section() {
        let res = Resolution::converged();
        let [coarse, carrier, fine, lengths] = carrier_rules(&res, 8).unwrap();
        assert_eq!(carrier.bar.length, AxisRule::new(1, CARRIER_BAR_ORDER));
        assert_eq!(
            carrier.detector.length,
            AxisRule::new(CARRIER_DETECTOR_CELLS, res.detector.length.order)
        );
        assert_eq!(
            (carrier.bar.width, carrier.bar.height),
            (res.bar.width, res.bar.height)
        );
        assert_eq!(coarse.bar.width, lower(res.bar.width));
        assert_eq!(fine.bar.height.order, res.bar.height.order + 1);
        for r in [coarse, fine] {
            assert_eq!(
                (r.bar.length, r.detector, r.angles),
                (carrier.bar.length, carrier.detector, carrier.angles)
            );
        }
        // The resolution check refines the carrier's lengths only.
        assert_eq!(lengths.bar.length, AxisRule::new(1, CARRIER_BAR_ORDER + 2));
        assert_eq!(
            lengths.detector.length,
            AxisRule::new(2 * CARRIER_DETECTOR_CELLS, res.detector.length.order)
        );
        assert_eq!(
            (lengths.bar.width, lengths.bar.height, lengths.angles),
            (carrier.bar.width, carrier.bar.height, carrier.angles)
        );
        // The carrier's four sweeps cost a few per cent of the full rule's: as few angles as
        // keep the harmonics within a quarter of them (32 of 64 for n <= 8, 16 for n <= 4,
        // all 64 beyond n = 8).
        assert_eq!(carrier.angles, res.angles / 2);
        let angles = |n: usize| carrier_rules(&res, n).unwrap()[1].angles;
        assert_eq!([angles(4), angles(9), angles(17)], [16, 64, 64]);
        let pairs = |r: &Resolution| (r.bar.points() * r.detector_nodes() * r.angles) as f64;
        let cost: f64 = [coarse, carrier, fine, lengths]
            .iter()
            .map(pairs)
            .sum::<f64>()
            / pairs(&res);
        assert!(cost < 0.03, "{cost}");
        // Nothing to measure, or nothing the check can see: exact bars, or a cross-section
        // axis of one point (the first embedded rule keeps it).
        let mut prism = res;
        prism.bar_model = BarModel::Prism;
        assert!(carrier_rules(&prism, 8).is_none());
        for one_point in [(true, true), (true, false), (false, true)] {
            let mut thin = res;
            if one_point.0 {
                thin.bar.width = AxisRule::new(1, 1);
            }
            if one_point.1 {
                thin.bar.height = AxisRule::new(1, 1);
            }
            assert!(carrier_rules(&thin, 8).is_none(), "{one_point:?}");
        }
    }
}
