//! The module graph inside each crate, for `cargo xtask modules`: which
//! top-level module of a crate uses which other (`crate::name` paths and
//! the names the crate root re-exports), and the circles in that graph
//! (issue 22: "0 import circles inside any crate").
//!
//! A module is a file or folder directly under `src/` (`src/solver/` with
//! all its files is the module `solver`); the root (`lib.rs`, `main.rs`)
//! is not a module here, but its `pub use module::{Name, ...}` lines tell
//! which module a `crate::Name` comes from. Comments and a file's
//! `#[cfg(test)]` part (from that line to the end of the file, where this
//! workspace keeps its unit tests) do not count: tests may use the whole
//! crate.
//!
//! # Example
//!
//! ```
//! use xtask::modules::{circles, edges};
//!
//! let root = "pub use plan::{PlanError, Planner};\n";
//! let files = [
//!     ("plan".to_string(), "use crate::goal::GoalSpec;\n".to_string()),
//!     ("goal".to_string(), "use crate::PlanError; // through the root\n".to_string()),
//!     ("space".to_string(), "// use crate::plan::Planner;\n".to_string()),
//! ];
//! let graph = edges(root, &files);
//! assert_eq!(circles(&graph), vec![vec!["goal".to_string(), "plan".to_string()]]);
//! ```

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// The module graph of one crate: module name to the modules it uses.
pub type Graph = BTreeMap<String, BTreeSet<String>>;

/// The top-level modules of the crate whose sources are in `src`: each with
/// the text of all its files (a folder's files joined), sorted by name;
/// and the text of the root (`lib.rs`, else `main.rs`).
///
/// # Errors
/// A folder or file that cannot be read.
pub fn read_crate(src: &Path) -> Result<(String, Vec<(String, String)>), String> {
    let read = |p: &Path| std::fs::read_to_string(p).map_err(|e| format!("{}: {e}", p.display()));
    let root = ["lib.rs", "main.rs"]
        .iter()
        .map(|f| src.join(f))
        .find(|p| p.is_file())
        .map_or(Ok(String::new()), |p| read(&p))?;
    let mut modules = Vec::new();
    let entries = std::fs::read_dir(src).map_err(|e| format!("{}: {e}", src.display()))?;
    let mut paths: Vec<_> = entries.filter_map(Result::ok).map(|e| e.path()).collect();
    paths.sort();
    for path in paths {
        let Some(stem) = path.file_stem().map(|s| s.to_string_lossy().into_owned()) else {
            continue;
        };
        if path.is_dir() {
            let mut text = String::new();
            for file in rust_files(&path)? {
                text.push_str(&strip(&read(&file)?));
            }
            modules.push((stem, text));
        } else if path.extension().is_some_and(|x| x == "rs")
            && stem != "lib"
            && stem != "main"
            && !modules.iter().any(|(m, _)| m == &stem)
        {
            modules.push((stem, strip(&read(&path)?)));
        }
    }
    // A module `a.rs` beside a folder `a/` is one module.
    modules.sort_by(|a, b| a.0.cmp(&b.0));
    let mut merged: Vec<(String, String)> = Vec::new();
    for (name, text) in modules {
        match merged.last_mut() {
            Some((last, body)) if *last == name => body.push_str(&text),
            _ => merged.push((name, text)),
        }
    }
    Ok((root, merged))
}

/// The source folders of the workspace at `root` (`crates/*/src` and
/// `xtask/src`), sorted, each with its crate's folder name.
///
/// # Errors
/// `crates/` cannot be read.
pub fn workspace_sources(root: &Path) -> Result<Vec<(String, std::path::PathBuf)>, String> {
    let crates = root.join("crates");
    let mut dirs: Vec<std::path::PathBuf> = std::fs::read_dir(&crates)
        .map_err(|e| format!("{}: {e}", crates.display()))?
        .filter_map(Result::ok)
        .map(|e| e.path().join("src"))
        .filter(|p| p.is_dir())
        .collect();
    dirs.push(root.join("xtask").join("src"));
    dirs.sort();
    Ok(dirs
        .into_iter()
        .map(|src| {
            let name = src
                .parent()
                .and_then(Path::file_name)
                .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
            (name, src)
        })
        .collect())
}

/// Every import circle of the workspace at `root`, one line each
/// (`crate: an import circle among a, b`); empty when there is none.
///
/// # Errors
/// A source folder or file that cannot be read.
pub fn workspace_circles(root: &Path) -> Result<Vec<String>, String> {
    let mut problems = Vec::new();
    for (name, src) in workspace_sources(root)? {
        let (lib, modules) = read_crate(&src)?;
        for circle in circles(&edges(&lib, &modules)) {
            problems.push(format!(
                "{name}: an import circle among {}",
                circle.join(", ")
            ));
        }
    }
    Ok(problems)
}

/// The `.rs` files under `dir`, recursively, sorted.
fn rust_files(dir: &Path) -> Result<Vec<std::path::PathBuf>, String> {
    let mut out = Vec::new();
    let entries = std::fs::read_dir(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    for path in entries.filter_map(Result::ok).map(|e| e.path()) {
        if path.is_dir() {
            out.extend(rust_files(&path)?);
        } else if path.extension().is_some_and(|x| x == "rs") {
            out.push(path);
        }
    }
    out.sort();
    Ok(out)
}

/// The `.rs` files under `src` of more than `lines` lines before their
/// `#[cfg(test)]` part (documentation included), with those counts.
///
/// # Errors
/// A folder or file that cannot be read.
pub fn long_files(src: &Path, lines: usize) -> Result<Vec<(std::path::PathBuf, usize)>, String> {
    let mut out = Vec::new();
    for file in rust_files(src)? {
        let text =
            std::fs::read_to_string(&file).map_err(|e| format!("{}: {e}", file.display()))?;
        let n = text
            .lines()
            .take_while(|l| !l.trim_start().starts_with("#[cfg(test)]"))
            .count();
        if n > lines {
            out.push((file, n));
        }
    }
    Ok(out)
}

/// A file's text without comments and without its `#[cfg(test)]` part.
fn strip(text: &str) -> String {
    let mut out = String::new();
    for line in text.lines() {
        let code = line.trim_start();
        if code.starts_with("#[cfg(test)]") {
            break;
        }
        if code.starts_with("//") {
            continue;
        }
        let code = line.split_once("//").map_or(line, |(c, _)| c);
        out.push_str(code);
        out.push('\n');
    }
    out
}

/// The names after each `crate::` in `text`: `crate::a::B` gives `a`,
/// `crate::{a::B, C}` gives `a` and `C`.
fn crate_paths(text: &str) -> Vec<String> {
    let mut names = Vec::new();
    let mut rest = text;
    while let Some(at) = rest.find("crate::") {
        // Not a part of a longer name (`planar_crate::`).
        let before = rest[..at].chars().next_back();
        rest = &rest[at + "crate::".len()..];
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
            continue;
        }
        let body = rest.trim_start();
        if let Some(group) = body.strip_prefix('{') {
            // The first name of every item at the group's top level.
            let mut depth = 0usize;
            let mut item_start = true;
            for (i, c) in group.char_indices() {
                match c {
                    '{' => depth += 1,
                    '}' if depth == 0 => break,
                    '}' => depth -= 1,
                    ',' if depth == 0 => item_start = true,
                    c if item_start && (c.is_alphanumeric() || c == '_') => {
                        names.push(ident(&group[i..]));
                        item_start = false;
                    }
                    _ => {}
                }
            }
        } else {
            let name = ident(body);
            if !name.is_empty() {
                names.push(name);
            }
        }
    }
    names
}

/// The identifier at the start of `text`.
fn ident(text: &str) -> String {
    text.chars()
        .take_while(|c| c.is_alphanumeric() || *c == '_')
        .collect()
}

/// The names the root re-exports from its modules: `pub use a::{B, c::D}`
/// maps `B` and `D` to `a` (a renaming `X as Y` maps `Y`).
fn reexports(root: &str) -> BTreeMap<String, String> {
    let mut map = BTreeMap::new();
    let text = strip(root);
    for statement in text.split(';') {
        let statement = statement.trim();
        let Some(path) = statement
            .strip_prefix("pub use ")
            .or_else(|| statement.strip_prefix("pub(crate) use "))
        else {
            continue;
        };
        let path = path.trim().trim_start_matches("crate::");
        let module = ident(path);
        let rest = &path[module.len()..];
        let Some(rest) = rest.strip_prefix("::") else {
            continue;
        };
        let rest = rest.trim().trim_start_matches('{').trim_end_matches('}');
        for item in rest.split(',') {
            let item = item.trim();
            let name = item
                .rsplit_once(" as ")
                .map_or_else(|| item.rsplit("::").next().unwrap_or(""), |(_, n)| n);
            let name = ident(name.trim().trim_start_matches('{'));
            if !name.is_empty() {
                map.insert(name, module.clone());
            }
        }
    }
    map
}

/// The module graph of a crate from its root's text and its modules'
/// (name, text): module `a` uses `b` where `a`'s text names `crate::b` or
/// a `crate::Name` the root re-exports from `b`.
pub fn edges(root: &str, modules: &[(String, String)]) -> Graph {
    let names: BTreeSet<&str> = modules.iter().map(|(m, _)| m.as_str()).collect();
    let exported = reexports(root);
    let mut graph = Graph::new();
    for (module, text) in modules {
        let uses = graph.entry(module.clone()).or_default();
        for name in crate_paths(&strip(text)) {
            let target = if names.contains(name.as_str()) {
                Some(name)
            } else {
                exported.get(&name).cloned()
            };
            if let Some(target) = target.filter(|t| t != module) {
                uses.insert(target);
            }
        }
    }
    graph
}

/// The circles of `graph`: its strongly connected components of two or
/// more modules, each sorted, in order of their first module.
pub fn circles(graph: &Graph) -> Vec<Vec<String>> {
    // Reachability by a depth-first search from every module: two modules
    // are in one circle when each reaches the other (the graphs are small).
    let reach = |from: &str| -> BTreeSet<String> {
        let mut seen = BTreeSet::new();
        let mut stack = vec![from.to_string()];
        while let Some(m) = stack.pop() {
            for next in graph.get(&m).into_iter().flatten() {
                if seen.insert(next.clone()) {
                    stack.push(next.clone());
                }
            }
        }
        seen
    };
    let reached: BTreeMap<&String, BTreeSet<String>> =
        graph.keys().map(|m| (m, reach(m))).collect();
    let mut out: Vec<Vec<String>> = Vec::new();
    for (m, r) in &reached {
        if out.iter().any(|c| c.contains(m)) {
            continue;
        }
        let circle: Vec<String> = reached
            .iter()
            .filter(|(n, rn)| r.contains(n.as_str()) && rn.contains(m.as_str()))
            .map(|(n, _)| (*n).clone())
            .collect();
        if circle.len() > 1 {
            out.push(circle);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn module(name: &str, text: &str) -> (String, String) {
        (name.to_string(), text.to_string())
    }

    #[test]
    fn groups_nested_paths_and_renames_are_followed() {
        let root = "pub use a::{Alpha, inner::Beta as B};\npub use c::Gamma;\n";
        let modules = [
            module("a", "use crate::{b::X, Gamma};\n"),
            module("b", "fn f() { let _ = crate::B::new(); }\n"),
            module(
                "c",
                "use planar_crate::a::Z;\n#[cfg(test)]\nuse crate::a::Alpha;\n",
            ),
        ];
        let graph = edges(root, &modules);
        let uses = |m: &str| graph[m].iter().cloned().collect::<Vec<_>>();
        assert_eq!(uses("a"), ["b", "c"]);
        assert_eq!(uses("b"), ["a"]);
        assert!(uses("c").is_empty(), "tests and other crates do not count");
        assert_eq!(
            circles(&graph),
            vec![vec!["a".to_string(), "b".to_string()]]
        );
    }

    #[test]
    fn a_chain_has_no_circle_and_a_ring_of_three_is_one() {
        let chain = edges(
            "",
            &[
                module("a", "use crate::b::X;"),
                module("b", "use crate::c::Y;"),
                module("c", ""),
            ],
        );
        assert!(circles(&chain).is_empty());
        let ring = edges(
            "",
            &[
                module("a", "use crate::b::X;"),
                module("b", "use crate::c::Y;"),
                module("c", "use crate::a::Z;"),
                module("d", "use crate::a::Z;"),
            ],
        );
        assert_eq!(circles(&ring), vec![vec!["a", "b", "c"]]);
    }
}
