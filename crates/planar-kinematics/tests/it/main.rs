//! Integration tests of planar-kinematics: one test binary (fast to link).
#![allow(clippy::unwrap_used, missing_docs, unreachable_pub)]

mod fk;
mod load_errors;
mod snapshots;
