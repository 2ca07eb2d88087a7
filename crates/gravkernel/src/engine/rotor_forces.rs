//! The modal force of each rotor at arbitrary angles, for simulators that step in time: the
//! direct evaluation ([`Engine::modal_forces`]) and each rotor's Fourier series as a value
//! ([`Engine::rotor_series`]).

use super::sweep::Engine;
use crate::error::{Error, Result};
use crate::geometry::PointCloud;
use crate::kernel;
use crate::numerics::RotorSeries;
use crate::parallel::iter::*;
use nalgebra::Vector3;
use std::sync::atomic::{AtomicBool, Ordering};

impl Engine {
    /// The generalised (modal) force, N, of each rotor at distance `d0` with rotor k at the
    /// absolute angle `angles[k]`: radians, counter-clockwise from +x, pi/2 pointing at the
    /// detector, the rotor's phase offset added as in the harmonic path (the rotor's own angle
    /// is `angles[k] + setup.phase_offset(k)`). Evaluated directly, with no series truncation;
    /// [`crate::Configuration::angles`] gives the angles at time t.
    ///
    /// Each call does one kernel sum per rotor on the calling thread, so a simulator may call
    /// it from many threads at once.
    pub fn modal_forces(&self, d0: f64, angles: &[f64]) -> Result<Vec<f64>> {
        self.setup.check_distance(d0)?;
        let rotors = self.clouds.len();
        if angles.len() != rotors {
            return Err(Error::OutOfRange {
                field: "angles".into(),
                value: angles.len() as f64,
                allowed: format!("one angle per rotor ({rotors})"),
            });
        }
        if let Some(a) = angles.iter().find(|a| !a.is_finite()) {
            return Err(Error::OutOfRange {
                field: "angles".into(),
                value: *a,
                allowed: "finite (rad)".into(),
            });
        }
        let g = self.setup.gravitational_constant;
        let mut placed = PointCloud::default();
        let never = AtomicBool::new(false);
        let forces: Vec<f64> = angles
            .iter()
            .enumerate()
            .map(|(k, &phi)| {
                let own = phi + self.setup.phase_offset(k);
                let centre = self.setup.centre(k, d0);
                if self.uses_points(k) {
                    self.kernel_cloud(k)
                        .place_into(own, Vector3::from(centre), &mut placed);
                    // Summed piece by piece, as the angular samples are, so that the FFT of
                    // these forces over a turn reproduces `bar_coefficients` to rounding.
                    let law = self.yukawa.map(|(whole, _)| whole);
                    let total: f64 = self
                        .packed
                        .iter()
                        .map(|piece| kernel::modal_sum_under(piece, &placed, law))
                        .sum();
                    g * total
                } else {
                    let newton = self.closed_form_sum(k, centre, own.sin_cos(), &never);
                    g * (newton + self.yukawa_part_sum(k, own, centre, &mut placed, &never))
                }
            })
            .collect();
        if let Some(k) = forces.iter().position(|f| !f.is_finite()) {
            return Err(Error::NonFinite(format!(
                "the modal force of {} at d0 = {d0} m is {}",
                self.setup.rotor_label(k),
                forces[k]
            )));
        }
        Ok(forces)
    }

    /// [`Engine::modal_forces`] for many evaluations at once: `angles` holds one row of
    /// angles per evaluation (one per rotor, row-major), and the forces come back in the same
    /// layout. Rows run in parallel; the whole call is refused up front when over the engine's
    /// time budget, and stops with [`Error::Interrupted`] soon after `cancel` is set.
    pub fn modal_forces_rows(
        &self,
        d0: f64,
        angles: &[f64],
        cancel: &AtomicBool,
    ) -> Result<Vec<f64>> {
        let rotors = self.clouds.len().max(1);
        if !angles.len().is_multiple_of(rotors) {
            return Err(Error::OutOfRange {
                field: "angles".into(),
                value: angles.len() as f64,
                allowed: format!(
                    "a multiple of the rotor count ({rotors}): one row per evaluation"
                ),
            });
        }
        let rows = angles.len() / rotors;
        let per_row: f64 = (0..self.clouds.len())
            .map(|k| {
                let sources = if self.uses_points(k) {
                    self.clouds[k].len()
                } else {
                    super::sweep::CLOSED_FORM_COST
                };
                (sources * self.nodes.len()) as f64
            })
            .sum();
        let breakdown = format!(
            "{rows} evaluation(s) x {} rotor(s) x {} detector nodes",
            self.clouds.len(),
            self.nodes.len()
        );
        self.budget.check(rows as f64 * per_row, &breakdown)?;
        let forces: Vec<Vec<f64>> = angles
            .par_chunks(rotors)
            .map(|row| {
                if cancel.load(Ordering::Relaxed) {
                    return Err(Error::Interrupted);
                }
                self.modal_forces(d0, row)
            })
            .collect::<Result<_>>()?;
        Ok(forces.concat())
    }

    /// Each rotor's modal force over the absolute angle of [`Engine::modal_forces`] as a
    /// Fourier series, from the resolution's angle samples at `d0`: every harmonic up to N/2,
    /// the Nyquist term weighted once. Exact at the sample angles; in between, the harmonics
    /// above N/2 are missing (about 1e-5 of the peak at the default 64 angles for the paper's
    /// bars, 1e-12 at 256: see [`RotorSeries`]).
    pub fn rotor_series(&self, d0: f64) -> Result<Vec<RotorSeries>> {
        self.rotor_series_cancellable(d0, &AtomicBool::new(false))
    }

    /// As [`Engine::rotor_series`], stopping with [`Error::Interrupted`] soon after `cancel`
    /// is set.
    pub fn rotor_series_cancellable(
        &self,
        d0: f64,
        cancel: &AtomicBool,
    ) -> Result<Vec<RotorSeries>> {
        let n = self.resolution.angles;
        self.bar_coefficients_cancellable(d0, cancel)?
            .iter()
            .enumerate()
            .map(|(k, own)| RotorSeries::new(own, n, self.setup.phase_offset(k)))
            .collect()
    }
}
