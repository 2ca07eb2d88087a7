//! The grid of responses a sweep reports: every requested configuration x harmonic x
//! distance, from the per-rotor coefficients of a [`Sweep`] by superposition.

use super::configuration::Configuration;
use super::response::Response;
use super::sweep::{harmonic_out_of_range, max_harmonic, Sweep};
use crate::detector::Mode;
use crate::error::{Error, Result};
use crate::limits::{check_count, MAX_DISTANCES, MAX_GRID_RESPONSES, MAX_HARMONICS};
use crate::numerics::Resolution;
use crate::setup::Setup;

/// A checked request for a response grid: which configurations, harmonics and distances.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepGrid {
    /// The configurations, in the order asked for.
    pub configurations: Vec<Configuration>,
    /// The harmonics n, each from 1 to half the angle samples.
    pub harmonics: Vec<usize>,
    /// The distances d0, m, each clear of the detector.
    pub distances: Vec<f64>,
}

/// The responses of a [`SweepGrid`], row-major over (configuration, harmonic, distance).
#[derive(Debug, Clone, PartialEq)]
pub struct ResponseGrid {
    /// (configurations, harmonics, distances).
    pub shape: [usize; 3],
    /// The detector's response at each point of the grid. With a mode other than the first
    /// bending mode, `gamma` uses that mode's modal mass and `velocity`,
    /// `displacement_amplitude` and `power` mean nothing (see `resonant`).
    pub responses: Vec<Response>,
    /// The static (n = 0) modal force of the turning rotors, N, row-major over
    /// (configuration, distance).
    pub static_force: Vec<f64>,
    /// True when the mode is the first bending mode: only then do the velocity, displacement
    /// and power describe the resonance, as they need that mode's own Q and frequency.
    pub resonant: bool,
}

impl SweepGrid {
    /// Validates `setup`, parses each configuration name for it, then checks that each harmonic lies from 1
    /// to below the Nyquist harmonic `resolution.angles / 2`, the counts and the grid's size
    /// against their caps ([`crate::limits`]), and that every rotor clears the detector at each
    /// distance, in that order; errors name the configuration, `harmonic`, `harmonics` or `d0`.
    pub fn new(
        setup: &Setup,
        resolution: &Resolution,
        configurations: &[String],
        harmonics: &[usize],
        distances: &[f64],
    ) -> Result<Self> {
        setup.validate()?;
        let configurations = configurations
            .iter()
            .map(|c| Configuration::parse(c, setup))
            .collect::<Result<Vec<_>>>()?;
        let max_n = max_harmonic(resolution.angles);
        if let Some(&n) = harmonics.iter().find(|&&n| n == 0 || n > max_n) {
            return Err(harmonic_out_of_range(n, resolution.angles));
        }
        check_count("harmonics", harmonics.len(), 0, MAX_HARMONICS)?;
        if distances.len() > MAX_DISTANCES {
            return Err(Error::OutOfRange {
                field: "d0".into(),
                value: distances.len() as f64,
                allowed: format!("at most {MAX_DISTANCES} distances per sweep"),
            });
        }
        let responses =
            configurations.len() as f64 * harmonics.len() as f64 * distances.len() as f64;
        if responses > MAX_GRID_RESPONSES as f64 {
            return Err(Error::TooLarge {
                what: "the grid of configurations x harmonics x d0".into(),
                estimate: format!(
                    "{} x {} x {} = {responses:.3e} responses",
                    configurations.len(),
                    harmonics.len(),
                    distances.len()
                ),
                limit: format!("{MAX_GRID_RESPONSES} (a memory cap, which force does not lift)"),
            });
        }
        for &d0 in distances {
            setup.check_distance(d0)?;
        }
        Ok(Self {
            configurations,
            harmonics: harmonics.to_vec(),
            distances: distances.to_vec(),
        })
    }

    /// The grid's responses from `sweep`, the per-rotor coefficients at these distances of an
    /// engine that projects on `mode`.
    ///
    /// For any mode but the first bending one, Gamma = 2 c_n / (G m*) uses that mode's own
    /// modal mass m* (paper Eq. 2 with the mode's m*).
    pub fn responses(&self, sweep: &Sweep, mode: &Mode) -> Result<ResponseGrid> {
        let setup = sweep.setup();
        let nd = self.distances.len();
        if sweep.distances() != self.distances.as_slice() {
            return Err(Error::OutOfRange {
                field: "sweep".into(),
                value: sweep.distances().len() as f64,
                allowed: format!("a sweep over the grid's {nd} distance(s)"),
            });
        }
        let resonant = mode.is_first_bending();
        let modal_mass = mode.modal_mass(&setup.detector);
        let g = setup.gravitational_constant;
        let shape = [self.configurations.len(), self.harmonics.len(), nd];
        let mut responses = Vec::with_capacity(shape.iter().product());
        for config in &self.configurations {
            for &n in &self.harmonics {
                for i in 0..nd {
                    let mut r = sweep.response(config, i, n)?;
                    if !resonant {
                        r.gamma = 2.0 * r.coefficient / (g * modal_mass);
                    }
                    responses.push(r);
                }
            }
        }
        let mut static_force = Vec::with_capacity(shape[0] * nd);
        for config in &self.configurations {
            for i in 0..nd {
                static_force.push(sweep.configuration_coefficient(config, i, 0)?.re);
            }
        }
        Ok(ResponseGrid {
            shape,
            responses,
            static_force,
            resonant,
        })
    }
}
