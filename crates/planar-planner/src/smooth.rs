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
//!
//! **Continuous joints.** A path's values are unwrapped and its motions
//! are the straight lines between them as written. A new motion between
//! two points of the path goes the short way round: where the path turns
//! a continuous joint by more than pi between them, the motion heads for
//! the far point's image nearest the near one and the rest of the path is
//! shifted by the same whole turns (the same configurations, so its
//! motions stay free; they are certified again all the same). So no
//! shortcut moves a continuous joint by more than pi, and the path's end
//! may move by whole turns (the goal is met modulo 2 pi there).

use planar_collision::CollisionChecker;
use std::collections::HashSet;

use rand::RngExt;
use rand::rngs::Xoshiro256PlusPlus;

use crate::budget::Budget;
use crate::rrt::free_prefix;
use crate::space::Space;

/// The whole turns (multiples of 2 pi, 0 elsewhere) that bring `b`'s
/// continuous joints (only `joint`, where given) to within pi of `a`'s.
fn turns(space: &Space, a: &[f64], b: &[f64], joint: Option<usize>) -> Vec<f64> {
    (0..a.len())
        .map(|i| {
            let d = b[i] - a[i];
            if space.is_continuous(i)
                && joint.is_none_or(|j| j == i)
                && d.abs() > std::f64::consts::PI
            {
                -(d / std::f64::consts::TAU).round() * std::f64::consts::TAU
            } else {
                0.0
            }
        })
        .collect()
}

/// `q + shift`, element by element.
fn shifted(q: &[f64], shift: &[f64]) -> Vec<f64> {
    q.iter().zip(shift).map(|(x, s)| x + s).collect()
}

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
/// ends the search, and so does a window of `attempts / WINDOWS` attempts
/// that lowered the cost by less than [`PAYING`] (0.2%) of it: the search
/// stops when it stops paying (counts, not the clock, so the same path
/// and seed give the same result). The attempts are the only bound on the
/// work; past `budget`'s deadline the search stops (and the plan is
/// cancelled).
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
    let space = Space::new(checker.robot());
    let wraps = space.has_continuous();
    let mut certified = Certified::new(checker);
    let mut settled = path.clone();
    let mut pending: Vec<Vec<Vec<f64>>> = Vec::new();
    // Stop early once a quarter of the attempts in a row found nothing.
    let (patience, mut in_vain) = (attempts / 4, 0);
    // Stop once it stops paying: a window of attempts that lowered the
    // cost by less than PAYING of it ends the search (the cost of the
    // path as it stands, certified or pending).
    let window = (attempts / WINDOWS).max(1);
    let mut window_cost = cost.path(&path);
    for attempt in 0..attempts {
        if in_vain > patience || budget.expired() {
            break;
        }
        if attempt > 0 && attempt % window == 0 {
            let now = cost.path(&path);
            if stops_paying(window_cost, now) {
                break;
            }
            window_cost = now;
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
        // The whole turns that make the new motion go the short way round;
        // the rest of the path moves by them too.
        let shift = if wraps {
            turns(&space, &a, &b, (joint < dof).then_some(joint))
        } else {
            Vec::new()
        };
        let turned = shift.iter().any(|&t| t != 0.0);
        let new_part = if joint < dof {
            let mut part = old_part.clone();
            if turned {
                let last = part.len() - 1;
                part[last] = shifted(&part[last], &shift);
            }
            partial(&part, joint)
        } else if turned {
            vec![a, shifted(&b, &shift)]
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
        if turned {
            next.extend(path[j + 1..].iter().map(|q| shifted(q, &shift)));
        } else {
            next.extend_from_slice(&path[j + 1..]);
        }
        path = next;
        in_vain = 0;
        pending.push(path.clone());
        if pending.len() == BATCH {
            path = certified.settle(&mut settled, &mut pending);
        }
    }
    certified.settle(&mut settled, &mut pending)
}

/// Whether a window of shortcut attempts that took the cost from `before`
/// to `now` saved less than [`PAYING`] of it (so the search stops).
fn stops_paying(before: f64, now: f64) -> bool {
    before - now < PAYING * now
}

/// Shortcuts certified together; see [`shortcut`]. 64: most accepted
/// motions are replaced within a batch, so longer batches certify fewer
/// transient paths (16 certified several times as many); a batch whose
/// last path fails is certified shortcut by shortcut, as before.
pub(crate) const BATCH: usize = 64;

/// [`shortcut`]'s attempts come in this many windows; one that lowers the
/// cost by less than [`PAYING`] of it ends the search (300 attempts on an
/// arm of up to 10 joints).
pub(crate) const WINDOWS: usize = 5;

/// The least fraction of the cost a window of shortcut attempts must save
/// for the search to go on (0.2%).
pub(crate) const PAYING: f64 = 0.002;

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
    let space = Space::new(checker.robot());
    let last = path.len().saturating_sub(1);
    let stride = last.div_ceil(TRIES).max(1);
    for k in (0..last).step_by(stride) {
        if budget.expired() {
            break;
        }
        let Some(goal) = nearest_goal(&path[k]) else {
            continue;
        };
        // Continuous joints the short way round (the goal is met modulo
        // whole turns).
        let goal = space.toward(&path[k], &goal);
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
/// rest of the path is kept as it is. A motion to a vertex that the path
/// reaches by turning a continuous joint more than pi heads for the
/// vertex's image nearest instead, and the rest of the path follows by the
/// same whole turns (see the module documentation).
pub(crate) fn greedy(
    checker: &CollisionChecker,
    path: &[Vec<f64>],
    resolution: f64,
    budget: &Budget,
) -> Vec<Vec<f64>> {
    let Some(first) = path.first() else {
        return Vec::new();
    };
    let space = Space::new(checker.robot());
    let wraps = space.has_continuous();
    // The whole turns the rest of the path is moved by.
    let mut shift = vec![0.0; first.len()];
    let at = |k: usize, shift: &[f64]| -> Vec<f64> {
        if wraps {
            shifted(&path[k], shift)
        } else {
            path[k].clone()
        }
    };
    let mut out = vec![first.clone()];
    let mut i = 0;
    while i + 1 < path.len() {
        if budget.expired() {
            out.extend((i + 1..path.len()).map(|k| at(k, &shift)));
            break;
        }
        let here = at(i, &shift);
        let mut next = (i + 1, at(i + 1, &shift), shift.clone());
        for j in (i + 2..path.len()).rev() {
            let (there, moved) = if wraps {
                let extra = turns(&space, &here, &at(j, &shift), None);
                let moved: Vec<f64> = shift.iter().zip(&extra).map(|(s, e)| s + e).collect();
                (at(j, &moved), moved)
            } else {
                (path[j].clone(), Vec::new())
            };
            if free_prefix(checker, &here, &there, resolution) == 1.0
                && checker.check_motion(&here, &there).is_free()
            {
                next = (j, there, moved);
                break;
            }
        }
        let (j, there, moved) = next;
        out.push(there);
        if wraps {
            shift = moved;
        }
        i = j;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use planar_geometry::Transform2;
    use planar_kinematics::{Joint, Robot};
    use rand::SeedableRng;
    use std::f64::consts::PI;
    use std::time::Duration;

    /// A continuous joint and a revolute one, no obstacles.
    fn checker() -> CollisionChecker {
        let joints = vec![
            Joint::continuous(1.0).unwrap(),
            Joint::revolute(0.5, [-3.0, 3.0]).unwrap(),
        ];
        let robot = Robot::new("w", Transform2::IDENTITY, joints).unwrap();
        CollisionChecker::new(robot, vec![], 0.0).unwrap()
    }

    /// Every motion turns the continuous joint by at most pi, the start
    /// stays and the end is `end` modulo 2 pi there (exactly on joint 2).
    fn short_way(path: &[Vec<f64>], start: &[f64], end: &[f64]) {
        assert_eq!(path[0], start);
        for w in path.windows(2) {
            assert!((w[1][0] - w[0][0]).abs() <= PI, "{path:?}");
        }
        let last = path.last().unwrap();
        assert!(planar_geometry::wrap_angle(last[0] - end[0]).abs() < 1e-12);
        assert_eq!(last[1], end[1]);
    }

    /// The path turns joint 1 by 4 rad (as written, each motion the short
    /// way): the greedy pass joins its ends the short way round (2 pi - 4),
    /// not by one motion of 4 rad.
    #[test]
    fn greedy_joins_the_short_way_round() {
        let checker = checker();
        let path = vec![vec![0.0, 0.0], vec![2.0, 0.5], vec![4.0, 0.0]];
        let budget = Budget::new(Duration::from_secs(10));
        let out = greedy(&checker, &path, 0.01, &budget);
        assert_eq!(out.len(), 2, "{out:?}");
        short_way(&out, &path[0], &path[2]);
        assert!((out[1][0] - (4.0 - 2.0 * PI)).abs() < 1e-12);
    }

    /// Random full and partial shortcuts on the same kind of path never
    /// make a motion that turns the continuous joint by more than pi, and
    /// lower the time cost.
    #[test]
    fn shortcuts_go_the_short_way_round() {
        let checker = checker();
        let cost = TimeCost::new(&[1.0, 1.0]);
        let path = vec![
            vec![0.0, 0.0],
            vec![1.5, 0.6],
            vec![3.0, -0.4],
            vec![4.5, 0.3],
            vec![5.5, 0.0],
        ];
        let budget = Budget::new(Duration::from_secs(10));
        for seed in 0..8 {
            let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
            let out = shortcut(&checker, &cost, path.clone(), 200, 0.01, &mut rng, &budget);
            short_way(&out, &path[0], &path[4]);
            assert!(cost.path(&out) < cost.path(&path), "{out:?}");
        }
    }

    /// The rule that ends shortcutting: a window that saved 0.1% of the
    /// cost stops it, one that saved 1% goes on, one that lost (a batch
    /// that failed its certification) stops it.
    #[test]
    fn shortcutting_stops_when_a_window_saves_under_a_fifth_of_a_percent() {
        assert!(stops_paying(1.001, 1.0));
        assert!(!stops_paying(1.01, 1.0));
        assert!(stops_paying(1.0, 1.0));
        assert!(stops_paying(1.0, 1.1));
    }
}
