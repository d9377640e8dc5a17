//! Self-collision: which pairs of non-adjacent links come too close, found
//! through a hierarchy over the chain instead of every pair.
//!
//! # The rule
//!
//! With [`Robot::self_collision`] on, links i < j that are not adjacent
//! must stay strictly apart: `distance(segment_i, segment_j) > (w_i + w_j)
//! / 2 + self_distance` (the pair's `required` distance). Links of length
//! zero at every configuration (a revolute `link = 0`, a prismatic joint
//! whose limits are `[0, 0]`) are left out, and the others are ranked base
//! to tip: two links are adjacent when their ranks differ by one, and only
//! pairs whose ranks differ by two or more are checked.
//!
//! # The hierarchy
//!
//! The ranked links are the leaves of a balanced binary tree, each node a
//! contiguous run of the chain. At a configuration every node gets the
//! bounding box of its links' segments (bottom up, linear in the number of
//! links), and the pairs are searched by a dual traversal: a node is tested
//! against itself by testing its two children against each other, and two
//! nodes are pruned whenever the gap between their boxes exceeds the
//! largest required distance of any pair they hold; only pairs of leaves
//! that survive are measured. Two neighbouring runs A, B always touch at
//! the joint between them, so their seam is tested without the adjacent
//! pair: (A without its last link) against B, and A's last link against (B
//! without its first link), with boxes of the runs minus an end link kept
//! beside each node's box. On a chain whose runs are apart in the plane
//! (any arm not folded onto itself), only the pairs near the seams between
//! neighbouring runs survive, so a check measures O(n) pairs rather than the
//! n²/2 of brute force. [`BroadPhase::BruteForce`](crate::BroadPhase)
//! measures every pair instead, with the same answers.
//!
//! # Motion
//!
//! Along a motion (a straight joint-space line or a curve with bounded joint
//! speeds, see [`motion`](crate::motion)), the distance between link i and
//! link j > i changes only through the joints between them: the joints up
//! to i's move both links rigidly together (prismatic joint i aside, which
//! stretches link i). In link i's frame, a point of link j moves at most
//!
//! ```text
//! V_ij = sum over revolute k, i < k <= j, of |dtheta_k| L_{k,j}
//!      + sum over prismatic k, i <= k <= j, of |dh_k|
//! ```
//!
//! per unit of the motion parameter, with L_{k,j} = h_k + ... + h_j (each
//! h at its largest over the motion), the longest a point of link j can be
//! from joint k's centre; a point of link i moves at most |dh_i| there,
//! which the sum already counts once for the pair (link i's points move by
//! a fraction s of dh_i, link j's by all of it: their difference is at most
//! |dh_i|). So the pair's distance falls by at most V_ij per unit of t.
//! V_ij grows with j and falls with i, so for two runs A (links a0..a1)
//! and B (links b0..b1, after A) V_{a0,b1} bounds every pair they hold.
//! Conservative advancement then works on node pairs as on single links:
//! a pair of runs whose box gap g exceeds their largest required distance r
//! by more than tol/2 is free for (g - r - tol/2) / V_{a0,b1} of t.

use planar_geometry::{DVec2, Segment};
use planar_kinematics::Robot;

use crate::distance::segment_distance;

mod visitors;
pub(crate) use visitors::{AllCollisions, AnyCollision, FirstCollision, NearestPair, PairAdvance};

/// An axis-aligned box, `[min_x, min_y, max_x, max_y]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Rect {
    lo: DVec2,
    hi: DVec2,
}

impl Rect {
    const EMPTY: Rect = Rect {
        lo: DVec2::splat(f64::INFINITY),
        hi: DVec2::splat(f64::NEG_INFINITY),
    };

    fn of(s: &Segment) -> Rect {
        Rect {
            lo: s.a.min(s.b),
            hi: s.a.max(s.b),
        }
    }

    fn union(self, other: Rect) -> Rect {
        Rect {
            lo: self.lo.min(other.lo),
            hi: self.hi.max(other.hi),
        }
    }

    /// The squared Euclidean gap between two boxes (0 when they overlap): a
    /// lower bound on the squared distance between anything inside them.
    fn gap2(&self, other: &Rect) -> f64 {
        let dx = (self.lo.x - other.hi.x)
            .max(other.lo.x - self.hi.x)
            .max(0.0);
        let dy = (self.lo.y - other.hi.y)
            .max(other.lo.y - self.hi.y)
            .max(0.0);
        dx * dx + dy * dy
    }
}

/// Two links at a distance: the nearest non-adjacent pair, or a pair in
/// self-collision.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkPair {
    /// 0-based index of the link nearer the base (messages number links
    /// from 1).
    pub first: usize,
    /// 0-based index of the other link, beyond `first` and not adjacent to
    /// it.
    pub second: usize,
    /// Distance between the two links' segments (length units; 0 when they
    /// touch or cross).
    pub distance: f64,
    /// The distance they must exceed: `(w_first + w_second) / 2 +
    /// self_distance`.
    pub required: f64,
}

impl LinkPair {
    /// `distance - required`: positive when the pair is apart as it must
    /// be, zero or negative in self-collision.
    #[must_use]
    pub fn margin(&self) -> f64 {
        self.distance - self.required
    }

    /// Whether the pair is in self-collision (`distance <= required`, or a
    /// NaN distance).
    #[must_use]
    pub fn collides(&self) -> bool {
        self.distance <= self.required || self.distance.is_nan()
    }
}

/// One node of the hierarchy: a run of ranked links.
#[derive(Debug, Clone, Copy)]
struct Node {
    /// Ranks `lo..hi` of the links in the run.
    lo: u32,
    hi: u32,
    /// Children (internal nodes), indices into the node list.
    left: u32,
    right: u32,
    /// The widest link of the run.
    wmax: f64,
}

impl Node {
    fn is_leaf(&self) -> bool {
        self.hi - self.lo == 1
    }
}

/// The hierarchy over a robot's chain, built once per checker.
#[derive(Debug, Clone)]
pub(crate) struct ChainTree {
    /// Link index of each rank (the links that are not always of zero
    /// length, base to tip).
    links: Vec<usize>,
    /// Every link's width.
    widths: Vec<f64>,
    self_distance: f64,
    nodes: Vec<Node>,
    /// The leaf node of each rank.
    leaves: Vec<u32>,
}

/// Prefix sums behind the pair motion bound V_ij of the module
/// documentation, for one motion.
#[derive(Debug, Clone, Default)]
pub(crate) struct PairSpeeds {
    /// P[m] = h_0 + ... + h_{m-1} (each at its largest).
    p: Vec<f64>,
    /// S1[m] = sum over revolute k < m of |dtheta_k|.
    s1: Vec<f64>,
    /// S2[m] = sum over revolute k < m of |dtheta_k| P[k].
    s2: Vec<f64>,
    /// Sp[m] = sum over prismatic k < m of |dh_k|.
    sp: Vec<f64>,
    /// An absolute allowance for the rounding of the differences of prefix
    /// sums.
    slack: f64,
}

impl PairSpeeds {
    /// The prefix sums for a motion whose joint `k` moves at most
    /// `speed[k]` per unit of t, with link k at most `h_max[k]` long.
    pub(crate) fn new(robot: &Robot, speed: &[f64], h_max: &[f64]) -> PairSpeeds {
        let n = robot.dof();
        let mut out = PairSpeeds {
            p: Vec::with_capacity(n + 1),
            s1: Vec::with_capacity(n + 1),
            s2: Vec::with_capacity(n + 1),
            sp: Vec::with_capacity(n + 1),
            slack: 0.0,
        };
        let (mut p, mut s1, mut s2, mut sp) = (0.0, 0.0, 0.0, 0.0);
        for (k, joint) in robot.joints().iter().enumerate() {
            out.p.push(p);
            out.s1.push(s1);
            out.s2.push(s2);
            out.sp.push(sp);
            if joint.is_revolute() {
                s1 += speed[k];
                s2 += speed[k] * p;
            } else {
                sp += speed[k];
            }
            p += h_max[k];
        }
        out.p.push(p);
        out.s1.push(s1);
        out.s2.push(s2);
        out.sp.push(sp);
        // Each prefix sum is within (n + 2) ulps of its value, relative to
        // the whole sum; so is each difference, and the bound with them.
        out.slack = 4.0 * (n as f64 + 4.0) * f64::EPSILON * (p * s1 + s2 + sp);
        out
    }

    /// V_ij for links `i <= j` (see the module documentation): a bound on
    /// how fast their distance can fall per unit of t.
    pub(crate) fn bound(&self, i: usize, j: usize) -> f64 {
        let rev =
            self.p[j + 1] * (self.s1[j + 1] - self.s1[i + 1]) - (self.s2[j + 1] - self.s2[i + 1]);
        let pris = self.sp[j + 1] - self.sp[i];
        rev.max(0.0) + pris.max(0.0) + self.slack
    }
}

/// Whether to go on after a leaf pair.
pub(crate) enum Step {
    Continue,
    Stop,
}

/// What a traversal looks for: which node pairs may hold a pair of
/// interest, and what to do with a measured leaf pair.
pub(crate) trait PairVisitor {
    /// Whether runs `a` and `b` (`a` before `b`) may hold a pair of
    /// interest, given the squared gap between their boxes, their largest
    /// required distance, and their outermost links (`first` of `a`, `last`
    /// of `b`).
    fn descend(&mut self, gap2: f64, required: f64, first: usize, last: usize) -> bool;
    /// A measured pair of non-adjacent links.
    fn leaf(&mut self, pair: LinkPair) -> Step;
}

/// `value` widened by a relative 1e-9, so that a box test never drops a
/// pair the exact test would keep, whatever the rounding.
#[inline]
fn slack(value: f64) -> f64 {
    value * (1.0 + 1e-9) + f64::MIN_POSITIVE
}

thread_local! {
    static PAIRS_MEASURED: std::cell::Cell<u64> = const { std::cell::Cell::new(0) };
    static BOXES_TESTED: std::cell::Cell<u64> = const { std::cell::Cell::new(0) };
}

/// The number of link pairs whose segment distance this thread has
/// measured for self-collision since the last call (a diagnostic counter,
/// reset by the call): how much of the n²/2 pairs the hierarchy leaves to
/// measure.
pub fn take_pair_evaluations() -> u64 {
    PAIRS_MEASURED.with(|c| c.replace(0))
}

/// The number of pairs of runs (node pairs of the hierarchy, leaves
/// included) whose boxes this thread has compared for self-collision since
/// the last call (a diagnostic counter, reset by the call): the rest of the
/// hierarchy's work.
pub fn take_box_tests() -> u64 {
    BOXES_TESTED.with(|c| c.replace(0))
}

#[inline]
fn count_pair() {
    PAIRS_MEASURED.with(|c| c.set(c.get() + 1));
}

#[inline]
fn count_box() {
    BOXES_TESTED.with(|c| c.set(c.get() + 1));
}

impl ChainTree {
    /// The hierarchy for `robot` (used only with self-collision on).
    pub(crate) fn new(robot: &Robot) -> ChainTree {
        let links: Vec<usize> = robot
            .joints()
            .iter()
            .enumerate()
            .filter(|(_, j)| j.max_h() > 0.0)
            .map(|(i, _)| i)
            .collect();
        let widths: Vec<f64> = robot.joints().iter().map(|j| j.width()).collect();
        let mut tree = ChainTree {
            links,
            widths,
            self_distance: robot.self_distance(),
            nodes: Vec::new(),
            leaves: Vec::new(),
        };
        if !tree.links.is_empty() {
            tree.build(0, tree.links.len() as u32);
        }
        tree.leaves = vec![0; tree.links.len()];
        for (at, node) in tree.nodes.iter().enumerate() {
            if node.is_leaf() {
                tree.leaves[node.lo as usize] = at as u32;
            }
        }
        tree
    }

    /// Builds the node of ranks `lo..hi` and its subtree; returns its index.
    /// Children come after their parent; the root is node 0.
    fn build(&mut self, lo: u32, hi: u32) -> u32 {
        let at = self.nodes.len();
        let wmax = self.links[lo as usize..hi as usize]
            .iter()
            .map(|&l| self.widths[l])
            .fold(0.0, f64::max);
        self.nodes.push(Node {
            lo,
            hi,
            left: 0,
            right: 0,
            wmax,
        });
        if hi - lo > 1 {
            let mid = lo + (hi - lo) / 2;
            let left = self.build(lo, mid);
            let right = self.build(mid, hi);
            self.nodes[at].left = left;
            self.nodes[at].right = right;
        }
        at as u32
    }

    /// The number of pairs brute force measures: non-adjacent pairs of
    /// ranked links.
    pub(crate) fn pair_count(&self) -> usize {
        let m = self.links.len();
        if m < 3 { 0 } else { (m - 1) * (m - 2) / 2 }
    }

    /// The distance links `i` and `j` must exceed.
    #[inline]
    pub(crate) fn required(&self, i: usize, j: usize) -> f64 {
        0.5 * (self.widths[i] + self.widths[j]) + self.self_distance
    }

    /// Fills `boxes` with three bounding boxes per node (`3 * node`: the
    /// run's segments; `+ 1`: without its first link; `+ 2`: without its
    /// last link; empty for a single link), `segments` being every link's,
    /// base to tip.
    pub(crate) fn fill_boxes(&self, segments: &[Segment], boxes: &mut Vec<Rect>) {
        // Every box read is written below: the buffer is only resized.
        boxes.resize(3 * self.nodes.len(), Rect::EMPTY);
        // Children come after their parents: fill from the back. The root's
        // boxes without an end link are never asked for.
        for (at, node) in self.nodes.iter().enumerate().rev() {
            if node.is_leaf() {
                boxes[3 * at] = Rect::of(&segments[self.links[node.lo as usize]]);
                boxes[3 * at + 1] = Rect::EMPTY;
                boxes[3 * at + 2] = Rect::EMPTY;
            } else {
                let (l, r) = (3 * node.left as usize, 3 * node.right as usize);
                boxes[3 * at] = boxes[l].union(boxes[r]);
                if at != 0 {
                    boxes[3 * at + 1] = boxes[l + 1].union(boxes[r]);
                    boxes[3 * at + 2] = boxes[l].union(boxes[r + 2]);
                }
            }
        }
    }

    #[inline]
    fn measure(&self, segments: &[Segment], i: usize, j: usize) -> LinkPair {
        count_pair();
        let (a, b) = (&segments[i], &segments[j]);
        LinkPair {
            first: i,
            second: j,
            distance: segment_distance(a.a, a.b, b.a, b.b),
            required: self.required(i, j),
        }
    }

    /// Walks the pairs `visitor` asks for with the boxes of `fill_boxes`;
    /// returns true when the visitor stopped it.
    pub(crate) fn traverse(
        &self,
        segments: &[Segment],
        boxes: &[Rect],
        visitor: &mut impl PairVisitor,
    ) -> bool {
        if self.nodes.is_empty() {
            return false;
        }
        self.within(0, segments, boxes, visitor)
    }

    /// The pairs inside one run: those inside each half, and those across
    /// their seam.
    fn within(
        &self,
        at: u32,
        segments: &[Segment],
        boxes: &[Rect],
        visitor: &mut impl PairVisitor,
    ) -> bool {
        let node = self.nodes[at as usize];
        if node.is_leaf() {
            return false;
        }
        // The leaf of the left half's last link.
        let last = self.leaves[self.nodes[node.left as usize].hi as usize - 1];
        self.within(node.left, segments, boxes, visitor)
            || self.left_seam(node.left, node.right, segments, boxes, visitor)
            || self.right_seam(last, node.right, segments, boxes, visitor)
            || self.within(node.right, segments, boxes, visitor)
    }

    /// Compares boxes `ba` (of links from `first` on) and `bb` (up to
    /// `last`) of runs `a` and `b` with the visitor: whether to descend.
    #[inline]
    fn descend(
        &self,
        (a, ba): (u32, &Rect),
        (b, bb): (u32, &Rect),
        first: usize,
        last: usize,
        visitor: &mut impl PairVisitor,
    ) -> bool {
        count_box();
        let (na, nb) = (&self.nodes[a as usize], &self.nodes[b as usize]);
        let required = 0.5 * (na.wmax + nb.wmax) + self.self_distance;
        visitor.descend(ba.gap2(bb), slack(required), first, last)
    }

    /// The pairs of run `a` without its last link against run `b`, which
    /// follows `a` directly (so that their boxes always touch, at the
    /// joint between them, while the pairs that count need not).
    fn left_seam(
        &self,
        a: u32,
        b: u32,
        segments: &[Segment],
        boxes: &[Rect],
        visitor: &mut impl PairVisitor,
    ) -> bool {
        let (na, nb) = (self.nodes[a as usize], self.nodes[b as usize]);
        if na.is_leaf() {
            return false;
        }
        let first = self.links[na.lo as usize];
        let last = self.links[nb.hi as usize - 1];
        let (ba, bb) = (&boxes[3 * a as usize + 2], &boxes[3 * b as usize]);
        if !self.descend((a, ba), (b, bb), first, last, visitor) {
            return false;
        }
        self.across(na.left, b, segments, boxes, visitor)
            || self.left_seam(na.right, b, segments, boxes, visitor)
    }

    /// The pairs of leaf `m` against run `b` without its first link, `b`
    /// following `m` directly.
    fn right_seam(
        &self,
        m: u32,
        b: u32,
        segments: &[Segment],
        boxes: &[Rect],
        visitor: &mut impl PairVisitor,
    ) -> bool {
        let (nm, nb) = (self.nodes[m as usize], self.nodes[b as usize]);
        if nb.is_leaf() {
            return false;
        }
        let first = self.links[nm.lo as usize];
        let last = self.links[nb.hi as usize - 1];
        let (bm, bb) = (&boxes[3 * m as usize], &boxes[3 * b as usize + 1]);
        if !self.descend((m, bm), (b, bb), first, last, visitor) {
            return false;
        }
        self.right_seam(m, nb.left, segments, boxes, visitor)
            || self.across(m, nb.right, segments, boxes, visitor)
    }

    /// The pairs with one link in run `a` and one in run `b`, `b` after `a`
    /// with at least one link between them.
    fn across(
        &self,
        a: u32,
        b: u32,
        segments: &[Segment],
        boxes: &[Rect],
        visitor: &mut impl PairVisitor,
    ) -> bool {
        let (na, nb) = (self.nodes[a as usize], self.nodes[b as usize]);
        debug_assert!(nb.lo > na.hi, "runs {a} and {b} are adjacent");
        let first = self.links[na.lo as usize];
        let last = self.links[nb.hi as usize - 1];
        let (ba, bb) = (&boxes[3 * a as usize], &boxes[3 * b as usize]);
        if !self.descend((a, ba), (b, bb), first, last, visitor) {
            return false;
        }
        match (na.is_leaf(), nb.is_leaf()) {
            (true, true) => {
                let pair = self.measure(segments, first, last);
                matches!(visitor.leaf(pair), Step::Stop)
            }
            // Split the larger run (b on a tie, keeping the order of j).
            (_, false) if na.is_leaf() || nb.hi - nb.lo >= na.hi - na.lo => {
                self.across(a, nb.left, segments, boxes, visitor)
                    || self.across(a, nb.right, segments, boxes, visitor)
            }
            _ => {
                self.across(na.left, b, segments, boxes, visitor)
                    || self.across(na.right, b, segments, boxes, visitor)
            }
        }
    }

    /// Every non-adjacent pair, by brute force, `second` then `first`
    /// ascending: the reference of [`BroadPhase::BruteForce`](crate::BroadPhase).
    pub(crate) fn brute_force(&self, segments: &[Segment], visitor: &mut impl PairVisitor) -> bool {
        for (rj, &j) in self.links.iter().enumerate().skip(2) {
            for &i in &self.links[..rj - 1] {
                let pair = self.measure(segments, i, j);
                if matches!(visitor.leaf(pair), Step::Stop) {
                    return true;
                }
            }
        }
        false
    }

    /// A non-adjacent pair in self-collision at every configuration, if the
    /// robot has one: links whose links in between are together no longer
    /// (each at its longest) than the pair's required distance, so that
    /// their segments are never farther apart than that. The pair with the
    /// lowest `second`, then the lowest `first`; its `distance` is that
    /// longest length in between.
    pub(crate) fn always_colliding(&self, robot: &Robot) -> Option<LinkPair> {
        let h: Vec<f64> = robot.joints().iter().map(|j| j.max_h()).collect();
        let widest = self.widths.iter().copied().fold(0.0, f64::max);
        let mut best: Option<LinkPair> = None;
        for (ri, &i) in self.links.iter().enumerate() {
            // No pair of link i can be closer than this apart for ever.
            let cap = 0.5 * (self.widths[i] + widest) + self.self_distance;
            // Rank ri + 1 is adjacent.
            for &j in self.links.iter().skip(ri + 2) {
                // The links strictly between, each at its longest: the end
                // of link i and the start of link j are never farther apart.
                let between: f64 = h[i + 1..j].iter().sum();
                if between > cap {
                    break;
                }
                let required = self.required(i, j);
                if between <= required && best.is_none_or(|b| (j, i) < (b.second, b.first)) {
                    best = Some(LinkPair {
                        first: i,
                        second: j,
                        distance: between,
                        required,
                    });
                }
            }
        }
        best
    }
}
