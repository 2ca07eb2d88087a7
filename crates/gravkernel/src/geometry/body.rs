//! General transmitter bodies (issue 4): a shape, cylinder or point cloud, and where its
//! rotation axis stands.

use super::cloud::PointCloud;
use super::cylinder::{Cylinder, Hole};
use super::sector::Sector;
use crate::error::{check_finite, Result};
use crate::numerics::BodyRule;
use std::sync::atomic::AtomicBool;

/// Most parts on one rotor.
pub const MAX_PARTS: usize = 64;

/// Shapes of general transmitter bodies (issue 4).
#[derive(Debug, Clone, PartialEq)]
pub enum BodyShape {
    /// A homogeneous cylinder or annulus (axis along z) with holes.
    Cylinder {
        /// Outer radius, m.
        radius: f64,
        /// Inner radius (0 for a full disc), m.
        inner_radius: f64,
        /// Height along z, m.
        height: f64,
        /// Density of the disc material, kg/m^3.
        density: f64,
        /// Holes through the disc.
        holes: Vec<Hole>,
    },
    /// Arbitrary point masses in the body's frame (origin on the rotation axis).
    Points(PointCloud),
    /// A homogeneous annular sector (axis along z), its opening centred on the body's +x
    /// axis (Virgo's calibrator rotors).
    Sector {
        /// Inner radius, m.
        inner_radius: f64,
        /// Outer radius, m.
        outer_radius: f64,
        /// Opening angle, rad.
        opening: f64,
        /// Height along z, m.
        height: f64,
        /// Density, kg/m^3.
        density: f64,
    },
    /// Several parts turning as one rotor (a calibrator's masses in their holder): each part
    /// is a body whose `x`, `y`, `z` place its own axis in the rotor's frame and whose
    /// `phase_offset` turns it about that axis. Parts do not nest.
    Parts(Vec<Body>),
}

/// A [`BodyShape`] borrowed as the type that does the work for its kind.
enum Kind<'a> {
    Cylinder(Cylinder<'a>),
    Points(&'a PointCloud),
    Sector(Sector),
    Parts(&'a [Body]),
}

impl BodyShape {
    fn kind(&self) -> Kind<'_> {
        match self {
            BodyShape::Cylinder {
                radius,
                inner_radius,
                height,
                density,
                holes,
            } => Kind::Cylinder(Cylinder {
                radius,
                inner_radius,
                height,
                density,
                holes,
            }),
            BodyShape::Points(cloud) => Kind::Points(cloud),
            BodyShape::Sector {
                inner_radius,
                outer_radius,
                opening,
                height,
                density,
            } => Kind::Sector(Sector {
                inner_radius: *inner_radius,
                outer_radius: *outer_radius,
                opening: *opening,
                height: *height,
                density: *density,
            }),
            BodyShape::Parts(parts) => Kind::Parts(parts),
        }
    }
}

/// A rigid transmitter body turning about a vertical axis at (x, d0 + y, z).
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    /// The shape.
    pub shape: BodyShape,
    /// Rotation axis along the detector axis, m.
    pub x: f64,
    /// Offset of the rotation axis from d0 along y, m.
    pub y: f64,
    /// Height of the body's middle above the detector's axis, m.
    pub z: f64,
    /// Phase offset added to the body's angle, rad.
    pub phase_offset: f64,
}

impl Body {
    /// Checks the fields; errors name `bodies[index].<field>`.
    pub fn validate(&self, index: usize) -> Result<()> {
        self.validate_cancellable(index, &AtomicBool::new(false))
    }

    /// As [`Body::validate`], stopping with [`Error::Interrupted`](crate::Error) soon after
    /// `cancel` is set (the check of many holes takes a while).
    pub fn validate_cancellable(&self, index: usize, cancel: &AtomicBool) -> Result<()> {
        self.validate_as_cancellable(&format!("bodies[{index}]"), cancel)
    }

    /// Checks the fields; errors name `<name>.<field>` (`body` for a body outside a setup).
    pub fn validate_as(&self, name: &str) -> Result<()> {
        self.validate_as_cancellable(name, &AtomicBool::new(false))
    }

    /// As [`Body::validate_as`], stopping soon after `cancel` is set.
    pub fn validate_as_cancellable(&self, name: &str, cancel: &AtomicBool) -> Result<()> {
        let f = |field: &str| format!("{name}.{field}");
        for (field, value) in [("x", self.x), ("y", self.y), ("z", self.z)] {
            check_finite(&f(field), value, "m")?;
            // As far as d0 may be: beyond it the pair sums lose every digit (and overflow
            // near 1e154 m, where r^2 does).
            if value.abs() > crate::limits::MAX_D0 {
                return Err(crate::Error::OutOfRange {
                    field: f(field),
                    value,
                    allowed: format!("at most {:e} m in size", crate::limits::MAX_D0),
                });
            }
        }
        check_finite(&f("phase_offset_deg"), self.phase_offset, "deg")?;
        match self.shape.kind() {
            Kind::Cylinder(cylinder) => cylinder.validate_as(name, cancel),
            Kind::Points(cloud) => cloud.validate_as_body(f),
            Kind::Sector(sector) => sector.validate_as(name),
            Kind::Parts(parts) => {
                if parts.is_empty() || parts.len() > MAX_PARTS {
                    return Err(crate::Error::OutOfRange {
                        field: f("parts"),
                        value: parts.len() as f64,
                        allowed: format!("from 1 to {MAX_PARTS} parts"),
                    });
                }
                for (j, part) in parts.iter().enumerate() {
                    let part_name = format!("{name}.parts[{j}]");
                    if matches!(part.shape, BodyShape::Parts(_)) {
                        return Err(crate::Error::Invalid {
                            field: format!("{part_name}.kind"),
                            reason: "parts do not nest: a part is a cylinder, sector or points"
                                .into(),
                        });
                    }
                    part.validate_as_cancellable(&part_name, cancel)?;
                }
                super::part_overlap::check_parts_apart(parts, name, cancel)
            }
        }
    }

    /// Radius of the disc the body sweeps over a full turn, m.
    pub fn swept_radius(&self) -> f64 {
        match &self.shape {
            BodyShape::Cylinder { radius, .. } => *radius,
            BodyShape::Points(c) => (0..c.len())
                .map(|i| c.x[i].hypot(c.y[i]))
                .fold(0.0, f64::max),
            BodyShape::Sector { outer_radius, .. } => *outer_radius,
            BodyShape::Parts(parts) => parts
                .iter()
                .map(|p| p.x.hypot(p.y) + p.swept_radius())
                .fold(0.0, f64::max),
        }
    }

    /// Extent along z about the body's middle: (lowest, highest), m.
    pub fn z_extent(&self) -> (f64, f64) {
        match &self.shape {
            BodyShape::Cylinder { height, .. } => (-0.5 * height, 0.5 * height),
            BodyShape::Points(c) => {
                c.z.iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), z| {
                        (lo.min(*z), hi.max(*z))
                    })
            }
            BodyShape::Sector { height, .. } => (-0.5 * height, 0.5 * height),
            BodyShape::Parts(parts) => parts
                .iter()
                .map(|p| {
                    let (lo, hi) = p.z_extent();
                    (p.z + lo, p.z + hi)
                })
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), (a, b)| {
                    (lo.min(a), hi.max(b))
                }),
        }
    }

    /// Point masses of [`Body::point_cloud`] under `rule`, holes included, counted without
    /// building them, so that caps are checked before anything is allocated.
    pub fn point_count(&self, rule: &BodyRule) -> usize {
        match self.shape.kind() {
            Kind::Cylinder(cylinder) => cylinder.point_count(rule),
            Kind::Points(cloud) => cloud.len(),
            Kind::Sector(sector) => sector.point_count(rule),
            Kind::Parts(parts) => parts
                .iter()
                .fold(0usize, |n, p| n.saturating_add(p.point_count(rule))),
        }
    }

    /// The body as point masses in its own frame.
    pub fn point_cloud(&self, rule: &BodyRule) -> PointCloud {
        match self.shape.kind() {
            Kind::Cylinder(cylinder) => cylinder.point_cloud(rule),
            Kind::Points(cloud) => cloud.clone(),
            Kind::Sector(sector) => sector.point_cloud(rule),
            Kind::Parts(parts) => {
                let mut all = PointCloud::default();
                let mut placed = PointCloud::default();
                for p in parts {
                    let centre = nalgebra::Vector3::new(p.x, p.y, p.z);
                    p.point_cloud(rule)
                        .place_into(p.phase_offset, centre, &mut placed);
                    all.x.extend_from_slice(&placed.x);
                    all.y.extend_from_slice(&placed.y);
                    all.z.extend_from_slice(&placed.z);
                    all.m.extend_from_slice(&placed.m);
                }
                all
            }
        }
    }

    /// True when a half turn maps the body onto itself, checked on its point cloud.
    pub fn is_half_turn_symmetric(&self, rule: &BodyRule) -> bool {
        let cloud = self.point_cloud(rule);
        let key = |x: f64, y: f64, z: f64, m: f64| (x, y, z, m);
        let mut a: Vec<_> = (0..cloud.len())
            .map(|i| key(cloud.x[i], cloud.y[i], cloud.z[i], cloud.m[i]))
            .collect();
        let mut b: Vec<_> = (0..cloud.len())
            .map(|i| key(-cloud.x[i], -cloud.y[i], cloud.z[i], cloud.m[i]))
            .collect();
        let order = |p: &(f64, f64, f64, f64), q: &(f64, f64, f64, f64)| {
            (p.0, p.1, p.2)
                .partial_cmp(&(q.0, q.1, q.2))
                .unwrap_or(std::cmp::Ordering::Equal)
        };
        a.sort_by(order);
        b.sort_by(order);
        let scale = self.swept_radius().max(f64::MIN_POSITIVE);
        a.iter().zip(&b).all(|(p, q)| {
            (p.0 - q.0).abs() <= 1e-12 * scale
                && (p.1 - q.1).abs() <= 1e-12 * scale
                && (p.2 - q.2).abs() <= 1e-12 * scale
                && (p.3 - q.3).abs() <= 1e-12 * p.3.abs()
        })
    }

    /// z-moment of inertia about the rotation axis, kg m^2.
    pub fn moment_of_inertia_z(&self) -> f64 {
        let c = self.point_cloud(&BodyRule::default());
        (0..c.len())
            .map(|i| c.m[i] * (c.x[i].powi(2) + c.y[i].powi(2)))
            .sum()
    }

    /// Total mass, kg.
    pub fn mass(&self) -> f64 {
        self.point_cloud(&BodyRule::default()).total_mass()
    }
}
