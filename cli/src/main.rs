//! The `symdyn` command (see the library crate for the commands).

fn main() -> std::process::ExitCode {
    symdyn_cli::run()
}
