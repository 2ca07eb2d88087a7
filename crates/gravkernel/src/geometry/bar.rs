//! Bars: homogeneous cuboids turning about the vertical axis through their centre of mass
//! (the paper's transmitters), as point masses or by the closed forms of [`super::prism`] and
//! [`super::rod`].

use super::cloud::PointCloud;
use super::prism::Cuboid;
use super::rod::{rod_far_series, rod_field_over_g, RodFarField, SERIES_MAX_RATIO2};
use crate::error::{check_finite, check_positive, Result};
use crate::numerics::{BarModel, BarRule};

/// A homogeneous cuboid bar turning about the vertical axis through its centre of mass.
#[derive(Debug, Clone, PartialEq)]
pub struct Bar {
    /// Length along the bar's own x axis, m.
    pub length: f64,
    /// Width (horizontal, across the length), m.
    pub width: f64,
    /// Height along z, m.
    pub height: f64,
    /// Mass, kg.
    pub mass: f64,
    /// Rotation centre along the detector axis, m.
    pub x: f64,
    /// Height of the rotation centre above the detector's axis, m.
    pub z: f64,
    /// Phase offset added to the bar's angle, rad (the paper's "bar angle difference").
    pub phase_offset: f64,
    /// Offset of the bar's centre of mass from the rotation axis in its own frame (along its
    /// length, across it), m. Non-zero values break the half-turn symmetry and give odd
    /// harmonics (paper Sec. MU: "eccentricity of 1 um").
    pub eccentricity: [f64; 2],
}

impl Bar {
    /// Checks the fields; errors name `bars[index].<field>`.
    pub fn validate(&self, index: usize) -> Result<()> {
        self.validate_as(&format!("bars[{index}]"))
    }

    /// Checks the fields; errors name `<name>.<field>` (`body` for a bar outside a setup).
    pub fn validate_as(&self, name: &str) -> Result<()> {
        let f = |field: &str| format!("{name}.{field}");
        check_positive(&f("length"), self.length, "m")?;
        check_positive(&f("width"), self.width, "m")?;
        check_positive(&f("height"), self.height, "m")?;
        check_positive(&f("mass"), self.mass, "kg")?;
        check_finite(&f("x"), self.x, "m")?;
        check_finite(&f("z"), self.z, "m")?;
        check_finite(&f("phase_offset_deg"), self.phase_offset, "deg")?;
        check_finite(&f("eccentricity_x"), self.eccentricity[0], "m")?;
        check_finite(&f("eccentricity_y"), self.eccentricity[1], "m")
    }

    /// True when a half turn maps the bar onto itself (no eccentricity).
    pub fn is_half_turn_symmetric(&self) -> bool {
        self.eccentricity == [0.0, 0.0]
    }

    /// Radius of the disc the bar sweeps over a full turn, m.
    pub fn swept_radius(&self) -> f64 {
        (0.5 * self.length + self.eccentricity[0].abs())
            .hypot(0.5 * self.width + self.eccentricity[1].abs())
    }

    /// z-moment of inertia about the rotation axis, kg m^2 (parallel-axis term included).
    pub fn moment_of_inertia_z(&self) -> f64 {
        let [ex, ey] = self.eccentricity;
        self.mass * ((self.length.powi(2) + self.width.powi(2)) / 12.0 + ex * ex + ey * ey)
    }

    /// The bar as a homogeneous cuboid in its own frame (eccentricity included).
    pub fn cuboid(&self) -> Cuboid {
        let [ex, ey] = self.eccentricity;
        Cuboid {
            lo: [
                -0.5 * self.length + ex,
                -0.5 * self.width + ey,
                -0.5 * self.height,
            ],
            hi: [
                0.5 * self.length + ex,
                0.5 * self.width + ey,
                0.5 * self.height,
            ],
            density: self.mass / (self.length * self.width * self.height),
        }
    }

    /// Attraction divided by G at `p` (bar frame) by the closed form of `model`, kg/m^2.
    pub fn closed_form_field_over_g(&self, model: BarModel, p: [f64; 3]) -> [f64; 3] {
        let [ex, ey] = self.eccentricity;
        match model {
            BarModel::Rod => {
                let half = 0.5 * self.length;
                rod_field_over_g(ex - half, ex + half, self.mass, [p[0], p[1] - ey, p[2]])
            }
            _ => self.cuboid().field_over_g(p),
        }
    }

    /// Attraction divided by G, kg/m^2, by the closed form of `model` at `offset` from the
    /// rotation centre, with the bar turned about z by the angle whose sine and cosine are
    /// `turn`; `offset` and the result in the fixed (lab) frame.
    ///
    /// The point is turned into the bar's frame and the field back out of it, except for the
    /// rod far from its centre, whose far-field series is evaluated in the lab frame
    /// ([`rod_far_field_over_g`](super::rod::rod_far_field_over_g)): there the monopole does
    /// not depend on the angle, and the rounding of the turned point would otherwise leak into
    /// the harmonics (a 1 Omega one of a symmetric bar at 1e-8 of 2 Omega at 1e4 lengths).
    #[inline]
    pub fn closed_form_field_over_g_turned(
        &self,
        model: BarModel,
        turn: (f64, f64),
        offset: [f64; 3],
    ) -> [f64; 3] {
        let (steady, turning) = self.closed_form_field_over_g_split(model, turn, offset);
        [0, 1, 2].map(|q| turning[q] + steady[q])
    }

    /// [`Bar::closed_form_field_over_g_turned`] as two parts whose sum is the field: the rod's
    /// monopole and the rest where the far-field series applies (the first the same at every
    /// angle of a symmetric bar, so that sums of it over many points can be kept apart from
    /// the part that turns), and elsewhere the whole field and zero.
    #[inline]
    pub fn closed_form_field_over_g_split(
        &self,
        model: BarModel,
        turn: (f64, f64),
        offset: [f64; 3],
    ) -> ([f64; 3], [f64; 3]) {
        let (s, c) = turn;
        let [dx, dy, dz] = offset;
        let p = [c * dx + s * dy, -s * dx + c * dy, dz];
        if let Some(far) = self.rod_far_field_turned(model, turn, p, [dx, dy]) {
            return (far.monopole, far.rest);
        }
        let g = self.closed_form_field_over_g(model, p);
        ([c * g[0] - s * g[1], s * g[0] + c * g[1], g[2]], [0.0; 3])
    }

    /// The rod's far field, in the lab frame, where `model` is the rod and the point, at `p`
    /// in the bar's frame and at horizontal `offset` from the rotation centre in the lab's,
    /// is far enough for it ([`rod_far_field_over_g`](super::rod::rod_far_field_over_g));
    /// `None` elsewhere. The switch is tested in the bar's frame, the series evaluated in the
    /// lab's.
    #[inline]
    fn rod_far_field_turned(
        &self,
        model: BarModel,
        turn: (f64, f64),
        p: [f64; 3],
        offset: [f64; 2],
    ) -> Option<RodFarField> {
        let [ex, ey] = self.eccentricity;
        let half = 0.5 * self.length;
        let (x, y) = (p[0] - ex, p[1] - ey);
        let far = half * half <= SERIES_MAX_RATIO2 * (x * x + y * y + p[2] * p[2]);
        if model == BarModel::Rod && far {
            Some(self.rod_far_field_lab(turn, [offset[0], offset[1], p[2]]))
        } else {
            None
        }
    }

    /// False when no point within `distance` of the rotation centre can be far enough for
    /// the rod's far-field series ([`Bar::closed_form_field_over_g_turned`] would then
    /// always take the closed form); true for the rod otherwise.
    pub fn far_field_may_apply(&self, model: BarModel, distance: f64) -> bool {
        let reach = distance + self.eccentricity[0].hypot(self.eccentricity[1]);
        let half = 0.5 * self.length;
        // NaN (a non-finite distance) takes the careful path.
        model == BarModel::Rod
            && (reach.is_nan() || SERIES_MAX_RATIO2 * reach * reach >= half * half)
    }

    /// The rod's far field in the lab frame at `offset` from the rotation centre.
    #[cold]
    fn rod_far_field_lab(&self, (s, c): (f64, f64), offset: [f64; 3]) -> RodFarField {
        let [ex, ey] = self.eccentricity;
        let centre = [c * ex - s * ey, s * ex + c * ey, 0.0];
        let r = [0, 1, 2].map(|q| offset[q] - centre[q]);
        rod_far_series(0.5 * self.length, self.mass, [c, s, 0.0], r)
    }

    /// The bar split into point masses in its own frame (long axis along x). Each point
    /// carries the mass of its quadrature weight, so the cloud integrates any smooth field
    /// over the bar's volume with the rule's accuracy.
    pub fn point_cloud(&self, rule: &BarRule) -> PointCloud {
        let (xs, wx) = rule.length.nodes_symmetric(0.5 * self.length);
        let (ys, wy) = rule.width.nodes_symmetric(0.5 * self.width);
        let (zs, wz) = rule.height.nodes_symmetric(0.5 * self.height);
        let density = self.mass / (self.length * self.width * self.height);
        let mut cloud = PointCloud::default();
        for (x, wxi) in xs.iter().zip(&wx) {
            for (y, wyi) in ys.iter().zip(&wy) {
                for (z, wzi) in zs.iter().zip(&wz) {
                    cloud.x.push(x + self.eccentricity[0]);
                    cloud.y.push(y + self.eccentricity[1]);
                    cloud.z.push(*z);
                    cloud.m.push(density * wxi * wyi * wzi);
                }
            }
        }
        cloud
    }
}
