//! The polar workspace of the paper's Section 3: for a ray from the base at
//! polar angle alpha, the radii r >= 0 whose point the end can reach, as a
//! union of disjoint closed intervals, each endpoint with a witness joint
//! vector.
//!
//! The method, as the paper gives it: a coarse search at equal intervals in
//! [0, R_max] (R_max = the sum of the largest link lengths, which bounds
//! Eq. (6) from above) with the inverse kinematics as the membership test,
//! then a fine search by bisection at every change of membership. Beyond
//! the paper, the coarse radii are completed with the radii at which seeded
//! Monte Carlo samples of the arm cross the ray, so that thin pieces of a
//! multi-connected region (Fig. 4) that the coarse step jumps over are still
//! found when the arm reaches them with positive probability, and each
//! bisection step is seeded with the previous witness (continuation).
//! Both the reachable workspace (any orientation) and the
//! constant-orientation workspace are supported. See `docs/workspace.md`
//! for what is and is not yet proven.
//!
//! # Example
//! ```
//! use planar_kinematics::paper_robot;
//! use planar_workspace::{Options, Workspace};
//!
//! let robot = paper_robot();
//! let ws = Workspace::new(&robot, None, Options::default());
//! let intervals = ws.ray(0.0);
//! // Along the x axis the stretched arm reaches 135 cm.
//! let last = intervals.last().expect("the ray meets the workspace");
//! assert!((last.r[1] - 135.0).abs() < 1e-6);
//! ```

mod boundary;
mod paper;
mod polar;

pub use boundary::{BoundaryCurves, Candidate};
pub use paper::{paper_max, paper_min};
pub use polar::{Interval, Method, Options, Workspace, area, monte_carlo_radii};
