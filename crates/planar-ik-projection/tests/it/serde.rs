//! The `serde` feature: solutions, outcomes, proofs of unreachability and
//! tolerances survive a JSON round trip.
#![cfg(feature = "serde")]

use planar_geometry::DVec2;
use planar_ik_projection::{IkStage, Outcome, Solver, Target, Tolerance, Unreachable};
use planar_kinematics::paper_robot;
use serde_json::json;

/// `value` serialised and deserialised: through JSON text, as a user
/// would, and exactly, through `serde_json::Value` (serde_json's default
/// parser may read a float back an ulp off).
fn round_trip<T>(value: &T) -> T
where
    T: serde::Serialize + serde::de::DeserializeOwned,
{
    let text = serde_json::to_string(value).unwrap();
    let _: T = serde_json::from_str(&text).unwrap();
    serde_json::from_value(serde_json::to_value(value).unwrap()).unwrap()
}

#[test]
fn outcomes_round_trip() {
    let robot = paper_robot();
    let solver = Solver::new(&robot);
    let mut solved = 0;
    for (i, q) in robot.sample_seeded(3, 20).into_iter().enumerate() {
        let end = robot.fk(&q);
        let target = if i % 2 == 0 {
            Target::Pose {
                position: end.translation,
                phi: end.angle,
            }
        } else {
            Target::Position(end.translation)
        };
        assert_eq!(round_trip(&target), target);
        let outcome = solver.solve(&target);
        assert_eq!(round_trip(&outcome), outcome);
        if let Some(solution) = outcome.solution() {
            assert_eq!(round_trip(solution), *solution);
            solved += 1;
        }
    }
    assert!(solved >= 10);
    // Out of reach: a proof.
    let far = solver.solve(&Target::Position(DVec2::new(1000.0, 0.0)));
    assert!(matches!(
        far,
        Outcome::Unreachable(Unreachable::TooFar { .. })
    ));
    assert_eq!(round_trip(&far), far);
}

#[test]
fn the_enums_and_tolerance_round_trip() {
    for stage in [
        IkStage::Projection,
        IkStage::Repair,
        IkStage::Search,
        IkStage::Fallback,
        IkStage::Exhaustive,
    ] {
        assert_eq!(round_trip(&stage), stage);
    }
    for reason in [
        Unreachable::TooFar {
            distance: 3.0,
            reach: 2.5,
        },
        Unreachable::TooClose {
            distance: 0.1,
            minimum: 0.2,
        },
        Unreachable::Orientation,
        Unreachable::Exhaustive,
    ] {
        assert_eq!(round_trip(&reason), reason);
    }
    assert_eq!(round_trip(&Outcome::Failed), Outcome::Failed);
    assert_eq!(round_trip(&Tolerance::OUTPUT), Tolerance::OUTPUT);
    assert_eq!(
        serde_json::to_value(IkStage::Projection).unwrap(),
        json!("projection")
    );
    assert_eq!(
        serde_json::to_value(Outcome::Failed).unwrap(),
        json!("failed")
    );
}

#[test]
fn malformed_outcomes_do_not_deserialise() {
    assert!(serde_json::from_value::<IkStage>(json!("guess")).is_err());
    assert!(serde_json::from_value::<Tolerance>(json!({"position": 1e-6})).is_err());
    assert!(serde_json::from_value::<Outcome>(json!({"solved": {"q": [0.0]}})).is_err());
}
