//! The `serde` feature's validating proxy of [`Trajectory`]: it serialises
//! its fields as they are and deserialises through [`TrajectoryRepr`],
//! checked for the shape every method relies on (at least one section,
//! one per sampling step, pieces of the trajectory's dimension, grids that are finite and
//! non-decreasing), so that data no planner could have produced is a
//! deserialisation error rather than a trajectory whose methods panic.

use serde::Deserialize;

use super::Trajectory;
use super::path::{Piece, Section};
use super::topp::Profile;

/// A [`Trajectory`] as data, with the same fields.
#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename = "Trajectory")]
pub(super) struct TrajectoryRepr {
    sections: Vec<(Section, Profile)>,
    scale: f64,
    dof: usize,
    steps: Vec<(usize, f64)>,
    dwells: Vec<f64>,
}

/// Why a [`TrajectoryRepr`] is not a trajectory.
#[derive(Debug, thiserror::Error)]
#[error("invalid trajectory: {0}")]
pub(super) struct InvalidTrajectory(String);

fn finite(values: &[f64]) -> bool {
    values.iter().all(|v| v.is_finite())
}

fn non_decreasing(values: &[f64]) -> bool {
    finite(values) && values.windows(2).all(|w| w[0] <= w[1])
}

fn check_section(i: usize, section: &Section, profile: &Profile, dof: usize) -> Result<(), String> {
    if section.pieces.is_empty() {
        return Err(format!("section {i} has no pieces"));
    }
    if section.starts.len() != section.pieces.len() + 1 || !non_decreasing(&section.starts) {
        return Err(format!(
            "section {i}: `starts` must be one non-decreasing finite value per piece and one for the end"
        ));
    }
    for (k, piece) in section.pieces.iter().enumerate() {
        let points: Vec<&Vec<f64>> = match piece {
            Piece::Line { a, b } => vec![a, b],
            Piece::Blend { p0, c, p1 } => vec![p0, c, p1],
        };
        if points.iter().any(|p| p.len() != dof || !finite(p)) {
            return Err(format!(
                "section {i}, piece {k}: every point must be {dof} finite values"
            ));
        }
    }
    let Profile { s, x, u, t } = profile;
    if t.is_empty() || s.len() != t.len() || x.len() != t.len() || u.len() + 1 != t.len() {
        return Err(format!(
            "section {i}: the profile needs s, x and t of one length and u one shorter"
        ));
    }
    if !non_decreasing(s) || !non_decreasing(t) || !finite(x) || !finite(u) {
        return Err(format!(
            "section {i}: the profile's s and t must be finite and non-decreasing, x and u finite"
        ));
    }
    Ok(())
}

impl TryFrom<TrajectoryRepr> for Trajectory {
    type Error = InvalidTrajectory;

    fn try_from(repr: TrajectoryRepr) -> Result<Trajectory, InvalidTrajectory> {
        let TrajectoryRepr {
            sections,
            scale,
            dof,
            steps,
            dwells,
        } = repr;
        let invalid = |message: String| InvalidTrajectory(message);
        if !(scale.is_finite() && scale > 0.0) {
            return Err(invalid(format!("`scale` {scale} must be finite and > 0")));
        }
        if sections.is_empty() {
            return Err(invalid(
                "a trajectory has at least one section (a plan that starts at its goal has one of length 0)".to_string(),
            ));
        }
        if steps.len() != sections.len()
            || dwells.len() != sections.len().saturating_sub(1)
            || !steps.iter().all(|&(_, dt)| dt.is_finite() && dt >= 0.0)
            || !dwells.iter().all(|&d| d.is_finite() && d >= 0.0)
        {
            return Err(invalid(
                "one sampling step per section and one dwell between two, finite and >= 0"
                    .to_string(),
            ));
        }
        for (i, (section, profile)) in sections.iter().enumerate() {
            check_section(i, section, profile, dof).map_err(invalid)?;
        }
        Ok(Trajectory {
            sections,
            scale,
            dof,
            steps,
            dwells,
        })
    }
}
