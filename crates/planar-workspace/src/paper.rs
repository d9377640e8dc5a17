//! The paper's own bounds of the search on a ray (Section 3.2, 1) and 2)):
//! the maximum along the target vector (Eq. (6) and the limit-angle
//! procedure of Fig. 5) and the minimum (the swing-centre procedure of
//! Figs. 6-7). They set the range [l_min, l_max] of the paper's coarse
//! search ([`crate::WorkspaceMethod::Paper`]).
//!
//! The paper states both procedures in words for revolute chains; the
//! reading chosen here (and written in `docs/workspace.md`):
//! - maximum: when the ray lies in the range of joint 1, Eq. (6), the sum of
//!   the largest link lengths. Otherwise joints 1, 2, ... are put one after
//!   another at their limit on the side of the ray, the rest stretched, until
//!   the end's polar angle and joint 1's limit direction lie on either side
//!   of the ray; the last joint placed then swings the stretched remainder
//!   onto the ray, and l_max is where that circle meets it. If no joint
//!   achieves the straddle, the ray is out of reach.
//! - minimum: the swing centre is the joint that splits the arm into the two
//!   most nearly equal stretched lengths. If it can fold the arm back within
//!   its limits (case a), l_min = 0; otherwise (cases b, c) it stays at the
//!   limit nearest the fold and l_min is the distance of the end so folded
//!   from the base.
//!
//! These are the paper's heuristics and are not bounds in general: the
//! tests and the `check` example measure how often they cut off reachable
//! radii, beside the exact method.

use std::f64::consts::PI;

use planar_geometry::{DVec2, angle_diff, angle_of};
use planar_kinematics::{JointKind, Robot};

/// The stretched value of each joint: 0 rad clamped into a revolute
/// joint's limits, the longest extension of a prismatic one.
fn stretched(robot: &Robot) -> Vec<f64> {
    robot
        .joints()
        .iter()
        .map(|j| match j.kind() {
            JointKind::Revolute { .. } => 0.0f64.clamp(j.min(), j.max()),
            JointKind::Prismatic { .. } => j.max(),
        })
        .collect()
}

/// The paper's maximum along the ray at polar angle `alpha` (radians,
/// world): Eq. (6) or the limit-angle procedure of Fig. 5. `None` when the
/// procedure finds the ray out of reach.
pub fn paper_max(robot: &Robot, alpha: f64) -> Option<f64> {
    let base = robot.base();
    let first = robot.joints()[0];
    let relative = alpha - base.angle;
    if !first.is_revolute() || planar_geometry::angle_in_range(relative, first.min(), first.max()) {
        // Eq. (6): H_max = sum of the H_i max.
        return Some(robot.max_reach());
    }
    // Joint 1 at the limit nearest the ray.
    let side = if angle_diff(relative, first.max()).abs() <= angle_diff(relative, first.min()).abs()
    {
        1.0
    } else {
        -1.0
    };
    let limit_dir = base.angle + if side > 0.0 { first.max() } else { first.min() };
    let mut q = stretched(robot);
    for k in 0..robot.dof() {
        let joint = robot.joints()[k];
        if joint.is_revolute() {
            q[k] = if side > 0.0 { joint.max() } else { joint.min() };
        }
        let centres = robot.joint_centres(&q);
        let end = *centres.last()?;
        let v = end - base.translation;
        // Straddle: the end's polar angle and the limit direction on either
        // side of the ray.
        let a = angle_diff(angle_of(v), alpha);
        let b = angle_diff(limit_dir, alpha);
        if a * b <= 0.0 {
            // Joint k swings the stretched remainder onto the ray.
            let centre = centres[k];
            let radius = (end - centre).length();
            let u = DVec2::new(alpha.cos(), alpha.sin());
            let m = base.translation - centre;
            let bm = m.dot(u);
            let disc = bm * bm - m.length_squared() + radius * radius;
            if disc < 0.0 {
                continue;
            }
            let r = -bm + disc.sqrt();
            return (r >= 0.0).then_some(r);
        }
    }
    None
}

/// The paper's minimum along the ray (the swing-centre procedure of Figs.
/// 6-7, cases a-c), in length units from the base.
///
/// Reading: the swing centre is the revolute joint splitting the stretched
/// arm into the two most nearly equal parts. It folds the outer part back
/// toward the base as far as its limits allow (case a: all the way, the
/// parts overlap; cases b and c: to its limit). Then, as in Fig. 7, each
/// joint after it in turn rotates its module so that the module's line
/// points at the base as nearly as its limits allow, and the joints before
/// it do the same; the end's distance from the base is l_min. The result is
/// a local minimum of the distance, not a bound.
pub fn paper_min(robot: &Robot) -> f64 {
    let h: Vec<f64> = robot.joints().iter().map(|j| j.max_h()).collect();
    let total: f64 = h.iter().sum();
    let base = robot.base().translation;
    let mut best: Option<(usize, f64)> = None;
    let mut before = 0.0;
    for (k, joint) in robot.joints().iter().enumerate() {
        if joint.is_revolute() && k > 0 {
            let diff = (before - (total - before)).abs();
            if best.is_none_or(|(_, d)| diff < d) {
                best = Some((k, diff));
            }
        }
        before += h[k];
    }
    let mut q = stretched(robot);
    let Some((m, _)) = best else {
        return robot.fk(&q).translation.distance(base);
    };
    let joint = robot.joints()[m];
    q[m] = if joint.max() >= PI {
        PI
    } else if joint.min() <= -PI {
        -PI
    } else if joint.max().abs() >= joint.min().abs() {
        joint.max()
    } else {
        joint.min()
    };
    // The modules after the swing centre, then those before it, each turned
    // to point the end at the base within its limits (two rounds).
    let order: Vec<usize> = ((m + 1)..robot.dof()).chain(0..m).collect();
    for _ in 0..2 {
        for &k in &order {
            let jk = robot.joints()[k];
            if !jk.is_revolute() {
                continue;
            }
            let centres = robot.joint_centres(&q);
            let (Some(&end), centre) = (centres.last(), centres[k]) else {
                continue;
            };
            let now = angle_of(end - centre);
            let want = angle_of(base - centre);
            let turned = q[k] + angle_diff(want, now);
            q[k] = turned.clamp(jk.min(), jk.max());
        }
    }
    robot.fk(&q).translation.distance(base)
}
