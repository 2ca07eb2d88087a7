//! A detector as generalised coordinates: nodes in space, and for each coordinate a vector per
//! node that turns the gravitational acceleration there into generalised force
//! (docs/design.md#generalised-coordinates).
//!
//! A beam's bending mode is one coordinate (its [`DetectorNodes`]); a rigid test mass has six,
//! its force and its torque. Since every coordinate reads the same field at the same nodes,
//! one pass over the sources serves them all ([`crate::kernel::generalised_sums`]).

use super::nodes::DetectorNodes;

/// Nodes shared by several generalised coordinates, in structure-of-arrays form.
///
/// Coordinate k's generalised force is Q_k = sum_n p_kn . g(r_n), with `weights[k]` holding
/// (p_x, p_y, p_z) per node, kg (kg m for a torque).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct GeneralisedNodes {
    /// Node x, m.
    pub x: Vec<f64>,
    /// Node y, m.
    pub y: Vec<f64>,
    /// Node z, m.
    pub z: Vec<f64>,
    /// Names of the coordinates, e.g. `force_x` or `bending1`.
    pub names: Vec<String>,
    /// `weights[k]`: coordinate k's projection vectors (p_x, p_y, p_z), one entry per node.
    pub weights: Vec<[Vec<f64>; 3]>,
}

impl GeneralisedNodes {
    /// No nodes yet, for the coordinates `names`.
    pub fn with_coordinates(names: &[&str]) -> Self {
        Self {
            names: names.iter().map(|s| s.to_string()).collect(),
            weights: names.iter().map(|_| Default::default()).collect(),
            ..Default::default()
        }
    }

    /// Adds a node at `r` with one projection vector per coordinate.
    pub fn push(&mut self, r: [f64; 3], projections: &[[f64; 3]]) {
        debug_assert_eq!(projections.len(), self.weights.len());
        self.x.push(r[0]);
        self.y.push(r[1]);
        self.z.push(r[2]);
        for (w, p) in self.weights.iter_mut().zip(projections) {
            for a in 0..3 {
                w[a].push(p[a]);
            }
        }
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// True when there are no nodes.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Number of coordinates.
    pub fn coordinates(&self) -> usize {
        self.weights.len()
    }

    /// Coordinate `k` alone, as the single-coordinate nodes the modal kernel sums.
    pub fn coordinate(&self, k: usize) -> DetectorNodes {
        let [px, py, pz] = self.weights[k].clone();
        DetectorNodes {
            x: self.x.clone(),
            y: self.y.clone(),
            z: self.z.clone(),
            px,
            py,
            pz,
        }
    }

    /// The nodes cut into consecutive pieces of at most `max_len` nodes (at least one).
    pub fn split(&self, max_len: usize) -> Vec<GeneralisedNodes> {
        let max_len = max_len.max(1);
        (0..self.len().max(1))
            .step_by(max_len)
            .map(|start| {
                let end = (start + max_len).min(self.len());
                let cut = |v: &[f64]| v[start..end].to_vec();
                GeneralisedNodes {
                    x: cut(&self.x),
                    y: cut(&self.y),
                    z: cut(&self.z),
                    names: self.names.clone(),
                    weights: self
                        .weights
                        .iter()
                        .map(|[a, b, c]| [cut(a), cut(b), cut(c)])
                        .collect(),
                }
            })
            .collect()
    }

    /// Generalised forces of an arbitrary acceleration field g(r) (m/s^2), one per coordinate.
    pub fn project(&self, field: impl Fn(f64, f64, f64) -> [f64; 3]) -> Vec<f64> {
        let mut out = vec![0.0; self.coordinates()];
        for n in 0..self.len() {
            let g = field(self.x[n], self.y[n], self.z[n]);
            for (o, [px, py, pz]) in out.iter_mut().zip(&self.weights) {
                *o += px[n] * g[0] + py[n] * g[1] + pz[n] * g[2];
            }
        }
        out
    }
}

impl From<&DetectorNodes> for GeneralisedNodes {
    /// A beam's mode as one generalised coordinate, `mode`.
    fn from(nodes: &DetectorNodes) -> Self {
        Self {
            x: nodes.x.clone(),
            y: nodes.y.clone(),
            z: nodes.z.clone(),
            names: vec!["mode".to_string()],
            weights: vec![[nodes.px.clone(), nodes.py.clone(), nodes.pz.clone()]],
        }
    }
}
