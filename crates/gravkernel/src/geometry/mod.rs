//! Transmitter geometry: the rotating bodies, one file per kind, and the closed-form fields
//! of a cuboid and a rod.
//!
//! Every body reaches the kernel as a [`PointCloud`] in its own frame ([`Bar::point_cloud`],
//! [`Body::point_cloud`]); a bar can instead give its exact field
//! ([`Bar::closed_form_field_over_g`]). Depends on the numerics (the sampling rules) only.

pub mod bar;
pub mod body;
pub mod cloud;
pub mod cylinder;
mod hole_overlap;
mod part_orbits;
mod part_overlap;
pub mod prism;
pub mod rod;
mod sector;

pub use bar::Bar;
pub use body::{Body, BodyShape, MAX_PARTS};
pub use cloud::PointCloud;
pub use cylinder::Hole;
pub use part_orbits::PartOrbit;
pub use prism::Cuboid;
pub use rod::{rod_far_field_over_g, rod_field_over_g, RodFarField, SERIES_MAX_TERMS};

#[cfg(test)]
mod tests;
