//! A validated experiment: detector, transmitter bars and G, with the clearance checks.

use crate::beam::FreeFreeBeam;
use crate::bodies::Bar;
use crate::error::{check_positive, Error, Result};

/// G from CODATA 2018, m^3 kg^-1 s^-2 (DESIGN.md §2.1).
pub const G_CODATA_2018: f64 = 6.67430e-11;

/// A whole setup. The distance d0 between the detector's axis and the rotation centres (along
/// y) is not part of it: it is what sweeps vary.
#[derive(Debug, Clone, PartialEq)]
pub struct Setup {
    /// The detector beam.
    pub detector: FreeFreeBeam,
    /// The transmitter bars, bar 1 first.
    pub bars: Vec<Bar>,
    /// Gravitational constant, m^3 kg^-1 s^-2.
    pub gravitational_constant: f64,
    /// Angle about z from the detector axis to the line through the rotation centres, rad,
    /// turning the transmitter (centres and angle reference) about (L_d/2, d0)
    /// (paper Sec. MU: "angular misalignment of 0.03 deg").
    pub misalignment: f64,
}

impl Setup {
    /// The paper's setup (Table S1 and Sec. 3): two tungsten bars 800 mm apart, symmetric
    /// about the middle of a 1 m titanium beam with Q = 44819 and f0 = 42.650759 Hz.
    pub fn paper() -> Self {
        // Rotation centres x0 = 800 mm apart, symmetric about the middle of the 1 m beam.
        let bar = |mass: f64, height: f64, x: f64| Bar {
            length: 0.49986,
            width: 10.06e-3,
            height,
            mass,
            x,
            z: 0.0,
            phase_offset: 0.0,
            eccentricity: [0.0, 0.0],
        };
        Setup {
            detector: FreeFreeBeam {
                length: 1.0,
                width: 8.49e-3,
                height: 16.97e-3,
                mass: 0.6477,
                bending_stiffness: 92.924,
                quality_factor: 44819.0,
                resonance_frequency: Some(42.650759),
            },
            bars: vec![bar(0.9708, 10.06e-3, 0.1), bar(0.9718, 10.07e-3, 0.9)],
            gravitational_constant: G_CODATA_2018,
            misalignment: 0.0,
        }
    }

    /// Checks every field and that no two bars' swept volumes overlap.
    pub fn validate(&self) -> Result<()> {
        self.detector.validate()?;
        check_positive(
            "gravitational_constant",
            self.gravitational_constant,
            "m^3 kg^-1 s^-2",
        )?;
        if self.bars.is_empty() {
            return Err(Error::OutOfRange {
                field: "bars".into(),
                value: 0.0,
                allowed: "at least one bar".into(),
            });
        }
        for (i, bar) in self.bars.iter().enumerate() {
            bar.validate(i)?;
        }
        for i in 0..self.bars.len() {
            for j in i + 1..self.bars.len() {
                let (a, b) = (&self.bars[i], &self.bars[j]);
                let z_overlap = (a.z - b.z).abs() < 0.5 * (a.height + b.height);
                let gap = (a.x - b.x).abs() - a.swept_radius() - b.swept_radius();
                if z_overlap && gap <= 0.0 {
                    return Err(Error::BodiesOverlap {
                        body: format!("bars[{i}]"),
                        other: format!("bars[{j}]"),
                        gap,
                    });
                }
            }
        }
        Ok(())
    }

    /// Rotation centre of bar `index` at distance `d0`, m: on the transmitter line, turned by
    /// the misalignment about (L_d/2, d0).
    pub fn centre(&self, index: usize, d0: f64) -> [f64; 3] {
        let bar = &self.bars[index];
        let half = 0.5 * self.detector.length;
        let (s, c) = self.misalignment.sin_cos();
        [half + (bar.x - half) * c, d0 + (bar.x - half) * s, bar.z]
    }

    /// Phase offset of bar `index` as the configurations use it: its own offset plus the
    /// misalignment, which turns the transmitter's angle reference with it, rad.
    pub fn phase_offset(&self, index: usize) -> f64 {
        self.bars[index].phase_offset + self.misalignment
    }

    /// Smallest gap over a full turn between bar `index`'s swept volume (a cylinder of the
    /// swept radius and the bar's height) and the detector's box, at distance `d0`; negative
    /// when they overlap.
    pub fn clearance(&self, index: usize, d0: f64) -> f64 {
        let bar = &self.bars[index];
        let det = &self.detector;
        let [x, y, z] = self.centre(index, d0);
        let dx = (-x).max(x - det.length).max(0.0);
        let dy = (y.abs() - 0.5 * det.width).max(0.0);
        let planar = dx.hypot(dy) - bar.swept_radius();
        let dz = (z.abs() - 0.5 * (bar.height + det.height)).max(0.0);
        if dz > 0.0 {
            planar.max(0.0).hypot(dz)
        } else {
            planar
        }
    }

    /// Smallest d0 > 0 beyond which bar `index` clears the detector (0 when it always does).
    pub fn min_distance(&self, index: usize) -> f64 {
        let bar = &self.bars[index];
        let det = &self.detector;
        let dz = (bar.z.abs() - 0.5 * (bar.height + det.height)).max(0.0);
        if dz > 0.0 {
            return 0.0;
        }
        // The centre's offset from d0 along y does not depend on d0.
        let [x, y_at_zero, _] = self.centre(index, 0.0);
        let dx = (-x).max(x - det.length).max(0.0);
        let r = bar.swept_radius();
        if dx >= r {
            0.0
        } else {
            (0.5 * det.width + (r * r - dx * dx).sqrt() - y_at_zero).max(0.0)
        }
    }

    /// Checks that `d0` is finite and positive and that every bar clears the detector there.
    pub fn check_distance(&self, d0: f64) -> Result<()> {
        check_positive("d0", d0, "m")?;
        for i in 0..self.bars.len() {
            let clearance = self.clearance(i, d0);
            if clearance.is_nan() || clearance <= 0.0 {
                return Err(Error::Collision {
                    body: format!("bars[{i}]"),
                    other: "the detector".into(),
                    d0,
                    clearance,
                    min_d0: self.min_distance(i),
                });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_setup_is_valid_and_clears_from_about_260_mm() {
        let s = Setup::paper();
        s.validate().unwrap();
        assert!(s.check_distance(0.29).is_ok());
        let min = s.min_distance(0);
        assert!((min - (0.5 * 8.49e-3 + (0.5f64 * 0.49986).hypot(0.5 * 10.06e-3))).abs() < 1e-3);
        let err = s.check_distance(0.2).unwrap_err();
        assert!(
            err.to_string().contains("bars[0] would hit the detector"),
            "{err}"
        );
        assert!(s.check_distance(f64::NAN).is_err());
        assert!(s.check_distance(-0.3).is_err());
    }

    #[test]
    fn a_bar_above_the_detector_never_hits_it() {
        let mut s = Setup::paper();
        s.bars[0].z = 0.05;
        assert_eq!(s.min_distance(0), 0.0);
        assert!(s.clearance(0, 0.01) > 0.0);
    }
}
