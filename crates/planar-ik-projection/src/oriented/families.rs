//! The per-robot part of the constant-orientation curves
//! ([`OrientedFamilies`](super::OrientedFamilies)): the sub-chains' tails
//! that can meet an orientation, enumerated once per robot and walked per
//! orientation.

use super::*;

/// Every tail of `joints[from..]` at end orientation `phi`: each joint at
/// a limit (one value when fixed), or at most one prismatic joint free.
/// `None` past `budget` (words, as [`ITEM_BUDGET`]).
pub(super) fn tails(
    joints: &[Joint],
    from: usize,
    phi: f64,
    budget: &mut usize,
) -> Option<Vec<Tail>> {
    let mut out = Vec::new();
    let mut q = vec![0.0; joints.len() - from];
    let start = Tail {
        c: phi,
        shift: DVec2::ZERO,
        q: Arc::from(Vec::new()),
        slide: None,
    };
    walk_tail(joints, from, joints.len(), start, &mut q, &mut out, budget).then_some(out)
}

/// Depth-first from the tip: joint `j - 1` next, `state.c` the orientation
/// after it.
pub(super) fn walk_tail(
    joints: &[Joint],
    from: usize,
    j: usize,
    state: Tail,
    q: &mut [f64],
    out: &mut Vec<Tail>,
    budget: &mut usize,
) -> bool {
    if j == from {
        let Some(left) = budget.checked_sub(q.len() + OVERHEAD) else {
            return false;
        };
        *budget = left;
        out.push(Tail {
            q: q.into(),
            ..state
        });
        return true;
    }
    let joint = joints[j - 1];
    let k = j - 1 - from;
    let u = DVec2::from_angle(state.c);
    let values: &[f64] = if joint.min() == joint.max() {
        &[joint.min()]
    } else {
        &[joint.min(), joint.max()]
    };
    for &v in values {
        q[k] = v;
        let next = Tail {
            c: state.c - joint.theta(v),
            shift: state.shift + joint.h(v) * u,
            ..state.clone()
        };
        if !walk_tail(joints, from, j - 1, next, q, out, budget) {
            return false;
        }
    }
    if let JointKind::Prismatic { angle } = joint.kind()
        && joint.min() < joint.max()
        && state.slide.is_none()
    {
        q[k] = joint.min();
        let next = Tail {
            c: state.c - angle,
            shift: state.shift + joint.min() * u,
            slide: Some((k, u, joint.max() - joint.min())),
            ..state
        };
        if !walk_tail(joints, from, j - 1, next, q, out, budget) {
            return false;
        }
    }
    true
}

/// The corners of the sub-chain grown by `joint`: each corner with the
/// joint at either limit (once when fixed). `None` past `budget` (words;
/// the corners given were paid for, and their cost is given back, as
/// these replace them: at most twice the budget is held for a moment).
pub(super) fn grow(corners: &[Corner], joint: &Joint, budget: &mut usize) -> Option<Vec<Corner>> {
    let values: &[f64] = if joint.min() == joint.max() {
        &[joint.min()]
    } else {
        &[joint.min(), joint.max()]
    };
    let count = corners.len() * values.len();
    let len = corners.first().map_or(0, |c| c.q.len()) + 1;
    // The new corners, less the old ones given back.
    let cost = count
        .checked_mul(len + OVERHEAD)?
        .saturating_sub(corners.len() * (len - 1 + OVERHEAD));
    *budget = budget.checked_sub(cost)?;
    let mut out = Vec::with_capacity(count);
    for corner in corners {
        for &v in values {
            let c = corner.c + joint.theta(v);
            let mut q = corner.q.clone();
            q.push(v);
            out.push(Corner {
                end: corner.end + joint.h(v) * DVec2::from_angle(c),
                c,
                q,
            });
        }
    }
    Some(out)
}

impl OrientedFamilies {
    /// The orientation-free part of the reduction for `robot`: the
    /// sub-chain enumerations (sharing [`crate::boundary::WORK_BUDGET`])
    /// and their corners. Incomplete past a budget.
    pub fn new(robot: &Robot) -> OrientedFamilies {
        let scale = robot.max_reach().max(f64::MIN_POSITIVE);
        let mut families = OrientedFamilies {
            levels: Vec::new(),
            complete: false,
            scale,
            visits: WORK_BUDGET,
            items: ITEM_BUDGET,
            whole0: None,
        };
        families.complete = families.build(robot).is_some();
        if !families.complete {
            families.levels.clear();
        }
        families
    }

    pub(super) fn build(&mut self, robot: &Robot) -> Option<()> {
        let joints = robot.joints();
        let base = robot.base();
        if joints.iter().skip(MAX_JOINTS).any(|j| j.min() != j.max()) {
            // Past the sub-chains' enumeration (and any budget).
            return None;
        }
        // The corners of joints 0..t, grown level by level.
        let mut sub_corners = vec![Corner {
            end: base.translation,
            c: base.angle,
            q: Vec::new(),
        }];
        for (t, turning) in joints.iter().enumerate() {
            if turning.is_revolute() && turning.min() < turning.max() {
                let sub = if t == 0 {
                    None
                } else {
                    let sub = Robot::new(robot.name(), base, joints[..t].to_vec()).ok()?;
                    let curves =
                        BoundaryCurves::with_budget(&sub, &mut self.visits).with_scale(self.scale);
                    if !curves.is_complete() {
                        return None;
                    }
                    Some(Arc::new((sub, curves)))
                };
                let mut ends: Vec<DVec2> = sub_corners.iter().map(|c| c.end).collect();
                ends.sort_by(|a, b| a.x.total_cmp(&b.x));
                // The tails at orientation 0, within a budget of their own
                // (the curves are complete without them).
                let mut spare = ITEM_BUDGET;
                let tails0 = tails(joints, t + 1, 0.0, &mut spare);
                self.levels.push(BaseLevel {
                    t,
                    sub,
                    corners: sub_corners.clone(),
                    corner_ends: ends.into(),
                    tails0,
                });
            }
            sub_corners = grow(&sub_corners, turning, &mut self.items)?;
        }
        let mut spare = ITEM_BUDGET;
        self.whole0 = tails(joints, 0, 0.0, &mut spare).map(|found| {
            let mut turns: Vec<f64> = found.iter().map(|t| wrap_angle(t.c)).collect();
            turns.sort_by(f64::total_cmp);
            (turns, ITEM_BUDGET - spare)
        });
        Some(())
    }

    /// Whether a tail of the whole chain may end at the base's orientation
    /// when the end's is `phi`, within [`ANGLE_EPS`] (what
    /// [`OrientedCurves::build`] keeps), and the items those tails cost;
    /// `None` where not known. The tails' orientations at phi are phi plus
    /// those at 0 up to rounding (the same subtractions from another
    /// start), which the slack of 1e-9 rad covers many times over.
    pub(super) fn whole_may_meet(&self, phi: f64, base: f64) -> Option<(bool, usize)> {
        let (turns, cost) = self.whole0.as_ref()?;
        let slack = ANGLE_EPS + 1e-9;
        let want = wrap_angle(base - phi);
        let meets = [want - TAU, want, want + TAU].into_iter().any(|v| {
            let from = turns.partition_point(|c| *c < v - slack);
            turns.get(from).is_some_and(|c| *c <= v + slack)
        });
        Some((meets, *cost))
    }

    /// Whether the enumeration stayed within its budgets.
    pub fn is_complete(&self) -> bool {
        self.complete
    }

    /// The boundary curves at orientation `phi` (radians) of `robot`, the
    /// robot these families were built for.
    pub fn at(&self, robot: &Robot, phi: f64) -> OrientedCurves {
        self.at_with(robot, phi, false)
    }

    /// As [`OrientedFamilies::at`], for proofs: the isolated corner points
    /// of the levels are not listed (their joint vectors, one per corner
    /// and tail, are most of the cost on long chains), so
    /// [`OrientedCurves::on_segment`] does not report them, while
    /// [`OrientedCurves::near`] still sees them. A finite set of points
    /// does not separate the plane: a segment that meets no curve or slide
    /// joins two points of one component of the complement of the
    /// boundary even if it passes through such a point.
    pub fn at_lean(&self, robot: &Robot, phi: f64) -> OrientedCurves {
        self.at_with(robot, phi, true)
    }

    pub(super) fn at_with(&self, robot: &Robot, phi: f64, lean: bool) -> OrientedCurves {
        let mut curves = OrientedCurves {
            levels: Vec::new(),
            points: Vec::new(),
            slides: Vec::new(),
            complete: false,
            scale: self.scale,
            lean,
        };
        curves.complete = self.complete && curves.build(self, robot, phi).is_some();
        if !curves.complete {
            curves.levels.clear();
            curves.points.clear();
            curves.slides.clear();
        }
        curves
    }
}
