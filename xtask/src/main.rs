//! Project tasks, run as `cargo xtask TASK` (see `.cargo/config.toml`).
//!
//! - `snapshots`: regenerates every insta snapshot from the files in
//!   `configs/` and accepts the result (runs the test suite with
//!   `INSTA_UPDATE=always`, then removes snapshots no test wrote).
//! - `bench [--report-only] [ARGS]`: runs the criterion benchmarks of the
//!   `planar-benches` package (extra arguments go to criterion, e.g. a
//!   filter), then regenerates `docs/benchmarks.md` with the side-by-side
//!   success and timing tables (`--report-only` skips criterion). Sections
//!   a script makes (marked `xtask::KEPT`: the CLI throughput, the trajectories
//!   against TOPP-RA) are kept as they are, where they were.
//!
//! - `deps`: checks the architecture invariant that no crate depends
//!   upward: the edges cargo resolves (`cargo tree`) against the layering
//!   map `ALLOWED` of this package's library (`xtask/src/lib.rs`, from
//!   `docs/architecture.md`). CI runs it; the `layering` test
//!   (`xtask/tests/layering.rs`) runs the same check under `cargo test`.
//!
//! - `modules`: checks that no crate has an import circle between its
//!   top-level modules (`xtask::modules`), and lists the source files of
//!   more than 700 lines. CI runs it.
//!
//! - `figures`: regenerates `docs/figures/` from `configs/` with the
//!   release `planar` binary: every robot over its polar workspace, every
//!   scene at its start and with its planned motion, and the demo's
//!   pictures of the paper's figures (`docs/figures/demo/`).
//!
//! - `package [--allow-dirty]`: packages and verifies every library crate
//!   (`cargo package` over them: each builds from its own packaged
//!   sources), then runs the doc tests of each package as unpacked, its
//!   planar dependencies patched to their unpacked packages, so that what
//!   a user downloads is what is tested.
//!
//! No dependencies: cargo is invoked through `$CARGO` from the workspace
//! root.

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

fn main() -> ExitCode {
    let mut args = std::env::args().skip(1);
    let task = args.next();
    let rest: Vec<String> = args.collect();
    let result = match task.as_deref() {
        Some("snapshots") => snapshots(),
        Some("bench") => bench(&rest),
        Some("deps") => deps(),
        Some("modules") => modules(),
        Some("figures") => figures(),
        Some("package") => package(&rest),
        _ => {
            eprintln!(
                "usage: cargo xtask <task>\n\n\
                 tasks:\n  \
                 snapshots      regenerate and accept all insta snapshots from configs/\n  \
                 deps           check that no crate depends upward (docs/architecture.md)\n  \
                 modules        check that no crate has an import circle between its modules\n  \
                 figures        regenerate docs/figures/ from configs/ (and the demo)\n  \
                 package [--allow-dirty]\n                \
                 package and verify the library crates, run their doc tests\n  \
                 bench [--report-only] [ARGS]\n                \
                 run the criterion benchmarks (ARGS go to criterion) and\n                \
                 regenerate docs/benchmarks.md"
            );
            return ExitCode::from(2);
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("xtask: {message}");
            ExitCode::FAILURE
        }
    }
}

fn root() -> PathBuf {
    let manifest = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    manifest.parent().map(Path::to_path_buf).unwrap_or(manifest)
}

fn cargo() -> Command {
    let mut command = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()));
    command.current_dir(root());
    command
}

fn run(mut command: Command) -> Result<(), String> {
    eprintln!("xtask: running {command:?}");
    let status = command
        .status()
        .map_err(|e| format!("cannot start {command:?}: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("{command:?} failed: {status}"))
    }
}

/// Snapshot files under `dir`, recursively.
fn snapshot_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        if path.is_dir() {
            if path.file_name().is_some_and(|n| n == "target") {
                continue;
            }
            snapshot_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "snap") {
            out.push(path);
        }
    }
}

fn snapshots() -> Result<(), String> {
    let root = root();
    let references = root.join("target").join("insta-references.txt");
    let _ = std::fs::create_dir_all(root.join("target"));
    let _ = std::fs::remove_file(&references);
    let mut command = cargo();
    command
        .args(["test", "--workspace"])
        .env("INSTA_UPDATE", "always")
        .env("INSTA_FORCE_PASS", "1")
        .env("INSTA_SNAPSHOT_REFERENCES_FILE", &references)
        .env_remove("CI");
    run(command)?;
    // insta lists every snapshot file a test asserted against; the others
    // belong to tests or config files that no longer exist.
    let listed = std::fs::read_to_string(&references).unwrap_or_default();
    let referenced: std::collections::BTreeSet<PathBuf> = listed
        .lines()
        .filter_map(|line| std::fs::canonicalize(line).ok())
        .collect();
    let mut existing = Vec::new();
    snapshot_files(&root.join("crates"), &mut existing);
    for path in existing {
        let canonical = std::fs::canonicalize(&path).unwrap_or_else(|_| path.clone());
        if !referenced.contains(&canonical) {
            eprintln!("xtask: removing unreferenced snapshot {}", path.display());
            std::fs::remove_file(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        }
    }
    eprintln!("xtask: snapshots regenerated; review them with `git diff`");
    Ok(())
}

/// The workspace's version (`[workspace.package] version`).
fn workspace_version(root: &Path) -> Result<String, String> {
    let manifest = root.join("Cargo.toml");
    let text =
        std::fs::read_to_string(&manifest).map_err(|e| format!("{}: {e}", manifest.display()))?;
    text.lines()
        .filter_map(|l| l.trim().strip_prefix("version = \""))
        .find_map(|rest| rest.strip_suffix('"'))
        .map(str::to_string)
        .ok_or_else(|| format!("{}: no workspace version", manifest.display()))
}

fn package(rest: &[String]) -> Result<(), String> {
    let root = root();
    let libraries: Vec<&str> = xtask::ALLOWED.iter().map(|(name, _)| *name).collect();
    let version = workspace_version(&root)?;
    forget_unpacked(&libraries, &version)?;
    let mut command = cargo();
    command.args(["package"]);
    for name in &libraries {
        command.args(["--package", name]);
    }
    command.args(rest);
    run(command)?;
    let unpacked = |name: &str| {
        root.join("target/package")
            .join(format!("{name}-{version}"))
    };
    for name in &libraries {
        let mut command = cargo();
        command
            .args(["test", "--doc", "--manifest-path"])
            .arg(unpacked(name).join("Cargo.toml"))
            .arg("--target-dir")
            .arg(root.join("target/package-doctest"));
        for dependency in &libraries {
            command.arg("--config").arg(format!(
                "patch.crates-io.{dependency}.path={:?}",
                unpacked(dependency).display().to_string()
            ));
        }
        run(command)?;
    }
    eprintln!("xtask: every library crate packages, verifies and passes its doc tests");
    Ok(())
}

/// Removes cargo's unpacked copies of our library crates at `version` from
/// its registry cache (`$CARGO_HOME/registry/src/*/NAME-VERSION`).
/// `cargo package` verifies each crate against the others as packaged,
/// through a temporary registry, and cargo unpacks those into the cache
/// only where no copy of that name and version is there yet: an earlier
/// run's copy (older sources, same version 0.1.0) would be verified
/// against instead, and fail on items added since. No real dependency has
/// these names.
fn forget_unpacked(libraries: &[&str], version: &str) -> Result<(), String> {
    let home = match std::env::var_os("CARGO_HOME") {
        Some(home) => PathBuf::from(home),
        None => match std::env::var_os("HOME") {
            Some(home) => PathBuf::from(home).join(".cargo"),
            None => return Ok(()),
        },
    };
    let Ok(registries) = std::fs::read_dir(home.join("registry/src")) else {
        return Ok(());
    };
    for registry in registries.flatten() {
        for name in libraries {
            let copy = registry.path().join(format!("{name}-{version}"));
            if copy.is_dir() {
                std::fs::remove_dir_all(&copy)
                    .map_err(|e| format!("cannot remove {}: {e}", copy.display()))?;
            }
        }
    }
    Ok(())
}

fn bench(rest: &[String]) -> Result<(), String> {
    let report_only = rest.iter().any(|a| a == "--report-only");
    let criterion_args: Vec<&String> = rest.iter().filter(|a| *a != "--report-only").collect();
    if !report_only {
        let mut command = cargo();
        command.args([
            "bench",
            "--package",
            "planar-benches",
            "--features",
            "criterion",
        ]);
        if !criterion_args.is_empty() {
            command.arg("--").args(criterion_args);
        }
        run(command)?;
    }
    // The side-by-side tables: success rates and times per solve.
    let mut command = cargo();
    command.args([
        "run",
        "--release",
        "--package",
        "planar-benches",
        "--bin",
        "bench-report",
    ]);
    eprintln!("xtask: running {command:?}");
    let output = command
        .output()
        .map_err(|e| format!("cannot start {command:?}: {e}"))?;
    if !output.status.success() {
        return Err(format!(
            "bench-report failed: {}",
            String::from_utf8_lossy(&output.stderr)
        ));
    }
    let path = root().join("docs").join("benchmarks.md");
    let report = String::from_utf8_lossy(&output.stdout);
    let old = std::fs::read_to_string(&path).unwrap_or_default();
    std::fs::write(&path, xtask::merge_kept(&report, &old))
        .map_err(|e| format!("{}: {e}", path.display()))?;
    eprintln!("xtask: wrote {}", path.display());
    Ok(())
}

fn deps() -> Result<(), String> {
    let mut command = cargo();
    command.args(xtask::CARGO_TREE_ARGS);
    eprintln!("xtask: running {command:?}");
    let output = command
        .output()
        .map_err(|e| format!("cannot start {command:?}: {e}"))?;
    if !output.status.success() {
        return Err(format!(
            "cargo tree failed: {}",
            String::from_utf8_lossy(&output.stderr)
        ));
    }
    let members = xtask::parse_cargo_tree(&String::from_utf8_lossy(&output.stdout))?;
    let problems = xtask::layering_problems(&members);
    if problems.is_empty() {
        eprintln!(
            "xtask: {} workspace members checked, no crate depends upward",
            members.len()
        );
        Ok(())
    } else {
        Err(problems.join("; "))
    }
}

fn modules() -> Result<(), String> {
    let sources = xtask::modules::workspace_sources(&root())?;
    for (_, src) in &sources {
        for (file, lines) in xtask::modules::long_files(src, 700)? {
            eprintln!(
                "xtask: note: {} has {lines} lines before its tests",
                file.display()
            );
        }
    }
    let problems = xtask::modules::workspace_circles(&root())?;
    if problems.is_empty() {
        eprintln!(
            "xtask: {} crates checked, no import circle between modules",
            sources.len()
        );
        Ok(())
    } else {
        Err(problems.join("; "))
    }
}

/// The `.toml` files of `configs/<kind>`, sorted, with their stems.
fn config_files(kind: &str) -> Result<Vec<(String, PathBuf)>, String> {
    let dir = root().join("configs").join(kind);
    let mut files: Vec<(String, PathBuf)> = std::fs::read_dir(&dir)
        .map_err(|e| format!("{}: {e}", dir.display()))?
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .filter_map(|p| Some((p.file_stem()?.to_string_lossy().into_owned(), p)))
        .collect();
    files.sort();
    Ok(files)
}

fn figures() -> Result<(), String> {
    let mut build = cargo();
    build.args(["build", "--release", "-p", "planar-cli"]);
    run(build)?;
    let target =
        std::env::var_os("CARGO_TARGET_DIR").map_or_else(|| root().join("target"), PathBuf::from);
    let planar = target.join("release").join("planar");
    let out = root().join("docs").join("figures");
    std::fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    let binary = || {
        let mut command = Command::new(&planar);
        command.current_dir(root());
        command
    };
    for (name, path) in config_files("robots")? {
        let mut render = binary();
        render
            .args(["render", "--workspace", "--svg"])
            .arg(out.join(format!("robot-{name}.svg")))
            .arg(&path);
        run(render)?;
    }
    for (name, path) in config_files("scenes")? {
        let mut render = binary();
        render
            .args(["render", "--svg"])
            .arg(out.join(format!("scene-{name}.svg")))
            .arg(&path);
        run(render)?;
    }
    let mut demo = binary();
    demo.args(["demo", "--out", "docs/figures/demo"]);
    demo.stdout(std::process::Stdio::null());
    run(demo)?;
    eprintln!("xtask: figures regenerated in {}", out.display());
    Ok(())
}
