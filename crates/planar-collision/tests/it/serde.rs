//! The `serde` feature: goals and scenes survive a JSON round trip, and an
//! invalid scene (a start in collision, say) does not deserialise.
#![cfg(feature = "serde")]

use planar_collision::{Goal, Scene};
use planar_geometry::DVec2;
use planar_kinematics::Target;
use serde_json::{Value, json};

use crate::common::scenes_dir;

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

/// Every part of a scene (a scene has no `PartialEq`: its checker is a
/// cache).
fn assert_same(a: &Scene, b: &Scene) {
    assert_eq!(a.robot(), b.robot());
    assert_eq!(a.obstacles(), b.obstacles());
    assert_eq!(a.safety_distance(), b.safety_distance());
    assert_eq!(a.start(), b.start());
    assert_eq!(a.goal(), b.goal());
    assert_eq!(a.start_clearance(), b.start_clearance());
}

fn paper_scene() -> Scene {
    Scene::load(scenes_dir().join("paper.toml")).unwrap()
}

fn scene_error(value: Value) -> String {
    serde_json::from_value::<Scene>(value)
        .unwrap_err()
        .to_string()
}

#[test]
fn config_scenes_round_trip() {
    let mut count = 0;
    for entry in std::fs::read_dir(scenes_dir()).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let scene = Scene::load(&path).unwrap();
            let back = round_trip(&scene);
            assert_same(&back, &scene);
            // The robot is embedded; the file it came from is not kept.
            assert!(scene.robot_path().is_some());
            assert_eq!(back.robot_path(), None);
            count += 1;
        }
    }
    assert!(count >= 5);
}

#[test]
fn goals_round_trip() {
    for goal in [
        Goal::Target(Target::pose_deg(81.2, 88.6, -30.0)),
        Goal::Target(Target::Position(DVec2::new(1.0, -2.0))),
        Goal::Q(vec![0.1, -0.2, 0.3]),
    ] {
        assert_eq!(round_trip(&goal), goal);
    }
    assert_eq!(
        serde_json::to_value(Goal::Q(vec![1.0, 2.0])).unwrap(),
        json!({"q": [1.0, 2.0]})
    );
    assert_eq!(
        serde_json::to_value(Goal::Target(Target::Position(DVec2::new(1.0, 2.0)))).unwrap(),
        json!({"target": {"position": [1.0, 2.0]}})
    );
}

#[test]
fn invalid_scenes_do_not_deserialise() {
    let scene = paper_scene();
    let valid = serde_json::to_value(&scene).unwrap();
    let with = |key: &str, value: Value| {
        let mut v = valid.clone();
        v[key] = value;
        v
    };
    // The valid one does.
    assert!(serde_json::from_value::<Scene>(valid.clone()).is_ok());
    // A start in collision: the first sampled configuration that is not
    // free.
    let colliding = scene
        .robot()
        .sample_seeded(1, 1000)
        .into_iter()
        .find(|q| scene.checker().check(q).is_err())
        .unwrap();
    let message = scene_error(with("start", json!(colliding)));
    assert!(message.contains("key `start.q`: link"), "{message}");
    for (value, expected) in [
        // A start outside the limits (joint 1 is +-70 degrees).
        (
            with("start", json!([1.5, 0.0, 0.0, 0.0, 0.0])),
            "outside the limits",
        ),
        // One value per joint, for the start and a joint-vector goal.
        (with("start", json!([0.0, 0.0])), "has 2 values, expected 5"),
        (
            with("goal", json!({"q": [0.0]})),
            "has 1 values, expected 5",
        ),
        (with("safety_distance", json!(-1.0)), "negative"),
        // The base inside an obstacle's safety zone.
        (
            with("obstacles", json!([[[-1, -1], [1, -1], [1, 1], [-1, 1]]])),
            "base",
        ),
        // An obstacle that is no polygon.
        (
            with("obstacles", json!([[[0, 0], [1, 1]]])),
            "at least 3 vertices",
        ),
        // A robot that is no robot.
        (
            with("robot", json!({"name": "none", "joints": []})),
            "at least one joint",
        ),
    ] {
        let message = scene_error(value.clone());
        assert!(message.contains(expected), "{expected}: {message}");
    }
    // Every part is required, and nothing else is accepted.
    let mut missing = valid.clone();
    missing.as_object_mut().unwrap().remove("goal");
    assert!(scene_error(missing).contains("missing field `goal`"));
    let message = scene_error(with("robot_path", json!("robot.toml")));
    assert!(message.contains("unknown field `robot_path`"), "{message}");
}
