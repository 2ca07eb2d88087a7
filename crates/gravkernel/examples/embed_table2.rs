//! gravkernel embedded in a plain Rust program: Table-2-style |Gamma| of the paper's setup at
//! a few distances, for every configuration and n = 2 and 4, with the power-law exponent a of
//! |Gamma| ~ gamma / d0^a from a log-log least-squares slope.
//!
//! ```text
//! cargo run --release -p gravkernel --example embed_table2
//! ```
//!
//! The paper's Table 2 fits the law by nonlinear least squares on the linear scale (MATLAB
//! `power1`, `gravpy table2`); a log-log slope weights the far distances more and gives
//! exponents that differ by a few hundredths. No fitting crate is needed for it.

use gravkernel::{all_names, Configuration, Engine, Resolution, Setup};

/// The paper's Table 2 exponents (n = 2, n = 4); the single-bar column applies to all four
/// single-bar configurations.
fn paper_exponents(config: &str) -> (f64, f64) {
    match config {
        "CCW-CCW" | "CW-CW" => (4.65, 5.78),
        _ => (4.35, 5.83),
    }
}

/// Least-squares slope of y over x.
fn slope(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let mx = x.iter().sum::<f64>() / n;
    let my = y.iter().sum::<f64>() / n;
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
    sxy / sxx
}

fn main() -> Result<(), gravkernel::Error> {
    // The setup of the paper (Table S1, Sec. 3) and the converged default resolution.
    let setup = Setup::paper();
    let engine = Engine::new(setup.clone(), Resolution::converged())?;

    // Each bar is computed once per distance; every configuration follows by superposition.
    let distances: Vec<f64> = (0..=6).map(|i| 0.300 + 0.050 * f64::from(i)).collect();
    let sweep = engine.sweep(&distances)?;

    let omega0 = setup.detector.angular_frequency();
    println!(
        "paper setup: f0 = {:.6} Hz, Q = {}, d0 = {:.0}..{:.0} mm",
        omega0 / (2.0 * std::f64::consts::PI),
        setup.detector.quality_factor,
        distances[0] * 1e3,
        distances[distances.len() - 1] * 1e3
    );
    print!("{:<9} {:>2}", "config", "n");
    for d in &distances {
        print!(" {:>9}", format!("{:.0} mm", d * 1e3));
    }
    println!(" {:>8} {:>8}", "a loglog", "a paper");

    let log_d: Vec<f64> = distances.iter().map(|d| d.ln()).collect();
    for name in all_names(setup.bars.len())? {
        let config = Configuration::parse(&name, &setup)?;
        for n in [2usize, 4] {
            let gamma = (0..distances.len())
                .map(|i| sweep.response(&config, i, n).map(|r| r.gamma.norm()))
                .collect::<Result<Vec<f64>, _>>()?;
            let log_g: Vec<f64> = gamma.iter().map(|g| g.ln()).collect();
            let a = -slope(&log_d, &log_g);
            let (p2, p4) = paper_exponents(&name);
            print!("{name:<9} {n:>2}");
            for g in &gamma {
                print!(" {g:>9.4}");
            }
            println!(" {a:>8.3} {:>8.2}", if n == 2 { p2 } else { p4 });
        }
    }
    println!("|Gamma| in kg/m^2 (paper Eq. 2: v_b0 = G Q Gamma / omega0)");

    // The detector's response at one point, as in the paper's Sec. 3.
    let config = Configuration::parse("CW-CCW", &setup)?;
    let response = sweep.response(&config, 0, 2)?;
    println!(
        "CW-CCW, n = 2, d0 = 300 mm: |v_b0| = {:.1} nm/s, displacement {:.0} pm, dissipated power {:.3e} W",
        response.velocity.norm() * 1e9,
        response.displacement_amplitude * 1e12,
        response.power
    );
    Ok(())
}
