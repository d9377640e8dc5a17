//! The boundary curves of the constant-orientation workspace W_phi, reduced
//! to those of position workspaces of sub-chains.
//!
//! With the orientation fixed at phi and the last joint revolute, the end is
//! the last joint's centre plus h_n u(phi), and the last joint's limits
//! bound the orientation c_{n-1} of the sub-chain 1..n-1 to an interval
//! I_n. So W_phi is the set V of sub-chain end points with c_{n-1} in I_n,
//! translated. A boundary point of V has a preimage either with c_{n-1}
//! inside I_n, where the constraint does not bind and the preimage is a
//! critical configuration of the sub-chain's position map
//! ([`BoundaryCurves`] of joints 1..n-1), or with c_{n-1} at an end of
//! I_n, where joint n is at a limit and the point is on the boundary of
//! the sub-chain's own constant-orientation workspace at phi - limit. The
//! recursion ends at a single joint. So the candidates on a ray are the
//! crossings of translated copies of the sub-chains' boundary curves: level
//! d (joints 1..d free, joint d+1 turning to meet the orientation, joints
//! d+2..n at limits) for each assignment of those limits.
//!
//! The reduction needs joints 2..n revolute; a prismatic one among them
//! leaves the method incomplete and the caller falls back to the sampled
//! search.

use planar_geometry::DVec2;
use planar_kinematics::{JointKind, Robot};

use crate::boundary::{BoundaryCurves, Candidate};

/// One level of the reduction: the sub-chain of the first `d` joints.
#[derive(Debug, Clone)]
struct Level {
    d: usize,
    sub: Robot,
    curves: BoundaryCurves,
    /// The limit values of joints d+1.. (0-based) in each assignment.
    assignments: Vec<Vec<f64>>,
}

/// The boundary curves of every constant-orientation workspace of a robot.
#[derive(Debug, Clone)]
pub(crate) struct OrientedCurves {
    levels: Vec<Level>,
    complete: bool,
}

/// Every combination of limit values of `joints` (one value when fixed).
fn assignments(robot: &Robot, from: usize) -> Vec<Vec<f64>> {
    let mut out = vec![Vec::new()];
    for joint in &robot.joints()[from..] {
        let values: Vec<f64> = if joint.min() == joint.max() {
            vec![joint.min()]
        } else {
            vec![joint.min(), joint.max()]
        };
        out = out
            .into_iter()
            .flat_map(|a| {
                values.iter().map(move |&v| {
                    let mut next = a.clone();
                    next.push(v);
                    next
                })
            })
            .collect();
    }
    out
}

impl OrientedCurves {
    /// The levels of `robot`'s reduction.
    pub(crate) fn new(robot: &Robot) -> OrientedCurves {
        let n = robot.dof();
        let revolute_tail = robot.joints()[1..].iter().all(|j| j.is_revolute());
        let mut levels = Vec::new();
        let mut complete = revolute_tail && n >= 2;
        if complete {
            for d in 1..n {
                let Ok(sub) = Robot::new(robot.name(), robot.base(), robot.joints()[..d].to_vec())
                else {
                    complete = false;
                    break;
                };
                let curves = BoundaryCurves::new(&sub).with_scale(robot.max_reach());
                complete &= curves.is_complete();
                levels.push(Level {
                    d,
                    sub,
                    curves,
                    assignments: assignments(robot, d + 1),
                });
            }
        }
        OrientedCurves { levels, complete }
    }

    /// Whether the candidates are a proof (see the module docs).
    pub(crate) fn is_complete(&self) -> bool {
        self.complete
    }

    /// The crossings, at r >= 0, of the ray from `origin` along `u` with the
    /// boundary curves of the workspace at orientation `phi` (radians), each
    /// with a full joint vector reaching it at that orientation.
    pub(crate) fn on_ray(
        &self,
        robot: &Robot,
        phi: f64,
        origin: DVec2,
        u: DVec2,
    ) -> Vec<Candidate> {
        let mut out = Vec::new();
        let joints = robot.joints();
        for level in &self.levels {
            let d = level.d;
            let turning = joints[d];
            for assignment in &level.assignments {
                // Orientations from the tip down: c_{n-1} = phi, and each
                // joint at its limit takes its angle off.
                let mut c = phi;
                let mut shift = DVec2::ZERO;
                for (joint, &value) in joints[d + 1..].iter().zip(assignment).rev() {
                    shift += joint.h(value) * DVec2::from_angle(c);
                    c -= joint.theta(value);
                }
                // c is now c_d, the orientation after the turning joint.
                let link = match turning.kind() {
                    JointKind::Revolute { link } => link,
                    JointKind::Prismatic { .. } => continue,
                };
                shift += link * DVec2::from_angle(c);
                for found in level.curves.on_ray(&level.sub, origin - shift, u) {
                    let mut q = found.q;
                    // Revolute joints with the sub-chain's end on their
                    // centre turn it without moving it: they share the
                    // turning joint's work (placeholders at their minima).
                    let centres = level.sub.joint_centres(&q);
                    let end = centres[d];
                    let eps = 1e-12 * robot.max_reach();
                    let mut spare = 0.0;
                    let mut idle = Vec::new();
                    for (j, joint) in level.sub.joints().iter().enumerate() {
                        if joint.is_revolute() && centres[j].distance(end) <= eps {
                            spare += joint.max() - joint.min();
                            q[j] = joint.min();
                            idle.push(j);
                        }
                    }
                    let before = level.sub.fk(&q).angle;
                    let theta = c - before;
                    let k = ((turning.min() - theta) / std::f64::consts::TAU).ceil();
                    let mut t = theta + k * std::f64::consts::TAU;
                    if t > turning.max() + spare + 1e-12 {
                        continue;
                    }
                    let mut extra = (t - turning.max()).max(0.0);
                    t = t.clamp(turning.min(), turning.max());
                    for j in idle {
                        let joint = level.sub.joints()[j];
                        let add = extra.clamp(0.0, joint.max() - joint.min());
                        q[j] = joint.min() + add;
                        extra -= add;
                    }
                    q.push(t);
                    q.extend_from_slice(assignment);
                    out.push(Candidate { r: found.r, q });
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use planar_geometry::Transform2;
    use planar_kinematics::Joint;

    #[test]
    fn a_point_workspace_is_found() {
        // The end is 0.5 from the base at the orientation: one point.
        let robot = Robot::new(
            "point",
            Transform2::new(0.0, DVec2::new(3.0, -2.0)),
            vec![
                Joint::revolute(0.0, [0.0, 236.0]).unwrap(),
                Joint::revolute(0.5, [0.0, 123.0]).unwrap(),
            ],
        )
        .unwrap();
        let phi = 2.611f64;
        let curves = OrientedCurves::new(&robot);
        assert!(curves.is_complete());
        let u = DVec2::from_angle(phi);
        let found = curves.on_ray(&robot, phi, robot.base().translation, u);
        assert!(found.iter().any(|c| (c.r - 0.5).abs() < 1e-12), "{found:?}");
    }
}
