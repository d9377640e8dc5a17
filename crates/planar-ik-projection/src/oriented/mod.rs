//! The boundary curves of the constant-orientation workspace W_phi, reduced
//! to those of position workspaces of sub-chains.
//!
//! # The argument
//! The orientation c_n = b + (sum of the revolute angles) + (the prismatic
//! joints' fixed angles) is linear in q, so W_phi is the image of the slice
//! {q in Q : c_n(q) = phi} of the joint box. A point e(q) of the slice is
//! interior to W_phi when the moves that stay in the slice (free joints,
//! the free revolute angles summing to zero, one-sided moves at limits)
//! reach every direction; so the preimages of a boundary point are
//! *critical*: the free revolute centres lie on one line L and the free
//! slides are perpendicular to L (the image of the moves in the slice has
//! rank <= 1). Sort them by the last free revolute joint t, the *turning*
//! joint, which takes up the orientation:
//! - **Joints after t** are revolute joints at a limit, prismatic joints at
//!   a limit, or free slides. With their angles fixed and c_n = phi, the
//!   orientation of every frame after t is known, so they add a fixed
//!   vector to p_t (the *tail*), plus s w for a free slide of world
//!   direction w.
//! - **Joints before t** (the sub-chain 1..t-1, whose end is p_t) have their
//!   free revolute centres and p_t on L and their free slides perpendicular
//!   to L: a critical configuration of the sub-chain's position map
//!   ([`BoundaryCurves`] of joints 1..t-1), or a *corner* (every joint at
//!   a limit).
//! - **Candidates.** Without a free slide in the tail the end runs along a
//!   sub-chain curve translated by the tail, or sits at a corner plus the
//!   tail. With one, the slide's direction w must be perpendicular to L,
//!   i.e. parallel to the sub-chain curve's tangent: the end runs along a
//!   segment from a point of a sub-chain curve with tangent parallel to w
//!   (`BoundaryCurves::tangent_points`), or from a corner. Two free slides
//!   in the tail are parallel; their segment is the union of those with
//!   one of them free and the other at a limit, so one free slide at a time
//!   suffices.
//! - **No turning joint** (every revolute joint at a limit, their sum
//!   meeting phi): the tail is the whole chain, and its corners and slides
//!   are the candidates.
//!
//! The sub-chain's sign tests (first and second order) stay valid: the
//! sub-chain's moves, with t taking up their turn, move the end exactly as
//! they move p_t, since the tail keeps its orientation. Where t itself sits
//! at a limit the configuration is listed again with t in the tail, under
//! the next turning joint below it (or none).
//!
//! Each candidate's witness is the full joint vector: the sub-chain's
//! configuration, the turning angle theta_t = c_t - c_{t-1} fitted into
//! t's limits (revolute sub-chain joints whose centre is on p_t turn
//! without moving it and share that work), and the tail's values.
//!
//! The work is bounded: the sub-chain enumerations share one visit budget,
//! and the corners, tails and the per-ray work have budgets of their own;
//! past any of them the reduction reports itself incomplete and the caller
//! falls back to the sampled search.

use std::f64::consts::TAU;
use std::ops::ControlFlow;
use std::sync::Arc;

use planar_geometry::{DVec2, wrap_angle};
use planar_kinematics::{Joint, JointKind, Robot};

use crate::boundary::{
    BoundaryCurves, Candidate, MAX_JOINTS, OVERHEAD, POSITION_EPS, WORK_BUDGET, ZERO_LENGTH,
};

/// Memory the corners, tails, points and slides may take in all, in 8-byte
/// words: each costs its joint values plus [`OVERHEAD`] (some 64 MB).
mod families;
use families::*;

const ITEM_BUDGET: usize = 1 << 23;

/// Most family-crossing tests one ray may cost (time per ray).
const RAY_WORK_BUDGET: usize = 1 << 21;

/// Angular tolerance of the fits, radians.
const ANGLE_EPS: f64 = 1e-12;

/// The joints after the turning one in one assignment: their values, the
/// orientation after the turning joint, and the vector from the turning
/// joint's centre to the end (a free slide at its minimum).
#[derive(Debug, Clone)]
struct Tail {
    /// Orientation after the turning joint (before the tail's first joint).
    c: f64,
    /// From the turning joint's centre (or the base, with no turning joint)
    /// to the end, the turning joint's own link included.
    shift: DVec2,
    /// The tail's joint values, base to tip.
    q: Arc<[f64]>,
    /// A free slide: its index in `q`, world direction and stroke.
    slide: Option<(usize, DVec2, f64)>,
}

/// A corner of a sub-chain: every joint at a limit.
#[derive(Debug, Clone)]
struct Corner {
    /// The sub-chain's end (the turning joint's centre), world.
    end: DVec2,
    /// Orientation at the sub-chain's end.
    c: f64,
    q: Vec<f64>,
}

/// One level: turning joint `t`, its sub-chain's curves and the tails
/// without a free slide.
#[derive(Debug, Clone)]
struct Level {
    t: usize,
    /// The sub-chain of joints 0..t and its curves (`None` for t = 0),
    /// shared with the [`OrientedFamilies`] they came from.
    sub: Option<Arc<(Robot, BoundaryCurves)>>,
    tails: Vec<Tail>,
    /// The sub-chain's corner ends, sorted by x (the lean curves' corner
    /// points are these plus a tail's shift).
    corner_ends: Arc<[DVec2]>,
}

/// What a level keeps whatever the orientation: the turning joint, the
/// sub-chain's curves and its corners.
#[derive(Debug, Clone)]
struct BaseLevel {
    t: usize,
    sub: Option<Arc<(Robot, BoundaryCurves)>>,
    corners: Vec<Corner>,
    /// The corners' ends, sorted by x.
    corner_ends: Arc<[DVec2]>,
    /// The tails of the joints after t at orientation 0 (`None` past the
    /// item budget): at phi each is turned by phi, for the lean curves.
    tails0: Option<Vec<Tail>>,
}

/// The part of the reduction that does not depend on the orientation: the
/// sub-chains' position boundary curves and corners, one level per free
/// revolute joint. Built once per robot ([`OrientedFamilies::new`]); the
/// curves at an orientation follow from it ([`OrientedFamilies::at`]) for
/// the cost of the tails alone.
#[derive(Debug, Clone)]
pub struct OrientedFamilies {
    levels: Vec<BaseLevel>,
    complete: bool,
    /// Length scale of the tolerances.
    scale: f64,
    /// What is left of the visit and item budgets.
    visits: usize,
    items: usize,
    /// The tails of the whole chain (no turning joint) at orientation 0:
    /// their end orientations, wrapped and sorted, and what they cost in
    /// items (`None` past the item budget). At phi such a tail counts only
    /// where its orientation turned by phi meets the base's, so
    /// [`OrientedCurves::build`] enumerates them only where one may.
    whole0: Option<(Vec<f64>, usize)>,
}

/// A boundary segment: the end at `start + s dir`, s in [0, len], with
/// `q[joint] = lo + s`.
#[derive(Debug, Clone)]
struct Slide {
    start: DVec2,
    dir: DVec2,
    len: f64,
    joint: usize,
    lo: f64,
    q: Vec<f64>,
}

/// The boundary curves of the workspace of a robot at one orientation
/// (see the module docs): every point of the boundary of the
/// constant-orientation workspace lies on them.
#[derive(Debug, Clone)]
pub struct OrientedCurves {
    levels: Vec<Level>,
    /// Isolated candidates: corners with a fixed tail (a workspace can be a
    /// single point), world.
    points: Vec<(DVec2, Vec<f64>)>,
    slides: Vec<Slide>,
    complete: bool,
    /// Length scale of the tolerances.
    scale: f64,
    /// Lean: the corner points of the levels (each sub-chain corner plus
    /// a tail without a free slide) are not listed with their joint
    /// vectors but kept as the levels' `corner_ends` and tails (see
    /// [`OrientedFamilies::at_lean`]).
    lean: bool,
}

/// The end orientation of `robot` at `q`, radians: exactly
/// `robot.fk(q).angle` (the same sum in the same order), without the
/// positions' sines and cosines.
fn end_angle(robot: &Robot, q: &[f64]) -> f64 {
    let mut c = robot.base().angle;
    for (joint, &v) in robot.joints().iter().zip(q) {
        c += joint.theta(v);
    }
    c
}

impl OrientedCurves {
    /// The reduction for `robot` at orientation `phi` (radians).
    pub fn new(robot: &Robot, phi: f64) -> OrientedCurves {
        OrientedFamilies::new(robot).at(robot, phi)
    }

    /// Fills the levels, points and slides; `None` past a budget.
    fn build(&mut self, families: &OrientedFamilies, robot: &Robot, phi: f64) -> Option<()> {
        let joints = robot.joints();
        let base = robot.base();
        let mut visits = families.visits;
        let mut items = families.items;
        let mut work = 0usize;
        for base_level in &families.levels {
            let t = base_level.t;
            let mut level = Level {
                t,
                sub: base_level.sub.clone(),
                tails: Vec::new(),
                corner_ends: base_level.corner_ends.clone(),
            };
            let found = match (&base_level.tails0, self.lean) {
                (Some(tails0), true) => {
                    // Turned by phi: the tail's frames all turn with the
                    // end (c - phi and the shift in the end's frame do not
                    // depend on phi). The items are charged as if built.
                    let rot = DVec2::from_angle(phi);
                    let mut out = Vec::with_capacity(tails0.len());
                    for tail in tails0 {
                        items = items.checked_sub(tail.q.len() + OVERHEAD)?;
                        out.push(Tail {
                            c: tail.c + phi,
                            shift: rot.rotate(tail.shift),
                            q: tail.q.clone(),
                            slide: tail.slide.map(|(k, dir, len)| (k, rot.rotate(dir), len)),
                        });
                    }
                    out
                }
                _ => tails(joints, t + 1, phi, &mut items)?,
            };
            for tail in found {
                self.add_tail(
                    robot,
                    &mut level,
                    &base_level.corners,
                    tail,
                    &mut items,
                    &mut visits,
                )?;
            }
            let count = level.sub.as_ref().map_or(0, |s| s.1.len());
            work = work.saturating_add(level.tails.len().saturating_mul(count));
            if work > RAY_WORK_BUDGET {
                return None;
            }
            self.levels.push(level);
        }
        // No turning joint: every revolute joint at a limit, their sum
        // meeting phi. Where none can (the common case: phi is not one of
        // the finitely many limit sums), the enumeration is skipped and
        // only its items charged, so the budget ends as it did.
        let whole = match families.whole_may_meet(phi, base.angle) {
            Some((false, cost)) => {
                items = items.checked_sub(cost)?;
                Vec::new()
            }
            _ => tails(joints, 0, phi, &mut items)?,
        };
        for tail in whole {
            if wrap_angle(tail.c - base.angle).abs() > ANGLE_EPS {
                continue;
            }
            let start = base.translation + tail.shift;
            self.push_item(start, tail.q.to_vec(), tail.slide, &mut items)?;
        }
        if self.points.len() + self.slides.len() > RAY_WORK_BUDGET {
            return None;
        }
        Some(())
    }

    /// A corner or slide whose end (at the slide's minimum) is `start`.
    fn push_item(
        &mut self,
        start: DVec2,
        q: Vec<f64>,
        slide: Option<(usize, DVec2, f64)>,
        items: &mut usize,
    ) -> Option<()> {
        *items = items.checked_sub(q.len() + OVERHEAD)?;
        match slide {
            None => self.points.push((start, q)),
            Some((joint, dir, len)) => {
                let lo = q[joint];
                self.slides.push(Slide {
                    start,
                    dir,
                    len,
                    joint,
                    lo,
                    q,
                });
            }
        }
        Some(())
    }

    /// Adds the candidates of one tail at `level`: its corners and, with a
    /// free slide, the slides from the sub-chain's tangent points; without
    /// one, the tail itself (the sub-chain curves are met per ray).
    fn add_tail(
        &mut self,
        robot: &Robot,
        level: &mut Level,
        sub_corners: &[Corner],
        tail: Tail,
        items: &mut usize,
        visits: &mut usize,
    ) -> Option<()> {
        let turning = robot.joints()[level.t];
        let JointKind::Revolute { link } = turning.kind() else {
            return Some(());
        };
        let shift = tail.shift + link * DVec2::from_angle(tail.c);
        // The slide's index among all joints.
        let slide = tail.slide.map(|(k, dir, len)| (level.t + 1 + k, dir, len));
        if !self.lean || slide.is_some() {
            for corner in sub_corners {
                if let Some(q) = self.turn(robot, level, &corner.q, corner.c, &tail) {
                    self.push_item(corner.end + shift, q, slide, items)?;
                }
            }
        }
        if let Some((_, dir, _)) = slide {
            if let Some(found) = &level.sub {
                let (sub, curves) = &**found;
                *visits = visits.checked_sub(curves.len())?;
                for (end, q_sub) in curves.tangent_points(sub, dir) {
                    let c = sub.fk(&q_sub).angle;
                    if let Some(q) = self.turn(robot, level, &q_sub, c, &tail) {
                        self.push_item(end + shift, q, slide, items)?;
                    }
                }
            }
        } else {
            *items = items.checked_sub(tail.q.len() + OVERHEAD)?;
            level.tails.push(Tail { shift, ..tail });
        }
        Some(())
    }

    /// The full joint vector from a sub-chain configuration `q_sub` (its
    /// end orientation `c_sub`), the turning joint of `level` turned to
    /// meet the tail's orientation, and the tail; `None` when the turning
    /// joint's limits do not allow it. Revolute sub-chain joints whose
    /// centre is on the sub-chain's end turn without moving it: they share
    /// the turning joint's work (from their minima).
    fn turn(
        &self,
        robot: &Robot,
        level: &Level,
        q_sub: &[f64],
        c_sub: f64,
        tail: &Tail,
    ) -> Option<Vec<f64>> {
        let turning = robot.joints()[level.t];
        let mut q = q_sub.to_vec();
        let mut spare = 0.0;
        let mut idle = Vec::new();
        let mut before = c_sub;
        if let Some(found) = &level.sub {
            let sub = &found.0;
            let centres = sub.joint_centres(&q);
            let end = centres[level.t];
            let eps = ZERO_LENGTH * self.scale;
            for (j, joint) in sub.joints().iter().enumerate() {
                if joint.is_revolute()
                    && joint.min() < joint.max()
                    && centres[j].distance(end) <= eps
                {
                    spare += joint.max() - joint.min();
                    before += joint.min() - q[j];
                    q[j] = joint.min();
                    idle.push(j);
                }
            }
        }
        let theta = tail.c - before;
        let k = ((turning.min() - ANGLE_EPS - theta) / TAU).ceil();
        let mut t = theta + k * TAU;
        if !t.is_finite() || t > turning.max() + spare + ANGLE_EPS {
            return None;
        }
        let mut extra = (t - turning.max()).max(0.0);
        t = t.clamp(turning.min(), turning.max());
        for j in idle {
            let joint = robot.joints()[j];
            let add = extra.clamp(0.0, joint.max() - joint.min());
            q[j] = joint.min() + add;
            extra -= add;
        }
        q.push(t);
        q.extend_from_slice(&tail.q);
        Some(q)
    }

    /// Whether the candidates are a proof (see the module docs).
    pub fn is_complete(&self) -> bool {
        self.complete
    }

    /// Whether some curve may pass within `margin` of `point`: a
    /// conservative test (see [`BoundaryCurves::near`]; orientation fits
    /// are not checked), so `false` proves that the disc of radius
    /// `margin` about `point` holds no boundary point of the workspace at
    /// this orientation.
    pub fn near(&self, point: DVec2, margin: f64) -> bool {
        let m = margin + POSITION_EPS * self.scale;
        let levels = self.levels.iter().any(|level| {
            let Some(found) = &level.sub else {
                return false;
            };
            let (sub, curves) = &**found;
            level
                .tails
                .iter()
                .any(|tail| curves.near(sub, point - tail.shift, margin))
        });
        let corners = self.lean
            && self.levels.iter().any(|level| {
                let ends = &level.corner_ends;
                level.tails.iter().any(|tail| {
                    let p = point - tail.shift;
                    let from = ends.partition_point(|e| e.x < p.x - m);
                    ends[from..]
                        .iter()
                        .take_while(|e| e.x <= p.x + m)
                        .any(|e| e.distance(p) <= m)
                })
            });
        levels
            || corners
            || self.points.iter().any(|(at, _)| at.distance(point) <= m)
            || self.slides.iter().any(|slide| {
                let s = (point - slide.start).dot(slide.dir).clamp(0.0, slide.len);
                (slide.start + s * slide.dir).distance(point) <= m
            })
    }

    /// The crossings, at r >= 0, of the ray from `origin` along `u` with the
    /// boundary curves of the workspace, each with a full joint vector
    /// reaching it at the orientation.
    pub fn on_ray(&self, robot: &Robot, origin: DVec2, u: DVec2) -> Vec<Candidate> {
        self.on_segment(robot, origin, u, f64::INFINITY)
    }

    /// As [`OrientedCurves::on_ray`], the crossings at r <= `len` only (up
    /// to the rounding allowance of [`POSITION_EPS`] of the scale).
    pub fn on_segment(&self, robot: &Robot, origin: DVec2, u: DVec2, len: f64) -> Vec<Candidate> {
        let mut out = Vec::new();
        let _ = self.crossings(robot, origin, u, len, &mut |c| {
            out.push(c);
            ControlFlow::Continue(())
        });
        out
    }

    /// Whether the segment from `origin` to `origin + len u` meets a curve
    /// (a crossing [`OrientedCurves::on_segment`] would report): stops at
    /// the first.
    pub fn meets_segment(&self, robot: &Robot, origin: DVec2, u: DVec2, len: f64) -> bool {
        self.crossings(robot, origin, u, len, &mut |_| ControlFlow::Break(()))
            .is_break()
    }

    /// Hands every crossing of the segment to `visit` until it breaks (the
    /// result says whether it did).
    pub fn crossings(
        &self,
        robot: &Robot,
        origin: DVec2,
        u: DVec2,
        len: f64,
        visit: &mut dyn FnMut(Candidate) -> ControlFlow<()>,
    ) -> ControlFlow<()> {
        let eps = POSITION_EPS * self.scale;
        let r_max = len + eps;
        for level in &self.levels {
            let Some(found) = &level.sub else {
                continue;
            };
            let (sub, curves) = &**found;
            for tail in &level.tails {
                curves.crossings(sub, origin - tail.shift, u, len, &mut |found| {
                    let c = end_angle(sub, &found.q);
                    match self.turn(robot, level, &found.q, c, tail) {
                        Some(q) => visit(Candidate { r: found.r, q }),
                        None => ControlFlow::Continue(()),
                    }
                })?;
            }
        }
        for (at, q) in &self.points {
            let m = *at - origin;
            if m.perp_dot(u).abs() <= eps && m.dot(u) >= -eps && m.dot(u) <= r_max {
                visit(Candidate {
                    r: m.dot(u).max(0.0),
                    q: q.clone(),
                })?;
            }
        }
        for slide in &self.slides {
            // start + s dir = origin + r u.
            let m = origin - slide.start;
            let det = slide.dir.perp_dot(u);
            let mut hits: [Option<f64>; 2] = [None, None];
            let mut along = false;
            if det.abs() <= ANGLE_EPS {
                if m.perp_dot(u).abs() <= eps {
                    hits = [Some(0.0), Some(slide.len)];
                    // Along the ray: reported by its ends when it overlaps
                    // the piece asked for, even an end beyond `len`.
                    let ends =
                        [0.0, slide.len].map(|s| (slide.start + s * slide.dir - origin).dot(u));
                    along = ends[0].max(ends[1]) >= -eps && ends[0].min(ends[1]) <= r_max;
                    if !along {
                        hits = [None, None];
                    }
                }
            } else {
                let s = m.perp_dot(u) / det;
                if s >= -eps && s <= slide.len + eps {
                    hits[0] = Some(s.clamp(0.0, slide.len));
                }
            }
            for s in hits.into_iter().flatten() {
                let x = slide.start + s * slide.dir;
                let r = (x - origin).dot(u);
                if r < -eps || (r > r_max && !along) || (x - origin).perp_dot(u).abs() > 1e4 * eps {
                    continue;
                }
                let mut q = slide.q.clone();
                q[slide.joint] = slide.lo + s;
                visit(Candidate { r: r.max(0.0), q })?;
            }
        }
        ControlFlow::Continue(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use planar_geometry::Transform2;

    fn check(robot: &Robot, phi: f64, alpha: f64, want: &[f64]) {
        let curves = OrientedCurves::new(robot, phi);
        assert!(curves.is_complete());
        let u = DVec2::from_angle(alpha);
        let found = curves.on_ray(robot, robot.base().translation, u);
        for c in &found {
            assert!(robot.within_limits(&c.q, 0.0), "{c:?}");
            let end = robot.fk(&c.q);
            let x = robot.base().translation + c.r * u;
            assert!(end.translation.distance(x) < 1e-9, "{c:?}");
            assert!(wrap_angle(end.angle - phi).abs() < 1e-9, "{c:?}");
        }
        for r in want {
            assert!(
                found.iter().any(|c| (c.r - r).abs() < 1e-12),
                "r = {r} not among {found:?}"
            );
        }
    }

    /// The skip of the whole chain's tails in [`OrientedCurves::build`]:
    /// where a tail ends at the base's orientation the walk runs (and
    /// keeps it), elsewhere nothing is lost, and the items charged are
    /// the walk's.
    #[test]
    fn the_whole_chain_tails_are_skipped_only_where_none_counts() {
        let robot = Robot::new(
            "mixed",
            Transform2::new(0.4, DVec2::new(1.0, -2.0)),
            vec![
                Joint::revolute_deg(1.0, [-30.0, 60.0]).unwrap(),
                Joint::prismatic_deg(25.0, [0.5, 1.5]).unwrap(),
                Joint::revolute_deg(0.7, [-45.0, 20.0]).unwrap(),
                Joint::revolute_deg(0.3, [10.0, 170.0]).unwrap(),
            ],
        )
        .unwrap();
        let families = OrientedFamilies::new(&robot);
        assert!(families.is_complete());
        let base = robot.base().angle;
        let sums: Vec<f64> = [-30.0f64, 60.0]
            .iter()
            .flat_map(|a| [-45.0f64, 20.0].map(|b| a + b))
            .flat_map(|ab| [10.0f64, 170.0].map(|c| (ab + c + 25.0).to_radians()))
            .collect();
        let mut phis: Vec<f64> = sums
            .iter()
            .flat_map(|s| [base + s, base + s + 1e-7, base + s - 1e-7])
            .collect();
        phis.extend((0..50).map(|k| -3.0 + 0.123 * f64::from(k)));
        let mut kept = 0;
        for phi in phis {
            let mut items = ITEM_BUDGET;
            let walked = tails(robot.joints(), 0, phi, &mut items).unwrap();
            let counts = walked
                .iter()
                .any(|t| wrap_angle(t.c - base).abs() <= ANGLE_EPS);
            let (meets, cost) = families.whole_may_meet(phi, base).unwrap();
            assert_eq!(meets, counts, "phi {phi}");
            assert_eq!(cost, ITEM_BUDGET - items);
            kept += usize::from(counts);
        }
        assert_eq!(kept, sums.len());
    }

    #[test]
    fn a_point_workspace_is_found() {
        // The end is 0.5 from the base at the orientation: one point.
        let robot = Robot::new(
            "point",
            Transform2::new(0.0, DVec2::new(3.0, -2.0)),
            vec![
                Joint::revolute_deg(0.0, [0.0, 236.0]).unwrap(),
                Joint::revolute_deg(0.5, [0.0, 123.0]).unwrap(),
            ],
        )
        .unwrap();
        check(&robot, 2.611, 2.611, &[0.5]);
    }

    #[test]
    fn a_fixed_slide_and_a_link_make_a_point() {
        let robot = Robot::new(
            "point",
            Transform2::IDENTITY,
            vec![
                Joint::prismatic_deg(0.0, [0.0, 0.0]).unwrap(),
                Joint::revolute_deg(5.0, [-90.0, 90.0]).unwrap(),
            ],
        )
        .unwrap();
        check(&robot, 0.0, 0.0, &[5.0]);
    }

    #[test]
    fn a_slide_and_a_link_make_a_segment() {
        let robot = Robot::new(
            "segment",
            Transform2::IDENTITY,
            vec![
                Joint::prismatic_deg(0.0, [0.0, 10.0]).unwrap(),
                Joint::revolute_deg(5.0, [-90.0, 90.0]).unwrap(),
            ],
        )
        .unwrap();
        check(&robot, 0.0, 0.0, &[5.0, 15.0]);
        // Across it at 45 degrees from (10, 0) down: the ray from the base
        // at atan(4/10) meets it... the segment lies on the x axis, so a
        // ray off the axis meets it only at the base side: none.
        let robot_up = Robot::new(
            "segment",
            Transform2::IDENTITY,
            vec![
                Joint::revolute_deg(0.0, [-10.0, 10.0]).unwrap(),
                Joint::prismatic_deg(90.0, [0.0, 10.0]).unwrap(),
                Joint::revolute_deg(5.0, [-90.0, 90.0]).unwrap(),
            ],
        )
        .unwrap();
        // phi = 0 needs theta1 + 90 + theta3 = 0: theta1 in [-10, 10] and
        // theta3 = -90 - theta1 in [-90, 90] leaves theta1 in [-10, 0].
        check(&robot_up, 0.0, 90f64.to_radians(), &[]);
    }

    #[test]
    fn a_slide_after_the_turning_joint_bounds_the_workspace() {
        // R (turning, link 0), P (free slide), R at a limit: the end runs
        // along segments from the base.
        let robot = Robot::new(
            "rpr",
            Transform2::IDENTITY,
            vec![
                Joint::revolute_deg(0.0, [-45.0, 45.0]).unwrap(),
                Joint::prismatic_deg(0.0, [2.0, 6.0]).unwrap(),
                Joint::revolute_deg(1.0, [-30.0, 30.0]).unwrap(),
            ],
        )
        .unwrap();
        // At phi = 0 with theta3 = 30: theta1 = -30, the slide runs along
        // -30 degrees from 2 to 6, then the link adds u(0).
        let curves = OrientedCurves::new(&robot, 0.0);
        assert!(curves.is_complete());
        assert!(!curves.slides.is_empty());
    }
}
