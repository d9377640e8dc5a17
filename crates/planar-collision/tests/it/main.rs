//! Integration tests of planar-collision: one test binary (fast to link).
#![allow(clippy::unwrap_used, missing_docs, unreachable_pub)]

mod common;
mod degenerate;
mod motion;
mod predicate;
mod scene_errors;
mod self_collision;
mod serde;
mod snapshots;
mod zone;
