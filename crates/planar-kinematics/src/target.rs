//! What the end of the arm must meet: a pose or a position. The one
//! vocabulary of the crates above: the IK solves a `Target`, a scene's goal
//! is a `Target` or a joint vector, the planner plans to either.

use planar_geometry::DVec2;

/// What the end of the arm must meet (world frame, internal units).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "snake_case")
)]
pub enum Target {
    /// Position and orientation: `phi` in radians, world frame.
    Pose {
        /// End point, world frame, length units.
        position: DVec2,
        /// End orientation c_n, radians (any representative).
        phi: f64,
    },
    /// Position only; the orientation is free.
    Position(DVec2),
}

impl Target {
    /// A pose target with the orientation in degrees, as files give it.
    pub fn pose_deg(x: f64, y: f64, phi_deg: f64) -> Target {
        Target::Pose {
            position: DVec2::new(x, y),
            phi: phi_deg.to_radians(),
        }
    }

    /// The target position.
    pub fn position(&self) -> DVec2 {
        match *self {
            Target::Pose { position, .. } | Target::Position(position) => position,
        }
    }

    /// The target orientation, radians, for a pose target.
    pub fn orientation(&self) -> Option<f64> {
        match *self {
            Target::Pose { phi, .. } => Some(phi),
            Target::Position(_) => None,
        }
    }

    /// Whether every number of the target is finite.
    pub fn is_finite(&self) -> bool {
        self.position().is_finite() && self.orientation().is_none_or(f64::is_finite)
    }
}
