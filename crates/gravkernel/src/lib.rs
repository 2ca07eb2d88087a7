//! # gravkernel
//!
//! Dynamic Newtonian gravity between rotating transmitter bodies and a resonant beam detector,
//! after Brack et al., *Dynamic gravitational excitation of structural resonances in the hertz
//! regime using two rotating bars* (ETH Zurich). Pure Rust, no Python.
//!
//! Conventions (binding for every part; see `docs/design.md`): x runs along the detector from
//! 0 to L_d, y points from the detector towards the transmitters (the bending direction), z is
//! up. A bar's angle is counted counter-clockwise from +x; at t = 0 every bar points at the
//! detector (phi = 90 deg). Harmonic coefficients follow c_n = (1/N) sum_j F(t_j)
//! e^{-i n Omega t_j}, so F(t) = F_0 + sum_n |F_n| cos(n Omega t + phi_n) with |F_n| = 2 |c_n|.
//! All quantities are SI.
//!
//! ```
//! use gravkernel::{Configuration, Engine, Resolution, Setup};
//!
//! let setup = Setup::paper();
//! let engine = Engine::new(setup.clone(), Resolution::converged())?;
//! let sweep = engine.sweep(&[0.3])?;
//! let config = Configuration::parse("CW-CCW", &setup)?;
//! let response = sweep.response(&config, 0, 2)?;
//! println!("|Gamma| = {:.4e} kg/m^2, v = {:.3e} m/s", response.gamma.norm(), response.velocity.norm());
//! assert!(response.velocity.norm() > 1e-8 && response.velocity.norm() < 1e-6);
//! # Ok::<(), gravkernel::Error>(())
//! ```
//!
//! A time-domain simulator takes each rotor's Fourier series ([`Engine::rotor_series`]) and
//! steps its own model; here the detector's first mode as an SDOF oscillator, semi-implicit
//! Euler, with the rotors spinning up (`examples/time_domain.rs` checks such a loop against
//! [`Sweep::response`]):
//!
//! ```
//! use gravkernel::{Configuration, Engine, Resolution, Setup};
//!
//! let setup = Setup::paper();
//! let engine = Engine::new(setup.clone(), Resolution::converged())?;
//! let series = engine.rotor_series(0.3)?; // one RotorSeries per rotor, cheap to evaluate
//! let config = Configuration::parse("CW-CCW", &setup)?;
//! let beam = &setup.detector;
//! let (m, w0, q) = (beam.modal_mass(), beam.angular_frequency(), beam.quality_factor);
//! let (dt, mut x, mut v, mut turned) = (1e-4, 0.0, 0.0, 0.0);
//! for step in 0..20_000 {
//!     let t = step as f64 * dt;
//!     let omega = 0.5 * w0 * (t / 1.0).min(1.0); // spin up to omega0 / 2 over 1 s
//!     turned += omega * dt;
//!     let force: f64 = config
//!         .directions()
//!         .iter()
//!         .zip(&series)
//!         .map(|(d, s)| s.eval(d.angle(turned)))
//!         .sum();
//!     v += dt * (force / m - w0 / q * v - w0 * w0 * x);
//!     x += dt * v;
//! }
//! assert!(x.is_finite() && x != 0.0 && x.abs() < 1e-9);
//! # Ok::<(), gravkernel::Error>(())
//! ```
//!
//! ## Data flow
//!
//! A [`Setup`] (from [`Setup::paper`], or a TOML file through [`SetupSpec`]) and a
//! [`Resolution`] make an [`Engine`], which builds the detector's quadrature nodes and the
//! rotors' point clouds once. [`Engine::sweep`] computes, for each distance d0 and each rotor,
//! the modal force over one turn and its harmonics (a [`Sweep`] of per-rotor coefficients);
//! every [`Configuration`] follows from them by superposition ([`Sweep::configuration_coefficient`]),
//! and [`Sweep::response`] turns a coefficient into the detector's [`Response`]: Gamma, the
//! velocity at resonance, the displacement and the dissipated power (paper Eq. 2).
//!
//! The folders follow that flow, lowest layer first; each uses only the layers above it in
//! this table (checked by `tests/layout.rs`, so there is no import cycle):
//!
//! | folder | files | what | uses |
//! |---|---|---|---|
//! | [`numerics`] | `quadrature`, `harmonics`, `resolution`, `series`, `power_law` | Gauss-Legendre rules, harmonic coefficients, the [`Resolution`] and the sampling rules of every stage, the power-law fit over d0 | - |
//! | [`geometry`] | `cloud`, `bar`, `cylinder`, `body`, `prism`, `rod` | the rotors, one file per kind of body, and the closed-form cuboid and rod fields | numerics |
//! | [`detector`] | `beam`, `modes`, `spline`, `nodes` | the free-free beam, its mode shapes (analytic or sampled), the quadrature nodes on it | numerics |
//! | `kernel` (its API in [`low_level`]) | `dispatch`, `packed`, `portable`, `x86` | the force kernel: Newton's law between point masses and nodes, projected on the mode | geometry, detector |
//! | [`setup`] | `experiment`, `validation`, `spec`, `conversion`, `toml_file`, `schema` | the experiment and its checks; the setup file, its TOML form and its JSON schema | geometry, detector, numerics |
//! | [`engine`] | `sweep`, `configuration`, `response`, `grid`, `field`, `error_bar`, `precision_guard`, `mirror_fold` | the sweep over distances, configurations by superposition, the detector's response, the response grid | kernel, setup, geometry, detector, numerics |
//! | [`dynamics`] | `oscillator`, `noise`, `jitter`, `modal`, `energy` | phase jitter, higher modes with the suspension, energy flow | engine, setup, detector |
//! | [`error`], [`limits`] | | the error type; the caps and the cost budget | - |
//! | `parallel` ([`with_threads`]), [`cancel`] | `pools`, `iter` | thread pools, or the calling thread without the `parallel` feature; cancellation (Ctrl-C) | limits |
//!
//! Only the SIMD loops (`kernel/x86.rs`, `kernel/x86_yukawa.rs`, `kernel/x86_field.rs`,
//! `kernel/x86_field_yukawa.rs`) may hold `unsafe` code; the crate denies it elsewhere.
//! The flat names re-exported here ([`Engine`], [`Setup`], [`Resolution`], ...) are the API;
//! the folders say where each lives.
//!
//! Complete programs that embed the engine are `examples/embed_table2.rs` (the paper's Table 2)
//! and `examples/time_domain.rs` (rotors on arbitrary speed profiles driving the detector)
//! (`cargo run --release -p gravkernel --example time_domain`); the Python package `gravpy`
//! wraps the same engine.

#![deny(unsafe_code)]

pub mod cancel;
pub mod detector;
pub mod dynamics;
pub mod engine;
pub mod error;
pub mod geometry;
pub(crate) mod kernel;
pub mod limits;
pub mod numerics;
pub(crate) mod parallel;
pub mod setup;

/// The force kernel and the thread pools, for benchmarks, tests and callers that pack their
/// own nodes. The engine's API above is what most programs need; what is here follows the
/// kernel's internals and may change in any release, without the deprecation period the
/// rest of the crate keeps.
///
/// - [`modal_sum`](low_level::modal_sum) is the sum S = sum_n sum_e m_e p_n . (r_e - r_n) /
///   |r_e - r_n|^3 over [`PackedNodes`](low_level::PackedNodes) and a
///   [`PointCloud`], on the fastest path the CPU has; the modal force is
///   G S (paper Eq. 1). [`modal_sum_with`](low_level::modal_sum_with) forces a
///   [`KernelPath`](low_level::KernelPath), and [`modal_sum_reference`](low_level::modal_sum_reference)
///   is the plain double loop the paths are tested against.
/// - [`modal_sum_yukawa`](low_level::modal_sum_yukawa) and its `_with` and `_reference`
///   twins are the same sums under a [`YukawaLaw`](low_level::YukawaLaw), the Newton factor
///   1/r^3 times newton + alpha (1 + r/lambda) e^(-r/lambda); [`exp_neg`](low_level::exp_neg)
///   is the exponential they evaluate (docs/design.md#yukawa-interaction).
/// - [`cached_pool_sizes`](low_level::cached_pool_sizes) shows the pools
///   [`with_threads`] keeps, and [`live_pool_threads`](low_level::live_pool_threads) how many
///   of their threads (and of evicted pools' not yet joined) run (feature `parallel`).
pub mod low_level {
    pub use crate::kernel::{
        exp_neg, exp_neg_with, field_over_g, field_over_g_yukawa, generalised_magnitudes,
        generalised_sums, generalised_sums_with, modal_sum, modal_sum_reference, modal_sum_under,
        modal_sum_with, modal_sum_yukawa, modal_sum_yukawa_reference, modal_sum_yukawa_with,
        KernelPath, PackedNodes, YukawaLaw, EXP_UNDERFLOW, EXP_ZERO, LANES,
    };
    #[cfg(feature = "parallel")]
    pub use crate::parallel::{
        cached_pool_sizes, live_pool_threads, CACHED_POOLS, CACHED_POOL_THREADS,
    };
}

pub use detector::{
    BendingMode, DetectorNodes, FreeFreeBeam, GeneralisedNodes, Mode, ModeFunction, SampledMode,
    TestMass, TestMassShape, RIGID_COORDINATES,
};
pub use engine::DEFAULT_SERIES_TOLERANCE;
pub use engine::{
    all_configurations, all_names, body_field, body_field_limited, body_field_yukawa,
    gravitational_wave_power, BoundedSeries, Configuration, Direction, Engine, ErrorBar,
    FieldLimits, FieldSource, Response, ResponseGrid, Rigid, Suspension, Sweep, SweepGrid,
    TestMassEngine, TestMassResponse, TestMassSweep,
};
pub use error::{Error, Result};
pub use geometry::{Bar, Body, BodyShape, Hole, PointCloud};
pub use num_complex::Complex64;
pub use numerics::{
    fit_power_law, AxisRule, BarModel, BarRule, BodyRule, DetectorModel, DetectorRule, FitMethod,
    InterpolationError, PowerLawFit, Resolution, RotorSeries,
};
pub use parallel::with_threads;
#[cfg(feature = "schema")]
pub use setup::setup_json_schema;
pub use setup::{Setup, SetupSpec, TestMassSetup, Yukawa, G_CODATA_2018};
/// The linear-algebra and complex-number crates of the public signatures (e.g.
/// [`PointCloud::place_into`] takes a `nalgebra::Vector3`), so that an embedder needs no
/// dependency of its own on them, nor has to match their versions.
pub use {nalgebra, num_complex};
