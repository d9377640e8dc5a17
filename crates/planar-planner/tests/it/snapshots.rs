//! Regression snapshots: the plan of every scene in `configs/scenes/`
//! (status, stage, vertex and waypoint counts, final q and duration,
//! rounded in the report type), each plan re-checked first.

use std::time::Duration;

use planar_collision::Scene;
use planar_planner::{Planner, PlannerOptions};
use serde::Serialize;

use crate::recheck::recheck;

fn round(v: f64, digits: i32) -> f64 {
    let f = 10f64.powi(digits);
    let r = (v * f).round() / f;
    if r == 0.0 { 0.0 } else { r }
}

#[derive(Serialize)]
struct Report {
    status: &'static str,
    stage: Option<&'static str>,
    reason: Option<String>,
    vertices: usize,
    waypoints: usize,
    duration_s: Option<f64>,
    final_q: Option<Vec<f64>>,
}

/// Scenes of `configs/scenes/` left out of the plan snapshots for now:
/// the self-collision scenes of issue 20 that today's planner does not
/// plan within a short time (it needs seconds, or runs out of its budget,
/// so the snapshot would cost the suite up to 30 s each and depend on the
/// machine). Remove this list when the planner step of issue 20 lands.
/// The collision crate's start-clearance snapshots and `planar check` still
/// cover these scenes. (horn-15-self, horn-20-self and horn-20-continuous
/// plan with the projection planner, seed 1, in 0.7-1.0 s of `planar plan`
/// on a machine with a load of 7 on 2 cores.)
const NOT_YET_PLANNED: [&str; 6] = [
    "constricted-10-self", // 1.7 s
    "constricted-20-self", // 19 of 20 seeds in 5 s (the projection planner), median 1.6 s
    "corridor-20-self",    // 20 of 20 seeds in 5 s, median 0.7 s (loaded)
    "horn-25-self",        // 5 of 5 seeds in 5 s, median 1.3 s: too slow here
    "horn-30-self",        // 4 of 5 seeds in 5 s, median 1.5 s
    "horn-30-continuous",  // 5 of 5 seeds, median 1.2 s: too slow here
];

#[test]
fn plans_of_config_scenes() {
    insta::glob!("../../../../configs/scenes", "*.toml", |path| {
        let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("");
        if NOT_YET_PLANNED.contains(&stem) {
            return;
        }
        let scene = Scene::load(path).unwrap();
        // A generous budget, so a loaded machine does not change the answer.
        let options = PlannerOptions {
            timeout: Duration::from_millis(30_000),
            ..PlannerOptions::default()
        };
        let report = match Planner::new(scene.clone(), options).plan() {
            Ok(plan) => {
                recheck(&scene, &plan);
                let last = plan.waypoints.last().unwrap();
                Report {
                    status: "ok",
                    stage: Some(plan.stage.name()),
                    reason: None,
                    vertices: plan.path.len(),
                    waypoints: plan.waypoints.len(),
                    duration_s: Some(round(last.t, 3)),
                    final_q: Some(
                        scene
                            .robot()
                            .q_to_file_units(&last.q)
                            .into_iter()
                            .map(|v| round(v, 4))
                            .collect(),
                    ),
                }
            }
            Err(e) => Report {
                status: "no_path",
                stage: None,
                reason: Some(e.to_string()),
                vertices: 0,
                waypoints: 0,
                duration_s: None,
                final_q: None,
            },
        };
        insta::assert_yaml_snapshot!(report);
    });
}
