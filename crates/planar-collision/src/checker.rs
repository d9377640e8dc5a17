//! Arm interference: which links of a configuration come within the safety
//! distance of which obstacle, judged link by link from the base, and (with
//! self-collision) which links come too close to each other.
//!
//! The arm is the chain of segments base -> joint 2 centre -> ... -> end
//! point (the paper's "topological structure line"); link j (index `j - 1`
//! here) joins joint j's centre to joint j + 1's. A configuration is **free**
//! when every link l keeps a distance of at least k_l = k + w_l / 2 (k the
//! `safety_distance`, w_l the link's [width](planar_kinematics::Joint::width))
//! from every obstacle polygon, where a link lying wholly inside a polygon
//! has distance 0; touching the expanded zone's boundary (distance exactly
//! k_l) is free. With k_l = 0 a link may touch an obstacle's boundary, or run
//! along it, but not enter its interior. A zero-length link is a point and
//! is judged as one. With [`Robot::self_collision`] on, every pair of
//! non-adjacent links must also stay strictly apart by more than their
//! required distance (see [`chain`](crate::chain)).
//!
//! # Broad phase
//!
//! Each obstacle edge is a leaf of a bounding-volume tree (parry's [`Bvh`]).
//! A link only meets the edges whose boxes overlap its own box widened by k;
//! [`BroadPhase::BruteForce`] instead tests every edge of every obstacle
//! (the reference, and the benchmark's baseline). Both give identical
//! answers: the tree only skips edges that cannot matter.
//!
//! # Containment without point-in-polygon tests
//!
//! A link wholly inside a polygon touches no edge, so edges alone cannot
//! see it. But the arm is connected and starts at the base: when the base is
//! outside every obstacle and the links before link j meet no obstacle
//! boundary, joint j's centre is outside every obstacle too, and link j can
//! only be inside one by crossing its boundary. Links are judged in order
//! from the base (the paper's "judge the links near the base first"), so
//! point-in-polygon tests are only needed after a link has touched a
//! boundary, which on the free configurations a planner explores is never.

use planar_geometry::parry::bounding_volume::{Aabb, BoundingVolume};
use planar_geometry::parry::partitioning::{Bvh, BvhBuildStrategy, TraversalAction};
use planar_geometry::{DVec2, Polygon, Segment};
use planar_kinematics::{Joint, MAX_LENGTH, Robot};

use crate::chain::{AnyCollision, ChainTree, FirstCollision, LinkPair, Rect};
use crate::distance::{aabb_gap2, penetrates, polygon_distance, segment_distance};
use crate::error::{ObstacleError, SceneError};
use crate::report::{Proximity, Violation};

thread_local! {
    /// Buffers of the configuration checks with self-collision: every
    /// link's segment and the hierarchy's boxes.
    static SCRATCH: std::cell::RefCell<(Vec<Segment>, Vec<Rect>)> =
        const { std::cell::RefCell::new((Vec::new(), Vec::new())) };
}

/// Runs `f` with this thread's buffers (fresh ones if they are in use, as
/// from a check called inside a check's callback).
pub(crate) fn with_scratch<R>(f: impl FnOnce(&mut Vec<Segment>, &mut Vec<Rect>) -> R) -> R {
    SCRATCH.with(|cell| match cell.try_borrow_mut() {
        Ok(mut buffers) => {
            let (segments, boxes) = &mut *buffers;
            f(segments, boxes)
        }
        Err(_) => f(&mut Vec::new(), &mut Vec::new()),
    })
}

/// The first vertex (numbered from 1) with a finite coordinate beyond
/// [`MAX_LENGTH`], and that coordinate.
pub(crate) fn too_far(vertices: &[DVec2]) -> Option<(usize, f64)> {
    vertices.iter().enumerate().find_map(|(i, v)| {
        [v.x, v.y]
            .into_iter()
            .find(|c| c.is_finite() && c.abs() > MAX_LENGTH)
            .map(|c| (i + 1, c))
    })
}

/// How a [`CollisionChecker`] finds the obstacle edges near a link.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum BroadPhase {
    /// A bounding-volume tree over every obstacle edge (the default).
    #[default]
    Bvh,
    /// Every edge of every obstacle, for every link: the reference.
    BruteForce,
}

/// Offers `(obstacle, d)` as the nearest so far: kept when within `limit`
/// and nearer than the best (ties to the lower obstacle index); the limit
/// then shrinks to `d`.
#[inline]
fn offer(best: &mut Option<(usize, f64)>, limit: &mut f64, obstacle: usize, d: f64) {
    if d <= *limit {
        let better = match *best {
            None => true,
            Some((o, bd)) => d < bd || (d == bd && obstacle < o),
        };
        if better {
            *best = Some((obstacle, d));
            *limit = d;
        }
    }
}

/// `radius` widened by a relative 1e-9: box tests against it keep every
/// edge whose computed distance could be within `radius`, whatever the
/// rounding (so the tree and brute force agree to the last bit).
#[inline]
fn slack(radius: f64) -> f64 {
    radius * (1.0 + 1e-9) + f64::MIN_POSITIVE
}

/// One obstacle edge, as stored for the broad phase.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Edge {
    pub(crate) a: DVec2,
    pub(crate) b: DVec2,
    pub(crate) obstacle: usize,
}

/// The arm's segments for `q`, base to tip, computed as
/// [`Robot::joint_centres`] does, one joint at a time (so an early exit also
/// skips the rest of the forward kinematics).
pub(crate) struct Links<'a> {
    joints: std::slice::Iter<'a, Joint>,
    q: std::slice::Iter<'a, f64>,
    angle: f64,
    p: DVec2,
}

impl<'a> Links<'a> {
    pub(crate) fn new(robot: &'a Robot, q: &'a [f64]) -> Links<'a> {
        assert_eq!(q.len(), robot.dof(), "joint vector length");
        let base = robot.base();
        Links {
            joints: robot.joints().iter(),
            q: q.iter(),
            angle: base.angle,
            p: base.translation,
        }
    }
}

impl Iterator for Links<'_> {
    type Item = Segment;

    #[inline]
    fn next(&mut self) -> Option<Segment> {
        let joint = self.joints.next()?;
        let qi = *self.q.next()?;
        self.angle += joint.theta(qi);
        let (s, c) = self.angle.sin_cos();
        let a = self.p;
        self.p += joint.h(qi) * DVec2::new(c, s);
        Some(Segment::new(a, self.p))
    }
}

/// A robot among obstacles with a safety distance: configuration checks,
/// clearances, interference lists, and (in [`motion`](crate::motion))
/// certified motion checks.
///
/// Build it once per scene (it indexes the obstacle edges); every query is
/// then pure and allocation-free on free configurations.
///
/// # Example
/// ```
/// use planar_collision::CollisionChecker;
/// use planar_geometry::{DVec2, Polygon};
/// use planar_kinematics::paper_robot;
///
/// let block = Polygon::new(vec![
///     DVec2::new(60.0, 20.0),
///     DVec2::new(80.0, 20.0),
///     DVec2::new(80.0, 40.0),
///     DVec2::new(60.0, 40.0),
/// ])?;
/// let checker = CollisionChecker::new(paper_robot(), vec![block], 2.0)?;
/// // Stretched along the x axis the arm passes 20 below the block.
/// let c = checker.clearance(&[0.0; 5]);
/// assert!(c.is_free());
/// assert_eq!(c.nearest.map(|p| p.distance), Some(20.0));
/// // Raised by 25 degrees, link 2 runs through it.
/// let q = [25f64.to_radians(), 0.0, 0.0, 0.0, 0.0];
/// assert!(!checker.is_free(&q));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone)]
pub struct CollisionChecker {
    robot: Robot,
    obstacles: Vec<Polygon>,
    obstacle_boxes: Vec<Aabb>,
    edges: Vec<Edge>,
    bvh: Bvh,
    safety_distance: f64,
    /// Per link, the distance it keeps from obstacles: k + w_l / 2.
    link_k: Vec<f64>,
    /// With self-collision on: the hierarchy over the chain.
    chain: Option<ChainTree>,
    touch_eps: f64,
    base_clear: bool,
    broad_phase: BroadPhase,
}

impl CollisionChecker {
    /// A checker for `robot` among `obstacles` (in any winding) with safety
    /// distance `safety_distance` (k, length units, >= 0).
    ///
    /// # Errors
    /// [`SceneError::NotFinite`], [`SceneError::NegativeSafetyDistance`] or
    /// [`SceneError::TooLarge`] naming `safety_distance` (at most
    /// [`MAX_LENGTH`]); [`ObstacleError::CoordinateTooLarge`] (in
    /// [`SceneError::Obstacle`]) for an obstacle vertex beyond
    /// [`MAX_LENGTH`].
    pub fn new(
        robot: Robot,
        obstacles: Vec<Polygon>,
        safety_distance: f64,
    ) -> Result<CollisionChecker, SceneError> {
        if !safety_distance.is_finite() {
            return Err(SceneError::NotFinite {
                key: "safety_distance",
                index: None,
                value: safety_distance,
            });
        }
        if safety_distance < 0.0 {
            return Err(SceneError::NegativeSafetyDistance {
                value: safety_distance,
            });
        }
        if safety_distance > MAX_LENGTH {
            return Err(SceneError::TooLarge {
                key: "safety_distance",
                index: None,
                value: safety_distance,
                limit: MAX_LENGTH,
            });
        }
        for (i, p) in obstacles.iter().enumerate() {
            if let Some((vertex, value)) = too_far(p.vertices()) {
                return Err(SceneError::Obstacle {
                    obstacle: i + 1,
                    error: ObstacleError::CoordinateTooLarge {
                        vertex,
                        value,
                        limit: MAX_LENGTH,
                    },
                });
            }
        }
        let edges: Vec<Edge> = obstacles
            .iter()
            .enumerate()
            .flat_map(|(obstacle, p)| {
                p.edges().map(move |e| Edge {
                    a: e.a,
                    b: e.b,
                    obstacle,
                })
            })
            .collect();
        let boxes: Vec<Aabb> = edges
            .iter()
            .map(|e| Aabb::new(e.a.min(e.b), e.a.max(e.b)))
            .collect();
        let bvh = Bvh::from_leaves(BvhBuildStrategy::Binned, &boxes);
        let obstacle_boxes: Vec<Aabb> = obstacles.iter().map(Polygon::aabb).collect();
        let base = robot.base().translation;
        let base_clear = obstacles.iter().all(|p| !p.contains_point(base));
        let scale = obstacles
            .iter()
            .flat_map(|p| p.vertices().iter())
            .fold(base.abs().max_element() + robot.max_reach(), |m, v| {
                m.max(v.abs().max_element())
            })
            .max(1.0);
        let link_k = robot
            .joints()
            .iter()
            .map(|j| safety_distance + 0.5 * j.width())
            .collect();
        let chain = robot.self_collision().then(|| ChainTree::new(&robot));
        Ok(CollisionChecker {
            robot,
            obstacles,
            obstacle_boxes,
            edges,
            bvh,
            safety_distance,
            link_k,
            chain,
            touch_eps: 1e-9 * scale,
            base_clear,
            broad_phase: BroadPhase::Bvh,
        })
    }

    /// The same checker with another broad phase.
    #[must_use]
    pub fn with_broad_phase(mut self, broad_phase: BroadPhase) -> CollisionChecker {
        self.broad_phase = broad_phase;
        self
    }

    /// The broad phase in use.
    pub fn broad_phase(&self) -> BroadPhase {
        self.broad_phase
    }

    /// The robot.
    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    /// The obstacles, in the order given.
    pub fn obstacles(&self) -> &[Polygon] {
        &self.obstacles
    }

    /// The safety distance k.
    pub fn safety_distance(&self) -> f64 {
        self.safety_distance
    }

    /// The distance link `link` (0-based) keeps from every obstacle:
    /// k + w / 2, w its width.
    ///
    /// # Panics
    /// If `link >= self.robot().dof()`.
    pub fn link_safety_distance(&self, link: usize) -> f64 {
        self.link_k[link]
    }

    /// Whether pairs of links are checked against each other
    /// ([`Robot::self_collision`]).
    pub fn self_collision(&self) -> bool {
        self.chain.is_some()
    }

    /// The number of link pairs a self-collision check by brute force
    /// measures (non-adjacent pairs of links not always of length zero); 0
    /// with self-collision off.
    pub fn self_pair_count(&self) -> usize {
        self.chain.as_ref().map_or(0, ChainTree::pair_count)
    }

    /// A pair of non-adjacent links in self-collision at **every**
    /// configuration, if there is one (self-collision on): the links in
    /// between are together, each at its longest, no longer than the
    /// pair's required distance, so the two segments are never farther
    /// apart than that. The pair's `distance` is that length in between.
    /// No configuration is free then.
    pub fn always_colliding_pair(&self) -> Option<LinkPair> {
        self.chain
            .as_ref()
            .and_then(|c| c.always_colliding(&self.robot))
    }

    /// The total number of obstacle edges.
    pub fn edge_count(&self) -> usize {
        self.edges.len()
    }

    /// The length below which a distance counts as touching (1e-9 times the
    /// scene's coordinate scale, at least 1e-9); also the default tolerance
    /// of [`check_motion`](Self::check_motion).
    pub fn touch_tolerance(&self) -> f64 {
        self.touch_eps
    }

    /// The arm's segments at `q` (internal units), base to tip: n segments
    /// between the n + 1 points of [`Robot::joint_centres`].
    ///
    /// # Panics
    /// If `q.len() != self.robot().dof()`.
    pub fn links(&self, q: &[f64]) -> Vec<Segment> {
        Links::new(&self.robot, q).collect()
    }

    /// The obstacle whose safety zone holds the robot's base, with the
    /// base's distance to it, if any: `(index, distance)` for the first
    /// obstacle (by index) at a distance below k, or, with k = 0, having the
    /// base in its interior. No configuration is free then.
    pub fn base_violation(&self) -> Option<(usize, f64)> {
        let base = self.robot.base().translation;
        let base_point = Segment::new(base, base);
        self.obstacles.iter().enumerate().find_map(|(i, p)| {
            let d = p.distance_to_point(base);
            let inside = if self.safety_distance > 0.0 {
                d < self.safety_distance
            } else {
                penetrates(&base_point, p)
            };
            inside.then_some((i, d))
        })
    }

    /// Calls `f` with every edge whose box overlaps the link's box widened
    /// by `radius`, and its distance to the link. With
    /// [`BroadPhase::BruteForce`], every edge.
    #[inline]
    fn for_each_near(&self, s: &Segment, radius: f64, mut f: impl FnMut(&Edge, f64)) {
        match self.broad_phase {
            BroadPhase::BruteForce => {
                for e in &self.edges {
                    f(e, segment_distance(s.a, s.b, e.a, e.b));
                }
            }
            BroadPhase::Bvh => {
                // Widened a hair more, so that rounding in the box test can
                // never drop an edge that the distance test would keep.
                let query = s.aabb().loosened(slack(radius));
                self.bvh.traverse(|node| {
                    let (lo, hi) = (node.mins(), node.maxs());
                    if lo.x > query.maxs.x
                        || lo.y > query.maxs.y
                        || hi.x < query.mins.x
                        || hi.y < query.mins.y
                    {
                        return TraversalAction::Prune;
                    }
                    if let Some(leaf) = node.leaf_data() {
                        let e = &self.edges[leaf as usize];
                        f(e, segment_distance(s.a, s.b, e.a, e.b));
                    }
                    TraversalAction::Continue
                });
            }
        }
    }

    /// The nearest obstacle to the link within `cap` as `(obstacle,
    /// distance)`, ties to the lower index; `None` when every obstacle is
    /// farther than `cap`. `clean` says the link's start is known to lie
    /// outside every obstacle; otherwise containment is tested too.
    pub(crate) fn nearest(&self, s: &Segment, cap: f64, clean: bool) -> Option<(usize, f64)> {
        let mut best: Option<(usize, f64)> = None;
        let mut limit = cap;
        if !clean {
            for (i, (p, bx)) in self.obstacles.iter().zip(&self.obstacle_boxes).enumerate() {
                if bx.contains_local_point(s.a) && p.contains_point(s.a) {
                    offer(&mut best, &mut limit, i, 0.0);
                    break;
                }
            }
        }
        match self.broad_phase {
            BroadPhase::BruteForce => {
                for e in &self.edges {
                    let d = segment_distance(s.a, s.b, e.a, e.b);
                    offer(&mut best, &mut limit, e.obstacle, d);
                }
            }
            BroadPhase::Bvh => {
                let sbox = s.aabb();
                self.bvh.traverse(|node| {
                    let gap2 = aabb_gap2(&node.aabb(), &sbox);
                    let reach = slack(limit);
                    if gap2 > reach * reach {
                        return TraversalAction::Prune;
                    }
                    if let Some(leaf) = node.leaf_data() {
                        let e = &self.edges[leaf as usize];
                        let d = segment_distance(s.a, s.b, e.a, e.b);
                        offer(&mut best, &mut limit, e.obstacle, d);
                    }
                    TraversalAction::Continue
                });
            }
        }
        best
    }

    /// The obstacles link `s` violates, lowest index first, found among the
    /// edges near it (and by containment when `clean` is false). Also
    /// reports whether the link touches any boundary (distance within the
    /// touching tolerance), which makes the next link's start unknown.
    pub(crate) fn link_violations(
        &self,
        s: &Segment,
        k: f64,
        clean: bool,
        mut report: impl FnMut(usize),
    ) -> bool {
        let eps = self.touch_eps;
        let mut touched = false;
        if k > 0.0 {
            self.for_each_near(s, k.max(eps), |e, d| {
                if d < k {
                    report(e.obstacle);
                }
                if d <= eps {
                    touched = true;
                }
            });
            if !clean {
                for (i, (p, bx)) in self.obstacles.iter().zip(&self.obstacle_boxes).enumerate() {
                    if bx.contains_local_point(s.a) && p.contains_point(s.a) {
                        report(i);
                        touched = true;
                    }
                }
            }
        } else {
            let mut candidates: Vec<usize> = Vec::new();
            self.for_each_near(s, eps, |e, d| {
                if d <= eps {
                    candidates.push(e.obstacle);
                }
            });
            if !clean {
                for (i, bx) in self.obstacle_boxes.iter().enumerate() {
                    if bx.contains_local_point(s.a) {
                        candidates.push(i);
                    }
                }
            }
            touched = !candidates.is_empty();
            candidates.sort_unstable();
            candidates.dedup();
            for i in candidates {
                if penetrates(s, &self.obstacles[i]) {
                    report(i);
                }
            }
        }
        touched
    }

    /// The first violation from the base: the first link (base to tip) that
    /// violates its safety distance, against its lowest-index obstacle,
    /// with their distance; with self-collision and no such link, the pair
    /// in self-collision with the lowest `second`, then `first` link. Stops
    /// at the first violating link.
    ///
    /// # Errors
    /// The [`Violation`] when `q` is not free.
    ///
    /// # Panics
    /// If `q.len() != self.robot().dof()` ([`CollisionChecker::try_check`]
    /// returns an error instead).
    pub fn check(&self, q: &[f64]) -> Result<(), Violation> {
        let Some(chain) = &self.chain else {
            return self.check_obstacles(Links::new(&self.robot, q));
        };
        with_scratch(|segments, boxes| {
            segments.clear();
            self.check_obstacles(Links::new(&self.robot, q).inspect(|s| segments.push(*s)))?;
            let mut visitor = FirstCollision { best: None };
            self.walk_pairs(chain, segments, boxes, &mut visitor);
            visitor
                .best
                .map_or(Ok(()), |p| Err(Violation::SelfCollision(p)))
        })
    }

    /// The pairs `visitor` asks for, through the hierarchy or (with
    /// [`BroadPhase::BruteForce`]) every pair.
    pub(crate) fn walk_pairs(
        &self,
        chain: &ChainTree,
        segments: &[Segment],
        boxes: &mut Vec<Rect>,
        visitor: &mut impl crate::chain::PairVisitor,
    ) -> bool {
        match self.broad_phase {
            BroadPhase::BruteForce => chain.brute_force(segments, visitor),
            BroadPhase::Bvh => {
                chain.fill_boxes(segments, boxes);
                chain.traverse(segments, boxes, visitor)
            }
        }
    }

    /// [`CollisionChecker::check`] against the obstacles alone, on the arm
    /// given by its links.
    fn check_obstacles(&self, links: impl Iterator<Item = Segment>) -> Result<(), Violation> {
        let mut clean = self.base_clear;
        for (link, s) in links.enumerate() {
            if !s.is_finite() {
                return Err(Violation::NonFinite { link });
            }
            let mut hit: Option<usize> = None;
            let touched = self.link_violations(&s, self.link_k[link], clean, |o| {
                hit = Some(hit.map_or(o, |h| h.min(o)));
            });
            if let Some(obstacle) = hit {
                return Err(Violation::Obstacle(Proximity {
                    link,
                    obstacle,
                    distance: polygon_distance(&s, &self.obstacles[obstacle]),
                }));
            }
            clean &= !touched;
        }
        Ok(())
    }

    /// Whether `q` is free: every link keeps a distance of at least k + w / 2
    /// from every obstacle (with both 0: enters none) and, with
    /// self-collision, no two non-adjacent links are too close.
    ///
    /// # Panics
    /// If `q.len() != self.robot().dof()`
    /// ([`CollisionChecker::try_is_free`] returns an error instead).
    pub fn is_free(&self, q: &[f64]) -> bool {
        self.links_free(Links::new(&self.robot, q))
    }

    /// Whether the arm given by its links (base to tip, as [`Links`] makes
    /// them) is free: [`CollisionChecker::is_free`] without the forward
    /// kinematics.
    pub(crate) fn links_free(&self, links: impl Iterator<Item = Segment>) -> bool {
        let Some(chain) = &self.chain else {
            return self.obstacles_free(links);
        };
        with_scratch(|segments, boxes| {
            segments.clear();
            if !self.obstacles_free(links.inspect(|s| segments.push(*s))) {
                return false;
            }
            let mut visitor = AnyCollision { found: false };
            self.walk_pairs(chain, segments, boxes, &mut visitor);
            !visitor.found
        })
    }

    fn obstacles_free(&self, links: impl Iterator<Item = Segment>) -> bool {
        let mut clean = self.base_clear;
        for (link, s) in links.enumerate() {
            if !s.is_finite() {
                return false;
            }
            let mut hit = false;
            let touched = self.link_violations(&s, self.link_k[link], clean, |_| hit = true);
            if hit {
                return false;
            }
            clean &= !touched;
        }
        true
    }

    pub(crate) fn links_iter<'a>(&'a self, q: &'a [f64]) -> Links<'a> {
        Links::new(&self.robot, q)
    }

    pub(crate) fn base_clear(&self) -> bool {
        self.base_clear
    }

    pub(crate) fn chain(&self) -> Option<&ChainTree> {
        self.chain.as_ref()
    }

    pub(crate) fn link_k(&self) -> &[f64] {
        &self.link_k
    }
}
