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
/// and every new motion is proven free. Most attempts replace the whole
/// configuration between the points by a straight motion; the others
/// (half on arms of fewer than [`LONG_CHAIN`] joints, a quarter on longer ones)
/// only one joint's motion (a partial shortcut: that joint moves linearly,
/// in step with the path, while the others keep theirs), which
/// straightens paths whose joints are blocked at different places. A
/// partial shortcut makes a motion per vertex it spans, each checked: on
/// a long chain, where every check costs more, fewer of them pay. The
/// endpoints stay. A quarter of `attempts` in a row without a shortcut
/// ends the search, and so does a window of `attempts / WINDOWS` attempts
/// that lowered the cost by less than [`PAYING`] (0.2%) of it: the search
/// stops when it stops paying (counts, not the clock, so the same path
/// and seed give the same result). The attempts are the only bound on the
/// work; past `budget`'s deadline the search stops (and the plan is
/// cancelled).
///
/// **Lazy certification.** New motions are accepted on samples
/// `resolution` apart (no point of the arm moves farther between two),
/// which rejects most blocked ones cheaply, and certified later, only as
/// the motions of the last path accepted: most accepted motions are
/// replaced by later ones and never certified. On a long chain that is
/// done once, when the search stops; on a shorter arm every [`BATCH`]
/// accepted shortcuts (there the sampled checks pass motions that
/// certification rejects several times per search, and a batch bounds
/// what that undoes). Where one of the last path's motions is blocked,
/// the newest earlier path that certifies is taken instead (paths holding
/// a motion known to be blocked are passed over without a check), and the
/// search goes on from it; on a long chain whose attempts are spent, with
/// a window more (at most [`MAX_RESUMES`] times).
/// `path`'s own motions must be certified; so are the result's. The
/// motions known certified free (the input's, those in `proven` and those
/// certified here) are not certified again, and are in `proven` after.
#[allow(clippy::too_many_arguments)]
pub(crate) fn shortcut(
    checker: &CollisionChecker,
    cost: &TimeCost,
    path: Vec<Vec<f64>>,
    attempts: usize,
    resolution: f64,
    rng: &mut Xoshiro256PlusPlus,
    budget: &Budget,
    proven: &mut Proven,
) -> Vec<Vec<f64>> {
    shortcut_counted(
        checker, cost, path, attempts, resolution, rng, budget, proven,
    )
    .0
}

/// Motions proven free by `check_motion` of the checker that planned them,
/// by their endpoints' bits; the shortening passes ([`shortcut`],
/// [`greedy`], [`retarget_end`]) add the ones they certify (and
/// [`shortcut`] its input's, which must be certified), so that the
/// planner's last check of the path does not certify them again.
#[derive(Debug, Default)]
pub(crate) struct Proven(HashSet<Vec<u64>>);

impl Proven {
    /// Records the motion from `a` to `b` as certified free.
    pub(crate) fn insert(&mut self, a: &[f64], b: &[f64]) {
        self.0.insert(motion_key(a, b));
    }

    /// Whether the motion from `a` to `b` (these very values) was
    /// recorded as certified free.
    pub(crate) fn contains(&self, a: &[f64], b: &[f64]) -> bool {
        self.0.contains(&motion_key(a, b))
    }
}

/// The work [`shortcut`] did: motions checked by samples and certified.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub(crate) struct ShortcutWork {
    /// Motions judged by samples ([`sampled_free_path`]).
    pub(crate) sampled: usize,
    /// Motions certified (`check_motion`), free or blocked.
    pub(crate) certified: usize,
    /// Of those, the blocked ones.
    pub(crate) blocked: usize,
    /// Shortcuts accepted by samples.
    pub(crate) accepted: usize,
}

/// [`shortcut`], with the work it did.
#[allow(clippy::too_many_arguments)]
pub(crate) fn shortcut_counted(
    checker: &CollisionChecker,
    cost: &TimeCost,
    mut path: Vec<Vec<f64>>,
    attempts: usize,
    resolution: f64,
    rng: &mut Xoshiro256PlusPlus,
    budget: &Budget,
    proven: &mut Proven,
) -> (Vec<Vec<f64>>, ShortcutWork) {
    let (mut sampled, mut total_accepted) = (0, 0);
    let dof = path.first().map_or(0, Vec::len);
    let space = Space::new(checker.robot());
    let wraps = space.has_continuous();
    let mut certified = Certified::new(checker);
    // The input's motions are certified (the contract): never again.
    certified.known = std::mem::take(&mut proven.0);
    certified
        .known
        .extend(path.windows(2).map(|w| motion_key(&w[0], &w[1])));
    let mut settled = path.clone();
    let mut pending: Vec<Vec<Vec<f64>>> = Vec::new();
    // Full shortcuts per partial one: partial shortcuts make a motion per
    // vertex they span, each checked, so long chains try fewer of them.
    // On a long chain, certified only once the search stops (see above).
    let long = dof >= LONG_CHAIN;
    let full_per_partial = if long { 3 } else { 1 };
    let batch = if long { usize::MAX } else { BATCH };
    // Stop early once a quarter of the attempts in a row found nothing.
    let (patience, mut in_vain) = (attempts / 4, 0);
    // Stop once it stops paying: a window of attempts that lowered the
    // cost by less than PAYING of it ends the search (the cost of the
    // path as it stands, lazily accepted).
    let window = (attempts / WINDOWS).max(1);
    let mut window_cost = cost.path(&path);
    let (mut attempt, mut in_window, mut resumes) = (0, 0, 0);
    let mut attempts = attempts;
    loop {
        while attempt < attempts {
            if in_vain > patience || budget.expired() {
                break;
            }
            if in_window == window {
                let now = cost.path(&path);
                if stops_paying(window_cost, now) {
                    break;
                }
                window_cost = now;
                in_window = 0;
            }
            attempt += 1;
            in_window += 1;
            in_vain += 1;
            let segments = path.len().saturating_sub(1);
            if segments < 2 {
                break;
            }
            let mut i = rng.random_range(0..segments);
            let mut j = rng.random_range(0..segments);
            // A joint index below `dof` is a partial shortcut of that joint;
            // at or above it, a full one.
            let joint = rng.random_range(0..(1 + full_per_partial) * dof.max(1));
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
            sampled += new_part.len() - 1;
            let free = sampled_free_path(checker, &new_part, resolution);
            if !free {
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
            total_accepted += 1;
            if pending.len() == batch {
                path = certified.settle(&mut settled, &mut pending);
            }
        }
        // Certified once, lazily: only the motions of the last path
        // accepted (or, where one of them is blocked, of the newest
        // earlier path without a blocked motion).
        let accepted = pending.len();
        let reached = path;
        path = certified.settle(&mut settled, &mut pending);
        let fell_back = accepted > 0 && path != reached;
        if !long {
            resumes = MAX_RESUMES;
        }
        if fell_back && attempt >= attempts && resumes < MAX_RESUMES {
            // The attempts ran out before the search stopped paying: a
            // window more to make up for what the fallback undid.
            attempts = attempt + window;
        }
        resumes += usize::from(fell_back);
        if !fell_back || attempt >= attempts || resumes > MAX_RESUMES || budget.expired() {
            let work = ShortcutWork {
                sampled,
                certified: certified.checks,
                blocked: certified.blocked.len(),
                accepted: total_accepted,
            };
            proven.0 = std::mem::take(&mut certified.known);
            return (path, work);
        }
        // A shortcut that samples passed but certification did not undid
        // the ones after it: go on from the certified path, with the
        // attempts left and a fresh window.
        in_vain = 0;
        in_window = 0;
        window_cost = cost.path(&path);
    }
}

/// Whether the straight motion from `a` to `b` is free at its samples
/// `resolution` apart; see [`sampled_free_path`].
pub(crate) fn sampled_free(
    checker: &CollisionChecker,
    a: &[f64],
    b: &[f64],
    resolution: f64,
) -> bool {
    sampled_free_path(checker, &[a, b], resolution)
}

/// Whether every straight motion of the polyline `path` is free at its
/// samples `resolution` apart (no point of the arm moves farther between
/// two; the configurations at t = k / n, k = 1..=n, as
/// [`CollisionChecker::first_blocked_sample`] takes them), judged coarse
/// to fine over the whole polyline: first every vertex, then in each
/// motion every sample at a stride of the largest power of two below its
/// n, then the ones halfway between, and so on. The answer is the same as
/// in order (every sample is judged, once, where the motions are free),
/// but a stretch of blocked samples is found after a few of them wherever
/// it lies, not after all the samples before it (and a partial shortcut
/// blocked in its fifth motion does not first judge its first four in
/// full). A motion from or to a configuration outside the joint limits (or
/// not finite) is not free; between two within them, every sample is (the
/// limits are a box).
pub(crate) fn sampled_free_path<Q: AsRef<[f64]>>(
    checker: &CollisionChecker,
    path: &[Q],
    resolution: f64,
) -> bool {
    let joints = checker.robot().joints();
    let within = |q: &[f64]| {
        joints
            .iter()
            .zip(q)
            .all(|(j, &x)| x.is_finite() && j.within_limits(x, 0.0))
    };
    if !path.iter().all(|q| within(q.as_ref())) {
        return false;
    }
    // Each motion's sample count n and the stride of its next level
    // (0 once judged in full); the first level takes every multiple of the
    // stride, the later ones the odd multiples.
    let mut motions: Vec<(usize, usize)> = path
        .windows(2)
        .map(|w| {
            let sweep = checker
                .motion_bounds(w[0].as_ref(), w[1].as_ref())
                .last()
                .copied()
                .unwrap_or(0.0);
            let n = (sweep / resolution).ceil().clamp(1.0, 1e6) as usize;
            let mut stride = 1usize << (usize::BITS - 1 - n.leading_zeros());
            if stride == n {
                stride /= 2;
            }
            (n, stride)
        })
        .collect();
    let at = |m: usize, k: usize, n: usize| {
        let (a, b) = (path[m].as_ref(), path[m + 1].as_ref());
        checker.is_free(&Space::lerp(a, b, k as f64 / n as f64))
    };
    // The vertices (each motion's end, k = n).
    if !motions.iter().enumerate().all(|(m, &(n, _))| at(m, n, n)) {
        return false;
    }
    let mut first = true;
    loop {
        let mut left = false;
        for (m, (n, stride)) in motions.iter_mut().enumerate() {
            if *stride == 0 {
                continue;
            }
            let step = if first { *stride } else { 2 * *stride };
            let mut k = *stride;
            while k < *n {
                if !at(m, k, *n) {
                    return false;
                }
                k += step;
            }
            *stride /= 2;
            left |= *stride > 0;
        }
        if !left {
            return true;
        }
        first = false;
    }
}

/// Whether a window of shortcut attempts that took the cost from `before`
/// to `now` saved less than [`PAYING`] of it (so the search stops).
fn stops_paying(before: f64, now: f64) -> bool {
    before - now < PAYING * now
}

/// How many times [`shortcut`] goes on after its certification fell back
/// to an earlier path (each time with at least a window of attempts).
pub(crate) const MAX_RESUMES: usize = 3;

/// Accepted shortcuts certified together on arms of up to
/// [`LONG_CHAIN`] joints; see [`shortcut`]. 64: most accepted motions are
/// replaced within a batch, so longer batches certify fewer transient
/// paths (16 certified several times as many).
pub(crate) const BATCH: usize = 64;

/// Arms of at least this many joints are long chains for [`shortcut`]: a
/// quarter of its attempts are partial shortcuts (else half), and their
/// shortcuts are certified only when the search stops (else in batches of
/// [`BATCH`]). 15, as for the projection planner: on the 12-joint
/// cluttered.toml the batches kept motions 3% shorter over 5 seeds.
pub(crate) const LONG_CHAIN: usize = 15;

/// [`shortcut`]'s attempts come in this many windows; one that lowers the
/// cost by less than [`PAYING`] of it ends the search (300 attempts on an
/// arm of up to 10 joints).
pub(crate) const WINDOWS: usize = 5;

/// The least fraction of the cost a window of shortcut attempts must save
/// for the search to go on (0.2%).
pub(crate) const PAYING: f64 = 0.002;

/// The motions certified so far, free or blocked, by their endpoints'
/// bits.
struct Certified<'a> {
    checker: &'a CollisionChecker,
    known: HashSet<Vec<u64>>,
    blocked: HashSet<Vec<u64>>,
    /// Certified checks made.
    checks: usize,
}

/// A motion's key: its endpoints' bits.
fn motion_key(a: &[f64], b: &[f64]) -> Vec<u64> {
    a.iter().chain(b).map(|x| x.to_bits()).collect()
}

impl<'a> Certified<'a> {
    fn new(checker: &'a CollisionChecker) -> Certified<'a> {
        Certified {
            checker,
            known: HashSet::new(),
            blocked: HashSet::new(),
            checks: 0,
        }
    }

    /// Whether a motion of `path` is already known to be blocked (no
    /// check made).
    fn known_blocked(&self, path: &[Vec<f64>]) -> bool {
        !self.blocked.is_empty()
            && path
                .windows(2)
                .any(|w| self.blocked.contains(&motion_key(&w[0], &w[1])))
    }

    /// Whether every motion of `path` is certified free (the known ones
    /// are not checked again).
    fn path_free(&mut self, path: &[Vec<f64>]) -> bool {
        if self.known_blocked(path) {
            return false;
        }
        path.windows(2).all(|w| {
            let key = motion_key(&w[0], &w[1]);
            if self.known.contains(&key) {
                return true;
            }
            self.checks += 1;
            let free = self.checker.check_motion(&w[0], &w[1]).is_free();
            if free {
                self.known.insert(key);
            } else {
                self.blocked.insert(key);
            }
            free
        })
    }

    /// Ends a batch: `settled` becomes the last of the `pending` paths
    /// that is certified (walking back from the newest, the paths that
    /// hold a motion found blocked are passed over without a check);
    /// returns it. Each is a path whose motions are all free, so the
    /// result is certified whichever it is.
    fn settle(
        &mut self,
        settled: &mut Vec<Vec<f64>>,
        pending: &mut Vec<Vec<Vec<f64>>>,
    ) -> Vec<Vec<f64>> {
        if let Some(last) = pending.last() {
            if self.path_free(last) {
                *settled = last.clone();
            } else {
                for p in pending.iter().rev().skip(1) {
                    if self.path_free(p) {
                        *settled = p.clone();
                        break;
                    }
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
/// lowers the cost and is proven free ends the path there (that motion is
/// added to `proven`). Past `budget`'s deadline no further vertex is tried
/// (and the plan is cancelled).
pub(crate) fn retarget_end(
    checker: &CollisionChecker,
    cost: &TimeCost,
    mut path: Vec<Vec<f64>>,
    resolution: f64,
    mut nearest_goal: impl FnMut(&[f64]) -> Option<Vec<f64>>,
    budget: &Budget,
    proven: &mut Proven,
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
            || !sampled_free(checker, &path[k], &goal, resolution)
            || !checker.check_motion(&path[k], &goal).is_free()
        {
            continue;
        }
        proven.insert(&path[k], &goal);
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
/// same whole turns (see the module documentation). The motions it
/// certifies are added to `proven` (and one found there is not checked).
pub(crate) fn greedy(
    checker: &CollisionChecker,
    path: &[Vec<f64>],
    resolution: f64,
    budget: &Budget,
    proven: &mut Proven,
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
            if proven.contains(&here, &there)
                || (sampled_free(checker, &here, &there, resolution)
                    && checker.check_motion(&here, &there).is_free())
            {
                proven.insert(&here, &there);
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
        let out = greedy(&checker, &path, 0.01, &budget, &mut Proven::default());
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
            let out = shortcut(
                &checker,
                &cost,
                path.clone(),
                200,
                0.01,
                &mut rng,
                &budget,
                &mut Proven::default(),
            );
            short_way(&out, &path[0], &path[4]);
            assert!(cost.path(&out) < cost.path(&path), "{out:?}");
        }
    }

    /// A two-joint arm (links 1 and 0.5) and a block on the +x axis from
    /// x = 1.2 on: the arm stretched along +x (q = [0, 0]) is in it.
    fn blocked_checker() -> CollisionChecker {
        let joints = vec![
            Joint::revolute(1.0, [-3.0, 3.0]).unwrap(),
            Joint::revolute(0.5, [-3.0, 3.0]).unwrap(),
        ];
        let robot = Robot::new("b", Transform2::IDENTITY, joints).unwrap();
        let block = planar_geometry::Polygon::new(vec![
            planar_geometry::DVec2::new(1.2, -0.2),
            planar_geometry::DVec2::new(2.0, -0.2),
            planar_geometry::DVec2::new(2.0, 0.2),
            planar_geometry::DVec2::new(1.2, 0.2),
        ])
        .unwrap();
        CollisionChecker::new(robot, vec![block], 0.0).unwrap()
    }

    /// Where the last path of a batch has a blocked motion, the batch ends
    /// at the newest path that certifies (here the last but one, whose
    /// shortcut replaced the blocked motion's), not before the first path
    /// that fails (the first one).
    #[test]
    fn a_failed_batch_keeps_its_newest_certified_path() {
        let checker = blocked_checker();
        let (a, b) = (vec![1.0, 0.0], vec![2.0, 0.0]);
        let blocked_from = vec![1.0, 0.0];
        let blocked_to = vec![-1.0, 0.0];
        assert!(!checker.check_motion(&blocked_from, &blocked_to).is_free());
        let p0 = vec![a.clone(), vec![1.5, 0.3], b.clone()];
        let p1 = vec![a.clone(), vec![1.5, 0.1], b.clone()];
        let p2 = vec![a.clone(), blocked_to.clone(), b.clone()];
        let p3 = vec![a.clone(), vec![1.4, 0.0], b.clone()];
        let p4 = vec![blocked_from, blocked_to, b.clone()];
        for p in [&p0, &p1, &p3] {
            assert!(
                p.windows(2)
                    .all(|w| checker.check_motion(&w[0], &w[1]).is_free())
            );
        }
        let mut certified = Certified::new(&checker);
        let mut settled = p0;
        let mut pending = vec![p1, p2, p3.clone(), p4];
        let out = certified.settle(&mut settled, &mut pending);
        assert_eq!(out, p3);
        assert_eq!(settled, p3);
        assert!(pending.is_empty());
    }

    /// Lazy certification on a long chain (16 joints): in free space
    /// (nothing blocked) the only motions certified are those of the result
    /// that the input did not have, each once, however many shortcuts were
    /// accepted on the way.
    #[test]
    fn only_the_final_paths_new_motions_are_certified() {
        let joints = vec![Joint::revolute(0.3, [-3.0, 3.0]).unwrap(); 16];
        let robot = Robot::new("z", Transform2::IDENTITY, joints).unwrap();
        let checker = CollisionChecker::new(robot, vec![], 0.0).unwrap();
        let cost = TimeCost::new(&[1.0; 16]);
        let budget = Budget::new(Duration::from_secs(10));
        for seed in 0..4 {
            let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
            // A zigzag of 200 vertices, each joint within +-1 rad.
            let path: Vec<Vec<f64>> = (0..200)
                .map(|_| (0..16).map(|_| rng.random_range(-1.0..1.0)).collect())
                .collect();
            let (out, work) = shortcut_counted(
                &checker,
                &cost,
                path.clone(),
                1500,
                0.01,
                &mut rng,
                &budget,
                &mut Proven::default(),
            );
            assert!(cost.path(&out) < 0.5 * cost.path(&path));
            let old: HashSet<Vec<u64>> =
                path.windows(2).map(|w| motion_key(&w[0], &w[1])).collect();
            let new: HashSet<Vec<u64>> = out
                .windows(2)
                .map(|w| motion_key(&w[0], &w[1]))
                .filter(|k| !old.contains(k))
                .collect();
            assert_eq!(work.blocked, 0);
            assert_eq!(work.certified, new.len(), "seed {seed}: {work:?}");
            assert!(work.accepted > 10, "{work:?}");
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

    /// After shortcutting and the greedy pass, every motion of the path is
    /// in `proven` and is certified free: the planner's last check of the
    /// path has nothing left to certify (a zigzag around the block).
    #[test]
    fn shortening_proves_every_motion_it_returns() {
        let checker = blocked_checker();
        let cost = TimeCost::new(&[1.0, 1.0]);
        let budget = Budget::new(Duration::from_secs(10));
        let path = vec![
            vec![1.0, 0.0],
            vec![1.4, 0.6],
            vec![2.0, 0.2],
            vec![2.6, 0.6],
            vec![3.0, 0.0],
        ];
        for w in path.windows(2) {
            assert!(checker.check_motion(&w[0], &w[1]).is_free());
        }
        for seed in 0..4 {
            let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
            let mut proven = Proven::default();
            let out = shortcut(
                &checker,
                &cost,
                path.clone(),
                200,
                0.01,
                &mut rng,
                &budget,
                &mut proven,
            );
            let out = greedy(&checker, &out, 0.01, &budget, &mut proven);
            assert!(out.len() < path.len(), "{out:?}");
            for w in out.windows(2) {
                assert!(proven.contains(&w[0], &w[1]), "{out:?}");
                assert!(checker.check_motion(&w[0], &w[1]).is_free());
            }
        }
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig {
            cases: planar_kinematics::proptest_cases(64),
            ..proptest::prelude::ProptestConfig::default()
        })]

        /// Judged coarse to fine, a motion (and a polyline of two) is free
        /// exactly where the samples in order are (`first_blocked_sample`
        /// at the same count), on random motions of the two-link arm by the block,
        /// some blocked all along, some at a stretch, some free; and not
        /// free from outside the limits.
        #[test]
        fn coarse_to_fine_samples_agree_with_samples_in_order(
            a in proptest::collection::vec(-3.0f64..3.0, 2),
            b in proptest::collection::vec(-3.0f64..3.0, 2),
            c in proptest::collection::vec(-3.0f64..3.0, 2),
            resolution in 0.005f64..0.5,
        ) {
            let checker = blocked_checker();
            let sweep = checker.motion_bounds(&a, &b).last().copied().unwrap_or(0.0);
            let n = (sweep / resolution).ceil().clamp(1.0, 1e6) as usize;
            let in_order = checker.first_blocked_sample(&a, &b, n).is_none();
            proptest::prop_assert_eq!(sampled_free(&checker, &a, &b, resolution), in_order);
            // A polyline through c: free where each of its motions is.
            let path = [a.clone(), b.clone(), c.clone()];
            let each = path.windows(2).all(|w| {
                let sweep = checker.motion_bounds(&w[0], &w[1]).last().copied().unwrap_or(0.0);
                let n = (sweep / resolution).ceil().clamp(1.0, 1e6) as usize;
                checker.first_blocked_sample(&w[0], &w[1], n).is_none()
            });
            proptest::prop_assert_eq!(sampled_free_path(&checker, &path, resolution), each);
            let outside = vec![a[0], 3.5];
            proptest::prop_assert!(!sampled_free(&checker, &outside, &b, resolution));
        }
    }
}
