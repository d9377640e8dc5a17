//! The `serde` feature: every value type survives a JSON round trip, and a
//! polygon is validated again when deserialised.
#![cfg(feature = "serde")]
#![allow(clippy::unwrap_used)]

use planar_geometry::{Circle, DVec2, Polygon, Segment, Transform2};

/// `value` serialised and deserialised: through JSON text, as a user
/// would (serde_json's default parser may read a float back an ulp off),
/// and exactly, through `serde_json::Value`.
fn round_trip<T>(value: &T) -> T
where
    T: serde::Serialize + serde::de::DeserializeOwned,
{
    let text = serde_json::to_string(value).unwrap();
    let _: T = serde_json::from_str(&text).unwrap();
    serde_json::from_value(serde_json::to_value(value).unwrap()).unwrap()
}

fn u_shape() -> Polygon {
    let corners = [
        (0.0, 0.0),
        (4.0, 0.0),
        (4.0, 3.0),
        (3.0, 3.0),
        (3.0, 1.0),
        (1.0, 1.0),
        (1.0, 3.0),
        (0.0, 3.0),
    ];
    Polygon::new(corners.iter().map(|&(x, y)| DVec2::new(x, y)).collect()).unwrap()
}

#[test]
fn value_types_round_trip() {
    let p = DVec2::new(0.1, -2.5e-7);
    assert_eq!(round_trip(&p), p);
    let t = Transform2::new(1.0 / 3.0, DVec2::new(-7.25, 1e16));
    assert_eq!(round_trip(&t), t);
    let s = Segment::new(DVec2::new(1.0, 2.0), DVec2::new(-3.0, 0.1));
    assert_eq!(round_trip(&s), s);
    let c = Circle::new(DVec2::new(0.3, 0.7), 2.0_f64.sqrt());
    assert_eq!(round_trip(&c), c);
    let u = u_shape();
    assert_eq!(round_trip(&u), u);
}

#[test]
fn the_format_is_plain() {
    assert_eq!(
        serde_json::to_string(&Transform2::new(0.5, DVec2::new(1.0, 2.0))).unwrap(),
        r#"{"angle":0.5,"translation":[1.0,2.0]}"#
    );
    assert_eq!(
        serde_json::to_string(&Circle::new(DVec2::new(1.0, 2.0), 3.0)).unwrap(),
        r#"{"centre":[1.0,2.0],"radius":3.0}"#
    );
    // A polygon is its list of vertices, as given.
    let text = serde_json::to_string(&u_shape()).unwrap();
    assert!(text.starts_with("[[0.0,0.0],[4.0,0.0]"), "{text}");
    let square: Polygon = serde_json::from_str("[[0,0],[1,0],[1,1],[0,1]]").unwrap();
    assert_eq!(square.vertices().len(), 4);
}

#[test]
fn an_invalid_polygon_does_not_deserialise() {
    for (text, expected) in [
        ("[[0,0],[1,1]]", "at least 3 vertices, got 2"),
        ("[[0,0],[1,1],[0,0]]", "vertex 2 repeats vertex 0"),
        ("[[0,0],[1,1],[2,2]]", "collinear"),
        ("[[0,0],[2,2],[2,0],[0,2]]", "cross"),
    ] {
        let message = serde_json::from_str::<Polygon>(text)
            .unwrap_err()
            .to_string();
        assert!(message.contains(expected), "{text}: {message}");
    }
}
