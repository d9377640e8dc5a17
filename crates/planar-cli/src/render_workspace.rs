//! The polar workspace drawn for `planar render --workspace`, in the manner
//! of the paper's Fig. 4: every reachable interval on each of N equally
//! spaced rays filled as a thin annular wedge about the base, so that the
//! multi-connected regions show as they are.

use std::fmt::Write as _;

use planar_geometry::DVec2;
use planar_kinematics::Robot;
use planar_workspace::{Interval, Workspace, WorkspaceOptions, area};
use rayon::prelude::*;

use crate::svg::{n, pt};

/// Fill colour of the workspace.
const FILL: &str = "#7fb8e6";

/// The intervals on `rays` equally spaced rays (the first at 0 degrees),
/// computed in parallel.
pub(crate) fn rays(robot: &Robot, rays: usize) -> Vec<Vec<Interval>> {
    let ws = Workspace::new(robot, None, WorkspaceOptions::default());
    (0..rays)
        .into_par_iter()
        .map(|k| ws.ray(std::f64::consts::TAU * k as f64 / rays as f64))
        .collect()
}

/// An SVG group (page coordinates, y flipped) filling the workspace from
/// its intervals on equally spaced rays, with its area in the title.
pub(crate) fn group(robot: &Robot, rays: &[Vec<Interval>], stroke: f64) -> String {
    let base = robot.base().translation;
    let wedge = std::f64::consts::TAU / rays.len().max(1) as f64;
    let mut d = String::new();
    for (k, intervals) in rays.iter().enumerate() {
        let alpha = wedge * k as f64;
        let (a0, a1) = (alpha - 0.5 * wedge, alpha + 0.5 * wedge);
        for i in intervals {
            let at = |r: f64, a: f64| {
                let p = base + r * DVec2::from_angle(a);
                pt(p)
            };
            let _ = write!(
                d,
                "M{}L{}L{}L{}Z",
                at(i.r[0], a0),
                at(i.r[1], a0),
                at(i.r[1], a1),
                at(i.r[0], a1)
            );
        }
    }
    format!(
        "<g id=\"workspace\"><title>polar workspace, {} rays, area {}</title><path d=\"{d}\" fill=\"{FILL}\" fill-opacity=\"0.6\" stroke=\"{FILL}\" stroke-width=\"{}\" stroke-linejoin=\"round\"/></g>\n",
        rays.len(),
        n(area(rays)),
        n(stroke * 0.3)
    )
}
