//! Integration tests of planar-ik-projection: one test binary.
#![allow(clippy::unwrap_used, missing_docs, unreachable_pub)]

mod boxed;
mod paper;
mod proofs;
mod roundtrip;
mod scale;
mod seeds;
mod serde;
mod snapshots;
