//! What a configuration check reports: the nearest or violating
//! link-obstacle pair ([`Proximity`]), why a configuration is not free
//! ([`Violation`]), and a configuration's [`Clearance`].

use crate::chain::LinkPair;

/// A link and an obstacle at a distance: the nearest pair, or a pair in
/// violation of the safety distance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Proximity {
    /// 0-based link index, base to tip (link `link` joins joint centre
    /// `link` to joint centre `link + 1`; messages number it from 1).
    pub link: usize,
    /// 0-based obstacle index, in the order given.
    pub obstacle: usize,
    /// Distance from the link to the obstacle (length units); 0 when the
    /// link touches, crosses or lies inside it.
    pub distance: f64,
}

/// Why a configuration is not free.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Violation {
    /// A link comes closer than the safety distance plus half its width to
    /// an obstacle (with both 0: enters its interior).
    Obstacle(Proximity),
    /// Two non-adjacent links are not apart by more than their required
    /// distance (self-collision on).
    SelfCollision(LinkPair),
    /// The joint vector has a NaN or infinite value, so link `link` (0-based)
    /// has no position.
    NonFinite {
        /// 0-based index of the first link without a finite position.
        link: usize,
    },
}

impl std::fmt::Display for Violation {
    /// Numbers links and obstacles from 1, as messages do.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Violation::Obstacle(p) => write!(
                f,
                "link {} is within the safety zone of obstacle {} (distance {})",
                p.link + 1,
                p.obstacle + 1,
                crate::error::num(p.distance)
            ),
            Violation::SelfCollision(p) => write!(
                f,
                "links {} and {} are in self-collision (distance {}, they must be more than {} apart)",
                p.first + 1,
                p.second + 1,
                crate::error::num(p.distance),
                crate::error::num(p.required)
            ),
            Violation::NonFinite { link } => {
                write!(f, "link {} has no finite position", link + 1)
            }
        }
    }
}

impl std::error::Error for Violation {}

/// How close a configuration comes to the obstacles and, with
/// self-collision, links to each other; see [`CollisionChecker::clearance`](crate::CollisionChecker::clearance).
#[derive(Debug, Clone, PartialEq)]
pub struct Clearance {
    /// The link and obstacle of the smallest margin, distance - k - w_l / 2
    /// (without widths: the nearest; ties go to the link nearer the base,
    /// then the lower obstacle index); `None` without obstacles or for a
    /// non-finite configuration.
    pub nearest: Option<Proximity>,
    /// The safety distance k it is measured against.
    pub safety_distance: f64,
    /// Half the width of the `nearest` link (0 without it): that link must
    /// keep k plus this from obstacles.
    pub nearest_half_width: f64,
    /// With self-collision: the pair of non-adjacent links of the smallest
    /// margin, distance - required ([`LinkPair`]; ties to the lower
    /// `second`, then `first`); `None` with self-collision off, fewer than
    /// three links, or a non-finite configuration.
    pub nearest_pair: Option<LinkPair>,
    /// The first violation from the base, if the configuration is not free
    /// (an obstacle's before a self-collision).
    pub first_violation: Option<Violation>,
}

impl Clearance {
    /// The smallest link-to-obstacle distance: infinite without obstacles,
    /// NaN for a non-finite configuration.
    #[must_use]
    pub fn distance(&self) -> f64 {
        match (self.nearest, self.first_violation) {
            (Some(p), _) => p.distance,
            (None, Some(Violation::NonFinite { .. })) => f64::NAN,
            (None, _) => f64::INFINITY,
        }
    }

    /// The clearance proper, `distance() - k - w / 2` (w the nearest link's
    /// width): negative inside a safety zone.
    #[must_use]
    pub fn margin(&self) -> f64 {
        self.distance() - self.safety_distance - self.nearest_half_width
    }

    /// The nearest pair's margin, distance - required (in self-collision
    /// when <= 0); infinite without a pair.
    #[must_use]
    pub fn self_margin(&self) -> f64 {
        self.nearest_pair.map_or(f64::INFINITY, |p| p.margin())
    }

    /// Whether the configuration is free.
    #[must_use]
    pub fn is_free(&self) -> bool {
        self.first_violation.is_none()
    }
}
