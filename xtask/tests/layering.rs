//! The layering invariant under `cargo test --workspace`: no crate depends
//! upward. The edges come from cargo itself (`cargo tree` over the whole
//! workspace, every dependency kind and target) and are judged against the
//! one map `xtask::ALLOWED`, the same check `cargo xtask deps` runs in CI.
//! A new crate (e.g. `planar-planner`) is covered as soon as it is a
//! workspace member, and fails the test until it is placed in the map.

use std::path::Path;
use std::process::Command;

use xtask::{ALLOWED, CARGO_TREE_ARGS, Member, TOP, layering_problems, parse_cargo_tree};

/// The workspace members and their direct dependencies, as cargo resolves
/// them.
fn workspace_members() -> Vec<Member> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap_or(Path::new("."));
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let output = Command::new(&cargo)
        .args(CARGO_TREE_ARGS)
        .current_dir(root)
        .output()
        .unwrap_or_else(|e| panic!("cannot run {cargo} tree: {e}"));
    assert!(
        output.status.success(),
        "cargo tree failed: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    parse_cargo_tree(&String::from_utf8_lossy(&output.stdout)).unwrap_or_else(|e| panic!("{e}"))
}

fn member(name: &str, deps: &[&str]) -> Member {
    Member {
        name: name.to_string(),
        dependencies: deps.iter().map(|d| d.to_string()).collect(),
    }
}

#[test]
fn no_crate_depends_upward() {
    let members = workspace_members();
    // The check is not vacuous: cargo's answer holds the known crates and
    // the edges that must be there.
    let find = |name: &str| members.iter().find(|m| m.name == name);
    for name in [
        "planar-geometry",
        "planar-kinematics",
        "planar-cli",
        "xtask",
    ] {
        assert!(find(name).is_some(), "{name} missing from cargo tree");
    }
    let kinematics = find("planar-kinematics").map(|m| &m.dependencies);
    assert!(
        kinematics.is_some_and(|d| d.iter().any(|d| d == "planar-geometry")),
        "planar-kinematics -> planar-geometry missing from cargo tree"
    );
    let problems = layering_problems(&members);
    assert!(
        problems.is_empty(),
        "the layering of docs/architecture.md is broken:\n{}",
        problems.join("\n")
    );
}

#[test]
fn the_map_runs_bottom_to_top() {
    for (i, (name, allowed)) in ALLOWED.iter().enumerate() {
        assert!(name.starts_with("planar-"), "{name}");
        assert!(!TOP.contains(name), "{name} is both a layer and on top");
        let below: Vec<&str> = ALLOWED[..i].iter().map(|(n, _)| *n).collect();
        for dep in *allowed {
            assert!(
                below.contains(dep),
                "{name} may use {dep}, which is not listed before it"
            );
        }
    }
    // The planner, when it comes, may compose the crates below it.
    let planner = ALLOWED.iter().find(|(n, _)| *n == "planar-planner");
    assert!(planner.is_some_and(|(_, allowed)| {
        [
            "planar-geometry",
            "planar-kinematics",
            "planar-ik-projection",
            "planar-collision",
        ]
        .iter()
        .all(|d| allowed.contains(d))
    }));
}

#[test]
fn upward_and_unknown_crates_are_caught() {
    let members = [
        // Upward: collision on IK, kinematics on the command line.
        member(
            "planar-collision",
            &["planar-geometry", "planar-ik-projection"],
        ),
        member(
            "planar-kinematics",
            &["planar-geometry", "planar-cli", "toml"],
        ),
        // Sideways within a layer counts as upward too.
        member("planar-ik-projection", &["planar-collision"]),
        // A crate nobody placed in the layering.
        member("planar-new", &["planar-geometry"]),
        // On top: anything goes; external crates are ignored.
        member("planar-cli", &["planar-planner", "clap"]),
        member("planar-benches", &["planar-ik-projection", "k"]),
    ];
    let problems = layering_problems(&members);
    assert_eq!(
        problems,
        [
            "planar-collision depends on planar-ik-projection, which is not below it",
            "planar-kinematics depends on planar-cli, which is not below it",
            "planar-ik-projection depends on planar-collision, which is not below it",
            "planar-new: not in the layering of docs/architecture.md (add it to ALLOWED in xtask/src/lib.rs)",
        ]
    );
}

#[test]
fn cargo_tree_output_is_read_per_member() {
    let output = "\
0planar-geometry v0.1.0 (/w/crates/planar-geometry)
1glam v0.33.0
1proptest v1.11.0

0planar-kinematics v0.1.0 (/w/crates/planar-kinematics)
1planar-geometry v0.1.0 (/w/crates/planar-geometry)

0xtask v0.1.0 (/w/xtask)
";
    let members = parse_cargo_tree(output).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        members,
        [
            member("planar-geometry", &["glam", "proptest"]),
            member("planar-kinematics", &["planar-geometry"]),
            member("xtask", &[]),
        ]
    );
    assert!(parse_cargo_tree("1planar-geometry v0.1.0").is_err());
    assert!(parse_cargo_tree("[dev-dependencies]").is_err());
}
