//! Reachable radius intervals along one ray: coarse search, Monte Carlo
//! seeds, bisection with witnesses.

use planar_geometry::{DVec2, angle_diff};
use planar_ik_projection::{DlsOptions, Options as IkOptions, Outcome, Solver, Target};
use planar_kinematics::Robot;

/// One reachable interval [r_min, r_max] on a ray, with a witness joint
/// vector (internal units) for each endpoint: FK of `witness[0]` is the
/// point at radius `r[0]` (within the IK's tolerance), and so on.
#[derive(Debug, Clone, PartialEq)]
pub struct Interval {
    /// [r_min, r_max], length units, r_min <= r_max.
    pub r: [f64; 2],
    /// Joint vectors reaching the endpoints.
    pub witness: [Vec<f64>; 2],
}

/// Tuning of the ray search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Accuracy of the interval endpoints, length units.
    pub tolerance: f64,
    /// Coarse radii per ray, equally spaced in [0, R_max].
    pub coarse: usize,
    /// Seeded Monte Carlo samples of the arm whose crossings of a ray add
    /// candidate radii (position workspace only).
    pub samples: usize,
    /// Angular half-width of the band of samples taken for a ray, radians.
    pub band: f64,
}

impl Default for Options {
    fn default() -> Options {
        Options {
            tolerance: 1e-6,
            coarse: 64,
            samples: 20_000,
            band: 0.5f64.to_radians(),
        }
    }
}

/// The polar workspace of one robot, for any orientation or a fixed one.
#[derive(Debug, Clone)]
pub struct Workspace {
    robot: Robot,
    solver: Solver,
    orientation: Option<f64>,
    options: Options,
    /// Monte Carlo end points as (polar angle, radius), sorted by angle.
    seeds: Vec<(f64, f64)>,
}

/// Polar angles and radii about the base of the end points of `count`
/// seeded uniform joint vectors: the Monte Carlo baseline of the workspace.
pub fn monte_carlo_radii(robot: &Robot, count: usize, seed: u64) -> Vec<(f64, f64)> {
    let base = robot.base().translation;
    robot
        .sample_seeded(seed, count)
        .iter()
        .map(|q| {
            let v = robot.fk(q).translation - base;
            (v.y.atan2(v.x), v.length())
        })
        .collect()
}

impl Workspace {
    /// The workspace of `robot`; `orientation` (radians) fixes the end
    /// orientation (the constant-orientation workspace).
    pub fn new(robot: &Robot, orientation: Option<f64>, options: Options) -> Workspace {
        // Membership tests near a boundary are often out of reach: a smaller
        // search budget than for single targets keeps them cheap.
        let ik = IkOptions {
            search_attempts: 8,
            fallback: DlsOptions {
                restarts: 2,
                ..DlsOptions::default()
            },
            ..IkOptions::default()
        };
        let mut seeds = if orientation.is_none() {
            monte_carlo_radii(robot, options.samples, 0x5eed_0f5a)
        } else {
            Vec::new()
        };
        seeds.sort_by(|a, b| a.0.total_cmp(&b.0));
        Workspace {
            robot: robot.clone(),
            solver: Solver::with_options(robot, ik),
            orientation,
            options,
            seeds,
        }
    }

    /// The robot.
    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    /// A joint vector reaching the point at radius `r` on ray `alpha`, if
    /// the IK finds one (seeded with `near` when given).
    fn member(&self, alpha: f64, r: f64, near: Option<&[f64]>) -> Option<Vec<f64>> {
        let base = self.robot.base().translation;
        let position = base + r * DVec2::new(alpha.cos(), alpha.sin());
        let target = match self.orientation {
            Some(phi) => Target::Pose { position, phi },
            None => Target::Position(position),
        };
        let outcome = match near {
            Some(q) => self.solver.solve_seeded(&target, q),
            None => self.solver.solve(&target),
        };
        match outcome {
            Outcome::Solved(s) => Some(s.q),
            Outcome::Unreachable(_) | Outcome::Failed => None,
        }
    }

    /// The boundary between radius `out` (not reachable) and `inside`
    /// (reachable by `q`), to the tolerance; the reachable side is kept, so
    /// the witness meets the returned radius.
    fn bisect(
        &self,
        alpha: f64,
        mut out: f64,
        mut inside: f64,
        mut q: Vec<f64>,
    ) -> (f64, Vec<f64>) {
        while (inside - out).abs() > self.options.tolerance {
            let mid = 0.5 * (inside + out);
            match self.member(alpha, mid, Some(&q)) {
                Some(found) => {
                    inside = mid;
                    q = found;
                }
                None => out = mid,
            }
        }
        (inside, q)
    }

    /// The reachable intervals on the ray at polar angle `alpha` (radians,
    /// world frame, from the base), sorted and strictly separated.
    pub fn ray(&self, alpha: f64) -> Vec<Interval> {
        let r_max = self.robot.max_reach();
        let n = self.options.coarse.max(2);
        let mut radii: Vec<f64> = (0..=n).map(|k| r_max * k as f64 / n as f64).collect();
        // Radii where Monte Carlo samples cross near the ray.
        let band = self.options.band;
        radii.extend(
            self.seeds
                .iter()
                .filter(|(a, _)| angle_diff(*a, alpha).abs() <= band)
                .map(|&(_, r)| r),
        );
        radii.sort_by(f64::total_cmp);
        radii.dedup_by(|a, b| (*a - *b).abs() <= 0.5 * self.options.tolerance);
        let mut hits: Vec<Option<Vec<f64>>> = Vec::with_capacity(radii.len());
        let mut last: Option<Vec<f64>> = None;
        for &r in &radii {
            let found = self.member(alpha, r, last.as_deref());
            if found.is_some() {
                last.clone_from(&found);
            }
            hits.push(found);
        }
        let mut intervals: Vec<Interval> = Vec::new();
        let mut i = 0;
        while i < radii.len() {
            let Some(q_first) = hits[i].clone() else {
                i += 1;
                continue;
            };
            let mut j = i;
            while j + 1 < radii.len() && hits[j + 1].is_some() {
                j += 1;
            }
            let (lo, q_lo) = if i == 0 {
                (radii[0], q_first)
            } else {
                self.bisect(alpha, radii[i - 1], radii[i], q_first)
            };
            let q_last = hits[j].clone().unwrap_or_default();
            let (hi, q_hi) = if j + 1 == radii.len() {
                (radii[j], q_last)
            } else {
                self.bisect(alpha, radii[j + 1], radii[j], q_last)
            };
            match intervals.last_mut() {
                // Touching intervals are merged.
                Some(prev) if lo - prev.r[1] <= self.options.tolerance => {
                    prev.r[1] = hi;
                    prev.witness[1] = q_hi;
                }
                _ => intervals.push(Interval {
                    r: [lo, hi],
                    witness: [q_lo, q_hi],
                }),
            }
            i = j + 1;
        }
        intervals
    }
}

/// The area of the workspace from its intervals on `rays` equally spaced
/// rays covering the full turn (in ray order): sum over rays of
/// (2 pi / rays) (r_max^2 - r_min^2) / 2.
pub fn area(rays: &[Vec<Interval>]) -> f64 {
    if rays.is_empty() {
        return 0.0;
    }
    let wedge = std::f64::consts::TAU / rays.len() as f64;
    rays.iter()
        .flatten()
        .map(|i| 0.5 * wedge * (i.r[1] * i.r[1] - i.r[0] * i.r[0]))
        .sum()
}
