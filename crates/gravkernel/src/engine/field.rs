//! The gravitational field itself at arbitrary points, for pictures of the force density on
//! the detector (paper Fig. 1).

use super::sweep::Engine;
use crate::error::{Error, Result};
use crate::geometry::PointCloud;
use crate::kernel;
use crate::limits::MAX_FIELD_POINTS;
use crate::numerics::BarModel;
use crate::parallel::iter::*;
use nalgebra::Vector3;

/// Refuses more than [`MAX_FIELD_POINTS`] field points (before they are copied or computed).
pub fn check_field_points(points: usize) -> Result<()> {
    if points > MAX_FIELD_POINTS {
        return Err(Error::OutOfRange {
            field: "points".into(),
            value: points as f64,
            allowed: format!("at most {MAX_FIELD_POINTS} points per call"),
        });
    }
    Ok(())
}

impl Engine {
    /// Gravitational acceleration (m/s^2) at `points` from every rotor at distance `d0`, rotor
    /// k turned to angle `angles[k]` (rad, counter-clockwise from +x, the phase offsets not
    /// added): the force density on the detector is rho times this (paper Fig. 1).
    pub fn field(&self, d0: f64, angles: &[f64], points: &[[f64; 3]]) -> Result<Vec<[f64; 3]>> {
        check_field_points(points.len())?;
        if let Some(v) = points.iter().flatten().find(|v| !v.is_finite()) {
            return Err(Error::OutOfRange {
                field: "points".into(),
                value: *v,
                allowed: "finite (m)".into(),
            });
        }
        self.setup.check_distance(d0)?;
        if angles.len() != self.clouds.len() {
            return Err(Error::OutOfRange {
                field: "angles".into(),
                value: angles.len() as f64,
                allowed: format!("one angle per rotor ({})", self.clouds.len()),
            });
        }
        if let Some(a) = angles.iter().find(|a| !a.is_finite()) {
            return Err(Error::OutOfRange {
                field: "angles".into(),
                value: *a,
                allowed: "finite".into(),
            });
        }
        let g = self.setup.gravitational_constant;
        let model = self.resolution.bar_model;
        let placed: Vec<PointCloud> = (0..self.clouds.len())
            .map(|k| {
                let mut out = PointCloud::default();
                let centre = Vector3::from(self.setup.centre(k, d0));
                self.clouds[k].place_into(angles[k], centre, &mut out);
                out
            })
            .collect();
        let values: Vec<[f64; 3]> = points
            .par_iter()
            .map(|p| {
                let mut total = [0.0; 3];
                for k in 0..placed.len() {
                    let f = if model == BarModel::Points || k >= self.setup.bars.len() {
                        match self.yukawa {
                            None => kernel::field_over_g(*p, &placed[k]),
                            Some((whole, _)) => kernel::field_over_g_yukawa(*p, &placed[k], whole),
                        }
                    } else {
                        let c = self.setup.centre(k, d0);
                        let offset = [p[0] - c[0], p[1] - c[1], p[2] - c[2]];
                        let mut f = self.setup.bars[k].closed_form_field_over_g_turned(
                            model,
                            angles[k].sin_cos(),
                            offset,
                        );
                        // The closed form is Newton's: the Yukawa part from the bar's points.
                        if let Some((_, part)) = self.yukawa {
                            let y = kernel::field_over_g_yukawa(*p, &placed[k], part);
                            for q in 0..3 {
                                f[q] += y[q];
                            }
                        }
                        f
                    };
                    for q in 0..3 {
                        total[q] += g * f[q];
                    }
                }
                total
            })
            .collect();
        if values.iter().flatten().any(|v| !v.is_finite()) {
            return Err(Error::NonFinite(
                "a field point lies on a point mass or inside a body".into(),
            ));
        }
        Ok(values)
    }
}
