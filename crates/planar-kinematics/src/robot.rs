//! The robot model: joints, limits, forward kinematics and the Jacobian.
//!
//! Each joint is one unit transform T(theta_i, h_i) = Rot(theta_i) Trans(h_i, 0)
//! (the paper's Eq. (1)). A revolute joint varies theta_i with h_i (its link)
//! fixed; a prismatic joint varies h_i with theta_i fixed. With the base pose
//! (bx, by, b) and c_k = b + theta_1 + ... + theta_k, the end point is
//! (bx + sum h_k cos c_k, by + sum h_k sin c_k) and the end orientation c_n
//! (Eq. (2)).
//!
//! Units inside: radians for angles, the robot file's length unit for
//! lengths. A joint vector `q` lists, base to tip, theta_i (radians) for
//! revolute joints and h_i for prismatic ones. [`Robot::q_to_file_units`] and
//! [`Robot::q_from_file_units`] convert to and from the degrees used in files
//! and on the command line.

use planar_geometry::{DVec2, Transform2};
use rand::RngExt;

use crate::error::RobotError;
use crate::joint::{Joint, JointKind};

/// A joint value outside its limits, as found by [`Robot::check_limits`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LimitViolation {
    /// 0-based joint index.
    pub index: usize,
    /// The value, internal units.
    pub value: f64,
    /// Lower limit, internal units.
    pub min: f64,
    /// Upper limit, internal units.
    pub max: f64,
}

/// The 3 x n Jacobian of the end pose (x, y, phi) with respect to q.
///
/// Column j holds d(x, y, phi)/dq_j: for a revolute joint the end point's
/// velocity about joint j's centre and dphi = 1; for a prismatic joint the
/// unit direction of its link and dphi = 0.
#[derive(Debug, Clone, PartialEq)]
pub struct Jacobian {
    columns: Vec<[f64; 3]>,
}

impl Jacobian {
    /// Number of columns (joints).
    pub fn ncols(&self) -> usize {
        self.columns.len()
    }

    /// Entry at `row` (0 = x, 1 = y, 2 = phi) and column `col` (joint index).
    ///
    /// # Panics
    /// If `row > 2` or `col >= ncols()`.
    pub fn get(&self, row: usize, col: usize) -> f64 {
        self.columns[col][row]
    }

    /// Column `col`: [dx, dy, dphi] / dq_col.
    pub fn column(&self, col: usize) -> [f64; 3] {
        self.columns[col]
    }

    /// All columns, base to tip.
    pub fn columns(&self) -> &[[f64; 3]] {
        &self.columns
    }
}

/// A planar serial manipulator: a base pose and a chain of joints, and
/// whether its links may touch each other.
///
/// **Self-collision.** By default links do not collide with each other
/// (they move in parallel planes). With [`Robot::with_self_collision`]
/// they move in one plane: every pair of non-adjacent links must stay
/// strictly apart by more than `(w_i + w_j) / 2 + self_distance` (see
/// [`Robot::self_collision`]); the collision crate checks it.
///
/// With the `serde` feature a robot serialises as its `name`,
/// `length_unit`, `base` (radians), `joints` (see [`Joint`]),
/// `self_collision` and `self_distance`: internal units, not the robot
/// file's format. It deserialises through [`Robot::new`] and
/// [`Robot::with_self_collision`] (`length_unit`, `base`, the identity,
/// `self_collision`, false, and `self_distance`, 0, may be left out), so
/// an invalid robot is a deserialisation error.
#[derive(Debug, Clone, PartialEq)]
// Deserialised through the validating proxy of `serde_repr`, which
// implements `Deserialize` (so this module does not name that one).
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Robot {
    name: String,
    length_unit: Option<String>,
    base: Transform2,
    joints: Vec<Joint>,
    self_collision: bool,
    self_distance: f64,
}

impl Robot {
    /// A robot from its parts. `base` is the pose of the base frame (angle in
    /// radians).
    ///
    /// # Errors
    /// [`RobotError::NoJoints`] for an empty chain; [`RobotError::BadBase`]
    /// for a non-finite base or a base coordinate beyond
    /// [`MAX_LENGTH`](crate::MAX_LENGTH); [`RobotError::ReachTooLarge`]
    /// when the maximum reach passes it.
    pub fn new(
        name: impl Into<String>,
        base: Transform2,
        joints: Vec<Joint>,
    ) -> Result<Robot, RobotError> {
        if joints.is_empty() {
            return Err(RobotError::NoJoints);
        }
        if !(base.angle.is_finite() && base.translation.is_finite()) {
            return Err(RobotError::BadBase {
                problem: "values must be finite".into(),
            });
        }
        if base.translation.abs().max_element() > crate::MAX_LENGTH {
            return Err(RobotError::BadBase {
                problem: format!(
                    "coordinates must be within ±{}",
                    crate::toml_util::number_text(crate::MAX_LENGTH)
                ),
            });
        }
        let mut reach = 0.0;
        for (i, joint) in joints.iter().enumerate() {
            reach += joint.max_h();
            if reach > crate::MAX_LENGTH {
                return Err(RobotError::ReachTooLarge {
                    joint: i + 1,
                    reach,
                    limit: crate::MAX_LENGTH,
                });
            }
        }
        Ok(Robot {
            name: name.into(),
            length_unit: None,
            base,
            joints,
            self_collision: false,
            self_distance: 0.0,
        })
    }

    /// The same robot with self-collision on: its links move in one plane
    /// and every pair of non-adjacent links i, j (|i - j| >= 2 base to tip,
    /// links of length zero at every configuration left out, so that two
    /// links with only such links between them are adjacent) must stay
    /// strictly apart, distance > (w_i + w_j) / 2 + `self_distance`.
    /// `self_distance` is in length units.
    ///
    /// # Errors
    /// [`RobotError::NotFinite`], [`RobotError::Negative`] or
    /// [`RobotError::TooLarge`] naming `self_distance` unless it is finite,
    /// >= 0 and at most [`MAX_LENGTH`](crate::MAX_LENGTH).
    pub fn with_self_collision(mut self, self_distance: f64) -> Result<Robot, RobotError> {
        let key = "self_distance";
        if !self_distance.is_finite() {
            return Err(RobotError::NotFinite {
                key,
                value: self_distance,
            });
        }
        if self_distance < 0.0 {
            return Err(RobotError::Negative {
                key,
                value: self_distance,
            });
        }
        if self_distance > crate::MAX_LENGTH {
            return Err(RobotError::TooLarge {
                key,
                value: self_distance,
                limit: crate::MAX_LENGTH,
            });
        }
        self.self_collision = true;
        self.self_distance = self_distance;
        Ok(self)
    }

    /// The same robot with self-collision off (links in parallel planes);
    /// [`Robot::self_distance`] is kept, without effect.
    #[must_use]
    pub fn without_self_collision(mut self) -> Robot {
        self.self_collision = false;
        self
    }

    /// Whether the links may not touch each other (they move in one plane);
    /// see [`Robot::with_self_collision`].
    pub fn self_collision(&self) -> bool {
        self.self_collision
    }

    /// The extra gap kept between non-adjacent links with self-collision
    /// (length units; 0 by default). Without effect when
    /// [`Robot::self_collision`] is false.
    pub fn self_distance(&self) -> f64 {
        self.self_distance
    }

    /// Sets the informative length unit (e.g. `cm`).
    pub fn with_length_unit(mut self, unit: impl Into<String>) -> Robot {
        self.length_unit = Some(unit.into());
        self
    }

    /// The robot's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The informative length unit, if the file gave one.
    pub fn length_unit(&self) -> Option<&str> {
        self.length_unit.as_deref()
    }

    /// The base pose (angle in radians).
    pub fn base(&self) -> Transform2 {
        self.base
    }

    /// The joints, base to tip.
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// Number of joints n.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// The maximum reach from the base: the sum of the largest h_i.
    pub fn max_reach(&self) -> f64 {
        self.joints.iter().map(Joint::max_h).sum()
    }

    /// [`Robot::fk`] for a joint vector from outside: checked first.
    ///
    /// # Errors
    /// [`QLengthError`] when `q` does not have one value per joint.
    pub fn try_fk(&self, q: &[f64]) -> Result<Transform2, QLengthError> {
        self.check_len(q)?;
        Ok(self.fk(q))
    }

    /// Whether `q` has one value per joint ([`Robot::fk`] and the other
    /// hot-path functions panic otherwise, as slice indexing does).
    ///
    /// # Errors
    /// [`QLengthError`] with the expected and found lengths.
    pub fn check_q(&self, q: &[f64]) -> Result<(), QLengthError> {
        self.check_len(q)
    }

    /// End pose for joint vector `q` (internal units): position and
    /// orientation phi = c_n (radians, not wrapped).
    ///
    /// # Panics
    /// If `q.len() != self.dof()` ([`Robot::try_fk`] returns an error
    /// instead).
    pub fn fk(&self, q: &[f64]) -> Transform2 {
        assert_eq!(q.len(), self.dof(), "joint vector length");
        let mut c = self.base.angle;
        let mut p = self.base.translation;
        for (joint, &qi) in self.joints.iter().zip(q) {
            c += joint.theta(qi);
            let (s, co) = c.sin_cos();
            p += joint.h(qi) * DVec2::new(co, s);
        }
        Transform2::new(c, p)
    }

    /// The joint centres for `q`: n + 1 points, the base (centre of joint 1),
    /// the centres of joints 2..n, and the end point. Consecutive points are
    /// the arm's segments (the paper's "topological structure line").
    ///
    /// # Panics
    /// If `q.len() != self.dof()`.
    pub fn joint_centres(&self, q: &[f64]) -> Vec<DVec2> {
        let mut out = Vec::with_capacity(self.dof() + 1);
        self.joint_centres_into(q, &mut out);
        out
    }

    /// As [`Robot::joint_centres`], writing into `out` (cleared first) to
    /// avoid an allocation in loops.
    ///
    /// # Panics
    /// If `q.len() != self.dof()`.
    pub fn joint_centres_into(&self, q: &[f64], out: &mut Vec<DVec2>) {
        assert_eq!(q.len(), self.dof(), "joint vector length");
        out.clear();
        let mut c = self.base.angle;
        let mut p = self.base.translation;
        out.push(p);
        for (joint, &qi) in self.joints.iter().zip(q) {
            c += joint.theta(qi);
            let (s, co) = c.sin_cos();
            p += joint.h(qi) * DVec2::new(co, s);
            out.push(p);
        }
    }

    /// The Jacobian of the end pose at `q`.
    ///
    /// # Panics
    /// If `q.len() != self.dof()`.
    pub fn jacobian(&self, q: &[f64]) -> Jacobian {
        let centres = self.joint_centres(q);
        let Some(&end) = centres.last() else {
            unreachable!("a robot has at least one joint")
        };
        let mut c = self.base.angle;
        let columns = self
            .joints
            .iter()
            .zip(q)
            .enumerate()
            .map(|(i, (joint, &qi))| {
                c += joint.theta(qi);
                match joint.kind() {
                    JointKind::Revolute { .. } => {
                        let r = end - centres[i];
                        [-r.y, r.x, 1.0]
                    }
                    JointKind::Prismatic { .. } => [c.cos(), c.sin(), 0.0],
                }
            })
            .collect();
        Jacobian { columns }
    }

    /// The first joint value outside its limits widened by `tol`, if any
    /// (a continuous joint's value is outside only when it is not finite).
    ///
    /// # Panics
    /// If `q.len() != self.dof()`.
    pub fn check_limits(&self, q: &[f64], tol: f64) -> Result<(), LimitViolation> {
        assert_eq!(q.len(), self.dof(), "joint vector length");
        for (index, (joint, &value)) in self.joints.iter().zip(q).enumerate() {
            if !joint.within_limits(value, tol) {
                return Err(LimitViolation {
                    index,
                    value,
                    min: joint.min(),
                    max: joint.max(),
                });
            }
        }
        Ok(())
    }

    /// Whether every joint value is within its limits widened by `tol`.
    pub fn within_limits(&self, q: &[f64], tol: f64) -> bool {
        q.len() == self.dof() && self.check_limits(q, tol).is_ok()
    }

    /// `q` with every value clamped into its limits ([`Joint::clamp`]: a
    /// continuous joint's value is left alone).
    ///
    /// # Panics
    /// If `q.len() != self.dof()`.
    pub fn clamp(&self, q: &[f64]) -> Vec<f64> {
        assert_eq!(q.len(), self.dof(), "joint vector length");
        self.joints
            .iter()
            .zip(q)
            .map(|(j, &v)| j.clamp(v))
            .collect()
    }

    /// A joint vector drawn uniformly within the limits (a continuous
    /// joint: within one turn, [-pi, pi]).
    pub fn sample<R: rand::Rng + ?Sized>(&self, rng: &mut R) -> Vec<f64> {
        self.joints
            .iter()
            .map(|j| {
                if j.min() < j.max() {
                    rng.random_range(j.min()..=j.max())
                } else {
                    j.min()
                }
            })
            .collect()
    }

    /// `count` joint vectors drawn uniformly within the limits from a
    /// deterministic generator seeded with `seed` (xoshiro256++, portable:
    /// the same seed gives the same vectors on every platform).
    pub fn sample_seeded(&self, seed: u64, count: usize) -> Vec<Vec<f64>> {
        let mut rng = seeded_rng(seed);
        (0..count).map(|_| self.sample(&mut rng)).collect()
    }

    /// The midpoint of every joint's limits.
    pub fn mid_configuration(&self) -> Vec<f64> {
        self.joints
            .iter()
            .map(|j| 0.5 * (j.min() + j.max()))
            .collect()
    }

    /// Converts `q` from file units (degrees for revolute joints) to internal
    /// units.
    ///
    /// # Errors
    /// [`QLengthError`] when `q` has the wrong number of values.
    pub fn q_from_file_units(&self, q: &[f64]) -> Result<Vec<f64>, QLengthError> {
        self.check_len(q)?;
        Ok(self
            .joints
            .iter()
            .zip(q)
            .map(|(j, &v)| j.value_from_file_units(v))
            .collect())
    }

    /// Converts `q` from internal units to file units (degrees for revolute
    /// joints). A value within its limits stays within the limits as written
    /// in the file (70 degrees, not 70.00000000000001 after the radian round
    /// trip).
    ///
    /// # Panics
    /// If `q.len() != self.dof()`.
    pub fn q_to_file_units(&self, q: &[f64]) -> Vec<f64> {
        assert_eq!(q.len(), self.dof(), "joint vector length");
        self.joints
            .iter()
            .zip(q)
            .map(|(j, &v)| j.value_to_file_units(v))
            .collect()
    }

    fn check_len(&self, q: &[f64]) -> Result<(), QLengthError> {
        if q.len() == self.dof() {
            Ok(())
        } else {
            Err(QLengthError {
                expected: self.dof(),
                found: q.len(),
            })
        }
    }
}

/// A joint vector with the wrong number of values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("expected {expected} joint values, found {found}")]
pub struct QLengthError {
    /// The robot's number of joints.
    pub expected: usize,
    /// The number of values given.
    pub found: usize,
}

/// The project's deterministic, portable random generator (xoshiro256++)
/// seeded from `seed`.
pub fn seeded_rng(seed: u64) -> rand::rngs::Xoshiro256PlusPlus {
    use rand::SeedableRng;
    rand::rngs::Xoshiro256PlusPlus::seed_from_u64(seed)
}

/// A random robot for property tests, examples and benchmarks: a number of
/// joints in `joints`, one in five prismatic (angle in [-90, 90] degrees,
/// stroke 0.5 to 40 from a minimum in [0, 30]), the rest revolute (one link
/// in ten of length zero, else 0.5 to 60; limits 5 to 60 degrees wide three
/// times in ten, else 30 to 340, from a minimum in [-180, 180 - width]),
/// on a base at a random pose within 50 length units of the origin.
///
/// # Errors
/// None in practice (every value drawn is valid); the constructors' errors
/// are passed on rather than unwrapped.
pub fn random_robot<R: rand::Rng + ?Sized>(
    rng: &mut R,
    joints: std::ops::RangeInclusive<usize>,
) -> Result<Robot, RobotError> {
    let n = rng.random_range(joints).max(1);
    let joints = (0..n)
        .map(|i| {
            let joint = if rng.random::<f64>() < 0.2 {
                let lo = rng.random_range(0.0..30.0);
                Joint::prismatic_deg(
                    rng.random_range(-90.0..90.0),
                    [lo, lo + rng.random_range(0.5..40.0)],
                )
            } else {
                let link = if rng.random::<f64>() < 0.1 {
                    0.0
                } else {
                    rng.random_range(0.5..60.0)
                };
                let width: f64 = if rng.random::<f64>() < 0.3 {
                    rng.random_range(5.0..60.0)
                } else {
                    rng.random_range(30.0..340.0)
                };
                let lo = rng.random_range(-180.0..(180.0 - width).max(-179.0));
                Joint::revolute_deg(link, [lo, (lo + width).min(360.0)])
            };
            joint.map_err(|error| RobotError::Joint {
                joint: i + 1,
                error,
            })
        })
        .collect::<Result<Vec<Joint>, RobotError>>()?;
    let base = Transform2::new(
        rng.random_range(-std::f64::consts::PI..std::f64::consts::PI),
        DVec2::new(rng.random_range(-50.0..50.0), rng.random_range(-50.0..50.0)),
    );
    Robot::new("random", base, joints)
}
