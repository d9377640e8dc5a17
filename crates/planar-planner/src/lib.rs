//! Obstacle-avoiding, time-parameterised motions for planar serial
//! manipulators: the paper's Section 4, made complete.
//!
//! A [`Planner`] takes a [`Scene`](planar_collision::Scene) (robot,
//! obstacles, safety distance k, start, goal) and returns a [`Plan`]: the
//! path's vertices in joint space, each straight motion between them
//! certified free by the collision crate, and timed waypoints that respect
//! every joint's velocity and acceleration limits, starting and ending at
//! rest. Or a [`PlanError`] with a reason a user can act on.
//!
//! * [`paper`]: the paper's method (Section 4.2): the end point's path by
//!   interpolation, the IK seeded by the previous configuration, the
//!   interference judgment, and the improved IK with the Delta
//!   compensation of Eqs. (9)-(10). It solves convex obstacles (Fig. 9) and
//!   fails in concave traps (Fig. 10).
//! * [`rrt`]: RRT-Connect in joint space towards several goal
//!   configurations from the IK, where the paper's method fails; then
//!   [`smooth`] shortcuts the path.
//! * [`astar`]: A* on a joint-space grid, the paper's comparison baseline.
//! * [`timing`]: the time-optimal profile along the path and its sampling.
//!
//! `docs/planner.md` maps the paper to the code. Depends on
//! planar-geometry, planar-kinematics, planar-ik-projection and
//! planar-collision only. Internal units are radians and the robot file's
//! length unit; seeded generators make plans deterministic.
//!
//! # Example
//! ```
//! use planar_planner::prelude::*;
//!
//! // The paper's scene (configs/scenes/paper.toml): its robot, one square
//! // obstacle, k = 2, from the stretched arm to the pose of Eq. (5).
//! let square = [[40.0, 60.0], [60.0, 60.0], [60.0, 80.0], [40.0, 80.0]];
//! let obstacle = Polygon::new(square.iter().map(|&[x, y]| DVec2::new(x, y)).collect())?;
//! let goal = Goal::Target(Target::Pose {
//!     position: DVec2::new(81.2017, 88.6496),
//!     phi: (-30f64).to_radians(),
//! });
//! let robot = paper_robot();
//! let scene = Scene::new(robot, vec![obstacle], 2.0, vec![0.0; 5], goal)?;
//! let plan = Planner::new(scene.clone(), PlannerOptions::default()).plan()?;
//! let first = &plan.waypoints[0];
//! assert_eq!((first.t, first.q.as_slice()), (0.0, scene.start()));
//! let last = plan.waypoints.last().unwrap();
//! let end = scene.robot().fk(&last.q);
//! assert!((end.translation.x - 81.2017).abs() < 1e-6);
//! assert!((end.translation.y - 88.6496).abs() < 1e-6);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![cfg_attr(not(test), warn(unused_crate_dependencies))]
// A library never prints: results and errors go to the caller (its unit
// tests may, and see the dev-dependencies).
#![cfg_attr(not(test), warn(clippy::print_stdout, clippy::print_stderr))]

/// Everything one plan needs, in one `use`:
/// `use planar_planner::prelude::*;` brings the scene and its parts (robot,
/// joints, obstacles, goals and targets), the planner, its options and
/// answers.
pub mod prelude {
    pub use crate::{
        Method, Plan, PlanError, PlanErrorKind, Planner, PlannerOptions, Stage, Trajectory,
        TrajectoryState, Waypoint,
    };
    pub use planar_collision::{CollisionChecker, Goal, Scene, SceneError};
    pub use planar_geometry::{DVec2, Polygon, Transform2};
    pub use planar_kinematics::{Joint, Robot, Target, paper_robot};
}

pub mod astar;
mod budget;
mod compensator;
mod error;
mod goal;
pub mod kpiece;
mod nodes;
mod options;
pub mod paper;
mod plan;
pub mod rrt;
pub mod smooth;
pub mod space;
pub mod timing;
mod tolerance;
pub mod trajectory;
mod unreachable;

pub use astar::AStarOptions;
pub use compensator::Compensator;
pub use error::{AStarFailure, OptionsError, PaperFailure, PlanError, PlanErrorKind};
pub use kpiece::KpieceOptions;
pub use options::{DEFAULT_SEED, DEFAULT_TIMEOUT_MS, Method, PlannerOptions};
pub use paper::PaperOptions;
pub use plan::{
    PLANNING_MARGIN, PROJECTION_MIN_JOINTS, PROJECTION_MIN_JOINTS_WALLS, Plan, Planner, Stage,
};
pub use rrt::RrtOptions;
pub use space::Space;
pub use timing::{PathError, Timing, Waypoint};
pub use trajectory::{PathPiece, Trajectory, TrajectoryOptions, TrajectoryState};
pub use unreachable::UnreachableGoal;

/// The README's example, compiled and run as a doc test.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
