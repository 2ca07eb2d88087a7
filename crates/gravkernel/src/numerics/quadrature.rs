//! Gauss-Legendre quadrature, plain and composite.
//!
//! Composite Gauss-Legendre rules integrate the smooth mode shapes exactly to rounding, so that
//! a uniform force or a uniform gradient does no work on the first bending mode (docs/design.md#gauss-legendre-quadrature). With one point per cell the rule is the midpoint rule of equal cells,
//! which is how the paper splits its bars into 396 elements (App. B).

use crate::error::{check_count, Result};

pub use crate::limits::{MAX_CELLS, MAX_ORDER};

/// Nodes and weights of the `n`-point Gauss-Legendre rule on [-1, 1].
///
/// Newton iteration on the Legendre recurrence from Tricomi's initial guess; nodes are accurate
/// to a few ulp for the orders accepted here. Nodes come in increasing order.
pub fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut nodes = vec![0.0; n];
    let mut weights = vec![0.0; n];
    let nf = n as f64;
    for i in 0..n.div_ceil(2) {
        // Root i (counted from x = +1) of P_n.
        let theta = std::f64::consts::PI * (i as f64 + 0.75) / (nf + 0.5);
        let mut x = theta.cos();
        let mut derivative = 1.0;
        for _ in 0..100 {
            let (p, dp) = legendre_and_derivative(n, x);
            derivative = dp;
            let step = p / dp;
            x -= step;
            if step.abs() < 1e-16 {
                break;
            }
        }
        let (_, dp) = legendre_and_derivative(n, x);
        if dp.is_finite() {
            derivative = dp;
        }
        let w = 2.0 / ((1.0 - x * x) * derivative * derivative);
        nodes[n - 1 - i] = x;
        nodes[i] = -x;
        weights[n - 1 - i] = w;
        weights[i] = w;
    }
    if n % 2 == 1 {
        nodes[n / 2] = 0.0;
    }
    (nodes, weights)
}

fn legendre_and_derivative(n: usize, x: f64) -> (f64, f64) {
    let mut p0 = 1.0;
    let mut p1 = x;
    if n == 0 {
        return (1.0, 0.0);
    }
    for k in 2..=n {
        let kf = k as f64;
        let p2 = ((2.0 * kf - 1.0) * x * p1 - (kf - 1.0) * p0) / kf;
        p0 = p1;
        p1 = p2;
    }
    let dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
    (p1, dp)
}

/// A composite Gauss-Legendre rule along one axis: `cells` equal cells with `order` points each.
/// `order = 1` is the midpoint rule.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct AxisRule {
    /// Number of equal cells.
    pub cells: usize,
    /// Gauss-Legendre points per cell.
    pub order: usize,
}

impl AxisRule {
    /// A rule of `cells` cells with `order` points each.
    pub const fn new(cells: usize, order: usize) -> Self {
        Self { cells, order }
    }

    /// Number of points the rule places.
    pub fn points(&self) -> usize {
        self.cells * self.order
    }

    /// Checks the counts; `field` names the rule in the error.
    pub fn validate(&self, field: &str) -> Result<()> {
        check_count(&format!("{field}.cells"), self.cells, 1, MAX_CELLS)?;
        check_count(&format!("{field}.order"), self.order, 1, MAX_ORDER)
    }

    /// Points and weights on `[a, b]`, in increasing order. The weights sum to `b - a`.
    pub fn nodes_on(&self, a: f64, b: f64) -> (Vec<f64>, Vec<f64>) {
        let (t, w) = gauss_legendre(self.order);
        let h = (b - a) / self.cells as f64;
        let mut xs = Vec::with_capacity(self.points());
        let mut ws = Vec::with_capacity(self.points());
        for c in 0..self.cells {
            let mid = a + h * (c as f64 + 0.5);
            for (ti, wi) in t.iter().zip(&w) {
                xs.push(mid + 0.5 * h * ti);
                ws.push(0.5 * h * wi);
            }
        }
        (xs, ws)
    }

    /// Points and weights on the symmetric interval `[-half, half]`, built so that the point set
    /// is exactly symmetric (x and -x both present, bit for bit).
    pub fn nodes_symmetric(&self, half: f64) -> (Vec<f64>, Vec<f64>) {
        let (mut xs, ws) = self.nodes_on(-half, half);
        let n = xs.len();
        for i in 0..n / 2 {
            let x = 0.5 * (xs[n - 1 - i] - xs[i]);
            xs[i] = -x;
            xs[n - 1 - i] = x;
        }
        if n % 2 == 1 {
            xs[n / 2] = 0.0;
        }
        (xs, ws)
    }
}
