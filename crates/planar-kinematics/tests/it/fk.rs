//! Forward kinematics against an independent product of the unit matrices
//! of Eq. (1), and the Jacobian against central finite differences, on
//! random robots (revolute and prismatic joints, non-zero bases).

use planar_geometry::{DVec2, Transform2};
use planar_kinematics::{Joint, Robot};
use proptest::prelude::*;

type Mat = [[f64; 3]; 3];

fn mul(a: &Mat, b: &Mat) -> Mat {
    let mut c = [[0.0; 3]; 3];
    for (i, row) in c.iter_mut().enumerate() {
        for (j, entry) in row.iter_mut().enumerate() {
            *entry = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}

/// Eq. (1): Rot(theta) * Trans(h, 0) as a homogeneous matrix.
fn unit(theta: f64, h: f64) -> Mat {
    let (s, c) = theta.sin_cos();
    [[c, -s, h * c], [s, c, h * s], [0.0, 0.0, 1.0]]
}

#[derive(Debug, Clone)]
enum JointSpec {
    Revolute { link: f64, lo: f64, hi: f64 },
    Prismatic { angle: f64, lo: f64, hi: f64 },
}

fn joint_spec() -> impl Strategy<Value = JointSpec> {
    prop_oneof![
        3 => (0.0..100.0f64, -360.0..360.0f64, 0.0..360.0f64).prop_map(|(link, lo, w)| {
            JointSpec::Revolute { link, lo, hi: (lo + w).min(360.0) }
        }),
        1 => (-180.0..180.0f64, 0.0..50.0f64, 0.0..50.0f64).prop_map(|(angle, lo, w)| {
            JointSpec::Prismatic { angle, lo, hi: lo + w }
        }),
    ]
}

/// A random robot and a joint vector within its limits.
fn robot_and_q() -> impl Strategy<Value = (Robot, Vec<f64>)> {
    (
        prop::collection::vec((joint_spec(), 0.0..=1.0f64), 1..14),
        (-100.0..100.0f64, -100.0..100.0f64, -360.0..360.0f64),
    )
        .prop_map(|(specs, (bx, by, b))| {
            let mut joints = Vec::new();
            let mut q = Vec::new();
            for (spec, s) in specs {
                let (joint, value) = match spec {
                    JointSpec::Revolute { link, lo, hi } => (
                        Joint::revolute_deg(link, [lo, hi]).unwrap(),
                        (lo + s * (hi - lo)).to_radians(),
                    ),
                    JointSpec::Prismatic { angle, lo, hi } => (
                        Joint::prismatic_deg(angle, [lo, hi]).unwrap(),
                        lo + s * (hi - lo),
                    ),
                };
                joints.push(joint);
                q.push(value);
            }
            let base = Transform2::new(b.to_radians(), DVec2::new(bx, by));
            (Robot::new("random", base, joints).unwrap(), q)
        })
}

use planar_kinematics::proptest_cases as cases;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(512)))]

    #[test]
    fn fk_matches_product_of_unit_matrices((robot, q) in robot_and_q()) {
        let base = robot.base();
        let mut m = unit(base.angle, 0.0);
        m[0][2] = base.translation.x;
        m[1][2] = base.translation.y;
        let mut centres = vec![DVec2::new(m[0][2], m[1][2])];
        for (joint, &qi) in robot.joints().iter().zip(&q) {
            m = mul(&m, &unit(joint.theta(qi), joint.h(qi)));
            centres.push(DVec2::new(m[0][2], m[1][2]));
        }
        let end = robot.fk(&q);
        let scale = 1.0 + robot.max_reach() + base.translation.length();
        prop_assert!((end.translation.x - m[0][2]).abs() <= 1e-12 * scale);
        prop_assert!((end.translation.y - m[1][2]).abs() <= 1e-12 * scale);
        prop_assert!((end.angle.cos() - m[0][0]).abs() <= 1e-12);
        prop_assert!((end.angle.sin() - m[1][0]).abs() <= 1e-12);
        let got = robot.joint_centres(&q);
        prop_assert_eq!(got.len(), robot.dof() + 1);
        for (a, b) in got.iter().zip(&centres) {
            prop_assert!(a.distance(*b) <= 1e-12 * scale);
        }
        prop_assert!(robot.within_limits(&q, 1e-12));
    }

    #[test]
    fn fk_matches_closed_form_eq2((robot, q) in robot_and_q()) {
        // x = bx + sum h_k cos c_k, y = by + sum h_k sin c_k, c_k partial sums.
        let base = robot.base();
        let (mut c, mut x, mut y) = (base.angle, base.translation.x, base.translation.y);
        for (joint, &qi) in robot.joints().iter().zip(&q) {
            c += joint.theta(qi);
            x += joint.h(qi) * c.cos();
            y += joint.h(qi) * c.sin();
        }
        let end = robot.fk(&q);
        prop_assert_eq!(end.translation, DVec2::new(x, y));
        prop_assert_eq!(end.angle, c);
    }

    #[test]
    fn jacobian_matches_central_differences((robot, q) in robot_and_q()) {
        let jac = robot.jacobian(&q);
        prop_assert_eq!(jac.ncols(), robot.dof());
        let step = 1e-6;
        for j in 0..robot.dof() {
            let mut plus = q.clone();
            let mut minus = q.clone();
            plus[j] += step;
            minus[j] -= step;
            let (a, b) = (robot.fk(&plus), robot.fk(&minus));
            let d = [
                (a.translation.x - b.translation.x) / (2.0 * step),
                (a.translation.y - b.translation.y) / (2.0 * step),
                (a.angle - b.angle) / (2.0 * step),
            ];
            let scale = 1.0 + robot.max_reach();
            for (row, fd) in d.iter().enumerate() {
                prop_assert!(
                    (jac.get(row, j) - fd).abs() <= 1e-6 * scale,
                    "J[{row}][{j}] = {} vs finite difference {fd}", jac.get(row, j)
                );
            }
        }
    }

    #[test]
    fn seeded_samples_are_within_limits_and_reproducible(
        (robot, _q) in robot_and_q(), seed in any::<u64>()
    ) {
        let a = robot.sample_seeded(seed, 16);
        prop_assert_eq!(&a, &robot.sample_seeded(seed, 16));
        for q in &a {
            prop_assert!(robot.within_limits(q, 0.0));
        }
    }
}

#[test]
fn clamp_and_limit_violations() {
    let robot = planar_kinematics::paper_robot();
    let q = robot
        .q_from_file_units(&[80.0, 0.0, -61.0, 0.0, 0.0])
        .unwrap();
    let v = robot.check_limits(&q, 0.0).unwrap_err();
    assert_eq!(v.index, 0);
    assert!((v.max - 70f64.to_radians()).abs() < 1e-15);
    let clamped = robot.clamp(&q);
    assert!(robot.within_limits(&clamped, 0.0));
    assert_eq!(
        robot
            .q_to_file_units(&clamped)
            .iter()
            .map(|v| v.round())
            .collect::<Vec<_>>(),
        vec![70.0, 0.0, -60.0, 0.0, 0.0]
    );
    assert!(
        !robot.within_limits(&[0.0; 4], 0.0),
        "wrong length is not within limits"
    );
}

#[test]
fn paper_table2_misses_eq5() {
    // The paper's Table 2 angles do not reach its own target Eq. (5).
    let robot = planar_kinematics::paper_robot();
    let q = robot
        .q_from_file_units(&[47.51, 23.56, -46.29, -72.82, -1.97])
        .unwrap();
    let end = robot.fk(&q);
    assert!((end.translation.x - 83.89).abs() < 0.01, "{end:?}");
    assert!((end.translation.y - 76.01).abs() < 0.01, "{end:?}");
    assert!((end.angle.to_degrees() + 50.01).abs() < 1e-9);
    let target = DVec2::new(81.2017, 88.6496);
    assert!(end.translation.distance(target) > 12.0);
}

/// Code constructors take radians; the `_deg` ones degrees, as files do.
#[test]
fn constructors_take_radians_and_deg_helpers_degrees() {
    use planar_kinematics::{Joint, JointError};
    let rad = Joint::revolute(1.0, [-1.57, 1.57]).unwrap();
    assert_eq!([rad.min(), rad.max()], [-1.57, 1.57]);
    let deg = Joint::revolute_deg(1.0, [-90.0, 90.0]).unwrap();
    assert_eq!(deg.max(), 90f64.to_radians());
    assert_eq!(deg.file_limits(), [-90.0, 90.0]);
    let slide = Joint::prismatic(std::f64::consts::FRAC_PI_2, [0.0, 2.0]).unwrap();
    assert_eq!(
        slide.kind(),
        planar_kinematics::JointKind::Prismatic {
            angle: std::f64::consts::FRAC_PI_2
        }
    );
    let e = Joint::revolute(1.0, [-7.0, 0.0]).unwrap_err();
    assert!(
        matches!(
            e,
            JointError::AngleOutOfRange {
                field: "limits",
                ..
            }
        ),
        "{e}"
    );
    // In the caller's unit: radians, not "-7 is outside [-360, 360] degrees".
    assert_eq!(
        e.to_string(),
        "field `limits` = -7 is outside [-2 pi, 2 pi] radians (limits in degrees go to `Joint::revolute_deg`)"
    );
    assert!(Joint::prismatic(f64::NAN, [0.0, 1.0]).is_err());
    let fast = rad.with_max_velocity(2.0).unwrap();
    assert_eq!(fast.max_velocity(), Some(2.0));
    let fast = deg.with_max_velocity_deg(180.0).unwrap();
    assert!((fast.max_velocity().unwrap() - std::f64::consts::PI).abs() < 1e-12);
    assert!(fast.with_max_jerk(0.0).is_err());
    assert!(fast.with_max_acceleration(f64::NAN).is_err());
}
