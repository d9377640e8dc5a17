//! A bidirectional projection planner after KPIECE (Şucan and Kavraki,
//! 2009; OMPL's BKPIECE1), searched with cheap checks and certified on the
//! path it returns.
//!
//! **Why.** RRT-Connect extends the node nearest a uniform sample: on a
//! long chain in a tight channel with self-collision almost every uniform
//! sample is a knotted chain, and the nearest node is pulled towards it
//! and blocked at once. A projection planner instead chooses *where* to
//! expand from: every node is put in a cell of a coarse grid over a
//! projection of the configuration, here the plane positions of the
//! chain's middle joint and its end point (workspace-guided: two chain
//! points say where the arm is, whatever its joint count), and the planner
//! expands from the cells that are least covered and on the frontier of
//! what has been reached, from a recent node of the cell, towards a sample
//! near it. Motions that are blocked keep their free part when it is long
//! enough; cells whose expansions fail lose score, so the search turns to
//! the ones that make progress.
//!
//! **Two trees.** One tree grows from the start (its branch from the
//! paper's method), one from every goal configuration (with its retreat
//! branch), alternately. A node that lands in a cell the other tree also
//! covers is joined to that cell's nearest node of the other tree by one
//! straight motion, and now and then a new node tries the nearest node of
//! the other tree anywhere (the goal bias of KPIECE1).
//!
//! **Lazy certification**, as in [`crate::rrt`]: while searching, a motion
//! is judged by its configurations at a spacing of
//! [`KpieceOptions::resolution`] (no point of the arm moves farther than
//! that between two of them); when the trees meet, the path is
//! pre-shortened (`pre_shorten`: from each vertex the farthest later one
//! a straight motion reaches) and only the motions it keeps are certified
//! by [`CollisionChecker::check_motion`]: its long jumps, and the search's
//! own edges where no jump passes (each edge once, in its tree). Most of
//! the search's many short edges are jumped over and never certified. An
//! edge that fails cuts its child's subtree off its tree and the search
//! goes on; so every motion returned is proven free.
//!
//! **Continuous joints** are steered the short way round
//! ([`Space::toward`]): a sample near a node is drawn around its value as
//! written, a joining motion goes to the image of the other tree's node
//! nearest this one, and the goal tree's branch is then shifted by the
//! same whole turns (a shift that leaves every configuration, and so every
//! certified motion, the same; the shifted edges are certified again all
//! the same).
//!
//! **Deterministic**: every choice comes from the seeded generator and the
//! grid is only looked up, never iterated, so the same inputs give the
//! same path; the search stops by its count of expansions
//! ([`KpieceOptions::max_expansions`]), the wall clock only cancels.

use std::cmp::Ordering;
use std::collections::{BinaryHeap, HashMap};

use planar_collision::CollisionChecker;
use planar_geometry::DVec2;
use rand::RngExt;
use rand::rngs::Xoshiro256PlusPlus;

use crate::budget::Budget;
use crate::nodes::Nodes;
use crate::rrt::free_prefix;
use crate::smooth::sampled_free;
use crate::space::Space;

mod projection;
mod tree;

use projection::*;
use tree::*;

/// Options of the projection planner ([`crate::Method::Kpiece`], and the
/// sampling stage of [`crate::Method::Full`] for long chains).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KpieceOptions {
    /// Half-width of the box around a node a target is drawn from, per
    /// joint, as a fraction of the joint space's extent (the diagonal of
    /// the limits box in the weighted metric of [`Space`]), clamped to the
    /// limits. 0.1: OMPL's 0.2 makes it nearly the whole box on a long
    /// chain (each joint of horn-30 within +-6.9 rad), where almost every
    /// target is a knotted chain; half of it took horn-30-self's median
    /// from over 400,000 expansions to 44,000 (seeds 0-4).
    pub range: f64,
    /// Most expansions (one lazily checked motion each, blocked or not)
    /// before giving up: the planner's count of work.
    pub max_expansions: usize,
    /// Spacing of the configurations a motion is judged by while
    /// searching, as a fraction of the robot's reach: the largest distance
    /// any point of the arm moves between two of them. Paths are certified
    /// exactly whatever it is.
    pub resolution: f64,
    /// Side of a grid cell of the projection, as a fraction of the robot's
    /// maximum reach (the projection is in length units).
    pub cell_size: f64,
    /// The least free fraction of a blocked motion that is kept as a new
    /// node (OMPL: 0.2).
    pub min_valid_fraction: f64,
    /// [`KpieceOptions::min_valid_fraction`] on an arm with a continuous
    /// joint. 0.1: its targets are not clamped by limits, so its motions
    /// are longer and more often blocked early; keeping shorter free parts
    /// took horn-30-continuous from 5,519,000 expansions to success over
    /// seeds 0-19 to 645,000 (slowest seed 1,162,000 -> 117,000) and
    /// horn-20-continuous from 207,000 to 114,000, where on horn-30-self
    /// (+-180 degree joints) 0.1 was worse than 0.2 (2,086,000 against
    /// 1,718,000).
    pub continuous_min_valid_fraction: f64,
    /// The least fraction of expansions from the frontier cells (those
    /// with a missing neighbour) (OMPL: 0.9).
    pub border_fraction: f64,
    /// What a cell's score is multiplied by when an expansion from it fails
    /// (OMPL: 0.5).
    pub failed_expansion_factor: f64,
    /// The fraction of new nodes that try the nearest node of the other
    /// tree, wherever it is (the goal bias).
    pub goal_bias: f64,
    /// Whether the goal tree grows too (else only the start tree grows,
    /// as in KPIECE1, and the goal branches are targets).
    pub bidirectional: bool,
    /// Whether the goal tree grows for a task-space goal (a pose or a
    /// position) whatever [`KpieceOptions::bidirectional`] says. Its goal
    /// configurations are a few of the goal's many, the IK's, not the goal
    /// itself, so leaning one tree towards them (KPIECE1's goal distance)
    /// guides less than for a joint-vector goal, and the region around
    /// them is often as narrow as the start's: on constricted-20-self one
    /// tree solved 0 of 20 seeds in the default budget.
    pub bidirectional_targets: bool,
    /// Whether the grid of a task-space goal's search is over the chain's
    /// points in the plane (its middle joint and end point) whatever
    /// [`KpieceOptions::random_projection`] says: where the goal is a
    /// point of the plane, where the chain lies is what tells cells apart
    /// (constricted-20-self: 9 of seeds 0-9 solved in 5 s, median 1.7 s,
    /// against 7, median 2.9 s, with the random projection).
    pub workspace_targets: bool,
    /// Whether the grid is over a random projection of the joint values
    /// (cells `cell_size` / 2 of the extent of samples) rather than the
    /// chain's points.
    pub random_projection: bool,
    /// OMPL's sampling near a node: every joint within range x the
    /// extent (nearly the whole box on a long chain).
    pub wide: bool,
    /// Expansions of the first search; when it fails, the search starts
    /// again from fresh trees with a fresh projection, each round half as
    /// long again as the last (0: one search). A search's time to success
    /// has a long tail, which restarts cut.
    pub restart_expansions: usize,
    /// A search whose trees hold more nodes than this per growing tree
    /// starts again (0: no bound): spreading over a wide free region
    /// without meeting is the usual way a search fails.
    pub restart_nodes: usize,
    /// The fraction of expansions that draw their target near the node
    /// instead: each joint moving the points beyond it by about
    /// `local_range` x the reach. A chain lying in a corridor moves only
    /// so; a chain in a horn needs the wide targets.
    pub local_fraction: f64,
    /// See [`KpieceOptions::local_fraction`].
    pub local_range: f64,
}

impl Default for KpieceOptions {
    fn default() -> KpieceOptions {
        KpieceOptions {
            range: 0.1,
            max_expansions: 2_000_000,
            resolution: 0.1,
            cell_size: 0.15,
            min_valid_fraction: 0.2,
            continuous_min_valid_fraction: 0.1,
            border_fraction: 0.9,
            failed_expansion_factor: 0.5,
            goal_bias: 0.05,
            bidirectional: false,
            bidirectional_targets: true,
            workspace_targets: true,
            random_projection: true,
            wide: true,
            restart_expansions: 30_000,
            restart_nodes: 1000,
            local_fraction: 0.0,
            local_range: 0.05,
        }
    }
}

/// Per joint, the half-width of the box a target is drawn from around a
/// node: `wide`, `range` x the diagonal of the limits box
/// ([`Space::extent`], a continuous joint spanning its turn) over the
/// joint's weight, at most pi for a continuous joint; else each
/// joint moves the points beyond it by about `range` x the reach (a
/// revolute joint by range x reach / the reach beyond it, at most pi; a
/// prismatic one by range x reach). A joint of zero weight (a fixed
/// range) does not move.
fn half_widths(
    robot: &planar_kinematics::Robot,
    space: &Space,
    options: &KpieceOptions,
    wide: bool,
) -> Vec<f64> {
    let dof = space.dof();
    let reach = robot.max_reach().max(f64::MIN_POSITIVE);
    let joints = robot.joints();
    let extent = space.extent();
    (0..dof)
        .map(|i| {
            if space.weights()[i] == 0.0 {
                0.0
            } else if wide {
                // A continuous joint has nothing beyond half a turn either
                // way; a limited one is clamped to its limits.
                let h = options.range * extent / space.weights()[i];
                if space.is_continuous(i) {
                    h.min(std::f64::consts::PI)
                } else {
                    h
                }
            } else if joints[i].is_revolute() {
                let beyond: f64 = joints[i..].iter().map(|j| j.max_h()).sum();
                (options.range * reach / beyond.max(1e-3 * reach)).min(std::f64::consts::PI)
            } else {
                options.range * reach
            }
        })
        .collect()
}

/// A target around `q`: each joint uniform within `widths` of its value,
/// clamped to its limits (a continuous joint is not clamped).
fn draw_target(
    space: &Space,
    q: &[f64],
    widths: &[f64],
    rng: &mut Xoshiro256PlusPlus,
    target: &mut [f64],
) {
    for (i, t) in target.iter_mut().enumerate() {
        let x = q[i] + widths[i] * (2.0 * rng.random::<f64>() - 1.0);
        *t = if space.is_continuous(i) {
            x
        } else {
            x.clamp(space.min()[i], space.max()[i])
        };
    }
}

/// Plans from the start branch (a chain of free configurations from the
/// start, consecutive motions certified, the start first) to any of the
/// goal branches (each a chain of free configurations from a goal
/// configuration, consecutive motions certified, the goal first); the
/// path's vertices, every motion between them certified, or `None` when
/// the budget or the expansion count runs out. The path ends at a goal
/// configuration, or at an image of one by whole turns of continuous
/// joints.
#[allow(clippy::too_many_arguments)]
pub(crate) fn plan(
    checker: &CollisionChecker,
    space: &Space,
    start: &[Vec<f64>],
    goals: &[Vec<Vec<f64>>],
    mut target: Option<&mut TargetGoal<'_>>,
    options: &KpieceOptions,
    rng: &mut Xoshiro256PlusPlus,
    budget: &Budget,
) -> Option<Vec<Vec<f64>>> {
    let mut left = options.max_expansions;
    let mut round = if options.restart_expansions == 0 {
        usize::MAX
    } else {
        options.restart_expansions
    };
    while left > 0 && !budget.expired() {
        let n = round.min(left);
        let hook = target.as_deref_mut();
        match attempt(checker, space, start, goals, hook, options, rng, budget, n) {
            Ok(path) => return Some(path),
            Err(used) => left -= used.clamp(1, n),
        }
        round = round.saturating_add(round / 2);
    }
    None
}

/// One search from fresh trees with a fresh projection, of at most
/// `expansions` expansions.
#[allow(clippy::too_many_arguments)]
fn attempt(
    checker: &CollisionChecker,
    space: &Space,
    start: &[Vec<f64>],
    goals: &[Vec<Vec<f64>>],
    mut goal_point: Option<&mut TargetGoal<'_>>,
    options: &KpieceOptions,
    rng: &mut Xoshiro256PlusPlus,
    budget: &Budget,
    expansions: usize,
) -> Result<Vec<Vec<f64>>, usize> {
    let dof = space.dof();
    // A task-space goal: the grid over the chain's points in the plane.
    let projection = if goal_point.is_some() && options.workspace_targets {
        let workspace = KpieceOptions {
            random_projection: false,
            ..*options
        };
        Projection::new(checker, space, &workspace, rng)
    } else {
        Projection::new(checker, space, options, rng)
    };
    let dims = projection.dims();
    let mut scratch = Vec::with_capacity(dof + 1);
    let mut a = Tree::new(dof);
    let mut parent = None;
    for q in start {
        let c = projection.coord(checker, q, &mut scratch);
        parent = Some(a.add(q, parent, true, c, dims, 0, 0.0));
    }
    let mut b = Tree::new(dof);
    for branch in goals {
        let mut parent = None;
        for q in branch {
            let c = projection.coord(checker, q, &mut scratch);
            parent = Some(b.add(q, parent, true, c, dims, 0, 0.0));
        }
    }
    // Without goal configurations (rare ones, none found beforehand) the
    // task-space goal alone ends the search: one tree.
    if a.len() == 0 || (b.len() == 0 && goal_point.is_none()) {
        return Err(expansions);
    }
    let bidirectional = (options.bidirectional
        || (goal_point.is_some() && options.bidirectional_targets))
        && b.len() > 0;
    let node_bound = options
        .restart_nodes
        .saturating_mul(if bidirectional { 2 } else { 1 });
    let robot = checker.robot();
    // The least free fraction of a blocked motion kept.
    let min_valid = if (0..dof).any(|i| space.is_continuous(i)) {
        options.continuous_min_valid_fraction
    } else {
        options.min_valid_fraction
    };
    let resolution = (options.resolution * robot.max_reach()).max(f64::MIN_POSITIVE);
    let reach = robot.max_reach().max(f64::MIN_POSITIVE);
    let half_width = half_widths(robot, space, options, options.wide);
    let near_width = half_widths(
        robot,
        space,
        &KpieceOptions {
            range: options.local_range,
            ..*options
        },
        false,
    );
    let goal_centres: Vec<Vec<DVec2>> = goals
        .iter()
        .filter_map(|g| g.first())
        .map(|g| robot.joint_centres(g))
        .collect();
    // Whether `a` is the start tree.
    let mut a_is_start = true;
    // The end point's least distance from a task-space goal at which the
    // IK was asked.
    let mut tried_at = f64::INFINITY;
    let mut target = vec![0.0; dof];
    for iteration in 1..=expansions {
        if iteration.is_multiple_of(8) && budget.expired() {
            return Err(expansions);
        }
        if node_bound > 0 && a.len() + b.len() > node_bound {
            // The trees spread over a wide free region without meeting.
            return Err(iteration);
        }
        let Some((cell, from)) = a.select(rng, options.border_fraction, dims) else {
            return Err(expansions);
        };
        // A target near the node, within the limits; now and then the
        // other tree's nearest root (KPIECE1's goal bias).
        let q = a.node(from).to_vec();
        let toward_other = rng.random::<f64>() < options.goal_bias;
        let root = if toward_other {
            let roots = (0..b.len()).filter(|&k| b.parent[k].is_none());
            b.nearest_of(space, &q, roots)
        } else {
            None
        };
        if let Some(r) = root {
            target = space.toward(&q, b.node(r));
        } else {
            let widths = if rng.random::<f64>() < options.local_fraction {
                &near_width
            } else {
                &half_width
            };
            draw_target(space, &q, widths, rng, &mut target);
        }
        // A motion blocked at the least fraction kept is rejected whatever
        // comes before: one configuration decides most expansions.
        let s = if min_valid > 0.0
            && min_valid < 1.0
            && !checker.is_free(&Space::lerp(&q, &target, min_valid))
        {
            0.0
        } else {
            free_prefix(checker, &q, &target, resolution)
        };
        if s < min_valid || s <= 0.0 {
            let c = &mut a.cells[cell];
            c.score *= options.failed_expansion_factor;
            a.push(cell, dims);
        } else {
            let new_q = if s >= 1.0 {
                target.clone()
            } else {
                Space::lerp(&q, &target, s)
            };
            let coord = projection.coord(checker, &new_q, &mut scratch);
            // KPIECE1 favours new cells near the goal (one tree only):
            // the chain's distance from the nearest goal root, the joint
            // centres' distances summed, in reaches.
            let d = if bidirectional {
                0.0
            } else if goal_centres.is_empty() {
                // Only a task-space goal: the end point's distance from
                // it, in reaches, counted as if every joint centre were
                // that far in proportion to its place on the chain (the
                // sum over the centres of i / n x the gap is about n / 2
                // gaps), so it weighs as the centres' sum does.
                goal_point.as_deref().map_or(0.0, |g| {
                    let gap = robot.fk(&new_q).translation.distance(g.point);
                    0.5 * dof as f64 * gap / reach
                })
            } else {
                robot.joint_centres_into(&new_q, &mut scratch);
                goal_centres
                    .iter()
                    .map(|g| {
                        g.iter()
                            .zip(&scratch)
                            .map(|(x, y)| x.distance(*y))
                            .sum::<f64>()
                    })
                    .fold(f64::INFINITY, f64::min)
                    / reach
            };
            let new = a.add(&new_q, Some(from), false, coord, dims, iteration, d);
            // Join the other tree: its nearest node in the same cell, or,
            // now and then, its nearest node anywhere.
            let other = match b.index.get(&coord) {
                Some(&c) => b.nearest_of(space, &new_q, b.cells[c].motions.iter().copied()),
                None => None,
            };
            let other = match other {
                Some(o) => Some(o),
                None if toward_other || rng.random::<f64>() < options.goal_bias => {
                    b.nearest_of(space, &new_q, 0..b.len())
                }
                None => None,
            };
            if let Some(o) = other {
                let found = if a_is_start {
                    join(
                        checker,
                        space,
                        (&mut a, new),
                        (&mut b, o),
                        resolution,
                        budget,
                    )
                } else {
                    join(
                        checker,
                        space,
                        (&mut b, o),
                        (&mut a, new),
                        resolution,
                        budget,
                    )
                };
                if let Some(path) = found {
                    return Ok(path);
                }
            }
            if a_is_start && let Some(goal) = goal_point.as_deref_mut() {
                let gap = robot.fk(&new_q).translation.distance(goal.point);
                if gap < 0.9 * tried_at {
                    tried_at = gap;
                    if let Some(g) = (goal.find)(&new_q)
                        && free_prefix(checker, &new_q, &g, resolution) >= 1.0
                        && checker.check_motion(&new_q, &g).is_free()
                    {
                        // The branch's edges are certified lazily, only
                        // where pre-shortening keeps them (see `join`).
                        let nodes = a.branch(new);
                        let mut path: Vec<Vec<f64>> =
                            nodes.iter().map(|&k| a.node(k).to_vec()).collect();
                        path.push(g);
                        let last = nodes.len() - 1;
                        let shortened =
                            pre_shorten(checker, space, path, resolution, budget, |k, _, _| {
                                k == last || a.certify_edge(checker, nodes[k + 1])
                            });
                        if let Some(path) = shortened {
                            return Ok(path);
                        }
                    }
                }
            }
        }
        if bidirectional {
            std::mem::swap(&mut a, &mut b);
            a_is_start = !a_is_start;
        }
    }
    Err(expansions)
}

/// A cheap shortening of the path the trees gave (their edges zigzag
/// towards random targets): from each vertex, the farthest later vertex
/// that one straight motion reaches, judged lazily first and then
/// certified; a motion that fails certification is passed over for a
/// nearer vertex, down to the next one, whose motion the path had:
/// `certify_edge(k, a, b)` certifies the path's own motion from vertex
/// `k` (`a`) to `k + 1` (`b`), or says it is certified already, and where it fails the path
/// is given up (`None`). So the path's own motions need not be certified
/// beforehand: only those the shortening keeps are, which on a long chain
/// are few of the search's many short edges. Every motion of the result
/// is certified.
pub(crate) fn pre_shorten(
    checker: &CollisionChecker,
    space: &Space,
    path: Vec<Vec<f64>>,
    resolution: f64,
    budget: &Budget,
    mut certify_edge: impl FnMut(usize, &[f64], &[f64]) -> bool,
) -> Option<Vec<Vec<f64>>> {
    let Some(first) = path.first() else {
        return Some(path);
    };
    let mut out = vec![first.clone()];
    let mut i = 0;
    while i + 1 < path.len() {
        let mut next = None;
        if !budget.expired() {
            for j in (i + 2..path.len()).rev() {
                // Whole turns of continuous joints stay as the path has
                // them: the motion is the one between the values written.
                let (a, b) = (&path[i], &path[j]);
                if space.distance2(a, b) == 0.0 && a != b {
                    continue;
                }
                if sampled_free(checker, a, b, resolution) && checker.check_motion(a, b).is_free() {
                    next = Some(j);
                    break;
                }
            }
        }
        let next = match next {
            Some(j) => j,
            None if certify_edge(i, &path[i], &path[i + 1]) => i + 1,
            None => return None,
        };
        out.push(path[next].clone());
        i = next;
    }
    Some(out)
}

/// A task-space goal (a pose or position of the end point), besides its
/// goal configurations: a node of the start tree that brings the end point
/// clearly nearer `point` than any before is handed to `find` (the IK
/// seeded by the node), and a free goal configuration its straight motion
/// reaches, certified, ends the path (as [`crate::rrt::plan_to_target`]
/// does). Goals whose configurations are many find them this way where
/// the few drawn beforehand are hard to reach.
pub(crate) struct TargetGoal<'a> {
    /// The goal's end point.
    pub(crate) point: DVec2,
    /// A free configuration meeting the goal near the one given.
    pub(crate) find: &'a mut dyn FnMut(&[f64]) -> Option<Vec<f64>>,
}

/// Tries to join node `si` of the start tree to node `gi` of the goal
/// tree by one straight motion (to the image of `gi` nearest `si`),
/// judged by samples; the path from the start to a goal, pre-shortened
/// ([`pre_shorten`]), or `None`. The branches' edges and the joining
/// motion are certified lazily, only where the pre-shortened path keeps
/// them (each edge once, in its tree); a failed edge cuts its subtree off
/// and gives `None`, and the search goes on.
fn join(
    checker: &CollisionChecker,
    space: &Space,
    (start, si): (&mut Tree, usize),
    (goal, gi): (&mut Tree, usize),
    resolution: f64,
    budget: &Budget,
) -> Option<Vec<Vec<f64>>> {
    let qs = start.node(si).to_vec();
    let image = space.toward(&qs, goal.node(gi));
    if free_prefix(checker, &qs, &image, resolution) < 1.0 {
        return None;
    }
    // The goal tree's branch from `gi` to its root, shifted by the whole
    // turns that took `gi` to its image.
    let shift: Vec<f64> = image
        .iter()
        .zip(goal.node(gi))
        .map(|(x, y)| x - y)
        .collect();
    let shifted = shift.iter().any(|&d| d != 0.0);
    let back_nodes: Vec<usize> = goal.branch(gi).into_iter().rev().collect();
    let mut back: Vec<Vec<f64>> = back_nodes
        .iter()
        .map(|&k| {
            let mut q = goal.node(k).to_vec();
            if shifted {
                for (x, d) in q.iter_mut().zip(&shift) {
                    *x += d;
                }
            }
            q
        })
        .collect();
    back[0] = image;
    let start_nodes = start.branch(si);
    let mut path: Vec<Vec<f64>> = start_nodes
        .iter()
        .map(|&k| start.node(k).to_vec())
        .collect();
    path.extend(back);
    // The path's motion from vertex k to k + 1: the start tree's edge into
    // its node k + 1, then the joining motion, then the goal tree's edge
    // from its node to that node's parent.
    let joining = start_nodes.len() - 1;
    pre_shorten(checker, space, path, resolution, budget, |k, a, b| {
        if k < joining {
            start.certify_edge(checker, start_nodes[k + 1])
        } else if k == joining {
            checker.check_motion(a, b).is_free()
        } else {
            // A shift by whole turns leaves every configuration as it
            // was, but rounds the values: certify the shifted motion too.
            goal.certify_edge(checker, back_nodes[k - joining - 1])
                && (!shifted || checker.check_motion(a, b).is_free())
        }
    })
}

#[cfg(test)]
mod tests {
    use std::time::Duration;

    use planar_collision::{Goal, Scene};
    use planar_geometry::{Polygon, Transform2};
    use planar_kinematics::{Joint, Robot, seeded_rng};

    use super::*;

    fn config_scene(name: &str) -> Scene {
        let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join(format!("../../configs/scenes/{name}.toml"));
        Scene::load(path).unwrap()
    }

    fn search(scene: &Scene, seed: u64) -> Option<Vec<Vec<f64>>> {
        let Goal::Q(goal) = scene.goal() else {
            panic!("a joint goal")
        };
        plan(
            scene.checker(),
            &Space::new(scene.robot()),
            &[scene.start().to_vec()],
            &[vec![goal.clone()]],
            None,
            &KpieceOptions::default(),
            &mut seeded_rng(seed),
            &Budget::new(Duration::from_secs(60)),
        )
    }

    /// Every motion of `path` proven free by the certified check.
    fn assert_certified(scene: &Scene, path: &[Vec<f64>]) {
        for (k, w) in path.windows(2).enumerate() {
            assert!(
                scene.checker().check_motion(&w[0], &w[1]).is_free(),
                "motion {k} of {} is not free",
                path.len() - 1
            );
        }
    }

    /// On an arm of continuous joints blocked motions keep shorter free
    /// parts ([`KpieceOptions::continuous_min_valid_fraction`]): with the
    /// limited arms' 0.2, horn-30-continuous needed about 8 times the
    /// expansions over seeds 0-19 (`search_probe full`), so that a few
    /// seeds missed the default 5 s.
    #[test]
    fn continuous_chains_keep_shorter_free_parts() {
        let scene = config_scene("horn-30-continuous");
        let Goal::Q(goal) = scene.goal() else {
            panic!("a joint goal")
        };
        let options = KpieceOptions {
            max_expansions: 40_000,
            ..KpieceOptions::default()
        };
        let solved = (0..6)
            .filter(|&seed| {
                let path = plan(
                    scene.checker(),
                    &Space::new(scene.robot()),
                    &[scene.start().to_vec()],
                    &[vec![goal.clone()]],
                    None,
                    &options,
                    &mut seeded_rng(seed),
                    &Budget::new(Duration::from_secs(60)),
                );
                if let Some(path) = &path {
                    assert_certified(&scene, path);
                }
                path.is_some()
            })
            .count();
        assert!(solved >= 4, "{solved} of 6 seeds in 40,000 expansions");
    }

    #[test]
    fn the_self_collision_horn_is_solved_certified_and_deterministic() {
        let scene = config_scene("horn-10-self");
        let Goal::Q(goal) = scene.goal() else {
            panic!("a joint goal")
        };
        let path = search(&scene, 3).expect("a path");
        assert_eq!(path[0].as_slice(), scene.start());
        assert_eq!(path.last(), Some(goal));
        assert_certified(&scene, &path);
        assert_eq!(
            search(&scene, 3),
            Some(path.clone()),
            "same seed, same path"
        );
        // Another seed searches differently (and is certified too).
        let other = search(&scene, 4).expect("a path");
        assert_certified(&scene, &other);
        assert_ne!(other, path);
    }

    /// A two-link arm whose first joint is continuous, from 3 rad to -3 rad
    /// (as written, 6 rad apart; the short way, 0.28 rad through pi), with
    /// a block on the long way (where the first link points along +x).
    fn wrap_scene() -> Scene {
        let robot = Robot::new(
            "wrap",
            Transform2::IDENTITY,
            vec![
                Joint::continuous(1.0).unwrap(),
                Joint::revolute(1.0, [-1.5, 1.5]).unwrap(),
            ],
        )
        .unwrap();
        let block = Polygon::new(vec![
            DVec2::new(0.5, -0.3),
            DVec2::new(1.6, -0.3),
            DVec2::new(1.6, 0.3),
            DVec2::new(0.5, 0.3),
        ])
        .unwrap();
        Scene::new(
            robot,
            vec![block],
            0.0,
            vec![3.0, 0.0],
            Goal::Q(vec![-3.0, 0.0]),
        )
        .unwrap()
    }

    #[test]
    fn a_continuous_joint_goes_the_short_way_round() {
        let scene = wrap_scene();
        // The straight motion as written turns the long way, into the block.
        assert!(
            !scene
                .checker()
                .check_motion(&[3.0, 0.0], &[-3.0, 0.0])
                .is_free()
        );
        for seed in 0..4 {
            let path = search(&scene, seed).expect("a path");
            assert_eq!(path[0], vec![3.0, 0.0]);
            assert_certified(&scene, &path);
            // The goal is met modulo a turn.
            let last = path.last().unwrap();
            let turns = (last[0] + 3.0) / std::f64::consts::TAU;
            assert!((turns - turns.round()).abs() < 1e-9, "{last:?}");
            assert!((last[1]).abs() < 1e-12, "{last:?}");
            // Through pi: joint 1 never comes near 0 (where the block is).
            for q in &path {
                assert!(q[0] > 1.0, "the long way round: {path:?}");
            }
        }
    }

    /// An arm of continuous joints only: its sampling box is as wide as for
    /// limits of one turn (it was 0, the extent measured the short way
    /// round, and the search never moved off its roots).
    #[test]
    fn continuous_joints_sample_over_their_turn() {
        let limited = Robot::new(
            "r",
            Transform2::IDENTITY,
            vec![Joint::revolute(1.0, [-std::f64::consts::PI, std::f64::consts::PI]).unwrap(); 4],
        )
        .unwrap();
        let endless = Robot::new(
            "c",
            Transform2::IDENTITY,
            vec![Joint::continuous(1.0).unwrap(); 4],
        )
        .unwrap();
        let options = KpieceOptions::default();
        let a = half_widths(&limited, &Space::new(&limited), &options, true);
        let b = half_widths(&endless, &Space::new(&endless), &options, true);
        let expected = options.range * 4.0 * std::f64::consts::PI;
        assert!(expected < std::f64::consts::PI);
        for (x, y) in a.iter().zip(&b) {
            assert!((x - expected).abs() < 1e-12, "{a:?}");
            assert!((y - expected).abs() < 1e-12, "{b:?}");
        }
    }

    /// On horn-30-self (30 joints of +-180 degrees) the default range
    /// keeps most of a target's joint values off the limits: OMPL's 0.2
    /// (+-6.9 rad, clamped) put 54% of them on a limit, knotted chains
    /// that almost every expansion failed towards.
    #[test]
    fn long_chain_targets_stay_mostly_off_the_limits() {
        let scene = config_scene("horn-30-self");
        let space = Space::new(scene.robot());
        let options = KpieceOptions::default();
        let widths = half_widths(scene.robot(), &space, &options, options.wide);
        let mut rng = seeded_rng(5);
        let q = scene.start().to_vec();
        let mut target = vec![0.0; q.len()];
        let (mut at_limits, mut all) = (0, 0);
        for _ in 0..200 {
            draw_target(&space, &q, &widths, &mut rng, &mut target);
            for (i, &t) in target.iter().enumerate() {
                all += 1;
                if t == space.min()[i] || t == space.max()[i] {
                    at_limits += 1;
                }
            }
        }
        let share = at_limits as f64 / all as f64;
        assert!(
            share < 0.15,
            "{:.0}% of the values on a limit",
            100.0 * share
        );
        // Still a wide draw: joints move by about a radian or more.
        let moved: f64 = target.iter().zip(&q).map(|(t, x)| (t - x).abs()).sum();
        assert!(moved / q.len() as f64 > 0.5, "{moved}");
    }

    #[test]
    fn pre_shortening_keeps_every_motion_certified() {
        let scene = config_scene("horn-10-self");
        let checker = scene.checker();
        let space = Space::new(scene.robot());
        // A certified zigzag: the start, a point a little way along each
        // joint and back, repeated.
        let start = scene.start().to_vec();
        let mut path = vec![start.clone()];
        for k in 0..6 {
            let mut q = start.clone();
            q[k % 3 + 7] += 0.02;
            path.push(q);
            path.push(start.clone());
        }
        assert_certified(&scene, &path);
        let short = pre_shorten(
            checker,
            &space,
            path.clone(),
            0.1 * scene.robot().max_reach(),
            &Budget::new(Duration::from_secs(60)),
            |_, _, _| true,
        )
        .unwrap();
        assert_certified(&scene, &short);
        assert!(short.len() < path.len(), "{} vertices", short.len());
        assert_eq!(short.first(), path.first());
        assert_eq!(short.last(), path.last());
    }

    /// Without goal configurations (free ones rare, none found beforehand)
    /// a task-space goal alone ends the search: one tree grows, nodes that
    /// come near the goal are handed to `find`. The search gave up at once
    /// before (no goal tree), and the planner fell back on RRT, which
    /// rarely solves long chains that may not cross.
    #[test]
    fn a_task_space_goal_without_goal_configurations_is_searched_for() {
        let scene = config_scene("corridor-10-self");
        let Goal::Target(target) = *scene.goal() else {
            panic!("a task-space goal")
        };
        let checker = scene.checker();
        let robot = scene.robot();
        let local = planar_ik_projection::DlsOptions {
            restarts: 0,
            iterations: 30,
            ..planar_ik_projection::DlsOptions::default()
        };
        for seed in 0..2 {
            let mut asked = 0;
            let mut find = |q: &[f64]| {
                asked += 1;
                planar_ik_projection::dls_solve(robot, &target, Some(q), &local)
                    .filter(|g| checker.is_free(g))
            };
            let mut goal = TargetGoal {
                point: target.position(),
                find: &mut find,
            };
            let path = plan(
                checker,
                &Space::new(robot),
                &[scene.start().to_vec()],
                &[],
                Some(&mut goal),
                &KpieceOptions::default(),
                &mut seeded_rng(seed),
                &Budget::new(Duration::from_secs(60)),
            )
            .expect("a path");
            assert!(asked > 0);
            assert_eq!(path[0].as_slice(), scene.start());
            let end = robot.fk(path.last().unwrap()).translation;
            assert!(end.distance(target.position()) < 1e-6, "{end:?}");
            assert_certified(&scene, &path);
        }
    }

    /// A chain of nodes `path[1..]` hung below a root `path[0]`, none of
    /// their edges certified, all in one cell.
    fn chain_tree(path: &[Vec<f64>]) -> Tree {
        let mut tree = Tree::new(path[0].len());
        let mut parent = None;
        for q in path {
            parent = Some(tree.add(q, parent, false, [0; 4], 2, 0, 0.0));
        }
        tree
    }

    /// Joining certifies lazily: the search's short edges that the
    /// pre-shortened path jumps over are never certified (here most of a
    /// zigzag of 12), and the path returned is certified all the same.
    #[test]
    fn a_join_certifies_only_the_edges_it_keeps() {
        let scene = config_scene("horn-10-self");
        let checker = scene.checker();
        let space = Space::new(scene.robot());
        let start = scene.start().to_vec();
        let mut zigzag = vec![start.clone()];
        for k in 0..6 {
            let mut q = start.clone();
            q[k % 3 + 7] += 0.02;
            zigzag.push(q);
            zigzag.push(start.clone());
        }
        let mut goal_root = start.clone();
        goal_root[9] -= 0.02;
        let mut a = chain_tree(&zigzag);
        let mut b = chain_tree(&[goal_root.clone()]);
        let last = zigzag.len() - 1;
        let resolution = 0.1 * scene.robot().max_reach();
        let budget = Budget::new(Duration::from_secs(60));
        let path = join(
            checker,
            &space,
            (&mut a, last),
            (&mut b, 0),
            resolution,
            &budget,
        )
        .expect("a path");
        assert_certified(&scene, &path);
        assert_eq!(path.first(), Some(&start));
        assert_eq!(path.last(), Some(&goal_root));
        let certified = (1..a.len()).filter(|&k| a.certified[k]).count();
        assert!(certified < 3, "{certified} of {last} edges certified");
    }

    /// Where the pre-shortened path keeps an edge of the search that is
    /// blocked, the join gives up and cuts the edge's subtree off (the
    /// search goes on without it): a two-link arm swinging its first link
    /// through a block on the +x axis.
    #[test]
    fn a_join_through_a_blocked_edge_cuts_it_off() {
        let robot = Robot::new(
            "b",
            Transform2::IDENTITY,
            vec![
                Joint::revolute(1.0, [-3.0, 3.0]).unwrap(),
                Joint::revolute(0.5, [-3.0, 3.0]).unwrap(),
            ],
        )
        .unwrap();
        let block = Polygon::new(vec![
            DVec2::new(1.2, -0.2),
            DVec2::new(2.0, -0.2),
            DVec2::new(2.0, 0.2),
            DVec2::new(1.2, 0.2),
        ])
        .unwrap();
        let checker = CollisionChecker::new(robot, vec![block], 0.0).unwrap();
        let space = Space::new(checker.robot());
        let (a0, a1, g) = (vec![0.5, 0.0], vec![-0.5, 0.0], vec![-0.6, 0.0]);
        assert!(!checker.check_motion(&a0, &a1).is_free());
        let mut a = chain_tree(&[a0, a1]);
        let mut b = chain_tree(&[g]);
        let budget = Budget::new(Duration::from_secs(60));
        let found = join(&checker, &space, (&mut a, 1), (&mut b, 0), 0.01, &budget);
        assert_eq!(found, None);
        assert!(a.alive[0] && !a.alive[1]);
    }
}
