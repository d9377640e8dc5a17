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

#[test]
fn plans_of_config_scenes() {
    insta::glob!("../../../../configs/scenes", "*.toml", |path| {
        let scene = Scene::load(path).unwrap();
        // Every scene, the self-collision chains of issue 20 too (the
        // slowest, horn-30-continuous, plans in about 1.8 s of CPU). A
        // generous budget, so a loaded machine does not change the answer:
        // the plans' work is counted, the clock only cancels.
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
