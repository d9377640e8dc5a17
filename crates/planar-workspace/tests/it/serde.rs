//! The `serde` feature: the intervals of a ray survive a JSON round trip.
#![cfg(feature = "serde")]

use planar_workspace::{Interval, Workspace, WorkspaceOptions};
use serde_json::json;

use super::config_robot;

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
fn rays_round_trip() {
    let robot = config_robot("paper-5dof");
    let workspace = Workspace::new(&robot, None, WorkspaceOptions::default());
    let mut intervals = 0;
    for k in 0..12 {
        let ray = workspace.ray(f64::from(k) * std::f64::consts::TAU / 12.0);
        intervals += ray.len();
        assert_eq!(round_trip(&ray), ray);
    }
    assert!(intervals > 0);
    // The robot it was computed for, too.
    assert_eq!(round_trip(&robot), robot);
}

#[test]
fn the_format_is_plain() {
    let interval = Interval {
        r: [1.0, 2.0],
        witness: [vec![0.5, 0.0], vec![0.0, 0.0]],
    };
    let value = json!({"r": [1.0, 2.0], "witness": [[0.5, 0.0], [0.0, 0.0]]});
    assert_eq!(serde_json::to_value(&interval).unwrap(), value);
    assert_eq!(serde_json::from_value::<Interval>(value).unwrap(), interval);
    // Three radii are not an interval.
    assert!(
        serde_json::from_value::<Interval>(json!({"r": [1.0, 2.0, 3.0], "witness": [[], []]}))
            .is_err()
    );
}
