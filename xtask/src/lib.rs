//! The layering of the workspace crates, shared by `cargo xtask deps` (run
//! by CI) and the `layering` test of this package (run by
//! `cargo test --workspace`), so that both enforce the one map below.
//!
//! The architecture invariant (`docs/architecture.md`): no crate depends
//! upward. [`ALLOWED`] lists, bottom to top, the workspace crates each
//! library crate may depend on; the packages in [`TOP`] (the command line,
//! the benchmarks, this package) sit above every library and may use them
//! all. A workspace member in neither list is an error, so a new crate must
//! be placed in the layering before it builds clean.
//!
//! The edges come from cargo's own resolution (`cargo tree`, see
//! [`CARGO_TREE_ARGS`]): normal, build and dev dependencies, on every
//! target platform, by package name (a renamed dependency is still caught).
//!
//! # Example
//!
//! ```
//! use xtask::{Member, layering_problems};
//!
//! let member = |name: &str, deps: &[&str]| Member {
//!     name: name.to_string(),
//!     dependencies: deps.iter().map(|d| d.to_string()).collect(),
//! };
//! // Kinematics on geometry is the layering; the command line may use all.
//! let good = [
//!     member("planar-geometry", &[]),
//!     member("planar-kinematics", &["planar-geometry"]),
//!     member("planar-cli", &["planar-kinematics", "planar-collision"]),
//! ];
//! assert!(layering_problems(&good).is_empty());
//!
//! // Geometry on kinematics points upward.
//! let bad = [member("planar-geometry", &["planar-kinematics"])];
//! assert_eq!(
//!     layering_problems(&bad),
//!     ["planar-geometry depends on planar-kinematics, which is not below it"],
//! );
//! ```

pub mod modules;

/// The workspace crates each library crate may depend on (normal, build
/// and dev dependencies alike), bottom to top: a crate may only use crates
/// listed before it.
pub const ALLOWED: &[(&str, &[&str])] = &[
    ("planar-geometry", &[]),
    ("planar-kinematics", &["planar-geometry"]),
    (
        "planar-ik-projection",
        &["planar-geometry", "planar-kinematics"],
    ),
    (
        "planar-collision",
        &["planar-geometry", "planar-kinematics"],
    ),
    (
        "planar-workspace",
        &[
            "planar-geometry",
            "planar-kinematics",
            "planar-ik-projection",
        ],
    ),
    (
        "planar-planner",
        &[
            "planar-geometry",
            "planar-kinematics",
            "planar-ik-projection",
            "planar-collision",
            "planar-workspace",
        ],
    ),
];

/// The packages above every library crate: they may depend on any of them.
pub const TOP: &[&str] = &["planar-cli", "planar-benches", "xtask"];

/// The arguments of the `cargo tree` call that lists every workspace member
/// (depth 0) with its direct dependencies (depth 1), one package name and
/// version per line, behind its depth; [`parse_cargo_tree`] reads its output.
pub const CARGO_TREE_ARGS: &[&str] = &[
    "tree",
    "--workspace",
    "--edges",
    "normal,build,dev",
    "--target",
    "all",
    "--depth",
    "1",
    "--no-dedupe",
    "--prefix",
    "depth",
    "--format",
    "{p}",
];

/// A workspace member and the names of its direct dependencies.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Member {
    /// The package name, e.g. `planar-kinematics`.
    pub name: String,
    /// The package names of its direct dependencies of every kind, external
    /// ones included.
    pub dependencies: Vec<String>,
}

/// The members and their direct dependencies from the output of
/// `cargo tree` called with [`CARGO_TREE_ARGS`].
///
/// # Errors
/// A line that is neither blank nor a depth-0 or depth-1 entry, or a
/// dependency before any member.
pub fn parse_cargo_tree(output: &str) -> Result<Vec<Member>, String> {
    let mut members: Vec<Member> = Vec::new();
    for line in output.lines() {
        let line = line.trim_end();
        if line.is_empty() {
            continue;
        }
        let (depth, rest) = line.split_at(line.find(|c: char| !c.is_ascii_digit()).unwrap_or(0));
        let name = rest.split_whitespace().next().unwrap_or("").to_string();
        match (depth, name.is_empty()) {
            ("0", false) => members.push(Member {
                name,
                dependencies: Vec::new(),
            }),
            ("1", false) => match members.last_mut() {
                Some(member) => member.dependencies.push(name),
                None => return Err(format!("cargo tree: dependency before a package: {line}")),
            },
            _ => return Err(format!("cargo tree: unexpected line: {line}")),
        }
    }
    Ok(members)
}

/// Every breach of the layering among `members`, as one line each; empty if
/// no crate depends upward. Dependencies that are not workspace crates
/// (`planar-*` or a [`TOP`] package) are ignored.
pub fn layering_problems(members: &[Member]) -> Vec<String> {
    let mut problems = Vec::new();
    for member in members {
        let name = member.name.as_str();
        if TOP.contains(&name) {
            continue;
        }
        let Some((_, allowed)) = ALLOWED.iter().find(|(n, _)| *n == name) else {
            problems.push(format!(
                "{name}: not in the layering of docs/architecture.md (add it to ALLOWED in xtask/src/lib.rs)"
            ));
            continue;
        };
        let mut seen: Vec<&str> = Vec::new();
        for dep in &member.dependencies {
            let dep = dep.as_str();
            let ours = dep.starts_with("planar-") || TOP.contains(&dep);
            if ours && !allowed.contains(&dep) && !seen.contains(&dep) {
                seen.push(dep);
                problems.push(format!("{name} depends on {dep}, which is not below it"));
            }
        }
    }
    problems
}

/// The mark of a section of `docs/benchmarks.md` that a script makes (the
/// section says which), not `bench-report`: `bench` keeps it.
pub const KEPT: &str = "<!-- kept by cargo xtask bench";

/// The sections of a markdown text: (its `## ` heading line, its text up to
/// the next), the part before the first heading under "".
fn sections(text: &str) -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = vec![(String::new(), String::new())];
    for line in text.split_inclusive('\n') {
        if line.starts_with("## ") {
            out.push((line.trim_end().to_string(), String::new()));
        }
        if let Some((_, body)) = out.last_mut() {
            body.push_str(line);
        }
    }
    out
}

/// `report` with the [`KEPT`] sections of `old` that it lacks put back,
/// each after the section it followed in `old` (at the end if none).
pub fn merge_kept(report: &str, old: &str) -> String {
    let before = sections(old);
    let mut merged = sections(report);
    for (i, (heading, body)) in before.iter().enumerate() {
        if !body.contains(KEPT) || merged.iter().any(|(h, _)| h == heading) {
            continue;
        }
        let after = before[..i]
            .iter()
            .rev()
            .find_map(|(h, _)| merged.iter().position(|(m, _)| m == h));
        let at = after.map_or(merged.len(), |p| p + 1);
        // A section that ended the file may lack the blank line before the
        // next heading.
        if let Some((_, previous)) = at.checked_sub(1).and_then(|p| merged.get_mut(p))
            && !previous.ends_with("\n\n")
        {
            previous.push('\n');
        }
        merged.insert(at, (heading.clone(), body.clone()));
    }
    merged.into_iter().map(|(_, body)| body).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kept_sections_come_back_where_they_were() {
        let old = "# B\n\n## IK\nold ik\n\n## CLI\n<!-- kept by cargo xtask bench: a script -->\ncli\n\n## Planner\nold\n\n## Trajectories\n<!-- kept by cargo xtask bench -->\ntraj\n";
        let report = "# B\n\n## IK\nnew ik\n\n## Collision\nc\n\n## Planner\nnew\n";
        assert_eq!(
            merge_kept(report, old),
            "# B\n\n## IK\nnew ik\n\n## CLI\n<!-- kept by cargo xtask bench: a script -->\ncli\n\n## Collision\nc\n\n## Planner\nnew\n\n## Trajectories\n<!-- kept by cargo xtask bench -->\ntraj\n"
        );
        // A section the report makes now is the report's, marked or not.
        let old = "## IK\n<!-- kept by cargo xtask bench -->\nold\n";
        assert_eq!(merge_kept("## IK\nnew\n", old), "## IK\nnew\n");
        // Unmarked sections go.
        assert_eq!(merge_kept("## A\n", "## A\n\n## B\nhand\n"), "## A\n");
    }
}
