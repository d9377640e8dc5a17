//! A user's program, through the public API and the prelude only: a robot
//! built in code in radians, a scene with a concave obstacle, a kept
//! planner that plans the scene's task and then others, the continuous
//! trajectory against the waypoints, and typed errors with their causes.

use std::error::Error;
use std::f64::consts::{FRAC_PI_2, PI};
use std::sync::Arc;

use planar_planner::prelude::*;

use crate::recheck::recheck;

fn arm() -> Robot {
    // Three revolute joints, limits in radians, one prismatic tip slide.
    let joints = vec![
        Joint::revolute(0.5, [-PI, PI]).unwrap(),
        Joint::revolute(0.4, [-2.5, 2.5]).unwrap(),
        Joint::revolute(0.3, [-2.5, 2.5]).unwrap(),
        Joint::prismatic(0.0, [0.0, 0.1]).unwrap(),
    ];
    Robot::new("consumer-arm", Transform2::IDENTITY, joints).unwrap()
}

fn scene() -> Scene {
    // An L-shaped (concave) obstacle to the upper right.
    let l_shape = [
        [0.6, 0.2],
        [1.0, 0.2],
        [1.0, 0.6],
        [0.85, 0.6],
        [0.85, 0.35],
        [0.6, 0.35],
    ];
    let obstacle = Polygon::new(l_shape.iter().map(|&[x, y]| DVec2::new(x, y)).collect()).unwrap();
    let goal = Goal::from(Target::Position(DVec2::new(0.2, 0.9)));
    Scene::new(arm(), vec![obstacle], 0.02, vec![0.0; 4], goal).unwrap()
}

#[test]
fn a_user_plans_replans_and_reads_the_trajectory() {
    let scene = Arc::new(scene());
    let planner = Planner::new(Arc::clone(&scene), PlannerOptions::default());
    let plan = planner.plan().unwrap();
    recheck(&scene, &plan);
    // The continuous trajectory agrees with every waypoint.
    let trajectory = &plan.trajectory;
    assert_eq!(trajectory.stops(), 0, "no stop between start and goal");
    for w in &plan.waypoints {
        let state = trajectory.at(w.t);
        for ((a, b), (va, vb)) in state.q.iter().zip(&w.q).zip(state.qd.iter().zip(&w.qd)) {
            assert!((a - b).abs() < 1e-9 && (va - vb).abs() < 1e-9);
        }
    }
    let end = trajectory.at(trajectory.duration());
    assert!(end.qd.iter().all(|v| v.abs() < 1e-9), "at rest at the end");
    // Back home, and to a pose, with the same planner.
    let here = plan.path.last().unwrap().clone();
    let home = Goal::Q(vec![0.0; 4]);
    let back = planner.plan_between(&here, home.clone()).unwrap();
    recheck(&scene.with_task(here.clone(), home).unwrap(), &back);
    let pose = Goal::from(Target::Pose {
        position: DVec2::new(-0.4, 0.6),
        phi: FRAC_PI_2,
    });
    let there = planner.plan_between(&here, pose.clone()).unwrap();
    recheck(&scene.with_task(here, pose).unwrap(), &there);
}

#[test]
fn a_user_gets_typed_errors_with_causes() {
    let scene = scene();
    let planner = Planner::new(scene.clone(), PlannerOptions::default());
    // A goal joint vector that sweeps the arm through the obstacle's zone.
    let inside = Goal::Q(vec![0.45, -0.2, 0.0, 0.05]);
    match planner.plan_between(scene.start(), inside) {
        Err(e @ PlanError::GoalInCollision(_)) => {
            assert!(e.source().is_some(), "{e}");
            assert_eq!(e.kind(), PlanErrorKind::NoPath);
        }
        other => panic!("expected GoalInCollision, got {other:?}"),
    }
    // A start of the wrong length is refused before any search.
    let err = planner
        .plan_between(&[0.0; 3], Goal::Q(vec![0.0; 4]))
        .unwrap_err();
    assert!(
        matches!(err, PlanError::InvalidTask(SceneError::QLength { .. })),
        "{err}"
    );
    // Invalid input is told apart from "no path".
    assert_eq!(err.kind(), PlanErrorKind::InvalidInput);
    // Options a user gets wrong are named, not a burnt budget.
    let mut options = PlannerOptions::default();
    options.rrt.range = f64::NAN;
    let err = Planner::new(scene, options).plan().unwrap_err();
    assert!(err.to_string().contains("rrt.range"), "{err}");
    assert_eq!(err.kind(), PlanErrorKind::InvalidInput);
    // Library messages name no command-line flag.
    assert!(!err.to_string().contains("--"), "{err}");
}

/// A goal outside the limits is reported in the units the caller gave it:
/// radians for a scene built in code, degrees for one read from a file.
#[test]
fn a_goal_outside_the_limits_is_told_in_the_callers_units() {
    let scene = scene();
    assert!(!scene.from_file());
    let planner = Planner::new(scene.clone(), PlannerOptions::default());
    let err = planner
        .plan_between(scene.start(), Goal::Q(vec![0.0, 2.75, 0.0, 0.0]))
        .unwrap_err();
    assert_eq!(
        err.to_string(),
        "the goal q2 = 2.75 rad is outside its limits [-2.5, 2.5] rad: give a goal within the limits",
    );
    assert_eq!(err.kind(), PlanErrorKind::NoPath);
    // The same robot from a file, limits in degrees.
    let dir = std::env::temp_dir().join(format!("planar-units-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("arm.toml"),
        "name = \"arm\"\n[[joints]]\ntype = \"revolute\"\nlink = 0.5\nlimits_deg = [-90.0, 90.0]\n[[joints]]\ntype = \"revolute\"\nlink = 0.4\nlimits_deg = [-90.0, 90.0]\n",
    )
    .unwrap();
    let text = "robot = \"arm.toml\"\nsafety_distance = 0.0\n[start]\nq = [0.0, 0.0]\n[goal]\nq = [0.0, 100.0]\n";
    let loaded = Scene::from_toml_str(text, &dir).unwrap();
    assert!(loaded.from_file());
    let err = Planner::new(loaded.clone(), PlannerOptions::default())
        .plan()
        .unwrap_err();
    assert_eq!(
        err.to_string(),
        "the goal q2 = 100 deg is outside its limits [-90, 90] deg: give a goal within the limits",
    );
    let err = Planner::new(loaded.clone(), PlannerOptions::default())
        .plan_between(loaded.start(), Goal::Q(vec![0.0, 100f64.to_radians()]))
        .unwrap_err();
    // plan_between takes internal units, so its goal is in radians too.
    assert!(err.to_string().contains(" rad is outside"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}
