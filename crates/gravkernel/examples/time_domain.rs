//! A time-domain simulator on gravkernel: the two rotors of the paper's setup on arbitrary
//! speed profiles drive the detector's first bending mode, an SDOF oscillator
//! m* (x'' + (omega0 / Q) x' + omega0^2 x) = F(t) (docs/design.md#response), stepped by RK4 with
//! the force from each rotor's Fourier series ([`Engine::rotor_series`]).
//!
//! Three profiles: a spin-up ramp to omega0 / 2, two slightly different speeds that beat, and
//! speed jitter. Once the speeds are constant the harmonic steady state applies: the example
//! checks the simulated motion against it, sum over rotors and harmonics of
//! Re(w_n c_n e^{i n phi_k(t)} H(n Omega_k)), and the n = 2 amplitude and phase against
//! [`Sweep::response`]; it exits non-zero on a disagreement over 1e-4. The Q is lowered to 50
//! so that the steady state comes within seconds (tau = 2 Q / omega0 = 0.37 s).
//!
//! `cargo run --release -p gravkernel --example time_domain`

use gravkernel::dynamics::rand_core::SeedableRng;
use gravkernel::dynamics::{uniform, Xoshiro256StarStar};
use gravkernel::{Complex64, Configuration, Engine, Resolution, RotorSeries, Setup};
use std::f64::consts::TAU;
use std::process::ExitCode;

/// Relative agreement required where the harmonic steady state applies.
const TOLERANCE: f64 = 1e-4;

/// A rotor's turned angle theta(t) (rad, >= 0 forwards) and its speed dtheta/dt.
type Profile = Box<dyn Fn(f64) -> (f64, f64)>;

/// The SDOF detector and the rotors that drive it.
struct Drive<'a> {
    series: &'a [RotorSeries],
    config: &'a Configuration,
    m_star: f64,
    omega0: f64,
    q: f64,
}

impl Drive<'_> {
    /// The modal force at time t, N: each rotor's series at its absolute angle.
    fn force(&self, profiles: &[Profile], t: f64) -> f64 {
        let directions = self.config.directions();
        (0..self.series.len())
            .map(|k| self.series[k].eval(directions[k].angle(profiles[k](t).0)))
            .sum()
    }

    /// x(t) sampled every `step` from rest over `duration` s (RK4).
    fn simulate(&self, profiles: &[Profile], step: f64, duration: f64) -> Vec<f64> {
        let (w0, m) = (self.omega0, self.m_star);
        let accel =
            |t: f64, x: f64, v: f64| self.force(profiles, t) / m - w0 / self.q * v - w0 * w0 * x;
        let (mut x, mut v) = (0.0, 0.0);
        let steps = (duration / step).round() as usize;
        let mut out = Vec::with_capacity(steps + 1);
        out.push(x);
        for i in 0..steps {
            let t = i as f64 * step;
            let (k1x, k1v) = (v, accel(t, x, v));
            let (k2x, k2v) = (
                v + 0.5 * step * k1v,
                accel(t + 0.5 * step, x + 0.5 * step * k1x, v + 0.5 * step * k1v),
            );
            let (k3x, k3v) = (
                v + 0.5 * step * k2v,
                accel(t + 0.5 * step, x + 0.5 * step * k2x, v + 0.5 * step * k2v),
            );
            let (k4x, k4v) = (
                v + step * k3v,
                accel(t + step, x + step * k3x, v + step * k3v),
            );
            x += step / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
            v += step / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
            out.push(x);
        }
        out
    }

    /// The harmonic steady state at time t for rotors at constant speed: each harmonic of each
    /// rotor's series through the SDOF transfer function H(w) = 1 / (m* (w0^2 - w^2 + i w w0 / Q)).
    fn steady_state(&self, profiles: &[Profile], t: f64) -> f64 {
        let directions = self.config.directions();
        let mut x = 0.0;
        for (k, s) in self.series.iter().enumerate() {
            let (turned, speed) = profiles[k](t);
            let phi = directions[k].angle(turned);
            let rate = directions[k].sign() * speed;
            for (n, c) in s.coefficients().iter().enumerate() {
                let w = if n == 0 || 2 * n == s.samples() {
                    1.0
                } else {
                    2.0
                };
                let omega = n as f64 * rate;
                let h = 1.0
                    / (self.m_star
                        * Complex64::new(
                            self.omega0.powi(2) - omega * omega,
                            omega * self.omega0 / self.q,
                        ));
                x += (w * c * Complex64::from_polar(1.0, n as f64 * phi) * h).re;
            }
        }
        x
    }
}

/// The worst |x - x_ss| over `window` s at the end of `x`, relative to the largest |x_ss|.
fn steady_error(drive: &Drive, profiles: &[Profile], x: &[f64], step: f64, window: f64) -> f64 {
    let last = x.len() - 1;
    let count = ((window / step) as usize).min(last);
    let (mut worst, mut peak): (f64, f64) = (0.0, 0.0);
    for (i, xi) in x.iter().enumerate().skip(last - count) {
        let xs = drive.steady_state(profiles, i as f64 * step);
        worst = worst.max((xi - xs).abs());
        peak = peak.max(xs.abs());
    }
    worst / peak
}

fn main() -> ExitCode {
    match run() {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::FAILURE,
        Err(e) => {
            eprintln!("time_domain: {e}");
            ExitCode::from(2)
        }
    }
}

fn run() -> gravkernel::Result<bool> {
    let mut setup = Setup::paper();
    setup.detector.quality_factor = 50.0;
    let d0 = 0.3;
    let engine = Engine::new(setup.clone(), Resolution::converged())?;
    let series = engine.rotor_series(d0)?;
    let config = Configuration::parse("CW-CCW", &setup)?;
    let beam = &setup.detector;
    let drive = Drive {
        series: &series,
        config: &config,
        m_star: beam.modal_mass(),
        omega0: beam.angular_frequency(),
        q: beam.quality_factor,
    };
    let omega = drive.omega0 / 2.0;
    let step = TAU / drive.omega0 / 256.0;
    // Measured over a whole number of turns, so that every harmonic but n = 2 projects out.
    let window = 20.0 * TAU / omega;
    let duration = 12.0;
    let mut ok = true;
    let mut check = |what: &str, err: f64| {
        let pass = err.is_finite() && err < TOLERANCE;
        println!(
            "{what:<58} {err:.2e} {}",
            if pass { "ok" } else { "FAILED" }
        );
        ok &= pass;
    };

    // 1. Constant speed from t = 0, and the harmonic path's response.
    let constant: Vec<Profile> = (0..2)
        .map(|_| Box::new(move |t: f64| (omega * t, omega)) as Profile)
        .collect();
    let x = drive.simulate(&constant, step, duration);
    check(
        "constant speed vs the harmonic steady state",
        steady_error(&drive, &constant, &x, step, window),
    );
    let sweep = engine.sweep(&[d0])?;
    let response = sweep.response(&config, 0, 2)?;
    let count = (window / step).round() as usize;
    let last = x.len() - 1;
    // X_2 = (2 / T) integral of x e^{-2 i Omega t}, by the trapezoidal rule over whole periods.
    let x2: Complex64 = (last - count..last)
        .map(|i| x[i] * Complex64::from_polar(1.0, -2.0 * omega * i as f64 * step))
        .sum::<Complex64>()
        * (2.0 / count as f64);
    let velocity = Complex64::i() * drive.omega0 * x2;
    check(
        "n = 2 velocity (amplitude and phase) vs Sweep::response",
        (velocity - response.velocity).norm() / response.velocity.norm(),
    );
    println!(
        "  |v| = {:.6e} m/s (time domain), {:.6e} m/s (Sweep::response)",
        velocity.norm(),
        response.velocity.norm()
    );

    // 2. A spin-up ramp from rest to omega over 2 s, then constant speed.
    let ramp = 2.0;
    let spin_up = move |t: f64| {
        if t < ramp {
            (0.5 * omega * t * t / ramp, omega * t / ramp)
        } else {
            (omega * (t - 0.5 * ramp), omega)
        }
    };
    let ramped: Vec<Profile> = (0..2).map(|_| Box::new(spin_up) as Profile).collect();
    let x = drive.simulate(&ramped, step, duration);
    check(
        "spin-up ramp, after it: vs the harmonic steady state",
        steady_error(&drive, &ramped, &x, step, window),
    );

    // 3. Two slightly different speeds: the n = 2 response beats at 2 x 0.4 rad/s.
    let beat = 0.4;
    let beat_period = TAU / (2.0 * beat);
    let beating: Vec<Profile> = vec![
        Box::new(move |t: f64| (omega * t, omega)),
        Box::new(move |t: f64| ((omega + beat) * t, omega + beat)),
    ];
    let x = drive.simulate(&beating, step, 10.0 + beat_period);
    check(
        "beating speeds vs the two-frequency steady state",
        steady_error(&drive, &beating, &x, step, beat_period),
    );
    let tail = &x[x.len() - (beat_period / step) as usize..];
    let (lo, hi) = envelope(tail, (TAU / omega / step) as usize);
    println!("  beat envelope {lo:.3e} .. {hi:.3e} m");

    // 4. Speed jitter: a sum of eight random slow modulations of 5e-4 relative amplitude each;
    // there is no steady state, so only the peak displacement is compared with the steady
    // amplitude (within a few per cent: the jitter lowers it, the other harmonics add a little).
    let mut rng = Xoshiro256StarStar::seed_from_u64(7);
    let terms: Vec<(f64, f64, f64)> = (0..8)
        .map(|_| {
            (
                5e-4 * omega,
                0.5 + 4.0 * uniform(&mut rng),
                TAU * uniform(&mut rng),
            )
        })
        .collect();
    let jitter = move |t: f64| {
        let (mut turned, mut speed) = (omega * t, omega);
        for &(a, nu, psi) in &terms {
            turned += a / nu * ((nu * t + psi).sin() - psi.sin());
            speed += a * (nu * t + psi).cos();
        }
        (turned, speed)
    };
    let jittered: Vec<Profile> = vec![Box::new(jitter), Box::new(move |t: f64| (omega * t, omega))];
    let x = drive.simulate(&jittered, step, duration);
    let tail = &x[x.len() - count..];
    let amplitude = tail.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
    let ratio = amplitude / response.displacement_amplitude;
    let pass = ratio.is_finite() && (0.8..1.02).contains(&ratio);
    println!(
        "{:<58} {ratio:.4} {}",
        "jitter: peak displacement / steady amplitude",
        if pass { "ok" } else { "FAILED" }
    );
    ok &= pass;
    Ok(ok)
}

/// The smallest and largest peak |x| over windows of `period` samples.
fn envelope(x: &[f64], period: usize) -> (f64, f64) {
    let peaks: Vec<f64> = x
        .chunks(period.max(1))
        .map(|c| c.iter().fold(0.0_f64, |a, v| a.max(v.abs())))
        .collect();
    (
        peaks.iter().copied().fold(f64::INFINITY, f64::min),
        peaks.iter().copied().fold(0.0, f64::max),
    )
}
