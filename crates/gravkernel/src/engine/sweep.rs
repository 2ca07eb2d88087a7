//! The engine: per-bar angular series at each distance, their harmonics, and sweeps over d0.
//!
//! Data flow (docs/design.md#code-layout): bodies -> for each distance and bar, the modal force at each angle
//! -> FFT -> per-bar coefficients. Configurations are superpositions of those coefficients, so
//! each bar is computed once per distance and never once per configuration.

use super::configuration::Configuration;
use super::mirror_fold;
use super::response::Response;
use crate::detector::modes::Mode;
use crate::detector::nodes::DetectorNodes;
use crate::error::{Error, Result};
use crate::geometry::PointCloud;
use crate::kernel::{self, PackedNodes, YukawaLaw, LANES};
use crate::limits::{Budget, MAX_DISTANCES};
use crate::numerics::harmonics;
use crate::numerics::resolution::{BarModel, Resolution};
use crate::parallel::iter::*;
use crate::setup::Setup;
use nalgebra::Vector3;
use num_complex::Complex64;
use std::ops::ControlFlow;
use std::sync::atomic::{AtomicBool, Ordering};

/// A setup with its quadrature built once, ready to evaluate at any distance.
#[derive(Debug, Clone)]
pub struct Engine {
    pub(super) setup: Setup,
    pub(super) resolution: Resolution,
    pub(super) nodes: DetectorNodes,
    /// The nodes in pieces of at most [`TASK_INTERACTIONS`] / (largest cloud) nodes: each
    /// (rotor, angle) task sums them a piece at a time and checks for cancellation between.
    pub(super) packed: Vec<PackedNodes>,
    pub(super) clouds: Vec<PointCloud>,
    /// Per rotor: its cloud folded about the detector's mid-plane where that is exact
    /// ([`super::mirror_fold`]), which the modal-force kernel then sums; `None` where the
    /// cloud itself is summed (see [`Engine::kernel_cloud`]).
    pub(super) folded: Vec<Option<PointCloud>>,
    /// Per rotor: maps onto itself under a half turn (checked once, here).
    pub(super) half_turn_symmetric: Vec<bool>,
    /// The time budget [`Engine::sweep`] and [`Engine::angular_samples`] check up front.
    pub(super) budget: Budget,
    /// The setup's Yukawa term as the kernel sums it: the whole law (for point-cloud rotors)
    /// and its Yukawa part alone (added to a closed-form bar's Newton field); `None` for pure
    /// Newton (docs/design.md#yukawa-interaction).
    pub(super) yukawa: Option<(YukawaLaw, YukawaLaw)>,
}

/// Point-pair interactions of one piece of a task, between two looks at the cancel flag:
/// a few milliseconds of one core, so that Ctrl-C is honoured at once whatever the resolution.
pub const TASK_INTERACTIONS: usize = 1 << 22;

/// What a closed-form node evaluation (prism, rod) costs, counted in point-pair interactions
/// for the budget and the task pieces.
pub(super) const CLOSED_FORM_COST: usize = 16;

/// Closed-form node evaluations between two looks at the cancel flag.
pub(super) const CLOSED_FORM_PIECE: usize = TASK_INTERACTIONS / CLOSED_FORM_COST;

/// Per-bar coefficients over a set of distances, with the setup they were computed from (so
/// that configurations and responses need nothing more). Its fields are read through
/// accessors: [`Sweep::new`] checks that they fit together, and nothing changes them after.
#[derive(Debug, Clone, PartialEq)]
pub struct Sweep {
    /// The setup: phase offsets, detector and G for [`Sweep::response`].
    setup: Setup,
    /// Distances d0, m.
    distances: Vec<f64>,
    /// `coefficients[i][k][n]`: distance i, rotor k, harmonic n = 0 ..= angles/2.
    coefficients: Vec<Vec<Vec<Complex64>>>,
    /// Angle samples per turn the coefficients come from.
    angles: usize,
}

/// Largest harmonic resolved by `angles` samples per turn: the highest below the Nyquist
/// harmonic angles / 2, whose DFT bin is real (it cannot carry a phase) and aliased.
pub fn max_harmonic(angles: usize) -> usize {
    angles.saturating_sub(1) / 2
}

/// The error for a harmonic `n` that `angles` samples per turn do not resolve.
pub(super) fn harmonic_out_of_range(n: usize, angles: usize) -> Error {
    Error::OutOfRange {
        field: "harmonic".into(),
        value: n as f64,
        allowed: format!(
            "an integer from 1 to {} (below the Nyquist harmonic angles / 2 = {} at \
             {angles} angles; raise resolution.angles for higher harmonics)",
            max_harmonic(angles),
            angles as f64 / 2.0
        ),
    }
}

impl Engine {
    /// Validates `setup` and `resolution` and builds the detector nodes (for the first
    /// bending mode) and bar clouds.
    pub fn new(setup: Setup, resolution: Resolution) -> Result<Self> {
        let mode = Mode::Bending(setup.detector.mode()?);
        Self::with_mode(setup, resolution, &mode)
    }

    /// As [`Engine::new`], projecting on `mode` instead of the first bending mode.
    pub fn with_mode(setup: Setup, resolution: Resolution, mode: &Mode) -> Result<Self> {
        Self::build(setup, resolution, mode, Budget::default(), None, true)
    }

    /// As [`Engine::with_mode`] with time budget `budget`, refusing work on `distances`
    /// distances over [`MAX_DISTANCES`] or the budget before the detector nodes are built
    /// (see [`Engine::check_cost`]).
    pub fn for_distances(
        setup: Setup,
        resolution: Resolution,
        mode: &Mode,
        budget: Budget,
        distances: usize,
    ) -> Result<Self> {
        Self::build(setup, resolution, mode, budget, Some(distances), true)
    }

    /// With `check_range`, a Yukawa range too short for `resolution` is refused.
    pub(super) fn build(
        setup: Setup,
        resolution: Resolution,
        mode: &Mode,
        budget: Budget,
        distances: Option<usize>,
        check_range: bool,
    ) -> Result<Self> {
        setup.validate()?;
        resolution.validate()?;
        if check_range {
            setup.check_yukawa_resolution(&resolution)?;
        }
        // Every point mass a rotor creates, a cylinder's holes included, against the caps,
        // counted before any is built (issue 23, item 2).
        for k in setup.bars.len()..setup.rotor_count() {
            let (body, points) = (
                setup.rotor_label(k),
                setup.point_count(k, &resolution.bar, &resolution.body),
            );
            crate::limits::check_body_points(&body, points)?;
            let nodes = resolution.detector_nodes();
            crate::limits::check_body_interactions(&body, points, nodes, resolution.angles)?;
        }
        let clouds: Vec<PointCloud> = (0..setup.rotor_count())
            .map(|k| setup.point_cloud(k, &resolution.bar, &resolution.body))
            .collect();
        let half_turn_symmetric: Vec<bool> = (0..setup.rotor_count())
            .map(|k| setup.is_half_turn_symmetric(k, &resolution.body))
            .collect();
        let setup_yukawa = setup.yukawa;
        let mut engine = Self {
            setup,
            resolution,
            packed: Vec::new(),
            nodes: DetectorNodes::default(),
            folded: Vec::new(),
            clouds,
            half_turn_symmetric,
            budget,
            yukawa: super::yukawa_part::laws(setup_yukawa),
        };
        if let Some(count) = distances {
            engine.check_cost_with_nodes(count, engine.resolution.detector_nodes())?;
        }
        let nodes = DetectorNodes::for_mode(
            &engine.setup.detector,
            mode,
            engine.resolution.model,
            &engine.resolution.detector,
        );
        // The pieces depend on the problem only, never on the threads, so the summation order
        // (and so every bit of the result) does not depend on the thread count; a problem
        // small enough for one piece is summed exactly as by one kernel call.
        let largest: usize = engine.clouds.iter().map(PointCloud::len).max().unwrap_or(1);
        let piece = (TASK_INTERACTIONS / largest.max(1)).div_ceil(LANES).max(1) * LANES;
        engine.packed = nodes.split(piece).iter().map(PackedNodes::new).collect();
        let mirrored_nodes = mirror_fold::nodes_mirror_symmetric(&nodes);
        engine.folded = (0..engine.clouds.len())
            .map(|k| {
                let on_mid_plane = engine.setup.centre(k, 0.0)[2] == 0.0;
                (mirrored_nodes && on_mid_plane)
                    .then(|| mirror_fold::folded_about_mid_plane(&engine.clouds[k]))
                    .flatten()
            })
            .collect();
        engine.nodes = nodes;
        Ok(engine)
    }

    /// The cloud of rotor `k` the modal-force kernel sums: folded about the mid-plane where
    /// that is exact, else the rotor's own.
    pub(super) fn kernel_cloud(&self, k: usize) -> &PointCloud {
        self.folded[k].as_ref().unwrap_or(&self.clouds[k])
    }

    /// The same engine with time budget `budget` ([`Budget::unlimited`] lifts it).
    pub fn with_budget(mut self, budget: Budget) -> Self {
        self.budget = budget;
        self
    }

    /// The time budget.
    pub fn budget(&self) -> Budget {
        self.budget
    }

    /// Angle samples computed per rotor: half a turn when the rotor maps onto itself under a
    /// half turn (its force then repeats with period pi), else the full turn.
    pub(super) fn computed_angles(&self) -> Vec<usize> {
        let n = self.resolution.angles;
        (0..self.setup.rotor_count())
            .map(|k| {
                let symmetric = self.half_turn_symmetric[k];
                if self.resolution.half_turn_symmetry && n.is_multiple_of(2) && symmetric {
                    n / 2
                } else {
                    n
                }
            })
            .collect()
    }

    /// Whether rotor `k` is summed over its point cloud (else over its closed-form field).
    pub(super) fn uses_points(&self, k: usize) -> bool {
        self.resolution.bar_model == BarModel::Points || k >= self.setup.bars.len()
    }

    /// Estimated point-pair interactions of `distances` distances: sum over rotors of
    /// points x detector nodes x computed angle samples, times the distances.
    pub fn estimated_interactions(&self, distances: usize) -> f64 {
        self.estimate_with_nodes(distances, self.nodes.len())
    }

    fn estimate_with_nodes(&self, distances: usize, nodes: usize) -> f64 {
        let nodes = nodes as f64;
        let per_distance: f64 = self
            .computed_angles()
            .iter()
            .enumerate()
            .map(|(k, &m)| {
                let points = if self.uses_points(k) {
                    self.clouds[k].len()
                } else if self.yukawa.is_some() {
                    // The Yukawa part of a closed-form bar is summed over its point cloud.
                    CLOSED_FORM_COST + self.kernel_cloud(k).len()
                } else {
                    CLOSED_FORM_COST
                };
                points as f64 * nodes * m as f64
            })
            .sum();
        per_distance * distances as f64
    }

    /// Refuses `distances` distances over [`MAX_DISTANCES`] or over the time budget, with
    /// errors that name `d0` and the knobs of the cost.
    pub fn check_cost(&self, distances: usize) -> Result<()> {
        self.check_cost_with_nodes(distances, self.nodes.len())
    }

    fn check_cost_with_nodes(&self, distances: usize, nodes: usize) -> Result<()> {
        if distances > MAX_DISTANCES {
            return Err(Error::OutOfRange {
                field: "d0".into(),
                value: distances as f64,
                allowed: format!("at most {MAX_DISTANCES} distances per sweep"),
            });
        }
        let breakdown = format!(
            "{} rotor(s) of up to {} points x {} detector nodes x {} angle samples x {} \
             distance(s)",
            self.clouds.len(),
            self.clouds.iter().map(PointCloud::len).max().unwrap_or(0),
            nodes,
            self.resolution.angles,
            distances
        );
        self.budget
            .check(self.estimate_with_nodes(distances, nodes), &breakdown)
    }

    /// The setup.
    pub fn setup(&self) -> &Setup {
        &self.setup
    }

    /// The resolution.
    pub fn resolution(&self) -> &Resolution {
        &self.resolution
    }

    /// Number of harmonics stored per bar: 0 ..= angles / 2.
    pub fn harmonics(&self) -> usize {
        self.resolution.angles / 2 + 1
    }

    /// Modal force (N) of each bar at its own angles phi_j = 2 pi j / N, at distance `d0`:
    /// `samples[k][j]`. A cuboid is symmetric under a half turn, so when
    /// `half_turn_symmetry` is on and N is even only the first half turn is computed.
    pub fn angular_samples(&self, d0: f64) -> Result<Vec<Vec<f64>>> {
        self.check_cost(1)?;
        self.samples_at(d0, &AtomicBool::new(false))
    }

    /// As [`Engine::angular_samples`], stopping with [`Error::Interrupted`] soon after
    /// `cancel` is set: each (rotor, angle) task checks it between pieces of at most
    /// [`TASK_INTERACTIONS`] interactions.
    pub fn angular_samples_cancellable(
        &self,
        d0: f64,
        cancel: &AtomicBool,
    ) -> Result<Vec<Vec<f64>>> {
        self.check_cost(1)?;
        self.samples_at(d0, cancel)
    }

    /// The angular samples at `d0` (the cost already checked).
    fn samples_at(&self, d0: f64, cancel: &AtomicBool) -> Result<Vec<Vec<f64>>> {
        self.setup.check_distance(d0)?;
        let n = self.resolution.angles;
        let computed = self.computed_angles();
        let tasks: Vec<(usize, usize)> = computed
            .iter()
            .enumerate()
            .flat_map(|(k, &m)| (0..m).map(move |j| (k, j)))
            .collect();
        let g = self.setup.gravitational_constant;
        let values: Vec<f64> = tasks
            .par_iter()
            .map_init(PointCloud::default, |placed, &(k, j)| {
                if cancel.load(Ordering::Relaxed) {
                    return 0.0;
                }
                let angle = 2.0 * std::f64::consts::PI * j as f64 / n as f64;
                let centre = self.setup.centre(k, d0);
                if self.uses_points(k) {
                    self.kernel_cloud(k)
                        .place_into(angle, Vector3::from(centre), placed);
                    let law = self.yukawa.map(|(whole, _)| whole);
                    let mut total = 0.0;
                    for piece in &self.packed {
                        if cancel.load(Ordering::Relaxed) {
                            return 0.0;
                        }
                        total += kernel::modal_sum_under(piece, placed, law);
                    }
                    g * total
                } else {
                    let newton = self.closed_form_sum(
                        k,
                        centre,
                        super::closed_form::sample_sin_cos(j, n),
                        cancel,
                    );
                    g * (newton + self.yukawa_part_sum(k, angle, centre, placed, cancel))
                }
            })
            .collect();
        if cancel.load(Ordering::Relaxed) {
            return Err(Error::Interrupted);
        }
        if let Some(j) = values.iter().position(|v| !v.is_finite()) {
            return Err(Error::NonFinite(format!(
                "the modal force of {} at d0 = {d0} m is {} (geometry outside the range \
                 the kernel resolves?)",
                self.setup.rotor_label(tasks[j].0),
                values[j]
            )));
        }
        let mut samples = Vec::with_capacity(computed.len());
        let mut start = 0;
        for &m in &computed {
            let own = &values[start..start + m];
            samples.push((0..n).map(|j| own[j % m]).collect());
            start += m;
        }
        Ok(samples)
    }

    /// Coefficients `[k][n]` of each bar's modal force over its own angle at `d0`.
    pub fn bar_coefficients(&self, d0: f64) -> Result<Vec<Vec<Complex64>>> {
        self.bar_coefficients_cancellable(d0, &AtomicBool::new(false))
    }

    /// As [`Engine::bar_coefficients`], stopping soon after `cancel` is set.
    pub fn bar_coefficients_cancellable(
        &self,
        d0: f64,
        cancel: &AtomicBool,
    ) -> Result<Vec<Vec<Complex64>>> {
        self.check_cost(1)?;
        self.coefficients_at(d0, cancel)
    }

    /// The coefficients at `d0` (the cost already checked).
    fn coefficients_at(&self, d0: f64, cancel: &AtomicBool) -> Result<Vec<Vec<Complex64>>> {
        self.samples_at(d0, cancel)?
            .iter()
            .map(|s| harmonics::coefficients(s))
            .collect()
    }

    /// Per-bar coefficients at every distance. Refuses more than [`MAX_DISTANCES`]
    /// distances and work over the budget before computing anything.
    pub fn sweep(&self, distances: &[f64]) -> Result<Sweep> {
        self.sweep_cancellable(distances, &AtomicBool::new(false), |_, _| {
            ControlFlow::Continue(())
        })
    }

    /// As [`Engine::sweep`], with `progress(done, total)` run on the calling thread after
    /// each distance; returning `ControlFlow::Break` stops with [`Error::Interrupted`].
    pub fn sweep_with_progress(
        &self,
        distances: &[f64],
        progress: impl FnMut(usize, usize) -> ControlFlow<()>,
    ) -> Result<Sweep> {
        self.sweep_cancellable(distances, &AtomicBool::new(false), progress)
    }

    /// As [`Engine::sweep_with_progress`], also stopping with [`Error::Interrupted`] within a
    /// task piece (a few ms) of `cancel` being set.
    pub fn sweep_cancellable(
        &self,
        distances: &[f64],
        cancel: &AtomicBool,
        mut progress: impl FnMut(usize, usize) -> ControlFlow<()>,
    ) -> Result<Sweep> {
        self.check_cost(distances.len())?;
        for &d0 in distances {
            self.setup.check_distance(d0)?;
        }
        let mut coefficients = Vec::with_capacity(distances.len());
        for (i, &d0) in distances.iter().enumerate() {
            coefficients.push(self.coefficients_at(d0, cancel)?);
            if progress(i + 1, distances.len()).is_break() {
                return Err(Error::Interrupted);
            }
        }
        Ok(Sweep {
            setup: self.setup.clone(),
            distances: distances.to_vec(),
            coefficients,
            angles: self.resolution.angles,
        })
    }
}

impl Sweep {
    /// A sweep from coefficients computed elsewhere (e.g. one distance's
    /// [`Engine::bar_coefficients`]), for the rotors of `setup`. Refuses shapes that do not
    /// fit: one row per distance, one series per rotor, `angles / 2 + 1` harmonics each, and
    /// a setup that [`Setup::validate`] refuses (a G < 0 would flip every response).
    pub fn new(
        setup: Setup,
        distances: Vec<f64>,
        coefficients: Vec<Vec<Vec<Complex64>>>,
        angles: usize,
    ) -> Result<Self> {
        setup.validate()?;
        let invalid = |field: &str, reason: String| Error::Invalid {
            field: field.into(),
            reason,
        };
        crate::error::check_count("angles", angles, 2, crate::limits::MAX_ANGLES)?;
        for &d0 in &distances {
            crate::error::check_positive("distances", d0, "m")?;
        }
        if let Some(c) = coefficients
            .iter()
            .flatten()
            .flatten()
            .find(|c| !c.is_finite())
        {
            return Err(invalid(
                "coefficients",
                format!("{c} is not finite: every coefficient must be"),
            ));
        }
        if coefficients.len() != distances.len() {
            return Err(invalid(
                "coefficients",
                format!(
                    "{} row(s) for {} distance(s): one per distance",
                    coefficients.len(),
                    distances.len()
                ),
            ));
        }
        let rotors = setup.rotor_count();
        let harmonics = angles / 2 + 1;
        for per_rotor in &coefficients {
            if per_rotor.len() != rotors {
                return Err(invalid(
                    "coefficients",
                    format!(
                        "{} series for the setup's {rotors} rotor(s)",
                        per_rotor.len()
                    ),
                ));
            }
            if let Some(c) = per_rotor.iter().find(|c| c.len() != harmonics) {
                return Err(invalid(
                    "coefficients",
                    format!(
                        "{} harmonic(s) per series: {angles} angles give {harmonics}",
                        c.len()
                    ),
                ));
            }
        }
        Ok(Self {
            setup,
            distances,
            coefficients,
            angles,
        })
    }

    /// The setup the sweep was computed for.
    pub fn setup(&self) -> &Setup {
        &self.setup
    }

    /// Distances d0, m.
    pub fn distances(&self) -> &[f64] {
        &self.distances
    }

    /// `coefficients()[i][k][n]`: distance i, rotor k, harmonic n = 0 ..= angles/2, over the
    /// rotor's own angle (before the 90 deg start and the phase offset), N.
    pub fn coefficients(&self) -> &[Vec<Vec<Complex64>>] {
        &self.coefficients
    }

    /// Angle samples per turn the coefficients come from: harmonics n with 2 n < angles are
    /// resolved (the Nyquist harmonic n = angles / 2 is not).
    pub fn angles(&self) -> usize {
        self.angles
    }

    /// The per-rotor coefficients flattened in row-major order over (distance, rotor,
    /// harmonic n = 0 ..= angles/2).
    pub fn flat_coefficients(&self) -> Vec<Complex64> {
        self.coefficients
            .iter()
            .flat_map(|per_rotor| per_rotor.iter().flat_map(|c| c.iter().copied()))
            .collect()
    }

    /// Total coefficient c_n of `config` at distance index `i`, using the bars' phase offsets.
    pub fn configuration_coefficient(
        &self,
        config: &Configuration,
        i: usize,
        n: usize,
    ) -> Result<Complex64> {
        let per_bar = self.coefficients.get(i).ok_or_else(|| Error::OutOfRange {
            field: "distance index".into(),
            value: i as f64,
            allowed: format!("below {}", self.distances.len()),
        })?;
        // n = angles/2 (the Nyquist harmonic) is kept in `coefficients` but refused here: its
        // DFT bin is real, so it cannot carry a phase, and its amplitude is aliased.
        if n > 0 && 2 * n >= self.angles {
            return Err(harmonic_out_of_range(n, self.angles));
        }
        let a: Vec<Complex64> = per_bar
            .iter()
            .map(|c| {
                c.get(n)
                    .copied()
                    .ok_or_else(|| harmonic_out_of_range(n, self.angles))
            })
            .collect::<Result<_>>()?;
        if config.directions().len() != a.len() {
            return Err(Error::UnknownConfiguration {
                name: config.to_string(),
                reason: format!("the setup has {} bar(s)", a.len()),
            });
        }
        let offsets: Vec<f64> = (0..self.setup.rotor_count())
            .map(|k| self.setup.phase_offset(k))
            .collect();
        Ok(config.combine(n, &a, &offsets))
    }

    /// The detector response to harmonic `n >= 1` of `config` at distance index `i`.
    pub fn response(&self, config: &Configuration, i: usize, n: usize) -> Result<Response> {
        let c = self.configuration_coefficient(config, i, n)?;
        Response::new(
            &self.setup.detector,
            self.setup.gravitational_constant,
            n,
            c,
        )
    }
}
