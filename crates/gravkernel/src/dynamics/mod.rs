//! Detector dynamics: phase jitter, higher modes with the suspension, and energy flow.
//!
//! The paper argues three things about its detector with numbers; this folder lets a user check
//! each of them for their own setup.
//!
//! 1. **Phase jitter** (paper Sec. "Dynamic influence of phase jitter", Eq. for
//!    Delta phi(omega)): the detector, a single-degree-of-freedom (SDOF) oscillator driven at
//!    resonance by F0 cos(omega0 t + J_p(t)), passes excitation phase noise to its own phase
//!    through the first-order low-pass H(omega) = omega0 / (2 Q i omega + omega0), cut-off
//!    omega_c = omega0 / (2Q) (about 0.48 mHz, time constant tau = 2Q/omega0, about 5.5 min).
//!    [`phase_transfer`] evaluates H; [`JitterSimulator`] integrates the oscillator's complex
//!    envelope exactly over hours of detector time (its derivation is in [`jitter`]).
//! 2. **Higher modes and suspension** (paper App. B "Numerical model"): [`ModalModel`]
//!    superposes the first three in-plane bending modes and the two rigid-body modes, each with
//!    its own Q (paper: Q1 = 45000, Q2 = 381, Q3 = 5150, Q_rb = 2900), plus two springs at the
//!    nodes of mode 1 whose stiffness gives the measured 858.3 mHz pendulum. At the excitation
//!    frequency it reports each mode's response at the three laser positions and the error the
//!    higher modes make in the bending amplitude extracted as the paper does (Sec. 3: a
//!    three-point linear combination that assumes the shape U_b1 plus the two rigid motions).
//! 3. **Energy flow** (Sec. 3 energy paragraph, App. C): [`energy_flow`] gives the power the
//!    detector dissipates at steady state, P = Q |F_n|^2 / (2 m* omega0) (docs/design.md#response), the
//!    gravitational-wave luminosity of each rotor, 32/5 G/c^5 Omega^6 I_z^2 (App. C, Eq. 5),
//!    the coherent luminosity of the whole transmitter, and their ratios.
//!
//!
//! Files: [`oscillator`] (one mode as a damped oscillator, the phase transfer function),
//! [`noise`] (the seeded phase noise), [`jitter`] (the exact envelope simulation), [`modal`]
//! (higher modes and the suspension) and [`energy`] (the power balance). Depends on the engine
//! (its responses and configurations), the setup and the detector.

pub mod energy;
pub mod jitter;
pub mod modal;
pub mod noise;
pub mod oscillator;

pub use energy::{coherent_gravitational_wave_power, energy_flow, EnergyFlow};
pub use jitter::{
    jitter_theory, simulate_jitter, JitterRun, JitterSimulator, JitterSpec, JitterStats,
    JitterTheory, JitterTrace, RunningStats, CANCEL_CHECK_STEPS, MAX_JITTER_STEPS,
    MAX_TRACE_SAMPLES,
};
pub use modal::{
    first_mode_nodes, modal_report, ModalModel, ModalReport, ModalResponse, ModalSpec, NaturalMode,
    MODE_NAMES, PAPER_PENDULUM_FREQUENCY, PAPER_QUALITY_FACTORS,
};
pub use noise::{rand_core, uniform, NormalSampler, PhaseNoise, Xoshiro256StarStar};
pub use oscillator::{phase_transfer, phase_transfer_curve, Oscillator};

#[cfg(test)]
mod tests;
