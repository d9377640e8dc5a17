//! `planar check SCENE` and `planar render`: scene summaries, one-line
//! errors naming the file and field (exit 2), and deterministic SVG.

use crate::support::{assert_input_error, planar, root, stderr, stdout};

const SCENE: &str = r#"
robot = "ROBOT"
safety_distance = 2.0

[[obstacles]]
polygon = [[60.0, 20.0], [80.0, 20.0], [80.0, 40.0], [60.0, 40.0]]

[start]
q = [0.0, 0.0, 0.0, 0.0, 0.0]

[goal]
pose = [81.2017, 88.6496, -30.0]
"#;

/// A temporary scene file (robot path made absolute) with `from` replaced
/// by `to`.
fn temp_scene(name: &str, from: &str, to: &str) -> String {
    assert!(SCENE.contains(from), "{from}");
    let robot = root().join("configs/robots/paper-5dof.toml");
    let text = SCENE
        .replace(from, to)
        .replace("ROBOT", &robot.display().to_string());
    let dir = std::env::temp_dir().join(format!("planar-cli-scenes-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text).unwrap();
    path.display().to_string()
}

#[test]
fn check_every_config_scene() {
    for entry in std::fs::read_dir(root().join("configs/scenes")).unwrap() {
        let path = entry.unwrap().path();
        let out = planar(&["check", path.to_str().unwrap()]);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{}: {}",
            path.display(),
            stderr(&out)
        );
        let text = stdout(&out);
        assert!(text.starts_with("ok: scene"), "{text}");
        assert!(text.contains("start clearance:"), "{text}");
    }
}

#[test]
fn check_paper_scene_reports_the_clearance() {
    let out = planar(&["check", "configs/scenes/paper.toml"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = stdout(&out);
    assert!(text.contains("robot `paper-5dof`"), "{text}");
    assert!(
        text.contains(
            "start clearance: 58 cm (link 1 is 60 cm from obstacle 1; safety distance 2 cm)"
        ),
        "{text}"
    );
    assert!(
        text.contains("goal: pose x = 81.2017, y = 88.6496, phi = -30 deg"),
        "{text}"
    );
}

#[test]
fn check_goal_in_zone_notes_it() {
    let out = planar(&["check", "configs/scenes/goal-in-zone.toml"]);
    assert_eq!(out.status.code(), Some(0));
    assert!(stdout(&out).contains("note: the goal point is inside the safety zone of obstacle 1"));
}

/// Issue 24 item 7: a pose goal of the paper robot 134 from the base
/// (within its reach of 135) at phi = 180 degrees puts the wrist 139 out,
/// beyond the 130 of the first four joints. `plan` said "distance 139
/// exceeds the maximum reach 130.00000017453291: move the goal closer" and
/// `check` said nothing; both now say what is wrong and what to change.
#[test]
fn a_pose_goal_out_of_reach_by_its_orientation_is_explained() {
    let path = temp_scene(
        "wrist-out",
        "pose = [81.2017, 88.6496, -30.0]",
        "pose = [134.0, 0.0, 180.0]",
    );
    let expected = "the pose (134, 0, 180 deg) cannot be met: with the end at phi = 180 deg the last link puts joint 5's centre at (139, 0), 139 from the base, beyond the 130 the first 4 joints reach; the point (134, 0) itself is within the maximum reach 135: try another orientation";
    let out = planar(&["plan", &path]);
    assert_eq!(out.status.code(), Some(3), "{}", stderr(&out));
    let answer: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(answer["status"], "no_path");
    assert_eq!(answer["reason"], expected);
    let out = planar(&["check", &path]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = stdout(&out);
    assert!(text.contains(&format!("  note: {expected}\n")), "{text}");
    // A goal point beyond the reach keeps its own note, once.
    let path = temp_scene(
        "point-out",
        "pose = [81.2017, 88.6496, -30.0]",
        "position = [200.0, 0.0]",
    );
    let text = stdout(&planar(&["check", &path]));
    assert_eq!(text.matches("note:").count(), 1, "{text}");
    assert!(
        text.contains(
            "note: the goal point is 200 cm from the base, beyond the maximum reach 135 cm"
        )
    );
}

/// One bad scene: exit 2, one line naming the file and every needle.
fn bad(name: &str, from: &str, to: &str, needles: &[&str]) {
    let path = temp_scene(name, from, to);
    let out = planar(&["check", &path]);
    let mut all = vec![format!("{name}.toml")];
    all.extend(needles.iter().map(|s| s.to_string()));
    let all: Vec<&str> = all.iter().map(String::as_str).collect();
    assert_input_error(&out, &all);
    // render rejects it the same way, and writes nothing.
    let svg =
        std::env::temp_dir().join(format!("planar-cli-bad-{name}-{}.svg", std::process::id()));
    let out = planar(&["render", &path, "--svg", svg.to_str().unwrap()]);
    assert_input_error(&out, &all);
    assert!(!svg.exists());
}

#[test]
fn bad_unknown_key() {
    bad(
        "unknown-key",
        "safety_distance = 2.0",
        "safety_distance = 2.0\nsafety = 1",
        &["`safety`"],
    );
}

#[test]
fn bad_negative_safety_distance() {
    bad(
        "negative-k",
        "safety_distance = 2.0",
        "safety_distance = -2",
        &["`safety_distance`", "negative"],
    );
}

#[test]
fn bad_nan_safety_distance() {
    bad(
        "nan-k",
        "safety_distance = 2.0",
        "safety_distance = nan",
        &["`safety_distance`", "finite"],
    );
}

#[test]
fn bad_too_few_vertices() {
    bad(
        "two-vertices",
        "[[60.0, 20.0], [80.0, 20.0], [80.0, 40.0], [60.0, 40.0]]",
        "[[60.0, 20.0], [80.0, 20.0]]",
        &["obstacle 1", "`polygon`", "at least 3"],
    );
}

#[test]
fn bad_repeated_vertex() {
    bad(
        "repeated",
        "[[60.0, 20.0], [80.0, 20.0], [80.0, 40.0], [60.0, 40.0]]",
        "[[60.0, 20.0], [80.0, 20.0], [80.0, 40.0], [60.0, 20.0]]",
        &["obstacle 1", "vertex 4 repeats vertex 1"],
    );
}

#[test]
fn bad_non_finite_vertex() {
    bad(
        "inf-vertex",
        "[[60.0, 20.0], [80.0, 20.0], [80.0, 40.0], [60.0, 40.0]]",
        "[[60.0, 20.0], [80.0, inf], [80.0, 40.0], [60.0, 40.0]]",
        &["obstacle 1", "vertex 2", "non-finite"],
    );
}

#[test]
fn bad_self_intersecting() {
    bad(
        "bowtie",
        "[[60.0, 20.0], [80.0, 20.0], [80.0, 40.0], [60.0, 40.0]]",
        "[[60.0, 20.0], [80.0, 40.0], [80.0, 20.0], [60.0, 40.0]]",
        &["obstacle 1", "self-intersecting", "edge 1", "edge 3"],
    );
}

#[test]
fn bad_goal_two_forms() {
    bad(
        "two-goals",
        "pose = [81.2017, 88.6496, -30.0]",
        "pose = [81.2017, 88.6496, -30.0]\nposition = [1, 2]",
        &["[goal]", "`pose` and `position`"],
    );
}

#[test]
fn bad_goal_no_form() {
    bad(
        "no-goal-form",
        "pose = [81.2017, 88.6496, -30.0]",
        "",
        &["[goal]", "none"],
    );
}

#[test]
fn bad_start_wrong_length() {
    bad(
        "short-start",
        "q = [0.0, 0.0, 0.0, 0.0, 0.0]",
        "q = [0.0, 0.0]",
        &["`start.q`", "2 values", "expected 5"],
    );
}

#[test]
fn bad_start_outside_limits() {
    bad(
        "start-limits",
        "q = [0.0, 0.0, 0.0, 0.0, 0.0]",
        "q = [0.0, 95.0, 0.0, 0.0, 0.0]",
        &["`start.q`", "q2 = 95", "joint 2"],
    );
}

#[test]
fn bad_start_in_collision() {
    bad(
        "start-collision",
        "q = [0.0, 0.0, 0.0, 0.0, 0.0]",
        "q = [25.0, 0.0, 0.0, 0.0, 0.0]",
        &["`start.q`", "link 2", "obstacle 1", "clearance -2"],
    );
}

#[test]
fn bad_base_in_zone() {
    bad(
        "base-in-zone",
        "[[60.0, 20.0], [80.0, 20.0], [80.0, 40.0], [60.0, 40.0]]",
        "[[-3.0, 1.0], [3.0, 1.0], [3.0, 5.0], [-3.0, 5.0]]",
        &["base", "obstacle 1", "safety zone"],
    );
}

#[test]
fn bad_robot_path() {
    bad(
        "no-robot",
        "robot = \"ROBOT\"",
        "robot = \"nowhere/robot.toml\"",
        &["`robot`", "nowhere/robot.toml"],
    );
}

#[test]
fn render_scene_is_deterministic_svg() {
    let dir = std::env::temp_dir().join(format!("planar-cli-render-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let a = dir.join("a.svg");
    let out = planar(&[
        "render",
        "configs/scenes/u-trap.toml",
        "--svg",
        a.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(out.stdout.is_empty());
    let svg = std::fs::read_to_string(&a).unwrap();
    assert!(
        svg.starts_with("<svg xmlns=\"http://www.w3.org/2000/svg\""),
        "{svg}"
    );
    assert!(svg.trim_end().ends_with("</svg>"));
    for id in [
        "id=\"safety-zones\"",
        "id=\"zone-1\"",
        "id=\"obstacle-1\"",
        "id=\"arm\"",
        "id=\"goal\"",
        "id=\"legend\"",
        "id=\"link-5\"",
    ] {
        assert!(svg.contains(id), "{id}");
    }
    // The zone keeps its arcs; y is flipped (the U lies above the x axis).
    assert!(svg.contains(" A2 2 0 0 "), "arcs of radius k = 2");
    assert!(svg.contains("points=\"70,-30 115,-30"), "y flipped");
    // The same picture on stdout, byte for byte.
    let out = planar(&["render", "configs/scenes/u-trap.toml", "--svg", "-"]);
    assert_eq!(out.status.code(), Some(0));
    assert_eq!(stdout(&out), svg);
}

#[test]
fn render_robot_at_midpoints_and_at_q() {
    let out = planar(&["render", "configs/robots/planar-2r.toml", "--svg", "-"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let svg = stdout(&out);
    assert!(svg.contains("limit midpoints q"), "{svg}");
    assert!(!svg.contains("safety-zones"));
    let out = planar(&[
        "render",
        "configs/robots/planar-2r.toml",
        "--q",
        "0,-30",
        "--svg",
        "-",
    ]);
    assert!(stdout(&out).contains("[0, -30]"));
}

#[test]
fn render_marks_links_in_a_zone() {
    let out = planar(&[
        "render",
        "configs/scenes/paper.toml",
        "--q",
        "70,-35,0,0,0",
        "--svg",
        "-",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let svg = stdout(&out);
    assert!(
        svg.contains("id=\"link-2\" x1=\"17.101\" y1=\"-46.985\""),
        "{svg}"
    );
    assert!(svg.contains("link 2 in the zone of obstacle 1"));
}

#[test]
fn render_bad_q_is_input_error() {
    let svg = std::env::temp_dir().join(format!("planar-cli-badq-{}.svg", std::process::id()));
    let out = planar(&[
        "render",
        "configs/scenes/paper.toml",
        "--q",
        "1,2",
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert_input_error(&out, &["--q", "5 joints"]);
    assert!(!svg.exists());
    let out = planar(&["render", "configs/scenes/paper.toml"]);
    assert_eq!(out.status.code(), Some(2), "--svg is required");
}

/// A three-link arm in one plane with widths and a continuous first joint.
const WIDE_ARM: &str = r#"
name = "wide"
length_unit = "cm"
self_collision = true
self_distance = 0.5

[[joints]]
type = "revolute"
link = 10.0
continuous = true
width = 2.0

[[joints]]
type = "revolute"
link = 10.0
limits_deg = [-180.0, 180.0]
width = 1.0

[[joints]]
type = "revolute"
link = 10.0
limits_deg = [-180.0, 180.0]
width = 2.0
"#;

/// A scene for WIDE_ARM (written beside it) with `start` as its start.
fn wide_scene(name: &str, robot: &str, start: &str) -> String {
    let robot_path = crate::support::temp(&format!("{name}-robot.toml"), robot);
    let scene = format!(
        "robot = \"{}\"\nsafety_distance = 1.0\n[[obstacles]]\npolygon = [[0.0, 5.0], [10.0, 5.0], [10.0, 8.0], [0.0, 8.0]]\n[start]\nq = {start}\n[goal]\nq = [0.0, 0.0, 0.0]\n",
        robot_path.display()
    );
    crate::support::temp(&format!("{name}.toml"), &scene)
        .display()
        .to_string()
}

#[test]
fn check_robot_shows_widths_continuous_joints_and_self_collision() {
    let path = crate::support::temp("wide-arm.toml", WIDE_ARM);
    let out = planar(&["check", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = stdout(&out);
    assert!(
        text.starts_with(
            "ok: robot `wide`: 3 joints (3 revolute, 0 prismatic), maximum reach 30 cm, self-collision on (self distance 0.5 cm)"
        ),
        "{text}"
    );
    assert!(
        text.contains("  joint 1: revolute, link 10, continuous, width 2\n"),
        "{text}"
    );
    assert!(
        text.contains("  joint 2: revolute, link 10, limits [-180, 180] deg, width 1\n"),
        "{text}"
    );
    assert!(!text.contains("note:"), "{text}");
}

#[test]
fn check_robot_in_self_collision_everywhere_says_so() {
    // Links 1 and 3, 2 and 17.5 wide with 10 between them, always overlap.
    let robot = WIDE_ARM.replace(
        "limits_deg = [-180.0, 180.0]\nwidth = 2.0",
        "limits_deg = [-180.0, 180.0]\nwidth = 17.5",
    );
    assert_ne!(robot, WIDE_ARM);
    let path = crate::support::temp("always.toml", &robot);
    let out = planar(&["check", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(
        stdout(&out).contains(
            "note: links 1 and 3 are in self-collision at every configuration: the links between them are only 10 cm long, and they must be more than 10.25 cm apart (no configuration is free)"
        ),
        "{}",
        stdout(&out)
    );
    // As a scene's robot: the start is exit 2, naming the links and why.
    let scene = wide_scene("always-scene", &robot, "[180.0, 90.0, 90.0]");
    let out = planar(&["check", &scene]);
    assert_input_error(
        &out,
        &[
            "always-scene.toml",
            "`start.q`",
            "links 1 and 3 are in self-collision",
            "at every configuration",
        ],
    );
}

#[test]
fn check_scene_with_self_collision_reports_the_nearest_pair() {
    // Link 2 turned down, link 3 back under link 1: 10 below it.
    let scene = wide_scene("wide-ok", WIDE_ARM, "[0.0, -90.0, -90.0]");
    let out = planar(&["check", &scene]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = stdout(&out);
    assert!(
        text.contains(
            "start clearance: 3 cm (link 1 is 5 cm from obstacle 1; safety distance 1 cm plus half the link's width 1 cm)"
        ),
        "{text}"
    );
    assert!(
        text.contains(
            "start self-clearance: 7.5 cm (links 1 and 3 are 10 cm apart; they must be more than 2.5 cm apart)"
        ),
        "{text}"
    );
    // Folded so that link 3 lies on link 1: exit 2 naming both links.
    let scene = wide_scene("wide-bad", WIDE_ARM, "[0.0, 180.0, 180.0]");
    let out = planar(&["check", &scene]);
    assert_input_error(
        &out,
        &[
            "wide-bad.toml",
            "key `start.q`: links 1 and 3 are in self-collision (distance 0, they must be more than 2.5 apart)",
        ],
    );
}

#[test]
fn render_draws_links_as_capsules_of_their_width() {
    let scene = wide_scene("wide-render", WIDE_ARM, "[0.0, -90.0, -90.0]");
    let out = planar(&["render", &scene, "--svg", "-"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let svg = stdout(&out);
    assert!(
        svg.contains(r#"<g id="capsules" stroke-linecap="round" stroke-opacity="0.35">"#),
        "{svg}"
    );
    assert!(
        svg.contains(r##"<line id="capsule-1" x1="0" y1="0" x2="10" y2="0" stroke="#1f5fbf" stroke-width="2"/>"##),
        "{svg}"
    );
    assert!(svg.contains(r#"id="capsule-2""#) && svg.contains(r#"stroke-width="1"/>"#));
    assert!(svg.contains("self-clearance 7.5 cm (links 1, 3)"), "{svg}");
    // Links in self-collision are red, capsule and line.
    let out = planar(&["render", &scene, "--q", "0,170,170", "--svg", "-"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let svg = stdout(&out);
    for id in ["capsule-1", "capsule-3", "link-1", "link-3"] {
        let line = svg
            .lines()
            .find(|l| l.contains(&format!("id=\"{id}\"")))
            .unwrap();
        assert!(line.contains("#d62728"), "{line}");
    }
    let line = svg
        .lines()
        .find(|l| l.contains("id=\"capsule-2\""))
        .unwrap();
    assert!(line.contains("#1f5fbf"), "{line}");
    assert!(svg.contains("links 1 and 3 in self-collision"), "{svg}");
    // A robot without widths draws no capsules (the pictures so far).
    let out = planar(&["render", "configs/scenes/paper.toml", "--svg", "-"]);
    assert!(!stdout(&out).contains("capsule"));
}

#[test]
fn check_counts_one_joint_in_the_singular() {
    let one = "name = \"one\"\n\n[[joints]]\ntype = \"revolute\"\nlink = 1.0\nlimits_deg = [-90.0, 90.0]\n";
    let path = crate::support::temp("one-joint.toml", one);
    let out = planar(&["check", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = stdout(&out);
    assert!(
        text.starts_with("ok: robot `one`: 1 joint (1 revolute, 0 prismatic)"),
        "{text}"
    );
}
