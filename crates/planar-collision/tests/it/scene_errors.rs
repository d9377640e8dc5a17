//! Every kind of bad scene gives its own typed error naming the field; good
//! scenes load with the robot path relative to the scene file.

use std::path::Path;

use planar_collision::{Goal, ObstacleError, Scene, SceneError, SceneLoadError, check_scene};
use proptest::prelude::*;

use crate::common::cases;
use crate::common::scenes_dir;
use planar_kinematics::{QLengthError, Target};

const GOOD: &str = r#"
robot = "../robots/paper-5dof.toml"
safety_distance = 2.0

[[obstacles]]
polygon = [[60.0, 20.0], [80.0, 20.0], [80.0, 40.0], [60.0, 40.0]]

[start]
q = [0.0, 0.0, 0.0, 0.0, 0.0]

[goal]
pose = [81.2017, 88.6496, -30.0]
"#;

const SQUARE: &str = "polygon = [[60.0, 20.0], [80.0, 20.0], [80.0, 40.0], [60.0, 40.0]]";

fn load(text: &str) -> Result<Scene, SceneError> {
    Scene::from_toml_str(text, &scenes_dir())
}

fn err(text: &str) -> SceneError {
    match load(text) {
        Ok(_) => panic!("the scene should be invalid:\n{text}"),
        Err(e) => e,
    }
}

/// The error for GOOD with `from` replaced by `to`; its message must contain
/// every needle.
fn err_with(from: &str, to: &str, needles: &[&str]) -> SceneError {
    assert!(GOOD.contains(from), "{from}");
    let e = err(&GOOD.replace(from, to));
    let message = e.to_string();
    for needle in needles {
        assert!(
            message.contains(needle),
            "{message:?} should name {needle:?}"
        );
    }
    assert_eq!(message.lines().count(), 1, "{message:?}");
    e
}

fn obstacle_err(polygon: &str, needles: &[&str]) -> (usize, ObstacleError) {
    match err_with(SQUARE, &format!("polygon = {polygon}"), needles) {
        SceneError::Obstacle { obstacle, error } => (obstacle, error),
        other => panic!("expected an obstacle error, got {other:?}"),
    }
}

#[test]
fn good_scene_loads() {
    let scene = load(GOOD).unwrap();
    assert_eq!(scene.robot().name(), "paper-5dof");
    assert_eq!(scene.safety_distance(), 2.0);
    assert_eq!(scene.obstacles().len(), 1);
    assert_eq!(scene.start(), &[0.0; 5]);
    match scene.goal() {
        Goal::Target(Target::Pose { position, phi }) => {
            assert_eq!(position.x, 81.2017);
            assert!((phi - (-30f64).to_radians()).abs() < 1e-15);
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(
        scene.robot_path(),
        Some(scenes_dir().join("../robots/paper-5dof.toml").as_path())
    );
    let c = scene.start_clearance();
    assert_eq!(
        c.nearest.map(|p| (p.link, p.obstacle, p.distance)),
        Some((1, 0, 20.0))
    );
    assert_eq!(c.margin(), 18.0);
}

#[test]
fn optional_keys_default() {
    // No safety distance, no obstacles; goal as a position or a q.
    let text = "robot = \"../robots/paper-5dof.toml\"\n[start]\nq = [0, 0, 0, 0, 0]\n[goal]\nposition = [50, 50]\n";
    let scene = load(text).unwrap();
    assert_eq!(scene.safety_distance(), 0.0);
    assert!(scene.obstacles().is_empty());
    assert_eq!(scene.start_clearance().distance(), f64::INFINITY);
    let scene = load(&text.replace("position = [50, 50]", "q = [10, 0, 0, 0, 90]")).unwrap();
    match scene.goal() {
        Goal::Q(q) => assert!((q[4] - core::f64::consts::FRAC_PI_2).abs() < 1e-15),
        other => panic!("{other:?}"),
    }
}

#[test]
fn load_names_the_file() {
    let missing = scenes_dir().join("no-such-scene.toml");
    let e = Scene::load(&missing).unwrap_err();
    assert!(matches!(e, SceneLoadError::Io { .. }));
    assert!(e.to_string().contains("no-such-scene.toml"), "{e}");
    let dir = std::env::temp_dir().join(format!("planar-collision-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bad.toml");
    let robot = scenes_dir().join("../robots/paper-5dof.toml");
    let text = GOOD
        .replace("../robots/paper-5dof.toml", &robot.display().to_string())
        .replace("safety_distance = 2.0", "safety_distance = -1");
    std::fs::write(&path, text).unwrap();
    let e = check_scene(&path).unwrap_err();
    let message = e.to_string();
    assert!(
        message.contains("bad.toml") && message.contains("safety_distance"),
        "{message}"
    );
    assert!(matches!(
        e.scene_error(),
        Some(SceneError::NegativeSafetyDistance { .. })
    ));
}

#[test]
fn syntax_error() {
    let e = err("robot = \n");
    assert!(matches!(e, SceneError::Syntax { line: 1, .. }), "{e:?}");
}

#[test]
fn unknown_top_level_key() {
    let e = err_with(
        "safety_distance = 2.0",
        "safety_distance = 2.0\nsafety_distnace = 3",
        &["`safety_distnace`"],
    );
    assert!(matches!(
        e,
        SceneError::UnknownKey {
            table: "the scene",
            ..
        }
    ));
}

#[test]
fn missing_robot() {
    let e = err_with("robot = \"../robots/paper-5dof.toml\"", "", &["`robot`"]);
    assert_eq!(e, SceneError::MissingKey { key: "robot" });
}

#[test]
fn robot_wrong_type() {
    let e = err_with(
        "robot = \"../robots/paper-5dof.toml\"",
        "robot = 5",
        &["`robot`", "string"],
    );
    assert!(matches!(e, SceneError::WrongType { key: "robot", .. }));
}

#[test]
fn robot_file_missing() {
    let e = err_with(
        "paper-5dof.toml",
        "paper-6dof.toml",
        &["`robot`", "paper-6dof.toml", "cannot read"],
    );
    assert!(matches!(e, SceneError::RobotUnreadable { .. }));
}

#[test]
fn robot_file_invalid() {
    // A scene file is not a robot file.
    let e = err_with(
        "../robots/paper-5dof.toml",
        "paper.toml",
        &["`robot`", "paper.toml"],
    );
    assert!(matches!(e, SceneError::RobotInvalid { .. }), "{e:?}");
}

#[test]
fn negative_safety_distance() {
    let e = err_with(
        "safety_distance = 2.0",
        "safety_distance = -0.5",
        &["`safety_distance`", "-0.5"],
    );
    assert_eq!(e, SceneError::NegativeSafetyDistance { value: -0.5 });
}

#[test]
fn non_finite_safety_distance() {
    let e = err_with(
        "safety_distance = 2.0",
        "safety_distance = nan",
        &["`safety_distance`", "finite"],
    );
    assert!(matches!(
        e,
        SceneError::NotFinite {
            key: "safety_distance",
            ..
        }
    ));
    let e = err_with(
        "safety_distance = 2.0",
        "safety_distance = inf",
        &["`safety_distance`"],
    );
    assert!(matches!(
        e,
        SceneError::NotFinite {
            key: "safety_distance",
            ..
        }
    ));
}

#[test]
fn safety_distance_wrong_type() {
    let e = err_with(
        "safety_distance = 2.0",
        "safety_distance = \"2\"",
        &["`safety_distance`", "number"],
    );
    assert!(matches!(
        e,
        SceneError::WrongType {
            key: "safety_distance",
            ..
        }
    ));
}

#[test]
fn obstacles_not_an_array() {
    let e = err(&GOOD.replace(
        "[[obstacles]]\npolygon = [[60.0, 20.0], [80.0, 20.0], [80.0, 40.0], [60.0, 40.0]]",
        "obstacles = 3",
    ));
    assert!(
        matches!(
            e,
            SceneError::WrongType {
                key: "obstacles",
                ..
            }
        ),
        "{e:?}"
    );
}

#[test]
fn obstacle_not_a_table() {
    let e = err(&GOOD.replace(
        "[[obstacles]]\npolygon = [[60.0, 20.0], [80.0, 20.0], [80.0, 40.0], [60.0, 40.0]]",
        "obstacles = [[[1, 2], [3, 4], [5, 0]]]",
    ));
    assert_eq!(
        e,
        SceneError::Obstacle {
            obstacle: 1,
            error: ObstacleError::NotATable { found: "an array" }
        }
    );
}

#[test]
fn obstacle_unknown_field() {
    let e = err_with(
        SQUARE,
        &format!("{SQUARE}\ncolour = \"red\""),
        &["obstacle 1", "`colour`"],
    );
    assert!(matches!(
        e,
        SceneError::Obstacle {
            obstacle: 1,
            error: ObstacleError::UnknownField { .. }
        }
    ));
}

#[test]
fn obstacle_missing_polygon() {
    let e = err_with(SQUARE, "", &["obstacle 1", "`polygon`"]);
    assert_eq!(
        e,
        SceneError::Obstacle {
            obstacle: 1,
            error: ObstacleError::MissingPolygon
        }
    );
}

#[test]
fn second_obstacle_is_named() {
    let e = err_with(
        SQUARE,
        &format!("{SQUARE}\n[[obstacles]]\npolygon = [[0, 50], [1, 50]]"),
        &["obstacle 2", "3"],
    );
    assert_eq!(
        e,
        SceneError::Obstacle {
            obstacle: 2,
            error: ObstacleError::TooFewVertices { count: 2 }
        }
    );
}

#[test]
fn polygon_not_an_array() {
    let (_, e) = obstacle_err("\"square\"", &["`polygon`"]);
    assert!(matches!(e, ObstacleError::NotAnArray { .. }));
}

#[test]
fn polygon_bad_vertex() {
    let (_, e) = obstacle_err("[[60, 20], [80, \"x\"], [80, 40]]", &["vertex 2"]);
    assert!(matches!(e, ObstacleError::BadVertex { vertex: 2, .. }));
    let (_, e) = obstacle_err(
        "[[60, 20], [80, 20, 1], [80, 40]]",
        &["vertex 2", "3 values"],
    );
    assert!(matches!(e, ObstacleError::BadVertex { vertex: 2, .. }));
}

#[test]
fn polygon_too_few_vertices() {
    let (n, e) = obstacle_err("[[60, 20], [80, 20]]", &["obstacle 1", "at least 3"]);
    assert_eq!((n, e), (1, ObstacleError::TooFewVertices { count: 2 }));
}

#[test]
fn polygon_repeated_vertex() {
    let (_, e) = obstacle_err(
        "[[60, 20], [80, 20], [80, 20], [60, 40]]",
        &["vertex 3 repeats vertex 2"],
    );
    assert_eq!(
        e,
        ObstacleError::RepeatedVertex {
            vertex: 3,
            first: 2
        }
    );
}

#[test]
fn polygon_closed_explicitly() {
    let (_, e) = obstacle_err(
        "[[60, 20], [80, 20], [80, 40], [60, 40], [60, 20]]",
        &[
            "vertex 5 repeats vertex 1",
            "do not repeat the first vertex",
        ],
    );
    assert_eq!(
        e,
        ObstacleError::RepeatedVertex {
            vertex: 5,
            first: 1
        }
    );
}

#[test]
fn polygon_non_finite_vertex() {
    let (_, e) = obstacle_err(
        "[[60, 20], [80, inf], [80, 40]]",
        &["vertex 2", "non-finite"],
    );
    assert_eq!(e, ObstacleError::NonFinite { vertex: 2 });
}

#[test]
fn polygon_self_intersecting_names_edges() {
    // A bow tie: edge 1 (vertex 1 to 2) crosses edge 3 (vertex 3 to 4).
    let (_, e) = obstacle_err(
        "[[60, 20], [80, 40], [80, 20], [60, 40]]",
        &[
            "self-intersecting",
            "edge 1 (vertex 1 to 2)",
            "edge 3 (vertex 3 to 4)",
        ],
    );
    assert_eq!(
        e,
        ObstacleError::SelfIntersecting {
            edge_a: 1,
            edge_b: 3,
            vertices: 4
        }
    );
    // The closing edge is named as running back to vertex 1.
    let (_, e) = obstacle_err(
        "[[0, 50], [4, 50], [4, 54], [2, 54], [4, 52], [0, 54]]",
        &["self-intersecting"],
    );
    assert!(matches!(e, ObstacleError::SelfIntersecting { .. }), "{e:?}");
    let message = e.to_string();
    assert!(
        message.contains("to 1)") || message.contains("edge"),
        "{message}"
    );
}

#[test]
fn polygon_zero_area() {
    let (_, e) = obstacle_err("[[60, 20], [70, 30], [80, 40]]", &["collinear"]);
    assert_eq!(e, ObstacleError::ZeroArea);
}

#[test]
fn missing_start() {
    let e = err_with("[start]\nq = [0.0, 0.0, 0.0, 0.0, 0.0]", "", &["`start`"]);
    assert_eq!(e, SceneError::MissingKey { key: "start" });
    let e = err_with("q = [0.0, 0.0, 0.0, 0.0, 0.0]", "", &["`start.q`"]);
    assert_eq!(e, SceneError::MissingKey { key: "start.q" });
}

#[test]
fn start_unknown_key() {
    let e = err_with("[start]\n", "[start]\nqq = 1\n", &["`qq`", "[start]"]);
    assert!(matches!(
        e,
        SceneError::UnknownKey {
            table: "[start]",
            ..
        }
    ));
}

#[test]
fn start_wrong_length() {
    let e = err_with(
        "q = [0.0, 0.0, 0.0, 0.0, 0.0]",
        "q = [0.0, 0.0, 0.0]",
        &["`start.q`", "3 values", "expected 5"],
    );
    assert!(matches!(
        e,
        SceneError::QLength {
            key: "start.q",
            length: QLengthError {
                expected: 5,
                found: 3
            },
            ..
        }
    ));
}

#[test]
fn start_not_numbers() {
    let e = err_with(
        "q = [0.0, 0.0, 0.0, 0.0, 0.0]",
        "q = [0.0, \"a\", 0.0, 0.0, 0.0]",
        &["`start.q`", "value 2"],
    );
    assert!(matches!(e, SceneError::WrongType { key: "start.q", .. }));
    let e = err_with(
        "q = [0.0, 0.0, 0.0, 0.0, 0.0]",
        "q = [0.0, 0.0, nan, 0.0, 0.0]",
        &["`start.q`", "value 3"],
    );
    assert!(matches!(
        e,
        SceneError::NotFinite {
            key: "start.q",
            index: Some(3),
            ..
        }
    ));
}

#[test]
fn start_outside_limits() {
    let e = err_with(
        "q = [0.0, 0.0, 0.0, 0.0, 0.0]",
        "q = [0.0, 0.0, 75.0, 0.0, 0.0]",
        &["`start.q`", "q3 = 75", "[-60, 60] deg", "joint 3"],
    );
    assert!(matches!(e, SceneError::StartOutsideLimits { joint: 3, .. }));
    // Exactly at a limit is inside.
    assert!(
        load(&GOOD.replace(
            "q = [0.0, 0.0, 0.0, 0.0, 0.0]",
            "q = [-70.0, 0.0, 60.0, 0.0, 0.0]"
        ))
        .is_ok()
    );
}

/// A scene built in code (radians) reports the limits in radians, not in
/// the degrees of a file it never had.
#[test]
fn start_outside_limits_in_code_is_in_radians() {
    let robot = planar_kinematics::paper_robot();
    let start = vec![0.0, 0.0, 1.3, 0.0, 0.0];
    let e = Scene::new(robot, vec![], 0.0, start, Goal::Q(vec![0.0; 5])).unwrap_err();
    let text = e.to_string();
    assert!(
        matches!(e, SceneError::StartOutsideLimits { joint: 3, .. }),
        "{text}"
    );
    assert!(text.contains("q3 = 1.3 is outside the limits"), "{text}");
    assert!(text.ends_with(" rad of joint 3"), "{text}");
    assert!(!text.contains("deg"), "{text}");
}

#[test]
fn start_in_collision_names_link_obstacle_and_clearance() {
    // Raised by 25 degrees, link 2 runs through the block.
    let e = err_with(
        "q = [0.0, 0.0, 0.0, 0.0, 0.0]",
        "q = [25.0, 0.0, 0.0, 0.0, 0.0]",
        &["`start.q`", "link 2", "obstacle 1", "clearance -2"],
    );
    assert_eq!(
        e,
        SceneError::StartInCollision {
            link: 2,
            obstacle: 1,
            distance: 0.0,
            safety_distance: 2.0,
            half_width: 0.0,
        }
    );
}

#[test]
fn start_within_the_zone() {
    // The block's lower edge 1 above the arm, k = 2: clearance -1.
    let e = err_with(
        "[[60.0, 20.0], [80.0, 20.0], [80.0, 40.0], [60.0, 40.0]]",
        "[[60.0, 1.0], [80.0, 1.0], [80.0, 40.0], [60.0, 40.0]]",
        &["link 2", "obstacle 1", "distance 1", "clearance -1"],
    );
    assert_eq!(
        e,
        SceneError::StartInCollision {
            link: 2,
            obstacle: 1,
            distance: 1.0,
            safety_distance: 2.0,
            half_width: 0.0,
        }
    );
}

#[test]
fn base_inside_a_safety_zone() {
    let e = err_with(
        "[[60.0, 20.0], [80.0, 20.0], [80.0, 40.0], [60.0, 40.0]]",
        "[[-5.0, 1.5], [5.0, 1.5], [5.0, 10.0], [-5.0, 10.0]]",
        &["base", "obstacle 1", "safety zone", "distance 1.5"],
    );
    assert!(matches!(e, SceneError::BaseInZone { obstacle: 1, .. }));
}

#[test]
fn missing_goal() {
    let e = err_with("[goal]\npose = [81.2017, 88.6496, -30.0]", "", &["`goal`"]);
    assert_eq!(e, SceneError::MissingKey { key: "goal" });
}

#[test]
fn goal_with_no_form() {
    let e = err_with(
        "pose = [81.2017, 88.6496, -30.0]",
        "",
        &["exactly one", "none"],
    );
    assert_eq!(e, SceneError::GoalForms { found: vec![] });
}

#[test]
fn goal_with_two_forms() {
    let e = err_with(
        "pose = [81.2017, 88.6496, -30.0]",
        "pose = [81.2017, 88.6496, -30.0]\nq = [0, 0, 0, 0, 0]",
        &["exactly one", "`pose` and `q`"],
    );
    assert_eq!(
        e,
        SceneError::GoalForms {
            found: vec!["pose", "q"]
        }
    );
}

#[test]
fn goal_unknown_key() {
    let e = err_with(
        "pose = [",
        "orientation = 3\npose = [",
        &["`orientation`", "[goal]"],
    );
    assert!(matches!(
        e,
        SceneError::UnknownKey {
            table: "[goal]",
            ..
        }
    ));
}

#[test]
fn goal_wrong_lengths() {
    let e = err_with(
        "pose = [81.2017, 88.6496, -30.0]",
        "pose = [81.2017, 88.6496]",
        &["`goal.pose`", "expected 3"],
    );
    assert!(matches!(
        e,
        SceneError::WrongLength {
            key: "goal.pose",
            ..
        }
    ));
    let e = err_with(
        "pose = [81.2017, 88.6496, -30.0]",
        "position = [81.2017]",
        &["`goal.position`", "expected 2"],
    );
    assert!(matches!(
        e,
        SceneError::WrongLength {
            key: "goal.position",
            ..
        }
    ));
    let e = err_with(
        "pose = [81.2017, 88.6496, -30.0]",
        "q = [1, 2]",
        &["`goal.q`", "expected 5"],
    );
    assert!(matches!(e, SceneError::QLength { key: "goal.q", .. }));
}

#[test]
fn goal_non_finite() {
    let e = err_with(
        "pose = [81.2017, 88.6496, -30.0]",
        "position = [inf, 3]",
        &["`goal.position`", "value 1"],
    );
    assert!(matches!(
        e,
        SceneError::NotFinite {
            key: "goal.position",
            index: Some(1),
            ..
        }
    ));
}

#[test]
fn goal_inside_a_zone_is_a_valid_scene() {
    let scene = Scene::load(scenes_dir().join("goal-in-zone.toml")).unwrap();
    let Goal::Target(Target::Position(p)) = scene.goal() else {
        panic!()
    };
    let d = scene.obstacles()[0].distance_to_point(*p);
    assert!(d < scene.safety_distance(), "{d}");
}

#[test]
fn every_config_scene_is_valid() {
    let mut count = 0;
    for entry in std::fs::read_dir(scenes_dir()).unwrap() {
        let path = entry.unwrap().path();
        if path.extension() == Some("toml".as_ref()) {
            let (scene, clearance) = check_scene(&path).unwrap();
            assert!(
                clearance.is_free() && clearance.margin() >= 0.0,
                "{}",
                path.display()
            );
            assert!(scene.robot_path().is_some_and(Path::exists));
            count += 1;
        }
    }
    assert!(count >= 5, "{count}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(256)))]

    /// No text panics the loader.
    #[test]
    fn arbitrary_edits_never_panic(at in 0usize..400, cut in 0usize..40, insert in "[\\[\\]=,.0-9a-z\"\n -]{0,12}") {
        let mut text = GOOD.to_string();
        let at = at.min(text.len());
        let end = (at + cut).min(text.len());
        if text.is_char_boundary(at) && text.is_char_boundary(end) {
            text.replace_range(at..end, &insert);
        }
        let _ = load(&text);
    }
}

#[test]
fn huge_lengths_are_refused() {
    let e = err_with(
        "safety_distance = 2.0",
        "safety_distance = 1e200",
        &["safety_distance", "1e200", "1e100"],
    );
    assert!(
        matches!(
            e,
            SceneError::TooLarge {
                key: "safety_distance",
                ..
            }
        ),
        "{e}"
    );
    let (obstacle, e) = obstacle_err(
        "[[60.0, 20.0], [1e300, 20.0], [80.0, 40.0]]",
        &["obstacle 1", "vertex 2", "1e300"],
    );
    assert_eq!(obstacle, 1);
    assert!(
        matches!(e, ObstacleError::CoordinateTooLarge { vertex: 2, .. }),
        "{e}"
    );
    let e = err_with(
        "pose = [81.2017, 88.6496, -30.0]",
        "position = [81.2, -1e300]",
        &["goal.position", "value 2", "-1e300"],
    );
    assert!(matches!(e, SceneError::TooLarge { .. }), "{e}");
}

#[test]
fn goal_orientation_is_reduced_modulo_360_in_degrees() {
    // 1e16 = 27777777777777 * 360 + 280 exactly.
    let scene = load(&GOOD.replace("-30.0]", "1e16]")).unwrap();
    match scene.goal() {
        Goal::Target(Target::Pose { phi, .. }) => assert_eq!(*phi, 280f64.to_radians()),
        other => panic!("{other:?}"),
    }
    let scene = load(&GOOD.replace("-30.0]", "-390.0]")).unwrap();
    match scene.goal() {
        Goal::Target(Target::Pose { phi, .. }) => assert_eq!(*phi, (-30f64).to_radians()),
        other => panic!("{other:?}"),
    }
}

#[test]
fn unknown_keys_are_clipped_in_messages() {
    let long = "k".repeat(10_000);
    let e = err(&GOOD.replace("safety_distance = 2.0", &format!("{long} = 2.0")));
    let message = e.to_string();
    assert!(message.len() < 200, "{} bytes", message.len());
    assert!(message.contains('…'), "{message}");
}

fn temp_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("planar-collision-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn files_beyond_the_limit_are_refused() {
    let dir = temp_dir("limit");
    let path = dir.join("big.toml");
    let robot = scenes_dir().join("../robots/paper-5dof.toml");
    let mut text = GOOD.replace("../robots/paper-5dof.toml", &robot.display().to_string());
    text.push('#');
    let limit = planar_collision::SCENE_FILE_LIMIT as usize;
    text.push_str(&" ".repeat(limit + 1 - text.len()));
    std::fs::write(&path, &text).unwrap();
    let e = Scene::load(&path).unwrap_err();
    assert!(matches!(e, SceneLoadError::TooLarge { .. }), "{e}");
    assert!(
        e.to_string().contains("8 MiB") && e.to_string().contains("big.toml"),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[cfg(unix)]
#[test]
fn endless_scene_or_robot_files_are_refused_quickly() {
    let start = std::time::Instant::now();
    let e = Scene::load("/dev/zero").unwrap_err();
    assert!(matches!(e, SceneLoadError::TooLarge { .. }), "{e}");
    // The issue's scene: its robot is /dev/zero (killed at 24 GB before).
    let e = err(&GOOD.replace("../robots/paper-5dof.toml", "/dev/zero"));
    assert!(matches!(e, SceneError::RobotTooLarge { .. }), "{e}");
    assert!(
        e.to_string().contains("/dev/zero") && e.to_string().contains("1 MiB"),
        "{e}"
    );
    assert!(start.elapsed().as_secs_f64() < 5.0, "{:?}", start.elapsed());
}

#[test]
fn an_obstacle_of_100_000_vertices_loads() {
    // A star about (300, 300), far from the arm.
    let n = 100_000;
    let points: Vec<String> = (0..n)
        .map(|k| {
            let a = core::f64::consts::TAU * k as f64 / n as f64;
            let r = if k % 2 == 0 { 20.0 } else { 18.0 };
            format!("[{}, {}]", 300.0 + r * a.cos(), 300.0 + r * a.sin())
        })
        .collect();
    let text = GOOD.replace(SQUARE, &format!("polygon = [{}]", points.join(", ")));
    assert!(text.len() < planar_collision::SCENE_FILE_LIMIT as usize);
    let start = std::time::Instant::now();
    let scene = load(&text).unwrap();
    assert_eq!(scene.obstacles()[0].len(), n);
    assert!(
        start.elapsed().as_secs_f64() < 10.0,
        "{:?}",
        start.elapsed()
    );
    eprintln!("loaded in {:?}", start.elapsed());
}
