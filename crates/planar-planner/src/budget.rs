//! What bounds a plan: counts of work decide *what* is computed, the wall
//! clock only cancels.
//!
//! Every stage of the planner stops by a count set in
//! [`PlannerOptions`](crate::PlannerOptions) (IK solves of the paper's
//! method, RRT nodes, A* expansions, shortcut attempts, goal-sampling
//! attempts), so the same scene, seed and options give the same plan on
//! any machine and under any load. The deadline ([`Budget`]) is looked at
//! by every long loop, and a loop that finds it passed gives up; the
//! budget remembers that it was seen passed, and the planner then answers
//! [`PlanError::Timeout`](crate::PlanError::Timeout) whatever the stages
//! returned: a cancelled plan is never a different plan.

use std::cell::Cell;
use std::time::{Duration, Instant};

/// The wall-clock deadline of one plan, as a cancellation: once
/// [`Budget::expired`] has returned `true`, [`Budget::cancelled`] stays
/// `true` and the plan's answer is a timeout.
#[derive(Debug)]
pub(crate) struct Budget {
    deadline: Instant,
    cancelled: Cell<bool>,
}

impl Budget {
    /// A deadline `timeout` from now (a day from now if that overflows).
    pub(crate) fn new(timeout: Duration) -> Budget {
        let now = Instant::now();
        Budget {
            deadline: now
                .checked_add(timeout)
                .unwrap_or(now + Duration::from_secs(86_400)),
            cancelled: Cell::new(false),
        }
    }

    /// Whether the deadline has passed; the first `true` cancels the plan
    /// (sticky), so a caller may give up at once.
    pub(crate) fn expired(&self) -> bool {
        if self.cancelled.get() {
            return true;
        }
        let passed = Instant::now() >= self.deadline;
        if passed {
            self.cancelled.set(true);
        }
        passed
    }

    /// Whether some loop saw the deadline passed: whatever it returned then
    /// may differ from what it would have computed with more time.
    pub(crate) fn cancelled(&self) -> bool {
        self.cancelled.get()
    }
}

/// A count of work units left (IK solves of the paper's method): a stage
/// that stops by it stops at the same point on every machine.
#[derive(Debug)]
pub(crate) struct Work {
    left: Cell<usize>,
}

impl Work {
    /// `units` units of work.
    pub(crate) fn new(units: usize) -> Work {
        Work {
            left: Cell::new(units),
        }
    }

    /// No bound (the stage is bounded by its own structure).
    pub(crate) fn unlimited() -> Work {
        Work::new(usize::MAX)
    }

    /// Takes one unit; `false` (and nothing taken) when none is left.
    pub(crate) fn spend(&self) -> bool {
        match self.left.get() {
            0 => false,
            n => {
                self.left.set(n - 1);
                true
            }
        }
    }

    /// Whether every unit has been spent.
    pub(crate) fn exhausted(&self) -> bool {
        self.left.get() == 0
    }

    /// Units left.
    #[cfg_attr(not(test), allow(dead_code))]
    pub(crate) fn left(&self) -> usize {
        self.left.get()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_passed_deadline_stays_cancelled() {
        let budget = Budget::new(Duration::ZERO);
        assert!(!budget.cancelled());
        assert!(budget.expired());
        assert!(budget.cancelled());
        let long = Budget::new(Duration::from_secs(3600));
        assert!(!long.expired());
        assert!(!long.cancelled());
    }

    #[test]
    fn work_is_spent_one_unit_at_a_time() {
        let work = Work::new(2);
        assert!(work.spend() && !work.exhausted());
        assert!(work.spend() && work.exhausted());
        assert!(!work.spend());
        assert_eq!(work.left(), 0);
    }
}
