//! From a harmonic coefficient of the modal force to what the detector does (docs/design.md#response).

use crate::detector::beam::FreeFreeBeam;
use crate::error::{check_positive, Error, Result};
use crate::geometry::Bar;
use crate::setup::Setup;
use num_complex::Complex64;

/// Speed of light, m/s.
pub const SPEED_OF_LIGHT: f64 = 299_792_458.0;

/// The detector's steady-state response at resonance to one harmonic of the modal force.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Response {
    /// Harmonic n (the bars turn at Omega = omega0 / n).
    pub harmonic: usize,
    /// Coefficient c_n of the modal force, N.
    pub coefficient: Complex64,
    /// Amplitude |F_n| = 2 |c_n|, N.
    pub force_amplitude: f64,
    /// Phase phi_n = arg c_n, rad, with F(t) = ... + |F_n| cos(n Omega t + phi_n).
    pub force_phase: f64,
    /// Gamma = F_n e^{i phi_n} / (G m*), kg/m^2 (paper Eq. 2).
    pub gamma: Complex64,
    /// Complex bending velocity at resonance v_b0 = G Q Gamma / omega0, m/s (paper Eq. 2).
    pub velocity: Complex64,
    /// Displacement amplitude |v_b0| / omega0, m.
    pub displacement_amplitude: f64,
    /// Power dissipated at steady state, P = Q |F_n|^2 / (2 m* omega0), W.
    pub power: f64,
}

impl Response {
    /// The response of `beam` to coefficient `c` of harmonic `n >= 1`, with constant `g`.
    pub fn new(beam: &FreeFreeBeam, g: f64, n: usize, c: Complex64) -> Result<Self> {
        // A G < 0 would flip Gamma's sign (issue 23, item 5).
        check_positive("gravitational_constant", g, "m^3 kg^-1 s^-2")?;
        if n == 0 {
            return Err(Error::OutOfRange {
                field: "harmonic".into(),
                value: 0.0,
                allowed: "an integer >= 1 (n = 0 is the static pull, which drives no resonance)"
                    .into(),
            });
        }
        let m_star = beam.modal_mass();
        let omega0 = beam.angular_frequency();
        let q = beam.quality_factor;
        let force = 2.0 * c;
        let gamma = force / (g * m_star);
        let velocity = gamma * (g * q / omega0);
        let power = q * force.norm_sqr() / (2.0 * m_star * omega0);
        if !(gamma.norm().is_finite() && velocity.norm().is_finite() && power.is_finite()) {
            return Err(Error::NonFinite(format!(
                "the response to harmonic {n} overflows (|F_n| = {:e} N): are the masses and \
                 sizes physical?",
                force.norm()
            )));
        }
        Ok(Self {
            harmonic: n,
            coefficient: c,
            force_amplitude: force.norm(),
            force_phase: c.arg(),
            gamma,
            velocity,
            displacement_amplitude: velocity.norm() / omega0,
            power,
        })
    }
}

/// Gravitational-wave luminosity of a bar turning at `omega` (rad/s),
/// L = 32/5 G/c^5 Omega^6 I_z^2 (paper App. C, Eq. 5).
pub fn gravitational_wave_power(bar: &Bar, omega: f64, g: f64) -> f64 {
    gravitational_wave_power_of_inertia(bar.moment_of_inertia_z(), omega, g)
}

/// The same luminosity for any rotor of z-moment of inertia `i_z` (kg m^2).
pub fn gravitational_wave_power_of_inertia(i_z: f64, omega: f64, g: f64) -> f64 {
    32.0 / 5.0 * g / SPEED_OF_LIGHT.powi(5) * omega.powi(6) * i_z.powi(2)
}

/// The luminosity of rotor `index` of `setup` (bars first, then bodies) turning at `omega`
/// (rad/s), from its z-moment of inertia (paper App. C, Eq. 5). Errors name `bar` (the index)
/// and `omega`.
pub fn rotor_gravitational_wave_power(setup: &Setup, index: usize, omega: f64) -> Result<f64> {
    setup.validate()?;
    let rotors = setup.rotor_count();
    if index >= rotors {
        return Err(Error::OutOfRange {
            field: "bar".into(),
            value: index as f64,
            allowed: format!(
                "a rotor index below {rotors} (the setup has {rotors} rotor(s), numbered from 0)"
            ),
        });
    }
    check_positive("omega", omega, "rad/s")?;
    Ok(gravitational_wave_power_of_inertia(
        setup.moment_of_inertia_z(index),
        omega,
        setup.gravitational_constant,
    ))
}
