//! Obstacles for planar serial manipulators: scenes, safety zones, arm
//! interference and certified motion checks (Section 4.2 1) of the paper,
//! made exact).
//!
//! * [`Scene`]: a robot file, obstacle polygons, the safety distance k, a
//!   start and a goal, loaded from the scene file of `docs/formats.md` with
//!   typed errors ([`SceneError`]) that name the key, obstacle, vertex, edge,
//!   joint or link at fault; [`check_scene`] loads one and measures its
//!   start.
//! * [`CollisionChecker`]: whether a configuration is free (every link keeps
//!   at least k plus half its width from every obstacle), judged link by
//!   link from the base with an early exit and a bounding-volume broad
//!   phase; with self-collision, no two non-adjacent links too close
//!   ([`chain`]: a hierarchy over the chain, not every pair); the nearest
//!   link-obstacle pair and link pair ([`Clearance`]) and the full
//!   interference lists.
//! * [`CollisionChecker::check_motion`]: whether the straight joint-space
//!   motion between two configurations is free, **proven** by conservative
//!   advancement, or the parameter where it first comes within tolerance of
//!   a safety zone ([`motion`]).
//! * [`SafetyZone`]: the paper's zone 2, obstacle 1 expanded by k, as a
//!   rounded outline with exact arcs, for drawing and for planners.
//!
//! This crate depends on `planar-geometry` and `planar-kinematics` only. It
//! knows nothing of inverse kinematics or planning. Internal units are
//! radians and the robot file's length unit; only the scene loader reads
//! degrees.
//!
//! # Example
//! ```
//! use planar_collision::{Goal, MotionCheck, Scene};
//! use planar_geometry::{DVec2, Polygon};
//!
//! // The paper's robot, a square block above its stretched arm, k = 2.
//! let block = Polygon::new(vec![
//!     DVec2::new(60.0, 20.0),
//!     DVec2::new(80.0, 20.0),
//!     DVec2::new(80.0, 40.0),
//!     DVec2::new(60.0, 40.0),
//! ])?;
//! let scene = Scene::new(
//!     planar_kinematics::paper_robot(),
//!     vec![block],
//!     2.0,
//!     vec![0.0; 5],
//!     Goal::Q(vec![60f64.to_radians(), 0.0, 0.0, 0.0, 0.0]),
//! )?;
//! let checker = scene.checker();
//! // The start is 20 below the block: clearance 18 beyond k = 2.
//! assert_eq!(scene.start_clearance().margin(), 18.0);
//! // Swinging the straight arm up to 60 degrees sweeps through the block.
//! let goal = [60f64.to_radians(), 0.0, 0.0, 0.0, 0.0];
//! match checker.check_motion(scene.start(), &goal) {
//!     MotionCheck::Blocked { t, .. } => assert!(t > 0.1 && t < 0.5),
//!     MotionCheck::Free { .. } => unreachable!("the block is in the way"),
//! }
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![cfg_attr(not(test), warn(unused_crate_dependencies))]
// A library never prints: results and errors go to the caller (its unit
// tests may, and see the dev-dependencies).
#![cfg_attr(not(test), warn(clippy::print_stdout, clippy::print_stderr))]

pub mod chain;
mod checker;
mod distance;
mod error;
mod load;
mod measure;
pub mod motion;
mod report;
mod scene;
#[cfg(feature = "serde")]
mod serde_repr;
pub mod zone;

pub use chain::{LinkPair, take_box_tests, take_pair_evaluations};
pub use checker::{BroadPhase, CollisionChecker};
pub use error::{ObstacleError, SceneError, SceneLoadError};

/// The largest scene file read, in bytes (8 MiB: room for an obstacle of
/// 100,000 vertices written at full precision): a larger file, or one that
/// never ends (`/dev/zero`), is refused after reading this much. Its robot
/// file has the limit of robot files,
/// [`ROBOT_FILE_LIMIT`](planar_kinematics::ROBOT_FILE_LIMIT).
pub const SCENE_FILE_LIMIT: u64 = 8 << 20;
pub use load::check_scene;
pub use motion::{Blocking, MotionCheck, MotionOptions};
pub use report::{Clearance, Proximity, Violation};
pub use scene::{Goal, Scene};
pub use zone::{ArcVertex, Piece, SafetyZone, ZoneLoop};

/// The README's example, compiled and run as a doc test.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
