//! Regression snapshots: the reachable intervals on 36 rays (every 10
//! degrees) of every robot in `configs/robots/`, rounded to 1e-6, and the
//! area they give.

use planar_kinematics::Robot;
use planar_workspace::{Interval, Workspace, WorkspaceOptions, area};
use serde::Serialize;

fn round(v: f64) -> f64 {
    let r = (v * 1e6).round() / 1e6;
    if r == 0.0 { 0.0 } else { r }
}

#[derive(Serialize)]
struct Ray {
    angle_deg: f64,
    intervals: Vec<[f64; 2]>,
}

#[derive(Serialize)]
struct Report {
    robot: String,
    exact: bool,
    area_36_rays: f64,
    rays: Vec<Ray>,
}

/// Whether `robot` has the kinematics of another robot of `configs/robots/`
/// that does without self-collision and continuous joints (the
/// self-collision chains of issue 20): the workspace answers the
/// kinematics alone, so its snapshot would repeat that robot's, at seconds
/// a chain.
fn repeats_another(robot: &Robot, path: &std::path::Path) -> bool {
    let plain = |r: &Robot| !r.self_collision() && r.joints().iter().all(|j| !j.is_continuous());
    if plain(robot) {
        return false;
    }
    let same = |other: &Robot| {
        other.base() == robot.base()
            && other.dof() == robot.dof()
            && other
                .joints()
                .iter()
                .zip(robot.joints())
                .all(|(a, b)| a.kind() == b.kind() && a.min() == b.min() && a.max() == b.max())
    };
    let dir = path.parent().unwrap();
    std::fs::read_dir(dir).unwrap().any(|entry| {
        let other = entry.unwrap().path();
        other.extension().is_some_and(|e| e == "toml")
            && Robot::load(&other).is_ok_and(|o| plain(&o) && same(&o))
    })
}

#[test]
fn polar_workspace_of_config_robots() {
    insta::glob!("../../../../configs/robots", "*.toml", |path| {
        let robot = Robot::load(path).unwrap();
        if repeats_another(&robot, path) {
            return;
        }
        let ws = Workspace::new(&robot, None, WorkspaceOptions::default());
        let rays: Vec<Vec<Interval>> = (0..36)
            .map(|k| ws.ray((10.0 * k as f64).to_radians()))
            .collect();
        let report = Report {
            robot: robot.name().to_string(),
            exact: ws.is_exact(),
            area_36_rays: (area(&rays) * 1e3).round() / 1e3,
            rays: rays
                .iter()
                .enumerate()
                .map(|(k, intervals)| Ray {
                    angle_deg: 10.0 * k as f64,
                    intervals: intervals.iter().map(|i| i.r.map(round)).collect(),
                })
                .collect(),
        };
        insta::assert_yaml_snapshot!(report);
    });
}
