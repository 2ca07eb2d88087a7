//! Physics tests of gravkernel, through its public API only.
//!
//! Every test here checks a property that follows from the physics (docs/design.md#physics, the paper
//! `two-rotating-bars.tex`), not a snapshot of the engine's output, and would fail if that
//! physics were implemented wrongly:
//!
//! 1. `exactness`: quadrature exactness: a uniform field or a uniform gradient does no work on
//!    the mode;
//! 2. `symmetry`: symmetries of the paper's setup with two identical bars (App. A), and the
//!    configuration superposition against a time series built directly from the definitions
//!    (docs/design.md#conventions, #harmonics);
//! 3. `mirrors`: mirror symmetries x -> L - x and z -> -z of an asymmetric setup;
//! 4. `limits`: analytic limits: a point mass on the line model and on the 3D model
//!    (independent integrals), and the far-field distance law;
//! 5. `paper_numbers`: the paper's published numbers (docs/design.md#reference-numbers);
//! 6. `convergence`: convergence of `Resolution::converged()` to 1e-4 in Gamma, and agreement
//!    with the exact prism field;
//! 7. `fast_kernel`: the fast kernel against the reference double loop, and thread-count
//!    independence;
//! 8. `bad_input`: bad input is refused with errors that name the field, and never panics;
//! 9. `test_mass`, `test_mass_symmetry`, `test_mass_inputs`, `test_mass_parts`: the rigid test
//!    mass: the LIGO and
//!    Virgo calibrators' published numbers, the leading-order quadrupole, the shell theorem,
//!    Newton's third law, the torque as the moment of the force density, mirror and rotation
//!    symmetries, the suspended response, and bad setup files refused.
//!
//! `support` holds the helpers and fixtures they share. Run with
//! `cargo test --release --test physics -- --nocapture` to see the printed values.

#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

mod bad_input;
mod body_field;
mod convergence;
mod embedding;
mod exactness;
mod fast_kernel;
mod limits;
mod mirrors;
mod paper_numbers;
mod support;
mod symmetry;
mod test_mass;
mod test_mass_inputs;
mod test_mass_parts;
mod test_mass_symmetry;
mod yukawa;
mod yukawa_kernel;
