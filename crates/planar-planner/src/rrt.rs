//! RRT-Connect (Kuffner and LaValle, 2000) in joint space, searched with
//! cheap checks and certified on the path it returns.
//!
//! One tree grows from the start, the other from every goal configuration
//! at once (a forest with several roots). Each iteration extends one tree
//! by at most [`RrtOptions::range`] towards a uniform sample, then tries to
//! connect the other tree to the new node in one straight motion; then the
//! trees swap roles.
//!
//! **Lazy certification.** While searching, a motion is judged by its
//! configurations at a spacing of [`RrtOptions::resolution`] (no point of
//! the arm moves farther than that between two of them, by the motion
//! bound of planar-collision), and a blocked motion keeps its free prefix.
//! Most edges of the trees never lie on a path, so they are never proven.
//! When the trees meet, every edge of the path is certified by the
//! collision crate's motion check (each edge once: a certified edge stays
//! certified). An edge that fails cuts its child's subtree off its tree
//! (its nodes no longer count as neighbours), and the search goes on. So
//! every motion the planner returns is proven free, as before.
//!
//! **Continuous joints** go the short way round: the nearest node is
//! found in the wrap-aware metric of [`Space`] and an extension heads for
//! the image of its sample nearest that node ([`Space::toward`]), so every
//! edge moves a continuous joint by at most pi. Node values stay unwrapped
//! (they may leave [-pi, pi]): each tree is continuous in its own values,
//! and where the trees meet the goal tree's branch is shifted by whole
//! turns onto the start tree's values, so the path ends at a goal
//! configuration plus whole turns on those joints (the goal met modulo
//! 2 pi, docs/formats.md).
//!
//! Nearest neighbours are found by a scan over the live nodes in flat
//! storage, in the weighted metric of [`Space`]. A k-d tree (the `kdtree`
//! crate) was slower on the 20- to 30-joint horns: in that many
//! dimensions it visits most buckets anyway, and the plain scan
//! vectorises.

use planar_collision::CollisionChecker;
use planar_geometry::wrap_angle;
use rand::rngs::Xoshiro256PlusPlus;

use crate::budget::Budget;
use crate::nodes::Nodes;
use crate::space::Space;

/// Options of RRT-Connect.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RrtOptions {
    /// Longest extension towards a sample, as a fraction of the joint
    /// space's extent (the diagonal of the limits box in the weighted metric
    /// of [`Space`]). OMPL's RRT-Connect uses 0.2 too; a fixed step shrinks
    /// relative to the space as joints are added, and on a 20-joint horn a
    /// step of 0.6 rad took ten times as long.
    pub range: f64,
    /// Most nodes in both trees together before giving up.
    pub max_nodes: usize,
    /// Spacing of the configurations a motion is judged by while
    /// searching, as a fraction of the robot's reach: the largest distance
    /// any point of the arm moves between two of them. Paths are certified
    /// exactly whatever it is.
    pub resolution: f64,
}

impl Default for RrtOptions {
    fn default() -> RrtOptions {
        RrtOptions {
            range: 0.2,
            max_nodes: 200_000,
            resolution: 0.05,
        }
    }
}

/// One tree (or forest): its [`Nodes`] and the weighted metric of its
/// nearest-neighbour scan.
#[derive(Debug)]
struct Tree {
    weights: Vec<f64>,
    /// Which joints are continuous; `None` when none is (the plain scan).
    continuous: Option<Vec<bool>>,
    nodes: Nodes,
}

impl Tree {
    fn new(space: &Space) -> Tree {
        Tree {
            weights: space.weights().to_vec(),
            continuous: space
                .has_continuous()
                .then(|| (0..space.dof()).map(|i| space.is_continuous(i)).collect()),
            nodes: Nodes::new(space.dof()),
        }
    }

    /// The live node nearest `q` (continuous joints the short way round).
    fn nearest(&self, q: &[f64]) -> Option<usize> {
        let w = &self.weights;
        let mut best = None;
        let mut best_d = f64::INFINITY;
        for i in 0..self.len() {
            if !self.alive[i] {
                continue;
            }
            let node = self.node(i);
            let mut d = 0.0;
            match &self.continuous {
                None => {
                    for ((a, b), w) in node.iter().zip(q).zip(w) {
                        let x = (a - b) * w;
                        d += x * x;
                    }
                }
                Some(wraps) => {
                    for (((a, b), w), &c) in node.iter().zip(q).zip(w).zip(wraps) {
                        let x = if c { wrap_angle(a - b) } else { a - b } * w;
                        d += x * x;
                    }
                }
            }
            if d < best_d {
                best_d = d;
                best = Some(i);
            }
        }
        best
    }
}

/// A tree is its nodes and what its search adds to them: node storage,
/// cutting and certification come from [`Nodes`].
impl std::ops::Deref for Tree {
    type Target = Nodes;
    fn deref(&self) -> &Nodes {
        &self.nodes
    }
}

impl std::ops::DerefMut for Tree {
    fn deref_mut(&mut self) -> &mut Nodes {
        &mut self.nodes
    }
}

enum Extend {
    Trapped,
    Advanced(usize),
    Reached(usize),
}

/// The largest `s` in [0, 1] such that the configurations of the motion
/// from `a` to `b` up to `s`, at the spacing of `resolution` (length
/// units: how far a point of the arm moves between two of them), are
/// free.
pub(crate) fn free_prefix(
    checker: &CollisionChecker,
    a: &[f64],
    b: &[f64],
    resolution: f64,
) -> f64 {
    let sweep = checker.motion_bounds(a, b).last().copied().unwrap_or(0.0);
    let count = (sweep / resolution).ceil().clamp(1.0, 1e6) as usize;
    match checker.first_blocked_sample(a, b, count) {
        None => 1.0,
        Some(k) => (k - 1) as f64 / count as f64,
    }
}

/// Extends `tree` from its live node nearest `q` towards `q` (its image
/// nearest that node, for continuous joints) by at most `step` (weighted
/// joint-space units), judging the motion by its configurations.
#[allow(clippy::too_many_arguments)]
fn extend(
    checker: &CollisionChecker,
    space: &Space,
    tree: &mut Tree,
    q: &[f64],
    step: f64,
    min_progress: f64,
    resolution: f64,
) -> Extend {
    let Some(near) = tree.nearest(q) else {
        return Extend::Trapped;
    };
    let from = tree.node(near).to_vec();
    let q = &space.toward(&from, q);
    let d = space.distance(&from, q);
    if d == 0.0 {
        return Extend::Reached(near);
    }
    let (to, reaches) = if d <= step {
        (q.to_vec(), true)
    } else {
        (Space::lerp(&from, q, step / d), false)
    };
    let s = free_prefix(checker, &from, &to, resolution);
    if s >= 1.0 {
        let i = tree.add(&to, Some(near), false);
        return if reaches {
            Extend::Reached(i)
        } else {
            Extend::Advanced(i)
        };
    }
    if s * d.min(step) < min_progress {
        return Extend::Trapped;
    }
    let part = Space::lerp(&from, &to, s);
    Extend::Advanced(tree.add(&part, Some(near), false))
}

/// Plans from the start branch (a chain of free configurations from the
/// start, consecutive motions certified, the start first) to any of the
/// goal branches (each a chain of free configurations from a goal
/// configuration, consecutive motions certified, the goal first); the
/// path's vertices, every motion between them certified, or `None` when
/// the budget or the node limit runs out.
pub(crate) fn plan(
    checker: &CollisionChecker,
    space: &Space,
    start: &[Vec<f64>],
    goals: &[Vec<Vec<f64>>],
    options: &RrtOptions,
    rng: &mut Xoshiro256PlusPlus,
    budget: &Budget,
) -> Option<Vec<Vec<f64>>> {
    let mut a = Tree::new(space);
    let mut parent = None;
    for q in start {
        parent = Some(a.add(q, parent, true));
    }
    let mut b = Tree::new(space);
    for branch in goals {
        let mut parent = None;
        for q in branch {
            parent = Some(b.add(q, parent, true));
        }
    }
    if a.len() == 0 || b.len() == 0 {
        return None;
    }
    // Whether `a` is the start tree.
    let mut a_is_start = true;
    let robot = checker.robot();
    let resolution = (options.resolution * robot.max_reach()).max(f64::MIN_POSITIVE);
    let mut iteration = 0usize;
    let step = options.range * space.extent();
    let min_progress = 0.05 * step;
    while a.len() + b.len() < options.max_nodes {
        iteration += 1;
        if iteration.is_multiple_of(8) && budget.expired() {
            return None;
        }
        let sample = robot.sample(rng);
        let new = match extend(
            checker,
            space,
            &mut a,
            &sample,
            step,
            min_progress,
            resolution,
        ) {
            Extend::Trapped => None,
            Extend::Advanced(i) | Extend::Reached(i) => Some(i),
        };
        if let Some(i) = new {
            let target = a.node(i).to_vec();
            // Connect: one straight motion towards the new node; where it
            // is blocked, its free prefix becomes a node and the trees
            // swap.
            if let Extend::Reached(j) = extend(
                checker,
                space,
                &mut b,
                &target,
                f64::INFINITY,
                min_progress,
                resolution,
            ) {
                // Certify both branches; a failed edge cuts its subtree
                // off and the search goes on.
                let ok_a = a.certify(checker, i);
                let ok_b = b.certify(checker, j);
                if ok_a && ok_b {
                    let (start_tree, si, goal_tree, gi) = if a_is_start {
                        (&a, i, &b, j)
                    } else {
                        (&b, j, &a, i)
                    };
                    let mut path: Vec<Vec<f64>> = start_tree
                        .branch(si)
                        .into_iter()
                        .map(|k| start_tree.node(k).to_vec())
                        .collect();
                    let mut back: Vec<Vec<f64>> = goal_tree
                        .branch(gi)
                        .into_iter()
                        .map(|k| goal_tree.node(k).to_vec())
                        .collect();
                    back.reverse();
                    // The goal branch in the start branch's values (whole
                    // turns on continuous joints); the connection node
                    // appears at the end of one branch and the start of
                    // the other.
                    if let Some(joint) = path.last() {
                        onto(space, joint, &mut back);
                    }
                    if path.last() == back.first() {
                        back.remove(0);
                    }
                    path.extend(back);
                    return Some(path);
                }
            }
        }
        std::mem::swap(&mut a, &mut b);
        a_is_start = !a_is_start;
    }
    None
}

/// Shifts `branch` by whole turns on the continuous joints so that its
/// first node is `joint`'s own value there (the node where two trees meet,
/// written in each tree's values); the first node then becomes `joint`
/// exactly where they are the same configuration. Other joints are left
/// as they are.
pub(crate) fn onto(space: &Space, joint: &[f64], branch: &mut [Vec<f64>]) {
    let Some(first) = branch.first() else {
        return;
    };
    let turns: Vec<f64> = (0..space.dof())
        .map(|i| {
            if space.is_continuous(i) {
                ((joint[i] - first[i]) / std::f64::consts::TAU).round() * std::f64::consts::TAU
            } else {
                0.0
            }
        })
        .collect();
    if turns.iter().all(|&t| t == 0.0) {
        return;
    }
    for q in branch.iter_mut() {
        for (x, t) in q.iter_mut().zip(&turns) {
            *x += t;
        }
    }
    if space.distance(joint, &branch[0]) <= 1e-12 {
        branch[0] = joint.to_vec();
    }
}

/// A joint vector near the first whose end point is at the given point,
/// if one is found.
pub(crate) type Toward<'a> = dyn FnMut(&[f64], planar_geometry::DVec2) -> Option<Vec<f64>> + 'a;

/// Plans from the start branch to a configuration meeting a task-space
/// goal whose free configurations are rare (most that the IK finds
/// collide): one tree grows from the start as in [`plan`], and whenever a
/// node brings the end point nearer `target` than any before (or now and
/// then, a random node among the nearest), `find` is asked for a free goal
/// configuration near it (the IK seeded by the node, the improved IK where
/// it collides). One that the motion from its node reaches, certified,
/// ends the path. `None` when the budget or the node limit runs out.
#[allow(clippy::too_many_arguments)]
pub(crate) fn plan_to_target(
    checker: &CollisionChecker,
    space: &Space,
    start: &[Vec<f64>],
    target: planar_geometry::DVec2,
    find: &mut dyn FnMut(&[f64]) -> Option<Vec<f64>>,
    toward: &mut Toward<'_>,
    options: &RrtOptions,
    rng: &mut Xoshiro256PlusPlus,
    budget: &Budget,
) -> Option<Vec<Vec<f64>>> {
    use rand::RngExt;
    // How far a task-space extension moves the end point.
    let task_step = 0.05 * checker.robot().max_reach();
    let robot = checker.robot();
    let mut tree = Tree::new(space);
    let mut parent = None;
    for q in start {
        parent = Some(tree.add(q, parent, true));
    }
    if tree.len() == 0 {
        return None;
    }
    let resolution = (options.resolution * robot.max_reach()).max(f64::MIN_POSITIVE);
    let step = options.range * space.extent();
    let min_progress = 0.05 * step;
    // The end point's distance from the target, per node.
    let mut gap: Vec<f64> = (0..tree.len())
        .map(|i| robot.fk(tree.node(i)).translation.distance(target))
        .collect();
    let mut best = gap.iter().copied().fold(f64::INFINITY, f64::min);
    let mut tried_at = f64::INFINITY;
    let mut iteration = 0usize;
    let try_node = |tree: &mut Tree, i: usize, find: &mut dyn FnMut(&[f64]) -> Option<Vec<f64>>| {
        let g = space.toward(tree.node(i), &find(tree.node(i))?);
        if free_prefix(checker, tree.node(i), &g, resolution) < 1.0
            || !checker.check_motion(tree.node(i), &g).is_free()
            || !tree.certify(checker, i)
        {
            return None;
        }
        let mut path: Vec<Vec<f64>> = tree
            .branch(i)
            .into_iter()
            .map(|k| tree.node(k).to_vec())
            .collect();
        path.push(g);
        Some(path)
    };
    while tree.len() < options.max_nodes {
        iteration += 1;
        if iteration.is_multiple_of(8) && budget.expired() {
            return None;
        }
        // Now and then a task-space extension: a node near the goal (the
        // nearest, or one within twice its distance) moves its end point
        // a step towards the target, by the IK seeded at the node (the
        // paper's end-point interpolation, from the tree).
        let sample = if rng.random::<f64>() < 0.3 {
            let near: Vec<usize> = (0..tree.len())
                .filter(|&k| tree.alive[k] && gap[k] <= 1.5 * best + 1e-9)
                .collect();
            near.get(rng.random_range(0..near.len().max(1)))
                .and_then(|&k| {
                    let from = robot.fk(tree.node(k)).translation;
                    let d = from.distance(target);
                    let point = from + (target - from) * (task_step / d.max(task_step)).min(1.0);
                    toward(tree.node(k), point)
                })
        } else {
            None
        };
        let sample = sample.unwrap_or_else(|| robot.sample(rng));
        let new = match extend(
            checker,
            space,
            &mut tree,
            &sample,
            step,
            min_progress,
            resolution,
        ) {
            Extend::Trapped => None,
            Extend::Advanced(i) | Extend::Reached(i) => Some(i),
        };
        while gap.len() < tree.len() {
            let k = gap.len();
            gap.push(robot.fk(tree.node(k)).translation.distance(target));
        }
        if let Some(i) = new {
            let d = gap[i];
            if d < best {
                best = d;
                // Ask again only when the end point came clearly closer.
                if d < 0.9 * tried_at {
                    tried_at = d;
                    if let Some(path) = try_node(&mut tree, i, find) {
                        return Some(path);
                    }
                }
            }
        }
        if iteration.is_multiple_of(64) {
            // A random node among those whose end point is within twice the
            // best distance.
            let near: Vec<usize> = (0..tree.len())
                .filter(|&k| tree.alive[k] && gap[k] <= 2.0 * best + 1e-9)
                .collect();
            if !near.is_empty() {
                let k = near[rng.random_range(0..near.len())];
                if let Some(path) = try_node(&mut tree, k, find) {
                    return Some(path);
                }
            }
        }
    }
    None
}
