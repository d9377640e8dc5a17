//! Cyclic coordinate descent with joint limits: the classic geometric
//! baseline. Each sweep visits the joints from the tip to the base and sets
//! each, in closed form, to bring the end point nearest the target, clamped
//! into its limits. In pose mode the end orientation is decoupled as usual:
//! the sweep aims the centre of the last revolute joint at the wrist point
//! and the last joint then takes up the orientation if its limits allow.

use planar_geometry::{DVec2, wrap_angle};
use planar_kinematics::{JointKind, Robot, seeded_rng};

use crate::Target;
use crate::angles::fit_angle;

/// Budget of the CCD baseline.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CcdOptions {
    /// Sweeps per start.
    pub sweeps: usize,
    /// Random restarts after the first start.
    pub restarts: usize,
    /// Seed of the restart generator.
    pub seed: u64,
}

impl Default for CcdOptions {
    fn default() -> CcdOptions {
        CcdOptions {
            sweeps: 200,
            restarts: 20,
            seed: 0x00cc_d5ee,
        }
    }
}

/// One CCD run on the chain [0, k) towards `point`, from `q`.
fn sweep_chain(
    robot: &Robot,
    k: usize,
    point: DVec2,
    q: &mut [f64],
    sweeps: usize,
    tol: f64,
) -> bool {
    let joints = robot.joints();
    let mut centres = Vec::with_capacity(robot.dof() + 1);
    for _ in 0..sweeps {
        robot.joint_centres_into(q, &mut centres);
        if centres[k].distance(point) <= tol {
            return true;
        }
        for i in (0..k).rev() {
            robot.joint_centres_into(q, &mut centres);
            let end = centres[k];
            let centre = centres[i];
            match joints[i].kind() {
                JointKind::Revolute { .. } => {
                    let a = end - centre;
                    let b = point - centre;
                    if a.length_squared() == 0.0 || b.length_squared() == 0.0 {
                        continue;
                    }
                    let turn = a.perp_dot(b).atan2(a.dot(b));
                    let wanted = q[i] + turn;
                    q[i] = fit_angle(wanted, joints[i].min(), joints[i].max(), q[i])
                        .unwrap_or_else(|| {
                            // Clamp to the limit nearer in angle.
                            let (lo, hi) = (joints[i].min(), joints[i].max());
                            if wrap_angle(wanted - lo).abs() <= wrap_angle(wanted - hi).abs() {
                                lo
                            } else {
                                hi
                            }
                        });
                }
                JointKind::Prismatic { .. } => {
                    let next = centres[i + 1];
                    let dir = next - centre;
                    let unit = if q[i] > 0.0 && dir.length_squared() > 0.0 {
                        dir / dir.length()
                    } else {
                        // Direction of the slide from the heading before it.
                        let c: f64 = robot.base().angle
                            + joints[..=i]
                                .iter()
                                .zip(q.iter())
                                .map(|(j, &v)| j.theta(v))
                                .sum::<f64>();
                        DVec2::new(c.cos(), c.sin())
                    };
                    let delta = (point - end).dot(unit);
                    q[i] = (q[i] + delta).clamp(joints[i].min(), joints[i].max());
                }
            }
        }
    }
    robot.joint_centres_into(q, &mut centres);
    centres[k].distance(point) <= tol
}

/// The CCD baseline: returns a joint vector meeting `target` to 1e-9
/// (scaled by the reach), or `None` when the budget is spent.
pub fn ccd_solve(robot: &Robot, target: &Target, options: &CcdOptions) -> Option<Vec<f64>> {
    let n = robot.dof();
    let tol = crate::tolerance::tight_position_tolerance(robot);
    let mut rng = seeded_rng(options.seed);
    let mut q = robot.mid_configuration();
    let last = robot.joints().iter().rposition(|j| j.is_revolute());
    for attempt in 0..=options.restarts {
        if attempt > 0 {
            q = robot.sample(&mut rng);
        }
        let solved = match (*target, last) {
            (Target::Pose { position, phi }, Some(o)) if o + 1 == n => {
                let link = robot.joints()[o].h(0.0);
                let wrist = position - link * DVec2::new(phi.cos(), phi.sin());
                if sweep_chain(robot, o, wrist, &mut q, options.sweeps, tol) {
                    let c: f64 = robot.base().angle
                        + robot.joints()[..o]
                            .iter()
                            .zip(q.iter())
                            .map(|(j, &v)| j.theta(v))
                            .sum::<f64>();
                    let j = &robot.joints()[o];
                    match fit_angle(phi - c, j.min(), j.max(), q[o]) {
                        Some(v) => {
                            q[o] = v;
                            true
                        }
                        None => false,
                    }
                } else {
                    false
                }
            }
            (Target::Pose { .. }, _) => false,
            (Target::Position(p), _) => sweep_chain(robot, n, p, &mut q, options.sweeps, tol),
        };
        if solved {
            let end = robot.fk(&q);
            let ok_pos = end.translation.distance(target.position()) <= tol;
            let ok_ori = match *target {
                Target::Pose { phi, .. } => wrap_angle(phi - end.angle).abs() <= 1e-9,
                Target::Position(_) => true,
            };
            if ok_pos && ok_ori {
                return Some(q);
            }
        }
    }
    None
}
