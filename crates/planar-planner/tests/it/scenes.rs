//! The planner on the scenes of `configs/scenes`.

use std::path::PathBuf;

use planar_collision::{Goal, Scene};
use planar_geometry::DVec2;
use planar_planner::{Method, PlanError, Planner, PlannerOptions, Stage};

use crate::recheck::recheck;
use planar_kinematics::Target;

fn scene(name: &str) -> Scene {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("../../configs/scenes/{name}.toml"));
    Scene::load(path).unwrap()
}

/// The default options with `method` and `seed`, and a deadline generous
/// enough that a loaded machine cannot turn a plan into a timeout: what a
/// plan computes is bounded by counts of work, the clock only cancels.
fn options(method: Method, seed: u64) -> PlannerOptions {
    PlannerOptions {
        method,
        seed,
        timeout: std::time::Duration::from_secs(600),
        ..PlannerOptions::default()
    }
}

#[test]
fn every_solvable_scene_is_planned_and_rechecked() {
    for name in ["paper", "u-trap", "narrow-passage", "cluttered"] {
        let scene = scene(name);
        for seed in 0..3 {
            let plan = Planner::new(scene.clone(), options(Method::Full, seed))
                .plan()
                .unwrap_or_else(|e| panic!("{name} seed {seed}: {e}"));
            eprintln!(
                "{name} seed {seed}: {:?}, {} vertices, {} waypoints, {:.1} ms, duration {:.2} s",
                plan.stage,
                plan.path.len(),
                plan.waypoints.len(),
                plan.elapsed.as_secs_f64() * 1e3,
                plan.waypoints.last().unwrap().t
            );
            recheck(&scene, &plan);
        }
    }
}

#[test]
fn paper_method_solves_the_convex_scene() {
    let scene = scene("paper");
    let plan = Planner::new(scene.clone(), options(Method::Paper, 1))
        .plan()
        .unwrap();
    assert_eq!(plan.stage, Stage::Paper);
    recheck(&scene, &plan);
}

#[test]
fn paper_method_fails_in_the_concave_trap_where_the_full_planner_succeeds() {
    let scene = scene("u-trap");
    let err = Planner::new(scene.clone(), options(Method::Paper, 1))
        .plan()
        .unwrap_err();
    assert!(matches!(err, PlanError::PaperFailed(_)), "{err}");
    eprintln!("u-trap, paper's method: {err}");
    let plan = Planner::new(scene.clone(), options(Method::Full, 1))
        .plan()
        .unwrap();
    assert_ne!(plan.stage, Stage::Paper);
    recheck(&scene, &plan);
}

#[test]
fn goal_in_zone_is_no_path_quickly() {
    let scene = scene("goal-in-zone");
    let started = std::time::Instant::now();
    let err = Planner::new(scene.clone(), options(Method::Full, 1))
        .plan()
        .unwrap_err();
    assert!(
        matches!(err, PlanError::GoalInZone { obstacle: 1, .. }),
        "{err}"
    );
    assert!(started.elapsed().as_millis() < 100);
}

#[test]
fn same_seed_same_plan() {
    for name in ["u-trap", "narrow-passage"] {
        let scene = scene(name);
        let a = Planner::new(scene.clone(), options(Method::Full, 7))
            .plan()
            .unwrap();
        let b = Planner::new(scene.clone(), options(Method::Full, 7))
            .plan()
            .unwrap();
        assert_eq!(a.waypoints, b.waypoints);
    }
}

#[test]
fn astar_on_the_paper_scene() {
    let scene = scene("paper");
    let plan = Planner::new(scene.clone(), options(Method::AStar, 1))
        .plan()
        .unwrap();
    eprintln!(
        "A*: {} vertices, {:.1} ms",
        plan.path.len(),
        plan.elapsed.as_secs_f64() * 1e3
    );
    recheck(&scene, &plan);
}

/// A two-joint arm whose first joint has `limits` (TOML lines), from
/// `[0, 0]` to `[0.5, 0.5]` radians.
fn slow_scene(limits: &str) -> Scene {
    let robot = planar_kinematics::Robot::from_toml_str(&format!(
        r#"
        name = "slow"
        [[joints]]
        type = "revolute"
        link = 1.0
        limits_deg = [-90.0, 90.0]
        {limits}
        [[joints]]
        type = "revolute"
        link = 1.0
        limits_deg = [-90.0, 90.0]
        "#
    ))
    .unwrap();
    let goal = planar_collision::Goal::Q(vec![0.5, 0.5]);
    Scene::new(robot, vec![], 0.0, vec![0.0, 0.0], goal).unwrap()
}

#[test]
fn a_very_slow_joint_is_a_clear_no_path_not_longer_steps() {
    // 28.6 degrees at 1e-3 deg/s: 28,648 s, beyond the 1000 s (100,000
    // waypoints at 10 ms) a plan may last. It used to give 20,001
    // waypoints 1.4 s apart.
    let scene = slow_scene(
        "max_velocity = 1e-3
max_acceleration = 1e-3",
    );
    let err = Planner::new(scene, options(Method::Full, 1))
        .plan()
        .unwrap_err();
    let text = err.to_string();
    let PlanError::MotionTooLong(planar_planner::PathError::TooLong {
        duration,
        longest,
        waypoints,
        joint,
        field,
        ..
    }) = err
    else {
        panic!("{err}");
    };
    assert!(duration > 28_000.0, "{duration}");
    assert_eq!(
        (waypoints, joint, field),
        (planar_planner::timing::MAX_WAYPOINTS, 1, "max_velocity")
    );
    assert!((longest - 999.99).abs() < 1e-9, "{longest}");
    assert!(
        text.contains("joint 1's max_velocity sets the pace: raise it")
            && text.contains("1000.0 s"),
        "{text}"
    );
    // 1e-9 deg/s: 2.9e10 s, and too small for waypoints 10 ms apart to
    // show as well; the duration is the reason given.
    let scene = slow_scene(
        "max_velocity = 1e-9
max_acceleration = 1e-9",
    );
    let err = Planner::new(scene, options(Method::Full, 1))
        .plan()
        .unwrap_err();
    assert!(matches!(err, PlanError::MotionTooLong { .. }), "{err}");
    // A motion within the bound keeps the 10 ms step: 1000 s at most.
    let scene = slow_scene(
        "max_velocity = 0.1
max_acceleration = 0.1",
    );
    let plan = Planner::new(scene.clone(), options(Method::Full, 1))
        .plan()
        .unwrap();
    let duration = plan.waypoints.last().unwrap().t;
    assert!(duration > 280.0 && duration < 1000.0, "{duration}");
    assert!(plan.waypoints.len() > 28_000);
    for w in plan.waypoints.windows(2) {
        assert!(w[1].t - w[0].t <= 0.01 + 1e-12);
    }
    recheck(&scene, &plan);
}

#[test]
fn limits_too_small_for_the_steps_are_a_clear_no_path() {
    // 1e-9 deg/s^2 on a joint whose values reach 28.6 degrees: doubles
    // there are 3.6e-15 degrees apart, which over (10 ms)^2 is 3.6e-11
    // deg/s^2, too near the limit for second differences to keep it. A
    // short motion (5.7e-9 degrees in 4.8 s) is refused for that, not
    // timed wrongly.
    let robot = planar_kinematics::Robot::from_toml_str(
        r#"
        name = "fine"
        [[joints]]
        type = "revolute"
        link = 1.0
        limits_deg = [-90.0, 90.0]
        max_acceleration = 1e-9
        "#,
    )
    .unwrap();
    let start = vec![0.5];
    let goal = planar_collision::Goal::Q(vec![0.5 + 1e-10]);
    let scene = Scene::new(robot, vec![], 0.0, start, goal).unwrap();
    let err = Planner::new(scene, options(Method::Full, 1))
        .plan()
        .unwrap_err();
    let text = err.to_string();
    assert!(matches!(err, PlanError::LimitTooFine(_)), "{text}");
    assert!(
        text.contains("joint 1's max_acceleration, 1e-9 deg/s^2")
            && text.contains("give at least 6.361e-7 deg/s^2"),
        "{text}"
    );
}

#[test]
fn start_at_the_goal_is_one_waypoint() {
    let robot = planar_kinematics::paper_robot();
    let goal = planar_collision::Goal::Q(vec![0.0; 5]);
    let scene = Scene::new(robot, vec![], 0.0, vec![0.0; 5], goal).unwrap();
    let plan = Planner::new(scene.clone(), options(Method::Full, 1))
        .plan()
        .unwrap();
    assert_eq!(plan.waypoints.len(), 1);
    recheck(&scene, &plan);
}

#[test]
fn plans_keep_the_planning_margin() {
    for name in ["u-trap", "narrow-passage", "paper"] {
        let scene = scene(name);
        let plan = Planner::new(scene.clone(), options(Method::Full, 2))
            .plan()
            .unwrap();
        let margin = planar_planner::PLANNING_MARGIN * scene.robot().max_reach();
        let k = scene.safety_distance();
        for w in plan.path.windows(2) {
            for s in 0..=200 {
                let u = f64::from(s) / 200.0;
                let q: Vec<f64> = w[0]
                    .iter()
                    .zip(&w[1])
                    .map(|(a, b)| a + u * (b - a))
                    .collect();
                for row in scene.checker().distance_table(&q) {
                    for d in row {
                        assert!(d >= k + margin, "{name}: {d} < {k} + {margin}");
                    }
                }
            }
        }
    }
}

/// The budget holds on long arms: a 100-joint chain with a crowded
/// position goal answers within a few times its 300 ms budget (it used to
/// run 30 s and more: sub-chain IK solvers built without a look at the
/// clock, each quadratic to cubic in the chain's length).
#[test]
fn a_long_arm_keeps_to_its_budget() {
    use planar_collision::Goal;
    use planar_geometry::{DVec2, Polygon, Transform2};
    use planar_kinematics::{Joint, Robot};
    let n = 100;
    let joints = (0..n)
        .map(|_| Joint::revolute_deg(1.0 / n as f64, [-30.0, 30.0]).unwrap())
        .collect();
    let robot = Robot::new("chain-100", Transform2::IDENTITY, joints).unwrap();
    let block = Polygon::new(vec![
        DVec2::new(0.6, 0.3),
        DVec2::new(0.8, 0.3),
        DVec2::new(0.8, 0.5),
        DVec2::new(0.6, 0.5),
    ])
    .unwrap();
    let scene = Scene::new(
        robot,
        vec![block],
        0.01,
        vec![0.0; n],
        Goal::Target(Target::Position(DVec2::new(0.3, 0.6))),
    )
    .unwrap();
    let started = std::time::Instant::now();
    let options = PlannerOptions {
        timeout: std::time::Duration::from_millis(300),
        ..PlannerOptions::default()
    };
    let result = Planner::new(scene.clone(), options).plan();
    let elapsed = started.elapsed();
    assert!(elapsed.as_secs_f64() < 5.0, "{elapsed:?}: {result:?}");
    if let Ok(plan) = result {
        recheck(&scene, &plan);
    }
}

/// The projection planner plans the 10-link self-collision horn (OMPL's
/// chain problem with self-intersection), and the whole plan passes the
/// independent re-check (every motion free of walls and of
/// self-collision); the same seed gives the same plan.
#[test]
fn the_projection_planner_plans_the_self_collision_horn() {
    let scene = scene("horn-10-self");
    let plan = Planner::new(scene.clone(), options(Method::Kpiece, 2))
        .plan()
        .unwrap();
    assert_eq!(plan.stage, Stage::Kpiece);
    recheck(&scene, &plan);
    for w in plan.path.windows(2) {
        assert!(scene.checker().check_motion(&w[0], &w[1]).is_free());
    }
    let again = Planner::new(scene.clone(), options(Method::Kpiece, 2))
        .plan()
        .unwrap();
    assert_eq!(again.path, plan.path);
    assert_eq!(again.waypoints, plan.waypoints);
}

/// Options a library user passes are validated before any search: a NaN
/// or zero step is an error at once, not a silent burn of the budget.
#[test]
fn invalid_options_are_refused_at_once() {
    let scene = scene("u-trap");
    let cases = [
        PlannerOptions {
            rrt: planar_planner::RrtOptions {
                range: f64::NAN,
                ..Default::default()
            },
            ..PlannerOptions::default()
        },
        PlannerOptions {
            rrt: planar_planner::RrtOptions {
                resolution: 0.0,
                ..Default::default()
            },
            ..PlannerOptions::default()
        },
        PlannerOptions {
            rrt: planar_planner::RrtOptions {
                max_nodes: 0,
                ..Default::default()
            },
            ..PlannerOptions::default()
        },
        PlannerOptions {
            paper: planar_planner::PaperOptions {
                step: -1.0,
                ..Default::default()
            },
            ..PlannerOptions::default()
        },
        PlannerOptions {
            paper: planar_planner::PaperOptions {
                max_solves: 0,
                ..Default::default()
            },
            ..PlannerOptions::default()
        },
        PlannerOptions {
            kpiece: planar_planner::KpieceOptions {
                range: f64::NAN,
                ..Default::default()
            },
            ..PlannerOptions::default()
        },
        PlannerOptions {
            kpiece: planar_planner::KpieceOptions {
                cell_size: 0.0,
                ..Default::default()
            },
            ..PlannerOptions::default()
        },
        PlannerOptions {
            kpiece: planar_planner::KpieceOptions {
                goal_bias: 1.5,
                ..Default::default()
            },
            ..PlannerOptions::default()
        },
        PlannerOptions {
            kpiece: planar_planner::KpieceOptions {
                min_valid_fraction: f64::NAN,
                ..Default::default()
            },
            ..PlannerOptions::default()
        },
        PlannerOptions {
            kpiece: planar_planner::KpieceOptions {
                max_expansions: 0,
                ..Default::default()
            },
            ..PlannerOptions::default()
        },
    ];
    for options in cases {
        let started = std::time::Instant::now();
        let shown = format!("{options:?}");
        let result = Planner::new(scene.clone(), options).plan();
        assert!(
            matches!(result, Err(PlanError::InvalidOptions(_))),
            "{shown}: {result:?}"
        );
        assert!(started.elapsed() < std::time::Duration::from_secs(1));
    }
}

/// A planner is kept: built once for u-trap, it plans the scene's task,
/// then back from where that plan ended to the start, and two other tasks
/// from two threads at once; every plan is rechecked in its own task.
#[test]
fn a_kept_planner_plans_between_any_start_and_goal() {
    fn send_and_sync<T: Send + Sync>() {}
    send_and_sync::<Planner>();
    let scene = std::sync::Arc::new(scene("u-trap"));
    let planner = Planner::new(std::sync::Arc::clone(&scene), options(Method::Full, 1));
    let there = planner.plan().unwrap();
    recheck(&scene, &there);
    let end = there.path.last().unwrap().clone();
    let home = Goal::Q(scene.start().to_vec());
    let back = planner.plan_between(&end, home.clone()).unwrap();
    recheck(&scene.with_task(end.clone(), home).unwrap(), &back);
    assert_eq!(back.path.last().unwrap().as_slice(), scene.start());
    let tasks = [
        Goal::Target(Target::Position(DVec2::new(95.0, 55.0))),
        Goal::Target(Target::Pose {
            position: DVec2::new(60.0, 100.0),
            phi: 90f64.to_radians(),
        }),
    ];
    std::thread::scope(|s| {
        for goal in tasks {
            let (planner, scene, end) = (&planner, &scene, &end);
            s.spawn(move || {
                let plan = planner.plan_between(end, goal.clone()).unwrap();
                recheck(&scene.with_task(end.clone(), goal).unwrap(), &plan);
            });
        }
    });
}

#[test]
fn a_task_that_does_not_fit_the_scene_is_invalid() {
    let scene = scene("paper");
    let planner = Planner::new(scene.clone(), options(Method::Full, 1));
    let goal = Goal::Q(vec![0.0; 5]);
    for start in [
        vec![0.0; 4],
        vec![f64::NAN; 5],
        vec![3.0, 0.0, 0.0, 0.0, 0.0],
    ] {
        let err = planner.plan_between(&start, goal.clone()).unwrap_err();
        assert!(matches!(err, PlanError::InvalidTask(_)), "{err}");
        assert!(std::error::Error::source(&err).is_some());
    }
    let err = planner
        .plan_between(&[0.0; 5], Goal::Q(vec![0.0; 6]))
        .unwrap_err();
    assert!(matches!(err, PlanError::InvalidTask(_)), "{err}");
}
