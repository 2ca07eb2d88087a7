//! The engine of a rigid test mass: for each rotor and angle, the six generalised forces
//! (force and torque about the centre of mass) in one pass over the sources, their harmonics,
//! and sweeps over d0 (docs/design.md#rigid-test-masses).
//!
//! It shares the beam engine's pieces: the rotors' point clouds, the kernel's law, the FFT
//! and the configurations. Only the detector differs: generalised coordinates
//! ([`GeneralisedNodes`]) instead of one mode.

use super::rigid_error::CoefficientBars;
use super::rigid_orbits::Orbit;
use crate::detector::{GeneralisedNodes, RIGID_COORDINATES};
use crate::error::{Error, Result};
use crate::geometry::PointCloud;
use crate::kernel::{self, YukawaLaw, LANES};
use crate::limits::{Budget, MAX_DISTANCES};
use crate::numerics::resolution::Resolution;
use crate::parallel::iter::*;
use crate::setup::TestMassSetup;
use nalgebra::Vector3;
use num_complex::Complex64;
use std::ops::ControlFlow;
use std::sync::atomic::{AtomicBool, Ordering};

/// Six generalised forces: force (x, y, z), N, then torque about the centre of mass, N m.
pub type Rigid<T> = [T; 6];

/// A test-mass setup with its quadrature built once, ready to evaluate at any distance.
#[derive(Debug, Clone)]
pub struct TestMassEngine {
    setup: TestMassSetup,
    resolution: Resolution,
    /// The test mass's six coordinates in pieces small enough that each (rotor, angle) task
    /// looks at the cancel flag between them.
    pieces: Vec<GeneralisedNodes>,
    node_count: usize,
    clouds: Vec<PointCloud>,
    /// Each rotor's parts in groups of congruent ones: the coefficients sum one per group.
    orbits: Vec<Vec<Orbit>>,
    half_turn_symmetric: Vec<bool>,
    budget: Budget,
    law: Option<YukawaLaw>,
}

/// Per-rotor coefficients of the six generalised forces over a set of distances, with their
/// error bars when they were estimated.
#[derive(Debug, Clone, PartialEq)]
pub struct TestMassSweep {
    setup: TestMassSetup,
    distances: Vec<f64>,
    /// `coefficients[i][k][c][n]`: distance i, rotor k, coordinate c, harmonic n.
    coefficients: Vec<Vec<Rigid<Vec<Complex64>>>>,
    /// The same shape: a bound on each coefficient's numerical error, N (N m).
    errors: Option<Vec<Vec<Rigid<Vec<f64>>>>>,
    angles: usize,
}

impl TestMassEngine {
    /// Validates `setup` and `resolution` (the detector rule acts on the test mass's own
    /// coordinates, see [`crate::detector::TestMass::volume_points`]) and builds the
    /// quadrature, refusing clouds over the caps before they are built.
    pub fn new(setup: TestMassSetup, resolution: Resolution) -> Result<Self> {
        Self::with_budget(setup, resolution, Budget::default())
    }

    /// As [`TestMassEngine::new`] with time budget `budget`.
    pub fn with_budget(
        setup: TestMassSetup,
        resolution: Resolution,
        budget: Budget,
    ) -> Result<Self> {
        setup.validate()?;
        resolution.validate()?;
        let nodes_needed = resolution.detector.length.points()
            * resolution.detector.width.points()
            * resolution.detector.height.points();
        for (k, body) in setup.bodies.iter().enumerate() {
            let points = body.point_count(&resolution.body);
            let label = setup.rotor_label(k);
            crate::limits::check_body_points(&label, points)?;
            crate::limits::check_body_interactions(
                &label,
                points,
                nodes_needed,
                resolution.angles,
            )?;
        }
        if let Some(yukawa) = setup.yukawa {
            // As on a beam: a range below half the coarsest point spacing is sampled, not
            // integrated (docs/design.md#yukawa-interaction).
            let mut coarsest = (
                crate::setup::yukawa::test_mass_spacing(&setup.test_mass, &resolution.detector),
                "the test mass".to_string(),
            );
            for (k, body) in setup.bodies.iter().enumerate() {
                let h = crate::setup::yukawa::body_rule_spacing(&body.shape, &resolution.body);
                if h > coarsest.0 {
                    coarsest = (h, setup.rotor_label(k));
                }
            }
            crate::setup::yukawa::check_range_resolved(yukawa, coarsest.0, &coarsest.1)?;
        }
        let clouds: Vec<PointCloud> = setup
            .bodies
            .iter()
            .map(|b| b.point_cloud(&resolution.body))
            .collect();
        let orbits = setup
            .bodies
            .iter()
            .map(|b| {
                b.part_orbits(&resolution.body)
                    .into_iter()
                    .map(Orbit::new)
                    .collect()
            })
            .collect();
        let half_turn_symmetric = setup
            .bodies
            .iter()
            .map(|b| b.is_half_turn_symmetric(&resolution.body))
            .collect();
        let nodes = setup.test_mass.coordinates(&resolution.detector);
        let largest = clouds.iter().map(PointCloud::len).max().unwrap_or(1).max(1);
        let piece = (super::TASK_INTERACTIONS / largest).div_ceil(LANES).max(1) * LANES;
        let law = setup.yukawa.map(|y| YukawaLaw::whole(y.alpha, y.range));
        Ok(Self {
            node_count: nodes.len(),
            pieces: nodes.split(piece),
            setup,
            resolution,
            clouds,
            orbits,
            half_turn_symmetric,
            budget,
            law,
        })
    }

    /// The setup.
    pub fn setup(&self) -> &TestMassSetup {
        &self.setup
    }

    /// The resolution.
    pub fn resolution(&self) -> &Resolution {
        &self.resolution
    }

    /// Each rotor's groups of congruent parts.
    pub(super) fn orbits(&self) -> &[Vec<Orbit>] {
        &self.orbits
    }

    /// Names of the six coordinates, in order.
    pub fn coordinate_names(&self) -> [&'static str; 6] {
        RIGID_COORDINATES
    }

    /// Angle samples computed per rotor: half a turn for a rotor that maps onto itself under
    /// a half turn (its forces then repeat with period pi).
    pub(super) fn computed_angles(&self) -> Vec<usize> {
        let n = self.resolution.angles;
        self.half_turn_symmetric
            .iter()
            .map(|&s| {
                if s && self.resolution.half_turn_symmetry && n.is_multiple_of(2) {
                    n / 2
                } else {
                    n
                }
            })
            .collect()
    }

    /// Estimated point-pair interactions of `distances` distances: one part of each group of
    /// congruent parts over its angles.
    pub fn estimated_interactions(&self, distances: usize) -> f64 {
        let per: f64 = self
            .orbits
            .iter()
            .flatten()
            .map(|o| (o.cloud.len() * self.node_count * self.orbit_angles(o)) as f64)
            .sum();
        per * distances as f64
    }

    /// Refuses more than [`MAX_DISTANCES`] distances or work over the budget.
    pub fn check_cost(&self, distances: usize) -> Result<()> {
        if distances > MAX_DISTANCES {
            return Err(Error::OutOfRange {
                field: "d0".into(),
                value: distances as f64,
                allowed: format!("at most {MAX_DISTANCES} distances per sweep"),
            });
        }
        let breakdown = format!(
            "{} rotor(s) of up to {} points x {} test-mass nodes x {} angle samples x {} \
             distance(s)",
            self.clouds.len(),
            self.clouds.iter().map(PointCloud::len).max().unwrap_or(0),
            self.node_count,
            self.resolution.angles,
            distances
        );
        self.budget
            .check(self.estimated_interactions(distances), &breakdown)
    }

    /// The six generalised forces (N, N m) on the test mass of `cloud`, rotor `k`'s point
    /// masses in its own frame, turned to phi_j = 2 pi j / `n` at `d0` (`placed` is scratch);
    /// zeros once `cancel` is set.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn cloud_force(
        &self,
        cloud: &PointCloud,
        k: usize,
        j: usize,
        n: usize,
        d0: f64,
        placed: &mut PointCloud,
        cancel: &AtomicBool,
    ) -> Rigid<f64> {
        let mut total = [0.0; 6];
        if cancel.load(Ordering::Relaxed) {
            return total;
        }
        let angle = std::f64::consts::TAU * j as f64 / n as f64;
        cloud.place_into(angle, Vector3::from(self.setup.centre(k, d0)), placed);
        for piece in &self.pieces {
            if cancel.load(Ordering::Relaxed) {
                return total;
            }
            let sums = kernel::generalised_sums(piece, placed, self.law);
            for (t, s) in total.iter_mut().zip(sums) {
                *t += s;
            }
        }
        let g = self.setup.gravitational_constant;
        total.map(|t| g * t)
    }

    /// [`Error::Interrupted`] when `cancel` was set while `values` were computed, else
    /// [`Error::NonFinite`] naming the rotor (`rotor(task)`) of the first value that is not
    /// finite.
    pub(super) fn check_forces(
        &self,
        values: &[Rigid<f64>],
        rotor: impl Fn(usize) -> usize,
        d0: f64,
        cancel: &AtomicBool,
    ) -> Result<()> {
        if cancel.load(Ordering::Relaxed) {
            return Err(Error::Interrupted);
        }
        match values.iter().position(|v| v.iter().any(|x| !x.is_finite())) {
            Some(t) => Err(Error::NonFinite(format!(
                "the force on the test mass from {} at d0 = {d0} m is not finite",
                self.setup.rotor_label(rotor(t))
            ))),
            None => Ok(()),
        }
    }

    /// The six generalised forces of each rotor at its angles phi_j = 2 pi j / N at `d0`:
    /// `samples[k][j]`, N and N m; stops with [`Error::Interrupted`] soon after `cancel`.
    pub fn samples_cancellable(
        &self,
        d0: f64,
        cancel: &AtomicBool,
    ) -> Result<Vec<Vec<Rigid<f64>>>> {
        self.setup.check_distance(d0)?;
        let n = self.resolution.angles;
        let computed = self.computed_angles();
        let tasks: Vec<(usize, usize)> = computed
            .iter()
            .enumerate()
            .flat_map(|(k, &m)| (0..m).map(move |j| (k, j)))
            .collect();
        let values: Vec<Rigid<f64>> = tasks
            .par_iter()
            .map_init(PointCloud::default, |placed, &(k, j)| {
                self.cloud_force(&self.clouds[k], k, j, n, d0, placed, cancel)
            })
            .collect();
        self.check_forces(&values, |t| tasks[t].0, d0, cancel)?;
        let mut samples = Vec::with_capacity(computed.len());
        let mut start = 0;
        for &m in &computed {
            let own = &values[start..start + m];
            samples.push((0..n).map(|j| own[j % m]).collect());
            start += m;
        }
        Ok(samples)
    }

    /// Coefficients `[k][c][n]` of each rotor's six generalised forces over its own angle,
    /// summed over one part of each group of congruent parts
    /// (docs/design.md#rigid-test-masses, "Congruent parts").
    pub fn coefficients_cancellable(
        &self,
        d0: f64,
        cancel: &AtomicBool,
    ) -> Result<Vec<Rigid<Vec<Complex64>>>> {
        Ok(self
            .rotor_coefficients(d0, cancel)?
            .into_iter()
            .map(|r| r.coefficients)
            .collect())
    }

    /// Round-off scale of rotor `k`'s six sums at `d0`, N (N m): G times the sum of the
    /// terms' magnitudes at angle 0, times a few epsilon per level of the summation tree.
    pub(super) fn roundoff(&self, d0: f64) -> Vec<Rigid<f64>> {
        let g = self.setup.gravitational_constant;
        let mut placed = PointCloud::default();
        (0..self.clouds.len())
            .map(|k| {
                let centre = Vector3::from(self.setup.centre(k, d0));
                self.clouds[k].place_into(0.0, centre, &mut placed);
                let depth = (placed.len() + self.node_count / LANES + 1) as f64;
                let scale = 4.0 * f64::EPSILON * depth.sqrt() * g;
                let mut out = [0.0; 6];
                for piece in &self.pieces {
                    for (o, m) in out
                        .iter_mut()
                        .zip(kernel::generalised_magnitudes(piece, &placed))
                    {
                        *o += scale * m;
                    }
                }
                out
            })
            .collect()
    }

    /// Per-rotor coefficients at every distance, with error bars when `error_estimate`
    /// (docs/design.md#rigid-test-masses, "error bar"); `progress(done, total)` runs after
    /// each distance and may stop the sweep.
    pub fn sweep_cancellable(
        &self,
        distances: &[f64],
        error_estimate: bool,
        cancel: &AtomicBool,
        mut progress: impl FnMut(usize, usize) -> ControlFlow<()>,
    ) -> Result<TestMassSweep> {
        self.check_cost(distances.len())?;
        for &d0 in distances {
            self.setup.check_distance(d0)?;
        }
        let bars = if error_estimate {
            Some(CoefficientBars::new(self)?)
        } else {
            None
        };
        if let Some(bars) = &bars {
            // The bar's coarser sweeps cost several times the value: count them in the budget.
            let n = distances.len();
            let total = self.estimated_interactions(n) + bars.estimated_interactions(n);
            self.budget.check(
                total,
                &format!(
                    "the sweep and its error bar's {} coarser sweeps, {n} distance(s)",
                    bars.len()
                ),
            )?;
        }
        let mut coefficients = Vec::with_capacity(distances.len());
        let mut errors = Vec::with_capacity(distances.len());
        for (i, &d0) in distances.iter().enumerate() {
            let rotors = self.rotor_coefficients(d0, cancel)?;
            if let Some(bars) = &bars {
                errors.push(bars.at(self, d0, &rotors, cancel)?);
            }
            coefficients.push(rotors.into_iter().map(|r| r.coefficients).collect());
            if progress(i + 1, distances.len()).is_break() {
                return Err(Error::Interrupted);
            }
        }
        Ok(TestMassSweep {
            setup: self.setup.clone(),
            distances: distances.to_vec(),
            coefficients,
            errors: bars.map(|_| errors),
            angles: self.resolution.angles,
        })
    }

    /// As [`TestMassEngine::sweep_cancellable`], never stopped.
    pub fn sweep(&self, distances: &[f64], error_estimate: bool) -> Result<TestMassSweep> {
        self.sweep_cancellable(
            distances,
            error_estimate,
            &AtomicBool::new(false),
            |_, _| ControlFlow::Continue(()),
        )
    }
}

impl TestMassSweep {
    /// The setup the sweep was computed for.
    pub fn setup(&self) -> &TestMassSetup {
        &self.setup
    }

    /// Distances d0, m.
    pub fn distances(&self) -> &[f64] {
        &self.distances
    }

    /// Angle samples per turn.
    pub fn angles(&self) -> usize {
        self.angles
    }

    /// `coefficients()[i][k][c][n]`: distance i, rotor k, coordinate c, harmonic n, over the
    /// rotor's own angle.
    pub fn coefficients(&self) -> &[Vec<Rigid<Vec<Complex64>>>] {
        &self.coefficients
    }

    /// True when the sweep carries error bars.
    pub fn has_errors(&self) -> bool {
        self.errors.is_some()
    }

    fn check_harmonic(&self, n: usize) -> Result<()> {
        if n == 0 || 2 * n >= self.angles {
            return Err(super::sweep::harmonic_out_of_range(n, self.angles));
        }
        Ok(())
    }

    /// The six coefficients c_n of `config` at distance index `i` and harmonic `n >= 1`,
    /// in time (the configuration's start angle and each rotor's phase offset applied), so
    /// that |F_n| = 2 |c_n| along each axis.
    pub fn configuration_coefficients(
        &self,
        config: &super::Configuration,
        i: usize,
        n: usize,
    ) -> Result<Rigid<Complex64>> {
        self.check_harmonic(n)?;
        let per_rotor = self.row(i)?;
        let offsets: Vec<f64> = (0..self.setup.rotor_count())
            .map(|k| self.setup.phase_offset(k))
            .collect();
        Ok(std::array::from_fn(|c| {
            let a: Vec<Complex64> = per_rotor.iter().map(|r| r[c][n]).collect();
            config.combine(n, &a, &offsets)
        }))
    }

    /// The error bars of [`TestMassSweep::configuration_coefficients`]: the rotors' bars
    /// added (each is a bound on its own coefficient's error); `None` without error bars.
    pub fn configuration_errors(
        &self,
        config: &super::Configuration,
        i: usize,
        n: usize,
    ) -> Result<Option<Rigid<f64>>> {
        self.check_harmonic(n)?;
        self.row(i)?;
        Ok(self.errors.as_ref().map(|errors| {
            std::array::from_fn(|c| {
                errors[i]
                    .iter()
                    .zip(config.directions())
                    .filter(|(_, d)| **d != super::Direction::Off)
                    .map(|(r, _)| r[c][n])
                    .sum()
            })
        }))
    }

    fn row(&self, i: usize) -> Result<&Vec<Rigid<Vec<Complex64>>>> {
        self.coefficients.get(i).ok_or_else(|| Error::OutOfRange {
            field: "distance index".into(),
            value: i as f64,
            allowed: format!("below {}", self.distances.len()),
        })
    }
}
