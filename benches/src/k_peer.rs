//! The [`k`] crate (openrr's kinematics library) as a peer IK solver.
//!
//! [`k_chain`] builds, for a planar [`Robot`], the equivalent 3D
//! `k::SerialChain<f64>` with all motion in the XY plane. Our joint i is the
//! unit transform Rot(theta_i) Trans(h_i, 0); a k node applies its fixed
//! origin, then its joint motion. So:
//!
//! - node 1's origin is the base pose, Trans(bx, by, 0) Rot_z(b);
//! - a revolute joint is a `Rotational` joint about z; its fixed link h_i
//!   becomes a translation (h_i, 0, 0) in the *next* node's origin;
//! - a prismatic joint is a `Linear` joint along its local x; its fixed angle
//!   theta_i is a rotation Rot_z(theta_i) at the end of its own origin (after
//!   the previous link's translation, before the slide);
//! - a fixed `end` node carries the last revolute link (or nothing after a
//!   prismatic joint), so k's end transform is our end pose.
//!
//! k's joint positions are then exactly our internal units: theta_i in
//! radians for revolute joints, h_i for prismatic ones. The limits are the
//! robot's, as `k::joint::Range`.
//!
//! [`KPeer`] runs k's `JacobianIkSolver` with `Constraints` that ignore z and
//! the x/y rotations (and, for position targets, the z rotation too) from the
//! limit midpoint and then from seeded random restarts within the limits, the
//! budget of the DLS baseline.

use k::joint::Range;
use k::{
    Constraints, InverseKinematicsSolver, Isometry3, JacobianIkSolver, JointType, NodeBuilder,
    SerialChain, Translation3, UnitQuaternion, Vector3,
};
use planar_ik_projection::Target;
use planar_kinematics::{JointKind, Robot, seeded_rng};

/// The transform Trans(x, y, 0) Rot_z(angle).
fn planar_isometry(x: f64, y: f64, angle: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(x, y, 0.0),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), angle),
    )
}

/// The k chain of `robot`: one movable node per joint (`j1`..`jn`, base to
/// tip) and a fixed `end` node. Its joint positions are our joint vectors.
pub fn k_chain(robot: &Robot) -> SerialChain<f64> {
    let base = robot.base();
    // The fixed transform still to apply before the next node's motion.
    let mut pending = planar_isometry(base.translation.x, base.translation.y, base.angle);
    let mut nodes = Vec::with_capacity(robot.dof() + 1);
    for (i, joint) in robot.joints().iter().enumerate() {
        let (joint_type, origin, next) = match joint.kind() {
            JointKind::Revolute { link } => (
                JointType::Rotational {
                    axis: Vector3::z_axis(),
                },
                pending,
                planar_isometry(link, 0.0, 0.0),
            ),
            JointKind::Prismatic { angle } => (
                JointType::Linear {
                    axis: Vector3::x_axis(),
                },
                pending * planar_isometry(0.0, 0.0, angle),
                Isometry3::identity(),
            ),
        };
        nodes.push(
            NodeBuilder::new()
                .name(&format!("j{}", i + 1))
                .joint_type(joint_type)
                .limits(Some(Range::new(joint.min(), joint.max())))
                .origin(origin)
                .into_node(),
        );
        pending = next;
    }
    let end = NodeBuilder::new().name("end").origin(pending).into_node();
    if let Some(last) = nodes.last() {
        end.set_parent(last);
    }
    for pair in nodes.windows(2) {
        pair[1].set_parent(&pair[0]);
    }
    // The chain holds every node (k's parent links are weak references).
    SerialChain::from_end(&end)
}

/// The end pose of a k chain, as our planar (x, y, angle): the z-rotation
/// angle in (-pi, pi].
pub fn k_end_pose(arm: &SerialChain<f64>) -> (f64, f64, f64) {
    let end = arm.end_transform();
    let t = end.translation.vector;
    let (_, _, yaw) = end.rotation.euler_angles();
    (t.x, t.y, yaw)
}

/// Budget of the k peer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KOptions {
    /// Most random restarts (the first start is the limit midpoint).
    pub restarts: usize,
    /// k's `num_max_try`: Jacobian steps per start.
    pub iterations: usize,
    /// k's `jacobian_multiplier` (step scale; k's default is 0.5).
    pub multiplier: f64,
    /// Seed of the restart generator.
    pub seed: u64,
}

impl Default for KOptions {
    /// The DLS baseline's restarts and seed (100 restarts); 30 full Newton
    /// steps (multiplier 1) per start. k's default multiplier 0.5 converges
    /// only linearly: with 60 steps per start it has the same success here
    /// and takes 2-4 times as long.
    fn default() -> KOptions {
        KOptions {
            restarts: 100,
            iterations: 30,
            multiplier: 1.0,
            seed: 0x00d1_5ba5,
        }
    }
}

/// k's `JacobianIkSolver` on the k chain of one robot, with restarts.
///
/// k keeps the joint state inside the chain's nodes (shared, locked), so a
/// `KPeer` solves one target at a time: give each thread its own.
pub struct KPeer {
    robot: Robot,
    arm: SerialChain<f64>,
    solver: JacobianIkSolver<f64>,
    pose: Constraints,
    position: Constraints,
    options: KOptions,
}

impl KPeer {
    /// The k peer of `robot` with the default budget.
    pub fn new(robot: &Robot) -> KPeer {
        KPeer::with_options(robot, KOptions::default())
    }

    /// The k peer of `robot` with budget `options`. k stops a start when the
    /// position error is below 1e-9 of the reach and the angle error below
    /// 1e-9 rad (the DLS baseline's tolerances).
    pub fn with_options(robot: &Robot, options: KOptions) -> KPeer {
        let planar = Constraints {
            position_z: false,
            rotation_x: false,
            rotation_y: false,
            ..Constraints::default()
        };
        KPeer {
            robot: robot.clone(),
            arm: k_chain(robot),
            solver: JacobianIkSolver::new(
                1e-9 * robot.max_reach().max(1.0),
                1e-9,
                options.multiplier,
                options.iterations.max(1),
            ),
            position: Constraints {
                rotation_z: false,
                ..planar.clone()
            },
            pose: planar,
            options,
        }
    }

    /// The k chain the peer solves on.
    pub fn chain(&self) -> &SerialChain<f64> {
        &self.arm
    }

    /// Solves `target`; the first answer (joint vector, our units) that
    /// `accept` takes, or `None` when the budget is spent.
    ///
    /// k refuses a target with more constrained coordinates than joints, so
    /// a pose target on a robot of fewer than 3 joints is solved for its
    /// position and the orientation is left to `accept`.
    pub fn solve(&self, target: &Target, accept: impl Fn(&[f64]) -> bool) -> Option<Vec<f64>> {
        let (goal, constraints) = match *target {
            Target::Pose { position, phi } if self.robot.dof() >= 3 => {
                (planar_isometry(position.x, position.y, phi), &self.pose)
            }
            Target::Pose { position, .. } | Target::Position(position) => {
                (planar_isometry(position.x, position.y, 0.0), &self.position)
            }
        };
        let mut rng = seeded_rng(self.options.seed);
        for attempt in 0..=self.options.restarts {
            let start = if attempt == 0 {
                self.robot.mid_configuration()
            } else {
                self.robot.sample(&mut rng)
            };
            self.arm.set_joint_positions_clamped(&start);
            if self
                .solver
                .solve_with_constraints(&self.arm, &goal, constraints)
                .is_ok()
            {
                let q = self.arm.joint_positions();
                if accept(&q) {
                    return Some(q);
                }
            }
        }
        None
    }
}
