//! The excitation phase noise of a jitter simulation: kinds of noise, and deterministic
//! normal samples for a seed (xoshiro256** seeded by SplitMix64, Box-Muller normals).

use crate::error::{check_positive, Error, Result};
use rand_xoshiro::rand_core::{Rng, SeedableRng};
use std::f64::consts::TAU;

/// The traits the generator is seeded and drawn through (`SeedableRng::seed_from_u64`,
/// `Rng`), so that a caller needs no dependency of its own on `rand_core`.
pub use rand_xoshiro::rand_core;
/// The xoshiro256** generator of Blackman and Vigna (2018) from `rand_xoshiro`, seeded
/// through SplitMix64 by `SeedableRng::seed_from_u64`: small, fast, statistically strong
/// (passes BigCrush) and fully deterministic for a seed, so a jitter simulation is
/// reproducible bit for bit on every platform. Not for cryptography. The streams of the
/// hand-written generator it replaces are pinned by the tests.
pub use rand_xoshiro::Xoshiro256StarStar;

/// Uniform in [0, 1) with the top 53 bits of one 64-bit output.
pub fn uniform(rng: &mut Xoshiro256StarStar) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// Standard normal samples by the Box-Muller transform (both outputs of each pair are used).
///
/// Written out rather than taken from `rand_distr`: its normal sampler (a ziggurat) would give
/// other streams, and may change them between versions, so a seed would no longer reproduce
/// the runs made with it.
#[derive(Debug, Clone, PartialEq)]
pub struct NormalSampler {
    rng: Xoshiro256StarStar,
    spare: Option<f64>,
}

impl NormalSampler {
    /// Samples for `seed`.
    pub fn new(seed: u64) -> Self {
        Self {
            rng: Xoshiro256StarStar::seed_from_u64(seed),
            spare: None,
        }
    }

    /// Next N(0, 1) sample.
    pub fn sample(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        // u1 in (0, 1] so that ln(u1) is finite.
        let u1 = 1.0 - uniform(&mut self.rng);
        let u2 = uniform(&mut self.rng);
        let r = (-2.0 * u1.ln()).sqrt();
        let (s, c) = (TAU * u2).sin_cos();
        self.spare = Some(r * s);
        r * c
    }
}

/// The excitation phase J_p(t), sampled once per step and held over it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PhaseNoise {
    /// White: independent Gaussian samples of standard deviation `rms` (band-limited by the
    /// step: its one-sided bandwidth is 1/(2 dt)).
    White,
    /// Coloured, first-order low-pass (Ornstein-Uhlenbeck): stationary RMS `rms`,
    /// autocorrelation e^{-|t|/correlation_time}; exact AR(1) discretisation, started from
    /// its stationary distribution.
    LowPass {
        /// Correlation time, s.
        correlation_time: f64,
    },
    /// Random walk (Wiener phase drift) from J = 0: J(t + T) - J(t) has standard deviation
    /// rms sqrt(T / time_scale). Not stationary: the detector phase follows the drift.
    RandomWalk {
        /// Time over which the RMS drift reaches `rms`, s.
        time_scale: f64,
    },
    /// Deterministic sinusoidal modulation J = sqrt(2) rms sin(2 pi f t) (RMS `rms`),
    /// sampled at the middle of each step: measures the transfer function at f.
    Sine {
        /// Modulation frequency f, Hz.
        frequency: f64,
    },
}

impl PhaseNoise {
    /// The noise kind called `name` (`white`, `lowpass`, `randomwalk`, `sine`), with its
    /// parameter (`correlation_time` / `time_scale` in s, or the frequency in Hz for `sine`).
    pub fn named(name: &str, parameter: Option<f64>) -> Result<Self> {
        let need = |field: &str, unit: &str| -> Result<f64> {
            let v = parameter.ok_or_else(|| Error::Missing {
                field: field.into(),
                requirement: format!("given for this noise, > 0 {unit}"),
            })?;
            check_positive(field, v, unit)?;
            Ok(v)
        };
        match name {
            "white" => Ok(PhaseNoise::White),
            "lowpass" => Ok(PhaseNoise::LowPass {
                correlation_time: need("correlation_time", "s")?,
            }),
            "randomwalk" => Ok(PhaseNoise::RandomWalk {
                time_scale: need("correlation_time", "s")?,
            }),
            "sine" => Ok(PhaseNoise::Sine {
                frequency: need("modulation_frequency", "Hz")?,
            }),
            _ => Err(Error::Invalid {
                field: "noise".into(),
                reason: format!("'{name}' is not one of white, lowpass, randomwalk, sine"),
            }),
        }
    }

    pub(super) fn validate(&self) -> Result<()> {
        match *self {
            PhaseNoise::White => Ok(()),
            PhaseNoise::LowPass { correlation_time } => {
                check_positive("correlation_time", correlation_time, "s")
            }
            PhaseNoise::RandomWalk { time_scale } => {
                check_positive("correlation_time", time_scale, "s")
            }
            PhaseNoise::Sine { frequency } => {
                check_positive("modulation_frequency", frequency, "Hz")
            }
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub(super) struct NoiseState {
    kind: PhaseNoise,
    rms: f64,
    step: f64,
    normal: NormalSampler,
    value: f64,
    coefficient: f64,
    innovation: f64,
}

impl NoiseState {
    pub(super) fn new(kind: PhaseNoise, rms: f64, step: f64, seed: u64) -> Self {
        let mut normal = NormalSampler::new(seed);
        let (value, coefficient, innovation) = match kind {
            // Exact AR(1) form of the Ornstein-Uhlenbeck process, stationary from the start.
            PhaseNoise::LowPass { correlation_time } => {
                let rho = (-step / correlation_time).exp();
                let innovation = rms * (-(-2.0 * step / correlation_time).exp_m1()).sqrt();
                (rms * normal.sample(), rho, innovation)
            }
            PhaseNoise::RandomWalk { time_scale } => (0.0, 1.0, rms * (step / time_scale).sqrt()),
            _ => (0.0, 0.0, 0.0),
        };
        Self {
            kind,
            rms,
            step,
            normal,
            value,
            coefficient,
            innovation,
        }
    }

    /// The phase held over step `k`.
    pub(super) fn sample(&mut self, k: u64) -> f64 {
        match self.kind {
            PhaseNoise::White => self.rms * self.normal.sample(),
            PhaseNoise::Sine { frequency } => {
                std::f64::consts::SQRT_2
                    * self.rms
                    * (TAU * frequency * (k as f64 + 0.5) * self.step).sin()
            }
            PhaseNoise::LowPass { .. } | PhaseNoise::RandomWalk { .. } => {
                let j = self.value;
                self.value = self.coefficient * self.value + self.innovation * self.normal.sample();
                j
            }
        }
    }
}
