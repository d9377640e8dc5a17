//! A* on a joint-space grid: the comparison baseline the paper measures its
//! method against.
//!
//! The grid is anchored at the start: node k (a vector of integers) is the
//! configuration start + k * step, kept where it is within the limits. Each
//! node has 2n neighbours (one step up or down one joint); an edge is
//! taken where its straight motion is certified free, at its weighted
//! length. Costs are weighted L1 (the grid's own metric) and the heuristic
//! is the weighted L1 distance to the nearest goal configuration
//! (consistent); ties of f go to the deepest node. A
//! node within [`AStarOptions::goal_radius`] steps of a goal configuration
//! is joined to it by a certified straight motion, which ends the search.
//! Expansions are capped ([`AStarOptions::max_expansions`]) and so is the
//! time: the baseline reports failure instead of running for hours on a
//! 12-joint grid.
//!
//! A continuous joint's grid closes round the circle: its step is the
//! largest that divides 2 pi into whole steps no longer than the grid's,
//! its cells are counted modulo the turn, and a neighbour across +-pi is a
//! neighbour like any other. Configurations stay unwrapped (a node holds
//! the image its parent reached it by), so every edge moves one step the
//! short way round, and costs, the heuristic and the goal join measure
//! continuous joints the short way round too.

use std::cmp::Ordering;
use std::collections::{BinaryHeap, HashMap};

use planar_collision::CollisionChecker;

use crate::budget::Budget;
use crate::error::AStarFailure;
use crate::space::Space;

/// Options of the grid A*.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AStarOptions {
    /// Grid step in weighted units (radians for revolute joints).
    pub resolution: f64,
    /// Most node expansions.
    pub max_expansions: usize,
    /// Joining radius to a goal configuration, in grid steps.
    pub goal_radius: f64,
}

impl Default for AStarOptions {
    fn default() -> AStarOptions {
        AStarOptions {
            resolution: 4f64.to_radians(),
            max_expansions: 300_000,
            goal_radius: 2.0,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Open {
    f: f64,
    g: f64,
    order: u64,
    node: usize,
}

impl Eq for Open {}

impl Ord for Open {
    fn cmp(&self, other: &Self) -> Ordering {
        // A max-heap: reversed, lowest f first, then the deepest (largest
        // g, which breaks the many ties of a grid), then first inserted.
        other
            .f
            .total_cmp(&self.f)
            .then_with(|| self.g.total_cmp(&other.g))
            .then_with(|| other.order.cmp(&self.order))
    }
}

impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// Packs grid offsets (each within +-511) into a key.
fn key(k: &[i32]) -> u128 {
    k.iter()
        .fold(0u128, |acc, &v| (acc << 10) | ((v + 512) as u128 & 0x3ff))
}

/// Plans from `start` to any of `goals` on the grid.
///
/// # Errors
/// [`AStarFailure`] when the search stops without a path.
pub(crate) fn plan(
    checker: &CollisionChecker,
    space: &Space,
    start: &[f64],
    goals: &[Vec<f64>],
    options: &AStarOptions,
    budget: &Budget,
) -> Result<Vec<Vec<f64>>, AStarFailure> {
    let n = space.dof();
    if n > 12 {
        return Err(AStarFailure::TooManyJoints);
    }
    let tau = std::f64::consts::TAU;
    // Cells round the turn of each continuous joint (0: the joint does not
    // wrap on the grid).
    let turn: Vec<i32> = (0..n)
        .map(|i| {
            let w = space.weights()[i];
            if !space.is_continuous(i) || w <= 0.0 {
                return 0;
            }
            let cells = (tau * w / options.resolution).ceil();
            if (3.0..=1022.0).contains(&cells) {
                cells as i32
            } else {
                0
            }
        })
        .collect();
    let step: Vec<f64> = space
        .weights()
        .iter()
        .enumerate()
        .map(|(i, &w)| {
            if turn[i] > 0 {
                tau / f64::from(turn[i])
            } else if w > 0.0 {
                options.resolution / w
            } else {
                0.0
            }
        })
        .collect();
    // A continuous joint's cell, counted modulo its turn into
    // [-turn/2, turn - turn/2).
    let wrap_cell = |i: usize, c: i32| -> i32 {
        let t = turn[i];
        (c + t / 2).rem_euclid(t) - t / 2
    };
    // Offsets range per joint.
    let range: Vec<(i32, i32)> = (0..n)
        .map(|i| {
            if step[i] == 0.0 || turn[i] > 0 {
                (0, 0)
            } else {
                let lo = ((space.min()[i] - start[i]) / step[i]).ceil().max(-511.0) as i32;
                let hi = ((space.max()[i] - start[i]) / step[i]).floor().min(511.0) as i32;
                (lo.min(0), hi.max(0))
            }
        })
        .collect();
    // The configuration of a cell: continuous joints at one image (the
    // caller takes the one nearest the neighbour it comes from).
    let config = |k: &[i32]| -> Vec<f64> {
        (0..n)
            .map(|i| {
                let v = start[i] + f64::from(k[i]) * step[i];
                if turn[i] > 0 {
                    v
                } else {
                    v.clamp(space.min()[i], space.max()[i])
                }
            })
            .collect()
    };
    let wraps = space.has_continuous();
    let l1 = |a: &[f64], b: &[f64]| -> f64 {
        if wraps {
            a.iter()
                .zip(b)
                .zip(space.weights())
                .enumerate()
                .map(|(i, ((&x, &y), w))| space.delta(i, x, y).abs() * w)
                .sum()
        } else {
            a.iter()
                .zip(b)
                .zip(space.weights())
                .map(|((x, y), w)| (x - y).abs() * w)
                .sum()
        }
    };
    let h = |q: &[f64]| -> f64 { goals.iter().map(|g| l1(q, g)).fold(f64::INFINITY, f64::min) };
    let join = options.goal_radius * options.resolution;

    let mut cells: Vec<Vec<i32>> = vec![vec![0; n]];
    let mut configs: Vec<Vec<f64>> = vec![start.to_vec()];
    let mut g: Vec<f64> = vec![0.0];
    let mut parent: Vec<Option<usize>> = vec![None];
    let mut closed: Vec<bool> = vec![false];
    let mut index: HashMap<u128, usize> = HashMap::new();
    index.insert(key(&cells[0]), 0);
    let mut open = BinaryHeap::new();
    let mut order = 0u64;
    open.push(Open {
        f: h(start),
        g: 0.0,
        order,
        node: 0,
    });
    let mut expansions = 0usize;
    while let Some(Open { node, .. }) = open.pop() {
        if closed[node] {
            continue;
        }
        closed[node] = true;
        expansions += 1;
        if expansions > options.max_expansions {
            return Err(AStarFailure::Limit(options.max_expansions));
        }
        if expansions.is_multiple_of(64) && budget.expired() {
            return Err(AStarFailure::Timeout(expansions));
        }
        let q = configs[node].clone();
        // The goal test: join a nearby goal configuration.
        for goal in goals {
            let image;
            let goal = if wraps {
                image = space.toward(&q, goal);
                &image
            } else {
                goal
            };
            if space.distance(&q, goal) <= join && checker.check_motion(&q, goal).is_free() {
                let mut path = vec![goal.clone()];
                let mut i = Some(node);
                while let Some(k) = i {
                    path.push(configs[k].clone());
                    i = parent[k];
                }
                path.reverse();
                return Ok(path);
            }
        }
        for joint in 0..n {
            for dir in [-1i32, 1] {
                let mut cell = cells[node].clone();
                cell[joint] += dir;
                if turn[joint] > 0 {
                    cell[joint] = wrap_cell(joint, cell[joint]);
                } else if cell[joint] < range[joint].0 || cell[joint] > range[joint].1 {
                    continue;
                }
                let k = key(&cell);
                let existing = index.get(&k).copied();
                if existing.is_some_and(|e| closed[e]) {
                    continue;
                }
                // The image one step from `q` (continuous joints).
                let next_q = if wraps {
                    space.toward(&q, &config(&cell))
                } else {
                    config(&cell)
                };
                let cost = g[node] + l1(&q, &next_q);
                if existing.is_some_and(|e| g[e] <= cost) {
                    continue;
                }
                if !checker.check_motion(&q, &next_q).is_free() {
                    continue;
                }
                let id = match existing {
                    Some(e) => e,
                    None => {
                        cells.push(cell);
                        configs.push(Vec::new());
                        g.push(f64::INFINITY);
                        parent.push(None);
                        closed.push(false);
                        index.insert(k, configs.len() - 1);
                        configs.len() - 1
                    }
                };
                g[id] = cost;
                parent[id] = Some(node);
                // The image its parent reaches it by (the parent is
                // expanded, so it stays).
                configs[id] = next_q;
                order += 1;
                open.push(Open {
                    f: cost + h(&configs[id]),
                    g: cost,
                    order,
                    node: id,
                });
            }
        }
    }
    Err(AStarFailure::Exhausted(expansions))
}
