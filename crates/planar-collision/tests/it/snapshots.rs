//! Regression snapshots: the start's clearance of every scene in
//! `configs/scenes/`, rounded to 1e-9 in the report type.

use planar_collision::{Goal, check_scene};
use planar_kinematics::Target;
use serde::Serialize;

fn round(v: f64) -> f64 {
    let r = (v * 1e9).round() / 1e9;
    if r == 0.0 { 0.0 } else { r }
}

#[derive(Serialize)]
struct Report {
    robot: String,
    safety_distance: f64,
    obstacles: usize,
    edges: usize,
    start_q: Vec<f64>,
    goal: String,
    start_clearance: Option<Nearest>,
    /// With self-collision: the nearest pair of links at the start.
    #[serde(skip_serializing_if = "Option::is_none")]
    start_self_clearance: Option<NearestPair>,
}

#[derive(Serialize)]
struct NearestPair {
    /// Numbered from 1, as in messages.
    links: [usize; 2],
    distance: f64,
    required: f64,
    margin: f64,
}

#[derive(Serialize)]
struct Nearest {
    /// Numbered from 1, as in messages.
    link: usize,
    obstacle: usize,
    distance: f64,
    clearance: f64,
}

#[test]
fn start_clearance_of_config_scenes() {
    insta::glob!("../../../../configs/scenes", "*.toml", |path| {
        let (scene, clearance) = check_scene(path).unwrap();
        let robot = scene.robot();
        let goal = match scene.goal() {
            Goal::Target(Target::Pose { position, phi }) => format!(
                "pose [{}, {}, {} deg]",
                round(position.x),
                round(position.y),
                round(phi.to_degrees())
            ),
            Goal::Target(Target::Position(p)) => {
                format!("position [{}, {}]", round(p.x), round(p.y))
            }
            Goal::Q(q) => format!(
                "q {:?}",
                robot
                    .q_to_file_units(q)
                    .into_iter()
                    .map(round)
                    .collect::<Vec<_>>()
            ),
        };
        let report = Report {
            robot: robot.name().to_string(),
            safety_distance: scene.safety_distance(),
            obstacles: scene.obstacles().len(),
            edges: scene.checker().edge_count(),
            start_q: robot
                .q_to_file_units(scene.start())
                .into_iter()
                .map(round)
                .collect(),
            goal,
            start_clearance: clearance.nearest.map(|p| Nearest {
                link: p.link + 1,
                obstacle: p.obstacle + 1,
                distance: round(p.distance),
                clearance: round(clearance.margin()),
            }),
            start_self_clearance: clearance.nearest_pair.map(|p| NearestPair {
                links: [p.first + 1, p.second + 1],
                distance: round(p.distance),
                required: round(p.required),
                margin: round(p.margin()),
            }),
        };
        insta::assert_yaml_snapshot!(report);
    });
}
