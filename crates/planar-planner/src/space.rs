//! The joint space the sampling planners search: a box (the joint limits)
//! with a weighted Euclidean metric, and path helpers (lengths, vertex
//! clean-up).
//!
//! Revolute joints count in radians; a prismatic joint's stroke is scaled
//! so that its full range counts as 2 (about the span of a revolute joint's
//! range), and a joint whose range is a single value does not count.

use planar_kinematics::Robot;

/// The weighted joint space of one robot.
#[derive(Debug, Clone)]
pub struct Space {
    min: Vec<f64>,
    max: Vec<f64>,
    weights: Vec<f64>,
}

impl Space {
    /// The joint space of `robot`.
    pub fn new(robot: &Robot) -> Space {
        let joints = robot.joints();
        let weights = joints
            .iter()
            .map(|j| {
                if j.is_revolute() {
                    1.0
                } else if j.max() > j.min() {
                    2.0 / (j.max() - j.min())
                } else {
                    0.0
                }
            })
            .collect();
        Space {
            min: joints.iter().map(|j| j.min()).collect(),
            max: joints.iter().map(|j| j.max()).collect(),
            weights,
        }
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.min.len()
    }

    /// Lower limits, internal units.
    pub fn min(&self) -> &[f64] {
        &self.min
    }

    /// Upper limits, internal units.
    pub fn max(&self) -> &[f64] {
        &self.max
    }

    /// The metric's weight of every joint.
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    /// The diagonal of the limits box in the weighted metric.
    pub fn extent(&self) -> f64 {
        self.distance(&self.min, &self.max)
    }

    /// Squared weighted distance between two joint vectors.
    #[inline]
    pub fn distance2(&self, a: &[f64], b: &[f64]) -> f64 {
        a.iter()
            .zip(b)
            .zip(&self.weights)
            .map(|((x, y), w)| {
                let d = (x - y) * w;
                d * d
            })
            .sum()
    }

    /// Weighted distance between two joint vectors.
    #[inline]
    pub fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
        self.distance2(a, b).sqrt()
    }

    /// Weighted length of a polyline in joint space.
    pub fn path_length(&self, path: &[Vec<f64>]) -> f64 {
        path.windows(2).map(|w| self.distance(&w[0], &w[1])).sum()
    }

    /// `a + s (b - a)`.
    pub fn lerp(a: &[f64], b: &[f64], s: f64) -> Vec<f64> {
        a.iter().zip(b).map(|(x, y)| x + s * (y - x)).collect()
    }
}

/// Unweighted Euclidean joint-space length of a polyline (radians and
/// lengths summed as they are), as the benchmarks report it.
pub fn joint_path_length(path: &[Vec<f64>]) -> f64 {
    path.windows(2)
        .map(|w| {
            w[0].iter()
                .zip(&w[1])
                .map(|(a, b)| (a - b) * (a - b))
                .sum::<f64>()
                .sqrt()
        })
        .sum()
}

/// The length of the end point's trace along a joint-space polyline,
/// sampled at `per_segment` points per segment (the trace of a straight
/// joint motion is curved).
pub fn end_path_length(robot: &Robot, path: &[Vec<f64>], per_segment: usize) -> f64 {
    let per_segment = per_segment.max(1);
    let mut total = 0.0;
    for w in path.windows(2) {
        let mut prev = robot.fk(&w[0]).translation;
        for k in 1..=per_segment {
            let q = Space::lerp(&w[0], &w[1], k as f64 / per_segment as f64);
            let p = robot.fk(&q).translation;
            total += p.distance(prev);
            prev = p;
        }
    }
    total
}

/// Removes repeated vertices and merges consecutive collinear segments
/// (same direction), keeping the first and last vertex exactly.
pub fn simplify(path: Vec<Vec<f64>>) -> Vec<Vec<f64>> {
    let mut out: Vec<Vec<f64>> = Vec::with_capacity(path.len());
    for q in path {
        if out.last().is_some_and(|p| p == &q) {
            continue;
        }
        if out.len() >= 2 {
            let a = &out[out.len() - 2];
            let b = &out[out.len() - 1];
            if collinear(a, b, &q) {
                out.pop();
            }
        }
        out.push(q);
    }
    out
}

/// Whether b lies on the segment from a to c, going the same way (up to
/// rounding).
fn collinear(a: &[f64], b: &[f64], c: &[f64]) -> bool {
    let u: Vec<f64> = a.iter().zip(b).map(|(x, y)| y - x).collect();
    let v: Vec<f64> = b.iter().zip(c).map(|(x, y)| y - x).collect();
    let uu: f64 = u.iter().map(|x| x * x).sum();
    let vv: f64 = v.iter().map(|x| x * x).sum();
    let uv: f64 = u.iter().zip(&v).map(|(x, y)| x * y).sum();
    if uu == 0.0 || vv == 0.0 {
        return true;
    }
    uv > 0.0 && (uu * vv - uv * uv).abs() <= 1e-24 * uu * vv
}
