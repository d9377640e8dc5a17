//! Writes the benchmark tables of `docs/benchmarks.md` to standard output:
//! `cargo run --release -p planar-benches --bin bench-report`
//! (`cargo xtask bench` runs it after criterion and writes the file).

fn main() {
    print!("{}", planar_benches::report());
}
