//! The projection of a configuration onto the planner's coarse grid: the
//! plane positions of the chain's middle joint and end point, or a random
//! orthonormal projection of the joint values (OMPL's chain benchmark).

use super::*;

/// A standard normal deviate (Box–Muller).
pub(super) fn normal(rng: &mut Xoshiro256PlusPlus) -> f64 {
    let u: f64 = 1.0 - rng.random::<f64>();
    let v: f64 = rng.random::<f64>();
    (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
}

/// The projection: the plane positions of the chain's middle joint and of
/// its end point, in cells of `cell` length units; or (`random`) a random
/// orthonormal projection of the joint values onto a few axes, as OMPL's
/// chain benchmark uses.
#[derive(Debug)]
pub(super) struct Projection {
    /// Index into the joint centres of the middle point (none for arms of
    /// fewer than 3 joints).
    pub(super) middle: Option<usize>,
    pub(super) cell: f64,
    /// Rows of a random projection of the joint values, with their cells.
    pub(super) random: Vec<(Vec<f64>, f64)>,
}

impl Projection {
    pub(super) fn new(
        checker: &CollisionChecker,
        space: &Space,
        options: &KpieceOptions,
        rng: &mut Xoshiro256PlusPlus,
    ) -> Projection {
        let robot = checker.robot();
        let n = robot.dof();
        let mut random = Vec::new();
        if options.random_projection && n >= 2 {
            let dims = ((n as f64).ln().ceil() as usize).clamp(2, 4);
            let mut rows: Vec<Vec<f64>> = Vec::new();
            for _ in 0..dims {
                let mut r: Vec<f64> = (0..n).map(|_| normal(rng)).collect();
                for prev in &rows {
                    let dot: f64 = r.iter().zip(prev).map(|(x, y)| x * y).sum();
                    for (x, y) in r.iter_mut().zip(prev) {
                        *x -= dot * y;
                    }
                }
                let norm = r.iter().map(|x| x * x).sum::<f64>().sqrt().max(1e-12);
                r.iter_mut().for_each(|x| *x /= norm);
                rows.push(r);
            }
            // Cells: a twentieth of the extent of 100 samples (OMPL's
            // default cell sizes).
            let samples: Vec<Vec<f64>> = (0..100).map(|_| robot.sample(rng)).collect();
            for r in rows {
                let p: Vec<f64> = samples
                    .iter()
                    .map(|q| {
                        q.iter()
                            .zip(&r)
                            .zip(space.weights())
                            .map(|((x, y), w)| x * y * w)
                            .sum()
                    })
                    .collect();
                let lo = p.iter().copied().fold(f64::INFINITY, f64::min);
                let hi = p.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                let cell = ((hi - lo) * options.cell_size * 0.5).max(1e-9);
                random.push((r, cell));
            }
        }
        Projection {
            middle: (n >= 3).then_some(n / 2),
            cell: (options.cell_size * robot.max_reach()).max(f64::MIN_POSITIVE),
            random,
        }
    }

    /// Axes of the grid.
    pub(super) fn dims(&self) -> usize {
        if !self.random.is_empty() {
            self.random.len()
        } else if self.middle.is_some() {
            4
        } else {
            2
        }
    }

    pub(super) fn coord(
        &self,
        checker: &CollisionChecker,
        q: &[f64],
        scratch: &mut Vec<DVec2>,
    ) -> Coord {
        let cell = |x: f64, size: f64| (x / size).floor().clamp(-1e9, 1e9) as i32;
        if !self.random.is_empty() {
            let mut c = [0; 4];
            for (k, (r, size)) in self.random.iter().enumerate() {
                let p: f64 = q.iter().zip(r).map(|(x, y)| x * y).sum();
                c[k] = cell(p, *size);
            }
            return c;
        }
        let robot = checker.robot();
        robot.joint_centres_into(q, scratch);
        let tip = scratch[scratch.len() - 1];
        match self.middle {
            Some(m) => {
                let p = scratch[m];
                [
                    cell(p.x, self.cell),
                    cell(p.y, self.cell),
                    cell(tip.x, self.cell),
                    cell(tip.y, self.cell),
                ]
            }
            None => [cell(tip.x, self.cell), cell(tip.y, self.cell), 0, 0],
        }
    }
}
