//! The gravitational field of a bare body (a bar, a cylinder with holes, a point cloud) at
//! arbitrary points: no detector and no clearance check, for users who need the field itself.

use crate::error::{Error, Result};
use crate::geometry::{Bar, Body, PointCloud};
use crate::kernel;
use crate::numerics::{BarModel, Resolution};
use nalgebra::Vector3;

/// A body whose field [`body_field`] computes.
#[derive(Debug, Clone, Copy)]
pub enum FieldSource<'a> {
    /// A bar, by `resolution.bar_model`: point masses, the exact prism, or the thin rod.
    Bar(&'a Bar),
    /// A general body (cylinder with holes, point cloud), as the point masses of
    /// `resolution.body`.
    Body(&'a Body),
}

/// Gravitational acceleration (m/s^2) of `source` at `points` (m), the body turned by `angle`
/// (rad, counter-clockwise about z) about its rotation axis placed at `centre` (m), with
/// gravitational constant `g`. The bar's own `x`, `z` and the body's placement fields are not
/// used: `centre` places it. A point inside a prism gets the exact interior field; a point on a
/// point mass is refused with [`Error::SingularFieldPoint`] naming the point.
pub fn body_field(
    source: FieldSource<'_>,
    resolution: &Resolution,
    g: f64,
    angle: f64,
    centre: [f64; 3],
    points: &[[f64; 3]],
) -> Result<Vec<[f64; 3]>> {
    crate::error::check_positive("gravitational_constant", g, "m^3 kg^-1 s^-2")?;
    crate::error::check_finite("angle", angle, "rad")?;
    for (q, c) in centre.iter().enumerate() {
        crate::error::check_finite(&format!("centre[{q}]"), *c, "m")?;
    }
    if let Some(v) = points.iter().flatten().find(|v| !v.is_finite()) {
        crate::error::check_finite("points", *v, "m")?;
    }
    let (s, c) = angle.sin_cos();
    let closed_form = match source {
        FieldSource::Bar(bar) if resolution.bar_model != BarModel::Points => Some(bar),
        _ => None,
    };
    let values: Vec<[f64; 3]> = if let Some(bar) = closed_form {
        bar.validate(0)?;
        points
            .iter()
            .map(|p| {
                let offset = [p[0] - centre[0], p[1] - centre[1], p[2] - centre[2]];
                let f = bar.closed_form_field_over_g_turned(resolution.bar_model, (s, c), offset);
                f.map(|x| g * x)
            })
            .collect()
    } else {
        let cloud = match source {
            FieldSource::Bar(bar) => {
                bar.validate(0)?;
                bar.point_cloud(&resolution.bar)
            }
            FieldSource::Body(body) => {
                body.validate(0)?;
                body.point_cloud(&resolution.body)
            }
        };
        let mut placed = PointCloud::default();
        cloud.place_into(angle, Vector3::from(centre), &mut placed);
        points
            .iter()
            .map(|p| kernel::field_over_g(*p, &placed).map(|f| g * f))
            .collect()
    };
    if let Some(i) = values.iter().position(|v| v.iter().any(|x| !x.is_finite())) {
        return Err(Error::SingularFieldPoint {
            index: i,
            point: points[i],
        });
    }
    Ok(values)
}
