//! The checks a setup must pass: every field in range, no two rotors' swept volumes
//! overlapping, and at a distance d0 every rotor clear of the detector over a full turn.

use super::experiment::Setup;
use crate::error::{check_finite, check_positive, Error, Result};
use std::sync::atomic::AtomicBool;

impl Setup {
    /// Checks every field and that no two bars' swept volumes overlap.
    pub fn validate(&self) -> Result<()> {
        self.validate_cancellable(&AtomicBool::new(false))
    }

    /// As [`Setup::validate`], stopping with [`Error::Interrupted`] soon after `cancel` is set
    /// (checking a body of many holes takes a while).
    pub fn validate_cancellable(&self, cancel: &AtomicBool) -> Result<()> {
        self.detector.validate()?;
        check_positive(
            "gravitational_constant",
            self.gravitational_constant,
            "m^3 kg^-1 s^-2",
        )?;
        // A non-finite misalignment would turn every centre into NaN and slip past the overlap
        // and clearance checks (NaN comparisons are false).
        check_finite("misalignment_deg", self.misalignment, "deg")?;
        if let Some(yukawa) = self.yukawa {
            yukawa.validate()?;
        }
        if self.misalignment.abs() >= std::f64::consts::FRAC_PI_4 {
            return Err(Error::OutOfRange {
                field: "misalignment_deg".into(),
                value: self.misalignment.to_degrees(),
                allowed: "between -45 and 45 deg".into(),
            });
        }
        if self.rotor_count() == 0 {
            return Err(Error::OutOfRange {
                field: "bars".into(),
                value: 0.0,
                allowed: "at least one bar or body".into(),
            });
        }
        crate::limits::check_rotor_count(self.rotor_count())?;
        for (i, bar) in self.bars.iter().enumerate() {
            bar.validate(i)?;
        }
        for (i, body) in self.bodies.iter().enumerate() {
            body.validate_cancellable(i, cancel)?;
        }
        // Two rotors collide when their swept cylinders overlap in xy and in z.
        for i in 0..self.rotor_count() {
            for j in i + 1..self.rotor_count() {
                let (a, b) = (self.centre(i, 0.0), self.centre(j, 0.0));
                let (a_lo, a_hi) = self.z_extent(i);
                let (b_lo, b_hi) = self.z_extent(j);
                // Touching counts: two bodies of no height at the same place collide too.
                let z_overlap = a[2] + a_lo <= b[2] + b_hi && b[2] + b_lo <= a[2] + a_hi;
                let gap =
                    (a[0] - b[0]).hypot(a[1] - b[1]) - self.swept_radius(i) - self.swept_radius(j);
                if z_overlap && gap <= 0.0 {
                    return Err(Error::BodiesOverlap {
                        body: self.rotor_label(i),
                        other: self.rotor_label(j),
                        gap,
                    });
                }
            }
        }
        Ok(())
    }

    /// Vertical gap between rotor `index` and the detector (0 when their z ranges overlap), m.
    fn vertical_gap(&self, index: usize) -> f64 {
        let z = self.centre(index, 0.0)[2];
        let (lo, hi) = self.z_extent(index);
        let h = 0.5 * self.detector.height;
        ((z + lo) - h).max(-h - (z + hi)).max(0.0)
    }

    /// Smallest gap over a full turn between rotor `index`'s swept volume (a cylinder of the
    /// swept radius and its height) and the detector's box, at distance `d0`; negative
    /// when they overlap.
    pub fn clearance(&self, index: usize, d0: f64) -> f64 {
        let det = &self.detector;
        let [x, y, _] = self.centre(index, d0);
        let dx = (-x).max(x - det.length).max(0.0);
        let dy = (y.abs() - 0.5 * det.width).max(0.0);
        let planar = dx.hypot(dy) - self.swept_radius(index);
        let dz = self.vertical_gap(index);
        if dz > 0.0 {
            planar.max(0.0).hypot(dz)
        } else {
            planar
        }
    }

    /// Smallest d0 > 0 beyond which rotor `index` clears the detector (0 when it always does).
    pub fn min_distance(&self, index: usize) -> f64 {
        self.swept_chord(index)
            .map_or(0.0, |(y_at_zero, half_chord)| {
                (0.5 * self.detector.width + half_chord - y_at_zero).max(0.0)
            })
    }

    /// Largest d0 at which rotor `index`, offset along -y past the detector, clears it on the
    /// other side (0 when no d0 > 0 does).
    pub fn clear_below(&self, index: usize) -> f64 {
        self.swept_chord(index)
            .map_or(0.0, |(y_at_zero, half_chord)| {
                (-0.5 * self.detector.width - half_chord - y_at_zero).max(0.0)
            })
    }

    /// Where rotor `index`'s swept circle can meet the detector in plan: its centre's y at
    /// d0 = 0 (the offset from d0 does not depend on d0) and the circle's half chord over the
    /// detector's nearest point along x; `None` where the rotor passes above or below the
    /// detector, or beyond its ends.
    fn swept_chord(&self, index: usize) -> Option<(f64, f64)> {
        if self.vertical_gap(index) > 0.0 {
            return None;
        }
        let [x, y_at_zero, _] = self.centre(index, 0.0);
        let dx = (-x).max(x - self.detector.length).max(0.0);
        let r = self.swept_radius(index);
        (dx <= r).then(|| (y_at_zero, (r * r - dx * dx).sqrt()))
    }

    /// Checks that `d0` is finite and positive and that every bar clears the detector there.
    pub fn check_distance(&self, d0: f64) -> Result<()> {
        check_positive("d0", d0, "m")?;
        if d0 > crate::limits::MAX_D0 {
            return Err(Error::OutOfRange {
                field: "d0".into(),
                value: d0,
                allowed: format!("at most {:e} m", crate::limits::MAX_D0),
            });
        }
        for i in 0..self.rotor_count() {
            let clearance = self.clearance(i, d0);
            if clearance.is_nan() || clearance <= 0.0 {
                return Err(Error::Collision {
                    body: self.rotor_label(i),
                    other: "the detector".into(),
                    d0,
                    clearance,
                    min_d0: self.min_distance(i),
                    clear_below: self.clear_below(i),
                });
            }
        }
        Ok(())
    }
}
