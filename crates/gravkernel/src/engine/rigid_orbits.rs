//! A test-mass rotor's harmonics from one part of each group of congruent parts
//! (docs/design.md#rigid-test-masses, "Congruent parts").
//!
//! A copy turned by delta about the rotor's axis sees at angle phi what the group's first part
//! sees at phi + delta ([`crate::geometry::PartOrbit`]), so its coefficients are the first's
//! times e^(i n delta) (with c_n = (1/N) sum_j F(phi_j) e^(-i n phi_j)). The group's are the
//! first's times P_n = sum over copies of e^(i n delta). Where delta is a whole number s of
//! angle steps this is the exact shift of the samples; otherwise the first part's aliased
//! harmonics c_(n + m N), m != 0, are carried with P_n instead of P_(n + m N), an error
//! below |P_n| times their size, which is what the aliasing part of the bar bounds.

use super::rigid_engine::{Rigid, TestMassEngine};
use crate::error::Result;
use crate::geometry::{PartOrbit, PointCloud};
use crate::numerics::harmonics;
use crate::parallel::iter::*;
use num_complex::Complex64;
use std::sync::atomic::AtomicBool;

/// Harmonics below Nyquist whose size sets the aliasing part of the bar.
const TAIL_HARMONICS: usize = 4;

/// A group of congruent parts as the engine sums it.
#[derive(Debug, Clone)]
pub(super) struct Orbit {
    /// The first part's point masses in the rotor's frame.
    pub cloud: PointCloud,
    /// Each copy's turn from the first, rad.
    pub turns: Vec<f64>,
    /// The first part maps onto itself under a half turn (half the angles suffice).
    pub half_turn_symmetric: bool,
}

impl Orbit {
    /// The engine's form of `orbit`, its half-turn symmetry checked on its cloud.
    pub fn new(orbit: PartOrbit) -> Self {
        let half_turn_symmetric = is_half_turn_symmetric(&orbit.cloud);
        Self {
            cloud: orbit.cloud,
            turns: orbit.turns,
            half_turn_symmetric,
        }
    }

    /// P_n = sum over the copies of e^(i n delta), with N angle samples per turn: exact
    /// quarter turns where delta is a whole number of steps.
    fn phase_sum(&self, n: usize, angles: usize) -> Complex64 {
        self.turns
            .iter()
            .map(|&turn| {
                let steps = turn * angles as f64 / std::f64::consts::TAU;
                let whole = steps.round();
                if (steps - whole).abs() <= 1e-9 {
                    let index = ((n as i64 * whole as i64).rem_euclid(angles as i64)) as usize;
                    exact_root_of_unity(index, angles)
                } else {
                    let (s, c) = (n as f64 * turn)
                        .rem_euclid(std::f64::consts::TAU)
                        .sin_cos();
                    Complex64::new(c, s)
                }
            })
            .sum()
    }
}

/// e^(2 pi i index / angles), exactly 1, i, -1 or -i at the quarter turns.
fn exact_root_of_unity(index: usize, angles: usize) -> Complex64 {
    if (4 * index).is_multiple_of(angles) {
        match 4 * index / angles {
            0 => Complex64::new(1.0, 0.0),
            1 => Complex64::new(0.0, 1.0),
            2 => Complex64::new(-1.0, 0.0),
            _ => Complex64::new(0.0, -1.0),
        }
    } else {
        let (s, c) = (std::f64::consts::TAU * index as f64 / angles as f64).sin_cos();
        Complex64::new(c, s)
    }
}

/// True when a half turn about the rotor's axis maps `cloud` onto itself.
fn is_half_turn_symmetric(cloud: &PointCloud) -> bool {
    let body = crate::geometry::Body {
        shape: crate::geometry::BodyShape::Points(cloud.clone()),
        x: 0.0,
        y: 0.0,
        z: 0.0,
        phase_offset: 0.0,
    };
    body.is_half_turn_symmetric(&crate::numerics::BodyRule::default())
}

/// One rotor's coefficients `[c][n]` and the aliasing part of their bar, N (N m).
#[derive(Debug, Clone)]
pub(super) struct RotorCoefficients {
    /// The six coefficients' harmonics n = 0..=N/2.
    pub coefficients: Rigid<Vec<Complex64>>,
    /// 2 sum over groups of |P_n| times the group's largest same-parity harmonic among the
    /// last below Nyquist: harmonic n aliases with N - n, of n's parity for even N.
    pub aliasing: Rigid<Vec<f64>>,
}

impl TestMassEngine {
    /// Angle samples computed for a group: half a turn for one that maps onto itself under a
    /// half turn (its forces then repeat with period pi).
    pub(super) fn orbit_angles(&self, orbit: &Orbit) -> usize {
        let n = self.resolution().angles;
        if orbit.half_turn_symmetric && self.resolution().half_turn_symmetry && n.is_multiple_of(2)
        {
            n / 2
        } else {
            n
        }
    }

    /// Each rotor's coefficients at `d0`, from one part per group; stops with
    /// [`Error::Interrupted`] soon after `cancel`.
    pub(super) fn rotor_coefficients(
        &self,
        d0: f64,
        cancel: &AtomicBool,
    ) -> Result<Vec<RotorCoefficients>> {
        self.setup().check_distance(d0)?;
        let n = self.resolution().angles;
        let tasks: Vec<(usize, usize, usize)> = self
            .orbits()
            .iter()
            .enumerate()
            .flat_map(|(k, groups)| {
                groups.iter().enumerate().flat_map(move |(o, orbit)| {
                    (0..self.orbit_angles(orbit)).map(move |j| (k, o, j))
                })
            })
            .collect();
        let values: Vec<Rigid<f64>> = tasks
            .par_iter()
            .map_init(PointCloud::default, |placed, &(k, o, j)| {
                let cloud = &self.orbits()[k][o].cloud;
                self.cloud_force(cloud, k, j, n, d0, placed, cancel)
            })
            .collect();
        self.check_forces(&values, |t| tasks[t].0, d0, cancel)?;
        let rotor_halves = self.computed_angles();
        let mut start = 0;
        let mut out = Vec::with_capacity(self.orbits().len());
        for (k, groups) in self.orbits().iter().enumerate() {
            let mut coefficients: Rigid<Vec<Complex64>> =
                std::array::from_fn(|_| vec![Complex64::new(0.0, 0.0); n / 2 + 1]);
            let mut aliasing: Rigid<Vec<f64>> = std::array::from_fn(|_| vec![0.0; n / 2 + 1]);
            for orbit in groups {
                let m = self.orbit_angles(orbit);
                let own = &values[start..start + m];
                start += m;
                let phases: Vec<Complex64> = (0..=n / 2).map(|h| orbit.phase_sum(h, n)).collect();
                for c in 0..6 {
                    let series: Vec<f64> = (0..n).map(|j| own[j % m][c]).collect();
                    let mut spectrum = harmonics::coefficients(&series)?;
                    if 2 * m == n {
                        // The part maps onto itself under a half turn: no odd harmonics.
                        for v in spectrum.iter_mut().skip(1).step_by(2) {
                            *v = Complex64::new(0.0, 0.0);
                        }
                    }
                    let tails = [0, 1].map(|parity| tail(&spectrum, n / 2, parity));
                    for h in 0..=n / 2 {
                        coefficients[c][h] += spectrum[h] * phases[h];
                        // The phases' own rounding, a few epsilon per copy, which matters
                        // where they cancel (a triple's n = 1): then P_n is a few 1e-16.
                        let phase_rounding = 4.0 * f64::EPSILON * orbit.turns.len() as f64;
                        aliasing[c][h] += 2.0 * phases[h].norm() * tails[h % 2]
                            + phase_rounding * spectrum[h].norm();
                    }
                }
            }
            if 2 * rotor_halves[k] == n {
                // The whole rotor maps onto itself under a half turn: its odd harmonics are
                // exact zeros, not the rounding of the groups' phases.
                for c in 0..6 {
                    for h in (1..=n / 2).step_by(2) {
                        coefficients[c][h] = Complex64::new(0.0, 0.0);
                        aliasing[c][h] = 0.0;
                    }
                }
            }
            out.push(RotorCoefficients {
                coefficients,
                aliasing,
            });
        }
        Ok(out)
    }
}

/// The largest |c_h| of `parity` among the last [`TAIL_HARMONICS`] harmonics up to `nyquist`.
fn tail(spectrum: &[Complex64], nyquist: usize, parity: usize) -> f64 {
    (nyquist.saturating_sub(TAIL_HARMONICS).max(1)..=nyquist)
        .filter(|h| h % 2 == parity)
        .map(|h| spectrum[h].norm())
        .fold(0.0, f64::max)
}
