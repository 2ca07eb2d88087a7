//! Energy flow (paper Sec. 3 energy paragraph, App. C): the power the detector dissipates
//! against the gravitational-wave luminosity of the rotors.

use crate::engine::response::{gravitational_wave_power_of_inertia, SPEED_OF_LIGHT};
use crate::engine::{Configuration, Direction, Response};
use crate::error::{check_finite, Result};
use crate::setup::Setup;
use num_complex::Complex64;
use std::f64::consts::FRAC_PI_2;

/// Power balance of one configuration and harmonic.
#[derive(Debug, Clone, PartialEq)]
pub struct EnergyFlow {
    /// Harmonic n (the rotors turn at Omega = omega0 / n).
    pub harmonic: usize,
    /// Rotation angular frequency Omega, rad/s.
    pub rotation_angular_frequency: f64,
    /// Gravitational power delivered to (and dissipated by) the detector at steady state,
    /// P = Q |F_n|^2 / (2 m* omega0), W (Sec. 3).
    pub power: f64,
    /// GW luminosity 32/5 G/c^5 Omega^6 I_z^2 of each rotor (0 for rotors that are off), W.
    pub gw_power_per_rotor: Vec<f64>,
    /// The largest of those: "one of the rotating bars" of App. C, W.
    pub gw_power: f64,
    /// Luminosity of the whole transmitter radiating coherently (its rotating quadrupoles add
    /// as tensors; the rotors are far closer than the 7000 km wavelength), W; `None` when a
    /// turning rotor is not a bar.
    pub gw_power_coherent: Option<f64>,
    /// power / gw_power (App. C: about 1e25).
    pub ratio: f64,
    /// power / gw_power_coherent.
    pub ratio_coherent: Option<f64>,
}

/// Luminosity of all turning bars of `config` at Omega = `omega` radiating as one source (they
/// are far closer together than the 7000 km wavelength, so their quadrupoles add as tensors).
///
/// L = G/(5 c^5) times the mean of (d^3 Q_ij/dt^3)^2 summed over i, j (Q traceless). In the
/// plane, the oscillating part of bar k is Q_xx = -Q_yy = Re(P_k)/2, Q_xy = Im(P_k)/2 with
/// P_k(t) = p_k e^{2 i phi_k(t)} and p_k = sum of m (x + i y)^2 over the bar in its own frame,
/// m_k ((L_k^2 - w_k^2)/12 + (e_x + i e_y)^2) for a cuboid with eccentricity (e_x, e_y).
/// Writing Q_xx = Re(a e^{2 i Omega t}) and Q_xy = Re(b e^{2 i Omega t}), a CCW bar adds
/// u = p e^{2 i phi0}/2 to a and -i u to b, a CW bar v = conj(p) e^{-2 i phi0}/2 to a and i v
/// to b, and L = 64/5 G/c^5 Omega^6 (|a|^2 + |b|^2). For one bar this is the paper's Eq. 5
/// (App. C) with I_z replaced by the exact anisotropy m (L^2 - w^2)/12; bars turning in
/// opposite directions always add as powers, bars turning the same way in phase give four
/// times one bar. `None` when a turning rotor is not a bar.
pub fn coherent_gravitational_wave_power(
    setup: &Setup,
    config: &Configuration,
    omega: f64,
) -> Option<f64> {
    let mut a = Complex64::new(0.0, 0.0);
    let mut b = Complex64::new(0.0, 0.0);
    for (k, d) in config.directions().iter().enumerate() {
        if *d == Direction::Off {
            continue;
        }
        let bar = setup.bars.get(k)?;
        let [ex, ey] = bar.eccentricity;
        let p = bar.mass * (bar.length.powi(2) - bar.width.powi(2)) / 12.0
            + bar.mass * Complex64::new(ex, ey).powi(2);
        let phi0 = FRAC_PI_2 + setup.phase_offset(k);
        match d {
            Direction::Ccw => {
                let u = 0.5 * p * Complex64::from_polar(1.0, 2.0 * phi0);
                a += u;
                b += -Complex64::I * u;
            }
            Direction::Cw => {
                let v = 0.5 * p.conj() * Complex64::from_polar(1.0, -2.0 * phi0);
                a += v;
                b += Complex64::I * v;
            }
            Direction::Off => {}
        }
    }
    let g = setup.gravitational_constant;
    Some(64.0 / 5.0 * g / SPEED_OF_LIGHT.powi(5) * omega.powi(6) * (a.norm_sqr() + b.norm_sqr()))
}

/// The energy balance of `config` at harmonic `harmonic` for the total modal force
/// coefficient `coefficient` (c_n of the first bending mode, N, as a sweep gives it).
pub fn energy_flow(
    setup: &Setup,
    config: &Configuration,
    harmonic: usize,
    coefficient: Complex64,
) -> Result<EnergyFlow> {
    setup.validate()?;
    check_finite("coefficient", coefficient.re, "N")?;
    check_finite("coefficient", coefficient.im, "N")?;
    let response = Response::new(
        &setup.detector,
        setup.gravitational_constant,
        harmonic,
        coefficient,
    )?;
    let omega = setup.detector.angular_frequency() / harmonic as f64;
    let g = setup.gravitational_constant;
    let per_rotor: Vec<f64> = config
        .directions()
        .iter()
        .enumerate()
        .map(|(k, d)| {
            if *d == Direction::Off || k >= setup.rotor_count() {
                0.0
            } else {
                gravitational_wave_power_of_inertia(setup.moment_of_inertia_z(k), omega, g)
            }
        })
        .collect();
    let gw_power = per_rotor.iter().copied().fold(0.0, f64::max);
    let coherent = coherent_gravitational_wave_power(setup, config, omega);
    Ok(EnergyFlow {
        harmonic,
        rotation_angular_frequency: omega,
        power: response.power,
        gw_power_per_rotor: per_rotor,
        gw_power,
        gw_power_coherent: coherent,
        ratio: response.power / gw_power,
        ratio_coherent: coherent.map(|c| response.power / c),
    })
}
