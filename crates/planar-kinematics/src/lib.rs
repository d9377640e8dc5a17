//! Planar serial manipulators: the robot model, robot files, forward
//! kinematics (the paper's Eqs. (1)–(2)), the Jacobian, joint limits and
//! seeded sampling.
//!
//! This crate knows nothing of obstacles or of inverse kinematics; it is the
//! model every other `planar` crate builds on. Angles are radians inside;
//! robot files and the command line use degrees, converted at the edges
//! ([`Robot::q_from_file_units`], [`Robot::q_to_file_units`]).
//!
//! # Example
//! ```
//! use planar_kinematics::Robot;
//!
//! let robot = Robot::from_toml_str(r#"
//!     name = "2r"
//!     [[joints]]
//!     type = "revolute"
//!     link = 1.0
//!     limits_deg = [-90.0, 90.0]
//!     [[joints]]
//!     type = "revolute"
//!     link = 1.0
//!     limits_deg = [-90.0, 90.0]
//! "#)?;
//! let q = robot.q_from_file_units(&[90.0, -90.0])?;
//! let end = robot.fk(&q);
//! assert!((end.translation.x - 1.0).abs() < 1e-12);
//! assert!((end.translation.y - 1.0).abs() < 1e-12);
//! assert!(end.angle.abs() < 1e-12);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![cfg_attr(not(test), warn(unused_crate_dependencies))]
// A library never prints: results and errors go to the caller (its unit
// tests may, and see the dev-dependencies).
#![cfg_attr(not(test), warn(clippy::print_stdout, clippy::print_stderr))]

mod error;
mod joint;
mod load;
mod robot;
#[cfg(feature = "serde")]
mod serde_repr;
mod target;
pub mod toml_util;

pub use error::{JointError, LoadError, RobotError};
pub use target::Target;

/// The largest length a robot may have, in its own length unit: every
/// `link`, every prismatic upper limit, the maximum reach (their sum) and
/// each base coordinate must be at most this (in absolute value). Far
/// beyond any real robot, it keeps every square and sum of squares that
/// kinematics and geometry compute finite (1e200 at most).
pub const MAX_LENGTH: f64 = 1e100;

/// The largest robot file read, in bytes (1 MiB, some ten thousand
/// joints): a larger file, or one that never ends (`/dev/zero`), is refused
/// after reading this much.
pub const ROBOT_FILE_LIMIT: u64 = 1 << 20;
pub use joint::{Joint, JointKind};
pub use robot::{Jacobian, LimitViolation, QLengthError, Robot, random_robot, seeded_rng};

/// The case count of a property test over random robots (see
/// [`random_robot`]): `default`, cheap enough for `cargo test`, or the
/// `PROPTEST_CASES` environment variable where it is set to a count, for a
/// deep run (`.ci/run` sets it). Every crate's property tests read it
/// through here, so one variable deepens them all.
pub fn proptest_cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// The paper's 5-DOF robot (Table 1), as embedded in the binary: links 50,
/// 40, 30, 10, 5 cm; limits ±70, ±90, ±60, ±100, ±90 degrees. The crate
/// keeps its own copy (`data/paper-5dof.toml`, so that it packages on its
/// own sources); a test keeps it equal to `configs/robots/paper-5dof.toml`.
pub const PAPER_5DOF_TOML: &str = include_str!("../data/paper-5dof.toml");

/// The paper's 5-DOF robot of Table 1.
pub fn paper_robot() -> Robot {
    match Robot::from_toml_str(PAPER_5DOF_TOML) {
        Ok(robot) => robot,
        Err(e) => unreachable!("the embedded paper robot is valid: {e}"),
    }
}

/// The README's example, compiled and run as a doc test.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
