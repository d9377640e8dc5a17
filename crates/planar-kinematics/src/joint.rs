//! One joint of a robot ([`Joint`], [`JointKind`]): what moves in it, its
//! limits (internal units, and as the file gave them), its rates, its
//! link's width, and its part of the forward kinematics: the unit
//! transform T(theta_i, h_i) = Rot(theta_i) Trans(h_i, 0) of the paper's
//! Eq. (1). The robot (`robot`) is a chain of them.

use crate::error::JointError;

/// What moves in a joint, and the fixed part of its unit transform.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "snake_case")
)]
pub enum JointKind {
    /// theta varies; `link` is the fixed h, the distance from this joint's
    /// centre to the next one's (length units, >= 0).
    Revolute {
        /// Fixed link length h_i.
        link: f64,
    },
    /// h varies; `angle` is the fixed theta of the unit (radians, relative to
    /// the previous link).
    Prismatic {
        /// Fixed joint angle theta_i, radians.
        angle: f64,
    },
}

/// One joint: its kind, limits, optional rate limits, the width of its link
/// and whether it turns without end, in internal units (radians,
/// radians/s, radians/s^2 for revolute joints; lengths, length/s,
/// length/s^2 for prismatic ones).
///
/// **Width.** The joint's link (from this joint's centre to the next one's)
/// is a capsule of diameter [`Joint::width`] (length units, >= 0, default
/// 0: a segment). Collision checks keep it `safety_distance + width / 2`
/// from every obstacle and, with self-collision, apart from the other links
/// (see [`Robot::self_collision`](crate::Robot::self_collision)).
///
/// **Continuous joints.** A revolute joint made by [`Joint::continuous`]
/// turns without end: every finite value is within its limits
/// ([`Joint::within_limits`], [`Robot::check_limits`](crate::Robot::check_limits)) and
/// [`Robot::clamp`](crate::Robot::clamp) leaves its value alone. It still reports the limits
/// [-pi, pi] ([`Joint::min`], [`Joint::max`]; [-180, 180] in file units) as
/// its "one turn": whatever samples or reasons over the limits (IK, the
/// workspace, [`Robot::sample`](crate::Robot::sample)) works over one turn, and an answer in
/// [-pi, pi] is valid.
///
/// With the `serde` feature a joint serialises as its fields: `kind`,
/// `min` and `max` (internal units), `file_limits` (file units, exactly as
/// given), the optional `max_velocity`, `max_acceleration` and
/// `max_jerk` (internal units), `width` and `continuous`. It deserialises
/// through the constructors ([`Joint::revolute_deg`] or [`Joint::revolute`],
/// [`Joint::continuous`], [`Joint::prismatic`], the rate setters and
/// [`Joint::with_width`]), so an invalid joint (min > max, a negative link,
/// a limit beyond 2 pi, limits and `file_limits` that disagree by more than
/// 1e-12 rad, a bad width, a continuous prismatic joint or one whose limits
/// are not [-pi, pi]) is a deserialisation error; `file_limits`, the rates,
/// `width` and `continuous` may be left out.
#[derive(Debug, Clone, Copy, PartialEq)]
// Deserialised through the validating proxy of `serde_repr`, which
// implements `Deserialize` (so this module does not name that one).
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Joint {
    kind: JointKind,
    min: f64,
    max: f64,
    /// The limits exactly as given, in file units.
    file_limits: [f64; 2],
    max_velocity: Option<f64>,
    max_acceleration: Option<f64>,
    max_jerk: Option<f64>,
    /// The link's width (capsule diameter), length units.
    width: f64,
    /// A revolute joint that turns without end.
    continuous: bool,
}

fn finite(field: &'static str, value: f64) -> Result<f64, JointError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(JointError::NotFinite { field, value })
    }
}

/// A length within [`MAX_LENGTH`](crate::MAX_LENGTH).
/// `value` when it is finite and > 0.
fn positive(field: &'static str, value: f64) -> Result<f64, JointError> {
    finite(field, value)?;
    if value <= 0.0 {
        return Err(JointError::NotPositive { field, value });
    }
    Ok(value)
}

fn not_too_long(field: &'static str, value: f64) -> Result<(), JointError> {
    if value > crate::MAX_LENGTH {
        return Err(JointError::TooLarge {
            field,
            value,
            limit: crate::MAX_LENGTH,
        });
    }
    Ok(())
}

fn ordered(field: &'static str, [min, max]: [f64; 2]) -> Result<(), JointError> {
    finite(field, min)?;
    finite(field, max)?;
    if min > max {
        return Err(JointError::MinAboveMax { field, min, max });
    }
    Ok(())
}

impl Joint {
    /// A revolute joint with link length `link` and angle limits `limits`
    /// = [min, max] in **radians** (inclusive, each within [-2 pi, 2 pi]);
    /// [`Joint::revolute_deg`] takes degrees, as robot files do.
    ///
    /// ```
    /// use std::f64::consts::FRAC_PI_2;
    /// let joint = planar_kinematics::Joint::revolute(1.0, [-FRAC_PI_2, FRAC_PI_2])?;
    /// assert_eq!(joint.max(), FRAC_PI_2);
    /// assert!((joint.file_limits()[1] - 90.0).abs() < 1e-12);
    /// # Ok::<(), planar_kinematics::JointError>(())
    /// ```
    ///
    /// # Errors
    /// [`JointError`] naming `link` or `limits` when a value is not finite,
    /// the link is negative or longer than [`MAX_LENGTH`](crate::MAX_LENGTH),
    /// min > max or a limit is beyond 2 pi.
    pub fn revolute(link: f64, limits: [f64; 2]) -> Result<Joint, JointError> {
        ordered("limits", limits)?;
        // 360 degrees, with the rounding of a conversion from degrees.
        let most = std::f64::consts::TAU * (1.0 + 1e-15);
        for value in limits {
            if value.abs() > most {
                return Err(JointError::AngleOutOfRange {
                    field: "limits",
                    value,
                });
            }
        }
        let degrees = limits.map(|a| a.to_degrees().clamp(-360.0, 360.0));
        let mut joint = Joint::revolute_deg(link, degrees)?;
        joint.min = limits[0];
        joint.max = limits[1];
        Ok(joint)
    }

    /// A prismatic joint at fixed angle `angle` (**radians**) with length
    /// limits `limits` = [min, max] (0 <= min <= max <=
    /// [`MAX_LENGTH`](crate::MAX_LENGTH)); [`Joint::prismatic_deg`] takes
    /// the angle in degrees, as robot files do.
    ///
    /// # Errors
    /// [`JointError`] naming `angle` or `limits`.
    pub fn prismatic(angle: f64, limits: [f64; 2]) -> Result<Joint, JointError> {
        finite("angle", angle)?;
        let mut joint = Joint::prismatic_deg(angle.to_degrees(), limits)?;
        joint.kind = JointKind::Prismatic { angle };
        Ok(joint)
    }

    /// A revolute joint with link length `link` and angle limits `limits_deg`
    /// = [min, max] in degrees (inclusive, each within [-360, 360]), as a
    /// robot file gives them.
    ///
    /// # Errors
    /// [`JointError`] naming `link` or `limits_deg` when a value is not
    /// finite, the link is negative or longer than
    /// [`MAX_LENGTH`](crate::MAX_LENGTH), min > max or a limit is out of
    /// range.
    pub fn revolute_deg(link: f64, limits_deg: [f64; 2]) -> Result<Joint, JointError> {
        finite("link", link)?;
        if link < 0.0 {
            return Err(JointError::NegativeLength {
                field: "link",
                value: link,
            });
        }
        not_too_long("link", link)?;
        ordered("limits_deg", limits_deg)?;
        for value in limits_deg {
            if !(-360.0..=360.0).contains(&value) {
                return Err(JointError::AngleOutOfRange {
                    field: "limits_deg",
                    value,
                });
            }
        }
        Ok(Joint {
            kind: JointKind::Revolute { link },
            min: limits_deg[0].to_radians(),
            max: limits_deg[1].to_radians(),
            file_limits: limits_deg,
            max_velocity: None,
            max_acceleration: None,
            max_jerk: None,
            width: 0.0,
            continuous: false,
        })
    }

    /// A prismatic joint at fixed angle `angle_deg` (degrees, as a robot
    /// file gives it) with length limits `limits` = [min, max]
    /// (0 <= min <= max <= [`MAX_LENGTH`](crate::MAX_LENGTH)).
    ///
    /// # Errors
    /// [`JointError`] naming `angle_deg` or `limits`.
    pub fn prismatic_deg(angle_deg: f64, limits: [f64; 2]) -> Result<Joint, JointError> {
        finite("angle_deg", angle_deg)?;
        ordered("limits", limits)?;
        if limits[0] < 0.0 {
            return Err(JointError::NegativeLength {
                field: "limits",
                value: limits[0],
            });
        }
        not_too_long("limits", limits[1])?;
        Ok(Joint {
            kind: JointKind::Prismatic {
                angle: angle_deg.to_radians(),
            },
            min: limits[0],
            max: limits[1],
            file_limits: limits,
            max_velocity: None,
            max_acceleration: None,
            max_jerk: None,
            width: 0.0,
            continuous: false,
        })
    }

    /// A revolute joint with link length `link` that turns without end
    /// (`continuous = true` in a robot file): any finite value is within its
    /// limits. Its [`min`](Joint::min) and [`max`](Joint::max) are -pi and
    /// pi ([-180, 180] in file units), one turn, for whatever samples or
    /// reasons over the limits.
    ///
    /// ```
    /// let joint = planar_kinematics::Joint::continuous(1.0)?;
    /// assert!(joint.is_continuous());
    /// assert!(joint.within_limits(7.5, 0.0));
    /// assert_eq!(joint.file_limits(), [-180.0, 180.0]);
    /// # Ok::<(), planar_kinematics::JointError>(())
    /// ```
    ///
    /// # Errors
    /// [`JointError`] naming `link` when it is not finite, negative or
    /// longer than [`MAX_LENGTH`](crate::MAX_LENGTH).
    pub fn continuous(link: f64) -> Result<Joint, JointError> {
        let mut joint = Joint::revolute_deg(link, [-180.0, 180.0])?;
        joint.min = -std::f64::consts::PI;
        joint.max = std::f64::consts::PI;
        joint.continuous = true;
        Ok(joint)
    }

    /// Sets the width of the joint's link (the diameter of its capsule,
    /// length units): the link keeps `safety_distance + width / 2` from
    /// every obstacle and, with self-collision, `(w_i + w_j) / 2 +
    /// self_distance` from every non-adjacent link.
    ///
    /// # Errors
    /// [`JointError`] naming `width` when it is not finite, negative or
    /// larger than [`MAX_LENGTH`](crate::MAX_LENGTH).
    pub fn with_width(mut self, width: f64) -> Result<Joint, JointError> {
        finite("width", width)?;
        if width < 0.0 {
            return Err(JointError::NegativeLength {
                field: "width",
                value: width,
            });
        }
        not_too_long("width", width)?;
        self.width = width;
        Ok(self)
    }

    /// Sets the velocity limit in internal units: rad/s for a revolute
    /// joint, length/s for a prismatic one ([`Joint::with_max_velocity_deg`]
    /// takes deg/s).
    ///
    /// # Errors
    /// [`JointError`] naming `max_velocity` unless the value is finite and > 0.
    pub fn with_max_velocity(mut self, value: f64) -> Result<Joint, JointError> {
        self.max_velocity = Some(positive("max_velocity", value)?);
        Ok(self)
    }

    /// Sets the acceleration limit in internal units (rad/s^2 or
    /// length/s^2).
    ///
    /// # Errors
    /// [`JointError`] naming `max_acceleration` unless finite and > 0.
    pub fn with_max_acceleration(mut self, value: f64) -> Result<Joint, JointError> {
        self.max_acceleration = Some(positive("max_acceleration", value)?);
        Ok(self)
    }

    /// Sets the jerk limit in internal units (rad/s^3 or length/s^3).
    ///
    /// # Errors
    /// [`JointError`] naming `max_jerk` unless finite and > 0.
    pub fn with_max_jerk(mut self, value: f64) -> Result<Joint, JointError> {
        self.max_jerk = Some(positive("max_jerk", value)?);
        Ok(self)
    }

    /// Sets the velocity limit, given in file units (deg/s for revolute,
    /// length/s for prismatic joints).
    ///
    /// # Errors
    /// [`JointError`] naming `max_velocity` unless the value is finite and > 0.
    pub fn with_max_velocity_deg(mut self, value: f64) -> Result<Joint, JointError> {
        self.max_velocity = Some(self.rate_from_file("max_velocity", value)?);
        Ok(self)
    }

    /// Sets the acceleration limit, given in file units (deg/s^2 for
    /// revolute, length/s^2 for prismatic joints).
    ///
    /// # Errors
    /// [`JointError`] naming `max_acceleration` unless finite and > 0.
    pub fn with_max_acceleration_deg(mut self, value: f64) -> Result<Joint, JointError> {
        self.max_acceleration = Some(self.rate_from_file("max_acceleration", value)?);
        Ok(self)
    }

    /// Sets the jerk limit, given in file units (deg/s^3 for revolute,
    /// length/s^3 for prismatic joints).
    ///
    /// # Errors
    /// [`JointError`] naming `max_jerk` unless finite and > 0.
    pub fn with_max_jerk_deg(mut self, value: f64) -> Result<Joint, JointError> {
        self.max_jerk = Some(self.rate_from_file("max_jerk", value)?);
        Ok(self)
    }

    /// The same joint with its limits in file units replaced by `file`,
    /// which the caller has checked to be the same limits (deserialisation).
    #[cfg(feature = "serde")]
    pub(crate) fn with_file_limits(mut self, file: [f64; 2]) -> Joint {
        self.file_limits = file;
        self
    }

    fn rate_from_file(&self, field: &'static str, value: f64) -> Result<f64, JointError> {
        Ok(self.value_from_file_units(positive(field, value)?))
    }

    /// The joint's kind and fixed parameter.
    pub fn kind(&self) -> JointKind {
        self.kind
    }

    /// Whether the joint is revolute.
    pub fn is_revolute(&self) -> bool {
        matches!(self.kind, JointKind::Revolute { .. })
    }

    /// Whether the joint is a revolute joint that turns without end
    /// ([`Joint::continuous`]).
    pub fn is_continuous(&self) -> bool {
        self.continuous
    }

    /// The width of the joint's link, the diameter of its capsule (length
    /// units; 0, the default, is a segment).
    pub fn width(&self) -> f64 {
        self.width
    }

    /// Lower limit of the joint variable (radians or length).
    pub fn min(&self) -> f64 {
        self.min
    }

    /// Upper limit of the joint variable (radians or length).
    pub fn max(&self) -> f64 {
        self.max
    }

    /// The limits exactly as given in file units (degrees for revolute
    /// joints), free of the rounding of a radian round trip.
    pub fn file_limits(&self) -> [f64; 2] {
        self.file_limits
    }

    /// Velocity limit in internal units per second, if given.
    pub fn max_velocity(&self) -> Option<f64> {
        self.max_velocity
    }

    /// Acceleration limit in internal units per second squared, if given.
    pub fn max_acceleration(&self) -> Option<f64> {
        self.max_acceleration
    }

    /// Jerk limit in internal units per second cubed, if given.
    pub fn max_jerk(&self) -> Option<f64> {
        self.max_jerk
    }

    /// theta_i (radians) of the unit transform for joint value `q`.
    #[inline]
    pub fn theta(&self, q: f64) -> f64 {
        match self.kind {
            JointKind::Revolute { .. } => q,
            JointKind::Prismatic { angle } => angle,
        }
    }

    /// h_i (length) of the unit transform for joint value `q`.
    #[inline]
    pub fn h(&self, q: f64) -> f64 {
        match self.kind {
            JointKind::Revolute { link } => link,
            JointKind::Prismatic { .. } => q,
        }
    }

    /// The largest h_i the joint can take: its link, or its upper limit.
    pub fn max_h(&self) -> f64 {
        match self.kind {
            JointKind::Revolute { link } => link,
            JointKind::Prismatic { .. } => self.max,
        }
    }

    /// The smallest h_i the joint can take: its link, or its lower limit.
    pub fn min_h(&self) -> f64 {
        match self.kind {
            JointKind::Revolute { link } => link,
            JointKind::Prismatic { .. } => self.min,
        }
    }

    /// Converts a joint value from file units (degrees for revolute joints)
    /// to internal units (radians).
    pub fn value_from_file_units(&self, value: f64) -> f64 {
        if self.is_revolute() {
            value.to_radians()
        } else {
            value
        }
    }

    /// Converts a joint value from internal units to file units (degrees
    /// for a revolute joint). A value within the limits stays within the
    /// limits as written in the file (70 degrees, not 70.00000000000001
    /// after the radian round trip); a continuous joint's value is only
    /// converted (it has no limits to stay within).
    pub fn value_to_file_units(&self, value: f64) -> f64 {
        let out = if self.is_revolute() {
            value.to_degrees()
        } else {
            value
        };
        if self.continuous {
            return out;
        }
        if self.within_limits(value, 0.0) {
            out.clamp(self.file_limits[0], self.file_limits[1])
        } else {
            out
        }
    }

    /// Whether `q` lies within the limits, widened by `tol` on each side;
    /// for a continuous joint, whether `q` is finite.
    pub fn within_limits(&self, q: f64, tol: f64) -> bool {
        if self.continuous {
            return q.is_finite();
        }
        q >= self.min - tol && q <= self.max + tol
    }

    /// `q` clamped into the limits; a continuous joint's value is left
    /// alone (not wrapped).
    pub fn clamp(&self, q: f64) -> f64 {
        if self.continuous {
            q
        } else {
            q.clamp(self.min, self.max)
        }
    }
}
