//! The `vigil` binary: everything is in the library's `cli` module.

fn main() -> std::process::ExitCode {
    vigil::cli::main()
}
