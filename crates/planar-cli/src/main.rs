//! `planar`: the command line of the planar workspace (see the library,
//! `planar_cli`, and `docs/formats.md`).

fn main() -> std::process::ExitCode {
    planar_cli::run()
}
