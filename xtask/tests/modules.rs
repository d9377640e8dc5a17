//! No import circles between the modules of any crate, under `cargo test
//! --workspace` (issue 22): the check `cargo xtask modules` runs in CI.

use std::path::Path;

#[test]
fn no_crate_has_an_import_circle_between_its_modules() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap_or(Path::new("."));
    let sources = xtask::modules::workspace_sources(root).unwrap_or_else(|e| panic!("{e}"));
    assert!(
        sources.iter().any(|(name, _)| name == "planar-planner"),
        "the crates were not found under {}",
        root.display()
    );
    let circles = xtask::modules::workspace_circles(root).unwrap_or_else(|e| panic!("{e}"));
    assert!(circles.is_empty(), "{}", circles.join("\n"));
}
