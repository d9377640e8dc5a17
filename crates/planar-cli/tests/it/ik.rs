//! `planar ik`: answers re-checked by FK, exit codes and error lines.

use std::process::Command;

use crate::support::{assert_input_error, planar, root, stderr, stdout, temp};

use planar_geometry::wrap_angle;
use planar_kinematics::Robot;

/// Targets made by FK of seeded joint vectors, as CSV text.
fn targets(robot: &Robot, pose: bool, count: usize) -> String {
    let mut text = String::from(if pose { "x,y,phi_deg\n" } else { "x,y\n" });
    for q in robot.sample_seeded(5, count) {
        let end = robot.fk(&q);
        if pose {
            text.push_str(&format!(
                "{},{},{}\n",
                end.translation.x,
                end.translation.y,
                wrap_angle(end.angle).to_degrees()
            ));
        } else {
            text.push_str(&format!("{},{}\n", end.translation.x, end.translation.y));
        }
    }
    text
}

/// Parses the output and checks every `ok` row with FK and the limits as
/// written in the file; returns the statuses.
fn check_output(robot: &Robot, input: &str, output: &str, pose: bool) -> Vec<String> {
    let mut lines = output.lines();
    let header = lines.next().unwrap();
    let expected: Vec<String> = std::iter::once("status".to_string())
        .chain((1..=robot.dof()).map(|i| format!("q{i}")))
        .collect();
    assert_eq!(header, expected.join(","));
    let mut statuses = Vec::new();
    for (row, target) in lines.zip(input.lines().skip(1)) {
        let fields: Vec<&str> = row.split(',').collect();
        assert_eq!(fields.len(), robot.dof() + 1, "{row}");
        let t: Vec<f64> = target.split(',').map(|v| v.parse().unwrap()).collect();
        statuses.push(fields[0].to_string());
        if fields[0] != "ok" {
            assert!(fields[1..].iter().all(|f| f.is_empty()), "{row}");
            continue;
        }
        let q_file: Vec<f64> = fields[1..].iter().map(|v| v.parse().unwrap()).collect();
        for (j, v) in robot.joints().iter().zip(&q_file) {
            let [lo, hi] = j.file_limits();
            assert!(*v >= lo && *v <= hi, "{v} outside [{lo}, {hi}]");
        }
        let q = robot.q_from_file_units(&q_file).unwrap();
        let end = robot.fk(&q);
        let err = ((end.translation.x - t[0]).powi(2) + (end.translation.y - t[1]).powi(2)).sqrt();
        assert!(err <= 1e-6, "position error {err} for {row}");
        if pose {
            let e = wrap_angle(end.angle - t[2].to_radians()).abs().to_degrees();
            assert!(e <= 1e-6, "orientation error {e} deg for {row}");
        }
    }
    statuses
}

#[test]
fn batch_answers_check_with_fk_for_every_robot() {
    for entry in std::fs::read_dir(root().join("configs/robots")).unwrap() {
        let path = entry.unwrap().path();
        let robot = Robot::load(&path).unwrap();
        for pose in [true, false] {
            let input = targets(&robot, pose, 200);
            let file = temp(&format!("{}-{pose}.csv", robot.name()), &input);
            let mut args = vec![
                "ik",
                path.to_str().unwrap(),
                "--targets",
                file.to_str().unwrap(),
            ];
            if !pose {
                args.push("--position-only");
            }
            let out = planar(&args);
            assert_eq!(
                out.status.code(),
                Some(0),
                "{}",
                String::from_utf8_lossy(&out.stderr)
            );
            let statuses = check_output(
                &robot,
                &input,
                &String::from_utf8(out.stdout).unwrap(),
                pose,
            );
            assert_eq!(statuses.len(), 200);
            assert!(
                statuses.iter().all(|s| s == "ok"),
                "{}: {statuses:?}",
                robot.name()
            );
        }
    }
}

#[test]
fn unreachable_rows_and_out_file() {
    let input = "x,y,phi_deg\n81.2017,88.6496,-30\n500,0,0\n";
    let file = temp("mixed.csv", input);
    let out_file = temp("out.csv", "");
    let out = planar(&[
        "ik",
        "configs/robots/paper-5dof.toml",
        "--targets",
        file.to_str().unwrap(),
        "--out",
        out_file.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0));
    assert!(out.stdout.is_empty());
    let robot = Robot::load(root().join("configs/robots/paper-5dof.toml")).unwrap();
    let text = std::fs::read_to_string(&out_file).unwrap();
    let statuses = check_output(&robot, input, &text, true);
    assert_eq!(statuses, vec!["ok", "unreachable"]);
    assert!(text.ends_with("unreachable,,,,,\n"));
}

#[test]
fn seeded_and_continuous_modes() {
    let robot = Robot::load(root().join("configs/robots/redundant-7r.toml")).unwrap();
    let input = targets(&robot, true, 20);
    let file = temp("seeded.csv", &input);
    for extra in [&["--seed-q", "0,0,0,0,0,0,0"][..], &["--continuous"][..]] {
        let mut args = vec![
            "ik",
            "configs/robots/redundant-7r.toml",
            "--targets",
            file.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        let out = planar(&args);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let statuses = check_output(
            &robot,
            &input,
            &String::from_utf8(out.stdout).unwrap(),
            true,
        );
        assert!(statuses.iter().all(|s| s == "ok"));
    }
}

#[test]
fn malformed_rows_name_line_and_column() {
    let cases: &[(&str, &str, &[&str])] = &[
        (
            "x,y,phi_deg\n1,2,3\n4,abc,6\n",
            "bad-number.csv",
            &["line 3", "column 2", "abc"],
        ),
        (
            "x,y,phi_deg\n1,2,3\n4,5\n",
            "short-row.csv",
            &["line 3", "expected 3 fields"],
        ),
        ("x,y,phi_deg\n1,2,nan\n", "nan.csv", &["line 2", "column 3"]),
        ("x,y\n1,2\n", "wrong-header.csv", &["line 1", "x,y,phi_deg"]),
    ];
    for (text, name, needles) in cases {
        let file = temp(name, text);
        let out = planar(&[
            "ik",
            "configs/robots/paper-5dof.toml",
            "--targets",
            file.to_str().unwrap(),
        ]);
        let mut all = needles.to_vec();
        all.push(name);
        assert_input_error(&out, &all);
    }
    let file = temp("pose-header.csv", "x,y,phi_deg\n1,2,3\n");
    let out = planar(&[
        "ik",
        "configs/robots/paper-5dof.toml",
        "--targets",
        file.to_str().unwrap(),
        "--position-only",
    ]);
    assert_input_error(&out, &["line 1", "`x,y`"]);
    let out = planar(&[
        "ik",
        "configs/robots/paper-5dof.toml",
        "--targets",
        "no/such.csv",
    ]);
    assert_input_error(&out, &["no/such.csv"]);
    let out = planar(&[
        "ik",
        "configs/robots/paper-5dof.toml",
        "--targets",
        file.to_str().unwrap(),
        "--seed-q",
        "1,2",
    ]);
    assert_input_error(&out, &["--seed-q"]);
}

/// Issue 24 item 7: a `--seed-q` value outside its limits was reported as
/// "value 4 is outside" (the joint, not the value); the warning names the
/// joint from 1, the value as given and the limits, and what the seed
/// becomes.
#[test]
fn a_seed_outside_the_limits_names_joint_value_and_limits() {
    let file = temp("seed-outside.csv", "x,y,phi_deg\n81.2017,88.6496,-30\n");
    let out = planar(&[
        "ik",
        "configs/robots/paper-5dof.toml",
        "--targets",
        file.to_str().unwrap(),
        "--seed-q",
        "0,0,0,500,0",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert_eq!(
        stderr(&out),
        "warning: --seed-q: q4 = 500 is outside its limits [-100, 100]; it is clamped to 100\n"
    );
    assert!(stdout(&out).lines().nth(1).unwrap().starts_with("ok,"));
}

#[test]
fn line_numbers_count_blank_lines_and_crlf() {
    let file = temp("blank-lines.csv", "x,y,phi_deg\n1,2,3\n\n\n4,b,6\n");
    let out = planar(&[
        "ik",
        "configs/robots/paper-5dof.toml",
        "--targets",
        file.to_str().unwrap(),
    ]);
    assert_input_error(&out, &["line 5", "column 2"]);
    let file = temp("crlf.csv", "x,y,phi_deg\r\n1,2,3\r\n4,b,6\r\n");
    let out = planar(&[
        "ik",
        "configs/robots/paper-5dof.toml",
        "--targets",
        file.to_str().unwrap(),
    ]);
    assert_input_error(&out, &["line 3", "column 2"]);
}

#[test]
fn targets_from_a_pipe() {
    use std::io::Write;
    let mut child = Command::new(env!("CARGO_BIN_EXE_planar"))
        .args([
            "ik",
            "configs/robots/paper-5dof.toml",
            "--targets",
            "/dev/stdin",
        ])
        .current_dir(root())
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(b"x,y,phi_deg\n81.2017,88.6496,-30\n500,0,0\n")
        .unwrap();
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8(out.stdout).unwrap();
    let rows: Vec<&str> = text.lines().collect();
    assert_eq!(rows.len(), 3, "{text}");
    assert!(rows[1].starts_with("ok,"));
    assert!(rows[2].starts_with("unreachable,"));
}

/// A malformed last row of a long file is exit 2 naming its line and
/// column, with nothing written, whatever the thread count (the validation
/// runs beside the solving); a valid file gives the same bytes on one
/// thread and on several.
#[test]
fn threads_change_neither_the_output_nor_the_errors() {
    let robot = Robot::load(root().join("configs/robots/paper-5dof.toml")).unwrap();
    // More rows than one chunk of the solver (8192), all reachable.
    let good = targets(&robot, true, 9_000);
    let bad = format!("{good}1.0,2.0,oops\n");
    let good = temp("threads-good.csv", &good);
    let bad = temp("threads-bad.csv", &bad);
    let run = |targets: &std::path::Path, threads: &str| {
        Command::new(env!("CARGO_BIN_EXE_planar"))
            .args(["ik", "configs/robots/paper-5dof.toml", "--targets"])
            .arg(targets)
            .env("RAYON_NUM_THREADS", threads)
            .current_dir(root())
            .output()
            .unwrap()
    };
    let one = run(&good, "1");
    let two = run(&good, "2");
    assert_eq!(one.status.code(), Some(0));
    assert_eq!(one.stdout, two.stdout);
    assert_eq!(crate::support::stdout(&one).lines().count(), 9_001);
    for threads in ["1", "2", "4"] {
        let out = run(&bad, threads);
        assert_input_error(&out, &["line 9002", "column 3", "oops"]);
        assert!(out.stdout.is_empty(), "nothing written before the error");
    }
}

/// Issue 21 item 3: `--seed-q` returns the solution nearest the seed. On
/// planar-3r a pose target has at most two solutions (the elbows of the
/// first two joints, the third taking up phi), found here in closed form;
/// every `ok` row is the nearer one (Euclidean in radians). The solver's
/// default seeded mode picked the elbow nearest in joints 1-2 alone and
/// missed it on about one target in six.
#[test]
fn seed_q_answers_are_the_nearest_elbow() {
    let robot = Robot::load(root().join("configs/robots/planar-3r.toml")).unwrap();
    let input = targets(&robot, true, 200);
    let file = temp("nearest.csv", &input);
    let mut two = 0;
    for seed_deg in [
        [60.0, -100.0, 80.0],
        [-150.0, 140.0, -110.0],
        [10.0, 120.0, -115.0],
    ] {
        let seed: Vec<f64> = seed_deg.iter().map(|d: &f64| d.to_radians()).collect();
        let seed_text = format!("{},{},{}", seed_deg[0], seed_deg[1], seed_deg[2]);
        let out = planar(&[
            "ik",
            "configs/robots/planar-3r.toml",
            "--targets",
            file.to_str().unwrap(),
            "--seed-q",
            &seed_text,
        ]);
        assert_eq!(out.status.code(), Some(0));
        let text = String::from_utf8(out.stdout).unwrap();
        assert!(
            check_output(&robot, &input, &text, true)
                .iter()
                .all(|s| s == "ok")
        );
        let dist = |a: &[f64]| -> f64 {
            a.iter()
                .zip(&seed)
                .map(|(x, y)| (x - y).powi(2))
                .sum::<f64>()
                .sqrt()
        };
        let (l1, l2, l3) = (40.0, 30.0, 15.0);
        for (row, target) in text.lines().skip(1).zip(input.lines().skip(1)) {
            let t: Vec<f64> = target.split(',').map(|v| v.parse().unwrap()).collect();
            let phi = t[2].to_radians();
            let (wx, wy) = (t[0] - l3 * phi.cos(), t[1] - l3 * phi.sin());
            let c2 = ((wx * wx + wy * wy - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)).clamp(-1.0, 1.0);
            let branches: Vec<Vec<f64>> = [1.0, -1.0]
                .iter()
                .map(|s: &f64| {
                    let t2 = s * c2.acos();
                    let t1 = wy.atan2(wx) - (l2 * t2.sin()).atan2(l1 + l2 * t2.cos());
                    vec![wrap_angle(t1), t2, wrap_angle(phi - t1 - t2)]
                })
                .filter(|q| {
                    q.iter()
                        .zip(robot.joints())
                        .all(|(v, j)| j.within_limits(*v, 1e-9))
                })
                .collect();
            if branches.len() < 2 {
                continue;
            }
            two += 1;
            let got: Vec<f64> = row
                .split(',')
                .skip(1)
                .map(|v| v.parse::<f64>().unwrap().to_radians())
                .collect();
            let best = branches
                .iter()
                .map(|b| dist(b))
                .fold(f64::INFINITY, f64::min);
            assert!(
                dist(&got) <= best + 1e-8,
                "seed {seed_text}, {target}: {row}, nearest {best}"
            );
        }
    }
    assert!(two > 240, "{two}");
}
