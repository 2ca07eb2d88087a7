//! The engine: per-rotor angular series at each distance and their harmonics (a [`Sweep`]),
//! every configuration by superposition, the detector's [`Response`], and the grid of responses
//! over configuration x harmonic x distance that a sweep reports ([`SweepGrid`]).
//!
//! Depends on the kernel, the setup, the geometry, the detector and the numerics.

mod aliasing_tail;
pub mod body_field;
pub mod bounded_series;
mod closed_form;
pub mod configuration;
mod cross_section;
pub mod error_bar;
pub mod field;
pub mod grid;
mod mirror_fold;
pub mod precision_guard;
mod quadrature_indicator;
pub mod response;
pub mod rigid_engine;
mod rigid_error;
mod rigid_orbits;
pub mod rigid_response;
pub mod rotor_forces;
pub mod roundoff;
pub mod sweep;
mod yukawa_part;

pub use body_field::{body_field, body_field_limited, body_field_yukawa, FieldLimits, FieldSource};
pub use bounded_series::{BoundedSeries, DEFAULT_SERIES_TOLERANCE};
pub use configuration::{
    all_configurations, all_names, check_rotor_count, configurations, Configuration, Direction,
};
pub use error_bar::ErrorBar;
pub use field::check_field_points;
pub use grid::{ResponseGrid, SweepGrid};
pub use precision_guard::{precision_verdict, Flagged, Verdict};
pub use response::{
    gravitational_wave_power, gravitational_wave_power_of_inertia, rotor_gravitational_wave_power,
    Response,
};
pub use rigid_engine::{Rigid, TestMassEngine, TestMassSweep};
pub use rigid_response::{Suspension, TestMassResponse};
pub use sweep::{max_harmonic, Engine, Sweep, TASK_INTERACTIONS};

#[cfg(test)]
mod hostile_tests;
#[cfg(test)]
mod limits_tests;
#[cfg(test)]
mod tests;
