//! Every kind of bad robot file gives its own typed error naming the joint
//! and field; no input panics the loader.

use planar_kinematics::{JointError, LoadError, Robot, RobotError};
use proptest::prelude::*;

const GOOD: &str = r#"
name = "two"
base = [1.0, 2.0, 30.0]

[[joints]]
type = "revolute"
link = 50.0
limits_deg = [-70.0, 70.0]

[[joints]]
type = "prismatic"
angle_deg = 10
limits = [20.0, 45.0]
max_velocity = 5.0
max_acceleration = 10.0
"#;

fn err(text: &str) -> RobotError {
    Robot::from_toml_str(text).expect_err("the text is invalid")
}

fn joint_err(text: &str) -> (usize, JointError) {
    match err(text) {
        RobotError::Joint { joint, error } => (joint, error),
        other => panic!("expected a joint error, got {other:?}"),
    }
}

#[test]
fn good_file_loads() {
    let robot = Robot::from_toml_str(GOOD).unwrap();
    assert_eq!(robot.name(), "two");
    assert_eq!(robot.dof(), 2);
    assert!((robot.base().angle - 30f64.to_radians()).abs() < 1e-15);
    let j = robot.joints()[1];
    assert_eq!((j.min(), j.max()), (20.0, 45.0));
    assert_eq!(j.max_velocity(), Some(5.0));
    assert_eq!(robot.joints()[0].max_velocity(), None);
}

#[test]
fn unknown_top_level_key() {
    let e = err(&GOOD.replace("name = \"two\"", "name = \"two\"\nbsae = [0, 0, 0]"));
    assert!(
        matches!(&e, RobotError::UnknownKey { key, .. } if key == "bsae"),
        "{e}"
    );
    assert!(e.to_string().contains("`bsae`"));
}

#[test]
fn unknown_joint_field() {
    let (joint, e) = joint_err(&GOOD.replace("link = 50.0", "lenght = 50.0"));
    assert_eq!(joint, 1);
    assert!(
        matches!(&e, JointError::UnknownField { field, .. } if field == "lenght"),
        "{e}"
    );
}

#[test]
fn field_of_the_other_joint_type() {
    let (joint, e) = joint_err(&GOOD.replace("limits = [20.0, 45.0]", "limits_deg = [20.0, 45.0]"));
    assert_eq!(joint, 2);
    assert!(
        matches!(&e, JointError::WrongKindField { field, instead: "limits", .. } if field == "limits_deg"),
        "{e}"
    );
}

#[test]
fn min_above_max() {
    let (joint, e) = joint_err(&GOOD.replace("[-70.0, 70.0]", "[80.0, 70.0]"));
    assert_eq!(joint, 1);
    assert_eq!(
        e,
        JointError::MinAboveMax {
            field: "limits_deg",
            min: 80.0,
            max: 70.0
        }
    );
    let full = err(&GOOD.replace("[-70.0, 70.0]", "[80.0, 70.0]")).to_string();
    assert_eq!(
        full,
        "joint 1: field `limits_deg`: lower limit 80 exceeds upper limit 70"
    );
}

#[test]
fn prismatic_min_above_max() {
    let (joint, e) = joint_err(&GOOD.replace("[20.0, 45.0]", "[50.0, 45.0]"));
    assert_eq!(joint, 2);
    assert!(
        matches!(
            e,
            JointError::MinAboveMax {
                field: "limits",
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn negative_link_length() {
    let (joint, e) = joint_err(&GOOD.replace("link = 50.0", "link = -5.0"));
    assert_eq!(joint, 1);
    assert_eq!(
        e,
        JointError::NegativeLength {
            field: "link",
            value: -5.0
        }
    );
}

#[test]
fn negative_prismatic_limit() {
    let (joint, e) = joint_err(&GOOD.replace("[20.0, 45.0]", "[-1.0, 45.0]"));
    assert_eq!(joint, 2);
    assert!(
        matches!(
            e,
            JointError::NegativeLength {
                field: "limits",
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn nan_value() {
    let (joint, e) = joint_err(&GOOD.replace("link = 50.0", "link = nan"));
    assert_eq!(joint, 1);
    assert!(
        matches!(e, JointError::NotFinite { field: "link", value } if value.is_nan()),
        "{e}"
    );
}

#[test]
fn infinite_value() {
    let (joint, e) = joint_err(&GOOD.replace("[20.0, 45.0]", "[20.0, inf]"));
    assert_eq!(joint, 2);
    assert!(
        matches!(e, JointError::NotFinite { field: "limits", value } if value.is_infinite()),
        "{e}"
    );
    let e = err(&GOOD.replace("[1.0, 2.0, 30.0]", "[1.0, -inf, 30.0]"));
    assert!(matches!(e, RobotError::BadBase { .. }), "{e}");
}

#[test]
fn limit_outside_360() {
    let (joint, e) = joint_err(&GOOD.replace("[-70.0, 70.0]", "[-70.0, 400.0]"));
    assert_eq!(joint, 1);
    assert_eq!(
        e,
        JointError::AngleOutOfRange {
            field: "limits_deg",
            value: 400.0
        }
    );
}

#[test]
fn no_joints() {
    assert_eq!(err("name = \"x\"\njoints = []"), RobotError::NoJoints);
    assert_eq!(
        err("name = \"x\""),
        RobotError::MissingKey { key: "joints" }
    );
}

#[test]
fn wrong_type_name() {
    let (joint, e) = joint_err(&GOOD.replace("type = \"prismatic\"", "type = \"prismatik\""));
    assert_eq!(joint, 2);
    assert!(
        matches!(&e, JointError::UnknownType { found } if found == "prismatik"),
        "{e}"
    );
}

#[test]
fn missing_fields() {
    assert_eq!(
        err(&GOOD.replace("name = \"two\"", "")),
        RobotError::MissingKey { key: "name" }
    );
    let (joint, e) = joint_err(&GOOD.replace("link = 50.0", ""));
    assert_eq!((joint, e), (1, JointError::MissingField { field: "link" }));
    let (joint, e) = joint_err(&GOOD.replace("type = \"revolute\"", ""));
    assert_eq!((joint, e), (1, JointError::MissingField { field: "type" }));
}

#[test]
fn wrong_toml_types() {
    let (joint, e) = joint_err(&GOOD.replace("link = 50.0", "link = \"50\""));
    assert_eq!(joint, 1);
    assert!(
        matches!(
            e,
            JointError::WrongType {
                field: "link",
                found: "a string",
                ..
            }
        ),
        "{e}"
    );
    let (_, e) = joint_err(&GOOD.replace("[-70.0, 70.0]", "[-70.0]"));
    assert!(
        matches!(
            e,
            JointError::WrongType {
                field: "limits_deg",
                ..
            }
        ),
        "{e}"
    );
    let e = err(&GOOD.replace("name = \"two\"", "name = 2"));
    assert!(
        matches!(e, RobotError::WrongType { key: "name", .. }),
        "{e}"
    );
}

#[test]
fn non_positive_rates() {
    let (joint, e) = joint_err(&GOOD.replace("max_velocity = 5.0", "max_velocity = 0.0"));
    assert_eq!(joint, 2);
    assert!(
        matches!(
            e,
            JointError::NotPositive {
                field: "max_velocity",
                ..
            }
        ),
        "{e}"
    );
    let (_, e) = joint_err(&GOOD.replace("max_acceleration = 10.0", "max_acceleration = -1"));
    assert!(
        matches!(
            e,
            JointError::NotPositive {
                field: "max_acceleration",
                ..
            }
        ),
        "{e}"
    );
    for bad in ["0.0", "-3.0", "nan"] {
        let text = GOOD.replace(
            "max_acceleration = 10.0",
            &format!("max_acceleration = 10.0\nmax_jerk = {bad}"),
        );
        let (joint, e) = joint_err(&text);
        assert_eq!(joint, 2, "{bad}");
        assert!(e.to_string().contains("max_jerk"), "{bad}: {e}");
    }
}

#[test]
fn a_jerk_limit_is_read_in_file_units() {
    let text = GOOD.replace(
        "max_acceleration = 10.0",
        "max_acceleration = 10.0\nmax_jerk = 90.0",
    );
    let robot = Robot::from_toml_str(&text).unwrap();
    let jerk = robot.joints().iter().find_map(|j| j.max_jerk()).unwrap();
    let expected = if robot
        .joints()
        .iter()
        .find(|j| j.max_jerk().is_some())
        .unwrap()
        .is_revolute()
    {
        90f64.to_radians()
    } else {
        90.0
    };
    assert!((jerk - expected).abs() < 1e-12);
}

#[test]
fn syntax_error_names_the_line() {
    let e = err(&GOOD.replace("link = 50.0", "link = = 50.0"));
    match e {
        RobotError::Syntax { line, .. } => assert_eq!(line, 7),
        other => panic!("expected a syntax error, got {other:?}"),
    }
}

#[test]
fn bad_base() {
    let e = err(&GOOD.replace("[1.0, 2.0, 30.0]", "[1.0, 2.0]"));
    assert!(matches!(e, RobotError::BadBase { .. }), "{e}");
}

#[test]
fn load_names_the_file() {
    let dir = std::env::temp_dir().join(format!("planar-kin-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bad.toml");
    std::fs::write(&path, GOOD.replace("[-70.0, 70.0]", "[80.0, 70.0]")).unwrap();
    let e = Robot::load(&path).unwrap_err();
    assert!(matches!(e, LoadError::Invalid { .. }));
    assert!(e.to_string().starts_with(&path.display().to_string()));
    assert!(e.to_string().contains("joint 1"));
    let missing = Robot::load(dir.join("missing.toml")).unwrap_err();
    assert!(matches!(missing, LoadError::Io { .. }));
    std::fs::remove_dir_all(&dir).unwrap();
}

use planar_kinematics::proptest_cases as cases;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(2000)))]

    /// Mangled robot files (bytes deleted, replaced, inserted) never panic
    /// the loader: they load or give an error.
    #[test]
    fn mangled_toml_never_panics(
        edits in prop::collection::vec((any::<prop::sample::Index>(), 0u8..3, prop::sample::select(
            vec!['"', '[', ']', '=', ',', '\n', '-', '.', '0', '9', 'e', 'n', 'a', 'i', ' ', '#', '{', '}'])), 1..6)
    ) {
        let mut text: Vec<char> = GOOD.chars().collect();
        for (index, op, c) in edits {
            let i = index.index(text.len().max(1));
            match op {
                0 if !text.is_empty() => { text.remove(i); }
                1 if !text.is_empty() => text[i] = c,
                _ => text.insert(i.min(text.len()), c),
            }
        }
        let text: String = text.into_iter().collect();
        match Robot::from_toml_str(&text) {
            Ok(robot) => prop_assert!(robot.dof() >= 1),
            Err(e) => prop_assert!(!e.to_string().is_empty()),
        }
    }

    /// Arbitrary text never panics the loader.
    #[test]
    fn arbitrary_text_never_panics(text in "\\PC{0,200}") {
        let _ = Robot::from_toml_str(&text);
    }
}

#[test]
fn top_level_key_after_joints_is_hinted() {
    let text = "[[joints]]\ntype = \"revolute\"\nlink = 1.0\nlimits_deg = [-10.0, 10.0]\nname = \"late\"\n";
    let (joint, e) = joint_err(text);
    assert_eq!(joint, 1);
    assert!(
        matches!(&e, JointError::TopLevelKey { field } if field == "name"),
        "{e}"
    );
    assert!(e.to_string().contains("above the first [[joints]]"));
}

#[test]
fn pair_with_a_string_says_so() {
    let (_, e) = joint_err(&GOOD.replace("[-70.0, 70.0]", "[\"a\", 70.0]"));
    assert!(
        matches!(
            e,
            JointError::WrongType {
                field: "limits_deg",
                found: "a string in the array",
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn overflowing_reach_is_refused_at_load() {
    // The issue's robot: links of 1e308 sum to infinity.
    let (joint, e) = joint_err(&GOOD.replace("link = 50.0", "link = 1e308"));
    assert_eq!(joint, 1);
    assert!(
        matches!(e, JointError::TooLarge { field: "link", value, .. } if value == 1e308),
        "{e}"
    );
    assert!(e.to_string().contains("1e308"), "{e}");
    let (joint, e) = joint_err(&GOOD.replace("[20.0, 45.0]", "[20.0, 1e101]"));
    assert_eq!(joint, 2);
    assert!(
        matches!(
            e,
            JointError::TooLarge {
                field: "limits",
                ..
            }
        ),
        "{e}"
    );
    // Each length within the bound, their sum beyond it: named at joint 2.
    let text = GOOD
        .replace("link = 50.0", "link = 6e99")
        .replace("[20.0, 45.0]", "[20.0, 6e99]");
    let e = err(&text);
    assert!(
        matches!(e, RobotError::ReachTooLarge { joint: 2, .. }),
        "{e}"
    );
    assert!(e.to_string().contains("joint 2"), "{e}");
    // Base coordinates too.
    let e = err(&GOOD.replace("[1.0, 2.0, 30.0]", "[1.0, -1e300, 30.0]"));
    assert!(
        matches!(&e, RobotError::BadBase { problem } if problem.contains("y = -1e300")),
        "{e}"
    );
    // At the bound, fine.
    let robot = Robot::from_toml_str(&GOOD.replace("link = 50.0", "link = 1e99")).unwrap();
    assert!(robot.max_reach().is_finite());
}

#[test]
fn echoed_values_are_clipped() {
    let long = "x".repeat(20_000);
    let (_, e) = joint_err(&GOOD.replace("type = \"prismatic\"", &format!("type = \"{long}\"")));
    let message = e.to_string();
    assert!(message.len() < 200, "{} bytes", message.len());
    assert!(
        message.contains(&format!("`{}…`", "x".repeat(60))),
        "{message}"
    );
    let e = err(&GOOD.replace("name = \"two\"", &format!("name = \"two\"\n{long} = 1")));
    assert!(e.to_string().len() < 200, "{e}");
}

/// A temporary directory for one test.
fn temp_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("planar-kin-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn files_beyond_the_limit_are_refused() {
    let dir = temp_dir("limit");
    let path = dir.join("big.toml");
    // A valid file padded with a comment to one byte over the limit.
    let limit = planar_kinematics::ROBOT_FILE_LIMIT as usize;
    let mut text = GOOD.to_string();
    text.push('#');
    text.push_str(&" ".repeat(limit - text.len()));
    std::fs::write(&path, &text).unwrap();
    assert!(Robot::load(&path).is_ok(), "exactly at the limit loads");
    text.push(' ');
    std::fs::write(&path, &text).unwrap();
    let e = Robot::load(&path).unwrap_err();
    assert!(
        matches!(e, LoadError::TooLarge { limit: 1048576, .. }),
        "{e}"
    );
    assert!(e.to_string().contains("1 MiB"), "{e}");
    assert!(e.to_string().contains("big.toml"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[cfg(unix)]
#[test]
fn endless_inputs_are_refused_quickly() {
    let start = std::time::Instant::now();
    let e = Robot::load("/dev/zero").unwrap_err();
    assert!(matches!(e, LoadError::TooLarge { .. }), "{e}");
    // A FIFO whose writer never stops.
    let dir = temp_dir("fifo");
    let fifo = dir.join("robot.toml");
    let made = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap();
    assert!(made.success());
    let writer_path = fifo.clone();
    let writer = std::thread::spawn(move || {
        use std::io::Write;
        let mut f = std::fs::OpenOptions::new()
            .write(true)
            .open(writer_path)
            .unwrap();
        let chunk = vec![b'#'; 65536];
        // Until the reader closes its end (EPIPE).
        while f.write_all(&chunk).is_ok() {}
    });
    let e = Robot::load(&fifo).unwrap_err();
    assert!(matches!(e, LoadError::TooLarge { .. }), "{e}");
    writer.join().unwrap();
    assert!(start.elapsed().as_secs_f64() < 5.0, "{:?}", start.elapsed());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A robot file with widths, a continuous joint and self-collision, as
/// docs/formats.md describes them.
const ARM: &str = r#"
name = "arm"
self_collision = true
self_distance = 0.5

[[joints]]
type = "revolute"
link = 10.0
width = 2.0
continuous = true

[[joints]]
type = "revolute"
link = 8.0
limits_deg = [-90.0, 90.0]
width = 1.5

[[joints]]
type = "prismatic"
angle_deg = 0.0
limits = [1.0, 4.0]
width = 1
"#;

#[test]
fn widths_continuous_joints_and_self_collision_load() {
    let robot = Robot::from_toml_str(ARM).unwrap();
    assert!(robot.self_collision());
    assert_eq!(robot.self_distance(), 0.5);
    let j = robot.joints();
    assert_eq!([j[0].width(), j[1].width(), j[2].width()], [2.0, 1.5, 1.0]);
    assert!(j[0].is_continuous() && !j[1].is_continuous() && !j[2].is_continuous());
    assert_eq!(
        (j[0].min(), j[0].max()),
        (-std::f64::consts::PI, std::f64::consts::PI)
    );
    assert_eq!(j[0].file_limits(), [-180.0, 180.0]);
    // Any finite value of the continuous joint is within its limits, and it
    // is neither clamped nor wrapped; the limited joints are as before.
    let q = robot.q_from_file_units(&[540.0, 10.0, 2.0]).unwrap();
    assert!(robot.within_limits(&q, 0.0));
    assert_eq!(
        robot
            .check_limits(&[f64::NAN, 0.0, 2.0], 0.0)
            .unwrap_err()
            .index,
        0
    );
    assert_eq!(
        robot.check_limits(&[1e6, 2.0, 2.0], 0.0).unwrap_err().index,
        1
    );
    assert_eq!(
        robot.clamp(&[-20.0, 3.0, 9.0]),
        vec![-20.0, std::f64::consts::FRAC_PI_2, 4.0]
    );
    // File units: 540 degrees stays 540 (no clamp into [-180, 180]).
    let back = robot.q_to_file_units(&q);
    assert!((back[0] - 540.0).abs() < 1e-9, "{back:?}");
    // Defaults: no widths, no self-collision.
    let plain = Robot::from_toml_str(GOOD).unwrap();
    assert!(!plain.self_collision());
    assert_eq!(plain.self_distance(), 0.0);
    assert!(
        plain
            .joints()
            .iter()
            .all(|j| j.width() == 0.0 && !j.is_continuous())
    );
    // self_distance without self_collision: validated, kept, no effect.
    let off = Robot::from_toml_str(&ARM.replace("self_collision = true", "self_collision = false"))
        .unwrap();
    assert!(!off.self_collision());
    assert_eq!(off.self_distance(), 0.5);
}

#[test]
fn bad_widths_name_the_field() {
    for (width, needle) in [
        ("-1.0", "`width` = -1 is negative"),
        ("nan", "`width` = NaN is not a finite number"),
        ("inf", "`width` = inf is not a finite number"),
        ("1e101", "`width` = 1e101 is larger than 1e100"),
        ("\"wide\"", "field `width` must be a number, found a string"),
    ] {
        let (joint, e) = joint_err(&ARM.replace("width = 1.5", &format!("width = {width}")));
        assert_eq!(joint, 2, "{width}");
        assert!(e.to_string().contains(needle), "{width}: {e}");
    }
    let (joint, e) = joint_err(&ARM.replace("width = 1\n", "width = -0.5\n"));
    assert_eq!(joint, 3);
    assert_eq!(
        e,
        JointError::NegativeLength {
            field: "width",
            value: -0.5
        }
    );
}

#[test]
fn continuous_joints_are_validated() {
    // With limits_deg: refused, naming both keys.
    let (joint, e) = joint_err(&ARM.replace(
        "continuous = true",
        "continuous = true\nlimits_deg = [-90.0, 90.0]",
    ));
    assert_eq!((joint, e.clone()), (1, JointError::ContinuousWithLimits));
    assert!(e.to_string().contains("`limits_deg`") && e.to_string().contains("continuous"));
    // On a prismatic joint.
    let (joint, e) = joint_err(&ARM.replace(
        "limits = [1.0, 4.0]",
        "limits = [1.0, 4.0]\ncontinuous = true",
    ));
    assert_eq!((joint, e), (3, JointError::ContinuousPrismatic));
    // Not a boolean.
    let (joint, e) = joint_err(&ARM.replace("continuous = true", "continuous = 1"));
    assert_eq!(joint, 1);
    assert!(
        e.to_string()
            .contains("field `continuous` must be a boolean"),
        "{e}"
    );
    // `continuous = false` needs its limits.
    let (joint, e) = joint_err(&ARM.replace("continuous = true", "continuous = false"));
    assert_eq!(
        (joint, e),
        (
            1,
            JointError::MissingField {
                field: "limits_deg"
            }
        )
    );
}

#[test]
fn bad_self_collision_keys_name_the_key() {
    for (value, expected) in [
        (
            "-0.5",
            RobotError::Negative {
                key: "self_distance",
                value: -0.5,
            },
        ),
        (
            "1e101",
            RobotError::TooLarge {
                key: "self_distance",
                value: 1e101,
                limit: 1e100,
            },
        ),
    ] {
        let e = err(&ARM.replace("self_distance = 0.5", &format!("self_distance = {value}")));
        assert_eq!(e, expected);
        assert!(e.to_string().contains("key `self_distance`"), "{e}");
    }
    let e = err(&ARM.replace("self_distance = 0.5", "self_distance = nan"));
    assert!(matches!(e, RobotError::NotFinite { key: "self_distance", value } if value.is_nan()));
    assert!(
        e.to_string()
            .contains("`self_distance` = NaN is not a finite number"),
        "{e}"
    );
    let e = err(&ARM.replace("self_distance = 0.5", "self_distance = \"far\""));
    assert!(
        e.to_string()
            .contains("key `self_distance` must be a number"),
        "{e}"
    );
    let e = err(&ARM.replace("self_collision = true", "self_collision = \"yes\""));
    assert!(
        e.to_string()
            .contains("key `self_collision` must be a boolean"),
        "{e}"
    );
    // Written after a [[joints]] header, it lands in the joint: hinted.
    let moved = format!("{}\nself_collision = true\n", GOOD);
    let (joint, e) = joint_err(&moved);
    assert_eq!(joint, 2);
    assert!(matches!(e, JointError::TopLevelKey { .. }), "{e}");
}

#[test]
fn code_constructors_validate_widths_and_self_distance() {
    use planar_kinematics::Joint;
    let j = Joint::revolute(1.0, [-1.0, 1.0]).unwrap();
    assert_eq!(j.with_width(0.25).unwrap().width(), 0.25);
    assert!(j.with_width(-1e-9).is_err());
    assert!(j.with_width(f64::NAN).is_err());
    assert!(j.with_width(f64::INFINITY).is_err());
    assert!(Joint::continuous(-1.0).is_err());
    let robot = Robot::new("r", planar_geometry::Transform2::IDENTITY, vec![j]).unwrap();
    assert!(!robot.self_collision());
    let on = robot.clone().with_self_collision(0.1).unwrap();
    assert!(on.self_collision() && on.self_distance() == 0.1);
    assert!(!on.clone().without_self_collision().self_collision());
    for bad in [-0.1, f64::NAN, f64::NEG_INFINITY, 2e100] {
        assert!(robot.clone().with_self_collision(bad).is_err(), "{bad}");
    }
}
