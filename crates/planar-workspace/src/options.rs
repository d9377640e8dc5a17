//! The options of the ray search ([`WorkspaceOptions`](crate::WorkspaceOptions), the method
//! [`WorkspaceMethod`](crate::WorkspaceMethod)) and their checks ([`WorkspaceOptionsError`]).

/// Tuning of the ray search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorkspaceOptions {
    /// Accuracy of the interval endpoints, length units; `None`: 1e-6, or
    /// 1e-8 of the robot's reach where that is smaller (a tolerance in
    /// length units would be a sizeable part of a tiny robot). With the
    /// exact method it only decides when two intervals touch.
    pub tolerance: Option<f64>,
    /// Coarse radii per ray, equally spaced in [0, R_max].
    pub coarse: usize,
    /// Seeded Monte Carlo samples of the arm: with the sampled method their
    /// crossings of a ray add candidate radii (their radii are kept, not
    /// their joint vectors); with the exact method they certify gaps,
    /// their joint vectors kept up to 32 MB (fewer samples for chains of
    /// more than some 200 joints).
    pub samples: usize,
    /// Angular half-width of the band of samples taken for a ray, radians.
    pub band: f64,
    /// Which method computes the rays.
    pub method: WorkspaceMethod,
}

/// The method behind [`Workspace::ray`](crate::Workspace::ray).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum WorkspaceMethod {
    /// Boundary-curve candidates (exact, see [`BoundaryCurves`](crate::BoundaryCurves)) wherever
    /// they apply: the position workspace of a chain whose critical
    /// families the enumeration covers; the sampled search elsewhere.
    #[default]
    Exact,
    /// A coarse search in [0, R_max] and bisection, completed with Monte
    /// Carlo crossings, always.
    Sampled,
    /// The paper's method alone: the coarse search in [l_min, l_max] from
    /// its maximum and minimum procedures ([`crate::paper_max`],
    /// [`crate::paper_min`]), then bisection; no Monte Carlo crossings.
    Paper,
}

/// The most coarse radii per ray [`WorkspaceOptions::coarse`] may ask for.
pub const MAX_COARSE: usize = 1 << 20;
/// The most Monte Carlo samples [`WorkspaceOptions::samples`] may ask for.
pub const MAX_SAMPLES: usize = 1 << 24;

/// The memory the IK's span proofs may take (cells of two joint vectors),
/// in 8-byte words (16 MB): 20,000 cells, the IK's default, up to 50
/// joints, fewer beyond.
pub(crate) const SPAN_WORDS: usize = 1 << 21;

/// The memory the exact method's sample certificates may keep, in 8-byte
/// words (32 MB): each keeps its joint vector, so a chain of more than
/// some 200 joints keeps fewer than the default 20,000.
pub(crate) const SAMPLE_WORDS: usize = 1 << 22;

/// An [`WorkspaceOptions`](crate::WorkspaceOptions) field out of its domain.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum WorkspaceOptionsError {
    /// A tolerance or band that must be a positive (band: non-negative)
    /// finite number.
    #[error("{field} = {value} must be a finite number > 0 (band: >= 0)")]
    NotPositive {
        /// `tolerance` or `band`.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// A count outside [least, most].
    #[error("{field} = {value} must be between {least} and {most}")]
    Count {
        /// `coarse` or `samples`.
        field: &'static str,
        /// Its value.
        value: usize,
        /// The least value.
        least: usize,
        /// The most.
        most: usize,
    },
    /// A fixed end orientation that is not a finite number.
    #[error("the orientation {0} rad is not a finite number")]
    Orientation(f64),
}

impl WorkspaceOptions {
    /// Checks every field: a finite positive tolerance, a finite band of
    /// at least 0, 2..=[`MAX_COARSE`](crate::MAX_COARSE) coarse radii and at most
    /// [`MAX_SAMPLES`](crate::MAX_SAMPLES) samples.
    ///
    /// # Errors
    /// The first field out of its domain.
    pub fn validate(&self) -> Result<(), WorkspaceOptionsError> {
        if let Some(t) = self.tolerance
            && !(t.is_finite() && t > 0.0)
        {
            return Err(WorkspaceOptionsError::NotPositive {
                field: "tolerance",
                value: t,
            });
        }
        if !(self.band.is_finite() && self.band >= 0.0) {
            return Err(WorkspaceOptionsError::NotPositive {
                field: "band",
                value: self.band,
            });
        }
        for (field, value, least, most) in [
            ("coarse", self.coarse, 2, MAX_COARSE),
            ("samples", self.samples, 0, MAX_SAMPLES),
        ] {
            if !(least..=most).contains(&value) {
                return Err(WorkspaceOptionsError::Count {
                    field,
                    value,
                    least,
                    most,
                });
            }
        }
        Ok(())
    }

    /// The options with every count clamped into its domain and a bad
    /// tolerance or band replaced by the default: what
    /// [`Workspace::new`](crate::Workspace::new) computes with, so that no value can make it
    /// allocate without bound.
    pub(crate) fn bounded(self) -> WorkspaceOptions {
        let default = WorkspaceOptions::default();
        WorkspaceOptions {
            tolerance: self.tolerance.filter(|t| t.is_finite() && *t > 0.0),
            coarse: self.coarse.clamp(2, MAX_COARSE),
            samples: self.samples.min(MAX_SAMPLES),
            band: if self.band.is_finite() && self.band >= 0.0 {
                self.band
            } else {
                default.band
            },
            method: self.method,
        }
    }
}

impl Default for WorkspaceOptions {
    fn default() -> WorkspaceOptions {
        WorkspaceOptions {
            tolerance: None,
            coarse: 64,
            samples: 20_000,
            band: 0.5f64.to_radians(),
            method: WorkspaceMethod::Exact,
        }
    }
}
