//! The experiment: the detector, the rotors (bars, then general bodies), G and the
//! transmitter's misalignment, and where each rotor stands at a distance d0.

use super::yukawa::Yukawa;
use crate::detector::beam::FreeFreeBeam;
use crate::geometry::{Bar, Body, PointCloud};
use crate::numerics::{BarRule, BodyRule};

/// G from CODATA 2018, m^3 kg^-1 s^-2 (docs/design.md#newtonian-force).
pub const G_CODATA_2018: f64 = 6.67430e-11;

/// A whole setup. The distance d0 between the detector's axis and the rotation centres (along
/// y) is not part of it: it is what sweeps vary.
#[derive(Debug, Clone, PartialEq)]
pub struct Setup {
    /// The detector beam.
    pub detector: FreeFreeBeam,
    /// The transmitter bars, bar 1 first.
    pub bars: Vec<Bar>,
    /// Further transmitter bodies (discs, point clouds), after the bars in configuration
    /// names and rotor indices.
    pub bodies: Vec<Body>,
    /// Gravitational constant, m^3 kg^-1 s^-2.
    pub gravitational_constant: f64,
    /// Angle about z from the detector axis to the line through the rotation centres, rad,
    /// turning the transmitter (centres and angle reference) about (L_d/2, d0)
    /// (paper Sec. MU: "angular misalignment of 0.03 deg").
    pub misalignment: f64,
    /// A Yukawa term added to Newton's law (docs/design.md#yukawa-interaction); `None` is
    /// pure Newton.
    pub yukawa: Option<Yukawa>,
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
            bodies: Vec::new(),
            gravitational_constant: G_CODATA_2018,
            misalignment: 0.0,
            yukawa: None,
        }
    }

    /// Number of rotating transmitters: the bars, then the bodies.
    pub fn rotor_count(&self) -> usize {
        self.bars.len() + self.bodies.len()
    }

    /// `bars[i]` or `bodies[j]` for rotor `index`.
    pub fn rotor_label(&self, index: usize) -> String {
        if index < self.bars.len() {
            format!("bars[{index}]")
        } else {
            format!("bodies[{}]", index - self.bars.len())
        }
    }

    pub(super) fn body(&self, index: usize) -> Option<&Body> {
        index
            .checked_sub(self.bars.len())
            .and_then(|j| self.bodies.get(j))
    }

    /// Radius swept by rotor `index` over a full turn, m.
    pub fn swept_radius(&self, index: usize) -> f64 {
        match self.body(index) {
            Some(b) => b.swept_radius(),
            None => self.bars[index].swept_radius(),
        }
    }

    /// Extent of rotor `index` along z about its centre: (lowest, highest), m.
    pub fn z_extent(&self, index: usize) -> (f64, f64) {
        match self.body(index) {
            Some(b) => b.z_extent(),
            None => {
                let h = 0.5 * self.bars[index].height;
                (-h, h)
            }
        }
    }

    /// Rotor `index` as point masses in its own frame.
    pub fn point_cloud(
        &self,
        index: usize,
        bar_rule: &BarRule,
        body_rule: &BodyRule,
    ) -> PointCloud {
        match self.body(index) {
            Some(b) => b.point_cloud(body_rule),
            None => self.bars[index].point_cloud(bar_rule),
        }
    }

    /// Point masses of [`Setup::point_cloud`], counted without building them.
    pub fn point_count(&self, index: usize, bar_rule: &BarRule, body_rule: &BodyRule) -> usize {
        match self.body(index) {
            Some(b) => b.point_count(body_rule),
            None => bar_rule.points(),
        }
    }

    /// True when a half turn maps rotor `index` onto itself.
    pub fn is_half_turn_symmetric(&self, index: usize, body_rule: &BodyRule) -> bool {
        match self.body(index) {
            Some(b) => b.is_half_turn_symmetric(body_rule),
            None => self.bars[index].is_half_turn_symmetric(),
        }
    }

    /// z-moment of inertia of rotor `index` about its axis, kg m^2.
    pub fn moment_of_inertia_z(&self, index: usize) -> f64 {
        match self.body(index) {
            Some(b) => b.moment_of_inertia_z(),
            None => self.bars[index].moment_of_inertia_z(),
        }
    }

    /// Smallest d0 at which each rotor clears the detector, m (see [`Setup::min_distance`]).
    pub fn min_distances(&self) -> Vec<f64> {
        (0..self.rotor_count())
            .map(|i| self.min_distance(i))
            .collect()
    }

    /// Rotation centre of rotor `index` at distance `d0`, m: on the transmitter line (a body
    /// may sit off it by its `y`), turned by the misalignment about (L_d/2, d0).
    pub fn centre(&self, index: usize, d0: f64) -> [f64; 3] {
        let (x, y, z) = match self.body(index) {
            Some(b) => (b.x, b.y, b.z),
            None => (self.bars[index].x, 0.0, self.bars[index].z),
        };
        let half = 0.5 * self.detector.length;
        let (s, c) = self.misalignment.sin_cos();
        [
            half + (x - half) * c - y * s,
            d0 + (x - half) * s + y * c,
            z,
        ]
    }

    /// Phase offset of rotor `index` as the configurations use it: its own offset plus the
    /// misalignment, which turns the transmitter's angle reference with it, rad.
    pub fn phase_offset(&self, index: usize) -> f64 {
        let own = match self.body(index) {
            Some(b) => b.phase_offset,
            None => self.bars[index].phase_offset,
        };
        own + self.misalignment
    }
}
