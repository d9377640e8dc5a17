//! Reachable radius intervals along one ray: coarse search, Monte Carlo
//! seeds, bisection with witnesses.

use std::sync::OnceLock;

use planar_geometry::{DVec2, angle_diff};

use planar_ik_projection::boundary::{BoundaryCurves, Candidate};
use planar_ik_projection::oriented::OrientedCurves;
use planar_ik_projection::{DlsOptions, IkOptions, Outcome, Solver, Target, Tolerance};
use planar_kinematics::Robot;

use crate::map::{Interval, PolarMap};
use crate::options::{
    SAMPLE_WORDS, SPAN_WORDS, WorkspaceMethod, WorkspaceOptions, WorkspaceOptionsError,
};
use crate::samples::{IkFrame, monte_carlo_radii, orientation_samples, uniform_samples};

/// The polar workspace of one robot, for any orientation or a fixed one.
#[derive(Debug, Clone)]
pub struct Workspace {
    robot: Robot,
    /// The IK's view of the robot: see [`IkFrame`].
    frame: IkFrame,
    /// The membership solver, on `frame.robot`.
    solver: Solver,
    /// The solver with a larger search budget, for the decisive gap tests.
    decisive: Solver,
    orientation: Option<f64>,
    options: WorkspaceOptions,
    /// `options.tolerance`, resolved for this robot.
    tolerance: f64,
    /// Monte Carlo end points as (polar angle, radius), sorted by angle.
    seeds: Vec<(f64, f64)>,
    /// The critical families, when their enumeration is complete (position
    /// workspace only): the exact method.
    curves: Option<BoundaryCurves>,
    /// The same for the constant-orientation workspace.
    oriented: Option<OrientedCurves>,
    /// A configuration reaching the base point, if any (r = 0 on every ray).
    at_base: Option<Vec<f64>>,
    /// Exact method: seeded uniform samples as (polar angle, radius, q),
    /// sorted by angle; membership certificates for the gaps.
    /// Built on first need ([`Workspace::samples`]): a ray whose gaps the
    /// path certificates decide, and the base, need none.
    samples: OnceLock<Vec<(f64, f64, Vec<f64>)>>,
}

impl Workspace {
    /// The workspace of `robot`, its options validated first
    /// ([`WorkspaceOptions::validate`]); `orientation` (radians) fixes the end
    /// orientation (the constant-orientation workspace).
    ///
    /// # Errors
    /// [`WorkspaceOptionsError`] for an option out of its domain or a non-finite
    /// orientation.
    pub fn try_new(
        robot: &Robot,
        orientation: Option<f64>,
        options: WorkspaceOptions,
    ) -> Result<Workspace, WorkspaceOptionsError> {
        options.validate()?;
        if let Some(phi) = orientation.filter(|phi| !phi.is_finite()) {
            return Err(WorkspaceOptionsError::Orientation(phi));
        }
        Ok(Workspace::new(robot, orientation, options))
    }

    /// The workspace of `robot`; `orientation` (radians) fixes the end
    /// orientation (the constant-orientation workspace). WorkspaceOptions out of
    /// their domain are brought into it (counts clamped to
    /// 2..=[`MAX_COARSE`](crate::MAX_COARSE) and [`MAX_SAMPLES`](crate::MAX_SAMPLES), a bad tolerance or band
    /// replaced by the default), and a non-finite orientation is taken as
    /// 0: [`Workspace::try_new`] reports them instead.
    pub fn new(robot: &Robot, orientation: Option<f64>, options: WorkspaceOptions) -> Workspace {
        let options = options.bounded();
        let orientation = orientation.map(|phi| if phi.is_finite() { phi } else { 0.0 });
        // Membership tests near a boundary are often out of reach: a smaller
        // search budget than for single targets keeps them cheap.
        // The IK's tolerance is the output tolerance, capped relative to the
        // robot's size: a membership test must not call a point reachable
        // because the boundary passes within 1e-6 of a tiny robot's gap.
        let frame = IkFrame::new(robot);
        let tolerance = Tolerance::OUTPUT.relative_to(robot, 1e-8);
        let tolerance = Tolerance {
            position: tolerance.position * frame.scale,
            ..tolerance
        };
        let exact = options.method == WorkspaceMethod::Exact;
        let curves = (orientation.is_none() && exact)
            .then(|| BoundaryCurves::new(robot))
            .filter(BoundaryCurves::is_complete);
        let oriented = orientation
            .filter(|_| exact)
            .map(|phi| OrientedCurves::new(robot, phi))
            .filter(OrientedCurves::is_complete);
        let is_exact = curves.is_some() || oriented.is_some();
        // The IK's proofs of the spans (cells of two joint vectors each, at
        // most SPAN_WORDS of them). The exact method needs neither them nor
        // the IK's own boundary
        // curves: its candidates are exact, and a membership test the IK
        // cannot prove is `None` as an unreachable one is (the answers are
        // the same, only cheaper to find: the span proofs of paper-5dof
        // took 80 ms, almost all of its start-up). The sampled search
        // keeps them: most of its coarse radii are out of reach.
        let span_cells = if is_exact {
            0
        } else {
            IkOptions::default()
                .span_cells
                .min(SPAN_WORDS / (2 * robot.dof() + crate::boundary::OVERHEAD))
        };
        let ik = IkOptions {
            tolerance,
            span_cells,
            search_attempts: 8,
            boundary_polish: 100,
            fallback: DlsOptions {
                restarts: 2,
                ..DlsOptions::default()
            },
            boundary_proofs: false,
            ..IkOptions::default()
        };
        let decisive = IkOptions {
            tolerance,
            span_cells,
            search_attempts: 64,
            boundary_polish: 100,
            fallback: DlsOptions {
                restarts: 16,
                ..DlsOptions::default()
            },
            boundary_proofs: false,
            ..IkOptions::default()
        };
        let mut seeds = if is_exact || options.method == WorkspaceMethod::Paper {
            Vec::new()
        } else if let Some(phi) = orientation {
            orientation_samples(robot, phi, options.samples, 0x5eed_0f5a)
                .map(|(a, r, _)| (a, r))
                .collect()
        } else {
            monte_carlo_radii(robot, options.samples, 0x5eed_0f5a)
        };
        seeds.sort_by(|a, b| a.0.total_cmp(&b.0));
        // One set-up (the sub-chains' reaches cost O(n^2) for n joints),
        // two budgets.
        let solver = Solver::with_options(&frame.robot, ik);
        let decisive = solver.with_options_of(decisive);
        let mut ws = Workspace {
            robot: robot.clone(),
            solver,
            decisive,
            frame,
            orientation,
            options,
            tolerance: options
                .tolerance
                .unwrap_or_else(|| 1e-6f64.min(1e-8 * robot.max_reach())),
            seeds,
            curves,
            oriented,
            at_base: None,
            samples: OnceLock::new(),
        };
        ws.at_base = ws.reach_base();
        ws
    }

    /// Exact method: seeded uniform samples as (polar angle, radius, q),
    /// sorted by angle, built on first need (empty for the sampled
    /// method).
    fn samples(&self) -> &[(f64, f64, Vec<f64>)] {
        self.samples.get_or_init(|| {
            if !self.is_exact() {
                return Vec::new();
            }
            let robot = &self.robot;
            // The certificates keep their joint vectors: at most
            // SAMPLE_WORDS of them.
            let kept = self
                .options
                .samples
                .min(SAMPLE_WORDS / (robot.dof() + crate::boundary::OVERHEAD));
            let mut samples: Vec<(f64, f64, Vec<f64>)> = match self.orientation {
                Some(phi) => orientation_samples(robot, phi, kept, 0x5a3f_1e5d).collect(),
                None => uniform_samples(robot, kept, 0x5a3f_1e5d).collect(),
            };
            samples.sort_by(|a, b| a.0.total_cmp(&b.0));
            samples
        })
    }

    /// A configuration reaching the base point, when it is an interior
    /// point of the workspace: then r = 0 ends the first interval of every
    /// ray although it lies on no boundary curve. Decided on one ray: the
    /// gap before its first candidate is reachable on every ray when the
    /// base is interior and on none when it is outside (the reachable
    /// radii are closed); a base on the boundary is a candidate of every
    /// ray already.
    fn reach_base(&self) -> Option<Vec<f64>> {
        if !self.is_exact() {
            return self.member(0.0, 0.0, None);
        }
        if let Some(q) = self.member(0.0, 0.0, None) {
            return Some(q);
        }
        // The exhaustive search of the joint box: it proves a base far
        // from the workspace outside, or finds it, with no search for a
        // certificate (where its cells run out, the walks below decide).
        match self.solver.search_joint_box(&self.target(0.0, 0.0)) {
            Outcome::Solved(s) => return Some(self.frame.q_of_robot(&s.q)),
            Outcome::Unreachable(_) => return None,
            Outcome::Failed => {}
        }
        // From the samples nearest the base, walk straight to it.
        let mut near: Vec<&(f64, f64, Vec<f64>)> = self.samples().iter().collect();
        near.sort_by(|a, b| a.1.total_cmp(&b.1));
        for (angle, r, q) in near.into_iter().take(8) {
            let mut q = q.clone();
            let mut ok = true;
            for step in (0..8).rev() {
                let rr = r * step as f64 / 8.0;
                match self.member(*angle, rr, Some(&q)) {
                    Some(found) => q = found,
                    None => {
                        ok = false;
                        break;
                    }
                }
            }
            if ok {
                return Some(q);
            }
        }
        let first = self
            .candidates(0.0)?
            .into_iter()
            .min_by(|a, b| a.r.total_cmp(&b.r))?;
        if first.r <= 1e-12 * self.robot.max_reach() {
            return None;
        }
        let origin = Candidate {
            r: 0.0,
            q: first.q.clone(),
        };
        if !self.gap_reachable(0.0, &origin, &first) {
            return None;
        }
        // Interior: walk the witness in to the base.
        let mut q = self.member(0.0, 0.5 * first.r, Some(&first.q))?;
        let mut r = 0.5 * first.r;
        loop {
            if let Some(found) = self.member(0.0, 0.0, Some(&q)) {
                return Some(found);
            }
            r *= 0.5;
            q = self.member(0.0, r, Some(&q))?;
        }
    }

    /// Whether the rays are computed by the exact method (boundary-curve
    /// candidates, see [`BoundaryCurves`](crate::BoundaryCurves)) rather than the sampled search.
    pub fn is_exact(&self) -> bool {
        self.curves.is_some() || self.oriented.is_some()
    }

    /// The boundary-curve crossings of the ray at `alpha`, when the exact
    /// method applies.
    fn candidates(&self, alpha: f64) -> Option<Vec<Candidate>> {
        let base = self.robot.base().translation;
        let u = DVec2::new(alpha.cos(), alpha.sin());
        if let Some(curves) = &self.curves {
            return Some(curves.on_ray(&self.robot, base, u));
        }
        Some(self.oriented.as_ref()?.on_ray(&self.robot, base, u))
    }

    /// The robot.
    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    /// The IK target at radius `r` on ray `alpha`, in the IK's frame: a
    /// pose at the fixed orientation, or a position.
    fn target(&self, alpha: f64, r: f64) -> Target {
        let u = DVec2::new(alpha.cos(), alpha.sin());
        let position = self.frame.origin + (self.frame.scale * r) * u;
        match self.orientation {
            Some(phi) => Target::Pose { position, phi },
            None => Target::Position(position),
        }
    }

    /// A joint vector reaching the point at radius `r` on ray `alpha`, if
    /// the IK finds one (seeded with `near` when given).
    fn member(&self, alpha: f64, r: f64, near: Option<&[f64]>) -> Option<Vec<f64>> {
        let target = self.target(alpha, r);
        let outcome = match near {
            Some(q) => self.solver.solve_seeded(&target, &self.frame.q_in_frame(q)),
            None => self.solver.solve(&target),
        };
        match outcome {
            Outcome::Solved(s) => Some(self.frame.q_of_robot(&s.q)),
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
        while (inside - out).abs() > self.tolerance {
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

    /// Whether the open gap between two reachable radii on a ray (no
    /// candidate inside) is reachable: a configuration between the two
    /// witnesses, one membership test at its middle seeded from either
    /// end, a sample, then unseeded tests with a larger budget.
    ///
    /// Every test is deterministic and only ever certifies a reachable
    /// gap, so the answer is their disjunction, whatever the order. The
    /// order is by cost: the seeded tests (a few microseconds each) come
    /// before the samples, whose 20,000 forward kinematics and sort are
    /// built on first need (some 7 ms on paper-5dof) and, on the configs
    /// robots' 360 rays, are then never needed.
    fn gap_reachable(&self, alpha: f64, a: &Candidate, b: &Candidate) -> bool {
        let mid = 0.5 * (a.r + b.r);
        if self.path_in_gap(alpha, a, b)
            || self.member(alpha, mid, Some(&a.q)).is_some()
            || self.member(alpha, mid, Some(&b.q)).is_some()
            || self.sample_in_gap(alpha, a.r, b.r)
        {
            return true;
        }
        // The whole gap decides the ray: before calling it unreachable,
        // spend a larger budget, at the middle and at the quarters.
        [0.5, 0.25, 0.75].iter().any(|f| {
            let r = a.r + f * (b.r - a.r);
            matches!(
                self.decisive.solve(&self.target(alpha, r)),
                Outcome::Solved(_)
            )
        })
    }

    /// Whether a configuration on the straight joint-space path between the
    /// witnesses of the gap's ends certifies a point of its middle half:
    /// the end's distance from the base runs continuously from `a.r` to
    /// `b.r` along the path, so bisection finds a configuration at a
    /// distance in the middle half of the gap, and when joint 1 (revolute,
    /// its centre the base) can turn it onto the ray within its limits, the
    /// turned configuration reaches the ray there. Some 60 FK evaluations,
    /// against an IK solve: the cheapest test, and exact (no tolerance
    /// beyond the rounding of the FK, far inside the middle half of a gap
    /// wider than [`crate::boundary::POSITION_EPS`] of the reach). Position
    /// workspace only (turning joint 1 turns the end).
    fn path_in_gap(&self, alpha: f64, a: &Candidate, b: &Candidate) -> bool {
        let n = self.robot.dof();
        let first = self.robot.joints()[0];
        if !first.is_revolute() || self.orientation.is_some() || a.q.len() != n || b.q.len() != n {
            return false;
        }
        let base = self.robot.base().translation;
        let width = b.r - a.r;
        let (lo, hi, mid) = (a.r + 0.25 * width, a.r + 0.75 * width, a.r + 0.5 * width);
        let mut q = a.q.clone();
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        for _ in 0..64 {
            let t = 0.5 * (t0 + t1);
            for ((v, x), y) in q.iter_mut().zip(&a.q).zip(&b.q) {
                *v = x + t * (y - x);
            }
            let e = self.robot.fk(&q).translation - base;
            let rho = e.length();
            if rho > lo && rho < hi {
                let turned = q[0] + angle_diff(alpha, e.y.atan2(e.x));
                return turned >= first.min() && turned <= first.max();
            }
            if rho < mid {
                t0 = t;
            } else {
                t1 = t;
            }
        }
        false
    }

    /// Whether a sample of the arm certifies a point of the open gap
    /// (lo, hi) on ray `alpha`: a sample near the ray with its radius in the
    /// gap, turned onto the ray by joint 1 (a revolute joint turns the arm
    /// about the base) within its limits, or else the seed of a membership
    /// test at the gap's middle.
    fn sample_in_gap(&self, alpha: f64, lo: f64, hi: f64) -> bool {
        let band = self.options.band;
        let first = self.robot.joints()[0];
        let samples = self.samples();
        let start = samples.partition_point(|s| s.0 < alpha - band);
        let wrapped = samples
            .iter()
            .take_while(|s| s.0 < alpha + band - std::f64::consts::TAU);
        let ahead = samples[start..].iter().take_while(|s| s.0 <= alpha + band);
        let behind = samples
            .iter()
            .rev()
            .take_while(|s| s.0 > alpha - band + std::f64::consts::TAU);
        let mut tried = 0;
        for (angle, r, q) in ahead.chain(wrapped).chain(behind) {
            if *r <= lo || *r >= hi {
                continue;
            }
            if first.is_revolute() && self.orientation.is_none() {
                let turned = q[0] + angle_diff(alpha, *angle);
                if turned >= first.min() && turned <= first.max() {
                    return true;
                }
            }
            // Otherwise the sample seeds a membership test at the middle of
            // the gap, the point farthest from the candidates on either side
            // (a test near an end could meet the boundary within the
            // tolerance from outside).
            if tried < 2 {
                tried += 1;
                if self.member(alpha, 0.5 * (lo + hi), Some(q)).is_some() {
                    return true;
                }
            }
        }
        false
    }

    /// The exact method: every candidate boundary radius is reachable (it
    /// carries its configuration), and membership is constant between
    /// consecutive candidates.
    fn exact_ray(&self, mut candidates: Vec<Candidate>, alpha: f64) -> Vec<Interval> {
        if let Some(q) = &self.at_base {
            candidates.push(Candidate {
                r: 0.0,
                q: q.clone(),
            });
        }
        candidates.sort_by(|a, b| a.r.total_cmp(&b.r));
        let same = crate::boundary::POSITION_EPS * self.robot.max_reach();
        candidates.dedup_by(|b, a| b.r - a.r <= same);
        let mut intervals: Vec<Interval> = Vec::new();
        let mut last: Option<Candidate> = None;
        for c in candidates {
            let joined = last.as_ref().is_some_and(|prev| {
                c.r - prev.r <= self.tolerance || self.gap_reachable(alpha, prev, &c)
            });
            match intervals.last_mut() {
                Some(open) if joined => {
                    open.r[1] = c.r;
                    open.witness[1].clone_from(&c.q);
                }
                _ => intervals.push(Interval {
                    r: [c.r, c.r],
                    witness: [c.q.clone(), c.q.clone()],
                }),
            }
            last = Some(c);
        }
        intervals
    }

    /// The reachable intervals on the ray at polar angle `alpha` (radians,
    /// world frame, from the base), sorted and strictly separated.
    pub fn ray(&self, alpha: f64) -> Vec<Interval> {
        if let Some(candidates) = self.candidates(alpha) {
            return self.exact_ray(candidates, alpha);
        }
        self.sampled_ray(alpha)
    }

    /// The workspace on `n` equally spaced rays over the full turn, at the
    /// angles of `planar workspace --rays n` (ray k at 360 k / n degrees,
    /// in radians), with its [`area`](PolarMap::area). `n = 0` gives no
    /// rays and area 0.
    pub fn rays(&self, n: usize) -> PolarMap {
        let alpha: Vec<f64> = (0..n)
            .map(|k| ((360.0 * k as f64 / n as f64) % 360.0).to_radians())
            .collect();
        let intervals = alpha.iter().map(|&a| self.ray(a)).collect();
        PolarMap { alpha, intervals }
    }

    /// The sampled search: coarse radii and Monte Carlo crossings, then
    /// bisection at every change of membership.
    fn sampled_ray(&self, alpha: f64) -> Vec<Interval> {
        let (r_min, r_max) = if self.options.method == WorkspaceMethod::Paper {
            match crate::paper::paper_max(&self.robot, alpha) {
                Some(hi) => (crate::paper::paper_min(&self.robot).min(hi), hi),
                None => return Vec::new(),
            }
        } else {
            (0.0, self.robot.max_reach())
        };
        let n = self.options.coarse.max(2);
        let mut radii: Vec<f64> = (0..=n)
            .map(|k| r_min + (r_max - r_min) * k as f64 / n as f64)
            .collect();
        // Radii where Monte Carlo samples cross near the ray.
        let band = self.options.band;
        radii.extend(
            self.seeds
                .iter()
                .filter(|(a, _)| angle_diff(*a, alpha).abs() <= band)
                .map(|&(_, r)| r),
        );
        radii.sort_by(f64::total_cmp);
        radii.dedup_by(|a, b| (*a - *b).abs() <= 0.5 * self.tolerance);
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
                Some(prev) if lo - prev.r[1] <= self.tolerance => {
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

#[cfg(test)]
mod tests {
    use super::*;
    use planar_kinematics::Joint;

    /// The gaps of a ratio arm (links 1e6, 1, 1e-6) that the IK once
    /// decided, at some 5 ms a ray (the 1e-6 link's crossings lie 1e-6
    /// apart, a million units out, where its solves are slow), are
    /// certified by configurations between the witnesses of their ends:
    /// all but a handful of the reachable gaps of 360 rays.
    #[test]
    fn witness_paths_certify_the_gaps_of_a_ratio_arm() {
        let joints = [1e6, 1.0, 1e-6]
            .iter()
            .map(|&l| Joint::revolute_deg(l, [-170.0, 170.0]).unwrap())
            .collect();
        let robot = Robot::new("ratio", planar_geometry::Transform2::IDENTITY, joints).unwrap();
        let ws = Workspace::new(&robot, None, WorkspaceOptions::default());
        let (mut reachable, mut by_path) = (0, 0);
        for k in 0..360 {
            let alpha = (k as f64).to_radians();
            let mut c = ws.candidates(alpha).unwrap();
            c.sort_by(|a, b| a.r.total_cmp(&b.r));
            for w in c.windows(2) {
                if w[1].r - w[0].r > ws.tolerance && ws.gap_reachable(alpha, &w[0], &w[1]) {
                    reachable += 1;
                    by_path += usize::from(ws.path_in_gap(alpha, &w[0], &w[1]));
                }
            }
        }
        assert!(reachable > 900, "{reachable}");
        assert!(by_path + 5 >= reachable, "{by_path} of {reachable}");
    }

    /// Issue 21 item 4: the gaps of paper-5dof's 360 rays are decided by
    /// the path certificates and the seeded tests, so the 20,000 sample
    /// certificates (7 ms of an 12 ms `planar workspace --rays 360`) are
    /// never drawn. They were drawn before the seeded tests, for the 229
    /// gaps the path certificates miss.
    #[test]
    fn paper_robot_rays_need_no_sample_certificates() {
        let robot = planar_kinematics::paper_robot();
        let ws = Workspace::new(&robot, None, WorkspaceOptions::default());
        assert!(ws.is_exact());
        let map = ws.rays(360);
        // Not vacuous: every candidate but an interval's first joined it
        // across a gap (or within the tolerance).
        let intervals: usize = map.intervals.iter().map(Vec::len).sum();
        let candidates: usize = map
            .alpha
            .iter()
            .map(|&a| ws.candidates(a).map_or(0, |c| c.len()))
            .sum();
        assert!(candidates > intervals + 600, "{candidates}, {intervals}");
        assert!(ws.samples.get().is_none(), "the samples were drawn");
    }
}
