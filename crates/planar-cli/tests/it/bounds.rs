//! Issue 15, "Lost data" and "Bounded, always": outputs never destroy
//! inputs or leave partial files, inputs are read within limits, closed
//! outputs fail, temporary files go away on signals, and user values are
//! bounded in messages and SVG.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use crate::support::{assert_input_error, planar, root, stderr, stdout};

const PAPER: &str = "configs/robots/paper-5dof.toml";

/// A fresh, empty directory for one test.
fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("planar-bounds-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// The names of the files in `dir`, sorted.
fn listing(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

const TARGETS: &str = "x,y,phi_deg\n81.2017,88.6496,-30\n500,0,0\n";

#[test]
fn an_output_that_is_an_input_is_refused() {
    let d = dir("same-file");
    let targets = write(&d, "t.csv", TARGETS);
    let out = planar(&["ik", PAPER, "--targets", s(&targets), "--out", s(&targets)]);
    assert_input_error(&out, &["t.csv", "input"]);
    assert_eq!(std::fs::read_to_string(&targets).unwrap(), TARGETS);
    // Spelled another way.
    let other = d.join("x/../t.csv");
    std::fs::create_dir_all(d.join("x")).unwrap();
    let out = planar(&["ik", PAPER, "--targets", s(&targets), "--out", s(&other)]);
    assert_input_error(&out, &["input"]);
    // The robot file, for fk; the scene's robot file, for check.
    let robot = d.join("robot.toml");
    std::fs::copy(root().join(PAPER), &robot).unwrap();
    let before = std::fs::read_to_string(&robot).unwrap();
    let out = planar(&["fk", s(&robot), "--q", "0,0,0,0,0", "--out", s(&robot)]);
    assert_input_error(&out, &["robot.toml"]);
    let scene = write(
        &d,
        "scene.toml",
        "robot = \"robot.toml\"\n[start]\nq = [0, 0, 0, 0, 0]\n[goal]\nposition = [50, 50]\n",
    );
    let out = planar(&["check", s(&scene), "--out", s(&robot)]);
    assert_input_error(&out, &["robot.toml"]);
    let out = planar(&["render", s(&scene), "--svg", s(&robot)]);
    assert_input_error(&out, &["robot.toml"]);
    assert_eq!(std::fs::read_to_string(&robot).unwrap(), before);
    // Through a symbolic link.
    #[cfg(unix)]
    {
        let link = d.join("link.csv");
        std::os::unix::fs::symlink(&targets, &link).unwrap();
        let out = planar(&["ik", PAPER, "--targets", s(&targets), "--out", s(&link)]);
        assert_input_error(&out, &["input"]);
        assert_eq!(std::fs::read_to_string(&targets).unwrap(), TARGETS);
    }
}

#[test]
fn a_failed_command_leaves_the_old_output_and_no_temporary_file() {
    let d = dir("atomic");
    let out_file = write(&d, "out.csv", "old\n");
    let bad = write(&d, "bad.csv", "x,y,phi_deg\n1,2,3\n4,b,6\n");
    let out = planar(&["ik", PAPER, "--targets", s(&bad), "--out", s(&out_file)]);
    assert_input_error(&out, &["line 3"]);
    assert_eq!(std::fs::read_to_string(&out_file).unwrap(), "old\n");
    assert_eq!(listing(&d), ["bad.csv", "out.csv"]);
    // A good run replaces it whole, with nothing left beside it.
    let good = write(&d, "good.csv", TARGETS);
    let out = planar(&["ik", PAPER, "--targets", s(&good), "--out", s(&out_file)]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = std::fs::read_to_string(&out_file).unwrap();
    assert!(text.starts_with("status,q1") && text.ends_with("unreachable,,,,,\n"));
    assert_eq!(listing(&d), ["bad.csv", "good.csv", "out.csv"]);
    // Every subcommand's --out: the same rule.
    for args in [
        vec!["fk", PAPER, "--q", "0,0,0,0,0", "--out"],
        vec!["check", PAPER, "--out"],
        vec!["workspace", PAPER, "--rays", "8", "--out"],
        vec!["plan", "configs/scenes/paper.toml", "--out"],
        vec!["render", PAPER, "--svg"],
    ] {
        let target = d.join(format!("{}.out", args[0]));
        let mut args = args.clone();
        args.push(s(&target));
        let out = planar(&args);
        assert_eq!(out.status.code(), Some(0), "{args:?}: {}", stderr(&out));
        assert!(std::fs::metadata(&target).unwrap().len() > 0);
    }
    assert!(
        listing(&d).iter().all(|n| !n.ends_with(".tmp")),
        "{:?}",
        listing(&d)
    );
    // An output into a missing directory: exit 2 naming it.
    let out = planar(&[
        "fk",
        PAPER,
        "--q",
        "0,0,0,0,0",
        "--out",
        "no/such/dir/fk.txt",
    ]);
    assert_input_error(
        &out,
        &[
            "no/such/dir/fk.txt",
            "the directory no/such/dir does not exist",
        ],
    );
    // An output under a file: its parent is not a directory.
    let file = write(&d, "plain.txt", "x\n");
    let under = file.join("fk.txt");
    let out = planar(&["fk", PAPER, "--q", "0,0,0,0,0", "--out", s(&under)]);
    assert_input_error(
        &out,
        &[s(&under), &format!("{} is not a directory", s(&file))],
    );
}

/// Issue 24 item 7: `--out /proc/version` said "No such file or
/// directory" of a file that exists. The temporary file beside it cannot
/// be created (procfs takes no new files, sysfs refuses them even to
/// root): the message names the directory and why, and nothing is written.
#[cfg(target_os = "linux")]
#[test]
fn an_output_directory_that_takes_no_new_files_is_named() {
    for (out_file, needles) in [
        (
            "/proc/version",
            &[
                "/proc/version: cannot write output: the directory /proc does not accept new files",
                "No such file or directory",
                "temporary file",
            ][..],
        ),
        (
            "/sys/planar-out.txt",
            &[
                "/sys/planar-out.txt: cannot write output: the directory /sys does not let planar create files",
                "Permission denied",
            ][..],
        ),
    ] {
        let out = planar(&["fk", PAPER, "--q", "0,0,0,0,0", "--out", out_file]);
        assert_input_error(&out, needles);
    }
    assert!(
        std::fs::read_to_string("/proc/version")
            .unwrap()
            .starts_with("Linux")
    );
}

#[cfg(target_os = "linux")]
#[test]
fn a_closed_or_full_standard_output_is_exit_2() {
    let bin = env!("CARGO_BIN_EXE_planar");
    for command in [
        "fk configs/robots/paper-5dof.toml --q 0,0,0,0,0",
        "workspace configs/robots/planar-2r.toml --rays 36",
        "check configs/robots/paper-5dof.toml",
    ] {
        for redirect in [">&-", ">/dev/full"] {
            let out = Command::new("sh")
                .arg("-c")
                .arg(format!("exec \"$0\" {command} {redirect}"))
                .arg(bin)
                .current_dir(root())
                .output()
                .unwrap();
            assert_eq!(
                out.status.code(),
                Some(2),
                "{command} {redirect}: {}",
                stderr(&out)
            );
            assert_eq!(stderr(&out).lines().count(), 1, "{}", stderr(&out));
            assert!(stderr(&out).contains("standard output"), "{}", stderr(&out));
        }
    }
    // ik targets from a file, to a closed stdout.
    let d = dir("closed");
    let targets = write(&d, "t.csv", TARGETS);
    let out = Command::new("sh")
        .arg("-c")
        .arg(format!(
            "exec \"$0\" ik configs/robots/paper-5dof.toml --targets {} >&-",
            s(&targets)
        ))
        .arg(bin)
        .current_dir(root())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    // /dev/null is not closed.
    let out = Command::new(bin)
        .args(["fk", PAPER, "--q", "0,0,0,0,0"])
        .current_dir(root())
        .stdout(Stdio::null())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
}

#[test]
fn a_reader_closing_the_pipe_ends_quietly() {
    use std::io::Read;
    let mut child = Command::new(env!("CARGO_BIN_EXE_planar"))
        .args([
            "workspace",
            "configs/robots/planar-2r.toml",
            "--rays",
            "200000",
        ])
        .current_dir(root())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut head = [0u8; 16];
    child.stdout.take().unwrap().read_exact(&mut head).unwrap();
    // The pipe's reading end is dropped here.
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(out.stderr.is_empty(), "{}", stderr(&out));
}

#[cfg(unix)]
#[test]
fn endless_inputs_are_refused_quickly() {
    let start = Instant::now();
    let out = planar(&["check", "/dev/zero"]);
    assert_input_error(&out, &["/dev/zero", "8 MiB"]);
    let out = planar(&["render", "/dev/zero", "--svg", "-"]);
    assert_input_error(&out, &["/dev/zero", "limit"]);
    let out = planar(&["fk", "/dev/zero", "--q", "0"]);
    assert_input_error(&out, &["/dev/zero", "1 MiB"]);
    let out = planar(&["ik", PAPER, "--targets", "/dev/zero"]);
    assert_input_error(&out, &["/dev/zero", "line 1", "4 KiB"]);
    let out = planar(&["workspace", PAPER, "--angles", "/dev/zero"]);
    assert_input_error(&out, &["/dev/zero", "line 1", "4 KiB"]);
    let d = dir("endless");
    let scene = write(
        &d,
        "scene.toml",
        "robot = \"/dev/zero\"\n[start]\nq = [0]\n[goal]\nposition = [1, 1]\n",
    );
    for command in ["check", "plan"] {
        let out = planar(&[command, s(&scene)]);
        assert_input_error(&out, &["scene.toml", "/dev/zero", "1 MiB"]);
    }
    // A FIFO whose writer never stops.
    let fifo = d.join("fifo.toml");
    assert!(
        Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap()
            .success()
    );
    let path = fifo.clone();
    let writer = std::thread::spawn(move || {
        use std::io::Write;
        let mut f = std::fs::OpenOptions::new().write(true).open(path).unwrap();
        let chunk = vec![b'#'; 65536];
        while f.write_all(&chunk).is_ok() {}
    });
    let out = planar(&["check", s(&fifo)]);
    assert_input_error(&out, &["fifo.toml", "limit"]);
    writer.join().unwrap();
    assert!(
        start.elapsed() < Duration::from_secs(20),
        "{:?}",
        start.elapsed()
    );
}

#[test]
fn overflowing_robots_are_refused_at_load() {
    let d = dir("overflow");
    let robot = write(
        &d,
        "huge.toml",
        "name = \"huge\"\n[[joints]]\ntype = \"revolute\"\nlink = 1e308\nlimits_deg = [-90, 90]\n[[joints]]\ntype = \"revolute\"\nlink = 1e308\nlimits_deg = [-90, 90]\n",
    );
    for args in [
        vec!["check", s(&robot)],
        vec!["fk", s(&robot), "--q", "0,0"],
        vec!["workspace", s(&robot), "--rays", "4"],
        vec!["render", s(&robot), "--svg", "-"],
    ] {
        let out = planar(&args);
        assert_input_error(&out, &["huge.toml", "joint 1", "`link`", "1e308"]);
    }
    let robot = write(
        &d,
        "base.toml",
        "name = \"b\"\nbase = [1e300, 0, 0]\n[[joints]]\ntype = \"revolute\"\nlink = 1\nlimits_deg = [-90, 90]\n",
    );
    let out = planar(&["check", s(&robot)]);
    assert_input_error(&out, &["base.toml", "`base`", "1e300"]);
}

#[test]
fn whitespace_only_lines_are_blank() {
    let d = dir("blank");
    let targets = write(
        &d,
        "spaces.csv",
        "   \nx,y,phi_deg\n81.2017,88.6496,-30\n   \n\t \n\n500,0,0\n  \r\n",
    );
    let out = planar(&["ik", PAPER, "--targets", s(&targets)]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let rows: Vec<String> = stdout(&out).lines().map(str::to_string).collect();
    assert_eq!(rows.len(), 3, "{rows:?}");
    assert!(rows[1].starts_with("ok,") && rows[2].starts_with("unreachable,"));
    // Line numbers still count them.
    let bad = write(&d, "bad.csv", "x,y,phi_deg\n   \n1,2,3\n \t\n\n4,b,6\n");
    let out = planar(&["ik", PAPER, "--targets", s(&bad)]);
    assert_input_error(&out, &["line 6", "column 2"]);
    let bad = write(&d, "bad-header.csv", "  \n\nx,y\n");
    let out = planar(&["ik", PAPER, "--targets", s(&bad)]);
    assert_input_error(&out, &["line 3", "x,y,phi_deg"]);
}

#[test]
fn echoed_values_are_clipped() {
    let d = dir("clip");
    let field = "9".repeat(3000) + "x";
    let targets = write(&d, "long.csv", &format!("x,y,phi_deg\n1,2,{field}\n"));
    let out = planar(&["ik", PAPER, "--targets", s(&targets)]);
    assert_input_error(&out, &["line 2", "column 3", "…"]);
    assert!(out.stderr.len() < 300, "{} bytes", out.stderr.len());
    // The issue's 20 MB field: refused by the line limit, named.
    let huge = "7".repeat(20_000_000);
    let targets = write(&d, "huge.csv", &format!("x,y,phi_deg\n1,2,{huge}x\n"));
    let out = planar(&["ik", PAPER, "--targets", s(&targets)]);
    assert_input_error(&out, &["huge.csv", "line 2", "4 KiB"]);
    assert!(out.stderr.len() < 300, "{} bytes", out.stderr.len());
    let q = format!("1,2,{field},4,5");
    let out = planar(&["fk", PAPER, "--q", &q]);
    assert_input_error(&out, &["--q", "value 3", "…"]);
    assert!(out.stderr.len() < 300, "{} bytes", out.stderr.len());
    let angles = write(&d, "angles.txt", &format!("0\n{field}\n"));
    let out = planar(&["workspace", PAPER, "--angles", s(&angles)]);
    assert_input_error(&out, &["line 2", "…"]);
    assert!(out.stderr.len() < 300, "{} bytes", out.stderr.len());
    let robot = write(
        &d,
        "type.toml",
        &format!(
            "name = \"t\"\n[[joints]]\ntype = \"{}\"\nlink = 1\nlimits_deg = [-1, 1]\n",
            "r".repeat(100_000)
        ),
    );
    let out = planar(&["check", s(&robot)]);
    assert_input_error(&out, &["joint 1", "…"]);
    assert!(out.stderr.len() < 300, "{} bytes", out.stderr.len());
}

#[test]
fn control_characters_in_names_give_valid_svg() {
    let d = dir("svg");
    let robot = write(
        &d,
        "nul.toml",
        "name = \"a\\u0000b\\u0007<&>\"\nlength_unit = \"c\\u001bm\"\n[[joints]]\ntype = \"revolute\"\nlink = 1\nlimits_deg = [-90, 90]\n",
    );
    let out = planar(&["check", s(&robot)]);
    assert_eq!(out.status.code(), Some(0), "the name is free text");
    let out = planar(&["render", s(&robot), "--svg", "-"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let svg = stdout(&out);
    let forbidden = |c: char| (c < ' ' && !matches!(c, '\t' | '\n' | '\r')) || c == '\u{fffe}';
    assert!(
        !svg.chars().any(forbidden),
        "forbidden characters in the SVG"
    );
    assert!(svg.contains("a\u{fffd}b\u{fffd}&lt;&amp;&gt;"), "{svg}");
}

/// A plan for the paper scene with these waypoints (JSON text).
fn plan_file(d: &Path, name: &str, waypoints: &str) -> PathBuf {
    write(
        d,
        name,
        &format!("{{\"status\":\"ok\",\"robot\":\"paper-5dof\",\"waypoints\":[{waypoints}]}}"),
    )
}

#[test]
fn render_plan_is_validated_fully() {
    let d = dir("plan");
    let good = plan_file(
        &d,
        "good.json",
        r#"{"t":0,"q":[0,0,0,0,0]},{"t":0.5,"q":[10,0,0,0,70.0000000001]},{"t":0.5,"q":[20,0,0,0,0]}"#,
    );
    let render = |plan: &Path| {
        planar(&[
            "render",
            "configs/scenes/paper.toml",
            "--plan",
            s(plan),
            "--svg",
            "-",
        ])
    };
    let out = render(&good);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let cases: &[(&str, &str, &[&str])] = &[
        (
            "decreasing.json",
            r#"{"t":0,"q":[0,0,0,0,0]},{"t":1,"q":[0,0,0,0,0]},{"t":0.5,"q":[0,0,0,0,0]}"#,
            &["`waypoints[2].t` (waypoint 3)", "non-decreasing"],
        ),
        (
            "string-t.json",
            r#"{"t":0,"q":[0,0,0,0,0]},{"t":"1","q":[0,0,0,0,0]}"#,
            &["`waypoints[1].t`"],
        ),
        (
            "missing-t.json",
            r#"{"q":[0,0,0,0,0]}"#,
            &["`waypoints[0].t`"],
        ),
        (
            "limits.json",
            r#"{"t":0,"q":[0,0,0,0,0]},{"t":1,"q":[0,0,95,0,0]}"#,
            &[
                "`waypoints[1].q` (waypoint 2)",
                "value 3",
                "95",
                "[-60, 60]",
            ],
        ),
        (
            "length.json",
            r#"{"t":0,"q":[0,0,0,0]}"#,
            &["`waypoints[0].q`", "4 values"],
        ),
        (
            "string-q.json",
            r#"{"t":0,"q":[0,0,"0",0,0]}"#,
            &["`waypoints[0].q`", "finite"],
        ),
    ];
    for (name, waypoints, needles) in cases {
        let plan = plan_file(&d, name, waypoints);
        let mut all = needles.to_vec();
        all.push(name);
        assert_input_error(&render(&plan), &all);
    }
}

/// The first row of `planar ik` for one pose target, as text.
fn ik_row(d: &Path, name: &str, x: f64, y: f64, phi: &str) -> String {
    let targets = write(d, name, &format!("x,y,phi_deg\n{x},{y},{phi}\n"));
    let out = planar(&["ik", PAPER, "--targets", s(&targets)]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    stdout(&out).lines().nth(1).unwrap().to_string()
}

#[test]
fn huge_degree_angles_are_reduced_modulo_360_first() {
    use planar_kinematics::Robot;
    let d = dir("modulo");
    // 1e16 = 27777777777777 * 360 + 280 exactly: the pose at phi = 280.
    let robot = Robot::load(root().join(PAPER)).unwrap();
    let q = robot
        .q_from_file_units(&[30.0, 40.0, -50.0, -60.0, -40.0])
        .unwrap();
    let end = robot.fk(&q);
    let (x, y) = (end.translation.x, end.translation.y);
    assert!((end.angle.to_degrees() - (-80.0)).abs() < 1e-9);
    let huge = ik_row(&d, "huge.csv", x, y, "1e16");
    let plain = ik_row(&d, "plain.csv", x, y, "280");
    assert!(plain.starts_with("ok,"), "{plain}");
    assert_eq!(huge, plain);
    // Workspace: --orientation-deg and --angles.
    let rays_of = |args: &[&str]| {
        let mut all = vec!["workspace", "configs/robots/planar-3r.toml"];
        all.extend_from_slice(args);
        let out = planar(&all);
        assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        v["rays"]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| r["intervals"].clone())
            .collect::<Vec<_>>()
    };
    assert_eq!(
        rays_of(&["--rays", "12", "--orientation-deg", "1e16"]),
        rays_of(&["--rays", "12", "--orientation-deg", "280"])
    );
    let huge = write(&d, "huge.txt", "1e16\n-1e16\n");
    let plain = write(&d, "plain.txt", "280\n-280\n");
    assert_eq!(
        rays_of(&["--angles", s(&huge)]),
        rays_of(&["--angles", s(&plain)])
    );
    // The echo stays as given.
    let out = planar(&[
        "workspace",
        PAPER,
        "--angles",
        s(&huge),
        "--orientation-deg",
        "1e16",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["orientation_deg"].as_f64(), Some(1e16));
    assert_eq!(v["rays"][1]["angle_deg"].as_f64(), Some(-1e16));
}

#[test]
fn workspace_streams_the_same_json_to_a_file_and_bounds_rays() {
    let d = dir("workspace");
    let file = d.join("ws.json");
    let out = planar(&["workspace", PAPER, "--rays", "360"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let again = planar(&["workspace", PAPER, "--rays", "360", "--out", s(&file)]);
    assert_eq!(again.status.code(), Some(0), "{}", stderr(&again));
    assert_eq!(std::fs::read(&file).unwrap(), out.stdout);
    // Key order and the area, summed as planar_workspace::area does.
    let text = stdout(&out);
    assert!(text.starts_with("{\"robot\":\"paper-5dof\",\"orientation_deg\":null,\"area\":"));
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let wedge = std::f64::consts::TAU / 360.0;
    let mut area: f64 = std::iter::empty::<f64>().sum();
    for ray in v["rays"].as_array().unwrap() {
        for i in ray["intervals"].as_array().unwrap() {
            let (r0, r1) = (i["r"][0].as_f64().unwrap(), i["r"][1].as_f64().unwrap());
            area += 0.5 * wedge * (r1 * r1 - r0 * r0);
        }
    }
    assert_eq!(v["area"].as_f64(), Some(area));
    let out = planar(&["workspace", PAPER, "--rays", "1000000000"]);
    assert_input_error(&out, &["--rays", "100000000"]);
}

/// Waits until `dir` holds a file, or panics after 20 s.
#[cfg(unix)]
fn wait_for_a_file(dir: &Path) {
    let start = Instant::now();
    while listing(dir).is_empty() {
        assert!(
            start.elapsed() < Duration::from_secs(20),
            "no file appeared"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

#[cfg(unix)]
fn kill(pid: u32, signal: &str) {
    let status = Command::new("kill")
        .args([format!("-{signal}"), pid.to_string()])
        .status()
        .unwrap();
    assert!(status.success());
}

#[cfg(unix)]
#[test]
fn signals_remove_the_spool_of_piped_targets() {
    use std::io::Write;
    use std::os::unix::process::ExitStatusExt;
    for (signal, number) in [("INT", 2), ("TERM", 15)] {
        let tmp = dir(&format!("spool-{signal}"));
        let mut child = Command::new(env!("CARGO_BIN_EXE_planar"))
            .args([
                "ik",
                "configs/robots/paper-5dof.toml",
                "--targets",
                "/dev/stdin",
            ])
            .current_dir(root())
            .env("TMPDIR", &tmp)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // Some targets, and the pipe stays open.
        let mut stdin = child.stdin.take().unwrap();
        stdin.write_all(TARGETS.as_bytes()).unwrap();
        stdin.flush().unwrap();
        wait_for_a_file(&tmp);
        kill(child.id(), signal);
        let out: Output = child.wait_with_output().unwrap();
        drop(stdin);
        assert_eq!(out.status.signal(), Some(number), "{}", stderr(&out));
        assert_eq!(listing(&tmp), Vec::<String>::new(), "SIG{signal}");
    }
}

#[cfg(unix)]
#[test]
fn signals_remove_the_temporary_output() {
    use std::os::unix::process::ExitStatusExt;
    let d = dir("out-signal");
    let target = d.join("ws.json");
    let mut child = Command::new(env!("CARGO_BIN_EXE_planar"))
        .args([
            "workspace",
            "configs/robots/snake-12.toml",
            "--rays",
            "10000000",
            "--out",
            s(&target),
        ])
        .current_dir(root())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    wait_for_a_file(&d);
    std::thread::sleep(Duration::from_millis(200));
    kill(child.id(), "TERM");
    let status = child.wait().unwrap();
    assert_eq!(status.signal(), Some(15));
    assert_eq!(listing(&d), Vec::<String>::new());
}

#[cfg(unix)]
#[test]
fn a_killed_ik_leaves_the_old_output_whole() {
    use std::os::unix::process::ExitStatusExt;
    let d = dir("ik-killed");
    let out_file = write(&d, "out.csv", "old\n");
    let mut targets = String::from("x,y,phi_deg\n");
    for i in 0..20_000 {
        targets.push_str(&format!("{},{},{}\n", 40 + i % 50, 30 + i % 37, i % 60));
    }
    let targets = write(&d, "targets.csv", &targets);
    let mut child = Command::new(env!("CARGO_BIN_EXE_planar"))
        .args(["ik", PAPER, "--targets", s(&targets), "--out", s(&out_file)])
        .current_dir(root())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Solving has begun: the temporary output exists (or, as before, the
    // output was truncated in place).
    let start = Instant::now();
    while listing(&d).len() < 3 && std::fs::metadata(&out_file).unwrap().len() == 4 {
        assert!(
            start.elapsed() < Duration::from_secs(20),
            "ik never started writing"
        );
        std::thread::sleep(Duration::from_millis(10));
    }
    kill(child.id(), "TERM");
    let status = child.wait().unwrap();
    assert_eq!(status.signal(), Some(15));
    assert_eq!(std::fs::read_to_string(&out_file).unwrap(), "old\n");
    assert_eq!(listing(&d), ["out.csv", "targets.csv"]);
}

/// Issue 24, item 5: one ray of a long full-rotation chain took some 8 MB
/// per joint (7.9 GB for 1000 joints): the boundary enumeration ran on
/// after giving up, keeping a joint vector per family, the
/// constant-orientation reduction kept one per tail, the IK's span proofs
/// one per cell. Under a 400 MB address-space limit a 300-joint chain
/// aborted; now it needs a few MB, with or without a fixed orientation.
#[cfg(target_os = "linux")]
#[test]
fn a_long_chain_takes_bounded_memory() {
    let d = dir("long-chain");
    let mut text = String::from("name = \"chain-300\"\n");
    for _ in 0..300 {
        text.push_str(
            "[[joints]]\ntype = \"revolute\"\nlink = 1.0\nlimits_deg = [-180.0, 180.0]\n",
        );
    }
    let robot = write(&d, "chain.toml", &text);
    let bin = env!("CARGO_BIN_EXE_planar");
    // Along the ray at 0 the stretched arm reaches 300; with the end at
    // 30 degrees, the last link points there and the other 299 reach the
    // rest.
    let at_30 = 30f64.to_radians().cos() + (299.0f64 * 299.0 - 0.25).sqrt();
    for (extra, reach) in [("", 300.0), ("--orientation-deg 30", at_30)] {
        let out = Command::new("sh")
            .arg("-c")
            .arg(format!(
                "ulimit -v 400000 && exec \"$0\" workspace {} --rays 1 {extra}",
                s(&robot)
            ))
            .arg(bin)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(0), "{extra}: {}", stderr(&out));
        let json: serde_json::Value = serde_json::from_str(&stdout(&out)).unwrap();
        let r = &json["rays"][0]["intervals"][0]["r"];
        assert_eq!(r[0].as_f64(), Some(0.0), "{extra}: {r}");
        assert!(
            (r[1].as_f64().unwrap() - reach).abs() < 1e-6,
            "{extra}: {r}"
        );
    }
}

/// A scene whose goal point lies in a pocket walled in by four obstacles:
/// every configuration meeting it collides, and `plan` searches until its
/// budget runs out.
#[cfg(unix)]
fn walled_in_goal(d: &Path) -> PathBuf {
    let robot = root().join(PAPER);
    let wall = |x0: f64, y0: f64, x1: f64, y1: f64| {
        format!(
            "[[obstacles]]\npolygon = [[{x0}, {y0}], [{x1}, {y0}], [{x1}, {y1}], [{x0}, {y1}]]\n"
        )
    };
    let text = format!(
        "robot = \"{}\"\nsafety_distance = 1.0\n{}{}{}{}[start]\nq = [0.0, 0.0, 0.0, 0.0, 0.0]\n[goal]\nposition = [80.0, 40.0]\n",
        robot.display(),
        wall(70.0, 30.0, 72.0, 50.0),
        wall(88.0, 30.0, 90.0, 50.0),
        wall(70.0, 30.0, 90.0, 32.0),
        wall(70.0, 48.0, 90.0, 50.0),
    );
    write(d, "walled-in.toml", &text)
}

/// Spawns `planar ARGS` through `sh` with the signals of `trap` ignored
/// (as a script's background job inherits SIGINT), standard output to
/// `out`, and waits until planar catches SIGINT (Linux: `SigCgt` in
/// /proc/PID/status; elsewhere a pause).
#[cfg(unix)]
fn spawn_with_ignored(trap: &str, args: &[&str], out: &Path) -> std::process::Child {
    let mut command = format!("trap '' {trap}; exec '{}'", env!("CARGO_BIN_EXE_planar"));
    for a in args {
        command.push_str(&format!(" '{a}'"));
    }
    command.push_str(&format!(" > '{}'", s(out)));
    let child = Command::new("sh")
        .args(["-c", &command])
        .current_dir(root())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    loop {
        assert!(
            start.elapsed() < Duration::from_secs(20),
            "planar never caught SIGINT"
        );
        if cfg!(target_os = "linux") {
            let status =
                std::fs::read_to_string(format!("/proc/{}/status", child.id())).unwrap_or_default();
            let caught = status
                .lines()
                .find_map(|l| l.strip_prefix("SigCgt:"))
                .and_then(|m| u64::from_str_radix(m.trim(), 16).ok())
                .is_some_and(|m| m & 0b10 != 0);
            // `sh` has exec'd planar once the name is planar's.
            if caught && status.lines().next().is_some_and(|l| l.contains("planar")) {
                break;
            }
        } else if start.elapsed() > Duration::from_millis(500) {
            break;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    child
}

/// Issue 24 item 7: with SIGINT inherited ignored, `plan` ran to its
/// timeout and wrote its answer, while `ik` and `workspace` (with a
/// temporary file) stopped at once. Every command now ends at once, by
/// SIGINT, writing nothing more.
#[cfg(unix)]
#[test]
fn sigint_inherited_ignored_still_stops_every_command_at_once() {
    use std::os::unix::process::ExitStatusExt;
    let d = dir("ignored-int");
    let scene = walled_in_goal(&d);
    let mut targets = String::from("x,y,phi_deg\n");
    for i in 0..200_000 {
        targets.push_str(&format!("{},{},{}\n", 40 + i % 50, 30 + i % 37, i % 60));
    }
    let targets = write(&d, "targets.csv", &targets);
    let commands: [Vec<&str>; 3] = [
        vec!["plan", s(&scene), "--timeout-ms", "60000"],
        vec![
            "ik",
            "configs/robots/snake-12.toml",
            "--targets",
            s(&targets),
        ],
        vec![
            "workspace",
            "configs/robots/snake-12.toml",
            "--rays",
            "10000000",
        ],
    ];
    for args in commands {
        let out = d.join(format!("{}.out", args[0]));
        let mut child = spawn_with_ignored("INT", &args, &out);
        let sent = Instant::now();
        kill(child.id(), "INT");
        let status = child.wait().unwrap();
        assert_eq!(status.signal(), Some(2), "{args:?}: {status:?}");
        assert!(
            sent.elapsed() < Duration::from_secs(5),
            "{args:?} took {:?} to stop",
            sent.elapsed()
        );
        if args[0] == "plan" {
            assert_eq!(std::fs::read_to_string(&out).unwrap(), "", "plan wrote");
        }
    }
    assert!(
        listing(&d).iter().all(|n| !n.ends_with(".tmp")),
        "{:?}",
        listing(&d)
    );
}

/// `nohup` ignores SIGHUP for its command: planar keeps it ignored (and
/// still ends on SIGTERM).
#[cfg(target_os = "linux")]
#[test]
fn sighup_inherited_ignored_stays_ignored() {
    use std::os::unix::process::ExitStatusExt;
    let d = dir("ignored-hup");
    let scene = walled_in_goal(&d);
    let out = d.join("plan.out");
    let mut child = spawn_with_ignored("HUP", &["plan", s(&scene), "--timeout-ms", "60000"], &out);
    kill(child.id(), "HUP");
    std::thread::sleep(Duration::from_millis(300));
    assert!(child.try_wait().unwrap().is_none(), "SIGHUP ended it");
    kill(child.id(), "TERM");
    assert_eq!(child.wait().unwrap().signal(), Some(15));
}
