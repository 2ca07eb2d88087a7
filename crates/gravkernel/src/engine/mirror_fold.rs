//! Folding a rotor's point cloud about the detector's mid-plane z = 0, where that is exact.
//!
//! Every detector node has p_z = 0 (the modes bend the beam in y, docs/design.md "3D
//! generalised force"), so a kernel term m p . (r_e - r_n) / |r_e - r_n|^3 depends on the
//! heights only through (z_e - z_n)^2. When the node set maps onto itself under z -> -z (the
//! line model's nodes all lie on z = 0; the volume model's height rule is symmetric) and a
//! rotor's cloud does too about its centre at z = 0, the two points (x, y, +dz) and (x, y, -dz)
//! of a pair give the same sum over the nodes. The kernel then needs only one of them, with the
//! pair's mass: the default bar rule (3 Gauss points in height) drops from 3 to 2 points per
//! column, a third of the sweep's work. The turn about the z axis keeps heights, so one fold
//! holds at every angle.
//!
//! Exact in exact arithmetic; in floating point the sum changes at the level of its own
//! rounding (a few 1e-16 relative), which the round-off bound covers.

use crate::detector::DetectorNodes;
use crate::geometry::PointCloud;
use std::cmp::Ordering;

/// Relative difference below which the projections of two mirrored nodes count as equal: their
/// weights come from the same symmetric rule and may differ in the last bits.
const SAME_PROJECTION: f64 = 1e-14;

/// A place off the mid-plane as bits, (x, y, |z|): mirror partners share it.
fn place(x: f64, y: f64, z: f64) -> [u64; 3] {
    [x.to_bits(), y.to_bits(), z.abs().to_bits()]
}

/// The indices above (z > 0) and below (z < 0) the plane, each sorted by [`place`], when they
/// pair off one to one at the same places; `None` otherwise. Sorting, not hashing: no
/// allocation per point, and n log n for the largest clouds the limits allow.
fn mirror_pairs(x: &[f64], y: &[f64], z: &[f64]) -> Option<(Vec<usize>, Vec<usize>)> {
    let key = |i: &usize| place(x[*i], y[*i], z[*i]);
    let by_place = |a: &usize, b: &usize| -> Ordering { key(a).cmp(&key(b)) };
    let mut above: Vec<usize> = (0..z.len()).filter(|&i| z[i] > 0.0).collect();
    let mut below: Vec<usize> = (0..z.len()).filter(|&i| z[i] < 0.0).collect();
    if above.len() != below.len() {
        return None;
    }
    above.sort_unstable_by(by_place);
    below.sort_unstable_by(by_place);
    above
        .iter()
        .zip(&below)
        .all(|(a, b)| key(a) == key(b))
        .then_some((above, below))
}

/// True when the nodes map onto themselves under z -> -z with the same projection, and no
/// node has a z component of projection.
pub(super) fn nodes_mirror_symmetric(nodes: &DetectorNodes) -> bool {
    if nodes.pz.iter().any(|&p| p != 0.0) {
        return false;
    }
    let close = |a: f64, b: f64| (a - b).abs() <= SAME_PROJECTION * a.abs().max(b.abs());
    match mirror_pairs(&nodes.x, &nodes.y, &nodes.z) {
        Some((above, below)) => above
            .iter()
            .zip(&below)
            .all(|(&a, &b)| close(nodes.px[a], nodes.px[b]) && close(nodes.py[a], nodes.py[b])),
        None => false,
    }
}

/// The cloud folded about its own z = 0: each point above the plane carries its mirror
/// partner's mass too, the partner is dropped, and points on the plane stay (in the cloud's
/// order). `None` when some point above or below has no partner at the mirrored place, or
/// when no point is off the plane (nothing to fold).
pub(super) fn folded_about_mid_plane(cloud: &PointCloud) -> Option<PointCloud> {
    let (above, below) = mirror_pairs(&cloud.x, &cloud.y, &cloud.z)?;
    if above.is_empty() {
        return None;
    }
    let mut mass = cloud.m.clone();
    for (&a, &b) in above.iter().zip(&below) {
        mass[a] += cloud.m[b];
    }
    let kept = |i: &usize| cloud.z[*i] >= 0.0;
    let mut out = PointCloud::default();
    for i in (0..cloud.len()).filter(kept) {
        out.x.push(cloud.x[i]);
        out.y.push(cloud.y[i]);
        out.z.push(cloud.z[i]);
        out.m.push(mass[i]);
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cloud(points: &[(f64, f64, f64, f64)]) -> PointCloud {
        let mut c = PointCloud::default();
        for &(x, y, z, m) in points {
            c.x.push(x);
            c.y.push(y);
            c.z.push(z);
            c.m.push(m);
        }
        c
    }

    #[test]
    fn a_symmetric_cloud_folds_and_keeps_its_mass() {
        let c = cloud(&[
            (0.1, 0.2, 0.3, 1.0),
            (0.1, 0.2, -0.3, 1.5),
            (0.1, 0.2, 0.0, 2.0),
        ]);
        let f = folded_about_mid_plane(&c).unwrap();
        assert_eq!(f.len(), 2);
        assert_eq!(f.total_mass(), c.total_mass());
        assert!(f.z.iter().all(|&z| z >= 0.0));
    }

    #[test]
    fn an_asymmetric_cloud_does_not_fold() {
        assert!(
            folded_about_mid_plane(&cloud(&[(0.1, 0.2, 0.3, 1.0), (0.1, 0.2, -0.31, 1.0)]))
                .is_none()
        );
        assert!(folded_about_mid_plane(&cloud(&[(0.1, 0.2, 0.3, 1.0)])).is_none());
        assert!(folded_about_mid_plane(&cloud(&[(0.1, 0.2, -0.3, 1.0)])).is_none());
        assert!(
            folded_about_mid_plane(&cloud(&[(0.1, 0.2, 0.3, 1.0), (0.1, 0.25, -0.3, 1.0)]))
                .is_none()
        );
    }

    #[test]
    fn nodes_with_a_vertical_projection_or_without_partners_are_not_symmetric() {
        let mut n = DetectorNodes::default();
        for (z, pz) in [(0.01, 0.0), (-0.01, 0.0)] {
            n.x.push(0.5);
            n.y.push(0.0);
            n.z.push(z);
            n.px.push(0.0);
            n.py.push(1.0);
            n.pz.push(pz);
        }
        assert!(nodes_mirror_symmetric(&n));
        n.py[1] = 1.1;
        assert!(!nodes_mirror_symmetric(&n));
        n.py[1] = 1.0;
        n.pz[0] = 1e-3;
        assert!(!nodes_mirror_symmetric(&n));
        n.pz[0] = 0.0;
        n.z[1] = -0.02;
        assert!(!nodes_mirror_symmetric(&n));
    }
}

#[cfg(test)]
mod engine_tests {
    use crate::{Engine, Resolution, Setup};

    /// The paper's bars fold (3 Gauss points in height become 2), and the folded sweep equals
    /// the unfolded one to rounding, in both detector models; a bar lifted off the mid-plane
    /// is not folded.
    #[test]
    fn the_fold_applies_to_the_paper_bars_and_changes_nothing_but_rounding() {
        for model in [crate::DetectorModel::Line, crate::DetectorModel::Volume] {
            let mut res = Resolution::converged();
            res.model = model;
            let engine = Engine::new(Setup::paper(), res).unwrap();
            for k in 0..2 {
                assert_eq!(
                    3 * engine.kernel_cloud(k).len(),
                    2 * engine.clouds[k].len(),
                    "{model:?}"
                );
            }
            let folded = engine.sweep(&[0.3, 0.45]).unwrap();
            let mut plain = engine.clone();
            plain.folded = vec![None; 2];
            let reference = plain.sweep(&[0.3, 0.45]).unwrap();
            for (a, b) in folded
                .flat_coefficients()
                .iter()
                .zip(reference.flat_coefficients())
            {
                assert!(
                    (a - b).norm() <= 1e-13 * b.norm().max(1e-30) + 1e-22,
                    "{model:?}: {a} vs {b}"
                );
            }
        }
        let mut lifted = Setup::paper();
        lifted.bars[0].z = 0.01;
        let engine = Engine::new(lifted, Resolution::converged()).unwrap();
        assert!(engine.folded[0].is_none());
        assert_eq!(3 * engine.kernel_cloud(1).len(), 2 * engine.clouds[1].len());
    }
}
