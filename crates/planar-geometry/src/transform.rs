//! Rigid planar transforms (poses): a rotation followed by a translation.
//!
//! A [`Transform2`] maps a point `p` to `R(angle) p + translation`, which as
//! a homogeneous 3x3 matrix is
//!
//! ```text
//! | cos a  -sin a  tx |
//! | sin a   cos a  ty |
//! |   0       0     1 |
//! ```
//!
//! Composition follows matrix multiplication: `a.compose(&b)` (also `a * b`)
//! is the matrix product `A B`, i.e. "move by `a`, then by `b` expressed in
//! the frame `a` produced". Chaining the unit transforms of Eq. (1),
//! `Rot(theta) Trans(h, 0)`, gives the closed form of Eq. (2): the angles add
//! up and the translation is `sum_k h_k (cos c_k, sin c_k)` where `c_k` is
//! the k-th partial sum of the angles.
//!
//! Angles are in radians and are **not** wrapped by composition, so the
//! angle of a composed transform is the plain sum of the angles. Use
//! [`wrap_angle`](crate::angle::wrap_angle) when a canonical value is wanted.

use core::ops::Mul;

use glam::DVec2;

/// A rigid planar transform (a pose): rotation by `angle` radians
/// (counter-clockwise) followed by a translation.
///
/// Maps a point `p` to `R(angle) p + translation`.
#[derive(Copy, Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Transform2 {
    /// Rotation angle in radians, counter-clockwise; not necessarily wrapped.
    pub angle: f64,
    /// Translation, applied after the rotation (in the same length unit as
    /// the points being transformed).
    pub translation: DVec2,
}

impl Default for Transform2 {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl Transform2 {
    /// The identity transform: zero angle, zero translation.
    pub const IDENTITY: Self = Self {
        angle: 0.0,
        translation: DVec2::ZERO,
    };

    /// A transform that rotates by `angle` radians and then translates by
    /// `translation`.
    #[must_use]
    pub const fn new(angle: f64, translation: DVec2) -> Self {
        Self { angle, translation }
    }

    /// A pure rotation by `angle` radians about the origin.
    #[must_use]
    pub const fn from_angle(angle: f64) -> Self {
        Self::new(angle, DVec2::ZERO)
    }

    /// A pure translation.
    #[must_use]
    pub const fn from_translation(translation: DVec2) -> Self {
        Self::new(0.0, translation)
    }

    /// The unit transform of Eq. (1): `Rot(theta) * Trans(h, 0)`.
    ///
    /// It rotates by `theta` radians and then moves `h` along the rotated x
    /// axis, so the result has angle `theta` and translation
    /// `h (cos theta, sin theta)`.
    #[must_use]
    pub fn unit(theta: f64, h: f64) -> Self {
        let (s, c) = theta.sin_cos();
        Self::new(theta, DVec2::new(h * c, h * s))
    }

    /// The rotation part as the unit vector `(cos angle, sin angle)`.
    #[must_use]
    pub fn rotation(&self) -> DVec2 {
        let (s, c) = self.angle.sin_cos();
        DVec2::new(c, s)
    }

    /// `self` then `other`: the matrix product `self * other`.
    ///
    /// The result maps `p` to `self.transform_point(other.transform_point(p))`;
    /// its angle is `self.angle + other.angle` (not wrapped).
    #[must_use]
    pub fn compose(&self, other: &Self) -> Self {
        Self::new(
            self.angle + other.angle,
            self.translation + self.transform_vector(other.translation),
        )
    }

    /// The inverse transform, such that `t.inverse().compose(&t)` is the
    /// identity (up to rounding in the translation).
    ///
    /// Its angle is `-self.angle` and its translation
    /// `-R(-angle) translation`.
    #[must_use]
    pub fn inverse(&self) -> Self {
        let rot = self.rotation();
        // R(-a) v = (c vx + s vy, -s vx + c vy).
        let t = self.translation;
        let back = DVec2::new(rot.x * t.x + rot.y * t.y, -rot.y * t.x + rot.x * t.y);
        Self::new(-self.angle, -back)
    }

    /// Applies the transform to a point: `R(angle) p + translation`.
    #[must_use]
    pub fn transform_point(&self, p: DVec2) -> DVec2 {
        self.transform_vector(p) + self.translation
    }

    /// Applies the rotation only (vectors are not translated): `R(angle) v`.
    #[must_use]
    pub fn transform_vector(&self, v: DVec2) -> DVec2 {
        self.rotation().rotate(v)
    }

    /// The homogeneous 3x3 matrix, as rows:
    /// `[[cos, -sin, tx], [sin, cos, ty], [0, 0, 1]]`.
    #[must_use]
    pub fn to_matrix(&self) -> [[f64; 3]; 3] {
        let r = self.rotation();
        let t = self.translation;
        [[r.x, -r.y, t.x], [r.y, r.x, t.y], [0.0, 0.0, 1.0]]
    }

    /// Reads a homogeneous 3x3 matrix given as rows (the layout of
    /// [`to_matrix`](Self::to_matrix)).
    ///
    /// The angle is `atan2(m[1][0], m[0][0])`, in [-pi, pi], and the
    /// translation is `(m[0][2], m[1][2])`. The other entries are not checked:
    /// a matrix that is not a rigid transform is read as the nearest one in
    /// this sense, not rejected.
    #[must_use]
    pub fn from_matrix(m: &[[f64; 3]; 3]) -> Self {
        Self::new(m[1][0].atan2(m[0][0]), DVec2::new(m[0][2], m[1][2]))
    }

    /// Whether the angle and both translation components are finite.
    #[must_use]
    pub fn is_finite(&self) -> bool {
        self.angle.is_finite() && self.translation.is_finite()
    }

    /// Whether two transforms agree: translations within `eps` (Euclidean
    /// distance) and angles within `eps` radians modulo `2 pi`.
    #[must_use]
    pub fn approx_eq(&self, other: &Self, eps: f64) -> bool {
        crate::angle::angle_diff(self.angle, other.angle).abs() <= eps
            && self.translation.distance(other.translation) <= eps
    }

    /// The same pose as a parry [`Pose`](parry2d_f64::math::Pose), for
    /// parry's queries.
    #[must_use]
    pub fn to_pose(&self) -> parry2d_f64::math::Pose {
        parry2d_f64::math::Pose::new(self.translation, self.angle)
    }
}

impl Mul for Transform2 {
    type Output = Transform2;

    /// The matrix product: `a * b == a.compose(&b)`.
    fn mul(self, rhs: Transform2) -> Transform2 {
        self.compose(&rhs)
    }
}

impl From<Transform2> for parry2d_f64::math::Pose {
    fn from(t: Transform2) -> Self {
        t.to_pose()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::{FRAC_PI_2, PI};
    use proptest::prelude::*;

    fn mat_mul(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
        let mut out = [[0.0; 3]; 3];
        for (i, row) in out.iter_mut().enumerate() {
            for (j, cell) in row.iter_mut().enumerate() {
                *cell = (0..3).map(|k| a[i][k] * b[k][j]).sum();
            }
        }
        out
    }

    fn mat_close(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3], eps: f64) -> bool {
        a.iter()
            .flatten()
            .zip(b.iter().flatten())
            .all(|(x, y)| (x - y).abs() <= eps)
    }

    #[test]
    fn identity_and_basics() {
        let p = DVec2::new(1.5, -2.0);
        assert_eq!(Transform2::IDENTITY.transform_point(p), p);
        assert_eq!(Transform2::default(), Transform2::IDENTITY);
        let t = Transform2::new(FRAC_PI_2, DVec2::new(1.0, 2.0));
        let q = t.transform_point(DVec2::new(1.0, 0.0));
        assert!(q.distance(DVec2::new(1.0, 3.0)) < 1e-15);
        let v = t.transform_vector(DVec2::new(1.0, 0.0));
        assert!(v.distance(DVec2::new(0.0, 1.0)) < 1e-15);
        let u = Transform2::unit(FRAC_PI_2, 2.0);
        assert!(u.translation.distance(DVec2::new(0.0, 2.0)) < 1e-15);
        assert_eq!(u.angle, FRAC_PI_2);
    }

    #[test]
    fn compose_order_is_matrix_product() {
        let a = Transform2::new(0.3, DVec2::new(1.0, -1.0));
        let b = Transform2::new(-1.1, DVec2::new(0.5, 2.0));
        let ab = a * b;
        assert!(mat_close(
            &ab.to_matrix(),
            &mat_mul(&a.to_matrix(), &b.to_matrix()),
            1e-14
        ));
        let p = DVec2::new(0.7, 0.2);
        let direct = a.transform_point(b.transform_point(p));
        assert!(ab.transform_point(p).distance(direct) < 1e-14);
        // Not commutative.
        assert!(!(b * a).approx_eq(&ab, 1e-6));
    }

    #[test]
    fn matrix_layout() {
        let t = Transform2::new(PI / 6.0, DVec2::new(3.0, 4.0));
        let m = t.to_matrix();
        assert!((m[0][0] - (PI / 6.0).cos()).abs() < 1e-15);
        assert!((m[0][1] + 0.5).abs() < 1e-15);
        assert!((m[1][0] - 0.5).abs() < 1e-15);
        assert_eq!(m[0][2], 3.0);
        assert_eq!(m[1][2], 4.0);
        assert_eq!(m[2], [0.0, 0.0, 1.0]);
    }

    #[test]
    fn to_pose_agrees() {
        let t = Transform2::new(0.8, DVec2::new(-2.0, 0.5));
        let pose: parry2d_f64::math::Pose = t.into();
        let p = DVec2::new(1.0, 2.0);
        assert!((pose * p).distance(t.transform_point(p)) < 1e-14);
    }

    #[test]
    fn nan_does_not_panic() {
        let t = Transform2::new(f64::NAN, DVec2::new(f64::NAN, 0.0));
        assert!(!t.is_finite());
        assert!(t.inverse().angle.is_nan());
        assert!(t.compose(&t).translation.x.is_nan());
        let _ = Transform2::from_matrix(&t.to_matrix());
    }

    fn transform() -> impl Strategy<Value = Transform2> {
        (-10.0f64..10.0, -100.0f64..100.0, -100.0f64..100.0)
            .prop_map(|(a, x, y)| Transform2::new(a, DVec2::new(x, y)))
    }

    proptest! {
        #[test]
        fn chain_of_units_matches_eq2(
            links in proptest::collection::vec((-7.0f64..7.0, -5.0f64..5.0), 0..12)
        ) {
            let chained = links
                .iter()
                .fold(Transform2::IDENTITY, |acc, &(theta, h)| acc * Transform2::unit(theta, h));
            let mut c = 0.0;
            let mut expected = DVec2::ZERO;
            for &(theta, h) in &links {
                c += theta;
                expected += h * DVec2::new(c.cos(), c.sin());
            }
            prop_assert!((chained.angle - c).abs() < 1e-12);
            prop_assert!(chained.translation.distance(expected) < 1e-11,
                "{:?} vs {:?}", chained.translation, expected);
        }

        #[test]
        fn inverse_composes_to_identity(t in transform()) {
            let left = t.inverse() * t;
            let right = t * t.inverse();
            prop_assert_eq!(left.angle, 0.0);
            prop_assert_eq!(right.angle, 0.0);
            prop_assert!(left.translation.length() < 1e-12);
            prop_assert!(right.translation.length() < 1e-12);
        }

        #[test]
        fn matrix_round_trip(t in transform()) {
            let back = Transform2::from_matrix(&t.to_matrix());
            prop_assert!(back.approx_eq(&t, 1e-12));
            prop_assert_eq!(back.translation, t.translation);
            prop_assert!(back.angle > -PI - 1e-15 && back.angle <= PI + 1e-15);
        }

        #[test]
        fn compose_matches_matrices(a in transform(), b in transform(), x in -10.0f64..10.0, y in -10.0f64..10.0) {
            let m = mat_mul(&a.to_matrix(), &b.to_matrix());
            prop_assert!(mat_close(&(a * b).to_matrix(), &m, 1e-11));
            let p = DVec2::new(x, y);
            let lhs = (a * b).transform_point(p);
            let rhs = a.transform_point(b.transform_point(p));
            prop_assert!(lhs.distance(rhs) < 1e-11);
        }
    }
}
