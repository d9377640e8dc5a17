//! The joint space the sampling planners search: a box (the joint limits)
//! with a weighted Euclidean metric, and path helpers (lengths, vertex
//! clean-up).
//!
//! Revolute joints count in radians; a prismatic joint's stroke is scaled
//! so that its full range counts as 2 (about the span of a revolute joint's
//! range), and a joint whose range is a single value does not count.
//!
//! A continuous joint (`Joint::is_continuous`) turns without end: its
//! values are points of a circle, kept unwrapped (a path may leave
//! [-pi, pi], and a motion is the straight line between its end values as
//! written, docs/formats.md). Its distance is the short way round
//! ([`Space::distance2`]), and [`Space::toward`] picks the image of a
//! target nearest a configuration, so that straight motions go the short
//! way. Samples of a continuous joint lie in its reported box [-pi, pi].

use planar_geometry::wrap_angle;
use planar_kinematics::Robot;

/// The weighted joint space of one robot.
#[derive(Debug, Clone)]
pub struct Space {
    min: Vec<f64>,
    max: Vec<f64>,
    weights: Vec<f64>,
    continuous: Vec<bool>,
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
            continuous: joints.iter().map(|j| j.is_continuous()).collect(),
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

    /// Whether joint `i` is continuous (its values are taken modulo 2 pi).
    pub fn is_continuous(&self, i: usize) -> bool {
        self.continuous[i]
    }

    /// Whether any joint is continuous.
    pub fn has_continuous(&self) -> bool {
        self.continuous.iter().any(|&c| c)
    }

    /// The joint difference `b - a` of joint `i`: for a continuous joint
    /// the short way round, in (-pi, pi].
    #[inline]
    pub fn delta(&self, i: usize, a: f64, b: f64) -> f64 {
        if self.continuous[i] {
            wrap_angle(b - a)
        } else {
            b - a
        }
    }

    /// The image of `to` nearest `from`: every continuous joint's value
    /// moved by a multiple of 2 pi to within pi of `from`'s (`from +
    /// delta`; a value already within pi of `from`'s is kept bit for bit);
    /// other joints as they are. The straight motion from `from` to the
    /// result goes the short way round.
    pub fn toward(&self, from: &[f64], to: &[f64]) -> Vec<f64> {
        from.iter()
            .zip(to)
            .enumerate()
            .map(|(i, (&a, &b))| {
                if self.continuous[i] && (b - a).abs() > std::f64::consts::PI {
                    a + wrap_angle(b - a)
                } else {
                    b
                }
            })
            .collect()
    }

    /// The diagonal of the limits box in the weighted metric (a continuous
    /// joint counts its whole turn, 2 pi, not the short way round from
    /// -pi to pi, which is no way at all).
    pub fn extent(&self) -> f64 {
        self.min
            .iter()
            .zip(&self.max)
            .zip(&self.weights)
            .map(|((a, b), w)| ((b - a) * w).powi(2))
            .sum::<f64>()
            .sqrt()
    }

    /// Squared weighted distance between two joint vectors (continuous
    /// joints the short way round).
    #[inline]
    pub fn distance2(&self, a: &[f64], b: &[f64]) -> f64 {
        a.iter()
            .zip(b)
            .zip(&self.weights)
            .zip(&self.continuous)
            .map(|(((x, y), w), &c)| {
                let d = if c { wrap_angle(x - y) } else { x - y } * w;
                d * d
            })
            .sum()
    }

    /// Weighted distance between two joint vectors.
    #[inline]
    pub fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
        self.distance2(a, b).sqrt()
    }

    /// Weighted length of a polyline in joint space (its straight motions
    /// as written, continuous joints unwrapped).
    pub fn path_length(&self, path: &[Vec<f64>]) -> f64 {
        path.windows(2)
            .map(|w| {
                w[0].iter()
                    .zip(&w[1])
                    .zip(&self.weights)
                    .map(|((x, y), w)| ((x - y) * w).powi(2))
                    .sum::<f64>()
                    .sqrt()
            })
            .sum()
    }

    /// `a + s (b - a)`.
    pub fn lerp(a: &[f64], b: &[f64], s: f64) -> Vec<f64> {
        a.iter().zip(b).map(|(x, y)| x + s * (y - x)).collect()
    }

    /// Removes repeated vertices and merges consecutive collinear segments
    /// (same direction), keeping the first and last vertex exactly. Two
    /// segments whose merged motion would turn a continuous joint by more
    /// than pi stay apart, so every motion of the result still goes the
    /// short way round (docs/formats.md).
    pub fn simplify(&self, path: Vec<Vec<f64>>) -> Vec<Vec<f64>> {
        let mut out: Vec<Vec<f64>> = Vec::with_capacity(path.len());
        for q in path {
            if out.last().is_some_and(|p| p == &q) {
                continue;
            }
            if out.len() >= 2 {
                let a = &out[out.len() - 2];
                let b = &out[out.len() - 1];
                let short = (0..q.len())
                    .all(|i| !self.is_continuous(i) || (q[i] - a[i]).abs() <= std::f64::consts::PI);
                if short && collinear(a, b, &q) {
                    out.pop();
                }
            }
            out.push(q);
        }
        out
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

#[cfg(test)]
mod tests {
    use super::*;
    use planar_kinematics::Joint;

    fn wrapped() -> Space {
        let joints = vec![
            Joint::continuous(1.0).unwrap(),
            Joint::revolute(1.0, [-3.0, 3.0]).unwrap(),
        ];
        Space::new(&Robot::new("w", planar_geometry::Transform2::IDENTITY, joints).unwrap())
    }

    #[test]
    fn continuous_joints_measure_and_steer_the_short_way_round() {
        let space = wrapped();
        let (a, b) = ([3.0, 3.0], [-3.0, -3.0]);
        let short = 2.0 * std::f64::consts::PI - 6.0;
        assert!((space.distance2(&a, &b) - (short * short + 36.0)).abs() < 1e-12);
        let image = space.toward(&a, &b);
        assert!((image[0] - (3.0 + short)).abs() < 1e-15, "{image:?}");
        assert_eq!(image[1], -3.0);
        assert!((space.delta(0, a[0], b[0]) - short).abs() < 1e-15);
        assert_eq!(space.delta(1, a[1], b[1]), -6.0);
        // Unwrapped values are points of the circle: 10 pi away is no way.
        assert!(
            space.distance(
                [0.5, 0.0].as_slice(),
                &[0.5 + 10.0 * std::f64::consts::PI, 0.0]
            ) < 1e-12
        );
        // The extent counts a continuous joint's whole turn (it was 0 by
        // the short way round from -pi to pi, and RRT-Connect's step with
        // it on an arm of continuous joints).
        let turn = 2.0 * std::f64::consts::PI;
        assert!((space.extent() - (turn * turn + 36.0).sqrt()).abs() < 1e-12);
        // A path's length is that of its motions as written.
        let path = vec![a.to_vec(), b.to_vec()];
        assert!((space.path_length(&path) - 72f64.sqrt()).abs() < 1e-12);
    }

    /// Collinear motions merge, but never into one that turns a
    /// continuous joint by more than pi (it was found on a random arm:
    /// two turns of 2.0 and 2.04 rad became one of 4.04).
    #[test]
    fn simplify_merges_collinear_motions_but_keeps_the_short_way() {
        let space = wrapped();
        let path = |xs: &[f64]| xs.iter().map(|&x| vec![x, 0.5 * x]).collect::<Vec<_>>();
        // On the limited joint alone any run merges.
        let merged = space.simplify(vec![
            vec![0.0, 0.0],
            vec![0.0, 1.0],
            vec![0.0, 1.0],
            vec![0.0, 2.5],
        ]);
        assert_eq!(merged, vec![vec![0.0, 0.0], vec![0.0, 2.5]]);
        // 1.0 + 1.0 rad on the continuous joint merges; 2.0 + 2.0 does not.
        assert_eq!(space.simplify(path(&[0.0, 1.0, 2.0])), path(&[0.0, 2.0]));
        assert_eq!(
            space.simplify(path(&[0.0, 2.0, 4.0])),
            path(&[0.0, 2.0, 4.0])
        );
        // A run of four is merged as far as pi allows.
        assert_eq!(
            space.simplify(path(&[0.0, 1.0, 2.0, 3.0, 4.0])),
            path(&[0.0, 3.0, 4.0])
        );
    }
}
