//! Regression snapshots: IK statuses and rounded joint vectors for a fixed
//! seeded target set, per robot in `configs/robots/`.

use planar_geometry::DVec2;
use planar_ik_projection::{Outcome, Solver, Target};
use planar_kinematics::Robot;
use serde::Serialize;

fn round(v: f64) -> f64 {
    let r = (v * 1e6).round() / 1e6;
    if r == 0.0 { 0.0 } else { r }
}

#[derive(Serialize)]
struct Row {
    mode: &'static str,
    target: Vec<f64>,
    status: String,
    q: Option<Vec<f64>>,
}

#[test]
fn ik_of_config_robots() {
    insta::glob!("../../../../configs/robots", "*.toml", |path| {
        let robot = Robot::load(path).unwrap();
        let solver = Solver::new(&robot);
        let mut rows = Vec::new();
        let reach = robot.max_reach();
        let base = robot.base().translation;
        let mut targets: Vec<(bool, Target)> = Vec::new();
        for q in robot.sample_seeded(99, 4) {
            let end = robot.fk(&q);
            targets.push((
                true,
                Target::Pose {
                    position: end.translation,
                    phi: end.angle,
                },
            ));
            targets.push((false, Target::Position(end.translation)));
        }
        targets.push((
            false,
            Target::Position(base + DVec2::new(1.01 * reach, 0.0)),
        ));
        for (pose, target) in targets {
            let outcome = solver.solve(&target);
            let p = target.position();
            let mut t = vec![round(p.x), round(p.y)];
            if let Target::Pose { phi, .. } = target {
                t.push(round(planar_geometry::wrap_angle(phi).to_degrees()));
            }
            let (status, q) = match &outcome {
                Outcome::Solved(s) => (
                    "ok".to_string(),
                    Some(robot.q_to_file_units(&s.q).into_iter().map(round).collect()),
                ),
                Outcome::Unreachable(r) => (format!("unreachable: {r}"), None),
                Outcome::Failed => ("failed".to_string(), None),
            };
            rows.push(Row {
                mode: if pose { "pose" } else { "position" },
                target: t,
                status,
                q,
            });
        }
        insta::assert_yaml_snapshot!(rows);
    });
}
