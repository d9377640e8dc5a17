//! Writes the benchmark tables of `docs/benchmarks.md` to standard output:
//! `cargo run --release -p planar-benches --bin bench-report`
//! (`cargo xtask bench` runs it after criterion and writes the file).
//! With `--planner-only`, `--workspace-only`, `--ik-stages` or
//! `--box-targets`, only that
//! section, to look at.

fn main() {
    let only = |flag: &str| std::env::args().any(|a| a == flag);
    if only("--ik-stages") {
        print!("{}", planar_benches::ik_stages::report());
    } else if only("--box-targets") {
        print!("{}", planar_benches::box_targets::report());
    } else if only("--planner-only") {
        print!("{}", planar_benches::planner::report());
    } else if only("--workspace-only") {
        let mut out = String::new();
        planar_benches::workspace::workspace_report(&mut out);
        print!("{out}");
    } else {
        print!("{}", planar_benches::report());
    }
}
