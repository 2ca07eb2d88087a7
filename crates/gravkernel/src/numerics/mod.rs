//! Numerics shared by every stage: Gauss-Legendre rules, the FFT to harmonic coefficients, the
//! [`Resolution`] that sets how finely each stage is sampled, and the power-law fit of results
//! over distance.
//!
//! The bottom layer of the pipeline: it depends on nothing in the crate but the error type.

pub mod harmonics;
pub mod power_law;
pub mod quadrature;
pub mod resolution;
pub mod series;
pub mod series_error;

pub use power_law::{fit_power_law, FitMethod, PowerLawFit};
pub use quadrature::AxisRule;
pub use resolution::{BarModel, BarRule, BodyRule, DetectorModel, DetectorRule, Resolution};
pub use series::RotorSeries;
pub use series_error::InterpolationError;

#[cfg(test)]
mod series_tests;
#[cfg(test)]
mod tests;
