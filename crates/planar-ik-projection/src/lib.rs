//! Inverse kinematics of planar serial manipulators by vector projection:
//! the method of the paper's Section 2, made complete and exact.
//!
//! A [`Solver`] is built once per robot and solves pose targets
//! (x, y, phi) or position targets (x, y) for any number of revolute and
//! prismatic joints within their limits. In pose mode the last revolute
//! joint meets the orientation and the joints before it the position; the
//! free joints are set from the base by the projection constraint of
//! Eqs. (3)–(4) and the last two in closed form (see [`solver`] for the map
//! from the paper to the code, and `docs/ik-projection.md`).
//!
//! Every [`Outcome::Solved`] answer is within limits and verified by forward
//! kinematics to about 1e-9; [`Outcome::Unreachable`] comes with a proof;
//! [`Outcome::Failed`] means undecided.
//!
//! The numeric baselines it is compared with live in [`dls`] (damped least
//! squares with limits and random restarts) and [`ccd`] (cyclic coordinate
//! descent with limits).
//!
//! # Example
//! ```
//! use planar_geometry::DVec2;
//! use planar_ik_projection::{Outcome, Solver, Target};
//! use planar_kinematics::paper_robot;
//!
//! let robot = paper_robot();
//! let solver = Solver::new(&robot);
//! // The paper's target, Eq. (5).
//! let target = Target::Pose {
//!     position: DVec2::new(81.2017, 88.6496),
//!     phi: (-30.0f64).to_radians(),
//! };
//! let Outcome::Solved(solution) = solver.solve(&target) else {
//!     panic!("Eq. (5) is reachable");
//! };
//! assert!(robot.within_limits(&solution.q, 0.0));
//! let end = robot.fk(&solution.q);
//! assert!(end.translation.distance(DVec2::new(81.2017, 88.6496)) < 1e-9);
//! ```

#![cfg_attr(not(test), warn(unused_crate_dependencies))]
// A library never prints: results and errors go to the caller (its unit
// tests may, and see the dev-dependencies).
#![cfg_attr(not(test), warn(clippy::print_stdout, clippy::print_stderr))]

mod angles;
pub mod boundary;
pub mod ccd;
pub mod dls;
pub mod oriented;
mod outcome;
mod proof;
mod reach;
pub mod solver;
mod tail;
mod tolerance;

pub use dls::{DlsOptions, dls_solve, try_dls_solve};
pub use outcome::{IkStage, NotSolved, Outcome, SeedError, Solution, Target, Unreachable};
pub use solver::{IkMethod, IkOptions, SeedPolicy, Solver};
pub use tolerance::{RESOLUTION, Tolerance};

/// The README's example, compiled and run as a doc test.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
