//! The paper's figures redrawn from our results, for `planar demo` and
//! `cargo xtask figures`: Fig. 3 (the solving process of Eq. (5)) here; the
//! workspace (Fig. 4) and the plans (Figs. 9-11) through `render`.

use std::fmt::Write as _;

use planar_geometry::DVec2;
use planar_kinematics::Robot;

use crate::svg::{Bounds, escape, n, pt};

/// An SVG page in world units (y up) around `bounds`, with a title line.
struct Page {
    body: String,
    unit: f64,
    frame: Bounds,
}

impl Page {
    fn new(bounds: Bounds) -> Page {
        let frame = bounds.padded(0.08);
        Page {
            body: String::new(),
            unit: frame.size().max_element(),
            frame,
        }
    }

    fn font(&self) -> f64 {
        self.unit / 42.0
    }

    fn stroke(&self) -> f64 {
        self.unit / 300.0
    }

    fn circle(&mut self, c: DVec2, r: f64, colour: &str, dashed: bool, label: &str) {
        let dash = if dashed {
            format!(
                r#" stroke-dasharray="{} {}""#,
                n(3.0 * self.stroke()),
                n(2.0 * self.stroke())
            )
        } else {
            String::new()
        };
        let _ = writeln!(
            self.body,
            r#"<circle cx="{}" cy="{}" r="{}" fill="none" stroke="{colour}" stroke-width="{}"{dash}><title>{}</title></circle>"#,
            n(c.x),
            n(-c.y),
            n(r),
            n(self.stroke()),
            escape(label)
        );
    }

    fn polyline(&mut self, points: &[DVec2], colour: &str, width: f64, dashed: bool) {
        let dash = if dashed {
            format!(
                r#" stroke-dasharray="{} {}""#,
                n(4.0 * self.stroke()),
                n(3.0 * self.stroke())
            )
        } else {
            String::new()
        };
        let p: Vec<String> = points.iter().map(|&c| pt(c)).collect();
        let _ = writeln!(
            self.body,
            r#"<polyline points="{}" fill="none" stroke="{colour}" stroke-width="{}" stroke-linejoin="round" stroke-linecap="round"{dash}/>"#,
            p.join(" "),
            n(width * self.stroke())
        );
    }

    fn dot(&mut self, c: DVec2, colour: &str, label: &str) {
        let r = 0.35 * self.font();
        let _ = writeln!(
            self.body,
            r#"<circle cx="{}" cy="{}" r="{}" fill="{colour}"/>"#,
            n(c.x),
            n(-c.y),
            n(r)
        );
        if !label.is_empty() {
            let _ = writeln!(
                self.body,
                r#"<text x="{}" y="{}" fill="{colour}">{}</text>"#,
                n(c.x + 0.6 * self.font()),
                n(-c.y - 0.6 * self.font()),
                escape(label)
            );
        }
    }

    fn text(&mut self, at: DVec2, colour: &str, label: &str) {
        let _ = writeln!(
            self.body,
            r#"<text x="{}" y="{}" fill="{colour}">{}</text>"#,
            n(at.x),
            n(-at.y),
            escape(label)
        );
    }

    /// The finished SVG, with `lines` of legend text at the top left.
    fn finish(self, title: &str, lines: &[(&str, String)]) -> String {
        let size = self.frame.size();
        let font = self.font();
        let legend_height = (lines.len() as f64 + 1.5) * 1.4 * font;
        let (vx, vy) = (self.frame.min.x, -self.frame.max.y - legend_height);
        let (vw, vh) = (size.x, size.y + legend_height);
        let mut s = crate::svg::open([vx, vy, vw, vh], 900.0, font, title);
        let _ = writeln!(
            s,
            r#"<text x="{}" y="{}" font-weight="bold">{}</text>"#,
            n(vx + font),
            n(vy + 1.4 * font),
            escape(title)
        );
        for (i, (colour, line)) in lines.iter().enumerate() {
            let _ = writeln!(
                s,
                r#"<text x="{}" y="{}" fill="{colour}">{}</text>"#,
                n(vx + font),
                n(vy + (i as f64 + 2.4) * 1.4 * font),
                escape(line)
            );
        }
        s.push_str(&self.body);
        s.push_str("</svg>\n");
        s
    }
}

const ARM: &str = "#1f5fbf";
const PAPER: &str = "#d62728";
const INITIAL: &str = "#9a9a9a";
const ROUND: &str = "#2ca02c";
const TARGET: &str = "#000000";

/// Fig. 3 redrawn: the initial configuration, the wrist point j5' fixed by
/// the posture, the target vector O j5', the construction circles (Rounds
/// 1-3) at our solution's joint centres, our solution, and the paper's
/// Table 2 arm, which misses the target. `q`, `table2` in internal units;
/// `target` = (position, phi radians).
pub(crate) fn ik_process(robot: &Robot, q: &[f64], table2: &[f64], target: (DVec2, f64)) -> String {
    let (p, phi) = target;
    let initial = robot.joint_centres(&vec![0.0; robot.dof()]);
    let ours = robot.joint_centres(q);
    let paper = robot.joint_centres(table2);
    let h: Vec<f64> = robot.joints().iter().map(|j| j.max_h()).collect();
    let wrist = p - h[h.len() - 1] * DVec2::from_angle(phi);
    let mut b = Bounds::new();
    for c in initial.iter().chain(&ours).chain(&paper) {
        b.add(*c);
    }
    if ours.len() > 3 {
        b.add_circle(ours[1], h[1]);
    }
    let mut page = Page::new(b);
    let origin = robot.base().translation;
    page.polyline(&[origin, wrist], TARGET, 0.6, true);
    page.polyline(&initial, INITIAL, 2.0, false);
    if ours.len() >= 5 {
        // Round 1: centre j2'', radius |j2 j3|; Round 2: centre j5', radius
        // |j5 j4|; Round 3: centre j3'', radius |j3 j4|.
        page.circle(ours[1], h[1], ROUND, true, "Round 1");
        let k = ours.len() - 2;
        page.circle(ours[k], h[k - 1], ROUND, true, "Round 2");
        page.circle(ours[2], h[2], ROUND, true, "Round 3");
    }
    page.polyline(&paper, PAPER, 2.0, true);
    page.polyline(&ours, ARM, 3.0, false);
    for (i, c) in ours.iter().enumerate().take(ours.len() - 1) {
        page.dot(*c, ARM, &format!("j{}''", i + 1));
    }
    page.dot(wrist, TARGET, "j5'");
    page.dot(p, TARGET, "P");
    let tip = p + 0.06 * page.unit * DVec2::from_angle(phi);
    page.polyline(&[p, tip], TARGET, 1.5, false);
    page.text(origin - DVec2::new(0.0, page.font() * 1.5), TARGET, "O");
    let deg = |v: &[f64]| {
        robot
            .q_to_file_units(v)
            .iter()
            .map(|x| format!("{:.2}", if x.abs() < 0.005 { 0.0 } else { *x }))
            .collect::<Vec<_>>()
            .join(", ")
    };
    page.finish(
        "Fig. 3 redrawn: solving Eq. (5) by vector projection",
        &[
            (INITIAL, "grey: initial configuration j1..j5 (q = 0)".into()),
            (ARM, format!("blue: our solution, q = [{}] deg", deg(q))),
            (
                PAPER,
                format!("red dashed: the paper's Table 2, q = [{}] deg", deg(table2)),
            ),
            (
                ROUND,
                "green dashed: Rounds 1-3 of step 3) at our joint centres".into(),
            ),
            (
                TARGET,
                format!(
                    "P = ({:.4}, {:.4}), phi = {:.1} deg; j5' fixed by the posture",
                    p.x,
                    p.y,
                    phi.to_degrees()
                ),
            ),
        ],
    )
}
