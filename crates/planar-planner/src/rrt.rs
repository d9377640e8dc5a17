//! RRT-Connect (Kuffner and LaValle, 2000) in joint space, with every edge
//! certified by the collision crate's motion check.
//!
//! One tree grows from the start, the other from every goal configuration
//! at once (a forest with several roots). Each iteration extends one tree
//! by at most [`RrtOptions::step`] towards a uniform sample, then tries to
//! connect the other tree to the new node in one straight motion (the
//! certified check proves long motions as cheaply as many short ones);
//! then the trees swap roles. A blocked extension keeps its proven-free
//! part: the motion check reports the parameter t before which the motion
//! is free, and a node is added at half of it (its edge re-checked).
//! Nearest neighbours are found by a linear scan in the weighted metric of
//! [`Space`].

use planar_collision::{CollisionChecker, MotionCheck};
use rand::rngs::Xoshiro256PlusPlus;

use crate::plan::Budget;
use crate::space::Space;

/// Options of RRT-Connect.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RrtOptions {
    /// Longest extension towards a sample, weighted joint-space units
    /// (radians for revolute joints).
    pub step: f64,
    /// Most nodes in both trees together before giving up.
    pub max_nodes: usize,
}

impl Default for RrtOptions {
    fn default() -> RrtOptions {
        RrtOptions {
            step: 0.6,
            max_nodes: 200_000,
        }
    }
}

#[derive(Debug, Default)]
struct Tree {
    nodes: Vec<Vec<f64>>,
    parent: Vec<Option<usize>>,
}

impl Tree {
    fn add(&mut self, q: Vec<f64>, parent: Option<usize>) -> usize {
        self.nodes.push(q);
        self.parent.push(parent);
        self.nodes.len() - 1
    }

    fn nearest(&self, space: &Space, q: &[f64]) -> usize {
        let mut best = 0;
        let mut best_d = f64::INFINITY;
        for (i, n) in self.nodes.iter().enumerate() {
            let d = space.distance2(n, q);
            if d < best_d {
                best_d = d;
                best = i;
            }
        }
        best
    }

    /// The nodes from the root to `i`.
    fn branch(&self, mut i: usize) -> Vec<Vec<f64>> {
        let mut out = vec![self.nodes[i].clone()];
        while let Some(p) = self.parent[i] {
            out.push(self.nodes[p].clone());
            i = p;
        }
        out.reverse();
        out
    }
}

enum Extend {
    Trapped,
    Advanced(usize),
    Reached(usize),
}

/// Extends `tree` from its node nearest `q` towards `q` by at most `step`.
fn extend(
    checker: &CollisionChecker,
    space: &Space,
    tree: &mut Tree,
    q: &[f64],
    step: f64,
    min_progress: f64,
) -> Extend {
    let near = tree.nearest(space, q);
    let from = tree.nodes[near].clone();
    let d = space.distance(&from, q);
    if d == 0.0 {
        return Extend::Reached(near);
    }
    let (to, reaches) = if d <= step {
        (q.to_vec(), true)
    } else {
        (Space::lerp(&from, q, step / d), false)
    };
    match checker.check_motion(&from, &to) {
        MotionCheck::Free { .. } => {
            let i = tree.add(to, Some(near));
            if reaches {
                Extend::Reached(i)
            } else {
                Extend::Advanced(i)
            }
        }
        MotionCheck::Blocked { t, .. } => {
            // Keep the proven-free half, if it is worth a node.
            let s = 0.5 * t;
            if s * d.min(step) < min_progress {
                return Extend::Trapped;
            }
            let part = Space::lerp(&from, &to, s);
            if checker.check_motion(&from, &part).is_free() {
                Extend::Advanced(tree.add(part, Some(near)))
            } else {
                Extend::Trapped
            }
        }
    }
}

/// Plans from the start branch (a chain of free configurations from the
/// start, consecutive motions certified, the start first) to any of the
/// goal branches (each a chain of free
/// configurations from a goal configuration, consecutive motions
/// certified, the goal first); the path's vertices, or `None` when the
/// budget or the node limit runs out.
pub(crate) fn plan(
    checker: &CollisionChecker,
    space: &Space,
    start: &[Vec<f64>],
    goals: &[Vec<Vec<f64>>],
    options: &RrtOptions,
    rng: &mut Xoshiro256PlusPlus,
    budget: &Budget,
) -> Option<Vec<Vec<f64>>> {
    if goals.is_empty() {
        return None;
    }
    let mut a = Tree::default();
    let mut parent = None;
    for q in start {
        parent = Some(a.add(q.clone(), parent));
    }
    if a.nodes.is_empty() {
        return None;
    }
    let mut b = Tree::default();
    for branch in goals {
        let mut parent = None;
        for q in branch {
            parent = Some(b.add(q.clone(), parent));
        }
    }
    if b.nodes.is_empty() {
        return None;
    }
    // Whether `a` is the start tree.
    let mut a_is_start = true;
    let robot = checker.robot();
    let mut iteration = 0usize;
    let min_progress = 0.05 * options.step;
    while a.nodes.len() + b.nodes.len() < options.max_nodes {
        iteration += 1;
        if iteration.is_multiple_of(8) && budget.expired() {
            return None;
        }
        let sample = robot.sample(rng);
        let new = match extend(checker, space, &mut a, &sample, options.step, min_progress) {
            Extend::Trapped => None,
            Extend::Advanced(i) | Extend::Reached(i) => Some(i),
        };
        if let Some(i) = new {
            let target = a.nodes[i].clone();
            // Connect: one straight motion towards the new node (the
            // certified check proves it at once); where it is blocked, the
            // proven-free part becomes a node and the trees swap.
            {
                match extend(checker, space, &mut b, &target, f64::INFINITY, min_progress) {
                    Extend::Reached(j) => {
                        let (start_tree, si, goal_tree, gi) = if a_is_start {
                            (&a, i, &b, j)
                        } else {
                            (&b, j, &a, i)
                        };
                        let mut path = start_tree.branch(si);
                        let mut back = goal_tree.branch(gi);
                        back.reverse();
                        // The connection node appears at the end of one
                        // branch and the start of the other.
                        if path.last() == back.first() {
                            back.remove(0);
                        }
                        path.extend(back);
                        return Some(path);
                    }
                    Extend::Advanced(_) | Extend::Trapped => {}
                }
            }
        }
        std::mem::swap(&mut a, &mut b);
        a_is_start = !a_is_start;
    }
    None
}
