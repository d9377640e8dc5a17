//! Reach of sub-chains: the distance range from a joint's centre to the end
//! of a chain, used to steer the free joints (the paper's comparisons of
//! "the length of j_{i+1} j_n" against the remaining distance), and the
//! provable bounds used to call a target `unreachable`.
//!
//! The distance |C_k - C_i| spanned by joints i..k-1 does not depend on
//! theta_i (a rotation of the whole sub-chain), only on the later joints and
//! on the strokes of prismatic joints. Its image over the joint box is an
//! interval (a continuous image of a connected set). The steering range is
//! estimated by seeded sampling refined by coordinate search; it only guides
//! choices, so an estimate is enough. The proof bounds are exact outer
//! bounds: the sum of the largest lengths, and the longest link less all the
//! others.

use planar_geometry::DVec2;
use planar_kinematics::{Joint, seeded_rng};
use rand::RngExt;

/// Distance ranges of the sub-chains [i, k) of one chain [0, k).
#[derive(Debug, Clone)]
pub(crate) struct ChainReach {
    /// `estimate[i]` = (min, max) distance from C_i to C_k, estimated.
    pub(crate) estimate: Vec<(f64, f64)>,
    /// `bound[i]` = provable (lower, upper) bounds of the same distance.
    pub(crate) bound: Vec<(f64, f64)>,
    /// `direction[i]` = angle of C_k - C_i relative to the heading before
    /// joint i, with joints i..k-1 at their limit midpoints: the direction in
    /// which the sub-chain reaches most comfortably.
    pub(crate) direction: Vec<f64>,
    /// The unit vectors of `direction` (cosine, sine), computed once.
    pub(crate) direction_unit: Vec<DVec2>,
}

/// Distance from the centre of the first joint of `joints` to the end of the
/// last one's unit, with the joint values `q` (internal units).
fn span(joints: &[Joint], q: &[f64]) -> f64 {
    span_vector(joints, q).length()
}

/// The vector from the centre of the first joint of `joints` to the end of
/// the last one's unit, in the frame of the heading before the first joint.
fn span_vector(joints: &[Joint], q: &[f64]) -> DVec2 {
    let mut c = 0.0;
    let mut p = DVec2::ZERO;
    for (j, &v) in joints.iter().zip(q) {
        c += j.theta(v);
        p += j.h(v) * DVec2::new(c.cos(), c.sin());
    }
    p
}

/// Estimated (min, max) of [`span`] over the joint box.
fn estimate_span(joints: &[Joint], seed: u64) -> (f64, f64) {
    if joints.is_empty() {
        return (0.0, 0.0);
    }
    let mut rng = seeded_rng(seed);
    let sample = |rng: &mut rand::rngs::Xoshiro256PlusPlus| -> Vec<f64> {
        joints
            .iter()
            .map(|j| {
                if j.min() < j.max() {
                    rng.random_range(j.min()..=j.max())
                } else {
                    j.min()
                }
            })
            .collect()
    };
    let mut lo = (f64::INFINITY, Vec::new());
    let mut hi = (f64::NEG_INFINITY, Vec::new());
    let consider = |q: Vec<f64>, lo: &mut (f64, Vec<f64>), hi: &mut (f64, Vec<f64>)| {
        let d = span(joints, &q);
        if d < lo.0 {
            *lo = (d, q.clone());
        }
        if d > hi.0 {
            *hi = (d, q);
        }
    };
    // Corners and midpoints first (extremes often sit at limits), then samples.
    consider(
        joints.iter().map(|j| 0.5 * (j.min() + j.max())).collect(),
        &mut lo,
        &mut hi,
    );
    consider(joints.iter().map(|j| j.min()).collect(), &mut lo, &mut hi);
    consider(joints.iter().map(|j| j.max()).collect(), &mut lo, &mut hi);
    consider(
        joints
            .iter()
            .map(|j| 0.0f64.clamp(j.min(), j.max()))
            .collect(),
        &mut lo,
        &mut hi,
    );
    // Long chains get fewer samples and rounds: an estimate only steers, and
    // a solver is built for every sub-chain of a long arm by the planner.
    let samples = (4096 / joints.len()).clamp(16, 256);
    for _ in 0..samples {
        consider(sample(&mut rng), &mut lo, &mut hi);
    }
    let refine = |q: Vec<f64>, maximise: bool| refine_span(joints, q, maximise);
    // Non-finite spans (absurdly long links) leave no extreme to refine:
    // fall back to the provable bounds, which the caller clamps to.
    if lo.1.is_empty() || hi.1.is_empty() {
        return (0.0, f64::INFINITY);
    }
    (refine(lo.1, false), refine(hi.1, true))
}

/// Coordinate search for the extreme of [`span`] from `q`: each round sweeps
/// the joints in order, trying values around the current one (narrowing
/// with the rounds). A joint's trial costs one rotation: with the others
/// held, the span is P_j + R(c_j + theta_j) (h_j x + W_j), the part before
/// the joint and the rest after it fixed, so a sweep is linear in the
/// chain's length.
fn refine_span(joints: &[Joint], mut q: Vec<f64>, maximise: bool) -> f64 {
    let n = joints.len();
    let mut best = span(joints, &q);
    // w[j]: the vector from the end of unit j to the chain's end, in the
    // frame of unit j (after its rotation).
    let mut w = vec![DVec2::ZERO; n];
    let rounds = if n <= 16 { 6 } else { 3 };
    for round in 0..rounds {
        let steps = if round < 3 { 16 } else { 32 };
        let mut tail = DVec2::ZERO;
        for j in (0..n).rev() {
            w[j] = tail;
            tail = DVec2::from_angle(joints[j].theta(q[j]))
                .rotate(joints[j].h(q[j]) * DVec2::X + tail);
        }
        let mut c = 0.0;
        let mut p = DVec2::ZERO;
        for (j, joint) in joints.iter().enumerate() {
            let (a, b) = (joint.min(), joint.max());
            if a < b {
                // Search around the current value, narrowing with the rounds.
                let width = (b - a) / (1 << round) as f64;
                let (s0, s1) = ((q[j] - width).max(a), (q[j] + width).min(b));
                let mut best_v = q[j];
                for k in 0..=steps {
                    let v = s0 + (s1 - s0) * k as f64 / steps as f64;
                    let d = (p + DVec2::from_angle(c + joint.theta(v))
                        .rotate(joint.h(v) * DVec2::X + w[j]))
                    .length();
                    if (maximise && d > best) || (!maximise && d < best) {
                        best = d;
                        best_v = v;
                    }
                }
                q[j] = best_v;
            }
            c += joint.theta(q[j]);
            p += joint.h(q[j]) * DVec2::from_angle(c);
        }
    }
    best
}

impl ChainReach {
    /// The reach of the chain from joint `from` on: the entries of the
    /// sub-chains that start there or later (they do not depend on the
    /// joints before).
    pub(crate) fn starting_at(&self, from: usize) -> ChainReach {
        ChainReach {
            estimate: self.estimate[from..].to_vec(),
            bound: self.bound[from..].to_vec(),
            direction: self.direction[from..].to_vec(),
            direction_unit: self.direction_unit[from..].to_vec(),
        }
    }

    /// The reach of every sub-chain [i, k) of the chain `joints[..k]`.
    pub(crate) fn new(joints: &[Joint], k: usize) -> ChainReach {
        let joints = &joints[..k];
        let mut estimate = Vec::with_capacity(k + 1);
        let mut bound = Vec::with_capacity(k + 1);
        let mut direction = Vec::with_capacity(k + 1);
        for i in 0..=k {
            let sub = &joints[i..];
            let mid: Vec<f64> = sub.iter().map(|j| 0.5 * (j.min() + j.max())).collect();
            let v = span_vector(sub, &mid);
            direction.push(if v.length_squared() > 0.0 {
                v.y.atan2(v.x)
            } else {
                0.0
            });
            estimate.push(estimate_span(
                sub,
                0x9e37_79b9 ^ ((i as u64) << 8) ^ k as u64,
            ));
            let upper: f64 = sub.iter().map(Joint::max_h).sum();
            let lower = sub
                .iter()
                .map(|j| j.min_h() - (upper - j.max_h()))
                .fold(0.0f64, f64::max);
            bound.push((lower, upper));
        }
        let direction_unit = direction
            .iter()
            .map(|&psi: &f64| DVec2::new(psi.cos(), psi.sin()))
            .collect();
        ChainReach {
            estimate,
            bound,
            direction,
            direction_unit,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use planar_kinematics::paper_robot;

    #[test]
    fn estimates_lie_within_bounds_and_cover_samples() {
        let robot = paper_robot();
        let reach = ChainReach::new(robot.joints(), robot.dof());
        for (i, (&(lo, hi), &(blo, bhi))) in reach.estimate.iter().zip(&reach.bound).enumerate() {
            assert!(blo <= lo + 1e-12 && hi <= bhi + 1e-12, "sub-chain {i}");
            let joints = &robot.joints()[i..];
            for q in robot.sample_seeded(11, 2000) {
                let d = span(joints, &q[i..]);
                assert!(
                    d >= lo - 1e-3 && d <= hi + 1e-3,
                    "sub-chain {i}: {d} not in [{lo}, {hi}]"
                );
            }
        }
        // The whole paper chain stretched straight reaches 135.
        assert!((reach.estimate[0].1 - 135.0).abs() < 1e-9);
    }
}
