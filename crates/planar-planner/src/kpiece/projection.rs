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
            // The projection is of the weighted joint values (a prismatic
            // joint's stroke counts as an angle's 2 rad): the weights are
            // folded into the rows, so the cells and the coordinates agree.
            for r in &mut rows {
                r.iter_mut().zip(space.weights()).for_each(|(x, w)| *x *= w);
            }
            // Cells: a twentieth of the extent of 100 samples (OMPL's
            // default cell sizes).
            let samples: Vec<Vec<f64>> = (0..100).map(|_| robot.sample(rng)).collect();
            for r in rows {
                let p: Vec<f64> = samples
                    .iter()
                    .map(|q| q.iter().zip(&r).map(|(x, y)| x * y).sum())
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

#[cfg(test)]
mod tests {
    use planar_collision::{Goal, Scene};
    use planar_geometry::Transform2;
    use planar_kinematics::{Joint, Robot, seeded_rng};

    use super::*;

    /// The random projection's cells are sized over the same (weighted)
    /// values its coordinates are taken of: random configurations of an
    /// arm with a long prismatic stroke fall within a few dozen cells per
    /// axis (the cells are a 13th of the samples' extent), not thousands.
    #[test]
    fn random_cells_fit_the_coordinates_of_a_long_stroke() {
        let mut joints: Vec<Joint> = (0..14)
            .map(|_| Joint::revolute(1.0, [-3.0, 3.0]).unwrap())
            .collect();
        joints.insert(3, Joint::prismatic(0.0, [0.0, 500.0]).unwrap());
        let robot = Robot::new("stroke", Transform2::IDENTITY, joints).unwrap();
        let start = vec![0.0; robot.dof()];
        let scene = Scene::new(robot, vec![], 0.0, start.clone(), Goal::Q(start)).unwrap();
        let space = Space::new(scene.robot());
        let mut rng = seeded_rng(7);
        let projection =
            Projection::new(scene.checker(), &space, &KpieceOptions::default(), &mut rng);
        assert!(projection.dims() >= 2);
        let mut scratch = Vec::new();
        let coords: Vec<Coord> = (0..400)
            .map(|_| {
                let q = scene.robot().sample(&mut rng);
                projection.coord(scene.checker(), &q, &mut scratch)
            })
            .collect();
        for axis in 0..projection.dims() {
            let lo = coords.iter().map(|c| c[axis]).min().unwrap();
            let hi = coords.iter().map(|c| c[axis]).max().unwrap();
            assert!(
                hi - lo <= 40,
                "axis {axis}: coordinates span {} cells",
                hi - lo
            );
        }
    }
}
