//! Writes the benchmark tables of `docs/benchmarks.md` to standard output:
//! `cargo run --release -p planar-benches --bin bench-report`
//! (`cargo xtask bench` runs it after criterion and writes the file).
//! With `--planner-only`, only the planner section.

fn main() {
    if std::env::args().any(|a| a == "--planner-only") {
        print!("{}", planar_benches::planner::report());
    } else {
        print!("{}", planar_benches::report());
    }
}
