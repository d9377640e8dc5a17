//! The obstacle-avoidance part of `planar demo` (Section 4, Figs. 8-11):
//! the paper's scene with its convex obstacle, and a concave U-shaped trap,
//! built in code on the embedded paper robot.

use std::fmt::Write as _;
use std::path::Path;
use std::time::Duration;

use planar_collision::{Goal, Scene};
use planar_geometry::{DVec2, Polygon};
use planar_kinematics::Robot;
use planar_planner::{Method, Plan, PlanError, Planner, PlannerOptions};

use crate::Failure;
use planar_kinematics::Target;

/// The paper's scene (Figs. 8-9, `configs/scenes/paper.toml`): a 20 cm
/// square obstacle where the plain IK's arm passes on its way from the
/// stretched start to the Eq. (5) pose, k = 2 cm.
pub(crate) fn paper_scene(robot: &Robot) -> Result<Scene, Failure> {
    scene(
        robot,
        &[[40.0, 60.0], [60.0, 60.0], [60.0, 80.0], [40.0, 80.0]],
        Goal::Target(Target::Pose {
            position: DVec2::new(81.2017, 88.6496),
            phi: (-30f64).to_radians(),
        }),
    )
}

/// A concave trap like Fig. 10: a U open towards the robot, the goal deep
/// in its notch (`configs/scenes/u-trap.toml`).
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
        Goal::Target(Target::Position(DVec2::new(95.0, 55.0))),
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

/// Plans `scene` by `method` (seed 1, a 5 s budget).
fn plan(scene: &Scene, method: Method) -> Result<Plan, PlanError> {
    let options = PlannerOptions {
        method,
        timeout: Duration::from_secs(5),
        ..PlannerOptions::default()
    };
    Planner::new(scene.clone(), options).plan()
}

/// Writes one figure atomically, like every file the CLI writes.
fn write(dir: &Path, name: &str, svg: &str) -> Result<(), Failure> {
    crate::output::write_file(&dir.join(name), svg)
}

fn describe(result: &Result<Plan, PlanError>) -> String {
    match result {
        Ok(plan) => format!(
            "ok ({}), {} path vertices, {} waypoints, planned in {:.1} ms, motion {:.2} s",
            plan.stage.name(),
            plan.path.len(),
            plan.waypoints.len(),
            plan.elapsed.as_secs_f64() * 1e3,
            plan.waypoints.last().map_or(0.0, |w| w.t)
        ),
        Err(why) => format!("no path: {}", crate::plan::with_hint(why)),
    }
}

fn qs(plan: &Plan) -> Vec<Vec<f64>> {
    plan.waypoints.iter().map(|w| w.q.clone()).collect()
}

/// Section 4: the scenes (Fig. 8) and their plans (Figs. 9-11).
pub(crate) fn plans(robot: &Robot, dir: &Path, md: &mut String) -> Result<(), Failure> {
    let _ = writeln!(md, "## Obstacle avoidance (Section 4, Figs. 8-11)\n");
    let paper = paper_scene(robot)?;
    write(
        dir,
        "fig8-scene.svg",
        &crate::render::scene_svg(
            &paper,
            "Fig. 8 redrawn: the paper's scene, obstacle 1 and its zone",
        ),
    )?;
    let _ = writeln!(md, "![Fig. 8](fig8-scene.svg)\n");
    let by_paper = plan(&paper, Method::Paper);
    let full = plan(&paper, Method::Full);
    let astar = plan(&paper, Method::AStar);
    let _ = writeln!(md, "The paper's scene, convex obstacle (Fig. 9):\n");
    let _ = writeln!(md, "- the paper's method: {}", describe(&by_paper));
    let _ = writeln!(md, "- the full planner: {}", describe(&full));
    let _ = writeln!(md, "- A* on a joint grid: {}", describe(&astar));
    if let (Ok(f), Ok(a)) = (&full, &astar) {
        let _ = writeln!(
            md,
            "- the full planner is {:.0}x faster than A* here (one run; `docs/benchmarks.md` has the medians over 20 seeds).",
            a.elapsed.as_secs_f64() / f.elapsed.as_secs_f64().max(1e-9)
        );
    }
    if let Ok(p) = &by_paper {
        write(
            dir,
            "fig9-convex.svg",
            &crate::render::scene_plan_svg(
                &paper,
                &qs(p),
                "Fig. 9 redrawn: the paper's method around a convex obstacle",
            ),
        )?;
        let _ = writeln!(md, "\n![Fig. 9](fig9-convex.svg)\n");
    }
    let trap = u_trap_scene(robot)?;
    let by_paper = plan(&trap, Method::Paper);
    let full = plan(&trap, Method::Full);
    let _ = writeln!(md, "A concave trap (Figs. 10-11):\n");
    let _ = writeln!(md, "- the paper's method: {}", describe(&by_paper));
    let _ = writeln!(md, "- the full planner: {}\n", describe(&full));
    write(
        dir,
        "fig10-concave.svg",
        &crate::render::scene_svg(
            &trap,
            "Fig. 10 redrawn: a concave zone the paper's method cannot enter",
        ),
    )?;
    let _ = writeln!(md, "![Fig. 10](fig10-concave.svg)\n");
    if let Ok(p) = &full {
        write(
            dir,
            "fig11-full-planner.svg",
            &crate::render::scene_plan_svg(
                &trap,
                &qs(p),
                "Fig. 11 redrawn: the full planner enters the trap",
            ),
        )?;
        let _ = writeln!(md, "![Fig. 11](fig11-full-planner.svg)\n");
    }
    Ok(())
}
