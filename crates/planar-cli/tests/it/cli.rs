//! `planar fk`, `check`, `demo` and `workspace` end to end, and the errors
//! common to all subcommands: outputs, exit codes and one-line messages.

use std::path::PathBuf;

use crate::support::{assert_input_error, planar, root, stderr, stdout, temp};

/// A temporary robot file with `text`, named after the test.
fn temp_robot(name: &str, text: &str) -> PathBuf {
    temp(&format!("{name}.toml"), text)
}

const GOOD: &str = r#"
name = "two"
[[joints]]
type = "revolute"
link = 50.0
limits_deg = [-70.0, 70.0]
[[joints]]
type = "prismatic"
angle_deg = 0.0
limits = [20.0, 45.0]
"#;

#[test]
fn fk_paper_table2() {
    let out = planar(&[
        "fk",
        "configs/robots/paper-5dof.toml",
        "--q",
        "47.51,23.56,-46.29,-72.82,-1.97",
        "--json",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let x = v["end"]["x"].as_f64().unwrap();
    let y = v["end"]["y"].as_f64().unwrap();
    let phi = v["end"]["phi_deg"].as_f64().unwrap();
    assert!(
        (x - 83.89).abs() < 0.01 && (y - 76.01).abs() < 0.01,
        "{x} {y}"
    );
    assert!((phi + 50.01).abs() < 1e-9);
    assert_eq!(v["joint_centres"].as_array().unwrap().len(), 6);
    assert_eq!(v["joint_centres"][0][0].as_f64(), Some(0.0));
}

#[test]
fn fk_text_and_out_file() {
    let dir = std::env::temp_dir().join(format!("planar-cli-out-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("fk.txt");
    let out = planar(&[
        "fk",
        "configs/robots/planar-2r.toml",
        "--q",
        "0,0",
        "--out",
        file.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(out.stdout.is_empty());
    let text = std::fs::read_to_string(&file).unwrap();
    // base (0.5, -0.25) at 15 degrees, links 1.0 + 0.7 straight.
    let x = 0.5 + 1.7 * 15f64.to_radians().cos();
    assert!(text.contains(&format!("x = {x:.6}")), "{text}");
    assert!(text.contains("phi = 15.000000 deg"), "{text}");
}

#[test]
fn fk_negative_values_and_limit_warning() {
    let out = planar(&["fk", "configs/robots/paper-5dof.toml", "--q", "-80,0,0,0,0"]);
    assert_eq!(out.status.code(), Some(0));
    assert!(
        stderr(&out).contains("warning: q1 = -80"),
        "{}",
        stderr(&out)
    );
}

/// Issue 24 item 7: `fk --json` echoed q = -30 as -29.999999999999996
/// (degrees to radians and back); it echoes the values as given, and the
/// limit warning shows the value as given too.
#[test]
fn fk_json_echoes_q_as_given() {
    let q = "-30,0.1,-0,12.345678901234567,100.0000001";
    let out = planar(&["fk", "configs/robots/paper-5dof.toml", "--q", q, "--json"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let echoed: Vec<f64> = v["q"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let given: Vec<f64> = q.split(',').map(|x| x.parse().unwrap()).collect();
    assert_eq!(echoed, given);
    assert!(stdout(&out).contains("-30.0,"), "{}", stdout(&out));
    // Just outside [-90, 90]: the warning does not round it to 100.
    assert!(
        stderr(&out).contains("warning: q5 = 100.0000001 is outside its limits [-90, 90]"),
        "{}",
        stderr(&out)
    );
}

#[test]
fn fk_wrong_q_length_is_input_error() {
    let out = planar(&["fk", "configs/robots/paper-5dof.toml", "--q", "1,2,3"]);
    assert_input_error(&out, &["--q", "5 joints", "3 values"]);
    let out = planar(&["fk", "configs/robots/paper-5dof.toml", "--q", "1,2,x,4,5"]);
    assert_input_error(&out, &["--q", "value 3", "`x`"]);
    let out = planar(&["fk", "configs/robots/paper-5dof.toml", "--q", "1,2,nan,4,5"]);
    assert_input_error(&out, &["--q", "value 3"]);
}

#[test]
fn check_good_files() {
    for entry in std::fs::read_dir(root().join("configs/robots")).unwrap() {
        let path = entry.unwrap().path();
        let out = planar(&["check", path.to_str().unwrap()]);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{}: {}",
            path.display(),
            stderr(&out)
        );
        assert!(stdout(&out).starts_with("ok: robot"));
    }
}

/// Each bad-input case of the robot file: exit 2, one line naming the file,
/// the joint and the field.
#[test]
fn check_bad_robot_files() {
    let cases: &[(&str, String, &[&str])] = &[
        (
            "unknown-key",
            GOOD.replace("link = 50.0", "lenk = 50.0"),
            &["joint 1", "`lenk`"],
        ),
        (
            "min-above-max",
            GOOD.replace("[-70.0, 70.0]", "[80.0, 70.0]"),
            &["joint 1", "`limits_deg`", "80", "70"],
        ),
        (
            "negative-length",
            GOOD.replace("link = 50.0", "link = -1.0"),
            &["joint 1", "`link`", "negative"],
        ),
        (
            "nan",
            GOOD.replace("link = 50.0", "link = nan"),
            &["joint 1", "`link`", "finite"],
        ),
        (
            "infinite",
            GOOD.replace("[20.0, 45.0]", "[20.0, inf]"),
            &["joint 2", "`limits`", "finite"],
        ),
        (
            "outside-360",
            GOOD.replace("[-70.0, 70.0]", "[-400.0, 70.0]"),
            &["joint 1", "`limits_deg`", "-400"],
        ),
        (
            "no-joints",
            "name = \"x\"\njoints = []\n".to_string(),
            &["joints"],
        ),
        (
            "wrong-type",
            GOOD.replace("\"prismatic\"", "\"telescopic\""),
            &["joint 2", "telescopic"],
        ),
        (
            "syntax",
            GOOD.replace("link = 50.0", "link = = 50.0"),
            &["line 5"],
        ),
        (
            "negative-width",
            GOOD.replace("link = 50.0", "link = 50.0\nwidth = -2.0"),
            &["joint 1", "`width`", "negative"],
        ),
        (
            "nan-width",
            GOOD.replace("link = 50.0", "link = 50.0\nwidth = nan"),
            &["joint 1", "`width`", "finite"],
        ),
        (
            "huge-width",
            GOOD.replace(
                "limits = [20.0, 45.0]",
                "limits = [20.0, 45.0]\nwidth = 1e200",
            ),
            &["joint 2", "`width`", "1e200", "1e100"],
        ),
        (
            "continuous-with-limits",
            GOOD.replace("link = 50.0", "link = 50.0\ncontinuous = true"),
            &["joint 1", "`limits_deg`", "continuous"],
        ),
        (
            "continuous-prismatic",
            GOOD.replace(
                "limits = [20.0, 45.0]",
                "limits = [20.0, 45.0]\ncontinuous = true",
            ),
            &["joint 2", "`continuous`", "prismatic"],
        ),
        (
            "negative-self-distance",
            format!("self_collision = true\nself_distance = -1\n{GOOD}"),
            &["`self_distance`", "negative"],
        ),
        (
            "huge-self-distance",
            format!("self_distance = 1e300\n{GOOD}"),
            &["`self_distance`", "1e300", "1e100"],
        ),
        (
            "nan-self-distance",
            format!("self_distance = nan\n{GOOD}"),
            &["`self_distance`", "finite"],
        ),
        (
            "zero-velocity",
            GOOD.replace(
                "limits = [20.0, 45.0]",
                "limits = [20.0, 45.0]\nmax_velocity = 0",
            ),
            &["joint 2", "`max_velocity`"],
        ),
        (
            "negative-acceleration",
            GOOD.replace(
                "limits = [20.0, 45.0]",
                "limits = [20.0, 45.0]\nmax_acceleration = -3.0",
            ),
            &["joint 2", "`max_acceleration`"],
        ),
        (
            "nan-velocity",
            GOOD.replace(
                "limits_deg = [-70.0, 70.0]",
                "limits_deg = [-70.0, 70.0]\nmax_velocity = nan",
            ),
            &["joint 1", "`max_velocity`"],
        ),
        (
            "zero-jerk",
            GOOD.replace(
                "limits = [20.0, 45.0]",
                "limits = [20.0, 45.0]\nmax_jerk = 0.0",
            ),
            &["joint 2", "`max_jerk`"],
        ),
        (
            "nan-jerk",
            GOOD.replace(
                "limits_deg = [-70.0, 70.0]",
                "limits_deg = [-70.0, 70.0]\nmax_jerk = nan",
            ),
            &["joint 1", "`max_jerk`"],
        ),
    ];
    for (name, text, needles) in cases {
        let path = temp_robot(name, text);
        let out = planar(&["check", path.to_str().unwrap()]);
        let mut all = needles.to_vec();
        let shown = path.display().to_string();
        all.push(&shown);
        assert_input_error(&out, &all);
        let out = planar(&["fk", path.to_str().unwrap(), "--q", "0,30"]);
        assert_input_error(&out, &all);
    }
}

#[test]
fn missing_file_and_bad_arguments() {
    let out = planar(&["check", "no/such/robot.toml"]);
    assert_input_error(&out, &["no/such/robot.toml"]);
    let out = planar(&["fk", "configs/robots/paper-5dof.toml"]);
    assert_input_error(&out, &["--q"]);
    let out = planar(&["frobnicate"]);
    assert_input_error(&out, &["frobnicate"]);
}

#[test]
fn demo_shows_table2_misses_eq5_and_writes_its_figures() {
    let dir = std::env::temp_dir().join(format!("planar-demo-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = planar(&["demo", "--out", dir.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = stdout(&out);
    assert!(
        text.contains("FK of Table 2: x = 83.8867, y = 76.0135, phi = -50.0100 deg"),
        "{text}"
    );
    assert!(text.contains("does not reach its own target"), "{text}");
    // Our solution of Eq. (5), verified by FK to 6 decimals.
    assert!(
        text.contains("FK gives x = 81.201700, y = 88.649600, phi = -30.000000 deg"),
        "{text}"
    );
    assert!(text.contains("| 180 | none |"), "{text}");
    let summary = std::fs::read_to_string(dir.join("summary.md")).unwrap();
    assert_eq!(summary, text);
    assert!(text.contains("the paper's method: no path"), "{text}");
    for figure in [
        "fig3-ik.svg",
        "fig4-workspace.svg",
        "fig8-scene.svg",
        "fig9-convex.svg",
        "fig10-concave.svg",
        "fig11-full-planner.svg",
    ] {
        let svg = std::fs::read_to_string(dir.join(figure)).unwrap();
        assert!(
            svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"),
            "{figure}"
        );
        assert!(text.contains(figure), "summary links {figure}");
    }
    // Progress goes to stderr.
    assert!(stderr(&out).contains("demo: ["), "{}", stderr(&out));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn demo_into_an_unwritable_directory_is_one_line() {
    let file = temp("demo-not-a-dir", "x");
    let out = planar(&["demo", "--out", file.join("sub").to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(stderr(&out).lines().count(), 1, "{}", stderr(&out));
}

#[test]
fn no_subcommand_and_unwritable_output_are_one_line_errors() {
    let out = planar(&[]);
    assert_input_error(&out, &["subcommand"]);
    let out = planar(&[
        "fk",
        "configs/robots/paper-5dof.toml",
        "--q",
        "0,0,0,0,0",
        "--out",
        "/no/such/dir/out.txt",
    ]);
    assert_input_error(&out, &["/no/such/dir/out.txt"]);
}

#[test]
fn workspace_json_and_bad_angles() {
    let out = planar(&["workspace", "configs/robots/planar-3r.toml", "--rays", "8"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["robot"], "planar-3r");
    assert!(v["orientation_deg"].is_null());
    let rays = v["rays"].as_array().unwrap();
    assert_eq!(rays.len(), 8);
    assert_eq!(rays[1]["angle_deg"].as_f64(), Some(45.0));
    let first = &rays[0]["intervals"][0];
    assert_eq!(first["witness"][0].as_array().unwrap().len(), 3);
    assert!((first["r"][1].as_f64().unwrap() - 85.0).abs() < 1e-6);
    let file = temp("angles.txt", "0\n\n12.5\nabc\n");
    let out = planar(&[
        "workspace",
        "configs/robots/planar-3r.toml",
        "--angles",
        file.to_str().unwrap(),
    ]);
    assert_input_error(&out, &["line 4", "abc"]);
    let out = planar(&["workspace", "configs/robots/planar-3r.toml"]);
    assert_eq!(out.status.code(), Some(2));
}
