//! The detector: a free-free Euler-Bernoulli beam along x, bending along y (docs/design.md#detector-and-modes).

use crate::error::{check_positive, Error, Result};

/// Roots beta_k of cos(beta) cosh(beta) = 1 for the first three free-free bending modes.
pub const FREE_FREE_BETAS: [f64; 3] = [4.730040744862704, 7.853204624095838, 10.995607838001671];

/// A free-free bending mode shape, normalised so that U(0) = 1.
///
/// U(x) = 1/2 [cosh bx + cos bx - s (sinh bx + sin bx)], b = beta / L,
/// s = (cosh beta - cos beta) / (sinh beta - sin beta) (paper Eq. 1, docs/design.md#detector-and-modes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BendingMode {
    /// Dimensionless eigenvalue beta.
    pub beta: f64,
    /// Shape constant s.
    pub sigma: f64,
    /// Beam length L, m.
    pub length: f64,
}

impl BendingMode {
    /// Bending mode `index` (1, 2 or 3) of a free-free beam of length `length`.
    pub fn free_free(index: usize, length: f64) -> Result<Self> {
        let beta =
            *FREE_FREE_BETAS
                .get(index.wrapping_sub(1))
                .ok_or_else(|| Error::OutOfRange {
                    field: "mode".into(),
                    value: index as f64,
                    allowed: "1, 2 or 3".into(),
                })?;
        check_positive("detector.length", length, "m")?;
        let sigma = (beta.cosh() - beta.cos()) / (beta.sinh() - beta.sin());
        Ok(Self {
            beta,
            sigma,
            length,
        })
    }

    /// Mode shape U(x).
    pub fn value(&self, x: f64) -> f64 {
        let bx = self.beta * x / self.length;
        0.5 * (bx.cosh() + bx.cos() - self.sigma * (bx.sinh() + bx.sin()))
    }

    /// Slope dU/dx, 1/m.
    pub fn slope(&self, x: f64) -> f64 {
        let b = self.beta / self.length;
        let bx = b * x;
        0.5 * b * (bx.sinh() - bx.sin() - self.sigma * (bx.cosh() + bx.cos()))
    }
}

/// The detector beam and its first bending mode.
#[derive(Debug, Clone, PartialEq)]
pub struct FreeFreeBeam {
    /// Length L_d along x, m.
    pub length: f64,
    /// Width along y (the bending direction), m.
    pub width: f64,
    /// Height along z, m.
    pub height: f64,
    /// Mass M_d, kg.
    pub mass: f64,
    /// Bending stiffness E I_z, Pa m^4.
    pub bending_stiffness: f64,
    /// Quality factor Q of the first bending mode.
    pub quality_factor: f64,
    /// Measured first bending resonance, Hz; when `None`, it follows from the stiffness.
    pub resonance_frequency: Option<f64>,
}

impl FreeFreeBeam {
    /// Checks every field; errors name `detector.<field>`.
    pub fn validate(&self) -> Result<()> {
        check_positive("detector.length", self.length, "m")?;
        check_positive("detector.width", self.width, "m")?;
        check_positive("detector.height", self.height, "m")?;
        check_positive("detector.mass", self.mass, "kg")?;
        check_positive(
            "detector.bending_stiffness",
            self.bending_stiffness,
            "Pa m^4",
        )?;
        check_positive("detector.quality_factor", self.quality_factor, "")?;
        if let Some(f) = self.resonance_frequency {
            check_positive("detector.resonance_frequency", f, "Hz")?;
        }
        Ok(())
    }

    /// Bending stiffness from Young's modulus: E I_z with I_z = height width^3 / 12.
    pub fn stiffness_from_youngs_modulus(youngs_modulus: f64, width: f64, height: f64) -> f64 {
        youngs_modulus * height * width.powi(3) / 12.0
    }

    /// The largest distance from `point` of a point of the beam, which spans [0, length]
    /// along x and is centred on the x axis across it, m: every detector node lies within.
    pub fn farthest_from(&self, point: [f64; 3]) -> f64 {
        let span = |lo: f64, hi: f64, p: f64| (p - lo).abs().max((hi - p).abs());
        let x = span(0.0, self.length, point[0]);
        let y = span(-0.5 * self.width, 0.5 * self.width, point[1]);
        let z = span(-0.5 * self.height, 0.5 * self.height, point[2]);
        (x * x + y * y + z * z).sqrt()
    }

    /// Mass per unit length mu = M_d / L_d, kg/m.
    pub fn linear_density(&self) -> f64 {
        self.mass / self.length
    }

    /// Density of the homogeneous beam, kg/m^3.
    pub fn density(&self) -> f64 {
        self.mass / (self.length * self.width * self.height)
    }

    /// First bending mode shape.
    pub fn mode(&self) -> Result<BendingMode> {
        BendingMode::free_free(1, self.length)
    }

    /// Euler-Bernoulli resonance omega0 = beta^2 sqrt(EI / (mu L^4)), rad/s (docs/design.md#detector-and-modes).
    pub fn model_angular_frequency(&self) -> f64 {
        let beta = FREE_FREE_BETAS[0];
        beta * beta
            * (self.bending_stiffness / (self.linear_density() * self.length.powi(4))).sqrt()
    }

    /// The angular resonance used for the response: the measured one when given, else the model's.
    pub fn angular_frequency(&self) -> f64 {
        match self.resonance_frequency {
            Some(f) => 2.0 * std::f64::consts::PI * f,
            None => self.model_angular_frequency(),
        }
    }

    /// Modal mass m* = integral of mu U^2 dx = M_d / 4 for U(0) = 1.
    pub fn modal_mass(&self) -> f64 {
        self.mass / 4.0
    }

    /// Time constant tau = 2 Q / omega0, s.
    pub fn time_constant(&self) -> f64 {
        2.0 * self.quality_factor / self.angular_frequency()
    }
}
