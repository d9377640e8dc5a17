//! Scenes: a robot, obstacles, a safety distance, a start and a goal, as in
//! the scene file of `docs/formats.md`, validated on construction.

use std::path::{Path, PathBuf};

use planar_geometry::{DVec2, Polygon};
use planar_kinematics::{Robot, Target};

use crate::checker::CollisionChecker;
use crate::error::SceneError;
use crate::report::{Clearance, Violation};
use crate::zone::SafetyZone;

/// Where the motion should end (internal units: radians, lengths).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "snake_case")
)]
pub enum Goal {
    /// The end of the arm at a pose or a position ([`Target`], radians).
    Target(Target),
    /// This joint vector.
    Q(Vec<f64>),
}

impl From<Target> for Goal {
    fn from(target: Target) -> Goal {
        Goal::Target(target)
    }
}

impl Goal {
    /// The task-space target, unless the goal is a joint vector.
    pub fn target(&self) -> Option<&Target> {
        match self {
            Goal::Target(t) => Some(t),
            Goal::Q(_) => None,
        }
    }
}

/// A validated scene: the robot's start is within its limits and free, the
/// base outside every safety zone.
///
/// The goal is only checked for form (finite numbers, one value per joint
/// for a joint vector): whether it can be reached, and reached without
/// collision, is the planner's question (a goal inside a safety zone is a
/// valid scene without a path).
///
/// With the `serde` feature a scene serialises as its `robot`,
/// `obstacles`, `safety_distance`, `start` and `goal` (internal units, not
/// the scene file's format; the robot is embedded and
/// [`robot_path`](Scene::robot_path) is not kept) and deserialises through
/// [`Scene::new`], so an invalid scene is a deserialisation error.
#[derive(Debug, Clone)]
pub struct Scene {
    robot_path: Option<PathBuf>,
    checker: CollisionChecker,
    start: Vec<f64>,
    goal: Goal,
    /// The units the start and goal were given in (and messages use).
    units: Units,
}

impl Scene {
    /// A scene from its parts, in internal units (`start` and a `Goal::Q` in
    /// radians for revolute joints).
    ///
    /// # Errors
    /// [`SceneError`] for a bad safety distance, a start or goal of the wrong
    /// length or with non-finite values, the base inside a safety zone, a
    /// start outside the limits or in collision, with an obstacle or (with
    /// self-collision) with itself (in that order).
    pub fn new(
        robot: Robot,
        obstacles: Vec<Polygon>,
        safety_distance: f64,
        start: Vec<f64>,
        goal: Goal,
    ) -> Result<Scene, SceneError> {
        Scene::build(
            robot,
            obstacles,
            safety_distance,
            start,
            goal,
            Units::Internal,
        )
    }

    /// [`Scene::new`], its errors in `units` (a scene file's loader asks
    /// for file units: degrees for revolute angles).
    pub(crate) fn build(
        robot: Robot,
        obstacles: Vec<Polygon>,
        safety_distance: f64,
        start: Vec<f64>,
        goal: Goal,
        units: Units,
    ) -> Result<Scene, SceneError> {
        check_task(&robot, &start, &goal)?;
        let checker = CollisionChecker::new(robot, obstacles, safety_distance)?;
        if let Some((obstacle, distance)) = checker.base_violation() {
            let base = checker.robot().base().translation;
            return Err(SceneError::BaseInZone {
                obstacle: obstacle + 1,
                base: [base.x, base.y],
                distance,
                safety_distance,
            });
        }
        Scene::validated(None, checker, start, goal, units)
    }

    /// The same robot and obstacles with another start and goal (internal
    /// units), validated like [`Scene::new`] but reusing this scene's
    /// checker (its broad phase and safety zones are not rebuilt): what a
    /// planner that is kept between tasks plans in.
    ///
    /// # Errors
    /// [`SceneError`] for a start or goal of the wrong length or with
    /// non-finite values, a start outside the limits or in collision.
    pub fn with_task(&self, start: Vec<f64>, goal: Goal) -> Result<Scene, SceneError> {
        check_task(self.robot(), &start, &goal)?;
        Scene::validated(
            self.robot_path.clone(),
            self.checker.clone(),
            start,
            goal,
            Units::Internal,
        )
    }

    /// The start's limits and freedom, on a checker whose base is known to
    /// be outside every zone.
    fn validated(
        robot_path: Option<PathBuf>,
        checker: CollisionChecker,
        start: Vec<f64>,
        goal: Goal,
        units: Units,
    ) -> Result<Scene, SceneError> {
        let safety_distance = checker.safety_distance();
        if let Err(v) = checker.robot().check_limits(&start, 0.0) {
            let joint = &checker.robot().joints()[v.index];
            let (value, [min, max], unit) = match units {
                Units::File => (
                    joint.value_to_file_units(v.value),
                    joint.file_limits(),
                    if joint.is_revolute() { " deg" } else { "" },
                ),
                Units::Internal => (
                    v.value,
                    [joint.min(), joint.max()],
                    if joint.is_revolute() { " rad" } else { "" },
                ),
            };
            return Err(SceneError::StartOutsideLimits {
                joint: v.index + 1,
                value,
                min,
                max,
                unit,
            });
        }
        match checker.check(&start) {
            Ok(()) => {}
            Err(Violation::Obstacle(p)) => {
                return Err(SceneError::StartInCollision {
                    link: p.link + 1,
                    obstacle: p.obstacle + 1,
                    distance: p.distance,
                    safety_distance,
                    half_width: 0.5 * checker.robot().joints()[p.link].width(),
                });
            }
            Err(Violation::SelfCollision(p)) => {
                return Err(SceneError::StartInSelfCollision {
                    first: p.first + 1,
                    second: p.second + 1,
                    distance: p.distance,
                    required: p.required,
                    always: checker
                        .always_colliding_pair()
                        .filter(|a| (a.first, a.second) == (p.first, p.second))
                        .map(|a| a.distance),
                });
            }
            Err(Violation::NonFinite { link }) => {
                return Err(SceneError::NotFinite {
                    key: "start.q",
                    index: Some(link + 1),
                    value: start[link],
                });
            }
        }
        Ok(Scene {
            robot_path,
            checker,
            start,
            goal,
            units,
        })
    }

    pub(crate) fn with_robot_path(mut self, path: PathBuf) -> Scene {
        self.robot_path = Some(path);
        self
    }

    /// The robot file the scene was loaded with (resolved against the scene
    /// file's folder); `None` for a scene built with [`Scene::new`].
    pub fn robot_path(&self) -> Option<&Path> {
        self.robot_path.as_deref()
    }

    /// The robot.
    pub fn robot(&self) -> &Robot {
        self.checker.robot()
    }

    /// The obstacles, in file order.
    pub fn obstacles(&self) -> &[Polygon] {
        self.checker.obstacles()
    }

    /// The safety distance k.
    pub fn safety_distance(&self) -> f64 {
        self.checker.safety_distance()
    }

    /// The start joint vector (internal units).
    pub fn start(&self) -> &[f64] {
        &self.start
    }

    /// Whether the start and goal came from a scene file, in its units
    /// (degrees for revolute angles; [`Scene::load`], [`Scene::from_toml_str`]),
    /// rather than from code in internal units ([`Scene::new`],
    /// [`Scene::with_task`]): the units messages about them use. Both are
    /// stored in internal units either way.
    pub fn from_file(&self) -> bool {
        self.units == Units::File
    }

    /// The goal (internal units).
    pub fn goal(&self) -> &Goal {
        &self.goal
    }

    /// The collision checker for this scene (built once, with its broad
    /// phase).
    pub fn checker(&self) -> &CollisionChecker {
        &self.checker
    }

    /// The start's clearance: the nearest link and obstacle and their
    /// distance (the start is free, so no violation).
    pub fn start_clearance(&self) -> Clearance {
        self.checker.clearance(&self.start)
    }

    /// Every obstacle's safety zone as a shape, in obstacle order.
    pub fn safety_zones(&self) -> Vec<SafetyZone> {
        self.obstacles()
            .iter()
            .map(|p| SafetyZone::new(p, self.safety_distance()))
            .collect()
    }

    /// How far inside a safety zone a point or segment must be to be
    /// clearly held by it, length units: 1e-9 of the robot's reach, at
    /// least 1e-9 ([`Scene::zone_holding`], and the planner's check of a
    /// pose goal's last link).
    pub fn zone_edge_tolerance(&self) -> f64 {
        1e-9 * self.robot().max_reach().max(1.0)
    }

    /// The first obstacle (0-based index) whose safety zone clearly holds
    /// `point`, with the point's distance from it, length units: closer
    /// than k by more than [`Scene::zone_edge_tolerance`], or for
    /// k = 0 strictly inside the polygon by that much. A point on the
    /// zone's edge is not held: no configuration whose end point is there
    /// is free, but the search decides, so `planar check` and `planar
    /// plan` both leave it to the planner.
    pub fn zone_holding(&self, point: DVec2) -> Option<(usize, f64)> {
        let k = self.safety_distance();
        let eps = self.zone_edge_tolerance();
        self.obstacles()
            .iter()
            .enumerate()
            .find_map(|(i, obstacle)| {
                let d = obstacle.distance_to_point(point);
                let inside = if k > 0.0 {
                    d < k - eps
                } else {
                    obstacle.contains_point(point)
                        && d == 0.0
                        && obstacle.edges().all(|e| e.distance_to_point(point) > eps)
                };
                inside.then_some((i, d))
            })
    }
}

/// The units a scene's errors are given in: those of the caller.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Units {
    /// Radians for revolute angles ([`Scene::new`], [`Scene::with_task`]).
    Internal,
    /// Degrees for revolute angles (scene files).
    File,
}

fn finite(key: &'static str, values: &[f64]) -> Result<(), SceneError> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => Err(SceneError::NotFinite {
            key,
            index: Some(i + 1),
            value: values[i],
        }),
    }
}

/// The form of a start and goal for `robot`: one finite value per joint,
/// a finite goal.
fn check_task(robot: &Robot, start: &[f64], goal: &Goal) -> Result<(), SceneError> {
    let length = |key: &'static str, found: usize| SceneError::QLength {
        key,
        robot: planar_kinematics::toml_util::clip(robot.name()),
        length: planar_kinematics::QLengthError {
            expected: robot.dof(),
            found,
        },
    };
    if start.len() != robot.dof() {
        return Err(length("start.q", start.len()));
    }
    finite("start.q", start)?;
    match goal {
        Goal::Q(q) => {
            if q.len() != robot.dof() {
                return Err(length("goal.q", q.len()));
            }
            finite("goal.q", q)?;
        }
        Goal::Target(Target::Pose { position, phi }) => {
            finite("goal.pose", &[position.x, position.y, *phi])?;
        }
        Goal::Target(Target::Position(position)) => {
            finite("goal.position", &[position.x, position.y])?
        }
    }
    Ok(())
}
