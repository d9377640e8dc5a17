//! The trajectory as a user reads it: `at(t)` and the allocation-free
//! `at_into`, the fixed-rate `sample(dt)`, exact ends, and a plan whose
//! start meets its goal (a trajectory that rests at the start).

use std::path::PathBuf;

use planar_collision::{Goal, Scene};
use planar_planner::{Plan, Planner, PlannerOptions, Stage, Trajectory, TrajectoryState};

use crate::recheck::recheck;

fn plan(name: &str) -> (Scene, Plan) {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("../../configs/scenes/{name}.toml"));
    let scene = Scene::load(path).unwrap();
    let plan = Planner::new(scene.clone(), PlannerOptions::default())
        .plan()
        .unwrap();
    (scene, plan)
}

/// Times spread over the whole motion and beyond it, the ends included.
fn times(trajectory: &Trajectory) -> Vec<f64> {
    let d = trajectory.duration();
    let mut out: Vec<f64> = (0..=97).map(|k| d * f64::from(k) / 97.0).collect();
    out.extend([-1.0, f64::NAN, d + 1.0, f64::INFINITY, 0.5 * d]);
    out
}

/// A scene whose start meets its goal (not at the zero vector: the start
/// must come from the plan), and its plan.
fn at_goal() -> (Scene, Plan) {
    let robot = planar_kinematics::paper_robot();
    let start = vec![0.3, -0.2, 0.1, 0.4, -0.5];
    let goal = Goal::Q(start.clone());
    let scene = Scene::new(robot, vec![], 0.0, start, goal).unwrap();
    let plan = Planner::new(scene.clone(), PlannerOptions::default())
        .plan()
        .unwrap();
    (scene, plan)
}

#[test]
fn a_plan_at_its_goal_rests_at_the_start() {
    let (scene, plan) = at_goal();
    let start = scene.start().to_vec();
    assert_eq!(plan.stage, Stage::AtGoal);
    assert_eq!(plan.waypoints.len(), 1);
    let trajectory = &plan.trajectory;
    assert_eq!(trajectory.duration(), 0.0);
    assert_eq!(trajectory.stops(), 0);
    assert_eq!(trajectory.dof(), 5);
    let rest = TrajectoryState {
        q: start.clone(),
        qd: vec![0.0; 5],
        qdd: vec![0.0; 5],
    };
    for t in [0.0, 0.5, 10.0, -1.0] {
        assert_eq!(trajectory.at(t), rest, "at({t})");
    }
    let samples: Vec<(f64, TrajectoryState)> = trajectory.sample(0.01).collect();
    assert_eq!(samples, vec![(0.0, rest)]);
    recheck(&scene, &plan);
}

#[test]
fn at_into_writes_what_at_returns_into_one_buffer() {
    let (_, plan) = plan("u-trap");
    let trajectory = &plan.trajectory;
    // A buffer of the wrong size is resized, then reused as it is.
    let mut state = TrajectoryState::zeros(2);
    trajectory.at_into(0.0, &mut state);
    let pointers = (state.q.as_ptr(), state.qd.as_ptr(), state.qdd.as_ptr());
    for t in times(trajectory) {
        trajectory.at_into(t, &mut state);
        assert_eq!(state, trajectory.at(t), "t = {t}");
        assert_eq!(
            (state.q.as_ptr(), state.qd.as_ptr(), state.qdd.as_ptr()),
            pointers,
            "at_into allocated at t = {t}"
        );
    }
    // A longer buffer is cut to the trajectory's joints.
    let mut long = TrajectoryState::zeros(9);
    trajectory.at_into(0.1, &mut long);
    assert_eq!(long, trajectory.at(0.1));
}

#[test]
fn the_ends_are_exact_and_at_rest() {
    for name in ["paper", "u-trap"] {
        let (scene, plan) = plan(name);
        let trajectory = &plan.trajectory;
        let start = trajectory.at(0.0);
        assert_eq!(start.q.as_slice(), scene.start(), "{name}");
        let last = plan.waypoints.last().unwrap();
        let d = trajectory.duration();
        assert!(
            (d - last.t).abs() <= 1e-9 * d.max(1.0),
            "{name}: {d} vs {}",
            last.t
        );
        for t in [d, d + 1.0, f64::INFINITY] {
            let end = trajectory.at(t);
            assert_eq!(&end.q, plan.path.last().unwrap(), "{name} at({t})");
            assert!(end.qd.iter().chain(&end.qdd).all(|&v| v == 0.0), "{name}");
        }
    }
}

#[test]
fn sample_steps_at_a_fixed_rate_and_ends_at_the_goal() {
    let (_, plan) = plan("u-trap");
    let trajectory = &plan.trajectory;
    let d = trajectory.duration();
    assert!(d > 0.0);
    // A step that divides the duration, one that does not, one longer than
    // the motion.
    for dt in [d / 50.0, 0.01, 0.0037, 2.0 * d] {
        let samples = trajectory.sample(dt);
        let expected = (d / dt).ceil() as usize + 1;
        // Where d / dt rounds up past a whole number, one sample fewer.
        assert!(
            samples.len() == expected || samples.len() + 1 == expected,
            "dt {dt}: {} samples, ceil(d / dt) + 1 = {expected}",
            samples.len()
        );
        let n = samples.len();
        let all: Vec<(f64, TrajectoryState)> = samples.collect();
        assert_eq!(all.len(), n, "dt {dt}: the length announced");
        for (k, (t, state)) in all.iter().enumerate() {
            if k + 1 < n {
                assert_eq!(*t, k as f64 * dt, "dt {dt}: sample {k}");
                assert!(*t < d, "dt {dt}: sample {k} at {t} not before the end {d}");
            } else {
                assert_eq!(*t, d, "dt {dt}: the last sample is at the duration");
            }
            assert_eq!(*state, trajectory.at(*t), "dt {dt}: sample {k}");
        }
        assert_eq!(&all[0].1.q, &plan.path[0]);
        assert_eq!(&all[n - 1].1.q, plan.path.last().unwrap());
        // Steps of dt, the last one at most dt.
        for pair in all.windows(2) {
            let step = pair[1].0 - pair[0].0;
            assert!(
                step > 0.0 && step <= dt * (1.0 + 1e-12),
                "dt {dt}: step {step}"
            );
        }
    }
}

#[test]
#[should_panic(expected = "the step must be finite and above 0 s")]
fn sample_refuses_a_step_of_zero() {
    let (_, plan) = at_goal();
    let _ = plan.trajectory.sample(0.0);
}

/// A path vertex of the wrong length is the shared joint-vector length
/// error, with the vertex (an index) and the lengths; a NaN names its
/// vertex and joint.
#[test]
fn a_bad_path_vertex_is_named_with_the_shared_length_error() {
    use planar_kinematics::QLengthError;
    use planar_planner::PathError;
    use planar_planner::trajectory::smooth_trajectory;
    let scene = Scene::new(
        planar_kinematics::paper_robot(),
        vec![],
        0.0,
        vec![0.0; 5],
        Goal::Q(vec![0.1; 5]),
    )
    .unwrap();
    let run = |path: Vec<Vec<f64>>| {
        smooth_trajectory(
            scene.checker(),
            scene.robot(),
            &path,
            &planar_planner::Timing::default(),
            &planar_planner::TrajectoryOptions::default(),
        )
        .err()
    };
    let e = run(vec![vec![0.0; 5], vec![0.1; 4]]).unwrap();
    assert_eq!(
        e,
        PathError::WrongLength {
            vertex: 1,
            length: QLengthError {
                expected: 5,
                found: 4
            }
        }
    );
    assert_eq!(
        e.to_string(),
        "path vertex 1 (an index, from 0): expected 5 joint values, found 4"
    );
    let e = run(vec![vec![0.0; 5], vec![0.1, 0.1, f64::NAN, 0.1, 0.1]]).unwrap();
    assert!(
        matches!(
            e,
            PathError::NotFinite {
                vertex: 1,
                joint: 3,
                ..
            }
        ),
        "{e}"
    );
}
