//! The setup: the experiment ([`Setup`]), its checks, and the setup file that describes it
//! (the [`SetupSpec`] tables, their TOML form and their JSON schema).
//!
//! Depends on the geometry, the detector and the numerics.

pub mod conversion;
pub mod experiment;
#[cfg(feature = "schema")]
pub mod schema;
pub mod spec;
pub mod test_mass_setup;
#[cfg(feature = "serde")]
pub mod toml_file;
pub mod validation;
pub mod yukawa;

pub use experiment::{Setup, G_CODATA_2018};
#[cfg(feature = "schema")]
pub use schema::setup_json_schema;
pub use spec::{BarSpec, BodySpec, DetectorSpec, HoleSpec, SetupSpec, YukawaSpec};
pub use test_mass_setup::TestMassSetup;
pub use yukawa::Yukawa;

#[cfg(test)]
mod tests;
