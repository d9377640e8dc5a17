//! Goals: what the last waypoint must meet, the quick answers for goals no
//! free configuration meets (inside a safety zone, out of reach, outside
//! the limits, in collision), and several collision-free goal
//! configurations for the sampling planners.

use std::collections::HashMap;

use planar_collision::{Goal, Scene, Violation};
use planar_geometry::{DVec2, Segment, wrap_angle};
use planar_ik_projection::{Outcome, Solver, Target};
use planar_kinematics::Robot;
use rand::rngs::Xoshiro256PlusPlus;

use crate::budget::{Budget, Work};
use crate::compensator::Compensator;
use crate::error::PlanError;
use crate::space::Space;
use crate::tolerance::{ORIENTATION_TOLERANCE, POSITION_TOLERANCE};
use crate::unreachable::UnreachableGoal;

/// A goal, checked: a task-space target or a joint vector.
#[derive(Debug, Clone)]
pub(crate) enum GoalSpec {
    /// Pose or position, with the IK's first solution seeded by the start.
    Target {
        target: Target,
        first: Option<Vec<f64>>,
    },
    /// A joint vector within the limits and free.
    Q(Vec<f64>),
}

impl GoalSpec {
    /// Whether `q` meets the goal (within the planner's tolerances). A
    /// joint-vector goal is met exactly, modulo whole turns (2 pi k, to the
    /// rounding of adding them: 1e-12 relative) on continuous joints
    /// (docs/formats.md).
    pub(crate) fn met_by(&self, solver: &Solver, q: &[f64]) -> bool {
        match self {
            GoalSpec::Target { target, .. } => {
                let errors = solver.errors(target, q);
                let (pe, oe) = (errors.position, errors.orientation);
                pe <= POSITION_TOLERANCE && oe <= ORIENTATION_TOLERANCE
            }
            GoalSpec::Q(g) => {
                g.len() == q.len()
                    && solver.robot().joints().iter().zip(g.iter().zip(q)).all(
                        |(joint, (&a, &b))| {
                            a == b
                                || (joint.is_continuous()
                                    && wrap_angle(b - a).abs()
                                        <= 1e-12 * (1.0 + a.abs().max(b.abs())))
                        },
                    )
            }
        }
    }

    /// The task-space target the end point heads for: the goal itself, or
    /// the pose of a joint-vector goal.
    pub(crate) fn target(&self, robot: &Robot) -> Target {
        match self {
            GoalSpec::Target { target, .. } => *target,
            GoalSpec::Q(q) => {
                let end = robot.fk(q);
                Target::Pose {
                    position: end.translation,
                    phi: end.angle,
                }
            }
        }
    }
}

/// Checks the scene's goal and answers the hopeless ones at once.
///
/// # Errors
/// [`PlanError`] for a goal point inside a safety zone, the last link of a
/// pose goal inside one, a goal the IK proves out of reach, a joint-vector
/// goal outside the limits or in collision.
pub(crate) fn analyse(scene: &Scene, solver: &Solver) -> Result<GoalSpec, PlanError> {
    let robot = scene.robot();
    let checker = scene.checker();
    let k = scene.safety_distance();
    let target = match scene.goal() {
        Goal::Q(q) => {
            if let Err(v) = robot.check_limits(q, 0.0) {
                let joint = &robot.joints()[v.index];
                // In the caller's units: the file's, or radians from code.
                let revolute = joint.is_revolute();
                let (value, [min, max], unit) = if scene.from_file() {
                    let unit = if revolute { " deg" } else { "" };
                    (
                        joint.value_to_file_units(v.value),
                        joint.file_limits(),
                        unit,
                    )
                } else {
                    let unit = if revolute { " rad" } else { "" };
                    (v.value, [joint.min(), joint.max()], unit)
                };
                return Err(PlanError::GoalOutsideLimits {
                    joint: v.index + 1,
                    value,
                    min,
                    max,
                    unit,
                });
            }
            if let Err(v) = checker.check(q) {
                return Err(PlanError::GoalInCollision(v));
            }
            return Ok(GoalSpec::Q(q.clone()));
        }
        Goal::Target(Target::Pose { position, phi }) => Target::Pose {
            position: *position,
            phi: *phi,
        },
        Goal::Target(Target::Position(p)) => Target::Position(*p),
    };
    let point = target.position();
    // Claimed only when clearly inside: a goal on the zone's boundary is
    // left to the search (`planar check` says the same).
    if let Some((i, d)) = scene.zone_holding(point) {
        return Err(PlanError::GoalInZone {
            obstacle: i + 1,
            distance: d,
            safety_distance: k,
        });
    }
    let eps = scene.zone_edge_tolerance();
    if let (Target::Pose { position, phi }, Some(last)) = (target, robot.joints().last())
        && last.is_revolute()
        && k > 0.0
    {
        let from = position - last.h(0.0) * DVec2::from_angle(phi);
        let link = Segment::new(from, position);
        for (i, obstacle) in scene.obstacles().iter().enumerate() {
            if obstacle.distance_to_segment(&link) < k - eps {
                return Err(PlanError::GoalLinkInZone { obstacle: i + 1 });
            }
        }
    }
    match solver.solve_seeded(&target, scene.start()) {
        Outcome::Unreachable(why) => Err(PlanError::GoalUnreachable(UnreachableGoal::new(
            robot, target, why,
        ))),
        Outcome::Solved(s) => Ok(GoalSpec::Target {
            target,
            first: Some(s.q),
        }),
        Outcome::Failed => Ok(GoalSpec::Target {
            target,
            first: None,
        }),
    }
}

/// Collision-free configurations meeting the goal.
#[derive(Debug, Clone)]
pub(crate) struct GoalConfigs {
    /// Distinct (at least 0.1 apart in the weighted metric), free, within
    /// limits, meeting the goal.
    pub(crate) configs: Vec<Vec<f64>>,
}

/// Up to `count` collision-free goal configurations: the IK seeded by the
/// start, by the limit midpoints and by seeded random joint vectors, each
/// colliding solution repaired by the paper's improved IK.
///
/// # Errors
/// [`PlanError`] when none is found within the attempts.
pub(crate) fn configurations(
    scene: &Scene,
    solver: &Solver,
    compensator: &Compensator,
    goal: &GoalSpec,
    count: usize,
    rng: &mut Xoshiro256PlusPlus,
    budget: &Budget,
) -> Result<GoalConfigs, PlanError> {
    let (target, first) = match goal {
        GoalSpec::Q(q) => {
            return Ok(GoalConfigs {
                configs: vec![q.clone()],
            });
        }
        GoalSpec::Target { target, first } => (*target, first.clone()),
    };
    let robot = scene.robot();
    let checker = scene.checker();
    let space = Space::new(robot);
    let count = count.max(1);
    let max_attempts = 40 * count + 200;
    let mut configs: Vec<Vec<f64>> = Vec::new();
    let mut solved = 0usize;
    // The colliding solution that intrudes least, and its violation.
    let margin = 0.01 * robot.max_reach();
    let mut closest: Option<(f64, Violation)> = None;
    // Solutions that collide, for the clearance ascent.
    let mut colliding: Vec<Vec<f64>> = Vec::new();
    // The solutions considered so far, bit for bit, and whether each went
    // to `colliding`: the IK answers most seeds with the very same
    // solution (359 of 361 on cluttered.toml), and considering it again
    // would repeat the same work to the same end (its repair is
    // deterministic, so it would only find a configuration already kept).
    let mut seen: HashMap<Vec<u64>, bool> = HashMap::new();
    let mut consider = |q: Vec<f64>, configs: &mut Vec<Vec<f64>>| {
        let errors = solver.errors(&target, &q);
        let (pe, oe) = (errors.position, errors.orientation);
        if !(pe <= POSITION_TOLERANCE
            && oe <= ORIENTATION_TOLERANCE
            && robot.within_limits(&q, 0.0))
        {
            return;
        }
        solved += 1;
        let key: Vec<u64> = q.iter().map(|x| x.to_bits()).collect();
        if let Some(&went_colliding) = seen.get(&key) {
            // The same outcome as the first time: nothing new kept, the
            // same closest miss; a colliding one counts again for the
            // clearance ascent's ranking, as it did.
            if went_colliding {
                colliding.push(q);
            }
            return;
        }
        seen.insert(key.clone(), false);
        let q = if checker.is_free(&q) {
            q
        } else {
            if let Err(v) = checker.check(&q) {
                let f = intrusion(scene, &q, margin);
                if closest.as_ref().is_none_or(|(g, _)| f < *g) {
                    closest = Some((f, v));
                }
            }
            match compensator.repair_within(checker, &target, &q, budget, &Work::unlimited()) {
                Some(r) => r,
                None => {
                    seen.insert(key, true);
                    colliding.push(q);
                    return;
                }
            }
        };
        if configs.iter().all(|c| space.distance(c, &q) > 0.1) {
            configs.push(q);
        }
    };
    if let Some(q) = first {
        consider(q, &mut configs);
    }
    let mid = robot.mid_configuration();
    // Links that may not cross: half the seeds are near the start (free,
    // so untangled), whose IK answers keep its shape (see
    // NEAR_START_SCALES).
    let near_start = checker.self_collision();
    for attempt in 0..max_attempts {
        if configs.len() >= count || (attempt > 0 && budget.expired()) {
            break;
        }

        let seed = if attempt == 0 {
            mid.clone()
        } else if near_start && attempt % 2 == 1 {
            let scale = NEAR_START_SCALES[(attempt / 2) % NEAR_START_SCALES.len()];
            near(robot, scene.start(), scale, rng)
        } else {
            robot.sample(rng)
        };
        match solver.solve_seeded(&target, &seed) {
            Outcome::Solved(s) => consider(s.q, &mut configs),
            Outcome::Unreachable(why) => {
                return Err(PlanError::GoalUnreachable(UnreachableGoal::new(
                    robot, target, why,
                )));
            }
            Outcome::Failed => {}
        }
    }
    if configs.len() < count && !colliding.is_empty() {
        // Clearance ascent from the colliding solutions that intrude least.
        let mut ranked: Vec<(f64, Vec<f64>)> = colliding
            .into_iter()
            .map(|q| (intrusion(scene, &q, margin), q))
            .collect();
        ranked.sort_by(|a, b| a.0.total_cmp(&b.0));
        // An ascent from a solution already tried ends where it did.
        let mut tried: Vec<Vec<f64>> = Vec::new();
        for (_, q) in ranked.into_iter().take(8) {
            if configs.len() >= count || budget.expired() {
                break;
            }
            if tried.contains(&q) {
                continue;
            }
            tried.push(q.clone());
            if let Some(free) = clearance_ascent(scene, &target, &q, budget)
                && configs.iter().all(|c| space.distance(c, &free) > 0.1)
            {
                configs.push(free);
            }
        }
    }
    if !configs.is_empty() {
        return Ok(GoalConfigs { configs });
    }
    Err(match closest {
        Some((_, closest)) => PlanError::NoFreeGoalConfiguration {
            found: solved,
            closest,
        },
        None => PlanError::GoalNotSolved,
    })
}

/// Half-widths of the seeds drawn near the start for an arm whose links
/// may not cross, in radians for a joint of a whole turn (a joint's share
/// of its range otherwise), used in turn. A uniform joint vector of a long
/// chain is mostly a knot, and so is the IK's answer seeded by it: on
/// corridor-20-self no such answer was free, and a free goal configuration
/// came only from clearance ascent, on 10 of 20 seeds (the other 10 found
/// none and failed); the answers seeded near the (free, untangled) start
/// keep its shape, and free ones are found on every seed.
const NEAR_START_SCALES: [f64; 3] = [0.3, 0.6, 1.0];

/// A joint vector around `q`: each joint uniform within `scale` / (2 pi)
/// of its range either way (a continuous joint's range is its turn),
/// clamped to the limits.
fn near(robot: &Robot, q: &[f64], scale: f64, rng: &mut Xoshiro256PlusPlus) -> Vec<f64> {
    use rand::RngExt;
    let moved: Vec<f64> = robot
        .joints()
        .iter()
        .zip(q)
        .map(|(j, &x)| {
            let span = (j.max() - j.min()) / std::f64::consts::TAU;
            x + scale * span * (2.0 * rng.random::<f64>() - 1.0)
        })
        .collect();
    robot.clamp(&moved)
}

/// How far a configuration is from being free: for every link and
/// obstacle, the length of the link inside the obstacle plus how far the
/// link is within `k + margin` of it. Zero exactly when every link keeps
/// `k + margin`; continuous, and it keeps falling as a link is pulled out
/// of an obstacle (where the distance is 0 throughout).
fn intrusion(scene: &Scene, q: &[f64], margin: f64) -> f64 {
    let k = scene.safety_distance();
    let centres = scene.robot().joint_centres(q);
    let mut total = 0.0;
    for w in centres.windows(2) {
        let link = Segment::new(w[0], w[1]);
        for obstacle in scene.obstacles() {
            let d = obstacle.distance_to_segment(&link);
            if d < k + margin {
                total += (k + margin - d) + obstacle.length_inside(&link);
            }
        }
    }
    total
}

/// Clearance ascent with the end held on the goal: from a configuration
/// meeting `target` that collides, steps along the gradient of
/// [`intrusion`] projected onto the null space of the task Jacobian (the
/// joint motions that leave the end where it is, to first order), each
/// step followed by a few damped-least-squares steps that put the end back
/// on the target exactly; a step is kept when the intrusion falls. This
/// generalises the paper's compensation of Eqs. (9)-(10) (turn one joint
/// away from the zone, re-solve the rest) to every joint at once. A free
/// configuration meeting the goal, or `None` where the ascent stalls.
pub(crate) fn clearance_ascent(
    scene: &Scene,
    target: &Target,
    q: &[f64],
    budget: &Budget,
) -> Option<Vec<f64>> {
    let robot = scene.robot();
    let checker = scene.checker();
    let n = robot.dof();
    let margin = 0.01 * robot.max_reach();
    let restore = planar_ik_projection::DlsOptions {
        restarts: 0,
        iterations: 15,
        ..planar_ik_projection::DlsOptions::default()
    };
    let rows = match target {
        Target::Pose { .. } => 3,
        Target::Position(_) => 2,
    };
    let mut q = q.to_vec();
    let mut f = intrusion(scene, &q, margin);
    let mut step = 0.2;
    for _ in 0..60 {
        if checker.is_free(&q) {
            return Some(q);
        }
        if budget.expired() || step < 1e-4 {
            return None;
        }
        // The gradient by central differences, then its part in the null
        // space of J: g - J^T (J J^T)^-1 J g.
        let h = 1e-6;
        let mut g = vec![0.0; n];
        for (j, joint) in robot.joints().iter().enumerate() {
            if joint.min() == joint.max() {
                continue;
            }
            let mut a = q.clone();
            let mut b = q.clone();
            a[j] = (q[j] + h).min(joint.max());
            b[j] = (q[j] - h).max(joint.min());
            if a[j] > b[j] {
                g[j] =
                    (intrusion(scene, &a, margin) - intrusion(scene, &b, margin)) / (a[j] - b[j]);
            }
        }
        let jac = robot.jacobian(&q);
        let cols = jac.columns();
        let mut jjt = [[0.0; 3]; 3];
        let mut jg = [0.0; 3];
        for (col, gj) in cols.iter().zip(&g) {
            for r in 0..rows {
                jg[r] += col[r] * gj;
                for c in 0..rows {
                    jjt[r][c] += col[r] * col[c];
                }
            }
        }
        let y = solve_small(jjt, jg, rows)?;
        let mut d: Vec<f64> = g
            .iter()
            .zip(cols)
            .map(|(gj, col)| gj - (0..rows).map(|r| col[r] * y[r]).sum::<f64>())
            .collect();
        let norm = d.iter().map(|x| x * x).sum::<f64>().sqrt();
        if norm.is_nan() || norm <= 1e-12 {
            return None;
        }
        d.iter_mut().for_each(|x| *x /= norm);
        let mut accepted = false;
        for s in [step, 0.5 * step, 0.25 * step] {
            let trial: Vec<f64> = q.iter().zip(&d).map(|(x, dx)| x - s * dx).collect();
            let trial = robot.clamp(&trial);
            let Some(back) = planar_ik_projection::dls_solve(robot, target, Some(&trial), &restore)
            else {
                continue;
            };
            let f2 = intrusion(scene, &back, margin);
            if f2 < f && robot.within_limits(&back, 0.0) {
                q = back;
                f = f2;
                step = (2.0 * s).min(0.5);
                accepted = true;
                break;
            }
        }
        if !accepted {
            step *= 0.25;
        }
    }
    checker.is_free(&q).then_some(q)
}

/// Solves the symmetric positive definite `rows` x `rows` system `a y = b`
/// (Gaussian elimination; `None` when singular).
#[allow(clippy::needless_range_loop)] // elimination reads best with indices
fn solve_small(mut a: [[f64; 3]; 3], mut b: [f64; 3], rows: usize) -> Option<[f64; 3]> {
    for i in 0..rows {
        let p = a[i][i];
        if p.is_nan() || p.abs() <= 1e-14 {
            return None;
        }
        for r in i + 1..rows {
            let f = a[r][i] / p;
            for c in i..rows {
                a[r][c] -= f * a[i][c];
            }
            b[r] -= f * b[i];
        }
    }
    let mut y = [0.0; 3];
    for i in (0..rows).rev() {
        let s: f64 = (i + 1..rows).map(|c| a[i][c] * y[c]).sum();
        y[i] = (b[i] - s) / a[i][i];
    }
    Some(y)
}

#[cfg(test)]
mod tests {
    use planar_collision::{Goal, Scene};
    use planar_geometry::{DVec2, Transform2};
    use planar_kinematics::{Joint, Robot, Target, paper_robot};

    use crate::{PlanError, Planner, PlannerOptions};

    /// The no-path reason of `goal` for `robot` at rest at its midpoints.
    fn reason(robot: Robot, goal: Target) -> String {
        let start = robot.mid_configuration();
        let scene = Scene::new(robot, vec![], 0.0, start, Goal::Target(goal)).unwrap();
        match Planner::new(scene, PlannerOptions::default()).plan() {
            Err(e @ PlanError::GoalUnreachable(_)) => e.to_string(),
            other => panic!("expected GoalUnreachable, got {other:?}"),
        }
    }

    fn has(text: &str, parts: &[&str]) {
        for part in parts {
            assert!(text.contains(part), "{text:?} should say {part:?}");
        }
    }

    /// Issue 24 item 7: the pose (134, 0, 180 deg) of the paper robot was
    /// "distance 139 exceeds the maximum reach 130.00000017453291: move the
    /// goal closer", though the goal is 134 from the base, within the reach
    /// 135: the wrist is what is out of reach, and the orientation is what
    /// to change.
    #[test]
    fn a_pose_whose_wrist_is_out_of_reach_says_so() {
        let text = reason(
            paper_robot(),
            Target::Pose {
                position: DVec2::new(134.0, 0.0),
                phi: std::f64::consts::PI,
            },
        );
        has(
            &text,
            &[
                "the pose (134, 0, 180 deg) cannot be met",
                "with the end at phi = 180 deg the last link puts joint 5's centre at (139, 0), 139 from the base",
                "beyond the 130 the first 4 joints reach",
                "the point (134, 0) itself is within the maximum reach 135",
                "try another orientation",
            ],
        );
        assert!(!text.contains("move the goal closer"), "{text}");
        assert!(!text.contains("130.0000"), "{text}");
    }

    #[test]
    fn a_goal_point_out_of_reach_says_how_far() {
        let text = reason(paper_robot(), Target::Position(DVec2::new(200.0, 0.0)));
        has(
            &text,
            &[
                "the goal point (200, 0) is out of the robot's reach",
                "it is 200 from the base, beyond the maximum reach 135",
                "move the goal closer",
            ],
        );
        let text = reason(
            paper_robot(),
            Target::Pose {
                position: DVec2::new(10.0, 0.0),
                phi: 0.0,
            },
        );
        has(
            &text,
            &[
                "the pose (10, 0, 0 deg) is out of the robot's reach",
                "its point is 10 from the base, closer than the arm can fold",
                "move the goal farther from the base",
            ],
        );
    }

    #[test]
    fn an_orientation_out_of_the_limits_names_the_range() {
        let joint = |link| Joint::revolute_deg(link, [-10.0, 10.0]).unwrap();
        let robot = Robot::new(
            "stiff",
            Transform2::new(0.5f64.to_radians(), DVec2::ZERO),
            vec![joint(1.0), joint(1.0)],
        )
        .unwrap();
        let text = reason(
            robot,
            Target::Pose {
                position: DVec2::new(1.995, 0.0),
                phi: 90f64.to_radians(),
            },
        );
        has(
            &text,
            &[
                "the pose (1.995, 0, 90 deg) cannot be met",
                "the joint limits turn the end only within [-19.5, 20.5] deg",
            ],
        );
    }

    #[test]
    fn a_point_no_configuration_reaches_says_every_one_was_checked() {
        let robot = Robot::new(
            "narrow",
            Transform2::IDENTITY,
            vec![
                Joint::revolute_deg(1.0, [0.0, 10.0]).unwrap(),
                Joint::revolute_deg(1.0, [-170.0, 170.0]).unwrap(),
            ],
        )
        .unwrap();
        let text = reason(robot, Target::Position(DVec2::new(0.0, -1.5)));
        has(
            &text,
            &[
                "the goal point (0, -1.5) cannot be met",
                "no joint vector within the limits reaches it (every configuration of the 2 joints checked)",
                "move the goal",
            ],
        );
    }

    /// Issue 20: on corridor-20-self (20 links that may not cross, a
    /// position goal up a narrow gap) the IK seeded by uniform joint
    /// vectors answers with knots; on seeds 1 and 3 (of the 10 of 0-19)
    /// no free goal configuration was found and the plan failed. Half the
    /// seeds now lie near the (untangled) start, and free ones are found.
    #[test]
    fn a_chain_that_may_not_cross_finds_free_goal_configurations() {
        use std::time::Duration;

        use planar_ik_projection::Solver;
        use planar_kinematics::seeded_rng;

        use crate::budget::Budget;
        use crate::compensator::{Compensator, quick_options};

        let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("../../configs/scenes/corridor-20-self.toml");
        let scene = Scene::load(path).unwrap();
        let solver = Solver::new(scene.robot());
        let quick = solver.with_options_of(quick_options());
        let compensator = Compensator::from_solver(&solver);
        let goal = super::analyse(&scene, &solver).unwrap();
        for seed in [1, 3] {
            let found = super::configurations(
                &scene,
                &quick,
                &compensator,
                &goal,
                4,
                &mut seeded_rng(seed),
                &Budget::new(Duration::from_secs(60)),
            )
            .unwrap_or_else(|e| panic!("seed {seed}: {e}"));
            assert!(!found.configs.is_empty());
            for q in &found.configs {
                assert!(goal.met_by(&solver, q), "seed {seed}: misses the goal");
                assert!(scene.checker().is_free(q), "seed {seed}: not free");
            }
        }
    }
}
