//! The `serde` feature: plans, with their waypoints and trajectories,
//! survive a JSON round trip, and a malformed trajectory does not
//! deserialise.
#![cfg(feature = "serde")]

use std::path::PathBuf;

use planar_collision::Scene;
use planar_planner::{
    PathPiece, Plan, Planner, PlannerOptions, Stage, Trajectory, TrajectoryState, Waypoint,
};
use serde_json::{Value, json};

/// `value` serialised and deserialised: through JSON text, as a user
/// would, and exactly, through `serde_json::Value` (serde_json's default
/// parser may read a float back an ulp off).
fn round_trip<T>(value: &T) -> T
where
    T: serde::Serialize + serde::de::DeserializeOwned,
{
    let text = serde_json::to_string(value).unwrap();
    let _: T = serde_json::from_str(&text).unwrap();
    serde_json::from_value(serde_json::to_value(value).unwrap()).unwrap()
}

fn plan(name: &str) -> Plan {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("../../configs/scenes/{name}.toml"));
    let scene = Scene::load(path).unwrap();
    Planner::new(scene, PlannerOptions::default())
        .plan()
        .unwrap()
}

#[test]
fn plans_round_trip() {
    for name in ["paper", "u-trap"] {
        let plan = plan(name);
        let back = round_trip(&plan);
        assert_eq!(back, plan, "{name}");
        // The trajectory answers the same at any time.
        let duration = plan.trajectory.duration();
        assert_eq!(back.trajectory.duration(), duration);
        for k in 0..=20 {
            let t = duration * f64::from(k) / 20.0;
            assert_eq!(back.trajectory.at(t), plan.trajectory.at(t));
        }
        assert_eq!(
            back.trajectory.path_sections(),
            plan.trajectory.path_sections()
        );
    }
}

#[test]
fn the_parts_round_trip() {
    let plan = plan("paper");
    let waypoint: &Waypoint = &plan.waypoints[plan.waypoints.len() / 2];
    assert_eq!(round_trip(waypoint), *waypoint);
    let state: TrajectoryState = plan.trajectory.at(0.5 * plan.trajectory.duration());
    assert_eq!(round_trip(&state), state);
    for section in plan.trajectory.path_sections() {
        let pieces: Vec<PathPiece> = round_trip(&section);
        assert_eq!(pieces, section);
    }
    assert_eq!(round_trip(&plan.elapsed), plan.elapsed);
    // A stage is written as its name.
    for stage in [
        Stage::AtGoal,
        Stage::Paper,
        Stage::PaperVia,
        Stage::Direct,
        Stage::Rrt,
        Stage::AStar,
        Stage::Kpiece,
    ] {
        assert_eq!(serde_json::to_value(stage).unwrap(), json!(stage.name()));
        assert_eq!(round_trip(&stage), stage);
    }
}

#[test]
fn malformed_trajectories_do_not_deserialise() {
    let plan = plan("paper");
    let valid = serde_json::to_value(&plan.trajectory).unwrap();
    assert!(serde_json::from_value::<Trajectory>(valid.clone()).is_ok());
    let edited = |edit: &dyn Fn(&mut Value)| {
        let mut v = valid.clone();
        edit(&mut v);
        serde_json::from_value::<Trajectory>(v)
            .unwrap_err()
            .to_string()
    };
    for (message, expected) in [
        (edited(&|v| v["scale"] = json!(0.0)), "`scale` 0"),
        (
            edited(&|v| v["dof"] = json!(4)),
            "every point must be 4 finite values",
        ),
        (
            edited(&|v| v["steps"] = json!([])),
            "one sampling step per section",
        ),
        (
            // A section without pieces.
            edited(&|v| v["sections"][0][0]["pieces"] = json!([])),
            "section 0 has no pieces",
        ),
        (
            // A time grid one point short.
            edited(&|v| {
                v["sections"][0][1]["t"].as_array_mut().unwrap().pop();
            }),
            "the profile needs",
        ),
        (
            // Time running backwards.
            edited(&|v| v["sections"][0][1]["t"][1] = json!(-1.0)),
            "non-decreasing",
        ),
        (
            // No section at all: not even a plan at its goal has none.
            edited(&|v| {
                v["sections"] = json!([]);
                v["steps"] = json!([]);
                v["dwells"] = json!([]);
            }),
            "at least one section",
        ),
        (edited(&|v| v["extra"] = json!(1)), "unknown field `extra`"),
    ] {
        assert!(message.contains(expected), "{expected}: {message}");
    }
    // A plan with such a trajectory does not deserialise either.
    let mut bad = serde_json::to_value(&plan).unwrap();
    bad["trajectory"]["scale"] = json!(-1.0);
    assert!(serde_json::from_value::<Plan>(bad).is_err());
}
