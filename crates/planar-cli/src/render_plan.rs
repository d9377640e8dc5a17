//! `planar render ... --plan PLAN.json`: a planned motion drawn over the
//! scene, like the paper's Figs. 9-11: the arm at up to 12 waypoints
//! spread over the motion, fading from light (start) to full (goal), and
//! the end point's trace through every waypoint.
//!
//! The plan is the output of `planar plan`. A plan whose status is not
//! `ok` (a `no_path` answer) has no motion to draw and is refused (exit 2),
//! as is a file that is not such JSON; the message names the file and the
//! field.

use std::fmt::Write as _;
use std::path::Path;

use planar_kinematics::Robot;

use crate::Failure;
use crate::svg::n;

/// Joint vectors of the plan's waypoints, internal units.
pub(crate) fn load(path: &Path, robot: &Robot) -> Result<Vec<Vec<f64>>, Failure> {
    let name = path.display();
    let text = std::fs::read_to_string(path)
        .map_err(|e| Failure::input(format!("{name}: cannot read the plan: {e}")))?;
    let value: serde_json::Value = serde_json::from_str(&text)
        .map_err(|e| Failure::input(format!("{name}: not a plan (JSON): {e}")))?;
    let status = value.get("status").and_then(|s| s.as_str());
    match status {
        Some("ok") => {}
        Some(other) => {
            return Err(Failure::input(format!(
                "{name}: `status` is `{other}`: the plan has no motion to draw"
            )));
        }
        None => {
            return Err(Failure::input(format!(
                "{name}: `status` is missing or not a string"
            )));
        }
    }
    if let Some(r) = value.get("robot").and_then(|r| r.as_str())
        && r != robot.name()
    {
        return Err(Failure::input(format!(
            "{name}: `robot` is `{r}` but the scene's robot is `{}`",
            robot.name()
        )));
    }
    let Some(waypoints) = value.get("waypoints").and_then(|w| w.as_array()) else {
        return Err(Failure::input(format!(
            "{name}: `waypoints` is missing or not an array"
        )));
    };
    if waypoints.is_empty() {
        return Err(Failure::input(format!("{name}: `waypoints` is empty")));
    }
    waypoints
        .iter()
        .enumerate()
        .map(|(i, w)| {
            let bad = |what: &str| Failure::input(format!("{name}: `waypoints[{i}].q` {what}"));
            let q = w
                .get("q")
                .and_then(|q| q.as_array())
                .ok_or_else(|| bad("is missing or not an array"))?;
            let values = q
                .iter()
                .map(|v| v.as_f64().filter(|x| x.is_finite()))
                .collect::<Option<Vec<f64>>>()
                .ok_or_else(|| bad("has a value that is not a finite number"))?;
            robot.q_from_file_units(&values).map_err(|e| {
                bad(&format!(
                    "has {} values, robot `{}` has {} joints",
                    e.found,
                    robot.name(),
                    e.expected
                ))
            })
        })
        .collect()
}

/// The SVG group of the motion: fading arms and the end-point trace.
pub(crate) fn group(robot: &Robot, qs: &[Vec<f64>], stroke: f64) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        r##"<g id="plan" fill="none" stroke-linecap="round" stroke-linejoin="round">"##
    );
    let trace: Vec<String> = qs
        .iter()
        .map(|q| {
            let p = robot.fk(q).translation;
            format!("{},{}", n(p.x), n(-p.y))
        })
        .collect();
    let _ = writeln!(
        s,
        r##"<polyline id="plan-trace" points="{}" stroke="#7b3fbf" stroke-width="{}"/>"##,
        trace.join(" "),
        n(stroke * 1.5)
    );
    let shown = 12.min(qs.len());
    for k in 0..shown {
        let i = if shown == 1 {
            0
        } else {
            k * (qs.len() - 1) / (shown - 1)
        };
        let opacity = if shown == 1 {
            1.0
        } else {
            0.15 + 0.85 * k as f64 / (shown - 1) as f64
        };
        let points: Vec<String> = robot
            .joint_centres(&qs[i])
            .iter()
            .map(|c| format!("{},{}", n(c.x), n(-c.y)))
            .collect();
        let _ = writeln!(
            s,
            r##"<polyline class="plan-arm" points="{}" stroke="#1f5fbf" stroke-opacity="{}" stroke-width="{}"/>"##,
            points.join(" "),
            n(opacity),
            n(stroke * 2.0)
        );
    }
    let _ = writeln!(s, "</g>");
    s
}
