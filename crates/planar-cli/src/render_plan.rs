//! `planar render ... --plan PLAN.json`: a planned motion drawn over the
//! scene, like the paper's Figs. 9-11: the arm at up to 12 waypoints
//! spread over the motion, fading from light (start) to full (goal), and
//! the end point's trace through every waypoint.
//!
//! The plan is the output of `planar plan`. A plan whose status is not
//! `ok` (a `no_path` answer) has no motion to draw and is refused (exit 2),
//! as is a file that is not such JSON, or whose waypoints are not a motion
//! of this robot (`t` not finite or decreasing, `q` of the wrong length,
//! not finite or outside the joint limits); the message names the file,
//! the waypoint and the field.

use std::fmt::Write as _;
use std::path::Path;

use planar_kinematics::Robot;
use planar_kinematics::toml_util::{ReadError, clip, read_to_string_capped, size_text};

use crate::Failure;
use crate::output::short;
use crate::svg::n;

/// The largest plan file read, in bytes (64 MiB: hundreds of thousands of
/// waypoints).
pub(crate) const PLAN_FILE_LIMIT: u64 = 64 << 20;

/// Relative tolerance of the joint limits for a plan's `q` (file units):
/// a value may pass a limit by 1e-9 times the larger of 1 and the limits'
/// magnitude, for the rounding of numbers written in decimal.
const LIMIT_TOLERANCE: f64 = 1e-9;

/// Joint vectors of the plan's waypoints, internal units, after checking
/// the whole plan: `status` is `ok`, `robot` (if given) is the robot's
/// name, every waypoint has a finite number `t`, non-decreasing, and a `q`
/// of one finite value per joint within the joint's limits (file units,
/// degrees for revolute joints, to [`LIMIT_TOLERANCE`]).
pub(crate) fn load(path: &Path, robot: &Robot) -> Result<Vec<Vec<f64>>, Failure> {
    Ok(load_timed(path, robot)?
        .into_iter()
        .map(|(_, q)| q)
        .collect())
}

/// The plan's waypoints as (t, q) pairs (seconds; internal units), after
/// the checks of [`load`]: what `--animate` moves the arm along.
pub(crate) fn load_timed(path: &Path, robot: &Robot) -> Result<Vec<(f64, Vec<f64>)>, Failure> {
    let name = path.display();
    let text = match read_to_string_capped(path, PLAN_FILE_LIMIT) {
        Ok(text) => text,
        Err(ReadError::TooLarge { limit }) => {
            return Err(Failure::input(format!(
                "{name}: the plan is larger than {}, the limit of plan files",
                size_text(limit)
            )));
        }
        Err(e) => return Err(Failure::input(format!("{name}: cannot read the plan: {e}"))),
    };
    let value: serde_json::Value = serde_json::from_str(&text)
        .map_err(|e| Failure::input(format!("{name}: not a plan (JSON): {e}")))?;
    let status = value.get("status").and_then(|s| s.as_str());
    match status {
        Some("ok") => {}
        Some(other) => {
            return Err(Failure::input(format!(
                "{name}: `status` is `{}`: the plan has no motion to draw",
                clip(other)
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
            "{name}: `robot` is `{}` but the scene's robot is `{}`",
            clip(r),
            clip(robot.name())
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
    let mut previous_t: Option<f64> = None;
    waypoints
        .iter()
        .enumerate()
        .map(|(i, w)| {
            let bad = |field: &str, what: &str| {
                // The JSON index (from 0), then the waypoint counted from 1
                // as joints and values are.
                Failure::input(format!(
                    "{name}: `waypoints[{i}].{field}` (waypoint {}) {what}",
                    i + 1
                ))
            };
            let t = w
                .get("t")
                .and_then(serde_json::Value::as_f64)
                .filter(|t| t.is_finite())
                .ok_or_else(|| bad("t", "is missing or not a finite number"))?;
            if let Some(before) = previous_t
                && t < before
            {
                return Err(bad(
                    "t",
                    &format!(
                        "= {} is less than the previous waypoint's {} (t must be non-decreasing)",
                        short(t),
                        short(before)
                    ),
                ));
            }
            previous_t = Some(t);
            let q = w
                .get("q")
                .and_then(|q| q.as_array())
                .ok_or_else(|| bad("q", "is missing or not an array"))?;
            let values = q
                .iter()
                .map(|v| v.as_f64().filter(|x| x.is_finite()))
                .collect::<Option<Vec<f64>>>()
                .ok_or_else(|| bad("q", "has a value that is not a finite number"))?;
            if values.len() != robot.dof() {
                return Err(bad(
                    "q",
                    &format!(
                        "has {} values, robot `{}` has {} joints",
                        values.len(),
                        clip(robot.name()),
                        robot.dof()
                    ),
                ));
            }
            for (j, (joint, &v)) in robot.joints().iter().zip(&values).enumerate() {
                let [lo, hi] = joint.file_limits();
                let tol = LIMIT_TOLERANCE * lo.abs().max(hi.abs()).max(1.0);
                if v < lo - tol || v > hi + tol {
                    return Err(bad(
                        "q",
                        &format!(
                            "value {} = {} is outside the limits [{}, {}]{} of joint {}",
                            j + 1,
                            short(v),
                            short(lo),
                            short(hi),
                            if joint.is_revolute() { " deg" } else { "" },
                            j + 1
                        ),
                    ));
                }
            }
            robot
                .q_from_file_units(&values)
                .map(|q| (t, q))
                .map_err(|e| {
                    bad(
                        "q",
                        &format!("has {} values, robot has {} joints", e.found, e.expected),
                    )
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
