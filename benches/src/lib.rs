//! Shared set-up for the criterion benchmarks in `benches/benches/`: the
//! robot files of `configs/robots/`, loaded once.

use std::path::PathBuf;

use planar_kinematics::Robot;

/// The workspace's `configs/` directory.
pub fn configs_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join("configs")
}

/// Loads `configs/robots/NAME.toml`.
///
/// # Panics
/// If the file is missing or invalid: the benchmarks run on the project's
/// own, tested configs.
pub fn robot(name: &str) -> Robot {
    let path = configs_dir().join("robots").join(format!("{name}.toml"));
    match Robot::load(&path) {
        Ok(robot) => robot,
        Err(e) => panic!("benchmark robot: {e}"),
    }
}
