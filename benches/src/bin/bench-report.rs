//! Writes the benchmark tables of `docs/benchmarks.md` to standard output:
//! `cargo run --release -p planar-benches --bin bench-report`
//! (`cargo xtask bench` runs it after criterion and writes the file).
//! `bench-report workspace` prints only the workspace section, to look at.

fn main() {
    if std::env::args().nth(1).as_deref() == Some("workspace") {
        let mut out = String::new();
        planar_benches::workspace::workspace_report(&mut out);
        print!("{out}");
        return;
    }
    print!("{}", planar_benches::report());
}
