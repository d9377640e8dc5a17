//! The `serde` feature: robots, joints and targets survive a JSON round
//! trip exactly, and invalid robots and joints do not deserialise.
#![cfg(feature = "serde")]

use std::f64::consts::FRAC_PI_2;

use planar_geometry::{DVec2, Transform2};
use planar_kinematics::{Joint, JointKind, Robot, Target, random_robot, seeded_rng};
use serde_json::{Value, json};

/// `value` serialised and deserialised: through JSON text, as a user
/// would (serde_json's default parser may read a float back an ulp off,
/// which must not make valid data invalid), and exactly, through
/// `serde_json::Value`.
fn round_trip<T>(value: &T) -> T
where
    T: serde::Serialize + serde::de::DeserializeOwned,
{
    let text = serde_json::to_string(value).unwrap();
    let _: T = serde_json::from_str(&text).unwrap();
    serde_json::from_value(serde_json::to_value(value).unwrap()).unwrap()
}

/// The deserialisation error of `value` as a `Robot` or `Joint`.
fn robot_error(value: Value) -> String {
    serde_json::from_value::<Robot>(value)
        .unwrap_err()
        .to_string()
}

fn joint_error(value: Value) -> String {
    serde_json::from_value::<Joint>(value)
        .unwrap_err()
        .to_string()
}

#[test]
fn config_robots_round_trip() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../configs/robots");
    let mut count = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let robot = Robot::load(&path).unwrap();
            assert_eq!(round_trip(&robot), robot, "{}", path.display());
            count += 1;
        }
    }
    assert!(count >= 3);
}

#[test]
fn random_and_coded_robots_round_trip() {
    let mut rng = seeded_rng(13);
    for _ in 0..200 {
        let robot = random_robot(&mut rng, 1..=8).unwrap();
        assert_eq!(round_trip(&robot), robot);
    }
    // Built from radians, with rates in internal units: the limits in
    // radians and in degrees both come back exactly.
    let joints = vec![
        Joint::revolute(1.0, [-1.57, 1.57])
            .unwrap()
            .with_max_velocity(2.0)
            .unwrap()
            .with_max_jerk(50.0)
            .unwrap(),
        Joint::prismatic(0.1, [0.5, 2.0])
            .unwrap()
            .with_max_acceleration(3.0)
            .unwrap(),
        Joint::revolute_deg(0.0, [-33.3, 71.7]).unwrap(),
    ];
    let base = Transform2::new(0.3, DVec2::new(-1.0, 2.5));
    let robot = Robot::new("coded", base, joints)
        .unwrap()
        .with_length_unit("m");
    let back = round_trip(&robot);
    assert_eq!(back, robot);
    assert_eq!(
        back.joints()[0].file_limits(),
        robot.joints()[0].file_limits()
    );
    assert_eq!(back.joints()[0].min(), -1.57);
    assert_eq!(back.joints()[2].file_limits(), [-33.3, 71.7]);
    assert_eq!(back.length_unit(), Some("m"));
}

#[test]
fn targets_and_kinds_round_trip() {
    for target in [
        Target::pose_deg(1.0, -2.0, 33.0),
        Target::Position(DVec2::new(0.25, 1e-9)),
    ] {
        assert_eq!(round_trip(&target), target);
    }
    assert_eq!(
        serde_json::to_value(Target::Position(DVec2::new(1.0, 2.0))).unwrap(),
        json!({"position": [1.0, 2.0]})
    );
    for kind in [
        JointKind::Revolute { link: 2.0 },
        JointKind::Prismatic { angle: -0.5 },
    ] {
        assert_eq!(round_trip(&kind), kind);
    }
}

#[test]
fn hand_written_robot_deserialises() {
    // `file_limits`, the rates, `length_unit` and `base` may be left out.
    let robot: Robot = serde_json::from_value(json!({
        "name": "2r",
        "joints": [
            {"kind": {"revolute": {"link": 1.0}}, "min": -FRAC_PI_2, "max": FRAC_PI_2},
            {"kind": {"prismatic": {"angle": 0.0}}, "min": 0.0, "max": 0.5,
             "max_velocity": 0.1}
        ]
    }))
    .unwrap();
    assert_eq!(robot.dof(), 2);
    assert_eq!(robot.base(), Transform2::IDENTITY);
    assert_eq!(robot.joints()[0].max(), FRAC_PI_2);
    assert!((robot.joints()[0].file_limits()[1] - 90.0).abs() < 1e-12);
    assert_eq!(robot.joints()[1].file_limits(), [0.0, 0.5]);
    assert_eq!(robot.joints()[1].max_velocity(), Some(0.1));
}

#[test]
fn invalid_joints_do_not_deserialise() {
    let revolute = json!({"revolute": {"link": 1.0}});
    let prismatic = json!({"prismatic": {"angle": 0.0}});
    for (value, expected) in [
        // min > max.
        (
            json!({"kind": revolute, "min": 1.0, "max": -1.0}),
            "lower limit 1 exceeds upper limit -1",
        ),
        (
            json!({"kind": prismatic, "min": 2.0, "max": 1.0}),
            "exceeds upper limit",
        ),
        // A limit beyond 2 pi.
        (json!({"kind": revolute, "min": -7.0, "max": 0.0}), "-7"),
        // A negative link or stroke.
        (
            json!({"kind": {"revolute": {"link": -1.0}}, "min": 0.0, "max": 1.0}),
            "link",
        ),
        (
            json!({"kind": prismatic, "min": -1.0, "max": 1.0}),
            "limits",
        ),
        // Limits in radians and in degrees that are not the same limits.
        (
            json!({"kind": revolute, "min": -1.0, "max": 1.0, "file_limits": [-90.0, 90.0]}),
            "disagree",
        ),
        // ... by more than the rounding of a conversion.
        (
            json!({"kind": revolute, "min": -FRAC_PI_2 - 1e-9, "max": FRAC_PI_2,
                   "file_limits": [-90.0, 90.0]}),
            "disagree",
        ),
        (
            json!({"kind": prismatic, "min": 0.0, "max": 1.0, "file_limits": [0.0, 2.0]}),
            "disagree",
        ),
        // A rate that is not positive.
        (
            json!({"kind": revolute, "min": 0.0, "max": 1.0, "max_velocity": 0.0}),
            "max_velocity",
        ),
        // A misspelt field is not dropped silently.
        (
            json!({"kind": revolute, "min": 0.0, "max": 1.0, "max_velocty": 1.0}),
            "unknown field `max_velocty`",
        ),
        (json!({"kind": revolute, "min": 0.0}), "missing field `max`"),
    ] {
        let message = joint_error(value.clone());
        assert!(message.contains(expected), "{value}: {message}");
    }
}

#[test]
fn invalid_robots_do_not_deserialise() {
    let joint = serde_json::to_value(Joint::revolute(1.0, [-1.0, 1.0]).unwrap()).unwrap();
    let message = robot_error(json!({"name": "none", "joints": []}));
    assert!(message.contains("at least one joint"), "{message}");
    let message = robot_error(json!({
        "name": "far",
        "base": {"angle": 0.0, "translation": [1e101, 0.0]},
        "joints": [joint]
    }));
    assert!(message.contains("base"), "{message}");
    let long = serde_json::to_value(Joint::revolute(1e100, [-1.0, 1.0]).unwrap()).unwrap();
    let message = robot_error(json!({"name": "long", "joints": [long, long]}));
    assert!(message.contains("maximum reach"), "{message}");
    // A bad joint inside a robot is the robot's error too.
    let message = robot_error(json!({
        "name": "bad",
        "joints": [{"kind": {"revolute": {"link": 1.0}}, "min": 1.0, "max": 0.0}]
    }));
    assert!(message.contains("exceeds upper limit"), "{message}");
}

#[test]
fn widths_continuous_joints_and_self_collision_round_trip() {
    let joints = vec![
        Joint::continuous(1.0).unwrap().with_width(0.2).unwrap(),
        Joint::revolute(0.5, [-1.0, 1.0])
            .unwrap()
            .with_width(0.1)
            .unwrap(),
        Joint::prismatic(0.0, [0.5, 2.0]).unwrap(),
    ];
    let robot = Robot::new("wide", Transform2::IDENTITY, joints)
        .unwrap()
        .with_self_collision(0.05)
        .unwrap();
    let back = round_trip(&robot);
    assert_eq!(back, robot);
    assert!(back.self_collision() && back.self_distance() == 0.05);
    assert!(back.joints()[0].is_continuous());
    assert_eq!(back.joints()[1].width(), 0.1);
    // Off, with a kept self_distance, round-trips too.
    let off = robot.without_self_collision();
    assert_eq!(round_trip(&off), off);
    // Left out: no width, not continuous, no self-collision.
    let plain: Robot = serde_json::from_value(json!({
        "name": "p",
        "joints": [{"kind": {"revolute": {"link": 1.0}}, "min": -1.0, "max": 1.0}]
    }))
    .unwrap();
    assert!(!plain.self_collision());
    assert_eq!(plain.joints()[0].width(), 0.0);
}

#[test]
fn invalid_widths_continuous_joints_and_self_distance_do_not_deserialise() {
    let revolute = json!({"revolute": {"link": 1.0}});
    let pi = std::f64::consts::PI;
    for (value, expected) in [
        (
            json!({"kind": revolute, "min": -1.0, "max": 1.0, "width": -0.5}),
            "`width` = -0.5 is negative",
        ),
        (
            json!({"kind": revolute, "min": -1.0, "max": 1.0, "width": 1e101}),
            "`width` = 1e101 is larger",
        ),
        (
            json!({"kind": {"prismatic": {"angle": 0.0}}, "min": 0.0, "max": 1.0, "continuous": true}),
            "does not apply to a prismatic joint",
        ),
        (
            json!({"kind": revolute, "min": -1.0, "max": 1.0, "continuous": true}),
            "a continuous joint has the limits [-pi, pi]",
        ),
    ] {
        let e = joint_error(value.clone());
        assert!(e.contains(expected), "{value}: {e}");
    }
    let ok = json!({"kind": revolute, "min": -pi, "max": pi, "continuous": true});
    assert!(
        serde_json::from_value::<Joint>(ok.clone())
            .unwrap()
            .is_continuous()
    );
    for (distance, expected) in [
        (json!(-1.0), "`self_distance` = -1 is negative"),
        (json!(1e101), "`self_distance` = 1e101 is larger"),
    ] {
        let e = robot_error(json!({
            "name": "r", "self_collision": true, "self_distance": distance,
            "joints": [ok.clone()]
        }));
        assert!(e.contains(expected), "{e}");
    }
}
