//! What the polar workspace gives: the reachable [`Interval`](crate::Interval)s of a ray
//! with their witnesses, the [`PolarMap`](crate::PolarMap) of n rays, and its [`area`](crate::area).

/// One reachable interval [r_min, r_max] on a ray, with a witness joint
/// vector (internal units) for each endpoint: FK of `witness[0]` is the
/// point at radius `r[0]` (within the IK's tolerance), and so on.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Interval {
    /// [r_min, r_max], length units, r_min <= r_max.
    pub r: [f64; 2],
    /// Joint vectors reaching the endpoints.
    pub witness: [Vec<f64>; 2],
}

/// The workspace on equally spaced rays over the full turn
/// ([`Workspace::rays`](crate::Workspace::rays)).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PolarMap {
    /// The rays' polar angles, radians, world frame, from the base:
    /// 2 pi k / n for k = 0..n.
    pub alpha: Vec<f64>,
    /// The reachable intervals of each ray, in the order of `alpha`.
    pub intervals: Vec<Vec<Interval>>,
}

impl PolarMap {
    /// The area of the workspace, length units squared, by [`area`](crate::area)
    /// (each ray stands for its wedge of 2 pi / n).
    pub fn area(&self) -> f64 {
        area(&self.intervals)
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
