//! Pure planar geometry for the `planar` workspace: angles, rigid transforms,
//! segments, circles and simple polygons, all in `f64`.
//!
//! This crate knows nothing about robots. Conventions used throughout:
//!
//! * angles are in **radians**, counter-clockwise from the positive x axis
//!   (see [`angle`] for wrapping and degree conversion);
//! * points and vectors are [`DVec2`] (re-exported from the one `glam` in
//!   the workspace), in any consistent length unit;
//! * closed shapes include their boundary, and touching counts as
//!   intersecting;
//! * no function panics, whatever its input: NaN coordinates give NaN
//!   distances or "no intersection".
//!
//! [`parry`] (`parry2d-f64`) is re-exported for dependants that need its
//! collision queries; [`Segment::to_parry`], [`Transform2::to_pose`] and the
//! `aabb` methods convert to its types.
//!
//! # Example
//!
//! ```
//! use core::f64::consts::FRAC_PI_2;
//! use planar_geometry::{DVec2, Polygon, Segment, Transform2};
//!
//! // Two links of length 1, the second bent by 90 degrees: Eq. (1) and (2).
//! let tip = Transform2::unit(0.0, 1.0) * Transform2::unit(FRAC_PI_2, 1.0);
//! assert!(tip.translation.distance(DVec2::new(1.0, 1.0)) < 1e-12);
//!
//! // The second link as a segment, against a square obstacle.
//! let link = Segment::new(DVec2::new(1.0, 0.0), tip.translation);
//! let obstacle = Polygon::new(vec![
//!     DVec2::new(2.0, 0.0),
//!     DVec2::new(3.0, 0.0),
//!     DVec2::new(3.0, 1.0),
//!     DVec2::new(2.0, 1.0),
//! ])?;
//! assert_eq!(obstacle.distance_to_segment(&link), 1.0);
//! assert!(!obstacle.intersects_segment(&link));
//! # Ok::<(), planar_geometry::PolygonError>(())
//! ```

#![cfg_attr(not(test), warn(unused_crate_dependencies))]
// A library never prints: results and errors go to the caller (its unit
// tests may, and see the dev-dependencies).
#![cfg_attr(not(test), warn(clippy::print_stdout, clippy::print_stderr))]

pub mod angle;
pub mod circle;
pub mod polygon;
pub mod segment;
pub mod transform;

pub use glam::DVec2;
pub use parry2d_f64 as parry;

pub use angle::{angle_diff, angle_in_range, angle_of, deg, fit_angle, rad, wrap_angle};
pub use circle::{Circle, CircleIntersection};
pub use polygon::{Polygon, PolygonError};
pub use segment::{Segment, SegmentIntersection};
pub use transform::Transform2;

/// The README's example, compiled and run as a doc test.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
