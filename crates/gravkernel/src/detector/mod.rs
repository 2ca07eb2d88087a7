//! The detector as generalised coordinates: the free-free beam with its mode shapes, and the
//! rigid test mass with its six motions, each with the quadrature nodes that turn a
//! gravitational field into generalised force (docs/design.md#detector-and-modes,
//! docs/design.md#rigid-test-masses).
//!
//! Depends on the numerics (the detector's sampling rule) only.

pub mod beam;
pub mod coordinates;
pub mod modes;
pub mod nodes;
pub mod spline;
pub mod test_mass;

pub use beam::{BendingMode, FreeFreeBeam, FREE_FREE_BETAS};
pub use coordinates::GeneralisedNodes;
pub use modes::{Mode, ModeFunction};
pub use nodes::DetectorNodes;
pub use spline::SampledMode;
pub use test_mass::{TestMass, TestMassShape, RIGID_COORDINATES};

#[cfg(test)]
mod tests;
