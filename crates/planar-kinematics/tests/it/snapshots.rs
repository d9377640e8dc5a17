//! Regression snapshots: FK of every robot in `configs/robots/` at fixed
//! configurations (lower limits, midpoints, upper limits, and seeded samples),
//! rounded to 1e-9 in the report type.

use planar_kinematics::Robot;
use serde::Serialize;

fn round(v: f64) -> f64 {
    let r = (v * 1e9).round() / 1e9;
    if r == 0.0 { 0.0 } else { r }
}

#[derive(Serialize)]
struct Report {
    name: String,
    dof: usize,
    max_reach: f64,
    /// The self-collision keys, where the robot turns them on.
    #[serde(skip_serializing_if = "Option::is_none")]
    self_distance: Option<f64>,
    /// Per joint, where any joint has one.
    #[serde(skip_serializing_if = "Option::is_none")]
    widths: Option<Vec<f64>>,
    /// The continuous joints (1-based), where there are any.
    #[serde(skip_serializing_if = "Option::is_none")]
    continuous: Option<Vec<usize>>,
    configurations: Vec<Configuration>,
}

#[derive(Serialize)]
struct Configuration {
    label: String,
    q: Vec<f64>,
    end: [f64; 3],
    joint_centres: Vec<[f64; 2]>,
}

fn configuration(robot: &Robot, label: &str, q: &[f64]) -> Configuration {
    let end = robot.fk(q);
    Configuration {
        label: label.to_string(),
        q: robot.q_to_file_units(q).into_iter().map(round).collect(),
        end: [
            round(end.translation.x),
            round(end.translation.y),
            round(planar_geometry::wrap_angle(end.angle).to_degrees()),
        ],
        joint_centres: robot
            .joint_centres(q)
            .iter()
            .map(|p| [round(p.x), round(p.y)])
            .collect(),
    }
}

#[test]
fn fk_of_config_robots() {
    insta::glob!("../../../../configs/robots", "*.toml", |path| {
        let robot = Robot::load(path).unwrap();
        let lower: Vec<f64> = robot.joints().iter().map(|j| j.min()).collect();
        let upper: Vec<f64> = robot.joints().iter().map(|j| j.max()).collect();
        let mut configurations = vec![
            configuration(&robot, "lower limits", &lower),
            configuration(&robot, "midpoints", &robot.mid_configuration()),
            configuration(&robot, "upper limits", &upper),
        ];
        for (i, q) in robot.sample_seeded(2024, 2).iter().enumerate() {
            configurations.push(configuration(&robot, &format!("seeded sample {i}"), q));
        }
        let report = Report {
            name: robot.name().to_string(),
            dof: robot.dof(),
            max_reach: round(robot.max_reach()),
            self_distance: robot.self_collision().then(|| robot.self_distance()),
            widths: robot
                .joints()
                .iter()
                .any(|j| j.width() > 0.0)
                .then(|| robot.joints().iter().map(|j| j.width()).collect()),
            continuous: {
                let c: Vec<usize> = (0..robot.dof())
                    .filter(|&i| robot.joints()[i].is_continuous())
                    .map(|i| i + 1)
                    .collect();
                (!c.is_empty()).then_some(c)
            },
            configurations,
        };
        insta::assert_yaml_snapshot!(report);
    });
}

/// The robot the crate embeds (`data/`, so that it packages on its own
/// sources) is the one of `configs/`, byte for byte.
#[test]
fn embedded_paper_robot_is_the_configs_file() {
    let configs = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../configs/robots/paper-5dof.toml"
    );
    let text = std::fs::read_to_string(configs).unwrap();
    assert_eq!(planar_kinematics::PAPER_5DOF_TOML, text);
}
