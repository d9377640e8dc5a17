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
use rand::RngExt;
use rand::rngs::Xoshiro256PlusPlus;

use crate::space::Space;

/// Random shortcuts: `attempts` times, two random points on the path
/// (a vertex or a point on a segment) are joined where the motion between
/// them is free; the endpoints stay.
pub(crate) fn shortcut(
    checker: &CollisionChecker,
    space: &Space,
    mut path: Vec<Vec<f64>>,
    attempts: usize,
    rng: &mut Xoshiro256PlusPlus,
) -> Vec<Vec<f64>> {
    for _ in 0..attempts {
        let segments = path.len().saturating_sub(1);
        if segments < 2 {
            break;
        }
        let mut i = rng.random_range(0..segments);
        let mut j = rng.random_range(0..segments);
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
        let mut old = space.distance(&a, &path[i + 1]) + space.distance(&path[j], &b);
        for k in i + 1..j {
            old += space.distance(&path[k], &path[k + 1]);
        }
        if space.distance(&a, &b) >= old - 1e-9 {
            continue;
        }
        // The sub-motions path[i] -> a and b -> path[j+1] are parts of
        // certified motions; all three are re-checked to be sure.
        if !(checker.check_motion(&a, &b).is_free()
            && checker.check_motion(&path[i], &a).is_free()
            && checker.check_motion(&b, &path[j + 1]).is_free())
        {
            continue;
        }
        let mut next = Vec::with_capacity(path.len());
        next.extend_from_slice(&path[..=i]);
        next.push(a);
        next.push(b);
        next.extend_from_slice(&path[j + 1..]);
        path = next;
    }
    path
}

/// Greedy shortcut from the start: the farthest vertex reachable in one
/// certified straight motion, again and again.
pub(crate) fn greedy(checker: &CollisionChecker, path: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let Some(first) = path.first() else {
        return Vec::new();
    };
    let mut out = vec![first.clone()];
    let mut i = 0;
    while i + 1 < path.len() {
        let mut next = i + 1;
        for j in (i + 2..path.len()).rev() {
            if checker.check_motion(&path[i], &path[j]).is_free() {
                next = j;
                break;
            }
        }
        out.push(path[next].clone());
        i = next;
    }
    out
}
