//! `planar render (ROBOT | SCENE) [--q Q1,...,Qn] [--workspace] --svg FILE`: draws the
//! obstacles, their safety zones and the arm as an SVG picture.
//!
//! The arm is drawn at `--q`, or at the scene's start, or (for a robot file)
//! at the midpoints of its joint limits. Links within a safety zone at that
//! configuration are drawn in red. The picture is in world units with the
//! y axis up; its frame holds the robot's maximum-reach circle, the
//! obstacles with their zones and the goal, with a legend beside it.
//! `--svg -` writes the SVG to standard output. `--plan PLAN.json` draws
//! a motion planned by `planar plan` over it ([`crate::render_plan`]), and
//! `--animate` with it moves the arm along the motion
//! ([`crate::render_animate`]).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use planar_collision::{CollisionChecker, Goal, SafetyZone, Scene, Violation};
use planar_geometry::{DVec2, Polygon};
use planar_kinematics::Robot;

use crate::check::{Model, load_robot_or_scene, q_text, refuse_overwriting_robot};
use crate::input::{outside_limits, parse_q};
use crate::output::short;
use crate::svg::{self, Bounds, escape, n, polygon_points, pt, zone_path};
use crate::{Failure, Outcome};
use planar_kinematics::Target;

/// Arguments of `planar render`.
#[derive(Debug, clap::Args)]
pub(crate) struct Args {
    /// Robot file or scene file (TOML).
    file: PathBuf,
    /// Joint vector to draw, base to tip: degrees for revolute joints,
    /// lengths for prismatic ones, comma-separated (default: the scene's
    /// start, or the robot's limit midpoints).
    #[arg(long, value_name = "Q1,...,Qn", allow_hyphen_values = true)]
    q: Option<String>,
    /// Write the SVG picture to FILE (`-` for standard output).
    #[arg(long, value_name = "FILE")]
    svg: PathBuf,
    /// Also draw the polar workspace (Fig. 4) from its reachable intervals
    /// on `--workspace-rays` rays.
    #[arg(long)]
    workspace: bool,
    /// Rays of the drawn workspace.
    #[arg(long, value_name = "N", default_value_t = 720)]
    workspace_rays: usize,
    /// A plan written by `planar plan` (status `ok`) to draw: the arm along
    /// the motion and the end point's trace.
    #[arg(long, value_name = "PLAN.json")]
    plan: Option<PathBuf>,
    /// With `--plan`: animate the arm along the plan's timed trajectory
    /// (SMIL, looping over the plan's duration), over the `--plan` picture.
    #[arg(long, requires = "plan")]
    animate: bool,
}

impl Args {
    /// The files read: the robot or scene, and the plan.
    pub(crate) fn inputs(&self) -> Vec<&Path> {
        let mut files = vec![self.file.as_path()];
        files.extend(self.plan.as_deref());
        files
    }

    /// Where the picture goes: a file, or standard output for `-`.
    pub(crate) fn output(&self) -> Option<&Path> {
        (self.svg.as_os_str() != "-").then_some(self.svg.as_path())
    }
}

/// The most rays of a drawn workspace: the picture holds them all (about
/// 100 bytes per interval), far past what a viewer can show apart.
const MAX_WORKSPACE_RAYS: usize = 1_000_000;

const ARM: &str = "#1f5fbf";
const HIT: &str = "#d62728";
const OBSTACLE: &str = "#4d4d4d";
const ZONE: &str = "#f0a030";
const GOAL: &str = "#2ca02c";
const REACH: &str = "#9a9a9a";

/// The workspace layer goes just before the reach circle: over the
/// background and axes, under the zones, obstacles and the arm.
const WORKSPACE_ANCHOR: &str = "<circle id=\"reach\"";

pub(crate) fn run(args: &Args) -> Result<Outcome, Failure> {
    let (robot, scene) = match load_robot_or_scene(&args.file)? {
        Model::Robot(robot) => (robot, None),
        Model::Scene(scene) => {
            refuse_overwriting_robot(args.output(), &scene)?;
            (scene.robot().clone(), Some(*scene))
        }
    };
    let (q, q_label) = match (&args.q, &scene) {
        (Some(text), _) => {
            let given = parse_q(&robot, "--q", text)?;
            if let Some(warning) = outside_limits(&robot, &given) {
                eprintln!("warning: {}", warning.text);
            }
            (given.q, "q")
        }
        (None, Some(scene)) => (scene.start().to_vec(), "start q"),
        (None, None) => (robot.mid_configuration(), "limit midpoints q"),
    };
    let title = args.file.file_name().map_or_else(
        || args.file.display().to_string(),
        |f| f.to_string_lossy().into_owned(),
    );
    let mut svg = draw(&robot, scene.as_ref(), &q, q_label, &title);
    if args.workspace {
        if args.workspace_rays == 0 {
            return Err(Failure::input("--workspace-rays: must be at least 1"));
        }
        if args.workspace_rays > MAX_WORKSPACE_RAYS {
            return Err(Failure::input(format!(
                "--workspace-rays: {} is more than {MAX_WORKSPACE_RAYS}, the limit of a picture",
                args.workspace_rays
            )));
        }
        let rays = crate::render_workspace::rays(&robot, args.workspace_rays);
        // Under the obstacles and the arm, over the background and axes.
        let stroke = robot.max_reach() / 150.0;
        let layer = crate::render_workspace::group(&robot, &rays, stroke);
        let at = svg.find(WORKSPACE_ANCHOR).unwrap_or(svg.len());
        svg.insert_str(at, &layer);
    }
    let svg = match &args.plan {
        Some(path) if args.animate => {
            let waypoints = crate::render_plan::load_timed(path, &robot)?;
            let qs: Vec<Vec<f64>> = waypoints.iter().map(|(_, q)| q.clone()).collect();
            let still = with_plan(svg, &robot, &qs);
            crate::render_animate::animate(&still, &robot, &waypoints)
        }
        Some(path) => with_plan(svg, &robot, &crate::render_plan::load(path, &robot)?),
        None => svg,
    };
    Ok(Outcome::ok(svg))
}

/// Inserts the plan's group under the arm, with the picture's stroke width.
fn with_plan(svg: String, robot: &Robot, qs: &[Vec<f64>]) -> String {
    const ARM_GROUP: &str = r#"<g id="arm" stroke-width=""#;
    let Some(at) = svg.find(ARM_GROUP) else {
        return svg;
    };
    let stroke = svg[at + ARM_GROUP.len()..]
        .split('"')
        .next()
        .and_then(|w| w.parse::<f64>().ok())
        .map_or(robot.max_reach() / 150.0, |w| w / 3.0);
    let mut out = svg;
    out.insert_str(at, &crate::render_plan::group(robot, qs, stroke));
    out
}

/// A point inside the polygon to put its label at.
fn label_point(polygon: &Polygon) -> DVec2 {
    let vs = polygon.vertices();
    let mean = vs.iter().copied().sum::<DVec2>() / vs.len() as f64;
    if polygon.contains_point(mean) {
        return mean;
    }
    // Midpoints of the diagonals from each vertex, until one is inside.
    for i in 0..vs.len() {
        for j in (i + 2)..vs.len() {
            let m = 0.5 * (vs[i] + vs[j]);
            if polygon.contains_point(m) && polygon.distance_to_point(m) == 0.0 {
                let edge_gap = polygon
                    .edges()
                    .map(|e| e.distance_to_point(m))
                    .fold(f64::INFINITY, f64::min);
                if edge_gap > 0.0 {
                    return m;
                }
            }
        }
    }
    vs[0]
}

fn draw(robot: &Robot, scene: Option<&Scene>, q: &[f64], q_label: &str, title: &str) -> String {
    let base = robot.base().translation;
    let reach = robot.max_reach();
    let centres = robot.joint_centres(q);
    let obstacles: &[Polygon] = scene.map_or(&[], |s| s.obstacles());
    let k = scene.map_or(0.0, Scene::safety_distance);
    let zones: Vec<SafetyZone> = scene.map(Scene::safety_zones).unwrap_or_default();
    let checker: Option<&CollisionChecker> = scene.map(Scene::checker);
    let hits = checker.map(|c| c.interference(q)).unwrap_or_default();
    // Links in self-collision: the scene's checker, or for a robot file
    // one without obstacles.
    let own_checker = match (checker, robot.self_collision()) {
        (None, true) => CollisionChecker::new(robot.clone(), Vec::new(), 0.0).ok(),
        _ => None,
    };
    let self_hits = checker
        .or(own_checker.as_ref())
        .map(|c| c.self_interference(q))
        .unwrap_or_default();
    let hit = |link: usize| {
        hits.iter().any(|h| h.link == link)
            || self_hits
                .iter()
                .any(|p| p.first == link || p.second == link)
    };
    let goal_q = match scene.map(Scene::goal) {
        Some(Goal::Q(g)) => Some(robot.joint_centres(g)),
        _ => None,
    };

    // The frame: reach circle, arm, obstacles and zones, goal.
    let mut b = Bounds::new();
    b.add_circle(base, reach);
    centres.iter().for_each(|&c| b.add(c));
    // Capsules reach half their width beyond their centre lines.
    for (w, joint) in centres.windows(2).zip(robot.joints()) {
        if joint.width() > 0.0 {
            b.add_circle(w[0], 0.5 * joint.width());
            b.add_circle(w[1], 0.5 * joint.width());
        }
    }
    for z in &zones {
        let (lo, hi) = z.bounds();
        b.add(lo);
        b.add(hi);
    }
    obstacles
        .iter()
        .flat_map(|p| p.vertices())
        .for_each(|&v| b.add(v));
    match scene.map(Scene::goal) {
        Some(Goal::Target(Target::Pose { position, .. } | Target::Position(position))) => {
            b.add(*position)
        }
        Some(Goal::Q(_)) => goal_q.iter().flatten().for_each(|&c| b.add(c)),
        None => {}
    }
    let frame = b.padded(0.06);
    let size = frame.size();
    let unit = size.max_element();
    let font = unit / 45.0;
    let stroke = unit / 300.0;
    let legend_width = 30.0 * font;
    // viewBox in page coordinates (y flipped), the legend to the right.
    let (vx, vy) = (frame.min.x, -frame.max.y);
    let (vw, vh) = (size.x + legend_width, size.y);
    let mut s = svg::open([vx, vy, vw, vh], 960.0, font, &format!("planar: {title}"));

    // Axes through the world origin, where it is in the frame.
    let _ = writeln!(
        s,
        r#"<g id="axes" stroke="{REACH}" stroke-width="{}">"#,
        n(stroke * 0.5)
    );
    if frame.min.y <= 0.0 && frame.max.y >= 0.0 {
        let _ = writeln!(
            s,
            r#"<line x1="{}" y1="0" x2="{}" y2="0"/>"#,
            n(frame.min.x),
            n(frame.max.x)
        );
    }
    if frame.min.x <= 0.0 && frame.max.x >= 0.0 {
        let _ = writeln!(
            s,
            r#"<line x1="0" y1="{}" x2="0" y2="{}"/>"#,
            n(-frame.max.y),
            n(-frame.min.y)
        );
    }
    let _ = writeln!(s, "</g>");

    // The maximum-reach circle.
    let _ = writeln!(
        s,
        r#"<circle id="reach" cx="{}" cy="{}" r="{}" fill="none" stroke="{REACH}" stroke-width="{}" stroke-dasharray="{} {}"/>"#,
        n(base.x),
        n(-base.y),
        n(reach),
        n(stroke),
        n(4.0 * stroke),
        n(3.0 * stroke)
    );

    // Safety zones, then obstacles on top, each labelled.
    if k > 0.0 {
        let _ = writeln!(
            s,
            r#"<g id="safety-zones" fill="{ZONE}" fill-opacity="0.35" fill-rule="evenodd" stroke="{ZONE}" stroke-width="{}">"#,
            n(stroke)
        );
        for (i, z) in zones.iter().enumerate() {
            let _ = writeln!(s, r#"<path id="zone-{}" d="{}"/>"#, i + 1, zone_path(z));
        }
        let _ = writeln!(s, "</g>");
    }
    let _ = writeln!(
        s,
        r#"<g id="obstacles" fill="{OBSTACLE}" stroke="black" stroke-width="{}">"#,
        n(stroke * 0.5)
    );
    for (i, p) in obstacles.iter().enumerate() {
        let _ = writeln!(
            s,
            r#"<polygon id="obstacle-{}" points="{}"/>"#,
            i + 1,
            polygon_points(p)
        );
    }
    let _ = writeln!(s, "</g>");
    let _ = writeln!(
        s,
        r#"<g id="obstacle-labels" fill="white" font-size="{}" text-anchor="middle" dominant-baseline="central">"#,
        n(font * 0.8)
    );
    for (i, p) in obstacles.iter().enumerate() {
        let at = label_point(p);
        let _ = writeln!(
            s,
            r#"<text x="{}" y="{}">{}</text>"#,
            n(at.x),
            n(-at.y),
            i + 1
        );
    }
    let _ = writeln!(s, "</g>");

    // The goal.
    let mark = font * 0.6;
    match scene.map(Scene::goal) {
        Some(Goal::Target(Target::Pose { position, phi })) => {
            let tip = *position + 3.0 * mark * DVec2::from_angle(*phi);
            let _ = writeln!(
                s,
                r#"<g id="goal" stroke="{GOAL}" stroke-width="{}" fill="none"><circle cx="{}" cy="{}" r="{}"/><line x1="{}" y1="{}" x2="{}" y2="{}"/></g>"#,
                n(stroke * 1.5),
                n(position.x),
                n(-position.y),
                n(mark),
                n(position.x),
                n(-position.y),
                n(tip.x),
                n(-tip.y)
            );
        }
        Some(Goal::Target(Target::Position(position))) => {
            let (a, c) = (
                *position + DVec2::new(-mark, -mark),
                *position + DVec2::new(mark, mark),
            );
            let (d, e) = (
                *position + DVec2::new(-mark, mark),
                *position + DVec2::new(mark, -mark),
            );
            let _ = writeln!(
                s,
                r#"<g id="goal" stroke="{GOAL}" stroke-width="{}"><line x1="{}" y1="{}" x2="{}" y2="{}"/><line x1="{}" y1="{}" x2="{}" y2="{}"/></g>"#,
                n(stroke * 1.5),
                n(a.x),
                n(-a.y),
                n(c.x),
                n(-c.y),
                n(d.x),
                n(-d.y),
                n(e.x),
                n(-e.y)
            );
        }
        Some(Goal::Q(_)) => {
            let points: Vec<String> = goal_q.iter().flatten().map(|&c| pt(c)).collect();
            let _ = writeln!(
                s,
                r#"<polyline id="goal" points="{}" fill="none" stroke="{GOAL}" stroke-width="{}" stroke-dasharray="{} {}" stroke-linejoin="round"/>"#,
                points.join(" "),
                n(stroke * 2.0),
                n(4.0 * stroke),
                n(2.0 * stroke)
            );
        }
        None => {}
    }

    // Links with a width: capsules of that width (round caps), under the
    // centre lines; red where they collide.
    if robot.joints().iter().any(|j| j.width() > 0.0) {
        let _ = writeln!(
            s,
            r#"<g id="capsules" stroke-linecap="round" stroke-opacity="0.35">"#
        );
        for (i, (w, joint)) in centres.windows(2).zip(robot.joints()).enumerate() {
            if joint.width() <= 0.0 {
                continue;
            }
            let colour = if hit(i) { HIT } else { ARM };
            let _ = writeln!(
                s,
                r#"<line id="capsule-{}" x1="{}" y1="{}" x2="{}" y2="{}" stroke="{colour}" stroke-width="{}"/>"#,
                i + 1,
                n(w[0].x),
                n(-w[0].y),
                n(w[1].x),
                n(-w[1].y),
                n(joint.width())
            );
        }
        let _ = writeln!(s, "</g>");
    }

    // The arm: links (red where they violate the zone), joints, base, end.
    let _ = writeln!(
        s,
        r#"<g id="arm" stroke-width="{}" stroke-linecap="round">"#,
        n(stroke * 3.0)
    );
    for (i, w) in centres.windows(2).enumerate() {
        let colour = if hit(i) { HIT } else { ARM };
        let _ = writeln!(
            s,
            r#"<line id="link-{}" x1="{}" y1="{}" x2="{}" y2="{}" stroke="{colour}"/>"#,
            i + 1,
            n(w[0].x),
            n(-w[0].y),
            n(w[1].x),
            n(-w[1].y)
        );
    }
    let joint_r = stroke * 2.5;
    for c in &centres[1..centres.len() - 1] {
        let _ = writeln!(
            s,
            r#"<circle cx="{}" cy="{}" r="{}" fill="white" stroke="{ARM}" stroke-width="{}"/>"#,
            n(c.x),
            n(-c.y),
            n(joint_r),
            n(stroke)
        );
    }
    let half = joint_r * 1.6;
    let _ = writeln!(
        s,
        r#"<rect id="base" x="{}" y="{}" width="{}" height="{}" fill="{ARM}"/>"#,
        n(base.x - half),
        n(-base.y - half),
        n(2.0 * half),
        n(2.0 * half)
    );
    if let Some(end) = centres.last() {
        let _ = writeln!(
            s,
            r#"<circle id="end" cx="{}" cy="{}" r="{}" fill="{ARM}"/>"#,
            n(end.x),
            n(-end.y),
            n(joint_r)
        );
    }
    let _ = writeln!(s, "</g>");

    // The legend, right of the frame.
    let unit_text = robot
        .length_unit()
        .map(|u| format!(" {u}"))
        .unwrap_or_default();
    let lx = frame.max.x + font;
    let mut ly = -frame.max.y + 1.5 * font;
    let line = 1.5 * font;
    let mut lines: Vec<(Option<(&str, &str)>, String)> = vec![
        (None, title.to_string()),
        (
            None,
            format!("robot {} ({} joints)", robot.name(), robot.dof()),
        ),
        (Some(("line", ARM)), format!("arm at {q_label} =")),
        (None, format!("  {}", q_text(robot, q))),
    ];
    if scene.is_some() {
        lines.push((
            Some(("rect", OBSTACLE)),
            format!("obstacles ({})", obstacles.len()),
        ));
        if k > 0.0 {
            lines.push((
                Some(("rect", ZONE)),
                format!("safety zone, k = {}{unit_text}", short(k)),
            ));
        }
        if let Some(c) = checker.map(|c| c.clearance(q)) {
            // Self-collision has a line of its own below.
            let obstacle_violation = c
                .first_violation
                .filter(|v| !matches!(v, Violation::SelfCollision(_)));
            match (obstacle_violation, c.nearest) {
                (Some(Violation::Obstacle(p)), _) => lines.push((
                    Some(("line", HIT)),
                    format!(
                        "link {} in the zone of obstacle {}",
                        p.link + 1,
                        p.obstacle + 1
                    ),
                )),
                (Some(v), _) => lines.push((Some(("line", HIT)), format!("{v}"))),
                (None, Some(p)) => lines.push((
                    None,
                    format!(
                        "clearance {}{unit_text} (link {}, obstacle {})",
                        short(c.margin()),
                        p.link + 1,
                        p.obstacle + 1
                    ),
                )),
                (None, None) => {}
            }
        }
    }
    if robot.self_collision() {
        let nearest = checker
            .or(own_checker.as_ref())
            .and_then(|c| c.nearest_pair(q));
        match (self_hits.first(), nearest) {
            (Some(p), _) => lines.push((
                Some(("line", HIT)),
                format!(
                    "links {} and {} in self-collision",
                    p.first + 1,
                    p.second + 1
                ),
            )),
            (None, Some(p)) => lines.push((
                None,
                format!(
                    "self-clearance {}{unit_text} (links {}, {})",
                    short(p.margin()),
                    p.first + 1,
                    p.second + 1
                ),
            )),
            (None, None) => {}
        }
    }
    if scene.is_some() {
        let goal = match scene.map(Scene::goal) {
            Some(Goal::Target(Target::Pose { position, phi })) => format!(
                "goal pose ({}, {}, {} deg)",
                short(position.x),
                short(position.y),
                short(phi.to_degrees())
            ),
            Some(Goal::Target(Target::Position(p))) => {
                format!("goal position ({}, {})", short(p.x), short(p.y))
            }
            Some(Goal::Q(_)) => "goal q (dashed)".to_string(),
            None => String::new(),
        };
        lines.push((Some(("line", GOAL)), goal));
    }
    lines.push((
        Some(("dash", REACH)),
        format!("maximum reach {}{unit_text}", short(reach)),
    ));
    let _ = writeln!(s, r#"<g id="legend" fill="black">"#);
    for (swatch, text) in lines {
        let tx = lx + 1.6 * font;
        if let Some((kind, colour)) = swatch {
            let (x0, x1, y) = (lx, lx + 1.2 * font, ly - 0.35 * font);
            let _ = match kind {
                "rect" => writeln!(
                    s,
                    r#"<rect x="{}" y="{}" width="{}" height="{}" fill="{colour}" fill-opacity="0.7"/>"#,
                    n(x0),
                    n(ly - 0.8 * font),
                    n(1.2 * font),
                    n(0.9 * font)
                ),
                "dash" => writeln!(
                    s,
                    r#"<line x1="{}" y1="{}" x2="{}" y2="{}" stroke="{colour}" stroke-width="{}" stroke-dasharray="{} {}"/>"#,
                    n(x0),
                    n(y),
                    n(x1),
                    n(y),
                    n(stroke),
                    n(2.0 * stroke),
                    n(1.5 * stroke)
                ),
                _ => writeln!(
                    s,
                    r#"<line x1="{}" y1="{}" x2="{}" y2="{}" stroke="{colour}" stroke-width="{}"/>"#,
                    n(x0),
                    n(y),
                    n(x1),
                    n(y),
                    n(stroke * 3.0)
                ),
            };
        }
        let _ = writeln!(
            s,
            r#"<text x="{}" y="{}">{}</text>"#,
            n(tx),
            n(ly),
            escape(&text)
        );
        ly += line;
    }
    let _ = writeln!(s, "</g>");
    let _ = writeln!(s, "</svg>");
    s
}

/// The robot alone, as `planar render ROBOT [--q]` draws it: at `q`, or at
/// the limit midpoints (`None`).
pub(crate) fn robot_svg(robot: &Robot, q: Option<&[f64]>, title: &str) -> String {
    match q {
        Some(q) => draw(robot, None, q, "q", title),
        None => draw(
            robot,
            None,
            &robot.mid_configuration(),
            "limit midpoints q",
            title,
        ),
    }
}

/// The robot at `q` over its polar workspace on `rays` rays (Fig. 4), as
/// `planar render ROBOT --workspace` draws it.
pub(crate) fn robot_workspace_svg(robot: &Robot, q: &[f64], rays: usize, title: &str) -> String {
    let mut svg = draw(robot, None, q, "q", title);
    let intervals = crate::render_workspace::rays(robot, rays);
    let layer = crate::render_workspace::group(robot, &intervals, robot.max_reach() / 150.0);
    let at = svg.find(WORKSPACE_ANCHOR).unwrap_or(svg.len());
    svg.insert_str(at, &layer);
    svg
}

/// A scene at its start, as `planar render SCENE` draws it (Fig. 8).
pub(crate) fn scene_svg(scene: &Scene, title: &str) -> String {
    draw(scene.robot(), Some(scene), scene.start(), "start q", title)
}

/// A scene with a planned motion (joint vectors, internal units) drawn over
/// it, as `planar render SCENE --plan` draws it (Figs. 9-11).
pub(crate) fn scene_plan_svg(scene: &Scene, qs: &[Vec<f64>], title: &str) -> String {
    let svg = draw(scene.robot(), Some(scene), scene.start(), "start q", title);
    with_plan(svg, scene.robot(), qs)
}
