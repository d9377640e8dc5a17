//! The polar workspace of the paper's Section 3: for a ray from the base at
//! polar angle alpha, the radii r >= 0 whose point the end can reach, as a
//! union of disjoint closed intervals, each endpoint with a witness joint
//! vector.
//!
//! Three methods ([`WorkspaceMethod`]):
//! - [`WorkspaceMethod::Exact`] (default): the radii where
//!   the ray meets the curves that can bound the workspace (arcs and
//!   segments traced by joints at their limits and aligned, singular,
//!   configurations, see [`BoundaryCurves`]) are every possible interval
//!   endpoint, each with its configuration as witness; one membership test
//!   per gap between them decides the ray. No reachable piece is missed,
//!   however thin. The constant-orientation workspace is reduced to the
//!   sub-chains' curves (joints 2..n revolute).
//! - [`WorkspaceMethod::Sampled`] (the fallback for degenerate chains): a coarse search in [0, R_max] with the
//!   IK as membership test, completed with the radii where seeded Monte Carlo
//!   samples cross the ray, then bisection.
//! - [`WorkspaceMethod::Paper`]: the paper's method alone, its maximum (Eq. (6),
//!   Fig. 5, [`paper_max`]) and minimum (Figs. 6-7, [`paper_min`]) bounding
//!   the coarse search, then bisection.
//!
//! `docs/workspace.md` maps the paper to the code and gives the argument.
//!
//! # Example
//! ```
//! use planar_kinematics::paper_robot;
//! use planar_workspace::{WorkspaceOptions, Workspace};
//!
//! let robot = paper_robot();
//! let ws = Workspace::new(&robot, None, WorkspaceOptions::default());
//! let intervals = ws.ray(0.0);
//! // Along the x axis the stretched arm reaches 135 cm.
//! let last = intervals.last().expect("the ray meets the workspace");
//! assert!((last.r[1] - 135.0).abs() < 1e-6);
//! ```

#![cfg_attr(not(test), warn(unused_crate_dependencies))]
// A library never prints: results and errors go to the caller (its unit
// tests may, and see the dev-dependencies).
#![cfg_attr(not(test), warn(clippy::print_stdout, clippy::print_stderr))]

mod map;
mod options;
mod paper;
mod polar;
mod samples;

pub use map::{Interval, PolarMap, area};
pub use options::{
    MAX_COARSE, MAX_SAMPLES, WorkspaceMethod, WorkspaceOptions, WorkspaceOptionsError,
};
pub use paper::{paper_max, paper_min};
/// The boundary curves live in the IK crate, which decides targets with
/// them; re-exported here, where the polar workspace is built on them.
pub use planar_ik_projection::boundary::{self, BoundaryCurves, Candidate};
pub use planar_ik_projection::oriented;
pub use polar::Workspace;
pub use samples::monte_carlo_radii;

/// The README's example, compiled and run as a doc test.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
