//! The measures of a configuration beyond free or not: its clearance (the
//! nearest link-obstacle pair, the nearest link pair, the first
//! violation), every link pair in self-collision, every link-obstacle
//! pair in violation, and the full distance table (a reference for tests);
//! the checked (`try_`) twins of the checks.

use planar_geometry::Segment;
use planar_kinematics::QLengthError;

use crate::chain::{AllCollisions, LinkPair, NearestPair};
use crate::checker::{CollisionChecker, Links};
use crate::distance::polygon_distance;
use crate::report::{Clearance, Proximity, Violation};

impl CollisionChecker {
    /// With self-collision on, every pair of non-adjacent links in
    /// self-collision at `q`, in the order found; empty with self-collision
    /// off, or for a non-finite configuration.
    ///
    /// # Panics
    /// If `q.len() != self.robot().dof()`.
    pub fn self_interference(&self, q: &[f64]) -> Vec<LinkPair> {
        let Some(chain) = self.chain() else {
            return Vec::new();
        };
        let segments = self.links(q);
        if !segments.iter().all(Segment::is_finite) {
            return Vec::new();
        }
        let mut visitor = AllCollisions { pairs: Vec::new() };
        self.walk_pairs(chain, &segments, &mut Vec::new(), &mut visitor);
        visitor.pairs.sort_by_key(|p| (p.second, p.first));
        visitor.pairs
    }

    /// With self-collision on, the pair of non-adjacent links of the
    /// smallest margin (distance - required) at `q`, ties to the lower
    /// `second`, then `first` link; `None` with self-collision off, fewer
    /// than three links, or a non-finite configuration.
    ///
    /// # Panics
    /// If `q.len() != self.robot().dof()`.
    pub fn nearest_pair(&self, q: &[f64]) -> Option<LinkPair> {
        let chain = self.chain()?;
        let segments = self.links(q);
        if !segments.iter().all(Segment::is_finite) {
            return None;
        }
        let mut visitor = NearestPair { best: None };
        self.walk_pairs(chain, &segments, &mut Vec::new(), &mut visitor);
        visitor.best
    }

    /// [`CollisionChecker::check`] for a joint vector from outside: its
    /// length checked first. `Ok(None)` where `q` is free, `Ok(Some(v))`
    /// with its first [`Violation`] where it is not.
    ///
    /// # Errors
    /// [`QLengthError`] when `q` does not have one value per joint.
    pub fn try_check(&self, q: &[f64]) -> Result<Option<Violation>, QLengthError> {
        self.robot().check_q(q)?;
        Ok(self.check(q).err())
    }

    /// [`CollisionChecker::is_free`] for a joint vector from outside: its
    /// length checked first.
    ///
    /// # Errors
    /// [`QLengthError`] when `q` does not have one value per joint.
    pub fn try_is_free(&self, q: &[f64]) -> Result<bool, QLengthError> {
        self.robot().check_q(q)?;
        Ok(self.is_free(q))
    }

    /// [`CollisionChecker::clearance`] for a joint vector from outside: its
    /// length checked first.
    ///
    /// # Errors
    /// [`QLengthError`] when `q` does not have one value per joint.
    pub fn try_clearance(&self, q: &[f64]) -> Result<Clearance, QLengthError> {
        self.robot().check_q(q)?;
        Ok(self.clearance(q))
    }

    /// The link-obstacle pair of the smallest margin, the nearest link
    /// pair (self-collision on) and the first violation of `q`.
    ///
    /// # Panics
    /// If `q.len() != self.robot().dof()`
    /// ([`CollisionChecker::try_clearance`] returns an error instead).
    pub fn clearance(&self, q: &[f64]) -> Clearance {
        let first_violation = self.check(q).err();
        let mut nearest: Option<Proximity> = None;
        let mut half_width = 0.0;
        let mut clean = self.base_clear();
        for (link, s) in Links::new(self.robot(), q).enumerate() {
            if !s.is_finite() {
                nearest = None;
                half_width = 0.0;
                break;
            }
            if let Some((obstacle, distance)) = self.nearest(&s, f64::INFINITY, clean) {
                // Ordered by distance less half the width (k is common to
                // all links; without widths this is the distance itself).
                let half = |l: usize| 0.5 * self.robot().joints()[l].width();
                if nearest.is_none_or(|n| distance - half(link) < n.distance - half(n.link)) {
                    nearest = Some(Proximity {
                        link,
                        obstacle,
                        distance,
                    });
                    half_width = 0.5 * self.robot().joints()[link].width();
                }
                clean &= distance > self.touch_tolerance();
            }
        }
        Clearance {
            nearest,
            safety_distance: self.safety_distance(),
            nearest_half_width: half_width,
            nearest_pair: self.nearest_pair(q),
            first_violation,
        }
    }

    /// Every link-obstacle pair in violation at `q` (each link against its
    /// k + w / 2), ordered by link (base first) then obstacle, with their
    /// distances; links in self-collision are listed by
    /// [`CollisionChecker::self_interference`]. Links after a non-finite one
    /// are not listed.
    ///
    /// # Panics
    /// If `q.len() != self.robot().dof()`.
    pub fn interference(&self, q: &[f64]) -> Vec<Proximity> {
        let mut out = Vec::new();
        for (link, s) in Links::new(self.robot(), q).enumerate() {
            if !s.is_finite() {
                break;
            }
            let mut hits: Vec<usize> = Vec::new();
            // Containment is always tested here: earlier links may violate.
            self.link_violations(&s, self.link_k()[link], false, |o| hits.push(o));
            hits.sort_unstable();
            hits.dedup();
            out.extend(hits.into_iter().map(|obstacle| Proximity {
                link,
                obstacle,
                distance: polygon_distance(&s, &self.obstacles()[obstacle]),
            }));
        }
        out
    }

    /// The distance from every link to every obstacle at `q`, by brute force
    /// (`[link][obstacle]`), with the geometry crate's own
    /// [`Polygon::distance_to_segment`](planar_geometry::Polygon::distance_to_segment): an independent reference for tests
    /// and diagnostics.
    ///
    /// # Panics
    /// If `q.len() != self.robot().dof()`.
    pub fn distance_table(&self, q: &[f64]) -> Vec<Vec<f64>> {
        Links::new(self.robot(), q)
            .map(|s| {
                self.obstacles()
                    .iter()
                    .map(|p| p.distance_to_segment(&s))
                    .collect()
            })
            .collect()
    }
}
