//! What a walk over the chain's pairs looks for ([`PairVisitor`]s): any
//! pair in self-collision, the first, all of them, the nearest pair, and
//! the pairs that bound a certified motion's next step.

use super::*;

/// Finds any pair in self-collision (stops at the first found).
pub(crate) struct AnyCollision {
    pub(crate) found: bool,
}

impl PairVisitor for AnyCollision {
    fn descend(&mut self, gap2: f64, required: f64, _: usize, _: usize) -> bool {
        gap2 <= required * required
    }
    fn leaf(&mut self, pair: LinkPair) -> Step {
        if pair.collides() {
            self.found = true;
            Step::Stop
        } else {
            Step::Continue
        }
    }
}

/// Finds the pair in self-collision with the lowest `second`, then the
/// lowest `first`.
pub(crate) struct FirstCollision {
    pub(crate) best: Option<LinkPair>,
}

impl PairVisitor for FirstCollision {
    fn descend(&mut self, gap2: f64, required: f64, first: usize, _: usize) -> bool {
        // A run pair whose first link is past the best pair's second cannot
        // hold a lower pair (every pair in it has second > first).
        gap2 <= required * required && self.best.is_none_or(|b| first < b.second)
    }
    fn leaf(&mut self, pair: LinkPair) -> Step {
        if pair.collides()
            && self
                .best
                .is_none_or(|b| (pair.second, pair.first) < (b.second, b.first))
        {
            self.best = Some(pair);
        }
        Step::Continue
    }
}

/// Collects every pair in self-collision.
pub(crate) struct AllCollisions {
    pub(crate) pairs: Vec<LinkPair>,
}

impl PairVisitor for AllCollisions {
    fn descend(&mut self, gap2: f64, required: f64, _: usize, _: usize) -> bool {
        gap2 <= required * required
    }
    fn leaf(&mut self, pair: LinkPair) -> Step {
        if pair.collides() {
            self.pairs.push(pair);
        }
        Step::Continue
    }
}

/// Finds the pair of smallest margin (`distance - required`); ties go to
/// the lower `second`, then the lower `first`.
pub(crate) struct NearestPair {
    pub(crate) best: Option<LinkPair>,
}

impl PairVisitor for NearestPair {
    fn descend(&mut self, gap2: f64, required: f64, _: usize, _: usize) -> bool {
        match self.best {
            None => true,
            // Every pair of the runs has a margin of at least gap -
            // required; keep the runs when that could tie the best.
            Some(b) => {
                let reach = b.margin() + required;
                reach >= 0.0 && gap2 <= slack(reach) * slack(reach)
            }
        }
    }
    fn leaf(&mut self, pair: LinkPair) -> Step {
        let better = match self.best {
            None => true,
            Some(b) => {
                pair.margin() < b.margin()
                    || (pair.margin() == b.margin()
                        && (pair.second, pair.first) < (b.second, b.first))
            }
        };
        if better {
            self.best = Some(pair);
        }
        Step::Continue
    }
}

/// One step of conservative advancement over the pairs: the largest step
/// of t (up to `horizon`) over which every pair keeps its required distance
/// plus `tol / 2`, or the first pair found within `tol` of it.
pub(crate) struct PairAdvance<'a> {
    pub(crate) speeds: &'a PairSpeeds,
    pub(crate) tol: f64,
    /// The step proven so far (starts at the horizon).
    pub(crate) step: f64,
    /// A pair within `tol` of self-collision, if one was found.
    pub(crate) blocked: Option<LinkPair>,
}

impl PairAdvance<'_> {
    /// How long a pair of gap `gap` and required distance `required`
    /// falling at `speed` is proven apart.
    fn free_for(&self, gap: f64, required: f64, speed: f64) -> f64 {
        let room = gap - required - 0.5 * self.tol;
        if speed > 0.0 {
            room / speed
        } else if room > 0.0 {
            f64::INFINITY
        } else {
            f64::NEG_INFINITY
        }
    }
}

impl PairVisitor for PairAdvance<'_> {
    fn descend(&mut self, gap2: f64, required: f64, first: usize, last: usize) -> bool {
        let speed = self.speeds.bound(first, last);
        // Box gaps are exact up to rounding, which the tol / 2 margin
        // covers.
        self.free_for(gap2.sqrt(), required, speed) < self.step
    }
    fn leaf(&mut self, pair: LinkPair) -> Step {
        let margin = pair.margin();
        // NaN-safe: a NaN margin stops the motion.
        if margin.is_nan() || margin <= self.tol {
            self.blocked = Some(pair);
            return Step::Stop;
        }
        let speed = self.speeds.bound(pair.first, pair.second);
        self.step = self
            .step
            .min(self.free_for(pair.distance, pair.required, speed));
        Step::Continue
    }
}
