//! The response of a suspended rigid test mass to the harmonics of a rotor's force and torque
//! (docs/design.md#rigid-test-masses, "response").
//!
//! Above its pendulum resonance a suspended mirror moves nearly as a free mass. Along each
//! axis x_n = F_n / (M (w0^2 - w^2 + i w w0 / Q)) at w = 2 pi n f_rot, with w0 = 0 for a free
//! mass; the angles are those of the free body, theta_n = -tau_n / (I w^2), I the principal
//! moment that follows from the shape; the strain of an arm of length L is h = x / L.

use super::rigid_engine::Rigid;
use crate::detector::TestMass;
use crate::error::{check_positive, Error, Result};
use num_complex::Complex64;

/// A pendulum suspension along the translations: its resonance and Q.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Suspension {
    /// Pendulum resonance f0, Hz; 0 for a free mass.
    pub resonance_frequency: f64,
    /// Quality factor of the resonance (infinite: undamped).
    pub quality_factor: f64,
}

impl Suspension {
    /// A free mass.
    pub const FREE: Suspension = Suspension {
        resonance_frequency: 0.0,
        quality_factor: f64::INFINITY,
    };

    /// Checks the fields; errors name `pendulum_frequency` and `quality_factor`.
    pub fn validate(&self) -> Result<()> {
        if !(self.resonance_frequency.is_finite() && self.resonance_frequency >= 0.0) {
            return Err(Error::OutOfRange {
                field: "pendulum_frequency".into(),
                value: self.resonance_frequency,
                allowed: "finite and >= 0 Hz (0: a free mass)".into(),
            });
        }
        if self.quality_factor.is_nan() || self.quality_factor <= 0.0 {
            return Err(Error::OutOfRange {
                field: "quality_factor".into(),
                value: self.quality_factor,
                allowed: "> 0 (inf: undamped)".into(),
            });
        }
        Ok(())
    }
}

/// The motion of the test mass at one harmonic, as complex coefficients on the convention of
/// the force's (the amplitude of each is twice its modulus).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TestMassResponse {
    /// Displacement along x, y, z, m.
    pub displacement: [Complex64; 3],
    /// Rotation about x, y, z, rad.
    pub angle: [Complex64; 3],
}

impl TestMassResponse {
    /// The response to the coefficients `c` (force, then torque) of harmonic `n >= 1` of a
    /// rotor turning at `rotor_frequency` (Hz), for `test_mass` on `suspension`.
    pub fn new(
        test_mass: &TestMass,
        c: &Rigid<Complex64>,
        n: usize,
        rotor_frequency: f64,
        suspension: Suspension,
    ) -> Result<Self> {
        check_positive("rotor_frequency", rotor_frequency, "Hz")?;
        suspension.validate()?;
        if n == 0 {
            return Err(Error::OutOfRange {
                field: "harmonic".into(),
                value: 0.0,
                allowed: "at least 1 (a static force moves no suspended mass at n f_rot)".into(),
            });
        }
        let w = 2.0 * std::f64::consts::PI * n as f64 * rotor_frequency;
        let w0 = 2.0 * std::f64::consts::PI * suspension.resonance_frequency;
        let damping = if suspension.quality_factor.is_infinite() {
            0.0
        } else {
            w * w0 / suspension.quality_factor
        };
        let translation = Complex64::new(w0 * w0 - w * w, damping) * test_mass.mass;
        if translation.norm() == 0.0 {
            return Err(Error::OutOfRange {
                field: "rotor_frequency".into(),
                value: rotor_frequency,
                allowed: format!(
                    "such that n f_rot is not the undamped resonance {} Hz",
                    suspension.resonance_frequency
                ),
            });
        }
        let inertia = test_mass.moments_of_inertia();
        let response = Self {
            displacement: std::array::from_fn(|a| c[a] / translation),
            angle: std::array::from_fn(|a| -c[3 + a] / (inertia[a] * w * w)),
        };
        // An extreme frequency overflows (or underflows) w^2: refuse it rather than return
        // inf or NaN.
        let finite = |v: &Complex64| v.re.is_finite() && v.im.is_finite();
        if !(response.displacement.iter().all(finite) && response.angle.iter().all(finite)) {
            return Err(Error::OutOfRange {
                field: "rotor_frequency".into(),
                value: rotor_frequency,
                allowed: "such that the response at n f_rot is finite".into(),
            });
        }
        Ok(response)
    }

    /// Strain h = x / L of an arm of length `arm_length` (m) along the sensing axis x.
    pub fn strain(&self, arm_length: f64) -> Result<Complex64> {
        check_positive("arm_length", arm_length, "m")?;
        let h = self.displacement[0] / arm_length;
        if !(h.re.is_finite() && h.im.is_finite()) {
            return Err(Error::OutOfRange {
                field: "arm_length".into(),
                value: arm_length,
                allowed: "such that the strain x / L is finite".into(),
            });
        }
        Ok(h)
    }
}
