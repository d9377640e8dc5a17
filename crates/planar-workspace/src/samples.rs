//! What the ray search tests membership with: the robot's IK frame
//! ([`IkFrame`], scaled to a reach near 1) and the Monte Carlo samples of
//! end points (uniform, or at a fixed orientation).

use planar_geometry::{DVec2, Transform2};
use planar_kinematics::{Joint, JointKind, Robot};

/// The frame the membership tests run in: the robot scaled by a power of
/// two to a reach near 1, its base moved to the origin (the angle kept).
/// Scaling by a power of two is exact in floating point, so a joint vector
/// answers the same target in both frames (prismatic values scaled), and
/// the IK, whose own thresholds are tuned for arms of everyday size, sees
/// every robot at the same scale: a membership test does not depend on
/// the units of the file. The ray's points are base + r u, so the IK's
/// targets are `scale` r u, with no subtraction.
#[derive(Debug, Clone)]
pub(crate) struct IkFrame {
    pub(crate) robot: Robot,
    /// Length in the IK's frame per length unit of the robot: 2^k.
    pub(crate) scale: f64,
    /// The base point in this frame (the origin).
    pub(crate) origin: DVec2,
}

impl IkFrame {
    pub(crate) fn new(robot: &Robot) -> IkFrame {
        let reach = robot.max_reach();
        let k = if reach.is_normal() {
            (-reach.log2().round()).clamp(-1000.0, 1000.0) as i32
        } else {
            0
        };
        let scale = 2f64.powi(k);
        let joints: Option<Vec<Joint>> = robot
            .joints()
            .iter()
            .map(|j| match j.kind() {
                JointKind::Revolute { link } => Joint::revolute(link * scale, [j.min(), j.max()]),
                JointKind::Prismatic { angle } => {
                    Joint::prismatic(angle, [j.min() * scale, j.max() * scale])
                }
            })
            .map(Result::ok)
            .collect();
        let base = Transform2::new(robot.base().angle, DVec2::ZERO);
        match joints.and_then(|joints| Robot::new(robot.name(), base, joints).ok()) {
            Some(scaled) => IkFrame {
                robot: scaled,
                scale,
                origin: DVec2::ZERO,
            },
            // Not expected (the scaled values are as valid as the
            // originals): the robot as it is.
            None => IkFrame {
                robot: robot.clone(),
                scale: 1.0,
                origin: robot.base().translation,
            },
        }
    }

    /// A joint vector of the robot in this frame (prismatic values scaled).
    pub(crate) fn q_in_frame(&self, q: &[f64]) -> Vec<f64> {
        self.map(q, self.scale)
    }

    /// A joint vector of this frame for the robot.
    pub(crate) fn q_of_robot(&self, q: &[f64]) -> Vec<f64> {
        self.map(q, 1.0 / self.scale)
    }

    pub(crate) fn map(&self, q: &[f64], factor: f64) -> Vec<f64> {
        q.iter()
            .zip(self.robot.joints())
            .map(|(&v, j)| if j.is_revolute() { v } else { v * factor })
            .collect()
    }
}

/// Polar angles and radii about the base of the end points of `count`
/// seeded uniform joint vectors: the Monte Carlo baseline of the workspace.
/// The samples are those of `robot.sample_seeded(seed, count)`, drawn one
/// at a time: the memory is that of the answer, whatever the robot's
/// length.
pub fn monte_carlo_radii(robot: &Robot, count: usize, seed: u64) -> Vec<(f64, f64)> {
    uniform_samples(robot, count, seed)
        .map(|(a, r, _)| (a, r))
        .collect()
}

/// The samples of `robot.sample_seeded(seed, count)`, one at a time, as
/// (polar angle, radius, q) of their end points about the base.
pub(crate) fn uniform_samples(
    robot: &Robot,
    count: usize,
    seed: u64,
) -> impl Iterator<Item = (f64, f64, Vec<f64>)> + '_ {
    let base = robot.base().translation;
    let mut rng = planar_kinematics::seeded_rng(seed);
    (0..count).map(move |_| {
        let q = robot.sample(&mut rng);
        let v = robot.fk(&q).translation - base;
        (v.y.atan2(v.x), v.length(), q)
    })
}

/// Polar angles and radii of end points at orientation `phi` (radians):
/// uniform samples of joints 1..n-1, the last (revolute) joint turned to
/// meet `phi` where its limits allow (drawn one at a time). None unless
/// the last joint is revolute.
pub(crate) fn orientation_samples(
    robot: &Robot,
    phi: f64,
    count: usize,
    seed: u64,
) -> impl Iterator<Item = (f64, f64, Vec<f64>)> + '_ {
    let n = robot.dof();
    let last = robot.joints()[n - 1];
    let count = if last.is_revolute() { count } else { 0 };
    let base = robot.base();
    let mut rng = planar_kinematics::seeded_rng(seed);
    (0..count)
        .map(move |_| robot.sample(&mut rng))
        .filter_map(move |mut q| {
            q[n - 1] = 0.0;
            let c = robot.fk(&q).angle;
            let want = phi - c;
            planar_geometry::fit_angle(want, last.min(), last.max(), last.min(), 0.0).map(|theta| {
                q[n - 1] = theta;
                let v = robot.fk(&q).translation - base.translation;
                (v.y.atan2(v.x), v.length(), q)
            })
        })
}
