//! The obstacle-avoidance part of `planar demo` (Section 4, Figs. 8-11):
//! the paper's scene with its convex obstacle, and a concave U-shaped trap,
//! built in code on the embedded paper robot.

use std::fmt::Write as _;
use std::path::Path;

use planar_collision::{Goal, Scene};
use planar_geometry::{DVec2, Polygon};
use planar_kinematics::Robot;

use crate::Failure;

/// The paper's scene (Fig. 8): a 20 cm square obstacle between the
/// stretched start and the Eq. (5) pose, k = 2 cm.
pub(crate) fn paper_scene(robot: &Robot) -> Result<Scene, Failure> {
    scene(
        robot,
        &[[60.0, 20.0], [80.0, 20.0], [80.0, 40.0], [60.0, 40.0]],
        Goal::Pose {
            position: DVec2::new(81.2017, 88.6496),
            phi: (-30f64).to_radians(),
        },
    )
}

/// A concave trap like Fig. 10: a U open towards the robot, the goal deep
/// in its notch (`configs/scenes/u-trap.toml`).
#[allow(dead_code)] // Used by the plans of Figs. 10-11, next.
pub(crate) fn u_trap_scene(robot: &Robot) -> Result<Scene, Failure> {
    scene(
        robot,
        &[
            [70.0, 30.0],
            [115.0, 30.0],
            [115.0, 80.0],
            [70.0, 80.0],
            [70.0, 65.0],
            [105.0, 65.0],
            [105.0, 45.0],
            [70.0, 45.0],
        ],
        Goal::Position(DVec2::new(95.0, 55.0)),
    )
}

fn scene(robot: &Robot, polygon: &[[f64; 2]], goal: Goal) -> Result<Scene, Failure> {
    let vertices: Vec<DVec2> = polygon.iter().map(|&[x, y]| DVec2::new(x, y)).collect();
    let obstacle =
        Polygon::new(vertices).map_err(|e| Failure::io(format!("embedded demo obstacle: {e}")))?;
    Scene::new(
        robot.clone(),
        vec![obstacle],
        2.0,
        vec![0.0; robot.dof()],
        goal,
    )
    .map_err(|e| Failure::io(format!("embedded demo scene: {e}")))
}

/// Section 4: the scenes (Fig. 8) and their plans (Figs. 9-11).
pub(crate) fn plans(robot: &Robot, dir: &Path, md: &mut String) -> Result<(), Failure> {
    let _ = writeln!(md, "## Obstacle avoidance (Section 4, Figs. 8-11)\n");
    let paper = paper_scene(robot)?;
    let svg = crate::render::scene_svg(&paper, "Fig. 8 redrawn: the paper's scene");
    std::fs::write(dir.join("fig8-scene.svg"), svg)
        .map_err(|e| Failure::io(format!("{}: cannot write: {e}", dir.display())))?;
    let _ = writeln!(md, "![Fig. 8](fig8-scene.svg)\n");
    Ok(())
}
