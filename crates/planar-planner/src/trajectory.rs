//! Smooth, time-optimal trajectories along a certified path: corners
//! replaced by certified blends, then TOPP-RA along the result, then
//! samples whose straight motions are certified too.
//!
//! # The path
//!
//! Each interior vertex v of the piecewise-linear path gets a blend: the
//! quadratic Bezier curve from p0 = v - d u_in to p1 = v + d u_out with
//! control point v (u_in, u_out the unit directions of the segments, d up
//! to [`TrajectoryOptions::blend`] of the shorter one). It is tangent to
//! both segments, so the path is C1 and can be passed without stopping.
//! Each blend is certified by [`CollisionChecker::check_curve`]: along it
//! joint i moves at most 2 max(|v_i - p0_i|, |p1_i - v_i|) per unit of the
//! curve's parameter, and it stays within the joint limits because its
//! control points do (a Bezier curve lies in their convex hull). A blend
//! that cannot be certified is halved, up to [`MAX_HALVINGS`] times; then
//! the vertex stays a corner, where the arm stops. The straight parts lie
//! on the path's certified segments.
//!
//! # The time law: TOPP-RA
//!
//! Along the path q(s), a joint's velocity is q'(s) s_dot and its
//! acceleration q'(s) s_ddot + q''(s) s_dot^2. TOPP-RA (Pham and Pham,
//! 2018) grids s, takes x = s_dot^2 and u = s_ddot constant per interval
//! (so x_{k+1} = x_k + 2 ds u_k), computes backwards the set of x from
//! which the end can still be reached at rest (each an interval: the
//! projection of a convex polygon in (x, u), clipped half-plane by
//! half-plane), then forwards takes the largest u that stays in those
//! sets. On a line q'' = 0; on a blend q'' is constant and q' linear in s,
//! so within an interval every joint's acceleration is linear in s and its
//! speed largest at an end: the constraints are imposed at both ends of
//! every interval, with the speed bound taken from the larger |q'| of the
//! two, and the continuous trajectory keeps every limit everywhere, not
//! only at grid points. Limits are the robot file's or the documented
//! defaults ([`limits`]), scaled by [`Timing::safety`].
//!
//! # The samples
//!
//! The waypoints sample the trajectory at equal steps of at most
//! [`Timing::dt`] (per section between stops; at a stop the arm rests for
//! the longer neighbouring step, as the rest-to-rest law did), the first
//! at the path's start and the last at its end, exactly. Equal steps
//! make every finite difference a checker computes an average of the
//! continuous velocity or acceleration, hence within the limits; the first
//! and last intervals start and end at rest. Each straight motion between
//! two waypoints that does not lie on one straight part of the path is
//! certified by [`CollisionChecker::check_motion`]; where one fails, the
//! blends it crosses are halved and everything is done again.
//!
//! The step is never stretched: a motion that needs more than
//! [`max_waypoints`] waypoints (100,000, or 1,000,000 joint values, at
//! 10 ms: 1000 s) is [`PathError::TooLong`], and a moving joint whose
//! limits are too small for steps of [`Timing::dt`] to show above the
//! rounding of its values is [`PathError::LimitTooFine`]
//! ([`check_resolution`]).
//!
//! # Scale
//!
//! Nothing depends on an absolute size: a path 1e-300 radians long is
//! timed as one a radian long (its distances computed without squares that
//! underflow), and TOPP-RA's clipping box follows the acceleration limits
//! where they bound s_dot^2 far below the speed bound (`BOX_SLACK`).
//! Every profile is checked against the limits at its grid points
//! (`keeps_limits`) and the waypoints as a checker computes them
//! ([`check_waypoints`]); where either fails (not expected), every vertex
//! becomes a corner and every straight section is timed by the exact
//! closed form (accelerate, coast, decelerate), or else the path is
//! [`PathError::Untimed`], never a trajectory that breaks a limit.
//!
//! # Jerk
//!
//! Where the robot file gives `max_jerk`, the finite-difference jerk of the
//! waypoints is held to it by slowing the whole motion down uniformly
//! (acceleration, and with it the jerk of the steps, falls with the square
//! of the slow-down). That meets the limit, but it is not jerk-optimal:
//! TOPP-RA is time-optimal under velocity and acceleration limits only.
//! The jerk is that of four waypoints at equal steps (to 1e-9 relative); a
//! motion of fewer than three steps has none.

#[cfg(doc)]
use crate::timing::{PathError, Timing, check_resolution, check_waypoints, limits, max_waypoints};
#[cfg(doc)]
use planar_collision::CollisionChecker;

mod build;
mod jerk;
mod motion;
mod path;
mod samples;
#[cfg(feature = "serde")]
mod serde_repr;
mod topp;

pub use build::{MAX_HALVINGS, TrajectoryOptions, smooth_trajectory};
pub use motion::{PathPiece, Trajectory, TrajectoryState};
pub use samples::Samples;
