//! `planar plan SCENE`: the JSON of `docs/formats.md`, exit codes 0, 2 and 3,
//! determinism, and an independent re-check of the plan read back from the
//! output (FK, limits, dense collision sampling, finite differences).

use planar_collision::{Goal, Scene};

use crate::support::{assert_input_error, planar, root, stderr, stdout, temp};
use planar_kinematics::Target;

fn json(out: &std::process::Output) -> serde_json::Value {
    serde_json::from_str(&stdout(out)).unwrap()
}

/// Re-checks a plan given as JSON against the scene file, in file units.
fn recheck(scene_path: &str, plan: &serde_json::Value) {
    let scene = Scene::load(root().join(scene_path)).unwrap();
    let robot = scene.robot();
    let waypoints = plan["waypoints"].as_array().unwrap();
    let read = |w: &serde_json::Value| -> (f64, Vec<f64>) {
        let q: Vec<f64> = w["q"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        (
            w["t"].as_f64().unwrap(),
            robot.q_from_file_units(&q).unwrap(),
        )
    };
    let points: Vec<(f64, Vec<f64>)> = waypoints.iter().map(read).collect();
    assert_eq!(points[0].0, 0.0);
    assert_eq!(points[0].1.as_slice(), scene.start());
    let end = robot.fk(&points[points.len() - 1].1);
    match scene.goal() {
        Goal::Target(Target::Pose { position, phi }) => {
            assert!(end.translation.distance(*position) <= 1e-6);
            assert!(
                planar_geometry::wrap_angle(end.angle - phi)
                    .abs()
                    .to_degrees()
                    <= 1e-6
            );
        }
        Goal::Target(Target::Position(p)) => assert!(end.translation.distance(*p) <= 1e-6),
        Goal::Q(q) => {
            // Exactly, modulo 360 on continuous joints.
            let last = &points[points.len() - 1].1;
            for ((a, b), joint) in last.iter().zip(q).zip(robot.joints()) {
                if joint.is_continuous() {
                    assert!(
                        planar_geometry::wrap_angle(a - b).abs() <= 1e-12,
                        "{a} for {b}"
                    );
                } else {
                    assert_eq!(a, b);
                }
            }
        }
    }
    let k = scene.safety_distance();
    for pair in points.windows(2) {
        assert!(pair[1].0 >= pair[0].0);
        for s in 0..=20 {
            let u = f64::from(s) / 20.0;
            let q: Vec<f64> = pair[0]
                .1
                .iter()
                .zip(&pair[1].1)
                .map(|(a, b)| a + u * (b - a))
                .collect();
            assert!(robot.within_limits(&q, 1e-12));
            for row in scene.checker().distance_table(&q) {
                assert!(row.iter().all(|&d| d >= k - 1e-9));
            }
        }
        let dt = pair[1].0 - pair[0].0;
        if dt > 0.0 {
            for (i, joint) in robot.joints().iter().enumerate() {
                let v = (pair[1].1[i] - pair[0].1[i]).abs() / dt;
                let limit = joint.max_velocity().unwrap_or(1.0);
                assert!(v <= limit * (1.0 + 1e-9), "joint {i}: {v} > {limit}");
            }
        }
    }
}

#[test]
fn plan_the_fig9_scene() {
    let out = planar(&["plan", "configs/scenes/paper.toml"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let plan = json(&out);
    assert_eq!(plan["status"], "ok");
    assert_eq!(plan["robot"], "paper-5dof");
    recheck("configs/scenes/paper.toml", &plan);
}

#[test]
fn plan_the_u_trap_with_a_seed_is_deterministic() {
    let a = planar(&["plan", "configs/scenes/u-trap.toml", "--seed", "3"]);
    let b = planar(&["plan", "configs/scenes/u-trap.toml", "--seed", "3"]);
    assert_eq!(a.status.code(), Some(0), "{}", stderr(&a));
    assert_eq!(a.stdout, b.stdout, "byte-identical");
    recheck("configs/scenes/u-trap.toml", &json(&a));
}

#[test]
fn plan_every_method_on_the_fig9_scene() {
    for method in ["full", "paper", "rrt", "astar"] {
        // A generous deadline: the plan is bounded by counts of work, and a
        // loaded machine must not turn it into a timeout.
        let out = planar(&[
            "plan",
            "configs/scenes/paper.toml",
            "--method",
            method,
            "--timeout-ms",
            "120000",
        ]);
        assert_eq!(out.status.code(), Some(0), "{method}: {}", stderr(&out));
        recheck("configs/scenes/paper.toml", &json(&out));
    }
}

#[test]
fn goal_in_zone_is_no_path_exit_3() {
    let started = std::time::Instant::now();
    let out = planar(&["plan", "configs/scenes/goal-in-zone.toml"]);
    assert_eq!(out.status.code(), Some(3));
    let answer = json(&out);
    assert_eq!(answer["status"], "no_path");
    assert!(
        answer["reason"]
            .as_str()
            .unwrap()
            .contains("safety zone of obstacle 1"),
        "{answer}"
    );
    assert!(started.elapsed().as_secs_f64() < 2.0);
}

fn scene_with_goal(name: &str, goal: &str) -> String {
    let robot = root().join("configs/robots/paper-5dof.toml");
    let text = format!(
        "robot = \"{}\"\nsafety_distance = 2.0\n[[obstacles]]\npolygon = [[60.0, 20.0], [80.0, 20.0], [80.0, 40.0], [60.0, 40.0]]\n[start]\nq = [0.0, 0.0, 0.0, 0.0, 0.0]\n[goal]\n{goal}\n",
        robot.display()
    );
    temp(name, &text).display().to_string()
}

/// `check` and `plan` agree on a goal point at the edge of a safety zone
/// (within 1e-9 of the reach: left to the search by both) and on one
/// clearly inside it (both say so). `check` used `d < k`, the planner
/// `d < k - eps`, so a point 1e-10 inside the edge got a note from one and
/// a search from the other.
#[test]
fn check_and_plan_agree_at_the_zone_edge() {
    for (name, y, inside) in [
        ("edge.toml", "41.9999999999", false),
        ("inside.toml", "41.9", true),
    ] {
        let path = scene_with_goal(name, &format!("position = [70.0, {y}]"));
        let check = planar(&["check", &path]);
        assert_eq!(check.status.code(), Some(0), "{}", stderr(&check));
        let noted = stdout(&check).contains("inside the safety zone of obstacle 1");
        assert_eq!(noted, inside, "{y}: {}", stdout(&check));
        let plan = planar(&["plan", &path, "--timeout-ms", "300"]);
        let answer = json(&plan);
        let refused = answer["reason"]
            .as_str()
            .is_some_and(|r| r.contains("safety zone of obstacle 1"));
        assert_eq!(refused, inside, "{y}: {answer}");
    }
}

#[test]
fn unreachable_goal_is_no_path_quickly() {
    let path = scene_with_goal("far.toml", "position = [200.0, 0.0]");
    let started = std::time::Instant::now();
    let out = planar(&["plan", &path]);
    assert_eq!(out.status.code(), Some(3));
    let answer = json(&out);
    assert!(
        answer["reason"]
            .as_str()
            .unwrap()
            .contains("out of the robot's reach")
    );
    assert!(started.elapsed().as_secs_f64() < 2.0);
}

#[test]
fn goal_q_outside_limits_or_in_collision_is_no_path() {
    let path = scene_with_goal("q-limits.toml", "q = [0.0, 95.0, 0.0, 0.0, 0.0]");
    let out = planar(&["plan", &path]);
    assert_eq!(out.status.code(), Some(3));
    assert!(json(&out)["reason"].as_str().unwrap().contains("q2 = 95"));
    let path = scene_with_goal("q-hit.toml", "q = [30.0, 0.0, 0.0, 0.0, 0.0]");
    let out = planar(&["plan", &path]);
    assert_eq!(out.status.code(), Some(3));
    assert!(
        json(&out)["reason"]
            .as_str()
            .unwrap()
            .contains("not collision-free")
    );
}

#[test]
fn goal_q_is_met_exactly() {
    let path = scene_with_goal("q-goal.toml", "q = [-30.0, 20.0, 10.0, 0.0, 5.0]");
    let out = planar(&["plan", &path, "--seed", "2"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let plan = json(&out);
    let last = plan["waypoints"]
        .as_array()
        .unwrap()
        .last()
        .unwrap()
        .clone();
    assert_eq!(last["q"], serde_json::json!([-30.0, 20.0, 10.0, 0.0, 5.0]));
}

#[test]
fn timeout_is_no_path_with_the_budget_in_the_reason() {
    // The trap takes the full planner about 0.1 s: 1 ms is not enough.
    let out = planar(&["plan", "configs/scenes/u-trap.toml", "--timeout-ms", "1"]);
    assert_eq!(out.status.code(), Some(3));
    let reason = json(&out)["reason"].as_str().unwrap().to_string();
    assert!(reason.contains("1 ms"), "{reason}");
    // The command line, not the library, says what to try next.
    assert!(
        reason.ends_with("; try a larger --timeout-ms or another --seed"),
        "{reason}"
    );
}

#[test]
fn bad_input_is_exit_2() {
    let out = planar(&["plan", "configs/scenes/missing.toml"]);
    assert_input_error(&out, &["missing.toml"]);
    let out = planar(&["plan", "configs/scenes/paper.toml", "--seed", "x"]);
    assert_eq!(out.status.code(), Some(2));
    let out = planar(&["plan", "configs/scenes/paper.toml", "--method", "dijkstra"]);
    assert_eq!(out.status.code(), Some(2));
    let bad = scene_with_goal("bad-start.toml", "position = [50.0, 50.0]");
    std::fs::write(
        &bad,
        std::fs::read_to_string(&bad).unwrap().replace(
            "q = [0.0, 0.0, 0.0, 0.0, 0.0]",
            "q = [0.0, 95.0, 0.0, 0.0, 0.0]",
        ),
    )
    .unwrap();
    let out = planar(&["plan", &bad]);
    assert_input_error(&out, &["bad-start.toml", "start.q"]);
}

#[test]
fn plan_writes_to_out() {
    let dir = std::env::temp_dir().join(format!("planar-cli-plan-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("plan.json");
    let out = planar(&[
        "plan",
        "configs/scenes/paper.toml",
        "--out",
        file.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0));
    assert!(out.stdout.is_empty());
    let text = std::fs::read_to_string(&file).unwrap();
    assert!(text.starts_with(
        "{\"status\":\"ok\",\"robot\":\"paper-5dof\",\"waypoints\":[{\"t\":0.0,\"q\":[0.0,0.0,0.0,0.0,0.0],\"qd\":[0.0,0.0,0.0,0.0,0.0]}"
    ));
}

#[test]
fn render_draws_a_plan_and_refuses_bad_ones() {
    let dir = std::env::temp_dir().join(format!("planar-cli-render-plan-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let plan = dir.join("plan.json");
    let out = planar(&[
        "plan",
        "configs/scenes/paper.toml",
        "--out",
        plan.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0));
    let out = planar(&[
        "render",
        "configs/scenes/paper.toml",
        "--plan",
        plan.to_str().unwrap(),
        "--svg",
        "-",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let svg = stdout(&out);
    assert!(svg.contains(r#"<g id="plan""#) && svg.contains("plan-trace"));
    assert!(svg.find(r#"<g id="plan""#) < svg.find(r#"<g id="arm""#));
    // A no_path answer, broken JSON, a wrong q length: exit 2 naming the
    // file and the field.
    for (name, text, needle) in [
        (
            "nopath.json",
            r#"{"status":"no_path","reason":"x"}"#,
            "`status` is `no_path`",
        ),
        ("broken.json", "{", "not a plan"),
        (
            "short.json",
            r#"{"status":"ok","robot":"paper-5dof","waypoints":[{"t":0,"q":[1,2]}]}"#,
            "`waypoints[0].q`",
        ),
    ] {
        let path = temp(name, text);
        let svg = dir.join(format!("{name}.svg"));
        let out = planar(&[
            "render",
            "configs/scenes/paper.toml",
            "--plan",
            path.to_str().unwrap(),
            "--svg",
            svg.to_str().unwrap(),
        ]);
        assert_input_error(&out, &[name, needle]);
        assert!(!svg.exists());
    }
}

/// Plans `scene` (a file), expects exit 0, and renders the plan: `render
/// --plan` accepts every plan `plan` writes.
fn plan_and_render(scene: &str, name: &str) -> serde_json::Value {
    let file = temp(name, "");
    let out = planar(&["plan", scene, "--out", file.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let plan: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
    let out = planar(&[
        "render",
        scene,
        "--plan",
        file.to_str().unwrap(),
        "--svg",
        "-",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(stdout(&out).contains("plan-trace"));
    plan
}

#[test]
fn a_goal_a_hair_from_the_start_is_planned_from_the_start_and_rendered() {
    // Issue 24, item 1: a goal 1e-300 degrees away printed `"waypoints":
    // []`, which `render --plan` refused; 1e-12 degrees away, two waypoints
    // at t = 0, the first of them not the start.
    for (i, hair) in ["1e-300", "1e-12", "2e-9"].into_iter().enumerate() {
        let path = scene_with_goal(
            &format!("hair-{i}.toml"),
            &format!("q = [0.0, 0.0, 0.0, 0.0, {hair}]"),
        );
        let plan = plan_and_render(&path, &format!("hair-{i}.json"));
        let w = plan["waypoints"].as_array().unwrap();
        assert!(w.len() >= 2, "{hair}: {plan}");
        assert_eq!(w[0]["q"], serde_json::json!([0.0, 0.0, 0.0, 0.0, 0.0]));
        let goal: f64 = hair.parse().unwrap();
        assert_eq!(
            w[w.len() - 1]["q"],
            serde_json::json!([0.0, 0.0, 0.0, 0.0, goal])
        );
        assert!(w[1]["t"].as_f64().unwrap() > 0.0, "{hair}: {plan}");
        recheck(&path, &plan);
    }
    // A start at the goal: one waypoint, rendered too.
    let path = scene_with_goal("at-goal.toml", "q = [0.0, 0.0, 0.0, 0.0, 0.0]");
    let plan = plan_and_render(&path, "at-goal.json");
    assert_eq!(
        plan["waypoints"],
        serde_json::json!([{"t": 0.0, "q": [0.0, 0.0, 0.0, 0.0, 0.0], "qd": [0.0, 0.0, 0.0, 0.0, 0.0]}])
    );
}

#[test]
fn a_motion_too_slow_for_a_plan_is_no_path_naming_the_joint() {
    // Issue 24, item 2: one joint at max_acceleration = 1e-8 deg/s^2 from 0
    // to 10 degrees printed a teleport, [{t: 0, q: [9.95]}, {t: 0, q:
    // [10]}], with exit 0. It takes 63,888 s at the limit.
    let robot = temp(
        "one.toml",
        "name = \"one\"\n[[joints]]\ntype = \"revolute\"\nlink = 1.0\nlimits_deg = [-170.0, 170.0]\nmax_acceleration = 1e-8\n",
    );
    let scene = temp(
        "one-scene.toml",
        &format!(
            "robot = \"{}\"\n[start]\nq = [0.0]\n[goal]\nq = [10.0]\n",
            robot.display()
        ),
    );
    let out = planar(&["plan", scene.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(3), "{}", stdout(&out));
    let answer = json(&out);
    assert_eq!(answer["status"], "no_path");
    let reason = answer["reason"].as_str().unwrap();
    for needle in [
        "at least 63887.7 s",
        "1000.0 s",
        "100000 waypoints",
        "joint 1's max_acceleration sets the pace: raise it",
    ] {
        assert!(reason.contains(needle), "{reason} should name {needle}");
    }
}

/// Spin loops on every core of the test process while alive: the load of
/// a busy machine on the `planar` child it spawns meanwhile.
struct Busy {
    stop: std::sync::Arc<std::sync::atomic::AtomicBool>,
    threads: Vec<std::thread::JoinHandle<()>>,
}

impl Busy {
    fn start() -> Busy {
        use std::sync::atomic::{AtomicBool, Ordering};
        let cores = std::thread::available_parallelism().map_or(2, |n| n.get());
        let stop = std::sync::Arc::new(AtomicBool::new(false));
        let threads = (0..cores)
            .map(|i| {
                let stop = std::sync::Arc::clone(&stop);
                std::thread::spawn(move || {
                    let mut x = i as u64 + 1;
                    while !stop.load(Ordering::Relaxed) {
                        for _ in 0..10_000 {
                            x = x.wrapping_mul(6364136223846793005).wrapping_add(1);
                        }
                        std::hint::black_box(x);
                    }
                })
            })
            .collect();
        Busy { stop, threads }
    }
}

impl Drop for Busy {
    fn drop(&mut self) {
        self.stop.store(true, std::sync::atomic::Ordering::Relaxed);
        for t in self.threads.drain(..) {
            let _ = t.join();
        }
    }
}

/// The determinism promise of docs/formats.md: the same scene and seed
/// give the same bytes idle and with every core busy (the planner's stages
/// stop by counts of work; the clock only cancels), for the fast configs
/// scenes and 3 seeds each, with a budget no loaded run exhausts.
#[test]
fn plan_output_is_byte_identical_idle_and_under_load() {
    let scenes = [
        "paper",
        "u-trap",
        "narrow-passage",
        "cluttered",
        "goal-in-zone",
        "horn-10",
    ];
    for scene in scenes {
        let path = format!("configs/scenes/{scene}.toml");
        for seed in ["1", "2", "3"] {
            let args = [
                "plan",
                path.as_str(),
                "--seed",
                seed,
                "--timeout-ms",
                "120000",
            ];
            let idle = planar(&args);
            let loaded = {
                let _busy = Busy::start();
                planar(&args)
            };
            assert_eq!(
                idle.status.code(),
                loaded.status.code(),
                "{scene} seed {seed}"
            );
            assert!(
                matches!(idle.status.code(), Some(0 | 3)),
                "{scene} seed {seed}: {}",
                stderr(&idle)
            );
            assert!(
                idle.stdout == loaded.stdout,
                "{scene} seed {seed}: the output differs under load"
            );
            assert!(!stdout(&idle).contains("no path found within"), "{scene}");
        }
    }
}

#[test]
fn render_animate_moves_the_arm_along_the_timed_plan() {
    // Issue 23, item 2: `render --plan PLAN.json --animate` is the `--plan`
    // picture with the arm's links and joints animated (SMIL) over the
    // plan's duration, from the first waypoint to the last.
    let out = planar(&["plan", "configs/scenes/paper.toml"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let plan_path = temp("animate-plan.json", &stdout(&out));
    let plan = json(&out);
    let plan_arg = plan_path.to_str().unwrap();
    let still = stdout(&planar(&[
        "render",
        "configs/scenes/paper.toml",
        "--plan",
        plan_arg,
        "--svg",
        "-",
    ]));
    let out = planar(&[
        "render",
        "configs/scenes/paper.toml",
        "--plan",
        plan_arg,
        "--animate",
        "--svg",
        "-",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let animated = stdout(&out);
    // 5 links x (x1, y1, x2, y2) and 5 joints and the end x (cx, cy).
    assert_eq!(animated.matches("<animate ").count(), 30, "{animated}");
    // Without the animations, the picture is the still one.
    let mut stripped = String::new();
    let mut rest = animated.as_str();
    while let Some(at) = rest.find("<animate ") {
        stripped.push_str(&rest[..at]);
        rest = &rest[at + rest[at..].find("/>").unwrap() + 2..];
    }
    stripped.push_str(rest);
    let stripped = stripped
        .replace("></line>", "/>")
        .replace("></circle>", "/>");
    assert_eq!(stripped, still);
    // The end point's x runs from the first waypoint's to the last's.
    let w = plan["waypoints"].as_array().unwrap();
    let scene = Scene::load(root().join("configs/scenes/paper.toml")).unwrap();
    let robot = scene.robot();
    let q = |i: usize| {
        let file: Vec<f64> = w[i]["q"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        robot.q_from_file_units(&file).unwrap()
    };
    let end = animated
        .lines()
        .find(|l| l.starts_with(r#"<circle id="end""#))
        .unwrap();
    let cx = end.split(r#"attributeName="cx""#).nth(1).unwrap();
    let values: Vec<f64> = cx
        .split("values=\"")
        .nth(1)
        .unwrap()
        .split('"')
        .next()
        .unwrap()
        .split(';')
        .map(|v| v.parse().unwrap())
        .collect();
    let first = robot.fk(&q(0)).translation.x;
    let last = robot.fk(&q(w.len() - 1)).translation.x;
    assert!((values[0] - first).abs() < 1e-3, "{} vs {first}", values[0]);
    assert!((values[values.len() - 1] - last).abs() < 1e-3);
    assert!((values[0] - values[values.len() - 1]).abs() > 1.0);
    let duration = w[w.len() - 1]["t"].as_f64().unwrap();
    assert!(cx.contains(&format!(
        "dur=\"{}s\"",
        (duration * 1000.0).round() / 1000.0
    )));
    // --animate needs --plan.
    let out = planar(&[
        "render",
        "configs/scenes/paper.toml",
        "--animate",
        "--svg",
        "-",
    ]);
    assert_input_error(&out, &["--plan"]);
}

/// A three-link arm of continuous joints, with self-collision where asked,
/// and a block below the base that closes the long way from 170 to -170
/// degrees.
fn continuous_scene(name: &str, self_collision: bool, start: &str, goal: &str) -> String {
    let robot = format!(
        "name = \"cont-3r\"\n{}[[joints]]\ntype = \"revolute\"\nlink = 1.0\ncontinuous = true\n[[joints]]\ntype = \"revolute\"\nlink = 0.8\ncontinuous = true\n[[joints]]\ntype = \"revolute\"\nlink = 0.5\ncontinuous = true\n",
        if self_collision {
            "self_collision = true\n"
        } else {
            ""
        }
    );
    let robot = temp(&format!("{name}-robot.toml"), &robot);
    let text = format!(
        "robot = \"{}\"\nsafety_distance = 0.05\n[[obstacles]]\npolygon = [[-0.3, -0.3], [0.3, -0.3], [0.3, -2.5], [-0.3, -2.5]]\n[start]\nq = {start}\n[goal]\nq = {goal}\n",
        robot.display()
    );
    temp(name, &text).display().to_string()
}

/// Issue 20: a continuous joint's `goal.q` is met modulo 360, the short
/// way round: from 170 to -170 degrees the plan turns 20 degrees across
/// 180 and ends at 190 (-170 + 360, written as the goal plus the turn).
#[test]
fn a_continuous_goal_is_met_modulo_360_the_short_way() {
    let path = continuous_scene(
        "wrap.toml",
        false,
        "[170.0, 10.0, 0.0]",
        "[-170.0, 10.0, 0.0]",
    );
    let out = planar(&["plan", &path]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let plan = json(&out);
    recheck(&path, &plan);
    let waypoints = plan["waypoints"].as_array().unwrap();
    let q1: Vec<f64> = waypoints
        .iter()
        .map(|w| w["q"][0].as_f64().unwrap())
        .collect();
    let travel: f64 = q1.windows(2).map(|w| (w[1] - w[0]).abs()).sum();
    assert!(travel < 40.0, "the first joint travels {travel} degrees");
    assert_eq!(
        waypoints[waypoints.len() - 1]["q"],
        serde_json::json!([190.0, 10.0, 0.0])
    );
}

/// Issue 20: a goal configuration in self-collision is invalid input, as a
/// start in self-collision is: exit 2 naming the two links.
#[test]
fn a_goal_in_self_collision_is_exit_2_naming_the_links() {
    let path = continuous_scene(
        "self-goal.toml",
        true,
        "[170.0, 10.0, 0.0]",
        "[0.0, 170.0, 170.0]",
    );
    let out = planar(&["plan", &path]);
    assert_input_error(
        &out,
        &[
            "self-goal.toml",
            "goal.q",
            "links 1 and 3",
            "self-collision",
        ],
    );
}
