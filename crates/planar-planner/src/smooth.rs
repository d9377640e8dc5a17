//! Shortcutting: fewer, straighter segments, every new motion certified.
//!
//! * `shortcut`: random shortcuts between two points on the path (on
//!   segments, not only at vertices), accepted where the straight motion
//!   between them is proven free and shorter;
//! * `greedy`: from the start, jump to the farthest vertex reachable in
//!   one certified straight motion, and repeat.
//!
//! Fewer vertices mean fewer stops in the time parameterisation (the arm
//! rests at every corner), so shortcutting also shortens the motion's
//! duration.

use planar_collision::CollisionChecker;
use std::collections::HashSet;

use rand::RngExt;
use rand::rngs::Xoshiro256PlusPlus;

use crate::budget::Budget;
use crate::rrt::free_prefix;
use crate::space::Space;

/// The cost shortcutting lowers: the time a polyline takes at the joints'
/// velocity limits (each segment as long as its slowest joint needs),
/// plus a tenth of its length in the same scaled units, so that of two
/// equally fast paths the shorter wins.
#[derive(Debug, Clone)]
pub(crate) struct TimeCost {
    /// 1 / max velocity of every joint (internal units per second).
    inverse_speed: Vec<f64>,
}

impl TimeCost {
    /// The cost for joints with these velocity limits.
    pub(crate) fn new(max_velocity: &[f64]) -> TimeCost {
        TimeCost {
            inverse_speed: max_velocity
                .iter()
                .map(|&v| if v > 0.0 { 1.0 / v } else { 0.0 })
                .collect(),
        }
    }

    /// The cost of the straight motion from `a` to `b`, seconds.
    pub(crate) fn segment(&self, a: &[f64], b: &[f64]) -> f64 {
        let (mut most, mut sum2) = (0.0_f64, 0.0);
        for ((x, y), w) in a.iter().zip(b).zip(&self.inverse_speed) {
            let d = (y - x).abs() * w;
            most = most.max(d);
            sum2 += d * d;
        }
        most + 0.1 * sum2.sqrt()
    }

    /// The cost of a polyline.
    fn path(&self, path: &[Vec<f64>]) -> f64 {
        path.windows(2).map(|w| self.segment(&w[0], &w[1])).sum()
    }
}

/// Random shortcuts, `attempts` times: two random points on the path (on
/// segments, not only at vertices) are joined where that lowers the cost
/// and every new motion is proven free. Half the attempts replace the
/// whole configuration between the points by a straight motion; the other
/// half only one joint's motion (a partial shortcut: that joint moves
/// linearly, in step with the path, while the others keep theirs), which
/// straightens paths whose joints are blocked at different places. The
/// endpoints stay. A quarter of `attempts` in a row without a shortcut
/// ends the search. The attempts are the only bound on the work; past
/// `budget`'s deadline the search stops (and the plan is cancelled).
///
/// New motions are accepted on samples `resolution` apart (no point of
/// the arm moves farther between two), which rejects most blocked ones
/// cheaply, and certified in batches of [`BATCH`] shortcuts: most accepted
/// motions are replaced by later ones before the batch ends, so only the
/// survivors are certified. Where a batch's result fails, its shortcuts
/// are certified one by one and the batch ends before the first that
/// fails. `path`'s own motions must be certified; so are the result's.
pub(crate) fn shortcut(
    checker: &CollisionChecker,
    cost: &TimeCost,
    mut path: Vec<Vec<f64>>,
    attempts: usize,
    resolution: f64,
    rng: &mut Xoshiro256PlusPlus,
    budget: &Budget,
) -> Vec<Vec<f64>> {
    let dof = path.first().map_or(0, Vec::len);
    let mut certified = Certified::new(checker);
    let mut settled = path.clone();
    let mut pending: Vec<Vec<Vec<f64>>> = Vec::new();
    // Stop early once a quarter of the attempts in a row found nothing.
    let (patience, mut in_vain) = (attempts / 4, 0);
    for _ in 0..attempts {
        if in_vain > patience || budget.expired() {
            break;
        }
        in_vain += 1;
        let segments = path.len().saturating_sub(1);
        if segments < 2 {
            break;
        }
        let mut i = rng.random_range(0..segments);
        let mut j = rng.random_range(0..segments);
        let joint = rng.random_range(0..2 * dof.max(1));
        if i == j {
            continue;
        }
        if i > j {
            std::mem::swap(&mut i, &mut j);
        }
        let (u, v) = (rng.random_range(0.0..1.0), rng.random_range(0.0..1.0));
        let a = Space::lerp(&path[i], &path[i + 1], u);
        let b = Space::lerp(&path[j], &path[j + 1], v);
        // The part replaced: a -> path[i+1] -> ... -> path[j] -> b.
        let mut old_part = vec![a.clone()];
        old_part.extend_from_slice(&path[i + 1..=j]);
        old_part.push(b.clone());
        let new_part = if joint < dof {
            partial(&old_part, joint)
        } else {
            vec![a, b]
        };
        if cost.path(&new_part) >= cost.path(&old_part) - 1e-9 {
            continue;
        }
        let sampled = |w: &[Vec<f64>]| free_prefix(checker, &w[0], &w[1], resolution) == 1.0;
        if !new_part.windows(2).all(sampled) {
            continue;
        }
        let mut next = Vec::with_capacity(path.len());
        next.extend_from_slice(&path[..=i]);
        next.extend(new_part);
        next.extend_from_slice(&path[j + 1..]);
        path = next;
        in_vain = 0;
        pending.push(path.clone());
        if pending.len() == BATCH {
            path = certified.settle(&mut settled, &mut pending);
        }
    }
    certified.settle(&mut settled, &mut pending)
}

/// Shortcuts certified together; see [`shortcut`].
pub(crate) const BATCH: usize = 16;

/// The motions certified free so far, by their endpoints' bits.
struct Certified<'a> {
    checker: &'a CollisionChecker,
    known: HashSet<Vec<u64>>,
}

impl<'a> Certified<'a> {
    fn new(checker: &'a CollisionChecker) -> Certified<'a> {
        Certified {
            checker,
            known: HashSet::new(),
        }
    }

    /// Whether every motion of `path` is certified free.
    fn path_free(&mut self, path: &[Vec<f64>]) -> bool {
        path.windows(2).all(|w| {
            let key: Vec<u64> = w[0].iter().chain(&w[1]).map(|x| x.to_bits()).collect();
            if self.known.contains(&key) {
                return true;
            }
            let free = self.checker.check_motion(&w[0], &w[1]).is_free();
            if free {
                self.known.insert(key);
            }
            free
        })
    }

    /// Ends a batch: `settled` becomes the last of the `pending` paths
    /// whose predecessors and itself are all certified; returns it.
    fn settle(
        &mut self,
        settled: &mut Vec<Vec<f64>>,
        pending: &mut Vec<Vec<Vec<f64>>>,
    ) -> Vec<Vec<f64>> {
        match pending.last() {
            Some(last) if self.path_free(last) => *settled = last.clone(),
            _ => {
                for p in pending.iter() {
                    if !self.path_free(p) {
                        break;
                    }
                    *settled = p.clone();
                }
            }
        }
        pending.clear();
        settled.clone()
    }
}

/// `part` with joint `joint` moving linearly from its first to its last
/// value, in proportion to that joint-space polyline's length (the other
/// joints keep their values at every vertex).
fn partial(part: &[Vec<f64>], joint: usize) -> Vec<Vec<f64>> {
    let mut along = vec![0.0];
    for w in part.windows(2) {
        let d: f64 = w[0]
            .iter()
            .zip(&w[1])
            .enumerate()
            .filter(|&(k, _)| k != joint)
            .map(|(_, (x, y))| (y - x) * (y - x))
            .sum();
        along.push(along[along.len() - 1] + d.sqrt());
    }
    let total = along[along.len() - 1];
    let (first, last) = (part[0][joint], part[part.len() - 1][joint]);
    part.iter()
        .zip(&along)
        .map(|(q, &s)| {
            let mut q = q.clone();
            let f = if total > 0.0 { s / total } else { 0.0 };
            q[joint] = first + f * (last - first);
            q
        })
        .collect()
}

/// Moves the path's end along the goal's self-motion (a pose or position
/// goal is met by many configurations): for vertices from the start on
/// (at most 8, evenly spread), `nearest_goal` gives the goal configuration near it (`None` where
/// it finds none); the first whose straight motion from that vertex
/// lowers the cost and is proven free ends the path there. Past `budget`'s
/// deadline no further vertex is tried (and the plan is cancelled).
pub(crate) fn retarget_end(
    checker: &CollisionChecker,
    cost: &TimeCost,
    mut path: Vec<Vec<f64>>,
    resolution: f64,
    mut nearest_goal: impl FnMut(&[f64]) -> Option<Vec<f64>>,
    budget: &Budget,
) -> Vec<Vec<f64>> {
    // At most TRIES vertices, evenly spread, on a long path.
    const TRIES: usize = 8;
    let last = path.len().saturating_sub(1);
    let stride = last.div_ceil(TRIES).max(1);
    for k in (0..last).step_by(stride) {
        if budget.expired() {
            break;
        }
        let Some(goal) = nearest_goal(&path[k]) else {
            continue;
        };
        if cost.segment(&path[k], &goal) >= cost.path(&path[k..]) - 1e-9
            || free_prefix(checker, &path[k], &goal, resolution) < 1.0
            || !checker.check_motion(&path[k], &goal).is_free()
        {
            continue;
        }
        path.truncate(k + 1);
        path.push(goal);
        break;
    }
    path
}

/// Greedy shortcut from the start: the farthest vertex reachable in one
/// certified straight motion (tried by samples `resolution` apart first),
/// again and again. Past `budget`'s deadline (which cancels the plan) the
/// rest of the path is kept as it is.
pub(crate) fn greedy(
    checker: &CollisionChecker,
    path: &[Vec<f64>],
    resolution: f64,
    budget: &Budget,
) -> Vec<Vec<f64>> {
    let Some(first) = path.first() else {
        return Vec::new();
    };
    let mut out = vec![first.clone()];
    let mut i = 0;
    while i + 1 < path.len() {
        if budget.expired() {
            out.extend_from_slice(&path[i + 1..]);
            break;
        }
        let mut next = i + 1;
        for j in (i + 2..path.len()).rev() {
            if free_prefix(checker, &path[i], &path[j], resolution) == 1.0
                && checker.check_motion(&path[i], &path[j]).is_free()
            {
                next = j;
                break;
            }
        }
        out.push(path[next].clone());
        i = next;
    }
    out
}
