//! The pictures `planar render` draws, as functions of the library types,
//! for front ends other than the command line (the Python package's
//! `_repr_svg_` and `Plan.animate`). Each returns the SVG text the
//! command writes for the same input, byte for byte: see `planar render`
//! in `docs/formats.md` for what is drawn.
//!
//! Joint vectors are in internal units (radians, lengths). The `title` is
//! the picture's `<title>` and the legend's first line (the command uses
//! the input file's name).

use planar_collision::Scene;
use planar_kinematics::Robot;

use crate::render;

/// The robot alone, as `planar render ROBOT [--q Q]` draws it: at `q`, or
/// with `None` at the midpoints of its joint limits.
///
/// # Panics
/// If `q` does not hold one value per joint.
pub fn robot_svg(robot: &Robot, q: Option<&[f64]>, title: &str) -> String {
    render::robot_svg(robot, q, title)
}

/// A scene at its start, as `planar render SCENE` draws it.
pub fn scene_svg(scene: &Scene, title: &str) -> String {
    render::scene_svg(scene, title)
}

/// A scene with a motion drawn over it, as `planar render SCENE --plan
/// PLAN.json` draws it: `path` holds the motion's joint vectors (the plan's
/// waypoints), from the start to the goal.
///
/// # Panics
/// If a joint vector does not hold one value per joint of the scene's
/// robot.
pub fn scene_plan_svg(scene: &Scene, path: &[Vec<f64>], title: &str) -> String {
    render::scene_plan_svg(scene, path, title)
}

/// A scene with a timed motion, the arm moving along it, as `planar render
/// SCENE --plan PLAN.json --animate` draws it: `waypoints` are (t, q)
/// pairs, t in seconds, non-decreasing. The animation (SMIL) loops over
/// the motion's duration; a motion of no duration gives the still
/// picture of [`scene_plan_svg`].
///
/// # Panics
/// If a joint vector does not hold one value per joint of the scene's
/// robot.
pub fn animated_scene_plan_svg(
    scene: &Scene,
    waypoints: &[(f64, Vec<f64>)],
    title: &str,
) -> String {
    let path: Vec<Vec<f64>> = waypoints.iter().map(|(_, q)| q.clone()).collect();
    let still = scene_plan_svg(scene, &path, title);
    crate::render_animate::animate(&still, scene.robot(), waypoints)
}
