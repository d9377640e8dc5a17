//! The explanation of a goal the inverse kinematics proves out of reach
//! ([`UnreachableGoal`]): which point is out of reach, by how much, and
//! what to change, from the IK's proof.

use planar_geometry::{DVec2, wrap_angle};
use planar_ik_projection::{Target, Unreachable};
use planar_kinematics::{JointKind, Robot};

/// A task-space goal the inverse kinematics proves out of reach, told in
/// the goal's own terms: which point is out of reach (the goal point, or
/// for a pose goal the centre of the last joint, which the orientation
/// fixes), how far it is and how far the joints before it reach, and what
/// to change. The reason of [`PlanError::GoalUnreachable`](crate::PlanError::GoalUnreachable).
///
/// Numbers are shown in file units (degrees), to 9 significant digits of
/// the robot's size: a proof's bound widened by its rounding margin shows
/// as the bound (130, not 130.00000017453291).
#[derive(Debug, Clone, PartialEq)]
pub struct UnreachableGoal {
    goal: Target,
    proof: Unreachable,
    explanation: String,
}

impl UnreachableGoal {
    /// The explanation of `proof` for `goal` (internal units) on `robot`.
    pub fn new(robot: &Robot, goal: Target, proof: Unreachable) -> UnreachableGoal {
        let explanation = explain(robot, &goal, &proof);
        UnreachableGoal {
            goal,
            proof,
            explanation,
        }
    }

    /// The goal, internal units (radians).
    pub fn goal(&self) -> &Target {
        &self.goal
    }

    /// The inverse kinematics' proof.
    pub fn proof(&self) -> &Unreachable {
        &self.proof
    }
}

impl std::fmt::Display for UnreachableGoal {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.explanation)
    }
}

impl std::error::Error for UnreachableGoal {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        Some(&self.proof)
    }
}

/// `v` with 9 significant digits of `scale` (a length or 180 degrees), in
/// its shortest form, without `-0`.
fn show(v: f64, scale: f64) -> String {
    let magnitude = if scale > 0.0 && scale.is_finite() {
        scale.log10().floor() as i32
    } else {
        0
    };
    let digits = (8 - magnitude).clamp(0, 40) as usize;
    let text = format!("{v:.digits$}");
    let text = if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.')
    } else {
        &text
    };
    if text == "-0" {
        "0".to_string()
    } else {
        text.to_string()
    }
}

/// The sentence of [`UnreachableGoal`].
fn explain(robot: &Robot, goal: &Target, proof: &Unreachable) -> String {
    let base = robot.base();
    let reach = robot.max_reach();
    let size = reach.max(base.translation.length()).max(f64::MIN_POSITIVE);
    let len = |v: f64| show(v, size);
    let point = |p: DVec2| format!("({}, {})", len(p.x), len(p.y));
    let deg = |a: f64| show(a.to_degrees(), 180.0);
    let position = goal.position();
    let from_base = position.distance(base.translation);
    let what = match *goal {
        Target::Pose { position, phi } => format!(
            "the pose ({}, {}, {} deg)",
            len(position.x),
            len(position.y),
            deg(wrap_angle(phi))
        ),
        Target::Position(p) => format!("the goal point {}", point(p)),
    };
    // A pose goal with a revolute last joint fixes that joint's centre
    // (the wrist): the IK's distance proofs may be about it, not about the
    // goal point.
    let wrist = match (*goal, robot.joints().last()) {
        (Target::Pose { position, phi }, Some(last)) if last.is_revolute() => {
            let w = position - last.h(0.0) * DVec2::new(phi.cos(), phi.sin());
            Some((w, phi))
        }
        _ => None,
    };
    let about_wrist = |distance: f64| {
        wrist.filter(|(w, _)| {
            let eps = 1e-9 * size;
            (w.distance(base.translation) - distance).abs() <= eps
                && (from_base - distance).abs() > eps
        })
    };
    // For a pose goal the distance proofs not about the wrist are about
    // its point.
    let it = if matches!(goal, Target::Pose { .. }) {
        "its point"
    } else {
        "it"
    };
    let n = robot.dof();
    let before = |k: usize| {
        if k == 1 {
            "the first joint".to_string()
        } else {
            format!("the first {k} joints")
        }
    };
    let within = if from_base <= reach {
        format!(
            "the point {} itself is within the maximum reach {}",
            point(position),
            len(reach)
        )
    } else {
        format!(
            "the point {} itself is beyond the maximum reach {} too",
            point(position),
            len(reach)
        )
    };
    match *proof {
        Unreachable::TooFar {
            distance,
            reach: span,
        } => match about_wrist(distance) {
            Some((w, phi)) => format!(
                "{what} cannot be met: with the end at phi = {} deg the last link puts joint {n}'s centre at {}, {} from the base, beyond the {} {} reach; {within}: try another orientation",
                deg(wrap_angle(phi)),
                point(w),
                len(distance),
                len(span),
                before(n - 1)
            ),
            None => format!(
                "{what} is out of the robot's reach: {it} is {} from the base, beyond the maximum reach {}: move the goal closer",
                len(distance),
                len(span)
            ),
        },
        Unreachable::TooClose { distance, minimum } => match about_wrist(distance) {
            Some((w, phi)) => format!(
                "{what} cannot be met: with the end at phi = {} deg the last link puts joint {n}'s centre at {}, {} from the base, closer than the {} {} can fold to; try another orientation",
                deg(wrap_angle(phi)),
                point(w),
                len(distance),
                len(minimum),
                before(n - 1)
            ),
            None => format!(
                "{what} is out of the robot's reach: {it} is {} from the base, closer than the arm can fold (at least {}): move the goal farther from the base",
                len(distance),
                len(minimum)
            ),
        },
        Unreachable::Orientation => {
            // The end's orientation is the base's, the fixed turns of the
            // prismatic joints and the sum of the revolute angles.
            let fixed: f64 = base.angle
                + robot
                    .joints()
                    .iter()
                    .filter_map(|j| match j.kind() {
                        JointKind::Prismatic { angle } => Some(angle),
                        JointKind::Revolute { .. } => None,
                    })
                    .sum::<f64>();
            let revolute = robot.joints().iter().filter(|j| j.is_revolute());
            let (lo, hi) = revolute.fold((0.0, 0.0), |(a, b), j| (a + j.min(), b + j.max()));
            if robot.joints().iter().any(|j| j.is_revolute()) {
                let from = wrap_angle(fixed + lo);
                format!(
                    "{what} cannot be met: the joint limits turn the end only within [{}, {}] deg: give an orientation in that range",
                    deg(from),
                    deg(from + (hi - lo))
                )
            } else {
                format!(
                    "{what} cannot be met: without a revolute joint the end always points at {} deg: give that orientation, or a position goal",
                    deg(wrap_angle(fixed))
                )
            }
        }
        Unreachable::Exhaustive => format!(
            "{what} cannot be met: no joint vector within the limits reaches it (every configuration of the {} checked): move the goal{}",
            if n == 1 {
                "joint".to_string()
            } else {
                format!("{n} joints")
            },
            if matches!(goal, Target::Pose { .. }) {
                " or change its orientation"
            } else {
                ""
            }
        ),
    }
}
