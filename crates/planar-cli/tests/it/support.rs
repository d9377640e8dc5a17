//! Helpers shared by the end-to-end tests: running the binary, temporary
//! files, and the exit-2 one-line-error assertion.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Runs `planar ARGS` from the workspace root.
pub fn planar(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_planar"))
        .args(args)
        .current_dir(root())
        .output()
        .unwrap()
}

/// The workspace root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Standard error as text.
pub fn stderr(out: &Output) -> String {
    String::from_utf8(out.stderr.clone()).unwrap()
}

/// Standard output as text.
pub fn stdout(out: &Output) -> String {
    String::from_utf8(out.stdout.clone()).unwrap()
}

/// A file `name` with `text` in this test run's temporary directory.
pub fn temp(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("planar-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// Exit 2, exactly one line on stderr that contains every `needle`, nothing
/// on stdout.
pub fn assert_input_error(out: &Output, needles: &[&str]) {
    assert_eq!(out.status.code(), Some(2), "stderr: {}", stderr(out));
    let err = stderr(out);
    assert_eq!(err.lines().count(), 1, "one line on stderr: {err:?}");
    for needle in needles {
        assert!(err.contains(needle), "{err:?} should name {needle:?}");
    }
    assert!(
        out.stdout.is_empty(),
        "no partial result: {:?}",
        stdout(out)
    );
}
