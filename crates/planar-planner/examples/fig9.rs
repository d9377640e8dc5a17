#![allow(clippy::unwrap_used, missing_docs)]
use planar_collision::Scene;
use planar_planner::{Method, Planner, PlannerOptions};
fn main() {
    let dir =
        std::path::PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../configs/scenes"));
    for x0 in [40.0, 50.0, 60.0, 70.0, 80.0, 90.0] {
        for y0 in [30.0, 40.0, 50.0, 60.0, 70.0] {
            let text = format!(
                "robot = \"../robots/paper-5dof.toml\"\nsafety_distance = 2.0\n[[obstacles]]\npolygon = [[{x0}, {y0}], [{}, {y0}], [{}, {}], [{x0}, {}]]\n[start]\nq = [0.0, 0.0, 0.0, 0.0, 0.0]\n[goal]\npose = [81.2017, 88.6496, -30.0]\n",
                x0 + 20.0,
                x0 + 20.0,
                y0 + 20.0,
                y0 + 20.0
            );
            let Ok(scene) = Scene::from_toml_str(&text, &dir) else {
                println!("{x0} {y0}: invalid");
                continue;
            };
            let p = Planner::new(
                &scene,
                PlannerOptions {
                    method: Method::Paper,
                    ..PlannerOptions::default()
                },
            )
            .plan();
            // does the plain IK (no obstacle) path interfere?
            let free_text = text
                .replace("[[obstacles]]\n", "")
                .lines()
                .filter(|l| !l.starts_with("polygon"))
                .collect::<Vec<_>>()
                .join("\n");
            let free = Scene::from_toml_str(&free_text, &dir).unwrap();
            let plain = Planner::new(
                &free,
                PlannerOptions {
                    method: Method::Paper,
                    ..PlannerOptions::default()
                },
            )
            .plan()
            .unwrap();
            let hits = plain
                .path
                .iter()
                .filter(|q| !scene.checker().is_free(q))
                .count();
            let moved = plain
                .path
                .windows(2)
                .filter(|w| !scene.checker().check_motion(&w[0], &w[1]).is_free())
                .count();
            println!(
                "{x0} {y0}: paper {} ({:.1} ms); plain path: {hits} of {} configurations interfere, {moved} motions",
                match &p {
                    Ok(_) => "ok".to_string(),
                    Err(e) => e.to_string(),
                },
                p.as_ref().map_or(0.0, |p| p.elapsed.as_secs_f64() * 1e3),
                plain.path.len()
            );
        }
    }
}
