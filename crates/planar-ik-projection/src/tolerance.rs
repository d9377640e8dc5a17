//! How closely an answer must meet its target ([`Tolerance`]) and the
//! finest tolerance a robot's arithmetic supports ([`RESOLUTION`]): a leaf
//! that the solver, the damped least squares, CCD and the proofs share.

use planar_kinematics::Robot;

/// How closely an answer must meet its target, and how much room a proof
/// of unreachability leaves: a target is `unreachable` only when no joint
/// vector within limits comes within this tolerance of it.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Tolerance {
    /// Largest position error, length units.
    pub position: f64,
    /// Largest orientation error, radians (pose targets).
    pub orientation: f64,
}

impl Tolerance {
    /// The output tolerance of `docs/formats.md` (`planar ik`): 1e-6
    /// length units and 1e-6 degrees.
    pub const OUTPUT: Tolerance = Tolerance {
        position: 1e-6,
        orientation: 1e-6 * std::f64::consts::PI / 180.0,
    };

    /// Whether errors (as [`Solver::errors`](crate::Solver::errors) gives them) are within this
    /// tolerance.
    pub fn admits(&self, errors: Tolerance) -> bool {
        errors.position <= self.position && errors.orientation <= self.orientation
    }

    /// The finest position tolerance `robot`'s arithmetic supports, length
    /// units: [`RESOLUTION`] (1e-13) times the robot's scale, its maximum
    /// reach plus the distance of its base from the origin (the largest
    /// coordinate an end point can have). Forward kinematics in f64 rounds
    /// by about n x 2.2e-16 of that scale; below 1e-13 of it an answer
    /// cannot be told from its neighbours, and a checker's own forward
    /// kinematics would disagree with ours. Below 1e-6 for every robot
    /// whose scale is under 1e7.
    pub fn resolution(robot: &Robot) -> f64 {
        RESOLUTION * (robot.max_reach() + robot.base().translation.length())
    }

    /// This tolerance with its position widened to at least
    /// [`Tolerance::resolution`] of `robot` (unchanged for every robot
    /// whose scale is under 1e7 when the position tolerance is the
    /// output's 1e-6). The solver holds every answer and proof to this
    /// ([`Solver::with_options`](crate::Solver::with_options)).
    pub fn attainable_for(self, robot: &Robot) -> Tolerance {
        let floor = Tolerance::resolution(robot);
        Tolerance {
            // `max` also replaces a NaN.
            position: self.position.max(floor),
            orientation: self.orientation,
        }
    }

    /// The output tolerance of `docs/formats.md` for `robot`: 1e-6 length
    /// units or [`Tolerance::resolution`], whichever is larger, and 1e-6
    /// degrees. What every `ok` of `planar ik` meets.
    pub fn output_for(robot: &Robot) -> Tolerance {
        Tolerance::OUTPUT.attainable_for(robot)
    }

    /// This tolerance, capped at `fraction` of `robot`'s reach (position)
    /// and `fraction` radians (orientation): for robots so small that a
    /// tolerance in length units would be a sizeable part of them.
    pub fn relative_to(self, robot: &Robot, fraction: f64) -> Tolerance {
        Tolerance {
            position: self
                .position
                .min(fraction * robot.max_reach())
                .max(f64::MIN_POSITIVE),
            orientation: self.orientation.min(fraction).max(f64::MIN_POSITIVE),
        }
    }
}

/// The relative resolution of [`Tolerance::resolution`]: 1e-13 of a
/// robot's scale (some 450 units in the last place of f64), room for the
/// rounding of forward kinematics over chains of a hundred joints and for
/// a checker's own.
pub const RESOLUTION: f64 = 1e-13;

/// The position tolerance answers are polished to: 1e-9 of the reach, but
/// never looser than 1e-7 absolute (well inside the output tolerance for
/// robots of any size), nor tighter than a tenth of
/// [`Tolerance::resolution`](Tolerance::resolution) (what f64 can
/// resolve on a huge arm).
pub(crate) fn tight_position_tolerance(robot: &Robot) -> f64 {
    (1e-9 * robot.max_reach())
        .clamp(f64::MIN_POSITIVE, 1e-7)
        .max(0.1 * Tolerance::resolution(robot))
}
