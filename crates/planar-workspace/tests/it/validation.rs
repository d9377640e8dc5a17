//! WorkspaceOptions out of their domain: `try_new` names the field, `new` stays
//! bounded (no value makes it allocate without bound or panic).

use planar_kinematics::paper_robot;
use planar_workspace::{MAX_COARSE, Workspace, WorkspaceOptions, WorkspaceOptionsError};

#[test]
fn options_out_of_their_domain_are_named() {
    let robot = paper_robot();
    let cases = [
        (
            WorkspaceOptions {
                coarse: 1 << 40,
                ..WorkspaceOptions::default()
            },
            "coarse",
        ),
        (
            WorkspaceOptions {
                coarse: 1,
                ..WorkspaceOptions::default()
            },
            "coarse",
        ),
        (
            WorkspaceOptions {
                samples: usize::MAX,
                ..WorkspaceOptions::default()
            },
            "samples",
        ),
        (
            WorkspaceOptions {
                tolerance: Some(f64::NAN),
                ..WorkspaceOptions::default()
            },
            "tolerance",
        ),
        (
            WorkspaceOptions {
                tolerance: Some(0.0),
                ..WorkspaceOptions::default()
            },
            "tolerance",
        ),
        (
            WorkspaceOptions {
                band: f64::INFINITY,
                ..WorkspaceOptions::default()
            },
            "band",
        ),
        (
            WorkspaceOptions {
                band: -1.0,
                ..WorkspaceOptions::default()
            },
            "band",
        ),
    ];
    for (options, field) in cases {
        let err = Workspace::try_new(&robot, None, options).unwrap_err();
        assert!(err.to_string().contains(field), "{err}");
    }
    let err = Workspace::try_new(&robot, Some(f64::NAN), WorkspaceOptions::default()).unwrap_err();
    assert!(
        matches!(err, WorkspaceOptionsError::Orientation(_)),
        "{err}"
    );
    assert!(Workspace::try_new(&robot, Some(0.3), WorkspaceOptions::default()).is_ok());
}

#[test]
fn new_brings_options_into_their_domain() {
    let robot = paper_robot();
    let options = WorkspaceOptions {
        coarse: 1 << 40,
        samples: usize::MAX,
        tolerance: Some(f64::NAN),
        band: f64::NAN,
        ..WorkspaceOptions::default()
    };
    assert!(options.coarse > MAX_COARSE);
    // The exact method needs no coarse radii; the samples are capped.
    let ws = Workspace::new(
        &robot,
        None,
        WorkspaceOptions {
            samples: 1000,
            ..options
        },
    );
    let rays = ws.ray(0.0);
    let last = rays.last().unwrap();
    assert!((last.r[1] - 135.0).abs() < 1e-6);
    // A NaN orientation is taken as 0 rather than panicking.
    let ws = Workspace::new(
        &robot,
        Some(f64::NAN),
        WorkspaceOptions {
            samples: 1000,
            ..options
        },
    );
    assert!(!ws.ray(0.0).is_empty());
}
