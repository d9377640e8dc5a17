//! The constant-orientation workspace of three-link revolute arms against
//! an independent closed form, ray by ray and interval by interval, both
//! ways: no radius claimed that the closed form rules out, none missed.
//!
//! With the orientation fixed at phi the wrist W = P - h3 u(phi) must be
//! reached by the 2R arm of links h1, h2; its two elbow branches give
//! theta1, theta2 and theta3 = phi - b - theta1 - theta2 in closed form.
//! Along a ray the wrist runs along a line, and membership can only change
//! where one of the conditions switches: |W - B| = h1 + h2 or |h1 - h2|,
//! a joint at a limit (each a circle the wrist crosses). Those radii are the
//! roots of quadratics; between two of them membership is decided at the
//! midpoint, on a candidate by the closed form with a little slack.

use std::f64::consts::TAU;

use planar_geometry::DVec2;
use planar_kinematics::{JointKind, Robot};
use planar_workspace::{Workspace, WorkspaceOptions};

use super::config_robot;

/// Whether `theta` (mod 2 pi) fits into [lo - eps, hi + eps].
fn fits(theta: f64, lo: f64, hi: f64, eps: f64) -> bool {
    let k = ((lo - eps - theta) / TAU).ceil();
    theta + k * TAU <= hi + eps
}

struct Arm {
    b: f64,
    h: [f64; 3],
    lim: [[f64; 2]; 3],
}

impl Arm {
    fn new(robot: &Robot) -> Option<Arm> {
        if robot.dof() != 3 {
            return None;
        }
        let mut h = [0.0; 3];
        let mut lim = [[0.0; 2]; 3];
        for (k, j) in robot.joints().iter().enumerate() {
            let JointKind::Revolute { link } = j.kind() else {
                return None;
            };
            h[k] = link;
            lim[k] = [j.min(), j.max()];
        }
        Some(Arm {
            b: robot.base().angle,
            h,
            lim,
        })
    }

    /// Whether the pose (base + r u, phi) is reachable, with slack `eps`
    /// on the limits and the triangle inequality.
    fn member(&self, u: DVec2, r: f64, phi: f64, eps: f64) -> bool {
        let [a, b, c] = self.h;
        let w = r * u - c * DVec2::from_angle(phi);
        let d2 = w.length_squared();
        let cos2 = (d2 - a * a - b * b) / (2.0 * a * b);
        if !(-1.0 - eps..=1.0 + eps).contains(&cos2) {
            return false;
        }
        let t2 = cos2.clamp(-1.0, 1.0).acos();
        for t2 in [t2, -t2] {
            let t1 = w.y.atan2(w.x) - self.b - (b * t2.sin()).atan2(a + b * t2.cos());
            let t3 = phi - self.b - t1 - t2;
            let ok = [t1, t2, t3]
                .iter()
                .zip(&self.lim)
                .all(|(&t, l)| fits(t, l[0], l[1], eps));
            if ok {
                return true;
            }
        }
        false
    }

    /// The radii r >= 0 where the wrist, at r u - h3 u(phi), is at
    /// distance rho from the point `centre` (relative to the base).
    fn circle(&self, u: DVec2, phi: f64, centre: DVec2, rho: f64, out: &mut Vec<f64>) {
        let m = -self.h[2] * DVec2::from_angle(phi) - centre;
        // |r u + m| = rho: r^2 + 2 r (u.m) + |m|^2 - rho^2 = 0.
        let bq = u.dot(m);
        let disc = bq * bq - m.length_squared() + rho * rho;
        if disc < 0.0 {
            return;
        }
        for r in [-bq - disc.sqrt(), -bq + disc.sqrt()] {
            if r >= 0.0 {
                out.push(r);
            }
        }
    }

    /// The reachable intervals on the ray at `alpha` (radians, world).
    fn ray(&self, alpha: f64, phi: f64) -> Vec<[f64; 2]> {
        let [a, b, _] = self.h;
        let u = DVec2::from_angle(alpha);
        let mut radii = vec![0.0];
        self.circle(u, phi, DVec2::ZERO, a + b, &mut radii);
        self.circle(u, phi, DVec2::ZERO, (a - b).abs(), &mut radii);
        for l in self.lim[1] {
            let rho = (a * a + b * b + 2.0 * a * b * l.cos()).max(0.0).sqrt();
            self.circle(u, phi, DVec2::ZERO, rho, &mut radii);
        }
        for l in self.lim[0] {
            self.circle(u, phi, a * DVec2::from_angle(self.b + l), b, &mut radii);
        }
        for l in self.lim[2] {
            let gamma = phi - self.b - l;
            self.circle(u, phi, b * DVec2::from_angle(self.b + gamma), a, &mut radii);
        }
        radii.sort_by(f64::total_cmp);
        radii.dedup_by(|x, y| (*x - *y).abs() <= 1e-12);
        let mut out: Vec<[f64; 2]> = Vec::new();
        let mut open = false;
        for (k, &r) in radii.iter().enumerate() {
            let at = self.member(u, r, phi, 1e-9);
            let after = radii
                .get(k + 1)
                .is_some_and(|&next| self.member(u, 0.5 * (r + next), phi, 0.0));
            match (open, at || after) {
                (true, _) => {
                    if let Some(last) = out.last_mut() {
                        last[1] = r;
                    }
                }
                (false, true) => out.push([r, r]),
                (false, false) => {}
            }
            open = after;
        }
        out
    }
}

/// Compares the workspace with the closed form on `rays` rays at each of
/// `orientations` (degrees).
fn compare(name: &str, orientations: &[f64], rays: usize) {
    let robot = config_robot(name);
    let arm = Arm::new(&robot).expect("a three-link revolute arm");
    for &phi_deg in orientations {
        let phi = phi_deg.to_radians();
        let ws = Workspace::new(&robot, Some(phi), WorkspaceOptions::default());
        assert!(ws.is_exact(), "{name} at {phi_deg}");
        for k in 0..rays {
            let alpha_deg = 360.0 * k as f64 / rays as f64;
            let alpha = alpha_deg.to_radians();
            let want = arm.ray(alpha, phi);
            let got: Vec<[f64; 2]> = ws.ray(alpha).iter().map(|i| i.r).collect();
            let close = want.len() == got.len()
                && want
                    .iter()
                    .zip(&got)
                    .all(|(w, g)| (w[0] - g[0]).abs() <= 1e-6 && (w[1] - g[1]).abs() <= 1e-6);
            assert!(
                close,
                "{name} at phi = {phi_deg} deg, ray {alpha_deg} deg: closed form {want:?}, workspace {got:?}"
            );
        }
    }
}

const ORIENTATIONS: [f64; 6] = [0.0, 30.0, 90.0, -60.0, 170.0, -135.0];

#[test]
fn every_three_link_config_robot_matches_the_closed_form() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../configs/robots");
    let mut checked = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let robot = Robot::load(&path).unwrap();
        if robot.dof() != 3 {
            continue;
        }
        let name = path.file_stem().unwrap().to_str().unwrap().to_string();
        assert!(
            Arm::new(&robot).is_some(),
            "{name}: a three-link arm the closed form does not cover"
        );
        compare(&name, &ORIENTATIONS, 72);
        checked += 1;
    }
    assert!(checked >= 2, "the three-link arms of configs/");
}

/// The ray of the issue: on planar-3r at phi = 0 the ray at 117 degrees has
/// a gap of 19 cm between two intervals.
#[test]
fn planar_3r_ray_117_keeps_its_gap() {
    let robot = config_robot("planar-3r");
    let ws = Workspace::new(&robot, Some(0.0), WorkspaceOptions::default());
    let got: Vec<[f64; 2]> = ws.ray(117f64.to_radians()).iter().map(|i| i.r).collect();
    assert_eq!(got.len(), 2, "{got:?}");
    assert!((got[0][1] - 21.637104).abs() < 1e-5, "{got:?}");
    assert!((got[1][0] - 40.816334).abs() < 1e-5, "{got:?}");
}
