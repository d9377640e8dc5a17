//! `planar render ... --plan PLAN.json --animate`: the arm moving along the
//! timed trajectory, as an animated SVG (SMIL `<animate>` elements, which
//! every current browser plays; no script).
//!
//! The still picture is the one `--plan` draws (the scene, the end point's
//! trace and the fading arms); the arm's links, capsules, joints and end
//! point are then animated over the plan's duration, looping. The motion
//! is sampled in frames [`FRAME_STEP`] seconds apart (at most
//! [`MAX_FRAMES`], spread evenly over longer motions), each frame the
//! joint vector linearly interpolated in time between the two waypoints
//! around it, drawn by forward kinematics; the browser interpolates the
//! drawn points linearly between frames.

use std::fmt::Write as _;

use planar_geometry::DVec2;
use planar_kinematics::Robot;

use crate::svg::n;

/// The time between two frames of the animation, seconds (25 frames per
/// second).
pub(crate) const FRAME_STEP: f64 = 0.04;

/// The most frames of one animation (a motion longer than
/// `FRAME_STEP * (MAX_FRAMES - 1)` seconds gets frames farther apart), which
/// keeps the file near 100 bytes per frame and link.
pub(crate) const MAX_FRAMES: usize = 1500;

/// The joint vectors of the frames over the motion `waypoints` (t in
/// seconds, non-decreasing; q internal units) and the motion's duration:
/// frames at equal steps from the first waypoint's time to the last's, the
/// first and last frames the first and last waypoints exactly. A motion
/// of no duration (one waypoint, or all at one time) has the one frame of
/// its last waypoint.
pub(crate) fn frames(waypoints: &[(f64, Vec<f64>)]) -> (f64, Vec<Vec<f64>>) {
    let (Some(first), Some(last)) = (waypoints.first(), waypoints.last()) else {
        return (0.0, Vec::new());
    };
    let duration = last.0 - first.0;
    if !(duration > 0.0 && duration.is_finite()) {
        return (0.0, vec![last.1.clone()]);
    }
    let count = ((duration / FRAME_STEP).ceil() as usize + 1).clamp(2, MAX_FRAMES);
    let mut out = Vec::with_capacity(count);
    let mut i = 0;
    for k in 0..count {
        if k + 1 == count {
            out.push(last.1.clone());
            break;
        }
        let t = first.0 + duration * k as f64 / (count - 1) as f64;
        // The waypoints i and i + 1 around t.
        while i + 2 < waypoints.len() && waypoints[i + 1].0 <= t {
            i += 1;
        }
        let (a, b) = (&waypoints[i], &waypoints[(i + 1).min(waypoints.len() - 1)]);
        let span = b.0 - a.0;
        let u = if span > 0.0 {
            ((t - a.0) / span).clamp(0.0, 1.0)
        } else {
            1.0
        };
        out.push(a.1.iter().zip(&b.1).map(|(x, y)| x + u * (y - x)).collect());
    }
    (duration, out)
}

/// The still picture `svg` (as `draw` and `with_plan` write it) with its
/// arm animated along `waypoints` (see the module documentation). A motion
/// of no duration leaves the picture still.
///
/// # Panics
/// If a waypoint's `q` does not have one value per joint of `robot` (the
/// plan loader checks that).
pub(crate) fn animate(svg: &str, robot: &Robot, waypoints: &[(f64, Vec<f64>)]) -> String {
    let (duration, frames) = frames(waypoints);
    if frames.len() < 2 {
        return svg.to_string();
    }
    let centres: Vec<Vec<DVec2>> = frames.iter().map(|q| robot.joint_centres(q)).collect();
    let dur = n(duration.max(0.001));
    let values = |index: usize, y: bool| -> String {
        let mut s = String::with_capacity(8 * centres.len());
        for (k, c) in centres.iter().enumerate() {
            if k > 0 {
                s.push(';');
            }
            s.push_str(&n(if y { -c[index].y } else { c[index].x }));
        }
        s
    };
    let animate_attr = |out: &mut String, attribute: &str, index: usize, y: bool| {
        let _ = write!(
            out,
            r#"<animate attributeName="{attribute}" dur="{dur}s" repeatCount="indefinite" calcMode="linear" values="{}"/>"#,
            values(index, y)
        );
    };
    // An element on one line, `<tag .../>`, given children.
    let open =
        |line: &str| -> Option<String> { line.strip_suffix("/>").map(|head| format!("{head}>")) };
    let mut out = String::with_capacity(svg.len() + 40 * centres.len() * (robot.dof() + 1));
    let mut in_arm = false;
    let mut joint = 0;
    for line in svg.lines() {
        let link = line
            .strip_prefix(r#"<line id="link-"#)
            .or_else(|| line.strip_prefix(r#"<line id="capsule-"#))
            .and_then(|rest| rest.split('"').next())
            .and_then(|i| i.parse::<usize>().ok())
            .filter(|&i| (1..=robot.dof()).contains(&i));
        if line.starts_with(r#"<g id="arm""#) {
            in_arm = true;
        }
        let centre = if line.starts_with(r#"<circle id="end""#) {
            Some(robot.dof())
        } else if in_arm && line.starts_with("<circle cx=") {
            joint += 1;
            Some(joint).filter(|&j| j < robot.dof())
        } else {
            None
        };
        match (link, centre, open(line)) {
            (Some(i), _, Some(head)) => {
                out.push_str(&head);
                animate_attr(&mut out, "x1", i - 1, false);
                animate_attr(&mut out, "y1", i - 1, true);
                animate_attr(&mut out, "x2", i, false);
                animate_attr(&mut out, "y2", i, true);
                out.push_str("</line>");
            }
            (None, Some(j), Some(head)) => {
                out.push_str(&head);
                animate_attr(&mut out, "cx", j, false);
                animate_attr(&mut out, "cy", j, true);
                out.push_str("</circle>");
            }
            _ => out.push_str(line),
        }
        out.push('\n');
        if in_arm && line == "</g>" {
            in_arm = false;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_interpolate_in_time_and_keep_the_ends() {
        let w = vec![
            (0.0, vec![0.0, 0.0]),
            (1.0, vec![1.0, -1.0]),
            (1.0, vec![1.0, -1.0]),
            (2.0, vec![3.0, -1.0]),
        ];
        let (d, f) = frames(&w);
        assert_eq!(d, 2.0);
        assert_eq!(f.len(), 51);
        assert_eq!(f[0], vec![0.0, 0.0]);
        assert_eq!(f[50], vec![3.0, -1.0]);
        // t = 0.52 s: halfway... 0.52 of the first piece.
        assert!((f[13][0] - 0.52).abs() < 1e-12, "{:?}", f[13]);
        // t = 1.52 s: 1 + 2 * 0.52 along the last piece.
        assert!((f[38][0] - 2.04).abs() < 1e-12, "{:?}", f[38]);
        assert_eq!(f[38][1], -1.0);
    }

    #[test]
    fn a_motion_of_no_duration_is_one_frame() {
        assert_eq!(frames(&[(0.5, vec![1.0])]).1, vec![vec![1.0]]);
        assert_eq!(frames(&[]).1.len(), 0);
        let long = frames(&[(0.0, vec![0.0]), (1e6, vec![1.0])]);
        assert_eq!(long.1.len(), MAX_FRAMES);
    }
}
