//! Tests of the planner: every plan re-checked independently (dense
//! sampling with the reference distances, limits, the goal by FK, finite
//! differences of velocity and acceleration), the paper's method on the
//! convex and concave scenes, quick no-path answers, determinism.
#![allow(clippy::unwrap_used, missing_docs, unreachable_pub)]

mod consumer;
mod determinism;
mod limits;
mod random;
mod recheck;
mod scenes;
mod serde;
mod snapshots;
mod trajectory;
mod wrap;
