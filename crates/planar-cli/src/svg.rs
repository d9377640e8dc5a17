//! Writing SVG by hand, deterministically: every number in fixed precision
//! (three decimals, trailing zeros trimmed, no `-0`), y flipped so that the
//! world's y axis points up on the page, elements in a fixed order.

use std::fmt::Write as _;

use planar_collision::{Piece, SafetyZone};
use planar_geometry::{DVec2, Polygon};

/// A number in fixed precision: three decimals, trailing zeros trimmed.
pub(crate) fn n(value: f64) -> String {
    let s = format!("{value:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    match s {
        "-0" | "" => "0".to_string(),
        _ => s.to_string(),
    }
}

/// A world point as SVG coordinates `x,y` (y flipped).
pub(crate) fn pt(p: DVec2) -> String {
    format!("{},{}", n(p.x), n(-p.y))
}

/// The opening of an SVG picture: the `<svg>` element with the viewBox
/// `view` = [x, y, width, height] (page coordinates, y down) shown
/// `px_width` pixels wide, the `<title>` and a white background.
pub(crate) fn open(view: [f64; 4], px_width: f64, font: f64, title: &str) -> String {
    let [vx, vy, vw, vh] = view;
    let px_height = (px_width * vh / vw).round();
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="{} {} {} {}" width="{}" height="{}" font-family="sans-serif" font-size="{}">"#,
        n(vx),
        n(vy),
        n(vw),
        n(vh),
        n(px_width),
        n(px_height),
        n(font)
    );
    let _ = writeln!(s, "<title>{}</title>", escape(title));
    let _ = writeln!(
        s,
        r#"<rect x="{}" y="{}" width="{}" height="{}" fill="white"/>"#,
        n(vx),
        n(vy),
        n(vw),
        n(vh)
    );
    s
}

/// Text escaped for SVG content and attributes: the markup characters as
/// entities, and the characters XML 1.0 forbids even as references (the C0
/// controls but tab, newline and carriage return; U+FFFE, U+FFFF) replaced
/// by U+FFFD, so that any text (a robot's free-text name) gives valid SVG.
pub(crate) fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\t' | '\n' | '\r' => out.push(c),
            c if c < ' ' || c == '\u{fffe}' || c == '\u{ffff}' => out.push('\u{fffd}'),
            c => out.push(c),
        }
    }
    out
}

/// A polygon's `points` attribute.
pub(crate) fn polygon_points(polygon: &Polygon) -> String {
    polygon
        .vertices()
        .iter()
        .map(|&v| pt(v))
        .collect::<Vec<_>>()
        .join(" ")
}

/// Path data for a safety zone: one closed subpath per loop, arcs as SVG
/// arcs (exact), to be filled with `fill-rule="evenodd"` so holes stay
/// open.
pub(crate) fn zone_path(zone: &SafetyZone) -> String {
    let mut d = String::new();
    for l in zone.loops() {
        let Some(first) = l.vertices.first() else {
            continue;
        };
        let _ = write!(d, "M{}", pt(first.point));
        for piece in l.pieces() {
            match piece {
                Piece::Line { to } => {
                    let _ = write!(d, " L{}", pt(to));
                }
                Piece::Arc {
                    to, radius, sweep, ..
                } => {
                    // SVG's sweep flag 1 runs towards positive page angles,
                    // which (y flipped) are negative world angles: a
                    // counter-clockwise world arc has flag 0.
                    let large = u8::from(sweep.abs() > core::f64::consts::PI);
                    let flag = u8::from(sweep < 0.0);
                    let _ = write!(
                        d,
                        " A{} {} 0 {large} {flag} {}",
                        n(radius),
                        n(radius),
                        pt(to)
                    );
                }
            }
        }
        d.push_str(" Z ");
    }
    d.trim_end().to_string()
}

/// The axis-aligned box of the drawing, in world units.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Bounds {
    pub(crate) min: DVec2,
    pub(crate) max: DVec2,
}

impl Bounds {
    pub(crate) fn new() -> Bounds {
        Bounds {
            min: DVec2::splat(f64::INFINITY),
            max: DVec2::splat(f64::NEG_INFINITY),
        }
    }

    pub(crate) fn add(&mut self, p: DVec2) {
        if p.is_finite() {
            self.min = self.min.min(p);
            self.max = self.max.max(p);
        }
    }

    pub(crate) fn add_circle(&mut self, centre: DVec2, radius: f64) {
        self.add(centre - DVec2::splat(radius));
        self.add(centre + DVec2::splat(radius));
    }

    /// The box widened by `fraction` of its larger side on every side
    /// (never empty: at least 1 unit across).
    pub(crate) fn padded(&self, fraction: f64) -> Bounds {
        let (min, max) = if self.min.x <= self.max.x {
            (self.min, self.max)
        } else {
            (DVec2::splat(-1.0), DVec2::splat(1.0))
        };
        let size = (max - min).max_element().max(1e-9);
        let pad = DVec2::splat(fraction * size);
        Bounds {
            min: min - pad,
            max: max + pad,
        }
    }

    pub(crate) fn size(&self) -> DVec2 {
        self.max - self.min
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_fixed_and_trimmed() {
        assert_eq!(n(1.0), "1");
        assert_eq!(n(-0.0001), "0");
        assert_eq!(n(2.5), "2.5");
        assert_eq!(n(1.23456), "1.235");
        assert_eq!(n(-12.3), "-12.3");
        assert_eq!(n(100.0), "100");
        assert_eq!(pt(DVec2::new(1.0, 2.0)), "1,-2");
    }

    #[test]
    fn escape_keeps_svg_valid() {
        assert_eq!(escape("a<b>&\"c\""), "a&lt;b&gt;&amp;&quot;c&quot;");
        assert_eq!(
            escape("x\0y\u{1}z\u{1f}\t\n\r"),
            "x\u{fffd}y\u{fffd}z\u{fffd}\t\n\r"
        );
        assert_eq!(escape("\u{ffff}é"), "\u{fffd}é");
    }
}
