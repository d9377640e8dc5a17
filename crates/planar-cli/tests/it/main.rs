//! End-to-end tests of the `planar` binary: outputs, exit codes, and the
//! one-line errors of `docs/formats.md`.
#![allow(clippy::unwrap_used, missing_docs, unreachable_pub)]

mod bounds;
mod cli;
mod ik;
mod plan;
mod scenes;
mod support;
